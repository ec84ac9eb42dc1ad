"""A first-order supply, ``P_A(t) = P_set (1 - exp(-t/tau))``, on the exact engine (docs/derivations.md, section 25).

The reference is an integration written here with scipy's ``solve_ivp`` (LSODA, ODEPACK's
multistep method, unlike the engine's closed forms) and its events, from the paper's equations
alone: the resting rotor breaks away where ``a P_A(t) - b P_B = 2 pi T_s`` (Eq. 14); it then
obeys Eq. 12 (with Eq. 4 and 5) and port B Eq. 10; where P_B would fall below the tank's 0, a
load of constant demand (the cavity model) draws a void until the rotor has refilled it, and a
load that yields (the clamp model) takes only what the rotor delivers. The machine is the
prototype of configs/prototype.yaml with its Coulomb torque from Eq. 4 (the spec's T_c left out,
so that the breakaway is Eq. 14's exactly); its constants are read from the spec's SI inputs.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from typer.testing import CliRunner

from conftest import CONFIGS, REPO
from hydrocreep.cli.app import app
from hydrocreep.engines.exact import SLIDE, SlideSystem, simulate_stick_slip, slide_signals
from hydrocreep.engines.exponential_sums import ExponentialSum
from hydrocreep.report.envelope import output_schema
from hydrocreep.specfile.loader import load_spec, parse_spec

TWO_PI = 2.0 * math.pi
#: The supply's time constants tried [s]: from a tenth of the rotor's damped period (64 ms) to several.
TAUS = (0.003, 0.01, 0.03, 0.1)


def _system(point: int = 0) -> SlideSystem:
    text = (CONFIGS / "prototype.yaml").read_text()
    text = "\n".join(line for line in text.splitlines() if "coulomb_friction_torque" not in line)
    spec = parse_spec(text, "prototype-eq4.yaml").spec
    return SlideSystem.from_design(*spec.point_inputs(point))


def _rising(s: SlideSystem, tau: float) -> SlideSystem:
    return dataclasses.replace(s, supply_lag=s.supply_pressure, supply_rate=1.0 / tau)


def _first_peak(sim: Any) -> tuple[float, float]:
    """(speed [rad/s], time [s]) of the engine's first maximum after breakaway: the first
    extremum of the first slide (the held phases before it accelerate monotonically)."""
    for phase in sim.phases[sim.breakaway_index:]:
        if phase.kind == SLIDE:
            omega, _ = slide_signals(phase.system, phase.speed, phase.pressure)
            length = phase.end - phase.start if math.isfinite(phase.end) else 1.0
            extrema = omega.extrema(length)
            if extrema.size:
                return float(omega(extrema[0])), phase.start + float(extrema[0])
    raise AssertionError("no peak")


def _event(f: Callable[..., float], direction: float) -> Callable[..., float]:
    f.terminal, f.direction = True, direction  # type: ignore[attr-defined]
    return f


def _reference(s: SlideSystem, tau: float, cavity: bool, until: float) -> dict[str, float]:
    """Breakaway, first peak and first stop by integration, the paper's equations written out."""
    a, b, J, mu = s.a, s.b, s.rotor_inertia, s.viscosity
    C_f, C_d, C_s, Q = s.mechanical_loss, s.viscous_loss, s.leakage_coefficient, s.load_flow
    bV = s.compressibility * s.fluid_volume
    P, T_s = s.supply_pressure, s.static_friction_torque

    def P_A(t: float) -> float:
        return P * -math.expm1(-t / tau)

    def accel(t: float, w: float, p: float) -> float:   # Eq. 12 with Eq. 4 and 5
        return (a * P_A(t) * (1 - C_f) - b * p * (1 + C_f) - C_d * mu * w * (a + b)) / (TWO_PI * J)

    def slide(t: float, y: np.ndarray) -> list[float]:
        return [accel(t, y[0], y[1]), (y[0] * b / TWO_PI - C_s * b * y[1] / (TWO_PI * mu) - Q) / bV]

    def held(t: float, y: np.ndarray) -> list[float]:
        return [accel(t, y[0], 0.0), Q - y[0] * b / TWO_PI]

    opts: dict[str, Any] = {"method": "LSODA", "rtol": 1e-11, "atol": [1e-9, 1e-3]}
    found: dict[str, float] = {"breakaway": -tau * math.log1p(-TWO_PI * T_s / (a * P))}   # Eq. 14 at P_B = 0
    t, y = found["breakaway"], np.array([0.0, Q * found["breakaway"] if cavity else 0.0])
    refilled = _event(lambda t, y: y[1], -1.0) if cavity else _event(lambda t, y: y[0] * b / TWO_PI - Q, 1.0)
    r = solve_ivp(held, (t, until), y, events=[refilled], **{**opts, "atol": [1e-9, 1e-15]})
    t, w = float(r.t[-1]), float(r.y[0, -1])
    peak = _event(lambda t, y: accel(t, y[0], y[1]), -1.0)
    stop = _event(lambda t, y: y[0], -1.0)
    floor = _event(lambda t, y: y[1], -1.0)
    y = np.array([w, 0.0])
    while "peak" not in found or "stop" not in found:
        r = solve_ivp(slide, (t, until), y, events=[peak, stop, floor], **opts)
        t, y = float(r.t[-1]), r.y[:, -1].copy()
        if r.t_events[0].size and "peak" not in found:
            found["peak"], found["peak_time"] = float(r.y_events[0][0][0]), float(r.t_events[0][0])
            peak = _event(lambda t, y: -1.0, -1.0)   # only the first one
        elif r.t_events[1].size:
            found["stop"] = t
        elif r.t_events[2].size:   # P_B at the floor: held until the demand is met again
            r = solve_ivp(held, (t, until), [y[0], 0.0], events=[refilled], **{**opts, "atol": [1e-9, 1e-15]})
            t, y = float(r.t[-1]), np.array([float(r.y[0, -1]), 0.0])
        if t >= until:
            found.setdefault("stop", math.inf)
            break
    return found


@pytest.mark.slow
@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_breakaway_first_peak_and_first_stop_agree_with_an_integration(cavitation: str) -> None:
    """Breakaway time to 1e-9 s (both are closed forms of Eq. 14: rounding), first peak's speed
    to 1e-9 relative and its time and the first stop to 1e-9 s (the integration's rtol 1e-11 over
    some 100 ms, and its event location)."""
    s = _system()
    for tau in TAUS:
        sim = simulate_stick_slip(_rising(s, tau), 1.0, cavitation, from_rest=True)
        ref = _reference(s, tau, cavitation == "cavity", 1.0)
        assert sim.breakaway_time == pytest.approx(ref["breakaway"], abs=1e-9)
        speed, when = _first_peak(sim)
        assert speed == pytest.approx(ref["peak"], rel=1e-9)
        assert when == pytest.approx(ref["peak_time"], abs=1e-9)
        stops = sim.stop_times
        if math.isfinite(ref["stop"]):
            assert stops and stops[0] == pytest.approx(ref["stop"], abs=1e-9)
        else:
            assert not stops or stops[0] > 1.0


@pytest.mark.slow
def test_the_first_peak_falls_as_the_supply_slows_for_a_load_that_yields_and_rises_for_a_constant_demand() -> None:
    """The paper's rig (a throttle, which passes nothing at P_B = 0: a load that yields) showed no
    overshoot where the pump's pressure rose slowly (Sec. III.C.2, conclusion 4). Under the clamp
    model the first peak falls as tau grows, on the engine and on the integration alike; a load
    that draws its demand while the rotor waits (the cavity model) opens a void meanwhile, which
    the rotor then refills unloaded: its first peak rises with tau instead."""
    s = _system()
    for cavitation, sign in (("clamp", -1.0), ("cavity", 1.0)):
        engine = [_first_peak(simulate_stick_slip(_rising(s, tau), 1.0, cavitation, from_rest=True))[0] for tau in TAUS]
        reference = [_reference(s, tau, cavitation == "cavity", 1.0)["peak"] for tau in TAUS]
        for peaks in (engine, reference):
            assert all(sign * (later - earlier) > 0 for earlier, later in itertools.pairwise(peaks)), (cavitation, peaks)


def test_the_supply_rounds_to_its_set_value_and_the_engine_goes_on_as_for_a_constant_supply() -> None:
    """Once ``P_set - lag exp(-t/tau)`` rounds to P_set the lag is exactly 0, and every later phase
    is the constant supply's: a restart there is at the constant engine's start pressure."""
    s = _system()
    sim = simulate_stick_slip(_rising(s, 0.001), 1.0, "cavity", from_rest=True)
    late = [p for p in sim.phases if p.start > 0.05]
    assert late and all(p.system.supply_lag == 0.0 and p.system.supply_rate == 0.0 for p in late)
    restarts = [p for p in late if p.kind == SLIDE and p.speed == 0.0]
    assert restarts and all(p.pressure == s.start_pressure for p in restarts)


def test_the_first_rest_is_no_stop_and_the_void_grows_with_the_demand_while_the_rotor_waits() -> None:
    """The rest before breakaway holds P_B at 0 while a constant demand draws a void of ``Q t``."""
    s = _system()
    sim = simulate_stick_slip(_rising(s, 0.03), 0.5, "cavity", from_rest=True)
    first = sim.phases[0]
    assert first.kind == "stick" and first.held == "cavity" and first.start == 0.0
    assert sim.stop_times == [] or sim.stop_times[0] > sim.breakaway_time
    t_b = sim.breakaway_time
    assert float(sim.cavity_volume(np.array([t_b]))[0]) == pytest.approx(s.load_flow * t_b, rel=1e-12)
    speed, pressure, _ = sim.trace(np.array([0.5 * t_b]))
    assert speed[0] == 0.0 and pressure[0] == 0.0


def test_a_first_order_supply_is_refused_with_load_changes() -> None:
    from hydrocreep.errors import InputError

    with pytest.raises(InputError, match="from rest"):
        simulate_stick_slip(_rising(_system(), 0.03), 1.0, "cavity", load_steps=[(0.5, 1e-4)], from_rest=True)


@pytest.mark.parametrize("seed", range(40))
def test_the_zeros_of_a_sum_of_exponentials_are_every_sign_change_of_a_dense_scan(seed: int) -> None:
    """Random sums of up to three exponentials and a polynomial of degree up to 2 (scaled so that
    their zeros fall inside the window): every sign change of a scan of 200,001 points is found,
    each to 1e-9 s of the scan's bracket, and no other."""
    rng = np.random.default_rng(seed)
    n, degree = int(rng.integers(1, 4)), int(rng.integers(0, 3))
    rates = tuple(float(x) for x in rng.uniform(0.5, 20.0, n))
    f = ExponentialSum(tuple(float(x) for x in rng.normal(0, 1, degree + 1) * 0.1 ** np.arange(degree + 1)),
                       tuple(float(x) for x in rng.normal(0, 2, n)), rates)
    horizon = 10.0
    t = np.linspace(0.0, horizon, 200_001)
    v = f.evaluate(t)
    changes = np.nonzero(np.sign(v[1:]) * np.sign(v[:-1]) < 0)[0]
    found = f.zeros(horizon)
    assert len(found) == len(changes)
    for x, k in zip(found, changes):
        assert t[k] - 1e-9 <= x <= t[k + 1] + 1e-9


# --- through the spec and the command line ---------------------------------------------------

runner = CliRunner()
SWITCH_ON = REPO / "docs" / "rig" / "prototype-switch-on.yaml"


def _cli(*arguments: str) -> tuple[int, str]:
    result = runner.invoke(app, list(arguments))
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.stdout if "json" in arguments else result.output


def _with_supply(tmp_path: Path, extra: str) -> Path:
    path = tmp_path / "spec.yaml"
    path.write_text((CONFIGS / "prototype.yaml").read_text() + extra)
    return path


def test_judge_reports_each_points_switch_on_from_the_engine_and_its_json_validates(tmp_path: Path) -> None:
    """The JSON's ``switch_on`` is the exact engine's first start-up under the spec's supply. This
    spec gives its Coulomb torque T_c, so the rotor breaks away where the spec's start pressure
    (Eq. 12 at rest giving T_s - T_c at P_set), moved by ``(a/b) (P_set - P_A)`` as Eq. 14 moves
    it, falls to P_B = 0: ``t_b = tau ln(a P_set/(b P_B0))`` (docs/derivations.md section 25)."""
    code, text = _cli("judge", str(SWITCH_ON), "--format", "json")
    assert code in (0, 1), text
    document = json.loads(text)
    jsonschema.Draft202012Validator(output_schema()).validate(document)
    spec = load_spec(SWITCH_ON).spec
    for index, point in enumerate(document["points"]):
        s = SlideSystem.from_design(*spec.point_inputs(index))
        found = point["switch_on"]
        assert found["time_constant"] == 0.03 and found["not_given"] is None
        T_c, C_f = spec.transformer.coulomb_friction_torque, s.mechanical_loss
        start = (s.a * s.supply_pressure * (1 - C_f) - TWO_PI * (s.static_friction_torque - T_c)) / (s.b * (1 + C_f))
        expected = 0.03 * math.log(s.a * s.supply_pressure / (s.b * start))
        assert found["breakaway_time"] == pytest.approx(expected, abs=1e-12)
        assert found["first_peak_time"] > found["breakaway_time"] and found["overshoot"] > 0
        assert found["stops"] is False and found["first_stop_time"] is None

    # the same spec without its supply: the verdicts, margins and gate are the same, and no switch_on
    plain = tmp_path / "stepped.yaml"
    plain.write_text(SWITCH_ON.read_text().split("\nsupply:")[0] + "\n")
    _, without = _cli("judge", str(plain), "--format", "json")
    stepped = json.loads(without)["points"]
    for key in ("verdict", "passed", "margin", "margins", "lowest_stable_flow"):
        assert [p[key] for p in stepped] == [p[key] for p in document["points"]], key
    assert all("switch_on" not in p for p in stepped)


def test_judge_says_a_stall_at_switch_on_in_words(tmp_path: Path) -> None:
    """Under the cavity model the prototype's low-flow point stalls after its first peak at switch-on."""
    code, text = _cli("judge", str(_with_supply(tmp_path, "supply:\n  time_constant: 30 ms\n")))
    squeezed = " ".join(text.split())
    assert code in (0, 1)
    assert "low-flow: switched on with the supply's time constant 0.03 s, it breaks away at 0.05344 s" in squeezed
    assert "and stalls at" in squeezed


def test_simulate_runs_the_spec_s_supply_from_rest_on_the_exact_engine(tmp_path: Path) -> None:
    code, text = _cli("simulate", str(SWITCH_ON), "--point", "low-flow", "--format", "json")
    assert code == 0, text
    document = json.loads(text)
    jsonschema.Draft202012Validator(output_schema()).validate(document)
    notes = " ".join(document["summary"]["warnings"])
    assert "first-order lag" in notes and "breaks away at t = 0.0534415 s" in notes
    summary = document["summary"]
    assert summary["peak_time"] > 0.0534 and summary["stops"] == 0
    # the window is from switch-on: its only rest is the one before breakaway (the clamp stalls nowhere)
    assert summary["stick_fraction"] == pytest.approx(0.0534415 / 0.5, rel=1e-5)


@pytest.mark.parametrize(("arguments", "message"), [
    (["--model", "linear"], "simulated by the exact engine"),
    (["--from-steady"], "starts the machine at rest"),
    (["--step", "0.2 s: 10 L/min"], "starts the machine at rest"),
])
def test_simulate_refuses_what_the_first_order_supply_does_not_model(arguments: list[str], message: str) -> None:
    code, text = _cli("simulate", str(SWITCH_ON), "--point", "low-flow", *arguments)
    assert code == 2 and message in " ".join(text.split()), text


def test_a_throttle_load_with_a_first_order_supply_is_refused_with_its_line(tmp_path: Path) -> None:
    path = tmp_path / "spec.yaml"
    text = (CONFIGS / "paper-rig.yaml").read_text() + "supply:\n  time_constant: 30 ms\n"
    path.write_text(text)
    code, output = _cli("judge", str(path))
    line = text.splitlines().index("  time_constant: 30 ms") + 1
    assert code == 2 and f"{path}:{line}: supply.time_constant" in output and "throttle" in output, output


def test_the_api_judges_and_simulates_the_spec_s_supply() -> None:
    """Through the notebook API: ``hydrocreep.judge`` carries each point's switch-on, and
    ``hydrocreep.simulate`` the engine's run from rest, the same numbers as the engine called here."""
    import hydrocreep
    from hydrocreep.engines.switch_on import switch_on

    spec = load_spec(SWITCH_ON).spec
    judged = hydrocreep.judge(SWITCH_ON)
    system = SlideSystem.from_design(*spec.point_inputs(0))
    assert judged.switch_on[0] == switch_on(system, 0.03, spec.load.cavitation_model)
    run = hydrocreep.simulate(SWITCH_ON, point="low-flow", duration="0.5 s")
    direct = simulate_stick_slip(_rising(system, 0.03), 0.5, "clamp", from_rest=True)
    speed = np.asarray(run.trace.speed)
    assert speed[0] == 0.0 and float(np.max(speed)) <= _first_peak(direct)[0] * (1 + 1e-12)
    assert run.summary.peak_speed == pytest.approx(_first_peak(direct)[0], rel=1e-12)


# --- found by reading the change again --------------------------------------------------------


def test_a_time_constant_past_the_engines_window_is_refused_at_its_line(tmp_path: Path) -> None:
    """40 tau over 250,000 natural periods: a located refusal, exit 2 (a run of 40,000 s grew to 23 GB)."""
    path = tmp_path / "slow.yaml"
    text = SWITCH_ON.read_text().replace("time_constant: 30 ms", "time_constant: 1e6 s")
    path.write_text(text)
    code, output = _cli("judge", str(path))
    line = next(k for k, row in enumerate(text.splitlines(), 1) if "time_constant: 1e6 s" in row)
    squeezed = " ".join(output.split())
    assert code == 2 and f"{path}:{line}: supply.time_constant" in squeezed and "natural periods" in squeezed, output


def test_a_point_without_a_steady_speed_is_switched_on_without_a_division_by_zero(tmp_path: Path) -> None:
    """No leakage and no demand: omega_0 = 0, a slide's signals about 0 (the horizon's bound divided by it)."""
    text = (CONFIGS / "prototype.yaml").read_text().replace("leakage: 4.26e-9", "leakage: 0")
    text = text.replace("load_flow: 26 L/min", "load_flow: 0 L/min") + "supply:\n  time_constant: 30 ms\n"
    path = tmp_path / "still.yaml"
    path.write_text(text)
    for command in (["judge", str(path)], ["simulate", str(path), "--point", "low-flow"]):
        code, output = _cli(*command)
        assert code in (0, 1) and "internal error" not in output, output


def test_the_creep_period_under_a_rising_supply_is_the_cycle_at_the_set_pressure() -> None:
    """The cycles during the rise differ; the one reported is the first whose restart is at P_set,
    which is the constant supply's cycle (restart to restart) to rounding."""
    from hydrocreep.engines.response_metrics import response_metrics

    s = _system()
    rising = simulate_stick_slip(_rising(s, 0.3), 20.0, "cavity", from_rest=True)
    stepped = simulate_stick_slip(s, 1.0, "cavity")
    period = response_metrics(rising, s.steady_speed).creep_period
    assert period == pytest.approx(stepped.restart_times[0], rel=1e-12)
    restarts = rising.restart_times
    assert restarts[1] - restarts[0] != pytest.approx(period, rel=1e-3)   # a cycle of the rise is not it


def test_a_run_that_ends_before_the_breakaway_says_so_and_gives_no_start_up(tmp_path: Path) -> None:
    path = tmp_path / "slow.yaml"
    path.write_text(SWITCH_ON.read_text().replace("time_constant: 30 ms", "time_constant: 1 s"))
    code, text = _cli("simulate", str(path), "--point", "low-flow", "--duration", "0.5 s", "--format", "json")
    summary = json.loads(text)["summary"]
    assert code == 0 and summary["verdict"] == "no-breakaway"
    assert summary["peak_speed"] is None and summary["overshoot"] is None
    assert any("breaks it away at t = 1.78138 s" in note for note in summary["warnings"])


def test_a_breakaway_shift_is_refused_beside_the_spec_s_supply() -> None:
    run = next((REPO / "docs" / "rig").glob("*.csv"))
    code, text = _cli("simulate", str(SWITCH_ON), "--point", "low-flow", "--compare", str(run), "--breakaway-time", "auto")
    assert code == 2 and "supply.time_constant" in text and "leave --breakaway-time out" in " ".join(text.split()), text


def test_the_markdown_report_gives_each_points_switch_on_as_the_text_does() -> None:
    _, text = _cli("judge", str(SWITCH_ON))
    _, markdown = _cli("judge", str(SWITCH_ON), "--format", "markdown")
    assert "### Switch-on (the spec's first-order supply)" in markdown
    sentence = "low-flow: switched on with the supply's time constant 0.03 s, it breaks away at 0.05344 s"
    assert sentence in " ".join(text.split()) and f"BIT prototype, switched on / {sentence}" in markdown
    _, plain = _cli("judge", str(CONFIGS / "prototype.yaml"), "--format", "markdown")
    assert "Switch-on" not in plain


@pytest.mark.parametrize("command", [
    ["nameplate", "--supply-pressure", "10 MPa", "--swash-angle", "30 deg", "--rows", "2", "--fidelity", "linear"],
    ["sweep", "--param", "load_flow", "--values", "26 L/min", "--fidelity", "linear"],
    ["uncertainty", "--samples", "100", "--fidelity", "linear"],
], ids=["nameplate", "sweep", "uncertainty"])
def test_the_studies_say_they_rate_at_the_set_pressure_where_the_spec_has_a_supply(tmp_path: Path,
                                                                                   command: list[str]) -> None:
    """nameplate, sweep and uncertainty do not model the rise: each says so on stderr (the
    report on stdout stays a document), naming the time constant and what it rates at the set
    pressure; without ``supply:`` it says nothing of it."""
    plain = CONFIGS / "prototype-tolerances.yaml"
    with_supply = tmp_path / "spec.yaml"
    with_supply.write_text(plain.read_text() + "supply:\n  time_constant: 30 ms\n")
    (tmp_path / "prototype.yaml").write_text((CONFIGS / "prototype.yaml").read_text())   # the spec it extends
    for path, noted in ((with_supply, True), (plain, False)):
        result = runner.invoke(app, [command[0], str(path), *command[1:], "--format", "json"])
        assert result.exit_code == 0, result.output
        json.loads(result.stdout)
        said = " ".join(result.stderr.split())
        assert (f"is not modelled by {command[0]}, which takes" in said) is noted, said
        assert ("time constant 0.03 s" in said and "at the set supply pressure" in said) is noted


@pytest.mark.parametrize("command", [
    ["nameplate", "--supply-pressure", "10 MPa..8", "--fidelity", "linear"],
    ["sweep", "--param", "load_flow", "--range", "26:40 L/min", "--fidelity", "linear"],
    ["uncertainty", "--samples", "100", "--fidelity", "linear"],
], ids=["nameplate", "sweep", "uncertainty"])
def test_a_study_refused_says_nothing_of_what_it_would_have_rated(command: list[str]) -> None:
    """A study refused with exit 2 (a range it cannot read; a spec without tolerances for
    uncertainty) rated nothing: its stderr is the refusal alone, not also the note that it rated
    at the set supply pressure."""
    result = runner.invoke(app, [command[0], str(SWITCH_ON), *command[1:]])
    assert result.exit_code == 2, result.output
    said = " ".join(result.stderr.split())
    assert "is not modelled by" not in said, said

"""A back (charge) pressure P_T at port T (docs/derivations.md, section 24), against an
independent integration.

The reference below integrates the stick-slip model with scipy's ``solve_ivp`` (DOP853, rtol 1e-12)
in the spec's own pressures, written from the physics alone and not from hydrocreep's code:
each port's torque is its pressure difference to the tank times its displacement (Eq. 2-3), the
Coulomb friction of Eq. 4 is loaded by the same differences, port B leaks to the tank (Eq. 8:
``C_s b (P_B - P_T)/(2 pi mu)``), and the oil cavitates where P_B itself reaches 0. In the
cavity P_B = 0, the rotor obeys Eq. 12 there and the void grows by the demand plus the leakage
at P_B = 0 (negative: the tank refills port B) less the rotor's delivery.

Tolerances: the exact engine is closed-form (roots to ~1e-13 s) and the reference is integrated
to rtol 1e-12, so times and volumes agree to about 1e-9 relative; 1e-7 leaves room for the
accumulation over a few phases, while leaving P_T out of the floor or the leakage moves them by
1-30 % (the table of the cavity's start times: 1.18 ms at P_T = 0, 2.70 ms at 1 MPa).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from reference_machine import Machine

runner = CliRunner()
TWO_PI = 2.0 * math.pi


def reference(m: Machine, P_T: float, duration: float) -> dict[str, list[float]]:
    """Stop, refill and restart times and the largest void of each cavity with tank pressure ``P_T``
    (``m.P_A`` the supply on the same scale)."""
    a, b = m.displacements
    bV0 = m.beta * m.V0

    def torque(omega: float, P_B: float) -> float:       # Eq. 12 with Eq. 4, 5 in differences to the tank
        return (a * (m.P_A - P_T) * (1 - m.C_f) - b * (P_B - P_T) * (1 + m.C_f) - m.C_d * m.mu * omega * (a + b)) / TWO_PI

    def leakage(P_B: float) -> float:                     # Eq. 8: port B to the tank
        return m.C_s * b * (P_B - P_T) / (TWO_PI * m.mu)

    impulse = m.T_s - m.T_c                                # T_c given (2 N*m)
    start = P_T + (a * (m.P_A - P_T) * (1 - m.C_f) - TWO_PI * impulse) / (b * (1 + m.C_f))   # J omega'(0) = impulse

    def slide(_: float, y: np.ndarray) -> list[float]:
        return [torque(y[0], y[1]) / m.J, (y[0] * b / TWO_PI - leakage(y[1]) - m.Q_B) / bV0]

    def cavity(_: float, y: np.ndarray) -> list[float]:
        return [torque(y[0], 0.0) / m.J, m.Q_B + leakage(0.0) - y[0] * b / TWO_PI]

    def stick(_: float, y: np.ndarray) -> list[float]:
        return [(-leakage(y[0]) - m.Q_B) / bV0]

    def terminal(f, direction):
        f.terminal, f.direction = True, direction
        return f

    stops = terminal(lambda t, y: y[0], -1)
    cavitates = terminal(lambda t, y: y[1], -1)
    refills = terminal(lambda t, y: y[1], -1)
    widest = lambda t, y: cavity(t, y)[1]  # noqa: E731 - dV_c/dt = 0
    widest.direction = -1
    restarts = terminal(lambda t, y: y[0] - start, -1)
    found: dict[str, list[float]] = {"stops": [], "refills": [], "voids": [], "restarts": [], "cavities": []}
    t, mode, state = 0.0, "slide", [0.0, start]
    while t < duration:
        if mode == "slide":
            sol = solve_ivp(slide, (t, duration), state, events=[stops, cavitates], method="DOP853", rtol=1e-12,
                            atol=[1e-10, 1e-4])
            if sol.status != 1:
                break
            if sol.t_events[0].size:
                t, mode, state = float(sol.t_events[0][0]), "stick", [float(sol.y_events[0][0][1])]
                found["stops"].append(t)
            else:
                t, mode, state = float(sol.t_events[1][0]), "cavity", [float(sol.y_events[1][0][0]), 0.0]
                found["cavities"].append(t)
        elif mode == "cavity":
            sol = solve_ivp(cavity, (t, duration), state, events=[refills, widest], method="DOP853", rtol=1e-12,
                            atol=[1e-10, 1e-16])
            found["voids"] += [float(y[1]) for y in sol.y_events[1]]
            if sol.status != 1:
                break
            t, mode, state = float(sol.t_events[0][0]), "slide", [float(sol.y_events[0][0][0]), 0.0]
            found["refills"].append(t)
        else:
            sol = solve_ivp(stick, (t, duration), state, events=[restarts], method="DOP853", rtol=1e-12, atol=[1e-4])
            if sol.status != 1:
                break
            t, mode, state = float(sol.t_events[0][0]), "slide", [0.0, start]
            found["restarts"].append(t)
    return found


def system(m: Machine, P_T: float):
    from hydrocreep.engines.exact import SlideSystem

    transformer, fluid, conditions = m.inputs()
    return SlideSystem.from_design(transformer, fluid, dataclasses.replace(conditions, tank_pressure=P_T))


@pytest.mark.parametrize("P_T", [1e6, 3e6])
def test_the_exact_engine_follows_the_integration_with_a_back_pressure(P_T: float) -> None:
    from hydrocreep.engines.exact import simulate_stick_slip

    m = Machine(P_A=10e6 + P_T)
    ref = reference(m, P_T, 0.2)
    run = simulate_stick_slip(system(m, P_T), 0.2, "cavity")
    cavities = [p for p in run.phases if p.kind == "cavity" and p.start < 0.2]
    assert len(ref["stops"]) >= 2 and len(ref["refills"]) >= 2      # the run has stops and cavities to compare
    assert run.stop_times[:2] == pytest.approx(ref["stops"][:2], rel=1e-7)
    assert run.restart_times[:1] == pytest.approx(ref["restarts"][:1], rel=1e-7)
    assert [p.start for p in cavities][:2] == pytest.approx(ref["cavities"][:2], rel=1e-7)
    assert [p.end for p in cavities][:2] == pytest.approx(ref["refills"][:2], rel=1e-7)
    assert [p.largest_cavity for p in cavities][:2] == pytest.approx(ref["voids"][:2], rel=1e-7)
    # the engine's pressures are relative to the tank: a cavity holds P_B at -P_T
    _, pressure, _ = run.trace(np.array([0.5 * (cavities[0].start + cavities[0].end)]))
    assert pressure[0] == -P_T


def test_the_numerical_engine_follows_the_integration_with_a_back_pressure() -> None:
    """The averaged numerical engine (rtol 1e-10) against the same reference: 1e-6 relative."""
    from hydrocreep.engines.numerical import simulate_numerically

    P_T = 1e6
    m = Machine(P_A=10e6 + P_T)
    ref = reference(m, P_T, 0.1)
    run = simulate_numerically(system(m, P_T), 0.1, cavitation="cavity")
    assert run.stop_times[:1] == pytest.approx(ref["stops"][:1], rel=1e-6)
    assert run.largest_cavity == pytest.approx(max(ref["voids"]), rel=1e-6)


def test_the_batched_engine_stops_where_the_scalar_one_does_with_a_back_pressure() -> None:
    """The judge's batched engine against the scalar engine (the same closed forms): 1e-12."""
    from hydrocreep.engines.exact import simulate_stick_slip
    from hydrocreep.engines.exact_batch import SlideSystems, cavitation_codes, start_up_stops

    systems = [system(Machine(P_A=10e6 + P_T, Q_B=flow / 60000), P_T) for P_T in (0.0, 1e6, 3e6)
               for flow in (26.0, 34.0)]
    batch = SlideSystems.of(systems)
    codes = cavitation_codes("cavity", len(systems))
    stops = start_up_stops(batch, np.full(len(systems), 0.2), codes)
    scalar = [bool(simulate_stick_slip(s, 0.2, "cavity", until_stop=True).stop_times) for s in systems]
    assert list(stops) == scalar
    assert any(scalar) and not all(scalar)   # the set has both outcomes, so the comparison can fail


def test_the_shift_identity_holds_where_no_cavity_is_reached() -> None:
    """P_T = p with P_A + p is the design at P_T = 0 where the load pressure never reaches the
    floor (cavitation ignored, the paper's linear model): the same speeds, and load pressures
    relative to the tank the same. 1e-9 relative: P_A + p - p rounds at 1e-16 of P_A, which the
    closed forms carry into the speed at that order."""
    from hydrocreep.engines.exact import simulate_stick_slip
    from hydrocreep.model.assessment import assess_points

    m0, p = Machine(), 2.5e6
    mp = Machine(P_A=m0.P_A + p)
    times = np.linspace(0.0, 0.2, 2001)
    base = simulate_stick_slip(system(m0, 0.0), 0.2, "ignore").trace(times)
    shifted = simulate_stick_slip(system(mp, p), 0.2, "ignore").trace(times)
    assert shifted[0] == pytest.approx(base[0], rel=1e-9, abs=1e-9)
    assert shifted[1] == pytest.approx(base[1], rel=1e-9, abs=1e-3)
    transformer, fluid, conditions = m0.inputs()
    a0 = assess_points(transformer, fluid, conditions)
    ap = assess_points(transformer, fluid, dataclasses.replace(conditions, supply_pressure=mp.P_A, tank_pressure=p))
    for name in ("creep_index", "margin", "steady_speed", "lowest_stable_flow", "breakaway_pressure_B"):
        assert float(getattr(ap, name)) == pytest.approx(float(getattr(a0, name)), rel=1e-9)


def test_the_rotor_breaks_away_against_the_cavitation_floor_not_the_tank() -> None:
    """A supply too low to break away with port B at tank pressure still breaks it away with P_B
    down at 0 on the spec's scale: there the tank port's P_T pushes port B's pistons. By hand,
    Eq. 14 in differences to the tank: the rotor breaks away where a (P_A - P_T) - b (P_B - P_T) =
    2 pi T_s, P_B0 = P_T + (a (P_A - P_T) - 2 pi T_s)/b, which is above 0 for these numbers."""
    from hydrocreep.model.assessment import assess_points

    m = Machine()
    a, b = m.displacements
    P_T = 1e6
    P_A = P_T + 0.9 * TWO_PI * m.T_s / a          # 10 % short of breaking away against P_B = P_T
    P_B0 = P_T + (a * (P_A - P_T) - TWO_PI * m.T_s) / b
    assert 0.0 < P_B0 < P_T
    transformer, fluid, conditions = m.inputs()
    judged = assess_points(transformer, fluid, dataclasses.replace(conditions, supply_pressure=P_A, tank_pressure=P_T))
    assert str(judged.verdicts()) != "no-breakaway"
    assert float(judged.breakaway_pressure_B) == pytest.approx(P_B0 - P_T, rel=1e-12)   # relative to the tank
    without = assess_points(transformer, fluid, dataclasses.replace(conditions, supply_pressure=P_A - P_T))
    assert str(without.verdicts()) == "no-breakaway"


def _with_tank(tmp_path: Path, tank: str, extra: str = "") -> Path:
    text = (CONFIGS / "prototype.yaml").read_text()
    text = text.replace("load_flow: 26 L/min}", f"load_flow: 26 L/min, tank_pressure: {tank}}}")
    spec = tmp_path / "tank.yaml"
    spec.write_text(text + extra)
    return spec


@pytest.mark.slow
def test_a_zero_tank_pressure_judges_as_none(tmp_path: Path) -> None:
    """``tank_pressure: 0 MPa`` written out is the spec without it: the same JSON, bit for bit
    (but the spec's path), at the nonlinear fidelity."""
    plain = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "--fidelity", "nonlinear", "--format", "json"])
    zero = runner.invoke(app, ["judge", str(_with_tank(tmp_path, "0 MPa")), "--fidelity", "nonlinear", "--format", "json"])
    assert plain.exit_code == zero.exit_code == 1
    first, second = json.loads(plain.stdout), json.loads(zero.stdout)
    for document in (first, second):
        for point in document["points"]:
            for key in ("file", "project_file", "tank_pressure"):
                point.pop(key, None)
    assert second["points"] and first == second


def test_a_tank_pressure_moves_the_nonlinear_margin(tmp_path: Path) -> None:
    """At 1.5 MPa of back pressure (the supply raised with it) the cavity starts later, so the
    exact engine's margin at the low-flow point differs from the design without one, while the
    closed form's (which ignores cavitation) is the same to 1e-9."""
    import jsonschema

    from hydrocreep.report.envelope import output_schema

    documents = {}

    def margins(spec: Path, fidelity: str) -> float:
        result = runner.invoke(app, ["judge", str(spec), "--fidelity", fidelity, "--format", "json"])
        assert result.exit_code in (0, 1), result.output
        document = json.loads(result.stdout)
        jsonschema.Draft202012Validator(output_schema()).validate(document)
        documents[spec.name, fidelity] = document
        return float(document["points"][0]["margin"])

    raised = (CONFIGS / "prototype.yaml").read_text().replace(
        "supply_pressure: 10 MPa, load_flow: 26 L/min}", "supply_pressure: 11.5 MPa, load_flow: 26 L/min, "
        "tank_pressure: 1.5 MPa}")
    spec = tmp_path / "raised.yaml"
    spec.write_text(raised)
    assert margins(spec, "linear") == pytest.approx(margins(CONFIGS / "prototype.yaml", "linear"), rel=1e-9)
    assert margins(spec, "nonlinear") != pytest.approx(margins(CONFIGS / "prototype.yaml", "nonlinear"), rel=1e-3)
    # the JSON gives the load pressures on the spec's scale, P_T above those without a back pressure
    shifted, plain = (documents[name, "linear"]["points"][0] for name in ("raised.yaml", "prototype.yaml"))
    assert shifted["tank_pressure"] == 1.5e6 and "tank_pressure" not in plain
    for name in ("steady_load_pressure", "breakaway_pressure_B", "startup_min_load_pressure"):
        assert shifted[name] == pytest.approx(plain[name] + 1.5e6, rel=1e-9)


def test_the_piston_engine_refuses_a_tank_pressure(tmp_path: Path) -> None:
    """Refused at the line of the point's tank pressure, and the rest of a folder judged."""
    spec = _with_tank(tmp_path, "1 MPa")
    result = runner.invoke(app, ["judge", str(spec), "--fidelity", "piston"])
    assert result.exit_code == 2
    line = next(n for n, text in enumerate(spec.read_text().splitlines(), start=1) if "tank_pressure" in text)
    assert f"tank.yaml:{line}: operating_points[0].tank_pressure: a tank pressure" in result.output
    assert "discrete pistons" in result.output and "Traceback" not in result.output


def test_a_throttle_load_refuses_a_tank_pressure(tmp_path: Path) -> None:
    spec = _with_tank(tmp_path, "1 MPa", "load: {type: throttle, coefficient: 1e-7 m^3/s/Pa^0.5}\n")
    result = runner.invoke(app, ["judge", str(spec), "--fidelity", "linear"])
    assert result.exit_code == 2
    assert "operating_points[0].tank_pressure" in result.output and "throttle" in result.output


def test_a_negative_tank_pressure_is_refused_with_its_field(tmp_path: Path) -> None:
    result = runner.invoke(app, ["judge", str(_with_tank(tmp_path, "-1 MPa")), "--fidelity", "linear"])
    assert result.exit_code == 2
    assert "tank_pressure" in result.output and "Traceback" not in result.output


def test_simulate_takes_the_tank_pressure_of_the_spec_and_says_what_its_pressures_are(tmp_path: Path) -> None:
    """``simulate`` on a spec point with 1 MPa of back pressure (the supply raised with it) stops
    when the reference does, its cavity holds P_B at -1 MPa relative to the tank, and it says so."""
    text = (CONFIGS / "prototype.yaml").read_text().replace(
        "supply_pressure: 10 MPa, load_flow: 26 L/min}", "supply_pressure: 11 MPa, load_flow: 26 L/min, "
        "tank_pressure: 1 MPa}")
    spec = tmp_path / "tank.yaml"
    spec.write_text(text)
    result = runner.invoke(app, ["simulate", str(spec), "--duration", "0.2 s", "--format", "json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)["summary"]
    ref = reference(Machine(P_A=11e6), 1e6, 0.2)
    assert summary["stops"] == len(ref["stops"])
    assert summary["min_load_pressure"] == pytest.approx(-1e6, rel=1e-12)
    assert any("relative to the tank pressure" in note for note in summary["warnings"])


def test_the_step_down_floor_cavitates_at_the_floor_not_at_the_tank() -> None:
    """The closed-form step down from 40 L/min takes the load pressure 1.17 MPa below the tank
    (its lowest P_B, the same with and without a back pressure by the shift): with the tank at 0
    that is a cavity and the closed form does not hold; 3 MPa of back pressure leaves the oil
    1.8 MPa above its floor, so the floor is reported, the same flow as the step's own closed form
    (Eq. 17 at the floor speed, which the shift leaves as it is)."""
    from hydrocreep.engines.load_changes import step_down_floor
    from hydrocreep.model.assessment import assess_points

    found = {}
    for P_T in (0.0, 3e6):
        transformer, fluid, conditions = Machine(Q_B=40 / 60000, P_A=10e6 + P_T).inputs()
        conditions = dataclasses.replace(conditions, tank_pressure=P_T)
        found[P_T] = step_down_floor(assess_points(transformer, fluid, conditions), transformer, fluid, conditions)
    assert float(found[0.0].lowest_load_pressure) == pytest.approx(float(found[3e6].lowest_load_pressure), rel=1e-9)
    assert -3e6 < float(found[3e6].lowest_load_pressure) < 0.0
    assert str(found[0.0].reason) == "cavitates" and str(found[3e6].reason) == ""
    transformer, fluid, conditions = Machine(Q_B=26 / 60000).inputs()   # a step that stays above the tank
    plain = step_down_floor(assess_points(transformer, fluid, conditions), transformer, fluid, conditions)
    assert str(plain.reason) == ""


def test_the_nameplate_refuses_a_tank_pressure_it_would_not_rate_with(tmp_path: Path) -> None:
    """Refused at the file, line and field of the tank pressure (the first point's)."""
    spec = _with_tank(tmp_path, "1 MPa")
    result = runner.invoke(app, ["nameplate", str(spec)])
    assert result.exit_code == 2
    line = next(n for n, text in enumerate(spec.read_text().splitlines(), start=1) if "tank_pressure" in text)
    assert f"tank.yaml:{line}: operating_points[0].tank_pressure: the nameplate rates" in result.output
    assert "Traceback" not in result.output


@pytest.mark.parametrize("tank", ["10 MPa", "12 MPa"])
def test_a_supply_at_or_below_the_tank_pressure_is_refused_at_its_line(tmp_path: Path, tank: str) -> None:
    """Only P_A - P_T drives the rotor (Eq. 2-3 with V_A + V_B + V_T = 0, docs/derivations.md
    section 24): at P_A <= P_T port A does no work, and the point, whose supply is 10 MPa, is no
    operating point of a transformer: refused with exit 2 at the line of its tank_pressure, by the
    command line and by the library."""
    from hydrocreep.errors import InputError
    from hydrocreep.model.design import OperatingConditions
    from hydrocreep.model.validity import require_valid
    from hydrocreep.specfile.loader import load_spec

    spec = _with_tank(tmp_path, tank)
    result = runner.invoke(app, ["judge", str(spec)])
    assert result.exit_code == 2
    line = next(n for n, text in enumerate(spec.read_text().splitlines(), start=1) if "tank_pressure" in text)
    assert f"tank.yaml:{line}: operating_points[0].tank_pressure: {tank} is not below the supply pressure 10 MPa" in result.output
    transformer, fluid, _ = load_spec(CONFIGS / "prototype.yaml").spec.point_inputs(0)
    with pytest.raises(InputError, match="the supply must be above the tank pressure"):
        require_valid(transformer, fluid, OperatingConditions(0.5, 10e6, 4e-4, tank_pressure=float(tank.split()[0]) * 1e6))

"""``simulate --supply-trace``: a start-up under a measured supply pressure P_A(t).

The reference is an integration written here with scipy's ``solve_ivp`` (LSODA, ODEPACK's
Adams/BDF multistep method, unlike the engine's one-step DOP853; not Radau, whose Newton
iteration stalls at a throttle's sqrt(P_B), of infinite slope at P_B = 0) and its events: the stuck rotor's load pressure by
Eq. 10 with omega = 0, the breakaway where ``a P_A - b P_B = 2 pi T_s`` (Eq. 14), then the
rotor by Eq. 12 (with Eq. 4 and 5) and port B by Eq. 10, P_A from ``np.interp`` over the
samples written to the CSV. The machine is the paper's rig (configs/paper-rig.yaml, point
run-26: a throttle load); its constants are read from the spec's SI inputs.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from typer.testing import CliRunner

import hydrocreep
from conftest import CONFIGS
from hydrocreep.cli.app import app
from hydrocreep.engines.exact import SlideSystem
from hydrocreep.engines.numerical import Load, simulate_numerically
from hydrocreep.model.modes import Cavitation, LoadModel
from hydrocreep.model.supply import SupplyTrace
from hydrocreep.report.envelope import output_schema
from hydrocreep.specfile.loader import load_spec

runner = CliRunner()
SPEC = CONFIGS / "paper-rig.yaml"
TWO_PI = 2.0 * math.pi
#: The rig's set supply pressure [Pa] (configs/paper-rig.yaml).
P_SET = 20e6


def machine(path: Path = SPEC) -> tuple[SlideSystem, float | None]:
    """The constants (SI) of the first point of ``path`` and its throttle coefficient K
    [m^3/s/Pa^0.5] (None: a constant-flow load)."""
    spec = load_spec(path).spec
    throttle = float(spec.load.throttle_coefficient) if spec.load.type == "throttle" else None
    return SlideSystem.from_design(*spec.point_inputs(0)), throttle


def write_supply(path: Path, times: np.ndarray, pressures: np.ndarray, load_pressure: float | None = None) -> Path:
    """A run with a time and a supply-pressure column (MPa, to 17 digits), and a load pressure
    at its first sample only where one is given (a rig's P_B channel is constant here)."""
    header = "t [s],P_A [MPa]" + (",P_B [MPa]" if load_pressure is not None else "")
    rows = [f"{t!r},{p / 1e6!r}" + (f",{load_pressure / 1e6!r}" if load_pressure is not None else "")
            for t, p in zip(times.tolist(), pressures.tolist())]
    path.write_text("\n".join([header, *rows]) + "\n", encoding="utf-8")
    return path


def first_order(tau: float, end: float = 0.3, count: int = 601) -> tuple[np.ndarray, np.ndarray]:
    """A pump's first-order rise P_A = P_set (1 - exp(-t/tau)), sampled every 0.5 ms."""
    times = np.linspace(0.0, end, count)
    return times, P_SET * (1.0 - np.exp(-times / tau))


def reference(times: np.ndarray, pressures: np.ndarray, end: float, rest: float = 0.0,
              path: Path = SPEC) -> tuple[float, Any]:
    """(breakaway time [s], dense solution of (omega, P_B) from it) of the machine of ``path``
    under P_A(t) = np.interp(t, times, pressures), the rotor at rest at t = 0 with P_B = ``rest``;
    it must not stop again before ``end`` (asserted: the comparison is of one start-up), and a
    constant-flow load's P_B must stay above 0 while it rests (asserted: no cavitation model is
    written here); its slide ends where P_B reaches 0 (the solution's ``t_max``)."""
    s, K = machine(path)
    a, b, J, beta_V0 = s.a, s.b, s.rotor_inertia, s.compressibility * s.fluid_volume
    mu, C_f, C_d, C_s, T_s = s.viscosity, s.mechanical_loss, s.viscous_loss, s.leakage_coefficient, s.static_friction_torque

    def P_A(t: float) -> float:
        return float(np.interp(t, times, pressures))

    def throttle(P_B: float) -> float:       # the load's flow Q_B: a throttle's, or the constant demand
        return s.load_flow if K is None else K * math.sqrt(max(P_B, 0.0))

    def drained(t: float, y: list[float]) -> float:
        return y[-1]

    drained.terminal, drained.direction = True, -1  # type: ignore[attr-defined]
    watch = [drained] if K is None else []

    def stuck(t: float, y: list[float]) -> list[float]:      # Eq. 10, omega = 0
        return [(-C_s * b * y[0] / (TWO_PI * mu) - throttle(y[0])) / beta_V0]

    def balance(t: float, y: list[float]) -> float:           # Eq. 14 under P_A(t)
        return a * P_A(t) - b * y[0] - TWO_PI * T_s

    balance.terminal, balance.direction = True, 1  # type: ignore[attr-defined]
    spacing = float(np.min(np.diff(times)))
    if balance(0.0, [rest]) >= 0.0:
        breakaway = 0.0
    else:
        rest_phase = solve_ivp(stuck, (0.0, end), [rest], method="LSODA", rtol=1e-12, atol=[1e-6],
                               events=[balance, *watch], max_step=spacing)
        assert rest_phase.t_events[0].size == 1, "no breakaway, or P_B reached 0 at rest"
        breakaway, rest = float(rest_phase.t_events[0][0]), float(rest_phase.y_events[0][0][0])

    def sliding(t: float, y: list[float]) -> list[float]:     # Eq. 12 (Eq. 4, 5) and Eq. 10
        omega, P_B = y
        driving = (a * P_A(t) - b * P_B) / TWO_PI
        coulomb = C_f * (a * P_A(t) + b * P_B) / TWO_PI
        viscous = C_d * mu * omega * (a + b) / TWO_PI
        flow = omega * b / TWO_PI - C_s * b * P_B / (TWO_PI * mu) - throttle(P_B)
        return [(driving - coulomb - viscous) / J, flow / beta_V0]

    def stops(t: float, y: list[float]) -> float:
        return y[0]

    stops.terminal, stops.direction = True, -1  # type: ignore[attr-defined]
    slide = solve_ivp(sliding, (breakaway, end), [0.0, rest], method="LSODA", rtol=1e-11, atol=[1e-8, 1e-3],
                      events=[stops, *watch], dense_output=True, max_step=spacing)
    assert slide.status == 0 or (K is None and slide.t_events[1].size == 1), "the reference start-up stops"
    return breakaway, slide.sol


def engine(times: np.ndarray, pressures: np.ndarray, end: float, rest: float = 0.0,  # type: ignore[no-untyped-def]
           path: Path = SPEC):
    s, K = machine(path)
    load = Load() if K is None else Load(LoadModel.THROTTLE, K)
    return simulate_numerically(s, end, load=load, cavitation=Cavitation.CAVITY, supply=SupplyTrace.of(times, pressures),
                                rest_pressure=rest)


@pytest.mark.parametrize("shape", ["ramp", "first-order"])
def test_the_engine_follows_an_independent_integration_under_a_rising_supply(shape: str) -> None:
    # a slow ramp to P_set over 150 ms (breakaway on the ramp), or a first-order rise, tau = 30 ms
    if shape == "ramp":
        times = np.linspace(0.0, 0.3, 301)
        pressures = P_SET * np.minimum(times / 0.15, 1.0)
    else:
        times, pressures = first_order(0.03)
    end = 0.3
    breakaway, solution = reference(times, pressures, end)
    result = engine(times, pressures, end)
    # both locate the root of the same piecewise-linear balance to their tolerances (rtol 1e-10
    # to 1e-12): 1e-9 s is a millionth of the breakaway time, far under a sample's 0.5-1 ms
    assert result.breakaway_time == pytest.approx(breakaway, abs=1e-9)
    assert result.breakaway_time > 1e-3   # a real wait at rest, not a start at breakaway
    moving = result.time > breakaway + 1e-6
    omega, P_B = solution(result.time[moving])
    peak = float(np.max(omega))
    # two integrations at rtol 1e-10/1e-11 over ~30 periods drift apart by far less than this:
    # 1e-6 of the peak speed (0.1 mrad/s) and 1e-6 of the set pressure (20 Pa)
    assert np.max(np.abs(result.speed[moving] - omega)) <= 1e-6 * peak
    assert np.max(np.abs(result.pressure[moving] - P_B)) <= 1e-6 * P_SET
    resting = result.time < breakaway
    assert np.all(result.speed[resting] == 0.0)


def test_the_first_peak_falls_as_the_supply_rises_more_slowly() -> None:
    # the paper's observation (Sec. III.C.2, conclusion 4): a pump that reaches its set pressure
    # slowly gives a start-up with less overshoot; each peak also checked against the reference
    peaks = []
    for tau in (0.01, 0.03, 0.1):
        times, pressures = first_order(tau, end=0.4, count=801)
        result = engine(times, pressures, 0.4)
        _, solution = reference(times, pressures, 0.4)
        moving = result.time > result.breakaway_time + 1e-6
        peak = float(np.max(result.speed))
        # the reference at the engine's own points (the same sampling of the peak), as above
        assert peak == pytest.approx(float(np.max(solution(result.time[moving])[0])), rel=1e-6)
        peaks.append(peak)
    assert peaks[0] > peaks[1] > peaks[2]
    assert peaks[0] - peaks[2] > 0.2 * peaks[0]   # not a rounding: tens of percent


def test_a_step_from_the_ideal_start_reproduces_the_ideal_engine() -> None:
    # tau -> 0 with P_B already at the breakaway balance (Eq. 14): the ideal engine's start state
    s, K = machine()
    ideal = simulate_numerically(s, 0.3, load=Load(LoadModel.THROTTLE, K))
    times = np.array([0.0, 0.3])
    stepped = engine(times, np.full(2, s.supply_pressure), 0.3, rest=s.start_pressure)
    assert stepped.breakaway_time == pytest.approx(0.0, abs=1e-12)
    # the same equations from the same state: the first peaks agree to the integrator's tolerance
    assert float(np.max(stepped.speed)) == pytest.approx(float(np.max(ideal.speed)), rel=1e-8)


def test_a_step_from_an_empty_load_line_overshoots_more_than_the_ideal_start() -> None:
    # the rotor at rest with P_B = 0 (a throttle) breaks away at once under a step of P_A, with the
    # whole a P_A - 2 pi T_s in excess: a larger impulse than the ideal start's (Eq. 14)
    s, K = machine()
    ideal = float(np.max(simulate_numerically(s, 0.3, load=Load(LoadModel.THROTTLE, K)).speed))
    times = np.array([0.0, 0.3])
    pressures = np.full(2, P_SET)
    breakaway, solution = reference(times, pressures, 0.3)
    stepped = engine(times, pressures, 0.3)
    assert breakaway == 0.0 and stepped.breakaway_time == 0.0
    peak = float(np.max(stepped.speed))
    assert peak == pytest.approx(float(np.max(solution(stepped.time[stepped.time > 0.0])[0])), rel=1e-6)
    assert peak > 1.1 * ideal


def _cli(*arguments: str) -> tuple[int, str]:
    result = runner.invoke(app, ["simulate", *arguments])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.output


def test_the_cli_says_the_supply_was_the_runs_and_its_json_validates(tmp_path: Path) -> None:
    times, pressures = first_order(0.03)
    run = write_supply(tmp_path / "pump.csv", times, pressures)
    code, text = _cli(str(SPEC), "--supply-trace", str(run))
    assert code in (0, 1), text
    squeezed = " ".join(text.split())
    assert "from the supply run's first sample" in squeezed
    assert f"P_A measured, from {run}" in squeezed and "t = 0 is its first sample" in squeezed
    assert "broke away at" in squeezed
    code, text = _cli(str(SPEC), "--supply-trace", str(run), "--format", "json")
    document = json.loads(text)
    validator = jsonschema.Draft202012Validator(output_schema())
    validator.validate(document)
    supply = document["supply"]
    assert supply["file"] == str(run) and supply["time_origin"] == "first sample"
    assert supply["highest_supply_pressure"] == pytest.approx(float(pressures[-1]), rel=1e-12)
    assert supply["rest_load_pressure"] == 0.0 and supply["rest_load_pressure_measured"] is False
    assert supply["breakaway_time"] == pytest.approx(reference(times, pressures, 0.3)[0], abs=1e-9)
    assert document["summary"]["duration"] == pytest.approx(0.3)   # the run's length by default
    assert {"lowest_supply_pressure", "rest_load_pressure"} <= set(document["units"])
    without = json.loads(_cli(str(SPEC), "--format", "json")[1])
    assert "supply" not in without and "rest_load_pressure" not in without["units"]


def test_a_measured_load_pressure_starts_the_rotor_there(tmp_path: Path) -> None:
    times, pressures = first_order(0.03)
    run = write_supply(tmp_path / "pump.csv", times, pressures, load_pressure=2e6)
    document = json.loads(_cli(str(SPEC), "--supply-trace", str(run), "--format", "json")[1])
    assert document["supply"]["rest_load_pressure"] == pytest.approx(2e6)
    assert document["supply"]["rest_load_pressure_measured"] is True
    assert document["supply"]["breakaway_time"] == pytest.approx(reference(times, pressures, 0.3, 2e6)[0], abs=1e-9)


def test_compare_of_the_same_run_needs_no_breakaway_shift(tmp_path: Path) -> None:
    # a run on a file axis that starts at 2 s: both the supply and the comparison start there
    times, pressures = first_order(0.03)
    result = engine(times, pressures, 0.3)
    order = np.argsort(result.time, kind="stable")
    speed = np.interp(times, result.time[order], result.speed[order])
    rows = [f"{t + 2.0!r},{p / 1e6!r},{w * 60 / TWO_PI!r}" for t, p, w in zip(times.tolist(), pressures.tolist(), speed.tolist())]
    run = tmp_path / "rig.csv"
    run.write_text("\n".join(["t [s],P_A [MPa],speed [rpm]", *rows]) + "\n", encoding="utf-8")
    code, text = _cli(str(SPEC), "--supply-trace", str(run), "--compare", str(run), "--format", "json")
    assert code in (0, 1), text
    document = json.loads(text)
    assert document["supply"]["first_sample_time"] == pytest.approx(2.0)
    # the run is the engine's own speed at its samples: on one time axis the errors vanish, up to
    # the sampled speed's interpolation (a shifted axis would err by hundreds of rpm)
    assert document["comparison"]["rms_speed"] < 1e-3 * float(np.max(speed))


@pytest.mark.parametrize(("header", "rows", "message"), [
    ("t [s],speed [rpm]", ["0,0", "0.1,0"], "no supply_pressure column"),
    ("t [s],P_A [MPa]", ["0,1"], "1 sample(s); a supply trace needs at least 2"),
    ("t [s],P_A [MPa]", ["0,1", "0.1,2", "0.1,3"], ":4"),
    ("t [s],P_A [MPa]", ["0,0", "0.1,-20", "0.2,-20"], "below vacuum"),   # a sign error of the record
])
def test_a_bad_supply_trace_is_refused_naming_its_file(tmp_path: Path, header: str, rows: list[str],
                                                       message: str) -> None:
    run = tmp_path / "pump.csv"
    run.write_text("\n".join([header, *rows]) + "\n", encoding="utf-8")
    code, text = _cli(str(SPEC), "--supply-trace", str(run))
    assert code == 2, text
    assert str(run) in " ".join(text.split()).replace(" ", "") or run.name in text
    assert message in text
    if message == ":4":
        assert "time does not increase" in text


def test_a_flow_load_follows_the_independent_integration_from_a_measured_load_pressure() -> None:
    # the prototype's constant-flow load (26 L/min) from P_B = 6 MPa measured at the first sample,
    # P_A ramping to its 10 MPa over 5 ms: P_B falls by Eq. 10 (the demand drawn, omega = 0) until
    # a P_A - b P_B = 2 pi T_s, then the slide until P_B first reaches 0 (where the cavity opens)
    path = CONFIGS / "prototype.yaml"
    s, _ = machine(path)
    times = np.linspace(0.0, 0.2, 401)
    pressures = s.supply_pressure * np.minimum(times / 0.005, 1.0)
    breakaway, solution = reference(times, pressures, 0.2, 6e6, path)
    result = engine(times, pressures, 0.2, 6e6, path)
    assert result.breakaway_time == pytest.approx(breakaway, abs=1e-9)   # as for the throttle
    first = int(np.nonzero(result.state == "slide")[0][0])   # the engine's breakaway state
    assert result.pressure[first] == pytest.approx(float(solution(breakaway)[1]), abs=1e-6 * 6e6)
    window = (result.time > breakaway + 1e-6) & (result.time < solution.t_max - 1e-6)
    assert np.count_nonzero(window) >= 5   # the slide until P_B reaches 0 is short (ms)
    omega, P_B = solution(result.time[window])
    assert np.max(np.abs(result.speed[window] - omega)) <= 1e-6 * float(np.max(omega))
    assert np.max(np.abs(result.pressure[window] - P_B)) <= 1e-6 * 6e6


@pytest.mark.parametrize("cavitation", [Cavitation.CAVITY, Cavitation.CLAMP])
def test_a_flow_load_at_rest_draws_its_demand_until_the_ramp_breaks_it_away(cavitation: Cavitation) -> None:
    # from P_B = 0 a constant-flow load holds P_B at 0 at once: the rotor breaks away where
    # D_A P_A(t) = T_s, and meanwhile the cavity model's void grows by the demand, Q_B t_b (the
    # clamp model's load yields instead: no void, the time held at 0 counted)
    path = CONFIGS / "prototype.yaml"
    s, _ = machine(path)
    times = np.array([0.0, 0.15, 0.3])
    pressures = np.array([0.0, P_SET, P_SET])
    result = simulate_numerically(s, 0.3, load=Load(), cavitation=cavitation, supply=SupplyTrace.of(times, pressures))
    expected = 0.15 * TWO_PI * s.static_friction_torque / (s.a * P_SET)
    assert result.breakaway_time == pytest.approx(expected, rel=1e-9)
    resting = result.time <= result.breakaway_time
    assert np.all(result.speed[resting] == 0.0) and np.all(result.pressure[resting] == 0.0)
    assert result.cavity_volume is not None
    void = float(result.cavity_volume[resting][-1])
    if cavitation is Cavitation.CAVITY:
        # a constant rate integrated: exact to the integrator's rounding
        assert void == pytest.approx(s.load_flow * expected, rel=1e-9)
        assert result.largest_cavity >= void
    else:
        assert void == 0.0 and result.clamped_time >= expected


def test_the_exact_engines_run_goes_to_the_numerical_engine_and_says_so(tmp_path: Path) -> None:
    times, pressures = first_order(0.03)
    run = write_supply(tmp_path / "pump.csv", times, pressures)
    code, text = _cli(str(CONFIGS / "prototype.yaml"), "--supply-trace", str(run))
    assert code in (0, 1), text
    squeezed = " ".join(text.split())
    assert "the measured supply runs on the numerical engine" in squeezed
    assert "P_B at the tank's pressure, 0" in squeezed
    code, text = _cli(str(SPEC), "--supply-trace", str(run))   # a throttle runs there anyway: no note
    assert "numerical engine" not in " ".join(text.split())


@pytest.mark.parametrize(("options", "spec", "message"), [
    (["--duration", "0.5 s"], SPEC, "beyond the supply trace"),
    (["--model", "linear"], SPEC, "--model stick-slip"),
    (["--from-steady"], SPEC, "--from-steady"),
    (["--model", "piston", "--worst-angle"], SPEC, "--start-angle"),
    (["--compare", "RUN", "--breakaway-time", "auto"], SPEC, "leave --breakaway-time out"),
    (["--csv", "RUN"], SPEC, "refusing to write over a file this command reads"),
])
def test_an_option_that_cannot_take_a_measured_supply_is_refused(tmp_path: Path, options: list[str], spec: Path,
                                                                  message: str) -> None:
    times, pressures = first_order(0.03)
    run = write_supply(tmp_path / "pump.csv", times, pressures)
    options = [str(run) if option == "RUN" else option for option in options]
    code, text = _cli(str(spec), "--supply-trace", str(run), *options)
    squeezed = " ".join(text.split())
    assert code == 2, text
    assert message in squeezed
    assert run.name in squeezed.replace(" ", "")
    if "--duration" in options:
        assert "0.5 s" in squeezed and "0.3 s" in squeezed   # both times named
    assert run.read_text(encoding="utf-8").startswith("t [s],P_A [MPa]\n")   # never written over


def test_the_api_takes_a_supply_trace(tmp_path: Path) -> None:
    times, pressures = first_order(0.03)
    run = write_supply(tmp_path / "pump.csv", times, pressures)
    simulated = hydrocreep.simulate(str(SPEC), supply_trace=run)   # the public API
    assert simulated.summary.supply is not None
    assert simulated.summary.supply.breakaway_time == pytest.approx(reference(times, pressures, 0.3)[0], abs=1e-9)
    with pytest.raises(Exception, match="supply_trace"):
        hydrocreep.simulate(str(SPEC), supply_trace=3)  # type: ignore[arg-type]


@pytest.mark.parametrize("angle_degrees", [None, 0.0, 10.0, 25.0])
def test_a_resting_throttle_breaks_away_where_the_ramp_meets_the_balance(angle_degrees: float | None) -> None:
    # a throttle at rest keeps P_B = 0 (Eq. 10: no leakage, no throttle flow at 0), so the rotor
    # breaks away where D_A P_A(t) = T_s (Eq. 14; D_A = a/2pi averaged, or the pistons facing port
    # A at the angle): on the ramp P_A = P_set t / 0.15 s, at t = 0.15 s T_s / (D_A P_set)
    from hydrocreep.engines.numerical import PistonLayout
    from hydrocreep.model.pistons import piston_displacements

    s, K = machine()
    spec = load_spec(SPEC).spec
    t, point = spec.transformer, spec.operating_points[0]
    layout = None
    D_A = s.a / TWO_PI
    if angle_degrees is not None:
        layout = PistonLayout(t.pistons, math.pi * t.piston_diameter**2 / 4, t.pitch_radius * math.tan(t.swash_inclination),
                              t.port_wrap_angles.A, t.port_wrap_angles.B, t.port_wrap_angles.T, point.swash_angle)
        D_A = float(piston_displacements(layout, np.array([math.radians(angle_degrees)]))[0][0])
    times = np.array([0.0, 0.15, 0.2])
    pressures = np.array([0.0, P_SET, P_SET])
    result = simulate_numerically(s, 0.2, layout=layout, load=Load(LoadModel.THROTTLE, K),
                                  supply=SupplyTrace.of(times, pressures),
                                  start_angle=None if angle_degrees is None else math.radians(angle_degrees))
    expected = 0.15 * s.static_friction_torque / (D_A * P_SET)
    assert 0.0 < expected < 0.15
    # an event located to the integrator's tolerance on a linear function of time
    assert result.breakaway_time == pytest.approx(expected, rel=1e-9)


def test_a_supply_that_never_overcomes_the_static_friction_is_no_breakaway(tmp_path: Path) -> None:
    # a P_A at 5 MPa gives a P_A / 2pi = 26 N*m < T_s = 30.1 N*m at P_B = 0: the rotor stays at rest
    s, _ = machine()
    assert s.a * 5e6 / TWO_PI < s.static_friction_torque
    run = tmp_path / "weak.csv"
    run.write_text("t [s];P_A [bar]\n0;10\n0,2;50\n0,3;50\n", encoding="utf-8")   # semicolons, decimal commas
    document = json.loads(_cli(str(SPEC), "--supply-trace", str(run), "--format", "json")[1])
    assert document["supply"]["breakaway_time"] is None
    assert document["supply"]["highest_supply_pressure"] == pytest.approx(5e6)
    assert document["summary"]["verdict"] == "no-breakaway" and document["summary"]["peak_speed"] == 0.0
    # nothing moved: no overshoot (it had read -100 %) and no time of a peak, as at a constant supply
    assert document["summary"]["overshoot"] is None and document["summary"]["peak_time"] is None


def test_a_tank_pressure_is_taken_off_the_measured_supply(tmp_path: Path) -> None:
    # the prototype's flow load with P_T = 1 MPa at port T (a throttle takes none): in pressures
    # relative to the tank (Eq. 2-4) the resting load drains to the cavitation floor -P_T within
    # ms and waits there, so on the ramp P_A = P_set t / 0.15 s the rotor breaks away where
    # (P_A - P_T) a - (-P_T) b = 2 pi T_s, at P_A = P_T + (2 pi T_s - b P_T) / a
    path = CONFIGS / "prototype.yaml"
    text = path.read_text(encoding="utf-8").replace("supply_pressure: 10 MPa, load_flow: 26 L/min}",
                                                    "supply_pressure: 10 MPa, load_flow: 26 L/min, tank_pressure: 1 MPa}")
    assert "tank_pressure: 1 MPa" in text
    spec = tmp_path / "charged.yaml"
    spec.write_text(text, encoding="utf-8")
    run = write_supply(tmp_path / "pump.csv", np.array([0.0, 0.15, 0.2]), np.array([0.0, P_SET, P_SET]))
    s, _ = machine(path)
    P_T = 1e6
    expected = 0.15 * (P_T + (TWO_PI * s.static_friction_torque - s.b * P_T) / s.a) / P_SET
    simulated = hydrocreep.simulate(str(spec), supply_trace=run)
    assert simulated.summary.supply is not None
    assert simulated.summary.supply.breakaway_time == pytest.approx(expected, rel=1e-9)
    assert simulated.summary.supply.highest_pressure == P_SET   # reported as measured


def test_a_supply_far_from_the_points_says_so(tmp_path: Path) -> None:
    """The paper rig's 20 MPa pump record on the prototype's 10 MPa point: the run follows the
    record (it breaks away under it), and says that its supply is not the point's, beside which
    the judge's verdict is given; on the rig's own 20 MPa point it says nothing of the kind."""
    times, pressures = first_order(0.03)
    run = write_supply(tmp_path / "pump.csv", times, pressures)
    code, text = _cli(str(CONFIGS / "prototype.yaml"), "--supply-trace", str(run))
    assert code in (0, 1), text
    squeezed = " ".join(text.split())
    assert "more than 5 % from the point's supply pressure 1e+07 Pa" in squeezed
    code, text = _cli(str(SPEC), "--supply-trace", str(run))
    assert "from the point's supply pressure" not in " ".join(text.split())


def test_a_breakaway_time_without_a_run_to_compare_is_refused() -> None:
    """--breakaway-time places the breakaway on a compared run's axis: alone it would be ignored."""
    code, text = _cli(str(SPEC), "--breakaway-time", "10 ms")
    assert code == 2, text
    assert "--compare RUN.csv" in " ".join(text.split())

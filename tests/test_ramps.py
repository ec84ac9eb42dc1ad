"""Ramps of the demand in the exact engine, against an independent integration.

The reference integrates Eq. 10 + 12 with scipy's ``solve_ivp`` (DOP853, rtol 1e-12), written
from the paper's equations alone (tests/reference_machine.py), with the demand Q_B(t) piecewise
linear: a slide until the speed reaches 0 (a stop) or the load pressure reaches 0 (a cavity);
in the cavity P_B = 0 and the void grows as ``dV_c/dt = Q_B(t) - omega b/2pi`` until it is
refilled (with the clamp model: P_B held at 0 until the rotor's delivery reaches the demand); a
stick until the load pressure has fallen back to the start pressure. Each piece of
the demand is integrated on its own (the integrator never steps across a ramp's start or end).
Extrema come from events on the derivatives (d omega/dt = 0 rising, a trough; dV_c/dt = 0),
never from the largest sample.

Tolerances: the engine is exact (closed forms, roots to ~1e-13 s) and the reference is good to
about 1e-10 relative at rtol 1e-12, so lowest speeds, stop times and void volumes agree to
1e-8 relative (1e-9 s on times, 1e-12 m^3 on volumes), room for the accumulation over a few
phases; a wrong forced response (omega_0(t) without its lag 2 zeta g/omega_n, or a ramp taken
as a step) differs by percent.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from reference_machine import Machine

TWO_PI = 2.0 * math.pi
RATED = 40 / 60000
LOW = 26 / 60000


def demand_of(m: Machine, changes: list[tuple[float, float, float]]) -> tuple[Callable[[float], float], list[float]]:
    """Q_B(t) [m^3/s] of the load changes (time, flow, ramp time) from m.Q_B, and its kinks."""
    knots_t, knots_q = [0.0], [m.Q_B]
    for time, flow, over in changes:
        knots_t += [time, time + over]
        knots_q += [knots_q[-1], flow]
    kinks = sorted(set(knots_t[1:]))

    def demand(t: float) -> float:
        # the last knot at or before t: a step is two knots at one time, the later one wins
        k = max(i for i, x in enumerate(knots_t) if x <= t)
        if k + 1 < len(knots_t) and knots_t[k + 1] > knots_t[k]:
            fraction = (t - knots_t[k]) / (knots_t[k + 1] - knots_t[k])
            return knots_q[k] + fraction * (knots_q[k + 1] - knots_q[k])
        return knots_q[k]

    return demand, kinks


def reference(m: Machine, changes: list[tuple[float, float, float]], duration: float,
              cavitation: str = "cavity") -> dict[str, list]:
    """From the steady state at m.Q_B: stop, restart and refill times, the troughs (time, speed)
    of the slides, the largest void of each cavity, and the speed at each kink of the demand.
    ``cavitation="clamp"``: P_B held at 0 only until the rotor delivers the demand (no void)."""
    a, b = m.displacements
    bV0 = m.beta * m.V0
    leak = m.C_s * b / (TWO_PI * m.mu)
    demand, kinks = demand_of(m, changes)

    def torque(omega: float, P_B: float) -> float:       # Eq. 12 (with Eq. 4 and 5), [N*m]
        return (a * m.P_A * (1 - m.C_f) - b * P_B * (1 + m.C_f) - m.C_d * m.mu * omega * (a + b)) / TWO_PI

    def slide(t: float, y: np.ndarray) -> list[float]:
        omega, P_B = y
        return [torque(omega, P_B) / m.J, (omega * b / TWO_PI - leak * P_B - demand(t)) / bV0]   # Eq. 12, Eq. 10

    def cavity(t: float, y: np.ndarray) -> list[float]:
        return [torque(y[0], 0.0) / m.J, demand(t) - y[0] * b / TWO_PI]

    def stick(t: float, y: np.ndarray) -> list[float]:
        return [(-leak * y[0] - demand(t)) / bV0]

    def clamp(_: float, y: np.ndarray) -> list[float]:
        return [torque(y[0], 0.0) / m.J]

    def event(f: Callable[[float, np.ndarray], float], direction: float, terminal: bool) -> Callable:
        f.terminal, f.direction = terminal, direction   # type: ignore[attr-defined]
        return f

    period = TWO_PI / math.sqrt(b * b * (1 + m.C_f) / (TWO_PI**2 * m.J * bV0))
    events = {
        "slide": [event(lambda t, y: y[0], -1, True), event(lambda t, y: y[1], -1, True),
                  event(lambda t, y: slide(t, y)[0], 1, False)],
        "cavity": [event(lambda t, y: y[1], -1, True), event(lambda t, y: cavity(t, y)[1], -1, False)],
        "stick": [event(lambda t, y: y[0] - m.start_pressure, -1, True)],
        "clamp": [event(lambda t, y: y[0] * b / TWO_PI - demand(t), 1, True)],
    }
    rates = {"slide": slide, "cavity": cavity, "stick": stick, "clamp": clamp}
    found: dict[str, list] = {"stops": [], "restarts": [], "refills": [], "troughs": [], "voids": [], "at_kinks": []}
    t, mode, state = 0.0, "slide", list(m.steady(m.Q_B))
    ends = [x for x in kinks if x < duration] + [duration]
    while t < duration:
        end = next(x for x in ends if x > t)
        atol = {"slide": [1e-10, 1e-4], "cavity": [1e-10, 1e-16], "stick": [1e-4], "clamp": [1e-10]}[mode]
        sol = solve_ivp(rates[mode], (t, end), state, events=events[mode], method="DOP853", rtol=1e-12, atol=atol,
                        max_step=period / 50)
        if mode == "slide":
            found["troughs"] += [(float(x), float(y[0])) for x, y in zip(sol.t_events[2], sol.y_events[2])]
        if mode == "cavity":
            found["voids"] += [float(y[1]) for y in sol.y_events[1]]
        if sol.status == 1:   # a terminal event
            k = next(i for i, e in enumerate(sol.t_events) if events[mode][i].terminal and e.size)
            t, y = float(sol.t_events[k][0]), sol.y_events[k][0]
            if mode == "slide" and k == 0:
                mode, state = "stick", [float(y[1])]
                found["stops"].append(t)
            elif mode == "slide":
                mode, state = ("cavity", [float(y[0]), 0.0]) if cavitation == "cavity" else ("clamp", [float(y[0])])
            elif mode in ("clamp", "cavity"):   # the rotor has caught up: P_B rises from 0
                mode, state = "slide", [float(y[0]), 0.0]
                found["refills"].append(t)
            else:
                mode, state = "slide", [0.0, m.start_pressure]
                found["restarts"].append(t)
        else:
            t, state = end, [float(x) for x in sol.y[:, -1]]
            found["at_kinks"].append((t, state[0] if mode != "stick" else 0.0))
    return found


def engine(m: Machine, changes: list[tuple[float, float, float]], duration: float, cavitation: str = "cavity"):
    from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip

    return simulate_stick_slip(SlideSystem.from_design(*m.inputs()), duration, cavitation, steady_start=True,
                               load_steps=changes)


def reference_lowest(found: dict[str, list], start: float, end: float) -> float:
    """The lowest speed over [start, end] from the reference: its troughs and the kinks' speeds
    (0 if it stopped)."""
    if any(start <= x < end for x in found["stops"]):
        return 0.0
    values = [w for x, w in found["troughs"] + found["at_kinks"] if start <= x <= end]
    return min(values)


def test_a_ramp_down_that_keeps_the_rotor_turning_meets_the_integrated_trough() -> None:
    """26 -> 18 L/min over 20 ms (a third of the damped period): the lowest speed after the
    change is the reference's lowest trough, and it is well above the step's (the ramp shrinks
    the undershoot), so a ramp taken as a step would fail by percent."""
    m = Machine(Q_B=LOW)
    changes = [(0.1, 18 / 60000, 0.02)]
    run = engine(m, changes, 0.5)
    ((time, flow, lowest, stops, over),) = run.load_change_responses()
    found = reference(m, changes, 0.5)
    assert not found["stops"] and stops == 0 and (time, flow, over) == changes[0]
    assert lowest == pytest.approx(reference_lowest(found, 0.1, 0.5), rel=1e-8)
    step = engine(m, [(0.1, 18 / 60000, 0.0)], 0.5).load_change_responses()[0][2]
    assert lowest > step * 1.05


def test_the_trace_during_a_ramp_is_the_integrated_response() -> None:
    """Speed and load pressure at times inside and after the ramp (1e-8 relative)."""
    m = Machine(Q_B=LOW)
    changes = [(0.05, 30 / 60000, 0.013)]
    run = engine(m, changes, 0.2, "ignore")
    demand, _ = demand_of(m, changes)
    times = np.array([0.055, 0.06, 0.063, 0.07, 0.15])

    def rates(t: float, y: np.ndarray) -> tuple[float, float]:
        return m.rates(y[0], y[1], demand(t))

    sol = solve_ivp(rates, (0.0, 0.2), list(m.steady(m.Q_B)), method="DOP853", rtol=1e-12, atol=[1e-10, 1e-4],
                    t_eval=times, max_step=1e-4)
    speed, pressure, state = run.trace(times)
    assert set(state) == {"slide"}
    assert speed == pytest.approx(sol.y[0], rel=1e-8) and pressure == pytest.approx(sol.y[1], rel=1e-8)


def test_a_ramp_that_stops_the_rotor_creeps_after_it_as_the_integration_does() -> None:
    """26 -> 5 L/min over 20 ms: the rotor stops and creeps at the new flow; every stop and
    restart time of the first 0.4 s is the reference's (1e-9 s)."""
    m = Machine(Q_B=LOW)
    changes = [(0.1, 5 / 60000, 0.02)]
    run = engine(m, changes, 0.4)
    found = reference(m, changes, 0.4)
    assert len(found["stops"]) >= 3
    assert run.stop_times[: len(found["stops"])] == pytest.approx(found["stops"], abs=1e-9)
    assert run.restart_times[: len(found["restarts"])] == pytest.approx(found["restarts"], abs=1e-9)
    ((_, _, lowest, stops, _),) = run.load_change_responses()
    assert lowest == 0.0 and stops == len(found["stops"])


def test_a_creeping_rotor_ramped_up_restarts_during_the_ramp() -> None:
    """A step to 2 L/min makes the rotor creep; a ramp back to 26 L/min over 0.2 s then finds it
    stuck, and its stick phases end while the demand rises (the stick pressure's ramp term) and
    the slides between them are forced by the ramp: every stop and restart time as the
    reference's (1e-9 s), and the stops per change."""
    m = Machine(Q_B=LOW)
    changes = [(0.05, 2 / 60000, 0.0), (0.2, LOW, 0.2)]
    run = engine(m, changes, 0.5)
    found = reference(m, changes, 0.5)
    assert [x for x in found["restarts"] if 0.2 < x < 0.4]   # restarts during the ramp
    assert run.stop_times == pytest.approx(found["stops"], abs=1e-9)
    assert run.restart_times == pytest.approx(found["restarts"], abs=1e-9)
    counts = [stops for _, _, _, stops, _ in run.load_change_responses()]
    assert counts == [sum(1 for x in found["stops"] if x < 0.2), sum(1 for x in found["stops"] if x >= 0.2)]


def test_a_ramp_up_through_a_cavity_draws_and_refills_the_integrated_void() -> None:
    """The rated point ramped 40 -> 80 L/min over 50 ms: the demand outruns the rotor, P_B
    reaches 0 and the void opens and refills while the demand still rises (the ramp's quadratic
    term in V_c, the moving target of the refill); the refill time and the void are the
    reference's (1e-9 s, 1e-12 m^3), and the lowest speed after the change (1e-8)."""
    m = Machine(Q_B=RATED)
    changes = [(0.05, 80 / 60000, 0.05)]
    run = engine(m, changes, 0.3)
    found = reference(m, changes, 0.3)
    cavities = [p for p in run.phases if p.kind == "cavity"]
    assert cavities and 0.05 < cavities[0].start < cavities[0].end < 0.1   # inside the ramp
    assert [p.end for p in cavities] == pytest.approx(found["refills"], abs=1e-9)
    assert run.largest_cavity[0] == pytest.approx(max(found["voids"]), abs=1e-12, rel=1e-8)
    ((_, _, lowest, stops, _),) = run.load_change_responses()
    assert stops == len(found["stops"]) == 0
    assert lowest == pytest.approx(reference_lowest(found, 0.05, 0.3), rel=1e-8)


def test_a_ramp_down_through_a_cavity_meets_the_integration() -> None:
    """The rated point ramped 40 -> 20 L/min over 10 ms: P_B overshoots below 0 after the ramp
    (a cavity) and the rotor stops; stops, refills and the void as the reference's."""
    m = Machine(Q_B=RATED)
    changes = [(0.05, 20 / 60000, 0.01)]
    run = engine(m, changes, 0.3)
    found = reference(m, changes, 0.3)
    assert found["refills"]
    refills = [p.end for p in run.phases if p.kind == "cavity" and p.end < 0.3]
    assert refills[: len(found["refills"])] == pytest.approx(found["refills"], abs=1e-9)
    assert run.stop_times[: len(found["stops"])] == pytest.approx(found["stops"], abs=1e-9)
    assert run.largest_cavity[0] == pytest.approx(max(found["voids"]), abs=1e-12, rel=1e-8)


def _simulate(args: list[str], output_format: str = "json") -> tuple[int, str]:
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    result = CliRunner().invoke(app, ["simulate", *args, "--format", output_format])
    return result.exit_code, result.stdout if result.exit_code == 0 else result.output


def test_simulate_ramps_from_the_option_and_from_the_spec_alike(tmp_path) -> None:
    """`--step "0.1 s: 18 L/min over 20 ms"` and the spec's `over: 20 ms` give the same change,
    whose lowest speed is the reference's (1e-8); the document validates against the schema,
    and every number in it has a unit; the text says it was a ramp."""
    import json

    from test_outputs import _unitless_quantities, _validator

    from conftest import CONFIGS

    common = ["--point", "low-flow", "--from-steady", "--duration", "0.5 s"]
    code, text = _simulate([str(CONFIGS / "prototype.yaml"), *common, "--step", "0.1 s: 18 L/min over 20 ms"])
    assert code == 0, text
    document = json.loads(text)
    _validator().validate(document)
    assert not _unitless_quantities(document)
    (change,) = document["summary"]["load_changes"]
    assert change["over"] == pytest.approx(0.02, rel=1e-12) and change["stops"] == 0
    m = Machine(Q_B=LOW)
    expected = reference_lowest(reference(m, [(0.1, 18 / 60000, 0.02)], 0.5), 0.1, 0.5)
    assert change["lowest_speed"] == pytest.approx(expected, rel=1e-8)

    spec = (CONFIGS / "prototype.yaml").read_text(encoding="utf-8").replace(
        "  - {name: low-flow, ", "  - {load_steps: [{at: 0.1 s, load_flow: 18 L/min, over: 20 ms}], name: low-flow, ")
    assert "load_steps" in spec
    path = tmp_path / "ramp.yaml"
    path.write_text(spec, encoding="utf-8")
    code, text = _simulate([str(path), *common])
    assert code == 0, text
    assert json.loads(text)["summary"]["load_changes"] == [change]
    code, text = _simulate([str(path), *common], "text")
    assert code == 0 and "load ramp at 100.0 ms over 20.00 ms to 18.00 L/min, until the end of the run: it keeps turning" in text


def test_a_ramp_that_overlaps_the_next_change_is_refused_with_exit_2() -> None:
    from conftest import CONFIGS

    code, output = _simulate([str(CONFIGS / "prototype.yaml"), "--from-steady", "--step", "0.1 s: 18 L/min over 0.2 s",
                              "--step", "0.2 s: 30 L/min"])
    assert code == 2 and "Traceback" not in output and "ramp" in output


def test_a_spec_ramp_that_overlaps_the_next_change_is_refused_at_its_point(tmp_path) -> None:
    from conftest import CONFIGS

    spec = (CONFIGS / "prototype.yaml").read_text(encoding="utf-8").replace(
        "  - {name: low-flow, ", "  - {load_steps: [{at: 0.1 s, load_flow: 18 L/min, over: 0.2 s}, "
        "{at: 0.2 s, load_flow: 30 L/min}], name: low-flow, ")
    path = tmp_path / "overlap.yaml"
    path.write_text(spec, encoding="utf-8")
    line = next(k for k, text in enumerate(spec.splitlines(), 1) if "load_steps" in text)
    code, output = _simulate([str(path)])
    assert code == 2 and "Traceback" not in output
    assert f"overlap.yaml:{line}: operating_points[0]" in output and "ends after the next load change starts" in output


# -- min_ramp_down_time: the shortest ramp down to the lowest stable flow after which no longer ramp stops


def integrated_ramp(m: Machine, Q2: float, duration: float,
                    component: int) -> tuple[list[float], list[float], list[float], list[float]]:
    """The paper's linear model (Eq. 10 + 12, P_B may go negative) from the steady state at m.Q_B
    through a linear ramp of the demand to Q2 over ``duration`` [s] (0: a step) and three natural
    periods after it, integrated with solve_ivp (DOP853, rtol 1e-12): the state (omega, P_B) at
    the start and at the ramp's end, and the troughs of ``component`` (0: omega, 1: P_B; events on
    its rate, rising) during the ramp and after it."""
    _, b = m.displacements
    period = TWO_PI / math.sqrt(b * b * (1 + m.C_f) / (TWO_PI**2 * m.J * m.beta * m.V0))
    rate = (Q2 - m.Q_B) / duration if duration > 0 else 0.0

    def during(t: float, y: np.ndarray) -> tuple[float, float]:
        return m.rates(y[0], y[1], m.Q_B + rate * t)

    def after(_: float, y: np.ndarray) -> tuple[float, float]:
        return m.rates(y[0], y[1], Q2)

    def trough_of(f: Callable) -> Callable:
        def trough(t: float, y: np.ndarray) -> float:
            return f(t, y)[component]
        trough.direction = 1.0   # type: ignore[attr-defined]
        return trough

    options = {"method": "DOP853", "rtol": 1e-12, "atol": [1e-10, 1e-4]}
    start = list(m.steady(m.Q_B))
    end, inside = start, []
    if duration > 0:
        sol = solve_ivp(during, (0.0, duration), start, events=[trough_of(during)], **options)
        inside = [float(y[component]) for y in sol.y_events[0]]
        end = [float(x) for x in sol.y[:, -1]]
    sol = solve_ivp(after, (0.0, 3 * period), end, events=[trough_of(after)], **options)
    return start, end, inside, [float(y[component]) for y in sol.y_events[0]]


def reference_ramp_lowest(m: Machine, Q2: float, duration: float) -> float:
    """The lowest speed after a linear ramp of the demand from m.Q_B to Q2 over ``duration`` [s]
    from the steady state (:func:`integrated_ramp`): the least of its troughs over the ramp and
    three natural periods after it, and the speed at the end of the ramp."""
    _, end, inside, later = integrated_ramp(m, Q2, duration, 0)
    return min([*inside, end[0], *later])


def _ramp_time(m: Machine, cavitation: str = "ignore", constant_flow: bool = True):
    from hydrocreep.engines.ramp_down import ramp_down_time
    from hydrocreep.model.assessment import assess_points

    t, f, c = m.inputs()
    assessment = assess_points(t, f, c)
    return ramp_down_time(assessment, t, f, c, cavitation, constant_flow), float(assessment.lowest_stable_flow)


RAMP_DESIGNS = {
    "prototype at 80 L/min (zeta 0.012)": Machine(Q_B=80 / 60000),
    "2.3 times the leakage at 60 L/min (zeta 0.021)": Machine(Q_B=60 / 60000, C_s=1e-8),
}


@pytest.mark.parametrize("name", list(RAMP_DESIGNS))
def test_the_min_ramp_down_time_is_where_the_integrated_ramps_stop_stopping(name: str) -> None:
    """The reference's lowest speed changes sign at the reported T (its own root by Brent's
    method, 1e-6 relative on T: the integration is good to ~1e-10 in the trough), a step stops
    the rotor, and every sampled longer ramp up to twice T keeps it turning."""
    from scipy.optimize import brentq

    m = RAMP_DESIGNS[name]
    ramp, Q_BL = _ramp_time(m)
    assert ramp.reason[()] == ""
    shortest = float(ramp.time)
    assert shortest > 0 and reference_ramp_lowest(m, Q_BL, 0.0) < 0.0
    expected = brentq(lambda d: reference_ramp_lowest(m, Q_BL, d), shortest * (1 - 1e-3), shortest * (1 + 1e-3), xtol=1e-14)
    assert shortest == pytest.approx(expected, rel=1e-6)
    assert all(reference_ramp_lowest(m, Q_BL, d) > 0.0 for d in np.linspace(shortest * (1 + 1e-5), 2 * shortest, 15))


@pytest.mark.parametrize(("w2", "bracket"), [(30.0, (1e-9, math.pi)), (10.0, (2.5 * math.pi, 3 * math.pi))])
def test_without_damping_the_ramp_residual_is_the_step_times_a_sinc(w2: float, bracket: tuple[float, float]) -> None:
    """zeta -> 0 (1e-9): after a ramp of T from w1 to w2 the speed swings about w2 with amplitude
    (w1 - w2) |sin(u)|/u, u = omega_n T/2 (docs/derivations.md, section 16), so the rotor stops
    iff |sin u|/u >= rho = w2/(w1 - w2), and T = 2 u/omega_n at the largest root. rho = 3/7:
    |sin u|/u falls from 1 to 0 on (0, pi) and stays below 1/pi < rho beyond; rho = 1/9: the
    largest root is on the falling side of the third lobe, (2.5 pi, 3 pi), the fourth peaking
    below 1/(3.5 pi) < rho. Tolerance 1e-7 relative: the damping of 1e-9 moves it by ~1e-8."""
    from scipy.optimize import brentq

    from hydrocreep.engines.ramp_down import ramp_lowest_speed, shortest_safe_ramp

    w1, wn = 100.0, 100.0
    rho = w2 / (w1 - w2)
    u = brentq(lambda x: abs(math.sin(x)) - rho * x, *bracket, xtol=1e-15)
    assert shortest_safe_ramp(w1, w2, wn, 1e-9) == pytest.approx(2 * u / wn, rel=1e-7)
    for T in (0.013, 0.05, 0.123):   # and the lowest speed itself
        x = wn * T / 2
        assert ramp_lowest_speed(w1, w2, wn, 1e-9, T) == pytest.approx(w2 - (w1 - w2) * abs(math.sin(x)) / x,
                                                                         rel=1e-7, abs=1e-7)


def test_the_min_ramp_down_time_states_why_it_is_not_given() -> None:
    """The prototype: at 26 L/min below its lowest stable flow (31.07 L/min); at 40 L/min a step
    to it keeps the rotor turning (the reference's trough is above 0): 0; at 80 L/min the
    linear ramp takes P_B below 0, so a cavity load has none; a throttle load none."""
    low, Q_BL = _ramp_time(Machine(Q_B=LOW))
    assert Q_BL > LOW and low.reason[()] == "below-lowest-stable-flow" and math.isnan(float(low.time))
    rated, Q_BL = _ramp_time(Machine(Q_B=RATED))
    assert reference_ramp_lowest(Machine(Q_B=RATED), Q_BL, 0.0) > 0.0 and float(rated.time) == 0.0
    fast, _ = _ramp_time(Machine(Q_B=80 / 60000), "cavity")
    assert fast.reason[()] == "cavitates" and float(fast.lowest_load_pressure) < 0.0
    throttle, _ = _ramp_time(Machine(Q_B=RATED), constant_flow=False)
    assert throttle.reason[()] == "throttle"


@pytest.mark.parametrize(("fidelity", "target", "words"), [("nonlinear", "32.43 L/min", "exact engine"),
                                                        ("linear", "31.07 L/min", "linear model")])
@pytest.mark.slow
@pytest.mark.usefixtures("each_rating_once")   # the plate of JSON and markdown rated once (tests/conftest.py)
def test_judge_and_nameplate_give_the_min_ramp_down_time_with_its_conditions(fidelity: str, target: str,
                                                                              words: str) -> None:
    """In JSON (valid against the schema, every number with its unit) and in text, beside the
    step-down floor, and in the nameplate's low-speed data sheet: down to the fidelity's lowest
    stable flow (the engine's 32.43 L/min, the closed form's 31.07: tests/test_creep_boundary.py
    brackets the one, tests/test_creep.py checks the other), the fidelity named."""
    import json

    from test_outputs import _unitless_quantities, _validator
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    runner = CliRunner()
    spec = str(CONFIGS / "prototype.yaml")
    for command in ("judge", "nameplate"):
        document = json.loads(runner.invoke(app, [command, spec, "--format", "json", "--fidelity", fidelity]).stdout)
        _validator().validate(document)
        assert not _unitless_quantities(document)
        if command == "judge":
            points = {p["point"]: p for p in document["points"]}
        else:
            points = {p["point"]: p for p in document["low_speed"]["step_down"]["points"]}
        assert points["rated"]["min_ramp_down_time"] == 0.0
        assert points["rated"]["min_ramp_down_time_conditions"]["fidelity"] == fidelity
        assert points["low-flow"]["min_ramp_down_time"] is None
        assert points["low-flow"]["min_ramp_down_time_not_reported"] == "below-lowest-stable-flow"
    text = runner.invoke(app, ["judge", spec, "--format", "text", "--fidelity", fidelity]).stdout
    assert f"min ramp-down time 0 s (from the steady state at 40 L/min down to {target}; {words}" in " ".join(text.split())
    sheet = " ".join(runner.invoke(app, ["nameplate", spec, "--format", "markdown", "--fidelity", fidelity]).stdout.split())
    assert "| ramp down from rated | 0 s |" in sheet and f"down to {target}; {words}, cavity load" in sheet


def test_a_ramp_up_with_a_yielding_load_clamps_until_the_rotor_delivers_the_rising_demand() -> None:
    """The clamp model: the ramp of the cavity test, 40 -> 80 L/min over 50 ms; P_B is held at 0
    until the rotor's delivery catches up with the still rising demand (a moving target): the
    clamp's end times are the reference's (1e-9 s), and the lowest speed after the change (1e-8)."""
    m = Machine(Q_B=RATED)
    changes = [(0.05, 80 / 60000, 0.05)]
    run = engine(m, changes, 0.3, "clamp")
    found = reference(m, changes, 0.3, "clamp")
    clamps = [p for p in run.phases if p.kind == "clamp"]
    assert clamps and 0.05 < clamps[0].start < clamps[0].end < 0.1   # inside the ramp
    assert [p.end for p in clamps if p.end < 0.3] == pytest.approx(found["refills"], abs=1e-9)
    ((_, _, lowest, _, _),) = run.load_change_responses()
    assert lowest == pytest.approx(reference_lowest(found, 0.05, 0.3), rel=1e-8)


def test_a_very_short_ramp_is_the_step() -> None:
    """Over 1 us (1.6e-5 of the period) the ramp's response is the step's (the step path is
    checked against the integration in tests/test_load_changes.py): to 1e-4 relative (the ramp's
    delay of half its time shifts the response by ~1e-5 of a period)."""
    m = Machine(Q_B=LOW)
    ramp = engine(m, [(0.1, 18 / 60000, 1e-6)], 0.5).load_change_responses()[0][2]
    step = engine(m, [(0.1, 18 / 60000, 0.0)], 0.5).load_change_responses()[0][2]
    assert ramp == pytest.approx(step, rel=1e-4) and ramp != step


def test_the_reported_min_ramp_down_time_keeps_the_rotor_turning_on_the_exact_engine(tmp_path) -> None:
    """At the last stop window's edge the lowest speed only touches 0 (a stop): the value
    reported lies just past it, where the exact engine, a route of its own through the same
    equations, keeps turning (a nearly frictionless rotor whose window ends at 7.6 s)."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    text = (CONFIGS / "prototype.yaml").read_text()
    text = text.replace("static_friction_torque: 30.1 N*m", "static_friction_torque: 0.5 N*m")
    text = text.replace("coulomb_friction_torque: 2 N*m", "coulomb_friction_torque: 0.001 N*m")
    text = text.replace("supply_pressure: 100 bar, load_flow: 40 L/min", "supply_pressure: 50 MPa, load_flow: 800 L/min")
    spec = tmp_path / "light-friction.yaml"
    spec.write_text(text)
    judged = CliRunner().invoke(app, ["judge", str(spec), "--format", "json"])
    (rated,) = [p for p in json.loads(judged.stdout)["points"] if p["point"] == "rated"]
    ramp = rated["min_ramp_down_time"]
    assert ramp > 1.0
    code, out = _simulate([str(spec), "--point", "rated", "--from-steady", "--step", f"0.05 s: 0 L/min over {ramp!r} s",
                           "--duration", f"{ramp + 3.0} s"])
    assert code == 0, out
    (change,) = json.loads(out)["summary"]["load_changes"]
    assert change["stops"] == 0 and change["lowest_speed"] > 0


@pytest.mark.parametrize("spec", ["tests/examples/negative/zero-damping.yaml"])
def test_a_ramp_down_without_a_lowest_stable_flow_prints_no_nan_or_inf(spec: str) -> None:
    """(light-rotor.yaml's low-supply point, which had a line like it, cannot break away and now
    gives no ramp at all: tests/test_load_changes.py.)"""
    from typer.testing import CliRunner

    from conftest import REPO
    from hydrocreep.cli.app import app

    result = CliRunner().invoke(app, ["judge", str(REPO / spec)], env={"COLUMNS": "200"})
    lines = [line for line in result.output.splitlines() if "ramp-down" in line]
    assert lines and any("its lowest stable flow (none found)" in line for line in lines)
    assert not any(word in line for line in lines for word in ("nan", "inf L/min"))


def test_a_ramps_lowest_load_pressure_is_above_the_steps_or_the_steady_one() -> None:
    """The linear response to a ramp is the step's averaged over the ramp's delays, so its lowest
    P_B is at least the least of the step's lowest and the steady P_B1 before it (40 rotors,
    every ramp time tried)."""
    import dataclasses

    from conftest import CONFIGS
    from hydrocreep.engines import load_changes as lc
    from hydrocreep.engines import ramp_down as rd
    from hydrocreep.model.assessment import assess_points
    from hydrocreep.specfile.loader import load_spec

    transformer, fluid, conditions = load_spec(CONFIGS / "prototype.yaml").spec.judge_inputs()
    checked = 0
    for inertia in np.random.default_rng(3).uniform(0.002, 0.2, 40):
        design = dataclasses.replace(transformer, rotor_inertia=float(inertia))
        judged = assess_points(design, fluid, conditions)
        p = lc._Point.of(judged, design, fluid, conditions)
        to_flow = np.maximum(np.asarray(judged.lowest_stable_flow, dtype=float), 0.0)
        step = lc._step(p, to_flow)
        for k in range(to_flow.size):
            w1 = float(p.steady_speed[k])
            w2 = float(p.steady_speed[k] + p.speed_per_flow[k] * (to_flow[k] - p.load_flow[k]))
            if not (w2 > 0.0 and p.load_flow[k] > to_flow[k]):
                continue
            bound = min(float(step.lowest_load_pressure[k]), float(p.steady_load_pressure[k]))
            for duration in (0.005, 0.02, 0.05, 0.2):
                lowest = rd._ramp_lowest_pressure(w1, w2, float(p.natural_frequency[k]), float(p.damping_ratio[k]),
                                                  duration, float(p.pressure_per_speed[k]),
                                                  float(p.pressure_per_rate[k]), float(p.steady_load_pressure[k]))
                # rounding of the closed forms, ~1e-9 of the 4 MPa pressures
                assert lowest >= bound - 1e-6 * abs(bound)
                checked += 1
    assert checked > 100


def reference_ramp_lowest_pressure(m: Machine, Q2: float, duration: float) -> tuple[float, float]:
    """The lowest load pressure over a linear ramp of the demand from m.Q_B to Q2 lasting
    ``duration`` and three natural periods after it, from the steady state (:func:`integrated_ramp`):
    the least of P_B at the ramp's ends and at its troughs; and the least of the troughs inside
    the ramp alone (inf without one)."""
    start, end, inside, later = integrated_ramp(m, Q2, duration, 1)
    return min([start[1], end[1], *inside, *later]), min(inside, default=math.inf)


@pytest.mark.parametrize("periods", [0.3, 0.8, 1.7, 4.2, 40.0])
def test_a_ramps_lowest_load_pressure_is_the_integrated_one(periods: float) -> None:
    """The lowest P_B of a ramp down, the least of the steady P_B1 at its start and the free
    response's after it (docs/derivations.md, section 16), against the integration over the whole
    ramp: ramps of a fraction of a period to forty periods (there the start is the lowest), from
    80 L/min to 20 L/min, where the step takes P_B below 0. Tolerance 1e-8 of the 13 MPa swing:
    the integration's troughs are good to ~1e-10. No trough inside the ramp lies below P_B1 (the
    section's monotone argument)."""
    from hydrocreep.engines import load_changes as lc
    from hydrocreep.engines import ramp_down as rd
    from hydrocreep.model.assessment import assess_points

    m = Machine(Q_B=80 / 60000)
    Q2 = 20 / 60000
    t, f, c = m.inputs()
    p = lc._Point.of(assess_points(t, f, c), t, f, c)
    w1 = float(p.steady_speed)
    w2 = float(p.steady_speed + p.speed_per_flow * (Q2 - p.load_flow))
    wn, zeta = float(p.natural_frequency), float(p.damping_ratio)
    duration = periods * TWO_PI / (wn * math.sqrt(1 - zeta * zeta))
    lowest = rd._ramp_lowest_pressure(w1, w2, wn, zeta, duration, float(p.pressure_per_speed),
                                      float(p.pressure_per_rate), float(p.steady_load_pressure))
    expected, inside = reference_ramp_lowest_pressure(m, Q2, duration)
    assert float(lowest[0]) == pytest.approx(expected, abs=1e-8 * 13e6)
    assert inside >= float(p.steady_load_pressure) - 1e-8 * 13e6


@pytest.mark.parametrize(("w1", "w2", "wn", "zeta"), [
    (math.nan, 50.0, 10.0, 0.1), (100.0, math.nan, 10.0, 0.1), (100.0, 50.0, math.nan, 0.1),
    (100.0, 50.0, 10.0, math.nan), (math.inf, 50.0, 10.0, 0.1), (100.0, 50.0, math.inf, 0.1),
    (100.0, -1.0, 10.0, 0.1), (100.0, 0.0, 10.0, 0.1), (-100.0, -150.0, 10.0, 0.1),
    (100.0, 50.0, 0.0, 0.1), (100.0, 50.0, 10.0, -0.1),
])
def test_no_shortest_safe_ramp_outside_the_model(w1: float, w2: float, wn: float, zeta: float) -> None:
    """A point outside the closed form's reach has no shortest safe ramp: NaN, never 0 (which
    says a step is safe; a ramp to w2 <= 0 always stops the rotor) nor a number from a growing
    response (zeta < 0), nor a refusal of the points beside it. Beside it, the prototype-like
    point (100 -> 20 rad/s, omega_n 100 rad/s, zeta 0.1: a step's trough 100 - 80 (1 + 0.73) < 0
    stops it, so its value is positive) keeps its own value bit for bit."""
    from hydrocreep.engines.ramp_down import shortest_safe_ramp

    assert math.isnan(float(shortest_safe_ramp(w1, w2, wn, zeta)))
    alone = shortest_safe_ramp(100.0, 20.0, 100.0, 0.1)
    both = shortest_safe_ramp([100.0, w1], [20.0, w2], [100.0, wn], [0.1, zeta])
    assert float(alone) > 0.0 and np.array_equal(both[:1], np.atleast_1d(alone)) and math.isnan(both[1])


def test_above_linear_fidelity_the_ramp_goes_down_to_the_engines_boundary_where_integrated_ramps_stop_stopping() -> None:
    """A design (drawn over the typical ranges, tests/test_creep_boundary.random_machines, seed 5,
    the 777th) on the exact engine with a cavity load: the ramp's target is the engine's lowest
    stable flow, which an independent cavity integration brackets (tolerances of
    tests/test_creep_boundary.py), 2.7 % above the closed form's Q_BL; the reported T is where the
    integrated ramps to that flow stop stopping (1e-6 relative, as above); and the ramp of that
    duration keeps P_B above 0 in the integration, so the engine's motion is the integrated one
    (docs/derivations.md section 16). Of 1,000 such designs 3 are like it: elsewhere the two
    targets agree (the closed form is exact there) or the ramp cavitates (not given)."""
    from scipy.optimize import brentq
    from test_creep_boundary import ABOVE, BELOW, _stack, stops_at

    from hydrocreep.engines.ramp_down import gating_ramps
    from hydrocreep.model.assessment import assess_points

    m = Machine(Q_B=0.00080792538510071, P_A=9317811.26262349, delta=0.5620961321622502, T_s=31.821342690659808,
                T_c=0.00652440053799852, J=0.05274949313597033, V0=0.0031970471817103427, mu=0.029975301828504965,
                C_d=8119.547597526068, C_f=0.02522654899483865, C_s=2.2286403906335254e-08)
    t, f, c = (_stack([item]) for item in m.inputs())
    assessment = assess_points(t, f, c)
    ramp = gating_ramps(assessment, t, f, c, np.array(["cavity"], dtype=object), np.array([True]), True)
    assert ramp.fidelity == "nonlinear" and ramp.reason[0] == ""
    target, closed_form = float(ramp.to_flow[0]), float(assessment.lowest_stable_flow[0])
    assert target > closed_form * 1.02
    assert not stops_at(m, target * (1.0 + ABOVE), "cavity") and stops_at(m, target * (1.0 - BELOW), "cavity")
    shortest = float(ramp.time[0])
    assert shortest > 0 and reference_ramp_lowest(m, target, 0.0) < 0.0
    expected = brentq(lambda d: reference_ramp_lowest(m, target, d), shortest * (1 - 1e-3), shortest * (1 + 1e-3),
                      xtol=1e-14)
    assert shortest == pytest.approx(expected, rel=1e-6)
    assert all(reference_ramp_lowest(m, target, d) > 0.0 for d in np.linspace(shortest * (1 + 1e-5), 2 * shortest, 15))
    assert min(reference_ramp_lowest_pressure(m, target, shortest)) > 0.0

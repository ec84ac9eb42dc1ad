"""The mass-conserving cavity model and the margin k*, against an independent integration.

The reference below integrates Eq. 10 + 12 with scipy's ``solve_ivp`` (DOP853, rtol 1e-12), written
from the paper's equations alone (Eq. 1 for the displacements, Eq. 4, 5, 10, 12, 14), not from
hydrocreep's code: a slide until the speed reaches 0 (a stop) or the load pressure reaches 0 (a
cavity); in the cavity P_B = 0 and the void grows as ``dV_c/dt = Q_B - omega b/2pi`` until it is
refilled; a stick until the load pressure has fallen back to the start pressure. Extrema come
from events on their derivatives (d omega/dt = 0, dV_c/dt = 0), never from the largest sample.

Tolerances: the engine is exact (closed forms, roots to ~1e-13 s) and the reference is
integrated to rtol 1e-12, so times and volumes agree to about 1e-9 relative; 1e-7 leaves room
for the accumulation over a few phases and still tells a model error (the clamp model's
numbers differ by 10-100 %).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from reference_machine import Machine

runner = CliRunner()
TWO_PI = 2.0 * math.pi


def reference(m: Machine, duration: float) -> dict[str, list[float]]:
    """Stop times, refill times, largest void of each cavity and the speed maxima of the slides."""
    a, b = m.displacements
    bV0 = m.beta * m.V0
    leak = m.C_s * b / (TWO_PI * m.mu)

    def torque(omega: float, P_B: float) -> float:       # Eq. 12 (with Eq. 4 and 5), [N*m]
        return (a * m.P_A * (1 - m.C_f) - b * P_B * (1 + m.C_f) - m.C_d * m.mu * omega * (a + b)) / TWO_PI

    def slide(_: float, y: np.ndarray) -> list[float]:
        omega, P_B = y
        return [torque(omega, P_B) / m.J, (omega * b / TWO_PI - leak * P_B - m.Q_B) / bV0]   # Eq. 12, Eq. 10

    def cavity(_: float, y: np.ndarray) -> list[float]:
        omega, _V = y
        return [torque(omega, 0.0) / m.J, m.Q_B - omega * b / TWO_PI]

    def stick(_: float, y: np.ndarray) -> list[float]:
        return [(-leak * y[0] - m.Q_B) / bV0]

    def terminal(f, direction):
        f.terminal, f.direction = True, direction
        return f

    stops = terminal(lambda t, y: y[0], -1)
    cavitates = terminal(lambda t, y: y[1], -1)
    peaks = lambda t, y: slide(t, y)[0]  # noqa: E731 - d omega/dt = 0, not terminal
    peaks.direction = -1
    troughs = lambda t, y: slide(t, y)[0]  # noqa: E731 - d omega/dt = 0 upwards: a speed minimum
    troughs.direction = 1
    refills = terminal(lambda t, y: y[1], -1)
    widest = lambda t, y: cavity(t, y)[1]  # noqa: E731 - dV_c/dt = 0
    widest.direction = -1
    restarts = terminal(lambda t, y: y[0] - m.start_pressure, -1)
    found: dict[str, list[float]] = {"stops": [], "refills": [], "voids": [], "peaks": [], "peak_times": []}
    t, mode, state = 0.0, "slide", [0.0, m.start_pressure]
    options = {"method": "DOP853", "rtol": 1e-12, "atol": [1e-10, 1e-4]}
    while t < duration:
        if mode == "slide":
            sol = solve_ivp(slide, (t, duration), state, events=[stops, cavitates, peaks, troughs],
                            dense_output=True, **options)
            end = float(sol.t[-1])
            # a trough at or below zero speed within one step is a stop the sign test of the
            # step ends cannot see: locate it between the last peak and that trough
            dipped = [float(x) for x, y in zip(sol.t_events[3], sol.y_events[3]) if y[0] <= 0.0]
            if dipped and dipped[0] < end:
                left = max([t] + [float(x) for x in sol.t_events[2] if x < dipped[0]])
                end = brentq(lambda s, dense=sol.sol: float(dense(s)[0]), left, dipped[0], xtol=1e-15)
                found["peaks"] += [float(y[0]) for x, y in zip(sol.t_events[2], sol.y_events[2]) if x < end]
                found["peak_times"] += [float(x) for x in sol.t_events[2] if x < end]
                t, mode, state = end, "stick", [float(sol.sol(end)[1])]
                found["stops"].append(t)
                continue
            found["peaks"] += [float(y[0]) for y in sol.y_events[2]]
            found["peak_times"] += [float(x) for x in sol.t_events[2]]
            if sol.status != 1:
                break
            if sol.t_events[0].size:
                t, mode, state = float(sol.t_events[0][0]), "stick", [float(sol.y_events[0][0][1])]
                found["stops"].append(t)
            else:
                t, mode, state = float(sol.t_events[1][0]), "cavity", [float(sol.y_events[1][0][0]), 0.0]
        elif mode == "cavity":
            sol = solve_ivp(cavity, (t, duration), state, events=[refills, widest],
                            method="DOP853", rtol=1e-12, atol=[1e-10, 1e-16])
            found["voids"] += [float(y[1]) for y in sol.y_events[1]]
            if sol.status != 1:
                break
            t, mode, state = float(sol.t_events[0][0]), "slide", [float(sol.y_events[0][0][0]), 0.0]
            found["refills"].append(t)
        else:
            sol = solve_ivp(stick, (t, duration), state, events=[restarts], method="DOP853", rtol=1e-12, atol=[1e-4])
            if sol.status != 1:
                break
            t, mode, state = float(sol.t_events[0][0]), "slide", [0.0, m.start_pressure]
    return found


def engine(m: Machine, duration: float, cavitation: str = "cavity"):
    from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
    from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

    transformer = Transformer(9, 0.020, 0.035, math.radians(15), *(math.radians(120),) * 3, m.J, m.V0, m.T_s,
                              m.C_d, m.C_f, m.C_s, m.T_c)
    system = SlideSystem.from_design(transformer, Fluid(m.mu, m.beta), OperatingConditions(m.delta, m.P_A, m.Q_B))
    system = dataclasses.replace(system, impulse_torque=m.impulse)
    return simulate_stick_slip(system, duration, cavitation)


def test_the_prototype_at_26_l_min_stops_at_68_9_ms_with_the_cavity_model() -> None:
    m = Machine()
    ref = reference(m, 0.2)
    exact = engine(m, 0.2)
    assert ref["stops"][0] == pytest.approx(0.06885, abs=5e-6)   # 68.9 ms, as the issue's own integration
    assert exact.stop_times[:2] == pytest.approx(ref["stops"][:2], rel=1e-7)
    assert exact.restart_times[:1] == pytest.approx([0.06885 + (0.07651 - 0.06885)], abs=1e-4)
    cavities = [p for p in exact.phases if p.kind == "cavity" and p.start < 0.2]
    assert [p.end for p in cavities][:2] == pytest.approx(ref["refills"][:2], rel=1e-7)
    assert [p.largest_cavity for p in cavities][:2] == pytest.approx(ref["voids"][:2], rel=1e-7)
    volume, _refilled = exact.largest_cavity
    assert volume == pytest.approx(max(ref["voids"]), rel=1e-7) and volume == pytest.approx(3.2874e-6, rel=1e-4)
    # the clamp (a load that yields) runs through: the optimism the cavity model removes
    assert not engine(m, 0.2, "clamp").stop_times


def test_the_void_volume_of_the_trace_is_the_integral_of_the_deficit() -> None:
    exact = engine(Machine(), 0.07)
    cavity = next(p for p in exact.phases if p.kind == "cavity")
    t = np.linspace(cavity.start, cavity.end, 200_001)
    speed, _, _ = exact.trace(t)
    deficit = Machine().Q_B - speed * Machine().displacements[1] / TWO_PI
    integral = np.concatenate([[0.0], np.cumsum((deficit[1:] + deficit[:-1]) / 2 * np.diff(t))])
    # trapezoid rule on 200,000 steps of a smooth deficit: error ~ (h^2/12) max |V''| T ~ 1e-14 m^3
    assert np.max(np.abs(exact.cavity_volume(t) - integral)) < 1e-12
    assert abs(exact.cavity_volume(np.array([cavity.end]))[0]) < 1e-14


@pytest.mark.parametrize(("T_c", "boundary"), [(2.0, 32.43), (None, 32.07)])
def test_the_creep_boundary_moves_above_the_closed_form(T_c: float | None, boundary: float) -> None:
    """32.07 L/min with T_c of Eq. 4 is the issue's independent number; both sides checked on
    the reference and the engine, 0.02 L/min apart (the boundaries are printed to 0.01)."""
    horizon = 0.2   # three natural periods of 64.2 ms: the nonlinear fidelity's horizon
    for flow, stops in ((boundary - 0.02, True), (boundary + 0.02, False)):
        m = Machine(Q_B=flow / 60000, T_c=T_c)
        assert bool(reference(m, horizon)["stops"]) == stops, flow
        assert bool(engine(m, horizon).stop_times) == stops, flow


def test_the_nonlinear_margin_is_where_the_reference_starts_to_stop() -> None:
    from hydrocreep.engines.fidelity import nonlinear_judgement
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(CONFIGS / "prototype.yaml").spec
    judged = nonlinear_judgement(*spec.point_inputs(0), cavitation="cavity")
    assert judged.verdict == "creeps" and judged.limited_by == "creep" and 0.5 < judged.margin < 1.0
    horizon = 3 * 0.06422030085
    # the margin is the largest factor known not to stop, within the bisection's width 1e-4 of
    # the transition: just below it the reference runs through, 3e-4 above it the reference stops
    assert not reference(Machine(impulse_factor=judged.margin * (1 - 1e-5)), horizon)["stops"]
    assert reference(Machine(impulse_factor=judged.margin * (1 + 3e-4)), horizon)["stops"]


def _F(Z: float, zeta: float) -> float:
    """ln(1 - omega_min/omega_0) of the first trough (Eq. 30 with atan2), written out here."""
    root = math.sqrt(1 - zeta * zeta)
    alpha = math.atan2(root, zeta)
    theta = math.atan2(Z * root, 1 - zeta * Z)
    return math.log(Z) - 0.5 * math.log(1 - 2 * zeta * Z + Z * Z) + zeta * (alpha + theta + math.pi) / root


def test_the_linear_margin_is_k_star_of_the_closed_form() -> None:
    """Z is proportional to 1/(T_s - T_c) (Eq. 25) and Z0 does not depend on it: scaling the
    impulse by k turns Z into Z/k; the k where the trough F(Z/k, zeta) reaches 0 is Z/Z0."""
    document = json.loads(runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json",
                                              "--fidelity", "linear"]).stdout)
    for point in document["points"]:
        Z, zeta = point["creep_index"], point["damping_ratio"]
        low, high = 1e-3, 1e3      # F(Z/low) > 0 (no creep), F(Z/high) < 0
        for _ in range(200):
            middle = math.sqrt(low * high)
            low, high = (middle, high) if _F(Z / middle, zeta) > 0 else (low, middle)
        assert point["margin"] == pytest.approx(low, rel=1e-9)
        assert point["margins"] == {"linear": point["margin"]} and point["margin_limited_by"] == "creep"


def test_the_rated_point_is_limited_by_breakaway_at_nonlinear_fidelity() -> None:
    """At 40 L/min no impulse the supply can give stops the start-up: the margin is the
    breakaway limit |V_A| P_A (1 - C_f)/2pi / (T_s - T_c) (Eq. 12 at rest with P_B = 0), less
    the search's gap of 1e-6 of it (fidelity.LIMIT_GAP)."""
    document = json.loads(runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json",
                                              "--fidelity", "nonlinear"]).stdout)
    rated = next(p for p in document["points"] if p["point"] == "rated")
    a, _ = Machine().displacements
    limit = a * 10e6 * (1 - 0.0537) / TWO_PI / (30.1 - 2.0)
    assert rated["margin_limited_by"] == "breakaway"
    assert rated["margin"] == pytest.approx(limit * (1 - 1e-6), rel=1e-9)
    assert not reference(Machine(Q_B=40 / 60000, impulse_factor=limit * (1 - 1e-6)), 3 * 0.06422)["stops"]


def test_simulate_headline_numbers_do_not_depend_on_the_samples() -> None:
    def summary(*extra: str) -> dict:
        result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--point", "rated",
                                     "--duration", "0.4 s", "-f", "json", *extra])
        assert result.exit_code == 0, result.output
        return json.loads(result.stdout)["summary"]

    dense, sparse = summary(), summary("--samples", "3")
    for name in ("peak_speed", "overshoot", "peak_time", "mean_speed", "min_load_pressure", "pressure_swing",
                 "stick_fraction", "largest_cavity_volume", "cavity_refill_time", "settling_time"):
        assert sparse[name] == dense[name], name
    ref = reference(Machine(Q_B=40 / 60000), 0.4)
    # the peak is the first maximum of the first slide after the cavity (the true extremum)
    assert dense["peak_speed"] == pytest.approx(max(ref["peaks"]), rel=1e-9)
    assert dense["largest_cavity_volume"] == pytest.approx(max(ref["voids"]), rel=1e-7)
    assert dense["cavitation"] == "cavity"


def test_a_settling_time_beyond_the_window_is_null_and_said() -> None:
    result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--point", "rated",
                                 "--duration", "0.4 s", "-f", "json"])
    summary = json.loads(result.stdout)["summary"]
    # zeta = 0.012: the 2 % band is reached only after ln(50)/(zeta omega_n) ~ 3.3 s
    assert summary["settling_time"] is None
    assert any("beyond the window" in w for w in summary["warnings"])


def test_the_spec_declares_the_cavitation_model(tmp_path: Path) -> None:
    yielding = tmp_path / "yielding.yaml"
    yielding.write_text((CONFIGS / "prototype.yaml").read_text() + "load: {type: constant-flow, cavitation: clamp}\n")
    result = runner.invoke(app, ["simulate", str(yielding), "-f", "json"])
    assert json.loads(result.stdout)["summary"]["cavitation"] == "clamp"
    assert json.loads(result.stdout)["summary"]["verdict"] == "stable"
    override = runner.invoke(app, ["simulate", str(yielding), "-f", "json", "--cavitation", "cavity"])
    assert json.loads(override.stdout)["summary"]["verdict"] == "creeps"
    throttled = tmp_path / "throttled.yaml"
    text = (CONFIGS / "prototype.yaml").read_text().replace(", load_flow: 26 L/min", "").replace(", load_flow: 40 L/min", "")
    throttled.write_text(text + "load:\n  type: throttle\n  coefficient: 1.3 L/min/bar^0.5\n  cavitation: cavity\n")
    refused = runner.invoke(app, ["judge", str(throttled)])
    assert refused.exit_code == 2
    assert "throttled.yaml:" in refused.stderr and "takes no cavitation model" in refused.stderr


def test_the_angles_where_the_pistons_cannot_break_away() -> None:
    """Checked by brute force: the displacements of the pistons facing each port summed at
    200,001 rotor angles of one pitch (hydrocreep.engines.numerical.piston_displacements, the sum over the
    pistons itself, not the fast segment form the search uses), and Eq. 12 at rest with P_B >= 0:
    the rotor breaks away only where P_A D_A (1 - C_f) > T_s - T_c and D_B > 0."""
    from hydrocreep.engines.fidelity import no_breakaway_angles
    from hydrocreep.engines.numerical import piston_displacements, piston_layout
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(CONFIGS / "prototype.yaml").spec
    transformer, fluid, conditions = spec.point_inputs(0)
    ranges, fraction = no_breakaway_angles(transformer, fluid, conditions)
    pitch = TWO_PI / 9
    phi = np.linspace(0.0, pitch, 200_001)
    D_A, D_B = piston_displacements(piston_layout(transformer, conditions.swash_angle), phi)
    blocked = (10e6 * D_A * (1 - 0.0537) <= 30.1 - 2.0) | (D_B <= 0)
    # the grid's spacing is pitch/200,000: the fraction agrees to a few of them
    assert fraction == pytest.approx(np.mean(blocked), abs=5e-5)
    assert 0.2 < fraction < 0.45    # about a third of the pitch on the prototype
    inside = np.zeros_like(phi, dtype=bool)
    for low, high in ranges:
        inside |= (phi > low) & (phi < high)
    assert np.count_nonzero(inside != blocked) <= 2 * len(ranges) + 2   # only at the located edges


@pytest.mark.slow
def test_a_point_with_angles_that_cannot_break_away_is_never_stable() -> None:
    document = json.loads(runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json",
                                              "--fidelity", "piston"]).stdout)
    for point in document["points"]:
        assert point["no_breakaway_angles"]["fraction"] > 0.2
        assert point["verdict"] in ("creeps", "no-breakaway") and not point["passed"]
        assert point["margin_limited_by"] in ("creep", "breakaway")


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_the_piston_models_load_pressure_never_falls_below_zero_at_rest_either(cavitation: str) -> None:
    """A stuck rotor's load pressure falls while the load draws: where it reaches 0 before the
    pistons at the rotor's angle can break it away, the cavitation model holds it at 0 and the
    rotor cannot restart (the breakaway margin at rest only grows as P_B falls). Before, the
    stick phase had no such event, and the prototype's load pressure fell to -5.8 MPa."""
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import PistonPorts, piston_breakaway_pressure, piston_layout
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.simulate import run_simulation

    run = run_simulation(str(CONFIGS / "prototype.yaml"), point="low-flow", model="piston", duration=1.5,
                         cavitation=cavitation)
    assert float(np.min(run.pressure)) >= 0.0
    stalls = [note for note in run.summary.warnings if note.code == "stalled"]
    if stalls:
        loaded = load_spec(CONFIGS / "prototype.yaml")
        transformer, fluid, conditions = loaded.spec.point_inputs(0)
        system = SlideSystem.from_design(transformer, fluid, conditions)
        pistons = PistonPorts(piston_layout(transformer, conditions.swash_angle))
        angle = math.radians(dict(stalls[0].values)["angle"])
        assert piston_breakaway_pressure(system, pistons, angle) is None
        assert run.trace.restart_times == [] or run.trace.restart_times[-1] < dict(stalls[0].values)["time"]


def _clamp_reference_stops(m: Machine, duration: float) -> bool:
    """Whether the start-up stops within ``duration`` with the clamp model (a load that yields),
    written from Eq. 10 + 12 alone: a slide until the speed reaches 0 (a stop) or the load
    pressure reaches 0; there P_B is held at 0 and the rotor accelerates by Eq. 12 at P_B = 0
    until it delivers the demand (omega b/2pi = Q_B), then slides again from P_B = 0."""
    _a, b = m.displacements

    def slide(_: float, y: np.ndarray) -> list[float]:
        return list(m.rates(y[0], y[1], m.Q_B))

    def held(_: float, y: np.ndarray) -> list[float]:
        return [m.rates(y[0], 0.0, m.Q_B)[0]]

    def terminal(f, direction):
        f.terminal, f.direction = True, direction
        return f

    stops = terminal(lambda t, y: y[0], -1)
    cavitates = terminal(lambda t, y: y[1], -1)
    delivers = terminal(lambda t, y: y[0] * b / TWO_PI - m.Q_B, 1)
    t, state, mode = 0.0, [0.0, m.start_pressure], "slide"
    while t < duration:
        if mode == "slide":
            sol = solve_ivp(slide, (t, duration), state, events=[stops, cavitates], method="DOP853", rtol=1e-12,
                            atol=[1e-10, 1e-4], max_step=duration / 2000)
            if sol.status != 1:
                return False
            if sol.t_events[0].size:
                return True
            t, state, mode = float(sol.t_events[1][0]), [float(sol.y_events[1][0][0])], "held"
        else:
            sol = solve_ivp(held, (t, duration), state, events=[delivers], method="DOP853", rtol=1e-12, atol=[1e-10])
            if sol.status != 1:
                return False
            t, state, mode = float(sol.t_events[0][0]), [float(sol.y_events[0][0][0]), 0.0], "slide"
    return False


def test_a_margin_with_no_stop_below_the_breakaway_limit_is_limited_by_breakaway(tmp_path: Path) -> None:
    """The prototype's 26 L/min point with a load that yields (clamp): no impulse below the
    breakaway limit stops the start-up (the independent clamp reference above, at impulses up to
    1e-6 below the limit), and the bisection's last bracket ends at the limit itself. The margin
    is the breakaway limit's, not a creep margin: before, it was labelled ``creep``."""
    yielding = tmp_path / "yielding.yaml"
    yielding.write_text((CONFIGS / "prototype.yaml").read_text() + "load: {type: constant-flow, cavitation: clamp}\n")
    document = json.loads(runner.invoke(app, ["judge", str(yielding), "-f", "json", "--fidelity", "nonlinear"]).stdout)
    low_flow = next(p for p in document["points"] if p["point"] == "low-flow")
    a, _ = Machine().displacements
    limit = a * 10e6 * (1 - 0.0537) / TWO_PI / (30.1 - 2.0)   # Eq. 12 at rest with P_B = 0
    horizon = 3 * 0.06422030085
    for factor in (1.0, 1.1, 1.2, 1.23, limit * (1 - 1e-4), limit * (1 - 1e-6)):
        assert not _clamp_reference_stops(Machine(impulse_factor=factor), horizon), factor
    assert low_flow["margin_limited_by"] == "breakaway"
    assert low_flow["breakaway_margin"] == pytest.approx(limit, rel=1e-12)
    # the largest factor known not to stop, within the bisection's relative width of the limit
    assert limit * (1 - 1e-4) <= low_flow["margin"] <= limit


def test_a_margin_limited_by_breakaway_is_gated_by_its_own_key(tmp_path: Path) -> None:
    """configs/flywheel-overdamped.yaml with its 10 MPa points at 30 deg: its margins at nonlinear fidelity are breakaway limits
    (1.24 at 10 MPa, 7.02 at 20.7 MPa: a_A P_A (1 - C_f)/2pi/(T_s - T_c), T_c of Eq. 4), the first
    two below its min_margin 1.5. They are no creep margins, so min_margin does not fail them (the
    10 MPa points fail cannot-start only: their pistons cannot break the rotor away at a third of
    the angles); min_breakaway_margin 1.3 fails them with rule low-breakaway-margin, and the gate
    line says so."""
    spec = (CONFIGS / "flywheel-overdamped.yaml").read_text().replace("swash_angle: 45 deg", "swash_angle: 30 deg")
    at_30 = tmp_path / "flywheel-30.yaml"
    at_30.write_text(spec)

    def judged(path: Path, output: str) -> str:
        return runner.invoke(app, ["judge", str(path), "--fidelity", "nonlinear", "-f", output],
                             env={"COLUMNS": "200"}).stdout

    points = json.loads(judged(at_30, "json"))["points"]
    assert [p["margin_limited_by"] for p in points] == ["breakaway"] * 3
    assert all(p["margin"] < 1.5 for p in points[:2]) and points[2]["passed"]
    junit = judged(at_30, "junit")
    assert junit.count('type="cannot-start"') == 2 and 'type="low-margin"' not in junit
    strict = tmp_path / "strict.yaml"
    strict.write_text(spec.replace("  min_margin: 1.5", "  min_margin: 1.5\n  min_breakaway_margin: 1.3"))
    judged_strict = json.loads(judged(strict, "json"))["points"]
    assert [p["passed"] for p in judged_strict] == [False, False, True]
    assert all(p["min_breakaway_margin"] == 1.3 for p in judged_strict)
    junit = judged(strict, "junit")
    assert junit.count('type="low-breakaway-margin"') == 2 and 'type="low-margin"' not in junit
    assert ("gate: stable with margin >= 1.5 and breakaway margin >= 1.3 (nonlinear); below it: "
            "low-flow (breakaway margin), test-26 (breakaway margin)") in judged(strict, "text")


def test_the_largest_void_of_a_repeating_creep_is_its_first() -> None:
    """At 26 L/min every creep cycle draws the same void; the ones solved again (not copied)
    differ from the first at rounding. The refill time reported is the first void's, as the
    independent integration finds it, not whichever repeat rounding made the largest."""
    result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--point", "low-flow",
                                 "--duration", "1 s", "-f", "json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)["summary"]
    ref = reference(Machine(Q_B=26 / 60000), 0.2)
    assert max(ref["voids"]) / min(ref["voids"]) - 1 < 1e-6       # the voids repeat
    # the integration's refill times carry its rtol of 1e-12 over some 0.03 s
    assert summary["cavity_refill_time"] == pytest.approx(ref["refills"][0], rel=1e-8)
    assert summary["cavity_refill_time"] < 0.2

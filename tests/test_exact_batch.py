"""The exact engine on arrays (hydrocreep.engines.exact_batch) against the scalar engine, an
independent integration, and itself however the points are batched.

The scalar engine (hydrocreep.engines.exact.simulate_stick_slip) is the reference of the first
tests: the batch evaluates the same closed forms with the same expressions and locates the events
by the same Brent iteration, so its first stop times are expected bit-identical where numpy's
float64 transcendental functions are the C library's (x86-64 without AVX-512); the tolerance
asserted is 1e-12 relative, a thousand times the Brent tolerance (4 ulp), so that a last-bit
difference of exp or sin elsewhere passes and a wrong phase (a time off by a fraction of a
period) fails. Verdicts (stop or not) and the margins k* of a bisection are asserted equal: each
is a probe whose every step is decided by a stop that is the same in both engines. The margins
the tool reports interpolate the engine's signed least speed instead (Brent's method,
docs/derivations.md section 23): they are asserted on the stable side of the scalar engine's
boundary and within the margin's stated width of it, and the measure's sign is asserted to be
the stop.

The independent reference integrates Eq. 10 + 12 with the cavity and clamp models by scipy's
solve_ivp (DOP853, rtol 1e-11) with events, from the paper's equations alone (tests/reference_machine.py).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pytest
from scipy.optimize import brentq as scipy_brentq

from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
from hydrocreep.engines.exact_batch import (
    SlideSystems,
    brentq_arrays,
    cavitation_codes,
    first_stops,
    lowest_speeds_within,
    start_up_stops,
    stops_within,
)
from hydrocreep.engines.fidelity import (
    HORIZON_PERIODS,
    LIMIT_GAP,
    MARGIN_RTOL,
    breakaway_limit,
    engine_margin,
    engine_margins,
    nonlinear_judgement,
    nonlinear_judgements,
    nonlinear_passes,
)
from hydrocreep.engines.roots import brentq_bracket_arrays
from hydrocreep.model.assessment import Verdict
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from reference_machine import Machine, integrated_first_stop

DEG = math.pi / 180
TWO_PI = 2.0 * math.pi


def random_designs(count: int, seed: int) -> tuple[Transformer, Fluid, OperatingConditions]:
    """Designs drawn within the typical ranges of docs/quantities.md (log-uniform where a range
    spans decades), on the prototype's geometry (9 pistons of 20 mm on 35 mm, 15 deg, 120 deg ports)."""
    rng = np.random.default_rng(seed)

    def log_uniform(low: float, high: float) -> np.ndarray:
        return np.exp(rng.uniform(math.log(low), math.log(high), count))

    transformer = Transformer(
        piston_count=9, piston_diameter=0.02, pitch_radius=0.035, swash_inclination=15 * DEG,
        wrap_angle_A=120 * DEG, wrap_angle_B=120 * DEG, wrap_angle_T=120 * DEG, rotor_inertia=log_uniform(1e-3, 0.3),
        fluid_volume=log_uniform(1e-4, 1e-2), static_friction_torque=rng.uniform(5.0, 60.0, count),
        viscous_loss=log_uniform(3e3, 3e5), mechanical_loss=rng.uniform(0.0, 0.15, count),
        leakage_coefficient=log_uniform(1e-10, 1e-7), coulomb_friction_torque=rng.uniform(0.0, 5.0, count))
    fluid = Fluid(viscosity=log_uniform(0.005, 0.2), compressibility=1.0 / rng.uniform(0.5e9, 2e9, count))
    conditions = OperatingConditions(rng.uniform(10.0, 100.0, count) * DEG, rng.uniform(5e6, 30e6, count),
                                     rng.uniform(2.0, 80.0, count) / 60000)
    return transformer, fluid, conditions


def starting(count: int, seed: int) -> SlideSystems:
    """The random designs whose rotor breaks away (the ones with a start-up to simulate)."""
    systems = SlideSystems.from_design(*random_designs(count, seed), count)
    keep = [k for k in range(count) if systems.system(k).breaks_away and math.isfinite(systems.natural_frequency[k])]
    return systems.take(np.array(keep, dtype=np.intp))


def horizon(systems: SlideSystems) -> np.ndarray:
    return HORIZON_PERIODS * 2.0 * math.pi / systems.natural_frequency


def scalar_stop(system: SlideSystem, cavitation: str) -> float:
    """The scalar engine's first stop of the start-up [s], inf without one."""
    run = simulate_stick_slip(system, HORIZON_PERIODS * 2.0 * math.pi / system.natural_frequency, cavitation,
                              until_stop=True)
    return run.stop_times[0] if run.stop_times else math.inf


@pytest.fixture(scope="module")
def designs() -> SlideSystems:
    systems = starting(320, seed=7)
    assert len(systems) >= 250
    return systems


def test_the_batch_systems_are_the_scalar_ones() -> None:
    """Built from arrays in one go, each point's constants are those SlideSystem.from_design gives it alone."""
    from hydrocreep.model.design import point_of

    inputs = random_designs(50, seed=3)
    systems = SlideSystems.from_design(*inputs, 50)
    for k in range(50):
        assert systems.system(k) == SlideSystem.from_design(*(point_of(item, k) for item in inputs))


@pytest.mark.parametrize("cavitation", ["cavity", "clamp", "ignore"])
@pytest.mark.parametrize("factor", [1.0, 0.5, 2.0])
def test_first_stops_are_the_scalar_engines(designs: SlideSystems, cavitation: str, factor: float) -> None:
    """>= 250 random designs, the start-up with the impulse scaled by ``factor``: the same stops at the same times."""
    limit = designs.breakaway_limit
    rows = np.nonzero(factor < limit * (1 - 1e-12))[0]
    systems = designs.take(rows, impulse_torque=factor * designs.impulse_torque[rows])
    found = first_stops(systems, np.zeros(len(systems)), systems.start_pressure, horizon(systems),
                        cavitation_codes(cavitation, len(systems)))
    reference = np.array([scalar_stop(systems.system(k), cavitation) for k in range(len(systems))])
    assert np.array_equal(np.isfinite(found), np.isfinite(reference))
    stopped = np.isfinite(reference)
    assert 0.1 < stopped.mean() < 0.9    # both outcomes are exercised
    np.testing.assert_allclose(found[stopped], reference[stopped], rtol=1e-12, atol=0)


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_stops_within_decides_as_the_located_stops(designs: SlideSystems, cavitation: str) -> None:
    """stops_within locates only the roots that decide a stop; it says the same as first_stops,
    from the start-ups and from a state the rotor is running in (half its steady speed)."""

    codes = cavitation_codes(cavitation, len(designs))
    for speed, pressure in ((np.zeros(len(designs)), designs.start_pressure),
                            (0.5 * designs.steady_speed, designs.pressure_for(0.5 * designs.steady_speed, 0.0))):
        located = first_stops(designs, speed, pressure, horizon(designs), codes)
        assert np.array_equal(stops_within(designs, speed, pressure, horizon(designs), codes), np.isfinite(located))


@pytest.mark.parametrize("cavitation", ["cavity", "clamp", "ignore"])
def test_the_least_speed_is_at_or_below_zero_exactly_where_the_rotor_stops(designs: SlideSystems, cavitation: str) -> None:
    """lowest_speeds_within's sign is stops_within's answer, from the start-ups, with the impulse
    halved and doubled, and from a running state (half the steady speed); it is finite."""
    codes = cavitation_codes(cavitation, len(designs))
    for factor in (0.5, 1.0, 2.0):
        rows = np.nonzero(factor < designs.breakaway_limit * (1 - 1e-12))[0]
        systems = designs.take(rows, impulse_torque=factor * designs.impulse_torque[rows])
        for speed, pressure in ((np.zeros(len(systems)), systems.start_pressure),
                                (0.5 * systems.steady_speed, systems.pressure_for(0.5 * systems.steady_speed, 0.0))):
            lowest = lowest_speeds_within(systems, speed, pressure, horizon(systems), codes[rows])
            stopped = stops_within(systems, speed, pressure, horizon(systems), codes[rows])
            assert np.isfinite(lowest).all()
            assert np.array_equal(lowest <= 0.0, stopped)
        assert 0.05 < np.mean(lowest_speeds_within(systems, np.zeros(len(systems)), systems.start_pressure,
                                                   horizon(systems), codes[rows]) <= 0.0) < 0.95   # both exercised


def scalar_stops(system: SlideSystem, cavitation: str, factor: float) -> bool:
    return math.isfinite(scalar_stop(dataclasses.replace(system, impulse_torque=factor * system.impulse_torque),
                                     cavitation))


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_interpolated_margins_are_on_the_scalar_engines_stable_side(designs: SlideSystems, cavitation: str) -> None:
    """60 designs, the margins the tool reports (interpolated on the least speed): the verdict and what
    limits k* are the bisection's; k* does not stop on the scalar engine and, limited by creep,
    k* (1 + MARGIN_RTOL) does (the stated width); so both searches' k* lie within that width."""
    sample = designs.take(np.arange(60))
    codes = cavitation_codes(cavitation, 60)
    span = horizon(sample)

    def measured(points: np.ndarray, factors: np.ndarray) -> np.ndarray:
        scaled = sample.take(points, impulse_torque=factors * sample.impulse_torque[points])
        return lowest_speeds_within(scaled, np.zeros(points.size), scaled.start_pressure, span[points], codes[points])

    gates = [1.1 if k % 2 else None for k in range(60)]
    found = engine_margins(measured, sample.breakaway_limit.tolist(), gates)
    creep = 0
    for k, (margin, limited_by) in enumerate(found):
        bisected, by = reference_margin(sample.system(k), cavitation, gates[k])
        assert limited_by == by and (margin >= 1.0) == (bisected >= 1.0)
        if gates[k] is not None:
            assert (margin >= 1.1) == (bisected >= 1.1)
        if margin > 0.0:
            assert not scalar_stops(sample.system(k), cavitation, margin)
        if limited_by == "creep" and margin > 0.0:
            creep += 1
            assert scalar_stops(sample.system(k), cavitation, margin * (1.0 + MARGIN_RTOL))
            assert abs(margin / bisected - 1.0) <= MARGIN_RTOL
    assert creep > 20


def reference_margin(system: SlideSystem, cavitation: str, gate: float | None) -> tuple[float, str]:
    """The margin of one point bisected with the scalar engine deciding every probe (the code
    nonlinear_judgement ran before the batch engine)."""
    def stops(factor: float) -> bool:
        return math.isfinite(scalar_stop(dataclasses.replace(system, impulse_torque=factor * system.impulse_torque),
                                         cavitation))

    return engine_margin(stops, breakaway_limit(system), gate=gate)


def margins(systems: SlideSystems, cavitation: str, gates: list[float | None]) -> list[tuple[float, str]]:
    codes = cavitation_codes(cavitation, len(systems))
    span = horizon(systems)

    def stops(points: np.ndarray, factors: np.ndarray) -> np.ndarray:
        scaled = systems.take(points, impulse_torque=factors * systems.impulse_torque[points])
        return start_up_stops(scaled, span[points], codes[points])

    return engine_margins(stops, systems.breakaway_limit.tolist(), gates)


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_margins_are_the_scalar_engines_on_a_sample(designs: SlideSystems, cavitation: str) -> None:
    """40 of the designs (the rest in the slow test): k* identical to the bit, and what limits it."""
    sample = designs.take(np.arange(40))
    gates = [1.1 if k % 2 else None for k in range(40)]
    found = margins(sample, cavitation, gates)
    assert found == [reference_margin(sample.system(k), cavitation, gates[k]) for k in range(40)]
    assert {by for _, by in found} == {"creep", "breakaway"}


@pytest.mark.slow
@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_margins_are_the_scalar_engines(designs: SlideSystems, cavitation: str) -> None:
    """Every design (>= 250): k* identical to the bit, and what limits it."""
    gates = [1.1] * len(designs)
    found = margins(designs, cavitation, gates)
    assert found == [reference_margin(designs.system(k), cavitation, 1.1) for k in range(len(designs))]


def test_a_point_alone_is_the_point_among_a_thousand() -> None:
    """Bit-identical stop times and margins for a point judged alone and among 1,000 others."""
    systems = starting(1200, seed=11).take(np.arange(1000))
    codes = cavitation_codes(["cavity", "clamp"] * 500, 1000)
    together = first_stops(systems, np.zeros(1000), systems.start_pressure, horizon(systems), codes)
    assert np.isfinite(together).any() and not np.isfinite(together).all()
    for k in (0, 1, 2, 3, 500, 999):
        one = systems.take(np.array([k]))
        alone = first_stops(one, np.zeros(1), one.start_pressure, horizon(one), codes[[k]])
        assert alone[0] == together[k] or (math.isinf(alone[0]) and math.isinf(together[k]))
    sample = systems.take(np.arange(60))
    gates: list[float | None] = [1.1] * 60
    many = margins(sample, "cavity", gates)
    for k in (0, 7, 31, 59):
        assert margins(sample.take(np.array([k])), "cavity", [1.1]) == [many[k]]


def test_judgements_of_many_points_are_each_points_alone() -> None:
    """nonlinear_judgements (the arrays) against nonlinear_judgement of each point: the same judgements."""
    from hydrocreep.model.assessment import assess_points
    from hydrocreep.model.design import point_of

    inputs = random_designs(30, seed=5)
    linear = list(assess_points(*inputs).verdicts())
    together = nonlinear_judgements(*inputs, linear, ["cavity", "clamp"] * 15, gates=[1.1] * 30)
    simulated = 0
    for k in range(30):
        point = [point_of(item, k) for item in inputs]
        if linear[k] in (Verdict.STABLE, Verdict.CREEPS):
            assert together[k] == nonlinear_judgement(*point, ["cavity", "clamp"][k % 2], gate=1.1)
            simulated += 1
        else:
            assert together[k].verdict is linear[k] and math.isnan(together[k].margin)
    assert simulated > 15


# --- an independent integration of Eq. 10 + 12 with the cavitation models ---------------------

POINTS = [Machine(), Machine(Q_B=40 / 60000), Machine(Q_B=10 / 60000), Machine(impulse_factor=0.6),
          Machine(J=0.004), Machine(Q_B=30 / 60000, impulse_factor=1.2)]


@pytest.mark.parametrize("model", ["cavity", "clamp"])
def test_first_stops_against_an_integration(model: str) -> None:
    """Six points of the prototype (creeping and not, cavitating in each model): the same verdict,
    the stop time to 1e-7 relative (the integration's events are good to ~1e-9; a phase model
    that is wrong, a void not refilled or refilled twice, moves the stop by percent)."""
    systems = SlideSystems.of([dataclasses.replace(SlideSystem.from_design(*m.inputs()),
                                                   impulse_torque=m.impulse) for m in POINTS])
    found = first_stops(systems, np.zeros(len(POINTS)), systems.start_pressure, horizon(systems),
                        cavitation_codes(model, len(POINTS)))
    reference = np.array([integrated_first_stop(m, model) for m in POINTS])
    assert np.array_equal(np.isfinite(found), np.isfinite(reference))
    assert 0 < np.isfinite(reference).sum() < len(POINTS)
    stopped = np.isfinite(reference)
    np.testing.assert_allclose(found[stopped], reference[stopped], rtol=1e-7)


# --- edge cases -------------------------------------------------------------------------------

def test_a_start_up_that_never_stops_is_limited_by_breakaway() -> None:
    """An overdamped flywheel: no impulse up to the breakaway limit stops it, so k* is that limit,
    a P_A (1 - C_f)/(2 pi (T_s - T_c)) by Eq. 12 at rest with P_B = 0 (written out here), less the
    search's LIMIT_GAP (1e-6 of it)."""
    m = Machine(J=2.0, C_d=2e6, Q_B=40 / 60000)
    system = dataclasses.replace(SlideSystem.from_design(*m.inputs()), impulse_torque=m.impulse)
    systems = SlideSystems.of([system])
    assert not start_up_stops(systems, horizon(systems), cavitation_codes("cavity", 1))[0]
    a, _ = m.displacements
    limit = a * m.P_A * (1 - m.C_f) / (TWO_PI * m.impulse)
    (margin, limited_by), = margins(systems, "cavity", [None])
    assert limited_by == "breakaway"
    assert margin == pytest.approx(limit * (1.0 - LIMIT_GAP), rel=1e-11)
    assert (margin, limited_by) == reference_margin(system, "cavity", None)


def test_a_start_up_that_stops_in_its_first_slide() -> None:
    """Without a held load (``ignore``) the creeping prototype stops in its first slide: at the first
    zero of Eq. 18's closed form from the start state (0, (T_s - T_c)/J), located here by scipy."""
    m = Machine()
    system = dataclasses.replace(SlideSystem.from_design(*m.inputs()), impulse_torque=m.impulse)
    systems = SlideSystems.of([system])
    (found,) = first_stops(systems, np.zeros(1), systems.start_pressure, horizon(systems), cavitation_codes("ignore", 1))
    wn, zeta, w0 = system.natural_frequency, system.damping_ratio, system.steady_speed
    wd = wn * math.sqrt(1 - zeta * zeta)
    s0 = m.impulse / m.J

    def speed(t: float) -> float:   # Eq. 20 corrected: x = e^(-zeta wn t) [x0 cos + (s0 + zeta wn x0)/wd sin]
        return w0 + math.exp(-zeta * wn * t) * (-w0 * math.cos(wd * t) + (s0 - zeta * wn * w0) / wd * math.sin(wd * t))

    trough = math.pi / wd + math.atan2(s0 - zeta * wn * w0, -w0 * wd) / wd   # past the first peak
    reference = scipy_brentq(speed, 0.6 * math.pi / wd, trough, xtol=1e-15)
    assert found == pytest.approx(reference, rel=1e-12)


def test_the_margin_search_of_many_is_that_of_one() -> None:
    """engine_margins against engine_margin on stops given by a known threshold: 0 below 1e-6,
    the breakaway limit above it, and the threshold to the bisection's width between."""
    thresholds = [1e-7, 0.3, 0.999, 1.0, 1.05, 1.1, 2.5, 7.0, 50.0]
    limits = [10.0] * len(thresholds)
    gates: list[float | None] = [1.1, None, 1.1, 1.1, None, 1.1, 1.1, None, 1.1]
    found = engine_margins(lambda rows, k: k > np.array(thresholds)[rows], limits, gates)
    alone = [engine_margin(lambda k, c=c: k > c, 10.0, gate=g) for c, g in zip(thresholds, gates)]
    assert found == alone
    assert found[0] == (0.0, "creep") and found[-1][1] == "breakaway"
    for (margin, _), threshold in zip(found[1:-1], thresholds[1:-1]):
        assert threshold / (1 + 1e-4) <= margin <= threshold


def test_passes_is_one_simulation_at_the_gate() -> None:
    """nonlinear_passes: the point passes where its bisected margin is at least the gate."""
    for m in POINTS:
        judged = nonlinear_judgement(*m.inputs(), gate=1.1)
        assert nonlinear_passes(*m.inputs(), 1.1) == (judged.verdict is Verdict.STABLE and judged.margin >= 1.1)


def test_brent_on_arrays_is_scipys() -> None:
    """brentq_arrays against scipy.optimize.brentq on 200 cubics: the same roots, to the bit (the
    same iteration), with the scalar engine's tolerances."""
    rng = np.random.default_rng(2)
    shift, scale = rng.uniform(-1.0, 1.0, 200), rng.uniform(0.1, 10.0, 200)

    def f(rows: np.ndarray, x: np.ndarray) -> np.ndarray:
        return scale[rows] * (x - shift[rows]) ** 3 + (x - shift[rows])

    found = brentq_arrays(f, np.full(200, -2.0), np.full(200, 2.5))
    reference = [scipy_brentq(lambda x, k=k: float(f(np.array([k]), np.array([x]))[0]), -2.0, 2.5,
                              xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200) for k in range(200)]
    assert found.tolist() == reference


def test_brent_keeps_each_bracket_it_ends_with() -> None:
    """brentq_bracket_arrays on 200 cubics (and 20 with a root at an end): each root and the end
    beside it bracket scipy's root (f of opposite signs, or f(root) = 0 and the two equal) within
    the requested 1e-12 of it, and the root is scipy's own with the same tolerances."""
    rng = np.random.default_rng(3)
    shift, scale = rng.uniform(-1.0, 1.0, 220), rng.uniform(0.1, 10.0, 220)
    shift[200:] = 2.5   # a root at the bracket's upper end

    def f(rows: np.ndarray, x: np.ndarray) -> np.ndarray:
        return scale[rows] * (x - shift[rows]) ** 3 + (x - shift[rows])

    root, at_root, other = brentq_bracket_arrays(f, np.full(220, -2.0), np.full(220, 2.5), 0.0, 1e-12)
    every = np.arange(220)
    assert at_root.tolist() == f(every, root).tolist()
    f_other = f(every, other)
    assert np.all((at_root == 0.0) & (other == root) | (np.sign(at_root) == -np.sign(f_other)))
    assert np.all(np.abs(other - root) <= 1e-12 * np.abs(root))
    reference = [scipy_brentq(lambda x, k=k: float(f(np.array([k]), np.array([x]))[0]), -2.0, 2.5,
                              xtol=0.0 + 1e-300, rtol=1e-12, maxiter=200) for k in range(220)]
    assert root == pytest.approx(reference, rel=2e-12)


# --- the step-down floor on the engine --------------------------------------------------------

def step_horizon(system: SlideSystem) -> float:
    """Three natural periods and three decay times, at most 30 periods (load_changes' horizon)."""
    period = TWO_PI / system.natural_frequency
    return min(3.0 * period + 3.0 / (system.damping_ratio * system.natural_frequency), 30.0 * period)


def step_stops(system: SlideSystem, cavitation: str, flow: float) -> bool:
    """Whether the scalar engine's rotor, running steadily, stops after a step of the demand to ``flow`` at t = 0."""
    return bool(simulate_stick_slip(system, step_horizon(system), cavitation, until_stop=True, steady_start=True,
                                    load_steps=[(0.0, flow)]).stop_times)


def reference_floor(system: SlideSystem, cavitation: str) -> float:
    """The floor bisected with the scalar engine deciding every step (the code engine_floors ran
    before the batch engine): from the steady state, the demand stepped at t = 0."""
    def stops(flow: float) -> bool:
        return step_stops(system, cavitation, flow)

    if not stops(0.0):
        return 0.0
    low, high = 0.0, system.load_flow
    while high - low > 1e-6 * system.load_flow:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if stops(middle) else (low, middle)
    return high


def running(count: int, seed: int) -> SlideSystems:
    """Random designs that run steadily at their load flow with a positive load pressure."""
    systems = SlideSystems.from_design(*random_designs(count, seed), count)
    speed = systems.steady_speed
    keep = np.nonzero((speed > 0) & (systems.pressure_for(speed, 0.0) > 0) & (systems.damping_ratio > 0)
                      & np.isfinite(systems.natural_frequency))[0]
    return systems.take(keep)


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_step_down_floors_are_on_the_scalar_engines_stable_side(cavitation: str) -> None:
    """24 random running designs: each floor (Brent on the least speed after the step) is 0 where
    the bisection's is, else a step to it does not stop the rotor on the scalar engine and a step
    to ENGINE_TOLERANCE of the flow below it does: both floors lie within that width."""
    from hydrocreep.engines.load_changes import ENGINE_TOLERANCE, engine_step_down_floors

    systems = running(40, seed=13).take(np.arange(24))
    found = engine_step_down_floors(systems, cavitation_codes(cavitation, 24))
    for k in range(24):
        system = systems.system(k)
        reference, width = reference_floor(system, cavitation), ENGINE_TOLERANCE * system.load_flow
        assert (found[k] == 0.0) == (reference == 0.0)
        if found[k] > 0.0:
            assert not step_stops(system, cavitation, float(found[k]))
            assert step_stops(system, cavitation, float(found[k]) - width)
            assert abs(found[k] - reference) <= width
    assert 0 < np.count_nonzero(found) < 24


def test_the_step_down_gate_on_the_engine_is_the_scalar_engines() -> None:
    """StepDownGate.on_engine: whether a step to 40 % of the flow stops each point, as the scalar engine says."""
    from hydrocreep.engines.load_changes import StepDownGate

    systems = running(40, seed=17).take(np.arange(20))
    scalars: list[Any] = [systems.system(k) for k in range(20)]
    scalars[3] = None   # a point the closed form's reason keeps
    gate = StepDownGate(0.4, np.zeros(20), np.full(20, "not-running", dtype=object), np.zeros(20, dtype=bool))
    decided = gate.on_engine(systems, np.array([s is not None for s in scalars]), ["cavity", "clamp"] * 10)
    for k, system in enumerate(scalars):
        if system is None:
            assert decided.reason[k] == "not-running"
            continue
        run = simulate_stick_slip(system, step_horizon(system), ["cavity", "clamp"][k % 2], until_stop=True,
                                  steady_start=True, load_steps=[(0.0, 0.4 * system.load_flow)])
        assert bool(decided.stops[k]) == bool(run.stop_times) and decided.reason[k] == ""
    assert 0 < np.count_nonzero(decided.stops) < 19

"""Running smoothness (hydrocreep.engines.smoothness): the discrete pistons' periodic steady state at a
constant load flow, its speed ripple, and the nameplate's lowest smooth flow.

The references are independent of the code under test: port B's displacement written out here
as a sum over the pistons (Eq. 1's kinematics, as tests/test_simulation.py does for port A),
the time-domain engine (hydrocreep.engines.numerical.simulate_numerically, a different formulation: time
as the variable, integrated from breakaway), and the limit's own definition.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from reference_machine import Machine

TWO_PI = 2 * math.pi


def _ripple(machine: Machine, **ports: float):  # type: ignore[no-untyped-def]
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import piston_layout
    from hydrocreep.engines.smoothness import steady_ripple

    transformer, fluid, conditions = machine.inputs()
    transformer = dataclasses.replace(transformer, **ports)
    system = SlideSystem.from_design(transformer, fluid, conditions)
    return steady_ripple(system, piston_layout(transformer, conditions.swash_angle)), system


#: A two-port layout whose port edges are the dead centres (each port half a turn, swash angle
#: 90 deg): both displacements are continuous in the rotor angle, as a limit of incompressible
#: oil needs (a jump of D_B would be a jump of the flow the rotor must meet at once).
DEAD_CENTRE_PORTS = {"wrap_angle_A": math.pi, "wrap_angle_B": math.pi, "wrap_angle_T": 0.0}


def _port_B_speed_ripple(pistons: int, delta: float, count: int = 400_001) -> float:
    """The speed ripple of omega D_B(phi) = Q_B: D_B summed over the pistons facing port B (the
    half turn after the dead centre delta, where each piston delivers A R tan(gamma) sin(theta - delta)),
    on a dense grid over a pitch; the mean speed is the time average Q_B / mean(D_B). The grid
    misses the kinks of D_B by at most half a spacing: 1e-11 relative here."""
    phi = np.linspace(0.0, TWO_PI / pistons, count)[:, None]
    theta = phi + TWO_PI * np.arange(pistons) / pistons
    rate = np.sin(theta - delta)                    # the common factor A R tan(gamma) cancels
    D_B = np.sum(rate * (np.mod(theta - delta, TWO_PI) < math.pi), axis=1)
    mean = pistons / math.pi                        # each piston delivers 2 per revolution, over 2 pi
    return float(mean * (1 / D_B.min() - 1 / D_B.max()))


@pytest.mark.slow
def test_with_stiffer_oil_the_ripple_tends_to_port_Bs_displacement_ripple() -> None:
    """docs/derivations.md section "The periodic steady state of the pistons": as the bulk
    modulus grows the ripple approaches its limit as O(beta^(1/2)) (the fast mode of the oil
    is near critical damping over these factors, where its response to a kink of D_B scales with
    1/omega_n); the measured shrinking of successive differences is that law's to 20 %. The
    limit, extrapolated with that law, is port B's displacement ripple less the smoothing of the
    rotor's lag tau = J C_s b/(2 pi mu D_B^2 (1 + C_f)) (leakage makes the incompressible rotor
    a first-order lag): within 3 * 2 pi tau / T_pitch of it (2 pi tau / T_pitch is 0.5 % for this
    light rotor; the extrapolated limit lies 0.7 % below the displacement ripple)."""
    machine = Machine(delta=math.radians(90), J=0.001)
    factors = (1e4, 3e4, 1e5)
    ripples = []
    for factor in factors:
        found, system = _ripple(dataclasses.replace(machine, beta=machine.beta / factor), **DEAD_CENTRE_PORTS)
        assert found.exists, found.reason
        ripples.append(found.speed_ripple)
    law = [1 / math.sqrt(k) for k in factors]
    predicted = (law[1] - law[2]) / (law[0] - law[1])
    measured = (ripples[1] - ripples[2]) / (ripples[0] - ripples[1])
    assert measured == pytest.approx(predicted, rel=0.2)
    limit = ripples[2] - (ripples[1] - ripples[2]) / (law[1] - law[2]) * law[2]
    reference = _port_B_speed_ripple(9, machine.delta)
    D_B = system.b / TWO_PI
    leak = machine.C_s * system.b / (TWO_PI * machine.mu)
    lag = machine.J * leak / (D_B**2 * (1 + machine.C_f))
    pitch_time = TWO_PI / 9 / found.mean_speed
    assert abs(limit / reference - 1) <= 3 * TWO_PI * lag / pitch_time


def test_the_displacement_reference_is_the_textbook_ripple() -> None:
    """The reference above: (max - min)/max of D_B is 1 - cos(90 deg/N) for odd N (textbook), to
    the grid's 1e-9, and the speed ripple is that over the ratio min/mean of D_B."""
    N, delta = 9, math.radians(90)
    phi = np.linspace(0.0, TWO_PI / N, 400_001)[:, None]
    theta = phi + TWO_PI * np.arange(N) / N
    D_B = np.sum(np.sin(theta - delta) * (np.mod(theta - delta, TWO_PI) < math.pi), axis=1)
    assert (D_B.max() - D_B.min()) / D_B.max() == pytest.approx(1 - math.cos(math.pi / (2 * N)), abs=1e-9)
    assert _port_B_speed_ripple(N, delta) == pytest.approx((D_B.max() - D_B.min()) / D_B.min() * (N / math.pi) / D_B.max(),
                                                           rel=1e-12)


def test_a_heavier_rotor_never_raises_the_ripple() -> None:
    """The prototype at its low-flow point, five rotor inertias: the pitch frequency N omega_0
    (540 rad/s) lies above the natural frequency at every one of them (140 to 30 rad/s), where
    more inertia filters more; strictly falling, each step by more than the shooting's 1e-9."""
    ripples = []
    for J in (0.005, 0.01, 0.02, 0.05, 0.1):
        found, _ = _ripple(Machine(J=J))
        assert found.exists, found.reason
        ripples.append(found.speed_ripple)
    assert all(later < earlier - 1e-9 for earlier, later in itertools.pairwise(ripples))


def test_the_orbit_is_periodic_and_is_where_the_time_domain_engine_settles() -> None:
    """The orbit repeats after its period to 1e-9 (the shooting's tolerance); and the numerical
    engine, integrating in time from breakaway, settles on it: with 30 times the leakage the
    transient decays as exp(-zeta omega_n t) = exp(-20 t/s), to 1e-13 of itself in 1.5 s, after
    which the speed's extremes over the last revolution of samples lie within the orbit's, no
    further inside than the samples' spacing times the largest acceleration (and no further out
    than 1e-6 relative, the engines' integration error)."""
    from hydrocreep.engines.numerical import piston_layout, simulate_numerically

    machine = Machine(C_s=30 * Machine.C_s, Q_B=40 / 60000)
    found, system = _ripple(machine)
    assert found.exists and found.periodicity <= 1e-9
    transformer, _, conditions = machine.inputs()
    duration = 1.6
    result = simulate_numerically(system, duration, layout=piston_layout(transformer, conditions.swash_angle))
    assert not result.stop_times
    last = result.time >= duration - TWO_PI / found.mean_speed
    speed, time = result.speed[last], result.time[last]
    step = np.diff(time)
    apart = step > 0   # each piston transition is in the trace twice, as a segment's end and the next's start
    spacing = float(np.max(step))
    acceleration = float(np.max(np.abs(np.diff(speed)[apart] / step[apart])))
    slack = acceleration * spacing + 1e-6 * found.mean_speed
    assert found.highest_speed - slack <= speed.max() <= found.highest_speed + 1e-6 * found.mean_speed
    assert found.lowest_speed - 1e-6 * found.mean_speed <= speed.min() <= found.lowest_speed + slack
    # the time average over that revolution: the orbit's mean, to the samples' spacing
    assert np.trapezoid(speed, time) / (time[-1] - time[0]) == pytest.approx(found.mean_speed, rel=1e-3)


def test_the_period_is_found_from_the_displacements() -> None:
    """Nine pistons and three equal ports: the pattern repeats every pitch (40 deg). Two ports of
    half a turn each between the dead centres: with an odd count a piston enters one port as
    its opposite neighbour, half a pitch away, leaves it, so both displacements repeat after half
    a pitch (the textbook's 2N ripple periods a revolution); with an even count pistons enter
    and leave in opposite pairs together, and the pattern repeats per pitch only."""
    from hydrocreep.engines.numerical import PistonLayout
    from hydrocreep.engines.smoothness import pattern_period

    three = PistonLayout(9, 1e-4, 0.01, *(math.radians(120),) * 3, math.radians(30))
    assert pattern_period(three) == pytest.approx(TWO_PI / 9, rel=1e-15)
    odd = PistonLayout(9, 1e-4, 0.01, math.pi, math.pi, 0.0, math.pi / 2)
    assert pattern_period(odd) == pytest.approx(TWO_PI / 18, rel=1e-15)
    even = PistonLayout(10, 1e-4, 0.01, math.pi, math.pi, 0.0, math.pi / 2)
    assert pattern_period(even) == pytest.approx(TWO_PI / 10, rel=1e-15)


def test_where_the_rotor_stops_no_ripple_is_reported() -> None:
    """Far below the lowest stable flow (1 L/min at the prototype's low-flow conditions) the
    rotor cannot run smoothly: no number, and the reason (the shooting's trials stop the rotor
    within the period and it finds no orbit)."""
    found, _ = _ripple(Machine(Q_B=1 / 60000))
    assert not found.exists and math.isnan(found.speed_ripple)
    assert "the rotor stops within the revolution (its speed falls below 0.1% of" in found.reason


def test_the_lowest_smooth_flow_is_where_the_ripple_crosses_the_limit() -> None:
    """The prototype at 30 deg and 10 MPa, limit 10 %: the ripple 0.01 % of the flow below the
    value found exceeds the limit, 0.01 % above it is within (the root is located to 1e-6 of
    the top flow, far inside that)."""
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import piston_layout
    from hydrocreep.engines.smoothness import lowest_smooth_flow, steady_ripple
    from hydrocreep.model.design import OperatingConditions

    transformer, fluid, conditions = Machine().inputs()
    layout = piston_layout(transformer, conditions.swash_angle)

    def at(flow: float):  # type: ignore[no-untyped-def]
        point = OperatingConditions(conditions.swash_angle, conditions.supply_pressure, flow)
        return steady_ripple(SlideSystem.from_design(transformer, fluid, point), layout)

    found = lowest_smooth_flow(at, 0.1, 40 / 60000)
    assert not found.reason and found.monotone
    assert found.flow == pytest.approx(27.2 / 60000, rel=1e-3)   # as tests/test_fidelity.py takes it
    assert at(found.flow * (1 - 1e-4)).speed_ripple > 0.1 > at(found.flow * (1 + 1e-4)).speed_ripple
    assert found.ripple is not None and found.ripple.speed_ripple == pytest.approx(0.1, abs=1e-5)


@pytest.mark.parametrize(("written", "expected"), [("10 %", 0.1), ("2.5%", 0.025), (0.05, 0.05), ("0.2", 0.2)])
def test_the_ripple_limit_is_a_fraction_or_a_percentage(written: object, expected: float) -> None:
    from conftest import CONFIGS
    from hydrocreep.specfile.loader import parse_spec

    text = (CONFIGS / "prototype.yaml").read_text()
    text = text.replace("rating:", f"rating:\n  max_speed_ripple: {written}", 1)
    rating = parse_spec(text, "design.yaml").spec.rating
    assert rating is not None and rating.max_speed_ripple == pytest.approx(expected, rel=1e-15)


@pytest.mark.parametrize(("written", "words"), [("0 %", "above 0 %"), (-0.1, "> 0"), ("ten", "percentage"),
                                                ("true", "expected a number")])
def test_a_bad_ripple_limit_names_file_line_and_field(written: object, words: str) -> None:
    from conftest import CONFIGS
    from hydrocreep.specfile.loader import parse_spec
    from hydrocreep.specfile.problems import SpecError

    text = (CONFIGS / "prototype.yaml").read_text()
    text = text.replace("rating:", f"rating:\n  max_speed_ripple: {written}", 1)
    line = next(k for k, row in enumerate(text.splitlines(), 1) if row.startswith("  max_speed_ripple:"))
    with pytest.raises(SpecError) as caught:
        parse_spec(text, "design.yaml")
    (problem,) = caught.value.problems
    assert (problem.line, problem.field) == (line, "rating.max_speed_ripple") and words in problem.message
    assert str(problem).startswith(f"design.yaml:{line}: rating.max_speed_ripple: ")


def test_judge_takes_each_points_ripple_and_none_for_a_throttle() -> None:
    """point_ripples on judge's stacked inputs: each flow-loaded point's orbit is that of its own
    point (the same shooting, to the last bit), a point marked as a throttle has none."""
    from conftest import CONFIGS
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import piston_layout
    from hydrocreep.engines.smoothness import point_ripples, steady_ripple
    from hydrocreep.model.design import point_of
    from hydrocreep.specfile.loader import load_spec

    transformer, fluid, conditions = load_spec(CONFIGS / "prototype.yaml").spec.judge_inputs()
    found = point_ripples(transformer, fluid, conditions, [True, False])
    point = point_of(conditions, 0)
    alone = steady_ripple(SlideSystem.from_design(point_of(transformer, 0), point_of(fluid, 0), point),
                          piston_layout(point_of(transformer, 0), float(point.swash_angle)))
    assert found[0] is not None and found[0].speed_ripple == alone.speed_ripple and found[1] is None


@pytest.mark.slow
def test_the_plates_smooth_flow_is_the_worst_over_the_rated_range() -> None:
    """configs/prototype.yaml (8-21 MPa, 10-80 deg): no swash angle of a dense grid (every 2.5 deg)
    at the highest pressure, where the prototype's smooth flow is largest, nor any corner of the
    range, needs a higher flow than the plate states, to 1e-4 (the refinement's 1e-3 rad moves the
    value near its maximum by far less); and the plate's ripple there is the limit."""
    from conftest import CONFIGS
    from hydrocreep.engines.smoothness import _ripple_at, lowest_smooth_flow
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.nameplate import nameplate_rating

    spec = load_spec(CONFIGS / "prototype.yaml").spec
    plate = nameplate_rating(spec, rows=0).smooth
    assert plate is not None and not plate.reason
    assert plate.ripple.speed_ripple == pytest.approx(0.1, abs=1e-5)
    transformer = spec.transformer_design()

    def flow(delta: float, P_A: float) -> float:
        return lowest_smooth_flow(_ripple_at(transformer, 0.04, spec.fluid.beta, delta, P_A), 0.1, plate.top).flow

    dense = [flow(math.radians(d), 21e6) for d in np.arange(10.0, 80.01, 2.5)]
    corners = [flow(math.radians(d), P) for d in (10.0, 80.0) for P in (8e6, 21e6)]
    assert max(dense + corners) <= plate.flow * (1 + 1e-4)
    assert plate.flow > max(corners)   # the refinement found more than the corners give


def _reference_orbit(machine: Machine) -> tuple[float, float, float, float]:
    """The pistons' periodic orbit at ``machine``'s point, written here from Eq. 12 and Eq. 10
    over the rotor angle (d/dphi = (d/dt)/omega; the averaged displacements of Eq. 1 in the
    viscous and leakage terms, each piston's in the pressure and Coulomb terms, as the paper's
    model takes them), integrated by scipy's solve_ivp (DOP853, rtol 1e-12) segment by segment
    between the piston-port transitions (found by bisection on which pistons face each port),
    its fixed point by scipy.optimize.fsolve, its extremes as events of the acceleration.
    The pistons' displacements are hydrocreep.model.pistons' (the geometry, tested on its own);
    nothing else of the code under test is used. Returns (ripple, mean speed, omega at 0, P_B at 0)."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import fsolve

    from hydrocreep.engines.numerical import piston_layout
    from hydrocreep.model.pistons import piston_displacements

    transformer, _, conditions = machine.inputs()
    layout = piston_layout(transformer, conditions.swash_angle)
    period = TWO_PI / 9   # a piston pitch: the pistons are alike, so the pattern repeats after it
    a, b = machine.displacements
    viscous, leak = machine.C_d * machine.mu * (a + b) / TWO_PI, machine.C_s * b / (TWO_PI * machine.mu)

    def facing(phi: float) -> tuple[float, float]:
        D_A, D_B = piston_displacements(layout, phi, facing_at=phi)
        return float(D_A), float(D_B)

    def changes(x: float, y: float) -> bool:
        return facing(x) != tuple(float(v) for v in piston_displacements(layout, x, facing_at=y))

    grid = np.linspace(0.0, period, 4001)
    cuts = []
    for x, y in itertools.pairwise(grid):
        if changes(x, y):
            low, high = x, y
            for _ in range(60):
                middle = 0.5 * (low + high)
                low, high = (middle, high) if not changes(x, middle) else (low, middle)
            cuts.append(high)
    edges = [0.0, *cuts, period]

    def sweep(start: np.ndarray, events: bool) -> tuple[np.ndarray, list[float]]:
        y, speeds = np.array([*start, 0.0]), [float(start[0])]
        for lo, hi in itertools.pairwise(edges):
            inside = 0.5 * (lo + hi)

            def rates(phi: float, v: np.ndarray, inside: float = inside) -> list[float]:
                D_A, D_B = (float(d) for d in piston_displacements(layout, phi, facing_at=inside))
                omega, P_B = v[0], v[1]
                torque = (machine.P_A * D_A * (1 - machine.C_f) - P_B * D_B * (1 + machine.C_f) - viscous * omega)
                flow = omega * D_B - leak * P_B - machine.Q_B
                return [torque / machine.J / omega, flow / (machine.beta * machine.V0) / omega, 1.0 / omega]

            def extremum(phi: float, v: np.ndarray) -> float:
                return rates(phi, v)[0]

            run = solve_ivp(rates, (lo, hi), y, method="DOP853", rtol=1e-12, atol=[1e-12, 1e-6, 1e-15],
                            events=[extremum] if events else None)
            y = run.y[:, -1]
            if events:
                speeds += [float(s[0]) for s in run.y_events[0]] + [float(y[0])]
        return y, speeds

    omega_0, P_0 = machine.steady(machine.Q_B)
    scale = np.array([omega_0, P_0])
    x = fsolve(lambda u: (sweep(u * scale, False)[0][:2] - u * scale) / scale, [1.0, 1.0], xtol=1e-13) * scale
    end, speeds = sweep(x, True)
    mean = period / end[2]
    return (max(speeds) - min(speeds)) / mean, mean, float(x[0]), float(x[1])


@pytest.mark.parametrize("machine", [Machine(), Machine(Q_B=40 / 60000), Machine(delta=math.radians(60), P_A=18e6),
                                     Machine(J=0.002, Q_B=35 / 60000)],
                         ids=["low-flow", "rated", "60deg-18MPa", "light-rotor"])
def test_the_orbit_agrees_with_an_independent_shooting(machine: Machine) -> None:
    """The Newton shooting (with the period map's Jacobian from the sensitivity integrated along
    each sweep) lands on the orbit an independent shooting finds (_reference_orbit): the state at
    angle 0 and the mean speed to 1e-9 relative (the shooting converges to 1e-9 of the state,
    both integrations are far tighter; they agree to 1e-10), the ripple, a difference of 3-30 % of
    the speed, to 1e-8."""
    found, _ = _ripple(machine)
    assert found.exists, found.reason
    ripple, mean, omega, P_B = _reference_orbit(machine)
    assert found.start[0] == pytest.approx(omega, rel=1e-9) and found.start[1] == pytest.approx(P_B, rel=1e-9)
    assert found.mean_speed == pytest.approx(mean, rel=1e-9)
    assert found.speed_ripple == pytest.approx(ripple, rel=1e-8)


def test_the_slide_partials_are_those_of_the_slide_rates() -> None:
    """NumericalModel.slide_partials, the Jacobian the shooting's sensitivity integrates, against
    central differences of slide_rates itself at the prototype's pistons: the rates are affine in
    (omega, P_B) at a fixed angle, so the differences are exact but for rounding (1e-7 relative
    with steps of 1e-3 of the state)."""
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import NumericalModel, piston_layout

    transformer, fluid, conditions = Machine().inputs()
    system = SlideSystem.from_design(transformer, fluid, conditions)
    model = NumericalModel(system, piston_layout(transformer, conditions.swash_angle))
    omega, P_B = system.steady_speed, float(system.pressure_for(system.steady_speed, 0.0))
    for phi in (0.01, 0.2, 0.5, 1.3):
        h_omega, h_P = 1e-3 * omega, 1e-3 * P_B
        rates = [[(model.slide_rates(phi, omega + h_omega, P_B, 0.0)[k] - model.slide_rates(phi, omega - h_omega, P_B, 0.0)[k])
                  / (2 * h_omega),
                  (model.slide_rates(phi, omega, P_B + h_P, 0.0)[k] - model.slide_rates(phi, omega, P_B - h_P, 0.0)[k])
                  / (2 * h_P)] for k in (1, 2)]
        a_omega, a_P, p_omega, p_P = model.slide_partials(phi)
        assert [a_omega, a_P, p_omega, p_P] == pytest.approx([*rates[0], *rates[1]], rel=1e-7)

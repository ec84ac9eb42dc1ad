"""The hand-written DOP853 (hydrocreep.engines.dop853) against its properties, closed forms, and
scipy.integrate.solve_ivp(method="DOP853"), whose algorithm it follows."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import dop853_coefficients as scipy_table

from hydrocreep.engines import dop853
from hydrocreep.engines.dop853 import Solution, solve


def dense(rows: Sequence[tuple[tuple[int, float], ...]], columns: int) -> np.ndarray:
    table = np.zeros((len(rows), columns))
    for i, row in enumerate(rows):
        for j, value in row:
            table[i, j] = value
    return table


def test_the_tableau_is_scipys_to_the_bit() -> None:
    assert np.array_equal(np.array(dop853._C), scipy_table.C)
    assert np.array_equal(dense(dop853._A, 16), scipy_table.A)
    assert np.array_equal(dense([dop853._B], 12)[0], scipy_table.B)
    assert np.array_equal(dense([dop853._E3], 13)[0], scipy_table.E3)
    assert np.array_equal(dense([dop853._E5], 13)[0], scipy_table.E5)
    assert np.array_equal(dense(dop853._D, 16), scipy_table.D)


def test_the_tableau_meets_the_quadrature_conditions_of_order_8() -> None:
    """Independently of scipy: each stage's node is its row sum, the weights integrate t^k
    exactly for k < 8 (sum b_i c_i^k = 1/(k+1)), and both error estimators are differences of
    consistent methods (weights summing to 0). 1e-14: 12 terms of size <= 30, rounded."""
    A, C = dense(dop853._A, 16), np.array(dop853._C)
    assert np.allclose(A.sum(axis=1), C, rtol=0, atol=1e-14)
    b = dense([dop853._B], 12)[0]
    for k in range(8):
        assert float(b @ C[:12] ** k) == pytest.approx(1 / (k + 1), abs=1e-14)
    for weights in (dop853._E3, dop853._E5):
        assert abs(sum(value for _, value in weights)) < 1e-14


OMEGA, DECAY = 2.0, 0.05


def oscillator(_: float, y: list[float]) -> list[float]:
    return [y[1], -OMEGA**2 * y[0] - 2 * DECAY * OMEGA * y[1]]


def oscillator_exact(t: np.ndarray) -> np.ndarray:
    """x(0) = 1, x'(0) = 0 of x'' + 2 zeta w x' + w^2 x = 0."""
    wd = OMEGA * math.sqrt(1 - DECAY**2)
    sigma = DECAY * OMEGA
    return np.exp(-sigma * t) * (np.cos(wd * t) + sigma / wd * np.sin(wd * t))


def test_a_damped_oscillator_to_its_closed_form_in_as_many_steps_as_scipy() -> None:
    ours = solve(oscillator, 0.0, [1.0, 0.0], 30.0, rtol=1e-10, atol=1e-12)
    theirs = solve_ivp(oscillator, (0.0, 30.0), [1.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-12)
    assert ours.status == 0 and ours.t_final == 30.0
    t = np.array(ours.times)
    error = np.abs(np.array(ours.states)[:, 0] - oscillator_exact(t))
    reference = np.abs(theirs.y[0] - oscillator_exact(theirs.t))
    # the global error of ~10 periods at rtol 1e-10 is of 1e-10; ours within 2x of scipy's own
    assert error.max() < 1e-9 and error.max() < 2 * reference.max()
    assert len(ours.times) == len(theirs.t)


def pendulum(_: float, y: list[float]) -> list[float]:
    return [y[1], -9.81 * math.sin(y[0])]


def test_the_steps_are_scipys_steps() -> None:
    """A nonlinear system: the same starting step, to the bit, and the same step sequence.
    Not the later steps to the bit: the error estimate is a difference of nearly equal sums
    and numpy's dot product adds in another order, so the step factors differ by 1e-7 (the
    damped oscillator) to 1e-4 (the pendulum's first steps from rest, where the estimate is
    near rounding) relative, measured; required: each step end within 1e-3 of its step."""
    ours = solve(pendulum, 0.0, [2.5, 0.0], 10.0, rtol=1e-9, atol=1e-11)
    theirs = solve_ivp(pendulum, (0.0, 10.0), [2.5, 0.0], method="DOP853", rtol=1e-9, atol=1e-11,
                       dense_output=True)
    assert len(ours.times) == len(theirs.t)
    assert ours.times[1] == theirs.t[1]
    steps = np.diff(theirs.t)
    assert np.max(np.abs(np.array(ours.times) - theirs.t)[1:] / steps) < 1e-3
    # at the same times, both integrations' errors are of rtol x the states' scale (2.5 rad, 7.7 rad/s)
    assert np.allclose(np.array(ours.states).T, theirs.sol(np.array(ours.times)), rtol=0, atol=1e-7)


def test_a_step_size_given_is_the_first_step_and_the_largest_is_kept() -> None:
    ours = solve(oscillator, 0.0, [1.0, 0.0], 5.0, rtol=1e-10, atol=1e-12, first_step=1e-3, max_step=0.05)
    assert ours.times[1] == 1e-3
    assert max(np.diff(ours.times)) <= 0.05 * (1 + 1e-12)   # a step of 0.05 between rounded times


def falling_oscillator(_: float, y: list[float]) -> list[float]:
    return [y[1], -y[0]]


@pytest.mark.parametrize("direction, expected", [(1, 1.5 * math.pi), (-1, 0.5 * math.pi), (0, 0.5 * math.pi)])
def test_an_event_stops_at_the_crossing_of_its_direction(direction: int, expected: float) -> None:
    """y = cos t falls through 0 at pi/2 and rises at 3pi/2. Located on the interpolant: the
    root to the integration error, 1e-9 at rtol 1e-11."""
    ours = solve(falling_oscillator, 0.0, [1.0, 0.0], 10.0, rtol=1e-11, atol=1e-13,
                 events=[(lambda _, y: y[0], direction)])
    assert ours.status == 1 and ours.event == 0
    assert ours.t_final == pytest.approx(expected, abs=1e-9)
    assert ours.y_final[0] == pytest.approx(0.0, abs=1e-9)
    assert ours.y_final[1] == pytest.approx(-math.sin(expected), abs=1e-9)


def test_the_earliest_of_two_events_stops_the_integration() -> None:
    events = [(lambda _, y: y[0] + 0.5, -1), (lambda _, y: y[0], -1)]   # cos t = -1/2 at 2pi/3, 0 at pi/2
    ours = solve(falling_oscillator, 0.0, [1.0, 0.0], 10.0, rtol=1e-11, atol=1e-13, events=events)
    assert ours.event == 1 and ours.t_final == pytest.approx(0.5 * math.pi, abs=1e-9)


def test_samples_come_from_the_interpolant_strictly_between_start_and_stop() -> None:
    grid = np.linspace(-1.0, 10.0, 1101).tolist()
    ours = solve(falling_oscillator, 0.0, [1.0, 0.0], 10.0, rtol=1e-11, atol=1e-13,
                 events=[(lambda _, y: y[0], 1)], samples=grid)
    t = np.array(ours.sample_times)
    assert t.min() > 0.0 and t.max() < ours.t_final
    assert list(t) == [s for s in grid if 0.0 < s < ours.t_final]
    # the order-7 interpolant between the steps: to the integration error
    assert np.max(np.abs(np.array(ours.samples)[:, 0] - np.cos(t))) < 1e-9
    theirs = solve_ivp(falling_oscillator, (0.0, 10.0), [1.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-13,
                       dense_output=True)
    assert np.max(np.abs(np.array(ours.samples).T - theirs.sol(t))) < 1e-10


def test_a_solution_that_blows_up_fails_as_scipys_does() -> None:
    """y' = y^2, y(0) = 1: y = 1/(1 - t) has no solution past t = 1."""
    ours = solve(lambda _, y: [y[0] * y[0]], 0.0, [1.0], 2.0, rtol=1e-8, atol=1e-10)
    theirs = solve_ivp(lambda _, y: y * y, (0.0, 2.0), [1.0], method="DOP853", rtol=1e-8, atol=1e-10)
    assert ours.status == theirs.status == -1
    assert ours.message == theirs.message
    assert ours.t_final == pytest.approx(1.0, abs=1e-8) and ours.t_final == pytest.approx(theirs.t[-1], abs=1e-12)


@pytest.mark.parametrize("scale", [1e200, math.inf, math.nan])
def test_a_derivative_too_large_to_step_fails_without_an_exception(scale: float) -> None:
    """scipy fails these with its step-size message (numpy's overflow is a warning); float
    arithmetic raises on some overflows (a square, a division by an underflowed step), which
    must not escape."""
    ours = solve(lambda _, y: [scale * y[0] * y[0]], 0.0, [1.0], 1.0, rtol=1e-8, atol=1e-10)
    assert ours.status == -1 and ours.message == dop853.TOO_SMALL_STEP


def test_bad_arguments_are_refused() -> None:
    with pytest.raises(ValueError):
        solve(oscillator, 1.0, [1.0, 0.0], 1.0, rtol=1e-8, atol=1e-10)
    with pytest.raises(ValueError):
        solve(oscillator, 0.0, [1.0, 0.0], 1.0, rtol=1e-8, atol=1e-10, first_step=2.0)
    with pytest.raises(ValueError):
        solve(oscillator, 0.0, [1.0, 0.0], 1.0, rtol=1e-8, atol=1e-10, max_step=0.0)
    with pytest.raises(ValueError):
        solve(oscillator, 0.0, [1.0, 0.0], 1.0, rtol=1e-8, atol=[1e-10, 0.0])


def scipy_solve(fun, t0, y0, t_end, *, rtol, atol, max_step=math.inf, first_step=None, events=(), samples=None):
    """:func:`hydrocreep.engines.dop853.solve` done by scipy's solve_ivp, as the engine did before."""
    wrapped = []
    for g, direction in events:
        def event(t, y, g=g):
            return g(t, list(y))
        event.terminal, event.direction = True, direction
        wrapped.append(event)
    result = solve_ivp(lambda t, y: fun(t, list(y)), (t0, t_end), y0, method="DOP853", rtol=rtol, atol=atol,
                       max_step=max_step, first_step=first_step, events=wrapped or None, dense_output=True)
    which = next((k for k, found in enumerate(result.t_events or []) if found.size), None)
    states = [list(map(float, column)) for column in result.y.T]
    if which is not None:
        states[-1] = list(map(float, result.y_events[which][0]))
    sample_times = [s for s in (samples or []) if t0 < s < result.t[-1]]
    sampled = [list(map(float, result.sol(s))) for s in sample_times]
    return Solution(list(map(float, result.t)), states, sample_times, sampled, result.status, result.message, which)


@pytest.mark.parametrize("config, point, cavitation, model", [
    ("light-rotor.yaml", 1, "clamp", "piston"), ("prototype.yaml", 1, "ignore", "piston"),
    ("prototype.yaml", 0, "ignore", "stribeck"), ("light-rotor.yaml", 1, "ignore", "averaged"),
])
def test_the_numerical_engine_is_the_one_it_was_with_scipy(monkeypatch, config: str, point: int, cavitation: str,
                                                        model: str) -> None:
    """The whole numerical simulation (pistons with their transitions; creep, stick and the
    cavitation clamp on the light rotor; Stribeck friction) with this integrator and with
    scipy's. Measured: the traces agree to 1e-13-1e-9 of their scale, the stop times to
    1e-15 s; required: 1e-8 of the scale (100x rtol) and 1e-9 s."""
    from hydrocreep.engines import numerical
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.model.design import OperatingConditions
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(f"configs/{config}").spec
    chosen = spec.operating_points[point]
    system = SlideSystem.from_design(spec.transformer_design(), spec.fluid_properties(),
                                     OperatingConditions(chosen.swash_angle, chosen.supply_pressure, chosen.load_flow))
    t = spec.transformer
    layout = numerical.PistonLayout(t.pistons, math.pi * t.piston_diameter**2 / 4,
                                 t.pitch_radius * math.tan(t.swash_inclination), t.port_wrap_angles.A,
                                 t.port_wrap_angles.B, t.port_wrap_angles.T, chosen.swash_angle)
    options = {"piston": {"layout": layout}, "stribeck": {"friction": numerical.Friction("stribeck", 5.0, 2.0)},
               "averaged": {}}[model]
    ours = numerical.simulate_numerically(system, 0.3, cavitation=cavitation, **options)
    monkeypatch.setattr(numerical, "solve", scipy_solve)
    theirs = numerical.simulate_numerically(system, 0.3, cavitation=cavitation, **options)
    assert len(ours.stop_times) == len(theirs.stop_times) and len(ours.restart_times) == len(theirs.restart_times)
    assert np.allclose(ours.stop_times, theirs.stop_times, rtol=0, atol=1e-9)
    assert np.allclose(ours.restart_times, theirs.restart_times, rtol=0, atol=1e-9)
    assert ours.clamped_time == pytest.approx(theirs.clamped_time, abs=1e-9)
    if model == "piston":   # sampled on one grid (and at the transitions): compared sample by sample
        # the transitions, located on either integrator's interpolant: the same to rounding
        assert np.allclose(ours.time, theirs.time, rtol=0, atol=1e-12)
        for ours_values, theirs_values in ((ours.speed, theirs.speed), (ours.pressure, theirs.pressure)):
            assert np.max(np.abs(ours_values - theirs_values)) <= 1e-8 * np.max(np.abs(theirs_values))
    else:   # sampled at each integrator's own steps: compared at the end
        assert ours.time[-1] == theirs.time[-1] == 0.3
        assert ours.speed[-1] == pytest.approx(theirs.speed[-1], abs=1e-8 * np.max(np.abs(theirs.speed)))
        assert ours.pressure[-1] == pytest.approx(theirs.pressure[-1], abs=1e-8 * np.max(np.abs(theirs.pressure)))

"""The exact engine's lowest stable flow (hydrocreep.engines.creep_boundary) against an
independent integration of Eq. 10 + 12 with the cavitation models (solve_ivp with events,
tests/reference_machine.py), and against itself however the points are batched.

The reported flow F is known stable and lies above the boundary B by less than FLOW_RTOL = 1e-5
of it. So the integration must find no stop at F (1 + 2e-5) and a stop at F (1 - 3e-5), flows at
least 1e-5 of B away from it on either side: that leaves room for the integration's own error
(events and dense output to ~1e-9 of the speed; a start-up 1e-5 of the flow from its boundary
moves its trough by about 1e-5 of the steady speed, 1e4 times more), and keeps the reference off
the boundary itself, where a trough of the speed or of the load pressure only grazes zero, while
a boundary off by a tenth of a per cent (a wrong start state, cavity or horizon) fails one side
or the other.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hydrocreep.engines.creep_boundary import FLOW_RTOL, flow_search, lowest_stable_flows
from hydrocreep.engines.searches import advance_together
from hydrocreep.model.assessment import assess_points
from reference_machine import Machine, integrated_first_stop

ABOVE, BELOW = 2e-5, 3e-5


def boundary_of(machines: list[Machine], model: str) -> tuple[np.ndarray, np.ndarray]:
    """The engine's lowest stable flow [m^3/s] and speed [rad/s] of each machine, all in one batch."""
    inputs = [m.inputs() for m in machines]
    stacked = tuple(_stack([item[k] for item in inputs]) for k in range(3))
    guess = np.asarray(assess_points(*stacked).lowest_stable_flow, dtype=float)
    found = lowest_stable_flows(*stacked, [model] * len(machines), np.arange(len(machines)), guess)
    return found.flow, found.speed


def _stack(items: list) -> object:
    kind = type(items[0])
    return kind(**{f.name: np.array([getattr(i, f.name) for i in items], dtype=float)
                   for f in dataclasses.fields(kind)})


def stops_at(m: Machine, flow: float, model: str) -> bool:
    """Whether the integration's start-up stops, its speed sampled densely (a start-up 3e-5 below its
    boundary dips below zero speed for about 1e-3 of a natural period, less than a step)."""
    return math.isfinite(integrated_first_stop(dataclasses.replace(m, Q_B=flow), model, sampled=True))


MACHINES = [Machine(), Machine(delta=math.radians(45)), Machine(J=0.004), Machine(J=0.03, V0=2e-3),
            Machine(C_s=1.5e-8), Machine(P_A=20e6, delta=math.radians(20))]


@pytest.mark.parametrize("model", ["cavity", "clamp"])
def test_the_boundary_brackets_the_integrations_boundary(model: str) -> None:
    flows, speeds = boundary_of(MACHINES, model)
    searched = 0
    for m, flow, speed in zip(MACHINES, flows.tolist(), speeds.tolist()):
        assert math.isfinite(flow)
        if flow == 0.0:   # any flow is stable: so is zero demand
            assert not stops_at(m, 0.0, model)
            continue
        searched += 1
        assert not stops_at(m, flow * (1.0 + ABOVE), model), "a flow just above must be stable"
        assert stops_at(m, flow * (1.0 - BELOW), model), "a flow just below must creep"
        # the speed is the steady speed of Eq. 10 + 12 at that flow (independently solved)
        assert speed == pytest.approx(m.steady(flow)[0], rel=1e-12)
    assert searched >= 4


def test_the_shipped_prototype_is_stable_from_a_higher_flow_than_the_closed_form_says() -> None:
    """At 30 deg and 10 MPa the linear model's start-up takes P_B below 0: with the cavity held
    at 0 the trough is deeper, so the exact engine's boundary lies above Eq. 36's 31.07 L/min.
    The integration brackets it (the test above); here its place relative to the closed form."""
    flows, _ = boundary_of([Machine()], "cavity")
    closed_form = float(assess_points(*Machine().inputs()).lowest_stable_flow)
    assert closed_form * 60000 == pytest.approx(31.07, abs=0.005)
    assert flows[0] > closed_form * 1.01


def random_machines(count: int, seed: int) -> list[Machine]:
    """Prototype geometry, the rest drawn over docs/quantities.md's typical ranges."""
    rng = np.random.default_rng(seed)

    def log_uniform(low: float, high: float) -> float:
        return float(math.exp(rng.uniform(math.log(low), math.log(high))))

    machines = []
    while len(machines) < count:
        m = Machine(Q_B=rng.uniform(5.0, 60.0) / 60000, P_A=rng.uniform(8e6, 25e6), delta=math.radians(rng.uniform(20, 80)),
                    T_s=rng.uniform(10.0, 40.0), T_c=rng.uniform(0.0, 4.0), J=log_uniform(2e-3, 0.1),
                    V0=log_uniform(2e-4, 4e-3), mu=log_uniform(0.01, 0.1), C_d=log_uniform(5e3, 1e5),
                    C_f=rng.uniform(0.0, 0.1), C_s=log_uniform(1e-9, 3e-8))
        if m.start_pressure > 0:
            machines.append(m)
    return machines


@pytest.mark.slow
@pytest.mark.parametrize("model", ["cavity", "clamp"])
def test_two_hundred_random_designs_against_the_integration(model: str) -> None:
    machines = random_machines(100, seed=11 if model == "cavity" else 12)
    flows, _ = boundary_of(machines, model)
    for m, flow in zip(machines, flows.tolist()):
        assert math.isfinite(flow)
        assert not stops_at(m, flow * (1.0 + ABOVE), model)
        if flow > 0.0:
            assert stops_at(m, flow * (1.0 - BELOW), model)


def test_a_point_alone_is_the_point_in_a_batch() -> None:
    machines = random_machines(40, seed=3)
    together, _ = boundary_of(machines, "cavity")
    for k in (0, 7, 39):
        alone, _ = boundary_of([machines[k]], "cavity")
        assert alone[0] == together[k]   # bit-identical: each search is asked the same questions
    shuffled = machines[::-1]
    again, _ = boundary_of(shuffled, "cavity")
    assert np.array_equal(again[::-1], together, equal_nan=True)


def test_the_search_on_a_known_step_function() -> None:
    """A start-up that stops below 0.3 exactly: the search returns the least flow known stable,
    at most FLOW_RTOL above 0.3, from either side and from a poor first guess."""
    for guess, scale in ((0.29, 1.0), (0.5, 1.0), (-1.0, 0.01), (-1.0, 40.0)):
        found = advance_together([flow_search(guess, scale)], lambda _, flows: flows < 0.3)[0]
        assert 0.3 <= found <= 0.3 * (1 + FLOW_RTOL)


def test_the_search_says_any_flow_and_none() -> None:
    assert advance_together([flow_search(0.2, 1.0)], lambda _, flows: np.zeros(len(flows), dtype=bool)) == [0.0]
    assert math.isnan(advance_together([flow_search(0.2, 1.0)], lambda _, flows: np.ones(len(flows), dtype=bool))[0])
    assert math.isnan(advance_together([flow_search(-1.0, 0.0)], lambda _, flows: flows < 1.0)[0])


def test_rows_not_asked_for_are_nan() -> None:
    found = lowest_stable_flows(*Machine().inputs(), ["cavity"] * 3, np.array([1]), np.full(3, 30 / 60000))
    assert math.isnan(found.flow[0]) and math.isnan(found.flow[2]) and found.flow[1] > 0


def test_where_the_start_up_stays_in_range_the_boundary_is_eq_36() -> None:
    """Without cavitation on the way (the load pressure of the start-up at Q_BL stays above 0),
    the engine's boundary is the closed form's Q_BL itself (docs/derivations.md section 20); the
    integration still brackets it."""
    machines = [Machine(Q_B=q / 60000, J=0.05, V0=2e-4, C_s=2e-8) for q in (5.0, 20.0)]
    flows, _ = boundary_of(machines, "cavity")
    for m, flow in zip(machines, flows.tolist()):
        closed_form = float(assess_points(*m.inputs()).lowest_stable_flow)
        at = assess_points(*dataclasses.replace(m, Q_B=closed_form).inputs())
        assert closed_form > 0 and float(at.startup_min_load_pressure) > 0
        assert flow == closed_form
        assert not stops_at(m, flow * (1.0 + ABOVE), "cavity") and stops_at(m, flow * (1.0 - BELOW), "cavity")

"""A cavity that opens while the rotor delivers less than the demand (engines/numerical.py, the
cavity mode): the void only grows until the delivery overtakes the demand, so it cannot refill
before. A refill event armed at the void's own start (0) once found that start as its root
wherever a step grew the void and refilled it inside, and the slide after it cavitated at once
again: slide and cavity alternated at one instant until the work's budget refused the start-up
(with no budget, for ever). The case: the prototype at 44 deg, 16 MPa, 42 L/min with a thin oil
(2 mPa*s, a suggestion of advice), started half a piston pitch from angle 0."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from conftest import DEG, prototype_fluid, prototype_transformer
from hydrocreep.engines.exact import SlideSystem
from hydrocreep.engines.fidelity import start_up_horizon
from hydrocreep.engines.numerical import NumericalModel, WorkBudget, piston_layout, simulate_numerically
from hydrocreep.model.design import OperatingConditions
from hydrocreep.model.modes import Cavitation


def thin_oil_case() -> tuple[SlideSystem, object, float]:
    transformer = prototype_transformer()
    conditions = OperatingConditions(swash_angle=44 * DEG, supply_pressure=16e6, load_flow=42 / 60000)
    system = SlideSystem.from_design(transformer, prototype_fluid(viscosity=0.002), conditions)
    layout = piston_layout(transformer, 44 * DEG)
    return system, layout, math.pi / 9   # half the pitch of 9 pistons


def cavity_blocks(states: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) sample index of each run of cavity samples."""
    inside = np.concatenate([[False], states == "cavity", [False]])
    edges = np.flatnonzero(inside[1:] != inside[:-1])
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]


def test_a_cavity_opened_below_the_demand_is_not_refilled_at_its_start() -> None:
    system, layout, angle = thin_oil_case()
    # some 75 solves of one or two steps: 20,000 is far more than the start-up needs (the
    # chattering run spent any budget at t = 15.4 ms)
    result = simulate_numerically(system, start_up_horizon(system.natural_frequency), layout=layout,
                                  cavitation=Cavitation.CAVITY, start_angle=angle, budget=WorkBudget(20_000, 20_000))
    blocks = [(a, b) for a, b in cavity_blocks(result.state) if result.time[b] > result.time[a]]
    assert blocks, "the start-up cavitates"
    model = NumericalModel(system, layout)
    checked = 0
    for first, last in blocks:
        t0, phi0, omega0 = (float(result.time[first]), float(result.rotor_angle[first]), float(result.speed[first]))
        if result.cavity_volume[first] != 0.0 or model.delivery_balance(phi0, omega0, t0) >= 0.0:
            continue   # a cavity resumed past a piston transition, or one that refills at once
        refilled = float(result.time[last])
        checked += 1

        # the reference: scipy's DOP853 on the held rates of Eq. 12 at P_B = 0 and the void's
        # growth, the pistons' displacements at the angle itself (their jumps found by the
        # step control), stopped where the void, grown from 0, falls back to it
        def rates(t: float, y: np.ndarray) -> list[float]:
            return model.held_rates(float(y[0]), float(y[1]), t, cavity=True)

        def empty(t: float, y: np.ndarray) -> float:
            return float(y[2])

        empty.terminal, empty.direction = True, -1  # type: ignore[attr-defined]
        reference = solve_ivp(rates, (t0, t0 + 0.05), [phi0, omega0, 0.0], method="DOP853", rtol=1e-11,
                              atol=[1e-12, 1e-10, 1e-16], events=empty, max_step=2e-5)
        assert reference.t_events[0].size == 1
        # 1e-7 s: the piston jumps inside the cavity are located by scipy's step control only
        # (steps of at most 20 us), the engine's to the ulp; the cavity lasts some 0.1-1 ms
        assert abs(reference.t_events[0][0] - refilled) < 1e-7, (t0, refilled, reference.t_events[0][0])
    assert checked >= 2   # the cavities opened from the slide (the one at 15.4 ms among them)
    assert len(result.stop_times) == 0   # the measured trough decides this start-up, not the budget

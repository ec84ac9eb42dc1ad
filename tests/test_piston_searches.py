"""The discrete-piston searches do no more than their answers need (engines/fidelity.py): a
start-up that only has to say whether it stops ends at its first stop (``until_stop``), the
worst-angle search ends at the first angle of its grid where the rotor stops, and the margin's
search takes the worst angle's own start-up at k = 1 from the search that ran it. Each is checked
against the full simulations of the engine written out here, and the margin against its stated
guarantee (docs/derivations.md section 12): k* does not stop, k* (1 + 1e-4) does."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import hydrocreep.engines.fidelity as fidelity
from conftest import DEG, prototype_fluid, prototype_transformer
from hydrocreep.engines.exact import SlideSystem
from hydrocreep.engines.numerical import NumericalResult, piston_layout, simulate_numerically
from hydrocreep.model.design import OperatingConditions
from hydrocreep.model.modes import Cavitation

PITCH = 2 * math.pi / 9
#: the prototype at 26 L/min (stops at the second angle of the grid, not the first) and at its
#: rated 40 L/min (stops at the first)
POINTS = {"26 L/min": OperatingConditions(30 * DEG, 10e6, 26 / 60000),
          "40 L/min": OperatingConditions(30 * DEG, 10e6, 40 / 60000)}


def full_run(conditions: OperatingConditions, angle: float, scale: float = 1.0,
             until_stop: bool = False) -> NumericalResult:
    transformer = prototype_transformer()
    system = SlideSystem.from_design(transformer, prototype_fluid(), conditions)
    system = dataclasses.replace(system, impulse_torque=scale * system.impulse_torque)
    return simulate_numerically(system, fidelity.start_up_horizon(system.natural_frequency),
                                layout=piston_layout(transformer, float(conditions.swash_angle)),
                                cavitation=Cavitation.CAVITY, start_angle=angle, until_stop=until_stop)


def can_break_away(conditions: OperatingConditions, angle: float) -> bool:
    ranges, _ = fidelity.no_breakaway_angles(prototype_transformer(), prototype_fluid(), conditions)
    return not any(low <= angle <= high for low, high in ranges)


@pytest.mark.parametrize("name", POINTS)
def test_a_run_until_its_stop_is_the_full_run_up_to_the_stop(name: str) -> None:
    conditions = POINTS[name]
    stopped = 0
    for k in range(8):
        angle = PITCH * k / 8
        if not can_break_away(conditions, angle):
            continue
        full, short = full_run(conditions, angle), full_run(conditions, angle, until_stop=True)
        if not full.stop_times:
            assert not short.stop_times and np.array_equal(short.time, full.time)
            assert np.array_equal(short.speed, full.speed)
            continue
        stopped += 1
        assert short.stop_times == full.stop_times[:1]
        n = short.time.size
        # bit for bit: the same solves in the same order, the run only ends sooner
        assert np.array_equal(short.time, full.time[:n]) and np.array_equal(short.speed, full.speed[:n])
        assert short.time[-1] == full.stop_times[0]
    assert stopped >= 1


@pytest.mark.parametrize("name", POINTS)
def test_the_worst_angle_is_the_first_of_the_grid_that_stops(name: str) -> None:
    conditions = POINTS[name]
    first = None
    for k in range(fidelity.ANGLE_GRID):   # the grid, every angle simulated in full
        angle = PITCH * k / fidelity.ANGLE_GRID
        if can_break_away(conditions, angle) and full_run(conditions, angle).stop_times:
            first = angle
            break
    assert first is not None
    angle, stops, trough = fidelity.worst_angle(prototype_transformer(), prototype_fluid(), conditions)
    assert (angle, stops, trough) == (first, True, 0.0)


def test_the_margin_at_the_worst_angle_keeps_its_guarantee() -> None:
    conditions = POINTS["26 L/min"]
    judged = fidelity.piston_judgement(prototype_transformer(), prototype_fluid(), conditions, gate=1.1)
    assert judged.limited_by == "creep" and 0.0 < judged.margin < 1.0
    # k* does not stop at the worst angle, and 1e-4 above it the rotor stops (MARGIN_RTOL, on the
    # safe side: k* is the largest factor known not to stop), both simulated here in full
    assert not full_run(conditions, judged.angle, judged.margin).stop_times
    assert full_run(conditions, judged.angle, judged.margin * (1 + fidelity.MARGIN_RTOL)).stop_times

"""Sentences about load changes (:mod:`hydrocreep.load_changes`): the step-down floor of a point
with the conditions it holds for, or why it is not given."""

from __future__ import annotations

import math
from typing import Any

__all__ = ["STEP_DOWN_REASONS", "step_down_conditions", "step_down_floor_text"]

#: Why a step down is not judged at linear fidelity, by :data:`hydrocreep.load_changes.FLOOR_REASONS`.
STEP_DOWN_REASONS = {
    "unstable": "the point has no stable running (zeta <= 0)",
    "throttle": "the closed form is for a constant-flow load, not a throttle",
    "not-running": "the point has no positive steady speed and load pressure to step from",
    "cavitates": "the linear response takes the load pressure below 0, where the load's cavitation model decides",
}


_FIDELITY_WORDS = {"linear": "linear model", "nonlinear": "exact stick-slip engine"}


def step_down_conditions(flow: float, cavitation: str, fidelity: str = "linear") -> str:
    """The conditions of a step-down floor: where the step starts, the fidelity, the load model."""
    return f"from the steady state at {flow * 60_000.0:.4g} L/min; {_FIDELITY_WORDS[fidelity]}, {cavitation} load"


def step_down_floor_text(floor: Any, index: int, flow: float, cavitation: str) -> str:
    """A point's step-down floor with its conditions, or why it is not given (``flow``: the
    point's load flow [m^3/s])."""
    conditions = step_down_conditions(flow, cavitation, getattr(floor, "fidelity", "linear"))
    reason = str(floor.reason[index])
    if reason:
        return f"step-down floor not given ({conditions}): {STEP_DOWN_REASONS[reason]}"
    speed = float(floor.speed[index]) * 60.0 / (2.0 * math.pi)
    return (f"step-down floor {float(floor.flow[index]) * 60_000.0:.4g} L/min at {speed:.4g} rpm ({conditions}): "
            "a step of the demand below it stops the running rotor")

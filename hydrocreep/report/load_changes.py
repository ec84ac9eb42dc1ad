"""Sentences about load changes (:mod:`hydrocreep.engines.load_changes`): the step-down floor of a point
with the conditions it holds for, or why it is not given."""

from __future__ import annotations

import math
from typing import Any

from hydrocreep.model.modes import Cavitation, Fidelity
from hydrocreep.report.unit_systems import amount

__all__ = ["RAMP_DOWN_REASONS", "STEP_DOWN_REASONS", "ramp_down_conditions", "ramp_down_entry", "ramp_down_text",
           "step_down_conditions", "step_down_floor_text"]

#: Why a step down is not judged at linear fidelity, by :data:`hydrocreep.engines.load_changes.FLOOR_REASONS`.
STEP_DOWN_REASONS = {
    "unstable": "the point has no stable running (zeta <= 0)",
    "throttle": "the closed form is for a constant-flow load, not a throttle",
    "not-running": "the point has no positive steady speed and load pressure to step from",
    "cavitates": "the linear response takes the load pressure below 0, where the load's cavitation model decides",
}


#: Why a point has no shortest safe ramp-down time, by :data:`hydrocreep.engines.load_changes.RAMP_REASONS`.
RAMP_DOWN_REASONS = {
    **STEP_DOWN_REASONS,
    "below-lowest-stable-flow": "the point's flow is not above its lowest stable flow (Eq. 36): there is no ramp "
                                "down to it",
    "no-lowest-stable-flow": "the point has no lowest stable flow (Eq. 36) with a positive steady speed to ramp to",
}

#: What the value means, said wherever it is printed or written.
RAMP_DOWN_MEANING = ("the shortest time such that every linear ramp of the demand from the point's steady state down "
                     "to its lowest stable flow lasting at least that long keeps the rotor turning (the lowest "
                     "speed is not monotone in the ramp time: some shorter ramps keep it turning too, not all); 0 "
                     "where even a step does not stop it")

#: Why the value is the linear model's at every fidelity, said beside it.
RAMP_DOWN_VALIDITY = ("the linear model's value (Eq. 10 + 12) at every fidelity: the exact engine's is not computed "
                      "by this version; it holds for a cavitating load because the linear response to the ramp keeps "
                      "the load pressure above 0 (otherwise it is not given)")

_FIDELITY_WORDS = {"linear": "linear model", "nonlinear": "exact stick-slip engine"}


def step_down_conditions(flow: float, cavitation: Cavitation, fidelity: Fidelity = Fidelity.LINEAR) -> str:
    """The conditions of a step-down floor: where the step starts, the fidelity, the load model."""
    return f"from the steady state at {amount(flow, 'm^3/s')}; {_FIDELITY_WORDS[fidelity]}, {cavitation} load"


def step_down_floor_text(floor: Any, index: int, flow: float, cavitation: Cavitation) -> str:
    """A point's step-down floor with its conditions, or why it is not given (``flow``: the
    point's load flow [m^3/s])."""
    conditions = step_down_conditions(flow, cavitation, getattr(floor, "fidelity", Fidelity.LINEAR))
    reason = str(floor.reason[index])
    if reason:
        return f"step-down floor not given ({conditions}): {STEP_DOWN_REASONS[reason]}"
    return (f"step-down floor {amount(float(floor.flow[index]), 'm^3/s')} at {amount(float(floor.speed[index]), 'rad/s')} "
            f"({conditions}): "
            "a step of the demand below it stops the running rotor")


def ramp_down_conditions(flow: float, to_flow: float, load: str) -> str:
    """The conditions of a ramp-down time: from where, down to which flow, fidelity and load model
    (always the linear model's; ``load``: the load's cavitation model, or ``throttle``)."""
    target = amount(to_flow, "m^3/s") if math.isfinite(to_flow) else "its lowest stable flow (none found)"
    return (f"from the steady state at {amount(flow, 'm^3/s')} down to {target}; "
            f"linear model at every fidelity, {load} load")


def ramp_down_text(ramp: Any, index: int, flow: float, cavitation: Cavitation) -> str:
    """A point's shortest safe ramp-down time with its conditions, or why it is not given
    (``flow``: the point's load flow [m^3/s])."""
    reason = str(ramp.reason[index])
    conditions = ramp_down_conditions(flow, float(ramp.to_flow[index]), "throttle" if reason == "throttle" else cavitation)
    if reason:
        return f"min ramp-down time not given ({conditions}): {RAMP_DOWN_REASONS[reason]}"
    time = float(ramp.time[index])
    if time == 0.0:
        return f"min ramp-down time 0 ({conditions}): even a step down to the lowest stable flow keeps it turning"
    return (f"min ramp-down time {time * 1000.0:.4g} ms ({conditions}): every ramp down to the lowest stable flow "
            "lasting at least this keeps the running rotor turning; shorter ones may stop it")


def ramp_down_entry(ramp: Any, index: int, cavitation: Cavitation) -> dict[str, Any]:
    """A point's ``min_ramp_down_time`` as JSON with its conditions and why it is ``null``."""
    from hydrocreep.report.display import json_number

    reason = str(ramp.reason[index])
    return {"min_ramp_down_time": json_number(ramp.time[index]),
            "min_ramp_down_to_flow": json_number(ramp.to_flow[index]),
            "min_ramp_down_time_conditions": {"fidelity": "linear", "cavitation": cavitation,
                                              "from": "the steady state at the point's load flow",
                                              "to": "the point's lowest stable flow (Eq. 36; 0 where every flow "
                                                    "is stable)", "meaning": RAMP_DOWN_MEANING,
                                              "validity": RAMP_DOWN_VALIDITY},
            "min_ramp_down_time_not_reported": reason or None}

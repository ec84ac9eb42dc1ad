"""Sentences about load changes (:mod:`hydrocreep.engines.load_changes`): the step-down floor of a point
with the conditions it holds for, or why it is not given."""

from __future__ import annotations

import math
from typing import Any

from hydrocreep.model.modes import Cavitation, Fidelity
from hydrocreep.report.unit_systems import amount

__all__ = [
    "NO_STEP_DOWN_FLOOR",
    "RAMP_DOWN_REASONS",
    "STEP_DOWN_REASONS",
    "cavitation_of",
    "load_of",
    "ramp_down_conditions",
    "ramp_down_entry",
    "ramp_down_meaning",
    "ramp_down_text",
    "ramp_down_value",
    "step_down_conditions",
    "step_down_floor_meaning",
    "step_down_floor_text",
    "step_down_floor_value",
]

#: Why a step down is not judged at linear fidelity, by :data:`hydrocreep.engines.load_changes.FLOOR_REASONS`.
STEP_DOWN_REASONS = {
    "no-breakaway": "the supply cannot break the rotor away (Eq. 14): it never runs, so there is no running to change",
    "invalid-friction": "the friction data contradict each other (T_c >= T_s): the model has no breakaway to judge the point by",
    "unstable": "the point has no stable running (zeta <= 0)",
    "throttle": "a step or a ramp of the demand is set for a constant-flow load, not a throttle (whose flow follows the load pressure)",
    "not-running": "the point has no positive steady speed and load pressure to step from",
    "cavitates": "the linear response takes the load pressure below 0, where the load's cavitation model decides",
}


#: Why a point has no shortest safe ramp-down time, by :data:`hydrocreep.engines.ramp_down.RAMP_REASONS`.
RAMP_DOWN_REASONS = {
    **STEP_DOWN_REASONS,
    "below-lowest-stable-flow": "the point's flow is not above its lowest stable flow: there is no ramp down to it",
    "no-lowest-stable-flow": "the point has no lowest stable flow with a positive steady speed to ramp to",
}

#: What the value means, said wherever it is printed or written.
RAMP_DOWN_MEANING = ("the shortest time such that every linear ramp of the demand from the point's steady state down "
                     "to its lowest stable flow lasting at least that long keeps the rotor turning (the lowest "
                     "speed is not monotone in the ramp time: some shorter ramps keep it turning too, not all); 0 "
                     "where even a step does not stop it")

#: Where the value holds, said beside it, by the fidelity of the lowest stable flow it ramps down to.
RAMP_DOWN_VALIDITY = {
    "linear": ("the linear model's value (Eq. 10 + 12), down to the closed form's lowest stable flow (Eq. 36); it "
               "holds for a cavitating load because the linear response to the ramp keeps the load pressure above "
               "0 (otherwise it is not given)"),
    "nonlinear": ("the exact engine's value, down to its lowest stable flow: a ramp whose response keeps the rotor "
                  "turning and the load pressure above 0 meets neither of the engine's events (a stop, a cavity), "
                  "so its motion is Eq. 10 + 12 itself (where the response would cavitate the value is not given)"),
}

#: The lowest stable flow a ramp goes down to, by fidelity.
_RAMP_TARGET = {"linear": "the point's lowest stable flow (Eq. 36; 0 where every flow is stable)",
                "nonlinear": "the point's lowest stable flow on the exact engine (its creep boundary; 0 where every "
                             "flow is stable)"}

_FIDELITY_WORDS = {"linear": "linear model", "nonlinear": "exact engine"}


def _model_and_load(load: str, fidelity: Fidelity) -> str:
    """The model a floor or a ramp time comes from and its load: none is named for a throttle,
    whose floor and ramp no model gives (:data:`STEP_DOWN_REASONS`)."""
    return "throttle load" if load == "throttle" else f"{_FIDELITY_WORDS[fidelity]}, {load} load"


def step_down_conditions(flow: float, load: str, fidelity: Fidelity = Fidelity.LINEAR) -> str:
    """The conditions of a step-down floor: where the step starts, the fidelity, the load (its
    cavitation model, or ``throttle``).

    Parameters
    ----------
    flow
        the load flow the step starts from, [m^3/s]
    load
        the load's cavitation model, or ``throttle``
    fidelity
        the fidelity of the floor

    Returns
    -------
    text : str
        the conditions
    """
    return f"from the steady state at {amount(flow, 'm^3/s')}; {_model_and_load(load, fidelity)}"


#: A step-down floor of 0: no flow lies below it, so no step of the demand stops the rotor.
NO_STEP_DOWN_FLOOR = "none (any step keeps it turning)"


def step_down_floor_value(floor: Any, index: int) -> str:
    """A point's step-down floor as a data sheet's cell: ``12.65 L/min at 279.9 rpm``,
    :data:`NO_STEP_DOWN_FLOOR` for a floor of 0, or ``not given``.

    Parameters
    ----------
    floor
        StepDownFloor, every point's floor, [m^3/s]
    index
        the point's index

    Returns
    -------
    text : str
        the cell
    """
    if str(floor.reason[index]):
        return "not given"
    if not float(floor.flow[index]) > 0.0:
        return NO_STEP_DOWN_FLOOR
    return f"{amount(float(floor.flow[index]), 'm^3/s')} at {amount(float(floor.speed[index]), 'rad/s')}"


def step_down_floor_meaning(floor: Any, index: int) -> str:
    """What the floor says, or why it is not given.

    Parameters
    ----------
    floor
        StepDownFloor, every point's floor, [m^3/s]
    index
        the point's index

    Returns
    -------
    text : str
        the sentence
    """
    reason = str(floor.reason[index])
    if reason:
        return STEP_DOWN_REASONS[reason]
    if not float(floor.flow[index]) > 0.0:
        return "no step of the demand, even to 0, stops the running rotor"
    return "a step of the demand below it stops the running rotor"


def step_down_floor_text(floor: Any, index: int, flow: float, cavitation: Cavitation) -> str:
    """A point's step-down floor with its conditions, or why it is not given (``flow``: the
    point's load flow [m^3/s]).

    Parameters
    ----------
    floor
        StepDownFloor, every point's floor, [m^3/s]
    index
        the point's index
    flow
        the point's load flow, [m^3/s]
    cavitation
        the load's cavitation model

    Returns
    -------
    text : str
        the sentence
    """
    conditions = step_down_conditions(flow, load_of(floor, index, cavitation), getattr(floor, "fidelity", Fidelity.LINEAR))
    value = step_down_floor_value(floor, index)
    if value == NO_STEP_DOWN_FLOOR:
        value = "none"
    return f"step-down floor {value} ({conditions}): {step_down_floor_meaning(floor, index)}"


def ramp_down_conditions(flow: float, to_flow: float, load: str, fidelity: Fidelity = Fidelity.LINEAR) -> str:
    """The conditions of a ramp-down time: from where, down to which flow, fidelity and load model
    (``load``: the load's cavitation model, or ``throttle``).

    Parameters
    ----------
    flow
        the load flow the ramp starts from, [m^3/s]
    to_flow
        the flow it ramps down to, [m^3/s]
    load
        the load's cavitation model, or ``throttle``
    fidelity
        the fidelity of the ramp time

    Returns
    -------
    text : str
        the conditions
    """
    start = f"from the steady state at {amount(flow, 'm^3/s')}"
    if not math.isfinite(to_flow):
        return f"{start} down to its lowest stable flow (none found); {_model_and_load(load, fidelity)}"
    if not to_flow < flow:   # no ramp goes down to a flow at or above its start
        return f"{start}, not above the lowest stable flow {amount(to_flow, 'm^3/s')}; {_model_and_load(load, fidelity)}"
    return f"{start} down to {amount(to_flow, 'm^3/s')}; {_model_and_load(load, fidelity)}"


def ramp_down_value(ramp: Any, index: int) -> str:
    """A point's shortest safe ramp-down time as a data sheet's cell, with its unit:
    ``0 s``, ``41.2 ms`` or ``not given``.

    Parameters
    ----------
    ramp
        RampDownTime, every point's shortest safe ramp, [s]
    index
        the point's index

    Returns
    -------
    text : str
        the cell
    """
    if str(ramp.reason[index]):
        return "not given"
    time = float(ramp.time[index])
    return "0 s" if time == 0.0 else f"{time * 1000.0:.4g} ms"


def ramp_down_meaning(ramp: Any, index: int) -> str:
    """What the ramp-down time says, or why it is not given.

    Parameters
    ----------
    ramp
        RampDownTime, every point's shortest safe ramp, [s]
    index
        the point's index

    Returns
    -------
    text : str
        the sentence
    """
    reason = str(ramp.reason[index])
    if reason:
        return RAMP_DOWN_REASONS[reason]
    if float(ramp.time[index]) == 0.0:
        return "even a step down to the lowest stable flow keeps it turning"
    return ("every ramp down to the lowest stable flow lasting at least this keeps the running rotor turning; "
            "shorter ones may stop it")


def load_of(result: Any, index: int, cavitation: Cavitation) -> str:
    """The load a step-down floor or a ramp-down time is given for: the cavitation model of a
    constant-flow load, or ``throttle`` (a throttle has no cavitation model to name).

    Parameters
    ----------
    result
        a StepDownFloor or RampDownTime
    index
        the point's index
    cavitation
        the load's cavitation model

    Returns
    -------
    load : str
        the cavitation model's name, or ``throttle``
    """
    model = cavitation_of(result, index, cavitation)
    return "throttle" if model is None else str(model)


def cavitation_of(result: Any, index: int, cavitation: Cavitation) -> Cavitation | None:
    """The cavitation model a step-down floor or a ramp-down time holds for: the load's, or None
    for a throttle, which has none (its orifice passes no flow at P_B = 0).

    Parameters
    ----------
    result
        a StepDownFloor or RampDownTime
    index
        the point's index
    cavitation
        the load's cavitation model

    Returns
    -------
    model : Cavitation | None
        the model, or None for a throttle
    """
    return None if str(result.reason[index]) == "throttle" else cavitation


def ramp_down_text(ramp: Any, index: int, flow: float, cavitation: Cavitation) -> str:
    """A point's shortest safe ramp-down time with its conditions, or why it is not given
    (``flow``: the point's load flow [m^3/s]).

    Parameters
    ----------
    ramp
        RampDownTime, every point's shortest safe ramp, [s]
    index
        the point's index
    flow
        the point's load flow, [m^3/s]
    cavitation
        the load's cavitation model

    Returns
    -------
    text : str
        the sentence
    """
    conditions = ramp_down_conditions(flow, float(ramp.to_flow[index]), load_of(ramp, index, cavitation), ramp.fidelity)
    return f"min ramp-down time {ramp_down_value(ramp, index)} ({conditions}): {ramp_down_meaning(ramp, index)}"


def ramp_down_entry(ramp: Any, index: int, cavitation: Cavitation) -> dict[str, Any]:
    """A point's ``min_ramp_down_time`` as JSON with its conditions and why it is ``null``.

    Parameters
    ----------
    ramp
        RampDownTime, every point's shortest safe ramp, [s]
    index
        the point's index
    cavitation
        the load's cavitation model (written null for a throttle, which needs none)

    Returns
    -------
    entry : dict[str, Any]
        dict, the time [s] and its conditions
    """
    from hydrocreep.report.display import json_number

    reason = str(ramp.reason[index])
    return {"min_ramp_down_time": json_number(ramp.time[index]),
            "min_ramp_down_to_flow": json_number(ramp.to_flow[index]),
            "min_ramp_down_time_conditions": {"fidelity": str(ramp.fidelity),
                                              "cavitation": cavitation_of(ramp, index, cavitation),
                                              "from": "the steady state at the point's load flow",
                                              "to": _RAMP_TARGET[ramp.fidelity], "meaning": RAMP_DOWN_MEANING,
                                              "validity": RAMP_DOWN_VALIDITY[ramp.fidelity]},
            "min_ramp_down_time_not_reported": reason or None}

"""Advice at nonlinear fidelity: each suggestion moved to the exact engine's own crossing.

The advice search (:mod:`hydrocreep.studies.advice`) finds, per parameter, the value at which
the closed form's margin meets the gate. At nonlinear fidelity the gate is the exact engine's,
and where the start-up cavitates the two crossings differ (the prototype at 26 L/min: its closed
form passes at T_s = 23.4 N*m, the engine at 22.6 N*m: the cavity deepens the trough). So each suggestion is taken as the first
guess of a search on the engine: from the present value (which fails) towards the closed form's,
grown by steps of the change (inside the parameter's valid interval and the spec's advice bounds)
until the engine passes, then narrowed to a relative :data:`VALUE_RTOL` (Brent's method on the
engine's signed least speed at the gate, docs/derivations.md section 23). The value reported
passes the engine's gate (one start-up with the impulse scaled by the gate,
:func:`hydrocreep.engines.fidelity.gate_speeds`); a suggestion no value inside those
limits makes pass is dropped. Every search advances in one batched call a round.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from hydrocreep.engines.fidelity import STARTING, gate_speeds
from hydrocreep.engines.searches import Bracket, Search, advance_together, stops
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.design import joined, rows_of
from hydrocreep.model.modes import Cavitation
from hydrocreep.model.parameters import SWEEPABLE, with_values

__all__ = ["VALUE_RTOL", "EngineCandidate", "crossing_search", "refined_on_engine"]

#: The relative width [-] to which a suggestion's value is located on the engine (the advice
#: prints three or four digits).
VALUE_RTOL = 1e-4
#: The factors on the closed form's change tried in turn until the engine passes: small steps
#: first (the two crossings are within a few per cent where the cavity is brief, so the bracket
#: left to bisect is narrow), then doublings, up to 32 times the change before it is given up.
_GROWTH = (1.0, 1.1, 1.25, 1.5, 2.0, 4.0, 8.0, 16.0, 32.0)


@dataclasses.dataclass(frozen=True)
class EngineCandidate:
    """One suggestion to refine: its parameter's path, the present and the closed form's value
    (SI), the interval it may take, the point's gate and cavitation model, and the point's
    inputs (:data:`hydrocreep.model.parameters.SolverInputs` of scalars)."""

    parameter: str
    present: float
    suggested: float
    limits: tuple[float, float]
    gate: float
    cavitation: Cavitation
    inputs: Any


def crossing_search(present: float, suggested: float, low: float, high: float,
                    rtol: float = VALUE_RTOL) -> Search[float | None]:
    """One suggestion's search (:mod:`hydrocreep.engines.searches`; sent True, or a measure at or
    below 0, where the value *fails* the gate): the value nearest ``present`` known to pass,
    within ``rtol`` of the crossing, starting from ``suggested`` and moving away from ``present``
    by the factors of :data:`_GROWTH` on the change, clipped to ``[low, high]``; None where no
    value tried passes. The bracket left is narrowed by Brent's method on the measure where both
    its ends have one, else by bisection."""
    failing: tuple[float, bool | float] = (present, True)
    passing: tuple[float, bool | float] | None = None
    change = suggested - present
    tried = math.nan
    for factor in _GROWTH:
        value = min(max(present + change * factor, low), high)
        if value in (tried, present):
            break
        tried = value
        outcome = yield value
        if not stops(outcome):
            passing = (value, outcome)
            break
        failing = (value, outcome)
    if passing is None:
        return None
    bracket = Bracket(min(failing[0], passing[0]), max(failing[0], passing[0]), high_stops=failing[0] > passing[0])
    bracket.at_low, bracket.at_high = (failing[1], passing[1]) if failing[0] < passing[0] else (passing[1], failing[1])

    def passes() -> float:
        return bracket.low if bracket.high_stops else bracket.high

    def narrow() -> bool:
        return not bracket.high - bracket.low > rtol * abs(passes())

    if bracket.measured:
        yield from bracket.interpolated(float, float, rtol * min(abs(bracket.low), abs(bracket.high)), narrow)
    while not narrow():
        yield from bracket.probe(0.5 * (bracket.low + bracket.high))
    return passes()


def refined_on_engine(candidates: Sequence[EngineCandidate]) -> list[float | None]:
    """Each candidate's value on the exact engine (:func:`crossing_search`), or None."""
    stacked = tuple(joined([c.inputs[part] for c in candidates]) for part in range(3))
    searches = [crossing_search(c.present, c.suggested, *c.limits) for c in candidates]

    def fails(points: np.ndarray, values: np.ndarray) -> np.ndarray:
        # each parameter's candidates changed together, then every candidate on the engine at once
        # (one batched start-up a round: a call per parameter cost 8 ms each, most of a judge)
        order: list[int] = []
        parts: list[Any] = []
        for parameter in sorted({candidates[k].parameter for k in points.tolist()}):
            group = np.nonzero([candidates[k].parameter == parameter for k in points.tolist()])[0]
            rows = points[group]
            parts.append(with_values(tuple(rows_of(part, rows) for part in stacked),
                                     [(SWEEPABLE[parameter], values[group])]))
            order.extend(group.tolist())
        changed = tuple(joined([part[k] for part in parts], [len(p[2].swash_angle) for p in parts]) for k in range(3))
        measures = np.zeros(points.size)
        measures[np.array(order, dtype=np.intp)] = _gate_speeds(changed, [candidates[int(points[k])] for k in order])
        return measures

    return advance_together(searches, fails, ("advice on the exact engine", "suggestions"))


def _gate_speeds(inputs: Any, group: Sequence[EngineCandidate]) -> np.ndarray:
    """Each changed point's signed least speed at its gate [rad/s]
    (:func:`hydrocreep.engines.fidelity.gate_speeds`): above 0 exactly where it starts (the closed
    form's verdict: Eq. 14) and passes its gate on the exact engine."""
    transformer, fluid, conditions = inputs
    with np.errstate(all="ignore"):
        starts = np.isin(assess_points(transformer, fluid, conditions, verdicts_only=True).verdicts(), STARTING)
    speeds = gate_speeds(transformer, fluid, conditions, [c.gate for c in group], [c.cavitation for c in group])
    found: np.ndarray = np.where(starts, speeds, 0.0)
    return found

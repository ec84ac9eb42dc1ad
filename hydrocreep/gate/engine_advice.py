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
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from hydrocreep.engines.fidelity import STARTING, gate_speeds
from hydrocreep.engines.searches import Bracket, Probes, advance_together, inverse_interpolation, stops
from hydrocreep.errors import LimitError
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.design import joined, rows_of
from hydrocreep.model.modes import Cavitation
from hydrocreep.model.parameters import SWEEPABLE, with_values

__all__ = ["VALUE_RTOL", "EngineCandidate", "crossing_search", "refined_on_engine"]

#: The relative width [-] to which a suggestion's value is located on the engine (the advice
#: prints three or four digits).
VALUE_RTOL = 1e-4
#: The factors on the closed form's change tried in the first round, together (the two
#: crossings are within a few per cent where the cavity is brief): three measures to interpolate.
_FIRST = (1.0, 1.1, 1.25)
#: The largest factor on the change tried before the suggestion is given up.
_MOST = 32.0
#: Rounds a search may take to find its bracket (each at least doubles its reach, up to
#: :data:`_MOST`): a bound, far above what a search needs.
_ROUNDS = 200


@dataclasses.dataclass(frozen=True)
class EngineCandidate:
    """One suggestion to refine: its parameter's path, the present and the closed form's value
    (SI), the interval it may take, the point's gate and cavitation model, and the point's
    inputs (:data:`hydrocreep.model.parameters.SolverInputs` of scalars). On a ``passing`` point
    the suggestion is where its margin would be lost: the search looks for the first value that
    fails, the outcome of each value turned around."""

    parameter: str
    present: float
    suggested: float
    limits: tuple[float, float]
    gate: float
    cavitation: Cavitation
    inputs: Any
    passing: bool = False


def crossing_search(present: float, suggested: float, low: float, high: float,
                    rtol: float = VALUE_RTOL) -> Probes[float | None]:
    """One suggestion's search (:data:`hydrocreep.engines.searches.Probes`; each outcome True, or a
    measure at or below 0, where the value *fails* the gate): the value nearest ``present`` known
    to pass, within ``rtol`` of the crossing, on the line ``present + t (suggested - present)``
    clipped to ``[low, high]`` and to ``t <=`` :data:`_MOST`; None where no value on it passes.

    The first round tries the factors :data:`_FIRST` together; until one passes, each round tries
    a pair ``rtol/2`` apart around the crossing extrapolated through the failing measures (or
    twice as far, without them); the bracket left is narrowed by
    :meth:`~hydrocreep.engines.searches.Bracket.paired`, pairs around the interpolated crossing,
    so that the round whose estimate is within ``rtol/4`` of it ends the search (docs/derivations.md
    section 23); by bisection where the outcomes are bools. Raises
    :class:`~hydrocreep.errors.LimitError` where no bracket is found in :data:`_ROUNDS` rounds.

    Parameters
    ----------
    present
        the parameter's present value, which fails the gate, SI
    suggested
        the closed form's value, at which its margin meets the gate, SI
    low, high
        the interval the value may take (the parameter's valid one and the spec's advice
        bounds), SI
    rtol
        the relative width to which the crossing is located, [-]

    Yields
    ------
    values : float | tuple[float, ...]
        a value to try, or a tuple of values, of the parameter, SI

    Receives
    --------
    outcomes
        for each value, True or a measure at or below 0 where it fails the gate: whether the
        start-up stops (bool), or the engine's signed least speed at the gate, [rad/s]; a tuple for a tuple

    Returns
    -------
    value : Probes[float | None]
        the value nearest ``present`` known to pass, within ``rtol`` of the crossing, SI;
        None where no value on the line passes
    """
    change = suggested - present
    reach = (high - present) / change if change > 0 else (low - present) / change if change < 0 else 0.0
    top = min(_MOST, reach)
    if not top > 0.0:
        return None

    def value(t: float) -> float:
        return min(max(present + change * t, low), high)

    tried: dict[float, bool | float] = {0.0: True}   # the present fails
    probes: tuple[float, ...] = tuple(sorted({min(t, top) for t in _FIRST}))
    for _ in range(_ROUNDS):
        outcomes = yield tuple(value(t) for t in probes)
        tried.update(zip(probes, outcomes))
        fail, passing = _ends(tried)
        if passing is not None:
            break
        if fail >= top:
            return None
        probes = _reaching(tried, fail, top, rtol * abs(value(fail)) / (4.0 * abs(change)))
    else:
        raise LimitError(f"the advice's search on the exact engine found no bracket in {_ROUNDS} rounds")
    bracket = _bracket(tried, value, fail, passing)

    def passes() -> float:
        return bracket.low if bracket.high_stops else bracket.high

    def done() -> bool:
        return not bracket.high - bracket.low > rtol * abs(passes())

    yield from bracket.paired(float, float, 0.25 * rtol * abs(value(passing)), done, first_alone=False)
    while not done():
        yield from bracket.probe(0.5 * (bracket.low + bracket.high))
    return passes()


def _measured(tried: dict[float, bool | float]) -> list[tuple[float, float]]:
    """The factors tried with a measure (a nonzero float: a 0 is a start-up the closed form says
    does not start, no slope), in order."""
    return sorted((t, m) for t, m in tried.items() if not isinstance(m, bool) and m != 0.0 and math.isfinite(m))


def _ends(tried: dict[float, bool | float]) -> tuple[float, float | None]:
    """The least factor known to pass (None if none) and the largest below it known to fail."""
    passing = min((t for t, m in tried.items() if not stops(m)), default=None)
    fail = max(t for t, m in tried.items() if stops(m) and (passing is None or t < passing))
    return fail, passing


def _bracket(tried: dict[float, bool | float], value: Callable[[float], float], fail: float, passing: float) -> Bracket:
    """The bracket on the value between the factors ``fail`` and ``passing``, its outcomes at
    both ends, and the measured value nearest it as the third point to interpolate through."""
    failing, passed = value(fail), value(passing)
    bracket = Bracket(min(failing, passed), max(failing, passed), high_stops=failing > passed)
    bracket.at_low, bracket.at_high = (tried[fail], tried[passing]) if failing < passed else (tried[passing], tried[fail])
    others = [(t, m) for t, m in _measured(tried) if t not in (fail, passing)]
    if others:
        t, m = min(others, key=lambda point: min(abs(point[0] - fail), abs(point[0] - passing)))
        bracket.previous = (value(t), m)
    return bracket


def _reaching(tried: dict[float, bool | float], fail: float, top: float, half: float) -> tuple[float, ...]:
    """The next round's factors where nothing passes yet: a pair around the crossing extrapolated
    (:func:`~hydrocreep.engines.searches.inverse_interpolation`) through the last three, or two,
    failing measures, at most twice as far as the furthest tried; that furthest alone where there
    is no slope to extrapolate (bools, or a measure that does not rise)."""
    furthest = min(top, 2.0 * max(fail, 1.0))
    failing = [(t, m) for t, m in _measured(tried) if t <= fail]
    estimate = math.nan
    for points in (failing[-3:], failing[-2:]):
        if len(points) >= 2:
            estimate = inverse_interpolation(points)
            if fail < estimate:
                break
    if not fail < estimate:
        return (furthest,)
    centre = min(max(estimate, fail + 2.0 * half), furthest)
    return tuple(sorted({min(centre - half, top), min(centre + half, top)}))


def refined_on_engine(candidates: Sequence[EngineCandidate]) -> list[float | None]:
    """Each candidate's value on the exact engine (:func:`crossing_search`), or None; every
    search advances in one batched start-up a round (:func:`hydrocreep.engines.searches.advance_together`).

    Parameters
    ----------
    candidates
        EngineCandidate, the suggestions to refine, SI

    Returns
    -------
    values : list[float | None]
        list, per candidate, of the value that passes its gate on the exact engine, SI; None
        where no value within its limits does
    """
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
        # a passing point's search looks for the margin's loss: a value that passes is its "failure"
        turned = np.array([candidates[k].passing for k in points.tolist()], dtype=bool)
        return np.where(turned, np.where(measures > 0.0, 0.0, 1.0), measures)

    found = advance_together(searches, fails, ("advice on the exact engine", "suggestions"))
    return _off_the_edge(candidates, found, stacked, fails)


def _off_the_edge(candidates: Sequence[EngineCandidate], found: list[float | None], stacked: Any,
                  fails: Any) -> list[float | None]:
    """``found`` with each value of a failing point that lies on the edge of the model's validity
    (a relative :data:`~hydrocreep.studies.advice.EDGE_STEP` back toward the present value the
    rotor has no start-up in the closed form: no breakaway, or friction data that contradict each
    other, T_s at T_c) moved that step into the side that passes, where the engine still passes it
    there: the engine's search ends within its width of the edge, and written as printed, to four
    digits, a value on the edge itself may lie on its wrong side."""
    from hydrocreep.studies.advice import EDGE_STEP

    out = list(found)
    rows = [k for k, v in enumerate(found) if v is not None and not candidates[k].passing and v != candidates[k].present]
    if not rows:
        return out
    index = np.array(rows, dtype=np.intp)
    value = np.array([found[k] for k in rows], dtype=float)
    direction = np.sign(value - np.array([candidates[k].present for k in rows]))
    beyond = []
    for parameter in sorted({candidates[k].parameter for k in rows}):
        group = np.nonzero([candidates[k].parameter == parameter for k in rows])[0]
        changed = with_values(tuple(rows_of(part, index[group]) for part in stacked),
                              [(SWEEPABLE[parameter], value[group] * (1.0 - direction[group] * EDGE_STEP))])
        with np.errstate(all="ignore"):
            verdicts = assess_points(*changed, verdicts_only=True).verdicts()
        beyond += [(int(g), v not in STARTING) for g, v in zip(group, np.ravel(np.array(verdicts, dtype=object)))]
    edge = np.array(sorted(g for g, no_start in beyond if no_start), dtype=np.intp)
    if not edge.size:
        return out
    moved = value[edge] * (1.0 + direction[edge] * EDGE_STEP)
    passing = fails(index[edge], moved) > 0.0
    for g, v, ok in zip(edge.tolist(), moved.tolist(), passing.tolist()):
        if ok:
            out[rows[g]] = v
    return out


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

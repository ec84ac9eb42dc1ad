"""Many points' one-dimensional searches advanced together.

A search is a generator that yields the value it wants tried, is sent whether the point's
start-up *stops* there, and returns its result. :func:`advance_together` asks every pending
search's question in one vectorised call a round, so each point's search is the one it would
run alone, whatever else is in the batch (the same inputs give the same result however they
are batched).

A search may also yield several values at once, a tuple (:data:`Probes`), and is sent their
outcomes as a tuple: a round then tries each of them, so that a search which knows roughly
where its answer lies can bracket it from both sides in one round.

What a search is sent is either a bool (the start-up stops) or a signed measure, a float at
or below 0 exactly where it stops (the exact engine's least speed,
:func:`hydrocreep.engines.exact_batch.lowest_speeds_within`). With measures at both ends of its
bracket a search interpolates (the inverse interpolation of Brent's method on the measure, with
two values a round around each estimate: :meth:`Bracket.paired`, docs/derivations.md section 23);
with bools it bisects.

Several kinds of search (a judgement's margins, lowest stable flows and step-down floors) can
share their rounds: each is a :class:`Stage`, whose ``ask`` turns a round's values into a
request, and :func:`advance_stages` answers every stage's request of a round in one call (one
batched engine run instead of one a stage). A computation that needs a stage's results is
written as a generator that yields the :class:`Stage` and is sent its results (:data:`Staged`),
so that :func:`run_staged` can run several such computations' stages together, and
:func:`run_alone` one on its own; the results are the same either way.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Generator, Iterator, Sequence
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

__all__ = ["Bracket", "Probes", "Search", "Stage", "Staged", "advance_stages", "advance_together", "engine_answer",
           "inverse_interpolation", "reporting", "run_alone", "run_staged", "stops"]

R = TypeVar("R")
#: a search: yields a value to try, is sent whether the start-up stops there (a bool, or a
#: measure at or below 0 where it stops), returns its result
Search = Generator[float, "bool | float", R]
#: a search that may also yield several values a round (a tuple), and is then sent their outcomes (a tuple)
Probes = Generator["float | tuple[float, ...]", Any, R]
#: Rounds :meth:`Bracket.paired` may take: it halves the bracket at least every two rounds, so
#: from any bracket to a width of 1e-12 of it takes at most 80; a bound, never reached.
_PAIRED_ROUNDS = 200
#: Who is told of the searches' progress in this context (:func:`reporting`), or None.
_REPORT: ContextVar[Callable[[int, int, tuple[str, str]], None] | None] = ContextVar("search_progress", default=None)


@contextlib.contextmanager
def reporting(progress: Callable[[int, int, tuple[str, str]], None] | None) -> Iterator[None]:
    """Within it, every :func:`advance_together` tells ``progress(done, total, (what, unit))``
    after each round: its searches finished, of how many, and what they search (a judgement's
    margins, lowest stable flows, step-down floors, advice: each its own stage). The searches'
    results do not depend on it.

    Parameters
    ----------
    progress
        called as ``progress(done, total, (what, unit))`` after each round, or None (no reports)

    Yields
    ------
    nothing : None
        the context in which the searches report to ``progress``
    """
    token = _REPORT.set(progress)
    try:
        yield
    finally:
        _REPORT.reset(token)


def stops(outcome: bool | float) -> bool:
    """Whether a search's outcome says the start-up stops (a measure: at or below 0).

    Parameters
    ----------
    outcome
        whether the start-up stops (bool), or the engine's signed least speed, [rad/s]

    Returns
    -------
    stops : bool
        whether it stops
    """
    return outcome if isinstance(outcome, bool) else not outcome > 0.0


class Bracket:
    """A search's bracket ``low < high`` on the value it searches: one end known to stop the
    start-up, the other not (``high_stops`` says which; an unknown end is infinite), with the
    outcome found at each end (a measure, or a bool).

    Parameters
    ----------
    low, high
        the bracket's ends, in the unit of the value searched (a load flow [m^3/s], a
        margin [-]); an unknown end infinite
    high_stops
        whether the start-up stops at ``high`` (else at ``low``)
    """

    def __init__(self, low: float, high: float, high_stops: bool) -> None:
        self.low, self.high, self.high_stops = low, high, high_stops
        self.at_low: bool | float = not high_stops
        self.at_high: bool | float = high_stops
        #: the last end the bracket moved from, with its outcome (a third point to interpolate through)
        self.previous: tuple[float, bool | float] | None = None

    def probe(self, value: float) -> Search[None]:
        """Try ``value`` if it lies inside the bracket, and narrow the bracket by its outcome.

        Parameters
        ----------
        value
            the value to try, in the bracket's unit

        Yields
        ------
        value : float
            the value to try (nothing when it lies outside the bracket)

        Receives
        --------
        outcome
            whether the start-up stops there (bool), or the engine's signed least speed, [rad/s]
        """
        if self.low < value < self.high:
            self.record(value, (yield value))

    def record(self, value: float, outcome: bool | float) -> None:
        """Narrow the bracket by the outcome at ``value``: the end on the same side moves there.

        Parameters
        ----------
        value
            the value tried, in the bracket's unit
        outcome
            whether the start-up stops there (bool), or the engine's signed least speed, [rad/s]
        """
        if stops(outcome) == self.high_stops:
            if math.isfinite(self.high):
                self.previous = (self.high, self.at_high)
            self.high, self.at_high = value, outcome
        else:
            if math.isfinite(self.low):
                self.previous = (self.low, self.at_low)
            self.low, self.at_low = value, outcome

    def probes(self, values: tuple[float, ...]) -> Probes[None]:
        """Try the ``values`` that lie inside the bracket in one round, and narrow it by their
        outcomes (in order: a value the others have put outside is kept as :attr:`previous`).

        Parameters
        ----------
        values
            the values to try, in the bracket's unit

        Yields
        ------
        inside : float | tuple[float, ...]
            tuple of the ``values`` that lie inside the bracket (nothing when none does)

        Receives
        --------
        outcomes
            tuple, one a value: whether the start-up stops (bool), or the engine's signed
            least speed, [rad/s]
        """
        inside = tuple(value for value in values if self.low < value < self.high)
        if inside:
            for value, outcome in zip(inside, (yield inside)):
                if self.low < value < self.high:
                    self.record(value, outcome)
                elif not isinstance(outcome, bool):   # beside the end it moved: a third point
                    self.previous = (value, outcome)

    @property
    def measured(self) -> bool:
        """Whether both ends are finite with measures (floats) found there."""
        return (math.isfinite(self.low) and math.isfinite(self.high)
                and not isinstance(self.at_low, bool) and not isinstance(self.at_high, bool))

    def paired(self, forward: Callable[[float], float], backward: Callable[[float], float], half: float,
               done: Callable[[], bool], first_alone: bool = True) -> Probes[None]:
        """Narrow the bracket until ``done()``, in the coordinate ``x = forward(value)``
        (``backward`` its inverse): by inverse interpolation of the measure
        (:func:`inverse_interpolation` through both ends and the point :attr:`previous`, where they
        have measures), one value at the estimate and then, once an estimate has been tried, two
        values ``2 half`` apart around the next (so that an estimate within ``half`` of the
        crossing ends the search in that round; without ``first_alone``, a pair from the first);
        by bisection where an end has no measure, the estimate falls outside, or the bracket has
        not halved over the last two rounds. Every value tried lies inside the bracket, so it
        stays one (docs/derivations.md section 23). Raises
        :class:`~hydrocreep.errors.LimitError` after :data:`_PAIRED_ROUNDS` rounds.

        Parameters
        ----------
        forward
            the coordinate in which to interpolate, ``x = forward(value)``
        backward
            its inverse, ``value = backward(x)``
        half
            half the distance between a pair's two values, in x
        done
            whether the bracket is narrow enough (called before each round)
        first_alone
            whether the first estimate is tried alone (else as a pair)

        Yields
        ------
        values : float | tuple[float, ...]
            a value to try, or a tuple of two, inside the bracket, in its unit

        Receives
        --------
        outcomes
            for each value, whether the start-up stops (bool), or the engine's signed least
            speed, [rad/s]; a tuple for a tuple
        """
        widths, estimated = [math.inf, math.inf], not first_alone
        for _ in range(_PAIRED_ROUNDS):
            if done():
                return
            low, high = forward(self.low), forward(self.high)
            # an estimate is taken while the bracket keeps halving every two rounds (an estimate
            # next to the crossing moves one end little, the next pair ends the search)
            estimate = self._estimate(forward) if high - low <= 0.5 * widths[-2] else math.nan
            widths.append(high - low)
            if not low <= estimate <= high:
                yield from self.probe(backward(0.5 * (low + high)))
                continue
            step = min(half, 0.25 * (high - low))
            centre = min(max(estimate, low + step), high - step)   # a crossing at an end: tried beside it
            if not estimated:
                estimated = True
                yield from self.probe(backward(centre))
                continue
            yield from self.probes((backward(centre - step), backward(centre + step)))
        if not done():
            from hydrocreep.errors import LimitError

            raise LimitError(f"a boundary search did not narrow its bracket in {_PAIRED_ROUNDS} rounds")

    def _estimate(self, forward: Callable[[float], float]) -> float:
        """Where the measure is 0 by :func:`inverse_interpolation` in ``x = forward(value)``
        through the ends and :attr:`previous` (NaN where an end has no measure)."""
        if not self.measured:
            return math.nan
        points = [(forward(self.low), float(self.at_low)), (forward(self.high), float(self.at_high))]
        if self.previous is not None and not isinstance(self.previous[1], bool):
            points.append((forward(self.previous[0]), float(self.previous[1])))
        return inverse_interpolation(points)


def inverse_interpolation(points: Sequence[tuple[float, float]]) -> float:
    """Where a function through ``points`` (two or three ``(x, f(x))``) is 0 by inverse
    interpolation, Lagrange's polynomial of x in f (the secant through two points; through
    three exact for an f whose inverse is quadratic, and close for a smooth f near its root, as
    in Brent's method); NaN where two values of f are equal.

    Parameters
    ----------
    points
        two or three ``(x, f(x))``, in any units (x's is the result's)

    Returns
    -------
    x : float
        where the interpolant is 0, in the unit of the points' x; NaN where two f are equal
    """
    total = 0.0
    for i, (x_i, f_i) in enumerate(points):
        weight = 1.0
        for j, (_, f_j) in enumerate(points):
            if j != i:
                if f_i == f_j:
                    return math.nan
                weight *= f_j / (f_j - f_i)
        total += x_i * weight
    return total


@dataclass(frozen=True)
class Stage:
    """Searches of one kind and how a round asks about them: ``ask(points, values)`` turns the
    values the searches ``points`` (an index array) want tried into a request, which the
    answer of :func:`advance_stages` turns into their outcomes (a bool array, or measures);
    ``what`` (a description and the unit counted) names them in the progress reports.

    Parameters
    ----------
    searches
        the searches of the stage, one a point
    ask
        ``ask(points, values)``, the request for the searches ``points`` (an index array) and
        the values they want tried (an array, in the searches' unit)
    what
        a description of the searches and the unit counted, for the progress reports
    """

    searches: Sequence[Search[Any] | Probes[Any]]
    ask: Callable[[np.ndarray, np.ndarray], Any]
    what: tuple[str, str] = ("engine searches", "points")


#: A computation that runs engine searches: it yields each :class:`Stage` it needs, is sent that
#: stage's results (one a search, in order), and returns its own result.
Staged = Generator[Stage, list[Any], R]


def advance_stages(stages: Sequence[Stage], answer: Callable[[list[Any]], list[np.ndarray]],
                   what: tuple[str, str] | None = None) -> list[list[Any]]:
    """Each stage's results (one a search, in order). Each round asks every stage that has
    searches going for its request and ``answer``s all of them in one call (a list of
    requests in, a list of outcome arrays out), so each search is the one it would run alone.
    Within :func:`reporting`, each round is told per stage, or with ``what`` as that one stage
    (every search of every stage counted: a display that shows one stage at a time).

    Parameters
    ----------
    stages
        the stages to advance together
    answer
        the round's requests (one a live stage, in order) -> their outcomes (one array a
        request: bools, or the engine's signed least speeds [rad/s])
    what
        a description and the unit counted, to report the stages as one; None: each its own

    Returns
    -------
    results : list[list[Any]]
        list, per stage, of its searches' results (in order)
    """
    report = _REPORT.get()
    found: list[dict[int, Any]] = [{} for _ in stages]
    pending: list[dict[int, Any]] = [{} for _ in stages]
    for stage, done, going in zip(stages, found, pending):
        for k, search in enumerate(stage.searches):
            try:
                going[k] = next(search)
            except StopIteration as finished:
                done[k] = finished.value
    while any(pending):
        live = [n for n, going in enumerate(pending) if going]
        asked_rows = [_flattened(pending[n]) for n in live]
        asked = [stages[n].ask(rows, values) for n, (rows, values, _) in zip(live, asked_rows)]
        for n, (_, _, sizes), outcomes in zip(live, asked_rows, answer(asked)):
            _send(stages[n].searches, sizes, outcomes, found[n], pending[n])
        if report is not None:
            _report(report, stages, found, live, what)
    return [[done[k] for k in range(len(stage.searches))] for stage, done in zip(stages, found)]


def _flattened(going: dict[int, Any]) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """The searches going and the values they ask, one row a value (a search that asks a tuple
    has a row for each of its values), and the size of each search's question (0: one value, not
    a tuple)."""
    if not any(isinstance(asked, tuple) for asked in going.values()):
        rows = np.fromiter(going, dtype=np.intp, count=len(going))
        return rows, np.fromiter(going.values(), dtype=float, count=rows.size), [0] * rows.size
    sizes = [len(asked) if isinstance(asked, tuple) else 0 for asked in going.values()]
    rows = np.repeat(np.fromiter(going, dtype=np.intp, count=len(going)), [max(size, 1) for size in sizes])
    values = [value for asked in going.values() for value in (asked if isinstance(asked, tuple) else (asked,))]
    return rows, np.array(values, dtype=float), sizes


def _send(searches: Sequence[Search[Any] | Probes[Any]], sizes: list[int], outcomes: np.ndarray,
          found: dict[int, Any], pending: dict[int, Any]) -> None:
    """Each search going (in ``pending``'s order, its question of ``sizes``) sent its outcome, or
    its outcomes as a tuple; one that finishes moves from ``pending`` to ``found``."""
    as_sent = bool if outcomes.dtype == np.bool_ else float
    listed = [as_sent(outcome) for outcome in outcomes.tolist()]
    at = 0
    for k, size in zip(list(pending), sizes):
        sent: Any = tuple(listed[at:at + size]) if size else listed[at]
        at += max(size, 1)
        try:
            pending[k] = searches[k].send(sent)
        except StopIteration as finished:
            found[k] = finished.value
            del pending[k]


def _report(report: Callable[[int, int, tuple[str, str]], None], stages: Sequence[Stage], found: list[dict[int, Any]],
            live: list[int], what: tuple[str, str] | None) -> None:
    if what is not None:
        report(sum(map(len, found)), sum(len(stage.searches) for stage in stages), what)
        return
    for n in live:
        report(len(found[n]), len(stages[n].searches), stages[n].what)


def run_staged(computations: Sequence[Staged[Any]], answer: Callable[[list[Any]], list[np.ndarray]],
               what: tuple[str, str] | None = None) -> list[Any]:
    """Each computation's result, their stages run together: every computation is advanced to
    the stage it needs (or its end), those stages are advanced in shared rounds
    (:func:`advance_stages`, ``what`` naming them together), each is sent its results, and so on
    until every computation has returned.

    Parameters
    ----------
    computations
        the computations (:data:`Staged`) to run together
    answer
        the round's requests -> their outcomes, as for :func:`advance_stages`
    what
        a description and the unit counted, to report the stages as one; None: each its own

    Returns
    -------
    results : list[Any]
        list, each computation's result, in order
    """
    results: dict[int, Any] = {}
    waiting: dict[int, Stage] = {}

    def advance(k: int, sent: list[Any] | None) -> None:
        try:
            waiting[k] = next(computations[k]) if sent is None else computations[k].send(sent)
        except StopIteration as finished:
            results[k] = finished.value
            waiting.pop(k, None)

    for k in range(len(computations)):
        advance(k, None)
    while waiting:
        keys = list(waiting)
        for k, stage_results in zip(keys, advance_stages([waiting[k] for k in keys], answer, what)):
            advance(k, stage_results)
    return [results[k] for k in range(len(computations))]


def run_alone(computation: Staged[R], answer: Callable[[list[Any]], list[np.ndarray]]) -> R:
    """:func:`run_staged` of one computation.

    Parameters
    ----------
    computation
        the computation (:data:`Staged`) to run
    answer
        the round's requests -> their outcomes, as for :func:`advance_stages`

    Returns
    -------
    result : R
        the computation's result
    """
    result: R = run_staged([computation], answer)[0]
    return result


def engine_answer(requests: list[Any]) -> list[np.ndarray]:
    """The exact engine's answer to a round's requests (:func:`hydrocreep.engines.exact_batch.lowest_speeds_of`),
    the engine imported only once a stage asks: a computation that needs no simulation (a
    judgement at linear fidelity) does not load it.

    Parameters
    ----------
    requests
        the round's requests, as the stages' ``ask`` build them

    Returns
    -------
    outcomes : list[np.ndarray]
        list, one array a request: the engine's signed least speeds, [rad/s]
    """
    from hydrocreep.engines.exact_batch import lowest_speeds_of

    return lowest_speeds_of(requests)


def advance_together(searches: Sequence[Search[R] | Probes[R]], stops: Callable[[np.ndarray, np.ndarray], np.ndarray],
                     what: tuple[str, str] = ("engine searches", "points")) -> list[R]:
    """Each search's result; ``stops(points, values)`` says, for the searches ``points`` (an
    index array) and the values they ask for, whether each start-up stops (a bool array, or
    the measures as floats). Each round asks it once, for every search still going; within
    :func:`reporting`, each round is told as ``what`` (a description and the unit counted).

    Parameters
    ----------
    searches
        the searches, one a point
    stops
        ``stops(points, values)`` -> whether each start-up stops (bool array), or the
        engine's signed least speeds, [rad/s]; ``values`` in the searches' unit
    what
        a description of the searches and the unit counted, for the progress reports

    Returns
    -------
    results : list[R]
        list, each search's result, in order
    """
    stage = Stage(searches, lambda points, values: (points, values), what)
    found: list[R] = advance_stages([stage], lambda asked: [stops(*question) for question in asked])[0]
    return found

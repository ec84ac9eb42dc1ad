"""Many points' one-dimensional searches advanced together.

A search is a generator that yields the value it wants tried, is sent whether the point's
start-up *stops* there, and returns its result. :func:`advance_together` asks every pending
search's question in one vectorised call a round, so each point's search is the one it would
run alone, whatever else is in the batch (the same inputs give the same result however they
are batched).

What a search is sent is either a bool (the start-up stops) or a signed measure, a float at
or below 0 exactly where it stops (the exact engine's least speed,
:func:`hydrocreep.engines.exact_batch.lowest_speeds_within`). With measures at both ends of its
bracket a search interpolates (Brent's method on the measure, :meth:`Bracket.interpolated`,
docs/derivations.md section 23); with bools it bisects.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Generator, Iterator, Sequence
from contextvars import ContextVar
from typing import TypeVar

import numpy as np

__all__ = ["Bracket", "Search", "advance_together", "reporting", "stops"]

R = TypeVar("R")
#: a search: yields a value to try, is sent whether the start-up stops there (a bool, or a
#: measure at or below 0 where it stops), returns its result
Search = Generator[float, "bool | float", R]
#: Brent's steps before an interpolating search gives up and bisects what is left.
_BRENT_STEPS = 60
#: Who is told of the searches' progress in this context (:func:`reporting`), or None.
_REPORT: ContextVar[Callable[[int, int, tuple[str, str]], None] | None] = ContextVar("search_progress", default=None)


@contextlib.contextmanager
def reporting(progress: Callable[[int, int, tuple[str, str]], None] | None) -> Iterator[None]:
    """Within it, every :func:`advance_together` tells ``progress(done, total, (what, unit))``
    after each round: its searches finished, of how many, and what they search (a judgement's
    margins, lowest stable flows, step-down floors, advice: each its own stage). The searches'
    results do not depend on it."""
    token = _REPORT.set(progress)
    try:
        yield
    finally:
        _REPORT.reset(token)


def stops(outcome: bool | float) -> bool:
    """Whether a search's outcome says the start-up stops (a measure: at or below 0)."""
    return outcome if isinstance(outcome, bool) else not outcome > 0.0


class Bracket:
    """A search's bracket ``low < high`` on the value it searches: one end known to stop the
    start-up, the other not (``high_stops`` says which; an unknown end is infinite), with the
    outcome found at each end (a measure, or a bool)."""

    def __init__(self, low: float, high: float, high_stops: bool) -> None:
        self.low, self.high, self.high_stops = low, high, high_stops
        self.at_low: bool | float = not high_stops
        self.at_high: bool | float = high_stops

    def probe(self, value: float) -> Search[None]:
        """Try ``value`` if it lies inside the bracket, and narrow the bracket by its outcome."""
        if self.low < value < self.high:
            self.record(value, (yield value))

    def record(self, value: float, outcome: bool | float) -> None:
        if stops(outcome) == self.high_stops:
            self.high, self.at_high = value, outcome
        else:
            self.low, self.at_low = value, outcome

    @property
    def measured(self) -> bool:
        """Whether both ends are finite with measures (floats) found there."""
        return (math.isfinite(self.low) and math.isfinite(self.high)
                and not isinstance(self.at_low, bool) and not isinstance(self.at_high, bool))

    def interpolated(self, forward: Callable[[float], float], backward: Callable[[float], float], xtol: float,
                     done: Callable[[], bool]) -> Search[None]:
        """Narrow the bracket by Brent's method (:func:`hydrocreep.engines.roots.brent_search`)
        on the measure, in the coordinate ``x = forward(value)`` (``backward`` its inverse),
        until ``done()`` or Brent's own width ``xtol`` in x, and then, if not ``done()``, once at
        half that width inside the stopping end (where a measure of exactly 0 or Brent's last
        steps put the boundary); every value tried lies inside the bracket, so the bracket stays
        one (whatever the measure's shape, the search cannot leave it; the caller bisects what is
        left). Needs :attr:`measured`."""
        from hydrocreep.engines.roots import brent_search

        refine = brent_search(forward(self.low), forward(self.high), float(self.at_low), float(self.at_high),
                              0.0, 0.0, 0.0, 0.0, xtol, 0.0, _BRENT_STEPS)
        try:
            x = next(refine)
            while not done():
                value = backward(x)
                if not self.low < value < self.high:
                    return
                outcome = yield value
                self.record(value, outcome)
                x = refine.send(float(outcome))
        except StopIteration:   # Brent's width reached, or a measure of exactly 0 (a stop on the boundary)
            pass
        if not done():   # the boundary is at the stopping end, to Brent's width: try half of it inside
            stopping = forward(self.high if self.high_stops else self.low)
            yield from self.probe(backward(stopping + (-0.5 if self.high_stops else 0.5) * xtol))


def advance_together(searches: Sequence[Search[R]], stops: Callable[[np.ndarray, np.ndarray], np.ndarray],
                     what: tuple[str, str] = ("engine searches", "points")) -> list[R]:
    """Each search's result; ``stops(points, values)`` says, for the searches ``points`` (an
    index array) and the values they ask for, whether each start-up stops (a bool array, or
    the measures as floats). Each round asks it once, for every search still going; within
    :func:`reporting`, each round is told as ``what`` (a description and the unit counted)."""
    report = _REPORT.get()
    found: dict[int, R] = {}
    pending: dict[int, float] = {}
    for k, search in enumerate(searches):
        try:
            pending[k] = next(search)
        except StopIteration as finished:
            found[k] = finished.value
    while pending:
        points = np.fromiter(pending, dtype=np.intp, count=len(pending))
        outcomes = stops(points, np.fromiter((pending[k] for k in pending), dtype=float, count=len(pending)))
        as_sent = bool if outcomes.dtype == np.bool_ else float
        for k, outcome in zip(points.tolist(), outcomes.tolist()):
            try:
                pending[k] = searches[k].send(as_sent(outcome))
            except StopIteration as finished:
                found[k] = finished.value
                del pending[k]
        if report is not None:
            report(len(found), len(searches), what)
    return [found[k] for k in range(len(searches))]

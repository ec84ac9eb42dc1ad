"""Many points' one-dimensional searches advanced together.

A search is a generator that yields the value it wants tried, is sent whether the point's
start-up *stops* there, and returns its result. :func:`advance_together` asks every pending
search's question in one vectorised call a round, so each point's search is the one it would
run alone, whatever else is in the batch (the same inputs give the same result however they
are batched).
"""

from __future__ import annotations

from collections.abc import Callable, Generator, Sequence
from typing import TypeVar

import numpy as np

__all__ = ["Search", "advance_together"]

R = TypeVar("R")
#: a search: yields a value to try, is sent whether the start-up stops there, returns its result
Search = Generator[float, bool, R]


def advance_together(searches: Sequence[Search[R]], stops: Callable[[np.ndarray, np.ndarray], np.ndarray],
                     ) -> list[R]:
    """Each search's result; ``stops(points, values)`` says, for the searches ``points`` (an
    index array) and the values they ask for, whether each start-up stops. Each round asks it
    once, for every search still going."""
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
        for k, outcome in zip(points.tolist(), outcomes.tolist()):
            try:
                pending[k] = searches[k].send(bool(outcome))
            except StopIteration as finished:
                found[k] = finished.value
                del pending[k]
    return [found[k] for k in range(len(searches))]

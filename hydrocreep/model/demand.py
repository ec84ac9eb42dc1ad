"""The load changes of a run: the one check every engine and the spec apply to them.

A load change is ``(time [s], new load flow Q_B [m^3/s], ramp time [s])``: from ``time`` the
demand moves linearly to the new flow over the ramp time (0: a step). A run's changes must be a
schedule: each at its own instant, each ramp over before the next change starts. Two changes at
one instant would leave the demand to the order they were given in, which no engine keeps, and
a ramp that ends after the next change starts would be cut by it: both are refused. A ramp that
ends at the next change up to rounding (0.1 s + 0.2 s is not 0.3 s in binary) ends there.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

from hydrocreep.errors import InputError

__all__ = ["ROUNDING", "LoadChange", "ordered_changes"]

LoadChange = tuple[float, float, float]

#: How far past the next change [relative, of max(1 s, its time)] a ramp's end is taken to be
#: rounding, not an overlap: the times come from decimal text, each to half an ulp.
ROUNDING = 1e-12


def _checked(change: Sequence[float]) -> LoadChange:
    time, flow = float(change[0]), float(change[1])
    over = float(change[2]) if len(change) > 2 else 0.0
    if not (math.isfinite(time) and time >= 0.0 and math.isfinite(flow) and flow >= 0.0):
        raise InputError(f"a load change needs a time >= 0 and a load flow >= 0, not ({time:g} s, {flow:g} m^3/s)")
    if not (math.isfinite(over) and over >= 0.0):
        raise InputError(f"a load ramp needs a ramp time >= 0, not {over:g} s (at {time:g} s)")
    return time, flow, over


def _ending_at(time: float, following: float) -> float:
    """The largest ramp time from ``time`` that ends at ``following`` or before, in floats."""
    over = following - time
    while time + over > following:
        over = math.nextafter(over, 0.0)
    return over


def ordered_changes(changes: Sequence[Sequence[float]]) -> list[LoadChange]:
    """The changes as ``(time, flow, ramp time)`` in time order, checked; raises
    :class:`~hydrocreep.errors.InputError` for two at one instant or a ramp that overlaps the
    next change. A ramp that ends past the next change by rounding alone is shortened to end
    at it (``time + ramp <= next`` holds exactly afterwards).

    Parameters
    ----------
    changes
        ``(time [s], flow [m^3/s], ramp time [s])`` of each change of the load flow, in any order

    Returns
    -------
    changes : list[LoadChange]
        list of LoadChange, the changes in time order
    """
    ordered = sorted((_checked(change) for change in changes), key=lambda change: change[0])
    for k, ((time, flow, over), (following, _, _)) in enumerate(itertools.pairwise(ordered)):
        if following == time:
            raise InputError(f"two load changes at {time:g} s: give one change an instant (the demand after them "
                             "would depend on the order they were written in)")
        if time + over > following:
            if time + over > following + ROUNDING * max(1.0, following):
                raise InputError(f"the ramp from {time:g} s over {over:g} s ends after the next load change starts "
                                 f"({following:g} s): let each ramp end first")
            ordered[k] = (time, flow, _ending_at(time, following))
    return ordered

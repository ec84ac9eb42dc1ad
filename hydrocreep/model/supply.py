"""A supply pressure that changes with time: P_A(t) measured on a rig.

The paper explains its largest gap between theory and rig by the pump's pressure not reaching
its set value at once (Sec. III.C.2, its conclusion 4); every engine otherwise steps P_A to its
set value at t = 0. A :class:`SupplyTrace` holds the measured samples and gives P_A between them
piecewise linearly; its sample times are breakpoints of an integration (:meth:`SupplyTrace.knots`),
as the load's demand schedule gives its knots, so that no step straddles a change of slope.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Iterable
from dataclasses import dataclass

from hydrocreep.errors import InputError

__all__ = ["SupplyTrace"]


@dataclass(frozen=True)
class SupplyTrace:
    """P_A(t) [Pa], piecewise linear between samples ``(times [s], pressures [Pa])``.

    ``times`` start at 0 (the run's first sample is the simulation's t = 0) and increase; there
    are at least two samples. Past the last sample P_A is its last value (a run is not simulated
    beyond it: :mod:`hydrocreep.studies.simulate` refuses a longer duration).
    """

    times: tuple[float, ...]
    pressures: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.times) != len(self.pressures) or len(self.times) < 2:
            raise InputError("a supply trace needs at least two samples, each a time and a supply pressure")
        if self.times[0] != 0.0 or any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise InputError("a supply trace's times must start at 0 and increase")
        if not all(math.isfinite(p) for p in self.pressures):
            raise InputError("a supply trace's pressures must be finite")

    @classmethod
    def of(cls, times: Iterable[float], pressures: Iterable[float]) -> SupplyTrace:
        """From any iterables of times [s] (from 0) and pressures [Pa].

        Parameters
        ----------
        times
            sample times, from 0, [s]
        pressures
            P_A at those times, [Pa]

        Returns
        -------
        trace : SupplyTrace
            SupplyTrace
        """
        return cls(tuple(float(t) for t in times), tuple(float(p) for p in pressures))

    @property
    def end(self) -> float:
        """The last sample's time [s]."""
        return self.times[-1]

    def piece_at(self, t: float) -> int:
        """The piece (from sample k to k + 1) that holds ``t`` [s], the one that starts there at
        a sample; the first before 0, the last from the last sample on.

        Parameters
        ----------
        t
            time, [s]

        Returns
        -------
        piece : int
            index k of the piece's first sample
        """
        return min(max(bisect.bisect_right(self.times, t) - 1, 0), len(self.times) - 2)

    def pressure(self, t: float, piece: int | None = None) -> float:
        """P_A [Pa] at ``t`` [s]: linear between the samples that bound it (held at the last one
        past it); in ``piece``, that piece's line continued past its ends (an integrator's trial
        stage may step a little beyond the knot that ends its solve).

        Parameters
        ----------
        t
            time, [s]
        piece
            the piece whose line is taken; None for the one holding ``t``

        Returns
        -------
        P_A : float
            supply pressure, [Pa]
        """
        if piece is None:
            if t >= self.times[-1]:
                return self.pressures[-1]
            piece = self.piece_at(t)
        t0, t1 = self.times[piece], self.times[piece + 1]
        p0, p1 = self.pressures[piece], self.pressures[piece + 1]
        return p0 + (p1 - p0) * (t - t0) / (t1 - t0)

    def knots(self) -> list[float]:
        """The instants [s] after 0 where P_A's slope changes: every sample after the first.

        Returns
        -------
        knots : list[float]
            sample times after the first, [s]
        """
        return list(self.times[1:])

    def span(self) -> tuple[float, float]:
        """(lowest, highest) P_A of the samples [Pa].

        Returns
        -------
        span : tuple[float, float]
            (lowest, highest) sampled P_A, [Pa]
        """
        return min(self.pressures), max(self.pressures)

"""Sums of decaying exponentials and a polynomial, and their zeros located exactly.

Under a first-order supply, ``P_A(t) = P_set - G exp(-t/tau)`` (docs/derivations.md, section 25),
a phase in which the load pressure is held (a clamp, a cavity, a rest) has a rotor speed, a
void and a restart condition of the form

    f(t) = p_0 + p_1 t + p_2 t^2 + sum_i a_i exp(-r_i t),    r_i > 0 distinct.

Such an ``f`` has finitely many zeros, and they are bracketed without sampling: ``f`` is
monotone between consecutive zeros of ``f'``, which is a sum of the same kind with a polynomial
of lower degree; once the polynomial is gone, ``f = exp(-r_1 t) g`` with ``r_1`` the slowest rate,
and ``g`` has one exponential fewer and the same zeros. The recursion ends at a constant or a
single exponential, which has no zeros; each zero found is located by ``brentq`` between its
brackets (Rolle's theorem: the count of zeros of an exponential polynomial is at most its number of terms less one).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.engines.roots import brentq

__all__ = ["ExponentialSum"]

_XTOL, _RTOL = 1e-15, 4 * np.finfo(float).eps


@dataclass(frozen=True)
class ExponentialSum:
    """``f(t) = sum_k poly[k] t^k + sum_i amplitudes[i] exp(-rates[i] t)`` (rates [1/s] > 0, distinct)."""

    poly: tuple[float, ...]
    amplitudes: tuple[float, ...] = ()
    rates: tuple[float, ...] = ()

    def __call__(self, t: float) -> float:
        """``f(t)``, in plain floats.

        Parameters
        ----------
        t
            time since the phase's start, [s]

        Returns
        -------
        value : float
            f(t), in the sum's unit
        """
        value = 0.0
        for k, c in enumerate(self.poly):
            value += c * t**k if k else c
        for a, r in zip(self.amplitudes, self.rates):
            value += a * math.exp(-r * t)
        return value

    def evaluate(self, t: ArrayLike) -> NDArray[np.float64]:
        """``f`` at many times, as an array.

        Parameters
        ----------
        t
            times since the phase's start, [s]

        Returns
        -------
        values : NDArray[np.float64]
            f(t), in the sum's unit; of the shape of ``t``
        """
        t = np.asarray(t, dtype=float)
        value = np.full_like(t, self.poly[0])
        for k, c in enumerate(self.poly[1:], start=1):
            value = value + c * t**k
        for a, r in zip(self.amplitudes, self.rates):
            value = value + a * np.exp(-r * t)
        return value

    def derivative(self) -> ExponentialSum:
        """``f'``, a sum of the same kind.

        Returns
        -------
        derivative : ExponentialSum
            in the sum's unit per second
        """
        poly = tuple(k * c for k, c in enumerate(self.poly) if k) or (0.0,)
        return ExponentialSum(poly, tuple(-r * a for a, r in zip(self.amplitudes, self.rates)), self.rates)

    def integral(self) -> ExponentialSum:
        """``int_0^t f``, a sum of the same kind (``int_0^t a exp(-r u) du = a/r - (a/r) exp(-r t)``).

        Returns
        -------
        integral : ExponentialSum
            in the sum's unit times seconds
        """
        decays = [(a / r, r) for a, r in zip(self.amplitudes, self.rates)]
        poly = (sum(c for c, _ in decays), *(c / (k + 1) for k, c in enumerate(self.poly)))
        return ExponentialSum(poly, tuple(-c for c, _ in decays), self.rates)

    def affine(self, factor: float, constant: float = 0.0, linear: float = 0.0) -> ExponentialSum:
        """``constant + linear t + factor f(t)``, a sum of the same kind.

        Parameters
        ----------
        factor
            the factor on f, [-] or a unit's ratio
        constant, linear
            the terms added, in the result's unit and per second

        Returns
        -------
        sum : ExponentialSum
            the new sum
        """
        poly = [factor * c for c in self.poly]
        poly[0] = constant + poly[0]
        if linear != 0.0:
            if len(poly) == 1:
                poly.append(0.0)
            poly[1] = linear + poly[1]
        return ExponentialSum(tuple(poly), tuple(factor * a for a in self.amplitudes), self.rates)

    def _trimmed(self) -> ExponentialSum:
        """The same function with zero terms left out."""
        poly = list(self.poly)
        while len(poly) > 1 and poly[-1] == 0.0:
            poly.pop()
        kept = [(a, r) for a, r in zip(self.amplitudes, self.rates) if a != 0.0]
        return ExponentialSum(tuple(poly) or (0.0,), tuple(a for a, _ in kept), tuple(r for _, r in kept))

    def zeros(self, horizon: float) -> list[float]:
        """Every time in (0, horizon] at which ``f`` changes sign (or reaches 0 from a nonzero value).

        Parameters
        ----------
        horizon
            the end of the times searched, finite, [s]

        Returns
        -------
        times : list[float]
            the zeros, ascending, [s]
        """
        f = self._trimmed()
        if not f.amplitudes:
            if len(f.poly) == 1:
                return []
        elif f.poly == (0.0,):
            if len(f.amplitudes) == 1:
                return []
            slowest = min(range(len(f.rates)), key=lambda i: f.rates[i])
            # f = exp(-r_s t) g: the same zeros, one exponential fewer (every other rate shifted by r_s)
            rest = [(a, r - f.rates[slowest]) for i, (a, r) in enumerate(zip(f.amplitudes, f.rates)) if i != slowest]
            return ExponentialSum((f.amplitudes[slowest],), tuple(a for a, _ in rest),
                                  tuple(r for _, r in rest)).zeros(horizon)
        knots = [0.0, *(x for x in f.derivative().zeros(horizon) if x < horizon), horizon]
        return f._between(knots)

    def _between(self, knots: list[float]) -> list[float]:
        """The sign changes of ``f`` between consecutive ``knots`` (``f`` monotone between them)."""
        values = [self(x) for x in knots]
        found = []
        for left, right, f_left, f_right in zip(knots[:-1], knots[1:], values[:-1], values[1:]):
            if f_right == 0.0 and f_left != 0.0:
                found.append(right)
            elif f_left * f_right < 0.0:
                found.append(float(brentq(self, left, right, xtol=_XTOL, rtol=_RTOL, maxiter=200)))
        return found

    def first_fall(self, horizon: float) -> float:
        """The first time in (0, horizon] at which ``f`` goes from above 0 to 0 or below, between
        the brackets of :meth:`zeros` (a rise through 0, as from a start rounded below 0, is
        passed over); inf if none.

        Parameters
        ----------
        horizon
            the end of the times searched, finite, [s]

        Returns
        -------
        time : float
            the time, [s]; inf where ``f`` does not fall through 0 by then
        """
        for x in self.zeros(horizon):
            if self.derivative()(x) <= 0.0:
                return x
        return math.inf

    def settled_after(self) -> float:
        """A time after which ``f`` keeps the sign of its polynomial's leading term for certain,
        [s]: where that term outweighs every other one bounded by its value at t = 0 (inf for
        a polynomial of 0).

        Returns
        -------
        time : float
            the time, [s]
        """
        f = self._trimmed()
        degree = len(f.poly) - 1
        lead = abs(f.poly[-1])
        if lead == 0.0:
            return math.inf
        others = sum(abs(c) for c in f.poly[:-1]) + sum(abs(a) for a in f.amplitudes)
        if degree == 0:
            share = 2 * len(f.amplitudes)   # each exponential below half its share of the constant
            return max((math.log(share * abs(a) / lead) / r for a, r in zip(f.amplitudes, f.rates)
                        if share * abs(a) > lead), default=0.0)
        # for t >= 1: |p_k t^k| <= |p_k| t^(degree - 1) and |a exp(-r t)| <= |a| t^(degree - 1)
        return max(1.0, others / lead)

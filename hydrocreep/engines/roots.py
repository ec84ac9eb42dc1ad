"""Brent's method for a bracketed root, as scipy.optimize.brentq computes it.

Written out here for one measured reason: ``import scipy.optimize`` costs 0.25 s (it loads
scipy.linalg, scipy.fft and scipy.special), half of the start-up of ``hydrocreep simulate``,
which needs nothing else from it. The iteration is the one of scipy's ``brentq.c`` step for
step (inverse quadratic interpolation or secant, bisection where they would not shrink the
bracket enough), so it returns the same roots; ``tests/test_roots.py`` compares the two.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator

from hydrocreep.errors import LimitError

__all__ = ["brent_search", "brent_steps", "brentq"]


def brentq(f: Callable[[float], float], a: float, b: float, xtol: float = 2e-12, rtol: float = 8.881784197001252e-16,
           maxiter: int = 100) -> float:
    """A root of ``f`` in ``[a, b]``, where ``f(a)`` and ``f(b)`` differ in sign, to within
    ``xtol + rtol |x|``. Raises ValueError without a sign change and
    :class:`~hydrocreep.errors.LimitError` after ``maxiter`` steps."""
    x_pre, x_cur = float(a), float(b)
    f_pre, f_cur = f(x_pre), f(x_cur)
    if f_pre == 0.0:
        return x_pre
    if f_cur == 0.0:
        return x_cur
    if math.copysign(1.0, f_pre) == math.copysign(1.0, f_cur):
        raise ValueError("f(a) and f(b) must have different signs")
    return brent_steps(f, x_pre, x_cur, f_pre, f_cur, 0.0, 0.0, 0.0, 0.0, xtol, rtol, maxiter)


def brent_steps(f: Callable[[float], float], x_pre: float, x_cur: float, f_pre: float, f_cur: float, x_blk: float,
                f_blk: float, s_pre: float, s_cur: float, xtol: float, rtol: float, maxiter: int) -> float:
    """The iteration of :func:`brentq` from its state (the last two iterates and their values,
    the point bracketing the root with them and its value, the last two steps), for at most
    ``maxiter`` steps: the array version (:func:`hydrocreep.engines.exact_batch.brentq_arrays`)
    hands an element over here when few are left, where plain floats are faster."""
    search = brent_search(x_pre, x_cur, f_pre, f_cur, x_blk, f_blk, s_pre, s_cur, xtol, rtol, maxiter)
    try:
        x = next(search)
        while True:
            x = search.send(f(x))
    except StopIteration as finished:
        root: float = finished.value
        return root


def brent_search(x_pre: float, x_cur: float, f_pre: float, f_cur: float, x_blk: float, f_blk: float, s_pre: float,
                 s_cur: float, xtol: float, rtol: float, maxiter: int) -> Generator[float, float, float]:
    """:func:`brent_steps` as a generator: it yields each x at which it wants ``f``, is sent
    ``f(x)``, and returns the root; so that many searches can ask their values in one batch
    (:mod:`hydrocreep.engines.searches`)."""
    for _ in range(maxiter):
        if f_pre != 0.0 and f_cur != 0.0 and math.copysign(1.0, f_pre) != math.copysign(1.0, f_cur):
            x_blk, f_blk = x_pre, f_pre
            s_pre = s_cur = x_cur - x_pre
        if abs(f_blk) < abs(f_cur):
            x_pre, x_cur, x_blk = x_cur, x_blk, x_cur
            f_pre, f_cur, f_blk = f_cur, f_blk, f_cur
        delta = (xtol + rtol * abs(x_cur)) / 2.0
        s_bis = (x_blk - x_cur) / 2.0
        if f_cur == 0.0 or abs(s_bis) < delta:
            return x_cur
        if abs(s_pre) > delta and abs(f_cur) < abs(f_pre):
            if x_pre == x_blk:  # interpolate
                s_try = -f_cur * (x_cur - x_pre) / (f_cur - f_pre)
            else:  # extrapolate
                d_pre = (f_pre - f_cur) / (x_pre - x_cur)
                d_blk = (f_blk - f_cur) / (x_blk - x_cur)
                s_try = -f_cur * (f_blk * d_blk - f_pre * d_pre) / (d_blk * d_pre * (f_blk - f_pre))
            if 2.0 * abs(s_try) < min(abs(s_pre), 3.0 * abs(s_bis) - delta):
                s_pre, s_cur = s_cur, s_try  # a good short step
            else:
                s_pre = s_cur = s_bis
        else:
            s_pre = s_cur = s_bis
        x_pre, f_pre = x_cur, f_cur
        x_cur += s_cur if abs(s_cur) > delta else (delta if s_bis > 0 else -delta)
        f_cur = yield x_cur
    raise LimitError(f"the root finder did not converge in {maxiter} steps")

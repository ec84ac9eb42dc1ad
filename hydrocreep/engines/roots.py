"""Brent's method for a bracketed root, as scipy.optimize.brentq computes it.

Written out here for one measured reason: ``import scipy.optimize`` costs 0.25 s (it loads
scipy.linalg, scipy.fft and scipy.special), half of the start-up of ``hydrocreep simulate``,
which needs nothing else from it. The iteration is the one of scipy's ``brentq.c`` step for
step (inverse quadratic interpolation or secant, bisection where they would not shrink the
bracket enough), so it returns the same roots; ``tests/test_roots.py`` compares the two.
:func:`brent_arrays` runs the same iteration on arrays, each element on its own, for the
exact engine's events and the advice's crossings (many roots a call, numpy's cost a call).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import LimitError

__all__ = ["brent_arrays", "brent_search", "brent_steps", "brentq", "brentq_bracket_arrays"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def brentq(f: Callable[[float], float], a: float, b: float, xtol: float = 2e-12, rtol: float = 8.881784197001252e-16,
           maxiter: int = 100) -> float:
    """A root of ``f`` in ``[a, b]``, where ``f(a)`` and ``f(b)`` differ in sign, to within
    ``xtol + rtol |x|``. Raises ValueError without a sign change and
    :class:`~hydrocreep.errors.LimitError` after ``maxiter`` steps.

    Parameters
    ----------
    f
        the function, of one float
    a, b
        the bracket's ends, in x's unit
    xtol
        absolute tolerance, in x's unit
    rtol
        relative tolerance, [-]
    maxiter
        most steps, [-]

    Returns
    -------
    x : float
        the root, in x's unit
    """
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
    hands an element over here when few are left, where plain floats are faster.

    Parameters
    ----------
    f
        the function, of one float
    x_pre, x_cur
        the last two iterates, in x's unit
    f_pre, f_cur
        f there
    x_blk, f_blk
        the point bracketing the root with ``x_cur``, and f there
    s_pre, s_cur
        the last two steps, in x's unit
    xtol
        absolute tolerance, in x's unit
    rtol
        relative tolerance, [-]
    maxiter
        most steps, [-]

    Returns
    -------
    x : float
        the root, in x's unit
    """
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
    (:mod:`hydrocreep.engines.searches`).

    Parameters
    ----------
    x_pre, x_cur
        the last two iterates, in x's unit
    f_pre, f_cur
        f there
    x_blk, f_blk
        the point bracketing the root with ``x_cur``, and f there
    s_pre, s_cur
        the last two steps, in x's unit
    xtol
        absolute tolerance, in x's unit
    rtol
        relative tolerance, [-]
    maxiter
        most steps, [-]

    Yields
    ------
    x : float
        where it wants ``f``, in x's unit

    Receives
    --------
    f
        ``f(x)``

    Returns
    -------
    x : Generator[float, float, float]
        the root, in x's unit
    """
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


def brentq_bracket_arrays(f: Callable[[IntArray, FloatArray], FloatArray], a: FloatArray, b: FloatArray,
                          xtol: float, rtol: float, maxiter: int = 200, *,
                          f_ends: tuple[FloatArray, FloatArray] | None = None) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`brentq` on arrays (:func:`brent_arrays`) that keeps each element's last bracket: ``(root, f(root), other)``,
    ``other`` the end of the bracket Brent's method leaves beside ``root`` (``f`` of the other
    sign there, or ``other = root`` where ``f(root) = 0``), within ``xtol + rtol |root|`` of it;
    every element on the arrays to the end (for an ``f`` whose every call, not its elements,
    is the cost: an assessment of the closed form).

    Parameters
    ----------
    f
        ``f(rows, x)``, the functions of the elements ``rows`` at ``x``
    a, b
        the brackets' ends, in x's unit, shape (n,)
    xtol
        absolute tolerance, in x's unit
    rtol
        relative tolerance, [-]
    maxiter
        most steps, [-]
    f_ends
        ``(f(a), f(b))`` where the caller has them already (they are then not evaluated again)

    Returns
    -------
    root : FloatArray
        the roots, in x's unit, shape (n,)
    f_root : FloatArray
        f there, shape (n,)
    other : FloatArray
        the other end of each last bracket, in x's unit, shape (n,)
    """
    return brent_arrays(f, a, b, xtol, rtol, maxiter, 0, f_ends=f_ends)


def brent_arrays(f: Callable[[IntArray, FloatArray], FloatArray], a: FloatArray, b: FloatArray, xtol: float,
                  rtol: float, maxiter: int, tail: int, *,
                  f_ends: tuple[FloatArray, FloatArray] | None = None) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`brentq_bracket_arrays`; at ``tail`` open elements and below each goes on in plain
    floats (:func:`brent_steps`: its root only, ``f(root)`` and the other end then NaN).

    The iteration of :func:`brentq`, each element on its own (an element that has converged
    leaves the arrays), every open element advanced at once, ``f(rows, x)`` the functions of
    the elements ``rows`` at ``x``. Raises :class:`~hydrocreep.errors.LimitError` after
    ``maxiter`` steps.

    Parameters
    ----------
    f
        ``f(rows, x)``, the functions of the elements ``rows`` at ``x``
    a, b
        the brackets' ends, in x's unit, shape (n,)
    xtol
        absolute tolerance, in x's unit
    rtol
        relative tolerance, [-]
    maxiter
        most steps, [-]
    tail
        the number of open elements at which the rest go on in plain floats, [-]
    f_ends
        ``(f(a), f(b))`` where the caller has them already (they are then not evaluated again)

    Returns
    -------
    root : FloatArray
        the roots, in x's unit, shape (n,)
    f_root : FloatArray
        f there (NaN for the elements finished in plain floats), shape (n,)
    other : FloatArray
        the other end of each last bracket (NaN likewise), in x's unit, shape (n,)
    """
    x_pre, x_cur = np.array(a, dtype=float), np.array(b, dtype=float)
    every = np.arange(x_pre.size)
    f_pre, f_cur = (f(every, x_pre), f(every, x_cur)) if f_ends is None else (np.array(f_ends[0], dtype=float),
                                                                              np.array(f_ends[1], dtype=float))
    root = np.where(f_pre == 0.0, x_pre, x_cur)
    at_root, other = np.where(f_pre == 0.0, f_pre, f_cur), root.copy()
    (open_,) = np.nonzero((f_pre != 0.0) & (f_cur != 0.0))
    xp, xc, fp, fc = x_pre[open_], x_cur[open_], f_pre[open_], f_cur[open_]
    xb, fb, sp, sc = (np.zeros(open_.size) for _ in range(4))
    for step in range(maxiter):
        if open_.size <= tail:   # the last few elements: the same steps in plain floats
            at_root[open_], other[open_] = np.nan, np.nan
            for i, k in enumerate(open_.tolist()):
                def one(x: float, k: int = k) -> float:
                    return float(f(np.array([k]), np.array([x]))[0])

                root[k] = brent_steps(one, float(xp[i]), float(xc[i]), float(fp[i]), float(fc[i]), float(xb[i]),
                                      float(fb[i]), float(sp[i]), float(sc[i]), xtol, rtol, maxiter - step)
            return root, at_root, other
        flip = (fp != 0.0) & (fc != 0.0) & (np.signbit(fp) != np.signbit(fc))
        if flip.any():
            xb, fb = np.where(flip, xp, xb), np.where(flip, fp, fb)
            sp, sc = np.where(flip, xc - xp, sp), np.where(flip, xc - xp, sc)
        swap = np.abs(fb) < np.abs(fc)
        if swap.any():
            xp, xc, xb = np.where(swap, xc, xp), np.where(swap, xb, xc), np.where(swap, xc, xb)
            fp, fc, fb = np.where(swap, fc, fp), np.where(swap, fb, fc), np.where(swap, fc, fb)
        delta = (xtol + rtol * np.abs(xc)) / 2.0
        s_bis = (xb - xc) / 2.0
        done = (fc == 0.0) | (np.abs(s_bis) < delta)
        if done.any():
            root[open_[done]], at_root[open_[done]] = xc[done], fc[done]
            other[open_[done]] = np.where(fc[done] == 0.0, xc[done], xb[done])
            keep = ~done
            open_ = open_[keep]
            xp, xc, fp, fc, xb, fb, sp, sc, delta, s_bis = (v[keep] for v in (xp, xc, fp, fc, xb, fb, sp, sc, delta, s_bis))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            secant = -fc * (xc - xp) / (fc - fp)
            d_pre, d_blk = (fp - fc) / (xp - xc), (fb - fc) / (xb - xc)
            inverse = -fc * (fb * d_blk - fp * d_pre) / (d_blk * d_pre * (fb - fp))
        s_try = np.where(xp == xb, secant, inverse)
        short = ((np.abs(sp) > delta) & (np.abs(fc) < np.abs(fp))
                 & (2.0 * np.abs(s_try) < np.minimum(np.abs(sp), 3.0 * np.abs(s_bis) - delta)))
        sp, sc = np.where(short, sc, s_bis), np.where(short, s_try, s_bis)
        xp, fp = xc, fc
        xc = xc + np.where(np.abs(sc) > delta, sc, np.where(s_bis > 0, delta, -delta))
        fc = f(open_, xc)
    raise LimitError(f"the root finder did not converge in {maxiter} steps")

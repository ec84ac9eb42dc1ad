"""Brent's bounded method for a maximum, as scipy.optimize.fminbound computes it, on arrays.

Written out for two measured reasons: scipy's takes one scalar function at a time, where the
advice searches thousands of (point, parameter) cells at once (on a smooth maximum some 10
steps of one vectorised call each, where the golden section took 38); and ``import
scipy.optimize`` costs 0.35-0.46 s of CPU (scipy.linalg, scipy.special and unittest with it),
as much as the whole running-smoothness rating of a nameplate, which needs nothing else from
it. The iteration is fminbound's step for step (parabolic steps where they are acceptable,
golden section where not); ``tests/test_extrema.py`` compares the two.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

__all__ = ["bounded_maximum", "bounded_scalar_maximum"]

FloatArray = NDArray[np.float64]


def bounded_maximum(f: Callable[[FloatArray, NDArray[np.bool_]], FloatArray], low: FloatArray, high: FloatArray,
                     wanted: NDArray[np.bool_], width: float, steps: int) -> tuple[FloatArray, FloatArray]:
    """``(x, f(x))``: each ``wanted`` element's largest ``f`` on ``[low, high]`` to about
    ``width`` in x, by Brent's bounded method: the iteration of scipy.optimize.fminbound
    (``minimize_scalar(method="bounded")``, parabolic steps where they are acceptable, golden
    section where not) on ``-f``, every element on its own and every open element advanced in one
    call ``f(x, where)`` a step (``where`` the elements whose value is wanted), at most ``steps``
    steps. x is shifted to each bracket's middle, so that fminbound's relative part of the
    tolerance (``sqrt(eps) |x|``) is that of the bracket, not of x's size.

    Parameters
    ----------
    f
        ``f(x, where)``, the elements' function values at ``x``, in f's unit
    low, high
        each element's bracket, in x's unit
    wanted
        the elements to search
    width
        the width in x to which each maximum is located, in x's unit
    steps
        the most steps

    Returns
    -------
    x : FloatArray
        each element's place of its maximum, in x's unit
    f_x : FloatArray
        the maximum, in f's unit
    """
    centre = 0.5 * (low + high)
    a, b = low - centre, high - centre

    def g(x: FloatArray, where: NDArray[np.bool_]) -> FloatArray:
        return -f(x + centre, where)

    golden, sqrt_eps = 0.5 * (3.0 - math.sqrt(5.0)), math.sqrt(2.2e-16)
    far = near = x_f = a + golden * (b - a)   # fminbound's fulc, nfc, xf
    rat, e = np.zeros_like(a), np.zeros_like(a)
    f_x = g(x_f, wanted)
    f_far = f_near = f_x
    for _ in range(steps):
        middle = 0.5 * (a + b)
        tol1 = sqrt_eps * np.abs(x_f) + width / 3.0
        tol2 = 2.0 * tol1
        active = wanted & (np.abs(x_f - middle) > tol2 - 0.5 * (b - a))
        if not active.any():
            break
        with np.errstate(all="ignore"):
            r = (x_f - near) * (f_x - f_far)
            q = (x_f - far) * (f_x - f_near)
            p = (x_f - far) * q - (x_f - near) * r
            q = 2.0 * (q - r)
            p, q = np.where(q > 0.0, -p, p), np.abs(q)
            parabolic = ((np.abs(e) > tol1) & (np.abs(p) < np.abs(0.5 * q * e)) & (p > q * (a - x_f))
                         & (p < q * (b - x_f)))
            step = np.where(parabolic, p / q, 0.0)
        towards_middle = np.sign(middle - x_f) + ((middle - x_f) == 0)
        at_end = ((x_f + step - a) < tol2) | ((b - x_f - step) < tol2)
        step = np.where(parabolic & at_end, tol1 * towards_middle, step)
        e_golden = np.where(x_f >= middle, a - x_f, b - x_f)
        e, rat = np.where(parabolic, rat, e_golden), np.where(parabolic, step, golden * e_golden)
        x = x_f + (np.sign(rat) + (rat == 0)) * np.maximum(np.abs(rat), tol1)
        f_u = g(x, active)
        lower = f_u <= f_x
        a_new = np.where(lower, np.where(x >= x_f, x_f, a), np.where(x < x_f, x, a))
        b_new = np.where(lower, np.where(x >= x_f, b, x_f), np.where(x < x_f, b, x))
        second = ~lower & ((f_u <= f_near) | (near == x_f))
        third = ~lower & ~second & ((f_u <= f_far) | (far == x_f) | (far == near))
        updates = (np.where(lower | second, near, np.where(third, x, far)),
                   np.where(lower | second, f_near, np.where(third, f_u, f_far)),
                   np.where(lower, x_f, np.where(second, x, near)), np.where(lower, f_x, np.where(second, f_u, f_near)),
                   np.where(lower, x, x_f), np.where(lower, f_u, f_x), a_new, b_new)
        far, f_far, near, f_near, x_f, f_x, a, b = (np.where(active, new, old) for new, old in
                                                    zip(updates, (far, f_far, near, f_near, x_f, f_x, a, b)))
    return x_f + centre, -f_x


def bounded_scalar_maximum(f: Callable[[float], float], low: float, high: float, width: float,
                           steps: int = 500) -> tuple[float, float]:
    """:func:`bounded_maximum` of one scalar function: ``(x, f(x))`` with ``f`` largest on
    ``[low, high]`` to about ``width`` in x (``minimize_scalar(method="bounded")`` of ``-f`` with
    ``xatol=width``, its variable shifted to the interval's middle).

    Parameters
    ----------
    f
        the function, of one float, in f's unit
    low, high
        the interval, in x's unit
    width
        the width in x to which the maximum is located, in x's unit
    steps
        the most steps (fminbound's 500 by default)

    Returns
    -------
    x : float
        the place of the maximum, in x's unit
    f_x : float
        the maximum, in f's unit
    """
    def on_arrays(x: FloatArray, where: NDArray[np.bool_]) -> FloatArray:
        return np.array([f(float(x[0])) if where[0] else math.nan])

    x, value = bounded_maximum(on_arrays, np.array([float(low)]), np.array([float(high)]), np.array([True]), width, steps)
    return float(x[0]), float(value[0])

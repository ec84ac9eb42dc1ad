"""Brent's bounded method for a maximum on arrays (hydrocreep.engines.extrema), against
scipy.optimize.minimize_scalar (method "bounded", fminbound's iteration), the reference."""

from __future__ import annotations

import numpy as np


def test_the_bounded_maximum_is_scipy_s() -> None:
    """The Brent bounded search on arrays against scipy.optimize.minimize_scalar (bounded,
    the same fminbound iteration) element by element: 300 smooth one-peak functions, some peaking
    outside their interval: the same iteration, so the same place to the bit (scipy's on the
    variable shifted to the interval's middle, as the array version takes it) and the same maximum."""
    from scipy.optimize import minimize_scalar

    from hydrocreep.engines.extrema import bounded_maximum

    rng = np.random.default_rng(8)
    peak, curvature, skew = rng.uniform(-1.0, 1.0, 300), rng.uniform(0.5, 20.0, 300), rng.uniform(-2.0, 2.0, 300)
    low, high = rng.uniform(-1.5, -0.3, 300), rng.uniform(0.3, 1.5, 300)

    def f(x: np.ndarray, rows: np.ndarray) -> np.ndarray:
        return -curvature[rows] * (x - peak[rows]) ** 2 + skew[rows] * (x - peak[rows]) ** 3 * 0.1

    def on_arrays(x: np.ndarray, where: np.ndarray) -> np.ndarray:
        return np.where(where, f(x, np.arange(300)), np.nan)

    x, value = bounded_maximum(on_arrays, low, high, np.ones(300, dtype=bool), 1e-8, 80)
    for k in range(300):
        centre = 0.5 * (low[k] + high[k])
        found = minimize_scalar(lambda y, k=k, centre=centre: -float(f(np.array([y + centre]), np.array([k]))[0]),
                                bounds=(low[k] - centre, high[k] - centre), method="bounded",
                                options={"xatol": 1e-8})
        assert x[k] == found.x + centre
        assert value[k] == -found.fun


def test_the_scalar_maximum_is_scipy_s() -> None:
    """bounded_scalar_maximum (the nameplate's refinements) against minimize_scalar on the same
    shifted variable: 50 one-peak functions on intervals of a few units about 300 (temperatures
    in kelvin), located to 0.01: the same place and maximum to the bit."""
    from scipy.optimize import minimize_scalar

    from hydrocreep.engines.extrema import bounded_scalar_maximum

    rng = np.random.default_rng(5)
    for peak, low, high in zip(rng.uniform(290.0, 310.0, 50), rng.uniform(285.0, 299.0, 50), rng.uniform(301.0, 315.0, 50)):
        def f(x: float, peak: float = peak) -> float:
            return float(-((x - peak) ** 2) + 0.01 * (x - peak) ** 3)

        centre = 0.5 * (low + high)
        found = minimize_scalar(lambda y, centre=centre: -f(y + centre), bounds=(low - centre, high - centre),
                                method="bounded", options={"xatol": 0.01})
        assert bounded_scalar_maximum(f, low, high, 0.01) == (found.x + centre, -found.fun)

"""The bracketed root finder gives scipy.optimize.brentq's roots, bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq as scipy_brentq

from hydrocreep.engines.roots import brentq
from hydrocreep.errors import LimitError

FUNCTIONS = [
    (lambda x: x * x - 2.0, 0.0, 2.0),
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(-x) * math.sin(40 * x) + 0.1, 0.0, 0.1),
    (lambda x: (x - 1e-9) ** 3, -1.0, 1.0),
    (lambda x: math.tanh(50 * (x - 0.3)), -1.0, 2.0),
    (lambda x: x, -1.0, 3.0),
]


@pytest.mark.parametrize("function, low, high", FUNCTIONS)
@pytest.mark.parametrize("xtol, rtol", [(2e-12, 8.881784197001252e-16), (1e-15, 4 * np.finfo(float).eps), (1e-14, 1e-12)])
def test_same_roots_as_scipy(function, low: float, high: float, xtol: float, rtol: float) -> None:
    ours = brentq(function, low, high, xtol=xtol, rtol=rtol, maxiter=200)
    theirs = scipy_brentq(function, low, high, xtol=xtol, rtol=rtol, maxiter=200)
    assert ours == theirs


def test_no_sign_change_and_no_convergence() -> None:
    with pytest.raises(ValueError):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(LimitError):
        brentq(math.tan, 1.0, 2.0, xtol=0.0, rtol=0.0, maxiter=3)


def test_the_ends_given_are_not_evaluated_again() -> None:
    """brentq_bracket_arrays with ``f_ends`` (f at the brackets' ends, known to the caller) takes
    the same steps as without it, to the bit, with f called on the ends never: the roots of
    x^3 - c on [0.5, 3] are scipy's cube roots, to its 1e-12 relative."""
    from hydrocreep.engines.roots import brentq_bracket_arrays

    c = np.linspace(0.2, 20.0, 7)
    low, high = np.full(c.size, 0.5), np.full(c.size, 3.0)
    evaluated: list[np.ndarray] = []

    def f(rows: np.ndarray, x: np.ndarray) -> np.ndarray:
        evaluated.append(x.copy())
        return x**3 - c[rows]

    alone = brentq_bracket_arrays(f, low, high, 0.0, 1e-12)
    calls = len(evaluated)
    evaluated.clear()
    given = brentq_bracket_arrays(f, low, high, 0.0, 1e-12, f_ends=(low**3 - c, high**3 - c))
    assert len(evaluated) == calls - 2
    assert not any(np.isin(x, [0.5, 3.0]).any() for x in evaluated)
    for ours, theirs in zip(alone, given):
        np.testing.assert_array_equal(ours, theirs)
    for k, root in enumerate(given[0]):
        assert root == pytest.approx(scipy_brentq(lambda x, k=k: x**3 - c[k], 0.5, 3.0, xtol=1e-300, rtol=1e-12), rel=1e-12)

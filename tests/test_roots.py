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

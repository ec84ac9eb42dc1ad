"""The boundary searches (hydrocreep.engines.searches): interpolating a signed measure (Brent's
method, docs/derivations.md section 23) against bisecting a yes/no, on measures whose boundary is
known exactly, so that every assertion is against a hand-derived value.

A search's guarantee is the same either way: the value returned is a probe on the stable side,
within the stated width of the boundary. What interpolation changes is the number of probes (each
one batched start-up on the engine), counted here, never timed.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from hydrocreep.engines.creep_boundary import FLOW_RTOL, flow_search
from hydrocreep.engines.fidelity import MARGIN_RTOL, margin_search
from hydrocreep.engines.load_changes import ENGINE_TOLERANCE, floor_search
from hydrocreep.engines.searches import Search, advance_together


def run(search: Search[object], outcome: Callable[[float], bool | float]) -> tuple[object, list[float]]:
    """The search's result and the values it tried, each answered by ``outcome``."""
    tried: list[float] = []

    def answer(_: np.ndarray, values: np.ndarray) -> np.ndarray:
        tried.extend(values.tolist())
        answers = [outcome(v) for v in values.tolist()]
        return np.array(answers, dtype=bool if isinstance(answers[0], bool) else float)

    return advance_together([search], answer)[0], tried


@pytest.mark.parametrize("boundary", [0.013, 0.3, 0.97, 4.2])
def test_a_smooth_measure_is_located_in_a_few_probes(boundary: float) -> None:
    """Lowest stable flow, stable above the boundary: measure (Q - b)(1 + Q); the result is in
    [b, b (1 + FLOW_RTOL)], and it takes at least 8 probes fewer than bisection on the stop (the
    bracketing is the same; bisection halves a bracket of 5 % or more down to 1e-5, 12+ steps)."""
    found, tried = run(flow_search(0.3, 1.0), lambda q: (q - boundary) * (1.0 + q))
    bisected, bisection = run(flow_search(0.3, 1.0), lambda q: q < boundary)
    for value in (found, bisected):
        assert isinstance(value, float) and boundary <= value <= boundary * (1.0 + FLOW_RTOL)
    assert len(tried) + 8 <= len(bisection)


def test_a_measure_of_exactly_zero_ends_the_search_next_to_it() -> None:
    """A linear measure (the step-down's first trough is linear in the stepped flow): the secant
    lands on the boundary, where the measure is exactly 0 (a stop); one probe half the width
    above it is stable, and the search ends there: three probes in all."""
    flow, boundary = 0.8, 0.25
    found, tried = run(floor_search(flow, 0.55 * 0.8 / 0.55), lambda q: (q - boundary) * (0.8 / 0.55))
    assert tried[:2] == [0.0, pytest.approx(boundary, rel=1e-15)]
    assert isinstance(found, float) and boundary < found <= boundary + ENGINE_TOLERANCE * flow
    assert len(tried) == 3


def test_a_measure_with_a_jump_still_ends_within_the_width() -> None:
    """A measure that jumps at the boundary (a kink or a step costs probes, never the bracket):
    +1 above, -1e-3 below; the result is the bisection's guarantee."""
    boundary = 0.4123
    found, _ = run(flow_search(0.3, 1.0), lambda q: 1.0 if q >= boundary else -1e-3)
    assert isinstance(found, float) and boundary <= found <= boundary * (1.0 + FLOW_RTOL)


def test_yes_or_no_outcomes_are_bisected_as_before() -> None:
    """Sent bools, the floor search is a plain bisection of (0, flow) to the width: the same
    result as the bisection written out here."""
    flow, boundary = 1.0, 0.3141
    found, _ = run(floor_search(flow, 1.0), lambda q: q < boundary)
    low, high = 0.0, flow
    while high - low > ENGINE_TOLERANCE * flow:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if middle < boundary else (low, middle)
    assert found == high


@pytest.mark.parametrize("boundary", [0.37, 0.999, 1.05, 3.3])
def test_the_margin_is_interpolated_in_ln_k_on_the_stable_side(boundary: float) -> None:
    """k*: stable below the boundary c, measure ln(c/k) (smooth in ln k); k* in [c/(1+rtol), c],
    tried first at 1 and then, where k = 1 is stable, at the gate (the verdict and the gate's
    decision single probes)."""
    found, tried = run(margin_search(50.0, gate=1.1), lambda k: math.log(boundary / k))
    margin, limited_by = found  # type: ignore[misc]
    assert limited_by == "creep" and boundary / (1.0 + MARGIN_RTOL) <= margin <= boundary
    assert tried[0] == 1.0 and (tried[1] == 1.1) == (boundary > 1.0)
    assert len(tried) <= 9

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
from hydrocreep.engines.searches import Probes, Search, advance_together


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


def test_stages_run_together_share_their_rounds() -> None:
    """Three computations, each a stage of searches with known boundaries (a margin, a lowest
    stable flow, a step-down floor, each on a measure linear in its value), run together: each
    result is the one it has alone, and the answer is asked once a round for all of them, as
    many times as the longest stage alone takes (not the sum)."""
    from hydrocreep.engines.searches import Stage, run_alone, run_staged

    def staged(make: Callable[[float], Search[object]], boundaries: list[float], sign: float) -> object:
        searches = [make(b) for b in boundaries]
        found = yield Stage(searches, lambda points, values: (np.asarray(boundaries)[points], values, sign))
        return found

    def answer(asked: list[tuple[np.ndarray, np.ndarray, float]]) -> list[np.ndarray]:
        calls.append(len(asked))
        return [sign * (values - boundary) for boundary, values, sign in asked]

    kinds = [(lambda b: margin_search(10.0), [0.5, 2.0, 7.0], -1.0),
             (lambda b: flow_search(0.3, 1.0), [0.013, 0.97], 1.0),
             (lambda b: floor_search(0.8, 1.0), [0.25, 0.5, 0.79], 1.0)]
    calls: list[int] = []
    alone, rounds = [], []
    for make, boundaries, sign in kinds:
        calls.clear()
        alone.append(run_alone(staged(make, boundaries, sign), answer))
        rounds.append(len(calls))
    calls.clear()
    together = run_staged([staged(make, boundaries, sign) for make, boundaries, sign in kinds], answer)
    assert together == alone
    assert len(calls) == max(rounds) < sum(rounds)
    assert calls[0] == 3   # a round where all three still search is one answer for all of them


def test_a_judgement_runs_its_engine_searches_in_shared_rounds() -> None:
    """The prototype at nonlinear fidelity: its margins, lowest stable flows and step-down floors
    each need their own rounds alone; judged, they take as many engine runs as the longest of
    them, with the same results (bit for bit)."""
    from conftest import CONFIGS
    from hydrocreep.engines import exact_batch
    from hydrocreep.gate.judge import judge_specs
    from hydrocreep.specfile.loader import load_spec

    runs: list[int] = []
    original = exact_batch.lowest_speeds_within

    def counted(systems: exact_batch.SlideSystems, *rest: np.ndarray) -> np.ndarray:
        runs.append(len(systems))
        return original(systems, *rest)

    item = load_spec(str(CONFIGS / "prototype.yaml"))
    mp = pytest.MonkeyPatch()
    with mp.context() as patched:
        patched.setattr(exact_batch, "lowest_speeds_within", counted)
        judged = judge_specs([item], fidelity="nonlinear", advise=None)[0]
    shared = len(runs)
    from hydrocreep.engines.creep_boundary import with_engine_boundary
    from hydrocreep.engines.fidelity import nonlinear_judgements
    from hydrocreep.engines.load_changes import gating_floors
    from hydrocreep.gate.judge import _stack
    from hydrocreep.model.assessment import assess_points

    transformer, fluid, conditions, _ = _stack([item])
    assessment = assess_points(transformer, fluid, conditions)
    cavitation = ["cavity"] * 2
    separate = []
    with mp.context() as patched:
        patched.setattr(exact_batch, "lowest_speeds_within", counted)
        for call in (lambda: nonlinear_judgements(transformer, fluid, conditions, list(assessment.verdicts()),
                                                  cavitation, gates=[1.1, 1.1]),
                     lambda: with_engine_boundary(assessment, transformer, fluid, conditions, cavitation,
                                                  np.arange(2)),
                     lambda: gating_floors(assessment, transformer, fluid, conditions, np.array(cavitation, dtype=object),
                                           np.ones(2, dtype=bool), True)):
            runs.clear()
            found = call()
            separate.append((len(runs), found))
    margins, boundary, floors = (found for _, found in separate)
    assert shared == max(count for count, _ in separate) < sum(count for count, _ in separate)
    assert judged.margins["nonlinear"].tolist() == [j.margin for j in margins]
    assert judged.lowest_stable_flows["nonlinear"].tolist() == np.asarray(boundary.lowest_stable_flow).tolist()
    assert judged.step_down.flow.tolist() == floors[0].flow.tolist()


def rounds_of(search: Probes[object], outcome: Callable[[float], bool | float]) -> tuple[object, int]:
    """The search's result and the rounds it took (calls of the answer), each value answered by ``outcome``."""
    calls: list[int] = []

    def answer(_: np.ndarray, values: np.ndarray) -> np.ndarray:
        calls.append(values.size)
        answers = [outcome(v) for v in values.tolist()]
        return np.array(answers, dtype=bool if isinstance(answers[0], bool) else float)

    return advance_together([search], answer)[0], len(calls)


@pytest.mark.parametrize("boundary", [0.37, 0.999, 1.05, 3.3])
def test_two_values_a_round_locate_a_margin_in_four_rounds(boundary: float) -> None:
    """k* on a measure smooth in ln k, ln(c/k), the anchors k = 1 and the gate in one round: the
    crossing extrapolated from them is tried as a pair (exact here: the measure is linear in
    ln k), so the bracket is 5 % wide after round 2, the estimate inside it is the boundary to
    rounding, and the pair around it ends the search: at most four rounds, where one value a
    round takes at least six (two anchors, a doubling or halving, Brent's steps, the last probe)."""
    found, rounds = rounds_of(margin_search(50.0, gate=1.1, together=True), lambda k: math.log(boundary / k))
    margin, limited_by = found  # type: ignore[misc]
    assert limited_by == "creep" and boundary / (1.0 + MARGIN_RTOL) <= margin <= boundary
    assert rounds <= 4


def test_a_search_asking_several_values_is_sent_their_outcomes_and_batches_as_alone() -> None:
    """A search may yield a tuple (hydrocreep.engines.searches.Probes) and is sent a tuple of the
    same length; batched with one-value searches, every search gets the outcomes it gets alone."""
    received: list[object] = []

    def pairs() -> Probes[object]:
        first = yield (0.1, 0.7)
        received.append(first)
        second = yield 0.4
        received.append(second)
        return (first, second)

    def single(value: float) -> Search[object]:
        outcome = yield value
        return outcome

    def answer(_: np.ndarray, values: np.ndarray) -> np.ndarray:
        return values - 0.5

    alone = advance_together([pairs()], answer)
    assert received == [(-0.4, pytest.approx(0.2)), pytest.approx(-0.1)]
    together = advance_together([single(0.9), pairs(), single(0.2)], answer)
    assert together[1] == alone[0] and together[0] == pytest.approx(0.4) and together[2] == pytest.approx(-0.3)

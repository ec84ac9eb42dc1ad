"""The rules a judged point can break, by their stable ids: the rule ids of every report
(SARIF, JUnit, GitLab, GitHub) and the ids a spec's waivers name. Their names and descriptions
for people are in :mod:`hydrocreep.report.findings`."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from hydrocreep.model.assessment import Verdict

# hydrocreep.gate.judge.DesignJudgement, by name only: judging imports this module
DesignJudgement = Any

__all__ = ["RULE_IDS", "failure_rule_id", "failure_rule_ids", "margins_passed", "verdict_passed"]

#: Every rule id, in the reports' order.
RULE_IDS = ("creep", "low-margin", "low-breakaway-margin", "no-breakaway", "cannot-start", "unstable", "invalid-friction",
            "creep-probability", "step-down", "invalid-spec", "unused-waiver")

_RULE_OF_VERDICT = {
    Verdict.CREEPS: "creep",
    Verdict.NO_BREAKAWAY: "no-breakaway",
    Verdict.UNSTABLE: "unstable",
    Verdict.INVALID_FRICTION: "invalid-friction",
}


def creep_margin_passed(margin: Any, limited_by: Sequence[str], min_margin: Any) -> np.ndarray:
    """Whether each creep margin meets ``min_margin``; a margin limited by ``breakaway`` is no
    creep margin (no impulse the rotor can start with makes it creep) and meets it."""
    passed: np.ndarray = (np.asarray(limited_by, dtype=object) == "breakaway") | (np.asarray(margin, dtype=float) >= min_margin)
    return passed


def breakaway_margin_passed(breakaway_margin: Any, min_breakaway_margin: Any) -> np.ndarray:
    """Whether each breakaway margin meets ``min_breakaway_margin`` (NaN, without a start-up,
    is left to the verdict)."""
    passed: np.ndarray = ~(np.asarray(breakaway_margin, dtype=float) < min_breakaway_margin)
    return passed


def margins_passed(verdicts: Any, margin: Any, limited_by: Sequence[str], breakaway_margin: Any, min_margin: Any,
                   min_breakaway_margin: Any) -> np.ndarray:
    """Whether each point passes the margins' gates: verdict ``stable``, the creep margin at least
    ``min_margin`` (:func:`creep_margin_passed`) and the breakaway margin at least
    ``min_breakaway_margin``; arrays of the points."""
    stable = np.asarray(verdicts, dtype=object) == Verdict.STABLE
    passed: np.ndarray = stable & creep_margin_passed(margin, limited_by, min_margin) & breakaway_margin_passed(
        breakaway_margin, min_breakaway_margin)
    return passed


def _creep_margin_ok(design: DesignJudgement, index: int) -> bool:
    return bool(creep_margin_passed(design.margin_of(index), [design.limited_by(index)], design.min_margin)[0])


def _breakaway_margin_ok(design: DesignJudgement, index: int) -> bool:
    return bool(breakaway_margin_passed(design.breakaway_margin_of(index), design.min_breakaway_margin))


def verdict_passed(design: DesignJudgement, index: int) -> bool:
    """Whether the point passes all but the creep-probability and step-down gates: stable, with
    the gating fidelity's creep margin at least ``min_margin`` and its breakaway margin at least
    ``min_breakaway_margin``."""
    other_gates = design.probability_passed(index) and design.step_down_passed(index) and design.starts_everywhere(index)
    return bool(design.passed[index]) or (not other_gates and (
        design.verdict_of(index) is Verdict.STABLE and _creep_margin_ok(design, index)
        and _breakaway_margin_ok(design, index)))


#: The order in which a failing point's rules make its primary rule (:func:`failure_rule_id`):
#: its verdict's, the margins', then the gates judged beyond the verdict.
_PRIMARY_ORDER = ("creep", "no-breakaway", "unstable", "invalid-friction", "low-margin", "low-breakaway-margin",
                  "creep-probability", "step-down", "cannot-start")


def failure_rule_ids(design: DesignJudgement, index: int) -> tuple[str, ...]:
    """Every rule the point breaks, in :data:`RULE_IDS` order (none for a point that passes):
    its verdict's (``creep``, ``no-breakaway``, ``unstable``, ``invalid-friction``) or, for a
    stable point, ``low-margin`` and ``low-breakaway-margin``; and each of ``cannot-start``,
    ``creep-probability`` and ``step-down`` that it fails besides."""
    if design.passed[index]:
        return ()
    verdict = Verdict(design.verdict_of(index))
    broken = {_RULE_OF_VERDICT[verdict]} if verdict in _RULE_OF_VERDICT else set()
    if verdict is Verdict.STABLE:
        broken |= {"low-margin"} if not _creep_margin_ok(design, index) else set()
        broken |= {"low-breakaway-margin"} if not _breakaway_margin_ok(design, index) else set()
    broken |= {"cannot-start"} if not design.starts_everywhere(index) else set()
    broken |= {"creep-probability"} if not design.probability_passed(index) else set()
    broken |= {"step-down"} if not design.step_down_passed(index) else set()
    return tuple(rule for rule in RULE_IDS if rule in broken)


def failure_rule_id(design: DesignJudgement, index: int) -> str:
    """The primary rule a failing point breaks, the first of :func:`failure_rule_ids` in the
    order verdict, ``low-margin``, ``low-breakaway-margin``, ``creep-probability``, ``step-down``,
    ``cannot-start``."""
    broken = failure_rule_ids(design, index)
    if not broken:
        raise ValueError(f"point {index} passes the gate: it breaks no rule")
    return next(rule for rule in _PRIMARY_ORDER if rule in broken)

"""The rules a judged point can break, by their stable ids: the rule ids of every report
(SARIF, JUnit, GitLab, GitHub) and the ids a spec's waivers name. Their names and descriptions
for people are in :mod:`hydrocreep.report.findings`."""

from __future__ import annotations

from typing import Any

from hydrocreep.model.assessment import Verdict

# hydrocreep.gate.judge.DesignJudgement, by name only: judging imports this module
DesignJudgement = Any

__all__ = ["RULE_IDS", "failure_rule_id", "verdict_passed"]

#: Every rule id, in the reports' order.
RULE_IDS = ("creep", "low-margin", "no-breakaway", "unstable", "invalid-friction", "creep-probability",
            "step-down", "invalid-spec", "unused-waiver")

_RULE_OF_VERDICT = {
    Verdict.CREEPS: "creep",
    Verdict.NO_BREAKAWAY: "no-breakaway",
    Verdict.UNSTABLE: "unstable",
    Verdict.INVALID_FRICTION: "invalid-friction",
}


def verdict_passed(design: DesignJudgement, index: int) -> bool:
    """Whether the point passes all but the creep-probability and step-down gates: stable, with
    the gating fidelity's margin at least ``min_margin``."""
    other_gates = design.probability_passed(index) and design.step_down_passed(index)
    return bool(design.passed[index]) or (not other_gates and (
        design.verdict_of(index) is Verdict.STABLE and design.margin_of(index) >= design.min_margin))


def failure_rule_id(design: DesignJudgement, index: int) -> str:
    """The rule a failing point breaks: its verdict's, ``low-margin``, or, where only those gates
    fail, ``creep-probability`` (first) or ``step-down``."""
    if verdict_passed(design, index):
        return "creep-probability" if not design.probability_passed(index) else "step-down"
    return _RULE_OF_VERDICT.get(Verdict(design.verdict_of(index)), "low-margin")

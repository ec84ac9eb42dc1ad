"""The rules of a judge run, by their stable ids: one registry (as ruff and yamllint keep
theirs) of every failure a judged point or a spec can have *and* every note a run reports (a
point outside the linear model's range, fidelities that differ, a floor of a load change, what
was not checked). Each rule has its summary and description, a default severity (``error``
fails the run, ``warning`` and ``info`` do not), the documentation section that explains it,
and whether it is waivable: a rule that is not cannot be set below its default severity
(:mod:`hydrocreep.gate.severity`). The ids are those of every report (SARIF, JUnit, GitLab,
GitHub, JSON) and of a spec's waivers."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.engines.fidelity import STARTING
from hydrocreep.model.assessment import VERDICTS, Verdict

if TYPE_CHECKING:
    from hydrocreep.gate.results import DesignJudgement

__all__ = ["NOTE_IDS", "REGISTRY", "RULE_IDS", "SEVERITIES", "Rule", "failure_rule_id", "failure_rule_ids",
           "margins_passed", "verdict_passed", "verdicts_passed"]

#: The severities, most severe first: an ``error`` fails the run; a ``warning`` and an ``info``
#: are reported and do not.
SEVERITIES = ("error", "warning", "info")


@dataclass(frozen=True)
class Rule:
    """One rule: its stable ``id``; ``summary`` (a few words) and ``description``; its default
    ``severity`` (one of :data:`SEVERITIES`); where the documentation explains it (``page`` under
    docs/, its ``section`` title and the ``anchor`` mkdocs gives that title); whether it is
    ``waivable`` (a severity below the default, or ``ignore``, may be set: never for a rule whose
    report the run's result depends on); ``kind``: ``failure`` (of a point or a spec) or ``note``."""

    id: str
    summary: str
    description: str
    severity: str
    page: str
    section: str
    anchor: str
    waivable: bool = True
    kind: str = "failure"

    @property
    def name(self) -> str:
        """The summary, as the reports title a finding (``Low creep margin``)."""
        return self.summary

    @property
    def help_anchor(self) -> str:
        """``judge.md#verdicts``: the page and the section's anchor."""
        return f"{self.page}#{self.anchor}"


_VERDICTS = ("judge.md", "Verdicts", "verdicts")
_FIDELITY = ("judge.md", "Fidelity: the exact engine by default, the closed form beside it",
             "fidelity-the-exact-engine-by-default-the-closed-form-beside-it")
_TOLERANCES = ("tolerances.md", "How sure is the verdict: tolerances, oil temperature, creep probability",
               "how-sure-is-the-verdict-tolerances-oil-temperature-creep-probability")
_STEP_DOWN = ("simulate.md", "A running machine: the step-down floor", "a-running-machine-the-step-down-floor")
_ADOPTING = ("ci.md", "Adopting the gate", "adopting-the-gate")
_SEVERITY = ("ci.md", "Rules and severities", "rules-and-severities")

_FAILURES = (
    Rule("creep", "Creep", "The rotor creeps: the creep index Z is below the threshold Z0(zeta) (Eq. 25, 33).",
         "error", *_VERDICTS),
    Rule("low-margin", "Low creep margin", "The rotor runs without creep, but Z/Z0 is below the gate's min_margin.",
         "error", "judge.md", "What to change", "what-to-change"),
    Rule("low-breakaway-margin", "Low breakaway margin", "No breakaway impulse the rotor can start with makes "
         "it creep, but the breakaway margin (the factor by which T_s - T_c may grow before the rotor cannot "
         "break away at all) is below the gate's min_breakaway_margin.", "error", *_FIDELITY),
    Rule("no-breakaway", "No breakaway", "The supply torque |V_A| P_A / 2pi cannot overcome the static friction T_s.",
         "error", *_VERDICTS),
    Rule("cannot-start", "Cannot start", "At some rotor angles the pistons facing port A cannot break the "
         "rotor away against T_s even at zero load pressure (the torque of the discrete pistons, Eq. 14): a rotor "
         "that comes to rest there never restarts.", "error", *_VERDICTS),
    Rule("unstable", "Unstable", "The damping ratio zeta is not positive: no stable running at all.",
         "error", *_VERDICTS),
    Rule("invalid-friction", "Invalid friction data", "The Coulomb torque at breakaway is at least the static "
         "friction torque.", "error", *_VERDICTS),
    Rule("creep-probability", "Creep probability", "Too many of the units built to the spec's tolerances "
         "creep: the upper end of the 95 % interval exceeds the gate's max_creep_probability.", "error",
         *_TOLERANCES),
    Rule("step-down", "Stops after a step down", "The running rotor stops when the demand steps from the "
         "point's load flow down to the gate's min_step_down fraction of it (the step-down floor is above it).",
         "error", *_STEP_DOWN),
    Rule("invalid-spec", "Invalid spec", "The spec file cannot be read or validated.", "error",
         "spec.md", "The spec format (v1)", "the-spec-format-v1", waivable=False),
    Rule("unused-waiver", "Unused waiver", "A waiver of the spec matches no failure: the point passes, fails by "
         "another rule, or does not exist (an error with --strict-waivers).", "warning", *_ADOPTING),
)

_NOTES = (
    Rule("cavitation", "Outside the linear range", "The closed-form start-up takes the load pressure below 0, "
         "where oil cavitates: the linear model (Eq. 10) is outside its range there.", "warning", *_FIDELITY,
         kind="note"),
    Rule("fidelities-differ", "Fidelities differ", "The gating fidelity's verdict differs from the closed form's.",
         "warning", *_FIDELITY, kind="note"),
    Rule("breakaway-limit", "Margin at the breakaway limit", "The gating margin is the breakaway limit: no "
         "impulse up to it makes the start-up creep; beyond it the averaged pistons cannot break the rotor away.", "warning", *_FIDELITY, kind="note"),
    Rule("startability", "Angles without breakaway", "At piston fidelity, the rotor angles of a piston pitch at "
         "which the pistons facing port A cannot overcome the static friction.", "warning", *_VERDICTS, kind="note"),
    Rule("no-tolerances", "No tolerances", "A creep-probability gate was asked for, but the spec has no "
         "tolerances: the gate does not apply to it.", "warning", *_TOLERANCES, kind="note"),
    Rule("step-down-floor", "Step-down floor", "Each point's step-down floor: the lowest flow the demand may step "
         "down to from the point's load flow with the running rotor turning on.", "info", *_STEP_DOWN, kind="note"),
    Rule("ramp-down-floor", "Ramp-down time", "Each point's min_ramp_down_time: the shortest ramp of the demand "
         "down from the point's load flow that keeps the running rotor turning.", "info", *_STEP_DOWN, kind="note"),
    Rule("fidelities-not-run", "Fidelities not run", "The fidelities the run did not judge at.", "info",
         *_FIDELITY, kind="note"),
    Rule("gate-not-set", "Gate not set", "Designs with tolerances judged without a creep-probability gate.",
         "info", *_TOLERANCES, kind="note"),
    Rule("spread-not-checked", "Spread not checked", "Designs without tolerances: the spread of the units built is "
         "not checked.", "info", *_TOLERANCES, kind="note"),
    Rule("not-checked", "Not checked", "What the run accepted or left out: the waived points, the known failures "
         "of the baseline, the files skipped or not readable (a green run is never read as more than it is).",
         "info", *_SEVERITY, waivable=False, kind="note"),
)

#: Every rule, failures then notes, by id: the one registry.
REGISTRY: dict[str, Rule] = {rule.id: rule for rule in (*_FAILURES, *_NOTES)}

#: The failure rules' ids, in the reports' order.
RULE_IDS = tuple(rule.id for rule in _FAILURES)
#: The notes' ids, in the reports' order.
NOTE_IDS = tuple(rule.id for rule in _NOTES)

_RULE_OF_VERDICT = {
    Verdict.CREEPS: "creep",
    Verdict.NO_BREAKAWAY: "no-breakaway",
    Verdict.UNSTABLE: "unstable",
    Verdict.INVALID_FRICTION: "invalid-friction",
}


def creep_margin_passed(margin: Any, limited_by: Sequence[str], min_margin: Any) -> np.ndarray:
    """Whether each creep margin meets ``min_margin``; a margin limited by ``breakaway`` is no
    creep margin (no impulse the rotor can start with makes it creep) and meets it.

    Parameters
    ----------
    margin
        each point's creep margin k*, [-], shape (points,)
    limited_by
        what limits each margin, ``creep``, ``breakaway`` or ``""``
    min_margin
        the gate's least margin, [-], a float or one a point

    Returns
    -------
    passed : np.ndarray
        bool, shape (points,)
    """
    passed: np.ndarray = (np.asarray(limited_by, dtype=object) == "breakaway") | (np.asarray(margin, dtype=float) >= min_margin)
    return passed


def breakaway_margin_passed(breakaway_margin: Any, min_breakaway_margin: Any) -> np.ndarray:
    """Whether each breakaway margin meets ``min_breakaway_margin`` (NaN, without a start-up,
    is left to the verdict).

    Parameters
    ----------
    breakaway_margin
        each point's breakaway margin, [-], shape (points,)
    min_breakaway_margin
        the gate's least breakaway margin, [-], a float or one a point

    Returns
    -------
    passed : np.ndarray
        bool, shape (points,)
    """
    passed: np.ndarray = ~(np.asarray(breakaway_margin, dtype=float) < min_breakaway_margin)
    return passed


def margins_passed(verdicts: Any, margin: Any, limited_by: Sequence[str], breakaway_margin: Any, min_margin: Any,
                   min_breakaway_margin: Any) -> np.ndarray:
    """Whether each point passes the margins' gates: verdict ``stable``, the creep margin at least
    ``min_margin`` (:func:`creep_margin_passed`) and the breakaway margin at least
    ``min_breakaway_margin``; arrays of the points.

    Parameters
    ----------
    verdicts
        each point's Verdict
    margin
        each point's creep margin k*, [-], shape (points,)
    limited_by
        what limits each margin, ``creep``, ``breakaway`` or ``""``
    breakaway_margin
        each point's breakaway margin, [-], shape (points,)
    min_margin
        the gate's least margin, [-], a float or one a point
    min_breakaway_margin
        the gate's least breakaway margin, [-], a float or one a point

    Returns
    -------
    passed : np.ndarray
        bool, shape (points,)
    """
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
    ``min_breakaway_margin`` (:func:`verdicts_passed` of the one point).

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    passed : bool
        bool
    """
    return bool(verdicts_passed(design, np.array([index]))[0])


def advice_keeps_margin(design: DesignJudgement, index: int) -> bool:
    """Whether the point's advice says where its margin would be lost, not what makes it pass:
    it passes on its verdict and margins (:func:`verdict_passed`) and either passes the gate or
    starts at every rotor angle (a point that fails ``cannot-start`` alone is advised where it
    starts, :mod:`hydrocreep.gate.start_advice`).

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    keeps : bool
        bool
    """
    return verdict_passed(design, index) and (bool(design.passed[index]) or design.starts_everywhere(index))


def verdicts_passed(design: DesignJudgement, indices: np.ndarray | None = None) -> np.ndarray:
    """:func:`verdict_passed` of the points ``indices`` (every point where None) at once: a point
    that passes the gate does; one that fails it passes on its verdict and margins where it fails
    only another gate (creep probability, step-down, cannot-start) and is stable with its creep
    margin (:func:`creep_margin_passed`) and breakaway margin (:func:`breakaway_margin_passed`)
    met at the gating fidelity.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    indices
        the points' indices, int array; None: every point

    Returns
    -------
    passed : np.ndarray
        bool, one a point of ``indices``
    """
    index = np.arange(np.size(design.passed)) if indices is None else np.asarray(indices, dtype=np.intp)
    listed = index.tolist()
    passed = np.asarray(design.passed, dtype=bool)[index]
    other_gates = np.ones(index.size, dtype=bool)
    if design.creep_probability is not None:
        other_gates &= np.array([design.probability_passed(i) for i in listed], dtype=bool)
    if design.step_down_gate is not None:
        other_gates &= np.asarray(design.step_down_gate.passed, dtype=bool)[index]
    if design.startability is not None:
        other_gates &= ~(np.asarray(design.startability.fraction, dtype=float)[index] > 0.0)
    linear = [VERDICTS[code] for code in np.asarray(design.assessment.verdict_code)[index].tolist()]
    verdicts = [design.verdicts[design.fidelity][i] for i in listed] if design.fidelity in design.verdicts else linear
    margin = design.margins.get(design.fidelity, design.assessment.margin)
    limited_by = ([design.margin_limited_by[i] for i in listed] if design.margin_limited_by   # as limited_by() says
                  else ["creep" if verdict in STARTING else "" for verdict in linear])
    breakaway = (np.full(index.size, np.nan) if design.breakaway_margins is None
                 else np.asarray(design.breakaway_margins, dtype=float)[index])
    on_margins = margins_passed(verdicts, np.asarray(margin, dtype=float)[index], limited_by, breakaway,
                                design.min_margin, design.min_breakaway_margin)
    result: np.ndarray = passed | (~other_gates & on_margins)
    return result


#: The order in which a failing point's rules make its primary rule (:func:`failure_rule_id`):
#: its verdict's, the margins', then the gates judged beyond the verdict.
_PRIMARY_ORDER = ("creep", "no-breakaway", "unstable", "invalid-friction", "low-margin", "low-breakaway-margin",
                  "creep-probability", "step-down", "cannot-start")


def failure_rule_ids(design: DesignJudgement, index: int) -> tuple[str, ...]:
    """Every rule the point breaks, in :data:`RULE_IDS` order (none for a point that passes):
    its verdict's (``creep``, ``no-breakaway``, ``unstable``, ``invalid-friction``) or, for a
    stable point, ``low-margin`` and ``low-breakaway-margin``; and each of ``cannot-start``,
    ``creep-probability`` and ``step-down`` that it fails besides.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    rules : tuple[str, ...]
        tuple of rule ids, in :data:`RULE_IDS` order
    """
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
    ``cannot-start``.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    rule : str
        the rule id
    """
    broken = failure_rule_ids(design, index)
    if not broken:
        raise ValueError(f"point {index} passes the gate: it breaks no rule")
    return next(rule for rule in _PRIMARY_ORDER if rule in broken)

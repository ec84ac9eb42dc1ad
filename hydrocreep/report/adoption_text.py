"""Sentences about waivers and the baseline, for every reporter."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from hydrocreep.gate.results import DesignJudgement
from hydrocreep.gate.rules import REGISTRY, RULE_IDS
from hydrocreep.gate.waivers import UnusedWaiver, Waiver

__all__ = ["change_text", "expired_text", "failure_note", "still_fails_text", "unused_waiver_text", "waived_text"]


def _owner_and_date(waiver: Waiver) -> str:
    owner = f"owner {waiver.owner}, " if waiver.owner else ""
    return f"{owner}until {waiver.expires.isoformat()}"


def waived_text(waiver: Waiver) -> str:
    """``waived (creep): known since the rig runs (owner A. Chen, until 2027-06-30)``.

    Parameters
    ----------
    waiver
        Waiver, the waiver that accepts the failure

    Returns
    -------
    text : str
        the phrase
    """
    return f"waived ({waiver.rule}): {waiver.reason} ({_owner_and_date(waiver)})"


def still_fails_text(rules: Sequence[str]) -> str:
    """What a waived line adds for a point that breaks other rules no waiver accepts.

    Parameters
    ----------
    rules
        the rule ids no waiver accepts

    Returns
    -------
    text : str
        the phrase, or ""
    """
    return f"; the point still fails by {' and '.join(rules)}, which no waiver accepts" if rules else ""


def expired_text(waiver: Waiver) -> str:
    """The note on a failure whose waiver has run out.

    Parameters
    ----------
    waiver
        Waiver, the expired waiver

    Returns
    -------
    text : str
        the note
    """
    return f"its waiver ({waiver.rule}: {waiver.reason}) expired on {waiver.expires.isoformat()} and no longer applies"


_WHY = {
    "passes": "the point passes the gate",
    "no-point": "the spec has no point of that name",
}


def _no_rule_text(rule: str) -> str:
    """Why a waiver's rule is none a point breaks: a rule that is not waivable, a note (or
    ``unused-waiver``), whose severity is set instead, or no rule at all."""
    known = ", ".join(rule for rule in RULE_IDS if rule not in ("invalid-spec", "unused-waiver"))
    if rule in REGISTRY and not REGISTRY[rule].waivable:
        return f"{rule} is not waivable (a waiver accepts a rule a point breaks: {known})"
    if rule in REGISTRY:
        return (f"{rule} is no rule a point breaks (those are {known}); set its severity in "
                "[tool.hydrocreep.severity] or with --warn or --ignore instead")
    return f"there is no rule {rule!r} (rules: {known})"


def unused_waiver_text(unused: UnusedWaiver) -> str:
    """Why a waiver matches nothing.

    Parameters
    ----------
    unused
        UnusedWaiver, the waiver and why it matches nothing

    Returns
    -------
    text : str
        the sentence
    """
    if unused.why == "in-base":
        where = f"{unused.file}:{unused.line}" if unused.line else unused.file
        return (f"unused waiver of {unused.rule} at point {unused.point!r}: it is written in {where}, a base that "
                f"{unused.spec} extends, and a base's waivers do not apply to the specs that extend it; write it in "
                f"{unused.spec} if the failure is accepted there")
    if unused.why == "other-rule":
        why = f"the point fails by {' and '.join(unused.actual_rules)}, not {unused.rule}"
    elif unused.why == "no-rule":
        why = _no_rule_text(unused.rule)
    else:
        why = _WHY[unused.why]
    if unused.meant is not None:
        return f"unused waiver of {unused.rule} at point {unused.point!r}: {why}; did you mean {unused.meant!r}?"
    return f"unused waiver of {unused.rule} at point {unused.point!r}: {why}; remove it"


def change_text(change: Any, unknown: tuple[str, ...] = ()) -> str:
    """A point against the baseline, for a message: ``new since the baseline``, ``margin -3.2 %
    since the baseline``, each number of a rule that got worse (``breakaway margin -1.72 % since
    the baseline``); ``unknown``: the rules failing the run that the baseline does not know the
    point to break (``step-down not known from the baseline``).

    Parameters
    ----------
    change
        PointChange, the point against the baseline
    unknown
        the rule ids the baseline does not know the point to break

    Returns
    -------
    text : str
        the phrase
    """
    if change.state == "new":
        return "new since the baseline"
    if change.old is not None and change.old.waived and not change.old.passed:
        return "waived in the baseline, and no waiver applies now"
    if change.old is not None and change.old.passed:
        return "passed in the baseline"
    parts = [f"{name} {100 * relative:+.3g} % since the baseline" for name, relative in change.worse_measures]
    if unknown:
        parts.append(f"{', '.join(unknown)} not known from the baseline (it knew "
                     f"{', '.join(change.old.known_rules) or 'none'})")
    if change.margin_change is not None:
        parts.append(f"margin {100 * change.margin_change:+.3g} % since the baseline")
    return "; ".join(parts) or f"{change.state} since the baseline"


def failure_note(adoption: Any, design: DesignJudgement, index: int, rule: str | None = None) -> str:
    """What a failure message adds about waivers (of ``rule``, or of every rule the point breaks)
    and the baseline (``; ...``), or nothing.

    Parameters
    ----------
    adoption
        Adoption, what the run's gate accepts
    design
        DesignJudgement, a judged spec
    index
        the point's index
    rule
        the one rule id, or None (every rule the point breaks)

    Returns
    -------
    text : str
        ``; ...``, or ""
    """
    if adoption is None:
        return ""
    notes = [expired_text(expired) for expired in adoption.expired_at(design, index, rule)]
    change = adoption.change_at(design, index)
    if change is not None:
        notes.append(change_text(change, adoption.unknown_rules(design, index)))
    return "".join(f"; {note}" for note in notes)

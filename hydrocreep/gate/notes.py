"""Where each note of a judged report applies (the note rules of
:data:`hydrocreep.gate.rules.NOTE_IDS`): a point, a design, or the run. The sentences are the
reports' (:mod:`hydrocreep.report.findings`, :mod:`hydrocreep.report.not_checked`); the gate
needs only the places, to count the notes a run's severities make errors."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.model.modes import Fidelity

__all__ = ["NoteSite", "design_note_sites", "note_sites", "point_note_sites", "run_note_sites"]


@dataclass(frozen=True)
class NoteSite:
    """A note ``rule`` at point ``index`` of ``design`` (None: of the design, or of the run)."""

    rule: str
    design: DesignJudgement | None = None
    index: int | None = None


def _point_sites(design: DesignJudgement, index: int, lowest_pressure: float) -> list[NoteSite]:
    """The notes of one point: outside the linear range, fidelities that differ, a margin at the
    breakaway limit, angles without breakaway, its step-down floor and ramp-down time."""
    rules = []
    if lowest_pressure < 0.0 and design.fidelity is Fidelity.LINEAR:   # the engines hold P_B at 0
        rules.append("cavitation")
    if design.fidelity is not Fidelity.LINEAR:
        if design.verdicts[Fidelity.LINEAR][index] != design.verdicts[design.fidelity][index]:
            rules.append("fidelities-differ")
        if design.limited_by(index) == "breakaway":
            rules.append("breakaway-limit")
    if design.no_breakaway_angles and design.no_breakaway_angles[index][1] > 0:
        rules.append("startability")
    if design.step_down is not None:
        rules.append("step-down-floor")
    if design.ramp_down is not None:
        rules.append("ramp-down-floor")
    return [NoteSite(rule, design, index) for rule in rules]


def point_note_sites(design: DesignJudgement, index: int) -> list[NoteSite]:
    """The notes of point ``index`` of a design (those of :func:`design_note_sites` there).

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    sites : list[NoteSite]
        list of NoteSite
    """
    return _point_sites(design, index, float(design.assessment.startup_min_load_pressure[index]))


def design_note_sites(design: DesignJudgement) -> list[NoteSite]:
    """A design's notes: each point's (in point order), then the design's own.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec

    Returns
    -------
    sites : list[NoteSite]
        list of NoteSite, the points' in point order, then the design's
    """
    lowest = design.assessment.startup_min_load_pressure
    found = [site for index in range(len(design.passed)) for site in _point_sites(design, index, float(lowest[index]))]
    if design.probability_not_applicable:
        found.append(NoteSite("no-tolerances", design))
    return found


def run_note_sites(report: JudgeReport) -> list[NoteSite]:
    """The run's notes of what it did not check (:mod:`hydrocreep.report.not_checked` says them).

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    sites : list[NoteSite]
        list of NoteSite
    """
    from hydrocreep.gate.tally import tally_of

    found = []
    tally = tally_of(report)
    if tally.designs and any(name not in tally.fidelities for name in ("nonlinear", "piston")):
        found.append(NoteSite("fidelities-not-run"))
    if tally.ungated:
        found.append(NoteSite("gate-not-set"))
    if tally.untoleranced:
        found.append(NoteSite("spread-not-checked"))
    if _accepted(report.adoption, report) or report.skipped or report.problems:
        found.append(NoteSite("not-checked"))
    return found


def _accepted(adoption: Any, report: JudgeReport) -> bool:
    return adoption is not None and any(adoption.accepted_counts(report))


def note_sites(report: JudgeReport) -> list[NoteSite]:
    """Every note of the report: the designs' in file order, then the run's.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    sites : list[NoteSite]
        list of NoteSite, the designs' in file order, then the run's
    """
    return [site for design in report.designs for site in design_note_sites(design)] + run_note_sites(report)

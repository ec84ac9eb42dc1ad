"""``judge --format gitlab``: GitLab code-quality report (a JSON list of issues).

See GitLab's "Code Quality" report format: ``description``, ``check_name``, ``fingerprint``,
``severity`` and ``location.path`` / ``location.lines.begin`` for each issue. A rule's severity
in the run (:mod:`hydrocreep.gate.severity`) sets the issue's: an error the rule's own, a
warning ``minor``, an info ``info``; a note that is an error is an issue too, and the
severities set and the rules ignored are one ``info`` issue.
"""

from __future__ import annotations

import hashlib
from typing import Any

from hydrocreep.gate.results import JudgeReport
from hydrocreep.report.findings import Finding, findings, notes, relative_path
from hydrocreep.report.json_text import json_text
from hydrocreep.specfile.safe_text import printable

__all__ = ["render_gitlab"]

_SEVERITY = {"creep": "major", "low-margin": "minor", "low-breakaway-margin": "minor", "no-breakaway": "major", "cannot-start": "major", "unstable": "critical",
             "invalid-friction": "major", "creep-probability": "major", "step-down": "major", "invalid-spec": "blocker",
             "unused-waiver": "minor"}


def _severity(finding: Finding) -> str:
    """The rule's GitLab severity when it is an error in the run; ``minor`` for a warning;
    ``info`` for an info and for a failure the run accepts (waived, or known from the baseline),
    which stays visible."""
    if finding.level == "note":
        return "info"
    return _SEVERITY[finding.rule.id] if finding.severity == "error" else "minor"


def _note_issues(report: JudgeReport) -> list[dict[str, Any]]:
    """The notes the run's severities make errors, each a ``major`` issue: a note that fails the
    run is on the merge request (below error, notes are not issues)."""
    return [{"description": printable(f"{note.title}: {note.message}"), "check_name": note.rule,
             "fingerprint": hashlib.sha256(f"{note.rule}\x1f{note.file}\x1f{note.title}".encode(
                 "utf-8", "surrogateescape")).hexdigest(),
             "severity": "major", "location": {"path": note.file, "lines": {"begin": note.line or 1}}}
            for note in notes(report) if note.level == "error"]


def _severity_issue(report: JudgeReport) -> list[dict[str, Any]]:
    """The severities the run set and the rules it ignored, as one ``info`` issue (at the
    project config when it set one, else at the first file judged): a report with fewer issues
    says why; and each thing the run did not check that its severities make an error, a
    ``major`` issue at the first file judged."""
    from hydrocreep.report.not_checked import run_note_errors, severity_sentences

    adoption = report.adoption
    sentences = severity_sentences(adoption.severities) if adoption is not None else []
    files = [design.loaded.path for design in report.designs] + [problem.file for problem in report.problems]
    if not sentences or not files:
        return []
    where = adoption.config.path if adoption.config is not None and any(
        origin == adoption.config.describe() for *_, origin in adoption.severities.changed) else relative_path(files[0])
    text = "; ".join(sentences)
    issues = [{"description": printable(text), "check_name": "not-checked",
               "fingerprint": hashlib.sha256(text.encode("utf-8", "surrogateescape")).hexdigest(), "severity": "info",
               "location": {"path": where, "lines": {"begin": 1}}}]
    return issues + [{"description": printable(f"not checked: {sentence}"), "check_name": rule,
                      "fingerprint": hashlib.sha256(f"{rule}\x1f{sentence}".encode("utf-8", "surrogateescape")).hexdigest(),
                      "severity": "major", "location": {"path": relative_path(files[0]), "lines": {"begin": 1}}}
                     for rule, sentence in run_note_errors(report)]


def _description(finding: Finding) -> str:
    from hydrocreep.report.adoption_text import waived_text

    text = f"{finding.title}: {finding.message}"
    return printable(f"{waived_text(finding.waiver)}; {text}" if finding.waiver is not None else text)


def render_gitlab(report: JudgeReport) -> str:
    """The report as a GitLab Code Quality report: an issue for each failure, with its rule, fingerprint and place.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    issues = [
        {
            "description": _description(finding),
            "check_name": finding.rule.id,
            "fingerprint": finding.fingerprint,
            "severity": _severity(finding),
            "location": {"path": finding.file, "lines": {"begin": finding.line or 1}},
        }
        for finding in findings(report)
    ]
    return json_text(issues + _note_issues(report) + _severity_issue(report))

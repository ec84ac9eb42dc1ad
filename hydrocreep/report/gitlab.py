"""``judge --format gitlab``: GitLab code-quality report (a JSON list of issues).

See GitLab's "Code Quality" report format: ``description``, ``check_name``, ``fingerprint``,
``severity`` and ``location.path`` / ``location.lines.begin`` for each issue.
"""

from __future__ import annotations

from hydrocreep.gate.judge import JudgeReport
from hydrocreep.report.findings import Finding, findings
from hydrocreep.report.json_text import json_text
from hydrocreep.specfile.safe_text import printable

__all__ = ["render_gitlab"]

_SEVERITY = {"creep": "major", "low-margin": "minor", "low-breakaway-margin": "minor", "no-breakaway": "major", "cannot-start": "major", "unstable": "critical",
             "invalid-friction": "major", "creep-probability": "major", "step-down": "major", "invalid-spec": "blocker",
             "unused-waiver": "minor"}


def _severity(finding: Finding) -> str:
    """The rule's severity; ``info`` for a failure the run accepts (waived, or known from the
    baseline), which stays visible."""
    return "info" if finding.level == "note" else _SEVERITY[finding.rule.id]


def _description(finding: Finding) -> str:
    from hydrocreep.report.adoption_text import waived_text

    text = f"{finding.title}: {finding.message}"
    return printable(f"{waived_text(finding.waiver)}; {text}" if finding.waiver is not None else text)


def render_gitlab(report: JudgeReport) -> str:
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
    return json_text(issues)

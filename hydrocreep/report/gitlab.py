"""``judge --format gitlab``: GitLab code-quality report (a JSON list of issues).

See GitLab's "Code Quality" report format: ``description``, ``check_name``, ``fingerprint``,
``severity`` and ``location.path`` / ``location.lines.begin`` for each issue.
"""

from __future__ import annotations

import json

from hydrocreep.judging import JudgeReport
from hydrocreep.report.findings import findings

__all__ = ["render_gitlab"]

_SEVERITY = {"creep": "major", "low-margin": "minor", "no-breakaway": "major", "unstable": "critical",
             "invalid-friction": "major", "creep-probability": "major", "invalid-spec": "blocker"}


def render_gitlab(report: JudgeReport) -> str:
    issues = [
        {
            "description": f"{finding.title}: {finding.message}",
            "check_name": finding.rule.id,
            "fingerprint": finding.fingerprint,
            "severity": _SEVERITY[finding.rule.id],
            "location": {"path": finding.file, "lines": {"begin": finding.line or 1}},
        }
        for finding in findings(report)
    ]
    return json.dumps(issues, indent=2) + "\n"

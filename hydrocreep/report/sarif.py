"""``judge --format sarif``: SARIF 2.1.0, for code-scanning dashboards.

Rule ids are stable (``creep``, ``low-margin``, ``no-breakaway``, ``unstable``,
``invalid-friction``, ``invalid-spec``), and each result carries a partial fingerprint that
does not depend on line numbers, so moving a point in its file does not make it a new alert.
"""

from __future__ import annotations

import json
from typing import Any

from hydrocreep import __version__
from hydrocreep.judging import JudgeReport
from hydrocreep.report.findings import RULES, findings

__all__ = ["SARIF_SCHEMA", "file_uri_reference", "render_sarif"]

SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"

# Characters a URI path may hold as they are (RFC 3986: unreserved, sub-delims, "@", and "/"
# between segments); ":" is encoded too, since "a:b.yaml" would read as a URI with a scheme.
_PATH_SAFE = "/!$&'()*+,;=@-._~"


def file_uri_reference(path: str) -> str:
    """A relative path (forward slashes) as a URI reference, percent-encoded (UTF-8): a space,
    ``#``, ``%`` or ``?`` in a file name would otherwise end or corrupt the reference.

    >>> file_uri_reference("my designs/weird #1 100%.yaml")
    'my%20designs/weird%20%231%20100%25.yaml'
    """
    from urllib.parse import quote

    return quote(path, safe=_PATH_SAFE)


def sarif_document(report: JudgeReport) -> dict[str, Any]:
    rule_ids = list(RULES)
    results = []
    for finding in findings(report):
        location: dict[str, Any] = {"artifactLocation": {"uri": file_uri_reference(finding.file)}}
        if finding.line is not None:
            location["region"] = {"startLine": finding.line}
        results.append({
            "ruleId": finding.rule.id,
            "ruleIndex": rule_ids.index(finding.rule.id),
            "level": "error",
            "message": {"text": f"{finding.title}: {finding.message}"},
            "locations": [{"physicalLocation": location}],
            "partialFingerprints": {"hydrocreep/v1": finding.fingerprint},
        })
    return {
        "$schema": SARIF_SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {
                "name": "hydrocreep",
                "version": __version__,
                "rules": [
                    {
                        "id": rule.id,
                        "name": rule.name.title().replace(" ", ""),
                        "shortDescription": {"text": rule.name},
                        "fullDescription": {"text": rule.description},
                        "defaultConfiguration": {"level": "error"},
                    }
                    for rule in RULES.values()
                ],
            }},
            "results": results,
        }],
    }


def render_sarif(report: JudgeReport) -> str:
    return json.dumps(sarif_document(report), indent=2) + "\n"

"""``judge --format sarif``: SARIF 2.1.0, for code-scanning dashboards.

Rule ids are stable (:data:`hydrocreep.gate.rules.RULE_IDS`), each with its help (the documentation's
section); a failing point has one result for each rule it breaks, and each result carries a
partial fingerprint that does not depend on line numbers, so moving a point in its file does not
make it a new alert. The result of a waived rule carries an accepted in-source suppression with
its justification; against a baseline each result has its ``baselineState`` and a fixed failure
is an ``absent`` result. The run's
invocation gives the exit code, the rules whose severity the run set (``ruleConfigurationOverrides``:
a level, or ``enabled: false`` for an ignored rule) and, as tool notifications, the notes below
error (each with its rule) and what was not checked. The driver's rules are the whole registry
(:data:`hydrocreep.gate.rules.REGISTRY`: failures, then notes), each with its default level; a
result's ``level`` is its rule's severity in the run, and a note the run makes an error is a
result of its own.
Text from a spec has its control and bidirectional characters escaped.
"""

from __future__ import annotations

from typing import Any

from hydrocreep import __version__
from hydrocreep.gate.results import JudgeReport
from hydrocreep.gate.rules import REGISTRY
from hydrocreep.report.adoption_text import waived_text
from hydrocreep.report.findings import LEVEL_OF_SEVERITY, Note, findings, notes
from hydrocreep.report.json_text import json_text
from hydrocreep.specfile.safe_text import printable

__all__ = ["SARIF_SCHEMA", "file_uri_reference", "render_sarif"]

SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"

# Characters a URI path may hold as they are (RFC 3986: unreserved, sub-delims, "@", and "/"
# between segments); ":" is encoded too, since "a:b.yaml" would read as a URI with a scheme.
_PATH_SAFE = "/!$&'()*+,;=@-._~"


def file_uri_reference(path: str) -> str:
    """A relative path (forward slashes) as a URI reference, percent-encoded (UTF-8): a space,
    ``#``, ``%`` or ``?`` in a file name would otherwise end or corrupt the reference.

    Parameters
    ----------
    path
        a relative path, with forward slashes

    Returns
    -------
    uri : str
        the URI reference

    Examples
    --------
    >>> file_uri_reference("my designs/weird #1 100%.yaml")
    'my%20designs/weird%20%231%20100%25.yaml'
    """
    from urllib.parse import quote

    return quote(path, safe=_PATH_SAFE)


#: Where the documentation explains each rule: (its page under docs/, section title, the anchor
#: mkdocs and GitHub give that title), from the registry.
RULE_HELP: dict[str, tuple[str, str, str]] = {rule.id: (rule.page, rule.section, rule.anchor)
                                              for rule in REGISTRY.values()}


def documentation_uri() -> str | None:
    """The absolute address of the README the package's metadata names (a ``Documentation``
    or ``Homepage`` project URL), or None: SARIF's ``helpUri`` must be an absolute URI, and
    this project names no public address of its own.

    Returns
    -------
    uri : str | None
        the absolute address, or None
    """
    from importlib.metadata import PackageNotFoundError, metadata

    try:
        urls = metadata("hydrocreep").get_all("Project-URL") or []
    except PackageNotFoundError:
        return None
    found = dict(url.split(", ", 1) for url in urls if ", " in url)
    return found.get("Documentation") or found.get("Homepage")


def _rule(rule: Any, base: str | None) -> dict[str, Any]:
    page, title, anchor = RULE_HELP[rule.id]
    entry: dict[str, Any] = {
        "id": rule.id,
        "name": rule.name.title().replace(" ", ""),
        "shortDescription": {"text": rule.name},
        "fullDescription": {"text": rule.description},
        "help": {"text": f"{rule.description} See the documentation, docs/{page}, section \"{title}\".",
                 "markdown": f"{rule.description} See the documentation, `docs/{page}`, section *{title}* "
                             f"(`#{anchor}`)."},
        "defaultConfiguration": {"level": LEVEL_OF_SEVERITY[rule.severity]},
    }
    if base is not None:
        entry["helpUri"] = f"{base.split('#')[0].rstrip('/')}/{page.removesuffix('.md')}/#{anchor}"
    return entry


def _result(finding: Any, rule_ids: list[str]) -> dict[str, Any]:
    location: dict[str, Any] = {"artifactLocation": {"uri": file_uri_reference(finding.file)}}
    if finding.line is not None:
        location["region"] = {"startLine": finding.line}
    result: dict[str, Any] = {
        "ruleId": finding.rule.id,
        "ruleIndex": rule_ids.index(finding.rule.id),
        "level": LEVEL_OF_SEVERITY[finding.severity],
        "message": {"text": printable(f"{finding.title}: {finding.message}")},
        "locations": [{"physicalLocation": location}],
        "partialFingerprints": {"hydrocreep/v1": finding.fingerprint},
    }
    if finding.waiver is not None:
        result["suppressions"] = [{"kind": "inSource", "status": "accepted",
                                   "justification": printable(waived_text(finding.waiver))}]
    if finding.baseline_state is not None:
        result["baselineState"] = finding.baseline_state
    return result


def _note_location(note: Note) -> dict[str, Any]:
    location: dict[str, Any] = {"artifactLocation": {"uri": file_uri_reference(note.file)}}
    if note.line is not None:
        location["region"] = {"startLine": note.line}
    return {"physicalLocation": location}


def note_results(report: JudgeReport, rule_ids: list[str]) -> list[dict[str, Any]]:
    """The notes the run's severities make errors, as results (they fail the run).

    Parameters
    ----------
    report
        JudgeReport, the run
    rule_ids
        the rule ids, in the order of the log's rules

    Returns
    -------
    results : list[dict[str, Any]]
        list of SARIF results
    """
    return [{"ruleId": note.rule, "ruleIndex": rule_ids.index(note.rule), "level": "error",
             "message": {"text": printable(f"{note.title}: {note.message}")}, "locations": [_note_location(note)]}
            for note in notes(report) if note.level == "error"]


def note_notifications(report: JudgeReport, rule_ids: list[str]) -> list[dict[str, Any]]:
    """The notes below error, as tool notifications (each with its rule).

    Parameters
    ----------
    report
        JudgeReport, the run
    rule_ids
        the rule ids, in the order of the log's rules

    Returns
    -------
    notifications : list[dict[str, Any]]
        list of SARIF notifications
    """
    return [{"level": note.level, "message": {"text": printable(f"{note.title}: {note.message}")},
             "locations": [_note_location(note)],
             "associatedRule": {"id": note.rule, "index": rule_ids.index(note.rule)}}
            for note in notes(report) if note.level != "error"]


def _invocation(report: JudgeReport, rule_ids: list[str], notifications: Any) -> dict[str, Any]:
    """The run: its exit code, the severities it set (each rule's configuration override: its
    level, or not enabled for an ignored rule), and as tool notifications the notes below
    error (``notifications``: :func:`note_notifications`, or where a streamed document writes
    them with the rest) and what was not checked."""
    invocation: dict[str, Any] = {"executionSuccessful": True, "exitCode": report.exit_code}
    if report.adoption is not None and report.adoption.severities.changed:
        invocation["ruleConfigurationOverrides"] = [
            {"descriptor": {"id": rule, "index": rule_ids.index(rule)},
             "configuration": {"enabled": False} if level == "ignore" else {"level": LEVEL_OF_SEVERITY[level]}}
            for rule, level, _ in report.adoption.severities.changed]
    invocation["toolExecutionNotifications"] = notifications
    return invocation


def not_checked_notifications(report: JudgeReport, rule_ids: list[str]) -> list[dict[str, Any]]:
    """What the run did not check, as tool notifications (an error where the run's severities make it one).

    Parameters
    ----------
    report
        JudgeReport, the run
    rule_ids
        the rule ids, in the order of the log's rules

    Returns
    -------
    notifications : list[dict[str, Any]]
        list of SARIF notifications
    """
    from hydrocreep.report.not_checked import not_checked, run_note_errors

    errors = {sentence: rule for rule, sentence in run_note_errors(report)}
    return [{"level": "error" if sentence in errors else "note",
             "message": {"text": printable(f"not checked: {sentence}")},
             **({"associatedRule": {"id": errors[sentence], "index": rule_ids.index(errors[sentence])}}
                if sentence in errors else {})}
            for sentence in not_checked(report)]


def sarif_document(report: JudgeReport) -> dict[str, Any]:
    """The report as a SARIF 2.1.0 log: a result for each failure, each note that is an error and each failure the baseline had that is gone; the other notes as notifications.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    log : dict[str, Any]
        dict, the SARIF log, JSON-ready
    """
    rule_ids = list(REGISTRY)
    results = [_result(finding, rule_ids) for finding in findings(report)]
    results += note_results(report, rule_ids)
    results += absent_results(report, rule_ids)
    notifications = note_notifications(report, rule_ids) + not_checked_notifications(report, rule_ids)
    return document_of(report, results, notifications)


def document_of(report: JudgeReport, results: Any, notifications: Any) -> dict[str, Any]:
    """The SARIF log of ``report`` with its ``results`` and its invocation's ``notifications``
    as given (the lists, or the places a streamed log writes them: :mod:`hydrocreep.report.streamed`).

    Parameters
    ----------
    report
        JudgeReport, the run
    results
        the results list, or its place in a streamed log
    notifications
        the notifications list, or its place

    Returns
    -------
    log : dict[str, Any]
        dict, the SARIF log, JSON-ready
    """
    rule_ids = list(REGISTRY)
    base = documentation_uri()
    return {
        "$schema": SARIF_SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {
                "name": "hydrocreep",
                "version": __version__,
                "rules": [_rule(rule, base) for rule in REGISTRY.values()],
            }},
            "invocations": [_invocation(report, rule_ids, notifications)],
            "results": results,
        }],
    }


def result(finding: Any, rule_ids: list[str]) -> dict[str, Any]:
    """A failure's SARIF result.

    Parameters
    ----------
    finding
        Finding, the failure
    rule_ids
        the rule ids, in the order of the log's rules

    Returns
    -------
    result : dict[str, Any]
        dict, the SARIF result
    """
    return _result(finding, rule_ids)


def absent_results(report: JudgeReport, rule_ids: list[str]) -> list[dict[str, Any]]:
    """The baseline's failures this run no longer has (fixed, or their point gone), as SARIF
    results in state ``absent``.

    Parameters
    ----------
    report
        JudgeReport, the run
    rule_ids
        the rule ids, in the order of the log's rules

    Returns
    -------
    results : list[dict[str, Any]]
        list of SARIF results
    """
    adoption = report.adoption
    if adoption is None or adoption.baseline is None:
        return []
    results = []
    for old in adoption.baseline.fixed:
        rule = "creep" if old.verdict == "creeps" else _VERDICT_RULE.get(old.verdict, "low-margin")
        results.append({
            "ruleId": rule, "ruleIndex": rule_ids.index(rule), "level": "none", "kind": "pass",
            "message": {"text": printable(f"{old.design} / {old.point}: fixed since the baseline "
                                          f"({old.verdict} there)")},
            "locations": [{"physicalLocation": {"artifactLocation": {"uri": file_uri_reference(old.file)}}}],
            "baselineState": "absent",
        })
    return results


_VERDICT_RULE = {"creeps": "creep", "no-breakaway": "no-breakaway", "unstable": "unstable",
                 "invalid-friction": "invalid-friction"}


def render_sarif(report: JudgeReport) -> str:
    """The report as SARIF text (:func:`sarif_document`).

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    text : str
        the SARIF log, with a final newline
    """
    return json_text(sarif_document(report))

"""``judge --format github``: GitHub Actions workflow commands and a job summary.

Each failing point becomes ``::error file=F,line=L,title=T::message`` at the line of its
operating point, so the failure shows on the pull request's diff; a waived one ``::notice``, an
unused waiver and each note (cavitation, differing fidelities) ``::warning``; each file's tables
are a log group. GitHub shows 10 annotations of a kind per step: above that a notice says that
the job summary has them all. With ``$GITHUB_STEP_SUMMARY`` set, a Markdown table of all
points is appended to the job summary. Every line of output is kept from reading as a command
(:mod:`hydrocreep.report.workflow_log`).
"""

from __future__ import annotations

from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.gate.rules import failure_rule_ids
from hydrocreep.report.display import significant
from hydrocreep.report.findings import findings
from hydrocreep.report.unit_systems import convert, flow_text, unit_of
from hydrocreep.specfile.safe_text import markdown_code, markdown_text, printable

__all__ = ["escape_data", "escape_property", "markdown_summary", "render_github"]


def escape_data(text: str) -> str:
    """Escape a workflow command's message (GitHub's own rules: %, CR, LF; other controls as
    escapes, so that nothing from a spec reaches the log raw; and a backslash inside ``##[``,
    the older command prefix the runner looks for anywhere in a line).

    Parameters
    ----------
    text
        the message

    Returns
    -------
    text : str
        the message escaped
    """
    escaped = printable(text, keep_newlines=True).replace("\t", " ").replace("%", "%25")
    return escaped.replace("\r", "%0D").replace("\n", "%0A").replace("##[", "##\\[")


def escape_property(text: str) -> str:
    """Escape a workflow command's property value (additionally ':' and ',').

    Parameters
    ----------
    text
        the property's value

    Returns
    -------
    text : str
        the value escaped
    """
    return escape_data(text).replace(":", "%3A").replace(",", "%2C")


#: Annotations of one kind GitHub shows for a step; the rest are dropped from the run's page.
ANNOTATIONS_SHOWN = 10


def _command(kind: str, file: str, line: int | None, title: str, message: str) -> str:
    properties = [f"file={escape_property(file)}"]
    if line is not None:
        properties.append(f"line={line}")
    properties.append(f"title={escape_property(title)}")
    return f"::{kind} {','.join(properties)}::{escape_data(message)}"


def render_github(report: JudgeReport) -> str:
    """The workflow commands of a report: ``::error`` for each failure that fails the run,
    ``::notice`` for a waived one, ``::warning`` for an unused waiver and for the notes
    (cavitation, differing fidelities, a gate that does not apply), each kind as the rule's
    severity in the run says (an ``info`` a ``::notice``, an ignored rule none); above
    :data:`ANNOTATIONS_SHOWN` of a kind, a notice that the job summary has them all.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    text : str
        the workflow commands, a line each
    """
    from hydrocreep.report.adoption_text import waived_text
    from hydrocreep.report.findings import notes

    lines = []
    counts = {"error": 0, "warning": 0}
    for finding in findings(report):
        if finding.level == "note" and finding.waiver is None and finding.severity != "info":
            continue  # a known failure no worse than the baseline: in the summary, not on the diff
        kind = {"error": "error", "warning": "warning", "note": "notice"}[finding.level]
        message = finding.message
        title = finding.title
        if finding.waiver is not None:
            title, message = f"{finding.title} (waived)", f"{waived_text(finding.waiver)}; {finding.message}"
        counts[kind] = counts.get(kind, 0) + 1
        lines.append(_command(kind, finding.file, finding.line, title, message))
    for note in notes(report):
        kind = {"error": "error", "warning": "warning", "note": "notice"}[note.level]
        counts[kind] = counts.get(kind, 0) + 1
        lines.append(_command(kind, note.file, note.line, note.title, note.message))
    for kind in ("error", "warning"):
        if counts[kind] > ANNOTATIONS_SHOWN:
            message = (f"{counts[kind]} {kind}s: GitHub shows only {ANNOTATIONS_SHOWN} {kind} annotations of a step; "
                       "the job summary lists them all")
            lines.append(f"::notice title=hydrocreep::{escape_data(message)}")
    return "\n".join(lines) + ("\n" if lines else "")


def _cell(text: str) -> str:
    """A table cell of our own text (numbers, verdicts)."""
    return text.replace("|", "\\|").replace("\n", " ")


def markdown_summary(report: JudgeReport) -> str:
    """A Markdown report: a line of totals, a table of every point, and the spec problems.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    text : str
        the Markdown
    """
    failed, points = report.failed_count, report.point_count
    status = "passed" if report.passed else "failed"
    adoption = report.adoption
    waived, known = adoption.accepted_counts(report) if adoption is not None else (0, 0)
    below = adoption.below_error_count(report) if adoption is not None else 0
    accepted = ((f", {waived} waived" if waived else "") + (f", {known} known from the baseline" if known else "")
                + (f", {below} failed below error (severity)" if below else ""))
    failed -= below
    out = [
        f"## hydrocreep judge: {status}",
        "",
        f"{len(report.designs)} design(s), {points} point(s): {points - report.failed_count} passed, "
        f"{failed - waived - known} "
        f"failed{accepted}"
        + (f"; {len({p.file for p in report.problems})} input(s) could not be judged" if report.problems else ""),
        "",
    ]
    if report.designs:
        out += [
            (f"| design | point | δ [{unit_of('rad')}] | P_A [{unit_of('Pa')}] | Q_B [{unit_of('m^3/s')}] | ζ | Z | "
             f"Z₀ | margin | verdict | ω_L [{unit_of('rad/s')}] | Q_BL [{unit_of('m^3/s')}] | gate |"),
            "|---|---|--:|--:|--:|--:|--:|--:|--:|---|--:|--:|---|",
        ]
        for design in report.designs:
            a = design.assessment
            for index, point in enumerate(design.loaded.spec.operating_points):
                names = [markdown_text(design.loaded.spec.name), markdown_text(point.name)]
                cells = [
                    significant(convert(point.swash_angle, "rad")), significant(convert(point.supply_pressure, "Pa")),
                    significant(convert(float(design.load_flows[index]), "m^3/s")),
                    significant(float(a.damping_ratio[index])),
                    significant(float(a.creep_index[index])), significant(float(a.creep_threshold[index])),
                    significant(design.margin_of(index), 3), design.verdict_of(index),
                    significant(convert(float(a.lowest_stable_speed[index]), "rad/s")),
                    flow_text(float(a.lowest_stable_flow[index])),
                    _gate_cell(report, design, index),
                ]
                out.append("| " + " | ".join([*names, *(_cell(c) for c in cells)]) + " |")
        out.append("")
    if report.problems:
        out += ["### Problems in the input", ""]
        out += [f"- {markdown_code(str(problem))}" for problem in report.problems]
        out.append("")
    return "\n".join(out) + "\n"


def _gate_cell(report: JudgeReport, design: DesignJudgement, index: int) -> str:
    """✅ pass, ❌ fail with the rules the point breaks (``❌ fail: creep, cannot-start``), or ⚠️ waived /
    known for a failure the run accepts."""
    adoption = report.adoption
    if design.passed[index]:
        return "✅ pass"
    if adoption is not None and adoption.waived_point(design, index):
        return "⚠️ waived"
    if adoption is not None and adoption.below_error(design, index):
        return "⚠️ below error"
    if adoption is not None and adoption.known_at(design, index):
        return "⚠️ known"
    return "❌ fail: " + ", ".join(failure_rule_ids(design, index))   # the rules it breaks, as the CI formats name them

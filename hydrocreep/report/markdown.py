"""``judge --format markdown``: the result for a pull-request comment or ``$GITHUB_STEP_SUMMARY``.

Against a baseline, a table of what changed: the new and worse failures (which fail the gate),
the known ones that moved, the fixed ones and the points no longer judged; without one, the full
table of every point (:func:`hydrocreep.report.github.markdown_summary`). Both end with the
waived points and what the run did not check. Names from a spec are Markdown-escaped.
"""

from __future__ import annotations

from hydrocreep.gate.results import JudgeReport
from hydrocreep.report.display import significant
from hydrocreep.specfile.safe_text import markdown_code, markdown_text

__all__ = ["render_markdown"]


def render_markdown(report: JudgeReport) -> str:
    """The report as Markdown (:func:`~hydrocreep.report.github.markdown_summary`), with the section against the baseline where there is one.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    text : str
        the Markdown
    """
    from hydrocreep.report.github import markdown_summary

    adoption = report.adoption
    if adoption is None or adoption.baseline is None:
        return markdown_summary(report) + _closing(report)
    return _changes(report) + _closing(report)


def _margin(value: float | None) -> str:
    return "–" if value is None else significant(value, 3)


def _changes(report: JudgeReport) -> str:
    adoption = report.adoption
    comparison = adoption.baseline
    status = "passed" if report.passed else "failed"
    rows = []
    for design in report.designs:
        for index, point in enumerate(design.loaded.spec.operating_points):
            change = comparison.changes.get((design.loaded.path, index))
            if change is None or change.state == "unchanged":
                continue
            margin = design.margin_of(index)
            old = change.old.margin if change.old is not None else None
            moved = "–" if change.margin_change is None else f"{100 * change.margin_change:+.3g} %"
            gate = "❌ fails" if adoption.blocks(design, index) else (
                "✅ passes" if design.passed[index] else "⚠️ warning" if adoption.below_error(design, index)
                else "⚠️ accepted")
            rows.append([markdown_text(design.loaded.spec.name), markdown_text(point.name), change.state,
                         _margin(old), _margin(margin), moved, design.verdict_of(index), gate])
    for old in comparison.absent:
        rows.append([markdown_text(old.design), markdown_text(old.point), "absent", _margin(old.margin), "–", "–",
                     "–", "fixed" if not old.passed else "–"])
    waived, known = adoption.accepted_counts(report)
    points = adoption.blocking_points(report)
    others = report.blocking_count - points   # notes made errors, unused waivers made errors
    out = [
        f"## hydrocreep judge against the baseline: {status}",
        "",
        (f"{report.point_count} point(s): {points} failure(s) new or worse, "
         f"{len(comparison.fixed)} fixed, "
         f"{known} known and no worse, {waived} waived (baseline {markdown_code(comparison.path)}, "
         f"ratchet {comparison.ratchet:g})"
         + (f"; {len(comparison.not_judged)} point(s) of the baseline in files not judged in this run"
            if comparison.not_judged else "")
         + (f"; {others} other finding(s) that fail the run (notes made errors, unused waivers with "
            "--strict-waivers)" if others else "")),
        "",
    ]
    if rows:
        out += ["| design | point | change | margin before | margin now | margin change | verdict | gate |",
                "|---|---|---|--:|--:|--:|---|---|"]
        out += ["| " + " | ".join(row) + " |" for row in rows]
    else:
        out.append("No point changed against the baseline.")
    out.append("")
    if report.problems:
        out += ["### Problems in the input", "", *(f"- {markdown_code(str(p))}" for p in report.problems), ""]
    return "\n".join(out) + "\n"


def _closing(report: JudgeReport) -> str:
    """The waived rules (and by which rules their point still fails), the unused waivers, each
    point's switch-on under a first-order supply and what was not checked."""
    from hydrocreep.report.adoption_text import still_fails_text, unused_waiver_text, waived_text
    from hydrocreep.report.not_checked import not_checked
    from hydrocreep.report.switch_on import switch_on_text

    out: list[str] = []
    adoption = report.adoption
    if adoption is not None and adoption.waived:
        out += ["### Waived", ""]
        for design in report.designs:
            for index in range(len(design.passed)):
                still = still_fails_text(adoption.unwaived_rules(design, index))
                out += [f"- {markdown_text(f'{w.design} / {w.point}: {waived_text(w)}{still}')}"
                        for w in adoption.waivers_at(design, index)]
        out.append("")
    if adoption is not None and adoption.unused and not adoption.severities.ignored("unused-waiver"):
        out += ["### Unused waivers", ""]
        out += [f"- {markdown_text(f'{u.design}: {unused_waiver_text(u)}')}" for u in adoption.unused]
        out.append("")
    switched = [f"- {markdown_text(f'{design.loaded.spec.name} / {point.name}: {switch_on_text(found)}')}"
                for design in report.designs
                for point, found in zip(design.loaded.spec.operating_points, design.switch_on)]
    if switched:
        out += ["### Switch-on (the spec's first-order supply)", "", *switched, ""]
    sentences = not_checked(report)
    if sentences:
        out += ["### Not checked", "", *(f"- {markdown_text(sentence)}" for sentence in sentences), ""]
    if adoption is not None and adoption.config is not None:
        out += [f"Config: {markdown_code(adoption.config.describe())}", ""]
    return "\n".join(out) + ("\n" if out else "")

"""``judge --format text``: a rich table per design, a summary line, problems last on stderr."""

from __future__ import annotations

import math

from rich.console import Console
from rich.table import Table
from rich.text import Text

from hydrocreep.assessment import Verdict
from hydrocreep.judge import DesignJudgement, JudgeReport
from hydrocreep.report.display import degrees, litres_per_minute, megapascal, rpm, significant
from hydrocreep.report.safe_text import printable

__all__ = ["VERDICT_STYLE", "design_table", "render_text", "render_problems", "summary_line"]

VERDICT_STYLE: dict[Verdict, str] = {
    Verdict.STABLE: "green",
    Verdict.CREEPS: "bold red",
    Verdict.NO_BREAKAWAY: "magenta",
    Verdict.UNSTABLE: "bold red",
    Verdict.INVALID_FRICTION: "yellow",
}


_HEADERS = ("point", "δ\n[deg]", "P_A\n[MPa]", "Q_B\n[L/min]", "ζ", "ω₀\n[rpm]", "Z", "Z₀",
            "margin\nZ/Z₀", "verdict", "ω_L\n[rpm]", "Q_BL\n[L/min]", "gate")
_LEFT = {"point", "verdict", "gate"}


def _flow_text(flow: float) -> str:
    """Lowest stable flow; a negative value means the leakage alone keeps the rotor stable."""
    if math.isfinite(flow) and flow <= 0.0:
        return "0 (any)"
    return significant(litres_per_minute(flow))


def design_table(design: DesignJudgement, only_failures: bool = False) -> Table:
    """The table of one design's operating points (or of those failing the gate)."""
    loaded, a = design.loaded, design.assessment
    table = Table(
        title=Text.assemble(printable(loaded.spec.name), ("  " + printable(loaded.path), "dim")),
        title_justify="left",
        caption=f"gate: stable with margin >= {design.min_margin:g}",
        caption_justify="left",
    )
    for header in _HEADERS:
        table.add_column(Text(header), justify="left" if header in _LEFT else "right")
    for index, point in enumerate(loaded.spec.operating_points):
        verdict = a.verdict(index)
        passed = bool(design.passed[index])
        if only_failures and passed:
            continue
        table.add_row(
            Text(printable(point.name)),
            significant(degrees(point.swash_angle)),
            significant(megapascal(point.supply_pressure)),
            significant(litres_per_minute(point.load_flow)),
            significant(float(a.damping_ratio[index])),
            significant(rpm(float(a.steady_speed[index]))),
            significant(float(a.creep_index[index])),
            significant(float(a.creep_threshold[index])),
            significant(float(a.margin[index]), 3),
            Text(verdict.value, style=VERDICT_STYLE[verdict]),
            significant(rpm(float(a.lowest_stable_speed[index]))),
            _flow_text(float(a.lowest_stable_flow[index])),
            Text("pass", style="green") if passed else Text("FAIL", style="bold red"),
        )
    return table


def summary_line(report: JudgeReport) -> Text:
    counts = report.verdict_counts()
    failed = report.failed_count
    points = report.point_count
    line = Text()
    line.append(f"{len(report.designs)} design(s), {points} point(s): ")
    line.append(f"{points - failed} passed", style="green")
    line.append(", ")
    line.append(f"{failed} failed", style="bold red" if failed else "")
    details = [f"{count} {verdict.value}" for verdict, count in counts.items() if count and verdict is not Verdict.STABLE]
    if details:
        line.append(f" ({', '.join(details)})")
    invalid = len({p.file for p in report.problems})
    if invalid:
        line.append("; ")
        line.append(f"{invalid} input(s) could not be judged", style="bold red")
    return line


def render_text(report: JudgeReport, out: Console, err: Console, quiet: bool = False) -> None:
    """Tables and summary to ``out``; the problem list, last, to ``err``.

    ``quiet`` shows only the failing points, and nothing but the summary when all passed.
    """
    notes: dict[int, list[str]] = {}
    for design, index, message in report.warnings():
        if not (quiet and design.passed[index]):
            notes.setdefault(id(design), []).append(
                f"note: {printable(design.loaded.spec.operating_points[index].name)}: {message}")
    for design in report.designs:
        if quiet and design.all_passed:
            continue
        out.print(design_table(design, only_failures=quiet))
        for note in notes.get(id(design), []):
            out.print(Text(note, style="dim"), soft_wrap=True)
        out.print()
    out.print(summary_line(report))
    render_problems(report, err)


def render_problems(report: JudgeReport, err: Console) -> None:
    """The files left out of the folders, then the list of spec problems, one per line,
    ``file:line: field: message``."""
    for path, why in report.skipped:
        err.print(Text(f"note: skipped {printable(path)} ({why})", style="dim"), soft_wrap=True)
    if report.problems:
        err.print(Text(f"{len(report.problems)} problem(s) in the input:", style="bold red"))
        for problem in report.problems:
            err.print(Text(printable(str(problem))), soft_wrap=True)

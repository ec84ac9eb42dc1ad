"""``judge --format text``: a rich table per design, a summary line, problems last on stderr."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from rich.console import Console
from rich.measure import Measurement
from rich.table import Table
from rich.text import Text

from hydrocreep.assessment import Verdict
from hydrocreep.judging import DesignJudgement, JudgeReport
from hydrocreep.report.display import degrees, litres_per_minute, megapascal, rpm, significant
from hydrocreep.report.findings import cavitation_note
from hydrocreep.report.safe_text import printable

__all__ = ["VERDICT_STYLE", "COLUMNS", "design_table", "design_tables", "render_text", "render_problems", "summary_line"]

VERDICT_STYLE: dict[Verdict, str] = {
    Verdict.STABLE: "green",
    Verdict.CREEPS: "bold red",
    Verdict.NO_BREAKAWAY: "magenta",
    Verdict.UNSTABLE: "bold red",
    Verdict.INVALID_FRICTION: "yellow",
}


# The columns of a design's table: (header, left-aligned, cell of a point).
_Column = tuple[str, bool, Callable[[DesignJudgement, int], "str | Text"]]


def _point_name(design: DesignJudgement, index: int) -> Text:
    return Text(printable(design.loaded.spec.operating_points[index].name))


def _verdict(design: DesignJudgement, index: int) -> Text:
    verdict = design.assessment.verdict(index)
    return Text(verdict.value, style=VERDICT_STYLE[verdict])


def _gate(design: DesignJudgement, index: int) -> Text:
    return Text("pass", style="green") if design.passed[index] else Text("FAIL", style="bold red")


def _quantity(name: str, convert: Callable[[float], float] = float, digits: int = 4) -> Callable[[DesignJudgement, int], str]:
    return lambda design, index: significant(convert(float(getattr(design.assessment, name)[index])), digits)


def _input(name: str, convert: Callable[[float], float]) -> Callable[[DesignJudgement, int], str]:
    return lambda design, index: significant(convert(getattr(design.loaded.spec.operating_points[index], name)))


COLUMNS: dict[str, _Column] = {
    "point": ("point", True, _point_name),
    "delta": ("δ\n[deg]", False, _input("swash_angle", degrees)),
    "P_A": ("P_A\n[MPa]", False, _input("supply_pressure", megapascal)),
    "Q_B": ("Q_B\n[L/min]", False, _input("load_flow", litres_per_minute)),
    "zeta": ("ζ", False, _quantity("damping_ratio")),
    "omega_0": ("ω₀\n[rpm]", False, _quantity("steady_speed", rpm)),
    "Z": ("Z", False, _quantity("creep_index")),
    "Z0": ("Z₀", False, _quantity("creep_threshold")),
    "margin": ("margin\nZ/Z₀", False, _quantity("margin", digits=3)),
    "verdict": ("verdict", True, _verdict),
    "omega_L": ("ω_L\n[rpm]", False, _quantity("lowest_stable_speed", rpm)),
    "Q_BL": ("Q_BL\n[L/min]", False, lambda design, index: _flow_text(float(design.assessment.lowest_stable_flow[index]))),
    "gate": ("gate", True, _gate),
}

#: Layouts from the widest to the narrowest: one table; two tables side by side in content
#: (the operating point and its verdict, then the numbers behind it); one block per point.
#: The first that fits the console is used, so that no number or verdict is ever cut.
_LAYOUTS: tuple[tuple[tuple[str, ...], ...], ...] = (
    (tuple(COLUMNS),),
    (("point", "delta", "P_A", "Q_B", "omega_0", "verdict", "gate"),
     ("point", "zeta", "Z", "Z0", "margin", "omega_L", "Q_BL")),
)


def _flow_text(flow: float) -> str:
    """Lowest stable flow; a negative value means the leakage alone keeps the rotor stable."""
    if math.isfinite(flow) and flow <= 0.0:
        return "0 (any)"
    return significant(litres_per_minute(flow))


def _rows(design: DesignJudgement, only_failures: bool) -> list[int]:
    return [index for index in range(len(design.passed)) if not (only_failures and design.passed[index])]


def _table(design: DesignJudgement, keys: tuple[str, ...], rows: list[int], title: bool, caption: bool) -> Table:
    loaded = design.loaded
    table = Table(
        title=Text.assemble(printable(loaded.spec.name), ("  " + printable(loaded.path), "dim")) if title else None,
        title_justify="left",
        caption=f"gate: stable with margin >= {design.min_margin:g}" if caption else None,
        caption_justify="left",
    )
    for key in keys:
        header, left, _ = COLUMNS[key]
        table.add_column(Text(header), justify="left" if left else "right", no_wrap=key != "point")
    for index in rows:
        table.add_row(*(COLUMNS[key][2](design, index) for key in keys))
    return table


def _blocks(design: DesignJudgement, rows: list[int]) -> list[Any]:
    """One small table per point: quantity and value, for the narrowest consoles."""
    loaded = design.loaded
    out: list[Any] = [Text.assemble(printable(loaded.spec.name), ("  " + printable(loaded.path), "dim"))]
    for index in rows:
        block = Table(show_header=False, title=Text.assemble(_point_name(design, index), ": ", _verdict(design, index),
                                                             ", ", _gate(design, index)), title_justify="left")
        block.add_column(no_wrap=True)
        block.add_column(justify="right", no_wrap=True)
        for key in ("delta", "P_A", "Q_B", "zeta", "omega_0", "Z", "Z0", "margin", "omega_L", "Q_BL"):
            header, _, cell = COLUMNS[key]
            block.add_row(header.replace("\n", " "), cell(design, index))
        out.append(block)
    out.append(Text(f"gate: stable with margin >= {design.min_margin:g}", style="dim"))
    return out


def design_tables(design: DesignJudgement, console: Console, only_failures: bool = False) -> list[Any]:
    """The renderables of one design's points (or of those failing the gate), in the widest
    layout that fits ``console`` without cutting a number or a verdict."""
    rows = _rows(design, only_failures)
    wide = console.options.update_width(1 << 20)
    for layout in _LAYOUTS:
        tables = [_table(design, keys, rows, title=k == 0, caption=k == len(layout) - 1) for k, keys in enumerate(layout)]
        if all(Measurement.get(console, wide, table).maximum <= console.width for table in tables):
            return tables
    return _blocks(design, rows)


def design_table(design: DesignJudgement, only_failures: bool = False) -> Table:
    """The one-table layout of a design's points (or of those failing the gate)."""
    return _table(design, _LAYOUTS[0][0], _rows(design, only_failures), title=True, caption=True)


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
    for design, index, pressure in report.cavitating_points():
        message = cavitation_note(pressure)
        if not (quiet and design.passed[index]):
            notes.setdefault(id(design), []).append(
                f"note: {printable(design.loaded.spec.operating_points[index].name)}: {message}")
    for design in report.designs:
        if quiet and design.all_passed:
            continue
        for renderable in design_tables(design, out, only_failures=quiet):
            out.print(renderable)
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

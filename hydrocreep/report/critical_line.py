"""Renderers of the critical line Z0(zeta) (Eq. 33, Fig. 8), with a design's points marked."""

from __future__ import annotations

from typing import Any

import numpy as np

from hydrocreep.gate.results import DesignJudgement
from hydrocreep.report.display import json_number, significant
from hydrocreep.report.envelope import render_envelope
from hydrocreep.report.tidy import column_name, csv_line
from hydrocreep.specfile.safe_text import printable

__all__ = ["RICH_ROWS", "LongTable", "critical_line_table", "design_marks", "render_critical_line_csv", "render_critical_line_json"]


def design_marks(design: DesignJudgement) -> list[dict[str, Any]]:
    """Each operating point as ``{point, damping_ratio, creep_index, creep_threshold, verdict}``.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec

    Returns
    -------
    marks : list[dict[str, Any]]
        list of dicts, one a point: its name, zeta (Eq. 16) [-], Z (Eq. 25) [-], Z0 (Eq. 33) [-] and verdict
    """
    a = design.assessment
    return [
        {"point": point.name, "damping_ratio": float(a.damping_ratio[k]), "creep_index": float(a.creep_index[k]),
         "creep_threshold": float(a.creep_threshold[k]), "verdict": a.verdict(k).value}
        for k, point in enumerate(design.loaded.spec.operating_points)
    ]


#: The critical line's quantities: all dimensionless (Eq. 33).
CRITICAL_LINE_UNITS: dict[str, str] = {"damping_ratio": "1", "creep_threshold": "1", "creep_index": "1"}


def render_critical_line_json(zeta: np.ndarray, threshold: np.ndarray, marks: list[dict[str, Any]]) -> str:
    """The critical line as hydrocreep's JSON document (command ``critical-line``).

    Parameters
    ----------
    zeta
        the damping ratios, [-], shape (rows,)
    threshold
        Z0 at each (Eq. 33), [-], shape (rows,)
    marks
        the points marked (:func:`design_marks`)

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    document = {
        "rows": [{"damping_ratio": float(z), "creep_threshold": float(t)} for z, t in zip(zeta, threshold)],
        "points": [{key: json_number(value) for key, value in mark.items()} for mark in marks],
    }
    return render_envelope("critical-line", CRITICAL_LINE_UNITS, document)


def render_critical_line_csv(zeta: np.ndarray, threshold: np.ndarray) -> str:
    """The table as CSV: ``damping_ratio [1]``, ``creep_threshold [1]``.

    Parameters
    ----------
    zeta
        the damping ratios, [-], shape (rows,)
    threshold
        Z0 at each (Eq. 33), [-], shape (rows,)

    Returns
    -------
    text : str
        the CSV table
    """
    from hydrocreep.report.decimals import decimal_columns

    rows = decimal_columns([np.ravel(zeta), np.ravel(threshold)])
    header = csv_line(column_name(name, CRITICAL_LINE_UNITS[name]) for name in ("damping_ratio", "creep_threshold"))
    return header + "".join(row + "\n" for row in rows)


def critical_line_renderables(zeta: np.ndarray, threshold: np.ndarray, marks: list[dict[str, Any]]) -> list[Any]:
    """What ``critical-line`` shows: the table, and a line per marked point.

    Parameters
    ----------
    zeta
        the damping ratios, [-], shape (rows,)
    threshold
        Z0 at each (Eq. 33), [-], shape (rows,)
    marks
        the points marked (:func:`design_marks`)

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    return [critical_line_table(zeta, threshold, marks)]


#: Rows up to which the table is laid out by rich itself; longer ones are drawn line by line
#: as rich draws them (rich takes about 0.5 ms a row, a million rows would take minutes).
RICH_ROWS = 1_000


def critical_line_table(zeta: np.ndarray, threshold: np.ndarray, marks: list[dict[str, Any]]) -> Any:
    """The table of Z0(zeta) (Eq. 33, Fig. 8), its title and caption, for the terminal.

    Parameters
    ----------
    zeta
        the damping ratios, [-], shape (rows,)
    threshold
        Z0 at each (Eq. 33), [-], shape (rows,)
    marks
        the points marked (:func:`design_marks`)

    Returns
    -------
    table : Any
        a rich renderable
    """
    from rich.console import Group
    from rich.table import Table
    from rich.text import Text

    title = Text("critical line Z₀(ζ) (Eq. 33, Fig. 8): the rotor creeps when Z < Z₀", style="bold")
    headers = ("ζ", "Z₀(ζ)")
    columns = ([significant(float(z), 5) for z in zeta], [significant(float(t), 6) for t in threshold])
    table: Any
    if len(columns[0]) > RICH_ROWS:
        table = LongTable(headers, columns)
    else:
        table = Table()
        for header in headers:
            table.add_column(Text(header), justify="right")
        for row in zip(*columns):
            table.add_row(*row)
    lines = [Text(f"{printable(m['point'])}: ζ = {significant(m['damping_ratio'])}, Z = {significant(m['creep_index'])}, "
                  f"Z₀ = {significant(m['creep_threshold'])}: {m['verdict']}") for m in marks]
    return Group(title, table, *lines)


class LongTable:
    """Columns of right-aligned cells, drawn as rich draws a default :class:`rich.table.Table`
    (heavy head, header in the theme's ``table.header`` style), in time linear in the rows: a
    line of text a row. On a console too narrow for it, rich's own table (which wraps) is used."""

    def __init__(self, headers: tuple[str, ...], columns: tuple[list[str], ...]) -> None:
        self.headers = headers
        self.columns = columns

    def __rich_console__(self, console: Any, options: Any) -> Any:
        from rich.cells import cell_len
        from rich.segment import Segment
        from rich.table import Table
        from rich.text import Text

        widths = [max(cell_len(header), max(map(len, column), default=0))
                  for header, column in zip(self.headers, self.columns)]
        if sum(widths) + 3 * len(widths) + 1 > options.max_width:
            table = Table()
            for header in self.headers:
                table.add_column(Text(header), justify="right")
            for row in zip(*self.columns):
                table.add_row(*row)
            yield table
            return

        def rule(left: str, line: str, middle: str, right: str) -> Segment:
            return Segment(left + middle.join(line * (width + 2) for width in widths) + right + "\n")

        yield rule("┏", "━", "┳", "┓")
        style = console.get_style("table.header")
        for k, (header, width) in enumerate(zip(self.headers, widths)):
            yield Segment("┃ " if k == 0 else " ┃ ")
            yield Segment(" " * (width - cell_len(header)) + header, style)
        yield Segment(" ┃\n")
        yield rule("┡", "━", "╇", "┩")
        for row in zip(*self.columns):  # a segment a line: rich splits a long one quadratically
            yield Segment("│ " + " │ ".join(cell.rjust(width) for cell, width in zip(row, widths)) + " │\n")
        yield rule("└", "─", "┴", "┘")

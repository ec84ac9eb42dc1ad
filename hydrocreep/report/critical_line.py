"""Renderers of the critical line Z0(zeta) (Eq. 33, Fig. 8), with a design's points marked."""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from hydrocreep.judging import DesignJudgement
from hydrocreep.report.display import json_number, significant
from hydrocreep.report.safe_text import printable

__all__ = ["design_marks", "render_critical_line_json", "render_critical_line_csv", "critical_line_table"]


def design_marks(design: DesignJudgement) -> list[dict[str, Any]]:
    """Each operating point as ``{point, damping_ratio, creep_index, creep_threshold, verdict}``."""
    a = design.assessment
    return [
        {"point": point.name, "damping_ratio": float(a.damping_ratio[k]), "creep_index": float(a.creep_index[k]),
         "creep_threshold": float(a.creep_threshold[k]), "verdict": a.verdict(k).value}
        for k, point in enumerate(design.loaded.spec.operating_points)
    ]


def render_critical_line_json(zeta: np.ndarray, threshold: np.ndarray, marks: list[dict[str, Any]]) -> str:
    document = {
        "rows": [{"damping_ratio": float(z), "creep_threshold": float(t)} for z, t in zip(zeta, threshold)],
        "points": [{key: json_number(value) for key, value in mark.items()} for mark in marks],
    }
    return json.dumps(document, indent=2) + "\n"


def render_critical_line_csv(zeta: np.ndarray, threshold: np.ndarray) -> str:
    from hydrocreep.report.decimals import decimal_columns

    rows = decimal_columns([np.ravel(zeta), np.ravel(threshold)])
    return "damping_ratio,creep_threshold\n" + "".join(row + "\n" for row in rows)


def critical_line_renderables(zeta: np.ndarray, threshold: np.ndarray, marks: list[dict[str, Any]]) -> list[Any]:
    """What ``critical-line`` shows: the table, and a line per marked point."""
    return [critical_line_table(zeta, threshold, marks)]


def critical_line_table(zeta: np.ndarray, threshold: np.ndarray, marks: list[dict[str, Any]]) -> Any:
    from rich.console import Group
    from rich.table import Table
    from rich.text import Text

    title = Text("critical line Z₀(ζ) (Eq. 33, Fig. 8): the rotor creeps when Z < Z₀", style="bold")
    table = Table()
    table.add_column(Text("ζ"), justify="right")
    table.add_column(Text("Z₀(ζ)"), justify="right")
    for z, t in zip(zeta, threshold):
        table.add_row(significant(float(z), 5), significant(float(t), 6))
    lines = [Text(f"{printable(m['point'])}: ζ = {significant(m['damping_ratio'])}, Z = {significant(m['creep_index'])}, "
                  f"Z₀ = {significant(m['creep_threshold'])}: {m['verdict']}") for m in marks]
    return Group(title, table, *lines)

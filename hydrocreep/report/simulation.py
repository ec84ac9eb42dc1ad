"""The summary table of a simulation."""

from __future__ import annotations

import json
import math
from typing import Any

from hydrocreep.report.display import megapascal, rpm, significant
from hydrocreep.report.safe_text import printable
from hydrocreep.simulation import SimulationRun, SimulationSummary

__all__ = ["summary_table", "render_simulation_json", "render_trace_csv"]


def render_trace_csv(run: SimulationRun) -> str:
    """The trace as CSV: t [s], omega [rad/s], P_B [Pa], state."""
    lines = ["t,omega,P_B,state"] + [f"{t!r},{w!r},{p!r},{k}" for t, w, p, k in
                                     zip(run.time.tolist(), run.speed.tolist(), run.pressure.tolist(), run.state)]
    return "\n".join(lines) + "\n"


def render_simulation_json(run: SimulationRun, design: str, point: str, trace: bool) -> str:
    """The summary (SI; null where a quantity does not apply), with the trace if asked."""
    document: dict[str, Any] = {"design": design, "point": point, "summary": run.summary.as_dict()}
    if trace:
        document["trace"] = {"t": run.time.tolist(), "omega": run.speed.tolist(), "P_B": run.pressure.tolist(),
                             "state": run.state.tolist()}
    return json.dumps(document, indent=2, allow_nan=False) + "\n"


def summary_table(summary: SimulationSummary, design: str, point: str) -> Any:
    from rich.table import Table
    from rich.text import Text

    def seconds(value: float) -> str:
        return "–" if not math.isfinite(value) else f"{significant(value * 1000)} ms"

    from rich.console import Group

    title = Text(f"{printable(design)}, point {printable(repr(point))}: {summary.model} model, cavitation {summary.cavitation}, "
                 f"{significant(summary.duration)} s after breakaway", style="bold")
    table = Table(show_header=False)
    table.add_column(style="bold")
    table.add_column(justify="right")
    style = "bold red" if summary.verdict == "creeps" else "green" if summary.verdict == "stable" else "magenta"
    rows = [
        ("verdict", Text(summary.verdict, style=style)),
        ("judge (closed form)", f"{summary.judge_verdict} ({'agrees' if summary.agrees_with_judge else 'differs'})"),
        ("steady speed", f"{significant(rpm(summary.steady_speed))} rpm"),
        ("peak speed", f"{significant(rpm(summary.peak_speed))} rpm"),
        ("overshoot", "–" if not math.isfinite(summary.overshoot) else f"{significant(summary.overshoot)} %"),
        ("peak time", seconds(summary.peak_time)),
        ("settling time (2%)", seconds(summary.settling_time)),
        ("stops", str(summary.stops)),
        ("creep period", seconds(summary.creep_period)),
        ("stick fraction", significant(summary.stick_fraction)),
        ("mean speed", f"{significant(rpm(summary.mean_speed))} rpm"),
        ("load-pressure swing", f"{significant(megapascal(summary.pressure_swing))} MPa"),
        ("lowest load pressure", f"{significant(megapascal(summary.min_load_pressure))} MPa"),
        ("time with P_B clamped at 0", seconds(summary.clamped_time)),
    ]
    for name, value in rows:
        table.add_row(name, value)
    return Group(title, table)

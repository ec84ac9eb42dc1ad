"""The summary table of a simulation."""

from __future__ import annotations

import json
import math
from typing import Any

from hydrocreep.report.display import json_number, megapascal, rpm, significant
from hydrocreep.report.safe_text import printable
from hydrocreep.simulation import SimulationNote, SimulationRun, SimulationSummary

__all__ = ["note_text", "summary_document", "summary_table", "simulation_renderables", "render_simulation_json",
           "render_trace_csv"]

_NOTES = {
    "load-drives-backwards": "at t = {time:.6g} s the load would drive the rotor backwards (torque {torque:.4g} N*m); "
                             "the model holds it at rest",
    "clamp-never-ends": "the rotor cannot reach the demanded flow: the load pressure stays at 0",
    "no-breakaway": "the supply cannot overcome the static friction: the rotor never starts",
    "linear-ignores-options": "the linear model ignores the spec's friction and load options",
    "linear-past-stop": "the speed reaches zero at t = {time:.6g} s; the linear model is not valid past it "
                        "(use the stick-slip model)",
    "cavitation-prevents-creep": "with the load pressure clamped at 0 (a load that yields its flow) the rotor does "
                                 "not creep, although the paper's linear model (the judge) says it does; a "
                                 "constant-flow load does not yield: --cavitation cavity conserves its flow",
    "cavity-never-refills": "the rotor cannot deliver the demanded flow at zero load pressure: the cavity the load "
                            "draws never refills",
    "settling-beyond-window": "the response has not provably settled within the simulated time (settling time "
                              "beyond the window); simulate longer to see it",
}


def note_text(note: SimulationNote) -> str:
    """A simulation's note in words."""
    return _NOTES[note.code].format(**dict(note.values))


def summary_document(summary: SimulationSummary) -> dict[str, Any]:
    """The summary as JSON-ready data (NaN and inf as None; notes as sentences)."""
    document = {name: json_number(getattr(summary, name)) for name in summary.__dataclass_fields__}
    document["warnings"] = [note_text(note) for note in summary.warnings]
    return document


def simulation_renderables(run: SimulationRun, design: str) -> list[Any]:
    """What ``simulate`` shows: the summary table and its notes."""
    return [summary_table(run.summary, design, run.point),
            *(f"note: {note_text(note)}" for note in run.summary.warnings)]


def render_trace_csv(run: SimulationRun) -> str:
    """The trace as CSV: t [s], omega [rad/s], P_B [Pa], state."""
    from hydrocreep.report.decimals import decimal_columns

    volume = run.cavity_volume if run.cavity_volume is not None else 0.0 * run.time
    numbers = decimal_columns([run.time, run.speed, run.pressure])
    cavities = decimal_columns([volume])
    return "t,omega,P_B,state,V_c\n" + "".join(f"{row},{state},{void}\n"
                                                for row, state, void in zip(numbers, run.state, cavities))


def render_simulation_json(run: SimulationRun, design: str, point: str, trace: bool) -> str:
    """The summary (SI; null where a quantity does not apply), with the trace if asked."""
    document: dict[str, Any] = {"design": design, "point": point, "summary": summary_document(run.summary)}
    if trace:
        document["trace"] = {"t": run.time.tolist(), "omega": run.speed.tolist(), "P_B": run.pressure.tolist(),
                             "state": run.state.tolist(),
                             "V_c": (run.cavity_volume if run.cavity_volume is not None else 0.0 * run.time).tolist()}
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
    rows: list[tuple[str, str | Text]] = [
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
        ("time with P_B held at 0", seconds(summary.clamped_time)),
        *([("largest cavity", f"{significant(summary.largest_cavity_volume * 1e6)} mL"),
           ("cavity refilled at", seconds(summary.cavity_refill_time) if math.isfinite(summary.cavity_refill_time)
            else "not within the window")]
          if summary.largest_cavity_volume > 0 else []),
        *([("rotor angle at breakaway", f"{significant(math.degrees(summary.start_angle))} deg")]
          if math.isfinite(summary.start_angle) else []),
    ]
    for name, value in rows:
        table.add_row(name, value)
    return Group(title, table)

"""The summary table of a simulation."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from hydrocreep.report.display import json_number, significant, with_unit, zero_within
from hydrocreep.report.envelope import render_envelope
from hydrocreep.report.tidy import column_name, csv_line
from hydrocreep.report.unit_systems import amount, convert, convert_column, current, quantity_text, unit_of
from hydrocreep.specfile.safe_text import printable
from hydrocreep.studies.simulate import SimulationNote, SimulationRun, SimulationSummary
from hydrocreep.studies.supply import SupplyStart

if TYPE_CHECKING:
    from hydrocreep.studies.rig import RunComparison

__all__ = [
    "SIMULATION_UNITS",
    "iter_simulation_json",
    "iter_trace_csv",
    "note_text",
    "render_simulation_json",
    "render_trace_csv",
    "simulation_renderables",
    "summary_document",
    "summary_table",
]

_NOTES = {
    "load-drives-backwards": "at t = {time:.6g} s the load would drive the rotor backwards (torque {torque}); "
                             "the model holds it at rest",
    "clamp-never-ends": "the rotor cannot reach the demanded flow: the load pressure stays at 0",
    "no-breakaway": "the supply cannot overcome the static friction: the rotor never starts",
    "linear-ignores-options": "the linear model ignores the spec's friction and load options",
    "linear-past-stop": "the speed reaches zero at t = {time:.6g} s; the linear model is not valid past it "
                        "(use the stick-slip model)",
    "linear-below-floor": "the linear model takes the load pressure down to {pressure:.4g} Pa, where the oil "
                          "cavitates at 0: it is outside its range there, and the load's cavitation model does "
                          "not apply to it (use the stick-slip model)",
    "cavitation-prevents-creep": "with the load pressure clamped at 0 (a load that yields its flow) the rotor does "
                                 "not creep, although the paper's linear model (the judge) says it does; a "
                                 "constant-flow load does not yield: --cavitation cavity conserves its flow",
    "cavity-never-refills": "the rotor cannot deliver the demanded flow at zero load pressure: the cavity the load "
                            "draws never refills",
    "settling-beyond-window": "the response has not provably settled within the simulated time (settling time "
                              "beyond the window); simulate longer to see it",
    "decided-beyond-window": "no stop within the simulated time, which ends before the start-up is decided: the "
                             "verdict is the exact engine's over the start-up's own horizon, as judge finds it "
                             "(simulate longer to see it)",
    "stalled": "at t = {time:.6g} s the stuck rotor's load pressure fell to 0 at rotor angle {angle:.4g} deg, "
               "where the pistons facing port A cannot break it away even at zero load pressure: it stays at rest "
               "to the end of the run (the load draws a void meanwhile)",
    "throttle-stalled": "at t = {time:.6g} s the stuck rotor's load pressure fell to 0 at rotor angle {angle:.4g} deg, "
                        "where the pistons facing port A cannot break it away even at zero load pressure: it stays "
                        "at rest to the end of the run (the throttle passes nothing at zero load pressure), so the "
                        "steady speed is 0 and the overshoot is not given",
    "relative-to-tank": "every load pressure here is relative to the tank pressure P_T = {tank_pressure:.6g} Pa "
                        "(the oil cavitates at -P_T: docs/derivations.md, section 24)",
    "supply-on-numerical-engine": "the measured supply runs on the numerical engine (DOP853, its events located): "
                                  "the exact engine's closed forms hold for a constant supply pressure only",
    "supply-differs-from-point": "the measured supply ends at {measured:.6g} Pa, more than {agrees:g} % from the point's "
                                 "supply pressure {point:.6g} Pa: the run is simulated under the measured supply, "
                                 "the judge's verdict beside it is the point's",
    "no-breakaway-under-supply": "the rotor did not break away within the simulated time: up to its end the "
                                 "measured supply pressure did not overcome the static friction (a P_A - b P_B = "
                                 "2 pi T_s was not met; a longer --duration, up to the run's last sample, may reach it)",
    "first-order-supply": "P_A rises from the tank's pressure to the point's as a first-order lag (supply."
                          "time_constant {time_constant:.6g} s), the rotor at rest from t = 0; "
                          "it breaks away at t = {breakaway_time:.6g} s, on the exact engine "
                          "(docs/derivations.md, section 25). The judge's verdict beside it is that of a restart "
                          "at the set pressure, which every stop after the rise repeats",
    "breaks-away-after-window": "the rotor is still at rest at the end of the {duration:.6g} s simulated: the rising "
                                "supply breaks it away at t = {breakaway_time:.6g} s; simulate longer to see its "
                                "start-up (no peak, overshoot or verdict of a start-up is given)",
    "start-up-metrics-not-given": "a run from the steady state or with load changes has no start-up: its peak, "
                                  "settling, creep period, mean speed, stick fraction and pressure swing are not "
                                  "given; each load change's lowest speed and stops are given instead",
}


def note_text(note: SimulationNote) -> str:
    """A simulation's note in words, its torque in the system in force.

    Parameters
    ----------
    note
        SimulationNote, the note (SI)

    Returns
    -------
    text : str
        the sentence
    """
    values: dict[str, Any] = dict(note.values)
    if "torque" in values:
        values["torque"] = amount(float(values["torque"]), "N*m")
    return _NOTES[note.code].format(**values)


def summary_document(summary: SimulationSummary) -> dict[str, Any]:
    """The summary as JSON-ready data (NaN and inf as None; notes as sentences).

    Parameters
    ----------
    summary
        SimulationSummary, the run's summary (SI)

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    document = {name: json_number(getattr(summary, name)) for name in summary.__dataclass_fields__
                if name not in ("load_changes", "supply")}
    document["warnings"] = [note_text(note) for note in summary.warnings]
    document["load_changes"] = [{"time": time, "load_flow": flow, "over": over, "lowest_speed": json_number(lowest),
                                 "stops": stops} for time, flow, lowest, stops, over in summary.load_changes]
    return document


def load_change_lines(summary: SimulationSummary) -> list[str]:
    """Each load change of the run: when, to which flow (over which ramp time), the lowest speed
    after it and the stops.

    Parameters
    ----------
    summary
        SimulationSummary, the run's summary (SI)

    Returns
    -------
    lines : list[str]
        list of sentences
    """
    lines = []
    changes = summary.load_changes
    for k, (time, flow, lowest, stops, over) in enumerate(changes):
        # the window of a change ends where the next starts: what happens in it is the rotor's
        # answer to every change so far, which a close next change shares
        until = (f"until the next change at {significant(changes[k + 1][0] * 1000)} ms" if k + 1 < len(changes)
                 else "until the end of the run")
        outcome = (f"the rotor stops {stops} time(s)" if stops else
                   f"it keeps turning, at {quantity_text(lowest, 'rad/s')} at the lowest")
        change = (f"load ramp at {significant(time * 1000)} ms over {significant(over * 1000)} ms" if over > 0 else
                  f"load step at {significant(time * 1000)} ms")
        lines.append(f"{change} to {quantity_text(flow, 'm^3/s')}, {until}: {outcome}")
    return lines


def supply_line(supply: SupplyStart) -> str:
    """Where a run's supply pressure came from, its time axis, its start and its breakaway.

    Parameters
    ----------
    supply
        SupplyStart, the measured supply the run was driven by (SI)

    Returns
    -------
    line : str
        the sentence, pressures in the system in force, times in s and ms
    """
    rest = (f"the run's P_B there, {quantity_text(supply.rest_pressure, 'Pa')}" if supply.measured
            else "P_B at the tank's pressure, 0")
    broke = (f"it broke away at {significant(supply.breakaway_time * 1000)} ms"
             if math.isfinite(supply.breakaway_time) else "it did not break away within the run")
    return (f"supply: P_A measured, from {printable(supply.file)} ({quantity_text(supply.lowest_pressure, 'Pa')} to "
            f"{quantity_text(supply.highest_pressure, 'Pa')}, linear between its samples); t = 0 is its first sample "
            f"(t = {significant(supply.first_time)} s in the file), the rotor at rest with {rest}; {broke}")


def supply_document(supply: SupplyStart) -> dict[str, Any]:
    """The measured supply of a run as JSON-ready data (SI; the breakaway time null where none).

    Parameters
    ----------
    supply
        SupplyStart, the measured supply the run was driven by (SI)

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready: times [s], pressures [Pa]
    """
    return {"file": supply.file, "time_origin": "first sample", "first_sample_time": supply.first_time,
            "end": supply.end, "lowest_supply_pressure": supply.lowest_pressure,
            "highest_supply_pressure": supply.highest_pressure, "rest_load_pressure": supply.rest_pressure,
            "rest_load_pressure_measured": supply.measured, "breakaway_time": json_number(supply.breakaway_time)}


def simulation_renderables(run: SimulationRun, design: str) -> list[Any]:
    """What ``simulate`` shows: the summary table, the measured supply and its notes.

    Parameters
    ----------
    run
        SimulationRun, the simulation (SI)
    design
        the design's name

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    supplied = [] if run.summary.supply is None else [supply_line(run.summary.supply)]
    return [summary_table(run.summary, design, run.point), *supplied, *load_change_lines(run.summary),
            *(f"note: {note_text(note)}" for note in run.summary.warnings)]


#: The SI unit of each quantity of a simulation's document: the summary's, the trace's columns
#: (t, omega, P_B, V_c) and those of a comparison with a measured run.
SIMULATION_UNITS: dict[str, str] = {
    "duration": "s", "steady_speed": "rad/s", "peak_speed": "rad/s", "overshoot": "1", "peak_time": "s",
    "settling_time": "s", "stops": "1", "creep_period": "s", "stick_fraction": "1", "mean_speed": "rad/s",
    "pressure_swing": "Pa", "min_load_pressure": "Pa", "clamped_time": "s", "start_angle": "rad",
    "largest_cavity_volume": "m^3", "cavity_refill_time": "s",
    "time": "s", "load_flow": "m^3/s", "over": "s", "lowest_speed": "rad/s",   # each of load_changes
    "t": "s", "omega": "rad/s", "P_B": "Pa", "V_c": "m^3",
    "breakaway_time": "s", "rms_speed": "rad/s", "peak_speed_error": "rad/s", "rms_load_pressure": "Pa",
    "measured_peak_speed": "rad/s", "simulated_peak_speed": "rad/s", "measured_peak_time": "s",
    "simulated_peak_time": "s", "measured_stops": "1", "simulated_stops": "1", "measured_creep_period": "s",
    "simulated_creep_period": "s",
    "steady_from": "s", "measured_steady_speed": "rad/s", "simulated_steady_speed": "rad/s", "steady_speed_error": "1",
    "measured_first_peak_speed": "rad/s", "simulated_first_peak_speed": "rad/s", "first_peak_speed_error": "1",
    "measured_first_peak_time": "s", "simulated_first_peak_time": "s", "first_peak_time_error": "1",
    "creep_period_error": "1", "start_up_until": "s", "rms_speed_start_up": "rad/s",
    **{f"{side}_{port}_flow": "m^3/s" for side in ("measured", "model") for port in ("supply", "load", "tank")},
    "implied_leakage": "m^3/s", "model_leakage": "m^3/s", "unaccounted_flow": "m^3/s",
}

#: The units of a measured supply's quantities (``supply``, only in a run under one; its
#: ``breakaway_time`` is the comparison's unit already).
SUPPLY_UNITS: dict[str, str] = {"first_sample_time": "s", "end": "s", "lowest_supply_pressure": "Pa",
                                "highest_supply_pressure": "Pa", "rest_load_pressure": "Pa"}

#: The trace's columns: (key, its column in words, SI unit; None: a word).
_TRACE_COLUMNS = (("t", "time", "s"), ("omega", "speed", "rad/s"), ("P_B", "load_pressure", "Pa"),
                  ("state", "state", None), ("V_c", "cavity_volume", "m^3"))


#: Samples of a CSV trace written together: the text of a sample and its pieces on the way
#: (its decimals, its row) take some 500 bytes at once, so a chunk of the trace's 65,536 held
#: 35 MB more than this one's (the same bytes, at the same speed).
_CSV_CHUNK = 1 << 14


def render_trace_csv(run: SimulationRun, units: str = "si") -> str:
    """The trace as CSV, one row a sample, each column named by its quantity and its unit in the
    system ``units`` (SI unless named): ``time [s]``, ``speed [rad/s]``, ``load_pressure [Pa]``,
    ``state``, ``cavity_volume [m^3]``.

    Parameters
    ----------
    run
        SimulationRun, the simulation (SI)
    units
        the unit system, ``si``, ``engineering`` or ``imperial``

    Returns
    -------
    text : str
        the CSV table
    """
    return "".join(iter_trace_csv(run, units))


def iter_trace_csv(run: SimulationRun, units: str = "si") -> Iterator[str]:
    """:func:`render_trace_csv` in pieces, the samples written as they are made, a chunk at a time
    (:meth:`~hydrocreep.studies.simulate.SimulationRun.trace_chunks`): what is held meanwhile
    does not grow with the trace.

    Parameters
    ----------
    run
        SimulationRun, the simulation (SI)
    units
        the unit system, ``si``, ``engineering`` or ``imperial``

    Yields
    ------
    text : str
        the CSV's next piece
    """
    from hydrocreep.report.decimals import decimal_columns

    yield csv_line(column_name(name, unit if unit is None else unit_of(unit, units)) for _, name, unit in _TRACE_COLUMNS)
    for part in run.trace_chunks(_CSV_CHUNK):
        numbers = decimal_columns([convert_column(part.time, "s", units), convert_column(part.speed, "rad/s", units),
                                   convert_column(part.load_pressure, "Pa", units)])
        cavities = decimal_columns([convert_column(part.cavity_volume, "m^3", units)])
        yield "".join(f"{row},{state},{void}\n" for row, state, void in zip(numbers, part.phase, cavities))


def render_simulation_json(run: SimulationRun, design: str, point: str, trace: bool,
                           comparison: RunComparison | None = None) -> str:
    """The summary (SI; null where a quantity does not apply), with the trace if asked and the
    comparison with a measured run if there is one.

    Parameters
    ----------
    run
        SimulationRun, the simulation (SI)
    design
        the design's name
    point
        the operating point's name
    trace
        whether the trace is included
    comparison
        RunComparison with a measured run, or None

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    return "".join(iter_simulation_json(run, design, point, trace, comparison))


#: Stands for a column of the trace in the document until the column is written in its place.
_COLUMN_MARK = "trace column"


def iter_simulation_json(run: SimulationRun, design: str, point: str, trace: bool,
                         comparison: RunComparison | None = None) -> Iterator[str]:
    """:func:`render_simulation_json` in pieces: the document with each column of the trace
    written in its place a chunk at a time, in the layout of the whole document (two spaces
    an indent, a value a line), so that the text never holds the whole trace.

    Parameters
    ----------
    run
        SimulationRun, the simulation (SI)
    design
        the design's name
    point
        the operating point's name
    trace
        whether the trace is included
    comparison
        RunComparison with a measured run, or None

    Yields
    ------
    text : str
        the document's next piece
    """
    document: dict[str, Any] = {"design": design, "point": point, "summary": summary_document(run.summary)}
    if run.summary.supply is not None:
        document["supply"] = supply_document(run.summary.supply)
    if trace:
        document["trace"] = {key: _COLUMN_MARK for key, _, _ in _TRACE_COLUMNS}
    if comparison is not None:
        from hydrocreep.report.rig import comparison_document

        document["comparison"] = comparison_document(comparison)
    units = SIMULATION_UNITS if run.summary.supply is None else {**SIMULATION_UNITS, **SUPPLY_UNITS}
    text = render_envelope("simulate", units, document)
    if not trace:
        yield text
        return
    done, after = 0, text.index('\n  "trace": {')
    for key, name, _ in _TRACE_COLUMNS:
        place = after = text.index(f'"{key}": "{_COLUMN_MARK}"', after)
        yield text[done:place] + f'"{key}": '
        yield from _json_column(run, name)
        done = place + len(f'"{key}": "{_COLUMN_MARK}"')
    yield text[done:]


def _json_column(run: SimulationRun, name: str) -> Iterator[str]:
    """One column of the trace as the JSON list the document has at its depth (``[]`` if empty),
    made a chunk at a time (:meth:`~hydrocreep.studies.simulate.SimulationRun.column_chunks`), each
    column alone in its turn: the columns follow one another in the document, and holding the
    others' numbers until their turn held the whole trace."""
    import orjson

    if run.samples.time.size == 0:
        yield "[]"
        return
    separator = "[\n      "
    for values in run.column_chunks("phase" if name == "state" else name):   # numbers, or a phase's word
        yield separator + orjson.dumps(values.tolist()).decode("ascii")[1:-1].replace(",", ",\n      ")
        separator = ",\n      "
    yield "\n    ]"


def _judge_comparison(summary: SimulationSummary) -> str:
    """The closed form's start-up verdict beside the run's, or why they are not compared: a
    run from the steady state or with load changes has no start-up to judge."""
    if summary.steady_start or summary.load_changes:
        return "not compared (this run has no start-up)"
    return f"{summary.judge_verdict} ({'agrees' if summary.agrees_with_judge else 'differs'})"


def _cavity_text(volume: float) -> str:
    """A cavity's volume [m^3]: in mL in engineering units (a cavity holds millilitres, not
    litres), else in the system's unit of volume."""
    if current() == "engineering":
        return f"{significant(volume * 1e6)} mL"
    return f"{significant(convert(volume, 'm^3'))} {unit_of('m^3')}"


def summary_table(summary: SimulationSummary, design: str, point: str) -> Any:
    """The summary of a run as a table: its start, stops, troughs, cavities and the rest, in the system in force.

    Parameters
    ----------
    summary
        SimulationSummary, the run's summary (SI)
    design
        the design's name
    point
        the operating point's name

    Returns
    -------
    table : Any
        a rich Table
    """
    from rich.table import Table
    from rich.text import Text

    def seconds(value: float) -> str:
        return "–" if not math.isfinite(value) else f"{significant(value * 1000)} ms"

    from rich.console import Group

    title = Text(f"{printable(design)}, point {printable(repr(point))}: {summary.model} model, cavitation {summary.cavitation}, "
                 f"{significant(summary.duration)} s "
                 + ("from the steady state" if summary.steady_start else
                    "from the supply run's first sample" if summary.supply is not None else
                    "from the supply's switch-on" if any(n.code == "first-order-supply" for n in summary.warnings)
                    else "at rest" if summary.verdict == "no-breakaway" and summary.peak_speed == 0.0
                    else "after breakaway"),
                 style="bold")
    table = Table(show_header=False)
    table.add_column(style="bold")
    table.add_column(justify="right")
    style = "bold red" if summary.verdict == "creeps" else "green" if summary.verdict == "stable" else "magenta"
    # the lowest pressure of a swing within rounding of 0 is 0 (a run without a swing shows what it has)
    swing = summary.pressure_swing if math.isfinite(summary.pressure_swing) else 0.0
    lowest_pressure = zero_within(summary.min_load_pressure, swing)
    rows: list[tuple[str, str | Text]] = [
        ("verdict", Text(summary.verdict, style=style)),
        ("judge's verdict", _judge_comparison(summary)),
        ("steady speed", quantity_text(summary.steady_speed, "rad/s")),
        ("largest peak", quantity_text(summary.peak_speed, "rad/s")),
        ("overshoot", with_unit(100 * summary.overshoot, "%")),
        ("largest peak first at", seconds(summary.peak_time)),
        ("settling time (2%)", seconds(summary.settling_time)),
        ("stops", str(summary.stops)),
        ("creep period", seconds(summary.creep_period)),
        ("stick fraction", significant(summary.stick_fraction)),
        ("mean speed", quantity_text(summary.mean_speed, "rad/s")),
        ("load-pressure swing", quantity_text(summary.pressure_swing, "Pa")),
        ("lowest load pressure", quantity_text(lowest_pressure, "Pa")),
        ("time with P_B held at 0", seconds(summary.clamped_time)),
        *([("largest cavity", _cavity_text(summary.largest_cavity_volume)),
           ("cavity refilled at", seconds(summary.cavity_refill_time) if math.isfinite(summary.cavity_refill_time)
            else "not within the window")]
          if summary.largest_cavity_volume > 0 else []),
        *([("rotor angle at breakaway", quantity_text(summary.start_angle, "rad"))]
          if math.isfinite(summary.start_angle) else []),
    ]
    for name, value in rows:
        table.add_row(name, value)
    return Group(title, table)

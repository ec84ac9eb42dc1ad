"""Measured start-ups from a test rig: reading them, and comparing them with the model.

A run is a CSV as a data-acquisition system exports it: optional comment lines (``#``), a
header whose columns carry units in brackets (``t [s]``, ``speed [rpm]``, optionally
``P_B [MPa]``, ``P_A [bar]`` and the three ports' flows ``Q_A``, ``Q_B``, ``Q_T [L/min]``), values separated by commas, semicolons or tabs (found from the
header by the standard library's ``csv.Sniffer``; with semicolons or tabs a decimal comma is
read too), cells optionally in double quotes. Every row has as many cells as the header. Units
are read as the spec reads them. Everything returned is SI. A run may be at most
:data:`MAX_RUN_BYTES` long.

The time axis starts at breakaway (t = 0, the rotor at rest) unless told otherwise: a given
breakaway time is subtracted; ``auto`` finds it from the speed leaving zero by fitting a
quadratic to the first rise and taking its root, so that neither the noise level nor the
curvature of the start-up biases the instant (a threshold crossing would be late by the time
the rotor takes to reach the threshold).
"""

from __future__ import annotations

import array
import csv
import dataclasses
import io
import math
import os
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError
from hydrocreep.model.supply import SupplyTrace
from hydrocreep.specfile.numbers import number_problem
from hydrocreep.specfile.problems import SpecError, SpecProblem
from hydrocreep.specfile.yaml_source import TextKind

__all__ = [
    "MAX_RUN_BYTES",
    "MIN_SAMPLES",
    "SEPARATORS",
    "FlowComparison",
    "MeasuredRun",
    "MeasuredSupply",
    "RunComparison",
    "StartUpMetrics",
    "compare_flows",
    "compare_run",
    "comparison_duration",
    "detect_breakaway",
    "first_peak",
    "point_inputs",
    "read_run",
    "read_run_from_first_sample",
    "read_run_list",
    "read_supply",
    "sampled_start_up",
    "start_up_metrics",
]

FloatArray = NDArray[np.float64]

#: Fewest samples a run may have: a start-up needs a few points per swing to be compared.
MIN_SAMPLES = 10
#: Largest run file [bytes]: a data-acquisition export of 60 s at 10 kHz with three channels is
#: about 15 MB (0.6 million samples, read in seconds with about 130 MB of memory); this allows
#: four times that.
MAX_RUN_BYTES = 64 * 1024 * 1024
#: The column separators a run may use, found from its header.
SEPARATORS = ",;\t"
RUN_TEXT = TextKind("run", "a CSV run", MAX_RUN_BYTES)
RUN_LIST_TEXT = TextKind("list of runs", "a YAML list of runs")

# Column names a rig may use, by the quantity they hold (compared in lower case).
_ALIASES = {
    "time": ("t", "time"),
    "speed": ("speed", "omega", "n", "w", "rotor speed"),
    "load_pressure": ("p_b", "pb", "load pressure", "p_load"),
    "supply_pressure": ("p_a", "pa", "supply pressure", "p_supply"),
    "tank_pressure": ("p_t", "pt", "tank pressure", "p_tank"),
    "supply_flow": ("q_a", "qa", "supply flow"),
    "load_flow": ("q_b", "qb", "load flow"),
    "tank_flow": ("q_t", "qt", "tank flow"),
}
_DIMENSION = {"time": "time", "speed": "angular speed", "load_pressure": "pressure", "supply_pressure": "pressure",
              "tank_pressure": "pressure", "supply_flow": "volume flow", "load_flow": "volume flow",
              "tank_flow": "volume flow"}
#: ``{quantity: (column index, scale, offset)}``: a column's SI value is cell * scale + offset
#: (the offset is a temperature's in degC or degF, else 0).
Columns = dict[str, tuple[int, float, float]]
_HEADER_CELL = re.compile(r"^\s*(?P<name>[^\[\]]*?)\s*\[(?P<unit>[^\[\]]+)\]\s*$")


@dataclass(frozen=True)
class MeasuredRun:
    """One measured start-up, SI, its time axis from breakaway (the samples before it left out).

    Attributes
    ----------
    file
        the CSV as named
    point
        the spec's operating point the run was made at (None until named)
    time
        [s] from breakaway
    speed
        [rad/s]
    load_pressure, supply_pressure
        [Pa], None where not measured
    breakaway_time
        [s] on the file's own time axis
    tank_pressure
        [Pa] at port T, None where not measured
    supply_flow, load_flow, tank_flow
        Q_A into port A, Q_B out of port B to the load, Q_T out
        of port T to the tank (negative where T draws from it), [m^3/s]; None where not measured
    from_first_sample
        whether ``time`` runs from the first sample instead (a simulation from rest under a
        rising supply), ``breakaway_time`` then being that sample's time on the file's axis
    """

    file: str
    point: str | None
    time: FloatArray
    speed: FloatArray
    load_pressure: FloatArray | None
    supply_pressure: FloatArray | None
    breakaway_time: float
    tank_pressure: FloatArray | None = None
    supply_flow: FloatArray | None = None
    load_flow: FloatArray | None = None
    tank_flow: FloatArray | None = None
    from_first_sample: bool = False


def read_run(path: str | os.PathLike[str], point: str | None = None, breakaway_time: float | str | None = None,
             *, whole: bool = False) -> MeasuredRun:
    """Read a measured run (see the module's docstring). ``breakaway_time`` is None (the file's
    t = 0), a time [s] on the file's axis, or ``"auto"``; ``whole`` keeps every sample on the
    file's own time axis (the samples before the breakaway too: ``hydrocreep breakaway`` reads
    the port pressures there), with the breakaway found as asked. Raises :class:`SpecError`
    naming the file and line of what is wrong.

    Parameters
    ----------
    path
        the run's CSV
    point
        the name of the spec's operating point the run was made at, or None
    breakaway_time
        None (the file's t = 0), the breakaway's time on the file's axis [s], or ``"auto"``
    whole
        whether every sample is kept, on the file's own time axis

    Returns
    -------
    run : MeasuredRun
        the run, SI
    """
    from hydrocreep.specfile.yaml_source import read_text

    name = os.fspath(path)
    text = read_text(name, RUN_TEXT)

    def problem(line: int | None, message: str) -> SpecError:
        return SpecError([SpecProblem(name, line, "", message)])

    rows = _rows(text)
    header_line, header = next(rows, (None, ""))
    if header_line is None:
        raise problem(None, "holds no header and no samples")
    dialect = _dialect(header)
    cells = next(csv.reader([header], dialect))
    columns = _columns(cells, header_line, problem)
    for required in ("time", "speed"):
        if required not in columns:
            raise problem(header_line, f"no {required} column; the header needs e.g. "
                          f"'{'t [s]' if required == 'time' else 'speed [rpm]'}'")
    numbers, lines = _samples(rows, dialect, len(cells), columns, problem)
    if lines.size < MIN_SAMPLES:
        raise problem(None, f"{lines.size} samples; a run needs at least {MIN_SAMPLES}")
    data = dict(zip(columns, numbers))
    time = data["time"]
    step = np.diff(time)
    if np.any(step <= 0):
        bad = int(np.nonzero(step <= 0)[0][0]) + 1
        raise problem(int(lines[bad]), "time does not increase here")
    if breakaway_time == "auto":
        try:
            start = detect_breakaway(time, data["speed"])
        except InputError as error:
            raise problem(None, str(error)) from None
    elif breakaway_time is None:
        start = 0.0
    else:
        start = float(breakaway_time)
    keep = np.ones(time.shape, dtype=bool) if whole else time >= start
    if np.count_nonzero(keep) < MIN_SAMPLES:
        raise problem(None, f"fewer than {MIN_SAMPLES} samples after the breakaway at t = {start:.6g} s")

    def column(key: str) -> FloatArray | None:
        return data[key][keep] if key in data else None

    return MeasuredRun(name, point, time[keep] - (0.0 if whole else start), data["speed"][keep],
                       column("load_pressure"), column("supply_pressure"), start, column("tank_pressure"),
                       column("supply_flow"), column("load_flow"), column("tank_flow"))


@dataclass(frozen=True)
class MeasuredSupply:
    """A run's supply pressure P_A(t), SI, its time axis from the run's first sample (t = 0).

    Attributes
    ----------
    file
        the CSV as named
    trace
        P_A at the samples (:class:`~hydrocreep.model.supply.SupplyTrace`)
    first_time
        the first sample's time on the file's own axis [s]
    load_pressure
        P_B at the first sample [Pa], None where the run does not measure it
    """

    file: str
    trace: SupplyTrace
    first_time: float
    load_pressure: float | None


#: Vacuum as a gauge pressure [Pa] (one standard atmosphere below it): a measured supply below it
#: is refused.
_VACUUM = -101_325.0

def read_supply(path: str | os.PathLike[str]) -> MeasuredSupply:
    """The supply pressure of a run (see the module's docstring: a ``P_A``/``supply_pressure``
    column with its unit, beside ``t``; a speed column is not needed), at least two samples with
    increasing times. Raises :class:`SpecError` naming the file and line of what is wrong.

    Parameters
    ----------
    path
        the run's CSV

    Returns
    -------
    supply : MeasuredSupply
        P_A(t) [Pa] from the run's first sample (t = 0)
    """
    from hydrocreep.specfile.yaml_source import read_text

    name = os.fspath(path)

    def problem(line: int | None, message: str) -> SpecError:
        return SpecError([SpecProblem(name, line, "", message)])

    rows = _rows(read_text(name, RUN_TEXT))
    header_line, header = next(rows, (None, ""))
    if header_line is None:
        raise problem(None, "holds no header and no samples")
    dialect = _dialect(header)
    cells = next(csv.reader([header], dialect))
    columns = _columns(cells, header_line, problem)
    for required, example in (("time", "t [s]"), ("supply_pressure", "P_A [MPa]")):
        if required not in columns:
            raise problem(header_line, f"no {required} column; a supply trace's header needs e.g. '{example}'")
    numbers, lines = _samples(rows, dialect, len(cells), columns, problem)
    if lines.size < 2:
        raise problem(None, f"{lines.size} sample(s); a supply trace needs at least 2")
    data = dict(zip(columns, numbers))
    time = data["time"]
    step = np.diff(time)
    if np.any(step <= 0):
        bad = int(np.nonzero(step <= 0)[0][0]) + 1
        raise problem(int(lines[bad]), "time does not increase here")
    below = np.nonzero(data["supply_pressure"] < _VACUUM)[0]
    if below.size:   # a gauge reading below vacuum is a sign or offset error of the record, not a pump's
        raise problem(int(lines[below[0]]), f"a supply pressure of {data['supply_pressure'][below[0]] / 1e6:.6g} MPa, "
                      f"below vacuum ({_VACUUM / 1e6:.6g} MPa gauge): no pump gives it; is the column's sign or offset "
                      "wrong?")
    pressure = data.get("load_pressure")
    return MeasuredSupply(name, SupplyTrace.of(time - time[0], data["supply_pressure"]), float(time[0]),
                          None if pressure is None else float(pressure[0]))


def read_run_from_first_sample(path: str | os.PathLike[str], point: str | None = None) -> MeasuredRun:
    """A run (:func:`read_run`) on the time axis of a supply trace: t = 0 at its first sample,
    every sample kept (``breakaway_time`` is then that sample's time on the file's axis).

    Parameters
    ----------
    path
        the run's CSV
    point
        the name of the spec's operating point the run was made at, or None

    Returns
    -------
    run : MeasuredRun
        the run, SI, its time [s] from its first sample
    """
    run = read_run(path, point, whole=True)
    first = float(run.time[0])
    return dataclasses.replace(run, time=run.time - first, breakaway_time=first, from_first_sample=True)


def _rows(text: str) -> Iterator[tuple[int, str]]:
    """``(line number, line)`` of the lines that are neither blank nor a ``#`` comment."""
    for number, line in enumerate(io.StringIO(text), start=1):
        stripped = line.strip()
        if stripped and stripped[0] != "#":
            yield number, line


def _dialect(header: str) -> type[csv.Dialect]:
    """The CSV dialect of a run, sniffed from its header among comma, semicolon and tab (the
    header holds no decimal commas, so its separator is unambiguous); quotes as in RFC 4180."""
    try:
        found = csv.Sniffer().sniff(header, delimiters=SEPARATORS)
        separator = found.delimiter
    except csv.Error:  # one column: the missing column is reported by name
        separator = next((c for c in SEPARATORS if c in header), ",")

    class Run(csv.excel):
        delimiter = separator
        skipinitialspace = True

    return Run


def _samples(rows: Iterator[tuple[int, str]], dialect: type[csv.Dialect], width: int,
             columns: Columns, problem: Any) -> tuple[list[FloatArray], NDArray[np.int64]]:
    """The columns of the samples, SI, and the line of each sample. A row must have as many
    cells as the header: a decimal comma under a comma-separated header (``50,896,3``) would
    otherwise be read as other numbers."""
    decimal_comma = dialect.delimiter != ","
    lines = array.array("q")

    def text() -> Iterator[str]:
        for number, line in rows:
            lines.append(number)
            yield line

    picks = [(index, scale, offset, array.array("d")) for index, scale, offset in columns.values()]
    for count, cells in enumerate(csv.reader(text(), dialect), start=1):
        if len(cells) != width:
            hint = (" (a decimal comma under a comma-separated header? write 50.896, or separate the columns with "
                    "semicolons)") if not decimal_comma and len(cells) > width else ""
            raise problem(lines[-1], f"{len(cells)} values where the header has {width} columns{hint}")
        if len(lines) != count:
            raise problem(lines[count - 1], "a quoted value spans lines; a sample is one line")
        for index, scale, offset, target in picks:
            cell = cells[index]
            if "_" in cell or not cell.isascii():   # what float() reads but the spec's grammar does not
                raise problem(lines[-1], number_problem(cell.strip()[:20]) or f"{cell.strip()[:20]!r} is not a number")
            try:
                value = float(cell.replace(",", ".") if decimal_comma else cell)
            except ValueError:
                raise problem(lines[-1], f"{cell.strip()[:20]!r} is not a number") from None
            if not math.isfinite(value):
                raise problem(lines[-1], f"{cell.strip()[:20]!r} is not a finite number")
            target.append(value * scale + offset)
    return ([np.frombuffer(target, dtype=np.float64).copy() for _, _, _, target in picks],
            np.frombuffer(lines, dtype=np.int64).copy())


def read_run_list(path: str | os.PathLike[str]) -> list[tuple[str, str | None, float | str | None]]:
    """A YAML list of runs, ``runs: [{file: a.csv, point: low-flow, breakaway_time: auto}]``
    (files relative to the list; ``breakaway_time`` a time with its unit or ``auto``), as
    ``(file, point, breakaway)``; read with the spec's safe loader and its located messages.

    Parameters
    ----------
    path
        the YAML list

    Returns
    -------
    runs : list[tuple[str, str | None, float | str | None]]
        list of ``(file, point, breakaway)``: the CSV's path, the operating point's name or None, and
        the breakaway time [s], ``"auto"`` or None, as :func:`read_run` takes them
    """
    from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity
    from hydrocreep.specfile.yaml_source import parse_yaml, read_text

    name = os.fspath(path)
    data, source = parse_yaml(read_text(name, RUN_LIST_TEXT), name)

    def problem(where: tuple[str | int, ...], message: str) -> SpecError:
        return SpecError([SpecProblem(name, source.line_of(where), ".".join(map(str, where)), message)])

    entries = data.get("runs") if isinstance(data, dict) else None
    if not isinstance(entries, list) or not entries:
        raise problem(("runs",), "expected a list of runs: runs: [{file: run.csv, point: NAME}]")
    found = []
    for index, entry in enumerate(entries):
        where = ("runs", index)
        if not isinstance(entry, dict) or not isinstance(entry.get("file"), str):
            raise problem(where, "each run needs 'file' (a CSV, relative to this list)")
        unknown = set(entry) - {"file", "point", "breakaway_time"}
        if unknown:
            raise problem(where, f"unknown key {sorted(unknown)[0]!r} (known: file, point, breakaway_time)")
        point = entry.get("point")
        breakaway = entry.get("breakaway_time")
        if breakaway is not None and breakaway != "auto":
            try:
                breakaway = parse_quantity(breakaway, DIMENSIONS["time"])
            except UnitError as error:
                raise problem((*where, "breakaway_time"), str(error)) from None
        found.append((os.path.join(os.path.dirname(name), entry["file"]), None if point is None else str(point), breakaway))
    return found


def _columns(cells: list[str], line: int, problem: Callable[[int, str], Exception],
             aliases: dict[str, tuple[str, ...]] = _ALIASES, dimensions: dict[str, str] = _DIMENSION) -> Columns:
    """The :data:`Columns` of a header's cells: each cell named as one of ``aliases``' quantities
    (compared in lower case), its unit one of the quantity's dimension (``dimensions``)."""
    from hydrocreep.specfile.units import DIMENSIONS, UnitError, unit_conversion

    found: Columns = {}
    for index, cell in enumerate(cells):
        match = _HEADER_CELL.match(cell)
        bare = cell.strip().lower()
        known = next((key for key, names in aliases.items() if (match and match.group("name").strip().lower() in names)
                      or bare in names), None)
        if known is None:
            continue
        if match is None:
            raise problem(line, f"column {cell.strip()!r} has no unit; write it as '{cell.strip()} [unit]'")
        unit = match.group("unit").strip()
        try:
            scale, offset = unit_conversion(unit, DIMENSIONS[dimensions[known]])
        except UnitError as error:
            raise problem(line, f"column {cell.strip()!r}: {error}") from None
        if known in found:
            raise problem(line, f"two {known} columns")
        found[known] = (index, scale, offset)
    return found


def detect_breakaway(time: FloatArray, speed: FloatArray) -> float:
    """The instant the speed leaves zero [s]: the root of a quadratic fitted to the first rise
    (from where the speed clears the noise of the resting rotor to a third of the first peak),
    bounded by the last sample at rest and the first moving one.

    The noise is estimated from the start of the record, where the rotor rests; the quadratic
    follows the start-up's curvature, so the root is not late by the time to a threshold. A
    rise too fast for the samples (a step from rest to full speed) puts the root outside the
    samples that bound it; the bound is taken then, never an instant before the record.
    Raises :class:`InputError` when the record has no resting start or never moves.

    Parameters
    ----------
    time
        the samples' times, increasing, [s]
    speed
        the rotor speed at the samples, [rad/s]

    Returns
    -------
    breakaway : float
        the instant the speed leaves zero, on the axis of ``time``, [s]
    """
    peak_index = int(np.argmax(speed))
    peak = float(speed[peak_index])
    head = speed[: max(5, len(speed) // 20)]
    rest = float(np.median(head))
    noise = 1.4826 * float(np.median(np.abs(head - rest))) + 1e-12 * abs(peak)
    rising = np.nonzero(speed[: peak_index + 1] > 5 * noise + rest)[0]
    if peak <= 0 or rising.size == 0:
        raise InputError("cannot find the breakaway: the speed never leaves zero")
    first = int(rising[0])
    resting = np.nonzero(speed[:first] <= rest + noise)[0]
    if resting.size == 0 or abs(rest) > 0.05 * peak:  # a resting level of 5 % of the peak is no sensor offset
        raise InputError("cannot find the breakaway: the record starts with the rotor already turning; give "
                         "the breakaway time")
    earliest, latest = float(time[int(resting[-1])]), float(time[first])
    window = np.nonzero((np.arange(len(speed)) >= first) & (np.arange(len(speed)) <= peak_index)
                        & (speed <= peak / 3))[0]
    if window.size < 3:
        window = np.arange(first, min(first + 3, len(speed)))
    if window.size < 3:
        return earliest
    c2, c1, c0 = np.polyfit(time[window], speed[window], 2)
    roots = np.roots([c2, c1, c0])
    real = roots[np.isreal(roots)].real
    before = real[real <= latest + 1e-12]
    if before.size == 0:
        return earliest
    return min(max(float(before.max()), earliest), latest)


#: The share of a run, at its end, over which its steady speed is averaged (the paper's "stable
#: rotating speed", Table 4; for a creeping run, its mean speed there).
STEADY_WINDOW = 0.2
#: The prominence a first peak needs, a fraction of the speed's range over the run: a swing of
#: the noise is no peak (3 rpm of noise on a start-up to 600 rpm is 0.5 %).
PEAK_PROMINENCE = 0.05


@dataclass(frozen=True)
class StartUpMetrics:
    """The paper's comparison of a start-up with the rig (Sec. III.C, Tables 4 and 5), SI; each
    error is a fraction, ``(simulated - measured) / measured``.

    ``steady_from`` [s after breakaway] starts the window of :data:`STEADY_WINDOW` the steady
    speeds are averaged over; the first peak is the first local maximum of the speed with a
    prominence of :data:`PEAK_PROMINENCE` (NaN where the speed rises without an overshoot, as
    the paper's measured runs do); ``start_up_until`` [s] ends the start-up window, the
    measured run's first restart (its first creep cycle) or its end, over which
    ``rms_speed_start_up`` [rad/s] is taken: after a first stop a small error in the creep
    period drifts the phase of every later cycle, and the RMS over them measures that drift."""

    steady_from: float
    measured_steady_speed: float
    simulated_steady_speed: float
    steady_speed_error: float
    measured_first_peak_speed: float
    simulated_first_peak_speed: float
    first_peak_speed_error: float
    measured_first_peak_time: float
    simulated_first_peak_time: float
    first_peak_time_error: float
    creep_period_error: float
    start_up_until: float
    rms_speed_start_up: float


def first_peak(time: FloatArray, speed: FloatArray) -> tuple[float, float]:
    """``(time [s], speed [rad/s])`` of the first local maximum of ``speed`` whose prominence is at
    least :data:`PEAK_PROMINENCE` of its range (``scipy.signal.find_peaks``); NaN where none is.

    Parameters
    ----------
    time
        the samples' times, [s]
    speed
        the rotor speed at the samples, [rad/s]

    Returns
    -------
    peak_time : float
        the first peak's time, [s]; NaN where there is none
    peak_speed : float
        the first peak's speed, [rad/s]; NaN where there is none
    """
    from scipy.signal import find_peaks

    span = float(np.max(speed) - np.min(speed))
    peaks, _ = find_peaks(speed, prominence=PEAK_PROMINENCE * span if span > 0 else 1.0)
    if peaks.size == 0:
        return math.nan, math.nan
    return float(time[peaks[0]]), float(speed[peaks[0]])


def _error(simulated: float, measured: float) -> float:
    """``(simulated - measured) / measured``, NaN where the measured value is 0 or NaN."""
    return (simulated - measured) / measured if measured != 0 and math.isfinite(measured) else math.nan


def start_up_metrics(run: MeasuredRun, time: FloatArray, speed: FloatArray, simulated_at_samples: FloatArray,
                     creep_periods: tuple[float, float]) -> StartUpMetrics:
    """:class:`StartUpMetrics` of ``run`` against the simulated trace (``time`` [s], ``speed``
    [rad/s], covering the run) and the simulated speed at the run's samples; ``creep_periods``
    (measured, simulated) [s].

    Parameters
    ----------
    run
        MeasuredRun, the measured start-up
    time
        the simulated trace's times, covering the run, [s]
    speed
        the simulated speed at ``time``, [rad/s]
    simulated_at_samples
        the simulated speed at the run's samples, [rad/s]
    creep_periods
        ``(measured, simulated)`` mean times between restarts, [s] (NaN where fewer than two)

    Returns
    -------
    metrics : StartUpMetrics
        the paper's comparison (Sec. III.C, Tables 4 and 5), SI; errors as fractions, [-]
    """
    length = float(run.time[-1])
    steady_from = (1.0 - STEADY_WINDOW) * length
    dense = time <= length
    measured_steady = float(np.mean(run.speed[run.time >= steady_from]))
    inside = dense & (time >= steady_from)
    simulated_steady = float(np.mean(speed[inside])) if np.any(inside) else float(np.interp(length, time, speed))
    measured_time, measured_peak = first_peak(run.time, run.speed)
    simulated_time, simulated_peak = first_peak(time[dense], speed[dense])
    level = 0.02 * max(float(np.max(run.speed)), 1e-12)
    until = _first_restart(run.time, run.speed, level)
    window = run.time <= until
    rms = float(np.sqrt(np.mean((run.speed[window] - simulated_at_samples[window]) ** 2)))
    return StartUpMetrics(steady_from, measured_steady, simulated_steady, _error(simulated_steady, measured_steady),
                          measured_peak, simulated_peak, _error(simulated_peak, measured_peak), measured_time,
                          simulated_time, _error(simulated_time, measured_time),
                          _error(creep_periods[1], creep_periods[0]), until, rms)


def sampled_start_up(run: MeasuredRun, simulated: FloatArray) -> StartUpMetrics:
    """:class:`StartUpMetrics` of ``run`` against a simulated speed [rad/s] at its own samples (a
    fit's, at the fitted values), the stops counted at 2 % of the measured peak as in
    :func:`compare_run`.

    Parameters
    ----------
    run
        MeasuredRun, the measured start-up
    simulated
        the simulated speed at the run's samples, [rad/s]

    Returns
    -------
    metrics : StartUpMetrics
        the paper's comparison (Sec. III.C, Tables 4 and 5), SI; errors as fractions, [-]
    """
    level = 0.02 * max(float(np.max(run.speed)), 1e-12)
    periods = (_stops(run.time, run.speed, level)[1], _stops(run.time, simulated, level)[1])
    return start_up_metrics(run, run.time, simulated, simulated, periods)


def _first_restart(time: FloatArray, speed: FloatArray, level: float) -> float:
    """The time [s] the speed first rises above ``level`` again after falling below it (the end
    of the first creep cycle), else the run's end."""
    above = speed > level
    falls = np.nonzero(above[:-1] & ~above[1:])[0]
    if falls.size:
        rises = np.nonzero(~above[:-1] & above[1:])[0]
        later = rises[rises > falls[0]]
        if later.size:
            return float(time[later[0] + 1])
    return float(time[-1])


@dataclass(frozen=True)
class FlowComparison:
    """A run's flows against the model's over the steady window (the last :data:`STEADY_WINDOW` of
    the run), each the mean there, [m^3/s]; NaN where the run did not measure it.

    The model's Q_A is port A's swept flow ``omega a / 2pi`` at the simulated speed (Eq. 1; the
    model leaks from port B only), its Q_B the point's load flow (the model's input), its Q_T
    ``Q_A - Q_B`` (the three displacements add up to 0, and B's leakage returns through T).
    The leakage the run implies is port B's swept flow at the measured speed less the measured
    Q_B and the compression flow (Eq. 7, 9, 10: ``omega b/2pi - Q_B - beta V0 dP_B/dt``, the last
    from the change of P_B over the window); Eq. 8's is ``C_s b P_B / (2pi mu)``. Both take the
    measured P_B where the run has it, else the simulated one. ``unaccounted_flow`` is
    ``Q_A - Q_B - Q_T``, what leaves through no port (a drain), 0 in the model."""

    measured_supply_flow: float
    model_supply_flow: float
    measured_load_flow: float
    model_load_flow: float
    measured_tank_flow: float
    model_tank_flow: float
    implied_leakage: float
    model_leakage: float
    unaccounted_flow: float


def _mean(values: FloatArray | None, window: Any) -> float:
    return float(np.mean(values[window])) if values is not None else math.nan


def compare_flows(run: MeasuredRun, inputs: Any, simulated_speed: FloatArray,
                  simulated_pressure: FloatArray) -> FlowComparison | None:
    """:class:`FlowComparison` of ``run`` (None where it measured no flow) at the solver's SI
    ``inputs`` (transformer, fluid, conditions), with the simulated speed [rad/s] and load
    pressure [Pa] at the run's samples.

    Parameters
    ----------
    run
        MeasuredRun, the measured start-up
    inputs
        the point's SI ``(transformer, fluid, conditions)``, as :func:`point_inputs` gives them
    simulated_speed
        the simulated speed at the run's samples, [rad/s]
    simulated_pressure
        the simulated load pressure P_B at the run's samples, [Pa]

    Returns
    -------
    flows : FlowComparison | None
        FlowComparison, the mean flows over the steady window, [m^3/s] (Eq. 1, 7-10); None where
        the run measured no flow
    """
    from hydrocreep.model import dynamics, geometry

    if run.supply_flow is None and run.load_flow is None and run.tank_flow is None:
        return None
    t, fluid, conditions = inputs
    V_A, V_B, _ = geometry.machine_port_displacements(t, conditions.swash_angle)
    a, b = float(abs(V_A)), float(abs(V_B))
    window = run.time >= (1.0 - STEADY_WINDOW) * float(run.time[-1])
    pressure = run.load_pressure if run.load_pressure is not None else simulated_pressure
    span = float(run.time[window][-1] - run.time[window][0])
    compression = (float(fluid.compressibility) * float(t.fluid_volume) * float(pressure[window][-1] - pressure[window][0])
                   / span if span > 0 else 0.0)
    model_supply = _mean(dynamics.theoretical_flow(a, simulated_speed), window)
    load_flow = float(conditions.load_flow)
    implied = (_mean(dynamics.theoretical_flow(b, run.speed) - run.load_flow, window) - compression
               if run.load_flow is not None else math.nan)
    model_leakage = _mean(dynamics.leakage_flow(b, pressure, fluid.viscosity, t.leakage_coefficient), window)
    unaccounted = (_mean(run.supply_flow - run.load_flow - run.tank_flow, window)
                   if run.supply_flow is not None and run.load_flow is not None and run.tank_flow is not None else math.nan)
    return FlowComparison(_mean(run.supply_flow, window), model_supply, _mean(run.load_flow, window), load_flow,
                          _mean(run.tank_flow, window), model_supply - load_flow, implied, model_leakage, unaccounted)


@dataclass(frozen=True)
class RunComparison:
    """A measured run beside the simulated one, SI: errors over the samples and the
    quantities a designer reads off a start-up."""

    run: MeasuredRun
    simulated_speed: FloatArray
    simulated_load_pressure: FloatArray
    rms_speed: float
    peak_speed_error: float
    rms_load_pressure: float
    measured_peak: float
    simulated_peak: float
    measured_peak_time: float
    simulated_peak_time: float
    measured_stops: int
    simulated_stops: int
    measured_creep_period: float
    simulated_creep_period: float
    #: the paper's metrics (its Tables 4, 5); the peaks above are the largest speeds, their times
    #: the first at which each comes within 1 % of it
    start_up: StartUpMetrics
    #: the run's flows against the model's, None where it measured none or no inputs were given
    flows: FlowComparison | None = None


def _stops(time: FloatArray, speed: FloatArray, level: float) -> tuple[int, float]:
    """Stops after the start (the speed falling below ``level`` after being above it) and the
    mean time between restarts (NaN with fewer than two)."""
    above = speed > level
    falls = np.nonzero(above[:-1] & ~above[1:])[0]
    rises = np.nonzero(~above[:-1] & above[1:])[0]
    restarts = time[rises[rises > (falls[0] if falls.size else len(time))] + 1] if falls.size else np.empty(0)
    period = float(np.mean(np.diff(np.concatenate([[0.0], restarts])))) if restarts.size >= 1 else math.nan
    return int(falls.size), period


#: How close [fraction of the largest speed] a sample must come to the largest one to count as
#: reaching the largest peak: the repeated peaks of a stick-slip run, sampled, differ by less,
#: so the time is that of the first of them, as the simulation's own "largest peak first at"
#: (:mod:`hydrocreep.engines.response_metrics`), not that of whichever repeat a sample caught highest.
PEAK_TOLERANCE = 0.01


def first_at_largest(time: FloatArray, speed: FloatArray) -> float:
    """The first time [s] the sampled ``speed`` comes within :data:`PEAK_TOLERANCE` of its
    largest value.

    Parameters
    ----------
    time
        the samples' times, [s]
    speed
        the speed at the samples, [rad/s]

    Returns
    -------
    peak_time : float
        the first time the speed comes within :data:`PEAK_TOLERANCE` of its largest value, [s]
    """
    largest = float(np.max(speed))
    return float(time[int(np.argmax(speed >= largest - PEAK_TOLERANCE * abs(largest)))])


def comparison_duration(run: MeasuredRun, requested: float | None = None) -> float:
    """How long [s] to simulate to compare with ``run``: its length after breakaway, or the
    ``requested`` duration, which may not be shorter (the rest of the run would be compared
    with the last simulated value held flat). Raises :class:`InputError` for a ``requested``
    duration shorter than the run.

    Parameters
    ----------
    run
        MeasuredRun, the measured start-up
    requested
        the duration asked for, [s], or None

    Returns
    -------
    duration : float
        how long to simulate, [s]
    """
    length = float(run.time[-1])
    if requested is None:
        return length
    if requested < length * (1 - 1e-12):
        raise InputError(f"a simulation of {requested:.6g} s is shorter than the run {run.file} ({length:.6g} s after "
                         "breakaway), which it is compared with; leave the duration out to simulate the run's length")
    return requested


def point_inputs(spec: Any, point: str) -> Any:
    """The solver's SI inputs (transformer, fluid, conditions) of ``spec``'s operating point ``point``.

    Parameters
    ----------
    spec
        DesignSpec, the validated spec
    point
        the name of one of its operating points

    Returns
    -------
    inputs : Any
        the point's ``(Transformer, Fluid, OperatingConditions)``, SI
    """
    return spec.point_inputs([p.name for p in spec.operating_points].index(point))


def compare_run(run: MeasuredRun, time: FloatArray, speed: FloatArray, pressure: FloatArray,
                inputs: Any = None) -> RunComparison:
    """The run against a simulated trace (``time`` [s], ``speed`` [rad/s], ``pressure`` [Pa]),
    which must cover the run (see :func:`comparison_duration`); with the solver's SI ``inputs``
    of the point (transformer, fluid, conditions) its flows too (:func:`compare_flows`).

    Parameters
    ----------
    run
        MeasuredRun, the measured start-up
    time
        the simulated trace's times, covering the run, [s]
    speed
        the simulated speed at ``time``, [rad/s]
    pressure
        the simulated load pressure P_B at ``time``, [Pa]
    inputs
        the point's SI ``(transformer, fluid, conditions)`` (:func:`point_inputs`), or None: no flows compared

    Returns
    -------
    comparison : RunComparison
        the run beside the simulated trace, SI
    """
    comparison_duration(run, float(time[-1]))
    simulated = np.interp(run.time, time, speed)
    simulated_pressure = np.interp(run.time, time, pressure)
    residual = run.speed - simulated
    rms_pressure = (float(np.sqrt(np.mean((run.load_pressure - simulated_pressure) ** 2)))
                    if run.load_pressure is not None else math.nan)
    level = 0.02 * max(float(np.max(run.speed)), 1e-12)
    measured_stops, measured_period = _stops(run.time, run.speed, level)
    simulated_stops, simulated_period = _stops(run.time, simulated, level)
    return RunComparison(
        run, simulated, simulated_pressure, float(np.sqrt(np.mean(residual**2))), float(np.max(np.abs(residual))),
        rms_pressure, float(np.max(run.speed)), float(np.max(simulated)), first_at_largest(run.time, run.speed),
        first_at_largest(run.time, simulated), measured_stops, simulated_stops, measured_period, simulated_period,
        start_up_metrics(run, time, speed, simulated, (measured_period, simulated_period)),
        compare_flows(run, inputs, simulated, simulated_pressure) if inputs is not None else None)

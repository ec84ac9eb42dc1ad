"""Steady-state test maps of a transformer: reading them.

A transformer has no shaft, so its map is the steady states themselves: one row per steady
state, as a test bench records them after the speed and the pressures have settled (the
procedure of ISO 4409 for pumps and motors, applied to the transformer's three ports). The file
is a CSV as the rig reader takes it (:mod:`hydrocreep.studies.rig`: ``#`` comment lines, a
header whose columns carry units in brackets, commas, semicolons or tabs), its columns named
as the spec's fields:

- ``swash_angle [deg]``, ``supply_pressure [MPa]``, ``load_pressure [MPa]``, ``speed [rpm]``,
  ``load_flow [L/min]`` (required; the rig's symbols ``delta``, ``P_A``, ``P_B``, ``n``,
  ``Q_B`` are read too);
- ``supply_flow``, ``tank_flow`` (``Q_A``, ``Q_T``), ``temperature [degC]`` (optional).

Any unit of the right dimension is read (``bar``, ``rad/s``, ``m^3/s``, ``K``). A comment line
``# date: 2026-11-02`` gives the date the map was measured (ISO 8601), which ``fit-map --write``
records beside the fitted values. Everything returned is SI.
"""

from __future__ import annotations

import csv
import datetime
import os
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hydrocreep.specfile.problems import SpecError, SpecProblem
from hydrocreep.specfile.yaml_source import TextKind
from hydrocreep.studies.rig import MAX_RUN_BYTES, _columns, _dialect, _rows, _samples

__all__ = ["MAP_COLUMNS", "REQUIRED_COLUMNS", "SteadyMap", "read_map"]

FloatArray = NDArray[np.float64]

MAP_TEXT = TextKind("map", "a CSV map of steady states", MAX_RUN_BYTES)

#: The columns of a map by the quantity they hold (compared in lower case): the spec's field
#: name, with spaces or underscores, and the rig's symbol.
MAP_COLUMNS: dict[str, tuple[str, ...]] = {
    "swash_angle": ("swash_angle", "swash angle", "delta"),
    "supply_pressure": ("supply_pressure", "supply pressure", "p_a", "pa"),
    "load_pressure": ("load_pressure", "load pressure", "p_b", "pb"),
    "speed": ("speed", "omega", "n", "rotor speed"),
    "load_flow": ("load_flow", "load flow", "q_b", "qb"),
    "supply_flow": ("supply_flow", "supply flow", "q_a", "qa"),
    "tank_flow": ("tank_flow", "tank flow", "q_t", "qt"),
    "temperature": ("temperature", "oil temperature", "theta"),
}
_DIMENSIONS = {"swash_angle": "angle", "supply_pressure": "pressure", "load_pressure": "pressure",
               "speed": "angular speed", "load_flow": "volume flow", "supply_flow": "volume flow",
               "tank_flow": "volume flow", "temperature": "temperature"}
_EXAMPLES = {"swash_angle": "swash_angle [deg]", "supply_pressure": "supply_pressure [MPa]",
             "load_pressure": "load_pressure [MPa]", "speed": "speed [rpm]", "load_flow": "load_flow [L/min]"}
#: The columns every map needs.
REQUIRED_COLUMNS = tuple(_EXAMPLES)
_DATE = re.compile(r"^\s*#\s*date\s*:\s*(?P<date>\S+)\s*$", re.IGNORECASE)


@dataclass(frozen=True)
class SteadyMap:
    """The steady states of one map file, SI, one entry per row.

    Attributes
    ----------
    file
        the CSV as named
    header_line
        the line of its header
    lines
        the line of each row in the file
    swash_angle
        delta, [rad]
    supply_pressure, load_pressure
        P_A, P_B, [Pa]
    speed
        omega, [rad/s]
    load_flow
        Q_B, the flow delivered at port B, [m^3/s]
    supply_flow, tank_flow
        Q_A into port A and Q_T out of port T, [m^3/s]; None where not measured
    temperature
        the oil's, [K]; None where not measured
    date
        the day the map was measured (its ``# date:`` line), None where it does not say
    """

    file: str
    header_line: int
    lines: NDArray[np.int64]
    swash_angle: FloatArray
    supply_pressure: FloatArray
    load_pressure: FloatArray
    speed: FloatArray
    load_flow: FloatArray
    supply_flow: FloatArray | None
    tank_flow: FloatArray | None
    temperature: FloatArray | None
    date: str | None

    @property
    def rows(self) -> int:
        """The number of rows (steady states) of the map."""
        return int(self.lines.size)


def read_map(path: str | os.PathLike[str]) -> SteadyMap:
    """Read a map of steady states (see the module's docstring). Raises :class:`SpecError`
    naming the file and line of what is wrong: a missing column, a cell that is no number, a
    speed that is not positive (a steady state of Eq. 5 turns), a date that is no ISO date.

    Parameters
    ----------
    path
        the map's CSV file

    Returns
    -------
    steady : SteadyMap
        the steady states, SI
    """
    from hydrocreep.specfile.yaml_source import read_text

    name = os.fspath(path)
    text = read_text(name, MAP_TEXT)

    def problem(line: int | None, message: str) -> SpecError:
        return SpecError([SpecProblem(name, line, "", message)])

    date = _date(text, problem)
    rows = _rows(text)
    header_line, header = next(rows, (None, ""))
    if header_line is None:
        raise problem(None, "holds no header and no steady states")
    dialect = _dialect(header)
    cells = next(csv.reader([header], dialect))
    columns = _columns(cells, header_line, problem, MAP_COLUMNS, _DIMENSIONS)
    missing = [key for key in REQUIRED_COLUMNS if key not in columns]
    if missing:
        raise problem(header_line, f"no {missing[0]} column; a map needs "
                      f"{', '.join(repr(_EXAMPLES[key]) for key in REQUIRED_COLUMNS)}")
    numbers, lines = _samples(rows, dialect, len(cells), columns, problem)
    if lines.size == 0:
        raise problem(None, "holds no steady state (no row under the header)")
    data = dict(zip(columns, numbers))
    slow = np.nonzero(~(data["speed"] > 0.0))[0]
    if slow.size:
        raise problem(int(lines[slow[0]]), "speed: a steady state of a turning rotor has a positive speed "
                      "(Eq. 5); a rotor at rest tells no loss coefficient")
    return SteadyMap(name, header_line, lines, data["swash_angle"], data["supply_pressure"], data["load_pressure"], data["speed"],
                     data["load_flow"], data.get("supply_flow"), data.get("tank_flow"), data.get("temperature"), date)


def _date(text: str, problem: Callable[[int | None, str], SpecError]) -> str | None:
    """The map's ``# date: YYYY-MM-DD`` comment, checked to be a date."""
    for number, line in enumerate(text.splitlines(), start=1):
        match = _DATE.match(line)
        if match is None:
            continue
        try:
            return datetime.date.fromisoformat(match.group("date")).isoformat()
        except ValueError:
            raise problem(number, f"date: {match.group('date')[:20]!r} is not a date; write it as 2026-11-02 "
                          "(ISO 8601)") from None
    return None

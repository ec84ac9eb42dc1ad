"""CSV for machines: tidy tables (one row an observation, one column a quantity) whose headers
name each quantity and its SI unit, ``load_flow [m^3/s]``, written by the csv module. A text
cell that a spreadsheet would read as a formula (a design named ``=HYPERLINK(...)``) is
written with a ``'`` before it (:func:`~hydrocreep.specfile.safe_text.spreadsheet_text`)."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from hydrocreep.specfile.safe_text import spreadsheet_text

__all__ = ["column_name", "csv_line", "tidy_csv"]


def column_name(quantity: str, unit: str | None) -> str:
    """A CSV column's header: the quantity and its SI unit, ``load_flow [m^3/s]`` (``[1]``: a
    dimensionless number; ``unit`` None: a column of words, such as ``verdict``).

    Parameters
    ----------
    quantity
        the quantity's key
    unit
        its SI unit (``1``: dimensionless), or None (a column of words)

    Returns
    -------
    header : str
        the column's header
    """
    return quantity if unit is None else f"{quantity} [{unit}]"


def csv_line(cells: Iterable[Any]) -> str:
    """One CSV record (quoted where a cell needs it, by the csv module), ``\\n``-terminated;
    a text cell (a ``str``; numbers are given as numbers) made safe for a spreadsheet. The
    record is written ending in CR LF and given its LF after: the csv module quotes a cell
    holding a character of its line terminator, and a reader ends a record at a bare CR too.

    Parameters
    ----------
    cells
        the record's cells (texts and numbers)

    Returns
    -------
    line : str
        the CSV record, ``\\n``-terminated
    """
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\r\n").writerow(
        spreadsheet_text(cell) if isinstance(cell, str) else cell for cell in cells)
    return buffer.getvalue().removesuffix("\r\n") + "\n"


def _scalar(value: Any) -> bool:
    return value is None or isinstance(value, (str, int, float, bool))


def _flat(record: Mapping[str, Any]) -> dict[str, Any]:
    """A record's scalars, and those of a mapping one level down as ``parent.key`` (such as
    ``margins.linear``); lists and deeper structures are left to the JSON document."""
    flat: dict[str, Any] = {}
    for key, value in record.items():
        if _scalar(value):
            flat[key] = value
        elif isinstance(value, Mapping):
            flat.update({f"{key}.{inner}": item for inner, item in value.items() if _scalar(item)})
    return flat


def _cell(value: Any) -> Any:
    """A cell's value for :func:`csv_line`: a number as it is (the csv module writes a float's
    ``repr``, the shortest round-trip decimal), a word or a text as text."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return value


def tidy_csv(records: Sequence[Mapping[str, Any]], units: Mapping[str, str], system: str = "si") -> str:
    """``records`` (JSON-ready dicts, one an observation) as one CSV table: a column for each
    scalar key found in any record, in the order first seen, headed by its name and, for a
    number, its unit: the SI unit from ``units`` (a ``parent.key`` column takes ``key``'s, else
    ``parent``'s), or in another unit ``system`` the unit :mod:`hydrocreep.report.unit_systems`
    gives it, every number of the column converted; empty cells where a record has no such key
    or the value is null.

    Parameters
    ----------
    records
        the records, JSON-ready dicts, SI
    units
        each quantity -> its SI unit
    system
        the unit system, ``si``, ``engineering`` or ``imperial``

    Returns
    -------
    text : str
        the CSV table
    """
    from hydrocreep.report.unit_systems import DISPLAY_UNITS, convert, unit_of

    flats = [_flat(record) for record in records]
    keys: dict[str, None] = {}
    for flat in flats:
        keys.update(dict.fromkeys(flat))

    def unit(key: str) -> str | None:
        numeric = any(isinstance(flat.get(key), (int, float)) and not isinstance(flat.get(key), bool) for flat in flats)
        parts = key.split(".")
        return units.get(key, units.get(parts[-1], units.get(parts[0]))) if numeric else None

    si_units = {key: unit(key) for key in keys}
    converted = {key: si for key, si in si_units.items() if system != "si" and si in DISPLAY_UNITS}

    def cell(key: str, value: Any) -> Any:
        if key in converted and isinstance(value, (int, float)) and not isinstance(value, bool):
            return convert(float(value), converted[key], system)
        return value

    header = csv_line(column_name(key, unit_of(si, system) if key in converted and si else si) for key, si in si_units.items())
    return header + "".join(csv_line(_cell(cell(key, flat.get(key))) for key in keys) for flat in flats)

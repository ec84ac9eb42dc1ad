"""Renderers of a parameter sweep: a thinned table, CSV and JSON (SI, judge's key names)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.model.assessment import VERDICTS, Verdict
from hydrocreep.report.boundaries import axis_label, axis_value_text, boundary_text, gate_boundary_text
from hydrocreep.report.decimals import decimal_columns
from hydrocreep.report.display import json_number, significant
from hydrocreep.report.envelope import render_envelope
from hydrocreep.report.json_report import POINT_QUANTITIES
from hydrocreep.report.tidy import column_name, csv_line
from hydrocreep.report.unit_systems import convert, convert_column, flow_text, unit_of
from hydrocreep.specfile.safe_text import printable
from hydrocreep.studies.sweep import Sweep

if TYPE_CHECKING:
    from hydrocreep.gate.sweep_gate import GateBoundary, SweepGate

__all__ = [
    "MAX_TABLE_ROWS",
    "boundary_text",
    "iter_sweep_csv",
    "render_sweep_csv",
    "render_sweep_json",
    "sweep_csv_header",
    "sweep_renderables",
    "sweep_rows",
    "sweep_table",
    "sweep_units",
]

#: Rows shown in the terminal; longer sweeps are thinned (every point is in --csv / --format json).
MAX_TABLE_ROWS = 40




def sweep_renderables(sweep: Sweep) -> list[Any]:
    """What ``sweep`` shows: the table, then each boundary of a 1-D sweep as a sentence, where
    its gate changes (:func:`gate_boundaries`), and the gate's rules other than the margin that
    fail somewhere (:func:`gate_rule_texts`).

    Parameters
    ----------
    sweep
        Sweep, the sweep

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from hydrocreep.gate.sweep_gate import sweep_gate

    gate = sweep_gate(sweep)
    out: list[Any] = [sweep_table(sweep, gate)]
    if len(sweep.axes) == 1:
        out += [boundary_text(boundary) for boundary in sweep.boundaries()]
        out += [gate_boundary_text(sweep.axes[0], boundary) for boundary in gate_boundaries(sweep, gate)]
    if not sweep.boundaries():
        out.append("the verdict does not change over the sweep")
    return out + gate_rule_texts(sweep, gate)


def gate_boundaries(sweep: Sweep, gate: SweepGate | None = None) -> list[GateBoundary]:
    """Where a 1-D sweep's gate changes (:func:`hydrocreep.gate.sweep_gate.gate_boundaries`),
    as the report says it: a change of the margin's rule alone, for a gate of 1 or less, is the
    creep boundary and said as such (:func:`boundary_text`); none for a map.

    Parameters
    ----------
    sweep
        Sweep, the sweep
    gate
        SweepGate, its grid against the gate (computed if not given)

    Returns
    -------
    boundaries : list[GateBoundary]
        list of GateBoundary, SI
    """
    from hydrocreep.gate.sweep_gate import gate_boundaries as located
    from hydrocreep.gate.sweep_gate import sweep_gate

    found = list(located(sweep, sweep_gate(sweep) if gate is None else gate))
    if sweep.spec.gate.min_margin <= 1.0 and all(boundary.rule == "low-margin" for boundary in found):
        return []
    return found


def gate_rule_texts(sweep: Sweep, gate: SweepGate) -> list[str]:
    """A sentence for each rule of the gate other than the margin's that fails at some grid
    value: ``cannot-start`` (with the share of the rotor angles at which the rotor cannot break
    away) and ``low-breakaway-margin``.

    Parameters
    ----------
    sweep
        Sweep, the sweep
    gate
        SweepGate, its grid against the gate

    Returns
    -------
    texts : list[str]
        the sentences, none where those rules pass everywhere
    """
    size = gate.passed.size
    texts = []
    if not gate.starts.all():
        fraction = np.asarray(sweep.fraction_no_breakaway)[~gate.starts] * 100.0
        low, high = float(np.nanmin(fraction)), float(np.nanmax(fraction))
        share = f"{significant(low, 3)} %" if significant(low, 3) == significant(high, 3) else (
            f"{significant(low, 3)} to {significant(high, 3)} %")
        texts.append(f"cannot start at {int(np.sum(~gate.starts))} of {size} values (rule cannot-start, which fails the "
                     f"gate as in judge): at zero load pressure the pistons facing port A cannot break the rotor away at "
                     f"{share} of the rotor angles")
    if not gate.breakaway.all():
        texts.append(f"the breakaway margin is below gate.min_breakaway_margin = "
                     f"{significant(float(sweep.spec.gate.min_breakaway_margin), 3)} at {int(np.sum(~gate.breakaway))} of "
                     f"{size} values (rule low-breakaway-margin, which fails the gate as in judge)")
    return texts


def sweep_rows(sweep: Sweep, gate: SweepGate | None = None) -> list[dict[str, Any]]:
    """One dict per grid point: ``value`` (and ``value2``) in SI, the verdict, judge's keys, and
    whether it passes judge's gate of a point (``passes_gate``, with the start-up's
    ``fraction_no_breakaway`` and the ``breakaway_margin`` it takes).

    Parameters
    ----------
    sweep
        Sweep, the sweep
    gate
        SweepGate, its grid against the gate (computed if not given)

    Returns
    -------
    rows : list[dict[str, Any]]
        list of dicts, one a grid point, SI
    """
    a = sweep.assessment
    flat = {name: np.ravel(getattr(a, name)) for name in POINT_QUANTITIES}
    verdicts = np.ravel(a.verdicts())
    first = sweep.axes[0].values
    values: list[tuple[float, float | None]]
    if len(sweep.axes) == 1:
        values = [(float(v), None) for v in first]
    else:
        second = sweep.axes[1].values
        values = [(float(v), float(w)) for v in first for w in second]
    from hydrocreep.gate.sweep_gate import sweep_gate

    engine = sweep.engine
    passed = np.ravel((sweep_gate(sweep) if gate is None else gate).passed)
    fraction, breakaway = np.ravel(sweep.fraction_no_breakaway), np.ravel(sweep.breakaway_margin)
    rows = []
    for k, (value, value2) in enumerate(values):
        row: dict[str, Any] = {"value": value}
        if value2 is not None:
            row["value2"] = value2
        row["verdict"] = verdicts[k].value
        for name in POINT_QUANTITIES:
            row[name] = json_number(flat[name][k])
        if engine is not None:
            row.update(_engine_cells(sweep, k, verdicts[k].value, row["margin"]))
        row.update(passes_gate=bool(passed[k]), fraction_no_breakaway=json_number(float(fraction[k])),
                   breakaway_margin=json_number(float(breakaway[k])))
        rows.append(row)
    return rows


def _engine_cells(sweep: Sweep, k: int, linear_verdict: str, linear_margin: Any) -> dict[str, Any]:
    """A row's keys at nonlinear fidelity, as judge names them: ``verdict`` and ``margin`` the
    engine's, ``verdicts`` and ``margins`` both fidelities', ``margin_limited_by``."""
    assert sweep.engine is not None
    verdict = VERDICTS[int(np.ravel(sweep.engine.verdict_code)[k])].value
    margin = json_number(float(np.ravel(sweep.engine.margin)[k]))
    flow = json_number(float(np.ravel(sweep.engine.lowest_stable_flow)[k]))
    speed = json_number(float(np.ravel(sweep.engine.lowest_stable_speed)[k]))
    return {"verdict": verdict, "margin": margin, "verdicts": {"linear": linear_verdict, "nonlinear": verdict},
            "margins": {"linear": linear_margin, "nonlinear": margin},
            "margin_limited_by": str(np.ravel(sweep.engine.limited_by)[k]) or None,
            "lowest_stable_flow": flow, "lowest_stable_speed": speed,
            "lowest_stable_flows": {"linear": json_number(float(np.ravel(sweep.assessment.lowest_stable_flow)[k])),
                                    "nonlinear": flow},
            "lowest_stable_speeds": {"linear": json_number(float(np.ravel(sweep.assessment.lowest_stable_speed)[k])),
                                     "nonlinear": speed}}


def _header(sweep: Sweep, gate: SweepGate) -> dict[str, Any]:
    return {
        "design": sweep.spec.name,
        "point": sweep.point,
        "fidelity": str(sweep.fidelity),
        "parameters": [
            {"name": axis.parameter.path, "count": len(axis.values), "log": axis.log, "unit": _axis_unit(axis)}
            for axis in sweep.axes
        ],
        "boundaries": [
            {"value": b.value, "value2": b.value2, "below": b.below.value, "above": b.above.value, "text": boundary_text(b)}
            for b in sweep.boundaries()
        ],
        "gate_boundaries": [
            {"value": json_number(b.value), "passes": "above" if b.rising else "below",
             "min_margin": float(sweep.spec.gate.min_margin), "rule": b.rule or None,
             "text": gate_boundary_text(sweep.axes[0], b)}
            for b in gate_boundaries(sweep, gate)
        ],
    }


def _axis_unit(axis: Any) -> str:
    """The SI unit of a swept field (``1`` for a number without one)."""
    from hydrocreep.specfile.units import DIMENSIONS

    dimension = axis.parameter.dimension
    return DIMENSIONS[dimension].si_unit if dimension else "1"


def sweep_units(sweep: Sweep) -> dict[str, str]:
    """The SI unit of each quantity of the sweep's rows: ``value`` (and ``value2``) the swept
    fields', then judge's quantities, and the gate's ``min_margin`` its gate boundaries name.

    Parameters
    ----------
    sweep
        Sweep, the sweep

    Returns
    -------
    units : dict[str, str]
        each quantity -> its SI unit
    """
    swept = {key: _axis_unit(axis) for key, axis in zip(("value", "value2"), sweep.axes)}
    engine = {"margins": "1", "lowest_stable_flows": "m^3/s", "lowest_stable_speeds": "rad/s"}
    return {**swept, **POINT_QUANTITIES, "min_margin": "1", **(engine if sweep.engine is not None else {}),
            "fraction_no_breakaway": "1", "breakaway_margin": "1"}


def render_sweep_json(sweep: Sweep) -> str:
    """The sweep as hydrocreep's JSON document (command ``sweep``, SI): its header and a row a grid point (:func:`sweep_rows`).

    Parameters
    ----------
    sweep
        Sweep, the sweep

    Returns
    -------
    text : str
        the JSON document, on one line, with a final newline
    """
    from hydrocreep.gate.sweep_gate import sweep_gate

    gate = sweep_gate(sweep)   # once for the header's boundaries and the rows
    return render_envelope("sweep", sweep_units(sweep), {**_header(sweep, gate), "rows": sweep_rows(sweep, gate)},
                           indent=False)


def sweep_csv_header(sweep: Sweep, units: str = "si") -> list[str]:
    """The CSV's columns: each swept field by its dotted path, the verdict, judge's quantities,
    each with its unit in the system ``units`` (``load_flow [m^3/s]`` in SI).

    Parameters
    ----------
    sweep
        Sweep, the sweep
    units
        the unit system, ``si``, ``engineering`` or ``imperial``

    Returns
    -------
    header : list[str]
        list of the columns' headers
    """
    swept = [column_name(axis.parameter.path, unit_of(_axis_unit(axis), units)) for axis in sweep.axes]
    boundaries = [column_name(f"{key}.{fidelity}", unit_of(unit, units))
                  for key, unit in (("lowest_stable_flows", "m^3/s"), ("lowest_stable_speeds", "rad/s"))
                  for fidelity in ("linear", "nonlinear")]
    engine = ["margins.linear [1]", "margins.nonlinear [1]", "verdicts.linear", "verdicts.nonlinear",
              "margin_limited_by", *boundaries] if sweep.engine is not None else []
    return [*swept, "verdict", *(column_name(name, unit_of(unit, units)) for name, unit in POINT_QUANTITIES.items()),
            *engine, *_GATE_COLUMNS]


#: The gate's columns, last in a row (:func:`sweep_rows`): whether it passes, and the start-up's
#: and breakaway's numbers the gate takes besides the margin.
_GATE_COLUMNS = ("passes_gate", "fraction_no_breakaway [1]", "breakaway_margin [1]")


#: Rows formatted at a time when a sweep is written as CSV: the text of one block is all that
#: is held beside the results (a 1000 x 1000 map took 1.9 GB as one string of row dicts).
CSV_BLOCK_ROWS = 20_000


def iter_sweep_csv(sweep: Sweep, units: str = "si") -> Iterator[str]:
    """The rows of :func:`sweep_rows` as CSV text, block by block, under
    :func:`sweep_csv_header`: in the unit system ``units`` (SI unless named), shortest
    round-trip decimals (``repr``'s text, :mod:`hydrocreep.report.decimals`), empty where not finite.

    Parameters
    ----------
    sweep
        Sweep, the sweep
    units
        the unit system, ``si``, ``engineering`` or ``imperial``

    Yields
    ------
    text : str
        the CSV's next block of lines
    """
    a = sweep.assessment
    size = int(np.prod(a.shape))
    from hydrocreep.gate.sweep_gate import sweep_gate

    yield csv_line(sweep_csv_header(sweep, units))
    passed = np.ravel(sweep_gate(sweep).passed)   # the whole grid's, once for every block
    for start in range(0, size, CSV_BLOCK_ROWS):
        yield _csv_block(sweep, start, passed, units)


_VERDICT_NAMES = np.array([verdict.value for verdict in VERDICTS], dtype=object)


def _csv_block(sweep: Sweep, start: int, passed: NDArray[np.bool_], units: str = "si") -> str:
    """The CSV rows of the points ``start .. start + CSV_BLOCK_ROWS`` of ``sweep``."""
    a = sweep.assessment
    size = int(np.prod(a.shape))
    first = sweep.axes[0].values
    second = sweep.axes[1].values if len(sweep.axes) == 2 else None
    rows = slice(start, min(start + CSV_BLOCK_ROWS, size))
    index = np.arange(rows.start, rows.stop)
    values = [first[index // len(second)], second[index % len(second)]] if second is not None else [first[index]]
    values = [convert_column(column, _axis_unit(axis), units) for column, axis in zip(values, sweep.axes)]
    verdicts = _VERDICT_NAMES[np.ravel(sweep.verdict_code)[rows]].tolist()
    columns = [np.ravel(getattr(a, name))[rows] for name in POINT_QUANTITIES]
    engine = sweep.engine
    names = list(POINT_QUANTITIES)
    if engine is not None:   # the gating fidelity's margin and creep boundary
        for name, found in (("margin", engine.margin), ("lowest_stable_flow", engine.lowest_stable_flow),
                            ("lowest_stable_speed", engine.lowest_stable_speed)):
            columns[names.index(name)] = np.ravel(found)[rows]
    quantities = decimal_columns([convert_column(column, unit, units)
                                  for column, unit in zip(columns, POINT_QUANTITIES.values())])
    gate = _gate_block(sweep, rows, passed)
    if engine is None:
        return "\n".join(map(",".join, zip(decimal_columns(values), verdicts, quantities, *gate))) + "\n"
    margins = decimal_columns([np.ravel(a.margin)[rows], np.ravel(engine.margin)[rows]])
    linear_verdicts = _VERDICT_NAMES[np.ravel(a.verdict_code)[rows]].tolist()
    limited = [str(x) for x in np.ravel(engine.limited_by)[rows]]
    boundaries = decimal_columns([convert_column(np.ravel(found)[rows], unit, units) for found, unit in (
        (a.lowest_stable_flow, "m^3/s"), (engine.lowest_stable_flow, "m^3/s"),
        (a.lowest_stable_speed, "rad/s"), (engine.lowest_stable_speed, "rad/s"))])
    return "\n".join(map(",".join, zip(decimal_columns(values), verdicts, quantities, margins, linear_verdicts, verdicts,
                                         limited, boundaries, *gate))) + "\n"


def _gate_block(sweep: Sweep, rows: slice, passed: NDArray[np.bool_]) -> list[Any]:
    """The gate's columns (:data:`_GATE_COLUMNS`) of the points ``rows``: ``True``/``False`` (of the
    grid's ``passed``), and decimals."""
    return [[str(bool(x)) for x in passed[rows]],
            decimal_columns([np.ravel(sweep.fraction_no_breakaway)[rows], np.ravel(sweep.breakaway_margin)[rows]])]


def render_sweep_csv(sweep: Sweep, units: str = "si") -> str:
    """The whole CSV as one string (see :func:`iter_sweep_csv` to stream it).

    Parameters
    ----------
    sweep
        Sweep, the sweep
    units
        the unit system, ``si``, ``engineering`` or ``imperial``

    Returns
    -------
    text : str
        the CSV table
    """
    return "".join(iter_sweep_csv(sweep, units))


def _shown_indices(count: int, keep: set[int]) -> list[int]:
    if count <= MAX_TABLE_ROWS:
        return list(range(count))
    evenly = set(np.linspace(0, count - 1, MAX_TABLE_ROWS - min(len(keep), MAX_TABLE_ROWS // 2)).round().astype(int))
    return sorted(evenly | set(sorted(keep)[: MAX_TABLE_ROWS // 2]))


#: Layouts of a 1-D sweep's table from the widest to the narrowest (each a list of tables),
#: the first that fits the console drawn, so that no number is cut.
_SWEEP_LAYOUTS = (
    (("value", "zeta", "Z", "Z0", "margin", "verdict", "gate", "omega_L", "Q_BL"),),
    (("value", "zeta", "Z", "Z0", "margin", "verdict", "gate"), ("value", "omega_L", "Q_BL")),
    (("value", "verdict", "gate", "zeta", "Z"), ("value", "Z0", "margin", "omega_L", "Q_BL")),
    (("value", "verdict", "gate"), ("value", "zeta", "Z"), ("value", "Z0", "margin"), ("value", "omega_L", "Q_BL")),
    tuple(("value", key) for key in ("verdict", "gate", "zeta", "Z", "Z0", "margin", "omega_L", "Q_BL")),
)


def _with_closed_form_margin(sweep: Sweep, columns: dict[str, Any], shown: list[int]) -> tuple[dict[str, Any], Any]:
    """The 1-D table's columns and layouts: at nonlinear fidelity the margin column is headed
    k* (the engine's, which gates) and the closed form's Z/Z0 follows it in a column of its own."""
    if sweep.engine is None:
        return columns, _SWEEP_LAYOUTS
    margin = np.ravel(sweep.assessment.margin)
    columns = {**columns, "margin": ("margin\nk*", True, columns["margin"][2]),
               "linear": ("Z/Z₀", True, [significant(float(margin[k]), 3) for k in shown])}
    return columns, tuple(_with_linear(layout) for layout in _SWEEP_LAYOUTS)


def _with_linear(layout: tuple[tuple[str, ...], ...]) -> tuple[tuple[str, ...], ...]:
    """A layout with the closed form's Z/Z0 beside the margin: in the margin's table, or in a table
    of its own where each table holds one column beside the swept value (the narrowest layout)."""
    if all(len(table) == 2 for table in layout):
        return tuple(t for table in layout for t in ((table, ("value", "linear")) if "margin" in table else (table,)))
    return tuple(tuple(key for name in table for key in ((name, "linear") if name == "margin" else (name,)))
                 for table in layout)


#: Why a sweep asked for at nonlinear fidelity rests on the closed form, said with its title.
CLOSED_FORM_REASONS = {"throttle": "a throttle load is swept on the closed form, the throttle linearised at each "
                                   "value's own operating point as judge takes it (its engine is the numerical one, "
                                   "seconds a point; judge gives each point's)"}


def _fidelity_title(sweep: Sweep) -> str:
    """What the title says of the fidelity: nothing at linear fidelity as asked."""
    if sweep.engine is not None:
        return (" (nonlinear fidelity: margin k*, verdict, gate, ω_L and Q_BL of the exact engine; Z, Z0 and Z/Z0 the "
                "closed form's)")
    reason = CLOSED_FORM_REASONS.get(sweep.closed_form_reason)
    return f" (linear fidelity: {reason})" if reason else ""


def _gate_cells(gate: SweepGate, shown: list[int]) -> list[Any]:
    """Each shown value against judge's gate of a point at the sweep's fidelity
    (:func:`hydrocreep.gate.sweep_gate.sweep_gate`: verdict, margins, start-up)."""
    from hydrocreep.report.table import Cell

    passed = np.ravel(gate.passed)
    return [Cell("pass", "green") if passed[k] else Cell("FAIL", "bold red") for k in shown]


def _stacked_label(axis: Any) -> str:
    """The swept field and its unit as a header, a line per part of the dotted path."""
    parts = axis.parameter.path.split(".")
    unit = axis_label(axis)[len(axis.parameter.path) + 1:]
    return "\n".join([*(part + "." for part in parts[:-1]), parts[-1], unit])


def sweep_table(sweep: Sweep, gate: SweepGate | None = None) -> Any:
    """A rich table of a 1-D sweep (thinned, keeping the rows beside each boundary), or, for a
    2-D sweep, one row per value of the second parameter with its boundaries and verdict counts.

    Parameters
    ----------
    sweep
        Sweep, the sweep
    gate
        SweepGate, its grid against the gate (computed if not given)

    Returns
    -------
    table : Any
        a rich Table
    """
    from rich.console import Group
    from rich.table import Table
    from rich.text import Text

    from hydrocreep.gate.sweep_gate import sweep_gate
    from hydrocreep.report.table import Cell, Column, FittedTables
    from hydrocreep.report.text import VERDICT_STYLE

    a = sweep.assessment
    first = sweep.axes[0]
    if len(sweep.axes) == 1:
        codes = sweep.verdict_code
        beside = {int(i) for i in np.nonzero(codes[1:] != codes[:-1])[0]} | {
            int(i) + 1 for i in np.nonzero(codes[1:] != codes[:-1])[0]}
        shown = _shown_indices(len(first.values), beside)
        caption = (f"{len(shown)} of {len(first.values)} values shown; --csv or --format json for all"
                   if len(shown) < len(first.values) else None)
        columns: dict[str, Column] = {
            "value": (_stacked_label(first), True, [axis_value_text(first, first.values[k], unit=False) for k in shown]),
            "zeta": ("ζ", True, [significant(float(a.damping_ratio[k])) for k in shown]),
            "Z": ("Z", True, [significant(float(a.creep_index[k])) for k in shown]),
            "Z0": ("Z₀", True, [significant(float(a.creep_threshold[k])) for k in shown]),
            "margin": ("margin", True, [significant(float(sweep.margin[k]), 3) for k in shown]),
            "verdict": ("verdict", False, [Cell(VERDICTS[int(codes[k])].value, VERDICT_STYLE[VERDICTS[int(codes[k])]])
                                           for k in shown]),
            "gate": (f"gate\n≥ {significant(sweep.spec.gate.min_margin, 3)}", False,
                     _gate_cells(sweep_gate(sweep) if gate is None else gate, shown)),
            "omega_L": (f"ω_L\n[{unit_of('rad/s')}]", True,
                        [significant(convert(float(sweep.lowest_stable_speed[k]), "rad/s")) for k in shown]),
            "Q_BL": (f"Q_BL\n[{unit_of('m^3/s')}]", True, [flow_text(float(sweep.lowest_stable_flow[k])) for k in shown]),
        }
        title = Text(f"{printable(sweep.spec.name)}: sweep of {first.parameter.path} at point {printable(repr(sweep.point))}"
                     + _fidelity_title(sweep))
        return Group(title, FittedTables(*_with_closed_form_margin(sweep, columns, shown), caption))
    second = sweep.axes[1]
    table = Table(title=Text(f"{printable(sweep.spec.name)}: map of {first.parameter.path} x {second.parameter.path} "
                             f"at point {printable(repr(sweep.point))}"), title_justify="left")
    for header in (axis_label(second), f"boundaries along {first.parameter.path}", "stable", "creeps", "other"):
        table.add_column(Text(header), justify="left" if header.startswith("boundaries") else "right")
    by_row: dict[int, list[str]] = {}
    index_of = {float(v): j for j, v in enumerate(second.values)}
    for boundary in sweep.boundaries():
        assert boundary.value2 is not None  # every boundary of a map has its second axis's value
        by_row.setdefault(index_of[float(boundary.value2)], []).append(boundary_text(boundary, with_second=False))
    shown = _shown_indices(len(second.values), set())
    for j in shown:
        column = sweep.verdict_code[:, j]
        stable = int(np.count_nonzero(column == VERDICTS.index(Verdict.STABLE)))
        creeps = int(np.count_nonzero(column == VERDICTS.index(Verdict.CREEPS)))
        table.add_row(axis_value_text(second, second.values[j]), "; ".join(by_row.get(j, [])) or "none",
                      str(stable), str(creeps), str(column.size - stable - creeps))
    if len(shown) < len(second.values):
        table.caption = f"{len(shown)} of {len(second.values)} rows shown; --csv or --format json for all"
    return table

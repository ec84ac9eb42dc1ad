"""Renderers of a nameplate rating: a rating-plate panel, JSON (SI) and Markdown."""

from __future__ import annotations

import datetime
import math
from collections.abc import Mapping
from typing import Any

from hydrocreep import __version__
from hydrocreep.model.modes import Fidelity
from hydrocreep.report.display import json_number, significant
from hydrocreep.report.envelope import envelope
from hydrocreep.report.json_text import json_text
from hydrocreep.report.load_changes import (
    load_of,
    ramp_down_conditions,
    ramp_down_entry,
    ramp_down_meaning,
    ramp_down_value,
    step_down_conditions,
    step_down_floor_meaning,
    step_down_floor_text,
    step_down_floor_value,
)
from hydrocreep.report.unit_systems import convert, flow_text, quantity_text, unit_of
from hydrocreep.specfile.safe_text import markdown_text, printable
from hydrocreep.studies.nameplate import Rating

__all__ = [
    "ANY_FLOW_NOTE",
    "LOW_SPEED_COLUMNS",
    "NOT_RATED",
    "RATING_UNITS",
    "SMOOTHNESS_MODEL",
    "SMOOTHNESS_NOT_RATED",
    "low_speed_block",
    "not_rated_text",
    "plate_date",
    "rating_document",
    "rating_panel",
    "rating_renderables",
    "render_rating_csv",
    "render_rating_json",
    "render_rating_markdown",
    "step_down_lines",
]

ANY_FLOW_NOTE = "any positive load flow is stable there: the leakage alone keeps the rotor above the lowest stable speed"


def _range_text(low: float, high: float, si_unit: str) -> str:
    """An SI range in the system in force: ``8.000–21.00 MPa`` (one group with its unit)."""
    unit = unit_of(si_unit)
    if low == high:
        return f"{significant(convert(low, si_unit))} {unit}"
    return f"{significant(convert(low, si_unit))}–{significant(convert(high, si_unit))} {unit}"


def _flow_text(flow: float) -> str:
    """A lowest flow [m^3/s] for a sentence: ``32.63 L/min``, ``0 L/min (any flow)`` where it is not
    above zero, a dash where there is none; a table's cell is :func:`flow_text`'s."""
    if not math.isfinite(flow):
        return "–"
    return f"0 {unit_of('m^3/s')} (any flow)" if flow <= 0 else quantity_text(flow, "m^3/s")




def plate_date(asked: bool, environment: Mapping[str, str]) -> datetime.date | None:
    """The date a plate carries, so that the same spec gives the same plate every day: none
    unless ``asked`` or ``SOURCE_DATE_EPOCH`` is set in ``environment``; then the UTC date of
    SOURCE_DATE_EPOCH (whole seconds since 1970-01-01 00:00 UTC, as
    https://reproducible-builds.org/specs/source-date-epoch/ defines it), else today's.

    Parameters
    ----------
    asked
        whether a date was asked for
    environment
        the environment variables

    Returns
    -------
    date : datetime.date | None
        the plate's date, or None
    """
    from hydrocreep.errors import InputError

    epoch = environment.get("SOURCE_DATE_EPOCH")
    if epoch is None:
        return datetime.date.today() if asked else None
    if not (epoch.isascii() and epoch.isdecimal()):
        raise InputError(f"SOURCE_DATE_EPOCH is a whole number of seconds since 1970-01-01 00:00 UTC; got "
                         f"{printable(epoch)!r}")
    try:
        return datetime.datetime.fromtimestamp(int(epoch), tz=datetime.UTC).date()
    except (OverflowError, OSError, ValueError):
        raise InputError(f"SOURCE_DATE_EPOCH {epoch[:30]} is beyond the dates this system can write") from None


def _generated(generated: datetime.date | None) -> str:
    """The plate's 'generated' line: the tool's version, and the date where one was asked for."""
    return f"{generated.isoformat()}, hydrocreep {__version__}" if generated is not None else f"hydrocreep {__version__}"


#: The SI unit of each quantity of the nameplate's document (``range`` and ``at`` hold the
#: operating quantities by name).
RATING_UNITS: dict[str, str] = {
    "lowest_stable_speed": "rad/s", "lowest_stable_flow": "m^3/s", "swash_angle": "rad", "supply_pressure": "Pa",
    "temperature": "K", "damping_ratio": "1", "natural_frequency": "rad/s", "breakaway_supply_pressure": "Pa", "start_supply_pressure": "Pa",
    "worst_at_supply_pressure": "Pa", "level": "1", "step_down_floor": "m^3/s", "step_down_floor_speed": "rad/s",
    "load_flow": "m^3/s", "viscosity": "Pa*s", "min_ramp_down_time": "s", "min_ramp_down_to_flow": "m^3/s",
    "lowest_smooth_flow": "m^3/s", "max_speed_ripple": "1", "speed_ripple": "1", "mean_speed": "rad/s", "top_flow": "m^3/s",
}


def rating_document(rating: Rating, design: str, generated: datetime.date | None) -> dict[str, Any]:
    """The rating as JSON-ready data, SI units; per-angle rows use judge's key names;
    ``generated`` null unless a date was asked for (:func:`plate_date`).

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)
    design
        the design's name
    generated
        the plate's date, or None

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    return envelope("nameplate", RATING_UNITS, {
        "design": design,
        "generated": generated.isoformat() if generated is not None else None,
        "range": {"supply_pressure": list(rating.supply_pressure_range), "swash_angle": list(rating.swash_angle_range),
                  **({"temperature": list(rating.temperature_range)} if rating.temperature_range is not None else {})},
        "rating": {
            "lowest_stable_speed": json_number(rating.lowest_stable_speed),
            "lowest_stable_flow": json_number(rating.lowest_stable_flow),
            "any_flow_stable": bool(math.isfinite(rating.lowest_stable_flow) and rating.lowest_stable_flow <= 0),
            "at": {"swash_angle": json_number(rating.speed_at[0]), "supply_pressure": json_number(rating.speed_at[1]),
                   "any_supply_pressure": rating.speed_at_any_pressure,
                   **({"temperature": rating.speed_temperature} if rating.speed_temperature is not None else {})},
            "lowest_stable_flow_at": {**({"temperature": rating.flow_temperature}
                                         if rating.flow_temperature is not None else {}),
                                      "swash_angle": json_number(rating.flow_at[0]),
                                      "supply_pressure": json_number(rating.flow_at[1])},
            "fidelity": str(rating.fidelity),
            "not_rated": rating.not_rated or None,
            "closed_form": _closed_form_document(rating.closed_form),
        },
        **({"confidence": {"level": rating.confidence.confidence, "samples": rating.confidence.samples,
                           "seed": rating.confidence.seed,
                           "lowest_stable_speed": rating.confidence.lowest_stable_speed,
                           "lowest_stable_flow": rating.confidence.lowest_stable_flow,
                           "fidelity": str(rating.confidence.fidelity)}}
           if rating.confidence is not None else {}),
        **({"low_speed": _low_speed_document(rating)} if rating.step_down is not None else {}),
        "rows": [
            {
                "swash_angle": row.swash_angle,
                "damping_ratio": row.damping_ratio,
                "natural_frequency": row.natural_frequency,
                "lowest_stable_speed": json_number(row.lowest_stable_speed),
                "lowest_stable_flow": json_number(row.lowest_stable_flow),
                "worst_at_supply_pressure": json_number(row.worst_flow_pressure),
                "breaks_away": row.breaks_away,
                "breakaway_supply_pressure": row.breakaway_pressure,
                "starts_everywhere": bool(row.start_pressure < rating.supply_pressure_range[1]),
                "start_supply_pressure": json_number(row.start_pressure),
            }
            for row in rating.rows
        ],
    })


def _closed_form_document(plate: Any) -> dict[str, Any] | None:
    """The paper's closed-form headline beside a plate rated on the engine (None at linear)."""
    if plate is None:
        return None

    def at(place: tuple[float, float], temperature: float | None) -> dict[str, Any]:
        return {**({"temperature": temperature} if temperature is not None else {}),
                "swash_angle": json_number(place[0]), "supply_pressure": json_number(place[1])}

    flow = plate.lowest_stable_flow
    return {"lowest_stable_speed": json_number(plate.lowest_stable_speed), "lowest_stable_flow": json_number(flow),
            "any_flow_stable": bool(math.isfinite(flow) and flow <= 0),
            "at": {**at(plate.speed_at, plate.speed_temperature), "any_supply_pressure": plate.speed_at_any_pressure},
            "lowest_stable_flow_at": at(plate.flow_at, plate.flow_temperature)}


def _step_down_document(points: Any) -> list[dict[str, Any]]:
    """Each operating point's step-down floor with its conditions (:mod:`hydrocreep.engines.load_changes`)."""
    floor = points.floor
    return [{"point": name, "load_flow": float(points.load_flows[k]), "supply_pressure": float(points.supply_pressures[k]),
             "swash_angle": float(points.swash_angles[k]), "step_down_floor": json_number(floor.flow[k]),
             "step_down_floor_speed": json_number(floor.speed[k]),
             "conditions": {"fidelity": str(floor.fidelity), "cavitation": points.cavitation,
                            "from": "the steady state at the point's load flow",
                            "viscosity": float(points.viscosities[k])},
             "not_reported": str(floor.reason[k]) or None,
             **(_ramp_document(points, k) if points.ramp is not None else {})}
            for k, name in enumerate(points.names)]


def _ramp_document(points: Any, k: int) -> dict[str, Any]:
    """A point's ``min_ramp_down_time`` beside its floor, with its conditions."""
    entry = ramp_down_entry(points.ramp, k, points.cavitation)
    entry["min_ramp_down_time_conditions"]["viscosity"] = float(points.viscosities[k])
    return entry


#: Why a throttle-loaded plate has no running-smoothness rating.
SMOOTHNESS_NOT_RATED = ("not rated: the speed ripple is that of the pistons' steady running at a constant load flow, "
                        "and this load is a throttle")

#: The model of the running-smoothness rating, said with every value of it.
SMOOTHNESS_MODEL = ("discrete pistons, Coulomb friction; the periodic steady state at a constant load flow, "
                    "which must not cavitate (P_B > 0 throughout)")


def _oil_text(viscosity: float) -> str:
    return f"oil {quantity_text(viscosity, 'Pa*s')}" if math.isfinite(viscosity) else "oil viscosity not known"


#: The columns of the data sheet's low-speed table.
LOW_SPEED_COLUMNS = ("use", "floor", "at", "conditions")


#: Why a plate has no lowest stable speed and flow, by :attr:`Rating.not_rated`.
NOT_RATED = {"no-breakaway": "the rotor breaks away nowhere in the range",
             "invalid-friction": "the friction data contradict each other: T_c >= T_s"}


def not_rated_text(rating: Rating) -> str:
    """Why the plate has no lowest stable speed and flow (:data:`NOT_RATED`).

    Parameters
    ----------
    rating
        Rating, the plate

    Returns
    -------
    text : str
        the reason, a clause
    """
    return NOT_RATED[rating.not_rated or "no-breakaway"]


def _at(swash_angle: float, supply_pressure: float) -> str:
    return f"{quantity_text(swash_angle, 'rad')}, {quantity_text(supply_pressure, 'Pa')}"


def _speed_at(rating: Rating) -> str:
    """Where the worst lowest stable speed is: its swash angle and supply pressure, or its angle
    alone where every supply pressure of the range gives the same speed."""
    if rating.speed_at_any_pressure:
        return f"{quantity_text(rating.speed_at[0], 'rad')}, every supply pressure in range"
    return _at(*rating.speed_at)


def low_speed_block(rating: Rating) -> list[tuple[str, str, str, str]]:
    """The data sheet's low-speed table, a row a use: ``(use, floor, at, conditions)``: which
    floor governs it, with its unit, where it holds (the worst condition over the rated range,
    or the operating point a load change starts from) and under which conditions (the oil's
    viscosity, the load and its cavitation model, the fidelity); empty without a spec.

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)

    Returns
    -------
    rows : list[tuple[str, str, str, str]]
        list of (use, floor, at, conditions), the texts
    """
    if rating.step_down is None:
        return []
    load = f"{rating.load_type} load"
    if math.isfinite(rating.lowest_stable_flow):
        starting = ("start from standstill", _flow_text(rating.lowest_stable_flow), _at(*rating.flow_at),
                    f"worst over the rated range; {_oil_text(rating.flow_viscosity)}; {load}; {_plate_model(rating)}")
    else:
        starting = ("start from standstill", "–", "–", not_rated_text(rating))
    points = rating.step_down
    rows = [starting]
    for k, name in enumerate(points.names):
        at = _at(points.swash_angles[k], points.supply_pressures[k])
        oil = _oil_text(float(points.viscosities[k]))
        conditions = step_down_conditions(float(points.load_flows[k]), load_of(points.floor, k, points.cavitation),
                                          getattr(points.floor, "fidelity", Fidelity.LINEAR))
        why = f": {step_down_floor_meaning(points.floor, k)}" if str(points.floor.reason[k]) else ""
        rows.append((f"step down from {printable(name)}", step_down_floor_value(points.floor, k), at,
                     f"{conditions}; {oil}{why}"))
    for k, name in enumerate(points.names if points.ramp is not None else []):
        ramp = points.ramp
        conditions = ramp_down_conditions(float(points.load_flows[k]), float(ramp.to_flow[k]),
                                          load_of(ramp, k, points.cavitation), ramp.fidelity)
        rows.append((f"ramp down from {printable(name)}", ramp_down_value(ramp, k),
                     _at(points.swash_angles[k], points.supply_pressures[k]),
                     f"{conditions}; {_oil_text(float(points.viscosities[k]))}"
                     + (f": {ramp_down_meaning(ramp, k)}" if str(ramp.reason[k]) else "")))
    rows.append(_smooth_row(rating))
    return rows


def _searched(count: int) -> str:
    """How many conditions of the rated range the smoothness was judged at: ``1 condition``,
    ``212 conditions: a grid, refined in swash angle``."""
    return "1 condition" if count == 1 else f"{count:,} conditions: a grid, refined in swash angle"


def _smooth_row(rating: Rating) -> tuple[str, str, str, str]:
    """The running-smoothness row of the low-speed table."""
    smooth = rating.smooth
    if smooth is None:
        return ("smooth running", "not rated", "–", SMOOTHNESS_NOT_RATED.removeprefix("not rated: "))
    load = f"{rating.load_type} load"
    limit = f"{significant(100 * smooth.limit)} %"
    conditions = (f"worst over the rated range ({_searched(smooth.conditions)}); "
                  f"{_oil_text(smooth.viscosity)}; {load}; {SMOOTHNESS_MODEL}")
    if smooth.reason:
        return ("smooth running", "not rated", _at(smooth.swash_angle, smooth.supply_pressure),
                f"for a speed ripple within {limit}: {smooth.reason}; {conditions}")
    note = "" if smooth.monotone else "; the ripple does not fall with the flow throughout the scan above it"
    return ("smooth running", _flow_text(smooth.flow), _at(smooth.swash_angle, smooth.supply_pressure),
            (f"speed ripple (max - min)/mean within {limit} from there up to {_flow_text(smooth.top)}, the largest "
             f"load flow of the points; {conditions}{note}"))


def _plate_model(rating: Rating) -> str:
    """The model the plate's lowest stable speeds and flows rest on, in words."""
    if rating.fidelity == Fidelity.NONLINEAR:
        return "the exact engine's creep boundary (nonlinear fidelity)"
    if rating.load_type == "throttle":
        return "closed form with the throttle re-linearised at the opening on its creep boundary, as judge"
    return "closed form of the linear model, Eq. 35-36"


def _low_speed_document(rating: Rating) -> dict[str, Any]:
    """:func:`low_speed_block` as JSON: every value with its conditions, SI."""
    return {
        "starting": {"governs": "a start from standstill (start-up creep)",
                     "lowest_stable_flow": json_number(rating.lowest_stable_flow),
                     "conditions": {"swash_angle": json_number(rating.flow_at[0]),
                                    "supply_pressure": json_number(rating.flow_at[1]),
                                    "viscosity": json_number(rating.flow_viscosity), "load": rating.load_type,
                                    "fidelity": str(rating.fidelity), "worst_over": "the rated range"}},
        "step_down": {"governs": "a running rotor meeting a step down of the demand",
                      "points": _step_down_document(rating.step_down)},
        "smooth_running": _smooth_document(rating),
    }


def _smooth_document(rating: Rating) -> dict[str, Any]:
    """The running-smoothness rating as JSON, with its conditions, SI."""
    smooth = rating.smooth
    governs = "running smoothly (speed ripple)"
    if smooth is None:
        return {"governs": governs, "rated": False, "why": SMOOTHNESS_NOT_RATED}
    ripple = smooth.ripple
    return {"governs": governs, "rated": not smooth.reason,
            "lowest_smooth_flow": json_number(smooth.flow),
            "max_speed_ripple": smooth.limit,
            "speed_ripple": json_number(ripple.speed_ripple) if ripple is not None else None,
            "mean_speed": json_number(ripple.mean_speed) if ripple is not None else None,
            "monotone": smooth.monotone,
            "why": smooth.reason or None,
            "conditions": {"swash_angle": smooth.swash_angle, "supply_pressure": smooth.supply_pressure,
                           "viscosity": smooth.viscosity, "load": rating.load_type, "top_flow": smooth.top,
                           "fidelity": "piston", "friction": "coulomb", "cavitation": "none (P_B > 0 throughout)",
                           "worst_over": f"the rated range ({_searched(smooth.conditions)})"}}


def step_down_lines(rating: Rating) -> list[str]:
    """The step-down floor of each operating point, a sentence each (none without a spec).

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)

    Returns
    -------
    lines : list[str]
        list of sentences
    """
    points = rating.step_down
    if points is None:
        return []
    return [f"{printable(name)} ({_at(points.swash_angles[k], points.supply_pressures[k])}): "
            + step_down_floor_text(points.floor, k, float(points.load_flows[k]), points.cavitation)
            for k, name in enumerate(points.names)]


def render_rating_json(rating: Rating, design: str, generated: datetime.date | None) -> str:
    """The rating as hydrocreep's JSON document (:func:`rating_document`, SI).

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)
    design
        the design's name
    generated
        the plate's date, or None

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    return json_text(rating_document(rating, design, generated))


def render_rating_csv(rating: Rating, design: str, generated: datetime.date | None, units: str = "si") -> str:
    """The per-angle table as CSV, one row a swash angle (tidy), the JSON document's keys as
    columns, each headed by its name and unit in the system ``units`` (SI unless named); the
    headline rating is in the JSON.

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)
    design
        the design's name
    generated
        the plate's date, or None
    units
        the unit system, ``si``, ``engineering`` or ``imperial``

    Returns
    -------
    text : str
        the CSV table
    """
    from hydrocreep.report.tidy import tidy_csv

    return tidy_csv(rating_document(rating, design, generated)["rows"], RATING_UNITS, units)


def _pressure_cell(pressure: float, P_min: float, P_max: float) -> str:
    """Above which supply pressure [Pa] of the rated range ``[P_min, P_max]`` something holds at
    a swash angle (the rotor breaks away; the pistons start it at every angle): ``yes`` (the whole
    range), ``above 8.236 MPa``, or ``never in range``."""
    if not pressure < P_max:
        return "never in range"
    if pressure <= P_min:
        return "yes"
    return f"above {quantity_text(pressure, 'Pa')}"


def _headline(rating: Rating) -> list[tuple[str, str]]:
    speed, flow = rating.lowest_stable_speed, rating.lowest_stable_flow
    if not math.isfinite(speed):
        return [("Lowest stable speed", f"– ({not_rated_text(rating)})"),
                ("Lowest stable flow", "–")]
    def oil(temperature: float | None) -> str:
        return "" if temperature is None else f", {quantity_text(temperature, 'K')}"

    return [
        ("Lowest stable speed", (f"{quantity_text(speed, 'rad/s')}  "
         f"(at {_speed_at(rating)}{oil(rating.speed_temperature)})")),
        ("Lowest stable flow", (f"{_flow_text(flow)}  (at {_at(*rating.flow_at)}{oil(rating.flow_temperature)})")),
    ]


def _smooth_headline(rating: Rating) -> list[tuple[str, str]]:
    """The plate's running-smoothness line: the lowest smooth flow and where it is worst."""
    smooth = rating.smooth
    if smooth is None or smooth.reason or not math.isfinite(smooth.flow):
        return []
    return [("Lowest smooth flow", (f"{_flow_text(smooth.flow)}  (at {_at(smooth.swash_angle, smooth.supply_pressure)}; "
                                    f"speed ripple within {significant(100 * smooth.limit)} %)"))]


def _fidelity_rows(rating: Rating) -> list[tuple[str, str]]:
    """At nonlinear fidelity: which model the plate's values rest on, and the paper's closed
    form beside them (none at linear fidelity, whose plate is the closed form)."""
    paper = rating.closed_form
    if paper is None:
        return []
    if math.isfinite(paper.lowest_stable_speed):
        values = f"{quantity_text(paper.lowest_stable_speed, 'rad/s')}, {_flow_text(paper.lowest_stable_flow)} (Eq. 35-36)"
    else:
        values = f"– ({not_rated_text(rating)})"
    return [("Fidelity", "nonlinear: the exact engine's creep boundary"),
            ("Paper's closed form", values)]


def _confidence_rows(rating: Rating) -> list[tuple[str, str]]:
    c = rating.confidence
    if c is None:
        return []
    # the units drawn are rated at the plate's fidelity; said where they are not (a plate on the
    # engine whose units were rated on the closed form)
    share = f"{100 * c.confidence:g} % of units" + (", closed form" if c.fidelity != rating.fidelity else "")
    return [(f"Lowest stable speed, {share}", quantity_text(c.lowest_stable_speed, "rad/s")),
            (f"Lowest stable flow, {share}", (f"{_flow_text(c.lowest_stable_flow)}  ({c.samples:,} units drawn, "
                                              f"seed {c.seed})"))]


def _temperature_rows(rating: Rating) -> list[tuple[str, str]]:
    if rating.temperature_range is None:
        return []
    return [("Oil temperature", _range_text(*rating.temperature_range, "K"))]


def render_rating_markdown(rating: Rating, design: str, generated: datetime.date | None) -> str:
    """The rating as Markdown: the plate's table, then the per-angle table.

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)
    design
        the design's name
    generated
        the plate's date, or None

    Returns
    -------
    text : str
        the Markdown
    """
    P, d = rating.supply_pressure_range, rating.swash_angle_range
    lines = [
        f"## Rating: {markdown_text(design)}",
        "",
        "| | |",
        "|---|---|",
        f"| Supply pressure | {_range_text(*P, 'Pa')} |",
        f"| Swash angle | {_range_text(*d, 'rad')} |",
        *(f"| {name} | {value} |" for name, value in _temperature_rows(rating)),
    ]
    lines += [f"| **{name}** | **{value}** |"
              for name, value in [*_headline(rating), *_fidelity_rows(rating), *_smooth_headline(rating), *_confidence_rows(rating)]]
    lines += [f"| Generated | {_generated(generated)} |", ""]
    if math.isfinite(rating.lowest_stable_flow) and rating.lowest_stable_flow <= 0:
        lines += [f"A lowest stable flow of 0 means {ANY_FLOW_NOTE}.", ""]
    lines += [(f"| swash angle [{unit_of('rad')}] | ζ | lowest stable speed [{unit_of('rad/s')}] | lowest stable flow "
               f"[{unit_of('m^3/s')}] | breaks away | starts at every angle |"),
              "|--:|--:|--:|--:|---|---|"]
    for row in rating.rows:
        lines.append(
            f"| {significant(convert(row.swash_angle, 'rad'))} | {significant(row.damping_ratio)} | "
            f"{significant(convert(row.lowest_stable_speed, 'rad/s'))} | {flow_text(row.lowest_stable_flow)} | "
            f"{_pressure_cell(row.breakaway_pressure, *P)} | {_pressure_cell(row.start_pressure, *P)} |"
        )
    block = low_speed_block(rating)
    if block:
        lines += ["", "### Low-speed data: which floor governs which use", "",
                  "| " + " | ".join(LOW_SPEED_COLUMNS) + " |", "|---|---|---|---|"]
        lines += ["| " + " | ".join(markdown_text(cell) for cell in row) + " |" for row in block]
        lines += ["", *(f"- {markdown_text(note)}" for note in LOW_SPEED_NOTES)]
    return "\n".join(lines) + "\n"


def rating_renderables(rating: Rating, design: str, generated: datetime.date | None,
                       from_points: bool = False) -> list[Any]:
    """What ``nameplate`` shows: a note when the range came from the operating points, the
    plate and the per-angle table.

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)
    design
        the design's name
    generated
        the plate's date, or None
    from_points
        whether the ranges were taken from the operating points

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from rich.text import Text

    note = [Text("(no 'rating' in the spec: the range spans its operating points)")] if from_points else []
    return [*note, rating_panel(rating, design, generated)]


def rating_panel(rating: Rating, design: str, generated: datetime.date | None) -> Any:
    """A rich renderable that looks like a rating plate, with the per-angle table beneath.

    Parameters
    ----------
    rating
        Rating, the nameplate (SI)
    design
        the design's name
    generated
        the plate's date, or None

    Returns
    -------
    panel : Any
        a rich renderable
    """
    from rich.console import Group
    from rich.panel import Panel
    from rich.table import Table
    from rich.text import Text

    from hydrocreep.report.cells import Unbroken

    plate = Table.grid(padding=(0, 2))
    plate.add_column(style="bold")
    plate.add_column()
    P, d = rating.supply_pressure_range, rating.swash_angle_range
    plate.add_row("Design", Text(printable(design)))
    plate.add_row("Supply pressure", Unbroken(_range_text(*P, "Pa")))
    plate.add_row("Swash angle", Unbroken(_range_text(*d, "rad")))
    for name, value in _temperature_rows(rating):
        plate.add_row(name, Unbroken(value))
    for name, value in [*_headline(rating), *_fidelity_rows(rating), *_smooth_headline(rating), *_confidence_rows(rating)]:
        plate.add_row(Text(name, style="bold cyan"), Unbroken(value, style="bold"))
    plate.add_row("Generated", _generated(generated).replace(", ", " · "))
    notes = []
    if math.isfinite(rating.lowest_stable_flow) and rating.lowest_stable_flow <= 0:
        notes.append(Text(f"Lowest stable flow 0: {ANY_FLOW_NOTE}.", style="italic"))
    never = [row for row in rating.rows if not row.breaks_away]
    if never:
        angles = ", ".join(significant(convert(row.swash_angle, "rad")) for row in never)
        notes.append(Text(f"At {angles} {unit_of('rad')} the rotor never breaks away in this pressure range.",
                          style="magenta"))
    blocked = [row for row in rating.rows if row.breaks_away and not row.start_pressure < rating.supply_pressure_range[1]]
    if blocked:
        angles = ", ".join(significant(convert(row.swash_angle, "rad")) for row in blocked)
        notes.append(Text(f"At {angles} {unit_of('rad')} the pistons cannot break the resting rotor away at every "
                          "rotor angle anywhere in this pressure range (rule cannot-start): a rotor that stops "
                          "there may never restart.", style="magenta"))
    from hydrocreep.report.table import FittedTables

    rows = rating.rows
    columns = {
        "delta": (f"δ [{unit_of('rad')}]", True, [significant(convert(row.swash_angle, "rad")) for row in rows]),
        "zeta": ("ζ", True, [significant(row.damping_ratio) for row in rows]),
        "speed": (f"ω_L\n[{unit_of('rad/s')}]", True,
                  [significant(convert(row.lowest_stable_speed, "rad/s")) for row in rows]),
        "flow": (f"Q_BL\n[{unit_of('m^3/s')}]", True, [flow_text(row.lowest_stable_flow) for row in rows]),
        "away": ("breaks away", False, [_pressure_cell(row.breakaway_pressure, *P) for row in rows]),
        "start": ("starts at\nevery angle", False, [_pressure_cell(row.start_pressure, *P) for row in rows]),
    }
    # the widest layout that fits the console, so that no cell is ever cut or wrapped
    table = FittedTables(columns, ((("delta", "zeta", "speed", "flow", "away", "start"),),
                                   (("delta", "zeta", "speed", "flow"), ("delta", "away", "start"))))
    panel = Panel(plate, title=Text("hydrocreep rating plate", style="bold"), expand=False, border_style="cyan")
    return Group(panel, *notes, Text("per swash angle (worst over the pressure range)"), table,
                 *_low_speed_table(rating))


def _low_speed_table(rating: Rating) -> list[Any]:
    """The low-speed block as a rich table (use | floor | at | conditions), its cells wrapped
    only between a number-and-unit group and the next."""
    from rich.table import Table
    from rich.text import Text

    from hydrocreep.report.cells import Unbroken

    block = low_speed_block(rating)
    if not block:
        return []

    class Layout:
        """The four columns where the console leaves the conditions room (at least
        :data:`_WIDE` columns), else the use beside its floor, place and conditions stacked."""

        def __rich_console__(self, console: Any, options: Any) -> Any:
            if options.max_width >= _WIDE:
                table = Table(*LOW_SPEED_COLUMNS, show_lines=True)
                for row in block:
                    table.add_row(*(Unbroken(cell) for cell in row))
            else:
                table = Table(LOW_SPEED_COLUMNS[0], " · ".join(LOW_SPEED_COLUMNS[1:]), show_lines=True)
                for use, floor, at, conditions in block:
                    table.add_row(Unbroken(use), Unbroken(f"{floor}\nat {at}\n{conditions}"))
            yield table

    return [Text("low-speed data: which floor governs which use", style="bold"), Layout(),
            *(Text(line, style="dim") for line in LOW_SPEED_NOTES)]


#: The narrowest console that shows the low-speed table in its four columns.
_WIDE = 100


#: What the floors of the low-speed table mean, said once beneath it.
LOW_SPEED_NOTES = (
    "step down: a step of the demand below the floor stops the running rotor",
    ("ramp down: every ramp down to the lowest stable flow lasting at least this keeps the rotor turning "
     "(0 s: even a step does)"),
)

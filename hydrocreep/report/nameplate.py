"""Renderers of a nameplate rating: a rating-plate panel, JSON (SI) and Markdown."""

from __future__ import annotations

import datetime
import json
import math
from collections.abc import Mapping
from typing import Any

from hydrocreep import __version__
from hydrocreep.rating import Rating
from hydrocreep.report.display import degrees, json_number, litres_per_minute, megapascal, rpm, significant
from hydrocreep.report.safe_text import markdown_text, printable

__all__ = ["rating_document", "render_rating_json", "render_rating_markdown", "rating_panel", "rating_renderables",
           "ANY_FLOW_NOTE", "plate_date"]

ANY_FLOW_NOTE = "any positive load flow is stable there: the leakage alone keeps the rotor above the lowest stable speed"


def _range_text(low: float, high: float, convert: Any, unit: str) -> str:
    if low == high:
        return f"{significant(convert(low))} {unit}"
    return f"{significant(convert(low))} – {significant(convert(high))} {unit}"


def _flow_text(flow: float) -> str:
    if not math.isfinite(flow):
        return "–"
    return "0 L/min (any flow)" if flow <= 0 else f"{significant(litres_per_minute(flow))} L/min"




def plate_date(asked: bool, environment: Mapping[str, str]) -> datetime.date | None:
    """The date a plate carries, so that the same spec gives the same plate every day: none
    unless ``asked`` or ``SOURCE_DATE_EPOCH`` is set in ``environment``; then the UTC date of
    SOURCE_DATE_EPOCH (whole seconds since 1970-01-01 00:00 UTC, as
    https://reproducible-builds.org/specs/source-date-epoch/ defines it), else today's."""
    from hydrocreep.errors import InputError

    epoch = environment.get("SOURCE_DATE_EPOCH")
    if epoch is None:
        return datetime.date.today() if asked else None
    if not (epoch.isascii() and epoch.isdecimal()):
        raise InputError(f"SOURCE_DATE_EPOCH is a whole number of seconds since 1970-01-01 00:00 UTC; got "
                         f"{printable(epoch)!r}")
    try:
        return datetime.datetime.fromtimestamp(int(epoch), tz=datetime.timezone.utc).date()
    except (OverflowError, OSError, ValueError):
        raise InputError(f"SOURCE_DATE_EPOCH {epoch[:30]} is beyond the dates this system can write") from None


def _generated(generated: datetime.date | None) -> str:
    """The plate's 'generated' line: the tool's version, and the date where one was asked for."""
    return f"{generated.isoformat()}, hydrocreep {__version__}" if generated is not None else f"hydrocreep {__version__}"


def rating_document(rating: Rating, design: str, generated: datetime.date | None) -> dict[str, Any]:
    """The rating as JSON-ready data, SI units; per-angle rows use judge's key names;
    ``generated`` null unless a date was asked for (:func:`plate_date`)."""
    return {
        "tool": "hydrocreep",
        "version": __version__,
        "design": design,
        "generated": generated.isoformat() if generated is not None else None,
        "range": {"supply_pressure": list(rating.supply_pressure_range), "swash_angle": list(rating.swash_angle_range),
                  **({"temperature": list(rating.temperature_range)} if rating.temperature_range is not None else {})},
        "rating": {
            "lowest_stable_speed": json_number(rating.lowest_stable_speed),
            "lowest_stable_flow": json_number(rating.lowest_stable_flow),
            "any_flow_stable": bool(math.isfinite(rating.lowest_stable_flow) and rating.lowest_stable_flow <= 0),
            "at": {"swash_angle": json_number(rating.speed_at[0]), "supply_pressure": json_number(rating.speed_at[1]),
                   **({"temperature": rating.speed_temperature} if rating.speed_temperature is not None else {})},
            "lowest_stable_flow_at": {**({"temperature": rating.flow_temperature}
                                         if rating.flow_temperature is not None else {}),
                                      "swash_angle": json_number(rating.flow_at[0]),
                                      "supply_pressure": json_number(rating.flow_at[1])},
        },
        **({"confidence": {"level": rating.confidence.confidence, "samples": rating.confidence.samples,
                           "seed": rating.confidence.seed,
                           "lowest_stable_speed": rating.confidence.lowest_stable_speed,
                           "lowest_stable_flow": rating.confidence.lowest_stable_flow}}
           if rating.confidence is not None else {}),
        "units": {"lowest_stable_speed": "rad/s", "lowest_stable_flow": "m^3/s", "swash_angle": "rad",
                  "supply_pressure": "Pa", "damping_ratio": "1", "natural_frequency": "rad/s",
                  "breakaway_supply_pressure": "Pa"},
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
            }
            for row in rating.rows
        ],
    }


def render_rating_json(rating: Rating, design: str, generated: datetime.date | None) -> str:
    return json.dumps(rating_document(rating, design, generated), indent=2, allow_nan=False) + "\n"


def _breakaway_text(row: Any, P_min: float) -> str:
    if not row.breaks_away:
        return "never in range"
    if row.breakaway_pressure <= P_min:
        return "yes"
    return f"above {significant(megapascal(row.breakaway_pressure))} MPa"


def _headline(rating: Rating) -> list[tuple[str, str]]:
    speed, flow = rating.lowest_stable_speed, rating.lowest_stable_flow
    if not math.isfinite(speed):
        return [("Lowest stable speed", "– (the rotor breaks away nowhere in the range)"),
                ("Lowest stable flow", "–")]
    def oil(temperature: float | None) -> str:
        return "" if temperature is None else f", {significant(temperature - _CELSIUS_ZERO)} degC"

    return [
        ("Lowest stable speed", (f"{significant(rpm(speed))} rpm  "
         f"(at {significant(degrees(rating.speed_at[0]))} deg, {significant(megapascal(rating.speed_at[1]))} MPa"
         f"{oil(rating.speed_temperature)})")),
        ("Lowest stable flow", (f"{_flow_text(flow)}  "
         f"(at {significant(degrees(rating.flow_at[0]))} deg, {significant(megapascal(rating.flow_at[1]))} MPa"
         f"{oil(rating.flow_temperature)})")),
    ]


_CELSIUS_ZERO = 273.15


def _confidence_rows(rating: Rating) -> list[tuple[str, str]]:
    c = rating.confidence
    if c is None:
        return []
    share = f"{100 * c.confidence:g} % of units"
    return [(f"Lowest stable speed, {share}", f"{significant(rpm(c.lowest_stable_speed))} rpm"),
            (f"Lowest stable flow, {share}", (f"{_flow_text(c.lowest_stable_flow)}  ({c.samples:,} units drawn, "
                                              f"seed {c.seed})"))]


def _temperature_rows(rating: Rating) -> list[tuple[str, str]]:
    if rating.temperature_range is None:
        return []
    low, high = (t - _CELSIUS_ZERO for t in rating.temperature_range)
    return [("Oil temperature", _range_text(low, high, float, "degC"))]


def render_rating_markdown(rating: Rating, design: str, generated: datetime.date | None) -> str:
    P, d = rating.supply_pressure_range, rating.swash_angle_range
    lines = [
        f"## Rating: {markdown_text(design)}",
        "",
        "| | |",
        "|---|---|",
        f"| Supply pressure | {_range_text(*P, megapascal, 'MPa')} |",
        f"| Swash angle | {_range_text(*d, degrees, 'deg')} |",
        *(f"| {name} | {value} |" for name, value in _temperature_rows(rating)),
    ]
    lines += [f"| **{name}** | **{value}** |" for name, value in [*_headline(rating), *_confidence_rows(rating)]]
    lines += [f"| Generated | {_generated(generated)} |", ""]
    if math.isfinite(rating.lowest_stable_flow) and rating.lowest_stable_flow <= 0:
        lines += [f"A lowest stable flow of 0 means {ANY_FLOW_NOTE}.", ""]
    lines += ["| swash angle [deg] | ζ | lowest stable speed [rpm] | lowest stable flow [L/min] | breaks away |",
              "|--:|--:|--:|--:|---|"]
    for row in rating.rows:
        lines.append(
            f"| {significant(degrees(row.swash_angle))} | {significant(row.damping_ratio)} | "
            f"{significant(rpm(row.lowest_stable_speed))} | {_flow_text(row.lowest_stable_flow).removesuffix(' L/min')} | "
            f"{_breakaway_text(row, P[0])} |"
        )
    return "\n".join(lines) + "\n"


def rating_renderables(rating: Rating, design: str, generated: datetime.date | None,
                       from_points: bool = False) -> list[Any]:
    """What ``nameplate`` shows: a note when the range came from the operating points, the
    plate and the per-angle table."""
    from rich.text import Text

    note = [Text("(no 'rating' in the spec: the range spans its operating points)")] if from_points else []
    return [*note, rating_panel(rating, design, generated)]


def rating_panel(rating: Rating, design: str, generated: datetime.date | None) -> Any:
    """A rich renderable that looks like a rating plate, with the per-angle table beneath."""
    from rich.console import Group
    from rich.panel import Panel
    from rich.table import Table
    from rich.text import Text

    plate = Table.grid(padding=(0, 2))
    plate.add_column(style="bold")
    plate.add_column()
    P, d = rating.supply_pressure_range, rating.swash_angle_range
    plate.add_row("Design", Text(printable(design)))
    plate.add_row("Supply pressure", _range_text(*P, megapascal, "MPa"))
    plate.add_row("Swash angle", _range_text(*d, degrees, "deg"))
    for name, value in _temperature_rows(rating):
        plate.add_row(name, value)
    for name, value in [*_headline(rating), *_confidence_rows(rating)]:
        plate.add_row(Text(name, style="bold cyan"), Text(value, style="bold"))
    plate.add_row("Generated", _generated(generated).replace(", ", " · "))
    notes = []
    if math.isfinite(rating.lowest_stable_flow) and rating.lowest_stable_flow <= 0:
        notes.append(Text(f"Lowest stable flow 0: {ANY_FLOW_NOTE}.", style="italic"))
    never = [row for row in rating.rows if not row.breaks_away]
    if never:
        angles = ", ".join(significant(degrees(row.swash_angle)) for row in never)
        notes.append(Text(f"At {angles} deg the rotor never breaks away in this pressure range.", style="magenta"))
    from hydrocreep.report.table import FittedTables

    rows = rating.rows
    columns = {
        "delta": ("δ [deg]", True, [significant(degrees(row.swash_angle)) for row in rows]),
        "zeta": ("ζ", True, [significant(row.damping_ratio) for row in rows]),
        "speed": ("ω_L\n[rpm]", True, [significant(rpm(row.lowest_stable_speed)) for row in rows]),
        "flow": ("Q_BL\n[L/min]", True, [_flow_text(row.lowest_stable_flow).removesuffix(" L/min") for row in rows]),
        "away": ("breaks away", False, [_breakaway_text(row, P[0]) for row in rows]),
    }
    # the widest layout that fits the console, so that no cell is ever cut or wrapped
    table = FittedTables(columns, ((("delta", "zeta", "speed", "flow", "away"),),
                                   (("delta", "zeta", "speed", "flow"), ("delta", "away"))))
    panel = Panel(plate, title=Text("hydrocreep rating plate", style="bold"), expand=False, border_style="cyan")
    return Group(panel, *notes, Text("per swash angle (worst over the pressure range)"), table)

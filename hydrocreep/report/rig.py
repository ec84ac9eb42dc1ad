"""Renderers of rig work: a measured run against the model (``simulate --compare``) and a fit
of coefficients to runs (``hydrocreep fit``)."""

from __future__ import annotations

import json
import math
from typing import Any

from hydrocreep.fitting import FitResult
from hydrocreep.report.display import json_number, megapascal, rpm, significant
from hydrocreep.report.safe_text import printable
from hydrocreep.rig import RunComparison

__all__ = ["comparison_document", "comparison_renderables", "fit_document", "render_fit_json", "fit_renderables",
           "suggestion"]


def comparison_document(comparison: RunComparison) -> dict[str, Any]:
    """The comparison as JSON-ready data, SI."""
    c = comparison
    return {name: json_number(value) for name, value in (
        ("file", c.run.file), ("breakaway_time", c.run.breakaway_time), ("samples", int(c.run.time.size)),
        ("rms_speed", c.rms_speed), ("peak_speed_error", c.peak_speed_error), ("rms_load_pressure", c.rms_load_pressure),
        ("measured_peak_speed", c.measured_peak), ("simulated_peak_speed", c.simulated_peak),
        ("measured_peak_time", c.measured_peak_time), ("simulated_peak_time", c.simulated_peak_time),
        ("measured_stops", c.measured_stops), ("simulated_stops", c.simulated_stops),
        ("measured_creep_period", c.measured_creep_period), ("simulated_creep_period", c.simulated_creep_period),
    )}


def comparison_renderables(comparison: RunComparison) -> list[Any]:
    from rich.table import Table
    from rich.text import Text

    c = comparison

    def ms(value: float) -> str:
        return "–" if not math.isfinite(value) else f"{significant(value * 1000)} ms"

    heading = Text(f"measured {printable(c.run.file)} against the model", style="bold")
    table = Table()
    for header in ("", "measured", "simulated"):
        table.add_column(Text(header), justify="left" if not header else "right")
    table.add_row("peak speed", f"{significant(rpm(c.measured_peak))} rpm", f"{significant(rpm(c.simulated_peak))} rpm")
    table.add_row("peak time", ms(c.measured_peak_time), ms(c.simulated_peak_time))
    table.add_row("stops", str(c.measured_stops), str(c.simulated_stops))
    table.add_row("creep period", ms(c.measured_creep_period), ms(c.simulated_creep_period))
    lines = [f"speed error: RMS {significant(rpm(c.rms_speed))} rpm, largest {significant(rpm(c.peak_speed_error))} rpm "
             f"over {c.run.time.size} samples (breakaway at t = {significant(c.run.breakaway_time)} s of the file)"]
    if math.isfinite(c.rms_load_pressure):
        lines.append(f"load-pressure error: RMS {significant(megapascal(c.rms_load_pressure))} MPa")
    return [heading, table, *lines]


def suggestion(result: FitResult) -> str | None:
    """The run that would separate what the data leave open."""
    if not result.not_identifiable:
        return None
    return ("add a start-up at another load flow or supply pressure: the open combinations weigh the "
            "coefficients differently there")


def fit_document(result: FitResult) -> dict[str, Any]:
    """The fit as the JSON contract gives it, SI."""
    return {
        "parameters": {path: {"value": value, "stderr": json_number(error), "unit": unit, "initial": initial}
                       for path, value, error, unit, initial in zip(result.parameters, result.values, result.stderr,
                                                                    result.units, result.initial)},
        "correlation": [[json_number(float(x)) for x in row] for row in result.correlation],
        "runs": [{"file": file, "point": point, "rms_speed": rms} for file, point, rms in result.runs],
        "identifiable": result.identifiable,
        "not_identifiable": result.not_identifiable,
        "singular_values": result.singular_values,
        "residual_rms": result.residual_rms,
        "suggestion": suggestion(result),
    }


def render_fit_json(result: FitResult) -> str:
    return json.dumps(fit_document(result), indent=2, allow_nan=False) + "\n"


def fit_renderables(result: FitResult) -> list[Any]:
    from rich.table import Table
    from rich.text import Text

    table = Table(title=Text("fitted coefficients (SI)"), title_justify="left")
    for header in ("parameter", "spec", "fitted", "standard error", "unit"):
        table.add_column(Text(header), justify="left" if header in ("parameter", "unit") else "right")
    for path, initial, value, error, unit in zip(result.parameters, result.initial, result.values, result.stderr,
                                                 result.units):
        table.add_row(path, f"{initial:.5g}", f"{value:.5g}", f"{error:.2g}", unit)
    runs = Table(title=Text("runs"), title_justify="left")
    for header in ("file", "point", "RMS speed error"):
        runs.add_column(Text(header), justify="right" if header.startswith("RMS") else "left")
    for file, point, rms in result.runs:
        runs.add_row(Text(printable(file)), Text(printable(point)), f"{significant(rpm(rms))} rpm")
    out: list[Any] = [table, runs]
    if len(result.parameters) > 1:
        correlation = Table(title=Text("correlation"), title_justify="left")
        correlation.add_column("")
        for k in range(len(result.parameters)):
            correlation.add_column(str(k + 1), justify="right")
        for k, row in enumerate(result.correlation):
            correlation.add_row(f"{k + 1} {result.parameters[k]}", *(f"{x:+.3f}" for x in row))
        out.append(correlation)
    out += [f"identifiable: {', '.join(result.identifiable) or 'none'}"]
    out += [f"not identifiable from these runs: {item}" for item in result.not_identifiable]
    advice = suggestion(result)
    if advice:
        out.append(advice)
    return out

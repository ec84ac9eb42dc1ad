"""``hydrocreep breakaway``'s reports: each run's port pressures just before its start and its
T_s, the mean and spread over the runs (text and JSON)."""

from __future__ import annotations

import math
from typing import Any

from hydrocreep.studies.breakaway import BreakawayEstimate

__all__ = ["breakaway_renderables", "render_breakaway_json"]

MPA = 1e6


def breakaway_renderables(estimate: BreakawayEstimate) -> list[Any]:
    """The table of the runs and the sentence of the estimate.

    Parameters
    ----------
    estimate
        BreakawayEstimate, T_s over the runs, [N*m]

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from rich.table import Table

    table = Table(title=f"breakaway torque at point {estimate.point!r} (Sec. III.C.1)", title_justify="left")
    for column in ("run", "breakaway [s]", "sample [s]", "P_A [MPa]", "P_B [MPa]", "P_T [MPa]", "T_s [N*m]"):
        table.add_column(column, justify="left" if column == "run" else "right")
    for run in estimate.runs:
        table.add_row(run.file, f"{run.breakaway_time:.6g}", f"{run.time:.6g}", f"{run.supply_pressure / MPA:.4g}",
                      f"{run.load_pressure / MPA:.4g}", f"{run.tank_pressure / MPA:.4g}", f"{run.torque:.4g}")
    spread = ("one run: no spread" if math.isnan(estimate.spread)
              else f"spread (standard deviation) {estimate.spread:.3g} N*m, from {estimate.low:.4g} to {estimate.high:.4g}")
    line = (f"T_s = {estimate.mean:.4g} N*m over {len(estimate.runs)} run(s); {spread} "
            f"(|V_A| = {estimate.a * 1e6:.4g} cm^3/rev, |V_B| = {estimate.b * 1e6:.4g} cm^3/rev at {estimate.point})")
    return [table, line]


def _number(value: float) -> float | None:
    return None if math.isnan(value) else value


def render_breakaway_json(estimate: BreakawayEstimate) -> str:
    """The estimate as hydrocreep's JSON document (command ``breakaway``, SI).

    Parameters
    ----------
    estimate
        BreakawayEstimate, T_s over the runs, [N*m]

    Returns
    -------
    text : str
        the JSON document, SI, with a final newline
    """
    from hydrocreep.report.envelope import render_envelope

    units = {"static_friction_torque": "N*m", "spread": "N*m", "low": "N*m", "high": "N*m", "torque": "N*m",
             "displacement_A": "m^3/rev", "displacement_B": "m^3/rev", "breakaway_time": "s", "time": "s",
             "supply_pressure": "Pa", "load_pressure": "Pa", "tank_pressure": "Pa"}
    runs = [{"file": r.file, "breakaway_time": r.breakaway_time, "time": r.time, "supply_pressure": r.supply_pressure,
             "load_pressure": r.load_pressure, "tank_pressure": r.tank_pressure, "torque": r.torque}
            for r in estimate.runs]
    return render_envelope("breakaway", units, {
        "point": estimate.point, "static_friction_torque": estimate.mean, "spread": _number(estimate.spread),
        "low": estimate.low, "high": estimate.high, "displacement_A": estimate.a, "displacement_B": estimate.b,
        "runs": runs})

"""Renderers of rig work: a measured run against the model (``simulate --compare``) and a fit
of coefficients to runs (``hydrocreep fit``)."""

from __future__ import annotations

import math
from typing import Any

from hydrocreep.report.display import json_number, significant
from hydrocreep.report.envelope import envelope
from hydrocreep.report.json_text import json_text
from hydrocreep.report.unit_systems import quantity_text, value_text
from hydrocreep.specfile.safe_text import printable
from hydrocreep.studies.fit import FitResult
from hydrocreep.studies.rig import STEADY_WINDOW, RunComparison

__all__ = [
    "comparison_document",
    "comparison_renderables",
    "fit_document",
    "fit_renderables",
    "fit_units",
    "flow_lines",
    "flows_document",
    "render_fit_json",
    "start_up_document",
    "start_up_lines",
    "suggestion",
]


def comparison_document(comparison: RunComparison) -> dict[str, Any]:
    """The comparison as JSON-ready data, SI.

    Parameters
    ----------
    comparison
        RunComparison, the simulated run against the measured one (SI)

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    c = comparison
    return {name: json_number(value) for name, value in (
        ("file", c.run.file), ("breakaway_time", c.run.breakaway_time), ("samples", int(c.run.time.size)),
        ("rms_speed", c.rms_speed), ("peak_speed_error", c.peak_speed_error), ("rms_load_pressure", c.rms_load_pressure),
        ("measured_peak_speed", c.measured_peak), ("simulated_peak_speed", c.simulated_peak),
        ("measured_peak_time", c.measured_peak_time), ("simulated_peak_time", c.simulated_peak_time),
        ("measured_stops", c.measured_stops), ("simulated_stops", c.simulated_stops),
        ("measured_creep_period", c.measured_creep_period), ("simulated_creep_period", c.simulated_creep_period),
    )} | start_up_document(c) | {"flows": flows_document(c)}


def flows_document(comparison: RunComparison) -> dict[str, Any] | None:
    """The run's flows against the model's (:class:`~hydrocreep.studies.rig.FlowComparison`), SI;
    None where the run measured no flow.

    Parameters
    ----------
    comparison
        RunComparison, the simulated run against the measured one (SI)

    Returns
    -------
    document : dict[str, Any] | None
        dict, JSON-ready, flows [m^3/s], or None
    """
    f = comparison.flows
    if f is None:
        return None
    return {name: json_number(getattr(f, name)) for name in (
        "measured_supply_flow", "model_supply_flow", "measured_load_flow", "model_load_flow", "measured_tank_flow",
        "model_tank_flow", "implied_leakage", "model_leakage", "unaccounted_flow")}


def flow_lines(comparison: RunComparison) -> list[str]:
    """The flows as a sentence each, in L/min (none where the run measured no flow).

    Parameters
    ----------
    comparison
        RunComparison, the simulated run against the measured one (SI)

    Returns
    -------
    lines : list[str]
        list of sentences
    """
    f = comparison.flows
    if f is None:
        return []

    def lpm(value: float) -> str:
        return quantity_text(value, "m^3/s")

    return [(f"flows over the last {100 * STEADY_WINDOW:g} % of the run, measured (model): Q_A {lpm(f.measured_supply_flow)} "
            f"({lpm(f.model_supply_flow)}), Q_B {lpm(f.measured_load_flow)} ({lpm(f.model_load_flow)}), Q_T "
            f"{lpm(f.measured_tank_flow)} ({lpm(f.model_tank_flow)}); through no port (Q_A - Q_B - Q_T) "
            f"{lpm(f.unaccounted_flow)}"),
            (f"port B's leakage: {lpm(f.implied_leakage)} from the measured flow and speed (Eq. 7, 9, 10), "
            f"{lpm(f.model_leakage)} by Eq. 8 with the spec's C_s")]


def start_up_document(comparison: RunComparison) -> dict[str, Any]:
    """The paper's metrics of the comparison (:class:`~hydrocreep.studies.rig.StartUpMetrics`):
    SI, each error a fraction of the measured value.

    Parameters
    ----------
    comparison
        RunComparison, the simulated run against the measured one (SI)

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI, each error a fraction [-]
    """
    m = comparison.start_up
    return {name: json_number(getattr(m, name)) for name in (
        "steady_from", "measured_steady_speed", "simulated_steady_speed", "steady_speed_error",
        "measured_first_peak_speed", "simulated_first_peak_speed", "first_peak_speed_error",
        "measured_first_peak_time", "simulated_first_peak_time", "first_peak_time_error", "creep_period_error",
        "start_up_until", "rms_speed_start_up")}


def start_up_lines(comparison: RunComparison) -> list[str]:
    """The paper's metrics (its Tables 4 and 5) as sentences: each error is (simulated - measured)
    / measured, in %.

    Parameters
    ----------
    comparison
        RunComparison, the simulated run against the measured one (SI)

    Returns
    -------
    lines : list[str]
        list of sentences
    """
    m = comparison.start_up

    def percent(value: float) -> str:
        return "–" if not math.isfinite(value) else f"{100 * value:+.3g} %"

    def peak(time: float, speed: float) -> str:
        return "none" if not math.isfinite(speed) else f"{quantity_text(speed, 'rad/s')} at {significant(time * 1000)} ms"

    return [(f"steady speed (mean from {significant(m.steady_from * 1000)} ms, the last {100 * STEADY_WINDOW:g} % of "
            f"the run): measured {quantity_text(m.measured_steady_speed, 'rad/s')}, simulated "
            f"{quantity_text(m.simulated_steady_speed, 'rad/s')}, error {percent(m.steady_speed_error)}"),
            (f"first peak: measured {peak(m.measured_first_peak_time, m.measured_first_peak_speed)}, simulated "
            f"{peak(m.simulated_first_peak_time, m.simulated_first_peak_speed)}; errors: speed "
            f"{percent(m.first_peak_speed_error)}, time {percent(m.first_peak_time_error)}"),
            (f"creep period error {percent(m.creep_period_error)}; speed error over the start-up window (to "
            f"{significant(m.start_up_until * 1000)} ms, the measured run's first restart or its end): RMS "
            f"{quantity_text(m.rms_speed_start_up, 'rad/s')}")]


def comparison_renderables(comparison: RunComparison) -> list[Any]:
    """What ``simulate --compare`` shows: the table of the simulated run against the measured one, the paper's metrics and the flows.

    Parameters
    ----------
    comparison
        RunComparison, the simulated run against the measured one (SI)

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from rich.table import Table
    from rich.text import Text

    c = comparison

    def ms(value: float) -> str:
        return "–" if not math.isfinite(value) else f"{significant(value * 1000)} ms"

    heading = Text(f"measured {printable(c.run.file)} against the model, both on the run's samples", style="bold")
    table = Table()
    for header in ("", "measured", "simulated"):
        table.add_column(Text(header), justify="left" if not header else "right")
    table.add_row("largest peak", quantity_text(c.measured_peak, "rad/s"), quantity_text(c.simulated_peak, "rad/s"))
    table.add_row("largest peak first at", ms(c.measured_peak_time), ms(c.simulated_peak_time))
    table.add_row("stops", str(c.measured_stops), str(c.simulated_stops))
    table.add_row("creep period (sampled)", ms(c.measured_creep_period), ms(c.simulated_creep_period))
    lines = [(f"speed error: RMS {quantity_text(c.rms_speed, 'rad/s')}, largest {quantity_text(c.peak_speed_error, 'rad/s')} "
              f"over {c.run.time.size} samples (" + (f"from its first sample, t = {significant(c.run.breakaway_time)} s"
                                                       if c.run.from_first_sample else
                                                       f"breakaway at t = {significant(c.run.breakaway_time)} s")
              + " of the file)")]
    if math.isfinite(c.rms_load_pressure):
        lines.append(f"load-pressure error: RMS {quantity_text(c.rms_load_pressure, 'Pa')}")
    return [heading, table, *lines, *start_up_lines(c), *flow_lines(c)]


def suggestion(result: FitResult) -> str | None:
    """The run that would separate what the data leave open.

    Parameters
    ----------
    result
        FitResult, the fit

    Returns
    -------
    text : str | None
        the sentence, or None
    """
    if not result.not_identifiable:
        return None
    return ("add a start-up at another load flow or supply pressure: the open combinations weigh the "
            "coefficients differently there")


def fit_units(result: FitResult) -> dict[str, str]:
    """The SI unit of each quantity of the fit's document: each fitted parameter's (by its
    path, as ``parameters`` is keyed), and the speed errors'.

    Parameters
    ----------
    result
        FitResult, the fit

    Returns
    -------
    units : dict[str, str]
        each quantity -> its SI unit
    """
    return {**dict(zip(result.parameters, result.units)), "rms_speed": "rad/s", "residual_rms": "rad/s",
            "noise": "rad/s", "reduced_chi_square": "1", "correlation": "1", "steady_speed_error": "1",
            "first_peak_speed_error": "1", "first_peak_time_error": "1", "creep_period_error": "1",
            "start_up_until": "s", "rms_speed_start_up": "rad/s"}


def fit_document(result: FitResult) -> dict[str, Any]:
    """The fit as the JSON contract gives it, SI, in the envelope of every command.

    Parameters
    ----------
    result
        FitResult, the fit

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    return envelope("fit", fit_units(result), {
        "parameters": {path: {"value": value, "stderr": json_number(error), "unit": unit, "initial": initial}
                       for path, value, error, unit, initial in zip(result.parameters, result.values, result.stderr,
                                                                    result.units, result.initial)},
        "correlation": [[json_number(float(x)) for x in row] for row in result.correlation],
        "runs": [{"file": file, "point": point, "rms_speed": rms, **_start_up_errors(result, k)}
                 for k, (file, point, rms) in enumerate(result.runs)],
        "identifiable": result.identifiable,
        "not_identifiable": result.not_identifiable,
        "singular_values": result.singular_values,
        "residual_rms": result.residual_rms,
        "suggestion": suggestion(result),
        "at_bound": dict(zip(result.parameters, result.at_bound or [False] * len(result.parameters))),
        "goodness_of_fit": {"noise": json_number(result.noise), "reduced_chi_square": json_number(result.reduced_chi_square),
                            "describes_runs": result.describes_runs, "warning": fit_warning(result)},
    })


def _start_up_errors(result: FitResult, run: int) -> dict[str, Any]:
    """Run ``run``'s share of the paper's metrics at the fitted values: the errors, fractions of
    the measured values, and the RMS over the start-up window ({} for a result without them)."""
    if not result.start_ups:
        return {}
    metrics = result.start_ups[run]
    return {name: json_number(getattr(metrics, name)) for name in (
        "steady_speed_error", "first_peak_speed_error", "first_peak_time_error", "creep_period_error",
        "start_up_until", "rms_speed_start_up")}


def fit_warning(result: FitResult) -> str | None:
    """The sentence for a fit that does not describe its runs, or whose parameters ended at a bound.

    Parameters
    ----------
    result
        FitResult, the fit

    Returns
    -------
    text : str | None
        the sentence, or None
    """
    parts = []
    bound = [path for path, at in zip(result.parameters, result.at_bound or []) if at]
    if bound:
        parts.append(f"{', '.join(bound)} ended at a bound of the fit (no minimum there, so no standard error): "
                     "the runs push it beyond what the model allows")
    if not result.describes_runs:
        parts.append(f"the residual ({value_text(result.residual_rms, 'rad/s')} RMS) is "
                     f"{result.residual_rms / result.noise:.3g} x the runs' noise ({value_text(result.noise, 'rad/s')}, "
                     "from their third differences): the model does not describe them with these parameters free, "
                     "and the standard errors, which assume it does, are not to be trusted")
    return "; ".join(parts) or None


def render_fit_json(result: FitResult) -> str:
    """The fit as hydrocreep's JSON document (:func:`fit_document`, SI).

    Parameters
    ----------
    result
        FitResult, the fit

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    return json_text(fit_document(result))


def fit_renderables(result: FitResult, units: str | None = None) -> list[Any]:
    """The fitted coefficients, the runs and the correlations, each table in the widest layout
    that fits the console (a long path or file name moves to a table of its own, never cut);
    the coefficients in the unit system ``units`` (None: SI, each in the unit the fit gives),
    the speeds in the system in force (:mod:`hydrocreep.report.unit_systems`).

    Parameters
    ----------
    result
        FitResult, the fit
    units
        the unit system of the coefficients, or None (SI)

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from hydrocreep.report.table import FittedTables
    from hydrocreep.report.unit_systems import DISPLAY_UNITS, convert, unit_of

    system = units or "si"
    # a standard error is a difference: converted by the factor alone, so no unit with an offset
    shown = [unit if unit in DISPLAY_UNITS and unit != "K" else None for unit in result.units]

    def coefficient(value: float, unit: str | None) -> float:
        return convert(value, unit, system) if unit is not None else value

    names = [f"{k + 1}. {path}" for k, path in enumerate(result.parameters)]
    numbers = [str(k + 1) for k in range(len(result.parameters))]
    coefficients = {
        "parameter": ("parameter", False, names),
        "number": ("#", True, numbers),
        "spec": ("spec", True, [f"{coefficient(initial, u):.5g}" for initial, u in zip(result.initial, shown)]),
        "fitted": ("fitted", True, [f"{coefficient(value, u):.5g}" for value, u in zip(result.values, shown)]),
        "error": ("standard\nerror", True, [f"{coefficient(error, u):.2g}" if math.isfinite(error) else "at bound"
                                             for error, u in zip(result.stderr, shown)]),
        "unit": ("unit", False, [unit_of(u, system) if u is not None else unit for u, unit in zip(shown, result.units)]),
    }
    run_names = [f"{k + 1}. {printable(file)}" for k, (file, _, _) in enumerate(result.runs)]
    metrics = result.start_ups or []

    def percent(values: list[float]) -> list[str]:
        return ["–" if not math.isfinite(v) else f"{100 * v:+.3g} %" for v in values]

    run_columns = {
        "file": ("file", False, run_names),
        "number": ("#", True, [str(k + 1) for k in range(len(result.runs))]),
        "point": ("point", False, [printable(point) for _, point, _ in result.runs]),
        "rms": ("RMS speed\nerror", True, [value_text(rms, "rad/s") for _, _, rms in result.runs]),
        "steady": ("steady\nspeed", True, percent([m.steady_speed_error for m in metrics])),
        "peak": ("first\npeak", True, percent([m.first_peak_speed_error for m in metrics])),
        "time": ("first-peak\ntime", True, percent([m.first_peak_time_error for m in metrics])),
    }
    errors = ("steady", "peak", "time") if metrics else ()
    out: list[Any] = [
        f"fitted coefficients ({'SI' if system == 'si' else system + ' units'})",
        FittedTables(coefficients, ((("parameter", "spec", "fitted", "error", "unit"),),
                                    (("parameter",), ("number", "spec", "fitted", "error", "unit")))),
        "runs",
        FittedTables(run_columns, ((("file", "point", "rms", *errors),), (("file",), ("number", "point", "rms", *errors)),
                                   (("file",), ("number", "point", "rms")))),
    ]
    if len(result.parameters) > 1:
        matrix = {"name": ("", False, names), "number": ("", True, numbers),
                  **{f"c{k}": (str(k + 1), True, [f"{row[k]:+.3f}" for row in result.correlation])
                     for k in range(len(result.parameters))}}
        values = tuple(f"c{k}" for k in range(len(result.parameters)))
        out += ["correlation", FittedTables(matrix, ((("name", *values),), (("name",), ("number", *values))))]
    out += [f"identifiable: {', '.join(result.identifiable) or 'none'}"]
    out += [f"not identifiable from these runs: {item}" for item in result.not_identifiable]
    advice = suggestion(result)
    if advice:
        out.append(advice)
    warning = fit_warning(result)
    if warning:
        out.append(f"warning: {warning}")
    return out

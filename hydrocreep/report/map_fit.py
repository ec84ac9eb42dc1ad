"""Renderers of ``hydrocreep fit-map``: loss coefficients fitted to steady-state maps, in the
shape of ``fit``'s report (:mod:`hydrocreep.report.rig`)."""

from __future__ import annotations

import math
from typing import Any

from hydrocreep.report.display import json_number, significant
from hydrocreep.report.envelope import envelope
from hydrocreep.report.json_text import json_text
from hydrocreep.specfile.safe_text import printable
from hydrocreep.studies.derived_displacement import DerivedDisplacement
from hydrocreep.studies.map_fit import MapFit

__all__ = ["displacement_renderables", "map_fit_document", "map_fit_renderables", "map_fit_units", "map_fit_warning", "render_map_fit_json",
           "uncertainty_text"]

_L_PER_MIN = 1e-3 / 60.0


def map_fit_units(result: MapFit) -> dict[str, str]:
    """The SI unit of each quantity of the document (the coefficients by their path).

    Parameters
    ----------
    result
        MapFit, the fit

    Returns
    -------
    units : dict[str, str]
        each quantity -> its SI unit
    """
    return {**dict(zip(result.parameters, result.units)), "temperatures": "K", "measured_leakage": "m^3/s",
            "model_leakage": "m^3/s", "unaccounted_flow": "m^3/s", "flow_rms": "m^3/s", "torque_rms": "N*m",
            "chi_square": "1", "reduced_chi_square": "1", "correlation": "1", "relative": "1",
            "pressure": "Pa", "speed": "rad/s", "flow": "m^3/s", "swash_angle": "rad", "displacement": "m^3/rev",
            "displacement_stderr": "m^3/rev", "geometric_displacement": "m^3/rev"}


def map_fit_document(result: MapFit, displacements: list[DerivedDisplacement] | None = None) -> dict[str, Any]:
    """The fit as JSON-ready data, SI, in the envelope of every command; ``parameters`` as
    ``fit`` writes them; ``displacements`` (``--displacement``) null unless asked for.

    Parameters
    ----------
    result
        MapFit, the fit
    displacements
        the derived displacements (``--displacement``), [m^3/rev], or None

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    r = result
    return envelope("fit-map", map_fit_units(r), {
        "parameters": {path: {"value": value, "stderr": json_number(error), "unit": unit, "initial": initial}
                       for path, value, error, unit, initial in zip(r.parameters, r.values, r.stderr, r.units, r.initial)},
        "correlation": [[json_number(float(x)) for x in row] for row in r.correlation],
        "maps": [{"file": m.file, "rows": m.rows, "date": m.date, "temperatures": m.temperatures,
                  "measured_leakage": json_number(m.measured_leakage), "model_leakage": json_number(m.model_leakage),
                  "unaccounted_flow": json_number(m.unaccounted_flow)} for m in r.maps],
        "identifiable": r.identifiable,
        "not_identifiable": r.not_identifiable,
        "singular_values": r.singular_values,
        "at_bound": dict(zip(r.parameters, r.at_bound)),
        "method": r.method,
        "uncertainty": {"relative": dict(r.uncertainty.relative), "absolute": dict(r.uncertainty.absolute)},
        "residuals": {"flow_rms": json_number(r.flow_rms), "torque_rms": json_number(r.torque_rms)},
        "goodness_of_fit": {"balances": r.balances, "degrees_of_freedom": r.degrees_of_freedom,
                            "chi_square": json_number(r.chi_square),
                            "reduced_chi_square": json_number(r.reduced_chi_square),
                            "describes_map": r.describes_map, "warning": map_fit_warning(r)},
        "displacements": None if displacements is None else [
            {"port": d.port, "swash_angle": d.swash_angle, "displacement": d.value,
             "displacement_stderr": json_number(d.stderr), "geometric_displacement": d.geometric, "rows": d.rows,
             "reduced_chi_square": json_number(d.reduced_chi_square)}
            for d in displacements],
    })


def render_map_fit_json(result: MapFit, displacements: list[DerivedDisplacement] | None = None) -> str:
    """The fit as hydrocreep's JSON document (:func:`map_fit_document`, SI).

    Parameters
    ----------
    result
        MapFit, the fit
    displacements
        the derived displacements (``--displacement``), [m^3/rev], or None

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    return json_text(map_fit_document(result, displacements))


def map_fit_warning(result: MapFit) -> str | None:
    """The sentence for a coefficient at a bound, or a residual beyond the stated uncertainty.

    Parameters
    ----------
    result
        MapFit, the fit

    Returns
    -------
    text : str | None
        the sentence, or None
    """
    parts = []
    bound = [path for path, at in zip(result.parameters, result.at_bound) if at]
    if bound:
        parts.append(f"{', '.join(bound)} ended at a bound of the fit (no minimum there, so no standard error): "
                     "the map pushes it beyond what the model allows")
    if not result.describes_map:
        parts.append(f"the residual is {math.sqrt(result.reduced_chi_square):.3g} x the stated uncertainty "
                     f"({uncertainty_text(result)}; reduced chi-square {result.reduced_chi_square:.3g}): the model "
                     "does not describe the map within it, and the standard errors, which assume it does, are not "
                     "to be trusted")
    return "; ".join(parts) or None


def displacement_renderables(displacements: list[DerivedDisplacement]) -> list[Any]:
    """The derived displacements (ISO 8426) beside Eq. 1's, per port and swash angle, [cm^3/rev].

    Parameters
    ----------
    displacements
        the derived displacements, [m^3/rev]

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from hydrocreep.report.table import FittedTables

    cm3 = 1e-6
    columns = {
        "port": ("port", False, [d.port for d in displacements]),
        "angle": ("δ [deg]", True, [f"{math.degrees(d.swash_angle):.4g}" for d in displacements]),
        "rows": ("rows", True, [str(d.rows) for d in displacements]),
        "derived": ("derived\n[cm^3/rev]", True, [f"{d.value / cm3:.5g}" for d in displacements]),
        "error": ("standard\nerror", True, [f"{d.stderr / cm3:.2g}" for d in displacements]),
        "geometric": ("Eq. 1\n[cm^3/rev]", True, [f"{d.geometric / cm3:.5g}" for d in displacements]),
        "chi": ("reduced\nchi-square", True, [significant(d.reduced_chi_square) for d in displacements]),
    }
    order = ("port", "angle", "rows", "derived", "error", "geometric", "chi")
    return ["derived displacements (ISO 8426: the flow-speed slope at zero leakage pressure)",
            FittedTables(columns, ((order,),))]


def map_fit_renderables(result: MapFit) -> list[Any]:
    """The coefficients, the maps with their leakages, the correlations and the fit's quality.

    Parameters
    ----------
    result
        MapFit, the fit

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from hydrocreep.report.table import FittedTables

    r = result
    names = [f"{k + 1}. {path}" for k, path in enumerate(r.parameters)]
    numbers = [str(k + 1) for k in range(len(r.parameters))]
    coefficients = {
        "parameter": ("parameter", False, names), "number": ("#", True, numbers),
        "spec": ("spec", True, [f"{v:.5g}" for v in r.initial]),
        "fitted": ("fitted", True, [f"{v:.5g}" for v in r.values]),
        "error": ("standard\nerror", True, [f"{e:.2g}" if math.isfinite(e) else "at bound" for e in r.stderr]),
    }
    files = [f"{k + 1}. {printable(m.file)}" for k, m in enumerate(r.maps)]
    maps = {
        "file": ("map", False, files), "number": ("#", True, [str(k + 1) for k in range(len(r.maps))]),
        "rows": ("rows", True, [str(m.rows) for m in r.maps]),
        "temperature": ("oil", True, [", ".join(f"{t - 273.15:.4g} °C" for t in m.temperatures) or "–"
                                      for m in r.maps]),
        "measured": ("leakage from\nthe flows", True, [_l_per_min(m.measured_leakage) for m in r.maps]),
        "model": ("Eq. 8 at\nthe fit", True, [_l_per_min(m.model_leakage) for m in r.maps]),
        "unaccounted": ("Q_A - Q_B\n- Q_T", True, [_l_per_min(m.unaccounted_flow) for m in r.maps]),
    }
    out: list[Any] = [
        f"fitted to {r.balances} balances of steady states by {r.method}",
        FittedTables(coefficients, ((("parameter", "spec", "fitted", "error"),),
                                    (("parameter",), ("number", "spec", "fitted", "error")))),
        "maps (mean over the rows)",
        FittedTables(maps, ((("file", "rows", "temperature", "measured", "model", "unaccounted"),),
                            (("file",), ("number", "rows", "temperature", "measured", "model", "unaccounted")))),
    ]
    if len(r.parameters) > 1:
        matrix = {"name": ("", False, names), "number": ("", True, numbers),
                  **{f"c{k}": (str(k + 1), True, [f"{row[k]:+.3f}" for row in r.correlation])
                     for k in range(len(r.parameters))}}
        values = tuple(f"c{k}" for k in range(len(r.parameters)))
        out += ["correlation", FittedTables(matrix, ((("name", *values),), (("name",), ("number", *values))))]
    out.append(_quality(r))
    out += [f"identifiable: {', '.join(r.identifiable) or 'none'}"]
    out += [f"not identifiable from these maps: {item}" for item in r.not_identifiable]
    warning = map_fit_warning(r)
    if warning:
        out.append(f"warning: {warning}")
    return out


def _quality(r: MapFit) -> str:
    """The sentence of the residuals and the reduced chi-square."""
    residuals = []
    if math.isfinite(r.flow_rms):
        residuals.append(f"flow {significant(r.flow_rms / _L_PER_MIN)} L/min")
    if math.isfinite(r.torque_rms):
        residuals.append(f"torque {significant(r.torque_rms)} N*m")
    return (f"residual RMS: {', '.join(residuals)}; reduced chi-square {significant(r.reduced_chi_square)} over "
            f"{r.degrees_of_freedom} degrees of freedom, against the stated uncertainty ({uncertainty_text(r)})")


def uncertainty_text(result: MapFit) -> str:
    """``flow 2 %, speed 1 %, pressure 1 %``: the stated uncertainty (absolute parts in SI).

    Parameters
    ----------
    result
        MapFit, the fit

    Returns
    -------
    text : str
        the phrase
    """
    units = {"pressure": "Pa", "speed": "rad/s", "flow": "m^3/s"}
    u = result.uncertainty
    parts = [f"{name} {100 * value:g} %" for name, value in u.relative.items()]
    parts += [f"{name} {value:g} {units[name]}" for name, value in u.absolute.items()]
    return ", ".join(parts) or "none"


def _l_per_min(value: float) -> str:
    return "–" if not math.isfinite(value) else f"{significant(value / _L_PER_MIN)} L/min"

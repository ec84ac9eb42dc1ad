"""Renderers of a creep-probability study (``hydrocreep uncertainty``): tables and sentences for
a person, one JSON document (SI) for machines.

JSON keys per point: ``creep_probability``, ``creep_probability_interval`` ([low, high], Wilson,
95 %), ``samples``, ``seed``, ``margin_quantiles``, ``lowest_stable_flow_quantiles`` [m^3/s] and
``lowest_stable_speed_quantiles`` [rad/s], each keyed "0.01", "0.05", "0.5", "0.95", "0.99";
and, when computed, ``sensitivity``: ``[{"parameter", "first_order", "total"}]`` ranked by the
total index, with ``sensitivity_fidelity`` (``linear``: the indices are of the closed form's margin).
At ``nonlinear`` fidelity the margin (k*) and lowest-stable quantiles and ``nominal_margin`` are the
exact engine's and the closed form's come beside them: ``linear_margin_quantiles``,
``linear_lowest_stable_flow_quantiles``, ``linear_lowest_stable_speed_quantiles`` and
``linear_nominal_margin`` (Z/Z0). An infinite quantile (overdamped units have an infinite margin) is ``null``.
``quantiles_fidelity`` is the model the margin and lowest-stable quantiles are of (``linear``, the
closed form's, also beside the discrete pistons' verdicts), ``lowest_stable_flow_samples`` the
units those of the flow are over. ``not_starting`` counts the units that do not creep but fail, ``not_starting_causes`` the same by
cause (``invalid-friction``, ``no-breakaway``, ``cannot-start``; no unit under two).
"""

from __future__ import annotations

import math
from typing import Any

from hydrocreep.report.display import json_number, significant
from hydrocreep.report.envelope import envelope
from hydrocreep.report.json_text import json_text
from hydrocreep.report.unit_systems import convert, flow_text, unit_of
from hydrocreep.specfile.safe_text import printable
from hydrocreep.studies.probability_curve import ProbabilityCurve
from hydrocreep.studies.uncertainty import QUANTILES, PointUncertainty, UncertaintyStudy

__all__ = [
    "curve_document",
    "curve_renderables",
    "failing_causes",
    "quantile_key",
    "quantiles_model",
    "render_curve_json",
    "render_uncertainty_json",
    "smooth_flow_sentence",
    "uncertainty_document",
    "uncertainty_renderables",
]


def quantile_key(q: float) -> str:
    """The JSON key of a quantile: ``0.01`` -> ``"0.01"``, ``0.5`` -> ``"0.5"``.

    Parameters
    ----------
    q
        the quantile's level, [-]

    Returns
    -------
    key : str
        the JSON key
    """
    return repr(q)


def _quantiles(values: Any) -> dict[str, Any]:
    return {quantile_key(q): json_number(float(v)) for q, v in zip(QUANTILES, values)}


def _tolerance_entry(tolerance: Any) -> dict[str, Any]:
    width = {"normal": "sigma", "uniform": "half_width", "lognormal": "factor"}[tolerance.kind]
    relative = tolerance.relative and tolerance.kind != "lognormal"
    unit = _parameter_unit(tolerance.name)
    return {"parameter": tolerance.name, "distribution": tolerance.kind, width: tolerance.width,
            "relative": relative, "truncate": tolerance.truncate,
            "range": [json_number(tolerance.low), json_number(tolerance.high)],
            # the width's unit (a fraction when relative, a factor when lognormal) and the range's
            "width_unit": "1" if relative or tolerance.kind == "lognormal" else unit, "unit": unit}


def _parameter_unit(name: str) -> str:
    """The SI unit of a toleranced field, ``1`` for a number."""
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.specfile.units import DIMENSIONS

    dimension = SWEEPABLE[name].dimension if name in SWEEPABLE else None
    return DIMENSIONS[dimension].si_unit if dimension else "1"


def _point_entry(point: PointUncertainty, study: UncertaintyStudy) -> dict[str, Any]:
    entry: dict[str, Any] = {
        "point": point.point,
        "creep_probability": point.creep_probability,
        "creep_probability_interval": list(point.creep_probability_interval),
        "samples": point.samples,
        "seed": study.seed,
        "sampler": study.sampler,
        "creeps": point.creeps,
        "not_starting": point.not_starting,
        "not_starting_causes": {"invalid-friction": point.invalid_friction, "no-breakaway": point.no_breakaway,
                                "cannot-start": point.cannot_start},
        "failing_units_interval": list(point.failing_units_interval),
        "verdict_counts": {verdict.value: count for verdict, count in point.verdict_counts.items()},
        "nominal_margin": json_number(point.nominal_margin),
        "margin_quantiles": _quantiles(point.margin_quantiles),
        "lowest_stable_flow_quantiles": _quantiles(point.lowest_stable_flow_quantiles),
        "lowest_stable_speed_quantiles": _quantiles(point.lowest_stable_speed_quantiles),
        # the model the three above are of (the verdicts' is the study's fidelity), and the draws
        # with a lowest stable flow, those its quantiles are over
        "quantiles_fidelity": "nonlinear" if point.on_engine else "linear",
        "lowest_stable_flow_samples": point.lowest_stable_flow_samples,
        "rejected_draws": point.rejected_draws,
        "rejection_reasons": point.rejection_reasons,
    }
    if point.on_engine:
        entry.update({"linear_nominal_margin": json_number(point.linear_nominal_margin),
                      "linear_margin_quantiles": _quantiles(point.linear_margin_quantiles),
                      "linear_lowest_stable_flow_quantiles": _quantiles(point.linear_lowest_stable_flow_quantiles),
                      "linear_lowest_stable_speed_quantiles": _quantiles(point.linear_lowest_stable_speed_quantiles)})
    if point.sensitivity is not None:
        entry["sensitivity_of"] = point.sensitivity_of
        entry["sensitivity_fidelity"] = "linear"
        entry["sensitivity"] = [
            {"parameter": s.parameter, "first_order": s.first_order, "total": s.total,
             "first_order_confidence": s.first_order_confidence, "total_confidence": s.total_confidence}
            for s in point.sensitivity]
    return entry


#: The SI unit of each quantity of the study's document; a tolerance's width and range are in
#: its parameter's SI unit (a relative width and a lognormal factor are fractions).
STUDY_UNITS: dict[str, str] = {
    "lowest_stable_flow_quantiles": "m^3/s", "lowest_stable_speed_quantiles": "rad/s", "margin_quantiles": "1",
    "linear_lowest_stable_flow_quantiles": "m^3/s", "linear_lowest_stable_speed_quantiles": "rad/s",
    "linear_margin_quantiles": "1", "linear_nominal_margin": "1", "nominal_margin": "1", "creep_probability": "1", "creep_probability_interval": "1", "failing_units_interval": "1", "confidence": "1",
    "first_order": "1", "total": "1", "first_order_confidence": "1", "total_confidence": "1",
}


def uncertainty_document(study: UncertaintyStudy, file: str | None = None) -> dict[str, Any]:
    """The study as JSON-ready data, SI units.

    Parameters
    ----------
    study
        UncertaintyStudy, the study
    file
        the spec's path, or None

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    return envelope("uncertainty", STUDY_UNITS, {
        "design": study.spec.name,
        "file": file,
        "samples": study.samples,
        "seed": study.seed,
        "sampler": study.sampler,
        "fidelity": study.fidelity,
        "confidence": 0.95,
        "tolerances": [_tolerance_entry(t) for t in study.tolerances],
        "points": [_point_entry(point, study) for point in study.points],
    })


def render_uncertainty_json(study: UncertaintyStudy, file: str | None = None) -> str:
    """The study as hydrocreep's JSON document (:func:`uncertainty_document`, SI).

    Parameters
    ----------
    study
        UncertaintyStudy, the study
    file
        the spec's path, or None

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    return json_text(uncertainty_document(study, file))


def _percent(p: float) -> str:
    if p == 0:
        return "0 %"
    return f"{significant(100 * p, 3)} %"


#: Which model a study's verdicts are from, by its fidelity, as a sentence names it.
_VERDICTS_FROM = {"nonlinear": "the exact engine's", "piston": "the discrete pistons'"}


def quantiles_model(point: PointUncertainty, fidelity: str) -> str:
    """Where a point's margin and lowest-stable quantiles are not from the model its verdicts are
    (the closed form's beside the discrete pistons' or the engine's verdicts), the words that say
    so; else nothing.

    Parameters
    ----------
    point
        PointUncertainty, one point's study (SI)
    fidelity
        the fidelity of the study's verdicts (``linear``, ``nonlinear`` or ``piston``)

    Returns
    -------
    text : str
        `` in the paper's closed form (Eq. 36; the verdicts are the discrete pistons')``, or ``""``
    """
    if fidelity == "linear" or point.on_engine:
        return ""
    return f" in the paper's closed form (Eq. 36; the verdicts are {_VERDICTS_FROM[fidelity]})"


def smooth_flow_sentence(point: PointUncertainty, confidence: float = 0.99, fidelity: str = "linear") -> str:
    """"99 % of units run without creep above 34.2 L/min", from the lowest stable flow's quantile,
    naming the closed form where the verdicts are another model's (:func:`quantiles_model`). Over
    the units that have a lowest stable flow (the sentence says how many where some have none);
    where too few have one for the quantile to be more than their highest (fewer than 100 for
    99 %), the sentence says that highest value instead.

    Parameters
    ----------
    point
        PointUncertainty, one point's study (SI)
    confidence
        the fraction of units, [-]
    fidelity
        the fidelity of the study's verdicts

    Returns
    -------
    text : str
        the sentence
    """
    index = QUANTILES.index(confidence)
    flow = float(point.lowest_stable_flow_quantiles[index])
    speed = float(point.lowest_stable_speed_quantiles[index])
    share, units, model = f"{100 * confidence:g} %", point.lowest_stable_flow_samples, quantiles_model(point, fidelity)
    name = printable(point.point)
    if math.isnan(flow):
        return (f"{name}: no unit has a lowest stable flow: none has a start-up the model can judge (it never breaks "
                "away, its friction data contradict each other, or it has no stable running)")
    value = (f"{significant(convert(flow, 'm^3/s'), 3)} {unit_of('m^3/s')} "
             f"({significant(convert(speed, 'rad/s'), 3)} {unit_of('rad/s')})")
    if units * (1.0 - confidence) < 1.0:   # the empirical quantile of so few draws is their largest
        drawn = "" if units == point.samples else f" of the {point.samples:,} drawn"
        found = ("every one of them runs without creep at any load flow (the leakage keeps them turning)" if flow <= 0
                 else f"the highest is {value}")
        return (f"{name}: too few units for a {share} quantile ({units:,}{drawn} have a lowest stable flow); "
                f"{found}{model}")
    units_of = "units" if units == point.samples else f"the {units:,} units that have a lowest stable flow"
    if flow <= 0:
        return f"{name}: {share} of {units_of} run without creep at any load flow (the leakage keeps them turning){model}"
    return f"{name}: {share} of {units_of} run without creep above {value}{model}"


#: Layouts of the study's table, widest first (the first that fits the console is drawn, so
#: that no cell is ever cut); the point's name heads every table of a split layout.
_STUDY_LAYOUTS = (
    (("point", "nominal", "p", "interval", "m1", "m50", "flow"),),
    (("point", "nominal", "p", "interval"), ("point", "m1", "m50", "flow")),
    (("point", "p"), ("point", "interval"), ("point", "nominal", "m1"), ("point", "m50", "flow")),
)
#: The layouts at ``nonlinear``: the closed form's 1 % margin beside the engine's.
_ENGINE_LAYOUTS = (
    (("point", "nominal", "p", "interval", "m1", "m50", "linear", "flow"),),
    (("point", "nominal", "p", "interval"), ("point", "m1", "m50", "linear", "flow")),
    (("point", "p"), ("point", "interval"), ("point", "nominal", "m1"), ("point", "m50", "linear"), ("point", "flow")),
)
_RANKING_LAYOUTS = ((("tolerance", "first", "total"),), (("tolerance",), ("rank", "first", "total")))


#: Why a unit that does not creep fails, by the cause :class:`PointUncertainty` counts it under.
_CAUSE_TEXT = {
    "cannot_start": "cannot start at some rotor angles, where their pistons cannot break the rotor away at rest "
                    "(one that comes to rest there never restarts: cannot-start)",
    "no_breakaway": "never break away, as the supply torque cannot overcome their static friction T_s (no-breakaway)",
    "invalid_friction": "have friction data that contradict each other, a Coulomb torque T_c at or above the "
                        "breakaway torque T_s, which leaves the model no start-up to judge (invalid-friction)",
}


#: The same causes in a few words, for a phrase that lists them (judge's creep-probability finding).
_CAUSE_WORDS = {
    "cannot_start": "cannot start at some rotor angles",
    "no_breakaway": "never break away",
    "invalid_friction": "have friction data that contradict each other, T_c >= T_s",
}


def failing_causes(point: PointUncertainty) -> str:
    """``1,762 cannot start at some rotor angles; 79 have friction data that contradict each other,
    T_c >= T_s``: the units that do not creep but fail, by cause, in a few words.

    Parameters
    ----------
    point
        PointUncertainty, one point's study (SI)

    Returns
    -------
    text : str
        the causes with their counts, the empty ones left out
    """
    return _counted_causes(point, _CAUSE_WORDS)


def _counted_causes(point: PointUncertainty, words: dict[str, str]) -> str:
    """Each cause of :class:`PointUncertainty` with units, its count and its ``words``, joined by ``; ``."""
    return "; ".join(f"{getattr(point, cause):,} {text}" for cause, text in words.items() if getattr(point, cause))


def not_starting_sentence(point: PointUncertainty) -> str:
    """``rated: 1,763 of 2,000 units (88.2 %) do not creep but fail: 1,763 cannot start at some
    rotor angles ...``: the units that do not creep yet fail, each cause with its count (the
    causes of :class:`PointUncertainty`), and with the creeping ones the share that fails.

    Parameters
    ----------
    point
        PointUncertainty, one point's study (SI)

    Returns
    -------
    text : str
        the sentence
    """
    low, high = point.failing_units_interval
    causes = _counted_causes(point, _CAUSE_TEXT)
    return (f"{printable(point.point)}: {point.not_starting:,} of {point.samples:,} units "
            f"({_percent(point.not_starting / point.samples)}) do not creep but fail: {causes}; "
            f"with the creeping ones {_percent(low)} – {_percent(high)} of the units fail (95 %)")


def rejection_sentence(point: PointUncertainty) -> str:
    """``low-flow: 312 draws were no machine the model holds for (...) and were drawn again``.

    Parameters
    ----------
    point
        PointUncertainty, one point's study (SI)

    Returns
    -------
    text : str
        the sentence
    """
    reasons = ", ".join(f"{path}: {count:,}" for path, count in point.rejection_reasons.items())
    return (f"note: {printable(point.point)}: {point.rejected_draws:,} draw(s) were no machine the model holds for "
            f"({reasons}) and were drawn again; P(creep) is over machines only")


def uncertainty_renderables(study: UncertaintyStudy, file: str) -> list[Any]:
    """What the terminal shows: the creep probability per point, the sentences, and the
    sensitivity ranking where it was computed; every table in the widest layout that fits.

    Parameters
    ----------
    study
        UncertaintyStudy, the study
    file
        the spec's path

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from hydrocreep.report.table import FittedTables

    model = "throttle load" if study.spec.load.type == "throttle" else f"{study.spec.load.cavitation_model} model"
    judged_by = {"linear": "", "nonlinear": f"; on the exact engine ({model})",
                 "piston": f"; creep by the discrete pistons at the worst angle ({model})"}[study.fidelity]
    closed_form = [p for p in study.points if quantiles_model(p, study.fidelity)]
    if closed_form:   # the verdicts are the pistons' or the engine's, the quantiles the closed form's
        judged_by += ", Z/Z₀ and Q_BL by the paper's closed form"
    heading = (f"{printable(study.spec.name)}  {printable(file)}: {study.samples:,} units drawn "
               f"({study.sampler}, seed {study.seed}) from {len(study.tolerances)} tolerance(s){judged_by}")
    points = study.points
    engine = any(p.on_engine for p in points)
    margin = "k*" if engine else "Z/Z₀"   # the engine's margin, or the closed form's
    columns = {
        "point": ("point", False, [printable(p.point) for p in points]),
        "nominal": (f"nominal\n{margin}", True, [significant(p.nominal_margin, 3) for p in points]),
        "p": ("P(creep)", True, [_percent(p.creep_probability) for p in points]),
        "interval": ("95 % interval", True, [f"{_percent(p.creep_probability_interval[0])} – "
                                             f"{_percent(p.creep_probability_interval[1])}" for p in points]),
        "m1": (f"{margin}\n1 %", True, [significant(float(p.margin_quantiles[0]), 3) for p in points]),
        "m50": (f"{margin}\n50 %", True, [significant(float(p.margin_quantiles[2]), 3) for p in points]),
        "flow": ("Q_BL 99 %\n" + ("closed form\n" if closed_form else "") + f"[{unit_of('m^3/s')}]", True,
                 [flow_text(float(p.lowest_stable_flow_quantiles[-1]), 3) for p in points]),
    }
    layouts: Any = _STUDY_LAYOUTS
    if engine:
        columns["linear"] = ("Z/Z₀\n1 %", True, [significant(float(p.linear_margin_quantiles[0]), 3)
                                                 if p.linear_margin_quantiles is not None else "" for p in points])
        layouts = _ENGINE_LAYOUTS
    found: list[Any] = [heading, FittedTables(columns, layouts)]
    found.extend(smooth_flow_sentence(point, fidelity=study.fidelity) for point in points)
    found.extend(not_starting_sentence(point) for point in points if point.not_starting)
    found.extend(rejection_sentence(point) for point in points if point.rejected_draws)
    for point in points:
        if point.sensitivity is None:
            continue
        if not point.sensitivity:
            found.append(f"{printable(point.point)}: no Sobol' indices, the {point.sensitivity_of}")
            continue
        ranked = point.sensitivity
        of = ("the closed form's " if study.fidelity != "linear" else "the ") + point.sensitivity_of
        found.append(f"{printable(point.point)}: which tolerance drives {of} (Sobol' indices)")
        found.append(FittedTables({
            "tolerance": ("tolerance", False, [f"{k + 1}. {printable(s.parameter)}" for k, s in enumerate(ranked)]),
            "rank": ("#", True, [str(k + 1) for k in range(len(ranked))]),
            "first": ("first order", True, [f"{s.first_order:.3f} ± {s.first_order_confidence:.3f}" for s in ranked]),
            "total": ("total", True, [f"{s.total:.3f} ± {s.total_confidence:.3f}" for s in ranked]),
        }, _RANKING_LAYOUTS))
    return found


def _field(curve: ProbabilityCurve) -> Any:
    """The curve's field as sweep knows it: its display unit and its SI unit."""
    from hydrocreep.model.parameters import SWEEPABLE

    return SWEEPABLE[curve.parameter]


def _si_unit(curve: ProbabilityCurve) -> str:
    from hydrocreep.specfile.units import DIMENSIONS

    dimension = _field(curve).dimension
    return DIMENSIONS[dimension].si_unit if dimension else "1"


def curve_document(curve: ProbabilityCurve, design: str, file: str | None) -> dict[str, Any]:
    """The curve as JSON-ready data: the values in SI.

    Parameters
    ----------
    curve
        ProbabilityCurve, the curve (SI)
    design
        the design's name
    file
        the spec's path, or None

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    return envelope("uncertainty", {**STUDY_UNITS, "value": _si_unit(curve)}, {
        "design": design,
        "file": file,
        "point": curve.point,
        "parameter": curve.parameter,
        "samples": curve.samples,
        "seed": curve.seed,
        "sampler": curve.sampler,
        "fidelity": curve.fidelity,
        "curve": [
            {"value": float(value), "creep_probability": s.creep_probability,
             "creep_probability_interval": list(s.creep_probability_interval), "nominal_margin": json_number(s.nominal_margin),
             "margin_quantiles": _quantiles(s.margin_quantiles),
             "lowest_stable_flow_quantiles": _quantiles(s.lowest_stable_flow_quantiles)}
            for value, s in zip(curve.values, curve.studies)],
    })


def render_curve_json(curve: ProbabilityCurve, design: str, file: str | None) -> str:
    """The curve as hydrocreep's JSON document (:func:`curve_document`, SI).

    Parameters
    ----------
    curve
        ProbabilityCurve, the curve (SI)
    design
        the design's name
    file
        the spec's path, or None

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    return json_text(curve_document(curve, design, file))


def curve_renderables(curve: ProbabilityCurve, design: str, file: str) -> list[Any]:
    """A table of the creep probability at each value.

    Parameters
    ----------
    curve
        ProbabilityCurve, the curve (SI)
    design
        the design's name
    file
        the spec's path

    Returns
    -------
    renderables : list[Any]
        list of rich renderables and strings, in order
    """
    from hydrocreep.report.table import FittedTables

    heading = (f"{printable(design)}  {printable(file)}: {printable(curve.point)}, {curve.samples:,} units drawn "
               f"({curve.sampler}, seed {curve.seed}) at each value of {printable(curve.parameter)}")
    name, unit = printable(curve.parameter).replace(".", ".\n"), _field(curve).display_unit
    columns = {
        "value": (f"{name}\n[{unit}]" if unit else name, True,
                  [significant(float(_field(curve).shown(v)), 4) for v in curve.values]),
        "nominal": ("nominal\nk*" if any(s.on_engine for s in curve.studies) else "nominal\nZ/Z₀", True,
                    [significant(s.nominal_margin, 3) for s in curve.studies]),
        "p": ("P(creep)", True, [_percent(s.creep_probability) for s in curve.studies]),
        "interval": ("95 % interval", True, [f"{_percent(s.creep_probability_interval[0])} – "
                                             f"{_percent(s.creep_probability_interval[1])}" for s in curve.studies]),
    }
    layouts = ((("value", "nominal", "p", "interval"),), (("value", "nominal", "p"), ("value", "interval")),
               (("value", "p"), ("value", "nominal"), ("value", "interval")))
    return [heading, FittedTables(columns, layouts)]

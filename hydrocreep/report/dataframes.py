"""Results for a notebook: each as a pandas DataFrame (SI, or the unit system ``units`` names:
:mod:`hydrocreep.report.unit_systems`; the units in ``frame.attrs["units"]``) and a one-line repr.

pandas is not a dependency of hydrocreep: it is imported only when a frame is asked for, and
its absence is an :class:`~hydrocreep.errors.InputError` that says what to install. The point
names (or a fit's parameter paths) are the index; every column is a number in SI or a word,
and ``frame.attrs["units"]`` maps each numeric column to its unit (``1``: dimensionless).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.model.assessment import QUANTITY_UNITS

if TYPE_CHECKING:
    from hydrocreep.gate.results import DesignJudgement
    from hydrocreep.studies.fit import FitResult
    from hydrocreep.studies.map_fit import MapFit
    from hydrocreep.studies.uncertainty import UncertaintyStudy

__all__ = ["fit_frame", "fit_repr", "in_units", "judgement_frame", "judgement_repr", "study_frame", "study_repr"]

_CONDITION_UNITS = {"swash_angle": "rad", "supply_pressure": "Pa", "load_flow": "m^3/s"}


def _pandas() -> Any:
    from hydrocreep.errors import InputError

    try:
        import pandas
    except ImportError:
        raise InputError("to_dataframe() needs pandas, which hydrocreep does not install: pip install pandas") from None
    return pandas


def _frame(rows: dict[str, list[Any]], index: list[str], index_name: str, units: dict[str, str]) -> Any:
    pandas = _pandas()
    frame = pandas.DataFrame(rows, index=pandas.Index(index, name=index_name))
    frame.attrs["units"] = {name: unit for name, unit in units.items() if name in frame.columns}
    return frame


def in_units(frame: Any, units: str) -> Any:
    """``frame`` (SI, its units in ``attrs["units"]``) with every numeric column and index level
    of a unit :data:`~hydrocreep.report.unit_systems.DISPLAY_UNITS` lists converted to the unit
    system ``units`` (``si``, ``engineering``, ``imperial``), and ``attrs["units"]`` naming
    the units it is now in; an :class:`~hydrocreep.errors.ArgumentError` for another system.

    Parameters
    ----------
    frame
        pandas.DataFrame, SI, its units in ``attrs["units"]``
    units
        the unit system, ``si``, ``engineering`` or ``imperial``

    Returns
    -------
    frame : Any
        pandas.DataFrame, in ``units``
    """
    from hydrocreep.errors import ArgumentError
    from hydrocreep.report.unit_systems import DISPLAY_UNITS, SYSTEMS, convert, unit_of

    if units not in SYSTEMS:
        raise ArgumentError("units", f"expected one of {', '.join(SYSTEMS)}, got {units!r}")
    if units == "si":
        return frame
    pandas = _pandas()
    shown = dict(frame.attrs["units"])
    frame = frame.copy()
    for name, unit in frame.attrs["units"].items():
        if unit not in DISPLAY_UNITS:
            continue
        if name in frame.columns and pandas.api.types.is_numeric_dtype(frame[name]):
            frame[name] = [convert(float(v), unit, units) for v in frame[name]]
        elif name in frame.index.names:
            level = frame.index.names.index(name)
            values = [convert(float(v), unit, units) for v in frame.index.get_level_values(level)]
            frame.index = _with_level(pandas, frame.index, level, values)
        else:
            continue   # a row's unit (a fit's parameters): its values stay SI
        shown[name] = unit_of(unit, units)
    frame.attrs["units"] = shown
    return frame


def _with_level(pandas: Any, index: Any, level: int, values: list[float]) -> Any:
    """``index`` with its ``level``-th level's values replaced by ``values`` (one per row)."""
    if index.nlevels == 1:
        return pandas.Index(values, name=index.name)
    arrays = [values if k == level else list(index.get_level_values(k)) for k in range(index.nlevels)]
    return pandas.MultiIndex.from_arrays(arrays, names=index.names)


def judgement_frame(design: DesignJudgement) -> Any:
    """A judged design's points: the operating conditions, the verdict of the gating fidelity,
    whether each passed, its margin and every quantity of the assessment, SI.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec

    Returns
    -------
    frame : Any
        pandas.DataFrame, one row a point, SI
    """
    points = design.loaded.spec.operating_points
    a = design.assessment
    rows: dict[str, list[Any]] = {
        "swash_angle": [p.swash_angle for p in points],
        "supply_pressure": [p.supply_pressure for p in points],
        "load_flow": [float(q) for q in np.ravel(design.load_flows)],
        "verdict": [design.verdict_of(k) for k in range(len(points))],
        "passed": [bool(x) for x in np.ravel(design.passed)],
        **{name: [float(x) for x in np.ravel(getattr(a, name))] for name in QUANTITY_UNITS},
    }
    rows["margin"] = [float(design.margin_of(k)) for k in range(len(points))]  # the gating fidelity's k*
    return _frame(rows, [p.name for p in points], "point", {**_CONDITION_UNITS, **QUANTITY_UNITS})


def judgement_repr(design: DesignJudgement) -> str:
    """``<DesignJudgement 'name' (file): 2 points, 1 passed; low-flow creeps (margin 0.838); gate 1.1, linear>``.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec

    Returns
    -------
    text : str
        the repr
    """
    points = design.loaded.spec.operating_points
    failed = [k for k in range(len(points)) if not design.passed[k]]
    shown = "; ".join(f"{points[k].name} {design.verdict_of(k)} (margin {_number(design.margin_of(k))})"
                      for k in failed[:3]) + ("; ..." if len(failed) > 3 else "")
    return (f"<DesignJudgement {design.loaded.spec.name!r} ({design.loaded.path}): {len(points)} points, "
            f"{len(points) - len(failed)} passed{'; ' + shown if shown else ''}; gate {design.min_margin:g}, "
            f"{design.fidelity}>")


def _number(value: float) -> str:
    return f"{value:.3g}" if math.isfinite(value) else str(value)


def _quantile_columns(name: str, values: Any, quantiles: Any) -> dict[str, list[float]]:
    return {f"{name}_q{q:g}": [float(v[k]) for v in values] for k, q in enumerate(quantiles)}


def study_frame(study: UncertaintyStudy) -> Any:
    """A creep-probability study per point: the probability with its 95 % interval, the draws,
    the nominal margin and the quantiles of the margin and the lowest stable flow and speed
    (``margin_q0.01`` ... ``margin_q0.99``), SI.

    Parameters
    ----------
    study
        UncertaintyStudy, the study

    Returns
    -------
    frame : Any
        pandas.DataFrame, one row a point, SI
    """
    points = study.points
    rows: dict[str, list[Any]] = {
        "creep_probability": [p.creep_probability for p in points],
        "creep_probability_low": [p.creep_probability_interval[0] for p in points],
        "creep_probability_high": [p.creep_probability_interval[1] for p in points],
        "samples": [p.samples for p in points],
        "creeps": [p.creeps for p in points],
        "nominal_margin": [p.nominal_margin for p in points],
        **_quantile_columns("margin", [p.margin_quantiles for p in points], study.quantiles),
        **_quantile_columns("lowest_stable_flow", [p.lowest_stable_flow_quantiles for p in points], study.quantiles),
        **_quantile_columns("lowest_stable_speed", [p.lowest_stable_speed_quantiles for p in points], study.quantiles),
    }
    units = {"creep_probability": "1", "creep_probability_low": "1", "creep_probability_high": "1",
             "nominal_margin": "1",
             **{column: unit for stem, unit in (("margin", "1"), ("lowest_stable_flow", "m^3/s"),
                                                ("lowest_stable_speed", "rad/s"))
                for column in rows if column.startswith(stem + "_q")}}
    return _frame(rows, [p.point for p in points], "point", units)


def study_repr(study: UncertaintyStudy) -> str:
    """``<UncertaintyStudy 'name': 10000 draws (random, seed 0, linear); P(creep) low-flow 0.61, rated 0>``.

    Parameters
    ----------
    study
        UncertaintyStudy, the study

    Returns
    -------
    text : str
        the repr
    """
    shown = ", ".join(f"{p.point} {p.creep_probability:.3g}" for p in study.points[:4])
    more = ", ..." if len(study.points) > 4 else ""
    return (f"<UncertaintyStudy {study.spec.name!r}: {study.samples} draws ({study.sampler}, seed {study.seed}, "
            f"{study.fidelity}) of {len(study.tolerances)} tolerances; P(creep) {shown}{more}>")


def fit_frame(result: FitResult | MapFit) -> Any:
    """A fit per parameter (its dotted path the index): the spec's value, the fitted one and its
    standard error (NaN at a bound), whether it ended at a bound, whether the runs identify
    it, and its SI unit (column ``unit``; also in ``attrs``).

    Parameters
    ----------
    result
        FitResult or MapFit, the fit (SI)

    Returns
    -------
    frame : Any
        pandas.DataFrame, one row a parameter, SI
    """
    at_bound = result.at_bound or [False] * len(result.parameters)
    rows: dict[str, list[Any]] = {
        "initial": list(result.initial), "value": list(result.values), "stderr": list(result.stderr),
        "at_bound": list(at_bound), "identifiable": [path in result.identifiable for path in result.parameters],
        "unit": list(result.units),
    }
    frame = _frame(rows, list(result.parameters), "parameter", {})
    frame.attrs["units"] = dict(zip(result.parameters, result.units))
    return frame


def fit_repr(result: FitResult) -> str:
    """``<FitResult J = 0.011 +/- 4.1e-05 kg*m^2; residual 11.5 rpm RMS, 1.1 x the noise>``.

    Parameters
    ----------
    result
        FitResult, the fit (SI)

    Returns
    -------
    text : str
        the repr
    """
    from hydrocreep.report.unit_systems import value_text

    parts = []
    for path, value, error, unit in zip(result.parameters, result.values, result.stderr, result.units):
        spread = f" +/- {error:.2g}" if math.isfinite(error) else " (at a bound)"
        parts.append(f"{path.rsplit('.', 1)[-1]} = {value:.5g}{spread} {unit}")
    ratio = result.residual_rms / result.noise if result.noise > 0 else math.nan
    return (f"<FitResult {'; '.join(parts)}; residual {value_text(result.residual_rms, 'rad/s', 3)} RMS, "
            f"{_number(ratio)} x the noise>")


def map_fit_repr(result: MapFit) -> str:
    """``<MapFit leakage = 5.0313e-09 +/- 5.5e-10; ...; reduced chi-square 0.88 over 125 degrees of freedom>``.

    Parameters
    ----------
    result
        MapFit, the fit

    Returns
    -------
    text : str
        the repr
    """
    parts = []
    for path, value, error in zip(result.parameters, result.values, result.stderr):
        spread = f" +/- {error:.2g}" if math.isfinite(error) else " (at a bound)"
        parts.append(f"{path.rsplit('.', 1)[-1]} = {value:.5g}{spread}")
    return (f"<MapFit {'; '.join(parts)}; reduced chi-square {_number(result.reduced_chi_square)} over "
            f"{result.degrees_of_freedom} degrees of freedom>")


def sweep_frame(sweep: Any) -> Any:
    """A sweep per grid point: the swept fields (by dotted path) as the index, the verdict and
    every quantity of the assessment, SI; the verdict and the margin the gating fidelity's (the
    engine's k* at nonlinear fidelity, as :func:`judgement_frame`), and so its lowest stable
    flow and speed.

    Parameters
    ----------
    sweep
        Sweep, the sweep

    Returns
    -------
    frame : Any
        pandas.DataFrame, one row a grid point, SI
    """
    from hydrocreep.specfile.units import DIMENSIONS

    pandas = _pandas()
    a = sweep.assessment
    names = [axis.parameter.path for axis in sweep.axes]
    grids = np.meshgrid(*(axis.values for axis in sweep.axes), indexing="ij")
    index = (pandas.Index(np.ravel(grids[0]), name=names[0]) if len(grids) == 1 else
             pandas.MultiIndex.from_arrays([np.ravel(g) for g in grids], names=names))
    from hydrocreep.model.assessment import VERDICTS

    rows = {"verdict": [VERDICTS[int(code)].value for code in np.ravel(sweep.verdict_code)],
            **{name: np.ravel(getattr(a, name)).astype(float) for name in QUANTITY_UNITS}}
    rows["margin"] = np.ravel(sweep.margin).astype(float)
    rows["lowest_stable_flow"] = np.ravel(sweep.lowest_stable_flow).astype(float)
    rows["lowest_stable_speed"] = np.ravel(sweep.lowest_stable_speed).astype(float)
    frame = pandas.DataFrame(rows, index=index)
    swept = {axis.parameter.path: DIMENSIONS[axis.parameter.dimension].si_unit if axis.parameter.dimension else "1"
             for axis in sweep.axes}
    frame.attrs["units"] = {**swept, **QUANTITY_UNITS}
    return frame


def sweep_repr(sweep: Any) -> str:
    """``<Sweep 'name' at 'low-flow': load_flow (50); creeps below, stable above 31.07 L/min>``,
    the boundary in the swept field's display unit.

    Parameters
    ----------
    sweep
        Sweep, the sweep

    Returns
    -------
    text : str
        the repr
    """
    axes = " x ".join(f"{axis.parameter.path} ({len(axis.values)})" for axis in sweep.axes)
    found = sweep.boundaries()
    if len(found) == 1:
        axis = found[0].axis
        unit = f" {axis.parameter.display_unit}" if axis.parameter.display_unit else ""
        value = float(axis.to_display(found[0].value))
        shown = f"; {found[0].below.value} below, {found[0].above.value} above {value:.4g}{unit}"
    else:
        shown = f"; {len(found)} boundaries"
    return f"<Sweep {sweep.spec.name!r} at {sweep.point!r}: {axes}{shown}>"


_RATING_UNITS = {"swash_angle": "rad", "damping_ratio": "1", "natural_frequency": "rad/s",
                 "lowest_stable_speed": "rad/s", "lowest_stable_flow": "m^3/s", "worst_speed_pressure": "Pa",
                 "worst_flow_pressure": "Pa", "breakaway_pressure": "Pa"}


def rating_frame(rating: Any) -> Any:
    """A nameplate's per-angle table: the swash angle [rad] as the index, the worst lowest stable
    speed and flow over the pressure range and where they occur, SI.

    Parameters
    ----------
    rating
        Rating, the nameplate

    Returns
    -------
    frame : Any
        pandas.DataFrame, one row a swash angle, SI
    """
    import dataclasses

    pandas = _pandas()
    records = [dataclasses.asdict(row) for row in rating.rows]
    frame = pandas.DataFrame.from_records(records).set_index("swash_angle")
    frame.attrs["units"] = {name: unit for name, unit in _RATING_UNITS.items() if name in frame.columns
                            or name == "swash_angle"}
    return frame


def rating_repr(rating: Any) -> str:
    """``<Rating: lowest stable speed 681.0 rpm, flow 31.07 L/min over 15 swash angles>``, in the
    unit system in force (engineering unless :func:`hydrocreep.report.unit_systems.using` says
    otherwise); a flow below 0 is ``0 (any)``.

    Parameters
    ----------
    rating
        Rating, the nameplate

    Returns
    -------
    text : str
        the repr
    """
    from hydrocreep.report.unit_systems import flow_text, unit_of, value_text

    return (f"<Rating: lowest stable speed {value_text(rating.lowest_stable_speed, 'rad/s')}, flow "
            f"{flow_text(rating.lowest_stable_flow)} {unit_of('m^3/s')} over {len(rating.rows)} swash angles>")


def result_html(result: Any) -> str:
    """A result as a notebook shows it: its repr, and its frame in engineering units with each
    column's unit in its header (the first and last rows of a long one); the repr alone
    without pandas.

    Parameters
    ----------
    result
        a result of the API (:mod:`hydrocreep.api`)

    Returns
    -------
    html : str
        the HTML
    """
    import html

    head = f"<p><code>{html.escape(repr(result))}</code></p>"
    try:
        import pandas  # noqa: F401
    except ImportError:
        return head
    frame = result.to_dataframe(units="engineering")
    units = frame.attrs.get("units", {})
    frame = frame.rename(columns={c: f"{c} [{units[c]}]" for c in frame.columns if units.get(c, "1") != "1"})
    if frame.index.name in units and units[frame.index.name] != "1":
        frame.index = frame.index.rename(f"{frame.index.name} [{units[frame.index.name]}]")
    return head + str(frame.to_html(max_rows=20, float_format=lambda v: f"{v:.6g}"))


def run_frame(run: Any) -> Any:
    """A simulated trace: the time [s] as the index, speed [rad/s], load pressure [Pa], the
    phase (``slide``, ``stick``, ...) and the void the load drew [m^3].

    Parameters
    ----------
    run
        SimulationRun, the simulation

    Returns
    -------
    frame : Any
        pandas.DataFrame, one row a sample, indexed by time [s], SI
    """
    pandas = _pandas()
    volume = run.cavity_volume if run.cavity_volume is not None else np.zeros_like(run.time)
    frame = pandas.DataFrame({"speed": run.speed, "load_pressure": run.pressure, "state": run.state,
                              "cavity_volume": volume}, index=pandas.Index(run.time, name="time"))
    frame.attrs["units"] = {"time": "s", "speed": "rad/s", "load_pressure": "Pa", "cavity_volume": "m^3"}
    return frame


def run_repr(run: Any) -> str:
    """``<SimulationRun 'low-flow': stick-slip, 0.5 s, creeps (12 stops), 1251 samples>``.

    Parameters
    ----------
    run
        SimulationRun, the simulation

    Returns
    -------
    text : str
        the repr
    """
    s = run.summary
    return (f"<SimulationRun {run.point!r}: {s.model}, {s.duration:g} s, {s.verdict} ({s.stops} stops), "
            f"{run.time.size} samples>")

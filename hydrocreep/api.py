"""The library's face for a notebook: the commands as functions, whose results show themselves.

Each function runs the study of the command it is named after and returns its result as the
study made it, with three things a notebook wants added: a one-line ``repr``, a pandas
``to_dataframe(units=...)`` and, where the result has a figure, ``plot(path=None, ax=None)``
returning the matplotlib Figure. Those come from the
report layer (:mod:`hydrocreep.report.dataframes`, :mod:`hydrocreep.report.plots`), which the
studies and the gate never import: this module stands above both, so the results of the lower
layers stay plain data, and a command pays for neither pandas nor matplotlib.

:func:`assess` takes the SI design objects, checked as a spec is checked.
"""

from __future__ import annotations

import dataclasses
import functools
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from hydrocreep.errors import ArgumentError, InputError
from hydrocreep.gate.judge import judge as _judge
from hydrocreep.gate.results import DesignJudgement
from hydrocreep.model.assessment import CreepAssessment, assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from hydrocreep.model.validity import check_assessment, require_valid
from hydrocreep.studies.fit import FitResult
from hydrocreep.studies.fit import fit as _fit
from hydrocreep.studies.map_fit import MapFit
from hydrocreep.studies.map_fit import fit_map as _fit_map
from hydrocreep.studies.nameplate import Rating
from hydrocreep.studies.nameplate import nameplate_rating as _nameplate_rating
from hydrocreep.studies.simulate import SimulationRun
from hydrocreep.studies.simulate import run_simulation as _run_simulation
from hydrocreep.studies.sweep import Sweep
from hydrocreep.studies.sweep import run_sweep as _run_sweep
from hydrocreep.studies.uncertainty import UncertaintyStudy
from hydrocreep.studies.uncertainty import uncertainty as _uncertainty

__all__ = [
    "FitSummary",
    "JudgedDesign",
    "MapFitSummary",
    "NameplateResult",
    "SimulationResult",
    "SweepResult",
    "UncertaintyResult",
    "assess",
    "fit",
    "fit_map",
    "judge",
    "nameplate",
    "nameplate_rating",
    "run_simulation",
    "run_sweep",
    "simulate",
    "sweep",
    "uncertainty",
]

_Result = TypeVar("_Result")


def assess(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, **options: Any) -> CreepAssessment:
    """:func:`hydrocreep.model.assessment.assess_points` (Eq. 15-36) of SI inputs that are first checked by
    :func:`hydrocreep.model.validity.check`: a point outside a quantity's valid interval (C_f >= 1, a
    negative load flow) or a joint constraint raises an :class:`~hydrocreep.errors.InputError`
    naming each reason, never a verdict; so does a result judge would not trust (a model quantity
    that overflows, a steady speed beyond 20,000 rpm). An argument of the wrong type (a
    string for a Transformer, text in one of its fields) is an
    :class:`~hydrocreep.errors.ArgumentError` naming it.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields scalars or arrays)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    **options
        passed on to :func:`~hydrocreep.model.assessment.assess_points`

    Returns
    -------
    assessment : CreepAssessment
        every point's omega_n [rad/s], zeta [-], omega_0 [rad/s], Z and Z0 [-] and verdict (Eq. 15-36)
    """
    for name, value, kind in (("transformer", transformer, Transformer), ("fluid", fluid, Fluid),
                              ("conditions", conditions, OperatingConditions)):
        _check_object(name, value, kind)
    require_valid(transformer, fluid, conditions)
    result = assess_points(transformer, fluid, conditions, **options)
    trusted = check_assessment(result)
    if not trusted.all_valid:
        raise InputError(f"no trustworthy result: {trusted.message()}")
    return result


def _figure_path(path: str | os.PathLike[str] | None) -> Path | None:
    """``path`` as a Path (None: no file, the figure only), once matplotlib is known to be
    there (hydrocreep[plot])."""
    from hydrocreep.model.arguments import path as path_argument
    from hydrocreep.report.plots import require_matplotlib

    path_argument("path", path, none=True)
    target = Path(path) if path is not None else None
    require_matplotlib(target if target is not None else Path("figure.png"))
    return target


class JudgedDesign(DesignJudgement):
    """A judged design (:class:`hydrocreep.gate.results.DesignJudgement`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import judgement_repr

        return judgement_repr(self)

    def _repr_html_(self) -> str:
        from hydrocreep.report.dataframes import result_html

        return result_html(self)

    def to_dataframe(self, units: str = "si") -> Any:
        """The points as a pandas DataFrame (:func:`hydrocreep.report.dataframes.judgement_frame`).

        Parameters
        ----------
        units
            ``si`` (the default), ``engineering`` or ``imperial``, the numeric columns' unit
            system (:func:`hydrocreep.report.dataframes.in_units`)

        Returns
        -------
        frame : Any
            pandas.DataFrame, one row a point; ``frame.attrs["units"]`` names each column's unit
        """
        from hydrocreep.report.dataframes import in_units, judgement_frame

        return in_units(judgement_frame(self), units)

    def plot(self, path: str | os.PathLike[str] | None = None, ax: Any = None) -> Any:
        """The critical line Z0(zeta) with the design's points (Fig. 8).

        Parameters
        ----------
        path
            str or os.PathLike, optional
            File to save it to (.png, .svg, .pdf); None: only return the figure.
        ax
            matplotlib.axes.Axes, optional
            Axes to draw on (a subplot of the caller's figure); None: a figure of its own.

        Returns
        -------
        figure : Any
            matplotlib.figure.Figure
            The figure drawn on (needs hydrocreep[plot]).
        """
        from hydrocreep.report.plots import plot_critical_line

        return plot_critical_line(_figure_path(path), self, ax=ax)


class SweepResult(Sweep):
    """A sweep (:class:`hydrocreep.studies.sweep.Sweep`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import sweep_repr

        return sweep_repr(self)

    def _repr_html_(self) -> str:
        from hydrocreep.report.dataframes import result_html

        return result_html(self)

    def to_dataframe(self, units: str = "si") -> Any:
        """The grid as a pandas DataFrame (:func:`hydrocreep.report.dataframes.sweep_frame`).

        Parameters
        ----------
        units
            ``si`` (the default), ``engineering`` or ``imperial``, the numeric columns' unit
            system (:func:`hydrocreep.report.dataframes.in_units`)

        Returns
        -------
        frame : Any
            pandas.DataFrame, one row a grid point; ``frame.attrs["units"]`` names each column's unit
        """
        from hydrocreep.report.dataframes import in_units, sweep_frame

        return in_units(sweep_frame(self), units)

    def plot(self, path: str | os.PathLike[str] | None = None, ax: Any = None) -> Any:
        """Z and Z0 against the swept field (1-D) or the creep map (2-D).

        Parameters
        ----------
        path
            str or os.PathLike, optional
            File to save it to (.png, .svg, .pdf); None: only return the figure.
        ax
            matplotlib.axes.Axes, optional
            Axes to draw on (a subplot of the caller's figure); None: a figure of its own.

        Returns
        -------
        figure : Any
            matplotlib.figure.Figure
            The figure drawn on (needs hydrocreep[plot]).
        """
        from hydrocreep.report.plots import plot_creep_map, plot_sweep

        target = _figure_path(path)
        return (plot_sweep if len(self.axes) == 1 else plot_creep_map)(self, target, ax=ax)


class NameplateResult(Rating):
    """A nameplate rating (:class:`hydrocreep.studies.nameplate.Rating`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import rating_repr

        return rating_repr(self)

    def _repr_html_(self) -> str:
        from hydrocreep.report.dataframes import result_html

        return result_html(self)

    def to_dataframe(self, units: str = "si") -> Any:
        """The per-angle table as a pandas DataFrame (:func:`hydrocreep.report.dataframes.rating_frame`).

        Parameters
        ----------
        units
            ``si`` (the default), ``engineering`` or ``imperial``, the numeric columns' unit
            system (:func:`hydrocreep.report.dataframes.in_units`)

        Returns
        -------
        frame : Any
            pandas.DataFrame, one row a swash angle; ``frame.attrs["units"]`` names each column's unit
        """
        from hydrocreep.report.dataframes import in_units, rating_frame

        return in_units(rating_frame(self), units)

    def plot(self, path: str | os.PathLike[str] | None = None, design: str = "") -> Any:
        """The lowest stable speed and flow against swash angle, the plate's worst values marked.

        Parameters
        ----------
        path
            str or os.PathLike, optional
            File to save it to (.png, .svg, .pdf); None: only return the figure.
        design
            str, optional
            The design's name, for the title.

        Returns
        -------
        figure : Any
            matplotlib.figure.Figure
            The figure (needs hydrocreep[plot]).
        """
        from hydrocreep.report.plots import plot_rating

        return plot_rating(self, design, _figure_path(path))


class SimulationResult(SimulationRun):
    """A simulated response (:class:`hydrocreep.studies.simulate.SimulationRun`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import run_repr

        return run_repr(self)

    def _repr_html_(self) -> str:
        from hydrocreep.report.dataframes import result_html

        return result_html(self)

    def to_dataframe(self, units: str = "si") -> Any:
        """The trace as a pandas DataFrame indexed by time (:func:`hydrocreep.report.dataframes.run_frame`).

        Parameters
        ----------
        units
            ``si`` (the default), ``engineering`` or ``imperial``, the numeric columns' unit
            system (:func:`hydrocreep.report.dataframes.in_units`)

        Returns
        -------
        frame : Any
            pandas.DataFrame, one row a sample, indexed by time; ``frame.attrs["units"]`` names each column's unit
        """
        from hydrocreep.report.dataframes import in_units, run_frame

        return in_units(run_frame(self), units)

    def plot(self, path: str | os.PathLike[str] | None = None, design: str | None = None) -> Any:
        """Speed and load pressure against time, one panel each.

        Parameters
        ----------
        path
            str or os.PathLike, optional
            File to save it to (.png, .svg, .pdf); None: only return the figure.
        design
            str, optional
            The design's name, for the title; default: the spec's.

        Returns
        -------
        figure : Any
            matplotlib.figure.Figure
            The figure (needs hydrocreep[plot]).
        """
        from hydrocreep.report.plots import plot_simulation

        return plot_simulation(self, self.design if design is None else design, _figure_path(path))


class UncertaintyResult(UncertaintyStudy):
    """A tolerance study (:class:`hydrocreep.studies.uncertainty.UncertaintyStudy`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import study_repr

        return study_repr(self)

    def _repr_html_(self) -> str:
        from hydrocreep.report.dataframes import result_html

        return result_html(self)

    def to_dataframe(self, units: str = "si") -> Any:
        """The points as a pandas DataFrame (:func:`hydrocreep.report.dataframes.study_frame`).

        Parameters
        ----------
        units
            ``si`` (the default), ``engineering`` or ``imperial``, the numeric columns' unit
            system (:func:`hydrocreep.report.dataframes.in_units`)

        Returns
        -------
        frame : Any
            pandas.DataFrame, one row a point; ``frame.attrs["units"]`` names each column's unit
        """
        from hydrocreep.report.dataframes import in_units, study_frame

        return in_units(study_frame(self), units)

    def plot(self, path: str | os.PathLike[str] | None = None) -> Any:
        """The Sobol' indices of each point (a study run with ``sensitivity=True``), a panel each.

        Parameters
        ----------
        path
            str or os.PathLike, optional
            File to save it to (.png, .svg, .pdf); None: only return the figure.

        Returns
        -------
        figure : Any
            matplotlib.figure.Figure
            The figure (needs hydrocreep[plot]).
        """
        from hydrocreep.report.plots import plot_sensitivity

        return plot_sensitivity(self, _figure_path(path))


class FitSummary(FitResult):
    """A rig fit (:class:`hydrocreep.studies.fit.FitResult`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import fit_repr

        return fit_repr(self)

    def _repr_html_(self) -> str:
        from hydrocreep.report.dataframes import result_html

        return result_html(self)

    def to_dataframe(self, units: str = "si") -> Any:
        """The parameters as a pandas DataFrame (:func:`hydrocreep.report.dataframes.fit_frame`).

        Parameters
        ----------
        units
            ``si`` (the default), ``engineering`` or ``imperial``, the numeric columns' unit
            system (:func:`hydrocreep.report.dataframes.in_units`)

        Returns
        -------
        frame : Any
            pandas.DataFrame, one row a parameter; ``frame.attrs["units"]`` names each column's unit
        """
        from hydrocreep.report.dataframes import fit_frame, in_units

        return in_units(fit_frame(self), units)


class MapFitSummary(MapFit):
    """A steady-state map fit (:class:`hydrocreep.studies.map_fit.MapFit`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import map_fit_repr

        return map_fit_repr(self)

    def to_dataframe(self) -> Any:
        """The coefficients as a pandas DataFrame (:func:`hydrocreep.report.dataframes.fit_frame`).

        Returns
        -------
        frame : Any
            pandas.DataFrame, one row a coefficient (its dotted path the index), its SI unit in column ``unit``
        """
        from hydrocreep.report.dataframes import fit_frame

        return fit_frame(self)


def _shown_as(name: str, face: type[_Result], study: Callable[..., Any]) -> Callable[..., _Result]:
    """``study`` as the entry point ``name``, returning its result as ``face``, a subclass that
    only adds how it shows.

    The result's fields are taken over as they are (``face`` adds no field, so the result's
    state is the whole of the new one's; nothing is computed again)."""

    @functools.wraps(study)
    def shown(*args: Any, **options: Any) -> _Result:
        result = study(*args, **options)
        presented: _Result = object.__new__(face)
        vars(presented).update(vars(result))
        return presented

    shown.__name__ = shown.__qualname__ = name
    return shown


judge = _shown_as("judge", JudgedDesign, _judge)
sweep = _shown_as("sweep", SweepResult, _run_sweep)
nameplate = _shown_as("nameplate", NameplateResult, _nameplate_rating)
simulate = _shown_as("simulate", SimulationResult, _run_simulation)
uncertainty = _shown_as("uncertainty", UncertaintyResult, _uncertainty)
fit = _shown_as("fit", FitSummary, _fit)
fit_map = _shown_as("fit_map", MapFitSummary, _fit_map)

# the names of the first releases, kept
run_sweep = sweep
nameplate_rating = nameplate
run_simulation = simulate


def _check_object(name: str, value: Any, kind: type[Any]) -> None:
    """``value`` is a ``kind`` whose fields are numbers or arrays of numbers (or None), SI."""
    if not isinstance(value, kind):
        raise ArgumentError(name, f"expected a hydrocreep.{kind.__name__}, got {type(value).__name__}")
    for field in dataclasses.fields(value):
        item = getattr(value, field.name)
        if item is None:
            continue
        array = np.asarray(item) if not isinstance(item, (str, bytes)) else None
        if array is None or array.dtype.kind not in "iuf":
            raise ArgumentError(f"{name}.{field.name}", f"expected a number or an array of numbers (SI), "
                                                         f"got {item!r:.60} ({type(item).__name__})")

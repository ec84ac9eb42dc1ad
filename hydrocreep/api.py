"""The library's face for a notebook: the commands as functions, whose results show themselves.

Each function runs the study of the command it is named after and returns its result as the
study made it, with three things a notebook wants added: a one-line ``repr``, a pandas
``to_dataframe()`` and, where the result has a figure, ``plot(path)``. Those come from the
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
from hydrocreep.gate.judge import DesignJudgement
from hydrocreep.gate.judge import judge as _judge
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
    :class:`~hydrocreep.errors.ArgumentError` naming it."""
    for name, value, kind in (("transformer", transformer, Transformer), ("fluid", fluid, Fluid),
                              ("conditions", conditions, OperatingConditions)):
        _check_object(name, value, kind)
    require_valid(transformer, fluid, conditions)
    result = assess_points(transformer, fluid, conditions, **options)
    trusted = check_assessment(result)
    if not trusted.all_valid:
        raise InputError(f"no trustworthy result: {trusted.message()}")
    return result


def _figure_path(path: str | os.PathLike[str]) -> Path:
    """``path`` as a Path, once matplotlib is known to be there (hydrocreep[plot])."""
    from hydrocreep.report.plots import require_matplotlib

    target = Path(path)
    require_matplotlib(target)
    return target


class JudgedDesign(DesignJudgement):
    """A judged design (:class:`hydrocreep.gate.judge.DesignJudgement`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import judgement_repr

        return judgement_repr(self)

    def to_dataframe(self) -> Any:
        """The points as a pandas DataFrame (:func:`hydrocreep.report.dataframes.judgement_frame`)."""
        from hydrocreep.report.dataframes import judgement_frame

        return judgement_frame(self)

    def plot(self, path: str | os.PathLike[str]) -> None:
        """The critical line Z0(zeta) with the design's points (Fig. 8) to ``path`` (.png, .svg,
        .pdf; needs hydrocreep[plot])."""
        from hydrocreep.report.plots import plot_critical_line

        plot_critical_line(_figure_path(path), self)


class SweepResult(Sweep):
    """A sweep (:class:`hydrocreep.studies.sweep.Sweep`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import sweep_repr

        return sweep_repr(self)

    def to_dataframe(self) -> Any:
        """The grid as a pandas DataFrame (:func:`hydrocreep.report.dataframes.sweep_frame`)."""
        from hydrocreep.report.dataframes import sweep_frame

        return sweep_frame(self)

    def plot(self, path: str | os.PathLike[str]) -> None:
        """Z and Z0 against the swept field (1-D) or the creep map (2-D) to ``path`` (.png,
        .svg, .pdf; needs hydrocreep[plot])."""
        from hydrocreep.report.plots import plot_creep_map, plot_sweep

        target = _figure_path(path)
        (plot_sweep if len(self.axes) == 1 else plot_creep_map)(self, target)


class NameplateResult(Rating):
    """A nameplate rating (:class:`hydrocreep.studies.nameplate.Rating`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import rating_repr

        return rating_repr(self)

    def to_dataframe(self) -> Any:
        """The per-angle table as a pandas DataFrame (:func:`hydrocreep.report.dataframes.rating_frame`)."""
        from hydrocreep.report.dataframes import rating_frame

        return rating_frame(self)


class SimulationResult(SimulationRun):
    """A simulated response (:class:`hydrocreep.studies.simulate.SimulationRun`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import run_repr

        return run_repr(self)

    def to_dataframe(self) -> Any:
        """The trace as a pandas DataFrame indexed by time (:func:`hydrocreep.report.dataframes.run_frame`)."""
        from hydrocreep.report.dataframes import run_frame

        return run_frame(self)

    def plot(self, path: str | os.PathLike[str], design: str = "") -> None:
        """Speed and load pressure against time to ``path`` (.png, .svg, .pdf; needs
        hydrocreep[plot])."""
        from hydrocreep.report.plots import plot_simulation

        plot_simulation(self, design, _figure_path(path))


class UncertaintyResult(UncertaintyStudy):
    """A tolerance study (:class:`hydrocreep.studies.uncertainty.UncertaintyStudy`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import study_repr

        return study_repr(self)

    def to_dataframe(self) -> Any:
        """The points as a pandas DataFrame (:func:`hydrocreep.report.dataframes.study_frame`)."""
        from hydrocreep.report.dataframes import study_frame

        return study_frame(self)

    def plot(self, path: str | os.PathLike[str]) -> None:
        """The Sobol' indices of each point (a study run with ``sensitivity=True``) to ``path``
        (.png, .svg, .pdf; needs hydrocreep[plot])."""
        from hydrocreep.report.plots import plot_sensitivity

        plot_sensitivity(self, _figure_path(path))


class FitSummary(FitResult):
    """A rig fit (:class:`hydrocreep.studies.fit.FitResult`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import fit_repr

        return fit_repr(self)

    def to_dataframe(self) -> Any:
        """The parameters as a pandas DataFrame (:func:`hydrocreep.report.dataframes.fit_frame`)."""
        from hydrocreep.report.dataframes import fit_frame

        return fit_frame(self)


class MapFitSummary(MapFit):
    """A steady-state map fit (:class:`hydrocreep.studies.map_fit.MapFit`) in a notebook."""

    def __repr__(self) -> str:
        from hydrocreep.report.dataframes import map_fit_repr

        return map_fit_repr(self)

    def to_dataframe(self) -> Any:
        """The coefficients as a pandas DataFrame (:func:`hydrocreep.report.dataframes.fit_frame`)."""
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

"""The breakaway torque T_s from rig runs, as the paper measured it (Sec. III.C.1).

Each run is a start-up recorded from rest with the port pressures (``P_A``, ``P_B``, optionally
``P_T`` columns, :mod:`hydrocreep.studies.rig`). Its breakaway instant is found from the speed
(:func:`~hydrocreep.studies.rig.detect_breakaway`); the last sample before it is the rotor at
rest with the driving torque about to overcome the static friction, so there

    T_s = [(P_A - P_T) |V_A| - (P_B - P_T) |V_B|] / 2pi

(Eq. 2 and 3 with the torque balance's signs, Eq. 11; docs/derivations.md, section 21: the paper
prints the two port torques added). The displacements are the spec's at the runs' operating
point (Eq. 1). Over several runs the estimate is their mean, with the sample standard deviation
as its spread.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hydrocreep.errors import InputError
from hydrocreep.specfile.problems import SpecError, SpecProblem
from hydrocreep.studies.rig import MeasuredRun, detect_breakaway, read_run

if TYPE_CHECKING:
    from hydrocreep.specfile.models import DesignSpec

__all__ = ["BreakawayEstimate", "BreakawayRun", "breakaway_spec_text", "estimate_breakaway"]


@dataclass(frozen=True)
class BreakawayRun:
    """One run's breakaway, SI: the sample just before it (``time`` on the file's axis) and the
    port pressures there, and the torque of the balance at that sample (T_s of this run)."""

    file: str
    breakaway_time: float
    time: float
    supply_pressure: float
    load_pressure: float
    tank_pressure: float
    torque: float


@dataclass(frozen=True)
class BreakawayEstimate:
    """T_s over the runs [N*m]: ``mean``, ``spread`` (sample standard deviation; NaN for one
    run), ``low`` and ``high``; the point's displacements ``a`` and ``b`` [m^3/rev] used."""

    point: str
    a: float
    b: float
    runs: tuple[BreakawayRun, ...]
    mean: float
    spread: float
    low: float
    high: float


def _run_breakaway(run: MeasuredRun, a: float, b: float) -> BreakawayRun:
    from hydrocreep.model.dynamics import driving_torque

    def problem(message: str) -> SpecError:
        return SpecError([SpecProblem(run.file, None, "", message)])

    if run.supply_pressure is None or run.load_pressure is None:
        missing = "P_A" if run.supply_pressure is None else "P_B"
        raise problem(f"no {missing} column: the breakaway torque needs the port pressures just before the start "
                      f"(a header such as 'P_A [MPa]', 'P_B [MPa]', optionally 'P_T [MPa]')")
    try:
        start = detect_breakaway(run.time, run.speed)
    except InputError as error:
        raise problem(str(error)) from None
    before = np.nonzero(run.time < start)[0]
    if before.size == 0:
        raise problem("no sample before the breakaway: the record must start with the rotor at rest")
    k = int(before[-1])
    tank = 0.0 if run.tank_pressure is None else float(run.tank_pressure[k])
    P_A, P_B = float(run.supply_pressure[k]), float(run.load_pressure[k])
    torque = float(driving_torque(a, b, P_A - tank, P_B - tank))
    return BreakawayRun(run.file, start, float(run.time[k]), P_A, P_B, tank, torque)


def estimate_breakaway(spec: DesignSpec, files: Sequence[str | os.PathLike[str]], point: str | None = None) -> BreakawayEstimate:
    """T_s from each run's port pressures just before its start, at ``point`` (default: the
    spec's first operating point), averaged over the runs.

    Parameters
    ----------
    spec
        DesignSpec, the validated spec
    files
        the rig runs' CSV files
    point
        the operating point the runs were taken at; None: the spec's first

    Returns
    -------
    estimate : BreakawayEstimate
        T_s's mean, spread and range over the runs, [N*m]
    """
    from hydrocreep.model.assessment import assess_points

    points = [p.name for p in spec.operating_points]
    chosen = point if point is not None else points[0]
    if chosen not in points:
        raise InputError(f"--point: no operating point {chosen!r}; the spec has {', '.join(points)}")
    if not files:
        raise InputError("name the runs: RUN.csv ...")
    assessed = assess_points(*spec.point_inputs(points.index(chosen)))
    a, b = abs(float(assessed.displacement_A)), abs(float(assessed.displacement_B))
    runs = tuple(_run_breakaway(read_run(f, chosen, None, whole=True), a, b) for f in files)
    torques = np.array([r.torque for r in runs])
    spread = float(np.std(torques, ddof=1)) if torques.size > 1 else math.nan
    return BreakawayEstimate(chosen, a, b, runs, float(np.mean(torques)), spread, float(torques.min()),
                             float(torques.max()))


def breakaway_spec_text(text: str, estimate: BreakawayEstimate, files: Sequence[str], date: str) -> str:
    """The spec's text with ``transformer.static_friction_torque`` set to the estimate, commented
    with where it came from (:mod:`hydrocreep.specfile.rewrite`, as ``fit --write``).

    Parameters
    ----------
    text
        the spec's text
    estimate
        BreakawayEstimate, the T_s to write, [N*m]
    files
        the runs' files, named in the comment
    date
        the day of the estimate (ISO), named in the comment

    Returns
    -------
    text : str
        the spec's text with the new T_s
    """
    from hydrocreep.specfile.rewrite import Replacement, replace_values

    spread = "" if math.isnan(estimate.spread) else f", spread {estimate.spread:.2g} N*m"
    note = (f"T_s from the port pressures before breakaway (Sec. III.C.1) of {', '.join(files)} on {date}, "
            f"{len(estimate.runs)} run(s){spread}")
    return replace_values(text, {"transformer.static_friction_torque": Replacement(f"{estimate.mean:.6g} N*m", note)})

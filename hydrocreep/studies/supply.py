"""``simulate --supply-trace``: a start-up under the supply pressure a rig measured.

The paper explains its largest gap between theory and rig by the pump's pressure P_A not
reaching its set value at once (Sec. III.C.2, conclusion 4). Here P_A(t) is the run's
``supply_pressure`` column, piecewise linear between its samples
(:class:`~hydrocreep.model.supply.SupplyTrace`), on the numerical engine. The simulation's
t = 0 is the run's first sample: the rotor at rest, P_B the run's load pressure there (where
it measured one) or the tank's, 0 (a throttle passes nothing there; a flow load draws its demand
meanwhile, into the cavity model's void or from a clamped load); it breaks away when
``a P_A(t) - b P_B = 2 pi T_s`` (Eq. 14) is first met. The tank is at the spec's pressure. The
exact engine's closed forms step P_A: a run the exact engine would take goes to the numerical
engine, and says so.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

from hydrocreep.errors import ArgumentError, InputError
from hydrocreep.model.modes import Model
from hydrocreep.model.supply import SupplyTrace
from hydrocreep.studies.rig import MeasuredSupply

__all__ = ["SupplyStart", "checked_supply", "engine_supply", "read_supply_option", "supply_start"]


@dataclass(frozen=True)
class SupplyStart:
    """What a run under a measured supply started from and when it broke away, SI.

    ``first_time`` is the run's first sample on its file's time axis (the simulation's t = 0);
    ``end`` the last sample's time after it; ``rest_pressure`` P_B at t = 0, ``measured`` whether
    it is the run's (else the tank's, 0); ``breakaway_time`` NaN where the rotor did not break
    away within the run."""

    file: str
    first_time: float
    end: float
    lowest_pressure: float
    highest_pressure: float
    rest_pressure: float
    measured: bool
    breakaway_time: float = math.nan


def read_supply_option(supply_trace: Any) -> MeasuredSupply | None:
    """The run named by ``supply_trace`` (a path; None: the point's constant P_A), read with its
    located refusals (:func:`hydrocreep.studies.rig.read_supply`). Raises
    :class:`~hydrocreep.errors.ArgumentError` for a value that is no path.

    Parameters
    ----------
    supply_trace
        the path of the run's CSV, or None

    Returns
    -------
    supply : MeasuredSupply | None
        MeasuredSupply, the run's P_A(t) [Pa]; None without a supply trace
    """
    if supply_trace is None:
        return None
    if not isinstance(supply_trace, (str, os.PathLike)):
        raise ArgumentError("supply_trace", f"expected the path of a run (CSV), got {supply_trace!r:.80}")
    from hydrocreep.studies.rig import read_supply

    return read_supply(supply_trace)


def checked_supply(supply: MeasuredSupply, model: Model, duration: float | None, steady_start: bool,
                   worst_angle: bool) -> float:
    """The duration [s] of a run under ``supply`` (default: to its last sample), after refusing
    what cannot take a time-varying supply: the linear model (its closed form steps P_A), a
    steady start, the worst-angle search, or a duration beyond the run (each an
    :class:`~hydrocreep.errors.InputError`).

    Parameters
    ----------
    supply
        MeasuredSupply, the run's P_A(t) [Pa]
    model
        Model, the start-up model asked for
    duration
        the duration asked for, [s], or None: to the run's last sample
    steady_start
        whether the rotor was asked to start running (``--from-steady``)
    worst_angle
        whether the worst breakaway angle was asked to be searched

    Returns
    -------
    duration : float
        how long to simulate from the run's first sample, [s]
    """
    file = supply.file
    if model == Model.LINEAR:
        raise InputError(f"--supply-trace {file}: the linear model's closed form starts at breakaway under a constant "
                         "supply pressure; a measured supply is simulated by the numerical engine (--model stick-slip "
                         "or piston)")
    if steady_start:
        raise InputError(f"--supply-trace {file} starts the rotor at rest at the run's first sample; --from-steady "
                         "starts it running: give one of them")
    if worst_angle:
        raise InputError(f"--supply-trace {file}: the worst breakaway angle is searched under the point's constant "
                         "supply pressure; give the rotor angle at rest (--start-angle)")
    end = supply.trace.end
    if duration is None:
        return end
    if duration > end:
        raise InputError(f"--duration {duration:.12g} s is beyond the supply trace {file}, whose last sample is at "
                         f"{end:.12g} s after its first (the simulation's t = 0); give at most {end:.12g} s or leave "
                         "--duration out")
    return duration


def engine_supply(supply: MeasuredSupply, floor: float) -> tuple[SupplyTrace, float]:
    """(P_A(t), P_B at rest) [Pa] of ``supply`` as the engines take pressures, relative to the
    tank at the spec's pressure P_T (``floor`` is -P_T: :mod:`hydrocreep.model.back_pressure`);
    P_B at rest is the run's, else the tank's (0 relative to it). At P_T = 0 they are the run's
    values to the bit.

    Parameters
    ----------
    supply
        MeasuredSupply, the run's P_A(t) [Pa]
    floor
        -P_T, the tank's pressure with its sign turned, [Pa]

    Returns
    -------
    trace : SupplyTrace
        P_A(t) relative to the tank, [Pa]
    rest_pressure : float
        P_B at rest relative to the tank, [Pa]
    """
    trace = supply.trace
    shifted = SupplyTrace(trace.times, tuple(pressure + floor for pressure in trace.pressures))
    return shifted, (0.0 if supply.load_pressure is None else supply.load_pressure + floor)


def supply_start(supply: MeasuredSupply, breakaway_time: float) -> SupplyStart:
    """The :class:`SupplyStart` of a run under ``supply`` that broke away at ``breakaway_time`` [s].

    Parameters
    ----------
    supply
        MeasuredSupply, the run's P_A(t) [Pa]
    breakaway_time
        when the rotor broke away after the run's first sample, [s]; NaN where it did not

    Returns
    -------
    start : SupplyStart
        what the run started from and when it broke away, SI
    """
    lowest, highest = supply.trace.span()
    measured = supply.load_pressure is not None
    return SupplyStart(supply.file, supply.first_time, supply.trace.end, lowest, highest,
                       supply.load_pressure if supply.load_pressure is not None else 0.0, measured, breakaway_time)


def compared_run(compare: str | None, point: str | None, breakaway_time: float | str | None,
                 supply_trace: str | None, switched_on: bool = False) -> Any:
    """The measured run ``--compare`` names (:class:`~hydrocreep.studies.rig.MeasuredRun`), on the
    simulation's time axis: from breakaway (``breakaway_time``, :func:`hydrocreep.studies.rig.read_run`),
    or, under a supply trace or the spec's first-order supply (``switched_on``), from its first
    sample, as the simulation is: a breakaway shift given with either is refused (the simulation
    finds the breakaway itself), and so is one given without a run to compare (it would be
    ignored); None without ``compare``.

    Parameters
    ----------
    compare
        the run's CSV (``--compare``), or None
    point
        the name of the spec's operating point the run was made at, or None
    breakaway_time
        ``--breakaway-time``: None, the breakaway's time on the file's axis [s], or ``"auto"``
    supply_trace
        the supply trace's CSV (``--supply-trace``), or None
    switched_on
        whether the spec's ``supply.time_constant`` starts the simulation at switch-on

    Returns
    -------
    run : Any
        MeasuredRun, the measured run on the simulation's time axis, SI; None without ``compare``
    """
    if compare is None:
        if breakaway_time is not None:
            raise InputError("--breakaway-time places the breakaway on a measured run's time axis; it needs the "
                             "run (--compare RUN.csv), and without one it would be ignored")
        return None
    from hydrocreep.studies.rig import read_run, read_run_from_first_sample

    if supply_trace is None and not switched_on:
        return read_run(compare, point, breakaway_time)
    if breakaway_time is not None:
        start = (f"--supply-trace {supply_trace}: the simulation starts at the run's first sample" if supply_trace
                 else "the spec's supply.time_constant: the simulation starts at switch-on")
        raise InputError(f"--breakaway-time with {start}, at rest, and finds the breakaway itself; {compare} is "
                         "compared on that time axis, from its own first sample: leave --breakaway-time out")
    return read_run_from_first_sample(compare, point)

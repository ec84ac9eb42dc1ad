"""One result type for a simulated time response, whatever engine made it (the linear closed
form of Eq. 18, the exact engine, the numerical engine), after python-control's
``TimeResponseData``: the time, the states by name, the phase of each sample and the instants
the engine found (stops, restarts, load changes). SI units throughout; numpy only.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["STATE_UNITS", "TRACE_CHUNK", "LoadChangeResponse", "TraceResult", "TraceSamples"]

FloatArray = NDArray[np.float64]

#: The states a trace may hold, by name, with their SI units: every engine has the speed and
#: the load pressure; the cavity volume is 0 outside a cavity; the rotor angle only where the
#: engine integrates it (the numerical engine).
STATE_UNITS: dict[str, str] = {"speed": "rad/s", "load_pressure": "Pa", "cavity_volume": "m^3", "rotor_angle": "rad"}

#: Samples of a trace made, or written, together: a long trace is made and written this many
#: at a time, so that what it holds meanwhile does not grow with its length.
TRACE_CHUNK = 1 << 16

#: Per load change: (time [s], new load flow [m^3/s], lowest speed after it [rad/s], stops, each until the next change or the end).
LoadChangeResponse = tuple[float, float, float, int, float]


@dataclass(frozen=True)
class TraceResult:
    """A time response: ``states[name]`` at ``time`` (names of :data:`STATE_UNITS`), the phase
    of each sample (``slide``, ``stick``, ``clamp``, ``cavity``; ``reversed`` for the linear
    model past a stop), and what the engine found, exactly rather than from the samples."""

    engine: str                                   # linear, exact or numerical
    time: FloatArray                              # [s]
    states: Mapping[str, FloatArray]
    phase: NDArray[np.object_]
    stop_times: list[float] = field(default_factory=list)       # [s]
    restart_times: list[float] = field(default_factory=list)    # [s]
    load_changes: list[LoadChangeResponse] = field(default_factory=list)
    clamped_time: float = 0.0                     # time with P_B held at 0 (clamp or cavity) [s]
    #: the largest void the load drew [m^3] and the time it refilled [s] (inf: never; NaN: no cavity)
    largest_cavity: tuple[float, float] = (0.0, math.nan)
    start_angle: float | None = None              # the rotor angle at breakaway [rad] (pistons)

    def __post_init__(self) -> None:
        unknown = set(self.states) - set(STATE_UNITS)
        if unknown or not {"speed", "load_pressure"} <= set(self.states):
            raise ValueError(f"a trace holds the speed, the load pressure and some of {sorted(STATE_UNITS)}; "
                             f"got {sorted(self.states)}")

    @property
    def state_labels(self) -> list[str]:
        """The names of the states this trace holds (python-control's ``state_labels``)."""
        return list(self.states)

    @property
    def speed(self) -> FloatArray:
        """omega [rad/s]."""
        return self.states["speed"]

    @property
    def load_pressure(self) -> FloatArray:
        """P_B [Pa]."""
        return self.states["load_pressure"]

    @property
    def cavity_volume(self) -> FloatArray:
        """The void V_c [m^3] (zeros where the engine has no cavity)."""
        volume = self.states.get("cavity_volume")
        return np.zeros_like(self.time) if volume is None else volume

    @property
    def rotor_angle(self) -> FloatArray | None:
        """phi [rad] where the engine has it, else None."""
        return self.states.get("rotor_angle")

    def column(self, name: str) -> NDArray[Any]:
        """One column of the trace by name: ``time``, ``phase`` or a state of :data:`STATE_UNITS`
        (the cavity volume 0 where the engine has none).

        Parameters
        ----------
        name
            ``time``, ``phase`` or a state of :data:`STATE_UNITS`

        Returns
        -------
        column : NDArray[Any]
            the column, in its unit (:data:`STATE_UNITS`; [s] for the time), shape (n,)
        """
        if name in ("time", "phase", "cavity_volume"):
            return getattr(self, name)  # type: ignore[no-any-return]
        return self.states[name]

    def stops_within(self, duration: float) -> int:
        """The stops at or before ``duration`` [s].

        Parameters
        ----------
        duration
            time from the start, [s]

        Returns
        -------
        stops : int
            number of stops, [-]
        """
        return len([t for t in self.stop_times if t <= duration])

    def resampled(self, times: FloatArray) -> TraceResult:
        """The trace at ``times`` [s]: each state linearly between the samples (in time order,
        the first of equal times first), the phase of the first sample at or after each time;
        the engine's findings unchanged.

        Parameters
        ----------
        times
            times, [s], shape (n,)

        Returns
        -------
        trace : TraceResult
            at ``times``, SI
        """
        order = np.argsort(self.time, kind="stable")
        own = self.time[order]
        states = {name: np.interp(times, own, values[order]) for name, values in self.states.items()}
        phase = self.phase[order][np.clip(np.searchsorted(own, times), 0, own.size - 1)]
        return TraceResult(self.engine, np.asarray(times, dtype=float), states, phase, self.stop_times,
                           self.restart_times, self.load_changes, self.clamped_time, self.largest_cavity,
                           self.start_angle)


#: The samples of a trace at some times [s]: its states by name, and the phase of each sample.
Samples = tuple[dict[str, FloatArray], NDArray[np.object_]]
#: One column of a trace's samples at some times [s]: ``column(times, name)``, ``name`` a state
#: of :data:`STATE_UNITS` or ``phase``.
Column = Callable[[FloatArray, str], NDArray[Any]]


@dataclass(frozen=True)
class TraceSamples:
    """A trace whose samples are made when they are asked for: ``findings`` is the trace with
    no samples (what the engine found), ``evaluate(times)`` makes the samples at ``times``.
    :meth:`whole` makes them all; :meth:`chunks` a part at a time, for a reader that writes
    them out as they come (what it holds does not grow with the number of samples)."""

    time: FloatArray
    findings: TraceResult
    evaluate: Callable[[FloatArray], Samples]
    #: one column alone (what a writer of a column at a time asks); None: from :attr:`evaluate`
    column: Column | None = None

    def whole(self) -> TraceResult:
        """The trace at every sample, made at once.

        Returns
        -------
        trace : TraceResult
            SI
        """
        return self._at(self.time)

    def chunks(self, size: int = TRACE_CHUNK) -> Iterator[TraceResult]:
        """The trace a part of at most ``size`` samples at a time, in time order.

        Parameters
        ----------
        size
            most samples a part, [-]

        Yields
        ------
        part : TraceResult
            the next samples, SI
        """
        for low in range(0, self.time.size, size):
            yield self._at(self.time[low:low + size])

    def column_chunks(self, name: str, size: int = TRACE_CHUNK) -> Iterator[NDArray[Any]]:
        """The column ``name`` (:meth:`TraceResult.column`) a part of at most ``size`` samples at
        a time, in time order, made alone where the engine can (:attr:`column`).

        Parameters
        ----------
        name
            ``time``, ``phase`` or a state of :data:`STATE_UNITS`
        size
            most samples a part, [-]

        Yields
        ------
        part : NDArray[Any]
            the next samples of the column, in its unit
        """
        for low in range(0, self.time.size, size):
            times = self.time[low:low + size]
            if name == "time":
                yield times
            elif self.column is not None:
                yield self.column(times, name)
            else:
                yield self._at(times).column(name)

    def _at(self, times: FloatArray) -> TraceResult:
        states, phase = self.evaluate(times)
        return dataclasses.replace(self.findings, time=times, states=states, phase=phase)


def trace_chunks(trace: TraceResult, size: int = TRACE_CHUNK) -> Iterator[TraceResult]:
    """A trace whose samples are made already, a part of at most ``size`` samples at a time.

    Parameters
    ----------
    trace
        TraceResult, SI
    size
        most samples a part, [-]

    Yields
    ------
    part : TraceResult
        the next samples, SI
    """
    for low in range(0, max(trace.time.size, 1), size):
        part = slice(low, low + size)
        yield dataclasses.replace(trace, time=trace.time[part], phase=trace.phase[part],
                                  states={name: values[part] for name, values in trace.states.items()})

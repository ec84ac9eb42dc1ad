"""What an exact stick-slip response shows, from its phases' closed forms, never from samples.

Every phase of :func:`hydrocreep.engines.exact.simulate_stick_slip` has a closed form, and so has
everything the summary of ``simulate`` reports: a slide's speed and load pressure are a free
response of Eq. 18 plus a constant, whose extrema lie at the zeros of its derivative (known
analytically, :meth:`~hydrocreep.engines.exact.ResponseSignal.free_zeros`); a stick, a clamp and a
cavity are monotone exponentials. During a ramp of the demand a slide's signals gain an affine
part (``ResponseSignal.slope``), and their extrema are located between the closed-form extrema
of their derivatives (:meth:`~hydrocreep.engines.exact.ResponseSignal.extrema`). So the peak speed, the lowest load pressure, the mean speed
(an integral of closed forms) and the settling time do not depend on how densely the trace is
sampled (``simulate --samples``).

The integral of a free response ``y`` of Eq. 18 over ``[0, L]`` follows from the equation
itself: integrating ``y'' + 2 zeta omega_n y' + omega_n^2 y = 0`` gives
``int_0^L y = -(y'(L) - y'(0) + 2 zeta omega_n (y(L) - y(0))) / omega_n^2``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from hydrocreep.engines.exact import (
    CAVITY,
    CLAMP,
    SLIDE,
    STICK,
    Phase,
    ResponseSignal,
    Simulation,
    held_speed_sum,
    slide_signals,
)
from hydrocreep.engines.roots import brentq

__all__ = ["SETTLING_BAND", "ResponseMetrics", "response_metrics"]

#: The settling band, a fraction of the steady speed (python-control's ``step_info`` default).
SETTLING_BAND = 0.02


@dataclass(frozen=True)
class ResponseMetrics:
    """SI; NaN where a quantity does not apply (a settling time with a stop or beyond the window)."""

    peak_speed: float          # [rad/s]
    peak_time: float           # [s], the first time the peak is reached
    settling_time: float       # [s]
    mean_speed: float          # [rad/s], over the first creep cycle, else over the window
    min_load_pressure: float   # [Pa], over the window
    pressure_swing: float      # [Pa], over the first creep cycle, else over the window
    stick_fraction: float      # [-], likewise
    creep_period: float        # [s], NaN without a restart
    settled_beyond_window: bool  # the envelope cannot guarantee the band inside the window


def _length(phase: Phase, until: float) -> float:
    return max(min(phase.end, until) - phase.start, 0.0)


def _knots(signal: ResponseSignal, length: float) -> np.ndarray:
    """0, the signal's extrema in (0, length) and length: between two, the signal is monotone."""
    extrema = signal.extrema(length)
    return np.unique(np.concatenate([[0.0], extrema[(extrema > 0) & (extrema < length)], [length]]))


def _held_speed_integral(phase: Phase, length: float) -> float:
    """int omega over a clamp or cavity phase: J omega' = K - D omega from omega_s [rad]."""
    if phase.system.supply_lag != 0.0:   # under a first-order supply: the sum's own integral
        return held_speed_sum(phase.system, phase.speed).integral()(length)
    K, D, J = phase.system.held_torques
    if D == 0.0:
        return phase.speed * length + K * length * length / (2.0 * J)
    final = K / D
    return final * length + (phase.speed - final) * (J / D) * -math.expm1(-D / J * length)


def _speed_integral(phase: Phase, length: float) -> float:
    """int omega over the first ``length`` seconds of a phase [rad] (module docstring)."""
    if phase.kind == STICK or length == 0.0:
        return 0.0
    if phase.kind in (CLAMP, CAVITY):
        return _held_speed_integral(phase, length)
    omega, _ = slide_signals(phase.system, phase.speed, phase.pressure)
    wn, zeta = omega.omega_n, omega.zeta
    accel = omega.derivative()
    # the free parts of omega and omega' (a ramp's affine part, slope t, taken out)
    y_change = float(omega(length)) - omega.offset - omega.slope * length - omega.y0
    rate_change = float(accel(length)) - accel.offset - accel.y0
    affine = omega.offset * length + 0.5 * omega.slope * length * length
    if omega.decay != 0.0:   # a first-order supply's exponential, integrated apart from the free response
        fade = math.exp(-omega.decay_rate * length)
        y_change -= omega.decay * fade
        rate_change -= accel.decay * fade
        affine += omega.decay * -math.expm1(-omega.decay_rate * length) / omega.decay_rate
    return affine - (rate_change + 2.0 * zeta * wn * y_change) / wn**2


def _extremes(phase: Phase, length: float) -> tuple[float, float, float, float]:
    """(highest speed, its time from the phase start, lowest and highest load pressure) of a phase."""
    if phase.kind == SLIDE:
        omega, pressure = slide_signals(phase.system, phase.speed, phase.pressure)
        knots = _knots(omega, length)
        speeds = omega(knots)
        top = int(np.argmax(speeds))
        levels = pressure(_knots(pressure, length))
        return float(speeds[top]), float(knots[top]), float(np.min(levels)), float(np.max(levels))
    ends = np.array([0.0, length])
    speeds, pressures = phase.evaluate(phase.start + ends)
    top = int(np.argmax(speeds))
    return float(speeds[top]), float(ends[top]), float(np.min(pressures)), float(np.max(pressures))


class _CopiesExtremes:
    """:func:`_extremes` of the copied phases, one row of an array each (a tuple a copy held some
    240 bytes: 120 MB for the 520,000 copies of 10,000 s of the prototype)."""

    def __init__(self, first: int, count: int) -> None:
        self.first = first
        self.rows = np.full((count, 4), np.nan)
        self.found = np.zeros(count, dtype=bool)

    def get(self, k: int) -> tuple[float, float, float, float] | None:
        """The extremes of phase ``k`` if it is a copy whole in the window, else None."""
        i = k - self.first
        if not (0 <= i < self.found.size and self.found[i]):
            return None
        top, when, low, high = self.rows[i].tolist()
        return top, when, low, high


def _copies_extremes(simulation: Simulation) -> _CopiesExtremes:
    """:func:`_extremes` of each copied phase (:attr:`~hydrocreep.engines.exact.Simulation.repeats`)
    whole in the window, by phase number: the template's signals at its extrema, which the
    copies share, and at each copy's own end, in one array operation per phase of the cycle
    (a copy's length, ``end - start``, may differ from its template's in the last bit, and so
    may the signals there: the same numbers as phase by phase)."""
    if simulation.repeats is None:
        return _CopiesExtremes(0, 0)
    first, length, end = simulation.repeats
    phases = simulation.phases
    found = _CopiesExtremes(first + length, end - first - length)
    numbers = np.arange(first + length, end)
    numbers = numbers[np.array([phases[k].end <= simulation.duration for k in numbers], dtype=bool)]
    templates = simulation.template(numbers)
    for template in range(first, first + length):
        chosen = numbers[templates == template]
        if chosen.size:
            starts = np.array([phases[k].start for k in chosen])
            lengths = np.maximum(np.array([phases[k].end for k in chosen]) - starts, 0.0)
            found.rows[chosen - found.first] = _extremes_of_copies(phases[template], starts, lengths)
            found.found[chosen - found.first] = True
    return found


def _extremes_of_copies(phase: Phase, starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """:func:`_extremes` of copies of ``phase`` starting at ``starts`` [s], ``lengths`` [s] long,
    a row (highest speed, its time, lowest and highest load pressure) a copy."""
    if phase.kind != SLIDE:
        ends = (starts + lengths) - starts   # the time at the end, as phase.evaluate finds it
        speed_0, pressure_0 = (float(x[0]) for x in phase.evaluate_from_start(np.zeros(1)))
        speeds, pressures = phase.evaluate_from_start(ends)
        return _with_ends(speed_0, 0.0, pressure_0, pressure_0, speeds, pressures, lengths)
    omega, pressure = slide_signals(phase.system, phase.speed, phase.pressure)
    shortest, longest = float(np.min(lengths)), float(np.max(lengths))
    inner_speed, inner_pressure = _knots(omega, shortest)[:-1], _knots(pressure, shortest)[:-1]
    if (_knots(omega, longest).size != inner_speed.size + 1
            or _knots(pressure, longest).size != inner_pressure.size + 1):   # an extremum at a copy's end
        return np.array([_extremes(dataclasses.replace(phase, start=start), float(tau))
                         for start, tau in zip(starts, lengths)], dtype=np.float64).reshape(-1, 4)
    speeds, levels = omega(inner_speed), pressure(inner_pressure)
    top = int(np.argmax(speeds))
    return _with_ends(float(speeds[top]), float(inner_speed[top]), float(np.min(levels)), float(np.max(levels)),
                      omega(lengths), pressure(lengths), lengths)


def _with_ends(top: float, when: float, low: float, high: float, end_speeds: np.ndarray,
               end_levels: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """The extremes inside a phase (the same for every copy) with those at each copy's end,
    decided as :func:`_extremes` decides them: the first of equal speeds, ``min``/``max``."""
    inside = top >= end_speeds
    return np.column_stack([np.where(inside, top, end_speeds), np.where(inside, when, lengths),
                            np.where(end_levels < low, end_levels, low), np.where(end_levels > high, end_levels, high)])


def _last_exit(phase: Phase, steady: float, band: float, length: float) -> float | None:
    """The last time in the phase's first ``length`` seconds (from its start) at which the
    speed is outside ``steady +- band``; None if it is inside throughout."""
    if phase.kind == SLIDE:
        omega, _ = slide_signals(phase.system, phase.speed, phase.pressure)
        knots = _knots(omega, length)
        deviation = omega(knots) - steady

        def at(tau: float) -> float:
            return omega.at(tau) - steady
    else:
        knots = np.array([0.0, length])
        deviation = phase.evaluate(phase.start + knots)[0] - steady

        def at(tau: float) -> float:
            return float(phase.evaluate(np.array([phase.start + tau]))[0][0]) - steady
    outside = np.nonzero(np.abs(deviation) > band)[0]
    if outside.size == 0:
        return None
    k = int(outside[-1])
    if k == knots.size - 1:
        return float(knots[k])
    level = math.copysign(band, deviation[k])   # monotone from knots[k] to knots[k + 1]
    return float(brentq(lambda tau: at(tau) - level, float(knots[k]), float(knots[k + 1]), xtol=1e-15,
                        rtol=4 * np.finfo(float).eps, maxiter=200))


def _settling(simulation: Simulation, steady: float) -> tuple[float, bool]:
    """(2 % settling time [s] or NaN, whether it is NaN because the window ends too soon)."""
    duration, band = simulation.duration, SETTLING_BAND * abs(steady)
    inside = [p for p in simulation.phases if p.start <= duration]
    last = inside[-1]
    if (any(p.kind == STICK for p in inside) or last.kind != SLIDE or math.isfinite(last.end)
            or last.system.load_flow_rate != 0.0 or last.system.supply_lag != 0.0):   # still ramping or rising
        return math.nan, True
    omega, _ = slide_signals(last.system, last.speed, last.pressure)
    # past this, the free response's envelope is inside the band for good
    guaranteed = last.start + ResponseSignal(0.0, omega.y0, omega.y1, omega.omega_n, omega.zeta).settled_after(band)
    if not guaranteed <= duration:
        return math.nan, True
    for phase in reversed(inside):
        exit_time = _last_exit(phase, steady, band, _length(phase, guaranteed))
        if exit_time is not None:
            return phase.start + exit_time, False
    return 0.0, False


def response_metrics(simulation: Simulation, steady: float) -> ResponseMetrics:
    """The summary quantities of an exact response over its window ``[0, duration]``;
    ``steady`` is the speed of the 2 % settling band [rad/s].

    Parameters
    ----------
    simulation
        Simulation, the exact engine's response
    steady
        the speed of the settling band, [rad/s]

    Returns
    -------
    metrics : ResponseMetrics
        the response's summary quantities, SI
    """
    duration = simulation.duration
    since, until, period = _first_cycle(simulation)
    peak, peak_time, lowest, highest = -math.inf, math.nan, math.inf, -math.inf
    window_lowest = math.inf
    integral = stuck = 0.0
    copied = _copies_extremes(simulation)
    for k, phase in enumerate(simulation.phases):
        if phase.start > duration:
            break
        in_window = _length(phase, duration)
        extremes = copied.get(k) or _extremes(phase, in_window)
        top, when, low, _ = extremes
        if not math.isfinite(peak) or top > peak + 1e-12 * abs(peak):   # a later cycle's equal peak is not new
            peak, peak_time = top, phase.start + when
        window_lowest = min(window_lowest, low)
        if since <= phase.start <= until:
            length = _length(phase, until)
            # the phase's part in the first cycle: all of its part in the window, unless it creeps
            _, _, low_cycle, high_cycle = extremes if length == in_window else _extremes(phase, length)
            lowest, highest = min(lowest, low_cycle), max(highest, high_cycle)
            integral += _speed_integral(phase, length)
            stuck += length if phase.kind == STICK else 0.0
    settling, beyond = _settling(simulation, steady)
    return ResponseMetrics(peak, peak_time, settling, integral / (until - since), window_lowest, highest - lowest,
                           stuck / (until - since), period, beyond)


def _first_cycle(simulation: Simulation) -> tuple[float, float, float]:
    """(start [s], end [s], creep period [s] or NaN) of the window the cycle quantities (mean speed,
    stick fraction, pressure swing) are taken over: the first creep cycle, else the whole window.
    From the start state every cycle starts in it at t = 0; from rest under a rising supply the
    first cycle is the first whose restart is at the set pressure (the supply's lag 0 there:
    docs/derivations.md section 25), the cycles during the rise being each different."""
    restarts, duration = simulation.restart_times, simulation.duration
    if not simulation.from_rest:
        return (0.0, restarts[0], restarts[0]) if restarts else (0.0, duration, math.nan)
    restarted: list[float] = []
    known = set(restarts)
    for phase in simulation.phases[simulation.breakaway_index + 1:]:
        if phase.start > duration or len(restarted) == 2:
            break
        if phase.kind == SLIDE and phase.speed == 0.0 and phase.system.supply_lag == 0.0 and phase.start in known:
            restarted.append(phase.start)
    if len(restarted) > 1:
        return restarted[0], restarted[1], restarted[1] - restarted[0]
    return 0.0, duration, math.nan

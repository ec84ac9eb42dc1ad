"""The shortest safe ramp down of the demand: how slowly a running rotor's load flow must fall
to its lowest stable flow for the rotor to keep turning (docs/derivations.md, section 16).

From the steady state at a load flow ``Q1`` the demand ramps linearly to ``Q2`` over a time T.
During the ramp the forcing of Eq. 10 + 12 is affine in time, so the speed is the free response of
Eq. 18 plus an affine part, in closed form; the shortest T whose response keeps the speed above 0
is located on those closed forms (the linear model's, and the exact engine's where the ramp
keeps the rotor turning without a cavity). All quantities SI; every function works on arrays of
points.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.engines.load_changes import (
    FLOOR_REASONS,
    TWO_PI,
    FloatArray,
    _Point,
    _points_of,
    _step,
    free_lowest,
    point_reasons,
)
from hydrocreep.model import dynamics
from hydrocreep.model.assessment import CreepAssessment
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from hydrocreep.model.modes import Fidelity

__all__ = ["RAMP_REASONS", "RampDownTime", "gating_ramps", "ramp_down_time", "ramp_lowest_speed", "shortest_safe_ramp"]


#: Why a point has no shortest ramp-down time (NaN): :data:`FLOOR_REASONS`, and
#: ``below-lowest-stable-flow`` (the point's flow is at or below its lowest stable flow Q_BL, Eq. 36:
#: there is nothing to ramp down to) or ``no-lowest-stable-flow`` (Eq. 36 gives no Q_BL there).
RAMP_REASONS = (*FLOOR_REASONS, "below-lowest-stable-flow", "no-lowest-stable-flow")

#: Samples per damped period of the search for the stop windows of :func:`shortest_safe_ramp`.
RAMP_SAMPLES_PER_PERIOD = 64
#: Samples each point takes at once in that search (half a damped period); a point's samples are
#: the same whatever the block, only how many are taken together.
RAMP_SCAN_BLOCK = 32
#: Most samples that search may take (a point whose lowest stable speed is a tiny fraction of
#: its speed needs very long ramps); past it the value is refused (LimitError), never guessed.
MAX_RAMP_SAMPLES = 1_000_000
#: Relative width to which the last stop window's end is located; the bracket's upper end, a
#: duration known to keep the rotor turning, is reported (as the step-down floor's is).
RAMP_RTOL = 1e-12
#: Halvings of the bracket of :func:`safe_ramp_bound` (to 2^-30 of it: a sample or less of the scan).
BOUND_HALVINGS = 30
#: Sections a bracket of that end is cut into in each round of the search.
RAMP_SECTIONS = 4
#: Relative steps past the last stop window's end (where the lowest speed only touches 0, so the
#: rotor is at the edge of a stop) at which the reported ramp time must keep the rotor turning:
#: 1e-9 is a thousand times the closed form's rounding there (the exact engine, another route
#: through the same equations, must agree that it turns) and far below the 1e-6 the value is
#: checked to; the first that turns is reported, or the scan's sample above the window.
RAMP_MARGINS = (1e-9, 1e-7, 1e-5)


def _ramp_end_state(w1: FloatArray, w2: FloatArray, wn: FloatArray, zeta: FloatArray,
                    duration: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(x(T), x'(T), g): the excursion ``omega - omega_2`` [rad/s] and its rate [rad/s^2] at the end
    of a linear ramp of omega_0 from w1 to w2 over ``duration`` T [s] from the steady state, and
    the ramp's rate g [rad/s^2] (docs/derivations.md, section 16): during it omega is
    ``omega_0(t) - 2 zeta g/omega_n + e(t)``, e the free response with ``e(0) = 2 zeta g/omega_n``,
    ``e'(0) = -g``."""
    g = (w2 - w1) / duration
    lag = 2.0 * zeta * g / wn
    e2 = 2.0 * zeta * wn * g - wn * wn * lag     # e''(0) from Eq. 18
    E_C, E_S = dynamics.free_response_basis(duration, wn, zeta)
    e = lag * E_C + (-g + zeta * wn * lag) * E_S
    de = -g * E_C + (e2 - zeta * wn * g) * E_S   # e' is the free response from (e'(0), e''(0))
    return e - lag, g + de, g


def ramp_lowest_speed(w1: ArrayLike, w2: ArrayLike, wn: ArrayLike, zeta: ArrayLike,
                      duration: ArrayLike) -> FloatArray:
    """The lowest speed [rad/s] of the linear response (Eq. 18) to a linear ramp of the demand,
    from the steady state at ``w1`` down to the steady speed ``w2`` over ``duration`` [s] (0: a
    step), over all later time (arrays). The speed falls monotonically during the ramp (its rate
    is g times a step response from rest, which never changes sign), so the lowest value is the
    free response's from the ramp's end (docs/derivations.md, section 16).

    Parameters
    ----------
    w1
        steady speed before the ramp, [rad/s]
    w2
        steady speed after it, [rad/s]
    wn
        omega_n (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]
    duration
        the ramp time, [s]

    Returns
    -------
    omega_min : FloatArray
        lowest speed, [rad/s]; of the broadcast shape
    """
    w1, w2, wn, zeta, duration = np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                                       for x in (w1, w2, wn, zeta, duration)))
    step = ~(duration > 0.0)
    x0, x1, _ = _ramp_end_state(w1, w2, wn, zeta, np.where(step, 1.0, duration))
    return w2 + free_lowest(np.where(step, w1 - w2, x0), np.where(step, 0.0, x1), wn, zeta)


def safe_ramp_bound(w1: ArrayLike, w2: ArrayLike, wn: ArrayLike, zeta: ArrayLike) -> FloatArray:
    """A ramp time [s] beyond which no ramp from w1 to w2 > 0 stops the rotor (arrays, zeta < 1).

    The residual free response after a ramp of T has at most the amplitude
    ``|g| a (1 + exp(-zeta omega_n T))``, ``a = hypot(2 zeta/omega_n, (1 - 2 zeta^2)/omega_d)`` and
    ``|g| = (w1 - w2)/T`` (docs/derivations.md, section 16), below w2 for every T beyond the root
    of ``T w2 = a (w1 - w2) (1 + exp(-zeta omega_n T))``, which lies between ``a (w1 - w2)/w2`` and
    twice that: bisected there (:data:`BOUND_HALVINGS`), its upper end returned.

    Parameters
    ----------
    w1
        steady speed before the ramp, [rad/s]
    w2
        steady speed after it, [rad/s]
    wn
        omega_n (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    T : FloatArray
        the bound on the ramp time, [s]; of the broadcast shape
    """
    w1, w2, wn, zeta = (np.asarray(x, dtype=float) for x in (w1, w2, wn, zeta))
    wd = wn * np.sqrt((1.0 - zeta) * (1.0 + zeta))
    reach = np.hypot(2.0 * zeta / wn, (1.0 - 2.0 * zeta * zeta) / wd) * (w1 - w2)
    low, high = reach / w2, 2.0 * reach / w2
    for _ in range(BOUND_HALVINGS):
        middle = 0.5 * (low + high)
        safe = middle * w2 > reach * (1.0 + np.exp(-zeta * wn * middle))
        low, high = np.where(safe, low, middle), np.where(safe, middle, high)
    return cast(FloatArray, high)


def shortest_safe_ramp(w1: ArrayLike, w2: ArrayLike, wn: ArrayLike, zeta: ArrayLike) -> FloatArray:
    """The shortest ramp time T [s] such that every linear ramp of the demand from the steady
    state at ``w1`` down to the steady speed ``w2`` (> 0) lasting T or longer keeps the rotor
    turning at linear fidelity (its lowest speed, :func:`ramp_lowest_speed`, above 0); arrays of
    points with zeta < 1, each computed on its own (the same whatever its company).

    The lowest speed is not monotone in T (the residual oscillation nearly vanishes where T is
    close to a multiple of the damped period), so this is the end of the last stop window: 0 if
    a step does not stop the rotor (a ramp is an average of delayed steps, so then no ramp
    does); otherwise the windows are located on the closed form sampled at
    :data:`RAMP_SAMPLES_PER_PERIOD` per damped period, downwards from :func:`safe_ramp_bound`
    (a sampled local minimum is also tried at its parabola's vertex), and the last window's end
    is located to :data:`RAMP_RTOL` (:func:`_window_end`) and stepped past by the least of
    :data:`RAMP_MARGINS` at which the rotor keeps turning.

    NaN where the point is outside the model's reach (:func:`_outside_ramp_model`): no value
    rather than a 0 that says a step is safe.

    Parameters
    ----------
    w1
        steady speed before the ramp, [rad/s]
    w2
        steady speed after it, [rad/s]
    wn
        omega_n (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    T : FloatArray
        the shortest safe ramp time, [s]; of the broadcast shape
    """
    from hydrocreep.errors import LimitError

    shape = np.broadcast_shapes(*(np.shape(x) for x in (w1, w2, wn, zeta)))
    w1, w2, wn, zeta = (np.broadcast_to(np.asarray(x, dtype=float), shape).ravel() for x in (w1, w2, wn, zeta))
    outside = _outside_ramp_model(w1, w2, wn, zeta)
    time = np.where(outside, np.nan, 0.0)
    (inside,) = np.nonzero(~outside)
    stop = inside[~(ramp_lowest_speed(w1[inside], w2[inside], wn[inside], zeta[inside], 0.0) > 0.0)]
    if stop.size == 0:
        return time.reshape(shape)
    bound = safe_ramp_bound(w1[stop], w2[stop], wn[stop], zeta[stop])
    h = TWO_PI / (wn[stop] * np.sqrt((1.0 - zeta[stop]) * (1.0 + zeta[stop]))) / RAMP_SAMPLES_PER_PERIOD
    count = np.ceil(bound / h)
    if not np.all(count <= MAX_RAMP_SAMPLES):
        raise LimitError(f"the shortest safe ramp needs more than {MAX_RAMP_SAMPLES:,} samples of its closed form "
                         f"(ramps up to {float(np.max(bound)):.3g} s can stop the rotor)")

    def lowest(rows: NDArray[np.intp], duration: FloatArray) -> FloatArray:
        k = stop[rows].reshape(rows.shape + (1,) * (duration.ndim - rows.ndim))
        return ramp_lowest_speed(w1[k], w2[k], wn[k], zeta[k], duration)

    low, high, known = _last_stop_window(lowest, bound, h, count.astype(np.intp))
    end = _window_end(lowest, low, high, known)
    reported = high                                  # the scan's sample above the window: it turns
    for margin in reversed(RAMP_MARGINS):            # the smallest margin that turns wins
        longer = end * (1.0 + margin)
        reported = np.where(~known & (longer < high) & (lowest(np.arange(stop.size), longer) > 0.0), longer, reported)
    time[stop] = reported
    return time.reshape(shape)


def _outside_ramp_model(w1: FloatArray, w2: FloatArray, wn: FloatArray, zeta: FloatArray) -> NDArray[np.bool_]:
    """The points :func:`shortest_safe_ramp` has no value for: an input not finite, a rotor not
    turning before (w1 <= 0) or after (w2 <= 0: every ramp to it stops the rotor), no natural
    frequency (omega_n <= 0), or no damping to settle with (zeta < 0: the response grows, and
    the lowest speed of section 16's closed form, the least of its first extrema, does not hold)."""
    finite = np.isfinite(w1) & np.isfinite(w2) & np.isfinite(wn) & np.isfinite(zeta)
    return np.asarray(~(finite & (w1 > 0.0) & (w2 > 0.0) & (wn > 0.0) & (zeta >= 0.0)))


def _last_stop_window(lowest: Any, bound: FloatArray, h: FloatArray,
                      count: NDArray[np.intp]) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """The bracket (low, high) of each point's last stop window's end, scanning the closed form
    ``lowest(rows, T)`` down from ``bound`` at the spacing ``h``, :data:`RAMP_SCAN_BLOCK` samples
    at a time; ``known`` marks the points whose ``high`` is already the answer (the sample above
    the first stopping one did not keep the rotor turning either: only ``bound`` can)."""
    n, width = bound.size, RAMP_SCAN_BLOCK
    low, high, known = np.zeros(n), np.zeros(n), np.zeros(n, dtype=bool)
    k = count - 1                                   # the next sample's index: T = k h
    right_t, right_v = bound.copy(), lowest(np.arange(n), bound)
    prev_t, prev_v = np.full(n, np.nan), np.full(n, np.nan)
    rows = np.arange(n)
    while rows.size:
        ks = k[rows, None] - np.arange(width)[None, :]
        valid = ks >= 0
        left_t = np.maximum(ks, 0) * h[rows, None]
        left_v = lowest(rows, left_t)
        r_t = np.concatenate([right_t[rows, None], left_t[:, :-1]], axis=1)
        r_v = np.concatenate([right_v[rows, None], left_v[:, :-1]], axis=1)
        p_t = np.concatenate([prev_t[rows, None], r_t[:, :-1]], axis=1)
        p_v = np.concatenate([prev_v[rows, None], r_v[:, :-1]], axis=1)
        stops = valid & (left_v <= 0.0)
        dip = valid & ~stops & (r_v < left_v) & (r_v < p_v)            # a sampled local minimum at r_t
        vertex = np.zeros(left_t.shape)
        with np.errstate(divide="ignore", invalid="ignore"):
            guess = r_t + h[rows, None] * 0.5 * (left_v - p_v) / (left_v - 2.0 * r_v + p_v)
        vertex[dip] = np.clip(guess[dip], left_t[dip], p_t[dip])
        vertex_stops = np.zeros(left_t.shape, dtype=bool)
        if dip.any():
            vertex_stops[dip] = lowest(np.broadcast_to(rows[:, None], dip.shape)[dip], vertex[dip]) <= 0.0
        event = stops | vertex_stops
        found = event.any(axis=1)
        col = np.argmax(event, axis=1)
        f, c = np.nonzero(found)[0], col[found]
        at_left = stops[f, c]
        done = rows[f]
        low[done] = np.where(at_left, left_t[f, c], vertex[f, c])
        high[done] = np.where(at_left, r_t[f, c], p_t[f, c])
        known[done] = at_left & ~(r_v[f, c] > 0.0)
        rest = ~found & valid[:, -1]
        moving = rows[rest]
        k[moving] -= width
        right_t[moving], right_v[moving] = left_t[rest, -1], left_v[rest, -1]
        prev_t[moving], prev_v[moving] = left_t[rest, -2], left_v[rest, -2]
        rows = moving
    return low, high, known


def _window_end(lowest: Any, low: FloatArray, high: FloatArray, known: NDArray[np.bool_]) -> FloatArray:
    """The end of each last stop window to :data:`RAMP_RTOL` of it, from a bracket with
    ``lowest(low) <= 0 < lowest(high)`` (``known``: ``high`` returned as given): each round
    samples :data:`RAMP_SECTIONS` - 1 interior durations and keeps the section right of the last
    one that stops the rotor, so the invariant holds and the ``high`` returned keeps it turning.
    Written here, not scipy.optimize's root finders, for two measured reasons: its bracketing
    solvers are scalar (a point's Brent search took 2.5 ms in a Python loop) and
    ``scipy.optimize.elementwise``, the array one, costs a second to import; a round advances
    every point at once, and about twenty reach 1e-12 (4^-20 = 9e-13)."""
    from hydrocreep.errors import LimitError

    low, high = low.copy(), high.copy()
    inner = np.arange(1, RAMP_SECTIONS) / RAMP_SECTIONS
    for _ in range(100):
        (rows,) = np.nonzero(~known & (high - low > RAMP_RTOL * high))
        if rows.size == 0:
            return high
        samples = low[rows, None] + (high[rows] - low[rows])[:, None] * inner
        stops = lowest(rows, samples) <= 0.0
        last = inner.size - 1 - np.argmax(stops[:, ::-1], axis=1)      # the last interior sample that stops
        some, index = stops.any(axis=1), np.arange(rows.size)
        after = np.where(last + 1 < inner.size, samples[index, np.minimum(last + 1, inner.size - 1)], high[rows])
        low[rows] = np.where(some, samples[index, last], low[rows])
        high[rows] = np.where(some, after, samples[:, 0])
    raise LimitError("the shortest safe ramp's search did not converge in 100 rounds")


def _ramp_lowest_pressure(w1: FloatArray, w2: FloatArray, wn: FloatArray, zeta: FloatArray, duration: FloatArray,
                          c_w: FloatArray, c_a: FloatArray, steady_pressure: FloatArray) -> FloatArray:
    """The lowest load pressure [Pa] of the linear response to the ramp down of
    :func:`ramp_lowest_speed` (arrays; ``duration > 0``) from the steady state at
    ``steady_pressure`` P_B1: ``P_B = P_B2 + c_w (omega - omega_2) + c_a omega'`` (Eq. 12 solved,
    ``c_w``, ``c_a`` <= 0, ``P_B2 = P_B1 - c_w (omega_1 - omega_2)``). During the ramp the speed
    falls monotonically, so P_B never goes below P_B1 (docs/derivations.md, section 16); after it
    P_B is a free response about P_B2."""
    w1, w2, wn, zeta, duration, c_w, c_a, steady_pressure = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(x, dtype=float)) for x in (w1, w2, wn, zeta, duration, c_w, c_a, steady_pressure)))
    x0, x1, _ = _ramp_end_state(w1, w2, wn, zeta, duration)
    x2 = -2.0 * zeta * wn * x1 - wn * wn * x0
    pressure_after = steady_pressure - c_w * (w1 - w2)
    return np.minimum(steady_pressure, pressure_after + free_lowest(c_w * x0 + c_a * x1, c_w * x1 + c_a * x2, wn, zeta))


@dataclass(frozen=True)
class RampDownTime:
    """Each point's ``min_ramp_down_time`` (arrays, SI; NaN where ``reason``, one of
    :data:`RAMP_REASONS`, says why): ``time`` [s], the shortest duration T such that every
    linear ramp of the demand from the point's steady state down to its lowest stable flow
    (``to_flow`` [m^3/s]: Q_BL of Eq. 36 at linear fidelity, the exact engine's creep boundary at
    nonlinear; 0 where every flow is stable) lasting T or longer keeps the rotor turning
    (:func:`shortest_safe_ramp`; 0 where a step does not stop it); ``lowest_load_pressure`` [Pa]
    of the ramp of that duration, the test of the closed form's validity for a cavitating load
    (the step's where the time is 0). Where that holds, the running rotor meets neither of the
    exact engine's events (a stop, a cavity), so the value is the engine's as well
    (docs/derivations.md section 16); ``fidelity`` says which lowest stable flow it ramps to."""

    time: FloatArray
    to_flow: FloatArray
    lowest_load_pressure: FloatArray
    reason: NDArray[np.object_]
    fidelity: Fidelity = Fidelity.LINEAR

    def __getitem__(self, index: Any) -> RampDownTime:
        return _points_of(self, index)


def gating_ramps(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                 conditions: OperatingConditions, cavitation: NDArray[np.object_], constant_flow: NDArray[np.bool_],
                 on_engine: bool) -> RampDownTime:
    """Every point's :func:`ramp_down_time` at the gating fidelity: down to the exact engine's
    lowest stable flow where ``on_engine`` (at the constant-flow points the closed form starts,
    :func:`hydrocreep.engines.creep_boundary.with_engine_boundary`), else to Q_BL (Eq. 36).

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at the points
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        each point's cavitation model of the load
    constant_flow
        whether each point's load is a flow demand (False: a throttle)
    on_engine
        whether the exact engine decides (nonlinear fidelity)

    Returns
    -------
    ramps : RampDownTime
        each point's shortest safe ramp-down [s]
    """
    if not on_engine:
        return ramp_down_time(assessment, transformer, fluid, conditions, cavitation, constant_flow)
    from hydrocreep.engines.creep_boundary import with_engine_boundary
    from hydrocreep.engines.fidelity import STARTING

    starting = np.array([verdict in STARTING for verdict in np.ravel(assessment.verdicts())], dtype=bool)
    rows = np.nonzero(starting & np.asarray(constant_flow, dtype=bool))[0]
    target = with_engine_boundary(assessment, transformer, fluid, conditions, list(cavitation), rows)
    return ramp_down_time(target, transformer, fluid, conditions, cavitation, constant_flow, Fidelity.NONLINEAR)


def ramp_down_time(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                   conditions: OperatingConditions, cavitation: ArrayLike = "cavity",
                   constant_flow: ArrayLike = True, fidelity: Fidelity = Fidelity.LINEAR) -> RampDownTime:
    """:class:`RampDownTime` of every point, for the load's cavitation model per point and
    ``constant_flow`` False for a throttle load (as :func:`step_down_floor`), down to the lowest
    stable flow ``assessment`` holds: the closed form's (``fidelity`` linear), or the exact
    engine's (nonlinear: :func:`hydrocreep.engines.creep_boundary.with_engine_boundary`).

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at the points
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        the load's cavitation model, one or one a point
    constant_flow
        whether the load is a flow demand (False: a throttle), one or one a point
    fidelity
        Fidelity, whose lowest stable flow the ramp goes down to

    Returns
    -------
    ramps : RampDownTime
        each point's shortest safe ramp-down [s]
    """
    p = _Point.of(assessment, transformer, fluid, conditions)
    shape = p.a.shape
    lowest_stable = np.broadcast_to(np.asarray(assessment.lowest_stable_flow, dtype=float), shape)
    to_flow = np.maximum(lowest_stable, 0.0)
    final_speed = p.steady_speed + p.speed_per_flow * (to_flow - p.load_flow)
    time = np.full(shape, np.nan)
    lowest_pressure = np.full(shape, np.nan)
    reason = np.full(shape, "", dtype=object)
    held = np.broadcast_to(np.asarray(cavitation, dtype=object), shape) != "ignore"
    reason[~(np.isfinite(lowest_stable) & (final_speed > 0.0))] = "no-lowest-stable-flow"
    reason[np.isfinite(lowest_stable) & ~(p.load_flow > to_flow)] = "below-lowest-stable-flow"
    point_reasons(p, constant_flow, reason)
    step = _step(p, to_flow)
    valid = (reason == "").ravel()
    time.flat[np.nonzero(valid & (p.damping_ratio >= 1.0).ravel())[0]] = 0.0   # no undershoot: a step keeps it turning
    lowest_pressure.flat[np.nonzero(valid)[0]] = step.lowest_load_pressure.ravel()[valid]
    (under,) = np.nonzero(valid & (p.damping_ratio < 1.0).ravel())
    w1, w2, wn, zeta = (np.ravel(x)[under] for x in (p.steady_speed, final_speed, p.natural_frequency, p.damping_ratio))
    shortest = shortest_safe_ramp(w1, w2, wn, zeta)
    time.flat[under] = shortest
    ramps = shortest > 0.0
    if ramps.any():
        c_w, c_a, P_B1 = (np.ravel(x)[under][ramps] for x in (p.pressure_per_speed, p.pressure_per_rate,
                                                               p.steady_load_pressure))
        lowest_pressure.flat[under[ramps]] = _ramp_lowest_pressure(w1[ramps], w2[ramps], wn[ramps], zeta[ramps],
                                                                   shortest[ramps], c_w, c_a, P_B1)
    reason[held & (reason == "") & ~(lowest_pressure >= p.floor)] = "cavitates"
    time[reason != ""] = np.nan
    return RampDownTime(time, to_flow, lowest_pressure, reason, fidelity)


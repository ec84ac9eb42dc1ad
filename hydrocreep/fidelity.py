"""Verdicts of higher fidelity than the paper's closed form, for ``judge --fidelity``.

``nonlinear``: each point through the exact stick-slip engine (:mod:`hydrocreep.stick_slip`)
with the cavitation clamp, from the start state for three natural periods: long enough for the
first trough (about half a damped period after the first peak) and, when the rotor sticks, for
the restart that follows, which the engine computes in closed form whenever it comes. The
rotor creeps when it stops; it is stable when it runs through the horizon without a stop.

``piston``: the same with the N pistons resolved (:mod:`hydrocreep.hybrid`). With discrete
pistons the start-up depends on the rotor angle at breakaway, through the displacement ripple,
and the pattern repeats every pitch 2 pi/N. The verdict is that of the worst angle: the one
whose first trough is deepest (relative to the steady speed), found on a grid of
:data:`ANGLE_GRID` angles a pitch and refined by golden section between the neighbours of the
deepest; a grid twice as dense never finds a deeper trough (tested).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hydrocreep.design import Fluid, OperatingConditions, Transformer, point_of, rows_of
from hydrocreep.errors import InputError

__all__ = ["FIDELITIES", "HORIZON_PERIODS", "ANGLE_GRID", "nonlinear_verdicts", "piston_start", "worst_angle",
           "piston_verdicts", "throttle_verdict", "fidelity_verdicts", "CLUSTER_BLOCK"]

#: The fidelities ``judge`` offers.
FIDELITIES = ("linear", "nonlinear", "piston")
#: Start angles a pitch in the first pass of the worst-angle search.
ANGLE_GRID = 8
_GOLDEN_STEPS = 12
#: How long the nonlinear check simulates, in natural periods 2 pi/omega_n.
HORIZON_PERIODS = 3.0


def _horizon(natural_frequency: float) -> float:
    """The simulated time [s] of a check: :data:`HORIZON_PERIODS` natural periods."""
    return HORIZON_PERIODS * 2.0 * math.pi / natural_frequency


def _pitch(transformer: Transformer) -> float:
    """The piston pitch 2 pi/N [rad], the period of the start-up in the breakaway angle."""
    return 2.0 * math.pi / int(transformer.piston_count)  # type: ignore[arg-type]


def nonlinear_verdicts(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, linear: list[str],
) -> list[str]:
    """The verdict of each point (fields arrays of one length, or scalars) by the exact engine;
    points whose closed-form verdict is ``no-breakaway``, ``invalid-friction`` or ``unstable``
    keep it (there is no start-up to simulate)."""
    from hydrocreep.stick_slip import STICK, SlideSystem, simulate_stick_slip

    count = len(linear)
    out = []
    for index in range(count):
        if linear[index] not in ("stable", "creeps"):
            out.append(linear[index])
            continue

        system = SlideSystem.from_design(point_of(transformer, index), point_of(fluid, index),  # type: ignore[arg-type]
                                         point_of(conditions, index))
        wn = system.natural_frequency
        if not (wn > 0 and math.isfinite(wn)):
            out.append(linear[index])
            continue
        horizon = _horizon(wn)
        simulation = simulate_stick_slip(system, horizon, "clamp")
        stopped = any(phase.kind == STICK and phase.start <= horizon for phase in simulation.phases)
        out.append("creeps" if stopped else "stable")
    return out


def throttle_verdict(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, coefficient: float,
                     pistons: bool = False) -> str:
    """The verdict of one point with a throttle load Q_B = K sqrt(P_B) (scalar inputs, the
    point's operating flow as its load flow) by the numerical engine for three natural periods:
    averaged, or with ``pistons`` over the grid of breakaway angles (creeps if any creeps)."""
    from hydrocreep.hybrid import Load, piston_layout, simulate_numerically
    from hydrocreep.stick_slip import SlideSystem

    system = SlideSystem.from_design(transformer, fluid, conditions)
    if not system.breaks_away:
        return "no-breakaway"
    horizon = _horizon(system.natural_frequency)
    load = Load("throttle", coefficient)
    if not pistons:
        return "creeps" if simulate_numerically(system, horizon, load=load).stop_times else "stable"
    pitch = _pitch(transformer)
    layout = piston_layout(transformer, float(conditions.swash_angle))
    for k in range(ANGLE_GRID):
        try:
            if simulate_numerically(system, horizon, layout=layout, load=load, start_angle=pitch * k / ANGLE_GRID).stop_times:
                return "creeps"
        except InputError:
            continue
    return "stable"


def piston_start(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                 start_angle: float) -> tuple[bool, float]:
    """(whether the rotor stops, first-trough speed over the steady speed) of the discrete-piston
    start-up from ``start_angle`` [rad], for three natural periods (scalar inputs); ``(False,
    inf)`` at an angle where the rotor cannot break away (no start-up to judge there)."""
    from hydrocreep.hybrid import piston_layout, simulate_numerically
    from hydrocreep.stick_slip import SlideSystem

    system = SlideSystem.from_design(transformer, fluid, conditions)
    horizon = _horizon(system.natural_frequency)
    try:
        result = simulate_numerically(system, horizon, layout=piston_layout(transformer, float(conditions.swash_angle)),
                                      cavitation="clamp", start_angle=start_angle)
    except InputError:
        return False, math.inf
    order = np.argsort(result.time, kind="stable")
    time, speed = result.time[order], result.speed[order]
    peak = int(np.argmax(speed[time <= horizon / 2])) if np.any(time <= horizon / 2) else 0
    trough = float(np.min(speed[peak:])) / system.steady_speed
    return bool(result.stop_times), trough


def worst_angle(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                grid: int = ANGLE_GRID) -> tuple[float, bool, float]:
    """(angle [rad], stops, trough ratio) of the breakaway angle with the deepest first trough."""
    pitch = _pitch(transformer)
    angles = [pitch * k / grid for k in range(grid)]
    results = [piston_start(transformer, fluid, conditions, angle) for angle in angles]
    troughs = [trough if not stops else -math.inf for stops, trough in results]
    k = int(np.argmin(troughs))
    if any(stops for stops, _ in results):
        return angles[k], True, results[k][1]
    a, b = angles[k] - pitch / grid, angles[k] + pitch / grid
    # Golden section written out rather than scipy.optimize.minimize_scalar: every evaluation is
    # a whole simulation, and the first angle at which the rotor stops decides the verdict, so the
    # search returns there; scipy's minimisers run to their tolerance.
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = piston_start(transformer, fluid, conditions, c), piston_start(transformer, fluid, conditions, d)
    best = (results[k][1], angles[k], False)
    for _ in range(_GOLDEN_STEPS):
        for (stops, trough), angle in ((fc, c), (fd, d)):
            if stops:
                return angle % pitch, True, trough
            if trough < best[0]:
                best = (trough, angle % pitch, False)
        if fc[1] < fd[1]:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = piston_start(transformer, fluid, conditions, c)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = piston_start(transformer, fluid, conditions, d)
    return best[1], best[2], best[0]


def piston_verdicts(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                    linear: list[str]) -> tuple[list[str], list[float]]:
    """The discrete-piston verdict of each point at its worst breakaway angle, and that angle."""
    verdicts, angles = [], []
    for index, verdict in enumerate(linear):
        if verdict not in ("stable", "creeps"):
            verdicts.append(verdict)
            angles.append(math.nan)
            continue
        angle, stops, _ = worst_angle(point_of(transformer, index), point_of(fluid, index), point_of(conditions, index))  # type: ignore[arg-type]
        verdicts.append("creeps" if stops else "stable")
        angles.append(angle)
    return verdicts, angles


#: Points a work unit of :func:`fidelity_verdicts` holds on a cluster.
CLUSTER_BLOCK = 16


def _block_verdicts(fidelity: str, transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                    linear: list[str]) -> tuple[list[str], list[float]]:
    if fidelity == "nonlinear":
        return nonlinear_verdicts(transformer, fluid, conditions, linear), [math.nan] * len(linear)
    return piston_verdicts(transformer, fluid, conditions, linear)


def fidelity_verdicts(fidelity: str, transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                      linear: list[str], map_chunks: Any = None) -> tuple[list[str], list[float]]:
    """:func:`nonlinear_verdicts` or :func:`piston_verdicts` (with the worst angles; NaN for
    ``nonlinear``) of points whose fields are arrays of one length; with ``map_chunks`` (see
    :mod:`hydrocreep.cluster`) in blocks of :data:`CLUSTER_BLOCK` points on a cluster, the
    verdicts in the points' order, the same as here (each point is judged on its own)."""
    if map_chunks is None:
        return _block_verdicts(fidelity, transformer, fluid, conditions, linear)
    blocks = [np.arange(start, min(start + CLUSTER_BLOCK, len(linear))) for start in range(0, len(linear), CLUSTER_BLOCK)]
    arguments = [(fidelity, rows_of(transformer, rows), rows_of(fluid, rows), rows_of(conditions, rows),
                  [linear[k] for k in rows]) for rows in blocks]
    verdicts: list[str] = []
    angles: list[float] = []
    for found, found_angles in map_chunks(_block_verdicts, arguments):
        verdicts.extend(found)
        angles.extend(found_angles)
    return verdicts, angles

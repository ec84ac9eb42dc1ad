"""Startability: the rotor angles at which the pistons facing port A cannot break the rotor
away (docs/derivations.md, section 18), a static torque balance, no simulation.

At rest at the rotor angle phi the driving torque of Eq. 11 with the discrete pistons'
displacements (:func:`hydrocreep.model.pistons.piston_displacements`) is
``T(phi) = P_A D_A(phi) - P_B D_B(phi)``; the rotor breaks away where it reaches the static
friction T_s (Eq. 14). Between two angles at which a piston crosses a port edge the pistons facing
each port are fixed, so ``T = c sin(phi) + d cos(phi) = R cos(phi - psi)``, and ``T = T_s`` has the
closed-form roots ``psi +- arccos(T_s/R)``: the ends of the angle intervals are those roots and
the port edges, never samples of a grid. The pattern repeats every piston pitch 2 pi/N.

Two load pressures are judged: 0, the most a stuck rotor can get (the load pressure of a
stuck rotor falls, and the load's cavitation holds it at 0): an angle that cannot break away
there never restarts (rule ``cannot-start``); and the point's breakaway pressure P_B0 of Eq. 14,
where the averaged model starts it.

Every function takes arrays of points (the fields of a :class:`~hydrocreep.model.design.Transformer`
and of the conditions) and works on all of them at once.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.model import back_pressure, dynamics
from hydrocreep.model.assessment import STARTING, VERDICTS
from hydrocreep.model.pistons import PistonLayouts, piston_displacements, piston_layouts

if TYPE_CHECKING:
    from hydrocreep.model.assessment import CreepAssessment
    from hydrocreep.model.design import OperatingConditions, Transformer

__all__ = ["AT_REST_FIELDS", "Startability", "at_rest_fraction", "at_rest_startability", "averaged_breakaway_margins",
           "cannot_start_at_rest", "point_startability", "startability"]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi
#: The solver fields the start-up at rest reads (:func:`at_rest_fraction`), as (input, field):
#: the pistons' geometry and the static friction, the point's swash angle and its supply and tank
#: pressures (the port displacements of Eq. 1 follow from them). A change of any other field (the
#: rotor inertia, the oil, the losses, the load flow) leaves the start-up at rest as it is.
AT_REST_FIELDS = frozenset(
    [("transformer", name) for name in ("piston_count", "piston_diameter", "pitch_radius", "swash_inclination",
                                        "wrap_angle_A", "wrap_angle_B", "wrap_angle_T", "static_friction_torque")]
    + [("point", name) for name in ("swash_angle", "supply_pressure", "tank_pressure")])
#: Segments (between port-edge crossings) shorter than this share of the pitch are edges that
#: fall together (equal ports), not segments: their pistons are decided at the edge itself.
_SLIVER = 1e-9


@dataclass(frozen=True)
class Startability:
    """The angles at which the rotor cannot break away, for each point, SI.

    ``fraction`` [-] of the rotor angles; ``worst_angle`` [rad, within the first pitch] where the
    driving torque ``P_A D_A - P_B D_B`` is least, ``worst_torque`` [N*m] that least torque (a
    one-sided limit where it falls at a port edge), ``mean_torque`` [N*m] its mean over a
    revolution, ``(|V_A| P_A - |V_B| P_B)/2pi``; ``load_pressure`` [Pa] the P_B and
    ``static_friction_torque`` [N*m] the T_s it holds for. NaN
    where it is not judged. :meth:`angles` gives a point's intervals.
    """

    fraction: FloatArray
    worst_angle: FloatArray
    worst_torque: FloatArray
    mean_torque: FloatArray
    load_pressure: FloatArray
    static_friction_torque: FloatArray
    #: flat intervals within the first pitch [rad]: the point's row, start and end
    rows: NDArray[np.int64]
    starts: FloatArray
    ends: FloatArray
    pitch: FloatArray

    def part(self, start: int, stop: int) -> Startability:
        """The points ``start`` to ``stop - 1``, numbered from 0.

        Parameters
        ----------
        start, stop
            the first point and the one after the last, numbered from 0

        Returns
        -------
        startability : Startability
            of those points
        """
        mine = (self.rows >= start) & (self.rows < stop)
        return Startability(self.fraction[start:stop], self.worst_angle[start:stop], self.worst_torque[start:stop],
                            self.mean_torque[start:stop], self.load_pressure[start:stop],
                            self.static_friction_torque[start:stop], self.rows[mine] - start,
                            self.starts[mine], self.ends[mine], self.pitch[start:stop])

    def angles(self, index: int) -> list[tuple[float, float]]:
        """The rotor angles [rad] of point ``index`` at which the rotor cannot break away, as
        intervals ``(from, to)`` over one revolution ``[0, 2 pi]``, each pitch's repeated; an
        interval across the pitch's end joins the next pitch's first, and one across angle 0 is
        given as two (one from 0, one to 2 pi).

        Parameters
        ----------
        index
            the point, numbered from 0

        Returns
        -------
        intervals : list[tuple[float, float]]
            list of ``(from, to)`` rotor angles, [rad]
        """
        first, last = np.searchsorted(self.rows, [index, index + 1])   # the rows are in order
        starts, ends, pitch = self.starts[first:last], self.ends[first:last], float(self.pitch[index])
        if not math.isfinite(pitch) or not starts.size:
            return []
        turns = np.arange(round(TWO_PI / pitch))[:, None] * pitch
        lows, highs = (starts[None, :] + turns).ravel(), (ends[None, :] + turns).ravel()
        # an interval not joined to the one before (one pitch's end and the next one's start are
        # the same angle, up to the rounding of the turns)
        opens = np.concatenate([[True], lows[1:] > highs[:-1] + _SLIVER * pitch])
        firsts = np.flatnonzero(opens)
        merged_highs = np.minimum(np.maximum.reduceat(highs, firsts), TWO_PI)
        return list(zip(lows[firsts].tolist(), merged_highs.tolist()))


def _segments(layout: PistonLayouts, pitch: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The ends ``(low, high)`` of the segments of one pitch between port-edge crossings,
    ``(points, 5)`` each (some of zero length): the four port edges taken into the pitch, and 0."""
    centre_B = math.pi - layout.wrap_angle_T / 2
    edges = np.stack([-layout.wrap_angle_A / 2, layout.wrap_angle_A / 2, centre_B - layout.wrap_angle_B / 2,
                      centre_B + layout.wrap_angle_B / 2], axis=-1)
    cuts = np.sort(np.concatenate([np.zeros_like(pitch)[:, None], np.mod(edges, pitch[:, None])], axis=1), axis=1)
    bounds = np.concatenate([cuts, pitch[:, None]], axis=1)
    return bounds[:, :-1], bounds[:, 1:]


def _torque_waves(layout: PistonLayouts, middle: FloatArray, supply_pressure: FloatArray,
                  load_pressure: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Amplitude R [N*m] and phase psi [rad] of ``P_A D_A - P_B D_B = R cos(phi - psi)`` on each
    segment (``middle``: ``(points, segments)``), with the pistons facing the ports at its middle."""
    quarter = np.stack([np.zeros_like(middle), np.full_like(middle, math.pi / 2)], axis=-1)
    D_A, D_B = piston_displacements(layout.expanded(2), quarter, middle[..., None])
    torque = supply_pressure[:, None, None] * D_A - load_pressure[:, None, None] * D_B
    cosine, sine = torque[..., 0], torque[..., 1]
    return np.hypot(sine, cosine), np.arctan2(sine, cosine)


def _filled(values: NDArray[np.bool_], valid: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """``values`` with each invalid entry replaced by the valid one before it on its row (the
    first valid one for those before any)."""
    positions = np.where(valid, np.arange(values.shape[1]), -1)
    positions = np.maximum.accumulate(positions, axis=1)
    positions = np.where(positions < 0, np.argmax(valid, axis=1)[:, None], positions)
    return np.take_along_axis(values, positions, axis=1)


def startability(transformer: object, swash_angle: ArrayLike, supply_pressure: ArrayLike,
                 load_pressure: ArrayLike, static_friction_torque: ArrayLike, displacement_A: ArrayLike,
                 displacement_B: ArrayLike) -> Startability:
    """Where the pistons facing port A cannot break the rotor away against ``static_friction_torque``
    T_s [N*m], at rest with ``load_pressure`` P_B [Pa] (arrays of the points, or scalars; a point
    with a non-finite value or no piston is not judged: NaN). ``displacement_A``, ``displacement_B``
    are Eq. 1's V_A, V_B [m^3/rev], for the mean torque.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    swash_angle
        delta, [rad]
    supply_pressure
        P_A, [Pa]
    load_pressure
        P_B at rest, [Pa]
    static_friction_torque
        T_s, [N*m]
    displacement_A, displacement_B
        V_A, V_B (Eq. 1), [m^3/rev]

    Returns
    -------
    startability : Startability
        the angles at which each point cannot break away, SI
    """
    P_A = np.atleast_1d(np.asarray(supply_pressure, dtype=float))
    if not P_A.size:
        empty = np.zeros(0)
        return Startability(empty, empty, empty, empty, empty, empty, np.zeros(0, dtype=np.int64), empty, empty, empty)
    P_B = np.broadcast_to(np.asarray(load_pressure, dtype=float), P_A.shape)
    T_s = np.broadcast_to(np.asarray(static_friction_torque, dtype=float), P_A.shape)
    raw = piston_layouts(transformer, np.broadcast_to(np.asarray(swash_angle, dtype=float), P_A.shape))
    fields = (raw.pistons, raw.piston_area, raw.stroke_radius, raw.wrap_angle_A, raw.wrap_angle_B, raw.wrap_angle_T,
              raw.swash_angle, P_A, P_B, T_s)
    judged = np.all(np.isfinite(np.stack(fields)), axis=0) & (np.nan_to_num(raw.pistons) >= 1)
    layout = _sane(raw, judged)
    P_A, P_B, T_s = (np.where(judged, value, 0.0) for value in (P_A, P_B, T_s))
    pitch = TWO_PI / layout.pistons
    low, high = _segments(layout, pitch)
    real = (high - low) > _SLIVER * pitch[:, None]
    amplitude, phase = _torque_waves(layout, 0.5 * (low + high), P_A, P_B)
    breaks = _breakpoints(low, high, real, amplitude, phase, T_s[:, None])
    # which pieces between breakpoints cannot break away: the torque at their middle (the pistons' sum itself)
    D_A, D_B = piston_displacements(layout.expanded(1), 0.5 * (breaks[:, 1:] + breaks[:, :-1]))
    lengths = np.diff(breaks, axis=1)
    present = lengths > _SLIVER * pitch[:, None]
    blocked = _filled(P_A[:, None] * D_A - P_B[:, None] * D_B < T_s[:, None], present)
    fraction = np.sum(np.where(present & blocked, lengths, 0.0), axis=1) / pitch
    worst_angle, worst_torque = _least_torque(low, high, real, amplitude, phase, pitch)
    mean = dynamics.driving_torque(np.abs(np.asarray(displacement_A, dtype=float)),
                                   np.abs(np.asarray(displacement_B, dtype=float)), P_A, P_B)
    rows, starts, ends = _intervals(breaks, blocked)
    keep = judged[rows]

    def only_judged(values: FloatArray) -> FloatArray:
        return np.where(judged, values, np.nan)

    return Startability(only_judged(fraction), only_judged(worst_angle), only_judged(worst_torque), only_judged(mean),
                        only_judged(P_B), only_judged(T_s), rows[keep], starts[keep], ends[keep], only_judged(pitch))


def point_startability(assessment: CreepAssessment, transformer: Transformer,
                       conditions: OperatingConditions) -> tuple[Startability, Startability]:
    """Every point's startability (:func:`startability`) at the cavitation floor (zero load
    pressure without a back pressure), which rule ``cannot-start`` judges, and at its breakaway
    pressure P_B0 of Eq. 14 (not judged where P_B0 is not above the floor: the averaged model does
    not start it); pressures relative to the tank.

    Parameters
    ----------
    assessment
        CreepAssessment, the points' closed-form assessment (Eq. 1, 14; SI)
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    conditions
        OperatingConditions, the points (SI)

    Returns
    -------
    found : tuple[Startability, Startability]
        at the cavitation floor, and at the breakaway pressure P_B0
    """
    P_B0 = np.asarray(assessment.breakaway_pressure_B, dtype=float)
    floor = back_pressure.cavitation_floor(conditions)
    return (at_rest_startability(assessment, transformer, conditions),
            _at_load_pressure(assessment, transformer, conditions, np.where(floor < P_B0, P_B0, np.nan)))


def at_rest_startability(assessment: CreepAssessment, transformer: Transformer,
                         conditions: OperatingConditions) -> Startability:
    """The first of :func:`point_startability` alone: every point's startability at the
    cavitation floor, rule ``cannot-start``'s.

    Parameters
    ----------
    assessment
        CreepAssessment, the points' closed-form assessment (Eq. 1, 14; SI)
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    conditions
        OperatingConditions, the points (SI)

    Returns
    -------
    found : Startability
        at the cavitation floor
    """
    return _at_load_pressure(assessment, transformer, conditions, back_pressure.cavitation_floor(conditions))


def _at_load_pressure(assessment: CreepAssessment, transformer: Transformer, conditions: OperatingConditions,
                      load_pressure: ArrayLike) -> Startability:
    """:func:`startability` of the points at rest with ``load_pressure`` [Pa, relative to the tank]."""
    shape = np.shape(assessment.breakaway_pressure_B)
    supply = np.broadcast_to(back_pressure.gauge_supply(conditions), shape)
    return startability(transformer, conditions.swash_angle, supply, np.broadcast_to(load_pressure, shape),
                        transformer.static_friction_torque, assessment.displacement_A, assessment.displacement_B)


def at_rest_fraction(assessment: CreepAssessment, transformer: Transformer,
                     conditions: OperatingConditions) -> FloatArray:
    """Each point's ``fraction`` of the rotor angles at which it cannot break away at the
    cavitation floor (the first of :func:`point_startability`, rule ``cannot-start``), of the
    assessment's shape (points given as arrays of that shape, or scalars).

    Computed once for each distinct set of the values it reads, elementwise and so the same bit
    for bit: it costs about 30 us a point (measured on a 200,000-point sweep), and most sweeps (a
    load flow, a temperature, an inertia) do not change what it reads.

    Parameters
    ----------
    assessment
        CreepAssessment, the points' closed-form assessment (Eq. 1; SI)
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    conditions
        OperatingConditions, the points (SI)

    Returns
    -------
    fraction : FloatArray
        [-], of the assessment's shape; NaN where not judged
    """
    columns, T_s = _at_rest_columns(assessment, transformer, conditions)
    distinct, inverse = _distinct_rows(np.column_stack([columns, T_s]))
    found = _at_rest(transformer, distinct[:, :-1], distinct[:, -1])
    return found.fraction[inverse].reshape(np.shape(assessment.verdict_code))


#: Where a point's T_s lies within this share of its pistons' least torque at rest,
#: :func:`cannot_start_at_rest` takes the rule's own measure of the blocked angles
#: (:func:`at_rest_fraction`) instead of comparing the two: a blocked interval shorter than a
#: sliver of the pitch is no interval there.
_NEAR_LEAST_TORQUE = 1e-6


def cannot_start_at_rest(assessment: CreepAssessment, transformer: Transformer,
                         conditions: OperatingConditions) -> NDArray[np.bool_]:
    """Whether each point cannot start at some rotor angle at the cavitation floor (rule
    ``cannot-start``: :func:`at_rest_fraction` above 0; False where not judged), for many points
    that differ in T_s and in what the start-up at rest does not read (a study's draws).

    The pistons' torque at rest does not depend on T_s (Eq. 11 with the pistons' displacements), so
    its least value over the angles is found once for each distinct set of the other values the
    start-up reads, and a point cannot start exactly where its T_s is above it: the torque is
    continuous between port edges, so it stays below T_s on an interval beside its least value.
    Within a relative :data:`_NEAR_LEAST_TORQUE` of it the rule's own measure decides.

    Parameters
    ----------
    assessment
        CreepAssessment, the points' closed-form assessment (Eq. 1; SI)
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    conditions
        OperatingConditions, the points (SI)

    Returns
    -------
    blocked : NDArray[np.bool_]
        whether each point cannot start at some angle, of the assessment's shape
    """
    columns, T_s = _at_rest_columns(assessment, transformer, conditions)
    distinct, inverse = _distinct_rows(columns)
    least = _at_rest(transformer, distinct, np.zeros(distinct.shape[0])).worst_torque[inverse]
    with np.errstate(invalid="ignore"):
        blocked = T_s > least
        near = np.flatnonzero(np.abs(T_s - least) <= _NEAR_LEAST_TORQUE * np.abs(T_s))
    if near.size:   # as at_rest_fraction measures them: the same values, the same arithmetic
        blocked[near] = _at_rest(transformer, distinct[inverse[near]], T_s[near]).fraction > 0.0
    return blocked.reshape(np.shape(assessment.verdict_code))


#: The machine's fields the start-up at rest reads but T_s (:data:`AT_REST_FIELDS`), as
#: :func:`_at_rest_columns` lists them.
_MACHINE_FIELDS = tuple(name for target, name in sorted(AT_REST_FIELDS)
                        if target == "transformer" and name != "static_friction_torque")


def _at_rest_columns(assessment: CreepAssessment, transformer: Transformer,
                     conditions: OperatingConditions) -> tuple[FloatArray, FloatArray]:
    """What the start-up at rest reads, a row a point: :data:`_MACHINE_FIELDS`, the swash angle,
    the gauge supply, the cavitation floor, V_A and V_B (Eq. 1); and each point's T_s [N*m]."""
    shape = np.shape(assessment.verdict_code)
    read = [getattr(transformer, name) for name in _MACHINE_FIELDS] + [
        conditions.swash_angle, back_pressure.gauge_supply(conditions), back_pressure.cavitation_floor(conditions),
        assessment.displacement_A, assessment.displacement_B]
    columns = np.stack([np.ravel(np.broadcast_to(np.asarray(value, dtype=float), shape)) for value in read], axis=1)
    return columns, np.ravel(np.broadcast_to(np.asarray(transformer.static_friction_torque, dtype=float), shape))


def _distinct_rows(columns: FloatArray) -> tuple[FloatArray, NDArray[np.intp]]:
    """The distinct rows of ``columns`` (points, values) and each point's row among them. Only
    the columns that vary are compared: sorting whole rows (``numpy.unique`` along an axis) took
    2.4 s of a 400,000-point load-flow sweep's 3.1 s, whose start-up at rest is one row."""
    if not columns.shape[0]:
        return columns, np.zeros(0, dtype=np.intp)
    varying = np.flatnonzero(~(columns == columns[:1]).all(axis=0))
    if not varying.size:   # a sweep of a field the start-up does not read, a study's usual draws
        return columns[:1], np.zeros(columns.shape[0], dtype=np.intp)
    _, first, inverse = np.unique(columns[:, varying], axis=0, return_index=True, return_inverse=True)
    return columns[first], np.ravel(inverse).astype(np.intp)


def _at_rest(transformer: Transformer, columns: FloatArray, T_s: FloatArray) -> Startability:
    """:func:`startability` at the cavitation floor of the points whose values the start-up reads
    are ``columns`` (as :func:`_at_rest_columns` lists them), against ``T_s`` [N*m]."""
    machine = dataclasses.replace(transformer, **dict(zip(_MACHINE_FIELDS, columns.T)), static_friction_torque=T_s)
    swash, supply, floor, V_A, V_B = columns.T[len(_MACHINE_FIELDS):]
    return startability(machine, swash, supply, floor, T_s, V_A, V_B)


def averaged_breakaway_margins(assessment: CreepAssessment, transformer: Transformer,
                               conditions: OperatingConditions) -> FloatArray:
    """Each point's breakaway margin with the averaged displacements (Eq. 12 at rest,
    :func:`hydrocreep.model.dynamics.breakaway_limit`): the factor on the start-up impulse
    T_s - T_c at which the rotor could no longer break away; NaN where there is no start-up.

    Parameters
    ----------
    assessment
        CreepAssessment, the points' closed-form assessment (Eq. 1, 14; SI)
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    conditions
        OperatingConditions, the points (SI)

    Returns
    -------
    margins : FloatArray
        [-], one a point; NaN without a start-up
    """
    starting = np.isin(assessment.verdict_code, [VERDICTS.index(verdict) for verdict in STARTING])
    impulse = np.asarray(transformer.static_friction_torque, dtype=float) - np.asarray(assessment.coulomb_torque)
    with np.errstate(invalid="ignore", divide="ignore"):
        found = dynamics.breakaway_limit(np.abs(assessment.displacement_A), back_pressure.gauge_supply(conditions),
                                         transformer.mechanical_loss, impulse, np.abs(assessment.displacement_B),
                                         back_pressure.cavitation_floor(conditions))
    return np.where(starting, found, np.nan)


def _sane(layout: PistonLayouts, judged: NDArray[np.bool_]) -> PistonLayouts:
    """The layouts with a point that is not judged replaced by one piston of no stroke (so that
    no NaN or zero count reaches the sums; its numbers are discarded)."""
    return PistonLayouts(np.where(judged, np.nan_to_num(layout.pistons), 1.0).astype(np.int64),
                         np.where(judged, layout.piston_area, 0.0), np.where(judged, layout.stroke_radius, 0.0),
                         np.where(judged, layout.wrap_angle_A, 1.0), np.where(judged, layout.wrap_angle_B, 1.0),
                         np.where(judged, layout.wrap_angle_T, 1.0), np.where(judged, layout.swash_angle, 0.0))


def _breakpoints(low: FloatArray, high: FloatArray, real: NDArray[np.bool_], amplitude: FloatArray,
                 phase: FloatArray, threshold: FloatArray) -> FloatArray:
    """The sorted angles of one pitch where the breakaway can change, ``(points, 16)``: the
    segments' ends and, inside each segment, the roots ``psi +- arccos(T_s/R)`` of ``R cos(phi - psi)
    = T_s`` (a missing root is the pitch's end again)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        width = np.arccos(threshold / amplitude)
    roots = []
    for sign in (-1.0, 1.0):
        root = low + np.mod(phase + sign * width - low, TWO_PI)
        inside = real & np.isfinite(root) & (root > low) & (root < high)
        roots.append(np.where(inside, root, high[:, -1:]))
    return np.sort(np.concatenate([low, high[:, -1:], *roots], axis=1), axis=1)


#: A torque within this fraction of its wave's amplitude is 0 [-]: the cosine at a zero of the
#: wave, evaluated at an angle rounded to a few 1e-16 rad, is off by about that much times the
#: amplitude (the prototype at 20 deg gave 4.6e-15 N*m, and a start pressure of 6.6e22 Pa).
_ZERO_TORQUE = 1e-12


def _least_torque(low: FloatArray, high: FloatArray, real: NDArray[np.bool_], amplitude: FloatArray,
                  phase: FloatArray, pitch: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The angle [rad, in the first pitch] and value [N*m] of the least driving torque: at a
    segment's ends (the one-sided limits at a port edge) or at its wave's trough ``psi + pi``.
    A value within :data:`_ZERO_TORQUE` of the wave's amplitude is the zero it rounds (a port
    edge where the wave crosses zero: the cosine of an angle that carries its rounding)."""
    trough = low + np.mod(phase + math.pi - low, TWO_PI)
    candidates = np.stack([low, high, np.where((trough > low) & (trough < high), trough, low)], axis=-1)
    waves = amplitude[..., None] * np.cos(candidates - phase[..., None])
    waves = np.where(np.abs(waves) <= _ZERO_TORQUE * np.abs(amplitude[..., None]), 0.0, waves)
    values = np.where(real[..., None], waves, np.inf)
    flat = values.reshape(values.shape[0], -1)
    best = np.argmin(flat, axis=1)
    angle = np.take_along_axis(candidates.reshape(flat.shape), best[:, None], axis=1)[:, 0]
    return np.mod(angle, pitch), np.take_along_axis(flat, best[:, None], axis=1)[:, 0]


def _intervals(breaks: FloatArray, blocked: NDArray[np.bool_]) -> tuple[NDArray[np.int64], FloatArray, FloatArray]:
    """The runs of blocked pieces of each row, flat: (row, start, end) [rad] in the first pitch."""
    padded = np.pad(blocked, ((0, 0), (1, 1)), constant_values=False).astype(np.int8)
    change = np.diff(padded, axis=1)
    start_rows, start_at = np.nonzero(change == 1)
    _end_rows, end_at = np.nonzero(change == -1)
    return start_rows, breaks[start_rows, start_at], breaks[start_rows, end_at]

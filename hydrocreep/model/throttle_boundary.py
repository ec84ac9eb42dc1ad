"""The lowest stable flow of a throttle load: the opening at which the margin is 1
(docs/derivations.md, section 17).

A throttle ``Q_B = K sqrt(P_B)`` at opening K has one operating point (:mod:`hydrocreep.model.loads`),
and the closed form judges it with the throttle linearised there: a leakage ``C_s'(K)`` and a
demand ``Q*(K)/2``. Both move with K, so the boundary is the opening ``K_L`` at which that margin,
re-linearised at ``K_L``, is 1; the lowest stable flow and speed are the operating flow and speed
of ``K_L``. Eq. 36 with the conductance of the judged point kept instead answers for another load
(the judged point's conductance beside a constant demand) and agrees only on the boundary itself.

The search is on the opening, over every point at once: the opening is written
``K = K* t/(1 - t)`` between the closed throttle (t = 0) and the judged opening K* (t = 1/2) for
a point that turns, and ``K = K* (1 - t)/t`` between the wide open throttle (t = 0, where the
throttle's conductance makes zeta infinite: it turns) and K* for a point that creeps. The first
round samples :data:`SCAN_SECTIONS` - 1 openings in each point's bracket and keeps the section next
to the judged point's side of the last sample that behaves otherwise than the judged point, so the
crossing found is the one nearest the judged point; later rounds halve it, and the end of the
bracket that turns is reported.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.model import creep, dynamics
from hydrocreep.model.assessment import CreepAssessment, Verdict
from hydrocreep.model.design import Fluid, Transformer
from hydrocreep.model.loads import throttle_operating_points

__all__ = ["BOUNDARY_REASONS", "SCAN_SECTIONS", "SECTIONS", "ThrottleBoundary", "throttle_boundary"]

FloatArray = NDArray[np.float64]

#: Sections the first round cuts each point's bracket into (a scan of the openings between the
#: judged one and the other end), and every later round (a bisection: fewest evaluations, measured
#: against 4 and 8 sections a round).
SCAN_SECTIONS = 16
SECTIONS = 2
#: Relative width of the final bracket of the opening. The operating flow moves less than the
#: opening (``Q* = K sqrt(P*)`` with ``P*`` falling as K rises), so the flow is as close.
OPENING_RTOL = 1e-12
_MAX_ROUNDS = 200

#: Why a point has no lowest stable flow: ``""`` it has one; ``no-opening-creeps``: the closed
#: throttle and every opening sampled between it and the judged one turn (the leakage alone
#: keeps the rotor above the critical line); ``not-judged``: the point has no margin (its
#: verdict: no breakaway, invalid friction, unstable).
BOUNDARY_REASONS = ("", "no-opening-creeps", "not-judged")


@dataclass(frozen=True)
class ThrottleBoundary:
    """Per point, the throttle on its creep boundary, SI; NaN where ``reason`` is not ``""``."""

    coefficient: FloatArray  # K_L [m^3/s/Pa^0.5]
    flow: FloatArray         # the lowest stable flow, Q*(K_L) [m^3/s]
    speed: FloatArray        # the lowest stable speed, omega*(K_L) [rad/s]
    pressure: FloatArray     # P*(K_L) [Pa]
    reason: NDArray[np.object_]

    def __getitem__(self, index: Any) -> ThrottleBoundary:
        return ThrottleBoundary(*(getattr(self, name)[index] for name in self.__dataclass_fields__))


@dataclass(frozen=True)
class _Machine:
    """What the margin of a throttle opening needs, one entry per point (1-D arrays)."""

    a: FloatArray
    b: FloatArray
    supply_pressure: FloatArray
    rotor_inertia: FloatArray
    compressibility: FloatArray
    fluid_volume: FloatArray
    viscosity: FloatArray
    mechanical_loss: FloatArray
    viscous_loss: FloatArray
    leakage_coefficient: FloatArray
    static_friction_torque: FloatArray
    coulomb_torque: FloatArray

    def rows(self, rows: NDArray[np.intp]) -> _Machine:
        """The points ``rows``, as columns that broadcast against samples of shape (rows, n)."""
        return _Machine(*(getattr(self, name)[rows, None] for name in self.__dataclass_fields__))


def _creeps(machine: _Machine, coefficient: FloatArray) -> NDArray[np.bool_]:
    """Whether the closed form, with the throttle linearised at the operating point of each
    opening ``coefficient`` [m^3/s/Pa^0.5], creeps there: ``Z < Z0(zeta)`` (Eq. 25, 33) with
    ``omega_0 = omega*`` and ``C_s' = C_s + 2 pi mu G/b`` (docs/derivations.md, section 9)."""
    m = machine
    point = throttle_operating_points(m.a, m.b, m.supply_pressure, coefficient, m.viscosity, m.mechanical_loss,
                                      m.viscous_loss, m.leakage_coefficient)
    losses = {"mechanical_loss": m.mechanical_loss, "viscous_loss": m.viscous_loss,
              "leakage_coefficient": point.leakage_coefficient}
    omega_n = dynamics.natural_frequency(m.a, m.b, m.rotor_inertia, m.compressibility, m.fluid_volume, **losses)
    zeta = dynamics.damping_ratio(m.a, m.b, m.rotor_inertia, m.compressibility, m.fluid_volume, m.viscosity, **losses)
    with np.errstate(divide="ignore"):
        log_z = np.log(creep.creep_index(m.rotor_inertia, omega_n, point.speed, m.static_friction_torque,
                                         m.coulomb_torque))
    return np.asarray((zeta < 1.0) & (log_z < creep.log_creep_threshold(zeta)), dtype=bool)


def _opening(judged: FloatArray, t: FloatArray, creeping: NDArray[np.bool_]) -> FloatArray:
    """The opening at ``t`` of a point's search variable (the module's docstring): from the
    closed throttle to K* for a point that turns, from the wide open one to K* for one that creeps."""
    with np.errstate(divide="ignore"):
        return np.where(creeping, judged * (1.0 - t) / t, judged * t / (1.0 - t))


def _machine(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid, supply_pressure: ArrayLike) -> _Machine:
    """The points' machine, flat: ``transformer`` with its own leakage C_s (not the linearised)."""
    shape = assessment.shape
    t, f = transformer, fluid

    def flat(value: Any) -> FloatArray:
        return np.array(np.broadcast_to(np.asarray(value, dtype=float), shape), dtype=float).ravel()

    return _Machine(flat(np.abs(assessment.displacement_A)), flat(np.abs(assessment.displacement_B)),
                    flat(supply_pressure), flat(t.rotor_inertia), flat(f.compressibility), flat(t.fluid_volume),
                    flat(f.viscosity), flat(t.mechanical_loss), flat(t.viscous_loss), flat(t.leakage_coefficient),
                    flat(t.static_friction_torque), flat(assessment.coulomb_torque))


def throttle_boundary(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                      supply_pressure: ArrayLike, coefficient: ArrayLike) -> ThrottleBoundary:
    """Each point's throttle on its creep boundary: the opening nearest the judged one ``K*`` =
    ``coefficient`` [m^3/s/Pa^0.5] at which the margin, the throttle re-linearised there, is 1,
    and its operating flow and speed, the lowest stable flow and speed (docs/derivations.md,
    section 17), to :data:`OPENING_RTOL` of the opening.

    ``assessment`` is the closed form at the points with the throttle linearised at K*
    (:meth:`hydrocreep.specfile.models.DesignSpec.judge_inputs`: its displacements, Coulomb
    torque and verdicts are used), ``transformer`` the machine with its own leakage C_s,
    ``supply_pressure`` P_A [Pa]; all broadcast to the assessment's shape.

    Raises
    ------
    LimitError
        If a bracket does not converge in 200 rounds (an opening that double precision cannot resolve).
    """
    shape = assessment.shape
    machine = _machine(assessment, transformer, fluid, supply_pressure)
    judged = np.array(np.broadcast_to(np.asarray(coefficient, dtype=float), shape), dtype=float).ravel()
    codes = assessment.verdict_code.ravel()
    creeping = codes == list(Verdict).index(Verdict.CREEPS)
    searched = (creeping | (codes == list(Verdict).index(Verdict.STABLE))) & np.isfinite(judged) & (judged > 0.0)
    low, high = np.zeros(judged.size), np.full(judged.size, 0.5)
    # the low end behaves otherwise than the judged point: known for the wide open throttle (it
    # turns), to be found for the closed one (K = 0)
    known = creeping.copy()
    turning = np.nonzero(searched & ~creeping)[0]
    known[turning] = _creeps(machine.rows(turning), np.zeros((turning.size, 1)))[:, 0]
    reason = np.where(searched, "", "not-judged").astype(object)
    low, high, known = _bracket(machine, judged, creeping, low, high, known, searched)
    reason[searched & ~known] = "no-opening-creeps"
    found = searched & known
    opening = np.full(judged.size, np.nan)
    opening[found] = _opening(judged[found], np.where(creeping, low, high)[found], creeping[found])
    point = throttle_operating_points(machine.a, machine.b, machine.supply_pressure, np.where(found, opening, 0.0),
                                      machine.viscosity, machine.mechanical_loss, machine.viscous_loss,
                                      machine.leakage_coefficient)

    def result(values: Any) -> FloatArray:
        return np.where(found, values, np.nan).reshape(shape)

    return ThrottleBoundary(result(opening), result(point.flow), result(point.speed), result(point.pressure),
                            reason.reshape(shape))


def _bracket(machine: _Machine, judged: FloatArray, creeping: NDArray[np.bool_], low: FloatArray, high: FloatArray,
             known: NDArray[np.bool_], searched: NDArray[np.bool_]) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """The brackets ``(low, high)`` of t narrowed to :data:`OPENING_RTOL` of the opening, with
    ``high`` behaving as the judged point and ``low`` otherwise where ``known``. A point whose
    low end is not known and whose first round finds no sample behaving otherwise has no
    crossing (``known`` stays False for it). Each point stops on its own bracket, so its result
    does not depend on the other points searched with it."""
    from hydrocreep.errors import LimitError

    low, high, known = low.copy(), high.copy(), known.copy()
    active = searched.copy()
    for round_ in range(_MAX_ROUNDS):
        inner = np.arange(1, SCAN_SECTIONS if round_ == 0 else SECTIONS) / (SCAN_SECTIONS if round_ == 0 else SECTIONS)
        k_low = _opening(judged, low, creeping)
        k_high = _opening(judged, high, creeping)
        with np.errstate(invalid="ignore"):
            close = np.abs(k_high - k_low) <= OPENING_RTOL * np.maximum(k_low, k_high)
        wide = ~(close & np.isfinite(k_low))   # the wide open end (K = inf) is never close
        (rows,) = np.nonzero(active & wide)
        if rows.size == 0:
            return low, high, known
        samples = low[rows, None] + (high[rows] - low[rows])[:, None] * inner
        other = _creeps(machine.rows(rows), _opening(judged[rows, None], samples, creeping[rows, None]))
        other ^= creeping[rows, None]
        last = inner.size - 1 - np.argmax(other[:, ::-1], axis=1)   # the last sample behaving otherwise
        some, index = other.any(axis=1), np.arange(rows.size)
        after = np.where(last + 1 < inner.size, samples[index, np.minimum(last + 1, inner.size - 1)], high[rows])
        low[rows] = np.where(some, samples[index, last], low[rows])
        high[rows] = np.where(some, after, samples[:, 0])
        lost = ~some & ~known[rows]        # nothing behaves otherwise, from the closed throttle up
        active[rows[lost]] = False
        high[rows[lost]] = 0.5
        known[rows] |= some
    raise LimitError("the search for a throttle's lowest stable flow did not converge in 200 rounds")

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
throttle's conductance makes zeta infinite: it turns) and K* for a point that creeps. A point
that turns with its throttle closed too is first scanned (:data:`SCAN_SECTIONS`) for an opening
that creeps, the nearest to K*; then every bracket is narrowed by the Illinois variant of regula
falsi on ``ln(Z/Z0)`` against ``ln K``, and the end of the bracket that turns is reported.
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

__all__ = ["BOUNDARY_REASONS", "SCAN_SECTIONS", "ThrottleBoundary", "throttle_assessment", "throttle_boundary"]

FloatArray = NDArray[np.float64]

#: Sections the openings between the judged one and the closed throttle are cut into to find
#: one that creeps, for a point whose closed throttle turns too.
SCAN_SECTIONS = 16
#: Relative width of the final bracket of the opening. The operating flow moves less than the
#: opening (``Q* = K sqrt(P*)`` with ``P*`` falling as K rises), so the flow is as close.
OPENING_RTOL = 1e-12
_MAX_STEPS = 200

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

    def take(self, rows: NDArray[Any]) -> _Machine:
        """The points ``rows`` (indices or a mask)."""
        return _Machine(*(getattr(self, name)[rows] for name in self.__dataclass_fields__))

    def rows(self, rows: NDArray[np.intp]) -> _Machine:
        """The points ``rows``, as columns that broadcast against samples of shape (rows, n)."""
        return _Machine(*(getattr(self, name)[rows, None] for name in self.__dataclass_fields__))


def _log_margin(machine: _Machine, coefficient: FloatArray) -> FloatArray:
    """``ln(Z/Z0)`` (Eq. 25, 33) of the closed form with the throttle linearised at the operating
    point of each opening ``coefficient`` [m^3/s/Pa^0.5]: ``omega_0 = omega*`` and
    ``C_s' = C_s + 2 pi mu G/b`` (docs/derivations.md, section 9). Negative where it creeps,
    ``+inf`` for ``zeta >= 1``, as :func:`hydrocreep.model.assessment.assess` judges."""
    m = machine
    point = throttle_operating_points(m.a, m.b, m.supply_pressure, coefficient, m.viscosity, m.mechanical_loss,
                                      m.viscous_loss, m.leakage_coefficient)
    losses = {"mechanical_loss": m.mechanical_loss, "viscous_loss": m.viscous_loss,
              "leakage_coefficient": point.leakage_coefficient}
    omega_n = dynamics.natural_frequency(m.a, m.b, m.rotor_inertia, m.compressibility, m.fluid_volume, **losses)
    zeta = dynamics.damping_ratio(m.a, m.b, m.rotor_inertia, m.compressibility, m.fluid_volume, m.viscosity, **losses)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_z = np.log(creep.creep_index(m.rotor_inertia, omega_n, point.speed, m.static_friction_torque,
                                         m.coulomb_torque))
        return np.asarray(np.where(zeta >= 1.0, np.inf, log_z - creep.log_creep_threshold(zeta)), dtype=float)


def _opening(judged: FloatArray, t: FloatArray, creeping: NDArray[np.bool_]) -> FloatArray:
    """The opening at ``t`` of a point's search variable (the module's docstring): from the
    closed throttle to K* for a point that turns, from the wide open one to K* for one that creeps."""
    with np.errstate(divide="ignore"):
        return np.where(creeping, judged * (1.0 - t) / t, judged * t / (1.0 - t))


def _position(judged: FloatArray, opening: FloatArray, creeping: NDArray[np.bool_]) -> FloatArray:
    """The search variable t of an opening, the inverse of :func:`_opening`."""
    return np.where(creeping, judged, opening) / (opening + judged)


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

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form with the throttle linearised at K*
    transformer
        Transformer, the machine with its own leakage coefficient C_s (SI)
    fluid
        Fluid, the oil (SI)
    supply_pressure
        P_A, [Pa]
    coefficient
        K*, the judged throttle's ``Q_B = K sqrt(P_B)``, [m^3/s/Pa^0.5]

    Returns
    -------
    boundary : ThrottleBoundary
        each point's throttle on the creep boundary, SI, of the assessment's shape

    Raises
    ------
    LimitError
        If a bracket does not converge in 200 steps (an opening that double precision cannot resolve).
    """
    shape = assessment.shape
    machine = _machine(assessment, transformer, fluid, supply_pressure)
    judged = np.array(np.broadcast_to(np.asarray(coefficient, dtype=float), shape), dtype=float).ravel()
    codes = assessment.verdict_code.ravel()
    searched = ((codes == _STABLE) | (codes == _CREEPS)) & np.isfinite(judged) & (judged > 0.0)
    bracket = _Bracket.around(machine, judged, searched)
    crossed = bracket.scan(machine, searched & ~bracket.creeping & ~(bracket.g_other < 0.0))
    bracket.narrow(machine, searched & crossed)
    found = searched & crossed
    reason = np.where(searched, np.where(crossed, "", "no-opening-creeps"), "not-judged").astype(object)
    opening = np.where(found, bracket.turning_opening(), np.nan)
    point = throttle_operating_points(machine.a, machine.b, machine.supply_pressure, np.where(found, opening, 0.0),
                                      machine.viscosity, machine.mechanical_loss, machine.viscous_loss,
                                      machine.leakage_coefficient)

    def result(values: Any) -> FloatArray:
        return np.where(found, values, np.nan).reshape(shape)

    return ThrottleBoundary(result(opening), result(point.flow), result(point.speed), result(point.pressure),
                            reason.reshape(shape))


_STABLE, _CREEPS = list(Verdict).index(Verdict.STABLE), list(Verdict).index(Verdict.CREEPS)


@dataclass
class _Bracket:
    """Each point's bracket of the search variable t (the module's docstring): ``t_same`` behaves
    as the judged opening (t = 1/2), ``t_other`` otherwise, with ``ln(Z/Z0)`` at both (``g``)."""

    judged: FloatArray
    creeping: NDArray[np.bool_]
    t_other: FloatArray
    g_other: FloatArray
    t_same: FloatArray
    g_same: FloatArray

    @classmethod
    def around(cls, machine: _Machine, judged: FloatArray, searched: NDArray[np.bool_]) -> _Bracket:
        """From the judged opening to the far end: the wide open throttle (it turns) for a point
        that creeps, the closed one (K = 0, to be judged) for a point that turns."""
        g_judged = np.full(judged.size, np.nan)
        g_judged[searched] = _log_margin(machine.rows(np.nonzero(searched)[0]), judged[searched, None])[:, 0]
        creeping = g_judged < 0.0
        g_far = np.full(judged.size, np.inf)
        (turning,) = np.nonzero(searched & ~creeping)
        g_far[turning] = _log_margin(machine.rows(turning), np.zeros((turning.size, 1)))[:, 0]
        return cls(judged, creeping, np.zeros(judged.size), g_far, np.full(judged.size, 0.5), g_judged)

    def opening(self, rows: Any, t: FloatArray) -> FloatArray:
        return _opening(self.judged[rows], t, self.creeping[rows])

    def turning_opening(self) -> FloatArray:
        """The end of each bracket that keeps the rotor turning [m^3/s/Pa^0.5]."""
        return _opening(self.judged, np.where(self.creeping, self.t_other, self.t_same), self.creeping)

    def scan(self, machine: _Machine, scanned: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """For the points ``scanned`` (they turn, and so does their closed throttle), the section
        of :data:`SCAN_SECTIONS` next to the judged opening's side of the last sampled opening that
        creeps; whether each point has a crossing (False for a scanned point where none creeps)."""
        (rows,) = np.nonzero(scanned)
        inner = np.arange(1, SCAN_SECTIONS) / SCAN_SECTIONS
        samples = np.broadcast_to(0.5 * inner, (rows.size, inner.size))
        g = _log_margin(machine.rows(rows), self.opening((rows, None), samples))
        creeps = g < 0.0
        last = inner.size - 1 - np.argmax(creeps[:, ::-1], axis=1)
        some, index = creeps.any(axis=1), np.arange(rows.size)
        beyond = last + 1 < inner.size
        following = np.minimum(last + 1, inner.size - 1)
        hit = rows[some]
        self.t_other[hit], self.g_other[hit] = samples[index, last][some], g[index, last][some]
        self.t_same[hit] = np.where(beyond, samples[index, following], self.t_same[rows])[some]
        self.g_same[hit] = np.where(beyond, g[index, following], self.g_same[rows])[some]
        crossed = np.ones(scanned.size, dtype=bool)
        crossed[rows[~some]] = False
        return crossed

    def narrow(self, machine: _Machine, active: NDArray[np.bool_]) -> None:
        """Narrows the brackets of the points ``active`` to :data:`OPENING_RTOL` of the opening by
        the Illinois variant of regula falsi on ``g`` against ``ln K``, where g is nearly straight
        (a halving in t where an end is the closed or wide open throttle or its g infinite, and
        every eighth step, so that the bracket shrinks whatever the shape of g). Each point stops
        on its own bracket, so its result does not depend on the points searched with it; the
        points still searching are kept compact, so a step costs what they cost."""
        from hydrocreep.errors import LimitError

        (rows,) = np.nonzero(active)
        m = machine.take(rows)
        judged, creeping = self.judged[rows], self.creeping[rows]
        t_a, g_a, t_b, g_b = self.t_other[rows], self.g_other[rows], self.t_same[rows], self.g_same[rows]
        moved = np.zeros(rows.size, dtype=np.int8)   # which end the last step moved: 1 same, -1 other
        for step in range(_MAX_STEPS):
            k_a, k_b = _opening(judged, t_a, creeping), _opening(judged, t_b, creeping)
            with np.errstate(invalid="ignore"):
                close = np.isfinite(k_a) & (np.abs(k_b - k_a) <= OPENING_RTOL * np.maximum(k_a, k_b))
            if close.any():
                done = rows[close]
                self.t_other[done], self.g_other[done], self.t_same[done], self.g_same[done] = (
                    t_a[close], g_a[close], t_b[close], g_b[close])
                keep = ~close
                rows, m, judged, creeping, moved = rows[keep], m.take(keep), judged[keep], creeping[keep], moved[keep]
                t_a, g_a, t_b, g_b, k_a, k_b = t_a[keep], g_a[keep], t_b[keep], g_b[keep], k_a[keep], k_b[keep]
            if rows.size == 0:
                return
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                u_a, u_b = np.log(k_a), np.log(k_b)
                secant = _position(judged, np.exp(u_b - g_b * (u_b - u_a) / (g_b - g_a)), creeping)
            # kept a quarter of the tolerance inside the bracket: a secant onto the end that is
            # already at the root would move the other end only by halvings
            low, high = np.minimum(t_a, t_b), np.maximum(t_a, t_b)
            margin_t = 0.25 * OPENING_RTOL * high * (1.0 - low)
            by_secant = (np.isfinite(g_a) & np.isfinite(g_b) & np.isfinite(u_a) & np.isfinite(secant)
                         & (high - low > 2.0 * margin_t) & (step % 8 != 7))
            t = np.where(by_secant, np.clip(secant, low + margin_t, high - margin_t), 0.5 * (t_a + t_b))
            g = _log_margin(m, _opening(judged, t, creeping))
            same = (g < 0.0) == creeping
            # Illinois: an end kept by two secant steps running has its g halved, so that it moves
            # next (not after a halving step, whose g would then pull the secant onto that end)
            g_a, g_b = (np.where(same, np.where(moved == 1, 0.5 * g_a, g_a), g),
                        np.where(same, g, np.where(moved == -1, 0.5 * g_b, g_b)))
            t_a, t_b = np.where(same, t_a, t), np.where(same, t, t_b)
            moved = np.where(by_secant, np.where(same, 1, -1), 0).astype(np.int8)
        raise LimitError(f"the search for a throttle's lowest stable flow did not converge in {_MAX_STEPS} steps")


def throttle_assessment(transformer: Transformer, fluid: Fluid, swash_angle: ArrayLike, supply_pressure: ArrayLike,
                        coefficient: ArrayLike) -> CreepAssessment:
    """The closed form at points with a throttle load ``Q_B = K sqrt(P_B)`` as ``judge`` judges one:
    the throttle linearised at each point's operating point (:func:`~hydrocreep.model.loads.machine_throttle_points`),
    and the lowest stable flow and speed those of the opening at which the margin, re-linearised
    there, is 1 (:func:`throttle_boundary`, docs/derivations.md section 17); 0 flow and speed where
    no opening creeps (every flow is stable).

    Parameters
    ----------
    transformer
        Transformer, the machine with its own leakage coefficient C_s (SI; fields scalars or arrays of the points)
    fluid
        Fluid, the oil (SI)
    swash_angle
        delta, [rad]
    supply_pressure
        P_A, [Pa]
    coefficient
        K, the throttle's ``Q_B = K sqrt(P_B)``, [m^3/s/Pa^0.5]

    Returns
    -------
    assessment : CreepAssessment
        the closed form with the throttle linearised at each operating point, SI
    """
    import dataclasses

    from hydrocreep.model.assessment import assess_points
    from hydrocreep.model.design import OperatingConditions
    from hydrocreep.model.loads import linearised_inputs, machine_throttle_points

    delta, P_A = np.broadcast_arrays(np.asarray(swash_angle, dtype=float), np.asarray(supply_pressure, dtype=float))
    with np.errstate(all="ignore"):
        point = machine_throttle_points(transformer, fluid.viscosity, delta, P_A, coefficient)
        linear_t, linear_c = linearised_inputs(transformer, OperatingConditions(delta, P_A, 0.0),
                                               point.leakage_coefficient, point.demand)
        closed = assess_points(linear_t, fluid, linear_c)
    boundary = throttle_boundary(closed, transformer, fluid, P_A, coefficient)
    any_flow = boundary.reason == "no-opening-creeps"
    return dataclasses.replace(closed, lowest_stable_flow=np.where(any_flow, 0.0, boundary.flow),
                               lowest_stable_speed=np.where(any_flow, 0.0, boundary.speed))

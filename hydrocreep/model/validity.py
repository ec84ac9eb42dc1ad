"""The one validity check: which points of a set of solver inputs are machines the model holds for.

:func:`check` takes the SI inputs (every field a scalar or an array over points) and returns a
:class:`Validity`: a mask over the points and, per reason, the points it refuses. The reasons
are each quantity's valid interval (:mod:`hydrocreep.model.parameters`) and the joint constraints the
intervals cannot say on their own:

- the swash angle short of ``pi - alpha_T / 2``, where port B's displacement reaches zero
  (Eq. 1) and the load would drive the rotor;
- the port wrap angles within the full circle (alpha_A + alpha_B + alpha_T <= 2 pi);
- the oil temperature inside the range of its viscosity relation (checked where a temperature
  is given: ``values``).

:func:`check_assessment` does the same for the closed form's results (a model quantity that
overflows, a steady speed beyond :data:`~hydrocreep.model.parameters.MAX_STEADY_SPEED`).

judge, sweep, uncertainty (its draws and its curves), advice, fit and the Python API all refuse
a point through these two functions; the spec layer says the same with the file and line.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError
from hydrocreep.model.parameters import BY_PATH, MAX_STEADY_SPEED, QUANTITIES, Quantity

__all__ = [
    "CIRCLE_TOLERANCE",
    "OVERFLOW",
    "SWASH_LIMIT",
    "TOO_FAST",
    "WRAP_SUM",
    "Reason",
    "Validity",
    "check",
    "check_assessment",
    "joint_reasons",
    "require_valid",
]


BoolArray = NDArray[np.bool_]

#: Wrap angles are converted from text with one rounding each; their sum may exceed 2 pi by a
#: few ulps when they fill the circle exactly.
CIRCLE_TOLERANCE = 1e-12

#: The names of the joint reasons (the others are named by the quantity's path).
WRAP_SUM = "transformer.port_wrap_angles"
SWASH_LIMIT = "swash_angle"
OVERFLOW = "overflow"
TOO_FAST = "steady_speed"
SUPPLY_OVER_TANK = "tank_pressure"


@dataclass(frozen=True)
class Reason:
    """Points refused for one reason: ``path`` the field (or the joint constraint), ``mask``
    over the points, ``rule`` what the model needs, for a message."""

    path: str
    mask: BoolArray
    rule: str

    @property
    def count(self) -> int:
        """How many points this reason refuses, [-]."""
        return int(np.count_nonzero(self.mask))


@dataclass(frozen=True)
class Validity:
    """Which points are valid (``valid``, a mask over the points) and why the others are not."""

    valid: BoolArray
    reasons: tuple[Reason, ...]

    @property
    def all_valid(self) -> bool:
        """Whether every point is valid."""
        return bool(np.all(self.valid))

    def reasons_at(self, k: int) -> list[Reason]:
        """The reasons that refuse point ``k``.

        Parameters
        ----------
        k
            the point, numbered from 0 (the flat index of ``valid``)

        Returns
        -------
        reasons : list[Reason]
            list of Reason, those that refuse it
        """
        return [r for r in self.reasons if bool(np.broadcast_to(r.mask, self.valid.shape)[k])]

    def counts(self) -> dict[str, int]:
        """How many points each reason refuses, by its path.

        Returns
        -------
        counts : dict[str, int]
            path -> number of points refused, for the reasons that refuse any
        """
        return {r.path: r.count for r in self.reasons if r.count}

    def message(self) -> str:
        """One line per reason: ``transformer.loss_coefficients.mechanical: 2 points need 0 <= C_f < 1``.

        Returns
        -------
        str : str
            the reasons, joined by ``; ``
        """
        return "; ".join(f"{r.path}: {r.rule}" + (f" ({r.count:,} points)" if self.valid.size > 1 else "")
                         for r in self.reasons if r.count)


def _solver_quantities() -> tuple[Quantity, ...]:
    """One quantity per solver field (the bulk modulus is the compressibility's reciprocal, the
    temperature acts through the viscosity: the solver sees neither)."""
    return tuple(q for q in QUANTITIES if not q.inverse and q.path != "temperature")


def check(transformer: Any, fluid: Any, conditions: Any, values: Mapping[str, Any] | None = None) -> Validity:
    """The validity of SI inputs (fields scalars or arrays that broadcast over the points).

    ``values`` gives quantities the solver does not hold, by path (the oil temperature [K] of
    each point, where its viscosity follows it). A NaN is invalid everywhere except in the
    Coulomb torque, where it means "Eq. 4 at the start state" (:class:`~hydrocreep.model.design.
    Transformer`).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    values
        quantities the solver does not hold, SI, by path; None for none

    Returns
    -------
    validity : Validity
        which points are valid and why the others are not
    """
    inputs = (transformer, fluid, conditions)
    given = {q.path: q.solver_field(inputs) for q in _solver_quantities()}
    given = {path: value for path, value in given.items() if value is not None}
    given.update(values or {})
    shape = np.broadcast_shapes(*(np.shape(v) for v in given.values()))
    reasons: list[Reason] = []
    for path, value in given.items():
        q = BY_PATH[path]
        v = np.asarray(value, dtype=float)
        inside = q.contains(v)
        if q.field == "coulomb_friction_torque":
            inside = inside | np.isnan(v)
        if q.field == "piston_count":
            inside = inside & (v == np.round(v))
        reasons.append(Reason(path, np.broadcast_to(~inside, shape), f"the model needs {q.interval_text()}"))
    if transformer is not None:
        joint = joint_reasons(transformer, None if conditions is None else conditions.swash_angle)
        reasons.extend(dataclasses.replace(r, mask=np.broadcast_to(r.mask, shape)) for r in joint)
    if conditions is not None:
        with np.errstate(invalid="ignore"):
            no_work = ~(np.asarray(conditions.supply_pressure, dtype=float) > np.asarray(conditions.tank_pressure, dtype=float))
        reasons.append(Reason(SUPPLY_OVER_TANK, np.broadcast_to(no_work, shape), "the supply must be above the tank "
                              "pressure: port A does work only where P_A > P_T (docs/derivations.md section 24)"))
    invalid = np.zeros(shape, dtype=bool)
    for reason in reasons:
        invalid = invalid | reason.mask
    return Validity(~invalid, tuple(reasons))


def joint_reasons(transformer: Any, swash_angle: Any = None) -> list[Reason]:
    """The joint constraints: the wrap angles within the circle and, with ``swash_angle`` [rad]
    (a scalar or an array over points), the swash angle short of pi - alpha_T/2 (Eq. 1).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI)
    swash_angle
        delta, [rad]; None to leave its limit unchecked

    Returns
    -------
    reasons : list[Reason]
        list of Reason, the joint constraints broken, with the points they refuse
    """
    from hydrocreep.model.geometry import max_swash_angle

    total = (np.asarray(transformer.wrap_angle_A, dtype=float) + np.asarray(transformer.wrap_angle_B, dtype=float)
             + np.asarray(transformer.wrap_angle_T, dtype=float))
    with np.errstate(invalid="ignore"):
        over = ~(total <= 2.0 * math.pi * (1.0 + CIRCLE_TOLERANCE))
    found = [Reason(WRAP_SUM, over, "the wrap angles must add up to at most the full circle (360 deg)")]
    if swash_angle is not None:
        with np.errstate(invalid="ignore"):
            beyond = ~(np.asarray(swash_angle, dtype=float) < max_swash_angle(transformer.wrap_angle_T))
        found.append(Reason(SWASH_LIMIT, beyond,
                            "the model needs 0 < delta < 180 deg - alpha_T/2, where port B still pumps (Eq. 1)"))
    return found


def check_assessment(assessment: Any) -> Validity:
    """The points of a closed-form assessment with no trustworthy result: a model quantity that
    overflows, or a steady speed beyond :data:`MAX_STEADY_SPEED` (a port displacement near zero).

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at the points

    Returns
    -------
    validity : Validity
        which points have a trustworthy result
    """
    overflow = np.atleast_1d(assessment.non_finite())
    with np.errstate(invalid="ignore"):
        too_fast = ~overflow & (np.abs(np.atleast_1d(assessment.steady_speed)) > MAX_STEADY_SPEED)
    reasons = (Reason(OVERFLOW, overflow, "the model overflows (a value far outside any machine's range)"),
               Reason(TOO_FAST, too_fast, f"the steady speed would exceed {MAX_STEADY_SPEED * 30 / math.pi:,.0f} rpm"))
    return Validity(~(overflow | too_fast), reasons)


def require_valid(transformer: Any, fluid: Any, conditions: Any, values: Mapping[str, Any] | None = None) -> None:
    """Raise an :class:`~hydrocreep.errors.InputError` naming each reason if any point is invalid.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    values
        quantities the solver does not hold, SI, by path; None for none
    """
    validity = check(transformer, fluid, conditions, values)
    if not validity.all_valid:
        raise InputError(f"not a machine the model holds for: {validity.message()}")


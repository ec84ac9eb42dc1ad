"""The load at port B: a constant flow (the paper's), or a throttle ``Q_B = K sqrt(P_B)`` (the
test rig's), and the closed form a throttle allows (docs/derivations.md, section 9).

The operating point of a throttle is where the steady rotor delivers the throttle's flow: with
``P(omega) = (D - v omega) / (b (1 + C_f))`` the load pressure of Eq. 12 at steady speed
(``D = a P_A (1 - C_f)``, ``v = C_d mu (a + b)``), the flow balance of Eq. 10,
``omega b/2pi - C_s b P/(2 pi mu) = K sqrt(P)``, is a quadratic in ``s = sqrt(P)`` once omega is
eliminated (multiplied through by v, so that it holds without viscous loss too):

    [b^2 (1 + C_f)/2pi + v C_s b/(2 pi mu)] s^2 + v K s - b D/2pi = 0,

whose one positive root is ``s = 2 c0 / (c1 + sqrt(c1^2 + 4 c2 c0))`` (the form without
cancellation), and then ``omega = C_s P/mu + 2 pi K s / b``. It exists when ``D > 0``.

Linearised there, ``K sqrt(P_B) ~ Q* + G (P_B - P*)`` with ``G = Q*/(2 P*)``: a conductance
beside the leakage of Eq. 10, so the closed form holds with ``C_s' = C_s + 2 pi mu G / b`` and a
constant demand ``Q* - G P* = Q*/2``. Its steady state is the operating point exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.model.design import OperatingConditions

if TYPE_CHECKING:
    from hydrocreep.model.design import Transformer

__all__ = ["ThrottlePoint", "ThrottledConditions", "linearised_inputs", "machine_throttle_points", "rated_throttle_coefficient",
           "throttle_operating_points"]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class ThrottledConditions(OperatingConditions):
    """Operating points whose load is a throttle ``Q_B = K sqrt(P_B)`` (``throttle_coefficient`` K,
    [m^3/s/Pa^0.5]) rather than a constant flow: what a study that changes the design judges them
    with, each point's operating point solved anew (``load_flow`` is not read:
    :func:`hydrocreep.model.throttle_boundary.throttle_assessment`)."""

    throttle_coefficient: float = float("nan")


@dataclass(frozen=True)
class ThrottlePoint:
    """A throttle's operating point and its linearisation, SI (floats, or arrays of points)."""

    speed: Any                # omega* [rad/s]
    pressure: Any             # P* [Pa]
    flow: Any                 # Q* = K sqrt(P*) [m^3/s]
    leakage_coefficient: Any  # C_s' of the linearised closed form [-]
    demand: Any               # Q*/2, its constant demand [m^3/s]


def throttle_operating_points(
    a: ArrayLike, b: ArrayLike, supply_pressure: ArrayLike, coefficient: ArrayLike, viscosity: ArrayLike,
    mechanical_loss: ArrayLike, viscous_loss: ArrayLike, leakage_coefficient: ArrayLike,
) -> ThrottlePoint:
    """The operating points of a throttle ``K = coefficient`` [m^3/s/Pa^0.5] at port B and the
    linearised closed form's ``C_s'`` and demand (the module's docstring), for arrays of points.

    Parameters
    ----------
    a, b
        port displacement magnitudes ``|V_A|``, ``|V_B|`` (Eq. 1), [m^3/rev]
    supply_pressure
        P_A, [Pa]
    coefficient
        K, the throttle's ``Q_B = K sqrt(P_B)``, [m^3/s/Pa^0.5]
    viscosity
        mu, dynamic viscosity, [Pa*s]
    mechanical_loss, viscous_loss, leakage_coefficient
        C_f, C_d, C_s, [-]

    Returns
    -------
    points : ThrottlePoint
        the operating points and their linearisation, SI

    Raises
    ------
    ModelDomainError
        Where the supply cannot hold a positive load pressure (``a P_A (1 - C_f) <= 0``).
    """
    from hydrocreep.errors import ModelDomainError

    a, b, P_A, K, mu, C_f, C_d, C_s = (np.asarray(x, dtype=float) for x in (
        a, b, supply_pressure, coefficient, viscosity, mechanical_loss, viscous_loss, leakage_coefficient))
    driving = a * P_A * (1.0 - C_f)
    if np.any(~(driving > 0.0)):
        raise ModelDomainError("the throttle has no operating point with a positive load pressure")
    v = C_d * mu * (a + b)
    c2 = b * b * (1.0 + C_f) / TWO_PI + v * C_s * b / (TWO_PI * mu)
    c1 = v * K
    c0 = b * driving / TWO_PI
    s = 2.0 * c0 / (c1 + np.sqrt(c1 * c1 + 4.0 * c2 * c0))
    pressure = s * s
    flow = K * s
    speed = C_s * pressure / mu + TWO_PI * flow / b
    conductance = flow / (2.0 * pressure)
    return ThrottlePoint(speed, pressure, flow, C_s + TWO_PI * mu * conductance / b, flow / 2.0)


def machine_throttle_points(transformer: Transformer, viscosity: ArrayLike, swash_angle: ArrayLike,
                            supply_pressure: ArrayLike, coefficient: ArrayLike) -> ThrottlePoint:
    """The operating points of a throttle ``K = coefficient`` [m^3/s/Pa^0.5] at port B of
    ``transformer`` (:func:`throttle_operating_points`), at swash angles ``swash_angle`` [rad],
    supply pressures ``supply_pressure`` [Pa] and oil viscosities ``viscosity`` [Pa*s]: the
    machine's port displacements ``a = |V_A|``, ``b = |V_B|`` [m^3/rev] (Eq. 1-3) at
    each swash angle, and its loss coefficients.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI)
    viscosity
        mu, dynamic viscosity, [Pa*s]
    swash_angle
        delta, [rad]
    supply_pressure
        P_A, [Pa]
    coefficient
        K, the throttle's ``Q_B = K sqrt(P_B)``, [m^3/s/Pa^0.5]

    Returns
    -------
    points : ThrottlePoint
        the operating points and their linearisation, SI
    """
    from hydrocreep.model import geometry

    t = transformer
    V_A, V_B, _ = geometry.machine_port_displacements(t, swash_angle)
    return throttle_operating_points(np.abs(V_A), np.abs(V_B), supply_pressure, coefficient, viscosity,
                                     t.mechanical_loss, t.viscous_loss, t.leakage_coefficient)


def linearised_inputs(transformer: Transformer, conditions: OperatingConditions, leakage_coefficient: ArrayLike,
                      demand: ArrayLike) -> tuple[Transformer, OperatingConditions]:
    """The inputs the closed form judges a throttle load with: the machine's leakage coefficient
    replaced by the linearisation's ``C_s'`` [-] and the load flow by its constant demand
    ``Q*/2`` [m^3/s] (:class:`ThrottlePoint`, the module's docstring).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI)
    conditions
        OperatingConditions, the operating points (SI)
    leakage_coefficient
        C_s', the linearisation's leakage coefficient, [-]
    demand
        Q*/2, the linearisation's constant load flow, [m^3/s]

    Returns
    -------
    transformer : Transformer
        the machine with ``leakage_coefficient`` replaced (SI)
    conditions : OperatingConditions
        the points with ``load_flow`` replaced by ``demand`` (SI)
    """
    import dataclasses

    return (dataclasses.replace(transformer, leakage_coefficient=leakage_coefficient),
            dataclasses.replace(conditions, load_flow=demand))


def rated_throttle_coefficient(rated_flow: float, rated_pressure: float) -> float:
    """K [m^3/s/Pa^0.5] of the throttle ``Q_B = K sqrt(P_B)`` that passes ``rated_flow`` [m^3/s]
    at the pressure drop ``rated_pressure`` [Pa]: ``Q_rated / sqrt(P_rated)``.

    Parameters
    ----------
    rated_flow
        Q_rated, [m^3/s]
    rated_pressure
        P_rated, the pressure drop at it, [Pa]

    Returns
    -------
    K : float
        throttle coefficient, [m^3/s/Pa^0.5]
    """
    return rated_flow / math.sqrt(rated_pressure)

"""The load at port B: a constant flow (the paper's), or a throttle ``Q_B = K sqrt(P_B)`` (the
test rig's), and the closed form a throttle allows (docs/derivations.md, section 9).

The operating point of a throttle is where the steady rotor delivers the throttle's flow: with
``P(omega)`` the load pressure of Eq. 12 at steady speed, the flow balance of Eq. 10,
``omega b/2pi - C_s b P/(2 pi mu) = K sqrt(P)``, has one root in ``0 < omega < omega_max``
(``P(omega_max) = 0``): at 0 the leakage and the throttle draw and nothing is delivered, at
``omega_max`` the rotor delivers and nothing is drawn.

Linearised there, ``K sqrt(P_B) ~ Q* + G (P_B - P*)`` with ``G = Q*/(2 P*)``: a conductance
beside the leakage of Eq. 10, so the closed form holds with ``C_s' = C_s + 2 pi mu G / b`` and a
constant demand ``Q* - G P* = Q*/2``. Its steady state is the operating point exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hydrocreep import dynamics

__all__ = ["ThrottlePoint", "throttle_operating_point"]

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class ThrottlePoint:
    """A throttle's operating point and its linearisation, SI."""

    speed: float              # omega* [rad/s]
    pressure: float           # P* [Pa]
    flow: float               # Q* = K sqrt(P*) [m^3/s]
    leakage_coefficient: float  # C_s' of the linearised closed form [-]
    demand: float             # Q*/2, its constant demand [m^3/s]


def throttle_operating_point(
    a: float, b: float, supply_pressure: float, coefficient: float, viscosity: float, mechanical_loss: float,
    viscous_loss: float, leakage_coefficient: float,
) -> ThrottlePoint:
    """The operating point of a throttle ``K = coefficient`` [m^3/s/Pa^0.5] at port B, and the
    linearised closed form's ``C_s'`` and demand (see the module's docstring)."""
    from hydrocreep.errors import ModelDomainError
    from hydrocreep.roots import brentq

    def pressure(speed: float) -> float:
        return float(dynamics.load_pressure_from_motion(a, b, supply_pressure, speed, 0.0, 0.0, viscosity,
                                                        mechanical_loss, viscous_loss))

    def balance(speed: float) -> float:
        p = pressure(speed)
        return speed * b / TWO_PI - leakage_coefficient * b * p / (TWO_PI * viscosity) - coefficient * math.sqrt(max(p, 0.0))

    viscous = float(dynamics.viscous_friction_torque(a, b, 1.0, viscosity, viscous_loss)) * TWO_PI  # per rad/s
    driving = a * supply_pressure * (1.0 - mechanical_loss)
    top = driving / viscous if viscous > 0 else math.inf
    if not math.isfinite(top):  # no viscous loss: the pressure never falls to 0; bracket by doubling
        top = 1.0
        while balance(top) <= 0.0:
            top *= 2.0
            if top > 1e9:
                raise ModelDomainError("the throttle's operating point lies beyond any rotor speed")
    if balance(top) <= 0.0 or balance(0.0) >= 0.0:
        raise ModelDomainError("the throttle has no operating point with a positive load pressure")
    speed = brentq(balance, 0.0, top, xtol=1e-14, maxiter=200)  # rtol: the default 4 eps
    p = pressure(speed)
    flow = coefficient * math.sqrt(p)
    conductance = flow / (2.0 * p)
    return ThrottlePoint(speed, p, flow, leakage_coefficient + TWO_PI * viscosity * conductance / b, flow / 2.0)

"""The held and resting phases of the exact engine under a first-order supply, in closed form.

Under ``P_A(tau) = P_set - G exp(-r tau)`` (``r = 1/tau_s``, docs/derivations.md, section 25)
everything the supply drives is affine in P_A, so each quantity that was a constant of a phase
gains one exponential at the rate r:

- the rotor's torque while P_B is held at the cavitation floor (a clamp or a cavity),
  ``K(tau) = K - dK exp(-r tau)`` (Eq. 11 and 4 at P_B = floor, ``dK`` its value at P_set less
  its value at the phase's start), so ``J omega' = K(tau) - D omega`` gives
  ``omega = K/D + A exp(-D tau/J) + B exp(-r tau)``, ``B = -dK/(D - J r)``;
- the void, ``V_c = V_0 + Q tau - (b/2 pi) int omega``, the same sum integrated;
- the load pressure at which a resting rotor breaks away (Eq. 12 at rest giving the impulse
  T_s - T_c), ``P_B0(tau) = P_B0 - dP exp(-r tau)``.

Each is an :class:`~hydrocreep.engines.exponential_sums.ExponentialSum`, whose zeros are
bracketed and located exactly; a time constant equal to the rotor's own ``J/D`` would make the
forced response resonant (``t exp(-r t)``), and is refused rather than approximated.
"""

from __future__ import annotations

import math

from hydrocreep.engines.exponential_sums import ExponentialSum
from hydrocreep.errors import ModelDomainError

__all__ = ["first_return", "held_speed", "resonance_error", "void_volume"]

#: Relative nearness of the supply's rate to a rate of the machine at which the closed form is
#: refused as resonant: its amplitude ``1/(D - J r)`` would carry that many digits fewer.
RESONANT = 1e-9


def resonance_error(what: str, time_constant: float) -> ModelDomainError:
    """The refusal of a supply time constant that equals a time constant of the machine.

    Parameters
    ----------
    what
        which of the machine's time constants it meets
    time_constant
        the machine's time constant, [s]

    Returns
    -------
    error : ModelDomainError
        the refusal, in words
    """
    return ModelDomainError(f"the supply's time constant equals {what} ({time_constant:.6g} s): the first-order "
                            "supply's closed form is resonant there; change supply.time_constant by a fraction of a per cent")


def held_speed(start: float, torques: tuple[float, float, float], torque_gap: float, rate: float) -> ExponentialSum:
    """omega(tau) [rad/s] while P_B is held, from ``start`` [rad/s].

    Parameters
    ----------
    start
        omega at the phase's start, [rad/s]
    torques
        ``(K [N*m], D [N*m*s], J [kg*m^2])`` at the set supply pressure
    torque_gap
        ``dK``, K at the set pressure less K at the phase's start, [N*m]
    rate
        ``r = 1/tau_s``, [1/s]

    Returns
    -------
    omega : ExponentialSum
        the speed, [rad/s]
    """
    K, D, J = torques
    if D == 0.0:   # J omega' = K - dK exp(-r tau)
        forced = torque_gap / (J * rate)
        return ExponentialSum((start - forced, K / J), (forced,), (rate,))
    if abs(D - J * rate) <= RESONANT * D:
        raise resonance_error("the rotor's viscous time constant J/D", J / D)
    final, swing = K / D, -torque_gap / (D - J * rate)
    return ExponentialSum((final,), (start - final - swing, swing), (D / J, rate))


def void_volume(speed: ExponentialSum, volume: float, demand: float, per_radian: float) -> ExponentialSum:
    """V_c(tau) [m^3] = ``volume + demand tau - per_radian int_0^tau omega``.

    Parameters
    ----------
    speed
        omega(tau), [rad/s]
    volume
        V_c at the phase's start, [m^3]
    demand
        what port B owes while held (Q_B and the leakage at the floor), [m^3/s]
    per_radian
        b/2pi, [m^3/rad]

    Returns
    -------
    V_c : ExponentialSum
        the void, [m^3]
    """
    return speed.integral().affine(-per_radian, volume, demand)


def first_return(f: ExponentialSum, start: float, slope: float) -> float:
    """The first time after 0 at which ``f`` comes down to 0 from above, searched up to where the
    sign of its leading term holds for certain; inf where it never does, 0 where it starts below
    0 or at 0 falling. ``start`` and ``slope`` are ``f(0)`` and ``f'(0)`` as the phase knows them
    exactly (the sum's own value at 0 carries the rounding of its terms: a void that starts at
    0 may read -1e-22 there).

    Parameters
    ----------
    f
        the function of the phase's time, any unit
    start
        ``f(0)``, in its unit
    slope
        ``f'(0)``, in its unit per second

    Returns
    -------
    time : float
        the time, [s]
    """
    if start < 0.0 or (start == 0.0 and slope <= 0.0):
        return 0.0
    horizon = f.settled_after()
    if not math.isfinite(horizon):
        return math.inf
    return f.first_fall(horizon)

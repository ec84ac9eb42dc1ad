"""Rotor and load-port dynamics while the rotor slides (Eq. 2-22 and the start of Sec. II).

State: rotor speed ``omega`` [rad/s] and load pressure ``P_B`` [Pa]; inputs: supply pressure
``P_A`` [Pa] and load flow ``Q_B`` [m^3/s]; tank pressure ``P_T = 0``. With
``a = |V_A|`` and ``b = |V_B|`` [m^3/rev] the sliding rotor obeys

- Eq. 10, port-B flow:  ``Q_B = omega b/2pi - C_s b P_B/(2 pi mu) - beta V0 dP_B/dt``
- Eq. 12, torque:       ``J domega/dt = [a P_A (1-C_f) - b P_B (1+C_f) - C_d mu omega (a+b)]/2pi``

which combine into the second-order system of Eq. 18,
``omega'' + 2 zeta omega_n omega' + omega_n^2 omega = omega_n^2 omega_0``,
with ``omega_n``, ``zeta`` and ``omega_0`` of Eq. 15-17 (re-derived; they match the paper).

The rotor breaks away when the driving torque ``(a P_A - b P_B)/2pi`` reaches the static
friction ``T_s``; friction then drops to the Coulomb value ``T_c`` (Eq. 4), so the response
starts from ``omega(0) = 0``, ``omega'(0) = (T_s - T_c)/J`` (Eq. 14).

The closed-form speed (:func:`sliding_speed`) corrects the paper's Eq. 20-22: Eq. 20 writes
``omega_0`` where ``omega_n`` and ``omega_d`` belong, and Eq. 21-22 swap the step and impulse
parts. It is written with functions that are analytic in ``zeta``, so it is continuous
through critical damping.

All quantities SI; every function takes scalars or arrays and broadcasts them.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CRITICAL_BAND",
    "breakaway_load_pressure",
    "breakaway_supply_pressure",
    "coulomb_friction_torque",
    "damping_ratio",
    "driving_torque",
    "first_extremum",
    "first_free_zero",
    "free_response_basis",
    "free_response_basis_at",
    "leakage_flow",
    "load_pressure_from_motion",
    "natural_frequency",
    "sliding_acceleration",
    "sliding_rates",
    "sliding_speed",
    "speed_per_flow",
    "steady_load_pressure",
    "steady_speed",
    "theoretical_flow",
    "viscous_friction_torque",
]

TWO_PI = 2.0 * np.pi

FloatArray = NDArray[np.float64]


def _f(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=float)


def coulomb_friction_torque(
    a: ArrayLike, b: ArrayLike, supply_pressure: ArrayLike, load_pressure: ArrayLike,
    mechanical_loss: ArrayLike,
) -> FloatArray:
    """Coulomb friction torque ``T_c = C_f (P_A a + P_B b) / 2pi`` (Eq. 4), [N*m].

    Parameters
    ----------
    a, b
        port displacement magnitudes ``|V_A|``, ``|V_B|``, [m^3/rev]
    supply_pressure, load_pressure
        P_A, P_B, [Pa]
    mechanical_loss
        C_f, mechanical friction torque loss coefficient, [-]

    Returns
    -------
    T_c : FloatArray
        Coulomb friction torque (Eq. 4), [N*m]
    """
    return _f(mechanical_loss) * (_f(supply_pressure) * _f(a) + _f(load_pressure) * _f(b)) / TWO_PI


def driving_torque(a: ArrayLike, b: ArrayLike, supply_pressure: ArrayLike, load_pressure: ArrayLike) -> FloatArray:
    """Torque of the port pressures on the rotor, ``(a P_A - b P_B) / 2pi`` (Eq. 11), [N*m].

    Parameters
    ----------
    a, b
        port displacement magnitudes ``|V_A|``, ``|V_B|`` (Eq. 1), [m^3/rev]
    supply_pressure, load_pressure
        P_A, P_B, [Pa]

    Returns
    -------
    torque : FloatArray
        driving torque of the port pressures (Eq. 11), [N*m]
    """
    return (_f(a) * _f(supply_pressure) - _f(b) * _f(load_pressure)) / TWO_PI


def viscous_friction_torque(
    a: ArrayLike, b: ArrayLike, speed: ArrayLike, viscosity: ArrayLike, viscous_loss: ArrayLike,
) -> FloatArray:
    """Viscous friction torque ``T_d = C_d mu omega (a + b) / 2pi`` (Eq. 5), [N*m].

    Parameters
    ----------
    a, b
        port displacement magnitudes ``|V_A|``, ``|V_B|`` (Eq. 1), [m^3/rev]
    speed
        omega, rotor speed, [rad/s]
    viscosity
        mu, dynamic viscosity, [Pa*s]
    viscous_loss
        C_d, viscous friction loss coefficient, [-]

    Returns
    -------
    T_d : FloatArray
        viscous friction torque (Eq. 5), [N*m]
    """
    return _f(viscous_loss) * _f(viscosity) * _f(speed) * (_f(a) + _f(b)) / TWO_PI


def theoretical_flow(b: ArrayLike, speed: ArrayLike) -> FloatArray:
    """Flow swept by port B, ``Q_Bth = omega b / 2pi`` (Eq. 7), [m^3/s]; ``b`` [m^3/rev],
    ``speed`` [rad/s].

    Parameters
    ----------
    b
        port displacement magnitude ``|V_B|`` (Eq. 1), [m^3/rev]
    speed
        omega, rotor speed, [rad/s]

    Returns
    -------
    Q_Bth : FloatArray
        flow swept by port B (Eq. 7), [m^3/s]
    """
    return _f(speed) * _f(b) / TWO_PI


def leakage_flow(b: ArrayLike, load_pressure: ArrayLike, viscosity: ArrayLike, leakage_coefficient: ArrayLike) -> FloatArray:
    """Laminar leakage of port B, ``Q_S = C_s b P_B / (2pi mu)`` (Eq. 8), [m^3/s]; ``b``
    [m^3/rev], ``load_pressure`` [Pa], ``viscosity`` [Pa*s], ``leakage_coefficient`` C_s [-].

    Parameters
    ----------
    b
        port displacement magnitude ``|V_B|`` (Eq. 1), [m^3/rev]
    load_pressure
        P_B, [Pa]
    viscosity
        mu, dynamic viscosity, [Pa*s]
    leakage_coefficient
        C_s, laminar leakage coefficient, [-]

    Returns
    -------
    Q_S : FloatArray
        leakage flow of port B (Eq. 8), [m^3/s]
    """
    return _f(leakage_coefficient) * _f(b) * _f(load_pressure) / (TWO_PI * _f(viscosity))


def breakaway_supply_pressure(a: ArrayLike, static_friction_torque: ArrayLike) -> FloatArray:
    """Supply pressure at which the resting rotor breaks away with the load port at 0,
    ``2pi T_s / a`` (Eq. 11 = T_s with P_B = 0), [Pa]: :func:`breakaway_load_pressure` is
    positive above it.

    Parameters
    ----------
    a
        port displacement magnitude ``|V_A|`` (Eq. 1), [m^3/rev]
    static_friction_torque
        T_s, [N*m]

    Returns
    -------
    P_A : FloatArray
        supply pressure of breakaway against a load port at 0, [Pa]
    """
    return TWO_PI * _f(static_friction_torque) / _f(a)


def breakaway_load_pressure(
    a: ArrayLike, b: ArrayLike, supply_pressure: ArrayLike, static_friction_torque: ArrayLike,
) -> FloatArray:
    """Load pressure at which the resting rotor breaks away, ``P_B0 = (a P_A - 2pi T_s)/b``, [Pa].

    The driving torque ``(a P_A - b P_B)/2pi`` of Eq. 11 equals the static friction ``T_s``
    there (the start state of Eq. 14). ``P_B0 <= 0`` means the supply alone cannot overcome
    ``T_s``: the rotor never breaks away at that supply pressure.

    Parameters
    ----------
    a, b
        port displacement magnitudes ``|V_A|``, ``|V_B|`` (Eq. 1), [m^3/rev]
    supply_pressure
        P_A, [Pa]
    static_friction_torque
        T_s, [N*m]

    Returns
    -------
    P_B0 : FloatArray
        load pressure at breakaway (Eq. 14), [Pa]
    """
    return TWO_PI * (driving_torque(a, 0.0, supply_pressure, 0.0) - _f(static_friction_torque)) / _f(b)


def breakaway_limit(a: ArrayLike, supply_pressure: ArrayLike, mechanical_loss: ArrayLike,
                    impulse_torque: ArrayLike, b: ArrayLike = 0.0, floor: ArrayLike = 0.0) -> FloatArray:
    """The breakaway margin: the factor on the breakaway impulse ``T_s - T_c`` at which the start
    pressure falls to the cavitation floor ``P_f`` (0 without a back pressure),
    ``[a P_A (1 - C_f) - b P_f (1 + C_f)] / (2pi (T_s - T_c))`` [-] (Eq. 12 at rest,
    ``J omega' = k (T_s - T_c)`` with ``omega = 0``, ``P_B = P_f``); a rotor whose impulse is that
    many times larger cannot break away at all. ``a``, ``b`` [m^3/rev] (with discrete pistons,
    2 pi times the displacement per radian of those facing each port), ``supply_pressure`` and
    ``floor`` [Pa] relative to the tank (docs/derivations.md, section 24), ``impulse_torque`` [N*m].

    Parameters
    ----------
    a
        port displacement magnitude ``|V_A|`` (Eq. 1), [m^3/rev]
    supply_pressure
        P_A relative to the tank, [Pa]
    mechanical_loss
        C_f, mechanical friction torque loss coefficient, [-]
    impulse_torque
        breakaway impulse ``T_s - T_c``, [N*m]
    b
        port displacement magnitude ``|V_B|`` (Eq. 1), [m^3/rev]
    floor
        P_f, cavitation floor of the load pressure relative to the tank, [Pa]

    Returns
    -------
    limit : FloatArray
        breakaway margin, the factor on the impulse ``T_s - T_c``, [-]
    """
    held = driving_torque(a, 0.0, supply_pressure, 0.0) * (1.0 - _f(mechanical_loss))
    return (held - _f(b) * _f(floor) * (1.0 + _f(mechanical_loss)) / TWO_PI) / _f(impulse_torque)


def _stiffness_numerator(
    a: FloatArray, b: FloatArray, mechanical_loss: FloatArray, viscous_loss: FloatArray,
    leakage_coefficient: FloatArray,
) -> FloatArray:
    """``b^2 (1 + C_f) + C_d C_s (a + b) b``, the numerator of omega_n^2 in Eq. 15, [m^6]."""
    return b * b * (1.0 + mechanical_loss) + viscous_loss * leakage_coefficient * (a + b) * b


def natural_frequency(
    a: ArrayLike, b: ArrayLike, rotor_inertia: ArrayLike, compressibility: ArrayLike,
    fluid_volume: ArrayLike, mechanical_loss: ArrayLike, viscous_loss: ArrayLike,
    leakage_coefficient: ArrayLike,
) -> FloatArray:
    """Undamped natural frequency ``omega_n`` (Eq. 15), [rad/s].

    .. math:: \\omega_n^2 = \\frac{b^2 (1 + C_f) + C_d C_s (a + b) b}{4 \\pi^2 J \\beta V_0}

    Parameters
    ----------
    a, b
        ``|V_A|``, ``|V_B|``, [m^3/rev]
    rotor_inertia
        J, [kg*m^2]
    compressibility
        beta, oil compressibility (inverse bulk modulus), [1/Pa]
    fluid_volume
        V0, oil volume between the transformer and the load, [m^3]
    mechanical_loss, viscous_loss, leakage_coefficient
        C_f, C_d, C_s, [-]

    Returns
    -------
    omega_n : FloatArray
        undamped natural frequency (Eq. 15), [rad/s]
    """
    a, b = _f(a), _f(b)
    numerator = _stiffness_numerator(
        a, b, _f(mechanical_loss), _f(viscous_loss), _f(leakage_coefficient)
    )
    return np.sqrt(numerator / (TWO_PI**2 * _f(rotor_inertia) * _f(compressibility) * _f(fluid_volume)))


def damping_ratio(
    a: ArrayLike, b: ArrayLike, rotor_inertia: ArrayLike, compressibility: ArrayLike,
    fluid_volume: ArrayLike, viscosity: ArrayLike, mechanical_loss: ArrayLike,
    viscous_loss: ArrayLike, leakage_coefficient: ArrayLike,
) -> FloatArray:
    """Damping ratio ``zeta`` (Eq. 16), [-].

    .. math:: 2 \\zeta \\omega_n = \\frac{C_s b}{2 \\pi \\mu \\beta V_0}
              + \\frac{C_d \\mu (a + b)}{2 \\pi J}

    The first term is the damping by leakage through port B, the second by viscous friction.
    Parameters as in :func:`natural_frequency`, plus ``viscosity`` mu, [Pa*s].

    Parameters
    ----------
    a, b
        ``|V_A|``, ``|V_B|``, [m^3/rev]
    rotor_inertia
        J, [kg*m^2]
    compressibility
        beta, oil compressibility (inverse bulk modulus), [1/Pa]
    fluid_volume
        V0, oil volume between the transformer and the load, [m^3]
    viscosity
        mu, dynamic viscosity, [Pa*s]
    mechanical_loss, viscous_loss, leakage_coefficient
        C_f, C_d, C_s, [-]

    Returns
    -------
    zeta : FloatArray
        damping ratio (Eq. 16), [-]
    """
    a, b, J, mu = _f(a), _f(b), _f(rotor_inertia), _f(viscosity)
    beta_V0 = _f(compressibility) * _f(fluid_volume)
    omega_n = natural_frequency(
        a, b, J, compressibility, fluid_volume, mechanical_loss, viscous_loss, leakage_coefficient
    )
    two_zeta_omega_n = (
        _f(leakage_coefficient) * b / (TWO_PI * mu * beta_V0)
        + viscous_friction_torque(a, b, 1.0, mu, viscous_loss) / J
    )
    return two_zeta_omega_n / (2.0 * omega_n)


def steady_speed(
    a: ArrayLike, b: ArrayLike, supply_pressure: ArrayLike, load_flow: ArrayLike,
    viscosity: ArrayLike, mechanical_loss: ArrayLike, viscous_loss: ArrayLike,
    leakage_coefficient: ArrayLike,
) -> FloatArray:
    """Steady rotor speed ``omega_0`` (Eq. 17), [rad/s].

    Setting the derivatives in Eq. 10 and 12 to zero and eliminating ``P_B``:

    .. math:: \\omega_0 = \\frac{2\\pi (1 + C_f) Q_B + a P_A (1 - C_f) C_s / \\mu}
                                {b (1 + C_f) + C_d C_s (a + b)}

    which is Eq. 17 with the common factor ``1/(4 pi^2 J beta V0)`` cancelled (the steady
    speed depends on neither inertia nor compressibility).

    Parameters
    ----------
    a, b
        ``|V_A|``, ``|V_B|``, [m^3/rev]
    supply_pressure
        P_A, [Pa]
    load_flow
        Q_B, flow drawn by the load at port B, [m^3/s]
    viscosity
        mu, dynamic viscosity, [Pa*s]
    mechanical_loss, viscous_loss, leakage_coefficient
        C_f, C_d, C_s, [-]

    Returns
    -------
    omega_0 : FloatArray
        steady rotor speed (Eq. 17), [rad/s]
    """
    a, b, C_f, C_s = _f(a), _f(b), _f(mechanical_loss), _f(leakage_coefficient)
    numerator = TWO_PI * (1.0 + C_f) * _f(load_flow) + a * _f(supply_pressure) * (1.0 - C_f) * C_s / _f(viscosity)
    return numerator / (b * (1.0 + C_f) + _f(viscous_loss) * C_s * (a + b))


def speed_per_flow(a: ArrayLike, b: ArrayLike, mechanical_loss: ArrayLike, viscous_loss: ArrayLike,
                   leakage_coefficient: ArrayLike) -> FloatArray:
    """``d omega_0 / d Q_B`` of Eq. 17, [rad/m^3]: the steady speed is affine in the demand, with
    this slope ``2 pi (1 + C_f) / (b (1 + C_f) + C_d C_s (a + b))``, its coefficient of Q_B.

    Parameters
    ----------
    a, b
        ``|V_A|``, ``|V_B|``, [m^3/rev]
    mechanical_loss, viscous_loss, leakage_coefficient
        C_f, C_d, C_s, [-]

    Returns
    -------
    slope : FloatArray
        d omega_0 / d Q_B, [rad/m^3]
    """
    a, b, C_f = _f(a), _f(b), _f(mechanical_loss)
    return TWO_PI * (1.0 + C_f) / (b * (1.0 + C_f) + _f(viscous_loss) * _f(leakage_coefficient) * (a + b))


def load_pressure_from_motion(
    a: ArrayLike, b: ArrayLike, supply_pressure: ArrayLike, speed: ArrayLike,
    acceleration: ArrayLike, rotor_inertia: ArrayLike, viscosity: ArrayLike,
    mechanical_loss: ArrayLike, viscous_loss: ArrayLike,
) -> FloatArray:
    """Load pressure ``P_B`` that gives the sliding rotor its acceleration (Eq. 12 solved), [Pa].

    .. math:: P_B = \\frac{a P_A (1 - C_f) - C_d \\mu (a + b) \\omega - 2\\pi J \\dot\\omega}{b (1 + C_f)}

    Parameters
    ----------
    a, b
        ``|V_A|``, ``|V_B|``, [m^3/rev]
    supply_pressure
        P_A, [Pa]
    speed
        omega, rotor speed, [rad/s]
    acceleration
        omega', rotor acceleration, [rad/s^2]
    rotor_inertia
        J, [kg*m^2]
    viscosity
        mu, dynamic viscosity, [Pa*s]
    mechanical_loss, viscous_loss
        C_f, C_d, [-]

    Returns
    -------
    P_B : FloatArray
        load pressure (Eq. 12), [Pa]
    """
    a, b, C_f = _f(a), _f(b), _f(mechanical_loss)
    driving = a * _f(supply_pressure) * (1.0 - C_f)
    viscous = TWO_PI * viscous_friction_torque(a, b, speed, viscosity, viscous_loss)
    inertial = TWO_PI * _f(rotor_inertia) * _f(acceleration)
    return (driving - viscous - inertial) / (b * (1.0 + C_f))


def steady_load_pressure(
    a: ArrayLike, b: ArrayLike, supply_pressure: ArrayLike, steady_speed: ArrayLike,
    viscosity: ArrayLike, mechanical_loss: ArrayLike, viscous_loss: ArrayLike,
) -> FloatArray:
    """Load pressure at the steady speed ``omega_0`` (Eq. 12 with ``omega' = 0``), [Pa].

    Parameters
    ----------
    a, b
        ``|V_A|``, ``|V_B|``, [m^3/rev]
    supply_pressure
        P_A, [Pa]
    steady_speed
        omega_0 (Eq. 17), [rad/s]
    viscosity
        mu, dynamic viscosity, [Pa*s]
    mechanical_loss, viscous_loss
        C_f, C_d, [-]

    Returns
    -------
    P_B : FloatArray
        load pressure at the steady speed (Eq. 12), [Pa]
    """
    return load_pressure_from_motion(
        a, b, supply_pressure, steady_speed, 0.0, 0.0, viscosity, mechanical_loss, viscous_loss
    )


# At and above critical damping (q >= 0), below q t^2 < _SERIES_LIMIT, the even-power series of
# cosh(sqrt(p)) and sinh(sqrt(p))/sqrt(p) are used: 12 terms leave a truncation error below
# 0.5^12/24! ~ 4e-28, and they avoid the 0/0 at q = 0 and the cancellation of (slow - fast)/root
# just above it. Below critical damping (q < 0) the trigonometric form has neither (omega_d > 0,
# sin and cos accurate at any argument): against 40-digit values on 11,631 draws with
# |q t^2| < 0.5 and zeta up to 1 - 1e-15 it is within 3.5e-16 where the series is within 4.3e-16,
# and numpy evaluates it in 5 calls where the series takes 60.
_SERIES_LIMIT = 0.5
_SERIES_TERMS = 12
_FACTORIAL_EVEN = [float(math.factorial(2 * k)) for k in range(_SERIES_TERMS)]
_FACTORIAL_ODD = [float(math.factorial(2 * k + 1)) for k in range(_SERIES_TERMS)]


def _critical_series(p: Any) -> tuple[Any, Any]:
    """``C(p) = sum p^k/(2k)!`` and ``S(p) = sum p^k/(2k+1)!`` (entire in p), for a float or
    an array."""
    cosine_like = p * 0.0
    sine_like = p * 0.0
    term = p * 0.0 + 1.0
    for k in range(_SERIES_TERMS):
        cosine_like += term / _FACTORIAL_EVEN[k]
        sine_like += term / _FACTORIAL_ODD[k]
        term = term * p
    return cosine_like, sine_like


# The three forms of the basis, each written once for floats (with ``math``) and for arrays
# (with ``numpy``): the root finder of the exact engine evaluates one time at a time, where
# numpy's per-call overhead would cost it 10x.
def _basis_near_critical(t: Any, p: Any, decay: Any) -> tuple[Any, Any]:
    c, s = _critical_series(p)
    return decay * c, decay * t * s


def _basis_underdamped(t: Any, q: Any, decay: Any, m: Any) -> tuple[Any, Any]:
    omega_d = m.sqrt(-q)
    return decay * m.cos(omega_d * t), decay * m.sin(omega_d * t) / omega_d


def _basis_overdamped(t: Any, omega_n: Any, zeta: Any, q: Any, m: Any) -> tuple[Any, Any]:
    root = m.sqrt(q)
    # r1 = -zeta wn + root = -wn / (zeta + sqrt(zeta^2 - 1)) without cancellation
    slow = m.exp(-omega_n / (zeta + m.sqrt(zeta * zeta - 1.0)) * t)
    fast = m.exp(-(zeta * omega_n + root) * t)
    return 0.5 * (slow + fast), 0.5 * (slow - fast) / root


def free_response_basis_at(t: float, omega_n: float, zeta: float) -> tuple[float, float]:
    """:func:`free_response_basis` for one time and one system, in plain floats.

    Parameters
    ----------
    t
        time, [s]
    omega_n
        natural frequency (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    EC : float
        ``E C``, [-]
    ES : float
        ``E S``, [s]
    """
    q = (zeta * zeta - 1.0) * omega_n * omega_n
    p = q * t * t
    if q < 0.0:
        return _basis_underdamped(t, q, math.exp(-zeta * omega_n * t), math)
    if p < _SERIES_LIMIT:
        return _basis_near_critical(t, p, math.exp(-zeta * omega_n * t))
    return _basis_overdamped(t, omega_n, zeta, q, math)


def free_response_basis(
    t: FloatArray, omega_n: FloatArray, zeta: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """``E C`` and ``E S`` for the free response ``x = E [x0 C + (v0 + zeta omega_n x0) S]``.

    ``E = exp(-zeta omega_n t)``; with ``q = (zeta^2 - 1) omega_n^2``:
    ``C = cosh(sqrt(q) t)``, ``S = sinh(sqrt(q) t)/sqrt(q)`` (cos and sin/omega_d when q < 0).
    Both are entire functions of ``q t^2``, so the result is smooth through ``zeta = 1``.
    The overdamped branch is written with decaying exponentials only, so it cannot overflow.

    Parameters
    ----------
    t
        time, [s]
    omega_n
        natural frequency (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    EC : FloatArray
        ``E C``, [-]; of the broadcast shape of the inputs
    ES : FloatArray
        ``E S``, [s]; of the broadcast shape of the inputs
    """
    q = (zeta * zeta - 1.0) * omega_n * omega_n
    p = q * t * t
    decay = np.exp(-zeta * omega_n * t)
    under = q < 0
    near = ~under & (p < _SERIES_LIMIT)
    if under.all():   # the common case, without the masked copies (the same values)
        return _basis_underdamped(t, q, decay, np)
    E_C = np.empty(np.broadcast(t, omega_n, zeta).shape)
    E_S = np.empty_like(E_C)
    t, omega_n, zeta, q, p, decay, near, under = np.broadcast_arrays(t, omega_n, zeta, q, p, decay, near, under)
    if near.any():
        E_C[near], E_S[near] = _basis_near_critical(t[near], p[near], decay[near])
    if under.any():
        E_C[under], E_S[under] = _basis_underdamped(t[under], q[under], decay[under], np)
    over = ~near & (q > 0)
    if over.any():
        E_C[over], E_S[over] = _basis_overdamped(t[over], omega_n[over], zeta[over], q[over], np)
    return E_C, E_S


def sliding_speed(
    t: ArrayLike, omega_n: ArrayLike, zeta: ArrayLike, steady_speed: ArrayLike,
    initial_acceleration: ArrayLike, initial_speed: ArrayLike = 0.0,
) -> FloatArray:
    """Closed-form rotor speed ``omega(t)`` of Eq. 18 from the start state, [rad/s].

    With ``x = omega - omega_0``, ``x(0) = omega(0) - omega_0`` and ``x'(0) = s0``:

    - ``zeta < 1``: ``x = e^(-zeta wn t) [x0 cos(wd t) + (s0 + zeta wn x0)/wd sin(wd t)]``,
      ``wd = wn sqrt(1 - zeta^2)``
    - ``zeta = 1``: ``x = e^(-wn t) [x0 + (s0 + wn x0) t]``
    - ``zeta > 1``: ``x = C1 e^(r1 t) + (x0 - C1) e^(r2 t)``,
      ``r1,2 = -wn (zeta -/+ sqrt(zeta^2 - 1))``, ``C1 = (s0 - r2 x0)/(r1 - r2)``

    (corrected Eq. 20-22), evaluated in one form continuous in zeta.

    Parameters
    ----------
    t
        time since breakaway, [s]
    omega_n
        natural frequency (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]
    steady_speed
        omega_0 (Eq. 17), [rad/s]
    initial_acceleration
        s0, ``(T_s - T_c)/J`` at breakaway (Eq. 14), [rad/s^2]
    initial_speed
        omega(0), [rad/s]; 0 at breakaway

    Returns
    -------
    omega : FloatArray
        rotor speed at ``t`` (Eq. 18, corrected Eq. 20-22), [rad/s]
    """
    omega_n, zeta, omega_0 = _f(omega_n), _f(zeta), _f(steady_speed)
    x0 = _f(initial_speed) - omega_0
    E_C, E_S = free_response_basis(_f(t), omega_n, zeta)
    return omega_0 + x0 * E_C + (_f(initial_acceleration) + zeta * omega_n * x0) * E_S


def sliding_acceleration(
    t: ArrayLike, omega_n: ArrayLike, zeta: ArrayLike, steady_speed: ArrayLike,
    initial_acceleration: ArrayLike, initial_speed: ArrayLike = 0.0,
) -> FloatArray:
    """Rotor acceleration ``omega'(t)`` of the closed form :func:`sliding_speed`, [rad/s^2].

    ``x' = x'(t)`` is itself a free response with ``x'(0) = s0`` and
    ``x''(0) = -2 zeta wn s0 - wn^2 x0`` (from Eq. 18).

    Parameters
    ----------
    t
        time since breakaway, [s]
    omega_n
        natural frequency (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]
    steady_speed
        omega_0 (Eq. 17), [rad/s]
    initial_acceleration
        s0, ``(T_s - T_c)/J`` at breakaway (Eq. 14), [rad/s^2]
    initial_speed
        omega(0), [rad/s]; 0 at breakaway

    Returns
    -------
    acceleration : FloatArray
        omega', rotor acceleration at ``t``, [rad/s^2]
    """
    omega_n, zeta, omega_0 = _f(omega_n), _f(zeta), _f(steady_speed)
    x0 = _f(initial_speed) - omega_0
    s0 = _f(initial_acceleration)
    jerk0 = -2.0 * zeta * omega_n * s0 - omega_n * omega_n * x0
    E_C, E_S = free_response_basis(_f(t), omega_n, zeta)
    return s0 * E_C + (jerk0 + zeta * omega_n * s0) * E_S


def sliding_rates(
    speed: ArrayLike, load_pressure: ArrayLike, a: ArrayLike, b: ArrayLike,
    supply_pressure: ArrayLike, load_flow: ArrayLike, rotor_inertia: ArrayLike,
    compressibility: ArrayLike, fluid_volume: ArrayLike, viscosity: ArrayLike,
    mechanical_loss: ArrayLike, viscous_loss: ArrayLike, leakage_coefficient: ArrayLike,
) -> tuple[FloatArray, FloatArray]:
    """Right-hand side ``(domega/dt, dP_B/dt)`` of Eq. 12 and Eq. 10 while sliding.

    Returns rotor acceleration [rad/s^2] and load-pressure rate [Pa/s].

    Parameters
    ----------
    speed
        omega, rotor speed, [rad/s]
    load_pressure
        P_B, [Pa]
    a, b
        ``|V_A|``, ``|V_B|``, [m^3/rev]
    supply_pressure
        P_A, [Pa]
    load_flow
        Q_B, [m^3/s]
    rotor_inertia
        J, [kg*m^2]
    compressibility
        beta, [1/Pa]
    fluid_volume
        V0, [m^3]
    viscosity
        mu, [Pa*s]
    mechanical_loss, viscous_loss, leakage_coefficient
        C_f, C_d, C_s, [-]

    Returns
    -------
    acceleration : FloatArray
        omega', rotor acceleration (Eq. 12), [rad/s^2]
    pressure_rate : FloatArray
        P_B', load-pressure rate (Eq. 10), [Pa/s]
    """
    a, b, omega, P_B = _f(a), _f(b), _f(speed), _f(load_pressure)
    C_f, mu = _f(mechanical_loss), _f(viscosity)
    torque = (
        a * _f(supply_pressure) * (1.0 - C_f)
        - b * P_B * (1.0 + C_f)
        - _f(viscous_loss) * mu * omega * (a + b)
    ) / TWO_PI
    acceleration = torque / _f(rotor_inertia)
    delivered = omega * b / TWO_PI - _f(leakage_coefficient) * b * P_B / (TWO_PI * mu)
    pressure_rate = (delivered - _f(load_flow)) / (_f(compressibility) * _f(fluid_volume))
    return acceleration, pressure_rate


#: Below |zeta^2 - 1| of this, zero crossings use the critically damped form.
CRITICAL_BAND = 1e-9


def _first_zero_underdamped(g0: FloatArray, g1: FloatArray, wn: FloatArray,
                            z: FloatArray) -> tuple[FloatArray, FloatArray]:
    """:func:`first_free_zero` where zeta < 1: ``phi = (atan2(B, y0) + pi/2) mod pi`` in (0, pi]."""
    wd = wn * np.sqrt((1.0 - z) * (1.0 + z))
    phase = np.mod(np.arctan2((g1 + z * wn * g0) / wd, g0) + np.pi / 2, np.pi)
    phase = np.where(phase <= 0.0, phase + np.pi, phase)
    return phase / wd, np.pi / wd


def first_free_zero(
    value: ArrayLike, rate: ArrayLike, omega_n: ArrayLike, zeta: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """First time t > 0 [s] at which a free response of Eq. 18 with ``y(0) = value``,
    ``y'(0) = rate`` vanishes, and the spacing [s] of its later zeros (``pi/omega_d`` when
    underdamped); ``inf`` where there is none.

    - ``zeta < 1``: ``y = e^{-sigma t} (y0 cos phi + B sin phi)``, ``phi = omega_d t``,
      ``B = (y1 + sigma y0)/omega_d``: the zeros are at ``phi = (atan2(B, y0) + pi/2) mod pi``,
      taken in ``(0, pi]``, and every ``pi`` after;
    - ``zeta = 1`` (within :data:`CRITICAL_BAND`): ``y = e^{-omega_n t} (y0 + (y1 + omega_n y0) t)``;
    - ``zeta > 1``: ``y = c1 e^{r1 t} + c2 e^{r2 t}`` vanishes once, where ``e^{(r1 - r2) t} = -c2/c1``.

    Parameters
    ----------
    value
        y(0), in the response's unit
    rate
        y'(0), in the response's unit per second
    omega_n
        natural frequency (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    t : FloatArray
        first zero after 0, [s]; inf where there is none
    spacing : FloatArray
        time between later zeros, [s]; inf where there are none
    """
    shape = np.broadcast_shapes(*(np.shape(x) for x in (value, rate, omega_n, zeta)))
    g0, g1, wn, z = (np.broadcast_to(np.asarray(x, dtype=float), shape).ravel() for x in (value, rate, omega_n, zeta))
    time = np.full(g0.shape, np.inf)
    spacing = np.full(g0.shape, np.inf)
    near_critical = np.abs(z * z - 1.0) < CRITICAL_BAND
    under = (z < 1.0) & ~near_critical
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if under.all():   # the common case, without the masked copies (the same values)
            first, step = _first_zero_underdamped(g0, g1, wn, z)
            return first.reshape(shape), step.reshape(shape)
        if under.any():
            time[under], spacing[under] = _first_zero_underdamped(g0[under], g1[under], wn[under], z[under])
        if near_critical.any():
            slope = g1[near_critical] + wn[near_critical] * g0[near_critical]
            t = -g0[near_critical] / slope
            time[near_critical] = np.where(t > 0, t, np.inf)
        over = ~under & ~near_critical
        if over.any():
            zo, wo = z[over], wn[over]
            root = np.sqrt(zo * zo - 1.0)
            r1, r2 = -wo / (zo + root), -wo * (zo + root)
            c1 = (g1[over] - r2 * g0[over]) / (r1 - r2)
            ratio = -(g0[over] - c1) / c1
            time[over] = np.where(ratio > 1.0, np.log(ratio) / (r1 - r2), np.inf)
    return time.reshape(shape), spacing.reshape(shape)


def first_extremum(
    value: ArrayLike, rate: ArrayLike, omega_n: ArrayLike, zeta: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Time [s] and value of the first extremum (t > 0) of a free response of Eq. 18 with
    ``y(0) = value``, ``y'(0) = rate``; ``(inf, NaN)`` where there is none (an overdamped
    response may have none).

    The extremum is the first zero of ``y'`` (:func:`first_free_zero`), itself a free response
    with ``y'(0) = rate`` and ``y''(0) = -2 zeta omega_n rate - omega_n^2 value``; y there from
    :func:`sliding_speed`.

    Parameters
    ----------
    value
        y(0), in the response's unit
    rate
        y'(0), in the response's unit per second
    omega_n
        natural frequency (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    t : FloatArray
        time of the first extremum after 0, [s]; inf where there is none
    y : FloatArray
        the response there, in its unit; NaN where there is none
    """
    value, rate, omega_n, zeta = (np.asarray(x, dtype=float) for x in (value, rate, omega_n, zeta))
    second = -2.0 * zeta * omega_n * rate - omega_n * omega_n * value
    time, _ = first_free_zero(rate, second, omega_n, zeta)
    shape = time.shape
    t, wn, z, y0, y1 = (np.broadcast_to(x, shape).ravel() for x in (time, omega_n, zeta, value, rate))
    extremum = np.full(t.shape, np.nan)
    finite = np.isfinite(t)
    if finite.any():
        extremum[finite] = sliding_speed(t[finite], wn[finite], z[finite], 0.0, y1[finite], y0[finite])
    return time, extremum.reshape(shape)

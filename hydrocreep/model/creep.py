"""Creep criterion of Sec. IV: creep index, critical line, lowest stable speed and flow.

From the start state of Eq. 14 the underdamped speed (``0 < zeta < 1``) overshoots and swings
back; the rotor creeps when the first trough reaches zero (Eq. 23). In terms of the creep
index ``Z = J omega_n omega_0 / (T_s - T_c)`` (Eq. 25) the trough is

    omega_min / omega_0 = 1 - exp(-F(Z, zeta)),
    F = ln Z - ln sqrt(1 - 2 zeta Z + Z^2) + zeta (phi_1 + pi) / sqrt(1 - zeta^2),

with ``phi_1 = atan2(sqrt(1 - zeta^2), zeta - Z)`` the phase ``omega_d t`` of the first peak.
(``phi_1`` equals the paper's ``alpha + theta`` of Eq. 29; written with ``atan2`` it keeps its
quadrant when ``zeta Z > 1``, where the paper's ``tan(theta)`` form does not.) The critical line
``Z0(zeta)`` of Eq. 33 / Fig. 8 is the root of ``F(Z0, zeta) = 0``; since
``dF/d(ln Z) = 1/(1 - 2 zeta Z + Z^2) > 0`` the root is unique and the rotor creeps iff
``Z < Z0(zeta)``.

All quantities SI; functions take scalars or arrays and broadcast them.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CriticalLine",
    "creep_index",
    "creep_threshold",
    "critical_line",
    "first_trough_time",
    "log_creep_threshold",
    "lowest_stable_flow",
    "lowest_stable_speed",
    "trough_speed_ratio",
]

FloatArray = NDArray[np.float64]

TWO_PI = 2.0 * np.pi

# Halley's iteration in ln Z converges cubically: once a step is below 1e-6 (relative) the
# error left is of order (1e-6)^3, far below the rounding level of F, so iteration stops there.
_STEP_TOLERANCE = 1e-6
_MAX_ITERATIONS = 60
# Every solve starts from the tabulated solution (built once per process, ~10 ms), whatever
# the size of the array: a start that depended on the batch size changed the last digits of a
# point with the company it was judged in. (From the table, 1.7x faster than from the
# asymptotes for 10^6 points.)
_TABLE_LIMIT = 36.0     # |logit(zeta)| covered: zeta in (2.3e-16, 1 - 2.3e-16)
_TABLE_NODES = 36_001


def creep_index(
    rotor_inertia: ArrayLike, natural_frequency: ArrayLike, steady_speed: ArrayLike,
    static_friction_torque: ArrayLike, coulomb_friction_torque: ArrayLike,
) -> FloatArray:
    """Creep index ``Z = J omega_n omega_0 / (T_s - T_c)`` (Eq. 25), [-].

    Parameters
    ----------
    rotor_inertia
        J, [kg*m^2]
    natural_frequency
        omega_n (Eq. 15), [rad/s]
    steady_speed
        omega_0 (Eq. 17), [rad/s]
    static_friction_torque, coulomb_friction_torque
        T_s, T_c, [N*m]

    Returns
    -------
    Z : FloatArray
        creep index (Eq. 25), [-]
    """
    impulse = np.asarray(static_friction_torque, dtype=float) - np.asarray(
        coulomb_friction_torque, dtype=float
    )
    index: FloatArray = (
        np.asarray(rotor_inertia, dtype=float)
        * np.asarray(natural_frequency, dtype=float)
        * np.asarray(steady_speed, dtype=float)
        / impulse
    )
    return index


def _sqrt_one_minus_square(zeta: FloatArray) -> FloatArray:
    """``sqrt(1 - zeta^2)`` without the cancellation of ``1 - zeta**2`` near 1."""
    return np.sqrt((1.0 - zeta) * (1.0 + zeta))


def _trough_exponent(
    log_z: FloatArray, zeta: FloatArray, root: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``F(Z, zeta)`` and its first two derivatives in ``ln Z`` at ``Z = exp(log_z)``.

    ``dF/d(ln Z) = 1/D^2`` and ``d^2F/d(ln Z)^2 = -2 Z (Z - zeta)/D^4`` with
    ``D^2 = 1 - 2 zeta Z + Z^2``.

    ``root`` is ``sqrt(1 - zeta^2)``. Everything is written in ``y = exp(-|ln Z|) <= 1``,
    i.e. ``Z`` below 1 and ``1/Z`` above, so that ``ln(Z / sqrt(1 - 2 zeta Z + Z^2))`` is a
    ``log1p`` of a small quantity on both sides and nothing overflows for any ``ln Z``:

    - ``Z < 1``:  ``ln(Z/D) = ln Z - log1p(Z (Z - 2 zeta))/2``
    - ``Z >= 1``: ``ln(Z/D) = -log1p(y (y - 2 zeta))/2`` with ``y = 1/Z``

    and ``phi_1 = atan2(s m, zeta m - Z m)`` with ``m = min(1, 1/Z)``.
    """
    below = log_z < 0.0
    y = np.exp(-np.abs(log_z))
    quadratic = 1.0 + y * (y - 2.0 * zeta)           # D^2 / max(1, Z)^2
    log_ratio = np.minimum(log_z, 0.0) - 0.5 * np.log1p(y * (y - 2.0 * zeta))
    scale = np.where(below, 1.0, y)                  # m = min(1, 1/Z)
    scaled_z = np.where(below, y, 1.0)               # Z m
    phase = np.arctan2(root * scale, zeta * scale - scaled_z) + np.pi
    slope = scale * scale / quadratic
    curvature = -2.0 * slope * scaled_z * (scaled_z - zeta * scale) / quadratic
    return log_ratio + zeta * phase / root, slope, curvature


def log_creep_threshold(zeta: ArrayLike) -> FloatArray:
    """Natural logarithm of the creep threshold ``Z0(zeta)`` (Eq. 33), [-].

    Solves ``F(Z0, zeta) = 0`` by Halley's method in ``ln Z``, vectorised over ``zeta``
    and safeguarded by the bracket

        s exp(-2 pi zeta / s) <= Z0 <= 1 / (2 zeta),    s = sqrt(1 - zeta^2),

    (at the upper end ``Z = sqrt(1 - 2 zeta Z + Z^2)``, so ``F > 0``; at the lower end
    ``F <= zeta (phi_1 - pi)/s < 0``). Starting guesses come from the asymptotes
    ``Z0 ~ (4 pi zeta / s)^(-1/2)`` for small zeta and ``ln Z0 ~ -zeta (pi + acos zeta)/s``
    (the root of F for ``Z -> 0``) where the table of the solution itself
    (:func:`_guess_table`) does not reach, and from the table elsewhere, which leaves one or
    two iterations. Each point stops iterating when its own step is small, so its result
    does not depend on the other points of the array (bit-identical however it is batched). The result is
    accurate to the rounding of F, about ``2e-16 (1 + |ln Z0|)`` absolute, which is the
    relative accuracy of ``Z0``.

    Returns ``+inf`` for ``zeta <= 0`` (no stable running, Sec. IV.A), ``-inf`` for
    ``zeta >= 1`` (creep impossible) and NaN for NaN. Prefer this over
    :func:`creep_threshold` near ``zeta = 1``, where ``Z0`` underflows: ``ln Z0 < -745``
    for ``zeta > 1 - 9e-6``.

    Parameters
    ----------
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    log_Z0 : FloatArray
        ``ln Z0``, natural logarithm of the creep threshold (Eq. 33), [-]; of the shape of ``zeta``
    """
    zeta = np.asarray(zeta, dtype=float)
    inside = (zeta > 0.0) & (zeta < 1.0)
    if inside.all():
        result = _solve_critical_line(zeta.ravel(), use_table=True).reshape(zeta.shape)
    else:
        result = np.where(zeta <= 0.0, np.inf, np.where(zeta >= 1.0, -np.inf, np.nan))
        if inside.any():
            result[inside] = _solve_critical_line(zeta[inside], use_table=True)
    return result[()] if result.ndim == 0 else result


def _asymptotic_guess(z: FloatArray, s: FloatArray) -> FloatArray:
    return np.where(z < 0.2, -0.5 * np.log(2.0 * TWO_PI * z / s), -z * (np.pi + np.arctan2(s, z)) / s)


def _logit(z: FloatArray) -> FloatArray:
    return np.log(z) - np.log1p(-z)


@functools.cache
def _guess_table() -> FloatArray:
    """``s ln Z0`` on a uniform grid of ``x = logit(zeta)`` over ``[-L, L]``. It is smooth in
    x (it tends to ``-(ln 4 pi zeta)/2`` for zeta -> 0 and to ``-zeta (pi + acos zeta)`` for
    zeta -> 1), so linear interpolation is good to ~1e-7 of ln Z0."""
    x = np.linspace(-_TABLE_LIMIT, _TABLE_LIMIT, _TABLE_NODES)
    z = 1.0 / (1.0 + np.exp(-x))
    return _sqrt_one_minus_square(z) * _solve_critical_line(z, use_table=False)


def _solve_critical_line(z: FloatArray, use_table: bool) -> FloatArray:
    """ln Z0 for ``0 < z < 1`` (a 1-D array)."""
    s = _sqrt_one_minus_square(z)
    lower = np.log(s) - TWO_PI * z / s
    upper = -np.log(2.0 * z)
    if use_table:
        x = _logit(z)
        values = _guess_table()
        covered = np.abs(x) < _TABLE_LIMIT
        # linear interpolation on the uniform grid, indexed directly (np.interp bisects)
        position = (np.clip(x, -_TABLE_LIMIT, _TABLE_LIMIT) + _TABLE_LIMIT) * ((_TABLE_NODES - 1) / (2 * _TABLE_LIMIT))
        index = np.minimum(position.astype(np.intp), _TABLE_NODES - 2)
        fraction = position - index
        tabulated = (values[index] * (1.0 - fraction) + values[index + 1] * fraction) / s
        guess = tabulated if covered.all() else np.where(covered, tabulated, _asymptotic_guess(z, s))
    else:
        guess = _asymptotic_guess(z, s)
    u = np.clip(guess, lower, upper)
    done = np.zeros(u.shape, dtype=bool)
    for _ in range(_MAX_ITERATIONS):
        F, slope, curvature = _trough_exponent(u, z, s)
        lower = np.where(F < 0.0, u, lower)
        upper = np.where(F > 0.0, u, upper)
        newton = F / slope
        candidate = u - newton / (1.0 - 0.5 * newton * curvature / slope)
        outside = ~((candidate >= lower) & (candidate <= upper))
        if outside.any():
            candidate = np.where(outside, 0.5 * (lower + upper), candidate)
        converged = np.abs(candidate - u) <= _STEP_TOLERANCE * np.maximum(1.0, np.abs(u))
        # a point that has converged keeps its value: extra iterations for its neighbours
        # must not change it
        u = np.where(done, u, candidate)
        done |= converged
        if done.all():
            break
    return u


@dataclass(frozen=True)
class CriticalLine:
    """The critical line of Fig. 8 sampled: damping ratios and their thresholds Z0, [-]."""

    damping_ratio: FloatArray
    creep_threshold: FloatArray


def critical_line(zeta_min: float, zeta_max: float, points: int, log: bool = True) -> CriticalLine:
    """``points`` damping ratios from ``zeta_min`` to ``zeta_max`` (geometric, or even with
    ``log=False``) and ``Z0`` at each (Eq. 33).

    Parameters
    ----------
    zeta_min, zeta_max
        ends of the damping ratios (Eq. 16), [-]
    points
        number of damping ratios, [-]
    log
        whether the ratios are spaced geometrically (else evenly)

    Returns
    -------
    line : CriticalLine
        the damping ratios and ``Z0`` at each, arrays of shape (points,)
    """
    zeta = np.geomspace(zeta_min, zeta_max, points) if log else np.linspace(zeta_min, zeta_max, points)
    return CriticalLine(zeta, creep_threshold(zeta))


def creep_threshold(zeta: ArrayLike) -> FloatArray:
    """Creep threshold ``Z0(zeta)`` on the critical line (Eq. 33, Fig. 8), [-].

    ``Z0 -> inf`` as ``zeta -> 0`` and ``Z0 -> 0`` as ``zeta -> 1``; ``inf`` for
    ``zeta <= 0``, ``0`` for ``zeta >= 1``. See :func:`log_creep_threshold`.

    Parameters
    ----------
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    Z0 : FloatArray
        creep threshold (Eq. 33), [-]; of the shape of ``zeta``

    Examples
    --------
    >>> round(float(creep_threshold(0.5)), 11)
    0.08206310459
    """
    with np.errstate(under="ignore"):
        return np.exp(log_creep_threshold(zeta))


def trough_speed_ratio(creep_index: ArrayLike, zeta: ArrayLike) -> FloatArray:
    """First-trough speed over steady speed, ``omega_min / omega_0 = 1 - exp(-F)``, [-].

    Negative where the linear response would reverse (the rotor sticks at zero instead: it
    creeps); zero on the critical line. NaN for ``zeta >= 1`` or ``zeta <= 0``, where the
    response has no first trough of this kind.

    Parameters
    ----------
    creep_index
        Z (Eq. 25), [-]
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    ratio : FloatArray
        ``omega_min / omega_0``, first-trough speed over steady speed, [-]
    """
    Z = np.asarray(creep_index, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    Z, zeta = np.broadcast_arrays(Z, zeta)
    result = np.full(Z.shape, np.nan)
    inside = (zeta > 0.0) & (zeta < 1.0) & (Z > 0.0)
    if inside.any():
        z = zeta[inside]
        F, _, _ = _trough_exponent(np.log(Z[inside]), z, _sqrt_one_minus_square(z))
        result[inside] = -np.expm1(-F)
    return result[()] if result.ndim == 0 else result


def first_trough_time(
    creep_index: ArrayLike, zeta: ArrayLike, natural_frequency: ArrayLike
) -> FloatArray:
    """Time of the first speed trough after breakaway, ``t_1 = (phi_1 + pi)/omega_d`` (Eq. 29), [s].

    NaN outside ``0 < zeta < 1``.

    Parameters
    ----------
    creep_index
        Z (Eq. 25), [-]
    zeta
        damping ratio (Eq. 16), [-]
    natural_frequency
        omega_n (Eq. 15), [rad/s]

    Returns
    -------
    t_1 : FloatArray
        time of the first trough after breakaway (Eq. 29), [s]
    """
    Z = np.asarray(creep_index, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    omega_n = np.asarray(natural_frequency, dtype=float)
    with np.errstate(invalid="ignore"):
        s = _sqrt_one_minus_square(zeta)
        t = (np.arctan2(s, zeta - Z) + np.pi) / (omega_n * s)
    return np.where((zeta > 0.0) & (zeta < 1.0), t, np.nan)


def lowest_stable_speed(
    threshold: ArrayLike, static_friction_torque: ArrayLike, coulomb_friction_torque: ArrayLike,
    rotor_inertia: ArrayLike, natural_frequency: ArrayLike,
) -> FloatArray:
    """Lowest stable speed ``omega_L = Z0 (T_s - T_c) / (J omega_n)`` (Eq. 35), [rad/s].

    The steady speed at which the creep index equals the threshold. Zero for ``zeta >= 1``.

    Parameters
    ----------
    threshold
        Z0, creep threshold (Eq. 33), [-]
    static_friction_torque, coulomb_friction_torque
        T_s, T_c, [N*m]
    rotor_inertia
        J, [kg*m^2]
    natural_frequency
        omega_n (Eq. 15), [rad/s]

    Returns
    -------
    omega_L : FloatArray
        lowest stable speed (Eq. 35), [rad/s]
    """
    impulse = np.asarray(static_friction_torque, dtype=float) - np.asarray(
        coulomb_friction_torque, dtype=float
    )
    speed: FloatArray = (
        np.asarray(threshold, dtype=float)
        * impulse
        / (np.asarray(rotor_inertia, dtype=float) * np.asarray(natural_frequency, dtype=float))
    )
    return speed


def lowest_stable_flow(
    lowest_speed: ArrayLike, a: ArrayLike, b: ArrayLike, supply_pressure: ArrayLike,
    viscosity: ArrayLike, mechanical_loss: ArrayLike, viscous_loss: ArrayLike,
    leakage_coefficient: ArrayLike,
) -> FloatArray:
    """Lowest stable load flow ``Q_BL`` (Eq. 36, corrected), [m^3/s].

    Eq. 17 solved for the load flow that gives ``omega_0 = omega_L``:

    .. math:: Q_{BL} = \\frac{1}{2\\pi}\\left[b + \\frac{C_d C_s (a + b)}{1 + C_f}\\right]\\omega_L
              - \\frac{P_A (1 - C_f) C_s a}{2 \\pi \\mu (1 + C_f)}

    The paper's Eq. 36 multiplies by ``2 pi`` where it must divide. Negative where the leakage
    flow alone keeps the rotor above ``omega_L``: then any load flow is stable.

    Parameters
    ----------
    lowest_speed
        omega_L (Eq. 35), [rad/s]
    a, b
        port displacement magnitudes ``|V_A|``, ``|V_B|`` (Eq. 1), [m^3/rev]
    supply_pressure
        P_A, [Pa]
    viscosity
        mu, dynamic viscosity, [Pa*s]
    mechanical_loss, viscous_loss, leakage_coefficient
        C_f, C_d, C_s, [-]

    Returns
    -------
    Q_BL : FloatArray
        lowest stable load flow (Eq. 36, corrected), [m^3/s]
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    C_f = np.asarray(mechanical_loss, dtype=float)
    C_s = np.asarray(leakage_coefficient, dtype=float)
    swept = (b + np.asarray(viscous_loss, dtype=float) * C_s * (a + b) / (1.0 + C_f)) * np.asarray(
        lowest_speed, dtype=float
    )
    leakage_driven = (
        np.asarray(supply_pressure, dtype=float) * (1.0 - C_f) * C_s * a
        / (np.asarray(viscosity, dtype=float) * (1.0 + C_f))
    )
    return cast(FloatArray, (swept - leakage_driven) / TWO_PI)

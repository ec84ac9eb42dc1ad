"""A straightforward implementation of the creep assessment, for comparison in the benchmark.

One operating point at a time in plain Python (``math``), with the critical line of Eq. 33
solved by ``scipy.optimize.brentq`` in Z, as one would first write it from the paper. It uses
the corrected closed forms, so its answers agree with hydrocreep's to brentq's tolerance.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

TWO_PI = 2 * math.pi


def trough_exponent(Z: float, zeta: float) -> float:
    s = math.sqrt(1 - zeta * zeta)
    phase = math.atan2(s, zeta - Z) + math.pi
    return math.log(Z) - 0.5 * math.log(1 - 2 * zeta * Z + Z * Z) + zeta * phase / s


def creep_threshold(zeta: float) -> float:
    if zeta >= 1:
        return 0.0
    s = math.sqrt(1 - zeta * zeta)
    low = max(s * math.exp(-TWO_PI * zeta / s), 1e-300)  # keep the bracket a normal double
    high = 1 / (2 * zeta)
    return brentq(trough_exponent, low, high, args=(zeta,))


def assess_point(N: float, d: float, R: float, gamma: float, alpha_A: float, alpha_B: float, alpha_T: float,
                 J: float, V0: float, T_s: float, C_d: float, C_f: float, C_s: float, T_c: float,
                 mu: float, beta: float, delta: float, P_A: float, Q_B: float) -> tuple[str, float, float]:
    """(verdict, margin, lowest stable flow) of one operating point."""
    k = 2 * (math.pi * d * d / 4) * N * R * math.tan(gamma)
    a = abs(k * math.sin(alpha_A / 2) * math.sin(delta))
    b = abs(k * math.sin(alpha_B / 2) * math.sin(alpha_T / 2 + delta))
    wn = math.sqrt((b * b * (1 + C_f) + C_d * C_s * (a + b) * b) / (TWO_PI**2 * J * beta * V0))
    zeta = (C_s * b / (TWO_PI * mu * beta * V0) + C_d * mu * (a + b) / (TWO_PI * J)) / (2 * wn)
    w0 = (TWO_PI * (1 + C_f) * Q_B + a * P_A * (1 - C_f) * C_s / mu) / (b * (1 + C_f) + C_d * C_s * (a + b))
    if a * P_A / TWO_PI <= T_s:
        return "no-breakaway", math.nan, math.nan
    if T_c >= T_s:
        return "invalid-friction", math.nan, math.nan
    if zeta <= 0:
        return "unstable", math.nan, math.nan
    Z = J * wn * w0 / (T_s - T_c)
    Z0 = creep_threshold(zeta)
    margin = math.inf if zeta >= 1 else Z / Z0
    omega_L = Z0 * (T_s - T_c) / (J * wn)
    Q_BL = ((b + C_d * C_s * (a + b) / (1 + C_f)) * omega_L - P_A * (1 - C_f) * C_s * a / (mu * (1 + C_f))) / TWO_PI
    return ("creeps" if margin < 1 else "stable"), margin, Q_BL

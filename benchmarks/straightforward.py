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


def simulate_stick_slip_ivp(system, duration: float) -> tuple[list[float], list[float]]:  # type: ignore[no-untyped-def]
    """Stick-slip of the averaged model (no cavitation clamp) as one would first write it:
    scipy's solve_ivp (RK45, rtol 1e-8) with terminal events for stop and restart.
    Returns the stop and restart times."""
    import numpy as np
    from scipy.integrate import solve_ivp

    s = system
    beta_V0 = s.compressibility * s.fluid_volume

    def slide(_: float, y: np.ndarray) -> list[float]:
        omega, P_B = y
        torque = (s.a * s.supply_pressure * (1 - s.mechanical_loss) - s.b * P_B * (1 + s.mechanical_loss)
                  - s.viscous_loss * s.viscosity * omega * (s.a + s.b)) / TWO_PI
        flow = omega * s.b / TWO_PI - s.leakage_coefficient * s.b * P_B / (TWO_PI * s.viscosity) - s.load_flow
        return [torque / s.rotor_inertia, flow / beta_V0]

    def stick(_: float, y: np.ndarray) -> list[float]:
        return [(-s.leakage_coefficient * s.b * y[0] / (TWO_PI * s.viscosity) - s.load_flow) / beta_V0]

    def stopped(_: float, y: np.ndarray) -> float:
        return y[0]

    restart = s.start_pressure

    def released(_: float, y: np.ndarray) -> float:
        return y[0] - restart

    stopped.terminal, stopped.direction = True, -1  # type: ignore[attr-defined]
    released.terminal, released.direction = True, -1  # type: ignore[attr-defined]
    t, state, sliding = 0.0, [0.0, restart], True
    stops: list[float] = []
    restarts: list[float] = []
    while t < duration:
        if sliding:
            solution = solve_ivp(slide, (t, duration), state, events=stopped, rtol=1e-8, atol=[1e-8, 1e-2])
            t, state = solution.t[-1], [0.0, solution.y[1][-1]]
            if solution.status == 1:
                stops.append(t)
                sliding = False
        else:
            solution = solve_ivp(stick, (t, duration), [state[1]], events=released, rtol=1e-8, atol=[1e-2])
            t = solution.t[-1]
            state = [0.0, restart]
            if solution.status == 1:
                restarts.append(t)
                sliding = True
        if solution.status == -1:
            break
    return stops, restarts


def simulate_pistons_ivp(system, layout, duration: float) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """The discrete-piston model's slide (Coulomb friction, flow load, no clamp) as one would
    first write it: scipy's solve_ivp (DOP853, rtol 1e-10) of Eq. 10 + 12 with the pistons'
    displacements summed at each call, stepping over the piston-port transitions as they
    come. Returns (omega, P_B) at ``duration`` (the benchmark's point does not stop)."""
    import numpy as np
    from scipy.integrate import solve_ivp

    from hydrocreep.engines.numerical import piston_displacements

    s = system
    beta_V0 = s.compressibility * s.fluid_volume
    viscous = s.viscous_loss * s.viscosity * (s.a + s.b) / TWO_PI
    leak = s.leakage_coefficient * s.b / (TWO_PI * s.viscosity)

    def slide(_: float, y: np.ndarray) -> list[float]:
        phi, omega, P_B = y
        D_A, D_B = (float(x) for x in piston_displacements(layout, phi))
        torque = s.supply_pressure * D_A - P_B * D_B - s.mechanical_loss * (s.supply_pressure * D_A + P_B * D_B) \
            - viscous * omega
        return [omega, torque / s.rotor_inertia, (omega * D_B - leak * P_B - s.load_flow) / beta_V0]

    solution = solve_ivp(slide, (0.0, duration), [0.0, 0.0, s.start_pressure], method="DOP853", rtol=1e-10,
                         atol=[1e-9, 1e-9, 1e-3])
    return float(solution.y[1, -1]), float(solution.y[2, -1])

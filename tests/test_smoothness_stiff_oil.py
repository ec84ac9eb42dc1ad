"""The pistons' periodic orbit of a stiff, lightly damped oil (hydrocreep.engines.smoothness): a
start far from the orbit (the averaged steady state of Eq. 17) swings P_B through 0 on its
first sweep although the orbit itself stays far above it. The reference is a shooting written
here from Eq. 12 and Eq. 10 over the rotor angle (scipy's solve_ivp and fsolve), the pistons'
displacements those of hydrocreep.model.pistons (the geometry, tested on its own)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

TWO_PI = 2 * math.pi

#: 7 pistons, ports of 110, 147.6 and 52.3 deg, a heavy rotor on a small, stiff volume of oil
#: with little leakage: the averaged steady state is 5.75 MPa, the orbit's P_B at angle 0 is 9.11 MPa.
DESIGN = {"pistons": 7, "wraps": (109.97886872520621, 147.63049331288806, 52.28625283547552),
          "J": 0.06783117732104921, "V0": 0.00011462721261761294, "beta": 4.125121777792903e-10,
          "mu": 0.054693734325241015, "C_d": 14362.396942802163, "C_f": 0.053612695358272046,
          "C_s": 5.040938466595908e-10, "delta": 15.150674050505751, "P_A": 19711278.70420166,
          "Q_B": 56.91307740710043 / 60000}


def _inputs():  # type: ignore[no-untyped-def]
    from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

    d = DESIGN
    transformer = Transformer(d["pistons"], 0.020, 0.035, math.radians(15), *map(math.radians, d["wraps"]), d["J"],
                              d["V0"], 30.0, d["C_d"], d["C_f"], d["C_s"], 2.0)
    return transformer, Fluid(d["mu"], d["beta"]), OperatingConditions(math.radians(d["delta"]), d["P_A"], d["Q_B"])


def _reference() -> tuple[float, float, float, float, float]:
    """(ripple, mean speed, omega and P_B at angle 0, the lowest P_B sampled) of the orbit: Eq. 12
    and Eq. 10 divided by omega, integrated by solve_ivp (DOP853, rtol 1e-12) between the
    piston-port transitions (found by bisection on which pistons face each port), the fixed point
    of a pitch's map by fsolve from the orbit's neighbourhood, the extrema as events of the
    acceleration. Eq. 1's displacements |V_A|, |V_B| (written out) in the viscous and leakage terms."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import fsolve

    from hydrocreep.model.pistons import piston_displacements, piston_layout

    transformer, _, conditions = _inputs()
    layout = piston_layout(transformer, conditions.swash_angle)
    d = DESIGN
    period = TWO_PI / d["pistons"]
    alpha_A, alpha_B, alpha_T = map(math.radians, d["wraps"])
    k = 2 * (math.pi * 0.020**2 / 4) * d["pistons"] * 0.035 * math.tan(math.radians(15))
    delta = math.radians(d["delta"])
    a, b = k * math.sin(alpha_A / 2) * math.sin(delta), k * math.sin(alpha_B / 2) * math.sin(alpha_T / 2 + delta)  # Eq. 1
    viscous, leak = d["C_d"] * d["mu"] * (a + b) / TWO_PI, d["C_s"] * b / (TWO_PI * d["mu"])
    beta_V0 = d["beta"] * d["V0"]

    def facing(phi: float, at: float) -> tuple[float, float]:
        A, B = piston_displacements(layout, phi, facing_at=at)
        return float(A), float(B)

    cuts = []
    for x, y in itertools.pairwise(np.linspace(0.0, period, 2001)):
        if facing(x, x) != facing(x, y):
            low, high = x, y
            for _ in range(60):
                middle = 0.5 * (low + high)
                low, high = (middle, high) if facing(x, x) == facing(x, middle) else (low, middle)
            cuts.append(high)
    edges = [0.0, *cuts, period]

    def sweep(start: np.ndarray, events: bool) -> tuple[np.ndarray, list[float], float]:
        y, speeds, lowest = np.array([*start, 0.0]), [float(start[0])], float(start[1])
        for lo, hi in itertools.pairwise(edges):
            def rates(phi: float, v: np.ndarray, inside: float = 0.5 * (lo + hi)) -> list[float]:
                D_A, D_B = facing(phi, inside)
                torque = d["P_A"] * D_A * (1 - d["C_f"]) - v[1] * D_B * (1 + d["C_f"]) - viscous * v[0]
                flow = v[0] * D_B - leak * v[1] - d["Q_B"]
                return [torque / d["J"] / v[0], flow / beta_V0 / v[0], 1.0 / v[0]]

            run = solve_ivp(rates, (lo, hi), y, method="DOP853", rtol=1e-12, atol=[1e-12, 1e-6, 1e-15],
                            events=[lambda phi, v: rates(phi, v)[0]] if events else None, dense_output=events)
            y = run.y[:, -1]
            if events:
                speeds += [float(s[0]) for s in run.y_events[0]] + [float(y[0])]
                lowest = min(lowest, float(np.min(run.sol(np.linspace(lo, hi, 201))[1])))
        return y, speeds, lowest

    scale = np.array([228.0, 9.1e6])   # the orbit's neighbourhood (found by a scan of starts)
    x = fsolve(lambda u: (sweep(u * scale, False)[0][:2] - u * scale) / scale, [1.0, 1.0], xtol=1e-13) * scale
    end, speeds, lowest = sweep(x, True)
    mean = period / end[2]
    return (max(speeds) - min(speeds)) / mean, mean, float(x[0]), float(x[1]), lowest


def test_a_first_sweep_through_zero_pressure_still_finds_the_orbit() -> None:
    """The orbit exists (the reference's P_B stays above 0.3 MPa over it, sampled at 201 angles a segment), so steady_ripple finds it,
    although its first sweep from the averaged steady state takes P_B through 0: Eq. 10 and 12 are
    affine in P_B, Newton's step from that sweep is as good as any. The state at angle 0 and the
    mean speed to 1e-8 relative (the shooting converges to 1e-9 of the state; the reference is far
    tighter), the ripple, a difference of 0.3 % of the speed, to 1e-6."""
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.smoothness import steady_ripple
    from hydrocreep.model.pistons import piston_layout

    ripple, mean, omega, P_B, lowest = _reference()
    assert lowest > 1e5   # 0.33 MPa: the orbit never cavitates
    transformer, fluid, conditions = _inputs()
    found = steady_ripple(SlideSystem.from_design(transformer, fluid, conditions),
                          piston_layout(transformer, conditions.swash_angle))
    assert found.exists, found.reason
    assert found.start[0] == pytest.approx(omega, rel=1e-8) and found.start[1] == pytest.approx(P_B, rel=1e-8)
    assert found.mean_speed == pytest.approx(mean, rel=1e-8)
    assert found.speed_ripple == pytest.approx(ripple, rel=1e-6)

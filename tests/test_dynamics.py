"""Eq. 10-22: second-order parameters, start state and closed-form speed, each checked against
an independent route (the state matrix of Eq. 10 + 12 written out here, scipy integration,
mpmath evaluation of the textbook responses)."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from conftest import DEG, prototype_fluid, prototype_transformer
from hydrocreep.model import dynamics
from hydrocreep.model.design import Fluid, Transformer
from hydrocreep.model.geometry import displacement_scale, port_displacements

TWO_PI = 2 * math.pi


def magnitudes(t: Transformer, delta: float = 30 * DEG) -> tuple[float, float]:
    k = displacement_scale(t.piston_count, t.piston_diameter, t.pitch_radius, t.swash_inclination)
    V_A, V_B, _ = port_displacements(k, t.wrap_angle_A, t.wrap_angle_B, t.wrap_angle_T, delta)
    return abs(float(V_A)), abs(float(V_B))


def state_matrix(t: Transformer, f: Fluid, a: float, b: float) -> np.ndarray:
    """d/dt (omega, P_B) = M (omega, P_B) + u, read off Eq. 12 and Eq. 10 by hand."""
    J, mu, beta_V0 = t.rotor_inertia, f.viscosity, f.compressibility * t.fluid_volume
    return np.array([
        [-t.viscous_loss * mu * (a + b) / (TWO_PI * J), -b * (1 + t.mechanical_loss) / (TWO_PI * J)],
        [b / (TWO_PI * beta_V0), -t.leakage_coefficient * b / (TWO_PI * mu * beta_V0)],
    ])


def forcing(t: Transformer, f: Fluid, a: float, P_A: float, Q_B: float) -> np.ndarray:
    return np.array([
        a * P_A * (1 - t.mechanical_loss) / (TWO_PI * t.rotor_inertia),
        -Q_B / (f.compressibility * t.fluid_volume),
    ])


def second_order(t: Transformer, f: Fluid, a: float, b: float, P_A: float, Q_B: float) -> tuple[float, float, float]:
    losses = {"mechanical_loss": t.mechanical_loss, "viscous_loss": t.viscous_loss,
              "leakage_coefficient": t.leakage_coefficient}
    wn = float(dynamics.natural_frequency(a, b, t.rotor_inertia, f.compressibility, t.fluid_volume, **losses))
    zeta = float(dynamics.damping_ratio(a, b, t.rotor_inertia, f.compressibility, t.fluid_volume, f.viscosity, **losses))
    w0 = float(dynamics.steady_speed(a, b, P_A, Q_B, f.viscosity, **losses))
    return wn, zeta, w0


DESIGNS = {
    "prototype": (prototype_transformer(), prototype_fluid()),
    "overdamped": (prototype_transformer(rotor_inertia=0.2, leakage_coefficient=3e-7), prototype_fluid()),
    "stiff-light": (prototype_transformer(rotor_inertia=0.002, fluid_volume=0.3e-3), prototype_fluid(viscosity=0.02)),
}


@pytest.mark.parametrize("name", DESIGNS)
def test_second_order_parameters_match_the_state_matrix(name: str) -> None:
    t, f = DESIGNS[name]
    a, b = magnitudes(t)
    P_A, Q_B = 10e6, 26 / 60000
    M = state_matrix(t, f, a, b)
    wn, zeta, w0 = second_order(t, f, a, b, P_A, Q_B)
    # Characteristic polynomial of M: s^2 - tr(M) s + det(M) = s^2 + 2 zeta wn s + wn^2.
    # rel 1e-12: det and trace of a 2x2 matrix, a few roundings of O(1) relative size.
    assert wn**2 == pytest.approx(np.linalg.det(M), rel=1e-12)
    assert 2 * zeta * wn == pytest.approx(-np.trace(M), rel=1e-12)
    steady = np.linalg.solve(M, -forcing(t, f, a, P_A, Q_B))
    assert w0 == pytest.approx(steady[0], rel=1e-12)
    P_B = dynamics.steady_load_pressure(a, b, P_A, w0, f.viscosity, t.mechanical_loss, t.viscous_loss)
    assert pytest.approx(steady[1], rel=1e-12) == P_B


def test_sliding_rates_are_eq_10_and_12() -> None:
    t, f = DESIGNS["prototype"]
    a, b = magnitudes(t)
    P_A, Q_B = 10e6, 26 / 60000
    M, u = state_matrix(t, f, a, b), forcing(t, f, a, P_A, Q_B)
    for omega, P_B in [(0.0, 1e6), (50.0, 4e6), (120.0, -2e5)]:
        rates = dynamics.sliding_rates(omega, P_B, a, b, P_A, Q_B, t.rotor_inertia, f.compressibility,
                                       t.fluid_volume, f.viscosity, t.mechanical_loss, t.viscous_loss,
                                       t.leakage_coefficient)
        expected = M @ np.array([omega, P_B]) + u
        # the rates are differences of terms up to ~1e4 larger than themselves: absolute tolerance
        scale = np.abs(M) @ np.abs([omega, P_B]) + np.abs(u)
        assert np.all(np.abs(np.array(rates) - expected) <= 1e-13 * scale)


def test_breakaway_state_gives_eq_14_acceleration() -> None:
    t, f = DESIGNS["prototype"]
    a, b = magnitudes(t)
    P_A = 10e6
    P_B0 = float(dynamics.breakaway_load_pressure(a, b, P_A, t.static_friction_torque))
    # driving torque (a P_A - b P_B0)/2pi equals T_s at breakaway
    assert (a * P_A - b * P_B0) / TWO_PI == pytest.approx(t.static_friction_torque, rel=1e-13)
    # Eq. 4 at the start state, by hand: T_c = C_f (a P_A + b P_B0)/2pi = C_f (2 a P_A - 2 pi T_s)/2pi
    T_c = t.mechanical_loss * (2 * a * P_A - TWO_PI * t.static_friction_torque) / TWO_PI
    assert float(dynamics.coulomb_friction_torque(a, b, P_A, P_B0, t.mechanical_loss)) == pytest.approx(T_c, rel=1e-13)
    acceleration, _ = dynamics.sliding_rates(0.0, P_B0, a, b, P_A, 0.0, t.rotor_inertia, f.compressibility,
                                             t.fluid_volume, f.viscosity, t.mechanical_loss, t.viscous_loss,
                                             t.leakage_coefficient)
    assert acceleration == pytest.approx((t.static_friction_torque - T_c) / t.rotor_inertia, rel=1e-12)


def integrate_from_breakaway(t: Transformer, f: Fluid, a: float, b: float, P_A: float, Q_B: float,
                             times: np.ndarray) -> np.ndarray:
    M, u = state_matrix(t, f, a, b), forcing(t, f, a, P_A, Q_B)
    P_B0 = (a * P_A - TWO_PI * t.static_friction_torque) / b
    solution = solve_ivp(lambda _, x: M @ x + u, (0.0, times[-1]), [0.0, P_B0], method="DOP853",
                         t_eval=times, rtol=1e-13, atol=[1e-12, 1e-4])
    assert solution.success
    return solution.y


@pytest.mark.parametrize("name", DESIGNS)
def test_closed_form_speed_matches_integration_of_eq_10_and_12(name: str) -> None:
    t, f = DESIGNS[name]
    a, b = magnitudes(t)
    P_A, Q_B = 12e6, 30 / 60000
    wn, zeta, w0 = second_order(t, f, a, b, P_A, Q_B)
    P_B0 = float(dynamics.breakaway_load_pressure(a, b, P_A, t.static_friction_torque))
    T_c = float(dynamics.coulomb_friction_torque(a, b, P_A, P_B0, t.mechanical_loss))
    s0 = (t.static_friction_torque - T_c) / t.rotor_inertia
    times = np.linspace(0.0, 8 * TWO_PI / wn, 4001)
    omega_ref, P_B_ref = integrate_from_breakaway(t, f, a, b, P_A, Q_B, times)
    omega = dynamics.sliding_speed(times, wn, zeta, w0, s0)
    # DOP853 at rtol 1e-13 is good to ~1e-11 of the speed scale over 8 periods; 1e-8 is the
    # agreement the closed form is required to show.
    scale = np.max(np.abs(omega_ref))
    assert np.max(np.abs(omega - omega_ref)) <= 1e-8 * scale
    acceleration = dynamics.sliding_acceleration(times, wn, zeta, w0, s0)
    P_B = dynamics.load_pressure_from_motion(a, b, P_A, omega, acceleration, t.rotor_inertia, f.viscosity,
                                             t.mechanical_loss, t.viscous_loss)
    assert np.max(np.abs(P_B - P_B_ref)) <= 1e-8 * np.max(np.abs(P_B_ref))


def test_closed_form_speed_at_critical_damping_matches_integration() -> None:
    # choose the leakage coefficient that makes zeta = 1 exactly (to rounding)
    t0, f = DESIGNS["prototype"]
    a, b = magnitudes(t0)

    def zeta_minus_one(C_s: float) -> float:
        return second_order(prototype_transformer(leakage_coefficient=C_s), f, a, b, 1e7, 5e-4)[1] - 1.0

    C_s = brentq(zeta_minus_one, 1e-9, 1e-5, xtol=1e-30, rtol=1e-15)
    t = prototype_transformer(leakage_coefficient=C_s)
    P_A, Q_B = 1e7, 5e-4
    wn, zeta, w0 = second_order(t, f, a, b, P_A, Q_B)
    assert abs(zeta - 1) < 1e-12
    P_B0 = float(dynamics.breakaway_load_pressure(a, b, P_A, t.static_friction_torque))
    s0 = (t.static_friction_torque - t.coulomb_friction_torque) / t.rotor_inertia
    times = np.linspace(0.0, 10 / wn, 2001)
    # the start state for a given T_c: P_B(0) from Eq. 12 with omega' = s0
    P_B_start = float(dynamics.load_pressure_from_motion(a, b, P_A, 0.0, s0, t.rotor_inertia, f.viscosity,
                                                         t.mechanical_loss, t.viscous_loss))
    assert P_B_start != P_B0  # T_c given as 2 N*m, not Eq. 4: the start pressure differs
    M, u = state_matrix(t, f, a, b), forcing(t, f, a, P_A, Q_B)
    reference = solve_ivp(lambda _, x: M @ x + u, (0, times[-1]), [0.0, P_B_start], method="DOP853",
                          t_eval=times, rtol=1e-13, atol=[1e-12, 1e-4]).y[0]
    omega = dynamics.sliding_speed(times, wn, zeta, w0, s0)
    assert np.max(np.abs(omega - reference)) <= 1e-8 * np.max(np.abs(reference))
    # and the textbook critically damped form, e^(-wn t) [x0 + (s0 + wn x0) t]
    x0 = -w0
    textbook = w0 + np.exp(-wn * times) * (x0 + (s0 + wn * x0) * times)
    assert np.max(np.abs(omega - textbook)) <= 1e-10 * np.max(np.abs(textbook))


def textbook_speed(tau: float, zeta: mp.mpf, s0: float, w0: float = 1.0) -> mp.mpf:
    """omega(t) for wn = 1 from the regime's own formula (docs/derivations.md, section 3; Eq. 18 solved by regime), in mpmath."""
    x0 = -mp.mpf(w0)
    t = mp.mpf(tau)
    if zeta < 1:
        wd = mp.sqrt(1 - zeta**2)
        x = mp.e**(-zeta * t) * (x0 * mp.cos(wd * t) + (s0 + zeta * x0) / wd * mp.sin(wd * t))
    elif zeta == 1:
        x = mp.e**(-t) * (x0 + (s0 + x0) * t)
    else:
        root = mp.sqrt(zeta**2 - 1)
        r1, r2 = -zeta + root, -zeta - root
        C1 = (s0 - r2 * x0) / (r1 - r2)
        x = C1 * mp.e**(r1 * t) + (x0 - C1) * mp.e**(r2 * t)
    return w0 + x


@pytest.mark.parametrize("offset", [-1e-2, -1e-4, -1e-7, -1e-10, -1e-13, 0.0, 1e-13, 1e-10, 1e-7, 1e-4, 1e-2])
def test_closed_form_is_accurate_and_continuous_through_critical_damping(offset: float) -> None:
    mp.mp.dps = 40
    zeta = 1.0 + offset
    s0 = 0.8
    taus = np.array([0.01, 0.3, 1.0, 2.5, 7.0, 20.0, 60.0])
    omega = dynamics.sliding_speed(taus, 1.0, zeta, 1.0, s0)
    reference = np.array([float(textbook_speed(tau, mp.mpf(zeta), s0)) for tau in taus])
    # the speed is O(1) here; 1e-14 absolute allows a few roundings in each term
    assert np.max(np.abs(omega - reference)) <= 1e-14


def test_overdamped_form_does_not_overflow_at_long_times() -> None:
    omega = dynamics.sliding_speed(np.array([1e3, 1e5]), 50.0, 30.0, 2.0, 5.0)
    assert np.all(np.isfinite(omega))
    # rel 1e-9: at these times the slow mode e^(-wn t / (2 zeta)) has decayed to ~e^(-830)
    assert omega == pytest.approx([2.0, 2.0], rel=1e-9)


def test_scalars_and_arrays_agree() -> None:
    taus = np.linspace(0, 30, 31)
    for zeta in (0.1, 1.0, 3.0):
        vector = dynamics.sliding_speed(taus, 2.0, zeta, 1.5, 4.0)
        scalars = [float(dynamics.sliding_speed(tau, 2.0, zeta, 1.5, 4.0)) for tau in taus]
        assert np.array_equal(vector, scalars)

"""The verification cases, one entry each in :data:`CASES` (adding a case is one entry here).

Every expected value is computed inside its case, independently of the code under test: the
paper's equations written out again here by hand (:class:`_Machine`), mpmath, a textbook
closed form, or an integration with scipy's ``solve_ivp``. The code under test gives the
``got`` values through its own functions. ``docs/verification.md`` (the verification manual)
is generated from these entries (:func:`hydrocreep.report.verification.manual_markdown`).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from typing import Any

import numpy as np

from hydrocreep.verification.case import Case, Check, Tolerance

__all__ = ["CASES", "case_named"]

LPM = 1e-3 / 60.0   # 1 L/min [m^3/s]


@dataclass(frozen=True)
class _Machine:
    """One operating point in SI, with the paper's equations written out again here (Eq. 1, 4,
    12, 14-17, 25), not taken from hydrocreep. Defaults: configs/prototype.yaml at 30 deg,
    10 MPa and 26 L/min (T_c = 2 N*m given)."""

    N: int = 9
    d: float = 0.020
    R: float = 0.035
    gamma: float = math.radians(15)
    alpha_A: float = math.radians(120)
    alpha_B: float = math.radians(120)
    alpha_T: float = math.radians(120)
    J: float = 0.01
    V0: float = 1e-3
    T_s: float = 30.1
    T_c: float | None = 2.0
    C_d: float = 2.35e4
    C_f: float = 0.0537
    C_s: float = 4.26e-9
    mu: float = 0.04
    beta: float = 1.0 / 1.7e9
    delta: float = math.radians(30)
    P_A: float = 10e6
    Q_B: float = 26 * LPM

    def but(self, **changes: Any) -> _Machine:
        return dataclasses.replace(self, **changes)

    @property
    def a(self) -> float:  # |V_A| of Eq. 1 [m^3/rev]
        return self._k * math.sin(self.alpha_A / 2) * math.sin(self.delta)

    @property
    def b(self) -> float:  # |V_B| of Eq. 1 [m^3/rev]
        return self._k * math.sin(self.alpha_B / 2) * math.sin(self.alpha_T / 2 + self.delta)

    @property
    def _k(self) -> float:
        return 2 * math.pi * self.d ** 2 / 4 * self.N * self.R * math.tan(self.gamma)

    @property
    def wn(self) -> float:  # Eq. 15 [rad/s]
        a, b = self.a, self.b
        return math.sqrt((b * b * (1 + self.C_f) + self.C_d * self.C_s * (a + b) * b)
                         / (4 * math.pi ** 2 * self.J * self.beta * self.V0))

    @property
    def zeta(self) -> float:  # Eq. 16 [-]
        a, b = self.a, self.b
        two_zeta_wn = (self.C_s * b / (2 * math.pi * self.mu * self.beta * self.V0)
                       + self.C_d * self.mu * (a + b) / (2 * math.pi * self.J))
        return two_zeta_wn / (2 * self.wn)

    @property
    def w0(self) -> float:  # Eq. 17 [rad/s]
        a, b, bV = self.a, self.b, self.beta * self.V0
        return ((b * (1 + self.C_f) * self.Q_B / (2 * math.pi * self.J * bV)
                 + a * b * self.P_A * (1 - self.C_f) * self.C_s / (4 * math.pi ** 2 * self.J * self.mu * bV))
                / self.wn ** 2)

    @property
    def coulomb(self) -> float:  # T_c: given, or Eq. 4 at the start state of Eq. 14 [N*m]
        if self.T_c is not None:
            return self.T_c
        P_B0 = (self.a * self.P_A - 2 * math.pi * self.T_s) / self.b
        return self.C_f * (self.a * self.P_A + self.b * P_B0) / (2 * math.pi)

    @property
    def Z(self) -> float:  # Eq. 25 [-]
        return self.J * self.wn * self.w0 / (self.T_s - self.coulomb)

    def steady_pressure(self, speed: float) -> float:  # Eq. 12 with omega' = 0 [Pa]
        return ((self.a * self.P_A * (1 - self.C_f) - self.C_d * self.mu * speed * (self.a + self.b))
                / (self.b * (1 + self.C_f)))

    def rates(self, flow: float) -> Callable[[float, Any], list[float]]:
        """Eq. 12 and Eq. 10 while sliding, (omega', P_B') at the load flow ``flow``."""
        a, b = self.a, self.b

        def f(_: float, y: Any) -> list[float]:
            omega, P_B = y
            torque = a * self.P_A * (1 - self.C_f) - b * P_B * (1 + self.C_f) - self.C_d * self.mu * omega * (a + b)
            flow_balance = omega * b / (2 * math.pi) - self.C_s * b * P_B / (2 * math.pi * self.mu) - flow
            return [torque / (2 * math.pi * self.J), flow_balance / (self.beta * self.V0)]

        return f

    def code_inputs(self) -> tuple[Any, Any, Any]:
        """The same point as hydrocreep's SI objects, for the code under test."""
        from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

        transformer = Transformer(self.N, self.d, self.R, self.gamma, self.alpha_A, self.alpha_B, self.alpha_T,
                                  self.J, self.V0, self.T_s, self.C_d, self.C_f, self.C_s, self.T_c)
        return (transformer, Fluid(viscosity=self.mu, compressibility=self.beta),
                OperatingConditions(self.delta, self.P_A, self.Q_B))

    def slide_system(self) -> Any:
        from hydrocreep.engines.exact import SlideSystem

        return SlideSystem.from_design(*self.code_inputs())


PROTOTYPE = _Machine()
#: the prototype at 30 MPa and 40 L/min: stable, and its start-up keeps the load pressure above
#: 1.26 MPa (no cavity), so the linear model is the whole story
HIGH_SUPPLY = PROTOTYPE.but(P_A=30e6, Q_B=40 * LPM)


def _z0_mpmath(zeta: float) -> float:
    """Z0(zeta), the root of F(Z0, zeta) = 0 of Eq. 33 (Eq. 25-33 with the quadrant of theta
    kept by atan2, docs/model.md), in 40 digits by mpmath's bisection on ln Z in [-60, 60]
    (F rises with ln Z, and changes sign there for every zeta in (0, 1))."""
    import mpmath

    with mpmath.workdps(40):
        z = mpmath.mpf(zeta)
        s = mpmath.sqrt(1 - z * z)
        alpha = mpmath.atan2(s, z)

        def F(u: Any) -> Any:
            Z = mpmath.exp(u)
            theta = mpmath.atan2(Z * s, 1 - z * Z)
            return u - mpmath.log(1 - 2 * z * Z + Z * Z) / 2 + z * (alpha + theta + mpmath.pi) / s

        return float(mpmath.exp(mpmath.findroot(F, (-60, 60), solver="bisect")))


def _trough_by_hand(m: _Machine) -> tuple[float, float]:
    """(time [s], speed [rad/s]) of the first trough of the start-up, Eq. 19-33 by hand:
    omega_d t1 = alpha + theta + pi, omega_min = omega_0 (1 - exp(-F(Z, zeta)))."""
    z, Z = m.zeta, m.Z
    s = math.sqrt(1 - z * z)
    alpha, theta = math.atan2(s, z), math.atan2(Z * s, 1 - z * Z)
    F = math.log(Z) - 0.5 * math.log(1 - 2 * z * Z + Z * Z) + z * (alpha + theta + math.pi) / s
    return (alpha + theta + math.pi) / (m.wn * s), m.w0 * (1 - math.exp(-F))


def _phase_extrema(simulation: Any, phase: Any) -> np.ndarray:
    """The engine's extrema of one slide phase's speed (times from the run's start)."""
    from hydrocreep.engines.exact import slide_signals

    omega, _ = slide_signals(phase.system, phase.speed, phase.pressure)
    extrema: np.ndarray = phase.start + omega.extrema(min(phase.end, simulation.duration) - phase.start)
    return extrema


def _peak_before_stop(simulation: Any) -> float:
    """The exact engine's highest speed before its first stop [rad/s]: at the slides' extrema
    and every phase's ends (a cavity's speed is monotone)."""
    from hydrocreep.engines.exact import SLIDE

    stop = simulation.stop_times[0]
    times = [t for p in simulation.phases if p.start < stop for t in (p.start, min(p.end, stop))]
    times += [t for p in simulation.phases if p.start < stop and p.kind == SLIDE
              for t in _phase_extrema(simulation, p) if t <= stop]
    return float(np.max(simulation.trace(np.array(times))[0]))


# --- the cases ---------------------------------------------------------------------------------


def critical_line() -> list[Check]:
    """Z0 from the code's Newton iteration against the mpmath root of F(Z0, zeta) = 0 at seven
    damping ratios from 0.005 to 0.9 (docs/model.md section 6 gives Z0(0.1) = 0.68021760389 and
    Z0(0.5) = 0.08206310459).

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from hydrocreep.model.creep import creep_threshold

    zetas = (0.005, 0.05, 0.1, 0.3, 0.5, 0.7, 0.9)
    got = creep_threshold(np.array(zetas))
    return [Check(f"Z0(zeta={z:g})", _z0_mpmath(z), float(g), "1") for z, g in zip(zetas, got)]


def spring_block() -> list[Check]:
    """The exact engine without leakage or viscous friction (zeta = 0) is the undamped spring-block
    of stick-slip: the rotor the block (m = J), the oil column the spring
    (k = b^2 (1 + C_f)/(4 pi^2 beta V0) per radian, Eq. 10 and 12), the load flow the drive
    (v = 2 pi Q_B/b) and the breakaway impulse the static over kinetic friction
    (Delta = T_s - T_c). Slip ends when the speed is 0 again, after
    t_slip = 2 (pi - atan(Delta w/(k v)))/w, w = sqrt(k/m); the spring force then lies Delta below
    the kinetic level and rises at k v for t_stick = 2 Delta/(k v); the peak speed is
    v + sqrt((Delta w/k)^2 + v^2).

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from hydrocreep.engines.exact import CAVITY, simulate_stick_slip

    m = PROTOTYPE.but(C_d=0.0, C_s=0.0, Q_B=5 * LPM)
    k = m.b ** 2 * (1 + m.C_f) / (4 * math.pi ** 2 * m.beta * m.V0)
    v, delta = 2 * math.pi * m.Q_B / m.b, m.T_s - m.coulomb
    w = math.sqrt(k / m.J)
    slip, stick = 2 * (math.pi - math.atan(delta * w / (k * v))) / w, 2 * delta / (k * v)
    run = simulate_stick_slip(m.slide_system(), 3.5 * (slip + stick))
    if any(p.kind == CAVITY for p in run.phases):
        raise AssertionError("the load pressure reached 0: the case is no longer the spring-block")
    stops, restarts = run.stop_times, run.restart_times
    peak = float(np.max(run.trace(_phase_extrema(run, run.phases[0]))[0]))
    return [Check("slip time", slip, stops[0], "s"), Check("stick time", stick, restarts[0] - stops[0], "s"),
            Check("period, second cycle", slip + stick, restarts[1] - restarts[0], "s"),
            Check("peak speed", v + math.sqrt((delta * w / k) ** 2 + v * v), peak, "rad/s")]


_KSTAR_FLOWS = (20.0, 26.0, 30.0)   # L/min: the prototype creeps at each; k* < its breakaway limit


def margin_linear() -> list[Check]:
    """The linear fidelity's margin of the prototype at 20, 26 and 30 L/min (it creeps at each)
    against Z/Z0 with omega_n, zeta, omega_0 and Z written out again from Eq. 15-17 and 25.

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from hydrocreep.model.assessment import assess_points

    checks = []
    for flow in _KSTAR_FLOWS:
        m = PROTOTYPE.but(Q_B=flow * LPM)
        got = float(assess_points(*m.code_inputs()).margin)
        checks.append(Check(f"Z/Z0 at {flow:g} L/min", m.Z / _z0_mpmath(m.zeta), got, "1"))
    return checks


def margin_engine() -> list[Check]:
    """The exact engine's margin k*, the factor on T_s - T_c bisected until the start-up first
    stops, on the paper's linear model (load pressure allowed below 0): scaling the impulse by k
    scales Z of Eq. 25 by 1/k, so k* = Z/Z0 where that is below the breakaway limit.

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from hydrocreep.engines.fidelity import nonlinear_judgement
    from hydrocreep.model.modes import Cavitation

    checks = []
    for flow in _KSTAR_FLOWS:
        m = PROTOTYPE.but(Q_B=flow * LPM)
        # simulated and bisected, not the closed form the engine takes where it is exact
        got = nonlinear_judgement(*m.code_inputs(), cavitation=Cavitation.IGNORE, shortcut=False).margin
        checks.append(Check(f"k* at {flow:g} L/min", m.Z / _z0_mpmath(m.zeta), float(got), "1"))
    return checks


def cavity_mass() -> list[Check]:
    """Over a creep cycle (restart to restart, the load pressure the same at both and no void
    left) the oil the rotor delivered is the oil the load drew: without leakage the mean speed is
    2 pi Q_B/b (Eq. 10 integrated), the steady speed of Eq. 17 at C_s = 0.

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from scipy.integrate import quad

    from hydrocreep.engines.exact import CAVITY, simulate_stick_slip

    m = PROTOTYPE.but(C_s=0.0)
    run = simulate_stick_slip(m.slide_system(), 1.0)
    first, second = run.restart_times[0], run.restart_times[1]
    pieces = [p for p in run.phases if first <= p.start < second]
    if not any(p.kind == CAVITY for p in pieces):
        raise AssertionError("no cavity in the creep cycle: the case no longer tests the cavity model")
    delivered = sum(quad(lambda t: float(run.trace(np.array([t]))[0][0]), p.start, min(p.end, second),
                         epsabs=0.0, epsrel=1e-13, limit=200)[0] for p in pieces)
    return [Check("mean speed over a cycle", 2 * math.pi * m.Q_B / m.b, delivered / (second - first), "rad/s")]


def exact_closed_form() -> list[Check]:
    """The exact engine's first trough (time and speed) on the prototype at 30 MPa and 40 L/min,
    whose start-up keeps the load pressure positive, against the trough of Eq. 19-33 by hand.

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from hydrocreep.engines.exact import CAVITY, simulate_stick_slip

    m = HIGH_SUPPLY
    time, speed = _trough_by_hand(m)
    run = simulate_stick_slip(m.slide_system(), 2 * time)
    if any(p.kind == CAVITY for p in run.phases):
        raise AssertionError("the start-up reached a cavity: the closed form does not hold")
    extrema = _phase_extrema(run, run.phases[0])
    return [Check("first trough time", time, float(extrema[1]), "s"),
            Check("first trough speed", speed, float(run.trace(extrema[1:2])[0][0]), "rad/s")]


def numerical_averaged() -> list[Check]:
    """The numerical engine (solve_ivp, events) with averaged displacements against the exact
    engine, on the prototype at 26 L/min with the cavity model: it creeps.

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from hydrocreep.engines.exact import simulate_stick_slip
    from hydrocreep.engines.numerical import simulate_numerically
    from hydrocreep.model.modes import Cavitation

    system = PROTOTYPE.slide_system()
    exact = simulate_stick_slip(system, 0.3)
    numerical = simulate_numerically(system, 0.3, cavitation=Cavitation.CAVITY, rtol=1e-10)
    before = numerical.time < numerical.stop_times[0]
    peak = _peak_before_stop(exact)
    return [Check("first stop", exact.stop_times[0], numerical.stop_times[0], "s"),
            Check("first restart", exact.restart_times[0], numerical.restart_times[0], "s"),
            Check("second stop", exact.stop_times[1], numerical.stop_times[1], "s"),
            Check("peak speed before the first stop", peak, float(np.max(numerical.speed[before])), "rad/s",
                  Tolerance(relative=2e-4, why="the numerical engine's peak is its largest sample (200 a natural "
                            "period): within (pi/200)^2/2 = 1.2e-4 of the peak's swing")),
            ]


_PISTON_COUNTS = (9, 19, 39, 79)   # odd and no multiple of 3: no piston count fills a port exactly


def pistons_converge() -> list[Check]:
    """The numerical engine with N discrete pistons against the exact averaged engine, from the
    averaged start state at rotor angle 0, on a point that stays clear of a cavity: the largest
    speed difference over two first-trough times, over the steady speed, falls as N grows (the
    piston diameter scaled by sqrt(9/N), so that the displacements stay the prototype's).

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from hydrocreep.engines.exact import simulate_stick_slip
    from hydrocreep.engines.numerical import simulate_numerically
    from hydrocreep.model.modes import Cavitation
    from hydrocreep.model.pistons import piston_layout

    m = HIGH_SUPPLY
    horizon = 2 * _trough_by_hand(m)[0]
    errors = []
    for count in _PISTON_COUNTS:
        variant = m.but(N=count, d=m.d * math.sqrt(9 / count))
        system, layout = variant.slide_system(), piston_layout(variant.code_inputs()[0], variant.delta)
        run = simulate_numerically(system, horizon, layout=layout, cavitation=Cavitation.CAVITY, rtol=1e-10)
        averaged = simulate_stick_slip(system, horizon).trace(run.time)[0]
        errors.append(float(np.max(np.abs(run.speed - averaged))) / m.w0)
    falling = all(later < earlier for earlier, later in itertools.pairwise(errors))
    return [Check(f"largest speed difference / steady speed, {_PISTON_COUNTS[-1]} pistons", 0.0, errors[-1], "1",
                  Tolerance(absolute=0.02, why="the displacement ripple of 79 pistons; 0.39 with 9")),
            Check(f"it falls with N = {', '.join(map(str, _PISTON_COUNTS))} ({', '.join(f'{e:.2g}' for e in errors)})",
                  "yes", "yes" if falling else "no", "")]


def _step_trough(m: _Machine, flow: float) -> float:
    """The first trough [rad/s] after the demand steps from m.Q_B to ``flow`` in the steady state,
    Eq. 10 + 12 integrated by solve_ivp (DOP853, rtol 1e-12), the trough an event on omega'."""
    from scipy.integrate import solve_ivp

    rates = m.rates(flow)

    def turning(t: float, y: Any) -> float:
        return rates(t, y)[0]

    turning.terminal = True  # type: ignore[attr-defined]
    turning.direction = 1.0  # type: ignore[attr-defined]
    speed = m.w0
    horizon = 4 * math.pi / (m.wn * math.sqrt(1 - m.zeta ** 2))
    solution = solve_ivp(rates, (0.0, horizon), [speed, m.steady_pressure(speed)], method="DOP853", rtol=1e-12,
                         atol=[1e-10, 1e-4], events=turning)
    return float(solution.y_events[0][0][0])


def step_down_floor() -> list[Check]:
    """The lowest flow a running rotor's demand may step down to without stopping (docs/derivations.md
    section 13), found here by Brent's method on the integrated trough of :func:`_step_trough`.

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from scipy.optimize import brentq

    from hydrocreep.engines.load_changes import step_down_floor as floor
    from hydrocreep.model.assessment import assess_points

    m = PROTOTYPE
    expected = brentq(lambda flow: _step_trough(m, flow), 1 * LPM, 0.99 * m.Q_B, xtol=1e-15, rtol=1e-14)
    inputs = m.code_inputs()
    got = floor(assess_points(*inputs), *inputs, cavitation="ignore").flow
    return [Check("step-down floor from 26 L/min", expected, float(got), "m^3/s")]


def ramp_down_time() -> list[Check]:
    """Without damping the residual swing after a ramp of T from w1 to w2 is the step's times
    |sin u|/u, u = wn T/2 (docs/derivations.md section 16): the shortest safe ramp is 2 u*/wn,
    u* the largest root of sin u = rho u, rho = w2/(w1 - w2); for rho = 3/7 it lies in (pi/2, pi)
    (found here by mpmath's bisection).

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    import mpmath

    from hydrocreep.engines.ramp_down import shortest_safe_ramp

    w1, w2, wn = 100.0, 30.0, 100.0
    rho = w2 / (w1 - w2)
    u = float(mpmath.findroot(lambda x: mpmath.sin(x) - rho * x, (mpmath.pi / 2, mpmath.pi), solver="bisect"))
    return [Check("shortest safe ramp, w1 = 100, w2 = 30, wn = 100 rad/s", 2 * u / wn,
                  float(shortest_safe_ramp(w1, w2, wn, 1e-9)), "s")]


_RIG_FIDELITIES = ("linear", "nonlinear", "piston")


def paper_rig() -> list[Check]:
    """The paper's rig (configs/paper-rig.yaml, shipped in the package): at every fidelity both
    runs are stable and pass their gate, and the rotor can start at every angle.

    Returns
    -------
    checks : list[Check]
        list of Check, each quantity's expected value beside the code's
    """
    from hydrocreep.gate.judge import judge_specs
    from hydrocreep.specfile.loader import load_spec

    with resources.as_file(resources.files("hydrocreep.verification") / "paper-rig.yaml") as path:
        loaded = load_spec(path)
    checks = [Check(f"{p.name}: load flow", paper * LPM, loaded.spec.load_flow(k), "m^3/s",
                    Tolerance(absolute=0.01 * LPM, why="the throttle's size is written to four digits: 0.01 L/min"))
              for k, (p, paper) in enumerate(zip(loaded.spec.operating_points, (26.0, 40.0)))]
    for fidelity in _RIG_FIDELITIES:
        design = judge_specs([loaded], fidelity=fidelity, advise=None, probability=False)[0]
        assert design.startability is not None
        for k, point in enumerate(loaded.spec.operating_points):
            checks += [Check(f"{point.name}, {fidelity}: verdict", "stable", design.verdicts[design.fidelity][k].value, ""),
                       Check(f"{point.name}, {fidelity}: gate", "pass", "pass" if design.passed[k] else "FAIL", ""),
                       Check(f"{point.name}, {fidelity}: share of rotor angles that cannot start", 0.0,
                             float(design.startability.fraction[k]), "1")]
    return checks


#: Every verification case, in the order the manual lists them.
CASES: tuple[Case, ...] = (
    Case("critical-line", "the critical line Z0(zeta) of the creep criterion",
         "the paper's Eq. 25-33 (theta by atan2, docs/model.md section 6), evaluated by mpmath in 40 digits",
         Tolerance(relative=1e-12, why="Z0 is solved to rounding; 1e-12 leaves room for the last digits"),
         critical_line),
    Case("spring-block", "the exact engine's stick-slip cycle without damping",
         "the textbook mass-spring-Coulomb block driven at constant speed (slip time, stick time, period, "
         "peak speed in closed form); the transformer maps onto it by Eq. 10 and 12",
         Tolerance(relative=1e-10, why="the engine's stops and restarts are roots located to ~1e-13 s"),
         spring_block),
    Case("margin-linear", "the linear fidelity's margin k* = Z/Z0",
         "Eq. 1, 4, 15-17 and 25 written out again, Z0 by mpmath (case critical-line)",
         Tolerance(relative=1e-12, why="the same closed form: only rounding differs"), margin_linear),
    Case("margin-engine", "the exact engine's bisected margin k* on the linear model (cavitation ignore)",
         "Z/Z0 as in case margin-linear: scaling the impulse T_s - T_c by k scales Z by 1/k",
         Tolerance(relative=1e-4, why="k* is bisected to a relative 1e-4 and reported on the side that turns"),
         margin_engine),
    Case("cavity-mass", "the cavity model conserves the oil over a creep cycle",
         "Eq. 10 integrated over a cycle: without leakage the mean speed is 2 pi Q_B/b; the engine's speed "
         "integrated by scipy's quad",
         Tolerance(relative=1e-9, why="quad to 1e-13 on each phase, restart times to ~1e-13 s"), cavity_mass),
    Case("exact-closed-form", "the exact engine equals the closed form where no cavity is reached",
         "the first trough of Eq. 19-33 by hand: omega_d t1 = alpha + theta + pi, omega_min/omega_0 = 1 - exp(-F)",
         Tolerance(relative=1e-10, why="the same closed form evaluated by other routes; extrema to rounding"),
         exact_closed_form),
    Case("numerical-averaged", "the numerical engine with averaged pistons equals the exact engine",
         "the exact engine (closed-form phases) on the prototype at 26 L/min, which creeps",
         Tolerance(relative=1e-8, why="solve_ivp at rtol 1e-10, stops and restarts located as events"),
         numerical_averaged),
    Case("pistons-converge", "discrete pistons converge to the averaged model as their count grows",
         "the exact averaged engine; the displacement ripple of N pistons falls as N grows",
         Tolerance(absolute=0.02, why="the speed difference left by 79 pistons' displacement ripple (0.011)"),
         pistons_converge),
    Case("step-down-floor", "the step-down floor of a running rotor",
         "Eq. 10 + 12 integrated from the steady state by scipy's solve_ivp (DOP853, rtol 1e-12), the floor by "
         "Brent's method on the first trough",
         Tolerance(relative=1e-7, why="the integration's rtol 1e-12 and Brent's method to 1e-14"), step_down_floor),
    Case("ramp-down-time", "the shortest safe ramp down of the demand",
         "the undamped residual (w1 - w2)|sin u|/u, u = wn T/2 (docs/derivations.md section 16), its root by mpmath",
         Tolerance(relative=1e-7, why="the code is run at zeta = 1e-9, which moves the root by ~1e-8"),
         ramp_down_time),
    Case("paper-rig", "the paper's rig starts and runs without creep at 26 and 40 L/min at every fidelity",
         "the paper, Sec. III.C.2 and Fig. 5: the rig, AMESim and the theory run without creep at both flows",
         Tolerance(), paper_rig),
)


def case_named(name: str) -> Case:
    """The case called ``name``; KeyError names the known ones.

    Parameters
    ----------
    name
        the case's name

    Returns
    -------
    case : Case
        Case
    """
    for case in CASES:
        if case.name == name:
            return case
    raise KeyError(f"no verification case {name!r}; the cases are {', '.join(c.name for c in CASES)}")

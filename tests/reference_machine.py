"""The shipped prototype written out from the paper's equations alone (Eq. 1, 4, 5, 10, 12, 14),
not from hydrocreep's code: the machine the independent reference integrations of the tests
(tests/test_cavity.py, tests/test_load_changes.py) start from."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

TWO_PI = 2.0 * math.pi


@dataclasses.dataclass(frozen=True)
class Machine:
    """The shipped prototype (configs/prototype.yaml) at its low-flow point, SI, in the paper's
    symbols; keyword arguments change a value."""

    Q_B: float = 26 / 60000          # [m^3/s]
    P_A: float = 10e6                # [Pa]
    delta: float = math.radians(30)
    T_s: float = 30.1                # [N*m]
    T_c: float | None = 2.0          # [N*m]; None: Eq. 4 at breakaway
    J: float = 0.01
    V0: float = 1e-3
    beta: float = 1 / 1.7e9
    mu: float = 0.04
    C_d: float = 2.35e4
    C_f: float = 0.0537
    C_s: float = 4.26e-9
    impulse_factor: float = 1.0      # k: the breakaway impulse T_s - T_c scaled

    @property
    def displacements(self) -> tuple[float, float]:
        """Eq. 1: |V_A|, |V_B| [m^3/rev] for 9 pistons of 20 mm on R = 35 mm, gamma = 15 deg, equal ports."""
        k = 2 * (math.pi * 0.020**2 / 4) * 9 * 0.035 * math.tan(math.radians(15))
        alpha = math.radians(120)
        return k * math.sin(alpha / 2) * math.sin(self.delta), k * math.sin(alpha / 2) * math.sin(alpha / 2 + self.delta)

    @property
    def impulse(self) -> float:
        """k (T_s - T_c) [N*m]; T_c from Eq. 4 at the breakaway pressure of Eq. 14 if not given."""
        a, b = self.displacements
        T_c = self.T_c
        if T_c is None:
            P_B0 = (a * self.P_A - TWO_PI * self.T_s) / b
            T_c = self.C_f * (self.P_A * a + P_B0 * b) / TWO_PI
        return self.impulse_factor * (self.T_s - T_c)

    @property
    def start_pressure(self) -> float:
        """Eq. 12 at rest with J omega' = impulse: P_B0 [Pa]."""
        a, b = self.displacements
        return (a * self.P_A * (1 - self.C_f) - TWO_PI * self.impulse) / (b * (1 + self.C_f))

    def rates(self, omega: float, P_B: float, Q_B: float) -> tuple[float, float]:
        """(domega/dt, dP_B/dt) of Eq. 12 and Eq. 10."""
        a, b = self.displacements
        torque = (a * self.P_A * (1 - self.C_f) - b * P_B * (1 + self.C_f) - self.C_d * self.mu * omega * (a + b)) / TWO_PI
        flow = omega * b / TWO_PI - self.C_s * b * P_B / (TWO_PI * self.mu) - Q_B
        return torque / self.J, flow / (self.beta * self.V0)

    def steady(self, Q_B: float) -> tuple[float, float]:
        """(omega, P_B) with both rates zero: the two equations are linear, solved by numpy."""
        a, b = self.displacements
        matrix = np.array([[self.C_d * self.mu * (a + b), b * (1 + self.C_f)],
                           [b, -self.C_s * b / self.mu]])
        rhs = np.array([a * self.P_A * (1 - self.C_f), TWO_PI * Q_B])
        omega, P_B = np.linalg.solve(matrix, rhs)
        return float(omega), float(P_B)

    def inputs(self) -> tuple[Any, Any, Any]:
        from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

        return (Transformer(9, 0.020, 0.035, math.radians(15), *(math.radians(120),) * 3, self.J, self.V0, self.T_s,
                            self.C_d, self.C_f, self.C_s, self.T_c),
                Fluid(self.mu, self.beta), OperatingConditions(self.delta, self.P_A, self.Q_B))


def integrated_first_stop(m: Machine, model: str, sampled: bool = False, troughs: bool = False) -> float:
    """The first stop [s] of the start-up of ``m`` within three natural periods by solve_ivp,
    inf without one: slides (Eq. 10 + 12) until omega = 0 (the stop) or P_B = 0 falling; then
    P_B held at 0, the rotor by Eq. 12 at P_B = 0, until the void the load draws,
    V_c' = Q_B - omega b/2pi, is refilled (``cavity``) or the delivery omega b/2pi reaches Q_B
    (``clamp``); then a slide from P_B = 0 again. With ``sampled``, each slide's speed is also
    read from the integrator's dense output at 20,000 instants: the event's sign test looks only at
    the ends of each step, and a start-up near its creep boundary dips below zero speed for less
    than a step (the first negative sample's time is returned then). With ``troughs``, each slide's
    speed minima are located instead as events (the acceleration of Eq. 12 rising through 0), and a
    minimum below zero speed is a stop at that instant: the same check at a fraction of the cost of
    the samples. A trough of P_B that only
    touches 0 (the delivery already at least the demand there, so no void opens) is no cavity: the
    slide goes on. A phase's events are ignored for its first 1e-9 of the horizon: the boundary it
    starts on is the one the phase before ended on, not a new event."""
    a, b = m.displacements
    wn = math.sqrt((b * b * (1 + m.C_f) + m.C_d * m.C_s * (a + b) * b) / (TWO_PI**2 * m.J * m.beta * m.V0))  # Eq. 15
    end = 3.0 * TWO_PI / wn
    t, omega, pressure = 0.0, 0.0, m.start_pressure
    options: dict[str, Any] = {"method": "DOP853", "rtol": 1e-11, "atol": 1e-12, "dense_output": sampled}
    for _ in range(1000):   # a start-up of a few periods has a handful of phases: more is a fault here
        if t >= end:
            return math.inf
        begin = t
        def slide(_: float, y: np.ndarray) -> tuple[float, float]:
            return m.rates(y[0], y[1], m.Q_B)

        def stop(_: float, y: np.ndarray) -> float:
            return float(y[0])

        def empty(now: float, y: np.ndarray, since: float = begin) -> float:
            return 1.0 if now < since + 1e-9 * end else float(y[1])

        def trough(_: float, y: np.ndarray) -> float:
            return slide(_, y)[0]

        for event in (stop, empty):
            event.terminal, event.direction = True, -1   # type: ignore[attr-defined]
        trough.terminal, trough.direction = False, 1   # type: ignore[attr-defined]
        run = solve_ivp(slide, (t, end), [omega, pressure], events=[stop, empty, *([trough] if troughs else [])],
                        **options)
        if troughs and not run.t_events[0].size:
            below = [time for time, y in zip(run.t_events[2], run.y_events[2]) if y[0] < 0.0]
            if below:
                return float(below[0])
        if sampled:
            instants = np.linspace(t, float(run.t[-1]), 20_001)
            negative = np.nonzero(run.sol(instants)[0] < 0.0)[0]
            if negative.size and not run.t_events[0].size:
                return float(instants[negative[0]])
        if run.t_events[0].size:
            return float(run.t_events[0][0])
        if not run.t_events[1].size:
            return math.inf
        t, omega = float(run.t_events[1][0]), float(run.y_events[1][0][0])
        if m.Q_B - omega * b / TWO_PI <= 0.0:
            pressure = 0.0
            continue

        def held(_: float, y: np.ndarray) -> tuple[float, float]:
            torque = (a * m.P_A * (1 - m.C_f) - m.C_d * m.mu * y[0] * (a + b)) / TWO_PI
            return torque / m.J, m.Q_B - y[0] * b / TWO_PI

        def refilled(now: float, y: np.ndarray, since: float = t) -> float:
            if now < since + 1e-9 * end:
                return 1.0 if model == "cavity" else -1.0
            return float(y[1]) if model == "cavity" else float(y[0] * b / TWO_PI - m.Q_B)

        refilled.terminal, refilled.direction = True, -1 if model == "cavity" else 1   # type: ignore[attr-defined]
        run = solve_ivp(held, (t, end), [omega, 0.0], events=[refilled], **options)
        if not run.t_events[0].size:
            return math.inf
        t, omega, pressure = float(run.t_events[0][0]), float(run.y_events[0][0][0]), 0.0
    raise RuntimeError("the reference integration went through 1,000 phases")

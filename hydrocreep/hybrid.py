"""Numerical stick-slip integration, for what has no closed form: the discrete pistons, a
Stribeck friction curve and a throttle load. Also an independent check of the exact engine.

Modes, integrated with DOP853 (:mod:`hydrocreep.dop853`, scipy's algorithm) and switched by its
event location (terminal events, located to a few ulps of the time on the step's interpolant):

- slide: state ``(phi, omega, P_B)``; Eq. 12 for the rotor and Eq. 10 for port B, with the
  port displacements either averaged (``|V|/2pi``, Eq. 1) or summed over the pistons facing
  each port at the rotor angle phi (:func:`piston_displacements`);
- stick: ``omega = 0``, phi fixed, ``P_B`` from Eq. 10 without the rotor's flow; the rotor
  breaks away when the torque of Eq. 12 at rest reaches the impulse ``T_s - T_c`` (Coulomb
  friction) or the driving torque reaches ``T_s`` (Stribeck friction, continuous at rest);
- cavity (flow load, ``cavitation="cavity"``, mass-conserving): ``P_B = 0`` while a void of
  volume ``V_c`` is open, ``dV_c/dt = Q_B - omega D_B``; state ``(phi, omega, V_c)``, until the
  rotor has refilled it (``V_c`` back to 0);
- clamp (flow load, ``cavitation="clamp"``, a load that yields): ``P_B = 0`` while the rotor
  delivers less than the demand.

A throttle load needs neither: its orifice passes no flow at ``P_B = 0``, so Eq. 10 never
drives the load pressure below zero.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep import dynamics
from hydrocreep.dop853 import Event, solve
from hydrocreep.errors import InputError, ModelDomainError
from hydrocreep.stick_slip import CAVITY, CLAMP, SLIDE, STICK, SlideSystem

__all__ = ["Friction", "HybridResult", "Load", "PistonLayout", "PistonPorts", "piston_displacements", "piston_layout", "simulate_numerically"]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class PistonLayout:
    """Geometry for the discrete-piston model: N pistons of area pi d^2/4 on radius R.

    Port sectors, angles from the centre of port A (as Eq. 1 places them): A centred on 0,
    B centred on ``pi - alpha_T/2``, T on ``pi + alpha_B/2``.
    """

    pistons: int
    piston_area: float
    stroke_radius: float          # R tan(gamma) [m]
    wrap_angle_A: float
    wrap_angle_B: float
    wrap_angle_T: float
    swash_angle: float


def piston_layout(transformer: object, swash_angle: float) -> PistonLayout:
    """The piston layout of a design (a :class:`~hydrocreep.design.Transformer`, SI scalars)."""
    t = transformer
    return PistonLayout(int(t.piston_count), math.pi * float(t.piston_diameter) ** 2 / 4,  # type: ignore[attr-defined]
                        float(t.pitch_radius) * math.tan(float(t.swash_inclination)),  # type: ignore[attr-defined]
                        float(t.wrap_angle_A), float(t.wrap_angle_B), float(t.wrap_angle_T), float(swash_angle))  # type: ignore[attr-defined]


def piston_displacements(layout: PistonLayout, rotor_angle: float | FloatArray) -> tuple[FloatArray, FloatArray]:
    """Instantaneous displacement per radian of ports A and B, ``(D_A, D_B)`` [m^3/rad].

    Each piston at angle ``theta = phi + 2 pi i/N`` moves as ``x = R tan(gamma) cos(theta - delta)``;
    while it faces a port it exchanges ``A dx/dphi`` with it. Signs are those of Eq. 1's V_A and
    -V_B, so both are positive on average, and their means over a revolution are exactly
    ``|V_A|/2pi`` and ``|V_B|/2pi``.
    """
    L = layout
    phi = np.asarray(rotor_angle, dtype=float)[..., None]
    theta = phi + TWO_PI * np.arange(L.pistons) / L.pistons
    rate = -L.piston_area * L.stroke_radius * np.sin(theta - L.swash_angle)   # A dx/dphi
    # angle measured from the centre of port A into [-pi, pi)
    relative = np.mod(theta + math.pi, TWO_PI) - math.pi
    in_A = np.abs(relative) < L.wrap_angle_A / 2
    centre_B = math.pi - L.wrap_angle_T / 2
    in_B = np.abs(np.mod(theta - centre_B + math.pi, TWO_PI) - math.pi) < L.wrap_angle_B / 2
    return np.sum(rate * in_A, axis=-1), -np.sum(rate * in_B, axis=-1)


class PistonPorts:
    """:func:`piston_displacements` for one rotor angle at a time, fast: the integrator asks
    for it tens of thousands of times per simulated second, and numpy's per-call overhead made
    it 25 us a call.

    Between the angles at which a piston crosses a port edge the set of pistons facing each
    port is fixed, so each displacement is ``p sin(phi) + q cos(phi)``; and the pattern repeats
    every piston pitch ``2 pi/N``. The edges give at most four segments a pitch; ``p`` and
    ``q`` of each come from :func:`piston_displacements` itself, at two angles inside it.
    """

    def __init__(self, layout: PistonLayout) -> None:
        import bisect

        self._bisect = bisect.bisect_right
        self.pitch = TWO_PI / layout.pistons
        centre_B = math.pi - layout.wrap_angle_T / 2
        edges = (-layout.wrap_angle_A / 2, layout.wrap_angle_A / 2, centre_B - layout.wrap_angle_B / 2,
                 centre_B + layout.wrap_angle_B / 2)
        cuts: list[float] = []
        for cut in sorted({math.fmod(math.fmod(edge, self.pitch) + self.pitch, self.pitch) for edge in edges} | {0.0}):
            # edges that fall together (equal ports) are one transition, not slivers of rounding
            if not cuts or cut - cuts[-1] > 1e-9 * self.pitch:
                cuts.append(cut)
        if len(cuts) > 1 and self.pitch - cuts[-1] <= 1e-9 * self.pitch:
            cuts.pop()
        self.starts = cuts
        bounds = [*cuts, self.pitch]
        self.coefficients = []
        for low, high in itertools.pairwise(bounds):
            probe = np.array([low + 0.25 * (high - low), low + 0.75 * (high - low)])
            D_A, D_B = piston_displacements(layout, probe)
            basis = np.column_stack([np.sin(probe), np.cos(probe)])
            p_A, q_A = np.linalg.solve(basis, D_A)
            p_B, q_B = np.linalg.solve(basis, D_B)
            self.coefficients.append((float(p_A), float(q_A), float(p_B), float(q_B)))

    def __call__(self, phi: float) -> tuple[float, float]:
        return self.continued(self.segment(phi), phi)

    def segment(self, phi: float) -> tuple[float, float, float, float, float]:
        """The segment that holds ``phi`` (or starts there): its coefficients and the start of
        its pitch, ``(p_A, q_A, p_B, q_B, base)``."""
        turns = math.floor(phi / self.pitch)
        base = turns * self.pitch
        local = phi - base
        if local >= self.pitch:  # rounding of the floor
            base, local = base + self.pitch, local - self.pitch
        return (*self.coefficients[self._bisect(self.starts, local) - 1], base)

    @staticmethod
    def continued(segment: tuple[float, float, float, float, float], phi: float) -> tuple[float, float]:
        """The displacements of ``segment`` at ``phi``, continued smoothly past its ends (for
        an integrator that steps up to a transition and must not see its jump)."""
        p_A, q_A, p_B, q_B, base = segment
        local = phi - base
        sine, cosine = math.sin(local), math.cos(local)
        return p_A * sine + q_A * cosine, p_B * sine + q_B * cosine


@dataclass(frozen=True)
class Friction:
    """Sliding friction: ``coulomb`` (Eq. 4 + 5, as Eq. 12) or ``stribeck``: the friction falls
    from T_s at rest to the Coulomb level as ``exp(-(omega/stribeck_speed)^exponent)``."""

    model: str = "coulomb"
    stribeck_speed: float = 1.0   # [rad/s]
    exponent: float = 2.0


@dataclass(frozen=True)
class Load:
    """The load at port B: a ``flow`` demand Q_B, or a ``throttle`` Q_B = K sqrt(P_B)."""

    model: str = "flow"
    throttle_coefficient: float = 0.0   # K [m^3/s/Pa^0.5]


@dataclass
class HybridResult:
    """A numerically integrated response: samples and the switching instants."""

    time: FloatArray
    speed: FloatArray
    pressure: FloatArray
    state: NDArray[np.object_]
    stop_times: list[float]
    restart_times: list[float]
    clamped_time: float
    #: the void volume V_c at ``time`` [m^3] (0 outside a cavity)
    cavity_volume: FloatArray | None = None
    #: the largest void volume [m^3] (at a crossing of delivery and demand, or a piston
    #: transition) and the time that cavity refilled [s] (inf: never; NaN: no cavity)
    largest_cavity: float = 0.0
    largest_cavity_refill: float = math.nan


def piston_breakaway_pressure(system: SlideSystem, pistons: PistonPorts, angle: float,
                              friction: Friction = Friction()) -> float | None:
    """The load pressure [Pa] at which the pistons facing the ports at rotor ``angle`` [rad] break
    the rotor away (Eq. 12 at rest with the pistons' displacements, linear in P_B), or None where
    no positive load pressure does (port B's pistons displace nothing there, or port A's cannot
    overcome the static friction)."""
    s = system
    D_A, D_B = pistons(angle)
    if not D_B > 0:
        return None
    if friction.model == "stribeck":
        pressure = (s.supply_pressure * D_A - s.static_friction_torque) / D_B
    else:
        C_f = s.mechanical_loss
        pressure = (s.supply_pressure * D_A * (1 - C_f) - s.impulse_torque) / (D_B * (1 + C_f))
    return pressure if pressure > 0 else None


def simulate_numerically(
    system: SlideSystem, duration: float, *, layout: PistonLayout | None = None, friction: Friction = Friction(),
    load: Load = Load(), cavitation: str = "clamp", rtol: float = 1e-10, samples_per_period: int = 200,
    progress: object | None = None, locate_transitions: bool = True, start_angle: float | None = None,
) -> HybridResult:
    """Integrate the hybrid system from the start state (breakaway at t = 0) to ``duration`` [s].

    ``layout`` selects the discrete-piston model (None: averaged displacements); ``progress``
    may be a callable taking the fraction done. ``locate_transitions=False`` steps over the
    piston-port transitions with small steps instead of stopping at each (10x slower; kept as
    the cross-check of the fast path). ``start_angle`` [rad] is the rotor angle at breakaway
    (pistons only): the rotor breaks away there at the load pressure where the pistons' own
    torque reaches the breakaway level, so each angle starts in its own start state; None
    starts at angle 0 in the averaged model's start state; it must lie within one revolution
    (an angle of 1e20 rad has no digits left below a piston pitch).
    """
    if start_angle is not None and not abs(start_angle) <= TWO_PI:
        raise InputError(f"the start angle must lie within one revolution, -360 to 360 deg; got "
                         f"{math.degrees(start_angle):.6g} deg")
    s = system
    beta_V0 = s.compressibility * s.fluid_volume
    J, mu, C_f = s.rotor_inertia, s.viscosity, s.mechanical_loss
    viscous = float(dynamics.viscous_friction_torque(s.a, s.b, 1.0, mu, s.viscous_loss))  # per rad/s (Eq. 5)
    leak = s.leakage_coefficient * s.b / (TWO_PI * mu)
    P_A = s.supply_pressure

    averaged = (s.a / TWO_PI, s.b / TWO_PI)
    pistons = PistonPorts(layout) if layout is not None else None

    # the segment the integration is in: its formula holds, continued, until the transition
    current: list[Any] = [None]

    def ports(phi: float) -> tuple[float, float]:
        if pistons is None:
            return averaged
        if current[0] is None:
            return pistons(phi)
        return PistonPorts.continued(current[0], phi)

    def demand(P_B: float) -> float:
        if load.model == "throttle":
            return load.throttle_coefficient * math.sqrt(max(P_B, 0.0))
        return s.load_flow

    def friction_torque(omega: float, D_A: float, D_B: float, P_B: float) -> float:
        coulomb = C_f * (P_A * D_A + P_B * D_B)
        if friction.model == "stribeck":
            try:
                weight = math.exp(-((abs(omega) / friction.stribeck_speed) ** friction.exponent))
            except OverflowError:  # a trial stage far beyond the Stribeck speed
                weight = 0.0
            coulomb = coulomb + (s.static_friction_torque - coulomb) * weight
        return coulomb + viscous * omega

    # The progress advances with the simulated time: the right-hand side sees every time the
    # integrator reaches, so it reports each 1/200 of the duration as it is passed.
    # Trial times of a step can run ahead of the accepted ones: what is reported only grows.
    next_report = [duration / 200.0]
    reported = [0.0]

    def report(t: float) -> None:
        if progress is not None and t > reported[0]:
            reported[0] = t
            progress(min(t / duration, 1.0))  # type: ignore[operator]

    def tick(t: float) -> None:
        if t >= next_report[0]:
            report(t)
            next_report[0] = t + duration / 200.0

    def slide(t: float, y: list[float]) -> list[float]:
        tick(t)
        phi, omega, P_B = y
        D_A, D_B = ports(phi)
        torque = P_A * D_A - P_B * D_B - friction_torque(omega, D_A, D_B, P_B)
        return [omega, torque / J, (omega * D_B - leak * P_B - demand(P_B)) / beta_V0]

    def clamp(t: float, y: list[float]) -> list[float]:
        tick(t)
        phi, omega = y[0], y[1]
        D_A, D_B = ports(phi)
        rates = [omega, (P_A * D_A - friction_torque(omega, D_A, D_B, 0.0)) / J]
        if len(y) == 3:   # the cavity: its void grows by the demand the rotor does not meet
            rates.append(demand(0.0) - omega * D_B)
        return rates

    def stick(t: float, y: list[float]) -> list[float]:
        tick(t)
        return [(-leak * y[0] - demand(y[0])) / beta_V0]

    def breakaway_margin(phi: float, P_B: float) -> float:
        D_A, D_B = ports(phi)
        if friction.model == "stribeck":
            return P_A * D_A - P_B * D_B - s.static_friction_torque
        return P_A * D_A * (1 - C_f) - P_B * D_B * (1 + C_f) - s.impulse_torque

    def stops(_: float, y: list[float]) -> float:
        return y[1]

    def cavitates(_: float, y: list[float]) -> float:
        return y[2]

    def delivers(_: float, y: list[float]) -> float:
        _D_A, D_B = ports(y[0])
        return y[1] * D_B - demand(0.0)

    def refills(_: float, y: list[float]) -> float:
        return y[2]

    period = TWO_PI / max(s.natural_frequency, 1e-9)
    max_step = period / samples_per_period
    # With pistons, D_A and D_B jump where a piston crosses a port edge. Those angles are
    # located as events and the integration restarts there, so that no step straddles a jump
    # (stepping over them cost ~8 rejected steps each, and a step of an eighth of the pitch
    # throughout); the samples come from the integrator's dense output on a fixed grid.
    segmented = pistons is not None and locate_transitions
    if pistons is not None and not segmented:
        # resolve each piston's passage over a port edge: a step of a fraction of the pitch
        max_step = min(max_step, pistons.pitch / max(abs(s.steady_speed), 1.0) / 8)
    grid = np.append(np.arange(0.0, duration, max_step), duration).tolist() if segmented else None

    def next_edge(phi: float) -> float:
        """The first transition angle beyond phi (one just reached, within rounding, is past)."""
        assert pistons is not None
        margin = 1e-9 * pistons.pitch
        turns = math.floor(phi / pistons.pitch)
        for shift in (0, 1, 2):
            for start in pistons.starts:
                edge = (turns + shift) * pistons.pitch + start
                if edge > phi + margin:
                    return edge
        raise AssertionError("unreachable: every pitch holds a transition")

    step_size: list[float | None] = [None]

    def integrate(fun: Any, t0: float, y0: list[float], events: list[Event], atol: list[float],
                  phi0: float | None = None) -> tuple[FloatArray, FloatArray, float, list[float], int | None]:
        """One solve from t0: (times, states (one row a state variable), end time, end state,
        index of the event that ended it)."""
        if segmented and phi0 is not None:
            assert pistons is not None  # segmented only with pistons
            edge = next_edge(phi0)
            current[0] = pistons.segment(0.5 * (phi0 + edge))

            def crossing(_: float, y: list[float]) -> float:
                return y[0] - edge

            # restart with the step size the last segment ended with: a fresh start would
            # guess small and climb, with rejected steps, at every one of the transitions
            solution = solve(fun, t0, y0, duration, rtol=rtol, atol=atol, max_step=period / 4,
                             events=[*events, (crossing, 1)], samples=grid,
                             first_step=None if step_size[0] is None else min(step_size[0], duration - t0))
            if len(solution.times) >= 3:
                step_size[0] = min(solution.times[-2] - solution.times[-3], period / 4)
            # each segment's samples begin with its start state and end with its end state, so
            # the trace holds t = 0 and every transition
            times = [t0, *solution.sample_times, solution.t_final]
            states = [y0, *solution.samples, solution.y_final]
        else:
            solution = solve(fun, t0, y0, duration, rtol=rtol, atol=atol, max_step=max_step, events=events)
            times, states = solution.times, solution.states
        current[0] = None
        if solution.status == -1:
            raise ModelDomainError(f"the numerical integration failed at t = {solution.t_final:.6g} s: {solution.message}")
        return np.array(times), np.array(states).T, solution.t_final, solution.y_final, solution.event

    times: list[FloatArray] = []
    speeds: list[FloatArray] = []
    pressures: list[FloatArray] = []
    states: list[NDArray[np.object_]] = []
    stop_times: list[float] = []
    restart_times: list[float] = []
    clamped = 0.0
    volumes: list[FloatArray] = []
    void = peak = largest = 0.0   # the open void, its largest so far, the largest of the run [m^3]
    direction = 0                 # the delivery-demand crossing the cavity waits for (0: from its sign)
    refilled = math.nan
    t, phi, omega, P_B, mode = 0.0, float(start_angle or 0.0), 0.0, s.start_pressure, SLIDE
    if friction.model == "stribeck":
        P_B = (P_A * s.a - TWO_PI * s.static_friction_torque) / s.b   # breaks away at T_s
    if pistons is not None and start_angle is not None:
        found = piston_breakaway_pressure(s, pistons, phi, friction)
        if found is None:
            raise InputError(f"at a rotor angle of {math.degrees(phi):.4g} deg the pistons facing port A cannot "
                             "overcome the static friction with a positive load pressure: the rotor does not "
                             "break away there")
        P_B = found
    while t < duration:
        if mode == SLIDE:
            held = cavitation in ("cavity", "clamp") and load.model == "flow"
            events: list[Event] = [(stops, -1), (cavitates, -1)] if held else [(stops, -1)]
            t_s, y_s, t, end, which = integrate(slide, t, [phi, omega, P_B], events, [1e-9, 1e-9, 1e-3], phi)
            times.append(t_s)
            speeds.append(y_s[1])
            pressures.append(y_s[2])
            volumes.append(np.zeros_like(t_s))
            states.append(np.full(t_s.shape, SLIDE, dtype=object))
            phi, omega, P_B = end
            if which == 0:
                mode, omega = STICK, 0.0
                stop_times.append(t)
            elif which is not None and which < len(events):
                mode, P_B, void = (CAVITY if cavitation == "cavity" else CLAMP), 0.0, 0.0
        elif mode == STICK:
            def released(_: float, y: list[float], phi: float = phi) -> float:
                return breakaway_margin(phi, y[0])

            stuck = solve(stick, t, [P_B], duration, rtol=rtol, atol=[1e-3], max_step=max(max_step, period / 20),
                          events=[(released, 1)])
            if stuck.status == -1:
                raise ModelDomainError(f"the numerical integration failed at t = {stuck.t_final:.6g} s: {stuck.message}")
            t_s = np.array(stuck.times)
            times.append(t_s)
            speeds.append(np.zeros_like(t_s))
            pressures.append(np.array(stuck.states)[:, 0])
            volumes.append(np.zeros_like(t_s))
            states.append(np.full(t_s.shape, STICK, dtype=object))
            t, P_B = stuck.t_final, stuck.y_final[0]
            if stuck.status == 1:
                mode = SLIDE
                restart_times.append(t)
        elif mode == CLAMP:
            start = t
            t_s, y_s, t, end, which = integrate(clamp, t, [phi, omega], [(delivers, 1)], [1e-9, 1e-9], phi)
            times.append(t_s)
            speeds.append(y_s[1])
            pressures.append(np.zeros_like(t_s))
            volumes.append(np.zeros_like(t_s))
            states.append(np.full(t_s.shape, CLAMP, dtype=object))
            clamped += t - start
            phi, omega = end
            if which == 0:
                mode, P_B = SLIDE, 0.0
        else:
            # The void's local maxima are where the delivery overtakes the demand (an upward
            # crossing of omega D_B - Q_B) or at a piston transition, where D_B jumps: both end
            # a solve, so the largest is taken from the engine's own ends, never from samples.
            # The crossing event is armed in the direction the balance can next cross, so that a
            # restart at the crossing just found does not stop again at once.
            start = t
            if direction == 0:   # entering the cavity, or past a piston transition
                direction = 1 if delivers(t, [phi, omega]) < 0.0 else -1
            t_s, y_s, t, end, which = integrate(clamp, t, [phi, omega, void], [(refills, -1), (delivers, direction)],
                                                [1e-9, 1e-9, 1e-12], phi)
            times.append(t_s)
            speeds.append(y_s[1])
            pressures.append(np.zeros_like(t_s))
            volumes.append(y_s[2])
            states.append(np.full(t_s.shape, CAVITY, dtype=object))
            clamped += t - start
            phi, omega, void = end
            peak = max(peak, void)
            # at the crossing just found the balance is zero to rounding: the next is the other way
            direction = -direction if which == 1 else 0
            if which == 0:
                if peak > largest:
                    largest, refilled = peak, t
                mode, P_B, void, peak = SLIDE, 0.0, 0.0, 0.0
        report(t)
    if mode == CAVITY and peak > largest:   # a cavity still open at the end
        largest, refilled = peak, math.inf
    return HybridResult(np.concatenate(times), np.concatenate(speeds), np.concatenate(pressures),
                        np.concatenate(states), stop_times, restart_times, clamped, np.concatenate(volumes),
                        largest, refilled)

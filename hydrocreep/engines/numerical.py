"""Numerical stick-slip integration, for what has no closed form: the discrete pistons, a
Stribeck friction curve and a throttle load. Also an independent check of the exact engine.

Modes, integrated with DOP853 (:mod:`hydrocreep.engines.dop853`, scipy's algorithm) and switched by its
event location (terminal events, located to a few ulps of the time on the step's interpolant):

- slide: state ``(phi, omega, P_B)``; Eq. 12 for the rotor and Eq. 10 for port B, with the
  port displacements either averaged (``|V|/2pi``, Eq. 1) or summed over the pistons facing
  each port at the rotor angle phi (:func:`hydrocreep.model.pistons.piston_displacements`);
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

Under a measured supply (:class:`~hydrocreep.model.supply.SupplyTrace`) P_A(t) replaces the
point's P_A in Eq. 4, Eq. 12 and the breakaway balance, its samples end solves, and the run
starts stuck at t = 0: the rotor breaks away when ``a P_A(t) - b P_B = 2 pi T_s`` is first met
(a flow load's resting rotor waits at the cavitation floor meanwhile, its void growing).

:class:`NumericalModel` holds the right-hand sides (callable without the loop); the loop that
solves mode after mode and switches between them is :func:`simulate_numerically`'s.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypedDict

import numpy as np
from numpy.typing import NDArray

from hydrocreep.engines.dop853 import TOO_MANY_STEPS, Event, Solution, solve
from hydrocreep.engines.exact import CAVITY, CLAMP, SLIDE, STICK, SlideSystem
from hydrocreep.engines.trace import TraceResult
from hydrocreep.errors import InputError, LimitError, ModelDomainError
from hydrocreep.model import dynamics
from hydrocreep.model.demand import LoadChange, ordered_changes
from hydrocreep.model.modes import Cavitation, FrictionLaw, LoadModel
from hydrocreep.model.pistons import PistonLayout, piston_displacements, piston_layout
from hydrocreep.model.supply import SupplyTrace

__all__ = ["DemandSchedule", "Friction", "Load", "LoadChange", "NumericalModel", "NumericalResult", "PistonLayout", "PistonPorts", "WorkBudget", "piston_displacements", "piston_layout", "simulate_numerically"]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi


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
        its pitch, ``(p_A, q_A, p_B, q_B, base)``.

        Parameters
        ----------
        phi
            rotor angle, [rad]

        Returns
        -------
        p_A : float
            port A's coefficient of ``sin(phi)`` in ``p sin(phi) + q cos(phi)``, [m^3/rad]
        q_A : float
            port A's coefficient of ``cos(phi)``, [m^3/rad]
        p_B : float
            port B's coefficient of ``sin(phi)``, [m^3/rad]
        q_B : float
            port B's coefficient of ``cos(phi)``, [m^3/rad]
        base : float
            the start of its pitch, [rad]
        """
        turns = math.floor(phi / self.pitch)
        base = turns * self.pitch
        local = phi - base
        if local >= self.pitch:  # rounding of the floor
            base, local = base + self.pitch, local - self.pitch
        return (*self.coefficients[self._bisect(self.starts, local) - 1], base)

    @staticmethod
    def continued(segment: tuple[float, float, float, float, float], phi: float) -> tuple[float, float]:
        """The displacements of ``segment`` at ``phi``, continued smoothly past its ends (for
        an integrator that steps up to a transition and must not see its jump).

        Parameters
        ----------
        segment
            ``(p_A, q_A, p_B, q_B, base)`` of :meth:`segment`, [m^3/rad] and [rad]
        phi
            rotor angle, [rad]

        Returns
        -------
        D_A : float
            displacement per radian of port A, [m^3/rad]
        D_B : float
            displacement per radian of port B, [m^3/rad]
        """
        p_A, q_A, p_B, q_B, base = segment
        local = phi - base
        sine, cosine = math.sin(local), math.cos(local)
        return p_A * sine + q_A * cosine, p_B * sine + q_B * cosine


@dataclass(frozen=True)
class Friction:
    """Sliding friction: ``coulomb`` (Eq. 4 + 5, as Eq. 12) or ``stribeck``: the friction falls
    from T_s at rest to the Coulomb level as ``exp(-(omega/stribeck_speed)^exponent)``."""

    model: FrictionLaw = FrictionLaw.COULOMB
    stribeck_speed: float = 1.0   # [rad/s]
    exponent: float = 2.0


@dataclass(frozen=True)
class Load:
    """The load at port B: a ``flow`` demand Q_B, or a ``throttle`` Q_B = K sqrt(P_B)."""

    model: LoadModel = LoadModel.FLOW
    throttle_coefficient: float = 0.0   # K [m^3/s/Pa^0.5]


@dataclass
class NumericalResult:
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
    #: per load change: (time [s], new load flow [m^3/s], lowest speed after it [rad/s], stops, each until the next change or the end)
    load_changes: list[tuple[float, float, float, int, float]] = field(default_factory=list)
    #: the rotor angle phi at ``time`` [rad]
    rotor_angle: FloatArray | None = None
    #: (time [s], rotor angle [rad]) where the stuck rotor's load pressure reached 0 before the
    #: pistons there could break it away: it stays at rest from then on (None: no stall)
    stalled: tuple[float, float] | None = None
    #: when the rotor first broke away [s]: 0 for a start at breakaway, later for a start at rest
    #: under a measured supply (:class:`~hydrocreep.model.supply.SupplyTrace`); NaN: never
    breakaway_time: float = 0.0

    def trace_result(self, start_angle: float | None = None) -> TraceResult:
        """The response as a :class:`~hydrocreep.engines.trace.TraceResult`, at the engine's own
        solution points (:meth:`~hydrocreep.engines.trace.TraceResult.resampled` puts it on a grid).

        Parameters
        ----------
        start_angle
            the rotor angle at breakaway, [rad]; None for 0

        Returns
        -------
        trace : TraceResult
            the response, SI
        """
        states = {"speed": self.speed, "load_pressure": self.pressure,
                  "cavity_volume": np.zeros_like(self.time) if self.cavity_volume is None else self.cavity_volume}
        if self.rotor_angle is not None:
            states["rotor_angle"] = self.rotor_angle
        return TraceResult("numerical", self.time, states, self.state, self.stop_times, self.restart_times,
                           self.load_changes, self.clamped_time, (self.largest_cavity, self.largest_cavity_refill),
                           start_angle)


def piston_breakaway_pressure(system: SlideSystem, pistons: PistonPorts, angle: float,
                              friction: Friction = Friction()) -> float | None:
    """The load pressure [Pa] at which the pistons facing the ports at rotor ``angle`` [rad] break
    the rotor away (Eq. 12 at rest with the pistons' displacements, linear in P_B), or None where
    no positive load pressure does (port B's pistons displace nothing there, or port A's cannot
    overcome the static friction).

    Parameters
    ----------
    system
        SlideSystem, the point's constants (SI)
    pistons
        PistonPorts, the pistons' displacements
    angle
        rotor angle, [rad]
    friction
        Friction, the sliding friction law

    Returns
    -------
    P_B : float | None
        breakaway load pressure, [Pa]; None where there is none
    """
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




@dataclass(frozen=True)
class DemandSchedule:
    """The load's demand Q_B(t) [m^3/s] of a flow load with load changes: piecewise linear,
    one piece ``(start [s], flow at start [m^3/s], slope [m^3/s^2])`` from each knot to the next.

    A step's instant starts the piece after it; a ramp starts one piece and ends where the next
    starts. The integration never lets a step straddle a knot (:meth:`DemandSchedule.knots`).
    """

    pieces: tuple[tuple[float, float, float], ...]

    @classmethod
    def of(cls, initial_flow: float, changes: Sequence[LoadChange]) -> DemandSchedule:
        """From the point's flow [m^3/s] at t = 0 and the changes (in any order; checked by
        :func:`hydrocreep.model.demand.ordered_changes`).

        Parameters
        ----------
        initial_flow
            Q_B at t = 0, [m^3/s]
        changes
            the load changes, ``(time [s], flow [m^3/s], ramp time [s])`` each

        Returns
        -------
        schedule : DemandSchedule
            the demand as pieces of time
        """
        pieces = [(0.0, float(initial_flow), 0.0)]
        for at, flow, over in ordered_changes(changes):
            start, value, slope = pieces[-1]   # at >= start: ordered_changes ends each ramp in time
            now = value + slope * (at - start) if slope else value
            if at == start and slope == 0.0:
                pieces.pop()
            if over > 0.0:
                pieces += [(at, now, (flow - now) / over), (at + over, flow, 0.0)]
            else:
                pieces.append((at, flow, 0.0))
        return cls(tuple(pieces))

    def piece_at(self, t: float) -> int:
        """The piece that holds ``t`` [s] (the one that starts there, at a knot).

        Parameters
        ----------
        t
            time, [s]

        Returns
        -------
        piece : int
            the piece's index, [-]
        """
        return max(bisect.bisect_right([piece[0] for piece in self.pieces], t) - 1, 0)

    def flow(self, t: float, piece: int | None = None) -> float:
        """Q_B [m^3/s] at ``t`` [s]; in ``piece``, its formula continued past its ends.

        Parameters
        ----------
        t
            time, [s]
        piece
            the piece whose formula is used; None for the one that holds ``t``

        Returns
        -------
        Q_B : float
            load flow, [m^3/s]
        """
        start, value, slope = self.pieces[self.piece_at(t) if piece is None else piece]
        return value + slope * (t - start) if slope else value

    def knots(self) -> list[float]:
        """The instants [s] after 0 where the demand's formula changes.

        Returns
        -------
        knots : list[float]
            the instants, ascending, [s]
        """
        return [piece[0] for piece in self.pieces if piece[0] > 0.0]


class NumericalModel:
    """The right-hand sides of the stick-slip system at one operating point, without the integration
    loop: the rates of each mode, the port displacements, the demand, the friction torque and
    the breakaway margin, in SI units, each callable on its own (say, for a periodic steady
    state with the pistons resolved).

    ``layout`` selects the discrete-piston model (None: the averaged displacements of Eq. 1);
    ``changes`` change a flow load's demand over time (:class:`DemandSchedule`); ``supply``
    gives P_A(t) (:class:`~hydrocreep.model.supply.SupplyTrace`; None: the point's constant P_A).
    While an integration steps through one piston segment it sets :attr:`segment`, and the
    displacements are that segment's formula continued (no jump inside a step); None (the
    default) evaluates the pistons at the angle itself. :attr:`piece` does the same for the
    demand's pieces, :attr:`supply_piece` for the supply's.
    """

    def __init__(self, system: SlideSystem, layout: PistonLayout | None = None, friction: Friction = Friction(),
                 load: Load = Load(), changes: Sequence[LoadChange] = (), supply: SupplyTrace | None = None) -> None:
        s = system
        self.system, self.friction, self.load, self.supply = s, friction, load, supply
        self.supply_piece: int | None = None
        if changes and load.model != "flow":
            raise InputError("load changes change a flow load's demand; a throttle load takes none")
        self.schedule = DemandSchedule.of(s.load_flow, changes) if changes else None
        #: the load changes, checked, in time order
        self.changes = ordered_changes(changes)
        self.piece: int | None = None
        self.beta_V0 = s.compressibility * s.fluid_volume          # [m^3/Pa]
        #: the viscous torque per speed (Eq. 5) [N*m*s/rad]
        self.viscous = float(dynamics.viscous_friction_torque(s.a, s.b, 1.0, s.viscosity, s.viscous_loss))
        #: port B's leakage per load pressure (Eq. 10) [m^3/(s*Pa)]
        self.leak = s.leakage_coefficient * s.b / (TWO_PI * s.viscosity)
        self.averaged = (s.a / TWO_PI, s.b / TWO_PI)
        if layout is not None and s.floor != 0.0:
            raise InputError("a tank pressure (operating_points[].tank_pressure) is modelled by the averaged engines "
                             "only: the numerical engine's discrete pistons does not model it yet")
        self.pistons = PistonPorts(layout) if layout is not None else None
        self.segment: tuple[float, float, float, float, float] | None = None

    def ports(self, phi: float) -> tuple[float, float]:
        """(D_A, D_B) [m^3/rad] at the rotor angle ``phi`` [rad]: ``|V|/2pi`` averaged (Eq. 1), or
        the pistons facing each port (:class:`PistonPorts`).

        Parameters
        ----------
        phi
            rotor angle, [rad]

        Returns
        -------
        D_A : float
            displacement per radian of port A, [m^3/rad]
        D_B : float
            displacement per radian of port B, [m^3/rad]
        """
        if self.pistons is None:
            return self.averaged
        if self.segment is None:
            return self.pistons(phi)
        return PistonPorts.continued(self.segment, phi)

    def demand(self, P_B: float, t: float) -> float:
        """The load's flow Q_B [m^3/s] at the load pressure ``P_B`` [Pa] and time ``t`` [s]: the
        point's constant flow, the load changes' :class:`DemandSchedule`, or a throttle's
        ``K sqrt(P_B)``.

        Parameters
        ----------
        P_B
            load pressure, [Pa]
        t
            time, [s]

        Returns
        -------
        Q_B : float
            load flow, [m^3/s]
        """
        if self.load.model == "throttle":
            return self.load.throttle_coefficient * math.sqrt(max(P_B, 0.0))
        if self.schedule is not None:
            return self.schedule.flow(t, self.piece)
        return self.system.load_flow

    def supply_pressure(self, t: float) -> float:
        """P_A [Pa] at ``t`` [s]: the point's, or the supply trace's (in :attr:`supply_piece`).

        Parameters
        ----------
        t
            time, [s]

        Returns
        -------
        P_A : float
            supply pressure, [Pa]
        """
        if self.supply is None:
            return self.system.supply_pressure
        return self.supply.pressure(t, self.supply_piece)

    def friction_torque(self, omega: float, D_A: float, D_B: float, P_B: float, P_A: float | None = None) -> float:
        """The friction torque [N*m] while sliding at ``omega`` [rad/s]: Coulomb (Eq. 4, at the
        supply pressure ``P_A`` [Pa], the point's by default) plus viscous (Eq. 5); with Stribeck
        friction the Coulomb part rises to T_s at rest.

        Parameters
        ----------
        omega
            rotor speed, [rad/s]
        D_A
            displacement per radian of port A, [m^3/rad]
        D_B
            displacement per radian of port B, [m^3/rad]
        P_B
            load pressure, [Pa]
        P_A
            supply pressure, [Pa]; None for the point's

        Returns
        -------
        torque : float
            friction torque, [N*m]
        """
        s = self.system
        P_A = s.supply_pressure if P_A is None else P_A
        coulomb = s.mechanical_loss * (P_A * D_A + P_B * D_B)
        if self.friction.model == "stribeck":
            try:
                weight = math.exp(-((abs(omega) / self.friction.stribeck_speed) ** self.friction.exponent))
            except OverflowError:  # a trial stage far beyond the Stribeck speed
                weight = 0.0
            coulomb = coulomb + (s.static_friction_torque - coulomb) * weight
        return coulomb + self.viscous * omega

    def slide_rates(self, phi: float, omega: float, P_B: float, t: float) -> list[float]:
        """(dphi/dt [rad/s], domega/dt [rad/s^2], dP_B/dt [Pa/s]) while sliding: Eq. 12 for the
        rotor, Eq. 10 for port B.

        Parameters
        ----------
        phi
            rotor angle, [rad]
        omega
            rotor speed, [rad/s]
        P_B
            load pressure, [Pa]
        t
            time, [s]

        Returns
        -------
        rates : list[float]
            ``[dphi/dt [rad/s], domega/dt [rad/s^2], dP_B/dt [Pa/s]]``
        """
        s = self.system
        D_A, D_B = self.ports(phi)
        P_A = self.supply_pressure(t)
        torque = P_A * D_A - P_B * D_B - self.friction_torque(omega, D_A, D_B, P_B, P_A)
        return [omega, torque / s.rotor_inertia, (omega * D_B - self.leak * P_B - self.demand(P_B, t)) / self.beta_V0]

    def slide_partials(self, phi: float) -> tuple[float, float, float, float]:
        """The partial derivatives of :meth:`slide_rates`' ``(domega/dt, dP_B/dt)`` with respect to
        ``(omega, P_B)`` at the rotor angle ``phi`` [rad], for Coulomb friction, a constant flow
        load and a constant supply (the running-smoothness orbit's model): Eq. 12 and Eq. 10 are
        affine in the state there, so the partials depend on the angle alone (through D_B).

        Parameters
        ----------
        phi
            rotor angle, [rad]

        Returns
        -------
        a_omega : float
            d(domega/dt)/domega: minus the viscous torque per speed (Eq. 5) over J, [1/s]
        a_P : float
            d(domega/dt)/dP_B: minus (1 + C_f) D_B / J (Eq. 12 with Eq. 4), [rad/(s^2*Pa)]
        p_omega : float
            d(dP_B/dt)/domega: D_B / (beta V_0) (Eq. 10), [Pa/rad]
        p_P : float
            d(dP_B/dt)/dP_B: minus the leakage per pressure over beta V_0 (Eq. 10), [1/s]
        """
        if self.friction.model != "coulomb" or self.load.model != "flow" or self.supply is not None:
            raise ValueError("the partials are of Coulomb friction, a flow load and a constant supply")
        s = self.system
        _, D_B = self.ports(phi)
        return (-self.viscous / s.rotor_inertia, -(1.0 + s.mechanical_loss) * D_B / s.rotor_inertia,
                D_B / self.beta_V0, -self.leak / self.beta_V0)

    def held_rates(self, phi: float, omega: float, t: float, cavity: bool = False) -> list[float]:
        """(dphi/dt, domega/dt) while P_B is held at the cavitation floor (clamp or cavity: Eq. 12 at
        P_B = 0, or at -P_T under a back pressure), and
        with ``cavity`` the void's growth dV_c/dt [m^3/s], the demand the rotor does not meet.

        Parameters
        ----------
        phi
            rotor angle, [rad]
        omega
            rotor speed, [rad/s]
        t
            time, [s]
        cavity
            whether the void's growth is a state too

        Returns
        -------
        rates : list[float]
            ``[dphi/dt [rad/s], domega/dt [rad/s^2]]``, and ``dV_c/dt [m^3/s]`` with ``cavity``
        """
        s = self.system
        D_A, D_B = self.ports(phi)
        floor = s.floor
        P_A = self.supply_pressure(t)
        torque = P_A * D_A - floor * D_B - self.friction_torque(omega, D_A, D_B, floor, P_A)
        rates = [omega, torque / s.rotor_inertia]
        if cavity:
            rates.append(self.held_demand(t) - omega * D_B)
        return rates

    def held_demand(self, t: float) -> float:
        """What port B owes while its pressure is held at the cavitation floor [m^3/s]: the
        demand and the leakage there (Eq. 8; negative under a back pressure, the case refilling
        port B; :attr:`hydrocreep.engines.exact.SlideSystem.held_demand`).

        Parameters
        ----------
        t
            time, [s]

        Returns
        -------
        flow : float
            what port B owes, [m^3/s]
        """
        floor = self.system.floor
        return self.demand(floor, t) + self.leak * floor

    def stick_rate(self, P_B: float, t: float) -> float:
        """dP_B/dt [Pa/s] with the rotor at rest: Eq. 10 without the rotor's flow.

        Parameters
        ----------
        P_B
            load pressure, [Pa]
        t
            time, [s]

        Returns
        -------
        rate : float
            dP_B/dt (Eq. 10 at rest), [Pa/s]
        """
        return (-self.leak * P_B - self.demand(P_B, t)) / self.beta_V0

    def delivery_balance(self, phi: float, omega: float, t: float) -> float:
        """What the rotor delivers over the demand at P_B = 0, ``omega D_B - Q_B`` [m^3/s]: a
        clamp ends where it turns positive.

        Parameters
        ----------
        phi
            rotor angle, [rad]
        omega
            rotor speed, [rad/s]
        t
            time, [s]

        Returns
        -------
        balance : float
            ``omega D_B - Q_B``, [m^3/s]
        """
        _D_A, D_B = self.ports(phi)
        return omega * D_B - self.held_demand(t)

    def breakaway_margin(self, phi: float, P_B: float, t: float = 0.0) -> float:
        """The torque [N*m] by which the rotor at rest at ``phi`` exceeds its breakaway level at
        ``t`` [s]: Eq. 12 at rest against the impulse ``T_s - T_c`` (Coulomb, Eq. 4), or the
        driving torque against T_s (Stribeck, continuous at rest). It breaks away where this
        turns positive. Under a supply trace the balance is the driving torque against T_s
        whatever the friction law (Eq. 14, ``a P_A(t) - b P_B = 2 pi T_s``, and its piston form):
        the impulse ``T_s - T_c`` is then that of Eq. 4 at the instant it breaks away, not a
        constant of the point's P_A.

        Parameters
        ----------
        phi
            rotor angle, [rad]
        P_B
            load pressure, [Pa]
        t
            time, [s] (read only under a supply trace)

        Returns
        -------
        margin : float
            torque over the breakaway level, [N*m]
        """
        s = self.system
        D_A, D_B = self.ports(phi)
        if self.supply is not None:
            return self.supply_pressure(t) * D_A - P_B * D_B - s.static_friction_torque
        P_A = s.supply_pressure
        if self.friction.model == "stribeck":
            return P_A * D_A - P_B * D_B - s.static_friction_torque
        C_f = s.mechanical_loss
        return P_A * D_A * (1 - C_f) - P_B * D_B * (1 + C_f) - s.impulse_torque

    def steady_state(self) -> tuple[float, float]:
        """(omega [rad/s], P_B [Pa]) of the averaged model's steady running at the point's flow
        (Eq. 17, and Eq. 12 at omega' = 0), for a flow load (with the pistons, the averaged steady
        state at the start angle; their ripple grows from it). A Stribeck friction has the same
        steady state where its excess over the Coulomb level has died out at the steady speed
        (below 1e-15 of T_s - T_c, under the rounding of the torques); elsewhere it has no closed
        form and is refused.

        Returns
        -------
        omega : float
            steady speed (Eq. 17), [rad/s]
        P_B : float
            steady load pressure (Eq. 12), [Pa]
        """
        s = self.system
        if self.load.model != "flow":
            raise InputError("a steady start needs a constant-flow load (a throttle's steady state has no closed form "
                             "here)")
        speed = s.steady_speed
        pressure = float(s.pressure_for(speed, 0.0))
        if not (speed > 0.0 and math.isfinite(pressure)):
            raise InputError("the point has no steady running to start from (its steady speed is not positive)")
        if self.friction.model == "stribeck":
            ratio = speed / self.friction.stribeck_speed
            if not (ratio > 1.0 and self.friction.exponent * math.log(ratio) >= math.log(15 * math.log(10))):
                raise InputError(f"a steady start with Stribeck friction needs a steady speed ({speed:.4g} rad/s) where "
                                 f"the Stribeck excess has died out (the Stribeck speed is "
                                 f"{self.friction.stribeck_speed:.4g} rad/s): the steady state is the Coulomb one only "
                                 "there")
        return speed, pressure

    def start_state(self, start_angle: float | None) -> tuple[float, float]:
        """(phi [rad], P_B [Pa]) at breakaway, t = 0 (Eq. 14): the averaged start state, or with
        the pistons and a ``start_angle`` the load pressure at which the pistons there break
        the rotor away.

        Parameters
        ----------
        start_angle
            the rotor angle at breakaway (pistons only), [rad]; None for the averaged start state

        Returns
        -------
        phi : float
            rotor angle at breakaway, [rad]
        P_B : float
            load pressure at breakaway (Eq. 14), [Pa]
        """
        s = self.system
        phi, P_B = float(start_angle or 0.0), s.start_pressure
        if self.friction.model == "stribeck":
            P_B = (s.supply_pressure * s.a - TWO_PI * s.static_friction_torque) / s.b   # breaks away at T_s
        if self.pistons is not None and start_angle is not None:
            found = piston_breakaway_pressure(s, self.pistons, phi, self.friction)
            if found is None:
                raise InputError(f"at a rotor angle of {math.degrees(phi):.4g} deg the pistons facing port A cannot "
                                 "overcome the static friction with a positive load pressure: the rotor does not "
                                 "break away there")
            P_B = found
        return phi, P_B


class _Progress:
    """The progress callback, advanced with the simulated time: the right-hand sides see every
    time the integrator reaches, so each 1/200 of the duration is reported as it is passed.
    Trial times of a step can run ahead of the accepted ones: what is reported only grows."""

    def __init__(self, progress: Callable[[float], object] | None, duration: float) -> None:
        self.progress, self.duration = progress, duration
        self.next_report = duration / 200.0
        self.reported = 0.0

    def report(self, t: float) -> None:
        if self.progress is not None and t > self.reported:
            self.reported = t
            self.progress(min(t / self.duration, 1.0))

    def tick(self, t: float) -> None:
        if t >= self.next_report:
            self.report(t)
            self.next_report = t + self.duration / 200.0


@dataclass
class _Trace:
    """The samples of the modes as the integration hands them over, one array per solve."""

    times: list[FloatArray] = field(default_factory=list)
    speeds: list[FloatArray] = field(default_factory=list)
    pressures: list[FloatArray] = field(default_factory=list)
    volumes: list[FloatArray] = field(default_factory=list)
    states: list[NDArray[np.object_]] = field(default_factory=list)
    angles: list[FloatArray] = field(default_factory=list)

    def add(self, kind: str, times: FloatArray, angle: FloatArray, speed: FloatArray | None = None,
            pressure: FloatArray | None = None, volume: FloatArray | None = None) -> None:
        """One solve's samples in mode ``kind``; what is not given is 0 there."""
        self.times.append(times)
        self.angles.append(angle)
        self.speeds.append(np.zeros_like(times) if speed is None else speed)
        self.pressures.append(np.zeros_like(times) if pressure is None else pressure)
        self.volumes.append(np.zeros_like(times) if volume is None else volume)
        self.states.append(np.full(times.shape, kind, dtype=object))


_Solved = tuple[FloatArray, FloatArray, float, list[float], int | None]


class _Integration:
    """The integration loop of :func:`simulate_numerically`: one solve per mode and piston
    segment, switched by the events of each mode (the module docstring)."""

    def __init__(self, model: NumericalModel, duration: float, cavitation: Cavitation, rtol: float,
                 samples_per_period: int, progress: _Progress, locate_transitions: bool) -> None:
        s, pistons = model.system, model.pistons
        self.model, self.duration, self.cavitation, self.rtol, self.progress = model, duration, cavitation, rtol, progress
        self.period = TWO_PI / max(s.natural_frequency, 1e-9)
        self.max_step = self.period / samples_per_period
        # With pistons, D_A and D_B jump where a piston crosses a port edge. Those angles are
        # located as events and the integration restarts there, so that no step straddles a jump
        # (stepping over them cost ~8 rejected steps each, and a step of an eighth of the pitch
        # throughout); the samples come from the integrator's dense output on a fixed grid.
        self.segmented = pistons is not None and locate_transitions
        if pistons is not None and not self.segmented:
            # resolve each piston's passage over a port edge: a step of a fraction of the pitch
            self.max_step = min(self.max_step, pistons.pitch / max(abs(s.steady_speed), 1.0) / 8)
        self.grid = np.append(np.arange(0.0, duration, self.max_step), duration).tolist() if self.segmented else None
        self.step_size: float | None = None
        self.trace = _Trace()
        self.stop_times: list[float] = []
        self.restart_times: list[float] = []
        self.clamped = 0.0
        self.void = self.peak = self.largest = 0.0   # the open void, its largest so far, the largest of the run [m^3]
        self.direction = 0                 # the delivery-demand crossing the cavity waits for (0: from its sign)
        self.refilled = math.nan
        self.stalled: tuple[float, float] | None = None   # (time [s], rotor angle [rad]) of a stall at P_B = 0
        # With load changes, each knot of the demand ends a solve, and the speed's turning points
        # (domega/dt = 0) are located as events too, armed like the cavity's crossing: the
        # lowest speed after a change is then the least of the solves' ends, never of samples.
        schedule = model.schedule
        self.knots = [k for k in schedule.knots() if k < duration] if schedule is not None else []
        if model.supply is not None:   # the supply's samples end solves too
            self.knots = sorted({*self.knots, *(k for k in model.supply.knots() if k < duration)})
        self.breakaway_time = 0.0          # when the rotor first broke away [s] (NaN: not yet)
        self.turning = schedule is not None
        self.held_mode = False
        self.turn = 0                      # the turning point armed for (+1: a minimum, -1: a maximum)
        self.ends: list[tuple[float, float]] = []   # (t [s], omega [rad/s]) at the start and each solve's end
        self.budget: WorkBudget | None = None
        self.until_stop = False            # end at the first stop (a check that asks only whether it stops)

    # the right-hand sides and events of the modes, in the integrator's (t, y) form
    def _slide(self, t: float, y: list[float]) -> list[float]:
        self.progress.tick(t)
        return self.model.slide_rates(y[0], y[1], y[2], t)

    def _held(self, t: float, y: list[float]) -> list[float]:
        self.progress.tick(t)
        return self.model.held_rates(y[0], y[1], t, cavity=len(y) == 3)

    def _stick(self, t: float, y: list[float]) -> list[float]:
        self.progress.tick(t)
        return [self.model.stick_rate(y[0], t)]

    def _delivers(self, t: float, y: list[float]) -> float:
        return self.model.delivery_balance(y[0], y[1], t)

    def _cavitates(self, _: float, y: list[float]) -> float:
        """The sliding rotor's load pressure over the cavitation floor (0 without a back pressure)."""
        return y[2] - self.model.system.floor

    def _empty(self, _: float, y: list[float]) -> float:
        """The stuck rotor's load pressure (a stick phase's state is [P_B]) over the cavitation
        floor; a throttle's floor is the tank (it passes nothing below)."""
        return y[0] - self.model.system.floor

    def horizon(self, t0: float) -> float:
        """Where a solve from ``t0`` [s] ends at the latest: the next knot of the demand, or the
        end; and the demand's piece it runs in."""
        if self.model.schedule is not None:
            self.model.piece = self.model.schedule.piece_at(t0)
        if self.model.supply is not None:
            self.model.supply_piece = self.model.supply.piece_at(t0)
        later = bisect.bisect_right(self.knots, t0)
        return self.knots[later] if later < len(self.knots) else self.duration

    def _turns(self, t: float, y: list[float]) -> float:
        """domega/dt [rad/s^2] in the mode of ``y`` (slide: 3 states; held: 2 or 3 with the
        void, told apart by :attr:`held_mode`)."""
        if self.held_mode:
            return self.model.held_rates(y[0], y[1], t)[1]
        return self.model.slide_rates(y[0], y[1], y[2], t)[1]

    def armed(self, events: list[Event], t0: float, y0: list[float], held: bool) -> list[Event]:
        """``events`` and, with load changes, the next turning point of the speed."""
        if not self.turning:
            return events
        self.held_mode = held
        if self.turn == 0:
            self.turn = 1 if self._turns(t0, y0) < 0.0 else -1
        return [*events, (self._turns, self.turn)]

    def turned(self, which: int | None, count: int, t: float, omega: float) -> bool:
        """Record a solve's end at ``t``; whether its event ``which`` was the turning point (of
        ``count`` events before it); the next turning point is the other kind."""
        self.ends.append((t, omega))
        turned = self.turning and which == count
        self.turn = -self.turn if turned else 0
        return turned

    def next_edge(self, phi: float) -> float:
        """The first transition angle beyond phi (one just reached, within rounding, is past)."""
        pistons = self.model.pistons
        assert pistons is not None
        margin = 1e-9 * pistons.pitch
        turns = math.floor(phi / pistons.pitch)
        for shift in (0, 1, 2):
            for start in pistons.starts:
                edge = (turns + shift) * pistons.pitch + start
                if edge > phi + margin:
                    return edge
        raise AssertionError("unreachable: every pitch holds a transition")

    def _steps_left(self) -> _StepLimit:
        """The steps the next solve may take, as its keyword: one beyond what the budget has
        left, so that it ends when the budget is spent (none without a budget)."""
        return _StepLimit() if self.budget is None else _StepLimit(max_steps=max(self.budget.steps_left, 0) + 1)

    def integrate(self, fun: Any, t0: float, y0: list[float], events: list[Event], atol: list[float]) -> _Solved:
        """One solve from t0 in a mode whose first state is the rotor angle: (times, states (one
        row a state variable), end time, end state, index of the event that ended it)."""
        end = self.horizon(t0)
        if self.segmented:
            solution, times, states = self._integrate_segment(fun, t0, y0, end, events, atol)
        else:
            solution = solve(fun, t0, y0, end, rtol=self.rtol, atol=atol, max_step=self.max_step, events=events,
                             **self._steps_left())
            times, states = solution.times, solution.states
        self.model.segment = self.model.piece = self.model.supply_piece = None
        if self.budget is not None:
            self.budget.spend(solution)
        _check(solution)
        return np.array(times), np.array(states).T, solution.t_final, solution.y_final, solution.event

    def _integrate_segment(self, fun: Any, t0: float, y0: list[float], end: float, events: list[Event],
                           atol: list[float]) -> tuple[Solution, list[float], list[list[float]]]:
        """One solve up to the next piston transition at most, sampled on the fixed grid."""
        pistons = self.model.pistons
        assert pistons is not None  # segmented only with pistons
        phi0 = y0[0]
        edge = self.next_edge(phi0)
        self.model.segment = pistons.segment(0.5 * (phi0 + edge))

        def crossing(_: float, y: list[float]) -> float:
            return y[0] - edge

        # restart with the step size the last segment ended with: a fresh start would
        # guess small and climb, with rejected steps, at every one of the transitions
        first = None if self.step_size is None else min(self.step_size, end - t0)
        solution = solve(fun, t0, y0, end, rtol=self.rtol, atol=atol, max_step=self.period / 4,
                         events=[*events, (crossing, 1)], samples=self.grid, first_step=first,
                         **self._steps_left())
        if len(solution.times) >= 3:
            self.step_size = min(solution.times[-2] - solution.times[-3], self.period / 4)
        # each segment's samples begin with its start state and end with its end state, so
        # the trace holds t = 0 and every transition
        return solution, [t0, *solution.sample_times, solution.t_final], [y0, *solution.samples, solution.y_final]

    def slide(self, t: float, phi: float, omega: float, P_B: float) -> tuple[str, float, list[float]]:
        """Slide from ``t`` until a stop, the load pressure reaching 0 (a held load) or the end:
        (the next mode, its start time, its state)."""
        held = self.cavitation in ("cavity", "clamp") and self.model.load.model == "flow"
        events: list[Event] = [(_stops, -1), (self._cavitates, -1)] if held else [(_stops, -1)]
        y0 = [phi, omega, P_B]
        t_s, y_s, t, end, which = self.integrate(self._slide, t, y0, self.armed(events, t, y0, False),
                                                 [1e-9, 1e-9, 1e-3])
        self.trace.add(SLIDE, t_s, y_s[0], y_s[1], y_s[2])
        if self.turned(which, len(events), t, 0.0 if which == 0 else end[1]):
            return SLIDE, t, list(end)
        if which == 0:
            self.stop_times.append(t)
            return STICK, t, [end[0], 0.0, end[2]]
        if which is not None and which < len(events):
            self.void = 0.0
            return (CAVITY if self.cavitation == "cavity" else CLAMP), t, [end[0], end[1], self.model.system.floor]
        return SLIDE, t, list(end)

    def stick(self, t: float, phi: float, P_B: float) -> tuple[str, float, list[float]]:
        """At rest at ``phi`` from ``t`` until the breakaway margin turns positive, the load
        pressure falls to 0 (a held load, or a throttle, which passes nothing there: a stall)
        or the end."""
        model = self.model

        def released(t: float, y: list[float]) -> float:
            return model.breakaway_margin(phi, y[0], t)

        held = self.cavitation in ("cavity", "clamp") and model.load.model == "flow"
        drained = held or model.load.model == "throttle"
        if model.supply is not None:
            if self._supply_releases(t, phi, P_B):
                return self._moves(t, phi, P_B)
            resting = model.system.floor >= P_B   # at the floor: it waits there for P_A
            if resting and held:
                return self._waits(t, phi)
            drained = drained and not resting
        events: list[Event] = [(released, 1), (self._empty, -1)] if drained else [(released, 1)]
        stuck = solve(self._stick, t, [P_B], self.horizon(t), rtol=self.rtol, atol=[1e-3],
                      max_step=max(self.max_step, self.period / 20), events=events)
        self.model.piece = self.model.supply_piece = None
        _check(stuck)
        t_s = np.array(stuck.times)
        self.trace.add(STICK, t_s, np.full_like(t_s, phi), pressure=np.array(stuck.states)[:, 0])
        t, P_B = stuck.t_final, stuck.y_final[0]
        self.turned(None, 0, t, 0.0)
        if stuck.status == 1 and stuck.event == 1:
            return self.stall(t, phi)
        if stuck.status == 1:
            self._released(t)
            return SLIDE, t, [phi, 0.0, P_B]
        return STICK, t, [phi, 0.0, P_B]

    def _released(self, t: float) -> None:
        """Record a breakaway at ``t`` [s]: the first of a start at rest, or a restart."""
        if math.isnan(self.breakaway_time):
            self.breakaway_time = t
        else:
            self.restart_times.append(t)

    def _supply_releases(self, t: float, phi: float, P_B: float) -> bool:
        """Under a supply trace, whether the rotor at rest at ``phi`` breaks away at once at
        ``t`` (the balance already met: a margin's event can only find it crossing zero)."""
        if self.model.supply is not None:
            self.model.supply_piece = self.model.supply.piece_at(t)
        margin = self.model.breakaway_margin(phi, P_B, t)
        self.model.supply_piece = None
        if margin < 0.0:
            return False
        self._released(t)
        return True

    def stall(self, t: float, phi: float) -> tuple[str, float, list[float]]:
        """The stuck rotor's load pressure has fallen to 0 (the load's cavitation model holds it
        there; a throttle, K sqrt(P_B) = 0, and the leakage let nothing more out) before the
        pistons at ``phi`` could break it away: the breakaway margin at rest grows as P_B
        falls, so at P_B = 0 it is still not positive and can grow no more. The rotor stays at
        rest to the end of the run; with the cavity model the void grows by the demand
        (piecewise linear, so the trapezoid over its knots is exact). Integrating on instead
        took P_B below 0, where the throttle's law does not hold.

        Under a supply trace whose P_A may still rise after ``t`` the margin can still turn
        positive: a throttle's rotor waits at P_B = 0 (Eq. 10 holds it there) for the supply."""
        supply = self.model.supply
        if supply is not None and t < min(supply.end, self.duration):
            self.void = 0.0   # a flow load's void opens here (the cavity model)
            return STICK, t, [phi, 0.0, self.model.system.floor]
        self.stalled = (t, phi)
        held = self.model.load.model == "flow"  # held at 0 by the cavitation model; a throttle's own P_B is 0
        knots = [k for k in self.knots if t < k < self.duration]
        times = np.unique(np.concatenate([np.linspace(t, self.duration, 65), knots]))
        demand = np.array([self.model.held_demand(time) for time in times])
        volume = None
        if self.cavitation == "cavity" and held:
            volume = np.concatenate([[0.0], np.cumsum(0.5 * (demand[1:] + demand[:-1]) * np.diff(times))])
            self.peak, self.refilled = float(volume[-1]), math.inf
            self.largest = max(self.largest, self.peak)
        floor = self.model.system.floor
        self.trace.add(STICK, times, np.full_like(times, phi), pressure=np.full_like(times, floor), volume=volume)
        if held:
            self.clamped += self.duration - t
        return STICK, self.duration, [phi, 0.0, floor]

    def _waits(self, t: float, phi: float) -> tuple[str, float, list[float]]:
        """Under a supply trace, a flow load's rotor at rest at ``phi`` with P_B held at the
        cavitation floor, from ``t`` until the rising P_A breaks it away there (Eq. 14 at P_B at
        the floor) or the solve's horizon: with the cavity model the void grows by what port B
        owes (:meth:`NumericalModel.held_demand`), with the clamp model the load yields. It breaks
        away into that held mode."""
        model, floor, start = self.model, self.model.system.floor, t
        cavity = self.cavitation == "cavity"

        def released(t: float, _: list[float]) -> float:
            return model.breakaway_margin(phi, floor, t)

        def grows(t: float, _: list[float]) -> list[float]:
            self.progress.tick(t)
            return [model.held_demand(t) if cavity else 0.0]

        waited = solve(grows, t, [self.void], self.horizon(t), rtol=self.rtol, atol=[1e-12],
                       max_step=max(self.max_step, self.period / 20), events=[(released, 1)])
        model.piece = model.supply_piece = None
        _check(waited)
        t_s = np.array(waited.times)
        volume = np.array(waited.states)[:, 0] if cavity else None
        self.trace.add(STICK, t_s, np.full_like(t_s, phi), pressure=np.full_like(t_s, floor), volume=volume)
        t, self.void = waited.t_final, (waited.y_final[0] if cavity else 0.0)
        self.clamped += t - start
        self.turned(None, 0, t, 0.0)
        self.peak = max(self.peak, self.void)
        if waited.status == 1:
            self._released(t)
            return self._moves(t, phi, floor)
        if t >= self.duration and self.peak > self.largest:   # a void still open at the end
            self.largest, self.refilled = self.peak, math.inf
        return STICK, t, [phi, 0.0, floor]

    def _moves(self, t: float, phi: float, P_B: float) -> tuple[str, float, list[float]]:
        """The rotor at ``phi`` breaks away at ``t`` with the load pressure ``P_B`` [Pa] (recorded
        by :meth:`_released`): sliding, or in the held mode of a flow load at the floor."""
        held = self.cavitation in ("cavity", "clamp") and self.model.load.model == "flow"
        if not (held and self.model.system.floor >= P_B):
            return SLIDE, t, [phi, 0.0, P_B]
        if self.cavitation == "cavity":
            self.direction = 0
            return CAVITY, t, [phi, 0.0, self.void]
        return CLAMP, t, [phi, 0.0, P_B]

    def clamp(self, t: float, phi: float, omega: float) -> tuple[str, float, list[float]]:
        """P_B held at 0 from ``t`` until the rotor delivers the demand (the load yields)."""
        start, y0 = t, [phi, omega]
        events: list[Event] = [(self._delivers, 1)]
        t_s, y_s, t, end, which = self.integrate(self._held, t, y0, self.armed(events, t, y0, True), [1e-9, 1e-9])
        floor = self.model.system.floor
        self.trace.add(CLAMP, t_s, y_s[0], y_s[1], np.full_like(t_s, floor))
        self.clamped += t - start
        if self.turned(which, len(events), t, end[1]):
            which = None
        return (SLIDE if which == 0 else CLAMP), t, [end[0], end[1], floor]

    def cavity(self, t: float, phi: float, omega: float) -> tuple[str, float, list[float]]:
        """P_B at 0 with a void open from ``t`` until the rotor has refilled it.

        The void's local maxima are where the delivery overtakes the demand (an upward crossing
        of omega D_B - Q_B) or at a piston transition, where D_B jumps: both end a solve, so the
        largest is taken from the engine's own ends, never from samples. The crossing event is
        armed in the direction the balance can next cross, so that a restart at the crossing
        just found does not stop again at once.
        """
        start = t
        if self.direction == 0:   # entering the cavity, or past a piston transition
            self.direction = 1 if self._delivers(t, [phi, omega]) < 0.0 else -1
        y0 = [phi, omega, self.void]
        # while the rotor delivers less than the demand the void only grows, so it can refill only
        # after the balance has crossed (which ends the solve): a refill event armed at a void of
        # 0 found its own start as the root (a step that grew the void and refilled it inside),
        # and the slide after it cavitated at once again, at one instant, until the budget ran out
        refills = _refills if self.direction < 0 else _never
        events: list[Event] = [(refills, -1), (self._delivers, self.direction)]
        t_s, y_s, t, end, which = self.integrate(self._held, t, y0, self.armed(events, t, y0, True),
                                                 [1e-9, 1e-9, 1e-12])
        self.trace.add(CAVITY, t_s, y_s[0], y_s[1], np.full_like(t_s, self.model.system.floor), volume=y_s[2])
        turned = self.turned(which, len(events), t, end[1])
        if turned:
            which = None
        self.clamped += t - start
        phi, omega, self.void = end
        self.peak = max(self.peak, self.void)
        # at the crossing just found the balance is zero to rounding: the next is the other way;
        # past a turning point of the speed it is still the one armed
        self.direction = -self.direction if which == 1 else (self.direction if turned else 0)
        if which != 0:
            return CAVITY, t, [phi, omega, 0.0]
        if self.peak > self.largest:
            self.largest, self.refilled = self.peak, t
        self.void = self.peak = 0.0
        return SLIDE, t, [phi, omega, self.model.system.floor]

    def run(self, phi: float, omega: float, P_B: float, at_rest: bool = False) -> NumericalResult:
        """From ``(phi, omega, P_B)`` sliding at t = 0 (breakaway or the steady state), or stuck
        there (``at_rest``: a start under a supply trace), to the end of the duration."""
        t, mode, y = 0.0, (STICK if at_rest else SLIDE), [phi, omega, P_B]
        if at_rest:
            self.breakaway_time = math.nan
        self.ends.append((0.0, omega))
        while t < self.duration and not (self.until_stop and self.stop_times):
            if mode == SLIDE:
                mode, t, y = self.slide(t, *y)
            elif mode == STICK:
                mode, t, y = self.stick(t, y[0], y[2])
            elif mode == CLAMP:
                mode, t, y = self.clamp(t, y[0], y[1])
            else:
                mode, t, y = self.cavity(t, y[0], y[1])
            self.progress.report(t)
        return self._result(mode)

    def _result(self, mode: str) -> NumericalResult:
        if mode == CAVITY and self.peak > self.largest:   # a cavity still open at the end
            self.largest, self.refilled = self.peak, math.inf
        trace = self.trace
        return NumericalResult(np.concatenate(trace.times), np.concatenate(trace.speeds), np.concatenate(trace.pressures),
                            np.concatenate(trace.states), self.stop_times, self.restart_times, self.clamped,
                            np.concatenate(trace.volumes), self.largest, self.refilled, self.load_change_responses(),
                            np.concatenate(trace.angles), self.stalled, self.breakaway_time)

    def load_change_responses(self) -> list[tuple[float, float, float, int, float]]:
        """Per load change inside the duration: (time [s], new load flow [m^3/s], the lowest speed
        after it until the next change or the end [rad/s], the stops in that time, its ramp time
        [s], 0 for a step), as the exact engine's. The lowest speed is the least of the solves' ends in the window: its ends,
        the demand's knots, the stops and the speed's turning points all end a solve."""
        changes = [change for change in self.model.changes if change[0] < self.duration]
        found = []
        for k, (time, flow, over) in enumerate(changes):
            end = changes[k + 1][0] if k + 1 < len(changes) else self.duration
            lowest = min(omega for t, omega in self.ends if time <= t <= end)
            stops = sum(1 for stop in self.stop_times if time <= stop < end or (stop == end == self.duration))
            found.append((time, flow, lowest, stops, over))
        return found


def _stops(_: float, y: list[float]) -> float:
    return y[1]


def _refills(_: float, y: list[float]) -> float:
    return y[2]


def _never(_: float, __: list[float]) -> float:
    return 1.0


class _StepLimit(TypedDict, total=False):
    """The keyword of a solve's most steps, given only under a :class:`WorkBudget`."""

    max_steps: int


@dataclass
class WorkBudget:
    """The most integration its simulations may do together: accepted steps and solves (one a
    mode or piston segment), each spent as it is done, so that the work and the memory of a
    check are bounded whatever the design; spending more is a :class:`~hydrocreep.errors.LimitError`
    (``what`` names the work in its message)."""

    steps: int
    solves: int
    what: str = "the simulation"
    used_steps: int = 0
    used_solves: int = 0

    @property
    def steps_left(self) -> int:
        """The integrator steps left of the budget, [-]."""
        return self.steps - self.used_steps

    def spend(self, solution: Solution) -> None:
        """Count the steps and the solve of ``solution``; a :class:`~hydrocreep.errors.LimitError` once the budget is spent.

        Parameters
        ----------
        solution
            Solution, one integration
        """
        self.used_steps += len(solution.times) - 1
        self.used_solves += 1
        if solution.message == TOO_MANY_STEPS or self.steps_left < 0 or self.used_solves > self.solves:
            raise LimitError(f"{self.what} needs more than {self.steps:,} integrator steps or {self.solves:,} "
                             "solves (the limit of its work): its start-up is too long, fast or stiff for the "
                             "numerical engine")


def _check(solution: Solution) -> None:
    if solution.status == -1:
        raise ModelDomainError(f"the numerical integration failed at t = {solution.t_final:.6g} s: {solution.message}")


def simulate_numerically(
    system: SlideSystem, duration: float, *, layout: PistonLayout | None = None, friction: Friction = Friction(),
    load: Load = Load(), cavitation: Cavitation = Cavitation.CLAMP, rtol: float = 1e-10, samples_per_period: int = 200,
    progress: Callable[[float], object] | None = None, locate_transitions: bool = True, start_angle: float | None = None,
    load_changes: Sequence[LoadChange] = (), steady_start: bool = False, budget: WorkBudget | None = None,
    until_stop: bool = False, supply: SupplyTrace | None = None, rest_pressure: float = 0.0,
) -> NumericalResult:
    """Integrate the stick-slip system from the start state (breakaway at t = 0) to ``duration`` [s].

    ``layout`` selects the discrete-piston model (None: averaged displacements); ``progress``
    may be a callable taking the fraction done. ``locate_transitions=False`` steps over the
    piston-port transitions with small steps instead of stopping at each (10x slower; kept as
    the cross-check of the fast path). ``start_angle`` [rad] is the rotor angle at breakaway
    (pistons only): the rotor breaks away there at the load pressure where the pistons' own
    torque reaches the breakaway level, so each angle starts in its own start state; None
    starts at angle 0 in the averaged model's start state; it must lie within one revolution
    (an angle of 1e20 rad has no digits left below a piston pitch).

    ``load_changes`` ((time [s], new load flow [m^3/s], ramp time [s]) each) change a flow
    load's demand (:class:`DemandSchedule`); ``steady_start`` starts from the averaged model's
    steady state (:meth:`NumericalModel.steady_state`) instead of breakaway. ``budget`` bounds
    the work (:class:`WorkBudget`, shared with the other simulations it is given to); None: the
    duration's own limit only. ``until_stop`` ends the run at the rotor's first stop (the result
    is the full run's up to there: a check that asks only whether the start-up stops).

    ``supply`` drives P_A(t) from measured samples (:class:`~hydrocreep.model.supply.SupplyTrace`,
    its first sample at t = 0) in Eq. 4, Eq. 12 and the breakaway balance; the rotor then starts
    at rest at ``start_angle`` (0 by default) with the load pressure ``rest_pressure`` [Pa], P_B
    follows Eq. 10 with omega = 0, and it breaks away when ``a P_A(t) - b P_B = 2 pi T_s`` is
    first met (:attr:`NumericalResult.breakaway_time`).

    Parameters
    ----------
    system
        SlideSystem, the point's constants (SI)
    duration
        the run's end, [s]
    layout
        PistonLayout of the discrete-piston model; None for averaged displacements
    friction
        Friction, the sliding friction law
    load
        Load, the load at port B (a flow demand or a throttle)
    cavitation
        the load's cavitation model
    rtol
        the integrator's relative tolerance, [-]
    samples_per_period
        output samples per damped period, [-]
    progress
        told the fraction done, [-]; None for no one
    locate_transitions
        whether to stop at each piston-port transition
    start_angle
        rotor angle at breakaway (pistons only), [rad]; None for 0
    load_changes
        ``(time [s], new load flow [m^3/s], ramp time [s])`` each
    steady_start
        whether to start from the steady state instead of breakaway
    budget
        WorkBudget bounding the work; None for the duration's own limit
    until_stop
        whether to end at the rotor's first stop
    supply
        SupplyTrace, the measured P_A(t); None for the point's constant P_A
    rest_pressure
        load pressure at rest under a supply trace, [Pa]

    Returns
    -------
    result : NumericalResult
        the response and what the engine found
    """
    if start_angle is not None and not abs(start_angle) <= TWO_PI:
        raise InputError(f"the start angle must lie within one revolution, -360 to 360 deg; got "
                         f"{math.degrees(start_angle):.6g} deg")
    model = NumericalModel(system, layout, friction, load, load_changes, supply)
    if supply is not None:
        phi, omega, P_B = float(start_angle or 0.0), 0.0, float(rest_pressure)
    elif steady_start:
        (omega, P_B), phi = model.steady_state(), float(start_angle or 0.0)
    else:
        (phi, P_B), omega = model.start_state(start_angle), 0.0
    integration = _Integration(model, duration, cavitation, rtol, samples_per_period, _Progress(progress, duration),
                               locate_transitions)
    integration.budget, integration.until_stop = budget, until_stop
    return integration.run(phi, omega, P_B, at_rest=supply is not None)

"""Stick-slip time response of the averaged model, exact: Eq. 10 + 12 with static friction.

The stick-slip system is piecewise linear, and every phase has a closed form:

- **slide** (omega > 0): Eq. 10 + 12, the second-order system of Eq. 18, from any state
  ``(omega, P_B)`` (:func:`hydrocreep.model.dynamics.sliding_speed`);
- **stick** (omega = 0): the rotor rests while the driving torque is below the breakaway
  level; the load pressure follows ``beta V0 dP_B/dt = -C_s b P_B/(2 pi mu) - Q_B``, an
  exponential, until it falls back to the start pressure and the rotor breaks away again in the
  start state (docs/derivations.md, section 6), so a creeping rotor repeats the same cycle;
- **cavity** (``cavitation="cavity"``, mass-conserving): where Eq. 10 would drive ``P_B`` below
  zero, which no oil can do, ``P_B`` is held at 0 (tank) and the load goes on drawing its
  ``Q_B``: the deficit opens a void of volume ``V_c``, ``dV_c/dt = Q_B - omega b/2pi``, and
  ``P_B`` can rise again only once the rotor has refilled it (``V_c`` back to 0). Meanwhile the
  rotor obeys ``J omega' = [a P_A (1 - C_f) - C_d mu omega (a + b)]/2pi`` (Eq. 12 at
  ``P_B = 0``), so ``V_c`` is a closed form too (docs/derivations.md, section 11);
- **clamp** (``cavitation="clamp"``, a load that yields): ``P_B`` is held at 0 as in the cavity,
  but the load takes only what the rotor delivers, so ``P_B`` rises as soon as the delivery
  ``omega b/2pi`` reaches the demand ``Q_B``: no volume is owed. Right for a load that gives up
  its flow when its pressure is lost; optimistic for a constant-flow load;
- ``cavitation="ignore"``: the paper's linear model as written (``P_B`` may go negative).

Every pressure here is relative to the tank (:mod:`hydrocreep.model.back_pressure`): under a
back pressure ``P_T`` the supply is ``P_A - P_T`` and the cavity and the clamp hold ``P_B`` at
the cavitation floor ``-P_T`` instead of 0, where port B's leakage (Eq. 8) runs backwards and
adds to the rotor's delivery (docs/derivations.md, section 24).

Switching instants are roots of closed-form functions. Each is bracketed exactly: between
two consecutive extrema, whose times are known analytically, a phase's speed or pressure is
monotone, so a sign change between them is the only crossing; it is then located by
``brentq`` to ~1e-13 s. Nothing is stepped over, and no regularised sign() is involved.

A run starts at breakaway or, for a running machine, in the steady state at the point's load
flow, and the demand may step or ramp during it (``load_steps``): the phase running at a step,
or at a ramp's start or end, is cut there and the next goes on from its state (a cavity with
the void it has drawn), with the new Q_B, so a load change is exact too (docs/derivations.md,
section 13). During a ramp Q_B is affine in time, and so is each phase's forcing: a slide's
forced response is affine (the free response of Eq. 18 plus ``offset + slope t``), a stick's
pressure and a cavity's void gain a ramp term (docs/derivations.md, section 16).

The breakaway level: the rotor restarts when the torque of Eq. 12 at rest reaches
``T_s - T_c``, the impulse of Eq. 14. With T_c from Eq. 4 this is exactly "the driving torque
reaches T_s", at ``P_B0 = (a P_A - 2 pi T_s)/b``; with a T_c given in the spec it is the start
pressure that gives that impulse, the paper's reading of T_s - T_c as a design constant.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.engines import rising_supply
from hydrocreep.engines.exponential_sums import ExponentialSum
from hydrocreep.engines.phase_limits import MAX_PHASES, START_GUARD
from hydrocreep.engines.roots import brentq
from hydrocreep.engines.trace import TRACE_CHUNK, TraceResult, TraceSamples
from hydrocreep.errors import InputError, LimitError, ModelDomainError
from hydrocreep.model import back_pressure, dynamics
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, scalar
from hydrocreep.model.modes import CAVITATION_MODES, Cavitation

__all__ = [
    "CAVITATION_MODES",
    "CAVITY",
    "CLAMP",
    "SLIDE",
    "STICK",
    "LoadStep",
    "Phase",
    "Simulation",
    "SimulationNote",
    "SlideSystem",
    "held_speed_sum",
    "simulate_stick_slip",
]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi

SLIDE, STICK, CLAMP, CAVITY = "slide", "stick", "clamp", "cavity"
#: the engine's own name, while it solves, of a rest with P_B held at the floor (a phase of kind
#: ``stick`` with :attr:`Phase.held` set)
_HELD_REST = "held-rest"

#: Voids whose largest volumes differ by less than this, relative, are the same void met again
#: (:attr:`Simulation.largest_cavity`): far above the rounding of a phase's closed form, far below
#: any difference a change of the inputs makes.
SAME_VOID = 1e-9



@dataclass(frozen=True)
class SimulationNote:
    """Something a simulation found that its reader should know, as data: ``code`` names it,
    ``values`` holds its numbers (SI); :mod:`hydrocreep.report.simulation` says it in words.

    Codes: ``load-drives-backwards`` (``time`` [s], ``torque`` [N*m]), ``clamp-never-ends``,
    ``cavity-never-refills``,
    ``no-breakaway``, ``linear-ignores-options``, ``linear-past-stop`` (``time``),
    ``linear-below-floor`` (``pressure`` [Pa]), ``decided-beyond-window``,
    ``cavitation-prevents-creep``, ``relative-to-tank`` (``tank_pressure`` [Pa]); under a measured
    supply (``simulate --supply-trace``) ``supply-on-numerical-engine``, ``no-breakaway-under-supply``
    and ``supply-differs-from-point`` (``measured``, ``point`` [Pa], ``agrees`` [%]); under the
    spec's first-order supply ``first-order-supply`` (``time_constant``, ``breakaway_time`` [s]) and
    ``breaks-away-after-window`` (``breakaway_time``, ``duration`` [s]).
    """

    code: str
    values: tuple[tuple[str, float], ...] = ()

    def value(self, name: str) -> float:
        """One of the note's numbers by name.

        Parameters
        ----------
        name
            the number's name (``time``, ``torque``, ``tank_pressure``)

        Returns
        -------
        value : float
            the number, SI ([s], [N*m], [Pa])
        """
        return dict(self.values)[name]


@dataclass(frozen=True)
class SlideSystem:
    """One operating point's constants, SI (a and b are ``|V_A|``, ``|V_B|`` [m^3/rev])."""

    a: float
    b: float
    supply_pressure: float
    load_flow: float
    rotor_inertia: float
    compressibility: float
    fluid_volume: float
    viscosity: float
    mechanical_loss: float
    viscous_loss: float
    leakage_coefficient: float
    static_friction_torque: float
    impulse_torque: float  # T_s - T_c at breakaway, [N*m]
    #: dQ_B/dt during a ramp of the demand [m^3/s^2]: Q_B = load_flow + load_flow_rate tau, tau
    #: from the start of the phase (0 for a constant demand)
    load_flow_rate: float = 0.0
    #: the load pressure at which the oil cavitates [Pa], relative to the tank like every
    #: pressure here: ``-P_T`` (:mod:`hydrocreep.model.back_pressure`), 0 without a back pressure
    floor: float = 0.0
    #: ``P_set - P_A`` at the phase's start [Pa] under a first-order supply, ``P_A(tau) =
    #: supply_pressure - supply_lag exp(-supply_rate tau)`` (docs/derivations.md, section 25);
    #: 0 where P_A is at its set value
    supply_lag: float = 0.0
    #: 1/tau of a first-order supply [1/s]
    supply_rate: float = 0.0

    @classmethod
    def from_design(cls, transformer: Transformer, fluid: Fluid, conditions: OperatingConditions) -> SlideSystem:
        """The constants of one operating point of a design (the closed form's, :func:`~hydrocreep.model.assessment.assess_points`).

        Parameters
        ----------
        transformer
            Transformer, the machine (SI)
        fluid
            Fluid, the oil (SI)
        conditions
            OperatingConditions, one operating point (SI)

        Returns
        -------
        system : SlideSystem
            the point's constants, SI
        """
        point = assess_points(transformer, fluid, conditions)
        if point.shape != ():
            raise InputError("a simulation takes one operating point")
        if bool(point.non_finite()):
            raise ModelDomainError("the model overflows at this operating point (an intermediate result is not "
                                   "finite): a value of the spec is far outside any machine's range")
        t = transformer
        return cls(
            a=abs(scalar(point.displacement_A)), b=abs(scalar(point.displacement_B)),
            supply_pressure=scalar(back_pressure.gauge_supply(conditions)), load_flow=scalar(conditions.load_flow),
            rotor_inertia=scalar(t.rotor_inertia), compressibility=scalar(fluid.compressibility),
            fluid_volume=scalar(t.fluid_volume), viscosity=scalar(fluid.viscosity),
            mechanical_loss=scalar(t.mechanical_loss), viscous_loss=scalar(t.viscous_loss),
            leakage_coefficient=scalar(t.leakage_coefficient), static_friction_torque=scalar(t.static_friction_torque),
            impulse_torque=scalar(t.static_friction_torque) - scalar(point.coulomb_torque),
            floor=scalar(back_pressure.cavitation_floor(conditions)),
        )

    @property
    def supply_now(self) -> float:
        """P_A at the phase's start [Pa], relative to the tank."""
        return self.supply_pressure - self.supply_lag

    def settled_supply(self) -> SlideSystem:
        """The same point with P_A held where it is at the phase's start (no first-order rise).

        Returns
        -------
        system : SlideSystem
            the point's constants at ``P_A = supply_now``, SI
        """
        return dataclasses.replace(self, supply_pressure=self.supply_now, supply_lag=0.0, supply_rate=0.0)

    def later(self, lag: float, tau: float) -> SlideSystem:
        """The point a time ``tau`` [s] after a first-order supply was ``lag`` [Pa] short of its set
        value: the lag ``lag exp(-tau/tau_s)``, and exactly 0 once P_A rounds to its set value
        (from then on the engine is the one of a constant supply, bit for bit).

        Parameters
        ----------
        lag
            ``P_set - P_A`` at the earlier time, [Pa]
        tau
            the time since then, [s]

        Returns
        -------
        system : SlideSystem
            the point's constants then, SI
        """
        now = lag * math.exp(-self.supply_rate * tau)
        if self.supply_pressure - now == self.supply_pressure:
            return dataclasses.replace(self, supply_lag=0.0, supply_rate=0.0)
        return dataclasses.replace(self, supply_lag=now)

    @property
    def losses(self) -> dict[str, float]:
        """The loss coefficients C_f, C_d, C_s [-], by the names :mod:`hydrocreep.model.dynamics` takes them."""
        return {"mechanical_loss": self.mechanical_loss, "viscous_loss": self.viscous_loss,
                "leakage_coefficient": self.leakage_coefficient}

    @functools.cached_property
    def natural_frequency(self) -> float:
        """omega_n (Eq. 15), [rad/s]."""
        return float(dynamics.natural_frequency(self.a, self.b, self.rotor_inertia, self.compressibility,
                                                self.fluid_volume, **self.losses))

    @functools.cached_property
    def damping_ratio(self) -> float:
        """zeta (Eq. 16), [-]."""
        return float(dynamics.damping_ratio(self.a, self.b, self.rotor_inertia, self.compressibility,
                                            self.fluid_volume, self.viscosity, **self.losses))

    @functools.cached_property
    def steady_speed(self) -> float:
        """omega_0 at the load flow (Eq. 17), [rad/s]."""
        return float(dynamics.steady_speed(self.a, self.b, self.supply_pressure, self.load_flow,
                                           self.viscosity, **self.losses))

    @functools.cached_property
    def speed_per_flow(self) -> float:
        """d omega_0 / d Q_B of Eq. 17 [rad/m^3]: the steady speed is affine in the demand."""
        return float(dynamics.speed_per_flow(self.a, self.b, **self.losses))

    def acceleration(self, speed: float, load_pressure: float) -> float:
        """Eq. 12 while sliding, [rad/s^2].

        Parameters
        ----------
        speed
            omega, [rad/s]
        load_pressure
            P_B, relative to the tank, [Pa]

        Returns
        -------
        acceleration : float
            omega' (Eq. 12), [rad/s^2]
        """
        return self.rates(speed, load_pressure, self.supply_now)[0]

    def rates(self, speed: float, load_pressure: float, supply: float) -> tuple[float, float]:
        """Eq. 12 and Eq. 10 while sliding at a supply pressure ``supply`` [Pa].

        Parameters
        ----------
        speed
            omega, [rad/s]
        load_pressure
            P_B, relative to the tank, [Pa]
        supply
            P_A, relative to the tank, [Pa]

        Returns
        -------
        acceleration : float
            omega' (Eq. 12), [rad/s^2]
        pressure_rate : float
            P_B' (Eq. 10), [Pa/s]
        """
        rates = dynamics.sliding_rates(speed, load_pressure, self.a, self.b, supply, self.load_flow,
                                       self.rotor_inertia, self.compressibility, self.fluid_volume, self.viscosity,
                                       **self.losses)
        return float(rates[0]), float(rates[1])

    def pressure_for(self, speed: FloatArray | float, acceleration: FloatArray | float,
                     supply: FloatArray | float | None = None) -> FloatArray:
        """Eq. 12 solved for P_B, [Pa].

        Parameters
        ----------
        speed
            omega, [rad/s]
        acceleration
            omega', [rad/s^2]
        supply
            P_A, relative to the tank, [Pa]; the set value where None

        Returns
        -------
        P_B : FloatArray
            load pressure relative to the tank (Eq. 12), [Pa]; of the broadcast shape
        """
        supply = self.supply_pressure if supply is None else supply
        return dynamics.load_pressure_from_motion(self.a, self.b, supply, speed, acceleration,
                                                  self.rotor_inertia, self.viscosity, self.mechanical_loss,
                                                  self.viscous_loss)

    @functools.cached_property
    def start_pressure(self) -> float:
        """Load pressure of the start state: Eq. 12 at rest gives the impulse (T_s - T_c)/J."""
        return float(self.pressure_for(0.0, self.impulse_torque / self.rotor_inertia))

    @functools.cached_property
    def held_torques(self) -> tuple[float, float, float]:
        """(K [N*m], D [N*m*s], J [kg*m^2]) of ``J omega' = K - D omega`` while P_B is held at the
        cavitation floor (0 without a back pressure): the ports' torque less its Coulomb friction
        (Eq. 11 and 4), and the viscous torque per speed (Eq. 5)."""
        driving = float(dynamics.driving_torque(self.a, self.b, self.supply_pressure, self.floor))
        coulomb = float(dynamics.coulomb_friction_torque(self.a, self.b, self.supply_pressure, self.floor,
                                                         self.mechanical_loss))
        viscous = float(dynamics.viscous_friction_torque(self.a, self.b, 1.0, self.viscosity, self.viscous_loss))
        return driving - coulomb, viscous, self.rotor_inertia

    @functools.cached_property
    def held_demand(self) -> float:
        """What port B owes while P_B is held at the floor [m^3/s]: the load's Q_B and the
        leakage of Eq. 8 at the floor (negative under a back pressure: the case refills port B),
        the demand of Eq. 10 the rotor's delivery ``omega b/2pi`` must meet."""
        return self.load_flow + float(dynamics.leakage_flow(self.b, self.floor, self.viscosity, self.leakage_coefficient))

    @property
    def breaks_away(self) -> bool:
        """Whether the supply overcomes the static friction (P_B0 above the cavitation floor in
        Eq. 14) with an impulse left."""
        return bool(dynamics.breakaway_load_pressure(self.a, self.b, self.supply_pressure,
                                                     self.static_friction_torque) > self.floor) and self.impulse_torque > 0


@dataclass(frozen=True)
class ResponseSignal:
    """``f(t) = offset + slope t + decay exp(-decay_rate t) + y(t)``, y the free response of
    Eq. 18 with ``y(0) = y0``, ``y'(0) = y1``; ``slope`` [unit/s] is not 0 only during a ramp of
    the demand, whose forced response is affine in t (docs/derivations.md, section 16), and
    ``decay`` only under a first-order supply, whose forced response is exponential
    (``decay_rate = 1/tau`` [1/s], section 25)."""

    offset: float
    y0: float
    y1: float
    omega_n: float
    zeta: float
    slope: float = 0.0
    decay: float = 0.0
    decay_rate: float = 0.0

    def __call__(self, t: FloatArray | float) -> FloatArray:
        free = dynamics.sliding_speed(t, self.omega_n, self.zeta, 0.0, self.y1, self.y0)
        value = self.offset + free if self.slope == 0.0 else self.offset + self.slope * np.asarray(t) + free
        return value if self.decay == 0.0 else value + self.decay * np.exp(-self.decay_rate * np.asarray(t))

    def at(self, t: float) -> float:
        """``f(t)`` for one time, in plain floats (the root finder calls it many times).

        Parameters
        ----------
        t
            time since the signal's start, [s]

        Returns
        -------
        value : float
            f(t), in the signal's unit
        """
        E_C, E_S = dynamics.free_response_basis_at(t, self.omega_n, self.zeta)
        value = self.offset + self.slope * t + self.y0 * E_C + (self.y1 + self.zeta * self.omega_n * self.y0) * E_S
        return value if self.decay == 0.0 else value + self.decay * math.exp(-self.decay_rate * t)

    def derivative(self) -> ResponseSignal:
        """The signal ``f'(t)``, itself an offset, an exponential and a free response of Eq. 18.

        Returns
        -------
        derivative : ResponseSignal
            in the signal's unit per second
        """
        y2 = -2.0 * self.zeta * self.omega_n * self.y1 - self.omega_n**2 * self.y0
        if self.decay == 0.0:
            return ResponseSignal(self.slope, self.y1, y2, self.omega_n, self.zeta)
        return ResponseSignal(self.slope, self.y1, y2, self.omega_n, self.zeta, 0.0,
                              -self.decay_rate * self.decay, self.decay_rate)

    def extrema(self, horizon: float) -> FloatArray:
        """Times in (0, horizon] where ``f' = 0``: the free zeros of ``f'`` (closed form) for a
        constant offset; during a ramp ``f' = slope + y'``, whose zeros are located between
        the free zeros of ``f''`` (where ``f'`` is monotone).

        Parameters
        ----------
        horizon
            the end of the times searched, [s]

        Returns
        -------
        times : FloatArray
            the extrema's times, ascending, [s], shape (n,)
        """
        if self.slope == 0.0 and self.decay == 0.0:
            return self.derivative().free_zeros(horizon)
        return self.derivative().zeros(horizon)

    def zeros(self, horizon: float) -> FloatArray:
        """Every time in (0, horizon] where ``f`` changes sign or reaches 0 from either side:
        one root at most between consecutive extrema (``f`` monotone there), by ``brentq``.

        Parameters
        ----------
        horizon
            the end of the times searched, [s]

        Returns
        -------
        times : FloatArray
            the zeros' times, ascending, [s], shape (n,)
        """
        if self.offset == 0.0 and self.slope == 0.0:
            return self.free_zeros(horizon) if self.decay == 0.0 else self._decaying_zeros(horizon)
        extrema = self.extrema(horizon)
        knots = np.unique(np.concatenate([[0.0], extrema[extrema < horizon], [horizon]]))
        return self._roots_between(knots)

    def _decaying_zeros(self, horizon: float) -> FloatArray:
        """:meth:`zeros` of ``decay exp(-r t) + y(t)`` (no offset, no slope): it has the sign of
        ``h = decay + exp(r t) y``, and ``h' = exp(r t) (y' + r y)`` vanishes at the free zeros of
        ``w = y' + r y``, itself a free response of Eq. 18 (closed form), so ``h`` is monotone
        between them: one root at most in each interval, located by ``brentq``."""
        return self._roots_between(self._decaying_knots(horizon))

    def _decaying_knots(self, horizon: float) -> FloatArray:
        """0, the free zeros of ``w = y' + r y`` in (0, horizon) and ``horizon``: between two,
        ``decay exp(-r t) + y`` changes sign at most once (:meth:`_decaying_zeros`)."""
        r, wn, z = self.decay_rate, self.omega_n, self.zeta
        y2 = -2.0 * z * wn * self.y1 - wn**2 * self.y0
        w = ResponseSignal(0.0, self.y1 + r * self.y0, y2 + r * self.y1, wn, z)
        turns = w.free_zeros(horizon)
        return np.unique(np.concatenate([[0.0], turns[turns < horizon], [horizon]]))

    def _roots_between(self, knots: FloatArray) -> FloatArray:
        """The sign changes of ``f`` between consecutive ``knots`` (``f`` monotone between them)."""
        return np.array(list(self._roots_in_order(knots)), dtype=np.float64)

    def _roots_in_order(self, knots: FloatArray) -> Iterator[float]:
        """:meth:`_roots_between`, each located only when asked for (a search that stops at the
        first it needs locates no more)."""
        values = self(knots)
        for left, right, f_left, f_right in zip(knots[:-1], knots[1:], values[:-1], values[1:]):
            if f_right == 0.0 and f_left != 0.0:
                yield float(right)
            elif f_left * f_right < 0.0:
                yield float(brentq(self.at, left, right, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200))

    def free_zeros(self, horizon: float) -> FloatArray:
        """Times in (0, horizon] where the free part y vanishes (:func:`dynamics.first_free_zero`
        and, underdamped, every half period after it).

        Parameters
        ----------
        horizon
            the end of the times searched, [s]

        Returns
        -------
        times : FloatArray
            the free part's zeros, ascending, [s], shape (n,)
        """
        first, spacing = (float(x) for x in dynamics.first_free_zero(self.y0, self.y1, self.omega_n, self.zeta))
        if not first <= horizon:
            return np.empty(0)
        if not math.isfinite(spacing):
            return np.array([first])
        count = int((horizon - first) / spacing) + 1
        times = first + spacing * np.arange(count, dtype=np.float64)
        return times[times <= horizon]

    def settled_after(self, level: float) -> float:
        """A time after which ``|y(t)| < level`` for certain (so ``f`` keeps the sign of the
        offset if ``level = |offset|``), from the envelope of the free response, [s]; inf
        without damping or for ``level <= 0``.

        - underdamped: ``|y| <= A exp(-zeta omega_n t)``, ``A = sqrt(y0^2 + ((y1 + zeta omega_n y0)/omega_d)^2)``;
        - near critical: ``|y| <= (|y0| + |y1 + omega_n y0| t) exp(-omega_n t)
          <= (|y0| + 2 |y1 + omega_n y0| / (e omega_n)) exp(-omega_n t / 2)``;
        - overdamped: ``|c1| e^{r1 t} + |c2| e^{r2 t} <= (|c1| + |c2|) e^{r1 t}``, r1 the slow root.

        Parameters
        ----------
        level
            the bound on ``|y|``, in the signal's unit

        Returns
        -------
        time : float
            a time after which ``|y| < level``, [s]; inf as above
        """
        wn, z, g0, g1 = self.omega_n, self.zeta, self.y0, self.y1
        if level <= 0.0 or z <= 0.0 or wn <= 0.0:
            return math.inf
        if abs(z * z - 1.0) < dynamics.CRITICAL_BAND:
            amplitude, rate = abs(g0) + 2.0 * abs(g1 + wn * g0) / (math.e * wn), 0.5 * wn
        elif z < 1.0:
            wd = wn * math.sqrt((1.0 - z) * (1.0 + z))
            amplitude, rate = math.hypot(g0, (g1 + z * wn * g0) / wd), z * wn
        else:
            root = math.sqrt(z * z - 1.0)
            r1, r2 = -wn / (z + root), -wn * (z + root)
            c1 = (g1 - r2 * g0) / (r1 - r2)
            amplitude, rate = abs(c1) + abs(g0 - c1), -r1
        if amplitude < level:
            return 0.0
        return math.log(amplitude / level) / rate

    def first_downward_crossing(self, horizon: float) -> float | None:
        """First time in (0, horizon] where f goes from positive to zero, located to ~1e-13 s.

        Parameters
        ----------
        horizon
            the end of the times searched, [s]

        Returns
        -------
        time : float | None
            the crossing's time, [s]; None where there is none
        """
        scale = horizon * START_GUARD
        if self.decay != 0.0 and self.slope == 0.0:
            return self._first_fall_between(self._decaying_knots_after(horizon, scale))
        extrema = self.extrema(horizon)
        knots = np.unique(np.concatenate([[scale], extrema[extrema > scale], [horizon]]))
        return self._first_fall_between(zip(knots, self(knots)))

    def _first_fall_between(self, knots: Iterable[tuple[float, float]]) -> float | None:
        """The first fall of ``f`` from above 0 to 0 or below between consecutive ``(t, f(t))``
        of ``knots`` (``f`` monotone between them), located by ``brentq``; None if none."""
        pairs = iter(knots)
        left, f_left = next(pairs)
        for right, f_right in pairs:
            if f_left > 0.0 and f_right <= 0.0:
                if f_right == 0.0:
                    return float(right)
                return float(brentq(self.at, left, right, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200))
            left, f_left = right, f_right
        return None


    def _decaying_knots_after(self, horizon: float, scale: float) -> Iterator[tuple[float, float]]:
        """``(t, f(t))`` at ``scale``, at each extremum after it and at ``horizon``, under a first-order
        supply: the extrema (zeros of ``f' = -r decay exp(-r t) + y'``, bracketed by
        :meth:`_decaying_knots`) located one after the other as they are asked for, so that a search
        stopping at the first fall locates no more of a horizon of many periods."""
        slope = self.derivative()
        extrema = (t for t in slope._roots_in_order(slope._decaying_knots(horizon)) if t > scale)
        for t in itertools.chain([scale], extrema, [horizon]):
            yield t, self.at(t)


@dataclass(frozen=True, slots=True)
class Phase:
    """One phase of the stick-slip response, from ``start`` to ``end`` [s] (``end`` may be inf)."""

    kind: str
    start: float
    end: float
    speed: float          # omega at the start [rad/s]
    pressure: float       # P_B at the start [Pa]
    system: SlideSystem = field(repr=False)
    volume: float = 0.0   # V_c at the start of a cavity [m^3] (not 0 only where the demand changed in one)
    #: a rest with P_B held at the floor (a rotor waiting for a rising supply): ``cavity`` or
    #: ``clamp``, the load model holding it; "" for a rest above the floor and every other phase
    held: str = ""

    def evaluate(self, times: FloatArray) -> tuple[FloatArray, FloatArray]:
        """omega [rad/s] and P_B [Pa] at absolute ``times`` inside the phase.

        Parameters
        ----------
        times
            absolute times inside the phase, [s]

        Returns
        -------
        omega : FloatArray
            rotor speed, [rad/s]; of the shape of ``times``
        P_B : FloatArray
            load pressure relative to the tank, [Pa]; of the shape of ``times``
        """
        return self.evaluate_from_start(np.asarray(times, dtype=float) - self.start)

    def evaluate_from_start(self, tau: FloatArray) -> tuple[FloatArray, FloatArray]:
        """omega [rad/s] and P_B [Pa] a time ``tau`` [s] after the phase's start.

        Parameters
        ----------
        tau
            time since the phase's start, [s]

        Returns
        -------
        omega : FloatArray
            rotor speed, [rad/s]; of the shape of ``tau``
        P_B : FloatArray
            load pressure relative to the tank, [Pa]; of the shape of ``tau``
        """
        s = self.system
        if self.kind == SLIDE:
            speed, _pressure = slide_signals(s, self.speed, self.pressure)
            omega = speed(tau)
            return omega, s.pressure_for(omega, speed.derivative()(tau))
        if self.kind == STICK:
            if self.held:
                return np.zeros_like(tau), np.full_like(tau, s.floor)
            return np.zeros_like(tau), _stick_pressure(s, self.pressure, tau)
        return _clamp_speed(s, self.speed, tau), np.full_like(tau, s.floor)

    def cavity_volume(self, times: FloatArray) -> FloatArray:
        """The void volume V_c [m^3] at absolute ``times`` inside the phase (0 but in a cavity).

        Parameters
        ----------
        times
            absolute times inside the phase, [s]

        Returns
        -------
        V_c : FloatArray
            void volume, [m^3]; of the shape of ``times``
        """
        return _phase_void(self, np.asarray(times, dtype=float) - self.start)

    @property
    def largest_cavity(self) -> float:
        """The largest void volume of a cavity phase [m^3]: V_c where the rotor's delivery has
        caught up with the demand, dV_c/dt = 0 (0 for any other phase)."""
        if self.kind != CAVITY:
            return 0.0
        if self.system.load_flow_rate != 0.0:   # a ramp's phases end at the ramp's end at the latest
            return self._largest_ramp_cavity()
        if self.system.supply_lag != 0.0:
            return self._largest_rising_cavity()
        peak = _clamp_duration(self.system, self.speed)
        if math.isfinite(self.end):
            peak = min(peak, self.end - self.start)
        elif not math.isfinite(peak):
            return math.inf
        return float(_cavity_volume(self.system, self.speed, np.asarray(peak), self.volume))


    def _largest_rising_cavity(self) -> float:
        """:attr:`largest_cavity` under a first-order supply: V_c at the phase's start and where its
        rate, the deficit of :func:`_rising_deficit`, changes sign."""
        deficit = _rising_deficit(self.system, self.speed)
        length = self.end - self.start if math.isfinite(self.end) else deficit.settled_after()
        if not math.isfinite(length):
            return math.inf
        times = np.array([0.0, *deficit.zeros(length), length])
        return float(np.max(_cavity_volume(self.system, self.speed, times, self.volume)))

    def _largest_ramp_cavity(self) -> float:
        """:attr:`largest_cavity` during a ramp: V_c at the phase's ends and where its rate
        ``-h`` vanishes (:func:`_delivery_surplus`, monotone between :func:`_surplus_knots`)."""
        length = self.end - self.start
        times = np.array([0.0, *_surplus_zeros(self.system, self.speed, length), length])
        return float(np.max(_cavity_volume(self.system, self.speed, times, self.volume)))


def _phase_void(phase: Phase, tau: FloatArray) -> FloatArray:
    """V_c [m^3] a time ``tau`` [s] into a phase: a cavity's, a held rest's under the cavity model
    (the load draws its demand from the void while the rotor waits, ``V_0 + Q tau``), else 0."""
    if phase.kind == CAVITY:
        return _cavity_volume(phase.system, phase.speed, tau, phase.volume)
    if phase.kind == STICK and phase.held == CAVITY:
        return phase.volume + phase.system.held_demand * tau
    return np.zeros_like(tau)


def slide_signals(s: SlideSystem, speed: float, pressure: float) -> tuple[ResponseSignal, ResponseSignal]:
    """omega(t) [rad/s] and P_B(t) [Pa] of a slide from ``(speed, pressure)`` as closed-form signals.

    Eq. 18 is forced by ``omega_n^2 omega_0(Q_B(t))``; during a ramp ``omega_0`` rises at
    ``g = (d omega_0/d Q_B) dQ_B/dt`` and the forced response is ``omega_0(t) - 2 zeta g/omega_n``
    (docs/derivations.md, section 16), the free response carrying the rest of the start state.

    Parameters
    ----------
    s
        SlideSystem, the point's constants (SI)
    speed
        omega at the slide's start, [rad/s]
    pressure
        P_B at the slide's start, relative to the tank, [Pa]

    Returns
    -------
    omega : ResponseSignal
        ResponseSignal of the rotor speed, [rad/s]
    P_B : ResponseSignal
        ResponseSignal of the load pressure, [Pa]
    """
    if s.supply_lag != 0.0:
        return _rising_slide_signals(s, speed, pressure)
    wn, zeta, w0 = s.natural_frequency, s.damping_ratio, s.steady_speed
    v0 = s.acceleration(speed, pressure)
    g = s.speed_per_flow * s.load_flow_rate if s.load_flow_rate != 0.0 else 0.0
    forced = w0 - 2.0 * zeta * g / wn if g != 0.0 else w0
    omega = ResponseSignal(forced, speed - forced, v0 - g, wn, zeta, g)
    # P_B = c0 + c_w omega + c_a omega' (Eq. 12 solved): also a free response plus an affine part
    c_w = float(s.pressure_for(1.0, 0.0) - s.pressure_for(0.0, 0.0))
    c_a = float(s.pressure_for(0.0, 1.0) - s.pressure_for(0.0, 0.0))
    c0 = float(s.pressure_for(0.0, 0.0))
    accel = omega.derivative()
    p = ResponseSignal(c0 + c_w * forced + c_a * g, c_w * omega.y0 + c_a * accel.y0, c_w * omega.y1 + c_a * accel.y1,
                       wn, zeta, c_w * g)
    return omega, p


def _rising_slide_signals(s: SlideSystem, speed: float, pressure: float) -> tuple[ResponseSignal, ResponseSignal]:
    """:func:`slide_signals` under a first-order supply (docs/derivations.md, section 25).

    Eq. 12 + 10 are ``x' = M x + u P_A(t) + c`` for ``x = (omega, P_B)``, affine; with
    ``P_A = P_set - G exp(-r t)`` the forced response is the steady state at P_set plus
    ``v exp(-r t)``, ``(M + r I) v = u G``, and the free response of Eq. 18 carries the rest of
    the start state: ``y(0) = x(0) - x_set - v``, ``y'(0) = x'(0) + r v``. M and ``u G`` are
    differences of Eq. 12 + 10 themselves (affine, so exact up to rounding at these scales).
    """
    wn, zeta, r = s.natural_frequency, s.damping_ratio, s.supply_rate
    w_set = s.steady_speed
    p_set = float(s.pressure_for(w_set, 0.0))
    scale_w, scale_p = max(abs(w_set), 1.0), max(abs(s.supply_pressure), 1.0)
    base = np.array(s.rates(0.0, 0.0, s.supply_pressure))
    M = np.column_stack([(np.array(s.rates(scale_w, 0.0, s.supply_pressure)) - base) / scale_w,
                         (np.array(s.rates(0.0, scale_p, s.supply_pressure)) - base) / scale_p])
    forcing = base - np.array(s.rates(0.0, 0.0, s.supply_now))
    shifted = M + r * np.eye(2)
    if abs(float(np.linalg.det(shifted))) <= rising_supply.RESONANT * (r * r + wn * wn):
        raise rising_supply.resonance_error("a time constant of the sliding rotor (a real root of Eq. 18)", 1.0 / r)
    v_w, v_p = (float(x) for x in np.linalg.solve(shifted, forcing))
    accel, rise = s.rates(speed, pressure, s.supply_now)
    omega = ResponseSignal(w_set, speed - w_set - v_w, accel + r * v_w, wn, zeta, 0.0, v_w, r)
    p = ResponseSignal(p_set, pressure - p_set - v_p, rise + r * v_p, wn, zeta, 0.0, v_p, r)
    return omega, p


def held_speed_sum(s: SlideSystem, start: float) -> ExponentialSum:
    """omega(tau) of a clamp or cavity under a first-order supply (:mod:`~hydrocreep.engines.rising_supply`).

    Parameters
    ----------
    s
        SlideSystem, the point's constants at the phase's start (SI)
    start
        omega at the phase's start, [rad/s]

    Returns
    -------
    omega : ExponentialSum
        the speed, [rad/s]
    """
    gap = s.held_torques[0] - s.settled_supply().held_torques[0]
    return rising_supply.held_speed(start, s.held_torques, gap, s.supply_rate)


def _rising_void(s: SlideSystem, start: float, volume: float) -> ExponentialSum:
    """V_c(tau) [m^3] of a cavity under a first-order supply."""
    return rising_supply.void_volume(held_speed_sum(s, start), volume, s.held_demand, s.b / TWO_PI)


def _rising_deficit(s: SlideSystem, start: float) -> ExponentialSum:
    """``Q - omega b/2pi`` [m^3/s] while held under a first-order supply: what the rotor's delivery lacks."""
    return held_speed_sum(s, start).affine(-s.b / TWO_PI, s.held_demand)


def _restart_gap(s: SlideSystem) -> float:
    """How far the restart pressure P_B0 lies below its value at P_set at the phase's start [Pa]:
    Eq. 14 moves it by ``a/b`` per pascal of P_A (docs/derivations.md, section 25)."""
    return s.a / s.b * s.supply_lag


def _rising_restart(s: SlideSystem, stop_pressure: float) -> float:
    """How long a rotor stuck at ``stop_pressure`` rests under a first-order supply [s]: until
    ``P_B(tau)`` (:func:`_stick_pressure`) falls to the rising restart pressure
    ``P_B0 - gap exp(-r tau)``; inf where it never does."""
    leak, drift = _stick_time_constants(s)
    gap, r = _restart_gap(s), s.supply_rate
    if leak == 0.0:
        f = ExponentialSum((stop_pressure - s.start_pressure, -drift), (gap,), (r,))
    elif leak == r:
        f = ExponentialSum((-drift / leak - s.start_pressure,), (stop_pressure + drift / leak + gap,), (r,))
    else:
        f = ExponentialSum((-drift / leak - s.start_pressure,), (stop_pressure + drift / leak, gap), (leak, r))
    return rising_supply.first_return(f, stop_pressure - (s.start_pressure - gap), -1.0)


def _held_rest_duration(s: SlideSystem) -> float:
    """How long a rotor resting with P_B held at the floor waits for the rising supply [s]: until
    the restart pressure ``P_B0 - gap exp(-r tau)`` reaches the floor (0 if it has; inf if it never will)."""
    gap, room = _restart_gap(s), s.start_pressure - s.floor
    if not s.breaks_away:
        return math.inf
    if gap <= room:
        return 0.0
    return math.log(gap / room) / s.supply_rate


def _stick_time_constants(s: SlideSystem) -> tuple[float, float]:
    """(leak rate 1/tau [1/s], pressure drift at P_B = 0 [Pa/s]) of the stick phase."""
    beta_V0 = s.compressibility * s.fluid_volume
    leak = s.leakage_coefficient * s.b / (TWO_PI * s.viscosity * beta_V0)
    return leak, s.load_flow / beta_V0


def _stick_pressure(s: SlideSystem, start: float, tau: FloatArray) -> FloatArray:
    """P_B(t) while stuck: beta V0 P_B' = -C_s b P_B/(2 pi mu) - Q_B (exponential, or linear
    without leakage), written with expm1 so that it stays exact as C_s -> 0. During a ramp
    ``Q_B = Q + r tau`` adds ``-(r/beta V0) phi(tau)``, ``phi = (k tau + expm1(-k tau))/k^2``
    (``tau^2/2`` without leakage; docs/derivations.md, section 16)."""
    leak, drift = _stick_time_constants(s)
    tau = np.asarray(tau, dtype=float)
    pressure = start - drift * tau if leak == 0.0 else start + (start + drift / leak) * np.expm1(-leak * tau)
    if s.load_flow_rate != 0.0:
        pressure = pressure - s.load_flow_rate / (s.compressibility * s.fluid_volume) * _ramp_integral(leak, tau)
    return pressure


def _ramp_integral(rate: float, tau: FloatArray) -> FloatArray:
    """``phi(tau) = int_0^tau (1 - exp(-rate (tau - u))) / rate du = (rate tau + expm1(-rate tau))/rate^2``
    [s^2]: how a ramp's demand accumulates against a first-order decay at ``rate`` [1/s]; its
    series ``tau^2/2 - rate tau^3/6 + rate^2 tau^4/24`` where ``rate tau`` is small (the closed
    form cancels there)."""
    x = rate * np.asarray(tau, dtype=float)
    small = np.abs(x) < 1e-3
    with np.errstate(divide="ignore", invalid="ignore"):
        closed = (x + np.expm1(-x)) / (rate * rate) if rate != 0.0 else np.zeros_like(x)
    series = tau * tau * (0.5 - x / 6.0 + x * x / 24.0)
    return np.where(small, series, closed)


def _stick_duration(s: SlideSystem, stop_pressure: float, restart_pressure: float, remaining: float = math.inf) -> float:
    """Time for P_B to fall from the stop pressure to the restart pressure (inf if never; during
    a ramp, inf if not within ``remaining`` [s], where the ramp's end cuts the phase)."""
    leak, drift = _stick_time_constants(s)
    drop = stop_pressure - restart_pressure
    if drop <= 0.0:
        return 0.0
    if s.load_flow_rate != 0.0:
        return _first_fall(lambda tau: float(_stick_pressure(s, stop_pressure, np.asarray(tau))) - restart_pressure,
                           np.array([0.0, remaining]))
    if leak == 0.0:
        return drop / drift if drift > 0 else math.inf
    floor_gap = restart_pressure + drift / leak   # restart pressure above the asymptote P_inf
    if floor_gap <= 0.0:
        return math.inf
    return math.log1p(drop / floor_gap) / leak


def _clamp_torques(s: SlideSystem) -> tuple[float, float, float]:
    """(K [N*m], D [N*m*s], J [kg*m^2]) of ``J omega' = K - D omega`` at P_B = 0 (:attr:`SlideSystem.held_torques`)."""
    return s.held_torques


def _clamp_speed(s: SlideSystem, start: float, tau: FloatArray) -> FloatArray:
    """omega(t) while P_B is held at 0: J omega' = K - D omega."""
    if s.supply_lag != 0.0:
        return held_speed_sum(s, start).evaluate(tau)
    K, D, J = _clamp_torques(s)
    if D == 0.0:
        return start + K / J * tau
    return start + (K / D - start) * -np.expm1(-D / J * tau)


def _clamp_duration(s: SlideSystem, start: float, remaining: float = math.inf) -> float:
    """Time for the rotor's delivery omega b/2pi to reach the demand Q_B while clamped (during a
    ramp: the first rise of :func:`_delivery_surplus` through 0 within ``remaining`` [s], inf
    if none, where the ramp's end cuts the phase)."""
    target = TWO_PI * s.held_demand / s.b
    if start >= target:
        return 0.0
    if s.supply_lag != 0.0:
        return rising_supply.first_return(_rising_deficit(s, start), s.held_demand - s.b / TWO_PI * start, -1.0)
    if s.load_flow_rate != 0.0:
        return _first_fall(lambda tau: -float(_delivery_surplus(s, start, np.asarray(tau))),
                           _surplus_knots(s, start, remaining))
    K, D, J = _clamp_torques(s)
    if D == 0.0:
        return (target - start) * J / K
    final = K / D
    if target >= final:
        return math.inf
    return -J / D * math.log1p(-(target - start) / (final - start))


def _cavity_volume(s: SlideSystem, start: float, tau: FloatArray, volume: float = 0.0) -> FloatArray:
    """V_c(tau) = volume + Q_B tau - (b/2pi) int_0^tau omega, omega of :func:`_clamp_speed` [m^3]
    (``volume``: the void at the phase's start, 0 but after a load change inside a cavity):
    ``(Q_B - b omega_f/2pi) tau + (b/2pi)(omega_f - omega_s)(J/D)(1 - exp(-D tau/J))`` with
    ``omega_f = K/D`` (``Q_B tau - (b/2pi)(omega_s tau + K tau^2/2J)`` without viscous loss)."""
    if s.supply_lag != 0.0:
        return _rising_void(s, start, volume).evaluate(tau)
    K, D, J = _clamp_torques(s)
    tau = np.asarray(tau, dtype=float)
    per_radian = s.b / TWO_PI
    ramp = 0.5 * s.load_flow_rate * tau * tau   # a ramp's demand, int_0^tau r u du (docs/derivations.md, section 16)
    if D == 0.0:
        return volume + (s.held_demand - per_radian * start) * tau - per_radian * K / (2.0 * J) * tau * tau + ramp
    final = K / D
    return volume + (s.held_demand - per_radian * final) * tau + per_radian * (final - start) * (J / D) * -np.expm1(
        -D / J * tau) + ramp


def _delivery_surplus(s: SlideSystem, start: float, tau: FloatArray) -> FloatArray:
    """``h(tau) = omega(tau) b/2pi - Q_B(tau)`` [m^3/s] while P_B is held at 0: the rotor's
    delivery over the demand (``-dV_c/dt`` in a cavity)."""
    return s.b / TWO_PI * _clamp_speed(s, start, tau) - s.held_demand - s.load_flow_rate * np.asarray(tau, dtype=float)


def _surplus_knots(s: SlideSystem, start: float, remaining: float) -> FloatArray:
    """0, the one extremum of :func:`_delivery_surplus` in (0, remaining) if any, and ``remaining``:
    ``h' = (b/2pi) (K - D omega_s)/J exp(-D tau/J) - r`` vanishes at most once."""
    K, D, J = _clamp_torques(s)
    knots = [0.0, remaining]
    initial = s.b / TWO_PI * (K - D * start) / J   # h' + r at tau = 0
    ratio = s.load_flow_rate / initial if initial != 0.0 else math.inf
    if D > 0.0 and 0.0 < ratio < 1.0:
        extremum = -J / D * math.log(ratio)
        if extremum < remaining:
            knots.insert(1, extremum)
    return np.array(knots)


def _first_fall(f: Callable[[float], float], knots: FloatArray) -> float:
    """The first time, between consecutive ``knots`` [s] (``f`` monotone between them), at which
    ``f`` goes from above 0 to 0, located by ``brentq``; inf if it does not in the knots' span."""
    values = [f(float(x)) for x in knots]
    for left, right, f_left, f_right in zip(knots[:-1], knots[1:], values[:-1], values[1:]):
        if f_left > 0.0 and f_right <= 0.0:
            if f_right == 0.0:
                return float(right)
            return float(brentq(f, float(left), float(right), xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200))
    return math.inf


def _surplus_zeros(s: SlideSystem, start: float, length: float) -> list[float]:
    """Where :func:`_delivery_surplus` changes sign in (0, length) [s]: at most one between
    consecutive :func:`_surplus_knots`, located by ``brentq``. In a cavity these are the
    extrema of V_c."""
    knots = _surplus_knots(s, start, length)
    surplus = _delivery_surplus(s, start, knots)

    def h(tau: float) -> float:
        return float(_delivery_surplus(s, start, np.asarray(tau)))

    return [float(brentq(h, float(left), float(right), xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200))
            for left, right, h_left, h_right in zip(knots[:-1], knots[1:], surplus[:-1], surplus[1:])
            if h_left * h_right < 0.0]


def _ramp_cavity_duration(s: SlideSystem, start: float, volume: float, remaining: float) -> float:
    """:func:`_cavity_duration` during a ramp: V_c is monotone between the zeros of its rate
    ``-h`` (:func:`_surplus_zeros`), so its first fall to 0 is bracketed by them."""
    return _first_fall(lambda tau: float(_cavity_volume(s, start, np.asarray(tau), volume)),
                       np.unique(np.array([0.0, *_surplus_zeros(s, start, remaining), remaining])))


def _cavity_duration(s: SlideSystem, start: float, volume: float = 0.0, remaining: float = math.inf) -> float:
    """Time for the rotor to refill the cavity it opened at speed ``start`` (V_c back to 0), [s];
    inf where its delivery can never exceed the demand. ``volume`` is the void at the start
    (not 0 after a load change inside a cavity): V_c then starts above 0, and the bound
    ``tau_max`` grows by it.

    V_c rises while the delivery is below the demand and falls after (it is concave: the rotor
    accelerates), so its one positive root lies beyond the peak (where the delivery equals the
    demand, :func:`_clamp_duration`) and before ``tau_max``, where the bounded exponential part
    can no longer outweigh the linear one; Brent's method locates it to ~1e-13 s.
    """
    K, D, J = _clamp_torques(s)
    per_radian = s.b / TWO_PI
    deficit = s.held_demand - per_radian * start          # dV_c/dt at the start, > 0 without a void
    if deficit <= 0.0 and volume <= 0.0:
        return 0.0
    if s.supply_lag != 0.0:
        return rising_supply.first_return(_rising_void(s, start, volume), volume, deficit)
    if s.load_flow_rate != 0.0:
        return _ramp_cavity_duration(s, start, volume, remaining)
    if D == 0.0:   # V_c = volume + deficit tau - per_radian K tau^2/2J
        if K <= 0:
            return math.inf
        curvature = per_radian * K / (2.0 * J)
        return (deficit + math.sqrt(deficit * deficit + 4.0 * curvature * volume)) / (2.0 * curvature)
    final = K / D
    surplus = per_radian * final - s.held_demand         # -dV_c/dt as tau -> inf
    if surplus <= 0.0:
        return math.inf
    peak = _clamp_duration(s, start)
    slope, scale, rate = s.held_demand - per_radian * final, per_radian * (final - start) * (J / D), D / J
    upper = (volume + max(scale, 0.0)) / surplus
    if not upper > peak:
        return upper

    def void(tau: float) -> float:   # _cavity_volume in floats: Brent calls it many times
        return volume + slope * tau - scale * math.expm1(-rate * tau)

    if void(upper) >= 0.0:   # the exponential part underflowed at the bound: that is the root
        return upper
    return float(brentq(void, peak, upper, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200))


def _horizon(signal: ResponseSignal, remaining: float, period: float) -> float:
    """How far ahead a downward zero crossing of ``signal`` can lie, at most ``remaining``: two
    periods past the envelope bound (an undamped signal is periodic, so two periods); during a
    ramp (an affine part) all of ``remaining``, which the ramp's end bounds."""
    if signal.slope != 0.0:
        return remaining
    if signal.decay != 0.0:   # free part and exponential each below half the offset (section 25)
        half = 0.5 * abs(signal.offset)
        if half == 0.0:   # a signal about 0 crosses it for as long as it swings, as below
            return remaining if signal.zeta > 0 else min(remaining, 2.0 * period)
        fading = math.log(abs(signal.decay) / half) / signal.decay_rate if abs(signal.decay) > half else 0.0
        settled = max(signal.settled_after(half), fading)
        return min(remaining, (settled if math.isfinite(settled) else fading) + 2.0 * period)
    settled = signal.settled_after(abs(signal.offset))
    if not math.isfinite(settled):
        return remaining if signal.zeta > 0 and signal.offset == 0 else min(remaining, 2.0 * period)
    return min(remaining, settled + 2.0 * period)


def _falls_at_start(s: SlideSystem, speed: float, pressure: float, p: ResponseSignal) -> bool:
    """Whether P_B, at or below 0 at the start of a slide, is falling there (the clamp holds).

    Leaving the clamp, the rotor delivers exactly the demand, so ``dP_B/dt`` is zero in exact
    arithmetic and its computed value only rounding noise: deciding on its sign chattered
    between clamp and slide without end. The flow balance of Eq. 10 is compared with the size
    of its terms instead, and a balance within rounding is decided by ``d^2P_B/dt^2``, which
    has the sign of the rotor's acceleration (positive when the clamp ends).
    """
    delivered = speed * s.b / TWO_PI
    leaked = s.leakage_coefficient * s.b * pressure / (TWO_PI * s.viscosity)
    balance = delivered - s.load_flow - leaked
    if abs(balance) > 64 * np.finfo(float).eps * (abs(delivered) + abs(s.load_flow) + abs(leaked)):
        return balance < 0.0
    return float(p.derivative().derivative()(0.0)) < 0.0


@dataclass
class Simulation:
    """The phases of a stick-slip response over ``[0, duration]``."""

    system: SlideSystem
    duration: float
    cavitation: Cavitation
    phases: list[Phase]
    warnings: list[SimulationNote]
    #: the load changes of the run, (time [s], new load flow [m^3/s], ramp time [s], 0 for a step),
    #: in time order
    load_steps: list[tuple[float, float, float]] = field(default_factory=list)
    #: ``(first, length, end)`` where the motion repeats: ``phases[first + length:end]`` are
    #: copies, shifted in time, of the cycle ``phases[first:first + length]`` (None: no copies)
    repeats: tuple[int, int, int] | None = None
    #: whether the run starts at rest (a supply switched on at t = 0): that first rest is no stop
    from_rest: bool = False
    _starts: FloatArray | None = field(default=None, init=False, repr=False, compare=False)

    def template(self, index: NDArray[np.intp]) -> NDArray[np.intp]:
        """The phase each of the phase numbers ``index`` copies (itself where it is no copy).

        Parameters
        ----------
        index
            phase numbers, [-]

        Returns
        -------
        templates : NDArray[np.intp]
            the phase number each copies, [-]; of the shape of ``index``
        """
        if self.repeats is None:
            return index
        first, length, end = self.repeats
        copied = (index >= first + length) & (index < end)
        return np.where(copied, first + (index - first) % length, index)

    def _start_times(self) -> FloatArray:
        """The phases' start times [s], as an array (kept while the phases are the same many)."""
        if self._starts is None or self._starts.size != len(self.phases):
            self._starts = np.array([p.start for p in self.phases])
        return self._starts

    def is_copy(self, k: int) -> bool:
        """Whether phase ``k`` copies an earlier phase of the cycle (:attr:`repeats`).

        Parameters
        ----------
        k
            a phase number, [-]

        Returns
        -------
        copy : bool
            whether it copies an earlier phase
        """
        return self.repeats is not None and self.repeats[0] + self.repeats[1] <= k < self.repeats[2]

    def _grouped(self, times: FloatArray) -> tuple[FloatArray, list[tuple[Phase, NDArray[np.intp]]]]:
        """(the time of each sample from its phase's start [s], each phase that has samples
        with their positions): a copied phase's samples go with its template's, which is the
        same phase shifted in time, so a long periodic run is evaluated in a few array
        operations (the work grows with samples plus phases)."""
        starts = self._start_times()
        index = np.clip(np.searchsorted(starts, times, side="right") - 1, 0, len(self.phases) - 1)
        tau = times - starts[index]
        if self.repeats is not None and index.size and bool(np.all(index[1:] >= index[:-1])):
            return tau, self._grouped_in_order(index)
        index = self.template(index)
        order = np.argsort(index, kind="stable")
        bounds = np.searchsorted(index[order], np.arange(len(self.phases) + 1))
        return tau, [(self.phases[k], order[bounds[k]:bounds[k + 1]]) for k in np.nonzero(np.diff(bounds))[0]]

    def _grouped_in_order(self, index: NDArray[np.intp]) -> list[tuple[Phase, NDArray[np.intp]]]:
        """:meth:`_grouped`'s phases and positions where the samples are in time order (``index``,
        each sample's phase number, does not decrease): each phase's samples are a run of
        positions, and a template's are its own run and those of its copies."""
        assert self.repeats is not None
        first, length, end = self.repeats
        low, high = int(index[0]), int(index[-1]) + 1   # the phases that have samples
        bounds = np.searchsorted(index, np.arange(low, high + 1))
        own = [k for k in (*range(first), *range(end, len(self.phases))) if low <= k < high]
        numbers = [(k, np.array([k])) for k in own]
        for k in range(first, first + length):
            copies = np.arange(k, end, length)
            numbers.append((k, copies[(copies >= low) & (copies < high)]))
        groups = []
        for k, chosen in numbers:
            starts, counts = bounds[chosen - low], bounds[chosen - low + 1] - bounds[chosen - low]
            total = int(counts.sum())
            if total:
                # the runs starts[i] .. starts[i] + counts[i] - 1, one after the other
                positions = np.arange(total) + np.repeat(starts - (np.cumsum(counts) - counts), counts)
                groups.append((self.phases[k], positions))
        return groups

    def trace(self, times: FloatArray) -> tuple[FloatArray, FloatArray, NDArray[np.object_]]:
        """omega [rad/s], P_B [Pa] and the phase kind at ``times`` in ``[0, duration]``.

        Parameters
        ----------
        times
            times in ``[0, duration]``, [s], shape (n,)

        Returns
        -------
        omega : FloatArray
            rotor speed, [rad/s], shape (n,)
        P_B : FloatArray
            load pressure relative to the tank, [Pa], shape (n,)
        kind : NDArray[np.object_]
            the phase kind at each time (str), shape (n,)
        """
        return self._trace_grouped(*self._grouped(np.asarray(times, dtype=float)))

    def _trace_grouped(self, tau: FloatArray, groups: list[tuple[Phase, NDArray[np.intp]]]
                       ) -> tuple[FloatArray, FloatArray, NDArray[np.object_]]:
        omega = np.empty_like(tau)
        pressure = np.empty_like(tau)
        state = np.empty(tau.shape, dtype=object)
        for phase, chosen in groups:
            omega[chosen], pressure[chosen] = phase.evaluate_from_start(tau[chosen])
            state[chosen] = phase.kind
        return omega, pressure, state

    def _cavity_volume_grouped(self, tau: FloatArray, groups: list[tuple[Phase, NDArray[np.intp]]]) -> FloatArray:
        volume = np.zeros_like(tau)
        for phase, chosen in groups:
            if phase.kind == CAVITY or phase.held == CAVITY:
                volume[chosen] = _phase_void(phase, tau[chosen])
        return volume

    def trace_result(self, times: FloatArray) -> TraceResult:
        """The response at ``times`` in ``[0, duration]`` as a :class:`~hydrocreep.engines.trace.TraceResult`
        (no rotor angle: the phases' closed forms are of the speed and the pressures).

        Parameters
        ----------
        times
            times in ``[0, duration]``, [s], shape (n,)

        Returns
        -------
        trace : TraceResult
            the response at ``times``, SI
        """
        times = np.asarray(times, dtype=float)
        states, phase = self.samples(times)
        return dataclasses.replace(self._findings(times[:0]), time=times, states=states, phase=phase)

    def deferred_trace(self, times: FloatArray) -> TraceSamples:
        """:meth:`trace_result` at ``times`` with its samples made when asked, a part at a time
        if the reader writes them out as they come.

        Parameters
        ----------
        times
            times in ``[0, duration]``, [s], shape (n,)

        Returns
        -------
        samples : TraceSamples
            the response at ``times`` when asked, SI
        """
        times = np.asarray(times, dtype=float)
        return TraceSamples(times, self._findings(times[:0]), self.samples, self.column)

    def _findings(self, times: FloatArray) -> TraceResult:
        """The trace with no samples: the stops, restarts, load changes and cavities."""
        held = sum(min(p.end, self.duration) - p.start for p in self.phases if p.kind in (CLAMP, CAVITY))
        empty = np.empty(0)
        states = {"speed": empty, "load_pressure": empty, "cavity_volume": empty}
        rests = self._rests()
        return TraceResult("exact", times, states, np.empty(0, dtype=object), [stop for stop, _ in rests],
                           self._restarts(rests), self.load_change_responses(), held, self.largest_cavity)

    def samples(self, times: FloatArray) -> tuple[dict[str, FloatArray], NDArray[np.object_]]:
        """The trace's states (speed, load pressure, cavity volume) and phase kinds at ``times``
        [s], made :data:`~hydrocreep.engines.trace.TRACE_CHUNK` samples at a time (the
        temporaries of a long trace stay that size).

        Parameters
        ----------
        times
            times in ``[0, duration]``, [s], shape (n,)

        Returns
        -------
        states : dict[str, FloatArray]
            ``speed`` [rad/s], ``load_pressure`` [Pa], ``cavity_volume`` [m^3], each of shape (n,)
        kinds : NDArray[np.object_]
            the phase kind at each time (str), shape (n,)
        """
        times = np.asarray(times, dtype=float)
        speed, pressure, volume = np.empty_like(times), np.empty_like(times), np.empty_like(times)
        state = np.empty(times.shape, dtype=object)
        for low in range(0, times.size, TRACE_CHUNK):
            part = slice(low, low + TRACE_CHUNK)
            grouped = self._grouped(times[part])
            speed[part], pressure[part], state[part] = self._trace_grouped(*grouped)
            volume[part] = self._cavity_volume_grouped(*grouped)
        return {"speed": speed, "load_pressure": pressure, "cavity_volume": volume}, state

    def column(self, times: FloatArray, name: str) -> NDArray[Any]:
        """One column of :meth:`samples` at ``times`` [s], ``name`` a state (``speed``,
        ``load_pressure``, ``cavity_volume``) or ``phase``, made alone with the same expressions
        (a writer that writes the columns one after the other makes each once).

        Parameters
        ----------
        times
            times in ``[0, duration]``, [s], shape (n,)
        name
            ``speed``, ``load_pressure``, ``cavity_volume`` or ``phase``

        Returns
        -------
        column : NDArray[Any]
            the column at ``times`` ([rad/s], [Pa], [m^3] or the phase kind), shape (n,)
        """
        times = np.asarray(times, dtype=float)
        values = np.empty(times.shape, dtype=object if name == "phase" else np.float64)
        for low in range(0, times.size, TRACE_CHUNK):
            part = slice(low, low + TRACE_CHUNK)
            tau, groups = self._grouped(times[part])
            if name == "cavity_volume":
                values[part] = self._cavity_volume_grouped(tau, groups)
            elif name == "phase":
                for phase, chosen in groups:
                    values[part][chosen] = phase.kind
            else:
                values[part] = self._trace_grouped(tau, groups)[0 if name == "speed" else 1]
        return values

    def cavity_volume(self, times: FloatArray) -> FloatArray:
        """The void volume V_c [m^3] at ``times`` (0 outside the cavities).

        Parameters
        ----------
        times
            times in ``[0, duration]``, [s]

        Returns
        -------
        V_c : FloatArray
            void volume, [m^3]; of the shape of ``times``
        """
        return self._cavity_volume_grouped(*self._grouped(np.asarray(times, dtype=float)))

    @property
    def largest_cavity(self) -> tuple[float, float]:
        """(largest void volume [m^3], time it refilled [s]; inf if it never did) over the
        phases that start inside the duration; (0, NaN) without a cavity. A copied cavity
        (:attr:`repeats`) is its template's, the same void later, and so is a void within
        :data:`SAME_VOID` of the largest (a cycle solved again differs from its first pass at
        rounding, some 1e-14): the first of those is the largest."""
        cavities = [p for k, p in enumerate(self.phases)
                    if p.kind == CAVITY and p.start <= self.duration and not self.is_copy(k)]
        if not cavities:
            return 0.0, math.nan
        top = max(p.largest_cavity for p in cavities)
        largest = next(p for p in cavities if p.largest_cavity >= top * (1.0 - SAME_VOID))
        return top, largest.end

    def lowest_speed(self, start: float, end: float) -> float:
        """The lowest rotor speed [rad/s] over ``[start, end]`` (inside the duration), exactly:
        at the ends of the window and of its phases, and at each slide's extrema in it (a clamp's
        or cavity's speed is monotone, a stick's 0).

        Parameters
        ----------
        start, end
            the window, inside the duration, [s]

        Returns
        -------
        omega_min : float
            lowest rotor speed over the window, [rad/s]
        """
        times = [start, end]
        for phase in self.phases:
            if phase.end < start or phase.start > end:
                continue
            if phase.kind == STICK:
                return 0.0
            first, last = max(phase.start, start), min(phase.end, end)
            times += [first, last]
            if phase.kind == SLIDE:
                omega, _ = slide_signals(phase.system, phase.speed, phase.pressure)
                extrema = phase.start + omega.extrema(last - phase.start)
                times += [float(x) for x in extrema if x >= first]
        speed, _, _ = self.trace(np.array(times))
        return float(np.min(speed))

    def load_change_responses(self) -> list[tuple[float, float, float, int, float]]:
        """Per load change inside the duration: (time [s], new load flow [m^3/s], the lowest speed
        from its start until the next change or the end [rad/s], the stops in that time, its ramp
        time [s], 0 for a step).

        Returns
        -------
        responses : list[tuple[float, float, float, int, float]]
            one ``(time [s], flow [m^3/s], lowest speed [rad/s], stops [-], ramp time [s])`` a load change
        """
        steps = [step for step in self.load_steps if step[0] < self.duration]
        found = []
        for k, (time, flow, over) in enumerate(steps):
            end = steps[k + 1][0] if k + 1 < len(steps) else self.duration
            stops = sum(1 for stop in self.stop_times if time <= stop < end or (stop == end == self.duration))
            found.append((time, flow, self.lowest_speed(time, end), stops, over))
        return found

    def _rests(self) -> list[tuple[float, float]]:
        """(stop, restart) [s] of each rest of the rotor: a run of stick phases (a load change
        during a rest cuts its stick phase in two, and the rest goes on)."""
        rests: list[tuple[float, float]] = []
        first = self.breakaway_index
        for k, phase in enumerate(self.phases):
            if phase.kind != STICK or k < first:
                continue
            if k > 0 and self.phases[k - 1].kind == STICK:
                rests[-1] = (rests[-1][0], phase.end)
            else:
                rests.append((phase.start, phase.end))
        return rests

    @property
    def breakaway_index(self) -> int:
        """The first phase in which the rotor moves (0 but in a run from rest; the number of
        phases where it never breaks away)."""
        if not self.from_rest:
            return 0
        return next((k for k, p in enumerate(self.phases) if p.kind != STICK), len(self.phases))

    @property
    def breakaway_time(self) -> float:
        """When the rotor first breaks away [s]: 0 but in a run from rest; inf if it never does.
        A breakaway after the duration is its time all the same, the end of the first rest (a
        closed form, found whether or not the run goes on to it)."""
        k = self.breakaway_index
        if k < len(self.phases):
            return self.phases[k].start
        return self.phases[-1].end if self.phases else math.inf

    @property
    def stop_times(self) -> list[float]:
        """The times the rotor comes to rest, [s]."""
        return [stop for stop, _ in self._rests()]

    @property
    def restart_times(self) -> list[float]:
        """The times the rotor breaks away again within the duration, [s]."""
        return self._restarts(self._rests())

    def _restarts(self, rests: list[tuple[float, float]]) -> list[float]:
        return [end for _, end in rests if math.isfinite(end) and end <= self.duration]


#: A load change of the exact engine: (time [s], new load flow Q_B [m^3/s]), a step of the demand,
#: or (time [s], new load flow [m^3/s], ramp time [s]): a linear ramp from the demand then to the
#: new flow (a ramp time of 0 is a step).
LoadStep = tuple[float, float] | tuple[float, float, float]
#: Where the demand's course changes: (time [s], Q_B there [m^3/s], dQ_B/dt after it [m^3/s^2]).
_Breakpoint = tuple[float, float, float]


def _state_at(kind: str, s: SlideSystem, speed: float, pressure: float, volume: float,
              tau: float) -> tuple[float, float, float]:
    """(omega [rad/s], P_B [Pa], V_c [m^3]) a time ``tau`` [s] into a phase that started in
    ``(speed, pressure, volume)``: where a load change cuts the phase."""
    if kind == SLIDE:
        omega, p = slide_signals(s, speed, pressure)
        return float(omega(tau)), float(p(tau)), 0.0
    if kind == STICK:
        return 0.0, float(_stick_pressure(s, pressure, np.asarray(tau))), 0.0
    end_speed = float(_clamp_speed(s, speed, np.asarray(tau)))
    return end_speed, s.floor, float(_cavity_volume(s, speed, np.asarray(tau), volume)) if kind == CAVITY else 0.0


def _start_state(system: SlideSystem, steady_start: bool) -> tuple[float, float]:
    """(omega [rad/s], P_B [Pa]) at t = 0: breakaway (Eq. 14), or the steady state (Eq. 17 and
    Eq. 12 at omega' = 0)."""
    if not steady_start:
        if not system.breaks_away:
            raise InputError("the rotor never breaks away at this operating point")
        return 0.0, system.start_pressure
    speed = system.steady_speed
    pressure = float(system.pressure_for(speed, 0.0))
    if not (speed > 0.0 and math.isfinite(pressure)):
        raise InputError("the point has no steady running to start from (its steady speed is not positive)")
    return speed, pressure


def _breakpoints(load_flow: float, steps: list[tuple[float, float, float]]) -> list[_Breakpoint]:
    """The demand's course from ``load_flow`` [m^3/s] through the load changes: a step is one
    breakpoint, a ramp two (its start, rising at ``(flow - Q_B then)/over``, and its end)."""
    points: list[_Breakpoint] = []
    for time, flow, over in steps:
        if over > 0.0:
            points += [(time, load_flow, (flow - load_flow) / over), (time + over, flow, 0.0)]
        else:
            points.append((time, flow, 0.0))
        load_flow = flow
    return points


def simulate_stick_slip(system: SlideSystem, duration: float, cavitation: Cavitation = Cavitation.CAVITY, *,
                        until_stop: bool = False, steady_start: bool = False,
                        load_steps: Sequence[LoadStep] = (), repeat: bool = True, from_rest: bool = False) -> Simulation:
    """The stick-slip response over ``[0, duration]`` [s], from the start state (breakaway at t = 0)
    or, with ``steady_start``, from the steady state at the point's load flow.

    ``cavitation`` (module docstring): ``"cavity"`` holds P_B at 0 where the linear model would
    go below it until the rotor has refilled the void the load drew (mass-conserving);
    ``"clamp"`` holds it only until the rotor delivers the demand (a load that yields);
    ``"ignore"`` keeps the paper's linear model as written (P_B may go negative).
    ``until_stop`` ends the response at the first stop (a check that asks only whether it stops).
    ``load_steps`` changes the demand: at each ``(time, flow)`` the load flow steps to ``flow``,
    at each ``(time, flow, over)`` it ramps linearly to ``flow`` over ``over`` seconds; the phase
    running at a step or at a ramp's start or end is cut there and goes on from its state (a
    void included) with the new demand, each phase in closed form (a ramp's forced response is
    affine in time, docs/derivations.md, section 16).
    ``repeat`` copies the cycle of a periodic motion instead of solving it again (the same
    phases; docs/derivations.md, section 22); ``repeat=False`` solves every cycle.
    ``from_rest`` starts the rotor at rest with P_B at the tank's pressure (0), as a machine
    whose supply is switched on at t = 0: with a first-order supply (``system.supply_lag`` the
    set pressure, ``supply_rate`` 1/tau) the rotor waits, P_B held at the floor of a held load
    while the load draws its demand, until the rising P_A breaks it away (section 25).

    Parameters
    ----------
    system
        SlideSystem, the point's constants (SI)
    duration
        the response's end, [s]
    cavitation
        the load's cavitation model (``cavity``, ``clamp`` or ``ignore``)
    until_stop
        whether to end at the first stop
    steady_start
        whether to start from the steady state instead of breakaway
    load_steps
        ``(time [s], flow [m^3/s])`` steps and ``(time [s], flow [m^3/s], over [s])`` ramps of the demand
    repeat
        whether to copy the cycle of a periodic motion
    from_rest
        whether to start at rest at t = 0 with P_B = 0 (a supply switched on)

    Returns
    -------
    simulation : Simulation
        the response's phases and what it found
    """
    if cavitation not in CAVITATION_MODES:
        raise InputError(f"cavitation is one of {', '.join(map(repr, CAVITATION_MODES))}, not {cavitation!r}")
    cavitation = Cavitation(cavitation)  # a plain string a caller gave, as its member
    from hydrocreep.model.demand import ordered_changes

    steps = ordered_changes(load_steps)
    if system.supply_lag != 0.0 and (steps or steady_start or not from_rest):
        raise InputError("a first-order supply starts a machine at rest: it is simulated from rest, without load changes")
    pending = _breakpoints(system.load_flow, steps)
    speed, pressure = (0.0, 0.0) if from_rest else _start_state(system, steady_start)
    point = system
    lag = system.supply_lag   # P_set - P_A at t = 0, while it is not 0 to rounding
    run = _Run(duration, cavitation)
    t, kind, volume = 0.0, _rest_kind(system, cavitation) if from_rest else SLIDE, 0.0
    started = not from_rest   # a stop ends the run early only once the rotor has broken away
    ramp: _Breakpoint | None = None   # the ramp under way: its start, flow there, rate
    seen: dict[tuple[object, ...], int] | None = {} if repeat else None   # a slide's start state -> its phase, until one repeats
    while len(run.phases) < MAX_PHASES:
        while pending and pending[0][0] <= t:
            ramp = pending.pop(0)
            system = dataclasses.replace(system, load_flow=ramp[1], load_flow_rate=ramp[2])
            ramp = ramp if ramp[2] != 0.0 else None
        if ramp is not None and t > ramp[0]:   # a phase inside a ramp starts from the demand then
            system = dataclasses.replace(system, load_flow=ramp[1] + ramp[2] * (t - ramp[0]))
        if lag != 0.0:   # each phase starts from the supply's lag then, until P_A rounds to its set value
            system = point.later(lag, t)
            lag = lag if system.supply_lag != 0.0 else 0.0
        if t >= duration:
            break
        if seen is not None and kind == SLIDE and not pending and ramp is None and not until_stop:
            # autonomous from here on: a start state met before begins the same motion again
            key = (system, speed.hex(), pressure.hex(), volume.hex())
            if key in seen:
                t, kind, speed, pressure, volume = run.repeat(seen[key], t)
                seen = None
                continue
            seen[key] = len(run.phases)
        # a ramp's end always cuts its phase (the phase's closed form holds only while it rises)
        change = pending[0][0] if pending and (pending[0][0] < duration or ramp is not None) else None
        noted = len(run.warnings)
        elapsed, following, after = _next_phase(system, kind, t, speed, pressure, volume,
                                                (change if change is not None else duration) - t, cavitation,
                                                run.warnings)
        if change is not None and not t + elapsed <= change:   # the demand changes first: cut the phase there
            elapsed = change - t
            following, after = kind, _state_at(kind, system, speed, pressure, volume, elapsed)
        held = (CAVITY if cavitation == "cavity" else CLAMP) if kind == _HELD_REST else ""
        run.add(Phase(STICK if held else kind, t, t + elapsed, speed, pressure, system, volume, held), elapsed, noted)
        started = started or kind not in (STICK, _HELD_REST)
        t, kind, (speed, pressure, volume) = t + elapsed, following, after
        if kind == STICK and until_stop and started:
            run.phases.append(Phase(STICK, t, math.inf, 0.0, pressure, system))
            break
        if not math.isfinite(t):
            break
    else:
        if t < duration:
            raise _phase_limit(duration)
    return Simulation(point, duration, cavitation, run.phases, run.warnings, steps, run.repeats, from_rest=from_rest)


def _rest_kind(system: SlideSystem, cavitation: Cavitation) -> str:
    """The phase a rotor at rest at t = 0 with P_B = 0 starts in: held at the floor at once where
    the floor is the tank's pressure and the load draws from it, else a rest above the floor."""
    held = cavitation != "ignore" and system.floor == 0.0 and system.held_demand > 0.0
    return _HELD_REST if held else STICK


def _phase_limit(duration: float) -> LimitError:
    return LimitError(f"the response needs more than {MAX_PHASES:,} phases before t = {duration:.6g} s "
                      "(the limit of one simulation); simulate a shorter duration")


@dataclass
class _Run:
    """The phases of a response as they are found, with what repeating a cycle of them needs:
    each phase's own length [s] (``end - start`` rounds) and the notes it gave."""

    duration: float
    cavitation: Cavitation
    phases: list[Phase] = field(default_factory=list)
    warnings: list[SimulationNote] = field(default_factory=list)
    lengths: list[float] = field(default_factory=list)
    notes: list[tuple[SimulationNote, ...]] = field(default_factory=list)
    repeats: tuple[int, int, int] | None = None

    def add(self, phase: Phase, elapsed: float, noted: int) -> None:
        self.phases.append(phase)
        self.lengths.append(elapsed)
        self.notes.append(tuple(self.warnings[noted:]))

    def repeat(self, first: int, t: float) -> tuple[float, str, float, float, float]:
        """Copy the cycle ``phases[first:]``, which has come back to its start state at ``t``
        [s], shifted in time, for as long as each copy is the phase the solve would find
        (docs/derivations.md, section 22): its start inside the duration, and the look-ahead
        of its crossings (:func:`_lookahead`) all inside it. Returns the state at which the
        copying stopped, (t, kind, omega, P_B, V_c), for the solve to go on from."""
        phases, duration = self.phases, self.duration
        cycle = [(phases[j], _lookahead(phases[j], self.cavitation), self.lengths[j], self.notes[j])
                 for j in range(first, len(phases))]
        start = len(phases)
        while True:
            for template, need, elapsed, notes in cycle:
                if t >= duration or duration - t < need:
                    self.repeats = (first, len(cycle), len(phases)) if len(phases) > start else None
                    return t, template.kind, template.speed, template.pressure, template.volume
                if len(phases) >= MAX_PHASES:
                    raise _phase_limit(duration)
                phases.append(Phase(template.kind, t, t + elapsed, template.speed, template.pressure,
                                    template.system, template.volume))
                if notes:
                    self.warnings += [_shifted(note, t + elapsed) for note in notes]
                t = t + elapsed


def _shifted(note: SimulationNote, time: float) -> SimulationNote:
    """A copied phase's note: its ``time`` (the phase's end, where a slide stops) moved to the copy's."""
    if "time" not in dict(note.values):
        return note
    return SimulationNote(note.code, tuple((name, time if name == "time" else value) for name, value in note.values))


def _lookahead(phase: Phase, cavitation: Cavitation) -> float:
    """The time left in the run [s] that a phase needs to be found the same: a slide looks for
    its stop and its fall to P_B = 0 no further than :func:`_horizon` or the end of the run, so
    it is the same phase wherever that horizon lies inside the run; the other phases' ends are
    closed forms of their own (but during a ramp, which a repeated cycle has not)."""
    if phase.kind != SLIDE:
        return 0.0
    s = phase.system
    omega, p = slide_signals(s, phase.speed, phase.pressure)
    wn = s.natural_frequency
    period = TWO_PI / wn if wn > 0 else math.inf
    need = _horizon(omega, math.inf, period)
    return max(need, _horizon(p, math.inf, period)) if cavitation != "ignore" else need


def _next_phase(system: SlideSystem, kind: str, t: float, speed: float, pressure: float, volume: float,
                remaining: float, cavitation: Cavitation,
                warnings: list[SimulationNote]) -> tuple[float, str, tuple[float, float, float]]:
    """How long the phase that starts at ``t`` in ``(speed, pressure, volume)`` lasts [s] (inf if
    it never ends), the phase after it, and the state it hands over."""
    if kind == SLIDE:
        return _next_after_slide(system, t, speed, pressure, remaining, cavitation, warnings)
    if kind == _HELD_REST:
        return _next_after_held_rest(system, volume, cavitation, warnings)
    if kind == STICK and system.supply_lag != 0.0:
        return _next_after_rising_stick(system, pressure, remaining, cavitation)
    if kind == STICK:
        return (_stick_duration(system, pressure, system.start_pressure, remaining), SLIDE,
                (0.0, system.start_pressure, 0.0))
    if kind == CLAMP:
        elapsed = _clamp_duration(system, speed, remaining)
        if not math.isfinite(elapsed) and system.load_flow_rate == 0.0:
            warnings.append(SimulationNote("clamp-never-ends"))
        # the clamp ends when the rotor delivers the demand: omega b/2pi = Q_B, P_B = 0 (at once
        # where it already does: a step down of the demand during a clamp)
        demand = system.held_demand + system.load_flow_rate * elapsed if math.isfinite(elapsed) else system.held_demand
        return elapsed, SLIDE, (TWO_PI * demand / system.b if elapsed > 0.0 else speed, system.floor, 0.0)
    elapsed = _cavity_duration(system, speed, volume, remaining)
    if not math.isfinite(elapsed) and system.load_flow_rate == 0.0:
        warnings.append(SimulationNote("cavity-never-refills"))
    # the cavity ends refilled: the rotor, faster than the demand, raises P_B from 0
    return elapsed, SLIDE, (float(_clamp_speed(system, speed, np.asarray(elapsed))), system.floor, 0.0)


def _next_after_held_rest(system: SlideSystem, volume: float, cavitation: Cavitation,
                          warnings: list[SimulationNote]) -> tuple[float, str, tuple[float, float, float]]:
    """:func:`_next_phase` of a rest with P_B held at the floor: it ends when the rising supply
    breaks the rotor away (:func:`_held_rest_duration`), which then runs held (a cavity with the
    void the load drew meanwhile, or a clamp)."""
    elapsed = _held_rest_duration(system)
    if not math.isfinite(elapsed):
        warnings.append(SimulationNote("no-breakaway"))
        return elapsed, STICK, (0.0, system.floor, volume)
    if cavitation == "cavity":
        return elapsed, CAVITY, (0.0, system.floor, volume + system.held_demand * elapsed)
    return elapsed, CLAMP, (0.0, system.floor, 0.0)


def _next_after_rising_stick(system: SlideSystem, pressure: float, remaining: float,
                             cavitation: Cavitation) -> tuple[float, str, tuple[float, float, float]]:
    """:func:`_next_phase` of a rest above the floor under a first-order supply: it ends at the
    restart (:func:`_rising_restart`) or, first, where the load's demand has drawn P_B down to
    the floor of a held load (the rest goes on held, :func:`_next_after_held_rest`)."""
    restart = _rising_restart(system, pressure)
    falls = cavitation != "ignore" and system.held_demand > 0.0
    floor = _stick_duration(system, pressure, system.floor, remaining) if falls else math.inf
    if floor < restart:
        return floor, _HELD_REST, (0.0, system.floor, 0.0)
    if not math.isfinite(restart):
        return restart, SLIDE, (0.0, pressure, 0.0)
    return restart, SLIDE, (0.0, float(_stick_pressure(system, pressure, np.asarray(restart))), 0.0)


def _next_after_slide(system: SlideSystem, t: float, speed: float, pressure: float, remaining: float,
                      cavitation: Cavitation, warnings: list[SimulationNote]) -> tuple[float, str, tuple[float, float, float]]:
    """:func:`_next_phase` of a slide: it ends at a stop or where P_B falls to 0 (a held load)."""
    omega, p = slide_signals(system, speed, pressure)
    wn = system.natural_frequency
    # Look ahead only as far as a crossing can be: past the time at which the free response's
    # envelope is below the offset, the signal keeps the offset's sign (a look-ahead over the
    # whole remaining time made long runs quadratic in time).
    period = TWO_PI / wn if wn > 0 else remaining
    stop = omega.first_downward_crossing(_horizon(omega, remaining, period))
    held = cavitation != "ignore"
    above_floor = p if system.floor == 0.0 else dataclasses.replace(p, offset=p.offset - system.floor)
    cavitate = above_floor.first_downward_crossing(_horizon(above_floor, remaining, period)) if held else None
    if pressure <= system.floor and held and _falls_at_start(system, speed, pressure, p):
        cavitate = 0.0
    hold = CAVITY if cavitation == "cavity" else CLAMP
    events = [(time, name) for time, name in ((stop, STICK), (cavitate, hold)) if time is not None]
    if not events:
        return math.inf, SLIDE, (speed, pressure, 0.0)
    elapsed, following = min(events)
    if following != STICK:
        return elapsed, following, (float(omega(elapsed)), system.floor, 0.0)
    end_pressure = float(p(elapsed))
    supply = system.supply_pressure - system.supply_lag * math.exp(-system.supply_rate * elapsed)
    driving = float(dynamics.driving_torque(system.a, system.b, supply, end_pressure))
    if driving < -system.static_friction_torque:
        warnings.append(SimulationNote("load-drives-backwards", (("time", t + elapsed), ("torque", driving))))
    return elapsed, STICK, (0.0, end_pressure, 0.0)

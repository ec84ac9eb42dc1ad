"""The exact engine for many points at once, up to each point's first stop.

The same stick-slip system as :mod:`hydrocreep.engines.exact` (Eq. 10 + 12 with static friction,
docs/derivations.md sections 6, 7 and 11), at a constant demand, evaluated on arrays: every
point runs its own sequence of phases, and one pass of the loop advances every point by one
phase, all points in a slide together, all in a cavity together, all in a clamp together:

- **slide**: the closed form of Eq. 18 for the speed and, through Eq. 12 solved for P_B, the
  load pressure (:func:`hydrocreep.engines.exact.slide_signals`); it ends at the first downward
  zero of the speed (a stop) or, with a held load, of P_B;
- **cavity**: P_B held at 0 while the void ``V_c`` the load draws is open; it ends when the
  rotor has refilled it (docs/derivations.md, section 11);
- **clamp**: P_B held at 0 until the rotor's delivery ``omega b/2pi`` reaches the demand.

A point's run ends at its first stop (the check asks only whether, and when, the rotor stops)
or at its duration. The events are bracketed as the scalar engine brackets them (between the
closed-form extrema of a slide's signal, where it is monotone; between a cavity's peak and its
bound ``tau_max``) and located by :func:`brentq_arrays`, Brent's method advancing every point
at once. It is written here rather than taken from scipy.optimize for two measured reasons:
scipy's bracketing solvers are scalar (one call a point and event, in a Python loop, is what
made a nonlinear point cost ~80 ms), and ``scipy.optimize.elementwise``, its array solver,
takes 1.4 s to import. Its iteration is that of :func:`hydrocreep.engines.roots.brentq` (scipy's
``brentq.c``) step for step, element by element, and every closed form is evaluated with the
scalar engine's expressions in the same order, so where numpy's transcendental functions give
the C library's values (they do for float64 on x86-64 without AVX-512) a point's event times
are bit-identical to :func:`hydrocreep.engines.exact.simulate_stick_slip`'s, and in any case
the same whatever company the point keeps in the arrays.

The scalar engine stays the reference (it also runs load changes, ramps, every phase after a
stop, and the trace); this module answers only "does the rotor stop, and when".
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.engines.phase_limits import MAX_PHASES, START_GUARD
from hydrocreep.engines.roots import brent_arrays
from hydrocreep.errors import LimitError
from hydrocreep.model import back_pressure, dynamics
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from hydrocreep.model.modes import Cavitation

if TYPE_CHECKING:
    from hydrocreep.engines.exact import SlideSystem

__all__ = ["BRENT_MAXITER", "SlideSystems", "StartUps", "brentq_arrays", "cavitation_codes", "first_stops",
           "lowest_speeds_of", "lowest_speeds_within", "start_up_lowest_speeds", "start_up_stops", "stops_within"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]
TWO_PI = 2.0 * math.pi

#: Brent's tolerances of the scalar engine's event search: ~1e-15 s, 4 ulp relative.
BRENT_XTOL = 1e-15
BRENT_RTOL = 4 * np.finfo(float).eps
BRENT_MAXITER = 200
#: Open elements at and below which :func:`brentq_arrays` goes on in plain floats (numpy's
#: overhead a call outweighs a handful of elements).
_FLOAT_TAIL = 3
#: Knots (extrema of a slide's signal) evaluated at a time in the search for its first crossing.
_KNOT_BLOCK = 6

# The load's cavitation model per point, as a code, and the phase kinds of a run.
_IGNORE, _CLAMP, _CAVITY = 0, 1, 2
_IN_SLIDE, _IN_CAVITY, _IN_CLAMP, _STUCK = 0, 1, 2, 3
_CODES = {Cavitation.IGNORE: _IGNORE, Cavitation.CLAMP: _CLAMP, Cavitation.CAVITY: _CAVITY}


def cavitation_codes(models: Sequence[str] | str, count: int) -> IntArray:
    """Each point's cavitation model (one for all, or one a point) as this module's code.

    Parameters
    ----------
    models
        the cavitation model (``cavity``, ``clamp``, ``ignore``), one for all or one a point
    count
        the number of points

    Returns
    -------
    codes : IntArray
        each point's code, shape (count,)
    """
    if isinstance(models, str):
        return np.full(count, _CODES[Cavitation(models)], dtype=np.intp)
    return np.array([_CODES[Cavitation(m)] for m in models], dtype=np.intp)


@dataclass(frozen=True)
class SlideSystems:
    """The constants of many operating points (:class:`~hydrocreep.engines.exact.SlideSystem`,
    one array a field, SI), with the derived constants of the phases' closed forms."""

    a: FloatArray
    b: FloatArray
    supply_pressure: FloatArray
    load_flow: FloatArray
    rotor_inertia: FloatArray
    compressibility: FloatArray
    fluid_volume: FloatArray
    viscosity: FloatArray
    mechanical_loss: FloatArray
    viscous_loss: FloatArray
    leakage_coefficient: FloatArray
    static_friction_torque: FloatArray
    impulse_torque: FloatArray
    floor: FloatArray           # the cavitation floor -P_T, relative to the tank (SlideSystem.floor)

    @classmethod
    def of(cls, systems: Sequence[SlideSystem]) -> SlideSystems:
        """The points of scalar slide systems (all at a constant demand).

        Parameters
        ----------
        systems
            the points' SlideSystem (SI)

        Returns
        -------
        systems : SlideSystems
            one array a field, shape (points,)
        """
        return cls(**{f.name: np.array([getattr(s, f.name) for s in systems], dtype=float)
                      for f in dataclasses.fields(cls)})

    @classmethod
    def from_design(cls, transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                    count: int) -> SlideSystems:
        """``count`` points whose fields are arrays of that length or scalars, as
        :meth:`SlideSystem.from_design` builds each (no checks: the caller picks the points
        that have a start-up to simulate).

        Parameters
        ----------
        transformer
            Transformer, the machines (SI; fields arrays of ``count`` or scalars)
        fluid
            Fluid, the oil (SI)
        conditions
            OperatingConditions, the operating points (SI)
        count
            the number of points

        Returns
        -------
        systems : SlideSystems
            one array a field, shape (count,)
        """
        point = assess_points(transformer, fluid, conditions)

        def each(value: Any) -> FloatArray:
            return np.ascontiguousarray(np.broadcast_to(np.asarray(value, dtype=float), (count,)))

        t = transformer
        return cls(
            a=np.abs(each(point.displacement_A)), b=np.abs(each(point.displacement_B)),
            supply_pressure=each(back_pressure.gauge_supply(conditions)), load_flow=each(conditions.load_flow),
            rotor_inertia=each(t.rotor_inertia), compressibility=each(fluid.compressibility),
            fluid_volume=each(t.fluid_volume), viscosity=each(fluid.viscosity), mechanical_loss=each(t.mechanical_loss),
            viscous_loss=each(t.viscous_loss), leakage_coefficient=each(t.leakage_coefficient),
            static_friction_torque=each(t.static_friction_torque),
            impulse_torque=each(t.static_friction_torque) - each(point.coulomb_torque),
            floor=each(back_pressure.cavitation_floor(conditions)))

    @classmethod
    def joined(cls, parts: Sequence[SlideSystems]) -> SlideSystems:
        """The points of ``parts``, one after another.

        Parameters
        ----------
        parts
            the SlideSystems to join, in order

        Returns
        -------
        systems : SlideSystems
            the parts' points one after another
        """
        return cls(**{f.name: np.concatenate([getattr(part, f.name) for part in parts])
                      for f in dataclasses.fields(cls)})

    def __len__(self) -> int:
        return int(self.a.size)

    def take(self, rows: IntArray, **changes: FloatArray) -> SlideSystems:
        """The points ``rows``, with the fields in ``changes`` replaced (arrays of ``len(rows)``).

        Parameters
        ----------
        rows
            the points to take (an index array)
        **changes
            the fields replaced, SI, each an array of ``len(rows)``

        Returns
        -------
        systems : SlideSystems
            shape (len(rows),)
        """
        values = {f.name: getattr(self, f.name)[rows] for f in dataclasses.fields(self)}
        return SlideSystems(**{**values, **changes})

    def system(self, k: int) -> SlideSystem:
        """Point ``k`` as a scalar slide system.

        Parameters
        ----------
        k
            the point's index

        Returns
        -------
        system : SlideSystem
            point ``k`` (SI)
        """
        from hydrocreep.engines.exact import SlideSystem

        return SlideSystem(**{f.name: float(getattr(self, f.name)[k]) for f in dataclasses.fields(self)})

    def pressure_for(self, speed: FloatArray | float, acceleration: FloatArray | float) -> FloatArray:
        """Eq. 12 solved for P_B, [Pa] (:meth:`SlideSystem.pressure_for`).

        Parameters
        ----------
        speed
            omega, [rad/s]
        acceleration
            omega', [rad/s^2]

        Returns
        -------
        P_B : FloatArray
            load pressure relative to the tank (Eq. 12), [Pa], shape (points,)
        """
        return dynamics.load_pressure_from_motion(self.a, self.b, self.supply_pressure, speed, acceleration,
                                                  self.rotor_inertia, self.viscosity, self.mechanical_loss,
                                                  self.viscous_loss)

    @property
    def natural_frequency(self) -> FloatArray:
        """omega_n (Eq. 15) of each point, [rad/s], shape (points,)."""
        return dynamics.natural_frequency(self.a, self.b, self.rotor_inertia, self.compressibility, self.fluid_volume,
                                          self.mechanical_loss, self.viscous_loss, self.leakage_coefficient)

    @property
    def damping_ratio(self) -> FloatArray:
        """zeta (Eq. 16) of each point, [-], shape (points,)."""
        return dynamics.damping_ratio(self.a, self.b, self.rotor_inertia, self.compressibility, self.fluid_volume,
                                      self.viscosity, self.mechanical_loss, self.viscous_loss, self.leakage_coefficient)

    @property
    def steady_speed(self) -> FloatArray:
        """omega_0 at each point's load flow (Eq. 17), [rad/s], shape (points,)."""
        return dynamics.steady_speed(self.a, self.b, self.supply_pressure, self.load_flow, self.viscosity,
                                     self.mechanical_loss, self.viscous_loss, self.leakage_coefficient)

    @property
    def start_pressure(self) -> FloatArray:
        """Load pressure of the start state, Eq. 12 at rest with the impulse (T_s - T_c)/J (Eq. 14)."""
        return self.pressure_for(0.0, self.impulse_torque / self.rotor_inertia)

    @property
    def breaks_away(self) -> BoolArray:
        """Whether the supply overcomes the static friction (P_B0 above the cavitation floor in
        Eq. 14) with an impulse left."""
        return np.asarray((dynamics.breakaway_load_pressure(self.a, self.b, self.supply_pressure,
                                                           self.static_friction_torque) > self.floor)
                          & (self.impulse_torque > 0))

    @property
    def breakaway_limit(self) -> FloatArray:
        """The factor on the impulse at which the start pressure falls to the cavitation floor
        (:func:`hydrocreep.engines.fidelity.breakaway_limit`, the one formula of
        :func:`hydrocreep.model.dynamics.breakaway_limit`); infinite without an impulse."""
        with np.errstate(divide="ignore", invalid="ignore"):
            limit = dynamics.breakaway_limit(self.a, self.supply_pressure, self.mechanical_loss, self.impulse_torque,
                                             self.b, self.floor)
        return np.where(self.impulse_torque > 0, limit, np.inf)


@dataclass(frozen=True)
class _Constants:
    """What the phases of :func:`first_stops` need of each point, arrays (SI)."""

    wn: FloatArray
    zeta: FloatArray
    w0: FloatArray              # steady speed omega_0, Eq. 17
    c0: FloatArray              # P_B = c0 + c_w omega + c_a omega' (Eq. 12 solved)
    c_w: FloatArray
    c_a: FloatArray
    K: FloatArray               # J omega' = K - D omega while P_B is held at the floor
    D: FloatArray
    J: FloatArray
    b: FloatArray
    Q: FloatArray
    Q_held: FloatArray          # Q_B and the leakage at the floor (SlideSystem.held_demand)
    floor: FloatArray           # the cavitation floor (0 without a back pressure)
    C_s: FloatArray
    mu: FloatArray
    s: SlideSystems

    @classmethod
    def of(cls, s: SlideSystems) -> _Constants:
        at_rest = s.pressure_for(0.0, 0.0)
        driving = dynamics.driving_torque(s.a, s.b, s.supply_pressure, s.floor)
        coulomb = dynamics.coulomb_friction_torque(s.a, s.b, s.supply_pressure, s.floor, s.mechanical_loss)
        held = s.load_flow + dynamics.leakage_flow(s.b, s.floor, s.viscosity, s.leakage_coefficient)
        return cls(
            wn=s.natural_frequency,
            zeta=s.damping_ratio,
            w0=s.steady_speed, c0=at_rest, c_w=s.pressure_for(1.0, 0.0) - at_rest, c_a=s.pressure_for(0.0, 1.0) - at_rest,
            K=driving - coulomb, D=dynamics.viscous_friction_torque(s.a, s.b, 1.0, s.viscosity, s.viscous_loss),
            J=s.rotor_inertia, b=s.b, Q=s.load_flow, Q_held=held, floor=s.floor, C_s=s.leakage_coefficient,
            mu=s.viscosity, s=s)

    def acceleration(self, rows: IntArray, speed: FloatArray, pressure: FloatArray) -> FloatArray:
        """Eq. 12 while sliding [rad/s^2] (:meth:`SlideSystem.acceleration`)."""
        s = self.s
        return dynamics.sliding_rates(speed, pressure, s.a[rows], s.b[rows], s.supply_pressure[rows], s.load_flow[rows],
                                      s.rotor_inertia[rows], s.compressibility[rows], s.fluid_volume[rows],
                                      s.viscosity[rows], s.mechanical_loss[rows], s.viscous_loss[rows],
                                      s.leakage_coefficient[rows])[0]


def brentq_arrays(f: Callable[[IntArray, FloatArray], FloatArray], a: FloatArray, b: FloatArray,
                  xtol: float = BRENT_XTOL, rtol: float = BRENT_RTOL, maxiter: int = BRENT_MAXITER) -> FloatArray:
    """A root of each ``f`` in ``[a_k, b_k]`` (``f(a_k)`` and ``f(b_k)`` of opposite signs),
    ``f(rows, x)`` the functions of the elements ``rows`` at ``x``: the iteration of
    :func:`hydrocreep.engines.roots.brentq`, each element on its own (an element that has
    converged leaves the arrays), every open element advanced at once. Raises
    :class:`~hydrocreep.errors.LimitError` after ``maxiter`` steps.

    Parameters
    ----------
    f
        ``f(rows, x)``, the functions of the elements ``rows`` (an index array) at ``x``
    a, b
        each element's bracket, in the unit of x, shape (elements,)
    xtol, rtol
        the absolute (in x's unit) and relative [-] tolerances of :func:`~hydrocreep.engines.roots.brentq`
    maxiter
        the steps allowed

    Returns
    -------
    x : FloatArray
        each element's root, in the unit of ``a``, shape (elements,)
    """
    return brent_arrays(f, a, b, xtol, rtol, maxiter, _FLOAT_TAIL)[0]


@dataclass(frozen=True)
class _Signal:
    """``f(t) = offset + slope t + y(t)`` of many points, y the free response of Eq. 18 with
    ``y(0) = y0``, ``y'(0) = y1`` (:class:`hydrocreep.engines.exact.ResponseSignal`, whose
    expressions each method repeats in the same order); ``slope`` is a signed zero here."""

    offset: FloatArray
    y0: FloatArray
    y1: FloatArray
    wn: FloatArray
    zeta: FloatArray
    slope: FloatArray

    def rows(self, index: IntArray) -> _Signal:
        """The elements ``index``."""
        return _Signal(*(getattr(self, f.name)[index] for f in dataclasses.fields(self)))

    def __call__(self, t: FloatArray) -> FloatArray:
        """``ResponseSignal.__call__``: the free part by :func:`dynamics.sliding_speed`'s expression."""
        wn, z, y0, y1 = (_column(x, t) for x in (self.wn, self.zeta, self.y0, self.y1))
        E_C, E_S = dynamics.free_response_basis(t, wn, z)
        return _column(self.offset, t) + (0.0 + y0 * E_C + (y1 + z * wn * y0) * E_S)

    def at(self, rows: IntArray, t: FloatArray) -> FloatArray:
        """``ResponseSignal.at`` of the elements ``rows`` (the expression the root finder calls)."""
        wn, z, y0 = self.wn[rows], self.zeta[rows], self.y0[rows]
        E_C, E_S = dynamics.free_response_basis(t, wn, z)
        return self.offset[rows] + self.slope[rows] * t + y0 * E_C + (self.y1[rows] + z * wn * y0) * E_S

    def second_rate(self) -> FloatArray:
        """``f''`` of the free part's derivative at 0: ``y'' (0)`` by Eq. 18."""
        return -2.0 * self.zeta * self.wn * self.y1 - self.wn**2 * self.y0

    def lowest_until(self, end: FloatArray) -> FloatArray:
        """The least value of each element on ``(0, end]`` [the signal's unit]: at its first two
        interior extrema (one of them the first trough; the free response decays, so no later
        trough lies deeper) where they come before ``end``, and at ``end`` itself."""
        first, spacing = dynamics.first_free_zero(self.y1, self.second_rate(), self.wn, self.zeta)
        every = np.arange(self.offset.size)
        lowest = self.at(every, end)
        with np.errstate(invalid="ignore"):
            for time in (first, first + spacing):
                inside = np.isfinite(time) & (time < end)
                lowest = np.where(inside, np.minimum(lowest, self.at(every, np.where(inside, time, 0.0))), lowest)
        return lowest

    def settled_after(self, level: FloatArray, hypot: Callable[[FloatArray, FloatArray], Any] = np.hypot) -> FloatArray:
        """``ResponseSignal.settled_after`` of each element [s]: past it ``|y| < level``; with
        ``hypot`` :func:`_python_hypot` its value, with numpy's within an ulp of the amplitude."""
        wn, z, g0, g1 = self.wn, self.zeta, self.y0, self.y1
        amplitude, rate = np.full(wn.shape, np.nan), np.full(wn.shape, np.nan)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            near = np.abs(z * z - 1.0) < dynamics.CRITICAL_BAND
            amplitude[near] = np.abs(g0[near]) + 2.0 * np.abs(g1[near] + wn[near] * g0[near]) / (math.e * wn[near])
            rate[near] = 0.5 * wn[near]
            under = ~near & (z < 1.0)
            wd = wn[under] * np.sqrt((1.0 - z[under]) * (1.0 + z[under]))
            amplitude[under] = hypot(g0[under], (g1[under] + z[under] * wn[under] * g0[under]) / wd)
            rate[under] = z[under] * wn[under]
            over = ~near & ~under
            zo, wo = z[over], wn[over]
            root = np.sqrt(zo * zo - 1.0)
            r1, r2 = -wo / (zo + root), -wo * (zo + root)
            c1 = (g1[over] - r2 * g0[over]) / (r1 - r2)
            amplitude[over], rate[over] = np.abs(c1) + np.abs(g0[over] - c1), -r1
            settled = np.where(amplitude < level, 0.0, np.log(amplitude / level) / rate)
        return np.where((level <= 0.0) | (z <= 0.0) | (wn <= 0.0), np.inf, settled)

    def look_ahead(self, remaining: FloatArray, period: FloatArray) -> FloatArray:
        """How far ahead a downward zero crossing can lie [s] (``exact._horizon`` of a constant demand)."""
        level = np.abs(self.offset)
        settled = self.settled_after(level)
        # Python's math.hypot (the scalar engine's) and numpy's differ in the last bit of the
        # amplitude, which moves the bound by at most ~4.5e-16/(zeta omega_n), below 1e-11
        # periods for zeta >= 1e-5; where that could change the look-ahead (the bound ends
        # within 1e-9 periods of ``remaining`` or before, or zeta is smaller) it is taken again
        # with Python's
        (close,) = np.nonzero(~(settled + 2.0 * period > remaining + 1e-9 * period) | ~(self.zeta >= 1e-5))
        if close.size:
            settled[close] = self.rows(close).settled_after(level[close], _python_hypot)
        endless = np.where((self.zeta > 0) & (self.offset == 0), remaining, np.minimum(remaining, 2.0 * period))
        return np.where(np.isfinite(settled), np.minimum(remaining, settled + 2.0 * period), endless)

    def crossing_bracket(self, horizon: FloatArray) -> _Bracket:
        """Where each element's first downward zero crossing in (0, horizon] lies: between the
        closed-form extrema (f monotone there) the first interval whose left end is positive and
        right end not (``ResponseSignal.first_downward_crossing`` up to its Brent search)."""
        scale = horizon * START_GUARD
        first, spacing = dynamics.first_free_zero(self.y1, self.second_rate(), self.wn, self.zeta)
        spaced = np.isfinite(spacing)
        with np.errstate(divide="ignore", invalid="ignore"):
            count = np.where(first <= horizon, np.where(spaced, np.floor((horizon - first) / spacing) + 1.0, 1.0), 0.0)
        width = int(count.max()) if count.size else 0
        k = np.arange(width, dtype=np.float64)
        with np.errstate(invalid="ignore"):
            times = np.where(spaced[:, None], first[:, None] + spacing[:, None] * k, first[:, None])
        listed = k < count[:, None]
        valid = listed & (times <= horizon[:, None]) & (times > scale[:, None])
        filler = np.where(listed & (times <= scale[:, None]), scale[:, None], horizon[:, None])
        knots = np.concatenate([scale[:, None], np.where(valid, times, filler), horizon[:, None]], axis=1)
        return self._first_fall(knots)

    def _first_fall(self, knots: FloatArray) -> _Bracket:
        """The first interval between consecutive ``knots`` (a row an element) whose left end is
        positive and right end not; the knots are evaluated :data:`_KNOT_BLOCK` at a time, and
        an element whose interval is found takes no more (the first crossing usually lies
        within the first extrema of a horizon of many periods)."""
        n, last = knots.shape[0], knots.shape[1] - 1
        j, right_value = np.zeros(n, dtype=np.intp), np.ones(n)
        found = np.zeros(n, dtype=bool)
        previous = self(knots[:, :1])[:, 0]
        live, start = np.arange(n), 0
        while live.size and start < last:
            end = min(start + _KNOT_BLOCK, last)
            values = self.rows(live)(knots[live, start + 1:end + 1])
            left = np.concatenate([previous[live, None], values[:, :-1]], axis=1)
            falls = (left > 0.0) & (values <= 0.0)
            hit = falls.any(axis=1)
            column = np.argmax(falls, axis=1)[hit]
            done = live[hit]
            found[done], j[done], right_value[done] = True, start + column, values[hit, column]
            previous[live] = values[:, -1]
            live, start = live[~hit], end
        index = np.arange(n)
        return _Bracket(found, np.where(found, knots[index, j], np.inf), np.where(found, knots[index, j + 1], np.inf),
                        right_value)


@dataclass(frozen=True)
class _Bracket:
    """Where a signal's first downward crossing lies, per element: ``found``, in ``(left, right]``
    (inf where not found), and the signal's value at ``right`` (0: ``right`` is the crossing)."""

    found: BoolArray
    left: FloatArray
    right: FloatArray
    right_value: FloatArray


def _stacked(first: _Signal, second: _Signal) -> _Signal:
    """The elements of two signals as one."""
    return _Signal(*(np.concatenate([getattr(first, f.name), getattr(second, f.name)]) for f in dataclasses.fields(first)))


def _python_hypot(x: FloatArray, y: FloatArray) -> list[float]:
    """``math.hypot`` of each pair: Python's own, correctly rounded, as the scalar engine takes it."""
    return [math.hypot(u, v) for u, v in zip(x.tolist(), y.tolist())]


def _column(x: FloatArray, t: FloatArray) -> FloatArray:
    """``x`` shaped to broadcast against ``t`` (one row a point)."""
    return x[:, None] if t.ndim == 2 else x


def _slide_signals(c: _Constants, rows: IntArray, speed: FloatArray, pressure: FloatArray) -> tuple[_Signal, _Signal]:
    """omega(t) and P_B(t) of the slides of ``rows`` from ``(speed, pressure)`` (constant demand:
    :func:`hydrocreep.engines.exact.slide_signals` with no ramp)."""
    wn, zeta, w0, c_w, c_a = c.wn[rows], c.zeta[rows], c.w0[rows], c.c_w[rows], c.c_a[rows]
    v0 = c.acceleration(rows, speed, pressure)
    no_ramp = np.zeros(rows.size)
    omega = _Signal(w0, speed - w0, v0 - no_ramp, wn, zeta, no_ramp)
    accel_y0, accel_y1 = omega.y1, omega.second_rate()
    p = _Signal(c.c0[rows] + c_w * w0 + c_a * no_ramp, c_w * omega.y0 + c_a * accel_y0, c_w * omega.y1 + c_a * accel_y1,
                wn, zeta, c_w * no_ramp)
    return omega, p


def _falls_at_start(c: _Constants, rows: IntArray, speed: FloatArray, pressure: FloatArray, p: _Signal) -> BoolArray:
    """``exact._falls_at_start``: whether P_B, at or below 0 at a slide's start, is falling there."""
    b, Q = c.b[rows], c.Q[rows]
    delivered = speed * b / TWO_PI
    leaked = c.C_s[rows] * b * pressure / (TWO_PI * c.mu[rows])
    balance = delivered - Q - leaked
    clear = np.abs(balance) > 64 * np.finfo(float).eps * (np.abs(delivered) + np.abs(Q) + np.abs(leaked))
    y2 = p.second_rate()
    y3 = -2.0 * p.zeta * p.wn * y2 - p.wn**2 * p.y1
    curvature = 0.0 + y2 * 1.0 + (y3 + p.zeta * p.wn * y2) * 0.0   # p''(0) as ResponseSignal evaluates it
    return np.where(clear, balance < 0.0, curvature < 0.0)


@dataclass
class _Run:
    """The state of every point of :func:`first_stops` between phases."""

    t: FloatArray
    kind: IntArray
    speed: FloatArray
    pressure: FloatArray
    stop: FloatArray
    #: the least speed [rad/s] reached after the start, with a stop the trough of the slide's
    #: closed form continued past it (at or below 0); kept only when asked (``lowest_speeds_within``)
    lowest: FloatArray | None = None


def _slide(c: _Constants, run: _Run, rows: IntArray, remaining: FloatArray, codes: IntArray, exact: bool) -> None:
    """One slide of each of ``rows``: to the first stop or, with a held load, where P_B falls to 0.

    Each event is bracketed first; a root is located only where the outcome needs it: the P_B
    crossing where the load may be held first (its time starts the next phase), the stop where
    the two brackets overlap (which comes first) or, with ``exact``, wherever the rotor stops.
    Where the stop's bracket ends before P_B's begins the rotor stops first, whatever the roots."""
    speed, pressure = run.speed[rows], run.pressure[rows]
    omega, p = _slide_signals(c, rows, speed, pressure)
    p = dataclasses.replace(p, offset=p.offset - c.floor[rows])   # P_B above the cavitation floor
    period = np.where(omega.wn > 0, TWO_PI / omega.wn, remaining)
    o = omega.crossing_bracket(omega.look_ahead(remaining, period))
    held = codes[rows] != _IGNORE
    p_found, p_left, p_right, p_value = (np.zeros(rows.size, dtype=bool), np.full(rows.size, np.inf),
                                         np.full(rows.size, np.inf), np.ones(rows.size))
    (h,) = np.nonzero(held)
    if h.size:
        p_held = p.rows(h)
        bracket = p_held.crossing_bracket(p_held.look_ahead(remaining[h], period[h]))
        p_found[h], p_left[h], p_right[h], p_value[h] = bracket.found, bracket.left, bracket.right, bracket.right_value
    falls = np.zeros(rows.size, dtype=bool)
    (low,) = np.nonzero(held & (pressure <= c.floor[rows]))
    if low.size:
        falls[low] = _falls_at_start(c, rows[low], speed[low], pressure[low], p.rows(low))
    may_hold = p_found & ~falls
    stop_first = o.found & ~falls & (~may_hold | (o.right < p_left))
    hold_first = may_hold & (~o.found | (p_right < o.left))
    overlap = o.found & may_hold & ~stop_first & ~hold_first
    (need_o,) = np.nonzero((overlap | (stop_first & exact)) & (o.right_value != 0.0))
    (need_p,) = np.nonzero((overlap | hold_first) & (p_value != 0.0))
    stop, cavitate = o.right.copy(), np.where(falls, 0.0, p_right)
    if need_o.size or need_p.size:
        both = _stacked(omega.rows(need_o), p.rows(need_p))
        roots = brentq_arrays(both.at, np.concatenate([o.left[need_o], p_left[need_p]]),
                              np.concatenate([o.right[need_o], p_right[need_p]]))
        stop[need_o], cavitate[need_p] = roots[:need_o.size], roots[need_o.size:]
    if run.lowest is not None:
        _lowest_in_slide(run, rows, omega, o, np.minimum(np.minimum(stop, cavitate), remaining), stop < cavitate)
    _end_slide(run, rows, omega, stop, cavitate, codes, c.floor)


def _lowest_in_slide(run: _Run, rows: IntArray, omega: _Signal, o: _Bracket, end: FloatArray, sticks: BoolArray) -> None:
    """The least speed of each slide of ``rows`` into ``run.lowest``: where it ends in a stop the
    value of its closed form at the extremum after the zero crossing (the continued trough, at or
    below 0, which varies continuously through a creep boundary), else its least speed on
    ``(0, end]`` (above 0: a trough at or below 0 would have been a stop)."""
    assert run.lowest is not None
    with np.errstate(invalid="ignore"):
        lowest = np.where(sticks, np.minimum(o.right_value, 0.0), omega.lowest_until(np.where(sticks, 0.0, end)))
    run.lowest[rows] = np.minimum(run.lowest[rows], lowest)


def _end_slide(run: _Run, rows: IntArray, omega: _Signal, stop: FloatArray, cavitate: FloatArray, codes: IntArray,
               floor: FloatArray) -> None:
    """The slides of ``rows`` end at the first of their events: a stop, or P_B reaching the
    cavitation floor ``floor`` (every point's)."""
    sticks = stop < cavitate            # a tie goes to the held load, as min() of (time, name) does
    holds = ~sticks & np.isfinite(cavitate)
    elapsed = np.minimum(stop, cavitate)
    run.t[rows] += elapsed
    run.stop[rows[sticks]] = run.t[rows[sticks]]
    run.kind[rows[sticks]] = _STUCK
    held_rows = rows[holds]
    run.speed[held_rows] = omega.rows(np.nonzero(holds)[0])(elapsed[holds])
    run.pressure[held_rows] = floor[held_rows]
    run.kind[held_rows] = np.where(codes[held_rows] == _CAVITY, _IN_CAVITY, _IN_CLAMP)


def _clamp_speed(c: _Constants, rows: IntArray, start: FloatArray, tau: FloatArray) -> FloatArray:
    """omega(tau) while P_B is held at 0, ``J omega' = K - D omega`` (``exact._clamp_speed``)."""
    K, D, J = c.K[rows], c.D[rows], c.J[rows]
    with np.errstate(divide="ignore", invalid="ignore"):
        viscous = start + (K / D - start) * -np.expm1(-D / J * tau)
    return np.where(D == 0.0, start + K / J * tau, viscous)


def _clamp_duration(c: _Constants, rows: IntArray, start: FloatArray) -> FloatArray:
    """Time for the delivery to reach the demand while clamped, [s] (``exact._clamp_duration``)."""
    K, D, J = c.K[rows], c.D[rows], c.J[rows]
    target = TWO_PI * c.Q_held[rows] / c.b[rows]
    with np.errstate(divide="ignore", invalid="ignore"):
        final = K / D
        viscous = np.where(target >= final, np.inf, -J / D * np.log1p(-(target - start) / (final - start)))
        elapsed = np.where(D == 0.0, (target - start) * J / K, viscous)
    return np.where(start >= target, 0.0, elapsed)


def _cavity_duration(c: _Constants, rows: IntArray, start: FloatArray) -> FloatArray:
    """Time for the rotor to refill the void it opened at ``start`` [s] (``exact._cavity_duration``
    from no void): V_c is concave, so its root lies between its peak and the bound ``upper``."""
    K, D, J, Q = c.K[rows], c.D[rows], c.J[rows], c.Q_held[rows]
    per_radian = c.b[rows] / TWO_PI
    volume = np.zeros(rows.size)
    deficit = Q - per_radian * start
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        curvature = per_radian * K / (2.0 * J)
        inviscid = np.where(K <= 0, np.inf,
                            (deficit + np.sqrt(deficit * deficit + 4.0 * curvature * volume)) / (2.0 * curvature))
        final = K / D
        surplus = per_radian * final - Q
        peak = _clamp_duration(c, rows, start)
        slope, scale, rate = Q - per_radian * final, per_radian * (final - start) * (J / D), D / J
        upper = (volume + np.maximum(scale, 0.0)) / surplus

        def void(k: IntArray, tau: FloatArray) -> FloatArray:
            return volume[k] + slope[k] * tau - scale[k] * np.expm1(-rate[k] * tau)

        bounded = (D != 0.0) & (surplus > 0.0) & (upper > peak)
        elapsed = np.where(D == 0.0, inviscid, np.where(surplus <= 0.0, np.inf, upper))
        (search,) = np.nonzero(bounded)
        search = search[~(void(search, upper[search]) >= 0.0)]
    if search.size:
        elapsed[search] = brentq_arrays(lambda k, tau: void(search[k], tau), peak[search], upper[search])
    return np.where((deficit <= 0.0) & (volume <= 0.0), 0.0, elapsed)


def _hold(c: _Constants, run: _Run, rows: IntArray, cavity: bool) -> None:
    """One cavity (``cavity``) or clamp phase of each of ``rows``; a slide from P_B = 0 follows."""
    start = run.speed[rows]
    if cavity:
        elapsed = _cavity_duration(c, rows, start)
        run.speed[rows] = _clamp_speed(c, rows, start, elapsed)
    else:
        elapsed = _clamp_duration(c, rows, start)
        run.speed[rows] = np.where(elapsed > 0.0, TWO_PI * c.Q_held[rows] / c.b[rows], start)
    run.t[rows] += elapsed
    run.pressure[rows] = c.floor[rows]
    run.kind[rows] = _IN_SLIDE
    if run.lowest is not None:   # the speed is monotone in a hold: its least is at an end
        run.lowest[rows] = np.minimum(run.lowest[rows], np.where(np.isfinite(elapsed), run.speed[rows], np.inf))


def first_stops(systems: SlideSystems, speed: FloatArray, pressure: FloatArray, duration: FloatArray,
                codes: IntArray) -> FloatArray:
    """The time of each point's first stop [s] from the state ``(speed, pressure)`` at t = 0 with
    its constant demand, inf where the rotor runs through ``duration`` [s] without one (the
    response of :func:`hydrocreep.engines.exact.simulate_stick_slip` with ``until_stop``;
    ``codes``: the load's cavitation model, :func:`cavitation_codes`).

    Parameters
    ----------
    systems
        SlideSystems, the points' constants (SI)
    speed
        omega at t = 0, [rad/s], shape (points,)
    pressure
        P_B at t = 0, relative to the tank, [Pa], shape (points,)
    duration
        each point's horizon, [s], shape (points,)
    codes
        each point's cavitation model (:func:`cavitation_codes`)

    Returns
    -------
    times : FloatArray
        each point's first stop, [s]; inf without one within ``duration``, shape (points,)
    """
    return _run(systems, speed, pressure, duration, codes, exact=True).stop


def stops_within(systems: SlideSystems, speed: FloatArray, pressure: FloatArray, duration: FloatArray,
                 codes: IntArray) -> BoolArray:
    """Whether each point stops within ``duration`` (:func:`first_stops` is finite), without
    locating a stop whose time does not decide it.

    Parameters
    ----------
    systems
        SlideSystems, the points' constants (SI)
    speed
        omega at t = 0, [rad/s], shape (points,)
    pressure
        P_B at t = 0, relative to the tank, [Pa], shape (points,)
    duration
        each point's horizon, [s], shape (points,)
    codes
        each point's cavitation model (:func:`cavitation_codes`)

    Returns
    -------
    stops : BoolArray
        bool, whether each point stops within ``duration``, shape (points,)
    """
    return np.asarray(np.isfinite(_run(systems, speed, pressure, duration, codes, exact=False).stop), dtype=bool)


def lowest_speeds_within(systems: SlideSystems, speed: FloatArray, pressure: FloatArray, duration: FloatArray,
                         codes: IntArray) -> FloatArray:
    """Each point's least speed [rad/s] after the start within ``duration``, signed so that it is
    at or below 0 exactly where :func:`stops_within` finds a stop: there, the trough of the slide
    that stops, its closed form continued past the zero crossing (docs/derivations.md section 23).
    Unlike the stop itself it varies continuously with the inputs through a creep boundary, so a
    search for that boundary can interpolate it (:mod:`hydrocreep.engines.searches`).

    Parameters
    ----------
    systems
        SlideSystems, the points' constants (SI)
    speed
        omega at t = 0, [rad/s], shape (points,)
    pressure
        P_B at t = 0, relative to the tank, [Pa], shape (points,)
    duration
        each point's horizon, [s], shape (points,)
    codes
        each point's cavitation model (:func:`cavitation_codes`)

    Returns
    -------
    speeds : FloatArray
        each point's signed least speed, [rad/s], shape (points,)
    """
    run = _run(systems, speed, pressure, duration, codes, exact=False, lowest=True)
    assert run.lowest is not None
    tiny = np.finfo(float).tiny
    return np.where(np.isfinite(run.stop), np.minimum(run.lowest, 0.0), np.maximum(run.lowest, tiny))


def _run(systems: SlideSystems, speed: FloatArray, pressure: FloatArray, duration: FloatArray, codes: IntArray,
         exact: bool, lowest: bool = False) -> _Run:
    """:func:`first_stops`' run; without ``exact`` a stop's time is only bracketed where that
    decides it; with ``lowest`` each point's least speed is kept (:func:`lowest_speeds_within`)."""
    c = _Constants.of(systems)
    n = len(systems)
    run = _Run(np.zeros(n), np.full(n, _IN_SLIDE, dtype=np.intp), np.array(speed, dtype=float),
               np.array(pressure, dtype=float), np.full(n, np.inf), np.full(n, np.inf) if lowest else None)
    live = np.arange(n)
    for _ in range(MAX_PHASES):
        live = live[(run.kind[live] != _STUCK) & (run.t[live] < duration[live])]
        if live.size == 0:
            return run
        kinds = run.kind[live]
        slides, cavities, clamps = (live[kinds == kind] for kind in (_IN_SLIDE, _IN_CAVITY, _IN_CLAMP))
        if slides.size:
            _slide(c, run, slides, duration[slides] - run.t[slides], codes, exact)
        if cavities.size:
            _hold(c, run, cavities, cavity=True)
        if clamps.size:
            _hold(c, run, clamps, cavity=False)
    raise LimitError(f"a start-up needs more than {MAX_PHASES:,} phases before its first stop")


@dataclass(frozen=True)
class StartUps:
    """Runs of many points to take each one's signed least speed of (:func:`lowest_speeds_within`'s
    arguments): a round's request of a search stage (:class:`hydrocreep.engines.searches.Stage`),
    answered with the other stages' in one run (:func:`lowest_speeds_of`)."""

    systems: SlideSystems
    speed: FloatArray        # [rad/s] at the start
    pressure: FloatArray     # P_B [Pa] at the start
    duration: FloatArray     # [s]
    codes: IntArray          # each point's cavitation model (:func:`cavitation_codes`)

    @classmethod
    def from_breakaway(cls, systems: SlideSystems, duration: FloatArray, codes: IntArray) -> StartUps:
        """Each point's start-up from breakaway (Eq. 14).

        Parameters
        ----------
        systems
            SlideSystems, the points' constants (SI)
        duration
            each point's horizon, [s], shape (points,)
        codes
            each point's cavitation model (:func:`cavitation_codes`)

        Returns
        -------
        runs : StartUps
            each point from rest at its breakaway pressure (Eq. 14)
        """
        return cls(systems, np.zeros(len(systems)), systems.start_pressure, duration, codes)


def lowest_speeds_of(requests: Sequence[StartUps]) -> list[FloatArray]:
    """:func:`lowest_speeds_within` of every request, all in one run (each point's result is the
    one it has alone, so the requests may come from any searches).

    Parameters
    ----------
    requests
        the StartUps of a round, one a search stage

    Returns
    -------
    speeds : list[FloatArray]
        list, one array a request: each point's signed least speed, [rad/s]
    """
    sizes = [len(request.systems) for request in requests]
    found = lowest_speeds_within(SlideSystems.joined([r.systems for r in requests]),
                                 *(np.concatenate([getattr(r, name) for r in requests])
                                   for name in ("speed", "pressure", "duration", "codes")))
    return np.split(found, np.cumsum(sizes)[:-1])


def start_up_stops(systems: SlideSystems, duration: FloatArray, codes: IntArray) -> BoolArray:
    """Whether each point's start-up from breakaway (Eq. 14) stops within ``duration`` [s].

    Parameters
    ----------
    systems
        SlideSystems, the points' constants (SI)
    duration
        each point's horizon, [s], shape (points,)
    codes
        each point's cavitation model (:func:`cavitation_codes`)

    Returns
    -------
    stops : BoolArray
        bool, whether each start-up stops within ``duration``, shape (points,)
    """
    return stops_within(systems, np.zeros(len(systems)), systems.start_pressure, duration, codes)


def start_up_lowest_speeds(systems: SlideSystems, duration: FloatArray, codes: IntArray) -> FloatArray:
    """:func:`lowest_speeds_within` of each point's start-up from breakaway (Eq. 14) [rad/s]:
    at or below 0 exactly where :func:`start_up_stops` finds a stop.

    Parameters
    ----------
    systems
        SlideSystems, the points' constants (SI)
    duration
        each point's horizon, [s], shape (points,)
    codes
        each point's cavitation model (:func:`cavitation_codes`)

    Returns
    -------
    speeds : FloatArray
        each start-up's signed least speed, [rad/s], shape (points,)
    """
    return lowest_speeds_of([StartUps.from_breakaway(systems, duration, codes)])[0]

"""Running smoothness: the speed ripple of the discrete pistons at a steady point
(docs/derivations.md, "The periodic steady state of the pistons").

At a constant load flow the averaged model settles at the steady state of Eq. 17; with the
discrete pistons the displacements D_A(phi), D_B(phi) of port A and B vary with the rotor
angle, so the rotor settles on a periodic orbit instead. With the rotor angle phi as the
independent variable (the rotor turns one way while it slides) the forcing is periodic in phi
with the pattern's period (one piston pitch 2 pi/N, or half of it for a symmetric layout:
:func:`pattern_period` finds which from the displacements), and the orbit is a fixed point of
the period map of the state ``(omega, P_B)``. It is found by shooting: Newton's method
(``scipy.optimize.root``) on ``map(x) - x``, from the averaged steady state.

The speed ripple is ``(max - min)/mean`` of the speed over one revolution of that orbit, the
mean the time average ``2 pi / t_rev``; the extrema are where Eq. 12's torque vanishes (located
as events of the integration) or at a piston-port transition (where the torque jumps), never
the largest of a set of samples.

The model is the numerical engine's slide mode (:class:`hydrocreep.engines.numerical.NumericalModel`),
Coulomb friction and a flow load: Eq. 12 for the rotor with Eq. 4 and 5 for the friction, Eq. 10
for port B, the displacements summed over the pistons facing each port
(:class:`hydrocreep.engines.numerical.PistonPorts`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from hydrocreep.engines.dop853 import Event, solve
from hydrocreep.engines.exact import SlideSystem
from hydrocreep.engines.numerical import NumericalModel, PistonLayout, piston_displacements
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

__all__ = ["SmoothFlow", "SmoothRunning", "SteadyRipple", "lowest_smooth_flow", "pattern_period", "point_ripples",
           "smooth_running", "steady_ripple"]

TWO_PI = 2.0 * math.pi

#: Relative error per step of the integration over the angle (DOP853).
RTOL = 1e-10
#: The rotor counts as stopping where its speed falls below this share of the averaged steady
#: speed: the orbit (if any) is stick-slip there, with a ripple of 100 % or more.
STOP_FRACTION = 1e-3
#: Relative residual of the period map at which the shooting has converged, and the most
#: evaluations of the map it may take.
PERIODIC_TOLERANCE = 1e-9
MAX_MAP_EVALUATIONS = 60


@dataclass(frozen=True)
class SteadyRipple:
    """The periodic steady state of the pistons at one point, SI.

    ``speed_ripple`` is ``(highest - lowest)/mean_speed`` [-]; all speeds [rad/s], ``period``
    [rad] of rotor angle, ``start`` the orbit's ``(omega [rad/s], P_B [Pa])`` at angle 0.
    Where there is no orbit the numbers are NaN and ``reason`` says why ("" where there is one).
    ``periodicity`` is the largest relative change of the state over one period on the orbit.
    """

    speed_ripple: float
    mean_speed: float
    lowest_speed: float
    highest_speed: float
    period: float
    start: tuple[float, float]
    periodicity: float
    map_evaluations: int
    reason: str = ""

    @property
    def exists(self) -> bool:
        """Whether there is a smooth periodic orbit (no reason against one)."""
        return not self.reason


def _none(reason: str, period: float, evaluations: int) -> SteadyRipple:
    nan = math.nan
    return SteadyRipple(nan, nan, nan, nan, period, (nan, nan), nan, evaluations, reason)


def pattern_period(layout: PistonLayout) -> float:
    """The period [rad] of the displacement pattern of both ports: half a piston pitch where
    the displacements repeat after it (a layout symmetric about the pitch's middle), else the
    pitch; checked on the displacements themselves (:func:`piston_displacements`), at 97
    angles a pitch, to 1e-9 of the largest displacement. Never more than a pitch: the
    pistons are alike, so one pitch on the same set faces each port again.

    Parameters
    ----------
    layout
        PistonLayout, the pistons' geometry (SI)

    Returns
    -------
    period : float
        the displacement pattern's period, [rad]
    """
    pitch = TWO_PI / layout.pistons
    angles = (np.arange(97) + 0.318) * pitch / 97
    D_A, D_B = piston_displacements(layout, angles)
    scale = max(float(np.max(np.abs(D_A))), float(np.max(np.abs(D_B))), 1e-300)
    for period in (pitch / 2, pitch):
        A, B = piston_displacements(layout, angles + period)
        if max(float(np.max(np.abs(A - D_A))), float(np.max(np.abs(B - D_B)))) <= 1e-9 * scale:
            return period
    raise AssertionError("the piston pattern does not repeat after a pitch")


class _Orbit:
    """The slide mode over the rotor angle: state ``(omega, P_B, t)``, rates per radian.

    The rates are the numerical engine's own (:meth:`hydrocreep.engines.numerical.NumericalModel.slide_rates`:
    Eq. 12 with the friction of Eq. 4 and 5, Eq. 10 with the constant demand Q_B), each divided
    by omega = dphi/dt.
    """

    def __init__(self, system: SlideSystem, layout: PistonLayout) -> None:
        self.system = system
        self.model = NumericalModel(system, layout)
        assert self.model.pistons is not None
        self.ports = self.model.pistons
        self.floor = STOP_FRACTION * system.steady_speed

    @property
    def segment(self) -> tuple[float, float, float, float, float] | None:
        return self.model.segment

    @segment.setter
    def segment(self, value: tuple[float, float, float, float, float] | None) -> None:
        self.model.segment = value

    def acceleration(self, phi: float, omega: float, P_B: float) -> float:
        """domega/dt [rad/s^2] of Eq. 12 at ``phi``: zero at the speed's extrema."""
        return self.model.slide_rates(phi, omega, P_B, 0.0)[1]

    def rates(self, phi: float, y: Sequence[float]) -> list[float]:
        """``d(omega, P_B, t)/dphi`` [1/s, Pa/rad, s/rad]."""
        omega = y[0]
        _, acceleration, pressure_rate = self.model.slide_rates(phi, omega, y[1], 0.0)
        return [acceleration / omega, pressure_rate / omega, 1.0 / omega]

    def variational_rates(self, phi: float, y: Sequence[float]) -> list[float]:
        """:meth:`rates` and those of the sensitivity ``S = d(omega, P_B)/d(omega_0, P_B0)`` of the
        state to its start, ``dS/dphi = F S`` with ``F`` the Jacobian of the rates per radian
        (``a/omega`` and ``p/omega``, ``a`` and ``p`` the rates per second of Eq. 12 and 10,
        differentiated by :meth:`~hydrocreep.engines.numerical.NumericalModel.slide_partials`);
        ``y = (omega, P_B, t, S_11, S_21, S_12, S_22)``, S by columns."""
        omega, P_B = y[0], y[1]
        _, a, p = self.model.slide_rates(phi, omega, P_B, 0.0)
        a_omega, a_P, p_omega, p_P = self.model.slide_partials(phi)
        inverse = 1.0 / omega
        f_omega, f_P = (a_omega - a * inverse) * inverse, a_P * inverse
        g_omega, g_P = (p_omega - p * inverse) * inverse, p_P * inverse
        s11, s21, s12, s22 = y[3], y[4], y[5], y[6]
        return [a * inverse, p * inverse, inverse, f_omega * s11 + f_P * s21, g_omega * s11 + g_P * s21,
                f_omega * s12 + f_P * s22, g_omega * s12 + g_P * s22]

    def boundaries(self, start: float, end: float) -> list[float]:
        """The piston-port transitions in ``(start, end)`` and ``end`` [rad]: the integration
        restarts at each, so that no step straddles a jump of the displacements."""
        pitch = self.ports.pitch
        cuts = [k * pitch + s for k in range(math.floor(start / pitch), math.ceil(end / pitch) + 1)
                for s in self.ports.starts]
        margin = 1e-9 * pitch
        return [*sorted(c for c in cuts if start + margin < c < end - margin), end]

    def sweep(self, start: float, end: float, y0: Sequence[float], extrema: bool,
              cavitation: bool = True) -> tuple[list[float], list[float]]:
        """Integrate from ``start`` to ``end`` [rad]; the end state and, with ``extrema``, the
        speed at every candidate extremum (each transition and each zero of the torque). A start
        of seven states carries the sensitivity along (:meth:`variational_rates`), left out of
        the step's error control (it serves Newton's steps, which the residual itself checks).
        Raises :class:`_NoOrbit` where the rotor stops, P_B reaches 0 (unless ``cavitation`` is
        false: Eq. 10 and 12 are affine in P_B, so a trial start of the shooting may take it
        below 0 on its way to an orbit that does not) or the integration fails."""
        y = [float(v) for v in y0]
        if not y[0] > self.floor:
            raise _NoOrbit(_STOPS)
        if cavitation and not y[1] > 0.0:
            raise _NoOrbit(_CAVITATES)
        variational = len(y) == 7
        rates = self.variational_rates if variational else self.rates
        atol = [1e-9 * self.system.steady_speed, 1e-3, 1e-12] + [math.inf] * (4 if variational else 0)
        speeds = [y[0]]
        phi = start
        for edge in self.boundaries(start, end):
            self.segment = self.ports.segment(0.5 * (phi + edge))
            # the acceleration's next zero in this segment: falling while it accelerates; after a zero
            # is found, the other way (at the zero itself its sign is rounding)
            direction = -1 if self.acceleration(phi, y[0], y[1]) > 0 else 1
            while phi < edge:
                events: list[Event] = [(lambda _, v: v[0] - self.floor, -1),
                                       (lambda _, v: v[1], -1) if cavitation else (_never, -1)]
                if extrema:
                    events.append((lambda p, v: self.acceleration(p, v[0], v[1]), direction))
                solution = solve(rates, phi, y, edge, rtol=RTOL, atol=atol, events=events)
                if solution.status == -1:
                    raise _NoOrbit(f"the integration over the rotor angle failed: {solution.message}")
                if solution.event == 0:
                    raise _NoOrbit(_STOPS)
                if solution.event == 1:
                    raise _NoOrbit(_CAVITATES)
                phi, y = solution.t_final, solution.y_final
                speeds.append(y[0])
                if solution.event is None:
                    phi = edge
                direction = -direction
        self.segment = None
        return y, speeds


class _NoOrbit(Exception):
    """The slide over the angle cannot continue: no smooth periodic orbit there."""


def _never(_: float, __: Sequence[float]) -> float:
    """An event that never happens (in place of the cavitation's where it is not checked)."""
    return 1.0


_STOPS = (f"the rotor stops within the revolution (its speed falls below {STOP_FRACTION:.1%} of the averaged steady "
          "speed): it runs in stick-slip there, with no smooth orbit")
_CAVITATES = "the load pressure P_B would fall to 0 (cavitation) within the revolution"


#: The residual (in units of the guess) below which one more Newton step is taken to converge:
#: the next sweep carries no sensitivity (the step after it, if any, reuses the Jacobian) and
#: finds the speed's extrema, so that it is the orbit's own sweep. The shipped designs converge
#: quadratically, from 1e-5 to 1e-10 or below.
NEAR_RESIDUAL = 3e-5
#: The most halvings of one Newton step whose sweep cannot go round (the rotor stops, P_B
#: cavitates): after them, a step of 1/64 of Newton's from a state that went round still
#: cannot, and the shooting ends with that reason.
MAX_HALVINGS = 6


@dataclass(frozen=True)
class _Shot:
    """The shooting's outcome: the orbit's start ``(omega [rad/s], P_B [Pa])`` at angle 0, the
    state ``(omega, P_B, t)`` one period on, the speeds at the candidate extrema [rad/s], the
    count of sweeps, and a reason where there is no orbit ("" where there is)."""

    start: tuple[float, float]
    end: Sequence[float]
    speeds: Sequence[float]
    evaluations: int
    reason: str = ""


def _shoot(orbit: _Orbit, period: float, guess: tuple[float, float]) -> _Shot:
    """The orbit by Newton's method on the period map ``x -> map(x) - x``, its Jacobian
    ``S - I`` from the sensitivity integrated along the sweep (:meth:`_Orbit.variational_rates`),
    a step halved where its sweep cannot go round; converged where the residual, in units of
    the guess, is within :data:`PERIODIC_TOLERANCE`. Below :data:`NEAR_RESIDUAL` the sweeps
    carry no sensitivity and find the extrema: the one that converges is the orbit's.

    Written out rather than ``scipy.optimize.root``: its methods take the Jacobian as a
    function of the point, apart from the residual, so each step would integrate the period
    twice (measured on the shipped designs: Powell's hybrid method with differences took 8-16
    sweeps an orbit, this takes 2-4 from a nearby orbit). A trial start whose sweep takes P_B
    below 0 is stepped from all the same (:func:`_swept`); where the shooting then finds no
    orbit, the reason is that cavitation."""
    scale = (abs(guess[0]), max(abs(guess[1]), 1.0))
    x, step, jacobian, near, evaluation, halvings = guess, (0.0, 0.0), (1.0, 0.0, 0.0, 1.0), False, 0, 0
    cavitated = False

    def failed(reason: str) -> _Shot:
        return _Shot(x, (), (), evaluation, _CAVITATES if cavitated else reason)

    while evaluation < MAX_MAP_EVALUATIONS:
        evaluation += 1
        try:
            end, speeds, dipped = _swept(orbit, period, [x[0], x[1], 0.0, *(() if near else (1.0, 0.0, 0.0, 1.0))], near)
        except _NoOrbit as why:
            halvings += 1
            if step == (0.0, 0.0) or halvings > MAX_HALVINGS:   # no start near the last that goes round
                return failed(str(why))
            step = (0.5 * step[0], 0.5 * step[1])
            x = (x[0] + step[0], x[1] + step[1])   # halfway back to where the step started
            continue
        halvings, cavitated, evaluation = 0, cavitated or dipped, evaluation + dipped   # a retried sweep counts twice
        residual = (end[0] - x[0], end[1] - x[1])
        size = max(abs(residual[0]) / scale[0], abs(residual[1]) / scale[1])
        if size <= PERIODIC_TOLERANCE:
            if dipped:   # the orbit itself takes P_B to 0
                return failed(_CAVITATES)
            if not near:   # converged on a sweep without the extrema
                evaluation += 1
                try:
                    end, speeds = orbit.sweep(0.0, period, [*x, 0.0], extrema=True)
                except _NoOrbit as why:
                    return failed(str(why))
            return _Shot(x, end, speeds, evaluation)
        if not near:
            jacobian = (end[3] - 1.0, end[4], end[5], end[6] - 1.0)
        near = size <= NEAR_RESIDUAL
        step = _solved(jacobian, residual)
        if not all(map(math.isfinite, step)):
            return failed("the period map's Jacobian is singular: the shooting cannot step")
        x = (x[0] - step[0], x[1] - step[1])
    return failed(f"the shooting did not converge within {MAX_MAP_EVALUATIONS} evaluations of the period map")


def _swept(orbit: _Orbit, period: float, y0: Sequence[float], extrema: bool) -> tuple[list[float], list[float], bool]:
    """:meth:`_Orbit.sweep` over one period from ``y0``, and whether P_B fell to 0 on the way: a
    sweep that cavitates is run again without that check, so that Newton's method can step from
    a trial start whose transient dips below 0 (a start far from a stiff oil's orbit: the pressure
    swings of its fast mode reach far beyond the orbit's) to an orbit that stays above it.
    Raises :class:`_NoOrbit` where the rotor stops or the integration fails."""
    try:
        return *orbit.sweep(0.0, period, y0, extrema), False
    except _NoOrbit as why:
        if str(why) != _CAVITATES:
            raise
    return *orbit.sweep(0.0, period, y0, extrema, cavitation=False), True


def _solved(jacobian: tuple[float, float, float, float], residual: tuple[float, float]) -> tuple[float, float]:
    """``d`` with ``jacobian d = residual``, the Jacobian ``(j_11, j_21, j_12, j_22)`` by columns
    (Cramer's rule; NaN or infinite where it is singular)."""
    j11, j21, j12, j22 = jacobian
    determinant = j11 * j22 - j12 * j21
    if not determinant:
        return (math.nan, math.nan)
    return ((j22 * residual[0] - j12 * residual[1]) / determinant, (j11 * residual[1] - j21 * residual[0]) / determinant)


def steady_ripple(system: SlideSystem, layout: PistonLayout, guess: tuple[float, float] | None = None) -> SteadyRipple:
    """The pistons' periodic steady state at ``system``'s constant load flow (Coulomb friction,
    a flow load) and its speed ripple over one revolution; no numbers, with the reason, where
    there is no smooth orbit (see :class:`SteadyRipple`). The shooting starts from ``guess``
    (``(omega [rad/s], P_B [Pa])`` at angle 0, such as a nearby point's orbit), else from the
    averaged steady state (Eq. 17, and Eq. 12 at omega' = 0).

    Parameters
    ----------
    system
        SlideSystem, the point's constants (SI)
    layout
        PistonLayout, the pistons' geometry (SI)
    guess
        ``(omega [rad/s], P_B [Pa])`` at angle 0 to start from; None for the averaged steady state

    Returns
    -------
    ripple : SteadyRipple
        the periodic steady state and its speed ripple, SI
    """
    period = pattern_period(layout)
    omega_0 = system.steady_speed
    if not omega_0 > 0:
        return _none("the point has no steady running (its averaged steady speed, Eq. 17, is not positive)", period, 0)
    shot = _shoot(_Orbit(system, layout), period, guess or (omega_0, float(system.pressure_for(omega_0, 0.0))))
    if shot.reason:
        return _none(shot.reason, period, shot.evaluations)
    start, end = shot.start, shot.end
    # the orbit repeats every period, a whole number of which make the revolution: its
    # extremes and its time average over the revolution are those over one period
    periodicity = max(abs(end[0] - start[0]) / abs(start[0]), abs(end[1] - start[1]) / max(abs(start[1]), 1.0))
    mean = period / end[2]
    high, low = max(shot.speeds), min(shot.speeds)
    return SteadyRipple((high - low) / mean, mean, low, high, period, start, periodicity, shot.evaluations)


#: The flows of the scan for the lowest smooth flow: the top flow halved this many times.
SCAN_HALVINGS = 8
#: Relative width (of the top flow) to which the crossing of the limit is located, and the
#: most bisections that look for a flow with an orbit in a bracket whose low end has none.
FLOW_XTOL = 1e-6
MAX_BISECTIONS = 30


@dataclass(frozen=True)
class SmoothFlow:
    """The lowest steady load flow [m^3/s] from which up to ``top`` [m^3/s] the speed ripple
    stays within ``limit`` [-] at one set of conditions; NaN with a ``reason`` where it is not
    located. ``monotone`` says whether the scanned ripple fell with the flow throughout;
    ``ripple`` is the orbit at the flow found."""

    flow: float
    limit: float
    top: float
    monotone: bool
    ripple: SteadyRipple | None
    reason: str = ""


def lowest_smooth_flow(ripple_at: Callable[[float], SteadyRipple], limit: float, top: float) -> SmoothFlow:
    """Scan down from ``top`` by halving to the first flow whose ripple exceeds ``limit`` (or has
    no smooth orbit), then locate the crossing in that bracket by Brent's method on
    ``ln(ripple/limit)`` over ``ln Q``, to ``FLOW_XTOL * top`` in Q; a bracket whose low end has
    no orbit is first narrowed by bisection to a flow with an orbit above the limit. The ripple
    falls about as the inverse square of the flow (on the shipped designs, 0.035 at 40 L/min
    and 0.144 at 20), so in logarithms the function is nearly straight and the interpolation
    lands in two or three steps, where on ``ripple - limit`` it took five to seven.

    Parameters
    ----------
    ripple_at
        the steady ripple at a load flow [m^3/s]
    limit
        the largest ripple accepted, in the ripple's unit
    top
        the flow the scan starts at, [m^3/s]

    Returns
    -------
    flow : SmoothFlow
        the lowest smooth flow [m^3/s] and how it was found
    """
    from hydrocreep.engines.roots import brentq
    from hydrocreep.errors import LimitError

    evaluated: dict[float, SteadyRipple] = {}

    def ripple_of(flow: float) -> SteadyRipple:   # Brent's method ends on a flow it evaluated
        if flow not in evaluated:
            evaluated[flow] = ripple_at(flow)
        return evaluated[flow]

    within: list[float] = []   # the scanned ripples, falling flows
    high, low = top, math.nan
    for k in range(SCAN_HALVINGS + 1):
        flow = top / 2.0**k
        found = ripple_of(flow)
        if not found.exists or found.speed_ripple > limit:
            if k == 0:
                why = found.reason or f"the speed ripple is {found.speed_ripple:.3g} at the top flow"
                return SmoothFlow(math.nan, limit, top, True, found, f"not within the limit up to the top flow: {why}")
            low, low_found = flow, found
            break
        within.append(found.speed_ripple)
        high = flow
    else:
        return SmoothFlow(math.nan, limit, top, _falling(within), None,
                          f"within the limit at every flow scanned, down to 1/{2**SCAN_HALVINGS} of the top flow")
    for _ in range(MAX_BISECTIONS):
        if low_found.exists:
            break
        middle = math.sqrt(low * high)
        probe = ripple_of(middle)
        if probe.exists and probe.speed_ripple <= limit:
            high = middle
        else:
            low, low_found = middle, probe
    else:
        return SmoothFlow(math.nan, limit, top, _falling(within), None,
                          f"the ripple stays within the limit down to where the smooth orbit ends: {low_found.reason}")

    ends = {math.log(low): low, math.log(high): high}   # the flows evaluated, as they were

    def excess(log_flow: float) -> float:
        found = ripple_of(ends.get(log_flow, math.exp(log_flow)))
        if not found.exists:
            raise _NoOrbit(found.reason)
        return math.log(max(found.speed_ripple, 1e-300) / limit)

    try:   # in ln Q, a width of FLOW_XTOL * top / high is at most FLOW_XTOL * top in Q
        log_flow = brentq(excess, math.log(low), math.log(high), xtol=FLOW_XTOL * top / high)
    except (_NoOrbit, LimitError) as why:
        return SmoothFlow(math.nan, limit, top, _falling(within), None, f"within the bracket of the limit: {why}")
    flow = ends.get(log_flow, math.exp(log_flow))
    return SmoothFlow(flow, limit, top, _falling(within), ripple_of(flow))


def _falling(ripples: Sequence[float]) -> bool:
    """Whether the ripples of falling flows rise throughout (the ripple falls with the flow)."""
    return all(b >= a for a, b in itertools.pairwise(ripples))


@dataclass(frozen=True)
class SmoothRunning:
    """The plate's running-smoothness rating: the worst (largest) lowest smooth flow [m^3/s]
    over the conditions rated, and where: swash angle [rad], supply pressure [Pa], viscosity
    [Pa*s]; ``ripple`` the orbit there. NaN with a ``reason`` where it is not rated (the reason
    names the conditions). ``conditions`` is how many sets of conditions were rated."""

    flow: float
    limit: float
    top: float
    swash_angle: float
    supply_pressure: float
    viscosity: float
    monotone: bool
    ripple: SteadyRipple | None
    conditions: int
    reason: str = ""


#: The grid of the rated range the smoothness rating is sought on (swash angles, supply
#: pressures), and the width in swash angle [rad] to which the worst grid cell is refined.
RATING_GRID = (5, 3)
SWASH_XTOL = 1e-3


class _Unrated(Exception):
    """A set of conditions of the rated range where the lowest smooth flow is not located."""

    def __init__(self, rated: SmoothRunning) -> None:
        super().__init__(rated.reason)
        self.rated = rated


def smooth_running(transformer: Transformer, compressibility: float, viscosities: Sequence[float],
                   swash_angles: tuple[float, float], supply_pressures: tuple[float, float], limit: float,
                   top: float, progress: Callable[[int, int], None] | None = None) -> SmoothRunning:
    """The worst (largest) :func:`lowest_smooth_flow` over the rated range [rad, Pa], at each of
    the given oil viscosities [Pa*s]: on a grid of :data:`RATING_GRID`, then refined in swash
    angle around the worst grid point (Brent's bounded method, :func:`hydrocreep.engines.extrema.bounded_scalar_maximum`,
    to :data:`SWASH_XTOL`) at its
    pressure and oil; not rated where the flow is not located at any of the conditions tried.
    ``progress(done, total)`` is told of each condition rated: the grid's, then the refinement's,
    which counts as one more until it ends (its length is the search's); the last call has
    ``done == total``.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI)
    compressibility
        beta, [1/Pa]
    viscosities
        the oil viscosities mu, [Pa*s]
    swash_angles
        the rated range of delta, [rad]
    supply_pressures
        the rated range of P_A, [Pa]
    limit
        the largest ripple accepted, in the ripple's unit
    top
        the flow each scan starts at, [m^3/s]
    progress
        told ``(done, total)`` conditions rated; None for no one

    Returns
    -------
    running : SmoothRunning
        the worst lowest smooth flow [m^3/s] and where it is
    """
    from hydrocreep.engines.extrema import bounded_scalar_maximum

    count = [0]
    deltas = sorted({float(x) for x in np.linspace(*swash_angles, RATING_GRID[0])})  # one where the range is one value
    pressures = sorted({float(x) for x in np.linspace(*supply_pressures, RATING_GRID[1])})
    told = _Told(progress, len(dict.fromkeys(viscosities)) * len(deltas) * len(pressures) + (len(deltas) > 1))

    def rated_at(viscosity: float, delta: float, P_A: float) -> SmoothRunning:
        count[0] += 1
        found = lowest_smooth_flow(_ripple_at(transformer, viscosity, compressibility, delta, P_A), limit, top)
        told.done(count[0])
        rated = SmoothRunning(found.flow, limit, top, delta, P_A, viscosity, found.monotone, found.ripple, 0, found.reason)
        if found.reason:
            raise _Unrated(rated)
        return rated

    try:
        grid = [rated_at(mu, delta, P_A) for mu in dict.fromkeys(viscosities) for delta in deltas
                for P_A in pressures]
        worst = max(grid, key=lambda rated: rated.flow)
        k = deltas.index(worst.swash_angle)
        if len(deltas) > 1:
            low, high = deltas[max(k - 1, 0)], deltas[min(k + 1, len(deltas) - 1)]
            refined: list[SmoothRunning] = []

            def flow(delta: float) -> float:
                refined.append(rated_at(worst.viscosity, delta, worst.supply_pressure))
                return refined[-1].flow

            bounded_scalar_maximum(flow, low, high, SWASH_XTOL)
            worst = max([worst, *refined], key=lambda rated: rated.flow)
    except _Unrated as unrated:
        told.finished()
        return _with_count(unrated.rated, count[0])
    told.finished()
    return _with_count(worst, count[0])


class _Told:
    """A ``progress(done, total)`` callback (or None) told of conditions rated: the total is the
    one foreseen, or done where the refinement runs past it; it never falls, and done reaches it
    at the end."""

    def __init__(self, progress: Callable[[int, int], None] | None, total: int) -> None:
        self.progress, self.total = progress, total

    def done(self, done: int) -> None:
        self.total = max(self.total, done)
        if self.progress is not None:
            self.progress(done, self.total)

    def finished(self) -> None:
        if self.progress is not None:
            self.progress(self.total, self.total)


def _ripple_at(transformer: Transformer, viscosity: float, compressibility: float, swash_angle: float,
               supply_pressure: float) -> Callable[[float], SteadyRipple]:
    """The ripple at a load flow [m^3/s] under fixed conditions (SI), each shooting started from
    the orbit found last (:func:`_nearby`)."""
    from hydrocreep.engines.numerical import piston_layout

    fluid = Fluid(viscosity, compressibility)
    layout = piston_layout(transformer, swash_angle)
    last: list[tuple[SlideSystem, SteadyRipple]] = []

    def at(flow: float) -> SteadyRipple:
        conditions = OperatingConditions(swash_angle, supply_pressure, flow)
        system = SlideSystem.from_design(transformer, fluid, conditions)
        found = steady_ripple(system, layout, _nearby(system, last))
        last.append((system, found))
        return found

    return at


def _nearby(system: SlideSystem, last: list[tuple[SlideSystem, SteadyRipple]]) -> tuple[float, float] | None:
    """A start for the shooting from the last orbit found at other flows of the same conditions:
    its state at angle 0 moved by the change of the averaged steady state (Eq. 17)."""
    if not last or not last[-1][1].exists:
        return None
    before, orbit = last[-1]
    omega, P_B = orbit.start
    shift = system.steady_speed - before.steady_speed
    return omega + shift, P_B + float(system.pressure_for(system.steady_speed, 0.0) - before.pressure_for(before.steady_speed, 0.0))


def _with_count(rated: SmoothRunning, count: int) -> SmoothRunning:
    import dataclasses

    return dataclasses.replace(rated, conditions=count)


def point_ripples(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                  flow_load: Sequence[bool]) -> list[SteadyRipple | None]:
    """:func:`steady_ripple` of each point (fields arrays of one length, as ``judge`` stacks
    them; None where ``flow_load`` is false: a throttle's demand is no constant flow).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields arrays of the points)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    flow_load
        whether each point's load is a flow demand

    Returns
    -------
    ripples : list[SteadyRipple | None]
        list of SteadyRipple, or None, one a point
    """
    from hydrocreep.engines.numerical import piston_layout
    from hydrocreep.model.design import point_of

    found: list[SteadyRipple | None] = []
    for index, constant in enumerate(flow_load):
        if not constant:
            found.append(None)
            continue
        point, design = point_of(conditions, index), point_of(transformer, index)
        system = SlideSystem.from_design(design, point_of(fluid, index), point)
        found.append(steady_ripple(system, piston_layout(design, float(np.asarray(point.swash_angle)))))
    return found

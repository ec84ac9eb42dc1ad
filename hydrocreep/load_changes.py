"""A running rotor meets a load change: the step-down floor of the linear model (Eq. 10 + 12).

From the steady state at a load flow ``Q1`` (speed ``omega_1``, Eq. 17; load pressure ``P_B1``,
Eq. 12) the demand steps to ``Q2 < Q1``. Eq. 12 does not contain ``Q_B``, so the rotor's
acceleration is still 0 just after the step, and the speed is the free response of Eq. 18
about the new steady speed ``omega_2``: ``x(0) = omega_1 - omega_2``, ``x'(0) = 0``. Its lowest
value is its first trough (docs/derivations.md, section 13)::

    omega_min = omega_2 - (omega_1 - omega_2) M,   M = exp(-pi zeta / sqrt(1 - zeta^2))

(``M = 0`` for ``zeta >= 1``: no undershoot). The rotor stops iff ``omega_min <= 0``, so the
lowest flow it can step to and keep running is where ``omega_2 = omega_1 M / (1 + M)``, the
step-down floor speed; ``omega_0`` is affine in ``Q_B`` (Eq. 17), which gives the floor flow.

The closed form is the linear model's. The cavitation models of the load (``cavity``, ``clamp``)
act only where ``P_B`` would fall below 0, so the closed form holds for them exactly where the
linear response from the step never takes ``P_B`` below 0; elsewhere the floor is not reported
(NaN, reason ``cavitates``). All quantities SI; every function works on arrays of points.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep import dynamics
from hydrocreep.assessment import CreepAssessment
from hydrocreep.design import Fluid, OperatingConditions, Transformer
from hydrocreep.simulation_options import Cavitation, Fidelity

__all__ = [
    "ENGINE_TOLERANCE",
    "FLOOR_REASONS",
    "MAX_HORIZON_PERIODS",
    "RAMP_REASONS",
    "PointFloors",
    "RampDownTime",
    "StepDownFloor",
    "StepDownGate",
    "StepResponse",
    "engine_floors",
    "engine_step_down_floor",
    "engine_stops_after_step",
    "parse_load_step",
    "point_floors",
    "ramp_down_time",
    "ramp_lowest_speed",
    "shortest_safe_ramp",
    "step_down_floor",
    "step_down_gate",
    "step_response",
    "undershoot_factor",
]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * np.pi

#: Why a point has no step-down floor (its value is NaN): ``unstable`` (zeta <= 0, no steady
#: running), ``throttle`` (the closed form is for a constant-flow load), ``not-running`` (no positive steady speed or load pressure at the point itself),
#: ``cavitates`` (the linear response from the step to the floor takes P_B below 0, where the
#: load's cavitation model, not the closed form, decides). ``""``: the floor is valid.
FLOOR_REASONS = ("", "unstable", "throttle", "not-running", "cavitates")


def undershoot_factor(zeta: ArrayLike) -> FloatArray:
    """``M = exp(-pi zeta / sqrt(1 - zeta^2))`` [-], the first trough of a step response over
    its step (0 for zeta >= 1, NaN for zeta <= 0)."""
    z = np.asarray(zeta, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = np.exp(-np.pi * z / np.sqrt((1.0 - z) * (1.0 + z)))
    return np.where(z >= 1.0, 0.0, np.where(z > 0.0, factor, np.nan))


@dataclass(frozen=True)
class _Point:
    """The constants of the points that a step response needs (arrays, SI)."""

    a: FloatArray
    b: FloatArray
    supply_pressure: FloatArray
    load_flow: FloatArray
    natural_frequency: FloatArray
    damping_ratio: FloatArray
    steady_speed: FloatArray
    steady_load_pressure: FloatArray
    speed_per_flow: FloatArray     # d omega_0 / d Q_B of Eq. 17, [rad/m^3]
    pressure_per_speed: FloatArray  # c_w = dP_B/d omega of Eq. 12 solved, [Pa*s/rad]
    pressure_per_rate: FloatArray   # c_a = dP_B/d omega', [Pa*s^2/rad]

    @classmethod
    def of(cls, assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
           conditions: OperatingConditions) -> _Point:
        t, f = transformer, fluid
        a, b = np.abs(assessment.displacement_A), np.abs(assessment.displacement_B)
        shape = a.shape
        C_f, C_d, C_s = (np.broadcast_to(np.asarray(x, dtype=float), shape)
                         for x in (t.mechanical_loss, t.viscous_loss, t.leakage_coefficient))
        mu, J = (np.broadcast_to(np.asarray(x, dtype=float), shape) for x in (f.viscosity, t.rotor_inertia))
        denominator = b * (1.0 + C_f)
        return cls(
            a=a, b=b, supply_pressure=np.broadcast_to(np.asarray(conditions.supply_pressure, dtype=float), shape),
            load_flow=np.broadcast_to(np.asarray(conditions.load_flow, dtype=float), shape),
            natural_frequency=np.asarray(assessment.natural_frequency, dtype=float),
            damping_ratio=np.asarray(assessment.damping_ratio, dtype=float),
            steady_speed=np.asarray(assessment.steady_speed, dtype=float),
            steady_load_pressure=np.asarray(assessment.steady_load_pressure, dtype=float),
            speed_per_flow=TWO_PI * (1.0 + C_f) / (b * (1.0 + C_f) + C_d * C_s * (a + b)),
            pressure_per_speed=-C_d * mu * (a + b) / denominator,
            pressure_per_rate=-TWO_PI * J / denominator,
        )


@dataclass(frozen=True)
class StepResponse:
    """The linear response to a step of the demand from the steady state (arrays, SI):
    ``lowest_speed`` [rad/s] (the first trough; the new steady speed for zeta >= 1) and
    ``lowest_load_pressure`` [Pa] (the lowest P_B of the whole response), ``final_speed`` [rad/s]."""

    final_speed: FloatArray
    lowest_speed: FloatArray
    lowest_load_pressure: FloatArray

    @property
    def stops(self) -> NDArray[np.bool_]:
        return np.asarray(self.lowest_speed <= 0.0)


def _lowest_pressure(p: _Point, excursion: FloatArray) -> FloatArray:
    """The lowest P_B [Pa] of the linear response with ``x(0) = excursion = omega_1 - omega_2``,
    ``x'(0) = 0`` about the new steady state (docs/derivations.md, section 13).

    ``y = P_B - P_B2 = c_w x + c_a x'`` is a free response of Eq. 18 with ``y(0) = c_w x0`` and
    ``y'(0) = -c_a omega_n^2 x0``. Its extrema are the zeros of ``y'`` (one spacing apart), and
    an extremum's excursion shrinks from each one to the next of its kind, so the lowest value
    is the least of ``y(0)`` and the first two extrema (one of them the first minimum).
    """
    wn, zeta = p.natural_frequency, p.damping_ratio
    y0 = p.pressure_per_speed * excursion
    y1 = -p.pressure_per_rate * wn * wn * excursion
    y2 = -2.0 * zeta * wn * y1 - wn * wn * y0
    first, spacing = dynamics.first_free_zero(y1, y2, wn, zeta)
    lowest = np.array(y0, dtype=float, copy=True)
    for time in (first, first + spacing):
        finite = np.isfinite(time)
        if finite.any():
            value = dynamics.sliding_speed(time[finite], wn[finite], zeta[finite], 0.0, y1[finite], y0[finite])
            lowest[finite] = np.minimum(lowest[finite], value)
    pressure_after = p.steady_load_pressure - p.pressure_per_speed * excursion  # P_B2: c_w (omega_2 - omega_1)
    return pressure_after + lowest


def _step(p: _Point, new_flow: FloatArray) -> StepResponse:
    final = p.steady_speed + p.speed_per_flow * (new_flow - p.load_flow)
    excursion = p.steady_speed - final
    lowest = final - excursion * undershoot_factor(p.damping_ratio)
    return StepResponse(final, lowest, _lowest_pressure(p, excursion))


def step_response(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                  conditions: OperatingConditions, new_flow: ArrayLike) -> StepResponse:
    """The linear response of each point, running steadily at its load flow, to a step of the
    demand to ``new_flow`` [m^3/s] (at most the point's flow)."""
    p = _Point.of(assessment, transformer, fluid, conditions)
    return _step(p, np.broadcast_to(np.asarray(new_flow, dtype=float), p.a.shape))


_Indexed = TypeVar("_Indexed", "StepDownFloor", "RampDownTime")


def _points_of(result: _Indexed, index: Any) -> _Indexed:
    """The points ``index`` of a per-point result: each array field indexed, the rest kept."""
    return dataclasses.replace(result, **{f.name: np.asarray(getattr(result, f.name))[index]
                                          for f in dataclasses.fields(result) if f.name != "fidelity"})


@dataclass(frozen=True)
class StepDownFloor:
    """Each point's step-down floor at linear fidelity (arrays, SI; NaN where ``reason`` says why).

    ``flow`` [m^3/s]: the lowest load flow to which the demand can step from the point's steady
    state without the rotor stopping (0 where even a step to no flow keeps it turning: the
    leakage alone holds ``omega_0`` above the undershoot); ``speed`` [rad/s]: the steady speed
    there; ``undershoot`` M [-]; ``lowest_load_pressure`` [Pa] of the step to the floor.
    """

    flow: FloatArray
    speed: FloatArray
    undershoot: FloatArray
    lowest_load_pressure: FloatArray
    reason: NDArray[np.object_]
    #: ``linear`` (the closed form) or ``nonlinear`` (the exact engine, :func:`engine_step_down_floor`)
    fidelity: Fidelity = Fidelity.LINEAR

    def __getitem__(self, index: Any) -> StepDownFloor:
        return _points_of(self, index)


def _reasons(p: _Point, response: StepResponse, cavitation: ArrayLike, constant_flow: ArrayLike) -> NDArray[np.object_]:
    """Why the closed form does not hold for a step (FLOOR_REASONS; ``""`` where it does), the
    most basic reason winning."""
    shape = p.a.shape
    reason = np.full(shape, "", dtype=object)
    held = np.broadcast_to(np.asarray(cavitation, dtype=object), shape) != "ignore"
    reason[held & ~(response.lowest_load_pressure >= 0.0)] = "cavitates"
    reason[~((p.steady_speed > 0.0) & (p.steady_load_pressure > 0.0))] = "not-running"
    reason[~np.broadcast_to(np.asarray(constant_flow, dtype=bool), shape)] = "throttle"
    reason[~(p.damping_ratio > 0.0)] = "unstable"
    return reason


def step_down_floor(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                    conditions: OperatingConditions, cavitation: ArrayLike = "cavity",
                    constant_flow: ArrayLike = True) -> StepDownFloor:
    """The step-down floor of every point (module docstring), for the load's cavitation model
    per point (``ignore``, ``clamp`` or ``cavity``); ``constant_flow`` False marks a throttle
    load, for which the closed form does not hold."""
    p = _Point.of(assessment, transformer, fluid, conditions)
    M = undershoot_factor(p.damping_ratio)
    with np.errstate(divide="ignore", invalid="ignore"):
        floor_speed = p.steady_speed * M / (1.0 + M)
        flow = p.load_flow + (floor_speed - p.steady_speed) / p.speed_per_flow
    flow = np.maximum(flow, 0.0)
    response = _step(p, flow)
    reason = _reasons(p, response, cavitation, constant_flow)
    invalid = reason != ""
    return StepDownFloor(np.where(invalid, np.nan, flow), np.where(invalid, np.nan, response.final_speed), M,
                         response.lowest_load_pressure, reason)


@dataclass(frozen=True)
class StepDownGate:
    """``gate.min_step_down`` per point: the step from the point's flow to ``fraction`` of it.
    ``lowest_speed`` [rad/s] of the response (NaN where ``reason`` says the closed form does not
    hold); ``passed`` where the rotor keeps turning (False where it cannot be decided)."""

    fraction: float
    lowest_speed: FloatArray
    reason: NDArray[np.object_]
    #: whether the step stops the rotor (decided where ``reason`` is ``""``)
    stops: NDArray[np.bool_]
    #: ``linear`` (the closed form; ``lowest_speed`` its trough) or ``nonlinear`` (the exact
    #: engine; ``lowest_speed`` NaN, the engine decides only whether it stops)
    fidelity: Fidelity = Fidelity.LINEAR

    @property
    def passed(self) -> NDArray[np.bool_]:
        return np.asarray((self.reason == "") & ~self.stops, dtype=bool)

    def __getitem__(self, index: Any) -> StepDownGate:
        return StepDownGate(self.fraction, self.lowest_speed[index], self.reason[index], self.stops[index],
                            self.fidelity)

    def on_engine(self, systems: list[Any], cavitation: Any) -> StepDownGate:
        """The same steps decided by the exact engine for the points with a slide system
        (``systems``, None to keep the closed form's reason)."""
        lowest = np.array(self.lowest_speed, dtype=float, copy=True)
        reason = np.array(self.reason, dtype=object, copy=True)
        stops = np.array(self.stops, dtype=bool, copy=True)
        models = np.broadcast_to(np.asarray(cavitation, dtype=object), lowest.shape)
        for k, system in enumerate(systems):
            if system is not None:
                stops[k] = engine_stops_after_step(system, self.fraction * system.load_flow, Cavitation(models[k]))
                lowest[k], reason[k] = math.nan, ""
        return StepDownGate(self.fraction, lowest, reason, stops, Fidelity.NONLINEAR)


def step_down_gate(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                   conditions: OperatingConditions, fraction: float, cavitation: ArrayLike = "cavity",
                   constant_flow: ArrayLike = True) -> StepDownGate:
    """Whether each point, running steadily, survives a step of the demand to ``fraction`` of its
    load flow at linear fidelity (the first trough of section 13 above 0)."""
    p = _Point.of(assessment, transformer, fluid, conditions)
    response = _step(p, p.load_flow * fraction)
    reason = _reasons(p, response, cavitation, constant_flow)
    return StepDownGate(fraction, np.where(reason == "", response.lowest_speed, np.nan), reason,
                        np.asarray(response.lowest_speed <= 0.0, dtype=bool))


@dataclass(frozen=True)
class PointFloors:
    """The step-down floor of each operating point of a spec, with the point's conditions:
    ``names``, ``load_flows`` [m^3/s], ``supply_pressures`` [Pa], ``swash_angles`` [rad] and the
    load's ``cavitation`` model, the conditions the floor holds for (at linear fidelity)."""

    names: tuple[str, ...]
    load_flows: FloatArray
    supply_pressures: FloatArray
    swash_angles: FloatArray
    cavitation: Cavitation
    floor: StepDownFloor
    #: the oil's viscosity at each point [Pa*s] (at its temperature with a viscosity-temperature oil)
    viscosities: FloatArray = dataclasses.field(default_factory=lambda: np.empty(0))
    #: each point's ``min_ramp_down_time`` (:class:`RampDownTime`, linear fidelity)
    ramp: RampDownTime | None = None


def point_floors(spec: Any) -> PointFloors:
    """:func:`step_down_floor` of every operating point of a validated spec
    (:class:`hydrocreep.specfile.models.DesignSpec`)."""
    from hydrocreep.assessment import assess

    transformer, fluid, conditions = spec.judge_inputs()
    count = len(spec.operating_points)
    assessment = assess(transformer, fluid, conditions)
    cavitation = spec.load.cavitation_model
    constant = spec.load.type != "throttle"
    floor = step_down_floor(assessment, transformer, fluid, conditions, cavitation, constant)
    ramp = ramp_down_time(assessment, transformer, fluid, conditions, cavitation, constant)
    return PointFloors(tuple(point.name for point in spec.operating_points),
                       np.broadcast_to(np.asarray(spec.load_flows(), dtype=float), (count,)),
                       np.broadcast_to(np.asarray(conditions.supply_pressure, dtype=float), (count,)),
                       np.broadcast_to(np.asarray(conditions.swash_angle, dtype=float), (count,)), cavitation, floor,
                       np.broadcast_to(np.asarray(fluid.viscosity, dtype=float), (count,)), ramp)


def parse_load_step(text: str, option: str = "--step") -> tuple[float, float, float]:
    """``"0.5 s: 20 L/min"`` (a step) or ``"1 s: 30 L/min over 0.2 s"`` (a linear ramp from the
    demand then to 30 L/min, starting at 1 s) as (time [s], load flow [m^3/s], ramp time [s],
    0 for a step), read with the spec's unit layer; an :class:`~hydrocreep.errors.InputError`
    naming ``option`` and the text otherwise."""
    from hydrocreep.errors import InputError
    from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity

    when, colon, what = text.partition(":")
    if not colon:
        raise InputError(f"{option} {text!r}: write the time and the new load flow as '0.5 s: 20 L/min' "
                         "(or a ramp, '0.5 s: 20 L/min over 0.2 s')")
    flow_text, over_word, over_text = what.partition(" over ")
    if not over_word and what.rstrip().endswith(" over"):   # "20 L/min over", the ramp time left out
        flow_text, over_word, over_text = what.rstrip()[:-len(" over")], " over ", ""
    if over_word and not over_text.strip():
        raise InputError(f"{option} {text!r}: give the ramp time after 'over', such as 'over 0.2 s'")
    try:
        time = parse_quantity(when.strip(), DIMENSIONS["time"])
        flow = parse_quantity(flow_text.strip(), DIMENSIONS["volume flow"])
        over = parse_quantity(over_text.strip(), DIMENSIONS["time"]) if over_word else 0.0
    except UnitError as error:
        raise InputError(f"{option} {text!r}: {error}") from None
    if time < 0.0 or flow < 0.0 or over < 0.0:
        raise InputError(f"{option} {text!r}: the time, the load flow and the ramp time must not be negative")
    return time, flow, over


#: Relative width (of the point's load flow) to which :func:`engine_step_down_floor` bisects.
ENGINE_TOLERANCE = 1e-6


#: Most natural periods a step's response is followed for (the bound on the decay times below).
MAX_HORIZON_PERIODS = 30.0


def _engine_horizon(system: Any) -> float:
    """How long a step's response is followed for a stop [s]: three natural periods (as the
    nonlinear start-up check) and three decay times ``1/(zeta omega_n)`` of the slide, at most
    :data:`MAX_HORIZON_PERIODS` periods in all (the linear excursion is then below 5 % of the
    step's, or 30 troughs past the first, the deepest of the linear response)."""
    wn, zeta = system.natural_frequency, system.damping_ratio
    period = TWO_PI / wn
    return min(3.0 * period + 3.0 / (zeta * wn), MAX_HORIZON_PERIODS * period)


def engine_stops_after_step(system: Any, flow: float, cavitation: Cavitation) -> bool:
    """Whether the exact engine's rotor, running steadily at the point's load flow, stops after a
    step of the demand to ``flow`` [m^3/s] (with the load's cavitation model)."""
    from hydrocreep.stick_slip import simulate_stick_slip

    run = simulate_stick_slip(system, _engine_horizon(system), cavitation, until_stop=True, steady_start=True,
                              load_steps=[(0.0, flow)])
    return bool(run.stop_times)


def engine_step_down_floor(system: Any, cavitation: Cavitation) -> float:
    """The step-down floor on the exact engine [m^3/s] (:class:`hydrocreep.stick_slip.SlideSystem`):
    the lowest flow a step to which does not stop the rotor, by bisection between no flow and the
    point's flow to :data:`ENGINE_TOLERANCE` of it, taking the stop to be monotone in the flow
    (a larger step undershoots further). The upper end of the last bracket is reported: a flow
    known not to stop the rotor."""
    Q1 = system.load_flow
    if not engine_stops_after_step(system, 0.0, cavitation):
        return 0.0
    low, high = 0.0, Q1
    while high - low > ENGINE_TOLERANCE * Q1:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if engine_stops_after_step(system, middle, cavitation) else (low, middle)
    return high


def engine_floors(linear: StepDownFloor, systems: list[Any], cavitation: Any) -> StepDownFloor:
    """The floors of ``linear`` recomputed on the exact engine where the point can step at all
    (``systems``: each point's slide system, or None to keep the closed form's reason)."""
    flow = np.array(linear.flow, dtype=float, copy=True)
    speed = np.array(linear.speed, dtype=float, copy=True)
    reason = np.array(linear.reason, dtype=object, copy=True)
    models = np.broadcast_to(np.asarray(cavitation, dtype=object), flow.shape)
    for k, system in enumerate(systems):
        if system is None or reason[k] not in ("", "cavitates"):
            continue
        flow[k] = engine_step_down_floor(system, Cavitation(models[k]))
        speed[k] = dataclasses.replace(system, load_flow=float(flow[k])).steady_speed   # Eq. 17 at the floor
        reason[k] = ""
    return StepDownFloor(flow, speed, linear.undershoot, linear.lowest_load_pressure, reason, fidelity=Fidelity.NONLINEAR)


#: Why a point has no shortest ramp-down time (NaN): :data:`FLOOR_REASONS`, and
#: ``below-lowest-stable-flow`` (the point's flow is at or below its lowest stable flow Q_BL, Eq. 36:
#: there is nothing to ramp down to) or ``no-lowest-stable-flow`` (Eq. 36 gives no Q_BL there).
RAMP_REASONS = (*FLOOR_REASONS, "below-lowest-stable-flow", "no-lowest-stable-flow")

#: Samples per damped period of the search for the stop windows of :func:`shortest_safe_ramp`.
RAMP_SAMPLES_PER_PERIOD = 64
#: Most samples that search may take (a point whose lowest stable speed is a tiny fraction of
#: its speed needs very long ramps); past it the value is refused (LimitError), never guessed.
MAX_RAMP_SAMPLES = 1_000_000

#: Relative steps past the last stop window's edge (Brent's root, where the lowest speed only
#: touches 0, so a stop) at which the reported ramp time must keep the rotor turning: the value
#: reported is one known not to stop, as the step-down floor's is; 1e-9 is a thousand times the
#: closed form's rounding there and far below the 1e-6 the value is checked to.
RAMP_MARGINS = (1e-9, 1e-7, 1e-5)


def _free_lowest(x0: float, x1: float, wn: float, zeta: float) -> float:
    """The lowest value over t >= 0 of a free response of Eq. 18 with ``x(0) = x0``,
    ``x'(0) = x1``: the least of x0 and its first two extrema (its extrema alternate in sign and
    shrink, docs/derivations.md section 13)."""
    x2 = -2.0 * zeta * wn * x1 - wn * wn * x0
    if zeta < 1.0 and abs(zeta * zeta - 1.0) >= dynamics.CRITICAL_BAND:   # in plain floats (the search calls it often)
        wd = wn * math.sqrt((1.0 - zeta) * (1.0 + zeta))
        phase = math.fmod(math.atan2((x2 + zeta * wn * x1) / wd, x1) + math.pi / 2, math.pi)   # dynamics.first_free_zero
        first = (phase if phase > 0.0 else phase + math.pi) / wd
        times = (first, first + math.pi / wd)
    else:
        first, spacing = (float(v) for v in dynamics.first_free_zero(x1, x2, wn, zeta))
        times = (first, first + spacing)
    lowest = x0
    for time in times:
        if math.isfinite(time):
            E_C, E_S = dynamics.free_response_basis_at(time, wn, zeta)
            lowest = min(lowest, x0 * E_C + (x1 + zeta * wn * x0) * E_S)
    return lowest


def _ramp_end_state(w1: float, w2: float, wn: float, zeta: float, duration: float) -> tuple[float, float, float]:
    """(x(T), x'(T), g): the excursion ``omega - omega_2`` [rad/s] and its rate [rad/s^2] at the end
    of a linear ramp of omega_0 from w1 to w2 over ``duration`` T [s] from the steady state, and
    the ramp's rate g [rad/s^2] (docs/derivations.md, section 16): during it omega is
    ``omega_0(t) - 2 zeta g/omega_n + e(t)``, e the free response with ``e(0) = 2 zeta g/omega_n``,
    ``e'(0) = -g``."""
    g = (w2 - w1) / duration
    lag = 2.0 * zeta * g / wn
    E_C, E_S = dynamics.free_response_basis_at(duration, wn, zeta)
    e = lag * E_C + (-g + zeta * wn * lag) * E_S
    e2 = 2.0 * zeta * wn * g - wn * wn * lag     # e''(0) from Eq. 18
    de = -g * E_C + (e2 - zeta * wn * g) * E_S   # e' is the free response from (e'(0), e''(0))
    return e - lag, g + de, g


def ramp_lowest_speed(w1: float, w2: float, wn: float, zeta: float, duration: float) -> float:
    """The lowest speed [rad/s] of the linear response (Eq. 18) to a linear ramp of the demand,
    from the steady state at ``w1`` down to the steady speed ``w2`` over ``duration`` [s] (0: a
    step), over all later time. The speed falls monotonically during the ramp (its rate is g
    times a step response from rest, which never changes sign), so the lowest value is the
    free response's from the ramp's end (docs/derivations.md, section 16)."""
    if duration <= 0.0:
        return w2 + _free_lowest(w1 - w2, 0.0, wn, zeta)
    x0, x1, _ = _ramp_end_state(w1, w2, wn, zeta, duration)
    return w2 + _free_lowest(x0, x1, wn, zeta)


def safe_ramp_bound(w1: float, w2: float, wn: float, zeta: float) -> float:
    """A ramp time [s] beyond which no ramp from w1 to w2 > 0 stops the rotor: the free response
    after the ramp is bounded by its amplitude, at most ``2 |g| a`` with
    ``a = hypot(2 zeta/omega_n, (1 - 2 zeta^2)/omega_d)`` and ``|g| = (w1 - w2)/T``, which is
    below w2 for ``T > 2 a (w1 - w2)/w2`` (docs/derivations.md, section 16; zeta < 1)."""
    wd = wn * math.sqrt((1.0 - zeta) * (1.0 + zeta))
    a = math.hypot(2.0 * zeta / wn, (1.0 - 2.0 * zeta * zeta) / wd)
    return 2.0 * a * (w1 - w2) / w2


def shortest_safe_ramp(w1: float, w2: float, wn: float, zeta: float) -> float:
    """The shortest ramp time T [s] such that every linear ramp of the demand from the steady
    state at ``w1`` down to the steady speed ``w2`` (> 0) lasting T or longer keeps the rotor
    turning at linear fidelity (its lowest speed, :func:`ramp_lowest_speed`, above 0).

    The lowest speed is not monotone in T (the residual oscillation nearly vanishes where T is
    close to a multiple of the damped period), so this is the end of the last stop window: 0 if
    a step does not stop the rotor (a ramp is an average of delayed steps, so then no ramp
    does); otherwise the windows are located on the closed form sampled at
    :data:`RAMP_SAMPLES_PER_PERIOD` per damped period, downwards from :func:`safe_ramp_bound`
    (a sampled local minimum is also tried at its parabola's vertex), and the last window's end
    is the root of the closed form on its bracket (Brent's method, to 1e-12 relative).
    """
    from hydrocreep.errors import LimitError
    from hydrocreep.roots import brentq

    def lowest(duration: float) -> float:
        return ramp_lowest_speed(w1, w2, wn, zeta, duration)

    if lowest(0.0) > 0.0:
        return 0.0
    bound = safe_ramp_bound(w1, w2, wn, zeta)
    h = TWO_PI / (wn * math.sqrt((1.0 - zeta) * (1.0 + zeta))) / RAMP_SAMPLES_PER_PERIOD
    count = math.ceil(bound / h)
    if count > MAX_RAMP_SAMPLES:
        raise LimitError(f"the shortest safe ramp needs more than {MAX_RAMP_SAMPLES:,} samples of its closed form "
                         f"(ramps up to {bound:.3g} s can stop the rotor)")
    def turning(edge: float, beyond: float) -> float:
        """A duration just past the window's edge (a root of the closed form, where the lowest
        speed touches 0: a stop) at which the rotor keeps turning, ``beyond`` known to."""
        root = float(brentq(lowest, edge, beyond, xtol=1e-15, rtol=1e-12, maxiter=200))
        for step in RAMP_MARGINS:
            if lowest(root * (1.0 + step)) > 0.0:
                return root * (1.0 + step)
        return beyond

    right, right_value = bound, lowest(bound)
    previous = math.nan   # the value one sample to the right of ``right``
    for k in range(count - 1, -1, -1):
        left = k * h
        left_value = lowest(left)
        if left_value <= 0.0:
            return turning(left, right) if right_value > 0.0 else right
        if right_value < left_value and right_value < previous:   # a local minimum at ``right``: its vertex
            vertex = right + h * 0.5 * (left_value - previous) / (left_value - 2.0 * right_value + previous)
            if lowest(vertex) <= 0.0:
                return turning(vertex, right + h)
        previous, right, right_value = right_value, left, left_value
    return 0.0


def _ramp_lowest_pressure(w1: float, w2: float, wn: float, zeta: float, duration: float, c_w: float, c_a: float,
                          pressure_after: float) -> float:
    """The lowest load pressure [Pa] of the linear response to the ramp of :func:`ramp_lowest_speed`
    (``duration > 0``): ``P_B = P_B2 + c_w (omega - omega_2) + c_a omega'`` (Eq. 12 solved), an affine
    part plus a free response during the ramp (its extrema located between the closed-form ones
    of its derivative), a free response about ``pressure_after`` = P_B2 after it."""
    from hydrocreep.stick_slip import ResponseSignal

    x0, x1, g = _ramp_end_state(w1, w2, wn, zeta, duration)
    lag = 2.0 * zeta * g / wn
    e0, e1 = lag, -g
    e2 = -2.0 * zeta * wn * e1 - wn * wn * e0
    during = ResponseSignal(pressure_after + c_w * (w1 - w2 - lag) + c_a * g, c_w * e0 + c_a * e1, c_w * e1 + c_a * e2,
                            wn, zeta, c_w * g)
    times = np.concatenate([[0.0, duration], during.extrema(duration)])
    x2 = -2.0 * zeta * wn * x1 - wn * wn * x0
    after = pressure_after + _free_lowest(c_w * x0 + c_a * x1, c_w * x1 + c_a * x2, wn, zeta)
    return min(float(np.min(during(times))), after)


@dataclass(frozen=True)
class RampDownTime:
    """Each point's ``min_ramp_down_time`` at linear fidelity (arrays, SI; NaN where ``reason``,
    one of :data:`RAMP_REASONS`, says why): ``time`` [s], the shortest duration T such that every
    linear ramp of the demand from the point's steady state down to its lowest stable flow
    (``to_flow`` [m^3/s], Q_BL of Eq. 36, or 0 where every flow is stable) lasting T or longer
    keeps the rotor turning (:func:`shortest_safe_ramp`; 0 where a step does not stop it);
    ``lowest_load_pressure`` [Pa] of the ramp of that duration, the test of the closed form's
    validity for a cavitating load (where the step's own lowest stays above 0, that one: a lower
    bound of the ramp's, as its mean over the delays). Always the linear model's value, at every
    fidelity."""

    time: FloatArray
    to_flow: FloatArray
    lowest_load_pressure: FloatArray
    reason: NDArray[np.object_]
    fidelity: Fidelity = Fidelity.LINEAR

    def __getitem__(self, index: Any) -> RampDownTime:
        return _points_of(self, index)


def ramp_down_time(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                   conditions: OperatingConditions, cavitation: ArrayLike = "cavity",
                   constant_flow: ArrayLike = True) -> RampDownTime:
    """:class:`RampDownTime` of every point, for the load's cavitation model per point and
    ``constant_flow`` False for a throttle load (as :func:`step_down_floor`)."""
    p = _Point.of(assessment, transformer, fluid, conditions)
    shape = p.a.shape
    lowest_stable = np.broadcast_to(np.asarray(assessment.lowest_stable_flow, dtype=float), shape)
    to_flow = np.maximum(lowest_stable, 0.0)
    final_speed = p.steady_speed + p.speed_per_flow * (to_flow - p.load_flow)
    time = np.full(shape, np.nan)
    lowest_pressure = np.full(shape, np.nan)
    reason = np.full(shape, "", dtype=object)
    held = np.broadcast_to(np.asarray(cavitation, dtype=object), shape) != "ignore"
    reason[~(np.isfinite(lowest_stable) & (final_speed > 0.0))] = "no-lowest-stable-flow"
    reason[np.isfinite(lowest_stable) & ~(p.load_flow > to_flow)] = "below-lowest-stable-flow"
    reason[~((p.steady_speed > 0.0) & (p.steady_load_pressure > 0.0))] = "not-running"
    reason[~np.broadcast_to(np.asarray(constant_flow, dtype=bool), shape)] = "throttle"
    reason[~(p.damping_ratio > 0.0)] = "unstable"
    step = _step(p, to_flow)
    for k in np.ndindex(shape):
        if reason[k]:
            continue
        w1, w2, wn, zeta = (float(x[k]) for x in (p.steady_speed, final_speed, p.natural_frequency, p.damping_ratio))
        time[k] = 0.0 if zeta >= 1.0 else shortest_safe_ramp(w1, w2, wn, zeta)
        pressure_after = float(p.steady_load_pressure[k] - p.pressure_per_speed[k] * (w1 - w2))
        # The ramp's response is the mean of the step's delayed over the ramp (the model is
        # linear), and P_B is affine in it: its lowest is at least the least of the step's and
        # the steady P_B1 > 0 before it. Where the step's stays above 0, so does the ramp's, and
        # the ramp's own extrema (the cost of this loop) are not needed to know it.
        step_pressure = float(step.lowest_load_pressure[k])
        lowest_pressure[k] = (step_pressure if time[k] == 0.0 or step_pressure >= 0.0 else _ramp_lowest_pressure(
            w1, w2, wn, zeta, float(time[k]), float(p.pressure_per_speed[k]), float(p.pressure_per_rate[k]),
            pressure_after))
        if held[k] and not lowest_pressure[k] >= 0.0:
            reason[k] = "cavitates"
    time[reason != ""] = np.nan
    return RampDownTime(time, to_flow, lowest_pressure, reason)

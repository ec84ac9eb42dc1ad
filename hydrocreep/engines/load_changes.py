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
from typing import TYPE_CHECKING, Any, TypeVar, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.model import back_pressure, dynamics
from hydrocreep.model.assessment import CreepAssessment
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, field_names
from hydrocreep.model.modes import Cavitation, Fidelity

if TYPE_CHECKING:
    from hydrocreep.engines.searches import Staged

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
    "engine_step_down_floors",
    "engine_stops_after_step",
    "floor_search",
    "gating_floors",
    "gating_ramps",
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
    #: the cavitation floor, -P_T relative to the tank like every pressure here (0 without a back
    #: pressure; :mod:`hydrocreep.model.back_pressure`), [Pa]
    floor: FloatArray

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
            a=a, b=b, supply_pressure=np.broadcast_to(back_pressure.gauge_supply(conditions), shape),
            load_flow=np.broadcast_to(np.asarray(conditions.load_flow, dtype=float), shape),
            natural_frequency=np.asarray(assessment.natural_frequency, dtype=float),
            damping_ratio=np.asarray(assessment.damping_ratio, dtype=float),
            steady_speed=np.asarray(assessment.steady_speed, dtype=float),
            steady_load_pressure=np.asarray(assessment.steady_load_pressure, dtype=float),
            speed_per_flow=TWO_PI * (1.0 + C_f) / (b * (1.0 + C_f) + C_d * C_s * (a + b)),
            pressure_per_speed=-C_d * mu * (a + b) / denominator,
            pressure_per_rate=-TWO_PI * J / denominator,
            floor=np.broadcast_to(back_pressure.cavitation_floor(conditions), shape),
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
    ``y'(0) = -c_a omega_n^2 x0``, whose lowest value is :func:`free_lowest`'s.
    """
    wn = p.natural_frequency
    pressure_after = p.steady_load_pressure - p.pressure_per_speed * excursion  # P_B2: c_w (omega_2 - omega_1)
    return pressure_after + free_lowest(p.pressure_per_speed * excursion, -p.pressure_per_rate * wn * wn * excursion,
                                        wn, p.damping_ratio)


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
    return dataclasses.replace(result, **{name: np.asarray(getattr(result, name))[index]
                                          for name in field_names(type(result)) if name != "fidelity"})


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
    reason[held & ~(response.lowest_load_pressure >= p.floor)] = "cavitates"
    reason[~((p.steady_speed > 0.0) & (p.steady_load_pressure > p.floor))] = "not-running"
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

    def on_engine(self, systems: Any, simulate: NDArray[np.bool_], cavitation: Any) -> StepDownGate:
        """The same steps decided by the exact engine for the points ``simulate`` marks
        (``systems``: every point's :class:`~hydrocreep.engines.exact_batch.SlideSystems`; the
        others keep the closed form's reason)."""
        from hydrocreep.engines.exact_batch import cavitation_codes

        lowest = np.array(self.lowest_speed, dtype=float, copy=True)
        reason = np.array(self.reason, dtype=object, copy=True)
        stops = np.array(self.stops, dtype=bool, copy=True)
        models = np.broadcast_to(np.asarray(cavitation, dtype=object), lowest.shape)
        (rows,) = np.nonzero(np.asarray(simulate, dtype=bool))
        if rows.size:
            chosen = systems.take(rows)
            step = _StepStops(chosen, cavitation_codes(list(models[rows]), rows.size))
            stops[rows] = step(np.arange(rows.size), self.fraction * chosen.load_flow)
            lowest[rows], reason[rows] = math.nan, ""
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


def point_floors(spec: Any, on_engine: bool = False) -> PointFloors:
    """The step-down floor of every operating point of a validated spec
    (:class:`hydrocreep.specfile.models.DesignSpec`), as judge gives it (:func:`gating_floors`:
    on the exact engine where ``on_engine``, else the closed form's :func:`step_down_floor`)."""
    from hydrocreep.model.assessment import assess_points

    transformer, fluid, conditions = spec.judge_inputs()
    count = len(spec.operating_points)
    assessment = assess_points(transformer, fluid, conditions)
    cavitation = spec.load.cavitation_model
    constant = spec.load.type != "throttle"
    floor = gating_floors(assessment, transformer, fluid, conditions, np.full(count, cavitation, dtype=object),
                          np.full(count, constant), on_engine)[0]
    ramp = gating_ramps(assessment, transformer, fluid, conditions, np.full(count, cavitation, dtype=object),
                        np.full(count, constant), on_engine)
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


def _engine_horizon(system: Any) -> Any:
    """How long a step's response is followed for a stop [s] (a slide system, or one of many
    points: an array): three natural periods (as the nonlinear start-up check) and three decay
    times ``1/(zeta omega_n)`` of the slide, at most :data:`MAX_HORIZON_PERIODS` periods in all
    (the linear excursion is then below 5 % of the step's, or 30 troughs past the first, the
    deepest of the linear response)."""
    wn, zeta = system.natural_frequency, system.damping_ratio
    period = TWO_PI / wn
    return np.minimum(3.0 * period + 3.0 / (zeta * wn), MAX_HORIZON_PERIODS * period)


def engine_stops_after_step(system: Any, flow: float, cavitation: Cavitation) -> bool:
    """Whether the exact engine's rotor, running steadily at the point's load flow, stops after a
    step of the demand to ``flow`` [m^3/s] (with the load's cavitation model)."""
    from hydrocreep.engines.exact_batch import SlideSystems, cavitation_codes

    stops = _StepStops(SlideSystems.of([system]), cavitation_codes(cavitation, 1))
    return bool(stops(np.zeros(1, dtype=np.intp), np.array([flow]))[0])


class _StepStops:
    """Whether each of many points (:class:`~hydrocreep.engines.exact_batch.SlideSystems`), running
    steadily at its load flow (Eq. 17, and Eq. 12 at omega' = 0), stops after a step of the
    demand: ``stops(points, flows)``, all on the exact engine at once."""

    def __init__(self, systems: Any, codes: NDArray[np.intp], measured: bool = False) -> None:
        self.systems, self.codes, self.measured = systems, codes, measured
        self.speed = systems.steady_speed
        self.pressure = systems.pressure_for(self.speed, 0.0)
        self.horizon = _engine_horizon(systems)

    def request(self, points: NDArray[np.intp], flows: FloatArray) -> Any:
        """The runs of the points ``points`` after their steps to ``flows`` [m^3/s], as a search
        stage asks for them (:class:`~hydrocreep.engines.exact_batch.StartUps`: their signed
        least speeds answer)."""
        from hydrocreep.engines.exact_batch import StartUps

        return StartUps(self.systems.take(points, load_flow=flows), self.speed[points], self.pressure[points],
                        self.horizon[points], self.codes[points])

    def __call__(self, points: NDArray[np.intp], flows: FloatArray) -> NDArray[Any]:
        """Whether each stops (``measured``: the signed least speed [rad/s], at or below 0 where it stops)."""
        from hydrocreep.engines.exact_batch import lowest_speeds_within, stops_within

        stepped = self.systems.take(points, load_flow=flows)
        run = lowest_speeds_within if self.measured else stops_within
        return run(stepped, self.speed[points], self.pressure[points], self.horizon[points], self.codes[points])


def engine_step_down_floor(system: Any, cavitation: Cavitation) -> float:
    """The step-down floor on the exact engine [m^3/s] of one point
    (:class:`hydrocreep.engines.exact.SlideSystem`, :func:`engine_step_down_floors`)."""
    from hydrocreep.engines.exact_batch import SlideSystems, cavitation_codes

    return float(engine_step_down_floors(SlideSystems.of([system]), cavitation_codes(cavitation, 1))[0])


def engine_step_down_floors(systems: Any, codes: NDArray[np.intp]) -> FloatArray:
    """:func:`engine_step_down_floors_staged` run on its own."""
    from hydrocreep.engines.exact_batch import lowest_speeds_of
    from hydrocreep.engines.searches import run_alone

    found: FloatArray = run_alone(engine_step_down_floors_staged(systems, codes), lowest_speeds_of)
    return found


def engine_step_down_floors_staged(systems: Any, codes: NDArray[np.intp]) -> Staged[FloatArray]:
    """The step-down floor on the exact engine [m^3/s] of each point
    (:class:`hydrocreep.engines.exact_batch.SlideSystems`, ``codes`` its cavitation model): the
    lowest flow a step to which does not stop the rotor, between no flow and the point's flow,
    located to :data:`ENGINE_TOLERANCE` of it (:func:`floor_search`), taking the stop to be
    monotone in the flow (a larger step undershoots further). A flow known not to stop the rotor
    is reported. Every point's search advances at once, one stage
    (:data:`~hydrocreep.engines.searches.Staged`), to share its rounds with other searches."""
    from hydrocreep.engines.searches import Stage

    stops = _StepStops(systems, codes, measured=True)
    Q1 = np.asarray(systems.load_flow, dtype=float)
    found = yield Stage([floor_search(flow, speed) for flow, speed in zip(Q1.tolist(), stops.speed.tolist())],
                        stops.request, ("step-down floors on the exact engine", "points"))
    return np.array(found, dtype=float)


def floor_search(flow: float, steady_speed: float, rtol: float = ENGINE_TOLERANCE) -> Any:
    """One point's step-down floor search (:mod:`hydrocreep.engines.searches`): yields the flows
    [m^3/s] to step to, is sent whether the rotor stops after the step (a bool, or the engine's
    signed least speed), and returns the least flow known not to stop it: 0 where a step to no
    flow does not. The bracket is (0, ``flow``), where the rotor runs on at ``steady_speed``
    [rad/s] (the least speed of no step at all), narrowed to ``rtol`` of ``flow``: by Brent's
    method on the measure where one was sent, else by bisection."""
    from hydrocreep.engines.searches import Bracket

    bracket = Bracket(-math.inf, flow, high_stops=False)
    bracket.at_high = steady_speed
    yield from bracket.probe(0.0)
    if bracket.high == 0.0:
        return 0.0
    width = rtol * flow

    def narrow() -> bool:
        return not bracket.high - bracket.low > width

    if bracket.measured:
        yield from bracket.interpolated(float, float, width, narrow)
    while not narrow():
        yield from bracket.probe(0.5 * (bracket.low + bracket.high))
    return bracket.high


def gating_floors(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                  conditions: OperatingConditions, cavitation: NDArray[np.object_], constant_flow: NDArray[np.bool_],
                  on_engine: bool) -> tuple[StepDownFloor, Any, NDArray[np.bool_]]:
    """:func:`gating_floors_staged` run on its own."""
    from hydrocreep.engines.searches import run_alone

    return run_alone(gating_floors_staged(assessment, transformer, fluid, conditions, cavitation, constant_flow, on_engine),
                     _answer)


def _answer(requests: list[Any]) -> list[FloatArray]:
    """The engine's answer to search stages' requests (imported only when a stage asks)."""
    from hydrocreep.engines.exact_batch import lowest_speeds_of

    return lowest_speeds_of(requests)


def gating_floors_staged(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                         conditions: OperatingConditions, cavitation: NDArray[np.object_],
                         constant_flow: NDArray[np.bool_],
                         on_engine: bool) -> Staged[tuple[StepDownFloor, Any, NDArray[np.bool_]]]:
    """Every point's step-down floor at the gating fidelity: the closed form's
    (:func:`step_down_floor`), recomputed on the exact engine where ``on_engine`` (nonlinear
    fidelity) at the points that can step at all (:func:`engine_floors`). Also every point's
    :class:`~hydrocreep.engines.exact_batch.SlideSystems` (None unless ``on_engine``) and the
    points the engine runs, for the gate's step (:meth:`StepDownGate.on_engine`). Its engine
    searches are one stage (:data:`~hydrocreep.engines.searches.Staged`)."""
    floor = step_down_floor(assessment, transformer, fluid, conditions, cavitation, constant_flow)
    simulate = np.isin(floor.reason, ("", "cavitates"))
    if not on_engine:
        return floor, None, simulate
    from hydrocreep.engines.exact_batch import SlideSystems  # the engine: at nonlinear fidelity only

    with np.errstate(all="ignore"):   # the points that do not run steadily are not simulated
        systems = SlideSystems.from_design(transformer, fluid, conditions, len(cavitation))
    on_the_engine = yield from engine_floors(floor, systems, simulate, cavitation)
    return on_the_engine, systems, simulate


def engine_floors(linear: StepDownFloor, systems: Any, simulate: NDArray[np.bool_],
                  cavitation: Any) -> Staged[StepDownFloor]:
    """The floors of ``linear`` recomputed on the exact engine where the point can step at all
    (``systems``: every point's :class:`~hydrocreep.engines.exact_batch.SlideSystems`; ``simulate``
    marks the points to run, the others keep the closed form's reason)."""
    from hydrocreep.engines.exact_batch import cavitation_codes

    flow = np.array(linear.flow, dtype=float, copy=True)
    speed = np.array(linear.speed, dtype=float, copy=True)
    reason = np.array(linear.reason, dtype=object, copy=True)
    models = np.broadcast_to(np.asarray(cavitation, dtype=object), flow.shape)
    (rows,) = np.nonzero(np.asarray(simulate, dtype=bool) & np.isin(reason, ("", "cavitates")))
    if rows.size:
        chosen = systems.take(rows)
        flow[rows] = yield from engine_step_down_floors_staged(chosen, cavitation_codes(list(models[rows]), rows.size))
        speed[rows] = chosen.take(np.arange(rows.size), load_flow=flow[rows]).steady_speed   # Eq. 17 at the floor
        reason[rows] = ""
    return StepDownFloor(flow, speed, linear.undershoot, linear.lowest_load_pressure, reason, fidelity=Fidelity.NONLINEAR)


#: Why a point has no shortest ramp-down time (NaN): :data:`FLOOR_REASONS`, and
#: ``below-lowest-stable-flow`` (the point's flow is at or below its lowest stable flow Q_BL, Eq. 36:
#: there is nothing to ramp down to) or ``no-lowest-stable-flow`` (Eq. 36 gives no Q_BL there).
RAMP_REASONS = (*FLOOR_REASONS, "below-lowest-stable-flow", "no-lowest-stable-flow")

#: Samples per damped period of the search for the stop windows of :func:`shortest_safe_ramp`.
RAMP_SAMPLES_PER_PERIOD = 64
#: Samples each point takes at once in that search (half a damped period); a point's samples are
#: the same whatever the block, only how many are taken together.
RAMP_SCAN_BLOCK = 32
#: Most samples that search may take (a point whose lowest stable speed is a tiny fraction of
#: its speed needs very long ramps); past it the value is refused (LimitError), never guessed.
MAX_RAMP_SAMPLES = 1_000_000
#: Relative width to which the last stop window's end is located; the bracket's upper end, a
#: duration known to keep the rotor turning, is reported (as the step-down floor's is).
RAMP_RTOL = 1e-12
#: Halvings of the bracket of :func:`safe_ramp_bound` (to 2^-30 of it: a sample or less of the scan).
BOUND_HALVINGS = 30
#: Sections a bracket of that end is cut into in each round of the search.
RAMP_SECTIONS = 4
#: Relative steps past the last stop window's end (where the lowest speed only touches 0, so the
#: rotor is at the edge of a stop) at which the reported ramp time must keep the rotor turning:
#: 1e-9 is a thousand times the closed form's rounding there (the exact engine, another route
#: through the same equations, must agree that it turns) and far below the 1e-6 the value is
#: checked to; the first that turns is reported, or the scan's sample above the window.
RAMP_MARGINS = (1e-9, 1e-7, 1e-5)


def _free(t: FloatArray, x0: FloatArray, x1: FloatArray, wn: FloatArray, zeta: FloatArray) -> FloatArray:
    """The free response of Eq. 18 at ``t`` [s] with ``x(0) = x0``, ``x'(0) = x1`` (arrays)."""
    E_C, E_S = dynamics.free_response_basis(t, wn, zeta)
    return x0 * E_C + (x1 + zeta * wn * x0) * E_S


def free_lowest(x0: ArrayLike, x1: ArrayLike, wn: ArrayLike, zeta: ArrayLike) -> FloatArray:
    """The lowest value over t >= 0 of a free response of Eq. 18 with ``x(0) = x0``,
    ``x'(0) = x1`` (arrays): the least of x0 and its first two extrema (its extrema alternate in
    sign and shrink, docs/derivations.md section 13)."""
    x0, x1, wn, zeta = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (x0, x1, wn, zeta)))
    x2 = -2.0 * zeta * wn * x1 - wn * wn * x0
    first, spacing = dynamics.first_free_zero(x1, x2, wn, zeta)
    times = np.stack([first, first + spacing]).reshape((2, *x0.shape))
    finite = np.isfinite(times)
    extrema = np.where(finite, _free(np.where(finite, times, 0.0), x0, x1, wn, zeta), np.inf)
    return cast(FloatArray, np.minimum(x0, extrema.min(axis=0)))


def _ramp_end_state(w1: FloatArray, w2: FloatArray, wn: FloatArray, zeta: FloatArray,
                    duration: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(x(T), x'(T), g): the excursion ``omega - omega_2`` [rad/s] and its rate [rad/s^2] at the end
    of a linear ramp of omega_0 from w1 to w2 over ``duration`` T [s] from the steady state, and
    the ramp's rate g [rad/s^2] (docs/derivations.md, section 16): during it omega is
    ``omega_0(t) - 2 zeta g/omega_n + e(t)``, e the free response with ``e(0) = 2 zeta g/omega_n``,
    ``e'(0) = -g``."""
    g = (w2 - w1) / duration
    lag = 2.0 * zeta * g / wn
    e2 = 2.0 * zeta * wn * g - wn * wn * lag     # e''(0) from Eq. 18
    E_C, E_S = dynamics.free_response_basis(duration, wn, zeta)
    e = lag * E_C + (-g + zeta * wn * lag) * E_S
    de = -g * E_C + (e2 - zeta * wn * g) * E_S   # e' is the free response from (e'(0), e''(0))
    return e - lag, g + de, g


def ramp_lowest_speed(w1: ArrayLike, w2: ArrayLike, wn: ArrayLike, zeta: ArrayLike,
                      duration: ArrayLike) -> FloatArray:
    """The lowest speed [rad/s] of the linear response (Eq. 18) to a linear ramp of the demand,
    from the steady state at ``w1`` down to the steady speed ``w2`` over ``duration`` [s] (0: a
    step), over all later time (arrays). The speed falls monotonically during the ramp (its rate
    is g times a step response from rest, which never changes sign), so the lowest value is the
    free response's from the ramp's end (docs/derivations.md, section 16)."""
    w1, w2, wn, zeta, duration = np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                                       for x in (w1, w2, wn, zeta, duration)))
    step = ~(duration > 0.0)
    x0, x1, _ = _ramp_end_state(w1, w2, wn, zeta, np.where(step, 1.0, duration))
    return w2 + free_lowest(np.where(step, w1 - w2, x0), np.where(step, 0.0, x1), wn, zeta)


def safe_ramp_bound(w1: ArrayLike, w2: ArrayLike, wn: ArrayLike, zeta: ArrayLike) -> FloatArray:
    """A ramp time [s] beyond which no ramp from w1 to w2 > 0 stops the rotor (arrays, zeta < 1).

    The residual free response after a ramp of T has at most the amplitude
    ``|g| a (1 + exp(-zeta omega_n T))``, ``a = hypot(2 zeta/omega_n, (1 - 2 zeta^2)/omega_d)`` and
    ``|g| = (w1 - w2)/T`` (docs/derivations.md, section 16), below w2 for every T beyond the root
    of ``T w2 = a (w1 - w2) (1 + exp(-zeta omega_n T))``, which lies between ``a (w1 - w2)/w2`` and
    twice that: bisected there (:data:`BOUND_HALVINGS`), its upper end returned.
    """
    w1, w2, wn, zeta = (np.asarray(x, dtype=float) for x in (w1, w2, wn, zeta))
    wd = wn * np.sqrt((1.0 - zeta) * (1.0 + zeta))
    reach = np.hypot(2.0 * zeta / wn, (1.0 - 2.0 * zeta * zeta) / wd) * (w1 - w2)
    low, high = reach / w2, 2.0 * reach / w2
    for _ in range(BOUND_HALVINGS):
        middle = 0.5 * (low + high)
        safe = middle * w2 > reach * (1.0 + np.exp(-zeta * wn * middle))
        low, high = np.where(safe, low, middle), np.where(safe, middle, high)
    return cast(FloatArray, high)


def shortest_safe_ramp(w1: ArrayLike, w2: ArrayLike, wn: ArrayLike, zeta: ArrayLike) -> FloatArray:
    """The shortest ramp time T [s] such that every linear ramp of the demand from the steady
    state at ``w1`` down to the steady speed ``w2`` (> 0) lasting T or longer keeps the rotor
    turning at linear fidelity (its lowest speed, :func:`ramp_lowest_speed`, above 0); arrays of
    points with zeta < 1, each computed on its own (the same whatever its company).

    The lowest speed is not monotone in T (the residual oscillation nearly vanishes where T is
    close to a multiple of the damped period), so this is the end of the last stop window: 0 if
    a step does not stop the rotor (a ramp is an average of delayed steps, so then no ramp
    does); otherwise the windows are located on the closed form sampled at
    :data:`RAMP_SAMPLES_PER_PERIOD` per damped period, downwards from :func:`safe_ramp_bound`
    (a sampled local minimum is also tried at its parabola's vertex), and the last window's end
    is located to :data:`RAMP_RTOL` (:func:`_window_end`) and stepped past by the least of
    :data:`RAMP_MARGINS` at which the rotor keeps turning.

    NaN where the point is outside the model's reach (:func:`_outside_ramp_model`): no value
    rather than a 0 that says a step is safe.
    """
    from hydrocreep.errors import LimitError

    shape = np.broadcast_shapes(*(np.shape(x) for x in (w1, w2, wn, zeta)))
    w1, w2, wn, zeta = (np.broadcast_to(np.asarray(x, dtype=float), shape).ravel() for x in (w1, w2, wn, zeta))
    outside = _outside_ramp_model(w1, w2, wn, zeta)
    time = np.where(outside, np.nan, 0.0)
    (inside,) = np.nonzero(~outside)
    stop = inside[~(ramp_lowest_speed(w1[inside], w2[inside], wn[inside], zeta[inside], 0.0) > 0.0)]
    if stop.size == 0:
        return time.reshape(shape)
    bound = safe_ramp_bound(w1[stop], w2[stop], wn[stop], zeta[stop])
    h = TWO_PI / (wn[stop] * np.sqrt((1.0 - zeta[stop]) * (1.0 + zeta[stop]))) / RAMP_SAMPLES_PER_PERIOD
    count = np.ceil(bound / h)
    if not np.all(count <= MAX_RAMP_SAMPLES):
        raise LimitError(f"the shortest safe ramp needs more than {MAX_RAMP_SAMPLES:,} samples of its closed form "
                         f"(ramps up to {float(np.max(bound)):.3g} s can stop the rotor)")

    def lowest(rows: NDArray[np.intp], duration: FloatArray) -> FloatArray:
        k = stop[rows].reshape(rows.shape + (1,) * (duration.ndim - rows.ndim))
        return ramp_lowest_speed(w1[k], w2[k], wn[k], zeta[k], duration)

    low, high, known = _last_stop_window(lowest, bound, h, count.astype(np.intp))
    end = _window_end(lowest, low, high, known)
    reported = high                                  # the scan's sample above the window: it turns
    for margin in reversed(RAMP_MARGINS):            # the smallest margin that turns wins
        longer = end * (1.0 + margin)
        reported = np.where(~known & (longer < high) & (lowest(np.arange(stop.size), longer) > 0.0), longer, reported)
    time[stop] = reported
    return time.reshape(shape)


def _outside_ramp_model(w1: FloatArray, w2: FloatArray, wn: FloatArray, zeta: FloatArray) -> NDArray[np.bool_]:
    """The points :func:`shortest_safe_ramp` has no value for: an input not finite, a rotor not
    turning before (w1 <= 0) or after (w2 <= 0: every ramp to it stops the rotor), no natural
    frequency (omega_n <= 0), or no damping to settle with (zeta < 0: the response grows, and
    the lowest speed of section 16's closed form, the least of its first extrema, does not hold)."""
    finite = np.isfinite(w1) & np.isfinite(w2) & np.isfinite(wn) & np.isfinite(zeta)
    return np.asarray(~(finite & (w1 > 0.0) & (w2 > 0.0) & (wn > 0.0) & (zeta >= 0.0)))


def _last_stop_window(lowest: Any, bound: FloatArray, h: FloatArray,
                      count: NDArray[np.intp]) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """The bracket (low, high) of each point's last stop window's end, scanning the closed form
    ``lowest(rows, T)`` down from ``bound`` at the spacing ``h``, :data:`RAMP_SCAN_BLOCK` samples
    at a time; ``known`` marks the points whose ``high`` is already the answer (the sample above
    the first stopping one did not keep the rotor turning either: only ``bound`` can)."""
    n, width = bound.size, RAMP_SCAN_BLOCK
    low, high, known = np.zeros(n), np.zeros(n), np.zeros(n, dtype=bool)
    k = count - 1                                   # the next sample's index: T = k h
    right_t, right_v = bound.copy(), lowest(np.arange(n), bound)
    prev_t, prev_v = np.full(n, np.nan), np.full(n, np.nan)
    rows = np.arange(n)
    while rows.size:
        ks = k[rows, None] - np.arange(width)[None, :]
        valid = ks >= 0
        left_t = np.maximum(ks, 0) * h[rows, None]
        left_v = lowest(rows, left_t)
        r_t = np.concatenate([right_t[rows, None], left_t[:, :-1]], axis=1)
        r_v = np.concatenate([right_v[rows, None], left_v[:, :-1]], axis=1)
        p_t = np.concatenate([prev_t[rows, None], r_t[:, :-1]], axis=1)
        p_v = np.concatenate([prev_v[rows, None], r_v[:, :-1]], axis=1)
        stops = valid & (left_v <= 0.0)
        dip = valid & ~stops & (r_v < left_v) & (r_v < p_v)            # a sampled local minimum at r_t
        vertex = np.zeros(left_t.shape)
        with np.errstate(divide="ignore", invalid="ignore"):
            guess = r_t + h[rows, None] * 0.5 * (left_v - p_v) / (left_v - 2.0 * r_v + p_v)
        vertex[dip] = np.clip(guess[dip], left_t[dip], p_t[dip])
        vertex_stops = np.zeros(left_t.shape, dtype=bool)
        if dip.any():
            vertex_stops[dip] = lowest(np.broadcast_to(rows[:, None], dip.shape)[dip], vertex[dip]) <= 0.0
        event = stops | vertex_stops
        found = event.any(axis=1)
        col = np.argmax(event, axis=1)
        f, c = np.nonzero(found)[0], col[found]
        at_left = stops[f, c]
        done = rows[f]
        low[done] = np.where(at_left, left_t[f, c], vertex[f, c])
        high[done] = np.where(at_left, r_t[f, c], p_t[f, c])
        known[done] = at_left & ~(r_v[f, c] > 0.0)
        rest = ~found & valid[:, -1]
        moving = rows[rest]
        k[moving] -= width
        right_t[moving], right_v[moving] = left_t[rest, -1], left_v[rest, -1]
        prev_t[moving], prev_v[moving] = left_t[rest, -2], left_v[rest, -2]
        rows = moving
    return low, high, known


def _window_end(lowest: Any, low: FloatArray, high: FloatArray, known: NDArray[np.bool_]) -> FloatArray:
    """The end of each last stop window to :data:`RAMP_RTOL` of it, from a bracket with
    ``lowest(low) <= 0 < lowest(high)`` (``known``: ``high`` returned as given): each round
    samples :data:`RAMP_SECTIONS` - 1 interior durations and keeps the section right of the last
    one that stops the rotor, so the invariant holds and the ``high`` returned keeps it turning.
    Written here, not scipy.optimize's root finders, for two measured reasons: its bracketing
    solvers are scalar (a point's Brent search took 2.5 ms in a Python loop) and
    ``scipy.optimize.elementwise``, the array one, costs a second to import; a round advances
    every point at once, and about twenty reach 1e-12 (4^-20 = 9e-13)."""
    from hydrocreep.errors import LimitError

    low, high = low.copy(), high.copy()
    inner = np.arange(1, RAMP_SECTIONS) / RAMP_SECTIONS
    for _ in range(100):
        (rows,) = np.nonzero(~known & (high - low > RAMP_RTOL * high))
        if rows.size == 0:
            return high
        samples = low[rows, None] + (high[rows] - low[rows])[:, None] * inner
        stops = lowest(rows, samples) <= 0.0
        last = inner.size - 1 - np.argmax(stops[:, ::-1], axis=1)      # the last interior sample that stops
        some, index = stops.any(axis=1), np.arange(rows.size)
        after = np.where(last + 1 < inner.size, samples[index, np.minimum(last + 1, inner.size - 1)], high[rows])
        low[rows] = np.where(some, samples[index, last], low[rows])
        high[rows] = np.where(some, after, samples[:, 0])
    raise LimitError("the shortest safe ramp's search did not converge in 100 rounds")


def _ramp_lowest_pressure(w1: FloatArray, w2: FloatArray, wn: FloatArray, zeta: FloatArray, duration: FloatArray,
                          c_w: FloatArray, c_a: FloatArray, steady_pressure: FloatArray) -> FloatArray:
    """The lowest load pressure [Pa] of the linear response to the ramp down of
    :func:`ramp_lowest_speed` (arrays; ``duration > 0``) from the steady state at
    ``steady_pressure`` P_B1: ``P_B = P_B2 + c_w (omega - omega_2) + c_a omega'`` (Eq. 12 solved,
    ``c_w``, ``c_a`` <= 0, ``P_B2 = P_B1 - c_w (omega_1 - omega_2)``). During the ramp the speed
    falls monotonically, so P_B never goes below P_B1 (docs/derivations.md, section 16); after it
    P_B is a free response about P_B2."""
    w1, w2, wn, zeta, duration, c_w, c_a, steady_pressure = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(x, dtype=float)) for x in (w1, w2, wn, zeta, duration, c_w, c_a, steady_pressure)))
    x0, x1, _ = _ramp_end_state(w1, w2, wn, zeta, duration)
    x2 = -2.0 * zeta * wn * x1 - wn * wn * x0
    pressure_after = steady_pressure - c_w * (w1 - w2)
    return np.minimum(steady_pressure, pressure_after + free_lowest(c_w * x0 + c_a * x1, c_w * x1 + c_a * x2, wn, zeta))


@dataclass(frozen=True)
class RampDownTime:
    """Each point's ``min_ramp_down_time`` (arrays, SI; NaN where ``reason``, one of
    :data:`RAMP_REASONS`, says why): ``time`` [s], the shortest duration T such that every
    linear ramp of the demand from the point's steady state down to its lowest stable flow
    (``to_flow`` [m^3/s]: Q_BL of Eq. 36 at linear fidelity, the exact engine's creep boundary at
    nonlinear; 0 where every flow is stable) lasting T or longer keeps the rotor turning
    (:func:`shortest_safe_ramp`; 0 where a step does not stop it); ``lowest_load_pressure`` [Pa]
    of the ramp of that duration, the test of the closed form's validity for a cavitating load
    (the step's where the time is 0). Where that holds, the running rotor meets neither of the
    exact engine's events (a stop, a cavity), so the value is the engine's as well
    (docs/derivations.md section 16); ``fidelity`` says which lowest stable flow it ramps to."""

    time: FloatArray
    to_flow: FloatArray
    lowest_load_pressure: FloatArray
    reason: NDArray[np.object_]
    fidelity: Fidelity = Fidelity.LINEAR

    def __getitem__(self, index: Any) -> RampDownTime:
        return _points_of(self, index)


def gating_ramps(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                 conditions: OperatingConditions, cavitation: NDArray[np.object_], constant_flow: NDArray[np.bool_],
                 on_engine: bool) -> RampDownTime:
    """Every point's :func:`ramp_down_time` at the gating fidelity: down to the exact engine's
    lowest stable flow where ``on_engine`` (at the constant-flow points the closed form starts,
    :func:`hydrocreep.engines.creep_boundary.with_engine_boundary`), else to Q_BL (Eq. 36)."""
    if not on_engine:
        return ramp_down_time(assessment, transformer, fluid, conditions, cavitation, constant_flow)
    from hydrocreep.engines.creep_boundary import with_engine_boundary
    from hydrocreep.engines.fidelity import STARTING

    starting = np.array([verdict in STARTING for verdict in np.ravel(assessment.verdicts())], dtype=bool)
    rows = np.nonzero(starting & np.asarray(constant_flow, dtype=bool))[0]
    target = with_engine_boundary(assessment, transformer, fluid, conditions, list(cavitation), rows)
    return ramp_down_time(target, transformer, fluid, conditions, cavitation, constant_flow, Fidelity.NONLINEAR)


def ramp_down_time(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                   conditions: OperatingConditions, cavitation: ArrayLike = "cavity",
                   constant_flow: ArrayLike = True, fidelity: Fidelity = Fidelity.LINEAR) -> RampDownTime:
    """:class:`RampDownTime` of every point, for the load's cavitation model per point and
    ``constant_flow`` False for a throttle load (as :func:`step_down_floor`), down to the lowest
    stable flow ``assessment`` holds: the closed form's (``fidelity`` linear), or the exact
    engine's (nonlinear: :func:`hydrocreep.engines.creep_boundary.with_engine_boundary`)."""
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
    reason[~((p.steady_speed > 0.0) & (p.steady_load_pressure > p.floor))] = "not-running"
    reason[~np.broadcast_to(np.asarray(constant_flow, dtype=bool), shape)] = "throttle"
    reason[~(p.damping_ratio > 0.0)] = "unstable"
    step = _step(p, to_flow)
    valid = (reason == "").ravel()
    time.flat[np.nonzero(valid & (p.damping_ratio >= 1.0).ravel())[0]] = 0.0   # no undershoot: a step keeps it turning
    lowest_pressure.flat[np.nonzero(valid)[0]] = step.lowest_load_pressure.ravel()[valid]
    (under,) = np.nonzero(valid & (p.damping_ratio < 1.0).ravel())
    w1, w2, wn, zeta = (np.ravel(x)[under] for x in (p.steady_speed, final_speed, p.natural_frequency, p.damping_ratio))
    shortest = shortest_safe_ramp(w1, w2, wn, zeta)
    time.flat[under] = shortest
    ramps = shortest > 0.0
    if ramps.any():
        c_w, c_a, P_B1 = (np.ravel(x)[under][ramps] for x in (p.pressure_per_speed, p.pressure_per_rate,
                                                               p.steady_load_pressure))
        lowest_pressure.flat[under[ramps]] = _ramp_lowest_pressure(w1[ramps], w2[ramps], wn[ramps], zeta[ramps],
                                                                   shortest[ramps], c_w, c_a, P_B1)
    reason[held & (reason == "") & ~(lowest_pressure >= p.floor)] = "cavitates"
    time[reason != ""] = np.nan
    return RampDownTime(time, to_flow, lowest_pressure, reason, fidelity)

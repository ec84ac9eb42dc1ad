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
from hydrocreep.model.assessment import VERDICTS, CreepAssessment, Verdict
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, field_names
from hydrocreep.model.modes import Cavitation, Fidelity

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

    from hydrocreep.engines.searches import Staged

__all__ = [
    "ENGINE_TOLERANCE",
    "FLOOR_REASONS",
    "MAX_HORIZON_PERIODS",
    "StepDownFloor",
    "StepDownGate",
    "StepResponse",
    "engine_floors",
    "engine_step_down_floor",
    "engine_step_down_floors",
    "engine_stops_after_step",
    "floor_search",
    "gating_floors",
    "parse_load_step",
    "point_reasons",
    "step_down_floor",
    "step_down_gate",
    "step_response",
    "undershoot_factor",
]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * np.pi

#: Why a point has no step-down floor (its value is NaN): ``no-breakaway`` (the supply cannot break
#: the rotor away, Eq. 14: it never runs), ``invalid-friction`` (T_c >= T_s: the friction data
#: contradict each other, verdict ``invalid-friction``), ``unstable`` (zeta <= 0, no steady
#: running), ``throttle`` (the closed form is for a constant-flow load), ``not-running`` (no positive steady speed or load pressure at the point itself),
#: ``cavitates`` (the linear response from the step to the floor takes P_B below 0, where the
#: load's cavitation model, not the closed form, decides). ``""``: the floor is valid.
FLOOR_REASONS = ("", "no-breakaway", "invalid-friction", "unstable", "throttle", "not-running", "cavitates")


def undershoot_factor(zeta: ArrayLike) -> FloatArray:
    """``M = exp(-pi zeta / sqrt(1 - zeta^2))`` [-], the first trough of a step response over
    its step (0 for zeta >= 1, NaN for zeta <= 0).

    Parameters
    ----------
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    M : FloatArray
        first trough over the step, [-]; of the shape of ``zeta``
    """
    z = np.asarray(zeta, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = np.exp(-np.pi * z / np.sqrt((1.0 - z) * (1.0 + z)))
    return np.where(z >= 1.0, 0.0, np.where(z > 0.0, factor, np.nan))


_INVALID_FRICTION, _NO_BREAKAWAY = VERDICTS.index(Verdict.INVALID_FRICTION), VERDICTS.index(Verdict.NO_BREAKAWAY)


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
    #: the closed form's verdict code (:data:`~hydrocreep.model.assessment.VERDICTS`): where the
    #: friction data contradict each other, or the supply cannot break the rotor away, it never runs
    verdict_code: NDArray[np.int8]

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
            speed_per_flow=dynamics.speed_per_flow(a, b, C_f, C_d, C_s),
            pressure_per_speed=-C_d * mu * (a + b) / denominator,
            pressure_per_rate=-TWO_PI * J / denominator,
            floor=np.broadcast_to(back_pressure.cavitation_floor(conditions), shape),
            verdict_code=np.broadcast_to(assessment.verdict_code, shape),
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
        """Whether each point's rotor stops after the step (its lowest speed at or below 0)."""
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
    demand to ``new_flow`` [m^3/s] (at most the point's flow).

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at the points
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    new_flow
        the demand after the step, [m^3/s]

    Returns
    -------
    response : StepResponse
        each point's lowest speed [rad/s] and load pressure [Pa] after the step
    """
    p = _Point.of(assessment, transformer, fluid, conditions)
    return _step(p, np.broadcast_to(np.asarray(new_flow, dtype=float), p.a.shape))


# any per-point result whose array fields are indexed together (a step-down floor, a ramp-down time)
_Indexed = TypeVar("_Indexed", bound="DataclassInstance")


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
    reason = np.full(p.a.shape, "", dtype=object)
    held = np.broadcast_to(np.asarray(cavitation, dtype=object), p.a.shape) != "ignore"
    reason[held & ~(response.lowest_load_pressure >= p.floor)] = "cavitates"
    point_reasons(p, constant_flow, reason)
    return reason


def point_reasons(p: _Point, constant_flow: ArrayLike, reason: NDArray[np.object_]) -> None:
    """In place, over ``reason``: why a point has no load change to judge whatever the change
    (FLOOR_REASONS: no running to step or ramp from, a throttle, no stable running, friction
    data that contradict each other, a rotor the supply cannot break away), the most basic
    winning, as the verdict's (a point with no breakaway is ``no-breakaway``).

    Parameters
    ----------
    p
        _Point, the points' constants (SI)
    constant_flow
        whether the load is a flow demand (False: a throttle), one or one a point
    reason
        each point's reason so far, written over where one of these holds
    """
    reason[~((p.steady_speed > 0.0) & (p.steady_load_pressure > p.floor))] = "not-running"
    reason[~np.broadcast_to(np.asarray(constant_flow, dtype=bool), p.a.shape)] = "throttle"
    reason[~(p.damping_ratio > 0.0)] = "unstable"
    reason[p.verdict_code == _INVALID_FRICTION] = "invalid-friction"
    reason[p.verdict_code == _NO_BREAKAWAY] = "no-breakaway"


def step_down_floor(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                    conditions: OperatingConditions, cavitation: ArrayLike = "cavity",
                    constant_flow: ArrayLike = True) -> StepDownFloor:
    """The step-down floor of every point (module docstring), for the load's cavitation model
    per point (``ignore``, ``clamp`` or ``cavity``); ``constant_flow`` False marks a throttle
    load, for which the closed form does not hold.

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at the points
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        the load's cavitation model, one or one a point
    constant_flow
        whether the load is a flow demand (False: a throttle), one or one a point

    Returns
    -------
    floor : StepDownFloor
        each point's step-down floor [m^3/s] or the reason it has none
    """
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
        """Whether each point was judged and its rotor keeps turning after the step."""
        return np.asarray((self.reason == "") & ~self.stops, dtype=bool)

    def __getitem__(self, index: Any) -> StepDownGate:
        return StepDownGate(self.fraction, self.lowest_speed[index], self.reason[index], self.stops[index],
                            self.fidelity)

    def on_engine(self, systems: Any, simulate: NDArray[np.bool_], cavitation: Any) -> StepDownGate:
        """The same steps decided by the exact engine for the points ``simulate`` marks
        (``systems``: every point's :class:`~hydrocreep.engines.exact_batch.SlideSystems`; the
        others keep the closed form's reason).

        Parameters
        ----------
        systems
            SlideSystems, every point's constants (SI)
        simulate
            which points the engine decides
        cavitation
            the load's cavitation model of each point

        Returns
        -------
        gate : StepDownGate
            the same steps with the engine's lowest speeds [rad/s] at ``simulate``
        """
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
    load flow at linear fidelity (the first trough of section 13 above 0).

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at the points
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    fraction
        the demand after the step over the point's load flow, [-]
    cavitation
        the load's cavitation model, one or one a point
    constant_flow
        whether the load is a flow demand (False: a throttle), one or one a point

    Returns
    -------
    gate : StepDownGate
        whether each point survives the step
    """
    p = _Point.of(assessment, transformer, fluid, conditions)
    response = _step(p, p.load_flow * fraction)
    reason = _reasons(p, response, cavitation, constant_flow)
    return StepDownGate(fraction, np.where(reason == "", response.lowest_speed, np.nan), reason,
                        np.asarray(response.lowest_speed <= 0.0, dtype=bool))




def parse_load_step(text: str, option: str = "--step") -> tuple[float, float, float]:
    """``"0.5 s: 20 L/min"`` (a step) or ``"1 s: 30 L/min over 0.2 s"`` (a linear ramp from the
    demand then to 30 L/min, starting at 1 s) as (time [s], load flow [m^3/s], ramp time [s],
    0 for a step), read with the spec's unit layer; an :class:`~hydrocreep.errors.InputError`
    naming ``option`` and the text otherwise.

    Parameters
    ----------
    text
        the step as the user wrote it
    option
        the option it was given to, for the message

    Returns
    -------
    time : float
        when the change starts, [s]
    flow : float
        the new load flow, [m^3/s]
    ramp : float
        the ramp time, [s]; 0 for a step
    """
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
    step of the demand to ``flow`` [m^3/s] (with the load's cavitation model).

    Parameters
    ----------
    system
        SlideSystem, the point's constants (SI)
    flow
        the demand after the step, [m^3/s]
    cavitation
        the load's cavitation model

    Returns
    -------
    stops : bool
        whether the rotor stops
    """
    from hydrocreep.engines.exact_batch import SlideSystems, cavitation_codes

    stops = _StepStops(SlideSystems.of([system]), cavitation_codes(cavitation, 1))
    return bool(stops(np.zeros(1, dtype=np.intp), np.array([flow]))[0])


class _StepStops:
    """Whether each of many points (:class:`~hydrocreep.engines.exact_batch.SlideSystems`), running
    steadily at its load flow (Eq. 17, and Eq. 12 at omega' = 0), stops after a step of the
    demand: ``stops(points, flows)``, all on the exact engine at once."""

    def __init__(self, systems: Any, codes: NDArray[np.intp]) -> None:
        self.systems, self.codes = systems, codes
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
        """Whether each stops."""
        from hydrocreep.engines.exact_batch import stops_within

        stepped = self.systems.take(points, load_flow=flows)
        return stops_within(stepped, self.speed[points], self.pressure[points], self.horizon[points], self.codes[points])


def engine_step_down_floor(system: Any, cavitation: Cavitation) -> float:
    """The step-down floor on the exact engine [m^3/s] of one point
    (:class:`hydrocreep.engines.exact.SlideSystem`, :func:`engine_step_down_floors`).

    Parameters
    ----------
    system
        SlideSystem, the point's constants (SI)
    cavitation
        the load's cavitation model

    Returns
    -------
    floor : float
        the step-down floor, [m^3/s]
    """
    from hydrocreep.engines.exact_batch import SlideSystems, cavitation_codes

    return float(engine_step_down_floors(SlideSystems.of([system]), cavitation_codes(cavitation, 1))[0])


def engine_step_down_floors(systems: Any, codes: NDArray[np.intp]) -> FloatArray:
    """:func:`engine_step_down_floors_staged` run on its own.

    Parameters
    ----------
    systems
        SlideSystems, every point's constants (SI)
    codes
        each point's cavitation model, as a code of :func:`~hydrocreep.engines.exact_batch.cavitation_codes`

    Returns
    -------
    floors : FloatArray
        each point's step-down floor, [m^3/s], shape (points,)
    """
    from hydrocreep.engines.searches import engine_answer, run_alone

    found: FloatArray = run_alone(engine_step_down_floors_staged(systems, codes), engine_answer)
    return found


def engine_step_down_floors_staged(systems: Any, codes: NDArray[np.intp]) -> Staged[FloatArray]:
    """The step-down floor on the exact engine [m^3/s] of each point
    (:class:`hydrocreep.engines.exact_batch.SlideSystems`, ``codes`` its cavitation model): the
    lowest flow a step to which does not stop the rotor, between no flow and the point's flow,
    located to :data:`ENGINE_TOLERANCE` of it (:func:`floor_search`), taking the stop to be
    monotone in the flow (a larger step undershoots further). A flow known not to stop the rotor
    is reported. Every point's search advances at once, one stage
    (:data:`~hydrocreep.engines.searches.Staged`), to share its rounds with other searches.

    Parameters
    ----------
    systems
        SlideSystems, every point's constants (SI)
    codes
        each point's cavitation model, as a code of :func:`~hydrocreep.engines.exact_batch.cavitation_codes`

    Yields
    ------
    stage : Stage
        every point's search; sent their results

    Returns
    -------
    floors : Staged[FloatArray]
        each point's step-down floor, [m^3/s], shape (points,)
    """
    from hydrocreep.engines.searches import Stage

    stops = _StepStops(systems, codes)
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
    method on the measure where one was sent, else by bisection.

    Parameters
    ----------
    flow
        the point's load flow, [m^3/s]
    steady_speed
        omega_0 at that flow (Eq. 17), [rad/s]
    rtol
        tolerance of the floor, relative to ``flow``, [-]

    Yields
    ------
    flow : float
        a demand to step to, [m^3/s]

    Receives
    --------
    stops
        whether the rotor stops after the step (bool), or the engine's signed least speed, [rad/s]

    Returns
    -------
    floor : Any
        the least flow known not to stop the rotor, [m^3/s]
    """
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
        yield from bracket.paired(float, float, 0.25 * width, narrow)
    while not narrow():
        yield from bracket.probe(0.5 * (bracket.low + bracket.high))
    return bracket.high


def gating_floors(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                  conditions: OperatingConditions, cavitation: NDArray[np.object_], constant_flow: NDArray[np.bool_],
                  on_engine: bool) -> tuple[StepDownFloor, Any, NDArray[np.bool_]]:
    """:func:`gating_floors_staged` run on its own.

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at the points
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        each point's cavitation model of the load
    constant_flow
        whether each point's load is a flow demand (False: a throttle)
    on_engine
        whether the exact engine decides (nonlinear fidelity)

    Returns
    -------
    floor : StepDownFloor
        each point's step-down floor [m^3/s]
    systems : Any
        SlideSystems of every point (SI), or None unless ``on_engine``
    simulate : NDArray[np.bool_]
        which points the engine runs (bool), shape (points,)
    """
    from hydrocreep.engines.searches import engine_answer, run_alone

    return run_alone(gating_floors_staged(assessment, transformer, fluid, conditions, cavitation, constant_flow, on_engine),
                     engine_answer)


def gating_floors_staged(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                         conditions: OperatingConditions, cavitation: NDArray[np.object_],
                         constant_flow: NDArray[np.bool_],
                         on_engine: bool) -> Staged[tuple[StepDownFloor, Any, NDArray[np.bool_]]]:
    """Every point's step-down floor at the gating fidelity: the closed form's
    (:func:`step_down_floor`), recomputed on the exact engine where ``on_engine`` (nonlinear
    fidelity) at the points that can step at all (:func:`engine_floors`). Also every point's
    :class:`~hydrocreep.engines.exact_batch.SlideSystems` (None unless ``on_engine``) and the
    points the engine runs, for the gate's step (:meth:`StepDownGate.on_engine`). Its engine
    searches are one stage (:data:`~hydrocreep.engines.searches.Staged`).

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at the points
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        each point's cavitation model of the load
    constant_flow
        whether each point's load is a flow demand (False: a throttle)
    on_engine
        whether the exact engine decides (nonlinear fidelity)

    Yields
    ------
    stage : Stage
        the engine's searches (none unless ``on_engine``); sent their results

    Returns
    -------
    floor : StepDownFloor, each point's step-down floor [m^3/s]
    systems : SlideSystems of every point (SI), or None unless ``on_engine``
    simulate : which points the engine runs (bool), shape (points,)
    """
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
    marks the points to run, the others keep the closed form's reason).

    Parameters
    ----------
    linear
        StepDownFloor, the closed form's floors [m^3/s]
    systems
        SlideSystems, every point's constants (SI)
    simulate
        which points the engine runs
    cavitation
        the load's cavitation model of each point

    Yields
    ------
    stage : Stage
        the searches of the points ``simulate``; sent their results

    Returns
    -------
    floor : Staged[StepDownFloor]
        StepDownFloor, with the engine's floors [m^3/s] at ``simulate``
    """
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


def _free(t: FloatArray, x0: FloatArray, x1: FloatArray, wn: FloatArray, zeta: FloatArray) -> FloatArray:
    """The free response of Eq. 18 at ``t`` [s] with ``x(0) = x0``, ``x'(0) = x1`` (arrays)."""
    E_C, E_S = dynamics.free_response_basis(t, wn, zeta)
    return x0 * E_C + (x1 + zeta * wn * x0) * E_S


def free_lowest(x0: ArrayLike, x1: ArrayLike, wn: ArrayLike, zeta: ArrayLike) -> FloatArray:
    """The lowest value over t >= 0 of a free response of Eq. 18 with ``x(0) = x0``,
    ``x'(0) = x1`` (arrays): the least of x0 and its first two extrema (its extrema alternate in
    sign and shrink, docs/derivations.md section 13).

    Parameters
    ----------
    x0
        x(0), in the response's unit
    x1
        x'(0), in the response's unit per second
    wn
        omega_n (Eq. 15), [rad/s]
    zeta
        damping ratio (Eq. 16), [-]

    Returns
    -------
    lowest : FloatArray
        the lowest value over t >= 0, in the response's unit; of the broadcast shape
    """
    x0, x1, wn, zeta = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (x0, x1, wn, zeta)))
    x2 = -2.0 * zeta * wn * x1 - wn * wn * x0
    first, spacing = dynamics.first_free_zero(x1, x2, wn, zeta)
    times = np.stack([first, first + spacing]).reshape((2, *x0.shape))
    finite = np.isfinite(times)
    extrema = np.where(finite, _free(np.where(finite, times, 0.0), x0, x1, wn, zeta), np.inf)
    return cast(FloatArray, np.minimum(x0, extrema.min(axis=0)))

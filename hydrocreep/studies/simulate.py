"""``hydrocreep simulate``: the time response of an operating point and what it shows.

Three models (``model``):

- ``linear``: the closed-form speed of Eq. 18 from the start state (the paper's theory curve,
  corrected Eq. 20-22), valid until the first stop; past it the curve is the linear model's
  continuation, with negative speeds;
- ``stick-slip``: the stick-slip system with static friction (:mod:`hydrocreep.engines.exact`, exact),
  or integrated numerically (:mod:`hydrocreep.engines.numerical`) with a Stribeck friction or a throttle;
- ``piston``: the stick-slip model with the N pistons resolved (:mod:`hydrocreep.engines.numerical`).

The summary follows python-control's ``step_info`` conventions where they apply, in SI: overshoot
as a fraction of the steady speed (``step_info`` gives percent), settling time to a 2% band; quantities that do not apply are NaN
(null in JSON).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from hydrocreep.engines.exact import (
    SLIDE,
    STICK,
    Phase,
    ResponseSignal,
    Simulation,
    SimulationNote,
    SlideSystem,
    simulate_stick_slip,
)
from hydrocreep.engines.phase_limits import MAX_PERIODS_EXACT
from hydrocreep.engines.response_metrics import SETTLING_BAND, ResponseMetrics, response_metrics
from hydrocreep.engines.trace import TRACE_CHUNK, TraceResult, TraceSamples, trace_chunks
from hydrocreep.errors import ArgumentError, InputError, LimitError
from hydrocreep.model import dynamics
from hydrocreep.model.assessment import Verdict, assess_points
from hydrocreep.model.design import Fluid, OperatingConditions
from hydrocreep.model.modes import CAVITATION_MODES, MODELS, Cavitation, FrictionLaw, LoadModel, Model, mode
from hydrocreep.specfile.models import DesignSpec
from hydrocreep.specfile.problems import no_point_message
from hydrocreep.studies.rig import MeasuredSupply
from hydrocreep.studies.supply import SupplyStart, checked_supply, engine_supply, read_supply_option, supply_start

__all__ = ["CAVITATION_MODES", "MODELS", "SimulationNote", "SimulationRun", "SimulationSummary", "needs_numerical_engine", "run_simulation", "step_metrics"]

#: How far a measured supply's last pressure may lie from the point's supply pressure, relative,
#: before the run says so: a rig's gauge and its set pressure agree to a few per cent.
_SUPPLY_AGREES = 0.05

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi

# Samples per damped period in the trace (and for the metrics of numerical runs).
_SAMPLES_PER_PERIOD = 400
#: Most samples in a trace (about 64 MB of arrays).
MAX_SAMPLES = 2_000_001
#: Longest simulation on the numerical engine, in natural periods 2 pi/omega_n of the point: its
#: work grows with its steps (about 2 s of computing per simulated second of the piston model);
#: the exact engine's is :data:`~hydrocreep.engines.phase_limits.MAX_PERIODS_EXACT`.
MAX_PERIODS_NUMERICAL = 500


@dataclass
class SimulationSummary:
    """What the response shows, SI units; NaN where a quantity does not apply."""

    model: Model
    cavitation: Cavitation
    duration: float
    steady_speed: float
    peak_speed: float
    overshoot: float           # fraction of the steady speed (0.25: 25 % above it)
    peak_time: float
    settling_time: float       # last exit from the 2% band; NaN if it creeps or has not settled
    stops: int
    creep_period: float
    stick_fraction: float
    mean_speed: float
    pressure_swing: float
    min_load_pressure: float
    clamped_time: float        # time with P_B held at 0, clamp or cavity [s]
    verdict: Verdict               # creeps, stable, no-breakaway
    judge_verdict: Verdict
    agrees_with_judge: bool
    warnings: list[SimulationNote] = field(default_factory=list)
    start_angle: float = math.nan  # rotor angle at breakaway [rad], piston model only
    largest_cavity_volume: float = 0.0   # the largest void the load drew (cavity model) [m^3]
    cavity_refill_time: float = math.nan  # when that void refilled [s]; inf: not in the window
    #: the run started from the steady state at the point's flow (not at breakaway)
    steady_start: bool = False
    #: per load change: (time [s], new load flow [m^3/s], lowest speed after it [rad/s], stops it
    #: caused, ramp time [s], 0 for a step)
    load_changes: list[tuple[float, float, float, int, float]] = field(default_factory=list)
    #: the measured supply the run was driven by (``--supply-trace``) and its breakaway; None:
    #: the point's constant P_A, stepped at t = 0
    supply: SupplyStart | None = None


@dataclass
class SimulationRun:
    """A simulated response: the summary, and the trace (:class:`~hydrocreep.engines.trace.TraceResult`,
    sampled at ``time`` [s]). The exact engine's samples are made when first asked for
    (``samples`` is then a :class:`~hydrocreep.engines.trace.TraceSamples`), and
    :meth:`trace_chunks` gives them a part at a time to a writer without holding them all."""

    point: str
    summary: SimulationSummary
    samples: TraceResult | TraceSamples
    #: the design's name (the spec's ``name``), for a title
    design: str = ""

    @functools.cached_property
    def trace(self) -> TraceResult:
        """The whole trace, SI (made from the exact engine's deferred samples when first asked for)."""
        return self.samples.whole() if isinstance(self.samples, TraceSamples) else self.samples

    def trace_chunks(self, size: int = TRACE_CHUNK) -> Iterator[TraceResult]:
        """The trace a part of at most ``size`` samples at a time, in time order.

        Parameters
        ----------
        size
            the most samples in a part, [-]

        Returns
        -------
        parts : Iterator[TraceResult]
            iterator of TraceResult, the trace's parts in time order, SI
        """
        if isinstance(self.samples, TraceSamples) and "trace" not in self.__dict__:
            return self.samples.chunks(size)
        return trace_chunks(self.trace, size)

    def column_chunks(self, name: str, size: int = TRACE_CHUNK) -> Iterator[NDArray[Any]]:
        """One column of the trace (``time``, ``phase`` or a state's name) a part of at most
        ``size`` samples at a time, in time order, made alone where the engine can: a writer of
        the columns one after the other holds neither the trace nor the other columns.

        Parameters
        ----------
        name
            the column: ``time``, ``phase`` or a state's name (``speed``, ``load_pressure``, ...)
        size
            the most samples in a part, [-]

        Returns
        -------
        parts : Iterator[NDArray[Any]]
            iterator of arrays, the column's parts in time order, in its SI unit
        """
        if isinstance(self.samples, TraceSamples) and "trace" not in self.__dict__:
            return self.samples.column_chunks(name, size)
        return (part.column(name) for part in trace_chunks(self.trace, size))

    @property
    def time(self) -> FloatArray:
        """t [s] of each sample."""
        return self.trace.time

    @property
    def speed(self) -> FloatArray:
        """omega [rad/s]."""
        return self.trace.speed

    @property
    def pressure(self) -> FloatArray:
        """P_B [Pa]."""
        return self.trace.load_pressure

    @property
    def state(self) -> NDArray[np.object_]:
        """The phase of each sample."""
        return self.trace.phase

    @property
    def cavity_volume(self) -> FloatArray:
        """The void the load drew, V_c [m^3] (0 outside a cavity)."""
        return self.trace.cavity_volume


def step_metrics(time: FloatArray, speed: FloatArray, steady: float) -> tuple[float, float, float, float]:
    """(peak speed, overshoot [fraction of the steady speed], peak time, 2% settling time) of a
    sampled response.

    Parameters
    ----------
    time
        the samples' times, [s]
    speed
        the rotor speed at the samples, [rad/s]
    steady
        the speed the response settles to, [rad/s]

    Returns
    -------
    peak_speed : float
        the largest sampled speed, [rad/s]
    overshoot : float
        the peak's excess over ``steady``, a fraction of it, [-] (:func:`overshoot`)
    peak_time : float
        when the largest speed is sampled, [s]
    settling_time : float
        the last entry into the 2 % band about ``steady``, [s]; 0 if never outside it,
        NaN if still outside at the last sample
    """
    index = int(np.argmax(speed))
    peak = float(speed[index])
    outside = np.nonzero(np.abs(speed - steady) > SETTLING_BAND * abs(steady))[0]
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == speed.size - 1:
        settling = math.nan
    else:
        settling = float(time[outside[-1] + 1])
    return peak, overshoot(peak, steady), float(time[index]), settling


def overshoot(peak: float, steady: float) -> float:
    """The peak speed's excess over the steady speed, as a fraction of it; NaN where the rotor
    settles at rest (a throttle-loaded rotor that stalled: no fraction of 0 rad/s).

    Parameters
    ----------
    peak
        the peak speed, [rad/s]
    steady
        the steady speed, [rad/s]

    Returns
    -------
    overshoot : float
        ``(peak - steady) / steady``, [-]; NaN where ``steady`` is 0
    """
    return (peak - steady) / steady if steady != 0.0 else math.nan


class _Outcome(NamedTuple):
    """One engine's response: its trace at the asked times, the summary's quantities (from the
    engine's own solution, not the trace) and the speed it settles to [rad/s]."""

    trace: TraceResult | TraceSamples
    metrics: ResponseMetrics
    steady: float
    #: when the rotor broke away [s]: 0 (the start is the breakaway) but under a measured supply
    breakaway_time: float = 0.0

    @property
    def findings(self) -> TraceResult:
        """What the engine found (stops, cavities, load changes), with or without the samples."""
        return self.trace.findings if isinstance(self.trace, TraceSamples) else self.trace


@dataclass(frozen=True)
class _Request:
    """What a run asks of its engine (SI)."""

    spec: DesignSpec
    model: Model
    system: SlideSystem
    duration: float
    times: FloatArray
    cavitation: Cavitation
    progress: Callable[[float], object] | None = None
    swash_angle: float = 0.0
    start_angle: float | None = None
    worst_of: tuple[Any, Any, Any] | None = None   # the design inputs, to search the worst start angle
    steady_start: bool = False
    load_steps: tuple[tuple[float, float, float], ...] = ()   # (time [s], flow [m^3/s], ramp time [s])
    supply: MeasuredSupply | None = None   # P_A(t) of a run, the rotor at rest at t = 0
    driven: tuple[Any, float] | None = None   # its P_A(t) and P_B at rest relative to the tank (engine_supply)
    from_rest: bool = False   # the spec's first-order supply: the rotor at rest at t = 0 under a rising P_A


def _rising_supply(spec: DesignSpec, engine: Model, system: SlideSystem, steady_start: bool,
                   steps: tuple[tuple[float, float, float], ...], angled: bool) -> SlideSystem:
    """The point under the spec's first-order supply (``supply.time_constant``), P_A rising from
    the tank's pressure: the exact engine's, from rest; the runs it does not model are refused."""
    assert spec.supply is not None
    if engine != Model.STICK_SLIP or needs_numerical_engine(spec, engine) or angled:
        raise ArgumentError("model", f"the spec's supply.time_constant is simulated by the exact engine (--model "
                            f"stick-slip, the averaged friction of Eq. 4): not with --model {engine.value}, the "
                            "spec's simulation.friction, or a start angle")
    if steady_start or steps:
        raise ArgumentError("steady_start" if steady_start else "load_steps", "the spec's supply.time_constant "
                            "starts the machine at rest: not with --from-steady or load changes")
    return dataclasses.replace(system, supply_lag=system.supply_pressure, supply_rate=1.0 / spec.supply.time_constant)


def _linear_response(request: _Request) -> _Outcome:
    """The closed form of Eq. 18 from the start state, continued past a stop (negative speeds)."""
    system, duration, times = request.system, request.duration, request.times
    wn, zeta, w0 = system.natural_frequency, system.damping_ratio, system.steady_speed
    impulse = system.impulse_torque / system.rotor_inertia
    speed = dynamics.sliding_speed(times, wn, zeta, w0, impulse)
    pressure = system.pressure_for(speed, dynamics.sliding_acceleration(times, wn, zeta, w0, impulse))
    state = np.where(speed > 0, SLIDE, "reversed").astype(object)
    crossing = ResponseSignal(w0, -w0, impulse, wn, zeta).first_downward_crossing(max(duration, 1e-12))
    stops = [crossing] if crossing is not None else []
    one_slide = Simulation(system, duration, Cavitation.IGNORE, [Phase(SLIDE, 0.0, math.inf, 0.0, system.start_pressure, system)], [])
    metrics = response_metrics(one_slide, w0)
    if stops:
        metrics = dataclasses.replace(metrics, settling_time=math.nan, settled_beyond_window=False)
    trace = TraceResult("linear", times, {"speed": speed, "load_pressure": pressure}, state, stops)
    return _Outcome(trace, metrics, w0)


def _exact_response(request: _Request, warnings: list[SimulationNote]) -> _Outcome:
    """The exact engine's response (:mod:`hydrocreep.engines.response_metrics`)."""
    simulation = simulate_stick_slip(request.system, request.duration, request.cavitation,
                                     steady_start=request.steady_start, load_steps=request.load_steps,
                                     from_rest=request.from_rest)
    warnings += simulation.warnings
    w0 = simulation.system.steady_speed
    if request.from_rest:
        breakaway = simulation.breakaway_time
        warnings.append(SimulationNote("first-order-supply", (("time_constant", 1.0 / request.system.supply_rate),
                                                              ("breakaway_time", breakaway))))
        return _Outcome(simulation.deferred_trace(request.times), response_metrics(simulation, w0), w0, breakaway)
    return _Outcome(simulation.deferred_trace(request.times), response_metrics(simulation, w0), w0)


def _numerical_models(spec: DesignSpec, model: Model, swash_angle: float) -> tuple[Any, Any, Any]:
    """(friction, load, piston layout or None) of the numerical engine, from the spec."""
    from hydrocreep.engines.numerical import Friction, Load, PistonLayout

    options = spec.simulation
    law = FrictionLaw(options.friction.model)
    friction = Friction(law, options.friction.stribeck_speed or 1.0, options.friction.exponent)
    if spec.load.type == "throttle":  # the declared load
        load = Load(LoadModel.THROTTLE, spec.load.throttle_coefficient)
    else:
        kind = LoadModel(options.load.model)
        load = Load(kind, options.load.throttle_coefficient if kind == LoadModel.THROTTLE else 0.0)
    layout = None
    if model == "piston":
        t = spec.transformer
        layout = PistonLayout(t.pistons, math.pi * t.piston_diameter**2 / 4, t.pitch_radius * math.tan(t.swash_inclination),
                              t.port_wrap_angles.A, t.port_wrap_angles.B, t.port_wrap_angles.T, swash_angle)
    return friction, load, layout


def _numerical_response(request: _Request, warnings: list[SimulationNote]) -> _Outcome:
    """The numerical engine's response (pistons, Stribeck friction, a throttle): its metrics from
    the engine's own solution points (a grid fixed by the natural period, whatever ``times``)."""
    from hydrocreep.engines.numerical import simulate_numerically

    r, system = request, request.system
    friction, load, layout = _numerical_models(r.spec, r.model, r.swash_angle)
    start_angle = r.start_angle
    if r.worst_of is not None:
        from hydrocreep.engines.fidelity import worst_angle as search

        start_angle, _, _ = search(*r.worst_of, cavitation=r.cavitation)
    supply, rest = (None, 0.0) if r.driven is None else r.driven
    result = simulate_numerically(system, r.duration, layout=layout, friction=friction, load=load,
                                  cavitation=r.cavitation, progress=r.progress, start_angle=start_angle,
                                  load_changes=list(r.load_steps),
                                  steady_start=r.steady_start, supply=supply, rest_pressure=rest)
    order = np.argsort(result.time, kind="stable")
    engine_time, engine_speed = result.time[order], result.speed[order]
    count = engine_time.size
    steady = system.steady_speed if load.model == "flow" else float(np.mean(engine_speed[-max(count // 20, 1):]))
    metrics = _sampled_metrics(engine_time, engine_speed, result.pressure[order], result.state[order],
                               result.stop_times, result.restart_times, steady, r.duration,
                               0.0 if math.isnan(result.breakaway_time) else result.breakaway_time)
    if result.stalled is not None:
        code = "stalled" if load.model == "flow" else "throttle-stalled"
        warnings.append(SimulationNote(code, (("time", result.stalled[0]),
                                              ("angle", math.degrees(result.stalled[1]) % 360.0))))
    return _Outcome(result.trace_result(start_angle).resampled(r.times), metrics, steady, result.breakaway_time)


def _sampled_metrics(time: FloatArray, speed: FloatArray, pressure: FloatArray, state: NDArray[np.object_],
                     stop_times: list[float], restart_times: list[float], steady: float,
                     duration: float, start: float = 0.0) -> ResponseMetrics:
    """The summary quantities of a numerical run, over the engine's own solution points; its
    first creep cycle starts at the breakaway, at ``start`` [s] (later than 0 under a measured
    supply)."""
    stopped = [t for t in stop_times if t <= duration]
    # a creeping run repeats its first cycle: the peak from the first slide
    first = time <= stopped[0] if stopped else np.ones(time.shape, dtype=bool)
    peak, _, peak_time, settling = step_metrics(time[first], speed[first], steady)
    if stopped:
        settling = math.nan
    if restart_times:
        period = float(np.mean(np.diff([start, *restart_times])))
        cycle = (time >= start) & (time <= start + period)
        stick = float(np.trapezoid((state[cycle] == STICK).astype(float), time[cycle]) / period)
        mean_speed = float(np.trapezoid(speed[cycle], time[cycle]) / period)
        swing = float(np.ptp(pressure[cycle]))
    else:
        period = math.nan
        stick = float(np.trapezoid((state == STICK).astype(float), time) / duration)
        mean_speed = float(np.trapezoid(speed, time) / duration)
        swing = float(np.ptp(pressure))
    return ResponseMetrics(peak, peak_time, settling, mean_speed, float(np.min(pressure)), swing, stick, period,
                           settled_beyond_window=bool(math.isnan(settling) and not stopped))


def _check_duration(duration: float, period: float, numerical: bool) -> None:
    """Refuse, before any work, a duration beyond the engine's limit in natural periods."""
    limit = MAX_PERIODS_NUMERICAL if numerical else MAX_PERIODS_EXACT
    if not duration > 0:
        raise InputError(f"the duration must be positive, got {duration:.6g} s")
    if not math.isfinite(duration) or duration > limit * period:
        engine = "the numerical engine (piston model, Stribeck friction, throttle load)" if numerical else \
            "the exact engine"
        raise LimitError(
            f"a duration of {duration:.6g} s is {duration / period:.3g} natural periods of this point "
            f"({period * 1e3:.4g} ms each); {engine} simulates at most {limit:,} periods "
            f"({limit * period:.6g} s here)")


def needs_numerical_engine(spec: DesignSpec, model: Model) -> bool:
    """Whether the run has no closed form: the piston model, a Stribeck friction or a throttle.

    Parameters
    ----------
    spec
        DesignSpec, the validated spec (its ``simulation`` options and ``load``)
    model
        Model, the start-up model asked for

    Returns
    -------
    numerical : bool
        whether the numerical engine (:mod:`hydrocreep.engines.numerical`) must run it
    """
    options = spec.simulation
    return (model == "piston" or options.friction.model != "coulomb" or options.load.model != "flow"
            or spec.load.type == "throttle")


def _checked_cavitation(spec: DesignSpec, model: Model, cavitation: Cavitation | str | None,
                        start_angle: float | None, worst_angle: bool, samples: int | None) -> Cavitation:
    """The run's cavitation model (the spec's load's by default), after the options are checked."""
    if (start_angle is not None or worst_angle) and model != Model.PISTON:
        raise InputError("a start angle needs the piston model (--model piston)")
    if start_angle is not None and worst_angle:
        raise InputError("give a start angle or ask for the worst one, not both")
    chosen = spec.load.cavitation_model if cavitation is None else mode(Cavitation, cavitation, "cavitation")
    if samples is not None and not 2 <= samples <= MAX_SAMPLES:
        raise LimitError(f"a trace takes 2 to {MAX_SAMPLES:,} samples; asked for {samples:,}")
    return chosen


def _trusted_point(loaded: Any, point: str | None) -> tuple[int, Any, tuple[Any, Fluid, OperatingConditions], Any]:
    """(index, the point's spec, its design inputs, its closed-form assessment) of the named
    point (default: the first); a point judge cannot trust (an overflow, a steady speed no
    machine reaches) is refused at its line."""
    from hydrocreep.specfile.problems import SpecError
    from hydrocreep.specfile.trust import assessment_problems

    spec = loaded.spec
    names = [p.name for p in spec.operating_points]
    if point is not None and point not in names:
        raise InputError(no_point_message(point, list(names)))
    index = names.index(point) if point else 0
    chosen = spec.operating_points[index]
    inputs = spec.point_inputs(index)
    judged = assess_points(*_as_judged(spec, index, inputs))
    problems = assessment_problems(loaded, judged, [index])
    if problems:
        raise SpecError(problems)
    return index, chosen, inputs, judged


def _as_judged(spec: DesignSpec, index: int, inputs: tuple[Any, Fluid, OperatingConditions],
               ) -> tuple[Any, Fluid, OperatingConditions]:
    """The point's inputs as judge judges them: a throttle linearised at its operating point
    (:meth:`hydrocreep.specfile.models.DesignSpec.judge_inputs`), not its flow as a constant demand."""
    if spec.load.type != "throttle":
        return inputs
    from hydrocreep.model.loads import linearised_inputs

    throttle = spec.throttle_points()[index]
    transformer, fluid, conditions = inputs
    transformer, conditions = linearised_inputs(transformer, conditions, throttle.leakage_coefficient, throttle.demand)
    return transformer, fluid, conditions


def _si_arguments(duration: Any, start_angle: Any, load_steps: Any) -> tuple[Any, Any, Any]:
    """:func:`run_simulation`'s quantities in SI where each is given as a text with its unit
    (``"0.5 s"``) or a pint quantity (:mod:`hydrocreep.specfile.argument_units`)."""
    from hydrocreep.specfile.argument_units import si_value

    duration = si_value("duration", duration, "time")
    start_angle = si_value("start_angle", start_angle, "angle")
    if load_steps is not None and not isinstance(load_steps, (str, bytes)) and isinstance(load_steps, Sequence):
        load_steps = [tuple(si_value(f"load_steps[{k}]", value, dimension)
                            for value, dimension in zip(step, ("time", "volume flow", "time")))
                      if isinstance(step, Sequence) and not isinstance(step, (str, bytes)) else step
                      for k, step in enumerate(load_steps)]
    return duration, start_angle, load_steps


def _check_arguments(point: Any, duration: Any, samples: Any, progress: Any, start_angle: Any, flags: tuple[Any, Any],
                     load_steps: Any) -> None:
    """:func:`run_simulation`'s arguments of the wrong type or value, refused naming each
    (:mod:`hydrocreep.model.arguments`); the limits of a run are checked with its engine."""
    from hydrocreep.model import arguments

    arguments.text("point", point, none=True)
    arguments.number("duration", duration, none=True, unit="s")  # its value: with the engine's limit
    arguments.whole("samples", samples, low=2, none=True)
    arguments.callable_or_none("progress", progress)
    arguments.number("start_angle", start_angle, none=True, unit="rad")
    for name, value in zip(("worst_angle", "steady_start"), flags):
        arguments.flag(name, value)
    if load_steps is None:
        return
    if isinstance(load_steps, (str, bytes)) or not isinstance(load_steps, Sequence):
        raise ArgumentError("load_steps", f"expected a list of (time [s], load flow [m^3/s]) or (time, flow, ramp "
                                          f"time [s]) tuples, got {load_steps!r:.80}")
    for k, step in enumerate(load_steps):
        if isinstance(step, (str, bytes)) or not isinstance(step, Sequence) or len(step) not in (2, 3):
            raise ArgumentError(f"load_steps[{k}]", f"expected (time [s], load flow [m^3/s]) or (time, flow, ramp "
                                                    f"time [s]), got {step!r:.80}")
        for value, unit in zip(step, ("s", "m^3/s", "s")):
            arguments.number(f"load_steps[{k}]", value, low=0.0, unit=unit)


def _trusted_flows(loaded: Any, index: int, inputs: tuple[Any, Fluid, OperatingConditions],
                   load_steps: Sequence[tuple[float, ...]] | None) -> None:
    """Refuse a load change to a flow that judge would refuse as the point's ``load_flow``: one
    outside its valid interval, or where the closed form overflows or the steady speed passes
    20,000 rpm (:mod:`hydrocreep.model.validity`); at the change's line for the point's own
    ``load_steps``, naming ``--step`` for ``load_steps`` given (None: the point's own). The
    engines otherwise ran such a demand to a load pressure of -3e19 MPa and an infinite void."""
    from hydrocreep.model.validity import check, check_assessment
    from hydrocreep.specfile.problems import SpecError, SpecProblem

    spec_steps = load_steps is None
    if spec_steps:
        load_steps = [(step.at, step.load_flow, step.over) for step in loaded.spec.operating_points[index].load_steps]
    if not load_steps:
        return
    transformer, fluid, conditions = inputs
    changed = dataclasses.replace(conditions, load_flow=np.array([float(step[1]) for step in load_steps]))
    validity = check(transformer, fluid, changed)
    if validity.all_valid:
        with np.errstate(all="ignore"):
            validity = check_assessment(assess_points(transformer, fluid, changed))
    if validity.all_valid:
        return
    k = int(np.argmin(validity.valid))
    rules = "; ".join(reason.rule for reason in validity.reasons_at(k))
    time, flow = float(load_steps[k][0]), float(load_steps[k][1])
    what = f"the load change at {time:g} s to {flow * 60_000:.6g} L/min: at that load flow {rules}"
    if not spec_steps:
        raise InputError(f"--step: {what}")
    file, line = loaded.source.location_of(("operating_points", index, "load_steps", k)) or loaded.point_location(index)
    raise SpecError([SpecProblem(file, line, f"operating_points[{index}].load_steps[{k}].load_flow", what)])


def _sample_times(system: SlideSystem, duration: float, samples: int | None, numerical: bool) -> FloatArray:
    """The trace's times [s] (400 per damped period by default), after the duration is checked
    against the engine's limit."""
    wn, zeta = system.natural_frequency, system.damping_ratio
    period = TWO_PI / (wn * math.sqrt(max(1 - zeta * zeta, 1e-12))) if wn > 0 else duration
    _check_duration(duration, TWO_PI / wn if wn > 0 else math.inf, numerical)
    count = samples or int(min(max(2_001, duration / period * _SAMPLES_PER_PERIOD), MAX_SAMPLES))
    return np.linspace(0.0, duration, count)


def _no_breakaway_run(name: str, model: Model, cavitation: Cavitation, duration: float, system: SlideSystem,
                      times: FloatArray, judge_verdict: Verdict, numerical: bool, throttle: bool) -> SimulationRun:
    """The run of a rotor that never breaks away: at rest. Under the clamp and cavity models P_B is
    held at the cavitation floor throughout where port B owes more than it gets at the floor (the
    demand and the leakage of Eq. 8 draw it down, and no delivery lifts it: Eq. 14's start
    pressure, at or below the floor here, is never reached), and the cavity model's void grows as
    the load draws that. A throttle (``throttle``) passes nothing at P_B = 0, nor does the leakage:
    P_B rests at 0 with no void. Where a back pressure's case leaks more into port B than the load
    draws, P_B rests above the floor where Eq. 10's leakage meets the demand, no void. Ignoring
    cavitation, P_B is left at Eq. 14's start pressure, as that model's start state."""
    owed = 0.0 if throttle else system.held_demand   # [m^3/s] at the floor
    floored = cavitation is not Cavitation.IGNORE and owed >= 0.0
    if floored:
        pressure = system.floor
    elif cavitation is Cavitation.IGNORE:
        pressure = system.start_pressure
    else:   # the load's demand over the leakage per pressure (Eq. 8)
        pressure = -system.load_flow / float(dynamics.leakage_flow(system.b, 1.0, system.viscosity,
                                                                    system.leakage_coefficient))
    void = owed * times if cavitation is Cavitation.CAVITY and floored else np.zeros_like(times)
    summary = SimulationSummary(model, cavitation, duration, system.steady_speed, 0.0, math.nan, math.nan, math.nan, 0,
                                math.nan, 1.0, 0.0, 0.0, pressure, duration if floored else 0.0, Verdict.NO_BREAKAWAY,
                                judge_verdict, judge_verdict == Verdict.NO_BREAKAWAY, [SimulationNote("no-breakaway")],
                                largest_cavity_volume=float(void[-1]),
                                cavity_refill_time=math.inf if cavitation is Cavitation.CAVITY and floored else math.nan)
    zeros = np.zeros_like(times)
    states = {"speed": zeros, "load_pressure": np.full_like(times, pressure), "cavity_volume": void}
    engine = "linear" if model == "linear" else "numerical" if numerical else "exact"
    return SimulationRun(name, summary, TraceResult(engine, times, states, np.full(times.shape, STICK, dtype=object)))


def _without_start_up(metrics: ResponseMetrics) -> ResponseMetrics:
    """The metrics without those of a start-up from breakaway (its peak, settling and first
    creep cycle), which a run from the steady state, or one whose demand changes, does not
    have: measured as if it had, they mixed the running before a change with the creep after
    it (a 539 ms "creep period" for cycles of 71 ms). Its stops, lowest load pressure and load
    changes stay."""
    nan = math.nan
    return dataclasses.replace(metrics, peak_speed=nan, peak_time=nan, settling_time=nan, mean_speed=nan,
                               pressure_swing=nan, stick_fraction=nan, creep_period=nan, settled_beyond_window=False)


def _summary(request: _Request, outcome: _Outcome, judge_verdict: Verdict,
             warnings: list[SimulationNote]) -> SimulationSummary:
    """The run's summary, with the notes its response calls for."""
    model, cavitation, trace, m, steady = request.model, request.cavitation, outcome.findings, outcome.metrics, outcome.steady
    stops = trace.stops_within(request.duration)
    verdict = Verdict.CREEPS if stops else Verdict.STABLE
    supplied = None if request.supply is None else supply_start(request.supply, outcome.breakaway_time)
    if supplied is not None and math.isnan(supplied.breakaway_time):   # never moved: no start-up to measure
        verdict, m = Verdict.NO_BREAKAWAY, dataclasses.replace(_without_start_up(m), peak_speed=0.0)
        warnings.append(SimulationNote("no-breakaway-under-supply"))
    if (cavitation is Cavitation.CLAMP and trace.clamped_time > 0 and model is not Model.LINEAR
            and judge_verdict is Verdict.CREEPS and verdict is Verdict.STABLE):
        warnings.append(SimulationNote("cavitation-prevents-creep"))
    if request.from_rest and not outcome.breakaway_time <= request.duration:   # still at rest at the end
        verdict, m = Verdict.NO_BREAKAWAY, _without_start_up(m)
        warnings.append(SimulationNote("breaks-away-after-window", (("breakaway_time", outcome.breakaway_time),
                                                                     ("duration", request.duration))))
    if m.settled_beyond_window and not stops:
        warnings.append(SimulationNote("settling-beyond-window"))
    if not stops and _decided_beyond_window(request, judge_verdict):
        verdict = judge_verdict
        warnings.append(SimulationNote("decided-beyond-window"))
    if request.steady_start or request.load_steps:
        m = _without_start_up(m)
        warnings.append(SimulationNote("start-up-metrics-not-given"))
    return SimulationSummary(
        model=model, cavitation=cavitation, duration=request.duration, steady_speed=steady,
        peak_speed=m.peak_speed,
        overshoot=math.nan if verdict == Verdict.NO_BREAKAWAY else overshoot(m.peak_speed, steady),  # nothing moved
        peak_time=m.peak_time, settling_time=m.settling_time, stops=stops, creep_period=m.creep_period,
        stick_fraction=m.stick_fraction, mean_speed=m.mean_speed, pressure_swing=m.pressure_swing,
        min_load_pressure=m.min_load_pressure, clamped_time=trace.clamped_time, verdict=verdict,
        judge_verdict=judge_verdict, agrees_with_judge=verdict == judge_verdict, warnings=warnings,
        start_angle=(float(trace.start_angle or 0.0) if model == "piston" else math.nan),
        largest_cavity_volume=trace.largest_cavity[0], cavity_refill_time=trace.largest_cavity[1],
        steady_start=request.steady_start, load_changes=list(trace.load_changes), supply=supplied,
    )


def _decided_beyond_window(request: _Request, judge_verdict: Verdict) -> bool:
    """Whether a run with no stop that ends before the start-up's own horizon (the
    :func:`~hydrocreep.engines.fidelity.start_up_horizon`, three natural periods, within which the
    engine looks for the first stop) takes the verdict judge's start-up finds over that horizon:
    the same start-up (the exact engine from breakaway at the point's constant supply and demand,
    the load's own cavitation model), only followed until it is decided. A window that ends before
    the first stop (the prototype's at 26 L/min stops at 68.9 ms: a run of 60 ms) proves no stability."""
    from hydrocreep.engines.fidelity import start_up_horizon

    return (request.duration < start_up_horizon(request.system.natural_frequency)
            and request.model == Model.STICK_SLIP and not request.steady_start and not request.load_steps
            and request.supply is None and not request.from_rest and request.start_angle is None
            and request.cavitation == request.spec.load.cavitation_model and request.spec.load.type != "throttle"
            and judge_verdict in (Verdict.STABLE, Verdict.CREEPS))


def _checked_changes(chosen: Any, model: Model, load_steps: Sequence[tuple[float, ...]] | None,
                     steady_start: bool, worst_angle: bool, duration: float) -> tuple[tuple[float, float, float], ...]:
    """The run's load changes ((time [s], load flow [m^3/s], ramp time [s], 0 for a step);
    default: the point's ``load_steps``) in time order (:func:`hydrocreep.model.demand.ordered_changes`),
    refused where the engine takes none or where one would not be over within the run's
    ``duration`` [s] (its numbers would be those of a change half made)."""
    from hydrocreep.model.demand import ordered_changes

    given = "--step" if load_steps is not None else f"point {chosen.name}'s load_steps"
    if load_steps is None:
        load_steps = [(step.at, step.load_flow, step.over) for step in chosen.load_steps]
    changes = ordered_changes(load_steps)
    for time, _, over in changes:
        if time + over >= duration:
            what = f"the ramp from {time:g} s over {over:g} s ends" if over else f"the load step at {time:g} s is"
            raise InputError(f"{given}: {what} at or after the end of the run ({duration:g} s); lengthen the "
                             "duration (--duration) or move the change")
    if (load_steps or steady_start) and model == "linear":
        raise InputError("load steps and a steady start need a stick-slip model (--model stick-slip or piston); "
                         "the linear model's closed form is of the start-up from breakaway")
    if steady_start and worst_angle:
        raise InputError("the worst angle is searched at breakaway; a steady start does not break away (give a "
                         "start angle, the rotor angle the steady state starts at)")
    return tuple(changes)


def _respond(request: _Request, numerical: bool, warnings: list[SimulationNote]) -> _Outcome:
    """The response of the engine the run needs: linear, exact or numerical."""
    if request.model == "linear":
        if numerical:
            warnings.append(SimulationNote("linear-ignores-options"))
        outcome = _linear_response(request)
        if outcome.findings.stop_times:
            warnings.append(SimulationNote("linear-past-stop", (("time", outcome.findings.stop_times[0]),)))
        if request.cavitation != Cavitation.IGNORE and outcome.metrics.min_load_pressure < request.system.floor:
            warnings.append(SimulationNote("linear-below-floor", (("pressure", outcome.metrics.min_load_pressure),)))
        return outcome
    if not numerical:
        return _exact_response(request, warnings)
    return _numerical_response(request, warnings)


def _contradicting_friction(loaded: Any) -> Exception:
    """The refusal of a start-up whose friction data contradict each other (T_c >= T_s: no
    breakaway impulse, Eq. 14), located at the Coulomb torque the spec gives, else at T_s (the
    Coulomb torque then Eq. 4's); a run from the steady state needs no breakaway and is not refused."""
    from hydrocreep.specfile.problems import SpecError

    given = loaded.spec.transformer.coulomb_friction_torque is not None
    path = ("transformer", "coulomb_friction_torque" if given else "static_friction_torque")
    return SpecError([loaded.problem_at(path, "the Coulomb torque at breakaway is not below the static friction torque "
                                              "(invalid-friction): there is no breakaway impulse to simulate a start-up "
                                              "with (--from-steady runs from the steady state)")])


def _judge_verdict(judged: Any, spec: DesignSpec, inputs: tuple[Any, Fluid, OperatingConditions]) -> Verdict:
    """What ``hydrocreep judge`` says of the point at its default fidelity, the exact engine of the
    declared load (its start-up alone: one simulation, the margin not bisected); the closed
    form's where there is no start-up (no breakaway, contradicting friction: invalid-friction)."""
    from hydrocreep.engines.fidelity import STARTING, nonlinear_judgement, throttle_judgement

    verdict: Verdict = judged.verdict()
    if verdict not in STARTING:
        return verdict
    if spec.load.type == "throttle":
        return throttle_judgement(*inputs, spec.load.throttle_coefficient, with_margin=False).verdict
    return nonlinear_judgement(*inputs, spec.load.cavitation_model, with_margin=False).verdict


def run_simulation(
    spec: Any, fluid: Fluid | None = None, conditions: OperatingConditions | None = None, *,
    point: str | None = None, model: Model | str = Model.STICK_SLIP, cavitation: Cavitation | str | None = None,
    duration: float | None = None, samples: int | None = None, progress: Callable[[float], object] | None = None,
    start_angle: float | None = None, worst_angle: bool = False, steady_start: bool = False,
    load_steps: Sequence[tuple[float, float] | tuple[float, float, float]] | None = None,
    supply_trace: str | os.PathLike[str] | None = None,
) -> SimulationRun:
    """Simulate the operating point ``point`` of a design: the time response after breakaway.

    Parameters
    ----------
    spec
        str, os.PathLike, LoadedSpec, DesignSpec, mapping or Transformer
        Anything :func:`hydrocreep.specfile.coercion.as_loaded_spec` takes: a spec path, a
        loaded spec (whose lines locate a point that cannot be simulated), a spec, or a
        :class:`Transformer` with its ``fluid`` and ``conditions`` (SI).
    fluid
        Fluid, optional
        The oil (SI), with a :class:`Transformer` as ``spec``; else None.
    conditions
        OperatingConditions, optional
        The operating point (SI), with a :class:`Transformer` as ``spec``; else None.
    point
        str, optional
        The operating point's name; default: the first.
    model
        str, optional
        ``stick-slip`` (the exact engine, Eq. 2-22 with friction switching), ``linear`` (the
        closed form, Eq. 10 + 12), or ``piston`` (discrete pistons, numerical).
    cavitation
        str, optional
        The load's cavitation model (:data:`CAVITATION_MODES`); default: the spec's
        ``load.cavitation`` (``cavity``).
    duration
        float, str or pint quantity, optional
        Simulated time [s] (``"0.5 s"`` and ``300 * ureg.ms`` alike); default: the spec's.
    samples
        int, optional
        Output samples (>= 2).
    progress
        callable, optional
        Called with the fraction done.
    start_angle
        float, str or pint quantity, optional
        The rotor's angle at rest [rad] (``"10 deg"``), with the piston model.
    worst_angle
        bool
        Start at the worst breakaway angle (piston model).
    steady_start
        bool
        Start from the steady state at the point's load flow (the averaged model's; with the
        pistons, at the start angle, 0 by default).
    load_steps
        sequence of tuples, optional
        Changes of the demand, ``(time, load flow)`` or ``(time, flow, ramp time)`` each, in
        SI ([s], [m^3/s], [s]) or with units (``("0.2 s", "10 L/min")``); default: the point's
        ``load_steps``. With the stick-slip models, on the exact or the numerical engine, not the linear model.
    supply_trace
        str or os.PathLike, optional
        A run whose ``supply_pressure`` column drives P_A(t) (:mod:`hydrocreep.studies.supply`):
        t = 0 is its first sample, the rotor at rest there; on the numerical engine (a note
        says so where the exact engine would have run); the duration defaults to the run's and
        may not pass it; the steady speed is that at its last sample's P_A.

    Returns
    -------
    run : SimulationRun
        SimulationRun
        The trace (time [s], speed [rad/s], load pressure [Pa], phase) and its summary.
    """
    from hydrocreep.specfile.coercion import as_loaded_spec

    duration, start_angle, load_steps = _si_arguments(duration, start_angle, load_steps)
    _check_arguments(point, duration, samples, progress, start_angle, (worst_angle, steady_start), load_steps)
    loaded = as_loaded_spec(spec, fluid, conditions)
    spec = loaded.spec
    engine = mode(Model, model, "model")
    held = _checked_cavitation(spec, engine, cavitation, start_angle, worst_angle, samples)
    supply = read_supply_option(supply_trace)
    index, chosen, inputs, judged = _trusted_point(loaded, point)
    if supply is not None:
        duration = checked_supply(supply, engine, duration, steady_start, worst_angle)
    duration = float(spec.simulation.duration if duration is None else duration)
    system = SlideSystem.from_design(*inputs)
    numerical = needs_numerical_engine(spec, engine) or supply is not None
    times = _sample_times(system, duration, samples, numerical and engine != "linear")
    judge_verdict = _judge_verdict(judged, spec, inputs)
    if judge_verdict == Verdict.INVALID_FRICTION and not steady_start:
        raise _contradicting_friction(loaded)
    if not system.breaks_away and not steady_start and supply is None:
        run = _no_breakaway_run(chosen.name, engine, held, duration, system, times, judge_verdict, numerical,
                                spec.load.type == "throttle")
        return dataclasses.replace(run, design=spec.name)
    steps = _checked_changes(chosen, engine, load_steps, steady_start, worst_angle, duration)
    _trusted_flows(loaded, index, inputs, load_steps)
    driven = None if supply is None else engine_supply(supply, system.floor)
    if driven is not None:   # the engine reads P_A(t) from the trace; the steady state is at its last sample's
        system = dataclasses.replace(system, supply_pressure=driven[0].pressures[-1])
    if spec.supply is not None and supply is not None:
        raise ArgumentError("supply_trace", "the spec's supply.time_constant models P_A(t) already; a measured "
                            "supply replaces it: simulate a spec without it")
    rising = spec.supply is not None
    if rising:
        system = _rising_supply(spec, engine, system, steady_start, steps, worst_angle or start_angle is not None)
    request = _Request(spec, engine, system, duration, times, held, progress, chosen.swash_angle, start_angle,
                       inputs if worst_angle else None, steady_start, steps, supply, driven, rising)
    warnings: list[SimulationNote] = []
    if supply is not None and not needs_numerical_engine(spec, engine):
        warnings.append(SimulationNote("supply-on-numerical-engine"))
    point_supply = float(chosen.supply_pressure)
    if supply is not None and not abs(supply.trace.pressures[-1] - point_supply) <= _SUPPLY_AGREES * abs(point_supply):
        warnings.append(SimulationNote("supply-differs-from-point", (("measured", supply.trace.pressures[-1]),
                                                                     ("point", point_supply),
                                                                     ("agrees", 100.0 * _SUPPLY_AGREES))))
    if system.floor != 0.0:   # a back pressure: the engines' load pressures are relative to the tank
        warnings.append(SimulationNote("relative-to-tank", (("tank_pressure", -system.floor),)))
    outcome = _respond(request, numerical, warnings)
    return SimulationRun(chosen.name, _summary(request, outcome, judge_verdict, warnings), outcome.trace, spec.name)

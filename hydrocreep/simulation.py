"""``hydrocreep simulate``: the time response of an operating point and what it shows.

Three models (``model``):

- ``linear``: the closed-form speed of Eq. 18 from the start state (the paper's theory curve,
  corrected Eq. 20-22), valid until the first stop; past it the curve is the linear model's
  continuation, with negative speeds;
- ``stick-slip``: the hybrid system with static friction (:mod:`hydrocreep.stick_slip`, exact),
  or integrated numerically (:mod:`hydrocreep.hybrid`) with a Stribeck friction or a throttle;
- ``piston``: the stick-slip model with the N pistons resolved (:mod:`hydrocreep.hybrid`).

The summary follows python-control's ``step_info`` conventions where they apply, in SI: overshoot
as a fraction of the steady speed (``step_info`` gives percent), settling time to a 2% band; quantities that do not apply are NaN
(null in JSON).
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep import dynamics
from hydrocreep.assessment import assess
from hydrocreep.design import Fluid, OperatingConditions
from hydrocreep.errors import InputError, LimitError
from hydrocreep.response_metrics import SETTLING_BAND, ResponseMetrics, response_metrics
from hydrocreep.simulation_options import CAVITATION_MODES, MODELS
from hydrocreep.specfile.models import DesignSpec
from hydrocreep.stick_slip import (
    CAVITY,
    CLAMP,
    SLIDE,
    STICK,
    Phase,
    ResponseSignal,
    Simulation,
    SimulationNote,
    SlideSystem,
    simulate_stick_slip,
)

__all__ = ["CAVITATION_MODES", "MODELS", "SimulationNote", "SimulationRun", "SimulationSummary", "needs_numerical_engine", "run_simulation", "step_metrics"]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi

# Samples per damped period in the trace (and for the metrics of numerical runs).
_SAMPLES_PER_PERIOD = 400
#: Most samples in a trace (about 64 MB of arrays).
MAX_SAMPLES = 2_000_001
#: Longest simulation, in natural periods 2 pi/omega_n of the point: the exact engine's work
#: grows with the creep cycles (a few phases each), the numerical engine's with its steps
#: (about 2 s of computing per simulated second of the piston model).
MAX_PERIODS_EXACT = 250_000
MAX_PERIODS_NUMERICAL = 500


@dataclass
class SimulationSummary:
    """What the response shows, SI units; NaN where a quantity does not apply."""

    model: str
    cavitation: str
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
    verdict: str               # creeps, stable, no-breakaway
    judge_verdict: str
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


@dataclass
class SimulationRun:
    """A simulated response: the summary, and the trace sampled at ``time`` [s]."""

    point: str
    summary: SimulationSummary
    time: FloatArray
    speed: FloatArray
    pressure: FloatArray
    state: NDArray[np.object_]
    cavity_volume: FloatArray | None = None   # the void the load drew, V_c [m^3] (cavity model)

    def __repr__(self) -> str:
        from hydrocreep.frames import run_repr

        return run_repr(self)

    def to_dataframe(self) -> Any:
        """The trace as a pandas DataFrame indexed by time (:func:`hydrocreep.frames.run_frame`)."""
        from hydrocreep.frames import run_frame

        return run_frame(self)

    def plot(self, path: str | os.PathLike[str], design: str = "") -> None:
        """Speed and load pressure against time to ``path`` (.png, .svg, .pdf; needs
        hydrocreep[plot])."""
        from pathlib import Path

        from hydrocreep.plots import plot_simulation, require_matplotlib

        require_matplotlib(Path(path))
        plot_simulation(self, design, Path(path))


def step_metrics(time: FloatArray, speed: FloatArray, steady: float) -> tuple[float, float, float, float]:
    """(peak speed, overshoot [fraction of the steady speed], peak time, 2% settling time) of a
    sampled response."""
    index = int(np.argmax(speed))
    peak = float(speed[index])
    outside = np.nonzero(np.abs(speed - steady) > SETTLING_BAND * abs(steady))[0]
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == speed.size - 1:
        settling = math.nan
    else:
        settling = float(time[outside[-1] + 1])
    return peak, (peak - steady) / steady, float(time[index]), settling


@dataclass
class _Response:
    """One engine's response: the trace at the asked times and what the engine found."""

    speed: FloatArray
    pressure: FloatArray
    state: NDArray[np.object_]
    metrics: ResponseMetrics
    stop_times: list[float]
    duration: float
    steady: float                        # the speed the response settles to [rad/s]
    clamped_time: float = 0.0            # time with P_B held at 0 (clamp or cavity) [s]
    largest_cavity: tuple[float, float] = (0.0, math.nan)   # [m^3], time it refilled [s]
    start_angle: float | None = None
    cavity_volume: FloatArray | None = None   # the void V_c at the trace's times [m^3]

    @property
    def stops(self) -> int:
        return len([t for t in self.stop_times if t <= self.duration])


def _linear_response(system: SlideSystem, duration: float, times: FloatArray) -> _Response:
    """The closed form of Eq. 18 from the start state, continued past a stop (negative speeds)."""
    wn, zeta, w0 = system.natural_frequency, system.damping_ratio, system.steady_speed
    impulse = system.impulse_torque / system.rotor_inertia
    speed = dynamics.sliding_speed(times, wn, zeta, w0, impulse)
    pressure = system.pressure_for(speed, dynamics.sliding_acceleration(times, wn, zeta, w0, impulse))
    state = np.where(speed > 0, SLIDE, "reversed").astype(object)
    crossing = ResponseSignal(w0, -w0, impulse, wn, zeta).first_downward_crossing(max(duration, 1e-12))
    stops = [crossing] if crossing is not None else []
    one_slide = Simulation(system, duration, "ignore", [Phase(SLIDE, 0.0, math.inf, 0.0, system.start_pressure, system)], [])
    metrics = response_metrics(one_slide, w0)
    if stops:
        metrics = dataclasses.replace(metrics, settling_time=math.nan, settled_beyond_window=False)
    return _Response(speed, pressure, state, metrics, stops, duration, w0)


def _exact_response(simulation: Simulation, times: FloatArray) -> _Response:
    """The exact stick-slip engine's response (:mod:`hydrocreep.response_metrics`)."""
    speed, pressure, state = simulation.trace(times)
    held = sum(min(p.end, simulation.duration) - p.start for p in simulation.phases if p.kind in (CLAMP, CAVITY))
    w0 = simulation.system.steady_speed
    metrics = response_metrics(simulation, w0)
    return _Response(speed, pressure, state, metrics, simulation.stop_times, simulation.duration, w0, held,
                     simulation.largest_cavity)


def _numerical_response(spec: DesignSpec, model: str, system: SlideSystem, duration: float, times: FloatArray,
                        cavitation: str, progress: object | None, swash_angle: float, start_angle: float | None,
                        worst_of: tuple[Any, Any, Any] | None) -> _Response:
    """The numerical engine's response (pistons, Stribeck friction, a throttle): its metrics from
    the engine's own solution points (a grid fixed by the natural period, whatever ``times``)."""
    from hydrocreep.hybrid import Friction, Load, PistonLayout, simulate_numerically

    options = spec.simulation
    friction = Friction(options.friction.model, options.friction.stribeck_speed or 1.0, options.friction.exponent)
    if spec.load.type == "throttle":  # the declared load
        load = Load("throttle", spec.load.throttle_coefficient)
    else:
        load = Load(options.load.model, options.load.throttle_coefficient if options.load.model == "throttle" else 0.0)
    layout = None
    if model == "piston":
        t = spec.transformer
        layout = PistonLayout(t.pistons, math.pi * t.piston_diameter**2 / 4, t.pitch_radius * math.tan(t.swash_inclination),
                              t.port_wrap_angles.A, t.port_wrap_angles.B, t.port_wrap_angles.T, swash_angle)
    if worst_of is not None:
        from hydrocreep.fidelity import worst_angle as search

        start_angle, _, _ = search(*worst_of, cavitation=cavitation)
    result = simulate_numerically(system, duration, layout=layout, friction=friction, load=load,
                                  cavitation=cavitation, progress=progress, start_angle=start_angle)
    order = np.argsort(result.time, kind="stable")
    engine_time, engine_speed = result.time[order], result.speed[order]
    engine_pressure = result.pressure[order]
    speed = np.interp(times, engine_time, engine_speed)
    pressure = np.interp(times, engine_time, engine_pressure)
    volume = np.interp(times, engine_time, result.cavity_volume[order]) if result.cavity_volume is not None else None
    state = result.state[order][np.clip(np.searchsorted(engine_time, times), 0, engine_time.size - 1)]
    flow_load = options.load.model == "flow" and spec.load.type != "throttle"
    count = engine_time.size
    steady = system.steady_speed if flow_load else float(np.mean(engine_speed[-max(count // 20, 1):]))
    metrics = _sampled_metrics(engine_time, engine_speed, engine_pressure, result.state[order], result.stop_times,
                               result.restart_times, steady, duration)
    return _Response(speed, pressure, state, metrics, result.stop_times, duration, steady, result.clamped_time,
                     (result.largest_cavity, result.largest_cavity_refill), start_angle, volume)


def _sampled_metrics(time: FloatArray, speed: FloatArray, pressure: FloatArray, state: NDArray[np.object_],
                     stop_times: list[float], restart_times: list[float], steady: float,
                     duration: float) -> ResponseMetrics:
    """The summary quantities of a numerical run, over the engine's own solution points."""
    stopped = [t for t in stop_times if t <= duration]
    # a creeping run repeats its first cycle: the peak from the first slide
    first = time <= stopped[0] if stopped else np.ones(time.shape, dtype=bool)
    peak, _, peak_time, settling = step_metrics(time[first], speed[first], steady)
    if stopped:
        settling = math.nan
    if restart_times:
        period = float(np.mean(np.diff([0.0, *restart_times])))
        cycle = time <= period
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


def needs_numerical_engine(spec: DesignSpec, model: str) -> bool:
    """Whether the run has no closed form: the piston model, a Stribeck friction or a throttle."""
    options = spec.simulation
    return (model == "piston" or options.friction.model != "coulomb" or options.load.model != "flow"
            or spec.load.type == "throttle")


def _checked_cavitation(spec: DesignSpec, model: str, cavitation: str | None, start_angle: float | None,
                        worst_angle: bool, samples: int | None) -> str:
    """The run's cavitation model (the spec's load's by default), after the options are checked."""
    if (start_angle is not None or worst_angle) and model != "piston":
        raise InputError("a start angle needs the piston model (--model piston)")
    if start_angle is not None and worst_angle:
        raise InputError("give a start angle or ask for the worst one, not both")
    if model not in MODELS:
        raise InputError(f"model is one of {', '.join(MODELS)}")
    cavitation = spec.load.cavitation_model if cavitation is None else cavitation
    if cavitation not in CAVITATION_MODES:
        raise InputError(f"cavitation is one of {', '.join(CAVITATION_MODES)}, not {cavitation!r}")
    if samples is not None and not 2 <= samples <= MAX_SAMPLES:
        raise LimitError(f"a trace takes 2 to {MAX_SAMPLES:,} samples; asked for {samples:,}")
    return cavitation


def _trusted_point(loaded: Any, point: str | None) -> tuple[int, Any, tuple[Any, Fluid, OperatingConditions], Any]:
    """(index, the point's spec, its design inputs, its closed-form assessment) of the named
    point (default: the first); a point judge cannot trust (an overflow, a steady speed no
    machine reaches) is refused at its line."""
    from hydrocreep.specfile.problems import SpecError
    from hydrocreep.trust import assessment_problems

    spec = loaded.spec
    names = [p.name for p in spec.operating_points]
    if point is not None and point not in names:
        raise InputError(f"no operating point {point!r}; the spec has {', '.join(map(repr, names))}")
    index = names.index(point) if point else 0
    chosen = spec.operating_points[index]
    inputs = (spec.transformer_design(), spec.fluid_properties(index),
              OperatingConditions(chosen.swash_angle, chosen.supply_pressure, spec.load_flow(index)))
    judged = assess(*inputs)
    problems = assessment_problems(loaded, judged, [index])
    if problems:
        raise SpecError(problems)
    return index, chosen, inputs, judged


def _sample_times(system: SlideSystem, duration: float, samples: int | None, numerical: bool) -> FloatArray:
    """The trace's times [s] (400 per damped period by default), after the duration is checked
    against the engine's limit."""
    wn, zeta = system.natural_frequency, system.damping_ratio
    period = TWO_PI / (wn * math.sqrt(max(1 - zeta * zeta, 1e-12))) if wn > 0 else duration
    _check_duration(duration, TWO_PI / wn if wn > 0 else math.inf, numerical)
    count = samples or int(min(max(2_001, duration / period * _SAMPLES_PER_PERIOD), MAX_SAMPLES))
    return np.linspace(0.0, duration, count)


def _no_breakaway_run(name: str, model: str, cavitation: str, duration: float, system: SlideSystem,
                      times: FloatArray, judge_verdict: str) -> SimulationRun:
    """The run of a rotor that never breaks away: at rest, P_B at the start pressure."""
    summary = SimulationSummary(model, cavitation, duration, system.steady_speed, 0.0, math.nan, math.nan, math.nan, 0,
                                math.nan, 1.0, 0.0, 0.0, system.start_pressure, 0.0, "no-breakaway",
                                judge_verdict, judge_verdict == "no-breakaway", [SimulationNote("no-breakaway")])
    zeros = np.zeros_like(times)
    return SimulationRun(name, summary, times, zeros, np.full_like(times, system.start_pressure),
                         np.full(times.shape, STICK, dtype=object), zeros)


def _summary(model: str, cavitation: str, duration: float, run: _Response, judge_verdict: str,
             warnings: list[SimulationNote], start_angle: float | None, steady_start: bool,
             changes: list[tuple[float, float, float, int, float]]) -> SimulationSummary:
    """The run's summary, with the notes its response calls for."""
    verdict = "creeps" if run.stops else "stable"
    if (cavitation == "clamp" and run.clamped_time > 0 and model != "linear" and judge_verdict == "creeps"
            and verdict == "stable"):
        warnings.append(SimulationNote("cavitation-prevents-creep"))
    if run.metrics.settled_beyond_window and not run.stops:
        warnings.append(SimulationNote("settling-beyond-window"))
    m = run.metrics
    return SimulationSummary(
        model=model, cavitation=cavitation, duration=duration, steady_speed=run.steady,
        peak_speed=m.peak_speed, overshoot=(m.peak_speed - run.steady) / run.steady,
        peak_time=m.peak_time, settling_time=m.settling_time, stops=run.stops, creep_period=m.creep_period,
        stick_fraction=m.stick_fraction, mean_speed=m.mean_speed, pressure_swing=m.pressure_swing,
        min_load_pressure=m.min_load_pressure, clamped_time=run.clamped_time, verdict=verdict,
        judge_verdict=judge_verdict, agrees_with_judge=verdict == judge_verdict, warnings=warnings,
        start_angle=(float(start_angle or 0.0) if model == "piston" else math.nan),
        largest_cavity_volume=run.largest_cavity[0], cavity_refill_time=run.largest_cavity[1],
        steady_start=steady_start, load_changes=changes,
    )


def run_simulation(
    spec: Any, fluid: Fluid | None = None, conditions: OperatingConditions | None = None, *,
    point: str | None = None, model: str = "stick-slip", cavitation: str | None = None,
    duration: float | None = None, samples: int | None = None, progress: object | None = None,
    start_angle: float | None = None, worst_angle: bool = False, steady_start: bool = False,
    load_steps: Sequence[tuple[float, float] | tuple[float, float, float]] | None = None,
) -> SimulationRun:
    """Simulate the operating point ``point`` (default: the first) of a design.

    ``spec`` is anything :func:`hydrocreep.designs.as_loaded_spec` takes: a spec path, a loaded
    spec (whose lines locate a point that cannot be simulated), a spec, or a
    :class:`Transformer` with its ``fluid`` and ``conditions`` (SI). ``duration`` [s]
    defaults to the spec's, ``cavitation`` (:data:`CAVITATION_MODES`) to the spec's declared
    load (``load.cavitation``, ``cavity`` by default); ``progress`` may be a callable taking the
    fraction done. ``steady_start`` starts from the steady state at the point's load flow, and
    ``load_steps`` ((time [s], load flow [m^3/s]) each, or (time, flow, ramp time [s]) for a
    linear ramp; default: the point's ``load_steps``) change the demand (the exact engine only).
    """
    from hydrocreep.designs import as_loaded_spec

    loaded = as_loaded_spec(spec, fluid, conditions)
    spec = loaded.spec
    cavitation = _checked_cavitation(spec, model, cavitation, start_angle, worst_angle, samples)
    _, chosen, inputs, judged = _trusted_point(loaded, point)
    duration = float(spec.simulation.duration if duration is None else duration)
    system = SlideSystem.from_design(*inputs)
    numerical = needs_numerical_engine(spec, model)
    times = _sample_times(system, duration, samples, numerical and model != "linear")
    warnings: list[SimulationNote] = []
    judge_verdict = judged.verdict().value
    if judge_verdict == "invalid-friction":
        raise InputError("the Coulomb torque at breakaway is not below the static friction torque "
                         "(invalid-friction): there is no breakaway impulse to simulate")
    if not system.breaks_away and not steady_start:
        return _no_breakaway_run(chosen.name, model, cavitation, duration, system, times, judge_verdict)

    if load_steps is None:
        load_steps = [(step.at, step.load_flow, step.over) for step in chosen.load_steps]
    if (load_steps or steady_start) and (numerical or model != "stick-slip"):
        raise InputError("load steps and a steady start need the exact engine (--model stick-slip, with Coulomb "
                         "friction and a constant-flow load); the linear and numerical engines do not take them yet")
    changes: list[tuple[float, float, float, int, float]] = []
    if model == "linear":
        if numerical:
            warnings.append(SimulationNote("linear-ignores-options"))
        run = _linear_response(system, duration, times)
        if run.stop_times:
            warnings.append(SimulationNote("linear-past-stop", (("time", run.stop_times[0]),)))
    elif not numerical:
        simulation = simulate_stick_slip(system, duration, cavitation, steady_start=steady_start,
                                         load_steps=load_steps)
        changes = simulation.load_change_responses()
        warnings += simulation.warnings
        run = _exact_response(simulation, times)
        run.cavity_volume = simulation.cavity_volume(times)
    else:
        run = _numerical_response(spec, model, system, duration, times, cavitation, progress, chosen.swash_angle,
                                  start_angle, inputs if worst_angle else None)
        start_angle = run.start_angle
    summary = _summary(model, cavitation, duration, run, judge_verdict, warnings, start_angle, steady_start, changes)
    volume = np.zeros_like(times) if run.cavity_volume is None else run.cavity_volume
    return SimulationRun(chosen.name, summary, times, run.speed, run.pressure, run.state, volume)

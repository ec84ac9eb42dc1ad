"""``hydrocreep simulate``: the time response of an operating point and what it shows.

Three models (``model``):

- ``linear``: the closed-form speed of Eq. 18 from the start state (the paper's theory curve,
  corrected Eq. 20-22), valid until the first stop; past it the curve is the linear model's
  continuation, with negative speeds;
- ``stick-slip``: the hybrid system with static friction (:mod:`hydrocreep.stick_slip`, exact),
  or integrated numerically (:mod:`hydrocreep.hybrid`) with a Stribeck friction or a throttle;
- ``piston``: the stick-slip model with the N pistons resolved (:mod:`hydrocreep.hybrid`).

The summary follows python-control's ``step_info`` conventions where they apply: overshoot in
percent of the steady speed, settling time to a 2% band; quantities that do not apply are NaN
(null in JSON).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep import dynamics
from hydrocreep.assessment import assess
from hydrocreep.design import Fluid, OperatingConditions
from hydrocreep.errors import InputError, LimitError
from hydrocreep.simulation_options import CAVITATION_MODES, MODELS
from hydrocreep.spec.models import DesignSpec
from hydrocreep.stick_slip import CLAMP, SLIDE, STICK, ResponseSignal, SimulationNote, SlideSystem, simulate_stick_slip

__all__ = ["MODELS", "CAVITATION_MODES", "SimulationNote", "SimulationSummary", "SimulationRun", "run_simulation", "step_metrics", "needs_numerical_engine"]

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
_SETTLING_BAND = 0.02


@dataclass
class SimulationSummary:
    """What the response shows, SI units; NaN where a quantity does not apply."""

    model: str
    cavitation: str
    duration: float
    steady_speed: float
    peak_speed: float
    overshoot: float           # percent of the steady speed
    peak_time: float
    settling_time: float       # last exit from the 2% band; NaN if it creeps or has not settled
    stops: int
    creep_period: float
    stick_fraction: float
    mean_speed: float
    pressure_swing: float
    min_load_pressure: float
    clamped_time: float
    verdict: str               # creeps, stable, no-breakaway
    judge_verdict: str
    agrees_with_judge: bool
    warnings: list[SimulationNote] = field(default_factory=list)
    start_angle: float = math.nan  # rotor angle at breakaway [rad], piston model only


@dataclass
class SimulationRun:
    """A simulated response: the summary, and the trace sampled at ``time`` [s]."""

    point: str
    summary: SimulationSummary
    time: FloatArray
    speed: FloatArray
    pressure: FloatArray
    state: NDArray[np.object_]


def step_metrics(time: FloatArray, speed: FloatArray, steady: float) -> tuple[float, float, float, float]:
    """(peak speed, overshoot [%], peak time, 2% settling time) of a sampled response."""
    index = int(np.argmax(speed))
    peak = float(speed[index])
    outside = np.nonzero(np.abs(speed - steady) > _SETTLING_BAND * abs(steady))[0]
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == speed.size - 1:
        settling = math.nan
    else:
        settling = float(time[outside[-1] + 1])
    return peak, 100.0 * (peak - steady) / steady, float(time[index]), settling


def _exact_linear_metrics(system: SlideSystem, duration: float) -> tuple[float, float, float, float]:
    """Peak, overshoot, peak time and settling time (NaN if not settled by ``duration``) of
    the closed form, from its analytic extremum times (the settling time is refined by root
    finding on the envelope)."""
    from hydrocreep.roots import brentq

    wn, zeta, w0 = system.natural_frequency, system.damping_ratio, system.steady_speed
    omega = ResponseSignal(w0, -w0, system.impulse_torque / system.rotor_inertia, wn, zeta)
    band = _SETTLING_BAND * w0
    deviation = ResponseSignal(0.0, omega.y0, omega.y1, wn, zeta)
    # past the envelope bound the deviation never leaves the band again: no extremum beyond
    # it (or beyond the simulated time) can change the metrics
    settled = deviation.settled_after(band)
    horizon = min(settled, duration) + 2.0 * TWO_PI / wn
    extrema = omega.derivative().free_zeros(horizon)
    if extrema.size == 0 or float(omega(extrema[0])) <= w0:
        peak_time, peak = math.nan, w0
    else:
        peak_time, peak = float(extrema[0]), float(omega(extrema[0]))
    knots = np.concatenate([[0.0], extrema, [horizon]])
    values = np.abs(deviation(knots))
    beyond = np.nonzero(values > band)[0]
    last = int(beyond[-1]) if beyond.size else 0
    if settled <= duration and last + 1 < knots.size and np.abs(deviation(knots[last + 1])) <= band:
        settling = brentq(lambda t: abs(float(deviation(t))) - band, knots[last], knots[last + 1], xtol=1e-14)
    else:
        settling = math.nan
    return peak, 100.0 * (peak - w0) / w0, peak_time, float(settling)


def _check_duration(duration: float, period: float, numerical: bool) -> None:
    """Refuse, before any work, a duration beyond the engine's limit in natural periods."""
    limit = MAX_PERIODS_NUMERICAL if numerical else MAX_PERIODS_EXACT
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


def run_simulation(
    spec: Any, fluid: Fluid | None = None, conditions: OperatingConditions | None = None, *,
    point: str | None = None, model: str = "stick-slip", cavitation: str = "clamp",
    duration: float | None = None, samples: int | None = None, progress: object | None = None,
    start_angle: float | None = None, worst_angle: bool = False,
) -> SimulationRun:
    """Simulate the operating point ``point`` (default: the first) of a design.

    ``spec`` is anything :func:`hydrocreep.designs.as_loaded_spec` takes: a spec path, a loaded
    spec (whose lines locate a point that cannot be simulated), a spec, or a
    :class:`Transformer` with its ``fluid`` and ``conditions`` (SI). ``duration`` [s]
    defaults to the spec's; ``progress`` may be a callable taking the fraction done.
    """
    from hydrocreep.designs import as_loaded_spec

    loaded = as_loaded_spec(spec, fluid, conditions)
    spec = loaded.spec
    if (start_angle is not None or worst_angle) and model != "piston":
        raise InputError("a start angle needs the piston model (--model piston)")
    if start_angle is not None and worst_angle:
        raise InputError("give a start angle or ask for the worst one, not both")
    if model not in MODELS:
        raise InputError(f"model is one of {', '.join(MODELS)}")
    names = [p.name for p in spec.operating_points]
    if point is not None and point not in names:
        raise InputError(f"no operating point {point!r}; the spec has {', '.join(map(repr, names))}")
    if samples is not None and not 2 <= samples <= MAX_SAMPLES:
        raise LimitError(f"a trace takes 2 to {MAX_SAMPLES:,} samples; asked for {samples:,}")
    index = names.index(point) if point else 0
    chosen = spec.operating_points[index]
    transformer, fluid = spec.transformer_design(), spec.fluid_properties(index)
    conditions = OperatingConditions(chosen.swash_angle, chosen.supply_pressure, spec.load_flow(index))
    judged = assess(transformer, fluid, conditions)
    # a point judge cannot trust (an overflow, a steady speed no machine reaches) is not simulated
    from hydrocreep.judging import assessment_problems
    from hydrocreep.spec.problems import SpecError

    problems = assessment_problems(loaded, judged, [index])
    if problems:
        raise SpecError(problems)
    options = spec.simulation
    duration = float(options.duration if duration is None else duration)
    system = SlideSystem.from_design(transformer, fluid, conditions)
    wn, zeta, w0 = system.natural_frequency, system.damping_ratio, system.steady_speed
    period = TWO_PI / (wn * math.sqrt(max(1 - zeta * zeta, 1e-12))) if wn > 0 else duration
    _check_duration(duration, TWO_PI / wn if wn > 0 else math.inf, needs_numerical_engine(spec, model) and model != "linear")
    count = samples or int(min(max(2_001, duration / period * _SAMPLES_PER_PERIOD), MAX_SAMPLES))
    times = np.linspace(0.0, duration, count)
    warnings: list[str] = []
    judge_verdict = judged.verdict().value
    if judge_verdict == "invalid-friction":
        raise InputError("the Coulomb torque at breakaway is not below the static friction torque "
                         "(invalid-friction): there is no breakaway impulse to simulate")

    if not system.breaks_away:
        summary = SimulationSummary(model, cavitation, duration, w0, 0.0, math.nan, math.nan, math.nan, 0,
                                    math.nan, 1.0, 0.0, 0.0, system.start_pressure, 0.0, "no-breakaway",
                                    judge_verdict, judge_verdict == "no-breakaway",
                                    [SimulationNote("no-breakaway")])
        zeros = np.zeros_like(times)
        return SimulationRun(chosen.name, summary, times, zeros, np.full_like(times, system.start_pressure),
                             np.full(times.shape, STICK, dtype=object))

    numerical = needs_numerical_engine(spec, model)
    clamped = 0.0
    exact_metrics = None
    if model == "linear":
        if numerical:
            warnings.append(SimulationNote("linear-ignores-options"))
        speed = dynamics.sliding_speed(times, wn, zeta, w0, system.impulse_torque / system.rotor_inertia)
        pressure = system.pressure_for(speed, dynamics.sliding_acceleration(
            times, wn, zeta, w0, system.impulse_torque / system.rotor_inertia))
        state = np.where(speed > 0, SLIDE, "reversed").astype(object)
        crossing = ResponseSignal(w0, -w0, system.impulse_torque / system.rotor_inertia, wn, zeta).first_downward_crossing(
            max(duration, 1e-12))
        stop_times = [crossing] if crossing is not None else []
        restart_times: list[float] = []
        exact_metrics = _exact_linear_metrics(system, duration)
        if stop_times:
            warnings.append(SimulationNote("linear-past-stop", (("time", stop_times[0]),)))
    elif not numerical:
        simulation = simulate_stick_slip(system, duration, cavitation)
        speed, pressure, state = simulation.trace(times)
        stick_phases = [p for p in simulation.phases if p.kind == STICK and p.end <= duration]
        stop_times, restart_times = simulation.stop_times, simulation.restart_times
        warnings += simulation.warnings
        clamped = sum(min(p.end, duration) - p.start for p in simulation.phases if p.kind == CLAMP)
        if not stop_times and not any(p.kind == CLAMP for p in simulation.phases):
            exact_metrics = _exact_linear_metrics(system, duration)
    else:
        # the numerical engine only where it is needed
        from hydrocreep.hybrid import Friction, Load, PistonLayout, simulate_numerically

        friction = Friction(options.friction.model, options.friction.stribeck_speed or 1.0, options.friction.exponent)
        if spec.load.type == "throttle":  # the declared load
            load = Load("throttle", spec.load.throttle_coefficient)
        else:
            load = Load(options.load.model, options.load.throttle_coefficient if options.load.model == "throttle" else 0.0)
        layout = None
        if model == "piston":
            t = spec.transformer
            layout = PistonLayout(t.pistons, math.pi * t.piston_diameter**2 / 4, t.pitch_radius * math.tan(t.swash_inclination),
                                  t.port_wrap_angles.A, t.port_wrap_angles.B, t.port_wrap_angles.T, chosen.swash_angle)
        if worst_angle:
            from hydrocreep.fidelity import worst_angle as search

            start_angle, _, _ = search(transformer, fluid, conditions)
        result = simulate_numerically(system, duration, layout=layout, friction=friction, load=load,
                                      cavitation=cavitation, progress=progress, start_angle=start_angle)
        order = np.argsort(result.time, kind="stable")
        speed = np.interp(times, result.time[order], result.speed[order])
        pressure = np.interp(times, result.time[order], result.pressure[order])
        state = result.state[order][np.clip(np.searchsorted(result.time[order], times), 0, result.time.size - 1)]
        stop_times, restart_times, clamped = result.stop_times, result.restart_times, result.clamped_time

    stops = len([t for t in stop_times if t <= duration])
    steady = w0 if (options.load.model == "flow" and spec.load.type != "throttle") or model == "linear" else float(np.mean(speed[-max(count // 20, 1):]))
    if exact_metrics is not None:
        peak, overshoot, peak_time, settling = exact_metrics
        if not (settling <= duration):
            settling = math.nan
    else:
        # a creeping run repeats its first cycle: take the peak from the first slide
        first = times <= stop_times[0] if stops else np.ones(times.shape, dtype=bool)
        peak, overshoot, peak_time, settling = step_metrics(times[first], speed[first], steady)
    if stops:
        settling = math.nan
    if restart_times:
        # every cycle starts in the start state (the first at t = 0): the period is exact
        period_value = float(np.mean(np.diff([0.0, *restart_times])))
        in_cycle = times <= period_value
        if model == "stick-slip" and not numerical:
            stick_time = (stick_phases[0].end - stick_phases[0].start) / period_value
        else:
            stick_time = float(np.mean(state[in_cycle] == STICK))
        mean_speed = float(np.trapezoid(speed[in_cycle], times[in_cycle]) / period_value)
        swing = float(np.ptp(pressure[in_cycle]))
    else:
        period_value, stick_time = math.nan, float(np.mean(state == STICK))
        mean_speed = float(np.trapezoid(speed, times) / duration)
        swing = float(np.ptp(pressure))
    verdict = "creeps" if stops else "stable"
    if cavitation == "clamp" and clamped > 0 and model != "linear":
        if judge_verdict == "creeps" and verdict == "stable":
            warnings.append(SimulationNote("cavitation-prevents-creep"))
    summary = SimulationSummary(
        model=model, cavitation=cavitation, duration=duration, steady_speed=steady, peak_speed=peak,
        overshoot=overshoot, peak_time=peak_time, settling_time=settling, stops=stops, creep_period=period_value,
        stick_fraction=stick_time, mean_speed=mean_speed, pressure_swing=swing,
        min_load_pressure=float(np.min(pressure)), clamped_time=clamped, verdict=verdict,
        judge_verdict=judge_verdict, agrees_with_judge=verdict == judge_verdict, warnings=warnings,
        start_angle=(float(start_angle or 0.0) if model == "piston" else math.nan),
    )
    return SimulationRun(chosen.name, summary, times, speed, pressure, state)

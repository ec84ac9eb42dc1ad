"""Identify the coefficients nobody knows from start-ups measured on a rig.

The chosen spec fields are fitted to all runs at once by bounded least squares
(``scipy.optimize.least_squares``) on the exact engine, evaluated at the measured
sample times. Strictly positive fields are fitted as the logarithm of their ratio to the spec's
value, so that a step means the same relative change for every parameter and the fit cannot
leave their domain; fields that may be 0 (the Coulomb torque, C_f) are fitted as they are,
bounded.

Uncertainty follows from the Jacobian at the optimum: ``cov = s^2 (J^T J)^-1`` with the
residual variance ``s^2 = SSR/(m - n)``. What the data cannot separate shows in the singular
values of the same (already relative) Jacobian: a direction whose standard error ``s/sigma_i``
exceeds :data:`IDENTIFIABLE_SPREAD` in log units is a combination the runs leave open. From one
start-up, C_d and C_s enter mainly through ``2 zeta omega_n``: one run pins that sum, not both.

Two things make those standard errors meaningless, and the result says so instead of printing
them as certainty: a parameter that ends **at a bound** (least squares' active set, or the
physical limit of the field, such as T_s at T_c, where the breakaway impulse vanishes) has no
standard error, and a fit whose residual is far above the runs' own noise (a **reduced
chi-square** above :data:`MAX_REDUCED_CHI_SQUARE`, the noise estimated from the runs' third
differences) does not describe the runs, whatever its Jacobian says.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError
from hydrocreep.model.modes import Cavitation, mode
from hydrocreep.model.parameters import BY_PATH, with_role
from hydrocreep.specfile.models import DesignSpec
from hydrocreep.specfile.problems import no_point_message
from hydrocreep.studies.rig import MeasuredRun, StartUpMetrics, sampled_start_up

__all__ = [
    "ALIASES",
    "IDENTIFIABLE_SPREAD",
    "MAX_NFEV",
    "MAX_REDUCED_CHI_SQUARE",
    "FitResult",
    "fit",
    "fit_runs",
    "identifiability",
    "noise_level",
    "parameter_path",
]

FloatArray = NDArray[np.float64]

#: The paper's symbols as short names of the spec fields.
ALIASES = {q.symbol: q.path for q in with_role("fit")}
#: A combination known no better than this (standard error of its logarithm: a factor of
#: e^0.5 = 1.65) is reported as not identifiable.
IDENTIFIABLE_SPREAD = 0.5
#: A fit whose residual variance exceeds this multiple of the runs' noise variance (a residual
#: RMS above twice the noise) is said not to describe the runs.
MAX_REDUCED_CHI_SQUARE = 4.0

#: Trial evaluations of the residual one start of least squares may make (its ``max_nfev``).
MAX_NFEV = 200
# Fields fitted linearly (they may be 0); the others as logarithms.
_LINEAR = {"transformer.coulomb_friction_torque", "transformer.loss_coefficients.mechanical"}


def parameter_path(name: str) -> str:
    """The dotted spec path of a fit parameter given by path or by the paper's symbol.

    Parameters
    ----------
    name
        a dotted spec path or the paper's symbol (:data:`ALIASES`: ``J``, ``T_s``...)

    Returns
    -------
    path : str
        the dotted spec path
    """
    from hydrocreep.studies.sweep import parameter_named

    path = ALIASES.get(name.strip(), name.strip())
    parameter = parameter_named(name.strip(), action="fit", aliases=ALIASES, known=list(ALIASES.values()))
    if parameter.field == "piston_count":
        raise InputError("transformer.pistons is a whole number of the design, not a coefficient to fit")
    if parameter.target == "point":
        raise InputError(f"{parameter.path.removeprefix('operating_points.')} is a condition of the run, set on "
                         "its operating point, not a coefficient to fit")
    if "fit" not in parameter.roles:
        raise InputError(f"{parameter.path} is not a coefficient to fit (a start-up run identifies "
                         f"{', '.join(ALIASES)})")
    return path


@dataclass(frozen=True)
class FitResult:
    """Fitted values (SI) with standard errors, their correlations, and what the runs decide."""

    parameters: list[str]
    initial: list[float]
    values: list[float]
    stderr: list[float]
    units: list[str]
    correlation: FloatArray
    runs: list[tuple[str, str, float]]      # (file, point, rms speed error [rad/s])
    identifiable: list[str]
    not_identifiable: list[str]
    singular_values: list[float]
    residual_rms: float
    #: per parameter: whether it ended at a bound of the fit (then its stderr is NaN)
    at_bound: list[bool] | None = None
    #: the runs' noise on the speed [rad/s] (:func:`noise_level`) and the reduced chi-square
    #: of the residual against it
    noise: float = math.nan
    reduced_chi_square: float = math.nan
    #: per run, the paper's metrics (Tables 4, 5) of the fitted model against it
    start_ups: list[StartUpMetrics] | None = None
    #: per run, the fitted model's speed on its samples [rad/s] (the run's speed less the residual)
    model_speeds: list[FloatArray] | None = None

    @property
    def describes_runs(self) -> bool:
        """Whether the residual is within :data:`MAX_REDUCED_CHI_SQUARE` of the noise."""
        return not self.reduced_chi_square > MAX_REDUCED_CHI_SQUARE


def noise_level(speed: FloatArray) -> float:
    """The noise of a sampled speed [rad/s], from its third differences: for white noise of
    variance s^2 they have variance 20 s^2, while a smooth start-up sampled finely adds little to
    them (the third derivative of omega times dt^3); the median absolute deviation (x 1.4826) ignores the few samples at a
    stop, where the speed has a kink.

    Parameters
    ----------
    speed
        the sampled rotor speed, [rad/s], shape (samples,)

    Returns
    -------
    sigma : float
        the noise's standard deviation, [rad/s]
    """
    third = np.diff(np.asarray(speed, dtype=float), 3)
    if third.size == 0:
        return math.nan
    return float(1.4826 * np.median(np.abs(third - np.median(third))) / math.sqrt(20.0))


def _initial_value(spec: DesignSpec, path: str) -> float:
    from hydrocreep.model.parameters import SWEEPABLE

    parameter = SWEEPABLE[path]
    inputs = spec.point_inputs(0)
    transformer = inputs[0]
    if path.removeprefix("operating_points.") == "temperature":
        raise InputError("the oil temperature is a condition of the run, not a coefficient to fit")
    if path == "fluid.viscosity" and spec.fluid.temperature_dependent:
        raise InputError("fluid.viscosity follows the oil temperature in this spec; fit it on a spec that gives "
                         "one viscosity")
    if path == "transformer.coulomb_friction_torque" and transformer.coulomb_friction_torque is None:
        raise InputError("transformer.coulomb_friction_torque: the spec gives none (Eq. 4 is used); give a "
                         "starting value in the spec to fit it")
    return float(parameter.value_in(inputs))


@dataclass
class _Evaluations:
    """The fit's evaluations of the residual, told to ``progress(done, total)``: ``total`` the
    most the fit can still take. One start of ``least_squares`` makes at most :data:`MAX_NFEV`
    trial evaluations and, after each accepted one (and at its start), one 2-point Jacobian of
    ``columns`` evaluations more (which its ``nfev`` does not count, so ``njev <= nfev``); the fit
    ends with one evaluation at the best start. Each start's end replaces its bound by what it
    took, so the total never rises and the last evaluation is the total."""

    progress: Callable[[int, int], None] | None
    starts: int
    columns: int
    done: int = 0
    ended: int = 0
    done_at_end: int = 0

    def total(self) -> int:
        """The evaluations made by the starts that ended, the bound of the others, and the last."""
        return self.done_at_end + (self.starts - self.ended) * MAX_NFEV * (1 + self.columns) + 1

    def evaluated(self) -> None:
        self.done += 1
        if self.progress is not None:
            self.progress(self.done, self.total())

    def start_ended(self) -> None:
        self.ended += 1
        self.done_at_end = self.done


def fit_runs(
    spec: DesignSpec | Any, runs: Sequence[MeasuredRun], parameters: Sequence[str], *, cavitation: Cavitation | str | None = None,
    loss: str = "linear", starts: int = 3, seed: int = 0, fit_breakaway: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> FitResult:
    """Fit ``parameters`` (dotted spec paths or the symbols of :data:`ALIASES`) to the runs.

    With ``fit_breakaway`` each run's breakaway instant is fitted too (a shift of its time axis,
    within ±5 ms of where it was put), so that how the instant was found cannot bias the
    coefficients: a start a sample late looks like another breakaway impulse, and with the
    instant free the static friction is often not identifiable at all (the fit says so). Use
    it when the instant was detected from the speed; a triggered recorder's t = 0 is exact.
    ``progress(done, total)`` is told each evaluation of the model on the runs, of the most the
    fit can take (:class:`_Evaluations`). ``cavitation`` defaults to the spec's declared load
    (``load.cavitation``). ``spec`` is
    anything :func:`hydrocreep.specfile.coercion.as_design_spec` takes (a path, a spec, a mapping).

    Parameters
    ----------
    spec
        the spec, anything :func:`hydrocreep.specfile.coercion.as_design_spec` takes
    runs
        the measured runs (MeasuredRun, SI)
    parameters
        dotted spec paths or the symbols of :data:`ALIASES`
    cavitation
        the load's cavitation model; None: the spec's
    loss
        the least squares' loss: ``linear``, ``soft_l1``, ``huber`` or ``cauchy``
    starts
        the number of starting points of the least squares
    seed
        the seed of the starting points but the first
    fit_breakaway
        whether each run's breakaway instant is fitted too (within ±5 ms)
    progress
        ``progress(done, total)``, told each evaluation of the model, or None

    Returns
    -------
    result : FitResult
        the fitted values (SI) with their standard errors, correlations and residual
    """
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.specfile.coercion import as_design_spec
    from hydrocreep.specfile.units import DIMENSIONS

    spec = as_design_spec(spec)
    held = spec.load.cavitation_model if cavitation is None else mode(Cavitation, cavitation, "cavitation")
    paths, bases = _fitted_paths(spec, runs, parameters)
    initial = np.array([_initial_value(spec, path) for path in paths])
    linear = np.array([path in _LINEAR for path in paths])
    if np.any(~linear & (initial <= 0)):
        raise InputError("a fitted field that must be positive starts at 0 in the spec")
    model = _RunsModel(runs, bases, paths, initial, linear, len(runs) if fit_breakaway else 0, held)
    n, shifts = len(paths), model.shifts
    lower, upper = _fit_bounds(spec, paths, initial, linear, shifts)
    evaluations = _Evaluations(progress, max(1, starts), n + shifts)

    def residuals(u: FloatArray) -> FloatArray:
        evaluations.evaluated()
        return model.residuals(u)

    best = _least_squares(residuals, n, shifts, lower, upper, loss, starts, seed, evaluations.start_ended)
    u, jacobian = best.x, best.jac
    span = np.where(np.isfinite(upper - lower), upper - lower, 1.0)
    at_bound = ((best.active_mask != 0) | (np.abs(u - lower) <= 1e-7 * span) | (np.abs(upper - u) <= 1e-7 * span))[:n]
    residual = residuals(u)
    m = residual.size
    variance = float(residual @ residual) / max(m - n - shifts, 1)
    # the covariance of the coefficients with the breakaway shifts accounted for (the block of
    # the full inverse), and the identifiability of the coefficients alone
    covariance_u = (variance * np.linalg.pinv(jacobian.T @ jacobian))[:n, :n]
    jacobian = jacobian[:, :n]
    singular = np.linalg.svd(jacobian, compute_uv=False)
    _, _, vt = np.linalg.svd(jacobian, full_matrices=False)
    values = model.values_of(u)
    derivative = np.where(linear, np.maximum(np.abs(initial), 1.0), values)  # d value / d u
    stderr = np.sqrt(np.clip(np.diag(covariance_u), 0.0, None)) * np.abs(derivative)
    stderr = np.where(at_bound, np.nan, stderr)   # a bound, not a minimum: no standard error
    spread_u = np.sqrt(np.clip(np.diag(covariance_u), 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        correlation = covariance_u / np.outer(spread_u, spread_u)
    correlation = np.where(np.isfinite(correlation), correlation, 0.0)
    identifiable, not_identifiable = identifiability(singular, vt, math.sqrt(variance), spread_u, at_bound, paths)
    units = []
    for path in paths:
        dimension = SWEEPABLE[path].dimension
        units.append(DIMENSIONS[dimension].si_unit if dimension else "1")
    per_run, start_ups, model_speeds = _per_run(runs, residual)
    # the noise of all runs together: each run's estimate weighted by its samples
    noise = math.sqrt(sum(noise_level(run.speed) ** 2 * run.speed.size for run in runs) / sum(r.speed.size for r in runs))
    chi_square = variance / noise**2 if noise > 0 else math.inf
    return FitResult(paths, initial.tolist(), values.tolist(), stderr.tolist(), units, correlation, per_run,
                     identifiable, not_identifiable, singular.tolist(), math.sqrt(variance),
                     [bool(b) for b in at_bound], noise, chi_square, start_ups, model_speeds)


def _fitted_paths(spec: DesignSpec, runs: Sequence[MeasuredRun],
                  parameters: Sequence[str]) -> tuple[list[str], list[Any]]:
    """The dotted spec paths of ``parameters`` and each run's point inputs, the fit's arguments
    refused where they cannot be fitted (none named, one named twice, no run, a run's point not
    in the spec)."""
    paths = [parameter_path(name) for name in parameters]
    if not paths:
        raise InputError(f"name the coefficients to fit, e.g. {', '.join(ALIASES)} (comma-separated)")
    if len(set(paths)) != len(paths):
        raise InputError("a parameter is named twice")
    if not runs:
        raise InputError("no measured run to fit to")
    names = [p.name for p in spec.operating_points]
    bases = []
    for run in runs:
        if run.point not in names:
            raise InputError(f"{run.file}: {no_point_message(str(run.point), names)}")
        bases.append(spec.point_inputs(names.index(run.point)))
    return paths, bases


#: [s] per unit of a breakaway shift in the fit
_SHIFT_SCALE = 1e-3


@dataclass(frozen=True)
class _RunsModel:
    """The runs as the exact engine predicts them with the fitted fields set from the fit's
    unknowns ``u``: the first ``len(paths)`` the fields (a linear field's relative step, a
    logarithmic one's log ratio to ``initial``), the last ``shifts`` each run's breakaway
    shift (in ms, :data:`_SHIFT_SCALE`)."""

    runs: Sequence[MeasuredRun]
    bases: list[Any]
    paths: list[str]
    initial: FloatArray
    linear: NDArray[np.bool_]
    shifts: int
    held: Cavitation

    def values_of(self, u: FloatArray) -> FloatArray:
        """The fitted fields' values (SI) at the unknowns ``u``."""
        u = u[:len(self.paths)]
        initial = self.initial
        return np.where(self.linear, initial + u * np.maximum(np.abs(initial), 1.0), initial * np.exp(u))

    def residuals(self, u: FloatArray) -> FloatArray:
        """The measured less the simulated speed [rad/s] on every run's samples, runs in order (the
        whole speed where the model never starts or cannot be built)."""
        from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
        from hydrocreep.model.parameters import SWEEPABLE, with_values

        values = self.values_of(u)
        offsets = u[len(self.paths):] * _SHIFT_SCALE if self.shifts else np.zeros(len(self.runs))
        settings = [(SWEEPABLE[path], float(v)) for path, v in zip(self.paths, values)]
        parts = []
        for run, base, offset in zip(self.runs, self.bases, offsets):
            transformer, fluid, conditions = with_values(base, settings)
            local = run.time - offset
            try:
                system = SlideSystem.from_design(transformer, fluid, conditions)
                if not system.breaks_away:
                    parts.append(run.speed)  # the model never starts: all of the speed is error
                    continue
                speed, _, _ = simulate_stick_slip(system, float(local[-1]), self.held).trace(np.maximum(local, 0.0))
                speed = np.where(local < 0.0, 0.0, speed)
            except InputError:
                parts.append(run.speed)
                continue
            parts.append(run.speed - speed)
        return np.concatenate(parts)


def _fit_bounds(spec: DesignSpec, paths: list[str], initial: FloatArray, linear: NDArray[np.bool_],
                shifts: int) -> tuple[FloatArray, FloatArray]:
    """The bounds of the fit's unknowns: a linear field within its valid interval (C_f below 1,
    T_c from 0), a logarithmic one within e^-8 to e^8 of its start and its valid interval, T_s
    above the spec's T_c (the breakaway impulse T_s - T_c stays positive), a breakaway shift
    within ±5 ms."""
    n = len(paths)
    scale = np.maximum(np.abs(initial), 1.0)
    valid_low = np.array([BY_PATH[path].low for path in paths])
    valid_high = np.array([BY_PATH[path].high for path in paths])
    with np.errstate(divide="ignore"):
        log_low = np.maximum(-8.0, np.log(np.maximum(valid_low, 0.0) / initial, where=~linear, out=np.full(n, -8.0)))
        log_high = np.minimum(8.0, np.log(valid_high / initial, where=~linear, out=np.full(n, 8.0)))
    lower = np.concatenate([np.where(linear, (valid_low - initial) / scale, log_low), np.full(shifts, -5.0)])
    upper = np.concatenate([np.where(linear, np.nextafter((valid_high - initial) / scale, -np.inf), log_high),
                            np.full(shifts, 5.0)])
    for k, path in enumerate(paths):
        if path == "transformer.loss_coefficients.mechanical":  # 0 <= C_f < 1
            one = max(abs(initial[k]), 1.0)
            lower[k], upper[k] = (0.0 - initial[k]) / one, (0.999 - initial[k]) / one
        elif path == "transformer.coulomb_friction_torque":
            lower[k] = -initial[k] / max(abs(initial[k]), 1.0)
        elif path == "transformer.static_friction_torque":
            # the breakaway impulse T_s - T_c must stay positive (invalid-friction below it)
            T_c = spec.transformer.coulomb_friction_torque
            if T_c is not None and "transformer.coulomb_friction_torque" not in paths and 0 < T_c < initial[k]:
                lower[k] = math.log(T_c / initial[k])
    return lower, upper


def _least_squares(residuals: Any, fields: int, shifts: int, lower: FloatArray, upper: FloatArray, loss: str,
                   starts: int, seed: int, start_ended: Callable[[], None]) -> Any:
    """The lowest-cost of ``starts`` bounded least-squares fits (``scipy.optimize.least_squares``,
    at most :data:`MAX_NFEV` trial evaluations each) of ``fields + shifts`` unknowns, the first
    from 0, each other with the fields' unknowns drawn from a normal distribution (sd 0.3,
    ``seed``) inside their bounds; ``start_ended()`` is called as each start ends."""
    from scipy.optimize import least_squares

    rng = np.random.default_rng(seed)
    best = None
    for attempt in range(max(1, starts)):
        start = np.zeros(fields + shifts)
        if attempt:
            start[:fields] = np.clip(rng.normal(0.0, 0.3, fields), lower[:fields] + 1e-9, upper[:fields] - 1e-9)
        result = least_squares(residuals, start, bounds=(lower, upper), loss=loss, x_scale=1.0, diff_step=1e-6,
                               xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=MAX_NFEV)
        start_ended()
        if best is None or result.cost < best.cost:
            best = result
    assert best is not None
    return best


def _per_run(runs: Sequence[MeasuredRun],
             residual: FloatArray) -> tuple[list[tuple[str, str, float]], list[StartUpMetrics], list[FloatArray]]:
    """Per run: (file, point, RMS error [rad/s]), the paper's metrics (Tables 4, 5) of the fitted
    model against it, and the fitted model's speed on its samples [rad/s]."""
    per_run, start_ups, model_speeds = [], [], []
    offset = 0
    for run in runs:
        part = residual[offset:offset + run.time.size]
        offset += run.time.size
        per_run.append((run.file, str(run.point), float(np.sqrt(np.mean(part**2)))))
        model_speeds.append(run.speed - part)
        start_ups.append(sampled_start_up(run, model_speeds[-1]))
    return per_run, start_ups, model_speeds


def identifiability(singular: NDArray[Any], vt: NDArray[Any], noise: float, spread: NDArray[Any], at_bound: Any,
                    paths: Sequence[str]) -> tuple[list[str], list[str]]:
    """``(identifiable, not identifiable)`` from the singular values ``singular`` and right
    singular vectors ``vt`` of a Jacobian in log units (a step of 1 in a column is a change of
    the parameter by a factor e): a direction whose standard error ``noise / singular``
    exceeds :data:`IDENTIFIABLE_SPREAD` is a combination left open; a parameter is identifiable
    when it is in none, its own standard error ``spread`` [log units] is within the same limit
    and it is not ``at_bound``.

    Parameters
    ----------
    singular
        the Jacobian's singular values, in log units, shape (parameters,)
    vt
        its right singular vectors, one a row, shape (parameters, parameters)
    noise
        the residual's standard deviation, in the residual's unit
    spread
        each parameter's standard error, [log units], shape (parameters,)
    at_bound
        whether each parameter ended at a bound (bool), shape (parameters,)
    paths
        the parameters' spec paths

    Returns
    -------
    identifiable : list[str]
        list of the paths the runs decide
    open : list[str]
        list of the paths they leave open
    """
    open_directions = [vt[k] for k in range(len(singular))
                       if singular[k] == 0 or noise / singular[k] > IDENTIFIABLE_SPREAD]
    involved = {k for direction in open_directions for k in np.nonzero(np.abs(direction) > 0.3)[0]}
    not_identifiable = []
    for direction in open_directions:
        members = [k for k in np.argsort(-np.abs(direction)) if abs(direction[k]) > 0.3]
        terms = " ".join(f"{direction[k]:+.2f} ln {paths[k]}" for k in members)
        not_identifiable.append(f"{' and '.join(paths[k] for k in members)} (the combination {terms} is left open)")
    identifiable = [paths[k] for k in range(len(paths))
                    if k not in involved and spread[k] <= IDENTIFIABLE_SPREAD and not at_bound[k]]
    return identifiable, not_identifiable


def fitted_spec_text(text: str, result: FitResult, files: Sequence[str], date: str) -> str:
    """The spec's text with each fitted value in place of the old one, commented with where it
    came from; everything else as written (a YAML round trip, :mod:`hydrocreep.specfile.rewrite`).

    Parameters
    ----------
    text
        the spec's text
    result
        FitResult, the fitted values (SI)
    files
        the runs' files, named in the comment
    date
        the day of the fit (ISO), named in the comment

    Returns
    -------
    text : str
        the spec's text with the fitted values
    """
    from hydrocreep.specfile.rewrite import Replacement, replace_values

    replacements = {}
    for path, value, error, unit in zip(result.parameters, result.values, result.stderr, result.units):
        shown: str | float = f"{value:.6g} {unit}" if unit != "1" else float(f"{value:.6g}")
        note = f"fitted to {', '.join(files)} on {date}, standard error {error:.2g}{'' if unit == '1' else ' ' + unit}"
        replacements[path] = Replacement(shown, note)
    return replace_values(text, replacements)


def _check_arguments(runs: Any, parameters: Any, point: Any, breakaway_time: Any, loss: Any) -> None:
    """:func:`fit`'s arguments of the wrong type, refused naming each (:mod:`hydrocreep.model.arguments`)."""
    from hydrocreep.errors import ArgumentError
    from hydrocreep.model import arguments

    if not isinstance(runs, (str, os.PathLike, MeasuredRun)):
        if not isinstance(runs, Sequence) or isinstance(runs, bytes):
            raise ArgumentError("runs", f"expected a CSV path, a measured run or a list of them, got {runs!r:.80}")
        for k, run in enumerate(runs):
            if not isinstance(run, MeasuredRun):
                arguments.path(f"runs[{k}]", run)
    if not isinstance(parameters, str):
        if not isinstance(parameters, Sequence):
            raise ArgumentError("parameters", f"expected 'T_s,J' or a list of names, got {parameters!r:.80}")
        for k, name in enumerate(parameters):
            arguments.text(f"parameters[{k}]", name)
    arguments.text("point", point, none=True)
    arguments.text("loss", loss)
    if breakaway_time != "auto":
        try:
            arguments.number("breakaway_time", breakaway_time, low=0.0, none=True, unit="s")
        except ArgumentError:
            raise ArgumentError("breakaway_time", "expected the breakaway's time in the run, a number of seconds "
                                                  f"(0.05), a time ('50 ms'), 'auto' or None, got "
                                                  f"{breakaway_time!r:.80}") from None


def _si_breakaway_time(breakaway_time: Any) -> Any:
    """``breakaway_time`` in seconds where it is a time with its unit (``"50 ms"``, a pint
    quantity: :mod:`hydrocreep.specfile.argument_units`); ``"auto"`` and the rest as they are."""
    from hydrocreep.errors import ArgumentError
    from hydrocreep.specfile.argument_units import si_value

    if breakaway_time == "auto":
        return breakaway_time
    try:
        return si_value("breakaway_time", breakaway_time, "time")
    except ArgumentError as error:
        raise ArgumentError("breakaway_time", f"{str(error).split(': ', 1)[1]}, or 'auto'") from None


def fit(spec: Any, runs: str | os.PathLike[str] | MeasuredRun | Sequence[str | os.PathLike[str] | MeasuredRun],
        parameters: str | Sequence[str], *, point: str | None = None, breakaway_time: float | str | None = None,
        cavitation: Cavitation | str | None = None, loss: str = "linear",
        progress: Callable[[int, int], None] | None = None) -> FitResult:
    """Fit ``parameters`` of ``spec`` to measured start-ups, as ``hydrocreep fit`` does.

    ``runs`` are CSV paths (read at ``point``, default the spec's first, with the breakaway at
    ``breakaway_time``: None for the file's t = 0, a time (seconds, or with its unit: ``"50 ms"``,
    a pint quantity), or ``"auto"``, which is then fitted too) or runs already read (:func:`hydrocreep.studies.rig.read_run`). A path that is not a
    spec or not a run raises :class:`~hydrocreep.errors.HydrocreepError` naming it.

    Parameters
    ----------
    spec
        str, os.PathLike, DesignSpec or mapping
        A path, a spec, a mapping or the SI design objects, as :func:`hydrocreep.judge` takes.
    runs
        path, MeasuredRun or a sequence of them
        Rig runs: CSV files (read below) or runs already read.
    parameters
        str or sequence of str
        ``"T_s,J"`` or a list: dotted spec paths or the symbols of :data:`ALIASES`.
    point
        str, optional
        The operating point the runs were taken at; default: the spec's first.
    breakaway_time
        float, str or pint quantity, optional
        Where the breakaway is in each file (above).
    cavitation
        str, optional
        The load's cavitation model; default: the spec's.
    loss
        str
        The least squares' loss: ``linear``, ``soft_l1``, ``huber`` or ``cauchy``.
    progress
        callable, optional
        ``progress(done, total)``, told each evaluation of the model on the runs, of the most the
        fit can still take (a total that never rises and ends at the evaluations made).

    Returns
    -------
    result : FitResult
        FitResult
        The fitted values in SI with their standard errors, correlations and residual.

    Examples
    --------
    >>> import hydrocreep
    >>> result = hydrocreep.fit("configs/prototype.yaml", "docs/rig/prototype-low-flow-synthetic.csv",
    ...                         "J", breakaway_time=0.05)                         # doctest: +SKIP
    >>> result.to_dataframe()                                                     # doctest: +SKIP
    """
    from hydrocreep.model import arguments
    from hydrocreep.specfile.coercion import as_design_spec
    from hydrocreep.studies.rig import read_run

    breakaway_time = _si_breakaway_time(breakaway_time)
    _check_arguments(runs, parameters, point, breakaway_time, loss)
    arguments.callable_or_none("progress", progress)
    design = as_design_spec(spec)
    chosen = point if point is not None else design.operating_points[0].name
    listed = [runs] if isinstance(runs, (str, os.PathLike, MeasuredRun)) else list(runs)
    measured = [run if isinstance(run, MeasuredRun) else read_run(run, chosen, breakaway_time) for run in listed]
    names = [name.strip() for name in parameters.split(",")] if isinstance(parameters, str) else list(parameters)
    return fit_runs(design, measured, [name for name in names if name], cavitation=cavitation, loss=loss,
                    fit_breakaway=breakaway_time == "auto", progress=progress)

"""The draws of a tolerance study: the units built to a spec, sampled from its tolerances, and
their closed-form judgement.

The toleranced fields (:mod:`hydrocreep.specfile.tolerances`) are drawn in chunks of :data:`CHUNK`
draws. A chunk's uniform numbers depend on the seed and the chunk's index only, never on which
process or in which order it is judged:

- ``random``: chunk k draws from ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(k,)))``,
  the k-th child that ``SeedSequence(seed).spawn`` gives;
- ``sobol``: one scrambled Sobol' sequence (scipy.stats.qmc) of the seed, chunk k its points
  ``k CHUNK .. (k+1) CHUNK - 1`` (fast-forwarded); a power of two of samples keeps its balance;
- ``lhs``: one Latin hypercube of all the samples (scipy.stats.qmc), cut into the chunks.

So the same seed gives the same numbers to the last bit, however the chunks are spread. Each
field acts on the solver's inputs through its sweep parameter bound to the spec; a draw that is
no machine the model holds for (:mod:`hydrocreep.model.validity`) is drawn again from a stream of
its own (:func:`redraws`); a throttle load is linearised at each draw's own operating point
(docs/derivations.md section 9) and judged by the closed form (Eq. 15-36).

The creep probability study (:mod:`hydrocreep.studies.uncertainty`) and the Sobol' indices
(:mod:`hydrocreep.studies.sensitivity`) judge these draws; this module imports neither.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NoReturn, cast

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError
from hydrocreep.model.assessment import VERDICTS, CreepAssessment, Verdict, assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from hydrocreep.model.modes import SAMPLERS, Sampler
from hydrocreep.model.validity import Validity, check, check_assessment
from hydrocreep.specfile.models import DesignSpec
from hydrocreep.specfile.tolerances import DrawError, Tolerance

if TYPE_CHECKING:
    from hydrocreep.specfile.loader import LoadedSpec

__all__ = [
    "CHUNK",
    "MEMORY_LIMIT",
    "chunk_sizes",
    "uniform_chunk",
]

FloatArray = NDArray[np.float64]

#: Draws judged in one vectorised call (and the unit of work of a cluster).
CHUNK = 65_536
#: The most memory a study may hold at once [bytes]: 20,300,000 draws of any number of points
#: with the ``random`` or ``sobol`` sampler fit (10,100,000 on a cluster, which hands a pass's
#: results back at once), 2,790,000 of a Latin hypercube of 8 tolerances.
MEMORY_LIMIT = 512 * 2**20
#: Memory a draw of the work unit being judged takes at one point, its inputs and every
#: intermediate of Eq. 15-36 [bytes] (tracemalloc: about 500).
JUDGING_BYTES = 640
#: The verdict codes (:data:`~hydrocreep.model.assessment.VERDICTS`) that count as creep.
_CREEP_CODES = (VERDICTS.index(Verdict.CREEPS), VERDICTS.index(Verdict.UNSTABLE))


def chunk_sizes(samples: int) -> list[int]:
    """The sizes of the chunks of ``samples`` draws: full chunks and the rest.

    Parameters
    ----------
    samples
        the number of draws

    Returns
    -------
    sizes : list[int]
        list of the chunks' sizes, in draws
    """
    full, rest = divmod(samples, CHUNK)
    return [CHUNK] * full + ([rest] if rest else [])


def uniform_chunk(sampler: Sampler, seed: int, index: int, size: int, dimensions: int,
                  block: FloatArray | None = None, start: int = 0) -> FloatArray:
    """Rows ``start .. size - 1`` of chunk ``index`` of the uniform numbers in (0, 1), shape
    ``(size - start, dimensions)``, drawn without drawing the rows before them: the random
    stream is advanced past them (a PCG64 double takes one 64-bit draw) and the Sobol' sequence
    fast-forwarded. ``block`` is those rows of the Latin hypercube of all draws (``lhs`` cannot
    be drawn by chunk).

    Parameters
    ----------
    sampler
        Sampler, ``random``, ``sobol`` or ``lhs``
    seed
        the study's seed
    index
        the chunk's index
    size
        the chunk's size, in draws
    dimensions
        the number of toleranced fields
    block
        the chunk's rows of the Latin hypercube (``lhs``), or None
    start
        the first row drawn

    Returns
    -------
    u : FloatArray
        uniform numbers in (0, 1), [-], shape (size - start, dimensions)
    """
    rows = size - start
    if sampler == "random":
        stream = np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(index,)))  # default_rng's
        if start:
            stream.advance(start * dimensions)
        return np.random.Generator(stream).random((rows, dimensions))
    if sampler == "sobol":
        from scipy.stats import qmc

        engine = qmc.Sobol(dimensions, scramble=True, seed=np.random.default_rng(np.random.SeedSequence(seed)))
        if index * CHUNK + start:
            engine.fast_forward(index * CHUNK + start)
        with warnings.catch_warnings():  # the balance warning is about the whole, said in the docs
            warnings.simplefilter("ignore", UserWarning)
            return cast(FloatArray, engine.random(rows))
    if sampler == "lhs":
        assert block is not None and block.shape == (rows, dimensions)
        return block
    raise InputError(f"sampler is one of {', '.join(SAMPLERS)}; got {sampler!r}")


def latin_hypercube(seed: int, samples: int, dimensions: int) -> FloatArray:
    """All the draws of the ``lhs`` sampler.

    Parameters
    ----------
    seed
        the study's seed
    samples
        the number of draws
    dimensions
        the number of toleranced fields

    Returns
    -------
    u : FloatArray
        uniform numbers in (0, 1), [-], shape (samples, dimensions)
    """
    from scipy.stats import qmc

    return cast(FloatArray, qmc.LatinHypercube(dimensions, seed=np.random.default_rng(np.random.SeedSequence(seed))).random(samples))


Inputs = tuple[Transformer, Fluid, OperatingConditions]


def _nominal(spec: DesignSpec, tolerance: Tolerance, index: int) -> float:
    """The field's value in the spec (at point ``index`` for a field of the points), SI."""
    if tolerance.condition:
        if tolerance.name == "load_flow":
            return spec.load_flow(index)  # a throttle's operating flow where it sets the flow
        return float(getattr(spec.operating_points[index], tolerance.name))
    holder: Any = spec
    for part in tolerance.path.split("."):
        holder = getattr(holder, part)
    if holder is None:
        raise DrawError(tolerance.path, "the spec gives no nominal value")
    return float(holder)

#: Times a draw that is not a machine is drawn again before the study is refused.
MAX_REDRAWS = 32

#: A function giving fresh uniform numbers for some rows of a work unit: ``redraw(attempt, rows)``.
Redraw = Callable[[int, NDArray[np.intp]], FloatArray]


def redraws(seed: int, index: int, start: int, stop: int, dimensions: int, point: int) -> Redraw:
    """Fresh uniform numbers for rows ``rows`` (relative to ``start``) of chunk ``index`` at
    point ``point``, attempt ``attempt``: a stream of its own for each (chunk, point, attempt),
    advanced to the row, so a draw's replacement does not depend on how the draws are batched.

    Parameters
    ----------
    seed
        the study's seed
    index
        the chunk's index
    start, stop
        the chunk's rows drawn, ``start .. stop - 1``
    dimensions
        the number of toleranced fields
    point
        the operating point's index

    Returns
    -------
    redraw : Redraw
        ``redraw(attempt, rows)``: fresh uniform numbers in (0, 1) for ``rows``, [-], shape (len(rows), dimensions)
    """
    def redraw(attempt: int, rows: NDArray[np.intp]) -> FloatArray:
        bits = np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(index, point, attempt + 1, 0x7265)))
        if start:
            bits.advance(start * dimensions)  # a double takes one 64-bit draw
        return np.random.Generator(bits).random((stop - start, dimensions))[rows]
    return redraw


@dataclass(frozen=True)
class Draws:
    """The judged draws of one point: their inputs (a throttle at its operating flow), the closed
    form's judgement, and the draws rejected as no machine (``rejected``: how many times a draw
    was drawn again; ``reasons``: per reason, the draws it rejected)."""

    inputs: Inputs
    assessment: CreepAssessment
    rejected: int = 0
    reasons: dict[str, int] = dataclasses.field(default_factory=dict)


def _within_joint_limits(tolerance: Tolerance, base: Inputs) -> Tolerance:
    """A tolerance truncated to its field's limit set by another field at its nominal value: the
    swash angle short of pi - alpha_T/2 (Eq. 1). Where the other field is drawn too, a draw past
    the limit is rejected and drawn again (:func:`hydrocreep.model.validity.check`)."""
    from hydrocreep.model import geometry

    if tolerance.name == "swash_angle":
        limit = float(geometry.max_swash_angle(base[0].wrap_angle_T))
        return dataclasses.replace(tolerance, high=min(tolerance.high, limit))
    return tolerance


def _moved_inputs(spec: DesignSpec, index: int, override: tuple[str, float] | None) -> Inputs:
    """The solver inputs of point ``index``, with the field ``override`` names moved to its value."""
    from hydrocreep.model.parameters import SWEEPABLE, with_values
    from hydrocreep.studies.sweep import bind

    base = spec.point_inputs(index)
    if override is None:
        return base
    return with_values(base, [(bind(SWEEPABLE[override[0]], spec), override[1])])


def _nominal_validity(spec: DesignSpec, index: int, override: tuple[str, float] | None) -> Validity:
    """Whether point ``index`` (moved by ``override``) is a machine with a trustworthy closed form."""
    base = _moved_inputs(spec, index, override)
    validity = check(*base)
    if not validity.all_valid:
        return validity
    throttle = spec.load.throttle_coefficient if spec.load.type == "throttle" else None
    return check_assessment(assess_points(*(_linearised_throttle(base, throttle)[1] if throttle is not None else base)))


def _draws(spec: DesignSpec, index: int, tolerances: Sequence[Tolerance],
           override: tuple[str, float] | None = None) -> Callable[..., Draws]:
    """For uniform numbers ``u``: each draw's inputs (a throttle load at its operating flow, as
    the numerical engine takes them) and their closed-form judgement (the throttle linearised).
    ``override`` (a field's path and SI value) moves that field's nominal value first. Each field
    acts through its sweep parameter bound to the spec (:func:`hydrocreep.studies.sweep.bind`: the oil
    temperature as the viscosity of the spec's oil). A draw that is not a machine
    (:mod:`hydrocreep.model.validity`) is drawn again by ``redraw``, up to :data:`MAX_REDRAWS` times;
    without ``redraw`` it is refused."""
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.studies.sweep import bind

    parameters = [bind(SWEEPABLE[t.path], spec) for t in tolerances]
    base = _moved_inputs(spec, index, override)
    nominals = _nominals(spec, index, tolerances, parameters, override)
    tolerances = [_within_joint_limits(t, base) for t in tolerances]
    for tolerance, nominal in zip(tolerances, nominals):
        tolerance.check_nominal(nominal)
    throttle = spec.load.throttle_coefficient if spec.load.type == "throttle" else None
    return _PointDraws(base, parameters, tolerances, nominals, throttle, spec.operating_points[index].name)


def _nominals(spec: DesignSpec, index: int, tolerances: Sequence[Tolerance], parameters: Sequence[Any],
              override: tuple[str, float] | None) -> list[float]:
    """Each tolerance's nominal value (SI) at point ``index``, the field ``override`` names at its
    value; an override of the same quantity as a tolerance on another path is refused."""
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.studies.sweep import bind

    nominals = [_nominal(spec, t, index) for t in tolerances]
    if override is None:
        return nominals
    path, value = override
    moved = bind(SWEEPABLE[path], spec)
    for t, other in zip(tolerances, parameters):
        if other.field == moved.field and other.target == moved.target and other.path != moved.path:
            raise InputError(f"{path} and the tolerance on {t.path} are the same quantity; draw the curve "
                             f"against {t.path}")
    return [value if other.path == moved.path else nominal for other, nominal in zip(parameters, nominals)]


@dataclass(frozen=True)
class _PointDraws:
    """:func:`_draws` of one point: the nominal inputs ``base``, the drawn fields' bound sweep
    parameters, their tolerances and nominal values (SI), a throttle load's coefficient (None
    for another load) and the point's name."""

    base: Inputs
    parameters: Sequence[Any]
    tolerances: Sequence[Tolerance]
    nominals: Sequence[float]
    throttle: float | None
    name: str

    def columns(self, u: FloatArray) -> list[FloatArray]:
        """Each field's drawn values (SI) from its column of uniform numbers ``u``."""
        found = []
        for column, (tolerance, nominal) in enumerate(zip(self.tolerances, self.nominals)):
            values = tolerance.values(u[:, column], nominal)
            if not tolerance.truncate and np.any((values <= tolerance.low) | (values > tolerance.high)):
                raise DrawError(tolerance.path, "draws fall outside the field's valid range; keep truncate: true "
                                                "or narrow the tolerance")
            found.append(values)
        return found

    def judged(self, values: list[FloatArray]) -> tuple[Inputs, CreepAssessment | None, Validity]:
        """The draws' inputs, their judgement and validity (no judgement of draws that are no machine)."""
        from hydrocreep.model.parameters import with_values

        raw = with_values(self.base, list(zip(self.parameters, values)))
        valid = check(*raw)
        if not valid.all_valid:
            return raw, None, valid
        throttle = self.throttle
        if throttle is None:
            assessment = assess_points(*raw)
        else:
            assessment = _with_throttle_boundary(assess_points(*_linearised_throttle(raw, throttle)[1]), raw, throttle)
        return raw, assessment, check_assessment(assessment)

    def __call__(self, u: FloatArray, redraw: Redraw | None = None) -> Draws:
        """The judged draws of the uniform numbers ``u`` (one row a draw), those that are no
        machine drawn again by ``redraw``."""
        values = self.columns(u)
        raw, assessment, validity = self.judged(values)
        if validity.all_valid and assessment is not None:
            return Draws(raw, assessment)
        rows = np.arange(len(u))
        rejected, reasons = 0, dict[str, int]()
        for attempt in range(MAX_REDRAWS + 1):
            bad = ~np.broadcast_to(validity.valid, (len(rows),))
            if not bad.any():
                break
            rejected += int(np.count_nonzero(bad))
            for reason in validity.reasons:
                hit = int(np.count_nonzero(np.broadcast_to(reason.mask, bad.shape) & bad))
                if hit:
                    reasons[reason.path] = reasons.get(reason.path, 0) + hit
            rows = rows[bad]
            if redraw is None or attempt == MAX_REDRAWS:
                shown = ", ".join(f"{path} {count:,}" for path, count in sorted(reasons.items()))
                raise DrawError(None, f"point {self.name!r}: {rejected:,} draw(s) are no machine the model holds for "
                                      f"({shown}); narrow the tolerances")
            fresh = self.columns(redraw(attempt, rows))
            for column, replacement in zip(values, fresh):
                column[rows] = replacement
            _, _, validity = self.judged([column[rows] for column in values])
        raw, assessment, _ = self.judged(values)
        assert assessment is not None  # every draw is valid now
        return Draws(raw, assessment, rejected, reasons)


def _with_throttle_boundary(assessment: CreepAssessment, raw: Inputs, coefficient: float) -> CreepAssessment:
    """The draws' closed-form judgement with a throttle's lowest stable flow and speed those of the
    opening at which each draw's margin, re-linearised there, is 1 (:mod:`hydrocreep.model.throttle_boundary`);
    ``raw`` the draws' own inputs (their leakage, not the linearised one)."""
    from hydrocreep.model.throttle_boundary import throttle_boundary

    transformer, fluid, conditions = raw
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        found = throttle_boundary(assessment, transformer, fluid, conditions.supply_pressure, coefficient)
    return dataclasses.replace(assessment, lowest_stable_flow=found.flow, lowest_stable_speed=found.speed)


def _linearised_throttle(inputs: Inputs, coefficient: float) -> tuple[Inputs, Inputs]:
    """The inputs with the load flow at each draw's throttle operating flow, and with the
    throttle linearised there (:mod:`hydrocreep.model.loads`, docs/derivations.md section 9)."""
    from hydrocreep.model.loads import linearised_inputs, machine_throttle_points

    t, f, c = inputs
    found = machine_throttle_points(t, f.viscosity, c.swash_angle, c.supply_pressure, coefficient)
    linear_t, linear_c = linearised_inputs(t, c, found.leakage_coefficient, found.demand)
    return (t, f, dataclasses.replace(c, load_flow=found.flow)), (linear_t, f, linear_c)


def _refuse_overflow(spec: DesignSpec, index: int, loaded: LoadedSpec | None, message: str) -> NoReturn:
    """Raise the problem ``message`` of operating point ``index``: a located SpecError where the
    spec was loaded from a file, an InputError naming the point otherwise."""
    if loaded is None:
        raise InputError(f"point {spec.operating_points[index].name!r}: {message}")
    from hydrocreep.specfile.problems import SpecError, SpecProblem

    file, line = loaded.point_location(index)
    raise SpecError([SpecProblem(file, line, f"operating_points[{index}]", message)])

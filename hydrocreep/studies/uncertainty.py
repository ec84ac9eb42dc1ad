"""How sure a verdict is: the creep probability of the units built to a spec with tolerances.

Each operating point is judged by the closed form (Eq. 15-36, :func:`hydrocreep.model.assessment.assess_points`)
at ``samples`` draws of the toleranced fields (:mod:`hydrocreep.specfile.tolerances`), vectorised, in
chunks of :data:`~hydrocreep.studies.draws.CHUNK` draws (:mod:`hydrocreep.studies.draws`: a chunk's
uniform numbers depend on the seed and the chunk's index only, so the same seed gives the same
numbers to the last bit, however the chunks are spread). Every point is judged on the same draws
(common random numbers), so that points compare fairly.

The memory a study holds is bounded in bytes, not by a count of draws or points: a point keeps
:data:`KEPT_BYTES` a draw for its quantiles, the points are judged in groups that keep at most
:data:`GROUP_BYTES` together (one pass over the chunks a group, the uniform numbers drawn again
for each), and a study that would hold more than :data:`~hydrocreep.studies.draws.MEMORY_LIMIT`
(one point's draws, a Latin hypercube of all draws, the chunk being judged) is refused before any work.

The probability of creep is the fraction of draws whose verdict is ``creeps`` (or ``unstable``),
with the Wilson score interval at 95 % (docs/derivations.md, section 10); the quantiles of the margin
and of the lowest stable speed and flow are over the draws where they are defined. At ``nonlinear``
fidelity (the default, :data:`hydrocreep.model.modes.DEFAULT_FIDELITY`) each draw's verdict, margin k*
(:func:`hydrocreep.engines.fidelity.nonlinear_judgements`, section 12) and lowest stable flow and speed
(:func:`hydrocreep.engines.creep_boundary.lowest_stable_flows`, section 19) are the exact engine's, and
the closed form's (Z/Z0, Eq. 35, 36) are kept beside them; at ``linear`` they are the closed form's
(a unit that never breaks away has none); a quantile is the empirical one, a value a drawn
unit has ("99 % of units run without creep above X": at least 99 % of the draws have a lowest stable
flow at or below X). With ``sensitivity`` each point also has the Sobol' indices of its margin
(:mod:`hydrocreep.studies.sensitivity`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError, LimitError
from hydrocreep.model.assessment import VERDICTS, CreepAssessment, Verdict, assess_points
from hydrocreep.model.modes import DEFAULT_FIDELITY, SAMPLERS, Fidelity, Sampler, mode
from hydrocreep.specfile.models import DesignSpec
from hydrocreep.specfile.tolerances import DrawError, Tolerance
from hydrocreep.studies.draws import (
    _CREEP_CODES,
    CHUNK,
    JUDGING_BYTES,
    MEMORY_LIMIT,
    FloatArray,
    Inputs,
    _draws,
    _nominal_validity,
    _refuse_overflow,
    chunk_sizes,
    latin_hypercube,
    redraws,
    uniform_chunk,
)
from hydrocreep.studies.sensitivity import Sensitivity, check_sensitivity_memory, require_salib, sobol_sensitivity

if TYPE_CHECKING:
    from hydrocreep.specfile.loader import LoadedSpec

__all__ = [
    "GROUP_BYTES",
    "KEPT_BYTES",
    "QUANTILES",
    "SAMPLERS",
    "PointUncertainty",
    "UncertaintyStudy",
    "point_groups",
    "uncertainty",
    "wilson_interval",
]


#: Draws a work unit of the piston fidelity holds (each costs about a second).
FIDELITY_BLOCK = 256
#: Draws a work unit of the nonlinear fidelity holds: the exact engine simulates a unit's draws
#: as one set of arrays (:mod:`hydrocreep.engines.exact_batch`, about 0.1 ms a draw), and its
#: cost a call falls with the draws it holds.
NONLINEAR_BLOCK = 4096
#: The memory the draws of the points judged together may keep [bytes] (at least one point is).
GROUP_BYTES = 64 * 2**20
#: Memory a draw keeps at a point for the quantiles: its margin, lowest stable flow and speed
#: (float64) [bytes]; twice that at ``nonlinear``, which keeps the closed form's beside the engine's.
KEPT_BYTES = 24
#: Memory a draw of the work unit being judged takes at each further point of its group (its
#: results until they are kept, and what each point of a work unit leaves: about 75) [bytes];
#: at the first, :data:`hydrocreep.studies.draws.JUDGING_BYTES`.
_JUDGED_BYTES = 96
#: Memory a draw takes a tolerance while the Latin hypercube of all draws is made (its numbers,
#: its permutations and their difference, float64), and kept after (its numbers) [bytes].
_HYPERCUBE_MADE_BYTES, _HYPERCUBE_KEPT_BYTES = 24, 8
#: The quantiles reported, as the JSON keys write them.
QUANTILES = (0.01, 0.05, 0.5, 0.95, 0.99)


@dataclass(frozen=True)
class PointUncertainty:
    """One operating point over the draws. Quantile arrays follow :data:`QUANTILES`, SI."""

    point: str
    samples: int
    creeps: int
    creep_probability: float
    creep_probability_interval: tuple[float, float]
    verdict_counts: dict[Verdict, int]
    margin_quantiles: FloatArray
    lowest_stable_flow_quantiles: FloatArray
    lowest_stable_speed_quantiles: FloatArray
    nominal_margin: float
    sensitivity: list[Sensitivity] | None = None
    sensitivity_of: str = "margin"
    #: draws that were no machine the model holds for (hydrocreep.model.validity), drawn again: how
    #: many times, and per reason (a quantity's path or a joint constraint) how many
    rejected_draws: int = 0
    rejection_reasons: dict[str, int] = dataclasses.field(default_factory=dict)
    #: where the quantiles above are the exact engine's (``nonlinear``): the closed form's of the
    #: same draws (Z/Z0, Eq. 35, 36), in the same order; None where the quantiles are the closed form's
    linear_margin_quantiles: FloatArray | None = None
    linear_lowest_stable_flow_quantiles: FloatArray | None = None
    linear_lowest_stable_speed_quantiles: FloatArray | None = None
    #: the nominal design's closed-form Z/Z0 where ``nominal_margin`` is the engine's k*
    linear_nominal_margin: float | None = None
    #: the draws that do not creep but fail, by cause (:func:`_not_starting`; no draw has two):
    #: friction data that contradict each other (T_c >= T_s, verdict ``invalid-friction``), ...
    invalid_friction: int = 0
    #: ... a supply torque that cannot overcome T_s at any angle (verdict ``no-breakaway``), ...
    no_breakaway: int = 0
    #: ... or a rotor angle at which the pistons facing port A cannot break the rotor away at rest
    #: (rule ``cannot-start`` of each unit; at ``piston``, also the pistons' ``no-breakaway`` there)
    cannot_start: int = 0
    #: the draws whose lowest stable flow is defined: those its quantiles are over
    lowest_stable_flow_samples: int = 0

    @property
    def not_starting(self) -> int:
        """The draws that do not creep but cannot start or cannot be judged: the three causes'
        sum (:attr:`invalid_friction`, :attr:`no_breakaway`, :attr:`cannot_start`), what judge's
        creep-probability gate counts as failing beside :attr:`creeps`."""
        return self.invalid_friction + self.no_breakaway + self.cannot_start

    @property
    def on_engine(self) -> bool:
        """Whether the margin and lowest-stable quantiles are the exact engine's."""
        return self.linear_margin_quantiles is not None

    @property
    def failing_units_interval(self) -> tuple[float, float]:
        """The Wilson 95 % interval of the share of the units that creep or cannot start
        (:attr:`creeps` and :attr:`not_starting`), [-]: what judge's creep-probability gate
        compares with ``max_creep_probability``."""
        return wilson_interval(self.creeps + self.not_starting, self.samples)


@dataclass(frozen=True)
class UncertaintyStudy:
    """Every operating point of a spec over the same draws."""

    spec: DesignSpec
    tolerances: list[Tolerance]
    samples: int
    seed: int
    sampler: Sampler
    points: list[PointUncertainty]
    fidelity: Fidelity = DEFAULT_FIDELITY

    @property
    def quantiles(self) -> tuple[float, ...]:
        """The levels of the quantile arrays of each point (:data:`QUANTILES`)."""
        return QUANTILES


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion k/n:
    ``(k + z^2/2 ± z sqrt(k (n-k)/n + z^2/4)) / (n + z^2)``, z the normal quantile of
    (1 + confidence)/2. Written out rather than taken from ``scipy.stats.binomtest``, which gives
    the same interval (the tests compare them), because importing scipy.stats costs 0.9 s here,
    longer than judging a million draws.

    Parameters
    ----------
    successes
        k, the draws that creep
    trials
        n, the draws
    confidence
        the interval's confidence level, [-]

    Returns
    -------
    low : float
        the interval's lower end, [-]
    high : float
        its upper end, [-]
    """
    from scipy.special import ndtri

    z = float(ndtri(0.5 + confidence / 2.0))
    k, n = float(successes), float(trials)
    centre, half = k + z * z / 2.0, z * math.sqrt(k * (n - k) / n + z * z / 4.0)
    return max(0.0, (centre - half) / (n + z * z)), min(1.0, (centre + half) / (n + z * z))


# --- the study ----------------------------------------------------------------------------------

def study_bytes(samples: int, dimensions: int, sampler: Sampler, together: int = 1, step: int = CHUNK,
                copies: int = 1, kept_bytes: int = KEPT_BYTES) -> int:
    """The memory [bytes] a study of ``samples`` draws of ``dimensions`` tolerances holds while it
    judges ``together`` points on each pass over the chunks, in work units of ``step`` draws: the
    kept draws (``copies`` 2 where a cluster hands back a pass's results all at once), the chunk
    being judged and, with ``lhs``, the hypercube of all draws (more while it is made than after);
    ``kept_bytes`` what a draw keeps at a point (:data:`KEPT_BYTES`, twice that on the engine).

    Parameters
    ----------
    samples
        the draws
    dimensions
        the number of tolerances
    sampler
        Sampler, ``random``, ``sobol`` or ``lhs``
    together
        the points judged on each pass
    step
        the draws of a work unit
    copies
        2 where a cluster hands back a pass's results at once, else 1
    kept_bytes
        what a draw keeps at a point, [bytes]

    Returns
    -------
    size : int
        the memory, [bytes]
    """
    unit = min(step, samples)
    judging = JUDGING_BYTES * unit + _JUDGED_BYTES * unit * together
    kept = kept_bytes * copies * together * samples
    if sampler != "lhs":
        return kept + judging
    made = _HYPERCUBE_MADE_BYTES * dimensions * samples
    return max(made, _HYPERCUBE_KEPT_BYTES * dimensions * samples + kept + judging)


def point_groups(samples: int, points: int, dimensions: int, sampler: Sampler, step: int = CHUNK,
                 copies: int = 1, kept_bytes: int = KEPT_BYTES) -> list[range]:
    """The operating points judged together on each pass over the draws: as many as keep at most
    :data:`GROUP_BYTES` together (at least one), in groups of even size. A study that would hold
    more than :data:`~hydrocreep.studies.draws.MEMORY_LIMIT` with one point a pass is refused,
    with the samples that fit.

    Parameters
    ----------
    samples
        the draws
    points
        the number of operating points
    dimensions
        the number of tolerances
    sampler
        Sampler, ``random``, ``sobol`` or ``lhs``
    step
        the draws of a work unit
    copies
        2 where a cluster hands back a pass's results at once, else 1
    kept_bytes
        what a draw keeps at a point, [bytes]

    Returns
    -------
    groups : list[range]
        list of ranges of point indices, one a pass
    """
    need = study_bytes(samples, dimensions, sampler, 1, step, copies, kept_bytes)
    if need > MEMORY_LIMIT:
        fits = samples
        while fits > 1 and study_bytes(fits, dimensions, sampler, 1, step, copies, kept_bytes) > MEMORY_LIMIT:
            fits = max(1, fits * MEMORY_LIMIT // study_bytes(fits, dimensions, sampler, 1, step, copies, kept_bytes))
        kept = f"{kept_bytes * copies} bytes a draw for the quantiles"
        if copies > 1:
            kept += f", {copies} copies as a cluster hands back a pass's results at once"
        if sampler == "lhs":
            kept += f" and {_HYPERCUBE_MADE_BYTES * dimensions} while the Latin hypercube of {dimensions} tolerances is made"
        raise LimitError(f"a study of {samples:,} samples needs {need / 2**20:,.0f} MiB ({kept}), more than its "
                         f"limit of {MEMORY_LIMIT / 2**20:,.0f} MiB: take at most {fits:,} samples"
                         + (" (or the random or sobol sampler, which draw by chunk)" if sampler == "lhs" else ""))
    point_bytes = kept_bytes * copies * samples
    room = MEMORY_LIMIT - study_bytes(samples, dimensions, sampler, 0, step, copies, kept_bytes)
    together = max(1, min(points, GROUP_BYTES // point_bytes, room // point_bytes))
    count = -(-points // together)
    size = -(-points // count)
    return [range(start, min(start + size, points)) for start in range(0, points, size)]


#: The causes a draw that does not creep fails by, as :func:`_not_starting` counts them: the rule
#: judge fails such a design with.
_CAUSES = ("invalid-friction", "no-breakaway", "cannot-start")

#: What a work unit gives for one point: the verdict counts, each draw's margin, lowest stable
#: flow and speed, (how many draws were rejected as no machine, how many per reason), where
#: those are the engine's, the closed form's margin, lowest stable flow and speed (else None),
#: and the draws that do not creep but fail, by cause (:func:`_not_starting`).
ChunkResult = tuple[NDArray[np.int64], FloatArray, FloatArray, FloatArray, tuple[int, dict[str, int]],
                    tuple[FloatArray, FloatArray, FloatArray] | None, NDArray[np.int64]]


@dataclass
class _Kept:
    """What one point keeps of its draws: the verdict counts, and each draw's values for the
    quantiles, written at the draw's index (so the order the work units finish in is immaterial)."""

    counts: NDArray[np.int64]
    margin: FloatArray
    flow: FloatArray
    speed: FloatArray
    rejected: int
    reasons: dict[str, int]
    #: the closed form's margin, flow and speed where the three above are the engine's
    linear: tuple[FloatArray, FloatArray, FloatArray] | None = None
    #: the draws that do not creep but fail, by cause, in the order of :data:`_CAUSES`
    not_starting: NDArray[np.int64] = dataclasses.field(default_factory=lambda: np.zeros(len(_CAUSES), dtype=np.int64))

    @classmethod
    def empty(cls, samples: int, on_engine: bool = False) -> _Kept:
        linear = (np.empty(samples), np.empty(samples), np.empty(samples)) if on_engine else None
        return cls(np.zeros(len(VERDICTS), dtype=np.int64), np.empty(samples), np.empty(samples), np.empty(samples),
                   0, {}, linear)

    def add(self, offset: int, found: ChunkResult) -> None:
        counts, margin, flow, speed, (rejected, reasons), linear, not_starting = found
        self.counts += counts
        self.rejected += rejected
        self.not_starting = self.not_starting + not_starting
        for reason, count in reasons.items():
            self.reasons[reason] = self.reasons.get(reason, 0) + count
        pairs = [(self.margin, margin), (self.flow, flow), (self.speed, speed)]
        if self.linear is not None and linear is not None:
            pairs.extend(zip(self.linear, linear))
        for kept, values in pairs:
            kept[offset:offset + len(values)] = values

    def quantiles(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray | None, FloatArray | None,
                                 FloatArray | None]:
        """The quantiles of the margin, flow and speed, then of the closed form's (None where the
        first three are the closed form's); sorting the kept draws in place, with no copy."""
        linear = [None, None, None] if self.linear is None else [_quantiles(values) for values in self.linear]
        return (_quantiles(self.margin), _quantiles(self.flow), _quantiles(self.speed), *linear)


def judge_chunk(spec: DesignSpec, tolerances: Sequence[Tolerance], sampler: Sampler, seed: int, index: int, size: int,
                block: FloatArray | None = None, rows: tuple[int, int] | None = None, fidelity: Fidelity = Fidelity.LINEAR,
                override: tuple[str, float] | None = None, points: Sequence[int] | None = None,
                engine_quantiles: bool = True) -> list[ChunkResult]:
    """The draws ``rows`` (default: all) of chunk ``index`` judged at the operating points
    ``points`` (default: every one): per point the verdict counts (at ``fidelity``), each draw's
    margin, lowest stable flow and speed, and the draws rejected as no machine (how many, and per
    reason) and drawn again. At ``nonlinear`` with ``engine_quantiles`` the margin, flow and speed
    are the exact engine's (:func:`_engine_numbers`) and the closed form's come beside them; else
    they are the closed form's. ``block`` is those rows of a Latin hypercube (``lhs``). A pure
    function of its arguments (what a cluster worker runs).

    Parameters
    ----------
    spec
        DesignSpec, the validated spec
    tolerances
        the spec's tolerances
    sampler
        Sampler, ``random``, ``sobol`` or ``lhs``
    seed
        the study's seed
    index
        the chunk's index
    size
        the chunk's size, in draws
    block
        those rows of the Latin hypercube (``lhs``), or None
    rows
        ``(start, stop)`` of the rows judged; None: all
    fidelity
        the fidelity the verdicts are counted at
    override
        a field's path and SI value replacing the spec's at every point, or None
    points
        the operating points' indices; None: every one
    engine_quantiles
        whether at ``nonlinear`` the margin, flow and speed are the engine's

    Returns
    -------
    results : list[ChunkResult]
        list of ChunkResult, one a point: verdict counts, margins [-], lowest stable flows [m^3/s] and speeds [rad/s]
    """
    start, stop = rows if rows is not None else (0, size)
    u = uniform_chunk(sampler, seed, index, stop, len(tolerances), block, start)
    found: list[ChunkResult] = []
    for point in range(len(spec.operating_points)) if points is None else points:
        draws = _draws(spec, point, tolerances, override)(u, redraws(seed, index, start, stop, len(tolerances), point))
        judged = draws.assessment
        codes = judged.verdict_code.astype(np.int64)
        closed_form = cast(tuple[FloatArray, FloatArray, FloatArray], tuple(
            np.broadcast_to(np.asarray(values, dtype=float), codes.shape)
            for values in (judged.margin, judged.lowest_stable_flow, judged.lowest_stable_speed)))
        if fidelity == "nonlinear" and engine_quantiles:
            verdicts, *engine = _engine_numbers(spec, draws.inputs, judged, closed_form)
            codes = np.array([VERDICTS.index(v) for v in verdicts], dtype=np.int64)
            counts = np.bincount(codes, minlength=len(VERDICTS))
            found.append((counts, engine[0], engine[1], engine[2], (draws.rejected, draws.reasons), closed_form,
                          _not_starting(draws.inputs, judged, codes)))
            continue
        if fidelity != "linear":
            codes = _higher_fidelity(spec, draws.inputs, judged, fidelity)
        counts = np.bincount(codes, minlength=len(VERDICTS))
        found.append((counts, *closed_form, (draws.rejected, draws.reasons), None,
                      _not_starting(draws.inputs, judged, codes, pistons=fidelity == "piston")))
    return found


_INVALID_FRICTION, _NO_BREAKAWAY = VERDICTS.index(Verdict.INVALID_FRICTION), VERDICTS.index(Verdict.NO_BREAKAWAY)


def _not_starting(inputs: Inputs, judged: CreepAssessment, codes: NDArray[np.int64],
                  pistons: bool = False) -> NDArray[np.int64]:
    """How many draws do not creep (their verdict ``codes``) but fail, by cause (:data:`_CAUSES`;
    no draw has two): friction data that contradict each other (verdict ``invalid-friction``,
    T_c >= T_s: the model has no start-up to judge); a supply torque that cannot overcome T_s
    (verdict ``no-breakaway``: the rotor never breaks away); or, as rule ``cannot-start`` judges a
    design, some rotor angle at which the pistons facing port A cannot break the rotor away at rest
    at zero load pressure (:func:`~hydrocreep.model.startability.cannot_start_at_rest`,
    docs/derivations.md section 18): such a unit stalls there and never restarts. With
    ``pistons`` (the verdicts are the discrete pistons' at their worst angle) a ``no-breakaway``
    verdict of a draw the closed form starts is that of the pistons at some angles, so that
    draw counts as ``cannot-start``.

    Parameters
    ----------
    inputs
        the draws' machine, oil and operating point (SI)
    judged
        CreepAssessment, the draws' closed-form assessment
    codes
        each draw's verdict code at the study's fidelity
    pistons
        whether those verdicts are the discrete pistons'

    Returns
    -------
    counts : NDArray[np.int64]
        the draws of each cause, in the order of :data:`_CAUSES`
    """
    from hydrocreep.model.startability import cannot_start_at_rest

    failing = ~np.isin(codes, _CREEP_CODES)
    invalid = codes == _INVALID_FRICTION
    no_breakaway = codes == _NO_BREAKAWAY
    if pistons:   # the pistons' no-breakaway at some angles, where the averaged supply torque breaks away
        no_breakaway &= np.ravel(judged.verdict_code) == _NO_BREAKAWAY
    blocked = (np.ravel(cannot_start_at_rest(judged, inputs[0], inputs[2])) | (codes == _NO_BREAKAWAY)) & ~invalid & ~no_breakaway
    return np.array([np.count_nonzero(cause & failing) for cause in (invalid, no_breakaway, blocked)], dtype=np.int64)


def _engine_numbers(spec: DesignSpec, inputs: Inputs, judged: CreepAssessment,
                    closed_form: tuple[FloatArray, FloatArray, FloatArray],
                    ) -> tuple[list[Verdict], FloatArray, FloatArray, FloatArray]:
    """Each draw's verdict, margin k* [-], lowest stable flow [m^3/s] and speed [rad/s] on the exact
    engine, as ``judge --fidelity nonlinear`` finds them for a point: k* bisected in the impulse
    (docs/derivations.md section 12; Z/Z0 itself where the start-up stays linear, section 20), the
    flow bisected on the engine (section 19); every draw's search advanced in one batched start-up
    a round, so a draw's numbers do not depend on the others. A draw with no start-up keeps the
    closed form's flow and speed and has no margin (NaN). A throttle load is judged by the
    numerical engine with the real throttle, draw by draw, and keeps the boundary of the throttle
    re-linearised there (section 9), as ``judge`` does."""
    from hydrocreep.engines.creep_boundary import lowest_stable_flows_staged
    from hydrocreep.engines.fidelity import STARTING, nonlinear_judgements_staged, throttle_judgement
    from hydrocreep.engines.searches import engine_answer, run_staged
    from hydrocreep.model.design import point_of

    linear = list(np.ravel(np.array(judged.verdicts(), dtype=object)))   # one draw's is a scalar
    count = len(linear)
    flow, speed = closed_form[1].copy(), closed_form[2].copy()
    if spec.load.type == "throttle":
        transformer, fluid, conditions = inputs
        engine = [throttle_judgement(point_of(transformer, k), point_of(fluid, k), point_of(conditions, k),
                                     spec.load.throttle_coefficient) if v in STARTING else None
                  for k, v in enumerate(linear)]
        margin = np.array([math.nan if j is None else j.margin for j in engine], dtype=float)
        return [v if j is None else j.verdict for v, j in zip(linear, engine)], margin, flow, speed
    transformer, fluid, conditions = (_per_draw(item, count) for item in inputs)
    # the engine keeps a verdict that does not start and gives one that does stable or creeps: the
    # draws whose flow is searched are those whose closed-form verdict starts, so the margins' and
    # the flows' searches share their rounds (each draw's numbers are the ones it has alone)
    rows = np.array([k for k, v in enumerate(linear) if v in STARTING], dtype=np.intp)
    found, boundary = run_staged(
        [nonlinear_judgements_staged(transformer, fluid, conditions, linear, spec.load.cavitation_model),
         lowest_stable_flows_staged(transformer, fluid, conditions, [spec.load.cavitation_model] * count, rows,
                                    closed_form[1])], engine_answer)
    verdicts = [j.verdict for j in found]
    flow[rows] = boundary.flow[rows]
    speed[rows] = np.where(boundary.flow[rows] > 0.0, boundary.speed[rows], 0.0)
    return verdicts, np.array([j.margin for j in found], dtype=float), flow, speed


def _higher_fidelity(spec: DesignSpec, inputs: Inputs, judged: CreepAssessment, fidelity: Fidelity) -> NDArray[np.int64]:
    """Each draw's verdict code (:data:`~hydrocreep.model.assessment.VERDICTS`) by the exact engine
    (``nonlinear``) or the discrete-piston model at its worst breakaway angle (``piston``), as
    ``judge --fidelity`` gives it; a throttle load through the numerical engine with the real
    throttle (:mod:`hydrocreep.engines.fidelity`)."""
    from hydrocreep.engines.fidelity import STARTING, nonlinear_verdict_codes, piston_verdicts, throttle_verdict
    from hydrocreep.model.design import point_of

    count = int(np.size(judged.verdict_code))
    transformer, fluid, conditions = inputs
    if spec.load.type != "throttle" and fidelity == "nonlinear":
        drawn = [_per_draw(item, count) for item in inputs]
        return nonlinear_verdict_codes(drawn[0], drawn[1], drawn[2], judged, spec.load.cavitation_model).astype(np.int64)
    linear = list(judged.verdicts())
    if spec.load.type == "throttle":
        verdicts = [v if v not in STARTING else throttle_verdict(
                        point_of(transformer, k), point_of(fluid, k), point_of(conditions, k),
                        spec.load.throttle_coefficient, fidelity == "piston")
                    for k, v in enumerate(linear)]
    else:
        transformer, fluid, conditions = (_per_draw(item, count) for item in inputs)
        verdicts = piston_verdicts(transformer, fluid, conditions, linear, spec.load.cavitation_model)[0]
    return np.array([VERDICTS.index(v) for v in verdicts], dtype=np.int64)


def _per_draw(item: Any, count: int) -> Any:
    """An input whose array fields are broadcast to ``count`` draws (scalars stay)."""
    return dataclasses.replace(item, **{
        f.name: np.broadcast_to(np.asarray(getattr(item, f.name), dtype=float), (count,))
        if getattr(item, f.name) is not None and np.ndim(getattr(item, f.name)) else getattr(item, f.name)
        for f in dataclasses.fields(item)})


def _quantiles(values: FloatArray) -> FloatArray:
    """The :data:`QUANTILES` of the draws where ``values`` is defined (not NaN), reordering
    ``values`` in place rather than copying it."""
    defined = values.size - int(np.count_nonzero(np.isnan(values)))
    if defined == 0:
        return np.full(len(QUANTILES), np.nan)
    if defined < values.size:
        values.partition(defined)  # NaN sorts above inf: the defined values come first
    # the empirical quantile (the smallest draw with at least the fraction q at or below it): a
    # value some unit has, and defined where draws are infinite (an overdamped unit's margin),
    # which interpolation between inf and inf is not
    return np.quantile(values[:defined], QUANTILES, method="inverted_cdf", overwrite_input=True)


def _located_draws(study: Callable[..., Any]) -> Callable[..., Any]:
    """``study(spec, ...)`` with a :class:`DrawError` raised as a :class:`SpecError` that names
    the file, line and field of the tolerance (a spec without a file: its path only)."""
    import functools

    @functools.wraps(study)
    def located(spec: Any, *args: Any, **options: Any) -> Any:
        from hydrocreep.specfile.coercion import as_loaded_spec
        from hydrocreep.specfile.problems import SpecError

        loaded = as_loaded_spec(spec)
        try:
            return study(loaded, *args, **options)
        except DrawError as error:
            raise SpecError([loaded.problem_at(error.where, error.message)]) from None

    return located


def _check_arguments(samples: Any, seed: Any, sensitivity: Any, sensitivity_samples: Any,
                     functions: tuple[Any, Any], engine_quantiles: Any = True) -> None:
    """:func:`uncertainty`'s arguments of the wrong type, refused naming each
    (:mod:`hydrocreep.model.arguments`)."""
    from hydrocreep.model import arguments

    arguments.whole("samples", samples, low=1)
    arguments.whole("seed", seed, low=0, high=2**63 - 1)
    arguments.flag("sensitivity", sensitivity)
    arguments.flag("engine_quantiles", engine_quantiles)
    arguments.whole("sensitivity_samples", sensitivity_samples, low=1)
    for name, function in zip(("map_chunks", "progress"), functions):
        arguments.callable_or_none(name, function)


@_located_draws
def uncertainty(spec: Any, *, samples: int = 10_000, seed: int = 0, sampler: Sampler | str = Sampler.RANDOM,
                fidelity: Fidelity | str = DEFAULT_FIDELITY, sensitivity: bool = False, sensitivity_samples: int = 4_096,
                map_chunks: Callable[..., Any] | None = None,
                progress: Callable[[int, int], None] | None = None,
                override: tuple[str, float] | None = None, engine_quantiles: bool = True) -> UncertaintyStudy:
    """The creep probability of every operating point of ``spec`` over its tolerances.

    At ``nonlinear`` every number is the exact engine's: each draw's verdict, margin k* and lowest
    stable flow and speed (:func:`_engine_numbers`), and the nominal margin; the closed form's
    quantiles and nominal Z/Z0 come beside them (``linear_*``). The Sobol' indices are those of the
    closed form's margin at every fidelity. ``piston`` counts creep by each draw's verdict at the
    worst angle, its quantiles the closed form's. The engine fidelities judge work units of
    :data:`NONLINEAR_BLOCK` or :data:`FIDELITY_BLOCK` draws of the same chunks, so the draws are
    those of the linear study of the same seed.

    ``map_chunks(function, arguments, progress)`` judges the chunks elsewhere (a cluster; see
    :mod:`hydrocreep.studies.cluster`): ``function(*arguments[k])`` for every chunk k, the results in the
    order of k; by default they are judged here. ``progress(done, total)`` is called as chunks
    finish, and with ``sensitivity`` as each point's Sobol' indices are found after them (one
    step a point, so that the count reaches its total only when the study is done).

    Parameters
    ----------
    spec
        str, os.PathLike, LoadedSpec, DesignSpec or mapping
        Anything :func:`hydrocreep.specfile.coercion.as_loaded_spec` takes (a loaded spec's
        lines locate a point judge cannot trust, which is refused); it must have ``tolerances:``.
    samples
        int
        Units drawn (1 to about 20 million).
    seed
        int
        Seed of the draws (0 to 2**63 - 1): the same seed gives the same numbers.
    sampler
        str
        ``random``, ``sobol`` (scrambled Sobol' sequence) or ``lhs`` (Latin hypercube).
    fidelity
        str
        ``nonlinear`` (the default: the exact engine), ``linear`` (the closed form, Eq. 15-36) or
        ``piston`` (above).
    sensitivity
        bool
        Also the Sobol' indices of the closed form's margin Z/Z0 for each tolerance.
    sensitivity_samples
        int
        Base draws of the Sobol' indices (64 to 65,536; N (d + 2) runs).
    map_chunks, progress
        callable, optional
        A cluster's map and a progress callback (above).
    override
        tuple of (str, float), optional
        A field's path and SI value that replace the spec's at every point (a curve's step).
    engine_quantiles
        bool
        At ``nonlinear``, the margin and lowest-stable quantiles on the engine too (default); without,
        the verdicts alone are the engine's (what a creep-probability gate needs, one start-up a
        draw) and the quantiles the closed form's.

    Returns
    -------
    study : UncertaintyStudy
        UncertaintyStudy
        Per point the creep probability with its 95 % interval, the margin's and the lowest
        stable flow's and speed's quantiles (SI), and the Sobol' indices where asked.
    """
    from hydrocreep.specfile.coercion import as_loaded_spec

    _check_arguments(samples, seed, sensitivity, sensitivity_samples, (map_chunks, progress), engine_quantiles)
    loaded = as_loaded_spec(spec)
    spec = loaded.spec
    tolerances = spec.tolerance_list()
    if not tolerances:
        from hydrocreep.specfile.problems import SpecError

        raise SpecError([loaded.problem_at(("tolerances",), "the spec has no tolerances: add a 'tolerances:' section "
                                                            "(docs/tolerances.md; hydrocreep init writes one, commented out)")])
    nominal = _trusted_nominal(loaded, override)
    if sensitivity:
        require_salib()
        check_sensitivity_memory(sensitivity_samples, len(tolerances))
    sampler = mode(Sampler, sampler, "sampler", "; got")
    fidelity = mode(Fidelity, fidelity, "fidelity", "; got")
    if samples < 1:
        raise InputError(f"a study takes at least 1 sample; asked for {samples:,}")
    if not 0 <= seed < 2**63:
        raise InputError(f"the seed is a whole number from 0 to 2^63 - 1; got {seed}")
    on_engine = fidelity == "nonlinear" and engine_quantiles
    sobol_steps = len(spec.operating_points) if sensitivity else 0
    found, steps = _judge_all_chunks(spec, tolerances, samples, seed, sampler, fidelity, override, engine_quantiles,
                                     on_engine, map_chunks, progress, sobol_steps)
    linear_nominal, nominal_margin = _nominal_margins(spec, nominal, override, on_engine)
    points = []
    for index, (point, kept) in enumerate(zip(spec.operating_points, found)):
        ranking: list[Sensitivity] | None = None
        of = "margin"
        if sensitivity:
            ranking, of = sobol_sensitivity(spec, index, tolerances, sensitivity_samples, seed, loaded)
            if progress is not None:
                progress(steps + index + 1, steps + sobol_steps)
        points.append(_point_uncertainty(point.name, samples, kept, ranking, of, float(nominal_margin[index]),
                                         float(linear_nominal[index]) if on_engine else None))
    return UncertaintyStudy(spec, tolerances, samples, seed, sampler, points, fidelity)


def _trusted_nominal(loaded: LoadedSpec, override: tuple[str, float] | None) -> CreepAssessment | None:
    """The closed form's judgement of the spec's points as it gives them (None with ``override``),
    a point judge cannot trust refused; with ``override`` (a curve's value) each moved point must
    still be a machine judge would trust."""
    spec = loaded.spec
    if override is not None:  # a curve's value moves the point: it must still be a machine judge would trust
        for k in range(len(spec.operating_points)):
            validity = _nominal_validity(spec, k, override)
            if not validity.all_valid:
                _refuse_overflow(spec, k, loaded, f"with {override[0]} at {override[1]:.6g} (SI): {validity.message()}")
        return None
    # the points as the spec gives them: one judge cannot trust is not studied either
    from hydrocreep.specfile.problems import SpecError
    from hydrocreep.specfile.trust import assessment_problems

    nominal = assess_points(*spec.judge_inputs())
    problems = assessment_problems(loaded, nominal, range(len(spec.operating_points)))
    if problems:
        raise SpecError(problems)
    return nominal


#: A point's judged draws: the count of each verdict (by :data:`VERDICTS` code), the quantiles
#: (margin, lowest stable flow and speed, the closed form's three), the draws rejected and why,
#: the draws that do not creep but fail, by cause (:data:`_CAUSES`), and the draws whose lowest
#: stable flow is defined
_PointCounts = tuple[NDArray[np.int64], tuple[Any, ...], int, dict[str, int], NDArray[np.int64], int]


def _judge_all_chunks(spec: DesignSpec, tolerances: Sequence[Tolerance], samples: int, seed: int, sampler: Sampler,
                      fidelity: Fidelity, override: tuple[str, float] | None, engine_quantiles: bool, on_engine: bool,
                      map_chunks: Callable[..., Any] | None, progress: Callable[[int, int], None] | None,
                      sobol_steps: int) -> tuple[list[_PointCounts], int]:
    """Every point's judged draws (:data:`_PointCounts`, points in order), judged in work units of
    the fidelity's block, in groups of points whose kept draws fit in memory
    (:func:`point_groups`), and the progress steps they took (``sobol_steps`` more follow)."""
    n_points = len(spec.operating_points)
    step = {Fidelity.LINEAR: CHUNK, Fidelity.NONLINEAR: NONLINEAR_BLOCK}.get(fidelity, FIDELITY_BLOCK)
    groups = point_groups(samples, n_points, len(tolerances), sampler, step, 1 if map_chunks is None else 2,
                          KEPT_BYTES * (2 if on_engine else 1))
    whole = latin_hypercube(seed, samples, len(tolerances)) if sampler == "lhs" else None
    units = [(index, size, start, min(start + step, size)) for index, size in enumerate(chunk_sizes(samples))
             for start in range(0, size, step)]
    found: list[_PointCounts] = []
    for number, group in enumerate(groups):
        kept = [_Kept.empty(samples, on_engine) for _ in group]
        arguments = [(spec, tolerances, sampler, seed, index, size,
                      None if whole is None else whole[index * CHUNK + start:index * CHUNK + stop],
                      (start, stop), fidelity, override, group, engine_quantiles)
                     for index, size, start, stop in units]
        offsets = [index * CHUNK + start for index, _, start, _ in units]
        done_before = number * len(units)
        told = None if progress is None else (
            lambda done, total, before=done_before: progress(before + done, len(groups) * total + sobol_steps))
        if map_chunks is None:
            results: Any = (judge_chunk(*unit) for unit in arguments)
        else:
            results = map_chunks(judge_chunk, arguments, told)
        for done, (offset, unit_results) in enumerate(zip(offsets, results), start=1):
            for point, point_results in zip(kept, unit_results):
                point.add(offset, point_results)
            if map_chunks is None and told is not None:
                told(done, len(units))
        del results
        for point in kept:  # the quantiles sort the kept draws in place: no copy of them is made
            flows = samples - int(np.count_nonzero(np.isnan(point.flow)))
            found.append((point.counts, point.quantiles(), point.rejected, dict(sorted(point.reasons.items())),
                          point.not_starting, flows))
        del kept
    return found, len(groups) * len(units)


def _point_uncertainty(name: str, samples: int, kept: _PointCounts, ranking: list[Sensitivity] | None, of: str,
                       nominal_margin: float, linear_nominal_margin: float | None) -> PointUncertainty:
    """One point's study from its judged draws: the creep probability (creeping draws over all)
    with its Wilson 95 % interval, the verdict counts and the quantiles (SI)."""
    counts, quantiles, rejected, reasons, (invalid, no_breakaway, cannot_start), flows = kept
    margin, flow, speed, linear_margin, linear_flow, linear_speed = quantiles
    creeps = int(sum(counts[code] for code in _CREEP_CODES))
    return PointUncertainty(
        point=name,
        samples=samples,
        creeps=creeps,
        creep_probability=creeps / samples,
        creep_probability_interval=wilson_interval(creeps, samples),
        verdict_counts={v: int(counts[k]) for k, v in enumerate(VERDICTS) if counts[k]},
        margin_quantiles=margin,
        lowest_stable_flow_quantiles=flow,
        lowest_stable_speed_quantiles=speed,
        nominal_margin=nominal_margin,
        sensitivity=ranking,
        sensitivity_of=of,
        rejected_draws=rejected,
        rejection_reasons=reasons,
        linear_margin_quantiles=linear_margin,
        linear_lowest_stable_flow_quantiles=linear_flow,
        linear_lowest_stable_speed_quantiles=linear_speed,
        linear_nominal_margin=linear_nominal_margin,
        invalid_friction=int(invalid),
        no_breakaway=int(no_breakaway),
        cannot_start=int(cannot_start),
        lowest_stable_flow_samples=flows,
    )


def _nominal_margins(spec: DesignSpec, nominal: CreepAssessment | None, override: tuple[str, float] | None,
                     on_engine: bool) -> tuple[FloatArray, FloatArray]:
    """Each point's closed-form margin Z/Z0 as the spec gives it (moved by ``override``), and the
    margin reported as nominal: the exact engine's k* of the same point where ``on_engine``
    (:func:`_engine_numbers`), else Z/Z0 again."""
    count = len(spec.operating_points)
    draws = [_draws(spec, k, [], override)(np.empty((1, 0))) for k in range(count)] if nominal is None or on_engine else []
    linear = (nominal.margin if nominal is not None
              else np.array([float(np.ravel(d.assessment.margin)[0]) for d in draws]))
    linear = np.asarray(linear, dtype=float)
    if not on_engine:
        return linear, linear
    engine = []
    for d in draws:
        closed = tuple(np.ravel(np.asarray(x, dtype=float))[:1] for x in
                       (d.assessment.margin, d.assessment.lowest_stable_flow, d.assessment.lowest_stable_speed))
        engine.append(float(_engine_numbers(spec, d.inputs, d.assessment, cast(Any, closed))[1][0]))
    return linear, np.array(engine)

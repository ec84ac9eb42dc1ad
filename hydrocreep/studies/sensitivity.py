"""Which tolerances a point's margin is sensitive to: the variance-based (Sobol') indices of the
closed form's margin Z/Z0 (Eq. 35, 36) over the tolerances, by SALib (Saltelli's sampling, the
estimators of Saltelli 2010 and Jansen 1999), on the draws of :mod:`hydrocreep.studies.draws`.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError, LimitError
from hydrocreep.model.assessment import CreepAssessment
from hydrocreep.specfile.models import DesignSpec
from hydrocreep.specfile.tolerances import Tolerance
from hydrocreep.studies.draws import (
    _CREEP_CODES,
    CHUNK,
    JUDGING_BYTES,
    MEMORY_LIMIT,
    FloatArray,
    _draws,
    _refuse_overflow,
)

if TYPE_CHECKING:
    from hydrocreep.specfile.loader import LoadedSpec

__all__ = [
    "Sensitivity",
    "require_salib",
    "sobol_indices",
]

#: Memory a base draw of the Sobol' indices takes [bytes], with d tolerances ``_SALTELLI_BYTES +
#: 10 d (d + 2)``: Saltelli's d + 2 rows of uniform numbers and their margins, and SALib's
#: bootstrap of 100 resamples of each (tracemalloc: 6,500 + 10 d (d + 2)); 65,536 base draws of
#: up to 9 tolerances fit in :data:`~hydrocreep.studies.draws.MEMORY_LIMIT`.
_SALTELLI_BYTES = 7_000


@dataclass(frozen=True)
class Sensitivity:
    """Variance-based (Sobol') indices of the margin for one toleranced field, with their 95 %
    bootstrap half widths."""

    parameter: str
    first_order: float
    total: float
    first_order_confidence: float
    total_confidence: float


def _evaluator(spec: DesignSpec, index: int, tolerances: Sequence[Tolerance]) -> Callable[[FloatArray], CreepAssessment]:
    """The closed-form judgement of point ``index`` at uniform numbers ``u`` (one column a
    tolerance), a throttle load linearised at each draw's own operating point; a draw that is no
    machine is refused (the Sobol' indices cannot redraw: Saltelli's draws are a design)."""
    draws = _draws(spec, index, tolerances)
    return lambda u: draws(u).assessment


def require_salib() -> None:
    """Raise an InputError saying how to install SALib unless it can be imported (checked
    before a study starts, not after its draws)."""
    import importlib.util

    try:
        found = importlib.util.find_spec("SALib") is not None
    except ValueError:  # a module entry without a spec (a hidden module in a test)
        found = False
    if not found:
        raise InputError("sensitivity indices need SALib: pip install 'hydrocreep[uncertainty]'")


def sensitivity_bytes(samples: int, dimensions: int) -> int:
    """The memory [bytes] the Sobol' indices of ``samples`` base draws of ``dimensions`` tolerances
    take at most: SALib's bootstrap, or before it Saltelli's draws and their margins with the
    chunk of them being judged.

    Parameters
    ----------
    samples
        the base draws
    dimensions
        the number of tolerances

    Returns
    -------
    size : int
        the memory, [bytes]
    """
    runs = samples * (dimensions + 2)
    judging = 8 * (dimensions + 1) * runs + JUDGING_BYTES * min(CHUNK, runs)
    return max(samples * _saltelli_bytes(dimensions), judging)


def _saltelli_bytes(dimensions: int) -> int:
    return _SALTELLI_BYTES + 10 * dimensions * (dimensions + 2)


def check_sensitivity_memory(samples: int, dimensions: int) -> None:
    """Refuse Sobol' indices that would take more than :data:`~hydrocreep.studies.draws.MEMORY_LIMIT`,
    with the base draws that fit (checked before the study, not after its draws).

    Parameters
    ----------
    samples
        the base draws
    dimensions
        the number of tolerances
    """
    need = sensitivity_bytes(samples, dimensions)
    if need > MEMORY_LIMIT:
        fits = MEMORY_LIMIT // _saltelli_bytes(dimensions)
        raise LimitError(f"the Sobol' indices of {samples:,} base draws of {dimensions} tolerances need "
                         f"{need / 2**20:,.0f} MiB, more than their limit of {MEMORY_LIMIT / 2**20:,.0f} MiB: take at "
                         f"most {fits:,} base draws")


def sobol_indices(model: Callable[[FloatArray], FloatArray], names: Sequence[str], samples: int,
                  seed: int) -> list[Sensitivity]:
    """First-order and total Sobol' indices of ``model(u)`` (u: uniform numbers in (0, 1), one
    column an input, mapped to the inputs' laws by the model itself), by SALib: Saltelli's
    sampling (a scrambled Sobol' sequence, ``samples`` base draws, ``samples (d + 2)`` model runs)
    and the estimators of Saltelli (2010) and Jansen (1999), with 95 % bootstrap intervals.

    Parameters
    ----------
    model
        ``model(u)``, the output of each row of u (uniform numbers in (0, 1), shape (runs, d))
    names
        the inputs' names, one a column of u
    samples
        the base draws
    seed
        the seed of Saltelli's sampling

    Returns
    -------
    indices : list[Sensitivity]
        list of Sensitivity, one an input, [-]
    """
    try:
        from SALib.analyze import sobol as analyze
        from SALib.sample import sobol as sample
    except ModuleNotFoundError:
        raise InputError("sensitivity indices need SALib: pip install 'hydrocreep[uncertainty]'") from None
    problem = {"num_vars": len(names), "names": list(names), "bounds": [[0.0, 1.0]] * len(names)}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = sample.sample(problem, samples, calc_second_order=False, scramble=True, seed=seed)
    u = np.clip(u, 1e-12, 1.0 - 1e-12)  # a Sobol' point may sit on the cube's face, where a normal's ppf is infinite
    y = np.asarray(model(u), dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # SALib seeds its bootstrap only where ``if seed:`` holds, and draws from numpy's global
        # generator otherwise: a SeedSequence is always true, and default_rng makes of it the
        # stream it makes of the int itself, so every seed, 0 included, gives its own intervals
        found = analyze.analyze(problem, y, calc_second_order=False, seed=np.random.SeedSequence(seed),
                                print_to_console=False)
    return [Sensitivity(name, float(found["S1"][k]), float(found["ST"][k]), float(found["S1_conf"][k]),
                        float(found["ST_conf"][k])) for k, name in enumerate(names)]


def sobol_sensitivity(spec: DesignSpec, index: int, tolerances: Sequence[Tolerance], samples: int,
                      seed: int, loaded: LoadedSpec | None = None) -> tuple[list[Sensitivity], str]:
    """The indices of one point's margin Z/Z0 over its tolerances, ranked by the total index.
    Where a draw has no finite margin (an overdamped unit's is infinite, a unit that never
    breaks away has none) the indices are those of the creep indicator (1 creeps, 0 not).

    The draws are judged :data:`~hydrocreep.studies.draws.CHUNK` at a time, and refused as the
    study's own are where a model quantity overflows (:meth:`CreepAssessment.non_finite`), at the point's line of
    ``loaded``: Saltelli's estimators combine each base draw with its d + 1 recombinations, so
    leaving some draws out would not estimate the indices of the tolerances' laws at all.

    Parameters
    ----------
    spec
        DesignSpec, the validated spec
    index
        the operating point's index
    tolerances
        the spec's tolerances
    samples
        the base draws
    seed
        the seed of Saltelli's sampling
    loaded
        the spec as read, to name the point's line in a refusal, or None

    Returns
    -------
    indices : list[Sensitivity]
        list of Sensitivity, ranked by the total index, [-]
    of : str
        what the indices are of, ``margin`` (Z/Z0) or ``creep indicator`` (with why, where there are none)
    """
    evaluate = _evaluator(spec, index, tolerances)
    judged: list[tuple[FloatArray, NDArray[np.bool_]]] = []

    def margin(u: FloatArray) -> FloatArray:
        values, creeps, overflows = np.empty(len(u)), np.empty(len(u), dtype=bool), 0
        for start in range(0, len(u), CHUNK):
            part = evaluate(u[start:start + CHUNK])
            overflows += int(np.count_nonzero(part.non_finite()))
            values[start:start + CHUNK] = part.margin
            creeps[start:start + CHUNK] = np.isin(part.verdict_code, _CREEP_CODES)
        if overflows:
            _refuse_overflow(spec, index, loaded, f"{overflows:,} of the {len(u):,} draws of the Sobol' indices give "
                             "a model quantity that overflows (Saltelli's draws reach farther into the tails of the "
                             "tolerances than the study's); narrow the tolerances")
        judged.append((values, creeps))
        return values

    names = [t.name for t in tolerances]
    found = sobol_indices(margin, names, samples, seed)
    of = "margin"
    margins, creeps = judged[-1]
    if not np.all(np.isfinite(margins)):
        of = "creep indicator"
        indicator_values = creeps.astype(float)
        if np.all(indicator_values == indicator_values[0]):  # no variance to share out
            return [], "creep indicator (the same verdict at every draw)"

        def indicator(u: FloatArray) -> FloatArray:  # the same draws (same seed and size): reuse them
            return indicator_values
        found = sobol_indices(indicator, names, samples, seed)
    elif np.all(margins == margins[0]):
        return [], "margin (the same at every draw)"
    return sorted(found, key=lambda s: -s.total), of

"""The creep probability of one operating point along one field: a tolerance study
(:func:`hydrocreep.studies.uncertainty.uncertainty`) at each of a field's values, every value on
the same draws (common random numbers), with the nominal design's verdict changes along the
field located as ``sweep`` locates them (``uncertainty --param``)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError, LimitError
from hydrocreep.model.modes import DEFAULT_FIDELITY, Fidelity, Sampler, mode
from hydrocreep.specfile.problems import no_point_message
from hydrocreep.studies.uncertainty import PointUncertainty, uncertainty

__all__ = ["MAX_CURVE_VALUES", "ProbabilityCurve", "probability_curve"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ProbabilityCurve:
    """The creep probability of one operating point against one field's value (SI), every
    value on the same draws."""

    point: str
    parameter: str
    values: FloatArray
    studies: list[PointUncertainty]
    samples: int
    seed: int
    sampler: Sampler
    fidelity: Fidelity
    #: where the nominal design's verdict changes along the field (SI), located by a sweep of
    #: the nominal spec over the same values (what ``sweep`` reports), for the plot's shading
    boundaries: tuple[float, ...] = ()


#: Most values a probability curve takes.
MAX_CURVE_VALUES = 200


def probability_curve(spec: Any, parameter: str, values: Sequence[float] | FloatArray, *, point: str | None = None,
                      samples: int = 10_000, seed: int = 0, sampler: Sampler | str = Sampler.RANDOM,
                      fidelity: Fidelity | str = DEFAULT_FIDELITY, map_chunks: Callable[..., Any] | None = None,
                      progress: Callable[[int, int], None] | None = None) -> ProbabilityCurve:
    """The creep probability of ``point`` (default: the first) with the field ``parameter``
    (a dotted path, as ``sweep`` takes, or ``temperature``) moved to each of ``values``; a
    tolerance on that field is centred on each value. The same seed at every value: the curve's
    steps are the field's effect, not the draws' noise. The nominal verdict's changes along the
    curve are located as ``sweep`` locates them, at ``fidelity`` (at piston fidelity on the exact
    engine, which a sweep takes). ``progress(done, total)`` is told of each value studied.

    Parameters
    ----------
    spec
        the spec, anything :func:`hydrocreep.specfile.coercion.as_design_spec` takes
    parameter
        the field moved, a dotted spec path or ``temperature``
    values
        the field's values, SI, shape (values,)
    point
        the operating point; None: the first
    samples
        draws at each value
    seed
        the draws' seed, the same at every value
    sampler
        the sampler (``random``, ``sobol``, ``lhs``)
    fidelity
        the fidelity the draws are judged at
    map_chunks
        ``map_chunks(function, arguments, progress)`` on a cluster, or None (here)
    progress
        ``progress(done, total)``, told of each value studied, or None

    Returns
    -------
    curve : ProbabilityCurve
        the creep probability [-] at each value
    """
    from hydrocreep.model.arguments import callable_or_none
    from hydrocreep.specfile.coercion import as_loaded_spec
    from hydrocreep.specfile.loader import LoadedSpec
    from hydrocreep.studies.sweep import parameter_of

    sampler = mode(Sampler, sampler, "sampler", "; got")
    fidelity = mode(Fidelity, fidelity, "fidelity", "; got")
    callable_or_none("progress", progress)
    loaded = as_loaded_spec(spec)
    spec = loaded.spec
    names = [p.name for p in spec.operating_points]
    if point is not None and point not in names:
        raise InputError(no_point_message(point, list(names)))
    chosen = spec.operating_points[names.index(point) if point else 0]
    found = parameter_of(parameter, spec, "draw a curve of")  # the temperature needs an oil that follows it
    if found.field == "piston_count":
        raise InputError("transformer.pistons takes whole numbers; a curve needs a continuous field")
    if found.path == "fluid.viscosity" and spec.fluid.temperature_dependent:
        raise InputError("the viscosity follows the oil temperature in this spec; draw the curve against "
                         "temperature")
    if found.field == "load_flow" and spec.load.type == "throttle":
        raise InputError("with a throttle load the flow follows from the throttle; draw the curve against "
                         "another field")
    if not 2 <= len(values) <= MAX_CURVE_VALUES:
        raise LimitError(f"a curve takes 2 to {MAX_CURVE_VALUES} values; got {len(values)}")
    # the one point, with the spec's lines (a tolerance stands where it stood)
    one = LoadedSpec(loaded.path, spec.model_copy(update={"operating_points": [chosen]}), loaded.source)
    studies = []
    for value in values:
        studies.append(uncertainty(one, samples=samples, seed=seed, sampler=sampler, fidelity=fidelity,
                                   map_chunks=map_chunks, override=(parameter, float(value))).points[0])
        if progress is not None:
            progress(len(studies), len(values))
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.studies.sweep import SweepAxis, run_sweep

    axis = SweepAxis(SWEEPABLE[parameter], np.sort(np.asarray(values, dtype=float)))
    swept = Fidelity.LINEAR if fidelity == Fidelity.LINEAR else Fidelity.NONLINEAR
    located = tuple(float(b.value) for b in run_sweep(one, (axis,), point=chosen.name, fidelity=swept).boundaries())
    return ProbabilityCurve(chosen.name, parameter, np.asarray(values, dtype=float), studies, samples, seed, sampler,
                            fidelity, located)


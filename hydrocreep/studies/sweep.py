"""Parameter sweeps (Sec. IV.D, Fig. 9-10): the creep assessment along one or two spec fields.

A sweep takes an operating point of a spec, replaces one numeric field (or two, for a map) by
arrays of values and assesses every combination in one vectorised call. Where the verdict
changes between neighbouring values, the boundary is located by bisection on the parameter
(to ~1e-12 relative), e.g. "creeps below load_flow = 31.07 L/min".

Fields are named by their dotted path in the spec: ``transformer.rotor_inertia``,
``transformer.loss_coefficients.mechanical``, ``fluid.bulk_modulus``, or an operating-point
field: ``swash_angle``, ``supply_pressure``, ``load_flow``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import ArgumentError, InputError, LimitError
from hydrocreep.model.arguments import callable_or_none, text
from hydrocreep.model.assessment import VERDICTS, CreepAssessment, Verdict, assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, rows_of
from hydrocreep.model.loads import ThrottledConditions
from hydrocreep.model.modes import DEFAULT_FIDELITY, Cavitation, Fidelity
from hydrocreep.model.parameters import SWEEPABLE, Quantity, with_values
from hydrocreep.specfile.models import DesignSpec
from hydrocreep.specfile.problems import no_point_message

__all__ = [
    "MAX_ENGINE_SWEEP_POINTS",
    "MAX_SWEEP_POINTS",
    "Boundary",
    "EngineGrid",
    "Parameter",
    "Sweep",
    "SweepAxis",
    "SweepError",
    "axes_from_text",
    "axis_from_text",
    "bind",
    "breakaway_crossings",
    "parameter_named",
    "parameter_of",
    "run_sweep",
    "start_crossings",
]

FloatArray = NDArray[np.float64]

_BISECTION_STEPS = 60


#: Most grid points one sweep may assess (1-D, or the product of both axes of a 2-D map):
#: the results take about 130 bytes a point, so 4 million fit in about half a gigabyte.
MAX_SWEEP_POINTS = 4_000_000


class SweepError(InputError):
    """A sweep that cannot be run as asked; the message is for the user."""


#: A sweepable spec field: the quantity declared in :mod:`hydrocreep.model.parameters`.
Parameter = Quantity


@dataclass(frozen=True)
class SweepAxis:
    """The values of one swept parameter, SI (as written in the spec: a bulk modulus stays a
    bulk modulus here; the solver gets its reciprocal)."""

    parameter: Parameter
    values: FloatArray
    log: bool = False

    def to_display(self, value: Any) -> Any:
        """A value of the axis in the parameter's display unit (a bulk modulus stays one).

        Parameters
        ----------
        value
            a value of the axis, SI (a float or an array)

        Returns
        -------
        shown : Any
            the value in the parameter's display unit
        """
        return self.parameter.shown(value)

    def display_values(self) -> FloatArray:
        """The axis's values in the parameter's display unit.

        Returns
        -------
        values : FloatArray
            the axis's values in the parameter's display unit, shape (n,)
        """
        return cast(FloatArray, self.to_display(self.values))

    def label(self) -> str:
        """The axis's label: the parameter's path and its display unit.

        Returns
        -------
        label : str
            the parameter's path and display unit, ``load_flow [L/min]``
        """
        unit = f" [{self.parameter.display_unit}]" if self.parameter.display_unit else " [-]"
        return f"{self.parameter.path}{unit}"


@dataclass(frozen=True)
class Boundary:
    """A change of verdict along the first axis: below ``value`` one verdict, above another.
    ``value2`` is the second axis's value for a 2-D sweep."""

    axis: SweepAxis
    value: float
    below: Verdict
    above: Verdict
    value2: float | None = None
    axis2: SweepAxis | None = None


@dataclass(frozen=True)
class EngineGrid:
    """The exact engine's judgement of every grid point (shape of the grid): verdict codes
    (indices into :data:`~hydrocreep.model.assessment.VERDICTS`), margin k* and what limits it
    (``creep``, ``breakaway`` or ``""``), as ``judge --fidelity nonlinear`` gives them
    (:func:`hydrocreep.engines.fidelity.nonlinear_judgements`), and its lowest stable flow
    [m^3/s] and speed [rad/s] (:func:`hydrocreep.engines.creep_boundary.lowest_stable_flows`;
    the closed form's at a point the engine did not start, as in judge)."""

    verdict_code: NDArray[np.int8]
    margin: FloatArray
    limited_by: NDArray[np.object_]
    lowest_stable_flow: FloatArray
    lowest_stable_speed: FloatArray
    #: the engine's breakaway margin [-] (NaN without a start-up), which judge gates with
    #: ``gate.min_breakaway_margin``
    breakaway_margin: FloatArray


@dataclass(frozen=True)
class Sweep:
    """Assessment over the grid of the axes: shape ``(n,)`` or ``(n, m)``.

    ``assessment`` is the closed form's (Eq. 15-36) at every fidelity; at ``nonlinear``
    fidelity ``engine`` holds the exact engine's verdicts and margins, which gate and on which
    the boundaries are located. ``closed_form_reason`` says why a sweep asked for at nonlinear
    fidelity rests on the closed form (``throttle``: the engine of a throttle load is the
    numerical one, seconds a point)."""

    spec: DesignSpec
    point: str
    axes: tuple[SweepAxis, ...]
    assessment: CreepAssessment
    found: tuple[Boundary, ...]
    fidelity: Fidelity = Fidelity.LINEAR
    engine: EngineGrid | None = None
    closed_form_reason: str = ""

    def boundaries(self) -> tuple[Boundary, ...]:
        """The changes of verdict along the first axis, as located when the sweep ran.

        Returns
        -------
        boundaries : tuple[Boundary, ...]
            tuple of Boundary, the changes of verdict along the first axis (SI)
        """
        return self.found

    @property
    def margin(self) -> FloatArray:
        """The gating fidelity's margin of every grid point: the engine's k*, else Z/Z0."""
        return self.engine.margin if self.engine is not None else np.asarray(self.assessment.margin, dtype=float)

    @property
    def verdict_code(self) -> NDArray[np.int8]:
        """The gating fidelity's verdict code of every grid point."""
        return self.engine.verdict_code if self.engine is not None else self.assessment.verdict_code

    @property
    def lowest_stable_flow(self) -> FloatArray:
        """The gating fidelity's lowest stable flow [m^3/s] of every grid point: the engine's
        creep boundary, else Q_BL (Eq. 36)."""
        found = self.engine.lowest_stable_flow if self.engine is not None else self.assessment.lowest_stable_flow
        return np.asarray(found, dtype=float)

    @property
    def lowest_stable_speed(self) -> FloatArray:
        """The gating fidelity's lowest stable speed [rad/s] of every grid point: the steady
        speed at the engine's boundary, else omega_L (Eq. 35)."""
        found = self.engine.lowest_stable_speed if self.engine is not None else self.assessment.lowest_stable_speed
        return np.asarray(found, dtype=float)

    @property
    def limited_by(self) -> NDArray[np.object_]:
        """What limits the gating margin of every grid point: the engine's ``creep``, ``breakaway``
        or ``""``; the closed form's Z/Z0 is a creep margin."""
        if self.engine is not None:
            return self.engine.limited_by
        return np.full(self.assessment.shape, "creep", dtype=object)

    @functools.cached_property
    def breakaway_margin(self) -> FloatArray:
        """The gating fidelity's breakaway margin [-] of every grid point (NaN without a start-up):
        the engine's, else the averaged displacements' (:func:`~hydrocreep.model.startability.
        averaged_breakaway_margins`), as judge takes it."""
        from hydrocreep.model.startability import averaged_breakaway_margins

        if self.engine is not None:
            return self.engine.breakaway_margin
        transformer, _fluid, conditions = _grid_inputs(self.base_inputs, self.axes)
        return averaged_breakaway_margins(self.assessment, transformer, conditions)

    @functools.cached_property
    def fraction_no_breakaway(self) -> FloatArray:
        """Every grid point's fraction [-] of the rotor angles at which the pistons facing A cannot
        break the rotor away at zero load pressure (:func:`~hydrocreep.model.startability.
        at_rest_fraction`, judge's rule ``cannot-start``); NaN where not judged."""
        from hydrocreep.model.startability import at_rest_fraction

        transformer, _fluid, conditions = _grid_inputs(self.base_inputs, self.axes)
        return at_rest_fraction(self.assessment, transformer, conditions)

    @property
    def base_inputs(self) -> tuple[Transformer, Fluid, OperatingConditions]:
        """The solver's inputs at the swept operating point, before the sweep sets its fields (SI;
        a throttle's conditions carry it, :func:`_load_inputs`)."""
        return _load_inputs(self.spec, [p.name for p in self.spec.operating_points].index(self.point), self.axes)


def _assess_checked(inputs: tuple[Transformer, Fluid, OperatingConditions],
                    verdicts_only: bool = False) -> CreepAssessment:
    """The assessment of a grid whose every point is a machine (:func:`hydrocreep.model.validity.check`:
    wrap angles within the circle, the swash angle short of port T's limit; and, as judge refuses
    a point, :func:`~hydrocreep.model.validity.check_assessment`: no overflow, no steady speed
    beyond any machine's), or a SweepError."""
    from hydrocreep.model.validity import check, check_assessment

    validity = check(*inputs)
    if not validity.all_valid:
        raise SweepError(f"{validity.message()}; narrow the range")
    conditions = inputs[2]
    if isinstance(conditions, ThrottledConditions):   # each point's operating point solved anew
        from hydrocreep.model.throttle_boundary import throttle_assessment

        assessment = throttle_assessment(inputs[0], inputs[1], conditions.swash_angle, conditions.supply_pressure,
                                         conditions.throttle_coefficient)
    else:
        assessment = assess_points(*inputs, verdicts_only=verdicts_only)
    trusted = check_assessment(assessment)
    if not trusted.all_valid:
        raise SweepError(f"{trusted.message()}; narrow the range")
    return assessment


#: Grid points a block of a sweep on a cluster holds.
_CLUSTER_POINTS = 262_144


def _assess_rows(inputs: tuple[Transformer, Fluid, OperatingConditions], axes: Sequence[SweepAxis],
                 first: FloatArray) -> CreepAssessment:
    """The assessment at the first axis's values ``first`` (and all of the second's)."""
    if len(axes) == 1:
        settings = [(axes[0].parameter, first)]
    else:
        settings = [(axes[0].parameter, first[:, None]), (axes[1].parameter, axes[1].values[None, :])]
    return _assess_checked(with_values(inputs, settings))


def _closed_form_codes(inputs: tuple[Transformer, Fluid, OperatingConditions]) -> NDArray[np.int8]:
    """The closed form's verdict code of every point of ``inputs``."""
    return _assess_checked(inputs, verdicts_only=True).verdict_code


def _bisect_boundaries(inputs: tuple[Transformer, Fluid, OperatingConditions], first: SweepAxis,
                       codes: NDArray[np.int8], second: SweepAxis | None,
                       verdict_codes: Any = _closed_form_codes) -> list[Boundary]:
    """Locate every verdict change along the first axis (for each value of the second), each
    step judging every boundary's middle value at once by ``verdict_codes(inputs)`` (the closed
    form's, or the engine's: :func:`_engine_codes`)."""
    codes_2d = codes.reshape(len(first.values), -1)
    i, j = np.nonzero(codes_2d[1:, :] != codes_2d[:-1, :])
    if i.size == 0:
        return []
    low, high = first.values[i].astype(float), first.values[i + 1].astype(float)
    low_code, high_code = codes_2d[i, j], codes_2d[i + 1, j]
    # "below" and "above" are by value, whichever way the axis runs (a range given high..low)
    ascending = low < high
    settings: list[tuple[Parameter, Any]] = []
    if second is not None:
        settings.append((second.parameter, second.values[j]))
    for _ in range(_BISECTION_STEPS):
        middle = np.sqrt(low * high) if first.log else 0.5 * (low + high)
        code = verdict_codes(with_values(inputs, [(first.parameter, middle), *settings]))
        same_as_low = code == low_code
        low = np.where(same_as_low, middle, low)
        high = np.where(same_as_low, high, middle)
    values = np.sqrt(low * high) if first.log else 0.5 * (low + high)
    below_code, above_code = np.where(ascending, low_code, high_code), np.where(ascending, high_code, low_code)
    order = np.lexsort((values, j))  # by the second axis, then along the first
    j, values, below_code, above_code = j[order], values[order], below_code[order], above_code[order]
    return [
        Boundary(first, float(values[k]), VERDICTS[int(below_code[k])], VERDICTS[int(above_code[k])],
                 float(second.values[j[k]]) if second is not None else None, second)
        for k in range(values.size)
    ]


def run_sweep(spec: Any, axes: Sequence[SweepAxis] | Mapping[str, Any], *, point: str | None = None,
              map_chunks: Any = None, fidelity: Fidelity | str = DEFAULT_FIDELITY,
              progress: Callable[[int, int], None] | None = None) -> Sweep:
    """Assess the spec's operating point ``point`` over a grid of one or two fields (Eq. 15-36).

    Parameters
    ----------
    spec
        str, os.PathLike, DesignSpec or mapping
        Anything :func:`hydrocreep.specfile.coercion.as_design_spec` takes.
    axes
        mapping or sequence of SweepAxis
        One or two :class:`SweepAxis`, or a mapping of dotted field paths (``load_flow``,
        ``transformer.rotor_inertia``: :data:`hydrocreep.model.parameters.SWEEPABLE`) to a
        range text in any unit of the field's dimension (``"10..50 L/min"``) or values in SI.
    point
        str, optional
        The operating point's name; default: the spec's first.
    map_chunks
        callable, optional
        Assesses the grid in blocks of rows on a cluster (:mod:`hydrocreep.studies.cluster`);
        the assessment is elementwise, so the result is the same bit for bit.
    progress
        callable, optional
        ``progress(done, total)``, called with the grid points assessed so far (a block of rows
        at a time, the same result bit for bit), the last call with ``done == total``.
    fidelity
        {"nonlinear", "linear"}, optional
        As ``sweep --fidelity``: ``nonlinear`` (the default) judges every grid point on the exact
        engine of the load (its cavitation model), as ``judge`` does: its margin k* and verdict
        gate and the boundaries are located on it, the closed form's Z/Z0 kept beside;
        ``linear`` the paper's closed form alone. ``piston`` is refused. A throttle-loaded
        spec is swept on the closed form (:attr:`Sweep.closed_form_reason`).

    Returns
    -------
    sweep : Sweep
        Sweep
        The grid's assessment (SI) and its verdict boundaries (:meth:`Sweep.boundaries`).
    """
    from hydrocreep.specfile.coercion import as_design_spec
    from hydrocreep.studies.fidelities import study_fidelity

    spec = as_design_spec(spec)
    chosen = study_fidelity(fidelity, "sweep")
    axes = _checked_axes(axes)
    text("point", point, none=True)
    callable_or_none("map_chunks", map_chunks)
    callable_or_none("progress", progress)
    names = [p.name for p in spec.operating_points]
    if point is None:
        index = 0
    elif point in names:
        index = names.index(point)
    else:
        raise SweepError(no_point_message(point, list(names)))
    if not 1 <= len(axes) <= 2:
        raise SweepError("a sweep takes one or two parameters")
    if len(axes) == 2 and axes[0].parameter.field == axes[1].parameter.field and axes[0].parameter.target == axes[1].parameter.target:
        raise SweepError("the two swept parameters must differ (the temperature sets the viscosity)"
                         if "temperature" in {axes[0].parameter.path, axes[1].parameter.path}
                         else "the two swept parameters must differ")
    axes = [_with_the_oil(axis, spec) for axis in axes]
    size = math.prod(len(axis.values) for axis in axes)
    if size > MAX_SWEEP_POINTS:
        shape = " x ".join(f"{len(axis.values):,}" for axis in axes)
        raise LimitError(f"a sweep of {shape} = {size:,} points is more than a sweep takes ({MAX_SWEEP_POINTS:,}); "
                         "use fewer points")
    inputs = _load_inputs(spec, index, axes)
    assessment = _assessed(inputs, axes, size, map_chunks, progress)
    return _judged_sweep(spec, names[index], inputs, axes, assessment, chosen, map_chunks)


def _load_inputs(spec: DesignSpec, index: int, axes: Sequence[SweepAxis]) -> tuple[Transformer, Fluid, OperatingConditions]:
    """The point's inputs as the sweep changes them: with a throttle load its conditions carry the
    throttle (:class:`~hydrocreep.model.loads.ThrottledConditions`), so that every swept value is
    judged at its own operating point, as judge judges the point; the load flow of a throttle is
    no parameter (it follows from the throttle) and is refused."""
    inputs = spec.point_inputs(index)
    if spec.load.type != "throttle":
        return inputs
    if any(axis.parameter.path == "load_flow" for axis in axes):
        raise SweepError("a throttle load's flow follows from the throttle and the design: it cannot be swept "
                         "(sweep the swash angle or the supply pressure, which move it)")
    transformer, fluid, conditions = inputs
    throttled = ThrottledConditions(conditions.swash_angle, conditions.supply_pressure, conditions.load_flow,
                                    conditions.tank_pressure, float(spec.load.throttle_coefficient))
    return transformer, fluid, throttled


def _assessed(inputs: tuple[Transformer, Fluid, OperatingConditions], axes: Sequence[SweepAxis], size: int, map_chunks: Any,
              progress: Callable[[int, int], None] | None) -> CreepAssessment:
    """The grid's assessment: at once, or in blocks of rows of about :data:`_CLUSTER_POINTS`
    points on a cluster (``map_chunks``) or with ``progress`` told of each block (elementwise,
    so the same bit for bit)."""
    if map_chunks is None and progress is None:
        return _assess_rows(inputs, axes, axes[0].values)
    rows = max(1, _CLUSTER_POINTS // (len(axes[1].values) if len(axes) == 2 else 1))
    blocks = [axes[0].values[start:start + rows] for start in range(0, len(axes[0].values), rows)]
    per_block = size // len(axes[0].values) * rows
    if map_chunks is None:
        parts = []
        for block in blocks:
            parts.append(_assess_rows(inputs, axes, block))
            if progress is not None:
                progress(min(len(parts) * per_block, size), size)
    else:
        told = None if progress is None else (lambda done, _total: progress(min(done * per_block, size), size))
        parts = map_chunks(_assess_rows, [(inputs, axes, block) for block in blocks], *(() if told is None else (told,)))
    return CreepAssessment(**{f.name: np.concatenate([getattr(part, f.name) for part in parts])
                              for f in dataclasses.fields(CreepAssessment)})


def _judged_sweep(spec: DesignSpec, point: str, inputs: tuple[Transformer, Fluid, OperatingConditions],
                  axes: Sequence[SweepAxis], assessment: CreepAssessment, fidelity: Fidelity, map_chunks: Any) -> Sweep:
    """The sweep of the grid's closed-form ``assessment`` at ``fidelity``: at nonlinear, every
    point's engine judgement and the boundaries bisected on the engine's verdict; at linear (and
    for a throttle load), the closed form's boundaries."""
    second = axes[1] if len(axes) == 2 else None
    reason = "throttle" if fidelity == Fidelity.NONLINEAR and spec.load.type == "throttle" else ""
    if fidelity == Fidelity.LINEAR or reason:
        boundaries = _bisect_boundaries(inputs, axes[0], assessment.verdict_code, second)
        return Sweep(spec, point, tuple(axes), assessment, tuple(boundaries), closed_form_reason=reason)
    size = math.prod(len(axis.values) for axis in axes)
    if size > MAX_ENGINE_SWEEP_POINTS:
        raise LimitError(f"a sweep of {size:,} points is more than a sweep judges on the exact engine "
                         f"({MAX_ENGINE_SWEEP_POINTS:,}, a minute or two); use fewer points, or --fidelity linear "
                         f"(the paper's closed form, up to {MAX_SWEEP_POINTS:,} points)")
    rated = _Engine(spec.load.cavitation_model, float(spec.gate.min_margin), map_chunks)
    engine = rated.grid(_grid_inputs(inputs, axes), assessment)
    boundaries = _bisect_boundaries(inputs, axes[0], engine.verdict_code, second, rated.codes)
    return Sweep(spec, point, tuple(axes), assessment, tuple(boundaries), Fidelity.NONLINEAR, engine)


def _grid_inputs(inputs: tuple[Transformer, Fluid, OperatingConditions],
                 axes: Sequence[SweepAxis]) -> tuple[Transformer, Fluid, OperatingConditions]:
    """The solver's inputs at every grid point (as :func:`_assess_rows` sets them)."""
    if len(axes) == 1:
        return with_values(inputs, [(axes[0].parameter, axes[0].values)])
    return with_values(inputs, [(axes[0].parameter, axes[0].values[:, None]), (axes[1].parameter, axes[1].values[None, :])])


#: Grid points the exact engine judges at once in a sweep: its searches hold a few kilobytes a
#: point (a 4,000,000-point sweep in one batch grew past 14 GB), so a grid is judged in blocks of
#: this many, elementwise and so the same bit for bit.
ENGINE_BLOCK_POINTS = 20_000
#: Most grid points a sweep judges on the exact engine (about 0.3 ms of CPU a point, margin and
#: creep boundary searched: a minute or two); --fidelity linear takes MAX_SWEEP_POINTS.
MAX_ENGINE_SWEEP_POINTS = 200_000


@dataclass(frozen=True)
class _Engine:
    """The exact engine as a sweep judges with it: the load's cavitation model, the spec's
    ``gate.min_margin`` (the margin search's gate, as ``judge`` passes it) and a cluster's
    ``map_chunks``."""

    cavitation: Cavitation
    gate: float
    map_chunks: Any = None

    def judgements(self, assessment: CreepAssessment, inputs: tuple[Transformer, Fluid, OperatingConditions],
                   with_margin: bool) -> list[Any]:
        """Every point's engine judgement (``assessment`` and ``inputs`` flat: one value a point);
        a point the closed form cannot assess is not simulated (its verdict ``unstable``, as in judge)."""
        from hydrocreep.engines.searches import engine_answer, run_alone

        found: list[Any] = run_alone(self._judgements(assessment, inputs, with_margin), engine_answer)
        return found

    def _judgements(self, assessment: CreepAssessment, inputs: tuple[Transformer, Fluid, OperatingConditions],
                    with_margin: bool) -> Any:
        """:meth:`judgements` as a computation whose margin searches are one stage
        (:data:`hydrocreep.engines.searches.Staged`; none on a cluster)."""
        from hydrocreep.engines.fidelity import EngineJudgement, fidelity_judgements, nonlinear_judgements_staged

        finite = ~np.ravel(assessment.non_finite())
        linear = list(np.ravel(assessment.verdicts()))
        checked = [v if finite[k] else Verdict.UNSTABLE for k, v in enumerate(linear)]
        size = len(checked)
        if with_margin and self.map_chunks is not None:
            found = fidelity_judgements(Fidelity.NONLINEAR, *inputs, checked, [self.cavitation] * size, self.map_chunks,
                                        [self.gate] * size)
        else:
            found = yield from nonlinear_judgements_staged(*inputs, checked, self.cavitation, with_margin,
                                                           [self.gate] * size if with_margin else None)
        return [j if finite[k] else EngineJudgement(linear[k]) for k, j in enumerate(found)]

    def grid(self, inputs: tuple[Transformer, Fluid, OperatingConditions], assessment: CreepAssessment) -> EngineGrid:
        """Every grid point's verdict, margin k* and its limit, and its lowest stable flow and
        speed, on the engine, in blocks of :data:`ENGINE_BLOCK_POINTS` points."""
        shape = assessment.shape
        flat = [_flattened(item, shape) for item in (assessment, *inputs)]
        size = math.prod(shape)
        blocks = [self._block(*(rows_of(item, slice(start, start + ENGINE_BLOCK_POINTS)) for item in flat))
                  for start in range(0, size, ENGINE_BLOCK_POINTS)]
        codes, margins, limited, flow, speed, breakaway = (np.concatenate(parts).reshape(shape) for parts in zip(*blocks))
        return EngineGrid(codes, margins, limited, flow, speed, breakaway)

    def _block(self, assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
               conditions: OperatingConditions) -> tuple[np.ndarray, ...]:
        """A block's verdict codes, margins, limits, lowest stable flows and speeds and breakaway margins (flat inputs):
        the engine's boundary where it started the point, the closed form's elsewhere, as judge
        reports them (:func:`hydrocreep.engines.creep_boundary.with_engine_boundary`)."""
        from hydrocreep.engines.creep_boundary import with_engine_boundary_staged
        from hydrocreep.engines.fidelity import STARTING
        from hydrocreep.engines.searches import engine_answer, run_staged

        inputs = (transformer, fluid, conditions)
        linear = np.ravel(assessment.verdicts())
        # the points with a start-up (the engine starts them): their closed-form verdict says so
        started = np.nonzero([verdict in STARTING for verdict in linear])[0]
        found, boundary = run_staged([self._judgements(assessment, inputs, True),
                                      with_engine_boundary_staged(assessment, *inputs, [self.cavitation] * linear.size,
                                                                  started)], engine_answer)
        return (np.array([VERDICTS.index(j.verdict) for j in found], dtype=np.int8),
                np.array([j.margin for j in found], dtype=float), np.array([j.limited_by for j in found], dtype=object),
                np.asarray(boundary.lowest_stable_flow, dtype=float), np.asarray(boundary.lowest_stable_speed, dtype=float),
                np.array([j.breakaway_margin for j in found], dtype=float))

    def codes(self, inputs: tuple[Transformer, Fluid, OperatingConditions]) -> NDArray[np.int8]:
        """The engine's verdict code at every point of ``inputs`` (no margin searched)."""
        assessment = _assess_checked(inputs)
        found = self.judgements(*_flat(assessment, inputs), False)
        return np.array([VERDICTS.index(j.verdict) for j in found], dtype=np.int8).reshape(assessment.shape)

    def margin(self, inputs: tuple[Transformer, Fluid, OperatingConditions]) -> FloatArray:
        """The engine's margin k* at every point of ``inputs``."""
        assessment = _assess_checked(inputs)
        found = self.judgements(*_flat(assessment, inputs), True)
        return np.array([j.margin for j in found], dtype=float).reshape(assessment.shape)


def _flat(assessment: CreepAssessment, inputs: tuple[Transformer, Fluid, OperatingConditions]
          ) -> tuple[CreepAssessment, tuple[Transformer, Fluid, OperatingConditions]]:
    """``assessment`` and ``inputs`` raveled over the assessment's shape (:func:`_flattened`)."""
    shape = assessment.shape
    transformer, fluid, conditions = (_flattened(item, shape) for item in inputs)
    return _flattened(assessment, shape), (transformer, fluid, conditions)


def _flattened(item: Any, shape: tuple[int, ...]) -> Any:
    """An input whose array fields are spread over the grid's ``shape``, raveled in C order
    (scalars stay: every point's)."""
    def value(field: Any) -> Any:
        return np.ravel(np.broadcast_to(field, shape)) if field is not None and np.ndim(field) else field

    return dataclasses.replace(item, **{f.name: value(getattr(item, f.name)) for f in dataclasses.fields(item)})


def _with_the_oil(axis: SweepAxis, spec: DesignSpec) -> SweepAxis:
    """The axis with its parameter bound to the spec (:func:`parameter_of`)."""
    return dataclasses.replace(axis, parameter=bind(axis.parameter, spec))


def bind(parameter: Parameter, spec: DesignSpec) -> Parameter:
    """The parameter as it acts on this spec's solver inputs: the oil temperature becomes the
    viscosity of the spec's oil at each value (a SweepError where the fluid has one viscosity);
    every other parameter is a field of the solver and stays as it is.

    Parameters
    ----------
    parameter
        Parameter, the parameter as the registry gives it
    spec
        DesignSpec, the spec swept

    Returns
    -------
    parameter : Parameter
        acting on the spec's solver inputs
    """
    if parameter.path != "temperature":
        return parameter
    if not spec.fluid.temperature_dependent:
        raise SweepError("the temperature needs a fluid whose viscosity follows it "
                         "(fluid.kinematic_viscosity and density, or iso_vg and viscosity_index)")
    return dataclasses.replace(parameter, transform=spec.fluid.viscosity_at)


def parameter_of(path: str, spec: DesignSpec, action: str = "sweep") -> Parameter:
    """:func:`parameter_named` bound to ``spec`` (:func:`bind`).

    Parameters
    ----------
    path
        a dotted spec path
    spec
        DesignSpec, the spec it acts on
    action
        what is done with it (``sweep``, ``fit``), named in an error

    Returns
    -------
    parameter : Parameter
        bound to ``spec``
    """
    return bind(parameter_named(path, action), spec)


def _checked_axes(axes: Any) -> list[SweepAxis]:
    """:func:`run_sweep`'s ``axes``: a mapping of dotted paths to ranges, or SweepAxis objects."""
    if isinstance(axes, Mapping):
        for path in axes:
            text("axes (a key)", path)
        return [_axis(path, values) for path, values in axes.items()]
    if isinstance(axes, (str, bytes)) or not isinstance(axes, Sequence) or not all(
            isinstance(axis, SweepAxis) for axis in axes):
        raise ArgumentError("axes", "expected a mapping of dotted field paths to ranges ({'load_flow': '10..50 L/min'})"
                                    f" or a list of SweepAxis, got {axes!r:.80}")
    return list(axes)


def _axis(path: str, values: Any) -> SweepAxis:
    """An axis from a range text, or from SI values (checked against the field's bounds)."""
    if isinstance(values, str):
        return axis_from_text(path, range_text=values)
    parameter = parameter_named(path)
    array = np.atleast_1d(np.asarray(values, dtype=float))
    if array.ndim != 1 or array.size == 0 or not np.all(np.isfinite(array)):
        raise SweepError(f"{path}: expected finite values")
    return SweepAxis(parameter, array)


def parameter_named(path: str, action: str = "sweep", aliases: Mapping[str, str] | None = None,
                    known: Sequence[str] | None = None) -> Parameter:
    """The parameter at a dotted spec path, or a SweepError saying it cannot be ``action``-ed
    (swept, fitted) and listing the names that can: the ``aliases`` (short names of paths,
    resolved here) and the paths, ``known`` (default: every sweepable path).

    Parameters
    ----------
    path
        a dotted spec path, or one of ``aliases``
    action
        what is done with it (``sweep``, ``fit``), named in an error
    aliases
        short name -> dotted path, or None
    known
        the paths that can be ``action``-ed; None: every sweepable path

    Returns
    -------
    parameter : Parameter
        Parameter
    """
    aliases = aliases or {}
    parameter = SWEEPABLE.get(aliases.get(path, path))
    if parameter is None:
        import difflib

        paths = list(known) if known is not None else [p for p in SWEEPABLE if not p.startswith("operating_points.")]
        hint = difflib.get_close_matches(path, [*aliases, *paths], n=1, cutoff=0.5)
        suggestion = f"; did you mean {hint[0]!r}?" if hint else ""
        raise SweepError(f"cannot {action} {path!r}{suggestion} (known: {', '.join([*aliases, *paths])})")
    return parameter


def _validated(path: str, text: str) -> float:
    from hydrocreep.specfile.models import field_value

    return field_value(path, text, SweepError)


#: Most values of a range given without a count: round steps are chosen so that a range has at
#: most this many, which a terminal's table shows without thinning.
ROUND_STEP_POINTS = 40


# An end converted to SI and back is off its round value by a few ulps (38 L/min reads
# 37.99999999999999): a round step within this fraction of a step (of the value, on a log
# axis) of an end is that end, not a second row beside it.
_SAME = 1e-9


def round_steps(low: float, high: float, parameter: Parameter, log: bool = False,
                most: int = ROUND_STEP_POINTS) -> FloatArray:
    """Values from ``low`` to ``high`` [SI] at round steps of the display unit, the ends
    included: the finest step of 1, 2 or 5 times a power of ten that gives at most ``most``
    values (``10..60 L/min``: 10, 12, ..., 60); with ``log``, the finest of the decade series
    1-2-5, 1-2-3-5 and 1 to 9 (times the powers of ten) that does.

    Parameters
    ----------
    low, high
        the range's ends, SI
    parameter
        Parameter, whose display unit the steps are round in
    log
        whether the steps are logarithmic
    most
        the most values

    Returns
    -------
    values : FloatArray
        the values, SI, ascending
    """
    a, b = sorted(float(v) for v in parameter.shown(np.array([low, high])))
    if log:
        candidates = [(1, 2, 3, 4, 5, 6, 7, 8, 9), (1, 2, 3, 5), (1, 2, 5), (1,)]
        first, last = math.floor(math.log10(a)), math.ceil(math.log10(b))
        for mantissas in candidates:
            inner = [m * 10.0**k for k in range(first, last + 1) for m in mantissas
                     if a * (1 + _SAME) < m * 10.0**k < b * (1 - _SAME)]
            if len(inner) + 2 <= most:
                break
    else:
        magnitude = 10.0 ** math.floor(math.log10((b - a) / (most - 1)))
        step = next(m * magnitude for m in (1, 2, 5, 10, 20, 50) if (b - a) / (m * magnitude) + 1 <= most)
        inner = [k * step for k in range(math.floor(a / step) + 1, math.ceil(b / step))
                 if a + _SAME * step < k * step < b - _SAME * step]
    shown = np.array([a, *inner, b])
    values = (shown + parameter.display_offset) * parameter.display_factor
    values[0], values[-1] = min(low, high), max(low, high)  # the ends exactly as given
    return values if low <= high else values[::-1]


def axes_from_text(
    param: str, range_text: str | None = None, values_text: str | None = None, points: int | None = 50,
    log: bool = False, param2: str | None = None, range2: str | None = None, values2: str | None = None,
    points2: int | None = 50, log2: bool = False,
) -> list[SweepAxis]:
    """The one or two axes of a sweep as the command line gives them (see :func:`axis_from_text`).

    Parameters
    ----------
    param, param2
        the first and second axis's dotted spec path (``param2`` None: one axis)
    range_text, range2
        each axis's range with its unit (``"10..50 L/min"``), or None
    values_text, values2
        each axis's values with their unit (``"10 MPa, 15 MPa"``), or None
    points, points2
        each axis's number of values in its range; None: at round steps
    log, log2
        whether each axis's values are spaced logarithmically

    Returns
    -------
    axes : list[SweepAxis]
        list of SweepAxis, one or two
    """
    axes = [axis_from_text(param, range_text, values_text, points, log)]
    if param2 is not None:
        axes.append(axis_from_text(param2, range2, values2, points2, log2))
    elif range2 is not None or values2 is not None:
        raise SweepError("--range2/--values2 need --param2")
    return axes


def axis_from_text(path: str, range_text: str | None = None, values_text: str | None = None,
                   points: int | None = 50, log: bool = False) -> SweepAxis:
    """A sweep axis from the command line: ``--range "1e-4 kg*m^2..1 kg*m^2" --points 50 [--log]``
    or ``--values "10 MPa, 15 MPa, 21 MPa"``; every value is checked as the spec checks it.
    ``points`` None: the range at round steps (:func:`round_steps`).

    Parameters
    ----------
    path
        the dotted spec path
    range_text
        the range with its unit (``"10..50 L/min"``), or None
    values_text
        the values with their unit (``"10 MPa, 15 MPa"``), or None
    points
        the number of values in the range; None: at round steps
    log
        whether the values are spaced logarithmically

    Returns
    -------
    axis : SweepAxis
        its values SI
    """
    parameter = parameter_named(path)
    if (range_text is None) == (values_text is None):
        raise SweepError(f"{path}: give either a range ('A..B') or a list of values ('a, b, c')")
    if values_text is not None:
        values = np.array([_validated(path, item) for item in values_text.split(",") if item.strip()])
        if values.size == 0:
            raise SweepError(f"{path}: no values given")
    else:
        from hydrocreep.specfile.units import UnitError, split_range

        try:
            assert range_text is not None  # one of the two, checked above
            ends = split_range(range_text)
        except UnitError as error:
            raise SweepError(f"{path}: {error}") from None
        low, high = (_validated(path, end) for end in ends)
        if low == high:
            raise SweepError(f"{path}: the range {range_text!r} has equal ends")
        if log and (low <= 0 or high <= 0):
            raise SweepError(f"{path}: a logarithmic range needs positive ends")
        if points is None:
            return _checked_steps(path, parameter, round_steps(low, high, parameter, log), log)
        if points < 2:
            raise SweepError("a range needs at least 2 points")
        if points > MAX_SWEEP_POINTS:
            raise LimitError(f"{path}: {points:,} points is more than a sweep takes ({MAX_SWEEP_POINTS:,})")
        if log:
            if low <= 0 or high <= 0:
                raise SweepError(f"{path}: a logarithmic range needs positive ends")
            values = np.geomspace(low, high, points)
        else:
            values = np.linspace(low, high, points)
    return _checked_steps(path, parameter, values, log)


def _checked_steps(path: str, parameter: Parameter, values: FloatArray, log: bool) -> SweepAxis:
    if parameter.field == "piston_count" and not np.all(values == np.round(values)):
        raise SweepError("transformer.pistons takes whole numbers: use --values, such as '5, 7, 9, 11'")
    return SweepAxis(parameter, values, log)


def margin_crossings(sweep: Sweep, level: float) -> list[tuple[float, bool]]:
    """Where the gating margin of a 1-D sweep (Z/Z0 of Eq. 33, or the engine's k* at nonlinear
    fidelity) crosses ``level`` (the gate's ``min_margin``): each ``(value, rising)``, the swept
    field's SI value located between the two grid values that straddle it by Brent's method on
    that margin (to 1e-12 relative on the closed form; on the engine to where its k*, located to
    :data:`~hydrocreep.engines.fidelity.MARGIN_RTOL`, crosses), and whether the margin is above
    ``level`` past it (``rising``: for values above it).

    Parameters
    ----------
    sweep
        Sweep, a 1-D sweep
    level
        the gate's ``min_margin``, [-]

    Returns
    -------
    crossings : list[tuple[float, bool]]
        list of (value, rising): the swept field's SI value, and whether the margin is above ``level`` past it
    """
    axis, inputs = _one_axis(sweep, "margin crossings")
    above = sweep.margin - level
    engine = _Engine(sweep.spec.load.cavitation_model, float(sweep.spec.gate.min_margin))

    def gap(value: float) -> float:
        if sweep.engine is not None:   # the engine's k* is located to its search's tolerance
            return float(engine.margin(_grid_inputs(inputs, [_at(axis, value)]))[0]) - level
        return float(_assess_rows(inputs, sweep.axes, np.array([value])).margin[0]) - level

    return _located(axis.values, np.isfinite(above), above >= 0, gap)


def start_crossings(sweep: Sweep) -> list[tuple[float, bool]]:
    """Where a 1-D sweep's points change between starting at every rotor angle and not
    (:attr:`Sweep.fraction_no_breakaway` above 0: rule ``cannot-start``): each ``(value, rising)``,
    the swept field's SI value bisected to 1e-12 relative on that test between the two grid
    values that straddle it, and whether values above it start everywhere.

    Parameters
    ----------
    sweep
        Sweep, a 1-D sweep

    Returns
    -------
    crossings : list[tuple[float, bool]]
        list of (value, rising): the swept field's SI value, and whether the rotor starts at every angle past it
    """
    from hydrocreep.model.startability import at_rest_fraction

    axis, inputs = _one_axis(sweep, "start-up crossings")
    fraction = np.ravel(sweep.fraction_no_breakaway)

    def starts(value: float) -> float:   # +1 where it starts at every angle: Brent's method bisects it
        transformer, _fluid, conditions = _grid_inputs(inputs, [_at(axis, value)])
        found = at_rest_fraction(_assess_rows(inputs, sweep.axes, np.array([value])), transformer, conditions)
        return 1.0 if float(found[0]) == 0.0 else -1.0

    return _located(axis.values, np.isfinite(fraction), ~(fraction > 0.0), starts)


def breakaway_crossings(sweep: Sweep, level: float) -> list[tuple[float, bool]]:
    """Where a 1-D sweep's breakaway margin (:attr:`Sweep.breakaway_margin`) crosses ``level``
    (the gate's ``min_breakaway_margin``): each ``(value, rising)``, located by Brent's method on
    that margin (a closed form at either fidelity, Eq. 12 at rest) to 1e-12 relative, and whether
    the margin is at least ``level`` past it. A point without a start-up has no breakaway margin
    (NaN): its verdict fails it, and no crossing is looked for beside it.

    Parameters
    ----------
    sweep
        Sweep, a 1-D sweep
    level
        the gate's ``min_breakaway_margin``, [-]

    Returns
    -------
    crossings : list[tuple[float, bool]]
        list of (value, rising): the swept field's SI value, and whether the margin is at least ``level`` past it
    """
    axis, inputs = _one_axis(sweep, "breakaway-margin crossings")
    above = np.ravel(sweep.breakaway_margin) - level
    engine = _Engine(sweep.spec.load.cavitation_model, float(sweep.spec.gate.min_margin))

    def gap(value: float) -> float:
        single = dataclasses.replace(sweep, axes=(_at(axis, value),), engine=None,
                                     assessment=_assess_rows(inputs, sweep.axes, np.array([value])))
        if sweep.engine is not None:
            flat = _flat(single.assessment, _grid_inputs(inputs, single.axes))
            return float(engine.judgements(*flat, True)[0].breakaway_margin) - level
        return float(single.breakaway_margin[0]) - level

    return _located(axis.values, np.isfinite(above), above >= 0, gap)


def _one_axis(sweep: Sweep, what: str) -> tuple[SweepAxis, tuple[Transformer, Fluid, OperatingConditions]]:
    """A 1-D sweep's axis and the inputs of its point (SI), or an ArgumentError naming ``what``."""
    if len(sweep.axes) != 1:
        raise ArgumentError("sweep", f"{what} are located along a 1-D sweep")
    return sweep.axes[0], sweep.base_inputs


def _at(axis: SweepAxis, value: float) -> SweepAxis:
    """The axis holding the one SI ``value``."""
    return dataclasses.replace(axis, values=np.array([value]))


def _located(values: FloatArray, defined: NDArray[np.bool_], passes: NDArray[np.bool_],
             gap: Callable[[float], float]) -> list[tuple[float, bool]]:
    """Each change of ``passes`` between two grid ``values`` where both are ``defined``, located
    by Brent's method on ``gap`` (positive where it passes) to 1e-12 relative, with whether the
    higher value passes."""
    from scipy.optimize import brentq

    values = np.asarray(values, dtype=float)
    # the grid steps that straddle a change, found at once (a Python test of each of a
    # 4,000,000-point sweep's steps took seconds)
    straddles = defined[:-1] & defined[1:] & (passes[:-1] != passes[1:])
    crossings = []
    for k in np.flatnonzero(straddles).tolist():
        low, high = sorted((float(values[k]), float(values[k + 1])))
        at = float(brentq(gap, low, high, xtol=1e-12 * max(abs(low), abs(high)), rtol=1e-12))
        higher = k + 1 if values[k + 1] > values[k] else k
        crossings.append((at, bool(passes[higher])))
    return crossings

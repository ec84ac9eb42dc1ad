"""Judge spec files: find them, load them, assess every operating point, apply the gate.

All operating points of all readable files are assessed in one vectorised call. A file that
cannot be read or validated contributes its problems and no points; the others are judged.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.engines.fidelity import (
    STARTING,
    EngineJudgement,
    fidelity_judgements,
    nonlinear_judgements_staged,
    piston_judgement,
    piston_passes,
    throttle_judgement,
)
from hydrocreep.errors import HydrocreepError, InputError, LimitError
from hydrocreep.gate.discovery import found_files
from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.gate.rules import margins_passed, verdict_passed, verdicts_passed
from hydrocreep.model.assessment import CreepAssessment, Verdict, assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, joined, point_of, rows_of, scalar
from hydrocreep.model.modes import DEFAULT_FIDELITY, Fidelity, mode
from hydrocreep.model.startability import averaged_breakaway_margins, point_startability
from hydrocreep.specfile.loader import LoadedSpec, PartialSpec, load_spec
from hydrocreep.specfile.problems import SpecError, SpecProblem
from hydrocreep.specfile.trust import MAX_STEADY_SPEED, assessment_problems
from hydrocreep.specfile.yaml_source import SPEC_SUFFIXES

if TYPE_CHECKING:
    from hydrocreep.engines.searches import Staged

__all__ = [
    "MAX_STEADY_SPEED",
    "SPEC_SUFFIXES",
    "assessment_problems",
    "judge",
    "judge_loaded",
    "judge_paths",
    "judge_specs",
    "point_problems",
]



def _speed_ripples(loaded: Sequence[LoadedSpec], counts: Sequence[int], transformer: Transformer, fluid: Fluid,
                   conditions: OperatingConditions) -> list[Any]:
    """Each point's periodic steady state with the pistons (:func:`hydrocreep.engines.smoothness.point_ripples`),
    None for a throttle-loaded design."""
    from hydrocreep.engines.smoothness import point_ripples

    flow_load = [item.spec.load.type != "throttle" for item, count in zip(loaded, counts) for _ in range(count)]
    return point_ripples(transformer, fluid, conditions, flow_load)


def judge(spec: Any, *, min_margin: float | None = None, fidelity: Fidelity | str = DEFAULT_FIDELITY) -> DesignJudgement:
    """Judge one design: each operating point's verdict, creep margin and gate (Eq. 25-36).

    Parameters
    ----------
    spec
        str, os.PathLike, LoadedSpec, DesignSpec or mapping
        A spec path, a loaded or validated spec, or a mapping as a spec file holds it
        (:mod:`hydrocreep.specfile.coercion`).
    min_margin
        float, optional
        The gate's least creep margin k* (dimensionless, >= 0; Z/Z0 of Eq. 33 at linear
        fidelity); None: the spec's ``gate.min_margin`` (1 by default), as ``--min-margin``.
    fidelity
        {"nonlinear", "linear", "piston"}, optional
        What gates, as ``--fidelity``: the exact engine of the declared load (the default),
        the paper's closed form, or the discrete pistons at their worst breakaway angle.

    Returns
    -------
    design : DesignJudgement
        DesignJudgement
        The points' assessment (SI), verdicts, margins, whether each passed, and the advice
        keyed by point name.

    Raises
    ------
    SpecError
        A spec that is not valid, or a point without a trustworthy verdict (located at its line).

    Examples
    --------
    >>> import hydrocreep
    >>> result = hydrocreep.judge("configs/prototype.yaml")          # doctest: +SKIP
    >>> result.all_passed, [v.value for v in result.assessment.verdicts()]  # doctest: +SKIP
    (False, ['creeps', 'stable'])
    """
    from hydrocreep.model.arguments import number
    from hydrocreep.specfile.coercion import as_loaded_spec

    number("min_margin", min_margin, low=0.0, none=True)  # as --min-margin takes it
    return judge_loaded(as_loaded_spec(spec), min_margin, mode(Fidelity, fidelity, "fidelity"))


def judge_loaded(loaded: LoadedSpec, min_margin: float | None = None,
                 fidelity: Fidelity = DEFAULT_FIDELITY) -> DesignJudgement:
    """Judge one loaded spec at ``fidelity``; raise :class:`SpecError` for points without a
    trustworthy verdict (:func:`point_problems`).

    Parameters
    ----------
    loaded
        LoadedSpec, the spec read, with its lines
    min_margin
        the gate's least margin k*, [-]; None: the spec's ``gate.min_margin``
    fidelity
        Fidelity, what gates

    Returns
    -------
    design : DesignJudgement
        each point's assessment (SI), verdict, margin and gate
    """
    design = judge_specs([loaded], min_margin, fidelity=fidelity)[0]
    problems = point_problems(design)
    if problems:
        raise SpecError(problems)
    return design


def point_problems(design: DesignJudgement) -> list[SpecProblem]:
    """Points of a judged design that have no trustworthy verdict: an intermediate result that
    overflowed, or a steady speed beyond :data:`MAX_STEADY_SPEED`. Located at the point's line.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec

    Returns
    -------
    problems : list[SpecProblem]
        list of SpecProblem, located at the points' lines
    """
    return assessment_problems(design.loaded, design.assessment, range(design.assessment.verdict_code.size))


def judge_specs(
    loaded: Sequence[LoadedSpec], min_margin: float | None = None, advise: bool | None = False,
    fidelity: Fidelity | str = DEFAULT_FIDELITY, max_creep_probability: float | None = None, probability: bool = True,
    map_chunks: Any = None,
) -> list[DesignJudgement]:
    """Assess every operating point of the loaded specs in one vectorised pass.

    ``min_margin`` overrides each spec's ``gate.min_margin``. Advice (what to change) is
    computed for the points that fail the gate, for every point with ``advise=True``, and for
    none with ``advise=None``. With ``fidelity="nonlinear"`` every point is also run through
    the exact engine, with ``"piston"`` through the discrete-piston model at its
    worst breakaway angle (:mod:`hydrocreep.engines.fidelity`), and a point passes when that verdict is
    ``stable`` (the margin is the closed form's and gates the linear fidelity).

    A spec with tolerances and a creep-probability gate (``gate.max_creep_probability``, or
    ``max_creep_probability`` over every spec) has each point's probability of creep estimated
    (:mod:`hydrocreep.studies.uncertainty`, ``gate.samples`` draws of ``gate.seed``); a point passes
    only when the upper end of the 95 % interval is within the gate as well (``probability=False``
    leaves that to the caller). ``map_chunks`` runs the higher-fidelity simulations and the
    creep-probability study on a cluster (:mod:`hydrocreep.studies.cluster`), with the same results.

    Parameters
    ----------
    loaded
        the LoadedSpec of each spec
    min_margin
        the gate's least margin k*, [-]; None: each spec's ``gate.min_margin``
    advise
        True: advice for every point; False: for the failing ones; None: for none
    fidelity
        what gates (``nonlinear``, ``linear``, ``piston``)
    max_creep_probability
        the creep-probability gate over every spec, [-]; None: each spec's
    probability
        whether the creep-probability gates are applied here (else by the caller)
    map_chunks
        a cluster's map (:mod:`hydrocreep.studies.cluster`), or None (here)

    Returns
    -------
    designs : list[DesignJudgement]
        list of DesignJudgement, one a spec, in order
    """
    fidelity = mode(Fidelity, fidelity, "fidelity")
    if not loaded:
        return []
    transformer, fluid, conditions, counts = _stack(loaded)
    assessment, boundaries = _throttle_lowest_flows(loaded, counts, assess_points(transformer, fluid, conditions), transformer,
                                                    fluid, conditions)
    gates = [min_margin if min_margin is not None else item.spec.gate.min_margin for item in loaded]
    breakaway_gates = np.repeat([item.spec.gate.min_breakaway_margin for item in loaded], counts)
    linear: list[Verdict] = list(assessment.verdicts())
    breakaway = averaged_breakaway_margins(assessment, transformer, conditions)
    gate_per_point = np.repeat(gates, counts)
    passed = margins_passed(np.array(linear, dtype=object), np.asarray(assessment.margin, dtype=float),
                            ["creep"] * len(linear), breakaway, gate_per_point, breakaway_gates)
    verdicts = {Fidelity.LINEAR: linear}
    worst_angles: list[float] = [math.nan] * len(linear)
    margins = {Fidelity.LINEAR: np.asarray(assessment.margin, dtype=float)}
    engine: list[EngineJudgement] = []
    ripples: list[Any] = []
    lowest_flows = {Fidelity.LINEAR: np.asarray(assessment.lowest_stable_flow, dtype=float)}
    lowest_speeds = {Fidelity.LINEAR: np.asarray(assessment.lowest_stable_speed, dtype=float)}
    engine, (floor, step_gates), assessment = _searched(loaded, counts, fidelity, assessment, linear, gates,
                                                        (transformer, fluid, conditions), map_chunks,
                                                        (lowest_flows, lowest_speeds))
    if fidelity != "linear":
        verdicts[fidelity] = [j.verdict for j in engine]
        margins[fidelity] = np.array([j.margin for j in engine], dtype=float)
        if fidelity == "piston":
            worst_angles = [j.angle for j in engine]
            ripples = _speed_ripples(loaded, counts, transformer, fluid, conditions)
        breakaway = np.array([j.breakaway_margin for j in engine], dtype=float)
        passed = margins_passed(np.array([j.verdict for j in engine], dtype=object), margins[fidelity],
                                [j.limited_by for j in engine], breakaway, gate_per_point, breakaway_gates)
    starting, at_breakaway = point_startability(assessment, transformer, conditions)
    passed = passed & ~(starting.fraction > 0.0)
    ramp = _ramp_down(loaded, counts, assessment, transformer, fluid, conditions, fidelity)
    judgements = []
    start = 0
    for item, count, gate, step_gate, boundary in zip(loaded, counts, gates, step_gates, boundaries):
        part = slice(start, start + count)
        within = np.ones(count, dtype=bool) if step_gate is None else step_gate.passed
        judgements.append(DesignJudgement(
            item, assessment[part], float(gate), passed[part] & within, step_down=floor[part], step_down_gate=step_gate,
            min_breakaway_margin=float(item.spec.gate.min_breakaway_margin), breakaway_margins=breakaway[part],
            startability=starting.part(start, start + count),
            startability_at_breakaway=at_breakaway.part(start, start + count),
            ramp_down=ramp[part], fidelity=fidelity,
            verdicts={name: values[part] for name, values in verdicts.items()}, worst_angles=worst_angles[part],
            margins={name: values[part] for name, values in margins.items()},
            margin_limited_by=[j.limited_by for j in engine[part]],
            no_breakaway_angles=[(j.no_breakaway, j.no_breakaway_fraction) for j in engine[part]],
            speed_ripples=ripples[part], throttle_boundary=boundary,
            lowest_stable_flows={name: values[part] for name, values in lowest_flows.items()},
            lowest_stable_speeds={name: values[part] for name, values in lowest_speeds.items()},
            switch_on=_switch_ons(item, assessment[part])))
        start += count
    return _advised_and_gated(judgements, (transformer, fluid, conditions), counts, fidelity, advise, probability,
                              max_creep_probability, map_chunks)


#: How the progress display names the searches of :func:`_searched`, which share their rounds.
_SEARCHED = ("margins, lowest stable flows and step-down floors on the exact engine", "searches")


def _searched(loaded: Sequence[LoadedSpec], counts: list[int], fidelity: Fidelity, assessment: CreepAssessment,
              linear: list[Verdict], gates: list[float], inputs: tuple[Transformer, Fluid, OperatingConditions],
              map_chunks: Any, boundaries: tuple[dict[Fidelity, np.ndarray], dict[Fidelity, np.ndarray]],
              ) -> tuple[list[EngineJudgement], tuple[Any, list[Any]], CreepAssessment]:
    """The searches of a judgement on the engine: every point's judgement at ``fidelity``
    (:func:`_engine_judgements`; none at linear fidelity), its step-down floor and gate
    (:func:`_step_down`) and, above linear fidelity, its lowest stable flow and speed on the
    exact engine (:func:`_engine_boundaries`, recorded in ``boundaries``). Their searches share
    their rounds: one batched engine run a round for all three (:func:`hydrocreep.engines.searches.run_staged`)."""
    from hydrocreep.engines.searches import engine_answer, run_staged

    staged: list[Staged[Any]] = [
        _engine_judgements(loaded, counts, fidelity, assessment, linear, gates, inputs, map_chunks),
        _step_down(loaded, counts, assessment, *inputs, fidelity != "linear")]
    if fidelity != "linear":
        staged.append(_engine_boundaries(loaded, counts, assessment, inputs, linear, *boundaries))
    engine, floors, *bounded = run_staged(staged, engine_answer, _SEARCHED)
    return engine, floors, bounded[0] if bounded else assessment


def _engine_judgements(loaded: Sequence[LoadedSpec], counts: list[int], fidelity: Fidelity,
                       assessment: CreepAssessment, linear: list[Verdict], gates: list[float],
                       inputs: tuple[Transformer, Fluid, OperatingConditions], map_chunks: Any) -> Staged[list[EngineJudgement]]:
    """Every point judged at ``fidelity`` (nonlinear: the exact engine; piston: the discrete
    pistons; none at linear fidelity), a point the closed form cannot assess kept at its
    closed-form verdict (not simulated); a throttle's points at its own law, a point the engine
    could not judge refused. On the exact engine here, the margins' searches are one stage
    (:data:`~hydrocreep.engines.searches.Staged`); on a cluster or with the pistons, none."""
    if fidelity == "linear":
        return []
    transformer, fluid, conditions = inputs
    finite = ~assessment.non_finite()  # a point the closed form cannot assess is not simulated
    on_throttle = _throttle_points(loaded, counts, linear)   # judged at the throttle's own law below
    checked = [v if finite[k] and not on_throttle[k] else Verdict.UNSTABLE for k, v in enumerate(linear)]
    cavitation = [item.spec.load.cavitation_model for item, count in zip(loaded, counts) for _ in range(count)]
    gate_per_point = [float(g) for g in np.repeat(gates, counts)]
    if fidelity == "nonlinear" and map_chunks is None:
        engine = yield from nonlinear_judgements_staged(transformer, fluid, conditions, checked, cavitation,
                                                        gates=gate_per_point)
    else:
        engine = fidelity_judgements(fidelity, transformer, fluid, conditions, checked, cavitation, map_chunks,
                                     gate_per_point)
    engine = [j if finite[k] else EngineJudgement(linear[k]) for k, j in enumerate(engine)]
    _throttle_fidelity(loaded, counts, linear, engine, fidelity, gates)
    _refuse_unjudged(loaded, counts, engine)
    return engine


def _advised_and_gated(judgements: list[DesignJudgement], inputs: tuple[Transformer, Fluid, OperatingConditions],
                       counts: list[int], fidelity: Fidelity, advise: bool | None, probability: bool,
                       max_creep_probability: float | None, map_chunks: Any) -> list[DesignJudgement]:
    """The judgements with their advice (none with ``advise=None``; confirmed at the engine
    fidelities) and, with ``probability``, each through its creep-probability gate."""
    if advise is not None:
        from hydrocreep.gate.start_advice import startable_advice
        from hydrocreep.gate.throttle_advice import confirm_throttle_advice

        _advise_all(judgements, inputs, counts, advise)
        if fidelity in ("nonlinear", "piston"):
            _confirm_advice(judgements, inputs, counts, fidelity)
        startable_advice(judgements, inputs, counts, fidelity)
        confirm_throttle_advice(judgements, fidelity)   # on the design itself: its operating point moves
    if not probability:
        return judgements
    return [_probability_gate(design, max_creep_probability, map_chunks) for design in judgements]


def _point_loads(loaded: Sequence[LoadedSpec], counts: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Each point's load as the load-change searches take it: its design's cavitation model, and
    whether the load keeps its flow (not a throttle)."""
    cavitation = np.repeat([item.spec.load.cavitation_model for item in loaded], counts)
    constant = np.repeat([item.spec.load.type != "throttle" for item in loaded], counts)
    return cavitation, constant


def _switch_ons(item: LoadedSpec, assessment: CreepAssessment) -> list[Any]:
    """Each point's first start-up under the spec's first-order supply (:mod:`hydrocreep.engines.switch_on`),
    or why it is not given (a point with no start-up); empty without ``supply:``. A time constant
    the engine refuses (resonant, or a window past its limit) is a problem located at
    ``supply.time_constant``: the spec is not judged."""
    spec = item.spec
    if spec.supply is None:
        return []
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.switch_on import switch_on

    found: list[Any] = []
    problems = []
    for index, verdict in enumerate(assessment.verdicts()):
        if verdict not in (Verdict.STABLE, Verdict.CREEPS) or bool(assessment[index:index + 1].non_finite()[0]):
            found.append("the point has no start-up to simulate")
            continue
        try:
            system = SlideSystem.from_design(*spec.point_inputs(index))
            found.append(switch_on(system, spec.supply.time_constant, spec.load.cavitation_model))
        except HydrocreepError as error:
            name = spec.operating_points[index].name
            problems.append(item.problem_at(("supply", "time_constant"), f"at point {name!r}: {error}"))
    if problems:
        raise SpecError(problems)
    return found


def _ramp_down(loaded: Sequence[LoadedSpec], counts: list[int], assessment: CreepAssessment, transformer: Transformer,
               fluid: Fluid, conditions: OperatingConditions, fidelity: Fidelity) -> Any:
    """Every point's ``min_ramp_down_time`` down to the lowest stable flow ``assessment`` holds,
    the gating fidelity's (the exact engine's above linear fidelity, which the ramp's value is
    too where the ramp keeps the rotor turning without a cavity: docs/derivations.md section 16)."""
    from hydrocreep.engines.ramp_down import ramp_down_time

    cavitation, constant = _point_loads(loaded, counts)
    return ramp_down_time(assessment, transformer, fluid, conditions, cavitation, constant,
                          Fidelity.LINEAR if fidelity == Fidelity.LINEAR else Fidelity.NONLINEAR)


def _step_down(loaded: Sequence[LoadedSpec], counts: list[int], assessment: CreepAssessment, transformer: Transformer,
               fluid: Fluid, conditions: OperatingConditions, on_engine: bool) -> Staged[tuple[Any, list[Any]]]:
    """Every point's step-down floor (:mod:`hydrocreep.engines.load_changes`, the load's cavitation
    model; none for a throttle load) and per design its ``gate.min_step_down`` step (or None).
    ``on_engine`` (above linear fidelity): the floor and the step on the exact engine, where the
    closed form's validity ends at a cavitating load (at piston fidelity too: a running rotor's
    floor is the averaged pistons', whose breakaway angle does not enter a step)."""
    from hydrocreep.engines.load_changes import gating_floors_staged, step_down_gate

    cavitation, constant = _point_loads(loaded, counts)
    floor, systems, simulate = yield from gating_floors_staged(assessment, transformer, fluid, conditions, cavitation,
                                                               constant, on_engine)
    gates: list[Any] = []
    start = 0
    for item, count in zip(loaded, counts):
        fraction = item.spec.gate.min_step_down
        rows = np.arange(start, start + count)
        gate = None if fraction is None else step_down_gate(
            assessment[rows], rows_of(transformer, rows), rows_of(fluid, rows), rows_of(conditions, rows),
            float(fraction), cavitation[rows], constant[rows])
        if gate is not None and on_engine:
            gate = gate.on_engine(systems.take(rows), simulate[rows], cavitation[rows])
        gates.append(gate)
        start += count
    return floor, gates


def _has_study(design: DesignJudgement, override: float | None) -> bool:
    """Whether :func:`_probability_gate` runs a study of the design (it has tolerances and a gate)."""
    spec = design.loaded.spec
    return bool(spec.tolerances) and (override if override is not None else spec.gate.max_creep_probability) is not None


class _StudiesProgress:
    """One ``progress(done, total)`` over the creep-probability studies of ``count`` designs, each
    telling its own chunks: the studies finished and the one running are counted as they are, each
    one still to run as the running one's size (an estimate until the last starts); done never
    falls, and reaches the total at the end."""

    def __init__(self, progress: Callable[[int, int], None] | None, count: int) -> None:
        self.progress, self.left, self.finished_chunks, self.current = progress, count, 0, 0

    def next(self) -> Callable[[int, int], None] | None:
        """The callback of the next design's study."""
        if self.progress is None:
            return None
        self.finished_chunks += self.current
        self.current, self.left = 0, self.left - 1
        progress = self.progress

        def told(done: int, total: int) -> None:
            self.current = done
            progress(self.finished_chunks + done, self.finished_chunks + total * (1 + self.left))

        return told

    def finished(self) -> None:
        if self.progress is not None and (self.finished_chunks or self.current):
            done = self.finished_chunks + self.current
            self.progress(done, done)


def _probability_gate(design: DesignJudgement, override: float | None, map_chunks: Any = None,
                      progress: Callable[[int, int], None] | None = None) -> DesignJudgement:
    """The design with its creep probability judged, where it has tolerances and a gate
    (``progress``: told of the study's chunks, as :func:`~hydrocreep.studies.uncertainty.uncertainty` tells them)."""
    gate = design.loaded.spec.gate
    limit = override if override is not None else gate.max_creep_probability
    if limit is None:
        return design
    if not design.loaded.spec.tolerances:  # only a command-line gate: the spec's own is refused
        return dataclasses.replace(design, probability_not_applicable=True)
    from hydrocreep.studies.uncertainty import uncertainty

    if design.fidelity == "piston":
        raise InputError("the creep-probability gate does not run at piston fidelity: each unit drawn would need "
                         "its own worst-angle search (about a second each, hours for the gate's "
                         f"{gate.samples:,} units); gate the probability with --fidelity nonlinear or linear")
    study = uncertainty(design.loaded, samples=gate.samples, seed=gate.seed, map_chunks=map_chunks,
                        fidelity=design.fidelity, engine_quantiles=False,  # the gate needs the verdicts only
                        progress=progress)
    judged = dataclasses.replace(design, max_creep_probability=float(limit), creep_probability=study.points)
    within = np.array([judged.probability_passed(k) for k in range(len(study.points))], dtype=bool)
    return dataclasses.replace(judged, passed=design.passed & within)


def _throttle_lowest_flows(loaded: Sequence[LoadedSpec], counts: list[int], assessment: CreepAssessment,
                           transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                           ) -> tuple[CreepAssessment, list[Any]]:
    """The assessment with a throttle-loaded point's lowest stable flow and speed those of the
    throttle's opening on the creep boundary (:func:`hydrocreep.model.throttle_boundary.throttle_boundary`,
    the throttle re-linearised there), all throttle points in one search; and per design that
    :class:`~hydrocreep.model.throttle_boundary.ThrottleBoundary` (None for a constant-flow load)."""
    throttled = [item.spec.load.type == "throttle" for item in loaded]
    if not any(throttled):
        return assessment, [None] * len(loaded)
    from hydrocreep.model.throttle_boundary import throttle_boundary

    rows = np.nonzero(np.repeat(throttled, counts))[0]
    specs = [item.spec for item, throttle in zip(loaded, throttled) if throttle]
    sizes = [count for count, throttle in zip(counts, throttled) if throttle]
    # the machine's own leakage (read from the spec: the stacked inputs hold the linearised C_s')
    leakage = np.repeat([float(spec.transformer.loss_coefficients.leakage) for spec in specs], sizes)
    boundary = throttle_boundary(assessment[rows], dataclasses.replace(rows_of(transformer, rows), leakage_coefficient=leakage),
                                 rows_of(fluid, rows), rows_of(conditions, rows).supply_pressure,
                                 np.repeat([spec.load.throttle_coefficient for spec in specs], sizes))
    flows, speeds = (np.array(values, dtype=float, copy=True)
                     for values in (assessment.lowest_stable_flow, assessment.lowest_stable_speed))
    flows[rows], speeds[rows] = boundary.flow, boundary.speed
    per_design: list[Any] = []
    offset = 0
    for throttle, count in zip(throttled, counts):
        per_design.append(boundary[offset:offset + count] if throttle else None)
        offset += count if throttle else 0
    return dataclasses.replace(assessment, lowest_stable_flow=flows, lowest_stable_speed=speeds), per_design


def _engine_boundaries(loaded: Sequence[LoadedSpec], counts: list[int], assessment: CreepAssessment,
                       inputs: tuple[Transformer, Fluid, OperatingConditions], linear: Sequence[Verdict],
                       flows: dict[Fidelity, np.ndarray], speeds: dict[Fidelity, np.ndarray]) -> Staged[CreepAssessment]:
    """The assessment with the exact engine's lowest stable flow and speed
    (:func:`hydrocreep.engines.creep_boundary.lowest_stable_flows`) at every constant-flow point
    with a start-up (its closed-form verdict ``stable`` or ``creeps``, the points the engine
    starts; a throttle keeps its re-linearised boundary, a point without a start-up the closed
    form's), recorded in ``flows`` and ``speeds`` as ``nonlinear``. Its searches are one stage."""
    from hydrocreep.engines.creep_boundary import with_engine_boundary_staged

    _, constant = _point_loads(loaded, counts)
    started = np.array([verdict in STARTING for verdict in linear], dtype=bool)
    rows = np.nonzero(constant & started)[0]
    cavitation = [item.spec.load.cavitation_model for item, count in zip(loaded, counts) for _ in range(count)]
    on_engine = yield from with_engine_boundary_staged(assessment, *inputs, cavitation, rows)
    flows[Fidelity.NONLINEAR] = np.asarray(on_engine.lowest_stable_flow, dtype=float)
    speeds[Fidelity.NONLINEAR] = np.asarray(on_engine.lowest_stable_speed, dtype=float)
    return on_engine


def _throttle_points(loaded: Sequence[LoadedSpec], counts: list[int], linear: Sequence[Verdict]) -> list[bool]:
    """Whether each point is one :func:`_throttle_fidelity` judges with the real throttle: a
    throttle-loaded point the closed form starts. The bulk judgement skips these (its
    judgement of the linearised inputs would be replaced, at the pistons' seconds a point)."""
    throttled = [item.spec.load.type == "throttle" for item, count in zip(loaded, counts) for _ in range(count)]
    return [on and verdict in STARTING for on, verdict in zip(throttled, linear)]


def _throttle_fidelity(loaded: Sequence[LoadedSpec], counts: list[int], linear: Sequence[Verdict],
                       engine: list[EngineJudgement], fidelity: Fidelity, gates: Sequence[float]) -> None:
    """The nonlinear and piston judgements of throttle-loaded points, with the real throttle (the
    bulk check ran on the linearised inputs)."""

    offset = 0
    for item, count, gate in zip(loaded, counts, gates):
        if item.spec.load.type == "throttle":
            coefficient = item.spec.load.throttle_coefficient
            for index in range(count):
                if linear[offset + index] in STARTING:
                    point = item.spec.point_inputs(index)
                    engine[offset + index] = (piston_judgement(*point, throttle=coefficient, gate=float(gate))
                                              if fidelity == "piston"
                                              else throttle_judgement(*point, coefficient, gate=float(gate)))
        offset += count


def _refuse_unjudged(loaded: Sequence[LoadedSpec], counts: list[int], engine: list[EngineJudgement]) -> None:
    """A point whose engine judgement was refused (its work reached the engine's limit) is a
    problem located at that point's line: the spec is not judged, and the others are."""
    problems = []
    offset = 0
    for item, count in zip(loaded, counts):
        for index in range(count):
            if engine[offset + index].refused:
                file, line = item.point_location(index)
                problems.append(SpecProblem(file, line, f"operating_points[{index}]", engine[offset + index].refused))
        offset += count
    if problems:
        raise SpecError(problems)


_Point = tuple[Transformer, Fluid, OperatingConditions]


def _confirm_advice(judgements: list[DesignJudgement], inputs: _Point, counts: list[int], fidelity: Fidelity) -> None:
    """Each suggestion that reaches the gate, judged at the gating ``fidelity``: on the exact
    engine moved to the engine's own crossing (:func:`_refine_advice`); with the discrete pistons
    re-judged at their worst angle, and dropped if it fails there (a stop, a rotor that cannot
    break away): advice never suggests a value that fails the point another way."""
    from hydrocreep.model.parameters import SWEEPABLE, with_values

    candidates: list[tuple[DesignJudgement, int, int, _Point]] = []   # each with its point's inputs
    offset = 0
    for design, count in zip(judgements, counts):
        if design.loaded.spec.load.type != "throttle":  # confirmed only for a constant-flow load
            for index, suggestions in design.advised():
                point = (point_of(inputs[0], offset + index), point_of(inputs[1], offset + index),
                         point_of(inputs[2], offset + index))
                candidates += [(design, index, position, point)
                               for position, suggestion in enumerate(suggestions) if suggestion.reaches_gate]
        offset += count
    if not candidates:
        return
    if fidelity == Fidelity.NONLINEAR:
        _refine_advice(judgements, candidates)
        return
    changed = [with_values(point, [(SWEEPABLE[suggestion.parameter], suggestion.value)])
               for design, index, position, point in candidates
               for suggestion in (design.advice_of(index)[position],)]
    reaches = _pistons_pass(candidates, changed)
    outcome = {(id(design), index, position): reached
               for (design, index, position, _), reached in zip(candidates, reaches)}
    for design in judgements:
        for index, suggestions in design.advised():
            kept = [(suggestion, outcome.get((id(design), index, position))) for position, suggestion in enumerate(suggestions)]
            design.advice[design.point_name(index)] = [s if reached is None else dataclasses.replace(s, confirmed=True)
                                    for s, reached in kept if reached is not False]


def _refine_advice(judgements: list[DesignJudgement], candidates: list[tuple[DesignJudgement, int, int, _Point]]) -> None:
    """Each suggestion that reaches the gate (its design, point index, position, the point's
    inputs) moved to the exact engine's own crossing
    (:func:`hydrocreep.gate.engine_advice.refined_on_engine`), confirmed; one the engine cannot
    reach within the parameter's limits is dropped."""
    from hydrocreep.gate.engine_advice import EngineCandidate, refined_on_engine
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.studies.advice import advice_bounds, field_limits

    def candidate(design: DesignJudgement, index: int, position: int, point: _Point) -> EngineCandidate:
        suggestion = design.advice_of(index)[position]
        low, high = (float(end) for end in field_limits(suggestion.parameter, scalar(point[0].wrap_angle_T)))
        bound = advice_bounds(design.loaded.spec).get(suggestion.parameter, (-math.inf, math.inf))
        present = float(SWEEPABLE[suggestion.parameter].value_in(point))
        return EngineCandidate(suggestion.parameter, present, suggestion.value, (max(low, bound[0]), min(high, bound[1])),
                               design.min_margin, design.loaded.spec.load.cavitation_model, point,
                               passing=verdict_passed(design, index))

    found = refined_on_engine([candidate(*asked) for asked in candidates])
    revised: dict[int, dict[tuple[int, int], float | None]] = {}
    for (design, index, position, _), value in zip(candidates, found):
        revised.setdefault(id(design), {})[index, position] = value
    for design in judgements:
        design.revise_advice(revised.get(id(design), {}), confirmed=True)


def _pistons_pass(candidates: list[tuple[DesignJudgement, int, int, _Point]], changed: list[_Point]) -> list[bool]:
    """Whether each suggested point (``changed``: its inputs with the suggestion's value) reaches
    its design's gate with the discrete pistons: a start-up to simulate (the closed form's
    verdict), then each suggestion's angles checked from the displacements first, its worst angle
    and its gate, each within a bounded work (:func:`piston_passes`)."""
    transformer = joined([point[0] for point in changed])
    fluid = joined([point[1] for point in changed])
    conditions = joined([point[2] for point in changed])
    starting = [verdict in STARTING for verdict in assess_points(transformer, fluid, conditions).verdicts()]
    return [bool(start) and piston_passes(*point, design.loaded.spec.load.cavitation_model, gate=design.min_margin)
            for (design, *_), point, start in zip(candidates, changed, starting)]


def _advise_all(judgements: list[DesignJudgement], inputs: tuple[Transformer, Fluid, OperatingConditions],
                counts: list[int], everywhere: bool) -> None:
    """Advice for the points that need it, all designs that share their advice settings in one
    batch (:func:`hydrocreep.studies.advice.advise_points`: each point's suggestions
    made into objects when a report reads them)."""
    from hydrocreep.studies.advice import advice_bounds, advise_points, advised_parameters

    groups: dict[tuple[tuple[str, ...], tuple[tuple[str, tuple[float, float]], ...]],
                 list[tuple[int, DesignJudgement, int]]] = {}
    offset = 0
    for design, count in zip(judgements, counts):
        key = (advised_parameters(design.loaded.spec), tuple(sorted(advice_bounds(design.loaded.spec).items())))
        finite = np.isfinite(design.assessment.natural_frequency) & np.isfinite(design.assessment.damping_ratio)
        wanted = finite if everywhere else finite & ~verdicts_passed(design)   # the margin's advice
        if wanted.any():
            groups.setdefault(key, []).extend((offset + index, design, index) for index in np.flatnonzero(wanted).tolist())
        offset += count
    for (parameters, bounds), members in groups.items():
        rows = np.array([row for row, _, _ in members])
        gates = np.array([design.min_margin for _, design, _ in members])
        found = advise_points(rows_of(inputs[0], rows), rows_of(inputs[1], rows), rows_of(inputs[2], rows), gates,
                              list(parameters), dict(bounds))
        for (_, design, index), suggestions in zip(members, found):
            design.advice[design.point_name(index)] = suggestions


def judge_paths(
    paths: Iterable[str | os.PathLike[str]], min_margin: float | None = None,
    extends_root: str | os.PathLike[str] | None = None, *, exclude: Sequence[str] = (), advise: bool | None = False,
    fidelity: Fidelity | str = DEFAULT_FIDELITY, max_creep_probability: float | None = None, map_chunks: Any = None,
    before_work: Callable[[set[str]], None] | None = None, progress: Callable[[int, int], None] | None = None,
    engine_progress: Callable[[int, int, tuple[str, str]], None] | None = None,
) -> JudgeReport:
    """Find, load and judge the specs under ``paths``. ``extends`` in a spec reads only inside
    ``extends_root`` (default: the folder named, or the named file's own folder); ``exclude``
    globs leave files of a folder out; a spec marked ``partial: true`` (a base meant only to be
    extended) is skipped, not judged. ``before_work`` is called with every file read (the
    specs and the bases they extend) once they are loaded and before any is judged: the
    command line checks its outputs there. ``progress(done, total)`` is told of the chunks of
    units drawn by the creep-probability gates, the longest part of a judgement with
    tolerances (:class:`_StudiesProgress`); ``engine_progress(done, total, (what, unit))`` of the
    rounds of the exact engine's searches, stage by stage (margins, lowest stable flows,
    step-down floors, advice: :func:`hydrocreep.engines.searches.reporting`). ``fidelity`` is what
    gates, as ``judge --fidelity`` takes it (the exact engine of the load by default,
    :data:`~hydrocreep.model.modes.DEFAULT_FIDELITY`, as the command line and :func:`judge`).

    Parameters
    ----------
    paths
        the files and folders to judge
    min_margin
        the gate's least margin k*, [-]; None: each spec's ``gate.min_margin``
    extends_root
        the folder ``extends`` may read from; None: the folder named or the file's own
    exclude
        globs of files left out of a folder
    advise
        True: advice for every point; False: for the failing ones; None: for none
    fidelity
        what gates (``nonlinear``, ``linear``, ``piston``)
    max_creep_probability
        the creep-probability gate over every spec, [-]; None: each spec's
    map_chunks
        a cluster's map (:mod:`hydrocreep.studies.cluster`), or None (here)
    before_work
        called with every file read before any is judged, or None
    progress
        ``progress(done, total)``, told of the creep-probability gates' chunks, or None
    engine_progress
        ``engine_progress(done, total, (what, unit))``, told of the engine's search rounds, or None

    Returns
    -------
    report : JudgeReport
        the designs judged and the problems of the files that could not be
    """
    paths = _checked_arguments(paths, min_margin, extends_root, exclude, advise, max_creep_probability,
                               (map_chunks, before_work, progress, engine_progress))
    skipped: list[tuple[str, str]] = []
    roots: dict[str, str] = {}
    files, problems = found_files(paths, skipped, roots, exclude)
    loaded, load_problems, partial_only = load_files(files, roots, extends_root, skipped)
    problems.extend(load_problems)
    if before_work is not None:
        before_work(set(files) | {problem.file for problem in problems} | {f for spec in loaded for f in spec.files})
    designs, faults, later = judge_loaded_specs(loaded, min_margin, advise, fidelity, max_creep_probability, map_chunks,
                                                progress, engine_progress)
    return JudgeReport(designs, problems + faults + later, skipped, files, partial_only=partial_only)




def load_files(files: Sequence[str], roots: dict[str, str], extends_root: str | os.PathLike[str] | None,
               skipped: list[tuple[str, str]]) -> tuple[list[LoadedSpec], list[SpecProblem], bool]:
    """The specs of ``files`` loaded (``extends`` read below ``extends_root``, else the file's
    root), their problems, and whether every one was a partial base (appended to ``skipped``).

    Parameters
    ----------
    files
        the spec files
    roots
        each file's extends root
    extends_root
        the folder ``extends`` may read from, or None (each file's root)
    skipped
        appended to: (path, why) of each partial base

    Returns
    -------
    loaded : list[LoadedSpec]
        list of LoadedSpec
    problems : list[SpecProblem]
        list of SpecProblem, the files that could not be loaded
    partial_only : bool
        whether every file was a partial base
    """
    loaded: list[LoadedSpec] = []
    problems: list[SpecProblem] = []
    partial_only = bool(files)
    for file in files:
        try:
            loaded.append(load_spec(file, extends_root if extends_root is not None else roots[file]))
            partial_only = False
        except PartialSpec:
            skipped.append((file, "partial: true, a base meant only to be extended"))
        except SpecError as error:
            partial_only = False
            problems.extend(error.problems)
        except Exception as error:
            problems.append(internal_problem(file, error))
    return loaded, problems, partial_only


def judge_loaded_specs(
    loaded: Sequence[LoadedSpec], min_margin: float | None, advise: bool | None, fidelity: Fidelity | str,
    max_creep_probability: float | None, map_chunks: Any, progress: Callable[[int, int], None] | None,
    engine_progress: Callable[[int, int, tuple[str, str]], None] | None,
) -> tuple[list[DesignJudgement], list[SpecProblem], list[SpecProblem]]:
    """The loaded specs judged in one batch and through their creep-probability gates: the
    designs, the faults of the specs the batch could not judge, and the problems of the points
    without a trustworthy verdict or a study that cannot run (:func:`judge_paths`).

    Parameters
    ----------
    loaded
        the LoadedSpec of each spec
    min_margin
        the gate's least margin k*, [-]; None: each spec's ``gate.min_margin``
    advise
        True: advice for every point; False: for the failing ones; None: for none
    fidelity
        what gates (``nonlinear``, ``linear``, ``piston``)
    max_creep_probability
        the creep-probability gate over every spec, [-]; None: each spec's
    map_chunks
        a cluster's map (:mod:`hydrocreep.studies.cluster`), or None (here)
    progress
        ``progress(done, total)``, told of the creep-probability gates' chunks, or None
    engine_progress
        ``engine_progress(done, total, (what, unit))``, told of the engine's search rounds, or None

    Returns
    -------
    designs : list[DesignJudgement]
        list of DesignJudgement
    faults : list[SpecProblem]
        list of SpecProblem, the specs the batch could not judge
    problems : list[SpecProblem]
        list of SpecProblem, the points without a trustworthy verdict or a study that cannot run
    """
    designs = []
    chosen = mode(Fidelity, fidelity, "fidelity")
    loaded, refused = _without_back_pressure_on_pistons(loaded, chosen)
    with _engine_reporting(engine_progress):
        judged, faults = _judge_isolated(loaded, min_margin, advise, chosen, map_chunks)
    faults = refused + faults
    problems: list[SpecProblem] = []
    studies = _StudiesProgress(progress, sum(_has_study(design, max_creep_probability) for design in judged))
    for design in judged:
        found = point_problems(design)  # before the study: its draws would start from these points
        if found:
            problems.extend(found)
            continue
        try:
            told = studies.next() if _has_study(design, max_creep_probability) else None
            designs.append(_probability_gate(design, max_creep_probability, map_chunks, told))
        except SpecError as error:  # located by the study (a tolerance that cannot be drawn from)
            problems.extend(error.problems)
        except HydrocreepError as error:  # a study that cannot run is this file's problem
            problems.append(SpecProblem(design.loaded.path, None, "tolerances", str(error)))
    studies.finished()
    return designs, faults, problems


def _without_back_pressure_on_pistons(loaded: Sequence[LoadedSpec], fidelity: Fidelity,
                                      ) -> tuple[list[LoadedSpec], list[SpecProblem]]:
    """At piston fidelity, the specs with a tank pressure taken out of the batch as problems at the
    line of their first point's ``tank_pressure`` (the discrete pistons do not model it:
    :func:`hydrocreep.model.back_pressure.refuse_with_pistons`); the others kept."""
    if fidelity != Fidelity.PISTON:
        return list(loaded), []
    from hydrocreep.model.back_pressure import NOT_WITH_PISTONS

    kept, refused = [], []
    for item in loaded:
        index = next((k for k, point in enumerate(item.spec.operating_points) if point.tank_pressure), None)
        if index is None:
            kept.append(item)
        else:
            refused.append(item.problem_at(("operating_points", index, "tank_pressure"), f"a tank pressure {NOT_WITH_PISTONS}"))
    return kept, refused


def _checked_arguments(paths: Any, min_margin: Any, extends_root: Any, exclude: Any, advise: Any,
                       max_creep_probability: Any, functions: tuple[Any, ...]) -> list[Any]:
    """:func:`judge_paths`'s arguments checked (:mod:`hydrocreep.model.arguments`); the paths as a list."""
    from hydrocreep.model import arguments

    found = arguments.paths("paths", paths)
    arguments.number("min_margin", min_margin, low=0.0, none=True)  # as --min-margin takes it
    arguments.path("extends_root", extends_root, none=True)
    for index, pattern in enumerate(arguments.paths("exclude", exclude)):
        arguments.text(f"exclude[{index}]", pattern)
    if advise is not None:
        arguments.flag("advise", advise)
    arguments.number("max_creep_probability", max_creep_probability, low=0.0, high=1.0, none=True)
    for name, function in zip(("map_chunks", "before_work", "progress", "engine_progress"), functions):
        arguments.callable_or_none(name, function)
    return found


def _engine_reporting(engine_progress: Callable[[int, int, tuple[str, str]], None] | None) -> Any:
    """The context in which the engine's searches tell ``engine_progress`` of their rounds
    (nothing imported when no one asks: a linear judge does not load the engine)."""
    if engine_progress is None:
        return contextlib.nullcontext()
    from hydrocreep.engines.searches import reporting

    return reporting(engine_progress)


def internal_problem(file: str, error: Exception) -> SpecProblem:
    """A fault of hydrocreep on one file, as that file's problem: ``internal error: ...``.

    Parameters
    ----------
    file
        the file being judged
    error
        the exception raised

    Returns
    -------
    problem : SpecProblem
        ``internal error: ...`` at that file
    """
    return SpecProblem(file, None, "", f"internal error: {type(error).__name__}: {str(error)[:200]}")


def _judge_isolated(loaded: Sequence[LoadedSpec], min_margin: float | None, advise: bool | None, fidelity: Fidelity,
                    map_chunks: Any) -> tuple[list[DesignJudgement], list[SpecProblem]]:
    """:func:`judge_specs` of every spec in one batch; if the batch fails, each spec alone, so
    that one spec's fault (its input, or hydrocreep's on it) is that spec's problem and the
    others are judged all the same (a point's results do not depend on its batch). A limit
    reached still ends the run: nothing is reported after one."""
    def judged(specs: Sequence[LoadedSpec]) -> list[DesignJudgement]:
        return judge_specs(specs, min_margin, advise, fidelity, probability=False, map_chunks=map_chunks)

    try:
        return judged(loaded), []
    except LimitError:
        raise
    except Exception:
        pass  # found again below, spec by spec, where it is located
    designs: list[DesignJudgement] = []
    problems: list[SpecProblem] = []
    for item in loaded:
        try:
            designs.extend(judged([item]))
        except LimitError:
            raise
        except SpecError as error:
            problems.extend(error.problems)
        except HydrocreepError as error:
            problems.append(SpecProblem(item.path, None, "", str(error)))
        except Exception as error:  # a fault of hydrocreep on this spec, not the run's
            problems.append(internal_problem(item.path, error))
    return designs, problems


def _stack(loaded: Sequence[LoadedSpec]) -> tuple[Transformer, Fluid, OperatingConditions, list[int]]:
    """Designs repeated once per operating point, so all points form one set of arrays."""
    counts = [len(item.spec.operating_points) for item in loaded]
    inputs = [item.spec.judge_inputs() for item in loaded]  # a throttle linearised at its operating point
    transformer = joined([parts[0] for parts in inputs], counts)
    fluid = joined([parts[1] for parts in inputs], counts)
    conditions = joined([parts[2] for parts in inputs], counts)
    return transformer, fluid, conditions, counts

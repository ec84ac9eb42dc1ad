"""What a judgement found: each spec file's points assessed and gated (:class:`DesignJudgement`)
and everything a run of ``judge`` found (:class:`JudgeReport`), with its exit code.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.engines.fidelity import STARTING
from hydrocreep.model.assessment import CreepAssessment, Verdict
from hydrocreep.model.modes import DEFAULT_FIDELITY, Fidelity
from hydrocreep.model.startability import Startability
from hydrocreep.specfile.loader import LoadedSpec
from hydrocreep.specfile.problems import SpecProblem

if TYPE_CHECKING:
    from hydrocreep.studies.uncertainty import PointUncertainty

__all__ = ["EXIT_FAILED", "EXIT_INVALID", "EXIT_PASSED", "DesignJudgement", "JudgeReport"]

#: Exit codes of ``hydrocreep judge``.
EXIT_PASSED, EXIT_FAILED, EXIT_INVALID = 0, 1, 2

@dataclass(frozen=True)
class DesignJudgement:
    """One spec file's operating points, assessed and gated."""

    loaded: LoadedSpec
    assessment: CreepAssessment
    min_margin: float
    passed: np.ndarray
    #: per point name (the index of the reports and frames), what to change to pass the gate
    #: (:mod:`hydrocreep.studies.advice`): for the points that fail it, or for all with ``advise``
    advice: dict[str, Sequence[Any]] = field(default_factory=dict)
    #: the fidelity the gate used, and each computed fidelity's verdict per point
    fidelity: Fidelity = DEFAULT_FIDELITY
    verdicts: dict[Fidelity, list[Verdict]] = field(default_factory=dict)
    #: with the piston fidelity, each point's worst breakaway angle [rad] (NaN elsewhere)
    worst_angles: list[float] = field(default_factory=list)
    #: each computed fidelity's margin k* per point (:mod:`hydrocreep.engines.fidelity`; the linear one is
    #: Z/Z0), and what limits the gating fidelity's: ``creep``, ``breakaway`` or ``""``
    margins: dict[Fidelity, np.ndarray] = field(default_factory=dict)
    margin_limited_by: list[str] = field(default_factory=list)
    #: the gate's ``min_breakaway_margin``, and each point's breakaway margin at the gating fidelity
    #: (the factor on T_s - T_c at which the rotor could no longer break away; NaN without a
    #: start-up; docs/derivations.md section 12)
    min_breakaway_margin: float = 1.0
    breakaway_margins: np.ndarray | None = None
    #: each point's startability (:mod:`hydrocreep.model.startability`): the rotor angles at which
    #: the pistons facing port A cannot break the rotor away at zero load pressure (a point with
    #: any fails ``cannot-start``), and at its breakaway pressure P_B0 (NaN where P_B0 <= 0)
    startability: Startability | None = None
    startability_at_breakaway: Startability | None = None
    #: under the spec's first-order supply (``supply.time_constant``), each point's first start-up
    #: from switch-on (:class:`hydrocreep.engines.switch_on.SwitchOn`), or why it is not given
    #: (a str); empty without ``supply:``
    switch_on: list[Any] = field(default_factory=list)
    #: with the piston fidelity, each point's (angle ranges [rad], fraction of a pitch) at which
    #: the rotor cannot break away
    no_breakaway_angles: list[tuple[tuple[tuple[float, float], ...], float]] = field(default_factory=list)
    #: with the piston fidelity, each point's periodic steady state at its load flow
    #: (:class:`hydrocreep.engines.smoothness.SteadyRipple`; None for a throttle load)
    speed_ripples: list[Any] = field(default_factory=list)
    #: with tolerances and a creep-probability gate: the gate, and each point's study
    #: (:class:`hydrocreep.studies.uncertainty.PointUncertainty`); a point passes only when the upper end
    #: of its 95 % interval is at most the gate
    max_creep_probability: float | None = None
    creep_probability: list[PointUncertainty] | None = None
    #: a creep-probability gate was asked for (on the command line) but the spec has no
    #: tolerances to draw from: the gate does not apply to it, and the reports say so
    probability_not_applicable: bool = False
    #: each point's step-down floor at linear fidelity (:class:`hydrocreep.engines.load_changes.StepDownFloor`)
    step_down: Any = None
    #: with ``gate.min_step_down``: each point's step to that fraction of its flow
    #: (:class:`hydrocreep.engines.load_changes.StepDownGate`); a point passes only if the rotor keeps turning
    step_down_gate: Any = None
    #: each point's ``min_ramp_down_time``, down to the gating fidelity's lowest stable flow
    #: (:class:`hydrocreep.engines.ramp_down.RampDownTime`)
    ramp_down: Any = None
    #: with a throttle load, each point's throttle on its creep boundary, where the lowest stable
    #: flow and speed come from (:class:`hydrocreep.model.throttle_boundary.ThrottleBoundary`)
    throttle_boundary: Any = None
    #: each computed model's lowest stable flow [m^3/s] and speed [rad/s] per point: the closed
    #: form's (Eq. 35-36; a throttle's re-linearised boundary) as ``linear``, and above linear
    #: fidelity the exact engine's (:mod:`hydrocreep.engines.creep_boundary`, the averaged pistons
    #: at piston fidelity too) as ``nonlinear``; ``assessment`` holds the best of them
    lowest_stable_flows: dict[Fidelity, np.ndarray] = field(default_factory=dict)
    lowest_stable_speeds: dict[Fidelity, np.ndarray] = field(default_factory=dict)

    def step_down_passed(self, index: int) -> bool:
        """Whether point ``index`` survives the gate's step down (True without one).

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        passed : bool
            bool
        """
        return self.step_down_gate is None or bool(self.step_down_gate.passed[index])

    @functools.cached_property
    def load_flows(self) -> np.ndarray:
        """Each point's load flow [m^3/s] (the spec's :meth:`load_flows`, computed once: the
        reporters ask for it point by point)."""
        return self.loaded.spec.load_flows()

    def probability_passed(self, index: int) -> bool:
        """Whether point ``index`` meets the creep-probability gate (True without one): the upper
        end of the 95 % interval of the units that fail, those that creep and those that cannot
        start (no breakaway, invalid friction, or some rotor angle at which they cannot break away
        at rest: they fail as the nominal point would).

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        passed : bool
            bool
        """
        if self.creep_probability is None or self.max_creep_probability is None:
            return True
        return self.failing_units_interval(index)[1] <= self.max_creep_probability

    def probability_study(self, index: int) -> PointUncertainty:
        """Point ``index``'s creep-probability study (a design judged under that gate only).

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        study : PointUncertainty
            its creep probability [-] with its interval and quantiles (SI)
        """
        if self.creep_probability is None:
            raise ValueError("this design was judged without the creep-probability gate")
        return self.creep_probability[index]

    def failing_units(self, index: int) -> tuple[int, int]:
        """(units that creep, units that do not creep but cannot start: no breakaway, invalid
        friction, or a rotor angle at which the pistons cannot break the rotor away at rest, the
        ``cannot-start`` rule of each unit) among the point's draws.

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        creeping : int
            the units drawn that creep
        not_starting : int
            the units drawn that cannot start
        """
        study = self.probability_study(index)
        return study.creeps, study.not_starting

    def failing_units_interval(self, index: int) -> tuple[float, float]:
        """The Wilson 95 % interval of the fraction of units that fail the gate.

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        low : float
            the interval's lower end, [-]
        high : float
            its upper end, [-]
        """
        return self.probability_study(index).failing_units_interval

    def margin_of(self, index: int) -> float:
        """The point's margin at the fidelity the gate used (Z/Z0 at linear fidelity).

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        margin : float
            k* (Z/Z0 of Eq. 33 at linear fidelity), [-]
        """
        if self.fidelity in self.margins:
            return float(self.margins[self.fidelity][index])
        return float(self.assessment.margin[index])

    def limited_by(self, index: int) -> str:
        """What limits the gating margin: ``creep`` (the start-up stops beyond it) or ``breakaway``
        (the rotor cannot break away with a larger impulse); ``""`` without a start-up.

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        limited_by : str
            ``creep``, ``breakaway`` or ``""``
        """
        if self.margin_limited_by:
            return self.margin_limited_by[index]
        return "creep" if self.assessment.verdict(index) in STARTING else ""

    def breakaway_margin_of(self, index: int) -> float:
        """The point's breakaway margin at the gating fidelity (NaN without a start-up).

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        margin : float
            the breakaway margin, [-]; NaN without a start-up
        """
        return math.nan if self.breakaway_margins is None else float(self.breakaway_margins[index])

    def starts_everywhere(self, index: int) -> bool:
        """Whether the rotor breaks away at every rotor angle at zero load pressure (True where
        not judged): the ``cannot-start`` rule's gate.

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        starts : bool
            bool
        """
        return self.startability is None or not float(self.startability.fraction[index]) > 0.0

    def point_name(self, index: int) -> str:
        """The name of the ``index``-th operating point.

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        name : str
            the point's name
        """
        return str(self.loaded.spec.operating_points[index].name)

    def advice_of(self, index: int) -> list[Any]:
        """What to change at the ``index``-th point (empty where it was not advised).

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        suggestions : list[Any]
            list of Suggestion (SI), smallest relative change first
        """
        return list(self.advice.get(self.point_name(index), []))

    def revise_advice(self, revised: Mapping[tuple[int, int], float | None], **changes: Any) -> None:
        """Each suggestion named in ``revised`` by its (point index, position) moved to its value
        (:meth:`~hydrocreep.studies.suggestions.Suggestion.moved_to`, with ``changes``), or dropped
        where the value is None; the others as they are.

        Parameters
        ----------
        revised
            (point index, position among its suggestions) -> the new value (SI), or None
        changes
            other fields to set on a moved suggestion (``confirmed=True``)
        """
        for index, suggestions in self.advised():
            kept = []
            for position, suggestion in enumerate(suggestions):
                if (index, position) not in revised:
                    kept.append(suggestion)
                elif (value := revised[index, position]) is not None:
                    kept.append(suggestion.moved_to(value, **changes))
            self.advice[self.point_name(index)] = kept

    def advised(self) -> list[tuple[int, Sequence[Any]]]:
        """Each advised point's index and suggestions, in the spec's order of the points.

        Returns
        -------
        advised : list[tuple[int, Sequence[Any]]]
            list of (point index, its suggestions)
        """
        return [(index, self.advice[point.name]) for index, point in enumerate(self.loaded.spec.operating_points)
                if point.name in self.advice]

    def verdict_of(self, index: int) -> Verdict:
        """The point's verdict at the fidelity the gate used.

        Parameters
        ----------
        index
            the point's index

        Returns
        -------
        verdict : Verdict
            Verdict
        """
        if self.fidelity in self.verdicts:
            return self.verdicts[self.fidelity][index]
        return self.assessment.verdict(index)

    @property
    def all_passed(self) -> bool:
        """Whether every point passed the gate."""
        return bool(np.all(self.passed))


@dataclass
class JudgeReport:
    """Everything ``judge`` found: judged designs and the problems of unreadable files."""

    designs: list[DesignJudgement] = field(default_factory=list)
    problems: list[SpecProblem] = field(default_factory=list)
    skipped: list[tuple[str, str]] = field(default_factory=list)  # (path, why) of files left out
    files: list[str] = field(default_factory=list)  # the spec files found, as named
    partial_only: bool = False  # every file named was a partial base: nothing to judge, nothing wrong
    #: what the gate accepts of the failures (waivers, a baseline, --exit-zero):
    #: a :class:`hydrocreep.gate.adoption.Adoption`, or None
    adoption: Any = None
    #: a report judged in chunks keeps no designs: the totals of those it judged
    #: (:class:`hydrocreep.gate.tally.RunTally`); None: the totals are of :attr:`designs`
    tally: Any = None

    def files_read(self) -> set[str]:
        """Every file the run read: the specs found and the bases they extend.

        Returns
        -------
        paths : set[str]
            set of the files' paths
        """
        found = set(self.files) | {problem.file for problem in self.problems}
        for design in self.designs:
            found |= design.loaded.files
        return found

    @property
    def design_count(self) -> int:
        """The number of designs judged (of every chunk, for a run judged in chunks)."""
        return len(self.designs) if self.tally is None else int(self.tally.designs)

    @property
    def point_count(self) -> int:
        """The number of operating points judged (of every chunk, for a run judged in chunks)."""
        return sum(len(d.passed) for d in self.designs) if self.tally is None else int(self.tally.points)

    @property
    def failed_count(self) -> int:
        """The number of points that failed the gate (of every chunk, for a run judged in chunks)."""
        if self.tally is not None:
            return int(self.tally.failed)
        return sum(int(np.count_nonzero(~d.passed)) for d in self.designs)

    @property
    def blocking_count(self) -> int:
        """The failures that fail the run: the failing points, less those the adoption accepts
        (waived, or known from a baseline), plus its strict unused waivers."""
        return self.failed_count if self.adoption is None else self.adoption.blocking_count(self)

    @property
    def passed(self) -> bool:
        """True when every point passed (or its failure is accepted) and every file was valid."""
        return not self.problems and self.blocking_count == 0 and bool(self.design_count or self.partial_only)

    @property
    def exit_code(self) -> int:
        """0 all passed; 1 a point failed the gate; 2 some input could not be read (the worst
        wins); ``--exit-zero`` turns 1 into 0."""
        if self.problems or not (self.design_count or self.partial_only):
            return EXIT_INVALID
        if self.adoption is not None and self.adoption.exit_zero:
            return EXIT_PASSED
        return EXIT_FAILED if self.blocking_count else EXIT_PASSED

    def cavitating_points(self) -> list[tuple[DesignJudgement, int, float]]:
        """Points gated at linear fidelity whose closed-form start-up drives the load pressure below
        zero (cavitation), where the linear model of Eq. 10 is outside its range: (design, point
        index, lowest load pressure [Pa]). Above linear fidelity the gate's engine holds P_B at 0
        by the load's cavitation model, so its verdict is inside its range there.

        Returns
        -------
        points : list[tuple[DesignJudgement, int, float]]
            list of (DesignJudgement, point index, lowest load pressure [Pa])
        """
        found = []
        for design in self.designs:
            if design.fidelity != Fidelity.LINEAR:
                continue
            lowest = design.assessment.startup_min_load_pressure
            for index in np.nonzero(lowest < 0.0)[0]:
                found.append((design, int(index), float(lowest[index])))
        return found

    def verdict_counts(self) -> dict[Verdict, int]:
        """The number of points of each verdict (of every chunk, for a run judged in chunks).

        Returns
        -------
        counts : dict[Verdict, int]
            Verdict -> its number of points, every verdict present
        """
        if self.tally is not None:
            return dict(self.tally.verdicts)
        counts = dict.fromkeys(Verdict, 0)
        for design in self.designs:
            for index in range(len(design.passed)):
                counts[Verdict(design.verdict_of(index))] += 1
        return counts

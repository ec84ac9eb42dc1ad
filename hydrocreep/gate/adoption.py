"""What the gate accepts of a report's failures: waivers, a baseline, ``--exit-zero``.

A judged report (:class:`~hydrocreep.gate.results.JudgeReport`) says which points fail the gate;
an :class:`Adoption` attached to it says which of those failures still fail the *run*: a
failure is accepted when a waiver of its spec applies to each rule the point breaks
(:mod:`hydrocreep.gate.waivers`) or when the
baseline knew it and it got no worse (:mod:`hydrocreep.gate.baseline`). An unused waiver fails the
run with ``strict_waivers``. ``exit_zero`` reports everything and never fails (an input that
cannot be read still exits with 2).
"""

from __future__ import annotations

import datetime
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from hydrocreep.gate.baseline import (
    DEFAULT_RATCHET,
    Baseline,
    BaselineComparison,
    PointChange,
    compare_with_baseline,
    project_path,
    read_baseline,
)
from hydrocreep.gate.project_config import ProjectConfig, project_config, project_root
from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.gate.rules import failure_rule_ids
from hydrocreep.gate.severity import Severities, resolve_severities
from hydrocreep.gate.waivers import UnusedWaiver, Waiver, match_waivers
from hydrocreep.model.modes import DEFAULT_FIDELITY, Fidelity, mode

__all__ = ["Adoption", "JudgeOptions", "adopt", "judge_options", "with_dependents"]


@dataclass
class Adoption:
    """How the gate treats a report's failures (see the module's docstring)."""

    #: the waivers that apply, and those expired, by (spec path, point index, rule)
    waived: dict[tuple[str, int, str], Waiver] = field(default_factory=dict)
    expired: dict[tuple[str, int, str], Waiver] = field(default_factory=dict)
    unused: list[UnusedWaiver] = field(default_factory=list)
    strict_waivers: bool = False
    baseline: BaselineComparison | None = None
    exit_zero: bool = False
    #: the project config the run used (:mod:`hydrocreep.gate.project_config`), or None
    config: Any = None
    #: the config's ``min-margin`` when it set every spec's gate (not overridden by the command line)
    config_min_margin: float | None = None
    #: the project root the points' ``project_file`` is relative to (None: not known)
    root: str | None = None
    #: each rule's severity in the run (:mod:`hydrocreep.gate.severity`)
    severities: Severities = field(default_factory=Severities)

    def project_file(self, design: DesignJudgement) -> str | None:
        """The spec's path relative to the project root, as a baseline matches it.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec

        Returns
        -------
        path : str | None
            the spec's path from the project root, with forward slashes, or None
        """
        return None if self.root is None else project_path(design.loaded.path, self.root)

    def lowered_gate(self, design: DesignJudgement) -> tuple[float, float] | None:
        """(the spec's own ``gate.min_margin``, the config's) when the config lowers a gate the
        spec writes (itself or in a base it extends), else None.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec

        Returns
        -------
        gates : tuple[float, float] | None
            (the spec's ``min_margin``, the config's), [-], or None
        """
        gate = design.loaded.spec.gate
        if self.config_min_margin is None or "min_margin" not in gate.model_fields_set:
            return None
        own = float(gate.min_margin)
        return (own, self.config_min_margin) if self.config_min_margin < own else None

    def waiver_of(self, design: DesignJudgement, index: int, rule: str) -> Waiver | None:
        """The waiver that accepts the point's ``rule``, or None.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index
        rule
            the rule id

        Returns
        -------
        waiver : Waiver | None
            Waiver, or None
        """
        return self.waived.get((design.loaded.path, index, rule))

    def waivers_at(self, design: DesignJudgement, index: int) -> list[Waiver]:
        """The waivers that accept rules the point breaks, in rule order.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        waivers : list[Waiver]
            list of Waiver, in rule order
        """
        found = (self.waived.get((design.loaded.path, index, rule)) for rule in failure_rule_ids(design, index))
        return [waiver for waiver in found if waiver is not None]

    def expired_at(self, design: DesignJudgement, index: int, rule: str | None = None) -> list[Waiver]:
        """The expired waivers of the rules the point breaks (of ``rule`` only, if given), in rule order.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index
        rule
            the one rule id to look at, or None (every rule the point breaks)

        Returns
        -------
        waivers : list[Waiver]
            list of the expired Waiver, in rule order
        """
        rules = failure_rule_ids(design, index) if rule is None else (rule,)
        found = (self.expired.get((design.loaded.path, index, name)) for name in rules)
        return [waiver for waiver in found if waiver is not None]

    def unwaived_rules(self, design: DesignJudgement, index: int) -> tuple[str, ...]:
        """The rules the point breaks that no waiver accepts.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        rules : tuple[str, ...]
            tuple of rule ids, in rule order
        """
        return tuple(rule for rule in failure_rule_ids(design, index)
                     if (design.loaded.path, index, rule) not in self.waived)

    def blocking_rules(self, design: DesignJudgement, index: int) -> tuple[str, ...]:
        """The rules the point breaks that no waiver accepts and whose severity is ``error``.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        rules : tuple[str, ...]
            tuple of rule ids, in rule order
        """
        return tuple(rule for rule in self.unwaived_rules(design, index) if self.severities.blocks(rule))

    def below_error(self, design: DesignJudgement, index: int) -> bool:
        """Whether the point fails the gate, is not waived, and every rule of it no waiver accepts
        has a severity below ``error`` (a warning, an info, ignored): it does not fail the run.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        below : bool
            bool
        """
        return not design.passed[index] and not self.waived_point(design, index) and not self.blocking_rules(design, index)

    def waived_point(self, design: DesignJudgement, index: int) -> bool:
        """Whether the point fails the gate and a waiver accepts every rule it breaks.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        waived : bool
            bool
        """
        return not design.passed[index] and not self.unwaived_rules(design, index)

    def change_at(self, design: DesignJudgement, index: int) -> PointChange | None:
        """The point against the baseline, or None without one.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        change : PointChange | None
            PointChange, or None
        """
        return None if self.baseline is None else self.baseline.changes.get((design.loaded.path, index))

    def unknown_rules(self, design: DesignJudgement, index: int) -> tuple[str, ...]:
        """The rules of :meth:`blocking_rules` the baseline does not know the point to break
        (:attr:`~hydrocreep.gate.baseline.PointChange.new_rules`); none without a baseline.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        rules : tuple[str, ...]
            tuple of rule ids
        """
        change = self.change_at(design, index)
        new = () if change is None else change.new_rules
        return tuple(rule for rule in self.blocking_rules(design, index) if rule in new)

    def known_at(self, design: DesignJudgement, index: int) -> bool:
        """Whether the point's failure is one the baseline knew, by every rule that fails the run,
        and that got no worse.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        known : bool
            bool
        """
        change = self.change_at(design, index)
        return (change is not None and not design.passed[index] and not change.blocks
                and not self.unknown_rules(design, index))

    def blocks(self, design: DesignJudgement, index: int) -> bool:
        """Whether the point fails the run: it fails the gate, a rule it breaks of severity
        ``error`` has no waiver that applies, and the baseline (if any) does not know it.

        Parameters
        ----------
        design
            DesignJudgement, a judged spec
        index
            the point's index

        Returns
        -------
        blocks : bool
            bool
        """
        if design.passed[index] or self.waived_point(design, index) or not self.blocking_rules(design, index):
            return False
        return not self.known_at(design, index)

    def blocking_points(self, report: JudgeReport) -> int:
        """The points that fail the run (:meth:`blocks`).

        Parameters
        ----------
        report
            JudgeReport, the run

        Returns
        -------
        count : int
            the number of points that fail the run
        """
        if report.tally is not None:
            return int(report.tally.blocking_points)
        return sum(self.blocks(design, index) for design in report.designs for index in range(len(design.passed)))

    def blocking_count(self, report: JudgeReport) -> int:
        """Failures that fail the run: points, unused waivers with ``strict_waivers`` (the
        ``unused-waiver`` rule an error), and the notes the severities make errors.

        Parameters
        ----------
        report
            JudgeReport, the run

        Returns
        -------
        count : int
            the number of failures that fail the run
        """
        from hydrocreep.gate.notes import note_sites

        points = self.blocking_points(report)
        notes = sum(self.severities.blocks(site.rule) for site in note_sites(report))
        if report.tally is not None:  # judged in chunks: the designs' notes were counted chunk by chunk
            notes += report.tally.blocking_notes
        return points + (len(self.unused) if self.severities.blocks("unused-waiver") else 0) + notes

    def accepted_counts(self, report: JudgeReport) -> tuple[int, int]:
        """(waived: every rule waived, known from the baseline) failing points; a point whose
        rules are all below ``error`` is neither (:meth:`below_error_count`).

        Parameters
        ----------
        report
            JudgeReport, the run

        Returns
        -------
        waived : int
            the failing points whose every rule is waived
        known : int
            the failing points the baseline knows
        """
        if report.tally is not None:
            return len(report.tally.waived), int(report.tally.known)
        waived = known = 0
        for design in report.designs:
            for index in range(len(design.passed)):
                if design.passed[index]:
                    continue
                if self.waived_point(design, index):
                    waived += 1
                elif self.known_at(design, index) and not self.below_error(design, index):
                    known += 1
        return waived, known

    def below_error_count(self, report: JudgeReport) -> int:
        """The failing points that do not fail the run by their rules' severities alone.

        Parameters
        ----------
        report
            JudgeReport, the run

        Returns
        -------
        count : int
            the number of such points
        """
        if report.tally is not None:
            return int(report.tally.below_error)
        return sum(self.below_error(design, index) for design in report.designs for index in range(len(design.passed)))


def adopt(report: JudgeReport, *, today: datetime.date | None = None, strict_waivers: bool = False,
          baseline: Baseline | None = None, root: str | None = None, ratchet: float = DEFAULT_RATCHET,
          exit_zero: bool = False, config: Any = None, config_min_margin: float | None = None,
          severities: Severities | None = None) -> JudgeReport:
    """Attach to ``report`` what its gate accepts (its waivers matched on ``today``, the
    comparison with the ``baseline``, its paths from the project ``root``, the rules'
    ``severities``: by default, each rule's, ``unused-waiver`` an error with ``strict_waivers``)
    and return it; ``config_min_margin``: the gate the project ``config`` set for every spec, if it did.

    Parameters
    ----------
    report
        JudgeReport, the run
    today
        the day the waivers are matched on; None: today
    strict_waivers
        whether an unused waiver is an error
    baseline
        Baseline, the baseline read, or None
    root
        the project root the paths are taken from; None: the working folder
    ratchet
        how far a known failure's margin may fall before it blocks, relative, [-]
    exit_zero
        whether the run exits 0 whatever fails (``--exit-zero``)
    config
        ProjectConfig, the project config read, or None
    config_min_margin
        the config's min-margin when it is the gate, [-], or None
    severities
        Severities, each rule's; None: the defaults

    Returns
    -------
    report : JudgeReport
        ``report`` itself, with its Adoption
    """
    match = match_waivers(report, today or datetime.date.today())
    comparison = compare_with_baseline(report, baseline, root, ratchet) if baseline is not None else None
    chosen = severities if severities is not None else resolve_severities(strict_waivers=strict_waivers)
    report.adoption = Adoption(match.applied, match.expired, match.unused, chosen.blocks("unused-waiver"), comparison,
                               exit_zero, config, config_min_margin, root, chosen)
    return report


@dataclass(frozen=True)
class JudgeOptions:
    """The options of a judge run: the command line's, else the project config's, else the
    defaults; with the config and the baseline they name, read."""

    min_margin: float | None
    max_creep_probability: float | None
    fidelity: Fidelity
    exclude: tuple[str, ...]
    extends_root: str | None
    baseline: str | None
    baseline_points: Baseline | None
    config: ProjectConfig | None
    #: the folder the baseline's paths are relative to (:func:`project_root`)
    root: str
    #: the config's min-margin, when it is the gate (the command line gave none)
    config_min_margin: float | None = None
    #: each rule's severity: the defaults, the config's ``severity`` table, the command line's
    severities: Severities = field(default_factory=Severities)
    #: the unit system of the reports (``--units``, else the config's ``units``); None: each
    #: format's own (:mod:`hydrocreep.report.unit_systems`)
    units: str | None = None

    def files_read(self) -> set[str]:
        """The config and baseline files read (no output may be written over them).

        Returns
        -------
        paths : set[str]
            set of the files' paths, as named
        """
        return {path for path in (self.config.path if self.config else None, self.baseline) if path}


def judge_options(paths: Sequence[str], config_file: str | None, no_config: bool, *, min_margin: float | None,
                  max_creep_probability: float | None, fidelity: Fidelity | str | None, exclude: Sequence[str] | None,
                  extends_root: Any, baseline: str | None, select: Sequence[str] | None = None,
                  warn: Sequence[str] | None = None, ignore: Sequence[str] | None = None,
                  strict_waivers: bool = False, units: str | None = None) -> JudgeOptions:
    """Resolve a judge run's options (see :class:`JudgeOptions`); the baseline is read here,
    before any point is judged, so that a wrong file fails at once.

    Parameters
    ----------
    paths
        the paths judged, as named
    config_file
        the config named (``--config``), or None
    no_config
        whether no config is read (``--no-config``)
    min_margin
        ``--min-margin``, [-], or None
    max_creep_probability
        ``--max-creep-probability``, [-], or None
    fidelity
        ``--fidelity``, or None
    exclude
        ``--exclude`` globs, or None
    extends_root
        ``--extends-root``, or None
    baseline
        ``--baseline``'s file, or None
    select, warn, ignore
        the rule ids of ``--select``, ``--warn``, ``--ignore``, or None
    strict_waivers
        ``--strict-waivers``
    units
        ``--units``, or None

    Returns
    -------
    options : JudgeOptions
        with the config and the baseline read
    """
    from hydrocreep.errors import InputError

    if config_file is not None and no_config:
        raise InputError("--config and --no-config exclude each other")
    config = project_config(paths, config_file, no_config)

    def pick(given: Any, name: str, default: Any = None) -> Any:
        if given is not None:
            return given
        value = getattr(config, name) if config is not None and name in config.given else None
        return default if value is None else value

    chosen_baseline = pick(baseline, "baseline")
    extends = pick(extends_root, "extends_root")
    chosen_fidelity = mode(Fidelity, pick(fidelity, "fidelity", DEFAULT_FIDELITY), "fidelity")
    top = project_root(paths, config)
    return JudgeOptions(
        min_margin=pick(min_margin, "min_margin"),
        max_creep_probability=pick(max_creep_probability, "max_creep_probability"),
        fidelity=chosen_fidelity,
        exclude=tuple(exclude) if exclude else (config.exclude if config is not None else ()),
        extends_root=None if extends is None else str(extends),
        baseline=chosen_baseline,
        baseline_points=_baseline(chosen_baseline, top, chosen_fidelity) if chosen_baseline is not None else None,
        config=config,
        root=top,
        config_min_margin=config.min_margin if min_margin is None and config is not None else None,
        severities=resolve_severities(config.severity if config is not None else None,
                                      config.describe() if config is not None else "", select=select, warn=warn,
                                      ignore=ignore, strict_waivers=strict_waivers),
        units=pick(units, "units"),
    )


def _baseline(path: str, root: str, fidelity: Fidelity) -> Baseline:
    """The baseline read, refused when its margins are of another fidelity than the run's."""
    from hydrocreep.errors import InputError

    found = read_baseline(path, root)
    if found.fidelity is not None and found.fidelity != fidelity:
        raise InputError(f"--baseline {path}: its margins are of the {found.fidelity} fidelity and this run judges at "
                         f"{fidelity}; margins of two fidelities do not compare (the linear one is Z/Z0, the others the "
                         f"engine's k*): judge with --fidelity {found.fidelity}, or write the baseline again at "
                         f"{fidelity}")
    return found


def with_dependents(paths: Sequence[str], options: JudgeOptions) -> list[str]:
    """``paths`` and the specs under the extends root that extend one of them
    (:mod:`hydrocreep.gate.dependents`); an :class:`InputError` without an extends root.

    Parameters
    ----------
    paths
        the spec files named
    options
        JudgeOptions, the run's, with its extends root

    Returns
    -------
    paths : list[str]
        list of ``paths`` and their dependents
    """
    from hydrocreep.errors import InputError
    from hydrocreep.gate.dependents import dependents

    if options.extends_root is None:
        raise InputError("--dependents searches the specs under --extends-root; name the folder (the pre-commit hook "
                         "passes --extends-root .)")
    found = dependents(paths, options.extends_root, options.exclude)
    return [*paths, *(path for path in found if path not in paths)]

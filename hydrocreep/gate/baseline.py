"""A baseline: an earlier ``judge --format json`` report, to gate only what a change made worse.

A point is recognised across runs by its file's path relative to the project root (the
config file's folder, else the git top, else the judged paths' common folder:
:func:`hydrocreep.gate.project_config.project_root`), its design's name and its own name;
the report writes that path as each point's ``project_file``, so that a run from another
working folder, or with the paths typed otherwise, matches it. Each point of the run is compared
with the baseline's point of the same key:

- ``new``: the baseline has no such point;
- ``unchanged``: it passed or failed there as now, its margin within the ratchet;
- ``updated``: it passes where it failed, fails where it passed, breaks other rules, or its
  margin moved by more than the ratchet;
- ``absent``: a point of the baseline, in a file this run judged, that the run does not have
  (listed, not gated). A point of a file the run judged nothing of (not named, left out,
  deleted, or unreadable now) is *not judged*: neither absent nor fixed.

The words are SARIF's ``baselineState``. ``margin_change`` is relative, (new - old) / |old|, on
the margin of the fidelity that gates (the baseline records its fidelity; a run at another one
is refused: the linear margin Z/Z0 and the engine's k* do not compare). A failing point is
known by the rules it broke there that no waiver accepted (its ``rules`` less the rules of its
``waivers``): only new failures, points that passed in the baseline and fail now, known failures
whose margin fell by more than ``ratchet`` (relative) or whose number of a rule it breaks beside
(:data:`RULE_MEASURES`: the breakaway margin, the failing units' share) got worse by more than
``ratchet``, and rules a known failure breaks that the baseline does not know so (a gate added since, or a rule only a waiver held, the waiver gone)
fail the gate; a known failure that did not get worse is accepted, and a fixed one is listed.

A baseline is read only from a regular file of at most :data:`MAX_BASELINE_BYTES`, and only
when it is what it claims: a ``judge`` report of a known ``schema_version``, each margin finite
and at least 0 (or ``null``: a point that never breaks away, or an infinite margin), each point's
``rules`` a list of rule ids and its ``waivers`` (if any) a list of waivers of rule ids.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from typing import Any

from hydrocreep.errors import InputError
from hydrocreep.gate.results import JudgeReport
from hydrocreep.gate.rules import RULE_IDS, failure_rule_ids
from hydrocreep.model.assessment import VERDICTS, Verdict
from hydrocreep.model.modes import FIDELITIES, Fidelity
from hydrocreep.specfile.problems import SpecError
from hydrocreep.specfile.yaml_source import TextKind, read_text

__all__ = [
    "BASELINE_SCHEMA_VERSIONS",
    "DEFAULT_RATCHET",
    "Baseline",
    "BaselineComparison",
    "BaselinePoint",
    "PointChange",
    "compare_with_baseline",
    "project_path",
    "read_baseline",
]

#: Relative fall of a known failure's margin that counts as worse (1e-3: well above the
#: round-off of a margin, ~1e-15, and below any change of a design worth reviewing).
DEFAULT_RATCHET = 1e-3

#: Largest baseline read [bytes]: a report of 100,000 points is about 150 MB; a file beyond this
#: is not a report.
MAX_BASELINE_BYTES = 512 * 1024 * 1024
BASELINE_TEXT = TextKind("baseline", "a judge --format json report", MAX_BASELINE_BYTES)

#: The ``schema_version`` of the reports a baseline may be (the envelope's,
#: :data:`hydrocreep.report.envelope.SCHEMA_VERSION`, and those read the same way).
BASELINE_SCHEMA_VERSIONS = (1,)

#: How a point is recognised: (its file relative to the project root, its design, its name).
PointKey = tuple[str, str, str]

#: The number each rule that is not the creep margin's gates, which the ratchet compares for a
#: point that breaks the rule: rule -> (the JSON key that holds it, +1 where more is better,
#: -1 where less is, how messages name it). ``failing_units_interval``: its upper end.
RULE_MEASURES: dict[str, tuple[str, float, str]] = {
    "low-breakaway-margin": ("breakaway_margin", 1.0, "breakaway margin"),
    "creep-probability": ("failing_units_interval", -1.0, "failing units (95 % upper end)"),
}


@dataclass(frozen=True)
class BaselinePoint:
    """A point as the baseline report gives it; ``waived``: its failure was accepted by a
    waiver then (not by an earlier baseline); ``rules``: the rules it broke, ``waived_rules``
    those of them a waiver accepted."""

    file: str
    design: str
    point: str
    passed: bool
    verdict: Verdict
    margin: float | None
    project_file: str = ""
    waived: bool = False
    rules: tuple[str, ...] = ()
    waived_rules: tuple[str, ...] = ()
    #: the numbers of :data:`RULE_MEASURES` the report gives, by JSON key
    measures: dict[str, float] = field(default_factory=dict)

    @property
    def known_rules(self) -> tuple[str, ...]:
        """The rules the baseline knew the point to break with no waiver accepting them."""
        return () if self.waived else tuple(rule for rule in self.rules if rule not in self.waived_rules)


@dataclass(frozen=True)
class Baseline:
    """A baseline report read: its path as named, the fidelity its margins are of (None: it
    has no points) and its points by key."""

    path: str
    fidelity: Fidelity | None
    points: dict[PointKey, BaselinePoint]


@dataclass(frozen=True)
class PointChange:
    """A point of the run against the baseline; ``blocks``: a failure whose margin or pass the
    baseline does not excuse; ``new_rules``: the rules the point breaks that the baseline does
    not know it to break (:attr:`BaselinePoint.known_rules`), which it excuses neither."""

    state: str
    margin_change: float | None
    old: BaselinePoint | None
    blocks: bool
    new_rules: tuple[str, ...] = ()
    #: (how messages name it, its relative change, signed so that below 0 is worse) of each
    #: number of :data:`RULE_MEASURES` that got worse by more than the ratchet
    worse_measures: tuple[tuple[str, float], ...] = ()


@dataclass
class BaselineComparison:
    """The run against a baseline file: each point's change, the baseline's points the run
    lacks in the files it judged (``absent``), those of files it did not judge
    (``not_judged``), and the known failures that are fixed."""

    path: str
    ratchet: float
    changes: dict[tuple[str, int], PointChange] = field(default_factory=dict)
    absent: list[BaselinePoint] = field(default_factory=list)
    fixed: list[BaselinePoint] = field(default_factory=list)
    not_judged: list[BaselinePoint] = field(default_factory=list)
    fidelity: Fidelity | None = None


def project_path(file: str, root: str) -> str:
    """A spec's path relative to the project ``root``, with forward slashes (``-``, standard
    input, as it is).

    Parameters
    ----------
    file
        the spec's path, as named
    root
        the project root

    Returns
    -------
    path : str
        the path from ``root``, with forward slashes
    """
    if file == "-":
        return file
    try:
        relative = os.path.relpath(os.path.abspath(file), root)
    except ValueError:  # another drive on Windows
        relative = os.path.abspath(file)
    return relative.replace(os.sep, "/")


def _document(path: str) -> dict[str, Any]:
    """The baseline's JSON document, checked to be a judge report of a known schema_version."""
    try:  # a regular file only (a FIFO would block, /dev/zero never end), at most MAX_BASELINE_BYTES
        document = json.loads(read_text(path, BASELINE_TEXT))
    except SpecError as error:
        raise InputError(f"--baseline {path}: {error.problems[0].message}") from None
    except json.JSONDecodeError as error:
        raise InputError(f"--baseline {path}:{error.lineno}: not JSON ({error.msg}); expected a judge --format json "
                         "report") from None
    if not isinstance(document, dict) or document.get("tool") != "hydrocreep" or not isinstance(
            document.get("points"), list):
        raise InputError(f"--baseline {path}: not a judge --format json report of hydrocreep (no \"tool\": "
                         "\"hydrocreep\" and \"points\" list)")
    if document.get("command") != "judge":
        raise InputError(f"--baseline {path}: a report of hydrocreep {document.get('command')!r}, not of judge; "
                         "write the baseline with 'hydrocreep judge PATH --format json --output FILE'")
    version = document.get("schema_version")
    if isinstance(version, bool) or version not in BASELINE_SCHEMA_VERSIONS:
        raise InputError(f"--baseline {path}: schema_version {version!r}, which this version of hydrocreep does not "
                         f"read (it reads {', '.join(map(str, BASELINE_SCHEMA_VERSIONS))}); write the baseline again "
                         "with this version")
    return document


def read_baseline(path: str, root: str | None = None) -> Baseline:
    """The points of a ``judge --format json`` report, keyed from the project ``root`` (default:
    the working folder); an :class:`InputError` naming the file (and the line, or the point)
    when it is not one.

    Parameters
    ----------
    path
        the baseline report's file
    root
        the project root; None: the working folder

    Returns
    -------
    baseline : Baseline
        its points by key
    """
    root = os.path.abspath(os.curdir) if root is None else root
    document = _document(path)
    points: dict[PointKey, BaselinePoint] = {}
    fidelities: set[str] = set()
    for position, entry in enumerate(document["points"]):
        wrong = _wrong_field(entry)
        if wrong is not None:
            raise InputError(f"--baseline {path}: points[{position}] lacks a valid {wrong}; expected a judge "
                             "--format json report")
        fidelities.add(entry["fidelity"])
        # a report written before project_file: its file as typed, from the working folder
        where = entry.get("project_file") or project_path(entry["file"], root)
        margin = entry["margin"]
        found = BaselinePoint(entry["file"], entry["design"], entry["point"], entry["passed"], Verdict(entry["verdict"]),
                              None if margin is None else float(margin), where, isinstance(entry.get("waived"), dict),
                              tuple(entry["rules"]), tuple(waiver["rule"] for waiver in entry.get("waivers", ())),
                              _measures_read(entry))
        points[(where, found.design, found.point)] = found
    if len(fidelities) > 1:
        raise InputError(f"--baseline {path}: its points are of different fidelities ({', '.join(sorted(fidelities))}); "
                         "a judge report has one")
    return Baseline(path, Fidelity(fidelities.pop()) if fidelities else None, points)


def _wrong_field(entry: object) -> str | None:
    """What is missing or wrong in a baseline point (``'margin' (finite, at least 0, or null)``),
    or None."""
    if not isinstance(entry, dict):
        return "point"
    for name in ("file", "design", "point", "verdict", "fidelity"):
        if not isinstance(entry.get(name), str):
            return repr(name)
    if entry["verdict"] not in VERDICTS:
        return "'verdict'"
    if entry["fidelity"] not in FIDELITIES:
        return "'fidelity'"
    if not isinstance(entry.get("passed"), bool):
        return "'passed'"
    if not isinstance(entry.get("project_file", ""), str):
        return "'project_file'"
    if not _rule_list(entry.get("rules")):
        return "'rules' (a list of rule ids)"
    waivers = entry.get("waivers", [])
    if not isinstance(waivers, list) or not _rule_list([w.get("rule") if isinstance(w, dict) else None for w in waivers]):
        return "'waivers' (a list of waivers, each of a rule id)"
    if not _finite_or_null(entry.get("margin", "missing")):
        return "'margin' (a number, finite and at least 0, or null)"
    if not _finite_or_null(entry.get("breakaway_margin")):
        return "'breakaway_margin' (a number, finite and at least 0, or null)"
    units = entry.get("failing_units_interval")
    if units is not None and not (isinstance(units, list) and len(units) == 2
                                  and all(_finite_or_null(bound) and bound is not None and bound <= 1 for bound in units)):
        return "'failing_units_interval' (two numbers from 0 to 1)"
    return None


def _finite_or_null(value: object) -> bool:
    """Whether ``value`` is null or a number, finite and at least 0."""
    return value is None or (not isinstance(value, bool) and isinstance(value, (int, float))
                             and math.isfinite(value) and value >= 0)


def _measures_read(entry: dict[str, Any]) -> dict[str, float]:
    """The numbers of :data:`RULE_MEASURES` a baseline point gives (checked by :func:`_wrong_field`)."""
    found = {}
    breakaway, units = entry.get("breakaway_margin"), entry.get("failing_units_interval")
    if breakaway is not None:
        found["breakaway_margin"] = float(breakaway)
    if units is not None:
        found["failing_units_interval"] = float(units[1])
    return found


def _measures_now(design: Any, index: int, rules: tuple[str, ...]) -> dict[str, float]:
    """The numbers of :data:`RULE_MEASURES` of the rules the point breaks, by JSON key."""
    found = {}
    if "low-breakaway-margin" in rules:
        found["breakaway_margin"] = design.breakaway_margin_of(index)
    if "creep-probability" in rules:
        found["failing_units_interval"] = design.failing_units_interval(index)[1]
    return found


def _worse_measures(old: BaselinePoint, now: dict[str, float], ratchet: float) -> tuple[tuple[str, float], ...]:
    """Each number of ``now`` that got worse than ``old``'s by more than ``ratchet`` (relative)."""
    worse = []
    for key, sign, name in RULE_MEASURES.values():
        before, after = old.measures.get(key), now.get(key)
        change = None if before is None or after is None else _relative_change(before, after)
        if change is not None and sign * change < -ratchet:
            worse.append((name, change))
    return tuple(worse)


def _rule_list(value: object) -> bool:
    """Whether ``value`` is a list of a point's rule ids."""
    return isinstance(value, list) and all(isinstance(rule, str) and rule in RULE_IDS for rule in value)


def compare_with_baseline(report: JudgeReport, baseline: Baseline, root: str | None = None,
                          ratchet: float = DEFAULT_RATCHET) -> BaselineComparison:
    """Each point of ``report`` against the ``baseline``'s point of the same key, the paths taken
    from the project ``root`` (default: the working folder).

    Parameters
    ----------
    report
        JudgeReport, the run
    baseline
        Baseline, the baseline read
    root
        the project root; None: the working folder
    ratchet
        how far a known failure's margin may fall before it blocks, relative, [-]

    Returns
    -------
    comparison : BaselineComparison
        each point's change and the baseline's points the run lacks
    """
    root = os.path.abspath(os.curdir) if root is None else root
    comparison = BaselineComparison(baseline.path, ratchet, fidelity=baseline.fidelity)
    seen: set[PointKey] = set()
    judged: set[str] = set()
    compare_points(report, baseline, root, comparison, seen, judged)
    add_missing(baseline, comparison, seen, judged)
    return comparison


def compare_points(report: JudgeReport, baseline: Baseline, root: str, comparison: BaselineComparison,
                   seen: set[PointKey], judged: set[str]) -> None:
    """Each point of ``report`` against the ``baseline``'s, into ``comparison`` (its change, and
    a failure it fixed); the keys of the points compared added to ``seen``, the project paths of
    the files to ``judged`` (a folder judged in chunks compares chunk by chunk).

    Parameters
    ----------
    report
        JudgeReport, the run (or a chunk of it)
    baseline
        Baseline, the baseline read
    root
        the project root
    comparison
        BaselineComparison, filled in
    seen
        the keys of the points compared, added to
    judged
        the project paths of the files judged, added to
    """
    for design in report.designs:
        where = project_path(design.loaded.path, root)
        judged.add(where)
        for index, point in enumerate(design.loaded.spec.operating_points):
            key = (where, design.loaded.spec.name, point.name)
            seen.add(key)
            old = baseline.points.get(key)
            passed = bool(design.passed[index])
            comparison.changes[(design.loaded.path, index)] = _change(old, passed, design.margin_of(index),
                                                                       design.verdict_of(index), comparison.ratchet,
                                                                       failure_rule_ids(design, index),
                                                                       design=design, index=index)
            if old is not None and not old.passed and passed:
                comparison.fixed.append(old)


def add_missing(baseline: Baseline, comparison: BaselineComparison, seen: set[PointKey], judged: set[str]) -> None:
    """The baseline's points no run compared (``seen``): absent (and fixed, if they failed)
    where their file was ``judged``, else not judged.

    Parameters
    ----------
    baseline
        Baseline, the baseline read
    comparison
        BaselineComparison, filled in
    seen
        the keys of the points the run compared
    judged
        the project paths of the files the run judged
    """
    # a file the run judged no point of (deleted, left out, unreadable now) tells nothing of its points
    for key, old in baseline.points.items():
        if key in seen:
            continue
        if old.project_file not in judged:
            comparison.not_judged.append(old)
            continue
        comparison.absent.append(old)
        if not old.passed:
            comparison.fixed.append(old)


def _relative_change(old: float | None, new: float) -> float | None:
    if old is None or not math.isfinite(new) or old == 0.0:
        return None
    return (new - old) / abs(old)


def _change(old: BaselinePoint | None, passed: bool, margin: float, verdict: Verdict, ratchet: float,
            rules: tuple[str, ...], *, design: Any, index: int) -> PointChange:
    """The point ``index`` of ``design`` now (``passed``, ``margin``, ``verdict``, the ``rules``
    it breaks) against ``old``."""
    if old is None:
        return PointChange("new", None, None, not passed, rules)
    change = _relative_change(old.margin, margin)
    new_rules = tuple(rule for rule in rules if rule not in old.known_rules)
    if old.passed != passed:
        return PointChange("updated", change, old, not passed, new_rules)
    worse = _worse_measures(old, _measures_now(design, index, rules), ratchet)
    other_rules = set(rules) != set(old.rules) or bool(worse)
    if change is None:  # no margin to compare (a point that never breaks away): its verdict
        moved = verdict != old.verdict or other_rules
        return PointChange("updated" if moved else "unchanged", None, old,
                           not passed and (verdict != old.verdict or bool(worse)), new_rules, worse)
    moved = abs(change) > ratchet or other_rules
    return PointChange("updated" if moved else "unchanged", change, old,
                       not passed and (change < -ratchet or bool(worse)), new_rules, worse)

"""A baseline: an earlier ``judge --format json`` report, to gate only what a change made worse.

Each point of the run is compared with the baseline's point of the same file and name:

- ``new``: the baseline has no such point;
- ``unchanged``: it passed or failed there as now, its margin within the ratchet;
- ``updated``: it passes where it failed, fails where it passed, or its margin moved by more
  than the ratchet;
- ``absent``: a point of the baseline that this run does not have (listed, not gated).

The words are SARIF's ``baselineState``. ``margin_change`` is relative, (new - old) / |old|.
Only new failures, points that passed in the baseline and fail now, and known failures whose
margin fell by more than ``ratchet`` (relative) fail the gate; a known failure that did not get
worse is accepted, and a fixed one is listed.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field

from hydrocreep.errors import InputError
from hydrocreep.gate.judge import JudgeReport
from hydrocreep.model.assessment import VERDICTS, Verdict
from hydrocreep.specfile.problems import SpecError
from hydrocreep.specfile.yaml_source import TextKind, read_text

__all__ = [
    "DEFAULT_RATCHET",
    "BaselineComparison",
    "BaselinePoint",
    "PointChange",
    "compare_with_baseline",
    "read_baseline",
]

#: Relative fall of a known failure's margin that counts as worse (1e-3: well above the
#: round-off of a margin, ~1e-15, and below any change of a design worth reviewing).
DEFAULT_RATCHET = 1e-3

#: Largest baseline read [bytes]: a report of 100,000 points is about 150 MB; a file beyond this
#: is not a report.
MAX_BASELINE_BYTES = 512 * 1024 * 1024
BASELINE_TEXT = TextKind("baseline", "a judge --format json report", MAX_BASELINE_BYTES)


@dataclass(frozen=True)
class BaselinePoint:
    """A point as the baseline report gives it."""

    file: str
    design: str
    point: str
    passed: bool
    verdict: Verdict
    margin: float | None


@dataclass(frozen=True)
class PointChange:
    """A point of the run against the baseline."""

    state: str
    margin_change: float | None
    old: BaselinePoint | None
    blocks: bool  # a failure the baseline does not excuse


@dataclass
class BaselineComparison:
    """The run against a baseline file: each point's change, the baseline's points the run
    lacks, and the known failures that are fixed."""

    path: str
    ratchet: float
    changes: dict[tuple[str, int], PointChange] = field(default_factory=dict)
    absent: list[BaselinePoint] = field(default_factory=list)
    fixed: list[BaselinePoint] = field(default_factory=list)


def point_key(file: str, point: str) -> tuple[str, str]:
    """How a point is recognised across runs: its file, as a relative path with forward
    slashes, and its name."""
    path = os.path.relpath(file) if os.path.isabs(file) else file
    return os.path.normpath(path).replace(os.sep, "/"), point


def read_baseline(path: str) -> dict[tuple[str, str], BaselinePoint]:
    """The points of a ``judge --format json`` report; an :class:`InputError` naming the file
    (and the line) when it is not one."""
    try:  # a regular file only (a FIFO would block, /dev/zero never end), at most MAX_BASELINE_BYTES
        document = json.loads(read_text(path, BASELINE_TEXT))
    except SpecError as error:
        problem = error.problems[0]
        raise InputError(f"--baseline {path}: {problem.message}") from None
    except json.JSONDecodeError as error:
        raise InputError(f"--baseline {path}:{error.lineno}: not JSON ({error.msg}); expected a judge --format json "
                         "report") from None
    if not isinstance(document, dict) or document.get("tool") != "hydrocreep" or not isinstance(
            document.get("points"), list):
        raise InputError(f"--baseline {path}: not a judge --format json report of hydrocreep (no \"tool\": "
                         "\"hydrocreep\" and \"points\" list)")
    points: dict[tuple[str, str], BaselinePoint] = {}
    for position, entry in enumerate(document["points"]):
        wrong = _wrong_field(entry)
        if wrong is not None:
            raise InputError(f"--baseline {path}: points[{position}] lacks a valid {wrong!r}; expected a judge "
                             "--format json report")
        margin = entry["margin"]
        found = BaselinePoint(entry["file"], entry["design"], entry["point"], entry["passed"], Verdict(entry["verdict"]),
                              None if margin is None else float(margin))
        points[point_key(found.file, found.point)] = found
    return points


def _wrong_field(entry: object) -> str | None:
    """The first field of a baseline point that is missing or of the wrong type, or None."""
    if not isinstance(entry, dict):
        return "point"
    for name in ("file", "design", "point", "verdict"):
        if not isinstance(entry.get(name), str):
            return name
    if entry["verdict"] not in VERDICTS:
        return "verdict"
    if not isinstance(entry.get("passed"), bool):
        return "passed"
    margin = entry.get("margin", "missing")
    if margin is not None and (isinstance(margin, bool) or not isinstance(margin, (int, float))):
        return "margin"
    return None


def compare_with_baseline(report: JudgeReport, baseline: dict[tuple[str, str], BaselinePoint], path: str,
                          ratchet: float = DEFAULT_RATCHET) -> BaselineComparison:
    """Each point of ``report`` against the ``baseline``'s point of the same file and name."""
    comparison = BaselineComparison(path, ratchet)
    seen: set[tuple[str, str]] = set()
    for design in report.designs:
        for index, point in enumerate(design.loaded.spec.operating_points):
            key = point_key(design.loaded.path, point.name)
            seen.add(key)
            old = baseline.get(key)
            passed = bool(design.passed[index])
            margin = float(design.assessment.margin[index])
            comparison.changes[(design.loaded.path, index)] = _change(old, passed, margin, design.verdict_of(index),
                                                                       ratchet)
            if old is not None and not old.passed and passed:
                comparison.fixed.append(old)
    for key, old in baseline.items():
        if key not in seen:
            comparison.absent.append(old)
            if not old.passed:
                comparison.fixed.append(old)
    return comparison


def _relative_change(old: float | None, new: float) -> float | None:
    if old is None or not math.isfinite(new) or old == 0.0:
        return None
    return (new - old) / abs(old)


def _change(old: BaselinePoint | None, passed: bool, margin: float, verdict: Verdict, ratchet: float) -> PointChange:
    if old is None:
        return PointChange("new", None, None, not passed)
    change = _relative_change(old.margin, margin)
    if old.passed != passed:
        return PointChange("updated", change, old, not passed)
    if change is None:  # no margin to compare (a point that never breaks away): its verdict
        moved = verdict != old.verdict
        return PointChange("updated" if moved else "unchanged", None, old, moved and not passed)
    if abs(change) > ratchet:
        return PointChange("updated", change, old, not passed and change < -ratchet)
    return PointChange("unchanged", change, old, False)

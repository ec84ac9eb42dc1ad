"""What the gate accepts of a report's failures: waivers, a baseline, ``--exit-zero``.

A judged report (:class:`~hydrocreep.judging.JudgeReport`) says which points fail the gate;
an :class:`Adoption` attached to it says which of those failures still fail the *run*: a
failure is accepted when a waiver of its spec applies (:mod:`hydrocreep.waivers`) or when the
baseline knew it and it got no worse (:mod:`hydrocreep.baseline`). An unused waiver fails the
run with ``strict_waivers``. ``exit_zero`` reports everything and never fails (an input that
cannot be read still exits with 2).
"""

from __future__ import annotations

import datetime
from dataclasses import dataclass, field
from typing import Any

from hydrocreep.baseline import BaselineComparison, PointChange
from hydrocreep.judging import DesignJudgement, JudgeReport
from hydrocreep.waivers import UnusedWaiver, Waiver, match_waivers

__all__ = ["Adoption", "adopt"]


@dataclass
class Adoption:
    """How the gate treats a report's failures (see the module's docstring)."""

    waived: dict[tuple[str, int], Waiver] = field(default_factory=dict)
    expired: dict[tuple[str, int], Waiver] = field(default_factory=dict)
    unused: list[UnusedWaiver] = field(default_factory=list)
    strict_waivers: bool = False
    baseline: BaselineComparison | None = None
    exit_zero: bool = False
    #: the project config the run used (:mod:`hydrocreep.project_config`), or None
    config: Any = None

    def waived_at(self, design: DesignJudgement, index: int) -> Waiver | None:
        """The waiver that accepts the point's failure, or None."""
        return self.waived.get((design.loaded.path, index))

    def expired_at(self, design: DesignJudgement, index: int) -> Waiver | None:
        """The expired waiver of the point's failure, or None."""
        return self.expired.get((design.loaded.path, index))

    def change_at(self, design: DesignJudgement, index: int) -> PointChange | None:
        """The point against the baseline, or None without one."""
        return None if self.baseline is None else self.baseline.changes.get((design.loaded.path, index))

    def known_at(self, design: DesignJudgement, index: int) -> bool:
        """Whether the point's failure is one the baseline knew and that got no worse."""
        change = self.change_at(design, index)
        return change is not None and not design.passed[index] and not change.blocks

    def blocks(self, design: DesignJudgement, index: int) -> bool:
        """Whether the point fails the run: it fails the gate, no waiver applies, and the
        baseline (if any) does not know it."""
        if design.passed[index] or self.waived_at(design, index) is not None:
            return False
        return not self.known_at(design, index)

    def blocking_count(self, report: JudgeReport) -> int:
        """Failures that fail the run: points, and unused waivers with ``strict_waivers``."""
        points = sum(self.blocks(design, index) for design in report.designs for index in range(len(design.passed)))
        return points + (len(self.unused) if self.strict_waivers else 0)

    def accepted_counts(self, report: JudgeReport) -> tuple[int, int]:
        """(waived, known from the baseline) failing points."""
        waived = known = 0
        for design in report.designs:
            for index in range(len(design.passed)):
                if design.passed[index]:
                    continue
                if self.waived_at(design, index) is not None:
                    waived += 1
                elif self.known_at(design, index):
                    known += 1
        return waived, known


def adopt(report: JudgeReport, *, today: datetime.date | None = None, strict_waivers: bool = False,
          baseline: BaselineComparison | None = None, exit_zero: bool = False, config: Any = None) -> JudgeReport:
    """Attach to ``report`` what its gate accepts (its waivers matched on ``today``, the
    baseline comparison) and return it."""
    match = match_waivers(report, today or datetime.date.today())
    report.adoption = Adoption(match.applied, match.expired, match.unused, strict_waivers, baseline, exit_zero, config)
    return report

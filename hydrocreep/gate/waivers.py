"""Waivers: known failures a spec accepts, each with its reason and expiry date.

A spec's ``waivers: [{point, rule, reason, owner, expires}]`` names a point and one rule id it
breaks, as the reports give it (``creep``, ``low-margin``, ...). A waiver applies while today is
on or before ``expires``: that rule of that point is reported as waived. A point breaks every
rule of :func:`~hydrocreep.gate.rules.failure_rule_ids`, and its failure is accepted (does not
fail the gate) only when a waiver applies to each of them. An expired waiver no longer applies
(its rule fails, and the reports say the waiver expired). A waiver that matches no failure (the
point passes, does not break that rule, or does not exist) is *unused*, as ruff's RUF100 reports
an unused ``noqa``: a warning, or a failure of the gate with ``--strict-waivers``.

A waiver belongs to the spec that writes it: a base's waivers do not reach the specs that
extend it (a variant may be far worse than the failure the waiver was written for). A variant
that inherits a base's ``waivers:`` list has each of them reported as not applying to it, at its
file and line in the base; a waiver is accepted for a variant by writing it in the variant.
"""

from __future__ import annotations

import datetime
from dataclasses import dataclass

from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.gate.rules import RULE_IDS, failure_rule_ids
from hydrocreep.specfile.problems import closest_name

__all__ = ["UnusedWaiver", "Waiver", "WaiverMatch", "match_waivers"]


@dataclass(frozen=True)
class Waiver:
    """One waiver of a spec, where it is written (``file``, ``line``: the spec's own, or a base
    it extends) and the spec judged with it (``spec``)."""

    spec: str
    file: str
    line: int | None
    design: str
    point: str
    rule: str
    reason: str
    owner: str | None
    expires: datetime.date

    def expired(self, today: datetime.date) -> bool:
        """Whether the waiver has run out: ``expires`` is the last day it applies.

        Parameters
        ----------
        today
            the day of the run

        Returns
        -------
        expired : bool
            bool
        """
        return today > self.expires

    @property
    def in_base(self) -> bool:
        """Whether the waiver is written in a base the spec extends, not in the spec itself."""
        return self.file != self.spec


@dataclass(frozen=True)
class UnusedWaiver:
    """A waiver that matches no failure, and why: ``passes``, ``other-rule`` (with the rules the
    point breaks), ``no-point``, ``no-rule``, ``in-base`` (written in a base the spec extends);
    ``meant``: for ``no-point`` and ``no-rule``, the point name or rule id closest in spelling
    to the one written (difflib's ratio at least 0.6, as for the spec's keys), if any."""

    waiver: Waiver
    why: str
    actual_rules: tuple[str, ...] = ()
    meant: str | None = None

    @property
    def spec(self) -> str:
        """The spec the waiver is written in, as named."""
        return self.waiver.spec

    @property
    def file(self) -> str:
        """The file the waiver is written in (the spec, or a base it extends)."""
        return self.waiver.file

    @property
    def line(self) -> int | None:
        """The waiver's line in :attr:`file`, or None."""
        return self.waiver.line

    @property
    def design(self) -> str:
        """The design the waiver is of."""
        return self.waiver.design

    @property
    def point(self) -> str:
        """The point name the waiver gives."""
        return self.waiver.point

    @property
    def rule(self) -> str:
        """The rule id the waiver gives."""
        return self.waiver.rule


@dataclass
class WaiverMatch:
    """The waivers of a report matched against its failures, by (spec path, point index, rule)."""

    applied: dict[tuple[str, int, str], Waiver]
    expired: dict[tuple[str, int, str], Waiver]
    unused: list[UnusedWaiver]


def waivers_of(design: DesignJudgement) -> list[Waiver]:
    """The waivers a judged spec holds (its own, or its base's), located at their lines.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec

    Returns
    -------
    waivers : list[Waiver]
        list of Waiver, located at their lines
    """
    loaded = design.loaded
    found = []
    for position, entry in enumerate(loaded.spec.waivers):
        file, line = loaded.source.location_of(("waivers", position)) or (loaded.path, None)
        found.append(Waiver(loaded.path, file, line, loaded.spec.name, entry.point, entry.rule, entry.reason, entry.owner,
                            entry.expires))
    return found


def match_waivers(report: JudgeReport, today: datetime.date) -> WaiverMatch:
    """Match every spec's waivers against its failing points on ``today``.

    Parameters
    ----------
    report
        JudgeReport, the run
    today
        the day of the run

    Returns
    -------
    match : WaiverMatch
        the waivers applied and expired by (spec path, point index, rule), and those unused
    """
    match = WaiverMatch({}, {}, [])
    for design in report.designs:
        names = {point.name: index for index, point in enumerate(design.loaded.spec.operating_points)}
        for waiver in waivers_of(design):
            index = names.get(waiver.point)
            if waiver.in_base:
                match.unused.append(UnusedWaiver(waiver, "in-base"))
            elif waiver.rule not in RULE_IDS or waiver.rule in ("invalid-spec", "unused-waiver"):
                rules = [rule for rule in RULE_IDS if rule not in ("invalid-spec", "unused-waiver")]
                match.unused.append(UnusedWaiver(waiver, "no-rule", meant=closest_name(waiver.rule, rules)))
            elif index is None:
                match.unused.append(UnusedWaiver(waiver, "no-point", meant=closest_name(waiver.point, list(names))))
            elif design.passed[index]:
                match.unused.append(UnusedWaiver(waiver, "passes"))
            elif waiver.rule not in (broken := failure_rule_ids(design, index)):
                match.unused.append(UnusedWaiver(waiver, "other-rule", broken))
            elif waiver.expired(today):
                match.expired[(design.loaded.path, index, waiver.rule)] = waiver
            else:
                match.applied[(design.loaded.path, index, waiver.rule)] = waiver
    return match

"""What a run's totals need of its judged designs, in a few small records a design.

A report's summary (counts, verdicts, what was not checked, whether the run fails) is a sum
over its designs. A :class:`RunTally` holds that sum: counts, and the names the sentences of
:mod:`hydrocreep.report.not_checked` list. A folder judged in chunks
(:mod:`hydrocreep.gate.chunks`) adds each chunk's tally and drops the chunk's designs, so that
the totals of 100,000 specs keep no judgement in memory; a report judged whole is tallied on
demand (:func:`tally_of`), the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.model.assessment import Verdict

if TYPE_CHECKING:
    from hydrocreep.gate.results import JudgeReport

__all__ = ["RunTally", "tally_of"]


@dataclass
class RunTally:
    """The totals of a run's judged designs (none of the problems, skipped files or unused
    waivers: the report keeps those whole)."""

    designs: int = 0
    points: int = 0
    failed: int = 0
    verdicts: dict[Verdict, int] = field(default_factory=lambda: dict.fromkeys(Verdict, 0))
    #: the fidelities the designs were gated at
    fidelities: set[str] = field(default_factory=set)
    #: names of the designs with tolerances but no creep-probability gate, and without tolerances
    ungated: list[str] = field(default_factory=list)
    untoleranced: list[str] = field(default_factory=list)
    #: each design whose ``simulation:`` block sets simulate's own friction or load (a Stribeck
    #: curve, a throttle), which the gate does not use: its name and what it sets
    simulate_only: list[str] = field(default_factory=list)
    #: each waived failing point: (design, point, ((rule, expiry date), ...) of its waivers)
    waived: list[tuple[str, str, tuple[tuple[str, str], ...]]] = field(default_factory=list)
    #: failing points known from the baseline (and not below error), points that fail the run,
    #: failing points below error by their rules' severities, and the designs' notes made errors
    #: (counted by :mod:`hydrocreep.gate.chunks`, chunk by chunk: a report judged whole counts
    #: its notes itself)
    known: int = 0
    blocking_points: int = 0
    below_error: int = 0
    blocking_notes: int = 0

    def add(self, other: RunTally) -> None:
        """Add ``other`` (the next chunk's designs, in file order).

        Parameters
        ----------
        other
            RunTally, the next chunk's
        """
        self.designs += other.designs
        self.points += other.points
        self.failed += other.failed
        for verdict, count in other.verdicts.items():
            self.verdicts[verdict] += count
        self.fidelities |= other.fidelities
        self.ungated += other.ungated
        self.untoleranced += other.untoleranced
        self.simulate_only += other.simulate_only
        self.waived += other.waived
        self.known += other.known
        self.blocking_points += other.blocking_points
        self.below_error += other.below_error
        self.blocking_notes += other.blocking_notes


def tally_of(report: JudgeReport) -> RunTally:
    """The tally of ``report``'s designs (its own, when it was judged in chunks).

    Parameters
    ----------
    report
        JudgeReport, the run (or a chunk of it)

    Returns
    -------
    tally : RunTally
        its designs, points, failures and verdicts counted
    """
    if report.tally is not None:
        tally: RunTally = report.tally
        return tally
    found = RunTally(designs=len(report.designs))
    for design in report.designs:
        found.points += len(design.passed)
        found.failed += int(np.count_nonzero(~design.passed))
        for index in range(len(design.passed)):
            found.verdicts[Verdict(design.verdict_of(index))] += 1
        found.fidelities.add(design.fidelity)
        spec = design.loaded.spec
        if spec.tolerances and design.max_creep_probability is None:
            found.ungated.append(spec.name)
        if not spec.tolerances:
            found.untoleranced.append(spec.name)
        own = _simulate_only(spec.simulation)
        if own:
            found.simulate_only.append(f"{spec.name}: {own}")
    if report.adoption is not None:
        _adopted(report.adoption, report, found)
    return found


def _simulate_only(simulation: Any) -> str:
    """What a spec's ``simulation:`` block sets that only ``simulate`` runs (``friction stribeck``,
    ``load throttle``), or ""."""
    own = [f"friction {simulation.friction.model}"] if simulation.friction.model != "coulomb" else []
    own += [f"load {simulation.load.model}"] if simulation.load.model != "flow" else []
    return ", ".join(own)


def _adopted(adoption: Any, report: JudgeReport, found: RunTally) -> None:
    """The counts of ``report``'s points that its adoption (waivers, baseline, severities) decides."""
    for design in report.designs:
        for index, point in enumerate(design.loaded.spec.operating_points):
            if design.passed[index]:
                continue
            if adoption.waived_point(design, index):
                found.waived.append((design.loaded.spec.name, point.name,
                                     tuple((w.rule, w.expires.isoformat()) for w in adoption.waivers_at(design, index))))
            elif adoption.known_at(design, index) and not adoption.below_error(design, index):
                found.known += 1
            found.blocking_points += adoption.blocks(design, index)
            found.below_error += adoption.below_error(design, index)

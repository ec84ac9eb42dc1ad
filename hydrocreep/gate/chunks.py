"""A folder judged in chunks of spec files, so that its memory does not grow with the folder.

:func:`~hydrocreep.gate.judge.judge_paths` holds every judged design until the report is
written: about 17 KiB a spec, and the report's document as much again. A :class:`ChunkedJudgement`
loads, judges and adopts (waivers, baseline, severities) :data:`CHUNK_SPECS` files at a time, each
chunk's engine searches batched as one judgement's are, and hands each chunk's report to a writer
(:mod:`hydrocreep.report.streamed`) that writes it out; what stays is small per spec: the run's
totals (:class:`~hydrocreep.gate.tally.RunTally`), its problems, the unused waivers and, against a
baseline, the keys of the points compared. A point's results do not depend on its batch, so the
reports are the same bytes however the folder is chunked.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from hydrocreep.gate.adoption import Adoption, adopt
from hydrocreep.gate.baseline import DEFAULT_RATCHET, BaselineComparison, PointKey, add_missing, compare_points
from hydrocreep.gate.discovery import found_files
from hydrocreep.gate.judge import judge_loaded_specs, load_files
from hydrocreep.gate.results import JudgeReport
from hydrocreep.gate.tally import RunTally, tally_of
from hydrocreep.specfile.problems import SpecProblem

__all__ = ["CHUNK_SPECS", "ChunkedJudgement"]

#: Spec files judged together. The exact engine's batched searches cost about 0.7 s of CPU a
#: batch whatever its size (some 35 rounds, each a pass of Python over the batch's arrays) beside
#: 4 ms a spec: chunks of 200 made a folder of 1,000 specs 60 % slower at the default fidelity,
#: chunks of 500 15 %. A chunk of 1,000 judges a folder of up to 1,000 specs as one batch, as
#: before, and peaks at about 190 MB whatever the folder's size (the chunk's designs and their
#: part of the report: some 130 MB beside the 59 MB of a single spec's judge).
CHUNK_SPECS = 1000


class ChunkedJudgement:
    """``judge`` of ``paths`` chunk by chunk: :meth:`chunks` yields each chunk's report, adopted
    (``adoption``: :func:`~hydrocreep.gate.adoption.adopt`'s keywords, ``baseline`` among them),
    with its designs and no problems; once they are all read, :attr:`report` is the run's
    report without designs (its problems, skipped files, merged adoption and totals), whose
    counts, exit code and sentences are those of the report judged whole.

    ``judging`` holds :func:`~hydrocreep.gate.judge.judge_paths`'s keywords (``min_margin``,
    ``extends_root``, ``exclude``, ``advise``, ``fidelity``, ``max_creep_probability``,
    ``map_chunks``, ``progress``, ``engine_progress``); ``before_work`` is told of each chunk's
    files read before that chunk is judged.
    """

    def __init__(self, paths: Sequence[str | os.PathLike[str]], judging: dict[str, Any], adoption: dict[str, Any],
                 before_work: Callable[[set[str]], None] | None = None, chunk: int = CHUNK_SPECS) -> None:
        if chunk < 1:
            raise ValueError(f"chunk must be at least one spec file, not {chunk}")
        self.paths, self.judging, self.adoption = list(paths), dict(judging), dict(adoption)
        self.before_work, self.chunk = before_work, chunk
        self.report: JudgeReport | None = None

    def chunks(self) -> Iterator[JudgeReport]:
        """Each chunk's adopted report, in file order; :attr:`report` is set after the last.

        Yields
        ------
        report : JudgeReport
            each chunk's, adopted
        """
        options = {**self.adoption}
        baseline, root = options.pop("baseline", None), options.get("root")
        skipped: list[tuple[str, str]] = []
        roots: dict[str, str] = {}
        files, found = found_files(self.paths, skipped, roots, self.judging.get("exclude", ()))
        load_problems: list[SpecProblem] = []
        faults: list[SpecProblem] = []
        later: list[SpecProblem] = []
        tally, unused = RunTally(), []
        comparison = None if baseline is None else BaselineComparison(baseline.path, options.get("ratchet", DEFAULT_RATCHET),
                                                                      fidelity=baseline.fidelity)
        seen: set[PointKey] = set()
        judged: set[str] = set()
        partial_only = bool(files)
        for start in range(0, max(len(files), 1), self.chunk):
            part = files[start:start + self.chunk]
            loaded, problems, partial = load_files(part, roots, self.judging.get("extends_root"), skipped)
            partial_only = partial_only and partial
            load_problems += problems
            if self.before_work is not None:
                earlier = found if start == 0 else []
                self.before_work(set(part) | {p.file for p in [*earlier, *problems]}
                                 | {f for spec in loaded for f in spec.files})
            designs, chunk_faults, chunk_later = self._judged(loaded)
            faults += chunk_faults
            later += chunk_later
            report = adopt(JudgeReport(designs, [], [], list(part)), **options)
            if comparison is not None:
                report.adoption.baseline = _chunk_comparison(report, baseline, root, comparison, seen, judged)
            tally.add(_chunk_tally(report))
            unused += report.adoption.unused
            yield report
            _dropped(report, start + self.chunk < len(files))
        if comparison is not None:
            comparison.changes.clear()
            add_missing(baseline, comparison, seen, judged)
        self.report = self._final(found + load_problems + faults + later, skipped, files, partial_only, tally,
                                  unused, comparison)

    def whole(self) -> JudgeReport:
        """The run judged whole and adopted, as :func:`~hydrocreep.gate.judge.judge_paths` and
        :func:`~hydrocreep.gate.adoption.adopt` give it (for the rare document that cannot be
        written in chunks: :mod:`hydrocreep.report.streamed`).

        Returns
        -------
        report : JudgeReport
            the whole run, adopted
        """
        from hydrocreep.gate.judge import judge_paths

        given = {key: value for key, value in self.judging.items() if key not in ("min_margin", "extends_root")}
        report = judge_paths(self.paths, self.judging.get("min_margin"), self.judging.get("extends_root"), **given)
        return adopt(report, **self.adoption)

    def _judged(self, loaded: Sequence[Any]) -> tuple[list[Any], list[SpecProblem], list[SpecProblem]]:
        """One chunk's loaded specs judged (:func:`~hydrocreep.gate.judge.judge_loaded_specs`)."""
        from hydrocreep.model.modes import DEFAULT_FIDELITY

        given = self.judging
        return judge_loaded_specs(loaded, given.get("min_margin"), given.get("advise", False),
                                  given.get("fidelity", DEFAULT_FIDELITY), given.get("max_creep_probability"),
                                  given.get("map_chunks"), given.get("progress"), given.get("engine_progress"))

    def _final(self, problems: list[SpecProblem], skipped: list[tuple[str, str]], files: list[str],
               partial_only: bool, tally: RunTally, unused: list[Any], comparison: BaselineComparison | None,
               ) -> JudgeReport:
        """The run's report without designs: everything its totals and run-wide sentences need."""
        empty = adopt(JudgeReport(), **{key: value for key, value in self.adoption.items() if key != "baseline"})
        adoption: Adoption = empty.adoption
        adoption.unused, adoption.baseline = unused, comparison
        return JudgeReport([], problems, skipped, files, partial_only=partial_only, adoption=adoption, tally=tally)


def _dropped(report: JudgeReport, more: bool) -> None:
    """The chunk ``report``, written, emptied and, where ``more`` chunks follow, its designs
    collected before the next chunk is loaded: a report is valid until the next is asked for.
    The command line collects rarely (every 50,000 allocations: hydrocreep/cli/app.py), and a
    chunk's designs hold cycles, which would otherwise stay beside the next chunk's (the peak of
    10,000 specs: 243 MB where a chunk of 1,000 alone takes 190 MB). After the last chunk nothing
    is loaded beside them, and a collection of every object the run made costs some 15 ms (a
    tenth of judging one spec)."""
    report.designs.clear()
    report.adoption = None
    if more:
        import gc

        gc.collect()


def _chunk_tally(report: JudgeReport) -> RunTally:
    """The chunk's tally, with its designs' notes that the run's severities make errors."""
    from hydrocreep.gate.notes import design_note_sites

    found = tally_of(report)
    severities = report.adoption.severities
    found.blocking_notes = sum(severities.blocks(site.rule) for design in report.designs
                               for site in design_note_sites(design))
    return found


def _chunk_comparison(report: JudgeReport, baseline: Any, root: str | None, run: BaselineComparison,
                      seen: set[PointKey], judged: set[str]) -> BaselineComparison:
    """The chunk's points against the baseline (its changes), its fixed failures added to the run's."""
    root = os.path.abspath(os.curdir) if root is None else root
    found = BaselineComparison(run.path, run.ratchet, fidelity=run.fidelity)
    compare_points(report, baseline, root, found, seen, judged)
    run.fixed += found.fixed
    return found

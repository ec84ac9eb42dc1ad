"""The JSON and SARIF reports of a folder judged in chunks (:mod:`hydrocreep.gate.chunks`).

Each chunk's entries (JSON: its points and warnings; SARIF: its results and notifications) are
written as text to a temporary file as the chunk is judged, and the chunk is dropped. The
totals these documents give before their lists (the summary, the exit code, what was not
checked) are known only once the last chunk is judged: the document is then written from a
skeleton, the run's report without designs rendered as the whole document is, in which each
long list is a placeholder that the spooled entries replace, indented as the encoder indents
them (:mod:`hydrocreep.report.json_text`: two spaces a level). The bytes are those of the
document rendered whole; memory is that of a chunk.
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterable
from typing import IO, Any, Protocol

from hydrocreep.gate.chunks import ChunkedJudgement
from hydrocreep.gate.results import JudgeReport
from hydrocreep.report.json_text import json_text

__all__ = ["STREAMED_FORMATS", "Spool", "SpooledDocument", "SpooledSuites", "Written", "spool_document",
           "streamed_document", "streams"]

#: The formats a folder's judgement is written in chunks for.
STREAMED_FORMATS = ("json", "sarif", "junit")

_MARK = "@@hydrocreep-spooled-list-{}@@"


class Written(Protocol):
    """A document judged in chunks, to write once the run is judged, and the run's report
    without designs (its problems and exit code)."""

    report: JudgeReport

    def write(self, out: IO[str]) -> None:
        """The document, to ``out``.

        Parameters
        ----------
        out
            the text stream written to
        """


class Spool:
    """Entries of a JSON list, written as text to a temporary file as they come."""

    def __init__(self) -> None:
        # closed by its document once written (SpooledDocument.write), or when collected
        self.file: IO[str] = tempfile.TemporaryFile("w+", encoding="ascii", newline="\n")  # noqa: SIM115
        self.count = 0

    def add(self, entries: Iterable[Any]) -> None:
        """Append ``entries`` (JSON-ready data), each as the encoder writes it.

        Parameters
        ----------
        entries
            the entries, JSON-ready
        """
        for entry in entries:
            self.file.write((",\n" if self.count else "") + json_text(entry).removesuffix("\n"))
            self.count += 1

    def copy_to(self, out: IO[str], pad: str) -> None:
        """The entries, each line after ``pad``, to ``out``.

        Parameters
        ----------
        out
            the text stream written to
        pad
            the text before each line
        """
        self.file.seek(0)
        for line in self.file:
            out.write(pad + line)

    def close(self) -> None:
        """Close (and so remove) the spool's temporary file."""
        self.file.close()


class SpooledDocument:
    """A document's skeleton and the spooled entries of its long lists (each list: the spools
    and lists of entries whose concatenation it is)."""

    def __init__(self, skeleton: dict[str, Any], lists: dict[str, list[Spool | list[Any]]], report: JudgeReport):
        self.lists = lists
        self.report = report  # the run's report without designs: its problems and exit code
        self.marked = {json_text(_MARK.format(name)).strip(): name for name in lists}
        self.text = json_text(skeleton)

    def write(self, out: IO[str]) -> None:
        """The document, the bytes it has rendered whole, to ``out``.

        Parameters
        ----------
        out
            the text stream written to
        """
        for line in self.text.splitlines(keepends=True):
            found = next((mark for mark in self.marked if mark in line), None)
            if found is None:
                out.write(line)
                continue
            before, after = line.split(found)
            pad = " " * (len(line) - len(line.lstrip(" ")))
            out.write(before)
            self._write_list(self.lists[self.marked[found]], out, pad)
            out.write(after)
        for parts in self.lists.values():
            for part in parts:
                if isinstance(part, Spool):
                    part.close()

    @staticmethod
    def _write_list(parts: list[Spool | list[Any]], out: IO[str], pad: str) -> None:
        """One list of the document: ``[]``, or its entries one level inside ``pad``."""
        spools = [part if isinstance(part, Spool) else _spooled(part) for part in parts]
        filled = [spool for spool in spools if spool.count]
        if not filled:
            out.write("[]")
            return
        out.write("[\n")
        for number, spool in enumerate(filled):
            spool.copy_to(out, pad + "  ")
            out.write(",\n" if number < len(filled) - 1 else "\n")
        out.write(pad + "]")


def _spooled(entries: list[Any]) -> Spool:
    spool = Spool()
    spool.add(entries)
    return spool


def streams(output_format: str, output: str | None, reports: list[tuple[str, str]], plot: Any) -> bool:
    """Whether ``judge`` writes its report in chunks: a :data:`STREAMED_FORMATS` document to
    standard output, and nothing else that needs every design at once (no ``--report``, no
    ``--plot``; with ``--output FILE`` the terminal gets the tables, which are not streamed).

    Parameters
    ----------
    output_format
        ``--format``
    output
        ``--output``, or None
    reports
        the ``--report`` (format, file) pairs
    plot
        ``--plot``, or None

    Returns
    -------
    streams : bool
        bool
    """
    return output_format in STREAMED_FORMATS and output in (None, "-") and not reports and plot is None


def streamed_document(name: str, paths: list[str], judging: dict[str, Any], adoption: dict[str, Any],
                      before_work: Any, units: str | None, chunk: int | None = None) -> Written:
    """``judge`` of ``paths`` in chunks (:class:`~hydrocreep.gate.chunks.ChunkedJudgement`: its
    ``judging``, ``adoption`` and ``before_work``), the ``name`` document spooled in the unit
    system ``units`` as its reporter renders it (:mod:`hydrocreep.report.registry`).

    Parameters
    ----------
    name
        the format (one of :data:`STREAMED_FORMATS`)
    paths
        the paths judged
    judging
        the judgement's options
    adoption
        the adoption's options
    before_work
        called with every file read before any is judged
    units
        the unit system, or None (the format's own default)
    chunk
        the spec files a chunk, or None (:data:`~hydrocreep.gate.chunks.CHUNK_SPECS`)

    Returns
    -------
    document : Written
        to write once the run is judged
    """
    from hydrocreep.gate.chunks import CHUNK_SPECS
    from hydrocreep.report.registry import reporter
    from hydrocreep.report.unit_systems import using

    run = ChunkedJudgement(paths, judging, adoption, before_work, CHUNK_SPECS if chunk is None else chunk)
    with using(units if reporter(name).units != "si" else None):
        return spool_document(name, run, units or "si")


class SpooledSuites:
    """A JUnit document whose suites of the designs were spooled chunk by chunk
    (:func:`hydrocreep.report.junit.chunk_suites`): the run's skeleton
    (:func:`hydrocreep.report.junit.run_skeleton`), in which the line of ``mark`` stands for
    them, and ``notes_mark`` in each for the line of what the run did not check."""

    def __init__(self, skeleton: str, mark: str, suites: IO[str], notes_mark: str, notes_line: str,
                 report: JudgeReport) -> None:
        self.skeleton, self.mark, self.suites = skeleton, mark, suites
        self.notes_mark, self.notes_line, self.report = notes_mark, notes_line, report

    def write(self, out: IO[str]) -> None:
        """The document, the bytes it has rendered whole, to ``out``.

        Parameters
        ----------
        out
            the text stream written to
        """
        for line in self.skeleton.splitlines(keepends=True):
            if line.strip() != f"<{self.mark} />":
                out.write(line)
                continue
            self.suites.seek(0)
            for spooled in self.suites:
                if self.notes_mark not in spooled:
                    out.write(spooled)
                elif self.notes_line:  # none when the run checked everything
                    out.write(spooled[:len(spooled) - len(spooled.lstrip(" "))] + self.notes_line + "\n")
        self.suites.close()


def spool_document(name: str, run: ChunkedJudgement, units: str = "si") -> Written:
    """Judge ``run`` chunk by chunk, spooling the ``name`` document's entries of each chunk
    (one of :data:`STREAMED_FORMATS`); the document, to write once the run is judged.

    Parameters
    ----------
    name
        the format (one of :data:`STREAMED_FORMATS`)
    run
        ChunkedJudgement, the run
    units
        the unit system

    Returns
    -------
    document : Written
        to write once the run is judged
    """
    if name == "json":
        return _json(run)
    if name == "sarif":
        return _sarif(run)
    if name == "junit":
        return _junit(run, units)
    raise ValueError(f"the {name} format is not written in chunks (only {', '.join(STREAMED_FORMATS)})")


def _json(run: ChunkedJudgement) -> SpooledDocument:
    from hydrocreep.report.json_report import cavitation_warnings, document_of, point_entries, tolerance_warnings

    points, cavitation, tolerances = Spool(), Spool(), Spool()
    for report in run.chunks():
        points.add(point_entries(report))
        cavitation.add(cavitation_warnings(report))
        tolerances.add(tolerance_warnings(report))
    final = _report(run)
    skeleton = document_of(final, _MARK.format("points"), _MARK.format("warnings"))
    return SpooledDocument(skeleton, {"points": [points], "warnings": [cavitation, tolerances]}, final)


def _sarif(run: ChunkedJudgement) -> SpooledDocument:
    from hydrocreep.gate.rules import REGISTRY
    from hydrocreep.report.findings import point_findings, run_findings
    from hydrocreep.report.sarif import (
        absent_results,
        document_of,
        not_checked_notifications,
        note_notifications,
        note_results,
        result,
    )

    rule_ids = list(REGISTRY)
    results, errors, notifications = Spool(), Spool(), Spool()
    for report in run.chunks():
        results.add(result(finding, rule_ids) for finding in point_findings(report))
        errors.add(note_results(report, rule_ids))
        notifications.add(note_notifications(report, rule_ids))
    final = _report(run)
    skeleton = document_of(final, _MARK.format("results"), _MARK.format("notifications"))
    run_results = [result(finding, rule_ids) for finding in run_findings(final)]
    return SpooledDocument(skeleton, {
        "results": [results, run_results, errors, absent_results(final, rule_ids)],
        "notifications": [notifications, not_checked_notifications(final, rule_ids)]}, final)


def _junit(run: ChunkedJudgement, units: str) -> Written:
    from hydrocreep.report.junit import chunk_suites, render_junit, run_skeleton

    notes_mark, mark = _MARK.format("not-checked"), "hydrocreep-spooled-suites"
    spool: IO[str] = tempfile.TemporaryFile("w+", encoding="utf-8", newline="\n")  # noqa: SIM115
    totals, names = [0, 0, 0], set()
    for report in run.chunks():
        texts, counts, found = chunk_suites(report, units, notes_mark)
        for text in texts:
            spool.write("  " + text + "\n")
        totals = [a + b for a, b in zip(totals, counts)]
        names |= found
    final = _report(run)
    skeleton, notes_line, run_suites = run_skeleton(final, (totals[0], totals[1], totals[2]), mark if names else None)
    if run_suites and names & set(_run_suite_names(final)):
        # a case of the run in a suite of the designs (a problem of a spec also judged, as a
        # base a spec extends): that suite was written; the whole document, judged again
        spool.close()
        return _Whole(render_junit(run.whole(), units), final)
    return SpooledSuites(skeleton, mark, spool, notes_mark, notes_line, final)


def _run_suite_names(report: JudgeReport) -> list[str]:
    from hydrocreep.report.findings import relative_path
    from hydrocreep.report.junit import RUN_SUITE

    return [RUN_SUITE, *(relative_path(problem.file) for problem in report.problems)]


class _Whole:
    """A document rendered whole (the rare run a chunked one cannot write as it is)."""

    def __init__(self, text: str, report: JudgeReport) -> None:
        self.text, self.report = text, report

    def write(self, out: IO[str]) -> None:
        out.write(self.text)


def _report(run: ChunkedJudgement) -> JudgeReport:
    if run.report is None:
        raise RuntimeError("the run's chunks were not all judged")
    return run.report

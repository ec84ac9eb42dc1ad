"""The reporters of ``judge``: each format's name, what it is, and the function that writes it.

The command line takes ``--format``'s choices from :data:`JUDGE_REPORTERS` (as
check-jsonschema builds its ``--output-format`` from its reporter registry): a new format is one
entry here and its module. A reporter is found by name and imported only when chosen, so
the registry costs nothing at start-up.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hydrocreep.gate.results import JudgeReport

__all__ = ["FILE_FORMATS", "JUDGE_REPORTERS", "Reporter", "advice_shown", "advice_wanted", "judge_formats", "report_requests", "reporter"]


@dataclass(frozen=True)
class Reporter:
    """A format of the judge report.

    ``document``: a file for a program (standard output then holds it alone, and the tables go
    to the terminal only when the document goes to a file); otherwise the format writes tables
    to the terminal itself (``text``, ``github``). ``writer`` is ``module:function``, a function
    of the :class:`~hydrocreep.gate.results.JudgeReport` returning the document's text.
    """

    name: str
    summary: str
    document: bool
    writer: str | None = None
    #: how ``--units`` (:mod:`hydrocreep.report.unit_systems`) acts on it: ``sentences``, its
    #: numbers and sentences follow it (engineering by default); ``si-numbers``, its sentences
    #: too, and its columns of numbers are SI unless it names a system (the writer takes
    #: ``units``); ``si``, none (JSON: SI numbers, its sentences as always)
    units: str = "sentences"
    #: whether its report says what to change (the advice): a format that does not is judged
    #: without it where nothing else shown does (:func:`advice_shown`)
    advice: bool = True

    def render(self, report: JudgeReport, units: str | None = None) -> str:
        """The document's text (only for a ``document`` reporter), in the unit system ``units``
        (None: the format's own default).

        Parameters
        ----------
        report
            JudgeReport, the run
        units
            the unit system, or None (the format's own default)

        Returns
        -------
        text : str
            the document
        """
        from hydrocreep.report.unit_systems import using

        if self.writer is None:
            raise ValueError(f"the {self.name} format writes to the terminal, not a document")
        module, function = self.writer.split(":")
        writer = getattr(importlib.import_module(module), function)
        with using(units if self.units != "si" else None):
            text: str = writer(report, units=units or "si") if self.units == "si-numbers" else writer(report)
        return text


JUDGE_REPORTERS: dict[str, Reporter] = {reporter.name: reporter for reporter in (
    Reporter("text", "tables for a person", document=False),
    Reporter("json", "one JSON document in SI units", document=True,
             writer="hydrocreep.report.json_report:render_json", units="si"),
    Reporter("github", "tables plus GitHub workflow annotations and a job summary", document=False),
    Reporter("junit", "JUnit XML for CI test reports", document=True, writer="hydrocreep.report.junit:render_junit",
             units="si-numbers"),
    Reporter("sarif", "SARIF 2.1.0 for code scanning", document=True, writer="hydrocreep.report.sarif:render_sarif"),
    Reporter("gitlab", "GitLab code quality report", document=True, writer="hydrocreep.report.gitlab:render_gitlab"),
    Reporter("markdown", "the changes against a baseline (or the full result) for a pull request", document=True,
             writer="hydrocreep.report.markdown:render_markdown", advice=False),
    Reporter("csv", "one row per operating point, the units in the headers (SI unless --units names others)",
             document=True, writer="hydrocreep.report.csv_report:render_csv", units="si-numbers", advice=False),
)}


def judge_formats() -> tuple[str, ...]:
    """The names of the judge formats, in the order of the registry.

    Returns
    -------
    formats : tuple[str, ...]
        tuple of the format names
    """
    return tuple(JUDGE_REPORTERS)


def reporter(name: str) -> Reporter:
    """The reporter of a format name (one of :func:`judge_formats`).

    Parameters
    ----------
    name
        the format's name

    Returns
    -------
    reporter : Reporter
        Reporter
    """
    return JUDGE_REPORTERS[name]


def advice_wanted(advise: bool, output_format: str, tables: bool, requests: list[tuple[str, str]]) -> bool | None:
    """``judge``'s ``advise`` (False: for the failing points, True: for every point) where
    :func:`advice_shown`, else None (no advice looked for).

    Parameters
    ----------
    advise
        ``--advise``: advice for every point
    output_format
        ``--format``
    tables
        whether the tables go to the terminal
    requests
        the ``--report`` (format, file) pairs

    Returns
    -------
    advise : bool | None
        True, False or None, as :func:`~hydrocreep.gate.judge.judge_paths` takes it
    """
    return advise if advice_shown(output_format, tables, requests) else None


def advice_shown(output_format: str, tables: bool, requests: list[tuple[str, str]]) -> bool:
    """Whether anything a judge writes says what to change: the tables on the terminal
    (``tables``), a format that is not a document (its annotations carry the advice), or a
    document or ``--report`` whose format does (not CSV, not Markdown).

    Parameters
    ----------
    output_format
        ``--format``
    tables
        whether the tables go to the terminal
    requests
        the ``--report`` (format, file) pairs

    Returns
    -------
    shown : bool
        bool
    """
    chosen = reporter(output_format)
    return tables or not chosen.document or chosen.advice or any(reporter(name).advice for name, _ in requests)


#: The formats ``judge --report FORMAT=FILE`` writes to a file: the documents, and ``text`` (the
#: tables as ``--format text --output FILE`` writes them); ``github`` writes workflow commands
#: to the runner's log, which is no file.
FILE_FORMATS = tuple(name for name, found in JUDGE_REPORTERS.items() if found.document or name == "text")


def report_requests(values: list[str]) -> list[tuple[str, str]]:
    """``--report FORMAT=FILE`` values as (format, file), in order; an :class:`InputError` for a
    value without ``=``, a format that is not one of :data:`FILE_FORMATS`, standard output
    (``-``: the terminal's report is ``--format``'s) or a file named twice.

    Parameters
    ----------
    values
        the ``--report`` values, ``FORMAT=FILE``

    Returns
    -------
    requests : list[tuple[str, str]]
        list of (format, file), in order
    """
    from hydrocreep.errors import InputError

    found: list[tuple[str, str]] = []
    for value in values:
        name, equals, path = value.partition("=")
        if not equals or not name or not path:
            raise InputError(f"--report {value!r}: expected FORMAT=FILE, such as sarif=judge.sarif "
                             f"(formats: {', '.join(FILE_FORMATS)})")
        if name not in FILE_FORMATS:
            why = " (it writes to the terminal: use --format github)" if name in JUDGE_REPORTERS else ""
            raise InputError(f"--report {value}: {name!r} is no format a file can hold{why}; formats: "
                             f"{', '.join(FILE_FORMATS)}")
        if path == "-":
            raise InputError(f"--report {value}: standard output is the terminal's report, --format's; name a file")
        if any(path == other for _, other in found):
            raise InputError(f"--report {value}: {path} is named by another --report too; give each report its file")
        found.append((name, path))
    return found

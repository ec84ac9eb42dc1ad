"""``judge --format csv``: one row per operating point (tidy), the JSON document's quantities
as columns, each headed by its name and SI unit."""

from __future__ import annotations

from hydrocreep.gate.results import JudgeReport
from hydrocreep.report.json_report import judge_document
from hydrocreep.report.tidy import tidy_csv

__all__ = ["render_csv"]


def render_csv(report: JudgeReport, units: str = "si") -> str:
    """The points of :func:`~hydrocreep.report.json_report.judge_document` as CSV: its scalar
    keys (and those of ``verdicts`` and ``margins`` as ``margins.linear``) as columns, in the unit
    system ``units`` (:mod:`hydrocreep.report.unit_systems`);
    the files that could not be read are on stderr, as with every format.

    Parameters
    ----------
    report
        JudgeReport, the run
    units
        the unit system, ``si``, ``engineering`` or ``imperial``

    Returns
    -------
    text : str
        the CSV table, one row a point
    """
    document = judge_document(report)
    return tidy_csv(document["points"], document["units"], units)

"""The verification suite shipped in the package (``hydrocreep verify``): cases that check the
installed code against values computed independently inside each case, with their sources and
tolerances. The layer stands above the gate (a case may judge a spec) and below the reports."""

from __future__ import annotations

from collections.abc import Iterable

from hydrocreep.verification.case import Case, CaseResult, Check, Tolerance, run_case, run_cases

__all__ = ["Case", "CaseResult", "Check", "Tolerance", "run_case", "run_cases", "select_cases"]


def select_cases(names: Iterable[str]) -> list[Case]:
    """The cases named (in the suite's order), or every case when none is named; an unknown name
    is an :class:`~hydrocreep.errors.InputError` that lists the known ones.

    Parameters
    ----------
    names
        the cases' names; none: every case

    Returns
    -------
    cases : list[Case]
        list of Case, in the suite's order
    """
    from hydrocreep.errors import InputError
    from hydrocreep.verification.cases import CASES

    wanted = list(names)
    known = {case.name for case in CASES}
    unknown = [name for name in wanted if name not in known]
    if unknown:
        raise InputError(f"--case: no verification case {', '.join(map(repr, unknown))}; the cases are "
                         f"{', '.join(case.name for case in CASES)}")
    return [case for case in CASES if not wanted or case.name in wanted]

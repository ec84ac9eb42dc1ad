"""A verification case and its run: a check of the installed code against a value computed
independently inside the case (mpmath, a textbook closed form, scipy's solve_ivp), with the
case's source and tolerance.

A case is data (:class:`Case`): its ``run`` returns the quantities it compares
(:class:`Check`), each an expected value and the value the code under test gives. The cases
themselves are in :mod:`hydrocreep.verification.cases`, one entry each.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

__all__ = ["Case", "CaseResult", "Check", "Tolerance", "run_case", "run_cases"]


@dataclass(frozen=True)
class Tolerance:
    """How close a value must be to the expected one: ``|got - expected| <= absolute +
    relative |expected|`` (numbers), or equal (text); ``why`` says where the bound comes from."""

    relative: float = 0.0
    absolute: float = 0.0
    why: str = ""

    def accepts(self, expected: float | str, got: float | str) -> bool:
        """Whether ``got`` is within the tolerance of ``expected`` (a text, or a value that is not finite: equal).

        Parameters
        ----------
        expected
            the independent value, in the check's SI unit, or a text
        got
            the code's value, likewise

        Returns
        -------
        accepts : bool
            bool
        """
        if isinstance(expected, str) or isinstance(got, str):
            return expected == got
        if not (math.isfinite(expected) and math.isfinite(got)):
            return expected == got
        return abs(got - expected) <= self.absolute + self.relative * abs(expected)

    @property
    def text(self) -> str:
        """The bound as a person reads it: ``rel 1e-09``, ``abs 1e-06``, ``equal``."""
        parts = [f"rel {self.relative:.0e}"] if self.relative else []
        parts += [f"abs {self.absolute:.0e}"] if self.absolute else []
        return " + ".join(parts) if parts else "equal"


@dataclass(frozen=True)
class Check:
    """One quantity a case compares: its label, the independent value, the code's value, their
    SI unit (``1``: dimensionless; empty for a text such as a verdict), and the tolerance when it
    is not the case's own."""

    label: str
    expected: float | str
    got: float | str
    unit: str = "1"
    tolerance: Tolerance | None = None


@dataclass(frozen=True)
class Case:
    """One verification case: ``name`` (an identifier), what it verifies (``title``), where the
    expected values come from (``source``), the default ``tolerance``, and ``run``, which computes
    the expected values independently and the code's values, and returns them as checks."""

    name: str
    title: str
    source: str
    tolerance: Tolerance
    run: Callable[[], Sequence[Check]]


@dataclass(frozen=True)
class CaseResult:
    """A case's checks and whether each is within its tolerance; ``error`` when the case could
    not run (a failure too)."""

    case: Case
    checks: tuple[Check, ...] = ()
    within: tuple[bool, ...] = ()
    error: str = ""

    @property
    def passed(self) -> bool:
        """Whether the case ran, made checks, and every check is within its tolerance."""
        return not self.error and bool(self.checks) and all(self.within)

    def tolerance_of(self, check: Check) -> Tolerance:
        """The tolerance a check is held to: its own, else the case's.

        Parameters
        ----------
        check
            Check, one of the case's

        Returns
        -------
        tolerance : Tolerance
            Tolerance
        """
        return check.tolerance if check.tolerance is not None else self.case.tolerance


def run_case(case: Case) -> CaseResult:
    """Run one case; any exception it raises is its failure, with the message.

    Parameters
    ----------
    case
        Case, the case to run

    Returns
    -------
    result : CaseResult
        its checks, or the message of its failure
    """
    try:
        checks = tuple(case.run())
    except Exception as error:  # a case that cannot run fails; the suite goes on with the others
        return CaseResult(case, error=f"{type(error).__name__}: {error}")
    tolerances = [check.tolerance if check.tolerance is not None else case.tolerance for check in checks]
    within = tuple(t.accepts(c.expected, c.got) for t, c in zip(tolerances, checks))
    return CaseResult(case, checks, within)


def run_cases(cases: Sequence[Case]) -> list[CaseResult]:
    """Run the cases in order.

    Parameters
    ----------
    cases
        the cases

    Returns
    -------
    results : list[CaseResult]
        list of CaseResult, in order
    """
    return [run_case(case) for case in cases]

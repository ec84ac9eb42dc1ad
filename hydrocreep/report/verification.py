"""The verification suite's reports: the table (case | source | expected | got | tolerance |
result), its JSON document, its JUnit XML, the list of the cases, and the verification manual
(docs/verification.md) written from the cases."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import Any

from hydrocreep.verification.case import Case, CaseResult, Check, Tolerance

__all__ = ["case_list_table", "manual_markdown", "render_verification_json", "render_verification_junit",
           "verification_summary", "verification_table"]


def _value(value: float | str, unit: str) -> str:
    if isinstance(value, str):
        return value
    text = f"{value:.12g}"
    return f"{text} {unit}" if unit not in ("", "1") else text


def _rows(result: CaseResult) -> list[tuple[str, str, str, str, str, str]]:
    """One row per check (the case's name and source on its first), or one for a case that
    could not run."""
    case = result.case
    if result.error:
        return [(case.name, case.source, "", result.error, case.tolerance.text, "ERROR")]
    rows = []
    for k, (check, within) in enumerate(zip(result.checks, result.within)):
        rows.append((f"{case.name}: {check.label}" if k == 0 else f"  {check.label}", case.source if k == 0 else "",
                     _value(check.expected, check.unit), _value(check.got, check.unit),
                     _tolerance_text(result, check), "pass" if within else "FAIL"))
    return rows


def _tolerance_text(result: CaseResult, check: Check) -> str:
    """The tolerance of a check as the table shows it: ``equal`` for a text (a verdict)."""
    return "equal" if isinstance(check.expected, str) else result.tolerance_of(check).text


def verification_table(results: Sequence[CaseResult]) -> Any:
    """The rich table of the run, one row per check.

    Parameters
    ----------
    results
        the cases' results

    Returns
    -------
    table : Any
        a rich Table
    """
    from rich.table import Table

    table = Table(title="hydrocreep verify", title_justify="left")
    for column in ("case", "source", "expected", "got", "tolerance", "result"):
        table.add_column(column, overflow="fold")
    for result in results:
        for row in _rows(result):
            table.add_row(*row)
    return table


def verification_summary(results: Sequence[CaseResult]) -> str:
    """The run's last line: how many cases passed, and which failed.

    Parameters
    ----------
    results
        the cases' results

    Returns
    -------
    text : str
        the line
    """
    failed = [r.case.name for r in results if not r.passed]
    line = f"{len(results)} case(s): {len(results) - len(failed)} passed, {len(failed)} failed"
    return line + (f": {', '.join(failed)}" if failed else "")


def case_list_table(cases: Sequence[Case]) -> Any:
    """``verify --list``: each case's name, what it verifies and its source.

    Parameters
    ----------
    cases
        the cases

    Returns
    -------
    table : Any
        a rich Table
    """
    from rich.table import Table

    table = Table(title="hydrocreep verification cases", title_justify="left")
    for column in ("case", "verifies", "source", "tolerance"):
        table.add_column(column, overflow="fold")
    for case in cases:
        table.add_row(case.name, case.title, case.source, _tolerance_sentence(case.tolerance))
    return table


def _tolerance_sentence(tolerance: Tolerance) -> str:
    return f"{tolerance.text}: {tolerance.why}" if tolerance.why else tolerance.text


def _number(value: float | str) -> float | str | None:
    """A value as JSON carries it: a text as it is, a number (null where not finite)."""
    if isinstance(value, str):
        return value
    return value if value == value and abs(value) != float("inf") else None


def _check_document(result: CaseResult, check: Check, within: bool) -> dict[str, Any]:
    tolerance = result.tolerance_of(check)
    return {"label": check.label, "unit": check.unit, "expected": _number(check.expected),
            "got": _number(check.got), "relative_tolerance": tolerance.relative,
            "absolute_tolerance": tolerance.absolute, "passed": within}


def render_verification_json(results: Sequence[CaseResult]) -> str:
    """The run as hydrocreep's JSON document (command ``verify``): every case, its checks and
    whether each is within its tolerance (the schema: ``$defs/verify`` of the output schema).
    No times: the same code gives the same document.

    Parameters
    ----------
    results
        the cases' results

    Returns
    -------
    text : str
        the JSON document, SI, with a final newline
    """
    from hydrocreep.report.envelope import render_envelope

    passed = all(r.passed for r in results)
    cases = [{"name": r.case.name, "title": r.case.title, "source": r.case.source,
              "tolerance_reason": r.case.tolerance.why, "passed": r.passed, "error": r.error or None,
              "checks": [_check_document(r, c, w) for c, w in zip(r.checks, r.within)]}
             for r in results]
    # expected, got and absolute_tolerance stand beside each check's own "unit"
    return render_envelope("verify", {"relative_tolerance": "1"},
                           {"passed": passed, "exit_code": 0 if passed else 1, "cases": cases})


def render_verification_junit(results: Sequence[CaseResult]) -> str:
    """The run as JUnit XML: one test case per verification case, a failure naming each check
    outside its tolerance, an error for a case that could not run.

    Parameters
    ----------
    results
        the cases' results

    Returns
    -------
    text : str
        the JUnit XML
    """
    failures = sum(1 for r in results if not r.passed and not r.error)
    errors = sum(1 for r in results if r.error)
    root = ET.Element("testsuites", name="hydrocreep verify", tests=str(len(results)), failures=str(failures),
                      errors=str(errors))
    suite = ET.SubElement(root, "testsuite", name="hydrocreep verify", tests=str(len(results)),
                          failures=str(failures), errors=str(errors))
    for result in results:
        case = ET.SubElement(suite, "testcase", name=result.case.name, classname="hydrocreep.verification")
        rows = "\n".join(" | ".join(row) for row in _rows(result))
        if result.error:
            ET.SubElement(case, "error", type="case-error", message=result.error).text = rows
        elif not result.passed:
            outside = [c.label for c, w in zip(result.checks, result.within) if not w]
            ET.SubElement(case, "failure", type="outside-tolerance",
                          message=f"outside the tolerance: {', '.join(outside)}").text = rows
        ET.SubElement(case, "system-out").text = f"source: {result.case.source}\n{rows}"
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


_MANUAL_HEAD = """# Verification manual

`hydrocreep verify` runs these cases on the installed code and prints, for every quantity a case
compares, the case, the source of the expected value, the expected value, the value hydrocreep
gives, the tolerance and the result; it exits with 1 when any is outside its tolerance (or a case
cannot run), and CI runs it after the tests. `--format json` writes the run as a JSON document
(command `verify` in the shipped output schema), `--format junit` as JUnit XML, `--list` lists
the cases, `--case NAME` runs one (repeatable).

Every expected value is computed inside its case, independently of the code under test: the
paper's equations written out again by hand, mpmath, a textbook closed form, or an integration
with scipy's `solve_ivp`. The cases are the entries of `CASES` in
`hydrocreep/verification/cases.py`: adding a case is one entry there, and this page is generated
from them (`python -c "from hydrocreep.report.verification import manual_markdown as m; print(m(), end='')"`;
a test keeps the two equal).

"""



def _cell(text: str) -> str:
    """Text in a Markdown table's cell: a bar would end the cell."""
    return text.replace("|", "\\|")


def _prose(doc: str | None) -> str | None:
    """A docstring's prose: the text before its first numpydoc section (a heading underlined by
    dashes), which is for the reader of the code, not of the manual."""
    if doc is None:
        return None
    lines = doc.splitlines()
    for k in range(len(lines) - 1):
        if lines[k].strip() and set(lines[k + 1].strip()) == {"-"} and len(lines[k + 1].strip()) >= 3:
            return "\n".join(lines[:k]).strip()
    return doc


def manual_markdown() -> str:
    """docs/verification.md: the manual's introduction, then each case with what it verifies,
    its source, its tolerance and how its expected values are computed (its docstring).

    Returns
    -------
    text : str
        the Markdown of docs/verification.md
    """
    import inspect

    from hydrocreep.verification.cases import CASES

    parts = [_MANUAL_HEAD, "| case | verifies | source | tolerance |\n|---|---|---|---|\n"]
    parts.append("".join(f"| `{c.name}` | {_cell(c.title)} | {_cell(c.source)} | {_cell(_tolerance_sentence(c.tolerance))} |\n"
                         for c in CASES))
    for case in CASES:
        doc = _prose(inspect.getdoc(case.run))
        parts.append(f"\n## `{case.name}`\n\n{case.title[0].upper()}{case.title[1:]}.\n\n"
                     f"- **Source:** {case.source}.\n- **Tolerance:** {_tolerance_sentence(case.tolerance)}.\n"
                     + (f"\n{' '.join(doc.split())}\n" if doc else ""))
    return "".join(parts)

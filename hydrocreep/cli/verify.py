"""``hydrocreep verify``: the verification suite run on the installed code."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
from typing import Annotated

import typer

from hydrocreep.cli.base import _command
from hydrocreep.cli.options import _check_outputs, _emit, _emit_renderables, _format_option, _output_option

VERIFY_FORMATS = ("text", "json", "junit")


@_command()
def verify(
    list_cases: Annotated[bool, typer.Option("--list", help="List the cases, their sources and tolerances; "
                                             "run none.")] = False,
    case: Annotated[list[str] | None, typer.Option("--case", metavar="NAME", help="Run only this case "
                                                   "(repeatable; default: every case).", show_default=False)] = None,
    output_format: Annotated[str, _format_option(VERIFY_FORMATS, "text: the table; json: one JSON document (SI); "
                                                 "junit: JUnit XML, a test case per verification case.")] = "text",
    output: Annotated[str | None, _output_option()] = None,
) -> None:
    """Run the verification suite on the installed code: each case's expected values, computed
    independently, against hydrocreep's.

    Exit code 0 when every case is within its tolerance, 1 when any is not (or cannot run), 2
    for a usage error (an unknown case).

    \f
    Parameters
    ----------
    list_cases
        ``--list``, whether the cases are listed and none is run
    case
        ``--case``, the cases to run (default: every case)
    output_format
        ``--format``, ``text``, ``json`` (SI) or ``junit``
    output
        ``--output``, the file the report is written to ('-': standard output)
    """
    from hydrocreep.report.verification import (
        case_list_table,
        render_verification_json,
        render_verification_junit,
        verification_summary,
        verification_table,
    )
    from hydrocreep.verification import run_cases, select_cases

    chosen = select_cases(case or ())
    if output is not None:
        _check_outputs(set(), output=output)
    if list_cases:
        _emit_renderables([case_list_table(chosen)], output)
        return
    results = run_cases(chosen)
    if output_format == "json":
        _emit(render_verification_json(results), output)
    elif output_format == "junit":
        _emit(render_verification_junit(results), output)
    else:
        _emit_renderables([verification_table(results), verification_summary(results)], output)
    if not all(result.passed for result in results):
        raise typer.Exit(1)

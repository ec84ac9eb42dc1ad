"""``hydrocreep breakaway``: the static friction T_s from rig runs' port pressures before start."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
import os
from typing import Annotated

import typer

from hydrocreep.cli.base import _command
from hydrocreep.cli.options import (
    SUMMARY_FORMATS,
    _destinations,
    _emit,
    _emit_renderables,
    _format_option,
    _load,
    _output_option,
    _spec_argument,
)


@_command()
def breakaway(
    spec: Annotated[str, _spec_argument()],
    runs: Annotated[list[str], typer.Argument(metavar="RUN.csv", help="Start-ups recorded from rest with the "
                                              "port pressures (P_A, P_B, optionally P_T columns).",
                                              show_default=False)],
    point: Annotated[str | None, typer.Option(metavar="NAME", help="Operating point of the runs (default: "
                                              "the spec's first).")] = None,
    write: Annotated[str | None, typer.Option(metavar="FITTED.yaml", help="Write the spec with T_s set to the "
                                              "mean, commented with where it came from.")] = None,
    output_format: Annotated[str, _format_option(SUMMARY_FORMATS, "text or json (SI).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing FITTED.yaml.")] = False,
) -> None:
    """Measure the static friction T_s from the port pressures just before each run's start
    (the paper's Sec. III.C.1), averaged over the runs with its spread.

    \f
    Parameters
    ----------
    spec
        SPEC, the design spec ('-': standard input)
    runs
        RUN.csv, start-ups recorded from rest with the port pressures P_A, P_B (and P_T), [Pa] or their columns' units
    point
        ``--point``, the operating point of the runs (default: the spec's first)
    write
        ``--write``, the file to write the spec to with T_s [N*m] set to the mean
    output_format
        ``--format``, ``text`` or ``json`` (SI: T_s in [N*m])
    output
        ``--output``, the file the report is written to ('-': standard output)
    force
        ``--force``, whether an existing ``--write`` file is replaced
    """
    import datetime

    from hydrocreep.errors import InputError
    from hydrocreep.gate.fitted_spec import fitted_spec_problems
    from hydrocreep.report.breakaway import breakaway_renderables, render_breakaway_json
    from hydrocreep.report.outputs import check_outputs
    from hydrocreep.studies.breakaway import breakaway_spec_text, estimate_breakaway

    loaded = _load(spec)
    check_outputs(_destinations(output, write=write), loaded.files | set(runs), force=force, new_only={"--write"})
    estimate = estimate_breakaway(loaded.spec, runs, point)
    if write is not None:
        from hydrocreep.specfile.yaml_source import read_text

        text = breakaway_spec_text(read_text(loaded.path), estimate, [os.path.basename(r) for r in runs],
                                   datetime.date.today().isoformat())
        refused = fitted_spec_problems(text, loaded.path)
        if refused:
            raise InputError(f"--write: the spec would not be judged, so it is not written: {'; '.join(refused)}")
        _emit(text, write, "--write")
    if output_format == "json":
        _emit(render_breakaway_json(estimate), output)
    else:
        _emit_renderables(breakaway_renderables(estimate), output)

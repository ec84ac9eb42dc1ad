"""``hydrocreep fit``: unknown coefficients fitted to start-ups measured on a rig."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
import os
from pathlib import Path
from typing import Annotated

import typer

from hydrocreep.cli.base import _command
from hydrocreep.cli.options import (
    SUMMARY_FORMATS,
    _breakaway_option,
    _check_plot,
    _choice,
    _destinations,
    _emit,
    _emit_renderables,
    _format_option,
    _json_to_stdout,
    _load,
    _output_option,
    _progress,
    _spec_argument,
    _units_option,
    _working,
    _written,
)
from hydrocreep.model.modes import CAVITATION_MODES


@_command()
def fit(
    spec: Annotated[str, _spec_argument()],
    params: Annotated[str, typer.Option(metavar="LIST", help="Fields to fit, comma-separated: dotted spec paths "
                                        "or the paper's symbols T_s, T_c, C_f, C_s, C_d, J, V0.")],
    runs: Annotated[list[str] | None, typer.Argument(metavar="RUN.csv", help="Start-ups measured on the rig.",
                                                        show_default=False)] = None,
    point: Annotated[str | None, typer.Option(metavar="NAME", help="Operating point of the runs (default: "
                                                 "the spec's first).")] = None,
    breakaway_time: Annotated[
        str | None, typer.Option(metavar="TIME|auto", help="Breakaway on the runs' time axes (default: t = 0).")
    ] = None,
    cavitation: Annotated[
        str | None, typer.Option(metavar="[" + "|".join(CAVITATION_MODES) + "]",
                                    callback=_choice("--cavitation", CAVITATION_MODES),
                                    help="As in simulate (default: the spec's load.cavitation).")
    ] = None,
    loss: Annotated[
        str, typer.Option(metavar="[linear|soft_l1|huber|cauchy]",
                          callback=_choice("--loss", ("linear", "soft_l1", "huber", "cauchy")),
                          help="Loss of the least squares (robust ones resist outlying samples).")
    ] = "linear",
    run_list: Annotated[str | None, typer.Option("--runs", metavar="RUNS.yaml", help="Runs with their points: "
                                                    "runs: [{file: a.csv, point: low-flow, breakaway_time: auto}].")] = None,
    write: Annotated[str | None, typer.Option(metavar="FITTED.yaml", help="Write the spec with the fitted values, "
                                                 "each commented with where it came from.")] = None,
    output_format: Annotated[str, _format_option(SUMMARY_FORMATS, "text or json (SI).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing FITTED.yaml.")] = False,
    units: Annotated[str | None, _units_option("the text (the coefficients are SI unless named)")] = None,
    plot: Annotated[Path | None, typer.Option(metavar="FILE", help="Also plot each run's measured speed against "
                                                 "the fitted model's (.png, .svg, .pdf).")] = None,
) -> None:
    """Fit unknown coefficients to start-ups measured on the rig, with their uncertainty.

    \f
    Parameters
    ----------
    spec
        SPEC, the design spec ('-': standard input)
    params
        ``--params``, the fields to fit: dotted spec paths or the paper's symbols (T_s, T_c, C_f, C_s, C_d, J, V0)
    runs
        RUN.csv, start-ups measured on the rig (time, speed and pressures, each column with its unit)
    point
        ``--point``, the operating point of the runs (default: the spec's first)
    breakaway_time
        ``--breakaway-time``, the breakaway on the runs' time axes, a time with its unit ('50 ms'), or ``auto``
    cavitation
        ``--cavitation``, the load's cavitation model (default: the spec's ``load.cavitation``)
    loss
        ``--loss``, the least squares' loss: ``linear``, ``soft_l1``, ``huber`` or ``cauchy``
    run_list
        ``--runs``, a YAML file of the runs with their points and breakaway times
    write
        ``--write``, the file to write the spec to with the fitted values (in the spec's units)
    output_format
        ``--format``, ``text`` or ``json`` (SI)
    output
        ``--output``, the file the report is written to ('-': standard output)
    force
        ``--force``, whether an existing ``--write`` file is replaced
    units
        ``--units``, the unit system of the text: ``si``, ``engineering`` or ``imperial``
    plot
        ``--plot``, the file each run's measured speed against the fitted model's is plotted to, [rpm]
    """
    import datetime

    from hydrocreep.errors import InputError
    from hydrocreep.gate.fitted_spec import fitted_spec_problems
    from hydrocreep.gate.project_config import chosen_units
    from hydrocreep.report.outputs import check_outputs
    from hydrocreep.report.rig import fit_renderables, render_fit_json
    from hydrocreep.studies.fit import fit_runs, fitted_spec_text
    from hydrocreep.studies.rig import read_run, read_run_list

    _check_plot(plot)
    loaded = _load(spec)
    chosen = point if point is not None else loaded.spec.operating_points[0].name
    default_breakaway = _breakaway_option(breakaway_time)
    listed = [(path, chosen, default_breakaway) for path in runs or []]
    if run_list is not None:
        listed += [(path, named or chosen, when if when is not None else default_breakaway)
                   for path, named, when in read_run_list(run_list)]
    if not listed:
        raise InputError("name the runs: RUN.csv ... or --runs RUNS.yaml")
    units, config = chosen_units([spec], units)
    files = {path for path, _, _ in listed} | ({run_list} if run_list else set()) | ({config} if config else set())
    check_outputs(_destinations(output, write=write, plot=plot), loaded.files | files, force=force,
                  new_only={"--write"})
    measured = [read_run(path, named, when) for path, named, when in listed]
    names = [name for name in params.split(",") if name.strip()]
    # an instant detected from the speed is fitted with the coefficients, so that it biases none
    what = f"fitting {', '.join(names)} to {len(measured)} run(s)"
    spinner = _working(what)
    with spinner, _progress(what, "evaluations", not _json_to_stdout(output_format, output), spinner,
                            at_most=True) as progress:
        result = fit_runs(loaded.spec, measured, names, cavitation=cavitation, loss=loss,
                          fit_breakaway=any(when == "auto" for _, _, when in listed), progress=progress)
    if write is not None:  # the file asked for first: a reader of the report that stops early loses nothing
        from hydrocreep.specfile.yaml_source import read_text

        text = fitted_spec_text(read_text(loaded.path), result, [os.path.basename(r) for r, _, _ in listed],
                                datetime.date.today().isoformat())
        refused = fitted_spec_problems(text, loaded.path)
        if refused:
            raise InputError(f"--write: the fitted spec would not be judged, so it is not written: {'; '.join(refused)}")
        _emit(text, write, "--write")
    if output_format == "json":
        _emit(render_fit_json(result), output)
    else:
        from hydrocreep.report.unit_systems import using

        with using(units):
            _emit_renderables(fit_renderables(result, units), output)
    if plot is not None:
        from hydrocreep.report.plots import plot_fit

        plot_fit(result, measured, loaded.spec.name, plot)
        _written(plot)

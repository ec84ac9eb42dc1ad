"""``hydrocreep sweep``: one or two spec fields swept, and where the verdict changes."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
from pathlib import Path
from typing import Annotated

import typer

from hydrocreep.cli.base import _command, _supply_note
from hydrocreep.cli.options import (
    TABLE_FORMATS,
    _check_outputs,
    _check_plot,
    _cluster,
    _emit,
    _emit_renderables,
    _fidelity_option,
    _format_option,
    _json_to_stdout,
    _load,
    _output_option,
    _progress,
    _report_on_stderr,
    _scheduler_option,
    _spec_argument,
    _units_option,
    _workers_option,
    _written,
)


@_command()
def sweep(
    spec: Annotated[str, _spec_argument()],
    param: Annotated[str, typer.Option(metavar="FIELD", help="Dotted spec field to sweep, e.g. "
                                       "transformer.rotor_inertia or load_flow.")],
    value_range: Annotated[
        str | None, typer.Option("--range", metavar="A..B", help="'A..B UNIT' or 'A UNIT..B UNIT', e.g. "
                                    "'1e-4..1 kg*m^2'.")
    ] = None,
    values: Annotated[str | None, typer.Option(metavar="LIST", help="Explicit values instead of a range: "
                                                  "'a, b, c'.")] = None,
    points: Annotated[int | None, typer.Option(min=2, max=4_000_000, metavar="N",  # sweep.MAX_SWEEP_POINTS
                                               help="Values in the range, evenly spaced (default: the range at "
                                                    "round steps of its unit, at most 40 values); the grid holds at "
                                                    "most 200,000 points at nonlinear fidelity.",
                                               show_default=False)] = None,
    log: Annotated[bool, typer.Option("--log", help="Space the range logarithmically.")] = False,
    param2: Annotated[str | None, typer.Option(metavar="FIELD", help="A second field, for a 2-D map.")] = None,
    range2: Annotated[str | None, typer.Option(metavar="A..B", help="Range of the second field.")] = None,
    values2: Annotated[str | None, typer.Option(metavar="LIST", help="Values of the second field.")] = None,
    points2: Annotated[int, typer.Option(min=2, max=2_000_000, metavar="N",  # the grid's, over --points >= 2
                                         help="Values in the second range.")] = 50,
    log2: Annotated[bool, typer.Option("--log2", help="Space the second range logarithmically.")] = False,
    point: Annotated[str | None, typer.Option(metavar="NAME", help="Operating point to sweep at (default: "
                                                 "the first).")] = None,
    output_format: Annotated[str, _format_option(TABLE_FORMATS, "text, json (SI) or csv (SI unless --units).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    csv_file: Annotated[str | None, typer.Option("--csv", metavar="FILE", help="Also write every row as CSV "
                                                    "(SI unless --units) to FILE ('-': standard output).")] = None,
    plot: Annotated[Path | None, typer.Option(metavar="FILE", help="Plot Z and Z0 (1-D) or the creep map (2-D) "
                                                 "to .png, .svg or .pdf.")] = None,
    fidelity: Annotated[
        str | None, _fidelity_option("nonlinear: every grid point judged by the exact engine of its load, as "
                               "judge does (its margin k* and verdict gate, the boundaries are located on it, Z/Z0 "
                               "shown beside; a throttle load is swept on the closed form); linear: the paper's "
                               "closed form alone. piston is refused. [default: nonlinear, or the project config's]")
    ] = None,
    workers: Annotated[int | None, _workers_option("Assess the grid in blocks of rows")] = None,
    scheduler: Annotated[str | None, _scheduler_option()] = None,
    units: Annotated[str | None, _units_option("the table, sentences and CSV (CSV: SI unless named; the config's "
                                               "'units' key otherwise)")] = None,
) -> None:
    """Sweep one or two spec fields and show where the design starts or stops creeping.

    \f
    Parameters
    ----------
    spec
        SPEC, the design spec ('-': standard input)
    param
        ``--param``, the dotted spec field swept (``transformer.rotor_inertia``, ``load_flow``)
    value_range
        ``--range``, its range with its unit ('1e-4..1 kg*m^2')
    values
        ``--values``, its values with their unit, instead of a range
    points
        ``--points``, the values in the range (default: at round steps of its unit)
    log
        ``--log``, whether the range is spaced logarithmically
    param2, range2, values2, points2, log2
        the same of a second field, for a 2-D map
    point
        ``--point``, the operating point swept at (default: the first)
    output_format
        ``--format``, ``text``, ``json`` (SI) or ``csv`` (SI unless ``--units``)
    output
        ``--output``, the file the report is written to ('-': standard output)
    csv_file
        ``--csv``, the file every row is written to as CSV ('-': standard output)
    plot
        ``--plot``, the file Z and Z0 [-] (1-D) or the creep map (2-D) are plotted to
    fidelity
        ``--fidelity``, ``nonlinear`` (the exact engine, as judge) or ``linear`` (the closed form)
    workers
        ``--workers``, the workers of a local Dask cluster
    scheduler
        ``--scheduler``, the address of a running Dask scheduler
    units
        ``--units``, the unit system of the table, sentences and CSV: ``si``, ``engineering`` or ``imperial``
    """
    from hydrocreep.gate.fidelity_choice import chosen_fidelity
    from hydrocreep.gate.project_config import chosen_units
    from hydrocreep.report.sweep import iter_sweep_csv, render_sweep_json, sweep_renderables
    from hydrocreep.report.unit_systems import using
    from hydrocreep.studies.fidelities import study_fidelity
    from hydrocreep.studies.sweep import axes_from_text, run_sweep

    _check_plot(plot)
    loaded = _load(spec)
    units, config = chosen_units([spec], units)
    on_stderr = _report_on_stderr(output, output_format, csv_file)
    _check_outputs(loaded.files | ({config} if config else set()), csv=csv_file, plot=plot, output=output,
                   report_on_stderr=on_stderr)
    axes = axes_from_text(param, value_range, values, points, log, param2, range2, values2, points2, log2)
    chosen = study_fidelity(chosen_fidelity([spec], fidelity), "sweep")
    with _cluster(workers, scheduler) as map_chunks, \
            _progress(f"sweeping ({chosen} fidelity)", "points", not _json_to_stdout(output_format, output)) as progress:
        result = run_sweep(loaded.spec, axes, point=point, map_chunks=map_chunks, progress=progress, fidelity=chosen)
    _supply_note(loaded.spec, "sweep", units)
    if csv_file is not None:
        _emit(iter_sweep_csv(result, units or "si"), csv_file, "--csv")
    if output_format == "json":
        _emit(render_sweep_json(result), output)
    elif output_format == "csv":
        _emit(iter_sweep_csv(result, units or "si"), output)
    else:
        with using(units):
            _emit_renderables(sweep_renderables(result), output, on_stderr)
    if plot is not None:
        from hydrocreep.report.plots import plot_creep_map, plot_sweep

        with using(units):   # the plot's axes and labels in the units of the text
            (plot_sweep if len(axes) == 1 else plot_creep_map)(result, plot)
        _written(plot)

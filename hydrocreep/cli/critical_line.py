"""``hydrocreep critical-line``: the critical line Z0(zeta) of the paper's Figure 8."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
from pathlib import Path
from typing import Annotated

import typer

from hydrocreep.cli.base import _command
from hydrocreep.cli.options import (
    _ZETA_MAX_CHECK,
    _ZETA_MIN_CHECK,
    _ZETA_RANGE,
    TABLE_FORMATS,
    _check_outputs,
    _check_plot,
    _emit,
    _emit_renderables,
    _format_option,
    _load,
    _output_option,
    _written,
)


@_command("critical-line")
def critical_line(
    zeta_min: Annotated[float, typer.Option(metavar="ZETA", callback=_ZETA_MIN_CHECK,
                                            help=f"Smallest damping ratio.  {_ZETA_RANGE}")] = 1e-3,
    zeta_max: Annotated[float, typer.Option(metavar="ZETA", callback=_ZETA_MAX_CHECK,
                                            help=f"Largest damping ratio.  {_ZETA_RANGE}")] = 0.99,
    points: Annotated[int, typer.Option(min=2, max=1_000_000, metavar="N", help="Rows of the table.")] = 25,
    linear: Annotated[bool, typer.Option("--linear", help="Space zeta linearly (default: logarithmically).")] = False,
    spec: Annotated[str | None, typer.Option(metavar="SPEC", help="Mark the operating points of this design "
                                                "('-': standard input).")] = None,
    output_format: Annotated[str, _format_option(TABLE_FORMATS, "text, json or csv.")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    plot: Annotated[Path | None, typer.Option(metavar="FILE", help="Plot the diagram to .png, .svg or .pdf.")] = None,
) -> None:
    """The critical line Z0(zeta) of the paper's Figure 8: below it the rotor creeps.

    \f
    Parameters
    ----------
    zeta_min, zeta_max
        ``--zeta-min``, ``--zeta-max``, the span of the damping ratio zeta (Eq. 16), [-], in (0, 1)
    points
        ``--points``, the rows of the table
    linear
        ``--linear``, whether zeta is spaced linearly (else logarithmically)
    spec
        ``--spec``, a design whose operating points are marked ('-': standard input)
    output_format
        ``--format``, ``text``, ``json`` or ``csv`` (zeta and Z0 dimensionless, [-])
    output
        ``--output``, the file the report is written to ('-': standard output)
    plot
        ``--plot``, the file the diagram is plotted to (.png, .svg, .pdf)
    """
    from hydrocreep.errors import InputError
    from hydrocreep.model.creep import critical_line as critical_line_table
    from hydrocreep.report.critical_line import (
        critical_line_renderables,
        design_marks,
        render_critical_line_csv,
        render_critical_line_json,
    )

    if not zeta_min < zeta_max:
        raise InputError(f"--zeta-min {zeta_min:g} is not below --zeta-max {zeta_max:g}")
    _check_plot(plot)
    design = None
    if spec is not None:
        from hydrocreep.gate.judge import judge_loaded
        from hydrocreep.model.modes import Fidelity

        loaded = _load(spec)
        _check_outputs(loaded.files, plot=plot, output=output)
        design = judge_loaded(loaded, fidelity=Fidelity.LINEAR)   # the marks are the paper's (Z, zeta)
    else:
        _check_outputs(set(), plot=plot, output=output)
    line = critical_line_table(zeta_min, zeta_max, points, log=not linear)
    marks = design_marks(design) if design is not None else []
    if output_format == "json":
        _emit(render_critical_line_json(line.damping_ratio, line.creep_threshold, marks), output)
    elif output_format == "csv":
        _emit(render_critical_line_csv(line.damping_ratio, line.creep_threshold), output)
    else:
        _emit_renderables(critical_line_renderables(line.damping_ratio, line.creep_threshold, marks), output)
    if plot is not None:
        from hydrocreep.report.plots import plot_critical_line

        plot_critical_line(plot, design, zeta_min, zeta_max)
        _written(plot)

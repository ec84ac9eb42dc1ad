"""``hydrocreep uncertainty``: the creep probability of the units built to a spec's tolerances."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

if TYPE_CHECKING:
    from hydrocreep.specfile.loader import LoadedSpec

from hydrocreep.cli.base import _command, _supply_note
from hydrocreep.cli.options import (
    _check_outputs,
    _check_plot,
    _choice,
    _cluster,
    _emit,
    _emit_renderables,
    _format_option,
    _json_to_stdout,
    _load,
    _output_option,
    _progress,
    _scheduler_option,
    _spec_argument,
    _units_option,
    _workers_option,
    _written,
)
from hydrocreep.model.modes import DEFAULT_FIDELITY

UNCERTAINTY_FORMATS = ("text", "json")


def _uncertainty_curve(loaded: "LoadedSpec", param: str, value_range: str | None, values: str | None, points: int,
                       point: str | None, samples: int, seed: int, sampler: str, fidelity: str, workers: int | None,
                       scheduler: str | None, output_format: str, output: str | None, plot: Path | None) -> None:
    from hydrocreep.report.uncertainty import curve_renderables, render_curve_json
    from hydrocreep.studies.probability_curve import probability_curve
    from hydrocreep.studies.sweep import axis_from_text

    found = axis_from_text(param, value_range, values, points).values  # checked as the spec checks the field
    with _cluster(workers, scheduler) as map_chunks, \
            _progress(f"creep probability along {param}", "values", not _json_to_stdout(output_format, output)) as progress:
        curve = probability_curve(loaded, param, found, point=point, samples=samples, seed=seed, sampler=sampler,
                                  fidelity=fidelity, map_chunks=map_chunks, progress=progress)
    if output_format == "json":
        _emit(render_curve_json(curve, loaded.spec.name, loaded.path), output)
    else:
        _emit_renderables(curve_renderables(curve, loaded.spec.name, loaded.path), output)
    if plot is not None:
        from hydrocreep.report.plots import plot_probability_curve

        plot_probability_curve(curve, loaded.spec.name, plot, loaded.spec)
        _written(plot)


@_command()
def uncertainty(
    spec: Annotated[str, _spec_argument()],
    samples: Annotated[int, typer.Option(metavar="N", min=1, help="Units drawn from the tolerances (at most what "
                                         "fits in 512 MiB: 20,300,000 draws, fewer with lhs or a cluster).")] = 10_000,
    seed: Annotated[int, typer.Option(metavar="S", min=0, max=2**63 - 1,
                                      help="Seed of the draws: the same seed gives the same numbers.")] = 0,
    sampler: Annotated[str, typer.Option(metavar="[random|sobol|lhs]", callback=_choice("--sampler", ("random", "sobol", "lhs")),
                                         help="random: pseudo-random; sobol: scrambled Sobol' sequence; lhs: Latin "
                                         "hypercube.")] = "random",
    fidelity: Annotated[
        str, typer.Option("--fidelity", metavar="[linear|nonlinear|piston]",
                          callback=_choice("--fidelity", ("linear", "nonlinear", "piston")),
                          help="Judge each unit on the exact engine with the load's cavitation model "
                               "(nonlinear, the default: verdict, margin k* and lowest stable flow, the closed "
                               "form's beside them), by the closed form alone (linear, some 300x faster) or count "
                               "creep by the discrete pistons at the worst angle (piston).")
    ] = DEFAULT_FIDELITY.value,
    sensitivity: Annotated[bool, typer.Option("--sensitivity", help="Also rank the tolerances by their Sobol' "
                                              "indices of the margin.")] = False,
    sensitivity_samples: Annotated[int, typer.Option(metavar="N", min=64, max=65_536,
                                                     help="Base draws of the Sobol' indices (N (d+2) runs; "
                                                     "65,536 fit in memory with up to 9 tolerances).")] = 4_096,
    workers: Annotated[int | None, _workers_option("Judge the chunks of draws")] = None,
    scheduler: Annotated[str | None, _scheduler_option()] = None,
    param: Annotated[str | None, typer.Option(metavar="FIELD", help="Draw the creep probability against this "
                                                 "field (as sweep takes it, or temperature) instead.")] = None,
    value_range: Annotated[str | None, typer.Option("--range", metavar="A..B", help="With --param: its range.")] = None,
    values: Annotated[str | None, typer.Option(metavar="LIST", help="With --param: its values, 'a, b, c'.")] = None,
    points: Annotated[int, typer.Option(metavar="N", min=2, max=200,  # probability_curve.MAX_CURVE_VALUES
                                        help="With --range: values in it.")] = 11,
    point: Annotated[str | None, typer.Option(metavar="NAME", help="With --param: the operating point (default: "
                                                 "the first).")] = None,
    output_format: Annotated[str, _format_option(UNCERTAINTY_FORMATS, "text or json (SI).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    plot: Annotated[Path | None, typer.Option(metavar="FILE", help="Plot the Sobol' indices of each point, or "
                                                 "with --param the curve (.png, .svg, .pdf).")] = None,
    units: Annotated[str | None, _units_option("the text")] = None,
) -> None:
    """Creep probability of the units built to a spec with tolerances, per operating point.

    \f
    Parameters
    ----------
    spec
        SPEC, the design spec with ``tolerances:`` ('-': standard input)
    samples
        ``--samples``, the units drawn from the tolerances
    seed
        ``--seed``, the seed of the draws
    sampler
        ``--sampler``, ``random``, ``sobol`` or ``lhs``
    fidelity
        ``--fidelity``, what judges each unit: ``nonlinear`` (the exact engine), ``linear`` (the closed form) or ``piston``
    sensitivity
        ``--sensitivity``, whether the tolerances are ranked by their Sobol' indices of the margin, [-]
    sensitivity_samples
        ``--sensitivity-samples``, the base draws of the Sobol' indices
    workers
        ``--workers``, the workers of a local Dask cluster
    scheduler
        ``--scheduler``, the address of a running Dask scheduler
    param
        ``--param``, a field the creep probability is drawn against (as sweep takes it, or ``temperature``)
    value_range
        ``--range``, its range with its unit
    values
        ``--values``, its values with their unit
    points
        ``--points``, the values in the range
    point
        ``--point``, the operating point of the curve (default: the first)
    output_format
        ``--format``, ``text`` or ``json`` (SI)
    output
        ``--output``, the file the report is written to ('-': standard output)
    plot
        ``--plot``, the file the Sobol' indices, or the curve, are plotted to
    units
        ``--units``, the unit system of the text: ``si``, ``engineering`` or ``imperial``
    """
    import contextlib

    from hydrocreep.errors import InputError
    from hydrocreep.gate.project_config import chosen_units
    from hydrocreep.report.uncertainty import render_uncertainty_json, uncertainty_renderables
    from hydrocreep.studies.uncertainty import uncertainty as study_of

    _check_plot(plot)
    loaded = _load(spec)
    units, config = chosen_units([spec], units)
    _check_outputs(loaded.files | ({config} if config else set()), plot=plot, output=output)
    if param is not None:
        if sensitivity:
            raise InputError("--sensitivity is for a study of the points, not for a curve (--param)")
        _uncertainty_curve(loaded, param, value_range, values, points, point, samples, seed, sampler, fidelity,
                           workers, scheduler, output_format, output, plot)
        _supply_note(loaded.spec, "uncertainty", units)
        return
    if value_range is not None or values is not None or point is not None:
        raise InputError("--range, --values and --point go with --param")
    with contextlib.ExitStack() as stack:
        map_chunks = stack.enter_context(_cluster(workers, scheduler))
        what = "units drawn" + (", then Sobol' indices" if sensitivity or plot is not None else "")
        progress = stack.enter_context(_progress(what, "chunks", not _json_to_stdout(output_format, output)))
        study = study_of(loaded, samples=samples, seed=seed, sampler=sampler, fidelity=fidelity,
                         sensitivity=sensitivity or plot is not None, sensitivity_samples=sensitivity_samples,
                         map_chunks=map_chunks, progress=progress)
    _supply_note(loaded.spec, "uncertainty", units)
    if output_format == "json":
        _emit(render_uncertainty_json(study, loaded.path), output)
    else:
        from hydrocreep.report.unit_systems import using

        with using(units):
            _emit_renderables(uncertainty_renderables(study, loaded.path), output)
    if plot is not None:
        from hydrocreep.report.plots import plot_sensitivity

        plot_sensitivity(study, plot)
        _written(plot)

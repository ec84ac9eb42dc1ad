"""``hydrocreep nameplate``: the nameplate rating of a spec."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
import os
from pathlib import Path
from typing import Annotated

import typer

from hydrocreep.cli.base import _command, _supply_note
from hydrocreep.cli.options import (
    _CONFIDENCE_CHECK,
    _CONFIDENCE_RANGE,
    RATING_FORMATS,
    _check_outputs,
    _check_plot,
    _emit,
    _emit_renderables,
    _fidelity_option,
    _format_option,
    _json_to_stdout,
    _load,
    _output_option,
    _progress,
    _range_option,
    _spec_argument,
    _units_option,
    _working,
    _written,
)


@_command()
def nameplate(
    spec: Annotated[str, _spec_argument()],
    supply_pressure: Annotated[
        str | None, typer.Option(metavar="PRESSURE", help="Rated supply pressure: '10 MPa' or a range "
                                    "'8..21 MPa' (default: the spec's rating).")
    ] = None,
    swash_angle: Annotated[
        str | None, typer.Option(metavar="ANGLE", help="Rated swash angles: '30 deg' or a range '10..80 deg' "
                                    "(default: the spec's rating).")
    ] = None,
    temperature: Annotated[
        str | None, typer.Option(metavar="TEMPERATURE", help="Rated oil temperatures: '60 degC' or a range "
                                    "'20..80 degC' (default: the spec's rating, else its points), for a fluid whose "
                                    "viscosity follows temperature.")
    ] = None,
    rows: Annotated[int, typer.Option(min=2, max=500, metavar="N", help="Swash angles in the per-angle table.")] = 15,
    confidence: Annotated[float | None, typer.Option(metavar="C", callback=_CONFIDENCE_CHECK,
                                                        help="With tolerances: also rate the plate that this "
                                                        "fraction of the units built meets, such as 0.99.  "
                                                        f"{_CONFIDENCE_RANGE}")] = None,
    samples: Annotated[int, typer.Option(metavar="N", min=100, max=100_000, help="Units drawn for --confidence.")] = 2_000,
    seed: Annotated[int, typer.Option(metavar="S", min=0, help="Seed of the draws for --confidence.")] = 0,
    output_format: Annotated[str, _format_option(RATING_FORMATS, "text, json (SI), csv (SI, a row per swash angle) or markdown.")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    plot: Annotated[
        Path | None, typer.Option(metavar="FILE", help="Also plot omega_L and Q_BL against swash angle "
                                     "(.png, .svg, .pdf).")
    ] = None,
    fidelity: Annotated[
        str | None, _fidelity_option("nonlinear: the lowest stable speeds and flows of the exact engine's creep "
                               "boundary (the load's cavitation model; a throttle load keeps the closed form), the "
                               "paper's closed form reported beside; linear: the closed form (Eq. 35-36). piston is "
                               "refused. [default: nonlinear, or the project config's]")
    ] = None,
    date: Annotated[bool, typer.Option("--date", help="Date the plate: today, or the UTC day of "
                                       "SOURCE_DATE_EPOCH, which dates it when set even without --date (none "
                                       "otherwise, so the same spec gives the same plate).")] = False,
    units: Annotated[str | None, _units_option("the plate, tables, Markdown and CSV (CSV: SI unless named; the "
                                               "config's 'units' key otherwise)")] = None,
) -> None:
    """Nameplate rating: the worst lowest stable speed and flow over the rated range (Sec. IV.E).

    \f
    Parameters
    ----------
    spec
        SPEC, the design spec ('-': standard input)
    supply_pressure
        ``--supply-pressure``, the rated supply pressure P_A or its range, with its unit ('8..21 MPa')
    swash_angle
        ``--swash-angle``, the rated swash angle delta or its range, with its unit ('10..80 deg')
    temperature
        ``--temperature``, the rated oil temperature or its range, with its unit ('20..80 degC')
    rows
        ``--rows``, the swash angles of the per-angle table
    confidence
        ``--confidence``, the fraction of the units built the plate is rated for, [-], in [0.5, 1)
    samples
        ``--samples``, the units drawn for ``--confidence``
    seed
        ``--seed``, the seed of those draws
    output_format
        ``--format``, ``text``, ``json`` (SI), ``csv`` (SI unless ``--units``) or ``markdown``
    output
        ``--output``, the file the report is written to ('-': standard output)
    plot
        ``--plot``, the file omega_L [rpm] and Q_BL [L/min] against the swash angle are plotted to
    fidelity
        ``--fidelity``, ``nonlinear`` (the exact engine's creep boundary) or ``linear`` (Eq. 35-36)
    date
        ``--date``, whether the plate is dated
    units
        ``--units``, the unit system of the human formats: ``si``, ``engineering`` or ``imperial`` (JSON stays SI)
    """

    from hydrocreep.gate.fidelity_choice import chosen_fidelity
    from hydrocreep.gate.project_config import chosen_units
    from hydrocreep.report.nameplate import (
        plate_date,
        rating_renderables,
        render_rating_csv,
        render_rating_json,
        render_rating_markdown,
    )
    from hydrocreep.report.unit_systems import using
    from hydrocreep.studies.fidelities import study_fidelity
    from hydrocreep.studies.nameplate import nameplate_rating, rating_ranges

    _check_plot(plot)
    generated = plate_date(date, os.environ)
    loaded = _load(spec)
    units, config = chosen_units([spec], units)
    _check_outputs(loaded.files | ({config} if config else set()), plot=plot, output=output)
    P_range = _range_option(supply_pressure, "supply_pressure", "--supply-pressure") if supply_pressure else None
    delta_range = _range_option(swash_angle, "swash_angle", "--swash-angle") if swash_angle else None
    T_range = _range_option(temperature, "temperature", "--temperature") if temperature else None
    ranges = rating_ranges(loaded, P_range, delta_range, T_range)
    chosen = study_fidelity(chosen_fidelity([spec], fidelity))
    with _progress(f"rating ({chosen} fidelity)", "conditions", not _json_to_stdout(output_format, output)) as progress:
        rating = nameplate_rating(loaded, supply_pressure_range=ranges.supply_pressure,
                                  swash_angle_range=ranges.swash_angle, temperature_range=ranges.temperature, rows=rows,
                                  progress=progress, fidelity=chosen)
    if confidence is not None:
        import dataclasses

        from hydrocreep.studies.nameplate import confidence_rating

        with _working(f"rating {samples:,} units drawn from the tolerances"):
            rated = confidence_rating(loaded.spec, rating, ranges, confidence, samples, seed)
        rating = dataclasses.replace(rating, confidence=rated)
    _supply_note(loaded.spec, "nameplate", units)
    if output_format == "json":
        _emit(render_rating_json(rating, loaded.spec.name, generated), output)
    elif output_format == "csv":
        _emit(render_rating_csv(rating, loaded.spec.name, generated, units or "si"), output)
    elif output_format == "markdown":
        with using(units):
            _emit(render_rating_markdown(rating, loaded.spec.name, generated), output)
    else:
        with using(units):
            _emit_renderables(rating_renderables(rating, loaded.spec.name, generated, ranges.from_points), output)
    if plot is not None:
        from hydrocreep.report.plots import plot_rating

        with using(units):   # the plot's axes and labels in the units of the plate
            plot_rating(rating, loaded.spec.name, plot)
        _written(plot)

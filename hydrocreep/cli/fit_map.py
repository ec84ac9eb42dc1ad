"""``hydrocreep fit-map``: the loss coefficients fitted to steady-state maps of the machine."""

# No ``from __future__ import annotations`` here (see hydrocreep/cli/fit.py).
from typing import Annotated

import typer

from hydrocreep.cli.base import _command
from hydrocreep.cli.options import (
    SUMMARY_FORMATS,
    _destinations,
    _emit,
    _emit_renderables,
    _format_option,
    _json_to_stdout,
    _load,
    _output_option,
    _progress,
    _spec_argument,
)
from hydrocreep.studies.reading_uncertainty import DEFAULT_UNCERTAINTY


@_command("fit-map")
def fit_map(
    spec: Annotated[str, _spec_argument()],
    maps: Annotated[list[str], typer.Argument(metavar="MAP.csv", help="Steady states measured on a test bench, "
                                              "one row each.", show_default=False)],
    params: Annotated[str, typer.Option(metavar="LIST", help="Coefficients to fit, comma-separated: C_s, C_d, C_f "
                                        "or their dotted spec paths.")] = "C_s,C_d,C_f",
    uncertainty: Annotated[str, typer.Option(metavar="LIST", help="Standard uncertainty of the readings, a "
                                             "percentage or a value with its unit: flow=..., speed=..., "
                                             "pressure=...")] = DEFAULT_UNCERTAINTY,
    write: Annotated[str | None, typer.Option(metavar="FITTED.yaml", help="Write the spec with the fitted values, "
                                                 "each commented with where it came from.")] = None,
    output_format: Annotated[str, _format_option(SUMMARY_FORMATS, "text or json (SI).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing FITTED.yaml.")] = False,
    displacement: Annotated[bool, typer.Option("--displacement", help="Also the derived displacements of ISO 8426 "
                                               "from the flow-speed lines at each swash angle.")] = False,
) -> None:
    """Fit the loss coefficients C_s, C_d, C_f to steady-state maps, with their uncertainty.

    \f
    Parameters
    ----------
    spec
        SPEC, the design spec ('-': standard input)
    maps
        MAP.csv, steady states measured on a test bench, one row each (each column with its unit)
    params
        ``--params``, the coefficients to fit, C_s, C_d, C_f [-] or their dotted spec paths
    uncertainty
        ``--uncertainty``, the readings' standard uncertainty: a percentage of the reading or a value with its unit, per quantity (``flow=2%,speed=1%,pressure=0.05 MPa``)
    write
        ``--write``, the file to write the spec to with the fitted coefficients
    output_format
        ``--format``, ``text`` or ``json`` (SI)
    output
        ``--output``, the file the report is written to ('-': standard output)
    force
        ``--force``, whether an existing ``--write`` file is replaced
    displacement
        ``--displacement``, whether the derived displacements of ISO 8426 are reported too, [m^3/rev] (JSON) or [cm^3/rev] (text)
    """
    import datetime

    from hydrocreep.errors import InputError
    from hydrocreep.gate.fitted_spec import fitted_spec_problems
    from hydrocreep.report.map_fit import displacement_renderables, map_fit_renderables, render_map_fit_json
    from hydrocreep.report.outputs import check_outputs
    from hydrocreep.studies.map_fit import fit_maps, map_fitted_spec_text, parse_uncertainty
    from hydrocreep.studies.steady_map import read_map

    loaded = _load(spec)
    stated = parse_uncertainty(uncertainty)
    check_outputs(_destinations(output, write=write), loaded.files | set(maps), force=force, new_only={"--write"})
    steady = [read_map(path) for path in maps]
    with _progress(f"fitting {params} to {len(steady)} map(s)", "solves", not _json_to_stdout(output_format, output),
                   at_most=True) as progress:
        result = fit_maps(loaded.spec, steady, params.split(","), stated, progress)
    derived = None
    if displacement:
        from hydrocreep.studies.derived_displacement import derived_displacements

        derived = derived_displacements(loaded.spec, steady, stated)
    if write is not None:  # the file asked for first, as fit writes it
        from hydrocreep.specfile.yaml_source import read_text

        text = map_fitted_spec_text(read_text(loaded.path), result, datetime.date.today().isoformat())
        refused = fitted_spec_problems(text, loaded.path)
        if refused:
            raise InputError(f"--write: the fitted spec would not be judged, so it is not written: {'; '.join(refused)}")
        _emit(text, write, "--write")
    if output_format == "json":
        _emit(render_map_fit_json(result, derived), output)
    else:
        _emit_renderables(map_fit_renderables(result) + (displacement_renderables(derived) if derived else []), output)

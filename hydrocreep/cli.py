"""The ``hydrocreep`` command line: a thin layer over :mod:`hydrocreep.judge` and the reporters.

Exit codes of ``judge``: 0 every point passed, 1 a point failed the gate, 2 some input could
not be read or validated (the other files are still judged).
"""

from __future__ import annotations

import enum
import functools
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import IO, TYPE_CHECKING, Annotated, Any, Optional

# The command line uses no pydantic plugins; skipping their discovery (a scan of every
# installed package's metadata) saves start-up time. A library user's setting is kept.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")

import typer  # noqa: E402

from hydrocreep import __version__  # noqa: E402

if TYPE_CHECKING:
    from rich.console import Console

    from hydrocreep.judge import JudgeReport
    from hydrocreep.spec.loader import LoadedSpec

__all__ = ["app", "main"]

app = typer.Typer(
    name="hydrocreep",
    help="Creep (stick-slip) check of hydraulic transformer designs.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)

# Least width for tables when output is not a terminal (CI logs).
_PIPE_WIDTH = 160

#: Set to 1 to see the traceback of an internal error (as does ``hydrocreep --debug``).
DEBUG_VARIABLE = "HYDROCREEP_DEBUG"
_debug = False


def _command(*args: Any, **kwargs: Any) -> Callable[[Callable[..., None]], Callable[..., None]]:
    """``app.command`` with the error contract of every subcommand: a
    :class:`~hydrocreep.errors.HydrocreepError` is the user's mistake, printed as its message;
    anything else is a fault of hydrocreep, printed as one line "internal error: ..." (the
    traceback with ``--debug`` or $HYDROCREEP_DEBUG); both exit with 2, never 0 or 1."""

    def register(function: Callable[..., None]) -> Callable[..., None]:
        @functools.wraps(function)
        def guarded(*positional: Any, **named: Any) -> None:
            _run_guarded(function, positional, named)

        return app.command(*args, **kwargs)(guarded)

    return register


def _run_guarded(function: Callable[..., None], positional: tuple[Any, ...], named: dict[str, Any]) -> None:
    import warnings

    from hydrocreep.errors import HydrocreepError
    from hydrocreep.report.safe_text import printable

    try:
        with warnings.catch_warnings():
            # the core checks its results for overflow itself; numpy's floating-point warnings
            # (with install paths) are not for the user
            warnings.simplefilter("ignore", RuntimeWarning)
            function(*positional, **named)
    except (typer.Exit, typer.Abort, KeyboardInterrupt):
        raise
    except HydrocreepError as error:
        from hydrocreep.spec.problems import SpecError

        if isinstance(error, SpecError):
            for problem in error.problems:
                typer.echo(printable(str(problem)), err=True)
        else:
            typer.echo(printable(f"{function.__name__.replace('_', '-')}: {error}"), err=True)
        raise typer.Exit(2) from None
    except Exception as error:  # noqa: BLE001 - the last line of defence: never exit 0 or 1
        if hasattr(error, "exit_code") and hasattr(error, "show"):  # a usage error of the parser
            raise
        if _debug or os.environ.get(DEBUG_VARIABLE, "") not in ("", "0"):
            import traceback

            traceback.print_exc()
        typer.echo(printable(f"internal error: {type(error).__name__}: {error}"[:500]), err=True)
        typer.echo(f"(this is a fault of hydrocreep; {DEBUG_VARIABLE}=1 shows the traceback)", err=True)
        raise typer.Exit(2) from None


class OutputFormat(str, enum.Enum):
    text = "text"
    json = "json"
    github = "github"
    junit = "junit"
    sarif = "sarif"
    gitlab = "gitlab"


class ColorMode(str, enum.Enum):
    auto = "auto"
    always = "always"
    never = "never"


def _version(value: bool) -> None:
    if value:
        typer.echo(f"hydrocreep {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Show the version and exit.")
    ] = False,
    debug: Annotated[
        bool, typer.Option("--debug", help=f"Show the traceback of an internal error (or set {DEBUG_VARIABLE}=1).")
    ] = False,
) -> None:
    """Creep (stick-slip) check of hydraulic transformer designs."""
    global _debug
    _debug = debug


def _console(stderr: bool, color: ColorMode) -> Console:
    """A console for stdout or stderr, at least _PIPE_WIDTH wide when not a terminal, so that
    tables in CI logs keep one row per line. ``auto`` styles a terminal unless NO_COLOR is set
    (then no escape codes at all, not even bold)."""
    from rich.console import Console

    # Names in a spec are data, never markup: no markup, emoji or highlighting is parsed.
    options: dict[str, Any] = {"stderr": stderr, "markup": False, "emoji": False, "highlight": False}
    if color is ColorMode.always:
        options.update(force_terminal=True, no_color=False)
    elif color is ColorMode.never or os.environ.get("NO_COLOR"):
        options.update(no_color=True, color_system=None)
    console = Console(**options)
    if not console.is_terminal:
        console = Console(width=max(console.width, _PIPE_WIDTH), **options)
    return console


def _render_machine(report: JudgeReport, output_format: OutputFormat) -> str:
    if output_format is OutputFormat.json:
        from hydrocreep.report.json_report import render_json as render
    elif output_format is OutputFormat.junit:
        from hydrocreep.report.junit import render_junit as render
    elif output_format is OutputFormat.sarif:
        from hydrocreep.report.sarif import render_sarif as render
    else:
        from hydrocreep.report.gitlab import render_gitlab as render
    return render(report)


def _check_outputs(loaded: LoadedSpec, **outputs: Path | None) -> None:
    """Check each output file an option names (``csv=...``, ``plot=...``) before any work."""
    from hydrocreep.outputs import check_output

    for option, path in outputs.items():
        if path is not None:
            check_output(path, f"--{option}", loaded.files)


def _write(path: Path, text: str, option: str) -> None:
    from hydrocreep.outputs import write_atomically

    write_atomically(path, text, option)
    typer.echo(f"wrote {path}", err=True)


@_command()
def judge(
    paths: Annotated[
        list[Path],
        typer.Argument(help="Spec files, or folders searched recursively for *.yaml / *.yml.", show_default=False),
    ],
    output_format: Annotated[
        Optional[OutputFormat],
        typer.Option(
            "--format", "-f",
            help="text: tables; json: one JSON document in SI units; github: tables plus workflow "
                 "annotations (the default under GitHub Actions); junit, sarif, gitlab: CI reports.",
            show_default=False,
        ),
    ] = None,
    output: Annotated[
        Optional[Path],
        typer.Option("--output", "-o", help="Write the report to this file; the terminal still gets the tables."),
    ] = None,
    min_margin: Annotated[
        Optional[float],
        typer.Option("--min-margin", min=0.0, help="Pass only points with Z/Z0 >= this; overrides each spec's gate."),
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print only the failures and the summary line.")] = False,
    color: Annotated[ColorMode, typer.Option("--color", help="Colour the tables (auto honours NO_COLOR).")] = ColorMode.auto,
    force: Annotated[bool, typer.Option("--force", help="Allow writing a .yaml report into a folder being judged.")] = False,
    extends_root: Annotated[
        Optional[Path],
        typer.Option("--extends-root", help="Folder that 'extends' may read base specs from (default: the folder "
                     "judged, or a named file's own folder).", show_default=False),
    ] = None,
) -> None:
    """Judge each operating point of the designs: does the rotor creep, and by what margin?

    Exit code 0 when every point is stable with enough margin, 1 when a point fails the gate,
    2 when an input could not be read or validated.
    """
    from hydrocreep.judge import judge_paths
    from hydrocreep.outputs import append_atomically, check_output, write_atomically
    from hydrocreep.report.text import render_problems, render_text

    if output_format is None:
        output_format = OutputFormat.github if os.environ.get("GITHUB_ACTIONS") == "true" else OutputFormat.text
    report = judge_paths(paths, min_margin, extends_root)
    # every output is checked before any is written: none over a spec, none half-done
    inputs, folders = report.files_read(), [str(p) for p in paths if os.path.isdir(p)]
    step_summary = os.environ.get("GITHUB_STEP_SUMMARY") if output_format is OutputFormat.github else None
    if output is not None:
        check_output(output, "--output", inputs, folders, force)
    if step_summary:
        check_output(step_summary, "GITHUB_STEP_SUMMARY", inputs, folders, force=True)
    out, err = _console(False, color), _console(True, color)

    if output_format in (OutputFormat.text, OutputFormat.github):
        render_text(report, out, err, quiet=quiet)
        if output_format is OutputFormat.github:
            from hydrocreep.report.github import markdown_summary, render_github

            sys.stdout.flush()
            out.file.write(render_github(report))
            summary = markdown_summary(report)
            if step_summary:
                append_atomically(step_summary, summary, "GITHUB_STEP_SUMMARY")
            if output is not None:
                write_atomically(output, summary, "--output")
        elif output is not None:
            from io import StringIO

            buffer = StringIO()
            render_text(report, _plain_console(buffer), _plain_console(buffer), quiet=quiet)
            write_atomically(output, buffer.getvalue(), "--output")
    else:
        rendered = _render_machine(report, output_format)
        if output is None:
            sys.stdout.write(rendered)
            render_problems(report, err)
        else:
            write_atomically(output, rendered, "--output")
            render_text(report, out, err, quiet=quiet)
    raise typer.Exit(report.exit_code)


def _plain_console(file: IO[str]) -> Console:
    from rich.console import Console

    return Console(file=file, width=_PIPE_WIDTH, no_color=True, color_system=None, force_terminal=False,
                   markup=False, emoji=False, highlight=False)


class RatingFormat(str, enum.Enum):
    text = "text"
    json = "json"
    markdown = "markdown"


def _load_or_exit(path: Path) -> LoadedSpec:
    """Load one spec; on a mistake print the problems and exit with 2."""
    from hydrocreep.spec.loader import load_spec
    from hydrocreep.spec.problems import SpecError

    try:
        return load_spec(path)
    except SpecError as error:
        for problem in error.problems:
            typer.echo(str(problem), err=True)
        raise typer.Exit(2) from None


def _range_option(text: str, field: str, option: str) -> tuple[float, float]:
    """``10MPa``, or a range ``8..21 MPa`` (also ``8MPa:21MPa``), through the spec's own
    validation of ``rating.<field>``."""
    from pydantic import ValidationError

    from hydrocreep.spec.models import RatingSpec, field_adapter

    from hydrocreep.spec.units import split_range

    adapter = field_adapter(RatingSpec, field)
    if ".." in text:
        parts = list(split_range(text))
    else:  # 'A:B', the form of earlier versions
        parts = [part.strip() for part in text.split(":")]
    try:
        return adapter.validate_python(parts if len(parts) > 1 else parts[0])
    except ValidationError as error:
        typer.echo(f"{option} {text!r}: {error.errors()[0]['msg']}", err=True)
        raise typer.Exit(2) from None


def _check_plot_support(plot: Path | None) -> None:
    if plot is None:
        return
    from hydrocreep.plots import PlotUnavailable, require_matplotlib

    try:
        require_matplotlib(plot)
    except PlotUnavailable as error:
        typer.echo(str(error), err=True)
        raise typer.Exit(2) from None


@_command()
def nameplate(
    spec: Annotated[Path, typer.Argument(help="The design spec.", show_default=False)],
    supply_pressure: Annotated[
        Optional[str], typer.Option(help="Rated supply pressure: '10 MPa' or a range '8..21 MPa' (default: the spec's rating).")
    ] = None,
    swash_angle: Annotated[
        Optional[str], typer.Option(help="Rated swash angles: '30 deg' or a range '10..80 deg' (default: the spec's rating).")
    ] = None,
    rows: Annotated[int, typer.Option(min=2, max=500, help="Swash angles in the per-angle table.")] = 15,
    output_format: Annotated[RatingFormat, typer.Option("--format", "-f", help="text, json (SI) or markdown.")] = RatingFormat.text,
    plot: Annotated[Optional[Path], typer.Option(help="Also plot omega_L and Q_BL against swash angle (.png, .svg, .pdf).")] = None,
) -> None:
    """Nameplate rating: the worst lowest stable speed and flow over the rated range (Sec. IV.E)."""
    import datetime

    from hydrocreep.rating import nameplate_rating
    from hydrocreep.report.nameplate import rating_panel, render_rating_json, render_rating_markdown

    _check_plot_support(plot)
    loaded = _load_or_exit(spec)
    _check_outputs(loaded, plot=plot)
    design = loaded.spec
    points = design.operating_points
    default_P = design.rating.supply_pressure if design.rating else (
        min(p.supply_pressure for p in points), max(p.supply_pressure for p in points))
    default_delta = design.rating.swash_angle if design.rating else (
        min(p.swash_angle for p in points), max(p.swash_angle for p in points))
    P_range = _range_option(supply_pressure, "supply_pressure", "--supply-pressure") if supply_pressure else default_P
    delta_range = _range_option(swash_angle, "swash_angle", "--swash-angle") if swash_angle else default_delta
    from hydrocreep.geometry import max_swash_angle

    limit = float(max_swash_angle(design.transformer.port_wrap_angles.T))
    if delta_range[1] >= limit:
        typer.echo(f"--swash-angle: the range must stay below {math.degrees(limit):.6g} deg "
                   "(180 deg - alpha_T/2), where port B stops pumping", err=True)
        raise typer.Exit(2)
    rating = nameplate_rating(design.transformer_design(), design.fluid_properties(), P_range, delta_range, rows)
    today = datetime.date.today()
    if output_format is RatingFormat.json:
        sys.stdout.write(render_rating_json(rating, design.name, today))
    elif output_format is RatingFormat.markdown:
        sys.stdout.write(render_rating_markdown(rating, design.name, today))
    else:
        out = _console(False, ColorMode.auto)
        if design.rating is None and not (supply_pressure and swash_angle):
            out.print("(no 'rating' in the spec: the range spans its operating points)")
        out.print(rating_panel(rating, design.name, today))
    if plot is not None:
        from hydrocreep.plots import plot_rating

        plot_rating(rating, design.name, plot)
        typer.echo(f"wrote {plot}", err=True)


class TableFormat(str, enum.Enum):
    text = "text"
    json = "json"
    csv = "csv"


@_command()
def sweep(
    spec: Annotated[Path, typer.Argument(help="The design spec.", show_default=False)],
    param: Annotated[str, typer.Option(help="Dotted spec field to sweep, e.g. transformer.rotor_inertia or load_flow.")],
    value_range: Annotated[Optional[str], typer.Option("--range", help="'A..B' with units, e.g. '1e-4 kg*m^2..1 kg*m^2'.")] = None,
    values: Annotated[Optional[str], typer.Option(help="Explicit values instead of a range: 'a, b, c'.")] = None,
    points: Annotated[int, typer.Option(min=2, max=10_000_000, help="Values in the range.")] = 50,
    log: Annotated[bool, typer.Option("--log", help="Space the range logarithmically.")] = False,
    param2: Annotated[Optional[str], typer.Option(help="A second field, for a 2-D map.")] = None,
    range2: Annotated[Optional[str], typer.Option(help="Range of the second field.")] = None,
    values2: Annotated[Optional[str], typer.Option(help="Values of the second field.")] = None,
    points2: Annotated[int, typer.Option(min=2, max=10_000_000, help="Values in the second range.")] = 50,
    log2: Annotated[bool, typer.Option("--log2", help="Space the second range logarithmically.")] = False,
    point: Annotated[Optional[str], typer.Option(help="Operating point to sweep at (default: the first).")] = None,
    output_format: Annotated[TableFormat, typer.Option("--format", "-f", help="text, json or csv (SI) on stdout.")] = TableFormat.text,
    csv_file: Annotated[Optional[Path], typer.Option("--csv", help="Also write every row as CSV (SI) to this file.")] = None,
    plot: Annotated[Optional[Path], typer.Option(help="Plot Z and Z0 (1-D) or the creep map (2-D) to .png, .svg or .pdf.")] = None,
) -> None:
    """Sweep one or two spec fields and show where the design starts or stops creeping."""
    from hydrocreep.report.sweep import render_sweep_csv, render_sweep_json, sweep_table
    from hydrocreep.sweep import SweepError, axis_from_text, run_sweep

    _check_plot_support(plot)
    loaded = _load_or_exit(spec)
    _check_outputs(loaded, csv=csv_file, plot=plot)
    try:
        axes = [axis_from_text(param, value_range, values, points, log)]
        if param2 is not None:
            axes.append(axis_from_text(param2, range2, values2, points2, log2))
        elif range2 is not None or values2 is not None:
            raise SweepError("--range2/--values2 need --param2")
        result = run_sweep(loaded.spec, axes, point)
    except SweepError as error:
        typer.echo(f"sweep: {error}", err=True)
        raise typer.Exit(2) from None
    if csv_file is not None:
        _write(csv_file, render_sweep_csv(result), "--csv")
    if output_format is TableFormat.json:
        sys.stdout.write(render_sweep_json(result))
    elif output_format is TableFormat.csv:
        sys.stdout.write(render_sweep_csv(result))
    else:
        out = _console(False, ColorMode.auto)
        out.print(sweep_table(result))
        if len(axes) == 1:
            for boundary in result.boundaries():
                out.print(boundary.text(), soft_wrap=True)
        if not result.boundaries():
            out.print("the verdict does not change over the sweep")
    if plot is not None:
        from hydrocreep.plots import plot_creep_map, plot_sweep

        title = f"{loaded.spec.name}, point {result.point!r}"
        (plot_sweep if len(axes) == 1 else plot_creep_map)(result, plot, title)
        typer.echo(f"wrote {plot}", err=True)


@_command("critical-line")
def critical_line(
    zeta_min: Annotated[float, typer.Option(min=0.0, max=1.0, help="Smallest damping ratio.")] = 1e-3,
    zeta_max: Annotated[float, typer.Option(min=0.0, max=1.0, help="Largest damping ratio.")] = 0.99,
    points: Annotated[int, typer.Option(min=2, max=1_000_000, help="Rows of the table.")] = 25,
    linear: Annotated[bool, typer.Option("--linear", help="Space zeta linearly (default: logarithmically).")] = False,
    spec: Annotated[Optional[Path], typer.Option(help="Mark the operating points of this design.")] = None,
    output_format: Annotated[TableFormat, typer.Option("--format", "-f", help="text, json or csv.")] = TableFormat.text,
    plot: Annotated[Optional[Path], typer.Option(help="Plot the diagram to .png, .svg or .pdf.")] = None,
) -> None:
    """The critical line Z0(zeta) of the paper's Figure 8: below it the rotor creeps."""
    import numpy as np

    from hydrocreep.creep import creep_threshold
    from hydrocreep.report.critical_line import (
        critical_line_table, design_marks, render_critical_line_csv, render_critical_line_json)

    if not 0 < zeta_min < zeta_max < 1:
        typer.echo("critical-line: need 0 < --zeta-min < --zeta-max < 1", err=True)
        raise typer.Exit(2)
    _check_plot_support(plot)
    zeta = np.linspace(zeta_min, zeta_max, points) if linear else np.geomspace(zeta_min, zeta_max, points)
    threshold = creep_threshold(zeta)
    marks: list[dict[str, Any]] = []
    title = "Critical line (Fig. 8)"
    if spec is not None:
        from hydrocreep.judge import judge_specs, point_problems
        from hydrocreep.spec.problems import SpecError

        loaded = _load_or_exit(spec)
        _check_outputs(loaded, plot=plot)
        design = judge_specs([loaded])[0]
        problems = point_problems(design)
        if problems:
            raise SpecError(problems)
        marks = design_marks(design)
    elif plot is not None:
        from hydrocreep.outputs import check_output

        check_output(plot, "--plot")
        title += f": {design.loaded.spec.name}"
    if output_format is TableFormat.json:
        sys.stdout.write(render_critical_line_json(zeta, threshold, marks))
    elif output_format is TableFormat.csv:
        sys.stdout.write(render_critical_line_csv(zeta, threshold))
    else:
        _console(False, ColorMode.auto).print(critical_line_table(zeta, threshold, marks))
    if plot is not None:
        from hydrocreep.plots import plot_critical_line

        dense = np.geomspace(min(zeta_min, 1e-3), max(zeta_max, 0.99), 400)
        marked = [(m["point"], m["damping_ratio"], m["creep_index"], m["verdict"] == "creeps")
                  for m in marks if np.isfinite(m["creep_index"]) and 0 < m["damping_ratio"] < 1]
        plot_critical_line(dense, creep_threshold(dense), plot, title, marked)
        typer.echo(f"wrote {plot}", err=True)


class SimulationModel(str, enum.Enum):
    stick_slip = "stick-slip"
    linear = "linear"
    piston = "piston"


class Cavitation(str, enum.Enum):
    clamp = "clamp"
    ignore = "ignore"


class SummaryFormat(str, enum.Enum):
    text = "text"
    json = "json"


@_command()
def simulate(
    spec: Annotated[Path, typer.Argument(help="The design spec.", show_default=False)],
    point: Annotated[Optional[str], typer.Option(help="Operating point (default: the first).")] = None,
    duration: Annotated[Optional[str], typer.Option(help="Simulated time with its unit, e.g. '0.5 s' (default: the spec's).")] = None,
    model: Annotated[SimulationModel, typer.Option(help="stick-slip (hybrid, static friction), linear (the closed form) or piston (discrete pistons).")] = SimulationModel.stick_slip,
    cavitation: Annotated[Cavitation, typer.Option(help="clamp: P_B cannot fall below 0; ignore: the paper's linear model as written.")] = Cavitation.clamp,
    output_format: Annotated[SummaryFormat, typer.Option("--format", "-f", help="text or json (SI).")] = SummaryFormat.text,
    trace: Annotated[bool, typer.Option("--trace", help="Include the time trace in the JSON output.")] = False,
    samples: Annotated[Optional[int], typer.Option(min=2, max=2_000_001, help="Samples in the trace (default: 400 per period, at most 2,000,001).")] = None,
    csv_file: Annotated[Optional[Path], typer.Option("--csv", help="Write the trace (t, omega, P_B, state) as CSV, SI.")] = None,
    plot: Annotated[Optional[Path], typer.Option(help="Plot speed [rpm] and load pressure against time (.png, .svg, .pdf).")] = None,
) -> None:
    """Time response after breakaway: the start-up curve, and creep as it happens."""
    from hydrocreep.simulation import needs_numerical_engine, run_simulation
    from hydrocreep.spec.units import DIMENSIONS, UnitError, parse_quantity

    _check_plot_support(plot)
    loaded = _load_or_exit(spec)
    _check_outputs(loaded, csv=csv_file, plot=plot)
    seconds = None
    if duration is not None:
        try:
            seconds = parse_quantity(duration, DIMENSIONS["time"])
        except UnitError as error:
            typer.echo(f"--duration: {error}", err=True)
            raise typer.Exit(2) from None
        if seconds <= 0:
            typer.echo("--duration must be positive", err=True)
            raise typer.Exit(2)
    if needs_numerical_engine(loaded.spec, model.value) and output_format is SummaryFormat.text and sys.stderr.isatty():
        from rich.progress import Progress

        with Progress(transient=True) as bar:
            task = bar.add_task("simulating", total=1.0)
            result = run_simulation(loaded.spec, point, model.value, cavitation.value, seconds, samples,
                                    progress=lambda done: bar.update(task, completed=done))
    else:
        result = run_simulation(loaded.spec, point, model.value, cavitation.value, seconds, samples)
    summary = result.summary
    from hydrocreep.report.simulation import render_simulation_json, render_trace_csv, summary_table

    point_name = point or loaded.spec.operating_points[0].name
    if csv_file is not None:
        _write(csv_file, render_trace_csv(result), "--csv")
    if output_format is SummaryFormat.json:
        sys.stdout.write(render_simulation_json(result, loaded.spec.name, point_name, trace))
    else:
        out = _console(False, ColorMode.auto)
        out.print(summary_table(summary, loaded.spec.name, point_name))
        for warning in summary.warnings:
            out.print(f"note: {warning}", soft_wrap=True)
    if plot is not None:
        from hydrocreep.plots import plot_simulation

        plot_simulation(result, f"{loaded.spec.name}, point {point_name!r}", plot)
        typer.echo(f"wrote {plot}", err=True)


@_command()
def schema() -> None:
    """Print the JSON Schema of the spec format (for editors and validators)."""
    import json

    from hydrocreep.spec.schema import spec_json_schema

    document = spec_json_schema()
    sys.stdout.write(json.dumps(document, indent=2) + "\n")


@_command()
def init(
    path: Annotated[Path, typer.Argument(help="Where to write the example spec.")] = Path("spec.yaml"),
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Write a commented example spec to start a design from."""
    from importlib.resources import files

    if path.exists() and not force:
        typer.echo(f"{path}: already exists; use --force to overwrite it", err=True)
        raise typer.Exit(2)
    template = files("hydrocreep").joinpath("templates/spec.yaml").read_text(encoding="utf-8")
    try:
        path.write_text(template, encoding="utf-8")
    except OSError as error:
        typer.echo(f"{path}: cannot write: {error.strerror or error}", err=True)
        raise typer.Exit(2) from None
    typer.echo(f"wrote {path}; judge it with: hydrocreep judge {path}")


def main() -> None:
    app()

"""The ``hydrocreep`` command line: a thin layer over the library and the reporters.

Every subcommand follows one grammar: a spec path (``-`` reads standard input), ``--format``
with ``text`` and ``json`` at least, ``--output FILE`` (``-`` is standard output), ranges
written ``A..B UNIT`` or ``A UNIT..B UNIT``, and ``-h`` for help. Errors of any kind exit with
2 and one line on stderr (see :func:`_command`).

Exit codes of ``judge``: 0 every point passed, 1 a point failed the gate, 2 some input could
not be read or validated (the other files are still judged).
"""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
import functools
import gc
import os
import sys
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING, Annotated, Any, cast

# The command line uses no pydantic plugins; skipping their discovery (a scan of every
# installed package's metadata) saves start-up time. A library user's setting is kept.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
# Its arrays are a point's or a folder's, never a matrix worth threads: OpenBLAS starting its
# thread pool when numpy loads cost 0.13 s CPU at every start (a tenth of a judge of one spec,
# benchmarks/run.py). A user's setting is kept; the Dask workers of a study inherit it.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import typer

from hydrocreep import __version__
from hydrocreep.model.modes import CAVITATION_MODES, MODELS, Model
from hydrocreep.report.registry import judge_formats

if TYPE_CHECKING:
    from rich.console import Console

    from hydrocreep.specfile.loader import LoadedSpec

__all__ = ["app", "main"]

app = typer.Typer(
    name="hydrocreep",
    help="Creep (stick-slip) check of hydraulic transformer designs.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _argument_type_in_help(self: Any, ctx: Any) -> str | None:
    """An argument with a metavar (SPEC, PATH) says what it takes; no ``<str>`` beside it."""
    return None if self.metavar is not None else _typer_argument_type(self, ctx)


def _argument_in_usage(self: Any) -> str:
    """An argument in the usage line as Unix usage writes it: ``PATH...`` when required,
    ``[RUN.csv]...`` when not (typer's own writes a required one ``{PATH}...``)."""
    name = self.display_name_raw if self.required else f"[{self.display_name_raw}]"
    return name + ("..." if self.nargs != 1 else "")


_typer_argument_type = typer.core.TyperArgument.display_type_rich
typer.core.TyperArgument.display_type_rich = _argument_type_in_help  # type: ignore[method-assign]
if hasattr(typer.core.TyperArgument, "_usage_display_name"):
    typer.core.TyperArgument._usage_display_name = _argument_in_usage  # type: ignore[method-assign]

# Least width for tables when output is not a terminal (CI logs).
_PIPE_WIDTH = 160

#: Set to 1 to see the traceback of an internal error (as does ``hydrocreep --debug``).
DEBUG_VARIABLE = "HYDROCREEP_DEBUG"
_debug = False

JUDGE_FORMATS = judge_formats()
RATING_FORMATS = ("text", "json", "csv", "markdown")
TABLE_FORMATS = ("text", "json", "csv")
SUMMARY_FORMATS = ("text", "json")
COLOR_MODES = ("auto", "always", "never")


def _command(*args: Any, **kwargs: Any) -> Callable[[Callable[..., None]], Callable[..., None]]:
    """``app.command`` with the error contract of every subcommand: a
    :class:`~hydrocreep.errors.HydrocreepError` is the user's mistake, printed as its message;
    anything else is a fault of hydrocreep, printed as one line "internal error: ..." (the
    traceback with ``--debug`` or $HYDROCREEP_DEBUG); both exit with 2, never 0 or 1."""

    def register(function: Callable[..., None]) -> Callable[..., None]:
        @functools.wraps(function)
        def guarded(*positional: Any, **named: Any) -> None:
            from hydrocreep.report.workflow_log import guarded_output

            with guarded_output():  # under GitHub Actions no line of a spec's text runs as a command
                _run_guarded(function, positional, named)

        kwargs.setdefault("short_help", _summary(function.__doc__))
        return app.command(*args, **kwargs)(guarded)

    return register


def _summary(docstring: str | None) -> str | None:
    """A command's summary in the top-level help: the first paragraph of its docstring, whole
    (click cuts its own at about 45 characters)."""
    if not docstring:
        return None
    return " ".join(docstring.strip().split("\n\n")[0].split())


def _run_guarded(function: Callable[..., None], positional: tuple[Any, ...], named: dict[str, Any]) -> None:
    import warnings

    from hydrocreep.errors import HydrocreepError
    from hydrocreep.report.outputs import tolerate_closed_stdout
    from hydrocreep.specfile.safe_text import printable

    try:
        # a reader that stops early (| head -1) is not a failure: the command still writes
        # its files and exits with its verdict
        with warnings.catch_warnings(), tolerate_closed_stdout():
            # the core checks its results for overflow itself; numpy's floating-point warnings
            # (with install paths) are not for the user
            warnings.simplefilter("ignore", RuntimeWarning)
            function(*positional, **named)
    except (typer.Exit, typer.Abort, KeyboardInterrupt):
        raise
    except HydrocreepError as error:
        from hydrocreep.specfile.problems import SpecError

        if isinstance(error, SpecError):
            for problem in error.problems:
                _error_line(printable(str(problem)))
        else:
            _error_line(printable(f"{function.__name__.replace('_', '-')}: {error}"))
        raise typer.Exit(2) from None
    except Exception as error:
        if hasattr(error, "exit_code") and hasattr(error, "show"):  # a usage error of the parser
            raise
        if _debug or os.environ.get(DEBUG_VARIABLE, "") not in ("", "0"):
            import traceback

            traceback.print_exc()
        typer.echo(printable(f"internal error: {type(error).__name__}: {error}"[:500]), err=True)
        typer.echo(f"(this is a fault of hydrocreep; {DEBUG_VARIABLE}=1 shows the traceback)", err=True)
        raise typer.Exit(2) from None


def _error_line(text: str) -> None:
    """A message on stderr: wrapped at the width of a person's console (never inside a
    number); on one line in a pipe or a CI log, for the tools that read it."""
    from hydrocreep.report.wrapping import read_by_a_person, wrap_text

    console = _console(stderr=True)
    typer.echo(wrap_text(text, console.width) if read_by_a_person(console) else text, err=True)


def _choice(option: str, choices: Sequence[str]) -> Callable[[Any], Any]:
    """A callback that accepts one of ``choices`` (or nothing) and says which are allowed."""

    def check(value: Any) -> Any:
        if value is not None and value not in choices:
            raise typer.BadParameter(f"{value!r} is not one of {', '.join(choices)}", param_hint=option)
        return value

    return check


def _interval(option: str, low: float, high: float, *, low_open: bool = False, high_open: bool = False
              ) -> tuple[Callable[[Any], Any], str]:
    """For a number whose range has an open end (typer's ``min`` and ``max`` are closed): a
    callback that refuses a value outside it, and the range as typer writes its own
    (``0<x<1``), to put in the option's help."""
    text = f"{low:g}{'<' if low_open else '<='}x{'<' if high_open else '<='}{high:g}"

    def check(value: Any) -> Any:
        if value is None:
            return value
        above = low < value if low_open else low <= value
        below = value < high if high_open else value <= high
        if not (above and below):
            raise typer.BadParameter(f"{value:g} is not in the range {text}", param_hint=option)
        return value

    return check, f"[{text}]"


_ZETA_MIN_CHECK, _ZETA_RANGE = _interval("--zeta-min", 0.0, 1.0, low_open=True, high_open=True)
_ZETA_MAX_CHECK, _ = _interval("--zeta-max", 0.0, 1.0, low_open=True, high_open=True)
_CONFIDENCE_CHECK, _CONFIDENCE_RANGE = _interval("--confidence", 0.5, 1.0, high_open=True)


def _format_option(choices: Sequence[str], what: str, default: str | None = "text") -> Any:
    return typer.Option("--format", "-f", metavar="[" + "|".join(choices) + "]", callback=_choice("--format", choices),
                        help=what, show_default=default is not None)


_OUTPUT_HELP = "Write the report to FILE ('-': standard output) instead of the terminal."


def _output_option(help_text: str = _OUTPUT_HELP) -> Any:
    return typer.Option("--output", "-o", metavar="FILE", help=help_text, show_default=False)


def _workers_option(what: str) -> Any:
    return typer.Option(metavar="N", min=1, max=256,  # as hydrocreep.studies.cluster takes them
                        help=f"{what} on a local Dask cluster of N workers (hydrocreep[cluster]).")


def _scheduler_option() -> Any:
    return typer.Option(metavar="ADDRESS", help="... or on the running Dask cluster at ADDRESS (tcp://HOST:8786).")


def _spec_argument() -> Any:
    return typer.Argument(metavar="SPEC", help="The design spec ('-' reads it from standard input).",
                          show_default=False)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"hydrocreep {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", "-V", callback=_version, is_eager=True, help="Show the version and exit.")
    ] = False,
    debug: Annotated[
        bool, typer.Option("--debug", help=f"Show the traceback of an internal error (or set {DEBUG_VARIABLE}=1).")
    ] = False,
) -> None:
    """Creep (stick-slip) check of hydraulic transformer designs."""
    global _debug  # noqa: PLW0603 - the callback's one way to hand --debug to main()'s handler
    _debug = debug


def _console(stderr: bool = False, color: str = "auto", file: IO[str] | None = None) -> "Console":
    """A console for stdout, stderr or a file. On a pipe or in a CI log (coloured or not) it is
    at least _PIPE_WIDTH wide, so that tables keep one row per line. ``auto`` styles a
    terminal unless NO_COLOR is set (then no escape codes at all, not even bold). Names in a
    spec are data, never markup: no markup, emoji or highlighting is parsed."""
    from rich.console import Console

    options: dict[str, Any] = {"stderr": stderr, "markup": False, "emoji": False, "highlight": False}
    if file is not None:
        return Console(file=file, width=_PIPE_WIDTH, no_color=True, color_system=None, force_terminal=False,
                       markup=False, emoji=False, highlight=False)
    if color == "always":
        options.update(force_terminal=True, no_color=False)
    elif color == "never" or os.environ.get("NO_COLOR"):
        options.update(no_color=True, color_system=None)
    console = Console(**options)
    stream = sys.stderr if stderr else sys.stdout
    is_tty = hasattr(stream, "isatty") and stream.isatty()
    if not is_tty and "COLUMNS" not in os.environ:
        console = Console(width=max(console.width, _PIPE_WIDTH), **options)
    return console


def _load(path: str, extends_root: Path | None = None) -> "LoadedSpec":
    from hydrocreep.specfile.loader import load_spec

    return load_spec(path, extends_root)


def _check_outputs(inputs: Iterable[str], output: str | None, report_on_stderr: bool = False,
                   **others: Path | str | None) -> None:
    """Check, before any work, every destination of a command against every file it reads:
    the report (``output``; standard output when None, nowhere to check when it goes to
    stderr) and each file an option names (``csv=...``, ``plot=...``, ``write=...``)."""
    from hydrocreep.report.outputs import check_outputs

    check_outputs(_destinations(output, report_on_stderr, **others), inputs)


def _destinations(output: str | None, report_on_stderr: bool = False,
                  **others: Path | str | None) -> dict[str, Path | str | None]:
    """``{option: path}`` of a command's outputs, the report's first (standard output unless
    ``--output`` names a file or it goes to stderr: see :func:`_report_on_stderr`)."""
    from hydrocreep.report.outputs import STDOUT

    report = {} if report_on_stderr else {"--output": output} if output is not None else {"the report": STDOUT}
    return {**report, **{f"--{option}": path for option, path in others.items()}}


def _report_on_stderr(output: str | None, output_format: str, stream: str | None) -> bool:
    """Whether a command's text report goes to stderr: when a machine stream (``--csv -``)
    takes standard output, which then holds it alone. A document for programs stays where
    ``--output`` says (two on standard output are refused by
    :func:`~hydrocreep.report.outputs.check_outputs`)."""
    from hydrocreep.report.outputs import STDOUT

    return stream == STDOUT and output is None and output_format == "text"


def _check_plot(plot: Path | None) -> None:
    if plot is None:
        return
    from hydrocreep.report.plots import require_matplotlib

    require_matplotlib(plot)


def _emit(text: str | Iterable[str], output: str | None, option: str = "--output") -> None:
    """A rendered report (a string, or its pieces in order) to standard output, or to the
    ``--output`` file."""
    from hydrocreep.report.outputs import STDOUT, write_output

    if output is None or output == STDOUT:
        for piece in ([text] if isinstance(text, str) else text):
            sys.stdout.write(piece)
    else:
        write_output(output, text, option)


def _emit_renderables(renderables: Sequence[Any], output: str | None, stderr: bool = False) -> None:
    """Rich renderables to the terminal (stderr with ``stderr``, when standard output carries a
    machine stream), or as plain text to the ``--output`` file; their sentences wrapped at the
    console's width, never inside a number."""
    from io import StringIO

    from hydrocreep.report.outputs import STDOUT
    from hydrocreep.report.wrapping import console_parts

    to_terminal = output is None or output == STDOUT or stderr
    buffer = StringIO()
    console = _console(stderr=stderr) if to_terminal else _console(file=buffer)
    for renderable in renderables:
        for part, soft_wrap in console_parts(renderable, console.width):
            console.print(part, soft_wrap=soft_wrap)
    if not to_terminal:
        _emit(buffer.getvalue(), output)


def _cluster(workers: int | None, scheduler: str | None) -> Any:
    """A context with the ``map_chunks`` of a Dask cluster (:mod:`hydrocreep.studies.cluster`), or None."""
    import contextlib

    if workers is None and scheduler is None:
        return contextlib.nullcontext(None)
    from hydrocreep.studies.cluster import chunk_mapper

    return chunk_mapper(workers, scheduler)


def _working(description: str, when: bool = True) -> Any:
    """A context showing a spinner and ``description`` on stderr while the work inside it runs,
    for work of more than a second with no count to show; on a terminal only (never in a pipe,
    a CI log or captured output), and only ``when``."""
    import contextlib

    if not (when and sys.stderr.isatty()):
        return contextlib.nullcontext()
    return _console(stderr=True).status(description)


def _written(path: Path | str) -> None:
    from hydrocreep.report.outputs import announce_written

    announce_written(path)


@_command()
def judge(
    paths: Annotated[
        list[str],
        typer.Argument(metavar="PATH", help="Spec files, or folders searched recursively for *.yaml / *.yml "
                       "('-' reads one spec from standard input).", show_default=False),
    ],
    output_format: Annotated[
        str | None,
        _format_option(JUDGE_FORMATS, "text: tables; json: one JSON document in SI units; github: tables plus "
                       "workflow annotations (the default under GitHub Actions); junit, sarif, gitlab: CI reports; "
                       "markdown: the changes against --baseline (or the full result), for a pull request; csv: a row "
                       "per point (SI, units in the header).",
                       default=None),
    ] = None,
    output: Annotated[
        str | None, _output_option("Write the report to FILE ('-': standard output); the terminal still gets "
                                      "the tables.")
    ] = None,
    min_margin: Annotated[
        float | None,
        typer.Option("--min-margin", min=0.0, metavar="NUMBER",
                     help="Pass only points with Z/Z0 >= this; overrides each spec's gate."),
    ] = None,
    max_creep_probability: Annotated[
        float | None,
        typer.Option("--max-creep-probability", min=0.0, max=1.0, metavar="P",
                     help="With tolerances: pass only points where at most this fraction of units creeps or cannot "
                          "start (the upper end of the 95 % interval); overrides each spec's "
                          "gate.max_creep_probability. Each unit is judged at the gating --fidelity: nonlinear "
                          "simulates every unit drawn (gate.samples, 20,000 by default: about 5-20 ms each, "
                          "minutes a point); piston is refused."),
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print only the failures and the summary line (no notes, no advice).")] = False,
    color: Annotated[
        str, typer.Option("--color", metavar="[auto|always|never]", callback=_choice("--color", COLOR_MODES),
                          help="Colour the tables (auto honours NO_COLOR).")
    ] = "auto",
    exclude: Annotated[
        list[str] | None,
        typer.Option("--exclude", metavar="GLOB", help="Leave out files whose path (relative to the folder "
                     "judged) or name matches GLOB; repeatable.", show_default=False),
    ] = None,
    advise: Annotated[bool, typer.Option("--advise", help="What to change for every point, not only the failing ones.")] = False,
    fidelity: Annotated[
        str | None, typer.Option("--fidelity", metavar="[linear|nonlinear|piston]",
                          callback=_choice("--fidelity", ("linear", "nonlinear", "piston")),
                          help="linear: the paper's closed-form criterion (margin Z/Z0); nonlinear: every point "
                               "also through the exact stick-slip engine with its load's cavitation model (cavity by "
                               "default), its margin k* bisected (about 15 simulations, a few tenths of a second a "
                               "point); piston: through the discrete-piston model at the worst breakaway angle "
                               "(seconds a point). The chosen one's verdict and margin gate. [default: linear]")
    ] = None,
    workers: Annotated[int | None, _workers_option("Run the simulations of --fidelity and the creep-probability "
                                                      "study")] = None,
    scheduler: Annotated[str | None, _scheduler_option()] = None,
    force: Annotated[bool, typer.Option("--force", help="Allow writing a .yaml report into a folder being judged.")] = False,
    extends_root: Annotated[
        Path | None,
        typer.Option("--extends-root", metavar="DIR", help="Folder that 'extends' may read base specs from "
                     "(default: the folder judged, or a named file's own folder).", show_default=False),
    ] = None,
    baseline: Annotated[
        str | None, typer.Option("--baseline", metavar="OLD.json", help="An earlier 'judge --format json' report: "
                                    "only new failures, and known ones whose margin fell by more than --ratchet, "
                                    "fail.", show_default=False),
    ] = None,
    ratchet: Annotated[
        float, typer.Option("--ratchet", min=0.0, metavar="NUMBER", help="With --baseline: the relative fall of a "
                            "known failure's margin that fails the gate.")
    ] = 1e-3,
    strict_waivers: Annotated[bool, typer.Option("--strict-waivers", help="An unused waiver fails the gate (a warning "
                                                 "without this).")] = False,
    exit_zero: Annotated[bool, typer.Option("--exit-zero", help="Report, but exit with 0 when points fail the gate "
                                            "(2 still means an input could not be read).")] = False,
    config: Annotated[
        str | None, typer.Option("--config", metavar="FILE", help="Read the defaults from this pyproject.toml "
                                    "([tool.hydrocreep]) or hydrocreep.toml (default: the nearest above the paths).",
                                    show_default=False),
    ] = None,
    no_config: Annotated[bool, typer.Option("--no-config", help="Read no project config.")] = False,
    dependents: Annotated[bool, typer.Option("--dependents", help="Also judge the specs under --extends-root that "
                                             "extend a named file, directly or not (a base changed in a commit).")
                          ] = False,
) -> None:
    """Judge each operating point of the designs: does the rotor creep, and by what margin?

    Exit code 0 when every point is stable with enough margin (or its failure is waived, or
    known from --baseline and no worse), 1 when a point fails the gate (never with
    --exit-zero), 2 when an input could not be read or validated.
    """
    from hydrocreep.gate.adoption import adopt, judge_options
    from hydrocreep.gate.judge import judge_paths
    from hydrocreep.report.outputs import STDOUT, append_atomically, check_outputs, write_output
    from hydrocreep.report.registry import reporter
    from hydrocreep.report.text import render_problems, render_text

    if output_format is None:
        output_format = "github" if os.environ.get("GITHUB_ACTIONS") == "true" else "text"
    options = judge_options(paths, config, no_config, min_margin=min_margin, max_creep_probability=max_creep_probability,
                            fidelity=fidelity, exclude=exclude, extends_root=extends_root, baseline=baseline)
    if dependents:
        from hydrocreep.gate.adoption import with_dependents

        paths = with_dependents(paths, options)
    step_summary = os.environ.get("GITHUB_STEP_SUMMARY") if output_format == "github" else None
    to_file = output is not None and output != STDOUT
    folders = [p for p in paths if os.path.isdir(p)]

    def check(inputs: set[str]) -> None:
        # every output is checked once the specs are read and before any is judged: none over
        # a spec (nor the baseline or config read), none half-done, none after the work
        check_outputs({"--output": output, "GITHUB_STEP_SUMMARY": step_summary or None},
                      inputs | options.files_read(), folders, force)

    slow = options.fidelity in ("nonlinear", "piston") or options.max_creep_probability is not None
    with _cluster(workers, scheduler) as map_chunks, _working(f"judging ({options.fidelity} fidelity)", slow):
        report = judge_paths(paths, options.min_margin, options.extends_root, exclude=options.exclude, advise=advise,
                             fidelity=options.fidelity, max_creep_probability=options.max_creep_probability,
                             map_chunks=map_chunks, before_work=check)
    adopt(report, strict_waivers=strict_waivers, baseline=options.baseline_points, root=options.root, ratchet=ratchet,
          exit_zero=exit_zero, config=options.config, config_min_margin=options.config_min_margin)
    out, err = _console(False, color), _console(True, color)

    if not reporter(output_format).document:
        render_text(report, out, err, quiet=quiet, groups=output_format == "github")
        if output_format == "github":
            from hydrocreep.report.github import render_github
            from hydrocreep.report.markdown import render_markdown
            from hydrocreep.report.workflow_log import write_commands

            sys.stdout.flush()
            write_commands(render_github(report), out.file)
            summary = render_markdown(report)
            if step_summary:
                append_atomically(step_summary, summary, "GITHUB_STEP_SUMMARY")
            if output is not None:
                _emit(summary, output)
        elif to_file:
            from io import StringIO

            buffer = StringIO()
            render_text(report, _console(file=buffer), _console(file=buffer), quiet=quiet)
            write_output(cast(str, output), buffer.getvalue(), "--output")
    else:
        rendered = reporter(output_format).render(report)
        if not to_file:
            sys.stdout.write(rendered)
            render_problems(report, err, quiet)
        else:
            write_output(cast(str, output), rendered, "--output")
            render_text(report, out, err, quiet=quiet)
    raise typer.Exit(report.exit_code)


def _range_option(text: str, field: str, option: str) -> tuple[float, float]:
    """``10 MPa``, or a range ``8..21 MPa`` (also ``8MPa:21MPa``, the form of earlier
    versions), through the spec's own validation of ``rating.<field>``."""
    from pydantic import ValidationError

    from hydrocreep.errors import InputError
    from hydrocreep.specfile.models import RatingSpec, field_adapter
    from hydrocreep.specfile.units import split_range

    adapter = field_adapter(RatingSpec, field)
    parts: Any = list(split_range(text)) if ".." in text else [part.strip() for part in text.split(":")]
    try:
        return cast("tuple[float, float]", adapter.validate_python(parts if len(parts) > 1 else parts[0]))
    except ValidationError as error:
        raise InputError(f"{option} {text!r}: {error.errors()[0]['msg']}") from None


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
    date: Annotated[bool, typer.Option("--date", help="Date the plate: today, or the UTC day of "
                                       "SOURCE_DATE_EPOCH, which dates it when set even without --date (none "
                                       "otherwise, so the same spec gives the same plate).")] = False,
) -> None:
    """Nameplate rating: the worst lowest stable speed and flow over the rated range (Sec. IV.E)."""
    import os

    from hydrocreep.report.nameplate import (
        plate_date,
        rating_renderables,
        render_rating_csv,
        render_rating_json,
        render_rating_markdown,
    )
    from hydrocreep.studies.nameplate import nameplate_rating, rating_ranges

    _check_plot(plot)
    generated = plate_date(date, os.environ)
    loaded = _load(spec)
    _check_outputs(loaded.files, plot=plot, output=output)
    P_range = _range_option(supply_pressure, "supply_pressure", "--supply-pressure") if supply_pressure else None
    delta_range = _range_option(swash_angle, "swash_angle", "--swash-angle") if swash_angle else None
    T_range = _range_option(temperature, "temperature", "--temperature") if temperature else None
    ranges = rating_ranges(loaded.spec, P_range, delta_range, T_range)
    rating = nameplate_rating(loaded.spec, supply_pressure_range=ranges.supply_pressure,
                              swash_angle_range=ranges.swash_angle, temperature_range=ranges.temperature, rows=rows)
    if confidence is not None:
        import dataclasses

        from hydrocreep.studies.nameplate import confidence_rating

        with _working(f"rating {samples:,} units drawn from the tolerances"):
            rated = confidence_rating(loaded.spec, rating, ranges, confidence, samples, seed)
        rating = dataclasses.replace(rating, confidence=rated)
    if output_format == "json":
        _emit(render_rating_json(rating, loaded.spec.name, generated), output)
    elif output_format == "csv":
        _emit(render_rating_csv(rating, loaded.spec.name, generated), output)
    elif output_format == "markdown":
        _emit(render_rating_markdown(rating, loaded.spec.name, generated), output)
    else:
        _emit_renderables(rating_renderables(rating, loaded.spec.name, generated, ranges.from_points), output)
    if plot is not None:
        from hydrocreep.report.plots import plot_rating

        plot_rating(rating, loaded.spec.name, plot)
        _written(plot)


UNCERTAINTY_FORMATS = ("text", "json")


def _uncertainty_curve(loaded: "LoadedSpec", param: str, value_range: str | None, values: str | None, points: int,
                       point: str | None, samples: int, seed: int, sampler: str, fidelity: str, workers: int | None,
                       scheduler: str | None, output_format: str, output: str | None, plot: Path | None) -> None:
    from hydrocreep.report.uncertainty import curve_renderables, render_curve_json
    from hydrocreep.studies.sweep import axis_from_text
    from hydrocreep.studies.uncertainty import probability_curve

    found = axis_from_text(param, value_range, values, points).values  # checked as the spec checks the field
    with _cluster(workers, scheduler) as map_chunks, _working(f"creep probability at {len(found)} values of {param}"):
        curve = probability_curve(loaded, param, found, point=point, samples=samples, seed=seed, sampler=sampler,
                                  fidelity=fidelity, map_chunks=map_chunks)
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
                          help="Count creep by the closed form (linear), the exact stick-slip engine with the "
                               "load's cavitation model (nonlinear, ms a draw) or the discrete pistons at the worst "
                               "angle.")
    ] = "linear",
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
    points: Annotated[int, typer.Option(metavar="N", min=2, max=200,  # uncertainty.MAX_CURVE_VALUES
                                        help="With --range: values in it.")] = 11,
    point: Annotated[str | None, typer.Option(metavar="NAME", help="With --param: the operating point (default: "
                                                 "the first).")] = None,
    output_format: Annotated[str, _format_option(UNCERTAINTY_FORMATS, "text or json (SI).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    plot: Annotated[Path | None, typer.Option(metavar="FILE", help="Plot the Sobol' indices of each point, or "
                                                 "with --param the curve (.png, .svg, .pdf).")] = None,
) -> None:
    """Creep probability of the units built to a spec with tolerances, per operating point."""
    import contextlib

    from hydrocreep.errors import InputError
    from hydrocreep.report.uncertainty import render_uncertainty_json, uncertainty_renderables
    from hydrocreep.studies.uncertainty import uncertainty as study_of

    _check_plot(plot)
    loaded = _load(spec)
    _check_outputs(loaded.files, plot=plot, output=output)
    if param is not None:
        if sensitivity:
            raise InputError("--sensitivity is for a study of the points, not for a curve (--param)")
        _uncertainty_curve(loaded, param, value_range, values, points, point, samples, seed, sampler, fidelity,
                           workers, scheduler, output_format, output, plot)
        return
    if value_range is not None or values is not None or point is not None:
        raise InputError("--range, --values and --point go with --param")
    with contextlib.ExitStack() as stack:
        map_chunks = stack.enter_context(_cluster(workers, scheduler))
        progress = None
        if sys.stderr.isatty():
            from rich.progress import Progress

            bar = stack.enter_context(Progress(console=_console(stderr=True), transient=True))
            task = bar.add_task("units drawn" + (", then Sobol' indices" if sensitivity or plot is not None
                                                 else ""), total=None)
            progress = lambda done, total: bar.update(task, completed=done, total=total)  # noqa: E731
        study = study_of(loaded, samples=samples, seed=seed, sampler=sampler, fidelity=fidelity,
                         sensitivity=sensitivity or plot is not None, sensitivity_samples=sensitivity_samples,
                         map_chunks=map_chunks, progress=progress)
    if output_format == "json":
        _emit(render_uncertainty_json(study, loaded.path), output)
    else:
        _emit_renderables(uncertainty_renderables(study, loaded.path), output)
    if plot is not None:
        from hydrocreep.report.plots import plot_sensitivity

        plot_sensitivity(study, plot)
        _written(plot)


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
    points: Annotated[int, typer.Option(min=2, max=4_000_000, metavar="N",  # sweep.MAX_SWEEP_POINTS
                                        help="Values in the range.")] = 50,
    log: Annotated[bool, typer.Option("--log", help="Space the range logarithmically.")] = False,
    param2: Annotated[str | None, typer.Option(metavar="FIELD", help="A second field, for a 2-D map.")] = None,
    range2: Annotated[str | None, typer.Option(metavar="A..B", help="Range of the second field.")] = None,
    values2: Annotated[str | None, typer.Option(metavar="LIST", help="Values of the second field.")] = None,
    points2: Annotated[int, typer.Option(min=2, max=2_000_000, metavar="N",  # the grid's, over --points >= 2
                                         help="Values in the second range.")] = 50,
    log2: Annotated[bool, typer.Option("--log2", help="Space the second range logarithmically.")] = False,
    point: Annotated[str | None, typer.Option(metavar="NAME", help="Operating point to sweep at (default: "
                                                 "the first).")] = None,
    output_format: Annotated[str, _format_option(TABLE_FORMATS, "text, json or csv (SI).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    csv_file: Annotated[str | None, typer.Option("--csv", metavar="FILE", help="Also write every row as CSV "
                                                    "(SI) to FILE ('-': standard output).")] = None,
    plot: Annotated[Path | None, typer.Option(metavar="FILE", help="Plot Z and Z0 (1-D) or the creep map (2-D) "
                                                 "to .png, .svg or .pdf.")] = None,
    workers: Annotated[int | None, _workers_option("Assess the grid in blocks of rows")] = None,
    scheduler: Annotated[str | None, _scheduler_option()] = None,
) -> None:
    """Sweep one or two spec fields and show where the design starts or stops creeping."""
    from hydrocreep.report.sweep import iter_sweep_csv, render_sweep_json, sweep_renderables
    from hydrocreep.studies.sweep import axes_from_text, run_sweep

    _check_plot(plot)
    loaded = _load(spec)
    on_stderr = _report_on_stderr(output, output_format, csv_file)
    _check_outputs(loaded.files, csv=csv_file, plot=plot, output=output, report_on_stderr=on_stderr)
    axes = axes_from_text(param, value_range, values, points, log, param2, range2, values2, points2, log2)
    with _cluster(workers, scheduler) as map_chunks:
        result = run_sweep(loaded.spec, axes, point=point, map_chunks=map_chunks)
    if csv_file is not None:
        _emit(iter_sweep_csv(result), csv_file, "--csv")
    if output_format == "json":
        _emit(render_sweep_json(result), output)
    elif output_format == "csv":
        _emit(iter_sweep_csv(result), output)
    else:
        _emit_renderables(sweep_renderables(result), output, on_stderr)
    if plot is not None:
        from hydrocreep.report.plots import plot_creep_map, plot_sweep

        (plot_sweep if len(axes) == 1 else plot_creep_map)(result, plot)
        _written(plot)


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
    """The critical line Z0(zeta) of the paper's Figure 8: below it the rotor creeps."""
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

        loaded = _load(spec)
        _check_outputs(loaded.files, plot=plot, output=output)
        design = judge_loaded(loaded)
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


@_command()
def simulate(
    spec: Annotated[str, _spec_argument()],
    point: Annotated[str | None, typer.Option(metavar="NAME", help="Operating point (default: the first).")] = None,
    duration: Annotated[
        str | None, typer.Option(metavar="TIME", help="Simulated time with its unit, e.g. '0.5 s' (default: "
                                    "the spec's).")
    ] = None,
    model: Annotated[
        str, typer.Option(metavar="[" + "|".join(MODELS) + "]", callback=_choice("--model", MODELS),
                          help="stick-slip (hybrid, static friction), linear (the closed form) or piston "
                               "(discrete pistons).")
    ] = "stick-slip",
    cavitation: Annotated[
        str | None, typer.Option(metavar="[" + "|".join(CAVITATION_MODES) + "]",
                                    callback=_choice("--cavitation", CAVITATION_MODES),
                                    help="While P_B is at tank pressure: cavity (the load keeps drawing its flow, the "
                                         "void must refill: mass-conserving), clamp (the load yields its flow), "
                                         "ignore (the paper's linear model as written). Default: the spec's "
                                         "load.cavitation (cavity).")
    ] = None,
    output_format: Annotated[str, _format_option(SUMMARY_FORMATS, "text or json (SI).")] = "text",
    output: Annotated[str | None, _output_option()] = None,
    trace: Annotated[bool, typer.Option("--trace", help="Include the time trace in the JSON output.")] = False,
    samples: Annotated[
        int | None, typer.Option(min=2, max=2_000_001, metavar="N", help="Samples in the trace (default: "
                                    "400 per period, at most 2,000,001).")
    ] = None,
    csv_file: Annotated[
        str | None, typer.Option("--csv", metavar="FILE", help="Write the trace (t, omega, P_B, state) as CSV, "
                                    "SI ('-': standard output).")
    ] = None,
    plot: Annotated[
        Path | None, typer.Option(metavar="FILE", help="Plot speed [rpm] and load pressure against time "
                                     "(.png, .svg, .pdf).")
    ] = None,
    start_angle: Annotated[
        str | None, typer.Option(metavar="ANGLE", help="Piston model: the rotor angle at breakaway, e.g. '10 deg' "
                                    "(the rotor breaks away there in its own start state).")
    ] = None,
    worst_angle: Annotated[bool, typer.Option("--worst-angle", help="Piston model: break away at the angle with the "
                                              "deepest first trough (searched over one piston pitch).")] = False,
    compare: Annotated[
        str | None, typer.Option(metavar="RUN.csv", help="A start-up measured on the rig at this point: overlay it "
                                    "and report the errors (the simulation runs as long as the run).")
    ] = None,
    breakaway_time: Annotated[
        str | None, typer.Option(metavar="TIME|auto", help="Breakaway on the run's time axis ('0.12 s', or auto "
                                    "from the speed leaving zero; default: the run's t = 0).")
    ] = None,
    step: Annotated[
        list[str] | None, typer.Option("--step", metavar="'TIME: FLOW'", help="Step the load flow at a time, "
                                          "such as '0.5 s: 20 L/min', or ramp it, '1 s: 30 L/min over 0.2 s' "
                                          "(repeatable; the stick-slip and piston models; replaces the point's load_steps).")
    ] = None,
    from_steady: Annotated[bool, typer.Option("--from-steady", help="Start from the steady state at the point's "
                                              "load flow instead of breakaway (a running machine).")] = False,
) -> None:
    """Time response after breakaway: the start-up curve, and creep as it happens."""
    from hydrocreep.studies.simulate import needs_numerical_engine, run_simulation

    _check_plot(plot)
    loaded = _load(spec)
    on_stderr = _report_on_stderr(output, output_format, csv_file)
    # the measured run is read as well: nothing may be written over it
    _check_outputs(loaded.files | ({compare} if compare is not None else set()), csv=csv_file, plot=plot,
                   output=output, report_on_stderr=on_stderr)
    measured = None
    if compare is not None:
        from hydrocreep.studies.rig import read_run

        measured = read_run(compare, point, _breakaway_option(breakaway_time))
    seconds = _quantity_option(duration, "time", "--duration") if duration is not None else None
    if seconds is not None and seconds <= 0:
        from hydrocreep.errors import InputError

        raise InputError("--duration must be positive")
    if measured is not None:
        from hydrocreep.studies.rig import comparison_duration

        seconds = comparison_duration(measured, seconds)
    angle = _quantity_option(start_angle, "angle", "--start-angle") if start_angle is not None else None
    from hydrocreep.engines.load_changes import parse_load_step

    steps = [parse_load_step(text) for text in step] if step else None   # None: the point's own load_steps
    options: dict[str, Any] = {"point": point, "model": model, "cavitation": cavitation, "duration": seconds,
                               "samples": samples, "start_angle": angle, "worst_angle": worst_angle,
                               "steady_start": from_steady, "load_steps": steps}
    if needs_numerical_engine(loaded.spec, Model(model)) and sys.stderr.isatty():
        from rich.progress import Progress

        # on stderr, so that stdout (a JSON document, a CSV) stays clean; it advances with
        # the simulated time
        with Progress(console=_console(stderr=True), transient=True) as bar:
            task = bar.add_task("simulating", total=1.0)
            result = run_simulation(loaded, **options, progress=lambda done: bar.update(task, completed=done))
    else:
        result = run_simulation(loaded, **options)
    from hydrocreep.report.simulation import render_simulation_json, render_trace_csv, simulation_renderables

    comparison = None
    if measured is not None:
        from hydrocreep.studies.rig import compare_run

        comparison = compare_run(measured, result.time, result.speed, result.pressure)
    if csv_file is not None:
        _emit(render_trace_csv(result), csv_file, "--csv")
    if output_format == "json":
        _emit(render_simulation_json(result, loaded.spec.name, result.point, trace, comparison), output)
    else:
        renderables = simulation_renderables(result, loaded.spec.name)
        if comparison is not None:
            from hydrocreep.report.rig import comparison_renderables

            renderables += comparison_renderables(comparison)
        _emit_renderables(renderables, output, on_stderr)
    if plot is not None:
        from hydrocreep.report.plots import plot_simulation

        plot_simulation(result, loaded.spec.name, plot, comparison)
        _written(plot)


def _quantity_option(text: str, dimension: str, option: str) -> float:
    """An option's value with its unit, in SI, read as the spec reads values."""
    from hydrocreep.errors import InputError
    from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity

    try:
        return parse_quantity(text, DIMENSIONS[dimension])
    except UnitError as error:
        raise InputError(f"{option}: {error}") from None


def _breakaway_option(text: str | None) -> float | str | None:
    """``--breakaway-time``: None, ``auto`` or a time with its unit, [s]."""
    if text is None or text.strip() == "auto":
        return None if text is None else "auto"
    return _quantity_option(text, "time", "--breakaway-time")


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
) -> None:
    """Fit unknown coefficients to start-ups measured on the rig, with their uncertainty."""
    import datetime

    from hydrocreep.errors import InputError
    from hydrocreep.gate.fitted_spec import fitted_spec_problems
    from hydrocreep.report.outputs import check_outputs
    from hydrocreep.report.rig import fit_renderables, render_fit_json
    from hydrocreep.studies.fit import fit_runs, fitted_spec_text
    from hydrocreep.studies.rig import read_run, read_run_list

    loaded = _load(spec)
    chosen = point if point is not None else loaded.spec.operating_points[0].name
    default_breakaway = _breakaway_option(breakaway_time)
    listed = [(path, chosen, default_breakaway) for path in runs or []]
    if run_list is not None:
        listed += [(path, named or chosen, when if when is not None else default_breakaway)
                   for path, named, when in read_run_list(run_list)]
    if not listed:
        raise InputError("name the runs: RUN.csv ... or --runs RUNS.yaml")
    files = {path for path, _, _ in listed} | ({run_list} if run_list else set())
    check_outputs(_destinations(output, write=write), loaded.files | files, force=force, new_only={"--write"})
    measured = [read_run(path, named, when) for path, named, when in listed]
    names = [name for name in params.split(",") if name.strip()]
    # an instant detected from the speed is fitted with the coefficients, so that it biases none
    with _working(f"fitting {', '.join(names)} to {len(measured)} run(s)"):
        result = fit_runs(loaded.spec, measured, names, cavitation=cavitation, loss=loss,
                          fit_breakaway=any(when == "auto" for _, _, when in listed))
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
        _emit_renderables(fit_renderables(result), output)


@_command()
def schema(output: Annotated[str | None, _output_option("Write the schema to FILE ('-': standard output).")] = None) -> None:
    """Print the JSON Schema of the spec format (for editors and validators)."""
    import json

    from hydrocreep.specfile.schema import spec_json_schema

    if output is not None:
        _check_outputs(set(), output=output)
    _emit(json.dumps(spec_json_schema(), indent=2) + "\n", output)


@_command()
def init(
    path: Annotated[str, typer.Argument(metavar="FILE", help="Where to write the example spec ('-': standard "
                                        "output).")] = "spec.yaml",
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Write a commented example spec to start a design from."""
    from importlib.resources import files

    from hydrocreep.report.outputs import STDOUT, check_output, write_output

    template = files("hydrocreep").joinpath("templates/spec.yaml").read_text(encoding="utf-8")
    if path == STDOUT:
        sys.stdout.write(template)
        return
    check_output(path, "", exists_ok=force)
    write_output(path, template)
    typer.echo(f"judge it with: hydrocreep judge {path}", err=True)


#: The collector's first-generation threshold for a command (Python's default is 700). A judge of
#: a folder keeps every spec it reads, tens of thousands of long-lived objects, and the default
#: collected them over and over: a fifth of judging 1,000 specs (benchmarks/run.py). The objects
#: are acyclic data, so collecting less often costs little memory.
GC_THRESHOLD = (50_000, 20, 20)


def main() -> None:
    gc.set_threshold(*GC_THRESHOLD)
    app()

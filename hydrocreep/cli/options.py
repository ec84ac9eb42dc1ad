"""The options and arguments the commands share (spec paths, --format, --output, --workers, ranges
with units) and where their reports go (the console, a file, standard output)."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
import os
import sys
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, cast

import typer

from hydrocreep.report.registry import judge_formats

if TYPE_CHECKING:
    from rich.console import Console

    from hydrocreep.specfile.loader import LoadedSpec


# Least width for tables when output is not a terminal (CI logs).
_PIPE_WIDTH = 160

JUDGE_FORMATS = judge_formats()
RATING_FORMATS = ("text", "json", "csv", "markdown")
TABLE_FORMATS = ("text", "json", "csv")
SUMMARY_FORMATS = ("text", "json")
COLOR_MODES = ("auto", "always", "never")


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


def _fidelity_option(help: str, metavar: str = "[linear|nonlinear]") -> Any:
    """``--fidelity``: one of the fidelities (piston too, which a study may refuse with its
    reason), ``help`` saying what each gives; None when not given (the config's, else the default)."""
    return typer.Option("--fidelity", metavar=metavar, callback=_choice("--fidelity", ("linear", "nonlinear", "piston")),
                        help=help)


def _units_option(what: str = "the numbers printed") -> Any:
    from hydrocreep.model.modes import UNIT_SYSTEMS

    return typer.Option("--units", metavar="[" + "|".join(UNIT_SYSTEMS) + "]", callback=_choice("--units", UNIT_SYSTEMS),
                        help=f"The units of {what}: si (Pa, m^3/s, rad/s, rad, N*m), engineering (MPa, L/min, "
                             "rpm, deg, N*m: the default), imperial (psi, US gpm, rpm, deg, lbf*ft, in^3). "
                             "JSON stays SI.", show_default=False)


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


def _progress(description: str, unit: str, shown: bool = True, replaces: Any = None, at_most: bool = False) -> Any:
    """A context giving a ``progress(done, total)`` callback for the core, drawn as a bar on
    stderr (:mod:`hydrocreep.report.progress`) once the work has run 2 s; on a terminal only, and
    only when ``shown`` (not with --quiet, nor with a JSON document on standard output); the
    callback is None otherwise, so that nothing is reported at all. ``replaces``: a spinner of
    :func:`_working` the bar takes the place of; ``at_most``: the total is a bound (a fit's)."""
    from hydrocreep.report.progress import progress_display

    return progress_display(description, unit, _console(stderr=True) if shown and sys.stderr.isatty() else None,
                            replaces=getattr(replaces, "stop", None), at_most=at_most)


def _json_to_stdout(output_format: str, output: str | None) -> bool:
    """Whether standard output holds a JSON document (then no progress is drawn beside it)."""
    return output_format == "json" and output in (None, "-")


def _written(path: Path | str) -> None:
    from hydrocreep.report.outputs import announce_written

    announce_written(path)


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

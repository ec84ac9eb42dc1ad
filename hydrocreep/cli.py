"""The ``hydrocreep`` command line: a thin layer over :mod:`hydrocreep.judge` and the reporters.

Exit codes of ``judge``: 0 every point passed, 1 a point failed the gate, 2 some input could
not be read or validated (the other files are still judged).
"""

from __future__ import annotations

import enum
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from hydrocreep import __version__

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


class OutputFormat(str, enum.Enum):
    text = "text"
    json = "json"


def _version(value: bool) -> None:
    if value:
        typer.echo(f"hydrocreep {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Show the version and exit.")
    ] = False,
) -> None:
    """Creep (stick-slip) check of hydraulic transformer designs."""


def _consoles() -> tuple[object, object]:
    """Consoles for stdout and stderr, at least _PIPE_WIDTH wide when not a terminal,
    so that tables in CI logs keep one row per line."""
    from rich.console import Console

    out, err = Console(), Console(stderr=True)
    if not out.is_terminal:
        out = Console(width=max(out.width, _PIPE_WIDTH))
    if not err.is_terminal:
        err = Console(stderr=True, width=max(err.width, _PIPE_WIDTH))
    return out, err


@app.command()
def judge(
    paths: Annotated[
        list[Path],
        typer.Argument(help="Spec files, or folders searched recursively for *.yaml / *.yml.", show_default=False),
    ],
    output_format: Annotated[
        OutputFormat, typer.Option("--format", "-f", help="text: tables; json: one JSON document in SI units.")
    ] = OutputFormat.text,
    min_margin: Annotated[
        Optional[float],
        typer.Option("--min-margin", min=0.0, help="Pass only points with Z/Z0 >= this; overrides each spec's gate."),
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Show only designs with a failing point.")] = False,
) -> None:
    """Judge each operating point of the designs: does the rotor creep, and by what margin?

    Exit code 0 when every point is stable with enough margin, 1 when a point fails the gate,
    2 when an input could not be read or validated.
    """
    from hydrocreep.judge import judge_paths

    report = judge_paths(paths, min_margin)
    if output_format is OutputFormat.json:
        from hydrocreep.report.json_report import render_json

        sys.stdout.write(render_json(report) + "\n")
        for problem in report.problems:
            sys.stderr.write(f"{problem}\n")
    else:
        from hydrocreep.report.text import render_text

        out, err = _consoles()
        render_text(report, out, err, quiet=quiet)  # type: ignore[arg-type]
    raise typer.Exit(report.exit_code)


@app.command()
def schema() -> None:
    """Print the JSON Schema of the spec format (for editors and validators)."""
    import json

    from hydrocreep.spec.models import DesignSpec

    document = DesignSpec.model_json_schema()
    document["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    document["title"] = "hydrocreep design spec (format v1)"
    sys.stdout.write(json.dumps(document, indent=2) + "\n")


@app.command()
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

"""The ``hydrocreep`` command line: a thin layer over :mod:`hydrocreep.judge` and the reporters.

Exit codes of ``judge``: 0 every point passed, 1 a point failed the gate, 2 some input could
not be read or validated (the other files are still judged).
"""

from __future__ import annotations

import enum
import os
import sys
from pathlib import Path
from typing import IO, TYPE_CHECKING, Annotated, Any, Optional

import typer

from hydrocreep import __version__

if TYPE_CHECKING:
    from rich.console import Console

    from hydrocreep.judge import JudgeReport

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
) -> None:
    """Creep (stick-slip) check of hydraulic transformer designs."""


def _console(stderr: bool, color: ColorMode) -> Console:
    """A console for stdout or stderr, at least _PIPE_WIDTH wide when not a terminal, so that
    tables in CI logs keep one row per line. ``auto`` styles a terminal unless NO_COLOR is set
    (then no escape codes at all, not even bold)."""
    from rich.console import Console

    options: dict[str, Any] = {"stderr": stderr}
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


def _write(path: Path, text: str) -> None:
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as error:
        typer.echo(f"{path}: cannot write the report: {error.strerror or error}", err=True)
        raise typer.Exit(2) from None


@app.command()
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
) -> None:
    """Judge each operating point of the designs: does the rotor creep, and by what margin?

    Exit code 0 when every point is stable with enough margin, 1 when a point fails the gate,
    2 when an input could not be read or validated.
    """
    from hydrocreep.judge import judge_paths
    from hydrocreep.report.text import render_problems, render_text

    if output_format is None:
        output_format = OutputFormat.github if os.environ.get("GITHUB_ACTIONS") == "true" else OutputFormat.text
    report = judge_paths(paths, min_margin)
    out, err = _console(False, color), _console(True, color)

    if output_format in (OutputFormat.text, OutputFormat.github):
        render_text(report, out, err, quiet=quiet)
        if output_format is OutputFormat.github:
            from hydrocreep.report.github import markdown_summary, render_github

            sys.stdout.flush()
            out.file.write(render_github(report))
            summary = markdown_summary(report)
            step_summary = os.environ.get("GITHUB_STEP_SUMMARY")
            if step_summary:
                with open(step_summary, "a", encoding="utf-8") as handle:
                    handle.write(summary)
            if output is not None:
                _write(output, summary)
        elif output is not None:
            from io import StringIO

            buffer = StringIO()
            render_text(report, _plain_console(buffer), _plain_console(buffer), quiet=quiet)
            _write(output, buffer.getvalue())
    else:
        rendered = _render_machine(report, output_format)
        if output is None:
            sys.stdout.write(rendered)
            render_problems(report, err)
        else:
            _write(output, rendered)
            render_text(report, out, err, quiet=quiet)
    raise typer.Exit(report.exit_code)


def _plain_console(file: IO[str]) -> Console:
    from rich.console import Console

    return Console(file=file, width=_PIPE_WIDTH, no_color=True, color_system=None, force_terminal=False)


@app.command()
def schema() -> None:
    """Print the JSON Schema of the spec format (for editors and validators)."""
    import json

    from hydrocreep.spec.models import DesignSpec

    document = DesignSpec.model_json_schema()
    # resolved by the loader before validation, so not a model field
    document["properties"] = {
        "extends": {"type": "string", "description": "base spec to deep-merge this file over (path relative to this file)"},
        **document["properties"],
    }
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

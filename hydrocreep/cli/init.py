"""``hydrocreep init``: a commented example spec to start a design from."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
import sys
from typing import Annotated

import typer

from hydrocreep.cli.base import _command


@_command()
def init(
    path: Annotated[str, typer.Argument(metavar="FILE", help="Where to write the example spec ('-': standard "
                                        "output).")] = "spec.yaml",
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
) -> None:
    """Write a commented example spec to start a design from.

    \f
    Parameters
    ----------
    path
        FILE, where the example spec is written ('-': standard output)
    force
        ``--force``, whether an existing file is replaced
    """
    from importlib.resources import files

    from hydrocreep.report.outputs import STDOUT, check_output, write_output

    template = files("hydrocreep").joinpath("templates/spec.yaml").read_text(encoding="utf-8")
    if path == STDOUT:
        sys.stdout.write(template)
        return
    check_output(path, "", exists_ok=force)
    write_output(path, template)
    typer.echo(f"judge it with: hydrocreep judge {path}", err=True)

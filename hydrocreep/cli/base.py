"""The command line's frame: the typer application, its error contract (a user's mistake exits 2
with its message, a fault of hydrocreep exits 2 with one line) and the options every command
shares (--version, --debug)."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
import functools
import os
from collections.abc import Callable
from typing import Annotated, Any

import typer

from hydrocreep import __version__
from hydrocreep.cli.options import _console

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


#: Set to 1 to see the traceback of an internal error (as does ``hydrocreep --debug``).
DEBUG_VARIABLE = "HYDROCREEP_DEBUG"

_debug = False


#: Each subcommand's name and options for ``app.command``, by the function :func:`_command` made.
_COMMAND_OPTIONS: dict[Callable[..., None], tuple[tuple[Any, ...], dict[str, Any]]] = {}


def _command(*args: Any, **kwargs: Any) -> Callable[[Callable[..., None]], Callable[..., None]]:
    """A subcommand, as ``app.command`` takes its name and options, with the error contract of
    every subcommand: a :class:`~hydrocreep.errors.HydrocreepError` is the user's mistake,
    printed as its message; anything else is a fault of hydrocreep, printed as one line
    "internal error: ..." (the traceback with ``--debug`` or $HYDROCREEP_DEBUG); both exit with
    2, never 0 or 1. :func:`register` puts it on the application."""

    def command(function: Callable[..., None]) -> Callable[..., None]:
        @functools.wraps(function)
        def guarded(*positional: Any, **named: Any) -> None:
            from hydrocreep.report.workflow_log import guarded_output

            with guarded_output():  # under GitHub Actions no line of a spec's text runs as a command
                _run_guarded(function, positional, named)

        kwargs.setdefault("short_help", _summary(function.__doc__))
        _COMMAND_OPTIONS[guarded] = (args, kwargs)
        return guarded

    return command


def register(command: Callable[..., None]) -> None:
    """Put a subcommand made by :func:`_command` on the application (the help lists them in the
    order they are registered).

    Parameters
    ----------
    command
        a subcommand :func:`_command` made
    """
    args, kwargs = _COMMAND_OPTIONS[command]
    app.command(*args, **kwargs)(command)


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
            from hydrocreep.specfile.problems import pointed_excerpt

            for problem in error.problems:
                _error_line(printable(str(problem)))
                for line in pointed_excerpt(problem):
                    typer.echo(line, err=True)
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


def _supply_note(spec: Any, command: str, units: str | None) -> None:
    """Say on stderr that ``command`` rated ``spec`` at its set supply pressure where the spec
    has a first-order ``supply:`` (:func:`hydrocreep.report.switch_on.supply_not_modelled`), in
    the unit system ``units``, wrapped as every message on stderr is (:func:`_error_line`). Called once the study has rated: a run refused (exit 2) rated nothing
    at any pressure, and says only why it was refused."""
    if spec.supply is None:
        return
    from hydrocreep.report.switch_on import supply_not_modelled
    from hydrocreep.report.unit_systems import using

    with using(units):
        _error_line(f"note: {supply_not_modelled(spec.supply.time_constant, command)}")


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

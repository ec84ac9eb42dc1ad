"""Output under GitHub Actions: no line the runner would execute unless it is one of ours.

The Actions runner reads every line of a step's output (a line ends at LF or CR) and executes
as a workflow command one that starts, after any leading white space (.NET's ``Trim``: every
Unicode space, U+00A0 and U+3000 as well as blanks), with ``::`` (``::error file=x::...``,
``::add-mask::``, ``::stop-commands::``), or one that holds the older prefix ``##[`` anywhere.
A spec is data: a design named ``::error file=x::pwned`` printed at the start of a line would
be run. Under Actions (``GITHUB_ACTIONS=true``) every command's standard output and error
therefore pass through :class:`CommandGuard` (so does ``--format github`` anywhere: the runner
reads it in a container step too), which writes a backslash before the ``::`` of
such a line and inside every ``##[`` (``##\\[``); the commands hydrocreep means to give are
written with :func:`write_commands`, past the guard.
Inside a command's message and properties, the reporters escape with GitHub's own rules
(:func:`hydrocreep.report.github.escape_data`), so that no message can start a new line.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
from collections.abc import Iterator
from typing import IO, Any

__all__ = ["CommandGuard", "group_commands", "guarded_output", "neutralize", "under_actions", "write_commands"]

# A line's start (after LF or CR), its white space, then ``::``. White space: Python's \s but
# the line breaks (Unicode's White_Space, a superset of .NET's), and the zero-width characters
# that older runtimes also trimmed.
_BLANK = r"(?:[^\S\r\n]|[\u180e\u200b\ufeff])"
_COMMAND_START = re.compile(rf"(?:^|(?<=\r))({_BLANK}*)(?=::)", re.MULTILINE)
_OLD_PREFIX = "##["


def under_actions() -> bool:
    """Whether this process runs in a GitHub Actions step.

    Returns
    -------
    under_actions : bool
        bool
    """
    return os.environ.get("GITHUB_ACTIONS") == "true"


def neutralize(text: str) -> str:
    r"""``text`` with a backslash where the runner would read a command: before the ``::`` that
    starts a line after white space, and inside every ``##[``.

    Parameters
    ----------
    text
        the text to write

    Returns
    -------
    text : str
        the text, its commands neutralized

    Examples
    --------
    >>> neutralize("ok\n \u3000::error file=x::pwned\nsee ##[warning]x")
    'ok\n \u3000\\::error file=x::pwned\nsee ##\\[warning]x'
    """
    return _COMMAND_START.sub(lambda match: match.group(1) + "\\", text).replace(_OLD_PREFIX, "##\\[")


class CommandGuard:
    """A text stream that neutralizes command lines (:func:`neutralize`) before they reach
    ``stream``. Lines are held until complete, since a write may end mid-line."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream
        self._pending = ""
        self._at_line_start = True

    def _out(self, text: str) -> None:
        if text:
            self.stream.write(text)
            self._at_line_start = text.endswith("\n")

    def write(self, text: str) -> int:
        """Write ``text``, its complete lines neutralized (:func:`neutralize`); the rest held until its line ends.

        Parameters
        ----------
        text
            the text written

        Returns
        -------
        count : int
            the characters taken, ``len(text)``
        """
        self._pending += text
        complete, newline, rest = self._pending.rpartition("\n")
        if newline:
            self._out(neutralize(complete + newline))
            self._pending = rest
        return len(text)

    def writelines(self, lines: Any) -> None:
        """Write each of ``lines`` as :meth:`write` does.

        Parameters
        ----------
        lines
            the texts written
        """
        for line in lines:
            self.write(line)

    def write_commands(self, text: str) -> None:
        """Workflow commands hydrocreep means to give, written as they are, each at the start
        of a line.

        Parameters
        ----------
        text
            the workflow commands, a line each
        """
        self.flush()
        if not self._at_line_start:
            self._out("\n")
        self._out(text)

    def flush(self) -> None:
        """Write the line held, neutralized, and flush the stream."""
        if self._pending:
            self._out(neutralize(self._pending))
            self._pending = ""
        self.stream.flush()

    def __getattr__(self, name: str) -> Any:  # isatty, encoding, fileno, buffer: the stream's
        return getattr(self.stream, name)


def write_commands(text: str, stream: Any = None) -> None:
    """Write workflow commands to ``stream`` (standard output), past a :class:`CommandGuard`.

    Parameters
    ----------
    text
        the workflow commands, a line each
    stream
        the text stream, or None (standard output)
    """
    stream = sys.stdout if stream is None else stream
    if not text:
        return
    past_guard = getattr(stream, "write_commands", None)   # a guard, or a stream that wraps one
    if callable(past_guard):
        past_guard(text)
    else:
        stream.write(text)


@contextlib.contextmanager
def guarded_output(always: bool = False) -> Iterator[None]:
    """Standard output and error behind a :class:`CommandGuard` while in a GitHub Actions
    step, or ``always`` (output for the runner, such as ``--format github`` in a container step,
    whose environment lacks ``GITHUB_ACTIONS``); as they are elsewhere. In a step, a command's
    output is guarded from its start (:func:`hydrocreep.cli.base._command`): ``always`` adds no
    second guard there, which would neutralize the commands the first lets past.

    Parameters
    ----------
    always
        whether the output is guarded outside a GitHub Actions step too

    Yields
    ------
    nothing : None
        the block in which the output is guarded
    """
    already = isinstance(sys.stdout, CommandGuard) or (always and under_actions())
    if already or not (always or under_actions()):
        yield
        return
    saved = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = CommandGuard(sys.stdout), CommandGuard(sys.stderr)
    try:
        yield
    finally:
        guards = sys.stdout, sys.stderr
        sys.stdout, sys.stderr = saved
        for guard in guards:
            guard.flush()


def group_commands(title: str) -> tuple[str, str]:
    """The lines that open and close a log group titled ``title`` (escaped as a message).

    Parameters
    ----------
    title
        the group's title

    Returns
    -------
    start : str
        the line that opens the group
    end : str
        the line that closes it
    """
    from hydrocreep.report.github import escape_data

    return f"::group::{escape_data(title)}\n", "::endgroup::\n"

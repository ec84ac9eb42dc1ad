"""Writing output files safely: checked before any work, never over an input, never half-written.

- :func:`check_outputs` runs before a command computes anything, with every file the command
  reads and every destination it writes, so that a report, a CSV or a plot that cannot be
  written stops the command at once, before another file was written. Each destination goes
  through :func:`check_output`, which refuses a missing folder, a folder in place of a file,
  any file the command reads (the spec judged, every base it ``extends``, a measured run, a
  list of runs), and, unless forced, a ``.yaml`` report inside a folder being judged (the next
  run would take it for a spec); and no two destinations may be one file, or both standard
  output (two documents mixed in one stream).
- :func:`write_atomically` writes a temporary file beside the target and renames it into
  place when it is complete: a full disk or an interrupted run leaves the old file (or none),
  never a truncated one. :func:`append_atomically` does the same for a file that grows (the
  GitHub job summary).
- :func:`write_output` writes a file the user asked for that way and says so on stderr
  (``wrote FILE``, the one place that line comes from; :func:`announce_written` for a file
  another library wrote, such as a plot).
- :func:`tolerate_closed_stdout` lets a command finish when its reader stops reading
  (``| head -1``): what is left for standard output is dropped, the files asked for are still
  written and the exit code still reports the verdict.
"""

from __future__ import annotations

import contextlib
import os
import stat
import sys
import tempfile
from collections.abc import Collection, Iterable, Iterator, Mapping
from typing import IO, Any

from hydrocreep.errors import OutputError
from hydrocreep.specfile.yaml_source import is_spec_name

__all__ = [
    "STDOUT",
    "announce_written",
    "append_atomically",
    "atomic_path",
    "check_output",
    "check_outputs",
    "tolerate_closed_stdout",
    "write_atomically",
    "write_output",
]

#: The path that means standard output.
STDOUT = "-"


def _real(path: str | os.PathLike[str]) -> str:
    return os.path.realpath(os.fspath(path))


def check_output(
    path: str | os.PathLike[str], option: str, inputs: Iterable[str] = (), judged_folders: Iterable[str] = (),
    force: bool = False, *, exists_ok: bool = True,
) -> None:
    """Raise :class:`OutputError` unless ``path`` can and may be written by ``option``.

    ``inputs`` are the files the command reads, ``judged_folders`` the folders it searches for
    specs (both as given; compared by real path); ``force`` allows a spec-named file among them.
    With ``exists_ok=False`` an existing file (or link) is refused: the user's file, which
    ``--force`` alone may replace.

    Parameters
    ----------
    path
        the file to write
    option
        the option that names it (``--output``), for the message
    inputs
        the files the command reads
    judged_folders
        the folders it searches for specs
    force
        whether a spec-named file among them may be written
    exists_ok
        whether an existing file may be replaced
    """
    name = os.fspath(path)
    if name == STDOUT:
        return
    shown = f"{option} {name}" if option else name  # an output named by an argument has no option
    folder = os.path.dirname(name) or "."
    if not os.path.isdir(folder):
        raise OutputError(f"{shown}: the folder {folder!r} does not exist")
    if os.path.isdir(name):
        raise OutputError(f"{shown}: is a folder; name a file")
    if os.path.exists(name) and not stat.S_ISREG(os.stat(name).st_mode):
        raise OutputError(f"{shown}: is not a regular file")
    real = _real(name)
    if real in {_real(item) for item in inputs}:
        raise OutputError(f"{shown}: refusing to write over {_what_is_read(name)} this command reads")
    if not exists_ok and os.path.lexists(name):
        raise OutputError(f"{shown}: already exists; add --force to overwrite it")
    if not force and is_spec_name(name):
        for judged in judged_folders:
            top = _real(judged)
            if os.path.commonpath([top, real]) == top:
                raise OutputError(
                    f"{shown}: would put a .yaml/.yml file into the folder being judged ({judged}), where the "
                    "next run would take it for a spec; write it elsewhere, or add --force")
    if os.path.exists(name) and not os.access(name, os.W_OK):
        raise OutputError(f"{shown}: is not writable")


def _what_is_read(name: str) -> str:
    return "a spec" if is_spec_name(name) else "a file"


def check_outputs(
    destinations: Mapping[str, str | os.PathLike[str] | None], inputs: Iterable[str] = (),
    judged_folders: Iterable[str] = (), force: bool = False, *, new_only: Collection[str] = (),
) -> None:
    """Check every destination of a command at once, before it does any work.

    ``destinations`` maps each option (``--output``, ``--csv``, ...) to the path it writes
    (``-``: standard output; None: not asked for), including the report's own destination
    (standard output unless ``--output`` names a file). Each is checked by
    :func:`check_output` against ``inputs`` (every file the command reads); the options in
    ``new_only`` may not replace an existing file unless ``force``. Two destinations that are
    one file (by real path, so also through a link) or both standard output are refused.

    Parameters
    ----------
    destinations
        option -> the path it writes (``-``: standard output; None: not asked for)
    inputs
        every file the command reads
    judged_folders
        the folders it searches for specs
    force
        whether a spec-named or existing file may be replaced
    new_only
        the options that may not replace an existing file unless ``force``
    """
    inputs = list(inputs)
    judged = list(judged_folders)
    taken: dict[str, str] = {}
    for option, path in destinations.items():
        if path is None:
            continue
        name = os.fspath(path)
        check_output(name, option, inputs, judged, force, exists_ok=force or option not in new_only)
        key = STDOUT if name == STDOUT else _real(name)
        if key in taken:
            where = "standard output" if key == STDOUT else name
            raise OutputError(f"{taken[key]} and {option} both write to {where}, which would keep only one of them "
                              "or mix two documents; send one of them elsewhere")
        taken[key] = option


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[str]:
    """A temporary path beside ``path`` (same folder, same suffix) to write to; renamed onto
    ``path`` when the block ends without an exception, removed otherwise.

    Parameters
    ----------
    path
        the file to write

    Yields
    ------
    temporary : str
        the temporary path to write to
    """
    target = os.fspath(path)
    folder = os.path.dirname(target) or "."
    suffix = os.path.splitext(target)[1]
    handle, temporary = tempfile.mkstemp(prefix=".hydrocreep-", suffix=suffix, dir=folder)
    os.close(handle)
    try:
        yield temporary
        mode = stat.S_IMODE(os.stat(target).st_mode) if os.path.exists(target) else 0o666 & ~_umask()
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current


def write_atomically(path: str | os.PathLike[str], text: str | Iterable[str], option: str = "") -> None:
    """Write ``text`` (UTF-8; a string, or its pieces one after the other, so that a large
    output is never held whole) to ``path`` all at once, or leave ``path`` as it was.

    Parameters
    ----------
    path
        the file to write
    text
        the text, or its pieces in order
    option
        the option that names it, for a message
    """
    try:
        with atomic_path(path) as temporary, \
                open(temporary, "w", encoding="utf-8", errors="surrogateescape", newline="") as handle:
            for piece in ([text] if isinstance(text, str) else text):
                handle.write(piece)
            handle.flush()
            os.fsync(handle.fileno())
    except OSError as error:
        raise OutputError(f"{option + ' ' if option else ''}{os.fspath(path)}: cannot write: "
                          f"{error.strerror or error}") from None


def announce_written(path: str | os.PathLike[str]) -> None:
    """Say on stderr that ``path`` was written: ``wrote FILE`` (stdout may be a document).

    Parameters
    ----------
    path
        the file written
    """
    sys.stderr.write(f"wrote {os.fspath(path)}\n")
    sys.stderr.flush()


def write_output(path: str | os.PathLike[str], text: str | Iterable[str], option: str = "") -> None:
    """Write a file the user named (:func:`write_atomically`) and say so on stderr.

    Parameters
    ----------
    path
        the file to write
    text
        the text, or its pieces in order
    option
        the option that names it, for a message
    """
    write_atomically(path, text, option)
    announce_written(path)


def append_atomically(path: str | os.PathLike[str], text: str, option: str = "") -> None:
    """Append ``text`` to ``path`` (created if missing): the old content and the new one are
    written to a temporary file that replaces ``path``, so a failure leaves it as it was.

    Parameters
    ----------
    path
        the file to append to
    text
        the text appended
    option
        the option that names it, for a message
    """
    name = os.fspath(path)
    try:
        with open(name, encoding="utf-8", errors="surrogateescape") as handle:
            old = handle.read()
    except FileNotFoundError:
        old = ""
    except OSError as error:
        raise OutputError(f"{option + ' ' if option else ''}{name}: cannot read: {error.strerror or error}") from None
    write_atomically(name, old + text, option)


class _ClosedPipeTolerant:
    """A text stream that forwards to ``stream`` until its reader has gone (a broken pipe),
    and then drops what is written: a reader that stops early is not a failure."""

    def __init__(self, stream: IO[str]) -> None:
        self._stream = stream
        self.reader_gone = False

    def _gone(self) -> None:
        self.reader_gone = True
        # the interpreter flushes stdout once more at exit: let that go nowhere, quietly
        with contextlib.suppress(OSError, ValueError, AttributeError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)

    def write(self, text: str) -> int:
        if not self.reader_gone:
            try:
                return self._stream.write(text)
            except BrokenPipeError:
                self._gone()
        return len(text)

    def flush(self) -> None:
        if not self.reader_gone:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._gone()

    def write_commands(self, text: str) -> None:
        """Workflow commands past the stream it wraps, when that is a guard of the Actions log
        (:mod:`hydrocreep.report.workflow_log`); plain text otherwise."""
        if not self.reader_gone:
            try:
                past_guard = getattr(self._stream, "write_commands", None)
                past_guard(text) if callable(past_guard) else self._stream.write(text)
            except BrokenPipeError:
                self._gone()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


@contextlib.contextmanager
def tolerate_closed_stdout() -> Iterator[None]:
    """Within the block, standard output whose reader has gone takes writes and drops them
    (also at the final flush), instead of raising :class:`BrokenPipeError` in the middle of a
    command.

    Yields
    ------
    nothing : None
        the block in which a closed standard output is tolerated
    """
    original = sys.stdout
    guarded = _ClosedPipeTolerant(original)
    sys.stdout = guarded
    try:
        yield
    finally:
        guarded.flush()  # before the exit code is settled: a pipe found closed here is dropped too
        sys.stdout = original

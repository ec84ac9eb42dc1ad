"""A project's defaults for ``judge`` (and its ``units`` for every command that prints a
study: :func:`chosen_units`): ``[tool.hydrocreep]`` in a ``pyproject.toml``, or a
``hydrocreep.toml`` (its keys at the top level), set once per repository.

The config is the nearest one above the judged paths: their common folder, then its parents up
to the top of the git repository that holds them; without a repository, the common folder
alone (never a folder above the project, such as the home folder above an unpacked export). In
each folder a
``hydrocreep.toml`` first, then a ``pyproject.toml`` that has a ``[tool.hydrocreep]`` table
(parsed as TOML: a header, an inline table or dotted keys alike). ``--config FILE`` names one instead and ``--no-config`` reads none. A value is taken as if it
were given on the command line, and the command line overrides it. Keys:

- ``min-margin`` (number > 0), ``max-creep-probability`` (0..1), ``fidelity`` (linear,
  nonlinear, piston), ``units`` (si, engineering, imperial): as the options of the same names;
- ``exclude`` (list of globs), ``extends-root`` (a folder), ``baseline`` (a judge --format json
  report): paths relative to the config file's folder;
- ``severity``, a table of rule ids and severities (``error``, ``warning``, ``info``, ``ignore``;
  :mod:`hydrocreep.gate.severity`): ``[tool.hydrocreep.severity]`` with ``cavitation = "ignore"``.

An unknown key or a wrong value is an error located at its line, as a spec's are.
"""

from __future__ import annotations

import difflib
import os
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

from hydrocreep.errors import InputError
from hydrocreep.model.modes import Fidelity
from hydrocreep.specfile.problems import SpecError, SpecProblem
from hydrocreep.specfile.yaml_source import TextKind, read_text

__all__ = ["KEYS", "ProjectConfig", "chosen_units", "find_config", "judged_folders", "project_config", "project_root", "read_config", "repository_top"]

KEYS = ("min-margin", "max-creep-probability", "fidelity", "units", "exclude", "extends-root", "baseline", "severity")
PYPROJECT, OWN_FILE = "pyproject.toml", "hydrocreep.toml"
_TABLE = "tool.hydrocreep"
#: Largest config file read [bytes]; a pyproject.toml is a few kB.
MAX_CONFIG_BYTES = 1024 * 1024
CONFIG_TEXT = TextKind("config", "a TOML config", MAX_CONFIG_BYTES)


@dataclass(frozen=True)
class ProjectConfig:
    """The values a config file gives (None: not given), paths resolved from its folder."""

    path: str
    in_pyproject: bool
    min_margin: float | None = None
    max_creep_probability: float | None = None
    fidelity: Fidelity | None = None
    units: str | None = None
    exclude: tuple[str, ...] = ()
    extends_root: str | None = None
    baseline: str | None = None
    #: the ``severity`` table: rule id -> severity (:mod:`hydrocreep.gate.severity`)
    severity: dict[str, str] = field(default_factory=dict)
    given: tuple[str, ...] = field(default=())

    def describe(self) -> str:
        """``pyproject.toml [tool.hydrocreep]``, or the hydrocreep.toml's path.

        Returns
        -------
        description : str
            the config's place, as a message names it
        """
        return f"{self.path} [{_TABLE}]" if self.in_pyproject else self.path


def judged_folders(paths: Sequence[str]) -> list[str]:
    """The folder of each judged path, absolute: a folder itself, a file's folder, the working
    folder for standard input (``-``) or for no path.

    Parameters
    ----------
    paths
        the paths judged, as named

    Returns
    -------
    folders : list[str]
        list of absolute folders, one a path
    """
    folders = []
    for path in paths:
        if path == "-":
            folders.append(os.path.abspath(os.curdir))
        elif os.path.isdir(path):
            folders.append(os.path.abspath(path))
        else:
            folders.append(os.path.dirname(os.path.abspath(path)))
    return folders or [os.path.abspath(os.curdir)]


def repository_top(folder: str) -> str | None:
    """The top of the git repository that holds ``folder`` (the nearest folder, itself or
    above, with a ``.git``), or None outside any.

    Parameters
    ----------
    folder
        a folder

    Returns
    -------
    top : str | None
        the repository's top folder, or None
    """
    while True:
        if os.path.exists(os.path.join(folder, ".git")):
            return folder
        parent = os.path.dirname(folder)
        if parent == folder:
            return None
        folder = parent


def _search_bounds(paths: Sequence[str]) -> tuple[str, str]:
    """Where the config search starts (the judged paths' common folder) and the last folder it
    looks in: their repository's top, or without a repository the common folder itself (a
    ``git archive`` export, an unpacked sdist: what lies above is not the project's). Paths in
    two repositories, or in one and outside it, have no one config: an :class:`InputError`."""
    folders = judged_folders(paths)
    tops = {repository_top(folder) for folder in folders}
    if len(tops) > 1:
        named = ", ".join(sorted(_shown(top) if top else "outside any" for top in tops))
        raise InputError(f"the paths judged lie in different repositories ({named}): no one project config applies; "
                         "judge each apart, name the config with --config, or read none with --no-config")
    start = os.path.commonpath(folders)
    top = tops.pop()
    return start, top if top is not None else start


def _parsed(path: str) -> dict[str, Any] | None:
    """A TOML file parsed (None: unreadable, or not valid TOML)."""
    import tomllib

    try:
        return tomllib.loads(read_text(path, CONFIG_TEXT))
    except (SpecError, tomllib.TOMLDecodeError):
        return None


def _has_table(path: str) -> bool:
    """Whether a pyproject.toml has a ``[tool.hydrocreep]`` table, however TOML writes it (a
    header, an inline table, dotted keys); one that cannot be parsed but names hydrocreep, or
    cannot be read at all (too large, not UTF-8), is taken, so that reading it reports its
    mistake rather than the run going on without the project's config."""
    document = _parsed(path)
    if document is None:
        try:
            return "hydrocreep" in read_text(path, CONFIG_TEXT)
        except SpecError:
            return True
    tool = document.get("tool")
    return isinstance(tool, dict) and "hydrocreep" in tool


def find_config(paths: Sequence[str]) -> str | None:
    """The config file for ``paths``, or None (see the module's docstring).

    Parameters
    ----------
    paths
        the paths judged

    Returns
    -------
    path : str | None
        the config file, or None
    """
    folder, last = _search_bounds(paths)
    while True:
        own = os.path.join(folder, OWN_FILE)
        if os.path.isfile(own):
            return own
        pyproject = os.path.join(folder, PYPROJECT)
        if os.path.isfile(pyproject) and _has_table(pyproject):
            return pyproject
        if folder == last:
            return None
        folder = os.path.dirname(folder)


def _shown(path: str) -> str:
    """A path as messages give it: relative to the working folder (``../pyproject.toml``)."""
    try:
        return os.path.relpath(path)
    except ValueError:  # another drive on Windows
        return path


_KEY_PART = r"""(?:[A-Za-z0-9_-]+|"[^"]*"|'[^']*')"""
_KEY = re.compile(rf"^\s*({_KEY_PART}(?:\s*\.\s*{_KEY_PART})*)\s*=")
_HEADER = re.compile(rf"^\s*\[\[?\s*({_KEY_PART}(?:\s*\.\s*{_KEY_PART})*)\s*\]")


def _dotted(key: str) -> tuple[str, ...]:
    """A TOML key's parts, unquoted: ``tool . "hydrocreep"`` is ("tool", "hydrocreep")."""
    return tuple(part.strip().strip("\"'") for part in re.findall(_KEY_PART, key))


def _key_paths(text: str) -> Iterator[tuple[int, tuple[str, ...], str]]:
    """Each table header and key of a TOML text: (line, its full dotted path, the line)."""
    current: tuple[str, ...] = ()
    for number, line in enumerate(text.splitlines(), start=1):
        header = _HEADER.match(line)
        if header:
            current = _dotted(header.group(1))
            yield number, current, line
            continue
        key = _KEY.match(line)
        if key is not None:
            yield number, current + _dotted(key.group(1)), line


def _line_of(text: str, path: tuple[str, ...]) -> int | None:
    """The first line that writes ``path`` (its header, or its key)."""
    return next((number for number, found, _ in _key_paths(text) if found == path), None)


def _key_lines(text: str, in_pyproject: bool) -> dict[str, int]:
    """The line of each key of the hydrocreep table (tomllib gives no locations), however the
    table is written: ``[tool.hydrocreep]``, dotted keys (``hydrocreep.min-margin = 1`` under
    ``[tool]``), an inline table (``hydrocreep = {min-margin = 1}``: each key at that line)."""
    table = ("tool", "hydrocreep") if in_pyproject else ()
    lines: dict[str, int] = {}
    for number, path, line in _key_paths(text):
        if path[:len(table)] == table and len(path) > len(table):
            lines.setdefault(path[len(table)], number)
        elif path == table:  # an inline table: its keys are on this line
            for inner in re.finditer(rf"[{{,]\s*({_KEY_PART})(?:\s*\.\s*{_KEY_PART})*\s*=", line):
                lines.setdefault(_dotted(inner.group(1))[0], number)
    return lines


def _problem(shown: str, message: str, line: int | None = None, key: str = "") -> SpecError:
    return SpecError([SpecProblem(shown, line, key, message)])


def _document(path: str, shown: str) -> tuple[dict[str, Any], str]:
    """The parsed TOML of a config file, and its text; a :class:`SpecError` when it cannot be
    read (missing, not a regular file, too large, not UTF-8) or is not TOML."""
    import tomllib

    try:
        text = read_text(path, CONFIG_TEXT)
    except SpecError as error:
        raise _problem(shown, error.problems[0].message, error.problems[0].line) from None
    try:
        return tomllib.loads(text), text
    except tomllib.TOMLDecodeError as error:
        found = re.search(r"at line (\d+)", str(error))
        raise _problem(shown, f"not valid TOML: {str(error).split(' (at line')[0]}",
                       int(found.group(1)) if found else None) from None


def _table(document: dict[str, Any], text: str, in_pyproject: bool, shown: str) -> dict[str, Any]:
    """The hydrocreep table of a parsed config (``tool.hydrocreep`` of a pyproject.toml, the
    whole of a hydrocreep.toml); a located :class:`SpecError` when ``tool`` or it is no table."""
    if not in_pyproject:
        return document
    tool = document.get("tool", {})
    if not isinstance(tool, dict):
        raise _problem(shown, f"expected a table, not {tool!r}", _line_of(text, ("tool",)), "tool")
    table = tool.get("hydrocreep", {})
    if not isinstance(table, dict):
        raise _problem(shown, f"expected a table, not {table!r}", _line_of(text, ("tool", "hydrocreep")), _TABLE)
    return table


def read_config(path: str) -> ProjectConfig:
    """Read and check a config file; a :class:`SpecError` locates each mistake.

    Parameters
    ----------
    path
        the config file (a ``pyproject.toml`` or a ``hydrocreep.toml``)

    Returns
    -------
    config : ProjectConfig
        checked
    """
    shown = _shown(path)
    in_pyproject = os.path.basename(path) == PYPROJECT
    document, text = _document(path, shown)
    table = _table(document, text, in_pyproject, shown)
    prefix = f"{_TABLE}." if in_pyproject else ""
    lines = _key_lines(text, in_pyproject)
    problems = []
    values: dict[str, Any] = {}
    for key, value in table.items():
        line = lines.get(key)
        if key not in KEYS:
            close = difflib.get_close_matches(key, KEYS, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f" (keys: {', '.join(KEYS)})"
            problems.append(SpecProblem(shown, line, prefix + key, f"unknown key {key!r}{hint}"))
            continue
        if key == "severity":
            found = _severity_problems(value, text, in_pyproject, shown, line)
            problems.extend(found)
            if not found:
                values["severity"] = dict(value)
            continue
        message = _check(key, value)
        if message:
            problems.append(SpecProblem(shown, line, prefix + key, message))
        else:
            values[key.replace("-", "_")] = value
    if problems:
        raise SpecError(problems)
    return ProjectConfig(shown, in_pyproject, **_converted(values, os.path.dirname(path)), given=tuple(values))


def _severity_problems(table: Any, text: str, in_pyproject: bool, shown: str, line: int | None) -> list[SpecProblem]:
    """The mistakes of a ``severity`` table, each at its line: no table, an unknown rule, an
    unknown severity, a rule that is not waivable set below its default."""
    from hydrocreep.gate.severity import level_problem, rule_problem

    prefix = (f"{_TABLE}." if in_pyproject else "") + "severity"
    if not isinstance(table, dict):
        return [SpecProblem(shown, line, prefix, f"expected a table of rule ids and severities, such as "
                            f"[{prefix}] with cavitation = \"ignore\", not {table!r}")]
    path = (("tool", "hydrocreep") if in_pyproject else ()) + ("severity",)
    problems = []
    for rule, level in table.items():
        message = rule_problem(rule) or (level_problem(rule, level) if isinstance(level, str)
                                         else f"expected a severity (text), not {level!r}")
        if message:
            problems.append(SpecProblem(shown, _line_of(text, (*path, rule)) or line, f"{prefix}.{rule}", message))
    return problems


def _converted(values: dict[str, Any], folder: str) -> dict[str, Any]:
    """A config's checked values as :class:`ProjectConfig` holds them: paths from ``folder``."""
    for key in ("extends_root", "baseline"):
        if key in values:
            values[key] = _shown(os.path.normpath(os.path.join(folder, values[key])))
    if "exclude" in values:
        values["exclude"] = tuple(values["exclude"])
    if "min_margin" in values:
        values["min_margin"] = float(values["min_margin"])
    if "fidelity" in values:
        values["fidelity"] = Fidelity(values["fidelity"])
    if "max_creep_probability" in values:
        values["max_creep_probability"] = float(values["max_creep_probability"])
    return values


def _number(value: Any) -> bool:
    import math

    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _check(key: str, value: Any) -> str | None:
    """What is wrong with a config value, or None."""
    from hydrocreep.model.modes import FIDELITIES, UNIT_SYSTEMS

    if key == "min-margin":
        return None if _number(value) and value > 0 else f"expected a number above 0, not {value!r}"
    if key == "max-creep-probability":
        return None if _number(value) and 0 <= value <= 1 else f"expected a number from 0 to 1, not {value!r}"
    if key == "fidelity":
        return None if value in FIDELITIES else f"expected one of {', '.join(FIDELITIES)}, not {value!r}"
    if key == "units":
        return None if value in UNIT_SYSTEMS else f"expected one of {', '.join(UNIT_SYSTEMS)}, not {value!r}"
    if key == "exclude":
        ok = isinstance(value, list) and all(isinstance(item, str) and item for item in value)
        return None if ok else "expected a list of globs, such as [\"designs/base/**\"]"
    return None if isinstance(value, str) and value else f"expected a path (text), not {value!r}"


def project_root(paths: Sequence[str], config: ProjectConfig | None) -> str:
    """The folder a baseline's paths are relative to, absolute: the config's folder (the one the
    search finds, when none is read: a baseline written with ``--no-config`` matches a run with
    the config); else the top of the paths' repository; else their common folder.

    Parameters
    ----------
    paths
        the paths judged
    config
        ProjectConfig, the config read, or None

    Returns
    -------
    root : str
        the project root, absolute
    """
    if config is not None:
        return os.path.dirname(os.path.abspath(config.path))
    try:
        found = find_config(paths)
    except InputError:  # paths in two repositories: no config, no one top
        found = None
    if found is not None:
        return os.path.dirname(os.path.abspath(found))
    folders = judged_folders(paths)
    tops = {repository_top(folder) for folder in folders}
    top = tops.pop() if len(tops) == 1 else None
    return top if top is not None else os.path.commonpath(folders)


def project_config(paths: Sequence[str], config: str | None = None, no_config: bool = False) -> ProjectConfig | None:
    """The config a judge of ``paths`` uses: ``config`` if named, none with ``no_config``, else
    the nearest (:func:`find_config`).

    Parameters
    ----------
    paths
        the paths judged
    config
        the config file named (``--config``), or None
    no_config
        whether no config is read (``--no-config``)

    Returns
    -------
    config : ProjectConfig | None
        ProjectConfig, or None
    """
    if no_config:
        return None
    found = config if config is not None else find_config(paths)
    return read_config(found) if found is not None else None


def chosen_units(paths: Sequence[str], given: str | None) -> tuple[str | None, str | None]:
    """The unit system a study of the spec(s) ``paths`` is reported in, and the config file read
    for it (None: none): ``given`` (``--units``), else the ``units`` key of the config a judge of
    ``paths`` reads (:func:`find_config`), else None (each format's own default).

    Parameters
    ----------
    paths
        the spec(s) studied
    given
        the unit system given (``--units``), or None

    Returns
    -------
    units : str | None
        the unit system's name, or None (each format's own default)
    config : str | None
        the config file read for it, or None
    """
    if given is not None:
        return given, None
    config = project_config(paths)
    return (config.units if config is not None else None), (config.path if config is not None else None)


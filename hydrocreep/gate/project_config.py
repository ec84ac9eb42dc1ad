"""A project's defaults for ``judge``: ``[tool.hydrocreep]`` in a ``pyproject.toml``, or a
``hydrocreep.toml`` (its keys at the top level), set once per repository.

The config is the nearest one above the judged paths (their common folder, then its parents,
up to the top of the git repository that holds them, or of the file system): in each folder a
``hydrocreep.toml`` first, then a ``pyproject.toml`` that has a ``[tool.hydrocreep]`` table.
``--config FILE`` names one instead and ``--no-config`` reads none. A value is taken as if it
were given on the command line, and the command line overrides it. Keys:

- ``min-margin`` (number > 0), ``max-creep-probability`` (0..1), ``fidelity`` (linear,
  nonlinear, piston): as the options of the same names;
- ``exclude`` (list of globs), ``extends-root`` (a folder), ``baseline`` (a judge --format json
  report): paths relative to the config file's folder.

An unknown key or a wrong value is an error located at its line, as a spec's are.
"""

from __future__ import annotations

import difflib
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from hydrocreep.model.modes import Fidelity
from hydrocreep.specfile.problems import SpecError, SpecProblem

__all__ = ["KEYS", "ProjectConfig", "find_config", "project_config", "read_config"]

KEYS = ("min-margin", "max-creep-probability", "fidelity", "exclude", "extends-root", "baseline")
PYPROJECT, OWN_FILE = "pyproject.toml", "hydrocreep.toml"
_TABLE = "tool.hydrocreep"
#: Largest config file read [bytes]; a pyproject.toml is a few kB.
MAX_CONFIG_BYTES = 1024 * 1024


@dataclass(frozen=True)
class ProjectConfig:
    """The values a config file gives (None: not given), paths resolved from its folder."""

    path: str
    in_pyproject: bool
    min_margin: float | None = None
    max_creep_probability: float | None = None
    fidelity: Fidelity | None = None
    exclude: tuple[str, ...] = ()
    extends_root: str | None = None
    baseline: str | None = None
    given: tuple[str, ...] = field(default=())

    def describe(self) -> str:
        """``pyproject.toml [tool.hydrocreep]``, or the hydrocreep.toml's path."""
        return f"{self.path} [{_TABLE}]" if self.in_pyproject else self.path


def _start_folder(paths: Sequence[str]) -> str:
    folders = []
    for path in paths:
        if path == "-":
            folders.append(os.path.abspath(os.curdir))
        elif os.path.isdir(path):
            folders.append(os.path.abspath(path))
        else:
            folders.append(os.path.dirname(os.path.abspath(path)))
    return os.path.commonpath(folders) if folders else os.path.abspath(os.curdir)


def _has_table(path: str) -> bool:
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            text = handle.read(MAX_CONFIG_BYTES)
    except OSError:
        return False
    return re.search(r"^\s*\[\s*tool\s*\.\s*hydrocreep\s*[\].]", text, re.MULTILINE) is not None


def find_config(paths: Sequence[str]) -> str | None:
    """The config file for ``paths``, or None (see the module's docstring)."""
    folder = _start_folder(paths)
    while True:
        own = os.path.join(folder, OWN_FILE)
        if os.path.isfile(own):
            return own
        pyproject = os.path.join(folder, PYPROJECT)
        if os.path.isfile(pyproject) and _has_table(pyproject):
            return pyproject
        parent = os.path.dirname(folder)
        if os.path.exists(os.path.join(folder, ".git")) or parent == folder:
            return None
        folder = parent


def _shown(path: str) -> str:
    """A path as messages give it: relative to the working folder (``../pyproject.toml``)."""
    try:
        return os.path.relpath(path)
    except ValueError:  # another drive on Windows
        return path


def _key_lines(text: str, in_pyproject: bool) -> dict[str, int]:
    """The line of each key of the hydrocreep table (tomllib gives no locations)."""
    lines: dict[str, int] = {}
    inside = not in_pyproject
    for number, line in enumerate(text.splitlines(), start=1):
        header = re.match(r"^\s*\[\s*([^\]]+?)\s*\]", line)
        if header:
            name = re.sub(r"\s+", "", header.group(1))
            if in_pyproject:
                inside = name == _TABLE
                if name.startswith(_TABLE + "."):
                    lines.setdefault(name[len(_TABLE) + 1:].split(".")[0], number)
            else:
                lines.setdefault(name.split(".")[0], number)
                inside = False
            continue
        key = re.match(r"""^\s*["']?([A-Za-z0-9_-]+)["']?\s*[=.]""", line)
        if inside and key:
            lines.setdefault(key.group(1), number)
    return lines


def read_config(path: str) -> ProjectConfig:
    """Read and check a config file; a :class:`SpecError` locates each mistake."""
    import tomllib

    shown = _shown(path)
    in_pyproject = os.path.basename(path) == PYPROJECT
    try:
        if os.path.getsize(path) > MAX_CONFIG_BYTES:
            raise SpecError([SpecProblem(shown, None, "", f"larger than {MAX_CONFIG_BYTES // 1024} kB; not a config")])
        with open(path, "rb") as handle:
            text = handle.read().decode("utf-8")
    except FileNotFoundError:
        raise SpecError([SpecProblem(shown, None, "", "no such config file")]) from None
    except UnicodeDecodeError:
        raise SpecError([SpecProblem(shown, None, "", "not UTF-8 text; a TOML file is")]) from None
    except OSError as error:
        raise SpecError([SpecProblem(shown, None, "", f"cannot be read ({error.strerror or error})")]) from None
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        found = re.search(r"at line (\d+)", str(error))
        raise SpecError([SpecProblem(shown, int(found.group(1)) if found else None, "",
                                     f"not valid TOML: {str(error).split(' (at line')[0]}")]) from None
    table: Any = document.get("tool", {}).get("hydrocreep", {}) if in_pyproject else document
    prefix = f"{_TABLE}." if in_pyproject else ""
    if not isinstance(table, dict):
        raise SpecError([SpecProblem(shown, None, _TABLE, "expected a table")])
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
        message = _check(key, value)
        if message:
            problems.append(SpecProblem(shown, line, prefix + key, message))
        else:
            values[key.replace("-", "_")] = value
    if problems:
        raise SpecError(problems)
    folder = os.path.dirname(path)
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
    return ProjectConfig(shown, in_pyproject, **values, given=tuple(values))


def _number(value: Any) -> bool:
    import math

    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _check(key: str, value: Any) -> str | None:
    """What is wrong with a config value, or None."""
    from hydrocreep.model.modes import FIDELITIES

    if key == "min-margin":
        return None if _number(value) and value > 0 else f"expected a number above 0, not {value!r}"
    if key == "max-creep-probability":
        return None if _number(value) and 0 <= value <= 1 else f"expected a number from 0 to 1, not {value!r}"
    if key == "fidelity":
        return None if value in FIDELITIES else f"expected one of {', '.join(FIDELITIES)}, not {value!r}"
    if key == "exclude":
        ok = isinstance(value, list) and all(isinstance(item, str) and item for item in value)
        return None if ok else "expected a list of globs, such as [\"designs/base/**\"]"
    return None if isinstance(value, str) and value else f"expected a path (text), not {value!r}"


def project_config(paths: Sequence[str], config: str | None = None, no_config: bool = False) -> ProjectConfig | None:
    """The config a judge of ``paths`` uses: ``config`` if named, none with ``no_config``, else
    the nearest (:func:`find_config`)."""
    if no_config:
        return None
    found = config if config is not None else find_config(paths)
    return read_config(found) if found is not None else None

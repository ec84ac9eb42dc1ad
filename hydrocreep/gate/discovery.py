"""Find the spec files a run of ``judge`` names: files as given, folders walked for spec
files (``--exclude`` globs left out), each file once.
"""

from __future__ import annotations

import fnmatch
import os
from collections.abc import Iterable, Sequence

from hydrocreep.errors import InputError
from hydrocreep.specfile.loader import STDIN
from hydrocreep.specfile.problems import SpecProblem
from hydrocreep.specfile.yaml_source import is_spec_name

__all__ = ["find_spec_files", "found_files"]


def _excluded(path: str, folder: str, patterns: Sequence[str]) -> bool:
    """Whether ``path`` (below ``folder``) matches an ``--exclude`` glob: by its path relative to
    the folder (forward slashes; ``*`` does not cross ``/``, ``**/`` spans folders) or its name."""
    if not patterns:
        return False
    from pathlib import PurePosixPath

    relative = PurePosixPath(os.path.relpath(path, folder).replace(os.sep, "/"))
    for pattern in patterns:
        if relative.match(pattern) or fnmatch.fnmatchcase(relative.name, pattern) or fnmatch.fnmatchcase(
                str(relative), pattern):
            return True
        if pattern.startswith("**/") and relative.match(pattern[3:]):
            return True
    return False


def _check_patterns(patterns: Sequence[str]) -> None:
    """Refuse an ``--exclude`` glob that names no file (empty, or only ``.`` and slashes)."""
    from pathlib import PurePosixPath

    for pattern in patterns:
        if not PurePosixPath(pattern).parts or PurePosixPath(pattern).parts == ("/",):
            raise InputError(f"--exclude {pattern!r}: names no file; give a glob such as 'drafts/*' or '*.draft.yaml'")


def _walk_folder(folder: str, skipped: list[tuple[str, str]], exclude: Sequence[str] = ()) -> list[str]:
    """The spec files below ``folder``, sorted. Hidden files and folders (a leading dot),
    links that lead out of the folder and files matching ``exclude`` are left out, each
    recorded in ``skipped`` with why."""
    top = os.path.realpath(folder)
    found = []
    for root, dirs, names in os.walk(folder):
        hidden = sorted(d for d in dirs if d.startswith("."))
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        skipped.extend((os.path.join(root, d), "hidden folder") for d in hidden)
        for name in names:
            if not is_spec_name(name):
                continue
            path = os.path.join(root, name)
            if _excluded(path, folder, exclude):
                skipped.append((path, "--exclude"))
            elif name.startswith("."):
                skipped.append((path, "hidden file"))
            elif os.path.commonpath([top, os.path.realpath(path)]) != top:
                skipped.append((path, "a link to a file outside the folder"))
            else:
                found.append(path)
    return sorted(found)


def find_spec_files(
    paths: Iterable[str | os.PathLike[str]], skipped: list[tuple[str, str]] | None = None,
    roots: dict[str, str] | None = None, exclude: Sequence[str] = (),
) -> tuple[list[str], list[SpecProblem]]:
    """Expand files and folders (recursively, ``*.yaml``/``*.yml`` in any case) into spec files,
    in order; what a folder holds but is left out is appended to ``skipped``, and ``roots``
    receives for each file the folder its ``extends`` may read from: the folder named on the
    command line, or a named file's own folder.

    A path that does not exist, or a folder with no spec in it, is a problem, not silence.

    Parameters
    ----------
    paths
        the files and folders named
    skipped
        appended to: (path, why) of each file a folder holds but is left out, or None
    roots
        filled in: each file's extends root, or None
    exclude
        globs of files left out

    Returns
    -------
    files : list[str]
        list of the spec files, in order
    problems : list[SpecProblem]
        list of SpecProblem, the paths that name no spec
    """
    _check_patterns(exclude)
    files: list[str] = []
    roots = {} if roots is None else roots
    problems: list[SpecProblem] = []
    seen: set[str] = set()
    skipped = [] if skipped is None else skipped
    for raw in paths:
        path = os.fspath(raw)
        if os.path.isdir(path):
            found = _walk_folder(path, skipped, exclude)
            if not found:
                problems.append(SpecProblem(path, None, "", "folder holds no *.yaml or *.yml spec files"))
            candidates = found
            for candidate in found:
                roots.setdefault(candidate, path)
        elif path == STDIN:
            candidates = [path]
            roots.setdefault(path, ".")
        elif os.path.exists(path) or os.path.islink(path):
            candidates = [path]
            roots.setdefault(path, os.path.dirname(path) or ".")
        else:
            problems.append(SpecProblem(path, None, "", "no such file or folder"))
            candidates = []
        for candidate in candidates:
            key = candidate if candidate == STDIN else os.path.realpath(candidate)
            if key not in seen:
                seen.add(key)
                files.append(candidate)
    return files, problems


def found_files(paths: Sequence[str | os.PathLike[str]], skipped: list[tuple[str, str]], roots: dict[str, str],
                exclude: Sequence[str]) -> tuple[list[str], list[SpecProblem]]:
    """:func:`find_spec_files`, and a problem when every file found was skipped.

    Parameters
    ----------
    paths
        the files and folders named
    skipped
        appended to: (path, why) of each file left out
    roots
        filled in: each file's extends root
    exclude
        globs of files left out

    Returns
    -------
    files : list[str]
        list of the spec files, in order
    problems : list[SpecProblem]
        list of SpecProblem
    """
    files, problems = find_spec_files(paths, skipped, roots, exclude)
    if not files and skipped and not problems:
        problems.append(SpecProblem(", ".join(os.fspath(p) for p in paths), None, "",
                                    "every spec file was skipped (see above); nothing to judge"))
    return files, problems

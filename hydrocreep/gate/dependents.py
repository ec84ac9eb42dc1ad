"""The specs that depend on a file: those whose ``extends`` chain reaches it.

A commit that changes only a base spec changes every design that extends it, and a hook that
judges only the files a commit stages would skip the base (a ``partial: true`` base has no
design of its own) and pass. ``judge --dependents`` therefore also judges every spec below
``--extends-root`` whose chain of ``extends`` leads to a named file.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from hydrocreep.gate.discovery import find_spec_files
from hydrocreep.specfile.problems import SpecError
from hydrocreep.specfile.yaml_source import parse_yaml, read_text

__all__ = ["dependents"]

#: Longest chain followed, as the loader allows.
_MAX_DEPTH = 16


def _chain(path: str) -> tuple[set[str], bool]:
    """The real paths of the files ``path`` extends, directly or not, and whether the whole
    chain could be read (a file that cannot be read or parsed ends it)."""
    found: set[str] = set()
    current = path
    for _ in range(_MAX_DEPTH + 1):
        try:
            data = parse_yaml(read_text(current), current)[0]
        except SpecError:
            return found, False
        base = data.get("extends") if isinstance(data, dict) else None
        if not isinstance(base, str) or not base.strip():
            return found, True
        current = os.path.normpath(os.path.join(os.path.dirname(current), base))
        real = os.path.realpath(current)
        if real in found:
            return found, True  # a cycle: the loader reports it
        found.add(real)
    return found, True


def dependents(named: Sequence[str], root: str, exclude: Sequence[str] = ()) -> list[str]:
    """The spec files below ``root`` (not among ``named``) whose ``extends`` chain reaches one of
    the ``named`` files; also those whose chain cannot be read, since they may (judging them
    reports why they cannot be read).

    Parameters
    ----------
    named
        the spec files named
    root
        the folder searched (the extends root)
    exclude
        globs of files left out

    Returns
    -------
    paths : list[str]
        list of the dependent spec files
    """
    targets = {os.path.realpath(path) for path in named if os.path.isfile(path)}
    if not targets:
        return []
    candidates, _ = find_spec_files([root], exclude=exclude)
    found = []
    for candidate in candidates:
        if os.path.realpath(candidate) in targets:
            continue
        chain, complete = _chain(candidate)
        if chain & targets or not complete:
            found.append(candidate)
    return found

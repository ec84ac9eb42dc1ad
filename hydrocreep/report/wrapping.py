"""Sentences of the text reports wrapped at the console's width, never inside a number nor
between a number and its unit.

A line is broken only at a space between two tokens, and not at a space that joins a number
to the word after it (``2.754 GPa``, ``(+31.5 %)``, ``0.0162 kg*m^2``, ``3 failed``): a reader never sees
``2.`` at the end of one line and ``754 GPa`` at the start of the next, as a terminal's own
hard wrap at the last column gives. A token longer than the width (a long path) keeps its own
line, whole. Continuation lines are indented, so that a wrapped sentence reads as one.
"""

from __future__ import annotations

import os
import re
from typing import Any

__all__ = ["CONTINUATION", "console_parts", "read_by_a_person", "unbreakable_groups", "wrap_lines", "wrap_text"]

#: The indent of a wrapped sentence's continuation lines.
CONTINUATION = "  "

# A token that ends in a number: 2.754, (+31.5, 8..21, 1.2e-05, 20,300,000.
_ENDS_IN_NUMBER = re.compile(r"\d$")
# The longest word kept with the number before it (a unit, "%)", "design(s)", "no-breakaway)").
_LONGEST_UNIT = 16


def _joins(before: str, after: str) -> bool:
    """Whether the space between ``before`` and ``after`` holds a number to the word after
    it: its unit (``GPa``, ``%)``, ``kg*m^2``) or what it counts (``3 failed``)."""
    return bool(_ENDS_IN_NUMBER.search(before)) and len(after) <= _LONGEST_UNIT


def _groups(text: str) -> list[str]:
    """The unbreakable groups of a text without leading spaces: its tokens split at spaces, a
    number kept with the word after it; a run of spaces kept as written."""
    groups: list[str] = []
    for token in text.split(" "):
        if not token:
            if groups:
                groups[-1] += " "
            continue
        if groups and not groups[-1].endswith(" ") and _joins(groups[-1].rsplit(" ", 1)[-1], token):
            groups[-1] += " " + token
        else:
            groups.append(token)
    return groups


def unbreakable_groups(text: str) -> list[str]:
    """The groups a text may be broken between (:func:`_groups`), for a table's cells.

    Parameters
    ----------
    text
        the text

    Returns
    -------
    groups : list[str]
        list of the groups
    """
    return _groups(text.lstrip(" "))


def wrap_lines(line: str, width: int) -> list[str]:
    """One line of text as lines of at most ``width`` characters (but a group longer than
    that), broken at spaces only, never between a number and the word after it; continuation
    lines indented by :data:`CONTINUATION` more than the first.

    Parameters
    ----------
    line
        one line of text
    width
        the most characters a line

    Returns
    -------
    lines : list[str]
        list of the lines
    """
    body = line.lstrip(" ")
    indent = line[: len(line) - len(body)]
    continuation = indent + CONTINUATION
    if len(line) <= width or width <= len(continuation) + 1:
        return [line]
    lines: list[str] = []
    current = indent
    for group in _groups(body):
        if current.strip() and len(current) + 1 + len(group) > width:
            lines.append(current.rstrip(" "))
            current = continuation + group
        else:
            current += (" " if current.strip() else "") + group
    lines.append(current)
    return lines


def wrap_text(text: str, width: int) -> str:
    """Every line of ``text`` wrapped at ``width`` (see :func:`wrap_lines`); a final newline kept.

    Parameters
    ----------
    text
        the text
    width
        the most characters a line

    Returns
    -------
    text : str
        the text wrapped
    """
    ending = "\n" if text.endswith("\n") else ""
    body = text[: -1] if ending else text
    return "\n".join(wrapped_line for line in body.split("\n") for wrapped_line in wrap_lines(line, width)) + ending


def _wrap_rich_text(text: Any, width: int) -> Any:
    """A rich ``Text`` wrapped as :func:`wrap_text` wraps its plain text, its styles kept."""
    from rich.text import Text

    pieces = []
    start = 0
    plain = text.plain
    for line in plain.split("\n"):
        lines = wrap_lines(line, width)
        position = start
        indent = len(line) - len(line.lstrip(" "))
        for number, part in enumerate(lines):
            # the part's words, found in order in the plain text: the piece keeps the text's own
            # spacing (two spaces stay two) and a continuation's indent is the wrapper's
            found = position if number == 0 else None
            end = position
            for word in part.split():
                at = plain.index(word, end)
                found = at if found is None else found
                end = at + len(word)
            if found is None:
                continue
            if number == 0:
                found = min(found, start + indent) if indent else found
            piece = text[found:end]
            prefix = " " * indent + CONTINUATION
            pieces.append(Text(prefix) + piece if number else piece)
            position = end
        start += len(line) + 1
    joined = Text("\n").join(pieces)
    joined.end = text.end
    return joined


def console_parts(renderable: Any, width: int) -> list[tuple[Any, bool]]:
    """A report's renderable for a console ``width`` wide, as ``(part, soft_wrap)`` pairs to
    print in order: a string or a rich ``Text`` wrapped here (printed with ``soft_wrap=True``,
    so that the console breaks nothing more); a ``Group`` part by part; anything else (a
    table, a panel) as it is, laid out by rich.

    Parameters
    ----------
    renderable
        the report's renderable (a string, a rich Text, a Group, a table...)
    width
        the console's width, [terminal cells]

    Returns
    -------
    parts : list[tuple[Any, bool]]
        list of (part, soft_wrap), in order
    """
    from rich.console import Group
    from rich.text import Text

    if isinstance(renderable, str):
        return [(wrap_text(renderable, width), True)]
    if isinstance(renderable, Text):
        return [(_wrap_rich_text(renderable, width), True)]
    if isinstance(renderable, Group):
        return [part for inner in renderable.renderables for part in console_parts(inner, width)]
    return [(renderable, False)]


def read_by_a_person(console: Any) -> bool:
    """Whether ``console`` (a rich Console) is read by a person at its width: a terminal, or a
    width set with $COLUMNS. A located message (``file:line: field: message``) is wrapped only
    then: in a pipe or a CI log it stays on one line for the tools that read it.

    Parameters
    ----------
    console
        the rich Console

    Returns
    -------
    read_by_a_person : bool
        bool
    """
    return bool(console.is_terminal or os.environ.get("COLUMNS"))

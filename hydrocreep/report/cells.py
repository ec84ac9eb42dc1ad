"""Text for rich's table cells and panels that wraps as the text reports do: never inside a
number nor between a number and its unit (:mod:`hydrocreep.report.wrapping`).

rich wraps a cell's text at any space, so at 60 columns a plate shows ``8.000`` at the end of
one line and ``MPa`` at the start of the next. :class:`Unbroken` tells rich the narrowest
width it can take (its longest group, such as ``21.00 MPa``) and breaks only between groups.
"""

from __future__ import annotations

from typing import Any

from hydrocreep.report.wrapping import unbreakable_groups

__all__ = ["Unbroken", "pack_groups"]


def pack_groups(text: str, width: int) -> list[str]:
    """``text`` as lines of at most ``width`` characters (but a group longer than that),
    broken only between its groups.

    Parameters
    ----------
    text
        the cell's text
    width
        the most characters a line

    Returns
    -------
    lines : list[str]
        list of the lines
    """
    lines: list[str] = []
    current = ""
    for group in unbreakable_groups(text):
        candidate = f"{current.rstrip(' ')} {group}" if current else group
        if current and len(candidate.rstrip(" ")) > width:
            lines.append(current.rstrip(" "))
            current = group
        else:
            current = candidate
    if current or not lines:
        lines.append(current.rstrip(" "))
    return lines


class Unbroken:
    """A cell's text, wrapped by rich only between a number-and-unit group and the next (a
    newline in it starts a paragraph)."""

    def __init__(self, text: str, style: str = "") -> None:
        self.text = text
        self.style = style

    def __rich_measure__(self, console: Any, options: Any) -> Any:
        from rich.cells import cell_len
        from rich.measure import Measurement

        paragraphs = self.text.split("\n")
        groups = [cell_len(group.rstrip(" ")) for line in paragraphs for group in unbreakable_groups(line)] or [0]
        return Measurement(max(groups), max(*(cell_len(line) for line in paragraphs), *groups))

    def __rich_console__(self, console: Any, options: Any) -> Any:
        from rich.text import Text

        lines = [line for paragraph in self.text.split("\n") for line in pack_groups(paragraph, options.max_width)]
        yield Text("\n".join(lines), style=self.style, overflow="fold")  # folds only a group wider than the cell

    def __str__(self) -> str:
        return self.text

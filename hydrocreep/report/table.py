"""Box tables drawn as plain text, for the reports that print many rows.

rich draws a table cell by cell through its layout engine, about 1 ms a row and 4 ms a table:
``judge`` of 1,000 files took 5.4 s as text against 1.2 s as JSON. These tables have fixed
columns whose widths are known once the cells are formatted, so they are drawn here directly
(about 100 times faster), in rich's heavy-head box so that they look the same, with styles as
ANSI codes only where the console shows colour.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from rich.cells import cell_len

from hydrocreep.report.wrapping import wrap_lines

__all__ = ["Cell", "Column", "FittedTables", "Styler", "box_table", "fitted_layout", "table_width"]

# Select Graphic Rendition codes of the styles the reports use.
_SGR = {"green": "32", "bold red": "1;31", "red": "31", "magenta": "35", "yellow": "33", "dim": "2", "bold": "1",
        "bold cyan": "1;36", "cyan": "36"}


@dataclass(frozen=True)
class Cell:
    """A cell's text and its style (a key of the style table, or None)."""

    text: str
    style: str | None = None


class Styler:
    """Applies styles as ANSI codes, or not at all (``enabled`` False: pipes, NO_COLOR)."""

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled

    def __call__(self, text: str, style: str | None) -> str:
        if not self.enabled or not style or not text:
            return text
        return f"\x1b[{_SGR[style]}m{text}\x1b[0m"


def _cell(value: str | Cell) -> Cell:
    return value if isinstance(value, Cell) else Cell(value)


def table_width(headers: Sequence[str], rows: Sequence[Sequence[str | Cell]]) -> int:
    """The width a :func:`box_table` of these cells takes, in terminal cells.

    Parameters
    ----------
    headers
        the columns' headers
    rows
        the rows' cells

    Returns
    -------
    width : int
        the width, [terminal cells]
    """
    return sum(_widths(headers, rows)) + 3 * len(headers) + 1


def _widths(headers: Sequence[str], rows: Sequence[Sequence[str | Cell]]) -> list[int]:
    widths = [max((cell_len(line) for line in header.split("\n")), default=0) for header in headers]
    for row in rows:
        for k, value in enumerate(row):
            widths[k] = max(widths[k], cell_len(_cell(value).text))
    return widths


def _pad(text: str, width: int, right: bool) -> str:
    gap = " " * (width - cell_len(text))
    return gap + text if right else text + gap


def box_table(
    headers: Sequence[str] | None, rows: Sequence[Sequence[str | Cell]], right: Sequence[bool], style: Styler,
    title: Sequence[Cell] = (), caption: str | None = None, width: int | None = None,
) -> str:
    """The table as text, one line per row: ``headers`` (lines split at ``\\n``, aligned to the
    bottom) or None for none, ``right`` the columns justified right, ``title`` above it (the
    cells joined), ``caption`` (dim) below it; the title and caption wrapped at ``width``
    (one cell of the title a line when they do not fit together).

    Parameters
    ----------
    headers
        the columns' headers, or None
    rows
        the rows' cells
    right
        whether each column is justified right
    style
        Styler, how the cells are styled
    title
        the title's cells
    caption
        the caption, or None
    width
        the width the title and caption are wrapped at, [terminal cells], or None

    Returns
    -------
    text : str
        the table
    """
    columns = len(right)
    widths = _widths(headers or [""] * columns, rows)
    bar = [("━" if headers else "─") * (w + 2) for w in widths]
    lines = []
    if title:
        lines.extend(title_lines(title, style, width))
    if headers:
        lines.append("┏" + "┳".join(bar) + "┓")
        height = max(header.count("\n") + 1 for header in headers)
        stacked = [[""] * (height - header.count("\n") - 1) + header.split("\n") for header in headers]
        for level in range(height):
            padded = [_pad(stacked[k][level], widths[k], right[k]) for k in range(columns)]
            lines.append("┃ " + " ┃ ".join(style(text, "bold") for text in padded) + " ┃")
        lines.append("┡" + "╇".join(bar) + "┩")
    else:
        lines.append("┌" + "┬".join(bar) + "┐")
    for row in rows:
        cells = [_cell(value) for value in row]
        lines.append("│ " + " │ ".join(style(_pad(cell.text, widths[k], right[k]), cell.style)
                                        for k, cell in enumerate(cells)) + " │")
    lines.append("└" + "┴".join("─" * (w + 2) for w in widths) + "┘")
    if caption:
        lines.extend(style(line, "dim") for line in wrap_lines(caption, width or len(caption)))
    return "\n".join(lines) + "\n"


def title_lines(title: Sequence[Cell], style: Styler, width: int | None = None) -> list[str]:
    """A title's cells on one line, or when they are wider than ``width`` one a line (each
    wrapped at ``width``).

    Parameters
    ----------
    title
        the title's cells
    style
        Styler, how the cells are styled
    width
        the width, [terminal cells], or None

    Returns
    -------
    lines : list[str]
        list of the lines
    """
    if width is None or sum(cell_len(cell.text) for cell in title) <= width:
        return ["".join(style(cell.text, cell.style) for cell in title)]
    return [style(line, cell.style) for cell in title for line in wrap_lines(cell.text.strip(), width)]


#: A column: its header (lines split at ``\n``), whether it is justified right, its cells.
Column = tuple[str, bool, Sequence["str | Cell"]]


def fitted_layout(
    columns: Mapping[str, Column], layouts: Sequence[Sequence[Sequence[str]]], width: int, style: Styler,
    title: Sequence[Cell] = (), caption: str | None = None, *, last_regardless: bool = False,
) -> str | None:
    """The tables of the first layout (a sequence of tables, each a sequence of column keys)
    whose every table fits ``width`` terminal cells, so that no cell is ever cut; None when
    none fits, or with ``last_regardless`` the last layout.

    Parameters
    ----------
    columns
        column key -> Column
    layouts
        the layouts, first the widest
    width
        the width, [terminal cells]
    style
        Styler, how the cells are styled
    title
        the title's cells
    caption
        the caption, or None
    last_regardless
        whether the last layout is taken when none fits

    Returns
    -------
    text : str | None
        the tables, or None
    """
    for position, layout in enumerate(layouts):
        tables = [([columns[key][0] for key in keys], [list(row) for row in zip(*(columns[key][2] for key in keys))],
                   [columns[key][1] for key in keys]) for keys in layout]
        if (last_regardless and position == len(layouts) - 1) or all(
                table_width(headers, body) <= width for headers, body, _ in tables):
            return "".join(
                box_table(headers, body, right, style, title=title if k == 0 else (),
                          caption=caption if k == len(tables) - 1 else None, width=width)
                for k, (headers, body, right) in enumerate(tables))
    return None


class FittedTables:
    """A rich renderable drawing :func:`fitted_layout` at the console's width when printed."""

    def __init__(self, columns: Mapping[str, Column], layouts: Sequence[Sequence[Sequence[str]]],
                 caption: str | None = None) -> None:
        self.columns, self.layouts, self.caption = columns, layouts, caption

    def __rich_console__(self, console: Any, options: Any) -> Iterator[Any]:
        from rich.text import Text

        style = Styler(console.color_system is not None and not console.no_color)
        text = fitted_layout(self.columns, self.layouts, options.max_width, style, caption=self.caption,
                             last_regardless=True)
        yield Text.from_ansi((text or "").rstrip("\n"), no_wrap=True, overflow="ignore")

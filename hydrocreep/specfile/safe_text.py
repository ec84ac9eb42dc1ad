"""Text taken from a spec (names, keys, paths) made safe for where it is shown.

A spec is data: a design called ``[bold]x[/bold]`` is shown as written, an ESC in a point name
never reaches the terminal, a backtick never ends a Markdown code span. Each output escapes
for its own reader: :func:`printable` for terminals and one-line messages,
:func:`markdown_text` and :func:`markdown_code` for Markdown, :func:`spreadsheet_text` for a
CSV cell a spreadsheet opens.
"""

from __future__ import annotations

import re

__all__ = ["excerpt", "markdown_code", "markdown_text", "printable", "spreadsheet_text"]

# C0 controls (but tab), DEL, C1 controls, and the bidirectional overrides and isolates that
# reorder what a terminal or a browser shows.
_UNSAFE = re.compile("[\x00-\x08\x0a-\x1f\x7f-\x9f\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069]")
_UNSAFE_KEEP_NEWLINES = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069]")


def _escape(match: re.Match[str]) -> str:
    code = ord(match.group())
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def printable(text: str, keep_newlines: bool = False) -> str:
    r"""``text`` with every control character written as an escape (``\x1b``, ``\u202e``);
    ``keep_newlines`` keeps CR and LF, for a caller that escapes them its own way.

    Parameters
    ----------
    text
        any text
    keep_newlines
        whether CR and LF are kept as they are

    Returns
    -------
    text : str
        the text with its control characters escaped

    Examples
    --------
    >>> printable("bell\x07 \x1b[31mred")
    'bell\\x07 \\x1b[31mred'
    """
    return (_UNSAFE_KEEP_NEWLINES if keep_newlines else _UNSAFE).sub(_escape, text)


def excerpt(text: str, limit: int = 40) -> str:
    """A short, escaped excerpt of text read from a file, for a message: at most ``limit``
    characters of it, so that a message never reproduces a file that is not a spec.

    Parameters
    ----------
    text
        text read from a file
    limit
        most characters kept, [-]

    Returns
    -------
    text : str
        the escaped excerpt
    """
    shown = printable(text)
    return shown if len(shown) <= limit else shown[: limit - 1] + "…"


# The characters that can open or close inline Markdown (emphasis, code, links and images,
# raw HTML, entities, strikethrough, table cells): escaped wherever they stand.
_MARKDOWN_PUNCTUATION = re.compile(r"([\\`*_\[\]<>|~!&$])")


# What GitHub links by itself in text, where no backslash escape stops it (its mentions are
# found after the Markdown is parsed): an ``@`` (``@team``, ``a@b.example``), a URL's ``://``
# and a ``www.`` (the GFM extended autolinks). A zero-width space, written as its entity,
# goes after each: the text reads the same and is no longer a mention or a link.
_AUTOLINKED = re.compile(r"(@|:(?=//)|\bwww(?=\.))", re.IGNORECASE)
ZERO_WIDTH_SPACE = "&#8203;"


def markdown_text(text: str) -> str:
    """``text`` for a Markdown paragraph or table cell: every markup character backslash-escaped,
    line breaks as spaces, controls escaped, mentions and autolinks broken by a zero-width space.

    Parameters
    ----------
    text
        any text

    Returns
    -------
    text : str
        the text, escaped for Markdown
    """
    escaped = _MARKDOWN_PUNCTUATION.sub(r"\\\1", printable(text).replace("\t", " "))
    return _AUTOLINKED.sub(lambda match: match.group() + ZERO_WIDTH_SPACE, escaped)


def markdown_code(text: str) -> str:
    """``text`` as an inline code span that no backtick in it can end (CommonMark: a fence
    of more backticks than any run inside), pipes escaped for tables.

    Parameters
    ----------
    text
        any text

    Returns
    -------
    code : str
        the inline code span
    """
    text = printable(text).replace("|", "\\|")
    longest = max((len(run) for run in re.findall("`+", text)), default=0)
    fence = "`" * (longest + 1)
    pad = " " if text.startswith("`") or text.endswith("`") or not text.strip() else ""
    return f"{fence}{pad}{text}{pad}{fence}"


# The first characters by which a spreadsheet reads a cell as a formula (OWASP, CSV injection):
# ``=``, ``+``, ``-``, ``@``, and tab and CR, which some of them skip before looking.
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def spreadsheet_text(text: str) -> str:
    """``text`` as a CSV text cell: with a ``'`` before it when it starts as a formula would
    (OWASP's advice), so that a spreadsheet shows it instead of evaluating it.

    Parameters
    ----------
    text
        any text

    Returns
    -------
    cell : str
        the text for a CSV cell

    Examples
    --------
    >>> spreadsheet_text("=1+2"), spreadsheet_text("low-flow")
    ("'=1+2", 'low-flow')
    """
    return "'" + text if text.startswith(_FORMULA_START) else text

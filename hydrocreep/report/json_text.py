"""The JSON text of every document hydrocreep writes: orjson, indented by two spaces, ASCII.

The standard library's encoder is written in Python once it indents, and took a fifth of
``judge`` on 1,000 specs (4.4 MB of JSON, 1.1 s; orjson 0.04 s, benchmarks/run.py). orjson
writes the same layout (two spaces, ``[]`` and ``{}`` for empty containers) and the same
shortest round-trip digits (a magnitude below 1e-4 as ``0.00001`` rather than ``1e-05``: the
same number to every reader). It writes a NaN or an infinity as ``null``, the value the
renderers already give an unknown number. Text other than ASCII is escaped as ``\\uXXXX``, as
the standard library does, so that the document is the same bytes in every encoding. A
``##[`` (in a string: nowhere else can it stand) is written ``##\\u005b``, the same text to a
reader, which the GitHub Actions runner, finding ``##[`` anywhere in a line of the log, does
not take for a command (:mod:`hydrocreep.report.workflow_log` need not touch the document).
"""

from __future__ import annotations

import re
from typing import Any

__all__ = ["json_text"]

_NON_ASCII = re.compile(r"[^\x00-\x7f]")


def _escaped(match: re.Match[str]) -> str:
    code = ord(match.group())
    if code < 0x10000:
        return f"\\u{code:04x}"
    code -= 0x10000  # beyond the basic plane: a UTF-16 surrogate pair, as JSON writes it
    return f"\\u{0xD800 + (code >> 10):04x}\\u{0xDC00 + (code & 0x3FF):04x}"


def _number(value: Any) -> Any:
    """A numpy scalar as the Python number it holds (what orjson writes of it)."""
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serializable")


def json_text(document: Any, *, indent: bool = True) -> str:
    """``document`` (dicts, lists, strings, numbers, numpy scalars) as JSON text with a final
    newline; ``indent=False`` writes it on one line.

    Parameters
    ----------
    document
        the JSON-ready data
    indent
        whether the JSON is indented (else on one line)

    Returns
    -------
    text : str
        the JSON text, with a final newline
    """
    import orjson

    option = orjson.OPT_SERIALIZE_NUMPY | (orjson.OPT_INDENT_2 if indent else 0)
    try:
        text = orjson.dumps(document, option=option).decode("utf-8")
    except TypeError:
        # a text orjson refuses: a lone surrogate (a file name that is not UTF-8, as Python
        # reads it), which JSON writes as its \uXXXX escape; the standard library does, in the
        # same layout. Anything else it refuses, it refuses too.
        import json

        text = json.dumps(document, indent=2 if indent else None, separators=None if indent else (",", ":"),
                          allow_nan=False, default=_number)
    if not text.isascii():
        text = _NON_ASCII.sub(_escaped, text)
    return text.replace("##[", "##\\u005b") + "\n"

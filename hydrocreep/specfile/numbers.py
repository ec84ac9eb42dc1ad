"""The one grammar of a number in a spec: YAML 1.2's core schema, ASCII digits only.

A number is read the same way wherever it is written: a plain YAML scalar (``2.35e4``), a
quoted one (``"2.35e4"``), the number of a value with a unit (``20 mm``), a sweep value on the
command line. The grammar is YAML 1.2.2's core schema (section 10.3.2): decimal digits 0-9, an
optional sign, point and exponent; integers also as ``0o11`` and ``0x1f``.

Python's own ``float()`` and ``int()`` read more, and read it silently: underscores between
digits (``4_26e-9`` is 4.26e-7, ``1_1`` is 11) and the decimal digits of every script
(``٢٣٥٠٠`` is 23500). Neither is a number here; :func:`number_problem` says why.
"""

from __future__ import annotations

import re

from hydrocreep.errors import HydrocreepError

__all__ = ["DECIMAL", "YAML12_FLOAT", "YAML12_INT", "NumberError", "number_problem", "read_number"]

#: An unsigned decimal number with an optional exponent, as a regular expression (the same
#: text in Python and in ECMA-262, so the JSON Schema says what the tool reads).
DECIMAL = r"(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"
#: A float of YAML 1.2's core schema, infinities and NaN included.
YAML12_FLOAT = re.compile(rf"^(?:[-+]?{DECIMAL}|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$")
#: An integer of YAML 1.2's core schema: decimal without a leading zero, ``0o`` octal, ``0x`` hex.
YAML12_INT = re.compile(r"^(?:[-+]?(?:0|[1-9][0-9]*)|0o[0-7]+|0x[0-9a-fA-F]+)$")

_SIGNED_DECIMAL = re.compile(rf"[-+]?{DECIMAL}")
_UNDERSCORE_IN_NUMBER = re.compile(r"[0-9.]_|_[0-9.]")


class NumberError(HydrocreepError, ValueError):
    """Text that is not a number of the spec's grammar."""


def number_problem(text: str) -> str | None:
    """Why ``text`` holds something Python would read as part of a number but the grammar does
    not (an underscore between digits, a digit of another script), or None.

    Parameters
    ----------
    text
        the text of a number

    Returns
    -------
    problem : str | None
        why it is refused; None where it is not
    """
    foreign = next((c for c in text if c.isdecimal() and not c.isascii()), None)
    if foreign is not None:
        return (f"{text!r}: {foreign!r} (U+{ord(foreign):04X}) is not an ASCII digit; write numbers with "
                "the digits 0-9")
    if _UNDERSCORE_IN_NUMBER.search(text):
        return (f"{text!r}: an underscore is not part of a number (YAML 1.2 reads it as text; Python "
                "would drop it); write the digits without it")
    return None


def read_number(text: str) -> float:
    """A plain number written as text (``"2.35e4"``, ``" -1.5 "``) as a float; anything else,
    with underscores, other digits, a unit, or ``inf`` spelt out, raises :class:`NumberError`.

    Parameters
    ----------
    text
        the text of a number

    Returns
    -------
    number : float
        its value

    Examples
    --------
    >>> read_number("2.35e4")
    23500.0
    """
    problem = number_problem(text)
    if problem is not None:
        raise NumberError(problem)
    stripped = text.strip()
    if not _SIGNED_DECIMAL.fullmatch(stripped):
        raise NumberError(f"{text!r} is not a plain number")
    return float(stripped)

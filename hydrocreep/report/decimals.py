"""Floats as their shortest round-trip decimals, exactly the text of Python's ``repr``, fast.

A large CSV is mostly decimals: a 1000 x 1000 sweep has 19 million of them, and ``repr`` costs
half a microsecond each (Gay's dtoa in the interpreter), 10 s of one core. orjson writes the
same shortest round-trip digits from a numpy array at ~20 ns a value; its text differs from
``repr`` only below 1e-4: ``repr`` writes ``1.5e-05`` and ``2.5e-07`` where orjson writes
``0.000015`` and ``2.5e-7``. Values of magnitude in ``[1e-9, 1e-4)`` are therefore written by
``repr``; ``tests/test_decimals.py`` compares every path with ``repr`` on random bit patterns.
Not finite values are written empty.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import cast

import numpy as np

__all__ = ["decimal_columns"]

#: Magnitudes where orjson's text is not ``repr``'s (see above).
_REPR_BELOW = 1e-4
_REPR_FROM = 1e-9


def _written_by_repr(values: np.ndarray) -> np.ndarray:
    magnitude = np.abs(values)
    return cast(np.ndarray, (magnitude < _REPR_BELOW) & (magnitude >= _REPR_FROM))


def _rows(matrix: np.ndarray) -> list[str]:
    """Each row of ``matrix`` (no value in the ``repr`` band) as decimals joined by commas."""
    import orjson

    text = orjson.dumps(np.ascontiguousarray(matrix, dtype=np.float64), option=orjson.OPT_SERIALIZE_NUMPY)
    # orjson writes a value that is not finite as null, and nothing else so
    return text[2:-2].replace(b"null", b"").decode("ascii").split("],[")


def _column(values: np.ndarray) -> list[str]:
    """One column with values in the ``repr`` band: ``repr`` for those (once per distinct value
    when the column repeats, as a column that does not depend on the swept fields does)."""
    distinct, inverse = np.unique(values, return_inverse=True)
    if distinct.size * 4 <= values.size:
        shown = np.array(_column_values(distinct), dtype=object)
        return cast("list[str]", shown[inverse].tolist())
    return _column_values(values)


def _column_values(values: np.ndarray) -> list[str]:
    by_repr = _written_by_repr(values)
    text = _rows(np.where(by_repr, 0.0, values)[:, None])
    for k in np.nonzero(by_repr)[0].tolist():
        text[k] = repr(float(values[k]))
    return text


def decimal_columns(columns: Sequence[np.ndarray]) -> list[str]:
    """The rows of ``columns`` (1-D float arrays of one length, at least one column) as their
    values' ``repr`` text joined by commas, empty where a value is not finite.

    Consecutive columns with no value in the ``repr`` band are written together, a row at a
    time (a 2-D orjson array); the others one value at a time.

    Parameters
    ----------
    columns
        the columns, 1-D float arrays of one length

    Returns
    -------
    rows : list[str]
        list of each row's text
    """
    if not len(columns[0]):
        return []
    pieces: list[list[str]] = []
    plain: list[np.ndarray] = []
    for column in columns:
        values = np.asarray(column, dtype=np.float64)
        if _written_by_repr(values).any():
            if plain:
                pieces.append(_rows(np.column_stack(plain)))
                plain = []
            pieces.append(_column(values))
        else:
            plain.append(values)
    if plain:
        pieces.append(_rows(np.column_stack(plain)))
    if len(pieces) == 1:
        return pieces[0]
    return list(map(",".join, zip(*pieces)))

"""The advice's answer (:mod:`hydrocreep.studies.advice`): one parameter's change to the gate
(:class:`Suggestion`), and a point's suggestions kept as the rows of a block's columns
(:class:`SuggestionTable`) until they are read (:class:`PointAdvice`).

A judge advises thousands of points whose suggestions most outputs never print (CSV, Markdown,
a library caller that reads a few): the block's arrays are what the search gives, and a point's
:class:`Suggestion` objects are made from its row when it is first read, the same floats to the
bit as objects made at once.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
from numpy.typing import NDArray

from hydrocreep.model.parameters import BY_PATH

__all__ = ["PointAdvice", "Suggestion", "SuggestionTable"]


@dataclass(frozen=True)
class Suggestion:
    """One parameter's smallest change to the gate, SI.

    ``value`` meets the gate exactly (or, where nothing does, gives the best margin);
    ``relative_change`` is ``value / present - 1``.
    """

    parameter: str
    value: float
    unit: str
    relative_change: float
    reaches_gate: bool
    best_margin: float
    #: with ``judge --fidelity nonlinear`` or ``piston``: whether that fidelity passes the changed
    #: point at the gate (a suggestion it fails is never made); None where not checked
    confirmed: bool | None = None

    @property
    def kind(self) -> str:
        """``design`` (the machine or its oil) or ``operation`` (how it is run)."""
        return "operation" if BY_PATH[self.parameter].kind == "operation" else "design"

    def moved_to(self, value: float, **changes: Any) -> Suggestion:
        """The suggestion at another ``value`` [SI], its relative change from the same present
        value (the one the closed form's advice was made from), with ``changes`` to its other fields.

        Parameters
        ----------
        value
            the new value, SI
        changes
            other fields to set (``confirmed=True``)

        Returns
        -------
        suggestion : Suggestion
            the suggestion moved, SI
        """
        present = self.value / (1.0 + self.relative_change)
        return dataclasses.replace(self, value=value, relative_change=value / present - 1.0, **changes)


@dataclass(frozen=True)
class SuggestionTable:
    """The suggestions of a block of F points over P parameters, as columns (F, P), each row
    already in the order the point's suggestions are given: ``order`` the parameter (an index
    into ``parameters``, whose SI units are ``units``) of each place, ``value`` [SI],
    ``relative_change`` [-], ``reaches_gate``, ``best_margin`` [-] and ``kept`` (a suggestion
    that is made: False where no value of the parameter's range lets the rotor start)."""

    parameters: tuple[str, ...]
    units: tuple[str, ...]
    order: NDArray[np.intp]
    value: NDArray[np.float64]
    relative_change: NDArray[np.float64]
    reaches_gate: NDArray[np.bool_]
    best_margin: NDArray[np.float64]
    kept: NDArray[np.bool_]

    def row(self, point: int) -> tuple[Suggestion, ...]:
        """The ``point``-th row's suggestions, in their order (plain floats, as ``tolist`` gives them).

        Parameters
        ----------
        point
            the row, 0 <= point < F

        Returns
        -------
        suggestions : tuple[Suggestion, ...]
            the kept suggestions of the row, in the row's order
        """
        columns = (self.order, self.value, self.relative_change, self.reaches_gate, self.best_margin, self.kept)
        return tuple(Suggestion(self.parameters[k], value, self.units[k], change, reaches, margin)
                     for k, value, change, reaches, margin, kept in zip(*(column[point].tolist() for column in columns))
                     if kept)


class PointAdvice(Sequence[Suggestion]):
    """One point's suggestions, smallest relative change first: a read-only sequence of
    :class:`Suggestion` made from its row of a :class:`SuggestionTable` when first read (or
    given made, :meth:`of`). It equals any sequence of the same suggestions (a list among them),
    and pickles as its suggestions, not as its block's table."""

    __slots__ = ("_made", "_point", "_table")

    def __init__(self, table: SuggestionTable | None, point: int = 0) -> None:
        self._table, self._point = table, point
        self._made: tuple[Suggestion, ...] | None = None if table is not None else ()

    @classmethod
    def of(cls, suggestions: Sequence[Suggestion]) -> PointAdvice:
        """The advice of the suggestions given, made already.

        Parameters
        ----------
        suggestions
            the point's suggestions, in their order

        Returns
        -------
        advice : PointAdvice
            PointAdvice
        """
        advice = cls(None)
        advice._made = tuple(suggestions)
        return advice

    def copy(self) -> PointAdvice:
        """Another sequence of the same suggestions (of the same row, made when it is read).

        Returns
        -------
        advice : PointAdvice
            PointAdvice
        """
        again = PointAdvice(self._table, self._point)
        again._made = self._made
        return again

    def _suggestions(self) -> tuple[Suggestion, ...]:
        if self._made is None:
            assert self._table is not None
            self._made, self._table = self._table.row(self._point), None
        return self._made

    @overload
    def __getitem__(self, index: int) -> Suggestion: ...

    @overload
    def __getitem__(self, index: slice) -> list[Suggestion]: ...

    def __getitem__(self, index: int | slice) -> Suggestion | list[Suggestion]:
        if isinstance(index, slice):
            return list(self._suggestions()[index])
        return self._suggestions()[index]

    def __len__(self) -> int:
        return len(self._suggestions())

    def __iter__(self) -> Iterator[Suggestion]:
        return iter(self._suggestions())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (PointAdvice, list, tuple)):
            return list(self._suggestions()) == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]   # equal to lists, so unhashable as they are

    def __repr__(self) -> str:
        return f"PointAdvice({list(self._suggestions())!r})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (PointAdvice.of, (self._suggestions(),))

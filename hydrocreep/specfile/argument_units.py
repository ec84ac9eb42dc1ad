"""A library argument that is a physical quantity, given as the spec gives one: an SI number,
a text with its unit (``"0.5 s"``, ``"8 MPa"``, parsed as a spec's field by
:func:`hydrocreep.specfile.units.parse_quantity`), or a pint ``Quantity`` (``0.5 * ureg.s``).
Each becomes the SI float the core takes; a text or quantity of another dimension, or one
that is no quantity, is an :class:`~hydrocreep.errors.ArgumentError` naming the argument.
A number is passed on as it is, for :mod:`hydrocreep.model.arguments` to check (its type,
its range) with the argument's SI unit in the message."""

from __future__ import annotations

import numbers
from collections.abc import Iterable
from typing import Any

from hydrocreep.errors import ArgumentError
from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity

__all__ = ["si_range", "si_value"]


def _is_pint_quantity(value: Any) -> bool:
    """Whether ``value`` is a pint Quantity (of any registry), told without importing pint."""
    return all(hasattr(value, name) for name in ("magnitude", "units", "dimensionality", "to"))


def si_value(name: str, value: Any, dimension: str) -> Any:
    """``value`` in the SI unit of ``dimension`` (a :data:`~hydrocreep.specfile.units.DIMENSIONS`
    name) where it is a text with a unit or a pint quantity; anything else as it is.

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed: a number (SI), a text with a unit or a pint quantity
    dimension
        the quantity's dimension, a name of :data:`~hydrocreep.specfile.units.DIMENSIONS`

    Returns
    -------
    value : Any
        in the dimension's SI unit where it had a unit; else as given
    """
    if isinstance(value, str):
        try:
            return parse_quantity(value, DIMENSIONS[dimension])
        except UnitError as error:
            raise ArgumentError(name, str(error)) from None
    if _is_pint_quantity(value):
        magnitude = value.magnitude
        if isinstance(magnitude, bool) or not isinstance(magnitude, numbers.Real):
            raise ArgumentError(name, f"expected one quantity ({DIMENSIONS[dimension].article}), got the "
                                      f"{type(magnitude).__name__} magnitude of {value!r:.60}")
        return si_value(name, f"{float(magnitude)!r} {value.units}", dimension)
    return value


def si_range(name: str, value: Any, dimension: str) -> Any:
    """``value``, a ``(min, max)`` pair, each end in SI (:func:`si_value`, named ``name[0]``,
    ``name[1]``); a text, or anything that is not a pair, as it is (for the range's check to
    refuse).

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed: a ``(min, max)`` pair
    dimension
        the quantity's dimension, a name of :data:`~hydrocreep.specfile.units.DIMENSIONS`

    Returns
    -------
    value : Any
        the pair with each end in the dimension's SI unit; else as given
    """
    if value is None or isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        return value
    items = list(value)
    if len(items) != 2:
        return items
    return tuple(si_value(f"{name}[{k}]", item, dimension) for k, item in enumerate(items))

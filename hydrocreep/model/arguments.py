"""The arguments of the library's entry points, checked before any work: a wrong type or value
is an :class:`~hydrocreep.errors.ArgumentError` naming the argument, as a spec's mistake names
its field, never a ``TypeError`` from deep inside numpy (``min_margin="1.2"``) or a value
silently converted (``duration="0.5"``). Numbers are Python's or numpy's, never text, never a
boolean; whole numbers are integers (``samples=1.5`` is refused, not rounded)."""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Callable, Iterable
from typing import Any, cast

from hydrocreep.errors import ArgumentError

__all__ = ["callable_or_none", "flag", "number", "number_range", "path", "paths", "text", "whole"]


def _given(value: Any) -> str:
    shown = repr(value)
    return f"{shown[:60]}{'…' if len(shown) > 60 else ''} ({type(value).__name__})"


def number(name: str, value: Any, *, low: float = -math.inf, high: float = math.inf, low_included: bool = True,
           high_included: bool = True, none: bool = False, unit: str = "") -> float | None:
    """``value`` as a float: a real number within ``low .. high`` (ends included or not), or
    None where ``none``; ``unit`` says which (SI) number is expected, for the message.

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed
    low, high
        the interval the number must lie in, in ``unit``
    low_included, high_included
        whether ``low``, ``high`` themselves are allowed
    none
        whether None is accepted (and returned)
    unit
        the (SI) unit of the number expected, for the message; empty for none

    Returns
    -------
    number : float | None
        ``value`` as a float, in ``unit``; None where ``none`` and ``value`` is None
    """
    if value is None and none:
        return None
    what = f"a{' finite' if math.isinf(low) and math.isinf(high) else ''} number{f' in {unit}' if unit else ''}"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ArgumentError(name, f"expected {what}{' or None' if none else ''}, got {_given(value)}")
    result = float(value)
    above = result >= low if low_included else result > low
    below = result <= high if high_included else result < high
    if not (math.isfinite(result) and above and below):
        bounds = [f"{'>=' if low_included else '>'} {low:g}" if math.isfinite(low) else "",
                  f"{'<=' if high_included else '<'} {high:g}" if math.isfinite(high) else ""]
        expected = " and ".join(bound for bound in bounds if bound)
        raise ArgumentError(name, f"expected {what}{f' {expected}' if expected else ''}, got {result!r}")
    return result


def number_range(name: str, value: Any, *, low: float = -math.inf, low_included: bool = True, none: bool = False,
                 unit: str = "") -> tuple[float, float] | None:
    """``value`` as ``(min, max)``: two numbers (:func:`number`, above ``low``), the first not
    above the second; or None where ``none``.

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed: two numbers
    low
        the lowest value either number may take, in ``unit``
    low_included
        whether ``low`` itself is allowed
    none
        whether None is accepted (and returned)
    unit
        the (SI) unit of the numbers expected, for the message; empty for none

    Returns
    -------
    bounds : tuple[float, float] | None
        ``(min, max)``, in ``unit``; None where ``none`` and ``value`` is None
    """
    if value is None and none:
        return None
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable) or len(items := list(value)) != 2:
        raise ArgumentError(name, f"expected (min, max), two numbers{f' in {unit}' if unit else ''}"
                                  f"{' or None' if none else ''}, got {_given(value)}")
    first, second = (number(f"{name}[{k}]", item, low=low, low_included=low_included, unit=unit)
                     for k, item in enumerate(items))
    assert first is not None and second is not None
    if first > second:
        raise ArgumentError(name, f"expected (min, max) with min <= max, got ({first!r}, {second!r})")
    return first, second


def whole(name: str, value: Any, *, low: int = 0, high: int | None = None, none: bool = False) -> int | None:
    """``value`` as an int: an integer (not a float, even 2.0: nothing is rounded) within
    ``low .. high``, or None where ``none``.

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed
    low, high
        the interval the integer must lie in (``high`` None: no upper end), [-]
    none
        whether None is accepted (and returned)

    Returns
    -------
    integer : int | None
        ``value``, [-]; None where ``none`` and ``value`` is None
    """
    if value is None and none:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ArgumentError(name, f"expected a whole number (an int){' or None' if none else ''}, got {_given(value)}")
    result = int(value)
    if result < low or (high is not None and result > high):
        upper = f" to {high:,}" if high is not None else " or more"
        raise ArgumentError(name, f"expected a whole number from {low:,}{upper}, got {result:,}")
    return result


def flag(name: str, value: Any) -> bool:
    """``value``, which must be True or False (not 0, 1 or 'yes').

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed

    Returns
    -------
    flag : bool
        ``value``
    """
    if not isinstance(value, bool):
        raise ArgumentError(name, f"expected True or False, got {_given(value)}")
    return value


def text(name: str, value: Any, *, none: bool = False) -> str | None:
    """``value``, which must be a string (or None where ``none``).

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed
    none
        whether None is accepted (and returned)

    Returns
    -------
    string : str | None
        ``value``; None where ``none`` and ``value`` is None
    """
    if value is None and none:
        return None
    if not isinstance(value, str):
        raise ArgumentError(name, f"expected a string{' or None' if none else ''}, got {_given(value)}")
    return value


def path(name: str, value: Any, *, none: bool = False) -> Any:
    """``value``, which must be a path (a string or an ``os.PathLike``), or None where ``none``.

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed
    none
        whether None is accepted (and returned)

    Returns
    -------
    path : Any
        ``value`` as given (a string or an ``os.PathLike``); None where ``none`` and ``value`` is None
    """
    if value is None and none:
        return None
    if not isinstance(value, (str, os.PathLike)):
        raise ArgumentError(name, f"expected a path (a string or a pathlib.Path){' or None' if none else ''}, "
                                  f"got {_given(value)}")
    return value


def paths(name: str, value: Any) -> list[Any]:
    """``value``, a list (any iterable but a string) of paths; a single path is refused, since
    a string iterated would be its characters.

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed

    Returns
    -------
    paths : list[Any]
        a list of the paths, as given
    """
    if isinstance(value, (str, bytes, os.PathLike)):
        raise ArgumentError(name, f"expected a list of paths, got the single path {_given(value)}: give [path]")
    if not isinstance(value, Iterable):
        raise ArgumentError(name, f"expected a list of paths, got {_given(value)}")
    items = list(value)
    for index, item in enumerate(items):
        path(f"{name}[{index}]", item)
    return items


def callable_or_none(name: str, value: Any) -> Callable[..., Any] | None:
    """``value``, a callable or None.

    Parameters
    ----------
    name
        the argument's name, for the message
    value
        what the caller passed

    Returns
    -------
    function : Callable[..., Any] | None
        ``value``, a callable or None
    """
    if value is not None and not callable(value):
        raise ArgumentError(name, f"expected a function or None, got {_given(value)}")
    return cast("Callable[..., Any] | None", value)

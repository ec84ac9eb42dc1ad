"""SI values in the units engineers read on a test rig, for tables (exact factors)."""

from __future__ import annotations

import math

__all__ = ["degrees", "json_number", "litres_per_minute", "megapascal", "rpm", "significant", "with_unit",
           "zero_within"]


def json_number(value: object) -> object:
    """A value as JSON can hold it: numpy scalars become Python numbers, and non-finite floats
    (NaN, inf) become None (null); the verdict beside them says why.

    Parameters
    ----------
    value
        a value of a document

    Returns
    -------
    value : object
        a Python number, None, or ``value`` as it is
    """
    if isinstance(value, float):  # a float or a numpy.float64 (a subclass), the common cases first
        return float(value) if math.isfinite(value) else None
    kind = type(value)
    if kind is int or kind is str or value is None:
        return value
    if hasattr(value, "item") and hasattr(value, "dtype"):  # a numpy scalar
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def rpm(radians_per_second: float) -> float:
    """[rad/s] -> [rev/min].

    Parameters
    ----------
    radians_per_second
        a speed, [rad/s]

    Returns
    -------
    speed : float
        the speed, [rev/min]
    """
    return radians_per_second * 60.0 / (2.0 * math.pi)


def degrees(radians: float) -> float:
    """[rad] -> [deg].

    Parameters
    ----------
    radians
        an angle, [rad]

    Returns
    -------
    angle : float
        the angle, [deg]
    """
    return math.degrees(radians)


def megapascal(pascal: float) -> float:
    """[Pa] -> [MPa].

    Parameters
    ----------
    pascal
        a pressure, [Pa]

    Returns
    -------
    pressure : float
        the pressure, [MPa]
    """
    return pascal / 1e6


def litres_per_minute(cubic_metres_per_second: float) -> float:
    """[m^3/s] -> [L/min].

    Parameters
    ----------
    cubic_metres_per_second
        a flow, [m^3/s]

    Returns
    -------
    flow : float
        the flow, [L/min]
    """
    return cubic_metres_per_second * 60_000.0


def significant(value: float, digits: int = 4) -> str:
    """``value`` to ``digits`` significant figures; ``inf`` as the infinity sign, NaN as a dash.

    Parameters
    ----------
    value
        a number
    digits
        the significant figures

    Returns
    -------
    text : str
        the number's text
    """
    if math.isnan(value):
        return "–"
    if math.isinf(value):
        return "∞" if value > 0 else "-∞"
    if value == 0:
        return "0"
    magnitude = math.floor(math.log10(abs(value)))
    if -4 <= magnitude < 6:
        decimals = max(digits - 1 - magnitude, 0)
        return f"{value:.{decimals}f}"
    return f"{value:.{digits - 1}e}"


def with_unit(value: float, unit: str, digits: int = 4) -> str:
    """``value`` to ``digits`` significant figures and its unit; a value not known (NaN) as a
    dash alone (``–``, not ``– rpm``).

    Parameters
    ----------
    value
        a number, in ``unit``
    unit
        its unit's label
    digits
        the significant figures

    Returns
    -------
    text : str
        the number and its unit
    """
    shown = significant(value, digits)
    return shown if shown == "–" else f"{shown} {unit}"


#: How far below the scale of its own quantity a computed value is rounding, not a value: a
#: float sum of terms of the scale's size carries errors of about 1e-16 of it, times the
#: number of operations; 1e-9 of the scale is far above that and far below the 4
#: significant figures a value is shown with.
ROUNDING = 1e-9


def zero_within(value: float, scale: float) -> float:
    """``value``, or 0 where it is within rounding of zero against ``scale`` (the size of the
    quantity it comes from: a pressure of -5.6e-9 Pa from a swing of 12 MPa is 0).

    Parameters
    ----------
    value
        a quantity's value
    scale
        the size of the quantity it comes from, in the same unit

    Returns
    -------
    value : float
        ``value``, or 0, in its unit
    """
    return 0.0 if math.isfinite(value) and abs(value) <= ROUNDING * abs(scale) else value

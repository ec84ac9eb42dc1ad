"""The units a person reads the results in: ``si``, ``engineering`` (the default) or ``imperial``.

The core computes in SI; a report converts each number at the edge, by the quantity's SI unit,
through one table (:data:`DISPLAY_UNITS`): its unit in each system and the function from SI to
it. ``engineering`` is what a test rig reads (MPa, L/min, rpm, deg, N*m) and what every report
gave before the choice existed, by the same arithmetic (:mod:`hydrocreep.report.display`), so
its numbers are the same to the bit. ``imperial`` is US customary: psi, US gallons a minute,
cubic inches, pound-force feet.

The system in force is a context (as :func:`decimal.localcontext` holds a precision):
:func:`using` sets it around a report's rendering, and :func:`convert`, :func:`unit_of` and
:func:`value_text` read it, so that every sentence built in :mod:`hydrocreep.report` follows
it without each function taking it. JSON always stays SI, with its ``units`` block.

The factors are exact by definition: 1 in = 25.4 mm, 1 lb = 0.45359237 kg, standard gravity
9.80665 m/s^2 (so 1 lbf = 4.4482216152605 N, 1 psi = 6894.757293168361 Pa), 1 US gallon =
231 in^3 = 3.785411784 L (NIST SP 811, Appendix B); a test compares them with pint's.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from hydrocreep.model.modes import UNIT_SYSTEMS
from hydrocreep.report.display import degrees, litres_per_minute, megapascal, rpm, significant, with_unit

if TYPE_CHECKING:
    from hydrocreep.model.parameters import Quantity

__all__ = [
    "DEFAULT",
    "DISPLAY_UNITS",
    "SYSTEMS",
    "DisplayUnit",
    "amount",
    "check_system",
    "convert",
    "convert_column",
    "current",
    "flow_text",
    "parameter_unit",
    "quantity_text",
    "quantity_unit",
    "unit_of",
    "using",
    "value_text",
]

#: The unit systems, in the order the option lists them.
SYSTEMS = UNIT_SYSTEMS
#: The system of every report when none is chosen.
DEFAULT = "engineering"

_INCH = 0.0254                       # [m]
_POUND = 0.45359237                  # [kg]
_POUND_FORCE = _POUND * 9.80665      # [N]
_PSI = _POUND_FORCE / _INCH**2       # [Pa]
_US_GALLON = 231 * _INCH**3          # [m^3]
_FOOT = 12 * _INCH                   # [m]


@dataclass(frozen=True)
class DisplayUnit:
    """A unit as a report shows it (``label``) and the function from the SI value to it."""

    label: str
    from_si: Callable[[float], float]


def _scaled(label: str, si_per_unit: float, offset: float = 0.0) -> DisplayUnit:
    """A unit ``si_per_unit`` SI units large (shown = SI / si_per_unit - offset)."""
    return DisplayUnit(label, lambda value: value / si_per_unit - offset)


def _same(label: str) -> DisplayUnit:
    return DisplayUnit(label, float)


#: Each quantity's unit in each system, by its SI unit (as the JSON ``units`` block names it).
#: A unit not listed here is shown in SI in every system.
DISPLAY_UNITS: dict[str, dict[str, DisplayUnit]] = {
    "Pa": {"si": _same("Pa"), "engineering": DisplayUnit("MPa", megapascal), "imperial": _scaled("psi", _PSI)},
    "m^3/s": {"si": _same("m^3/s"), "engineering": DisplayUnit("L/min", litres_per_minute),
              "imperial": _scaled("gpm", _US_GALLON / 60.0)},
    "rad/s": {"si": _same("rad/s"), "engineering": DisplayUnit("rpm", rpm), "imperial": DisplayUnit("rpm", rpm)},
    "rad": {"si": _same("rad"), "engineering": DisplayUnit("deg", degrees), "imperial": DisplayUnit("deg", degrees)},
    "N*m": {"si": _same("N*m"), "engineering": _same("N*m"), "imperial": _scaled("lbf*ft", _POUND_FORCE * _FOOT)},
    "m^3/rev": {"si": _same("m^3/rev"), "engineering": _scaled("cm^3/rev", 1e-6),
                "imperial": _scaled("in^3/rev", _INCH**3)},
    "m^3": {"si": _same("m^3"), "engineering": _scaled("L", 1e-3), "imperial": _scaled("in^3", _INCH**3)},
    "m": {"si": _same("m"), "engineering": _scaled("mm", 1e-3), "imperial": _scaled("in", _INCH)},
    "kg*m^2": {"si": _same("kg*m^2"), "engineering": _same("kg*m^2"), "imperial": _scaled("lb*ft^2", _POUND * _FOOT**2)},
    "Pa*s": {"si": _same("Pa*s"), "engineering": _scaled("mPa*s", 1e-3), "imperial": _scaled("cP", 1e-3)},
    "s": {"si": _same("s"), "engineering": _same("s"), "imperial": _same("s")},
    "K": {"si": _same("K"), "engineering": _scaled("degC", 1.0, 273.15),
          "imperial": DisplayUnit("degF", lambda kelvin: kelvin * 9.0 / 5.0 - 459.67)},
}

_SYSTEM: contextvars.ContextVar[str] = contextvars.ContextVar("hydrocreep_units", default=DEFAULT)


def check_system(name: str) -> str:
    """``name`` if it is a unit system, else a ValueError that lists them.

    Parameters
    ----------
    name
        the unit system's name

    Returns
    -------
    name : str
        ``name``, checked
    """
    if name not in SYSTEMS:
        raise ValueError(f"units must be one of {', '.join(SYSTEMS)}, not {name!r}")
    return name


def current() -> str:
    """The unit system in force (:data:`DEFAULT` outside :func:`using`).

    Returns
    -------
    name : str
        the unit system's name
    """
    return _SYSTEM.get()


@contextlib.contextmanager
def using(system: str | None) -> Iterator[str]:
    """Render in ``system`` inside the block (None: leave the one in force).

    Parameters
    ----------
    system
        the unit system's name, or None

    Yields
    ------
    name : str
        the unit system in force in the block
    """
    if system is None:
        yield current()
        return
    token = _SYSTEM.set(check_system(system))
    try:
        yield system
    finally:
        _SYSTEM.reset(token)


def _unit(si_unit: str, system: str | None) -> DisplayUnit:
    by_system = DISPLAY_UNITS.get(si_unit)
    if by_system is None:
        return _same(si_unit)
    return by_system[system or current()]


def convert(value: float, si_unit: str, system: str | None = None) -> float:
    """SI ``value`` of a quantity whose SI unit is ``si_unit``, in ``system``'s unit (default:
    the one in force); NaN and infinities stay what they are.

    Parameters
    ----------
    value
        a quantity's value, SI
    si_unit
        its SI unit
    system
        the unit system, or None (the one in force)

    Returns
    -------
    value : float
        the value in ``system``'s unit
    """
    if not math.isfinite(value):
        return value
    return _unit(si_unit, system).from_si(value)


def unit_of(si_unit: str, system: str | None = None) -> str:
    """The label of ``si_unit``'s quantity in ``system`` (default: the one in force): ``MPa``.

    Parameters
    ----------
    si_unit
        the SI unit
    system
        the unit system, or None (the one in force)

    Returns
    -------
    label : str
        the unit's label
    """
    return _unit(si_unit, system).label


def value_text(value: float, si_unit: str, digits: int = 4, system: str | None = None) -> str:
    """``10.00 MPa``: SI ``value`` in the system's unit to ``digits`` significant figures, with it.

    Parameters
    ----------
    value
        a quantity's value, SI
    si_unit
        its SI unit
    digits
        the significant figures
    system
        the unit system, or None (the one in force)

    Returns
    -------
    text : str
        the number and its unit
    """
    return f"{significant(convert(value, si_unit, system), digits)} {unit_of(si_unit, system)}"


def quantity_text(value: float, si_unit: str, digits: int = 4, system: str | None = None) -> str:
    """``10.00 MPa`` as :func:`value_text` gives it, but a value not known (NaN) as a dash alone
    (``–``, not ``– rpm``).

    Parameters
    ----------
    value
        a quantity's value, SI
    si_unit
        its SI unit
    digits
        the significant figures
    system
        the unit system, or None (the one in force)

    Returns
    -------
    text : str
        the number and its unit, or a dash
    """
    return with_unit(convert(value, si_unit, system), unit_of(si_unit, system), digits)


def convert_column(values: Any, si_unit: str, system: str | None = None) -> Any:
    """A column of SI values (a sequence or an array) in ``system``'s unit, value by value by
    :func:`convert` (so each is the number a table shows, to the bit): a float array; the
    column itself where the unit is SI's.

    Parameters
    ----------
    values
        the column's values, SI
    si_unit
        their SI unit
    system
        the unit system, or None (the one in force)

    Returns
    -------
    values : Any
        the column in ``system``'s unit
    """
    import numpy as np

    unit = _unit(si_unit, system)
    if unit.label == si_unit:
        return values
    return np.fromiter((unit.from_si(float(v)) if math.isfinite(v) else v for v in values), dtype=float,
                       count=len(values))


def amount(value: float, si_unit: str, spec: str = ".4g", system: str | None = None) -> str:
    """``10 MPa``: SI ``value`` in the system's unit, formatted by ``spec`` (``.4g``), with it.

    Parameters
    ----------
    value
        a quantity's value, SI
    si_unit
        its SI unit
    spec
        the format spec of the number
    system
        the unit system, or None (the one in force)

    Returns
    -------
    text : str
        the number and its unit
    """
    return f"{convert(value, si_unit, system):{spec}} {unit_of(si_unit, system)}"


def quantity_unit(si_unit: str, display_unit: str, display_factor: float, system: str | None = None,
                  display_offset: float = 0.0) -> DisplayUnit:
    """The unit a declared quantity (:class:`hydrocreep.model.parameters.Quantity`) is shown
    in: in ``engineering``, the registry's own display unit (a bulk modulus in GPa, a viscosity
    in mPa*s); in the others, its SI unit's in :data:`DISPLAY_UNITS`.

    Parameters
    ----------
    si_unit
        the quantity's SI unit
    display_unit
        the registry's display unit
    display_factor
        SI value per display unit
    system
        the unit system, or None (the one in force)
    display_offset
        the display unit's offset from SI's (a temperature in degC), in the display unit

    Returns
    -------
    unit : DisplayUnit
        DisplayUnit
    """
    if (system or current()) == "engineering" or si_unit not in DISPLAY_UNITS:
        return _scaled(display_unit, display_factor, display_offset)
    return _unit(si_unit, system)


def parameter_unit(parameter: Quantity, system: str | None = None) -> DisplayUnit:
    """The unit a spec field (a sweep's axis, a fit's parameter) is shown in: a dimensionless
    one in its registry unit, else as :func:`quantity_unit` gives it.

    Parameters
    ----------
    parameter
        Quantity, the spec field (:mod:`hydrocreep.model.parameters`)
    system
        the unit system, or None (the one in force)

    Returns
    -------
    unit : DisplayUnit
        DisplayUnit
    """
    if parameter.dimension is None:
        return _scaled(parameter.display_unit, parameter.display_factor, parameter.display_offset)
    from hydrocreep.specfile.units import DIMENSIONS

    return quantity_unit(DIMENSIONS[parameter.dimension].si_unit, parameter.display_unit, parameter.display_factor,
                         system, parameter.display_offset)


def flow_text(flow: float, digits: int = 4) -> str:
    """A lowest stable flow [m^3/s] as every human format gives it: ``0 (any)`` where it is not
    above zero (the leakage alone keeps the rotor stable at any demand), a dash where there is
    none (NaN: no breakaway), else the number in the system's unit.

    Parameters
    ----------
    flow
        a lowest stable flow, [m^3/s]
    digits
        the significant figures

    Returns
    -------
    text : str
        the flow and its unit, ``0 (any)`` or a dash
    """
    if math.isfinite(flow) and flow <= 0.0:
        return "0 (any)"
    return significant(convert(flow, "m^3/s"), digits)

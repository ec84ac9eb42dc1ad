"""The units of each dimension as a regular expression, for the spec's JSON Schema.

JSON Schema cannot compute a dimension, but it can list spellings: each dimension's units are
built here from a few families of unit names (lengths, masses, times, pressures, forces,
volumes, angles) combined the way the dimension is made (a moment of inertia is a mass times a
length squared, a volume flow a volume over a time). An editor checking a spec against the
schema then flags ``0.01 kg*m`` for a moment of inertia (a mass times a length) and ``10 Mpa``
(no such unit) where the tool would refuse them, instead of only after a run.

The lists are a subset of what the tool reads (any unit pint knows, of the right dimension):
every unit of :data:`hydrocreep.specfile.unit_table.COMMON_UNITS` is in them, and
``tests/test_messages.py`` checks that every name listed is read by the tool as its
dimension. A unit the tool reads but the schema does not list (a rare pint name) is flagged
by an editor and still judged by the tool.
"""

from __future__ import annotations

import functools
import re

__all__ = ["covering_spellings", "unit_pattern"]

#: The families of unit names a dimension's units are made of.
_FAMILIES: dict[str, tuple[str, ...]] = {
    "length": ("m", "mm", "cm", "dm", "um", "\u00b5m", "\u03bcm", "km", "in", "inch", "ft", "foot", "meter", "metre",
               "millimeter", "millimetre", "centimeter", "centimetre"),
    "mass": ("kg", "g", "lb", "gram", "kilogram"),
    "time": ("s", "ms", "min", "h", "hr", "sec", "second", "minute", "hour"),
    "pressure": ("Pa", "mPa", "hPa", "kPa", "MPa", "GPa", "bar", "mbar", "kbar", "psi", "ksi", "atm", "pascal"),
    "force": ("N", "kN", "mN", "lbf", "newton"),
    "angle": ("deg", "degree", "degrees", "rad", "radian", "radians", "arcmin", "arcsec", "turn", "\u00b0"),
    "named volume": ("L", "l", "mL", "ml", "liter", "litre", "milliliter", "millilitre", "cc", "gal", "gallon"),
    "named flow": ("gpm", "lpm"),
    "energy": ("J", "mJ", "kJ"),
    "named dynamic viscosity": ("cP", "P", "poise", "centipoise"),
    "named kinematic viscosity": ("cSt", "St", "stokes", "centistokes"),
    "named angular speed": ("rpm",),
    "temperature": ("K", "kelvin", "degC", "\u00b0C", "celsius", "degree_Celsius", "degF", "\u00b0F", "fahrenheit",
                    "degree_Fahrenheit"),
}

# A form is a sequence of tokens: a family, an operator ("*", "/"), a power ("^2", "^3",
# "^0.5") or the "1" of a reciprocal.
_VOLUMES = [("named volume",), ("length", "^3")]
_FLOWS = [*((*volume, "/", "time") for volume in _VOLUMES), ("named flow",)]
_FORMS: dict[str, list[tuple[str, ...]]] = {
    "length": [("length",)],
    "angle": [("angle",)],
    "volume": _VOLUMES,
    "pressure": [("pressure",)],
    "compressibility": [("1", "/", "pressure")],
    "volume flow": _FLOWS,
    "moment of inertia": [("mass", "*", "length", "^2"), ("length", "^2", "*", "mass")],
    "torque": [("force", "*", "length"), ("length", "*", "force"), ("energy",)],
    "dynamic viscosity": [("pressure", "*", "time"), ("named dynamic viscosity",)],
    "time": [("time",)],
    "angular speed": [("named angular speed",), ("angle", "/", "time")],
    "throttle coefficient": [(*flow, "/", "pressure", "^0.5") for flow in _FLOWS],
    "kinematic viscosity": [("length", "^2", "/", "time"), ("named kinematic viscosity",)],
    "density": [("mass", "/", *volume) for volume in _VOLUMES],
    "temperature": [("temperature",)],
    "temperature difference": [("temperature",)],
    "thermal expansion": [("1", "/", "temperature")],
}

#: Each operator and power as a regular expression (spaces allowed around it, ``**`` for ``^``)
#: and as one spelling of it.
_TOKENS: dict[str, tuple[str, tuple[str, ...]]] = {
    "*": (r"\s*(\*|\u00b7)\s*", ("*",)),
    "/": (r"\s*/\s*", ("/",)),
    "^2": (r"\s*(\^|\*\*)\s*2", ("^2", "**2")),
    "^3": (r"\s*(\^|\*\*)\s*3", ("^3", "**3")),
    "^0.5": (r"\s*(\^|\*\*)\s*(0\.5|\(\s*1\s*/\s*2\s*\))", ("^0.5", "**0.5", "^(1/2)")),
    "1": ("1", ("1",)),
}


def _names(names: tuple[str, ...]) -> str:
    """An alternation of unit names, longest first (so that ``mm`` is not read as ``m``)."""
    return "(" + "|".join(re.escape(name) for name in sorted(names, key=len, reverse=True)) + ")"


def _token_pattern(token: str) -> str:
    return _names(_FAMILIES[token]) if token in _FAMILIES else _TOKENS[token][0]


@functools.cache
def unit_pattern(dimension: str) -> str:
    """The units of ``dimension`` (:data:`hydrocreep.specfile.units.DIMENSIONS`) as a regular
    expression (ECMA-262 and Python alike), to follow a number in a value's pattern.

    Parameters
    ----------
    dimension
        a name of :data:`~hydrocreep.specfile.units.DIMENSIONS`

    Returns
    -------
    pattern : str
        the regular expression
    """
    return "(" + "|".join("".join(_token_pattern(token) for token in form) for form in _FORMS[dimension]) + ")"


def covering_spellings(dimension: str) -> list[str]:
    """Spellings of the units of ``dimension`` that use every name of every family and every
    spelling of every operator at least once, each form varied one token at a time from its
    first spellings (all combinations are tens of thousands; a unit's dimension is the product
    of its names', so each name checked in its place checks them all).

    Parameters
    ----------
    dimension
        a name of :data:`~hydrocreep.specfile.units.DIMENSIONS`

    Returns
    -------
    spellings : list[str]
        the unit spellings
    """
    found: list[str] = []
    for form in _FORMS[dimension]:
        choices = [_FAMILIES[token] if token in _FAMILIES else _TOKENS[token][1] for token in form]
        first = [options[0] for options in choices]
        found.append("".join(first))
        for position, options in enumerate(choices):
            found.extend("".join([*first[:position], option, *first[position + 1:]]) for option in options[1:])
    return found

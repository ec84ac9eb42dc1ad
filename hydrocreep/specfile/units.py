"""Parsing of dimensional values such as ``20 mm``, ``10 MPa`` or ``26 L/min`` into SI floats.

Units come from pint's default registry, so any unit of the right dimension is accepted. The
registry works with exact fractions: ``1 L``, ``1000 cm^3`` and ``0.001 m^3`` all become the
same rational number of cubic metres before the single rounding to a float, so a design
written in different units gives bit-identical results.

pint is imported on first use only; building its registry is cached on disk by pint itself.
The units specs use most are looked up in :data:`hydrocreep.specfile.unit_table.COMMON_UNITS`
(pint's own factors, kept equal to pint by a test), so a typical spec is read without
importing pint at all.
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any, cast

from hydrocreep.errors import HydrocreepError
from hydrocreep.specfile.numbers import DECIMAL, number_problem
from hydrocreep.specfile.problems import describe_value
from hydrocreep.specfile.unit_table import COMMON_UNITS

if TYPE_CHECKING:
    import pint

__all__ = ["DIMENSIONS", "Dimension", "UnitError", "parse_quantity", "registry", "split_quantity", "split_range",
           "unit_conversion"]

# Longest value text accepted: a unit expression needs far less, and pint's parser is not
# meant for adversarial input.
_MAX_TEXT_LENGTH = 100

# Names engineers use that pint does not define (US gallons, as pint's `gallon`).
_EXTRA_DEFINITIONS = (
    "gpm = gallon / minute",
    "lpm = liter / minute",
)


_NOT_FINITE = re.compile(r"\s*[-+]?\.?(nan|inf)", re.IGNORECASE)
# The registry computes exactly, so an exponent such as 9**9**9 or 1e999999999 would build an
# integer of billions of digits. Powers are limited to small exponents, one at a time.
_POWER = re.compile(r"(\^|\*\*)\s*\(?\s*[-+]?\s*(?P<exponent>[0-9.]*)")
_CHAINED_POWER = re.compile(r"(\^|\*\*)\s*\(?\s*[-+]?\s*[0-9.]+\s*\)?\s*(\^|\*\*)")
_BIG_DECIMAL_EXPONENT = re.compile(r"[0-9.][eE][-+]?[0-9]{4,}")
_MAX_POWER = 12
_NUMBER_AND_UNIT = re.compile(
    rf"^\s*(?P<number>[-+]?(?:[0-9]+/[0-9]+(?=\s)|{DECIMAL}))"
    r"\s*(?P<unit>\S(?:.*\S)?)?\s*$"
)
# The tokens of a unit expression: names, the operators * / and ·, parentheses, a power with
# one (possibly fractional) exponent, and the 1 of a reciprocal such as 1/Pa.
_UNIT_TOKEN = re.compile(
    r"""\s*(?:
      (?P<power>(?:\^|\*\*)\s*(?:[-+]?[0-9]+(?:\.[0-9]+)?|\(\s*[-+]?[0-9]+(?:\s*/\s*[0-9]+|\.[0-9]+)?\s*\)))
    | (?P<name>[^\W\d_]\w*|[°%Ω])
    | (?P<one>1(?=\s*/))
    | (?P<operator>[*/·])
    | (?P<open>\()
    | (?P<close>\))
    )""",
    re.VERBOSE,
)


class UnitError(HydrocreepError, ValueError):
    """A value whose unit is missing, unknown or of the wrong dimension."""


@dataclass(frozen=True)
class Dimension:
    """A physical dimension a spec field must have.

    Attributes
    ----------
    name
        what it is called in messages ("length")
    pint_dimension
        pint's dimensionality string ("[length]"); "" for angles, which pint
        counts as dimensionless
    si_unit
        the SI unit values are converted to
    example
        a valid value, shown in messages
    """

    name: str
    pint_dimension: str
    si_unit: str
    example: str

    @property
    def article(self) -> str:
        """``"a length"``, ``"an angle"``: the name with its indefinite article."""
        return ("an " if self.name[0] in "aeiou" else "a ") + self.name


DIMENSIONS: dict[str, Dimension] = {
    d.name: d
    for d in (
        Dimension("length", "[length]", "m", "20 mm"),
        Dimension("angle", "", "rad", "15 deg"),
        Dimension("volume", "[length]**3", "m^3", "1 L"),
        Dimension("pressure", "[mass]/[length]/[time]**2", "Pa", "10 MPa"),
        Dimension("compressibility", "[length]*[time]**2/[mass]", "1/Pa", "5.9e-10 1/Pa"),
        Dimension("volume flow", "[length]**3/[time]", "m^3/s", "26 L/min"),
        Dimension("moment of inertia", "[mass]*[length]**2", "kg*m^2", "0.01 kg*m^2"),
        Dimension("torque", "[mass]*[length]**2/[time]**2", "N*m", "30.1 N*m"),
        Dimension("dynamic viscosity", "[mass]/[length]/[time]", "Pa*s", "40 mPa*s"),
        Dimension("time", "[time]", "s", "0.5 s"),
        Dimension("angular speed", "1/[time]", "rad/s", "20 rpm"),
        Dimension("throttle coefficient", "[length]**3.5/[mass]**0.5", "m^3/s/Pa^0.5", "1.3 L/min/bar^0.5"),
        Dimension("kinematic viscosity", "[length]**2/[time]", "m^2/s", "46 mm^2/s"),
        Dimension("density", "[mass]/[length]**3", "kg/m^3", "870 kg/m^3"),
        Dimension("temperature", "[temperature]", "K", "60 degC"),
        Dimension("temperature difference", "[temperature]", "K", "5 K"),
        Dimension("thermal expansion", "1/[temperature]", "1/K", "7e-4 1/K"),
    )
}

# Temperatures are read here, not by pint: a Celsius or Fahrenheit reading is an offset scale,
# and the same unit means another thing in a difference (a tolerance of 5 degC is 5 K) and in a
# coefficient (1/degC is 1/K). Each entry: the SI value is number * scale + offset.
_KELVIN, _CELSIUS, _FAHRENHEIT = ("K", "kelvin"), ("degC", "°C", "celsius", "degree_Celsius"), (
    "degF", "°F", "fahrenheit", "degree_Fahrenheit")
_TEMPERATURE_UNITS: dict[str, dict[str, tuple[Fraction, Fraction]]] = {
    "temperature": {
        **{u: (Fraction(1), Fraction(0)) for u in _KELVIN},
        **{u: (Fraction(1), Fraction("273.15")) for u in _CELSIUS},
        **{u: (Fraction(5, 9), Fraction("273.15") - Fraction(160, 9)) for u in _FAHRENHEIT},
    },
    "temperature difference": {
        **{u: (Fraction(1), Fraction(0)) for u in (*_KELVIN, *_CELSIUS)},
        **{u: (Fraction(5, 9), Fraction(0)) for u in _FAHRENHEIT},
    },
    "thermal expansion": {
        **{f"1/{u}": (Fraction(1), Fraction(0)) for u in (*_KELVIN, *_CELSIUS)},
        **{f"1/{u}": (Fraction(9, 5), Fraction(0)) for u in _FAHRENHEIT},
    },
}


@functools.cache
def registry() -> pint.UnitRegistry[Any]:
    """The shared pint registry, exact (``Fraction``) arithmetic, built once per process.

    Returns
    -------
    registry : pint.UnitRegistry[Any]
        pint's UnitRegistry
    """
    import pint

    try:
        units: pint.UnitRegistry[Any] = pint.UnitRegistry(non_int_type=Fraction, cache_folder=":auto:")
    except OSError:  # an unwritable cache folder only costs start-up time
        units = pint.UnitRegistry(non_int_type=Fraction)
    for definition in _EXTRA_DEFINITIONS:
        units.define(definition)
    return units


def parse_quantity(text: Any, dimension: Dimension) -> float:
    """Convert a value with a unit to a float in the SI unit of ``dimension``.

    Raises :class:`UnitError` with a message meant for the user when the value is not text,
    has no unit, an unknown unit, the wrong dimension, or is not finite.

    Parameters
    ----------
    text
        the value as written, a number and a unit
    dimension
        Dimension, the quantity's dimension

    Returns
    -------
    value : float
        in the dimension's SI unit

    Examples
    --------
    >>> parse_quantity("26 L/min", DIMENSIONS["volume flow"])
    0.0004333333333333333
    """
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise UnitError(
            f"expected {dimension.article} with a unit such as '{dimension.example}', "
            f"got {describe_value(text)}"
        )
    if isinstance(text, (int, float)):
        raise _missing_unit(text, dimension)
    return _parse_text(text, dimension)


def unit_conversion(unit: str, dimension: Dimension) -> tuple[float, float]:
    """``(scale, offset)`` of ``unit`` for ``dimension``: a number in that unit is
    ``number * scale + offset`` in SI (the offset is not 0 for a temperature in degC or degF
    only). Raises :class:`UnitError` as :func:`parse_quantity` does.

    Parameters
    ----------
    unit
        a unit expression
    dimension
        Dimension, the quantity's dimension

    Returns
    -------
    scale : float
        SI per unit
    offset : float
        in the SI unit

    Examples
    --------
    >>> unit_conversion("degC", DIMENSIONS["temperature"])
    (1.0, 273.15)
    """
    scale = parse_quantity(f"1 {unit}", dimension)
    if dimension.name not in _TEMPERATURE_UNITS:
        return scale, 0.0
    exact_scale, offset = _TEMPERATURE_UNITS[dimension.name][re.sub(r"\s+", "", unit)]
    return float(exact_scale), float(offset)


#: Parsed texts: a folder of specs repeats the same few values ("30.1 N*m") thousands of
#: times, and parsing one exactly (fractions, the unit table) cost a quarter of judging 1,000
#: specs (benchmarks/run.py). The value depends on the text and the dimension alone; a text
#: that fails is not kept (its error is raised again on every call).
@functools.lru_cache(maxsize=4096)
def _parse_text(text: str, dimension: Dimension) -> float:
    """:func:`parse_quantity` of a text."""
    if len(text) > _MAX_TEXT_LENGTH:
        raise UnitError(f"value is {len(text)} characters long; at most {_MAX_TEXT_LENGTH}")
    if _NOT_FINITE.match(text):
        raise UnitError(f"{text!r} is not a finite number")
    problem = number_problem(text)
    if problem is not None:
        raise UnitError(problem)
    if dimension.name in _TEMPERATURE_UNITS:
        return _temperature(text, dimension)
    number, unit = split_quantity(text, dimension)
    _reject_huge_powers(text, dimension)
    value = _from_common_unit(number, unit, dimension, text)
    return value if value is not None else parse_with_pint(f"{number} {unit}", dimension, text)


def split_quantity(text: str, dimension: Dimension) -> tuple[str, str]:
    """``(number, unit)`` of a value written as one number and one unit expression.

    Anything else is refused with a message that quotes the text: a second number
    (``20 mm 5``, which pint would read as 100 mm), a decimal comma (``1,5 mm``), a unit without
    a number (``mm``). The number may be a fraction of whole numbers (``1/12 turn``); within the
    unit only exponents (``mm^2``) and the 1 of ``1/Pa`` are numbers.

    Parameters
    ----------
    text
        the value as written
    dimension
        Dimension, the quantity's dimension

    Returns
    -------
    number : str
        the number's text
    unit : str
        the unit's text
    """
    example = f"such as '{dimension.example}'"
    if "," in text:
        raise UnitError(f"{text!r}: a comma is not part of a number; write a decimal point "
                        f"and one number with its unit, {example}")
    match = _NUMBER_AND_UNIT.match(text)
    if match is None:
        raise UnitError(f"{text!r} is not a number and a unit; write {dimension.article} {example}")
    unit = match.group("unit")
    if unit is None:
        raise _missing_unit(text, dimension)
    exact_number(match.group("number"), text)
    position, operand, depth = 0, False, 0
    while position < len(unit):
        token = _UNIT_TOKEN.match(unit, position)
        if token is None or token.end() == position:
            break
        kind = token.lastgroup
        if kind == "power" and not operand:
            break
        if kind == "open":
            depth += 1
        elif kind == "close":
            depth -= 1
            if depth < 0 or not operand:
                break
        operand = kind in ("name", "one", "close", "power")
        position = token.end()
    if position < len(unit) or depth != 0 or not operand:
        raise UnitError(f"{text!r} is not one number and one unit; write {dimension.article} {example}")
    return match.group("number"), unit


_PLAIN_NUMBER = re.compile(rf"^\s*[-+]?{DECIMAL}\s*$")


def split_range(text: str) -> tuple[str, str]:
    """The two ends of a range written ``A..B``: ``'10 MPa..21 MPa'``, or with one unit for
    both, ``'10..21 MPa'`` (the unit of the upper end is given to a bare lower end).

    Raises :class:`UnitError` for anything else: no ``..``, three dots, an end missing.

    Parameters
    ----------
    text
        the range as written

    Returns
    -------
    low : str
        the lower end's text, with its unit
    high : str
        the upper end's text, with its unit

    Examples
    --------
    >>> split_range("0.005..0.1 kg*m^2")
    ('0.005 kg*m^2', '0.1 kg*m^2')
    """
    if "..." in text or text.count("..") != 1:
        raise UnitError(f"{text!r} is not a range; write 'A..B' with units, such as '10 MPa..21 MPa' "
                        "or '10..21 MPa'")
    low, high = (part.strip() for part in text.split(".."))
    if not low or not high:
        raise UnitError(f"{text!r}: a range needs both ends, such as '10 MPa..21 MPa'")
    if _PLAIN_NUMBER.match(low) and not _PLAIN_NUMBER.match(high):
        match = _NUMBER_AND_UNIT.match(high)
        if match is not None and match.group("unit"):
            low = f"{low} {match.group('unit')}"
    return low, high


def exact_number(number: str, text: str) -> Fraction:
    """The number of a value (a decimal or a fraction ``1/12``) as an exact fraction; ``text``
    is the value as written, for the message that refuses a zero denominator.

    Parameters
    ----------
    number
        the number's text
    text
        the value as written, for the message

    Returns
    -------
    number : Fraction
        the exact fraction
    """
    try:
        return Fraction(number)
    except ZeroDivisionError:
        raise UnitError(f"{text!r}: a fraction with a zero denominator is not a number") from None


def _temperature(text: str, dimension: Dimension) -> float:
    """A temperature, a temperature difference or a coefficient per kelvin, in SI."""
    units = _TEMPERATURE_UNITS[dimension.name]
    match = _NUMBER_AND_UNIT.match(text)
    unit = match.group("unit") if match is not None else None
    if match is None or unit is None:
        raise _missing_unit(text, dimension) if match is not None else UnitError(
            f"{text!r} is not a number and a unit; write {dimension.article} such as '{dimension.example}'")
    compact = re.sub(r"\s+", "", unit)
    if compact not in units:
        known = ", ".join(dict.fromkeys(units))
        raise UnitError(f"{text!r}: {unit!r} is not a unit of {dimension.article} (one of {known})")
    if _BIG_DECIMAL_EXPONENT.search(text):
        raise UnitError(f"{text!r} is not a finite {dimension.name}")
    scale, offset = units[compact]
    try:
        value = float(exact_number(match.group("number"), text) * scale + offset)
    except OverflowError:
        raise UnitError(f"{text!r} is not a finite {dimension.name}") from None
    if dimension.name == "temperature" and value <= 0.0:
        raise UnitError(f"{text!r} is at or below absolute zero")
    return value


def _from_common_unit(number: str, unit: str, dimension: Dimension, text: str) -> float | None:
    """The value of ``number unit`` for a unit of :data:`COMMON_UNITS`, else None."""
    entry = COMMON_UNITS.get(unit)
    if entry is None or entry[0] != dimension.name:
        return None
    try:
        value = float(exact_number(number, text) * Fraction(entry[1]))
    except OverflowError:
        raise UnitError(f"{text!r} is not a finite {dimension.name}") from None
    if not math.isfinite(value):
        raise UnitError(f"{text!r} is not a finite {dimension.name}")
    return value


def parse_with_pint(text: str, dimension: Dimension, shown: str | None = None) -> float:
    """:func:`parse_quantity` for any unit, through pint (after the same input checks);
    ``shown`` is the text as the user wrote it, for messages.

    Parameters
    ----------
    text
        the value as pint reads it
    dimension
        Dimension, the quantity's dimension
    shown
        the value as the user wrote it; None for ``text``

    Returns
    -------
    value : float
        in the dimension's SI unit
    """
    import pint

    original = text
    text = shown if shown is not None else text

    units = registry()
    try:
        quantity: pint.Quantity[Any] = units.Quantity(original)
    except pint.UndefinedUnitError as error:
        raise UnitError(f"unknown unit {_unknown_unit_name(error)} in {text!r}{_did_you_mean(original, dimension)}"
                        ) from None
    except Exception:  # pint raises many kinds for text it cannot parse
        raise UnitError(
            f"cannot read {text!r} as {dimension.article}; "
            f"expected a number and a unit, such as '{dimension.example}'"
        ) from None
    if not isinstance(quantity, units.Quantity) or not quantity.unit_items():
        raise _missing_unit(text, dimension)
    if not _has_dimension(quantity, dimension):
        # a misspelling pint reads as another unit ('pis': pi, plural) gets its did-you-mean
        meant = _did_you_mean(original, dimension) or f"; expected something like '{dimension.example}'"
        raise UnitError(
            f"{text!r} is not {dimension.article} (its unit {_unit_text(quantity)} is {_dimension_text(quantity)}){meant}"
        )
    _check_dimensionless_units(quantity, dimension, text)
    try:
        value = float(quantity.m_as(dimension.si_unit))
    except (OverflowError, ZeroDivisionError, ValueError, TypeError):
        raise UnitError(f"{text!r} is not a finite {dimension.name}") from None
    if not math.isfinite(value):
        raise UnitError(f"{text!r} is not a finite {dimension.name}")
    return value


def _did_you_mean(text: str, dimension: Dimension) -> str:
    """``"; did you mean '10 MPa'?"`` for a unit that is a known unit of the dimension in
    another case (``Mpa``) or close to one in spelling (``L/mn``, by difflib's ratio of at
    least 0.6, as the spec's keys are matched); empty when none is close."""
    import difflib

    match = _NUMBER_AND_UNIT.match(text)
    unit = match.group("unit") if match is not None else None
    if match is None or unit is None:
        return ""
    known = [name for name, (kind, _) in COMMON_UNITS.items() if kind == dimension.name]
    same_but_case = [name for name in known if name.lower() == unit.lower()]
    hint = same_but_case or difflib.get_close_matches(unit, known, n=1, cutoff=0.6)
    return f"; did you mean '{match.group('number')} {hint[0]}'?" if hint else ""


def _reject_huge_powers(text: str, dimension: Dimension) -> None:
    if _BIG_DECIMAL_EXPONENT.search(text):
        raise UnitError(f"{text!r} is not a finite {dimension.name}")
    huge = UnitError(
        f"{text!r}: a power in a value is limited to one small exponent (at most {_MAX_POWER})"
    )
    if _CHAINED_POWER.search(text):
        raise huge
    for power in _POWER.finditer(text):
        try:
            exponent = abs(float(power.group("exponent")))
        except ValueError:
            raise huge from None
        if exponent > _MAX_POWER:
            raise huge


def _check_dimensionless_units(quantity: pint.Quantity[Any], dimension: Dimension, text: str) -> None:
    """Refuse what pint lets pass because it counts angles and ratios as dimensionless.

    - An angular speed needs an angle over a time (``rpm``, ``rad/s``, ``deg/s``, ``turn/min``):
      a bare 1/time (``1/min``, ``Hz``) may count revolutions (the DIN header ``n [1/min]`` is in
      rpm) or radians (pint's reading, 2 pi times less), so it is refused as ambiguous.
    - Any other quantity holds no angle (``10 MPa*deg`` is not a pressure) and no ratio such as
      ``%`` (``10 MPa*%`` is not 0.1 MPa but a mistake).
    """
    units = registry()
    names = [name for name, _ in quantity.unit_items()]
    angles = [name for name in names if _radian_power(units.Quantity(1, name))]  # deg, turn, rpm, ...
    ratios = [name for name in names if not units.get_dimensionality(name) and name not in angles]
    if ratios:
        raise UnitError(f"{text!r}: {ratios[0]!r} is a ratio, not part of a unit of {dimension.article}; "
                        f"write {dimension.article} such as '{dimension.example}'")
    power = _radian_power(quantity)
    if dimension.name == "angular speed":
        if power == 0:
            raise UnitError(f"{text!r} is ambiguous as an angular speed: a bare 1/time may count revolutions "
                            "(DIN's n [1/min] is in rpm) or radians (2 pi times less); write rpm or rad/s")
        if power != 1:
            raise UnitError(f"{text!r} is not an angular speed (an angle over a time); write rpm or rad/s")
    elif dimension.pint_dimension and angles:
        raise UnitError(f"{text!r} is not {dimension.article}: the angle {angles[0]!r} has no place in its unit; "
                        f"write {dimension.article} such as '{dimension.example}'")


def _radian_power(quantity: pint.Quantity[Any]) -> Fraction:
    """The power of the radian in the quantity's root units (1 for an angle or ``rpm``)."""
    return Fraction(cast(Fraction, dict(quantity.to_root_units().unit_items()).get("radian", 0)))


def _missing_unit(value: Any, dimension: Dimension) -> UnitError:
    return UnitError(
        f"{value!r} has no unit; write {dimension.article} with its unit, "
        f"such as '{dimension.example}'"
    )


def _has_dimension(quantity: pint.Quantity[Any], dimension: Dimension) -> bool:
    if dimension.pint_dimension:
        return bool(quantity.check(dimension.pint_dimension))
    # Angles are dimensionless in pint; accept only units that reduce to the radian,
    # so that a percentage or a ratio is not taken for an angle.
    # (compared as unit items: pint's str() of an exact registry's Fraction exponents fails)
    root = quantity.to_root_units()
    powers = [(name, Fraction(cast(Fraction, power))) for name, power in root.unit_items()]
    return bool(quantity.dimensionless and powers == [("radian", Fraction(1))])


def _format_powers(powers: Any) -> str:
    """``{'kilogram': 1, 'meter': 2}`` as ``kilogram*meter^2`` (pint's own formatter cannot
    print the Fraction exponents of an exact registry)."""
    parts = []
    for name, given in dict(powers).items():
        exponent = Fraction(given)
        power = "" if exponent == 1 else f"^{exponent}" if exponent.denominator == 1 else f"^({exponent})"
        parts.append(f"{name}{power}")
    return "*".join(parts) if parts else "dimensionless"


def _unit_text(quantity: pint.Quantity[Any]) -> str:
    return repr(_format_powers(quantity.unit_items()))


def _dimension_text(quantity: pint.Quantity[Any]) -> str:
    return _format_powers(quantity.dimensionality)


def _unknown_unit_name(error: Exception) -> str:
    names = getattr(error, "unit_names", None)
    if isinstance(names, (list, tuple)) and names:
        return repr(names[0])
    if isinstance(names, str):
        return repr(names)
    return "(unknown)"


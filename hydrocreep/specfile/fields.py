"""Field types of the spec: values with units, parsed to SI floats, and plain numbers.

A dimensional field takes text such as ``"20 mm"`` and stores the SI float (``0.02``); a
number without a unit is refused. A dimensionless field takes a number; YAML 1.2 forms such
as ``2.35e4`` are numbers (see :mod:`hydrocreep.specfile.yaml_source`), and so is the same text
quoted.
"""

from __future__ import annotations

import functools
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import BeforeValidator, GetCoreSchemaHandler, GetJsonSchemaHandler, ValidationError, WithJsonSchema
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import CoreSchema, PydanticCustomError

from hydrocreep.specfile.numbers import DECIMAL, NumberError, number_problem, read_number
from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity

__all__ = ["NUMBER_TEXT_PATTERN", "PERCENT_PATTERN", "QUANTITY_PATTERN", "SpecValue", "fraction", "number", "quantity", "quantity_pattern",
           "quantity_range"]

# What the JSON Schema says a value with a unit looks like: one number, then one unit
# expression (names, * / and parentheses, powers, the 1 of 1/Pa), as
# :func:`hydrocreep.specfile.units.split_quantity` reads it (ECMA-262 regular expressions).
# ASCII digits as [0-9], not \d: Python's re (which jsonschema uses) takes \d for the digits of
# every script. A unit name does not begin with an underscore ('1_5 mm' is not 1 of '_5 mm').
_NUMBER = DECIMAL
_NAME = r"[A-Za-z\u00b5\u00b0\u03a9%][A-Za-z0-9_\u00b5\u00b0\u03a9%]*"
_POWER = r"((\^|\*\*)\s*([-+]?[0-9]+(\.[0-9]+)?|\(\s*[-+]?[0-9]+(\s*/\s*[0-9]+|\.[0-9]+)?\s*\)))"
_FACTOR = rf"\(?\s*{_NAME}\s*{_POWER}?\s*\)?\s*{_POWER}?"
_UNIT = rf"(1\s*/\s*)?{_FACTOR}(\s*[*/\u00b7]?\s*{_FACTOR})*"
_FRACTION = r"[0-9]+/0*[1-9][0-9]*\s"  # no zero denominator


def quantity_pattern(signed: bool, dimension: str | None = None) -> str:
    """The JSON Schema pattern of a value with a unit; ``signed`` allows a leading minus. With
    a ``dimension``, the unit is one of those listed for it
    (:func:`hydrocreep.specfile.unit_patterns.unit_pattern`), not any unit expression.

    Parameters
    ----------
    signed
        whether a leading minus is allowed
    dimension
        a name of :data:`~hydrocreep.specfile.units.DIMENSIONS`; None for any unit expression

    Returns
    -------
    pattern : str
        the regular expression (ECMA-262)
    """
    from hydrocreep.specfile.unit_patterns import unit_pattern

    sign = "[-+]?" if signed else "[+]?"
    unit = _UNIT if dimension is None else unit_pattern(dimension)
    return rf"^\s*{sign}({_FRACTION}|{_NUMBER})\s*{unit}\s*$"


#: The pattern of a value with a unit that may be negative.
QUANTITY_PATTERN = quantity_pattern(True)
#: The pattern of a plain number written as text (the tool reads ``"2.35e4"`` as 2.35e4).
NUMBER_TEXT_PATTERN = rf"^\s*[-+]?{_NUMBER}\s*$"


def _bounds_text(
    minimum: float | None, maximum: float | None, exclusive_minimum: bool, exclusive_maximum: bool,
    shown: Callable[[float], str],
) -> str:
    parts = []
    if minimum is not None:
        parts.append(f"{'>' if exclusive_minimum else '>='} {shown(minimum)}")
    if maximum is not None:
        parts.append(f"{'<' if exclusive_maximum else '<='} {shown(maximum)}")
    return " and ".join(parts)


def _check_bounds(
    value: float, raw: Any, minimum: float | None, maximum: float | None,
    exclusive_minimum: bool, exclusive_maximum: bool, shown: Callable[[float], str],
) -> None:
    too_low = minimum is not None and (value <= minimum if exclusive_minimum else value < minimum)
    too_high = maximum is not None and (value >= maximum if exclusive_maximum else value > maximum)
    if too_low or too_high:
        bounds = _bounds_text(minimum, maximum, exclusive_minimum, exclusive_maximum, shown)
        raise PydanticCustomError("out_of_range", "must be {bounds}, got {value}",
                                  {"bounds": bounds, "value": _short(raw)})


def _short(raw: Any) -> str:
    """A value as a message quotes it: its repr, cut to 40 characters."""
    text = repr(raw)
    return text if len(text) <= 40 else text[:39] + "…"


def _degrees(radians: float) -> str:
    return f"{math.degrees(radians):g} deg"


@dataclass(frozen=True, eq=False)   # hashed by identity: pydantic hashes its metadata, and a dict is not hashable
class SpecValue:
    """How pydantic reads and documents one spec field, written as ``Annotated[float,
    quantity(...)]``: ``validate`` runs before pydantic's own check of the type (a
    ``BeforeValidator``) and ``json_schema`` stands for the field in the spec's JSON Schema (a
    ``WithJsonSchema``). A marker, not a ready ``Annotated`` type, so that the field's type (a
    float, or an SI ``(min, max)`` pair) is written where the field is declared, and checked."""

    validate: Callable[[Any], Any]
    json_schema: dict[str, Any]

    def __get_pydantic_core_schema__(self, source: Any, handler: GetCoreSchemaHandler) -> CoreSchema:
        return BeforeValidator(self.validate).__get_pydantic_core_schema__(source, handler)

    def __get_pydantic_json_schema__(self, schema: CoreSchema, handler: GetJsonSchemaHandler) -> JsonSchemaValue:
        return WithJsonSchema(self.json_schema).__get_pydantic_json_schema__(schema, handler)


def quantity(
    dimension: str,
    description: str,
    *,
    minimum: float | None = 0.0,
    maximum: float | None = None,
    exclusive_minimum: bool = True,
    exclusive_maximum: bool = True,
) -> SpecValue:
    """A field holding a value with a unit of ``dimension``, stored as an SI float.

    Bounds are in SI; by default the value must be strictly positive.

    Parameters
    ----------
    dimension
        a name of :data:`~hydrocreep.specfile.units.DIMENSIONS`
    description
        the field's description, for the schema and the docs
    minimum, maximum
        the bounds, in the dimension's SI unit; None for no bound
    exclusive_minimum, exclusive_maximum
        whether each bound itself is refused

    Returns
    -------
    field : SpecValue
        the field's annotated type
    """
    kind = DIMENSIONS[dimension]
    shown = _degrees if dimension == "angle" else (lambda v: f"{v:g} {kind.si_unit}")

    def validate(raw: Any) -> float:
        try:
            value = parse_quantity(raw, kind)
        except UnitError as error:
            raise PydanticCustomError("quantity", "{message}", {"message": str(error)}) from None
        _check_bounds(value, raw, minimum, maximum, exclusive_minimum, exclusive_maximum, shown)
        return value

    schema: dict[str, Any] = {
        "type": "string",
        "pattern": quantity_pattern(minimum is None or minimum < 0, dimension),
        "description": f"{description} ({kind.name}, with a unit)",
        "examples": [kind.example],
    }
    return SpecValue(validate, schema)


def number(
    description: str,
    *,
    minimum: float | None = 0.0,
    maximum: float | None = None,
    exclusive_minimum: bool = False,
    exclusive_maximum: bool = False,
) -> SpecValue:
    """A dimensionless field: a finite number (by default >= 0).

    Parameters
    ----------
    description
        the field's description, for the schema and the docs
    minimum, maximum
        the bounds, [-]; None for no bound
    exclusive_minimum, exclusive_maximum
        whether each bound itself is refused

    Returns
    -------
    field : SpecValue
        the field's annotated type
    """

    def validate(raw: Any) -> float:
        if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
            raise PydanticCustomError("number", "expected a number, got {value}", {"value": repr(raw)})
        try:
            value = read_number(raw) if isinstance(raw, str) else float(raw)
        except OverflowError:  # an integer of hundreds of digits
            raise PydanticCustomError("number", "must be a finite number, got {value}",
                                      {"value": _short(raw)}) from None
        except NumberError as error:
            problem = number_problem(raw) if isinstance(raw, str) else None
            raise PydanticCustomError(
                "number", "{message}",
                {"message": problem or f"expected a plain number (this field has no unit), got {_short(raw)}"},
            ) from error
        if not math.isfinite(value):
            raise PydanticCustomError("number", "must be a finite number, got {value}", {"value": repr(raw)})
        _check_bounds(value, raw, minimum, maximum, exclusive_minimum, exclusive_maximum, lambda v: f"{v:g}")
        return value

    numeric: dict[str, Any] = {"type": "number"}
    if minimum is not None:
        numeric["exclusiveMinimum" if exclusive_minimum else "minimum"] = minimum
    # a finite number: YAML's .inf is above the largest double
    numeric["exclusiveMaximum" if exclusive_maximum and maximum is not None else "maximum"] = (
        maximum if maximum is not None else sys.float_info.max)
    schema: dict[str, Any] = {
        "description": description,
        "anyOf": [numeric, {"type": "string", "pattern": NUMBER_TEXT_PATTERN}],
    }
    return SpecValue(validate, schema)


#: A percentage as written: ``10 %``.
PERCENT_PATTERN = rf"^\s*[-+]?{_NUMBER}\s*%\s*$"


def fraction(description: str) -> SpecValue:
    """A positive share: a plain number (0.1) or a percentage ("10 %"), stored as the fraction.
    A number without ``%`` is the fraction itself, never a percentage (a bare 10 is 1000 %).

    Parameters
    ----------
    description
        the field's description, for the schema and the docs

    Returns
    -------
    field : SpecValue
        the field's annotated type, stored as the fraction [-]
    """
    plain = number(description, exclusive_minimum=True)

    @functools.cache
    def adapter() -> Any:  # built on first use: a TypeAdapter costs milliseconds at import
        from pydantic import TypeAdapter

        return TypeAdapter(Annotated[float, plain])

    def validate(raw: Any) -> float:
        if isinstance(raw, str) and raw.strip().endswith("%"):
            text = raw.strip()[:-1].strip()
            try:
                value = read_number(text) / 100.0
            except NumberError:
                raise PydanticCustomError("fraction", "expected a percentage such as '10 %', got {value}",
                                          {"value": _short(raw)}) from None
            if not (math.isfinite(value) and value > 0.0):
                raise PydanticCustomError("fraction", "must be a finite percentage above 0 %, got {value}", {"value": _short(raw)})
            return value
        try:
            return float(adapter().validate_python(raw))
        except ValidationError as error:
            detail = error.errors()[0]
            raise PydanticCustomError("fraction", "{message} (or a percentage such as '10 %')",
                                      {"message": detail["msg"]}) from None

    schema: dict[str, Any] = {
        "description": f"{description} (a fraction such as 0.1, or a percentage such as '10 %')",
        "anyOf": [{"type": "number", "exclusiveMinimum": 0, "maximum": sys.float_info.max},
                  {"type": "string", "pattern": NUMBER_TEXT_PATTERN}, {"type": "string", "pattern": PERCENT_PATTERN}],
    }
    return SpecValue(validate, schema)


def declared_bounds(path: str) -> dict[str, Any]:
    """The bounds of the quantity declared at ``path`` (:mod:`hydrocreep.model.parameters`), as
    :func:`quantity` and :func:`number` take them.

    Parameters
    ----------
    path
        the quantity's dotted path (``transformer.loss_coefficients.mechanical``)

    Returns
    -------
    bounds : dict[str, Any]
        ``minimum``, ``maximum``, ``exclusive_minimum``, ``exclusive_maximum``, SI
    """
    from hydrocreep.model.parameters import BY_PATH

    q = BY_PATH[path]
    return {"minimum": q.low if math.isfinite(q.low) else None,
            "maximum": q.high if math.isfinite(q.high) else None,
            "exclusive_minimum": not q.low_included, "exclusive_maximum": not q.high_included}


def declared(path: str, note: str = "") -> SpecValue:
    """The spec field of the quantity declared at ``path``: its dimension, description and valid
    interval from :mod:`hydrocreep.model.parameters` (``note`` is added to the description).

    Parameters
    ----------
    path
        the quantity's dotted path (``transformer.loss_coefficients.mechanical``)
    note
        text added to the description

    Returns
    -------
    field : SpecValue
        the field's annotated type
    """
    from hydrocreep.model.parameters import BY_PATH

    q = BY_PATH[path]
    text = f"{q.description}{'; ' + note if note else ''}"
    if q.dimension is None:
        return number(text, **declared_bounds(path))
    return quantity(q.dimension, text, **declared_bounds(path))


def quantity_range(dimension: str, description: str, **bounds: Any) -> SpecValue:
    """A field holding one value with a unit or a ``[min, max]`` pair, stored as an SI
    ``(min, max)`` tuple (a single value gives ``min == max``). Bounds as for :func:`quantity`.

    Parameters
    ----------
    dimension
        a name of :data:`~hydrocreep.specfile.units.DIMENSIONS`
    description
        the field's description, for the schema and the docs
    **bounds
        the bounds, as :func:`quantity` takes them, in the dimension's SI unit

    Returns
    -------
    field : SpecValue
        the field's annotated type, stored as ``(min, max)`` in SI
    """
    kind = DIMENSIONS[dimension]
    single = quantity(dimension, description, **bounds)

    @functools.cache
    def adapter() -> Any:  # built on first use: a TypeAdapter costs milliseconds at import
        from pydantic import TypeAdapter

        return TypeAdapter(Annotated[float, single])

    def validate(raw: Any) -> tuple[float, float]:
        items = raw if isinstance(raw, list) else [raw]
        if not 1 <= len(items) <= 2:
            raise PydanticCustomError(
                "range", "expected a value or a [min, max] pair, got {count} values", {"count": len(items)}
            )
        values = []
        for item in items:
            try:
                values.append(adapter().validate_python(item))
            except ValidationError as error:  # keep the single value's own message
                raise PydanticCustomError("range", "{message}", {"message": error.errors()[0]["msg"]}) from None
        low, high = values[0], values[-1]
        if low > high:
            raise PydanticCustomError(
                "range", "the range [{low}, {high}] runs backwards; give [min, max]",
                {"low": repr(items[0]), "high": repr(items[-1])},
            )
        return (low, high)

    signed = bounds.get("minimum", 0.0) is None or bounds.get("minimum", 0.0) < 0
    item_schema = {"type": "string", "pattern": quantity_pattern(signed, dimension), "examples": [kind.example]}
    schema: dict[str, Any] = {
        "description": f"{description} ({kind.name}: a value with a unit, or [min, max])",
        "anyOf": [item_schema, {"type": "array", "items": item_schema, "minItems": 1, "maxItems": 2}],
    }
    return SpecValue(validate, schema)

"""The JSON Schema of the spec format, for editors and validators (``hydrocreep schema``).

pydantic writes the schema of each model; this module adds what it cannot know:

- ``extends``: a spec that names a base holds only what it changes (and a base marked
  ``partial: true`` only what its children share), so it is checked against a *partial* schema (``if extends then ... else ...``): no key of a mapping is required, since
  the base may give it, while an operating point is still complete (a child's list replaces
  the base's, it is not merged);
- the rules that relate fields: exactly one of ``bulk_modulus`` and ``compressibility`` (in a
  child: not both); a Stribeck friction needs its speed; a throttle load its coefficient or its
  rated pair, not both; a declared throttle load leaves no ``simulation.load``.

What JSON Schema cannot say is left to the tool: that ``9.0`` is not a whole number (JSON
Schema calls it an integer), that ``.nan`` is not a number, a unit other than the ones listed
for its dimension (:mod:`hydrocreep.specfile.unit_patterns`: the schema flags what the tool
reads through pint alone), the wrap angles against the circle, and the swash angle against
port T.
"""

from __future__ import annotations

import copy
from typing import Any

__all__ = ["spec_json_schema"]

_PARTIAL = "Partial"


def spec_json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a spec file, full and partial (with ``extends``).

    Returns
    -------
    schema : dict[str, Any]
        the JSON Schema, as JSON data
    """
    from hydrocreep.specfile.models import DesignSpec

    document = DesignSpec.model_json_schema()
    definitions: dict[str, Any] = document.pop("$defs")
    top = dict(document.items())
    top["properties"] = {
        "extends": {"type": "string", "minLength": 1,
                    "description": "base spec to deep-merge this file over (a .yaml/.yml path relative to this file)"},
        **top["properties"],
    }
    definitions["DesignSpec"] = top
    _add_cross_field_rules(definitions)
    full = copy.deepcopy(definitions)
    partial = {name + _PARTIAL: _partial(schema) for name, schema in definitions.items()}
    schema: dict[str, Any] = _strip_markers({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "hydrocreep design spec (format v1)",
        "description": top.get("description", ""),
        "type": "object",
        # a child (extends) or a base meant only to be extended (partial: true) holds part of a spec
        "if": {"anyOf": [{"required": ["extends"]},
                         {"required": ["partial"], "properties": {"partial": {"const": True}}}]},
        "then": {"$ref": f"#/$defs/DesignSpec{_PARTIAL}"},
        "else": {"$ref": "#/$defs/DesignSpec"},
        "$defs": {**full, **partial},
    })
    return schema


def _given(*keys: str) -> dict[str, Any]:
    """The keys are present and not null (a child writes ``viscosity: null`` to drop its base's)."""
    return {"required": list(keys), "properties": {key: {"not": {"type": "null"}} for key in keys}}


def _add_cross_field_rules(definitions: dict[str, Any]) -> None:
    from hydrocreep.specfile.fields import quantity_pattern
    from hydrocreep.specfile.tolerances import TOLERABLE

    fluid = definitions["FluidSpec"]
    ways = ("viscosity", "kinematic_viscosity", "iso_vg")
    fluid["allOf"] = [
        {"not": {"required": ["bulk_modulus", "compressibility"]}},
        {"anyOf": [{"required": ["bulk_modulus"]}, {"required": ["compressibility"]}], "x-full-only": True},
        # the viscosity one way: one value, two datasheet points, or a grade with its index
        *({"not": _given(a, b)} for k, a in enumerate(ways) for b in ways[k + 1:]),
        {"anyOf": [_given(way) for way in ways], "x-full-only": True},
        {"if": _given("iso_vg"), "then": _given("viscosity_index"), "x-full-only": True},
    ]
    points = fluid["properties"]["kinematic_viscosity"]["anyOf"][0]
    points.update(minProperties=2, maxProperties=2, propertyNames={"pattern": quantity_pattern(True, "temperature")},
                  additionalProperties={"type": "string", "pattern": quantity_pattern(False, "kinematic viscosity")})
    tolerances = definitions["DesignSpec"]["properties"]["tolerances"]
    tolerances["propertyNames"] = {"enum": list(TOLERABLE)}
    definitions["ToleranceSpec"]["allOf"] = [
        {"if": {"properties": {"distribution": {"const": kind}}}, "then": {"required": [width]}}
        for kind, width in (("normal", "sigma"), ("uniform", "half_width"), ("lognormal", "factor"))]
    definitions["FrictionSpec"]["allOf"] = [{
        "if": {"required": ["model"], "properties": {"model": {"const": "stribeck"}}},
        "then": {"required": ["stribeck_speed"]}, "x-full-only": True,
    }]
    definitions["LoadSpec"]["allOf"] = _throttle_rules("model")
    # one load: a declared throttle is what simulate uses too, so simulation.load would be a second
    definitions["DesignSpec"]["allOf"] = [{
        "if": {"required": ["load"], "properties": {"load": {"required": ["type"], "properties": {
            "type": {"const": "throttle"}}}}},
        "then": {"properties": {"simulation": {"not": {"required": ["load"]}}}},
    }]
    definitions["DeclaredLoadSpec"]["allOf"] = [
        *_throttle_rules("type"),
        {"if": {"not": {"required": ["type"], "properties": {"type": {"const": "throttle"}}}},
         "then": {"not": {"anyOf": [{"required": [key]} for key in ("coefficient", "rated_flow", "rated_pressure")]}},
         "x-full-only": True},  # a child may size the throttle its base declares
        {"if": {"required": ["type"], "properties": {"type": {"const": "throttle"}}},
         "then": {"not": {"required": ["cavitation"]}}},  # an orifice passes no flow at P_B = 0
    ]


def _throttle_rules(kind: str) -> list[dict[str, Any]]:
    """A throttle (``kind: throttle``) is sized by its coefficient or by one rated pair, not both."""
    return [
        {"not": {"required": ["coefficient", "rated_flow"]}},
        {"not": {"required": ["coefficient", "rated_pressure"]}},
        {"if": {"required": [kind], "properties": {kind: {"const": "throttle"}}},
         "then": {"anyOf": [{"required": ["coefficient"]}, {"required": ["rated_flow", "rated_pressure"]}]},
         "x-full-only": True},
    ]


def _partial(schema: Any, inside_array: bool = False) -> Any:
    """The schema with no required keys on the merge path: mappings merge key by key, so a
    child may leave out anything its base gives; items of a list stay complete."""
    if isinstance(schema, list):
        return [_partial(item, inside_array) for item in schema]
    if not isinstance(schema, dict):
        return schema
    result: dict[str, Any] = {}
    for key, value in schema.items():
        if key == "$ref" and not inside_array:
            result[key] = value + _PARTIAL
        elif key == "required" and not inside_array:
            continue
        elif key == "allOf" and not inside_array:
            kept = [_partial(rule) for rule in value if not (isinstance(rule, dict) and rule.get("x-full-only"))]
            if kept:
                result[key] = kept
        elif key == "items":
            result[key] = value  # the full item schema: a list is replaced whole
        elif key in ("not", "if"):
            result[key] = value  # a condition tested, not a demand: relaxing its `required` would invert it
        else:
            result[key] = _partial(value, inside_array)
    return result


def _strip_markers(schema: Any) -> Any:
    if isinstance(schema, list):
        return [_strip_markers(item) for item in schema]
    if isinstance(schema, dict):
        return {key: _strip_markers(value) for key, value in schema.items() if key != "x-full-only"}
    return schema

"""Load a spec file: read it safely, validate it, and say exactly where it is wrong.

:func:`load_spec` returns a :class:`LoadedSpec` or raises :class:`SpecError` whose
``problems`` name the file, the line of the offending key, the field and what was expected.
"""

from __future__ import annotations

import difflib
import math
import os
from dataclasses import dataclass
from typing import Any

from pydantic import ValidationError

from hydrocreep import geometry
from hydrocreep.spec.models import DesignSpec, nested_model
from hydrocreep.spec.problems import SpecError, SpecProblem, describe_value, format_field
from hydrocreep.spec.yaml_source import SourceMap, parse_yaml, read_text

__all__ = ["LoadedSpec", "load_spec", "parse_spec", "cross_check"]

# A design repository's specs share a few base files; a longer chain is a mistake.
_MAX_EXTENDS_DEPTH = 16

# Wrap angles are converted from text with one rounding each; their sum may exceed 2 pi by a
# few ulps when they fill the circle exactly.
_CIRCLE_TOLERANCE = 1e-12


@dataclass(frozen=True)
class LoadedSpec:
    """A validated spec and where it came from."""

    path: str
    spec: DesignSpec
    source: SourceMap

    def point_location(self, index: int) -> tuple[str, int | None]:
        """File and line of the ``index``-th operating point (a base file's, if inherited)."""
        location = self.source.location_of(("operating_points", index))
        return location if location is not None else (self.path, None)

    def point_line(self, index: int) -> int | None:
        """Line of the ``index``-th operating point in its file."""
        return self.point_location(index)[1]


def load_spec(path: str | os.PathLike[str]) -> LoadedSpec:
    """Read, parse and validate the spec file at ``path`` (following ``extends``)."""
    name = os.fspath(path)
    return parse_spec(read_text(name), name)


def parse_spec(text: str, file: str = "<spec>") -> LoadedSpec:
    """Parse and validate spec text; ``file`` names it in messages and anchors ``extends``."""
    data, source = _document(text, file, ((os.path.realpath(file), file),))
    try:
        spec = DesignSpec.model_validate(data)
    except ValidationError as error:
        raise SpecError(_problems_from_validation(error, file, source)) from None
    problems = [_problem(file, source, path, message) for path, message in cross_check(spec)]
    if problems:
        raise SpecError(problems)
    return LoadedSpec(file, spec, source)


def _problem(file: str, source: SourceMap, path: tuple[str | int, ...], message: str) -> SpecProblem:
    where, line = source.location_of(path) or (file, None)
    return SpecProblem(where, line, format_field(path), message)


def _document(
    text: str, file: str, chain: tuple[tuple[str, str], ...]
) -> tuple[dict[str, Any], SourceMap]:
    """The parsed mapping of ``file``, deep-merged over the file it ``extends``, if any.

    ``chain`` holds ``(real path, path as named)`` of the files that led here.
    """
    data, source = parse_yaml(text, file)
    if not isinstance(data, dict):
        kind = "a list" if isinstance(data, list) else f"the single value {data!r}"
        raise SpecError([SpecProblem(file, 1, "", f"a spec is a YAML mapping of keys, but the file holds {kind}")])
    if "extends" not in data:
        return data, source
    base = data.pop("extends")
    line = source.line_of(("extends",))

    def problem(message: str) -> SpecError:
        return SpecError([SpecProblem(file, line, "extends", message)])

    if not isinstance(base, str) or not base.strip():
        raise problem(f"expected the path of a base spec, relative to this file; got {describe_value(base)}")
    base_file = os.path.normpath(os.path.join(os.path.dirname(file), base))
    key = os.path.realpath(base_file)
    if key in (real for real, _ in chain):
        cycle = " -> ".join([*(named for _, named in chain), base_file])
        raise problem(f"extends cycle: {cycle}")
    if len(chain) > _MAX_EXTENDS_DEPTH:
        raise problem(f"extends chains deeper than {_MAX_EXTENDS_DEPTH} files")
    try:
        base_text = read_text(base_file)
    except SpecError as error:
        raise problem(f"cannot use base spec {base!r}: {error.problems[0].message}") from None
    base_data, base_source = _document(base_text, base_file, (*chain, (key, base_file)))
    return _deep_merge(base_data, data), base_source.overlaid_by(source)


def _deep_merge(base: dict[str, Any], child: dict[str, Any]) -> dict[str, Any]:
    """Mappings merge key by key, recursively; anything else in the child replaces the base."""
    merged = dict(base)
    for key, value in child.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = _deep_merge(merged[key], value)
        else:
            merged[key] = value
    return merged


def cross_check(spec: DesignSpec) -> list[tuple[tuple[str | int, ...], str]]:
    """Checks that relate several fields; returns ``(path, message)`` pairs."""
    found: list[tuple[tuple[str | int, ...], str]] = []
    wraps = spec.transformer.port_wrap_angles
    total = wraps.A + wraps.B + wraps.T
    if total > 2.0 * math.pi * (1.0 + _CIRCLE_TOLERANCE):
        found.append((
            ("transformer", "port_wrap_angles"),
            f"the wrap angles add up to {math.degrees(total):.6g} deg, more than the full circle (360 deg)",
        ))
    limit = float(geometry.max_swash_angle(wraps.T))
    seen: dict[str, int] = {}
    for index, point in enumerate(spec.operating_points):
        if point.name in seen:
            found.append((
                ("operating_points", index, "name"),
                f"duplicate operating point name {point.name!r} (also point {seen[point.name] + 1})",
            ))
        seen.setdefault(point.name, index)
        if point.swash_angle >= limit:
            found.append((
                ("operating_points", index, "swash_angle"),
                f"{math.degrees(point.swash_angle):.6g} deg is beyond {math.degrees(limit):.6g} deg "
                "(180 deg - alpha_T/2), where port B's displacement reaches zero and the load "
                "would drive the rotor; the model needs 0 < swash_angle < "
                f"{math.degrees(limit):.6g} deg",
            ))
    if spec.rating is not None and spec.rating.swash_angle[1] >= limit:
        found.append((
            ("rating", "swash_angle"),
            f"the rating reaches {math.degrees(spec.rating.swash_angle[1]):.6g} deg, beyond "
            f"{math.degrees(limit):.6g} deg (180 deg - alpha_T/2), where port B stops pumping",
        ))
    return found


def _problems_from_validation(error: ValidationError, file: str, source: SourceMap) -> list[SpecProblem]:
    items = [(tuple(item["loc"]), item) for item in error.errors(include_url=False)]
    # A misspelt key shows up twice: as unknown, and its right spelling as missing. Say it once.
    suggested = {
        path[:-1] + (hint,)
        for path, item in items
        if item["type"] == "extra_forbidden"
        for hint in difflib.get_close_matches(str(path[-1]), _known_keys(path[:-1]), n=1, cutoff=0.6)
    }
    return [
        _problem(file, source, path, _message(item, path))
        for path, item in items
        if not (item["type"] == "missing" and path in suggested)
    ]


def _message(item: Any, path: tuple[str | int, ...]) -> str:
    kind = item["type"]
    if kind == "extra_forbidden":
        key = path[-1]
        known = _known_keys(path[:-1])
        hint = difflib.get_close_matches(str(key), known, n=1, cutoff=0.6)
        suggestion = f"; did you mean {hint[0]!r}?" if hint else ""
        listing = f" (known keys: {', '.join(known)})" if known and not hint else ""
        return f"unknown key {key!r}{suggestion}{listing}"
    if kind == "missing":
        return f"missing required key {path[-1]!r}"
    if kind == "model_type":
        return f"expected a mapping of keys, got {describe_value(item.get('input'))}"
    if kind == "list_type":
        return f"expected a list, got {describe_value(item.get('input'))}"
    if kind in ("int_type", "int_from_float", "int_parsing"):
        return f"expected a whole number, got {describe_value(item.get('input'))}"
    if kind == "string_type":
        return f"expected text, got {describe_value(item.get('input'))}; quote it if it is meant as text"
    if kind in ("greater_than_equal", "greater_than"):
        bound = str(item["msg"]).removeprefix("Input should be ")
        return f"must be {bound}, got {describe_value(item.get('input'))}"
    if kind == "string_too_short":
        return "must not be empty"
    if kind == "too_short" and path and path[-1] == "operating_points":
        return "at least one operating point is needed"
    message = str(item["msg"])
    return message.removeprefix("Value error, ")


def _known_keys(parent: tuple[str | int, ...]) -> list[str]:
    """Field names of the model at ``parent`` in the spec."""
    model: Any = DesignSpec
    for part in parent:
        if isinstance(part, int):
            continue
        field = model.model_fields.get(part)
        if field is None:
            return []
        model = nested_model(field.annotation)
        if model is None:
            return []
    return list(model.model_fields)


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

import numpy as np
from pydantic import ValidationError

from hydrocreep.model import geometry
from hydrocreep.specfile.models import DesignSpec, nested_model
from hydrocreep.specfile.problems import FieldValueError, SpecError, SpecProblem, describe_value, format_field
from hydrocreep.specfile.safe_text import excerpt
from hydrocreep.specfile.yaml_source import SourceMap, is_spec_name, parse_yaml, read_stdin, read_text

__all__ = ["STDIN", "LoadedSpec", "PartialSpec", "cross_check", "load_spec", "parse_spec"]

# A design repository's specs share a few base files; a longer chain is a mistake.
_MAX_EXTENDS_DEPTH = 16



@dataclass(frozen=True)
class LoadedSpec:
    """A validated spec and where it came from."""

    path: str
    spec: DesignSpec
    source: SourceMap

    def point_location(self, index: int) -> tuple[str, int | None]:
        """File and line of the ``index``-th operating point (a base file's, if inherited).

        Parameters
        ----------
        index
            the operating point, numbered from 0

        Returns
        -------
        file : str
            the file that gives it
        line : int | None
            its line there, from 1; None where not known
        """
        location = self.source.location_of(("operating_points", index))
        return location if location is not None else (self.path, None)

    @property
    def files(self) -> set[str]:
        """Every file this spec was read from: itself and the bases it extends."""
        return {self.path, *(file for file, _ in self.source.locations.values())}

    def point_line(self, index: int) -> int | None:
        """Line of the ``index``-th operating point in its file.

        Parameters
        ----------
        index
            the operating point, numbered from 0

        Returns
        -------
        line : int | None
            its line, from 1; None where not known
        """
        return self.point_location(index)[1]

    def problem_at(self, path: tuple[str | int, ...], message: str) -> SpecProblem:
        """A problem with the field at ``path``, located in the file that gives it.

        Parameters
        ----------
        path
            the field's keys and indices from the spec's root
        message
            what is wrong

        Returns
        -------
        problem : SpecProblem
            the message located at the field
        """
        return _problem(self.path, self.source, path, message)


#: The path that means standard input.
STDIN = "-"
#: How a spec read from standard input is named in messages.
STDIN_NAME = "<stdin>"


class PartialSpec(SpecError):
    """Raised for a spec that says ``partial: true``: a base meant only to be extended, which
    has no design of its own. ``judge`` skips it (a folder of designs holds its bases); to any
    other command, which was named this one spec to work on, it is a located error."""

    def __init__(self, file: str, line: int | None) -> None:
        super().__init__([SpecProblem(file, line, "partial", (
            "this spec is a base meant only to be extended (partial: true) and has no design of its own; "
            "name a spec that extends it"))])


def load_spec(path: str | os.PathLike[str], extends_root: str | os.PathLike[str] | None = None) -> LoadedSpec:
    """Read, parse and validate the spec file at ``path`` (following ``extends``); ``-`` reads
    standard input (its ``extends`` resolve from the working folder).

    ``extends`` may name only files inside ``extends_root`` (default: the spec's own folder,
    and the folders below it). Raises :class:`PartialSpec` for a spec marked ``partial: true``.

    Parameters
    ----------
    path
        the spec file, or ``-`` for standard input
    extends_root
        the folder ``extends`` may name files inside; None for the spec's own

    Returns
    -------
    loaded : LoadedSpec
        the validated spec with where each of its fields was written
    """
    from hydrocreep.model.arguments import path as checked_path

    name = os.fspath(checked_path("path", path))
    checked_path("extends_root", extends_root, none=True)
    if name == STDIN:
        return parse_spec(read_stdin(STDIN_NAME), STDIN_NAME, extends_root if extends_root is not None else os.curdir)
    return parse_spec(read_text(name), name, extends_root)


def parse_spec(text: str, file: str = "<spec>", extends_root: str | os.PathLike[str] | None = None) -> LoadedSpec:
    """Parse and validate spec text; ``file`` names it in messages and anchors ``extends``,
    which stays inside ``extends_root`` (default: the folder of ``file``).

    Parameters
    ----------
    text
        the spec's YAML
    file
        its name, for messages and as the anchor of ``extends``
    extends_root
        the folder ``extends`` may name files inside; None for the folder of ``file``

    Returns
    -------
    loaded : LoadedSpec
        the validated spec with where each of its fields was written
    """
    root = os.fspath(extends_root) if extends_root is not None else os.path.dirname(file) or "."
    data, source = _document(text, file, None, root)
    marker = data.pop("partial", False)
    if marker is True:
        raise PartialSpec(*(source.location_of(("partial",)) or (file, None)))
    if marker is not False:
        raise SpecError([_problem(file, source, ("partial",), "expected true or false")])
    try:
        spec = DesignSpec.model_validate(data)
    except ValidationError as error:
        raise SpecError(_capped(validation_problems(error, file, source))) from None
    problems = [_problem(file, source, path, message) for path, message in cross_check(spec)]
    if problems:
        raise SpecError(problems)
    return LoadedSpec(file, spec, source)


#: Most problems listed for one file: a file that is not a spec at all (one named by mistake)
#: would otherwise be reproduced line by line in the messages.
MAX_PROBLEMS_PER_FILE = 20


def _capped(problems: list[SpecProblem]) -> list[SpecProblem]:
    if len(problems) <= MAX_PROBLEMS_PER_FILE:
        return problems
    shown = problems[:MAX_PROBLEMS_PER_FILE]
    rest = len(problems) - len(shown)
    return [*shown, SpecProblem(shown[-1].file, None, "", f"... and {rest} more problem(s); is this file a spec?",
                                omitted=rest)]


def _problem(file: str, source: SourceMap, path: tuple[str | int, ...], message: str) -> SpecProblem:
    where, line = source.location_of(path) or (file, None)
    return SpecProblem(where, line, format_field(path), message)


def _document(
    text: str, file: str, chain: tuple[tuple[str, str], ...] | None, root: str
) -> tuple[dict[str, Any], SourceMap]:
    """The parsed mapping of ``file``, deep-merged over the file it ``extends``, if any.

    ``chain`` holds ``(real path, path as named)`` of the files that led here (None: ``file`` is
    the spec named); ``root`` is the folder that ``extends`` may not leave (its real path below
    the spec named). Real paths are resolved only where a spec extends another: resolving two a
    file cost 4 % of judging 1,000 specs.
    """
    data, source = _spec_yaml(text, file)
    if "extends" not in data:
        return data, source
    if chain is None:
        chain, root = ((os.path.realpath(file), file),), os.path.realpath(root)
    base = data.pop("extends")
    line = source.line_of(("extends",))

    def problem(message: str) -> SpecError:
        return SpecError([SpecProblem(file, line, "extends", message)])

    if not isinstance(base, str) or not base.strip():
        raise problem(f"expected the path of a base spec, relative to this file; got {describe_value(base)}")
    if "\0" in base or any(ord(c) < 0x20 for c in base):
        raise problem(f"the path {excerpt(repr(base))} holds a control character")
    if os.path.isabs(base) or base.startswith("~"):
        raise problem(f"the base spec {excerpt(repr(base))} must be a path relative to this file, inside "
                      f"{_shown_root(root)}")
    base_file = os.path.normpath(os.path.join(os.path.dirname(file), base))
    key = os.path.realpath(base_file)
    if os.path.commonpath([root, key]) != root:
        raise problem(f"the base spec {excerpt(repr(base))} lies outside {_shown_root(root)}; extends reads only "
                      "files in the spec's own folder tree (hydrocreep judge --extends-root names another)")
    if not is_spec_name(base_file):
        raise problem(f"the base spec {excerpt(repr(base))} must be a .yaml or .yml file")
    if key in (real for real, _ in chain):
        cycle = " -> ".join([*(named for _, named in chain), base_file])
        raise problem(f"extends cycle: {cycle}")
    if len(chain) > _MAX_EXTENDS_DEPTH:
        raise problem(f"extends chains deeper than {_MAX_EXTENDS_DEPTH} files")
    try:
        base_text = read_text(base_file)
    except SpecError as error:
        raise problem(f"cannot use base spec {base!r}: {error.problems[0].message}") from None
    base_data, base_source = _document(base_text, base_file, (*chain, (key, base_file)), root)
    base_data.pop("partial", None)  # a base's own marker: the child is a whole spec
    replaced: list[tuple[str | int, ...]] = []
    merged = _deep_merge(base_data, data, (), replaced)
    return merged, base_source.without(replaced).overlaid_by(source)


#: What a spec is, for the message that says a file is not one.
_WHAT_A_SPEC_IS = "a spec is a YAML mapping with the keys name, transformer, fluid and operating_points"


def _spec_yaml(text: str, file: str) -> tuple[dict[str, Any], SourceMap]:
    """The YAML mapping of a spec file, or a :class:`SpecError` that says "not a spec" for a
    file that is not one: a file named otherwise than ``.yaml``/``.yml`` that is not YAML
    (``judge README.md``), a document that is not a mapping, or a mapping without any of a
    spec's top-level keys (another tool's YAML file)."""
    suffix = os.path.splitext(file)[1]
    try:
        data, source = parse_yaml(text, file)
    except SpecError as error:
        first = error.problems[0]
        if not suffix or is_spec_name(file) or not first.message.startswith("YAML syntax error"):
            raise
        raise SpecError([SpecProblem(file, first.line, "", f"not a spec: the file is not YAML (a YAML reader "
                                     f"stops here); {_WHAT_A_SPEC_IS}", column=first.column)]) from None
    if not isinstance(data, dict):
        kind = "a list" if isinstance(data, list) else f"the single value {excerpt(repr(data))}"
        raise SpecError([SpecProblem(file, 1, "", f"not a spec: a spec is a YAML mapping of keys, but the file "
                                     f"holds {kind}")])
    known = {*DesignSpec.model_fields, "extends", "partial"}
    if data and not known.intersection(data):
        keys = ", ".join(excerpt(str(key), 30) for key in list(data)[:5]) + (", ..." if len(data) > 5 else "")
        raise SpecError([SpecProblem(file, source.line_of(()), "", (
            f"not a spec: none of its top-level keys ({keys}) is a spec's; {_WHAT_A_SPEC_IS}"))])
    return data, source


def _shown_root(root: str) -> str:
    relative = os.path.relpath(root)
    return f"the folder {excerpt(relative if not relative.startswith('..') else root, 80)}"


def _deep_merge(
    base: dict[str, Any], child: dict[str, Any], path: tuple[str | int, ...] = (),
    replaced: list[tuple[str | int, ...]] | None = None,
) -> dict[str, Any]:
    """Mappings merge key by key, recursively; anything else in the child replaces the base.
    The paths where the child replaced a base value are appended to ``replaced``."""
    merged = dict(base)
    for key, value in child.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = _deep_merge(merged[key], value, (*path, key), replaced)
        else:
            if replaced is not None and key in merged:
                replaced.append((*path, key))
            merged[key] = value
    return merged


#: Angles within this relative difference [-] are the same angle written two ways: a limit and a
#: value that each carry a conversion's rounding (120 deg, and 180 deg - 120 deg/2).
SAME_ANGLE = 1e-12


def same_angle(a: float, b: float) -> bool:
    """Whether two angles are the same to the rounding of their conversions (:data:`SAME_ANGLE`).

    Parameters
    ----------
    a, b
        the angles, [rad]

    Returns
    -------
    same : bool
        whether they differ by at most a relative :data:`SAME_ANGLE`
    """
    return math.isclose(a, b, rel_tol=SAME_ANGLE)


def distinct_degrees(*radians: float) -> list[str]:
    """Angles in degrees with just enough significant digits (6 at least) that different
    values never read the same: ``100.00001 deg`` against ``100 deg``, not ``100 deg`` twice;
    angles that are the same to their conversions' rounding (:func:`same_angle`) read the same.

    Parameters
    ----------
    *radians
        the angles, [rad]

    Returns
    -------
    texts : list[str]
        each angle in degrees, with its unit (``100 deg``)
    """
    values = [math.degrees(value) for value in radians]
    kinds = [next(k for k, other in enumerate(radians) if same_angle(value, other)) for value in radians]
    for digits in range(6, 18):
        texts = [f"{value:.{digits}g}" for value in values]
        if len(set(texts)) == len(set(kinds)):
            return [f"{text} deg" for text in texts]
    return [f"{value!r} deg" for value in values]


def cross_check(spec: DesignSpec) -> list[tuple[tuple[str | int, ...], str]]:
    """Checks that relate several fields; returns ``(path, message)`` pairs.

    Parameters
    ----------
    spec
        DesignSpec, the validated spec

    Returns
    -------
    problems : list[tuple[tuple[str | int, ...], str]]
        ``(path, message)`` of each check that fails
    """
    found: list[tuple[tuple[str | int, ...], str]] = []
    from hydrocreep.model.validity import SWASH_LIMIT, WRAP_SUM, joint_reasons

    wraps = spec.transformer.port_wrap_angles
    total = wraps.A + wraps.B + wraps.T
    joint = {r.path: np.atleast_1d(r.mask) for r in joint_reasons(
        spec.transformer_design(), np.array([p.swash_angle for p in spec.operating_points]))}
    if joint[WRAP_SUM].any():
        shown, circle = distinct_degrees(total, 2.0 * math.pi)
        found.append((
            ("transformer", "port_wrap_angles"),
            f"the wrap angles add up to {shown}, more than the full circle ({circle})",
        ))
    limit = float(geometry.max_swash_angle(wraps.T))
    seen: dict[str, int] = {}
    for index, point in enumerate(spec.operating_points):
        if point.name in seen:
            found.append((
                ("operating_points", index, "name"),
                f"duplicate operating point name {point.name!r} (also operating_points[{seen[point.name]}])",
            ))
        seen.setdefault(point.name, index)
        if spec.load.type == "constant-flow" and point.load_flow is None:
            found.append((("operating_points", index, "load_flow"),
                          "missing required key 'load_flow' (the load is constant-flow; a throttle would set it)"))
        elif spec.load.type == "throttle" and point.load_flow is not None:
            found.append((("operating_points", index, "load_flow"),
                          "with a throttle load the flow follows from the throttle; remove load_flow"))
        if joint[SWASH_LIMIT][index]:
            shown, bound = distinct_degrees(point.swash_angle, limit)
            word = "at" if same_angle(point.swash_angle, limit) else "beyond"
            found.append((
                ("operating_points", index, "swash_angle"),
                (f"{shown} is {word} {bound} (180 deg - alpha_T/2), where port B's displacement reaches "
                 f"zero and the load would drive the rotor; the model needs 0 < swash_angle < {bound}"),
            ))
    if spec.load.type == "throttle" and "load" in spec.simulation.model_fields_set:
        found.append((("simulation", "load"),
                      ("a second load: the spec declares a throttle load ('load: {type: throttle}'), which every "
                       "command uses, simulate included; give the load once (remove simulation.load)")))
    found.extend(_temperature_problems(spec))
    found.extend(_tolerance_problems(spec))
    found.extend(_waiver_problems(spec))
    if spec.rating is not None and spec.rating.swash_angle[1] >= limit:
        shown, bound = distinct_degrees(spec.rating.swash_angle[1], limit)
        found.append((
            ("rating", "swash_angle"),
            (f"the rating reaches {shown}, {'at' if same_angle(spec.rating.swash_angle[1], limit) else 'beyond'} "
             f"{bound} (180 deg - alpha_T/2), where port B stops pumping"),
        ))
    return found


def _waiver_problems(spec: DesignSpec) -> list[tuple[tuple[str | int, ...], str]]:
    """A second waiver of the same rule of the same point: two waivers of one failure (one of
    them perhaps expired, or with another reason) would make the reports say both."""
    found: list[tuple[tuple[str | int, ...], str]] = []
    seen: dict[tuple[str, str], int] = {}
    for index, waiver in enumerate(spec.waivers):
        first = seen.setdefault((waiver.point, waiver.rule), index)
        if first != index:
            message = (f"duplicate waiver of rule {waiver.rule!r} at point {waiver.point!r} (also waiver {first + 1}); "
                       "a rule of a point has one waiver: keep one and remove the other")
            found.append((("waivers", index), message))
    return found


def _temperature_problems(spec: DesignSpec) -> list[tuple[tuple[str | int, ...], str]]:
    """A viscosity-temperature fluid needs each point's temperature; a fluid of one viscosity
    takes none (nothing is assumed about a temperature the viscosity does not follow)."""
    found: list[tuple[tuple[str | int, ...], str]] = []
    follows = spec.fluid.temperature_dependent
    for index, point in enumerate(spec.operating_points):
        if follows and point.temperature is None:
            found.append((("operating_points", index),
                          "missing required key 'temperature' (the fluid's viscosity follows the oil temperature)"))
        elif not follows and point.temperature is not None:
            found.append((("operating_points", index, "temperature"),
                          ("a temperature needs a fluid whose viscosity follows it: give fluid.kinematic_viscosity "
                           "(two points) and fluid.density, or fluid.iso_vg and fluid.viscosity_index")))
    if spec.rating is not None and spec.rating.temperature is not None and not follows:
        found.append((("rating", "temperature"),
                      "a temperature range needs a fluid whose viscosity follows temperature (fluid.kinematic_viscosity)"))
    return found


def _tolerance_problems(spec: DesignSpec) -> list[tuple[tuple[str | int, ...], str]]:
    from hydrocreep.errors import InputError
    from hydrocreep.specfile.tolerances import TEMPERATURE

    found: list[tuple[tuple[str | int, ...], str]] = []
    if spec.gate.max_creep_probability is not None and not spec.tolerances:
        found.append((("gate", "max_creep_probability"),
                      ("a creep-probability gate needs tolerances to draw the units from: add a 'tolerances:' "
                       "section, or remove the gate")))
    names: dict[str, str] = {}
    for path, entry in spec.tolerances.items():
        try:
            tolerance = entry.tolerance(path)
        except InputError as error:
            found.append((("tolerances", path), str(error)))
            continue
        if tolerance.name in names:
            found.append((("tolerances", path), f"a second tolerance on the field of {names[tolerance.name]!r}"))
        names.setdefault(tolerance.name, path)
        if (path, getattr(spec.fluid, path.removeprefix("fluid."), 0)) in (
                ("fluid.bulk_modulus", None), ("fluid.compressibility", None)):
            other = "compressibility" if path == "fluid.bulk_modulus" else "bulk_modulus"
            found.append((("tolerances", path), f"the fluid gives its {other}; put the tolerance on fluid.{other}"))
        if path == "fluid.viscosity" and spec.fluid.temperature_dependent:
            found.append((("tolerances", path), ("the viscosity follows the oil temperature here; put the tolerance "
                                                 "on 'temperature'")))
        if tolerance.name == TEMPERATURE and not spec.fluid.temperature_dependent:
            found.append((("tolerances", path), ("a tolerance on the temperature needs a fluid whose viscosity "
                                                 "follows it (fluid.kinematic_viscosity)")))
        if path == "transformer.coulomb_friction_torque" and spec.transformer.coulomb_friction_torque is None:
            found.append((("tolerances", path), ("the spec gives no Coulomb torque (Eq. 4 is used); give one to "
                                                 "put a tolerance on it")))
    return found


def validation_problems(error: ValidationError, file: str, source: SourceMap) -> list[SpecProblem]:
    """pydantic's errors as located spec problems, one per mistake.

    Parameters
    ----------
    error
        pydantic's ValidationError
    file
        the spec file's name
    source
        SourceMap, the line of every key

    Returns
    -------
    problems : list[SpecProblem]
        list of SpecProblem, one a mistake
    """
    items = [(_located_path(item), item) for item in error.errors(include_url=False)]
    # A misspelt key shows up twice: as unknown, and its right spelling as missing. Say it once.
    suggested = {
        (*path[:-1], hint)
        for path, item in items
        if item["type"] == "extra_forbidden"
        for hint in difflib.get_close_matches(str(path[-1]), _known_keys(path[:-1]), n=1, cutoff=0.6)
    }
    return [
        _problem(file, source, path, _message(item, path))
        for path, item in items
        if not (item["type"] == "missing" and path in suggested)
    ]


def _located_path(item: Any) -> tuple[str | int, ...]:
    """Where a pydantic error is: its location, and below it the field a validator of a whole
    model named (:class:`~hydrocreep.specfile.problems.FieldValueError`)."""
    refused = item.get("ctx", {}).get("error")
    below = refused.path if isinstance(refused, FieldValueError) else ()
    return (*item["loc"], *below)


def _message(item: Any, path: tuple[str | int, ...]) -> str:
    kind = item["type"]
    refused = item.get("ctx", {}).get("error")
    if isinstance(refused, FieldValueError):
        return refused.message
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
    if kind in ("greater_than_equal", "greater_than", "less_than_equal", "less_than"):
        bound = str(item["msg"]).removeprefix("Input should be ")
        return f"must be {bound}, got {excerpt(describe_value(item.get('input')))}"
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


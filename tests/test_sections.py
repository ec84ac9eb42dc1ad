"""The spec's section models take their quantities' fields from the registry
(hydrocreep/specfile/sections.py): each quantity's field is in its section's model, required or
left out as its entry says, and the types a type checker reads (each model's ``if
TYPE_CHECKING:`` block) are those fields' own. A quantity added to the registry needs no line in
that block (the code that takes it to the solver reads it by path); one written there must be
the registry's, with its type."""

from __future__ import annotations

import ast
import inspect
import textwrap
from typing import Any

import pytest

from hydrocreep.model.parameters import QUANTITIES, Quantity
from hydrocreep.specfile.fluid_spec import FluidSpec
from hydrocreep.specfile.point_spec import OperatingPointSpec
from hydrocreep.specfile.sections import QuantitySection, quantity_field
from hydrocreep.specfile.transformer_spec import LossCoefficients, PortWrapAngles, TransformerSpec

MODELS = (TransformerSpec, PortWrapAngles, LossCoefficients, OperatingPointSpec, FluidSpec)


def _checked_types(model: type) -> dict[str, str]:
    """The fields a type checker reads in ``model``'s ``if TYPE_CHECKING:`` block, with their
    annotations as written (``| None`` and a default None for one a spec may leave out)."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(model)))
    (body,) = [node for node in tree.body[0].body if isinstance(node, ast.If)]
    return {node.target.id: ast.unparse(node.annotation) + (" = None" if node.value is not None else "")
            for node in body.body if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)}


@pytest.mark.parametrize("q", QUANTITIES, ids=lambda q: q.path)
def test_each_quantity_is_a_field_of_its_section_s_model(q: Quantity) -> None:
    (model,) = [m for m in MODELS if m.section == q.section]
    field = model.model_fields[q.key]
    assert field.is_required() == q.required
    assert q.required or field.default is None


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_the_types_a_type_checker_reads_are_the_registry_s_fields(model: type[QuantitySection]) -> None:
    """Registry fields of the model alone, each with the type the registry gives it."""
    expected: dict[str, str] = {}
    for q in QUANTITIES:
        if q.section == model.section:
            kind = "int" if q.integer else "float"
            expected[q.key] = kind if q.required else f"{kind} | None = None"
        elif q.section.startswith(model.section + "."):
            name = q.section[len(model.section) + 1:]
            (nested,) = [m for m in MODELS if m.section == q.section]
            expected[name] = nested.__name__
    checked = _checked_types(model)
    assert checked and {name: expected.get(name) for name in checked} == checked


def test_a_count_is_a_strict_whole_number_within_its_interval() -> None:
    from pydantic import TypeAdapter, ValidationError

    (pistons,) = [q for q in QUANTITIES if q.integer]
    annotation, default = quantity_field(pistons)
    adapter: TypeAdapter[Any] = TypeAdapter(annotation)
    assert default is ... and adapter.validate_python(9) == 9
    for wrong in (9.0, "9", 0, 101):
        with pytest.raises(ValidationError):
            adapter.validate_python(wrong)


def test_a_section_without_the_field_its_quantity_is_listed_after_is_refused() -> None:
    import dataclasses

    from hydrocreep.specfile import sections

    moved = dataclasses.replace(QUANTITIES[0], listed_after="no_such_field")
    original = sections.QUANTITIES
    sections.QUANTITIES = (moved, *original[1:])
    try:
        with pytest.raises(TypeError, match="'pistons' is listed after 'no_such_field'"):
            type("Broken", (QuantitySection,), {"section": "transformer", "__module__": __name__,
                                                 "__annotations__": {}})
    finally:
        sections.QUANTITIES = original


def test_a_model_that_writes_a_quantity_s_field_itself_is_refused() -> None:
    with pytest.raises(TypeError, match="is a quantity's field"):
        type("Twice", (QuantitySection,), {"section": "fluid", "__module__": __name__,
                                            "__annotations__": {"viscosity": float}})

"""The spec's section models get their quantities' fields from the registry.

A section model (the transformer, its ``port_wrap_angles`` and ``loss_coefficients``, an operating
point, the fluid) is a :class:`QuantitySection` that names its section in ``section``; every
quantity of :data:`hydrocreep.model.parameters.QUANTITIES` whose path lies in it becomes one of
its fields, read and documented as :func:`~hydrocreep.specfile.fields.declared` says (a count,
as the pistons, a strict whole number), required or left out (None) as the quantity's entry
says. A quantity of a section nested in it (``transformer.loss_coefficients.mechanical`` in
``transformer``) gives the field that holds the nested section's model. The model itself writes
only what is not a quantity: its other fields (names, the oil's datasheet points, load steps),
its validators and its methods. The fields keep the registry's order, each placed after the
field its entry's ``listed_after`` names where the spec has always listed it elsewhere; that
order is the JSON Schema's and the messages'.

Why ``__init_subclass__``: it runs inside the class statement, after the body and before
pydantic collects the fields (:class:`pydantic.BaseModel` documents that pydantic sets up the
fields after it), so adding the registry's annotations there makes them fields like the written
ones, in the place chosen, with the class's own docstring, validators and methods untouched.
A decorator would come after pydantic had built the class, and ``pydantic.create_model`` puts
its base's fields first and gives a class that a type checker knows only by its base. The
quantities' fields are not in the class body at run time; for a type checker each model
repeats their types in an ``if TYPE_CHECKING:`` block, so that reading
``spec.transformer.rotor_inertia`` stays checked. A quantity added to the registry needs no
line there: the code that takes quantities to the solver reads them by path
(:meth:`hydrocreep.specfile.models.DesignSpec.point_inputs`).
"""

from __future__ import annotations

import inspect
import math
from typing import Annotated, Any, ClassVar

from pydantic import Field, StrictInt

from hydrocreep.model.parameters import QUANTITIES, Quantity
from hydrocreep.specfile.fields import declared
from hydrocreep.specfile.spec_model import SpecModel

__all__ = ["QuantitySection", "quantity_field"]

#: Each section's model by its dotted path, as the models are defined (a nested section first).
_MODELS: dict[str, type[QuantitySection]] = {}


def quantity_field(q: Quantity) -> tuple[Any, Any]:
    """The annotation and default of the spec field of quantity ``q``: its value read and
    bounded as :func:`~hydrocreep.specfile.fields.declared` says (a whole number for a count),
    and None where the spec may leave it out.

    Parameters
    ----------
    q
        Quantity, the registry's entry

    Returns
    -------
    annotation : Any
        the field's type, as a model's body would write it
    default : Any
        None for a field the spec may leave out; ``...`` for a required one
    """
    kind: Any
    if q.integer:
        low = int(q.low) if math.isfinite(q.low) else None
        high = int(q.high) if math.isfinite(q.high) else None
        kind = Annotated[StrictInt, Field(ge=low if q.low_included else None, gt=None if q.low_included else low,
                                          le=high if q.high_included else None, lt=None if q.high_included else high,
                                          description=f"{q.description}{'; ' + q.note if q.note else ''}")]
    else:
        kind = Annotated[float, declared(q.path, q.note)]
    return (kind, ...) if q.required else (kind | None, None)


class QuantitySection(SpecModel):
    """A spec section whose quantities' fields come from the registry (the module's docstring)."""

    #: the section's dotted path in a spec (``transformer.loss_coefficients``; ``operating_points``
    #: for an operating point), where its quantities' paths lie
    section: ClassVar[str] = ""

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        section = cls.__dict__.get("section", "")
        if not section:
            return
        written: dict[str, Any] = inspect.get_annotations(cls)
        fields: dict[str, Any] = {}
        for name, q in _section_quantities(section):
            if name in written:
                raise TypeError(f"{cls.__name__}.{name} is a quantity's field: the registry gives it, the model "
                                "writes it in its TYPE_CHECKING block alone")
            if q is None:
                fields[name] = (_nested_model(f"{section}.{name}"), ...)
            else:
                fields[name] = quantity_field(q)
        annotations = {name: fields[name][0] if name in fields else written[name]
                       for name in _listed(written, section, cls.__name__)}
        for name, (_, default) in fields.items():
            if default is not ...:
                setattr(cls, name, default)
        cls.__annotations__ = annotations
        _MODELS[section] = cls


def _section_quantities(section: str) -> list[tuple[str, Quantity | None]]:
    """The fields the registry gives ``section``, in its order: each quantity's by its key, and
    each nested section's (None) by its name, where its first quantity is."""
    found: dict[str, Quantity | None] = {}
    for q in QUANTITIES:
        if q.section == section:
            found[q.key] = q
        elif q.section.startswith(section + "."):
            found.setdefault(q.section[len(section) + 1:].split(".")[0], None)
    return list(found.items())


def _nested_model(section: str) -> type[QuantitySection]:
    """The model of the nested ``section`` (a TypeError at import where none is defined)."""
    if section not in _MODELS:
        raise TypeError(f"the registry has quantities in '{section}', which has no spec model: define a "
                        f"QuantitySection with section = {section!r} before the one that holds it")
    return _MODELS[section]


def _listed(written: dict[str, Any], section: str, model: str) -> list[str]:
    """The names of ``section``'s fields in the order the spec lists them: the model's written
    ones as written, each registry field after the field its quantity's ``listed_after`` names
    (one named before it is placed first) or else after the section's registry fields placed so
    far (the first, first)."""
    names = list(written)
    placed: list[str] = []
    pending = [(name, q.listed_after if q is not None else None) for name, q in _section_quantities(section)]
    while pending:
        ready = [(name, after) for name, after in pending if after is None or after in names]
        if not ready:
            raise TypeError(f"{model}: '{pending[0][0]}' is listed after '{pending[0][1]}', which it does not have")
        name, after = ready[0]
        pending.remove((name, after))
        last = max((names.index(other) + 1 for other in placed), default=0)
        names.insert(last if after is None else names.index(after) + 1, name)
        placed.append(name)
    return names

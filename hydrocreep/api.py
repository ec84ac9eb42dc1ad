"""The library's entry points that take SI design objects, checked as a spec is checked."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from hydrocreep.errors import ArgumentError, InputError
from hydrocreep.model.assessment import CreepAssessment
from hydrocreep.model.assessment import assess as _assess
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from hydrocreep.model.validity import check_assessment, require_valid

__all__ = ["assess"]


def assess(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, **options: Any) -> CreepAssessment:
    """:func:`hydrocreep.model.assessment.assess` (Eq. 15-36) of SI inputs that are first checked by
    :func:`hydrocreep.model.validity.check`: a point outside a quantity's valid interval (C_f >= 1, a
    negative load flow) or a joint constraint raises an :class:`~hydrocreep.errors.InputError`
    naming each reason, never a verdict; so does a result judge would not trust (a model quantity
    that overflows, a steady speed beyond 20,000 rpm). An argument of the wrong type (a
    string for a Transformer, text in one of its fields) is an
    :class:`~hydrocreep.errors.ArgumentError` naming it."""
    for name, value, kind in (("transformer", transformer, Transformer), ("fluid", fluid, Fluid),
                              ("conditions", conditions, OperatingConditions)):
        _check_object(name, value, kind)
    require_valid(transformer, fluid, conditions)
    result = _assess(transformer, fluid, conditions, **options)
    trusted = check_assessment(result)
    if not trusted.all_valid:
        raise InputError(f"no trustworthy result: {trusted.message()}")
    return result


def _check_object(name: str, value: Any, kind: type[Any]) -> None:
    """``value`` is a ``kind`` whose fields are numbers or arrays of numbers (or None), SI."""
    if not isinstance(value, kind):
        raise ArgumentError(name, f"expected a hydrocreep.{kind.__name__}, got {type(value).__name__}")
    for field in dataclasses.fields(value):
        item = getattr(value, field.name)
        if item is None:
            continue
        array = np.asarray(item) if not isinstance(item, (str, bytes)) else None
        if array is None or array.dtype.kind not in "iuf":
            raise ArgumentError(f"{name}.{field.name}", f"expected a number or an array of numbers (SI), "
                                                         f"got {item!r:.60} ({type(item).__name__})")

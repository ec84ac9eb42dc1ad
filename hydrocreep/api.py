"""The library's entry points that take SI design objects, checked as a spec is checked."""

from __future__ import annotations

from typing import Any

from hydrocreep.errors import InputError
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
    that overflows, a steady speed beyond 20,000 rpm)."""
    require_valid(transformer, fluid, conditions)
    result = _assess(transformer, fluid, conditions, **options)
    trusted = check_assessment(result)
    if not trusted.all_valid:
        raise InputError(f"no trustworthy result: {trusted.message()}")
    return result

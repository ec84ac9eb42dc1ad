"""A sweep's change of verdict as a sentence, for the text report and the plots alike."""

from __future__ import annotations

from typing import Any

from hydrocreep.model.assessment import Verdict

# hydrocreep.studies.sweep.Boundary, by name only: the sweep's plot reaches this module
Boundary = Any

__all__ = ["boundary_text"]


def boundary_text(boundary: Boundary, with_second: bool = True) -> str:
    """A verdict change as a sentence: ``creeps below load_flow = 31.072 L/min``."""
    at = f"{boundary.axis.parameter.path} = {boundary.axis.format(boundary.value)}"
    if {boundary.below, boundary.above} == {Verdict.CREEPS, Verdict.STABLE}:
        sentence = f"creeps {'below' if boundary.below is Verdict.CREEPS else 'above'} {at}"
    else:
        sentence = f"{boundary.below.value} below, {boundary.above.value} above {at}"
    if with_second and boundary.value2 is not None and boundary.axis2 is not None:
        sentence += f" (at {boundary.axis2.parameter.path} = {boundary.axis2.format(boundary.value2)})"
    return sentence

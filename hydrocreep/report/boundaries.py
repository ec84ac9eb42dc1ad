"""A sweep's change of verdict as a sentence, for the text report and the plots alike."""

from __future__ import annotations

from typing import TYPE_CHECKING

from hydrocreep.model.assessment import Verdict
from hydrocreep.report.display import significant
from hydrocreep.report.unit_systems import parameter_unit

if TYPE_CHECKING:
    from hydrocreep.gate.sweep_gate import GateBoundary
    from hydrocreep.studies.sweep import Boundary, SweepAxis

__all__ = ["axis_label", "axis_value_text", "boundary_text"]


def axis_value_text(axis: SweepAxis, value: float, unit: bool = True) -> str:
    """``value`` (SI) of a swept field in its unit in the system in force
    (:func:`~hydrocreep.report.unit_systems.parameter_unit`), with the unit unless ``unit`` is False.

    Parameters
    ----------
    axis
        SweepAxis, the swept field
    value
        the field's value, SI
    unit
        whether the unit follows the number

    Returns
    -------
    text : str
        the value in the system in force
    """
    shown = parameter_unit(axis.parameter)
    unit_text = f" {shown.label}" if shown.label and unit else ""
    return f"{significant(float(shown.from_si(float(value))), 5)}{unit_text}"


def axis_label(axis: SweepAxis) -> str:
    """``load_flow [gpm]``: a swept field and its unit in the system in force (``[-]``: none).

    Parameters
    ----------
    axis
        SweepAxis, the swept field

    Returns
    -------
    label : str
        the field's path and unit
    """
    return f"{axis.parameter.path} [{parameter_unit(axis.parameter).label or '-'}]"


def gate_boundary_text(axis: SweepAxis, boundary: GateBoundary) -> str:
    """Where a 1-D sweep's gate changes, as a sentence with the side that passes:
    ``passes the gate above load_flow = 34.2 L/min``, the value a designer sizes with; the rule
    that bounds it where that is not the margin's (``(cannot-start)``); the two grid values it
    lies between where it was not located.

    Parameters
    ----------
    axis
        SweepAxis, the swept field
    boundary
        GateBoundary, where the gate changes (SI)

    Returns
    -------
    text : str
        the sentence
    """
    side = "above" if boundary.rising else "below"
    if boundary.bracket is not None:
        low, high = boundary.bracket
        return (f"passes the gate {side} a value of {axis.parameter.path} between {axis_value_text(axis, low)} and "
                f"{axis_value_text(axis, high)} (not located: two of the gate's rules change within the step)")
    rule = "" if boundary.rule == "low-margin" else f" ({boundary.rule})"
    return f"passes the gate {side} {axis.parameter.path} = {axis_value_text(axis, boundary.value)}{rule}"


def boundary_text(boundary: Boundary, with_second: bool = True) -> str:
    """A verdict change as a sentence: ``creeps below load_flow = 31.072 L/min``.

    Parameters
    ----------
    boundary
        Boundary, the verdict change (SI)
    with_second
        whether a 2-D sweep's second value is named

    Returns
    -------
    text : str
        the sentence
    """
    at = f"{boundary.axis.parameter.path} = {axis_value_text(boundary.axis, boundary.value)}"
    if {boundary.below, boundary.above} == {Verdict.CREEPS, Verdict.STABLE}:
        sentence = f"creeps {'below' if boundary.below is Verdict.CREEPS else 'above'} {at}"
    else:
        sentence = f"{boundary.below.value} below, {boundary.above.value} above {at}"
    if with_second and boundary.value2 is not None and boundary.axis2 is not None:
        sentence += f" (at {boundary.axis2.parameter.path} = {axis_value_text(boundary.axis2, boundary.value2)})"
    return sentence

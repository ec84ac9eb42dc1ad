"""Advice at a throttle-loaded point, judged on the design itself.

The closed form judges a throttle load linearised at its operating point: the throttle's
conductance folded into the leakage coefficient ``C_s'`` and the load flow replaced by its constant
demand ``Q*/2`` (:mod:`hydrocreep.model.loads`). The margin's advice searches on those inputs, so
it holds the operating point where it is, while a change of the design moves it: a lower
viscosity or a higher supply pressure changes the flow the throttle passes, and with it C_s' and
the demand. And the leakage it would set is C_s', not the spec's C_s.

So each suggestion at a throttle-loaded point is judged again on the changed design: its
operating point solved anew (:func:`~hydrocreep.model.loads.machine_throttle_points`), then the
gate at the gating fidelity (the closed form's verdict and both margins at linear; the averaged
numerical engine with the throttle's own law at the gate's impulse at nonlinear,
:func:`~hydrocreep.engines.fidelity.throttle_passes`; the discrete pistons at their worst angle
at piston). A suggestion that fails there is
dropped; the leakage is never advised for a throttle (its value would be C_s').
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

if TYPE_CHECKING:
    from hydrocreep.gate.results import DesignJudgement
    from hydrocreep.model.modes import Fidelity

__all__ = ["confirm_throttle_advice"]

_LEAKAGE = "transformer.loss_coefficients.leakage"


def confirm_throttle_advice(judgements: list[DesignJudgement], fidelity: Fidelity) -> None:
    """Each suggestion at a throttle-loaded point kept where the changed design, its throttle's
    operating point solved anew, meets the point's gate at ``fidelity`` (confirmed above linear),
    dropped elsewhere, and the leakage coefficient's dropped (in place: ``design.advice``).

    Parameters
    ----------
    judgements
        list of DesignJudgement, the designs judged and advised
    fidelity
        the gating fidelity
    """
    for design in judgements:
        spec = design.loaded.spec
        if spec.load.type != "throttle":
            continue
        for index, suggestions in design.advised():
            point = spec.point_inputs(index)
            kept = []
            for suggestion in suggestions:
                if suggestion.parameter == _LEAKAGE:
                    continue
                if not suggestion.reaches_gate:
                    kept.append(suggestion)
                elif _passes(design, point, suggestion, spec.load.throttle_coefficient, fidelity):
                    kept.append(suggestion if fidelity == "linear" else suggestion.moved_to(suggestion.value, confirmed=True))
            design.advice[design.point_name(index)] = kept


def _pistons_pass(design: DesignJudgement, point: tuple[Transformer, Fluid, OperatingConditions],
                  coefficient: float) -> bool:
    """Whether the discrete pistons at their worst breakaway angle, with the throttle's own law,
    pass the point at its design's gate (:func:`~hydrocreep.engines.fidelity.piston_judgement`)."""
    from hydrocreep.engines.fidelity import piston_judgement
    from hydrocreep.gate.rules import creep_margin_passed
    from hydrocreep.model.assessment import Verdict

    judged = piston_judgement(*point, throttle=coefficient, gate=design.min_margin)
    return bool(judged.verdict == Verdict.STABLE
                and creep_margin_passed(np.array([judged.margin]), [judged.limited_by], design.min_margin)[0])


def _passes(design: DesignJudgement, point: tuple[Transformer, Fluid, OperatingConditions], suggestion: Any,
            coefficient: float, fidelity: Fidelity) -> bool:
    """Whether the point with the suggestion's value, its throttle's operating point solved anew,
    meets its design's gate at ``fidelity``."""
    from hydrocreep.engines.fidelity import throttle_passes
    from hydrocreep.gate.rules import margins_passed
    from hydrocreep.model.assessment import assess_points
    from hydrocreep.model.loads import linearised_inputs, machine_throttle_points
    from hydrocreep.model.parameters import SWEEPABLE, with_values
    from hydrocreep.model.startability import averaged_breakaway_margins

    transformer, fluid, conditions = with_values(point, [(SWEEPABLE[suggestion.parameter], suggestion.value)])
    with np.errstate(all="ignore"):
        throttle = machine_throttle_points(transformer, fluid.viscosity, conditions.swash_angle,
                                           conditions.supply_pressure, coefficient)
        if not (np.isfinite(throttle.flow) and throttle.flow > 0.0):
            return False
        if fidelity != "linear":
            import dataclasses

            running = dataclasses.replace(conditions, load_flow=float(throttle.flow))
            if fidelity == "piston":
                return _pistons_pass(design, (transformer, fluid, running), coefficient)
            return throttle_passes(transformer, fluid, running, coefficient, design.min_margin)
        linear_t, linear_c = linearised_inputs(transformer, conditions, throttle.leakage_coefficient, throttle.demand)
        assessment = assess_points(linear_t, fluid, linear_c)
        breakaway = averaged_breakaway_margins(assessment, linear_t, linear_c)
    return bool(margins_passed(np.ravel(assessment.verdicts()), np.ravel(assessment.margin), ["creep"],
                               np.ravel(breakaway), design.min_margin, design.min_breakaway_margin)[0])

"""Whether a point's closed-form assessment can be trusted at all, before any verdict: every
command (judge, simulate, uncertainty) refuses the same points with the same located message."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hydrocreep.model.assessment import CreepAssessment
from hydrocreep.model.parameters import MAX_STEADY_SPEED
from hydrocreep.model.validity import OVERFLOW, TOO_FAST, check_assessment
from hydrocreep.specfile.loader import LoadedSpec
from hydrocreep.specfile.problems import SpecProblem

__all__ = ["MAX_STEADY_SPEED", "assessment_problems"]



def assessment_problems(loaded: LoadedSpec, a: CreepAssessment, points: Sequence[int]) -> list[SpecProblem]:
    """The points of an assessment with no trustworthy verdict (:func:`hydrocreep.gate.judge.point_problems`), its
    k-th entry being the spec's point ``points[k]``
    (a simulation checks the one point it runs).

    Parameters
    ----------
    loaded
        LoadedSpec, the spec the points are of
    a
        CreepAssessment, the closed form at the points
    points
        the spec's point of each entry of ``a``, numbered from 0

    Returns
    -------
    problems : list[SpecProblem]
        list of SpecProblem, one a point without a trustworthy verdict
    """
    reasons = {reason.path: np.atleast_1d(reason.mask) for reason in check_assessment(a).reasons}
    overflow, too_fast = reasons[OVERFLOW], reasons[TOO_FAST]
    problems = []
    for k in np.nonzero(overflow | too_fast)[0]:
        index = points[int(k)]
        file, line = loaded.point_location(index)
        field_name = f"operating_points[{index}]"
        if overflow[k]:
            names = [name for name in ("natural_frequency", "damping_ratio", "steady_speed", "creep_index")
                     if not np.isfinite(np.atleast_1d(getattr(a, name))[k])]
            shown = ", ".join(names) or "an intermediate result"
            message = (f"the model overflows at this point ({shown} not finite): a value of the spec is "
                       "far outside any machine's range (a typo such as '0.04 Pa*s 1e308'?)")
        else:
            speed = float(np.atleast_1d(a.steady_speed)[k]) * 60.0 / (2.0 * np.pi)
            message = (f"the steady speed would be {speed:.4g} rpm, beyond {MAX_STEADY_SPEED * 60 / (2 * np.pi):,.0f} rpm "
                       f"where no axial-piston machine runs: {_too_fast_cause(loaded, a, int(k), index)}")
        problems.append(SpecProblem(file, line, field_name, message))
    return problems


def _too_fast_cause(loaded: LoadedSpec, a: CreepAssessment, k: int, index: int) -> str:
    """What drives a steady speed no machine runs at, by the numerator of Eq. 17: the leakage's
    part ``|V_A| P_A (1 - C_f) C_s/mu`` where it outweighs the load flow's ``2 pi (1 + C_f) Q_B``
    (the rotor would have to turn that fast to feed its own leak), else a port B displacement
    near zero (the denominator's ``|V_B| (1 + C_f)``)."""
    from hydrocreep.model import back_pressure
    from hydrocreep.model.design import point_of

    machine, oil, operating = loaded.spec.judge_inputs()
    transformer, fluid, conditions = point_of(machine, index), point_of(oil, index), point_of(operating, index)
    C_f = float(np.asarray(transformer.mechanical_loss))
    with np.errstate(all="ignore"):
        leak = (abs(float(np.atleast_1d(a.displacement_A)[k])) * float(np.asarray(back_pressure.gauge_supply(conditions)))
                * (1.0 - C_f) * float(np.asarray(transformer.leakage_coefficient)) / float(np.asarray(fluid.viscosity)))
        flow = 2.0 * np.pi * (1.0 + C_f) * float(np.asarray(conditions.load_flow))
    if leak > flow:
        return ("the leakage drives it, the rotor turning to feed its own leak (Eq. 17: check "
                "transformer.loss_coefficients.leakage and fluid.viscosity)")
    return "port B's displacement is nearly zero (check transformer.port_wrap_angles and swash_angle)"

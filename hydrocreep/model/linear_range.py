"""Where the closed form is the exact engine's answer (docs/derivations.md section 20).

The exact engine solves the same linear model as the closed form (Eq. 10 + 12)
between its events; it departs from it only where the load pressure reaches 0 (the load's
cavitation model takes over) or the rotor stops. So a start-up whose load pressure stays
above 0 until its speed's first trough *is* the closed form's start-up, and its creep boundary
in the impulse is the closed form's, k* = Z/Z0 (section 12), exactly.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hydrocreep.model import back_pressure, dynamics
from hydrocreep.model.assessment import CreepAssessment, Verdict, startup_min_load_pressure
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer

__all__ = ["MAX_DAMPING_RATIO", "closed_form_is_exact", "scaled_startup_min_load_pressure"]

#: Above this damping ratio the speed's first trough, at about 2 pi/omega_d, can lie beyond the
#: engine's horizon of three natural periods (omega_d = omega_n sqrt(1 - zeta^2) < omega_n/3), where
#: the engine no longer looks for a stop: the closed form is not taken as its answer there.
MAX_DAMPING_RATIO = 0.94


def scaled_startup_min_load_pressure(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                                     assessment: CreepAssessment, factor: NDArray[np.float64]) -> NDArray[np.float64]:
    """The lowest load pressure [Pa] of the closed-form start-up with the breakaway impulse
    T_s - T_c scaled by ``factor`` (section 12: the start state follows the impulse, Eq. 12 at
    rest), up to and past the speed's first trough (the first extremum of P_B; the later
    troughs of the free response are damped, shallower).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    assessment
        CreepAssessment, the closed form at those points
    factor
        the factor on the breakaway impulse ``T_s - T_c`` of each point, [-]

    Returns
    -------
    P_B_min : NDArray[np.float64]
        lowest load pressure of each start-up, [Pa]; of the assessment's shape
    """
    t, f, c, a = transformer, fluid, conditions, assessment
    impulse = factor * (np.asarray(t.static_friction_torque, dtype=float) - np.asarray(a.coulomb_torque))
    return startup_min_load_pressure(np.abs(a.displacement_A), np.abs(a.displacement_B), back_pressure.gauge_supply(c),
                                     c.load_flow, np.asarray(t.rotor_inertia, dtype=float), f.compressibility,
                                     t.fluid_volume, f.viscosity, t.mechanical_loss, t.viscous_loss,
                                     t.leakage_coefficient, impulse, a.natural_frequency, a.damping_ratio,
                                     a.steady_load_pressure)


def closed_form_is_exact(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                         assessment: CreepAssessment, cavitation_ignored: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Whether each point's verdict and margin on the exact engine are the closed form's: it
    starts (``stable`` or ``creeps``), zeta <= :data:`MAX_DAMPING_RATIO`, its margin Z/Z0 is
    below the breakaway limit (section 12) and, unless the load's cavitation is ignored, the
    load pressure of the start-up stays above the cavitation floor (0, or -P_T under a back
    pressure) with the point's own impulse and with the
    impulse at the margin (the start-up on the creep boundary).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    assessment
        CreepAssessment, the closed form at those points
    cavitation_ignored
        whether each point's load may cavitate without a judgement of it

    Returns
    -------
    exact : NDArray[np.bool_]
        whether each point's closed-form verdict and margin are exact (bool); of the assessment's shape
    """
    a = assessment
    margin = np.asarray(a.margin, dtype=float)
    with np.errstate(all="ignore"):
        limit = dynamics.breakaway_limit(np.abs(a.displacement_A), back_pressure.gauge_supply(conditions),
                                         transformer.mechanical_loss,
                                         np.asarray(transformer.static_friction_torque, dtype=float) - a.coulomb_torque,
                                         np.abs(a.displacement_B), back_pressure.cavitation_floor(conditions))
        starts = np.isin(a.verdicts(), (Verdict.STABLE, Verdict.CREEPS))
        candidate = starts & (a.damping_ratio <= MAX_DAMPING_RATIO) & (margin > 1e-6) & (margin < limit * (1.0 - 1e-9))
        lowest = np.minimum(scaled_startup_min_load_pressure(transformer, fluid, conditions, a, np.ones_like(margin)),
                            scaled_startup_min_load_pressure(transformer, fluid, conditions, a, margin))
    found: NDArray[np.bool_] = candidate & (cavitation_ignored | (lowest > back_pressure.cavitation_floor(conditions)))
    return found

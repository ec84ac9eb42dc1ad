"""The back (charge) pressure ``P_T`` at port T (docs/derivations.md, section 24).

A port's torque is its pressure difference to the tank times its displacement: with
``V_A + V_B + V_T = 0`` (Eq. 1), ``(P_A V_A + P_B V_B + P_T V_T)/2pi = ((P_A - P_T) V_A + (P_B - P_T)
V_B)/2pi`` (Eq. 2-3); the Coulomb friction of Eq. 4 is loaded by the same differences, port B
leaks to the case at tank pressure (Eq. 8: ``C_s b (P_B - P_T)/(2pi mu)``) and a throttle
discharges to tank. So in the pressures relative to the tank, ``p = P - P_T``, the averaged
model is the model at ``P_T = 0`` with one change: the oil cavitates where its own pressure
reaches about 0, which is ``p = -P_T`` (the spec's pressures are on that scale: at ``P_T = 0``
the load port cavitates at tank pressure, as before).

The engines therefore work in pressures relative to the tank: the supply enters as
``P_A - P_T`` (:func:`gauge_supply`) and the cavitation floor as ``-P_T``
(:func:`cavitation_floor`); a load pressure they report is relative to the tank. At
``P_T = 0`` both are the old values to the bit (``P_A - 0.0`` and ``0.0 - 0.0`` are exact).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from hydrocreep.model.design import OperatingConditions

__all__ = ["cavitation_floor", "gauge_supply", "has_back_pressure", "refuse_with_pistons"]


def gauge_supply(conditions: OperatingConditions) -> NDArray[np.float64]:
    """The supply pressure relative to the tank, ``P_A - P_T`` [Pa] (Eq. 2-4).

    Parameters
    ----------
    conditions
        OperatingConditions, the operating points (SI)

    Returns
    -------
    gauge : NDArray[np.float64]
        ``P_A - P_T``, supply pressure relative to the tank, [Pa]
    """
    gauge: NDArray[np.float64] = np.asarray(conditions.supply_pressure, dtype=float) - np.asarray(
        conditions.tank_pressure, dtype=float)
    return gauge


def cavitation_floor(conditions: OperatingConditions) -> NDArray[np.float64]:
    """The load pressure relative to the tank at which the oil cavitates, ``0 - P_T`` [Pa]
    (written so that ``P_T = 0`` gives +0.0, never -0.0).

    Parameters
    ----------
    conditions
        OperatingConditions, the operating points (SI)

    Returns
    -------
    floor : NDArray[np.float64]
        ``-P_T``, cavitation floor of the load pressure relative to the tank, [Pa]
    """
    return 0.0 - np.asarray(conditions.tank_pressure, dtype=float)


def has_back_pressure(conditions: OperatingConditions) -> bool:
    """Whether any point has a tank pressure other than 0.

    Parameters
    ----------
    conditions
        OperatingConditions, the operating points (SI)

    Returns
    -------
    any_back_pressure : bool
        whether any tank pressure ``P_T`` is not 0
    """
    return bool(np.any(np.asarray(conditions.tank_pressure, dtype=float) != 0.0))


#: Why a tank pressure is refused with discrete pistons, after the field it is said of.
NOT_WITH_PISTONS = ("is modelled by the averaged engines only (fidelity linear or nonlinear, simulate --model "
                    "stick-slip or linear): the numerical engine's discrete pistons does not model it yet")


def refuse_with_pistons(conditions: OperatingConditions) -> None:
    """Refuse a back pressure on the numerical engine's discrete pistons: with the pistons resolved, the
    tank port's torque ``P_T D_T`` is the averaged one only on average (the pistons facing the
    three ports do not sum to zero displacement at every angle), which that engine does not
    model yet. An :class:`~hydrocreep.errors.InputError`.

    Parameters
    ----------
    conditions
        OperatingConditions, the operating points (SI)
    """
    from hydrocreep.errors import InputError

    if has_back_pressure(conditions):
        raise InputError(f"a tank pressure (operating_points[].tank_pressure) {NOT_WITH_PISTONS}")

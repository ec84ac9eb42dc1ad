"""The step-down floor and the shortest safe ramp down of each operating point of a spec, with
the point's conditions, as the nameplate lists them (:mod:`hydrocreep.engines.load_changes`,
:mod:`hydrocreep.engines.ramp_down`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from hydrocreep.engines.load_changes import FloatArray, StepDownFloor, gating_floors
from hydrocreep.engines.ramp_down import RampDownTime, gating_ramps
from hydrocreep.model.modes import Cavitation

__all__ = ["PointFloors", "point_floors"]


@dataclass(frozen=True)
class PointFloors:
    """The step-down floor of each operating point of a spec, with the point's conditions:
    ``names``, ``load_flows`` [m^3/s], ``supply_pressures`` [Pa], ``swash_angles`` [rad] and the
    load's ``cavitation`` model, the conditions the floor holds for (at linear fidelity)."""

    names: tuple[str, ...]
    load_flows: FloatArray
    supply_pressures: FloatArray
    swash_angles: FloatArray
    cavitation: Cavitation
    floor: StepDownFloor
    #: the oil's viscosity at each point [Pa*s] (at its temperature with a viscosity-temperature oil)
    viscosities: FloatArray = dataclasses.field(default_factory=lambda: np.empty(0))
    #: each point's ``min_ramp_down_time`` (:class:`RampDownTime`, linear fidelity)
    ramp: RampDownTime | None = None


def point_floors(spec: Any, on_engine: bool = False) -> PointFloors:
    """The step-down floor of every operating point of a validated spec
    (:class:`hydrocreep.specfile.models.DesignSpec`), as judge gives it (:func:`gating_floors`:
    on the exact engine where ``on_engine``, else the closed form's :func:`step_down_floor`).

    Parameters
    ----------
    spec
        the validated spec (DesignSpec)
    on_engine
        whether the floors are the exact engine's (else the closed form's)

    Returns
    -------
    floors : PointFloors
        each point's step-down floor, [m^3/s], with its conditions
    """
    from hydrocreep.model.assessment import assess_points

    transformer, fluid, conditions = spec.judge_inputs()
    count = len(spec.operating_points)
    assessment = assess_points(transformer, fluid, conditions)
    cavitation = spec.load.cavitation_model
    constant = spec.load.type != "throttle"
    floor = gating_floors(assessment, transformer, fluid, conditions, np.full(count, cavitation, dtype=object),
                          np.full(count, constant), on_engine)[0]
    ramp = gating_ramps(assessment, transformer, fluid, conditions, np.full(count, cavitation, dtype=object),
                        np.full(count, constant), on_engine)
    return PointFloors(tuple(point.name for point in spec.operating_points),
                       np.broadcast_to(np.asarray(spec.load_flows(), dtype=float), (count,)),
                       np.broadcast_to(np.asarray(conditions.supply_pressure, dtype=float), (count,)),
                       np.broadcast_to(np.asarray(conditions.swash_angle, dtype=float), (count,)), cavitation, floor,
                       np.broadcast_to(np.asarray(fluid.viscosity, dtype=float), (count,)), ramp)

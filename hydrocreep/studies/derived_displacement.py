"""Derived displacements from a steady-state map (``fit-map --displacement``), after ISO 8426.

ISO 8426 derives a pump's or motor's displacement from its flow against its speed: the slope of
the flow-speed line, taken where the pressure that drives the leakage vanishes, rather than the
geometry's figure. A transformer's rows at one swash angle give it for each port: port B's flow
is ``Q_B = omega V_B/2pi - C_s V_B P_B/(2pi mu)`` at a steady state (Eq. 7, 8, 10), a plane in
``(omega, P_B/mu)`` through the origin whose slope along omega is ``V_B/2pi`` at zero leakage
pressure; port A's is ``Q_A = omega V_A/2pi`` in the model (which leaks from B only), fitted
with a term in ``P_A/mu`` too, so that a leakage the model does not hold cannot bias the slope.

Each swash angle's rows are fitted by weighted linear least squares (``numpy.linalg.lstsq`` on
the whitened rows; the model is linear in its two coefficients and unbounded), each row weighed
by the stated uncertainty of its flow and of its speed along the slope of Eq. 1's displacement:
``sigma^2 = sigma_Q^2 + (V/2pi)^2 sigma_omega^2``. The standard errors are those of that
uncertainty; the reduced chi-square says whether the rows lie on the plane within it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError
from hydrocreep.studies.map_fit import Uncertainty
from hydrocreep.studies.steady_map import SteadyMap

__all__ = ["DerivedDisplacement", "derived_displacements"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class DerivedDisplacement:
    """One port's derived displacement at one swash angle, SI: ``value`` and ``stderr``
    [m^3/rev], Eq. 1's ``geometric`` figure for the spec's geometry, the rows it rests on and
    the reduced chi-square of their fit (NaN with no degree of freedom)."""

    port: str
    swash_angle: float
    value: float
    stderr: float
    geometric: float
    rows: int
    reduced_chi_square: float


def derived_displacements(spec: Any, maps: Sequence[SteadyMap], uncertainty: Uncertainty) -> list[DerivedDisplacement]:
    """Port B's derived displacement at each swash angle of ``maps`` (and port A's where the maps
    measured its flow), in the order of the angles; an angle needs three rows (two coefficients
    and a degree of freedom), else it is refused by name.

    Parameters
    ----------
    spec
        the spec, anything :func:`hydrocreep.specfile.coercion.as_design_spec` takes
    maps
        the steady-state maps
    uncertainty
        Uncertainty, the readings' standard uncertainty

    Returns
    -------
    displacements : list[DerivedDisplacement]
        list of DerivedDisplacement, [m^3/rev], in the order of the angles
    """
    from hydrocreep.model import geometry
    from hydrocreep.studies.map_fit import viscosities

    t = spec.transformer_design()
    scale = geometry.displacement_scale(t.piston_count, t.piston_diameter, t.pitch_radius, t.swash_inclination)
    delta = np.concatenate([m.swash_angle for m in maps])
    omega = np.concatenate([m.speed for m in maps])
    mu = np.concatenate([viscosities(spec, m) for m in maps])
    ports = {"B": (np.concatenate([m.load_flow for m in maps]), np.concatenate([m.load_pressure for m in maps]))}
    supply = [m.supply_flow for m in maps if m.supply_flow is not None]
    if len(supply) == len(maps):
        ports["A"] = (np.concatenate(supply), np.concatenate([m.supply_pressure for m in maps]))
    found = []
    for angle in np.unique(delta):
        rows = delta == angle
        if np.count_nonzero(rows) < 3:
            raise InputError(f"--displacement: {np.count_nonzero(rows)} row(s) at the swash angle "
                             f"{math.degrees(angle):.6g} deg; a flow-speed line needs at least 3")
        V_A, V_B, _ = geometry.port_displacements(scale, t.wrap_angle_A, t.wrap_angle_B, t.wrap_angle_T, angle)
        for port, geometric in (("A", float(abs(V_A))), ("B", float(abs(V_B)))):
            if port in ports:
                flow, pressure = ports[port]
                found.append(_line(port, float(angle), geometric, omega[rows], flow[rows], pressure[rows] / mu[rows],
                                   uncertainty))
    return found


def _line(port: str, angle: float, geometric: float, omega: FloatArray, flow: FloatArray, drive: FloatArray,
          uncertainty: Uncertainty) -> DerivedDisplacement:
    """The weighted plane ``flow = slope omega + c drive`` through the origin; its slope x 2pi."""
    sigma = np.hypot(uncertainty.sigma("flow", flow), geometric / (2 * math.pi) * uncertainty.sigma("speed", omega))
    if not np.all(sigma > 0.0):
        raise InputError("--uncertainty: --displacement weighs each row by the uncertainty of its flow and speed; "
                         "state one")
    design = np.stack([omega, drive], axis=1) / sigma[:, None]
    target = flow / sigma
    scale = np.linalg.norm(design, axis=0)
    solution, *_ = np.linalg.lstsq(design / scale, target, rcond=None)
    coefficients = solution / scale
    covariance = np.linalg.pinv((design / scale).T @ (design / scale)) / np.outer(scale, scale)
    residual = design @ coefficients - target
    freedom = flow.size - 2
    return DerivedDisplacement(port, angle, 2 * math.pi * float(coefficients[0]),
                               2 * math.pi * math.sqrt(max(float(covariance[0, 0]), 0.0)), geometric, int(flow.size),
                               float(residual @ residual) / freedom if freedom > 0 else math.nan)

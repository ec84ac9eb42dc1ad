"""Port displacements of a three-port swash-plate hydraulic transformer (Eq. 1).

The valve plate carries three ports in the order A (supply), T (tank), B (load) with
effective wrap angles ``alpha_A``, ``alpha_T``, ``alpha_B``; the swash plate, inclined by
``gamma``, is turned by the control angle ``delta``. Each port's displacement is the piston
stroke swept while a piston faces that port, so when the three wrap angles fill the circle
the displacements add up to zero: ``V_A + V_B + V_T = 0``.

All quantities are SI: lengths [m], angles [rad], displacements [m^3/rev]. Every function
accepts scalars or numpy arrays and broadcasts them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from hydrocreep.model.design import Transformer

__all__ = ["displacement_scale", "max_swash_angle", "port_displacements"]


def displacement_scale(
    piston_count: ArrayLike,
    piston_diameter: ArrayLike,
    pitch_radius: ArrayLike,
    swash_inclination: ArrayLike,
) -> NDArray[np.float64]:
    """Common factor ``k = 2 (pi d^2 / 4) N R tan(gamma)`` of Eq. 1, [m^3/rev].

    ``k`` is the displacement of an ordinary two-port unit whose ports each cover half the
    circle, with the swash plate turned by 90 degrees: ``N`` pistons of area ``pi d^2 / 4``,
    each with a full stroke ``2 R tan(gamma)``.

    Parameters
    ----------
    piston_count
        N, number of pistons, [-]
    piston_diameter
        d, [m]
    pitch_radius
        R, radius of the circle the piston axes lie on, [m]. (The paper's
        nomenclature calls R a "diameter", but Eq. 1 only gives the stroke ``2 R tan(gamma)``
        with R a radius.)
    swash_inclination
        gamma, inclination of the swash plate, [rad]

    Returns
    -------
    k : NDArray[np.float64]
        common factor of Eq. 1, [m^3/rev]
    """
    area = np.pi * np.asarray(piston_diameter, dtype=float) ** 2 / 4.0
    scale: NDArray[np.float64] = 2.0 * area * np.asarray(piston_count, dtype=float) * np.asarray(
        pitch_radius, dtype=float
    ) * np.tan(np.asarray(swash_inclination, dtype=float))
    return scale


def port_displacements(
    scale: ArrayLike,
    wrap_angle_A: ArrayLike,
    wrap_angle_B: ArrayLike,
    wrap_angle_T: ArrayLike,
    swash_angle: ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Signed port displacements ``(V_A, V_B, V_T)`` of Eq. 1, [m^3/rev].

    .. math::

        V_A &=  k \\sin(\\alpha_A/2) \\sin\\delta \\\\
        V_B &= -k \\sin(\\alpha_B/2) \\sin(\\alpha_T/2 + \\delta) \\\\
        V_T &=  k \\sin(\\alpha_T/2) \\sin(\\alpha_B/2 - \\delta)

    Parameters
    ----------
    scale
        k from :func:`displacement_scale`, [m^3/rev]
    wrap_angle_A, wrap_angle_B, wrap_angle_T
        effective wrap angles of the ports, [rad]
    swash_angle
        delta, rotation of the swash plate (the control angle), [rad]

    Returns
    -------
    V_A : NDArray[np.float64]
        signed displacement of port A (Eq. 1), [m^3/rev]
    V_B : NDArray[np.float64]
        signed displacement of port B (Eq. 1), [m^3/rev]
    V_T : NDArray[np.float64]
        signed displacement of port T (Eq. 1), [m^3/rev]

    Notes
    -----
    Measured from the centre of port A, with angles increasing from A towards B, Eq. 1 places B
    centred at ``pi - alpha_T/2`` and T at ``pi + alpha_B/2``: B and T meet, and any lands
    (wrap angles adding up to less than the circle) lie on either side of A.

    The model of Eq. 2-17 uses ``|V_A|`` and ``|V_B|`` with port A driving the rotor and port B
    pumping into the load, which holds for ``0 < delta < pi - alpha_T/2``
    (:func:`max_swash_angle`); beyond it ``V_B`` changes sign and port B would motor.
    """
    k = np.asarray(scale, dtype=float)
    half_A = np.asarray(wrap_angle_A, dtype=float) / 2.0
    half_B = np.asarray(wrap_angle_B, dtype=float) / 2.0
    half_T = np.asarray(wrap_angle_T, dtype=float) / 2.0
    delta = np.asarray(swash_angle, dtype=float)
    V_A = k * np.sin(half_A) * np.sin(delta)
    V_B = -k * np.sin(half_B) * np.sin(half_T + delta)
    V_T = k * np.sin(half_T) * np.sin(half_B - delta)
    return V_A, V_B, V_T


def machine_port_displacements(transformer: Transformer, swash_angle: ArrayLike,
                               ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """:func:`port_displacements` of a machine: its scale k (:func:`displacement_scale`) and its
    wrap angles, at ``swash_angle`` delta [rad] (Eq. 1), [m^3/rev].

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    swash_angle
        delta, rotation of the swash plate, [rad]

    Returns
    -------
    V_A : NDArray[np.float64]
        signed displacement of port A (Eq. 1), [m^3/rev]
    V_B : NDArray[np.float64]
        signed displacement of port B (Eq. 1), [m^3/rev]
    V_T : NDArray[np.float64]
        signed displacement of port T (Eq. 1), [m^3/rev]
    """
    t = transformer
    scale = displacement_scale(t.piston_count, t.piston_diameter, t.pitch_radius, t.swash_inclination)
    return port_displacements(scale, t.wrap_angle_A, t.wrap_angle_B, t.wrap_angle_T, swash_angle)


def max_swash_angle(wrap_angle_T: ArrayLike) -> NDArray[np.float64]:
    """Largest swash angle for which port B still pumps: ``pi - alpha_T / 2``, [rad].

    At this angle ``V_B = 0`` (Eq. 1) and the load is decoupled from the rotor.

    Parameters
    ----------
    wrap_angle_T
        alpha_T, effective wrap angle of port T, [rad]

    Returns
    -------
    delta_max : NDArray[np.float64]
        largest swash angle at which port B pumps, [rad]
    """
    return np.pi - np.asarray(wrap_angle_T, dtype=float) / 2.0

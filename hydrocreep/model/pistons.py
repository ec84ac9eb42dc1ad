"""The discrete pistons: which pistons face each port at a rotor angle, and the instantaneous
port displacements they sum to (the ripple that Eq. 1's averaged displacements leave out).

N pistons of area ``pi d^2/4`` sit on the pitch radius R at the angles ``theta_i = phi + 2 pi i/N``
of the rotor angle phi; the swash plate, inclined by gamma and turned by delta, moves each as
``x = R tan(gamma) cos(theta - delta)``. While a piston faces a port it exchanges ``A dx/dphi``
with it. Port sectors, angles from the centre of port A (as Eq. 1 places them): A centred on 0,
B centred on ``pi - alpha_T/2``, T on ``pi + alpha_B/2``.

SI throughout: angles [rad], lengths [m], areas [m^2], displacements per radian [m^3/rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.model.design import Transformer, scalar

__all__ = ["PistonLayout", "PistonLayouts", "piston_displacements", "piston_layout", "piston_layouts"]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class PistonLayout:
    """Geometry for the discrete-piston model of one design: N pistons of area pi d^2/4 on
    radius R, the ports' wrap angles and the swash angle (SI scalars)."""

    pistons: int
    piston_area: float            # pi d^2 / 4 [m^2]
    stroke_radius: float          # R tan(gamma) [m]
    wrap_angle_A: float
    wrap_angle_B: float
    wrap_angle_T: float
    swash_angle: float


@dataclass(frozen=True)
class PistonLayouts:
    """:class:`PistonLayout` of many points at once: each field an array of the points (they
    broadcast against the rotor angles given to :func:`piston_displacements`)."""

    pistons: NDArray[Any]
    piston_area: FloatArray
    stroke_radius: FloatArray
    wrap_angle_A: FloatArray
    wrap_angle_B: FloatArray
    wrap_angle_T: FloatArray
    swash_angle: FloatArray

    def expanded(self, axes: int) -> PistonLayouts:
        """The layouts with ``axes`` trailing axes of length 1, to broadcast against rotor angles
        of shape ``(points, ...)`` with that many axes after the points'.

        Parameters
        ----------
        axes
            number of trailing axes to add, [-]

        Returns
        -------
        layouts : PistonLayouts
            the same layouts, each field of shape (points, 1, ..., 1)
        """
        return PistonLayouts(*(np.reshape(value, np.shape(value) + (1,) * axes) for value in (
            self.pistons, self.piston_area, self.stroke_radius, self.wrap_angle_A, self.wrap_angle_B,
            self.wrap_angle_T, self.swash_angle)))


def piston_layout(transformer: Transformer, swash_angle: float) -> PistonLayout:
    """The piston layout of a design (a :class:`~hydrocreep.model.design.Transformer`, SI scalars).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI scalars)
    swash_angle
        delta, [rad]

    Returns
    -------
    layout : PistonLayout
        the geometry of its pistons, SI
    """
    t = transformer
    return PistonLayout(int(scalar(t.piston_count)), math.pi * scalar(t.piston_diameter) ** 2 / 4,
                        scalar(t.pitch_radius) * math.tan(scalar(t.swash_inclination)),
                        scalar(t.wrap_angle_A), scalar(t.wrap_angle_B), scalar(t.wrap_angle_T), float(swash_angle))



def piston_layouts(transformer: Any, swash_angle: ArrayLike) -> PistonLayouts:
    """The piston layouts of many points: a :class:`~hydrocreep.model.design.Transformer` whose
    fields are arrays of the points (or scalars), and their swash angles [rad]; every field an
    array of the points' shape.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields scalars or arrays of the points)
    swash_angle
        delta of each point, [rad]

    Returns
    -------
    layouts : PistonLayouts
        the geometry of each point's pistons, SI, each field of the points' shape
    """
    t = transformer
    delta = np.asarray(swash_angle, dtype=float)

    def field(value: ArrayLike) -> FloatArray:
        return np.broadcast_to(np.asarray(value, dtype=float), delta.shape).copy()

    diameter = np.asarray(t.piston_diameter, dtype=float)
    stroke = np.asarray(t.pitch_radius, dtype=float) * np.tan(np.asarray(t.swash_inclination, dtype=float))
    return PistonLayouts(field(t.piston_count), field(math.pi * diameter * diameter / 4), field(stroke),
                         field(t.wrap_angle_A), field(t.wrap_angle_B), field(t.wrap_angle_T), field(delta))


def piston_displacements(layout: PistonLayout | PistonLayouts, rotor_angle: ArrayLike,
                         facing_at: ArrayLike | None = None) -> tuple[FloatArray, FloatArray]:
    """Instantaneous displacement per radian of ports A and B, ``(D_A, D_B)`` [m^3/rad].

    Each piston at angle ``theta = phi + 2 pi i/N`` moves as ``x = R tan(gamma) cos(theta - delta)``;
    while it faces a port it exchanges ``A dx/dphi`` with it. Signs are those of Eq. 1's V_A and
    -V_B, so both are positive on average, and their means over a revolution are exactly
    ``|V_A|/2pi`` and ``|V_B|/2pi``.

    ``facing_at`` [rad] (the rotor angle itself by default) is the rotor angle at which it is
    decided which pistons face each port: with it held, each displacement is that set's
    ``p sin(phi) + q cos(phi)`` continued over every phi (``q`` at phi = 0, ``p`` at pi/2).
    With :class:`PistonLayouts` the layouts broadcast against the angles, and a point's
    pistons beyond its own count are left out.

    Parameters
    ----------
    layout
        PistonLayout or PistonLayouts, the pistons' geometry (SI)
    rotor_angle
        phi, [rad]
    facing_at
        rotor angle that decides which pistons face each port, [rad]; None for ``rotor_angle``

    Returns
    -------
    D_A : FloatArray
        displacement per radian of port A, [m^3/rad]; of the broadcast shape
    D_B : FloatArray
        displacement per radian of port B, [m^3/rad]; of the broadcast shape
    """
    L = layout
    count = np.asarray(L.pistons)
    index = np.arange(int(np.max(count)) if count.size else 0)
    phi = np.asarray(rotor_angle, dtype=float)[..., None]
    spacing = TWO_PI * index / count[..., None]
    theta = phi + spacing
    held = theta if facing_at is None else np.asarray(facing_at, dtype=float)[..., None] + spacing
    delta = np.asarray(L.swash_angle)[..., None]
    rate = -np.asarray(L.piston_area)[..., None] * np.asarray(L.stroke_radius)[..., None] * np.sin(theta - delta)
    # angle measured from the centre of port A into [-pi, pi)
    relative = np.mod(held + math.pi, TWO_PI) - math.pi
    in_A = np.abs(relative) < np.asarray(L.wrap_angle_A)[..., None] / 2
    centre_B = math.pi - np.asarray(L.wrap_angle_T)[..., None] / 2
    in_B = np.abs(np.mod(held - centre_B + math.pi, TWO_PI) - math.pi) < np.asarray(L.wrap_angle_B)[..., None] / 2
    if not count.ndim:
        return np.sum(rate * in_A, axis=-1), -np.sum(rate * in_B, axis=-1)
    # many layouts: a point with fewer pistons has none beyond its count, and the sum runs in
    # the pistons' order (a running sum), so that the zeros past a point's own count leave it
    # bit for bit as it is in a batch of its own
    present = index < count[..., None]
    return (np.cumsum(rate * (in_A & present), axis=-1)[..., -1],
            -np.cumsum(rate * (in_B & present), axis=-1)[..., -1])

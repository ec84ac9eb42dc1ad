"""A transformer design and its operating points, in SI units, as plain data.

These are what the solver works on; the spec layer (:mod:`hydrocreep.specfile`) builds them from
YAML with units. Every field may be a scalar or a numpy array: arrays broadcast against each
other, so a sweep over a design parameter is a design whose field is an array.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["Fluid", "OperatingConditions", "Transformer", "field_names", "joined", "point_of", "rows_of", "scalar"]

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

_Item = TypeVar("_Item", bound="DataclassInstance")


@dataclass(frozen=True)
class Transformer:
    """Geometry, inertia, volume and friction of a swash-plate hydraulic transformer.

    Attributes
    ----------
    piston_count
        N, [-]
    piston_diameter
        d, [m]
    pitch_radius
        R, radius of the piston pitch circle (Eq. 1), [m]
    swash_inclination
        gamma, [rad]
    wrap_angle_A, wrap_angle_B, wrap_angle_T
        effective port wrap angles, [rad]
    rotor_inertia
        J, [kg*m^2]
    fluid_volume
        V0, oil volume between transformer and load (Eq. 10), [m^3]
    static_friction_torque
        T_s, breakaway friction, [N*m]
    viscous_loss
        C_d, viscous friction torque loss coefficient (Eq. 5), [-]
    mechanical_loss
        C_f, mechanical friction torque loss coefficient (Eq. 4), [-]
    leakage_coefficient
        C_s, laminar leakage coefficient (Eq. 8), [-]
    coulomb_friction_torque
        T_c, [N*m]; ``None`` (or NaN entries) to take Eq. 4 at the
        start state
    """

    piston_count: ArrayLike
    piston_diameter: ArrayLike
    pitch_radius: ArrayLike
    swash_inclination: ArrayLike
    wrap_angle_A: ArrayLike
    wrap_angle_B: ArrayLike
    wrap_angle_T: ArrayLike
    rotor_inertia: ArrayLike
    fluid_volume: ArrayLike
    static_friction_torque: ArrayLike
    viscous_loss: ArrayLike
    mechanical_loss: ArrayLike
    leakage_coefficient: ArrayLike
    coulomb_friction_torque: ArrayLike | None = None


@dataclass(frozen=True)
class Fluid:
    """Hydraulic oil.

    Attributes
    ----------
    viscosity
        mu, dynamic viscosity, [Pa*s]
    compressibility
        beta, the inverse of the bulk modulus, [1/Pa]
    """

    viscosity: ArrayLike
    compressibility: ArrayLike


@dataclass(frozen=True)
class OperatingConditions:
    """The inputs stepped on at start-up (Sec. II.E): swash angle, supply pressure, load flow.

    Attributes
    ----------
    swash_angle
        delta, swash-plate rotation (control angle), [rad]
    supply_pressure
        P_A, [Pa]
    load_flow
        Q_B, flow delivered to the load at port B, [m^3/s]
    tank_pressure
        P_T, the back (charge) pressure at port T, [Pa], on the scale of the other
        pressures (on which the oil cavitates at 0); the engines work in pressures relative to
        it (:mod:`hydrocreep.model.back_pressure`)
    """

    swash_angle: ArrayLike
    supply_pressure: ArrayLike
    load_flow: ArrayLike
    tank_pressure: ArrayLike = 0.0


_FIELD_NAMES: dict[type, tuple[str, ...]] = {}


def field_names(cls: type) -> tuple[str, ...]:
    """The field names of a dataclass, once per class (``dataclasses.fields`` filters them anew
    at every call, which slicing per-point results for 1,000 designs paid for thousands of times).

    Parameters
    ----------
    cls
        a dataclass

    Returns
    -------
    names : tuple[str, ...]
        its field names, in declaration order
    """
    names = _FIELD_NAMES.get(cls)
    if names is None:
        names = _FIELD_NAMES[cls] = tuple(f.name for f in dataclasses.fields(cls))
    return names


def scalar(value: ArrayLike) -> float:
    """A field of one operating point (a scalar or a one-element array) as a float, SI.

    Parameters
    ----------
    value
        the field, SI

    Returns
    -------
    float : float
        its one value, SI
    """
    return float(np.asarray(value, dtype=float))


def point_of(item: _Item, index: int) -> _Item:
    """Point ``index`` of an input whose fields hold one value per point, as floats; a field
    given once (a scalar or a one-element array) is every point's, and ``None`` stays ``None``.

    Parameters
    ----------
    item
        Transformer, Fluid or OperatingConditions (any dataclass of the solver's inputs), SI
    index
        the point, numbered from 0

    Returns
    -------
    item : _Item
        of the type of ``item``, its fields floats (or None), SI
    """
    def value(field: Any) -> Any:
        if field is None:
            return None
        flat = np.asarray(field, dtype=float).ravel()
        return float(flat[index if flat.size > 1 else 0])

    return dataclasses.replace(item, **{name: value(getattr(item, name))
                                        for name in field_names(type(item))})


def rows_of(item: _Item, rows: Any) -> _Item:
    """The points ``rows`` (an index array) of an input whose array fields hold one value per
    point; scalar fields and ``None`` are every point's and stay as they are.

    Parameters
    ----------
    item
        Transformer, Fluid or OperatingConditions (any dataclass of the solver's inputs), SI
    rows
        index array (or mask) of the points kept

    Returns
    -------
    item : _Item
        of the type of ``item``, its array fields those of the points ``rows``, SI
    """
    def value(field: Any) -> Any:
        return np.asarray(field)[rows] if field is not None and np.ndim(field) else field

    return dataclasses.replace(item, **{name: value(getattr(item, name))
                                        for name in field_names(type(item))})


def joined(items: Sequence[_Item], sizes: Sequence[int] | None = None) -> _Item:
    """Inputs of several groups of points (one dataclass type; each field an array of its group's
    size in ``sizes``, or one value for all of it; one point each without ``sizes``) as one input
    of all their points, in the groups' order. A field left out (None) is NaN, as the Coulomb
    torque of Eq. 4 is computed where NaN.

    Parameters
    ----------
    items
        inputs of one dataclass type (Transformer, Fluid or OperatingConditions), SI
    sizes
        number of points of each group, [-]; None for one point each

    Returns
    -------
    item : _Item
        of the type of the ``items``, each field an array of all the points, shape (sum(sizes),), SI
    """
    counts = [1] * len(items) if sizes is None else list(sizes)
    kind = type(items[0])

    def column(name: str) -> np.ndarray:
        values = [getattr(item, name) for item in items]
        if all(value is None or type(value) in (int, float) for value in values):
            # the common case, one number a group: one array (a broadcast per group and field
            # cost 6 % of judging 1,000 specs)
            return np.repeat(np.array([np.nan if value is None else value for value in values], dtype=float), counts)
        return np.concatenate([np.broadcast_to(np.asarray(np.nan if value is None else value, dtype=float), (count,))
                               for value, count in zip(values, counts)])

    return kind(**{name: column(name) for name in field_names(kind)})

"""The oil's viscosity and density against temperature: the Walther relation of ASTM D341, the
ISO VG grade and viscosity index of ISO 3448 / ASTM D2270, and a linear thermal expansion.

ASTM D341 (since 2009) writes the Walther relation for a kinematic viscosity ``nu`` in mm^2/s
and a temperature ``T`` in kelvin as

    log10(log10(Z)) = A - B log10(T),    Z = nu + 0.7 + exp(-1.47 - 1.84 nu - 0.51 nu^2)

and its inverse ``nu = (Z - 0.7) - exp(-0.7487 - 3.295 (Z-0.7) + 0.6119 (Z-0.7)^2 - 0.3193 (Z-0.7)^3)``.
Above 2 mm^2/s the exponential terms are below 1e-3 mm^2/s and the relation is the classic
``log log (nu + 0.7)``; they extend it down to about 0.2 mm^2/s. Two datasheet points fix A and B.

Every function takes SI (m^2/s, K, kg/m^3) and broadcasts over arrays. The derivation is in
docs/derivations.md, section 10.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["STANDARD_DENSITY_TEMPERATURE", "WaltherOil", "kinematic_viscosity_100", "viscosity_index", "walther_oil"]

FloatArray = NDArray[np.float64]

_MM2 = 1e-6  # m^2/s per mm^2/s
#: The temperature datasheets give the density at (ISO 12185: 15 degC), [K].
STANDARD_DENSITY_TEMPERATURE = 288.15
_T40, _T100 = 313.15, 373.15


def _z(nu_mm2: ArrayLike) -> FloatArray:
    nu = np.asarray(nu_mm2, dtype=float)
    return cast(FloatArray, nu + 0.7 + np.exp(-1.47 - 1.84 * nu - 0.51 * nu * nu))


def _nu_from_z(z: ArrayLike) -> FloatArray:
    w = np.asarray(z, dtype=float) - 0.7
    return w - np.exp(-0.7487 - 3.295 * w + 0.6119 * w * w - 0.3193 * w * w * w)


@dataclass(frozen=True)
class WaltherOil:
    """An oil's viscosity-temperature line (ASTM D341) and its density.

    Attributes
    ----------
    A, B
        the Walther constants, for nu in mm^2/s and T in K, [-]
    density
        rho at ``density_temperature``, [kg/m^3]
    density_temperature
        [K]
    thermal_expansion
        volumetric expansion coefficient alpha, [1/K]; 0 keeps the density as
        given at every temperature
    """

    A: float
    B: float
    density: float
    density_temperature: float = STANDARD_DENSITY_TEMPERATURE
    thermal_expansion: float = 0.0

    def kinematic_viscosity(self, temperature: ArrayLike) -> FloatArray:
        """nu(T), [m^2/s].

        Parameters
        ----------
        temperature
            T, [K]

        Returns
        -------
        nu : FloatArray
            kinematic viscosity, [m^2/s]; of the shape of ``temperature``
        """
        log_t = np.log10(np.asarray(temperature, dtype=float))
        return _nu_from_z(10.0 ** (10.0 ** (self.A - self.B * log_t))) * _MM2

    def density_at(self, temperature: ArrayLike) -> FloatArray:
        """rho(T) = rho_ref / (1 + alpha (T - T_ref)), [kg/m^3] (the mass of a volume that
        expands by alpha per kelvin).

        Parameters
        ----------
        temperature
            T, [K]

        Returns
        -------
        rho : FloatArray
            density, [kg/m^3]; of the shape of ``temperature``
        """
        return self.density / (1.0 + self.thermal_expansion * (np.asarray(temperature, dtype=float)
                                                               - self.density_temperature))

    def dynamic_viscosity(self, temperature: ArrayLike) -> FloatArray:
        """mu(T) = rho(T) nu(T), [Pa*s].

        Parameters
        ----------
        temperature
            T, [K]

        Returns
        -------
        mu : FloatArray
            dynamic viscosity, [Pa*s]; of the shape of ``temperature``
        """
        return self.density_at(temperature) * self.kinematic_viscosity(temperature)


def walther_oil(points: dict[float, float], density: float, density_temperature: float = STANDARD_DENSITY_TEMPERATURE,
                thermal_expansion: float = 0.0) -> WaltherOil:
    """The Walther line through two (temperature [K], kinematic viscosity [m^2/s]) points.

    Parameters
    ----------
    points
        temperature [K] -> kinematic viscosity [m^2/s], two points
    density
        rho_ref, density at ``density_temperature``, [kg/m^3]
    density_temperature
        T_ref, [K]
    thermal_expansion
        alpha, volumetric thermal expansion coefficient, [1/K]

    Returns
    -------
    oil : WaltherOil
        the oil's viscosity and density lines

    Examples
    --------
    >>> oil = walther_oil({313.15: 46e-6, 373.15: 6.8e-6}, 870.0)
    >>> round(float(oil.kinematic_viscosity(313.15)) * 1e6, 9), round(float(oil.kinematic_viscosity(373.15)) * 1e6, 9)
    (46.0, 6.8)
    """
    if len(points) != 2:
        raise ValueError("the Walther line takes exactly two (temperature, viscosity) points")
    (t1, nu1), (t2, nu2) = sorted(points.items())
    y1, y2 = (float(np.log10(np.log10(_z(nu / _MM2)))) for nu in (nu1, nu2))
    B = (y1 - y2) / (math.log10(t2) - math.log10(t1))
    return WaltherOil(y1 + B * math.log10(t1), B, density, density_temperature, thermal_expansion)


def viscosity_index(nu_40: float, nu_100: float) -> float:
    """The viscosity index of ASTM D2270 / ISO 2909 (unrounded) from the kinematic viscosities
    at 40 and 100 degC [m^2/s]; its L and H values are the standard's table, as the ``chemicals``
    library holds it (the optional extra ``hydrocreep[oil]``).

    Parameters
    ----------
    nu_40, nu_100
        kinematic viscosities at 40 and 100 degC, [m^2/s]

    Returns
    -------
    VI : float
        viscosity index, [-]
    """
    from chemicals.viscosity import viscosity_index as astm_d2270

    value = astm_d2270(nu_40, nu_100)
    if value is None:
        raise ValueError("the viscosity index is defined for a viscosity at 100 degC of at least 2 mm^2/s")
    return float(value)


def kinematic_viscosity_100(iso_vg: float, index: float) -> float:
    """The kinematic viscosity at 100 degC [m^2/s] of an oil whose viscosity at 40 degC is its
    ISO VG grade (ISO 3448: the grade is the midpoint viscosity at 40 degC, in mm^2/s) and whose
    viscosity index is ``index``: the root of VI(nu_40, nu_100) = index by Brent's method (at a
    fixed nu_40 the index rises with nu_100: the flatter the line, the higher the index).

    Parameters
    ----------
    iso_vg
        ISO VG grade, the kinematic viscosity at 40 degC in mm^2/s, [-]
    index
        VI, viscosity index, [-]

    Returns
    -------
    nu_100 : float
        kinematic viscosity at 100 degC, [m^2/s]
    """
    from scipy.optimize import brentq

    nu_40 = iso_vg * _MM2
    low, high = 2.0 * _MM2, nu_40 * (1 - 1e-9)

    def excess(nu_100: float) -> float:
        return viscosity_index(nu_40, nu_100) - index

    if excess(low) > 0.0 or excess(high) < 0.0:
        raise ValueError(f"no oil of ISO VG {iso_vg:g} has a viscosity index of {index:g}")
    try:
        return float(brentq(excess, low, high, xtol=1e-15, rtol=1e-13))
    except (RuntimeError, ArithmeticError):  # no convergence, or the index overflows on the way
        raise ValueError(f"no viscosity at 100 degC gives an oil of ISO VG {iso_vg:g} a viscosity index of "
                         f"{index:g} (the ASTM D2270 relation cannot be solved there)") from None

"""The stated uncertainty of a steady-state map's readings (``fit-map --uncertainty``): each
measured quantity's standard uncertainty (one sigma), a fraction of the reading and an absolute
part added in quadrature, which weighs the map's rows in the fit (:mod:`hydrocreep.studies.map_fit`).

A module of its own so that the command line states the default without importing the fit.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError

__all__ = ["DEFAULT_UNCERTAINTY", "Uncertainty", "parse_uncertainty"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Uncertainty:
    """The standard uncertainty (one sigma) of each measured quantity of a map: a fraction of
    the reading (``relative``) and an absolute part (SI), added in quadrature."""

    relative: dict[str, float] = field(default_factory=dict)
    absolute: dict[str, float] = field(default_factory=dict)

    def sigma(self, quantity: str, reading: FloatArray) -> FloatArray:
        """The uncertainty of ``reading`` (SI) of ``quantity`` (``pressure``, ``speed``, ``flow``).

        Parameters
        ----------
        quantity
            ``pressure``, ``speed`` or ``flow``
        reading
            the readings, SI ([Pa], [rad/s], [m^3/s])

        Returns
        -------
        sigma : FloatArray
            each reading's standard uncertainty, in its unit, of the shape of ``reading``
        """
        return np.hypot(self.relative.get(quantity, 0.0) * np.abs(reading), self.absolute.get(quantity, 0.0))


#: The measured quantities whose uncertainty weighs the rows, by their dimension.
_UNCERTAIN = {"pressure": "pressure", "speed": "angular speed", "flow": "volume flow"}
#: The uncertainty taken when none is stated (a test bench of flow meters good to 2 %, an
#: encoder to 1 %, pressure transducers to 1 % of the reading); the report says it.
DEFAULT_UNCERTAINTY = "flow=2%,speed=1%,pressure=1%"
_ENTRY = re.compile(r"^\s*(?P<name>[a-z_]+)\s*=\s*(?P<value>.+?)\s*$")


def parse_uncertainty(text: str) -> Uncertainty:
    """``flow=2%,speed=1%,pressure=0.05 MPa``: each quantity's uncertainty, a percentage of the
    reading or a value with its unit. Raises :class:`InputError` naming the entry.

    Parameters
    ----------
    text
        the entries, ``flow=2%,speed=1%,pressure=0.05 MPa``

    Returns
    -------
    uncertainty : Uncertainty
        each quantity's relative [-] and absolute (SI) uncertainty
    """
    from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity

    relative: dict[str, float] = {}
    absolute: dict[str, float] = {}
    for entry in text.split(","):
        match = _ENTRY.match(entry)
        if match is None or match.group("name") not in _UNCERTAIN:
            raise InputError(f"--uncertainty: {entry.strip()[:40]!r} is not QUANTITY=VALUE with a quantity of "
                             f"{', '.join(_UNCERTAIN)} (such as {DEFAULT_UNCERTAINTY})")
        name, value = match.group("name"), match.group("value")
        if name in relative or name in absolute:
            raise InputError(f"--uncertainty: {name} is given twice")
        try:
            if value.endswith("%"):
                relative[name] = float(value[:-1]) / 100.0
                if not (math.isfinite(relative[name]) and relative[name] >= 0.0):
                    raise ValueError
            else:
                absolute[name] = parse_quantity(value, DIMENSIONS[_UNCERTAIN[name]])
                if absolute[name] < 0.0:
                    raise ValueError
        except (ValueError, UnitError) as error:
            detail = f": {error}" if isinstance(error, UnitError) else ""
            raise InputError(f"--uncertainty: {name}={value[:30]} is not a percentage (2%) or a value with its unit "
                             f"of {DIMENSIONS[_UNCERTAIN[name]].article}{detail}") from None
    return Uncertainty(relative, absolute)

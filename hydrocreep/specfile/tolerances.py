"""Tolerances of a design: a distribution of each uncertain spec field around its nominal value.

A tolerance is written in the spec's ``tolerances:`` section under the field's dotted path (the
paths ``sweep`` takes, and ``temperature`` for the oil temperature of every operating point):

- ``normal``: ``sigma``, absolute (with the field's unit) or relative (``10 %``);
- ``uniform``: ``half_width``, absolute or relative, about the nominal value;
- ``lognormal``: ``factor`` f > 1, the median at the nominal value and ln X of standard
  deviation ln f (a factor 2 puts 68 % of units between half and twice the nominal value).

Each is truncated to the field's valid range (``truncate: true``, the default: every field a
tolerance can take must be positive or at least non-negative, and some have an upper bound);
truncation is exact (the inverse CDF of the truncated law), so a sample never falls outside
and never needs to be drawn again. ``truncate: false`` leaves the law whole; a sample outside
the range is then an input error.

A sample is drawn from a uniform number u in (0, 1) by the law's inverse CDF, so the same u
(random, Sobol or Latin hypercube) give the same values whatever the sampler's batching
(docs/derivations.md, section 10).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrocreep.errors import InputError
from hydrocreep.model.parameters import BY_PATH, CONDITIONS, TEMPERATURE
from hydrocreep.specfile.numbers import DECIMAL

__all__ = ["CONDITIONS", "TEMPERATURE", "TOLERABLE", "DrawError", "Tolerance", "tolerance_from_spec"]

FloatArray = NDArray[np.float64]


#: Why a temperature takes no relative width: it would be a fraction of the absolute temperature.
_RELATIVE_TEMPERATURE = ("a relative width on the temperature would be a fraction of the absolute temperature "
                         "(10 % at 40 degC is +/- 31 K); give it as a temperature difference, such as '5 K'")

_PERCENT = re.compile(rf"^\s*(?P<number>[-+]?{DECIMAL})\s*%\s*$")

#: The paths a tolerance may be given on (an operating point's fields also under
#: ``operating_points.<name>``), from the one declaration of each quantity.
TOLERABLE: tuple[str, ...] = tuple(path for path, q in BY_PATH.items() if "tolerance" in q.roles)


class DrawError(InputError):
    """A tolerance that cannot be drawn from, found while drawing (draws outside the field's
    range, a nominal value a relative width cannot scale, draws that overflow the model).
    ``path`` is the tolerance's, or None for the tolerances as a whole; the study that draws
    says where it stands in the spec."""

    def __init__(self, path: str | None, message: str) -> None:
        super().__init__(path, message)  # both in args: the error crosses to a cluster's workers and back
        self.path = path
        self.message = message

    def __str__(self) -> str:
        return self.message if self.path is None else f"tolerances.{self.path}: {self.message}"

    @property
    def where(self) -> tuple[str, ...]:
        """The field of the spec it concerns: ``('tolerances', path)`` or ``('tolerances',)``."""
        return ("tolerances",) if self.path is None else ("tolerances", self.path)


@dataclass(frozen=True)
class Tolerance:
    """One field's distribution: ``kind`` normal, uniform or lognormal; ``width`` the sigma,
    half width (SI, or a fraction of the nominal value when ``relative``) or the lognormal
    factor; truncated to ``(low, high)`` when ``truncate``."""

    path: str
    kind: str
    width: float
    relative: bool
    truncate: bool
    low: float
    high: float

    @property
    def name(self) -> str:
        """The path without ``operating_points.`` (one name for one field)."""
        return self.path.removeprefix("operating_points.")

    @property
    def condition(self) -> bool:
        """Whether the field is an operating point's (its value differs from point to point)."""
        return self.name in CONDITIONS

    def scale(self, nominal: float) -> float:
        """The law's absolute width about ``nominal`` (SI), or ln f for a lognormal.

        Parameters
        ----------
        nominal
            the field's nominal value, SI

        Returns
        -------
        scale : float
            the absolute width, SI; ln f, [-], for a lognormal
        """
        if self.kind == "lognormal":
            return math.log(self.width)
        return abs(nominal) * self.width if self.relative else self.width

    def values(self, u: ArrayLike, nominal: float) -> FloatArray:
        """The values at the uniform numbers ``u`` in (0, 1): the (truncated) inverse CDF.

        Parameters
        ----------
        u
            uniform numbers in (0, 1), [-]
        nominal
            the field's nominal value, SI

        Returns
        -------
        values : FloatArray
            the field's values, SI; of the shape of ``u``
        """
        from scipy.special import ndtr, ndtri

        u = np.asarray(u, dtype=float)
        s = self.scale(nominal)
        if self.kind == "uniform":
            low, high = nominal - s, nominal + s
            if self.truncate:
                low, high = max(low, self.low), min(high, self.high)
            return low + u * (high - low)
        # normal in X, or in ln X for a lognormal
        centre = math.log(nominal) if self.kind == "lognormal" else nominal
        if self.truncate:
            def standard(x: float) -> float:
                if self.kind == "lognormal":
                    x = math.log(x) if x > 0 else -math.inf
                return (x - centre) / s
            p_low, p_high = float(ndtr(standard(self.low))), float(ndtr(standard(self.high)))
            u = p_low + u * (p_high - p_low)
        z = centre + s * ndtri(u)
        return cast(FloatArray, np.exp(z) if self.kind == "lognormal" else z)

    def check_nominal(self, nominal: float) -> None:
        """A relative width or a lognormal needs a nominal value away from 0; a truncated law
        needs its nominal value inside the range.

        Parameters
        ----------
        nominal
            the field's nominal value, SI
        """
        if (self.relative or self.kind == "lognormal") and not nominal > 0:
            raise DrawError(self.path, f"a relative width or a lognormal needs a positive nominal value; the "
                                       f"spec's is {nominal:g}")


def _width(path: str, key: str, raw: Any) -> tuple[float, bool]:
    """A width as (SI value, relative): ``10 %`` or a value with the field's unit."""
    from hydrocreep.specfile.units import DIMENSIONS, UnitError, parse_quantity

    name = path.removeprefix("operating_points.")
    percent = _PERCENT.match(raw) if isinstance(raw, str) else None
    if percent is not None:
        if name == TEMPERATURE:
            raise InputError(_RELATIVE_TEMPERATURE)
        value = float(percent.group("number")) / 100.0
        if not value > 0:
            raise InputError(f"{key} must be positive, got {raw!r}")
        return value, True
    dimension = "temperature difference" if name == TEMPERATURE else BY_PATH[path].dimension
    if dimension is None:  # a plain number
        if isinstance(raw, bool) or not isinstance(raw, (int, float)) or not math.isfinite(raw):
            raise InputError(f"{key}: expected a number (this field has no unit) or a percentage, got {raw!r}")
        value = float(raw)
    else:
        try:
            value = parse_quantity(raw, DIMENSIONS[dimension])
        except UnitError as error:
            raise InputError(f"{key}: {error} (or a percentage such as '10 %')") from None
    if not value > 0:
        raise InputError(f"{key} must be positive, got {raw!r}")
    return value, False


def tolerance_from_spec(path: str, spec: Mapping[str, Any]) -> Tolerance:
    """The :class:`Tolerance` of one entry of the spec's ``tolerances:`` (its keys as written),
    or an InputError naming what is wrong.

    Parameters
    ----------
    path
        the field's dotted path
    spec
        the entry's keys and values, as written

    Returns
    -------
    tolerance : Tolerance
        the field's distribution, SI
    """
    if path not in TOLERABLE:
        import difflib

        hint = difflib.get_close_matches(path, TOLERABLE, n=1, cutoff=0.5)
        suggestion = f"; did you mean {hint[0]!r}?" if hint else ""
        known = ", ".join(p for p in TOLERABLE if not p.startswith("operating_points."))
        raise InputError(f"no tolerance can be given on {path!r}{suggestion} (known: {known})")
    kind = spec.get("distribution")
    widths = {"normal": "sigma", "uniform": "half_width", "lognormal": "factor"}
    if kind not in widths:
        raise InputError(f"distribution is one of normal, uniform, lognormal; got {kind!r}")
    key = widths[kind]
    extra = sorted(set(spec) - {"distribution", "truncate", key})
    if extra:
        raise InputError(f"a {kind} tolerance takes {key!r}, not {extra[0]!r}")
    if key not in spec:
        raise InputError(f"a {kind} tolerance needs {key!r}")
    raw = spec[key]
    if kind == "lognormal" and path.removeprefix("operating_points.") == TEMPERATURE:
        raise InputError(_RELATIVE_TEMPERATURE.replace("a relative width", "a lognormal law"))
    if kind == "lognormal":
        if isinstance(raw, bool) or not isinstance(raw, (int, float)) or not math.isfinite(raw) or not raw > 1:
            raise InputError(f"factor is a number above 1 (the spread of ln X is ln factor), got {raw!r}")
        width, relative = float(raw), True
    else:
        width, relative = _width(path, key, raw)
    truncate = spec.get("truncate", True)
    if not isinstance(truncate, bool):
        raise InputError(f"truncate is true or false, got {truncate!r}")
    low, high = BY_PATH[path].low, BY_PATH[path].high
    return Tolerance(path, kind, width, relative, truncate, low, high)

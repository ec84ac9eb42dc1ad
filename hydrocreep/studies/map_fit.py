"""The loss coefficients C_s, C_d and C_f fitted to steady-state maps (``hydrocreep fit-map``).

At a steady state the rotor neither accelerates nor compresses oil, so each row of a map
(:mod:`hydrocreep.studies.steady_map`) gives two balances that are linear in the coefficients:

- the torque balance (Eq. 11-12 with omega' = 0, the friction of Eq. 4 and Eq. 5)
  ``(a P_A - b P_B)/2pi = C_f (a P_A + b P_B)/2pi + C_d mu omega (a + b)/2pi``, for C_d and C_f;
- the flow balance (Eq. 10 with dP_B/dt = 0, the leakage of Eq. 8)
  ``omega b/2pi - Q_B = C_s b P_B/(2pi mu)``, for C_s.

``a``, ``b`` are the port displacements of Eq. 1 at the row's swash angle, ``mu`` the spec's
oil at the row's temperature (one viscosity, or its viscosity-temperature law: maps at two
temperatures are fitted jointly through it). Being linear, the balances are solved by
weighted linear least squares, bounded (``scipy.optimize.lsq_linear``, its exact active-set
method): no start value and no local minimum. Each row is weighted by its measurement
uncertainty carried through its two balances (the effective variance: the 2x2 covariance of
the two residuals of a row from the uncertainty of P_A, P_B, omega and Q_B, which share P_B
and omega, whitened by its Cholesky factor). That covariance depends on the coefficients
(through the terms they multiply), so the fit is repeated with the weights of the last
coefficients until they settle.

The uncertainty is the stated one, not estimated from the scatter: the standard errors are
``(A^T A)^-1`` of the whitened balances, and the **reduced chi-square** of the residual says
whether the map is described within it (above :data:`~hydrocreep.studies.fit.MAX_REDUCED_CHI_SQUARE`
it is not, and the standard errors are not to be trusted). A coefficient that ends at a bound
(C_s or C_d at 0, C_f at 0 or 0.999) has no standard error.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.errors import InputError
from hydrocreep.specfile.problems import SpecError, SpecProblem
from hydrocreep.studies.fit import ALIASES, MAX_REDUCED_CHI_SQUARE
from hydrocreep.studies.reading_uncertainty import DEFAULT_UNCERTAINTY, Uncertainty, parse_uncertainty
from hydrocreep.studies.steady_map import SteadyMap

__all__ = ["DEFAULT_UNCERTAINTY", "MAP_PARAMETERS", "MapFit", "MapSummary", "Uncertainty", "fit_map", "fit_maps", "map_fitted_spec_text",
           "map_parameter_path", "parse_uncertainty", "viscosities"]

FloatArray = NDArray[np.float64]

LEAKAGE = "transformer.loss_coefficients.leakage"
VISCOUS = "transformer.loss_coefficients.viscous"
MECHANICAL = "transformer.loss_coefficients.mechanical"
#: What a steady map identifies, in the order the fit reports them.
MAP_PARAMETERS = (LEAKAGE, VISCOUS, MECHANICAL)
#: The bounds of each coefficient in the fit (C_f below 1: Eq. 12 would drive the rotor backwards).
_BOUNDS = {LEAKAGE: (0.0, math.inf), VISCOUS: (0.0, math.inf), MECHANICAL: (0.0, 0.999)}
#: Re-weightings at most, and the relative change of the coefficients at which they have settled.
_ITERATIONS, _SETTLED = 50, 1e-12


@dataclass(frozen=True)
class MapSummary:
    """One map file in the fit: its rows, the day it was measured, its oil temperatures [K], and
    port B's leakage as the map's flows give it (Eq. 7 minus the measured Q_B) beside Eq. 8's at
    the fitted C_s, and the flow Q_A - Q_B - Q_T that no port accounts for (NaN unless both
    were measured), each the mean over the rows [m^3/s]."""

    file: str
    rows: int
    date: str | None
    temperatures: list[float]
    measured_leakage: float
    model_leakage: float
    unaccounted_flow: float


@dataclass(frozen=True)
class MapFit:
    """Fitted coefficients with their standard errors and correlations, and how well the
    balances are met (the shape of :class:`~hydrocreep.studies.fit.FitResult`)."""

    parameters: list[str]
    initial: list[float]
    values: list[float]
    stderr: list[float]
    units: list[str]
    correlation: FloatArray
    at_bound: list[bool]
    identifiable: list[str]
    not_identifiable: list[str]
    singular_values: list[float]
    maps: list[MapSummary]
    balances: int               # the equations fitted (two per row, or one when only C_s or only C_d, C_f is)
    chi_square: float           # of the whitened residual
    reduced_chi_square: float   # chi-square / (balances - coefficients); NaN with no degree of freedom
    flow_rms: float             # RMS residual of the flow balances, [m^3/s] (NaN where not fitted)
    torque_rms: float           # RMS residual of the torque balances, [N*m] (NaN where not fitted)
    uncertainty: Uncertainty
    method: str = "weighted linear least squares (scipy.optimize.lsq_linear, bounded)"

    @property
    def degrees_of_freedom(self) -> int:
        """The fit's degrees of freedom: the balances' rows less the coefficients fitted, [-]."""
        return self.balances - len(self.parameters)

    @property
    def describes_map(self) -> bool:
        """Whether the residual is within :data:`MAX_REDUCED_CHI_SQUARE` of the stated uncertainty."""
        return not self.reduced_chi_square > MAX_REDUCED_CHI_SQUARE


@dataclass(frozen=True)
class _Rows:
    """Every row of the maps, SI, with the port displacements [m^3/rev] and viscosity [Pa*s]."""

    a: FloatArray
    b: FloatArray
    mu: FloatArray
    P_A: FloatArray
    P_B: FloatArray
    omega: FloatArray
    Q_B: FloatArray


def map_parameter_path(name: str) -> str:
    """The spec path of a coefficient a map identifies, named by path or by the paper's symbol.

    Parameters
    ----------
    name
        a spec path or the paper's symbol (``C_s``, ``C_d``, ``C_f``)

    Returns
    -------
    path : str
        the dotted spec path
    """
    path = ALIASES.get(name.strip(), name.strip())
    if path not in MAP_PARAMETERS:
        raise InputError(f"{name.strip()!r}: a steady map identifies C_s, C_d and C_f "
                         f"({', '.join(MAP_PARAMETERS)}); fit the others to a start-up with hydrocreep fit")
    return path


def fit_maps(spec: Any, maps: Sequence[SteadyMap], parameters: Sequence[str] = ("C_s", "C_d", "C_f"),
             uncertainty: Uncertainty | None = None, progress: Callable[[int, int], None] | None = None) -> MapFit:
    """Fit ``parameters`` (a subset of C_s, C_d, C_f, by symbol or spec path) of ``spec`` (what
    :func:`hydrocreep.specfile.coercion.as_design_spec` takes) to the steady states of ``maps``
    jointly, each row weighted by ``uncertainty`` (default :data:`DEFAULT_UNCERTAINTY`).
    ``progress(done, total)`` is told each re-weighted solve, of the most there can be (the
    total falls to the solves made once the coefficients settle).

    Parameters
    ----------
    spec
        the spec, anything :func:`hydrocreep.specfile.coercion.as_design_spec` takes
    maps
        the steady-state maps
    parameters
        the coefficients to fit, by symbol or spec path
    uncertainty
        Uncertainty, the readings' standard uncertainty; None: :data:`DEFAULT_UNCERTAINTY`
    progress
        ``progress(done, total)``, told each re-weighted solve, or None

    Returns
    -------
    fit : MapFit
        the coefficients [-] with their standard errors and correlations
    """
    from hydrocreep.specfile.coercion import as_design_spec

    spec = as_design_spec(spec)
    paths = [map_parameter_path(name) for name in parameters if name.strip()]
    if not paths:
        raise InputError("name the coefficients to fit: C_s, C_d, C_f (comma-separated)")
    if len(set(paths)) != len(paths):
        raise InputError("a coefficient is named twice")
    if not maps:
        raise InputError("no map to fit to")
    paths = [path for path in MAP_PARAMETERS if path in paths]
    known = uncertainty if uncertainty is not None else parse_uncertainty(DEFAULT_UNCERTAINTY)
    rows = _rows_of(spec, maps)
    transformer = spec.transformer_design()
    initial = {LEAKAGE: float(transformer.leakage_coefficient), VISCOUS: float(transformer.viscous_loss),
               MECHANICAL: float(transformer.mechanical_loss)}
    values, result, system = _solve(rows, paths, initial, known, progress)
    return _result(rows, maps, paths, initial, values, result, system, known)


def _rows_of(spec: Any, maps: Sequence[SteadyMap]) -> _Rows:
    """The rows of every map with their displacements (Eq. 1) and viscosities, each row checked
    against the model's domain (a refused row is named by its file and line)."""
    from hydrocreep.model import geometry

    t = spec.transformer_design()
    parts = []
    for steady in maps:
        _check_swash(t, steady)
        mu = viscosities(spec, steady)
        V_A, V_B, _ = geometry.machine_port_displacements(t, steady.swash_angle)
        parts.append((np.abs(V_A), np.abs(V_B), mu, steady.supply_pressure, steady.load_pressure, steady.speed,
                      steady.load_flow))
    return _Rows(*(np.concatenate([np.broadcast_to(part[k], parts[n][0].shape) for n, part in enumerate(parts)])
                   for k in range(7)))


def _located(steady: SteadyMap, row: int, message: str) -> SpecError:
    return SpecError([SpecProblem(steady.file, int(steady.lines[row]), "", message)])


def _check_swash(transformer: Any, steady: SteadyMap) -> None:
    """Refuse a row whose swash angle lies outside ``0 < delta < pi - alpha_T/2`` (Eq. 1)."""
    from hydrocreep.model.geometry import max_swash_angle

    limit = float(max_swash_angle(transformer.wrap_angle_T))
    outside = np.nonzero(~((steady.swash_angle > 0.0) & (steady.swash_angle < limit)))[0]
    if outside.size:
        raise _located(steady, int(outside[0]), f"swash_angle: the model needs 0 < delta < {math.degrees(limit):.6g} deg "
                       "(180 deg - alpha_T/2), where port B still pumps (Eq. 1)")


def viscosities(spec: Any, steady: SteadyMap) -> FloatArray:
    """mu [Pa*s] of each row: the spec's one viscosity (then the map may give no temperature,
    which would be silently ignored), or its viscosity law at the row's temperature, which
    must lie in the range the law is taken to hold in.

    Parameters
    ----------
    spec
        the spec, anything :func:`hydrocreep.specfile.coercion.as_design_spec` takes
    steady
        SteadyMap, the map

    Returns
    -------
    mu : FloatArray
        each row's viscosity, [Pa*s], shape (rows,)
    """
    from hydrocreep.model.parameters import BY_PATH, TEMPERATURE

    if not spec.fluid.temperature_dependent:
        if steady.temperature is not None:
            raise SpecError([SpecProblem(steady.file, steady.header_line, "",
                                         "temperature: the spec gives one viscosity (fluid.viscosity), so the rows' "
                                         "temperatures would be ignored; give the oil's viscosity law "
                                         "(fluid.kinematic_viscosity) or leave the column out")])
        return np.full(steady.rows, float(spec.fluid.viscosity))
    if steady.temperature is None:
        raise SpecError([SpecProblem(steady.file, None, "", "no temperature column: the spec's oil follows its "
                                     "temperature (fluid.kinematic_viscosity), so each row needs 'temperature [degC]'")])
    quantity = BY_PATH[TEMPERATURE]
    outside = np.nonzero(~quantity.contains(steady.temperature))[0]
    if outside.size:
        row = int(outside[0])
        raise _located(steady, row, f"temperature {steady.temperature[row] - 273.15:.6g} degC is outside the range the "
                       f"viscosity law holds in ({quantity.interval_text()})")
    return np.asarray(spec.fluid.viscosity_at(steady.temperature), dtype=float)


def _terms(rows: _Rows) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The balances' terms with unit coefficients: the flow balance's left side (Eq. 7 minus the
    measured Q_B, [m^3/s]) and its C_s term (Eq. 8); the torque balance's left side (the port
    torques, [N*m]) and its C_d (Eq. 5) and C_f (Eq. 4) terms."""
    from hydrocreep.model import dynamics

    r = rows
    return (dynamics.theoretical_flow(r.b, r.omega) - r.Q_B, dynamics.leakage_flow(r.b, r.P_B, r.mu, 1.0),
            dynamics.driving_torque(r.a, r.b, r.P_A, r.P_B), dynamics.viscous_friction_torque(r.a, r.b, r.omega, r.mu, 1.0),
            dynamics.coulomb_friction_torque(r.a, r.b, r.P_A, r.P_B, 1.0))


def _covariance(rows: _Rows, theta: dict[str, float], uncertainty: Uncertainty) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per row, the variances of the flow and the torque balance's residuals and their
    covariance, from the uncertainty of (P_A, P_B, omega, Q_B) carried by the residuals'
    derivatives (which the torque's Coulomb and viscous terms and the leakage make depend on
    the coefficients ``theta``)."""
    from hydrocreep.model import dynamics

    r = rows
    C_s, C_d, C_f = theta[LEAKAGE], theta[VISCOUS], theta[MECHANICAL]
    sigma = np.stack([uncertainty.sigma("pressure", r.P_A), uncertainty.sigma("pressure", r.P_B),
                      uncertainty.sigma("speed", r.omega), uncertainty.sigma("flow", r.Q_B)])
    zero = np.zeros_like(r.a)
    flow = np.stack([zero, -dynamics.leakage_flow(r.b, 1.0, r.mu, C_s), dynamics.theoretical_flow(r.b, 1.0), zero - 1.0])
    torque = np.stack([dynamics.driving_torque(r.a, 0.0, 1.0 - C_f, 0.0), dynamics.driving_torque(0.0, r.b, 0.0, 1.0 + C_f),
                       -dynamics.viscous_friction_torque(r.a, r.b, 1.0, r.mu, C_d), zero])
    variance = sigma**2
    return (np.sum(flow**2 * variance, axis=0), np.sum(torque**2 * variance, axis=0),
            np.sum(flow * torque * variance, axis=0))


def _whitened(rows: _Rows, paths: Sequence[str], theta: dict[str, float],
              uncertainty: Uncertainty) -> tuple[FloatArray, FloatArray]:
    """``(A, y)``: the balances the fitted coefficients enter, whitened by the Cholesky factor
    of each row's covariance, so that ``|A x - y|^2`` is the chi-square; the coefficients held
    at the spec's value moved to ``y``. Columns in the order of ``paths``."""
    y_Q, x_s, y_T, x_d, x_f = _terms(rows)
    zero = np.zeros_like(y_Q)
    flow_rows = np.stack([x_s, zero, zero], axis=1)
    torque_rows = np.stack([zero, x_d, x_f], axis=1)
    v_Q, v_T, c = _covariance(rows, theta, uncertainty)
    use_flow, use_torque = LEAKAGE in paths, bool({VISCOUS, MECHANICAL} & set(paths))
    for used, variance, name in ((use_flow, v_Q, "flow or speed"), (use_torque, v_T, "pressure or speed")):
        if used and not np.all(variance > 0.0):
            raise InputError(f"--uncertainty: with no uncertainty of {name} a balance would weigh infinitely; "
                             "state one")
    parts_A, parts_y = [], []
    if use_flow:
        L11 = np.sqrt(v_Q)
        parts_A.append(flow_rows / L11[:, None])
        parts_y.append(y_Q / L11)
    if use_torque:
        if use_flow:  # the second row of L^-1 for L = [[L11, 0], [L21, L22]]
            L21 = c / L11
            L22 = np.sqrt(v_T - L21**2)
            parts_A.append((torque_rows - (L21 / L11)[:, None] * flow_rows) / L22[:, None])
            parts_y.append((y_T - L21 / L11 * y_Q) / L22)
        else:
            parts_A.append(torque_rows / np.sqrt(v_T)[:, None])
            parts_y.append(y_T / np.sqrt(v_T))
    A_all, y = np.concatenate(parts_A), np.concatenate(parts_y)
    columns = [MAP_PARAMETERS.index(path) for path in paths]
    held = [k for k in range(3) if k not in columns]
    y = y - A_all[:, held] @ np.array([theta[MAP_PARAMETERS[k]] for k in held])
    return A_all[:, columns], y


def _solve(rows: _Rows, paths: Sequence[str], initial: dict[str, float], uncertainty: Uncertainty,
           progress: Callable[[int, int], None] | None = None,
           ) -> tuple[dict[str, float], Any, tuple[FloatArray, FloatArray, FloatArray]]:
    """The coefficients (all three, the unfitted at the spec's value), the last bounded solve
    and its whitened system ``(A, y, column scales)``, re-weighted until the coefficients
    settle (a relative change below 1e-12; at most 50 times)."""
    from scipy.optimize import lsq_linear

    theta = dict(initial)
    low = np.array([_BOUNDS[path][0] for path in paths])
    high = np.array([_BOUNDS[path][1] for path in paths])
    for solved in range(1, _ITERATIONS + 1):
        A, y = _whitened(rows, paths, theta, uncertainty)
        if y.size < len(paths):
            raise InputError(f"{y.size} balance(s) of {rows.a.size} row(s) for {len(paths)} coefficients: the maps "
                             "need more steady states than coefficients (two balances per row, one with C_s alone "
                             "or C_d, C_f alone)")
        scale = np.linalg.norm(A, axis=0)
        empty = [path for path, norm in zip(paths, scale) if not norm > 0.0]
        if empty:
            raise InputError(f"{empty[0]}: no row of the maps involves it (its term is 0 in every balance: "
                             "no load pressure for C_s, no speed for C_d, no pressure for C_f)")
        result = lsq_linear(A / scale, y, bounds=(low * scale, high * scale), method="bvls", tol=1e-14)
        fitted = result.x / scale
        previous = np.array([theta[path] for path in paths])
        theta.update(zip(paths, (float(v) for v in fitted)))
        settled = bool(np.all(np.abs(fitted - previous) <= _SETTLED * np.maximum(np.abs(fitted), np.abs(previous))))
        if progress is not None:
            progress(solved, solved if settled else _ITERATIONS)
        if settled:
            break
    A, y = _whitened(rows, paths, theta, uncertainty)
    return theta, result, (A, y, np.linalg.norm(A, axis=0))


def _result(rows: _Rows, maps: Sequence[SteadyMap], paths: list[str], initial: dict[str, float],
            theta: dict[str, float], solved: Any, system: tuple[FloatArray, FloatArray, FloatArray],
            uncertainty: Uncertainty) -> MapFit:
    """The fit's uncertainty, identifiability and residuals at the settled coefficients."""
    from hydrocreep.studies.fit import identifiability

    A, y, scale = system
    values = np.array([theta[path] for path in paths])
    covariance = np.linalg.pinv((A / scale).T @ (A / scale)) / np.outer(scale, scale)
    spread = np.sqrt(np.clip(np.diag(covariance), 0.0, None))
    span = np.array([_BOUNDS[path][1] - _BOUNDS[path][0] if math.isfinite(_BOUNDS[path][1]) else max(abs(v), 1e-300)
                     for path, v in zip(paths, values)])
    low = np.array([_BOUNDS[path][0] for path in paths])
    high = np.array([_BOUNDS[path][1] for path in paths])
    at_bound = (solved.active_mask != 0) | (np.abs(values - low) <= 1e-9 * span) | (np.abs(high - values) <= 1e-9 * span)
    with np.errstate(divide="ignore", invalid="ignore"):
        correlation = covariance / np.outer(spread, spread)
    correlation = np.where(np.isfinite(correlation), correlation, 0.0)
    magnitude = np.where(values > 0.0, values, [initial[path] or 1.0 for path in paths])
    relative = A * magnitude  # d residual / d ln(coefficient)
    singular = np.linalg.svd(relative, compute_uv=False)
    _, _, vt = np.linalg.svd(relative, full_matrices=False)
    identifiable, not_identifiable = identifiability(singular, vt, 1.0, spread / magnitude, at_bound, paths)
    residual = A @ values - y
    chi_square = float(residual @ residual)
    freedom = y.size - len(paths)
    y_Q, x_s, y_T, x_d, x_f = _terms(rows)
    flow = y_Q - theta[LEAKAGE] * x_s
    torque = y_T - theta[VISCOUS] * x_d - theta[MECHANICAL] * x_f
    used_flow, used_torque = LEAKAGE in paths, bool({VISCOUS, MECHANICAL} & set(paths))
    return MapFit(
        paths, [initial[path] for path in paths], values.tolist(),
        np.where(at_bound, np.nan, spread).tolist(), ["1"] * len(paths), correlation, [bool(b) for b in at_bound],
        identifiable, not_identifiable, singular.tolist(), _summaries(maps, y_Q, theta[LEAKAGE] * x_s), int(y.size),
        chi_square, chi_square / freedom if freedom > 0 else math.nan,
        float(np.sqrt(np.mean(flow**2))) if used_flow else math.nan,
        float(np.sqrt(np.mean(torque**2))) if used_torque else math.nan, uncertainty)


def _summaries(maps: Sequence[SteadyMap], measured: FloatArray, model: FloatArray) -> list[MapSummary]:
    """Each map's :class:`MapSummary` from its slice of the rows' leakages [m^3/s]."""
    found, start = [], 0
    for steady in maps:
        part = slice(start, start + steady.rows)
        start += steady.rows
        unaccounted = (float(np.mean(steady.supply_flow - steady.load_flow - steady.tank_flow))
                       if steady.supply_flow is not None and steady.tank_flow is not None else math.nan)
        temperatures = [] if steady.temperature is None else sorted({round(float(t), 2) for t in steady.temperature})
        found.append(MapSummary(steady.file, steady.rows, steady.date, temperatures, float(np.mean(measured[part])),
                                float(np.mean(model[part])), unaccounted))
    return found


def map_fitted_spec_text(text: str, result: MapFit, date: str) -> str:
    """The spec's text with each fitted coefficient in place of the old one, commented with its
    provenance: the maps (and the day each was measured, where it says), the day of the fit, the
    standard error and the reduced chi-square (:mod:`hydrocreep.specfile.rewrite`).

    Parameters
    ----------
    text
        the spec's text
    result
        MapFit, the fitted coefficients, [-]
    date
        the day of the fit (ISO), named in the comment

    Returns
    -------
    text : str
        the spec's text with the fitted coefficients
    """
    import os

    from hydrocreep.specfile.rewrite import Replacement, replace_values

    sources = ", ".join(os.path.basename(m.file) + (f" (measured {m.date})" if m.date else "") for m in result.maps)
    replacements = {}
    for path, value, error in zip(result.parameters, result.values, result.stderr):
        shown = "at a bound" if not math.isfinite(error) else f"{error:.2g}"
        note = (f"fitted to the steady map {sources} on {date}, standard error {shown}, reduced chi-square "
                f"{result.reduced_chi_square:.3g}")
        replacements[path] = Replacement(float(f"{value:.6g}"), note)
    return replace_values(text, replacements)


def fit_map(spec: Any, maps: Any, parameters: str | Sequence[str] = "C_s,C_d,C_f",
            uncertainty: str | Uncertainty = DEFAULT_UNCERTAINTY,
            progress: Callable[[int, int], None] | None = None) -> MapFit:
    """Fit ``parameters`` (``"C_s,C_d,C_f"`` or a list of symbols or dotted paths) of ``spec`` (a
    path, a spec, a mapping, as :func:`hydrocreep.judge` takes) to steady-state maps, as
    ``hydrocreep fit-map`` does. ``maps`` is a CSV path, a map already read
    (:func:`hydrocreep.studies.steady_map.read_map`) or a list of them; ``uncertainty`` the
    readings' standard uncertainty, as ``--uncertainty`` takes it or an :class:`Uncertainty`;
    ``progress(done, total)`` is told each re-weighted solve, as :func:`fit_maps` tells it.

    Parameters
    ----------
    spec
        the spec, a path, a spec or a mapping, as :func:`hydrocreep.judge` takes
    maps
        a CSV path, a map already read or a list of them
    parameters
        ``"C_s,C_d,C_f"`` or a list of symbols or dotted paths
    uncertainty
        the readings' standard uncertainty, as ``--uncertainty`` takes it, or an Uncertainty
    progress
        ``progress(done, total)``, told each re-weighted solve, or None

    Returns
    -------
    fit : MapFit
        the coefficients [-] with their standard errors and correlations

    Examples
    --------
    >>> import hydrocreep
    >>> hydrocreep.fit_map("configs/prototype.yaml", "docs/rig/prototype-map-synthetic.csv")  # doctest: +SKIP
    """
    import os

    from hydrocreep.errors import ArgumentError
    from hydrocreep.model.arguments import callable_or_none
    from hydrocreep.studies.steady_map import read_map

    callable_or_none("progress", progress)
    listed = [maps] if isinstance(maps, (str, os.PathLike, SteadyMap)) else maps
    if not isinstance(listed, Sequence) or isinstance(listed, (str, bytes)):
        raise ArgumentError("maps", f"expected a CSV path, a map or a list of them, got {maps!r:.80}")
    read = [m if isinstance(m, SteadyMap) else read_map(m) for m in listed]
    if isinstance(parameters, str):
        names = parameters.split(",")
    elif isinstance(parameters, Sequence) and all(isinstance(name, str) for name in parameters):
        names = list(parameters)
    else:
        raise ArgumentError("parameters", f"expected 'C_s,C_d' or a list of names, got {parameters!r:.80}")
    if not isinstance(uncertainty, (str, Uncertainty)):
        raise ArgumentError("uncertainty", f"expected 'flow=2%,speed=1%,pressure=1%' or an Uncertainty, got "
                                           f"{uncertainty!r:.80}")
    stated = parse_uncertainty(uncertainty) if isinstance(uncertainty, str) else uncertainty
    return fit_maps(spec, read, names, stated, progress)

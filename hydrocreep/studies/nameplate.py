"""Nameplate rating (Sec. IV.E): the lowest stable speed and flow over a range of operation.

The lowest stable speed ``omega_L`` (Eq. 35) and flow ``Q_BL`` (Eq. 36, corrected) depend on
the swash angle and the supply pressure, not on the load flow. A nameplate must state the worst
(largest) of each over the rated ranges. :func:`nameplate_rating` finds them on a grid and then
zooms in on the worst cell until the cell is far smaller than the range, so the value reported
is an actual evaluation within a tiny distance of the true maximum (the tests compare it with a
dense brute-force grid). Points where the rotor never breaks away are no part of the maximum;
they are reported per swash angle.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.model import dynamics, geometry
from hydrocreep.model.assessment import CreepAssessment, assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from hydrocreep.model.modes import Sampler

if TYPE_CHECKING:
    from hydrocreep.specfile.models import DesignSpec

__all__ = [
    "ConfidenceRating",
    "Rating",
    "RatingRanges",
    "RatingRow",
    "breakaway_supply_pressure",
    "confidence_rating",
    "nameplate_rating",
    "rating_ranges",
]

FloatArray = NDArray[np.float64]

@dataclass(frozen=True)
class RatingRanges:
    """The ranges a nameplate rates, SI: ``(min, max)`` of P_A [Pa] and of delta [rad];
    ``from_points`` when they were taken from the operating points (the spec has no
    ``rating:`` and not both ranges were given)."""

    supply_pressure: tuple[float, float]
    swash_angle: tuple[float, float]
    from_points: bool
    #: ``(min, max)`` of the oil temperature [K], with a viscosity-temperature fluid
    temperature: tuple[float, float] | None = None


def rating_ranges(
    spec: DesignSpec, supply_pressure: tuple[float, float] | None = None,
    swash_angle: tuple[float, float] | None = None, temperature: tuple[float, float] | None = None,
) -> RatingRanges:
    """The ranges to rate: those given, else the spec's ``rating:``, else the span of its
    operating points (the temperature too, with a viscosity-temperature fluid). Raises :class:`~hydrocreep.errors.InputError` for a swash range that
    reaches 180 deg - alpha_T/2, where port B stops pumping."""
    from hydrocreep.errors import InputError
    from hydrocreep.specfile.loader import distinct_degrees

    points = spec.operating_points
    if any(p.tank_pressure for p in points):
        raise InputError("operating_points[].tank_pressure: the nameplate rates its ranges with the tank at 0 "
                         "(rating: holds no back pressure yet), so a spec with a tank pressure is not rated")
    if spec.rating is not None:
        default_P, default_delta = spec.rating.supply_pressure, spec.rating.swash_angle
    else:
        default_P = (min(p.supply_pressure for p in points), max(p.supply_pressure for p in points))
        default_delta = (min(p.swash_angle for p in points), max(p.swash_angle for p in points))
    P = supply_pressure if supply_pressure is not None else default_P
    delta = swash_angle if swash_angle is not None else default_delta
    limit = float(geometry.max_swash_angle(spec.transformer.port_wrap_angles.T))
    if delta[1] >= limit:
        shown, bound = distinct_degrees(delta[1], limit)
        raise InputError(f"the swash-angle range reaches {shown}; it must stay below {bound} "
                         "(180 deg - alpha_T/2), where port B stops pumping")
    from_points = spec.rating is None and (supply_pressure is None or swash_angle is None)
    T: tuple[float, float] | None = None
    temperatures = spec.temperatures()
    if temperatures is not None:
        rated = spec.rating.temperature if spec.rating is not None else None
        T = temperature or rated or (float(temperatures.min()), float(temperatures.max()))
    elif temperature is not None:
        raise InputError("a temperature range needs a fluid whose viscosity follows temperature "
                         "(fluid.kinematic_viscosity)")
    return RatingRanges((float(P[0]), float(P[1])), (float(delta[0]), float(delta[1])), from_points,
                        None if T is None else (float(T[0]), float(T[1])))


# Grid of the first pass, and of each zoom (points per axis); zooms stop once the cell is below
# _CELL_TOLERANCE of the range, where the smooth omega_L and Q_BL change by far less than 0.1%.
_FIRST_GRID = (121, 61)
_ZOOM_GRID = 11
_CELL_TOLERANCE = 1e-9
_MAX_ZOOMS = 60
# The search starts this far (relative) above the breakaway pressure, where P_B0 > 0.
_ABOVE_BREAKAWAY = 1e-12


@dataclass(frozen=True)
class RatingRow:
    """The rating at one swash angle: worst values over the supply-pressure range.

    ``breakaway_pressure`` is the supply pressure above which the rotor breaks away at this
    angle, ``2 pi T_s / |V_A|``; ``breaks_away`` says whether any pressure of the range does.
    Speeds [rad/s], flows [m^3/s], pressures [Pa], angles [rad].
    """

    swash_angle: float
    damping_ratio: float
    natural_frequency: float
    lowest_stable_speed: float
    lowest_stable_flow: float
    worst_speed_pressure: float
    worst_flow_pressure: float
    breakaway_pressure: float
    breaks_away: bool


@dataclass(frozen=True)
class Rating:
    """The nameplate: worst lowest stable speed and flow over the ranges, and where they occur.

    ``lowest_stable_speed`` / ``lowest_stable_flow`` are NaN when the rotor breaks away nowhere
    in the range. A negative ``lowest_stable_flow`` means any load flow is stable there (the
    leakage alone keeps the rotor above ``omega_L``).
    """

    supply_pressure_range: tuple[float, float]
    swash_angle_range: tuple[float, float]
    lowest_stable_speed: float
    speed_at: tuple[float, float]
    lowest_stable_flow: float
    flow_at: tuple[float, float]
    rows: list[RatingRow]
    #: Swash angles [rad] and the supply pressure [Pa] each needs to break away, densely over
    #: the rated angles: where it exceeds the highest rated pressure the rotor never starts.
    breakaway_curve: tuple[FloatArray, FloatArray] = (np.empty(0), np.empty(0))
    #: with a viscosity-temperature fluid: the rated oil temperatures [K], and the temperature of
    #: the worst speed and of the worst flow (the rows are at the latter)
    temperature_range: tuple[float, float] | None = None
    speed_temperature: float | None = None
    flow_temperature: float | None = None
    #: with ``--confidence``: the plate that fraction of the units built meets
    confidence: Any = None
    #: for a spec: each operating point's step-down floor (:class:`hydrocreep.engines.load_changes.PointFloors`)
    step_down: Any = None
    #: for a spec: the oil's viscosity where the lowest stable flow is worst [Pa*s], and the load's type
    flow_viscosity: float = float("nan")
    load_type: str = ""
    #: for a spec with a flow load: running smoothly, the lowest steady flow whose speed ripple
    #: stays within ``rating.max_speed_ripple`` (:class:`hydrocreep.engines.smoothness.SmoothRunning`)
    smooth: Any = None


def breakaway_supply_pressure(transformer: Transformer, swash_angle: FloatArray) -> FloatArray:
    """Supply pressure at which the resting rotor breaks away, ``2 pi T_s / |V_A|`` [Pa]."""
    t = transformer
    scale = geometry.displacement_scale(t.piston_count, t.piston_diameter, t.pitch_radius, t.swash_inclination)
    V_A, _, _ = geometry.port_displacements(scale, t.wrap_angle_A, t.wrap_angle_B, t.wrap_angle_T, swash_angle)
    return dynamics.breakaway_supply_pressure(np.abs(V_A), t.static_friction_torque)


def _evaluate(transformer: Transformer, fluid: Fluid, swash_angle: float | FloatArray,
              supply_pressure: float | FloatArray) -> CreepAssessment:
    # omega_L and Q_BL do not depend on the load flow; any value will do
    return assess_points(transformer, fluid, OperatingConditions(swash_angle, supply_pressure, 0.0))


def _grid(low: float, high: float, count: int) -> FloatArray:
    return np.linspace(low, high, count) if high > low else np.array([low])


def _maximise(
    function: Callable[[FloatArray, FloatArray], FloatArray],
    x_range: tuple[float, float], y_range: tuple[float, float], first: tuple[int, int],
) -> tuple[float, float, float]:
    """Largest finite value of ``function(x, y)`` over the box, and where: a grid, then zooms
    around the best cell (a box of +-1 cell, clipped to the range). NaN if nowhere finite."""
    (x0, x1), (y0, y1) = x_range, y_range
    xs, ys = _grid(x0, x1, first[0]), _grid(y0, y1, first[1])
    best = (-np.inf, np.nan, np.nan)
    for _ in range(_MAX_ZOOMS):
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        values = function(X, Y)
        finite = np.isfinite(values)
        if not finite.any():
            break
        flat = int(np.argmax(np.where(finite, values, -np.inf)))
        i, j = np.unravel_index(flat, values.shape)
        if values[i, j] > best[0]:
            best = (float(values[i, j]), float(X[i, j]), float(Y[i, j]))
        dx = xs[1] - xs[0] if len(xs) > 1 else 0.0
        dy = ys[1] - ys[0] if len(ys) > 1 else 0.0
        if dx <= _CELL_TOLERANCE * max(x1 - x0, 1e-300) and dy <= _CELL_TOLERANCE * max(y1 - y0, 1e-300):
            break
        cx, cy = best[1], best[2]
        xs = _grid(max(x0, cx - dx), min(x1, cx + dx), _ZOOM_GRID) if dx else xs
        ys = _grid(max(y0, cy - dy), min(y1, cy + dy), _ZOOM_GRID) if dy else ys
    return best if np.isfinite(best[0]) else (np.nan, np.nan, np.nan)


#: Rows of the per-angle table of a nameplate (``nameplate --rows``).
MIN_ROWS, MAX_ROWS = 2, 500


def _checked_ranges(*ranges: Any) -> list[tuple[float, float] | None]:
    """:func:`nameplate_rating`'s ranges (P_A [Pa], delta [rad], the temperature [K]), each
    None or two positive quantities in order, each an SI number, a text with its unit or a pint
    quantity (:mod:`hydrocreep.specfile.argument_units`, :func:`hydrocreep.model.arguments.number_range`)."""
    from hydrocreep.model.arguments import number_range
    from hydrocreep.specfile.argument_units import si_range

    names = (("supply_pressure_range", "Pa", "pressure"), ("swash_angle_range", "rad", "angle"),
             ("temperature_range", "K", "temperature"))
    return [number_range(name, si_range(name, value, dimension), low=0.0, low_included=False, none=True, unit=unit)
            for (name, unit, dimension), value in zip(names, ranges)]


def nameplate_rating(
    design: Any, fluid: Fluid | None = None, *,
    supply_pressure_range: tuple[float, float] | None = None, swash_angle_range: tuple[float, float] | None = None,
    rows: int = 15, temperature_range: tuple[float, float] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Rating:
    """Worst lowest stable speed and flow over the ranges, and a row per swash angle.

    Parameters
    ----------
    design, fluid : a :class:`Transformer` and its :class:`Fluid` (SI), or a spec (anything
        :func:`hydrocreep.specfile.coercion.as_design_spec` takes, ``fluid`` then None)
    supply_pressure_range : ``(min, max)`` of P_A, [Pa] (equal for a single pressure); default
        for a spec: its ``rating:``, else the span of its points
    swash_angle_range : ``(min, max)`` of delta, [rad]; default as for the pressure
    temperature_range : ``(min, max)`` of the oil temperature, [K], for a spec whose fluid's
        viscosity follows temperature: the plate is the worst over it too
    rows : number of evenly spaced swash angles in the per-angle table (0: none)
    progress : ``progress(done, total)``, told of each condition of the running-smoothness
        rating (the longest part of a spec's plate), the last call with ``done == total``

    Each range's ends may be SI numbers, texts with their unit as the spec writes them
    (``("8 MPa", "21 MPa")``) or pint quantities.

    Returns
    -------
    Rating
        The worst lowest stable speed [rad/s] and flow [m^3/s] over the ranges (Eq. 36, Sec.
        IV.E), where they occur, and the per-angle rows.
    """
    supply_pressure_range, swash_angle_range, temperature_range = _checked_ranges(
        supply_pressure_range, swash_angle_range, temperature_range)
    if not isinstance(rows, int) or isinstance(rows, bool) or not (rows == 0 or MIN_ROWS <= rows <= MAX_ROWS):
        from hydrocreep.errors import ArgumentError

        raise ArgumentError("rows", f"the per-angle table takes {MIN_ROWS} to {MAX_ROWS} rows (or 0: no table), "
                                    f"not {rows!r}")
    from hydrocreep.model.arguments import callable_or_none

    callable_or_none("progress", progress)
    if isinstance(design, Transformer):
        if fluid is None or supply_pressure_range is None or swash_angle_range is None:
            from hydrocreep.errors import InputError

            raise InputError("a Transformer needs its Fluid and both ranges")
        transformer = design
    else:
        from hydrocreep.engines.load_changes import point_floors
        from hydrocreep.specfile.coercion import as_design_spec

        spec = as_design_spec(design)
        ranges = rating_ranges(spec, supply_pressure_range, swash_angle_range, temperature_range)
        transformer = spec.transformer_design()
        if ranges.temperature is not None:
            plate = _worst_over_temperature(spec, transformer, ranges, rows)
        else:
            plate = nameplate_rating(transformer, spec.fluid_properties(), supply_pressure_range=ranges.supply_pressure,
                                     swash_angle_range=ranges.swash_angle, rows=rows)
        at = plate.flow_temperature
        viscosity = float(spec.fluid.viscosity_at(at) if at is not None else np.max(spec.fluid_properties().viscosity))
        return dataclasses.replace(plate, step_down=point_floors(spec), flow_viscosity=viscosity,
                                   load_type=spec.load.type, smooth=_smooth_running(spec, transformer, ranges, progress))

    P_min, P_max = supply_pressure_range

    def feasible_pressure(delta: FloatArray, t: FloatArray) -> FloatArray:
        """The rotor breaks away only above 2 pi T_s/|V_A|, a curve across the (delta, P_A)
        box. Searching in t in [0, 1] along the part of [P_min, P_max] above that curve keeps
        the region of search a rectangle, so zooms work up to its edge; NaN where no pressure
        of the range breaks away."""
        low = np.maximum(P_min, breakaway_supply_pressure(transformer, delta) * (1.0 + _ABOVE_BREAKAWAY))
        return np.where(low < P_max, low + t * (P_max - low), np.where(low == P_max, P_max, np.nan))

    def quantity(name: str) -> Callable[[FloatArray, FloatArray], FloatArray]:
        def evaluate(delta: FloatArray, t: FloatArray) -> FloatArray:
            P_A = feasible_pressure(delta, t)
            values = getattr(_evaluate(transformer, fluid, delta, np.nan_to_num(P_A, nan=P_max)), name)
            return np.where(np.isnan(P_A), np.nan, values)
        return evaluate

    def worst(name: str, angles: tuple[float, float], first: tuple[int, int]) -> tuple[float, float, float]:
        value, delta, t = _maximise(quantity(name), angles, (0.0, 1.0), first)
        if not np.isfinite(value):
            return value, np.nan, np.nan
        P_A = float(feasible_pressure(np.asarray(delta), np.asarray(t)))
        return _at_range_ends((value, delta, P_A), t, angles, supply_pressure_range, feasible_pressure,
                              lambda d, P: float(getattr(_evaluate(transformer, fluid, d, P), name)))

    speed, speed_delta, speed_P = worst("lowest_stable_speed", swash_angle_range, _FIRST_GRID)
    flow, flow_delta, flow_P = worst("lowest_stable_flow", swash_angle_range, _FIRST_GRID)
    table = []
    dense = _grid(*swash_angle_range, 401)
    angles = _grid(*swash_angle_range, rows)
    for delta, P_break in zip(angles, breakaway_supply_pressure(transformer, angles)):
        fixed = (float(delta), float(delta))
        row_speed, _, row_speed_P = worst("lowest_stable_speed", fixed, (1, _FIRST_GRID[0]))
        row_flow, _, row_flow_P = worst("lowest_stable_flow", fixed, (1, _FIRST_GRID[0]))
        at_delta = _evaluate(transformer, fluid, delta, P_max)
        table.append(RatingRow(
            swash_angle=float(delta),
            damping_ratio=float(at_delta.damping_ratio),
            natural_frequency=float(at_delta.natural_frequency),
            lowest_stable_speed=row_speed,
            lowest_stable_flow=row_flow,
            worst_speed_pressure=row_speed_P,
            worst_flow_pressure=row_flow_P,
            breakaway_pressure=float(P_break),
            breaks_away=bool(P_break < P_max),
        ))
    return Rating(
        supply_pressure_range=supply_pressure_range,
        swash_angle_range=swash_angle_range,
        lowest_stable_speed=speed,
        speed_at=(speed_delta, speed_P),
        lowest_stable_flow=flow,
        flow_at=(flow_delta, flow_P),
        rows=table,
        breakaway_curve=(dense, breakaway_supply_pressure(transformer, dense)),
    )


def _smooth_running(spec: DesignSpec, transformer: Transformer, ranges: RatingRanges,
                    progress: Callable[[int, int], None] | None = None) -> Any:
    """The running-smoothness rating (:func:`hydrocreep.engines.smoothness.smooth_running`) over the
    rated ranges of swash angle and supply pressure, at the oil of each end of a rated
    temperature range, up to the largest load flow of the points; None for a throttle load,
    whose demand is no constant flow."""
    if spec.load.type == "throttle":
        return None
    from hydrocreep.engines.smoothness import smooth_running

    flows = np.asarray(spec.load_flows(), dtype=float)
    if ranges.temperature is not None:
        viscosities = [float(spec.fluid.viscosity_at(T)) for T in ranges.temperature]
    else:
        viscosities = [float(np.max(spec.fluid_properties().viscosity))]
    limit = spec.rating.max_speed_ripple if spec.rating is not None else _default_max_speed_ripple()
    return smooth_running(transformer, float(spec.fluid.beta), viscosities, ranges.swash_angle,
                          ranges.supply_pressure, limit, float(np.max(flows[np.isfinite(flows)])), progress)


def _default_max_speed_ripple() -> float:
    """``rating.max_speed_ripple``'s default, for a spec without ``rating:``."""
    from hydrocreep.specfile.models import RatingSpec

    return float(RatingSpec.model_fields["max_speed_ripple"].default)


def _at_range_ends(
    found: tuple[float, float, float], t: float, angles: tuple[float, float], pressures: tuple[float, float],
    pressure: Callable[[FloatArray, FloatArray], FloatArray], evaluate: Callable[[float, float], float],
) -> tuple[float, float, float]:
    """The worst ``found`` = (value, swash angle, supply pressure), found at the search
    coordinate ``t`` of ``pressure(delta, t)``, moved to the ends of the rated ranges that lie
    within the search's last cell around it, where the search cannot tell them from it: a plate
    rated to 21 MPa then reads 21 MPa, not 20999999.9 Pa. The value is evaluated anew at the
    place reported (it differs from the found one by the change across a cell, 1e-9 of the
    range), and the place is kept only where the rotor breaks away."""
    _value, delta, P_A = found
    cell = _CELL_TOLERANCE * (angles[1] - angles[0])
    deltas = np.array([max(angles[0], delta - cell), min(angles[1], delta + cell)])
    ts = np.clip(np.array([t - _CELL_TOLERANCE, t + _CELL_TOLERANCE]), 0.0, 1.0)
    # where no pressure of the range breaks away (NaN), the one that would lies above the range
    reached = np.nan_to_num(pressure(deltas[:, None], ts[None, :]), nan=np.inf)
    delta = next((end for end in angles if abs(delta - end) <= cell), delta)
    P_A = next((end for end in pressures if reached.min() <= end <= reached.max()), P_A)
    if (delta, P_A) == (found[1], found[2]):
        return found
    lowest = float(pressure(np.asarray(delta), np.asarray(0.0)))  # the lowest pressure that breaks away
    moved = evaluate(delta, P_A)
    return (moved, delta, P_A) if np.isfinite(moved) and lowest <= P_A else found


# Oil temperatures of the first pass over a rated temperature range; the worst is then refined
# by Brent's bounded method between its neighbours to 0.01 K.
_TEMPERATURE_GRID = 9
_TEMPERATURE_XATOL = 0.01


def _worst_over_temperature(spec: DesignSpec, transformer: Transformer, ranges: RatingRanges, rows: int) -> Rating:
    """The rating of a viscosity-temperature oil: each of the worst speed and the worst flow is
    maximised over the temperature range as well (on a grid of temperatures, then refined), and
    the per-angle rows are those at the temperature of the worst flow."""
    import dataclasses

    from scipy.optimize import minimize_scalar

    assert ranges.temperature is not None  # a viscosity-temperature oil is rated over a temperature range
    low, high = ranges.temperature

    def rated(temperature: float, count: int) -> Rating:
        fluid = Fluid(float(spec.fluid.viscosity_at(temperature)), spec.fluid.beta)
        return nameplate_rating(transformer, fluid, supply_pressure_range=ranges.supply_pressure,
                                swash_angle_range=ranges.swash_angle, rows=count)

    def worst(name: str) -> tuple[float, Rating]:
        grid = _grid(low, high, _TEMPERATURE_GRID)
        plates = [rated(float(T), 0) for T in grid]
        values = np.array([getattr(p, name) for p in plates])
        if not np.isfinite(values).any():
            return float(grid[0]), plates[0]
        k = int(np.nanargmax(values))
        if len(grid) > 1:
            left, right = float(grid[max(k - 1, 0)]), float(grid[min(k + 1, len(grid) - 1)])
            found = minimize_scalar(lambda T: -getattr(rated(T, 0), name), bounds=(left, right), method="bounded",
                                    options={"xatol": _TEMPERATURE_XATOL})
            if -found.fun > values[k]:
                # an end of the rated range within the method's tolerance is that end, as given
                at = next((float(T) for T in (low, high) if abs(found.x - T) <= _TEMPERATURE_XATOL), float(found.x))
                return at, rated(at, 0)
        return float(grid[k]), plates[k]

    speed_T, speed_plate = worst("lowest_stable_speed")
    flow_T, _ = worst("lowest_stable_flow")
    at_flow = rated(flow_T, rows)
    return dataclasses.replace(at_flow, lowest_stable_speed=speed_plate.lowest_stable_speed,
                               speed_at=speed_plate.speed_at, temperature_range=(low, high),
                               speed_temperature=speed_T, flow_temperature=flow_T)


#: Grid of (swash angle, supply pressure[, temperature]) on which each drawn unit's own worst
#: values are sought by :func:`confidence_rating`; the nominal plate's worst points are added.
_CONFIDENCE_GRID = (21, 21, 5)


@dataclass(frozen=True)
class ConfidenceRating:
    """The plate a fraction ``confidence`` of the units built meets: the ``confidence``
    quantile, over ``samples`` units drawn from the tolerances, of each unit's worst lowest
    stable speed [rad/s] and flow [m^3/s] over the rated ranges."""

    confidence: float
    samples: int
    seed: int
    lowest_stable_speed: float
    lowest_stable_flow: float


def confidence_rating(spec: DesignSpec, nominal: Rating, ranges: RatingRanges, confidence: float,
                      samples: int, seed: int) -> ConfidenceRating:
    """The rating at a confidence level (``nameplate --confidence``): each unit drawn from the
    design's tolerances (:mod:`hydrocreep.studies.uncertainty`, the ``random`` sampler) has its worst
    lowest stable speed and flow found over the rated ranges as the plate's are (a grid, here
    with the nominal plate's worst points added, then zooms around each unit's own worst cell,
    all units at once), and the plate is their ``confidence`` quantile. Tolerances on the
    operating point (swash angle, supply pressure, load flow, temperature) have no part: the
    rated ranges span those."""
    from hydrocreep.errors import InputError
    from hydrocreep.model.parameters import SWEEPABLE, with_values
    from hydrocreep.studies.uncertainty import uniform_chunk

    if not 0.5 <= confidence < 1.0:
        raise InputError(f"--confidence is a fraction from 0.5 to below 1, such as 0.99; got {confidence:g}")
    design = [t for t in spec.tolerance_list() if not t.condition]
    if not design:
        raise InputError("--confidence needs tolerances on the design (transformer or fluid fields) in the spec")
    u = uniform_chunk(Sampler.RANDOM, seed, 0, samples, len(design))
    settings = []
    for column, tolerance in enumerate(design):
        holder: Any = spec
        for part in tolerance.path.split("."):
            holder = getattr(holder, part)
        settings.append((SWEEPABLE[tolerance.path], tolerance.values(u[:, column], float(holder))[:, None]))
    temperatures: list[float | None] = [None]
    if ranges.temperature is not None:
        temperatures = [*map(float, _grid(*ranges.temperature, _CONFIDENCE_GRID[2])),
                        *(t for t in (nominal.speed_temperature, nominal.flow_temperature) if t is not None)]
    base_transformer = spec.transformer_design()

    def units(temperature: Any) -> tuple[Transformer, Fluid]:
        if temperature is None:  # a fluid without a temperature relation: its one viscosity (validated)
            assert spec.fluid.viscosity is not None
            viscosity = spec.fluid.viscosity
        else:
            viscosity = spec.fluid.viscosity_at(temperature)
        transformer, fluid, _ = with_values((base_transformer, Fluid(viscosity, spec.fluid.beta),
                                             OperatingConditions(0.0, 0.0, 0.0)), settings)
        return transformer, fluid

    (d0, d1), (p0, p1) = ranges.swash_angle, ranges.supply_pressure
    deltas = np.append(_grid(d0, d1, _CONFIDENCE_GRID[0]), [nominal.speed_at[0], nominal.flow_at[0]])
    pressures = np.append(_grid(p0, p1, _CONFIDENCE_GRID[1]), [nominal.speed_at[1], nominal.flow_at[1]])
    D, P = (x.ravel()[None, :] for x in np.meshgrid(deltas[np.isfinite(deltas)], pressures[np.isfinite(pressures)],
                                                     indexing="ij"))
    names = ("lowest_stable_speed", "lowest_stable_flow")
    best = {name: np.full(samples, -np.inf) for name in names}
    where = {name: np.zeros((3, samples)) for name in names}  # delta, P_A, temperature of each unit's best
    for temperature in temperatures:  # one assessment a temperature gives both quantities
        judged = assess_points(*units(temperature), OperatingConditions(D, P, 0.0))
        for name in names:
            values = getattr(judged, name)
            values = np.where(np.isfinite(values), values, -np.inf)
            k = np.argmax(values, axis=1)
            value = values[np.arange(samples), k]
            better = value > best[name]
            best[name] = np.where(better, value, best[name])
            where[name][0] = np.where(better, D[0, k], where[name][0])
            where[name][1] = np.where(better, P[0, k], where[name][1])
            where[name][2] = np.where(better, np.nan if temperature is None else temperature, where[name][2])
    plates = []
    for name in names:
        if not np.isfinite(best[name]).all():
            raise InputError("some drawn units break away nowhere in the rated range; narrow the tolerances or the range")
        plates.append(_zoom_units(name, best[name], where[name], units, (d0, d1), (p0, p1),
                                  (d1 - d0) / (_CONFIDENCE_GRID[0] - 1), (p1 - p0) / (_CONFIDENCE_GRID[1] - 1)))
    # the empirical quantile, as the creep-probability study takes it (a value some unit has)
    return ConfidenceRating(confidence, samples, seed, float(np.quantile(plates[0], confidence, method="inverted_cdf")),
                            float(np.quantile(plates[1], confidence, method="inverted_cdf")))


# Zooms of each unit's worst cell: a 7 x 7 grid over +-1 cell, so each zoom shrinks the cell by 3;
# 12 zooms take a cell of 1/20 of the range to 1e-7 of it, where the smooth maximum's value is
# off by its square, far below the quantile's sampling error.
_UNIT_ZOOM_GRID = 7
_UNIT_ZOOMS = 12


def _zoom_units(name: str, best: FloatArray, where: FloatArray, units: Callable[[Any], tuple[Transformer, Fluid]],
                delta_range: tuple[float, float], pressure_range: tuple[float, float], cell_delta: float,
                cell_pressure: float) -> FloatArray:
    """Each unit's largest ``name`` around its best grid point, zooming in (delta, P_A) at its
    best temperature; every unit in one vectorised evaluation a zoom."""
    temperature = where[2][:, None] if np.isfinite(where[2]).all() else None
    transformer, fluid = units(temperature)
    steps = np.linspace(-1.0, 1.0, _UNIT_ZOOM_GRID)
    offsets_d, offsets_p = (x.ravel()[None, :] for x in np.meshgrid(steps, steps, indexing="ij"))
    centre_d, centre_p = where[0].copy(), where[1].copy()
    half_d = np.full_like(best, cell_delta) if delta_range[1] > delta_range[0] else np.zeros_like(best)
    half_p = np.full_like(best, cell_pressure) if pressure_range[1] > pressure_range[0] else np.zeros_like(best)
    for _ in range(_UNIT_ZOOMS):
        D = np.clip(centre_d[:, None] + half_d[:, None] * offsets_d, *delta_range)
        P = np.clip(centre_p[:, None] + half_p[:, None] * offsets_p, *pressure_range)
        judged = getattr(assess_points(transformer, fluid, OperatingConditions(D, P, 0.0)), name)
        values = np.where(np.isfinite(judged), judged, -np.inf)
        k = np.argmax(values, axis=1)
        rows = np.arange(best.size)
        value = values[rows, k]
        better = value > best
        best = np.where(better, value, best)
        centre_d = np.where(better, D[rows, k], centre_d)
        centre_p = np.where(better, P[rows, k], centre_p)
        half_d, half_p = half_d * (2.0 / (_UNIT_ZOOM_GRID - 1)), half_p * (2.0 / (_UNIT_ZOOM_GRID - 1))
    return best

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
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.model import dynamics, geometry
from hydrocreep.model.assessment import CreepAssessment, assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, rows_of
from hydrocreep.model.modes import DEFAULT_FIDELITY, Cavitation, Fidelity, Sampler, mode
from hydrocreep.studies.fidelities import study_fidelity

if TYPE_CHECKING:
    from hydrocreep.specfile.loader import LoadedSpec
    from hydrocreep.specfile.models import DesignSpec

__all__ = [
    "ClosedFormPlate",
    "ConfidenceRating",
    "Rating",
    "RatingRanges",
    "RatingRow",
    "breakaway_supply_pressure",
    "confidence_rating",
    "nameplate_rating",
    "rating_ranges",
    "start_supply_pressure",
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
    spec: DesignSpec | LoadedSpec, supply_pressure: tuple[float, float] | None = None,
    swash_angle: tuple[float, float] | None = None, temperature: tuple[float, float] | None = None,
) -> RatingRanges:
    """The ranges to rate: those given, else the spec's ``rating:``, else the span of its
    operating points (the temperature too, with a viscosity-temperature fluid). Raises :class:`~hydrocreep.errors.InputError` for a swash range that
    reaches 180 deg - alpha_T/2, where port B stops pumping, and a
    :class:`~hydrocreep.specfile.problems.SpecError` at the line of a point's tank pressure (the
    ranges are rated with the tank at 0).

    Parameters
    ----------
    spec
        DesignSpec or LoadedSpec, the validated spec (a LoadedSpec: its problems name file and line)
    supply_pressure
        ``(min, max)`` of P_A, [Pa], or None
    swash_angle
        ``(min, max)`` of delta, [rad], or None
    temperature
        ``(min, max)`` of the oil temperature, [K], or None

    Returns
    -------
    ranges : RatingRanges
        the ranges to rate, SI
    """
    from hydrocreep.errors import InputError
    from hydrocreep.specfile.coercion import as_loaded_spec
    from hydrocreep.specfile.loader import distinct_degrees
    from hydrocreep.specfile.problems import SpecError

    loaded = as_loaded_spec(spec)
    spec = loaded.spec
    points = spec.operating_points
    for index, point in enumerate(points):
        if point.tank_pressure:
            raise SpecError([loaded.problem_at(("operating_points", index, "tank_pressure"),
                                               "the nameplate rates its ranges with the tank at 0 (rating: holds no "
                                               "back pressure yet), so a spec with a tank pressure is not rated")])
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
    angle, ``2 pi T_s / |V_A|``; ``breaks_away`` says whether any pressure of the range does;
    ``start_pressure`` the one above which the pistons break it away at every rotor angle at
    rest with no load pressure (:func:`start_supply_pressure`, rule ``cannot-start``).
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
    start_pressure: float = float("nan")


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
    #: for a spec: each operating point's step-down floor (:class:`hydrocreep.studies.point_floors.PointFloors`)
    step_down: Any = None
    #: for a spec: the oil's viscosity where the lowest stable flow is worst [Pa*s], and the load's type
    flow_viscosity: float = float("nan")
    load_type: str = ""
    #: for a spec with a flow load: running smoothly, the lowest steady flow whose speed ripple
    #: stays within ``rating.max_speed_ripple`` (:class:`hydrocreep.engines.smoothness.SmoothRunning`)
    smooth: Any = None
    #: the fidelity the lowest stable speeds and flows (headline and rows) rest on: ``nonlinear``
    #: the exact engine's creep boundary, ``linear`` the closed form (Eq. 35-36)
    fidelity: Fidelity = Fidelity.LINEAR
    #: at nonlinear fidelity, the paper's closed-form headline over the same ranges
    closed_form: ClosedFormPlate | None = None
    #: whether the worst lowest stable speed is the same at every supply pressure of the range
    #: that breaks the rotor away at its swash angle (the closed form's omega_L, Eq. 35, does not
    #: depend on P_A where T_c does not): ``speed_at`` then names one of them, not the worst
    speed_at_any_pressure: bool = False
    #: why the lowest stable speed and flow are NaN: ``no-breakaway`` (the rotor breaks away
    #: nowhere in the range) or ``invalid-friction`` (where it would, T_c >= T_s: the friction data
    #: contradict each other); ``""`` where they are rated
    not_rated: str = ""


@dataclass(frozen=True)
class ClosedFormPlate:
    """The closed form's worst lowest stable speed [rad/s] and flow [m^3/s] (Eq. 35-36), each
    with its (swash angle [rad], supply pressure [Pa]) and, over a temperature range, its oil
    temperature [K]: the paper's numbers beside a plate rated on the engine."""

    lowest_stable_speed: float
    speed_at: tuple[float, float]
    lowest_stable_flow: float
    flow_at: tuple[float, float]
    speed_temperature: float | None = None
    flow_temperature: float | None = None
    #: as :attr:`Rating.speed_at_any_pressure`
    speed_at_any_pressure: bool = False


def breakaway_supply_pressure(transformer: Transformer, swash_angle: FloatArray) -> FloatArray:
    """Supply pressure at which the resting rotor breaks away, ``2 pi T_s / |V_A|`` [Pa].

    Parameters
    ----------
    transformer
        Transformer, the machine (SI)
    swash_angle
        delta, [rad], shape (angles,)

    Returns
    -------
    P_A : FloatArray
        the breakaway supply pressure at each angle, [Pa], shape (angles,)
    """
    V_A, _, _ = geometry.machine_port_displacements(transformer, swash_angle)
    return dynamics.breakaway_supply_pressure(np.abs(V_A), transformer.static_friction_torque)


def start_supply_pressure(transformer: Transformer, swash_angle: FloatArray) -> FloatArray:
    """Supply pressure above which the pistons facing port A break the resting rotor away at
    every rotor angle with no load pressure (rule ``cannot-start``, docs/derivations.md section
    18), [Pa]: with the tank at 0 the torque at rest is ``P_A D_A(phi)``, proportional to P_A, so
    it is T_s over the least of D_A (the least torque at a supply of 1 Pa); inf where the
    pistons' least displacement facing A is not positive (no pressure starts the rotor there).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI)
    swash_angle
        delta, [rad], shape (angles,)

    Returns
    -------
    P_A : FloatArray
        the supply pressure at each angle, [Pa], shape (angles,)
    """
    from hydrocreep.model.startability import startability

    V_A, V_B, _ = geometry.machine_port_displacements(transformer, swash_angle)
    unit = np.ones(np.shape(swash_angle))
    per_pascal = startability(transformer, swash_angle, unit, 0.0 * unit, 0.0 * unit, V_A, V_B).worst_torque  # [N*m/Pa]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(per_pascal > 0.0, np.asarray(transformer.static_friction_torque, dtype=float) / per_pascal,
                        np.inf)


@dataclass(frozen=True)
class ThrottleLoad:
    """A plate's throttle load ``Q_B = K sqrt(P_B)``: ``coefficient`` K [m^3/s/Pa^0.5]."""

    coefficient: float


def _evaluate(transformer: Transformer, fluid: Fluid, swash_angle: float | FloatArray,
              supply_pressure: float | FloatArray, engine: Cavitation | ThrottleLoad | None = None) -> CreepAssessment:
    """The assessment at (delta, P_A); with ``engine`` a cavitation model, its lowest stable
    speed and flow those of the exact engine (:func:`_on_engine`); with a :class:`ThrottleLoad`,
    those of the throttle's opening on the creep boundary
    (:func:`hydrocreep.model.throttle_boundary.throttle_assessment`)."""
    if isinstance(engine, ThrottleLoad):   # as judge takes the throttle: the same numbers at a point
        from hydrocreep.model.throttle_boundary import throttle_assessment

        return throttle_assessment(transformer, fluid, swash_angle, supply_pressure, engine.coefficient)
    # omega_L and Q_BL do not depend on the load flow; any value will do
    closed = assess_points(transformer, fluid, OperatingConditions(swash_angle, supply_pressure, 0.0))
    return closed if engine is None else _on_engine(transformer, fluid, closed, swash_angle, supply_pressure, engine)


def _on_engine(transformer: Transformer, fluid: Fluid, closed: CreepAssessment, swash_angle: float | FloatArray,
               supply_pressure: float | FloatArray, cavitation: Cavitation) -> CreepAssessment:
    """``closed`` with the lowest stable flow [m^3/s] and speed [rad/s] of the exact engine's creep
    boundary (:func:`hydrocreep.engines.creep_boundary.lowest_stable_flows`, docs/derivations.md
    section 19): the least load flow whose start-up from breakaway does not stop, located to
    :data:`~hydrocreep.engines.creep_boundary.FLOW_RTOL`, every cell's search batched together;
    0 flow and 0 speed where even zero demand does not stop. Only the points whose rotor breaks
    away are searched (NaN elsewhere, as in the closed form); a search that finds no stable flow
    is an :class:`~hydrocreep.errors.LimitError`, never a point left out of the maximum."""
    from hydrocreep.engines.creep_boundary import lowest_stable_flows
    from hydrocreep.engines.fidelity import STARTING
    from hydrocreep.errors import LimitError

    guess = np.asarray(closed.lowest_stable_flow, dtype=float)
    delta, P_A = (np.ravel(x) for x in np.broadcast_arrays(np.asarray(swash_angle, dtype=float),
                                                              np.asarray(supply_pressure, dtype=float), guess)[:2])
    flat = guess.ravel()
    starting = np.isin(np.ravel(closed.verdicts()), STARTING) & np.isfinite(flat)
    rows = np.nonzero(starting)[0]
    # where Q_BL <= 0 the search starts from |Q_BL|, the leakage flow's own scale
    conditions = OperatingConditions(delta, P_A, np.where(starting, np.abs(flat), 0.0))
    found = lowest_stable_flows(transformer, fluid, conditions, [cavitation] * flat.size, rows, flat)
    if np.isnan(found.flow[rows]).any():
        k = int(rows[np.isnan(found.flow[rows])][0])
        raise LimitError(f"the exact engine finds no stable load flow at {np.degrees(delta[k]):.6g} deg, "
                         f"{P_A[k] / 1e6:.6g} MPa: the start-up stops at every flow tried; rate it with "
                         "--fidelity linear (the paper's closed form)")
    with np.errstate(invalid="ignore"):
        speed = np.where(found.flow > 0.0, found.speed, np.where(np.isnan(found.flow), np.nan, 0.0))
    return dataclasses.replace(closed, lowest_stable_flow=found.flow.reshape(guess.shape),
                               lowest_stable_speed=speed.reshape(guess.shape))


def _grid(low: float, high: float, count: int) -> FloatArray:
    return np.linspace(low, high, count) if high > low else np.array([low])


@dataclass
class _Search:
    """One maximisation of :func:`_maximise_all`: the quantity ``name`` over the box ``x_range``
    x ``y_range``, the grid of its current pass (``xs``, ``ys``) and the best value found with
    its place; ``done`` once its cell is below :data:`_CELL_TOLERANCE` of the range."""

    name: str
    x_range: tuple[float, float]
    y_range: tuple[float, float]
    xs: FloatArray
    ys: FloatArray
    best: tuple[float, float, float] = (-np.inf, np.nan, np.nan)
    done: bool = False


def _maximise_all(
    evaluate: Callable[[FloatArray, FloatArray], dict[str, FloatArray]],
    problems: Sequence[tuple[str, tuple[float, float], tuple[float, float], tuple[int, int]]],
) -> list[tuple[float, float, float]]:
    """Each problem's (name, x range, y range, first grid) largest finite value of the quantity
    ``name`` of ``evaluate(x, y)`` over its box, and where: a grid, then zooms around the best
    cell (a box of +-1 cell, clipped to the range); NaN if nowhere finite. Every pass of every
    problem is one call of ``evaluate`` on all their cells together (the exact engine batches
    them: :func:`_on_engine`); each problem's answer is the one it has alone, the evaluation
    being elementwise."""
    searches = [_Search(name, x, y, _grid(*x, first[0]), _grid(*y, first[1])) for name, x, y, first in problems]
    for _ in range(_MAX_ZOOMS):
        active = [search for search in searches if not search.done]
        if not active:
            break
        # searches of one grid (the speed's and the flow's first passes) share its evaluation
        shared: list[int] = []
        grids: list[tuple[FloatArray, FloatArray]] = []
        for k, search in enumerate(active):
            same = k > 0 and np.array_equal(search.xs, active[k - 1].xs) and np.array_equal(search.ys, active[k - 1].ys)
            if not same:
                grids.append(tuple(np.meshgrid(search.xs, search.ys, indexing="ij")))  # type: ignore[arg-type]
            shared.append(len(grids) - 1)
        sizes = np.cumsum([0, *(X.size for X, _ in grids)])
        found = evaluate(np.concatenate([X.ravel() for X, _ in grids]), np.concatenate([Y.ravel() for _, Y in grids]))
        for search, g in zip(active, shared):
            X, Y = grids[g]
            _zoom(search, X, Y, found[search.name][sizes[g]:sizes[g + 1]].reshape(X.shape))
    return [search.best if np.isfinite(search.best[0]) else (np.nan, np.nan, np.nan) for search in searches]


def _zoom(search: _Search, X: FloatArray, Y: FloatArray, values: FloatArray) -> None:
    """One pass of a search: keep the best of ``values`` (on the grid ``X``, ``Y``), and set the
    next, finer grid around it, or end the search."""
    (x0, x1), (y0, y1) = search.x_range, search.y_range
    finite = np.isfinite(values)
    if not finite.any():
        search.done = True
        return
    flat = int(np.argmax(np.where(finite, values, -np.inf)))
    i, j = np.unravel_index(flat, values.shape)
    if values[i, j] > search.best[0]:
        search.best = (float(values[i, j]), float(X[i, j]), float(Y[i, j]))
    xs, ys = search.xs, search.ys
    dx = xs[1] - xs[0] if len(xs) > 1 else 0.0
    dy = ys[1] - ys[0] if len(ys) > 1 else 0.0
    if dx <= _CELL_TOLERANCE * max(x1 - x0, 1e-300) and dy <= _CELL_TOLERANCE * max(y1 - y0, 1e-300):
        search.done = True
        return
    cx, cy = search.best[1], search.best[2]
    search.xs = _grid(max(x0, cx - dx), min(x1, cx + dx), _ZOOM_GRID) if dx else xs
    search.ys = _grid(max(y0, cy - dy), min(y1, cy + dy), _ZOOM_GRID) if dy else ys


#: The quantities a plate rates, each maximised over the ranges.
_RATED = ("lowest_stable_speed", "lowest_stable_flow")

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
    fidelity: Fidelity | str = DEFAULT_FIDELITY, cavitation: Cavitation | str = Cavitation.CAVITY,
    progress: Callable[[int, int], None] | None = None,
) -> Rating:
    """Worst lowest stable speed and flow over the ranges, and a row per swash angle.

    Each range's ends may be SI numbers, texts with their unit as the spec writes them
    (``("8 MPa", "21 MPa")``) or pint quantities.

    Parameters
    ----------
    design, fluid
        a :class:`Transformer` and its :class:`Fluid` (SI), or a spec (anything
        :func:`hydrocreep.specfile.coercion.as_design_spec` takes, ``fluid`` then None)
    supply_pressure_range
        ``(min, max)`` of P_A, [Pa] (equal for a single pressure); default
        for a spec: its ``rating:``, else the span of its points
    swash_angle_range
        ``(min, max)`` of delta, [rad]; default as for the pressure
    temperature_range
        ``(min, max)`` of the oil temperature, [K], for a spec whose fluid's
        viscosity follows temperature: the plate is the worst over it too
    rows
        number of evenly spaced swash angles in the per-angle table (0: none)
    fidelity
        {"nonlinear", "linear"}, as ``nameplate --fidelity``: ``nonlinear`` (the default)
        rates the exact engine's creep boundary (docs/derivations.md section 19), the paper's
        closed form then reported beside (:attr:`Rating.closed_form`); ``linear`` the closed form
        (Eq. 35-36). ``piston`` is refused (a flow search of discrete-piston runs at every cell).
        A throttle-loaded spec's plate is the closed form's at every fidelity
        (:attr:`Rating.fidelity` says which).
    cavitation
        the engine's cavitation model for a :class:`Transformer` (a spec: its load's)
    progress
        ``progress(done, total)``, told of each condition of the running-smoothness
        rating (the longest part of a spec's plate), the last call with ``done == total``

    Returns
    -------
    rating : Rating
        Rating
        The worst lowest stable speed [rad/s] and flow [m^3/s] over the ranges (Eq. 36, Sec.
        IV.E, or the engine's boundary), where they occur, and the per-angle rows.
    """
    supply_pressure_range, swash_angle_range, temperature_range = _checked_ranges(
        supply_pressure_range, swash_angle_range, temperature_range)
    chosen = study_fidelity(fidelity)
    if not isinstance(rows, int) or isinstance(rows, bool) or not (rows == 0 or MIN_ROWS <= rows <= MAX_ROWS):
        from hydrocreep.errors import ArgumentError

        raise ArgumentError("rows", f"the per-angle table takes {MIN_ROWS} to {MAX_ROWS} rows (or 0: no table), "
                                    f"not {rows!r}")
    from hydrocreep.model.arguments import callable_or_none

    callable_or_none("progress", progress)
    if not isinstance(design, Transformer):
        return _spec_rating(design, supply_pressure_range, swash_angle_range, temperature_range, rows, chosen, progress)
    if fluid is None or supply_pressure_range is None or swash_angle_range is None:
        from hydrocreep.errors import InputError

        raise InputError("a Transformer needs its Fluid and both ranges")
    engine = mode(Cavitation, cavitation, "cavitation") if chosen == Fidelity.NONLINEAR else None
    return _with_closed_form(
        _rate(design, fluid, supply_pressure_range, swash_angle_range, rows, engine),
        lambda: _rate(design, fluid, supply_pressure_range, swash_angle_range, 0, None))


def _with_closed_form(plate: Rating, closed: Callable[[], Rating]) -> Rating:
    """``plate`` with the closed form's headline beside it when it rests on the engine."""
    if plate.fidelity != Fidelity.NONLINEAR:
        return plate
    paper = closed()
    return dataclasses.replace(plate, closed_form=ClosedFormPlate(
        paper.lowest_stable_speed, paper.speed_at, paper.lowest_stable_flow, paper.flow_at,
        paper.speed_temperature, paper.flow_temperature, paper.speed_at_any_pressure))


def _spec_rating(design: Any, supply_pressure_range: tuple[float, float] | None,
                 swash_angle_range: tuple[float, float] | None, temperature_range: tuple[float, float] | None,
                 rows: int, fidelity: Fidelity, progress: Callable[[int, int], None] | None = None) -> Rating:
    """:func:`nameplate_rating` of a spec: its ranges, its load's cavitation model on the engine
    (a throttle load: the closed form), the step-down floors and the smooth-running rating."""
    from hydrocreep.specfile.coercion import as_loaded_spec
    from hydrocreep.studies.point_floors import point_floors

    loaded = as_loaded_spec(design)
    spec = loaded.spec
    ranges = rating_ranges(loaded, supply_pressure_range, swash_angle_range, temperature_range)
    transformer = spec.transformer_design()
    on_engine = fidelity == Fidelity.NONLINEAR and spec.load.type != "throttle"
    throttle = ThrottleLoad(spec.load.throttle_coefficient) if spec.load.type == "throttle" else None
    engine = spec.load.cavitation_model if on_engine else throttle

    def rated(count: int, model: Cavitation | ThrottleLoad | None) -> Rating:
        if ranges.temperature is not None:
            return _worst_over_temperature(spec, transformer, ranges, count, model)
        return _rate(transformer, spec.fluid_properties(), ranges.supply_pressure, ranges.swash_angle, count, model)

    plate = _with_closed_form(rated(rows, engine), lambda: rated(0, None))
    at = plate.flow_temperature
    viscosity = float(spec.fluid.viscosity_at(at) if at is not None else np.max(spec.fluid_properties().viscosity))
    return dataclasses.replace(plate, step_down=point_floors(spec, on_engine), flow_viscosity=viscosity,
                               load_type=spec.load.type, smooth=_smooth_running(spec, transformer, ranges, progress))


def _rate(transformer: Transformer, fluid: Fluid, supply_pressure_range: tuple[float, float],
          swash_angle_range: tuple[float, float], rows: int, engine: Cavitation | ThrottleLoad | None) -> Rating:
    """The plate of SI inputs: the closed form's lowest stable speed and flow (Eq. 35-36), or
    with ``engine`` a cavitation model the exact engine's (:func:`_on_engine`), with a
    :class:`ThrottleLoad` the throttle's re-linearised boundary (:func:`_evaluate`), each
    maximised by the grid and zooms of :func:`_maximise` over the part of the ranges that breaks away."""
    P_min, P_max = supply_pressure_range

    def feasible_pressure(delta: FloatArray, t: FloatArray) -> FloatArray:
        """The rotor breaks away only above 2 pi T_s/|V_A|, a curve across the (delta, P_A)
        box. Searching in t in [0, 1] along the part of [P_min, P_max] above that curve keeps
        the region of search a rectangle, so zooms work up to its edge; NaN where no pressure
        of the range breaks away."""
        low = np.maximum(P_min, breakaway_supply_pressure(transformer, delta) * (1.0 + _ABOVE_BREAKAWAY))
        return np.where(low < P_max, low + t * (P_max - low), np.where(low == P_max, P_max, np.nan))

    def evaluate(delta: FloatArray, t: FloatArray) -> dict[str, FloatArray]:
        P_A = feasible_pressure(delta, t)
        judged = _evaluate(transformer, fluid, delta, np.nan_to_num(P_A, nan=P_max), engine)
        return {name: np.where(np.isnan(P_A), np.nan, getattr(judged, name)) for name in _RATED}

    angles = _grid(*swash_angle_range, rows)
    problems = [(name, swash_angle_range, (0.0, 1.0), _FIRST_GRID) for name in _RATED]
    problems += [(name, (float(delta), float(delta)), (0.0, 1.0), (1, _FIRST_GRID[0])) for delta in angles
                 for name in _RATED]
    places = _placed(problems, _maximise_all(evaluate, problems), supply_pressure_range, feasible_pressure,
                     lambda delta, P_A: _evaluate(transformer, fluid, delta, P_A, engine))
    (speed, speed_delta, speed_P), (flow, flow_delta, flow_P) = places[:2]
    ends = feasible_pressure(np.array([speed_delta, speed_delta]), np.array([0.0, 1.0]))
    any_pressure = _same_everywhere(speed, lambda P_A: _evaluate(transformer, fluid, speed_delta, P_A, engine), ends)
    table = []
    dense = _grid(*swash_angle_range, 401)
    starting = start_supply_pressure(transformer, angles).tolist()
    for k, (delta, P_break) in enumerate(zip(angles, breakaway_supply_pressure(transformer, angles))):
        (row_speed, _, row_speed_P), (row_flow, _, row_flow_P) = places[2 + 2 * k:4 + 2 * k]
        # zeta and omega_n of the closed form: a throttle's with its conductance (its linearisation at P_max)
        at_delta = _evaluate(transformer, fluid, delta, P_max, engine if isinstance(engine, ThrottleLoad) else None)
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
            start_pressure=float(starting[k]),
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
        fidelity=Fidelity.NONLINEAR if isinstance(engine, Cavitation) else Fidelity.LINEAR,
        speed_at_any_pressure=any_pressure,
        not_rated="" if math.isfinite(speed) else _not_rated(transformer, fluid, swash_angle_range, P_max),
    )


def _not_rated(transformer: Transformer, fluid: Fluid, swash_angle_range: tuple[float, float], P_max: float) -> str:
    """Why a plate has no lowest stable speed: at the largest swash angle and supply pressure,
    where the rotor breaks away most easily (Eq. 14), ``invalid-friction`` where the friction data
    contradict each other there, else ``no-breakaway``."""
    from hydrocreep.model.assessment import Verdict

    with np.errstate(all="ignore"):
        verdict = assess_points(transformer, fluid, OperatingConditions(swash_angle_range[1], P_max, 0.0)).verdicts()
    return "invalid-friction" if verdict == Verdict.INVALID_FRICTION else "no-breakaway"


#: Relative difference [-] within which the worst speed at both ends of the pressure range is the
#: same as the worst itself (:func:`_same_everywhere`): the closed form's omega_L varies with P_A
#: only through rounding where it does not depend on it.
_SAME_RTOL = 1e-12


def _same_everywhere(worst: float, judged: Callable[[FloatArray], CreepAssessment], ends: FloatArray) -> bool:
    """Whether the lowest stable speed ``worst`` is also the one at both ``ends`` of the supply
    pressures that break the rotor away at its swash angle, within :data:`_SAME_RTOL` (the speed
    then does not depend on P_A there: Eq. 35 reads no P_A where T_c is the spec's constant)."""
    if not (math.isfinite(worst) and np.isfinite(ends).all() and ends[0] < ends[1]):
        return False
    found = np.asarray(judged(ends).lowest_stable_speed, dtype=float)
    return bool(np.all(np.abs(found - worst) <= _SAME_RTOL * abs(worst)))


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


def _placed(
    problems: Sequence[tuple[str, tuple[float, float], tuple[float, float], tuple[int, int]]],
    found: Sequence[tuple[float, float, float]], pressures: tuple[float, float],
    pressure: Callable[[FloatArray, FloatArray], FloatArray], evaluate: Callable[[FloatArray, FloatArray], Any],
) -> list[tuple[float, float, float]]:
    """Each maximisation's (value, swash angle [rad], supply pressure [Pa]) from its ``found``
    (value, delta, search coordinate t of ``pressure(delta, t)``), moved to the ends of the rated
    ranges where the search cannot tell them from it (:func:`_range_end_place`), the values at
    every moved place evaluated anew in one call of ``evaluate(deltas, pressures)``."""
    places: list[tuple[float, float, float]] = []
    moved: list[tuple[int, tuple[float, float]]] = []
    for k, ((_, x_range, _, _), (value, delta, t)) in enumerate(zip(problems, found)):
        if not np.isfinite(value):
            places.append((value, np.nan, np.nan))
            continue
        P_A = float(pressure(np.asarray(delta), np.asarray(t)))
        places.append((value, delta, P_A))
        end = _range_end_place((value, delta, P_A), t, x_range, pressures, pressure)
        if end is not None:
            moved.append((k, end))
    if moved:
        at = np.array([end for _, end in moved])
        judged = evaluate(at[:, 0], at[:, 1])
        for index, (k, (delta, P_A)) in enumerate(moved):
            value = float(getattr(judged, problems[k][0])[index])
            if np.isfinite(value):
                places[k] = (value, delta, P_A)
    return places


def _range_end_place(
    found: tuple[float, float, float], t: float, angles: tuple[float, float], pressures: tuple[float, float],
    pressure: Callable[[FloatArray, FloatArray], FloatArray],
) -> tuple[float, float] | None:
    """Where to report the worst ``found`` = (value, swash angle, supply pressure), found at the
    search coordinate ``t`` of ``pressure(delta, t)``: moved to the ends of the rated ranges that
    lie within the search's last cell around it, where the search cannot tell them from it (a
    plate rated to 21 MPa then reads 21 MPa, not 20999999.9 Pa); None where it stays, or where
    the rotor does not break away at the moved place. The caller evaluates the value anew there
    (it differs from the found one by the change across a cell, 1e-9 of the range)."""
    _value, delta, P_A = found
    cell = _CELL_TOLERANCE * (angles[1] - angles[0])
    deltas = np.array([max(angles[0], delta - cell), min(angles[1], delta + cell)])
    ts = np.clip(np.array([t - _CELL_TOLERANCE, t + _CELL_TOLERANCE]), 0.0, 1.0)
    # where no pressure of the range breaks away (NaN), the one that would lies above the range
    reached = np.nan_to_num(pressure(deltas[:, None], ts[None, :]), nan=np.inf)
    delta = next((end for end in angles if abs(delta - end) <= cell), delta)
    P_A = next((end for end in pressures if reached.min() <= end <= reached.max()), P_A)
    if (delta, P_A) == (found[1], found[2]):
        return None
    lowest = float(pressure(np.asarray(delta), np.asarray(0.0)))  # the lowest pressure that breaks away
    return (delta, P_A) if lowest <= P_A else None


# Oil temperatures of the first pass over a rated temperature range; the worst is then refined
# by Brent's bounded method between its neighbours to 0.01 K.
_TEMPERATURE_GRID = 9
_TEMPERATURE_XATOL = 0.01


def _worst_over_temperature(spec: DesignSpec, transformer: Transformer, ranges: RatingRanges, rows: int,
                            engine: Cavitation | ThrottleLoad | None = None) -> Rating:
    """The rating of a viscosity-temperature oil: each of the worst speed and the worst flow is
    maximised over the temperature range as well (on a grid of temperatures, then refined), and
    the per-angle rows are those at the temperature of the worst flow."""
    import dataclasses

    from hydrocreep.engines.extrema import bounded_scalar_maximum

    assert ranges.temperature is not None  # a viscosity-temperature oil is rated over a temperature range
    low, high = ranges.temperature

    def rated(temperature: float, count: int) -> Rating:
        fluid = Fluid(float(spec.fluid.viscosity_at(temperature)), spec.fluid.beta)
        return _rate(transformer, fluid, ranges.supply_pressure, ranges.swash_angle, count, engine)

    def worst(name: str) -> tuple[float, Rating]:
        grid = _grid(low, high, _TEMPERATURE_GRID)
        plates = [rated(float(T), 0) for T in grid]
        values = np.array([getattr(p, name) for p in plates])
        if not np.isfinite(values).any():
            return float(grid[0]), plates[0]
        k = int(np.nanargmax(values))
        if len(grid) > 1:
            left, right = float(grid[max(k - 1, 0)]), float(grid[min(k + 1, len(grid) - 1)])
            place, value = bounded_scalar_maximum(lambda T: float(getattr(rated(T, 0), name)), left, right,
                                                  _TEMPERATURE_XATOL)
            if value > values[k]:
                # an end of the rated range within the method's tolerance is that end, as given
                at = next((float(T) for T in (low, high) if abs(place - T) <= _TEMPERATURE_XATOL), place)
                return at, rated(at, 0)
        return float(grid[k]), plates[k]

    speed_T, speed_plate = worst("lowest_stable_speed")
    flow_T, _ = worst("lowest_stable_flow")
    at_flow = rated(flow_T, rows)
    return dataclasses.replace(at_flow, lowest_stable_speed=speed_plate.lowest_stable_speed,
                               speed_at=speed_plate.speed_at, speed_at_any_pressure=speed_plate.speed_at_any_pressure,
                               not_rated=speed_plate.not_rated,
                               temperature_range=(low, high),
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
    #: what each unit's lowest stable speed and flow rest on: ``nonlinear`` (the exact engine's
    #: creep boundary, where the plate itself is on it) or ``linear`` (the closed form, Eq. 35-36)
    fidelity: Fidelity = Fidelity.LINEAR


def confidence_rating(spec: DesignSpec, nominal: Rating, ranges: RatingRanges, confidence: float,
                      samples: int, seed: int) -> ConfidenceRating:
    """The rating at a confidence level (``nameplate --confidence``): each unit drawn from the
    design's tolerances (:mod:`hydrocreep.studies.uncertainty`, the ``random`` sampler) has its worst
    lowest stable speed and flow found over the rated ranges as the plate's are (a grid, here
    with the nominal plate's worst points added, then zooms around each unit's own worst cell,
    all units at once), and the plate is their ``confidence`` quantile. Where the nominal plate
    is the exact engine's (``nominal.fidelity`` nonlinear), so is each unit's: its worst is sought
    on the engine (:func:`_engine_worsts`) from the closed form's worst place and the nominal
    plate's. Tolerances on the operating point (swash angle, supply pressure, load flow,
    temperature) have no part: the rated ranges span those.

    Parameters
    ----------
    spec
        DesignSpec, the validated spec, with ``tolerances:``
    nominal
        Rating, the nominal plate, whose worst points are added to the grid
    ranges
        RatingRanges, the rated ranges, SI
    confidence
        the fraction of the units built that meet the plate, [-]
    samples
        the units drawn
    seed
        the draws' seed

    Returns
    -------
    rating : ConfidenceRating
        the ``confidence`` quantile of the units' worst lowest stable speed [rad/s] and flow [m^3/s]
    """
    from hydrocreep.errors import InputError
    from hydrocreep.studies.draws import uniform_chunk

    if not 0.5 <= confidence < 1.0:
        raise InputError(f"--confidence is a fraction from 0.5 to below 1, such as 0.99; got {confidence:g}")
    design = [t for t in spec.tolerance_list() if not t.condition]
    if not design:
        raise InputError("--confidence needs tolerances on the design (transformer or fluid fields) in the spec")
    u = uniform_chunk(Sampler.RANDOM, seed, 0, samples, len(design))
    drawn = _drawn_settings(spec, design, u)
    plates = [np.concatenate(values) for values in zip(*(
        _unit_plates(spec, nominal, ranges, [(quantity, values[start:start + _UNIT_CHUNK]) for quantity, values in drawn])
        for start in range(0, samples, _UNIT_CHUNK)))]
    # the empirical quantile, as the creep-probability study takes it (a value some unit has)
    return ConfidenceRating(confidence, samples, seed, float(np.quantile(plates[0], confidence, method="inverted_cdf")),
                            float(np.quantile(plates[1], confidence, method="inverted_cdf")), nominal.fidelity)


#: Units rated together by :func:`confidence_rating`: each unit's worst is its own whatever the
#: batch (every search below runs per unit), so the chunk bounds the memory (some 150 kB a unit
#: on the shipped tolerance spec: 40 MB a chunk, where 2,000 units at once took 300 MB).
_UNIT_CHUNK = 256


def _unit_plates(spec: DesignSpec, nominal: Rating, ranges: RatingRanges,
                 settings: list[tuple[Any, FloatArray]]) -> tuple[FloatArray, FloatArray]:
    """Each drawn unit's worst lowest stable speed [rad/s] and flow [m^3/s] over the rated
    ranges (SI), the units those of ``settings`` (each sweep parameter with a column of its drawn
    values, one a unit), as :func:`confidence_rating` describes."""
    from hydrocreep.errors import InputError
    from hydrocreep.model.parameters import with_values

    samples = len(settings[0][1])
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
    best, where = _worst_on_grid(names, units, temperatures, D, P, samples)
    box = _UnitBox((d0, d1), (p0, p1), (d1 - d0) / (_CONFIDENCE_GRID[0] - 1), (p1 - p0) / (_CONFIDENCE_GRID[1] - 1))
    plates = []
    for name in names:
        if not np.isfinite(best[name]).all():
            raise InputError("some drawn units break away nowhere in the rated range; narrow the tolerances or the range")
        value, place = _zoom_units(name, best[name], where[name], units, box)
        if nominal.fidelity == Fidelity.NONLINEAR:
            value = _engine_worsts(name, place, nominal, units, box, spec.load.cavitation_model)[0]
        plates.append(value)
    return plates[0], plates[1]


def _drawn_settings(spec: DesignSpec, design: list[Any], u: FloatArray) -> list[tuple[Any, FloatArray]]:
    """Each design tolerance's sweep parameter with its drawn values (SI, a column of one per
    unit) from its column of the uniform numbers ``u``, about the spec's nominal value."""
    from hydrocreep.model.parameters import SWEEPABLE

    settings = []
    for column, tolerance in enumerate(design):
        holder: Any = spec
        for part in tolerance.path.split("."):
            holder = getattr(holder, part)
        settings.append((SWEEPABLE[tolerance.path], tolerance.values(u[:, column], float(holder))[:, None]))
    return settings


def _worst_on_grid(names: tuple[str, ...], units: Callable[[Any], tuple[Transformer, Fluid]],
                   temperatures: list[float | None], D: FloatArray, P: FloatArray,
                   samples: int) -> tuple[dict[str, FloatArray], dict[str, FloatArray]]:
    """Per quantity ``name`` (lowest stable speed [rad/s], flow [m^3/s]): each unit's largest
    value over the grid of swash angles ``D`` [rad], supply pressures ``P`` [Pa] and
    ``temperatures`` [K] (None: the oil's one viscosity), and where it is (rows: delta, P_A,
    temperature, NaN for None); one assessment a temperature gives every quantity."""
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
    return best, where


# Zooms of each unit's worst cell: a 7 x 7 grid over +-1 cell, so each zoom shrinks the cell by 3;
# 12 zooms take a cell of 1/20 of the range to 1e-7 of it, where the smooth maximum's value is
# off by its square, far below the quantile's sampling error.
_UNIT_ZOOM_GRID = 7
_UNIT_ZOOMS = 12


@dataclass(frozen=True)
class _UnitBox:
    """The rated box a unit's worst is sought in: the swash angles [rad] and supply pressures
    [Pa] (``(min, max)``), and the first grid's cell in each [rad, Pa]."""

    delta: tuple[float, float]
    pressure: tuple[float, float]
    cell_delta: float
    cell_pressure: float

    def clipped(self, D: FloatArray, P: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``D``, ``P`` clipped into the box."""
        return np.clip(D, *self.delta), np.clip(P, *self.pressure)

    def halves(self, count: int) -> tuple[FloatArray, FloatArray]:
        """One cell in each direction for ``count`` units (0 along a range of one value)."""
        return (np.full(count, self.cell_delta if self.delta[1] > self.delta[0] else 0.0),
                np.full(count, self.cell_pressure if self.pressure[1] > self.pressure[0] else 0.0))


def _zoom_units(name: str, best: FloatArray, where: FloatArray, units: Callable[[Any], tuple[Transformer, Fluid]],
                box: _UnitBox) -> tuple[FloatArray, FloatArray]:
    """Each unit's largest ``name`` around its best grid point, zooming in (delta, P_A) at its
    best temperature, every unit in one vectorised evaluation a zoom; with where it is (rows:
    delta [rad], P_A [Pa], temperature [K], as ``where``)."""
    temperature = where[2][:, None] if np.isfinite(where[2]).all() else None
    transformer, fluid = units(temperature)
    steps = np.linspace(-1.0, 1.0, _UNIT_ZOOM_GRID)
    offsets_d, offsets_p = (x.ravel()[None, :] for x in np.meshgrid(steps, steps, indexing="ij"))
    centre_d, centre_p = where[0].copy(), where[1].copy()
    half_d, half_p = box.halves(best.size)
    for _ in range(_UNIT_ZOOMS):
        D, P = box.clipped(centre_d[:, None] + half_d[:, None] * offsets_d, centre_p[:, None] + half_p[:, None] * offsets_p)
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
    return best, np.array([centre_d, centre_p, where[2]])


#: The exact engine's search of a unit's worst (:func:`_engine_worsts`), a compass search: the four
#: neighbours +-h of the best place so far (in swash angle and in supply pressure), h halved where
#: none is better and doubled (up to the first cell) where one is, so that a unit far from its
#: worst gets there in few steps. It starts at one cell of the first grid and ends where h is below
#: :data:`_ENGINE_CELL` of the range in both directions (near a smooth maximum the value is off by
#: about the square of the distance, far below the quantile's sampling error), or after
#: :data:`_ENGINE_STEPS` steps (a unit that moves every step: each step's place is evaluated, so the
#: value kept is an evaluation of the engine either way).
_ENGINE_CELL = 1e-3
_ENGINE_STEPS = 40
_COMPASS = (np.array([[1.0, -1.0, 0.0, 0.0]]), np.array([[0.0, 0.0, 1.0, -1.0]]))


def _spread(item: Any, shape: tuple[int, ...]) -> Any:
    """An input whose array fields hold one value per unit (a column) spread over ``shape``
    (units x cells) and flattened, one element a cell; scalar fields stay as they are."""
    arrays = {field.name: np.broadcast_to(value, shape).ravel() for field in dataclasses.fields(item)
              if isinstance(value := getattr(item, field.name), np.ndarray) and value.ndim > 0}
    return dataclasses.replace(item, **arrays)


def _engine_values(name: str, transformer: Transformer, fluid: Fluid, D: FloatArray, P: FloatArray,
                   cavitation: Cavitation) -> FloatArray:
    """``name`` (the lowest stable speed [rad/s] or flow [m^3/s]) of the exact engine at each cell
    (``D`` [rad], ``P`` [Pa]: units x cells) of units whose fields are columns; -inf where the
    rotor does not break away (no part of a maximum)."""
    shape = D.shape
    spread_t, spread_f = _spread(transformer, shape), _spread(fluid, shape)
    delta, P_A = D.ravel(), P.ravel()
    closed = assess_points(spread_t, spread_f, OperatingConditions(delta, P_A, 0.0))
    values = np.asarray(getattr(_on_engine(spread_t, spread_f, closed, delta, P_A, cavitation), name), dtype=float)
    return np.where(np.isfinite(values), values, -np.inf).reshape(shape)


def _engine_worsts(name: str, place: FloatArray, nominal: Rating, units: Callable[[Any], tuple[Transformer, Fluid]],
                   box: _UnitBox, cavitation: Cavitation) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Each unit's largest ``name`` (``lowest_stable_speed`` [rad/s] or ``lowest_stable_flow``
    [m^3/s]) over the box on the exact engine (:func:`_on_engine`, the creep boundary located on
    the engine, docs/derivations.md section 19): at the closed form's worst place of the unit
    (``place``: rows delta [rad], P_A [Pa], temperature [K] or NaN) and at the nominal plate's
    (``nominal``, itself the engine's), the better of the two improved by a compass search
    (:data:`_ENGINE_CELL`) in (delta, P_A) at its temperature, every unit still searching in
    one batched engine run a step. A unit's tolerances move its worst place little, so it is
    sought near those two places, not over a new grid. Returns each unit's worst value and its
    place (delta [rad], P_A [Pa])."""
    from hydrocreep.engines.creep_boundary import FLOW_RTOL

    speed = name == "lowest_stable_speed"
    at, nominal_T = (nominal.speed_at, nominal.speed_temperature) if speed else (nominal.flow_at, nominal.flow_temperature)
    count = place.shape[1]
    with_T = bool(np.isfinite(place[2]).all())
    T_closed = place[2] if with_T else None
    T_nominal = np.full(count, float(nominal_T)) if with_T and nominal_T is not None else T_closed

    def drawn(T: FloatArray | None) -> tuple[Transformer, Fluid]:
        return units(None if T is None else T[:, None])

    def values(designs: tuple[Transformer, Fluid], D: FloatArray, P: FloatArray, rows: NDArray[np.intp]) -> FloatArray:
        return _engine_values(name, rows_of(designs[0], rows), rows_of(designs[1], rows), D, P, cavitation)

    every = np.arange(count)
    nominal_d, nominal_p = box.clipped(np.full(count, at[0]), np.full(count, at[1]))
    from_closed = values(drawn(T_closed), place[0][:, None], place[1][:, None], every)[:, 0]
    from_nominal = values(drawn(T_nominal), nominal_d[:, None], nominal_p[:, None], every)[:, 0]
    nominal_better = from_nominal > from_closed
    best = np.maximum(from_nominal, from_closed)
    centre_d, centre_p = np.where(nominal_better, nominal_d, place[0]), np.where(nominal_better, nominal_p, place[1])
    T = None if T_closed is None or T_nominal is None else np.where(nominal_better, T_nominal, T_closed)
    designs = drawn(T)   # each unit at the temperature it is searched at, drawn once for every step
    half_d, half_p = box.halves(count)
    first_d, first_p = half_d.copy(), half_p.copy()
    ends = (_ENGINE_CELL * (box.delta[1] - box.delta[0]), _ENGINE_CELL * (box.pressure[1] - box.pressure[0]))
    for _ in range(_ENGINE_STEPS):
        (rows,) = np.nonzero((half_d > ends[0]) | (half_p > ends[1]))
        if rows.size == 0:
            break
        D, P = box.clipped(centre_d[rows, None] + half_d[rows, None] * _COMPASS[0],
                           centre_p[rows, None] + half_p[rows, None] * _COMPASS[1])
        found = values(designs, D, P, rows)
        k = np.argmax(found, axis=1)
        value = found[np.arange(rows.size), k]
        # better by more than the boundary's own width: below it a difference is where the
        # engine's bracket ended, not the plate's slope
        better = value > best[rows] + FLOW_RTOL * np.abs(best[rows])
        best[rows] = np.where(better, value, best[rows])
        centre_d[rows] = np.where(better, D[np.arange(rows.size), k], centre_d[rows])
        centre_p[rows] = np.where(better, P[np.arange(rows.size), k], centre_p[rows])
        # a step that found better doubles (up to the first cell), one that did not halves
        half_d[rows] = np.where(better, np.minimum(2.0 * half_d[rows], first_d[rows]), 0.5 * half_d[rows])
        half_p[rows] = np.where(better, np.minimum(2.0 * half_p[rows], first_p[rows]), 0.5 * half_p[rows])
    if not np.isfinite(best).all():
        from hydrocreep.errors import InputError

        raise InputError("some drawn units break away nowhere near their worst places on the exact engine; "
                         "narrow the tolerances or the range, or rate them with --fidelity linear")
    return best, centre_d, centre_p

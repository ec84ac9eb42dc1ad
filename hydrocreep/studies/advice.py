"""What to change: for a point, the smallest change of each single parameter that makes it
pass the gate (stable, with ``Z/Z0 >= min_margin``), on the closed form.

Each parameter is scanned over a wide geometric grid about its value (a hundredth to a
hundred times, within the field's own bounds), the grids of a block of points one parameter
an assessment that reads the gate alone (verdict, margin, steady speed:
:func:`~hydrocreep.model.assessment.assess_gate_reading`, which solves a grid row's critical
line once where the parameter leaves the damping ratio as it is);
the pass/fail boundary nearest to the present value (in ratio) is then located in its grid
cell by Brent's method on a signed measure of the margin's excess over the gate, all parameters
together, to a relative width of 1e-12 (some 6 assessments besides the cell's ends, which the
grid gave; bisection took 17). Points equal to the bit are advised once. Where no
value of the grid passes, the margin has no crossing: the best margin and where it is reached
are reported instead, refined by Brent's bounded method on the grid cell around the maximum,
since some parameters (J, V0, beta, mu) raise the margin only up to an interior maximum; a
maximum at an end of the range with the margin still rising into it is that end (one
assessment checks it).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from hydrocreep.engines.extrema import bounded_maximum
from hydrocreep.model import geometry
from hydrocreep.model.assessment import VERDICTS, Verdict, assess_gate_reading
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, rows_of
from hydrocreep.model.parameters import BY_PATH, MAX_STEADY_SPEED, QUANTITIES
from hydrocreep.studies.suggestions import PointAdvice, Suggestion, SuggestionTable

if TYPE_CHECKING:
    from hydrocreep.specfile.models import DesignSpec

__all__ = ["ADVISABLE", "PointAdvice", "Suggestion", "advice_bounds", "advise", "advise_points"]

FloatArray = NDArray[np.float64]

#: The parameters advice considers by default: every single design and operating parameter
#: of the creep model (:mod:`hydrocreep.model.parameters`, role ``advice``), design changes first.
ADVISABLE = tuple(q.path for q in QUANTITIES if "advice" in q.roles)
_SPAN = 100.0          # the grid reaches from value/_SPAN to value*_SPAN
#: Values of a parameter's grid: cells of 26 % (100^(1/20)). The grid only brackets: each
#: crossing is then located in its cell, the nearest below and above the present value both
#: (:func:`_nearest_boundary`), and a pass window inside one cell is found about the margin's
#: maximum (:func:`_window_boundary`); against scans of 8,001 values on 400 random points (4,800
#: parameters) every crossing is the scan's to 1e-12, as with the 401 values the grid had, at a
#: tenth of their cost.
_GRID = 41
#: The relative width [-] to which a crossing is located (the value reported passes).
_WIDTH = 1e-12
#: Decimals of a change's size ``|ln(1 + change)|`` that order the suggestions (:func:`_size_of_change`).
_ORDER_DECIMALS = 9
#: Steps of the search for a maximum at most (Brent's bounded method, a golden section at worst).
_MAXIMUM_STEPS = 80
#: Where the search for a maximum stops, in the logarithm of the value: a smooth maximum's place is
#: known only to about the square root of the margin's rounding (f(x*(1 + h)) - f(x*) ~ h^2),
#: so narrowing it past 1e-8 moves the value by rounding alone (and cost a fifth of the advice).
_MAXIMUM_WIDTH = 1e-8
_STABLE = VERDICTS.index(Verdict.STABLE)
_CREEPS = VERDICTS.index(Verdict.CREEPS)


def field_limits(path: str, wrap_angle_T: FloatArray | float) -> tuple[FloatArray, FloatArray]:
    """The closed interval advice may suggest a value of ``path`` in (SI, as the spec writes it):
    the quantity's valid interval (:mod:`hydrocreep.model.parameters`), an excluded end kept out by a
    relative 1e-9 (an excluded 0 by the least positive number: no relative step leaves it),
    within its typical physical range; the swash angle also short of port T's limit
    pi - alpha_T/2 (Eq. 1).

    Parameters
    ----------
    path
        the spec path of the field (``transformer.rotor_inertia``)
    wrap_angle_T
        alpha_T, port T's wrap angle (Eq. 1), [rad], a float or one a point

    Returns
    -------
    low : FloatArray
        the interval's lower end, SI as the spec writes the field, of the shape of ``wrap_angle_T``
    high : FloatArray
        its upper end, likewise
    """
    q = BY_PATH[path]
    inward = 1e-9
    low = q.low if q.low_included else _inside(q.low, inward, math.inf)
    high = q.high if q.high_included else _inside(q.high, inward, -math.inf)
    if q.typical is not None:
        low, high = max(low, q.typical[0]), min(high, q.typical[1])
    high_end = np.asarray(high, dtype=float)
    if path == "swash_angle":
        high_end = np.minimum(high_end, geometry.max_swash_angle(wrap_angle_T) * (1.0 - inward))
    return np.asarray(low, dtype=float), high_end


def _inside(end: float, inward: float, towards: float) -> float:
    """The excluded ``end`` of an interval moved ``inward`` (relative) towards ``towards``, by at
    least one representable step (0 * (1 + 1e-9) is still 0); an infinite end stays."""
    if not math.isfinite(end):
        return end
    moved = end + math.copysign(abs(end) * inward, towards - end)
    return moved if moved != end else float(np.nextafter(end, towards))


def advise(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, gate: float,
    parameters: Sequence[str] = ADVISABLE, bounds: dict[str, tuple[float, float]] | None = None,
) -> list[Suggestion]:
    """Suggestions for one operating point (scalar inputs): :func:`advise_points` of one.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    gate
        the ``min_margin`` the suggestions reach, [-]
    parameters
        the spec paths advice may change
    bounds
        spec path -> (low, high), a parameter's range, SI as the spec writes it; None: the field's limits

    Returns
    -------
    suggestions : list[Suggestion]
        list of Suggestion, smallest relative change first
    """
    return list(advise_points(transformer, fluid, conditions, np.array([gate]), parameters, bounds)[0])


def advise_points(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, gates: FloatArray,
    parameters: Sequence[str] = ADVISABLE, bounds: dict[str, tuple[float, float]] | None = None,
) -> list[PointAdvice]:
    """Suggestions for F operating points at once (every field a scalar or an array of F; each
    point its own gate), each point's smallest relative change first, those that reach the gate
    before those that do not, made into :class:`Suggestion` objects only when read
    (:class:`~hydrocreep.studies.suggestions.PointAdvice`). ``bounds`` limits a parameter's range
    (SI, as the spec writes it: a bulk modulus, not its inverse). Points equal to the bit (inputs
    and gate) are advised once (:func:`_distinct_points`), each copy a sequence of its own. The points are
    advised in blocks of :data:`_BLOCK`, every
    (point, parameter) pair still refining assessed at each step, one parameter an assessment
    where the points are many (:func:`_calls`; in chunks of :data:`_CALL_POINTS`), and every
    pair stops refining on its own, so a point's advice does
    not depend on which others are advised with it, and the memory stays that of a block.

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields scalars or arrays of F)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the F operating points (SI)
    gates
        each point's ``min_margin``, [-], shape (F,)
    parameters
        the spec paths advice may change
    bounds
        spec path -> (low, high), a parameter's range, SI as the spec writes it; None: the field's limits

    Returns
    -------
    suggestions : list[PointAdvice]
        one a point: a read-only sequence of Suggestion, smallest relative change first
    """
    import dataclasses

    gates = np.asarray(gates, dtype=float).ravel()
    F = gates.size
    if not parameters:
        return [PointAdvice.of(()) for _ in range(F)]

    def points(item: Any) -> Any:
        return dataclasses.replace(item, **{
            f.name: np.broadcast_to(np.asarray(getattr(item, f.name), dtype=float), (F,))
            for f in dataclasses.fields(item) if getattr(item, f.name) is not None})

    inputs = [points(item) for item in (transformer, fluid, conditions)]
    distinct, inverse = _distinct_points(inputs, gates)
    out: list[PointAdvice] = []
    for start in range(0, distinct.size, _BLOCK):
        rows = distinct[start:start + _BLOCK]
        out.extend(_advise_block(rows_of(inputs[0], rows), rows_of(inputs[1], rows), rows_of(inputs[2], rows),
                                 gates[rows], parameters, bounds or {}))
    return [out[k].copy() for k in inverse.tolist()]


def _distinct_points(inputs: Sequence[Any], gates: FloatArray) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """``(distinct, inverse)``: the first of each set of points whose inputs and gate are the
    same to the bit (every field an array of F), and for each point the index into ``distinct``
    of its own. A point's advice depends on its inputs and gate alone (every pair refines on its
    own), so equal points are advised once: a spec's points repeated over its loads, or specs
    of one template, cost one advice each, with the same suggestions."""
    import dataclasses

    columns = [gates] + [np.asarray(getattr(item, f.name), dtype=float) for item in inputs
                         for f in dataclasses.fields(item) if getattr(item, f.name) is not None]
    table = np.ascontiguousarray(np.stack(columns, axis=1))
    keys = table.view(np.dtype((np.void, table.itemsize * table.shape[1])))[:, 0]   # the bits of each row
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return first, inverse.ravel()


#: Points advised in one block: the grid of one parameter is 8,192 x 42 = 344,000 points
#: (about 50 MB of an assessment), and a step of the refinements up to 8,192 points a
#: parameter, large enough that numpy's per-call overhead does not dominate.
_BLOCK = 8192
#: Points of one assessment of the advice at most: a block's grid of one parameter.
_CALL_POINTS = _BLOCK * (_GRID + 1)
#: Points below which an assessment of several parameters' values is one call (a few points'
#: assessment costs its calls: the advice of one point made 12 calls a step of 1 to 42 points).
_ONE_CALL = 4096


def _advise_block(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, gates: FloatArray,
    parameters: Sequence[str], bounds: dict[str, tuple[float, float]],
) -> list[PointAdvice]:
    """:func:`advise_points` of one block (every field an array of F)."""
    import dataclasses

    F = gates.size

    def points(value: object) -> FloatArray:
        return np.broadcast_to(np.asarray(np.nan if value is None else value, dtype=float), (F,)).astype(float)

    present, usable, safe, grid = _scan_grid((transformer, fluid, conditions), points, F, parameters, bounds)
    items: tuple[Any, ...] = (transformer, fluid, conditions)
    base = tuple(dataclasses.replace(item, **{
        f.name: points(getattr(item, f.name))[:, None] for f in dataclasses.fields(item)
        if getattr(item, f.name) is not None}) for item in items)
    assess = functools.partial(_assess_pairs, base, parameters, gates)
    evaluate = functools.partial(_evaluate, assess)
    passes, margins = evaluate(grid, usable)
    found, boundary = _nearest_boundary(assess, grid, passes, margins, safe, usable, gates)
    best_margin, best_value = _best((evaluate, assess), grid, margins, usable & ~found)
    # a pair whose grid crosses nowhere either fails on all of it (a window stepped over?) or passes
    found, boundary = _window_boundary((evaluate, assess), grid, found, boundary, best_value, safe,
                                       usable & ~found & ~passes[..., 0], gates)
    boundary = _off_the_edge(assess, found, boundary, safe)
    boundary_margin = evaluate(boundary[..., None], found)[1][..., 0]
    return _suggestions(parameters, usable, found, boundary, boundary_margin, best_value, best_margin, present, gates)


def _scan_grid(
    items: tuple[Transformer, Fluid, OperatingConditions], points: Any, F: int, parameters: Sequence[str],
    bounds: dict[str, tuple[float, float]],
) -> tuple[FloatArray, NDArray[np.bool_], FloatArray, FloatArray]:
    """The grid each (point, parameter) pair is scanned on (SI, as the spec writes each field):
    ``(present, usable, safe, grid)``, the present values (F, P), whether a ratio about each
    means something (finite, positive), the present value or 1 where not, and the geometric grid
    (F, P, _GRID + 1) from value/_SPAN to value*_SPAN within the field's limits and ``bounds``,
    the present value among its points."""
    from hydrocreep.model.parameters import SWEEPABLE

    transformer = items[0]
    present = np.empty((F, len(parameters)))
    for k, path in enumerate(parameters):
        parameter = SWEEPABLE[path]
        present[:, k] = points(parameter.value_in(items))
    usable = np.isfinite(present) & (present > 0)  # a ratio about 0 means nothing
    safe = np.where(usable, present, 1.0)
    wrap_T = points(transformer.wrap_angle_T)
    low, high = safe / _SPAN, safe * _SPAN
    for k, path in enumerate(parameters):
        valid_low, valid_high = field_limits(path, wrap_T)
        low[:, k] = np.maximum(low[:, k], valid_low)
        high[:, k] = np.minimum(high[:, k], valid_high)
        if path in bounds:
            low[:, k] = np.maximum(low[:, k], bounds[path][0])
            high[:, k] = np.minimum(high[:, k], bounds[path][1])
    high = np.maximum(high, low)
    fractions = np.linspace(0.0, 1.0, _GRID)
    grid = np.exp(np.log(low)[..., None] + (np.log(high) - np.log(low))[..., None] * fractions)
    grid = np.clip(grid, low[..., None], high[..., None])  # exp(log x) may round past an end
    grid = np.sort(np.concatenate([grid, safe[..., None]], axis=-1), axis=-1)
    return present, usable, safe, grid


def _evaluate(assess_pairs: Any, values: FloatArray, where: NDArray[np.bool_]) -> tuple[NDArray[np.bool_], FloatArray]:
    """(passes, margin) of ``values`` (shape (F, P, n)): at [f, k, j] point f with parameter
    k set to ``values[f, k, j]`` and every other input as the point has it; only the pairs
    ``where`` (F, P) is true are assessed (the others: fails, margin NaN), all in one
    vectorised assessment (per-call overhead, not points, is the cost of a small block)."""
    passes = np.zeros(values.shape, dtype=bool)
    margin = np.full(values.shape, np.nan)
    n = values.shape[-1]
    size = max(1, _CALL_POINTS // n)   # the memory of one assessment stays bounded
    column_major = np.nonzero(where.T)
    for point, column in _calls(column_major[1], column_major[0], n, size):
        passes[point, column, :], margin[point, column, :] = assess_pairs(values[point, column, :], point, column)
    return passes, margin


def _assess_rows(assess_pairs: Any, values: FloatArray, point: NDArray[np.intp],
                 column: NDArray[np.intp]) -> tuple[NDArray[np.bool_], FloatArray]:
    """(passes, margin) of ``values`` (K, n): row k point ``point[k]`` with parameter
    ``column[k]`` set to each of the row's values, in the calls :func:`_calls` makes."""
    passes, margin = np.empty(values.shape, dtype=bool), np.empty(values.shape)
    n = values.shape[-1]
    for mine, column_of in _calls(np.arange(point.size), column, n, max(1, _CALL_POINTS // n)):
        passes[mine], margin[mine] = assess_pairs(values[mine], point[mine], column_of)
    return passes, margin


def _calls(point: NDArray[np.intp], column: NDArray[np.intp], n: int,
           size: int) -> Iterator[tuple[NDArray[np.intp], NDArray[np.intp]]]:
    """The assessments of the pairs (``point``, ``column``) of ``n`` values each, at most ``size``
    pairs a call: one parameter a call, where what does not depend on it is then not evaluated
    along the ``n`` values (:func:`~hydrocreep.model.assessment.assess_gate_reading`), unless
    all of them make fewer than :data:`_ONE_CALL` points, whose assessment's cost is its calls,
    or ``n`` is 1 (a search's step: no axis to leave unexpanded, and a call a parameter cost
    twelve calls a step)."""
    if point.size * n < _ONE_CALL:
        yield point, column
        return
    if n == 1:   # one value a pair: nothing to leave unexpanded, so every parameter in one call
        for start in range(0, point.size, size):
            yield point[start:start + size], column[start:start + size]
        return
    for k in np.unique(column).tolist():
        mine = np.flatnonzero(column == k)
        for start in range(0, mine.size, size):
            yield point[mine[start:start + size]], column[mine[start:start + size]]


def _assess_pairs(base: tuple[Any, ...], parameters: Sequence[str], gates: FloatArray, values: FloatArray,
                  point: NDArray[np.intp], column: NDArray[np.intp]) -> tuple[NDArray[np.bool_], FloatArray]:
    """(passes, margin Z/Z0) of the pairs (``point``, ``column``) (a pair may come more than once),
    each row of ``values`` (one a pair) its parameter's values (SI), on the closed form: the margin -inf where the rotor never starts,
    the friction data contradict each other or the steady speed is no machine's."""
    import dataclasses

    from hydrocreep.model.parameters import SWEEPABLE

    n = values.shape[-1]
    inputs: list[Any] = [rows_of(item, point) for item in base]
    fields: dict[tuple[int, str], FloatArray] = {}
    for k, path in enumerate(parameters):
        mine = column == k
        if not mine.any():
            continue
        parameter = SWEEPABLE[path]
        key = (parameter.input_index, parameter.field)
        stored = parameter.stored(values[mine])
        if mine.all():
            fields[key] = np.asarray(stored, dtype=float)
            continue
        if key not in fields:
            present_field = parameter.solver_field((inputs[0], inputs[1], inputs[2]))
            assert present_field is not None  # a field the point lacks is not usable, never assessed
            fields[key] = np.array(np.broadcast_to(present_field, (point.size, n)), dtype=float)
        fields[key][mine] = stored
    for (target, name), array in fields.items():
        inputs[target] = dataclasses.replace(inputs[target], **{name: array})
    with np.errstate(all="ignore"):
        result = assess_gate_reading(*inputs)
    # the margin where it means something (stable or creeping points); -inf where the
    # rotor never starts or the friction data contradict each other
    judged = (result.verdict_code == _STABLE) | (result.verdict_code == _CREEPS)
    # a speed no machine runs at is no design (hydrocreep.model.validity)
    judged &= np.abs(result.steady_speed) <= MAX_STEADY_SPEED
    found_margin = np.where(judged, result.margin, -np.inf)
    return (result.verdict_code == _STABLE) & (found_margin >= gates[point, None]), found_margin


def _nearest_boundary(
    assess: Any, grid: FloatArray, passes: NDArray[Any], margins: FloatArray, safe: FloatArray,
    usable: NDArray[np.bool_], gates: FloatArray,
) -> tuple[NDArray[np.bool_], FloatArray]:
    """``(found, boundary)``: whether each pair's grid crosses the gate, and the value (SI) of
    the crossing nearest to the present one in ratio, the side that passes (the present value
    where none is found). The grid's nearest crossing below the present value and its nearest
    above are each located in their cell to a relative width of :data:`_WIDTH` by Brent's method
    on :func:`_gate_measure` (every one still open in one vectorised assessment a step), and the
    nearer of the two located values is the boundary; a side whose whole cell lies farther than
    the other side's is not located (a cell's middle would tell the nearer side only to half a
    cell). The measure at a cell's ends is the grid's (``passes``, ``margins``), not assessed again."""
    sides = []
    for below in (True, False):
        nearest, near = _nearest_change(grid, passes, safe, below)
        cell = (np.take_along_axis(grid, nearest[..., None], axis=-1)[..., 0],
                np.take_along_axis(grid, nearest[..., None] + 1, axis=-1)[..., 0])
        measures = tuple(_gate_measure(np.take_along_axis(passes, end[..., None], axis=-1)[..., 0],
                                       np.take_along_axis(margins, end[..., None], axis=-1)[..., 0], gates[:, None])
                         for end in (nearest, nearest + 1))
        far = np.where(np.isfinite(near), np.abs(np.log((cell[0] if below else cell[1]) / safe)), np.inf)
        sides.append((near, far, cell, measures))
    (near_b, far_b, cell_b, measure_b), (near_a, far_a, cell_a, measure_a) = sides
    wanted_b = usable & np.isfinite(near_b) & ~(far_a < near_b)   # below may be the nearer
    wanted_a = usable & np.isfinite(near_a) & ~(far_b < near_a)
    pairs = [np.nonzero(wanted_b), np.nonzero(wanted_a)]
    # a pair may search on both sides at once
    both = tuple(np.concatenate([pairs[0][k], pairs[1][k]]) for k in range(2))
    ends = [np.concatenate([cell_b[k][pairs[0]], cell_a[k][pairs[1]]]) for k in range(2)]
    known = (np.concatenate([measure_b[0][pairs[0]], measure_a[0][pairs[1]]]),
             np.concatenate([measure_b[1][pairs[0]], measure_a[1][pairs[1]]]))
    located = _located(assess, both, ends[0], ends[1], gates, known) if both[0].size else np.empty(0)
    low, high = np.full(safe.shape, np.nan), np.full(safe.shape, np.nan)
    low[pairs[0]], high[pairs[1]] = located[:pairs[0][0].size], located[pairs[0][0].size:]
    with np.errstate(invalid="ignore"):
        lower_nearer = ~(np.abs(np.log(high / safe)) < np.abs(np.log(safe / low)))   # a tie goes below
    boundary = np.where(wanted_b & (lower_nearer | ~wanted_a), low, np.where(wanted_a, high, safe))
    return wanted_b | wanted_a, boundary


def _nearest_change(grid: FloatArray, passes: NDArray[np.bool_], safe: FloatArray,
                    below: bool) -> tuple[NDArray[np.intp], FloatArray]:
    """``(cell, distance)`` of each pair's grid cell ``[grid[cell], grid[cell + 1]]`` across which
    the verdict changes that lies below the present value (its upper end at or below it), or
    above it, nearest to it: the distance ``|ln(end / present)|`` of its nearer end, the first
    cell where two are as near; cell 0 at distance inf where none changes. Only the cells that
    change are looked at (a few a pair of the grid's 41)."""
    point, column, cells = np.nonzero(passes[..., 1:] != passes[..., :-1])
    end = grid[point, column, cells + 1] if below else grid[point, column, cells]
    signed = np.log(end / safe[point, column])   # the end's distance from the present value, signed
    on_side = (signed <= 0.0) if below else (signed >= 0.0)
    point, column, cells, distance = point[on_side], column[on_side], cells[on_side], np.abs(signed[on_side])
    pair = point * grid.shape[1] + column
    order = np.lexsort((cells, distance, pair))   # per pair, the nearest first, then the first cell
    first = order[np.r_[True, pair[order][1:] != pair[order][:-1]]] if order.size else order
    nearest, near = np.zeros(safe.shape, dtype=np.intp), np.full(safe.shape, np.inf)
    nearest[point[first], column[first]], near[point[first], column[first]] = cells[first], distance[first]
    return nearest, near


def _window_boundary(evaluations: tuple[Any, Any], grid: FloatArray, found: NDArray[np.bool_], boundary: FloatArray,
                     best_value: FloatArray, safe: FloatArray, unfound: NDArray[np.bool_],
                     gates: FloatArray) -> tuple[NDArray[np.bool_], FloatArray]:
    """``(found, boundary)`` with the crossings of the pass windows the grid stepped over: where
    no value of a pair's grid passes (``unfound``) but the best value (:func:`_best`) does, the window lies
    about the margin's maximum inside one grid cell, and its crossing nearest to the present value
    lies between the best value and the grid point beside it on the present value's side (which
    fails), located as every crossing is (:func:`_located`). ``evaluations``: :func:`_evaluate`
    and :func:`_assess_pairs` of the block."""
    evaluate, assess = evaluations
    passing = evaluate(best_value[..., None], unfound)[0][..., 0]
    pairs = np.nonzero(unfound & passing)
    if not pairs[0].size:
        return found, boundary
    cells, best = grid[pairs], best_value[pairs]
    above = best[:, None] > safe[pairs][:, None]   # the present value lies below the best one
    beside = np.where(above[:, 0], np.max(np.where(cells < best[:, None], cells, -np.inf), axis=-1),
                      np.min(np.where(cells > best[:, None], cells, np.inf), axis=-1))
    found, boundary = found.copy(), boundary.copy()
    found[pairs] = True
    boundary[pairs] = _located(assess, pairs, beside, best, gates)
    return found, boundary


#: The relative distance [-] within which a crossing lies on the edge of the model's validity
#: (:func:`_off_the_edge`), and the step by which it is then moved into the side that passes:
#: more than the four digits a value is printed with.
EDGE_STEP = 1e-3


def _off_the_edge(assess: Any, found: NDArray[np.bool_], boundary: FloatArray, safe: FloatArray) -> FloatArray:
    """``boundary`` with each crossing that is the edge of the model's validity rather than of the
    gate moved a relative :data:`EDGE_STEP` into the side that passes, where it still passes
    there. Such a crossing's failing side within that step has no margin at all (a rotor that
    does not break away, friction data that contradict each other: T_s at T_c, where the margin
    grows without bound on the valid side): the value located there is the edge itself, or within
    the search's width of it, and written as printed, to four digits, it may lie on the wrong
    side of it."""
    pairs = np.nonzero(found)
    if not pairs[0].size:
        return boundary
    value, present = boundary[pairs], safe[pairs]
    direction = np.sign(value - present)   # the side that passes: away from the present value, which fails
    _, beyond = _assess_rows(assess, (value * (1.0 - direction * EDGE_STEP))[:, None], pairs[0], pairs[1])
    edge = np.isneginf(beyond[:, 0]) & (direction != 0.0)
    if not edge.any():
        return boundary
    moved = value[edge] * (1.0 + direction[edge] * EDGE_STEP)
    passing, _ = _assess_rows(assess, moved[:, None], pairs[0][edge], pairs[1][edge])
    out = boundary.copy()
    chosen = (pairs[0][edge][passing[:, 0]], pairs[1][edge][passing[:, 0]])
    out[chosen] = moved[passing[:, 0]]
    return out


def _located(assess: Any, pairs: tuple[NDArray[np.intp], ...], left: FloatArray, right: FloatArray,
             gates: FloatArray, known: tuple[FloatArray, FloatArray] | None = None) -> FloatArray:
    """The passing end of each bracket ``[left, right]`` (one end passes, the other not) of the
    pairs ``pairs`` (point, parameter; a pair may come twice, a bracket on each side of its
    present value, each its own search) once Brent's method
    (:func:`~hydrocreep.engines.roots.brentq_bracket_arrays`) has narrowed it below
    :data:`_WIDTH` of its value. Brent's method converges superlinearly where the margin is
    smooth (some 6 assessments from a grid cell, where bisecting took 17 of three points each)
    and keeps the bracket where it is not. ``known``: the measure at ``left`` and ``right``
    where the caller has it. A step assesses each open bracket's point alone (``assess``:
    :func:`_assess_pairs` of the block), one parameter an assessment."""
    from hydrocreep.engines.roots import brentq_bracket_arrays

    def measure(rows: NDArray[np.intp], x: FloatArray) -> FloatArray:
        passing, margin = _assess_rows(assess, x[:, None], pairs[0][rows], pairs[1][rows])
        return _gate_measure(passing[:, 0], margin[:, 0], gates[pairs[0][rows]])

    root, at_root, other = brentq_bracket_arrays(measure, left, right, 0.0, _WIDTH, f_ends=known)
    return np.where(at_root >= 0.0, root, other)


def _gate_measure(passing: NDArray[np.bool_], margin: FloatArray, gate: FloatArray) -> FloatArray:
    """A signed measure of how far a point is from its gate [-]: at or above 0 exactly where it
    passes, ``d/(1 + |d|)`` of the margin's relative excess ``d = Z/Z0/gate - 1`` where that has
    the verdict's sign (bounded, so that a margin of -inf, a rotor that does not start, is -1
    and not a step Brent's interpolation cannot take), else the least number of the right sign."""
    with np.errstate(invalid="ignore"):
        excess = margin / gate - 1.0
        bounded = np.where(np.isfinite(excess), excess / (1.0 + np.abs(excess)), np.sign(excess))
    bounded = np.where(np.isnan(bounded), -1.0, bounded)
    tiny = np.finfo(float).smallest_subnormal
    return np.where(passing, np.maximum(bounded, 0.0), np.minimum(bounded, -tiny))


def _suggestions(
    parameters: Sequence[str], usable: NDArray[np.bool_], found: NDArray[np.bool_], boundary: FloatArray,
    boundary_margin: FloatArray, best_value: FloatArray, best_margin: FloatArray, present: FloatArray,
    gates: FloatArray,
) -> list[PointAdvice]:
    """Each point's suggestions (each argument (F, P), ``gates`` (F,)), design changes first,
    then those that reach the gate, then the smallest relative change (:func:`_size_of_change`;
    equal ones in the parameters' order); a parameter no value of whose range lets the rotor start
    is left out. Ordered for every point at once (a stable ``lexsort``), the block's columns
    in that order (:class:`~hydrocreep.studies.suggestions.SuggestionTable`), each point's
    suggestions made from its row of plain floats when first read."""
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.specfile.units import DIMENSIONS

    dimensions = [SWEEPABLE[path].dimension for path in parameters]
    units = [DIMENSIONS[dimension].si_unit if dimension else "1" for dimension in dimensions]
    operation = np.array([BY_PATH[path].kind == "operation" for path in parameters])
    value = np.where(found, boundary, best_value)
    margin = np.where(found, boundary_margin, best_margin)
    reaches = found | (margin >= gates[:, None])
    keep = usable & (found | np.isfinite(best_margin))   # else no value of its range lets the rotor start
    with np.errstate(all="ignore"):
        relative = value / present - 1.0
        size = _size_of_change(relative)
    order = np.lexsort((size, ~reaches, np.broadcast_to(operation, found.shape)), axis=-1)
    table = SuggestionTable(tuple(parameters), tuple(units), order,
                            *(np.take_along_axis(x, order, axis=-1) for x in (value, relative, reaches, margin, keep)))
    return [PointAdvice(table, point) for point in range(order.shape[0])]


def _size_of_change(relative_change: FloatArray) -> FloatArray:
    """How large each change is, for the order of the suggestions: ``|ln(1 + change)|`` to
    :data:`_ORDER_DECIMALS` decimals, so that changes equal but for rounding keep the
    parameters' order (the registry's). Some are equal exactly: the closed form's margin depends
    on the rotor inertia J and the oil volume V0 through J/V0 alone (so do Z of Eq. 25 and the
    damping ratio of Eq. 16), so raising J r-fold and lowering V0 r-fold pass together, and the
    two changes differ only in rounding."""
    return cast(FloatArray, np.round(np.abs(np.log1p(relative_change)), _ORDER_DECIMALS))


def _rising_to_the_end(evaluate: Any, grid: FloatArray, margins: FloatArray, index: NDArray[np.intp],
                       wanted: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The ``wanted`` pairs whose best grid value is an end of their range with the margin still
    rising into it: lower by more than rounding a relative :data:`_MAXIMUM_WIDTH` inside. The
    search for a maximum assumes the margin unimodal on the cell it refines; so there its
    maximum is the end itself, or within that width of it, which the search could not tell
    apart: the end is the answer, one assessment instead of the search's steps."""
    last = grid.shape[-1] - 1
    at_end: NDArray[np.bool_] = wanted & ((index == 0) | (index == last))
    if not at_end.any():
        return at_end
    end = np.take_along_axis(grid, index[..., None], axis=-1)[..., 0]
    inward = np.where(index == 0, 1.0, -1.0) * _MAXIMUM_WIDTH
    inside = np.exp(np.log(end) + inward)
    inside = np.where(at_end & (inside > grid[..., 0]) & (inside < grid[..., -1]), inside, end)
    near = evaluate(inside[..., None], at_end & (inside != end))[1][..., 0]
    best = np.take_along_axis(margins, index[..., None], axis=-1)[..., 0]
    with np.errstate(invalid="ignore"):
        rising: NDArray[np.bool_] = at_end & (inside != end) & (best - near > 64 * np.finfo(float).eps * np.abs(best))
    return rising


def _best(evaluations: tuple[Any, Any], grid: FloatArray, margins: FloatArray,
          wanted: NDArray[np.bool_]) -> tuple[FloatArray, FloatArray]:
    """The largest margin of each ``wanted`` (point, parameter) pair and where: the grid's best
    cell refined in the logarithm of the value by Brent's bounded method
    (:func:`hydrocreep.engines.extrema.bounded_maximum`), all pairs at once, each step assessing
    the pairs it advances alone. ``evaluations``: :func:`_evaluate` and :func:`_assess_pairs` of
    the block."""
    evaluate, assess = evaluations
    index = np.argmax(np.where(np.isnan(margins), -np.inf, margins), axis=-1)
    last = grid.shape[-1] - 1
    wanted = wanted & ~_rising_to_the_end(evaluate, grid, margins, index, wanted)
    a = np.log(np.take_along_axis(grid, np.maximum(index - 1, 0)[..., None], axis=-1)[..., 0])
    b = np.log(np.take_along_axis(grid, np.minimum(index + 1, last)[..., None], axis=-1)[..., 0])

    searched = np.nonzero(wanted)   # the search runs on these pairs alone, each on its own

    def at(x: FloatArray, where: NDArray[np.bool_]) -> FloatArray:   # the searched pairs' margins, NaN where not asked
        found, rows = np.full(x.size, np.nan), np.flatnonzero(where)
        if rows.size:
            found[rows] = _assess_rows(assess, np.exp(x[rows])[:, None], searched[0][rows], searched[1][rows])[1][:, 0]
        return found

    best_log, best = np.full(wanted.shape, np.nan), np.full(wanted.shape, np.nan)
    best_log[searched], best[searched] = bounded_maximum(at, a[searched], b[searched], np.ones(searched[0].size, dtype=bool),
                                                          _MAXIMUM_WIDTH, _MAXIMUM_STEPS)
    grid_best = np.take_along_axis(margins, index[..., None], axis=-1)[..., 0]
    grid_value = np.take_along_axis(grid, index[..., None], axis=-1)[..., 0]
    refined = np.where(wanted, best, -np.inf)
    refined_value = np.exp(best_log)
    better = refined > grid_best
    return np.where(better, refined, grid_best), np.where(better, refined_value, grid_value)


def advised_parameters(spec: DesignSpec) -> tuple[str, ...]:
    """The parameters a spec's advice may move: its ``advise.parameters``, else every advisable
    one (:data:`ADVISABLE`); a throttle's load flow is the throttle's, not a parameter.

    Parameters
    ----------
    spec
        DesignSpec, the validated spec

    Returns
    -------
    parameters : tuple[str, ...]
        spec paths, in the order given
    """
    throttle = spec.load.type == "throttle"
    return tuple(p for p in (spec.advise.parameters or ADVISABLE) if not (throttle and p == "load_flow"))


def advice_bounds(spec: DesignSpec) -> dict[str, tuple[float, float]]:
    """The ranges advice stays in beyond each field's own (SI): the spec's ``advise.bounds``, and
    for an operating field its ``rating:`` range (the machine is not rated outside it).

    Parameters
    ----------
    spec
        DesignSpec, the validated spec

    Returns
    -------
    bounds : dict[str, tuple[float, float]]
        spec path -> (low, high), SI as the spec writes the field
    """
    bounds = dict(spec.advise.bounds_si())
    if spec.rating is not None:
        for path in ("supply_pressure", "swash_angle"):
            low, high = getattr(spec.rating, path)
            given = bounds.get(path, (-math.inf, math.inf))
            bounds[path] = (max(low, given[0]), min(high, given[1]))
    return bounds

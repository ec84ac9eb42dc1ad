"""Advice that makes the rotor start: a suggestion meets the margin's gate, but a point also
fails the gate where the pistons facing port A cannot break the rotor away at some rotor angle
(rule ``cannot-start``). A suggested value at which the rotor still cannot start everywhere is
moved on, in the direction of the change, to where it starts at every angle, and kept only if
the margins still meet their gates there at the gating fidelity; where nothing within the
parameter's limits starts it (the rotor inertia, the oil volume, the loss coefficients: the
torque at rest does not depend on them), the suggestion is dropped. Advice never names a value
that fails the point another way.

Where the rotor starts is the start-up's own test
(:func:`~hydrocreep.model.startability.at_rest_fraction`, no angle blocked). The static friction
has it in closed form: the least torque of the pistons at rest, which T_s does not change. Any
other parameter the start-up reads (:data:`~hydrocreep.model.startability.AT_REST_FIELDS`) is
bisected between the suggested value and the end of its range; one it does not read leaves the
point's own start-up as judge found it. All the suggestions of a judgement are tested together,
a parameter's at once.

A point that passes on its verdict and margins but cannot start (it fails ``cannot-start``
alone, so the margin's advice has nothing to move) is advised from its present values: for each
advised parameter the start-up at rest reads (T_s, the swash angle, the supply pressure), the
value nearest its own at which the rotor starts at every angle, kept where the margins still
meet their gates there (:func:`_start_only_advice`).
"""

from __future__ import annotations

import dataclasses
import math
from collections import defaultdict
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hydrocreep.model.assessment import assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, point_of, rows_of, scalar
from hydrocreep.model.parameters import SWEEPABLE, with_role, with_values
from hydrocreep.model.startability import AT_REST_FIELDS, at_rest_fraction, at_rest_startability

if TYPE_CHECKING:
    from hydrocreep.gate.results import DesignJudgement
    from hydrocreep.model.modes import Fidelity

__all__ = ["startable_advice"]

_Point = tuple[Transformer, Fluid, OperatingConditions]
FloatArray = NDArray[np.float64]

#: Halvings of the bracket between a value that cannot start and one that can: to 2^-40 of the
#: bracket, 1e-12 of it (the value is reported to four digits; each halving is one batched test
#: of every suggestion of the parameter, about 1 ms).
_HALVINGS = 40
#: Brent's relative tolerance where the measure is continuous (:func:`_bisected`): 1e-12 of the value.
_ROOT_RTOL = 1e-12
_STATIC_FRICTION = "transformer.static_friction_torque"


@dataclasses.dataclass(frozen=True)
class _Asked:
    """One suggestion to test: its design, point (index into the judgement's inputs, and in its
    design), position among the point's suggestions, and the suggestion."""

    design: DesignJudgement
    row: int
    index: int
    position: int
    suggestion: Any

    @property
    def key(self) -> tuple[int, int, int]:
        return id(self.design), self.index, self.position


def startable_advice(judgements: list[DesignJudgement], inputs: _Point, counts: list[int], fidelity: Fidelity) -> None:
    """Each suggestion that reaches the gate, at a point that does not pass on its verdict and
    margins, moved to where the rotor also starts at every rotor angle, or dropped (in place:
    ``design.advice``). The advice of a point that passes on them says where its margin is lost,
    and stays as it is.

    Parameters
    ----------
    judgements
        list of DesignJudgement, the designs judged and advised
    inputs
        Transformer, Fluid, OperatingConditions: every point of every design (SI; arrays of the points)
    counts
        each design's number of points
    fidelity
        the gating fidelity, whose margins a moved value must still meet
    """
    asked = _asked(judgements, counts)
    moved: dict[tuple[int, int, int], float | None] = {}
    for parameter, group in _by_parameter(asked).items():
        quantity = SWEEPABLE[parameter]
        if (quantity.target, quantity.field) not in AT_REST_FIELDS:   # the start-up stays the point's own
            moved.update((a.key, None) for a in group if not a.design.starts_everywhere(a.index))
            continue
        rows = np.array([a.row for a in group], dtype=np.intp)
        values = np.array([a.suggestion.value for a in group], dtype=float)
        blocked = ~_starts(inputs, rows, parameter, values)
        if blocked.any():
            found = _start_values(inputs, [a for a, b in zip(group, blocked) if b], parameter)
            moved.update(zip((a.key for a, b in zip(group, blocked) if b), found))
    checked = [(a, value) for a in asked if (value := moved.get(a.key)) is not None]
    for (a, _), passes in zip(checked, _margins_pass(inputs, checked, fidelity)):
        if not passes:
            moved[a.key] = None
    _replace(judgements, moved)
    _start_only_advice(judgements, inputs, counts, fidelity)


def _start_only_advice(judgements: list[DesignJudgement], inputs: _Point, counts: list[int], fidelity: Fidelity) -> None:
    """Advice for the points that pass on their verdict and margins but cannot start at some
    rotor angle (they fail ``cannot-start`` alone, and the margin's advice has nothing to move):
    for each advised parameter the start-up at rest reads, the value nearest the present one at
    which the rotor starts at every angle, kept where the margins still meet their gates there
    at the gating fidelity (in place: ``design.advice``, design changes first, then the smallest
    change, as the margin's advice orders them)."""
    from hydrocreep.studies.advice import advised_parameters

    points = _start_only(judgements, counts)
    asked: list[tuple[_Asked, float]] = []
    for parameter in _START_PARAMETERS:
        members = [(design, row, index) for design, row, index in points
                   if parameter in advised_parameters(design.loaded.spec)]
        if members:
            asked += _start_candidates(inputs, members, parameter)
    kept: dict[tuple[int, int], list[Any]] = defaultdict(list)
    for (a, value), passes in zip(asked, _margins_pass(inputs, asked, fidelity)):
        if passes:
            kept[id(a.design), a.index].append(a.suggestion.moved_to(value, confirmed=None if fidelity == "linear" else True))
    for design, _, index in points:
        suggestions = kept.get((id(design), index), [])
        suggestions.sort(key=lambda s: (s.kind == "operation", abs(math.log1p(s.relative_change))))
        design.advice[design.point_name(index)] = suggestions


#: The advisable parameters the start-up at rest reads (:data:`AT_REST_FIELDS`), in the
#: registry's order: the static friction, the swash angle and the supply pressure.
_START_PARAMETERS = tuple(q.path for q in with_role("advice") if (q.target, q.field) in AT_REST_FIELDS)


def _start_only(judgements: list[DesignJudgement], counts: list[int]) -> list[tuple[DesignJudgement, int, int]]:
    """The points that fail ``cannot-start`` and pass on their verdict and margins: (design, row
    in the judgement's inputs, index in the design)."""
    from hydrocreep.gate.rules import verdicts_passed

    found, offset = [], 0
    for design, count in zip(judgements, counts):
        blocked = [index for index in range(count) if not design.passed[index] and not design.starts_everywhere(index)]
        if blocked:
            on_margins = verdicts_passed(design, np.array(blocked, dtype=np.intp))
            found += [(design, offset + index, index) for index, passes in zip(blocked, on_margins.tolist()) if passes]
        offset += count
    return found


def _start_candidates(inputs: _Point, members: list[tuple[DesignJudgement, int, int]],
                      parameter: str) -> list[tuple[_Asked, float]]:
    """For each point, the value of ``parameter`` nearest its present one at which the rotor
    starts at every angle (a suggestion at the present value, and that value; none where no
    value of the parameter's range starts it): the static friction's in closed form (the least
    torque at rest), any other's bisected toward whichever end of its range starts it, the
    nearer where both do."""
    from hydrocreep.specfile.units import DIMENSIONS
    from hydrocreep.studies.suggestions import Suggestion

    quantity = SWEEPABLE[parameter]
    rows = np.array([row for _, row, _ in members], dtype=np.intp)
    present = _present(inputs, rows, quantity)
    ends = np.array([_ends(inputs, design, row, parameter) for design, row, _ in members], dtype=float)
    if parameter == _STATIC_FRICTION:   # the least torque at rest, which T_s does not change
        found = _least_torques(inputs, rows, present)
        inside = np.isfinite(found) & (found < present) & (ends[:, 0] <= found)
        inside[inside] = _starts(inputs, rows[inside], parameter, found[inside])
        found = np.where(inside, found, np.nan)
    else:
        found = _nearest_start(inputs, rows, parameter, present, ends)
    found = _into_start(inputs, rows, parameter, found, present, ends)
    unit = DIMENSIONS[quantity.dimension].si_unit if quantity.dimension else "1"
    asked: list[tuple[_Asked, float]] = []
    for (design, row, index), value, now in zip(members, found.tolist(), present.tolist()):
        if math.isfinite(value):
            at_present = Suggestion(parameter, now, unit, 0.0, True, design.min_margin)
            asked.append((_Asked(design, row, index, len(asked), at_present), value))
    return asked


def _asked(judgements: list[DesignJudgement], counts: list[int]) -> list[_Asked]:
    """The suggestions that reach the gate at the points that fail on their verdict or margins."""
    from hydrocreep.gate.rules import verdict_passed

    found = []
    offset = 0
    for design, count in zip(judgements, counts):
        for index, suggestions in design.advised():
            if not verdict_passed(design, index):
                found += [_Asked(design, offset + index, index, position, s) for position, s in enumerate(suggestions)
                          if s.reaches_gate]
        offset += count
    return found


def _by_parameter(asked: list[_Asked]) -> dict[str, list[_Asked]]:
    groups: dict[str, list[_Asked]] = defaultdict(list)
    for a in asked:
        groups[a.suggestion.parameter].append(a)
    return groups


def _replace(judgements: list[DesignJudgement], moved: dict[tuple[int, int, int], float | None]) -> None:
    """Each design's advice with the moved suggestions at their new values and the dropped left
    out (:meth:`~hydrocreep.gate.results.DesignJudgement.revise_advice`)."""
    revised: dict[int, dict[tuple[int, int], float | None]] = defaultdict(dict)
    for (owner, index, position), value in moved.items():   # owner: id() of the design
        revised[owner][index, position] = value
    for design in judgements:
        design.revise_advice(revised.get(id(design), {}))


def _changed(inputs: _Point, rows: NDArray[np.intp], parameter: str, values: FloatArray) -> _Point:
    """The points ``rows`` of ``inputs`` with ``parameter`` set to ``values`` (SI, one a row)."""
    points = (rows_of(inputs[0], rows), rows_of(inputs[1], rows), rows_of(inputs[2], rows))
    return with_values(points, [(SWEEPABLE[parameter], values)])


def _fractions(inputs: _Point, rows: NDArray[np.intp], parameter: str, values: FloatArray) -> FloatArray:
    """The share of the rotor angles at which each changed point cannot start (NaN: not judged)."""
    transformer, fluid, conditions = _changed(inputs, rows, parameter, values)
    with np.errstate(all="ignore"):
        assessment = assess_points(transformer, fluid, conditions)
    return np.ravel(at_rest_fraction(assessment, transformer, conditions))


def _starts(inputs: _Point, rows: NDArray[np.intp], parameter: str, values: FloatArray) -> NDArray[np.bool_]:
    """Whether each changed point starts at every rotor angle."""
    starting: NDArray[np.bool_] = _fractions(inputs, rows, parameter, values) == 0.0
    return starting


def _start_values(inputs: _Point, group: list[_Asked], parameter: str) -> list[float | None]:
    """Where each suggestion's point starts at every angle, from its value on toward the end of
    the parameter's range in its change's direction; None where it does not start even there."""
    rows = np.array([a.row for a in group], dtype=np.intp)
    values = np.array([a.suggestion.value for a in group], dtype=float)
    limits = np.array([_limit(inputs, a) for a in group], dtype=float)
    ends = np.column_stack([np.minimum(limits, values), np.maximum(limits, values)])
    ok = np.isfinite(limits)
    ok[ok] = _starts(inputs, rows[ok], parameter, limits[ok])
    done = np.zeros(len(group), dtype=bool)
    if parameter == _STATIC_FRICTION:   # the least torque at rest, which T_s does not change
        least = _least_torques(inputs, rows, values)
        inside = ok & np.isfinite(least) & (np.minimum(limits, values) <= least) & (least <= np.maximum(limits, values))
        inside[inside] = _starts(inputs, rows[inside], parameter, least[inside])
        limits, done = np.where(inside, least, limits), inside
    halve = ok & ~done
    if halve.any():
        limits[halve] = _bisected(inputs, rows[halve], parameter, values[halve], limits[halve])
    if ok.any():
        limits[ok] = _into_start(inputs, rows[ok], parameter, limits[ok], values[ok], ends[ok])
    return [float(value) if k else None for value, k in zip(limits, ok)]


def _into_start(inputs: _Point, rows: NDArray[np.intp], parameter: str, edge: FloatArray, failing: FloatArray,
                ends: FloatArray) -> FloatArray:
    """Each value ``edge`` at which the rotor just starts at every angle (its least torque at rest
    T_s itself, or Brent's crossing) moved a relative :data:`~hydrocreep.studies.advice.EDGE_STEP`
    further from ``failing`` (a value at which it cannot start), where that stays within ``ends``
    (``(points, 2)``, the range) and still starts: on the edge itself, a value written as printed,
    to four digits, may lie on the side that cannot start (12.9545 N*m printed 12.95 happens to
    lie below it; 12.9561 printed 12.96 would not). NaN stays NaN."""
    from hydrocreep.studies.advice import EDGE_STEP

    moved = edge * (1.0 + np.sign(edge - failing) * EDGE_STEP)
    keep = np.isfinite(moved) & (ends[:, 0] <= moved) & (moved <= ends[:, 1])
    keep[keep] = _starts(inputs, rows[keep], parameter, moved[keep])
    return np.where(keep, moved, edge)


def _present(inputs: _Point, rows: NDArray[np.intp], quantity: Any) -> FloatArray:
    """The quantity's present value at each of ``rows`` (SI, as the spec writes it)."""
    points = (rows_of(inputs[0], rows), rows_of(inputs[1], rows), rows_of(inputs[2], rows))
    return np.broadcast_to(np.asarray(quantity.value_in(points), dtype=float), rows.shape).copy()


def _nearest_start(inputs: _Point, rows: NDArray[np.intp], parameter: str, present: FloatArray,
                   ends: FloatArray) -> FloatArray:
    """Each point's value of ``parameter`` nearest ``present`` (at which it cannot start) that
    starts it at every angle, toward whichever end of its range (``ends``, (points, 2)) starts
    it, the nearer in ln of the value where both do; NaN where neither does."""
    best, size = np.full(rows.size, np.nan), np.full(rows.size, np.inf)
    for end in ends.T:
        ok = np.isfinite(end) & (end != present)
        ok[ok] = _starts(inputs, rows[ok], parameter, end[ok])
        if not ok.any():
            continue
        value = _bisected(inputs, rows[ok], parameter, present[ok], end[ok])
        with np.errstate(all="ignore"):
            change = np.abs(np.log(value / present[ok]))
        nearer = ~(change >= size[ok])
        best[np.flatnonzero(ok)[nearer]] = value[nearer]
        size[np.flatnonzero(ok)[nearer]] = change[nearer]
    return best


def _bisected(inputs: _Point, rows: NDArray[np.intp], parameter: str, fails: FloatArray, passes: FloatArray) -> FloatArray:
    """Between a value at which each point cannot start (``fails``) and one at which it starts
    at every angle (``passes``), the value nearest the crossing that starts, to 1e-12 of the
    value: Brent's method on the pistons' least torque at rest less T_s (:func:`_torque_reserve`,
    continuous in the value: the least over the rotor angles of torques continuous in it), some
    ten tests where halving the bracket to the same width took 40; the end of Brent's last
    bracket that starts by the rule's own test (:func:`_starts`), and where neither does (the
    two measures differ within rounding of the crossing) the bracket halved
    :data:`_HALVINGS` times on that test."""
    from hydrocreep.engines.roots import brentq_bracket_arrays

    def reserve(members: NDArray[np.intp], values: FloatArray) -> FloatArray:
        return _torque_reserve(inputs, rows[members], parameter, values)

    ends = (reserve(np.arange(rows.size), fails), reserve(np.arange(rows.size), passes))
    found = passes.copy()
    signed = (ends[0] < 0.0) & (ends[1] >= 0.0)
    if signed.any():
        (members,) = np.nonzero(signed)
        root, at_root, other = brentq_bracket_arrays(lambda k, x: reserve(members[k], x), fails[signed],
                                                     passes[signed], 0.0, _ROOT_RTOL,
                                                     f_ends=(ends[0][signed], ends[1][signed]))
        found[signed] = np.where(at_root >= 0.0, root, other)
    checked = signed.copy()
    checked[signed] = _starts(inputs, rows[signed], parameter, found[signed])
    halve = ~checked
    if halve.any():
        fails, passes = fails[halve], passes[halve]
        for _ in range(_HALVINGS):
            middle = 0.5 * (fails + passes)
            starting = _starts(inputs, rows[halve], parameter, middle)
            passes, fails = np.where(starting, middle, passes), np.where(starting, fails, middle)
        found[halve] = passes
    return found


def _torque_reserve(inputs: _Point, rows: NDArray[np.intp], parameter: str, values: FloatArray) -> FloatArray:
    """Each changed point's least torque of the pistons facing A at rest at zero load pressure
    less its T_s [N*m]: at or above 0 where it starts at every angle."""
    least, static_friction = _least_torque_and_friction(inputs, rows, parameter, values)
    return least - static_friction


def _least_torques(inputs: _Point, rows: NDArray[np.intp], values: FloatArray) -> FloatArray:
    """Each point's least torque of the pistons facing A at rest at zero load pressure [N*m]
    (:attr:`~hydrocreep.model.startability.Startability.worst_torque`): the largest T_s at which
    it starts at every angle."""
    return _least_torque_and_friction(inputs, rows, _STATIC_FRICTION, values)[0]


def _least_torque_and_friction(inputs: _Point, rows: NDArray[np.intp], parameter: str,
                               values: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Each changed point's least torque of the pistons facing A at rest at zero load pressure,
    and its T_s [N*m]."""
    transformer, fluid, conditions = _changed(inputs, rows, parameter, values)
    with np.errstate(all="ignore"):
        at_rest = at_rest_startability(assess_points(transformer, fluid, conditions), transformer, conditions)
    least = np.asarray(at_rest.worst_torque, dtype=float)
    return least, np.broadcast_to(np.asarray(transformer.static_friction_torque, dtype=float), least.shape)


def _limit(inputs: _Point, a: _Asked) -> float:
    """The end of the suggestion's parameter's range in its change's direction (its limits, the
    spec's advice bounds), SI."""
    s = a.suggestion
    low, high = _ends(inputs, a.design, a.row, s.parameter)
    present = s.value / (1.0 + s.relative_change)
    return low if s.value < present else high


def _ends(inputs: _Point, design: DesignJudgement, row: int, parameter: str) -> tuple[float, float]:
    """The ends of the range advice may move ``parameter`` in at the point ``row`` (its limits,
    within the spec's advice bounds), SI."""
    from hydrocreep.studies.advice import advice_bounds, field_limits

    low, high = (float(end) for end in field_limits(parameter, scalar(point_of(inputs[0], row).wrap_angle_T)))
    bound = advice_bounds(design.loaded.spec).get(parameter, (-math.inf, math.inf))
    return max(low, bound[0]), min(high, bound[1])


def _margins_pass(inputs: _Point, checked: list[tuple[_Asked, float]], fidelity: Fidelity) -> list[bool]:
    """Whether each moved point meets the verdict's and margins' gates at ``fidelity``, as advice
    is confirmed: the closed form's verdict and both margins at linear; at nonlinear the exact
    engine's start-up with the impulse scaled by the gate, all at once
    (:func:`~hydrocreep.engines.fidelity.nonlinear_passes_all`); the discrete pistons' check of
    advice at piston (:func:`~hydrocreep.engines.fidelity.piston_passes`)."""
    from hydrocreep.engines.fidelity import nonlinear_passes_all, piston_passes
    from hydrocreep.gate.rules import margins_passed
    from hydrocreep.model.startability import averaged_breakaway_margins

    if not checked:
        return []
    if fidelity == "piston":
        return [piston_passes(*with_values((point_of(inputs[0], a.row), point_of(inputs[1], a.row),
                                            point_of(inputs[2], a.row)), [(SWEEPABLE[a.suggestion.parameter], value)]),
                              a.design.loaded.spec.load.cavitation_model, gate=a.design.min_margin)
                for a, value in checked]
    found = [False] * len(checked)
    for parameter, members in _members_by_parameter(checked).items():
        pairs = [checked[k] for k in members]
        rows = np.array([a.row for a, _ in pairs], dtype=np.intp)
        transformer, fluid, conditions = _changed(inputs, rows, parameter, np.array([v for _, v in pairs]))
        gates = [a.design.min_margin for a, _ in pairs]
        if fidelity != "linear":
            passes = nonlinear_passes_all(transformer, fluid, conditions, gates,
                                          [a.design.loaded.spec.load.cavitation_model for a, _ in pairs])
        else:
            assessment = assess_points(transformer, fluid, conditions)
            breakaway = averaged_breakaway_margins(assessment, transformer, conditions)
            passes = margins_passed(list(np.ravel(assessment.verdicts())), np.ravel(assessment.margin),
                                    ["creep"] * len(pairs), np.ravel(breakaway), gates,
                                    [a.design.min_breakaway_margin for a, _ in pairs])
        for k, p in zip(members, passes):
            found[k] = bool(p)
    return found


def _members_by_parameter(checked: list[tuple[_Asked, float]]) -> dict[str, list[int]]:
    """The positions in ``checked`` of each parameter's suggestions (each is answered at its own
    position: two points' suggestions of different parameters may share their ``key``)."""
    groups: dict[str, list[int]] = defaultdict(list)
    for k, (a, _) in enumerate(checked):
        groups[a.suggestion.parameter].append(k)
    return groups

"""Verdicts and margins of higher fidelity than the paper's closed form, for ``judge --fidelity``.

``nonlinear``: each point through the exact engine (:mod:`hydrocreep.engines.exact`)
with the cavitation model its load declares (``cavity``, mass-conserving, by default), from the
start state for three natural periods: long enough for the first trough (about half a damped
period after the first peak) and, when the rotor sticks, for the restart that follows. The
rotor creeps when it stops; it is stable when it runs through the horizon without a stop.

``piston``: the same with the N pistons resolved (:mod:`hydrocreep.engines.numerical`). With discrete
pistons the start-up depends on the rotor angle at breakaway, through the displacement ripple,
and the pattern repeats every pitch 2 pi/N. The verdict is that of the worst angle: the one
whose first trough (the first minimum after the first peak) is deepest relative to the steady
speed, found on a grid of :data:`ANGLE_GRID` angles a pitch and refined by golden section between
the neighbours of the deepest. Angles at which the pistons facing port A cannot overcome the
static friction are found from the displacements alone (:func:`no_breakaway_angles`): a rotor
resting there never starts, so such a point is ``no-breakaway``, never stable.

**One margin at every fidelity** (docs/derivations.md, section 12): the margin k* is the factor
by which the breakaway impulse ``T_s - T_c`` may grow, everything else as the point has it (T_c
included; the start state follows the impulse through Eq. 12 at rest), before the start-up first
reaches zero speed within the horizon. At linear fidelity it is the paper's Z/Z0 exactly (Z is
proportional to 1/(T_s - T_c), Z0 does not depend on it). On an engine it is found by bisection;
an engine cannot start a rotor beyond the breakaway limit, the impulse at which the start pressure
reaches 0 (``|V_A| P_A (1 - C_f)/2pi``); where no impulse up to it makes the start-up stop, the
margin is that limit, ``limited_by = "breakaway"``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from hydrocreep.model import back_pressure, dynamics
from hydrocreep.model.assessment import STARTING, VERDICTS, CreepAssessment, Verdict, assess_points
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer, point_of, rows_of
from hydrocreep.model.modes import FIDELITIES, Cavitation, Fidelity, LoadModel

if TYPE_CHECKING:
    from hydrocreep.engines.searches import Probes, Staged

__all__ = [
    "ANGLE_GRID",
    "CLUSTER_BLOCK",
    "FIDELITIES",
    "HORIZON_PERIODS",
    "LIMIT_GAP",
    "MARGIN_RTOL",
    "STARTING",
    "EngineJudgement",
    "breakaway_limit",
    "engine_margin",
    "engine_margins",
    "fidelity_judgements",
    "fidelity_verdicts",
    "first_trough",
    "gate_speeds",
    "margin_search",
    "no_breakaway_angles",
    "nonlinear_judgement",
    "nonlinear_judgements",
    "nonlinear_judgements_staged",
    "nonlinear_passes",
    "nonlinear_passes_all",
    "nonlinear_verdict_codes",
    "nonlinear_verdicts",
    "piston_judgement",
    "piston_judgements",
    "piston_passes",
    "piston_start",
    "piston_verdicts",
    "throttle_judgement",
    "throttle_verdict",
    "worst_angle",
]

#: Start angles a pitch in the first pass of the worst-angle search.
ANGLE_GRID = 8
_GOLDEN_STEPS = 12
#: How long the nonlinear check simulates, in natural periods 2 pi/omega_n.
HORIZON_PERIODS = 3.0
#: Relative width to which an engine's margin k* is bisected: the tables print three digits,
#: and the gate's own decision is one simulation at ``min_margin`` itself (:func:`engine_margin`).
MARGIN_RTOL = 1e-4
#: How far below the breakaway limit [relative] the margin's search goes at most: at the limit
#: the start pressure is the cavitation floor itself, and within ~1e-11 of it (start pressures of
#: ~1e-5 Pa on the prototype, whose P_B falls below the floor in ~1e-17 s, inside the engine's
#: start guard) the exact engine misses the load's first fall to the floor and the start-up that
#: stops just below is taken not to (tests/test_uncertainty_engine.py); 1e-6 keeps the start
#: pressure some six orders above that, and moves a margin limited by breakaway by 1e-6.
LIMIT_GAP = 1e-6
#: Below this factor of the impulse a start-up that still stops is given margin 0.
_SMALLEST_MARGIN = 1e-6
#: The most integrator steps, and solves, of one point's judgement with discrete pistons (its
#: worst-angle search and margin together, or a suggestion's check): some 40 start-ups of
#: about 100 steps each on the shipped designs, so 50 times the work of a typical point,
#: about 25 s of computing; a point that needs more is refused, at its line, not judged.
PISTON_STEPS = 200_000
PISTON_SOLVES = 100_000


@dataclass(frozen=True)
class EngineJudgement:
    """One point judged on an engine: verdict, margin k* [-] and what limits it (``creep``,
    ``breakaway``, or ``""`` where there is no start-up); with pistons the worst breakaway
    angle [rad] and the angle ranges [rad, within one pitch] where the rotor cannot break away."""

    verdict: Verdict
    margin: float = math.nan
    limited_by: str = ""
    angle: float = math.nan
    no_breakaway: tuple[tuple[float, float], ...] = ()
    no_breakaway_fraction: float = 0.0
    #: the breakaway margin [-]: the factor on the impulse at which the rotor could no longer break
    #: away (:func:`breakaway_limit`; with pistons, at the worst angle); NaN without a start-up
    breakaway_margin: float = math.nan
    #: why the point could not be judged (its work reached :data:`PISTON_STEPS`); "" if it was
    refused: str = ""


def start_up_horizon(natural_frequency: Any) -> Any:
    """The simulated time [s] of a check: :data:`HORIZON_PERIODS` natural periods (a float or an array).

    Parameters
    ----------
    natural_frequency
        omega_n (Eq. 15), [rad/s], a float or an array

    Returns
    -------
    horizon : Any
        the simulated time, [s], of the shape of ``natural_frequency``
    """
    return HORIZON_PERIODS * 2.0 * math.pi / natural_frequency


def _pitch(transformer: Transformer) -> float:
    """The piston pitch 2 pi/N [rad], the period of the start-up in the breakaway angle."""
    return 2.0 * math.pi / int(np.asarray(transformer.piston_count))


def engine_margin(stops: Callable[[float], bool], limit: float, rtol: float = MARGIN_RTOL,
                  gate: float | None = None) -> tuple[float, str]:
    """(k*, what limits it) for ``stops(k)``, whether the start-up with the impulse scaled by k
    stops, taken to be monotone in k (a larger impulse overshoots further: Z falls as 1/k); the
    impulse may grow at most to ``limit``. The search is :func:`margin_search`'s.

    Parameters
    ----------
    stops
        ``stops(k)``, whether the start-up with the breakaway impulse scaled by k [-] stops
    limit
        the largest factor the impulse may grow to (:func:`breakaway_limit`), [-]
    rtol
        the search's relative width in k, [-]
    gate
        the ``min_margin`` tried first, [-], or None

    Returns
    -------
    margin : float
        k*, the largest factor known not to stop, [-]
    limited_by : str
        what limits it, ``creep`` or ``breakaway``
    """
    search = margin_search(limit, rtol, gate)   # one value a round: sent bools, it never asks a pair
    try:
        factor = next(search)
        while True:
            assert not isinstance(factor, tuple)
            factor = search.send(stops(factor))
    except StopIteration as finished:
        result: tuple[float, str] = finished.value
        return result


def margin_search(limit: float, rtol: float = MARGIN_RTOL, gate: float | None = None,
                  together: bool = False) -> Probes[tuple[float, str]]:
    """The search of :func:`engine_margin` as a generator: it yields each factor k to try, is
    sent whether the start-up with the impulse scaled by k stops (a bool, or the engine's signed
    least speed, :mod:`hydrocreep.engines.searches`), and returns (k*, what limits it), so that
    many points' searches can advance together (:func:`engine_margins`).

    k = 1 and the ``gate`` (``min_margin``) are tried first (``together``: in one round, for an
    engine whose cost is a call's, not a start-up's), so that the verdict and the gate's
    decision are each one simulation's, exact; the bracket they leave is widened by doubling or
    halving, then narrowed in ln k to ``rtol``: by interpolating the measure where one was sent
    (:meth:`~hydrocreep.engines.searches.Bracket.paired`), else by bisection. Returns the largest k known not to stop: below 1 exactly when the
    point creeps, at least the gate exactly when it passes. It is limited by ``breakaway``
    wherever no stop was found below the limit: the bracket's upper end is still the limit
    itself (a start-up that stops only at the limit, where the start pressure is 0 to rounding,
    is no creep boundary).

    Parameters
    ----------
    limit
        the largest factor the impulse may grow to (:func:`breakaway_limit`), [-]
    rtol
        the search's relative width in k, [-]
    gate
        the ``min_margin`` tried first, [-], or None
    together
        whether k = 1 and the gate are tried in one round

    Yields
    ------
    k : float | tuple[float, ...]
        a factor on the breakaway impulse to try, [-], or a tuple of them

    Receives
    --------
    stops
        whether the start-up stops (bool), or the engine's signed least speed, [rad/s]; a tuple for a tuple

    Returns
    -------
    margin : k*, the largest factor known not to stop, [-]
    limited_by : what limits it, ``creep`` or ``breakaway``
    """
    from hydrocreep.engines.searches import Bracket

    top = limit * (1.0 - LIMIT_GAP)   # at the limit itself the start pressure is the floor
    if not top > 0.0:
        return 0.0, "breakaway"
    bracket = Bracket(0.0, math.inf, high_stops=True)   # the largest k known not to stop, the least known to stop
    anchors = tuple(sorted({min(anchor, top) for anchor in (1.0, gate if gate is not None and gate > 0 else 1.0)}))
    if together:
        yield from bracket.probes(anchors)
    for anchor in anchors if not together else ():
        yield from bracket.probe(anchor)
    while bracket.high == math.inf:
        if bracket.low >= top:
            return top, "breakaway"
        yield from _widened(bracket, min(2.0 * bracket.low, top), top)
    while bracket.low == 0.0:
        if bracket.high < _SMALLEST_MARGIN:
            return 0.0, "creep"
        yield from _widened(bracket, bracket.high / 2.0, top)

    def narrow() -> bool:
        return not bracket.high / bracket.low - 1.0 > rtol

    if bracket.measured:
        yield from bracket.paired(math.log, math.exp, 0.25 * math.log1p(rtol), narrow)
    while not narrow():
        yield from bracket.probe(math.sqrt(bracket.low * bracket.high))
    return bracket.low, "breakaway" if bracket.high >= top else "creep"


#: The relative spacing of the pair tried around a margin's extrapolated crossing.
_WIDENING_PAIR = 0.05


def _widened(bracket: Any, furthest: float, top: float) -> Probes[None]:
    """One step of a margin's search before it has a bracket (every k tried stops, or none):
    where the known end and the point beside it (:attr:`~hydrocreep.engines.searches.Bracket.previous`)
    have measures, a pair :data:`_WIDENING_PAIR` apart around the crossing extrapolated through
    them in ln k (:func:`~hydrocreep.engines.searches.inverse_interpolation`), no further out than
    ``furthest``; else ``furthest`` alone (the doubling or halving)."""
    from hydrocreep.engines.searches import inverse_interpolation

    downward = bracket.low == 0.0
    end, at_end = (bracket.high, bracket.at_high) if downward else (bracket.low, bracket.at_low)
    beside = bracket.previous
    if beside is not None and not isinstance(beside[1], bool) and not isinstance(at_end, bool) and beside[0] > 0.0:
        x = inverse_interpolation([(math.log(beside[0]), beside[1]), (math.log(end), at_end)])
        if math.isfinite(x) and ((x < math.log(end)) if downward else (x > math.log(end))):
            k = math.exp(max(x, math.log(furthest)) if downward else min(x, math.log(furthest)))
            pair = (k * (1.0 - _WIDENING_PAIR), k) if downward else (k, min(k * (1.0 + _WIDENING_PAIR), top))
            yield from bracket.probes(tuple(sorted(set(pair))))
            return
    yield from bracket.probe(furthest)


def engine_margins(stops: Callable[[np.ndarray, np.ndarray], np.ndarray], limits: Sequence[float],
                   gates: Sequence[float | None], rtol: float = MARGIN_RTOL) -> list[tuple[float, str]]:
    """:func:`engine_margin` of many points at once: ``stops(points, factors)`` says for each
    point (an index array) whether its start-up with the impulse scaled by its factor stops; each
    round asks it once for every point whose search goes on, so each point's search is the one
    it would run alone (:func:`hydrocreep.engines.searches.advance_together`).

    Parameters
    ----------
    stops
        ``stops(points, factors)`` -> whether each start-up stops (bool array), or the engine's
        signed least speeds, [rad/s]; factors [-]
    limits
        each point's largest factor (:func:`breakaway_limit`), [-]
    gates
        each point's ``min_margin`` tried first, [-], or None
    rtol
        the searches' relative width in k, [-]

    Returns
    -------
    margins : list[tuple[float, str]]
        list of (k* [-], what limits it), one a point, in order
    """
    from hydrocreep.engines.searches import advance_together

    return advance_together([margin_search(limit, rtol, gate) for limit, gate in zip(limits, gates)], stops,
                            ("margins k* on the exact engine", "points"))


def breakaway_limit(system: Any) -> float:
    """The factor on the breakaway impulse at which the start pressure of Eq. 12 at rest falls
    to the cavitation floor, 0 without a back pressure (a :class:`~hydrocreep.engines.exact.SlideSystem`;
    :func:`hydrocreep.model.dynamics.breakaway_limit`): beyond it the rotor cannot break away.

    Parameters
    ----------
    system
        SlideSystem, the point's constants (SI)

    Returns
    -------
    limit : float
        the factor on the breakaway impulse at the cavitation floor, [-]
    """
    if not system.impulse_torque > 0:
        return math.inf
    return float(dynamics.breakaway_limit(system.a, system.supply_pressure, system.mechanical_loss,
                                          system.impulse_torque, system.b, system.floor))


def _scaled(system: Any, factor: float) -> Any:
    return dataclasses.replace(system, impulse_torque=factor * system.impulse_torque)


def nonlinear_judgement(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                        cavitation: Cavitation = Cavitation.CAVITY, with_margin: bool = True,
                        gate: float | None = None, shortcut: bool = True) -> EngineJudgement:
    """Verdict and margin of one point (scalar inputs) on the exact engine (``gate``:
    the ``min_margin`` the margin is compared with, :func:`engine_margin`); without
    ``with_margin`` the verdict alone (one simulation instead of the search's ~7). The one
    point of :func:`nonlinear_judgements`, so that a point's judgement is the same alone;
    ``shortcut=False`` simulates even where the closed form is the engine's answer.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    cavitation
        the cavitation model (:class:`~hydrocreep.model.modes.Cavitation`)
    with_margin
        whether the margin k* is searched (else the verdict alone)
    gate
        the ``min_margin`` the margin is compared with, [-], or None
    shortcut
        whether the closed form answers where it is the engine's answer

    Returns
    -------
    judgement : EngineJudgement
        the verdict, margin k* [-] and what limits it
    """
    from hydrocreep.engines.exact import SlideSystem

    SlideSystem.from_design(transformer, fluid, conditions)   # the checks of one point's inputs
    linear = [assess_points(transformer, fluid, conditions).verdict()]
    return nonlinear_judgements(transformer, fluid, conditions, linear, [cavitation], with_margin,
                                None if gate is None else [gate], shortcut)[0]


def _start_up_judgements(systems: Any, codes: np.ndarray, with_margin: bool,
                         gates: Sequence[float | None]) -> Staged[list[EngineJudgement]]:
    """:func:`nonlinear_judgement` of every point of a :class:`~hydrocreep.engines.exact_batch.SlideSystems`
    (``codes``: each point's cavitation model), all simulated at once, each point's margin
    searched on its own (:func:`margin_search`, one stage: :mod:`hydrocreep.engines.searches`)."""
    from hydrocreep.engines.exact_batch import StartUps, start_up_stops
    from hydrocreep.engines.searches import Stage

    horizon = start_up_horizon(systems.natural_frequency)
    if not with_margin:
        stopped = start_up_stops(systems, horizon, codes)   # the verdict alone: no measure needed
        return [EngineJudgement(Verdict.CREEPS if stop else Verdict.STABLE) for stop in stopped.tolist()]

    def ask(points: np.ndarray, factors: np.ndarray) -> StartUps:
        """Each start-up with its impulse scaled by its factor (its signed least speed [rad/s] answers)."""
        scaled = systems.take(points, impulse_torque=factors * systems.impulse_torque[points])
        return StartUps.from_breakaway(scaled, horizon[points], codes[points])

    limits = systems.breakaway_limit.tolist()
    searches = [margin_search(limit, MARGIN_RTOL, gate, together=True) for limit, gate in zip(limits, gates)]
    found = yield Stage(searches, ask, ("margins k* on the exact engine", "points"))
    return [EngineJudgement(Verdict.STABLE if margin >= 1.0 else Verdict.CREEPS, margin, limited_by,
                            breakaway_margin=limit)
            for (margin, limited_by), limit in zip(found, limits)]


def nonlinear_passes(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, gate: float,
                     cavitation: Cavitation = Cavitation.CAVITY) -> bool:
    """Whether one point (scalar inputs) is stable on the exact engine with margin at least
    ``gate`` (:func:`nonlinear_passes_all` of the one point).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    gate
        the least margin k* that passes, [-]
    cavitation
        the cavitation model

    Returns
    -------
    passes : bool
        whether the point is stable with a margin of at least ``gate``
    """
    from hydrocreep.engines.exact import SlideSystem

    SlideSystem.from_design(transformer, fluid, conditions)   # the checks of one point's inputs
    return bool(nonlinear_passes_all(transformer, fluid, conditions, [gate], [cavitation])[0])


def nonlinear_passes_all(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                         gates: Sequence[float], cavitation: Sequence[Cavitation]) -> np.ndarray:
    """Whether each point (fields arrays of ``len(gates)``, or scalars) is stable on the exact
    engine with margin at least its gate, by one simulation instead of the margin's bisection:
    the start-up with the impulse scaled by ``max(gate, 1)`` does not stop (the stop is monotone
    in the impulse), and that impulse is within the breakaway limit (:func:`engine_margin` would
    return no more); all points on the engine at once.

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields scalars or arrays of ``len(gates)``)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    gates
        each point's least margin k* that passes, [-]
    cavitation
        each point's cavitation model

    Returns
    -------
    passes : np.ndarray
        bool array, shape (points,)
    """
    found: np.ndarray = gate_speeds(transformer, fluid, conditions, gates, cavitation, measured=False) > 0.0
    return found


def gate_speeds(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, gates: Sequence[float],
                cavitation: Sequence[Cavitation], measured: bool = True) -> np.ndarray:
    """:func:`nonlinear_passes_all` as a signed measure [rad/s]: each start-up's least speed with
    the impulse scaled by ``max(gate, 1)`` (:func:`~hydrocreep.engines.exact_batch.start_up_lowest_speeds`),
    above 0 exactly where the point passes; 0 where the rotor does not break away or the gate's
    impulse reaches the breakaway limit. Without ``measured`` only the sign is simulated (+1 or 0).

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields scalars or arrays of ``len(gates)``)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    gates
        each point's least margin k* that passes, [-]
    cavitation
        each point's cavitation model
    measured
        whether the least speed is simulated (else only its sign, +1 or 0)

    Returns
    -------
    speeds : np.ndarray
        each start-up's least speed, [rad/s] (or +1/0 without ``measured``), shape (points,)
    """
    from hydrocreep.engines.exact_batch import SlideSystems, cavitation_codes, start_up_lowest_speeds, start_up_stops

    count = len(gates)
    with np.errstate(all="ignore"):   # a point that does not break away is not simulated
        systems = SlideSystems.from_design(transformer, fluid, conditions, count)
        factor = np.maximum(np.asarray(gates, dtype=float), 1.0)
        (rows,) = np.nonzero(systems.breaks_away & (factor < systems.breakaway_limit * (1.0 - LIMIT_GAP)))
    speeds = np.zeros(count)
    if rows.size:
        scaled = systems.take(rows, impulse_torque=factor[rows] * systems.impulse_torque[rows])
        codes = cavitation_codes(cavitation, count)[rows]
        horizon = start_up_horizon(scaled.natural_frequency)
        speeds[rows] = (start_up_lowest_speeds(scaled, horizon, codes) if measured
                        else np.where(start_up_stops(scaled, horizon, codes), 0.0, 1.0))
    return speeds


def nonlinear_verdicts(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, linear: Sequence[Verdict],
    cavitation: Cavitation | list[Cavitation] = Cavitation.CAVITY,
) -> list[Verdict]:
    """The verdict of each point (fields arrays of one length, or scalars) by the exact engine
    (:func:`nonlinear_judgements` without the margins).

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields scalars or arrays of one length)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    linear
        each point's closed-form verdict (Sec. IV)
    cavitation
        the cavitation model, or one a point

    Returns
    -------
    verdicts : list[Verdict]
        list of Verdict, one a point
    """
    return [j.verdict for j in nonlinear_judgements(transformer, fluid, conditions, linear, cavitation, False)]


#: The codes of the verdicts that have a start-up to simulate (:data:`STARTING`, in :data:`VERDICTS` order).
_STARTING_CODES = np.array([VERDICTS.index(verdict) for verdict in STARTING], dtype=np.intp)


def nonlinear_verdict_codes(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                            assessment: CreepAssessment, cavitation: Cavitation | str = Cavitation.CAVITY,
                            ) -> np.ndarray:
    """:func:`nonlinear_verdicts` of many points as an array of verdict codes (the index of each
    verdict in :data:`~hydrocreep.model.assessment.VERDICTS`), with no object a point: the same
    verdicts, at the cost of the engine's start-ups alone (a study's million draws). The closed
    form's ``assessment`` of the same inputs gives each point's closed-form verdict and margin.

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields scalars or arrays of one length)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    assessment
        CreepAssessment, the closed form at those points (Sec. IV)
    cavitation
        the cavitation model of every point

    Returns
    -------
    codes : np.ndarray
        each point's verdict code on the exact engine, shape (points,)
    """
    from hydrocreep.engines.exact_batch import start_up_stops

    out = np.ravel(assessment.verdict_code).astype(np.intp)
    found = _engine_rows(transformer, fluid, conditions, out, cavitation, assessment=assessment)
    if found is None:
        return out
    stable, creeps = VERDICTS.index(Verdict.STABLE), VERDICTS.index(Verdict.CREEPS)
    out[found.closed] = np.where(found.margins[found.closed] >= 1.0, stable, creeps)
    simulated = found.systems.take(found.simulated)
    stopped = start_up_stops(simulated, start_up_horizon(simulated.natural_frequency), found.codes[found.simulated])
    out[found.simulated] = np.where(stopped, creeps, stable)
    return out


@dataclass(frozen=True)
class _EngineRows:
    """How the engine judges each point that has a start-up (:func:`_engine_rows`)."""

    systems: Any            # SlideSystems of every point
    codes: np.ndarray       # each point's cavitation model (exact_batch.cavitation_codes)
    closed: np.ndarray      # the points whose closed-form Z/Z0 is the engine's margin (section 20)
    simulated: np.ndarray   # the points whose start-up is simulated
    margins: np.ndarray     # every point's Z/Z0


def _engine_rows(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, linear: np.ndarray,
                 cavitation: Cavitation | str | list[Cavitation], shortcut: bool = True,
                 assessment: CreepAssessment | None = None) -> _EngineRows | None:
    """The points with a start-up (a closed-form verdict code ``linear`` that starts, a finite
    positive natural frequency, Eq. 15) split into those whose closed form is the engine's answer
    (docs/derivations.md section 20; none without ``shortcut``) and those simulated; None where
    no point has a start-up. ``assessment``: the closed form at those inputs, where the caller has it."""
    from hydrocreep.engines.exact_batch import SlideSystems, cavitation_codes

    count = linear.size
    with np.errstate(all="ignore"):   # the points with no start-up may not be finite
        systems = SlideSystems.from_design(transformer, fluid, conditions, count)
        wn = systems.natural_frequency
        rows = np.flatnonzero(np.isin(linear, _STARTING_CODES) & (wn > 0) & np.isfinite(wn)).astype(np.intp)
    if rows.size == 0:
        return None
    codes = cavitation_codes(cavitation, count)
    exact, margins = _closed_form_margins(transformer, fluid, conditions, codes, assessment)
    exact = exact & shortcut   # shortcut=False: every start-up simulated (the checks of the closed form's)
    return _EngineRows(systems, codes, rows[exact[rows]], rows[~exact[rows]], margins)


def nonlinear_judgements(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, linear: Sequence[Verdict],
    cavitation: Cavitation | list[Cavitation] = Cavitation.CAVITY, with_margin: bool = True, gates: list[float] | None = None,
    shortcut: bool = True,
) -> list[EngineJudgement]:
    """:func:`nonlinear_judgements_staged` run on its own.

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields scalars or arrays of one length)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    linear
        each point's closed-form verdict (Sec. IV)
    cavitation
        the cavitation model, or one a point
    with_margin
        whether the margins k* are searched (else the verdicts alone)
    gates
        each point's ``min_margin``, [-], or None
    shortcut
        whether the closed form answers where it is the engine's answer

    Returns
    -------
    judgements : list[EngineJudgement]
        list of EngineJudgement, one a point
    """
    from hydrocreep.engines.searches import engine_answer, run_alone

    return run_alone(nonlinear_judgements_staged(transformer, fluid, conditions, linear, cavitation, with_margin, gates,
                                                 shortcut), engine_answer)


def nonlinear_judgements_staged(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, linear: Sequence[Verdict],
    cavitation: Cavitation | list[Cavitation] = Cavitation.CAVITY, with_margin: bool = True, gates: list[float] | None = None,
    shortcut: bool = True,
) -> Staged[list[EngineJudgement]]:
    """:func:`nonlinear_judgement` of each point, all points on the engine at once
    (:mod:`hydrocreep.engines.exact_batch`; each point's result is the one it has alone);
    ``cavitation`` one model, or one a point. Points whose closed-form verdict is
    ``no-breakaway``, ``invalid-friction`` or ``unstable``, or whose natural frequency is
    undefined, keep it (there is no start-up to simulate). With ``shortcut`` a point whose
    start-up stays inside the linear model up to its creep boundary takes the closed form's
    Z/Z0, exactly, without a simulation (docs/derivations.md section 20). A computation whose
    margin searches are one stage (:data:`~hydrocreep.engines.searches.Staged`), to share their
    rounds with other searches (:func:`hydrocreep.engines.searches.run_staged`).

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields scalars or arrays of one length)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    linear
        each point's closed-form verdict (Sec. IV)
    cavitation
        the cavitation model, or one a point
    with_margin
        whether the margins k* are searched (else the verdicts alone)
    gates
        each point's ``min_margin``, [-], or None
    shortcut
        whether the closed form answers where it is the engine's answer

    Yields
    ------
    stage : Stage
        the margin searches; sent their results

    Returns
    -------
    judgements : Staged[list[EngineJudgement]]
        list of EngineJudgement, one a point
    """
    out = [EngineJudgement(verdict) for verdict in linear]
    found = _engine_rows(transformer, fluid, conditions, np.array([VERDICTS.index(verdict) for verdict in linear],
                                                                   dtype=np.intp), cavitation, shortcut)
    if found is None:
        return out
    limits = found.systems.breakaway_limit
    for k in found.closed.tolist():
        margin = float(found.margins[k])
        out[k] = EngineJudgement(Verdict.STABLE if margin >= 1.0 else Verdict.CREEPS, margin, "creep",
                                 breakaway_margin=float(limits[k]))
    rows = found.simulated
    chosen = [None if gates is None else gates[k] for k in rows.tolist()]
    judged_rows = yield from _start_up_judgements(found.systems.take(rows), found.codes[rows], with_margin, chosen)
    for k, judged in zip(rows.tolist(), judged_rows):
        out[k] = judged
    return out


def _closed_form_margins(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                         codes: np.ndarray, assessment: CreepAssessment | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Which points' start-ups stay inside the linear model up to their creep boundary
    (:func:`hydrocreep.model.linear_range.closed_form_is_exact`), and every point's Z/Z0: there
    the engine's margin is the closed form's, exactly, with no simulation (docs/derivations.md
    section 20). ``assessment``: the closed form at those inputs, where the caller has it."""
    from hydrocreep.engines.exact_batch import cavitation_codes
    from hydrocreep.model.linear_range import closed_form_is_exact

    if assessment is None:
        with np.errstate(all="ignore"):
            assessment = assess_points(transformer, fluid, conditions)
    ignored = codes == cavitation_codes(Cavitation.IGNORE, 1)[0]
    exact = np.broadcast_to(closed_form_is_exact(transformer, fluid, conditions, assessment, ignored), codes.shape)
    return exact, np.broadcast_to(np.asarray(assessment.margin, dtype=float), codes.shape)


def _throttle(coefficient: float | None) -> Any:
    from hydrocreep.engines.numerical import Load

    return Load() if coefficient is None else Load(LoadModel.THROTTLE, coefficient)


def throttle_judgement(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                       coefficient: float, with_margin: bool = True, gate: float | None = None) -> EngineJudgement:
    """Verdict and margin of one point with a throttle load Q_B = K sqrt(P_B) (scalar inputs, the
    point's operating flow as its load flow) by the averaged numerical engine; a throttle needs
    no cavitation model (its orifice passes no flow at P_B = 0).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    coefficient
        the throttle's K in Q_B = K sqrt(P_B), [m^3/s/Pa^0.5]
    with_margin
        whether the margin k* is searched (else the verdict alone)
    gate
        the ``min_margin`` the margin is compared with, [-], or None

    Returns
    -------
    judgement : EngineJudgement
        the verdict, margin k* [-] and what limits it
    """
    system, stops = _throttle_start_up(transformer, fluid, conditions, coefficient)
    if not system.breaks_away:
        return EngineJudgement(Verdict.NO_BREAKAWAY)
    if not with_margin:
        return EngineJudgement(Verdict.CREEPS if stops(1.0) else Verdict.STABLE)
    limit = breakaway_limit(system)
    margin, limited_by = engine_margin(stops, limit, gate=gate)
    return EngineJudgement(Verdict.STABLE if margin >= 1.0 else Verdict.CREEPS, margin, limited_by,
                           breakaway_margin=limit)


def throttle_passes(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, coefficient: float,
                    gate: float) -> bool:
    """Whether one throttle-loaded point (scalar inputs, its operating flow as its load flow) is
    stable on the averaged numerical engine with margin at least ``gate``, by one simulation
    instead of the margin's bisection (as :func:`nonlinear_passes_all`): the start-up with the
    impulse scaled by ``max(gate, 1)`` does not stop, and that impulse is within the breakaway
    limit (:func:`throttle_judgement`'s search would return no more).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    coefficient
        the throttle's K in Q_B = K sqrt(P_B), [m^3/s/Pa^0.5]
    gate
        the least margin k* that passes, [-]

    Returns
    -------
    passes : bool
        whether the point is stable with a margin of at least ``gate``
    """
    system, stops = _throttle_start_up(transformer, fluid, conditions, coefficient)
    factor = max(gate, 1.0)
    if not (system.breaks_away and factor < breakaway_limit(system) * (1.0 - LIMIT_GAP)):
        return False
    return not stops(factor)


def _throttle_start_up(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                       coefficient: float) -> tuple[Any, Callable[[float], bool]]:
    """One throttle-loaded point's slide system and ``stops(k)``: whether its start-up on the
    averaged numerical engine, the breakaway impulse scaled by k, stops within the start-up's
    horizon (:func:`start_up_horizon`), the throttle's own law as the load."""
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import simulate_numerically

    system = SlideSystem.from_design(transformer, fluid, conditions)
    load = _throttle(coefficient)

    def stops(factor: float) -> bool:
        horizon = start_up_horizon(system.natural_frequency)
        return bool(simulate_numerically(_scaled(system, factor), horizon, load=load).stop_times)

    return system, stops


def throttle_verdict(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, coefficient: float,
                     pistons: bool = False) -> Verdict:
    """The verdict of :func:`throttle_judgement`, or with ``pistons`` of :func:`piston_judgement`.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    coefficient
        the throttle's K in Q_B = K sqrt(P_B), [m^3/s/Pa^0.5]
    pistons
        whether the pistons are discrete (:func:`piston_judgement`)

    Returns
    -------
    verdict : Verdict
        Verdict
    """
    if pistons:
        return piston_judgement(transformer, fluid, conditions, throttle=coefficient, with_margin=False).verdict
    return throttle_judgement(transformer, fluid, conditions, coefficient, with_margin=False).verdict


def first_trough(time: np.ndarray, speed: np.ndarray, steady: float) -> float:
    """The first trough after the first peak of a start-up [rad/s]: the lowest speed between the
    first fall below the steady speed (after first exceeding it) and the next rise above it; inf
    without an overshoot (no trough follows). ``time`` sorted, the engine's own solution points.

    Parameters
    ----------
    time
        the engine's solution times, sorted, [s], shape (samples,)
    speed
        the rotor speed at those times, [rad/s], shape (samples,)
    steady
        the steady speed omega_0 (Eq. 17), [rad/s]

    Returns
    -------
    trough : float
        the first trough's speed, [rad/s]; inf without an overshoot
    """
    above = speed > steady
    rise = np.argmax(above) if above.any() else None
    if rise is None:
        return math.inf
    fall = rise + np.argmax(~above[rise:]) if (~above[rise:]).any() else None
    if fall is None:
        return math.inf
    after = above[fall:]
    again = fall + int(np.argmax(after)) if after.any() else speed.size
    return float(np.min(speed[fall:again]))


def piston_start(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                 start_angle: float, cavitation: Cavitation = Cavitation.CAVITY, scale: float = 1.0,
                 throttle: float | None = None, budget: Any = None) -> tuple[bool, float]:
    """(whether the rotor stops, first-trough speed over the steady speed, :func:`first_trough`)
    of the discrete-piston start-up from ``start_angle`` [rad], for three natural periods (scalar
    inputs), the breakaway impulse scaled by ``scale``; ``(False, inf)`` at an angle where the
    rotor cannot break away (no start-up to judge there: :func:`no_breakaway_angles` says so).
    ``budget``: the :class:`~hydrocreep.engines.numerical.WorkBudget` it spends from.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    start_angle
        the rotor angle at breakaway, [rad]
    cavitation
        the cavitation model
    scale
        the factor on the breakaway impulse, [-]
    throttle
        the throttle's K in Q_B = K sqrt(P_B), [m^3/s/Pa^0.5], or None (a constant-flow load)
    budget
        the WorkBudget it spends from, or None

    Returns
    -------
    stops : bool
        whether the rotor stops
    ratio : float
        the first trough over the steady speed, [-]; inf without a trough
    """
    back_pressure.refuse_with_pistons(conditions)
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import PistonPorts, piston_breakaway_pressure, piston_layout, simulate_numerically

    system = _scaled(SlideSystem.from_design(transformer, fluid, conditions), scale)
    horizon = start_up_horizon(system.natural_frequency)
    layout = piston_layout(transformer, float(np.asarray(conditions.swash_angle)))
    if piston_breakaway_pressure(system, PistonPorts(layout), float(start_angle)) is None:
        return False, math.inf
    result = simulate_numerically(system, horizon, layout=layout, cavitation=cavitation, start_angle=start_angle,
                                  load=_throttle(throttle), budget=budget, until_stop=True)
    if result.stop_times:
        return True, 0.0
    order = np.argsort(result.time, kind="stable")
    return False, first_trough(result.time[order], result.speed[order], system.steady_speed) / system.steady_speed


def no_breakaway_angles(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                        scale: float = 1.0) -> tuple[tuple[tuple[float, float], ...], float]:
    """The rotor angles (ranges within one pitch [rad], and their fraction of it) at which the
    pistons facing port A cannot overcome the static friction with a positive load pressure: Eq. 12
    at rest, ``P_A D_A (1 - C_f) - (T_s - T_c) <= 0`` or ``D_B <= 0`` with the displacements of the
    pistons at that angle (:func:`hydrocreep.engines.numerical.piston_displacements`). Found on a grid of
    4,096 angles a pitch and located by Brent's method to ~1e-12 rad (each edge is a root or a
    port-edge jump of the displacements).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    scale
        the factor on the breakaway impulse, [-]

    Returns
    -------
    ranges : tuple[tuple[float, float], ...]
        tuple of (start, end) angle ranges within one pitch, [rad]
    fraction : float
        their share of the pitch, [-]
    """
    back_pressure.refuse_with_pistons(conditions)
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import PistonPorts, piston_layout
    from hydrocreep.engines.roots import brentq

    system = _scaled(SlideSystem.from_design(transformer, fluid, conditions), scale)
    ports = PistonPorts(piston_layout(transformer, float(np.asarray(conditions.swash_angle))))
    P_A, C_f, impulse = system.supply_pressure, system.mechanical_loss, system.impulse_torque

    def margin(phi: float) -> float:
        D_A, D_B = ports(phi)
        return min(P_A * D_A * (1.0 - C_f) - impulse, D_B * P_A) if impulse > 0 else -1.0

    pitch = ports.pitch
    grid = np.linspace(0.0, pitch, 4097)
    values = np.array([margin(float(phi)) for phi in grid])
    blocked = values <= 0.0
    if not blocked.any():
        return (), 0.0
    edges = [0.0]
    for k in np.nonzero(blocked[:-1] != blocked[1:])[0]:
        edges.append(brentq(margin, float(grid[k]), float(grid[k + 1]), xtol=1e-12) if values[k] * values[k + 1] < 0
                     else float(grid[k + 1] if values[k] != 0 else grid[k]))
    edges.append(pitch)
    ranges = [(low, high) for low, high, inside in zip(edges[:-1], edges[1:], _alternating(bool(blocked[0]), len(edges) - 1))
              if inside and high > low]
    return tuple(ranges), sum(high - low for low, high in ranges) / pitch


def _alternating(first: bool, count: int) -> list[bool]:
    return [first if k % 2 == 0 else not first for k in range(count)]


def worst_angle(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                grid: int = ANGLE_GRID, cavitation: Cavitation = Cavitation.CAVITY, scale: float = 1.0,
                throttle: float | None = None, budget: Any = None) -> tuple[float, bool, float]:
    """(angle [rad], stops, trough ratio) of the breakaway angle with the deepest first trough
    (:func:`piston_start`); angles where the rotor cannot break away have no trough and are left
    to :func:`no_breakaway_angles`. Where the rotor stops at an angle of the grid, the first such
    angle (in the grid's order) is returned as soon as it is found, and in the golden section the
    first angle tried that stops.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    grid
        the angles tried a pitch before the golden section
    cavitation
        the cavitation model
    scale
        the factor on the breakaway impulse, [-]
    throttle
        the throttle's K in Q_B = K sqrt(P_B), [m^3/s/Pa^0.5], or None
    budget
        the WorkBudget it spends from, or None

    Returns
    -------
    angle : float
        the worst breakaway angle, [rad]
    stops : bool
        whether the rotor stops from there
    ratio : float
        the first trough over the steady speed there, [-]
    """
    def start(angle: float) -> tuple[bool, float]:
        return piston_start(transformer, fluid, conditions, angle, cavitation, scale, throttle, budget)

    pitch = _pitch(transformer)
    angles = [pitch * k / grid for k in range(grid)]
    results = []
    for angle in angles:   # the first angle of the grid at which the rotor stops decides
        results.append(start(angle))
        if results[-1][0]:
            return angle, True, results[-1][1]
    k = int(np.argmin([trough for _, trough in results]))
    a, b = angles[k] - pitch / grid, angles[k] + pitch / grid
    # Golden section written out rather than scipy.optimize.minimize_scalar: every evaluation is
    # a whole simulation, and the first angle at which the rotor stops decides the verdict, so the
    # search returns there; scipy's minimisers run to their tolerance.
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = start(c), start(d)
    best = (results[k][1], angles[k], False)
    for _ in range(_GOLDEN_STEPS):
        for (stops, trough), angle in ((fc, c), (fd, d)):
            if stops:
                return angle % pitch, True, trough
            if trough < best[0]:
                best = (trough, angle % pitch, False)
        if fc[1] < fd[1]:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = start(c)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = start(d)
    return best[1], best[2], best[0]


def piston_judgement(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                     cavitation: Cavitation = Cavitation.CAVITY, throttle: float | None = None,
                     with_margin: bool = True, gate: float | None = None) -> EngineJudgement:
    """Verdict and margin of one point with discrete pistons (scalar inputs): the worst breakaway
    angle (:func:`worst_angle`), the margin k* bisected at that angle (its breakaway limit is that
    of the pistons facing port A there), and the angles where the rotor cannot break away; a
    point with such angles and no stop is ``no-breakaway``. Its simulations spend from one
    budget of :data:`PISTON_STEPS`; a point that needs more is ``refused`` (the judgement says why).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    cavitation
        the cavitation model
    throttle
        the throttle's K in Q_B = K sqrt(P_B), [m^3/s/Pa^0.5], or None
    with_margin
        whether the margin k* is searched (else the verdict alone)
    gate
        the ``min_margin`` the margin is compared with, [-], or None

    Returns
    -------
    judgement : EngineJudgement
        the verdict, margin k* [-], worst angle [rad] and the no-breakaway ranges
    """
    back_pressure.refuse_with_pistons(conditions)
    from hydrocreep.errors import LimitError

    ranges, fraction = no_breakaway_angles(transformer, fluid, conditions)
    if fraction >= 1.0:
        return EngineJudgement(Verdict.NO_BREAKAWAY, 0.0, "breakaway", math.nan, ranges, fraction)
    try:
        return _piston_judgement(transformer, fluid, conditions, cavitation, throttle, with_margin, gate,
                                 (ranges, fraction))
    except LimitError as error:
        return EngineJudgement(Verdict.UNSTABLE, refused=str(error))


def _budget() -> Any:
    from hydrocreep.engines.numerical import WorkBudget

    return WorkBudget(PISTON_STEPS, PISTON_SOLVES, "the discrete-piston judgement of this point")


def _piston_judgement(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                      cavitation: Cavitation, throttle: float | None, with_margin: bool, gate: float | None,
                      blocked: tuple[tuple[tuple[float, float], ...], float]) -> EngineJudgement:
    """:func:`piston_judgement` of a point that can break away at some angle (``blocked``: the
    angles where it cannot, and their fraction)."""
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import PistonPorts, piston_layout

    ranges, fraction = blocked
    budget = _budget()
    angle, stops, _ = worst_angle(transformer, fluid, conditions, cavitation=cavitation, throttle=throttle,
                                  budget=budget)
    if not with_margin:
        verdict = Verdict.CREEPS if stops else Verdict.NO_BREAKAWAY if fraction > 0 else Verdict.STABLE
        return EngineJudgement(verdict, angle=angle, no_breakaway=ranges, no_breakaway_fraction=fraction)
    system = SlideSystem.from_design(transformer, fluid, conditions)
    D_A, _ = PistonPorts(piston_layout(transformer, float(np.asarray(conditions.swash_angle))))(angle)
    limit = float(dynamics.breakaway_limit(2.0 * math.pi * D_A, system.supply_pressure, system.mechanical_loss,
                                           system.impulse_torque))

    def stops_at(factor: float) -> bool:
        if factor == 1.0:   # the worst angle's own start-up (the verdict's): simulated by the search
            return stops
        return piston_start(transformer, fluid, conditions, angle, cavitation, factor, throttle, budget)[0]

    margin, limited_by = engine_margin(stops_at, limit, gate=gate)
    verdict = Verdict.CREEPS if stops or margin < 1.0 else Verdict.NO_BREAKAWAY if fraction > 0 else Verdict.STABLE
    return EngineJudgement(verdict, margin, limited_by, angle, ranges, fraction, limit)


def piston_judgements(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, linear: Sequence[Verdict],
                      cavitation: Cavitation | list[Cavitation] = Cavitation.CAVITY, with_margin: bool = True,
                      gates: list[float] | None = None) -> list[EngineJudgement]:
    """:func:`piston_judgement` of each point (fields arrays of one length).

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields arrays of one length)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    linear
        each point's closed-form verdict (Sec. IV)
    cavitation
        the cavitation model, or one a point
    with_margin
        whether the margins k* are searched (else the verdicts alone)
    gates
        each point's ``min_margin``, [-], or None

    Returns
    -------
    judgements : list[EngineJudgement]
        list of EngineJudgement, one a point
    """
    models = [cavitation] * len(linear) if isinstance(cavitation, str) else cavitation
    out = []
    for index, verdict in enumerate(linear):
        if verdict not in STARTING:
            out.append(EngineJudgement(verdict))
            continue
        out.append(piston_judgement(point_of(transformer, index), point_of(fluid, index),
                                    point_of(conditions, index), models[index], with_margin=with_margin,
                                    gate=None if gates is None else gates[index]))
    return out


def piston_passes(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                  cavitation: Cavitation = Cavitation.CAVITY, gate: float = 1.0) -> bool:
    """Whether one point (scalar inputs) is stable with discrete pistons with a margin of at least
    ``gate``: :func:`piston_judgement`'s verdict ``stable`` and margin ``>= gate``, decided with the
    least work (the check of a suggestion of advice):

    - an angle where the rotor cannot break away (:func:`no_breakaway_angles`, from the
      displacements alone) makes the point ``no-breakaway``, never stable: no simulation;
    - a stop at the worst angle (:func:`worst_angle`) makes it creep;
    - otherwise the margin reaches the gate exactly when the start-up at the worst angle with the
      impulse scaled by the gate does not stop (the margin's search tries the gate first, and
      the start-up's stopping is monotone in the factor), and only below the breakaway limit there.

    The bisection of the margin itself is not needed. A check whose work reaches :data:`PISTON_STEPS`
    does not pass (what could not be checked is not suggested).

    Parameters
    ----------
    transformer
        Transformer, the machine (SI, scalar fields)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, one operating point (SI)
    cavitation
        the cavitation model
    gate
        the least margin k* that passes, [-]

    Returns
    -------
    passes : bool
        whether the point is stable with a margin of at least ``gate``
    """
    back_pressure.refuse_with_pistons(conditions)
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import PistonPorts, piston_layout
    from hydrocreep.errors import LimitError

    if no_breakaway_angles(transformer, fluid, conditions)[1] > 0.0:
        return False
    budget = _budget()
    try:
        angle, stops, _ = worst_angle(transformer, fluid, conditions, cavitation=cavitation, budget=budget)
        if stops:
            return False
        system = SlideSystem.from_design(transformer, fluid, conditions)
        D_A, _ = PistonPorts(piston_layout(transformer, float(np.asarray(conditions.swash_angle))))(angle)
        top = float(dynamics.breakaway_limit(2.0 * math.pi * D_A, system.supply_pressure, system.mechanical_loss,
                                             system.impulse_torque)) * (1.0 - LIMIT_GAP)
        if not top >= 1.0 or gate > top:   # the margin is at most the limit: below 1, or below the gate
            return False
        # the start-up at the worst angle with the impulse as it is did not stop (worst_angle)
        return gate <= 1.0 or not piston_start(transformer, fluid, conditions, angle, cavitation, gate,
                                               budget=budget)[0]
    except LimitError:
        return False


def piston_verdicts(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                    linear: Sequence[Verdict], cavitation: Cavitation | list[Cavitation] = Cavitation.CAVITY) -> tuple[list[Verdict], list[float]]:
    """The discrete-piston verdict of each point at its worst breakaway angle, and that angle.

    Parameters
    ----------
    transformer
        Transformer, the machines (SI; fields arrays of one length)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    linear
        each point's closed-form verdict (Sec. IV)
    cavitation
        the cavitation model, or one a point

    Returns
    -------
    verdicts : list[Verdict]
        list of Verdict, one a point
    angles : list[float]
        list of each point's worst breakaway angle, [rad]
    """
    found = piston_judgements(transformer, fluid, conditions, linear, cavitation, with_margin=False)
    return [j.verdict for j in found], [j.angle for j in found]


#: Points a work unit of :func:`fidelity_verdicts` holds on a cluster.
CLUSTER_BLOCK = 16


def _block_judgements(fidelity: Fidelity, transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                      linear: Sequence[Verdict], cavitation: list[Cavitation], gates: list[float] | None = None) -> list[EngineJudgement]:
    if fidelity == "nonlinear":
        return nonlinear_judgements(transformer, fluid, conditions, linear, cavitation, gates=gates)
    return piston_judgements(transformer, fluid, conditions, linear, cavitation, gates=gates)


def fidelity_judgements(fidelity: Fidelity, transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                        linear: Sequence[Verdict], cavitation: list[Cavitation], map_chunks: Any = None,
                        gates: list[float] | None = None) -> list[EngineJudgement]:
    """:func:`nonlinear_judgements` or :func:`piston_judgements` of points whose fields are arrays
    of one length (``cavitation``: each point's model, ``gates`` its ``min_margin``); with ``map_chunks`` (see
    :mod:`hydrocreep.studies.cluster`) in blocks of :data:`CLUSTER_BLOCK` points on a cluster, in the
    points' order, the same as here (each point is judged on its own).

    Parameters
    ----------
    fidelity
        Fidelity, ``nonlinear`` or ``piston``
    transformer
        Transformer, the machines (SI; fields arrays of one length)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    linear
        each point's closed-form verdict (Sec. IV)
    cavitation
        each point's cavitation model
    map_chunks
        a cluster's map over blocks (:mod:`hydrocreep.studies.cluster`), or None (here)
    gates
        each point's ``min_margin``, [-], or None

    Returns
    -------
    judgements : list[EngineJudgement]
        list of EngineJudgement, one a point
    """
    if map_chunks is None:
        return _block_judgements(fidelity, transformer, fluid, conditions, linear, cavitation, gates)
    blocks = [np.arange(start, min(start + CLUSTER_BLOCK, len(linear))) for start in range(0, len(linear), CLUSTER_BLOCK)]
    arguments = [(fidelity, rows_of(transformer, rows), rows_of(fluid, rows), rows_of(conditions, rows),
                  [linear[int(k)] for k in rows], [cavitation[int(k)] for k in rows],
                  None if gates is None else [gates[int(k)] for k in rows]) for rows in blocks]
    found: list[EngineJudgement] = []
    for block in map_chunks(_block_judgements, arguments):
        found.extend(block)
    return found


def fidelity_verdicts(fidelity: Fidelity, transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                      linear: Sequence[Verdict], map_chunks: Any = None,
                      cavitation: list[Cavitation] | None = None) -> tuple[list[Verdict], list[float]]:
    """The verdicts and worst angles (NaN for ``nonlinear``) of :func:`fidelity_judgements`.

    Parameters
    ----------
    fidelity
        Fidelity, ``nonlinear`` or ``piston``
    transformer
        Transformer, the machines (SI; fields arrays of one length)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    linear
        each point's closed-form verdict (Sec. IV)
    map_chunks
        a cluster's map over blocks (:mod:`hydrocreep.studies.cluster`), or None (here)
    cavitation
        each point's cavitation model, or None (the cavity)

    Returns
    -------
    verdicts : list[Verdict]
        list of Verdict, one a point
    angles : list[float]
        list of each point's worst breakaway angle, [rad] (NaN for ``nonlinear``)
    """
    models = cavitation if cavitation is not None else [Cavitation.CAVITY] * len(linear)
    found = fidelity_judgements(fidelity, transformer, fluid, conditions, linear, models, map_chunks)
    return [j.verdict for j in found], [j.angle for j in found]

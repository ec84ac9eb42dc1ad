"""The lowest stable flow and speed on the exact engine (docs/derivations.md section 19).

The closed form's lowest stable speed (Eq. 35) is the steady speed at which the linear
start-up just reaches zero speed, and its lowest stable flow (Eq. 36, corrected) the load
flow that gives it. Where the start-up leaves the linear model's range (the load pressure
falls to 0 and the oil cavitates), the same definition is carried over to the exact
exact engine: the lowest stable flow is the least load flow at which the start-up from
breakaway, with the point's own impulse T_s - T_c, does not stop. It is located on the load
flow, from a bracket grown around the closed form's value and narrowed by Brent's method on the
engine's signed least speed (docs/derivations.md section 23), taking the stop to be
monotone in the flow (a larger demand runs the rotor faster, further from a stop; checked in
``tests/test_creep_boundary.py`` against an independent integration).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hydrocreep.engines.searches import Bracket, Probes, Stage, Staged, engine_answer, run_alone
from hydrocreep.model.assessment import CreepAssessment
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer
from hydrocreep.model.modes import Cavitation

__all__ = ["FLOW_RTOL", "CreepBoundary", "flow_search", "lowest_stable_flows", "lowest_stable_flows_staged",
           "with_engine_boundary", "with_engine_boundary_staged"]

#: The relative width [-] to which the lowest stable flow is located: the flow reported is
#: known stable and lies above the boundary by less than this fraction of it.
FLOW_RTOL = 1e-5
#: The first relative step [-] away from the first flow tried, doubled each step until the
#: boundary is bracketed (the closed form's flow is within a few per cent where the cavity
#: is small, so most brackets take one or two steps).
_FIRST_STEP = 0.05
#: Doublings of the step before the search gives up: a start-up that still stops at 2**40
#: times the first flow tried has no stable flow the model can be trusted at.
_MAX_STEPS = 40


@dataclass(frozen=True)
class CreepBoundary:
    """Each point's lowest stable flow [m^3/s] and the steady speed there [rad/s] on the exact
    engine; 0 flow where even zero demand starts without a stop (any flow is stable), NaN where
    no stable flow was found or the point has no start-up to search."""

    flow: np.ndarray
    speed: np.ndarray


def flow_search(guess: float, scale: float, rtol: float = FLOW_RTOL) -> Probes[float]:
    """One point's search (:mod:`hydrocreep.engines.searches`): yields load flows [m^3/s] to
    try, is sent whether the start-up at that flow stops (a bool, or the engine's signed least
    speed), and returns the least flow known not to stop. ``guess`` is tried first (the closed
    form's Q_BL, where positive), else ``scale`` (the point's own flow); the bracket then grows by
    :data:`_FIRST_STEP`, doubled each step, and is narrowed to ``rtol``: by interpolating the
    measure where one was sent, else by bisection. Returns 0 where zero flow does not stop and
    NaN where no flow up to 2**40 steps does not stop.

    Parameters
    ----------
    guess
        the closed form's Q_BL (Eq. 36), tried first where positive, [m^3/s]
    scale
        the point's own load flow, [m^3/s]
    rtol
        relative tolerance of the flow found, [-]

    Yields
    ------
    flow : float | tuple[float, ...]
        a load flow to try, [m^3/s]

    Receives
    --------
    stops
        whether the start-up at that flow stops (bool), or the engine's signed least speed, [rad/s]

    Returns
    -------
    flow : Probes[float]
        the least flow known not to stop, [m^3/s]; 0 or NaN as above
    """
    bracket = Bracket(-math.inf, math.inf, high_stops=False)   # the largest flow known to stop, the least known not to
    first = guess if guess > 0.0 else scale
    if not (first > 0.0 and math.isfinite(first)):
        return math.nan
    yield from bracket.probe(first)
    step = _FIRST_STEP
    for _ in range(_MAX_STEPS):
        if bracket.high == math.inf:
            yield from bracket.probe(bracket.low * (1.0 + step))
        elif bracket.low == -math.inf:
            lower = bracket.high / (1.0 + step)
            yield from bracket.probe(lower if lower > rtol * bracket.high else 0.0)
            if bracket.high == 0.0:
                return 0.0
        else:
            break
        step *= 2.0
    else:
        return math.nan

    def narrow() -> bool:
        return not bracket.high - bracket.low > rtol * bracket.high

    if bracket.measured:
        yield from bracket.paired(float, float, 0.25 * rtol * bracket.low, narrow)
    while not narrow():
        yield from bracket.probe(0.5 * (bracket.low + bracket.high))
    return bracket.high


def lowest_stable_flows(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                        cavitation: Sequence[Cavitation], rows: np.ndarray, guesses: np.ndarray) -> CreepBoundary:
    """The exact engine's lowest stable flow and speed of the points ``rows`` (fields arrays over
    all points, or scalars; ``cavitation`` each point's model, ``guesses`` each point's closed-form
    Q_BL [m^3/s]); every search advances in one batched start-up a round. The other points get NaN.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields arrays over all points, or scalars)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        each point's cavitation model of the load
    rows
        indices of the points searched
    guesses
        each point's closed-form Q_BL (Eq. 36), [m^3/s]

    Returns
    -------
    boundary : CreepBoundary
        every point's lowest stable flow [m^3/s] and speed [rad/s]
    """
    return run_alone(lowest_stable_flows_staged(transformer, fluid, conditions, cavitation, rows, guesses),
                     engine_answer)


def lowest_stable_flows_staged(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                               cavitation: Sequence[Cavitation], rows: np.ndarray,
                               guesses: np.ndarray) -> Staged[CreepBoundary]:
    """:func:`lowest_stable_flows` as a computation whose searches are one stage
    (:data:`~hydrocreep.engines.searches.Staged`), to share their rounds with other searches.

    Parameters
    ----------
    transformer
        Transformer, the machine (SI; fields arrays over all points, or scalars)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        each point's cavitation model of the load
    rows
        indices of the points searched
    guesses
        each point's closed-form Q_BL (Eq. 36), [m^3/s]

    Yields
    ------
    stage : Stage
        the searches of the points ``rows``; sent their results

    Returns
    -------
    boundary : Staged[CreepBoundary]
        CreepBoundary, every point's lowest stable flow [m^3/s] and speed [rad/s]
    """
    from hydrocreep.engines.exact_batch import SlideSystems, StartUps, cavitation_codes
    from hydrocreep.engines.fidelity import start_up_horizon

    count = len(cavitation)
    flow, speed = np.full(count, math.nan), np.full(count, math.nan)
    if rows.size == 0:
        return CreepBoundary(flow, speed)
    with np.errstate(all="ignore"):   # the points not in rows need not be finite
        systems = SlideSystems.from_design(transformer, fluid, conditions, count).take(rows)
    codes = cavitation_codes(list(cavitation), count)[rows]
    horizon = start_up_horizon(systems.natural_frequency)

    def ask(points: np.ndarray, flows: np.ndarray) -> StartUps:
        """Each start-up at its trial flow (its signed least speed [rad/s] answers)."""
        chosen = searched[points]
        return StartUps.from_breakaway(systems.take(chosen, load_flow=flows), horizon[chosen], codes[chosen])

    exact = _closed_form_exact_at(transformer, fluid, conditions, rows, guesses, codes)
    searched = np.nonzero(~exact)[0]
    searches = [flow_search(float(guesses[rows[k]]), float(systems.load_flow[k])) for k in searched.tolist()]
    found = np.array(guesses[rows], dtype=float)   # Q_BL where the closed form is exact
    found[searched] = yield Stage(searches, ask, ("lowest stable flows on the exact engine", "points"))
    flow[rows] = found
    with np.errstate(all="ignore"):
        speed[rows] = np.where(np.isfinite(found), systems.take(np.arange(rows.size), load_flow=np.nan_to_num(found)).steady_speed,
                               math.nan)
    return CreepBoundary(flow, speed)


def with_engine_boundary(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                         conditions: OperatingConditions, cavitation: Sequence[Cavitation], rows: np.ndarray) -> CreepAssessment:
    """:func:`with_engine_boundary_staged` run on its own.

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at every point
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        each point's cavitation model of the load
    rows
        indices of the points whose start-up the engine runs

    Returns
    -------
    assessment : CreepAssessment
        with the engine's lowest stable flow [m^3/s] and speed [rad/s] at ``rows``
    """
    return run_alone(with_engine_boundary_staged(assessment, transformer, fluid, conditions, cavitation, rows),
                     engine_answer)


def with_engine_boundary_staged(assessment: CreepAssessment, transformer: Transformer, fluid: Fluid,
                                conditions: OperatingConditions, cavitation: Sequence[Cavitation],
                                rows: np.ndarray) -> Staged[CreepAssessment]:
    """``assessment`` (a :class:`~hydrocreep.model.assessment.CreepAssessment` of every point)
    with the exact engine's lowest stable flow and speed (:func:`lowest_stable_flows`) at the
    points ``rows`` (the constant-flow points whose start-up the engine runs); the others keep
    the closed form's Q_BL and omega_L (Eq. 35-36). A zero flow (any flow stable) has speed 0.
    Its searches are one stage (:data:`~hydrocreep.engines.searches.Staged`).

    Parameters
    ----------
    assessment
        CreepAssessment, the closed form at every point
    transformer
        Transformer, the machine (SI)
    fluid
        Fluid, the oil (SI)
    conditions
        OperatingConditions, the operating points (SI)
    cavitation
        each point's cavitation model of the load
    rows
        indices of the points whose start-up the engine runs

    Yields
    ------
    stage : Stage
        the searches of the points ``rows``; sent their results

    Returns
    -------
    assessment : Staged[CreepAssessment]
        CreepAssessment, with the engine's lowest stable flow [m^3/s] and speed [rad/s] at ``rows``
    """
    import dataclasses

    flow = np.array(assessment.lowest_stable_flow, dtype=float, copy=True)
    speed = np.array(assessment.lowest_stable_speed, dtype=float, copy=True)
    found = yield from lowest_stable_flows_staged(transformer, fluid, conditions, cavitation, rows, flow)
    flow[rows], speed[rows] = found.flow[rows], np.where(found.flow[rows] > 0.0, found.speed[rows], 0.0)
    return dataclasses.replace(assessment, lowest_stable_flow=flow, lowest_stable_speed=speed)


def _closed_form_exact_at(transformer: Transformer, fluid: Fluid, conditions: OperatingConditions,
                          rows: np.ndarray, guesses: np.ndarray, codes: np.ndarray) -> np.ndarray:
    """For each point of ``rows`` (``codes`` their cavitation models), whether its start-up at the closed form's own lowest stable
    flow (Q_BL > 0) stays inside the linear model (:func:`hydrocreep.model.linear_range.closed_form_is_exact`
    at that flow, where Z/Z0 = 1): there the engine's boundary is Q_BL, exactly (section 20)."""
    import dataclasses

    from hydrocreep.engines.exact_batch import cavitation_codes
    from hydrocreep.model.assessment import assess_points
    from hydrocreep.model.design import rows_of
    from hydrocreep.model.linear_range import closed_form_is_exact

    guess = guesses[rows]
    positive: np.ndarray = np.isfinite(guess) & (guess > 0.0)
    if not positive.any():
        return positive
    t, f = rows_of(transformer, rows), rows_of(fluid, rows)
    c = dataclasses.replace(rows_of(conditions, rows), load_flow=np.where(positive, guess, 1.0))
    with np.errstate(all="ignore"):
        at_boundary = assess_points(t, f, c)
        exact = closed_form_is_exact(t, f, c, at_boundary, codes == cavitation_codes(Cavitation.IGNORE, 1)[0])
    found: np.ndarray = positive & exact
    return found

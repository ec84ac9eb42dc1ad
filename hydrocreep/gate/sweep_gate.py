"""The gate along a sweep: every grid point judged by the rules of ``judge``'s gate that a
sweep can see, and, along a 1-D sweep, the values where the gate changes, located.

A grid point passes when its verdict is ``stable``, its creep margin meets ``gate.min_margin``
and its breakaway margin ``gate.min_breakaway_margin`` (:func:`~hydrocreep.gate.rules.
margins_passed`, rules ``low-margin`` and ``low-breakaway-margin``), and the rotor breaks away
at every rotor angle at zero load pressure (rule ``cannot-start``): the gate ``judge`` applies
to a point, at the sweep's fidelity. ``judge``'s other gates (the step-down floor, the creep
probability of a spec with tolerances) and the spec's waivers are not applied: a sweep varies
the design they were written for.

The pass set is the intersection of the rules' pass sets, so the gate changes where one rule
changes and the others pass: between two grid values whose gate differs, the boundary is the
last crossing of a rule that turns to passing (values above pass) or the first that turns to
failing (values above fail), each located on its own quantity
(:func:`~hydrocreep.studies.sweep.margin_crossings`, :func:`~hydrocreep.studies.sweep.
breakaway_crossings`, :func:`~hydrocreep.studies.sweep.start_crossings`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hydrocreep.gate.rules import margins_passed
from hydrocreep.model.assessment import VERDICTS, Verdict
from hydrocreep.studies.sweep import Sweep, breakaway_crossings, margin_crossings, start_crossings

__all__ = ["GateBoundary", "SweepGate", "gate_boundaries", "sweep_gate"]


@dataclass(frozen=True)
class GateBoundary:
    """Where the gate of a 1-D sweep changes: the swept field's SI ``value``, whether the values
    above it pass (``rising``), and the ``rule`` whose crossing it is (``low-margin``,
    ``low-breakaway-margin``, ``cannot-start``). A change no rule's crossing was found for (two
    rules crossing within one grid step in opposite senses) is not located: ``rule`` is ``""``,
    ``value`` NaN, and ``bracket`` the two grid values [SI] it lies between."""

    value: float
    rising: bool
    rule: str
    bracket: tuple[float, float] | None = None


@dataclass(frozen=True)
class SweepGate:
    """Each grid point against the gate (bool arrays of the grid's shape): ``passed`` the whole
    gate, ``margins`` the verdict and margins' rules, ``breakaway`` rule ``low-breakaway-margin``
    alone, ``starts`` rule ``cannot-start``."""

    passed: NDArray[np.bool_]
    margins: NDArray[np.bool_]
    breakaway: NDArray[np.bool_]
    starts: NDArray[np.bool_]


def sweep_gate(sweep: Sweep) -> SweepGate:
    """The gate at every grid point of ``sweep``.

    Parameters
    ----------
    sweep
        Sweep, the sweep (at its own fidelity)

    Returns
    -------
    gate : SweepGate
        the grid's pass/fail, by rule
    """
    from hydrocreep.gate.rules import breakaway_margin_passed

    gate = sweep.spec.gate
    shape = np.shape(sweep.margin)
    verdicts = np.asarray(VERDICTS, dtype=object)[np.ravel(sweep.verdict_code)]
    margins = margins_passed(verdicts, np.ravel(sweep.margin), list(np.ravel(sweep.limited_by)),
                             np.ravel(sweep.breakaway_margin), float(gate.min_margin),
                             float(gate.min_breakaway_margin)).reshape(shape)
    starts = ~(np.asarray(sweep.fraction_no_breakaway) > 0.0)
    breakaway = breakaway_margin_passed(sweep.breakaway_margin, float(gate.min_breakaway_margin))
    return SweepGate(margins & starts, margins, breakaway, starts)


def gate_boundaries(sweep: Sweep, gate: SweepGate) -> tuple[GateBoundary, ...]:
    """Where the gate of a 1-D sweep changes (none for a map), each at the rule crossing that
    makes it.

    Parameters
    ----------
    sweep
        Sweep, the sweep
    gate
        SweepGate, its grid against the gate (:func:`sweep_gate`)

    Returns
    -------
    boundaries : tuple[GateBoundary, ...]
        in the order of the grid, SI
    """
    if len(sweep.axes) != 1:
        return ()
    passed = gate.passed
    values = np.asarray(sweep.axes[0].values, dtype=float)
    changes = np.flatnonzero(passed[:-1] != passed[1:]).tolist()
    if not changes:
        return ()
    crossings = _rule_crossings(sweep)
    found = []
    for k in changes:
        low, high = sorted((float(values[k]), float(values[k + 1])))
        rising = bool(passed[k + 1] if values[k + 1] > values[k] else passed[k])
        inside = [c for c in crossings if low <= c.value <= high and c.rising == rising]
        if inside:   # the last rule to turn to passing, or the first to turn to failing
            found.append(max(inside, key=lambda c: c.value) if rising else min(inside, key=lambda c: c.value))
        else:
            found.append(GateBoundary(float("nan"), rising, "", (low, high)))
    return tuple(found)


def _rule_crossings(sweep: Sweep) -> list[GateBoundary]:
    """Every rule's crossings along the sweep: the margin's gate (or, for a gate of 1 or less, the
    verdict's changes to and from ``stable``), the breakaway margin's gate, the start-up."""
    gate = sweep.spec.gate
    found = [GateBoundary(b.value, b.above is Verdict.STABLE, "low-margin") for b in sweep.boundaries()
             if (b.above is Verdict.STABLE) != (b.below is Verdict.STABLE)]
    if gate.min_margin > 1.0:   # a gate of 1 or less is met where the verdict is stable
        found += [GateBoundary(value, rising, "low-margin")
                  for value, rising in margin_crossings(sweep, float(gate.min_margin))]
    found += [GateBoundary(value, rising, "low-breakaway-margin")
              for value, rising in breakaway_crossings(sweep, float(gate.min_breakaway_margin))]
    found += [GateBoundary(value, rising, "cannot-start") for value, rising in start_crossings(sweep)]
    return found

"""Verdicts of higher fidelity than the paper's closed form, for ``judge --fidelity``.

``nonlinear``: each point through the exact stick-slip engine (:mod:`hydrocreep.stick_slip`)
with the cavitation clamp, from the start state for three natural periods: long enough for the
first trough (about half a damped period after the first peak) and, when the rotor sticks, for
the restart that follows, which the engine computes in closed form whenever it comes. The
rotor creeps when it stops; it is stable when it runs through the horizon without a stop.
"""

from __future__ import annotations

import math

import numpy as np

from hydrocreep.design import Fluid, OperatingConditions, Transformer

__all__ = ["FIDELITIES", "HORIZON_PERIODS", "nonlinear_verdicts"]

#: The fidelities ``judge`` offers.
FIDELITIES = ("linear", "nonlinear")
#: How long the nonlinear check simulates, in natural periods 2 pi/omega_n.
HORIZON_PERIODS = 3.0


def nonlinear_verdicts(
    transformer: Transformer, fluid: Fluid, conditions: OperatingConditions, linear: list[str],
) -> list[str]:
    """The verdict of each point (fields arrays of one length, or scalars) by the exact engine;
    points whose closed-form verdict is ``no-breakaway``, ``invalid-friction`` or ``unstable``
    keep it (there is no start-up to simulate)."""
    import dataclasses

    from hydrocreep.stick_slip import STICK, SlideSystem, simulate_stick_slip

    count = len(linear)
    out = []
    for index in range(count):
        if linear[index] not in ("stable", "creeps"):
            out.append(linear[index])
            continue

        def one(item: object) -> object:
            return dataclasses.replace(item, **{  # type: ignore[type-var]
                f.name: (float(np.asarray(getattr(item, f.name), dtype=float).ravel()[index])
                         if np.size(getattr(item, f.name)) > 1 else float(np.asarray(getattr(item, f.name), dtype=float)))
                for f in dataclasses.fields(item) if getattr(item, f.name) is not None})

        system = SlideSystem.from_design(one(transformer), one(fluid), one(conditions))  # type: ignore[arg-type]
        wn = system.natural_frequency
        if not (wn > 0 and math.isfinite(wn)):
            out.append(linear[index])
            continue
        horizon = HORIZON_PERIODS * 2.0 * math.pi / wn
        simulation = simulate_stick_slip(system, horizon, "clamp")
        stopped = any(phase.kind == STICK and phase.start <= horizon for phase in simulation.phases)
        out.append("creeps" if stopped else "stable")
    return out

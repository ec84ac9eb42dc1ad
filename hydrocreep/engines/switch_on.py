"""A machine switched on under the spec's first-order supply: its first start-up from rest.

With ``supply: {time_constant: tau}`` P_A rises from the tank's pressure as
``P_set (1 - exp(-t/tau))`` (the paper's Sec. III.C.2, conclusion 4); the rotor rests, the load
drawing its demand, until Eq. 14 breaks it away, and then starts up under the still rising
supply. The exact engine solves it in closed form (docs/derivations.md, section 25). Only this
first start-up differs from a step of the supply: once P_A has reached its set value every stop
is followed by the restart of a constant supply, so the creep verdict (the margin k*, the gate)
stays the restart's, and the switch-on is reported beside it.

The window: 40 tau (``exp(-40) = 4e-18``: P_A at its set value to rounding) and, after it, the
:data:`~hydrocreep.engines.fidelity.HORIZON_PERIODS` natural periods over which a verdict's own
start-up is followed.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from hydrocreep.engines.exact import SLIDE, Simulation, SlideSystem, simulate_stick_slip, slide_signals
from hydrocreep.engines.phase_limits import MAX_PERIODS_EXACT
from hydrocreep.errors import LimitError
from hydrocreep.model.modes import Cavitation

__all__ = ["SETTLED_TIME_CONSTANTS", "SwitchOn", "switch_on"]

#: The time constants after which the window's supply is at its set value to rounding.
SETTLED_TIME_CONSTANTS = 40.0
#: The natural periods followed after that (:data:`hydrocreep.engines.fidelity.HORIZON_PERIODS`).
_PERIODS = 3.0


@dataclass(frozen=True)
class SwitchOn:
    """The first start-up of a machine switched on at t = 0, SI; NaN where a quantity does not
    occur within the window (no breakaway, no overshoot peak, no stop)."""

    time_constant: float     # [s]
    window: float            # [s], the simulated time from switch-on
    breakaway_time: float    # [s]
    first_peak_speed: float  # [rad/s], the first maximum of the speed after breakaway
    first_peak_time: float   # [s]
    steady_speed: float      # [rad/s], at the set supply pressure (Eq. 17)
    first_stop_time: float   # [s], the first stop after breakaway

    @property
    def overshoot(self) -> float:
        """``(first peak - steady) / steady`` [-]; NaN without a peak or a steady speed."""
        if self.steady_speed == 0.0:
            return math.nan
        return (self.first_peak_speed - self.steady_speed) / self.steady_speed

    @property
    def stops(self) -> bool:
        """Whether the rotor stops in the window after breaking away."""
        return not math.isnan(self.first_stop_time)


def switch_on(system: SlideSystem, time_constant: float, cavitation: Cavitation) -> SwitchOn:
    """The point switched on at t = 0 under a first-order supply of ``time_constant`` [s].

    Parameters
    ----------
    system
        SlideSystem, the point's constants at its set supply pressure (SI)
    time_constant
        tau of the supply, [s]
    cavitation
        the load's cavitation model

    Returns
    -------
    start : SwitchOn
        the first start-up, SI
    """
    rising = dataclasses.replace(system, supply_lag=system.supply_pressure, supply_rate=1.0 / time_constant)
    period = 2.0 * math.pi / system.natural_frequency
    window = SETTLED_TIME_CONSTANTS * time_constant + _PERIODS * period
    if not window <= MAX_PERIODS_EXACT * period:
        raise LimitError(f"the switch-on's window, {SETTLED_TIME_CONSTANTS:g} time constants ({window:.6g} s), is "
                         f"more than {MAX_PERIODS_EXACT:,} natural periods of the point ({period:.6g} s each), the limit "
                         f"of one exact simulation: a time constant up to "
                         f"{(MAX_PERIODS_EXACT - _PERIODS) * period / SETTLED_TIME_CONSTANTS:.6g} s is simulated")
    simulation = simulate_stick_slip(rising, window, cavitation, until_stop=True, from_rest=True)
    breakaway = simulation.breakaway_time
    peak, when = _first_peak(simulation)
    stops = [t for t in simulation.stop_times if t <= window]
    return SwitchOn(time_constant, window, breakaway if breakaway <= window else math.nan, peak, when,
                    system.steady_speed, stops[0] if stops else math.nan)


def _first_peak(simulation: Simulation) -> tuple[float, float]:
    """(speed [rad/s], time [s]) of the first maximum of the speed after breakaway: an extremum
    of a slide's closed form at which the speed's curvature is negative (a clamp's or a
    cavity's speed rises monotonically under a rising supply); NaN where there is none."""
    for phase in simulation.phases[simulation.breakaway_index:]:
        if phase.kind != SLIDE or phase.start > simulation.duration:
            continue
        omega, _ = slide_signals(phase.system, phase.speed, phase.pressure)
        length = min(phase.end, simulation.duration) - phase.start
        curvature = omega.derivative().derivative()
        for t in omega.extrema(length):
            if float(curvature(t)) < 0.0:
                return float(omega(t)), phase.start + float(t)
    return math.nan, math.nan

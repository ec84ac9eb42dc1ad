"""The switch-on under the spec's first-order supply in words (:mod:`hydrocreep.engines.switch_on`)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from hydrocreep.gate.results import DesignJudgement
from hydrocreep.report.unit_systems import amount
from hydrocreep.specfile.safe_text import printable

if TYPE_CHECKING:   # the engine is imported only by a judgement that has a first-order supply
    from hydrocreep.engines.switch_on import SwitchOn

__all__ = ["supply_not_modelled", "switch_on_lines", "switch_on_text"]


def switch_on_text(found: SwitchOn | str) -> str:
    """A point's first start-up from switch-on, in a sentence.

    Parameters
    ----------
    found
        SwitchOn, or the reason it is not given (str)

    Returns
    -------
    text : str
        the sentence
    """
    if isinstance(found, str):
        return f"switch-on not given: {found}"
    start = f"switched on with the supply's time constant {amount(found.time_constant, 's')}"
    if math.isnan(found.breakaway_time):
        return f"{start}, the rotor does not break away in the {amount(found.window, 's')} simulated"
    text = f"{start}, it breaks away at {amount(found.breakaway_time, 's')}"
    if not math.isnan(found.first_peak_speed):
        text += (f", first peak {amount(found.first_peak_speed, 'rad/s')} at "
                 f"{amount(found.first_peak_time, 's')} (overshoot {100 * found.overshoot:.3g} %)")
    if found.stops:
        return text + (f", and stalls at {amount(found.first_stop_time, 's')}; every restart after the rise is "
                       "the set pressure's, which the verdict judges")
    return text + f", and runs on without a stop to {amount(found.window, 's')}"


def switch_on_lines(design: DesignJudgement, quiet: bool = False) -> list[str]:
    """The text report's line of each point's switch-on (none without ``supply:``, or quiet).

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    quiet
        whether the report is ``--quiet``

    Returns
    -------
    lines : list[str]
        list of the lines
    """
    if quiet or not design.switch_on:
        return []
    return [f"{printable(point.name)}: {switch_on_text(found)}"
            for point, found in zip(design.loaded.spec.operating_points, design.switch_on)]


#: What each study rates at the set supply pressure, for :func:`supply_not_modelled`.
_RATED = {"nameplate": "every rating (the lowest stable speeds and flows, the step-down floors, the smooth running)",
          "sweep": "every value's margin and verdict, and the boundaries",
          "uncertainty": "every draw's margin and verdict, and the creep probability"}


def supply_not_modelled(time_constant: float, command: str) -> str:
    """The note of a study that rates a spec with a first-order ``supply:`` (its time constant
    [s]) at the set pressure, as judge's verdict does: the rise is modelled by ``judge`` (each
    point's switch-on beside the verdict) and ``simulate`` only.

    Parameters
    ----------
    time_constant
        the spec's ``supply.time_constant``, [s]
    command
        the study, ``nameplate``, ``sweep`` or ``uncertainty``

    Returns
    -------
    note : str
        the sentence
    """
    return (f"the spec's supply (a first-order rise, time constant {amount(time_constant, 's')}) is not modelled by "
            f"{command}, which takes {_RATED[command]} at the set supply pressure, as judge's verdict does; judge "
            "shows each point's switch-on beside its verdict, and simulate runs it")


"""The fidelity a study other than ``judge`` runs at (``nameplate``, ``sweep``): a member of
:class:`~hydrocreep.model.modes.Fidelity`, checked as ``judge`` checks its own, the piston
fidelity refused with what it would cost."""

from __future__ import annotations

from hydrocreep.errors import InputError
from hydrocreep.model.modes import Fidelity, mode

__all__ = ["study_fidelity"]


#: What the piston fidelity would cost each study that refuses it.
_PISTON_COST = {
    "nameplate": ("a search on the load flow of discrete-piston runs at the worst breakaway angle at every cell of the "
                  "grid and of each zoom (seconds a run, hours a plate)"),
    "sweep": ("a worst-angle search and a margin bisection of discrete-piston runs at every grid point and every "
              "step of each boundary's bisection (seconds a point)"),
}


def study_fidelity(fidelity: Fidelity | str, study: str = "nameplate") -> Fidelity:
    """The fidelity ``study`` (``nameplate`` or ``sweep``) is computed at, as ``judge`` takes it
    (:func:`hydrocreep.model.modes.mode`); ``piston`` is refused with what it would cost.

    Parameters
    ----------
    fidelity
        the fidelity asked for (``linear``, ``nonlinear``, ``piston``)
    study
        the study, ``nameplate`` or ``sweep``

    Returns
    -------
    fidelity : Fidelity
        the one the study is computed at
    """
    chosen = mode(Fidelity, fidelity, "fidelity")
    if chosen == Fidelity.PISTON:
        raise InputError(f"{study} does not run at --fidelity piston: it would need {_PISTON_COST[study]}; use "
                         "--fidelity nonlinear (the exact engine) or linear (the closed form)")
    return chosen

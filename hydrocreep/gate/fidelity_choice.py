"""The fidelity of a command other than ``judge`` (``nameplate``, ``sweep``), chosen as ``judge``
chooses its own: the command line's ``--fidelity``, else the ``fidelity`` of the project config
nearest the spec (:mod:`hydrocreep.gate.project_config`), else
:data:`~hydrocreep.model.modes.DEFAULT_FIDELITY`."""

from __future__ import annotations

from collections.abc import Sequence

from hydrocreep.gate.project_config import project_config
from hydrocreep.model.modes import DEFAULT_FIDELITY, Fidelity, mode

__all__ = ["chosen_fidelity"]


def chosen_fidelity(paths: Sequence[str], fidelity: Fidelity | str | None) -> Fidelity:
    """``fidelity`` if given, else the nearest project config's above ``paths``, else the default;
    an unknown value is an :class:`~hydrocreep.errors.InputError` listing the fidelities.

    Parameters
    ----------
    paths
        the paths judged
    fidelity
        the fidelity given (``--fidelity``), or None

    Returns
    -------
    fidelity : Fidelity
        Fidelity
    """
    if fidelity is None:
        config = project_config(paths)
        if config is not None and "fidelity" in config.given and config.fidelity is not None:
            fidelity = config.fidelity
    return mode(Fidelity, fidelity if fidelity is not None else DEFAULT_FIDELITY, "fidelity")

"""The gate's word on a spec that ``fit --write`` is about to write: would ``judge`` take it?"""

from __future__ import annotations

from hydrocreep.gate.judge import judge_specs, point_problems
from hydrocreep.model.assessment import Verdict
from hydrocreep.model.modes import Fidelity
from hydrocreep.specfile.loader import parse_spec
from hydrocreep.specfile.problems import SpecError

__all__ = ["fitted_spec_problems"]


def fitted_spec_problems(text: str, file: str, extends_root: str | None = None) -> list[str]:
    """Why ``judge`` would reject the fitted spec ``text`` (to be written as ``file``): it does not
    validate, or a point has no start-up to judge (``invalid-friction``, ``no-breakaway``) or no
    trustworthy verdict; [] when it would judge it.

    Parameters
    ----------
    text
        the fitted spec's text
    file
        the file it is to be written as
    extends_root
        the folder its ``extends`` may read from, or None

    Returns
    -------
    problems : list[str]
        list of messages, [] when judge would judge it
    """
    try:
        loaded = parse_spec(text, file, extends_root)
    except SpecError as error:
        return [str(problem) for problem in error.problems]
    # whether each point starts is the closed form's question (Eq. 14), at any fidelity
    design = judge_specs([loaded], advise=None, fidelity=Fidelity.LINEAR, probability=False)[0]
    found = [str(problem) for problem in point_problems(design)]
    for index, point in enumerate(loaded.spec.operating_points):
        verdict = design.verdict_of(index)
        if verdict in (Verdict.INVALID_FRICTION, Verdict.NO_BREAKAWAY):
            found.append(f"{file}: operating point {point.name!r} would be {verdict} with the fitted values")
    return found

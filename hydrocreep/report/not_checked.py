"""What a judge run did not check: the fidelities not run, the gates not set, the failures it
accepted (waived, or known from a baseline), the files it left out. Every report says so, so
that a green gate is never read as more than it is."""

from __future__ import annotations

from typing import Any

from hydrocreep.gate.results import JudgeReport

__all__ = ["not_checked", "not_checked_entries", "run_note_errors", "severity_sentences"]

_FIDELITY_NAMES = {"nonlinear": "the nonlinear start-up (exact engine, the load's cavitation model)",
                   "piston": "the discrete-piston model at the worst breakaway angle"}


def not_checked(report: JudgeReport) -> list[str]:
    """One sentence for each kind of thing the run did not check (nothing when it checked all),
    none of a rule the run ignores; last, the severities the run set and the rules it ignored
    (:func:`severity_sentences`).

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    sentences : list[str]
        list of the sentences
    """
    from hydrocreep.gate.severity import Severities

    severities = report.adoption.severities if report.adoption is not None else Severities()
    return [sentence for rule, sentence in not_checked_entries(report) if not severities.ignored(rule)] + \
        severity_sentences(severities)


def run_note_errors(report: JudgeReport) -> list[tuple[str, str]]:
    """(rule, sentence) of each sentence of :func:`not_checked` whose rule the run's severities
    make an error (``--select fidelities-not-run``): each fails the run, and the reports that
    list failures list it.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    errors : list[tuple[str, str]]
        list of (rule, sentence)
    """
    severities = report.adoption.severities if report.adoption is not None else None
    return [(rule, sentence) for rule, sentence in not_checked_entries(report)
            if severities is not None and severities.blocks(rule)]


def severity_sentences(severities: Any) -> list[str]:
    """``severities: low-margin warning (--warn), ...`` and ``ignored: cavitation (--ignore)``:
    the rules whose severity the run set (not their default), and those it does not report.

    Parameters
    ----------
    severities
        Severities, the run's

    Returns
    -------
    sentences : list[str]
        list of the sentences
    """
    changed = [(rule, level, origin) for rule, level, origin in severities.changed if level != "ignore"]
    ignored = [(rule, origin) for rule, level, origin in severities.changed if level == "ignore"]
    found = []
    if changed:
        found.append("severities: " + ", ".join(f"{rule} {level} ({origin})" for rule, level, origin in changed)
                     + "; the others their default")
    if ignored:
        found.append("ignored: " + ", ".join(f"{rule} ({origin})" for rule, origin in ignored)
                     + ": not reported in this run")
    return found


def not_checked_entries(report: JudgeReport) -> list[tuple[str, str]]:
    """Each sentence of :func:`not_checked` with its rule (``fidelities-not-run``, ...).

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    entries : list[tuple[str, str]]
        list of (rule, sentence)
    """
    from hydrocreep.gate.tally import tally_of

    found: list[tuple[str, str]] = []
    tally = tally_of(report)
    missing = [name for name in ("nonlinear", "piston") if name not in tally.fidelities]
    if tally.designs and missing:
        found.append(("fidelities-not-run", "fidelities not run: " + "; ".join(_FIDELITY_NAMES[name] for name in missing)
                     + f" (--fidelity {'|'.join(missing)})"))
    if tally.ungated:
        found.append(("gate-not-set", (f"gate not set: the creep probability of {len(tally.ungated)} design(s) with "
                      f"tolerances ({_names(tally.ungated)}): no gate.max_creep_probability or --max-creep-probability")))
    if tally.untoleranced:
        found.append(("spread-not-checked", (f"not checked: the spread of the units built, for {len(tally.untoleranced)} "
                      "design(s) without tolerances")))
    simulated = tally.simulate_only
    if simulated:
        found.append(("not-checked", (f"not judged with: the simulation: block of {len(simulated)} design(s) "
                      f"({_names(simulated)}), simulate's own friction and load; judge takes the paper's Coulomb "
                      "friction (Eq. 4-5) and the load of its load: block")))
    waived = [f"{design} / {point} (" + "; ".join(f"{rule}, until {expires}" for rule, expires in rules) + ")"
              for design, point, rules in tally.waived]
    if waived:
        found.append(("not-checked", f"waived: {len(waived)} failing point(s) not gated: {_names(waived)}"))
    if tally.known and report.adoption is not None:
        found.append(("not-checked", (f"baseline: {tally.known} known failing point(s) not gated, no worse than in "
                      f"{report.adoption.baseline.path}")))
    if report.skipped:
        found.append(("not-checked", f"skipped: {len(report.skipped)} file(s) or folder(s): "
                      + _names([f"{path} ({why})" for path, why in report.skipped])))
    invalid = sorted({problem.file for problem in report.problems})
    if invalid:
        found.append(("not-checked", (f"not judged: {len(invalid)} file(s) that could not be read or validated: "
                      f"{_names(invalid)}")))
    return found


def _names(items: list[str], shown: int = 5) -> str:
    text = ", ".join(items[:shown])
    return text + (f" and {len(items) - shown} more" if len(items) > shown else "")

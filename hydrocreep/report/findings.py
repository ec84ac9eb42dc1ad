"""Gate failures and spec problems as findings with stable rule ids, for CI reporters.

A finding's fingerprint identifies the same problem across runs and edits: it hashes the rule,
the file, the design and the point (or the field), never a line number.
"""

from __future__ import annotations

import hashlib
import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.gate.rules import REGISTRY, RULE_IDS, Rule, failure_rule_id, failure_rule_ids
from hydrocreep.model.assessment import Verdict
from hydrocreep.model.modes import Cavitation, Fidelity
from hydrocreep.report.load_changes import STEP_DOWN_REASONS
from hydrocreep.report.unit_systems import amount, convert, quantity_unit
from hydrocreep.specfile.safe_text import printable

if TYPE_CHECKING:
    from hydrocreep.studies.advice import Suggestion

__all__ = [
    "NO_TOLERANCES_NOTE",
    "RULES",
    "Finding",
    "Note",
    "Rule",
    "failure_message",
    "failure_rule",
    "fidelity_difference",
    "findings",
    "notes",
    "point_message",
    "probability_text",
    "rule_message",
    "startability_lines",
    "startability_text",
    "step_down_text",
]


#: The failure rules of the registry (:data:`hydrocreep.gate.rules.REGISTRY`), by id.
RULES: dict[str, Rule] = {rule_id: REGISTRY[rule_id] for rule_id in RULE_IDS}


@dataclass(frozen=True)
class Finding:
    """One failure to report: a point that failed the gate, or a problem with a spec."""

    rule: Rule
    file: str
    line: int | None
    title: str
    message: str
    fingerprint: str
    #: ``error`` fails the run; ``note`` a failure the run accepts (waived, or known from the
    #: baseline) or of severity ``info``; ``warning`` of severity ``warning`` (an unused waiver
    #: without --strict-waivers)
    level: str = "error"
    #: the waiver that accepts it (:class:`hydrocreep.gate.waivers.Waiver`), or None
    waiver: Any = None
    #: against a baseline: ``new``, ``unchanged`` or ``updated`` (SARIF's baselineState), or None
    baseline_state: str | None = None
    #: the rule's severity in the run (``error``, ``warning``, ``info``), accepted or not
    severity: str = "error"


#: A finding's level for each severity (SARIF's levels: ``note`` for ``info``).
LEVEL_OF_SEVERITY = {"error": "error", "warning": "warning", "info": "note"}


def _fingerprint(*parts: str) -> str:
    # a file name that is not UTF-8 reaches Python as lone surrogates: their bytes, as named
    return hashlib.sha256("\x1f".join(parts).encode("utf-8", "surrogateescape")).hexdigest()


def relative_path(path: str) -> str:
    """Paths as CI systems want them: relative to the working directory, with forward slashes.

    Parameters
    ----------
    path
        a file's path

    Returns
    -------
    path : str
        relative to the working directory, with forward slashes
    """
    try:
        relative = os.path.relpath(path)
    except ValueError:  # another drive on Windows
        relative = path
    return relative.replace(os.sep, "/")


def cavitation_note(lowest_pressure: float, model: Cavitation = Cavitation.CAVITY) -> str:
    """The note on a point whose closed-form start-up needs the oil to carry tension; ``model``
    the load's cavitation model.

    Parameters
    ----------
    lowest_pressure
        the start-up's lowest load pressure (Eq. 10), [Pa]
    model
        the load's cavitation model

    Returns
    -------
    text : str
        the note
    """
    held = ("until the rotor has refilled the void the load draws meanwhile (cavity model)" if model == "cavity"
            else "until the rotor delivers the demand (clamp model: a load that yields)")
    return (f"the closed-form start-up takes the load pressure down to {amount(lowest_pressure, 'Pa')}; "
            "oil cavitates at 0, so the linear model is outside its range there "
            f"(judge --fidelity nonlinear and hydrocreep simulate hold P_B at 0 {held})")


def advice_text(suggestion: Suggestion, with_unit: bool = True, passing: bool = False) -> str:
    """``raise transformer.rotor_inertia to 0.0162 kg*m^2 (+62 %)`` in the field's display unit;
    for a change that cannot reach the gate, the best margin it gives and where. On a ``passing``
    point the value is where the margin is lost: ``keep transformer.rotor_inertia above ...``.

    Parameters
    ----------
    suggestion
        Suggestion, one parameter's change (SI)
    with_unit
        whether the value has its unit
    passing
        whether the point passes (the value is where the margin is lost)

    Returns
    -------
    text : str
        the phrase
    """
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.specfile.units import DIMENSIONS

    s = suggestion
    parameter = SWEEPABLE[s.parameter]
    if parameter.dimension is None:
        shown, label = s.value / parameter.display_factor, parameter.display_unit
    else:
        display = quantity_unit(DIMENSIONS[parameter.dimension].si_unit, parameter.display_unit,
                                parameter.display_factor, display_offset=parameter.display_offset)
        shown, label = display.from_si(s.value), display.label
    unit = f" {label}" if label and with_unit else ""
    change = f"{s.relative_change * 100:+.3g} %"
    if not s.reaches_gate:
        return (f"{s.parameter} alone cannot reach the gate: at best margin {s.best_margin:.3g} "
                f"at {shown:.4g}{unit} ({change})")
    check = ", confirmed at the gating fidelity" if s.confirmed else ""
    if passing:
        side = "below" if s.relative_change > 0 else "above"
        return f"keep {s.parameter} {side} {shown:.4g}{unit} ({change}{check})"
    verb = "raise" if s.relative_change > 0 else "lower"
    return f"{verb} {s.parameter} to {shown:.4g}{unit} ({change}{check})"


def advice_summary(design: DesignJudgement, index: int, count: int = 2) -> str:
    """The ``count`` smallest changes that make the point pass, for a one-line message.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index
    count
        the most changes named

    Returns
    -------
    text : str
        the phrase, or ""
    """
    reaching = [s for s in design.advice_of(index) if s.reaches_gate]
    return "; ".join(advice_text(s) for s in reaching[:count])


def point_message(verdict: Verdict, margin: float, gate: float, zeta: float, Z: float, Z0: float,
                  lowest_flow: float) -> str:
    """What failed at a point, with the numbers behind it (``lowest_flow`` [m^3/s]).

    Parameters
    ----------
    verdict
        Verdict, the point's
    margin
        k* (Z/Z0 at linear fidelity), [-]
    gate
        the gate's ``min_margin``, [-]
    zeta
        the damping ratio (Eq. 16), [-]
    Z
        the creep index (Eq. 25), [-]
    Z0
        the critical line at zeta (Eq. 33), [-]
    lowest_flow
        the lowest stable flow (Eq. 36), [m^3/s]

    Returns
    -------
    text : str
        the message
    """
    if verdict is Verdict.CREEPS:
        return (f"creeps: Z = {Z:.4g} < Z0 = {Z0:.4g} (zeta = {zeta:.4g}, margin {margin:.3g}); "
                f"lowest stable flow {amount(lowest_flow, 'm^3/s')}")
    if verdict is Verdict.STABLE:
        return f"margin Z/Z0 = {margin:.3g} is below the gate's {gate:g} (zeta = {zeta:.4g}, Z = {Z:.4g}, Z0 = {Z0:.4g})"
    if verdict is Verdict.NO_BREAKAWAY:
        return "no-breakaway: the supply torque cannot overcome the static friction; the rotor never starts"
    if verdict is Verdict.UNSTABLE:
        return f"unstable: damping ratio zeta = {zeta:.4g} is not positive"
    return "invalid-friction: the Coulomb torque at breakaway is not below the static friction torque"


NO_TOLERANCES_NOTE = "the spec has no tolerances, so the creep-probability gate does not apply to it"


def probability_text(design: DesignJudgement, index: int) -> str:
    """``creep probability 10.6 % (95 %: 10.4 – 10.8 %, 20,000 units) above the gate's 5 %``.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    text : str
        the phrase
    """
    study = design.probability_study(index)
    low, high = study.creep_probability_interval
    relation = "within" if design.probability_passed(index) else "above"
    _, unstarted = design.failing_units(index)
    judged_by = "" if design.fidelity == "linear" else f", each unit judged {fidelity_phrase(design)}"
    text = (f"creep probability {100 * study.creep_probability:.3g} % (95 %: {100 * low:.3g} – {100 * high:.3g} %, "
            f"{study.samples:,} units{judged_by})")
    if unstarted:
        fail_low, fail_high = design.failing_units_interval(index)
        from hydrocreep.report.uncertainty import failing_causes

        text += (f", and {unstarted:,} units that do not creep fail ({failing_causes(study)}): "
                 f"{100 * fail_low:.3g} – {100 * fail_high:.3g} % fail in all")
    assert design.max_creep_probability is not None  # a probability is judged only against a gate
    return f"{text} {relation} the gate's {100 * design.max_creep_probability:g} %"


def fidelity_phrase(design: DesignJudgement) -> str:
    """How the gating fidelity judged: ``by the exact engine (cavity model: the load keeps its flow)``.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec

    Returns
    -------
    text : str
        the phrase
    """
    if design.fidelity == "linear":
        return "by the closed form"
    load = design.loaded.spec.load
    model = ("throttle load" if load.type == "throttle" else
             "cavity model: the load keeps its flow" if load.cavitation_model == "cavity"
             else "clamp model: the load yields its flow")
    if design.fidelity == "nonlinear":
        return f"by the exact engine ({model})"
    return f"with discrete pistons at the worst breakaway angle ({model})"


def breakaway_limit_text(design: DesignJudgement, index: int) -> str:
    """The ``breakaway-limit`` note: the gating margin is the breakaway limit.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    text : str
        the note
    """
    return (f"the margin {design.margin_of(index):.3g} is the breakaway limit: no impulse up to it makes the "
            "start-up creep; beyond it the averaged pistons cannot break the rotor away")


def no_breakaway_angles_text(design: DesignJudgement, index: int) -> str:
    """The ``startability`` note: the rotor angles at which the pistons cannot break away.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    text : str
        the note
    """
    ranges, fraction = design.no_breakaway_angles[index]
    shown = ", ".join(f"{convert(low, 'rad'):.3g}-{amount(high, 'rad', '.3g')}" for low, high in ranges)
    return (f"at {100 * fraction:.3g} % of the rotor angles of a piston pitch ({shown}) the pistons facing "
            "port A cannot overcome the static friction: a rotor resting there never starts")


def fidelity_findings(design: DesignJudgement, index: int) -> list[str]:
    """What a higher fidelity found at a point beyond its verdict: a margin at the breakaway limit,
    rotor angles at which the pistons cannot break away.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    findings : list[str]
        list of sentences
    """
    found = []
    if design.fidelity != "linear" and design.limited_by(index) == "breakaway":
        found.append(breakaway_limit_text(design, index))
    if design.no_breakaway_angles and design.no_breakaway_angles[index][1] > 0:
        found.append(no_breakaway_angles_text(design, index))
    return found


def _pitch_text(pitch: float) -> str:
    return amount(pitch, "rad")


def startability_text(design: DesignJudgement, index: int) -> str:
    """Why a point fails ``cannot-start``: the share of the rotor angles, the pistons' torque and
    where, in degrees within the first piston pitch.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    text : str
        the sentence
    """
    found = design.startability
    assert found is not None   # judged at every point
    T_s = float(found.static_friction_torque[index])
    pitch = float(found.pitch[index])
    first = [(low, high) for low, high in found.angles(index) if low < pitch]
    if len(first) > 1 and first[0][0] == 0.0 and first[-1][1] > pitch:
        first = first[1:]   # the interval from 0 is the last one's, across the revolution's end: said once
    where = ", ".join(f"{convert(low, 'rad'):.4g}-{amount(high, 'rad')}" for low, high in first)
    text = (f"cannot start at {100 * float(found.fraction[index]):.3g} % of the rotor angles ({where}, and every "
            f"{_pitch_text(pitch)} on): at rest there with no load pressure the pistons facing port A give as "
            f"little as {amount(float(found.worst_torque[index]), 'N*m')} (at "
            f"{amount(float(found.worst_angle[index]), 'rad')}; {amount(float(found.mean_torque[index]), 'N*m')} on "
            f"average) against T_s = {amount(T_s, 'N*m')}, so a rotor that comes to rest there never restarts")
    later = design.startability_at_breakaway
    if later is not None and math.isfinite(float(later.fraction[index])):
        text += (f"; at the breakaway pressure {amount(float(later.load_pressure[index]), 'Pa')} they cannot break it "
                 f"away at {100 * float(later.fraction[index]):.3g} % of the angles")
    return text


def startability_lines(design: DesignJudgement, quiet: bool = False) -> list[str]:
    """The text report's line of each point that cannot start at every rotor angle.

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
    return [f"{printable(point.name)}: {startability_text(design, index)}"
            for index, point in enumerate(design.loaded.spec.operating_points)
            if not design.starts_everywhere(index) and not (quiet and design.passed[index])]


def fidelity_lines(design: DesignJudgement, quiet: bool = False,
                   shown: Callable[[str], str] = lambda rule: "warning") -> list[str]:
    """The text report's lines of :func:`fidelity_difference` and :func:`fidelity_findings`;
    ``shown(rule)``: each note rule's severity (none of a rule it says ``ignore``).

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    quiet
        whether the report is ``--quiet``
    shown
        ``shown(rule)``, each note rule's severity

    Returns
    -------
    lines : list[str]
        list of the lines
    """
    from hydrocreep.gate.notes import design_note_sites

    texts: dict[str, Callable[[int, str], str]] = {
        "fidelities-differ": lambda i, name: f"fidelities differ at {name}: {fidelity_difference(design, i)}",
        "breakaway-limit": lambda i, name: f"{name}: {breakaway_limit_text(design, i)}",
        "startability": lambda i, name: f"{name}: {no_breakaway_angles_text(design, i)}"}
    lines = []
    for site in design_note_sites(design):
        if site.rule not in texts or site.index is None or (quiet and design.passed[site.index]):
            continue
        if shown(site.rule) != "ignore":
            name = printable(design.loaded.spec.operating_points[site.index].name)
            lines.append(texts[site.rule](site.index, name))
    return lines


def failure_rule(design: DesignJudgement, index: int) -> Rule:
    """The primary rule a failing point breaks (:func:`hydrocreep.gate.rules.failure_rule_id`).

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    rule : Rule
        the rule's registry entry
    """
    return RULES[failure_rule_id(design, index)]


#: The rules whose message is the verdict's or the creep margin's (:func:`_verdict_failure`).
_VERDICT_RULES = ("creep", "no-breakaway", "unstable", "invalid-friction", "low-margin")
#: The order of a point's rules in its message: the verdict's and the margins' first.
_MESSAGE_ORDER = (*_VERDICT_RULES, "low-breakaway-margin", "cannot-start", "creep-probability", "step-down")


def rule_message(design: DesignJudgement, index: int, rule: str) -> str:
    """Why point ``index`` breaks ``rule`` (one of :func:`~hydrocreep.gate.rules.failure_rule_ids`),
    with the numbers behind it (and, for the verdict and the creep margin, the two smallest
    changes that would make it pass).

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index
    rule
        the rule id

    Returns
    -------
    text : str
        the message
    """
    if rule in _VERDICT_RULES:
        return _verdict_failure(design, index)
    return {"low-breakaway-margin": _breakaway_failure, "cannot-start": startability_text,
            "creep-probability": probability_text, "step-down": step_down_text}[rule](design, index)


def failure_message(design: DesignJudgement, index: int) -> str:
    """Every rule the ``index``-th point of a judged design breaks, each with why
    (:func:`rule_message`), joined by ``; and``.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    text : str
        the message
    """
    broken = failure_rule_ids(design, index)
    return "; and ".join(rule_message(design, index, rule) for rule in _MESSAGE_ORDER if rule in broken)


def step_down_text(design: DesignJudgement, index: int) -> str:
    """Why point ``index`` fails ``gate.min_step_down``: the step stops the rotor, or cannot be
    judged at linear fidelity.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    text : str
        the message
    """
    gate = design.step_down_gate
    flow = float(design.load_flows[index])
    step = (f"a step of the demand from {convert(flow, 'm^3/s'):.4g} to {amount(flow * gate.fraction, 'm^3/s')} "
            f"(min_step_down {gate.fraction:g})")
    reason = str(gate.reason[index])
    if reason:
        return f"{step} cannot be judged: {STEP_DOWN_REASONS[reason]}"
    floor = float(design.step_down.flow[index])
    floor_text = f"; the step-down floor is {amount(floor, 'm^3/s')}" if math.isfinite(floor) else ""
    how = (f"its speed would undershoot to {amount(float(gate.lowest_speed[index]), 'rad/s', '.3g', 'si')}"
           if gate.fidelity == "linear"
           else f"the exact engine, {design.loaded.spec.load.cavitation_model} load")
    return f"{step} stops the running rotor ({how}){floor_text}"


def _breakaway_failure(design: DesignJudgement, index: int) -> str:
    """Why a stable point fails ``min_breakaway_margin``."""
    limited = " (the creep margin is limited by it: no impulse it can start with makes it creep)" if (
        design.limited_by(index) == "breakaway") else f" (creep margin {design.margin_of(index):.3g})"
    return (f"breakaway margin {design.breakaway_margin_of(index):.3g} {fidelity_phrase(design)} is below the gate's "
            f"min_breakaway_margin {design.min_breakaway_margin:g}{limited}")


def _verdict_failure(design: DesignJudgement, index: int) -> str:
    a = design.assessment
    chosen = Verdict(design.verdict_of(index))
    if design.fidelity != "linear" and (chosen is not a.verdict(index) or chosen is Verdict.STABLE):
        how = fidelity_phrase(design)
        if chosen is Verdict.STABLE:
            return (f"margin {design.margin_of(index):.3g} {how} is below the gate's {design.min_margin:g} (the closed "
                    f"form's margin Z/Z0 is {float(a.margin[index]):.3g})"
                    + (f"; to pass: {advice_summary(design, index)}" if advice_summary(design, index) else ""))
        return (f"{chosen.value} {how} (margin {design.margin_of(index):.3g}), while the closed form says "
                f"{a.verdict(index).value} (margin {float(a.margin[index]):.3g})"
                + (f"; to pass: {advice_summary(design, index)}" if advice_summary(design, index) else ""))
    message = point_message(a.verdict(index), float(a.margin[index]), design.min_margin, float(a.damping_ratio[index]),
                            float(a.creep_index[index]), float(a.creep_threshold[index]),
                            float(a.lowest_stable_flow[index]))
    if design.fidelity != "linear" and chosen is Verdict.CREEPS:   # the gate's margin first, the closed form's beside
        message = (f"creeps {fidelity_phrase(design)} at margin k* = {design.margin_of(index):.3g}; the closed form agrees: "
                   + message.removeprefix("creeps: ").replace(", margin ", ", margin Z/Z0 = "))
    advice = advice_summary(design, index)
    return f"{message}; to pass: {advice}" if advice else message


def _point_findings(design: DesignJudgement, index: int, adoption: Any) -> list[Finding]:
    """A failing point's findings: one for each rule it breaks, in rule order, each with the
    waiver that accepts that rule (``note``: accepted by it, or known from the baseline)."""
    from hydrocreep.report.adoption_text import failure_note

    loaded, point = design.loaded, design.loaded.spec.operating_points[index]
    file, line = loaded.point_location(index)
    change = adoption.change_at(design, index) if adoption is not None else None
    broken = failure_rule_ids(design, index)
    found = []
    for rule_id in broken:
        if adoption is not None and adoption.severities.ignored(rule_id):
            continue
        rule = RULES[rule_id]
        others = [other for other in broken if other != rule_id]
        also = f"; as it stands, the point also breaks {', '.join(others)}" if others else ""
        waiver = adoption.waiver_of(design, index, rule_id) if adoption is not None else None
        accepted = adoption is not None and (waiver is not None or adoption.known_at(design, index))
        severity = adoption.severities.of(rule_id) if adoption is not None else "error"
        found.append(Finding(
            rule, relative_path(file), line, f"{loaded.spec.name} / {point.name}: {rule.name.lower()}",
            rule_message(design, index, rule_id) + also + failure_note(adoption, design, index, rule_id),
            _fingerprint(rule.id, relative_path(loaded.path), loaded.spec.name, point.name),
            level="note" if accepted else LEVEL_OF_SEVERITY[severity], waiver=waiver,
            baseline_state=change.state if change is not None else None, severity=severity,
        ))
    return found


def findings(report: JudgeReport) -> list[Finding]:
    """Every failure in the report, points first, in file order.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    findings : list[Finding]
        list of Finding
    """
    return point_findings(report) + run_findings(report)


def point_findings(report: JudgeReport) -> list[Finding]:
    """The failures of the report's points, in file order.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    findings : list[Finding]
        list of Finding
    """
    return [finding for design in report.designs for index in range(len(design.passed))
            for finding in _point_findings(design, index, report.adoption)]


def run_findings(report: JudgeReport) -> list[Finding]:
    """The failures of the run (after its points'): its unused waivers, then its invalid specs.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    findings : list[Finding]
        list of Finding
    """
    from hydrocreep.report.adoption_text import unused_waiver_text

    adoption = report.adoption
    found: list[Finding] = []
    unused_waivers = adoption.unused if adoption is not None and not adoption.severities.ignored("unused-waiver") else []
    for unused in unused_waivers:
        found.append(Finding(
            RULES["unused-waiver"], relative_path(unused.file), unused.line,
            f"{unused.design} / {unused.point}: unused waiver", unused_waiver_text(unused),
            _fingerprint("unused-waiver", relative_path(unused.spec), unused.design, unused.point, unused.rule),
            level=LEVEL_OF_SEVERITY[adoption.severities.of("unused-waiver")],
            severity=adoption.severities.of("unused-waiver"),
        ))
    for problem in report.problems:
        found.append(Finding(
            RULES["invalid-spec"], relative_path(problem.file), problem.line,
            f"invalid spec: {problem.field}" if problem.field else "invalid spec",
            problem.message, _fingerprint("invalid-spec", relative_path(problem.file), problem.field, problem.message),
        ))
    return found


def fidelity_difference(design: DesignJudgement, index: int) -> str | None:
    """Where the fidelity that gates says otherwise than the closed form, the sentence that
    says so; None where they agree (or only the closed form ran).

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    index
        the point's index

    Returns
    -------
    text : str | None
        the sentence, or None
    """
    if design.fidelity is Fidelity.LINEAR:
        return None
    linear, other = design.verdicts[Fidelity.LINEAR][index], design.verdicts[design.fidelity][index]
    if linear == other:
        return None
    return (f"the closed form says {linear}, {fidelity_phrase(design)} {other}; the gate uses the {design.fidelity} "
            "verdict")


@dataclass(frozen=True)
class Note:
    """Something a reader of the results should know that is not a failure: a point outside
    the linear model's range, fidelities that disagree, a gate that does not apply; its
    ``rule`` (:data:`hydrocreep.gate.rules.NOTE_IDS`) and ``level`` (``error``, ``warning``,
    ``note``: its severity in the run)."""

    file: str
    line: int | None
    title: str
    message: str
    rule: str = "cavitation"
    level: str = "warning"
    #: the judged spec's path and the point's index (None: a note of the design)
    spec: str = ""
    index: int | None = None


def _note_text(site: Any) -> tuple[str, str]:
    """A note site's (title's end, message)."""
    from hydrocreep.report.load_changes import ramp_down_text, step_down_floor_text

    design, index = site.design, site.index
    cavitation = design.loaded.spec.load.cavitation_model
    if site.rule == "cavitation":
        return "cavitation", cavitation_note(float(design.assessment.startup_min_load_pressure[index]), cavitation)
    if site.rule == "fidelities-differ":
        return "fidelities differ", str(fidelity_difference(design, index))
    if site.rule == "breakaway-limit":
        return f"{design.fidelity} fidelity", breakaway_limit_text(design, index)
    if site.rule == "startability":
        return f"{design.fidelity} fidelity", no_breakaway_angles_text(design, index)
    flow = float(design.load_flows[index])
    if site.rule == "step-down-floor":
        return "step-down floor", step_down_floor_text(design.step_down, index, flow, cavitation)
    return "ramp-down time", ramp_down_text(design.ramp_down, index, flow, cavitation)


#: The notes only the text report gives at their default severity (each point has one): the
#: other reports give them when a run raises them to a warning or an error.
_TEXT_ONLY = ("step-down-floor", "ramp-down-floor")


def notes(report: JudgeReport) -> list[Note]:
    """The report's notes, in file order (cavitation, differing fidelities, ... no tolerances),
    each at its severity; none of a rule the run ignores.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    notes : list[Note]
        list of Note
    """
    from hydrocreep.gate.notes import design_note_sites
    from hydrocreep.gate.severity import Severities

    severities = report.adoption.severities if report.adoption is not None else Severities()
    found = []
    for design in report.designs:
        for site in design_note_sites(design):
            severity = severities.of(site.rule)
            if severity == "ignore" or (site.rule in _TEXT_ONLY and severity == "info"):
                continue
            if site.index is None:
                found.append(Note(relative_path(design.loaded.path), None, f"{design.loaded.spec.name}: no tolerances",
                                  NO_TOLERANCES_NOTE, site.rule, LEVEL_OF_SEVERITY[severity], design.loaded.path))
                continue
            file, line = design.loaded.point_location(site.index)
            title, message = _note_text(site)
            name = design.loaded.spec.operating_points[site.index].name
            found.append(Note(relative_path(file), line, f"{design.loaded.spec.name} / {name}: {title}", message,
                              site.rule, LEVEL_OF_SEVERITY[severity], design.loaded.path, site.index))
    return found

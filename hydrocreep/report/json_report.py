"""``judge --format json``: one JSON document, SI units, for machines.

Non-finite numbers have no JSON form: an infinite margin (``zeta >= 1``) and quantities that a
verdict makes meaningless are written as ``null``; the verdict says which it is.
"""

from __future__ import annotations

from typing import Any

from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.gate.rules import failure_rule_id, failure_rule_ids
from hydrocreep.model.assessment import QUANTITY_UNITS
from hydrocreep.model.modes import Cavitation
from hydrocreep.report.display import json_number
from hydrocreep.report.envelope import envelope
from hydrocreep.report.findings import NO_TOLERANCES_NOTE, cavitation_note
from hydrocreep.report.json_text import json_text
from hydrocreep.report.load_changes import cavitation_of, ramp_down_entry
from hydrocreep.report.not_checked import not_checked

__all__ = ["POINT_QUANTITIES", "STEP_DOWN_QUANTITIES", "UNITS", "cavitation_warnings", "document_of", "judge_document",
           "point_entries", "render_json", "step_down_entry", "switch_on_entry", "tolerance_warnings"]

#: Per-point quantities of the assessment, in output order, with their SI units.
POINT_QUANTITIES: dict[str, str] = QUANTITY_UNITS

_INPUTS: dict[str, str] = {"swash_angle": "rad", "supply_pressure": "Pa", "load_flow": "m^3/s"}
#: The point's load pressures, which the engines give relative to the tank pressure
#: (:mod:`hydrocreep.model.back_pressure`) and the JSON on the spec's scale, as the supply's.
_LOAD_PRESSURES = ("steady_load_pressure", "breakaway_pressure_B", "startup_min_load_pressure")

#: The step-down floor of a point (:mod:`hydrocreep.engines.load_changes`) and the gate's step, with their SI units.
STEP_DOWN_QUANTITIES: dict[str, str] = {"step_down_floor": "m^3/s", "step_down_floor_speed": "rad/s",
                                        "step_down_undershoot": "1", "min_step_down": "1",
                                        "step_down_lowest_speed": "rad/s", "min_ramp_down_time": "s",
                                        "min_ramp_down_to_flow": "m^3/s"}

UNITS: dict[str, str] = {**_INPUTS, **POINT_QUANTITIES, "min_margin": "1", "margins": "1",
                         "lowest_stable_flows": "m^3/s", "lowest_stable_speeds": "rad/s", "min_breakaway_margin": "1",
                         "breakaway_margin": "1", "fraction_no_breakaway": "1", "angles": "rad", "worst_angle": "rad",
                         "worst_torque": "N*m", "mean_torque": "N*m", "load_pressure": "Pa",
                         "no_breakaway_angles": "rad", "worst_start_angle": "rad", "speed_ripple": "1", "creep_probability": "1",
                         "creep_probability_interval": "1", "failing_units_interval": "1",
                         "max_creep_probability": "1", "relative_change": "1", "best_margin": "1", "spec_min_margin": "1",
                         "margin_change": "1", **STEP_DOWN_QUANTITIES, "time_constant": "s", "window": "s",
                         "breakaway_time": "s", "first_peak_speed": "rad/s", "first_peak_time": "s", "overshoot": "1",
                         "first_stop_time": "s"}


def _speed_ripple_entry(ripple: Any) -> dict[str, Any]:
    """A point's running smoothness at piston fidelity: the speed ripple (max - min)/mean of the
    pistons' periodic steady state at its load flow, or why there is none."""
    if ripple is None:
        return {"speed_ripple": None, "speed_ripple_not_reported": "the ripple is computed for a constant load flow, "
                "and this load is a throttle"}
    return {"speed_ripple": json_number(ripple.speed_ripple), "speed_ripple_not_reported": ripple.reason or None}


#: Why a throttle point has no lowest stable flow (:data:`hydrocreep.model.throttle_boundary.BOUNDARY_REASONS`).
_NO_LOWEST_FLOW = {
    "no-opening-creeps": "no opening of the throttle creeps: the closed throttle and the openings up to this one keep "
                         "the rotor turning (the leakage alone holds it above the critical line), so no flow is the lowest",
    "not-judged": "the point has no creep margin (see its verdict)",
}


def _throttle_boundary_entry(boundary: Any, index: int) -> dict[str, Any]:
    """A throttle point's reason for a ``null`` lowest stable flow and speed (``null`` where they are reported)."""
    return {"lowest_stable_flow_not_reported": _NO_LOWEST_FLOW.get(str(boundary.reason[index]))}


def step_down_entry(floor: Any, index: int, cavitation: Cavitation) -> dict[str, Any]:
    """A point's step-down floor as JSON, with the conditions it holds for: the fidelity (the
    closed form of the linear model, or the exact engine), the load's cavitation model, and why
    it is ``null``.

    Parameters
    ----------
    floor
        StepDownFloor, every point's floor, [m^3/s]
    index
        the point's index
    cavitation
        the load's cavitation model (written null for a throttle, which needs none)

    Returns
    -------
    entry : dict[str, Any]
        dict, the floor [m^3/s] and its conditions
    """
    reason = str(floor.reason[index])
    return {"step_down_floor": json_number(floor.flow[index]), "step_down_floor_speed": json_number(floor.speed[index]),
            "step_down_undershoot": json_number(floor.undershoot[index]),
            "step_down_floor_conditions": {"fidelity": floor.fidelity,
                                           "cavitation": cavitation_of(floor, index, cavitation),
                                           "from": "the steady state at the point's load flow"},
            "step_down_floor_not_reported": reason or None}




def _startability_entry(found: Any, index: int, with_pressure: bool = False) -> dict[str, Any] | None:
    """A point's startability (:class:`hydrocreep.model.startability.Startability`) as JSON: the
    fraction of the rotor angles at which the rotor cannot break away, those angles over a
    revolution [rad], the least driving torque [N*m] and where [rad], the mean one; None where it
    is not judged (at the breakaway pressure: where the averaged model does not start the rotor)."""
    fraction = float(found.fraction[index])
    if fraction != fraction:   # NaN: not judged
        return None
    entry = {"fraction_no_breakaway": fraction, "angles": [list(interval) for interval in found.angles(index)],
             "worst_angle": json_number(found.worst_angle[index]), "worst_torque": json_number(found.worst_torque[index]),
             "mean_torque": json_number(found.mean_torque[index])}
    return {**entry, "load_pressure": json_number(found.load_pressure[index])} if with_pressure else entry


def switch_on_entry(found: Any, spec: Any) -> dict[str, Any]:
    """A point's first start-up under the spec's first-order supply
    (:class:`hydrocreep.engines.switch_on.SwitchOn`) as JSON, SI; ``not_given`` says why where
    there is none (``found`` a str).

    Parameters
    ----------
    found
        SwitchOn, or the reason it is not given (str)
    spec
        DesignSpec, the point's spec (its ``supply.time_constant``)

    Returns
    -------
    entry : dict[str, Any]
        dict, JSON-ready, SI
    """
    if isinstance(found, str):
        return {"time_constant": spec.supply.time_constant, "not_given": found}
    return {"time_constant": found.time_constant, "window": found.window,
            "breakaway_time": json_number(found.breakaway_time), "first_peak_speed": json_number(found.first_peak_speed),
            "first_peak_time": json_number(found.first_peak_time), "overshoot": json_number(found.overshoot),
            "stops": found.stops, "first_stop_time": json_number(found.first_stop_time), "not_given": None}


def judge_document(report: JudgeReport) -> dict[str, Any]:
    """The judge report as JSON-ready data, in the envelope of every command (SI units).

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    return document_of(report, point_entries(report), cavitation_warnings(report) + tolerance_warnings(report))


def point_entries(report: JudgeReport) -> list[dict[str, Any]]:
    """The entries of ``points``: each design's points, in file order.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    entries : list[dict[str, Any]]
        list of dicts, one a point, SI
    """
    return [_point_entry(report, design, index)
            for design in report.designs for index in range(len(design.loaded.spec.operating_points))]


def document_of(report: JudgeReport, points: Any, warnings: Any) -> dict[str, Any]:
    """The document of ``report`` with its ``points`` and ``warnings`` as given (the lists, or
    the places a streamed document writes them: :mod:`hydrocreep.report.streamed`).

    Parameters
    ----------
    report
        JudgeReport, the run
    points
        the ``points`` list, or its place in a streamed document
    warnings
        the ``warnings`` list, or its place

    Returns
    -------
    document : dict[str, Any]
        dict, JSON-ready, SI
    """
    return envelope("judge", UNITS, {
        "passed": report.passed,
        "exit_code": report.exit_code,
        "summary": {
            "files": report.design_count + len({p.file for p in report.problems}),
            "designs": report.design_count,
            "points": report.point_count,
            "failed_points": report.failed_count,
            "verdicts": {verdict.value: count for verdict, count in report.verdict_counts().items()},
            "invalid_files": len({p.file for p in report.problems}),
            **_accepted_summary(report),
        },
        "points": points,
        "warnings": warnings,
        "errors": [
            {"file": p.file, "line": p.line, **({"column": p.column} if p.column is not None else {}), "field": p.field,
             "message": p.message}
            for p in report.problems
        ],
        **_adoption_document(report),
        "not_checked": not_checked(report),
    })


def cavitation_warnings(report: JudgeReport) -> list[dict[str, Any]]:
    """The warnings of the cavitating points (the first of the report's warnings).

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    warnings : list[dict[str, Any]]
        list of dicts, one a cavitating point
    """
    return [
        {"file": design.loaded.point_location(index)[0], "line": design.loaded.point_line(index),
         "design": design.loaded.spec.name, "point": design.loaded.spec.operating_points[index].name,
         "message": cavitation_note(pressure, design.loaded.spec.load.cavitation_model)}
        for design, index, pressure in report.cavitating_points() if not _ignored(report, "cavitation")
    ]


def tolerance_warnings(report: JudgeReport) -> list[dict[str, Any]]:
    """The warnings of the designs a creep-probability gate does not apply to (no tolerances).

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    warnings : list[dict[str, Any]]
        list of dicts, one a design
    """
    return [
        {"file": design.loaded.path, "line": None, "design": design.loaded.spec.name, "point": None,
         "message": NO_TOLERANCES_NOTE}
        for design in report.designs if design.probability_not_applicable and not _ignored(report, "no-tolerances")
    ]


def _point_entry(report: JudgeReport, design: DesignJudgement, index: int) -> dict[str, Any]:
    """One point's entry of ``points`` (SI), its keys always in the same order."""
    loaded, assessment = design.loaded, design.assessment
    point = loaded.spec.operating_points[index]
    entry: dict[str, Any] = {
        "file": loaded.path,
        "line": loaded.point_line(index),
        "design": loaded.spec.name,
        "point": point.name,
        "verdict": design.verdict_of(index),
        "fidelity": design.fidelity,
        "verdicts": {name.value: values[index] for name, values in design.verdicts.items()},
        **({"worst_start_angle": json_number(design.worst_angles[index])} if design.fidelity == "piston" else {}),
        "passed": bool(design.passed[index]),
        "rules": list(failure_rule_ids(design, index)),
        "min_margin": design.min_margin,
        "swash_angle": point.swash_angle,
        "supply_pressure": point.supply_pressure,
        **({"tank_pressure": point.tank_pressure} if point.tank_pressure is not None else {}),
        "load_flow": float(design.load_flows[index]),
        "load": loaded.spec.load.type,
    }
    for name in POINT_QUANTITIES:
        entry[name] = json_number(getattr(assessment, name)[index])
    if point.tank_pressure:   # the engines' load pressures are relative to the tank: on the spec's scale
        for name in _LOAD_PRESSURES:
            entry[name] = json_number(getattr(assessment, name)[index] + point.tank_pressure)
    # the gating fidelity's margin k* (Z/Z0 at linear fidelity), and each computed one's
    entry["margin"] = json_number(design.margin_of(index))
    entry["margins"] = {name.value: json_number(values[index]) for name, values in design.margins.items()}
    entry["margin_limited_by"] = design.limited_by(index) or None
    # the lowest stable flow and speed above are the best model's; each computed one's
    for key, found in (("lowest_stable_flows", design.lowest_stable_flows),
                       ("lowest_stable_speeds", design.lowest_stable_speeds)):
        entry[key] = {name.value: json_number(values[index]) for name, values in found.items()}
    if design.throttle_boundary is not None:
        entry.update(_throttle_boundary_entry(design.throttle_boundary, index))
    entry["min_breakaway_margin"] = design.min_breakaway_margin
    entry["breakaway_margin"] = json_number(design.breakaway_margin_of(index))
    entry.update(_start_and_load_change_entries(design, index))
    entry.update(_piston_entries(design, index))
    if design.creep_probability is not None:
        entry.update(_creep_probability_entry(design, index, design.creep_probability[index]))
    if design.point_name(index) in design.advice:
        entry["advice"] = [
            {"parameter": s.parameter, "kind": s.kind, "value": s.value, "unit": s.unit,
             "relative_change": json_number(s.relative_change), "reaches_gate": s.reaches_gate,
             "best_margin": json_number(s.best_margin),
             **({"confirmed": s.confirmed} if s.confirmed is not None else {})}
            for s in design.advice_of(index)]
    entry.update(_adoption_entry(report, design, index))
    return entry


def _start_and_load_change_entries(design: DesignJudgement, index: int) -> dict[str, Any]:
    """A point's startability (at rest and at the breakaway pressure), step-down floor, ramp-down
    time and step-down gate, those the design computed."""
    entry: dict[str, Any] = {}
    cavitation = design.loaded.spec.load.cavitation_model
    if design.startability is not None and design.startability_at_breakaway is not None:
        at_rest = _startability_entry(design.startability, index)
        entry["startability"] = None if at_rest is None else {
            **at_rest, "at_breakaway_pressure": _startability_entry(design.startability_at_breakaway, index,
                                                                    with_pressure=True)}
    if design.switch_on:
        entry["switch_on"] = switch_on_entry(design.switch_on[index], design.loaded.spec)
    if design.step_down is not None:
        entry.update(step_down_entry(design.step_down, index, cavitation))
    if design.ramp_down is not None:
        entry.update(ramp_down_entry(design.ramp_down, index, cavitation))
    if design.step_down_gate is not None:
        gate = design.step_down_gate
        entry.update(min_step_down=gate.fraction, step_down_lowest_speed=json_number(gate.lowest_speed[index]),
                     step_down_passed=design.step_down_passed(index), step_down_fidelity=gate.fidelity,
                     step_down_not_judged=str(gate.reason[index]) or None)
    return entry


def _piston_entries(design: DesignJudgement, index: int) -> dict[str, Any]:
    """At piston fidelity, a point's swash angles [rad] with no breakaway and its speed ripple."""
    entry: dict[str, Any] = {}
    if design.fidelity == "piston" and design.no_breakaway_angles:
        ranges, fraction = design.no_breakaway_angles[index]
        entry["no_breakaway_angles"] = {"fraction": fraction, "ranges": [list(r) for r in ranges]}
    if design.fidelity == "piston" and design.speed_ripples:
        entry.update(_speed_ripple_entry(design.speed_ripples[index]))
    return entry


def _creep_probability_entry(design: DesignJudgement, index: int, study: Any) -> dict[str, Any]:
    """A point's creep probability over the units built (``study``, the point's), its 95 %
    interval and how it was drawn."""
    _creeping, unstarted = design.failing_units(index)
    return {"creep_probability": study.creep_probability,
            "creep_probability_interval": list(study.creep_probability_interval),
            "creep_probability_fidelity": design.fidelity,
            "units_that_cannot_start": unstarted,
            "failing_units_interval": list(design.failing_units_interval(index)),
            "max_creep_probability": design.max_creep_probability,
            "creep_probability_samples": study.samples, "creep_probability_seed": design.loaded.spec.gate.seed}


def _waiver(waiver: Any) -> dict[str, Any]:
    return {"rule": waiver.rule, "reason": waiver.reason, "owner": waiver.owner, "expires": waiver.expires.isoformat()}


def _waiver_entries(adoption: Any, design: Any, index: int) -> dict[str, Any]:
    """A point's waivers: ``waivers`` (each applied, a rule each), ``waived`` (the primary
    rule's, when every rule the point breaks is waived), ``waivers_expired`` and the first of
    them, ``waiver_expired``."""
    entry: dict[str, Any] = {}
    applied, expired = adoption.waivers_at(design, index), adoption.expired_at(design, index)
    if applied:
        entry["waivers"] = [_waiver(w) for w in applied]
    if adoption.waived_point(design, index):
        entry["waived"] = _waiver(adoption.waiver_of(design, index, failure_rule_id(design, index)))
    if expired:
        entry.update(waiver_expired=_waiver(expired[0]), waivers_expired=[_waiver(w) for w in expired])
    return entry


def _adoption_entry(report: JudgeReport, design: Any, index: int) -> dict[str, Any]:
    """A point's waivers (:func:`_waiver_entries`) and its change against the baseline."""
    adoption = report.adoption
    if adoption is None:
        return {}
    entry = _waiver_entries(adoption, design, index)
    severities = _rule_severities(adoption, design, index)
    if severities:
        entry["rule_severities"] = severities
    where = adoption.project_file(design)
    if where is not None:
        entry["project_file"] = where
    lowered = adoption.lowered_gate(design)
    if lowered is not None:  # min_margin is the config's, below the spec's own
        entry["spec_min_margin"] = lowered[0]
    change = adoption.change_at(design, index)
    if change is not None:
        entry.update(baseline_state=change.state, margin_change=json_number(change.margin_change)
                     if change.margin_change is not None else None)
    return entry


def _adoption_document(report: JudgeReport) -> dict[str, Any]:
    """The run's unused waivers, its baseline (fixed and absent points) and its config."""
    from hydrocreep.report.adoption_text import unused_waiver_text

    adoption = report.adoption
    if adoption is None:
        return {}
    severities = adoption.severities
    document: dict[str, Any] = {
        "unused_waivers": [
            {"file": u.file, "line": u.line, "design": u.design, "point": u.point, "rule": u.rule,
             "level": severities.of("unused-waiver"), "message": unused_waiver_text(u)}
            for u in (adoption.unused if not severities.ignored("unused-waiver") else [])],
        "config": adoption.config.path if adoption.config is not None else None,
        "severities": dict(severities.levels),
        "severity_overrides": [{"rule": rule, "severity": level, "set_by": origin}
                               for rule, level, origin in severities.changed],
        "ignored_rules": list(severities.ignored_rules),
    }
    if adoption.baseline is not None:
        def listed(points: list[Any]) -> list[dict[str, Any]]:
            return [{"file": p.file, "project_file": p.project_file, "design": p.design, "point": p.point,
                     "verdict": p.verdict} for p in points]

        comparison = adoption.baseline
        document["baseline"] = {"file": comparison.path, "ratchet": comparison.ratchet, "fidelity": comparison.fidelity,
                                "fixed": listed(comparison.fixed), "absent": listed(comparison.absent),
                                "not_judged": listed(comparison.not_judged)}
    return document


def _ignored(report: JudgeReport, rule: str) -> bool:
    return report.adoption is not None and report.adoption.severities.ignored(rule)


def _rule_severities(adoption: Any, design: Any, index: int) -> dict[str, str]:
    """The severity in the run of each rule the point breaks and each note it has (``ignore``
    for a rule the run does not report), in rule order."""
    from hydrocreep.gate.notes import point_note_sites

    rules = [*failure_rule_ids(design, index), *(site.rule for site in point_note_sites(design, index))]
    return {rule: adoption.severities.of(rule) for rule in rules}


def render_json(report: JudgeReport) -> str:
    """The judge report as hydrocreep's JSON document (:func:`judge_document`, SI).

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    text : str
        the JSON document, with a final newline
    """
    return json_text(judge_document(report))


def _accepted_summary(report: JudgeReport) -> dict[str, int]:
    if report.adoption is None:
        return {}
    waived, known = report.adoption.accepted_counts(report)
    return {"waived_points": waived, "known_failures": known, "blocking_failures": report.blocking_count}

"""A baseline knows a failing point by the rules it broke, and by which of them a waiver held.

A known failure is accepted against its baseline only for the rules the baseline knew it to
break without a waiver: a point that breaks a rule since (a gate added, a spec changed) fails
the run even though its margin did not move, and a rule that only a waiver held in the
baseline fails the run once the waiver is gone, whatever other rule the point broke beside it.

The spec is the prototype at 45 deg with its low-flow point alone (its closed-form margin 0.871:
it creeps, tests/test_gate_inputs.py); ``gate.min_step_down: 0.45`` makes it break step-down as
well: tests/test_waiver_rules.py checks by an independent integration of Eq. 10 and 12 that the
step to 45 % of its flow stops the rotor. Every run passes ``--fidelity linear``: that
integration is of the linear model, and the verdicts are the closed form's."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from test_waiver_rules import PROTOTYPE
from typer.testing import CliRunner

from hydrocreep.cli.app import app

runner = CliRunner()

LOW_FLOW_ONLY = PROTOTYPE.replace(
    "  - {name: rated,    swash_angle: 45 deg, supply_pressure: 100 bar, load_flow: 40 L/min}\n", "")
#: low-flow breaks creep and step-down (a step to 45 % of its flow stops the rotor)
WITH_STEP_DOWN = LOW_FLOW_ONLY.replace("  min_margin: 1.1 ", "  min_step_down: 0.45\n  min_margin: 1.1 ")
CREEP_WAIVED = """waivers:
  - {point: low-flow, rule: creep, reason: "until the new rotor", owner: A. Chen, expires: 2099-06-30}
"""


def judge(*arguments: str):
    return runner.invoke(app, ["judge", "d", "--fidelity", "linear", *arguments], env={"COLUMNS": "200"})


def low_flow(result) -> dict:
    return json.loads(result.stdout)["points"][0]


@pytest.fixture
def spec(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    return Path("d/proto.yaml")


def write_baseline(spec: Path, text: str) -> None:
    spec.write_text(text)
    assert judge("-f", "json", "-o", "old.json").exit_code in (0, 1)


def test_the_specs_rules_are_those_the_tests_assume(spec: Path) -> None:
    spec.write_text(WITH_STEP_DOWN)
    assert low_flow(judge("-f", "json"))["rules"] == ["creep", "step-down"]
    spec.write_text(LOW_FLOW_ONLY)
    assert low_flow(judge("-f", "json"))["rules"] == ["creep"]


def test_a_known_failure_that_breaks_a_new_rule_fails_the_run(spec: Path) -> None:
    write_baseline(spec, LOW_FLOW_ONLY)                   # known: low-flow creeps
    spec.write_text(WITH_STEP_DOWN)                       # and now stops after a step down too
    result = judge("--baseline", "old.json", "-f", "json")
    assert result.exit_code == 1, result.output
    point = low_flow(result)
    # the margin did not move (the gate added is not the margin's), the result did
    assert point["margin_change"] == 0.0 and point["baseline_state"] == "updated"
    text = judge("--baseline", "old.json").stdout
    assert "step-down not known from the baseline" in text
    assert "1 new failure(s), 0 worse" in text
    # the same point against a baseline that knew both rules is a known failure, no worse
    write_baseline(spec, WITH_STEP_DOWN)
    again = judge("--baseline", "old.json", "-f", "json")
    assert again.exit_code == 0 and low_flow(again)["baseline_state"] == "unchanged", again.output


def test_a_new_rule_below_error_does_not_fail_the_known_failure(spec: Path) -> None:
    write_baseline(spec, LOW_FLOW_ONLY)
    spec.write_text(WITH_STEP_DOWN)
    # step-down is a warning in this run; creep is known: nothing fails the run
    result = judge("--baseline", "old.json", "--warn", "step-down")
    assert result.exit_code == 0, result.output


def test_a_rule_held_only_by_a_waiver_fails_once_the_waiver_is_gone(spec: Path) -> None:
    # the baseline: creep waived, step-down a failure no waiver accepts (the run failed)
    write_baseline(spec, WITH_STEP_DOWN + CREEP_WAIVED)
    assert [w["rule"] for w in low_flow(judge("-f", "json"))["waivers"]] == ["creep"]
    assert judge("--baseline", "old.json").exit_code == 0       # the waiver still applies
    spec.write_text(WITH_STEP_DOWN)                             # the waiver deleted
    result = judge("--baseline", "old.json")
    assert result.exit_code == 1, result.output
    assert "creep not known from the baseline" in result.stdout
    expired = WITH_STEP_DOWN + CREEP_WAIVED.replace("2099", "2020")
    spec.write_text(expired)
    assert judge("--baseline", "old.json").exit_code == 1


@pytest.mark.parametrize("edit, message", [
    (lambda p: p.pop("rules"), "points[0] lacks a valid 'rules'"),
    (lambda p: p.update(rules=["creeps"]), "points[0] lacks a valid 'rules'"),
    (lambda p: p.update(rules="creep"), "points[0] lacks a valid 'rules'"),
    (lambda p: p.update(waivers=[{"rule": 5}]), "points[0] lacks a valid 'waivers'"),
    (lambda p: p.update(waivers={"rule": "creep"}), "points[0] lacks a valid 'waivers'"),
])
def test_a_baseline_point_without_its_rules_is_refused(spec: Path, edit, message: str) -> None:
    write_baseline(spec, LOW_FLOW_ONLY)
    document = json.loads(Path("old.json").read_text())
    edit(document["points"][0])
    Path("old.json").write_text(json.dumps(document))
    result = judge("--baseline", "old.json")
    assert result.exit_code == 2 and message in result.stderr, result.output
    assert "Traceback" not in result.output


# -- a known failure is ratcheted on the number its rule gates -----------------------------------

#: The prototype's rated point alone, gated by a breakaway margin of 2: at nonlinear fidelity
#: its creep margin k* (1.29) passes min_margin 1.1, its breakaway margin (1.74) fails.
RATED_ONLY = PROTOTYPE.replace(
    "  - {name: low-flow, swash_angle: 45 deg, supply_pressure: 10 MPa, load_flow: 26 L/min}\n", "")
BREAKAWAY_GATED = RATED_ONLY.replace("  min_margin: 1.1 ", "  min_breakaway_margin: 2\n  min_margin: 1.1 ")


@pytest.mark.slow
def test_a_known_low_breakaway_margin_failure_is_ratcheted_on_its_breakaway_margin(spec: Path) -> None:
    spec.write_text(BREAKAWAY_GATED)
    assert runner.invoke(app, ["judge", "d", "--fidelity", "nonlinear", "-f", "json", "-o", "old.json"]).exit_code == 1
    before = json.loads(Path("old.json").read_text())["points"][0]
    assert before["rules"] == ["low-breakaway-margin"] and before["margin_limited_by"] == "creep"
    # a higher mechanical loss C_f: the breakaway margin a_A P_A (1 - C_f) / 2pi / (T_s - T_c) falls
    # by (1 - 0.07) / (1 - 0.0537) - 1 = -1.72 %, 17 times the ratchet, while k* rises
    spec.write_text(BREAKAWAY_GATED.replace("mechanical: 0.0537", "mechanical: 0.07"))
    result = runner.invoke(app, ["judge", "d", "--fidelity", "nonlinear", "--baseline", "old.json", "-f", "json"])
    assert result.exit_code == 1, result.output
    now = json.loads(result.stdout)["points"][0]
    expected = (1 - 0.07) / (1 - 0.0537) - 1
    # the engine's breakaway margin is Eq. 12's limit at rest (to the bisection's 1e-12): 1e-9 relative
    assert now["breakaway_margin"] / before["breakaway_margin"] - 1 == pytest.approx(expected, rel=1e-9)
    # the creep margin alone did not fall by the ratchet (k* rose 0.3 %): it would have passed
    assert now["margin_change"] > -1e-3 and now["rules"] == ["low-breakaway-margin"]
    assert now["baseline_state"] == "updated"
    text = runner.invoke(app, ["judge", "d", "--fidelity", "nonlinear", "--baseline", "old.json"],
                         env={"COLUMNS": "200"}).stdout
    assert f"breakaway margin {100 * expected:+.3g} % since the baseline" in text
    # the same fall within a ratchet wider than it is accepted
    wide = runner.invoke(app, ["judge", "d", "--fidelity", "nonlinear", "--baseline", "old.json", "--ratchet", "0.05"])
    assert wide.exit_code == 0, wide.output


#: The rated point with tolerances wide enough that about 10 % of 400 units creep: the
#: creep-probability gate 0.05 fails it on the upper end of the 95 % interval. T_s stays below the
#: pistons' least torque at rest at 45 deg and 10 MPa (31.53 N*m), so every unit starts at every
#: rotor angle and the failing units are the creeping ones.
TOLERANT = RATED_ONLY.replace("  min_margin: 1.1 ", "  max_creep_probability: 0.05\n  samples: 400\n  min_margin: 1.1 ") + """tolerances:
  transformer.static_friction_torque: {distribution: uniform, half_width: 1 N*m}
  transformer.rotor_inertia: {distribution: normal, sigma: 30 %}
"""


def test_a_known_creep_probability_failure_is_ratcheted_on_its_failing_units(spec: Path) -> None:
    write_baseline(spec, TOLERANT)
    before = json.loads(Path("old.json").read_text())["points"][0]
    assert before["rules"] == ["creep-probability"]
    # a wider spread of J: more of the units built creep, the nominal design (its margin) is the same
    spec.write_text(TOLERANT.replace("sigma: 30 %", "sigma: 40 %"))
    result = judge("--baseline", "old.json", "-f", "json")
    assert result.exit_code == 1, result.output
    now = json.loads(result.stdout)["points"][0]
    assert now["margin_change"] == 0.0 and now["baseline_state"] == "updated"
    rise = now["failing_units_interval"][1] / before["failing_units_interval"][1] - 1
    assert rise > 0.5   # the upper end of the interval: 13.1 % then, 21.0 % now
    assert now["startability"]["worst_torque"] > 30.1 + 1.0   # every unit starts: the failing units creep
    assert f"failing units (95 % upper end) {100 * rise:+.3g} % since the baseline" in judge("--baseline", "old.json").stdout
    # the baseline's own spec against it: unchanged
    write_baseline(spec, TOLERANT)
    assert judge("--baseline", "old.json").exit_code == 0


def test_the_reports_of_a_new_rule_of_a_known_failure_are_valid(spec: Path, junit_xsd: Path) -> None:
    from lxml import etree

    from conftest import validate_sarif

    write_baseline(spec, LOW_FLOW_ONLY)
    spec.write_text(WITH_STEP_DOWN)
    sarif = validate_sarif(judge("--baseline", "old.json", "-f", "sarif").stdout)
    results = {r["ruleId"]: r for r in sarif["runs"][0]["results"]}
    assert {rule: r["baselineState"] for rule, r in results.items()} == {"creep": "updated", "step-down": "updated"}
    assert "step-down not known from the baseline" in results["step-down"]["message"]["text"]
    assert sarif["runs"][0]["invocations"][0]["exitCode"] == 1
    junit = etree.fromstring(judge("--baseline", "old.json", "-f", "junit").stdout.encode())
    schema = etree.XMLSchema(etree.parse(str(junit_xsd)))
    assert schema.validate(junit), schema.error_log
    # typed by the verdict for a verdict's rule (creeps), by the rule otherwise (report/junit.py)
    assert [f.get("type") for f in junit.iter("failure")] == ["creeps", "step-down"]


def test_the_markdown_counts_a_note_made_an_error_apart_from_the_failures_new_or_worse(spec: Path) -> None:
    write_baseline(spec, LOW_FLOW_ONLY)
    # nothing changed; a note (the fidelities not run) made an error fails the run
    result = judge("--baseline", "old.json", "-f", "markdown", "--select", "fidelities-not-run")
    assert result.exit_code == 1, result.output
    assert ("1 point(s): 0 failure(s) new or worse, 0 fixed, 1 known and no worse, 0 waived (baseline `old.json`, "
            "ratchet 0.001); 1 other finding(s) that fail the run (notes made errors, unused waivers with "
            "--strict-waivers)") in result.stdout
    plain = judge("--baseline", "old.json", "-f", "markdown")
    assert plain.exit_code == 0 and "other finding" not in plain.stdout

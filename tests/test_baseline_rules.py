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

"""A point breaks every rule it fails, and a waiver accepts one of them: the rules as a list in
every report, a waiver of one rule of one point of the spec that writes it, a base's waivers
that do not reach its variants, a duplicate waiver refused (issue 29, items 2, 4 and 12).

Checked through the command line, against the reports' real consumers: the shipped output
schema, the official SARIF 2.1.0 schema, junit-10.xsd, GitLab's code-quality fields."""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsonschema
import pytest
from lxml import etree
from test_ci_adoption import PROTOTYPE, validate_gitlab
from test_load_changes import reference_step
from typer.testing import CliRunner

from conftest import CONFIGS, validate_sarif
from hydrocreep.cli.app import app
from reference_machine import Machine

runner = CliRunner()

#: The step-down gate that stops both points of the prototype at 45 deg: a step to 45 % of the
#: flow (the floors are 48.6 % of it, tests/test_load_changes.py integrates them), and a creep
#: margin gate of 1.5 above the rated point's 1.33 (low-flow creeps: margin 0.87).
TWO_RULES = PROTOTYPE.replace("  min_margin: 1.1 ", "  min_step_down: 0.45\n  min_margin: 1.5 ")


def invoke(*arguments: str):
    return runner.invoke(app, ["judge", *arguments])


def document_of(*arguments: str) -> dict:
    from hydrocreep.report.envelope import output_schema

    document = json.loads(invoke(*arguments, "-f", "json").stdout)
    jsonschema.Draft202012Validator(output_schema()).validate(document)
    return document


def points_of(*arguments: str) -> dict[str, dict]:
    return {p["point"]: p for p in document_of(*arguments)["points"]}


@pytest.fixture
def two_rules(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The prototype at 45 deg with gate.min_step_down 0.45 and min_margin 1.5: low-flow breaks
    creep and step-down, rated low-margin and step-down."""
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    Path("d/proto.yaml").write_text(TWO_RULES)
    return Path("d/proto.yaml")


def test_the_steps_of_the_two_rules_spec_stop_the_rotor_by_an_independent_integration() -> None:
    # the reference integration of Eq. 10 and 12 (not the code under test): the step to 45 % of
    # each point's flow at 45 deg stops the rotor (a negative trough), with the load pressure
    # above 0 (inside the closed form's range for a cavity load)
    for flow in (26 / 60000, 40 / 60000):
        trough, lowest_pressure = reference_step(Machine(Q_B=flow, delta=math.radians(45)), 0.45 * flow)
        assert trough < 0.0 and lowest_pressure > 0.0, (flow, trough, lowest_pressure)


# -- every rule a point breaks is reported --------------------------------------------------------

def test_every_rule_a_point_breaks_is_in_the_json_in_rule_order(two_rules: Path) -> None:
    points = points_of(str(two_rules))
    assert points["rated"]["rules"] == ["low-margin", "step-down"]
    assert points["low-flow"]["rules"] == ["creep", "step-down"]
    assert 1.0 < points["rated"]["margin"] < 1.5 and points["rated"]["step_down_passed"] is False
    # a passing point breaks none
    passing = points_of(str(CONFIGS / "flywheel-overdamped.yaml"))
    assert passing["high-pressure"]["passed"] is True and passing["high-pressure"]["rules"] == []


def test_the_schema_declares_the_rules_list(two_rules: Path) -> None:
    from hydrocreep.report.envelope import output_schema

    document = json.loads(invoke(str(two_rules), "-f", "json").stdout)
    document["points"][0]["rules"] = ["creeps"]   # a verdict, not a rule id
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(output_schema()).validate(document)
    del document["points"][0]["rules"]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(output_schema()).validate(document)


def test_sarif_and_gitlab_give_one_result_per_broken_rule(two_rules: Path) -> None:
    sarif = validate_sarif(invoke(str(two_rules), "-f", "sarif", "--fidelity", "linear").stdout)
    results = [(r["ruleId"], r["message"]["text"].split(":")[0]) for r in sarif["runs"][0]["results"]]
    name = "BIT swash-plate-rotating prototype"
    assert results == [("creep", f"{name} / low-flow"), ("step-down", f"{name} / low-flow"),
                       ("low-margin", f"{name} / rated"), ("step-down", f"{name} / rated")]
    texts = {r["ruleId"]: r["message"]["text"] for r in sarif["runs"][0]["results"] if "/ rated" in r["message"]["text"]}
    assert "margin Z/Z0 = 1.33 is below the gate's 1.5" in texts["low-margin"]
    assert "to 18 L/min (min_step_down 0.45) stops the running rotor" in texts["step-down"]
    issues = validate_gitlab(invoke(str(two_rules), "-f", "gitlab").stdout)   # fingerprints unique
    assert [issue["check_name"] for issue in issues] == ["creep", "step-down", "low-margin", "step-down"]


def test_junit_gives_a_failure_per_broken_rule_in_the_points_case(two_rules: Path, junit_xsd: Path) -> None:
    root = etree.fromstring(invoke(str(two_rules), "-f", "junit").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    cases = {case.get("name"): case for case in root.iter("testcase")}
    assert [f.get("type") for f in cases["rated"].iter("failure")] == ["low-margin", "step-down"]
    assert [f.get("type") for f in cases["low-flow"].iter("failure")] == ["creeps", "step-down"]
    assert root.get("tests") == "2" and root.get("failures") == "2"   # two cases, each failed


# -- a waiver accepts one rule of one point -------------------------------------------------------

LOW_FLOW_WAIVED = """waivers:
  - {point: low-flow, rule: creep, reason: creeps at 26 L/min until the new rotor, expires: 2099-06-30}
  - {point: low-flow, rule: step-down, reason: no step below 50 % on the rig, expires: 2099-06-30}
  - {point: rated, rule: low-margin, reason: margin 1.33 accepted, owner: A. Chen, expires: 2099-06-30}
"""


@pytest.mark.parametrize("gate", ["1.0", "1.5"])
def test_a_low_margin_waiver_does_not_hide_a_step_down_failure(two_rules: Path, gate: str) -> None:
    # issue 29 item 2: raising the gate from 1.0 to 1.5 made the low-margin waiver accept the
    # rated point, whose step-down failure it then hid (exit 1 turned into 0)
    two_rules.write_text(TWO_RULES.replace("min_margin: 1.5 ", f"min_margin: {gate} ") + LOW_FLOW_WAIVED)
    result = invoke(str(two_rules))
    assert result.exit_code == 1, result.output
    points = points_of(str(two_rules))
    rated, low = points["rated"], points["low-flow"]
    assert rated["rules"] == (["low-margin", "step-down"] if gate == "1.5" else ["step-down"])
    assert "waived" not in rated and rated["passed"] is False
    # low-flow breaks two rules and both are waived: its failure is accepted
    assert [w["rule"] for w in low["waivers"]] == ["creep", "step-down"] and low["waived"]["rule"] == "creep"
    if gate == "1.0":   # the rated point does not break low-margin: the waiver is unused
        assert "waivers" not in rated
        assert "unused waiver of low-margin at point 'rated': the point fails by step-down, not low-margin" in result.stdout
        return
    assert [w["rule"] for w in rated["waivers"]] == ["low-margin"]
    waived = "rated: waived (low-margin): margin 1.33 accepted (owner A. Chen, until 2099-06-30); the point still fails by"
    assert f"{waived} step-down" in " ".join(result.stdout.split())
    assert "1 failed, 1 waived" in result.stdout


def test_each_report_waives_only_the_waived_rule(two_rules: Path, junit_xsd: Path) -> None:
    from hydrocreep.report.envelope import output_schema

    two_rules.write_text(TWO_RULES + LOW_FLOW_WAIVED)
    document = document_of(str(two_rules))   # valid against the shipped schema
    document["points"][1]["waivers"][0]["expires"] = 20990630   # the schema checks the waivers' entries
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(output_schema()).validate(document)
    sarif = validate_sarif(invoke(str(two_rules), "-f", "sarif").stdout)
    suppressed = [(r["ruleId"], r["message"]["text"].split(":")[0].split(" / ")[1], "suppressions" in r)
                  for r in sarif["runs"][0]["results"]]
    assert suppressed == [("creep", "low-flow", True), ("step-down", "low-flow", True),
                          ("low-margin", "rated", True), ("step-down", "rated", False)]
    rated = [r for r in sarif["runs"][0]["results"] if "/ rated" in r["message"]["text"]]
    assert rated[0]["suppressions"][0]["justification"].startswith("waived (low-margin): margin 1.33 accepted")
    issues = validate_gitlab(invoke(str(two_rules), "-f", "gitlab").stdout)
    assert [(i["check_name"], i["severity"]) for i in issues] == [
        ("creep", "info"), ("step-down", "info"), ("low-margin", "info"), ("step-down", "major")]
    root = etree.fromstring(invoke(str(two_rules), "-f", "junit").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    cases = {case.get("name"): case for case in root.iter("testcase")}
    assert [f.get("type") for f in cases["rated"].iter("failure")] == ["step-down"]
    assert cases["rated"].find("skipped") is None
    assert "waived (low-margin): margin 1.33 accepted" in cases["rated"].find("system-out").text
    assert cases["low-flow"].find("failure") is None and cases["low-flow"].find("skipped") is not None
    assert root.get("failures") == "1"
    github = [line for line in runner.invoke(app, ["judge", str(two_rules)], env={"GITHUB_ACTIONS": "true"}).stdout
              .splitlines() if line.startswith(("::error ", "::notice "))]
    assert [line.split(" ", 1)[0] for line in github] == ["::notice", "::notice", "::notice", "::error"]
    assert "rated%3A stops after a step down" in github[3]


@pytest.mark.parametrize("waived_rules, exit_code", [(["creep"], 1), (["creep", "cannot-start"], 0)])
def test_a_creep_waiver_does_not_hide_a_point_that_cannot_start(tmp_path: Path, waived_rules: list[str],
                                                                 exit_code: int) -> None:
    # at 30 deg the prototype's low-flow point creeps and its pistons cannot break the rotor away
    # at a third of the angles (tests/test_startability.py); rated only cannot start
    spec = tmp_path / "proto.yaml"
    spec.write_text((CONFIGS / "prototype.yaml").read_text() + "waivers:\n" + "".join(
        f"  - {{point: low-flow, rule: {rule}, reason: known, expires: 2099-06-30}}\n" for rule in waived_rules)
        + "  - {point: rated, rule: cannot-start, reason: turned by hand, expires: 2099-06-30}\n")
    result = invoke(str(spec))
    assert result.exit_code == exit_code, result.output
    low = points_of(str(spec))["low-flow"]
    assert low["rules"] == ["creep", "cannot-start"] and [w["rule"] for w in low["waivers"]] == waived_rules
    assert ("waived" in low) == (exit_code == 0)


# -- a base's waivers do not reach the specs that extend it -------------------------------------

BASE_WAIVER = "waivers:\n  - {point: low-flow, rule: creep, reason: margin 0.87 at 26 L/min, expires: 2099-06-30}\n"


@pytest.fixture
def family(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """designs/machine.yaml: the prototype at 45 deg (low-flow creeps, margin 0.87; rated passes)
    with a waiver of low-flow's creep; designs/worse.yaml extends it with a rotor a hundredth
    as heavy and a viscous loss coefficient a 235th of it, judged at low-flow alone (its margin
    there is 0.023)."""
    monkeypatch.chdir(tmp_path)
    Path("designs").mkdir()
    Path("designs/machine.yaml").write_text(PROTOTYPE + BASE_WAIVER)
    Path("designs/worse.yaml").write_text(
        "extends: machine.yaml\nname: worse\ntransformer:\n  rotor_inertia: 0.0001 kg*m^2\n"
        "  loss_coefficients: {viscous: 1.0e2}\noperating_points:\n"
        "  - {name: low-flow, swash_angle: 45 deg, supply_pressure: 10 MPa, load_flow: 26 L/min}\n")
    return Path("designs")


def test_a_base_waiver_does_not_cover_a_variant_that_extends_it(family: Path) -> None:
    line = (PROTOTYPE + BASE_WAIVER).splitlines().index(BASE_WAIVER.splitlines()[1]) + 1
    base, worse = str(family / "machine.yaml"), str(family / "worse.yaml")
    assert invoke(base).exit_code == 0            # the base's own failure: its waiver applies
    result = invoke(worse)
    assert result.exit_code == 1, result.output  # the variant's far worse creep is not waived by it
    text = " ".join(result.stdout.split())
    assert (f"warning: designs/machine.yaml:{line}: unused waiver of creep at point 'low-flow': it is written in "
            f"designs/machine.yaml:{line}, a base that designs/worse.yaml extends, and a base's waivers do not apply "
            "to the specs that extend it") in text
    document = document_of(worse)
    low = next(p for p in document["points"] if p["point"] == "low-flow")
    assert low["margin"] < 0.1 * 0.87 and "waived" not in low and "waivers" not in low
    assert [(u["file"], u["line"], u["point"], u["rule"]) for u in document["unused_waivers"]] == [
        ("designs/machine.yaml", line, "low-flow", "creep")]
    sarif = validate_sarif(invoke(worse, "-f", "sarif").stdout)
    results = sarif["runs"][0]["results"]
    assert [r["ruleId"] for r in results] == ["creep", "unused-waiver"] and "suppressions" not in results[0]
    location = results[1]["locations"][0]["physicalLocation"]
    assert location["artifactLocation"]["uri"] == "designs/machine.yaml" and location["region"]["startLine"] == line
    assert invoke(worse, "--strict-waivers").exit_code == 1
    # judged together: the base passes by its waiver, the variant fails
    assert invoke(str(family)).exit_code == 1


def test_a_variant_accepts_its_failure_by_writing_the_waiver_itself(family: Path) -> None:
    worse = family / "worse.yaml"
    worse.write_text(worse.read_text() + "waivers:\n  - {point: low-flow, rule: creep, reason: bench unit only, "
                     "expires: 2099-06-30}\n")
    result = invoke(str(worse), "--strict-waivers")   # its own list replaces the base's: nothing unused
    assert result.exit_code == 0, result.output
    low = next(p for p in document_of(str(worse))["points"] if p["point"] == "low-flow")
    assert low["waived"]["reason"] == "bench unit only"


# -- a duplicate waiver is a located spec problem ------------------------------------------------

def test_a_duplicate_waiver_is_a_located_problem_not_a_point_that_fails_and_is_waived(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # the same rule of the same point twice, one expired: the report said the point both failed
    # (its waiver expired) and was waived
    monkeypatch.chdir(tmp_path)
    text = PROTOTYPE + ("waivers:\n"
                        "  - {point: low-flow, rule: creep, reason: old, expires: 2020-01-31}\n"
                        "  - {point: rated, rule: creep, reason: other point, expires: 2099-06-30}\n"
                        "  - {point: low-flow, rule: creep, reason: renewed, expires: 2099-06-30}\n")
    Path("proto.yaml").write_text(text)
    line = text.splitlines().index("  - {point: low-flow, rule: creep, reason: renewed, expires: 2099-06-30}") + 1
    result = invoke("proto.yaml")
    assert result.exit_code == 2, result.output
    assert (f"proto.yaml:{line}: waivers[2]: duplicate waiver of rule 'creep' at point 'low-flow' (also waiver 1)"
            in " ".join(result.stderr.split()))
    assert "waived" not in result.stdout and "fails:" not in result.stdout
    document = json.loads(invoke("proto.yaml", "-f", "json").stdout)
    assert document["exit_code"] == 2 and document["points"] == []
    assert [(e["file"], e["line"], e["field"]) for e in document["errors"]] == [("proto.yaml", line, "waivers[2]")]
    # the same point with another rule, or the same rule at another point, is no duplicate
    Path("proto.yaml").write_text(text.replace(
        "  - {point: low-flow, rule: creep, reason: renewed", "  - {point: low-flow, rule: step-down, reason: renewed"))
    assert invoke("proto.yaml").exit_code == 1   # low-flow creeps: its creep waiver expired


def test_a_duplicate_waiver_through_the_api_is_a_spec_problem(tmp_path: Path) -> None:
    from hydrocreep.gate.judge import judge_paths

    spec = tmp_path / "proto.yaml"
    spec.write_text(PROTOTYPE + "waivers:\n" + "  - {point: low-flow, rule: creep, reason: r, expires: 2099-06-30}\n" * 2)
    report = judge_paths([str(spec)])
    assert report.exit_code == 2 and [p.field for p in report.problems] == ["waivers[1]"]


@pytest.mark.parametrize("rated_rules, exit_code", [(["creep-probability"], 1),
                                                     (["cannot-start", "creep-probability"], 0)])
@pytest.mark.slow
def test_a_creep_probability_waiver_does_not_hide_a_point_that_cannot_start(
        tmp_path: Path, rated_rules: list[str], exit_code: int) -> None:
    # configs/prototype-tolerances.yaml at 30 deg: rated is stable, but more than 5 % of its units
    # creep (tests/test_uncertainty.py) and its pistons cannot start it at a third of the angles;
    # low-flow breaks creep, cannot-start and creep-probability
    (tmp_path / "prototype.yaml").write_text((CONFIGS / "prototype.yaml").read_text())
    waivers = [("low-flow", rule) for rule in ("creep", "cannot-start", "creep-probability")]
    waivers += [("rated", rule) for rule in rated_rules]
    spec = tmp_path / "tolerances.yaml"
    spec.write_text((CONFIGS / "prototype-tolerances.yaml").read_text() + "waivers:\n" + "".join(
        f"  - {{point: {point}, rule: {rule}, reason: known, expires: 2099-06-30}}\n" for point, rule in waivers))
    result = invoke(str(spec))
    assert result.exit_code == exit_code, result.output
    rated = points_of(str(spec))["rated"]
    assert rated["rules"] == ["cannot-start", "creep-probability"]
    assert [w["rule"] for w in rated["waivers"]] == rated_rules and ("waived" in rated) == (exit_code == 0)


def test_the_markdown_says_by_which_rules_a_waived_point_still_fails(two_rules: Path) -> None:
    two_rules.write_text(TWO_RULES + LOW_FLOW_WAIVED)
    text = " ".join(invoke(str(two_rules), "-f", "markdown").stdout.split())
    waived = "rated: waived (low-margin): margin 1.33 accepted (owner A. Chen, until 2099-06-30); the point still fails"
    assert f"{waived} by step-down" in text.replace("\\", "")
    assert "| rated |" in text and "❌ fail" in text

"""Rules as records with severities (issue 29): one registry of every failure and note, each
rule's severity set by the project config and by --select / --warn / --ignore, a rule that is
not waivable refused below its default, and every report following the severities and saying
which it applied and which rules it ignored.

Checked through the command line against the reports' real consumers: the shipped output
schema, the official SARIF 2.1.0 schema, junit-10.xsd, GitLab's code-quality fields. Every run
passes --fidelity linear and --no-config (or its own config): the verdicts here are the closed
form's, and no config of the machine's folders is read."""

from __future__ import annotations

import json
import re
from pathlib import Path

import jsonschema
import pytest
from lxml import etree
from test_ci_adoption import PROTOTYPE, validate_gitlab
from test_waiver_rules import TWO_RULES
from typer.testing import CliRunner

from conftest import validate_sarif
from hydrocreep.cli.app import app
from hydrocreep.gate.rules import NOTE_IDS, REGISTRY, RULE_IDS, SEVERITIES

runner = CliRunner()
LINEAR = ("--fidelity", "linear")


def invoke(*arguments: str, config: bool = False):
    return runner.invoke(app, ["judge", *arguments, *LINEAR, *(() if config else ("--no-config",))])


def document_of(*arguments: str, config: bool = False) -> dict:
    from hydrocreep.report.envelope import output_schema

    document = json.loads(invoke(*arguments, "-f", "json", config=config).stdout)
    jsonschema.Draft202012Validator(output_schema()).validate(document)
    return document


@pytest.fixture
def two_rules(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The prototype at 45 deg with gate.min_step_down 0.45 and min_margin 1.5: low-flow breaks
    creep and step-down, rated low-margin and step-down (tests/test_waiver_rules.py integrates
    the steps independently)."""
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    Path("d/proto.yaml").write_text(TWO_RULES)
    return Path("d/proto.yaml")


@pytest.fixture
def prototype(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The prototype at 45 deg, whose closed-form start-ups take the load pressure below 0 at
    both points (the cavitation note)."""
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    Path("d/proto.yaml").write_text(PROTOTYPE)
    return Path("d/proto.yaml")


# -- the registry --------------------------------------------------------------------------


def test_every_rule_and_note_is_one_record_with_a_severity_and_a_documented_section() -> None:
    assert tuple(REGISTRY) == RULE_IDS + NOTE_IDS
    docs = Path(__file__).parent.parent / "docs"
    for rule in REGISTRY.values():
        assert rule.severity in SEVERITIES and rule.kind in ("failure", "note")
        headings = [line.lstrip("# ").strip() for line in (docs / rule.page).read_text().splitlines()
                    if line.startswith("## ")]
        assert rule.section in headings, (rule.id, rule.section)
    assert [rule.id for rule in REGISTRY.values() if not rule.waivable] == ["invalid-spec", "not-checked"]


def test_the_documented_rule_table_is_the_registry() -> None:
    text = (Path(__file__).parent.parent / "docs" / "ci.md").read_text()
    rows = re.findall(r"^\| `([a-z-]+)` \| (failure|note) \| [^|]+ \| `(\w+)` \| (yes|no) \|", text, re.MULTILINE)
    assert rows == [(r.id, r.kind, r.severity, "yes" if r.waivable else "no") for r in REGISTRY.values()]


def test_every_note_the_reports_give_has_its_rule(prototype: Path) -> None:
    sarif = validate_sarif(invoke(str(prototype), "-f", "sarif").stdout)
    run = sarif["runs"][0]
    assert [rule["id"] for rule in run["tool"]["driver"]["rules"]] == list(REGISTRY)
    notes = [n for n in run["invocations"][0]["toolExecutionNotifications"] if "associatedRule" in n]
    assert {n["associatedRule"]["id"] for n in notes} == {"cavitation"}
    assert all(n["level"] == "warning" for n in notes)   # the note's default severity


# -- severities on the command line --------------------------------------------------------


def test_warn_makes_a_failure_a_warning_that_does_not_fail_the_run(two_rules: Path) -> None:
    assert invoke(str(two_rules)).exit_code == 1
    # rated breaks low-margin and step-down; low-flow creep and step-down
    assert invoke(str(two_rules), "--warn", "step-down,low-margin").exit_code == 1   # low-flow still creeps
    result = invoke(str(two_rules), "--warn", "step-down,low-margin", "--warn", "creep")
    assert result.exit_code == 0, result.output
    assert "2 failed below error (severity)" in result.stdout
    assert "severities: creep warning (--warn), low-margin warning (--warn), step-down warning (--warn)" in " ".join(
        result.output.split())


def test_a_warned_rule_of_a_point_still_fails_by_its_other_rules(two_rules: Path) -> None:
    document = document_of(str(two_rules), "--warn", "step-down")
    assert document["exit_code"] == 1
    points = {p["point"]: p for p in document["points"]}
    assert points["rated"]["rule_severities"] == {"low-margin": "error", "step-down": "warning",
                                                  "cavitation": "warning", "step-down-floor": "info",
                                                  "ramp-down-floor": "info"}
    assert document["severity_overrides"] == [{"rule": "step-down", "severity": "warning", "set_by": "--warn"}]
    assert document["severities"]["creep"] == "error" and document["ignored_rules"] == []


def test_sarif_junit_gitlab_follow_the_severities(two_rules: Path, junit_xsd: Path) -> None:
    arguments = (str(two_rules), "--warn", "step-down", "--ignore", "cavitation")
    run = validate_sarif(invoke(*arguments, "-f", "sarif").stdout)["runs"][0]
    levels = {(r["ruleId"], r["message"]["text"].split(":")[0].split(" / ")[-1]): r["level"] for r in run["results"]}
    assert levels == {("creep", "low-flow"): "error", ("step-down", "low-flow"): "warning",
                      ("low-margin", "rated"): "error", ("step-down", "rated"): "warning"}
    overrides = run["invocations"][0]["ruleConfigurationOverrides"]
    rule_ids = [rule["id"] for rule in run["tool"]["driver"]["rules"]]
    assert [(o["descriptor"]["id"], o["configuration"]) for o in overrides] == [
        ("step-down", {"level": "warning"}), ("cavitation", {"enabled": False})]
    assert all(rule_ids[o["descriptor"]["index"]] == o["descriptor"]["id"] for o in overrides)
    notifications = run["invocations"][0]["toolExecutionNotifications"]
    assert not any("cavitation" in n["message"]["text"].split(":")[1] for n in notifications if ":" in n["message"]["text"]
                   and "associatedRule" in n)
    assert any("ignored: cavitation (--ignore)" in n["message"]["text"] for n in notifications)

    root = etree.fromstring(invoke(*arguments, "-f", "junit").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    failures = {case.get("name"): [f.get("type") for f in case.findall("failure")] for case in root.iter("testcase")}
    assert failures == {"low-flow": ["creeps"], "rated": ["low-margin"]}
    outs = {case.get("name"): case.find("system-out").text for case in root.iter("testcase")}
    assert "\nwarning: step-down: a step of the demand" in outs["rated"]
    assert "ignored: cavitation (--ignore)" in root.find("testsuite/system-out").text

    issues = validate_gitlab(invoke(*arguments, "-f", "gitlab").stdout)
    assert [(i["check_name"], i["severity"]) for i in issues] == [
        ("creep", "major"), ("step-down", "minor"), ("low-margin", "minor"), ("step-down", "minor"),
        ("not-checked", "info")]
    assert "step-down warning (--warn)" in issues[-1]["description"]
    assert "ignored: cavitation (--ignore)" in issues[-1]["description"]


def test_a_note_selected_as_an_error_fails_the_run_in_every_report(prototype: Path, junit_xsd: Path) -> None:
    # the prototype at 45 deg fails by its rules (creep, low-margin, cannot-start): with them
    # warnings the run passes, and the cavitation note made an error alone fails it
    arguments = (str(prototype), "--warn", "cannot-start,creep,low-margin")
    assert invoke(*arguments).exit_code == 0
    arguments = (*arguments, "--select", "cavitation")
    result = invoke(*arguments)
    assert result.exit_code == 1
    assert "error: rated: the closed-form start-up takes the load pressure down to" in " ".join(result.stdout.split())
    run = validate_sarif(invoke(*arguments, "-f", "sarif").stdout)["runs"][0]
    assert {r["ruleId"] for r in run["results"] if r["level"] == "error"} == {"cavitation"}
    root = etree.fromstring(invoke(*arguments, "-f", "junit").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    assert {f.get("type") for f in root.iter("failure")} == {"cavitation"}
    issues = validate_gitlab(invoke(*arguments, "-f", "gitlab").stdout)
    assert {i["check_name"] for i in issues if i["severity"] == "major"} == {"cavitation"}
    assert document_of(*arguments)["exit_code"] == 1


def test_an_ignored_note_is_in_no_report_and_every_report_says_so(prototype: Path) -> None:
    shown = invoke(str(prototype))
    assert "oil cavitates at 0" in shown.stdout
    result = invoke(str(prototype), "--ignore", "cavitation")
    assert "oil cavitates at 0" not in result.stdout
    assert "ignored: cavitation (--ignore): not reported in this run" in " ".join(result.output.split())
    document = document_of(str(prototype), "--ignore", "cavitation")
    assert document["warnings"] == [] and document["ignored_rules"] == ["cavitation"]
    assert any(s.startswith("ignored: cavitation") for s in document["not_checked"])
    markdown = invoke(str(prototype), "--ignore", "cavitation", "-f", "markdown").stdout
    assert "ignored: cavitation (--ignore)" in markdown
    csv_header = invoke(str(prototype), "--ignore", "cavitation", "-f", "csv").stdout.splitlines()[0]
    assert "rule_severities.cavitation" in csv_header
    github = runner.invoke(app, ["judge", str(prototype), *LINEAR, "--no-config", "-f", "github", "--ignore",
                                 "cavitation"], env={"GITHUB_STEP_SUMMARY": ""}).stdout
    assert "::warning" not in github and "oil cavitates" not in github


@pytest.mark.parametrize(("arguments", "message"), [
    (("--warn", "invalid-spec"), "--warn invalid-spec: invalid-spec is not waivable"),
    (("--ignore", "not-checked"), "--ignore not-checked: not-checked is not waivable"),
    (("--ignore", "cavitatio"), "no rule 'cavitatio'; did you mean 'cavitation'?"),
    (("--warn", "creep", "--ignore", "creep"), "--ignore creep: the rule is also given to --warn"),
    (("--strict-waivers", "--warn", "unused-waiver"), "--strict-waivers unused-waiver: the rule is also given to --warn"),
])
def test_a_severity_that_cannot_be_set_is_refused_before_judging(prototype: Path, arguments: tuple[str, ...],
                                                                 message: str) -> None:
    result = invoke(str(prototype), *arguments, "-f", "json", "-o", "out.json")
    assert result.exit_code == 2
    assert message in " ".join(result.output.split())
    assert not Path("out.json").exists()   # refused before any report is written
    assert "Traceback" not in result.output


# -- severities in the project config -------------------------------------------------------


def test_the_config_sets_severities_and_the_command_line_wins(two_rules: Path) -> None:
    # the config of the judged folder (outside a git repository, the search stays in it)
    Path("d/pyproject.toml").write_text('[tool.hydrocreep.severity]\nstep-down = "warning"\ncreep = "warning"\n'
                                      'low-margin = "warning"\n')
    document = document_of(str(two_rules), config=True)
    assert document["exit_code"] == 0
    assert {o["rule"]: o["set_by"] for o in document["severity_overrides"]} == dict.fromkeys(
        ("creep", "low-margin", "step-down"), "d/pyproject.toml [tool.hydrocreep]")
    document = document_of(str(two_rules), "--select", "creep", config=True)
    assert document["exit_code"] == 1 and document["severities"]["creep"] == "error"


def test_an_inline_severity_table_is_read(two_rules: Path) -> None:
    Path("d/hydrocreep.toml").write_text('severity = {step-down = "warning", creep = "warning", low-margin = "info"}\n')
    document = document_of(str(two_rules), config=True)
    assert document["exit_code"] == 0
    assert document["severities"]["low-margin"] == "info"


@pytest.mark.parametrize(("line", "message"), [
    ('invalid-spec = "warning"', "tool.hydrocreep.severity.invalid-spec: invalid-spec is not waivable"),
    ('step-dwn = "warning"', "tool.hydrocreep.severity.step-dwn: no rule 'step-dwn'; did you mean 'step-down'?"),
    ('creep = "off"', "tool.hydrocreep.severity.creep: expected one of error, warning, info, ignore, not 'off'"),
])
def test_a_wrong_config_severity_is_located_at_its_line(two_rules: Path, line: str, message: str) -> None:
    Path("d/pyproject.toml").write_text(f'[tool.hydrocreep]\nmin-margin = 1.5\n\n[tool.hydrocreep.severity]\n{line}\n')
    result = invoke(str(two_rules), config=True)
    assert result.exit_code == 2
    assert f"d/pyproject.toml:5: {message}" in " ".join(result.output.split())


def test_the_text_and_markdown_tell_a_point_below_error_from_a_pass(two_rules: Path) -> None:
    arguments = (str(two_rules), "--ignore", "creep,step-down", "--warn", "low-margin")
    result = invoke(*arguments)
    assert result.exit_code == 0
    rows = {line.split("│")[1].strip(): line.split("│")[-2].strip() for line in result.stdout.splitlines()
            if line.startswith("│")}
    assert rows == {"low-flow": "ignored", "rated": "warning"}   # not "pass": the gate still fails them
    assert "stops the running rotor (its speed would undershoot" not in result.stdout   # step-down ignored
    assert "0 passed, 0 failed, 2 failed below error (severity)" in result.stdout
    markdown = invoke(*arguments, "-f", "markdown").stdout
    assert "2 point(s): 0 passed, 0 failed, 2 failed below error (severity)" in markdown
    assert markdown.count("⚠️ below error") == 2


def test_what_the_run_did_not_check_made_an_error_fails_it_in_every_report(two_rules: Path, junit_xsd: Path) -> None:
    # every rule of the points a warning: only the run's own note can fail it
    arguments = (str(two_rules), "--warn", "creep,low-margin,step-down", "--select", "fidelities-not-run")
    assert invoke(*arguments[:3]).exit_code == 0
    assert invoke(*arguments).exit_code == 1
    run = validate_sarif(invoke(*arguments, "-f", "sarif").stdout)["runs"][0]
    errors = [n for n in run["invocations"][0]["toolExecutionNotifications"] if n["level"] == "error"]
    assert [n["associatedRule"]["id"] for n in errors] == ["fidelities-not-run"]
    assert errors[0]["message"]["text"].startswith("not checked: fidelities not run: the nonlinear start-up")
    root = etree.fromstring(invoke(*arguments, "-f", "junit").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    assert [f.get("type") for f in root.iter("failure")] == ["fidelities-not-run"]
    assert root.get("failures") == "1"
    issues = validate_gitlab(invoke(*arguments, "-f", "gitlab").stdout)
    assert [i["check_name"] for i in issues if i["severity"] == "major"] == ["fidelities-not-run"]


@pytest.mark.parametrize(("block", "said"), [
    ("simulation:\n  friction: {model: stribeck, stribeck_speed: 20 rpm}\n", "friction stribeck"),
    ("simulation:\n  load: {model: throttle, coefficient: 1.3 L/min/bar^0.5}\n", "load throttle"),
])
def test_a_simulation_block_the_gate_does_not_use_is_said(tmp_path: Path, block: str, said: str) -> None:
    """simulate's own friction (a Stribeck curve) and load (a throttle) are not what judge gates
    with: every report says so, with the design and what it sets, rather than judge silently
    taking the Coulomb friction and the declared load; a spec without one says nothing of it."""
    spec = tmp_path / "spec.yaml"
    spec.write_text(PROTOTYPE + block)
    document = json.loads(runner.invoke(app, ["judge", str(spec), "-f", "json"]).stdout)
    (note,) = [s for s in document["not_checked"] if s.startswith("not judged with: the simulation: block")]
    assert f"(BIT swash-plate-rotating prototype: {said})" in note and "Coulomb friction (Eq. 4-5)" in note
    text = " ".join(runner.invoke(app, ["judge", str(spec)]).stderr.split())
    assert f"BIT swash-plate-rotating prototype: {said}" in text
    spec.write_text(PROTOTYPE)
    plain = json.loads(runner.invoke(app, ["judge", str(spec), "-f", "json"]).stdout)
    assert not any("simulation:" in s for s in plain["not_checked"])

"""CI report formats: GitHub annotations, JUnit, SARIF, GitLab code quality; colour and --output."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from hydrocreep.report.github import escape_data, escape_property

runner = CliRunner()
LIGHT = str(CONFIGS / "light-rotor.yaml")  # 4 points: 2 creep, 1 no-breakaway, 1 stable


def invoke(*arguments: str, env: dict[str, str] | None = None):
    return runner.invoke(app, ["judge", *arguments], env=env)


def test_workflow_command_escaping() -> None:
    # GitHub's rules: data escapes %, CR, LF; properties also ':' and ','
    assert escape_data("50% a\r\nb") == "50%25 a%0D%0Ab"
    assert escape_property("a: b, c%") == "a%3A b%2C c%25"


def test_github_annotations_point_at_the_operating_point_lines(tmp_path: Path) -> None:
    summary = tmp_path / "summary.md"
    summary.write_text("earlier step\n")
    result = invoke(LIGHT, env={"GITHUB_ACTIONS": "true", "GITHUB_STEP_SUMMARY": str(summary)})
    assert result.exit_code == 1
    commands = [line for line in result.stdout.splitlines() if line.startswith("::error ")]
    lines = (CONFIGS / "light-rotor.yaml").read_text().splitlines()
    # one for each rule a point breaks: every point cannot start at some rotor angles (high-flow is
    # stable, but cannot start at 16.9 % of them); test-26 and test-40 creep, low-supply never breaks away
    assert len(commands) == 7
    for command in commands:
        properties = dict(part.split("=", 1) for part in command[len("::error "):].split("::", 1)[0].split(","))
        assert properties["file"].endswith("configs/light-rotor.yaml")
        assert "- {name:" in lines[int(properties["line"]) - 1]
    assert "test-26" in commands[0] and "creeps" in commands[0]
    written = summary.read_text()
    assert written.startswith("earlier step\n## hydrocreep judge: failed")
    assert written.count("| Light-rotor variant |") == 4


def test_junit_has_one_case_per_point_and_failures_with_verdicts() -> None:
    result = invoke(LIGHT, "--format", "junit")
    root = ET.fromstring(result.stdout)
    cases = root.findall(".//testcase")
    assert [case.get("name") for case in cases] == ["test-26", "test-40", "high-flow", "low-supply"]
    assert root.get("tests") == "4" and root.get("failures") == "4"
    kinds = [case.find("failure").get("type") if case.find("failure") is not None else None for case in cases]
    assert kinds == ["creeps", "creeps", "cannot-start", "no-breakaway"]


def test_junit_numbers_are_those_of_the_json_report() -> None:
    """system-out printed ``margin = nan`` (no breakaway) and ``margin = inf`` (overdamped)
    where the JSON report, the reference here, writes null; every number now reads as there,
    null for null, and a finite one to the 6 significant digits it is printed with."""
    files = (LIGHT, str(CONFIGS / "flywheel-overdamped.yaml"))
    points = json.loads(invoke(*files, "-f", "json").stdout)["points"]
    cases = ET.fromstring(invoke(*files, "-f", "junit").stdout).findall(".//testcase")
    assert len(cases) == len(points) and any(p["margin"] is None for p in points)
    for case, point in zip(cases, points):
        text = case.find("system-out").text
        assert "nan" not in text and "inf" not in text, text
        printed = dict(line.split(" = ", 1) for line in text.splitlines() if " = " in line)
        for name, value in printed.items():
            if point[name] is None:
                assert value == "null", (case.get("name"), name)
            else:
                assert float(value) == pytest.approx(point[name], rel=5e-6, abs=1e-300), (case.get("name"), name)


def test_junit_reports_unreadable_specs_as_errors(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("name: [\n")
    root = ET.fromstring(invoke(str(tmp_path), "-f", "junit").stdout)
    assert root.get("errors") == "1"
    assert root.find(".//error").get("type") == "invalid-spec"


def sarif(*arguments: str) -> dict:
    return json.loads(invoke(*arguments, "--format", "sarif").stdout)


def test_sarif_structure_and_rule_ids() -> None:
    document = sarif(LIGHT)
    assert document["version"] == "2.1.0"
    run = document["runs"][0]
    rules = [rule["id"] for rule in run["tool"]["driver"]["rules"]]
    # the failures' rules first, in their order, then the notes' (the registry holds both)
    assert rules[:11] == ["creep", "low-margin", "low-breakaway-margin", "no-breakaway", "cannot-start", "unstable",
                          "invalid-friction", "creep-probability", "step-down", "invalid-spec", "unused-waiver"]
    assert rules[11:] == ["cavitation", "fidelities-differ", "breakaway-limit", "startability", "no-tolerances",
                          "step-down-floor", "ramp-down-floor", "fidelities-not-run", "gate-not-set",
                          "spread-not-checked", "not-checked"]
    results = run["results"]
    assert [r["ruleId"] for r in results] == ["creep", "cannot-start", "creep", "cannot-start", "cannot-start",
                                              "no-breakaway", "cannot-start"]
    for result in results:
        assert rules[result["ruleIndex"]] == result["ruleId"]
        assert result["locations"][0]["physicalLocation"]["region"]["startLine"] >= 1


def test_sarif_fingerprints_do_not_depend_on_lines(tmp_path: Path) -> None:
    spec = tmp_path / "design.yaml"
    shutil.copy(LIGHT, spec)
    before = sarif(str(spec))["runs"][0]["results"]
    spec.write_text("# a comment that moves every line down\n\n" + spec.read_text())
    after = sarif(str(spec))["runs"][0]["results"]
    assert [r["partialFingerprints"] for r in before] == [r["partialFingerprints"] for r in after]
    lines = lambda results: [r["locations"][0]["physicalLocation"]["region"]["startLine"] for r in results]  # noqa: E731
    assert [line + 2 for line in lines(before)] == lines(after)
    assert len({r["partialFingerprints"]["hydrocreep/v1"] for r in before}) == 7   # a rule of a point each


def test_sarif_low_margin_and_invalid_spec(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("name: x\n")
    shutil.copy(LIGHT, tmp_path / "light.yaml")
    results = sarif(str(tmp_path), "--min-margin", "1.5")["runs"][0]["results"]
    assert {r["ruleId"] for r in results} == {"creep", "no-breakaway", "low-margin", "cannot-start", "invalid-spec"}


def test_gitlab_code_quality_entries() -> None:
    issues = json.loads(invoke(LIGHT, "--format", "gitlab").stdout)
    assert len(issues) == 7   # one for each rule a point breaks
    for issue in issues:
        assert set(issue) == {"description", "check_name", "fingerprint", "severity", "location"}
        assert issue["location"]["path"].endswith("light-rotor.yaml") and issue["location"]["lines"]["begin"] > 1


@pytest.mark.parametrize("output_format", ["json", "junit", "sarif", "gitlab", "text", "github"])
def test_output_file_gets_the_report_and_the_terminal_the_table(tmp_path: Path, output_format: str) -> None:
    target = tmp_path / "report.out"
    result = invoke(LIGHT, "--format", output_format, "--output", str(target))
    assert result.exit_code == 1
    assert "Light-rotor variant" in result.stdout and "creeps" in result.stdout
    written = target.read_text()
    if output_format in ("json", "sarif", "gitlab"):
        json.loads(written)
    elif output_format == "junit":
        ET.fromstring(written)
    else:
        assert "Light-rotor variant" in written and "\x1b[" not in written


@pytest.mark.slow
def test_colour_modes() -> None:
    assert "\x1b[" in invoke(LIGHT, "--color", "always").stdout
    assert "\x1b[" not in invoke(LIGHT, "--color", "never").stdout
    assert "\x1b[" not in invoke(LIGHT).stdout  # not a terminal
    assert "\x1b[" not in invoke(LIGHT, env={"NO_COLOR": "1", "FORCE_COLOR": "1"}).stdout


def test_quiet_prints_only_failures() -> None:
    quiet = invoke(str(CONFIGS), "-q", "--exclude", "prototype-tolerances.yaml").stdout
    # the one point that passes (the flywheel's at 20.7 MPa) is left out; those that cannot start are shown
    assert "high-pressure" not in quiet
    assert "run-26" not in quiet and "run-40" not in quiet  # the paper's rig passes both
    assert "test-26" in quiet and "low-flow" in quiet and "high-flow" in quiet and "rated" in quiet
    assert quiet.strip().splitlines()[-1].startswith("4 design(s), 11 point(s)")
    passing = invoke(str(CONFIGS.parent / "tests" / "examples" / "positive" / "overdamped.yaml"), "-q")
    assert passing.exit_code == 0 and passing.stdout.strip().count("\n") == 0


@pytest.mark.parametrize("fidelity", ["linear", "nonlinear"])
def test_the_step_summary_gives_the_margin_the_gate_judged(fidelity: str, tmp_path: Path) -> None:
    """The job summary's margin column is the gating fidelity's margin, as the JSON report's
    ``margin`` (and the text table) give it: k* of the exact engine at nonlinear fidelity
    (0.806 for the prototype's low-flow, where the closed form's Z/Z0 is 0.838)."""
    prototype = str(CONFIGS / "prototype.yaml")
    summary = tmp_path / "summary.md"
    invoke(prototype, "--fidelity", fidelity, env={"GITHUB_ACTIONS": "true", "GITHUB_STEP_SUMMARY": str(summary)})
    document = json.loads(invoke(prototype, "--fidelity", fidelity, "-f", "json").stdout)
    rows = [line.split(" | ") for line in summary.read_text().splitlines() if line.startswith("| BIT ")]
    header = next(line for line in summary.read_text().splitlines() if line.startswith("| design |")).split(" | ")
    column = header.index("margin")
    assert [row[column] for row in rows] == [f"{point['margin']:.3g}" for point in document["points"]]
    assert [point["margin"] for point in document["points"]] == [point["margins"][fidelity]
                                                                 for point in document["points"]]


@pytest.mark.parametrize(("fidelity", "noted"), [("linear", 2), ("nonlinear", 0)])
def test_cavitation_is_noted_alike_in_the_log_and_the_annotations(fidelity: str, noted: int) -> None:
    """The spec ``init`` writes: both points' closed-form start-ups take the load pressure below
    0. At linear fidelity that puts the verdict outside the model's range, noted in the log and
    as annotations alike; the exact engine holds the pressure at 0 by the load's cavitation model,
    so at nonlinear fidelity neither the log nor the annotations note it."""
    template = str(Path(__file__).parent.parent / "hydrocreep" / "templates" / "spec.yaml")
    text = invoke(template, "--fidelity", fidelity, env={"COLUMNS": "250"}).output
    actions = invoke(template, "--fidelity", fidelity, env={"GITHUB_ACTIONS": "true", "GITHUB_STEP_SUMMARY": ""})
    logged = [line for line in text.splitlines() if "the linear model is outside its range" in line]
    annotated = [line for line in actions.stdout.splitlines() if line.startswith("::") and "cavitation::" in line]
    assert len(logged) == len(annotated) == noted
    document = json.loads(invoke(template, "--fidelity", fidelity, "-f", "json").stdout)
    assert len([w for w in document["warnings"] if "cavitat" in json.dumps(w)]) == noted


def test_a_creeping_point_s_annotation_gives_the_margin_the_gate_judged() -> None:
    """At nonlinear fidelity the prototype's low-flow creeps on the exact engine as in the closed
    form: the annotation leads with the engine's margin (the JSON report's), the closed form's
    Z/Z0 named as such beside it; at linear fidelity the message is the closed form's alone."""
    prototype = str(CONFIGS / "prototype.yaml")
    margins = json.loads(invoke(prototype, "--fidelity", "nonlinear", "-f", "json").stdout)["points"][0]["margins"]
    actions = {"GITHUB_ACTIONS": "true", "GITHUB_STEP_SUMMARY": ""}
    engine = next(line for line in invoke(prototype, "--fidelity", "nonlinear", env=actions).stdout.splitlines()
                  if line.startswith("::error") and "low-flow%3A creep::" in line)
    message = engine.split("::", 2)[2]
    assert message.startswith(f"creeps by the exact engine (cavity model: the load keeps its flow) at "
                              f"margin k* = {margins['nonlinear']:.3g}; the closed form agrees: Z = "), message
    assert f"margin Z/Z0 = {margins['linear']:.3g})" in message
    closed = next(line for line in invoke(prototype, "--fidelity", "linear", env=actions).stdout.splitlines()
                  if line.startswith("::error") and "low-flow%3A creep::" in line)
    assert closed.split("::", 2)[2].startswith("creeps: Z = ") and f"margin {margins['linear']:.3g})" in closed

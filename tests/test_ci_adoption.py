"""Living with the gate in CI: JUnit identities, GitHub Actions output, waivers, baselines,
--exit-zero, a project config, the Markdown diff, SARIF help and invocations, pre-commit.

Every feature is checked through the command line against its real consumer: the official
SARIF 2.1.0 schema with format checking, the junit-10.xsd of the Jenkins xUnit plugin, the
actions/toolkit escaping rules, a real pre-commit run in a scratch git repository."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from lxml import etree
from typer.testing import CliRunner

from conftest import CONFIGS, REPO, validate_sarif
from hydrocreep.cli.app import app

runner = CliRunner()
#: The prototype at a swash angle of 45 deg, where its pistons break the rotor away at every rotor
#: angle (at 30 deg they cannot at a third of them): its low-flow point creeps, rated passes.
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text().replace("swash_angle: 30 deg", "swash_angle: 45 deg")


def invoke(*arguments: str, env: dict[str, str] | None = None):
    return runner.invoke(app, ["judge", *arguments], env=env)


@pytest.fixture
def variants(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """designs/: a partial base (the prototype: low-flow creeps, rated passes), three variants
    that extend it and keep its design and point names, and a variant with two mistakes."""
    monkeypatch.chdir(tmp_path)
    folder = Path("designs")
    (folder / "base").mkdir(parents=True)
    (folder / "base" / "machine.yaml").write_text("partial: true\n" + PROTOTYPE)
    for name, inertia in (("heavy", "0.011 kg*m^2"), ("light", "0.009 kg*m^2"), ("same", "0.01 kg*m^2")):
        (folder / f"{name}.yaml").write_text(f"extends: base/machine.yaml\ntransformer:\n  rotor_inertia: {inertia}\n")
    (folder / "broken.yaml").write_text("extends: base/machine.yaml\ntransformer:\n  pistons: 0\n"
                                        "  piston_diameter: 20\n")
    return folder


# -- 6. JUnit identity -------------------------------------------------------------------------

def test_junit_identity_is_unique_for_variants_of_one_base(variants: Path, junit_xsd: Path) -> None:
    result = invoke(str(variants), "-f", "junit")
    assert result.exit_code == 2, result.output  # the broken variant
    root = etree.fromstring(result.stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    identities = [(case.getparent().get("name"), case.get("classname"), case.get("name")) for case in root.iter("testcase")]
    # 3 variants x 2 points, and the broken file's 2 problems: GitLab keys a case by this triple
    assert len(identities) == 8
    assert len(set(identities)) == len(identities), identities
    suites = [suite.get("name") for suite in root.iter("testsuite")]
    assert suites == ["designs/heavy.yaml", "designs/light.yaml", "designs/same.yaml", "designs/broken.yaml"]
    heavy = [case for case in root.iter("testcase") if case.getparent().get("name") == "designs/heavy.yaml"]
    assert [case.get("classname") for case in heavy] == ["designs/heavy.yaml :: BIT swash-plate-rotating prototype"] * 2
    assert [case.get("name") for case in heavy] == ["low-flow", "rated"]
    # each variant's low-flow point creeps: 3 failures, none lost to a collision
    assert root.get("failures") == "3" and root.get("errors") == "2" and root.get("tests") == "8"
    broken = [case.get("name") for case in root.iter("testcase") if case.getparent().get("name") == "designs/broken.yaml"]
    assert all(name.startswith("invalid-spec: transformer.pist") for name in broken)


def test_junit_a_base_mistake_shared_by_variants_is_one_case(variants: Path, junit_xsd: Path) -> None:
    # the base's own mistake is inherited by every variant: one problem of one file, one case
    base = variants / "base" / "machine.yaml"
    base.write_text(base.read_text().replace("pistons: 9", "pistons: 0"))
    root = etree.fromstring(invoke(str(variants), "-f", "junit").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    identities = [(case.getparent().get("name"), case.get("classname"), case.get("name")) for case in root.iter("testcase")]
    assert len(set(identities)) == len(identities)
    in_base = [identity for identity in identities if identity[0] == "designs/base/machine.yaml"]
    assert len(in_base) == 1 and in_base[0][2].startswith("invalid-spec: transformer.pistons (line ")


# -- 8. GitHub Actions ------------------------------------------------------------------------

ACTIONS = {"GITHUB_ACTIONS": "true", "GITHUB_STEP_SUMMARY": ""}
OUR_COMMAND = r"^::(error|warning|notice) (file=[^,:]*)(,line=\d+)?,title=[^,:]*::[^\r\n]*$|^::group::[^\r\n]*$|^::endgroup::$"


def toolkit_unescape(text: str) -> str:
    """The runner's unescaping of a workflow command's property (actions/toolkit's
    escapeProperty in reverse: %0D, %0A, %3A, %2C, and %25 last)."""
    for escaped, raw in (("%0D", "\r"), ("%0A", "\n"), ("%3A", ":"), ("%2C", ","), ("%25", "%")):
        text = text.replace(escaped, raw)
    return text


@pytest.fixture
def hostile(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A design and a point named as workflow commands, with every character GitHub escapes."""
    monkeypatch.chdir(tmp_path)
    folder = Path("designs")
    folder.mkdir()
    (folder / "x.yaml").write_text(PROTOTYPE.replace(
        "name: BIT swash-plate-rotating prototype", 'name: "::error file=x::pwned"').replace(
        "name: low-flow,", 'name: "50%\\r\\n::add-mask::a,b:c",'))
    return folder


def command_lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.lstrip().startswith(("::", "##["))]


def test_no_line_under_actions_starts_a_command_unless_it_is_ours(hostile: Path) -> None:
    import re

    result = invoke(str(hostile), "--fidelity", "linear", env=ACTIONS)  # github, the default under Actions
    assert result.exit_code == 1, result.output
    commands = command_lines(result.stdout) + command_lines(result.stderr)
    assert commands and all(re.match(OUR_COMMAND, line) for line in commands), commands
    # the design's name still shows, escaped, at the start of its table's title
    assert any(line.startswith("\\::error file=x::pwned") for line in result.stdout.splitlines())
    error = next(line for line in commands if line.startswith("::error "))
    properties = dict(part.split("=", 1) for part in error[len("::error "):].split("::", 1)[0].split(","))
    assert toolkit_unescape(properties["title"]) == "::error file=x::pwned / 50%\r\n::add-mask::a,b:c: creep"
    # the message escapes %, CR and LF only (escapeData): ':' stays as written
    message = error.split("::", 2)[2]
    assert "(-19.5 %25)" in message and "; to pass: lower" in message


@pytest.mark.parametrize("output_format", ["text", "json", "sarif", "junit", "gitlab", "markdown"])
def test_other_formats_under_actions_start_no_command(hostile: Path, output_format: str) -> None:
    result = invoke(str(hostile), "-f", output_format, env=ACTIONS)
    assert result.exit_code == 1, result.output
    assert command_lines(result.stdout) == [] and command_lines(result.stderr) == []


def test_actions_notes_groups_and_the_limit_of_ten(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    # 12 creeping points in one file, and the prototype's two cavitation notes in another
    points = "\n".join(f"  - {{name: p{k}, swash_angle: 45 deg, supply_pressure: 10 MPa, load_flow: {20 + k / 10} L/min}}"
                       for k in range(12))
    many = PROTOTYPE.split("operating_points:")[0] + "operating_points:\n" + points + "\n"
    Path("d").mkdir()
    Path("d/many.yaml").write_text(many)
    Path("d/prototype.yaml").write_text(PROTOTYPE)
    result = invoke("d", "--fidelity", "linear", env=ACTIONS)   # the cavitation notes are the linear gate's
    lines = result.stdout.splitlines()
    errors = [line for line in lines if line.startswith("::error ")]
    assert len(errors) == 13  # 12 + the prototype's low-flow
    assert [line for line in lines if line.startswith("::group::")] == ["::group::d/many.yaml", "::group::d/prototype.yaml"]
    assert lines.count("::endgroup::") == 2
    warnings = [line for line in lines if line.startswith("::warning ")]
    assert sum("cavitation" in line for line in warnings) >= 2  # the prototype's two points at least
    assert any(line.startswith("::notice ") and "13 errors" in line and "only 10" in line for line in lines)


# -- 1. waivers --------------------------------------------------------------------------------

#: GitLab's code-quality report format (docs.gitlab.com/ci/testing/code_quality, "Code Quality
#: report format"): a list of issues, each with these required fields; no schema file is published.
GITLAB_CODE_QUALITY = {
    "type": "array",
    "items": {
        "type": "object",
        "required": ["description", "check_name", "fingerprint", "severity", "location"],
        "properties": {
            "description": {"type": "string", "minLength": 1},
            "check_name": {"type": "string", "minLength": 1},
            "fingerprint": {"type": "string", "minLength": 1},
            "severity": {"enum": ["info", "minor", "major", "critical", "blocker"]},
            "location": {"type": "object", "required": ["path", "lines"],
                         "properties": {"path": {"type": "string"},
                                        "lines": {"type": "object", "required": ["begin"],
                                                  "properties": {"begin": {"type": "integer", "minimum": 1}}}}},
        },
    },
}


def validate_gitlab(text: str) -> list:
    import jsonschema

    issues = json.loads(text)
    jsonschema.validate(issues, GITLAB_CODE_QUALITY)
    # GitLab shows only the first issue of a fingerprint
    assert len({issue["fingerprint"] for issue in issues}) == len(issues)
    return issues


WAIVERS = """waivers:
  - {point: low-flow, rule: creep, reason: "accepted until the new rotor: creeps only at 26 L/min", owner: A. Chen, expires: 2099-06-30}
"""


@pytest.fixture
def waived(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The prototype (low-flow creeps, rated passes) with a waiver of its creep."""
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    Path("d/proto.yaml").write_text(PROTOTYPE + WAIVERS)
    return Path("d/proto.yaml")


@pytest.mark.slow
def test_a_waived_failure_passes_the_gate_and_stays_visible(waived: Path, junit_xsd: Path) -> None:
    text = invoke(str(waived))
    assert text.exit_code == 0, text.output
    assert "waived (creep): accepted until the new rotor" in text.stdout and "owner A. Chen, until 2099-06-30" in text.stdout
    assert "1 passed, 0 failed, 1 waived" in text.stdout
    document = json.loads(invoke(str(waived), "-f", "json").stdout)
    low = next(p for p in document["points"] if p["point"] == "low-flow")
    assert low["waived"] == {"rule": "creep", "reason": "accepted until the new rotor: creeps only at 26 L/min",
                             "owner": "A. Chen", "expires": "2099-06-30"}
    assert low["passed"] is False and document["passed"] is True and document["exit_code"] == 0
    assert any(s.startswith("waived: 1 failing point(s) not gated") for s in document["not_checked"])
    sarif = validate_sarif(invoke(str(waived), "-f", "sarif").stdout)
    result = next(r for r in sarif["runs"][0]["results"] if r["ruleId"] == "creep")
    assert result["suppressions"] == [{"kind": "inSource", "status": "accepted",
                                       "justification": "waived (creep): accepted until the new rotor: creeps only at "
                                                        "26 L/min (owner A. Chen, until 2099-06-30)"}]
    root = etree.fromstring(invoke(str(waived), "-f", "junit").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    case = next(c for c in root.iter("testcase") if c.get("name") == "low-flow")
    assert case.find("failure") is None and "accepted until the new rotor" in case.find("skipped").get("message")
    assert root.get("failures") == "0"
    github = invoke(str(waived), env=ACTIONS)
    assert github.exit_code == 0
    notices = [line for line in github.stdout.splitlines() if line.startswith("::notice ")]
    assert len(notices) == 1 and "waived" in notices[0] and not any(
        line.startswith("::error") for line in github.stdout.splitlines())
    issues = validate_gitlab(invoke(str(waived), "-f", "gitlab").stdout)
    assert [issue["severity"] for issue in issues] == ["info"]


def test_an_expired_waiver_no_longer_applies(waived: Path) -> None:
    waived.write_text(waived.read_text().replace("2099-06-30", "2020-01-31"))
    result = invoke(str(waived))
    assert result.exit_code == 1
    assert "expired on 2020-01-31 and no longer applies" in result.stdout
    document = json.loads(invoke(str(waived), "-f", "json").stdout)
    low = next(p for p in document["points"] if p["point"] == "low-flow")
    assert "waived" not in low and low["waiver_expired"]["expires"] == "2020-01-31"
    errors = [line for line in invoke(str(waived), env=ACTIONS).stdout.splitlines() if line.startswith("::error ")]
    assert len(errors) == 1 and "expired on 2020-01-31" in errors[0]


@pytest.mark.slow
@pytest.mark.parametrize("waiver, why", [
    ("{point: rated, rule: creep, reason: r, expires: 2099-01-01}", "the point passes the gate"),
    ("{point: no-such, rule: creep, reason: r, expires: 2099-01-01}", "the spec has no point of that name"),
    ("{point: low-flow, rule: low-margin, reason: r, expires: 2099-01-01}", "the point fails by creep, not low-margin"),
    ("{point: low-flow, rule: creeps, reason: r, expires: 2099-01-01}", "there is no rule 'creeps'"),
])
def test_an_unused_waiver_is_a_warning_or_with_strict_waivers_an_error(waived: Path, waiver: str, why: str,
                                                                       junit_xsd: Path) -> None:
    waived.write_text(PROTOTYPE + "waivers:\n  - " + waiver + "\n  - {point: low-flow, rule: creep, reason: known, "
                      "expires: 2099-01-01}\n")
    line = 36  # the unused waiver's line (the prototype has 34 lines, then "waivers:")
    assert waived.read_text().splitlines()[line - 1].startswith("  - {point:")
    relaxed = invoke(str(waived))
    assert relaxed.exit_code == 0, relaxed.output
    assert f"warning: d/proto.yaml:{line}: unused waiver" in relaxed.stdout and why in relaxed.stdout
    strict = invoke(str(waived), "--strict-waivers")
    assert strict.exit_code == 1 and f"error: d/proto.yaml:{line}: unused waiver" in strict.stdout
    sarif = validate_sarif(invoke(str(waived), "-f", "sarif").stdout)
    unused = [r for r in sarif["runs"][0]["results"] if r["ruleId"] == "unused-waiver"]
    assert len(unused) == 1 and unused[0]["level"] == "warning"
    assert unused[0]["locations"][0]["physicalLocation"]["region"]["startLine"] == line
    document = json.loads(invoke(str(waived), "-f", "json", "--strict-waivers").stdout)
    assert document["exit_code"] == 1 and document["unused_waivers"][0]["level"] == "error"
    root = etree.fromstring(invoke(str(waived), "-f", "junit", "--strict-waivers").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    assert [f.get("type") for f in root.iter("failure")] == ["unused-waiver"]
    warnings = [line for line in invoke(str(waived), env=ACTIONS).stdout.splitlines() if line.startswith("::warning ")]
    assert any("unused waiver" in w for w in warnings)
    validate_gitlab(invoke(str(waived), "-f", "gitlab").stdout)


@pytest.mark.parametrize("entry, field, message", [
    ("{point: low-flow, rule: creep, expires: 2099-01-01}", "waivers[0].reason", "missing"),
    ("{point: low-flow, rule: creep, reason: r}", "waivers[0].expires", "missing"),
    ("{point: low-flow, rule: creep, reason: r, expires: 20990101}", "waivers[0].expires", "YYYY-MM-DD"),
    ("{point: low-flow, rule: creep, reason: r, expires: 2099-02-30}", "waivers[0].expires", "YYYY-MM-DD"),
    ("{point: low-flow, rule: creep, reason: '', expires: 2099-01-01}", "waivers[0].reason", ""),
])
def test_a_waiver_needs_its_reason_and_a_real_date(waived: Path, entry: str, field: str, message: str) -> None:
    waived.write_text(PROTOTYPE + "waivers:\n  - " + entry + "\n")
    result = invoke(str(waived))
    assert result.exit_code == 2
    assert f"d/proto.yaml:36: {field}" in result.stderr and message in result.stderr


def test_the_spec_schema_accepts_waivers() -> None:
    import jsonschema

    from hydrocreep.specfile.schema import spec_json_schema
    from hydrocreep.specfile.yaml_source import parse_yaml

    document = parse_yaml(PROTOTYPE + WAIVERS, "x.yaml")[0]
    schema = spec_json_schema()
    validator_class = jsonschema.validators.validator_for(schema)
    validator_class(schema, format_checker=validator_class.FORMAT_CHECKER).validate(document)
    document["waivers"][0]["expires"] = "2099-02-30"  # the format check is real
    with pytest.raises(jsonschema.ValidationError):
        validator_class(schema, format_checker=validator_class.FORMAT_CHECKER).validate(document)
    del document["waivers"][0]["reason"]
    document["waivers"][0]["expires"] = "2099-01-01"
    with pytest.raises(jsonschema.ValidationError):
        validator_class(schema).validate(document)


# -- 5. --exit-zero ----------------------------------------------------------------------------

def test_exit_zero_reports_but_never_fails(tmp_path: Path) -> None:
    result = invoke(str(CONFIGS / "prototype.yaml"), "--exit-zero")
    assert result.exit_code == 0 and "2 failed" in result.stdout and "FAIL" in result.stdout
    document = json.loads(invoke(str(CONFIGS / "prototype.yaml"), "--exit-zero", "-f", "json").stdout)
    assert document["exit_code"] == 0 and document["passed"] is False
    (tmp_path / "bad.yaml").write_text("name: [\n")
    assert invoke(str(tmp_path / "bad.yaml"), "--exit-zero").exit_code == 2  # an unreadable input is not a result


# -- 2. baseline, 3. markdown ------------------------------------------------------------------

@pytest.fixture
def baselined(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> tuple[Path, Path]:
    """d/proto.yaml (the prototype: low-flow creeps at margin 0.838, rated passes) and
    old.json, the report of judging it."""
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    spec = Path("d/proto.yaml")
    spec.write_text(PROTOTYPE)
    old = Path("old.json")
    result = invoke("d", "-f", "json", "-o", str(old))
    assert result.exit_code == 1 and old.exists()
    return spec, old


def margins(path: str) -> dict[str, float | None]:
    """Each point's margin from a plain judge --format json of ``path``."""
    return {p["point"]: p["margin"] for p in json.loads(invoke(path, "-f", "json").stdout)["points"]}


def point(document: dict, name: str) -> dict:
    return next(p for p in document["points"] if p["point"] == name)


def test_a_known_failure_no_worse_passes_against_the_baseline(baselined: tuple[Path, Path]) -> None:
    _spec, old = baselined
    result = invoke("d", "--baseline", str(old))
    assert result.exit_code == 0, result.output
    assert "against the baseline old.json (ratchet 0.001): 0 new failure(s), 0 worse, 0 fixed, 1 known" in result.stdout
    assert "1 passed, 0 failed, 1 known from the baseline" in result.stdout
    document = json.loads(invoke("d", "--baseline", str(old), "-f", "json").stdout)
    assert [(p["point"], p["baseline_state"], p["margin_change"]) for p in document["points"]] == [
        ("low-flow", "unchanged", 0.0), ("rated", "unchanged", 0.0)]
    assert document["passed"] is True and document["summary"]["known_failures"] == 1


@pytest.mark.slow
def test_a_worse_margin_fails_and_says_by_how_much(baselined: tuple[Path, Path]) -> None:
    spec, old = baselined
    spec.write_text(PROTOTYPE.replace("load_flow: 26 L/min", "load_flow: 25 L/min"))
    before = json.loads(old.read_text())
    now = margins("d")
    expected = (now["low-flow"] - point(before, "low-flow")["margin"]) / point(before, "low-flow")["margin"]
    assert expected < -1e-3  # a lower load flow, a lower margin (about -4 %)
    result = invoke("d", "--baseline", str(old), "-f", "json")
    assert result.exit_code == 1
    low = point(json.loads(result.stdout), "low-flow")
    # the same arithmetic on the two reports' margins: equal to round-off (1e-12 relative)
    assert low["baseline_state"] == "updated" and low["margin_change"] == pytest.approx(expected, rel=1e-12)
    # a ratchet wider than the fall accepts it
    assert invoke("d", "--baseline", str(old), "--ratchet", "0.5").exit_code == 0
    text = invoke("d", "--baseline", str(old)).stdout
    assert f"worse: BIT swash-plate-rotating prototype / low-flow (d/proto.yaml): margin {100 * expected:+.3g} %" in text


def test_new_failures_fixed_ones_and_absent_points(baselined: tuple[Path, Path]) -> None:
    spec, old = baselined
    # low-flow fixed, rated gone, a new creeping point
    spec.write_text(PROTOTYPE.replace("load_flow: 26 L/min", "load_flow: 40 L/min").replace(
        "  - {name: rated,    swash_angle: 45 deg, supply_pressure: 100 bar, load_flow: 40 L/min}",
        "  - {name: slow, swash_angle: 45 deg, supply_pressure: 10 MPa, load_flow: 20 L/min}"))
    result = invoke("d", "--baseline", str(old), "-f", "json")
    assert result.exit_code == 1
    document = json.loads(result.stdout)
    assert [(p["point"], p["baseline_state"], p["passed"]) for p in document["points"]] == [
        ("low-flow", "updated", True), ("slow", "new", False)]
    assert [p["point"] for p in document["baseline"]["fixed"]] == ["low-flow"]
    assert [p["point"] for p in document["baseline"]["absent"]] == ["rated"]
    sarif = validate_sarif(invoke("d", "--baseline", str(old), "-f", "sarif").stdout)
    states = {(r["ruleId"], r["baselineState"]) for r in sarif["runs"][0]["results"]}
    assert states == {("creep", "new"), ("creep", "absent")}
    assert sarif["runs"][0]["invocations"][0]["exitCode"] == 1
    markdown = invoke("d", "--baseline", str(old), "-f", "markdown").stdout
    assert "## hydrocreep judge against the baseline: failed" in markdown
    assert "| BIT swash-plate-rotating prototype | slow | new | – |" in markdown and "❌ fails |" in markdown
    # the baseline's and the run's margins, as the JSON reports give them, to the table's 3 digits
    before = {p["point"]: p["margin"] for p in json.loads(old.read_text())["points"]}
    now = {p["point"]: p["margin"] for p in document["points"]}
    assert (f"| BIT swash-plate-rotating prototype | low-flow | updated | {before['low-flow']:.3g} | "
            f"{now['low-flow']:.3g} |") in markdown
    assert f"| BIT swash-plate-rotating prototype | rated | absent | {before['rated']:.3g} |" in markdown


def test_markdown_without_a_baseline_is_the_full_table() -> None:
    result = invoke(str(CONFIGS / "prototype.yaml"), "-f", "markdown")
    assert result.exit_code == 1
    assert result.stdout.startswith("## hydrocreep judge: failed")
    assert result.stdout.count("| BIT swash-plate-rotating prototype |") == 2 and "### Not checked" in result.stdout


@pytest.mark.parametrize("content, message", [
    ('{"tool": "hydrocreep",\n "points": [\n', "old.json:3: not JSON"),
    ('{"tool": "other", "points": []}', "not a judge --format json report of hydrocreep"),
    ('{"tool": "hydrocreep", "command": "judge", "schema_version": 1, "points": [{"file": "d/proto.yaml"}]}',
     "points[0] lacks a valid 'design'"),
    (('{"tool": "hydrocreep", "command": "judge", "schema_version": 1, "points": [{"file": "f", "design": "d", '
      '"point": "p", "verdict": "stable", "fidelity": "linear", "passed": "false", "margin": 1}]}'),
     "points[0] lacks a valid 'passed'"),
    (('{"tool": "hydrocreep", "command": "judge", "schema_version": 1, "points": [{"file": "f", "design": "d", '
      '"point": "p", "verdict": "wobbles", "fidelity": "linear", "passed": false, "margin": 1}]}'),
     "points[0] lacks a valid 'verdict'"),
])
def test_a_baseline_that_is_not_a_report_is_refused(baselined: tuple[Path, Path], content: str, message: str) -> None:
    _, old = baselined
    old.write_text(content)
    result = invoke("d", "--baseline", str(old))
    assert result.exit_code == 2 and message in result.stderr and "Traceback" not in result.output


def test_the_baseline_is_not_overwritten_by_the_report(baselined: tuple[Path, Path]) -> None:
    _, old = baselined
    before = old.read_text()
    result = invoke("d", "--baseline", str(old), "-f", "json", "-o", str(old))
    assert result.exit_code == 2 and old.read_text() == before


# -- 4. project config -------------------------------------------------------------------------

@pytest.fixture
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A repository: .git, pyproject.toml, designs/proto.yaml and designs/base/x.yaml (invalid)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / ".git").mkdir()
    (tmp_path / "designs" / "base").mkdir(parents=True)
    (tmp_path / "designs" / "proto.yaml").write_text(PROTOTYPE)
    (tmp_path / "designs" / "base" / "x.yaml").write_text("name: [\n")
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "designs"\n\n[tool.hydrocreep]\nmin-margin = 1.5\n'
                                             'exclude = ["base/**"]\n')
    return tmp_path


@pytest.mark.slow
def test_the_nearest_pyproject_sets_the_defaults_and_the_command_line_wins(project: Path,
                                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    result = invoke("designs")
    # min-margin 1.5: rated (margin 1.29) fails too; base/x.yaml is excluded, so no exit 2
    assert result.exit_code == 1, result.output
    assert "0 passed, 2 failed" in result.stdout
    assert "config: pyproject.toml [tool.hydrocreep]" in result.stderr
    assert "note: skipped designs/base/x.yaml (--exclude)" in result.stderr
    assert "1 passed, 1 failed" in invoke("designs", "--min-margin", "1.1").stdout
    assert invoke("designs", "--exclude", "nothing").exit_code == 2  # the command line's exclude replaces it
    document = json.loads(invoke("designs", "-f", "json").stdout)
    assert document["config"] == "pyproject.toml" and point(document, "rated")["min_margin"] == 1.5
    plain = invoke("designs", "--no-config")
    assert plain.exit_code == 2 and "config:" not in plain.stderr
    # from the folder below, the same config is found, and shown with the path to it
    monkeypatch.chdir(project / "designs")
    below = invoke(".")
    assert below.exit_code == 1 and "config: ../pyproject.toml [tool.hydrocreep]" in below.stderr


def test_hydrocreep_toml_and_config_option(project: Path) -> None:
    (project / "designs" / "hydrocreep.toml").write_text('min-margin = 1.0\nexclude = ["base/*"]\nbaseline = "old.json"\n')
    assert invoke("designs", "--no-config", "--exclude", "base/*", "-f", "json", "-o",
                  "designs/old.json").exit_code == 1
    result = invoke("designs")  # the nearer hydrocreep.toml, whose baseline knows the creeping point
    assert result.exit_code == 0, result.output
    assert "config: designs/hydrocreep.toml" in result.stderr and "against the baseline designs/old.json" in result.stdout
    named = invoke("designs", "--config", "pyproject.toml")
    assert named.exit_code == 1 and "config: pyproject.toml [tool.hydrocreep]" in named.stderr
    both = invoke("designs", "--config", "pyproject.toml", "--no-config")
    assert both.exit_code == 2 and "exclude each other" in both.stderr


@pytest.mark.parametrize("table, message", [
    ("min-margn = 1.5\n", ("pyproject.toml:5: tool.hydrocreep.min-margn: unknown key 'min-margn'; did you mean "
                           "'min-margin'?")),
    ("min-margin = -1\n", "pyproject.toml:5: tool.hydrocreep.min-margin: expected a number above 0, not -1"),
    ("fidelity = 'exact'\n", "pyproject.toml:5: tool.hydrocreep.fidelity: expected one of linear, nonlinear, piston"),
    ("exclude = 'base'\n", "pyproject.toml:5: tool.hydrocreep.exclude: expected a list of globs"),
    ("max-creep-probability = 2\n", ("pyproject.toml:5: tool.hydrocreep.max-creep-probability: expected a number from "
                                     "0 to 1")),
    ("min-margin = 1.5\nmin-margin = 2\n", "pyproject.toml:6: not valid TOML"),
    ("[tool.hydrocreep.gate]\nx = 1\n", "pyproject.toml:5: tool.hydrocreep.gate: unknown key 'gate'"),
])
def test_a_config_mistake_is_located(project: Path, table: str, message: str) -> None:
    (project / "pyproject.toml").write_text('[project]\nname = "designs"\n\n[tool.hydrocreep]\n' + table)
    result = invoke("designs")
    assert result.exit_code == 2 and message in result.stderr, result.output
    assert "Traceback" not in result.output


def test_the_search_stops_at_the_repository_top(project: Path) -> None:
    inner = project / "inner"
    (inner / ".git").mkdir(parents=True)
    (inner / "proto.yaml").write_text(PROTOTYPE)
    result = invoke(str(inner))
    assert result.exit_code == 1 and "config:" not in result.stderr  # the outer pyproject is another repository's


# -- 7. pre-commit -----------------------------------------------------------------------------

def _git(folder: Path, *arguments: str) -> str:
    import subprocess

    completed = subprocess.run(["git", *arguments], cwd=folder, capture_output=True, text=True, timeout=60,
                               env={"GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.org", "GIT_COMMITTER_NAME": "t",
                                    "GIT_COMMITTER_EMAIL": "t@example.org", "HOME": str(folder),
                                    "PATH": __import__("os").environ["PATH"]}, check=False)
    assert completed.returncode == 0, completed.stderr
    return completed.stdout


@pytest.mark.slow
def test_pre_commit_judges_the_specs_that_extend_a_staged_base(tmp_path: Path) -> None:
    """A real pre-commit run in a scratch repository, with the hook exactly as shipped in
    .pre-commit-hooks.yaml but as a ``repo: local`` hook of language ``system`` (the shipped
    ``language: python`` would install hydrocreep from the network; this runs the installed
    one): staging only a partial base must judge the variant that extends it."""
    import os
    import shutil
    import subprocess
    import sys

    import yaml

    if shutil.which("git") is None:
        pytest.skip("the pre-commit run needs git, which is not installed")
    hook = yaml.safe_load((REPO / ".pre-commit-hooks.yaml").read_text())[0]
    repository = tmp_path / "designs-repo"
    (repository / "designs" / "base").mkdir(parents=True)
    base = repository / "designs" / "base" / "machine.yaml"
    base.write_text("partial: true\n" + PROTOTYPE.split("operating_points:")[0] + "gate:\n  min_margin: 1.1\n")
    (repository / "designs" / "fast.yaml").write_text(
        "extends: base/machine.yaml\nname: fast\noperating_points:\n"
        "  - {name: rated, swash_angle: 45 deg, supply_pressure: 100 bar, load_flow: 40 L/min}\n")
    local = {"id": hook["id"], "name": hook["name"], "entry": hook["entry"], "language": "system",
             "types": hook["types"], "files": hook["files"], "require_serial": hook["require_serial"]}
    (repository / ".pre-commit-config.yaml").write_text(yaml.safe_dump({"repos": [{"repo": "local", "hooks": [local]}]}))
    _git(repository, "init", "-q")
    _git(repository, "add", ".")
    _git(repository, "commit", "-q", "-m", "designs")
    env = {**os.environ, "PRE_COMMIT_HOME": str(tmp_path / "pre-commit-home"), "HOME": str(tmp_path),
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}", "NO_COLOR": "1"}
    env.pop("GITHUB_ACTIONS", None)

    def run_hook() -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-m", "pre_commit", "run", "--verbose", "--color", "never"], cwd=repository,
                              capture_output=True, text=True, timeout=300, env=env, check=False)

    # a harmless change to the base: the hook judges fast.yaml through it, and passes
    base.write_text(base.read_text() + "# reviewed\n")
    _git(repository, "add", "designs/base/machine.yaml")
    passed = run_hook()
    assert passed.returncode == 0, passed.stdout + passed.stderr
    assert "1 design(s), 1 point(s): 1 passed" in passed.stdout
    # a static friction the supply cannot overcome, staged in the base alone: fast.yaml fails
    base.write_text(base.read_text().replace("static_friction_torque: 30.1 N*m", "static_friction_torque: 60 N*m"))
    _git(repository, "add", "designs/base/machine.yaml")
    failed = run_hook()
    assert failed.returncode == 1, failed.stdout + failed.stderr
    assert "fast" in failed.stdout and "no-breakaway" in failed.stdout and "0 passed, 1 failed" in failed.stdout


def test_the_docs_pin_no_tag_that_does_not_exist() -> None:
    """The pre-commit snippet of the CI page (docs/ci.md, once the README's) and the hook's own
    file pin a tag of this repository or say <commit>; so does the README, where it pins one."""
    import re
    import subprocess

    from conftest import missing_history

    reason = missing_history()
    if reason is not None:
        pytest.skip(f"no tags to check: {reason}")
    tags = set(subprocess.run(["git", "tag", "-l"], cwd=REPO, capture_output=True, text=True, check=True).stdout.split())
    for path in (REPO / "README.md", REPO / "docs" / "ci.md", REPO / ".pre-commit-hooks.yaml"):
        revs = re.findall(r"^\W*rev:\s*(\S+)", path.read_text(), re.MULTILINE)
        assert revs or path.name == "README.md", path
        for rev in revs:
            assert rev in tags or rev == "<commit>", f"rev: {rev} is neither a tag of this repository nor <commit>"


# -- 9. SARIF help and invocations -------------------------------------------------------------

def github_anchor(heading: str) -> str:
    """GitHub's anchor of a Markdown heading: lower case, punctuation but '-' dropped, spaces as '-'."""
    import re

    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_sarif_rules_have_help_at_the_documented_sections_and_an_invocation() -> None:
    """Each rule's help names a section that exists: the README's sections are pages of the
    documentation site now (docs/*.md), whose anchors mkdocs makes as GitHub does."""
    import re

    from hydrocreep.report.sarif import RULE_HELP

    headings = {(page.name, match.group(1)): github_anchor(match.group(1))
                for page in sorted((REPO / "docs").glob("*.md"))
                for match in re.finditer(r"^#{1,4} (.+)$", page.read_text(encoding="utf-8"), re.MULTILINE)}
    document = validate_sarif(invoke(str(CONFIGS / "light-rotor.yaml"), "-f", "sarif", "--fidelity", "linear").stdout)
    run = document["runs"][0]
    for rule in run["tool"]["driver"]["rules"]:
        page, title, anchor = RULE_HELP[rule["id"]]
        assert headings.get((page, title)) == anchor, (page, title, anchor)   # the section is on that page
        assert f"docs/{page}" in rule["help"]["text"] and title in rule["help"]["text"]
        assert f"#{anchor}" in rule["help"]["markdown"]
    invocation = run["invocations"][0]
    assert invocation["exitCode"] == 1 and invocation["executionSuccessful"] is True
    texts = [n["message"]["text"] for n in invocation["toolExecutionNotifications"]]
    assert any("cavitation" in t for t in texts) and any(t.startswith("not checked: fidelities not run") for t in texts)


def test_sarif_and_gitlab_messages_escape_control_and_bidi_characters(tmp_path: Path,
                                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("x.yaml").write_text(PROTOTYPE.replace("name: low-flow,", 'name: "evil\\u202e\\x1b[31m",'))
    sarif = validate_sarif(invoke("x.yaml", "-f", "sarif").stdout)
    message = next(r for r in sarif["runs"][0]["results"] if r["ruleId"] == "creep")["message"]["text"]
    assert "evil\\u202e\\x1b[31m" in message and "\u202e" not in message and "\x1b" not in message
    issues = validate_gitlab(invoke("x.yaml", "-f", "gitlab").stdout)
    assert "evil\\u202e\\x1b[31m" in issues[0]["description"] and "\u202e" not in issues[0]["description"]


# -- 10. what was not checked ------------------------------------------------------------------

@pytest.mark.slow
def test_every_report_says_what_was_not_checked(waived: Path) -> None:
    Path("d/base.yaml").write_text("partial: true\n" + PROTOTYPE)
    document = json.loads(invoke("d", "-f", "json", "--fidelity", "linear").stdout)
    sentences = document["not_checked"]
    assert any(s.startswith("fidelities not run: the nonlinear start-up") and "piston" in s for s in sentences)
    assert any(s.startswith("waived: 1 failing point(s) not gated: BIT swash-plate-rotating prototype / low-flow")
               for s in sentences)
    assert any(s.startswith("skipped: 1 file(s) or folder(s): d/base.yaml (partial: true") for s in sentences)
    text = invoke("d")
    assert "note: waived: 1 failing point(s) not gated" in text.stderr
    assert "### Not checked" in invoke("d", "-f", "markdown").stdout
    nonlinear = json.loads(invoke("d", "-f", "json", "--fidelity", "nonlinear").stdout)["not_checked"]
    assert any(s.startswith("fidelities not run: the discrete-piston model") for s in nonlinear)
    tolerances = json.loads(invoke(str(CONFIGS / "prototype-tolerances.yaml"), "-f", "json").stdout)["not_checked"]
    assert not any("spread of the units" in s or "gate not set" in s for s in tolerances)


@pytest.mark.slow
def test_a_base_waiver_unused_by_two_variants_keeps_identities_unique(variants: Path, junit_xsd: Path) -> None:
    # the base waives its rated point, which passes in every variant: unused in each of them
    (variants / "broken.yaml").unlink()
    base = variants / "base" / "machine.yaml"
    base.write_text(base.read_text() + "waivers:\n  - {point: rated, rule: low-margin, reason: r, expires: 2099-01-01}\n")
    root = etree.fromstring(invoke(str(variants), "-f", "junit", "--strict-waivers").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    identities = [(case.getparent().get("name"), case.get("classname"), case.get("name")) for case in root.iter("testcase")]
    assert len(identities) == 9 and len(set(identities)) == 9  # 3 variants x (2 points + 1 unused waiver)
    issues = validate_gitlab(invoke(str(variants), "-f", "gitlab").stdout)  # fingerprints unique
    assert sum(issue["check_name"] == "unused-waiver" for issue in issues) == 3
    text = invoke(str(variants)).stdout
    assert text.count("warning: designs/base/machine.yaml:37: unused waiver of low-margin") == 3


def test_the_step_summary_shows_waived_points(waived: Path, tmp_path: Path) -> None:
    summary = tmp_path / "summary.md"
    result = invoke(str(waived), env={"GITHUB_ACTIONS": "true", "GITHUB_STEP_SUMMARY": str(summary)})
    assert result.exit_code == 0
    written = summary.read_text()
    assert written.startswith("## hydrocreep judge: passed") and "1 passed, 0 failed, 1 waived" in written
    assert "| ⚠️ waived |" in written and "### Waived" in written and "### Not checked" in written


def test_dependents_follow_a_chain_of_extends_and_need_a_root(variants: Path) -> None:
    (variants / "broken.yaml").unlink()
    (variants / "sub").mkdir()
    # a chain: sub/deep.yaml -> heavy.yaml -> base/machine.yaml; light and same extend the base directly
    (variants / "sub" / "deep.yaml").write_text("extends: ../heavy.yaml\nname: deep\n")
    document = json.loads(invoke(str(variants / "base" / "machine.yaml"), "--extends-root", str(variants),
                                 "--dependents", "-f", "json").stdout)
    assert sorted({p["file"] for p in document["points"]}) == [
        "designs/heavy.yaml", "designs/light.yaml", "designs/same.yaml", "designs/sub/deep.yaml"]
    only_heavy = json.loads(invoke(str(variants / "heavy.yaml"), "--extends-root", str(variants), "--dependents",
                                   "-f", "json").stdout)
    assert sorted({p["file"] for p in only_heavy["points"]}) == ["designs/heavy.yaml", "designs/sub/deep.yaml"]
    result = invoke(str(variants / "heavy.yaml"), "--dependents")
    assert result.exit_code == 2 and "--dependents searches the specs under --extends-root" in result.stderr


def test_junit_suites_say_what_was_not_checked(waived: Path, junit_xsd: Path) -> None:
    root = etree.fromstring(invoke(str(waived), "-f", "junit").stdout.encode())
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(root)
    suite = next(root.iter("testsuite"))
    text = suite.find("system-out").text
    assert "not checked: fidelities not run" in text and "not checked: waived: 1 failing point(s)" in text

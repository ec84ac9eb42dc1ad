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

from conftest import CONFIGS, REPO
from hydrocreep.cli import app

runner = CliRunner()
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()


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

    result = invoke(str(hostile), env=ACTIONS)  # github, the default under Actions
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
    assert "(-22.2 %25)" in message and "; to pass: lower" in message


@pytest.mark.parametrize("output_format", ["text", "json", "sarif", "junit", "gitlab"])
def test_other_formats_under_actions_start_no_command(hostile: Path, output_format: str) -> None:
    result = invoke(str(hostile), "-f", output_format, env=ACTIONS)
    assert result.exit_code == 1, result.output
    assert command_lines(result.stdout) == [] and command_lines(result.stderr) == []


def test_actions_notes_groups_and_the_limit_of_ten(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    # 12 creeping points in one file, and the prototype's two cavitation notes in another
    points = "\n".join(f"  - {{name: p{k}, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: {20 + k / 10} L/min}}"
                       for k in range(12))
    many = PROTOTYPE.split("operating_points:")[0] + "operating_points:\n" + points + "\n"
    Path("d").mkdir()
    Path("d/many.yaml").write_text(many)
    Path("d/prototype.yaml").write_text(PROTOTYPE)
    result = invoke("d", env=ACTIONS)
    lines = result.stdout.splitlines()
    errors = [line for line in lines if line.startswith("::error ")]
    assert len(errors) == 13  # 12 + the prototype's low-flow
    assert [line for line in lines if line.startswith("::group::")] == ["::group::d/many.yaml", "::group::d/prototype.yaml"]
    assert lines.count("::endgroup::") == 2
    warnings = [line for line in lines if line.startswith("::warning ")]
    assert sum("cavitation" in line for line in warnings) >= 2  # the prototype's two points at least
    assert any(line.startswith("::notice ") and "13 errors" in line and "only 10" in line for line in lines)

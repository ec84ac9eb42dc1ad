"""``hydrocreep verify``: the shipped verification suite passes on this code, fails when a closed
form is mutated, and its reports are what their consumers accept (the output schema, JUnit's
XSD); the verification manual lists every case."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from test_consumers import validate_junit
from typer.testing import CliRunner

from conftest import CONFIGS, REPO
from hydrocreep.cli.app import app
from hydrocreep.verification import Case, Check, Tolerance, run_case
from hydrocreep.verification.cases import CASES, _z0_mpmath

runner = CliRunner()
FAST = ["critical-line", "margin-linear", "ramp-down-time"]


def _verify(*arguments: str) -> tuple[int, str]:
    result = runner.invoke(app, ["verify", *arguments])
    return result.exit_code, result.stdout


def _fast(*arguments: str) -> tuple[int, str]:
    return _verify(*[part for name in FAST for part in ("--case", name)], *arguments)


@pytest.mark.parametrize("case", [pytest.param(c, marks=pytest.mark.slow) if c.name == "paper-rig" else c
                                  for c in CASES], ids=[c.name for c in CASES])
def test_every_case_passes_on_this_code(case: Case) -> None:
    result = run_case(case)
    assert result.passed, (result.error, [(c, w) for c, w in zip(result.checks, result.within) if not w])


def test_the_independent_critical_line_meets_the_values_derived_by_hand() -> None:
    """docs/model.md, section 6, gives Z0(0.1) and Z0(0.5) to 11 digits: the case's mpmath root is
    not merely the code's value echoed."""
    assert _z0_mpmath(0.1) == pytest.approx(0.68021760389, abs=1e-11)
    assert _z0_mpmath(0.5) == pytest.approx(0.08206310459, abs=1e-11)


def test_a_mutated_constant_of_a_closed_form_fails_a_case(monkeypatch: pytest.MonkeyPatch) -> None:
    """2 pi of Eq. 15-17 (hydrocreep.model.dynamics) written 6.3: the margin no longer meets
    the case's independent Z/Z0, the case fails and the command exits 1."""
    import hydrocreep.model.dynamics as dynamics

    assert run_case(next(c for c in CASES if c.name == "margin-linear")).passed
    monkeypatch.setattr(dynamics, "TWO_PI", 6.3)
    result = run_case(next(c for c in CASES if c.name == "margin-linear"))
    assert not result.passed and not any(result.within)
    code, text = _verify("--case", "margin-linear")
    assert code == 1
    assert "FAIL" in text and text.rstrip().endswith("1 case(s): 0 passed, 1 failed: margin-linear")


def test_a_case_that_cannot_run_fails_with_its_message() -> None:
    def broken() -> list[Check]:
        raise ValueError("no root in the bracket")

    result = run_case(Case("broken", "nothing", "none", Tolerance(), broken))
    assert not result.passed and result.error == "ValueError: no root in the bracket"
    assert not run_case(Case("empty", "nothing", "none", Tolerance(), list)).passed  # no check is no pass


def test_the_table_names_case_source_expected_got_tolerance_result() -> None:
    code, text = _fast()
    assert code == 0
    header = next(line for line in text.splitlines() if "case" in line and "source" in line)
    assert [word for word in ("case", "source", "expected", "got", "tolerance", "result") if word in header] == [
        "case", "source", "expected", "got", "tolerance", "result"]
    assert "critical-line: Z0(zeta=0.005)" in text and "mpmath" in text
    assert text.rstrip().endswith("3 case(s): 3 passed, 0 failed")


def test_json_is_valid_against_the_output_schema(monkeypatch: pytest.MonkeyPatch) -> None:
    from hydrocreep.report.envelope import output_schema

    schema = output_schema()
    validator = jsonschema.Draft202012Validator(schema)
    code, text = _fast("--format", "json")
    document = json.loads(text)
    validator.validate(document)
    assert code == 0 and document["command"] == "verify" and document["passed"] is True
    assert [case["name"] for case in document["cases"]] == FAST
    first = document["cases"][0]["checks"][0]
    assert first["label"] == "Z0(zeta=0.005)" and first["relative_tolerance"] == 1e-12 and first["passed"]
    import hydrocreep.model.dynamics as dynamics

    monkeypatch.setattr(dynamics, "TWO_PI", 6.3)
    code, text = _fast("--format", "json")
    document = json.loads(text)
    validator.validate(document)
    assert code == 1 and document["exit_code"] == 1 and document["passed"] is False
    assert {case["name"] for case in document["cases"] if not case["passed"]} == {"margin-linear"}


def test_junit_is_valid_against_the_xsd(monkeypatch: pytest.MonkeyPatch, junit_xsd: Path) -> None:
    code, text = _fast("--format", "junit")
    root = validate_junit(text, junit_xsd)
    assert code == 0 and root.get("tests") == "3" and root.get("failures") == "0"
    assert [case.get("name") for case in root.iter("testcase")] == FAST
    import hydrocreep.model.dynamics as dynamics

    monkeypatch.setattr(dynamics, "TWO_PI", 6.3)
    code, text = _fast("--format", "junit")
    root = validate_junit(text, junit_xsd)
    assert code == 1 and root.get("failures") == "1"
    (failure,) = root.iter("failure")
    assert "Z/Z0 at 26 L/min" in (failure.get("message") or "")


def test_list_shows_every_case_and_runs_none() -> None:
    result = runner.invoke(app, ["verify", "--list"], env={"COLUMNS": "250"})
    assert result.exit_code == 0
    for case in CASES:
        assert case.name in result.stdout
    assert "pass" not in result.stdout


def test_an_unknown_case_is_a_usage_error() -> None:
    result = runner.invoke(app, ["verify", "--case", "no-such-case"])
    assert result.exit_code == 2
    assert "no verification case 'no-such-case'" in result.stderr and "critical-line" in result.stderr


def test_the_manual_is_generated_from_the_cases() -> None:
    from hydrocreep.report.verification import manual_markdown

    page = (REPO / "docs" / "verification.md").read_text(encoding="utf-8")
    assert page == manual_markdown()
    for case in CASES:
        assert f"## `{case.name}`" in page and case.source.replace("|", "\\|") in page


def test_the_shipped_paper_rig_is_configs_paper_rig() -> None:
    """The case judges the package's copy (the suite runs on an installed package, without the
    repository's configs/): it is the same file."""
    shipped = Path(__file__).resolve().parent.parent / "hydrocreep" / "verification" / "paper-rig.yaml"
    assert shipped.read_bytes() == (CONFIGS / "paper-rig.yaml").read_bytes()

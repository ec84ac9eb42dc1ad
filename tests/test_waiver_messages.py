"""A waiver of a rule that is no failure of a point says what the rule is: not waivable
(``invalid-spec``, ``not-checked``), or a note or ``unused-waiver``, whose severity is set instead;
never that there is no such rule, which ``--ignore`` and the reports name."""

from __future__ import annotations

from pathlib import Path

import pytest
from test_waiver_rules import PROTOTYPE
from typer.testing import CliRunner

from hydrocreep.cli.app import app

runner = CliRunner()


@pytest.mark.parametrize("rule, message", [
    ("invalid-spec", "invalid-spec is not waivable"),
    ("not-checked", "not-checked is not waivable"),
    ("cavitation", "cavitation is no rule a point breaks"),
    ("unused-waiver", "unused-waiver is no rule a point breaks"),
    ("creeps", "there is no rule 'creeps'"),
])
def test_a_waiver_of_a_rule_no_point_breaks_says_what_the_rule_is(tmp_path: Path, rule: str, message: str) -> None:
    spec = tmp_path / "w.yaml"
    spec.write_text(PROTOTYPE + "waivers:\n  - {point: low-flow, rule: " + rule
                    + ", reason: x, owner: A. Chen, expires: 2099-12-31}\n")
    result = runner.invoke(app, ["judge", str(spec), "--fidelity", "linear"], env={"COLUMNS": "400"})
    assert result.exit_code == 1, result.output       # low-flow's creep is not waived
    line = next(line for line in result.output.splitlines() if "unused waiver of" in line)
    assert message in line, line
    if rule != "creeps":
        assert "there is no rule" not in line

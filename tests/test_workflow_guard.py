"""``--format github`` is read by the Actions runner wherever it is asked for: in a container
step (``docker run``, whose environment has no ``GITHUB_ACTIONS``) as in a plain step. So its
output is guarded as under Actions: no line of it the runner would execute, but our own
commands, however the terminal's width wraps the text between them.

The runner's rule is restated in tests/test_injection.py from its documentation (a line is a
command when, trimmed of .NET white space, it starts with ``::``; or it holds ``##[``)."""

from __future__ import annotations

import json
from pathlib import Path

from test_injection import OUR_COMMAND, PROTOTYPE, runner_commands
from typer.testing import CliRunner

from hydrocreep.cli.app import app

runner = CliRunner()

#: A waiver reason of words that each start with a no-break space and a command: the text wraps
#: at the ASCII spaces between them, so that each wrapped line starts with one.
REASON = " ".join(["\u00a0::notice::pwned"] * 60)


def test_format_github_outside_actions_starts_no_command_of_a_spec(tmp_path: Path) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text(PROTOTYPE + "waivers:\n  - {point: low-flow, rule: creep, reason: " + json.dumps(REASON)
                    + ", owner: A. Chen, expires: 2099-12-31}\n")
    for columns in ("60", "80", "123"):
        result = runner.invoke(app, ["judge", str(spec), "--fidelity", "linear", "-f", "github"],
                               env={"GITHUB_ACTIONS": None, "GITHUB_STEP_SUMMARY": None, "COLUMNS": columns})
        assert result.exit_code == 0, result.output          # low-flow's creep is waived
        commands = runner_commands(result.stdout) + runner_commands(result.stderr)
        assert commands and all(OUR_COMMAND.fullmatch(line) for line in commands), commands
        assert "\\::notice::pwned" in result.stdout           # the reason still shown, escaped

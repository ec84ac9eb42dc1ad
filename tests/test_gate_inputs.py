"""What the gate reads besides the specs: the project config and the baseline.

Each test goes through the command line (or the API the command line calls) with files written
in a scratch folder: configs that TOML writes in any of its forms, configs outside the project,
baselines that are not what they claim, baselines judged from another folder or at another
fidelity. The reference of every comparison is the arithmetic on two reports' numbers, or a
count made by hand from the prototype (configs/prototype.yaml: low-flow creeps at margin
0.838, rated passes at 1.29, at linear fidelity)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()


def invoke(*arguments: str, env: dict[str, str] | None = None):
    return runner.invoke(app, ["judge", *arguments], env=env)


def point(document: dict, name: str) -> dict:
    return next(p for p in document["points"] if p["point"] == name)


@pytest.fixture
def repository(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A repository (.git) holding designs/proto.yaml, the prototype."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / ".git").mkdir()
    (tmp_path / "designs").mkdir()
    (tmp_path / "designs" / "proto.yaml").write_text(PROTOTYPE)
    return tmp_path


# -- 9. the [tool.hydrocreep] table in every form TOML allows ----------------------------------

@pytest.mark.parametrize("table", [
    '[tool]\nhydrocreep = {min-margin = 1.5, fidelity = "linear"}\n',   # an inline table
    "[tool]\nhydrocreep.min-margin = 1.5\n",                           # dotted keys under [tool]
    '[tool . "hydrocreep"]\nmin-margin = 1.5\n',                       # a quoted, spaced header
    'tool.hydrocreep.min-margin = 1.5\n[project]\nname = "designs"\n',  # dotted keys at the top
])
def test_the_table_is_found_however_toml_writes_it(repository: Path, table: str) -> None:
    (repository / "pyproject.toml").write_text(table if table.startswith("tool.") else
                                               '[project]\nname = "designs"\n' + table)
    result = invoke("designs")
    # min-margin 1.5: the rated point (margin 1.29) fails as well as low-flow (0.838)
    assert result.exit_code == 1, result.output
    assert "0 passed, 2 failed" in result.stdout
    assert "config: pyproject.toml [tool.hydrocreep]" in result.stderr


@pytest.mark.parametrize("table, message", [
    ("[tool]\nhydrocreep = {min-margn = 1.5}\n",
     "pyproject.toml:3: tool.hydrocreep.min-margn: unknown key 'min-margn'; did you mean 'min-margin'?"),
    ("[tool]\nhydrocreep.min-margin = -1\n",
     "pyproject.toml:3: tool.hydrocreep.min-margin: expected a number above 0, not -1"),
    ("[tool]\n\nhydrocreep . 'fidelity' = 'exact'\n",
     "pyproject.toml:4: tool.hydrocreep.fidelity: expected one of linear, nonlinear, piston"),
    ("[tool]\nhydrocreep = 5\n", "pyproject.toml:3: tool.hydrocreep: expected a table, not 5"),
])
def test_a_mistake_in_any_form_is_located(repository: Path, table: str, message: str) -> None:
    (repository / "pyproject.toml").write_text('[project]\n' + table)
    for arguments in (("designs",), ("designs", "--config", "pyproject.toml")):
        result = invoke(*arguments)
        assert result.exit_code == 2 and message in result.stderr, result.output
        assert "internal error" not in result.output and "Traceback" not in result.output


def test_a_named_config_whose_tool_is_no_table_is_located(repository: Path) -> None:
    (repository / "pyproject.toml").write_text('name = "x"\n\n\ntool = 5\n')
    # found by the search it is no config (no [tool.hydrocreep]); named, it is a mistake
    assert invoke("designs").exit_code == 1
    result = invoke("designs", "--config", "pyproject.toml")
    assert result.exit_code == 2 and "pyproject.toml:4: tool: expected a table, not 5" in result.stderr, result.output
    assert "internal error" not in result.output


# -- 8. only regular files, read with a bound --------------------------------------------------

def _judge_in_a_process(folder: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    """``hydrocreep judge`` in its own process: a read that blocks (a FIFO with no writer) ends
    the test at the timeout (120 s, far above the second the run takes) instead of hanging it."""
    return subprocess.run([sys.executable, "-m", "hydrocreep", "judge", *arguments], cwd=folder, capture_output=True,
                          text=True, timeout=120, check=False)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero on this system")
@pytest.mark.parametrize("option", ["--baseline", "--config"])
def test_a_device_is_refused_not_read(repository: Path, option: str) -> None:
    result = invoke("designs", option, "/dev/zero")  # endless: read whole, it fills the memory
    assert result.exit_code == 2, result.output
    assert "/dev/zero: is not a regular file" in result.stderr and "Traceback" not in result.output


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
@pytest.mark.parametrize("config", [None, 'baseline = "pipe.json"\n'])
def test_a_fifo_is_refused_not_waited_for(repository: Path, config: str | None) -> None:
    os.mkfifo(repository / "pipe.json")
    if config is None:
        result = _judge_in_a_process(repository, "designs", "--baseline", "pipe.json")
    else:  # the project config names the FIFO as its baseline
        (repository / "hydrocreep.toml").write_text(config)
        result = _judge_in_a_process(repository, "designs")
    assert result.returncode == 2, result.stderr
    assert "pipe.json: is not a regular file" in result.stderr
    os.mkfifo(repository / "pipe.toml")
    named = _judge_in_a_process(repository, "designs", "--config", "pipe.toml")
    assert named.returncode == 2 and "pipe.toml: is not a regular file" in named.stderr


# -- 3. the config search stays inside the project ---------------------------------------------

#: the prototype's rated point alone (stable, margin 1.29), gated by the spec at 1.5: it fails
RATED_AT_1_5 = PROTOTYPE.replace("min_margin: 1.1", "min_margin: 1.5").replace(
    "  - {name: low-flow, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: 26 L/min}\n", "")


@pytest.mark.parametrize("table", [
    "min-margin = 0.5\n",                # would pass the rated point (1.29 >= 0.5)
    'exclude = ["rated.yaml"]\n',        # would leave the failing file out
    'extends-root = "/"\n',              # would let the spec extend a file outside the export
])
def test_a_config_above_an_export_without_git_is_not_read(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                         table: str) -> None:
    # a `git archive` export (no .git) unpacked in a home folder whose pyproject has a table
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pyproject.toml").write_text("[tool.hydrocreep]\n" + table)
    export = tmp_path / "export"
    export.mkdir()
    (tmp_path / "outside.yaml").write_text("partial: true\n" + RATED_AT_1_5)
    (export / "rated.yaml").write_text(RATED_AT_1_5)
    (export / "variant.yaml").write_text("extends: ../outside.yaml\nname: variant\n")
    result = invoke("export")
    assert "config:" not in result.stderr, result.stderr
    # rated fails its own gate 1.5; the variant may not extend a file above the folder judged
    assert result.exit_code == 2 and "1 failed" in result.stdout, result.output
    assert "export/variant.yaml" in result.stderr and "extends" in result.stderr
    # a config in the folder judged is the export's own, and is read
    (export / "hydrocreep.toml").write_text("min-margin = 0.5\nexclude = [\"variant.yaml\"]\n")
    own = invoke("export")
    assert own.exit_code == 0 and "config: export/hydrocreep.toml" in own.stderr, own.output


def test_folders_of_two_repositories_have_no_one_config(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pyproject.toml").write_text("[tool.hydrocreep]\nmin-margin = 0.5\n")
    for name in ("a", "b"):
        (tmp_path / name / ".git").mkdir(parents=True)
        (tmp_path / name / "rated.yaml").write_text(RATED_AT_1_5)
    result = invoke("a", "b")
    assert result.exit_code == 2 and "different repositories (a, b)" in result.stderr, result.output
    assert invoke("a", "b", "--no-config").exit_code == 1  # each spec's own gate 1.5: rated fails


def test_a_config_that_lowers_a_specs_gate_says_so(repository: Path) -> None:
    (repository / "designs" / "proto.yaml").write_text(RATED_AT_1_5)
    (repository / "pyproject.toml").write_text("[tool.hydrocreep]\nmin-margin = 0.5\n")
    result = invoke("designs")
    assert result.exit_code == 0, result.output
    assert "gate: stable with margin >= 0.5 (linear; spec asks 1.5, config sets 0.5)" in result.stdout
    # the command line's gate is the user's own choice, and a config that raises the gate lowers nothing
    assert "spec asks" not in invoke("designs", "--min-margin", "0.5").stdout
    (repository / "pyproject.toml").write_text("[tool.hydrocreep]\nmin-margin = 2\n")
    assert "spec asks" not in invoke("designs").stdout

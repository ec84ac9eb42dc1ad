"""The README is the front door: its first example is what the tool prints, its commands are
the ones CI runs, and its links lead to pages that exist. The documentation site's getting
started page shows the same example, checked the same way."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO

README = REPO / "README.md"
GETTING_STARTED = REPO / "docs" / "getting-started.md"
#: each page's first example and the exit code it shows: the README judges the paper's rig (it
#: passes, as the rig did), the getting-started page reads the prototype's failures line by line
EXAMPLES = {README: ("hydrocreep judge configs/paper-rig.yaml", 0),
            GETTING_STARTED: ("hydrocreep judge configs/prototype.yaml", 1)}


def example_block(page: Path, example: str) -> str:
    """The text block of a page that starts with the example's command line, without its fences."""
    match = re.search(r"^```text\n(\$ " + re.escape(example) + r"\n.*?)^```$", page.read_text(encoding="utf-8"),
                      re.MULTILINE | re.DOTALL)
    assert match, f"{page.name} shows no block of `$ {example}`"
    return match.group(1)


def printed(example: str, code: int) -> str:
    """What the example prints, run as a user runs it from the top of the repository: in a pipe
    160 columns wide, no GitHub Actions (which would choose its own format), stdout then stderr
    (its notes on what was not checked come last); its exit code as the page says."""
    env = {key: value for key, value in os.environ.items()
           if key not in {"GITHUB_ACTIONS", "FORCE_COLOR", "NO_COLOR", "HYDROCREEP_DEBUG"}}
    env["COLUMNS"] = "160"
    run = subprocess.run([sys.executable, "-m", "hydrocreep", *example.split()[1:]], check=False, cwd=REPO, env=env,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == code, run.stderr
    return f"$ {example}\n{run.stdout}{run.stderr}"


@pytest.mark.parametrize("page", [README, GETTING_STARTED], ids=lambda page: page.name)
def test_the_first_example_is_what_the_tool_prints(page: Path) -> None:
    example, code = EXAMPLES[page]
    assert example_block(page, example) == printed(example, code)


def test_the_readme_is_short() -> None:
    assert len(README.read_text(encoding="utf-8").splitlines()) <= 150


def test_the_readmes_commands_are_the_ones_ci_runs() -> None:
    """The set-up commands and the full-suite command of the README are lines of .ci/run (the
    install line of CI adds the lint extra; the fast tier is a developer's, CI runs everything)."""
    readme = README.read_text(encoding="utf-8")
    ci = [line.strip() for line in (REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()]
    assert "pip install . && hydrocreep judge configs/paper-rig.yaml" in readme
    assert "hydrocreep judge configs/paper-rig.yaml" in ci
    for command in ("python -m pytest -n 2", "mkdocs build --strict", "ruff check .", "mypy"):
        assert f"`{command}" in readme, command
        assert any(line.startswith(command) for line in ci), command
    assert "python -m pip install '.[docs]'" in ci


def test_the_readmes_links_lead_to_files_of_the_repository() -> None:
    targets = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", README.read_text(encoding="utf-8"))
    assert targets
    for target in targets:
        if not target.startswith(("http://", "https://")):
            assert (REPO / target).exists(), target


@pytest.mark.slow
def test_now_your_design_runs_as_written(tmp_path: Path) -> None:
    """The README's walk for a new design: init writes a spec, judge gives a verdict, the sweep
    of the parameter the advice names runs; each exits 0 or 1, never 2."""
    import shlex

    block = re.search(r"^```bash\n(hydrocreep init .*?)^```$", README.read_text(encoding="utf-8"),
                      re.MULTILINE | re.DOTALL)
    assert block
    commands = [shlex.split(line.split("  #")[0]) for line in block.group(1).splitlines()]
    assert [c[1] for c in commands] == ["init", "judge", "sweep"]
    env = {key: value for key, value in os.environ.items() if key != "GITHUB_ACTIONS"}
    for command in commands:
        run = subprocess.run([sys.executable, "-m", "hydrocreep", *command[1:]], check=False, cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=120)
        assert run.returncode in (0, 1), (command, run.stderr)
    assert (tmp_path / "my-design.yaml").is_file()


def test_the_numbers_of_now_your_design_are_what_the_tool_prints() -> None:
    """The advice and the boundaries the README quotes for the prototype, each where the tool
    prints it: the advice and the exact engine's boundary at the default fidelity, the closed
    form's with --fidelity linear (a reader who runs the sweep as written sees the first)."""
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    prose = " ".join(README.read_text(encoding="utf-8").split())
    prototype = str(Path(__file__).parent.parent / "configs" / "prototype.yaml")
    sweep = ["sweep", prototype, "--point", "low-flow", "--param", "transformer.static_friction_torque",
             "--range", "10..40 N*m"]
    runner = CliRunner()
    exact = runner.invoke(app, [*sweep, "--fidelity", "nonlinear"], env={"COLUMNS": "250"}).stdout
    closed = runner.invoke(app, [*sweep, "--fidelity", "linear"], env={"COLUMNS": "250"}).stdout
    judged = runner.invoke(app, ["judge", prototype, "--fidelity", "nonlinear"], env={"COLUMNS": "250"}).stdout
    assert "`to pass, low-flow: lower transformer.static_friction_torque to 12.94 N*m`" in prose
    assert "to pass, low-flow: lower transformer.static_friction_torque to 12.94 N*m" in judged
    quoted = ("creeps above 24.647 N*m on the exact engine, above 25.544 N*m in the paper's closed form with "
              "`--fidelity linear`, above 36.548 N*m the rotor never breaks away")
    assert quoted in prose
    assert "creeps above transformer.static_friction_torque = 24.647 N*m" in exact and "25.544" not in exact
    assert "creeps above transformer.static_friction_torque = 25.544 N*m" in closed
    assert "no-breakaway above transformer.static_friction_torque = 36.548 N*m" in exact
    gate = "passes the gate below transformer.static_friction_torque = 12.954 N*m (cannot-start)"
    assert f"`{gate}`" in prose and gate in exact

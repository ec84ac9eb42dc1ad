"""The adoption snippets of docs/ci.md run as written (issue 29): the baseline written on a
main that has failures (``--exit-zero``: the main job passes, the baseline is written), the pull
request gated on it, the Markdown diff for the job summary; in a scratch git repository and in a
folder without git (a ``git archive`` export, a CI job without a clone).

The designs' folder holds a ``hydrocreep.toml`` with ``fidelity = "linear"``: the snippets give no
``--fidelity``, and the verdicts here are the closed form's (the project config is how a
repository pins it, and both layouts find it: the search starts at the judged folder)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from test_ci_adoption import PROTOTYPE

from conftest import REPO

CI_PAGE = (REPO / "docs" / "ci.md").read_text(encoding="utf-8")


def baseline_snippet() -> tuple[str, str]:
    """The two command lines of the baseline block, (on main, on the pull request), as written."""
    block = re.search(r"\*\*A baseline\.\*\*.*?```sh\n(.*?)```", CI_PAGE, re.DOTALL)
    assert block is not None
    main, pull_request = block.group(1).strip().splitlines()
    assert main.endswith("# on main") and pull_request.endswith("# on the pull request")
    return main, pull_request


def markdown_snippet() -> str:
    """The command of the job-summary step (``- run: ...``), as written."""
    found = re.search(r"\*\*A diff for the pull request\.\*\*.*?```yaml\n- run: (.*?)\n```", CI_PAGE, re.DOTALL)
    assert found is not None
    return found.group(1)


def shell(command: str, cwd: Path, summary: Path) -> subprocess.CompletedProcess[str]:
    """``command`` through bash as a CI step runs it, with this interpreter's ``hydrocreep``
    first on PATH."""
    env = {key: value for key, value in os.environ.items() if key not in {"GITHUB_ACTIONS", "FORCE_COLOR"}}
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env["GITHUB_STEP_SUMMARY"] = str(summary)
    return subprocess.run(["bash", "-c", command], cwd=cwd, env=env, capture_output=True, text=True, check=False,
                          timeout=600)


@pytest.fixture(params=["git", "no-git"])
def project(request: pytest.FixtureRequest, tmp_path: Path) -> Path:
    """A project whose main has failures (the prototype at 45 deg fails the gate), in a git
    repository or in a folder without one."""
    if request.param == "git":
        if shutil.which("git") is None:
            pytest.skip("git is not installed")
        subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    (tmp_path / "designs").mkdir()
    (tmp_path / "designs" / "proto.yaml").write_text(PROTOTYPE)
    (tmp_path / "designs" / "hydrocreep.toml").write_text('fidelity = "linear"\n')
    return tmp_path


@pytest.mark.slow
def test_the_baseline_snippets_run_as_written_on_a_main_with_failures(project: Path) -> None:
    main, pull_request = baseline_snippet()
    summary = project / "summary.md"
    written = shell(main, project, summary)
    assert written.returncode == 0, written.stderr      # main has failures, and its job passes
    assert json.loads((project / "main.json").read_text())["summary"]["failed_points"] > 0   # main has failures
    assert shell(pull_request, project, summary).returncode == 0   # nothing new
    diff = shell(markdown_snippet(), project, summary)
    assert diff.returncode == 0, diff.stderr
    assert "hydrocreep judge" in summary.read_text()
    # a pull request that adds a failing design fails the gate
    (project / "designs" / "new.yaml").write_text(PROTOTYPE.replace("name: ", "name: new ", 1))
    assert shell(pull_request, project, summary).returncode == 1


def test_a_main_whose_spec_cannot_be_read_fails_its_job(project: Path) -> None:
    (project / "designs" / "broken.yaml").write_text("name: [\n")
    main, _ = baseline_snippet()
    assert shell(main, project, project / "summary.md").returncode == 2   # --exit-zero never hides it

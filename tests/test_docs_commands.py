"""The documentation site's examples of hydrocreep on the shipped files run as shown: each
`$ hydrocreep ...` block of docs/*.md (the README's sections before they became pages) exits
with a verdict (0 or 1), and every output line the page shows is in what the command prints;
the rig page's workflow (compare, fit, judge and rate the fitted spec) runs through. Each command
goes through the console script in this process (tests/conftest.py, ``console_script``): a fresh
interpreter for each took a second or more to start; tests/test_readme.py runs the README's
examples through the real process."""

from __future__ import annotations

import re
import shlex
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from conftest import REPO, console_script

PAGES = sorted((REPO / "docs").glob("*.md"))


def shown_examples() -> list[tuple[str, str, list[str]]]:
    """(page, command, the output lines shown) of each text block that starts with `$ hydrocreep`
    on a shipped file; an indented block may hold several commands, each up to the next `$`."""
    examples = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        blocks = re.findall(r"^```text\n(\$ hydrocreep .*?)^```$", text, re.MULTILINE | re.DOTALL)
        blocks += ["\n".join(line[4:] for line in block.splitlines())
                   for block in re.findall(r"((?:^    \$ hydrocreep .*\n(?:^    .*\n|^\n)*))", text, re.MULTILINE)]
        for block in blocks:
            for part in re.split(r"^(?=\$ )", block, flags=re.MULTILINE):
                if part.strip():
                    command, *shown = part.strip("\n").splitlines()
                    examples.append((page.name, command[2:], [line for line in shown if line.strip()]))
    return examples


EXAMPLES = shown_examples()


def squeezed(text: str) -> str:
    """Runs of whitespace as one space: a page may show on one line what the wrapping of the
    tool breaks at 160 columns."""
    return " ".join(text.split())


#: ``run(command, cwd)``: (exit code, stdout, stderr) of a page's command.
Run = Callable[[list[str], Path], tuple[int, str, str]]


@pytest.fixture
def run(capfd: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> Run:
    """``run(command, cwd)``: (exit code, stdout, stderr) of a page's ``hydrocreep ...`` in
    ``cwd``, in a terminal of 160 columns, outside any CI (no GITHUB_ACTIONS, no FORCE_COLOR)."""
    monkeypatch.delenv("GITHUB_ACTIONS", raising=False)
    monkeypatch.delenv("FORCE_COLOR", raising=False)
    monkeypatch.setenv("COLUMNS", "160")

    def ran(command: list[str], cwd: Path) -> tuple[int, str, str]:
        assert command[0] == "hydrocreep"
        monkeypatch.chdir(cwd)
        return console_script(command[1:], capfd, monkeypatch)

    return ran


@pytest.fixture
def checkout(tmp_path: Path) -> Path:
    """The shipped files in a folder of their own, so that an example's --plot or --write does not
    write into the repository."""
    shutil.copytree(REPO / "configs", tmp_path / "configs")
    shutil.copytree(REPO / "docs" / "rig", tmp_path / "docs" / "rig")
    return tmp_path


def test_the_pages_show_examples() -> None:
    pages = {page for page, _, _ in EXAMPLES}
    assert {"getting-started.md", "judge.md", "nameplate.md", "simulate.md", "tolerances.md"} <= pages, pages


@pytest.mark.slow
@pytest.mark.parametrize(("page", "command", "shown"), EXAMPLES, ids=[f"{p}: {c}" for p, c, _ in EXAMPLES])
def test_a_shown_example_prints_what_the_page_shows(page: str, command: str, shown: list[str], checkout: Path,
                                                  run: Run) -> None:
    code, stdout, stderr = run(shlex.split(command), checkout)
    assert code in (0, 1), stderr
    printed = squeezed(stdout + "\n" + stderr)
    for line in shown:
        if line.strip() != "...":
            assert squeezed(line) in printed, (page, command, line)


@pytest.mark.slow
def test_the_rig_workflow_runs_as_written(checkout: Path, run: Run) -> None:
    text = (REPO / "docs" / "rig.md").read_text(encoding="utf-8")
    block = re.search(r"^```bash\n(.*?)^```$", text, re.MULTILINE | re.DOTALL)
    assert block
    script = block.group(1).replace("\\\n", " ")
    commands = [shlex.split(part) for line in script.splitlines() if not line.startswith("#")
                for part in line.split(";") if part.strip()]
    assert [c[1] for c in commands] == ["simulate", "fit", "judge", "nameplate", "simulate"]
    for command in commands:
        code, _, stderr = run(command, checkout)
        assert code in (0, 1), (command, stderr)
    assert "fitted to prototype-low-flow-synthetic.csv" in (checkout / "fitted.yaml").read_text(encoding="utf-8")
    assert (checkout / "compare.png").stat().st_size > 0


@pytest.mark.slow
def test_the_map_workflow_runs_as_written(checkout: Path, run: Run) -> None:
    text = (REPO / "docs" / "fit-map.md").read_text(encoding="utf-8")
    block = re.search(r"^```bash\n(.*?)^```$", text, re.MULTILINE | re.DOTALL)
    assert block
    commands = [shlex.split(line) for line in block.group(1).splitlines() if line.strip() and not line.startswith("#")]
    assert [c[1] for c in commands] == ["fit-map", "fit", "judge"]
    for command in commands:
        code, _, stderr = run(command, checkout)
        assert code in (0, 1), (command, stderr)
    assert "fitted to the steady map prototype-map-synthetic.csv (measured 2026-11-02)" in (
        checkout / "fitted-map.yaml").read_text(encoding="utf-8")
    written = (checkout / "fitted.yaml").read_text(encoding="utf-8")
    assert "fitted to prototype-low-flow-synthetic.csv" in written and "steady map" in written

"""The example corpus through the command line: every positive example passes, every negative
one fails with the exit code and message listed in negative/expected.tsv. Each example goes
through the console script in this process (``main``, tests/conftest.py); the whole corpus in
one run, and the files that are no spec, through the real process."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, console_script

EXAMPLES = Path(__file__).parent / "examples"
NEGATIVE = EXAMPLES / "negative"


def expectations() -> dict[str, tuple[int, str]]:
    table = {}
    for line in (NEGATIVE / "expected.tsv").read_text().splitlines():
        if line and not line.startswith("#"):
            name, code, message = line.split("\t")
            table[name] = (int(code), message)
    return table


def judge(*arguments: str) -> subprocess.CompletedProcess[str]:
    """``python -m hydrocreep judge ...`` in a fresh interpreter: the real process."""
    return subprocess.run([sys.executable, "-m", "hydrocreep", "judge", *arguments], cwd=REPO,
                          capture_output=True, text=True, timeout=120, check=False)


def test_every_negative_example_has_an_expectation() -> None:
    on_disk = {p.name for p in NEGATIVE.iterdir() if p.suffix in (".yaml", ".yml")}
    assert on_disk == set(expectations())


# Each example through the console script (``hydrocreep.cli.app:main``, sys.argv and the file
# descriptors as a process has them), in this process: a fresh interpreter for each took a second
# or more to start, 65 of them; test_the_whole_corpus_in_one_run_reports_the_worst_exit_code
# below runs the corpus through the real process.

@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(expectations()))
def test_negative_example(name: str, capfd: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    code, message = expectations()[name]
    monkeypatch.chdir(REPO)
    exit_code, stdout, stderr = console_script(["judge", str(NEGATIVE / name)], capfd, monkeypatch)
    assert exit_code == code, stderr
    assert message in (stderr if code == 2 else stdout), stderr
    assert "Traceback" not in stderr


@pytest.mark.slow
@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("positive/*.yaml")), ids=lambda p: p.name)
def test_positive_example(path: Path, capfd: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPO)
    exit_code, stdout, stderr = console_script(["judge", str(path)], capfd, monkeypatch)
    assert exit_code == 0, stdout + stderr


# The same corpus through typer's test runner (the fast tier): the application's own code path,
# without the console script around it.

@pytest.mark.parametrize("name", sorted(expectations()))
def test_negative_example_in_process(name: str) -> None:
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    code, message = expectations()[name]
    result = CliRunner().invoke(app, ["judge", str(NEGATIVE / name)])
    assert result.exit_code == code, result.output
    assert message in (result.stderr if code == 2 else result.stdout), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("positive/*.yaml")), ids=lambda p: p.name)
def test_positive_example_in_process(path: Path) -> None:
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    result = CliRunner().invoke(app, ["judge", str(path)])
    assert result.exit_code == 0, result.output


# Through the real process (a fresh interpreter, as a shell starts the console script): the
# corpus in one run, and the files that are not specs, whose reads a process must survive (a
# FIFO with no writer would block a read: the timeout ends the test, not the session).

@pytest.mark.slow
def test_the_whole_corpus_in_one_run_reports_the_worst_exit_code() -> None:
    completed = judge(str(EXAMPLES))
    assert completed.returncode == 2
    assert "Traceback" not in completed.stderr
    problems = completed.stderr.splitlines()[1:]
    # every invalid negative example is reported (the cycle twice), and the valid ones judged
    assert len({line.split(":")[0] for line in problems}) >= sum(1 for c, _ in expectations().values() if c == 2) - 1
    assert "Flywheel design in inches and psi" in completed.stdout


@pytest.mark.slow
def test_file_larger_than_the_limit(tmp_path: Path) -> None:
    huge = tmp_path / "huge.yaml"
    huge.write_text("# padding\n" * 120_000)
    completed = judge(str(huge))
    assert completed.returncode == 2 and "a spec may be at most 1,048,576 bytes" in completed.stderr


@pytest.mark.slow
def test_unreadable_and_special_files(tmp_path: Path) -> None:
    dangling = tmp_path / "dangling.yaml"
    dangling.symlink_to(tmp_path / "gone.yaml")
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    completed = judge(str(dangling), str(fifo))
    assert completed.returncode == 2
    assert "dangling.yaml: no such file" in completed.stderr
    assert "pipe.yaml: is not a regular file" in completed.stderr


def test_file_without_read_permission(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    locked = tmp_path / "locked.yaml"
    locked.write_text("name: x\n")
    locked.chmod(0)
    if os.geteuid() != 0:
        completed = judge(str(locked))
        assert completed.returncode == 2 and "permission denied" in completed.stderr
    # root reads files whatever their permissions: refuse the open as the kernel would for others
    import builtins

    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    real_open = builtins.open

    def denying_open(file: object, *args: object, **kwargs: object) -> object:
        if os.fspath(file) == str(locked):  # type: ignore[arg-type]
            raise PermissionError(13, "Permission denied", str(locked))
        return real_open(file, *args, **kwargs)  # type: ignore[call-overload]

    monkeypatch.setattr(builtins, "open", denying_open)
    result = CliRunner().invoke(app, ["judge", str(locked)])
    assert result.exit_code == 2
    assert f"{locked}: cannot be read: permission denied" in result.output


@pytest.mark.slow
def test_directory_with_no_specs(tmp_path: Path) -> None:
    (tmp_path / "readme.txt").write_text("no specs here")
    completed = judge(str(tmp_path))
    assert completed.returncode == 2 and "holds no *.yaml or *.yml spec files" in completed.stderr

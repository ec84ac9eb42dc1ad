"""The repository holds sources, not build products."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from conftest import REPO, missing_history


def test_no_build_products_are_tracked() -> None:
    reason = missing_history()
    if reason is not None:
        pytest.skip(f"no tracked files to check: {reason}")
    tracked = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True, check=True).stdout
    for line in tracked.splitlines():
        assert ".egg-info" not in line and "__pycache__" not in line, line


def test_the_junit_schema_is_the_published_one() -> None:
    """tests/schemas/junit-10.xsd is committed (no network at test time) and is byte for byte
    the file its README names (the checksum recorded there, of pytest's copy)."""
    import hashlib

    from conftest import JUNIT_XSD

    recorded = "a1a816f58d1bf95ebabf371994df0b9246dee66ea9572fbec4f9296f1b2c0ff6"
    assert recorded in (JUNIT_XSD.parent / "README.md").read_text()
    assert hashlib.sha256(JUNIT_XSD.read_bytes()).hexdigest() == recorded


@pytest.mark.slow
def test_an_export_without_git_skips_the_tests_that_read_the_history(tmp_path: Path) -> None:
    """``git archive HEAD`` unpacked (no .git, as an sdist): the tests that read the repository's
    history skip there with their reason, they neither fail nor pass on a history they cannot see
    (``git tag -l`` exits 128 outside a repository). The export's own package is the one tested."""
    import io
    import os
    import sys
    import tarfile

    reason = missing_history()
    if reason is not None:
        pytest.skip(f"no history to export: {reason}")
    archive = subprocess.run(["git", "archive", "HEAD"], cwd=REPO, capture_output=True, check=True).stdout
    export = tmp_path / "export"
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(export, filter="data")
    assert not (export / ".git").exists() and (export / "hydrocreep" / "__init__.py").is_file()
    history_tests = ["tests/test_repository.py::test_no_build_products_are_tracked",
                     "tests/test_ci_adoption.py::test_the_docs_pin_no_tag_that_does_not_exist"]
    # the export's package first on the path; git stops looking for a repository at tmp_path
    env = {**os.environ, "PYTHONPATH": str(export), "GIT_CEILING_DIRECTORIES": str(tmp_path)}
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider", "-o",
                          "addopts=--strict-markers", *history_tests], cwd=export, env=env, capture_output=True,
                         text=True, timeout=600, check=False)
    assert run.returncode == 0, run.stdout + run.stderr
    skipped = [line for line in run.stdout.splitlines() if line.startswith("SKIPPED")]
    assert len(skipped) == len(history_tests), run.stdout
    assert all("an export without the repository's history" in line and "no .git" in line for line in skipped), skipped

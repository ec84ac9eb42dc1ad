"""The repository holds sources, not build products."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from conftest import REPO


def test_no_build_products_are_tracked() -> None:
    if shutil.which("git") is None or not (REPO / ".git").exists():
        pytest.skip("not a git checkout")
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

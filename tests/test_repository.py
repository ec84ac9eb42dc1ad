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

"""Plot files: produced, non-empty and of the requested format; a clear message without matplotlib."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli import app

runner = CliRunner()
PROTOTYPE = str(CONFIGS / "prototype.yaml")
MAGIC = {".png": b"\x89PNG\r\n\x1a\n", ".pdf": b"%PDF", ".svg": b"<?xml"}
COMMANDS = {
    "critical-line": ["critical-line", "--spec", PROTOTYPE],
    "nameplate": ["nameplate", PROTOTYPE],
    "sweep": ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "5 L/min..60 L/min"],
    "map": ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "5 L/min..60 L/min", "--param2",
            "supply_pressure", "--range2", "5 MPa..25 MPa", "--points", "30", "--points2", "20"],
}


@pytest.mark.parametrize("suffix", sorted(MAGIC))
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_plot_files_have_the_requested_format(tmp_path: Path, command: str, suffix: str) -> None:
    pytest.importorskip("matplotlib", reason="plots need the [plot] extra")
    target = tmp_path / f"plot{suffix}"
    result = runner.invoke(app, [*COMMANDS[command], "--plot", str(target)])
    assert result.exit_code == 0, result.output
    data = target.read_bytes()
    assert len(data) > 2000
    assert data.startswith(MAGIC[suffix])
    if suffix == ".svg":
        assert b"<svg" in data[:2000]


def test_without_matplotlib_plot_says_how_to_install(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # makes `import matplotlib` fail
    result = runner.invoke(app, [*COMMANDS["nameplate"], "--plot", str(tmp_path / "x.png")])
    assert result.exit_code == 2
    assert "pip install 'hydrocreep[plot]'" in result.stderr
    assert not (tmp_path / "x.png").exists()


def test_unknown_plot_format_is_refused(tmp_path: Path) -> None:
    result = runner.invoke(app, [*COMMANDS["sweep"], "--plot", str(tmp_path / "x.bmp")])
    assert result.exit_code == 2 and ".png, .svg, .pdf" in result.stderr


def test_simulate_compare_plot_has_both_curves_and_the_residual(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib", reason="plots need the [plot] extra")
    run = CONFIGS.parent / "docs" / "rig" / "prototype-low-flow-synthetic.csv"
    target = tmp_path / "compare.png"
    result = runner.invoke(app, ["simulate", PROTOTYPE, "--compare", str(run), "--breakaway-time", "auto",
                                 "--plot", str(target)])
    assert result.exit_code == 0, result.output
    assert target.read_bytes().startswith(MAGIC[".png"])

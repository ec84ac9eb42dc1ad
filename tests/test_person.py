"""What a person at a terminal sees: tables that fit without cutting a number, one grammar for
every subcommand, help without leaked types, bases skipped, progress that moves, plots that
show what the plate says."""

from __future__ import annotations

import functools
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, REPO
from hydrocreep.cli.app import app

# end-to-end walks through the commands as a person runs them (processes, figures): the slow tier
pytestmark = [pytest.mark.slow,
              # one nameplate at several widths is rated once (tests/conftest.py)
              pytest.mark.usefixtures("each_rating_once")]

runner = CliRunner()
PROTOTYPE = str(CONFIGS / "prototype.yaml")
LIGHT = str(CONFIGS / "light-rotor.yaml")


def numbers_of(output: str) -> set[str]:
    return set(re.findall(r"-?\d+\.\d+(?:e[-+]\d+)?", output))


SWEEP = ["sweep", PROTOTYPE, "--param", "transformer.static_friction_torque", "--range", "15..35 N*m", "--points", "7"]


#: The commands whose tables are compared at each width: judge, the sweep (a long field path,
#: over a range where the verdict changes) and the nameplate.
WIDE = {"judge": ["judge", LIGHT], "sweep": SWEEP, "nameplate": ["nameplate", PROTOTYPE]}


@functools.cache
def wide(name: str) -> str:
    """What ``WIDE[name]`` prints at 250 columns, where no table is narrowed: the layout each width
    is held to, run once for all the widths (the same command on the same files prints the same
    text)."""
    return runner.invoke(app, WIDE[name], env={"COLUMNS": "250"}).stdout


@pytest.mark.parametrize("width", [40, 60, 80, 100, 120, 200])
@pytest.mark.usefixtures("each_study_once")   # the command computed once for the widths (tests/conftest.py)
def test_judge_tables_never_cut_a_number_or_a_verdict(width: int) -> None:
    result = runner.invoke(app, ["judge", LIGHT], env={"COLUMNS": str(width)})
    assert result.exit_code == 1
    table_lines = [line for line in result.stdout.splitlines() if line.startswith(("│", "┃", "┏", "└", "┡", "┌"))]
    assert all(len(line) <= width for line in table_lines), max(map(len, table_lines))
    assert "…" not in result.stdout
    # every number and verdict of the widest layout is still there, whole
    assert numbers_of(wide("judge")) <= numbers_of(result.stdout)
    for verdict in ("creeps", "stable", "no-breakaway", "FAIL", "pass"):
        assert verdict in result.stdout


@pytest.mark.parametrize("width", [40, 60, 80, 120, 200])
@pytest.mark.usefixtures("each_study_once")   # the command computed once for the widths (tests/conftest.py)
def test_sweep_tables_never_cut_a_number_or_a_verdict(width: int) -> None:
    result = runner.invoke(app, SWEEP, env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    table_lines = [line for line in result.stdout.splitlines() if line.startswith(("│", "┃", "┏", "└", "┡"))]
    assert table_lines and all(len(line) <= width for line in table_lines), max(map(len, table_lines))
    assert "…" not in result.stdout
    assert numbers_of(wide("sweep")) <= numbers_of(result.stdout)
    assert "creeps" in result.stdout and "stable" in result.stdout


@pytest.mark.parametrize("width", [45, 60, 80, 120])
@pytest.mark.slow
def test_the_nameplate_table_never_cuts_or_wraps_a_cell(width: int) -> None:
    result = runner.invoke(app, ["nameplate", PROTOTYPE], env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    body = result.stdout.split("per swash angle")[1]
    table_lines = [line for line in body.splitlines() if line.startswith(("│", "┃", "┏", "└", "┡"))]
    assert table_lines and all(len(line) <= width for line in table_lines), max(map(len, table_lines))
    assert "…" not in body
    assert numbers_of(wide("nameplate").split("per swash angle")[1]) <= numbers_of(body)
    assert body.count("above 15.91 MPa") == 1  # a cell on one line


@pytest.mark.parametrize("width", [50, 80, 120])
@pytest.mark.usefixtures("each_study_once")   # the command computed once for the widths (tests/conftest.py)
@pytest.mark.slow
def test_the_fit_tables_never_cut_a_cell(width: int) -> None:
    command = ["fit", PROTOTYPE, str(REPO / "docs" / "rig" / "prototype-low-flow-synthetic.csv"), "--params", "T_s,J",
               "--point", "low-flow", "--breakaway-time", "0.05 s"]
    result = runner.invoke(app, command, env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    table_lines = [line for line in result.stdout.splitlines() if line.startswith(("│", "┃", "┏", "└", "┡"))]
    assert table_lines and all(len(line) <= width for line in table_lines), max(map(len, table_lines))
    assert "…" not in result.stdout and "transformer.static_friction_torque" in result.stdout


def test_color_always_into_a_pipe_keeps_the_wide_layout() -> None:
    result = runner.invoke(app, ["judge", PROTOTYPE, "--color", "always"])
    assert "\x1b[" in result.stdout
    header = next(line for line in result.stdout.splitlines() if "point" in line)
    assert "verdict" in header and "gate" in header  # one table of all columns


@pytest.mark.parametrize("text", ["8..21 MPa", "8 MPa..21 MPa", "80 bar..21 MPa", "8MPa:21MPa"])
def test_one_range_syntax_on_every_subcommand(text: str) -> None:
    # the range is read before any fidelity is run: the closed forms' plate, the cheapest, has it
    result = runner.invoke(app, ["nameplate", PROTOTYPE, "--supply-pressure", text, "-f", "json", "--fidelity",
                                 "linear"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["range"]["supply_pressure"] == [8e6, 21e6]


def test_the_range_syntax_of_the_nameplate_is_the_sweeps() -> None:
    # once: the same command whichever spelling the nameplate above was given
    sweep = runner.invoke(app, ["sweep", PROTOTYPE, "--param", "transformer.rotor_inertia",
                                "--range", "0.005..0.1 kg*m^2", "-f", "json"])
    assert sweep.exit_code == 0, sweep.output


@pytest.mark.parametrize("command", [
    ["judge", PROTOTYPE], ["nameplate", PROTOTYPE], ["critical-line", "--spec", PROTOTYPE],
    ["simulate", PROTOTYPE, "--duration", "0.1 s"],
    ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "10..50 L/min"], ["schema"],
])
@pytest.mark.slow
def test_every_reporting_command_has_json_and_output(tmp_path: Path, command: list[str]) -> None:
    target = tmp_path / "report.json"
    extra = ["-f", "json"] if command[0] != "schema" else []
    result = runner.invoke(app, [*command, *extra, "-o", str(target)])
    assert result.exit_code in (0, 1), result.output
    json.loads(target.read_text())
    to_stdout = runner.invoke(app, [*command, *extra, "-o", "-"])
    json.loads(to_stdout.stdout)
    assert not (Path.cwd() / "-").exists()


def test_short_options_version_and_completion() -> None:
    assert runner.invoke(app, ["-V"]).stdout.startswith("hydrocreep ")
    assert runner.invoke(app, ["--version"]).stdout.startswith("hydrocreep ")
    root = runner.invoke(app, ["-h"]).stdout
    assert "--show-completion" in root
    for command in ("judge", "nameplate", "sweep", "critical-line", "simulate", "schema", "init"):
        text = runner.invoke(app, [command, "-h"]).stdout
        assert text.startswith("Usage: hydrocreep " + command)
        for leaked in ("<list[", "<str>", "<path>", "{paths}", "<float range>", "<int range>"):
            assert leaked not in text, (command, leaked)


def test_a_bad_choice_names_the_choices_without_pydantic_words() -> None:
    result = runner.invoke(app, ["judge", PROTOTYPE, "-f", "xml"])
    assert result.exit_code == 2
    assert "'xml' is not one of text, json, github, junit, sarif, gitlab" in result.output
    assert "Value error" not in result.output


def test_dash_is_stdin_and_stdout(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["init", "-"])
    assert result.exit_code == 0 and "operating_points:" in result.stdout
    assert not (tmp_path / "-").exists()
    judged = runner.invoke(app, ["judge", "-", "-f", "json"], input=(CONFIGS / "prototype.yaml").read_text())
    document = json.loads(judged.stdout)
    assert judged.exit_code == 1 and document["points"][0]["file"] == "<stdin>"
    broken = runner.invoke(app, ["judge", "-"], input="name: [unclosed\n")
    assert broken.exit_code == 2 and "<stdin>:2:1: YAML syntax error" in broken.stderr


def test_written_files_say_where(tmp_path: Path) -> None:
    target = tmp_path / "trace.csv"
    result = runner.invoke(app, ["simulate", PROTOTYPE, "--duration", "0.05 s", "--csv", str(target)])
    assert result.exit_code == 0 and f"wrote {target}" in result.stderr


BASE = (CONFIGS / "prototype.yaml").read_text()


def design_repository(tmp_path: Path) -> Path:
    designs = tmp_path / "designs"
    (designs / "base").mkdir(parents=True)
    machine = BASE.split("operating_points:")[0].replace("name: BIT swash-plate-rotating prototype", "partial: true")
    (designs / "base" / "machine.yaml").write_text(machine)
    (designs / "fast.yaml").write_text(
        "extends: base/machine.yaml\nname: fast\noperating_points:\n"
        "  - {name: rated, swash_angle: 45 deg, supply_pressure: 10 MPa, load_flow: 40 L/min}\n")
    (designs / "draft.yaml").write_text("name: [not finished\n")
    return designs


def test_a_design_repository_with_a_partial_base_is_judgeable(tmp_path: Path) -> None:
    designs = design_repository(tmp_path)
    result = runner.invoke(app, ["judge", str(designs), "--exclude", "draft.yaml"])
    assert result.exit_code == 0, result.output
    assert "machine.yaml (partial: true" in result.stderr and "draft.yaml (--exclude)" in result.stderr
    assert runner.invoke(app, ["judge", str(designs)]).exit_code == 2  # the draft, not the base
    assert runner.invoke(app, ["judge", str(designs), "--exclude", "*.yaml"]).exit_code == 2  # nothing left
    # as pre-commit calls it: the changed files by name, from the repository's top
    hook = runner.invoke(app, ["judge", "--quiet", "--extends-root", str(tmp_path), str(designs / "fast.yaml"),
                               str(designs / "base" / "machine.yaml")])
    assert hook.exit_code == 0, hook.output
    only_base = runner.invoke(app, ["judge", str(designs / "base" / "machine.yaml")])
    assert only_base.exit_code == 0  # a changed base alone: nothing to judge, nothing wrong


@pytest.mark.slow
def test_the_pre_commit_hook_runs_on_a_design_repository(tmp_path: Path) -> None:
    hooks = (REPO / ".pre-commit-hooks.yaml").read_text()
    entry = re.search(r"entry: (.*)", hooks).group(1).split()  # type: ignore[union-attr]
    designs = design_repository(tmp_path)
    (designs / "draft.yaml").unlink()
    files = ["designs/fast.yaml", "designs/base/machine.yaml"]
    completed = subprocess.run([sys.executable, "-m", "hydrocreep", *entry[1:], *files], cwd=tmp_path,
                               capture_output=True, text=True, timeout=120, check=False)
    assert completed.returncode == 0, completed.stdout + completed.stderr


def test_the_piston_model_progress_advances_with_simulated_time() -> None:
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.simulate import run_simulation

    seen: list[float] = []
    run_simulation(load_spec(PROTOTYPE).spec, model="piston", duration=0.1, progress=seen.append)
    assert len(set(seen)) > 20 and seen == sorted(seen) and 0.9 < seen[-1] <= 1.0


def test_every_progress_bar_draws_on_stderr() -> None:
    """No command builds a bar of its own: each goes through options._progress, whose console is
    stderr's (and the bar transient, report/progress.py)."""
    commands = {path.name: path.read_text() for path in sorted((REPO / "hydrocreep" / "cli").glob("*.py"))}
    assert not any(re.search(r"\bProgress\(", text) for text in commands.values())
    assert sum("_progress(" in text for name, text in commands.items() if name != "options.py") >= 5
    options = commands["options.py"]
    made = options[options.index("def _progress("):]
    assert "_console(stderr=True)" in made[:made.index("\ndef ", 1)]
    assert "transient=True" in (REPO / "hydrocreep" / "report" / "progress.py").read_text()


def capture_figure(monkeypatch: pytest.MonkeyPatch) -> list:
    pytest.importorskip("matplotlib")
    import hydrocreep.report.plots

    figures: list = []
    monkeypatch.setattr(hydrocreep.report.plots, "_save", lambda figure, path, *_: figures.append(figure))
    return figures


def test_critical_line_plot_shows_the_margins(monkeypatch: pytest.MonkeyPatch) -> None:
    figures = capture_figure(monkeypatch)
    runner.invoke(app, ["critical-line", "--spec", PROTOTYPE, "--plot", "x.png"])
    axes = figures[0].axes[0]
    bottom, top = axes.get_ylim()
    assert top / bottom < 20  # around the points (Z 2.08 and 3.19 about Z0 2.48), not 1e-10..10
    legend = axes.get_legend()
    assert legend.get_bbox_to_anchor().x0 >= axes.get_window_extent().x1 - 1  # outside the axes


@pytest.mark.slow
def test_nameplate_plot_does_not_hide_the_plate_worst_case(monkeypatch: pytest.MonkeyPatch) -> None:
    figures = capture_figure(monkeypatch)
    runner.invoke(app, ["nameplate", PROTOTYPE, "--plot", "x.png", "--fidelity", "linear"])
    figure = figures[0]
    document = json.loads(runner.invoke(app, ["nameplate", PROTOTYPE, "-f", "json", "--fidelity", "linear"]).stdout)
    worst_angle = document["rating"]["lowest_stable_flow_at"]["swash_angle"]
    for axes in figure.axes:
        for collection in axes.collections:
            if collection.get_label() == "no breakaway in the pressure range":
                vertices = np.concatenate([path.vertices for path in collection.get_paths()])
                assert np.degrees(worst_angle) > vertices[:, 0].max()  # the shading ends before it
    labels = [h.get_label() for axes in figure.axes for h in axes.collections]
    assert any(label.startswith("plate: 32.63 L/min") for label in labels)


def test_creep_map_axes_carry_units_and_the_title_the_fixed_values(monkeypatch: pytest.MonkeyPatch) -> None:
    figures = capture_figure(monkeypatch)
    runner.invoke(app, ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "10..50 L/min", "--param2",
                        "transformer.rotor_inertia", "--range2", "0.002..0.05 kg*m^2", "--points2", "10",
                        "--plot", "x.png"])
    axes = figures[0].axes[0]
    # the quantity, the paper's symbol and the unit, not the dotted path
    assert axes.get_xlabel() == r"load flow $Q_\mathrm{B}$ [L/min]" and axes.get_ylabel() == "rotor inertia $J$ [kg·m²]"
    assert r"δ = 30.00°, $P_\mathrm{A}$ = 10.00 MPa" in axes.get_title()

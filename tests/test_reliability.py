"""Bad input never crashes, never passes, never loses data, never leaks a file.

Each test here failed before the change that it guards; the negative corpus in
``tests/examples/negative`` holds the spec-level cases with their exit codes and messages.
"""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, computed_once
from hydrocreep.cli.app import app
from hydrocreep.errors import HydrocreepError, OutputError
from hydrocreep.report.outputs import write_atomically

runner = CliRunner()
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()


def spec_file(tmp_path: Path, name: str = "spec.yaml", text: str = PROTOTYPE) -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


# -- one error contract -------------------------------------------------------------------

def test_every_user_error_is_a_hydrocreep_error() -> None:
    from hydrocreep.report.plots import PlotUnavailable
    from hydrocreep.specfile.problems import SpecError
    from hydrocreep.specfile.units import UnitError
    from hydrocreep.studies.sweep import SweepError

    for kind in (SpecError, UnitError, SweepError, PlotUnavailable, OutputError):
        assert issubclass(kind, HydrocreepError)


def test_an_internal_fault_exits_2_with_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    import hydrocreep.gate.judge

    def broken(*args: object, **kwargs: object) -> None:
        raise KeyError("a fault of our own")

    monkeypatch.setattr(hydrocreep.gate.judge, "judge_paths", broken)
    result = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml")])
    assert result.exit_code == 2
    assert result.stderr.startswith("internal error: KeyError")
    assert "Traceback" not in result.stderr
    monkeypatch.setenv("HYDROCREEP_DEBUG", "1")
    result = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml")])
    assert result.exit_code == 2 and "Traceback" in result.stderr


@pytest.mark.slow
def test_numpy_warnings_never_reach_the_user(tmp_path: Path) -> None:
    spec = spec_file(tmp_path, text=PROTOTYPE.replace("viscosity: 0.04 Pa*s", "viscosity: 4e306 Pa*s"))
    completed = subprocess.run([sys.executable, "-m", "hydrocreep", "judge", str(spec)], capture_output=True,
                               text=True, timeout=120, check=False)
    assert completed.returncode == 2
    assert "RuntimeWarning" not in completed.stderr and "site-packages" not in completed.stderr
    assert "the model overflows" in completed.stderr


# -- names are data -----------------------------------------------------------------------

MARKUP = PROTOTYPE.replace("name: BIT swash-plate-rotating prototype", 'name: "[/] [bold red]x[/bold red]"').replace(
    "name: low-flow,", 'name: "[/]",')


@pytest.mark.parametrize("arguments", [["judge"], ["judge", "-f", "github"], ["nameplate"], ["critical-line", "--spec"],
                                       ["simulate"], ["sweep", "--param", "load_flow", "--range", "10..50 L/min"]])
@pytest.mark.slow
def test_markup_in_names_is_shown_as_written(tmp_path: Path, arguments: list[str]) -> None:
    spec = spec_file(tmp_path, text=MARKUP)
    command = [*arguments, str(spec)] if arguments[0] != "sweep" else [arguments[0], str(spec), *arguments[1:]]
    result = runner.invoke(app, command)
    assert result.exit_code in (0, 1), result.output
    # critical-line lists the points, not the design's name
    assert ("[/]: ζ" if arguments[0] == "critical-line" else "[/] [bold red]x[/bold red]") in result.stdout


@pytest.mark.slow
def test_control_characters_in_names_never_reach_the_terminal(tmp_path: Path) -> None:
    spec = spec_file(tmp_path, text=PROTOTYPE.replace(
        "name: BIT swash-plate-rotating prototype", 'name: "evil\\e[2J\\a\\u202e design"'))
    for output_format in ("text", "github"):
        result = runner.invoke(app, ["judge", "-f", output_format, str(spec)])
        assert result.exit_code == 1
        assert "\x1b" not in result.stdout and "\x07" not in result.stdout and "\u202e" not in result.stdout
        assert "evil\\x1b[2J\\x07\\u202e design" in result.stdout


def test_markdown_summary_escapes_everything_from_a_spec(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    bad = spec_file(tmp_path, "bad.yaml", PROTOTYPE.replace("rotor_inertia:", "rot`![x](http://e.test/i.png)`:"))
    good = spec_file(tmp_path, "good.yaml", PROTOTYPE.replace(
        "name: BIT swash-plate-rotating prototype", "name: '*bold* ![img](http://e.test/i.png) | cell'"))
    summary = tmp_path / "out" / "summary.md"
    summary.parent.mkdir()
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(summary))
    result = runner.invoke(app, ["judge", "-f", "github", str(bad), str(good)])
    assert result.exit_code == 2
    text = summary.read_text()
    assert "![img](" not in text and "*bold*" not in text  # escaped outside code spans
    problem_line = next(line for line in text.splitlines() if "rot" in line and "unknown key" in line)
    assert problem_line.startswith("- ``") and problem_line.endswith("``")  # one code span, not broken by `
    row = next(line for line in text.splitlines() if "bold" in line)
    assert row.count(" | ") == 12  # 13 cells: the pipe in the name did not make a 14th


# -- outputs ------------------------------------------------------------------------------

@pytest.mark.parametrize("command", [
    ["sweep", "SPEC", "--param", "load_flow", "--range", "10..50 L/min", "--csv", "OUT/ok.csv", "--plot", "MISSING/p.png"],
    ["nameplate", "SPEC", "--plot", "MISSING/p.png"],
    ["simulate", "SPEC", "--csv", "OUT/ok.csv", "--plot", "MISSING/p.png"],
    ["critical-line", "--plot", "MISSING/p.png"],
])
def test_a_plot_into_a_missing_folder_is_refused_before_anything_is_written(tmp_path: Path, command: list[str]) -> None:
    pytest.importorskip("matplotlib")
    spec = spec_file(tmp_path)
    (tmp_path / "out").mkdir()
    arguments = [a.replace("SPEC", str(spec)).replace("OUT", str(tmp_path / "out")).replace(
        "MISSING", str(tmp_path / "missing")) for a in command]
    result = runner.invoke(app, arguments)
    assert result.exit_code == 2
    assert "does not exist" in result.stderr
    assert not (tmp_path / "out" / "ok.csv").exists()


def test_a_step_summary_in_a_missing_folder_is_an_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(tmp_path / "missing" / "summary.md"))
    result = runner.invoke(app, ["judge", "-f", "github", str(CONFIGS / "prototype.yaml")])
    assert result.exit_code == 2 and "GITHUB_STEP_SUMMARY" in result.stderr


@pytest.mark.parametrize("how", ["output", "csv", "summary", "base"])
def test_nothing_overwrites_a_spec_being_read(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, how: str) -> None:
    spec = spec_file(tmp_path)
    before = spec.read_bytes()
    if how == "output":
        result = runner.invoke(app, ["judge", str(spec), "-o", str(spec)])
    elif how == "csv":
        result = runner.invoke(app, ["simulate", str(spec), "--csv", str(spec)])
    elif how == "summary":
        monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(spec))
        result = runner.invoke(app, ["judge", "-f", "github", str(spec)])
    else:
        child = spec_file(tmp_path, "child.yaml", "extends: spec.yaml\nname: child\n")
        result = runner.invoke(app, ["judge", str(child), "-f", "json", "-o", str(spec)])
    assert result.exit_code == 2
    assert "refusing to write over a spec" in result.stderr
    assert spec.read_bytes() == before


RUN = (Path(__file__).resolve().parent.parent / "docs" / "rig" / "prototype-low-flow-synthetic.csv").read_text()


@pytest.mark.parametrize("outputs", [["--csv", "RUN"], ["--output", "RUN", "-f", "json"], ["--output", "LINK"]])
def test_nothing_overwrites_the_measured_run_being_compared(tmp_path: Path, outputs: list[str]) -> None:
    """``simulate --compare run.csv --csv run.csv`` replaced the measured run with the simulated
    trace (exit 0, "wrote run.csv"): --compare was not among the files the command reads."""
    spec = spec_file(tmp_path)
    run = tmp_path / "run.csv"
    run.write_text(RUN)
    (tmp_path / "link.csv").symlink_to(run)
    arguments = [a.replace("RUN", str(run)).replace("LINK", str(tmp_path / "link.csv")) for a in outputs]
    result = runner.invoke(app, ["simulate", str(spec), "--compare", str(run), "--breakaway-time", "0.05 s",
                                 *arguments])
    assert result.exit_code == 2, result.output
    assert "refusing to write over a file this command reads" in result.stderr
    assert run.read_text() == RUN


@pytest.mark.parametrize("command", [
    ["simulate", "SPEC", "--csv", "-", "-f", "json"],
    ["simulate", "SPEC", "--csv", "OUT", "--output", "OUT"],
    ["sweep", "SPEC", "--param", "load_flow", "--range", "10..50 L/min", "--csv", "-", "-f", "csv"],
    ["sweep", "SPEC", "--param", "load_flow", "--range", "10..50 L/min", "--csv", "OUT", "-o", "LINK"],
    ["fit", "SPEC", "RUN", "--params", "T_s", "--write", "OUT", "--output", "OUT"],
])
def test_two_outputs_to_one_destination_are_refused_before_any_work(tmp_path: Path, command: list[str]) -> None:
    """``--csv - -f json`` mixed a CSV and a JSON document on standard output, and
    ``fit --write X --output X`` kept only one of the two files. (``--csv -`` with the text
    report is not two documents: the report goes to stderr, tests/test_outputs.py.)"""
    spec = spec_file(tmp_path)
    run = tmp_path / "run.csv"
    run.write_text(RUN)
    out = tmp_path / "out.txt"
    (tmp_path / "link.txt").symlink_to(out)
    arguments = [a.replace("SPEC", str(spec)).replace("RUN", str(run)).replace("OUT", str(out)).replace(
        "LINK", str(tmp_path / "link.txt")) for a in command]
    result = runner.invoke(app, arguments)
    assert result.exit_code == 2, result.output
    assert "both write to" in result.stderr
    assert result.stdout == "" and not out.exists()


def test_the_step_summary_and_the_output_are_two_destinations(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "summary.md"
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(out))
    result = runner.invoke(app, ["judge", str(spec_file(tmp_path)), "-f", "github", "-o", str(out)])
    assert result.exit_code == 2 and "--output and GITHUB_STEP_SUMMARY both write to" in result.stderr
    assert not out.exists()


@pytest.mark.slow
def test_fit_writes_the_fitted_spec_to_standard_output_when_asked(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``--write -`` is standard output, as ``-`` is everywhere else, not a file named '-'."""
    monkeypatch.chdir(tmp_path)
    run = tmp_path / "run.csv"
    run.write_text(RUN)
    result = runner.invoke(app, ["fit", str(CONFIGS / "prototype.yaml"), str(run), "--params", "T_s",
                                 "--breakaway-time", "0.05 s", "--write", "-", "-f", "json", "-o", "report.json"])
    assert result.exit_code == 0, result.output
    assert "# fitted to run.csv" in result.stdout and "static_friction_torque" in result.stdout
    assert json.loads((tmp_path / "report.json").read_text())["parameters"]
    assert not (tmp_path / "-").exists()


def test_judge_checks_its_output_before_the_work(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """judge checked --output only after judging every spec (minutes with --fidelity piston)."""
    import hydrocreep.gate.judge

    def no_work(*args: object, **kwargs: object) -> None:
        raise AssertionError("judged before the output was checked")

    monkeypatch.setattr(hydrocreep.gate.judge, "judge_specs", no_work)
    spec = spec_file(tmp_path)
    result = runner.invoke(app, ["judge", str(spec), "-f", "json", "-o", str(tmp_path / "missing" / "r.json")])
    assert result.exit_code == 2 and "does not exist" in result.stderr, result.output
    child = spec_file(tmp_path, "child.yaml", "extends: spec.yaml\nname: child\n")
    result = runner.invoke(app, ["judge", str(child), "-f", "json", "-o", str(spec)])
    assert result.exit_code == 2 and "refusing to write over a spec" in result.stderr, result.output


def test_a_yaml_report_inside_the_judged_folder_needs_force(tmp_path: Path) -> None:
    spec_file(tmp_path / "designs")
    report = tmp_path / "designs" / "report.yaml"
    result = runner.invoke(app, ["judge", str(tmp_path / "designs"), "-f", "json", "-o", str(report)])
    assert result.exit_code == 2 and "next run would take it for a spec" in result.stderr
    assert not report.exists()
    result = runner.invoke(app, ["judge", str(tmp_path / "designs"), "-f", "json", "-o", str(report), "--force"])
    assert result.exit_code == 1 and report.exists()


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "report.csv"
    target.write_text("old\n")

    def full_disk(descriptor: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(OutputError, match="No space left"):
        write_atomically(target, "new\n" * 1000, "--csv")
    monkeypatch.undo()
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.csv"]


@pytest.mark.parametrize("arguments, code", [
    (["judge", "CONFIGS/flywheel-overdamped.yaml"], 0),
    (["judge", "CONFIGS/prototype.yaml"], 1),
    (["simulate", "CONFIGS/prototype.yaml", "-f", "json", "--trace"], 0),
    (["uncertainty", "CONFIGS/prototype-tolerances.yaml", "--samples", "1000"], 0),
    (["fit", "CONFIGS/prototype.yaml", "RUN", "--params", "T_s", "--breakaway-time", "0.05 s", "--write", "FITTED"], 0),
])
@pytest.mark.slow
def test_a_reader_that_stops_early_is_not_a_failure(tmp_path: Path, arguments: list[str], code: int) -> None:
    """``hydrocreep judge all-pass.yaml | head -1`` exited 1, as did simulate, uncertainty and
    fit, and ``fit --write`` never wrote its file. A real pipe whose reader has gone before the
    command writes: the exit code is the verdict's, the file asked for is written, and no
    traceback or "Exception ignored" reaches stderr."""
    run = tmp_path / "run.csv"
    run.write_text(RUN)
    fitted = tmp_path / "fitted.yaml"
    command = [a.replace("CONFIGS", str(CONFIGS)).replace("RUN", str(run)).replace("FITTED", str(fitted))
               for a in arguments]
    process = subprocess.Popen([sys.executable, "-m", "hydrocreep", *command], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    assert process.stdout is not None
    process.stdout.close()  # the reader is gone before anything is written
    _, stderr = process.communicate(timeout=300)
    assert process.returncode == code, stderr
    assert "Traceback" not in stderr and "Exception ignored" not in stderr and "internal error" not in stderr
    if "--write" in command:
        assert "fitted to run.csv" in fitted.read_text()


# -- bounded work -------------------------------------------------------------------------

@pytest.mark.parametrize("duration", ["1e9 s", "1e7 s"])
def test_a_duration_beyond_the_limit_is_refused_up_front(duration: str) -> None:
    result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--duration", duration])
    assert result.exit_code == 2 and "simulates at most 250,000 periods" in result.stderr


def test_the_piston_model_has_its_own_bound() -> None:
    result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--model", "piston",
                                 "--duration", "100 s"])
    assert result.exit_code == 2 and "simulates at most 500 periods" in result.stderr


def test_an_overflowing_point_is_not_simulated(tmp_path: Path) -> None:
    spec = spec_file(tmp_path, text=PROTOTYPE.replace("pitch_radius: 35 mm", "pitch_radius: 3.5e306 mm"))
    result = runner.invoke(app, ["simulate", str(spec)])
    assert result.exit_code == 2 and "overflows" in result.stderr


@pytest.mark.slow
@pytest.mark.parametrize("model", ["stick-slip", "linear", "piston"])
def test_a_point_judge_refuses_for_its_speed_is_not_simulated_either(tmp_path: Path, model: str) -> None:
    """A load flow of 2.5e7 L/min asks for a steady speed of 5e8 rpm: judge refuses the point
    (no machine runs beyond 20,000 rpm), and simulate did not: the piston model ran it for a
    minute and reported a result. Now both give the same located message, exit 2, before any
    work."""
    spec = spec_file(tmp_path, text=PROTOTYPE.replace("load_flow: 26 L/min", "load_flow: 2.5e7 L/min"))
    judged = runner.invoke(app, ["judge", str(spec)])
    result = runner.invoke(app, ["simulate", str(spec), "--model", model, "--duration", "0.01 s"])
    line = next(k for k, text in enumerate(PROTOTYPE.splitlines(), 1) if "load_flow: 26 L/min" in text)
    expected = f"{spec}:{line}: operating_points[0]: the steady speed would be"
    assert judged.exit_code == 2 and expected in judged.stderr
    assert result.exit_code == 2 and expected in result.stderr and "beyond 20,000 rpm" in result.stderr
    assert result.stdout == ""


@pytest.mark.parametrize(("arguments", "expected"), [
    (["--points", "10000000"], "Invalid value for '--points': Input should be less than or equal to 4000000"),
    (["--points", "100000", "--param2", "supply_pressure", "--range2", "8..21 MPa", "--points2", "100000"],
     "more than a sweep takes (4,000,000)")])
def test_sweeps_beyond_the_limit_are_refused_up_front(arguments: list[str], expected: str) -> None:
    """One axis beyond the limit is refused by the range its option advertises, a grid beyond it
    by the sweep."""
    result = runner.invoke(app, ["sweep", str(CONFIGS / "prototype.yaml"), "--param", "load_flow",
                                 "--range", "10..50 L/min", *arguments])
    assert result.exit_code == 2 and expected in result.stderr


def test_the_light_rotor_clamp_no_longer_chatters() -> None:
    """test-40 of light-rotor.yaml left the cavitation clamp with dP_B/dt = -1e-9 (rounding)
    and re-entered it at once, 200,000 times. The exact engine now agrees with the numerical
    integration of the same stick-slip model (DOP853, rtol 1e-9): to 1e-4 of the peak speed, the
    accuracy of the integrator's event location over 0.2 s."""
    from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
    from hydrocreep.engines.numerical import Friction, Load, simulate_numerically
    from hydrocreep.model.design import OperatingConditions
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(CONFIGS / "light-rotor.yaml").spec
    point = spec.operating_points[1]
    conditions = OperatingConditions(point.swash_angle, point.supply_pressure, point.load_flow)
    system = SlideSystem.from_design(spec.transformer_design(), spec.fluid_properties(), conditions)
    exact = simulate_stick_slip(system, 0.2, "clamp")
    assert len(exact.phases) < 10
    times = np.linspace(0.0, 0.2, 4_001)
    speed, _, _ = exact.trace(times)
    numerical = simulate_numerically(system, 0.2, layout=None, friction=Friction("coulomb", 1.0, 2.0),
                                     load=Load("flow", 0.0), cavitation="clamp")
    order = np.argsort(numerical.time, kind="stable")
    reference = np.interp(times, numerical.time[order], numerical.speed[order])
    assert np.max(np.abs(speed - reference)) < 1e-4 * np.max(np.abs(reference))
    result = runner.invoke(app, ["simulate", str(CONFIGS / "light-rotor.yaml"), "--point", "test-40",
                                 "--duration", "0.2 s", "-f", "json"])
    assert result.exit_code == 0
    summary = json.loads(result.stdout)["summary"]
    assert summary["peak_speed"] < 3 * summary["steady_speed"]


def test_an_internal_limit_is_an_error_not_a_result(monkeypatch: pytest.MonkeyPatch) -> None:
    import hydrocreep.engines.exact

    monkeypatch.setattr(hydrocreep.engines.exact, "MAX_PHASES", 5)
    result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--cavitation", "ignore",
                                 "--duration", "1 s"])
    assert result.exit_code == 2 and "more than 5 phases" in result.stderr


# -- no false passes, no silent misreading ------------------------------------------------

@pytest.mark.slow
def test_reversed_and_malformed_ranges() -> None:
    spec = str(CONFIGS / "prototype.yaml")
    forward = runner.invoke(app, ["sweep", spec, "--param", "load_flow", "--range", "10 L/min..50 L/min",
                                  "--fidelity", "linear"])
    backward = runner.invoke(app, ["sweep", spec, "--param", "load_flow", "--range", "50 L/min..10 L/min",
                                   "--fidelity", "linear"])
    assert "creeps below load_flow = 31.07" in forward.stdout
    assert "creeps below load_flow = 31.07" in backward.stdout
    for text in ("10 L/min...50 L/min", "10 L/min..", "10 L/min", "1..2..3 L/min"):
        result = runner.invoke(app, ["sweep", spec, "--param", "load_flow", "--range", text])
        assert result.exit_code == 2 and "range" in result.stderr, text


def test_a_folder_judges_upper_case_suffixes_and_says_what_it_skipped(tmp_path: Path) -> None:
    spec_file(tmp_path, "good.yaml", (CONFIGS / "flywheel-overdamped.yaml").read_text())
    spec_file(tmp_path, "bad.YAML")
    spec_file(tmp_path, ".hidden.yaml")
    result = runner.invoke(app, ["judge", str(tmp_path)])
    assert result.exit_code == 1  # bad.YAML creeps
    assert "skipped" in result.stderr and ".hidden.yaml" in result.stderr


def test_one_crashing_file_does_not_stop_a_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import hydrocreep.gate.judge

    spec_file(tmp_path, "a.yaml", (CONFIGS / "flywheel-overdamped.yaml").read_text())
    spec_file(tmp_path, "b.yaml")
    real = hydrocreep.gate.judge.load_spec

    def flaky(path: object, *args: object) -> object:
        if str(path).endswith("b.yaml"):
            raise RecursionError("deep")
        return real(path, *args)  # type: ignore[arg-type]

    monkeypatch.setattr(hydrocreep.gate.judge, "load_spec", flaky)
    result = runner.invoke(app, ["judge", str(tmp_path)])
    assert result.exit_code == 2
    assert "Flywheel, overdamped variant" in result.stdout
    assert "b.yaml: internal error" in result.stderr


@pytest.mark.parametrize("arguments, message", [
    (["fit", "SPEC", "RUN", "--params", ""], "name the coefficients to fit"),
    (["fit", "SPEC", "RUN", "--params", ","], "name the coefficients to fit"),
    (["fit", "SPEC", "RUN", "--params", "load_flow"], "load_flow is a condition of the run"),
    (["fit", "SPEC", "RUN", "--params", "swash_angle"], "swash_angle is a condition of the run"),
    (["fit", "SPEC", "RUN", "--params", "T_s,operating_points.supply_pressure"], "supply_pressure is a condition"),
    (["judge", "SPEC", "--exclude", ""], "--exclude '': names no file"),
    (["judge", "SPEC", "--exclude", "./"], "--exclude './': names no file"),
    (["simulate", "SPEC", "--model", "piston", "--start-angle", "1e20 deg"], "within one revolution"),
    (["simulate", "SPEC", "--model", "piston", "--start-angle", "-400 deg"], "within one revolution"),
])
def test_options_that_crashed_are_errors_of_the_input(tmp_path: Path, arguments: list[str], message: str) -> None:
    """Each of these was an internal error (TypeError, AttributeError, "empty pattern", an
    assertion of the numerical engine's pistons)."""
    run = tmp_path / "run.csv"
    run.write_text(RUN)
    result = runner.invoke(app, [a.replace("SPEC", str(CONFIGS / "prototype.yaml")).replace("RUN", str(run))
                                 for a in arguments])
    assert result.exit_code == 2, result.output
    assert message in result.stderr and "internal error" not in result.stderr, result.stderr


# -- fuzzing ------------------------------------------------------------------------------

FUZZ_BUDGET = int(os.environ.get("HYDROCREEP_FUZZ_BUDGET", "300"))
_REPLACEMENTS = ["", " ", ":", "-", "[", "]", "{", "}", "\n", "'", '"', "0", "9" * 30, "e", "!", "&a", "*a", ",",
                 "..", "/", "1e308", "nan", ".inf", "~", "#", "\t", "\x1b", "[/]", "`", "%", "\\", "<<: *a",
                 "extends: /etc/passwd\n", "!!bool maybe", "011", "1:30", " sr", " rad^2", " mm 5",
                 # numbers Python reads and the spec's grammar does not, units 2 pi off, zero denominators
                 "_", "1_5", "4_26e-9", "\u0662", "\u0663\u0665", "\uff11", " 1/min", " Hz", "*deg", "*rad", "1/0",
                 "1e400", "true",
                 # a base meant only to be extended, and a throttle load declared (twice)
                 "\npartial: true\n", "partial: true", "type: throttle",
                 "\nload: {type: throttle, coefficient: 1.3 L/min/bar^0.5}\n",
                 "\nload: {type: throttle, rated_flow: 26 L/min, rated_pressure: 4 MPa}\n",
                 "\nsimulation:\n  load: {model: throttle, coefficient: 2.6 L/min/bar^0.5}\n"]


def _mutants(budget: int, seed: int = 20261214) -> list[tuple[str, str]]:
    rng = np.random.default_rng(seed)
    sources = sorted(CONFIGS.glob("*.yaml"))
    texts = [(path.name, path.read_text()) for path in sources]
    out = []
    for _ in range(budget):
        name, text = texts[int(rng.integers(len(texts)))]
        for _ in range(int(rng.integers(1, 4))):
            position = int(rng.integers(len(text)))
            width = int(rng.integers(0, 4))
            text = text[:position] + _REPLACEMENTS[int(rng.integers(len(_REPLACEMENTS)))] + text[position + width:]
        out.append((name, text))
    return out


#: The fuzz run in this many parts, each every FUZZ_PARTS-th mutant of the one fixed list, so
#: that the test processes share it (one part alone was the suite's longest test).
FUZZ_PARTS = 4


@pytest.mark.slow
@pytest.mark.parametrize("part", range(FUZZ_PARTS))
def test_fuzzed_configs_through_every_reporter_raise_only_documented_errors(tmp_path: Path, part: int) -> None:
    """A fixed budget of random mutations of the shipped configs (HYDROCREEP_FUZZ_BUDGET, 300
    in CI) through load (as every command reads a spec) and parse -> judge -> every reporter.
    Any exception but a HydrocreepError fails. The parts together run every mutant once.

    The engine's judgement of a throttle-loaded point and a chunk of a creep-probability gate's
    units, both pure functions of their inputs, are made once per set of inputs
    (conftest.computed_once): most mutants change what is read, not what those are given (of
    300 mutants, 68 throttle judgements had 2 sets of inputs and 40 chunks 5, 17 s of the fuzz
    run's 26 s); a repeated call's result is the first one's, bit for bit."""
    import io
    import warnings

    from rich.console import Console

    import hydrocreep.gate.judge
    import hydrocreep.studies.uncertainty
    from hydrocreep.gate.judge import judge_paths
    from hydrocreep.report.github import markdown_summary, render_github
    from hydrocreep.report.gitlab import render_gitlab
    from hydrocreep.report.json_report import render_json
    from hydrocreep.report.junit import render_junit
    from hydrocreep.report.sarif import render_sarif
    from hydrocreep.report.text import render_text
    from hydrocreep.specfile.loader import load_spec

    folder = tmp_path / "fuzz"
    folder.mkdir()
    # the bases the shipped configs extend, so that a mutant of a child reaches the reporters
    (folder / "prototype.yaml").write_text((CONFIGS / "prototype.yaml").read_text())
    with computed_once((hydrocreep.gate.judge, "throttle_judgement", ()),
                       (hydrocreep.studies.uncertainty, "judge_chunk", ())):
        for k, (name, text) in list(enumerate(_mutants(FUZZ_BUDGET)))[part::FUZZ_PARTS]:
            path = folder / f"{k:05d}-{name}"
            path.write_text(text, encoding="utf-8", errors="surrogatepass")
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                try:
                    # what every other command reads: a partial base is refused there, located
                    with contextlib.suppress(HydrocreepError):
                        load_spec(path)
                    report = judge_paths([path])
                    buffer = io.StringIO()
                    console = Console(file=buffer, width=100, markup=False, emoji=False, highlight=False)
                    render_text(report, console, console)
                    for render in (render_json, render_junit, render_sarif, render_gitlab, render_github, markdown_summary):
                        render(report)
                except HydrocreepError:
                    pass
                except Exception as error:  # pragma: no cover - the failure message is the point
                    pytest.fail(f"mutant {path.name} raised {type(error).__name__}: {error}\n{text}")
            path.unlink()


@pytest.mark.parametrize("arguments, message", [
    (["sweep", "SPEC", "--param", "transformer.loss_coefficients.viscous", "--values", "9" * 400], "must be a finite number"),
    (["sweep", "SPEC", "--param", "transformer.pistons", "--values", "9" * 400], "less than or equal to 100"),
    (["sweep", "SPEC", "--param", "swash_angle", "--values", "1 rad^2"], "is not an angle"),
    (["nameplate", "SPEC", "--swash-angle", "1 sr"], "is not an angle"),
    (["sweep", "SPEC", "--param", "transformer.pitch_radius", "--values", "20 mm 5"], "one number and one unit"),
    (["simulate", "SPEC", "--duration", "1,5 s"], "comma"),
    (["simulate", "SPEC", "--duration", "1/0 s"], "a fraction with a zero denominator"),
    (["nameplate", "SPEC", "--swash-angle", "1/0 deg"], "a fraction with a zero denominator"),
    (["sweep", "SPEC", "--param", "transformer.pistons", "--values", "9_0"], "an underscore is not part of a number"),
    (["sweep", "SPEC", "--param", "transformer.loss_coefficients.viscous", "--values", "2_35e4"],
     "an underscore is not part of a number"),
    (["sweep", "SPEC", "--param", "transformer.loss_coefficients.viscous", "--values", "\u0662\u0663\u0665\u0660\u0660"],
     "is not an ASCII digit"),
    (["sweep", "SPEC", "--param", "supply_pressure", "--values", "10 MPa*deg"], "has no place in its unit"),
])
def test_command_line_values_are_read_as_strictly_as_the_spec(arguments: list[str], message: str) -> None:
    result = runner.invoke(app, [a.replace("SPEC", str(CONFIGS / "prototype.yaml")) for a in arguments])
    assert result.exit_code == 2, result.output
    assert message in result.stderr and "Traceback" not in result.stderr


# -- round three: what a spec names must be read as the user meant it, or refused ----------------

PARTIAL = PROTOTYPE.replace("name: BIT swash-plate-rotating prototype\n", "name: BIT machine\npartial: true\n")
RUN_FILE = Path(__file__).parents[1] / "docs" / "rig" / "prototype-low-flow-synthetic.csv"


@pytest.mark.parametrize("command", [
    ["nameplate", "SPEC"], ["simulate", "SPEC"], ["sweep", "SPEC", "--param", "transformer.pistons", "--values", "9"],
    ["uncertainty", "SPEC"], ["fit", "SPEC", "RUN", "--params", "transformer.static_friction_torque"],
    ["critical-line", "--spec", "SPEC"], ["simulate", "SPEC", "--compare", "RUN"],
])
def test_a_partial_base_given_to_a_command_is_a_located_error(tmp_path: Path, command: list[str]) -> None:
    path = spec_file(tmp_path, "machine.yaml", PARTIAL)
    line = PARTIAL.splitlines().index("partial: true") + 1
    result = runner.invoke(app, [{"SPEC": str(path), "RUN": str(RUN_FILE)}.get(a, a) for a in command])
    assert result.exit_code == 2, result.output
    assert f"machine.yaml:{line}: partial: this spec is a base meant only to be extended" in result.stderr
    assert "internal error" not in result.stderr


def test_a_rig_header_in_bare_1_per_minute_is_refused_as_ambiguous(tmp_path: Path) -> None:
    # DIN's usual header n [1/min] is in revolutions per minute; pint reads 1/min as rad/min, and
    # --compare reported an RMS 2 pi off (53.7 rad/s instead of 19.85)
    text = RUN_FILE.read_text().replace("speed [rpm]", "n [1/min]", 1)
    assert "n [1/min]" in text
    run = tmp_path / "din.csv"
    run.write_text(text)
    header = next(k for k, line in enumerate(text.splitlines(), start=1) if line.startswith("t [s]"))
    result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--compare", str(run)])
    assert result.exit_code == 2, result.output
    assert f"din.csv:{header}: column 'n [1/min]'" in result.stderr and "ambiguous" in result.stderr
    assert "write rpm or rad/s" in result.stderr



TOLERANCED = (CONFIGS / "prototype-tolerances.yaml").read_text()


@pytest.mark.parametrize("command, case", [
    ("uncertainty", "outside the range"), ("judge", "outside the range"), ("curve", "outside the range"),
    ("uncertainty", "relative width on zero"), ("judge", "relative width on zero"),
])
def test_a_tolerance_that_cannot_be_drawn_from_is_located(tmp_path: Path, command: str, case: str) -> None:
    base, child = PROTOTYPE, TOLERANCED
    if case == "relative width on zero":  # C_s = 0: 'factor: 2' of a lognormal scales nothing
        base = PROTOTYPE.replace("leakage: 4.26e-9 ", "leakage: 0       ")
        key, message = "transformer.loss_coefficients.leakage", "needs a positive nominal value; the spec's is 0"
    else:  # sigma 20 mm about R = 35 mm, untruncated: some draws have a negative radius
        child = TOLERANCED.rstrip("\n") + "\n  transformer.pitch_radius: {distribution: normal, sigma: 20 mm, truncate: false}\n"
        key, message = "transformer.pitch_radius", "draws fall outside the field's valid range"
    assert base != PROTOTYPE or child != TOLERANCED
    spec_file(tmp_path, "prototype.yaml", base)
    path = spec_file(tmp_path, "built.yaml", child)
    line = next(k for k, text in enumerate(child.splitlines(), start=1) if text.strip().startswith(key + ":"))
    arguments = {
        "judge": ["judge", str(path)],
        "uncertainty": ["uncertainty", str(path), "--samples", "1000"],
        "curve": ["uncertainty", str(path), "--samples", "1000", "--param", "transformer.rotor_inertia",
                  "--values", "0.01 kg*m^2, 0.02 kg*m^2"],
    }[command]
    result = runner.invoke(app, arguments)
    assert result.exit_code == 2, result.output
    assert f"built.yaml:{line}: tolerances.{key}: " in result.stderr and message in result.stderr, result.stderr

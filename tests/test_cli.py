"""The command line: exit codes, JSON keys, errors last on stderr, never a traceback."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, REPO
from hydrocreep.cli.app import app

runner = CliRunner()

REQUIRED_POINT_KEYS = {
    "file", "design", "point", "verdict", "passed", "damping_ratio", "natural_frequency", "steady_speed",
    "creep_index", "creep_threshold", "margin", "trough_ratio", "lowest_stable_speed", "lowest_stable_flow",
    "displacement_A", "displacement_B", "displacement_T", "breakaway_pressure_B", "coulomb_torque",
}
VERDICTS = {"stable", "creeps", "no-breakaway", "unstable", "invalid-friction"}


def judge_json(*arguments: str) -> tuple[int, dict, str]:
    result = runner.invoke(app, ["judge", "--format", "json", *arguments])
    return result.exit_code, json.loads(result.stdout), result.stderr


def test_folder_with_a_creeping_design_exits_1() -> None:
    result = runner.invoke(app, ["judge", str(CONFIGS)])
    assert result.exit_code == 1, result.output
    assert "creeps" in result.stdout and "FAIL" in result.stdout
    assert "\x1b[" not in result.stdout  # no colour codes when not a terminal
    # at 30 deg and 10 MPa the shipped 9-piston designs cannot break away at every rotor angle;
    # the flywheel variant runs at 45 deg and more, where they can (a point counts under each rule it breaks)
    # the paper's rig (configs/paper-rig.yaml) passes both its points
    assert "5 design(s), 13 point(s): 5 passed, 8 failed (4 creeps, 1 no-breakaway, 8 cannot start)" in result.stdout


def test_overdamped_design_passes_where_its_pistons_can_start_it(tmp_path: Path) -> None:
    """configs/flywheel-overdamped.yaml cannot creep, and at 45 deg and more its pistons break
    the rotor away at every angle: it passes. The same design at 30 deg and 10 MPa cannot start
    at a third of the angles (its 20.7 MPa point at 60 deg can); at 25 MPa
    (tests/examples/positive/overdamped.yaml) it passes again."""
    result = runner.invoke(app, ["judge", str(CONFIGS / "flywheel-overdamped.yaml")])
    assert result.exit_code == 0, result.output
    assert "3 passed, 0 failed" in result.stdout
    at_30 = tmp_path / "flywheel-30.yaml"
    at_30.write_text((CONFIGS / "flywheel-overdamped.yaml").read_text().replace("swash_angle: 45 deg", "swash_angle: 30 deg"))
    result = runner.invoke(app, ["judge", str(at_30)])
    assert result.exit_code == 1, result.output
    assert "1 passed, 2 failed (2 cannot start)" in result.stdout
    result = runner.invoke(app, ["judge", str(CONFIGS.parent / "tests" / "examples" / "positive" / "overdamped.yaml")])
    assert result.exit_code == 0, result.output


@pytest.mark.slow
def test_json_document_has_the_keys_in_si() -> None:
    code, document, _ = judge_json(str(CONFIGS))
    assert code == 1
    assert document["passed"] is False and document["exit_code"] == 1
    assert len(document["points"]) == 13  # configs/paper-rig.yaml's two among them
    for point in document["points"]:
        assert set(point) >= REQUIRED_POINT_KEYS
        assert point["verdict"] in VERDICTS
    by_name = {(p["design"], p["point"]): p for p in document["points"]}
    low = by_name[("BIT swash-plate-rotating prototype", "low-flow")]
    assert low["verdict"] == "creeps" and low["passed"] is False
    assert low["load_flow"] == pytest.approx(26 / 60000, rel=1e-15)  # SI: m^3/s
    assert low["margin"] < 1
    overdamped = by_name[("Flywheel, overdamped variant", "test-26")]
    # no creep at any impulse in the closed form (zeta > 1); the engine's margin is the breakaway limit
    assert overdamped["margins"]["linear"] is None and overdamped["margin_limited_by"] == "breakaway"
    assert overdamped["verdict"] == "stable" and overdamped["passed"] is True
    assert overdamped["startability"]["fraction_no_breakaway"] == 0   # at 45 deg it starts at every angle
    prototype_rated = by_name[("BIT swash-plate-rotating prototype", "rated")]
    assert prototype_rated["verdict"] == "stable" and prototype_rated["passed"] is False
    assert prototype_rated["startability"]["fraction_no_breakaway"] > 0.3   # it cannot start at a third of the angles
    no_start = by_name[("Light-rotor variant", "low-supply")]
    assert no_start["verdict"] == "no-breakaway" and no_start["creep_index"] is None
    assert math.isfinite(no_start["damping_ratio"])


def test_min_margin_overrides_the_spec_gate() -> None:
    spec = str(CONFIGS / "light-rotor.yaml")
    _, document, _ = judge_json(spec)
    high = next(p for p in document["points"] if p["point"] == "high-flow")
    assert high["min_margin"] == 1.0 and 1.1 < high["margin"] < 1.2
    assert "below it: high-flow" not in runner.invoke(app, ["judge", spec], env={"COLUMNS": "200"}).stdout
    _, document, _ = judge_json(spec, "--min-margin", "1.2")
    high = next(p for p in document["points"] if p["point"] == "high-flow")
    assert not high["passed"] and high["min_margin"] == 1.2
    text = runner.invoke(app, ["judge", spec, "--min-margin", "1.2"], env={"COLUMNS": "200"}).stdout
    assert "gate: stable with margin >= 1.2 (nonlinear); below it: high-flow (margin)" in text


def test_invalid_file_is_reported_last_and_the_others_are_still_judged(tmp_path: Path) -> None:
    shutil.copy(CONFIGS / "flywheel-overdamped.yaml", tmp_path / "good.yaml")
    (tmp_path / "nested").mkdir()
    (tmp_path / "nested" / "bad.yml").write_text(
        (CONFIGS / "prototype.yaml").read_text().replace("piston_diameter: 20 mm", "piston_diameter: 20")
    )
    (tmp_path / "notes.txt").write_text("not a spec")
    result = runner.invoke(app, ["judge", str(tmp_path)])
    assert result.exit_code == 2
    assert "Flywheel, overdamped variant" in result.stdout
    assert "bad.yml:9: transformer.piston_diameter: 20 has no unit" in result.stderr
    assert "Traceback" not in result.output
    code, document, stderr = judge_json(str(tmp_path))
    assert code == 2 and document["passed"] is False
    assert [p["point"] for p in document["points"]] == ["low-flow", "test-26", "high-pressure"]
    assert document["errors"][0]["line"] == 9 and document["errors"][0]["field"] == "transformer.piston_diameter"
    assert "bad.yml:9" in stderr


@pytest.mark.parametrize("make", ["missing", "empty-folder"])
def test_nothing_to_judge_is_an_error(tmp_path: Path, make: str) -> None:
    target = tmp_path / "absent.yaml" if make == "missing" else tmp_path
    result = runner.invoke(app, ["judge", str(target)])
    assert result.exit_code == 2
    assert ("no such file" if make == "missing" else "holds no") in result.stderr


def test_schema_is_json_schema_of_the_spec() -> None:
    result = runner.invoke(app, ["schema"])
    assert result.exit_code == 0
    schema = json.loads(result.stdout)
    assert schema["type"] == "object" and schema["else"] == {"$ref": "#/$defs/DesignSpec"}
    full = schema["$defs"]["DesignSpec"]
    assert {"name", "transformer", "fluid", "operating_points"} <= set(full["required"])
    assert full["additionalProperties"] is False
    assert "required" not in schema["$defs"]["DesignSpecPartial"]  # a child with extends


def test_init_writes_a_spec_that_judges(tmp_path: Path) -> None:
    target = tmp_path / "new.yaml"
    assert runner.invoke(app, ["init", str(target)]).exit_code == 0
    assert runner.invoke(app, ["judge", str(target)]).exit_code == 0  # the first thing a user runs passes
    creeping = target.read_text().replace("load_flow: 36 L/min", "load_flow: 26 L/min")
    target.with_name("creeping.yaml").write_text(creeping)  # as the template's comment says
    assert runner.invoke(app, ["judge", str(target.with_name("creeping.yaml"))]).exit_code == 1
    target.write_text("# the user's own\n")
    again = runner.invoke(app, ["init", str(target)])
    assert again.exit_code == 2 and f"init: {target}: already exists; add --force" in again.stderr
    assert target.read_text() == "# the user's own\n"
    link = tmp_path / "link.yaml"
    link.symlink_to(tmp_path / "nowhere.yaml")  # a dangling link is the user's too
    assert runner.invoke(app, ["init", str(link)]).exit_code == 2 and not (tmp_path / "nowhere.yaml").exists()
    assert runner.invoke(app, ["init", str(target), "--force"]).exit_code == 0


def run_cli(*arguments: str, cwd: Path = REPO) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "hydrocreep", *arguments], cwd=cwd, capture_output=True,
                          text=True, timeout=120, check=False)


@pytest.mark.slow
def test_python_dash_m_entry_point_judges_the_shipped_config() -> None:
    completed = run_cli("judge", "configs/prototype.yaml")
    assert completed.returncode == 1
    assert "low-flow" in completed.stdout and "creeps" in completed.stdout


@pytest.mark.parametrize(
    "content",
    [b"", b"\x00\x01binary", "name: d\xe9sign".encode("latin-1"), b"a: [1, 2\n", b"- just\n- a list\n",
     b"name: !!python/object/apply:os.system ['echo hacked']\n"],
    ids=["empty", "binary", "latin-1", "syntax", "list", "python-tag"],
)
@pytest.mark.slow
def test_bad_files_through_the_real_cli_exit_2_without_traceback(tmp_path: Path, content: bytes) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_bytes(content)
    completed = run_cli("judge", str(spec))
    assert completed.returncode == 2
    assert "Traceback" not in completed.stderr and "hacked" not in completed.stdout
    assert str(spec) in completed.stderr

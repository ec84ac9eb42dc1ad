"""``hydrocreep breakaway``: T_s from the port pressures just before each run's start (Sec. III.C.1,
with the torque balance's signs), on synthetic runs whose T_s is known."""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
PROTOTYPE = CONFIGS / "prototype.yaml"
# Eq. 1 by hand for configs/prototype.yaml at its first point (30 deg): 9 pistons of 20 mm on
# R = 35 mm, gamma = 15 deg, three ports of 120 deg
K = 2 * math.pi * 0.020**2 / 4 * 9 * 0.035 * math.tan(math.radians(15))
A = K * math.sin(math.radians(60)) * math.sin(math.radians(30))
B = K * math.sin(math.radians(60)) * math.sin(math.radians(90))
STEP = 1e-3          # the runs' sampling interval [s]
BREAKAWAY = 0.0505   # between the samples at 50 and 51 ms: the sample before it is at 50 ms


def _load_pressure(t: np.ndarray, torque: float, P_A: float, P_T: float) -> np.ndarray:
    """P_B falling (the load drawing it down) until the torque balance reaches ``torque`` at the
    breakaway instant, then rising as the rotor delivers."""
    at_breakaway = P_T + ((P_A - P_T) * A - 2 * math.pi * torque) / B
    return np.where(t < BREAKAWAY, at_breakaway + 2e6 * (BREAKAWAY - t), at_breakaway + 3e7 * (t - BREAKAWAY))


def _write_run(path: Path, torque: float, P_A: float = 10e6, P_T: float = 0.15e6, tank: bool = True) -> float:
    """A run of 200 samples whose rotor breaks away at BREAKAWAY; returns the T_s of its sample
    just before it (at 50 ms, where P_B is still 2e6 Pa/s x 0.5 ms above its breakaway value)."""
    t = np.arange(200) * STEP
    speed = np.where(t < BREAKAWAY, 0.0, 4e5 * (t - BREAKAWAY) ** 2)   # [rpm]
    P_B = _load_pressure(t, torque, P_A, P_T)
    header = "t [s],speed [rpm],P_A [MPa],P_B [MPa]" + (",P_T [bar]" if tank else "")
    rows = [f"{float(ti)!r},{float(wi)!r},{P_A / 1e6!r},{float(pb) / 1e6!r}" + (f",{P_T / 1e5!r}" if tank else "")
            for ti, wi, pb in zip(t, speed, P_B)]
    path.write_text("\n".join([header, *rows]) + "\n")
    sample = 0.050
    P_T_used = P_T if tank else 0.0
    P_B_sample = float(_load_pressure(np.array([sample]), torque, P_A, P_T)[0])
    return ((P_A - P_T_used) * A - (P_B_sample - P_T_used) * B) / (2 * math.pi)


def _breakaway(*arguments: str) -> tuple[int, str, str]:
    result = runner.invoke(app, ["breakaway", *arguments])
    return result.exit_code, result.stdout, result.stderr


def test_three_runs_give_their_mean_and_spread(tmp_path: Path) -> None:
    """Each run's T_s is the balance (P_A - P_T)|V_A| - (P_B - P_T)|V_B| over 2 pi at its last sample
    before the start, computed here by hand; 1e-9 relative: the CSV holds every digit (repr)."""
    expected = [_write_run(tmp_path / f"run-{k}.csv", torque) for k, torque in enumerate((29.0, 30.1, 31.2))]
    code, out, err = _breakaway(str(PROTOTYPE), *(str(tmp_path / f"run-{k}.csv") for k in range(3)), "-f", "json")
    assert code == 0, err
    document = json.loads(out)
    assert [run["torque"] for run in document["runs"]] == pytest.approx(expected, rel=1e-9)
    assert document["static_friction_torque"] == pytest.approx(np.mean(expected), rel=1e-9)
    assert document["spread"] == pytest.approx(np.std(expected, ddof=1), rel=1e-9)
    assert document["low"] == pytest.approx(min(expected)) and document["high"] == pytest.approx(max(expected))
    assert all(run["time"] == pytest.approx(0.050, abs=1e-12) for run in document["runs"])
    assert all(0.050 < run["breakaway_time"] <= 0.051 for run in document["runs"])
    assert document["displacement_A"] == pytest.approx(A, rel=1e-12)
    from hydrocreep.report.envelope import output_schema

    jsonschema.Draft202012Validator(output_schema()).validate(document)


def test_the_ports_torques_are_subtracted_and_the_tank_pressure_counts(tmp_path: Path) -> None:
    """The sample's balance with the signs of Eq. 11, not the sum Sec. III.C.1 prints; without a
    P_T column the tank is at 0."""
    expected = _write_run(tmp_path / "run.csv", 30.1)
    added = (10e6 - 0.15e6) * A + (float(_load_pressure(np.array([0.05]), 30.1, 10e6, 0.15e6)[0]) - 0.15e6) * B
    code, out, _ = _breakaway(str(PROTOTYPE), str(tmp_path / "run.csv"), "-f", "json")
    got = json.loads(out)["static_friction_torque"]
    assert code == 0 and got == pytest.approx(expected, rel=1e-9) and abs(got - added / (2 * math.pi)) > 10
    assert json.loads(out)["spread"] is None   # one run: no spread
    no_tank = _write_run(tmp_path / "no-tank.csv", 30.1, P_T=0.0, tank=False)
    code, out, _ = _breakaway(str(PROTOTYPE), str(tmp_path / "no-tank.csv"), "-f", "json")
    assert code == 0 and json.loads(out)["static_friction_torque"] == pytest.approx(no_tank, rel=1e-9)


def test_write_puts_the_mean_into_the_spec(tmp_path: Path) -> None:
    from hydrocreep.specfile.loader import load_spec

    expected = [_write_run(tmp_path / f"run-{k}.csv", torque) for k, torque in enumerate((29.5, 30.5))]
    spec = tmp_path / "prototype.yaml"
    spec.write_text(PROTOTYPE.read_text())
    fitted = tmp_path / "fitted.yaml"
    code, out, err = _breakaway(str(spec), str(tmp_path / "run-0.csv"), str(tmp_path / "run-1.csv"),
                                "--write", str(fitted))
    assert code == 0, err
    assert "T_s = " in out and "2 run(s)" in out
    loaded = load_spec(fitted).spec
    assert loaded.transformer.static_friction_torque == pytest.approx(np.mean(expected), rel=1e-6)  # 6 digits written
    text = fitted.read_text()
    assert "Sec. III.C.1" in text and "run-0.csv, run-1.csv" in text
    assert text.replace(text.splitlines()[14], "") != PROTOTYPE.read_text()
    code, _, err = _breakaway(str(spec), str(tmp_path / "run-0.csv"), "--write", str(fitted))
    assert code == 2 and "fitted.yaml" in err   # not overwritten without --force


def test_a_run_without_the_load_pressure_is_refused_with_its_file(tmp_path: Path) -> None:
    run = tmp_path / "speed-only.csv"
    run.write_text("t [s],speed [rpm],P_A [MPa]\n" + "".join(f"{k * 1e-3},{0 if k < 50 else (k - 50) ** 2},10\n"
                                                             for k in range(100)))
    code, _, err = _breakaway(str(PROTOTYPE), str(run))
    assert code == 2
    assert "speed-only.csv" in err and "no P_B column" in err and "Traceback" not in err


def test_an_unknown_point_is_refused(tmp_path: Path) -> None:
    _write_run(tmp_path / "run.csv", 30.1)
    code, _, err = _breakaway(str(PROTOTYPE), str(tmp_path / "run.csv"), "--point", "nowhere")
    assert code == 2 and "no operating point 'nowhere'" in err and "low-flow" in err

"""What a screen of ``simulate`` says: one definition per metric (the largest peak and when it
is first reached, in the summary and in ``--compare`` alike), a value within rounding of zero
as 0, no unit after a dash, no start-up verdict beside a run that has no start-up, and no
number split from its unit at 60 or 80 columns."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from test_data_sheet import split_from_unit
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
RPM = 2 * math.pi / 60


def shown(arguments: list[str], width: int = 80) -> str:
    result = runner.invoke(app, arguments, env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    return result.stdout


def test_no_unit_follows_a_dash() -> None:
    from hydrocreep.report.display import with_unit

    assert with_unit(math.nan, "rpm") == "–" and with_unit(1183.8, "rpm") == "1184 rpm"
    text = shown(["simulate", str(CONFIGS / "prototype.yaml"), "--point", "rated", "--from-steady",
                  "--step", "0.1 s: 20 L/min"])
    assert "– rpm" not in text and "– MPa" not in text and "– %" not in text
    assert "largest peak " in text  # the row is there, its value a dash alone


def test_a_run_without_a_start_up_is_not_compared_with_the_start_up_verdict() -> None:
    text = shown(["simulate", str(CONFIGS / "prototype.yaml"), "--point", "rated", "--from-steady",
                  "--step", "0.1 s: 20 L/min"])
    assert "not compared (this run has no start-up)" in text
    assert "(agrees)" not in text and "(differs)" not in text
    start_up = shown(["simulate", str(CONFIGS / "prototype.yaml"), "--point", "rated"])
    assert "stable (agrees)" in start_up  # a start-up still is (the closed form: stable at 40 L/min)


def test_a_lowest_load_pressure_within_rounding_of_zero_is_shown_as_0() -> None:
    import json

    spec = str(CONFIGS / "flywheel-overdamped.yaml")
    summary = json.loads(shown(["simulate", spec, "-f", "json"]))["summary"]
    # the engine's value is a rounding residue of a swing of megapascals (JSON keeps it, SI)
    assert summary["min_load_pressure"] != 0.0 and abs(summary["min_load_pressure"]) < 1e-9 * summary["pressure_swing"]
    line = next(line for line in shown(["simulate", spec]).splitlines() if "lowest load pressure" in line)
    assert line.split("│")[2].strip() == "0 MPa", line


def test_the_first_time_at_the_largest_peak_is_that_of_the_first_repeat() -> None:
    from hydrocreep.studies.rig import first_at_largest

    # two peaks of one height at 1 s and 3 s, the second sampled 0.1 % higher: the first counts
    time = np.linspace(0.0, 4.0, 4001)
    speed = np.exp(-((time - 1.0) / 0.1) ** 2) + 1.001 * np.exp(-((time - 3.0) / 0.1) ** 2)
    assert first_at_largest(time, speed) == pytest.approx(1.0, abs=0.02)  # within 1 % of the top: +-0.01 s
    assert float(time[np.argmax(speed)]) == pytest.approx(3.0)  # what the comparison reported before


@pytest.fixture(scope="module")
def run_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 'measured' start-up: the simulated low-flow point's trace, 3 % faster."""
    folder = tmp_path_factory.mktemp("rig")
    trace = folder / "trace.csv"
    assert runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--csv", str(trace)]).exit_code == 0
    rows = [line.split(",") for line in trace.read_text().splitlines() if line and not line.startswith("#")][1:]
    run = folder / "run.csv"
    run.write_text("t [s],speed [rad/s]\n" + "".join(f"{r[0]},{1.03 * float(r[1])}\n" for r in rows[::3]))
    return run


@pytest.mark.parametrize("width", [60, 80])
def test_compare_gives_one_definition_per_metric_and_keeps_numbers_with_units(run_file: Path, width: int) -> None:
    text = shown(["simulate", str(CONFIGS / "prototype.yaml"), "--compare", str(run_file)], width)
    assert "peak time" not in text and "peak speed" not in text
    assert text.count("largest peak first at") == 2  # the summary's and the comparison's, one definition
    rows = [line.split("│")[1:-1] for line in text.splitlines() if "largest peak first at" in line]
    (summary,) = [float(cells[1].split()[0]) for cells in rows if len(cells) == 2]
    (simulated,) = [float(cells[2].split()[0]) for cells in rows if len(cells) == 3]
    # the same peak (the first), read on the run's samples (every 3rd of the trace's, ~1.5 ms apart, and a
    # sample within 1 % of the top counts): within 5 ms, not a later repeat (345.5 ms before)
    assert abs(summary - simulated) < 5.0, (summary, simulated)
    assert max(len(line) for line in text.splitlines()) <= width
    assert not split_from_unit(text), split_from_unit(text)


def test_a_range_without_a_count_is_swept_at_round_steps_of_its_unit() -> None:
    from hydrocreep.studies.sweep import axis_from_text

    flows = axis_from_text("load_flow", "10..60 L/min", points=None)
    # 1 L/min steps would give 51 values, more than the 40 a table shows: 2 L/min, 26 values
    assert np.allclose(flows.display_values(), np.arange(10.0, 61.0, 2.0), rtol=1e-12, atol=0)
    assert flows.values[0] == 10 / 60_000 and flows.values[-1] == 60 / 60_000  # the ends as given
    inertias = axis_from_text("transformer.rotor_inertia", "0.001..1 kg*m^2", points=None, log=True)
    decades = [m * 10.0**k for k in (-3, -2, -1) for m in range(1, 10)] + [1.0]  # 1 to 9 times each decade
    assert np.allclose(inertias.display_values(), decades, rtol=1e-12, atol=0)
    pressures = axis_from_text("supply_pressure", "8..21 MPa", points=None)
    assert np.allclose(pressures.display_values(), np.arange(8.0, 21.01, 0.5), rtol=1e-12, atol=0)
    assert len(axis_from_text("load_flow", "10..60 L/min", points=50).values) == 50  # a count still counts


@pytest.mark.parametrize(("param", "text", "log", "count"), [
    ("load_flow", "38..42 L/min", False, 21),  # 38 L/min is 37.99999999999999 back from SI: step 0.2
    ("load_flow", "0.7..2.9 L/min", False, 23),  # step 0.1
    ("supply_pressure", "0.3..0.9 MPa", False, 31),  # step 0.02
    ("transformer.rotor_inertia", "0.3..7 kg*m^2", True, 14),  # 0.3, 0.4, ..., 0.9, then 1 to 7
])
def test_an_end_off_its_round_value_by_an_ulp_is_one_row_not_two(param: str, text: str, log: bool,
                                                               count: int) -> None:
    from hydrocreep.studies.sweep import axis_from_text

    shown_values = axis_from_text(param, text, points=None, log=log).display_values()
    # counted by hand: the round steps between the ends, the ends once each
    assert len(shown_values) == count, shown_values
    gaps = np.diff(np.log(shown_values) if log else shown_values)
    assert gaps.min() > 0.1 * gaps.max(), shown_values  # no near-duplicate beside an end (ratio ~1e-16)


@pytest.mark.parametrize("width", [60, 80])
def test_the_sweep_table_has_a_gate_column(width: int, tmp_path) -> None:
    # the prototype with eleven pistons starts at every rotor angle (tests/conftest.py), so its gate
    # is its margin's (a constant-flow load: a throttle's flow is no parameter to sweep)
    from conftest import STARTING_PROTOTYPE

    spec = tmp_path / "eleven.yaml"
    spec.write_text(STARTING_PROTOTYPE)
    text = shown(["sweep", str(spec), "--param", "load_flow", "--range", "10..60 L/min", "--fidelity", "linear"], width)
    assert "gate" in text and "1.10" in text  # the spec's gate.min_margin
    assert not split_from_unit(text)
    if width == 80:  # a table of value, zeta, Z, Z0, margin, verdict, gate (then one of the floors)
        rows = [[cell.strip() for cell in line.split("│")[1:-1]] for line in text.splitlines()
                if line.startswith("│") and line.count("│") == 8]
        assert [row[0] for row in rows[:3]] == ["10.000", "12.000", "14.000"]  # round steps, no thinning
        assert len(rows) == 26
        for row in rows:
            if row[4] == "1.10":   # 1.0966 at 34 L/min, shown to three digits: either side of the gate
                continue
            passes = row[5] == "stable" and float(row[4]) >= 1.1
            assert row[6] == ("pass" if passes else "FAIL"), row
        assert {row[0]: row[6] for row in rows}["32.000"] == "FAIL"  # stable, margin 1.03
        assert {row[0]: row[6] for row in rows}["36.000"] == "pass"

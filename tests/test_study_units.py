"""``--units`` (and the project config's ``units`` key) on ``nameplate``, ``sweep`` and
``simulate``: each number of the text, Markdown and CSV against the SI value of the command's
own JSON (which the option leaves SI) converted by hand.

The hand factors are the exact definitions (NIST SP 811, Appendix B): 1 psi =
0.45359237 * 9.80665 / 0.0254^2 Pa, 1 US gallon = 231 in^3, 1 rpm = 2 pi / 60 rad/s. The tables
print 4 significant figures (a swept value 5): a table's number is compared with the hand
value rounded the same way; a CSV value to 1e-12 relative (a division apart from the hand value).
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
# one nameplate written in several unit systems and formats is rated once, and each sweep and
# simulation once for its unit systems and formats (tests/conftest.py): the units are the
# writing's, not the study's
pytestmark = pytest.mark.usefixtures("each_rating_once", "each_study_once")
PROTOTYPE = str(CONFIGS / "prototype.yaml")          # low-flow 26 L/min, rated 40 L/min, both 10 MPa, 30 deg
FLYWHEEL = str(CONFIGS / "flywheel-overdamped.yaml")  # every flow stable: lowest stable flow below 0

PSI = 0.45359237 * 9.80665 / 0.0254**2               # [Pa]
GPM = 231 * 0.0254**3 / 60.0                          # [m^3/s]
RPM = 2 * math.pi / 60                                # [rad/s]
#: Each system's unit of a flow, a pressure and a speed, and its size in SI.
SYSTEMS = {"si": (("m^3/s", 1.0), ("Pa", 1.0), ("rad/s", 1.0)),
           "engineering": (("L/min", 1e-3 / 60), ("MPa", 1e6), ("rpm", RPM)),
           "imperial": (("gpm", GPM), ("psi", PSI), ("rpm", RPM))}
#: One rated condition of the prototype, so that a plate is one point's rating (a second or two).
ONE_CONDITION = ("--supply-pressure", "10 MPa", "--swash-angle", "30 deg", "--rows", "2")


def run(*arguments: str) -> str:
    result = runner.invoke(app, list(arguments))
    assert result.exit_code == 0, result.output
    return result.stdout


def four(value: float) -> str:
    """A value as the tables print it, 4 significant figures (decimals from 1e-4 up to 1e6,
    scientific notation above)."""
    magnitude = math.floor(math.log10(abs(value)))
    return f"{value:.3e}" if magnitude >= 6 else f"{value:.{max(3 - magnitude, 0)}f}"


def test_four_rounds_as_a_handbook_does() -> None:
    assert four(10e6) == "1.000e+07" and four(10e6 / PSI) == "1450" and four(40 / 60_000 / GPM) == "10.57" and four(26 / 60_000) == "0.0004333"


@pytest.mark.slow
@pytest.mark.parametrize("system", SYSTEMS)
def test_sweep_table_and_sentence(system: str) -> None:
    (flow_unit, flow_size), _, (speed_unit, speed_size) = SYSTEMS[system]
    arguments = ("sweep", PROTOTYPE, "--param", "load_flow", "--values", "26 L/min, 40 L/min")
    document = json.loads(run(*arguments, "-f", "json", "--units", system))
    rated = document["rows"][1]
    text = run(*arguments, "--units", system)
    row = next(line for line in text.splitlines() if "stable" in line and "│" in line)
    assert f"[{flow_unit}]" in text and f"[{speed_unit}]" in text
    assert four(rated["lowest_stable_speed"] / speed_size) in row
    assert four(rated["lowest_stable_flow"] / flow_size) in row
    shown = 40 / 60_000 / flow_size
    assert f"{shown:.{max(4 - math.floor(math.log10(shown)), 0)}f}" in row   # the swept value, 5 figures
    boundary = document["boundaries"][0]["value"]
    assert f"creeps below load_flow = {boundary / flow_size:.5g} {flow_unit}" in text


@pytest.mark.parametrize("system", SYSTEMS)
def test_sweep_csv(system: str) -> None:
    (flow_unit, flow_size), (pressure_unit, pressure_size), _ = SYSTEMS[system]
    arguments = ("sweep", PROTOTYPE, "--param", "load_flow", "--values", "26 L/min, 40 L/min")
    rows = list(csv.DictReader(io.StringIO(run(*arguments, "-f", "csv", "--units", system))))
    si = json.loads(run(*arguments, "-f", "json"))["rows"][1]
    assert float(rows[1][f"load_flow [{flow_unit}]"]) == pytest.approx(40 / 60_000 / flow_size, rel=1e-12)
    assert float(rows[1][f"steady_load_pressure [{pressure_unit}]"]) == pytest.approx(
        si["steady_load_pressure"] / pressure_size, rel=1e-12)
    assert rows[1]["verdict"] == "stable"


@pytest.mark.slow
def test_sweep_csv_json_stay_si_unless_named() -> None:
    arguments = ("sweep", PROTOTYPE, "--param", "load_flow", "--values", "26 L/min, 40 L/min")
    assert run(*arguments, "-f", "csv") == run(*arguments, "-f", "csv", "--units", "si")
    assert run(*arguments, "-f", "json") == run(*arguments, "-f", "json", "--units", "imperial")
    assert run(*arguments) == run(*arguments, "--units", "engineering")


def test_sweep_lowest_flow_below_zero_is_any_as_in_judge() -> None:
    """Where every flow is stable the table's Q_BL is ``0 (any)``, as judge's is (it printed the
    negative number, -20.89, before)."""
    text = run("sweep", FLYWHEEL, "--param", "load_flow", "--values", "10 L/min, 20 L/min")
    rows = [line for line in text.splitlines() if line.startswith("│")]
    assert len(rows) == 2 and all(line.rstrip("│ ").endswith("0 (any)") for line in rows)


@pytest.mark.slow
def test_the_config_key_sets_a_sweeps_units(tmp_path: Path) -> None:
    spec = tmp_path / "prototype.yaml"
    spec.write_text(Path(PROTOTYPE).read_text())
    (tmp_path / "hydrocreep.toml").write_text('units = "imperial"\n')
    arguments = ("sweep", str(spec), "--param", "load_flow", "--values", "26 L/min, 40 L/min")
    assert "[gpm]" in run(*arguments) and "load_flow [gpm]" in run(*arguments, "-f", "csv")
    given = run(*arguments, "--units", "si")
    assert "[m^3/s]" in given and "[gpm]" not in given   # the command line overrides it
    (tmp_path / "hydrocreep.toml").write_text('units = "metric"\n')
    wrong = runner.invoke(app, list(arguments))
    assert wrong.exit_code == 2 and "hydrocreep.toml:1: units: expected one of si, engineering, imperial" in wrong.stderr


@pytest.mark.slow
@pytest.mark.parametrize("system", SYSTEMS)
def test_nameplate_plate_table_and_csv(system: str) -> None:
    (flow_unit, flow_size), (pressure_unit, pressure_size), (speed_unit, speed_size) = SYSTEMS[system]
    arguments = ("nameplate", PROTOTYPE, *ONE_CONDITION, "--units", system)
    rating = json.loads(run(*arguments, "-f", "json"))["rating"]
    text = run(*arguments)
    plate = next(line for line in text.splitlines() if "Lowest stable flow" in line)
    assert f"{four(rating['lowest_stable_flow'] / flow_size)} {flow_unit}" in plate
    assert f"{four(10e6 / pressure_size)} {pressure_unit}" in plate
    assert f"{four(rating['lowest_stable_speed'] / speed_size)} {speed_unit}" in text
    assert "Q_BL" in text and f"[{flow_unit}]" in text
    markdown = run(*arguments, "-f", "markdown")
    assert f"| Supply pressure | {four(10e6 / pressure_size)} {pressure_unit} |" in markdown
    assert f"lowest stable flow [{flow_unit}]" in markdown
    rows = list(csv.DictReader(io.StringIO(run(*arguments, "-f", "csv"))))
    assert float(rows[0][f"lowest_stable_flow [{flow_unit}]"]) == pytest.approx(
        rating["lowest_stable_flow"] / flow_size, rel=1e-12)


@pytest.mark.slow
def test_nameplate_csv_json_stay_si_unless_named() -> None:
    arguments = ("nameplate", PROTOTYPE, *ONE_CONDITION)
    assert run(*arguments, "-f", "csv") == run(*arguments, "-f", "csv", "--units", "si")
    assert run(*arguments, "-f", "json") == run(*arguments, "-f", "json", "--units", "imperial")
    assert run(*arguments) == run(*arguments, "--units", "engineering")


@pytest.mark.slow
def test_nameplate_any_flow_cell_is_judges() -> None:
    """The per-angle table's cell of a lowest stable flow below 0 is ``0 (any)`` as judge's
    (it was ``0 L/min (any flow)`` under a header already saying [L/min]); the plate's line
    keeps its sentence, in the system's unit."""
    text = run("nameplate", FLYWHEEL, "--rows", "2")
    rows = [line for line in text.splitlines() if line.startswith("│") and "yes" in line]
    assert len(rows) == 2 and all("│ 0 (any) │" in line for line in rows)
    assert "0 L/min (any flow)" in text
    imperial = run("nameplate", FLYWHEEL, "--rows", "2", "--units", "imperial")
    assert "0 gpm (any flow)" in imperial and "L/min" not in imperial


@pytest.mark.parametrize("system", SYSTEMS)
def test_simulate_table_and_trace(system: str, tmp_path: Path) -> None:
    _, (pressure_unit, pressure_size), (speed_unit, speed_size) = SYSTEMS[system]
    arguments = ("simulate", PROTOTYPE, "--model", "stick-slip", "--duration", "0.2 s", "--samples", "50")
    summary = json.loads(run(*arguments, "-f", "json", "--units", system))["summary"]
    text = run(*arguments, "--units", system)
    assert f"{four(summary['steady_speed'] / speed_size)} {speed_unit}" in text
    assert f"{four(summary['pressure_swing'] / pressure_size)} {pressure_unit}" in text
    trace, si_trace = tmp_path / "trace.csv", tmp_path / "si.csv"
    run(*arguments, "--units", system, "--csv", str(trace))
    run(*arguments, "--csv", str(si_trace))
    rows, si_rows = (list(csv.DictReader(io.StringIO(path.read_text()))) for path in (trace, si_trace))
    assert len(rows) == len(si_rows) > 2
    for row, si in zip(rows, si_rows):
        assert float(row[f"load_pressure [{pressure_unit}]"]) == pytest.approx(
            float(si["load_pressure [Pa]"]) / pressure_size, rel=1e-12)
        assert float(row[f"speed [{speed_unit}]"]) == pytest.approx(float(si["speed [rad/s]"]) / speed_size,
                                                                   rel=1e-12, abs=1e-300)


def test_simulate_json_stays_si_and_engineering_is_the_default() -> None:
    arguments = ("simulate", PROTOTYPE, "--model", "stick-slip", "--duration", "0.2 s", "--samples", "50")
    assert run(*arguments, "-f", "json") == run(*arguments, "-f", "json", "--units", "imperial")
    assert run(*arguments) == run(*arguments, "--units", "engineering")

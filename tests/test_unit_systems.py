"""Answers in the user's units: ``--units si|engineering|imperial`` and the config's ``units``
key, in every human format, against values converted by hand.

The hand conversions use the exact definitions (NIST SP 811, Appendix B): 1 psi =
6894.757293168361 Pa, 1 US gallon = 3.785411784 L, 1 lbf*ft = 1.3558179483314004 N*m. So
10 MPa = 1450.377 psi, 40 L/min = 10.567 gpm, 26 L/min = 6.868 gpm (the prototype's points).
The tables print 4 significant figures; the CSV and DataFrame values are compared to 1e-12
relative (a division and a multiplication apart from the hand value).
"""

from __future__ import annotations

import csv
import io
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
# each judgement, study and fit once for the unit systems and formats it is written in
# (tests/conftest.py): the units are the writing's, not the study's
pytestmark = pytest.mark.usefixtures("each_study_once")
PROTOTYPE = str(CONFIGS / "prototype.yaml")          # low-flow 26 L/min, rated 40 L/min, both 10 MPa, 30 deg
FLYWHEEL = str(CONFIGS / "flywheel-overdamped.yaml")  # every flow stable: lowest stable flow below 0

PSI = 0.45359237 * 9.80665 / 0.0254**2               # [Pa]
GPM = 231 * 0.0254**3 / 60.0                          # [m^3/s]
LBF_FT = 0.45359237 * 9.80665 * 12 * 0.0254           # [N*m]


def judge(*arguments: str) -> str:
    result = runner.invoke(app, ["judge", "--fidelity", "linear", "--no-config", *arguments])
    assert result.exit_code in (0, 1), result.output
    return result.stdout


def test_hand_values() -> None:
    """The numbers the other tests read, as a handbook gives them."""
    assert pytest.approx(1450.377, abs=5e-4) == 10e6 / PSI
    assert pytest.approx(10.567, abs=5e-4) == 40 / 60_000 / GPM
    assert pytest.approx(0.737562, abs=5e-7) == 1 / LBF_FT


def test_the_table_of_units_agrees_with_pint() -> None:
    """Each display unit's factor is pint's (an independent source) to 1e-12."""
    from hydrocreep.report.unit_systems import DISPLAY_UNITS
    from hydrocreep.specfile.units import registry

    ureg = registry()
    spelled = {"m^3/rev": "m^3", "in^3/rev": "in^3", "cm^3/rev": "cm^3", "gpm": "gallon/minute", "rpm": "rpm"}
    for si_unit, systems in DISPLAY_UNITS.items():
        for system, unit in systems.items():
            if si_unit == "K":
                continue
            si = ureg.Quantity(1.0, spelled.get(si_unit, si_unit))
            expected = si.to(spelled.get(unit.label, unit.label)).magnitude
            assert unit.from_si(1.0) == pytest.approx(expected, rel=1e-12), (si_unit, system, unit.label)
    kelvin = DISPLAY_UNITS["K"]
    assert kelvin["imperial"].from_si(373.15) == pytest.approx(212.0, abs=1e-9)
    assert kelvin["engineering"].from_si(373.15) == pytest.approx(100.0, abs=1e-9)


def test_engineering_is_todays_output_to_the_byte() -> None:
    """``--units engineering`` is what judge printed before the option existed: the same text."""
    for output_format in ("text", "markdown", "github"):
        assert judge(CONFIGS.as_posix(), "-f", output_format, "--units", "engineering") == judge(
            CONFIGS.as_posix(), "-f", output_format)


def test_csv_and_junit_stay_si_unless_named() -> None:
    assert judge(PROTOTYPE, "-f", "csv", "--units", "si") == judge(PROTOTYPE, "-f", "csv")
    outs = [[out.text for out in ET.fromstring(judge(PROTOTYPE, "-f", "junit", *given)).iter("system-out")
             if " = " in (out.text or "")] for given in ((), ("--units", "si"))]
    assert outs[0] == outs[1] and all(out.endswith("(SI units)") for out in outs[0])
    assert judge(PROTOTYPE, "-f", "json", "--units", "imperial") == judge(PROTOTYPE, "-f", "json")


@pytest.mark.parametrize(("units", "pressure", "flows", "header"), [
    ("si", "1.000e+07", ("0.0004333", "0.0006667"), ("[Pa]", "[m^3/s]", "[rad/s]", "[rad]")),
    ("engineering", "10.00", ("26.00", "40.00"), ("[MPa]", "[L/min]", "[rpm]", "[deg]")),
    ("imperial", "1450", ("6.868", "10.57"), ("[psi]", "[gpm]", "[rpm]", "[deg]")),
])
def test_text_table(units: str, pressure: str, flows: tuple[str, str], header: tuple[str, ...]) -> None:
    text = judge(PROTOTYPE, "--units", units)
    rows = [line for line in text.splitlines() if line.startswith("│ low-flow") or line.startswith("│ rated")]
    assert pressure in rows[0] and flows[0] in rows[0] and flows[1] in rows[1]
    for unit in header:
        assert unit in text


def test_sentences_follow_the_units() -> None:
    """The advice and the load-change sentences give their numbers in the chosen system."""
    text = judge(PROTOTYPE, "--units", "imperial")
    assert "L/min" not in text and "MPa" not in text
    # the prototype's step-down starts from its point's flow: 26 L/min = 6.868 gpm
    assert "from the steady state at 6.868 gpm" in text
    assert "lbf*ft" in text   # the friction torque's advice


@pytest.mark.parametrize("units", ["si", "engineering", "imperial"])
def test_csv_columns_are_in_the_chosen_units(units: str) -> None:
    rows = list(csv.DictReader(io.StringIO(judge(PROTOTYPE, "-f", "csv", "--units", units))))
    label = {"si": ("Pa", "m^3/s"), "engineering": ("MPa", "L/min"), "imperial": ("psi", "gpm")}[units]
    per_unit = {"si": (1.0, 1.0), "engineering": (1e6, 1e-3 / 60), "imperial": (PSI, GPM)}[units]
    pressure = float(rows[1][f"supply_pressure [{label[0]}]"])
    flow = float(rows[1][f"load_flow [{label[1]}]"])
    assert pressure == pytest.approx(10e6 / per_unit[0], rel=1e-12)
    assert flow == pytest.approx(40 / 60_000 / per_unit[1], rel=1e-12)
    assert rows[1]["verdict"] == "stable"


def test_markdown_in_imperial_and_its_special_values() -> None:
    """The Markdown table in psi and gpm, and ``0 (any)`` where every flow is stable, as the
    text table gives it (the Markdown gave the negative number, -20.89, before)."""
    markdown = judge(PROTOTYPE, FLYWHEEL, "-f", "markdown", "--units", "imperial")
    assert "| P_A [psi] | Q_B [gpm] |" in markdown
    rated = next(line for line in markdown.splitlines() if "| rated |" in line)
    assert "| 1450 | 10.57 |" in rated
    flywheel = [line for line in markdown.splitlines() if line.startswith("| Flywheel")]
    assert flywheel and all("| 0 (any) |" in line for line in flywheel)
    default = judge(FLYWHEEL, "-f", "markdown")
    assert all("| 0 (any) |" in line for line in default.splitlines() if line.startswith("| Flywheel"))


@pytest.mark.parametrize("units", ["si", "engineering", "imperial"])
def test_junit_system_out_in_the_chosen_units(units: str, junit_xsd: Path) -> None:
    from lxml import etree

    document = judge(PROTOTYPE, "-f", "junit", "--units", units)
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(etree.fromstring(document.encode()))
    root = ET.fromstring(document)
    out = next(case.find("system-out").text for case in root.iter("testcase") if case.get("name", "").endswith("rated"))
    values = dict(line.split(" = ", 1) for line in out.splitlines() if " = " in line)
    speed = values["steady_speed"]
    import json

    document_json = json.loads(judge(PROTOTYPE, "-f", "json"))
    json_speed = next(p for p in document_json["points"] if p["point"] == "rated")["steady_speed"]
    if units == "si":
        assert float(speed) == pytest.approx(json_speed, rel=1e-5) and out.endswith("(SI units)")
    else:
        number, unit = speed.split()
        assert unit == "rpm" and float(number) == pytest.approx(json_speed * 60 / (2 * math.pi), rel=1e-5)
        assert out.endswith(f"({units} units)")


def test_flywheel_junit_lowest_flow_is_any() -> None:
    out = judge(FLYWHEEL, "-f", "junit", "--units", "engineering")
    assert "lowest_stable_flow = 0 (any)" in out


def test_config_key_sets_the_units(tmp_path: Path) -> None:
    spec = tmp_path / "prototype.yaml"
    spec.write_text(Path(PROTOTYPE).read_text())
    (tmp_path / "hydrocreep.toml").write_text('units = "imperial"\n')
    result = runner.invoke(app, ["judge", "--fidelity", "linear", str(spec)])
    assert "[psi]" in result.stdout and "1450" in result.stdout
    given = runner.invoke(app, ["judge", "--fidelity", "linear", "--units", "si", str(spec)])
    assert "[Pa]" in given.stdout and "[psi]" not in given.stdout   # the command line overrides it


def test_config_key_with_a_wrong_value_is_located(tmp_path: Path) -> None:
    spec = tmp_path / "prototype.yaml"
    spec.write_text(Path(PROTOTYPE).read_text())
    (tmp_path / "hydrocreep.toml").write_text('fidelity = "linear"\nunits = "metric"\n')
    result = runner.invoke(app, ["judge", str(spec)])
    assert result.exit_code == 2
    assert "hydrocreep.toml:2: units: expected one of si, engineering, imperial, not 'metric'" in result.stderr


def test_an_unknown_system_is_refused() -> None:
    result = runner.invoke(app, ["judge", "--units", "metric", PROTOTYPE])
    assert result.exit_code == 2 and "--units" in result.stderr


def test_dataframe_in_units() -> None:
    pytest.importorskip("pandas")
    import hydrocreep
    from hydrocreep.errors import HydrocreepError

    judged = hydrocreep.judge(PROTOTYPE)
    si, imperial = judged.to_dataframe(), judged.to_dataframe(units="imperial")
    assert si.loc["rated", "supply_pressure"] == pytest.approx(10e6, rel=1e-15)
    assert imperial.loc["rated", "supply_pressure"] == pytest.approx(10e6 / PSI, rel=1e-12)
    assert imperial.loc["rated", "load_flow"] == pytest.approx(40 / 60_000 / GPM, rel=1e-12)
    assert imperial.loc["rated", "coulomb_torque"] == pytest.approx(si.loc["rated", "coulomb_torque"] / LBF_FT,
                                                                    rel=1e-12)
    assert imperial.attrs["units"]["supply_pressure"] == "psi" and si.attrs["units"]["supply_pressure"] == "Pa"
    assert imperial.loc["rated", "verdict"] == si.loc["rated", "verdict"]
    engineering = judged.to_dataframe(units="engineering")
    assert engineering.loc["low-flow", "load_flow"] == pytest.approx(26.0, rel=1e-12)
    assert engineering.attrs["units"]["swash_angle"] == "deg"
    with pytest.raises(HydrocreepError, match="units"):
        judged.to_dataframe(units="metric")


def test_uncertainty_text_in_imperial() -> None:
    """The study's table and sentences in gpm, the values the JSON gives (SI) converted by hand."""
    import json

    spec = str(CONFIGS / "prototype-tolerances.yaml")
    arguments = ["uncertainty", spec, "--samples", "500"]
    document = json.loads(runner.invoke(app, [*arguments, "-f", "json"]).stdout)
    text = runner.invoke(app, [*arguments, "--units", "imperial"], env={"COLUMNS": "120"}).stdout
    point = document["points"][0]
    flow = point["lowest_stable_flow_quantiles"]["0.99"] / GPM
    assert "[gpm]" in text and "L/min" not in text
    import re

    shown = re.search(rf"{point['point']}: 99 % of units run without creep above ([0-9.]+) gpm", text)
    assert shown is not None and float(shown.group(1)) == pytest.approx(flow, rel=5e-3)   # 3 significant figures


@pytest.mark.slow
def test_fit_text_in_imperial() -> None:
    """The fitted coefficients in lbf*ft and lb*ft^2 (hand: 30.1 N*m = 22.201 lbf*ft, 0.01 kg*m^2 =
    0.2373 lb*ft^2, the spec's values), the fitted ones the JSON's (SI) converted; the default
    stays SI, as it was."""
    import json

    arguments = ["fit", PROTOTYPE, str(CONFIGS.parent / "docs" / "rig" / "prototype-low-flow-synthetic.csv"),
                 "--params", "T_s,J", "--breakaway-time", "50 ms"]
    document = json.loads(runner.invoke(app, [*arguments, "-f", "json"]).stdout)
    text = runner.invoke(app, [*arguments, "--units", "imperial"], env={"COLUMNS": "120"}).stdout
    row = next(line for line in text.splitlines() if "static_friction_torque" in line and "│" in line)
    cells = [cell.strip() for cell in row.split("│")]
    assert cells[2] == "22.201" and cells[5] == "lbf*ft" and "fitted coefficients (imperial units)" in text
    fitted = document["parameters"]["transformer.static_friction_torque"]["value"]
    assert float(cells[3]) == pytest.approx(fitted / LBF_FT, rel=5e-5)   # 5 significant figures
    inertia = next(line for line in text.splitlines() if "rotor_inertia" in line and "│" in line)
    assert "0.2373" in inertia and "lb*ft^2" in inertia
    default = runner.invoke(app, arguments, env={"COLUMNS": "120"}).stdout
    assert "fitted coefficients (SI)" in default and "N*m" in default and "rpm" in default


def test_sarif_messages_follow_the_units() -> None:
    """A CI annotation's sentence in the chosen units (2.882 MPa = 418.0 psi, the light rotor's
    breakaway pressure), the document still valid SARIF."""
    from conftest import validate_sarif

    light = str(CONFIGS / "light-rotor.yaml")
    default = validate_sarif(judge(light, "-f", "sarif"))
    imperial = validate_sarif(judge(light, "-f", "sarif", "--units", "imperial"))
    messages = [r["message"]["text"] for r in imperial["runs"][0]["results"]]
    assert any(f"at the breakaway pressure {2.882e6 / PSI:.4g} psi" in m for m in messages)
    assert any("at the breakaway pressure 2.882 MPa" in r["message"]["text"] for r in default["runs"][0]["results"])


@pytest.mark.slow
def test_the_config_key_sets_the_units_of_uncertainty_and_fit(tmp_path: Path) -> None:
    """A project config's ``units = "imperial"`` beside the spec: uncertainty's table in gpm, fit's
    coefficients in lbf*ft (as --units imperial gives them); --units on the command line wins."""
    spec = tmp_path / "prototype-tolerances.yaml"
    spec.write_text((CONFIGS / "prototype-tolerances.yaml").read_text())
    plain = tmp_path / "prototype.yaml"
    plain.write_text(Path(PROTOTYPE).read_text())
    (tmp_path / "hydrocreep.toml").write_text('units = "imperial"\n')
    study = ["uncertainty", str(spec), "--samples", "500", "--fidelity", "linear"]
    assert "[gpm]" in runner.invoke(app, study, env={"COLUMNS": "120"}).stdout
    assert "[gpm]" not in runner.invoke(app, [*study, "--units", "si"], env={"COLUMNS": "120"}).stdout
    fitted = runner.invoke(app, ["fit", str(plain), str(CONFIGS.parent / "docs" / "rig" / "prototype-low-flow-synthetic.csv"),
                                 "--params", "T_s", "--breakaway-time", "50 ms"], env={"COLUMNS": "120"}).stdout
    assert "fitted coefficients (imperial units)" in fitted and "lbf*ft" in fitted

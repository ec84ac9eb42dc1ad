"""``hydrocreep fit-map``: C_s, C_d and C_f fitted to steady-state maps.

The maps are made here, independently of the package: the port displacements of Eq. 1 and the
steady state of Eq. 4, 5, 8, 10 and 12 (omega' = 0, dP_B/dt = 0), a 2x2 linear system in
(omega, P_B) solved with numpy for each (swash angle, P_A, Q_B, oil temperature). The oil's
viscosity is taken at the two temperatures the spec gives its kinematic viscosity at, where
the Walther law of the spec passes through the datasheet values themselves (mu = rho nu).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from typer.testing import CliRunner

from hydrocreep.cli.app import app
from hydrocreep.studies.steady_map import SteadyMap

runner = CliRunner()

LEAKAGE, VISCOUS, MECHANICAL = ("transformer.loss_coefficients.leakage", "transformer.loss_coefficients.viscous",
                                "transformer.loss_coefficients.mechanical")
#: The coefficients the maps are made with (the spec below says 4.26e-9, 2.35e4, 0.0537).
TRUTH = {LEAKAGE: 6e-9, VISCOUS: 3e4, MECHANICAL: 0.04}
#: The oil: kinematic viscosity [m^2/s] at two temperatures [degC] (SAE J746's 49 and 82 degC), 870 kg/m^3.
OIL = {49.0: 30e-6, 82.0: 10e-6}
DENSITY = 870.0

SPEC = """\
name: mapped machine
transformer:
  pistons: 9
  piston_diameter: 20 mm
  pitch_radius: 35 mm
  swash_inclination: 15 deg
  port_wrap_angles: {A: 120 deg, B: 120 deg, T: 120 deg}
  rotor_inertia: 0.01 kg*m^2
  fluid_volume: 1 L
  static_friction_torque: 30.1 N*m
  coulomb_friction_torque: 2 N*m
  loss_coefficients:
    viscous: 2.35e4
    mechanical: 0.0537
    leakage: 4.26e-9
fluid:
  kinematic_viscosity: {49 degC: 30 mm^2/s, 82 degC: 10 mm^2/s}
  density: 870 kg/m^3
  bulk_modulus: 1.7 GPa
operating_points:
  - {name: low-flow, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: 26 L/min, temperature: 49 degC}
"""
HEADER = ("swash_angle [deg],supply_pressure [MPa],load_pressure [MPa],speed [rpm],load_flow [L/min],"
          "temperature [degC]")


def displacements(delta_deg: float) -> tuple[float, float]:
    """|V_A|, |V_B| [m^3/rev] of Eq. 1 for the spec's geometry (three ports of 120 deg)."""
    k = 2 * (math.pi * 0.020**2 / 4) * 9 * 0.035 * math.tan(math.radians(15))
    delta = math.radians(delta_deg)
    return k * math.sin(math.radians(60)) * math.sin(delta), k * math.sin(math.radians(60)) * math.sin(math.radians(60) + delta)


def steady_state(delta_deg: float, P_A: float, Q_B: float, mu: float, C_s: float, C_d: float, C_f: float) -> tuple[float, float]:
    """(omega [rad/s], P_B [Pa]) where Eq. 12 and Eq. 10 are at rest:
    a P_A (1 - C_f) - b P_B (1 + C_f) - C_d mu omega (a + b) = 0 and omega b/2pi - C_s b P_B/(2pi mu) = Q_B."""
    a, b = displacements(delta_deg)
    matrix = np.array([[C_d * mu * (a + b), b * (1 + C_f)], [b / (2 * math.pi), -C_s * b / (2 * math.pi * mu)]])
    omega, P_B = np.linalg.solve(matrix, [a * P_A * (1 - C_f), Q_B])
    return float(omega), float(P_B)


def map_rows(truth: dict[str, float] = TRUTH, temperatures: tuple[float, ...] = (49.0, 82.0)) -> list[tuple[float, ...]]:
    """(delta [deg], P_A [MPa], P_B [MPa], n [rpm], Q_B [L/min], T [degC]) over a grid of 36 steady
    states per temperature."""
    rows = []
    for temperature in temperatures:
        mu = DENSITY * OIL[temperature]
        for delta in (20.0, 35.0, 50.0, 65.0):
            for P_A in (5e6, 10e6, 20e6):
                for flow in (10.0, 30.0, 60.0):
                    omega, P_B = steady_state(delta, P_A, flow / 60000, mu, truth[LEAKAGE], truth[VISCOUS],
                                              truth[MECHANICAL])
                    rows.append((delta, P_A / 1e6, P_B / 1e6, omega * 30 / math.pi, flow, temperature))
    return rows


def write_map(path: Path, rows: list[tuple[float, ...]], header: str = HEADER, date: str | None = "2026-11-02") -> Path:
    lines = ([f"# date: {date}"] if date else []) + [header] + [",".join(repr(float(x)) for x in row) for row in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


@pytest.fixture
def spec(tmp_path: Path) -> Path:
    path = tmp_path / "machine.yaml"
    path.write_text(SPEC, encoding="utf-8")
    return path


def _validator() -> jsonschema.Draft202012Validator:
    from hydrocreep.report.envelope import output_schema

    return jsonschema.Draft202012Validator(output_schema(), format_checker=jsonschema.Draft202012Validator.FORMAT_CHECKER)


def test_a_noise_free_map_at_two_temperatures_gives_back_its_coefficients(spec: Path, tmp_path: Path) -> None:
    # two files, one per temperature, fitted jointly through the spec's viscosity law; 1e-6
    # relative: the balances hold to rounding, so only the solver's rounding is left (~1e-13)
    hot, cold = (write_map(tmp_path / f"map-{t:g}.csv", map_rows(temperatures=(t,))) for t in (49.0, 82.0))
    result = runner.invoke(app, ["fit-map", str(spec), str(hot), str(cold), "--format", "json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert list(_validator().iter_errors(document)) == []
    assert document["command"] == "fit-map"
    for path, truth in TRUTH.items():
        entry = document["parameters"][path]
        assert entry["value"] == pytest.approx(truth, rel=1e-6)
        assert entry["stderr"] > 0 and entry["unit"] == "1"
    assert [m["temperatures"] for m in document["maps"]] == [[322.15], [355.15]]
    assert document["goodness_of_fit"]["balances"] == 2 * 72 and document["goodness_of_fit"]["describes_map"]
    leak = document["maps"][0]
    assert leak["measured_leakage"] == pytest.approx(leak["model_leakage"], rel=1e-6)


def test_the_api_fits_a_chosen_coefficient_and_holds_the_others(spec: Path, tmp_path: Path) -> None:
    from hydrocreep.studies.map_fit import fit_maps
    from hydrocreep.studies.steady_map import read_map

    # the map's C_d, C_f are the spec's: fitting C_s alone uses the flow balances only
    truth = {**TRUTH, VISCOUS: 2.35e4, MECHANICAL: 0.0537}
    steady = read_map(write_map(tmp_path / "map.csv", map_rows(truth)))
    fit = fit_maps(str(spec), [steady], ["C_s"])
    assert fit.parameters == [LEAKAGE] and fit.balances == 72
    assert fit.values[0] == pytest.approx(TRUTH[LEAKAGE], rel=1e-6)
    with pytest.raises(Exception, match="a steady map identifies C_s, C_d and C_f"):
        fit_maps(str(spec), [steady], ["T_s"])


def noisy(steady: SteadyMap, rng: np.random.Generator) -> SteadyMap:
    """The map with Gaussian errors of 1 sigma: 2 % on the flow, 1 % on the speed and on each pressure."""
    n = steady.rows
    return dataclasses.replace(steady, supply_pressure=steady.supply_pressure * (1 + 0.01 * rng.standard_normal(n)),
                               load_pressure=steady.load_pressure * (1 + 0.01 * rng.standard_normal(n)),
                               speed=steady.speed * (1 + 0.01 * rng.standard_normal(n)),
                               load_flow=steady.load_flow * (1 + 0.02 * rng.standard_normal(n)))


@pytest.mark.slow
def test_standard_errors_are_calibrated_over_400_noisy_maps(spec: Path, tmp_path: Path) -> None:
    from hydrocreep.studies.map_fit import fit_maps, parse_uncertainty
    from hydrocreep.studies.steady_map import read_map

    steady = read_map(write_map(tmp_path / "map.csv", map_rows()))
    stated = parse_uncertainty("flow=2%,speed=1%,pressure=1%")
    rng = np.random.default_rng(20261223)
    maps = 400
    pulls = []
    for _ in range(maps):
        fit = fit_maps(str(spec), [noisy(steady, rng)], ["C_s", "C_d", "C_f"], stated)
        pulls.append([(value - TRUTH[path]) / error for path, value, error in zip(fit.parameters, fit.values, fit.stderr)])
    inside = np.mean(np.abs(np.array(pulls)) < 2.0, axis=0)
    # a calibrated standard error puts 95.45 % of the fits within 2 of them; over 400 maps the
    # fraction scatters by sqrt(0.9545 * 0.0455 / 400) = 1.04 %, so 3 of those (3.1 %) is the
    # tolerance of each coefficient's fraction
    assert np.all(np.abs(inside - 0.9545) < 3 * math.sqrt(0.9545 * 0.0455 / maps)), inside
    # and the scatter of the pulls is 1 within its own sampling error (1/sqrt(2 x 400) = 3.5 %, x 3)
    assert np.all(np.abs(np.std(np.array(pulls), axis=0) - 1.0) < 3 / math.sqrt(2 * maps))


def test_a_map_scattered_beyond_its_stated_uncertainty_says_so(spec: Path, tmp_path: Path) -> None:
    from hydrocreep.studies.map_fit import fit_maps, parse_uncertainty
    from hydrocreep.studies.steady_map import read_map

    rng = np.random.default_rng(7)
    steady = noisy(read_map(write_map(tmp_path / "map.csv", map_rows())), rng)
    # stated ten times smaller than the scatter: chi-square ~ 100 per degree of freedom
    fit = fit_maps(str(spec), [steady], ["C_s", "C_d", "C_f"],
                   parse_uncertainty("flow=0.2%,speed=0.1%,pressure=0.1%"))
    assert fit.reduced_chi_square > 20 and not fit.describes_map
    from hydrocreep.report.map_fit import map_fit_warning

    assert "does not describe the map" in (map_fit_warning(fit) or "")


def test_a_coefficient_pushed_below_zero_ends_at_its_bound_without_a_standard_error(spec: Path, tmp_path: Path) -> None:
    # a map made with C_f = -0.02 (no machine's): the fit stops at C_f = 0
    path = write_map(tmp_path / "map.csv", map_rows({**TRUTH, MECHANICAL: -0.02}))
    result = runner.invoke(app, ["fit-map", str(spec), str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["at_bound"][MECHANICAL] is True and document["parameters"][MECHANICAL]["stderr"] is None
    assert document["parameters"][MECHANICAL]["value"] == 0.0
    assert MECHANICAL not in document["identifiable"] and "ended at a bound" in document["goodness_of_fit"]["warning"]
    assert list(_validator().iter_errors(document)) == []


def test_write_puts_the_values_in_the_spec_with_their_provenance(spec: Path, tmp_path: Path) -> None:
    from hydrocreep.specfile.loader import load_spec

    path = write_map(tmp_path / "bench.csv", map_rows())
    fitted = tmp_path / "fitted.yaml"
    result = runner.invoke(app, ["fit-map", str(spec), str(path), "--write", str(fitted)])
    assert result.exit_code == 0, result.output
    text = fitted.read_text(encoding="utf-8")
    assert "fitted to the steady map bench.csv (measured 2026-11-02) on " in text
    assert "reduced chi-square" in text and "pistons: 9" in text
    t = load_spec(fitted).spec.transformer
    assert t.loss_coefficients.leakage == pytest.approx(TRUTH[LEAKAGE], rel=1e-5)
    assert t.loss_coefficients.viscous == pytest.approx(TRUTH[VISCOUS], rel=1e-5)
    again = runner.invoke(app, ["fit-map", str(spec), str(path), "--write", str(fitted)])
    assert again.exit_code == 2  # nothing the user owns is overwritten without --force


def test_a_row_outside_the_viscosity_law_is_refused_with_its_line(spec: Path, tmp_path: Path) -> None:
    rows = map_rows()
    rows[5] = (*rows[5][:5], 250.0)  # 250 degC: beyond the flash point the law is taken to hold to
    path = write_map(tmp_path / "map.csv", rows)
    result = runner.invoke(app, ["fit-map", str(spec), str(path)])
    assert result.exit_code == 2
    # the date line, the header, then the rows: row 6 is line 8
    assert f"{path}:8" in result.output and "temperature 250 degC is outside" in result.output


@pytest.mark.parametrize(("header", "change", "message"), [
    (HEADER.replace("temperature [degC]", "T_oil [degC]"), None, "no temperature column"),
    (HEADER.replace("speed [rpm],", "speed [MPa],"), None, "column 'speed [MPa]'"),
    (HEADER.replace("load_flow [L/min],", ""), "drop", "no load_flow column"),
    (HEADER, "stop", "a steady state of a turning rotor has a positive speed"),
    (HEADER, "swash", "swash_angle: the model needs 0 < delta < 120 deg"),
])
def test_bad_maps_say_file_and_line(spec: Path, tmp_path: Path, header: str, change: str | None, message: str) -> None:
    rows = map_rows(temperatures=(49.0,))
    if change == "drop":
        rows = [row[:4] + row[5:] for row in rows]
    elif change == "stop":
        rows[2] = (*rows[2][:3], 0.0, *rows[2][4:])
    elif change == "swash":
        rows[2] = (130.0, *rows[2][1:])
    path = write_map(tmp_path / "map.csv", rows, header)
    result = runner.invoke(app, ["fit-map", str(spec), str(path)])
    assert result.exit_code == 2 and message in result.output, result.output
    assert str(path) in result.output and "Traceback" not in result.output


def test_a_temperature_beside_one_viscosity_is_not_silently_ignored(tmp_path: Path) -> None:
    one = tmp_path / "one.yaml"
    one.write_text(SPEC.replace("  kinematic_viscosity: {49 degC: 30 mm^2/s, 82 degC: 10 mm^2/s}\n  density: 870 kg/m^3\n",
                                "  viscosity: 26.1 mPa*s\n").replace(", temperature: 49 degC", ""), encoding="utf-8")
    path = write_map(tmp_path / "map.csv", map_rows(temperatures=(49.0,)))
    result = runner.invoke(app, ["fit-map", str(one), str(path)])
    assert result.exit_code == 2 and f"{path}:2" in result.output and "would be ignored" in result.output
    # without the column, the spec's one viscosity (870 kg/m^3 x 30 mm^2/s) is every row's
    bare = write_map(tmp_path / "bare.csv", [row[:5] for row in map_rows(temperatures=(49.0,))],
                     HEADER.removesuffix(",temperature [degC]"))
    result = runner.invoke(app, ["fit-map", str(one), str(bare), "--format", "json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["parameters"][LEAKAGE]["value"] == pytest.approx(TRUTH[LEAKAGE], rel=1e-6)


def test_any_unit_of_the_right_dimension_reads_the_same_map(spec: Path, tmp_path: Path) -> None:
    rows = map_rows()
    si = [(math.radians(d), pa * 10, pb * 10, n * math.pi / 30, q / 60000, t + 273.15) for d, pa, pb, n, q, t in rows]
    header = "delta [rad];P_A [bar];P_B [bar];omega [rad/s];Q_B [m^3/s];temperature [K]"
    path = tmp_path / "si.csv"
    path.write_text(header + "\n" + "\n".join(";".join(repr(x) for x in row) for row in si) + "\n", encoding="utf-8")
    result = runner.invoke(app, ["fit-map", str(spec), str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    for key, truth in TRUTH.items():
        assert document["parameters"][key]["value"] == pytest.approx(truth, rel=1e-6)
    assert document["maps"][0]["date"] is None


@pytest.mark.parametrize(("option", "message"), [
    ("flow=2", "is not a percentage"), ("flux=2%", "is not QUANTITY=VALUE"), ("flow=2%,flow=1%", "given twice"),
    ("pressure=1 L/min", "a pressure"), ("flow=0%,speed=0%", "no uncertainty of flow or speed"),
])
def test_a_bad_uncertainty_is_named(spec: Path, tmp_path: Path, option: str, message: str) -> None:
    path = write_map(tmp_path / "map.csv", map_rows())
    result = runner.invoke(app, ["fit-map", str(spec), str(path), "--uncertainty", option])
    assert result.exit_code == 2 and message in result.output, result.output


def test_the_supply_and_tank_flows_give_the_flow_no_port_accounts_for(spec: Path, tmp_path: Path) -> None:
    rows = map_rows(temperatures=(49.0,))
    # Q_A = Q_B + Q_T + 0.5 L/min of drain on every row
    extended = [(*row, row[4] + 3.0 + 0.5, 3.0) for row in rows]
    path = write_map(tmp_path / "map.csv", extended, HEADER + ",Q_A [L/min],Q_T [L/min]")
    result = runner.invoke(app, ["fit-map", str(spec), str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["maps"][0]["unaccounted_flow"] == pytest.approx(0.5 / 60000, rel=1e-9)


def test_the_derived_displacements_are_the_flow_speed_slopes_of_eq_1(spec: Path, tmp_path: Path) -> None:
    # a noise-free map with port A's flow omega a/2pi: each swash angle's lines give Eq. 1's
    # displacements (this file's own), the leakage term taken off by the P_B/mu regressor
    rows = [(*row, row[3] * math.pi / 30 * displacements(row[0])[0] / (2 * math.pi) * 60_000) for row in map_rows()]
    path = write_map(tmp_path / "map.csv", rows, HEADER + ",supply_flow [L/min]")
    result = runner.invoke(app, ["fit-map", str(spec), str(path), "--displacement", "--format", "json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert list(_validator().iter_errors(document)) == []
    found = {(d["port"], round(math.degrees(d["swash_angle"]), 6)): d for d in document["displacements"]}
    assert len(found) == 8
    for (port, angle), entry in found.items():
        a, b = displacements(angle)
        assert entry["displacement"] == pytest.approx(a if port == "A" else b, rel=1e-9)
        assert entry["geometric_displacement"] == pytest.approx(a if port == "A" else b, rel=1e-12)
        assert entry["rows"] == 18 and entry["displacement_stderr"] > 0
    without = runner.invoke(app, ["fit-map", str(spec), str(path), "--format", "json"])
    assert json.loads(without.stdout)["displacements"] is None


def test_a_swash_angle_of_two_rows_draws_no_flow_speed_line(spec: Path, tmp_path: Path) -> None:
    rows = map_rows()
    rows[0] = (22.0, *rows[0][1:])   # one row alone at 22 deg (not a steady state of it, but read)
    path = write_map(tmp_path / "map.csv", rows)
    result = runner.invoke(app, ["fit-map", str(spec), str(path), "--displacement"])
    assert result.exit_code == 2 and "1 row(s) at the swash angle 22 deg" in result.output, result.output


def test_the_library_fits_a_map_as_the_command_does(spec: Path, tmp_path: Path) -> None:
    import hydrocreep
    from hydrocreep.errors import ArgumentError

    path = write_map(tmp_path / "map.csv", map_rows())
    fitted = hydrocreep.fit_map(str(spec), str(path), "C_s,C_d,C_f", "flow=2%,speed=1%,pressure=1%")
    assert fitted.values == pytest.approx([TRUTH[LEAKAGE], TRUTH[VISCOUS], TRUTH[MECHANICAL]], rel=1e-6)
    assert repr(fitted).startswith("<MapFit leakage = 6e-09 +/- ")
    assert list(fitted.to_dataframe().index) == [LEAKAGE, VISCOUS, MECHANICAL]
    document = json.loads(runner.invoke(app, ["fit-map", str(spec), str(path), "--format", "json"]).stdout)
    assert [document["parameters"][p]["value"] for p in fitted.parameters] == fitted.values  # the same numbers
    for arguments, name in (((str(spec), 3), "maps"), ((str(spec), str(path), 5), "parameters"),
                            ((str(spec), str(path), "C_s", 0.02), "uncertainty")):
        with pytest.raises(ArgumentError, match=name):
            hydrocreep.fit_map(*arguments)


def test_fewer_balances_than_coefficients_are_refused(spec: Path, tmp_path: Path) -> None:
    # one row gives two balances: three coefficients cannot be told from them, and a
    # pseudo-inverse would have called each of them identifiable
    path = write_map(tmp_path / "one.csv", map_rows(temperatures=(49.0,))[:1])
    result = runner.invoke(app, ["fit-map", str(spec), str(path)])
    assert result.exit_code == 2 and "2 balance(s) of 1 row(s) for 3 coefficients" in result.output, result.output
    assert runner.invoke(app, ["fit-map", str(spec), str(path), "--params", "C_s"]).exit_code == 0

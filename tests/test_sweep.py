"""Parameter sweeps: the monotonicity facts of Eq. 16, 33 and 34 (checked on the solver, not
copied from the paper's sentences), boundaries against the closed-form Q_BL and the nameplate,
and the command's outputs."""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, DEG
from hydrocreep.cli.app import app
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.design import OperatingConditions
from hydrocreep.report.sweep import boundary_text
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.nameplate import nameplate_rating
from hydrocreep.studies.sweep import SweepError, axis_from_text, run_sweep

SPEC = load_spec(CONFIGS / "prototype.yaml").spec


def sweep(path: str, text: str, points: int = 41, log: bool = False, point: str | None = None,
          fidelity: str = "nonlinear"):
    return run_sweep(SPEC, [axis_from_text(path, text, points=points, log=log)], point=point, fidelity=fidelity)


@pytest.mark.parametrize("path, text, log, trend", [
    ("swash_angle", "5 deg..110 deg", False, "falls"),
    ("transformer.loss_coefficients.viscous", "1e2..1e5", True, "falls"),
    ("transformer.loss_coefficients.mechanical", "0..0.5", False, "rises"),      # paper: falls
    ("transformer.loss_coefficients.leakage", "1e-10..1e-7", True, "falls"),     # paper: rises
    ("transformer.rotor_inertia", "1e-4 kg*m^2..1 kg*m^2", True, "rises then falls"),
    ("transformer.fluid_volume", "0.01 L..100 L", True, "rises then falls"),
    ("fluid.bulk_modulus", "0.01 GPa..100 GPa", True, "rises then falls"),
    ("fluid.viscosity", "1 mPa*s..1000 mPa*s", True, "rises then falls"),
])
def test_threshold_trends_follow_the_equations(path: str, text: str, log: bool, trend: str) -> None:
    threshold = sweep(path, text, points=61, log=log).assessment.creep_threshold
    steps = np.diff(threshold)
    if trend == "falls":
        assert np.all(steps < 0)
    elif trend == "rises":
        assert np.all(steps > 0)
    else:
        peak = int(np.argmax(threshold))
        assert 0 < peak < len(threshold) - 1
        assert np.all(steps[:peak] > 0) and np.all(steps[peak:] < 0)


@pytest.mark.parametrize("path, text", [("load_flow", "1 L/min..100 L/min"), ("supply_pressure", "9 MPa..30 MPa"),
                                        ("swash_angle", "31 deg..90 deg")])
def test_creep_index_rises_with_flow_pressure_and_swash_angle(path: str, text: str) -> None:
    # Eq. 34 / Fig. 10: Z grows with Q_B, P_A and delta (below 31 deg this point does not break away)
    assert np.all(np.diff(sweep(path, text).assessment.creep_index) > 0)


def test_creep_index_falls_with_swash_angle_beyond_90_degrees() -> None:
    # With omega_n ~ b and omega_0 ~ (2 pi Q_B + a P_A C_s/mu)/b, Z ~ 2 pi Q_B + a P_A C_s/mu
    # follows a = |V_A| ~ sin(delta): it peaks at 90 deg, where the paper's "Z increases with
    # delta" stops holding.
    Z = sweep("swash_angle", "80 deg..115 deg", points=71).assessment.creep_index
    peak = int(np.argmax(Z))
    assert 80 + 35 * peak / 70 == pytest.approx(90, abs=2.0)
    assert np.all(np.diff(Z[peak:]) < 0)


def test_load_flow_boundary_is_the_lowest_stable_flow() -> None:
    result = sweep("load_flow", "5 L/min..60 L/min", points=12, fidelity="linear")   # Eq. 36's boundary
    (boundary,) = result.boundaries()
    point = SPEC.operating_points[0]
    expected = float(assess_points(SPEC.transformer_design(), SPEC.fluid_properties(),
                            OperatingConditions(point.swash_angle, point.supply_pressure, 0.0)).lowest_stable_flow)
    # 60 bisection steps of a 5 L/min bracket: far below 1e-9 relative
    assert boundary.value == pytest.approx(expected, rel=1e-9)
    assert boundary_text(boundary) == f"creeps below load_flow = {expected * 60000:.3f} L/min"


def test_supply_pressure_boundary_is_the_breakaway_pressure() -> None:
    (boundary,) = sweep("supply_pressure", "5 MPa..25 MPa").boundaries()
    a = abs(float(assess_points(SPEC.transformer_design(), SPEC.fluid_properties(),
                         OperatingConditions(30 * DEG, 1e7, 0.0)).displacement_A))
    assert boundary.below.value == "no-breakaway" and boundary.above.value == "creeps"
    assert boundary.value == pytest.approx(2 * np.pi * 30.1 / a, rel=1e-9)


def test_two_dimensional_boundary_agrees_with_the_nameplate() -> None:
    flows = axis_from_text("load_flow", "5 L/min..80 L/min", points=40)
    pressures = axis_from_text("supply_pressure", values_text="9 MPa, 12 MPa, 16 MPa, 21 MPa")
    result = run_sweep(SPEC, [flows, pressures], fidelity="linear")
    assert result.assessment.shape == (40, 4)
    boundaries = {b.value2: b.value for b in result.boundaries()}
    assert len(boundaries) == 4
    for P, flow in boundaries.items():
        rating = nameplate_rating(SPEC.transformer_design(), SPEC.fluid_properties(), supply_pressure_range=(P, P),
                                  swash_angle_range=(30 * DEG, 30 * DEG), rows=2, fidelity="linear")
        assert flow == pytest.approx(rating.lowest_stable_flow, rel=1e-9)


def test_sweep_errors_are_clear() -> None:
    with pytest.raises(SweepError, match=r"did you mean 'transformer\.rotor_inertia'"):
        axis_from_text("transformer.rotor_inerta", "1 kg*m^2..2 kg*m^2")
    with pytest.raises(SweepError, match="has no unit"):
        axis_from_text("load_flow", "5..6")
    with pytest.raises(SweepError, match=r"'A\.\.B'"):
        axis_from_text("load_flow", "5 L/min-6 L/min")
    with pytest.raises(SweepError, match="narrow the range"):
        sweep("swash_angle", "10 deg..170 deg")
    with pytest.raises(SweepError, match="no operating point 'nope'"):
        sweep("load_flow", "5 L/min..6 L/min", point="nope")
    with pytest.raises(SweepError, match="whole numbers"):
        axis_from_text("transformer.pistons", "3..10", points=4)


def cli(*arguments: str):
    return CliRunner().invoke(app, ["sweep", str(CONFIGS / "prototype.yaml"), *arguments])


def test_cli_json_rows_carry_judge_keys_in_si() -> None:
    result = cli("--param", "load_flow", "--range", "10 L/min..50 L/min", "--points", "5", "--format", "json")
    document = json.loads(result.stdout)
    assert [row["value"] for row in document["rows"]] == pytest.approx(np.linspace(10, 50, 5) / 60000)
    assert {"verdict", "damping_ratio", "creep_index", "creep_threshold", "margin", "lowest_stable_speed",
            "lowest_stable_flow"} <= set(document["rows"][0])
    assert document["boundaries"][0]["below"] == "creeps"


def test_cli_csv_file_has_every_row_and_the_table_is_thinned(tmp_path) -> None:
    target = tmp_path / "sweep.csv"
    result = cli("--param", "transformer.rotor_inertia", "--range", "1e-3 kg*m^2..1 kg*m^2", "--log",
                 "--points", "300", "--csv", str(target))
    assert result.exit_code == 0
    assert "of 300 values shown" in result.stdout
    assert "creeps below transformer.rotor_inertia" in result.stdout
    rows = list(csv.DictReader(io.StringIO(target.read_text())))
    # the swept column is named by its field and SI unit, not "value"
    assert len(rows) == 300 and float(rows[0]["transformer.rotor_inertia [kg*m^2]"]) == pytest.approx(1e-3)


def test_cli_two_dimensional_map_and_bad_input() -> None:
    result = cli("--param", "load_flow", "--range", "5 L/min..60 L/min", "--param2", "supply_pressure",
                 "--values2", "10 MPa, 20 MPa", "--format", "json")
    assert {row["value2"] for row in json.loads(result.stdout)["rows"]} == {1e7, 2e7}
    bad = cli("--param", "load_flow", "--range", "5..60")
    assert bad.exit_code == 2 and "has no unit" in bad.stderr


def test_every_sweepable_path_names_a_spec_field() -> None:
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.specfile.models import path_validator

    for path in SWEEPABLE:
        assert path_validator(path) is not None, path


def test_the_csv_is_the_csv_module_writing_each_row(monkeypatch) -> None:
    """Block by block (7 rows a block: blocks that end mid-row of the map and a short last
    one), the CSV equals Python's csv module writing :func:`sweep_rows` with ``repr`` of each
    number. The map holds values orjson and repr write differently (the displacements,
    2.3e-5 m^3/rev), columns that repeat, and blanks (no breakaway, no margin)."""
    from hydrocreep.report import sweep as report

    monkeypatch.setattr(report, "CSV_BLOCK_ROWS", 7)
    s = run_sweep(SPEC, {"load_flow": np.linspace(1e-4, 1e-3, 13), "supply_pressure": np.linspace(2e6, 21e6, 11)},
                  fidelity="linear")
    rows = report.sweep_rows(s)
    expected = io.StringIO()
    writer = csv.DictWriter(expected, fieldnames=list(rows[0]), lineterminator="\n")
    # the header: each quantity by name with its SI unit (written out here, not taken from the code)
    expected.write("load_flow [m^3/s],supply_pressure [Pa],verdict,damping_ratio [1],natural_frequency [rad/s],"
                   "steady_speed [rad/s],steady_load_pressure [Pa],creep_index [1],creep_threshold [1],margin [1],"
                   "trough_ratio [1],lowest_stable_speed [rad/s],lowest_stable_flow [m^3/s],"
                   "displacement_A [m^3/rev],displacement_B [m^3/rev],displacement_T [m^3/rev],"
                   "breakaway_pressure_B [Pa],coulomb_torque [N*m],startup_min_load_pressure [Pa],"
                   "passes_gate,fraction_no_breakaway [1],breakaway_margin [1]\n")
    writer.writerows({key: "" if value is None else value if isinstance(value, str) else repr(value)
                      for key, value in row.items()} for row in rows)
    text = report.render_sweep_csv(s)
    assert text == expected.getvalue()
    assert "e-05" in text and ",," in text
    assert {row["verdict"] for row in rows} >= {"no-breakaway", "creeps", "stable"}


def test_the_engines_lowest_stable_flow_at_each_grid_point_brackets_an_integrations() -> None:
    """At nonlinear fidelity the omega_L and Q_BL of every grid point are the exact engine's creep
    boundary, not the closed form's (Eq. 35-36). Reference: the independent cavity integration
    of tests/reference_machine.py (the prototype's low-flow point with the swept inertia) finds no
    stop at F (1 + 2e-5) and a stop at F (1 - 3e-5), F the reported flow (located to 1e-5 on
    the stable side: the tolerances of tests/test_creep_boundary.py and why)."""
    import math

    from test_creep_boundary import ABOVE, BELOW, stops_at

    from reference_machine import Machine

    inertias = [0.004, 0.01, 0.03]
    found = run_sweep(SPEC, {"transformer.rotor_inertia": inertias}, fidelity="nonlinear")
    closed_form = np.asarray(found.assessment.lowest_stable_flow, dtype=float)
    assert not np.allclose(found.lowest_stable_flow, closed_form, rtol=1e-3)   # the two differ here
    for inertia, flow, speed in zip(inertias, found.lowest_stable_flow.tolist(), found.lowest_stable_speed.tolist()):
        machine = Machine(J=inertia)
        assert not stops_at(machine, flow * (1.0 + ABOVE), "cavity")
        assert stops_at(machine, flow * (1.0 - BELOW), "cavity")
        assert speed == pytest.approx(machine.steady(flow)[0], rel=1e-12)
        assert math.isfinite(speed)


def test_the_sweeps_json_and_csv_carry_both_fidelities_boundaries() -> None:
    """JSON rows: lowest_stable_flow is the engine's, lowest_stable_flows.{linear,nonlinear} both
    (as judge writes them); the CSV has the same numbers in its columns."""
    runner = CliRunner()
    args = ["sweep", str(CONFIGS / "prototype.yaml"), "--param", "transformer.rotor_inertia",
            "--values", "0.004 kg*m^2, 0.03 kg*m^2", "--fidelity", "nonlinear"]
    document = json.loads(runner.invoke(app, [*args, "-f", "json"]).output)
    rows = list(csv.DictReader(io.StringIO(runner.invoke(app, [*args, "-f", "csv"]).output)))
    for row, line in zip(document["rows"], rows):
        assert row["lowest_stable_flow"] == row["lowest_stable_flows"]["nonlinear"] != row["lowest_stable_flows"]["linear"]
        assert row["lowest_stable_speed"] == row["lowest_stable_speeds"]["nonlinear"]
        assert float(line["lowest_stable_flow [m^3/s]"]) == row["lowest_stable_flow"]
        assert float(line["lowest_stable_flows.linear [m^3/s]"]) == row["lowest_stable_flows"]["linear"]
        assert float(line["lowest_stable_speeds.nonlinear [rad/s]"]) == row["lowest_stable_speed"]
    assert document["units"]["lowest_stable_flows"] == "m^3/s"


def test_the_engine_judges_a_grid_in_blocks_the_same_bit_for_bit(monkeypatch: pytest.MonkeyPatch) -> None:
    """A grid judged in blocks of 3 points is the grid judged at once: each point's searches are
    its own (the memory a block holds is what the blocks bound)."""
    import hydrocreep.studies.sweep as sweeps

    whole = sweep("load_flow", "10..60 L/min", points=10)
    monkeypatch.setattr(sweeps, "ENGINE_BLOCK_POINTS", 3)
    blocks = sweep("load_flow", "10..60 L/min", points=10)
    assert whole.engine is not None and blocks.engine is not None
    for name in ("verdict_code", "margin", "lowest_stable_flow", "lowest_stable_speed"):
        assert np.array_equal(getattr(whole.engine, name), getattr(blocks.engine, name), equal_nan=True), name
    assert list(whole.engine.limited_by) == list(blocks.engine.limited_by)


def test_a_grid_beyond_the_engines_limit_is_refused_with_what_to_do() -> None:
    """More points than MAX_ENGINE_SWEEP_POINTS at nonlinear fidelity: exit 2 before any engine
    run, naming the limit and --fidelity linear, which takes the same grid; the help says the limit."""
    from hydrocreep.studies.sweep import MAX_ENGINE_SWEEP_POINTS

    runner = CliRunner()
    args = ["sweep", str(CONFIGS / "prototype.yaml"), "--param", "load_flow", "--range", "10..60 L/min",
            "--points", str(MAX_ENGINE_SWEEP_POINTS + 1), "-f", "csv", "-o", "-"]
    refused = runner.invoke(app, args)
    assert refused.exit_code == 2 and "--fidelity linear" in refused.stderr
    assert f"{MAX_ENGINE_SWEEP_POINTS:,}" in refused.stderr and "Traceback" not in refused.stderr
    assert runner.invoke(app, [*args, "--fidelity", "linear"]).exit_code == 0
    assert f"most {MAX_ENGINE_SWEEP_POINTS:,} points at nonlinear" in " ".join(
        runner.invoke(app, ["sweep", "--help"], env={"COLUMNS": "200"}).stdout.split())


@pytest.mark.slow
def test_the_sweep_locates_where_its_margin_meets_the_gate_in_text_and_json() -> None:
    """gate.min_margin 1.1 along the rotor inertia of the paper's rig (which starts at every
    rotor angle, so its gate is its margin's): the located value straddles the margin 1.1, the
    margin evaluated at values either side of it (1e-9 relative on the closed form, Brent's
    method stopping within 1e-12; the throttle-loaded rig is swept on the closed form at every
    fidelity); said as a sentence and in the JSON, with the rule that bounds it."""
    runner = CliRunner()
    rig = load_spec(CONFIGS / "paper-rig.yaml").spec
    args = ["sweep", str(CONFIGS / "paper-rig.yaml"), "--param", "transformer.rotor_inertia", "--range",
            "0.0005..0.05 kg*m^2", "--points", "8"]
    for fidelity in ("linear", "nonlinear"):
        document = json.loads(runner.invoke(app, [*args, "--fidelity", fidelity, "-f", "json"]).stdout)
        (found,) = document["gate_boundaries"]
        assert found["passes"] == "above" and found["min_margin"] == 1.1 and found["rule"] == "low-margin"
        assert found["text"] in " ".join(runner.invoke(app, [*args, "--fidelity", fidelity]).stdout.split())
        value = found["value"]
        either_side = run_sweep(rig, {"transformer.rotor_inertia": [value * (1 - 1e-9), value * (1 + 1e-9)]},
                                fidelity="linear").assessment.margin
        assert either_side[0] < 1.1 < either_side[1]


def test_a_throttle_sweep_judges_each_value_at_its_own_operating_point(tmp_path) -> None:
    """A throttle's operating point moves with the design (its flow follows from the throttle's
    law and the machine's), so each swept value is judged as judge judges the spec with that
    value: the throttle linearised at that value's operating point. The rig's run-26 swept over
    J = 0.01 and 0.001 kg*m^2 gives judge's closed-form zeta, margin and lowest stable flow of each
    spec (--fidelity linear), where the sweep had taken the operating flow as a constant demand
    (zeta 0.0128 against judge's 0.162). The load flow of a throttle is refused as a parameter."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    runner = CliRunner()
    rig = (CONFIGS / "paper-rig.yaml").read_text()
    swept = json.loads(runner.invoke(app, ["sweep", str(CONFIGS / "paper-rig.yaml"), "--param", "transformer.rotor_inertia",
                                           "--values", "0.01 kg*m^2, 0.001 kg*m^2", "-f", "json"]).stdout)
    rows = swept["rows"]
    for row, inertia in zip(rows, ("0.01 kg*m^2", "0.001 kg*m^2")):
        spec = tmp_path / f"rig-{inertia.split()[0]}.yaml"
        spec.write_text(rig.replace("rotor_inertia: 0.01 kg*m^2", f"rotor_inertia: {inertia}"))
        judged = {p["point"]: p for p in json.loads(runner.invoke(
            app, ["judge", str(spec), "-f", "json", "--fidelity", "linear"]).stdout)["points"]}["run-26"]
        for key in ("damping_ratio", "lowest_stable_flow", "margin"):
            assert row[key] == pytest.approx(judged[key], rel=1e-12), (inertia, key)
    refused = runner.invoke(app, ["sweep", str(CONFIGS / "paper-rig.yaml"), "--param", "load_flow", "--range", "10..40 L/min"])
    assert refused.exit_code == 2 and "a throttle load's flow follows from the throttle" in refused.output


def test_a_sweep_refuses_values_judge_refuses() -> None:
    """Near 180 deg - alpha_T/2 = 120 deg port B's displacement goes to zero and the prototype's
    steady speed at 26 L/min (Eq. 17, omega_0 ~ 2 pi Q_B/|V_B|) passes 20,000 rpm, beyond any
    axial-piston machine, where judge refuses the point: a sweep reaching there is refused
    (exit 2) rather than judging those values stable, and one short of it is swept."""
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    args = ["sweep", str(CONFIGS / "prototype.yaml"), "--param", "swash_angle", "--values"]
    refused = CliRunner().invoke(app, [*args, "116 deg, 119.5 deg, 119.9 deg"])
    assert refused.exit_code == 2 and "the steady speed would exceed 20,000 rpm" in refused.output
    assert CliRunner().invoke(app, [*args, "100 deg, 116 deg"]).exit_code in (0, 1)

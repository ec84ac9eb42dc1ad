"""Nameplate rating: the worst case against a dense brute-force grid, the critical line at the
rated flow, and the command's outputs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, DEG, prototype_fluid, prototype_transformer
from hydrocreep.cli.app import app
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.design import OperatingConditions
from hydrocreep.studies.nameplate import breakaway_supply_pressure, nameplate_rating

P_RANGE, DELTA_RANGE = (8e6, 21e6), (10 * DEG, 80 * DEG)
DESIGNS = {
    "given-coulomb": prototype_transformer(),
    "eq-4-coulomb": prototype_transformer(coulomb_friction_torque=None),
    "light": prototype_transformer(rotor_inertia=0.003, coulomb_friction_torque=None),
}


def brute_force(transformer, name: str, n: int = 801) -> float:
    delta = np.linspace(*DELTA_RANGE, n)[:, None]
    pressure = np.linspace(*P_RANGE, n)[None, :]
    values = getattr(assess_points(transformer, prototype_fluid(), OperatingConditions(delta, pressure, 0.0)), name)
    return float(np.nanmax(values))


@pytest.mark.parametrize("design", DESIGNS)
@pytest.mark.slow
def test_worst_case_agrees_with_a_dense_brute_force_grid(design: str) -> None:
    transformer = DESIGNS[design]
    rating = nameplate_rating(transformer, prototype_fluid(), supply_pressure_range=P_RANGE, swash_angle_range=DELTA_RANGE,
                              fidelity="linear")
    for name, value, (delta, P) in [("lowest_stable_speed", rating.lowest_stable_speed, rating.speed_at),
                                    ("lowest_stable_flow", rating.lowest_stable_flow, rating.flow_at)]:
        dense = brute_force(transformer, name)
        # the zoomed search is at least as high as any of the 641,601 grid points (to rounding)
        # and within the 0.1% the rating is required to reach
        assert value >= dense * (1 - 1e-12)
        assert value <= dense * (1 + 1e-3)
        # and it is an actual evaluation at the reported place, inside the range
        at = assess_points(transformer, prototype_fluid(), OperatingConditions(delta, P, 0.0))
        assert float(getattr(at, name)) == value
        assert DELTA_RANGE[0] <= delta <= DELTA_RANGE[1] and P_RANGE[0] <= P <= P_RANGE[1]


@pytest.mark.slow
def test_rated_flow_lies_exactly_on_the_critical_line() -> None:
    transformer = DESIGNS["eq-4-coulomb"]
    rating = nameplate_rating(transformer, prototype_fluid(), supply_pressure_range=P_RANGE, swash_angle_range=DELTA_RANGE,
                              fidelity="linear")
    delta, P = rating.flow_at
    Q = rating.lowest_stable_flow
    at = assess_points(transformer, prototype_fluid(), OperatingConditions(delta, P, Q))
    assert float(at.creep_index) == pytest.approx(float(at.creep_threshold), rel=1e-12)
    around = assess_points(transformer, prototype_fluid(), OperatingConditions(delta, P, Q * np.array([1 - 1e-9, 1 + 1e-9])))
    assert [v.value for v in around.verdicts()] == ["creeps", "stable"]


def test_rows_report_where_the_rotor_breaks_away() -> None:
    transformer = DESIGNS["given-coulomb"]
    rating = nameplate_rating(transformer, prototype_fluid(), supply_pressure_range=P_RANGE, swash_angle_range=DELTA_RANGE,
                              rows=8)
    assert len(rating.rows) == 8
    for row in rating.rows:
        threshold = float(breakaway_supply_pressure(transformer, row.swash_angle))
        assert row.breakaway_pressure == threshold
        assert row.breaks_away == (threshold < P_RANGE[1])
        if row.breaks_away:
            assert row.lowest_stable_speed <= rating.lowest_stable_speed
            assert row.lowest_stable_flow <= rating.lowest_stable_flow
            assert row.worst_flow_pressure > threshold
        else:
            assert math.isnan(row.lowest_stable_speed)
    assert not rating.rows[0].breaks_away  # 10 deg: 2 pi T_s/|V_A| is about 23.7 MPa > 21 MPa


def nameplate(*arguments: str):
    return CliRunner().invoke(app, ["nameplate", *arguments])


@pytest.mark.slow
def test_json_output_has_the_rating_and_rows() -> None:
    result = nameplate(str(CONFIGS / "prototype.yaml"), "--format", "json", "--rows", "5")
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    rating = document["rating"]
    assert set(rating["at"]) == {"swash_angle", "supply_pressure", "any_supply_pressure"}
    assert rating["lowest_stable_speed"] > 0 and rating["lowest_stable_flow"] > 0
    assert document["range"]["supply_pressure"] == [8e6, 21e6]
    assert len(document["rows"]) == 5
    assert {"swash_angle", "damping_ratio", "lowest_stable_speed", "lowest_stable_flow", "breaks_away"} <= set(document["rows"][0])
    assert document["rows"][0]["breaks_away"] is False and document["rows"][0]["lowest_stable_speed"] is None


def test_command_line_ranges_override_the_spec() -> None:
    result = nameplate(str(CONFIGS / "prototype.yaml"), "--supply-pressure", "10MPa", "--swash-angle", "30deg",
                       "--format", "json", "--fidelity", "linear")
    document = json.loads(result.stdout)
    assert document["range"] == {"supply_pressure": [1e7, 1e7], "swash_angle": [pytest.approx(30 * DEG)] * 2}
    # a single point: the rating is that point's omega_L and Q_BL
    point = assess_points(prototype_transformer(), prototype_fluid(), OperatingConditions(30 * DEG, 1e7, 0.0))
    assert document["rating"]["lowest_stable_flow"] == pytest.approx(float(point.lowest_stable_flow), rel=1e-12)


@pytest.mark.slow
def test_negative_flow_is_shown_as_zero_with_the_reason() -> None:
    result = nameplate(str(CONFIGS / "flywheel-overdamped.yaml"))
    assert result.exit_code == 0
    assert "0 L/min (any flow)" in result.stdout and "leakage alone" in result.stdout
    document = json.loads(nameplate(str(CONFIGS / "flywheel-overdamped.yaml"), "-f", "json", "--fidelity", "linear").stdout)
    assert document["rating"]["lowest_stable_flow"] < 0 and document["rating"]["any_flow_stable"] is True


@pytest.mark.slow
@pytest.mark.usefixtures("each_rating_once")   # the plate of the two formats rated once (tests/conftest.py)
def test_markdown_and_text_plate() -> None:
    markdown = nameplate(str(CONFIGS / "prototype.yaml"), "--format", "markdown").stdout
    assert markdown.startswith("## Rating: BIT swash-plate-rotating prototype")
    assert "| **Lowest stable flow** |" in markdown and "never in range" in markdown
    text = nameplate(str(CONFIGS / "prototype.yaml")).stdout
    assert "rating plate" in text and "hydrocreep 0.1.0" in text and "never breaks away" in text


@pytest.mark.parametrize("arguments, message", [
    (["--supply-pressure", "10"], "has no unit"),
    (["--swash-angle", "10deg:130deg"], "below 120 deg"),
    (["--supply-pressure", "21MPa:8MPa"], "backwards"),
])
def test_bad_ranges_exit_2(arguments: list[str], message: str) -> None:
    result = nameplate(str(CONFIGS / "prototype.yaml"), *arguments)
    assert result.exit_code == 2 and message in result.stderr



# --- a reproducible plate: no date unless asked, range ends as given -----------------------------

@pytest.mark.slow
@pytest.mark.usefixtures("each_rating_once")   # one plate, dated or not (tests/conftest.py)
def test_the_plate_carries_no_date_unless_asked(monkeypatch: pytest.MonkeyPatch) -> None:
    """The same spec gives the same plate on any day (it used to carry today's date); --date
    dates it today, SOURCE_DATE_EPOCH (reproducible-builds.org: whole seconds since 1970-01-01
    UTC) dates it by that day, counted here by hand: 1,700,000,000 s is 19,675 whole days
    (86,400 s each) after 1970-01-01, and 86,399 s is still the first day. The date is the
    report's, whatever rated the plate: the closed form (--fidelity linear) rates each plate
    here, in a second where the exact engine takes ten, and once for the whole test (the same
    arguments give the same plate, bit for bit: tests/test_determinism.py): each of the 13 runs
    still loads the spec, reads the date and renders the plate, which is what is checked."""
    import datetime
    import re

    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    spec = str(CONFIGS / "prototype.yaml")
    closed_form = ["--fidelity", "linear", "--rows", "3"]
    for form in ("text", "json", "markdown"):
        result = nameplate(spec, *closed_form, "--format", form)
        assert result.exit_code == 0, result.output
        assert not re.search(r"\d{4}-\d\d-\d\d", result.stdout), form
    assert json.loads(nameplate(spec, *closed_form, "--format", "json").stdout)["generated"] is None

    before = datetime.date.today().isoformat()
    dated = json.loads(nameplate(spec, *closed_form, "--format", "json", "--date").stdout)["generated"]
    assert dated in {before, datetime.date.today().isoformat()}  # the test may straddle midnight

    day = (datetime.date(1970, 1, 1) + datetime.timedelta(days=1_700_000_000 // 86_400)).isoformat()
    assert day == "2023-11-14"
    for epoch, expected in (("1700000000", day), ("86399", "1970-01-01"), ("86400", "1970-01-02")):
        result = CliRunner().invoke(app, ["nameplate", spec, *closed_form, "--format", "markdown"],
                                    env={"SOURCE_DATE_EPOCH": epoch})
        assert result.exit_code == 0, result.output
        assert f"| Generated | {expected}, hydrocreep " in result.stdout
    for malformed in ("17e8", "-5", "", " 1700000000", "١٧٠٠"):  # noqa: RUF001 - Arabic-Indic digits, on purpose
        result = CliRunner().invoke(app, ["nameplate", spec, *closed_form], env={"SOURCE_DATE_EPOCH": malformed})
        assert result.exit_code == 2 and result.stdout == "", malformed
        assert "SOURCE_DATE_EPOCH is a whole number of seconds since 1970-01-01 00:00 UTC" in result.stderr


@pytest.mark.parametrize("config", ["prototype.yaml", "prototype-tolerances.yaml"])
@pytest.mark.slow
def test_an_end_of_a_rated_range_is_reported_as_given(config: str) -> None:
    """The prototype's worst flow lies where its breakaway pressure meets the top of the rated
    range, 21 MPa: the plate used to read 20999999.909138195 Pa there. It reads the end as the
    spec gives it (21 MPa = 21e6 Pa exactly, a float), and its value is the model's there."""
    from hydrocreep.specfile.loader import load_spec

    document = json.loads(nameplate(str(CONFIGS / config), "--format", "json", "--rows", "3", "--fidelity", "linear").stdout)
    low, high = document["range"]["supply_pressure"]
    assert (low, high) == (8e6, 21e6)
    at = document["rating"]["lowest_stable_flow_at"]
    assert at["supply_pressure"] == 21e6
    spec = load_spec(CONFIGS / config).spec
    fluid = spec.fluid_properties() if "temperature" not in at else None
    if fluid is None:
        from hydrocreep.model.design import Fluid

        fluid = Fluid(float(spec.fluid.viscosity_at(at["temperature"])), spec.fluid.beta)
    there = assess_points(spec.transformer_design(), fluid, OperatingConditions(at["swash_angle"], 21e6, 0.0))
    assert float(there.lowest_stable_flow) == document["rating"]["lowest_stable_flow"]
    # the speed's worst lies at the other ends, 80 deg and 8 MPa, as given too
    assert document["rating"]["at"]["supply_pressure"] == 8e6
    assert document["rating"]["at"]["swash_angle"] == document["range"]["swash_angle"][1]


def test_each_row_says_where_the_pistons_start_the_rotor_at_every_angle() -> None:
    """The plate's rows give the supply pressure above which the pistons facing port A break the
    resting rotor away at every rotor angle with no load pressure (rule cannot-start): T_s over
    their least torque at a supply of 1 Pa, the torque at rest being proportional to P_A. From the
    brute force of tests/test_startability.py (400,001 angles of a pitch, 1e-4 N*m of the least
    torque; 1e-5 relative here) at 10 MPa: at 45 deg the least torque is 31.528 N*m, so 9.547 MPa;
    at 30 deg 12.9545 N*m, so 23.24 MPa, above the rated 21 MPa: never in range, where the averaged
    model breaks it away above 8.24 MPa."""
    from test_startability import GRID, brute_torque

    document = json.loads(CliRunner().invoke(app, ["nameplate", str(CONFIGS / "prototype.yaml"), "--fidelity", "linear",
                                              "-f", "json"]).stdout)
    rows = {round(row["swash_angle"] / DEG): row for row in document["rows"]}
    phi = np.linspace(0.0, 2.0 * math.pi / 9, GRID + 1)
    for angle in (30, 45):
        least = brute_torque(prototype_transformer(), angle * DEG, 10e6, 0.0, phi).min()
        assert rows[angle]["start_supply_pressure"] == pytest.approx(10e6 * 30.1 / least, rel=1e-5)
    assert rows[45]["starts_everywhere"] and not rows[30]["starts_everywhere"] and rows[30]["breaks_away"]
    text = CliRunner().invoke(app, ["nameplate", str(CONFIGS / "prototype.yaml"), "--fidelity", "linear"],
                         env={"COLUMNS": "200"}).stdout
    assert "cannot break the resting rotor away at every rotor angle anywhere in this pressure range" in text


@pytest.mark.parametrize(("design", "fidelity", "any_pressure"), [
    ("given-coulomb", "linear", True), ("eq-4-coulomb", "linear", False), ("given-coulomb", "nonlinear", False)])
def test_the_plate_says_where_the_worst_speed_does_not_depend_on_the_supply_pressure(
        design: str, fidelity: str, any_pressure: bool) -> None:
    """Eq. 35, omega_L = Z0 (T_s - T_c)/(J omega_n), reads no P_A where T_c is the spec's constant
    (omega_n and zeta, Eq. 15-16, read none either), so the closed form's worst speed is the same at
    every supply pressure and the plate names none; with T_c of Eq. 4 (it grows with P_A) and on the
    exact engine (the start pressure and with it the cavity move with P_A) the pressure is where the
    worst lies. Checked here on a brute-force line of 201 pressures at the worst's swash angle."""
    rating = nameplate_rating(DESIGNS[design], prototype_fluid(), supply_pressure_range=P_RANGE,
                              swash_angle_range=DELTA_RANGE, rows=0, fidelity=fidelity)
    assert rating.speed_at_any_pressure is any_pressure
    if fidelity == "linear":
        line = assess_points(DESIGNS[design], prototype_fluid(),
                             OperatingConditions(rating.speed_at[0], np.linspace(*P_RANGE, 201), 0.0))
        spread = np.ptp(line.lowest_stable_speed) / rating.lowest_stable_speed
        assert bool(spread < 1e-13) == any_pressure, spread


@pytest.mark.parametrize(("replace", "arguments", "reason"), [
    (("static_friction_torque: 30.1 N*m", "static_friction_torque: 3 N*m"), [], "invalid-friction"),
    (None, ["--swash-angle", "10..11 deg"], "no-breakaway"),
    (None, [], None)])
def test_a_plate_without_a_rating_says_why(tmp_path, replace, arguments: list[str], reason: str | None) -> None:
    """The flywheel with T_s = 3 N*m: the Coulomb torque of Eq. 4, loaded by the port pressures
    at breakaway, exceeds it at every point of the range (T_c >= T_s: no start-up to rate), where
    the rotor would break away; the prototype at 10-11 deg: 2 pi T_s/|V_A| lies above 21 MPa
    there (the breakaway pressure of the table's 10 deg row, tests above), so it breaks away
    nowhere (at 11.31 deg it does at 21 MPa). The plate says which, not the one reason for both."""
    import jsonschema

    from hydrocreep.report.envelope import output_schema

    source = CONFIGS / ("flywheel-overdamped.yaml" if replace else "prototype.yaml")
    spec = tmp_path / "plate.yaml"
    spec.write_text(source.read_text().replace(*replace) if replace else source.read_text())
    document = json.loads(nameplate(str(spec), "--format", "json", "--fidelity", "linear", *arguments).stdout)
    jsonschema.Draft202012Validator(output_schema()).validate(document)
    assert document["rating"]["not_rated"] == reason
    assert (document["rating"]["lowest_stable_speed"] is None) is (reason is not None)
    text = " ".join(nameplate(str(spec), "--fidelity", "linear", *arguments).stdout.split())
    words = {"invalid-friction": "– (the friction data contradict each other: T_c >= T_s)",
             "no-breakaway": "– (the rotor breaks away nowhere in the range)"}
    for name, sentence in words.items():
        assert (sentence in text) is (name == reason), name


def test_a_throttle_plate_rates_the_boundary_judge_gives_at_its_points() -> None:
    """A throttle-loaded plate takes the throttle as judge does (the opening whose margin,
    re-linearised there, is 1; docs/derivations.md section 17): over the rig's own swash angles at
    its one supply pressure, the plate's rows at 45 and 85.1 deg give judge's lowest stable flow
    and speed and zeta (the throttle's conductance in it), where the plate had rated the machine
    without its throttle (21.56 L/min against judge's 8.363 at 45 deg). Judge's own numbers are
    checked against an independent bisection in tests/test_throttle_boundary.py."""
    rig = str(CONFIGS / "paper-rig.yaml")
    plate = json.loads(nameplate(rig, "--format", "json", "--rows", "2").stdout)
    judged = {p["point"]: p for p in json.loads(CliRunner().invoke(app, ["judge", rig, "-f", "json"]).stdout)["points"]}
    rows = {round(row["swash_angle"] / DEG, 6): row for row in plate["rows"]}
    for name, angle in (("run-26", 45.0), ("run-40", 85.1)):
        row, point = rows[angle], judged[name]
        assert row["lowest_stable_flow"] == pytest.approx(point["lowest_stable_flow"], rel=1e-9), name
        assert row["lowest_stable_speed"] == pytest.approx(point["lowest_stable_speed"], rel=1e-9), name
        assert row["damping_ratio"] == pytest.approx(point["damping_ratio"], rel=1e-9), name
    assert plate["rating"]["lowest_stable_flow"] == pytest.approx(judged["run-26"]["lowest_stable_flow"], rel=1e-9)

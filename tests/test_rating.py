"""Nameplate rating: the worst case against a dense brute-force grid, the critical line at the
rated flow, and the command's outputs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, DEG, prototype_fluid, prototype_transformer
from hydrocreep.assessment import assess
from hydrocreep.cli import app
from hydrocreep.design import OperatingConditions
from hydrocreep.rating import breakaway_supply_pressure, nameplate_rating

P_RANGE, DELTA_RANGE = (8e6, 21e6), (10 * DEG, 80 * DEG)
DESIGNS = {
    "given-coulomb": prototype_transformer(),
    "eq-4-coulomb": prototype_transformer(coulomb_friction_torque=None),
    "light": prototype_transformer(rotor_inertia=0.003, coulomb_friction_torque=None),
}


def brute_force(transformer, name: str, n: int = 801) -> float:
    delta = np.linspace(*DELTA_RANGE, n)[:, None]
    pressure = np.linspace(*P_RANGE, n)[None, :]
    values = getattr(assess(transformer, prototype_fluid(), OperatingConditions(delta, pressure, 0.0)), name)
    return float(np.nanmax(values))


@pytest.mark.parametrize("design", DESIGNS)
def test_worst_case_agrees_with_a_dense_brute_force_grid(design: str) -> None:
    transformer = DESIGNS[design]
    rating = nameplate_rating(transformer, prototype_fluid(), supply_pressure_range=P_RANGE, swash_angle_range=DELTA_RANGE)
    for name, value, (delta, P) in [("lowest_stable_speed", rating.lowest_stable_speed, rating.speed_at),
                                    ("lowest_stable_flow", rating.lowest_stable_flow, rating.flow_at)]:
        dense = brute_force(transformer, name)
        # the zoomed search is at least as high as any of the 641,601 grid points (to rounding)
        # and within the 0.1% the rating is required to reach
        assert value >= dense * (1 - 1e-12)
        assert value <= dense * (1 + 1e-3)
        # and it is an actual evaluation at the reported place, inside the range
        at = assess(transformer, prototype_fluid(), OperatingConditions(delta, P, 0.0))
        assert float(getattr(at, name)) == value
        assert DELTA_RANGE[0] <= delta <= DELTA_RANGE[1] and P_RANGE[0] <= P <= P_RANGE[1]


def test_rated_flow_lies_exactly_on_the_critical_line() -> None:
    transformer = DESIGNS["eq-4-coulomb"]
    rating = nameplate_rating(transformer, prototype_fluid(), supply_pressure_range=P_RANGE, swash_angle_range=DELTA_RANGE)
    delta, P = rating.flow_at
    Q = rating.lowest_stable_flow
    at = assess(transformer, prototype_fluid(), OperatingConditions(delta, P, Q))
    assert float(at.creep_index) == pytest.approx(float(at.creep_threshold), rel=1e-12)
    around = assess(transformer, prototype_fluid(), OperatingConditions(delta, P, Q * np.array([1 - 1e-9, 1 + 1e-9])))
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


def test_json_output_has_the_rating_and_rows() -> None:
    result = nameplate(str(CONFIGS / "prototype.yaml"), "--format", "json", "--rows", "5")
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    rating = document["rating"]
    assert set(rating["at"]) == {"swash_angle", "supply_pressure"}
    assert rating["lowest_stable_speed"] > 0 and rating["lowest_stable_flow"] > 0
    assert document["range"]["supply_pressure"] == [8e6, 21e6]
    assert len(document["rows"]) == 5
    assert {"swash_angle", "damping_ratio", "lowest_stable_speed", "lowest_stable_flow", "breaks_away"} <= set(document["rows"][0])
    assert document["rows"][0]["breaks_away"] is False and document["rows"][0]["lowest_stable_speed"] is None


def test_command_line_ranges_override_the_spec() -> None:
    result = nameplate(str(CONFIGS / "prototype.yaml"), "--supply-pressure", "10MPa", "--swash-angle", "30deg",
                       "--format", "json")
    document = json.loads(result.stdout)
    assert document["range"] == {"supply_pressure": [1e7, 1e7], "swash_angle": [pytest.approx(30 * DEG)] * 2}
    # a single point: the rating is that point's omega_L and Q_BL
    point = assess(prototype_transformer(), prototype_fluid(), OperatingConditions(30 * DEG, 1e7, 0.0))
    assert document["rating"]["lowest_stable_flow"] == pytest.approx(float(point.lowest_stable_flow), rel=1e-12)


def test_negative_flow_is_shown_as_zero_with_the_reason() -> None:
    result = nameplate(str(CONFIGS / "flywheel-overdamped.yaml"))
    assert result.exit_code == 0
    assert "0 L/min (any flow)" in result.stdout and "leakage alone" in result.stdout
    document = json.loads(nameplate(str(CONFIGS / "flywheel-overdamped.yaml"), "-f", "json").stdout)
    assert document["rating"]["lowest_stable_flow"] < 0 and document["rating"]["any_flow_stable"] is True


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


"""The declared load: a throttle's operating point and the closed form linearised there, against
the numerical engine with the real throttle."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from hydrocreep.engines.exact import SlideSystem
from hydrocreep.engines.numerical import Load, simulate_numerically
from hydrocreep.model.assessment import assess_points
from hydrocreep.specfile.loader import parse_spec

runner = CliRunner()
HEAD = (CONFIGS / "prototype.yaml").read_text().split("operating_points:")[0]


def throttled(rated: str) -> str:
    return HEAD + (f"load: {{type: throttle, rated_flow: {rated}, rated_pressure: 3 MPa}}\n"
                   "operating_points:\n  - {name: a, swash_angle: 30 deg, supply_pressure: 10 MPa}\n")


@pytest.mark.parametrize("rated, tolerance", [("20 L/min", 0.04), ("26 L/min", 0.02), ("40 L/min", 0.01)])
def test_the_linearised_closed_form_against_the_numerical_engine(rated: str, tolerance: float) -> None:
    spec = parse_spec(throttled(rated), "t.yaml").spec
    (point,) = spec.throttle_points()
    closed = assess_points(*spec.judge_inputs())
    assert float(closed.steady_speed[0]) == pytest.approx(point.speed, rel=1e-12)  # the operating point exactly
    system = SlideSystem.from_design(*spec.point_inputs(0))
    result = simulate_numerically(system, 1.0, load=Load("throttle", spec.load.throttle_coefficient), cavitation="ignore")
    order = np.argsort(result.time, kind="stable")
    time, speed = result.time[order], result.speed[order]
    # the numerical engine settles on the operating point (rtol 1e-10; 1e-6 after 1 s of decay)
    assert np.mean(speed[time > 0.8]) == pytest.approx(point.speed, rel=1e-6)
    period = 2 * math.pi / float(closed.natural_frequency[0])
    peak = int(np.argmax(speed[time < period]))
    trough = np.min(speed[peak: np.searchsorted(time, time[peak] + period)]) / point.speed
    # the first trough: the linearisation of sqrt holds to a few per cent of the steady speed
    assert trough == pytest.approx(float(closed.trough_ratio[0]), abs=tolerance)


def test_judge_reports_the_throttle_operating_point(tmp_path: Path) -> None:
    path = tmp_path / "throttle.yaml"
    path.write_text(throttled("26 L/min"))
    document = json.loads(runner.invoke(app, ["judge", str(path), "-f", "json"]).stdout)
    point = document["points"][0]
    assert point["load"] == "throttle" and point["load_flow"] == pytest.approx(31.465 / 60000, rel=1e-3)
    nonlinear = json.loads(runner.invoke(app, ["judge", str(path), "-f", "json", "--fidelity", "nonlinear"]).stdout)
    assert nonlinear["points"][0]["verdicts"] == {"linear": "stable", "nonlinear": "stable"}


@pytest.mark.parametrize("block, message", [
    ("load: {type: valve}\n", "'constant-flow' or 'throttle'"),
    ("load: {type: throttle}\n", "needs 'coefficient', or 'rated_flow' and 'rated_pressure'"),
    ("load: {type: throttle, coefficient: 3 L/min}\n", "is not a throttle coefficient"),
])
def test_bad_loads_are_located_errors(tmp_path: Path, block: str, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(HEAD + block + "operating_points:\n  - {name: a, swash_angle: 30 deg, supply_pressure: 10 MPa}\n")
    result = runner.invoke(app, ["judge", str(path)])
    assert result.exit_code == 2 and message in result.stderr and "bad.yaml:" in result.stderr


def test_a_flow_with_a_throttle_and_no_flow_without_one_are_errors(tmp_path: Path) -> None:
    path = tmp_path / "both.yaml"
    path.write_text(throttled("26 L/min").replace("supply_pressure: 10 MPa}", "supply_pressure: 10 MPa, load_flow: 3 L/min}"))
    result = runner.invoke(app, ["judge", str(path)])
    assert result.exit_code == 2 and "remove load_flow" in result.stderr
    path.write_text(HEAD + "operating_points:\n  - {name: a, swash_angle: 30 deg, supply_pressure: 10 MPa}\n")
    result = runner.invoke(app, ["judge", str(path)])
    assert result.exit_code == 2 and "missing required key 'load_flow'" in result.stderr


@pytest.mark.slow
def test_the_lowest_stable_flow_of_a_throttle_is_its_flow_on_the_boundary(tmp_path) -> None:
    """A throttle sized so that its point lies exactly on the critical line (margin 1, found by
    a root search of the throttle's coefficient on the margin alone) passes exactly its lowest stable flow:
    the closed form's Q_BL of the linearised demand (Q*/2 there) is turned into the throttle's flow."""
    import json

    from scipy.optimize import brentq
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    base = (CONFIGS / "prototype.yaml").read_text().replace(", load_flow: 26 L/min", "").replace(", load_flow: 40 L/min", "")

    def point(coefficient: float) -> dict:
        path = tmp_path / "throttle.yaml"
        path.write_text(base + f"load: {{type: throttle, coefficient: {coefficient!r} m^3/s/Pa^0.5}}\n")
        result = CliRunner().invoke(app, ["judge", str(path), "-f", "json", "--fidelity", "linear"])
        return json.loads(result.stdout)["points"][0]

    low, high = 1e-8, 3e-7   # margin rises with the throttle's flow (0.08 and 84 at the ends)
    assert point(low)["margin"] < 1 < point(high)["margin"]
    # the margin is continuous in the coefficient: Brent's method finds where it is 1, to 1e-12
    # of the coefficient, in a dozen judgements where a bisection to that width took forty
    boundary = point(brentq(lambda coefficient: point(coefficient)["margin"] - 1.0, low, high, xtol=1e-20, rtol=1e-12))
    assert boundary["margin"] == pytest.approx(1.0, abs=1e-9)
    # 1e-7: the margin is 1 to 1e-9 and Q_BL moves with it by about the same relative amount
    assert boundary["lowest_stable_flow"] == pytest.approx(boundary["load_flow"], rel=1e-7)


def test_a_throttles_step_down_conditions_name_the_throttle_not_a_cavitation_model() -> None:
    """A throttle has no cavitation model (its orifice passes nothing at P_B = 0): the conditions
    of its step-down floor and ramp-down time say `throttle load`, as they are refused for it, in one
    line for the design (no point has either)."""
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    result = CliRunner().invoke(app, ["judge", str(CONFIGS / "paper-rig.yaml")], env={"COLUMNS": "200"})
    lines = [line for line in result.stdout.splitlines() if "step-down floor" in line or "min ramp-down" in line]
    assert len(lines) == 1
    assert all("(throttle load)" in line and "cavity load" not in line for line in lines), lines

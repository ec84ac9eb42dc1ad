"""A load change's flow is checked as an operating point's load flow is: a flow at which judge
would refuse the point (a steady speed beyond 20,000 rpm, an overflow) is refused as a step, at
its line in a spec or naming --step, instead of simulated to self-contradicting numbers (a
load pressure of -3e19 MPa, 'it keeps turning, at 0 rpm')."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()


def test_a_step_to_a_flow_no_point_may_have_is_refused() -> None:
    result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--step", "0.3 s: 1e20 L/min"])
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    assert "--step: the load change at 0.3 s to 1e+20 L/min" in result.stderr
    assert "steady speed would exceed 20,000 rpm" in result.stderr
    # the same flow as the point's own load_flow is refused by judge for the same reason
    spec = PROTOTYPE.replace("load_flow: 26 L/min", "load_flow: 1e20 L/min")
    judged = runner.invoke(app, ["judge", "-"], input=spec)
    assert judged.exit_code == 2 and "beyond 20,000 rpm" in judged.stderr


def test_a_spec_load_step_to_such_a_flow_is_located(tmp_path: Path) -> None:
    spec = tmp_path / "steps.yaml"
    spec.write_text(PROTOTYPE.replace(
        "load_flow: 26 L/min}",
        "load_flow: 26 L/min,\n      load_steps: [{at: 0.1 s, load_flow: 20 L/min},\n"
        "                   {at: 0.2 s, load_flow: 1e20 L/min}]}"))
    result = runner.invoke(app, ["simulate", str(spec)])
    assert result.exit_code == 2, result.output
    line = next(number for number, text in enumerate(spec.read_text().splitlines(), 1) if "1e20" in text)
    assert f"steps.yaml:{line}: operating_points[0].load_steps[1].load_flow: the load change at 0.2 s" in result.stderr


def test_a_step_to_an_ordinary_flow_still_runs() -> None:
    result = runner.invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--step", "0.3 s: 20 L/min",
                                 "-f", "json"])
    assert result.exit_code == 0, result.output

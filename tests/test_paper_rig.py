"""configs/paper-rig.yaml holds the paper's observations (Sec. III.C): with its throttle load the
rig starts and runs without creep at 26 and 40 L/min, at every fidelity, and its pistons break
the rotor away at every rotor angle (rule ``cannot-start`` not broken)."""

from __future__ import annotations

import functools
import json
import math

import pytest
from scipy.optimize import brentq
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

RIG = CONFIGS / "paper-rig.yaml"
LPM = 1e-3 / 60.0
runner = CliRunner()


@functools.cache
def _judged(fidelity: str) -> tuple[int, list[dict]]:
    """judge of the rig at ``fidelity`` in JSON: its exit code and points (judged once a
    fidelity: the piston model's takes seconds, and two tests read it)."""
    result = runner.invoke(app, ["judge", str(RIG), "--format", "json", "--fidelity", fidelity])
    return result.exit_code, json.loads(result.stdout)["points"]


def _observations_hold(fidelity: str) -> None:
    code, points = _judged(fidelity)
    assert code == 0
    assert [p["point"] for p in points] == ["run-26", "run-40"]
    for point in points:
        assert point["verdicts"][fidelity] == "stable", point["point"]
        assert point["passed"] and point["rules"] == [], point["point"]
        # the spec's gate (1.1) at the gating fidelity, a creep margin or a breakaway one
        assert point["margin"] is None or point["margin"] >= 1.1, point["point"]
        # startable at every rotor angle: the least torque of the pistons facing port A at rest
        # with no load pressure is above T_s
        assert point["startability"]["fraction_no_breakaway"] == 0.0
        assert point["startability"]["worst_torque"] > 30.1


@pytest.mark.parametrize("fidelity", ["linear", "nonlinear"])
def test_the_rig_runs_without_creep_at_both_flows(fidelity: str) -> None:
    _observations_hold(fidelity)


@pytest.mark.slow
def test_the_rig_runs_without_creep_at_both_flows_with_discrete_pistons() -> None:
    """The discrete-piston model at each point's worst breakaway angle (about 5 s)."""
    _observations_hold("piston")
    _, points = _judged("piston")
    assert all(p["no_breakaway_angles"]["fraction"] == 0.0 for p in points)


def _throttle_flow(swash_deg: float) -> float:
    """The flow [m^3/s] the rig's throttle passes at steady state, written here from Eq. 1, the
    steady Eq. 12 (omega' = 0) and the steady flow balance of Eq. 10 with Q_B = K sqrt(P_B),
    solved for the speed by Brent's method: independent of hydrocreep's closed form."""
    k = 2 * math.pi * 0.020**2 / 4 * 9 * 0.035 * math.tan(math.radians(15))
    a = k * math.sin(math.radians(60)) * math.sin(math.radians(swash_deg))
    b = k * math.sin(math.radians(60)) * math.sin(math.radians(60 + swash_deg))
    P_A, mu, C_d, C_f, C_s = 20e6, 0.04, 2.35e4, 0.0537, 4.26e-9
    K = 26 * LPM / math.sqrt(13.05e6)

    def pressure(omega: float) -> float:
        return (a * P_A * (1 - C_f) - C_d * mu * omega * (a + b)) / (b * (1 + C_f))

    def balance(omega: float) -> float:
        P = pressure(omega)
        return omega * b / (2 * math.pi) - C_s * b * P / (2 * math.pi * mu) - K * math.sqrt(max(P, 0.0))

    top = a * P_A * (1 - C_f) / (C_d * mu * (a + b))  # the speed at which P_B falls to 0
    omega = brentq(balance, 0.0, top, xtol=1e-12)
    return K * math.sqrt(pressure(omega))


def test_the_throttle_passes_the_papers_two_flows() -> None:
    """The spec's values are written to four digits (13.05 MPa, 85.1 deg): the flows are the
    paper's within 0.01 L/min, and judge's operating flows equal the ones found here to 1e-9."""
    _, points = _judged("linear")
    for point, swash, paper in zip(points, (45.0, 85.1), (26.0, 40.0)):
        expected = _throttle_flow(swash)
        assert abs(expected / LPM - paper) < 0.01
        assert point["load_flow"] == pytest.approx(expected, rel=1e-9)

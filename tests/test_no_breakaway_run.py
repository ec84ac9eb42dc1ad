"""``simulate`` of a point whose rotor never breaks away (configs/light-rotor.yaml, point
'low-supply': 8 MPa at 30 deg cannot overcome the static friction): the run is the rotor at
rest, and the load pressure is where the cavitation model holds it, never the negative start
pressure Eq. 14 would need."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
LIGHT = str(CONFIGS / "light-rotor.yaml")
Q_B = 26 / 60000   # the point's load flow [m^3/s], as the spec gives it


def _run(*arguments: str) -> dict:  # type: ignore[type-arg]
    result = runner.invoke(app, ["simulate", LIGHT, "--point", "low-supply", "--duration", "0.5 s", "--trace",
                                 "--samples", "51", "-f", "json", *arguments])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)  # type: ignore[no-any-return]


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_a_rotor_that_never_starts_holds_the_load_pressure_at_the_floor(cavitation: str) -> None:
    """At rest, the demand draws port B to the cavitation floor (0 without a back pressure) and
    nothing lifts it: P_B is 0 throughout and held for the whole run; the cavity model's void is
    what the load drew, Q_B t (the leakage is 0 at P_B = 0), the clamp model opens none."""
    document = _run("--cavitation", cavitation)
    summary, trace = document["summary"], document["trace"]
    assert summary["verdict"] == "no-breakaway"
    assert summary["min_load_pressure"] == 0.0 and set(trace["P_B"]) == {0.0}
    assert summary["clamped_time"] == 0.5
    if cavitation == "cavity":
        assert summary["largest_cavity_volume"] == pytest.approx(Q_B * 0.5, rel=1e-12)
        assert trace["V_c"][-1] == pytest.approx(Q_B * 0.5, rel=1e-12) and trace["V_c"][0] == 0.0
    else:
        assert summary["largest_cavity_volume"] == 0.0 and set(trace["V_c"]) == {0.0}


def test_the_header_says_the_run_is_at_rest() -> None:
    result = runner.invoke(app, ["simulate", LIGHT, "--point", "low-supply"], env={"COLUMNS": "160"})
    assert result.exit_code == 0, result.output
    assert "0.5000 s at rest" in result.stdout and "after breakaway" not in result.stdout


def _variant(tmp_path, changes: dict[str, str], extra: str = "") -> str:  # type: ignore[no-untyped-def]
    """configs/light-rotor.yaml with each of ``changes`` made (and ``extra`` before the
    operating points), written to tmp_path."""
    text = (CONFIGS / "light-rotor.yaml").read_text(encoding="utf-8")
    for old, new in changes.items():
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "variant.yaml"
    path.write_text(text.replace("operating_points:", f"{extra}operating_points:"), encoding="utf-8")
    return str(path)


def _at_rest(spec: str, cavitation: str) -> dict:  # type: ignore[type-arg]
    result = runner.invoke(app, ["simulate", spec, "--point", "low-supply", "--duration", "0.5 s", "--trace",
                                 "--samples", "11", "-f", "json", "--cavitation", cavitation])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)  # type: ignore[no-any-return]


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_a_back_pressure_that_refills_port_b_opens_no_void(tmp_path, cavitation: str) -> None:  # type: ignore[no-untyped-def]
    """5 MPa with a 0.5 MPa back pressure cannot break the rotor away (P_B0 of Eq. 14 is about
    -1.6 MPa, below the floor -P_T), and a demand of 0.01 L/min is less than what the case
    leaks back into port B at the floor (Eq. 8: C_s b P_T/(2 pi mu), 0.023 L/min): port B is not
    drawn to the floor, no void opens. At rest Eq. 10 settles where the leakage meets the demand,
    P_B = -Q_B 2 pi mu/(C_s b), -0.214 MPa, above the floor (b of Eq. 1, from the reference
    machine); written out here, to 1e-9 relative (the formula is exact)."""
    from reference_machine import Machine

    spec = _variant(tmp_path, {"supply_pressure: 8 MPa, load_flow: 26 L/min}":
                               "supply_pressure: 5 MPa, load_flow: 0.01 L/min, tank_pressure: 0.5 MPa}"})
    document = _at_rest(spec, cavitation)
    summary, trace = document["summary"], document["trace"]
    assert summary["verdict"] == "no-breakaway"
    machine = Machine()
    _, b = machine.displacements
    balance = -(0.01 / 60000) * 2 * math.pi * machine.mu / (machine.C_s * b)
    assert -5e5 < balance < 0
    assert summary["largest_cavity_volume"] == 0.0 and set(trace["V_c"]) == {0.0}
    assert summary["min_load_pressure"] == pytest.approx(balance, rel=1e-9)
    assert summary["clamped_time"] == 0.0


def test_a_throttle_at_rest_draws_no_void(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A throttle passes K sqrt(P_B): nothing at P_B = 0, and the leakage is 0 there too, so a
    rotor that never breaks away leaves port B at 0 with no void under the cavity model (the
    numerical engine's own held demand is 0 for a throttle: NumericalModel.held_demand), not the
    linearised throttle's intercept times t."""
    spec = _variant(tmp_path, {f", load_flow: {flow} L/min": "" for flow in ("26", "40", "60")},
                    "load:\n  type: throttle\n  rated_flow: 26 L/min\n  rated_pressure: 10 MPa\n")
    document = _at_rest(spec, "cavity")
    summary, trace = document["summary"], document["trace"]
    assert summary["verdict"] == "no-breakaway"
    assert summary["min_load_pressure"] == 0.0 and set(trace["P_B"]) == {0.0}
    assert summary["largest_cavity_volume"] == 0.0 and set(trace["V_c"]) == {0.0}

"""``simulate`` of a point whose rotor never breaks away (configs/light-rotor.yaml, point
'low-supply': 8 MPa at 30 deg cannot overcome the static friction): the run is the rotor at
rest, and the load pressure is where the cavitation model holds it, never the negative start
pressure Eq. 14 would need."""

from __future__ import annotations

import json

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

"""The gate along a sweep is judge's gate of a point: verdict, margins and the start-up
(rule ``cannot-start``), so a sweep never says "pass" where judge fails the same design.

References: judge's own per-point result for the same design (the sweep evaluated at the
point's own value), and the brute-force piston torque of tests/test_startability.py (the
pistons summed one by one from the geometry at 400,000 angles of a pitch), whose least value
is the static friction torque below which the rotor starts at every angle.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from test_startability import GRID, brute_torque
from typer.testing import CliRunner

from conftest import CONFIGS, DEG, prototype_transformer
from hydrocreep.cli.app import app

PROTOTYPE = CONFIGS / "prototype.yaml"


def _json(args: list[str]) -> dict:
    result = CliRunner().invoke(app, [*args, "-f", "json"])
    assert result.exit_code in (0, 1), result.stderr
    document: dict = json.loads(result.stdout)
    return document


def _judged(spec: Path) -> dict[str, bool]:
    """judge's pass of each point of ``spec``, by name (its JSON)."""
    document = _json(["judge", str(spec)])
    return {point["point"]: bool(point["passed"]) for point in document["points"]}


def _own_value(spec: Path, point: str, field: str) -> dict:
    """The sweep's row of ``point`` at the point's own value of ``field`` (so the design judge judged)."""
    from hydrocreep.specfile.loader import load_spec

    loaded = load_spec(spec).spec
    (own,) = [p for p in loaded.operating_points if p.name == point]
    value = float(getattr(own, field))
    document = _json(["sweep", str(spec), "--point", point, "--param", field, "--values", f"{value!r} m^3/s"])
    (row,) = document["rows"]
    return row


@pytest.mark.parametrize(("spec", "any_passes"), [(PROTOTYPE, False), (CONFIGS / "flywheel-overdamped.yaml", True),
                                                 (CONFIGS / "light-rotor.yaml", False)], ids=["prototype", "flywheel", "light"])
def test_a_sweep_at_a_points_own_value_passes_the_gate_as_judge_passes_the_point(spec: Path, any_passes: bool) -> None:
    """The prototype and the light rotor cannot start at some rotor angles (judge fails every point
    cannot-start); the overdamped flywheel starts everywhere and passes: the sweep's
    ``passes_gate`` at each point's own load flow is judge's pass of that point."""
    passed = _judged(spec)
    assert len(passed) >= 2
    for point, judged in passed.items():
        assert _own_value(spec, point, "load_flow")["passes_gate"] is judged, point
    assert any(passed.values()) is any_passes


def test_a_rotor_that_cannot_start_anywhere_fails_the_whole_sweep_and_says_why() -> None:
    """At 10 MPa and a 30 deg swash angle the prototype's pistons give 13 to 57 N*m against
    T_s = 30.1 N*m (the brute force): at no load flow does it start at every angle, so no value
    passes, no gate boundary is given (the margin's own crossing, 34.2 L/min on the closed form,
    is not one), and the sentence names the rule and the share of the angles."""
    t = prototype_transformer()
    phi = np.linspace(0.0, 2 * math.pi / 9, GRID + 1)[:-1]
    share = 100 * float(np.mean(brute_torque(t, 30 * DEG, 10e6, 0.0, phi) < 30.1))
    args = ["sweep", str(PROTOTYPE), "--param", "load_flow", "--range", "10..60 L/min", "--fidelity", "linear"]
    document = _json(args)
    assert len(document["rows"]) == 26 and not any(row["passes_gate"] for row in document["rows"])
    assert all(row["fraction_no_breakaway"] == pytest.approx(share / 100, abs=2e-5) for row in document["rows"])
    assert document["gate_boundaries"] == []
    text = " ".join(CliRunner().invoke(app, args).stdout.split())
    assert "passes the gate" not in text
    assert "cannot start at 26 of 26 values (rule cannot-start, which fails the gate as in judge)" in text
    assert f"cannot break the rotor away at {share:.1f} % of the rotor angles" in text


def test_the_start_up_bounds_the_gate_at_the_least_piston_torque() -> None:
    """Along T_s the margin meets the gate at 22.6 N*m, but the rotor starts at every angle only
    where T_s is below the least torque of the pistons facing A at zero load pressure: the gate's
    boundary is that least torque (the brute force's minimum over 400,000 angles, which lies
    above the exact infimum by at most the slope times a spacing, ~1e-4 N*m: 1e-3 N*m; and not
    below it by more than the start-up's own resolution, pieces under 1e-9 of the pitch being
    edges, ~1e-7 N*m at the torque's slope: 1e-6 N*m), and it is said with its rule; judge
    passes the design just below it and fails it just above."""
    t = prototype_transformer()
    phi = np.linspace(0.0, 2 * math.pi / 9, GRID + 1)[:-1]
    least = float(brute_torque(t, 30 * DEG, 10e6, 0.0, phi).min())
    args = ["sweep", str(PROTOTYPE), "--param", "transformer.static_friction_torque", "--range", "10..40 N*m",
            "--fidelity", "linear"]
    document = _json(args)
    (found,) = document["gate_boundaries"]
    assert found["rule"] == "cannot-start" and found["passes"] == "below"
    assert found["value"] == pytest.approx(least, abs=1e-3) and found["value"] <= least + 1e-6
    assert found["text"] == f"passes the gate below transformer.static_friction_torque = {found['value']:.3f} N*m (cannot-start)"
    rows = {round(row["value"], 6): row for row in document["rows"]}
    assert rows[12.0]["passes_gate"] and not rows[14.0]["passes_gate"]
    assert rows[12.0]["fraction_no_breakaway"] == 0.0 < rows[14.0]["fraction_no_breakaway"]


@pytest.mark.parametrize(("torque", "passes"), [("12.5 N*m", True), ("13.5 N*m", False)])
def test_judge_agrees_either_side_of_the_start_up_boundary(tmp_path: Path, torque: str, passes: bool) -> None:
    """The prototype with T_s either side of its least piston torque (12.95 N*m): judge passes
    the low-flow point below it and fails it above, as the sweep's gate column says."""
    spec = tmp_path / "prototype.yaml"
    spec.write_text(PROTOTYPE.read_text().replace("static_friction_torque: 30.1 N*m", f"static_friction_torque: {torque}"))
    assert _judged(spec)["low-flow"] is passes
    document = _json(["sweep", str(spec), "--point", "low-flow", "--param", "transformer.static_friction_torque",
                      "--values", torque])
    assert document["rows"][0]["passes_gate"] is passes


def test_the_start_up_of_a_grid_is_each_point_alone_bit_for_bit() -> None:
    """at_rest_fraction computes each distinct set of what it reads once: on a grid of repeated
    and distinct points it equals startability evaluated point by point, to the bit."""
    from hydrocreep.model.assessment import assess_points
    from hydrocreep.model.back_pressure import cavitation_floor, gauge_supply
    from hydrocreep.model.design import rows_of
    from hydrocreep.model.startability import at_rest_fraction, startability
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.sweep import _grid_inputs, axis_from_text

    spec = load_spec(PROTOTYPE).spec
    axes = [axis_from_text("supply_pressure", "5..30 MPa", points=6), axis_from_text("load_flow", "10..60 L/min", points=4)]
    transformer, fluid, conditions = _grid_inputs(spec.point_inputs(0), axes)
    flat = [rows_of(item, slice(None)) for item in (transformer, fluid, conditions)]
    assessment = assess_points(*flat)
    grid = at_rest_fraction(assessment, transformer, conditions)
    assert grid.shape == (6, 4) and len(np.unique(grid)) > 1
    for i in range(6):
        for j in range(4):
            alone = startability(transformer, float(np.broadcast_to(conditions.swash_angle, (6, 4))[i, j]),
                                 float(np.broadcast_to(gauge_supply(conditions), (6, 4))[i, j]),
                                 float(np.broadcast_to(cavitation_floor(conditions), (6, 4))[i, j]),
                                 float(transformer.static_friction_torque),
                                 float(np.asarray(assessment.displacement_A)[i, j]),
                                 float(np.asarray(assessment.displacement_B)[i, j]))
            assert grid[i, j] == alone.fraction[0]

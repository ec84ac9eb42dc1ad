"""judge --fidelity nonlinear: every point also through the exact engine with the
cavitation model its load declares; its verdict is simulate's, and its margin k* gates."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.simulate import run_simulation

runner = CliRunner()


def judged(path: str, *extra: str) -> dict:
    result = runner.invoke(app, ["judge", path, "-f", "json", "--fidelity", "nonlinear", *extra])
    return json.loads(result.stdout)


@pytest.mark.parametrize("config", sorted(p.name for p in CONFIGS.glob("*.yaml")))
@pytest.mark.slow
def test_the_nonlinear_verdict_is_that_of_simulate(config: str, tmp_path) -> None:
    spec = load_spec(CONFIGS / config).spec
    path = CONFIGS / config
    if spec.gate.max_creep_probability is not None:
        # the probability gate simulates every unit drawn at this fidelity: 400 units, not 20,000
        path = tmp_path / config
        path.write_text(path_text := (CONFIGS / config).read_text().replace("gate:\n", "gate:\n  samples: 400\n", 1))
        assert "samples: 400" in path_text
    for point in judged(str(path))["points"]:
        assert point["fidelity"] == "nonlinear" and set(point["verdicts"]) == {"linear", "nonlinear"}
        if point["verdicts"]["linear"] not in ("stable", "creeps"):
            assert point["verdicts"]["nonlinear"] == point["verdicts"]["linear"]
            continue
        simulated = run_simulation(spec, point=point["point"], duration=2.0).summary.verdict
        assert point["verdicts"]["nonlinear"] == simulated, point["point"]
        assert point["verdict"] == point["verdicts"]["nonlinear"]
        assert point["margin"] == point["margins"]["nonlinear"]
        # the margin is below 1 exactly where the start-up stops (k = 1 is the nominal impulse)
        assert (point["margin"] < 1.0) == (simulated == "creeps")
        probable = point.get("creep_probability_interval", [0.0, 0.0])[1] <= point.get("max_creep_probability", 1.0)
        # a margin limited by breakaway is no creep margin: min_breakaway_margin gates it instead
        margins = (point["margin"] >= point["min_margin"] if point["margin_limited_by"] == "creep"
                   else point["breakaway_margin"] >= point["min_breakaway_margin"])
        starts = point["startability"]["fraction_no_breakaway"] == 0.0   # rule cannot-start
        assert point["passed"] == (simulated == "stable" and margins and probable and starts)


def yielding_prototype(tmp_path) -> str:
    """The prototype with a load that yields its flow at zero pressure (the clamp model)."""
    path = tmp_path / "yielding.yaml"
    path.write_text((CONFIGS / "prototype.yaml").read_text() + "load: {type: constant-flow, cavitation: clamp}\n")
    return str(path)


@pytest.mark.slow
def test_agreement_and_disagreement_are_both_reported(tmp_path) -> None:
    prototype = {p["point"]: p for p in judged(str(CONFIGS / "prototype.yaml"))["points"]}
    # a constant-flow load keeps drawing its flow while P_B is at 0: the cavity it opens must
    # refill, and the start-up still stops at 26 L/min (68.85 ms, tests/test_cavity.py)
    assert prototype["low-flow"]["verdicts"] == {"linear": "creeps", "nonlinear": "creeps"}
    # a load that yields its flow (clamp model) lets the rotor run through at 26 L/min
    yielding = {p["point"]: p for p in judged(yielding_prototype(tmp_path))["points"]}
    assert yielding["low-flow"]["verdicts"] == {"linear": "creeps", "nonlinear": "stable"}
    light = {p["point"]: p for p in judged(str(CONFIGS / "light-rotor.yaml"))["points"]}
    assert light["test-26"]["verdicts"] == {"linear": "creeps", "nonlinear": "creeps"}
    text = runner.invoke(app, ["judge", yielding_prototype(tmp_path), "--fidelity", "nonlinear"]).stdout
    assert "fidelities differ at low-flow: the closed form says creeps" in text
    assert "gate: stable with margin >= 1.1 (nonlinear)" in text
    sarif = runner.invoke(app, ["judge", str(CONFIGS / "light-rotor.yaml"), "--fidelity", "nonlinear", "-f", "sarif"])
    assert json.loads(sarif.stdout)["runs"][0]["results"]


def test_the_nonlinear_fidelity_is_the_default_and_a_bad_one_is_refused() -> None:
    point = json.loads(runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json"]).stdout)["points"][0]
    assert point["fidelity"] == "nonlinear" and point["verdicts"] == {"linear": "creeps", "nonlinear": "creeps"}
    linear = json.loads(runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json", "--fidelity",
                                            "linear"]).stdout)["points"][0]
    assert linear["fidelity"] == "linear" and linear["verdicts"] == {"linear": "creeps"}
    # piston fidelity only: the shooting (0.02 s a point) needs scipy.optimize, 0.25 s to import, which a
    # linear judge never loads (tests/test_imports.py)
    assert "speed_ripple" not in point
    bad = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "--fidelity", "exact"])
    assert bad.exit_code == 2 and "'exact' is not one of linear, nonlinear, piston" in bad.output


@pytest.mark.slow
def test_the_piston_fidelity_is_the_worst_angle_simulation() -> None:
    from hydrocreep.studies.simulate import run_simulation

    document = judged_with(str(CONFIGS / "prototype.yaml"), "piston")
    spec = load_spec(CONFIGS / "prototype.yaml").spec
    for point in document["points"]:
        assert point["fidelity"] == "piston" and set(point["verdicts"]) == {"linear", "piston"}
        angle = point["worst_start_angle"]
        assert 0 <= angle < 2 * 3.141592653589793 / 9
        run = run_simulation(spec, point=point["point"], model="piston", start_angle=angle, duration=0.2)
        assert run.summary.verdict == point["verdict"]
    # running smoothness per point, only at this fidelity: both points are at 30 deg and 10 MPa,
    # where the ripple crosses 10 % at 27.2 L/min (tests/test_smoothness.py), so the 26 L/min
    # point's ripple is above it and the 40 L/min point's below
    ripples = {point["point"]: point["speed_ripple"] for point in document["points"]}
    assert ripples["low-flow"] > 0.1 > ripples["rated"]


def judged_with(path: str, fidelity: str) -> dict:
    result = runner.invoke(app, ["judge", path, "-f", "json", "--fidelity", fidelity])
    return json.loads(result.stdout)


def test_advice_is_confirmed_at_the_nonlinear_fidelity() -> None:
    from hydrocreep.model.design import OperatingConditions
    from hydrocreep.model.parameters import SWEEPABLE, with_values
    from hydrocreep.studies.simulate import run_simulation

    document = judged(str(CONFIGS / "light-rotor.yaml"))
    point = next(p for p in document["points"] if p["point"] == "test-26")
    advice = [a for a in point["advice"] if a["reaches_gate"]]
    assert advice and all("confirmed" in a for a in advice)
    spec = load_spec(CONFIGS / "light-rotor.yaml").spec
    base = spec.point_inputs(0)
    gate = point["min_margin"]
    for entry in advice[:3]:
        # confirmed: the changed point's start-up on the exact engine does not stop even with the
        # breakaway impulse T_s - T_c (T_c given in the spec) raised by the gate's factor
        transformer, fluid, conditions = with_values(base, [(SWEEPABLE[entry["parameter"]], entry["value"])])
        T_c = float(transformer.coulomb_friction_torque)
        raised = dataclasses.replace(transformer, static_friction_torque=T_c + gate * (float(transformer.static_friction_torque) - T_c))
        run = run_simulation(raised, fluid, OperatingConditions(conditions.swash_angle, conditions.supply_pressure,
                                                                conditions.load_flow), duration=2.0)
        assert (run.summary.verdict == "stable") == entry["confirmed"], entry["parameter"]


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_the_verdict_codes_of_many_draws_are_the_verdicts_one_a_point(cavitation: str) -> None:
    """nonlinear_verdict_codes (a study's draws: arrays, no object a draw) gives each point the
    verdict nonlinear_verdicts gives it, on 600 random variants of the prototype drawn wide enough
    to hold every verdict the closed form gives here (no-breakaway at a high T_s, stable, creeps)
    and the points whose closed form is the engine's (docs/derivations.md section 20)."""
    from conftest import low_flow_point, prototype_fluid, prototype_transformer
    from hydrocreep.engines.fidelity import nonlinear_verdict_codes, nonlinear_verdicts
    from hydrocreep.model.assessment import VERDICTS, assess_points
    from hydrocreep.model.linear_range import closed_form_is_exact

    rng = np.random.default_rng(31)
    n = 600
    transformer = prototype_transformer(static_friction_torque=rng.uniform(5.0, 80.0, n),
                                        leakage_coefficient=4.26e-9 * np.exp(rng.uniform(-3.0, 3.0, n)),
                                        viscous_loss=2.35e4 * np.exp(rng.uniform(-2.0, 2.0, n)),
                                        rotor_inertia=0.01 * np.exp(rng.uniform(-2.0, 2.0, n)))
    fluid, conditions = prototype_fluid(), low_flow_point(load_flow=rng.uniform(5.0, 60.0, n) / 60000.0)
    assessment = assess_points(transformer, fluid, conditions)
    linear = list(assessment.verdicts())
    expected = [VERDICTS.index(v) for v in nonlinear_verdicts(transformer, fluid, conditions, linear, cavitation)]
    found = nonlinear_verdict_codes(transformer, fluid, conditions, assessment, cavitation)
    assert found.tolist() == expected
    kinds = {VERDICTS[code] for code in expected}
    assert {"stable", "creeps", "no-breakaway"} <= kinds, kinds
    exact = closed_form_is_exact(transformer, fluid, conditions, assessment, np.zeros(n, dtype=bool))
    assert 0 < np.count_nonzero(exact) < n   # both paths of the engine's verdict are taken

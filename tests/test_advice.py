"""What to change: each suggested value, put back into the design, meets the gate exactly;
where no value does, the best margin is the largest there is."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.parameters import SWEEPABLE, with_values
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.advice import ADVISABLE, advise

runner = CliRunner()
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()


def margin_with(base: tuple, path: str, value: float) -> tuple[str, float]:
    result = assess_points(*with_values(base, [(SWEEPABLE[path], value)]))
    return result.verdict().value, float(result.margin)


@pytest.mark.parametrize("config, index, gate", [("prototype.yaml", 0, 1.1), ("light-rotor.yaml", 1, 1.0),
                                                 ("prototype.yaml", 1, 2.0)])
def test_each_suggested_value_meets_the_gate(config: str, index: int, gate: float) -> None:
    spec = load_spec(CONFIGS / config).spec
    base = spec.point_inputs(index)
    suggestions = advise(*base, gate)
    reaching = [s for s in suggestions if s.reaches_gate]
    assert len(reaching) >= 5
    for s in reaching:
        verdict, margin = margin_with(base, s.parameter, s.value)
        assert verdict == "stable", s
        # the bisection stops at a relative width of 1e-12; the margin is smooth there
        assert margin == pytest.approx(gate, rel=1e-6), s
    kinds = [s.kind for s in suggestions]
    assert kinds == sorted(kinds)  # design changes ("design" < "operation") before operating ones
    for kind in ("design", "operation"):
        mine = [s for s in suggestions if s.kind == kind]
        reaching_here = [s for s in mine if s.reaches_gate]
        ranked = [abs(np.log1p(s.relative_change)) for s in reaching_here]
        # smallest change first, changes equal to 6 digits (the crossings are located to 1e-12)
        # in either order
        assert all(later >= earlier * (1 - 1e-6) for earlier, later in itertools.pairwise(ranked))
        assert mine[: len(reaching_here)] == reaching_here  # those that reach the gate first


def test_equal_changes_keep_the_registry_order() -> None:
    """The closed form's margin depends on the rotor inertia J and the oil volume V0 through
    J/V0 alone (checked here by assessing both), so raising J r-fold and lowering V0 r-fold are
    equal changes that differ in rounding only: J (first in the registry) comes first, always."""
    spec = load_spec(CONFIGS / "prototype.yaml").spec
    base = spec.point_inputs(0)
    for ratio in (1.7, 4.56):
        _, raised = margin_with(base, "transformer.rotor_inertia", float(spec.transformer.rotor_inertia) * ratio)
        _, lowered = margin_with(base, "transformer.fluid_volume", float(spec.transformer.fluid_volume) / ratio)
        assert raised == pytest.approx(lowered, rel=1e-14)
    for gate in (1.1, 1.3, 2.0):
        order = [s.parameter for s in advise(*base, gate) if s.reaches_gate]
        assert order.index("transformer.rotor_inertia") + 1 == order.index("transformer.fluid_volume")


def test_where_nothing_reaches_the_gate_the_best_margin_is_the_largest() -> None:
    spec = load_spec(CONFIGS / "prototype.yaml").spec
    base = spec.point_inputs(0)
    (suggestion,) = [s for s in advise(*base, 1.1) if s.parameter == "transformer.loss_coefficients.mechanical"]
    assert not suggestion.reaches_gate
    # the range advice searches (C_f's typical range ends at 0.2: hydrocreep.model.parameters), 40x finer
    dense = np.linspace(0.0537 / 100, 0.2 * (1 - 1e-9), 200_001)
    result = assess_points(*with_values(base, [(SWEEPABLE["transformer.loss_coefficients.mechanical"], dense)]))
    brute = float(np.max(result.margin))
    assert suggestion.best_margin >= brute - 1e-9
    assert margin_with(base, suggestion.parameter, suggestion.value)[1] == pytest.approx(suggestion.best_margin, rel=1e-12)


def test_judge_json_carries_the_advice_contract() -> None:
    result = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json"])
    points = {p["point"]: p for p in json.loads(result.stdout)["points"]}
    advice = points["low-flow"]["advice"]
    assert "advice" not in points["rated"]  # it passes: advice only with --advise
    # at the default (nonlinear) fidelity a suggestion that reaches the gate is the engine's, confirmed
    assert set(advice[0]) == {"parameter", "kind", "value", "unit", "relative_change", "reaches_gate", "best_margin",
                              "confirmed"}
    assert {a["kind"] for a in advice} <= {"design", "operation"}
    flow = next(a for a in advice if a["parameter"] == "load_flow")
    assert flow["unit"] == "m^3/s" and flow["reaches_gate"] and flow["relative_change"] > 0
    every = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json", "--advise"])
    assert "advice" in {p["point"]: p for p in json.loads(every.stdout)["points"]}["rated"]


def test_ci_messages_carry_the_two_smallest_changes() -> None:
    result = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "sarif", "--fidelity", "linear"])
    message = json.loads(result.stdout)["runs"][0]["results"][0]["message"]["text"]
    assert "to pass: lower transformer.static_friction_torque to 23.4 N*m" in message
    assert message.count(" to ") >= 2


def test_the_spec_may_restrict_and_bound_the_advice(tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(PROTOTYPE + "advise:\n  parameters: [transformer.rotor_inertia, load_flow]\n"
                    "  bounds:\n    load_flow: [20 L/min, 30 L/min]\n")
    document = json.loads(runner.invoke(app, ["judge", str(spec), "-f", "json"]).stdout)
    advice = {a["parameter"]: a for a in document["points"][0]["advice"]}
    assert set(advice) == {"transformer.rotor_inertia", "load_flow"}
    assert not advice["load_flow"]["reaches_gate"]  # 34.2 L/min would, but lies beyond 30
    assert advice["load_flow"]["value"] == pytest.approx(30 / 60000, rel=1e-6)


@pytest.mark.parametrize("block, message", [
    ("advise:\n  parameters: [transformer.rotor_inertai]\n", "did you mean 'transformer.rotor_inertia'"),
    ("advise:\n  bounds:\n    load_flow: [20 bar, 30 bar]\n", "is not a volume flow"),
    ("advise:\n  bounds:\n    load_flow: [30 L/min, 20 L/min]\n", "backwards"),
])
def test_bad_advice_settings_are_located_errors(tmp_path: Path, block: str, message: str) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(PROTOTYPE + block)
    result = runner.invoke(app, ["judge", str(spec)])
    assert result.exit_code == 2 and message in result.stderr and "spec.yaml:" in result.stderr


def test_every_advisable_parameter_is_sweepable() -> None:
    assert set(ADVISABLE) <= set(SWEEPABLE)


def test_advice_keeps_eq_4_where_the_spec_gives_no_coulomb_torque() -> None:
    """Without T_c the model takes Eq. 4 at breakaway; every other parameter's suggestion must be
    judged that way too (it was once judged with T_c set to 1 N*m, off by 9 % in margin)."""
    from hydrocreep.specfile.loader import parse_spec

    text = "\n".join(line for line in PROTOTYPE.splitlines() if "coulomb_friction_torque" not in line)
    spec = parse_spec(text, str(CONFIGS / "no-coulomb.yaml")).spec
    base = spec.point_inputs(0)
    assert base[0].coulomb_friction_torque is None
    reaching = [s for s in advise(*base, 1.1) if s.reaches_gate]
    assert len(reaching) >= 5 and "transformer.coulomb_friction_torque" not in [s.parameter for s in reaching]
    for s in reaching:
        verdict, margin = margin_with(base, s.parameter, s.value)
        assert verdict == "stable" and margin == pytest.approx(1.1, rel=1e-6), s


@pytest.mark.slow
def test_a_points_advice_does_not_depend_on_the_others_advised_with_it() -> None:
    from hydrocreep.gate.judge import _stack
    from hydrocreep.model.design import rows_of
    from hydrocreep.studies.advice import advise_points

    spec = load_spec(CONFIGS / "light-rotor.yaml")
    transformer, fluid, conditions, _ = _stack([spec, load_spec(CONFIGS / "prototype.yaml")])
    count = len(np.asarray(conditions.load_flow))
    gates = np.full(count, 1.1)
    together = advise_points(transformer, fluid, conditions, gates)
    for k in range(count):
        alone = advise_points(*(rows_of(item, np.array([k])) for item in (transformer, fluid, conditions)), gates[:1])
        assert alone[0] == together[k]

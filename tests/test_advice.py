"""What to change: each suggested value, put back into the design, meets the gate exactly;
where no value does, the best margin is the largest there is."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, DEG, STARTING_PROTOTYPE, low_flow_point, prototype_fluid, prototype_transformer
from hydrocreep.cli.app import app
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.parameters import MAX_STEADY_SPEED, SWEEPABLE, with_values
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.advice import ADVISABLE, advise, field_limits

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


def test_judge_json_carries_the_advice_contract(tmp_path: Path) -> None:
    spec = tmp_path / "prototype.yaml"
    spec.write_text(STARTING_PROTOTYPE)   # its low-flow point fails on its margin alone
    result = runner.invoke(app, ["judge", str(spec), "-f", "json"])
    points = {p["point"]: p for p in json.loads(result.stdout)["points"]}
    advice = points["low-flow"]["advice"]
    assert "advice" not in points["rated"]  # it passes: advice only with --advise
    # at the default (nonlinear) fidelity a suggestion that reaches the gate is the engine's, confirmed
    assert set(advice[0]) == {"parameter", "kind", "value", "unit", "relative_change", "reaches_gate", "best_margin",
                              "confirmed"}
    assert {a["kind"] for a in advice} <= {"design", "operation"}
    flow = next(a for a in advice if a["parameter"] == "load_flow")
    assert flow["unit"] == "m^3/s" and flow["reaches_gate"] and flow["relative_change"] > 0
    every = runner.invoke(app, ["judge", str(spec), "-f", "json", "--advise"])
    assert "advice" in {p["point"]: p for p in json.loads(every.stdout)["points"]}["rated"]


def test_ci_messages_carry_the_two_smallest_changes(tmp_path: Path) -> None:
    spec = tmp_path / "prototype.yaml"
    spec.write_text(STARTING_PROTOTYPE)   # its low-flow point fails on its margin alone
    result = runner.invoke(app, ["judge", str(spec), "-f", "sarif", "--fidelity", "linear"])
    message = json.loads(result.stdout)["runs"][0]["results"][0]["message"]["text"]
    assert "to pass: lower transformer.static_friction_torque to " in message
    assert message.count(" to ") >= 3   # "to pass", and two changes


def test_advice_on_a_point_that_cannot_start_is_where_it_starts() -> None:
    """The prototype's low-flow point creeps and cannot start at 34.5 % of its rotor angles at
    10 MPa: the margin's advice (a lower T_s of 23.4 N*m on the closed form, a heavier rotor, less
    oil) would leave it unable to start, so the one change named is T_s below the least torque of
    its pistons, 12.9545 N*m (the brute force of tests/test_startability.py), moved a relative 1e-3
    below it (so that the value written as printed starts the rotor too), and no other."""
    result = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "sarif", "--fidelity", "linear"])
    message = json.loads(result.stdout)["runs"][0]["results"][0]["message"]["text"]
    assert "to pass: lower transformer.static_friction_torque to 12.94 N*m" in message
    assert "rotor_inertia" not in message and "fluid_volume" not in message
    document = json.loads(runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json"]).stdout)
    (advice,) = [a for a in {p["point"]: p for p in document["points"]}["low-flow"]["advice"] if a["reaches_gate"]]
    assert advice["parameter"] == "transformer.static_friction_torque" and advice["confirmed"]
    assert advice["value"] == pytest.approx(12.954466926710147 * (1 - 1e-3), rel=1e-9)


def test_the_spec_may_restrict_and_bound_the_advice(tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(STARTING_PROTOTYPE + "advise:\n  parameters: [transformer.rotor_inertia, load_flow]\n"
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


def test_a_few_points_are_advised_in_one_assessment_a_step(monkeypatch: pytest.MonkeyPatch) -> None:
    """A point's twelve parameters advance together, one assessment a step of each search, not
    one a parameter: the prototype's creeping point advised on all of them takes at most two
    assessments more than the parameter alone that takes the most (a stage some parameters do
    not need, a pass window or a margin rising to an end, is one call more)."""
    import hydrocreep.studies.advice as advice_module

    calls: list[int] = []
    real = advice_module.assess_gate_reading

    def counted(*args: Any) -> Any:
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(advice_module, "assess_gate_reading", counted)
    base = load_spec(CONFIGS / "prototype.yaml").spec.point_inputs(0)
    alone = []
    for path in ADVISABLE:
        calls.clear()
        advise(*base, 1.1, parameters=[path])
        alone.append(len(calls))
    calls.clear()
    advise(*base, 1.1)
    assert len(calls) <= max(alone) + 2, (len(calls), alone)


def test_equal_points_are_advised_once_with_the_same_suggestions(monkeypatch: pytest.MonkeyPatch) -> None:
    """A spec's points repeated (the prototype's two, each four times, one of them at another
    gate) cost one advice each: the block advised holds the three distinct (inputs, gate) points,
    and every copy gets the suggestions of its point advised alone, in a list of its own."""
    import hydrocreep.studies.advice as advice_module
    from hydrocreep.gate.judge import _stack
    from hydrocreep.model.design import rows_of

    transformer, fluid, conditions, _ = _stack([load_spec(CONFIGS / "prototype.yaml")])
    rows = np.array([0, 1, 0, 1, 1, 0, 0, 1])
    inputs = [rows_of(item, rows) for item in (transformer, fluid, conditions)]
    gates = np.array([1.1, 1.1, 1.1, 1.1, 1.1, 1.1, 1.3, 1.1])
    sizes: list[int] = []
    real = advice_module._advise_block

    def counted(*args: Any) -> Any:
        sizes.append(int(np.size(args[3])))
        return real(*args)

    monkeypatch.setattr(advice_module, "_advise_block", counted)
    together = advice_module.advise_points(*inputs, gates)
    assert sizes == [3]
    monkeypatch.setattr(advice_module, "_advise_block", real)
    for k, row in enumerate(rows):
        alone = advice_module.advise_points(*(rows_of(item, np.array([row])) for item in (transformer, fluid, conditions)),
                                            gates[k:k + 1])
        assert together[k] == alone[0]
    assert together[0] is not together[2]
    assert together[6] != together[0]   # another gate, another advice


# --- against a dense scan of each parameter -------------------------------------------------------

def _passing(base: tuple, path: str, values: np.ndarray, gate: float) -> tuple[np.ndarray, np.ndarray]:
    """(passes, margin) of the point with ``path`` at each of ``values``, as the gate reads a
    closed-form judgement: stable with Z/Z0 >= gate; the margin -inf where the point is not judged
    (no breakaway, contradicting friction, or a steady speed beyond MAX_STEADY_SPEED)."""
    with np.errstate(all="ignore"):
        result = assess_points(*with_values(base, [(SWEEPABLE[path], np.asarray(values, dtype=float))]))
    verdicts = np.asarray(result.verdicts())
    judged = np.isin(verdicts, ["stable", "creeps"]) & (np.abs(np.asarray(result.steady_speed)) <= MAX_STEADY_SPEED)
    margin = np.where(judged, np.asarray(result.margin, dtype=float), -np.inf)
    return (verdicts == "stable") & (margin >= gate), margin


def _dense_reference(base: tuple, path: str, gate: float, count: int) -> tuple[str, float]:
    """What the advice should say of ``path``, from ``count`` log-spaced values over the range
    advice searches (the present value / 100 to x 100 within the field's limits, as documented):
    ("cross", the passing end of the crossing nearest the present value in ratio, narrowed on
    pass/fail to 1e-14), ("best", the largest margin on the scan) or ("none", nan)."""
    present = float(SWEEPABLE[path].value_in(base))
    low, high = (float(end) for end in field_limits(path, float(base[0].wrap_angle_T)))
    values = np.sort(np.append(np.geomspace(max(low, present / 100), min(high, present * 100), count), present))
    passes, margin = _passing(base, path, values, gate)
    change = np.nonzero(passes[1:] != passes[:-1])[0]
    if change.size:
        a, b = values[change], values[change + 1]
        distance = np.minimum(np.abs(np.log(a / present)), np.abs(np.log(b / present)))
        j = int(np.argmin(distance))
        left, right = float(a[j]), float(b[j])
        left_passes = bool(passes[change[j]])
        while right / left - 1.0 > 1e-14:
            # a bisection 256 values at a time (one judgement of an array, not eight of one
            # value): the first value judged otherwise than the left end is the new right end
            trial = np.geomspace(left, right, 257)
            first = int(np.argmax(_passing(base, path, trial, gate)[0] != left_passes))
            assert first > 0, (path, left, right)
            left, right = float(trial[first - 1]), float(trial[first])
        return "cross", _off_an_edge(base, path, gate, present, left if left_passes else right)
    best = int(np.argmax(margin))
    return ("best", float(margin[best])) if np.isfinite(margin[best]) else ("none", math.nan)


def _off_an_edge(base: tuple, path: str, gate: float, present: float, value: float) -> float:
    """A failing point's crossing ``value`` moved a relative 1e-3 on, away from the present value,
    where a relative 1e-3 back toward it the point has no margin at all (no breakaway, friction
    that contradicts itself): the crossing is the edge of the model's validity, and the value
    the advice gives is inside it by more than the four digits it is printed with (where that
    still passes)."""
    if _passing(base, path, [present], gate)[0][0]:
        return value
    direction = math.copysign(1.0, value - present)
    if np.isfinite(_passing(base, path, [value * (1.0 - direction * 1e-3)], gate)[1][0]):
        return value
    moved = value * (1.0 + direction * 1e-3)
    return moved if _passing(base, path, [moved], gate)[0][0] else value


def _random_points(count: int, seed: int) -> list[tuple[tuple, float]]:
    """Points about the prototype: every loss, friction, inertia and oil value drawn log-uniformly
    over a decade or so, the operating point over the shipped configs' ranges, a gate of 1, 1.1 or 1.5."""
    rng = np.random.default_rng(seed)

    def drawn(low: float, high: float) -> float:
        return float(np.exp(rng.uniform(math.log(low), math.log(high))))

    points = []
    for _ in range(count):
        transformer = prototype_transformer(
            rotor_inertia=drawn(0.002, 0.05), fluid_volume=drawn(2e-4, 3e-3), static_friction_torque=drawn(10, 60),
            viscous_loss=drawn(5e3, 1e5), mechanical_loss=drawn(0.02, 0.12), leakage_coefficient=drawn(1e-9, 2e-8),
            coulomb_friction_torque=drawn(0.5, 5))
        fluid = prototype_fluid(viscosity=drawn(0.01, 0.1), compressibility=1 / drawn(1e9, 2e9))
        point = low_flow_point(swash_angle=rng.uniform(15, 70) * DEG, supply_pressure=rng.uniform(8e6, 21e6),
                               load_flow=drawn(5, 60) / 60000)
        points.append(((transformer, fluid, point), float(rng.choice([1.0, 1.1, 1.5]))))
    return points


def _check_against_dense(count: int, seed: int, dense: int) -> None:
    for base, gate in _random_points(count, seed):
        with np.errstate(all="ignore"):
            made = {s.parameter: s for s in advise(*base, gate)}
        for path in ADVISABLE:
            kind, expected = _dense_reference(base, path, gate, dense)
            suggestion = made.get(path)
            if kind == "cross":
                # the same crossing: both located to 1e-12 or finer, on its passing side
                assert suggestion is not None and suggestion.reaches_gate, (path, expected)
                assert suggestion.value == pytest.approx(expected, rel=2e-12), path
                assert _passing(base, path, [suggestion.value], gate)[0][0], path
            elif kind == "best":
                # never below the scan's best (the refinement only raises it), to rounding; where
                # the point passes already, every value of the scan may pass
                assert suggestion is not None, path
                assert suggestion.best_margin >= expected * (1 - 1e-12), path
                assert suggestion.reaches_gate == (suggestion.best_margin >= gate), path
            else:
                assert suggestion is None, path


def test_the_advice_is_the_dense_scan_s_on_random_points() -> None:
    """Three random points, every parameter: the crossing a 2,001-value scan and a bisection find
    (the second point's swash angle passes in a window 6 % wide below its steady-speed limit,
    narrower than a cell of the advice's grid, 26 %), or the scan's best margin."""
    _check_against_dense(3, 5, 2001)


@pytest.mark.slow
def test_the_advice_is_the_dense_scan_s_on_many_random_points() -> None:
    """The same on 60 random points (720 parameters) against an 8,001-value scan."""
    _check_against_dense(60, 11, 8001)


@pytest.mark.parametrize("arguments, advised", [(["-f", "csv"], False), (["-f", "markdown"], False),
                                                (["-f", "csv", "--report", "json=-"], True), (["-f", "json"], True),
                                                (["-f", "junit"], True), ([], True)])
def test_advice_is_found_only_where_something_shows_it(arguments: list[str], advised: bool,
                                                       monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """CSV and Markdown on standard output say nothing of what to change, so their judge finds no
    advice (half of a default-fidelity judge of the prototype: the engine confirms each
    suggestion); every other output, a --report of one, or the tables (text) do. The CSV is the
    same bytes either way."""
    import hydrocreep.studies.advice as advice_module

    calls: list[int] = []
    real = advice_module.advise_points

    def counted(*args: Any, **kwargs: Any) -> Any:
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(advice_module, "advise_points", counted)
    arguments = [a.replace("json=-", f"json={tmp_path / 'r.json'}") for a in arguments]
    result = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "--fidelity", "linear", *arguments])
    assert result.exit_code == 1, result.output   # the 26 L/min point creeps
    assert bool(calls) == advised
    if arguments == ["-f", "csv"]:
        monkeypatch.setattr("hydrocreep.report.registry.advice_shown", lambda *args: True)
        again = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "--fidelity", "linear", *arguments])
        assert again.stdout == result.stdout and calls


def test_a_change_of_supply_pressure_that_cannot_start_is_bisected_to_where_it_starts(tmp_path: Path) -> None:
    """A raise of the supply pressure that leaves the prototype unable to start is moved to where
    it starts at every angle. At rest at zero load pressure the pistons' torque is P_A D_A(phi)
    (no back pressure), proportional to P_A, so the least one reaches T_s = 30.1 N*m at
    P_A = 10 MPa * 30.1 / 12.9545 = 23.236 MPa (the brute force's least torque at 10 MPa,
    tests/test_startability.py); bisected to 2^-40 of its bracket, on the starting side."""
    from hydrocreep.gate.judge import judge_specs
    from hydrocreep.gate.start_advice import _Asked, _start_values
    from hydrocreep.model.design import joined
    from hydrocreep.studies.suggestions import Suggestion

    spec = tmp_path / "prototype.yaml"
    spec.write_text(PROTOTYPE.replace("supply_pressure: [8 MPa, 21 MPa]", "supply_pressure: [8 MPa, 30 MPa]"))
    loaded = load_spec(spec)
    design = judge_specs([loaded], fidelity="linear")[0]
    point = loaded.spec.point_inputs(0)
    inputs = tuple(joined([part]) for part in point)
    raise_to = Suggestion("supply_pressure", 12e6, "Pa", 0.2, True, 1.1)
    (found,) = _start_values(inputs, [_Asked(design, 0, 0, 0, raise_to)], "supply_pressure")
    assert found == pytest.approx(10e6 * 30.1 / 12.954466926710147 * (1 + 1e-3), rel=1e-8)   # 1e-3 inside
    lower_to = Suggestion("supply_pressure", 8.5e6, "Pa", -0.15, True, 1.1)   # down: nothing below starts it
    assert _start_values(inputs, [_Asked(design, 0, 0, 0, lower_to)], "supply_pressure") == [None]


@pytest.mark.parametrize("fidelity", ["nonlinear", "linear"])
def test_a_static_friction_at_or_below_the_coulomb_torque_is_never_advised(tmp_path: Path, fidelity: str) -> None:
    """With T_c = 14 N*m the prototype's points are stable with their margins met and cannot start
    at some rotor angles (rule cannot-start alone). The pistons start it at every angle only for
    T_s at or below their least torque at rest, 12.9545 N*m (the brute force of
    tests/test_startability.py), below T_c: there the friction data contradict each other
    (invalid-friction), so no T_s may be advised. The swash angle (the torque at rest grows with
    it) stays, and a spec with it passes. Before the fix the two parameters' suggestions shared
    their keys in the check of the margins, and T_s read the swash angle's outcome."""
    spec = tmp_path / "prototype.yaml"
    text = PROTOTYPE.replace("coulomb_friction_torque: 2 N*m", "coulomb_friction_torque: 14 N*m")
    spec.write_text(text)
    document = json.loads(runner.invoke(app, ["judge", str(spec), "-f", "json", "--fidelity", fidelity]).stdout)
    for point in document["points"]:
        assert point["verdict"] == "stable" and not point["passed"], point["point"]
        advice = {a["parameter"]: a for a in point["advice"]}
        assert set(advice) == {"swash_angle"}, point["point"]
    swash = advice["swash_angle"]["value"] * (1.0 + 1e-6) / DEG
    moved = spec.with_name("moved.yaml")
    moved.write_text(text.replace("swash_angle: 30 deg", f"swash_angle: {swash!r} deg"))
    result = runner.invoke(app, ["judge", str(moved), "-f", "json", "--fidelity", fidelity])
    assert all(p["passed"] for p in json.loads(result.stdout)["points"])


def test_where_the_torque_reserve_misplaces_the_crossing_the_rules_own_test_is_halved(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The supply pressure that starts the prototype at every angle is found by Brent's method on
    the least torque at rest less T_s, and kept only where the rule's own test (no blocked angle)
    starts it. With the measure shifted by 1 N*m (its crossing some 8 % too low) neither end of
    Brent's last bracket starts the rotor, and the bracket is halved on the rule's test instead:
    the value is the closed form's 10 MPa * 30.1 / 12.9545 all the same (the torque at rest is
    proportional to P_A; the least torque from the brute force of tests/test_startability.py)."""
    from hydrocreep.gate import start_advice
    from hydrocreep.gate.judge import judge_specs
    from hydrocreep.gate.start_advice import _Asked, _start_values
    from hydrocreep.model.design import joined
    from hydrocreep.studies.suggestions import Suggestion

    spec = tmp_path / "prototype.yaml"
    spec.write_text(PROTOTYPE.replace("supply_pressure: [8 MPa, 21 MPa]", "supply_pressure: [8 MPa, 30 MPa]"))
    loaded = load_spec(spec)
    design = judge_specs([loaded], fidelity="linear")[0]
    inputs = tuple(joined([part]) for part in loaded.spec.point_inputs(0))
    raise_to = Suggestion("supply_pressure", 12e6, "Pa", 0.2, True, 1.1)
    shifted = start_advice._torque_reserve
    monkeypatch.setattr(start_advice, "_torque_reserve", lambda *args: shifted(*args) + 1.0)
    (found,) = _start_values(inputs, [_Asked(design, 0, 0, 0, raise_to)], "supply_pressure")
    assert found == pytest.approx(10e6 * 30.1 / 12.954466926710147 * (1 + 1e-3), rel=1e-8)


def test_a_point_that_fails_cannot_start_alone_is_advised_where_it_starts(tmp_path: Path) -> None:
    """The prototype's rated point is stable with its margins met but cannot start at 34.5 % of
    its rotor angles at 10 MPa (rule cannot-start alone), so the margin's advice has nothing to
    move. Each advised parameter the start-up at rest reads gets the value nearest the present one
    at which the pistons break the rotor away at every angle, from the brute force of
    tests/test_startability.py: T_s at the least torque 12.9545 N*m; P_A at 10 MPa * 30.1/12.9545
    = 23.236 MPa (the torque at rest is proportional to P_A; the spec's bounds widened to 30 MPa to
    reach it); the swash angle where the brute force's least torque at 10 MPa crosses T_s = 30.1
    N*m (a relative 1e-6 to either side moves it by 5e-3 N*m, fifty times the grid's error of
    1e-4 N*m); each then a relative 1e-3 further into the side that starts, so that the value
    written as printed starts the rotor too. Each is confirmed on the exact engine, and a spec
    with the value passes."""
    from test_startability import GRID, brute_torque

    spec = tmp_path / "prototype.yaml"
    spec.write_text(PROTOTYPE.replace("supply_pressure: [8 MPa, 21 MPa]", "supply_pressure: [8 MPa, 30 MPa]"))
    result = runner.invoke(app, ["judge", str(spec)], env={"COLUMNS": "200"})
    assert result.exit_code == 1
    assert "to pass, rated: lower transformer.static_friction_torque to 12.94 N*m" in result.stdout
    document = json.loads(runner.invoke(app, ["judge", str(spec), "-f", "json"]).stdout)
    rated = {p["point"]: p for p in document["points"]}["rated"]
    advice = {a["parameter"]: a for a in rated["advice"]}
    assert set(advice) == {"transformer.static_friction_torque", "swash_angle", "supply_pressure"}
    assert all(a["reaches_gate"] and a["confirmed"] for a in advice.values())
    assert advice["transformer.static_friction_torque"]["value"] == pytest.approx(12.954466926710147 * (1 - 1e-3),
                                                                                   rel=1e-6)
    assert advice["supply_pressure"]["value"] == pytest.approx(10e6 * 30.1 / 12.954466926710147 * (1 + 1e-3), rel=1e-8)
    swash = advice["swash_angle"]["value"] / (1 + 1e-3)   # the crossing, before the step inside
    phi = np.linspace(0.0, 2.0 * math.pi / 9, GRID + 1)
    least = [brute_torque(prototype_transformer(), swash * (1.0 + side * 1e-6), 10e6, 0.0, phi).min() for side in (-1, 1)]
    assert least[0] < 30.1 <= least[1]
    rated_line = "  - {name: rated,    swash_angle: 30 deg, supply_pressure: 100 bar, load_flow: 40 L/min}"
    written = {"transformer.static_friction_torque": ("static_friction_torque: 30.1 N*m", "static_friction_torque: {} N*m", 1.0),
               "swash_angle": ("swash_angle: 30 deg, supply_pressure: 100 bar", "swash_angle: {} deg, supply_pressure: 100 bar",
                               DEG),
               "supply_pressure": ("supply_pressure: 100 bar, load_flow: 40", "supply_pressure: {} Pa, load_flow: 40", 1.0)}
    text = spec.read_text()
    assert rated_line in text
    for path, a in advice.items():   # a spec with the value, a relative 1e-6 further on its way, passes
        old, new, unit = written[path]
        value = a["value"] * (1.0 + math.copysign(1e-6, a["relative_change"])) / unit
        where = text if path.startswith("transformer.") else rated_line
        moved = spec.with_name(f"moved-{path}.yaml")
        moved.write_text(text.replace(where, where.replace(old, new.format(repr(value)))))
        point = {p["point"]: p for p in json.loads(runner.invoke(app, ["judge", str(moved), "-f", "json"]).stdout)["points"]}
        assert point["rated"]["passed"], (path, value)


def _with_value(text: str, parameter: str, value: float, unit: str) -> str:
    """The paper-rig spec's text with one field set (the run-26 point for a point field)."""
    import re

    written = f"{value!r}" if unit == "1" else f"{value!r} {unit}"
    field = parameter.split(".")[-1]
    if parameter in ("swash_angle", "supply_pressure"):
        line = re.search(r"  - \{name: run-26,.*", text).group(0)
        moved = re.sub(rf"{field}: [^,}}]+", f"{field}: {written}", line)
        return text.replace(line, moved)
    return re.sub(rf"(\n\s+{field}: )[^#\n]+", rf"\g<1>{written}  ", text, count=1)


@pytest.mark.parametrize("fidelity", ["nonlinear", "linear"])
def test_advice_at_a_throttle_point_passes_when_the_design_is_judged_again(tmp_path: Path, fidelity: str) -> None:
    """A throttle load is judged linearised at its operating point (C_s' and the demand Q*/2), and
    a change of the design moves that point: with J = 0.001 kg*m^2 the rig's run-26 fails its
    margin, and the closed form's advice on the linearised inputs had named a viscosity and a
    supply pressure whose designs, judged again, fail (and C_s' as the leakage). Every suggestion
    that reaches the gate, written into the spec a relative 1e-6 further on its way, now passes
    run-26 when the spec is judged again (its throttle's operating point solved anew), and no
    leakage coefficient is advised."""
    text = (CONFIGS / "paper-rig.yaml").read_text().replace("rotor_inertia: 0.01 kg*m^2", "rotor_inertia: 0.001 kg*m^2")
    spec = tmp_path / "rig.yaml"
    spec.write_text(text)
    document = json.loads(runner.invoke(app, ["judge", str(spec), "-f", "json", "--fidelity", fidelity]).stdout)
    run = {p["point"]: p for p in document["points"]}["run-26"]
    assert not run["passed"]
    reached = [a for a in run["advice"] if a["reaches_gate"]]
    assert reached and all(a["parameter"] != "transformer.loss_coefficients.leakage" for a in run["advice"])
    for a in reached:
        value = a["value"] * (1.0 + math.copysign(1e-6, a["relative_change"]))
        moved = tmp_path / f"moved-{a['parameter']}.yaml"
        moved.write_text(_with_value(text, a["parameter"], value, a["unit"]))
        again = json.loads(runner.invoke(app, ["judge", str(moved), "-f", "json", "--fidelity", fidelity]).stdout)
        assert {p["point"]: p for p in again["points"]}["run-26"]["passed"], a


@pytest.mark.parametrize("fidelity", ["nonlinear", "linear"])
def test_advice_out_of_contradicting_friction_written_as_printed_passes(tmp_path: Path, fidelity: str) -> None:
    """With T_c = 31 N*m above T_s = 30.1 N*m (eleven pistons, so that the rotor starts at every
    angle) every point is invalid-friction. The gate is met for any T_s above T_c (the breakaway
    impulse T_s - T_c tends to 0, and Z = J omega_n omega_0/(T_s - T_c), Eq. 25, without bound), so
    the crossing the advice finds is the edge T_s = T_c itself: it had been advised as 31 N*m and
    30.1 N*m (T_c), which written as printed are invalid-friction again. The values are moved a
    relative 1e-3 into the valid side, and each, written as the text prints it, passes."""
    import re

    text = PROTOTYPE.replace("coulomb_friction_torque: 2 N*m", "coulomb_friction_torque: 31 N*m").replace(
        "pistons: 9 ", "pistons: 11 ")
    spec = tmp_path / "contradicting.yaml"
    spec.write_text(text)
    output = " ".join(runner.invoke(app, ["judge", str(spec), "--fidelity", fidelity],
                                    env={"COLUMNS": "200"}).stdout.split())
    printed = dict(re.findall(r"to pass, low-flow: raise transformer\.(static_friction_torque) to ([\d.]+) N\*m", output)
                   + re.findall(r"or lower transformer\.(coulomb_friction_torque) to ([\d.]+) N\*m", output))
    assert set(printed) == {"static_friction_torque", "coulomb_friction_torque"}, output
    assert float(printed["static_friction_torque"]) > 31.0 and float(printed["coulomb_friction_torque"]) < 30.1
    for field, value in printed.items():
        old = "static_friction_torque: 30.1 N*m" if field == "static_friction_torque" else "coulomb_friction_torque: 31 N*m"
        moved = tmp_path / f"{field}.yaml"
        moved.write_text(text.replace(old, f"{field}: {value} N*m"))
        again = json.loads(runner.invoke(app, ["judge", str(moved), "-f", "json", "--fidelity", fidelity]).stdout)
        assert all(p["passed"] for p in again["points"]), (field, value)

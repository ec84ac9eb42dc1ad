"""The step-down floor (hydrocreep.engines.load_changes) against an independent integration.

The reference integrates Eq. 10 + 12 (sliding, the paper's linear model) with scipy's
``solve_ivp`` (DOP853, rtol 1e-12) from the steady state at Q1, found by solving the two steady
equations with numpy, written from the paper's equations alone (Eq. 1, 4, 5, 10, 12), not from
hydrocreep's code. The demand steps to Q2 at t = 0; the first trough of the speed is the event
d omega/dt = 0 (rising), the lowest load pressure the events dP_B/dt = 0 (rising) over the first
three natural periods (later minima are smaller excursions of a damped response). The reference
floor is the Q2 at which the trough is 0, located by Brent's method to 1e-14 m^3/s.

Tolerance 1e-6 relative (the issue's): the integration is good to ~1e-10 in the trough, so the
reference floor to ~1e-9; the closed form is exact, and a wrong undershoot factor (M against M^2,
or the overshoot of a start-up in place of a step) would differ by percent.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from reference_machine import Machine

TWO_PI = 2.0 * math.pi
#: the rated point's load flow, where the steps of these tests start [m^3/s]
RATED = 40 / 60000


def reference_step(m: Machine, Q2: float) -> tuple[float, float]:
    """(first trough of the speed [rad/s], lowest load pressure [Pa]) after the step Q1 -> Q2."""
    start = m.steady(m.Q_B)
    _, b = m.displacements
    wn = math.sqrt(b * b * (1 + m.C_f) / (TWO_PI**2 * m.J * m.beta * m.V0))   # the order of the period only

    def f(_: float, y: np.ndarray) -> tuple[float, float]:
        return m.rates(y[0], y[1], Q2)

    def trough(_: float, y: np.ndarray) -> float:
        return m.rates(y[0], y[1], Q2)[0]

    def pressure_minimum(_: float, y: np.ndarray) -> float:
        return m.rates(y[0], y[1], Q2)[1]

    trough.direction = 1.0
    pressure_minimum.direction = 1.0
    sol = solve_ivp(f, (0.0, 3 * TWO_PI / wn), list(start), events=[trough, pressure_minimum], method="DOP853",
                    rtol=1e-12, atol=[1e-9, 1e-3])
    troughs, minima = (np.reshape(found, (-1, 2)) for found in sol.y_events)
    lowest_pressure = min([start[1], *minima[:, 1]])
    # without a trough (no undershoot) the speed falls monotonically to its last value
    return (float(troughs[0, 0]) if len(troughs) else float(sol.y[0, -1])), float(lowest_pressure)


def reference_floor(m: Machine) -> float:
    return float(brentq(lambda Q2: reference_step(m, Q2)[0], 1e-9, m.Q_B * (1 - 1e-9), xtol=1e-14))


def closed_form(m: Machine, cavitation: str = "ignore") -> Any:
    from hydrocreep.engines.load_changes import step_down_floor
    from hydrocreep.model.assessment import assess_points

    t, f, c = m.inputs()
    return step_down_floor(assess_points(t, f, c), t, f, c, cavitation)


DESIGNS = {
    "prototype at 40 L/min": Machine(Q_B=RATED),
    "prototype at 26 L/min": Machine(Q_B=26 / 60000),
    "a tenth of the oil volume (zeta 0.04)": Machine(V0=1e-4),
    "a heavier rotor at 85 bar (just above breakaway, 82.4 bar)": Machine(J=0.05, P_A=8.5e6),
}


@pytest.mark.parametrize("name", list(DESIGNS))
def test_the_floor_is_where_the_integrated_step_response_first_touches_zero(name: str) -> None:
    m = DESIGNS[name]
    floor = closed_form(m)
    assert floor.reason[()] == ""
    expected = reference_floor(m)
    assert float(floor.flow) == pytest.approx(expected, rel=1e-6)
    assert float(floor.speed) == pytest.approx(m.steady(expected)[0], rel=1e-6)
    # and the lowest load pressure of that step, the test of the closed form's validity
    assert float(floor.lowest_load_pressure) == pytest.approx(reference_step(m, expected)[1], rel=1e-6)


def test_the_prototype_floor_is_the_issues_19_5_l_min() -> None:
    """The issue's number, from M = 0.96 at zeta = 0.012: about 19.5 L/min from 40 L/min."""
    assert float(closed_form(Machine(Q_B=RATED)).flow) * 60000 == pytest.approx(19.5, abs=0.05)


def test_a_floor_whose_step_cavitates_is_not_reported_for_a_cavitating_load() -> None:
    """From 40 L/min the linear response to the floor takes P_B to -1.2 MPa (the reference says
    so independently): for the cavity and clamp models the closed form does not hold there."""
    m = Machine(Q_B=RATED)
    assert reference_step(m, reference_floor(m))[1] < -1e6
    for model in ("cavity", "clamp"):
        floor = closed_form(m, model)
        assert math.isnan(float(floor.flow)) and floor.reason[()] == "cavitates"
    # at 26 L/min the step to the floor keeps P_B above 0: the same value for every model
    low = Machine(Q_B=26 / 60000)
    assert float(closed_form(low, "cavity").flow) == float(closed_form(low, "ignore").flow)


def test_an_overdamped_point_steps_to_no_flow_without_stopping() -> None:
    """zeta >= 1: no undershoot, so any step down keeps the rotor turning: the floor is 0 flow,
    where the reference's speed stays positive (leakage alone keeps it turning)."""
    m = Machine(C_s=1e-6)   # 235 times the leakage: zeta > 1
    floor = closed_form(m)
    assert float(floor.undershoot) == 0.0 and float(floor.flow) == 0.0
    assert reference_step(m, 0.0)[0] > 0.0


def _leaky_spec(tmp_path, fraction: str) -> str:
    """The prototype with 1e-7 leakage (zeta 0.16: both points stable, their steps keep P_B above 0)."""
    from conftest import CONFIGS

    text = (CONFIGS / "prototype.yaml").read_text(encoding="utf-8").replace("leakage: 4.26e-9", "leakage: 1.0e-7")
    text = text.replace("  min_margin: 1.1 ", f"  min_step_down: {fraction}\n  min_margin: 1.1 ")
    path = tmp_path / "leaky.yaml"
    path.write_text(text, encoding="utf-8")
    return str(path)


@pytest.mark.parametrize("fraction", ["0.24", "0.27", "0.5"])
def test_the_step_down_gate_fails_where_the_integrated_step_stops_with_its_own_rule(tmp_path: Path, fraction: str) -> None:
    import json

    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    path = _leaky_spec(tmp_path, fraction)
    expected = {}
    for name, flow in (("low-flow", 26 / 60000), ("rated", 40 / 60000)):
        m = Machine(C_s=1e-7, Q_B=flow)
        trough, lowest_pressure = reference_step(m, flow * float(fraction))
        assert lowest_pressure > 0.0     # the step is inside the closed form's validity for a cavity load
        expected[name] = trough > 0.0
    # the floors are 25.4 % and 29.5 % of the flow: 0.24 stops both, 0.27 the rated point only, 0.5 neither
    assert list(expected.values()) == {"0.24": [False, False], "0.27": [True, False], "0.5": [True, True]}[fraction]
    result = CliRunner().invoke(app, ["judge", path, "--format", "json"])
    points = {p["point"]: p for p in json.loads(result.stdout)["points"]}
    assert {name: p["step_down_passed"] for name, p in points.items()} == expected
    # at 30 deg the prototype's pistons cannot break the rotor away at a third of the angles: every
    # point fails cannot-start as well
    assert result.exit_code == 1
    sarif = json.loads(CliRunner().invoke(app, ["judge", path, "--format", "sarif"]).stdout)
    rules = {r["ruleId"]: r["locations"][0]["physicalLocation"]["region"]["startLine"] for r in sarif["runs"][0]["results"]}
    # a result for each rule a point breaks: every point cannot start, and some stop after the step too
    assert set(rules) == {"cannot-start"} | {"step-down" for survives in expected.values() if not survives}


def test_a_step_down_fraction_out_of_range_is_refused_at_its_line(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    path = _leaky_spec(tmp_path, "1.5")
    result = CliRunner().invoke(app, ["judge", path])
    line = next(k for k, text in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1)
                if "min_step_down" in text)
    assert result.exit_code == 2 and f"leaky.yaml:{line}: gate.min_step_down" in result.output
    assert "Traceback" not in result.output


def test_the_schema_knows_the_step_down_gate() -> None:
    from hydrocreep.specfile.schema import spec_json_schema

    gate = spec_json_schema()["$defs"]["GateSpec"]["properties"]["min_step_down"]
    assert "step" in str(gate)


@pytest.mark.slow
@pytest.mark.parametrize("fidelity", ["nonlinear", "linear"])
@pytest.mark.usefixtures("each_rating_once")   # the plate of the three formats rated once (tests/conftest.py)
def test_the_nameplate_gives_each_points_floor_with_its_conditions(fidelity: str) -> None:
    """configs/prototype.yaml: the low-flow point's floor is the reference's (its step keeps P_B
    above 0): to 1e-6 at linear fidelity (the closed form), within the engine's bracket at
    nonlinear (as judge's, below). The rated point's step to its linear floor cavitates: the
    cavity load has none given by the closed form, and one from the engine at nonlinear
    fidelity, the same as judge gives at that fidelity (one floor per point and fidelity)."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    result = CliRunner().invoke(app, ["nameplate", str(CONFIGS / "prototype.yaml"), "--format", "json",
                                      "--fidelity", fidelity])
    assert result.exit_code == 0
    low_speed = json.loads(result.stdout)["low_speed"]
    floors = {p["point"]: p for p in low_speed["step_down"]["points"]}
    expected = reference_floor(Machine(Q_B=26 / 60000))
    if fidelity == "linear":
        assert floors["low-flow"]["step_down_floor"] == pytest.approx(expected, rel=1e-6)
        assert floors["rated"]["step_down_floor"] is None and floors["rated"]["not_reported"] == "cavitates"
    else:
        assert expected - 1e-12 <= floors["low-flow"]["step_down_floor"] <= expected + 1e-6 * 26 / 60000 + 1e-12
        judged = CliRunner().invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "--format", "json"])
        points = {p["point"]: p for p in json.loads(judged.stdout)["points"]}
        for name in ("low-flow", "rated"):
            assert floors[name]["step_down_floor"] == points[name]["step_down_floor"]
    assert floors["low-flow"]["conditions"] == {"fidelity": fidelity, "cavitation": "cavity", "viscosity": 0.04,
                                                "from": "the steady state at the point's load flow"}
    # the data sheet: each use's floor with its conditions
    starting = low_speed["starting"]
    assert starting["conditions"]["viscosity"] == 0.04 and starting["conditions"]["load"] == "constant-flow"
    assert starting["lowest_stable_flow"] == json.loads(result.stdout)["rating"]["lowest_stable_flow"]
    smooth = low_speed["smooth_running"]
    assert smooth["rated"] is True and smooth["conditions"]["load"] == "constant-flow"
    assert smooth["conditions"]["fidelity"] == "piston" and smooth["max_speed_ripple"] == 0.1
    for output in ("text", "markdown"):
        text = CliRunner().invoke(app, ["nameplate", str(CONFIGS / "prototype.yaml"), "--format", output,
                                        "--fidelity", fidelity]).stdout
        cells = " ".join(re.sub(r"[│┃|]", " ", text).split())  # the table's cells, their lines joined
        assert "step down from low-flow" in cells and "12.65 L/min at 279.9 rpm" in cells
        assert "start from standstill" in cells and "oil 40.00 mPa*s" in cells.replace("\\*", "*")


def _simulate(args: list[str]) -> tuple[int, dict[str, Any]]:
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    result = CliRunner().invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--format", "json", *args])
    return result.exit_code, (json.loads(result.stdout) if result.exit_code == 0 else {"output": result.output})


@pytest.mark.parametrize("margin", [-0.01, 0.01])
def test_a_step_below_the_floor_stops_the_rotor_in_simulate_and_one_above_does_not(margin: float) -> None:
    """The low-flow point (26 L/min, a cavity load): the floor from the reference integration,
    12.65 L/min; a step 0.01 L/min below it stops the running rotor, 0.01 L/min above it not.
    The step's response keeps P_B above 0, so the cavity model's engine meets the same floor."""
    floor = reference_floor(Machine(Q_B=26 / 60000)) * 60000
    target = floor + margin
    code, document = _simulate(["--point", "low-flow", "--from-steady", "--step", f"0.2 s: {target:.6f} L/min",
                                "--duration", "1.5 s"])
    assert code == 0, document
    (change,) = document["summary"]["load_changes"]
    assert change["time"] == pytest.approx(0.2, rel=1e-12)
    assert change["load_flow"] == pytest.approx(target / 60000, rel=1e-6)   # written to 1e-6 L/min
    assert (change["stops"] > 0) == (margin < 0) and (document["summary"]["stops"] > 0) == (margin < 0)


def test_the_engine_after_a_step_meets_the_integrated_trough() -> None:
    """From the steady state at 26 L/min to 18 L/min: the exact engine's lowest speed after the
    step is the reference's first trough (1e-9 relative: closed forms against rtol 1e-12)."""
    from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip

    m = Machine(Q_B=26 / 60000)
    trough, lowest_pressure = reference_step(m, 18 / 60000)
    assert lowest_pressure > 0.0   # no cavity: the engine's slide is the reference's whole response
    run = simulate_stick_slip(SlideSystem.from_design(*m.inputs()), 0.5, "cavity", steady_start=True,
                              load_steps=[(0.1, 18 / 60000)])
    ((_, _, lowest, stops, _),) = run.load_change_responses()
    assert stops == 0 and lowest == pytest.approx(trough, rel=1e-9)
    speed, _, state = run.trace(np.array([0.0, 0.05, 0.0999]))
    assert speed == pytest.approx([m.steady(m.Q_B)[0]] * 3, rel=1e-12) and set(state) == {"slide"}


@pytest.mark.parametrize("text", ["1 s 20 L/min", "1 s: 20 bar", "-1 s: 20 L/min", "1 s: 30 L/min over",
                                  "1 s: 30 L/min over 2 bar", "1 s: 30 L/min over -0.2 s"])
def test_a_step_that_cannot_be_read_is_refused_with_exit_2(text: str) -> None:
    code, document = _simulate(["--step", text])
    assert code == 2 and "--step" in document["output"] and "Traceback" not in document["output"]


@pytest.mark.slow
def test_at_nonlinear_fidelity_the_floor_is_bisected_on_the_exact_engine() -> None:
    """judge --fidelity nonlinear: the low-flow point's floor (its step keeps P_B above 0) is the
    reference's within the bisection's width, 1e-6 of the point's flow, and never below it (the
    upper end of the bracket, a flow known not to stop); the rated point, whose linear floor
    cavitates, now has one from the engine with the cavity model."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    result = CliRunner().invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "--fidelity", "nonlinear",
                                      "--format", "json"])
    points = {p["point"]: p for p in json.loads(result.stdout)["points"]}
    low = points["low-flow"]
    expected = reference_floor(Machine(Q_B=26 / 60000))
    assert expected - 1e-12 <= low["step_down_floor"] <= expected + 1e-6 * 26 / 60000 + 1e-12
    assert low["step_down_floor_conditions"]["fidelity"] == "nonlinear"
    rated = points["rated"]
    assert rated["step_down_floor_not_reported"] is None and 0 < rated["step_down_floor"] < 40 / 60000


def _point_with_steps(tmp_path, steps: str) -> str:
    from conftest import CONFIGS

    text = (CONFIGS / "prototype.yaml").read_text(encoding="utf-8").replace(
        "  - {name: rated,    swash_angle: 30 deg, supply_pressure: 100 bar, load_flow: 40 L/min}",
        "  - name: rated\n    swash_angle: 30 deg\n    supply_pressure: 100 bar\n    load_flow: 40 L/min\n"
        f"    load_steps: {steps}")
    path = tmp_path / "steps.yaml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_a_points_load_steps_drive_simulate(tmp_path: Path) -> None:
    """The spec's steps are the --step ones: the same summary of the change."""
    import json

    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    path = _point_with_steps(tmp_path, "[{at: 0.2 s, load_flow: 19 L/min, over: 0 s}]")
    runner = CliRunner()
    from_spec = runner.invoke(app, ["simulate", path, "--point", "rated", "--from-steady", "--duration", "0.6 s",
                                    "--format", "json"])
    from_option = runner.invoke(app, ["simulate", path, "--point", "rated", "--from-steady", "--duration", "0.6 s",
                                      "--format", "json", "--step", "0.2 s: 19 L/min"])
    assert from_spec.exit_code == 0 and from_option.exit_code == 0
    changes = json.loads(from_spec.stdout)["summary"]["load_changes"]
    assert changes == json.loads(from_option.stdout)["summary"]["load_changes"]
    assert changes[0]["stops"] > 0    # 19 L/min is below the rated point's floor (19.52 L/min)


@pytest.mark.parametrize(("steps", "field", "words"), [
    ("[{at: 0.2 s, load_flow: 19 L/min, over: -0.1 s}]", "load_steps[0].over", ">= 0"),
    ("[{at: 0.2 s, load_flow: 19 bar}]", "load_steps[0].load_flow", "volume flow"),
    ("[{at: -1 s, load_flow: 19 L/min}]", "load_steps[0].at", ">= 0"),
    ("[{load_flow: 19 L/min}]", "load_steps[0].at", ""),
])
def test_a_load_step_that_cannot_be_read_is_refused_at_its_line(tmp_path: Path, steps: str, field: str, words: str) -> None:
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    path = _point_with_steps(tmp_path, steps)
    line = next(k for k, text in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1)
                if "load_steps" in text)
    result = CliRunner().invoke(app, ["simulate", path])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert f"steps.yaml:{line}: operating_points[1].{field}" in result.output and words in result.output


def test_the_schema_knows_a_points_load_steps() -> None:
    from hydrocreep.specfile.schema import spec_json_schema

    step = spec_json_schema()["$defs"]["LoadStepSpec"]
    assert set(step["properties"]) == {"at", "load_flow", "over"} and set(step["required"]) == {"at", "load_flow"}


@pytest.mark.parametrize("new_flow", [30 / 60000, 10 / 60000])
def test_a_step_inside_a_cavity_carries_the_void_on(new_flow: float) -> None:
    """The rated point stepped to 20 L/min opens a cavity at 541.8 ms; a second step at 548 ms,
    inside it, goes on from the void the load had drawn: V_c is the integral of the deficit
    Q_B(t) - omega b/2pi over the cavity (trapezoid rule on 200,000 steps: error ~1e-14 m^3),
    across the change, and continuous at it."""
    from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip

    m = Machine(Q_B=RATED)
    system = SlideSystem.from_design(*m.inputs())
    run = simulate_stick_slip(system, 0.7, "cavity", steady_start=True,
                              load_steps=[(0.5, 20 / 60000), (0.548, new_flow)])
    cavity = next(p for p in run.phases if p.kind == "cavity")
    assert cavity.start < 0.548 == cavity.end   # cut by the change
    later = next(p for p in run.phases if p.start == 0.548)
    assert later.kind == "cavity" and later.volume > 0.0
    end = later.end if math.isfinite(later.end) else 0.7
    t = np.linspace(cavity.start, min(end, 0.7), 200_001)
    speed, _, _ = run.trace(t)
    demand = np.where(t < 0.548, 20 / 60000, new_flow)
    deficit = demand - speed * m.displacements[1] / TWO_PI
    integral = np.concatenate([[0.0], np.cumsum((deficit[1:] + deficit[:-1]) / 2 * np.diff(t))])
    # one step of the grid straddles the change, where the deficit jumps: its trapezoid is off by
    # at most (jump/2) dt ~ 1e-4 m^3/s x 4e-8 s
    assert np.max(np.abs(run.cavity_volume(t) - integral)) < 1e-11


@pytest.mark.slow
def test_at_piston_fidelity_the_floor_is_the_exact_engines_not_the_closed_forms() -> None:
    """A running rotor's step down does not pass through a breakaway angle: at piston fidelity the
    floor is the exact engine's as at nonlinear (the rated point's linear step cavitates, so the
    closed form gives none; the engine does), not the closed form's."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    def floors(fidelity: str) -> dict[str, dict[str, Any]]:
        result = CliRunner().invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "--fidelity", fidelity,
                                          "--format", "json"])
        return {p["point"]: p for p in json.loads(result.stdout)["points"]}

    piston, nonlinear = floors("piston"), floors("nonlinear")
    for name in ("low-flow", "rated"):
        assert piston[name]["step_down_floor"] == nonlinear[name]["step_down_floor"] is not None
        assert piston[name]["step_down_floor_conditions"]["fidelity"] == "nonlinear"


def test_a_throttle_points_floor_and_ramp_name_no_model_that_did_not_give_them() -> None:
    """No model gives a throttle point's step-down floor or ramp-down time: the sentence says the
    load, not the exact engine or the linear model, and why."""
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    text = " ".join(CliRunner().invoke(app, ["judge", str(CONFIGS / "paper-rig.yaml")]).stdout.split())
    # one line for the design, not two a point: no point of a throttle load has either
    assert text.count("step-down floor and min ramp-down time: not given at any point (throttle load): a step or a "
                      "ramp of the demand is set for a constant-flow load") == 1
    assert "run-26: step-down floor" not in text and "run-40: min ramp-down time" not in text
    assert "engine, throttle load" not in text and "model, throttle load" not in text
    document = json.loads(CliRunner().invoke(app, ["judge", str(CONFIGS / "paper-rig.yaml"), "-f", "json"]).stdout)
    for point in document["points"]:   # the JSON keeps each point's reason and conditions
        assert point["step_down_floor"] is None and point["step_down_floor_not_reported"] == "throttle"
        assert point["step_down_floor_conditions"]["cavitation"] is None   # a throttle needs no cavitation model
        assert point["min_ramp_down_time_conditions"]["cavitation"] is None


@pytest.mark.parametrize("fidelity", ["nonlinear", "linear"])
def test_friction_data_that_contradict_each_other_give_no_floor_and_no_ramp(tmp_path: Path, fidelity: str) -> None:
    """With T_c = 31 N*m above T_s = 30.1 N*m the friction data contradict each other (Eq. 14
    needs T_s > T_c: the verdict is invalid-friction), so no step-down floor or ramp-down time is
    given, at either fidelity; the text says so in one line a point, the JSON gives the reason."""
    import jsonschema
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app
    from hydrocreep.report.envelope import output_schema

    spec = tmp_path / "contradicting.yaml"
    spec.write_text((CONFIGS / "prototype.yaml").read_text().replace("coulomb_friction_torque: 2 N*m",
                                                                   "coulomb_friction_torque: 31 N*m"))
    text = " ".join(CliRunner().invoke(app, ["judge", str(spec), "--fidelity", fidelity]).stdout.split())
    for name in ("low-flow", "rated"):
        assert text.count(f"{name}: step-down floor and min ramp-down time not given: the friction data contradict "
                          "each other (T_c >= T_s)") == 1
        assert f"{name}: step-down floor not given" not in text and f"{name}: min ramp-down" not in text
    document = json.loads(CliRunner().invoke(app, ["judge", str(spec), "-f", "json", "--fidelity", fidelity]).stdout)
    jsonschema.Draft202012Validator(output_schema()).validate(document)
    for point in document["points"]:
        assert point["verdict"] == "invalid-friction"
        assert point["step_down_floor"] is None and point["step_down_floor_not_reported"] == "invalid-friction"
        assert point["min_ramp_down_time"] is None and point["min_ramp_down_time_not_reported"] == "invalid-friction"


def test_a_rotor_the_supply_cannot_break_away_has_no_floor_and_no_ramp() -> None:
    """light-rotor.yaml's low-supply point: at 8 MPa the start pressure of Eq. 14,
    (a P_A - 2 pi T_s)/b, is not above 0, the verdict no-breakaway: the rotor never runs, so no
    step-down floor or ramp-down time is given (one text line), where a floor had been printed."""
    import jsonschema
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app
    from hydrocreep.report.envelope import output_schema

    spec = str(CONFIGS / "light-rotor.yaml")
    text = " ".join(CliRunner().invoke(app, ["judge", spec]).stdout.split())
    assert text.count("low-supply: step-down floor and min ramp-down time not given: the supply cannot break the "
                      "rotor away (Eq. 14)") == 1
    document = json.loads(CliRunner().invoke(app, ["judge", spec, "-f", "json"]).stdout)
    jsonschema.Draft202012Validator(output_schema()).validate(document)
    point = {p["point"]: p for p in document["points"]}["low-supply"]
    assert point["verdict"] == "no-breakaway"
    assert point["step_down_floor"] is None and point["step_down_floor_not_reported"] == "no-breakaway"
    assert point["min_ramp_down_time"] is None and point["min_ramp_down_time_not_reported"] == "no-breakaway"

"""``nameplate`` and ``sweep`` at the gating fidelity: the plate of the exact engine's creep
boundary against an independent bisection of solve_ivp start-ups (tests/reference_machine.py),
each against ``judge`` at the same fidelity, the closed form beside, and the option's checks.

Every number here depends on the fidelity, so each call names it.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import hydrocreep
from conftest import CONFIGS, DEG
from hydrocreep.cli.app import app
from hydrocreep.engines.creep_boundary import FLOW_RTOL
from hydrocreep.model.assessment import VERDICTS
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.nameplate import nameplate_rating
from hydrocreep.studies.sweep import axis_from_text, run_sweep
from reference_machine import Machine, integrated_first_stop

runner = CliRunner()
PROTOTYPE = CONFIGS / "prototype.yaml"
SCHEMA = json.loads((Path(hydrocreep.__file__).parent / "schemas" / "output.schema.json").read_text())

#: The integration's own error in the flow at which a start-up stops, relative: the margins
#: tests/test_creep_boundary.py keeps on either side of the engine's boundary (events and dense
#: output to ~1e-9 of the speed; 1e-5 of the flow moves the trough by ~1e-5 of the steady speed).
ABOVE, BELOW = 2e-5, 3e-5
#: The reference bisection's last bracket, relative: ten times finer than FLOW_RTOL.
BRACKET = 1e-6


def stops_at(m: Machine, flow: float) -> bool:
    """Whether the independent start-up (cavity model) at load flow ``flow`` stops, each speed
    minimum located as an event (``troughs``, as tests/test_uncertainty_engine.py checks a unit):
    a dip below zero speed shorter than a step is found exactly, where reading the dense output at
    20,000 instants (``sampled``) cost two to three times as much. Bisected from the plate's flow
    on the 27 cells of the grids below (three units of C_s 0.8, 1 and 1.25 times), the two gave
    the same last bracket at 23 and one bracket higher (a dip the samples missed) at 4: flows
    under BRACKET apart, far inside ABOVE and BELOW."""
    return math.isfinite(integrated_first_stop(dataclasses.replace(m, Q_B=flow), "cavity", troughs=True))


def reference_boundary(m: Machine, around: float) -> tuple[float, float]:
    """(a flow that stops, a flow that does not) by bisection of the integration, BRACKET apart,
    from a bracket of +-20 % around ``around``."""
    low, high = 0.8 * around, 1.2 * around
    assert stops_at(m, low) and not stops_at(m, high), "the bracket must straddle the boundary"
    while high - low > BRACKET * high:
        middle = 0.5 * (low + high)
        if stops_at(m, middle):
            low = middle
        else:
            high = middle
    return low, high


@pytest.mark.slow
def test_the_engine_plate_is_the_worst_of_an_independent_grid_of_bisections() -> None:
    """The plate over 30-50 deg and 10-20 MPa at nonlinear fidelity against a 3 x 3 grid of
    independent bisections on the flow (and one at each place the plate reports): its worst
    flow and speed are at least every cell's (less the integration's error) and at most the
    boundary at the place it names (plus FLOW_RTOL, the engine's bracket, and that error). The
    speed of a cell is the steady speed of Eq. 10 + 12 at its boundary flow (solved by numpy)."""
    machine = Machine()
    transformer, fluid, _ = machine.inputs()
    plate = nameplate_rating(transformer, fluid, supply_pressure_range=(10e6, 20e6),
                             swash_angle_range=(30 * DEG, 50 * DEG), rows=0, fidelity="nonlinear", cavitation="cavity")
    assert plate.fidelity == "nonlinear" and plate.closed_form is not None
    flow, speed = plate.lowest_stable_flow, plate.lowest_stable_speed
    cells = [(delta, P) for delta in (30 * DEG, 40 * DEG, 50 * DEG) for P in (10e6, 15e6, 20e6)]
    for delta, P in cells:
        m = dataclasses.replace(machine, delta=delta, P_A=P)
        low, _ = reference_boundary(m, flow)
        assert flow >= low * (1 - BELOW), (delta, P)
        assert speed >= m.steady(low)[0] * (1 - BELOW), (delta, P)
    at_flow = dataclasses.replace(machine, delta=plate.flow_at[0], P_A=plate.flow_at[1])
    assert flow <= reference_boundary(at_flow, flow)[1] * (1 + FLOW_RTOL + ABOVE)
    at_speed = dataclasses.replace(machine, delta=plate.speed_at[0], P_A=plate.speed_at[1])
    high = reference_boundary(at_speed, flow)[1]
    assert speed <= at_speed.steady(high)[0] * (1 + FLOW_RTOL + ABOVE)
    # the cavity deepens the trough: the engine's plate is above the paper's (Eq. 36)
    assert flow > plate.closed_form.lowest_stable_flow * 1.01


def point_ranges(index: int = 0) -> dict[str, tuple[float, float]]:
    """The ranges of one operating point of the prototype, as the spec gives its values."""
    point = load_spec(PROTOTYPE).spec.operating_points[index]
    return {"supply_pressure_range": (point.supply_pressure,) * 2, "swash_angle_range": (point.swash_angle,) * 2}


def test_a_one_point_plate_is_judges_lowest_stable_flow_bit_for_bit() -> None:
    """A plate over one (delta, P_A) is that point's boundary: judge's at each fidelity, the
    same engine's search asked the same questions."""
    judged = hydrocreep.judge(str(PROTOTYPE), fidelity="nonlinear")
    plate = nameplate_rating(str(PROTOTYPE), **point_ranges(0), rows=0, fidelity="nonlinear")
    assert plate.lowest_stable_flow == judged.lowest_stable_flows["nonlinear"][0]
    assert plate.lowest_stable_speed == judged.lowest_stable_speeds["nonlinear"][0]
    assert plate.closed_form is not None
    assert plate.closed_form.lowest_stable_flow == judged.lowest_stable_flows["linear"][0]
    linear = nameplate_rating(str(PROTOTYPE), **point_ranges(0), rows=0, fidelity="linear")
    assert linear.fidelity == "linear" and linear.closed_form is None
    assert linear.lowest_stable_flow == plate.closed_form.lowest_stable_flow


def test_the_sweeps_engine_margin_is_judges_margin_bit_for_bit() -> None:
    """Each row of a nonlinear sweep of the load flow against judge of a spec whose points have
    those flows, written as the sweep's values are (one parse of each text): the same engine,
    batched differently, gives the same k*, verdict and what limits it."""
    texts = ["26 L/min", "31 L/min", "33 L/min", "40 L/min"]
    swept = run_sweep(str(PROTOTYPE), [axis_from_text("load_flow", values_text=", ".join(texts))], fidelity="nonlinear")
    assert swept.fidelity == "nonlinear" and swept.engine is not None
    document = yaml.safe_load(PROTOTYPE.read_text())
    first = document["operating_points"][0]
    document["operating_points"] = [{**first, "name": f"q{k}", "load_flow": text} for k, text in enumerate(texts)]
    judged = hydrocreep.judge(document, fidelity="nonlinear")
    assert list(swept.engine.margin) == list(judged.margins["nonlinear"])
    assert [VERDICTS[int(c)].value for c in swept.engine.verdict_code] == [v.value for v in judged.verdicts["nonlinear"]]
    assert list(swept.engine.limited_by) == list(judged.margin_limited_by)
    # the closed form's Z/Z0 is kept beside, and the two differ where the start-up cavitates
    assert list(np.asarray(swept.assessment.margin)) == list(judged.margins["linear"])
    assert swept.engine.margin[0] != swept.assessment.margin[0]


def test_the_sweeps_boundary_is_the_plates_flow_at_nonlinear_fidelity() -> None:
    """Along the load flow, the sweep's boundary (the engine's verdict bisected 60 times) lies
    within the plate's bracket: the plate's flow is known stable and above it by less than
    FLOW_RTOL; the closed form's boundary lies lower (Eq. 36, 31.07 L/min)."""
    swept = run_sweep(str(PROTOTYPE), [axis_from_text("load_flow", "20 L/min..45 L/min", points=6)],
                      fidelity="nonlinear")
    (boundary,) = swept.boundaries()
    assert (boundary.below.value, boundary.above.value) == ("creeps", "stable")
    plate = nameplate_rating(str(PROTOTYPE), **point_ranges(0), rows=0, fidelity="nonlinear")
    assert boundary.value <= plate.lowest_stable_flow <= boundary.value * (1 + FLOW_RTOL)
    linear = run_sweep(str(PROTOTYPE), [axis_from_text("load_flow", "20 L/min..45 L/min", points=6)], fidelity="linear")
    assert linear.boundaries()[0].value * 60000 == pytest.approx(31.07, abs=0.005)


@pytest.mark.parametrize("command", [["nameplate", str(PROTOTYPE)],
                                     ["sweep", str(PROTOTYPE), "--param", "load_flow", "--values", "26 L/min"]])
def test_a_bad_fidelity_exits_2_and_piston_is_refused_with_its_cost(command: list[str]) -> None:
    bad = runner.invoke(app, [*command, "--fidelity", "exact"])
    assert bad.exit_code == 2 and "'exact' is not one of linear, nonlinear, piston" in bad.stderr
    piston = runner.invoke(app, [*command, "--fidelity", "piston"])
    assert piston.exit_code == 2 and piston.stdout == ""
    assert "does not run at --fidelity piston" in piston.stderr and "Traceback" not in piston.output


def test_the_api_refuses_an_unknown_fidelity() -> None:
    with pytest.raises(hydrocreep.HydrocreepError, match="fidelity is one of linear, nonlinear, piston"):
        nameplate_rating(str(PROTOTYPE), rows=0, fidelity="exact")
    with pytest.raises(hydrocreep.HydrocreepError, match="does not run at --fidelity piston"):
        run_sweep(str(PROTOTYPE), {"load_flow": "20..40 L/min"}, fidelity="piston")


def test_the_project_configs_fidelity_is_the_default(tmp_path: Path) -> None:
    """As judge reads it: hydrocreep.toml's fidelity when --fidelity is not given; the command
    line's over it."""
    spec = tmp_path / "prototype.yaml"
    spec.write_text(PROTOTYPE.read_text())
    (tmp_path / "hydrocreep.toml").write_text('fidelity = "linear"\n')
    ranges = ["--supply-pressure", "10 MPa", "--swash-angle", "30 deg", "-f", "json"]
    by_config = json.loads(runner.invoke(app, ["nameplate", str(spec), *ranges]).stdout)
    assert by_config["rating"]["fidelity"] == "linear" and by_config["rating"]["closed_form"] is None
    asked = json.loads(runner.invoke(app, ["nameplate", str(spec), *ranges, "--fidelity", "nonlinear"]).stdout)
    assert asked["rating"]["fidelity"] == "nonlinear"
    assert asked["rating"]["closed_form"]["lowest_stable_flow"] == by_config["rating"]["lowest_stable_flow"]
    swept = json.loads(runner.invoke(app, ["sweep", str(spec), "--param", "load_flow", "--values", "26 L/min, 40 L/min",
                                           "-f", "json"]).stdout)
    assert swept["fidelity"] == "linear" and "margins" not in swept["rows"][0]


@pytest.mark.slow
def test_the_nonlinear_outputs_are_valid_against_the_shipped_schema() -> None:
    plate = runner.invoke(app, ["nameplate", str(PROTOTYPE), "--supply-pressure", "10 MPa", "--swash-angle", "30 deg",
                                "-f", "json", "--fidelity", "nonlinear"])
    assert plate.exit_code == 0, plate.output
    document = json.loads(plate.stdout)
    jsonschema.validate(document, SCHEMA)
    assert document["low_speed"]["starting"]["conditions"]["fidelity"] == "nonlinear"
    swept = runner.invoke(app, ["sweep", str(PROTOTYPE), "--param", "load_flow", "--values", "26 L/min, 40 L/min",
                                "-f", "json", "--fidelity", "nonlinear"])
    assert swept.exit_code == 0, swept.output
    rows = json.loads(swept.stdout)
    jsonschema.validate(rows, SCHEMA)
    first = rows["rows"][0]
    assert first["margin"] == first["margins"]["nonlinear"] != first["margins"]["linear"]
    assert first["verdicts"] == {"linear": "creeps", "nonlinear": "creeps"}
    csv_text = runner.invoke(app, ["sweep", str(PROTOTYPE), "--param", "load_flow", "--values", "26 L/min, 40 L/min",
                                   "-f", "csv", "--fidelity", "nonlinear"]).stdout
    header, row = (line.split(",") for line in csv_text.splitlines()[:2])
    assert float(row[header.index("margin [1]")]) == first["margin"]
    assert float(row[header.index("margins.linear [1]")]) == first["margins"]["linear"]
    assert row[header.index("verdicts.nonlinear")] == "creeps"


@pytest.mark.slow
def test_the_confidence_plate_is_rated_at_the_plates_fidelity() -> None:
    """--confidence rates each unit drawn at the plate's own fidelity: on the exact engine at
    nonlinear (the JSON names it, the text adds no "closed form"), on the closed form at linear;
    the two plates differ (the engine's boundary is not Eq. 36's)."""
    toleranced = str(CONFIGS / "prototype-tolerances.yaml")
    arguments = ["nameplate", toleranced, "--confidence", "0.9", "--samples", "100", "--supply-pressure", "10 MPa",
                 "--swash-angle", "30 deg", "--temperature", "40 degC", "--rows", "2"]
    text = runner.invoke(app, [*arguments, "--fidelity", "nonlinear"], env={"COLUMNS": "200"})
    assert text.exit_code == 0, text.output
    assert "90 % of units" in text.stdout and "closed form" not in text.stdout.split("Lowest stable flow, 90")[1][:40]
    engine = json.loads(runner.invoke(app, [*arguments, "--fidelity", "nonlinear", "-f", "json"]).stdout)
    assert engine["confidence"]["fidelity"] == "nonlinear" == engine["rating"]["fidelity"]
    closed = json.loads(runner.invoke(app, [*arguments, "--fidelity", "linear", "-f", "json"]).stdout)
    assert closed["confidence"]["fidelity"] == "linear"
    assert engine["confidence"]["lowest_stable_flow"] != closed["confidence"]["lowest_stable_flow"]


@pytest.mark.slow
def test_each_units_worst_on_the_engine_is_the_worst_of_an_independent_grid_of_bisections() -> None:
    """The search of ``nameplate --confidence`` at nonlinear fidelity for three units of the
    reference machine whose leakage C_s differs (0.8, 1 and 1.25 times), over 30-50 deg and 10-20
    MPa, started at the box's centre: each unit's worst flow is at least every cell's of a 3 x 3
    grid of independent bisections (less the integration's error) and at most the boundary at
    the place it names (plus FLOW_RTOL, the engine's bracket, and that error)."""
    from hydrocreep.model.modes import Cavitation
    from hydrocreep.studies.nameplate import _engine_worsts, _UnitBox

    machine = Machine()
    transformer, fluid, _ = machine.inputs()
    factors = np.array([0.8, 1.0, 1.25])

    def units(_: object) -> tuple[object, object]:
        return dataclasses.replace(transformer, leakage_coefficient=machine.C_s * factors[:, None]), fluid

    box = _UnitBox((30 * DEG, 50 * DEG), (10e6, 20e6), 1 * DEG, 0.5e6)
    nominal = nameplate_rating(transformer, fluid, supply_pressure_range=box.pressure, swash_angle_range=box.delta,
                               rows=0, fidelity="nonlinear", cavitation="cavity")
    place = np.array([[40 * DEG] * 3, [15e6] * 3, [math.nan] * 3])
    flows, deltas, pressures = _engine_worsts("lowest_stable_flow", place, nominal, units, box,  # type: ignore[arg-type]
                                              Cavitation.CAVITY)
    assert len(set(flows.tolist())) == 3
    for k, factor in enumerate(factors.tolist()):
        unit = dataclasses.replace(machine, C_s=machine.C_s * factor)
        for delta in (30 * DEG, 40 * DEG, 50 * DEG):
            for P in (10e6, 15e6, 20e6):
                low, _ = reference_boundary(dataclasses.replace(unit, delta=delta, P_A=P), flows[k])
                assert flows[k] >= low * (1 - BELOW), (factor, delta, P)
        at = dataclasses.replace(unit, delta=float(deltas[k]), P_A=float(pressures[k]))
        assert flows[k] <= reference_boundary(at, flows[k])[1] * (1 + FLOW_RTOL + ABOVE), factor


def test_a_notebooks_sweep_frame_holds_the_gating_margin() -> None:
    """The DataFrame of a nonlinear sweep gives the verdict and margin that gate (the engine's),
    as a judged design's frame does; the closed form's are in its linear sweep's."""
    pytest.importorskip("pandas")
    values = {"load_flow": [26 / 60000, 40 / 60000]}
    engine = hydrocreep.sweep(str(PROTOTYPE), values, fidelity="nonlinear")
    frame = engine.to_dataframe()
    assert list(frame["margin"]) == list(engine.engine.margin)
    assert list(frame["margin"]) != list(np.asarray(engine.assessment.margin))
    linear = hydrocreep.sweep(str(PROTOTYPE), values, fidelity="linear").to_dataframe()
    assert list(linear["verdict"]) == ["creeps", "stable"] == list(frame["verdict"])

"""One declaration per quantity (hydrocreep.model.parameters) and the one validity check
(hydrocreep.model.validity): the tables derive from it, and the defects of copies that disagreed at
the edges stay fixed. Each test below failed before the registry."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import hydrocreep
from conftest import CONFIGS, STARTING_PROTOTYPE
from hydrocreep.cli.app import app
from hydrocreep.errors import HydrocreepError
from hydrocreep.model.parameters import BY_PATH, QUANTITIES, with_role
from hydrocreep.model.validity import check
from hydrocreep.specfile.loader import load_spec

runner = CliRunner()
PROTOTYPE = CONFIGS / "prototype.yaml"
TOLERANCED = CONFIGS / "prototype-tolerances.yaml"


def prototype_with(tmp_path: Path, name: str = "spec.yaml", **changes: object) -> Path:
    """configs/prototype.yaml with top-level keys replaced, written to ``tmp_path / name``."""
    data = yaml.safe_load(PROTOTYPE.read_text())
    data.update(changes)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def toleranced_with(tmp_path: Path, name: str, old: str, new: str) -> tuple[str, Path]:
    """configs/prototype-tolerances.yaml with ``old`` replaced by ``new``, beside the base it
    extends: its text and its path."""
    text = TOLERANCED.read_text()
    assert old in text
    text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text)
    (tmp_path / "prototype.yaml").write_text(PROTOTYPE.read_text())
    return text, path


# --- the tables derive from the one declaration ------------------------------------------------

def test_every_table_is_the_registry_s() -> None:
    from hydrocreep.model.parameters import SWEEPABLE
    from hydrocreep.specfile.models import DesignSpec
    from hydrocreep.specfile.tolerances import TOLERABLE
    from hydrocreep.studies.advice import ADVISABLE
    from hydrocreep.studies.fit import ALIASES

    assert set(ADVISABLE) == {q.path for q in with_role("advice")}
    assert set(ALIASES.values()) == {q.path for q in with_role("fit")}
    assert set(TOLERABLE) >= {q.path for q in with_role("tolerance")}
    assert all("tolerance" in BY_PATH[path].roles for path in TOLERABLE)
    assert all(SWEEPABLE[path] is BY_PATH[path] for path in SWEEPABLE)
    # the spec schema's bounds are the declared interval: C_f < 1 exclusive, J > 0
    schema = DesignSpec.model_json_schema()
    text = json.dumps(schema)
    assert BY_PATH["transformer.loss_coefficients.mechanical"].description in text


@pytest.mark.parametrize("q", QUANTITIES, ids=lambda q: q.path)
def test_each_quantity_s_interval_holds_its_typical_range(q) -> None:  # type: ignore[no-untyped-def]
    if q.typical is None:
        return
    low, high = q.typical
    assert low < high
    assert q.low <= low and high <= q.high, q.path
    assert q.typical_source


# --- the Python API validates as the spec does ------------------------------------------------

def test_the_api_refuses_inputs_no_spec_would_take() -> None:
    t, f, c = load_spec(PROTOTYPE).spec.judge_inputs()
    with pytest.raises(HydrocreepError, match=r"loss_coefficients\.mechanical: the model needs 0 <= C_f < 1"):
        hydrocreep.assess(dataclasses.replace(t, mechanical_loss=2.0), f, c)
    with pytest.raises(HydrocreepError, match="load_flow: the model needs 0 L/min <= Q_B"):
        hydrocreep.assess(t, f, dataclasses.replace(c, load_flow=-np.asarray(c.load_flow)))
    with pytest.raises(HydrocreepError, match=r"2 to 500 rows \(or 0: no table\), not 1000000000"):
        hydrocreep.nameplate_rating(PROTOTYPE, rows=10**9)
    with pytest.raises(HydrocreepError, match="duration must be positive"):
        hydrocreep.run_simulation(PROTOTYPE, duration=-1.0)
    assert hydrocreep.assess(t, f, c).verdicts()[1].value == "stable"  # the valid point still judged


def test_the_wrap_angles_sum_and_the_swash_limit_are_joint_constraints() -> None:
    t, f, c = load_spec(PROTOTYPE).spec.judge_inputs()
    wide = dataclasses.replace(t, wrap_angle_A=np.radians([100.0, 121.0]))  # 341 deg, 361 deg
    validity = check(wide, f, dataclasses.replace(c, swash_angle=np.radians([30.0, 30.0]),
                                                 supply_pressure=1e7, load_flow=26 / 60000))
    assert validity.valid.tolist() == [True, False]
    assert validity.counts() == {"transformer.port_wrap_angles": 1}
    # alpha_T = 120 deg: the swash angle must stay below 180 - 60 = 120 deg (Eq. 1)
    steep = check(t, f, dataclasses.replace(c, swash_angle=np.radians([119.9, 120.0])))
    assert steep.valid.tolist() == [True, False]


# --- tolerances and draws ----------------------------------------------------------------------

def test_a_swash_angle_tolerance_is_truncated_to_the_model_s_limit(tmp_path: Path) -> None:
    """Before: truncated to (0, 180 deg) although the model ends at 180 - alpha_T/2 = 120 deg, so
    the study failed with "... narrow the tolerances" against its promise to truncate."""
    path = prototype_with(tmp_path, "steep.yaml",
                          operating_points=[{"name": "steep", "swash_angle": "110 deg", "supply_pressure": "10 MPa",
                                             "load_flow": "26 L/min"}],
                          tolerances={"swash_angle": {"distribution": "normal", "sigma": "10 deg"}})
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(path), "--samples", "2000", "--format", "json"])
    assert result.exit_code == 0, result.output
    (point,) = json.loads(result.stdout)["points"]
    assert point["samples"] == 2000
    # the truncation is exact (the inverse CDF of the truncated law): nothing to reject, except
    # draws whose speed exceeds 20,000 rpm just short of the limit
    assert set(point["rejection_reasons"]) <= {"steady_speed"}


def test_draws_whose_wrap_angles_exceed_the_circle_are_drawn_again_and_counted(tmp_path: Path) -> None:
    """Before: P(creep) over draws whose wrap angles add up to more than 360 deg. The prototype's
    ports fill the circle (3 x 120 deg), so a normal tolerance on alpha_A puts half of the draws
    beyond it: each draw is rejected with probability 1/2 per attempt, so the expected number of
    rejections is the number of draws (a geometric count), 2,000 +/- 45 here (4.5 sigma band)."""
    path = prototype_with(tmp_path, "wraps.yaml",
                          tolerances={"transformer.port_wrap_angles.A": {"distribution": "normal", "sigma": "2 deg"}})
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(path), "--samples", "2000", "--format", "json"])
    assert result.exit_code == 0, result.output
    for point in json.loads(result.stdout)["points"]:
        assert 2000 - 200 < point["rejected_draws"] < 2000 + 200
        assert point["rejection_reasons"] == {"transformer.port_wrap_angles": point["rejected_draws"]}
    text = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(path), "--samples", "2000"])
    assert "drawn again" in text.output


@pytest.mark.slow
def test_the_redrawn_study_does_not_depend_on_its_batching(tmp_path: Path) -> None:
    from hydrocreep.studies.uncertainty import uncertainty

    path = prototype_with(tmp_path, "wraps.yaml",
                          tolerances={"transformer.port_wrap_angles.A": {"distribution": "normal", "sigma": "2 deg"},
                                      "transformer.rotor_inertia": {"distribution": "normal", "sigma": "10 %"}})
    linear = uncertainty(path, samples=600, seed=3, fidelity="linear")
    blocks = uncertainty(path, samples=600, seed=3, fidelity="nonlinear").points
    # the nonlinear study judges the same draws in blocks of 256: the closed form's quantiles,
    # which depend on the draws only, are bit for bit those of the one-block linear study
    for one, other in zip(linear.points, blocks):
        assert one.rejected_draws == other.rejected_draws
        assert np.array_equal(one.margin_quantiles, other.linear_margin_quantiles)


def test_a_relative_width_on_the_temperature_is_refused(tmp_path: Path) -> None:
    _, path = toleranced_with(tmp_path, "relative.yaml", "temperature: {distribution: normal, sigma: 5 K}",
                              "temperature: {distribution: normal, sigma: 10 %}")
    result = runner.invoke(app, ["judge", str(path)])
    assert result.exit_code == 2
    assert "fraction of the absolute temperature" in result.output


def test_a_temperature_outside_the_viscosity_relation_is_a_located_error(tmp_path: Path) -> None:
    text, path = toleranced_with(tmp_path, "hot.yaml", "load_flow: 26 L/min, temperature: 40 degC",
                                 "load_flow: 26 L/min, temperature: 1e300 K")
    result = runner.invoke(app, ["judge", str(path)])
    assert result.exit_code == 2, result.output
    line = next(k for k, row in enumerate(text.splitlines(), 1) if "1e300 K" in row)
    assert f"{path}:{line}:" in result.output and "temperature" in result.output
    assert "Traceback" not in result.output


def test_a_curve_refuses_a_value_where_the_speed_exceeds_20000_rpm() -> None:
    """Before: the curves skipped the check judge makes (119 deg gives about 32,700 rpm)."""
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--param", "swash_angle",
                                 "--values", "30 deg, 119 deg", "--samples", "200"])
    assert result.exit_code == 2, result.output
    assert "20,000 rpm" in result.output
    assert "Traceback" not in result.output


# --- advice ------------------------------------------------------------------------------------

def _advice(path: Path, *extra: str) -> dict[str, list[dict]]:
    result = runner.invoke(app, ["judge", str(path), "--advise", "-f", "json", *extra])
    assert result.exit_code in (0, 1), result.output
    return {p["point"]: p.get("advice", []) for p in json.loads(result.stdout)["points"]}


def test_advice_stays_in_the_rating_and_the_physical_ranges() -> None:
    """Before: a swash angle of 110 deg against the rating's 10-80 deg, a mineral oil of
    2.75 GPa, a supply of 401 MPa."""
    for point, advice in _advice(PROTOTYPE).items():
        for entry in advice:
            value, path = entry["value"], entry["parameter"]
            if path == "swash_angle":
                assert math.radians(10) <= value <= math.radians(80), (point, entry)
            if path == "fluid.bulk_modulus":
                assert value <= 2.0e9, (point, entry)
            if path == "supply_pressure":
                assert 8e6 <= value <= 21e6, (point, entry)


def test_advice_lists_design_changes_first_and_keeps_the_margin_on_a_passing_point(tmp_path) -> None:
    advice = _advice(PROTOTYPE)
    for entries in advice.values():
        kinds = [entry["kind"] for entry in entries]
        assert kinds == sorted(kinds)  # "design" before "operation"
    spec = tmp_path / "prototype.yaml"
    spec.write_text(STARTING_PROTOTYPE)   # its rated point starts at every angle and passes
    text = runner.invoke(app, ["judge", str(spec), "--advise"], env={"COLUMNS": "200"}).output
    assert "to keep the margin, rated:" in text
    assert "to pass, rated" not in text  # the rated point passes: no change is needed "to pass"
    text = runner.invoke(app, ["judge", str(PROTOTYPE), "--advise"], env={"COLUMNS": "200"}).output
    assert "to pass, rated:" in text   # nine pistons: it cannot start at some angles, and is told how to


@pytest.mark.slow
def test_advice_at_piston_fidelity_never_suggests_a_rotor_that_cannot_start(tmp_path: Path) -> None:
    from hydrocreep.engines.fidelity import no_breakaway_angles
    from hydrocreep.model.parameters import SWEEPABLE, with_values

    spec = load_spec(PROTOTYPE).spec
    result = runner.invoke(app, ["judge", str(PROTOTYPE), "--advise", "-f", "json", "--fidelity", "piston"])
    assert result.exit_code in (0, 1), result.output
    for index, point in enumerate(json.loads(result.stdout)["points"]):
        for entry in point.get("advice", []):
            if not entry["reaches_gate"]:
                continue  # where nothing reaches the gate: the best margin and where, not a suggestion
            assert entry.get("confirmed") is True, entry
            changed = with_values(spec.point_inputs(index), [(SWEEPABLE[entry["parameter"]], entry["value"])])
            assert no_breakaway_angles(*changed)[1] == 0.0, entry


def test_the_documented_table_is_the_registry() -> None:
    from hydrocreep.report.quantities import quantities_markdown

    text = (CONFIGS.parent / "docs" / "quantities.md").read_text(encoding="utf-8")
    assert text.endswith(quantities_markdown())


def test_every_quantity_is_read_and_set_on_the_solver_inputs_through_the_registry_alone() -> None:
    """Setting a quantity and reading it back gives the value set (SI as the spec writes it: the
    bulk modulus, not the compressibility the solver holds), and no other field of the inputs moves."""
    from hydrocreep.model.parameters import SWEEPABLE

    inputs = load_spec(PROTOTYPE).spec.point_inputs(0)
    for path, quantity in SWEEPABLE.items():
        if quantity.transform is not None or quantity.path == "temperature":
            continue   # the oil temperature acts through the viscosity of the spec's oil
        present = quantity.value_in(inputs)
        value = 1.37 * (float(np.ravel(present)[0]) if present is not None else 1.0)
        changed = quantity.with_value(inputs, value)
        assert quantity.value_in(changed) == pytest.approx(value, rel=1e-15), path   # a reciprocal's rounding
        for before, after in zip(inputs, changed):
            moved = {f.name for f in dataclasses.fields(before) if getattr(before, f.name) is not getattr(after, f.name)}
            assert moved <= {quantity.field}, (path, moved)
    bulk = BY_PATH["fluid.bulk_modulus"]
    assert bulk.value_in(bulk.with_value(inputs, 1.5e9))[()] == pytest.approx(1.5e9, rel=1e-15)
    assert bulk.with_value(inputs, 1.5e9)[1].compressibility == pytest.approx(1 / 1.5e9, rel=1e-15)


def test_no_module_but_the_registry_picks_a_quantity_s_holder_among_the_solver_inputs() -> None:
    """Reading or setting a quantity on the solver's inputs is written once (Quantity.solver_field,
    value_in, with_value): no other module spells out which of transformer, fluid and point holds it."""
    import re

    package = Path(hydrocreep.__file__).parent
    spelled = re.compile(r"\{\s*\"transformer\"\s*:\s*\w+\s*,\s*\"fluid\"\s*:\s*\w+\s*,\s*\"point\"")
    found = [str(path.relative_to(package)) for path in package.rglob("*.py") if spelled.search(path.read_text())]
    assert found == []
    assert spelled.search('holder = {"transformer": transformer, "fluid": fluid, "point": conditions}[target]')


def test_a_fractional_piston_count_is_no_machine() -> None:
    """Eq. 1 sums over N pistons: 9.5 is no count, though it lies inside 1 <= N <= 100. The spec's
    integer field refuses it; so must the SI objects' check (nothing else passes it through)."""
    t, f, c = load_spec(PROTOTYPE).spec.judge_inputs()
    half = dataclasses.replace(t, piston_count=9.5)
    assert not check(half, f, c).all_valid and check(t, f, c).all_valid
    with pytest.raises(HydrocreepError, match=r"transformer\.pistons"):
        hydrocreep.assess(half, f, c)
    counts = dataclasses.replace(t, piston_count=np.array([9.0, 9.5]))   # one count a point
    assert check(counts, f, c).valid.tolist() == [True, False]

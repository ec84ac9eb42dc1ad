"""The notebook API: one entry point per task, each taking a spec path, a spec, a mapping or
the SI design objects, and giving the same numbers as the command line."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import hydrocreep
from conftest import CONFIGS, DEG, prototype_fluid, prototype_transformer
from hydrocreep.gate.judge import judge_paths
from hydrocreep.model.design import OperatingConditions
from hydrocreep.specfile.coercion import spec_from_design

PATH = str(CONFIGS / "prototype.yaml")


@pytest.mark.slow
def test_judge_takes_a_path_a_spec_a_mapping_and_design_objects() -> None:
    reference = judge_paths([PATH]).designs[0].assessment
    loaded = hydrocreep.load_spec(PATH)
    import yaml

    from hydrocreep.specfile.yaml_source import parse_yaml

    mapping = parse_yaml((CONFIGS / "prototype.yaml").read_text(), PATH)[0]
    for form in (PATH, loaded, loaded.spec, mapping):
        judged = hydrocreep.judge(form)
        assert np.array_equal(judged.assessment.margin, reference.margin)
        assert [v.value for v in judged.assessment.verdicts()] == ["creeps", "stable"]
    assert yaml  # the mapping is what a YAML 1.2 reader gives


def test_design_objects_round_trip_exactly_through_a_spec() -> None:
    transformer, fluid = prototype_transformer(), prototype_fluid()
    conditions = OperatingConditions(np.array([30 * DEG, 40 * DEG]), 10e6, np.array([26 / 60000, 40 / 60000]))
    spec = spec_from_design(transformer, fluid, conditions)
    again = spec.transformer_design()
    for field in dataclasses.fields(transformer):
        assert float(getattr(again, field.name)) == float(getattr(transformer, field.name)), field.name
    assert spec.fluid_properties().compressibility == fluid.compressibility
    judged = hydrocreep.judge(spec)
    direct = hydrocreep.assess(transformer, fluid, conditions)
    assert np.array_equal(judged.assessment.margin, direct.margin)


def test_simulation_of_design_objects_equals_that_of_the_spec() -> None:
    by_spec = hydrocreep.run_simulation(PATH, point="low-flow", cavitation="ignore", duration=0.3)
    spec = hydrocreep.load_spec(PATH).spec
    first = spec.operating_points[0]
    by_objects = hydrocreep.run_simulation(spec.transformer_design(), spec.fluid_properties(),
                                           OperatingConditions(first.swash_angle, first.supply_pressure, first.load_flow),
                                           cavitation="ignore", duration=0.3)
    assert by_spec.summary.stops == by_objects.summary.stops > 0
    assert by_spec.summary.creep_period == by_objects.summary.creep_period
    assert np.array_equal(by_spec.speed, by_objects.speed)


@pytest.mark.slow
def test_nameplate_of_a_spec_equals_that_of_its_objects() -> None:
    spec = hydrocreep.load_spec(PATH).spec
    by_spec = hydrocreep.nameplate_rating(PATH, rows=5)
    by_objects = hydrocreep.nameplate_rating(spec.transformer_design(), spec.fluid_properties(),
                                             supply_pressure_range=spec.rating.supply_pressure,
                                             swash_angle_range=spec.rating.swash_angle, rows=5)
    assert by_spec.lowest_stable_flow == by_objects.lowest_stable_flow
    assert by_spec.lowest_stable_speed == by_objects.lowest_stable_speed


def test_sweep_takes_a_mapping_of_axes() -> None:
    result = hydrocreep.run_sweep(PATH, {"load_flow": "10..50 L/min"})
    assert len(result.boundaries()) == 1
    explicit = hydrocreep.run_sweep(PATH, {"load_flow": result.axes[0].values.tolist()})
    assert np.array_equal(explicit.assessment.margin, result.assessment.margin)


def test_long_float_signatures_are_keyword_only() -> None:
    with pytest.raises(TypeError):
        hydrocreep.nameplate_rating(prototype_transformer(), prototype_fluid(), (8e6, 21e6), (0.2, 1.0))  # type: ignore[misc]
    with pytest.raises(TypeError):
        hydrocreep.run_simulation(PATH, None, None, "low-flow")  # type: ignore[misc]


def test_bad_designs_are_hydrocreep_errors() -> None:
    with pytest.raises(hydrocreep.HydrocreepError):
        hydrocreep.judge({"name": "nothing else"})
    with pytest.raises(hydrocreep.HydrocreepError):
        hydrocreep.judge(42)
    with pytest.raises(hydrocreep.HydrocreepError):
        hydrocreep.run_simulation(prototype_transformer())

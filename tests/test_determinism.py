"""The same inputs give bit-identical outputs however they are batched: a point judged alone,
in a block of a large array, or beside thousands of others."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conftest import CONFIGS, low_flow_point, prototype_fluid, prototype_transformer
from hydrocreep.gate.judge import judge_paths
from hydrocreep.model.assessment import assess_points
from hydrocreep.model.creep import log_creep_threshold

FIELDS = ("natural_frequency", "damping_ratio", "steady_speed", "creep_index", "creep_threshold", "margin",
          "trough_ratio", "lowest_stable_speed", "lowest_stable_flow", "startup_min_load_pressure")


def test_critical_line_does_not_depend_on_the_batch() -> None:
    rng = np.random.default_rng(20261214)
    zeta = np.concatenate([rng.uniform(1e-6, 1 - 1e-6, 40_000), 10 ** rng.uniform(-9, -1, 5_000),
                           1 - 10 ** rng.uniform(-12, -1, 5_000)])
    together = log_creep_threshold(zeta)
    alone = np.array([log_creep_threshold(value) for value in zeta[:2_000]])
    assert np.array_equal(alone, together[:2_000])
    assert np.array_equal(log_creep_threshold(zeta[3::5]), together[3::5])  # strided, other company


def test_a_point_alone_and_in_a_million_point_sweep_are_identical() -> None:
    rng = np.random.default_rng(7)
    n = 300_000  # above the block size of assess, so the large array is assessed in blocks
    inertia = 10 ** rng.uniform(-3, -1, n)
    flow = rng.uniform(5, 60, n) / 60_000
    big = assess_points(prototype_transformer(rotor_inertia=inertia), prototype_fluid(), low_flow_point(load_flow=flow))
    for k in rng.choice(n, 200, replace=False):
        alone = assess_points(prototype_transformer(rotor_inertia=float(inertia[k])), prototype_fluid(),
                       low_flow_point(load_flow=float(flow[k])))
        for name in FIELDS:
            assert np.array_equal(getattr(alone, name), getattr(big, name)[k], equal_nan=True), name
        assert alone.verdict() is big.verdict(int(k))


@pytest.mark.slow
def test_a_design_judged_alone_and_in_a_folder_of_thousands_is_identical(tmp_path) -> None:
    text = (CONFIGS / "prototype.yaml").read_text()
    for k in range(2_500):  # 5,000 points: more than any size-dependent path needed
        (tmp_path / f"variant-{k:04d}.yaml").write_text(
            text.replace("rotor_inertia: 0.01 kg*m^2", f"rotor_inertia: {0.005 + k * 1e-5:.5f} kg*m^2"))
    (tmp_path / "variant-0500.yaml").write_text(text)
    alone = judge_paths([CONFIGS / "prototype.yaml"]).designs[0].assessment
    crowd = {d.loaded.path: d.assessment for d in judge_paths([tmp_path]).designs}
    together = crowd[str(tmp_path / "variant-0500.yaml")]
    for field in dataclasses.fields(alone):
        assert np.array_equal(getattr(alone, field.name), getattr(together, field.name), equal_nan=True), field.name

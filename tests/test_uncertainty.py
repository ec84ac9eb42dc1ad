"""Tolerances, the oil's viscosity against temperature, the creep probability and the Sobol'
indices (issue: how sure is the verdict)."""

from __future__ import annotations

import json
import math
import socket
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from conftest import CONFIGS, computed_once
from hydrocreep.cli.app import app
from hydrocreep.specfile.loader import load_spec, parse_spec
from hydrocreep.specfile.problems import SpecError
from hydrocreep.studies.draws import CHUNK
from hydrocreep.studies.sensitivity import sobol_indices
from hydrocreep.studies.uncertainty import QUANTILES, uncertainty, wilson_interval

runner = CliRunner()
PROTOTYPE = CONFIGS / "prototype.yaml"
TOLERANCED = CONFIGS / "prototype-tolerances.yaml"


def spec_text(tolerances: dict, **top: object) -> str:
    """The prototype with ``tolerances`` (and top-level keys replaced), as YAML text."""
    data = yaml.safe_load(PROTOTYPE.read_text())
    data["tolerances"] = tolerances
    data.update(top)
    return yaml.safe_dump(data, sort_keys=False)


# --- viscosity against temperature --------------------------------------------------------------

# Typical data of an ISO VG 32 and VG 46 mineral hydraulic oil (Shell Tellus S2 M 32 / 46,
# technical data sheet): kinematic viscosity at 0, 40 and 100 degC [mm^2/s].
DATASHEETS = [(338.0, 32.0, 5.4), (580.0, 46.0, 6.8)]


@pytest.mark.parametrize(("nu_0", "nu_40", "nu_100"), DATASHEETS)
def test_walther_predicts_the_third_datasheet_viscosity(nu_0: float, nu_40: float, nu_100: float) -> None:
    from hydrocreep.model.viscosity import walther_oil

    oil = walther_oil({313.15: nu_40 * 1e-6, 373.15: nu_100 * 1e-6}, 870.0)
    # the datasheet's 0 degC value has 2-3 significant figures (580 is 575..585): 1 %
    assert float(oil.kinematic_viscosity(273.15)) * 1e6 == pytest.approx(nu_0, rel=0.01)
    # the two points it was fitted to, to rounding
    assert float(oil.kinematic_viscosity(313.15)) == pytest.approx(nu_40 * 1e-6, rel=1e-12)
    assert float(oil.kinematic_viscosity(373.15)) == pytest.approx(nu_100 * 1e-6, rel=1e-12)


def test_walther_line_is_straight_in_loglog_against_log_temperature() -> None:
    from hydrocreep.model.viscosity import walther_oil

    oil = walther_oil({313.15: 46e-6, 373.15: 6.8e-6}, 870.0)
    T = np.array([280.0, 300.0, 330.0, 360.0])
    nu = oil.kinematic_viscosity(T) * 1e6  # above 2 mm^2/s the correction terms are < 1e-3 mm^2/s
    y = np.log10(np.log10(nu + 0.7))
    slopes = np.diff(y) / np.diff(np.log10(T))
    assert np.allclose(slopes, -oil.B, rtol=1e-3)


@pytest.mark.parametrize(("nu_0", "nu_40", "nu_100"), DATASHEETS)
def test_iso_vg_and_viscosity_index_agree_with_the_two_points(nu_0: float, nu_40: float, nu_100: float) -> None:
    chemicals = pytest.importorskip("chemicals.viscosity")
    from hydrocreep.model.viscosity import kinematic_viscosity_100, walther_oil

    index = round(chemicals.viscosity_index(nu_40 * 1e-6, nu_100 * 1e-6))  # as a datasheet rounds it
    nu = kinematic_viscosity_100(nu_40, index)
    # an index rounded to a whole number moves nu_100 by about 0.5 % at most
    assert nu * 1e6 == pytest.approx(nu_100, rel=0.005)
    two_points = walther_oil({313.15: nu_40 * 1e-6, 373.15: nu_100 * 1e-6}, 870.0)
    from_grade = walther_oil({313.15: nu_40 * 1e-6, 373.15: nu}, 870.0)
    assert float(from_grade.kinematic_viscosity(273.15)) == pytest.approx(
        float(two_points.kinematic_viscosity(273.15)), rel=0.01)


def test_a_fluid_with_a_viscosity_line_gives_each_point_its_viscosity(tmp_path: Path) -> None:
    loaded = load_spec(TOLERANCED)
    fluid = loaded.spec.fluid_properties()
    # 46 mm^2/s x 870 kg/m^3 at 40 degC
    assert np.allclose(fluid.viscosity, 46e-6 * 870.0, rtol=1e-12)
    hot = loaded.spec.fluid.viscosity_at(353.15)
    assert 46e-6 * 870 / 6 < hot < 46e-6 * 870 / 2  # a VG 46 oil at 80 degC: about 15 mm^2/s


def test_thermal_expansion_lowers_the_density_when_hot() -> None:
    from hydrocreep.model.viscosity import walther_oil

    oil = walther_oil({313.15: 46e-6, 373.15: 6.8e-6}, 870.0, 288.15, 7e-4)
    assert float(oil.density_at(288.15)) == 870.0
    assert float(oil.density_at(338.15)) == pytest.approx(870.0 / (1 + 7e-4 * 50), rel=1e-15)


# --- the throttle's closed form --------------------------------------------------------------------

def test_throttle_operating_point_solves_the_flow_balance() -> None:
    from scipy.optimize import brentq

    from hydrocreep.model import dynamics
    from hydrocreep.model.loads import throttle_operating_points

    rng = np.random.default_rng(5)
    for _ in range(50):
        a, b = rng.uniform(5e-6, 2e-5, 2)
        P_A, K, mu = rng.uniform(5e6, 2e7), rng.uniform(5e-9, 5e-8), rng.uniform(0.01, 0.1)
        C_f, C_d, C_s = rng.uniform(0, 0.1), rng.uniform(0, 5e4), rng.uniform(1e-9, 1e-7)

        def balance(w: float, a: float = a, b: float = b, P_A: float = P_A, mu: float = mu, C_f: float = C_f,
                    C_d: float = C_d, C_s: float = C_s, K: float = K) -> float:
            p = float(dynamics.load_pressure_from_motion(a, b, P_A, w, 0.0, 0.0, mu, C_f, C_d))
            return w * b / (2 * math.pi) - C_s * b * p / (2 * math.pi * mu) - K * math.sqrt(max(p, 0.0))

        top = a * P_A * (1 - C_f) / (C_d * mu * (a + b)) if C_d > 0 else 1e6
        speed = brentq(balance, 0.0, top, xtol=1e-15, rtol=1e-15)
        found = throttle_operating_points(a, b, P_A, K, mu, C_f, C_d, C_s)
        assert float(found.speed) == pytest.approx(speed, rel=1e-12)


# --- spec validation ---------------------------------------------------------------------------------

@pytest.mark.parametrize(("tolerances", "message"), [
    ({"transformer.rotor_inertai": {"distribution": "normal", "sigma": "10 %"}}, "did you mean 'transformer.rotor_inertia'"),
    ({"transformer.rotor_inertia": {"distribution": "normal", "sigma": "3 N*m"}}, "not a moment of inertia"),
    ({"transformer.rotor_inertia": {"distribution": "normal", "sigma": "-10 %"}}, "must be positive"),
    ({"transformer.static_friction_torque": {"distribution": "uniform", "sigma": "1 N*m"}}, "takes 'half_width'"),
    ({"transformer.loss_coefficients.leakage": {"distribution": "lognormal", "factor": 0.5}}, "must be > 1"),
    ({"temperature": {"distribution": "normal", "sigma": "5 K"}}, "viscosity follows it"),
])
def test_bad_tolerances_are_located(tolerances: dict, message: str) -> None:
    with pytest.raises(SpecError) as caught:
        parse_spec(spec_text(tolerances), "design.yaml")
    problem = caught.value.problems[0]
    assert message in problem.message and problem.file == "design.yaml" and problem.line is not None
    assert problem.field.startswith("tolerances")


def test_a_temperature_needs_a_viscosity_temperature_fluid(tmp_path: Path) -> None:
    data = yaml.safe_load(PROTOTYPE.read_text())
    data["operating_points"][0]["temperature"] = "60 degC"
    path = tmp_path / "hot.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    result = runner.invoke(app, ["judge", str(path)])
    assert result.exit_code == 2
    assert "needs a fluid whose viscosity follows it" in result.output and "hot.yaml" in result.output


def test_a_viscosity_line_needs_every_point_temperature() -> None:
    text = TOLERANCED.read_text().replace(", temperature: 40 degC}", "}", 1)
    with pytest.raises(SpecError) as caught:
        parse_spec(text, str(TOLERANCED))
    assert "missing required key 'temperature'" in caught.value.problems[0].message


def test_extends_merges_tolerances(tmp_path: Path) -> None:
    (tmp_path / "base.yaml").write_text(spec_text({"transformer.rotor_inertia": {"distribution": "normal",
                                                                                 "sigma": "10 %"}}))
    (tmp_path / "child.yaml").write_text("extends: base.yaml\nname: child\ntolerances:\n"
                                          "  transformer.static_friction_torque: {distribution: uniform, half_width: 2 N*m}\n")
    spec = load_spec(tmp_path / "child.yaml").spec
    assert set(spec.tolerances) == {"transformer.rotor_inertia", "transformer.static_friction_torque"}


# --- the creep probability ---------------------------------------------------------------------------

def _inertia_case(sigma: float = 0.003) -> tuple[object, float]:
    """The prototype with J ~ N(0.01, sigma) truncated at 0, and the exact P(creep) at 'rated':
    the rotor creeps below the sweep's boundary J*, so P = (Phi(z*) - Phi(z0)) / (1 - Phi(z0))."""
    from scipy.stats import norm

    from hydrocreep.studies.sweep import run_sweep

    spec = parse_spec(spec_text({"transformer.rotor_inertia": {"distribution": "normal",
                                                               "sigma": f"{sigma} kg*m^2"}}), "one.yaml").spec
    found = run_sweep(spec, {"transformer.rotor_inertia": np.geomspace(0.002, 0.05, 81)}, point="rated",
                      fidelity="linear")
    (boundary,) = [b for b in found.boundaries() if {b.below.value, b.above.value} == {"stable", "creeps"}]
    assert boundary.below.value == "creeps"  # a lighter rotor creeps (Eq. 25)
    below_zero = norm.cdf(0.0, 0.01, sigma)
    return spec, float((norm.cdf(boundary.value, 0.01, sigma) - below_zero) / (1.0 - below_zero))


def test_probability_equals_the_cdf_at_the_creep_boundary() -> None:
    """One tolerance: P(creep) = P(J below the sweep's creep boundary), within the interval."""
    spec, exact = _inertia_case()
    assert 0.05 < exact < 0.5
    rated = uncertainty(spec, samples=200_000, seed=11, fidelity="linear").points[1]
    low, high = rated.creep_probability_interval
    assert low <= exact <= high
    assert abs(rated.creep_probability - exact) < 0.005  # 200,000 draws: the standard error is 0.001


@pytest.mark.slow
def test_the_interval_covers_the_truth_at_its_nominal_rate() -> None:
    """Over 200 seeds of 400 draws, the 95 % Wilson interval covers the exact probability about
    95 % of the time: the count of misses is near binomial(200, 0.05), mean 10, and more than 22
    misses has probability below 1e-3."""
    spec, exact = _inertia_case()
    misses = 0
    for seed in range(200):
        low, high = uncertainty(spec, samples=400, seed=seed, fidelity="linear").points[1].creep_probability_interval
        misses += not low <= exact <= high
    assert 2 <= misses <= 22


def test_wilson_interval_is_scipys() -> None:
    from scipy.stats import binomtest

    for k, n in [(0, 10), (3, 10), (10, 10), (7021, 100_000), (1, 1), (50, 51)]:
        ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
        assert wilson_interval(k, n) == pytest.approx((ci.low, ci.high), abs=1e-14)


@pytest.mark.slow
@pytest.mark.parametrize("sampler", ["random", "sobol", "lhs"])
def test_the_same_seed_gives_the_same_numbers_whatever_the_order_of_the_chunks(sampler: str) -> None:
    samples = 2 * CHUNK + 123
    first = uncertainty(TOLERANCED, samples=samples, seed=7, sampler=sampler, fidelity="linear")

    def reversed_order(function, arguments, progress=None):  # as a cluster may finish them
        results = {index: function(*arguments[index]) for index in reversed(range(len(arguments)))}
        return [results[index] for index in range(len(arguments))]

    second = uncertainty(TOLERANCED, samples=samples, seed=7, sampler=sampler, map_chunks=reversed_order, fidelity="linear")
    for a, b in zip(first.points, second.points):
        assert a.creeps == b.creeps
        for name in ("margin_quantiles", "lowest_stable_flow_quantiles", "lowest_stable_speed_quantiles"):
            assert getattr(a, name).tobytes() == getattr(b, name).tobytes()
    other = uncertainty(TOLERANCED, samples=samples, seed=8, sampler=sampler, fidelity="linear")
    assert other.points[0].creeps != first.points[0].creeps


def test_truncated_draws_stay_in_the_field_range_and_follow_the_truncated_law() -> None:
    from scipy.stats import truncnorm

    from hydrocreep.specfile.tolerances import tolerance_from_spec

    tolerance = tolerance_from_spec("transformer.loss_coefficients.mechanical",
                                    {"distribution": "normal", "sigma": "100 %"})
    u = (np.arange(10_000) + 0.5) / 10_000
    values = tolerance.values(u, 0.05)
    assert values.min() >= 0.0 and values.max() < 1.0
    expected = truncnorm.ppf(u, (0 - 0.05) / 0.05, (1 - 0.05) / 0.05, loc=0.05, scale=0.05)
    assert np.allclose(values, expected, rtol=1e-9, atol=1e-15)


def test_a_throttle_load_is_linearised_at_each_draw() -> None:
    data = yaml.safe_load(PROTOTYPE.read_text())
    data["load"] = {"type": "throttle", "rated_flow": "30 L/min", "rated_pressure": "3 MPa"}
    for point in data["operating_points"]:
        point.pop("load_flow")
    data["tolerances"] = {"transformer.rotor_inertia": {"distribution": "normal", "sigma": "1e-9 %"}}
    spec = parse_spec(yaml.safe_dump(data), "throttle.yaml").spec
    from hydrocreep.model.assessment import assess_points

    nominal = assess_points(*spec.judge_inputs())
    study = uncertainty(spec, samples=200, seed=0, fidelity="linear")
    for index, point in enumerate(study.points):  # a tolerance of 1e-11: every draw is the nominal design
        assert point.margin_quantiles == pytest.approx(float(nominal.margin[index]), rel=1e-9)


# --- sensitivity ----------------------------------------------------------------------------------------

def test_sobol_indices_of_an_additive_model_are_the_variance_shares() -> None:
    """y = 3 x1 + x2 with x1 ~ N(0, 1) and x2 ~ U(0, sqrt 12) (variance 1): S1 = ST = (0.9, 0.1).
    Saltelli's estimators with 2^14 base draws are within about 0.02 of the truth."""
    from scipy.special import ndtri

    def model(u: np.ndarray) -> np.ndarray:
        return 3.0 * ndtri(u[:, 0]) + math.sqrt(12.0) * u[:, 1]

    found = sobol_indices(model, ["x1", "x2"], 2**14, seed=3)
    assert [s.first_order for s in found] == pytest.approx([0.9, 0.1], abs=0.02)
    assert [s.total for s in found] == pytest.approx([0.9, 0.1], abs=0.02)


@pytest.mark.parametrize("seed", [0, 3])
def test_the_bootstrap_intervals_follow_the_seed(seed: int) -> None:
    """The same seed gives the same indices and the same 95 % intervals, seed 0 included: SALib
    seeds its bootstrap only for a seed it reads as true, and at 0 it had drawn from numpy's
    global generator, so two runs in one process gave different half widths."""
    from scipy.special import ndtri

    def model(u: np.ndarray) -> np.ndarray:
        return 3.0 * ndtri(u[:, 0]) + math.sqrt(12.0) * u[:, 1]

    first, second = (sobol_indices(model, ["x1", "x2"], 2**8, seed=seed) for _ in range(2))
    assert first == second


def test_the_prototype_ranking_is_stable_under_a_change_of_seed() -> None:
    rankings = []
    for seed in (1, 2):
        study = uncertainty(TOLERANCED, samples=1_000, seed=seed, sensitivity=True, sensitivity_samples=2_048, fidelity="linear")
        rankings.append([s.parameter for s in study.points[0].sensitivity][:2])
    assert rankings[0] == rankings[1] == ["transformer.loss_coefficients.leakage", "transformer.loss_coefficients.viscous"]


# --- command line ----------------------------------------------------------------------------------------

def test_uncertainty_json_has_the_contracts_keys() -> None:
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--samples", "2000", "--seed", "4", "-f", "json",
                                 "--sensitivity", "--sensitivity-samples", "256"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    keys = [repr(q) for q in QUANTILES]
    assert keys == ["0.01", "0.05", "0.5", "0.95", "0.99"]
    for point in document["points"]:
        assert 0 <= point["creep_probability_interval"][0] <= point["creep_probability"] <= point["creep_probability_interval"][1] <= 1
        assert point["samples"] == 2000 and point["seed"] == 4
        for name in ("margin_quantiles", "lowest_stable_flow_quantiles", "lowest_stable_speed_quantiles"):
            assert list(point[name]) == keys
            values = [point[name][k] for k in keys]
            assert values == sorted(values)
        assert {"parameter", "first_order", "total"} <= set(point["sensitivity"][0])


@pytest.fixture(scope="module")
def judgements_of_the_module() -> dict[str, dict[bytes, object]]:
    """What :func:`each_judgement_once` judged in this module."""
    return {}


@pytest.fixture
def each_judgement_once(judgements_of_the_module: dict[str, dict[bytes, object]]) -> Iterator[None]:
    """The judgements of ``judge`` computed once for the module per set of arguments
    (conftest.computed_once): of the whole run (``judge_paths``) and of a chunk of files, as a
    document streamed to standard output is judged (hydrocreep/gate/chunks.py). The tests that
    judge the toleranced prototype into each format check what each format writes of one
    judgement, whose creep-probability gate (20,000 units drawn and judged) does not depend on
    the format. Replaced during those tests only; the one small design judged is kept for the
    module, beside no test that measures what is alive."""
    import hydrocreep.gate.chunks
    import hydrocreep.gate.judge

    with computed_once((hydrocreep.gate.chunks, "judge_loaded_specs", ()),
                       (hydrocreep.gate.judge, "judge_paths", ("progress", "engine_progress", "before_work")),
                       kept=judgements_of_the_module):
        yield


@pytest.mark.slow
@pytest.mark.usefixtures("each_judgement_once")
def test_judge_gates_the_creep_probability() -> None:
    result = runner.invoke(app, ["judge", str(TOLERANCED), "-f", "json"])
    assert result.exit_code == 1
    rated = next(p for p in json.loads(result.stdout)["points"] if p["point"] == "rated")
    assert rated["verdict"] == "stable" and rated["margin"] > 1.1  # the nominal design passes
    assert rated["creep_probability_interval"][1] > rated["max_creep_probability"] == 0.05
    assert rated["passed"] is False
    loose = runner.invoke(app, ["judge", str(TOLERANCED), "-f", "json", "--max-creep-probability", "0.5"])
    rated = next(p for p in json.loads(loose.stdout)["points"] if p["point"] == "rated")
    # fewer than half of its units creep, but every T_s drawn (30.1 +- 3 N*m) is above the pistons'
    # least torque at rest (12.95 N*m): each unit that does not creep cannot start at some rotor
    # angles, so every unit fails, above any gate short of 1 (as the nominal design fails cannot-start)
    assert rated["creep_probability_interval"][1] < rated["max_creep_probability"] == 0.5
    assert rated["failing_units_interval"][0] > 0.99
    sarif = json.loads(runner.invoke(app, ["judge", str(TOLERANCED), "-f", "sarif", "--max-creep-probability",
                                           "0.5"]).stdout)
    rules = [(r["message"]["text"].split(":")[0].split(" / ")[1], r["ruleId"]) for r in sarif["runs"][0]["results"]]
    assert rules == [("low-flow", "creep"), ("low-flow", "cannot-start"), ("low-flow", "creep-probability"),
                     ("rated", "cannot-start"), ("rated", "creep-probability")]


def test_a_spec_without_tolerances_says_so() -> None:
    """Refused with exit 2, naming the file and the missing section."""
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(PROTOTYPE)])
    assert result.exit_code == 2 and "no tolerances" in result.output
    assert f"{PROTOTYPE.name}:" in result.output and ": tolerances: the spec has no tolerances" in result.output


@pytest.mark.slow
def test_a_scheduler_that_does_not_answer_exits_2(monkeypatch: pytest.MonkeyPatch) -> None:
    """The address is a port this test holds, bound and not listening (the system chose it):
    nothing can answer there, whatever else runs on the machine, and a connection to it is
    refused at once. Dask tries again until its timeout: 1 s here rather than the command's 10 s
    (what is checked is the message, not how long a person waits for it)."""
    pytest.importorskip("distributed")
    import hydrocreep.studies.cluster as cluster

    monkeypatch.setattr(cluster, "_CONNECT_TIMEOUT", "1s")
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as held:
        held.bind(("127.0.0.1", 0))
        port = held.getsockname()[1]
        result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--samples", "100", "--scheduler",
                                     f"tcp://127.0.0.1:{port}"])
    assert result.exit_code == 2 and "no Dask scheduler answers" in result.output


def test_a_local_cluster_takes_no_fixed_port(monkeypatch: pytest.MonkeyPatch) -> None:
    """--workers N starts its scheduler on a port the system chooses and no dashboard, so that
    two runs (or test sessions) on one machine never contend for a port."""
    import contextlib
    import types

    import hydrocreep.studies.cluster as cluster

    started: dict[str, object] = {}

    @contextlib.contextmanager
    def local_cluster(**options: object):
        started.update(options)
        yield object()

    @contextlib.contextmanager
    def client(_cluster: object):
        yield object()

    fake = types.SimpleNamespace(LocalCluster=local_cluster, Client=client, as_completed=iter)
    monkeypatch.setattr(cluster, "_distributed", lambda: fake)
    with cluster.chunk_mapper(workers=2):
        pass
    assert started["scheduler_port"] == 0 and started["dashboard_address"] is None
    assert started.get("worker_dashboard_address") is None


@pytest.mark.slow
def test_a_local_dask_cluster_gives_the_in_process_numbers() -> None:
    pytest.importorskip("distributed")
    from hydrocreep.studies.cluster import chunk_mapper

    samples = 3 * CHUNK // 2
    here = uncertainty(TOLERANCED, samples=samples, seed=5, fidelity="linear")
    with chunk_mapper(workers=2) as map_chunks:
        there = uncertainty(TOLERANCED, samples=samples, seed=5, map_chunks=map_chunks, fidelity="linear")
    for a, b in zip(here.points, there.points):
        assert a.creeps == b.creeps and a.margin_quantiles.tobytes() == b.margin_quantiles.tobytes()


# --- nameplate over temperature and at a confidence level ----------------------------------------

@pytest.mark.slow
def test_nameplate_is_the_worst_over_the_rated_temperatures() -> None:
    """Against a brute force over 81 temperatures (each the rating of one viscosity): the plate
    is at least every one of them (to the rating's own relative resolution, 1e-6), and found
    inside the range where the worst lies inside."""
    from hydrocreep.model.design import Fluid
    from hydrocreep.studies.nameplate import nameplate_rating, rating_ranges

    spec = load_spec(TOLERANCED).spec
    ranges = rating_ranges(spec)
    plate = nameplate_rating(spec, supply_pressure_range=ranges.supply_pressure,
                             swash_angle_range=ranges.swash_angle, temperature_range=ranges.temperature, rows=2,
                             fidelity="linear")
    brute_speed, brute_flow = [], []
    for T in np.linspace(*ranges.temperature, 81):
        one = nameplate_rating(spec.transformer_design(), Fluid(float(spec.fluid.viscosity_at(T)), spec.fluid.beta),
                               supply_pressure_range=ranges.supply_pressure, swash_angle_range=ranges.swash_angle,
                               rows=2, fidelity="linear")
        brute_speed.append(one.lowest_stable_speed)
        brute_flow.append(one.lowest_stable_flow)
    assert plate.lowest_stable_speed >= max(brute_speed) * (1 - 1e-6)
    assert plate.lowest_stable_flow >= max(brute_flow) * (1 - 1e-6)
    assert plate.lowest_stable_flow <= max(brute_flow) * (1 + 1e-4)  # the brute force's grid of 0.5 K
    low, high = ranges.temperature
    assert low < plate.flow_temperature < high  # an interior worst: mu raises C_d mu and lowers C_s / mu


def test_a_confidence_plate_of_a_nearly_exact_design_is_the_nominal_plate() -> None:
    from hydrocreep.studies.nameplate import confidence_rating, nameplate_rating, rating_ranges

    spec = parse_spec(spec_text({"transformer.rotor_inertia": {"distribution": "normal", "sigma": "1e-7 %"}}),
                      "exact.yaml").spec
    ranges = rating_ranges(spec)
    plate = nameplate_rating(spec, fidelity="linear")   # the units are rated on the closed form
    found = confidence_rating(spec, plate, ranges, 0.99, 200, 0)
    # each unit's worst over the grid includes the nominal plate's worst point: equal to 1e-6
    assert found.lowest_stable_speed == pytest.approx(plate.lowest_stable_speed, rel=1e-6)
    assert found.lowest_stable_flow == pytest.approx(plate.lowest_stable_flow, rel=1e-6)


@pytest.mark.slow
@pytest.mark.usefixtures("each_rating_once")   # the nominal plate of both runs rated once (tests/conftest.py)
def test_a_higher_confidence_rates_a_higher_lowest_stable_flow(monkeypatch: pytest.MonkeyPatch) -> None:
    """--confidence rates each unit drawn on the closed form at every fidelity (its JSON names
    its fidelity, checked here; tests/test_study_fidelity.py checks it at nonlinear): the plate is
    rated at --fidelity linear, where the nominal plate beside it takes seconds, not the exact
    engine's ten minutes over the rated ranges. Both runs draw the same 400 units (one seed), so
    each unit's worst is found once and each confidence takes its own quantile of them: that
    quantile, and the nominal plate (rated once too), is all the two runs differ in."""
    import copy
    import pickle

    import hydrocreep.studies.nameplate as nameplate

    real_unit_plates = nameplate._unit_plates
    found: dict[tuple[bytes, ...], object] = {}   # the units' worsts by their arguments

    def unit_plates_once(*args: object) -> object:
        key = tuple(pickle.dumps(a) for a in args)   # each on its own: their shared objects aside
        if key not in found:
            found[key] = real_unit_plates(*args)
        return copy.deepcopy(found[key])

    monkeypatch.setattr(nameplate, "_unit_plates", unit_plates_once)
    arguments = ["nameplate", str(TOLERANCED), "--fidelity", "linear", "--samples", "400", "-f", "json"]
    result = runner.invoke(app, [*arguments, "--confidence", "0.99"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["confidence"]["fidelity"] == "linear"
    median = runner.invoke(app, [*arguments, "--confidence", "0.5"])
    assert document["confidence"]["lowest_stable_flow"] > json.loads(median.stdout)["confidence"]["lowest_stable_flow"]
    assert document["range"]["temperature"] == [293.15, 333.15]
    # the 400 units' two chunks of nameplate._UNIT_CHUNK (256), each found once for both runs
    assert len(found) == -(-400 // nameplate._UNIT_CHUNK) == 2


@pytest.mark.slow
def test_a_cluster_run_that_succeeds_prints_nothing_on_stderr(tmp_path: Path) -> None:
    """distributed printed a heartbeat traceback (CommClosedError, logged at ERROR by a worker
    whose scheduler closed first) at the shutdown of a --workers 2 run that succeeded. Worker
    logs are not the user's: a chunk that fails reaches them as an error of the run. Here a
    chunk logs such an error on its worker, deterministically, and a real run is made. The
    dashboard's usual port 8787 is held meanwhile, as another cluster on the machine would hold
    it: the scheduler's HTTP server had warned on stderr that it was taken."""
    pytest.importorskip("distributed")
    import contextlib
    import socket

    held = socket.socket()
    with contextlib.suppress(OSError):   # already taken by someone else: the same condition
        held.bind(("", 8787))
        held.listen(1)
    code = (
        "import logging\n"
        "from hydrocreep.studies.cluster import chunk_mapper\n"
        "def noisy(k):\n"
        "    logging.getLogger('distributed.worker').error('Failed to communicate with scheduler during heartbeat.')\n"
        "    return 2 * k\n"
        "with chunk_mapper(workers=2) as map_chunks:\n"
        "    print(map_chunks(noisy, [(1,), (2,), (3,)]))\n")
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=tmp_path, check=False)
    assert completed.returncode == 0 and completed.stdout == "[2, 4, 6]\n", completed.stderr
    assert completed.stderr == ""
    run = subprocess.run([sys.executable, "-m", "hydrocreep", "uncertainty", "--fidelity", "linear", str(TOLERANCED), "--samples", "2000",
                          "--workers", "2"], capture_output=True, text=True, timeout=300, check=False)
    assert run.returncode == 0 and "2,000 units drawn" in run.stdout, run.stderr
    assert run.stderr == ""
    held.close()


@pytest.mark.slow
def test_a_worker_killed_mid_run_changes_nothing(tmp_path: Path) -> None:
    """The first chunk to start kills its worker process (once: a flag file is created
    atomically); the nanny restarts the worker, the scheduler runs the chunk again, and the
    result is the in-process one bit for bit."""
    pytest.importorskip("distributed")
    from hydrocreep.studies.cluster import chunk_mapper
    from hydrocreep.studies.uncertainty import judge_chunk

    flag = str(tmp_path / "killed")

    def dies_once(*chunk):  # a closure: pickled by value, so the workers need not import this test
        import os

        try:
            os.close(os.open(flag, os.O_CREAT | os.O_EXCL))
        except FileExistsError:
            return judge_chunk(*chunk)
        os._exit(1)

    samples = 2 * CHUNK
    here = uncertainty(TOLERANCED, samples=samples, seed=9, fidelity="linear")
    with chunk_mapper(workers=2) as map_chunks:
        there = uncertainty(TOLERANCED, samples=samples, seed=9,
                            map_chunks=lambda function, arguments, progress=None: map_chunks(dies_once, arguments), fidelity="linear")
    assert Path(flag).exists()
    for a, b in zip(here.points, there.points):
        assert a.creeps == b.creeps and a.margin_quantiles.tobytes() == b.margin_quantiles.tobytes()


# --- higher fidelities and the cluster path of judge and sweep -------------------------------------

def _in_order_reversed(function, arguments, progress=None):
    """A map_chunks that judges the work units last first, as a cluster may finish them."""
    results = {k: function(*arguments[k]) for k in reversed(range(len(arguments)))}
    return [results[k] for k in range(len(arguments))]


@pytest.mark.parametrize("sampler", ["random", "sobol", "lhs"])
@pytest.mark.slow
def test_a_nonlinear_study_judges_the_draws_of_the_linear_one(sampler: str) -> None:
    linear = uncertainty(TOLERANCED, samples=300, seed=2, sampler=sampler, fidelity="linear")
    nonlinear = uncertainty(TOLERANCED, samples=300, seed=2, sampler=sampler, fidelity="nonlinear",
                            map_chunks=_in_order_reversed)
    for a, b in zip(linear.points, nonlinear.points):
        assert a.margin_quantiles.tobytes() == b.linear_margin_quantiles.tobytes()  # the same draws
        assert sum(b.verdict_counts.values()) == 300


def test_a_nonlinear_study_of_a_nearly_exact_design_is_the_nominal_nonlinear_verdict() -> None:
    spec = parse_spec(spec_text({"transformer.rotor_inertia": {"distribution": "normal", "sigma": "1e-9 %"}}),
                      "exact.yaml").spec
    from hydrocreep.gate.judge import judge

    nominal = judge(spec)
    from hydrocreep.engines.fidelity import nonlinear_verdicts

    inputs = spec.judge_inputs()
    expected = nonlinear_verdicts(*inputs, [v.value for v in nominal.assessment.verdicts()])
    study = uncertainty(spec, samples=40, seed=0, fidelity="nonlinear")
    for point, verdict in zip(study.points, expected):
        assert point.verdict_counts == {verdict: 40}


@pytest.mark.slow
def test_judge_and_sweep_on_a_cluster_path_give_the_same_results(configs_few_units: Path) -> None:
    from hydrocreep.gate.judge import judge_paths
    from hydrocreep.studies.sweep import run_sweep

    here = judge_paths([configs_few_units], fidelity="nonlinear")
    there = judge_paths([configs_few_units], fidelity="nonlinear", map_chunks=_in_order_reversed)
    assert [d.verdicts for d in here.designs] == [d.verdicts for d in there.designs]
    assert [d.passed.tolist() for d in here.designs] == [d.passed.tolist() for d in there.designs]
    # the closed form's grid in blocks of rows; the engine's in blocks of points
    axes = {"transformer.rotor_inertia": np.geomspace(0.002, 0.05, 700), "load_flow": np.linspace(1e-4, 1e-3, 600)}
    a = run_sweep(PROTOTYPE, axes, fidelity="linear")
    b = run_sweep(PROTOTYPE, axes, map_chunks=_in_order_reversed, fidelity="linear")
    assert a.assessment.margin.tobytes() == b.assessment.margin.tobytes()
    assert [x.value for x in a.boundaries()] == [x.value for x in b.boundaries()]
    axes = {"transformer.rotor_inertia": np.geomspace(0.002, 0.05, 20), "load_flow": np.linspace(1e-4, 1e-3, 15)}
    a = run_sweep(PROTOTYPE, axes, fidelity="nonlinear")
    b = run_sweep(PROTOTYPE, axes, map_chunks=_in_order_reversed, fidelity="nonlinear")
    assert a.engine is not None and b.engine is not None
    assert a.engine.margin.tobytes() == b.engine.margin.tobytes()
    assert a.engine.lowest_stable_flow.tobytes() == b.engine.lowest_stable_flow.tobytes()
    assert [x.value for x in a.boundaries()] == [x.value for x in b.boundaries()]


@pytest.mark.slow
def test_judge_with_workers_equals_judge_here(configs_few_units: Path) -> None:
    pytest.importorskip("distributed")
    arguments = ["judge", str(configs_few_units), "-f", "json", "--fidelity", "nonlinear"]
    here = runner.invoke(app, arguments)
    there = runner.invoke(app, [*arguments, "--workers", "2"])
    assert there.exit_code == here.exit_code == 1
    assert json.loads(there.stdout) == json.loads(here.stdout)


# --- the creep probability against a field ----------------------------------------------------------

def test_a_curve_value_is_the_study_of_the_spec_written_with_that_value() -> None:
    from hydrocreep.studies.probability_curve import probability_curve

    curve = probability_curve(TOLERANCED, "load_flow", [30 / 60000, 45 / 60000], point="low-flow", samples=3000, seed=6,
                              fidelity="linear")
    text = TOLERANCED.read_text().replace("load_flow: 26 L/min", "load_flow: 45 L/min")
    edited = uncertainty(parse_spec(text, str(TOLERANCED)).spec, samples=3000, seed=6, fidelity="linear").points[0]
    assert curve.studies[1].creeps == edited.creeps
    assert curve.studies[1].margin_quantiles.tobytes() == edited.margin_quantiles.tobytes()
    assert curve.studies[0].creep_probability > curve.studies[1].creep_probability  # more flow, less creep


def test_curve_options_are_checked() -> None:
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--param", "load_flow", "--range", "10..60 bar"])
    assert result.exit_code == 2 and "not a volume flow" in result.output
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--range", "10..60 L/min"])
    assert result.exit_code == 2 and "go with --param" in result.output
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--param", "temperature", "--values", "20 degC, 60 degC",
                                 "--samples", "500", "-f", "json"])
    assert result.exit_code == 0, result.output
    assert [entry["value"] for entry in json.loads(result.stdout)["curve"]] == pytest.approx([293.15, 333.15], abs=1e-12)


@pytest.mark.slow
def test_each_units_worst_is_the_one_its_own_nameplate_finds() -> None:
    """Seven drawn units, each rated on its own by the nameplate's search: their median is the
    confidence plate at 0.5 (to 1e-6: both searches stop far finer than that)."""
    import dataclasses

    from hydrocreep.studies.draws import uniform_chunk
    from hydrocreep.studies.nameplate import confidence_rating, nameplate_rating, rating_ranges

    spec = parse_spec(spec_text({"transformer.rotor_inertia": {"distribution": "normal", "sigma": "20 %"},
                                 "transformer.loss_coefficients.leakage": {"distribution": "lognormal", "factor": 2}}),
                      "units.yaml").spec
    ranges = rating_ranges(spec)
    plate = nameplate_rating(spec, fidelity="linear")   # the units are rated on the closed form
    found = confidence_rating(spec, plate, ranges, 0.5, 7, 3)
    u = uniform_chunk("random", 3, 0, 7, 2)
    inertia, leakage = spec.tolerance_list()
    speeds, flows = [], []
    for k in range(7):
        unit = dataclasses.replace(spec.transformer_design(), rotor_inertia=float(inertia.values(u[k:k + 1, 0], 0.01)[0]),
                                   leakage_coefficient=float(leakage.values(u[k:k + 1, 1], 4.26e-9)[0]))
        own = nameplate_rating(unit, spec.fluid_properties(), supply_pressure_range=ranges.supply_pressure,
                               swash_angle_range=ranges.swash_angle, rows=2, fidelity="linear")
        speeds.append(own.lowest_stable_speed)
        flows.append(own.lowest_stable_flow)
    assert found.lowest_stable_speed == pytest.approx(float(np.median(speeds)), rel=1e-6)
    assert found.lowest_stable_flow == pytest.approx(float(np.median(flows)), rel=1e-6)


@pytest.mark.parametrize(("module", "arguments", "hint"), [
    ("distributed", ["--workers", "2"], "hydrocreep[cluster]"),
    ("SALib", ["--sensitivity"], "hydrocreep[uncertainty]"),
])
def test_a_missing_extra_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch, module: str, arguments: list,
                                                 hint: str) -> None:
    import sys

    for name in [m for m in sys.modules if m == module or m.startswith(module + ".")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, module, None)  # import raises ModuleNotFoundError
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--samples", "200", *arguments])
    assert result.exit_code == 2 and hint in result.output


def test_an_iso_grade_without_the_oil_extra_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    for name in [m for m in sys.modules if m == "chemicals" or m.startswith("chemicals.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "chemicals", None)
    text = TOLERANCED.read_text().replace("kinematic_viscosity: {40 degC: 46 mm^2/s, 100 degC: 6.8 mm^2/s}",
                                          "iso_vg: 47\n  viscosity_index: 101")
    with pytest.raises(SpecError) as caught:
        parse_spec(text, str(CONFIGS / "grade.yaml"))
    assert "hydrocreep[oil]" in caught.value.problems[0].message


def test_an_iso_grade_gives_the_oil_of_its_grade() -> None:
    pytest.importorskip("chemicals")
    text = TOLERANCED.read_text().replace("kinematic_viscosity: {40 degC: 46 mm^2/s, 100 degC: 6.8 mm^2/s}",
                                          "iso_vg: 46\n  viscosity_index: 102")
    spec = parse_spec(text, str(CONFIGS / "grade.yaml")).spec
    assert float(spec.fluid.viscosity_at(313.15)) == pytest.approx(46e-6 * 870, rel=1e-12)
    # VI 102 is the datasheet pair's index rounded (101.6): the same oil at 100 degC within 0.5 %
    assert float(spec.fluid.oil().kinematic_viscosity(373.15)) == pytest.approx(6.8e-6, rel=0.005)


def test_truncate_is_a_boolean_not_a_word() -> None:
    text = TOLERANCED.read_text().replace("sigma: 5 K}", "sigma: 5 K, truncate: yes}")
    with pytest.raises(SpecError) as caught:
        parse_spec(text, str(TOLERANCED))
    assert "truncate" in caught.value.problems[0].field and "boolean" in caught.value.problems[0].message


def test_an_overdamped_design_has_infinite_margins_and_no_indices(recwarn: pytest.WarningsRecorder) -> None:
    """Every drawn unit of the flywheel variant is overdamped (margin inf) and stable: the
    quantiles are inf (null in JSON), there is no variance for Sobol' indices, and no warning."""
    data = yaml.safe_load((CONFIGS / "flywheel-overdamped.yaml").read_text())
    data["tolerances"] = {"transformer.rotor_inertia": {"distribution": "normal", "sigma": "5 %"}}
    spec = parse_spec(yaml.safe_dump(data), "flywheel.yaml").spec
    study = uncertainty(spec, samples=500, seed=1, sensitivity=True, sensitivity_samples=64, fidelity="linear")
    from hydrocreep.report.uncertainty import uncertainty_document

    point = uncertainty_document(study)["points"][0]
    assert point["creep_probability"] == 0.0 and point["margin_quantiles"]["0.5"] is None
    assert point["sensitivity"] == [] and "same verdict" in point["sensitivity_of"]
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_quantiles_are_values_of_drawn_units() -> None:
    from hydrocreep.studies.uncertainty import _quantiles

    values = np.array([np.nan, 5.0, 1.0, np.nan, 4.0, 2.0, 3.0, np.inf, np.nan])
    # of the six defined draws: 1 % -> the smallest, 50 % -> the third, 99 % -> the largest (inf)
    assert _quantiles(values).tolist() == [1.0, 1.0, 3.0, math.inf, math.inf]
    assert np.isnan(_quantiles(np.full(3, np.nan))).all()


def test_a_curve_against_the_viscosity_of_a_temperature_oil_is_refused() -> None:
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--param", "fluid.viscosity", "--values",
                                 "30 mPa*s, 40 mPa*s"])
    assert result.exit_code == 2 and "draw the curve against temperature" in result.output
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--param", "fluid.compressibility", "--values",
                                 "5e-10 1/Pa, 6e-10 1/Pa", "--samples", "100"])
    assert result.exit_code == 2 and "the same quantity" in result.output


@pytest.mark.parametrize("width", [60, 80, 120])
def test_the_study_tables_fit_the_terminal_without_cutting_a_cell(width: int) -> None:
    from rich.cells import cell_len

    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(TOLERANCED), "--samples", "500", "--sensitivity",
                                 "--sensitivity-samples", "64"], env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    table_lines = [line for line in result.stdout.splitlines() if line[:1] in "┏┃┡│└"]
    assert table_lines and all(cell_len(line) <= width for line in table_lines)
    assert "…" not in result.stdout
    assert "transformer.loss_coefficients.mechanical" in result.stdout and "low-flow" in result.stdout


@pytest.mark.parametrize("output_format", ["text", "json", "github", "junit", "sarif", "gitlab"])
@pytest.mark.usefixtures("each_judgement_once")
def test_every_judge_format_carries_a_creep_probability_failure(output_format: str) -> None:
    result = runner.invoke(app, ["judge", str(TOLERANCED), "-f", output_format])
    assert result.exit_code == 1, result.output
    assert "internal error" not in result.output
    text = result.stdout
    if output_format == "json":
        rated = next(p for p in json.loads(text)["points"] if p["point"] == "rated")
        assert rated["creep_probability"] > 0.05 and rated["passed"] is False
    elif output_format == "gitlab":
        issues = json.loads(text)
        assert {issue["check_name"] for issue in issues} >= {"creep-probability"}
        assert all(issue["severity"] in ("info", "minor", "major", "critical", "blocker") for issue in issues)
    elif output_format == "junit":
        assert 'type="creep-probability"' in text and "creep_probability = " in text
    elif output_format == "sarif":
        assert '"ruleId": "creep-probability"' in text
    else:
        assert "creep probability" in text


@pytest.mark.slow
def test_a_sweep_of_the_oil_temperature_finds_where_the_judge_turns() -> None:
    """The boundaries of a temperature sweep, written back as the point's temperature, judge to a
    margin of 1 (the bisection's 1e-12 relative width in T moves the margin by far less than 1e-6)."""
    from hydrocreep.gate.judge import judge
    from hydrocreep.studies.sweep import run_sweep

    found = run_sweep(TOLERANCED, {"temperature": np.linspace(293.15, 333.15, 41)}, point="low-flow", fidelity="linear")
    boundaries = sorted(b.value for b in found.boundaries())
    assert len(boundaries) == 2 and 293.15 < boundaries[0] < boundaries[1] < 333.15
    for value in boundaries:
        text = TOLERANCED.read_text().replace("load_flow: 26 L/min, temperature: 40 degC",
                                              f"load_flow: 26 L/min, temperature: {value!r} K")
        margin = float(judge(parse_spec(text, str(TOLERANCED)).spec).assessment.margin[0])
        assert margin == pytest.approx(1.0, abs=1e-6)


def test_a_temperature_sweep_needs_a_temperature_oil_and_cannot_be_fitted() -> None:
    result = runner.invoke(app, ["sweep", str(PROTOTYPE), "--param", "temperature", "--range", "20..60 degC"])
    assert result.exit_code == 2 and "needs a fluid whose viscosity follows it" in result.output
    result = runner.invoke(app, ["sweep", str(TOLERANCED), "--param", "temperature", "--range", "20..60 degC",
                                 "--param2", "fluid.viscosity", "--range2", "10..40 mPa*s"])
    assert result.exit_code == 2 and "the temperature sets the viscosity" in result.output
    result = runner.invoke(app, ["fit", str(TOLERANCED), str(CONFIGS.parent / "docs/rig/prototype-low-flow-synthetic.csv"),
                                 "--params", "temperature"])
    assert result.exit_code == 2 and "not a coefficient to fit" in result.output


def test_a_probability_gate_without_tolerances_is_refused_in_a_spec_and_noted_on_the_command_line() -> None:
    text = PROTOTYPE.read_text().replace("min_margin: 1.1", "min_margin: 1.1\n  max_creep_probability: 0.1")
    with pytest.raises(SpecError) as caught:
        parse_spec(text, str(PROTOTYPE))
    problem = caught.value.problems[0]
    assert problem.field == "gate.max_creep_probability" and "needs tolerances" in problem.message
    result = runner.invoke(app, ["judge", str(PROTOTYPE), "--max-creep-probability", "0.1", "-f", "json"])
    assert result.exit_code == 1  # the prototype's creeping point, as without the option
    warnings = json.loads(result.stdout)["warnings"]
    assert any("gate does not apply" in w["message"] for w in warnings)


@pytest.mark.parametrize("sampler", ["random", "sobol"])
def test_a_work_unit_draws_the_rows_of_its_chunk(sampler: str) -> None:
    """Rows drawn from the middle of a chunk (the stream advanced past the rows before them) are
    those rows of the whole chunk, bit for bit."""
    from hydrocreep.studies.draws import uniform_chunk

    whole = uniform_chunk(sampler, 7, 2, 1000, 5)
    part = uniform_chunk(sampler, 7, 2, 700, 5, start=256)
    assert part.tobytes() == whole[256:700].tobytes()


def test_a_point_judge_cannot_trust_is_not_studied(tmp_path: Path) -> None:
    """A load flow of 2.5e7 L/min asks for a steady speed of 5e8 rpm, which judge refuses as an
    input error; the study refuses it with the same located message (it used to report a
    creep probability for it)."""
    text = TOLERANCED.read_text().replace("load_flow: 26 L/min", "load_flow: 2.5e7 L/min")
    (tmp_path / "prototype.yaml").write_text(PROTOTYPE.read_text())
    spec = tmp_path / "tolerances.yaml"
    spec.write_text(text)
    line = next(k for k, row in enumerate(text.splitlines(), 1) if "2.5e7 L/min" in row)
    result = CliRunner().invoke(app, ["uncertainty", "--fidelity", "linear", str(spec), "--samples", "1000"])
    assert result.exit_code == 2 and result.stdout == ""
    assert f"{spec}:{line}: operating_points[0]: the steady speed would be" in result.stderr
    with pytest.raises(SpecError):
        uncertainty(load_spec(spec), samples=1000, fidelity="linear")
    # judge's probability gate does not study it: judge's own located problem, once
    gated = CliRunner().invoke(app, ["judge", str(spec), "--max-creep-probability", "0.1"])
    assert gated.exit_code == 2
    assert gated.stderr.count("the steady speed would be") == 1
    assert f"{spec}:{line}: operating_points[0]: the steady speed would be" in gated.stderr


# --- memory bounded in bytes, whatever the number of points ---------------------------------------

def _points(count: int):
    """The tolerance spec with ``count`` operating points (load flows 26 to 40 L/min)."""
    spec = load_spec(TOLERANCED).spec
    base = spec.operating_points[0]
    return spec.model_copy(update={"operating_points": [
        base.model_copy(update={"name": f"p{k}", "load_flow": base.load_flow * (1 + 0.5 * k / count)})
        for k in range(count)]})


@pytest.mark.slow
def test_the_memory_of_a_study_does_not_grow_with_its_points(monkeypatch: pytest.MonkeyPatch) -> None:
    """With groups of two points, a study of ten points holds about what one of two holds: the
    peak traced memory grows by less than two points' kept draws (24 bytes a draw, 3.2 MB; the
    rest of a point's work, a few hundred kB, is the margin), where it used to grow by the eight
    more points' draws (13 MB), and stays within the estimate the limit is checked against."""
    import tracemalloc

    import hydrocreep.studies.uncertainty as module

    samples = CHUNK + 1_000  # two work units
    monkeypatch.setattr(module, "GROUP_BYTES", 2 * module.KEPT_BYTES * samples)
    two, ten = _points(2), _points(10)
    uncertainty(two, samples=100, fidelity="linear")  # imports and first-use caches out of the measurement
    peaks = []
    for spec in (two, ten):
        tracemalloc.start()
        try:
            uncertainty(spec, samples=samples, fidelity="linear")
            peaks.append(tracemalloc.get_traced_memory()[1])
        finally:
            tracemalloc.stop()
    assert peaks[1] - peaks[0] < 2 * module.KEPT_BYTES * samples
    assert peaks[1] <= module.study_bytes(samples, len(ten.tolerance_list()), "random", together=2)


@pytest.mark.parametrize("sampler", ["random", "lhs"])
def test_a_study_gives_the_same_numbers_however_its_points_are_grouped(monkeypatch: pytest.MonkeyPatch,
                                                                       sampler: str) -> None:
    import hydrocreep.studies.uncertainty as module

    spec = _points(3)
    together = uncertainty(spec, samples=CHUNK + 123, seed=3, sampler=sampler, fidelity="linear")
    monkeypatch.setattr(module, "GROUP_BYTES", 1)  # one point a pass
    assert len(module.point_groups(CHUNK + 123, 3, len(spec.tolerance_list()), sampler)) == 3
    for apart in (uncertainty(spec, samples=CHUNK + 123, seed=3, sampler=sampler, fidelity="linear"),
                  uncertainty(spec, samples=CHUNK + 123, seed=3, sampler=sampler, map_chunks=_in_order_reversed, fidelity="linear")):
        for a, b in zip(together.points, apart.points):
            assert a.verdict_counts == b.verdict_counts
            for name in ("margin_quantiles", "lowest_stable_flow_quantiles", "lowest_stable_speed_quantiles"):
                assert getattr(a, name).tobytes() == getattr(b, name).tobytes()


def test_a_study_is_limited_by_its_bytes_not_by_its_counts() -> None:
    """20,000,000 draws of 40 points used to need 20 GB; now one point a pass, within 512 MiB. A
    study whose one point does not fit is refused before any work, in bytes, with the samples
    that fit (24 bytes a draw: 512 MiB / 24 B is 22.4 million less the working memory)."""
    from hydrocreep.errors import LimitError
    from hydrocreep.studies.draws import MEMORY_LIMIT
    from hydrocreep.studies.uncertainty import point_groups, study_bytes

    assert MEMORY_LIMIT == 512 * 2**20
    assert [len(group) for group in point_groups(20_000_000, 40, 8, "random")] == [1] * 40
    assert study_bytes(20_000_000, 8, "random") <= MEMORY_LIMIT
    with pytest.raises(LimitError, match=r"30,000,000 samples needs 7\d\d MiB .* limit of 512 MiB: take at most "
                                         r"20,[0-9,]+ samples"):
        uncertainty(TOLERANCED, samples=30_000_000, fidelity="linear")
    with pytest.raises(LimitError, match=r"Latin hypercube of 8 tolerances .* at most 2,[0-9,]+ samples"):
        uncertainty(TOLERANCED, samples=5_000_000, sampler="lhs", fidelity="linear")


# --- the Sobol' indices: the study's validity rule, and memory -------------------------------------

def test_sensitivity_draws_that_overflow_are_refused_as_the_study_refuses_its_own(tmp_path: Path) -> None:
    """A viscous loss known to a factor of 1e100 overflows beyond about 3 standard deviations
    (u > 0.9988): the study's 100 draws of seed 0 stay below, Saltelli's 3,072 draws do not (some
    reach C_d = inf, no machine: hydrocreep.model.validity). The indices used to be computed over the
    overflowing draws (exit 0); they are refused at the tolerances' line (Saltelli's draws are a
    design: none can be drawn again), exit 2, nothing on stdout."""
    text = spec_text({"transformer.loss_coefficients.viscous": {"distribution": "lognormal", "factor": 1e100}})
    spec = tmp_path / "wide.yaml"
    spec.write_text(text)
    study = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(spec), "--samples", "100"])
    assert study.exit_code == 0, study.output  # the study itself is valid
    result = runner.invoke(app, ["uncertainty", "--fidelity", "linear", str(spec), "--samples", "100", "--sensitivity",
                                 "--sensitivity-samples", "1024"])
    line = next(k for k, row in enumerate(text.splitlines(), 1) if row.startswith("tolerances:"))
    assert result.exit_code == 2 and result.stdout == ""
    assert f"{spec}:{line}: tolerances: point 'low-flow': " in result.stderr
    assert "draw(s) are no machine the model holds for (transformer.loss_coefficients.viscous" in result.stderr
    assert "Traceback" not in result.output


def test_sensitivity_memory_is_limited_in_bytes() -> None:
    """SALib's bootstrap takes about 7 kB a base draw (100 resamples of d + 2 rows): the indices
    are refused before the study where they would exceed the study's 512 MiB, with what fits;
    the 65,536 that --sensitivity-samples advertises fit with the shipped spec's 8 tolerances."""
    from hydrocreep.errors import LimitError
    from hydrocreep.studies.draws import MEMORY_LIMIT
    from hydrocreep.studies.sensitivity import check_sensitivity_memory, sensitivity_bytes

    check_sensitivity_memory(65_536, 8)
    assert sensitivity_bytes(65_536, 8) <= MEMORY_LIMIT
    with pytest.raises(LimitError, match=r"1,048,576 base draws of 8 tolerances need 7,\d\d\d MiB, more than their "
                                         r"limit of 512 MiB: take at most 6\d,\d\d\d base draws"):
        uncertainty(TOLERANCED, samples=100, sensitivity=True, sensitivity_samples=1_048_576, fidelity="linear")


#: The prototype's least torque of the pistons facing port A at rest at 10 MPa and 30 deg with no
#: load pressure, [N*m]: the brute force of tests/test_startability.py (400,001 angles of a pitch).
LEAST_TORQUE = 12.954466926710147


def test_units_that_cannot_start_at_some_angle_fail_the_probability_gate(tmp_path: Path) -> None:
    """A unit whose T_s is above its pistons' least torque at rest cannot start at some rotor
    angles (rule cannot-start of each unit): it stalls there and never restarts, so the gate
    counts it as failing. With T_s uniform on 14 +- 3 N*m and nothing else toleranced that moves
    the torque at rest, the share of such units is P(T_s > 12.9545) = (17 - 12.9545)/6 = 0.67426,
    the law's own CDF: the Wilson 95 % interval of the count must hold it. None of the units of
    the rated point creeps there (a smaller impulse, k* far above 1), so all of them are
    not-starting units; with T_s on 10 +- 2 N*m none is, and the gate passes."""
    spec_text = (CONFIGS / "prototype-tolerances.yaml").read_text()
    (tmp_path / "prototype.yaml").write_text((CONFIGS / "prototype.yaml").read_text())

    def judged(nominal: float, half_width: float) -> tuple[Any, Any]:
        path = tmp_path / f"ts-{nominal:g}.yaml"
        path.write_text(spec_text.replace("static_friction_torque: {distribution: uniform, half_width: 3 N*m}",
                                          f"static_friction_torque: {{distribution: uniform, half_width: {half_width} N*m}}")
                        + f"transformer:\n  static_friction_torque: {nominal} N*m\n")
        study = uncertainty(load_spec(path), samples=4000, seed=3)
        result = runner.invoke(app, ["judge", str(path), "--format", "json"])
        return study.points[1], {p["point"]: p for p in json.loads(result.stdout)["points"]}["rated"]

    rated, judged_rated = judged(14.0, 3.0)
    expected = (17.0 - LEAST_TORQUE) / 6.0
    assert rated.creeps == 0 and rated.not_starting > 0
    # every T_s drawn (11 to 17 N*m) is above T_c = 2 N*m and below the prototype's 30.1, which
    # breaks away: each of these units fails at some angles only
    assert (rated.invalid_friction, rated.no_breakaway, rated.cannot_start) == (0, 0, rated.not_starting)
    low, high = wilson_interval(rated.not_starting, rated.samples)
    assert low <= expected <= high, (rated.not_starting, expected)
    assert not judged_rated["passed"] and judged_rated["failing_units_interval"][0] > 0.5
    clear, judged_clear = judged(10.0, 2.0)
    assert clear.not_starting == 0 and judged_clear["passed"]

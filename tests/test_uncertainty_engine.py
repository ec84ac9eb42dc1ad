"""A tolerance study at ``nonlinear`` fidelity: every number the exact engine's.

The reference is independent of the code under test: each drawn unit written out as the paper's
equations (tests/reference_machine.py), its start-up integrated by solve_ivp with events, and
its margin k* and lowest stable flow bisected here. The draws themselves (which units are built)
come from the study's own sampler; what is checked is what is found for them.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
import yaml

from conftest import CONFIGS
from hydrocreep.specfile.loader import parse_spec
from hydrocreep.studies.uncertainty import QUANTILES, uncertainty
from reference_machine import Machine, integrated_first_stop

#: A small study of the prototype's low-flow point: the tolerances the reference machine has
#: fields for (J, T_s, C_s, beta), 300 units of a fixed seed.
TOLERANCES = {
    "transformer.rotor_inertia": {"distribution": "normal", "sigma": "5 %"},
    "transformer.static_friction_torque": {"distribution": "uniform", "half_width": "3 N*m"},
    "transformer.loss_coefficients.leakage": {"distribution": "lognormal", "factor": 2},
    "fluid.bulk_modulus": {"distribution": "uniform", "half_width": "15 %"},
}
UNITS, SEED = 300, 4


def small_spec(points: int = 1, supply_pressure: str | None = None) -> object:
    """The prototype with :data:`TOLERANCES`, its first ``points`` points (their supply pressure
    ``supply_pressure`` where given)."""
    data = yaml.safe_load((CONFIGS / "prototype.yaml").read_text())
    data["operating_points"] = data["operating_points"][:points]
    if supply_pressure is not None:
        for point in data["operating_points"]:
            point["supply_pressure"] = supply_pressure
    data["tolerances"] = TOLERANCES
    return parse_spec(yaml.safe_dump(data, sort_keys=False), "small.yaml").spec


def drawn_machines(spec: object) -> list[Machine]:
    """The study's units as reference machines: the draws' inputs of the first point, read field
    by field (the sampler is the study's; the physics below is not)."""
    from hydrocreep.studies.draws import _draws, uniform_chunk

    tolerances = spec.tolerance_list()
    u = uniform_chunk("random", SEED, 0, UNITS, len(tolerances))
    transformer, fluid, conditions = _draws(spec, 0, tolerances)(u).inputs
    size = np.ones(UNITS)
    return [Machine(Q_B=float(conditions.load_flow), P_A=float(conditions.supply_pressure), T_s=float(T_s),
                    T_c=float(transformer.coulomb_friction_torque), J=float(J), beta=float(beta),
                    mu=float(fluid.viscosity), C_s=float(C_s))
            for J, T_s, C_s, beta in zip(size * transformer.rotor_inertia, size * transformer.static_friction_torque,
                                         size * transformer.leakage_coefficient, size * fluid.compressibility)]


def stops(m: Machine) -> bool:
    """Whether the integrated start-up of ``m`` reaches zero speed within three natural periods
    (each speed minimum located as an event, so a dip shorter than a step is not missed), or ``m``
    cannot break away at all: its start pressure (Eq. 12 at rest) is not positive, so no impulse
    beyond that is a margin (the margin of a unit no stop limits is that breakaway limit)."""
    return m.start_pressure <= 0.0 or math.isfinite(integrated_first_stop(m, "cavity", troughs=True))


def count_on_each_side(machines: list[Machine], thresholds: list[float], holds: object,
                       weights: list[float] | None = None) -> list[int]:
    """For each threshold (ascending), how many machines ``holds(machine, threshold)`` is true of,
    where it is false below some threshold of each machine and true from there on; so each machine
    is bisected over the thresholds (about log2 of their count integrations, not one a threshold).

    ``weights[p]`` (one more than the thresholds) is how many machines are expected to hold first
    at threshold p (p = len(thresholds): at none): each bisection splits that expected share in
    two, so a machine where most lie is placed in fewer integrations. The weights order the
    integrations only; every machine is still placed between two thresholds by its own two
    integrations (or one, at an end), so the counts are the same whatever the weights."""
    weights = [1.0] * (len(thresholds) + 1) if weights is None else weights
    counts = [0] * len(thresholds)
    for m in machines:
        low, high = 0, len(thresholds)   # the first threshold at which it holds lies in [low, high]
        while low < high:
            middle = _weighted_middle(weights, low, high)
            if holds(m, thresholds[middle]):
                high = middle
            else:
                low = middle + 1
        for k in range(low, len(thresholds)):
            counts[k] += 1
    return counts


def _weighted_middle(weights: list[float], low: int, high: int) -> int:
    """The threshold in [low, high) that splits the weights of the places low..high most evenly
    (the middle one for equal weights)."""
    total = sum(weights[low:high + 1])
    below, best, split = 0.0, low, math.inf
    for middle in range(low, high):
        below += weights[middle]
        if abs(2 * below - total) < split:
            best, split = middle, abs(2 * below - total)
    return best


def expected_places() -> list[float]:
    """The share of units expected to hold first at each of the thresholds v (1 - rtol),
    v (1 + rtol) of the quantiles v, and beyond the last: the quantile levels' differences
    between the pairs (0.01, 0.04, 0.45, 0.45, 0.04, 0.01), one unit's share inside each pair."""
    levels = [0.0, *QUANTILES, 1.0]
    places: list[float] = []
    for level, following in itertools.pairwise(levels):
        places += [following - level, 1.0 / UNITS]
    return places[:-1]


def ranks() -> list[int]:
    """The 1-based rank of the draw each quantile is (the empirical quantile of numpy's inverted cdf)."""
    return [int(np.quantile(np.arange(UNITS), q, method="inverted_cdf")) + 1 for q in QUANTILES]


@pytest.fixture(scope="module")
def study_and_units() -> tuple[object, list[Machine]]:
    """The study of 300 units at 20 MPa, where every unit's k* lies below its breakaway limit
    (2.2 and more), so that no search probes the limit itself (see
    test_a_unit_that_stops_below_its_breakaway_limit_has_a_creep_margin), and its units as
    reference machines: for the two tests below, which integrate them."""
    spec = small_spec(supply_pressure="20 MPa")
    study = uncertainty(spec, samples=UNITS, seed=SEED, fidelity="nonlinear").points[0]
    assert study.verdict_counts and sum(study.verdict_counts.values()) == UNITS
    return study, drawn_machines(spec)


@pytest.mark.slow
def test_the_engine_margin_quantiles_are_those_of_an_independent_integration(
        study_and_units: tuple[object, list[Machine]]) -> None:
    """The margin quantiles of 300 units against the units' own start-ups integrated by
    solve_ivp: the reference's r-th smallest k* lies within ``rtol`` of the study's r-th quantile
    exactly when, of the units integrated at k (1 - rtol) fewer than r stop and at k (1 + rtol) at
    least r do (the stop is monotone in the impulse). rtol = 3e-4: the engine's k* lies below its
    boundary by at most MARGIN_RTOL = 1e-4 and the integration locates the speed minimum to ~1e-9."""
    study, machines = study_and_units
    # k*: stops(k) when the impulse scaled by k overshoots to a stop
    rtol = 3e-4
    below_and_above = sorted({v * f for v in study.margin_quantiles.tolist() for f in (1 - rtol, 1 + rtol)})
    stopping = dict(zip(below_and_above, count_on_each_side(
        machines, below_and_above, lambda m, k: stops(dataclasses.replace(m, impulse_factor=k)), expected_places())))
    for q, rank, value in zip(QUANTILES, ranks(), study.margin_quantiles.tolist()):
        assert stopping[value * (1 - rtol)] < rank <= stopping[value * (1 + rtol)], (q, value)


@pytest.mark.slow
def test_the_engine_flow_quantiles_are_those_of_an_independent_integration(
        study_and_units: tuple[object, list[Machine]]) -> None:
    """The lowest-stable-flow quantiles of the same 300 units, as the margin's above but the
    other way round (a unit runs without a stop at a flow above its lowest stable flow, so the
    units that run at a flow are those whose lowest stable flow is at most that flow); rtol =
    1e-4 (FLOW_RTOL = 1e-5 above the boundary, and the same integration)."""
    study, machines = study_and_units
    rtol = 1e-4
    thresholds = sorted({v * f for v in study.lowest_stable_flow_quantiles.tolist() for f in (1 - rtol, 1 + rtol)})
    running = dict(zip(thresholds, count_on_each_side(
        machines, thresholds, lambda m, flow: not stops(dataclasses.replace(m, Q_B=flow)), expected_places())))
    for q, rank, value in zip(QUANTILES, ranks(), study.lowest_stable_flow_quantiles.tolist()):
        assert running[value * (1 - rtol)] < rank <= running[value * (1 + rtol)], (q, value)


def test_a_unit_that_stops_below_its_breakaway_limit_has_a_creep_margin() -> None:
    """One of the units drawn at the prototype's 10 MPa low-flow point (draw 100 of seed 4): the
    integration stops at impulse factors 1.19 up to 1 - 1e-12 of its breakaway limit (1.25369) and
    not at 1.17, so its k* lies between 1.17 and 1.19 and it is limited by creep. The engine's
    search once probed the limit within 1e-12, where the engine misses the load's first fall to
    the floor, and returned the limit, by breakaway (fidelity.LIMIT_GAP)."""
    from hydrocreep.engines.fidelity import nonlinear_judgement

    m = Machine(T_s=29.586883482508227, J=0.009519554802607189, beta=5.118875281438538e-10, C_s=1.0839424806258455e-08)
    assert not stops(dataclasses.replace(m, impulse_factor=1.17))
    assert stops(dataclasses.replace(m, impulse_factor=1.19))
    judged = nonlinear_judgement(*m.inputs(), "cavity")
    assert judged.limited_by == "creep" and 1.17 <= judged.margin <= 1.19, judged


@pytest.mark.slow
def test_a_nonlinear_study_reports_the_engines_numbers_and_the_closed_forms_beside() -> None:
    """Every draw of a study at nonlinear, judged again one by one by the scalar engine
    (``nonlinear_judgement``, its own bisection, no batch) gives the study's quantiles exactly; the
    closed form's quantiles beside them are those of the linear study of the same draws."""
    from hydrocreep.engines.creep_boundary import lowest_stable_flows
    from hydrocreep.engines.fidelity import nonlinear_judgement
    from hydrocreep.model.assessment import assess_points
    from hydrocreep.model.design import point_of
    from hydrocreep.studies.draws import _draws, uniform_chunk
    from hydrocreep.studies.uncertainty import _quantiles

    spec = small_spec()
    samples = 60
    study = uncertainty(spec, samples=samples, seed=SEED, fidelity="nonlinear").points[0]
    linear = uncertainty(spec, samples=samples, seed=SEED, fidelity="linear").points[0]
    tolerances = spec.tolerance_list()
    inputs = _draws(spec, 0, tolerances)(uniform_chunk("random", SEED, 0, samples, len(tolerances))).inputs
    margins, flows = [], []
    for k in range(samples):
        unit = [point_of(item, k) for item in inputs]
        margins.append(nonlinear_judgement(*unit, spec.load.cavitation_model).margin)
        guess = np.atleast_1d(np.asarray(assess_points(*unit).lowest_stable_flow, dtype=float))
        flows.append(float(lowest_stable_flows(*unit, [spec.load.cavitation_model], np.arange(1), guess).flow[0]))
    assert study.margin_quantiles.tobytes() == _quantiles(np.array(margins)).tobytes()
    assert study.lowest_stable_flow_quantiles.tobytes() == _quantiles(np.array(flows)).tobytes()
    assert study.linear_margin_quantiles.tobytes() == linear.margin_quantiles.tobytes()
    assert study.linear_lowest_stable_flow_quantiles.tobytes() == linear.lowest_stable_flow_quantiles.tobytes()
    assert linear.linear_margin_quantiles is None
    # the engine's numbers differ from the closed form's here (the start-ups cavitate)
    assert not np.allclose(study.margin_quantiles, study.linear_margin_quantiles, rtol=1e-3)
    assert study.nominal_margin == nonlinear_judgement(*spec.point_inputs(0), spec.load.cavitation_model).margin
    assert study.linear_nominal_margin == linear.nominal_margin


def _reversed_units(function, arguments, progress=None):  # as a cluster may finish them
    results = {k: function(*arguments[k]) for k in reversed(range(len(arguments)))}
    return [results[k] for k in range(len(arguments))]


def test_the_engine_quantiles_do_not_depend_on_the_batching(monkeypatch: pytest.MonkeyPatch) -> None:
    """The same draws in one work unit of 4096 or in two of 25 (judged in reverse order), two points
    grouped together or apart, give the same numbers to the last bit."""
    import hydrocreep.studies.uncertainty as module

    spec = small_spec(points=2)
    first = uncertainty(spec, samples=50, seed=SEED, fidelity="nonlinear")
    monkeypatch.setattr(module, "NONLINEAR_BLOCK", 25)
    monkeypatch.setattr(module, "GROUP_BYTES", 1)   # one point a pass
    second = uncertainty(spec, samples=50, seed=SEED, fidelity="nonlinear", map_chunks=_reversed_units)
    names = ("margin_quantiles", "lowest_stable_flow_quantiles", "lowest_stable_speed_quantiles",
             "linear_margin_quantiles", "linear_lowest_stable_flow_quantiles", "linear_lowest_stable_speed_quantiles")
    for a, b in zip(first.points, second.points):
        assert a.verdict_counts == b.verdict_counts
        for name in names:
            assert getattr(a, name).tobytes() == getattr(b, name).tobytes(), name


def test_the_default_fidelity_is_the_engines() -> None:
    from hydrocreep.model.modes import DEFAULT_FIDELITY

    study = uncertainty(small_spec(), samples=20, seed=SEED)
    assert study.fidelity == DEFAULT_FIDELITY == "nonlinear"
    assert study.points[0].on_engine


def test_the_json_of_a_nonlinear_study_is_valid_and_carries_the_closed_form_beside() -> None:
    import json

    import jsonschema
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app
    from hydrocreep.report.uncertainty import render_uncertainty_json

    schema = json.loads((CONFIGS.parent / "hydrocreep" / "schemas" / "output.schema.json").read_text())
    study = uncertainty(small_spec(), samples=30, seed=SEED, sensitivity=True, sensitivity_samples=64)
    document = json.loads(render_uncertainty_json(study, "small.yaml"))
    jsonschema.validate(document, schema)
    (point,) = document["points"]
    assert document["fidelity"] == "nonlinear" and point["sensitivity_fidelity"] == "linear"
    for name in ("margin", "lowest_stable_flow", "lowest_stable_speed"):
        assert set(point[f"linear_{name}_quantiles"]) == set(point[f"{name}_quantiles"])
    assert point["linear_nominal_margin"] != point["nominal_margin"]
    text = CliRunner().invoke(app, ["uncertainty", str(CONFIGS / "prototype-tolerances.yaml"), "--samples", "20"])
    assert text.exit_code == 0, text.output
    said = " ".join(text.output.split())   # the title wraps where the spec's path makes it long
    assert "on the exact engine" in said and "k*" in said

"""The verdicts of assess_points(): each class at its boundary, Eq. 35-36 through the whole chain,
and the creep verdict against a direct integration of Eq. 10 + 12."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from conftest import DEG, low_flow_point, prototype_fluid, prototype_transformer
from hydrocreep.model.assessment import Verdict, assess_points
from hydrocreep.model.design import OperatingConditions

TWO_PI = 2 * math.pi


def test_prototype_low_flow_creeps_and_rated_is_stable(transformer, fluid) -> None:
    result = assess_points(transformer, fluid, low_flow_point(load_flow=np.array([26, 40]) / 60000))
    assert [v.value for v in result.verdicts()] == ["creeps", "stable"]
    assert result.margin[0] < 1 < result.margin[1]
    assert result.trough_ratio[0] < 0 < result.trough_ratio[1]


def test_verdict_flips_exactly_at_the_lowest_stable_flow(transformer, fluid) -> None:
    Q_BL = float(assess_points(transformer, fluid, low_flow_point()).lowest_stable_flow)
    # Z is affine in Q_B; at Q_BL the creep index equals the threshold (to rounding)
    at = assess_points(transformer, fluid, low_flow_point(load_flow=Q_BL))
    assert float(at.creep_index) == pytest.approx(float(at.creep_threshold), rel=1e-12)
    assert float(at.steady_speed) == pytest.approx(float(at.lowest_stable_speed), rel=1e-12)
    around = assess_points(transformer, fluid, low_flow_point(load_flow=Q_BL * np.array([1 - 1e-9, 1 + 1e-9])))
    assert [v.value for v in around.verdicts()] == ["creeps", "stable"]


def test_no_breakaway_below_the_static_friction(transformer, fluid) -> None:
    # a = k sin 60 sin 30 (hand derivation in test_geometry); breakaway needs a P_A / 2pi > T_s
    k = 2 * (math.pi * 0.02**2 / 4) * 9 * 0.035 * (2 - math.sqrt(3))
    a = k * math.sqrt(3) / 4
    threshold = TWO_PI * 30.1 / a  # about 8.24 MPa
    result = assess_points(transformer, fluid, low_flow_point(supply_pressure=threshold * np.array([0.999, 1.001])))
    assert result.verdict(0) is Verdict.NO_BREAKAWAY
    assert result.verdict(1) is not Verdict.NO_BREAKAWAY
    assert np.isnan(result.margin[0]) and np.isnan(result.lowest_stable_flow[0])


def test_invalid_friction_when_coulomb_torque_reaches_static(fluid) -> None:
    result = assess_points(prototype_transformer(coulomb_friction_torque=30.1), fluid, low_flow_point())
    assert result.verdict() is Verdict.INVALID_FRICTION
    # and from Eq. 4 itself: a large C_f makes T_c exceed T_s at high supply pressure
    result = assess_points(prototype_transformer(coulomb_friction_torque=None, mechanical_loss=0.5), fluid,
                    low_flow_point(supply_pressure=20e6))
    assert float(result.coulomb_torque) >= 30.1
    assert result.verdict() is Verdict.INVALID_FRICTION


def test_no_damping_at_all_creeps_with_margin_zero(fluid) -> None:
    # zeta = 0: the undamped spring-block stick-slips for ever; Z0 -> inf as zeta -> 0
    result = assess_points(prototype_transformer(viscous_loss=0.0, leakage_coefficient=0.0), fluid, low_flow_point())
    assert float(result.damping_ratio) == 0.0
    assert result.verdict() is Verdict.CREEPS
    assert float(result.margin) == 0.0
    assert not result.passed()
    assert not result.non_finite()


def test_negative_damping_is_unstable(fluid) -> None:
    # only reachable with a negative loss coefficient, which the spec refuses
    result = assess_points(prototype_transformer(viscous_loss=-1e5, leakage_coefficient=0.0), fluid, low_flow_point())
    assert float(result.damping_ratio) < 0.0
    assert result.verdict() is Verdict.UNSTABLE


def test_overflow_is_flagged_not_judged(fluid) -> None:
    # a typo such as '0.04 Pa*s 1e308' would give zeta = inf: no verdict, an error
    previous = np.seterr(over="ignore", invalid="ignore")
    result = assess_points(prototype_transformer(), prototype_fluid(viscosity=1e308), low_flow_point())
    assert bool(result.non_finite())
    result = assess_points(prototype_transformer(pitch_radius=3.5e303), fluid, low_flow_point())
    np.seterr(**previous)
    assert bool(result.non_finite())


def test_overdamped_design_is_stable_with_infinite_margin(fluid) -> None:
    result = assess_points(prototype_transformer(rotor_inertia=0.2, leakage_coefficient=3e-7), fluid, low_flow_point())
    assert float(result.damping_ratio) > 1
    assert result.verdict() is Verdict.STABLE
    assert float(result.margin) == math.inf
    assert float(result.creep_threshold) == 0.0 and float(result.lowest_stable_speed) == 0.0
    assert np.isnan(result.trough_ratio)
    assert result.passed(1e6)


def test_gate_requires_margin(transformer, fluid) -> None:
    result = assess_points(transformer, fluid, low_flow_point(load_flow=40 / 60000))  # margin ~ 1.29
    assert result.passed(1.0) and result.passed(1.2) and not result.passed(1.3)


def test_coulomb_torque_defaults_to_eq_4_at_breakaway(fluid) -> None:
    result = assess_points(prototype_transformer(coulomb_friction_torque=None), fluid, low_flow_point())
    a, b = abs(float(result.displacement_A)), abs(float(result.displacement_B))
    P_B0 = (a * 10e6 - TWO_PI * 30.1) / b
    assert float(result.breakaway_pressure_B) == pytest.approx(P_B0, rel=1e-13)
    assert float(result.coulomb_torque) == pytest.approx(0.0537 * (a * 10e6 + b * P_B0) / TWO_PI, rel=1e-13)


def test_steady_load_pressure_balances_the_flow(transformer, fluid) -> None:
    result = assess_points(transformer, fluid, low_flow_point())
    b = abs(float(result.displacement_B))
    omega, P_B = float(result.steady_speed), float(result.steady_load_pressure)
    # Eq. 10 with dP_B/dt = 0: Q_B = omega b/2pi - C_s b P_B/(2 pi mu)
    delivered = omega * b / TWO_PI - 4.26e-9 * b * P_B / (TWO_PI * 0.04)
    assert delivered == pytest.approx(26 / 60000, rel=1e-12)


def test_arrays_broadcast_and_match_scalar_calls(fluid) -> None:
    inertias = np.geomspace(1e-3, 1.0, 7)[:, None]
    flows = np.linspace(5, 80, 5)[None, :] / 60000
    grid = assess_points(prototype_transformer(rotor_inertia=inertias), fluid, low_flow_point(load_flow=flows))
    assert grid.shape == (7, 5)
    for i in range(7):
        for j in range(5):
            single = assess_points(prototype_transformer(rotor_inertia=float(inertias[i, 0])), fluid,
                            low_flow_point(load_flow=float(flows[0, j])))
            for field in dataclasses.fields(single):
                assert np.array_equal(getattr(grid, field.name)[i, j], getattr(single, field.name), equal_nan=True), field.name


def test_swash_angle_beyond_port_T_is_refused(transformer, fluid) -> None:
    with pytest.raises(ValueError, match="swash angle"):
        assess_points(transformer, fluid, low_flow_point(swash_angle=125 * DEG))


def speed_returns_to_zero(transformer, fluid, conditions: OperatingConditions) -> bool:
    """Integrate Eq. 10 + 12 from the breakaway state until omega first returns to zero."""
    result = assess_points(transformer, fluid, conditions)
    a, b = abs(float(result.displacement_A)), abs(float(result.displacement_B))
    t, f, c = transformer, fluid, conditions
    J, C_f, mu = t.rotor_inertia, t.mechanical_loss, f.viscosity
    s0 = (t.static_friction_torque - float(result.coulomb_torque)) / J
    # start state: P_B such that Eq. 12 gives omega' = s0
    P_B_start = (a * c.supply_pressure * (1 - C_f) - TWO_PI * J * s0) / (b * (1 + C_f))

    def rates(_: float, x: np.ndarray) -> list[float]:
        omega, P_B = x
        torque = (a * c.supply_pressure * (1 - C_f) - b * P_B * (1 + C_f) - t.viscous_loss * mu * omega * (a + b)) / TWO_PI
        flow = omega * b / TWO_PI - t.leakage_coefficient * b * P_B / (TWO_PI * mu) - c.load_flow
        return [torque / J, flow / (f.compressibility * t.fluid_volume)]

    def stops(time: float, x: np.ndarray) -> float:
        return x[0] if time > 1e-9 else 1.0

    stops.terminal = True  # type: ignore[attr-defined]
    stops.direction = -1  # type: ignore[attr-defined]
    period = TWO_PI / float(result.natural_frequency)
    solution = solve_ivp(rates, (0, 3 * period), [0.0, P_B_start], events=stops, rtol=1e-11, atol=[1e-9, 1e-3],
                         method="DOP853", max_step=period / 50)
    return solution.status == 1


@pytest.mark.parametrize("seed", range(12))
def test_creep_verdict_agrees_with_integration(seed: int) -> None:
    rng = np.random.default_rng(seed)
    transformer = prototype_transformer(
        rotor_inertia=float(rng.uniform(0.003, 0.05)),
        fluid_volume=float(rng.uniform(0.3e-3, 3e-3)),
        leakage_coefficient=float(rng.uniform(1e-9, 3e-8)),
        coulomb_friction_torque=float(rng.uniform(0.5, 10.0)),
    )
    fluid = prototype_fluid()
    Q_BL = float(assess_points(transformer, fluid, low_flow_point(supply_pressure=12e6)).lowest_stable_flow)
    assert Q_BL > 0
    # 2% either side of the critical flow: the trough is then clearly below or above zero
    for factor, creeps in [(0.98, True), (1.02, False)]:
        conditions = low_flow_point(supply_pressure=12e6, load_flow=Q_BL * factor)
        verdict = assess_points(transformer, fluid, conditions).verdict()
        assert (verdict is Verdict.CREEPS) is creeps
        assert speed_returns_to_zero(transformer, fluid, conditions) is creeps


def test_threshold_follows_eq_16_and_33_not_the_papers_sentences(fluid) -> None:
    # Sec. IV.D says Z0 falls as C_f rises and rises with C_s; Eq. 16 + 33 say the opposite
    # (C_f lowers zeta slightly through omega_n; C_s adds leakage damping).
    def threshold(**changes: float) -> np.ndarray:
        return assess_points(prototype_transformer(**changes), fluid, low_flow_point()).creep_threshold

    assert np.all(np.diff(threshold(mechanical_loss=np.linspace(0.0, 0.5, 11))) > 0)
    assert np.all(np.diff(threshold(leakage_coefficient=np.geomspace(1e-10, 1e-7, 11))) < 0)
    assert np.all(np.diff(threshold(viscous_loss=np.geomspace(1e2, 1e5, 11))) < 0)
    # and for J it first rises, then falls
    by_inertia = threshold(rotor_inertia=np.geomspace(1e-4, 1.0, 41))
    peak = int(np.argmax(by_inertia))
    assert 0 < peak < 40
    assert np.all(np.diff(by_inertia[: peak + 1]) > 0) and np.all(np.diff(by_inertia[peak:]) < 0)


@pytest.mark.slow
def test_large_arrays_assessed_in_blocks_equal_one_pass(fluid) -> None:
    from hydrocreep.model import assessment

    rng = np.random.default_rng(11)
    n = 150_000  # more than two blocks of 65,536
    transformer = prototype_transformer(rotor_inertia=rng.uniform(0.002, 0.2, n))
    conditions = low_flow_point(swash_angle=rng.uniform(20, 100, n) * DEG, supply_pressure=rng.uniform(9e6, 25e6, n),
                                load_flow=rng.uniform(1, 80, n) / 60000)
    blocks = assess_points(transformer, fluid, conditions)
    whole = assessment._assess(transformer, fluid, conditions)
    for field in dataclasses.fields(whole):
        # the same formulas elementwise; only the critical line's starting guess may differ
        # between a short last block and the whole, which moves Z0 by at most a few ulps
        assert np.allclose(getattr(blocks, field.name), getattr(whole, field.name), rtol=1e-14, atol=0,
                           equal_nan=True), field.name
    grid = assess_points(prototype_transformer(rotor_inertia=np.geomspace(1e-3, 1, 300)[:, None]), fluid,
                  low_flow_point(load_flow=np.linspace(1, 80, 400)[None, :] / 60000))
    assert grid.shape == (300, 400)
    assert np.array_equal(grid.verdict_code, assessment._assess(
        prototype_transformer(rotor_inertia=np.geomspace(1e-3, 1, 300)[:, None]), fluid,
        low_flow_point(load_flow=np.linspace(1, 80, 400)[None, :] / 60000)).verdict_code)


@pytest.mark.parametrize("varied", ["load_flow", "static_friction_torque", "swash_angle", "rotor_inertia"])
@pytest.mark.parametrize("coulomb", [2.0, None])
def test_the_gate_reading_is_the_assessments_to_the_bit(varied: str, coulomb: float | None) -> None:
    """assess_gate_reading keeps what does not vary along the last axis unexpanded (the critical
    line of a row's one damping ratio solved once): its verdicts, margins and steady speeds are
    assess_points' of the same points expanded, bit for bit, in blocks (2,000 x 42 points, past
    one block of 65,536) and with every verdict the friction and supply give (Eq. 4 where the
    Coulomb torque is not given)."""
    from hydrocreep.model.assessment import VERDICTS, assess_gate_reading

    rng = np.random.default_rng(34)
    rows, n = 2_000, 42
    one = {"rotor_inertia": rng.uniform(0.002, 0.05, (rows, 1)), "static_friction_torque": rng.uniform(1.0, 80.0, (rows, 1)),
           "swash_angle": rng.uniform(5.0, 60.0, (rows, 1)) * DEG, "supply_pressure": rng.uniform(2e6, 30e6, (rows, 1)),
           "load_flow": rng.uniform(1.0, 80.0, (rows, 1)) / 60000.0}
    along = np.geomspace(0.2, 5.0, n)
    values = dict(one, **{varied: np.minimum(one[varied] * along, 100 * DEG if varied == "swash_angle" else np.inf)})
    transformer = prototype_transformer(rotor_inertia=values["rotor_inertia"],
                                        static_friction_torque=values["static_friction_torque"],
                                        coulomb_friction_torque=coulomb)
    conditions = low_flow_point(swash_angle=values["swash_angle"], supply_pressure=values["supply_pressure"],
                                load_flow=values["load_flow"])
    with np.errstate(all="ignore"):
        reading = assess_gate_reading(transformer, prototype_fluid(), conditions)
        expanded = [dataclasses.replace(item, **{f.name: np.broadcast_to(getattr(item, f.name), (rows, n)).copy()
                                                 for f in dataclasses.fields(item) if np.ndim(getattr(item, f.name))})
                    for item in (transformer, prototype_fluid(), conditions)]
        full = assess_points(*expanded, verdicts_only=True)
    assert reading.verdict_code.shape == reading.margin.shape == reading.steady_speed.shape == (rows, n)
    np.testing.assert_array_equal(reading.verdict_code, full.verdict_code)
    np.testing.assert_array_equal(reading.margin, full.margin)   # NaN where the verdict makes it meaningless
    np.testing.assert_array_equal(reading.steady_speed, full.steady_speed)
    seen = {VERDICTS[code].value for code in np.unique(reading.verdict_code)}
    assert {"stable", "creeps", "no-breakaway", "invalid-friction"} <= seen, seen


@pytest.mark.parametrize("varied", ["rotor_inertia", "fluid_volume", "swash_angle"])
def test_a_gate_reading_whose_rows_repeat_is_the_assessments_to_the_bit(varied: str) -> None:
    """Points that share the machine and the swash angle and differ in their load flow and supply
    pressure have the same row of damping ratios along a design parameter (Eq. 16 depends on
    neither): the gate reading solves each distinct row's critical line once, and its verdicts and
    margins are still assess_points' of the same points expanded, bit for bit, with rows repeated,
    rows all distinct (the swash angle varied per point) and a mix (three swash angles)."""
    from hydrocreep.model.assessment import assess_gate_reading

    rng = np.random.default_rng(35)
    rows, n = 1_500, 42
    along = np.geomspace(0.1, 10.0, n)
    swash = {"rotor_inertia": np.full((rows, 1), 30 * DEG), "fluid_volume": rng.choice([20, 30, 45], (rows, 1)) * DEG,
             "swash_angle": rng.uniform(10.0, 60.0, (rows, 1)) * DEG}[varied]
    design = {"rotor_inertia": 0.01 * along, "fluid_volume": 1e-3 * along}
    transformer = prototype_transformer(**({varied: design[varied]} if varied in design else {}))
    fluid = prototype_fluid()
    if varied in design:
        transformer = dataclasses.replace(transformer, **{varied: design[varied][None, :]})
    conditions = low_flow_point(swash_angle=np.minimum(swash * along, 100 * DEG) if varied == "swash_angle" else swash,
                                supply_pressure=rng.uniform(5e6, 30e6, (rows, 1)),
                                load_flow=rng.uniform(1.0, 80.0, (rows, 1)) / 60000.0)
    with np.errstate(all="ignore"):
        reading = assess_gate_reading(transformer, fluid, conditions)
        expanded = [dataclasses.replace(item, **{f.name: np.broadcast_to(getattr(item, f.name), (rows, n)).copy()
                                                 for f in dataclasses.fields(item) if np.ndim(getattr(item, f.name))})
                    for item in (transformer, fluid, conditions)]
        full = assess_points(*expanded, verdicts_only=True)
    assert reading.margin.shape == (rows, n)
    np.testing.assert_array_equal(reading.verdict_code, full.verdict_code)
    np.testing.assert_array_equal(reading.margin, full.margin)
    assert np.isfinite(reading.margin).sum() > rows * n // 4   # margins judged, not only refusals


def test_the_critical_line_of_repeated_rows_is_each_rows_own() -> None:
    """ln Z0 of rows of damping ratios, the repeated ones solved once: each row's as solved alone,
    to the bit, with the ends of the range (zeta <= 0: +inf, >= 1: -inf, NaN) among them; and Z0
    meets its defining equation F(Z0, zeta) = 0 (Eq. 33, written out here: ln(Z/D) + zeta phi/s
    with D = sqrt(1 - 2 zeta Z + Z^2), s = sqrt(1 - zeta^2), phi = atan2(s, zeta - Z) + pi)."""
    from hydrocreep.model.assessment import _log_threshold_by_rows
    from hydrocreep.model.creep import log_creep_threshold

    rng = np.random.default_rng(36)
    distinct = np.vstack([rng.uniform(1e-4, 0.99, (5, 7)), [[0.0, -0.1, 1.0, 1.5, np.nan, 0.3, 0.5]]])
    rows = distinct[rng.integers(0, distinct.shape[0], 40)]
    found = _log_threshold_by_rows(rows)
    for k in range(rows.shape[0]):
        np.testing.assert_array_equal(found[k], log_creep_threshold(rows[k]))
    zeta = distinct[:5].ravel()
    Z = np.exp(log_creep_threshold(zeta))
    s = np.sqrt(1 - zeta**2)
    F = np.log(Z / np.sqrt(1 - 2 * zeta * Z + Z**2)) + zeta * (np.arctan2(s, zeta - Z) + np.pi) / s
    # the residual of a root found to the rounding of F: a few ulps of the terms (|ln Z0| < 40 here)
    assert np.max(np.abs(F)) < 1e-12

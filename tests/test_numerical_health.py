"""Numerical health at the edges: zeta -> 0, zeta -> 1 from both sides, Z -> 0 and Z -> inf.
The solver must return finite, correct values (against mpmath), not NaN or a wrong verdict."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from test_creep import paper_critical_line

from conftest import low_flow_point, prototype_fluid, prototype_transformer
from hydrocreep.model import creep
from hydrocreep.model.assessment import Verdict, assess_points


def trough_ratio_mp(Z: float, zeta: float) -> float:
    """1 - (sqrt(1 - 2 zeta Z + Z^2)/Z) exp(-zeta (phi_1 + pi)/sqrt(1 - zeta^2)) at 60 digits."""
    with mp.workdps(60):
        Z, z = mp.mpf(Z), mp.mpf(zeta)
        s = mp.sqrt(1 - z * z)
        phase = mp.atan2(s, z - Z) + mp.pi
        return float(1 - mp.sqrt(1 - 2 * z * Z + Z * Z) / Z * mp.e**(-z * phase / s))


@pytest.mark.parametrize("zeta", [1e-300, 1e-100, 1e-16, 1e-12, 1e-8])
def test_threshold_near_zero_damping(zeta: float) -> None:
    value = float(creep.log_creep_threshold(zeta))
    assert math.isfinite(value)
    if zeta >= 1e-16:
        # rel 1e-14 in ln Z0 ~ 20: F is a difference of terms of size ~zeta, rounded relative to them
        assert value == pytest.approx(float(paper_critical_line(zeta, dps=60)), rel=1e-14)
    # and the asymptote Z0 ~ (4 pi zeta)^(-1/2), good to O(sqrt(zeta))
    assert value == pytest.approx(-0.5 * math.log(4 * math.pi * zeta), abs=10 * math.sqrt(zeta) + 1e-15)


@pytest.mark.parametrize("offset", [1e-3, 1e-6, 1e-9, 1e-12, 1e-15])
def test_threshold_just_below_critical_damping(offset: float) -> None:
    zeta = 1 - offset
    value = float(creep.log_creep_threshold(zeta))
    assert math.isfinite(value) and value < 0
    if offset >= 1e-9:
        # the absolute error of ln Z0 is ~ eps |ln Z0| (its own rounding); relative 1e-14
        assert value == pytest.approx(float(paper_critical_line(zeta, dps=60)), rel=1e-14)


@pytest.mark.parametrize("zeta, Z", [(0.3, 1e-12), (0.3, 1e-6), (0.01, 1e-9), (0.3, 1e6), (0.3, 1e12),
                                     (0.001, 1e12), (0.999, 1e-3), (0.999999, 0.5), (1e-9, 10.0)])
def test_trough_ratio_at_extreme_creep_index(zeta: float, Z: float) -> None:
    value = float(creep.trough_speed_ratio(Z, zeta))
    reference = trough_ratio_mp(Z, zeta)
    assert math.isfinite(value)
    # the ratio is computed as -expm1(-F): relative 1e-12 even where it is near 0 or huge
    assert value == pytest.approx(reference, rel=1e-12, abs=1e-15)


def design_with_damping(target: float):
    """The prototype with its leakage coefficient set so that zeta equals target (mpmath solve)."""
    fluid = prototype_fluid()

    def zeta_of(C_s: float) -> float:
        return float(assess_points(prototype_transformer(leakage_coefficient=C_s, viscous_loss=0.0), fluid,
                            low_flow_point()).damping_ratio)

    # zeta grows monotonically with C_s; bisect in log space
    low, high = 1e-20, 1e-3
    for _ in range(200):
        middle = math.sqrt(low * high)
        if zeta_of(middle) < target:
            low = middle
        else:
            high = middle
    return prototype_transformer(leakage_coefficient=high, viscous_loss=0.0), fluid


@pytest.mark.slow
@pytest.mark.parametrize("target", [1 - 1e-7, 1 - 1e-10, 1 + 1e-10, 1 + 1e-7])
def test_assessment_either_side_of_critical_damping(target: float) -> None:
    transformer, fluid = design_with_damping(target)
    result = assess_points(transformer, fluid, low_flow_point())
    assert float(result.damping_ratio) == pytest.approx(target, abs=1e-12)
    assert result.verdict() is Verdict.STABLE
    assert float(result.margin) == math.inf  # Z0 underflows below zeta = 1 - 9e-6, margin overflows
    assert result.passed(1e9)
    assert float(result.lowest_stable_speed) == 0.0
    for name in ("natural_frequency", "steady_speed", "creep_index", "lowest_stable_flow"):
        assert math.isfinite(float(getattr(result, name))), name


@pytest.mark.slow
def test_assessment_with_almost_no_damping_creeps_with_finite_numbers() -> None:
    transformer, fluid = design_with_damping(1e-9)
    result = assess_points(transformer, fluid, low_flow_point(load_flow=np.array([26, 1e4]) / 60000))
    assert float(result.damping_ratio[0]) == pytest.approx(1e-9, rel=1e-6)
    assert [v.value for v in result.verdicts()] == ["creeps", "creeps"]
    for name in ("creep_index", "creep_threshold", "margin", "trough_ratio", "lowest_stable_speed",
                 "lowest_stable_flow"):
        assert np.all(np.isfinite(getattr(result, name))), name
    # Z0 ~ (4 pi zeta)^(-1/2) ~ 8921: even 10^4 L/min creeps
    assert float(result.creep_threshold[0]) == pytest.approx((4 * math.pi * 1e-9) ** -0.5, rel=1e-3)

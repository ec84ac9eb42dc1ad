"""Eq. 1, port displacements: a hand computation, the closing identity, and a discrete
piston-by-piston count of the swept volume."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydrocreep.model.geometry import displacement_scale, max_swash_angle, port_displacements

DEG = math.pi / 180.0


def test_prototype_displacements_by_hand() -> None:
    # k = 2 (pi d^2/4) N R tan(gamma) with d = 20 mm, N = 9, R = 35 mm, gamma = 15 deg;
    # tan(15 deg) = 2 - sqrt(3). With equal 120 deg ports and delta = 30 deg:
    # V_A = k sin 60 sin 30 = k sqrt(3)/4, V_B = -k sin 60 sin 90 = -k sqrt(3)/2,
    # V_T = k sin 60 sin 30 = k sqrt(3)/4.
    k = 2 * (math.pi * 0.02**2 / 4) * 9 * 0.035 * (2 - math.sqrt(3))
    assert k == pytest.approx(5.303259e-5, rel=1e-6)  # 1.9792034e-4 m^3 x 0.26794919, by calculator
    scale = displacement_scale(9, 0.020, 0.035, 15 * DEG)
    V_A, V_B, V_T = port_displacements(scale, 120 * DEG, 120 * DEG, 120 * DEG, 30 * DEG)
    # rel 1e-14: the two routes differ only in the rounding of a handful of operations
    assert scale == pytest.approx(k, rel=1e-14)
    assert pytest.approx(k * math.sqrt(3) / 4, rel=1e-14) == V_A
    assert pytest.approx(-k * math.sqrt(3) / 2, rel=1e-14) == V_B
    assert pytest.approx(k * math.sqrt(3) / 4, rel=1e-14) == V_T


def test_displacements_close_when_ports_fill_the_circle() -> None:
    rng = np.random.default_rng(1)
    alpha_A = rng.uniform(0.2, 2.8, 1000)
    alpha_B = rng.uniform(0.2, 2.8, 1000)
    alpha_T = 2 * math.pi - alpha_A - alpha_B
    keep = (alpha_T > 0.1) & (alpha_T < math.pi)
    delta = rng.uniform(0.01, 1.0, 1000) * max_swash_angle(alpha_T)
    V_A, V_B, V_T = port_displacements(1.0, alpha_A, alpha_B, alpha_T, delta)
    # |V| <= k = 1; the sum of three O(1) terms rounds to a few 1e-16
    assert np.max(np.abs((V_A + V_B + V_T)[keep])) < 1e-14


def test_displacements_leave_a_remainder_when_lands_separate_the_ports() -> None:
    # 100 + 100 + 100 deg: 60 deg of lands, so the ports do not account for the whole stroke
    V_A, V_B, V_T = port_displacements(1.0, 100 * DEG, 100 * DEG, 100 * DEG, 30 * DEG)
    assert abs(V_A + V_B + V_T) > 1e-3


def _swept_volumes_by_counting_pistons(
    pistons: int, diameter: float, radius: float, gamma: float,
    alpha_A: float, alpha_B: float, alpha_T: float, delta: float, steps: int = 20000,
) -> dict[str, float]:
    """Turn the rotor one revolution in small steps and add up, per port, the volume each
    piston displaces while it faces that port. The piston's axial position is
    R tan(gamma) cos(phi - delta). Sectors, with increasing angle: A centred on 0, B centred on
    pi - alpha_T/2 and T on pi + alpha_B/2, so B and T meet and any lands lie beside A. This is
    the layout Eq. 1 describes (with no lands: A, B, T edge to edge)."""
    area = math.pi * diameter**2 / 4
    edges = {"A": (-alpha_A / 2, alpha_A / 2),
             "B": (math.pi - alpha_T / 2 - alpha_B / 2, math.pi - alpha_T / 2 + alpha_B / 2),
             "T": (math.pi + alpha_B / 2 - alpha_T / 2, math.pi + alpha_B / 2 + alpha_T / 2)}
    volumes = dict.fromkeys(edges, 0.0)
    phi = np.linspace(0.0, 2 * math.pi, steps + 1)
    for i in range(pistons):
        angle = phi + 2 * math.pi * i / pistons
        x = radius * math.tan(gamma) * np.cos(angle - delta)
        middle = np.mod(0.5 * (angle[1:] + angle[:-1]) + alpha_A / 2, 2 * math.pi) - alpha_A / 2
        dx = np.diff(x)
        for port, (start, end) in edges.items():
            facing = (middle >= start) & (middle < end)
            volumes[port] += area * float(np.sum(dx[facing]))
    return volumes


@pytest.mark.parametrize(
    "alpha_A, alpha_B, alpha_T, delta",
    [(120, 120, 120, 30), (100, 140, 120, 40), (90, 150, 110, 75), (130, 110, 100, 20)],
)
def test_displacements_match_a_piston_by_piston_count(alpha_A: float, alpha_B: float, alpha_T: float, delta: float) -> None:
    counted = _swept_volumes_by_counting_pistons(
        9, 0.02, 0.035, 15 * DEG, alpha_A * DEG, alpha_B * DEG, alpha_T * DEG, delta * DEG
    )
    scale = displacement_scale(9, 0.02, 0.035, 15 * DEG)
    V_A, V_B, V_T = port_displacements(scale, alpha_A * DEG, alpha_B * DEG, alpha_T * DEG, delta * DEG)
    # Counting steps of 2 pi / 20000 misplaces at most one step's stroke per sector edge:
    # relative error ~ (2 pi / 20000) / sin(alpha/2) ~ 5e-4.
    for port, value in zip("ABT", (V_A, V_B, V_T)):
        assert abs(counted[port]) == pytest.approx(abs(float(value)), rel=2e-3, abs=1e-3 * float(scale))


def test_port_B_displacement_vanishes_at_the_swash_limit() -> None:
    limit = max_swash_angle(120 * DEG)
    assert limit == pytest.approx(120 * DEG, rel=1e-15)
    _, V_B, _ = port_displacements(1.0, 120 * DEG, 120 * DEG, 120 * DEG, limit)
    assert abs(V_B) < 1e-15

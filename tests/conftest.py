"""Shared fixtures: the prototype design in SI, entered by hand (not through the spec loader)."""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest
from hypothesis import settings

# Hypothesis: CI runs a fixed, derandomized set of examples, so that a run can be repeated
# exactly; a developer's run explores new examples each time (HYPOTHESIS_PROFILE=explore or
# =deep to choose).
settings.register_profile("ci", max_examples=150, derandomize=True, print_blob=True)
settings.register_profile("explore", max_examples=150)
settings.register_profile("deep", max_examples=2_000)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "explore"))

from hydrocreep.design import Fluid, OperatingConditions, Transformer

REPO = Path(__file__).resolve().parent.parent
CONFIGS = REPO / "configs"

DEG = math.pi / 180.0


def prototype_transformer(**changes: object) -> Transformer:
    """configs/prototype.yaml in SI; keyword arguments replace fields."""
    values: dict[str, object] = dict(
        piston_count=9,
        piston_diameter=0.020,
        pitch_radius=0.035,
        swash_inclination=15 * DEG,
        wrap_angle_A=120 * DEG,
        wrap_angle_B=120 * DEG,
        wrap_angle_T=120 * DEG,
        rotor_inertia=0.01,
        fluid_volume=1e-3,
        static_friction_torque=30.1,
        viscous_loss=2.35e4,
        mechanical_loss=0.0537,
        leakage_coefficient=4.26e-9,
        coulomb_friction_torque=2.0,
    )
    values.update(changes)
    return Transformer(**values)  # type: ignore[arg-type]


def prototype_fluid(**changes: object) -> Fluid:
    values: dict[str, object] = dict(viscosity=0.04, compressibility=1.0 / 1.7e9)
    values.update(changes)
    return Fluid(**values)  # type: ignore[arg-type]


def low_flow_point(**changes: object) -> OperatingConditions:
    """The prototype's 26 L/min point: delta = 30 deg, P_A = 10 MPa."""
    values: dict[str, object] = dict(swash_angle=30 * DEG, supply_pressure=10e6, load_flow=26.0 / 60000.0)
    values.update(changes)
    return OperatingConditions(**values)  # type: ignore[arg-type]


@pytest.fixture
def transformer() -> Transformer:
    return prototype_transformer()


@pytest.fixture
def fluid() -> Fluid:
    return prototype_fluid()

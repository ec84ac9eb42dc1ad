"""The numerical engine's right-hand sides on their own (hydrocreep.engines.numerical.NumericalModel),
against Eq. 10 and 12 written out in tests/reference_machine.py."""

from __future__ import annotations

import math

import pytest

from hydrocreep.engines.exact import SlideSystem
from hydrocreep.engines.numerical import NumericalModel
from reference_machine import Machine

TWO_PI = 2.0 * math.pi


@pytest.mark.parametrize(("omega", "P_B"), [(0.0, 3e6), (12.0, 4.5e6), (40.0, 0.5e6)])
def test_the_averaged_slide_rates_are_eq_10_and_12(omega: float, P_B: float) -> None:
    machine = Machine()
    model = NumericalModel(SlideSystem.from_design(*machine.inputs()))
    rates = model.slide_rates(1.234, omega, P_B, 0.0)
    acceleration, pressure_rate = machine.rates(omega, P_B, machine.Q_B)
    assert rates[0] == omega
    # the same sums in another order: rounding only, bounded at 1e-12 of the largest term (the
    # supply's torque over J, ~4e3 rad/s^2; the demand over beta V0, ~7e8 Pa/s)
    assert rates[1] == pytest.approx(acceleration, rel=0, abs=1e-9)
    assert rates[2] == pytest.approx(pressure_rate, rel=0, abs=1e-3)


def test_the_breakaway_margin_is_zero_at_the_start_state() -> None:
    """Eq. 14 with the impulse: at the start pressure the rotor is just at breakaway."""
    machine = Machine()
    model = NumericalModel(SlideSystem.from_design(*machine.inputs()))
    a, _ = machine.displacements
    torque_scale = machine.P_A * a / TWO_PI
    assert model.breakaway_margin(0.0, machine.start_pressure) == pytest.approx(0.0, abs=1e-12 * torque_scale)
    assert model.breakaway_margin(0.0, 1.01 * machine.start_pressure) < 0.0

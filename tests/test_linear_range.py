"""Where the closed form is the exact engine's answer (hydrocreep.model.linear_range,
docs/derivations.md section 20): there the nonlinear judgement takes k* = Z/Z0 without a
simulation. Checked against the engine's own bisection of the same points (simulated: the
engine itself is checked against an independent integration in tests/test_exact_batch.py and
tests/test_creep_boundary.py): the bisection reports the largest factor it knows not to stop,
below the true boundary by less than MARGIN_RTOL = 1e-4 of it, so Z/Z0 must lie in
[k_bisected, k_bisected (1 + 1e-4)]; verdicts and what limits the margin must be the same.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_exact_batch import random_designs

from hydrocreep.engines.exact_batch import SlideSystems, cavitation_codes, lowest_speeds_of
from hydrocreep.engines.fidelity import MARGIN_RTOL, _start_up_judgements, nonlinear_judgements
from hydrocreep.engines.searches import run_alone
from hydrocreep.model.assessment import Verdict, assess_points
from hydrocreep.model.linear_range import closed_form_is_exact, scaled_startup_min_load_pressure
from reference_machine import Machine


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
def test_the_closed_form_is_the_engines_bisected_margin(cavitation: str) -> None:
    inputs = random_designs(400, seed=21)
    assessment = assess_points(*inputs)
    exact = closed_form_is_exact(*inputs, assessment, np.zeros(400, dtype=bool))
    rows = np.nonzero(exact)[0]
    assert rows.size >= 80
    systems = SlideSystems.from_design(*inputs, 400).take(rows)
    simulated = run_alone(_start_up_judgements(systems, cavitation_codes(cavitation, rows.size), True,
                                               [None] * rows.size), lowest_speeds_of)
    judged = nonlinear_judgements(*inputs, list(assessment.verdicts()), cavitation)
    for k, engine in zip(rows.tolist(), simulated):
        closed = float(assessment.margin[k])
        assert engine.limited_by == "creep" == judged[k].limited_by
        assert engine.margin <= closed <= engine.margin * (1.0 + MARGIN_RTOL)
        assert judged[k].margin == closed and judged[k].verdict is engine.verdict


def test_a_start_up_that_cavitates_is_simulated() -> None:
    """The prototype at 26 L/min: the closed-form start-up takes P_B to -3.9 MPa, so its margin
    is the engine's (0.806), not Z/Z0 (0.838)."""
    inputs = Machine().inputs()
    assessment = assess_points(*inputs)
    assert float(assessment.startup_min_load_pressure) < 0
    assert not closed_form_is_exact(*inputs, assessment, np.zeros((), dtype=bool))
    assert closed_form_is_exact(*inputs, assessment, np.ones((), dtype=bool))   # cavitation ignored
    judged = nonlinear_judgements(*inputs, [Verdict.CREEPS], "cavity")[0]
    assert judged.margin == pytest.approx(0.806, abs=0.001)


def test_the_lowest_pressure_follows_the_impulse() -> None:
    """At factor 1 the scaled start-up is the assessment's own; a larger impulse starts lower
    (Eq. 12 at rest) and dips deeper."""
    inputs = Machine(Q_B=10 / 60000).inputs()
    a = assess_points(*inputs)
    one = scaled_startup_min_load_pressure(*inputs, a, np.array(1.0))
    assert float(one) == float(a.startup_min_load_pressure)
    assert float(scaled_startup_min_load_pressure(*inputs, a, np.array(1.1))) < float(one)

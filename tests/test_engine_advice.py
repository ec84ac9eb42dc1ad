"""Advice at nonlinear fidelity (hydrocreep.gate.engine_advice): each suggestion is the exact
engine's own crossing of the gate, located to VALUE_RTOL = 1e-4 on the passing side.

Checked on the engine's gate decision (one start-up with the impulse scaled by the gate, itself
checked against an independent integration in tests/test_exact_batch.py): the suggested value
passes, and the value 2e-4 of it back towards the present value fails, so the suggestion is the
least change to 2e-4; and on a known step function for the search alone.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO, STARTING_PROTOTYPE
from hydrocreep.engines.fidelity import nonlinear_passes
from hydrocreep.engines.searches import advance_together
from hydrocreep.gate.engine_advice import VALUE_RTOL, crossing_search
from hydrocreep.gate.judge import judge_specs
from hydrocreep.model.modes import Fidelity
from hydrocreep.model.parameters import SWEEPABLE, with_values
from hydrocreep.specfile.loader import load_spec


@pytest.mark.parametrize(("present", "suggested", "crossing"), [(30.0, 25.0, 22.6), (30.0, 20.0, 22.6), (1.0, 1.5, 1.9)])
def test_the_search_finds_the_crossing_from_either_side(present: float, suggested: float, crossing: float) -> None:
    fails_below = crossing > present

    def fails(_: np.ndarray, values: np.ndarray) -> np.ndarray:
        return values < crossing if fails_below else values > crossing

    found = advance_together([crossing_search(present, suggested, 0.0, 100.0)], fails)[0]
    assert found is not None
    assert abs(found - crossing) <= VALUE_RTOL * abs(found) and not fails(np.array([0]), np.array([found]))[0]


def test_a_crossing_outside_the_limits_is_none() -> None:
    found = advance_together([crossing_search(30.0, 25.0, 24.0, 100.0)], lambda _, v: v > 22.6)[0]
    assert found is None


def test_the_prototypes_advice_is_the_engines_crossing(tmp_path) -> None:
    spec = tmp_path / "prototype.yaml"
    spec.write_text(STARTING_PROTOTYPE)   # its low-flow point fails on its margin alone
    loaded = load_spec(str(spec))
    design = judge_specs([loaded], fidelity=Fidelity.NONLINEAR)[0]
    linear = judge_specs([loaded], fidelity=Fidelity.LINEAR)[0]
    suggestions = [s for s in design.advice_of(0) if s.reaches_gate]   # the others say the best margin a change gives
    assert len(suggestions) >= 3
    assert {s.parameter for s in suggestions} <= {s.parameter for s in linear.advice_of(0) if s.reaches_gate}
    point = loaded.spec.point_inputs(0)
    for suggestion in suggestions:
        assert suggestion.confirmed
        quantity = SWEEPABLE[suggestion.parameter]
        present = float(quantity.value_in(point))
        back = suggestion.value - math.copysign(2 * VALUE_RTOL * abs(suggestion.value), suggestion.value - present)
        assert nonlinear_passes(*with_values(point, [(quantity, suggestion.value)]), design.min_margin)
        assert not nonlinear_passes(*with_values(point, [(quantity, back)]), design.min_margin)
        # the cavity deepens the trough: the engine asks for more change than the closed form
        closed = next(s for s in linear.advice_of(0) if s.parameter == suggestion.parameter)
        assert abs(suggestion.relative_change) > abs(closed.relative_change)
        assert math.copysign(1, suggestion.relative_change) == math.copysign(1, closed.relative_change)


def test_a_passing_points_advice_is_where_the_engine_loses_its_margin(tmp_path) -> None:
    """On a point that passes, each suggestion is where its margin would be lost (``to keep the
    margin``): the engine passes the point a relative 2 VALUE_RTOL on the present's side of the
    value and fails it as far beyond. The rated point of the prototype with eleven pistons (which
    starts at every rotor angle, so it passes the gate) with --advise: its search used to start
    from the present as if it failed, and named values a few 1e-5 from it (the leakage
    coefficient 'kept above' -0.0055 %), where the engine keeps the margin to -40 %."""
    spec = tmp_path / "prototype.yaml"
    spec.write_text(STARTING_PROTOTYPE)
    loaded = load_spec(str(spec))
    design = judge_specs([loaded], fidelity=Fidelity.NONLINEAR, advise=True)[0]
    suggestions = [s for s in design.advice_of(1) if s.reaches_gate]
    assert len(suggestions) >= 5 and design.passed[1]
    point = loaded.spec.point_inputs(1)
    assert nonlinear_passes(*point, design.min_margin)
    for suggestion in suggestions:
        quantity = SWEEPABLE[suggestion.parameter]
        present = float(quantity.value_in(point))
        step = math.copysign(2 * VALUE_RTOL * abs(suggestion.value), suggestion.value - present)
        assert abs(suggestion.relative_change) > 0.05, suggestion
        assert nonlinear_passes(*with_values(point, [(quantity, suggestion.value - step)]), design.min_margin), suggestion
        assert not nonlinear_passes(*with_values(point, [(quantity, suggestion.value + step)]), design.min_margin), suggestion


def test_the_default_judge_prints_the_engines_advice() -> None:
    run = subprocess.run([sys.executable, "-m", "hydrocreep", "judge", str(REPO / "configs" / "prototype.yaml")],
                         capture_output=True, text=True, check=False, env={"COLUMNS": "200", "PATH": ""})
    assert run.returncode == 1
    assert "to pass, low-flow: lower transformer.static_friction_torque to" in run.stdout
    assert "confirmed at the gating fidelity" in run.stdout


@pytest.mark.slow
def test_judges_default_verdict_is_simulates_at_every_shipped_point() -> None:
    """The default judgement is the exact engine's start-up, as `simulate` runs it (cavity load,
    or the throttle's own law): the same verdict at every point of configs/, and simulate's
    `judge_verdict` is that verdict."""
    from hydrocreep.gate.judge import judge_paths
    from hydrocreep.studies.simulate import run_simulation

    report = judge_paths([str(REPO / "configs")])
    checked = 0
    for design in report.designs:
        for index, point in enumerate(design.loaded.spec.operating_points):
            verdict = design.verdict_of(index)
            if verdict.value not in ("stable", "creeps"):
                continue
            run = run_simulation(design.loaded, point=point.name)
            assert run.summary.verdict == verdict, (design.loaded.path, point.name)
            assert run.summary.judge_verdict == verdict and run.summary.agrees_with_judge
            checked += 1
    assert checked >= 10

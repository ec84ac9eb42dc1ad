"""The discrete-piston judgement's work is bounded per point (engines/fidelity.py, PISTON_STEPS):
every simulation of a point's judgement spends from one budget of integrator steps and solves,
a point that needs more is refused at its line, and a suggestion of advice is checked with the
least work (piston_passes) and decided as the full judgement decides it.

The designs are small and light, near the creep boundary: 8 pistons, a rotor of 0.002 kg*m^2,
0.4 L of oil (zeta about 0.012), the kind of design whose judgement once ran for 26 minutes
and grew to 7 GB before it was stopped."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import hydrocreep.engines.fidelity as fidelity
import hydrocreep.engines.numerical as numerical
from conftest import CONFIGS, DEG, low_flow_point, prototype_fluid, prototype_transformer
from hydrocreep.cli.app import app
from hydrocreep.engines.dop853 import TOO_MANY_STEPS, solve
from hydrocreep.engines.exact import SlideSystem
from hydrocreep.errors import LimitError
from hydrocreep.gate.judge import judge_paths
from hydrocreep.model.assessment import Verdict, assess_points


def small_design(**changes: object) -> tuple[object, object, object]:
    conditions = {k: changes.pop(k) for k in ("swash_angle", "supply_pressure", "load_flow") if k in changes}
    transformer = prototype_transformer(piston_count=8, rotor_inertia=0.002, fluid_volume=4e-4, **changes)
    return transformer, prototype_fluid(), low_flow_point(**conditions)


def near_boundary_designs(count: int, seed: int) -> list[tuple[object, object, object]]:
    """Small light designs whose load flow lies from 10 % below the lowest stable flow to 4 times it
    (Eq. 36), so that the margin is near 1 and the worst-angle search and the margin's bisection
    both have work to do; drawn with a fixed seed."""
    rng = np.random.default_rng(seed)
    found: list[tuple[object, object, object]] = []
    while len(found) < count:
        changes = {"swash_angle": float(rng.uniform(25, 60)) * DEG, "supply_pressure": float(rng.uniform(9e6, 16e6)),
                   "leakage_coefficient": float(np.exp(rng.uniform(math.log(2e-9), math.log(8e-9))))}
        judged = assess_points(*small_design(**changes, load_flow=26 / 60000))
        boundary = float(judged.lowest_stable_flow)
        if not (math.isfinite(boundary) and boundary > 0):
            continue
        design = small_design(**changes, load_flow=boundary * float(rng.uniform(0.9, 4.0)))
        if assess_points(*design).verdict() in fidelity.STARTING:
            found.append(design)
    return found


class Spent:
    """Records the budget of every piston judgement, to read what each spent."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        self.budgets: list[numerical.WorkBudget] = []
        made = fidelity._budget

        def recorded() -> numerical.WorkBudget:
            budget: numerical.WorkBudget = made()
            self.budgets.append(budget)
            return budget

        monkeypatch.setattr(fidelity, "_budget", recorded)


@pytest.mark.parametrize("count, seed", [(3, 34), pytest.param(12, 35, marks=pytest.mark.slow)])
def test_small_light_designs_near_the_boundary_are_judged_within_the_bound(
        count: int, seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    spent = Spent(monkeypatch)
    decided = set()
    for design in near_boundary_designs(count, seed):
        before = len(spent.budgets)
        judged = fidelity.piston_judgement(*design, gate=1.1)
        for budget in spent.budgets[before:]:
            assert budget.used_steps <= fidelity.PISTON_STEPS and budget.used_solves <= fidelity.PISTON_SOLVES
        if judged.refused:
            assert "more than 200,000 integrator steps" in judged.refused
            continue
        # a suggestion's check decides as the full judgement does, and spends no more
        passes = fidelity.piston_passes(*design, gate=1.1)
        assert passes == (judged.verdict is Verdict.STABLE and judged.margin >= 1.1)
        decided.add(passes)
        assert sum(b.used_steps for b in spent.budgets[before + 1:]) <= spent.budgets[before].used_steps
    assert decided == {True, False}   # designs that pass the gate and designs that do not


def test_a_suggestion_that_cannot_start_everywhere_is_not_simulated(monkeypatch: pytest.MonkeyPatch) -> None:
    # the 8-piston design cannot break away at 47 % of its angles (judge's 'cannot start'): that
    # alone, from the displacements, decides that it is not stable
    spent = Spent(monkeypatch)
    design = small_design(load_flow=48 / 60000)
    assert fidelity.no_breakaway_angles(*design)[1] > 0
    assert fidelity.piston_passes(*design, gate=1.1) is False
    assert spent.budgets == []   # no simulation at all


def test_a_solve_stops_at_its_most_steps() -> None:
    solution = solve(lambda t, y: [y[0]], 0.0, [1.0], 10.0, rtol=1e-12, atol=1e-12, max_step=1e-3, max_steps=50)
    assert solution.status == -1 and solution.message == TOO_MANY_STEPS and len(solution.times) == 51


def test_a_simulation_beyond_its_budget_is_refused() -> None:
    system = SlideSystem.from_design(*small_design(load_flow=40 / 60000))
    layout = numerical.piston_layout(small_design()[0], 30 * DEG)
    budget = numerical.WorkBudget(steps=30, solves=1_000, what="this check")
    with pytest.raises(LimitError, match="this check needs more than 30 integrator steps"):
        numerical.simulate_numerically(system, 0.1, layout=layout, cavitation="cavity", budget=budget)
    assert budget.used_steps <= 31   # it stopped where the budget ran out, not at the end of the run


def small_spec(tmp_path: Path) -> Path:
    text = (CONFIGS / "prototype.yaml").read_text(encoding="utf-8")
    for old, new in (("pistons: 9", "pistons: 8"), ("rotor_inertia: 0.01 kg*m^2", "rotor_inertia: 0.002 kg*m^2"),
                     ("fluid_volume: 1 L", "fluid_volume: 0.4 L"), ("load_flow: 26 L/min", "load_flow: 43 L/min"),
                     ("load_flow: 40 L/min", "load_flow: 45 L/min")):
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "small.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_point_beyond_the_bound_is_refused_at_its_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = small_spec(tmp_path)
    monkeypatch.setattr(fidelity, "PISTON_STEPS", 40)   # less than one start-up needs
    report = judge_paths([path], fidelity="piston")
    lines = [k + 1 for k, text in enumerate(path.read_text(encoding="utf-8").splitlines()) if "{name: " in text]
    assert report.designs == []
    assert [(p.file, p.line, p.field) for p in report.problems] == [
        (str(path), lines[0], "operating_points[0]"), (str(path), lines[1], "operating_points[1]")]
    assert all("more than 40 integrator steps" in p.message for p in report.problems)
    result = CliRunner().invoke(app, ["judge", str(path), "--fidelity", "piston"])
    assert result.exit_code == 2 and f"small.yaml:{lines[0]}" in result.output

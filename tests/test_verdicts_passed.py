"""Which points pass on their verdict and margins (hydrocreep.gate.rules.verdicts_passed, the
points the advice leaves out when it advises the failing ones), all of a design at once, against
the rule written out here point by point from the judgement's own accessors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from conftest import CONFIGS
from hydrocreep.gate.judge import judge_specs
from hydrocreep.gate.rules import verdict_passed, verdicts_passed
from hydrocreep.model.assessment import Verdict
from hydrocreep.specfile.loader import load_spec


def _by_hand(design, index: int) -> bool:
    """Passed the gate, or failed only another gate (creep probability, step-down, cannot-start)
    while stable with the gating fidelity's creep margin (one limited by breakaway meets it) and
    breakaway margin (NaN, without a start-up, meets it) at their gates."""
    if bool(design.passed[index]):
        return True
    if design.probability_passed(index) and design.step_down_passed(index) and design.starts_everywhere(index):
        return False
    creep_ok = design.limited_by(index) == "breakaway" or design.margin_of(index) >= design.min_margin
    breakaway_ok = not design.breakaway_margin_of(index) < design.min_breakaway_margin
    return design.verdict_of(index) is Verdict.STABLE and creep_ok and breakaway_ok


def _varied(tmp_path: Path) -> Path:
    """The prototype at 60 points over swash angle, supply pressure and load flow (creeping,
    stable, starting or not), its breakaway margin gated at 1.2 and a step-down gate."""
    rng = np.random.default_rng(37)
    head = (CONFIGS / "prototype.yaml").read_text(encoding="utf-8").split("operating_points:")[0]
    head = head.replace("  min_margin: 1.1 ", "  min_step_down: 0.3\n  min_breakaway_margin: 1.2\n  min_margin: 1.1 ")
    points = "".join(f"  - {{name: p{k}, swash_angle: {rng.uniform(15, 60):.3f} deg, supply_pressure: "
                     f"{rng.uniform(6, 25):.3f} MPa, load_flow: {rng.uniform(5, 60):.3f} L/min}}\n" for k in range(60))
    path = tmp_path / "varied.yaml"
    path.write_text(head + "operating_points:\n" + points, encoding="utf-8")
    return path


@pytest.mark.parametrize("fidelity", ["linear", "nonlinear"])
def test_every_points_verdict_passes_as_the_rule_says(tmp_path: Path, fidelity: str) -> None:
    paths = [*sorted(CONFIGS.glob("*.yaml")), _varied(tmp_path)]
    designs = judge_specs([load_spec(path) for path in paths], fidelity=fidelity, advise=None)
    outcomes = set()
    for design in designs:
        expected = [_by_hand(design, index) for index in range(len(design.passed))]
        assert verdicts_passed(design).tolist() == expected, design.loaded.path
        assert [verdict_passed(design, index) for index in range(len(expected))] == expected
        some = np.arange(len(expected))[::-2]   # a few points, in another order
        assert verdicts_passed(design, some).tolist() == [expected[k] for k in some.tolist()]
        outcomes |= {(bool(design.passed[k]), e) for k, e in enumerate(expected)}
    # every case met: passed; failed on verdict or margins; failed only another gate
    assert outcomes == {(True, True), (False, False), (False, True)}

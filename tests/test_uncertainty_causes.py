"""Why the units of a study that do not creep fail, each cause counted on its own and said as it is
(red team: units whose friction data contradict each other were blamed on the pistons)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from hydrocreep.studies.uncertainty import uncertainty, wilson_interval

runner = CliRunner()
SCHEMA = json.loads((CONFIGS.parent / "hydrocreep" / "schemas" / "output.schema.json").read_text())
#: what the old sentence said of every unit that does not creep but fails
PISTONS_BLAMED = "pistons cannot break the rotor away"


def toleranced(tmp_path: Path, name: str, transformer: str, tolerances: str) -> Path:
    """The prototype (configs/prototype.yaml, copied beside it) with ``transformer`` fields and
    ``tolerances`` (YAML lines, indented by two), as a spec file."""
    (tmp_path / "prototype.yaml").write_text((CONFIGS / "prototype.yaml").read_text())
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"extends: prototype.yaml\nname: {name}\ntransformer:\n{transformer}\ntolerances:\n{tolerances}\n")
    return path


def study_outputs(path: Path, *options: str) -> tuple[dict[str, Any], str]:
    """The study's JSON document (validated against the shipped schema) and its text, one line."""
    result = runner.invoke(app, ["uncertainty", str(path), *options, "-f", "json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    jsonschema.validate(document, SCHEMA)
    text = runner.invoke(app, ["uncertainty", str(path), *options], env={"COLUMNS": "160"})
    assert text.exit_code == 0, text.output
    return document, " ".join(text.stdout.split())


def test_contradicting_friction_data_are_counted_as_such_not_blamed_on_the_pistons(tmp_path: Path) -> None:
    """T_s = 2.5 N*m and T_c uniform on 2 +- 1 N*m: a unit's friction data contradict each other
    (T_c >= T_s, verdict invalid-friction) with the law's own probability P(T_c >= 2.5) =
    (3 - 2.5)/2 = 0.25, and the Wilson 95 % interval of the count must hold it. No such unit is the
    pistons' fault: their least torque at rest, 12.95 N*m (tests/test_uncertainty.py,
    LEAST_TORQUE), is far above T_s - T_c <= 2.5 N*m, so no unit is counted as cannot-start, and
    the averaged supply torque, which breaks the prototype's 30.1 N*m away, breaks 2.5 N*m away
    too, so none as no-breakaway. The old sentence said of all of them that their pistons cannot
    break the rotor away at rest."""
    path = toleranced(tmp_path, "contradicting", "  static_friction_torque: 2.5 N*m",
                      "  transformer.coulomb_friction_torque: {distribution: uniform, half_width: 1 N*m}")
    study = uncertainty(path, samples=2000, seed=4, fidelity="linear")
    for point in study.points:
        low, high = wilson_interval(point.invalid_friction, point.samples)
        assert low <= 0.25 <= high, point.invalid_friction
        assert (point.no_breakaway, point.cannot_start) == (0, 0)
        assert point.not_starting == point.invalid_friction
    document, text = study_outputs(path, "--samples", "2000", "--seed", "4", "--fidelity", "linear")
    for entry, point in zip(document["points"], study.points):
        assert entry["not_starting_causes"] == {"invalid-friction": point.invalid_friction, "no-breakaway": 0,
                                                "cannot-start": 0}
        assert entry["verdict_counts"]["invalid-friction"] == point.invalid_friction == entry["not_starting"]
        assert (f"{point.point}: {point.invalid_friction:,} of 2,000 units ({100 * point.invalid_friction / 2000:.3g} %) "
                f"do not creep but fail: {point.invalid_friction:,} have friction data that contradict each other") in text
    assert PISTONS_BLAMED not in text and "cannot-start" not in text


@pytest.mark.parametrize("fidelity", ["linear", "nonlinear"])
def test_units_that_never_break_away_are_counted_as_such(tmp_path: Path, fidelity: str) -> None:
    """T_s uniform on 100 +- 5 N*m: above the torque of all nine pistons on the supply together,
    N (pi d^2/4)(2 R tan gamma) P_A / 2 pi = 9 (pi 0.02^2/4)(0.07 tan 15 deg) 10 MPa / 2 pi = 84.4 N*m
    at either point (10 MPa, 100 bar), so no unit ever breaks away: every one is no-breakaway, none
    cannot-start (a unit that cannot break away at all is not one that cannot at some angles), at
    the default fidelity too (the engine keeps a verdict with no start-up)."""
    assert 9 * np.pi * 0.02**2 / 4 * 0.07 * np.tan(np.radians(15)) * 10e6 / (2 * np.pi) == pytest.approx(84.4, abs=0.05)
    path = toleranced(tmp_path, "stuck", "  static_friction_torque: 100 N*m",
                      "  transformer.static_friction_torque: {distribution: uniform, half_width: 5 N*m}\n"
                      "  transformer.rotor_inertia: {distribution: normal, sigma: 5 %}")
    samples = 2000 if fidelity == "linear" else 200
    document, text = study_outputs(path, "--samples", str(samples), "--fidelity", fidelity)
    for entry in document["points"]:
        assert entry["not_starting"] == samples
        assert entry["not_starting_causes"] == {"invalid-friction": 0, "no-breakaway": samples, "cannot-start": 0}
        assert (f"{entry['point']}: {samples:,} of {samples:,} units (100 %) do not creep but fail: {samples:,} never "
                "break away, as the supply torque cannot overcome their static friction T_s (no-breakaway)") in text
        assert entry["lowest_stable_flow_samples"] == 0   # none has a start-up
        assert f"{entry['point']}: no unit has a lowest stable flow: none has a start-up the model can judge" in text
    assert PISTONS_BLAMED not in text and "at some rotor angles" not in text


def test_the_causes_add_up_and_each_is_said_with_its_own_count(tmp_path: Path) -> None:
    """T_s uniform on 20 +- 18 N*m and T_c uniform on 3 +- 2 N*m: units with T_c >= T_s, units
    that never break away (T_s above the averaged supply torque) and units that cannot start at
    some angles (T_s above the pistons' least torque at rest, 12.95 N*m) all occur in 2,000 draws:
    the three counts add up to the total the gate counts, the invalid-friction and no-breakaway
    ones are those of the verdicts (at linear fidelity no verdict is the pistons'), and the
    sentence says each with its count."""
    path = toleranced(tmp_path, "mixed", "  static_friction_torque: 20 N*m\n  coulomb_friction_torque: 3 N*m",
                      "  transformer.static_friction_torque: {distribution: uniform, half_width: 18 N*m}\n"
                      "  transformer.coulomb_friction_torque: {distribution: uniform, half_width: 2 N*m}")
    document, text = study_outputs(path, "--samples", "2000", "--fidelity", "linear")
    for entry in document["points"]:
        causes = entry["not_starting_causes"]
        assert all(count > 0 for count in causes.values()), causes
        assert sum(causes.values()) == entry["not_starting"]
        assert causes["invalid-friction"] == entry["verdict_counts"]["invalid-friction"]
        assert causes["no-breakaway"] == entry["verdict_counts"]["no-breakaway"]
        said = (f"{entry['point']}: {entry['not_starting']:,} of 2,000 units",
                f"{causes['cannot-start']:,} cannot start at some rotor angles",
                f"{causes['no-breakaway']:,} never break away",
                f"{causes['invalid-friction']:,} have friction data that contradict each other")
        assert all(part in text for part in said), said


def test_the_pistons_no_breakaway_at_some_angles_counts_as_cannot_start(monkeypatch: pytest.MonkeyPatch) -> None:
    """At ``piston`` fidelity the discrete pistons' verdict of a unit that breaks away at some
    angles but not at others is no-breakaway (hydrocreep.engines.fidelity.piston_judgement); the
    closed form breaks every unit of the prototype's tolerances away (its verdicts creeps or
    stable, checked here), so such a unit cannot start at some angles, not at all. The pistons'
    verdicts are replaced by no-breakaway for every draw (the discrete-piston integration costs
    a second a draw, and the prototype's units all creep at their worst angle)."""
    from hydrocreep.model.assessment import VERDICTS, Verdict
    from hydrocreep.studies import uncertainty as module

    spec = CONFIGS / "prototype-tolerances.yaml"
    linear = uncertainty(spec, samples=50, fidelity="linear")
    assert all(set(p.verdict_counts) <= {Verdict.CREEPS, Verdict.STABLE} for p in linear.points)
    monkeypatch.setattr(module, "_higher_fidelity", lambda spec, inputs, judged, fidelity: np.full(
        np.size(judged.verdict_code), VERDICTS.index(Verdict.NO_BREAKAWAY), dtype=np.int64))
    for point in uncertainty(spec, samples=50, fidelity="piston").points:
        assert point.verdict_counts == {Verdict.NO_BREAKAWAY: 50}
        assert (point.invalid_friction, point.no_breakaway, point.cannot_start) == (0, 0, 50)


def test_judges_probability_finding_says_the_causes_too(tmp_path: Path) -> None:
    """judge's creep-probability finding counts the units that do not creep but fail as the study
    does, and names their cause: here (T_s = 2.5 N*m, T_c uniform on 2 +- 1 N*m, as above) all are
    invalid-friction, about a quarter of the 2,000 units of the gate, so the gate fails; it had said
    they cannot start at some rotor angles, or at all."""
    path = toleranced(tmp_path, "gated", "  static_friction_torque: 2.5 N*m",
                      "  transformer.coulomb_friction_torque: {distribution: uniform, half_width: 1 N*m}")
    path.write_text(path.read_text() + "gate:\n  max_creep_probability: 0.05\n  samples: 2000\n")
    study = uncertainty(path, samples=2000, fidelity="linear")
    result = runner.invoke(app, ["judge", str(path), "--fidelity", "linear"], env={"COLUMNS": "160"})
    assert result.exit_code == 1, result.output
    text = " ".join(result.stdout.split())
    for point in study.points:
        count = point.invalid_friction
        assert 0 < count == point.not_starting
        assert (f"and {count:,} units that do not creep fail ({count:,} have friction data that contradict each "
                "other, T_c >= T_s)") in text
    assert "cannot start (at some rotor angles, or at all)" not in text

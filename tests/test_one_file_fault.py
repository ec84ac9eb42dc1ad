"""One broken spec is that spec's problem: the other files of the run are judged and reported in
every format; and the faults that broke one (a subnormal swash angle in the advice search, a
small throttle on the piston model) are fixed where they arose."""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from lxml import etree
from typer.testing import CliRunner

from conftest import CONFIGS, validate_sarif
from hydrocreep.cli.app import app

runner = CliRunner()
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()
LIGHT = (CONFIGS / "light-rotor.yaml").read_text()
FORMATS = ["text", "json", "csv", "github", "junit", "sarif", "gitlab", "markdown"]


def output_validator() -> jsonschema.Draft202012Validator:
    from hydrocreep.report.envelope import output_schema

    return jsonschema.Draft202012Validator(output_schema(),
                                           format_checker=jsonschema.Draft202012Validator.FORMAT_CHECKER)


def check_consumer(output_format: str, text: str, junit_xsd: Path) -> None:
    """The report as its real consumer reads it: JSON against the shipped schema, SARIF against
    the official one, JUnit against junit-10.xsd."""
    if output_format == "json":
        output_validator().validate(json.loads(text))
    elif output_format == "sarif":
        validate_sarif(text)
    elif output_format == "junit":
        etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(etree.fromstring(text.encode()))
    elif output_format == "gitlab":
        assert isinstance(json.loads(text), list)


@pytest.fixture
def subnormal(tmp_path: Path) -> Path:
    """A folder: the prototype, and the light rotor with every swash angle at 1e-320 deg (a
    subnormal number of radians: no value a hundredth of it is positive)."""
    folder = tmp_path / "designs"
    folder.mkdir()
    (folder / "prototype.yaml").write_text(PROTOTYPE)
    (folder / "tiny.yaml").write_text(LIGHT.replace("swash_angle: 30 deg", "swash_angle: 1e-320 deg"))
    return folder


@pytest.mark.parametrize("output_format", FORMATS)
def test_a_subnormal_swash_angle_is_judged_and_the_run_reported(subnormal: Path, output_format: str,
                                                                junit_xsd: Path) -> None:
    report = subnormal.parent / "report.out"
    result = runner.invoke(app, ["judge", str(subnormal), "-f", output_format, "-o", str(report)])
    assert "internal error" not in result.output
    assert result.exit_code == 1, result.output  # both specs are valid; points fail the gate
    text = report.read_text()
    assert "low-flow" in text and "test-26" in text  # the points of both files
    check_consumer(output_format, text, junit_xsd)


def test_advice_searches_only_inside_the_valid_interval() -> None:
    from hydrocreep.studies.advice import field_limits

    low, high = field_limits("swash_angle", math.radians(120))
    # 0 < delta < pi - alpha_T/2 (Eq. 1): both ends are excluded, and 0 * (1 + 1e-9) is 0
    assert 0.0 < float(low) < 1e-300 and float(high) < math.pi - math.radians(60)


@pytest.fixture
def faulty(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A folder: the prototype and the light rotor, and a third spec (rotor_inertia 0.0123)
    whose advice search fails as a fault of hydrocreep would."""
    import hydrocreep.studies.advice as advice

    found = advice.advise_points

    def failing(transformer, *arguments, **named):  # type: ignore[no-untyped-def]
        if np.any(np.asarray(transformer.rotor_inertia) == 0.0123):
            raise RuntimeError("a fault on this spec")
        return found(transformer, *arguments, **named)

    monkeypatch.setattr(advice, "advise_points", failing)
    folder = tmp_path / "designs"
    folder.mkdir()
    (folder / "a-prototype.yaml").write_text(PROTOTYPE)
    (folder / "b-broken.yaml").write_text(PROTOTYPE.replace("rotor_inertia: 0.01 kg*m^2", "rotor_inertia: 0.0123 kg*m^2"))
    (folder / "c-light.yaml").write_text(LIGHT)
    return folder


@pytest.mark.parametrize("output_format", FORMATS)
def test_a_fault_on_one_spec_is_that_specs_problem(faulty: Path, output_format: str, junit_xsd: Path) -> None:
    report = faulty.parent / "report.out"
    result = runner.invoke(app, ["judge", str(faulty), "-f", output_format, "-o", str(report)])
    assert result.exit_code == 2, result.output
    assert "b-broken.yaml: internal error: RuntimeError: a fault on this spec" in result.stderr
    text = report.read_text()
    assert text, "the report of the other files is written"
    check_consumer(output_format, text, junit_xsd)
    if output_format == "json":
        document = json.loads(text)
        assert {point["file"].rsplit("/", 1)[-1] for point in document["points"]} == {"a-prototype.yaml",
                                                                                     "c-light.yaml"}
        assert [problem["file"].rsplit("/", 1)[-1] for problem in document["errors"]] == ["b-broken.yaml"]


def test_the_other_files_are_judged_as_they_are_alone(faulty: Path) -> None:
    # same inputs give the same outputs however batched: the files judged beside a broken one
    # are reported bit for bit as when judged without it
    together = json.loads(runner.invoke(app, ["judge", str(faulty), "-f", "json"]).stdout)
    (faulty / "b-broken.yaml").unlink()
    alone = json.loads(runner.invoke(app, ["judge", str(faulty), "-f", "json"]).stdout)
    assert together["points"] == alone["points"]


# -- the piston model on a small throttle ---------------------------------------------------

def test_the_piston_model_on_a_small_throttle_stalls_instead_of_failing(tmp_path: Path) -> None:
    """At 1.1 L/min/bar^0.5 the prototype's rotor stops once and its load pressure drains through
    the throttle, dP_B/dt = -(K sqrt(P_B) + c P_B) / (beta V0) (Eq. 10 at rest), at an angle
    where the pistons facing port A cannot break it away even at P_B = 0: it stays at rest.
    With u = sqrt(P_B), du/dt = -(K + c u) / (2 beta V0), so P_B reaches 0 at
    t_stop + (2 beta V0 / c) ln(1 + c sqrt(P_0) / K), which the stall must match."""
    spec = tmp_path / "throttle.yaml"
    spec.write_text(PROTOTYPE + "simulation:\n  load: {model: throttle, coefficient: 1.1 L/min/bar^0.5}\n")
    result = runner.invoke(app, ["simulate", str(spec), "--model", "piston", "-f", "json", "--trace"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    output_validator().validate(document)
    summary, trace = document["summary"], document["trace"]
    assert summary["steady_speed"] == 0.0 and summary["overshoot"] is None and summary["stops"] == 1
    assert any("throttle passes nothing" in warning for warning in summary["warnings"])
    pressure, state, time = np.array(trace["P_B"]), np.array(trace["state"]), np.array(trace["t"])
    assert pressure.min() >= 0.0  # the throttle's law holds only there; it was integrated below 0
    # the closed-form drain time from the stop (the first sample at rest), SI
    K = 1.1e-3 / 60 / math.sqrt(1e5)
    beta_V0 = 1e-3 / 1.7e9
    judged = json.loads(runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json"]).stdout)
    D_B = abs(judged["points"][0]["displacement_B"]) / (2 * math.pi)
    c = 4.26e-9 * D_B / 0.04  # the leakage per load pressure, C_s D_B / mu (Eq. 8)
    stop = int(np.argmax(state == "stick"))  # the first sample at rest, on the drain's own trajectory
    drained = time[stop] + 2 * beta_V0 / c * math.log1p(c * math.sqrt(pressure[stop]) / K)
    stall = float(summary["warnings"][0].split("at t = ")[1].split(" s")[0])
    # tolerance: the trace is the engine's solution interpolated linearly between its points, at
    # most a twentieth of a natural period (3.2 ms) apart at rest; P_B'' = 2 (K / (2 beta V0))^2
    # = 4.8e9 Pa/s^2 makes the sampled P_B off by up to P_B'' h^2 / 8 = 6e3 Pa, the drain time
    # by that over |dP_B/dt| = 2.4e8 Pa/s: 2.6e-5 s; the note's 6 digits add 5e-8 s
    assert stall == pytest.approx(drained, abs=5e-5)

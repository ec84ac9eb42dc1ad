"""Messages about bad input: where the mistake is (file, line, column, field), what it is, and
what was probably meant; the problem before any summary; exit 2, never a traceback."""

from __future__ import annotations

import functools
import json
import re
from pathlib import Path

import jsonschema
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, REPO
from hydrocreep.cli.app import app
from hydrocreep.specfile.loader import parse_spec
from hydrocreep.specfile.problems import SpecError

runner = CliRunner()
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()


def problems_of(text: str, file: str = "spec.yaml") -> list:
    with pytest.raises(SpecError) as caught:
        parse_spec(text, file)
    return caught.value.problems


def test_a_key_without_its_colon_is_reported_at_its_own_line_and_column() -> None:
    # the prototype's line 10 is "  pitch_radius: 35 mm ..."; without the colon the YAML scanner
    # notices only on line 11, but the mistake is on line 10, where the key starts (column 3)
    lines = PROTOTYPE.splitlines()
    assert lines[9].startswith("  pitch_radius: 35 mm")
    lines[9] = lines[9].replace("pitch_radius:", "pitch_radius")
    (problem,) = problems_of("\n".join(lines) + "\n")
    assert (problem.line, problem.column) == (10, 3)
    assert str(problem).startswith("spec.yaml:10:3: YAML syntax error: no ':' after the key 'pitch_radius 35 mm'")
    assert problem.source_line == lines[9]


def test_a_syntax_error_is_shown_with_its_line_and_a_caret(tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(PROTOTYPE.replace("  pitch_radius: 35 mm", "  pitch_radius 35 mm"))
    result = runner.invoke(app, ["judge", "--fidelity", "linear", str(spec)])
    assert result.exit_code == 2
    first, shown, caret = result.stderr.splitlines()[:3]
    assert first.startswith(f"{spec}:10:3: YAML syntax error")
    assert shown.startswith("   10 |   pitch_radius 35 mm")
    assert caret == "      |   ^"  # under the 'p' of column 3
    assert "Traceback" not in result.output


@pytest.mark.parametrize("name, text, where, what", [
    ("README.md", (REPO / "README.md").read_text(), None, "not a spec: the file is not YAML"),
    ("other.yaml", "a: 1\nb: [1, 2]\n", ":1:", "not a spec: none of its top-level keys (a, b) is a spec's"),
    ("list.yaml", "- 1\n- 2\n", ":1:", "not a spec: a spec is a YAML mapping of keys, but the file holds a list"),
])
def test_a_file_that_is_not_a_spec_is_called_so(tmp_path: Path, name: str, text: str, where: str | None,
                                                  what: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    result = runner.invoke(app, ["judge", "--fidelity", "linear", str(path)])
    assert result.exit_code == 2
    first = result.stderr.splitlines()[0]
    assert first.startswith(f"{path}{where or ':'}") and what in first, first
    assert "YAML syntax error" not in result.stderr and "missing required key" not in result.stderr


def test_a_yaml_spec_with_a_syntax_error_is_still_a_syntax_error() -> None:
    (problem,) = problems_of("name: [unclosed\n", "spec.yaml")
    assert problem.message.startswith("YAML syntax error")
    (problem,) = problems_of("name: [unclosed\n", "<stdin>")
    assert problem.message.startswith("YAML syntax error")


def test_the_problem_comes_before_any_summary(tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(PROTOTYPE.replace("10 MPa", "10 MPa x"))
    result = runner.invoke(app, ["judge", "--fidelity", "linear", str(spec)])
    assert result.exit_code == 2
    assert result.output.splitlines()[0].startswith(f"{spec}:28: operating_points[0].supply_pressure:")


@pytest.mark.parametrize("written, meant", [
    ("10 Mpa", "10 MPa"),      # the case of a prefix
    ("10 mpa", "10 MPa"),
    ("100 Bar", "100 bar"),
    ("10 MPA", "10 MPa"),
])
def test_a_misspelt_unit_gets_a_did_you_mean(written: str, meant: str) -> None:
    (problem,) = problems_of(PROTOTYPE.replace("supply_pressure: 10 MPa", f"supply_pressure: {written}"))
    assert (problem.line, problem.field) == (28, "operating_points[0].supply_pressure")
    assert problem.message.endswith(f"did you mean '{meant}'?"), problem.message


def test_a_misspelt_compound_unit_gets_a_did_you_mean() -> None:
    (problem,) = problems_of(PROTOTYPE.replace("load_flow: 26 L/min", "load_flow: 26 L/mn"))
    assert problem.field == "operating_points[0].load_flow" and problem.message.endswith("did you mean '26 L/min'?")


@pytest.mark.parametrize("written, meant", [("1450 pis", "1450 psi"), ("26 Lpm", "26 lpm")])
def test_a_misspelt_unit_pint_reads_as_another_gets_a_did_you_mean(written: str, meant: str) -> None:
    """'pis' is pint's plural of the number pi, so the value is no pressure: the message says
    which unit was meant rather than only that pi is dimensionless."""
    field = "supply_pressure" if "psi" in meant else "load_flow"
    (problem,) = problems_of(PROTOTYPE.replace(f"{field}: " + ("10 MPa" if "psi" in meant else "26 L/min"),
                                               f"{field}: {written}"))
    assert problem.field == f"operating_points[0].{field}"
    assert problem.message.endswith(f"did you mean '{meant}'?"), problem.message


def test_a_duplicate_point_names_the_other_as_its_own_field_is_named() -> None:
    """The second point named as the first: both counted alike (from 0, as the field
    operating_points[1] is), not 'also point 1' beside operating_points[1]."""
    text = PROTOTYPE.replace("{name: rated,   ", "{name: low-flow,")
    (problem,) = problems_of(text)
    assert problem.field == "operating_points[1].name"
    assert problem.message == "duplicate operating point name 'low-flow' (also operating_points[0])"


def test_an_unknown_unit_far_from_any_gets_no_guess() -> None:
    (problem,) = problems_of(PROTOTYPE.replace("supply_pressure: 10 MPa", "supply_pressure: 10 zorkmid"))
    assert "unknown unit 'zorkmid'" in problem.message and "did you mean" not in problem.message


def test_a_waiver_of_a_misspelt_point_gets_a_did_you_mean(tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(PROTOTYPE.replace("name: low-flow", "name: low-supply") + (
        "waivers:\n  - {point: low-suply, rule: creep, reason: rig runs, expires: 2099-01-01}\n"))
    result = runner.invoke(app, ["judge", "--fidelity", "linear", str(spec)])
    text = " ".join(result.output.split())  # the terminal's lines wrapped at 80 columns, joined
    expected = (f"warning: {spec}:36: unused waiver of creep at point 'low-suply': the spec has no point of that "
                "name; did you mean 'low-supply'?")
    assert expected in text


def test_the_spec_init_writes_passes_yamllint_with_its_default_config() -> None:
    from yamllint import linter
    from yamllint.config import YamlLintConfig

    written = runner.invoke(app, ["init", "-"])
    assert written.exit_code == 0
    problems = list(linter.run(written.stdout, YamlLintConfig("extends: default")))
    assert not problems, [f"{p.line}:{p.column} {p.message} ({p.rule})" for p in problems]  # warnings too


@functools.cache
def spec_validator() -> jsonschema.protocols.Validator:
    """The editor schema (``hydrocreep schema``) as a validator of the draft it declares."""
    schema = json.loads(runner.invoke(app, ["schema"]).stdout)
    validator_class = jsonschema.validators.validator_for(schema)
    validator_class.check_schema(schema)
    return validator_class(schema)


def prototype_with(path: str, value: str) -> dict:
    from hydrocreep.specfile.yaml_source import parse_yaml

    document = parse_yaml(PROTOTYPE, "prototype.yaml")[0]
    *parents, last = path.split(".")
    target = document
    for part in parents:
        target = target[int(part)] if part.isdigit() else target[part]
    target[last] = value
    return document


@pytest.mark.parametrize("path, value, accepted", [
    ("transformer.rotor_inertia", "0.01 kg*m", False),        # a mass times a length
    ("transformer.rotor_inertia", "0.01 kg*m^2", True),
    ("transformer.rotor_inertia", "100 kg * cm**2", True),
    ("transformer.rotor_inertia", "3 g*m^2", True),
    ("transformer.rotor_inertia", "34 lb*in^2", True),
    ("operating_points.0.supply_pressure", "10 Mpa", False),  # no such unit
    ("operating_points.0.supply_pressure", "1450 psi", True),
    ("transformer.pitch_radius", "35 MPa", False),            # a pressure for a length
    ("transformer.pitch_radius", "1.4 in", True),
    ("operating_points.0.load_flow", "26 L", False),           # a volume for a flow
    ("operating_points.0.load_flow", "7 gpm", True),
    ("operating_points.0.load_flow", "0.026 m^3/min", True),
    ("fluid.viscosity", "40 Pa", False),
    ("fluid.viscosity", "40 cP", True),
    ("fluid.viscosity", "40 mPa*s", True),
    ("transformer.static_friction_torque", "30.1 N", False),
    ("transformer.static_friction_torque", "22 ft*lbf", True),
    ("transformer.swash_inclination", "15 mm", False),
])
def test_the_editor_schema_checks_each_quantitys_unit(path: str, value: str, accepted: bool) -> None:
    from hydrocreep.errors import HydrocreepError
    from hydrocreep.specfile.coercion import as_design_spec

    document = prototype_with(path, value)
    assert (not list(spec_validator().iter_errors(document))) == accepted
    try:  # the tool agrees on each of these
        as_design_spec(document)
        tool_accepts = True
    except HydrocreepError:
        tool_accepts = False
    assert tool_accepts == accepted


def test_every_unit_the_schema_lists_is_read_by_the_tool_as_its_dimension() -> None:
    from hydrocreep.specfile.unit_patterns import covering_spellings, unit_pattern
    from hydrocreep.specfile.unit_table import COMMON_UNITS
    from hydrocreep.specfile.units import DIMENSIONS, parse_quantity

    for dimension in DIMENSIONS:
        listed = re.compile(f"^{unit_pattern(dimension)}$")
        for unit in covering_spellings(dimension):  # every name of every family, in every form
            assert listed.match(unit), (dimension, unit)
            parse_quantity(f"1 {unit}", DIMENSIONS[dimension])  # raises for a unit of another dimension
    for unit, (dimension, _) in COMMON_UNITS.items():
        assert re.match(f"^{unit_pattern(dimension)}$", unit), (dimension, unit)


def test_the_json_report_gives_the_column_of_a_syntax_error(tmp_path: Path) -> None:
    from test_outputs import _validator

    spec = tmp_path / "spec.yaml"
    spec.write_text(PROTOTYPE.replace("  pitch_radius: 35 mm", "  pitch_radius 35 mm"))
    result = runner.invoke(app, ["judge", "--fidelity", "linear", "-f", "json", str(spec)])
    assert result.exit_code == 2
    document = json.loads(result.stdout)
    _validator().validate(document)  # the shipped output schema declares the column
    (error,) = document["errors"]
    assert (error["line"], error["column"]) == (10, 3)


@pytest.mark.parametrize("command", [
    ["simulate", str(CONFIGS / "prototype.yaml"), "--point", "low-flw"],
    ["sweep", str(CONFIGS / "prototype.yaml"), "--point", "low-flw", "--param", "load_flow", "--range", "20..40 L/min"],
])
def test_a_misspelt_point_name_gets_a_did_you_mean(command: list[str]) -> None:
    result = runner.invoke(app, command)
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "no operating point 'low-flw'; did you mean 'low-flow'? (the spec has 'low-flow', 'rated')" in (
        " ".join(result.stderr.split()))

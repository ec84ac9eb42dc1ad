"""Every output is accepted by its real consumer: SARIF by the official SARIF 2.1.0 schema with
format checking, JUnit by the junit-10.xsd of the Jenkins xUnit plugin (lxml) and by
junitparser, the spec's JSON Schema by a validator, against valid and invalid specs."""

from __future__ import annotations

import functools
import json
from pathlib import Path

import jsonschema
import pytest
from lxml import etree
from typer.testing import CliRunner

from conftest import CONFIGS, REPO, validate_sarif
from hydrocreep.cli.app import app

runner = CliRunner()
EXAMPLES = REPO / "tests" / "examples"
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()


@pytest.fixture
def awkward_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Specs with names a URI or XML cannot hold raw, and an invalid one, in the working folder."""
    monkeypatch.chdir(tmp_path)
    folder = Path("my designs")
    folder.mkdir()
    (folder / "weird #1 100%.yaml").write_text(PROTOTYPE)
    (folder / "a:b?.yaml").write_text(PROTOTYPE.replace(
        "name: BIT swash-plate-rotating prototype", 'name: "bell\\a esc\\e nul-free \\u202e ]]> <&>"').replace(
        "name: low-flow,", 'name: "tab\\there\\x01",'))
    (folder / "broken.yaml").write_text(PROTOTYPE.replace("piston_diameter: 20 mm", "piston_diameter: 20\x0b"))
    return folder


def judge(*arguments: str) -> str:
    result = runner.invoke(app, ["judge", *arguments])
    assert result.exit_code in (1, 2), result.output
    return result.stdout




@pytest.mark.slow
def test_sarif_of_the_shipped_configs_is_valid() -> None:
    validate_sarif(judge(str(CONFIGS), "-f", "sarif"))


def test_sarif_uris_are_percent_encoded_and_valid(awkward_folder: Path) -> None:
    document = validate_sarif(judge(str(awkward_folder), "-f", "sarif"))
    uris = {r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] for r in document["runs"][0]["results"]}
    assert "my%20designs/weird%20%231%20100%25.yaml" in uris
    assert "my%20designs/a%3Ab%3F.yaml" in uris


@pytest.mark.slow
def test_the_format_check_is_real() -> None:
    # the same schema and checker refuse a raw space in a URI reference
    document = json.loads(judge(str(CONFIGS), "-f", "sarif"))
    document["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] = "a b#c%.yaml"
    with pytest.raises(jsonschema.ValidationError):
        validate_sarif(json.dumps(document))


def validate_junit(text: str, xsd: Path) -> etree._Element:
    root = etree.fromstring(text.encode("utf-8"))  # well-formed, or this raises
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    schema.assertValid(root)
    return root


@pytest.mark.slow
def test_junit_of_the_shipped_configs_is_valid(junit_xsd: Path) -> None:
    validate_junit(judge(str(CONFIGS), "-f", "junit"), junit_xsd)


def test_junit_with_control_characters_and_problems_is_well_formed_and_valid(awkward_folder: Path, junit_xsd: Path,
                                                                          tmp_path: Path) -> None:
    text = judge(str(awkward_folder), "-f", "junit")
    root = validate_junit(text, junit_xsd)
    names = [case.get("name") for case in root.iter("testcase")]
    assert "tab\there\\x01" in names
    classnames = {case.get("classname") for case in root.iter("testcase")}
    assert "my designs/a:b?.yaml :: bell\\x07 esc\\x1b nul-free \\u202e ]]> <&>" in classnames
    # the location lives where the schema allows it: the suite's file, the case's system-out
    case = next(case for case in root.iter("testcase") if case.get("name") == "low-flow")
    assert case.find("system-out").text.startswith("my designs/weird #1 100%.yaml:28")

    from junitparser import JUnitXml

    path = tmp_path / "report.xml"
    path.write_text(text)
    parsed = JUnitXml.fromfile(str(path))
    assert sum(suite.tests for suite in parsed) == len(names)
    assert sum(suite.errors for suite in parsed) == 1


def test_junit_xsd_rejects_what_it_should(junit_xsd: Path) -> None:
    # the schema check is real: a file attribute on a test case, as written before, is refused
    text = judge(str(CONFIGS), "-f", "junit").replace("<testcase ", '<testcase file="x.yaml" ', 1)
    with pytest.raises(etree.DocumentInvalid):
        validate_junit(text, junit_xsd)


@functools.cache
def spec_schema() -> dict:
    result = runner.invoke(app, ["schema"])
    assert result.exit_code == 0
    return json.loads(result.stdout)


@functools.cache
def validator() -> jsonschema.protocols.Validator:
    """The spec's JSON Schema as a validator, built once (2 s: the schema command and the
    metaschema check) and shared by the tests, which change documents, never the schema."""
    schema = spec_schema()
    validator_class = jsonschema.validators.validator_for(schema)
    validator_class.check_schema(schema)
    return validator_class(schema, format_checker=validator_class.FORMAT_CHECKER)


def as_json(path: Path) -> object:
    """The document as a YAML 1.2 reader sees it (as the tool does: 2.35e4 is a number)."""
    from hydrocreep.specfile.yaml_source import parse_yaml

    return parse_yaml(path.read_text(), str(path))[0]


@pytest.mark.parametrize("path", [*sorted(CONFIGS.glob("*.yaml")), *sorted((EXAMPLES / "positive").rglob("*.yaml"))],
                         ids=lambda p: p.name)
def test_every_valid_spec_validates_against_the_schema(path: Path) -> None:
    errors = sorted(validator().iter_errors(as_json(path)), key=str)
    assert not errors, errors[0].message


@pytest.mark.parametrize("change, why", [
    (("fluid", {"viscosity": "40 mPa*s"}), "neither bulk modulus nor compressibility"),
    (("fluid", {"viscosity": "40 mPa*s", "bulk_modulus": "1.7 GPa", "compressibility": "5.9e-10 1/Pa"}), "both"),
    (("transformer.pistons", 9.5), "a fractional piston count"),
    (("transformer.pistons", "9"), "a string piston count"),
    (("transformer.pistons", 0), "no pistons"),
    (("transformer.loss_coefficients.leakage", float("inf")), ".inf"),
    (("transformer.loss_coefficients.mechanical", 1.0), "C_f must be below 1"),
    (("transformer.pitch_radius", "35"), "a length without a unit"),
    (("transformer.pitch_radius", "-35 mm"), "a negative length"),
    (("transformer.pitch_radius", "mm"), "a unit without a number"),
    (("transformer.pitch_radius", "20 mm 5"), "two numbers"),
    (("transformer.pitch_radius", ".inf mm"), "an infinite length"),
    (("operating_points", []), "no operating point"),
    (("extends", 3), "extends not a path"),
    (("gate", {"min_margin": 0}), "a gate of 0"),
    (("load", {"type": "throttle"}), "an unsized throttle"),
    (("load", {"type": "throttle", "rated_flow": "30 L/min"}), "a throttle with half a rated pair"),
    (("load", {"type": "throttle", "coefficient": "1e-6 m^3/s/Pa^0.5", "rated_flow": "30 L/min",
               "rated_pressure": "5 MPa"}), "a throttle sized twice"),
    (("load", {"rated_flow": "30 L/min", "rated_pressure": "5 MPa"}), "a constant-flow load with a size"),
    (("load", {"type": "constant-flow", "coefficient": "1e-6 m^3/s/Pa^0.5"}), "a constant-flow load with a size"),
    (("tolerances", {"transformer.rotor_inertai": {"distribution": "normal", "sigma": "5 %"}}), "an unknown path"),
    (("tolerances", {"transformer.rotor_inertia": {"distribution": "normal"}}), "a normal law without sigma"),
    (("tolerances", {"transformer.rotor_inertia": {"distribution": "cauchy", "sigma": "5 %"}}), "an unknown law"),
    (("fluid", {"viscosity": "40 mPa*s", "kinematic_viscosity": {"40 degC": "46 mm^2/s", "100 degC": "6.8 mm^2/s"},
                "density": "870 kg/m^3", "bulk_modulus": "1.7 GPa"}), "two viscosities"),
    (("fluid", {"kinematic_viscosity": {"40 degC": "46 mm^2/s"}, "density": "870 kg/m^3",
                "bulk_modulus": "1.7 GPa"}), "one datasheet point"),
    (("fluid", {"iso_vg": 46, "density": "870 kg/m^3", "bulk_modulus": "1.7 GPa"}), "a grade without its index"),
])
def test_the_schema_refuses_what_the_tool_refuses(change: tuple[str, object], why: str) -> None:
    document = as_json(CONFIGS / "prototype.yaml")
    path, value = change
    *parents, last = path.split(".")
    target = document
    for part in parents:
        target = target[part]
    target[last] = value
    assert list(validator().iter_errors(document)), why


@pytest.mark.parametrize("path, text", [
    ("transformer.loss_coefficients.leakage", "4.26e-9"),
    ("transformer.loss_coefficients.leakage", "4_26e-9"),  # Python's float() reads 4.26e-7
    ("transformer.loss_coefficients.viscous", "\u0662\u0663\u0665\u0660\u0660"),  # Arabic-Indic 23500
    ("gate.min_margin", "1_1"),
    ("transformer.pitch_radius", "35 mm"),
    ("transformer.pitch_radius", "7/200 m"),
    ("transformer.pitch_radius", "3_5 mm"),
    ("transformer.pitch_radius", "4_26e-9 m"),
    ("transformer.pitch_radius", "\u0663\u0665 mm"),
    ("transformer.pitch_radius", "\uff13\uff15 mm"),  # full-width digits
    ("transformer.pitch_radius", "1/0 mm"),
    ("operating_points.0.supply_pressure", "10 MPa"),
])
def test_the_schema_and_the_tool_read_numbers_by_one_grammar(path: str, text: str) -> None:
    from hydrocreep.errors import HydrocreepError
    from hydrocreep.specfile.coercion import as_design_spec

    document = as_json(CONFIGS / "prototype.yaml")
    *parents, last = path.split(".")
    target = document
    for part in parents:
        target = target[int(part)] if part.isdigit() else target[part]
    target[last] = text
    schema_accepts = not list(validator().iter_errors(document))
    try:
        as_design_spec(document)
        tool_accepts = True
    except HydrocreepError:
        tool_accepts = False
    assert schema_accepts == tool_accepts, (schema_accepts, tool_accepts)
    # the reference: the ASCII digits of YAML 1.2's core schema, nothing else (written out here)
    assert tool_accepts == (text in ("4.26e-9", "35 mm", "7/200 m", "10 MPa"))


@pytest.mark.slow
def test_the_schema_refuses_a_second_load() -> None:
    document = as_json(CONFIGS / "prototype.yaml")
    for point in document["operating_points"]:
        del point["load_flow"]
    document["load"] = {"type": "throttle", "coefficient": "1.3 L/min/bar^0.5"}
    assert not list(validator().iter_errors(document))
    document["simulation"] = {"load": {"model": "throttle", "coefficient": "2.6 L/min/bar^0.5"}}
    assert list(validator().iter_errors(document))
    assert list(validator().iter_errors({"extends": "base.yaml", **{k: document[k] for k in ("load", "simulation")}}))


@pytest.mark.slow
def test_a_child_spec_with_extends_validates() -> None:
    child = {"extends": "base/machine.yaml", "name": "child",
             "operating_points": [{"name": "p", "swash_angle": "45 deg", "supply_pressure": "21 MPa",
                                   "load_flow": "50 L/min"}]}
    assert not list(validator().iter_errors(child))
    partial = {"extends": "base.yaml", "transformer": {"rotor_inertia": "3 g*m^2"}}
    assert not list(validator().iter_errors(partial))
    base = {"partial": True, "transformer": {"rotor_inertia": "3 g*m^2"}}  # a base meant only to be extended
    assert not list(validator().iter_errors(base))
    assert list(validator().iter_errors({"partial": False, "transformer": {"rotor_inertia": "3 g*m^2"}}))
    assert list(validator().iter_errors({"name": "no base", "transformer": {"rotor_inertia": "3 g*m^2"}}))
    assert list(validator().iter_errors({"extends": "base.yaml", "transformer": {"rotor_inertia": 3}}))
    # a child's simulated throttle validates (the partial schema once inverted the rule's `not`)
    assert not list(validator().iter_errors({"extends": "base.yaml", "simulation": {"load": {
        "model": "throttle", "coefficient": "1e-6 m^3/s/Pa^0.5"}}}))
    # a child may size the throttle its base declares, but never size it twice
    assert not list(validator().iter_errors({"extends": "base.yaml", "load": {"coefficient": "1e-6 m^3/s/Pa^0.5"}}))
    assert list(validator().iter_errors({"extends": "base.yaml", "load": {
        "coefficient": "1e-6 m^3/s/Pa^0.5", "rated_flow": "30 L/min"}}))


def test_a_full_spec_with_an_oil_line_and_tolerances_validates() -> None:
    document = as_json(CONFIGS / "prototype.yaml")
    document["fluid"] = {"kinematic_viscosity": {"40 degC": "46 mm^2/s", "100 degC": "6.8 mm^2/s"},
                         "density": "870 kg/m^3", "thermal_expansion": "7e-4 1/K", "bulk_modulus": "1.7 GPa"}
    for point in document["operating_points"]:
        point["temperature"] = "40 degC"
    document["rating"]["temperature"] = ["20 degC", "60 degC"]
    document["gate"]["max_creep_probability"] = 0.05
    document["tolerances"] = {"transformer.rotor_inertia": {"distribution": "normal", "sigma": "5 %"},
                              "temperature": {"distribution": "uniform", "half_width": "5 K", "truncate": False}}
    assert not list(validator().iter_errors(document))
    from hydrocreep.specfile.coercion import as_design_spec

    assert as_design_spec(document).fluid.temperature_dependent  # and the tool takes it too

"""The spec format: units, YAML numbers, and a clear message for every class of mistake."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from conftest import CONFIGS, low_flow_point, prototype_fluid, prototype_transformer
from hydrocreep.model.assessment import assess_points
from hydrocreep.specfile.loader import load_spec, parse_spec
from hydrocreep.specfile.problems import SpecError
from hydrocreep.specfile.yaml_source import MAX_BYTES, parse_yaml, read_text

PROTOTYPE = (CONFIGS / "prototype.yaml").read_text()

# The prototype in other units, each an exact rational multiple of the original:
# 2 cm = 20 mm, 0.035 m = 35 mm, 900 arcmin = 15 deg, 7200 arcmin = 432000 arcsec = 120 deg,
# 100 kg*cm^2 = 0.01 kg*m^2, 1000 cm^3 = 1 L, 30100 N*mm = 30.1 N*m, 40 cP = 0.04 Pa*s,
# 17000 bar = 1.7 GPa, 1800 arcmin = 1/12 turn = 30 deg, 1e7 Pa = 100 bar = 10 MPa,
# 0.026 m^3/min = 26 L/min, 40000 cm^3/min = 40 L/min.
PROTOTYPE_OTHER_UNITS = """
name: prototype, other units
transformer:
  pistons: 9
  piston_diameter: 2 cm
  pitch_radius: 0.035 m
  swash_inclination: 900 arcmin
  port_wrap_angles: {A: 7200 arcmin, B: 120 degree, T: 432000 arcsec}
  rotor_inertia: 100 kg*cm^2
  fluid_volume: 1000 cm^3
  static_friction_torque: 30100 N*mm
  coulomb_friction_torque: 2000 N*mm
  loss_coefficients: {viscous: 23500, mechanical: 5.37e-2, leakage: 0.00000000426}
fluid:
  viscosity: 40 cP
  bulk_modulus: 17000 bar
operating_points:
  - {name: low-flow, swash_angle: 1800 arcmin, supply_pressure: 100 bar, load_flow: 0.026 m^3/min}
  - {name: rated, swash_angle: 1/12 turn, supply_pressure: 1e7 Pa, load_flow: 40000 cm^3/min}
"""


def assessment_of(text: str):
    loaded = parse_spec(text, "spec.yaml")
    spec = loaded.spec
    return assess_points(spec.transformer_design(), spec.fluid_properties(), spec.operating_conditions())


def test_same_design_in_other_units_gives_identical_results() -> None:
    original, other = assessment_of(PROTOTYPE), assessment_of(PROTOTYPE_OTHER_UNITS)
    # Exact: the units registry converts with rational arithmetic, so equal quantities become
    # the same float, and the solver sees bit-identical inputs.
    for field in dataclasses.fields(original):
        assert np.array_equal(getattr(original, field.name), getattr(other, field.name), equal_nan=True), field.name


def test_spec_values_are_the_hand_entered_si_values() -> None:
    from_spec = assessment_of(PROTOTYPE)
    by_hand = assess_points(prototype_transformer(), prototype_fluid(), low_flow_point(load_flow=np.array([26, 40]) / 60000))
    for field in dataclasses.fields(from_spec):
        # identical up to the rounding of 30 deg and 26 L/min, entered differently (rel 1e-15)
        assert np.allclose(getattr(from_spec, field.name), getattr(by_hand, field.name), rtol=1e-14, equal_nan=True)


def test_yaml_1_1_exponent_numbers_are_read_as_numbers() -> None:
    data, _ = parse_yaml("a: 2.35e4\nb: 1e-9\nc: 1E5\nd: -3e+2\ne: 1.0e+5\nf: '2.35e4'\ng: 12e\n", "x.yaml")
    assert data == {"a": 23500.0, "b": 1e-9, "c": 1e5, "d": -300.0, "e": 1e5, "f": "2.35e4", "g": "12e"}
    loaded = parse_spec(PROTOTYPE.replace("leakage: 4.26e-9", 'leakage: "4.26e-9"'), "quoted.yaml")
    assert loaded.spec.transformer.loss_coefficients.leakage == 4.26e-9


def test_compressibility_may_replace_bulk_modulus() -> None:
    loaded = parse_spec(PROTOTYPE.replace("bulk_modulus: 1.7 GPa", "compressibility: 5.9e-10 1/Pa"), "c.yaml")
    assert loaded.spec.fluid_properties().compressibility == 5.9e-10
    assert parse_spec(PROTOTYPE, "b.yaml").spec.fluid_properties().compressibility == 1 / 1.7e9


def test_point_lines_are_recorded() -> None:
    loaded = load_spec(CONFIGS / "prototype.yaml")
    lines = PROTOTYPE.splitlines()
    assert "name: low-flow" in lines[loaded.point_line(0) - 1]
    assert "name: rated" in lines[loaded.point_line(1) - 1]


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.yaml")), ids=lambda p: p.name)
def test_shipped_configs_load(path: Path) -> None:
    loaded = load_spec(path)
    assert loaded.spec.operating_points


# (description, change to the prototype text, expected field, expected line, words in the message)
MISTAKES = [
    ("unknown key with suggestion", ("pitch_radius:", "pitch_raduis:"), "transformer.pitch_raduis", 10,
     ["unknown key 'pitch_raduis'", "did you mean 'pitch_radius'"]),
    ("unknown top-level key", ("gate:", "gates:"), "gates", 30, ["unknown key 'gates'", "'gate'"]),
    ("missing required field", ("  pistons: 9                      # assumed: a common count for axial piston units\n", ""),
     "transformer.pistons", 7, ["missing required key 'pistons'"]),
    ("unit missing", ("piston_diameter: 20 mm", "piston_diameter: 20"), "transformer.piston_diameter", 9,
     ["has no unit", "length", "20 mm"]),
    ("unit missing as text", ("fluid_volume: 1 L", "fluid_volume: '1'"), "transformer.fluid_volume", 14,
     ["has no unit", "volume"]),
    ("wrong dimension", ("fluid_volume: 1 L", "fluid_volume: 1 kg"), "transformer.fluid_volume", 14,
     ["'1 kg' is not a volume", "[mass]"]),
    ("angle given as a ratio", ("swash_inclination: 15 deg", "swash_inclination: 15 %"), "transformer.swash_inclination", 11,
     ["not an angle"]),
    ("unknown unit", ("rotor_inertia: 0.01 kg*m^2", "rotor_inertia: 0.01 kg*mm^2*foo"), "transformer.rotor_inertia", 13,
     ["unknown unit 'foo'"]),
    ("negative", ("rotor_inertia: 0.01 kg*m^2", "rotor_inertia: -0.01 kg*m^2"), "transformer.rotor_inertia", 13,
     ["must be > 0"]),
    ("zero", ("piston_diameter: 20 mm", "piston_diameter: 0 mm"), "transformer.piston_diameter", 9, ["must be > 0"]),
    ("NaN", ("mechanical: 0.0537", "mechanical: .nan"), "transformer.loss_coefficients.mechanical", 20, ["finite"]),
    ("infinite quantity", ("viscosity: 0.04 Pa*s", "viscosity: inf Pa*s"), "fluid.viscosity", 23, ["finite"]),
    ("coefficient with a unit", ("viscous: 2.35e4", "viscous: 2.35e4 Pa"), "transformer.loss_coefficients.viscous", 19,
     ["plain number"]),
    ("C_f of one or more", ("mechanical: 0.0537", "mechanical: 1.0"), "transformer.loss_coefficients.mechanical", 20,
     ["< 1"]),
    ("fractional piston count", ("pistons: 9", "pistons: 9.5"), "transformer.pistons", 8, ["whole number"]),
    ("wrap angles over the circle", ("A: 120 deg", "A: 170 deg"), "transformer.port_wrap_angles", 12,
     ["410 deg", "full circle"]),
    ("wrap angle over 180 deg", ("B: 120 deg", "B: 181 deg"), "transformer.port_wrap_angles.B", 12, ["< 180 deg"]),
    ("swash angle beyond port T", ("swash_angle: 30 deg, supply_pressure: 100 bar", "swash_angle: 125 deg, supply_pressure: 100 bar"),
     "operating_points[1].swash_angle", 29, ["125 deg is beyond 120 deg"]),
    ("negative load flow", ("load_flow: 26 L/min", "load_flow: -26 L/min"), "operating_points[0].load_flow", 28, [">= 0"]),
    ("both elasticities", ("bulk_modulus: 1.7 GPa", "bulk_modulus: 1.7 GPa\n  compressibility: 5.9e-10 1/Pa"), "fluid", 22,
     ["exactly one", "both"]),
    ("no elasticity", ("  bulk_modulus: 1.7 GPa           # mineral oil, 1.4-1.8 GPa\n", ""), "fluid", 22, ["exactly one", "neither"]),
    ("duplicate point names", ("name: rated", "name: low-flow"), "operating_points[1].name", 29, ["duplicate"]),
    ("duplicate keys", ("  pistons: 9 ", "  pistons: 9\n  pistons: 7 "), "transformer.pistons", 9, ["duplicate key 'pistons'", "line 8"]),
    ("python tag", ("name: BIT swash-plate-rotating prototype", "name: !!python/object/apply:os.system ['true']"), "name", 4,
     ["not allowed"]),
]


@pytest.mark.parametrize("description, change, field, line, words", MISTAKES, ids=[m[0] for m in MISTAKES])
def test_each_mistake_names_file_line_and_field(description: str, change: tuple[str, str], field: str,
                                                line: int, words: list[str]) -> None:
    old, new = change
    assert old in PROTOTYPE, description
    with pytest.raises(SpecError) as caught:
        parse_spec(PROTOTYPE.replace(old, new, 1), "design.yaml")
    problems = caught.value.problems
    assert len(problems) == 1, [str(p) for p in problems]
    problem = problems[0]
    assert (problem.file, problem.line, problem.field) == ("design.yaml", line, field), str(problem)
    for word in words:
        assert word in problem.message, str(problem)
    assert str(problem).startswith(f"design.yaml:{line}: {field}: ")


def test_zero_operating_points() -> None:
    text = PROTOTYPE.split("operating_points:")[0] + "operating_points: []\n"
    with pytest.raises(SpecError, match="at least one operating point"):
        parse_spec(text, "x.yaml")


@pytest.mark.parametrize(
    "text, words",
    [
        ("", ["empty"]),
        ("# only a comment\n", ["empty"]),
        ("- a\n- b\n", ["mapping", "list"]),
        ("name: [unclosed\n", ["YAML syntax error"]),
        ("a: 1\n---\nb: 2\n", ["single document"]),
        ("a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
            f"{n}: &{n} [{', '.join(['*' + p] * 10)}]\n" for p, n in zip("abcdef", "bcdefg")), ["expands"]),
    ],
    ids=["empty", "comment-only", "not-a-mapping", "syntax", "two-documents", "alias-bomb"],
)
def test_malformed_documents(text: str, words: list[str]) -> None:
    with pytest.raises(SpecError) as caught:
        parse_spec(text, "bad.yaml")
    message = str(caught.value)
    assert message.startswith("bad.yaml")
    for word in words:
        assert word in message


def test_file_level_problems(tmp_path: Path) -> None:
    huge = tmp_path / "huge.yaml"
    huge.write_bytes(b"#" * (MAX_BYTES + 1))
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"name: x\n\x00\x01\x02")
    latin = tmp_path / "latin.yaml"
    latin.write_bytes("name: d\xe9sign\n".encode("latin-1"))
    for path, words in [(huge, ["at most"]), (binary, ["binary"]), (latin, ["not UTF-8"]),
                        (tmp_path / "missing.yaml", ["no such file"]), (tmp_path, ["directory"])]:
        with pytest.raises(SpecError) as caught:
            read_text(path)
        for word in words:
            assert word in str(caught.value)


def test_reading_specs_keeps_none_of_their_long_texts() -> None:
    """A spec's tag resolution is remembered for the process's later specs, but not a long
    text's: 20 specs each with a distinct 200 kB note (4 MB of text) leave well under 1 MB
    allocated once parsed and dropped (tracemalloc counts Python's own allocations; the bound
    leaves room for the interpreter's small caches, 4x below the texts' total)."""
    import gc
    import tracemalloc

    gc.collect()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        for number in range(20):
            parse_yaml(f"name: d{number}\nnotes: " + f"text {number} " * 25_000 + "\n", f"d{number}.yaml")
        gc.collect()
        kept = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert kept < 1_000_000

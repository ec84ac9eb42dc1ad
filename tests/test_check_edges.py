"""The edges of the validity check (hydrocreep.model.validity) and of the spec layer's checks
that no other test held: each test here kills a mutant of tools/mutants.py that every other
test let through (docs/testing.md). The expected values are the model's stated intervals and
rules, written out by hand."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import hydrocreep
from conftest import CONFIGS
from hydrocreep.errors import HydrocreepError
from hydrocreep.model.validity import check
from hydrocreep.specfile.loader import load_spec, parse_spec
from hydrocreep.specfile.problems import SpecError

PROTOTYPE = CONFIGS / "prototype.yaml"
PROTOTYPE_TEXT = PROTOTYPE.read_text()
RANGE = "  supply_pressure: [8 MPa, 21 MPa]"
OIL = "  viscosity: 0.04 Pa*s"
KINEMATIC = "  kinematic_viscosity: {40 degC: 46 mm^2/s, 100 degC: 6.8 mm^2/s}"
RADIUS = "pitch_radius: 35 mm"
END = "gate:\n"   # a section is added before the gate's
TOLERANCE = END.replace("gate:", "tolerances:\n  transformer.rotor_inertia: {distribution: normal, sigma: 5 %}\ngate:")


def _inputs():  # type: ignore[no-untyped-def]
    return load_spec(PROTOTYPE).spec.judge_inputs()


def test_a_coulomb_torque_left_to_eq_4_is_a_valid_machine() -> None:
    """A Coulomb torque not given is NaN on the SI objects: "Eq. 4 at the start state"
    (Transformer's docstring), which the check must take where it refuses NaN in any other field."""
    t, f, c = _inputs()
    left_to_eq_4 = dataclasses.replace(t, coulomb_friction_torque=math.nan)
    assert check(left_to_eq_4, f, c).all_valid
    hydrocreep.assess(left_to_eq_4, f, c)  # judged, not refused
    assert not check(dataclasses.replace(t, rotor_inertia=math.nan), f, c).all_valid
    with pytest.raises(HydrocreepError, match=r"transformer\.rotor_inertia"):
        hydrocreep.assess(dataclasses.replace(t, rotor_inertia=math.nan), f, c)
    assert check(dataclasses.replace(t, coulomb_friction_torque=np.array([math.nan, 2.0])), f, c).valid.all()


# numpy's overflow warning of the closed form is not what is tested here (the API's refusal is)
@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_the_api_refuses_a_point_whose_model_quantities_overflow() -> None:
    """A pitch radius of 3.5e303 m lies inside its interval (R > 0) but Eq. 1's displacements
    (~ R d^2) overflow a double: the closed form has no trustworthy result there, and the API
    says so rather than judging inf or NaN. The prototype itself is judged."""
    t, f, c = _inputs()
    with pytest.raises(HydrocreepError, match="the model overflows"):
        hydrocreep.assess(dataclasses.replace(t, pitch_radius=3.5e303), f, c)
    hydrocreep.assess(t, f, c)


#: (what, the prototype's text, its replacement, the field the message names, words of the message)
REFUSED = [
    ("a boolean for a number", "min_margin: 1.1", "min_margin: true", "gate.min_margin", ["expected a number"]),
    ("a share of 0 %", RANGE, RANGE + "\n  max_speed_ripple: 0 %", "rating.max_speed_ripple", ["above 0 %"]),
    ("a share below 0 %", RANGE, RANGE + "\n  max_speed_ripple: -5 %", "rating.max_speed_ripple", ["above 0 %"]),
    ("a range that runs backwards", RANGE, "  supply_pressure: [21 MPa, 8 MPa]", "rating.supply_pressure",
     ["runs backwards"]),
    ("a range of three values", RANGE, "  supply_pressure: [8 MPa, 10 MPa, 21 MPa]", "rating.supply_pressure",
     ["[min, max] pair", "3 values"]),
    # the oil's viscosity: one way, each with what it needs (FluidSpec)
    ("two ways of giving the viscosity", OIL, OIL + "\n" + KINEMATIC, "fluid", ["give the viscosity one way"]),
    ("an ISO VG grade alone", OIL, "  iso_vg: 46\n  density: 870 kg/m^3", "fluid", ["go together"]),
    ("a density with one viscosity", OIL, OIL + "\n  density: 870 kg/m^3", "fluid",
     ["'density' is for an oil whose viscosity follows temperature"]),
    ("datasheet points without a density", OIL, KINEMATIC, "fluid", ["needs its 'density'"]),
    ("a density temperature alone", OIL, KINEMATIC + "\n  density: 870 kg/m^3\n  density_temperature: 15 degC", "fluid",
     ["'density_temperature' is used with 'thermal_expansion' only"]),
    ("three datasheet points", OIL, KINEMATIC.replace("}", ", 60 degC: 20 mm^2/s}") + "\n  density: 870 kg/m^3", "fluid",
     ["takes two datasheet points, 3 given"]),
    ("two datasheet points at one temperature", OIL,
     "  kinematic_viscosity: {40 degC: 46 mm^2/s, 313.15 K: 6.8 mm^2/s}\n  density: 870 kg/m^3", "fluid",
     ["at the same temperature"]),
    ("a viscosity level with temperature", OIL, KINEMATIC.replace("6.8 mm^2/s", "46 mm^2/s") + "\n  density: 870 kg/m^3",
     "fluid", ["must fall as the temperature rises"]),
    # the loads: a throttle sized one way, a constant flow not at all (DeclaredLoadSpec)
    ("a throttle sized twice", END, "load:\n  type: throttle\n  coefficient: 1.3 L/min/bar^0.5\n  rated_flow: 30 L/min\n"
     "  rated_pressure: 10 MPa\n" + END, "load", ["not both"]),
    ("a throttle sized by half a pair", END, "load:\n  type: throttle\n  rated_flow: 30 L/min\n" + END, "load",
     ["needs 'coefficient', or 'rated_flow' and 'rated_pressure'"]),
    ("a constant flow with a throttle size", END, "load:\n  type: constant-flow\n  rated_flow: 30 L/min\n" + END,
     "load", ["takes no throttle size"]),
    ("a throttle with a cavitation model", END, "load:\n  type: throttle\n  coefficient: 1.3 L/min/bar^0.5\n"
     "  cavitation: clamp\n" + END, "load", ["takes no cavitation model"]),
    ("a tank pressure under a throttle", "load_flow: 40 L/min}\n", ("load_flow: 40 L/min, tank_pressure: 1 MPa}\n"
     "load:\n  type: throttle\n  coefficient: 1.3 L/min/bar^0.5\n"), "operating_points[1].tank_pressure",
     ["a throttle load", "takes the tank at 0"]),
    ("a Stribeck friction without its speed", END, "simulation:\n  friction: {model: stribeck}\n" + END,
     "simulation.friction", ["needs 'stribeck_speed'"]),
    # advice: known parameters, bounds [low, high] that do not run backwards (AdviseSpec)
    ("advice on an unknown parameter", END, "advise:\n  parameters: [transformer.rotor_inertai]\n" + END, "advise",
     ["cannot advise on 'transformer.rotor_inertai'", "did you mean 'transformer.rotor_inertia'"]),
    ("advice bounds that are equal", END, "advise:\n  bounds: {transformer.rotor_inertia: [0.01 kg*m^2, 0.01 kg*m^2]}\n"
     + END, "advise", ["run backwards or are equal"]),
    ("advice bounds of three values", END, "advise:\n  bounds: {transformer.rotor_inertia: [0.01 kg*m^2, 0.02 kg*m^2, "
     "0.03 kg*m^2]}\n" + END, "advise.bounds.transformer.rotor_inertia", ["bounds are [low, high]"]),
    ("advice bounds of a flow given one value", END, "advise:\n  bounds: {load_flow: [30 L/min]}\n" + END,
     "advise.bounds.load_flow", ["bounds are [low, high] with units, such as ['26 L/min', '52 L/min']"]),
    # waivers and the gate
    ("a date in the basic ISO form", END, "waivers:\n  - {point: low-flow, rule: creep, reason: known, expires: '20270630'}\n"
     + END, "waivers[0].expires", ["expected a date written YYYY-MM-DD"]),
    ("a creep probability of 99 units", "min_margin: 1.1", "min_margin: 1.1\n  samples: 99", "gate.samples", ["100"]),
    # tolerances (hydrocreep.specfile.tolerances)
    ("a tolerance of 0 %", END, TOLERANCE.replace("5 %", "0 %"), "tolerances.transformer.rotor_inertia",
     ["must be positive"]),
    ("a tolerance of no width", END, TOLERANCE.replace("5 %", "0 kg*m^2"), "tolerances.transformer.rotor_inertia",
     ["must be positive"]),
    ("a tolerance on a quantity that takes none", END, TOLERANCE.replace("transformer.rotor_inertia",
     "transformer.pistons"), "tolerances.transformer.pistons", ["no tolerance can be given on 'transformer.pistons'"]),
    ("a tolerance with another law's width", END, TOLERANCE.replace("sigma: 5 %", "sigma: 5 %, half_width: 5 %"),
     "tolerances.transformer.rotor_inertia", ["a normal tolerance takes 'sigma', not 'half_width'"]),
    ("a lognormal factor of 1", END, TOLERANCE.replace("normal, sigma: 5 %", "lognormal, factor: 1"),
     "tolerances.transformer.rotor_inertia.factor", ["must be > 1"]),
    ("a truncate that is not true or false", END, TOLERANCE.replace("5 %}", "5 %, truncate: 'yes'}"),
     "tolerances.transformer.rotor_inertia.truncate", ["valid boolean"]),
    # values with units (hydrocreep.specfile.units)
    ("a length in kilograms", RADIUS, "pitch_radius: 35 kg", "transformer.pitch_radius", ["is not a length"]),
    ("a length in a unit pint reads", RADIUS, "pitch_radius: 35 lb", "transformer.pitch_radius", ["is not a length"]),
    ("an infinite length", RADIUS, "pitch_radius: inf mm", "transformer.pitch_radius", ["is not a finite number"]),
    ("a temperature at absolute zero", RANGE, RANGE + "\n  temperature: [-273.15 degC, 60 degC]", "rating.temperature",
     ["at or below absolute zero"]),
]


@pytest.mark.parametrize("what, old, new, field, words", REFUSED, ids=[r[0] for r in REFUSED])
def test_the_spec_refuses(what: str, old: str, new: str, field: str, words: list[str]) -> None:
    assert PROTOTYPE_TEXT.count(old) == 1, what
    with pytest.raises(SpecError) as caught:
        parse_spec(PROTOTYPE_TEXT.replace(old, new), "design.yaml")
    problems = [p for p in caught.value.problems if p.field == field]
    assert problems, [str(p) for p in caught.value.problems]
    for word in words:
        assert any(word in p.message for p in problems), [str(p) for p in problems]


def test_a_problem_the_whole_spec_finds_is_located_at_its_field() -> None:
    """The tank pressure under a throttle is checked by the spec (the load and the point
    together), and reported at the point's line with the field's path, not at the spec's first
    line with an empty field."""
    text = PROTOTYPE_TEXT.replace("load_flow: 40 L/min}\n", "load_flow: 40 L/min, tank_pressure: 1 MPa}\n"
                                  "load:\n  type: throttle\n  coefficient: 1.3 L/min/bar^0.5\n")
    with pytest.raises(SpecError) as caught:
        parse_spec(text, "design.yaml")
    (problem,) = caught.value.problems
    line = next(k for k, row in enumerate(text.splitlines(), start=1) if "tank_pressure: 1 MPa" in row)
    assert (problem.file, problem.line, problem.field) == ("design.yaml", line, "operating_points[1].tank_pressure")
    assert not problem.message.startswith("operating_points")


def test_the_spec_takes_what_lies_just_inside_those_checks() -> None:
    """The same fields, each inside its check: a share of 1 %, a range of one value or two."""
    for new in (RANGE + "\n  max_speed_ripple: 1 %", "  supply_pressure: 10 MPa", "  supply_pressure: [10 MPa, 10 MPa]"):
        parse_spec(PROTOTYPE_TEXT.replace(RANGE, new), "design.yaml")


@pytest.mark.parametrize("entry, words", [
    ({"distribution": "lognormal", "factor": 1}, "factor is a number above 1"),
    ({"distribution": "lognormal", "factor": 1.0 - 1e-16}, "factor is a number above 1"),
    ({"distribution": "normal", "sigma": "5 %", "truncate": "yes"}, "truncate is true or false"),
])
def test_a_tolerance_given_as_a_mapping_is_checked_as_the_spec_checks_it(entry: dict[str, object], words: str) -> None:
    """tolerance_from_spec takes the entries as written (the spec's model checks them first; a
    mapping from elsewhere meets the same rules): ln 1 = 0 is no spread."""
    from hydrocreep.errors import InputError
    from hydrocreep.specfile.tolerances import tolerance_from_spec

    with pytest.raises(InputError, match=words):
        tolerance_from_spec("transformer.rotor_inertia", entry)
    assert tolerance_from_spec("transformer.rotor_inertia", {"distribution": "lognormal", "factor": 1.1}).width == 1.1


@pytest.mark.parametrize("entry", [{"distribution": "lognormal", "factor": 1.1},
                                   {"distribution": "normal", "sigma": "10 %"}])
def test_a_lognormal_or_a_relative_width_needs_a_positive_nominal_value(entry: dict[str, object]) -> None:
    """ln X of a nominal 0 or below is no number, and 10 % of 0 is no spread: both are refused
    before a unit is drawn; a positive nominal is drawn about."""
    from hydrocreep.specfile.tolerances import DrawError, tolerance_from_spec

    tolerance = tolerance_from_spec("transformer.coulomb_friction_torque", entry)
    for nominal in (0.0, -1.0):
        with pytest.raises(DrawError, match="needs a positive nominal value"):
            tolerance.check_nominal(nominal)
    tolerance.check_nominal(2.0)

"""The edges of the validity check (hydrocreep.model.validity) and of the spec layer's checks
that no other test held: each test here kills a mutant of tools/mutants.py that every other
test let through (docs/mutants.md). The expected values are the model's stated intervals and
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
    with pytest.raises(HydrocreepError, match="transformer.rotor_inertia"):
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
]


@pytest.mark.parametrize("what, old, new, field, words", REFUSED, ids=[r[0] for r in REFUSED])
def test_the_spec_refuses(what: str, old: str, new: str, field: str, words: list[str]) -> None:
    assert PROTOTYPE_TEXT.count(old) == 1, what
    with pytest.raises(SpecError) as caught:
        parse_spec(PROTOTYPE_TEXT.replace(old, new), "design.yaml")
    problems = caught.value.problems
    assert [p.field for p in problems] == [field], [str(p) for p in problems]
    for word in words:
        assert word in problems[0].message, str(problems[0])


def test_the_spec_takes_what_lies_just_inside_those_checks() -> None:
    """The same fields, each inside its check: a share of 1 %, a range of one value or two."""
    for new in (RANGE + "\n  max_speed_ripple: 1 %", "  supply_pressure: 10 MPa", "  supply_pressure: [10 MPa, 10 MPa]"):
        parse_spec(PROTOTYPE_TEXT.replace(RANGE, new), "design.yaml")

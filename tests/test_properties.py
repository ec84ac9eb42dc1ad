"""Property-based tests: random valid specs always give a documented verdict with the numbers
it promises; random bytes and random YAML only ever produce a SpecError, never a traceback."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hydrocreep.model.assessment import Verdict, assess_points
from hydrocreep.specfile.loader import parse_spec
from hydrocreep.specfile.problems import SpecError

# The example budget comes from the profile (tests/conftest.py): fixed and derandomized in CI.
SETTINGS = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow])

# Each unit with its factor to SI, so a random SI value can be written in a random unit.
UNITS = {
    "length": [("m", 1.0), ("mm", 1e-3), ("cm", 1e-2), ("in", 0.0254)],
    "angle": [("deg", math.pi / 180), ("rad", 1.0)],
    "volume": [("L", 1e-3), ("cm^3", 1e-6), ("m^3", 1.0)],
    "inertia": [("kg*m^2", 1.0), ("kg*cm^2", 1e-4), ("g*m^2", 1e-3)],
    "torque": [("N*m", 1.0), ("N*mm", 1e-3)],
    "viscosity": [("Pa*s", 1.0), ("mPa*s", 1e-3), ("cP", 1e-3)],
    "pressure": [("Pa", 1.0), ("bar", 1e5), ("MPa", 1e6), ("psi", 6894.757293168361)],
    "flow": [("L/min", 1 / 60000), ("m^3/s", 1.0), ("gpm", 3.785411784e-3 / 60)],
}


def quantity(kind: str, low: float, high: float) -> st.SearchStrategy[str]:
    """A value between low and high (SI, log-uniform), written in a random unit."""
    return st.tuples(st.floats(math.log(low), math.log(high)), st.sampled_from(UNITS[kind])).map(
        lambda pair: f"{math.exp(pair[0]) / pair[1][1]:.6g} {pair[1][0]}"
    )


@st.composite
def valid_specs(draw: st.DrawFn) -> str:
    # each bound leaves the next wrap angle at least its 60 deg: T <= 150, A <= 299 - T,
    # so 359 - T - A >= 60 (an empty interval would make hypothesis fail at random)
    wrap_T = draw(st.floats(60, 150))
    wrap_A = draw(st.floats(60, min(150, 299 - wrap_T)))
    wrap_B = draw(st.floats(60, min(150, 359 - wrap_T - wrap_A)))
    max_delta = 180 - wrap_T / 2
    points = draw(st.lists(st.fixed_dictionaries({
        "swash_angle": st.floats(1, max_delta - 1).map(lambda d: f"{d:.4f} deg"),
        "supply_pressure": quantity("pressure", 1e6, 4e7),
        "load_flow": quantity("flow", 1e-6, 3e-3),
    }), min_size=1, max_size=4))
    for index, point in enumerate(points):
        point["name"] = f"p{index}"
    transformer = {
        "pistons": draw(st.integers(3, 13)),
        "piston_diameter": draw(quantity("length", 5e-3, 5e-2)),
        "pitch_radius": draw(quantity("length", 1e-2, 1e-1)),
        "swash_inclination": draw(st.floats(5, 25).map(lambda g: f"{g:.3f} deg")),
        "port_wrap_angles": {"A": f"{wrap_A:.3f} deg", "B": f"{wrap_B:.3f} deg", "T": f"{wrap_T:.3f} deg"},
        "rotor_inertia": draw(quantity("inertia", 1e-4, 1.0)),
        "fluid_volume": draw(quantity("volume", 1e-5, 1e-2)),
        "static_friction_torque": draw(quantity("torque", 1.0, 200.0)),
        "loss_coefficients": {
            "viscous": draw(st.floats(0, 1e5)),
            "mechanical": draw(st.floats(0, 0.3)),
            "leakage": draw(st.floats(0, 1e-6)),
        },
    }
    if draw(st.booleans()):
        transformer["coulomb_friction_torque"] = draw(quantity("torque", 0.01, 300.0))
    fluid = {"viscosity": draw(quantity("viscosity", 5e-3, 0.5))}
    if draw(st.booleans()):
        fluid["bulk_modulus"] = draw(quantity("pressure", 5e8, 3e9))
    else:
        fluid["compressibility"] = f"{draw(st.floats(3e-10, 2e-9)):.6g} 1/Pa"
    document = {"name": "random design", "transformer": transformer, "fluid": fluid, "operating_points": points}
    return yaml.safe_dump(document, sort_keys=False)


@SETTINGS
@given(valid_specs())
@pytest.mark.slow
def test_random_valid_specs_give_documented_verdicts(text: str) -> None:
    spec = parse_spec(text, "random.yaml").spec
    result = assess_points(spec.transformer_design(), spec.fluid_properties(), spec.operating_conditions())
    always_finite = ("displacement_A", "displacement_B", "displacement_T", "natural_frequency",
                     "damping_ratio", "steady_speed", "steady_load_pressure", "breakaway_pressure_B",
                     "coulomb_torque")
    for name in always_finite:
        assert np.all(np.isfinite(getattr(result, name))), name
    for index, verdict in enumerate(result.verdicts()):
        assert isinstance(verdict, Verdict)
        zeta = result.damping_ratio[index]
        if verdict in (Verdict.STABLE, Verdict.CREEPS):
            assert np.isfinite(result.creep_index[index]) and result.creep_index[index] > 0
            if zeta == 0:  # no damping at all: no speed is stable, margin 0
                assert verdict is Verdict.CREEPS and result.margin[index] == 0
                assert result.lowest_stable_speed[index] == math.inf
                continue
            assert np.isfinite(result.lowest_stable_speed[index]) and result.lowest_stable_speed[index] >= 0
            assert np.isfinite(result.lowest_stable_flow[index])
            assert result.margin[index] > 0
            if zeta < 1:
                assert np.isfinite(result.trough_ratio[index])
        if verdict is Verdict.CREEPS:
            assert zeta < 1 and result.margin[index] < 1 and result.trough_ratio[index] < 0
        if verdict is Verdict.STABLE and zeta >= 1:
            assert result.margin[index] == math.inf


def only_spec_errors(text: str) -> None:
    try:
        parse_spec(text, "fuzz.yaml")
    except SpecError as error:
        assert error.problems and all(p.file for p in error.problems)


@SETTINGS
@given(st.binary(max_size=400))
def test_random_bytes_never_raise_anything_but_spec_errors(data: bytes) -> None:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return  # decoding is read_text's job, tested with the corpus
    only_spec_errors(text)


@SETTINGS
@given(st.text(alphabet=st.characters(codec="utf-8"), max_size=300))
@pytest.mark.slow
def test_random_text_never_raises_anything_but_spec_errors(text: str) -> None:
    only_spec_errors(text)


yaml_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=20),
    lambda children: st.lists(children, max_size=4)
    | st.dictionaries(st.sampled_from(["name", "transformer", "fluid", "operating_points", "gate", "pistons",
                                       "A", "B", "T", "viscosity", "load_flow", "extends", "x"]) | st.text(max_size=8),
                      children, max_size=5),
    max_leaves=25,
)


@SETTINGS
@given(yaml_values)
@pytest.mark.slow
def test_random_yaml_documents_never_raise_anything_but_spec_errors(value: object) -> None:
    only_spec_errors(yaml.safe_dump(value))


@SETTINGS
@given(valid_specs(), st.data())
@pytest.mark.slow
def test_mutated_valid_specs_never_raise_anything_but_spec_errors(text: str, data: st.DataObject) -> None:
    position = data.draw(st.integers(0, len(text) - 1))
    replacement = data.draw(st.sampled_from(["", " ", ":", "-", "[", "{", "\n", "'", "0", "e", "!", "&a", "*a"]))
    only_spec_errors(text[:position] + replacement + text[position + 1:])

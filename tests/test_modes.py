"""The modes (engine, cavitation model, fidelity, sampler, friction law, load model) and the
verdicts are enum members inside the core; the edges take the plain strings a user writes,
convert them once, and refuse an unknown one with the allowed values; the outputs write the
values. The reference strings are the values the README and the spec reference document."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest

from conftest import CONFIGS
from hydrocreep.engines.numerical import Friction, Load
from hydrocreep.errors import InputError
from hydrocreep.gate.judge import judge_specs
from hydrocreep.gate.project_config import read_config
from hydrocreep.model.assessment import Verdict
from hydrocreep.model.modes import Cavitation, Fidelity, FrictionLaw, LoadModel, Model, Sampler, mode
from hydrocreep.report.json_text import json_text
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.simulate import run_simulation
from hydrocreep.studies.uncertainty import uncertainty

PROTOTYPE = CONFIGS / "prototype.yaml"


def test_a_plain_string_given_to_the_api_becomes_its_member() -> None:
    run = run_simulation(PROTOTYPE, model="linear", cavitation="clamp")
    summary = run.summary
    assert summary.model is Model.LINEAR and summary.cavitation is Cavitation.CLAMP
    assert type(summary.verdict) is Verdict and type(summary.judge_verdict) is Verdict


def test_the_spec_load_gives_its_cavitation_model_as_a_member() -> None:
    assert load_spec(str(PROTOTYPE)).spec.load.cavitation_model is Cavitation.CAVITY  # no load.cavitation: cavity


def test_the_numerical_engines_modes_default_to_members() -> None:
    assert Friction().model is FrictionLaw.COULOMB and Load().model is LoadModel.FLOW


@pytest.mark.parametrize("call, message", [
    (lambda: run_simulation(PROTOTYPE, model="exact"), "model is one of stick-slip, linear, piston, not 'exact'"),
    (lambda: run_simulation(PROTOTYPE, cavitation="vent"), "cavitation is one of cavity, clamp, ignore, not 'vent'"),
    (lambda: judge_specs([load_spec(str(PROTOTYPE))], fidelity="exact"),
     "fidelity is one of linear, nonlinear, piston, not 'exact'"),
    (lambda: uncertainty(CONFIGS / "prototype-tolerances.yaml", sampler="halton"), "sampler is one of random, sobol, lhs; got 'halton'"),
])
def test_an_unknown_mode_is_refused_with_the_allowed_values(call: object, message: str) -> None:
    with pytest.raises(InputError) as raised:
        call()  # type: ignore[operator]
    assert str(raised.value) == message


def test_mode_passes_a_member_through() -> None:
    assert mode(Sampler, Sampler.SOBOL, "sampler") is Sampler.SOBOL


def test_a_config_fidelity_is_read_as_its_member() -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "hydrocreep.toml"
        path.write_text("fidelity = 'nonlinear'\n")
        assert read_config(str(path)).fidelity is Fidelity.NONLINEAR


def test_members_are_written_as_their_values() -> None:
    document = {"model": Model.STICK_SLIP, "cavitation": [Cavitation.CLAMP], "verdict": Verdict.NO_BREAKAWAY}
    assert json_text(document, indent=False) == '{"model":"stick-slip","cavitation":["clamp"],"verdict":"no-breakaway"}\n'
    assert f"{Fidelity.PISTON} {Verdict.CREEPS}" == "piston creeps"

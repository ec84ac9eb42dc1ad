"""The library's entry points (hydrocreep/__init__.py) refuse an argument of the wrong type or
value with a HydrocreepError that names it, as the README promises, before any work: never a
TypeError or ValueError from inside numpy, never a value silently converted or guessed."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import pytest

import hydrocreep
from conftest import CONFIGS, REPO, prototype_fluid, prototype_transformer
from hydrocreep.model.design import OperatingConditions

PROTOTYPE = str(CONFIGS / "prototype.yaml")
TOLERANCED = str(CONFIGS / "prototype-tolerances.yaml")
RUN = str(REPO / "docs" / "rig" / "prototype-low-flow-synthetic.csv")
POINT = OperatingConditions(math.radians(30), 1e7, 26 / 60000)

#: (the call, the argument it gets wrong): the issue's three and one of each kind of argument
#: of every entry point
WRONG: list[tuple[str, Callable[[], Any], str]] = [
    ("judge min_margin text", lambda: hydrocreep.judge(PROTOTYPE, min_margin="1.2"), "min_margin"),
    ("judge min_margin negative", lambda: hydrocreep.judge(PROTOTYPE, min_margin=-1.0), "min_margin"),
    ("judge_paths min_margin text", lambda: hydrocreep.judge_paths([PROTOTYPE], min_margin="1.2"), "min_margin"),
    ("judge_paths one path, not a list", lambda: hydrocreep.judge_paths(PROTOTYPE), "paths"),
    ("judge_paths a number as a path", lambda: hydrocreep.judge_paths([3]), "paths[0]"),
    ("judge_paths advise 1", lambda: hydrocreep.judge_paths([PROTOTYPE], advise=1), "advise"),
    ("judge_paths probability 5", lambda: hydrocreep.judge_paths([PROTOTYPE], max_creep_probability=5),
     "max_creep_probability"),
    ("nameplate a range as text", lambda: hydrocreep.nameplate_rating(PROTOTYPE, supply_pressure_range="8..21 MPa"),
     "supply_pressure_range"),
    ("nameplate a range reversed", lambda: hydrocreep.nameplate_rating(PROTOTYPE, swash_angle_range=(1.0, 0.5)),
     "swash_angle_range"),
    ("nameplate rows 2.5", lambda: hydrocreep.nameplate_rating(PROTOTYPE, rows=2.5), "rows"),
    ("sweep a list of names", lambda: hydrocreep.run_sweep(PROTOTYPE, ["load_flow"]), "axes"),
    ("sweep point 0", lambda: hydrocreep.run_sweep(PROTOTYPE, {"load_flow": "10..50 L/min"}, point=0), "point"),
    ("simulate duration text", lambda: hydrocreep.run_simulation(PROTOTYPE, duration="0.5"), "duration"),
    ("simulate samples 1.5", lambda: hydrocreep.run_simulation(PROTOTYPE, samples=1.5), "samples"),
    ("simulate point 3", lambda: hydrocreep.run_simulation(PROTOTYPE, point=3), "point"),
    ("simulate worst_angle 'yes'", lambda: hydrocreep.run_simulation(PROTOTYPE, worst_angle="yes"), "worst_angle"),
    ("simulate a step's flow of another dimension",
     lambda: hydrocreep.run_simulation(PROTOTYPE, load_steps=[(0.1, "20 MPa")]), "load_steps[0]"),
    ("uncertainty samples 1.5", lambda: hydrocreep.uncertainty(TOLERANCED, samples=1.5), "samples"),
    ("uncertainty seed text", lambda: hydrocreep.uncertainty(TOLERANCED, samples=100, seed="1"), "seed"),
    ("uncertainty sensitivity 1", lambda: hydrocreep.uncertainty(TOLERANCED, samples=100, sensitivity=1),
     "sensitivity"),
    ("uncertainty engine_quantiles text",
     lambda: hydrocreep.uncertainty(TOLERANCED, samples=100, engine_quantiles="yes"), "engine_quantiles"),
    ("fit breakaway_time of another dimension", lambda: hydrocreep.fit(PROTOTYPE, RUN, "J", breakaway_time="0.05 kg"),
     "breakaway_time"),
    ("fit breakaway_time no time", lambda: hydrocreep.fit(PROTOTYPE, RUN, "J", breakaway_time="soon"),
     "breakaway_time"),
    ("fit parameters 3", lambda: hydrocreep.fit(PROTOTYPE, RUN, 3), "parameters"),
    ("fit a number as a run", lambda: hydrocreep.fit(PROTOTYPE, [3], "J"), "runs[0]"),
    ("assess text for a Transformer", lambda: hydrocreep.assess("a", prototype_fluid(), POINT), "transformer"),
    ("assess text in a field",
     lambda: hydrocreep.assess(prototype_transformer(rotor_inertia="0.01"), prototype_fluid(), POINT),
     "transformer.rotor_inertia"),
    ("judge a number as the spec", lambda: hydrocreep.judge(5), "spec"),
    ("simulate a Transformer without its Fluid",
     lambda: hydrocreep.run_simulation(prototype_transformer(), None, POINT), "fluid"),
    ("simulate text in a Transformer's field",
     lambda: hydrocreep.run_simulation(prototype_transformer(rotor_inertia="0.01"), prototype_fluid(), POINT),
     "rotor_inertia"),
    ("load_spec a number", lambda: hydrocreep.load_spec(3), "path"),
    ("load_spec None", lambda: hydrocreep.load_spec(None), "path"),
]


@pytest.mark.parametrize(("call", "argument"), [(call, argument) for _, call, argument in WRONG],
                         ids=[name for name, _, _ in WRONG])
def test_a_wrong_argument_is_a_hydrocreep_error_naming_it(call: Callable[[], Any], argument: str) -> None:
    with pytest.raises(hydrocreep.HydrocreepError) as caught:
        call()
    error = caught.value
    assert isinstance(error, hydrocreep.ArgumentError) and error.argument == argument
    assert str(error).startswith(f"{argument}: ")
    assert isinstance(error, TypeError) and isinstance(error, ValueError)  # what such calls raised before


def test_the_right_types_still_work() -> None:
    import numpy as np

    # numpy's numbers are numbers, a pathlib.Path is a path, a tuple is a list
    judged = hydrocreep.judge(CONFIGS / "prototype.yaml", min_margin=np.float64(1.1))
    assert [v.value for v in judged.assessment.verdicts()] == ["creeps", "stable"]
    report = hydrocreep.judge_paths((CONFIGS / "prototype.yaml",), min_margin=1, advise=None)
    assert report.point_count == 2
    run = hydrocreep.run_simulation(PROTOTYPE, point="rated", duration=0.2, samples=np.int64(100))
    assert run.summary.stops == 0

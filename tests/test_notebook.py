"""The library from a notebook: hydrocreep.uncertainty and hydrocreep.fit take what judge takes,
results have one-line reprs, DataFrames (pandas imported lazily) and plots."""

from __future__ import annotations

import math

import pytest

import hydrocreep
from conftest import CONFIGS, REPO

PROTOTYPE = CONFIGS / "prototype.yaml"
TOLERANCED = CONFIGS / "prototype-tolerances.yaml"
RUN = REPO / "docs" / "rig" / "prototype-low-flow-synthetic.csv"


@pytest.mark.slow
def test_a_judged_spec_has_a_short_repr_and_a_frame_indexed_by_point() -> None:
    pandas = pytest.importorskip("pandas")
    judged = hydrocreep.judge(str(PROTOTYPE))
    text = repr(judged)
    assert "\n" not in text and len(text) < 300 and "low-flow creeps" in text   # it was 8,000 characters
    frame = judged.to_dataframe()
    assert isinstance(frame, pandas.DataFrame) and list(frame.index) == ["low-flow", "rated"]
    assert frame.index.name == "point" and frame.loc["low-flow", "verdict"] == "creeps"
    assert frame.loc["low-flow", "load_flow"] == pytest.approx(26 / 60000, rel=1e-15)  # 26 L/min in m^3/s
    assert frame.loc["rated", "swash_angle"] == pytest.approx(math.radians(30), rel=1e-15)
    assert frame.attrs["units"]["load_flow"] == "m^3/s" and frame.attrs["units"]["margin"] == "1"
    # rated is stable but fails the gate: its pistons cannot break the rotor away at a third of the angles
    assert frame.loc["rated", "verdict"] == "stable" and not bool(frame.loc["rated", "passed"])
    assert not bool(frame.loc["low-flow", "passed"])


def test_uncertainty_takes_a_path_a_mapping_or_a_spec_and_gives_a_frame() -> None:
    pytest.importorskip("pandas")
    from hydrocreep.specfile.loader import load_spec

    loaded = load_spec(TOLERANCED)
    by_path = hydrocreep.uncertainty(str(TOLERANCED), samples=300, seed=1)
    by_spec = hydrocreep.uncertainty(loaded.spec, samples=300, seed=1)
    assert [p.creep_probability for p in by_path.points] == [p.creep_probability for p in by_spec.points]
    text = repr(by_path)
    assert "\n" not in text and len(text) < 300 and "300 draws" in text
    frame = by_path.to_dataframe()
    assert list(frame.index) == [p.name for p in loaded.spec.operating_points]
    assert frame.loc["low-flow", "creeps"] / frame.loc["low-flow", "samples"] == pytest.approx(
        frame.loc["low-flow", "creep_probability"], rel=1e-15)    # a count over the draws
    assert frame.attrs["units"]["lowest_stable_flow_q0.5"] == "m^3/s"
    with pytest.raises(hydrocreep.HydrocreepError):
        hydrocreep.uncertainty(str(PROTOTYPE), samples=100)   # no tolerances: refused as the CLI refuses it


@pytest.mark.parametrize("entry", ["uncertainty", "fit"])
def test_a_path_that_is_not_a_spec_is_a_hydrocreep_error(tmp_path, entry: str) -> None:
    not_a_spec = tmp_path / "notes.yaml"
    not_a_spec.write_text("just a sentence\n")
    call = (lambda: hydrocreep.uncertainty(str(not_a_spec), samples=10)) if entry == "uncertainty" else (
        lambda: hydrocreep.fit(str(not_a_spec), str(RUN), "J"))
    with pytest.raises(hydrocreep.HydrocreepError) as caught:
        call()
    assert str(not_a_spec) in str(caught.value)


def test_fit_runs_takes_a_path_too_and_refuses_one_that_is_not_a_spec(tmp_path) -> None:
    from hydrocreep.studies.fit import fit_runs

    with pytest.raises(hydrocreep.HydrocreepError):   # it was AttributeError: 'str' has no 'load'
        fit_runs(str(tmp_path / "missing.yaml"), [], ["J"])


@pytest.mark.slow
def test_fit_from_a_path_with_a_frame_indexed_by_parameter() -> None:
    pytest.importorskip("pandas")
    fitted = hydrocreep.fit(str(PROTOTYPE), str(RUN), "J", breakaway_time=0.05)
    text = repr(fitted)
    assert "\n" not in text and len(text) < 300 and "kg*m^2" in text
    frame = fitted.to_dataframe()
    assert list(frame.index) == ["transformer.rotor_inertia"] and frame.loc["transformer.rotor_inertia", "unit"] == "kg*m^2"
    # the README fits the run to J = 0.011002 kg*m^2 (with T_s free as well): within 2 % with J alone
    assert frame.loc["transformer.rotor_inertia", "value"] == pytest.approx(0.011, rel=0.02)
    assert frame.attrs["units"] == {"transformer.rotor_inertia": "kg*m^2"}


@pytest.mark.slow
def test_plot_writes_the_figure(tmp_path) -> None:
    pytest.importorskip("matplotlib")
    target = tmp_path / "line.png"
    hydrocreep.judge(str(PROTOTYPE)).plot(target)
    assert target.read_bytes().startswith(b"\x89PNG")


def test_the_entry_points_are_functions_named_as_the_commands_whether_or_not_their_modules_were_imported() -> None:
    import types

    import hydrocreep.studies.uncertainty as module

    for name in ("judge", "sweep", "nameplate", "simulate", "uncertainty", "fit"):
        entry = getattr(hydrocreep, name)
        assert isinstance(entry, types.FunctionType) and entry.__name__ == name
    assert hydrocreep.uncertainty.__wrapped__ is module.uncertainty   # the study itself, its signature shown
    assert (hydrocreep.run_sweep, hydrocreep.nameplate_rating, hydrocreep.run_simulation) == (
        hydrocreep.sweep, hydrocreep.nameplate, hydrocreep.simulate)   # the first releases' names, kept


def test_the_studies_results_are_plain_data_and_the_notebook_adds_how_they_show() -> None:
    from hydrocreep.gate.judge import judge
    from hydrocreep.gate.results import DesignJudgement

    plain = judge(str(PROTOTYPE))
    shown = hydrocreep.judge(str(PROTOTYPE))
    assert not hasattr(plain, "to_dataframe") and isinstance(shown, DesignJudgement)
    assert shown.all_passed == plain.all_passed and shown.assessment.margin.tobytes() == plain.assessment.margin.tobytes()
    assert "low-flow creeps" in repr(shown) and "low-flow creeps" not in repr(plain)


@pytest.mark.slow
def test_sweeps_ratings_and_runs_have_short_reprs_and_frames(tmp_path) -> None:
    pytest.importorskip("pandas")
    sweep = hydrocreep.run_sweep(str(PROTOTYPE), {"load_flow": "10..50 L/min"})
    rating = hydrocreep.nameplate_rating(str(PROTOTYPE))
    run = hydrocreep.run_simulation(str(PROTOTYPE), duration=0.2)
    for result in (sweep, rating, run):   # the sweep's and the rating's were 16,000 and 19,000 characters
        assert "\n" not in repr(result) and len(repr(result)) < 300
    frame = sweep.to_dataframe()
    assert frame.index.name == "load_flow" and frame.attrs["units"]["load_flow"] == "m^3/s"
    # 50 values from 10 to 50 L/min (sweep's default count), in m^3/s
    assert frame.index[0] == pytest.approx(10 / 60000, rel=1e-12) and frame.index[-1] == pytest.approx(50 / 60000, rel=1e-12)
    assert set(frame["verdict"]) == {"creeps", "stable"}   # the boundary at 31.07 L/min is inside
    plate = rating.to_dataframe()
    assert plate.index.name == "swash_angle" and len(plate) == len(rating.rows)
    trace = run.to_dataframe()
    assert trace.index.name == "time" and trace.index[0] == 0.0 and trace.attrs["units"]["speed"] == "rad/s"

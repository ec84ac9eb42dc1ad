"""The library takes a quantity as the spec does: an SI number, a text with its unit, or a pint
quantity; all three give the same result to the bit, and anything else is a HydrocreepError
naming the argument (never a raw ValueError)."""

from __future__ import annotations

import math

import pint
import pytest

import hydrocreep
from conftest import CONFIGS
from hydrocreep.errors import ArgumentError, HydrocreepError

PROTOTYPE = str(CONFIGS / "prototype.yaml")
ureg = pint.UnitRegistry()


def test_simulate_duration_as_text_number_or_pint() -> None:
    runs = [hydrocreep.simulate(PROTOTYPE, duration=duration) for duration in (0.3, "0.3 s", "300 ms", 300 * ureg.ms)]
    assert all(run.summary == runs[0].summary for run in runs)
    assert all((run.time == runs[0].time).all() and (run.speed == runs[0].speed).all() for run in runs)
    assert runs[0].time[-1] == pytest.approx(0.3, rel=1e-12)


def test_simulate_load_steps_with_units() -> None:
    plain = hydrocreep.simulate(PROTOTYPE, duration=0.3, load_steps=[(0.2, 10 / 60_000)])
    given = hydrocreep.simulate(PROTOTYPE, duration="0.3 s", load_steps=[("200 ms", "10 L/min")])
    assert (plain.speed == given.speed).all()


def test_nameplate_ranges_as_text_or_pint() -> None:
    one_angle = ("30 deg", "30 deg")
    by_text = hydrocreep.nameplate(PROTOTYPE, supply_pressure_range=("8 MPa", "21 MPa"), swash_angle_range=one_angle,
                                   rows=0, fidelity="linear")
    by_si = hydrocreep.nameplate(PROTOTYPE, supply_pressure_range=(8e6, 21e6),
                                 swash_angle_range=(math.radians(30), math.radians(30)), rows=0, fidelity="linear")
    by_pint = hydrocreep.nameplate(PROTOTYPE, supply_pressure_range=(80 * ureg.bar, 21 * ureg.MPa),
                                   swash_angle_range=(30 * ureg.deg, 30 * ureg.deg), rows=0, fidelity="linear")
    assert by_text.lowest_stable_flow == by_si.lowest_stable_flow == by_pint.lowest_stable_flow
    assert by_text.lowest_stable_speed == by_si.lowest_stable_speed


@pytest.mark.parametrize(("call", "argument", "said"), [
    (lambda: hydrocreep.simulate(PROTOTYPE, duration="0.5 kg"), "duration", "is not a time"),
    (lambda: hydrocreep.simulate(PROTOTYPE, duration="half a second"), "duration", "not a number and a unit"),
    (lambda: hydrocreep.simulate(PROTOTYPE, duration=2 * ureg.m), "duration", "is not a time"),
    (lambda: hydrocreep.simulate(PROTOTYPE, start_angle="10 MPa"), "start_angle", "is not an angle"),
    (lambda: hydrocreep.simulate(PROTOTYPE, load_steps=[("0.2 s", "10 MPa")]), "load_steps[0]", "volume flow"),
    (lambda: hydrocreep.nameplate(PROTOTYPE, supply_pressure_range=("8 MPa", "21 L/min")),
     "supply_pressure_range[1]", "is not a pressure"),
    (lambda: hydrocreep.nameplate(PROTOTYPE, supply_pressure_range=("21 MPa", "8 MPa")),
     "supply_pressure_range", "min <= max"),
])
def test_a_wrong_quantity_names_its_argument(call, argument: str, said: str) -> None:
    with pytest.raises(ArgumentError) as raised:
        call()
    assert isinstance(raised.value, HydrocreepError)
    assert str(raised.value).startswith(f"{argument}: ") and said in str(raised.value)


@pytest.mark.slow
def test_plot_returns_the_figure_and_draws_on_given_axes(tmp_path) -> None:
    """``plot()`` with no path returns the Figure (for a notebook to show); ``ax=`` draws on a
    subplot of the caller's figure; a path still writes the file."""
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hydrocreep.report.plots import GATE_GID

    judged = hydrocreep.judge(PROTOTYPE)
    figure = judged.plot()
    assert isinstance(figure, matplotlib.figure.Figure)
    assert any(line.get_gid() == GATE_GID for line in figure.axes[0].get_lines())
    own, (left, right) = plt.subplots(1, 2)
    drawn = judged.plot(ax=right)
    assert drawn is own and not left.get_lines() and any(line.get_gid() == GATE_GID for line in right.get_lines())
    target = tmp_path / "critical.png"
    assert isinstance(judged.plot(target), matplotlib.figure.Figure) and target.stat().st_size > 0
    swept = hydrocreep.sweep(PROTOTYPE, {"transformer.rotor_inertia": "0.005..0.03 kg*m^2"})
    _, axes = plt.subplots()
    assert swept.plot(ax=axes) is axes.figure and axes.get_lines()
    run = hydrocreep.simulate(PROTOTYPE, duration="0.2 s")
    assert isinstance(run.plot(), matplotlib.figure.Figure)
    with pytest.raises(ArgumentError, match=r"^path: "):
        judged.plot(3)
    plt.close("all")


def test_advice_is_keyed_by_point_name_as_the_frames_are() -> None:
    """``judged.advice`` has the index of ``to_dataframe()``: the point names (it was keyed by
    the points' positions, 0 and 1)."""
    judged = hydrocreep.judge(PROTOTYPE)
    # low-flow creeps; rated is stable with its margins met and fails by cannot-start alone: it
    # is advised where its rotor starts at every angle
    assert set(judged.advice) == {"low-flow", "rated"}
    creeping, starting = judged.advice["low-flow"], judged.advice["rated"]
    assert creeping[0].reaches_gate and judged.advice_of(0) == creeping and judged.advice_of(1) == starting


def test_reprs_and_html_in_display_units() -> None:
    """The reprs give a boundary and a rating in the units a rig reads (the sweep's boundary at
    31.07 L/min was 0.000518, in m^3/s); the HTML view heads each column with its unit."""
    pytest.importorskip("pandas")
    swept = hydrocreep.sweep(PROTOTYPE, {"load_flow": "10..50 L/min"}, fidelity="linear")
    # the prototype's low-flow point stops creeping at its lowest stable flow, 31.07 L/min (the
    # judge table's Q_BL, computed by Eq. 36; the sweep locates it by root finding)
    assert repr(swept).endswith("creeps below, stable above 31.07 L/min>")
    judged = hydrocreep.judge(PROTOTYPE)
    page = judged._repr_html_()
    assert page.startswith("<p><code>&lt;DesignJudgement") and "<th>supply_pressure [MPa]</th>" in page
    assert "<th>low-flow</th>" in page and "<th>load_flow [L/min]</th>" in page


def test_fit_breakaway_time_with_its_unit() -> None:
    """``breakaway_time="50 ms"`` is 0.05 s, as ``--breakaway-time`` takes it; "auto" stays a word."""
    from hydrocreep.studies.fit import _si_breakaway_time

    assert _si_breakaway_time("50 ms") == 0.05 and _si_breakaway_time(50 * ureg.ms) == 0.05
    assert _si_breakaway_time("auto") == "auto" and _si_breakaway_time(0.05) == 0.05
    with pytest.raises(ArgumentError, match="or 'auto'"):
        _si_breakaway_time("soon")


def test_a_runs_plot_is_titled_with_its_design() -> None:
    """``run.plot()`` names the design in its title (the title began with an empty name)."""
    pytest.importorskip("matplotlib")
    run = hydrocreep.simulate(PROTOTYPE, duration="0.2 s")
    assert run.design == "BIT swash-plate-rotating prototype"
    title = run.plot().axes[0].get_title()
    assert title.startswith("BIT swash-plate-rotating prototype")

"""Load changes in the numerical engine (hydrocreep.engines.numerical): with the averaged displacements and
Coulomb friction its step response is the exact engine's closed form (hydrocreep.engines.exact,
each phase of Eq. 18 and the stick's exponential); a sharp Stribeck curve keeps the step-down
floor of the linear model (docs/derivations.md, section 13); the demand's schedule."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
from hydrocreep.engines.load_changes import undershoot_factor
from hydrocreep.engines.numerical import DemandSchedule, Friction, Load, simulate_numerically
from hydrocreep.errors import InputError
from reference_machine import Machine

RATED = 40 / 60000   # [m^3/s]


def rated() -> tuple[Machine, SlideSystem]:
    machine = Machine(Q_B=RATED)
    return machine, SlideSystem.from_design(*machine.inputs())


def floor_flow(machine: Machine, system: SlideSystem) -> float:
    """The step-down floor of the linear model from the rated steady state: the flow whose new
    steady speed is omega_1 M / (1 + M) (docs/derivations.md, section 13); omega_0 is affine in
    Q_B (Eq. 17), so from the reference machine's steady states at two flows."""
    M = float(undershoot_factor(system.damping_ratio))
    omega_1 = machine.steady(RATED)[0]
    slope = (omega_1 - machine.steady(0.0)[0]) / RATED
    return (omega_1 * M / (1 + M) - machine.steady(0.0)[0]) / slope


@pytest.mark.parametrize("cavitation", ["cavity", "clamp"])
@pytest.mark.parametrize("fraction", [0.25, 0.75, 1.25])
@pytest.mark.parametrize("over", [0.0, 0.02])
def test_an_averaged_coulomb_step_or_ramp_is_the_exact_engines(cavitation: str, fraction: float, over: float) -> None:
    # a ramp of 20 ms, a third of the natural period: the exact engine's closed form of a ramp
    # (docs/derivations.md, section 16) against the numerical engine's piecewise-linear demand
    machine, system = rated()
    flow = fraction * floor_flow(machine, system)
    exact = simulate_stick_slip(system, 0.6, cavitation, steady_start=True, load_steps=[(0.05, flow, over)])
    numerical = simulate_numerically(system, 0.6, cavitation=cavitation, steady_start=True,
                                     load_changes=[(0.05, flow, over)])
    (time, new_flow, lowest, stops, ramp), = numerical.load_changes
    (_, _, exact_lowest, exact_stops, _), = exact.load_change_responses()
    assert (time, new_flow, ramp) == (0.05, flow, over)
    assert stops == exact_stops
    if over == 0:
        assert (stops > 0) == (fraction < 1)
    # integration error at rtol 1e-10 over ~9 cycles, as the engines' agreement from breakaway
    # (tests/test_simulation.py): 1e-9 s on the stops, 1e-6 of the steady speed on the speed
    assert numerical.stop_times == pytest.approx(exact.stop_times, rel=0, abs=1e-9)
    assert lowest == pytest.approx(exact_lowest, rel=0, abs=1e-6 * system.steady_speed)


def test_the_lowest_speed_above_the_floor_is_the_first_trough() -> None:
    """omega_min = omega_2 - (omega_1 - omega_2) M (docs/derivations.md, section 13), the
    linear model's, where the response keeps P_B above 0."""
    machine, system = rated()
    flow = 1.25 * floor_flow(machine, system)
    numerical = simulate_numerically(system, 0.2, cavitation="ignore", steady_start=True,
                                     load_changes=[(0.05, flow, 0.0)])
    omega_1, omega_2 = machine.steady(RATED)[0], machine.steady(flow)[0]
    expected = omega_2 - (omega_1 - omega_2) * float(undershoot_factor(system.damping_ratio))
    # the turning point located by the engine's event: its error is the integration's, 1e-6 of
    # the steady speed; a sample-grid minimum would be off by ~omega_n^2 dt^2/2 of the swing
    assert numerical.load_changes[0][2] == pytest.approx(expected, rel=0, abs=1e-6 * system.steady_speed)


@pytest.mark.parametrize(("fraction", "stops"), [(0.9, True), (1.1, False)])
def test_a_sharp_stribeck_step_stops_below_the_floor_only(fraction: float, stops: bool) -> None:
    """A Stribeck curve of 1e-3 rad/s is Coulomb's above a hundred-thousandth of the speeds of
    the step, so the floor of the linear model holds: 10 % below it the rotor stops, above it not."""
    machine, system = rated()
    flow = fraction * floor_flow(machine, system)
    result = simulate_numerically(system, 0.4, cavitation="ignore", friction=Friction("stribeck", 1e-3, 2.0),
                                  steady_start=True, load_changes=[(0.05, flow, 0.0)])
    assert (result.load_changes[0][3] > 0) == stops
    assert bool(result.stop_times) == stops


def test_a_stopped_rotor_restarts_when_the_breakaway_condition_holds_again() -> None:
    """Stick-slip after a stop: the stick ends at the breakaway margin, P_B back at the start pressure."""
    machine, system = rated()
    result = simulate_numerically(system, 0.6, cavitation="cavity", steady_start=True,
                                  load_changes=[(0.05, 0.25 * floor_flow(machine, system), 0.0)])
    assert result.restart_times and result.restart_times[0] > result.stop_times[0] > 0.05
    restart = list(result.time).index(result.restart_times[0])
    # the stick's solve ends at its event, located to ~4 ulps of the time: P_B to 1e-6 of itself
    assert result.pressure[restart] == pytest.approx(machine.start_pressure, rel=1e-6)


def test_the_schedule_is_piecewise_linear_and_refuses_overlapping_ramps() -> None:
    schedule = DemandSchedule.of(4e-4, [(0.3, 1e-4, 0.0), (0.1, 2e-4, 0.1)])
    # hand values: 4e-4 until 0.1 s, a ramp to 2e-4 by 0.2 s, flat, a step to 1e-4 at 0.3 s
    assert [schedule.flow(t) for t in (0.0, 0.1, 0.15, 0.2, 0.29, 0.3)] == pytest.approx(
        [4e-4, 4e-4, 3e-4, 2e-4, 2e-4, 1e-4], rel=1e-12)
    assert schedule.knots() == [0.1, 0.2, 0.3]
    with pytest.raises(InputError, match="ends after the next load change starts"):
        DemandSchedule.of(4e-4, [(0.1, 2e-4, 0.1), (0.15, 1e-4, 0.0)])
    with pytest.raises(InputError, match="throttle"):
        simulate_numerically(rated()[1], 0.1, load=Load("throttle", 1e-8), load_changes=[(0.05, 1e-4, 0.0)])


def _simulate(*args: str) -> tuple[int, dict[str, Any] | str]:
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    result = CliRunner().invoke(app, ["simulate", str(CONFIGS / "prototype.yaml"), "--format", "json", *args])
    return result.exit_code, (json.loads(result.stdout) if result.exit_code == 0 else result.output)


def test_a_piston_step_is_the_same_whatever_the_samples() -> None:
    """The summary, the load change's lowest speed and stops included, comes from the engine's
    own solution (a grid fixed by the natural period), not from the trace: exactly equal."""
    common = ("--point", "low-flow", "--model", "piston", "--from-steady", "--step", "0.05 s: 8 L/min",
              "--duration", "0.3 s")
    documents = []
    for samples in ("500", "4999"):
        code, document = _simulate(*common, "--samples", samples)
        assert code == 0, document
        assert isinstance(document, dict)
        documents.append(document["summary"])
    assert documents[0] == documents[1]
    (change,) = documents[0]["load_changes"]
    assert change["time"] == 0.05 and change["stops"] == documents[0]["stops"]


def test_a_piston_step_below_the_floor_stops_the_rotor_as_the_averaged_one_does() -> None:
    """8 L/min from 26 L/min is far below the floor (12.65 L/min, tests/test_load_changes.py):
    the piston ripple does not keep the rotor turning; the stop is in the trace as a stick."""
    code, document = _simulate("--point", "low-flow", "--model", "piston", "--from-steady", "--step",
                               "0.05 s: 8 L/min", "--duration", "0.3 s", "--trace")
    assert code == 0, document
    assert isinstance(document, dict)
    (change,) = document["summary"]["load_changes"]
    assert change["stops"] > 0 and change["lowest_speed"] == 0.0
    assert "stick" in document["trace"]["state"]


def test_the_linear_model_refuses_a_step_with_a_clear_message() -> None:
    code, output = _simulate("--model", "linear", "--step", "0.05 s: 8 L/min")
    assert code == 2 and isinstance(output, str)
    assert "linear model" in output and "Traceback" not in output


@pytest.mark.parametrize("model", ["linear", "stick-slip", "piston"])
def test_every_engine_returns_one_trace_type(model: str) -> None:
    """The state labels each engine has, and, where the engine integrates the rotor angle, the
    angle is the integral of the speed (trapezoids over the engine's own points, whose spacing
    of a 200th of a period bounds the rule's error to ~1e-5 of the angle travelled)."""
    from conftest import CONFIGS
    from hydrocreep.engines.numerical import simulate_numerically
    from hydrocreep.studies.simulate import run_simulation

    run = run_simulation(str(CONFIGS / "prototype.yaml"), model=model, duration=0.2)
    expected = {"linear": ["speed", "load_pressure"], "stick-slip": ["speed", "load_pressure", "cavity_volume"],
                "piston": ["speed", "load_pressure", "cavity_volume", "rotor_angle"]}[model]
    assert run.trace.state_labels == expected
    assert run.trace.engine == {"linear": "linear", "stick-slip": "exact", "piston": "numerical"}[model]
    assert run.trace.speed is run.speed and run.trace.time.shape == run.state.shape
    if model == "piston":
        _, system = rated()
        result = simulate_numerically(system, 0.1, cavitation="cavity").trace_result()
        order = np.argsort(result.time, kind="stable")
        travelled = float(np.trapezoid(result.speed[order], result.time[order]))
        assert result.rotor_angle is not None
        assert result.rotor_angle[order][-1] - result.rotor_angle[order][0] == pytest.approx(travelled, rel=1e-5)


def test_the_stops_after_a_step_are_marked_in_the_plot(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each stop the engine found is a marker at its instant, on the speed's zero."""
    pytest.importorskip("matplotlib", reason="plots need the [plot] extra")
    from typer.testing import CliRunner

    import hydrocreep.report.plots
    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    figures: list[Any] = []
    monkeypatch.setattr(hydrocreep.report.plots, "_save", lambda figure, path, *_: figures.append(figure))
    args = ["simulate", str(CONFIGS / "prototype.yaml"), "--point", "low-flow", "--model", "piston", "--from-steady",
            "--step", "0.05 s: 8 L/min", "--duration", "0.3 s"]
    result = CliRunner().invoke(app, [*args, "--plot", "x.png"])
    assert result.exit_code == 0, result.output
    document = json.loads(CliRunner().invoke(app, [*args, "--format", "json"]).stdout)
    markers = [line for line in figures[0].axes[0].lines if line.get_gid() == "stop"]
    assert len(markers) == 1
    x, y = markers[0].get_data()
    assert len(x) == document["summary"]["stops"] > 0 and not np.any(y)
    assert all(x > 50.0)   # [ms]: after the step

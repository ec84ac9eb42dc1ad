"""Time response: the exact and numerical engines against the closed form, against each other and
against the judge; creep period and stick time from docs/derivations.md, section 6; the discrete pistons;
a peer check of the step metrics with scipy.signal."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import signal
from scipy.optimize import brentq
from typer.testing import CliRunner

from conftest import CONFIGS, DEG, low_flow_point, prototype_fluid, prototype_transformer
from hydrocreep.cli.app import app
from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
from hydrocreep.engines.numerical import Friction, Load, PistonLayout, piston_displacements, simulate_numerically
from hydrocreep.model import dynamics
from hydrocreep.model.assessment import Verdict, assess_points
from hydrocreep.model.design import OperatingConditions
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.simulate import run_simulation

TWO_PI = 2 * math.pi


def system(**changes: object) -> SlideSystem:
    conditions = {k: changes.pop(k) for k in ("swash_angle", "supply_pressure", "load_flow") if k in changes}
    return SlideSystem.from_design(prototype_transformer(**changes), prototype_fluid(), low_flow_point(**conditions))


def closed_form_speed(s: SlideSystem, t: np.ndarray) -> np.ndarray:
    return dynamics.sliding_speed(t, s.natural_frequency, s.damping_ratio, s.steady_speed,
                                  s.impulse_torque / s.rotor_inertia)


def first_stop_by_sampling(s: SlideSystem) -> float:
    """First zero of the closed-form speed, found independently: dense samples, then brentq."""
    period = TWO_PI / s.natural_frequency
    t = np.linspace(1e-9, 3 * period, 300_001)
    w = closed_form_speed(s, t)
    k = int(np.nonzero((w[:-1] > 0) & (w[1:] <= 0))[0][0])
    return brentq(lambda x: float(closed_form_speed(s, np.array(x))), t[k], t[k + 1], xtol=1e-15)


@pytest.mark.parametrize("engine", ["exact", "numerical"])
def test_stick_slip_equals_the_closed_form_until_the_first_stop(engine: str) -> None:
    s = system()
    t_stop = first_stop_by_sampling(s)
    times = np.linspace(0, t_stop * (1 - 1e-9), 5001)
    if engine == "exact":
        speed, _, _ = simulate_stick_slip(s, 1.2 * t_stop, "ignore").trace(times)
    else:
        result = simulate_numerically(s, 0.999 * t_stop, cavitation="ignore", rtol=1e-12)
        times, speed = result.time, result.speed  # compared at the integrator's own steps
    reference = closed_form_speed(s, times)
    # required agreement 1e-8 of the speed scale; DOP853 at rtol 1e-12 reaches ~1e-10
    assert np.max(np.abs(speed - reference)) <= 1e-8 * np.max(np.abs(reference))


def test_exact_and_numerical_engines_agree_through_many_cycles() -> None:
    s = system()
    for cavitation in ("ignore", "clamp"):
        exact = simulate_stick_slip(s, 0.4, cavitation)
        numerical = simulate_numerically(s, 0.4, cavitation=cavitation)
        assert np.allclose(exact.stop_times, numerical.stop_times, rtol=0, atol=1e-9)
        assert np.allclose(exact.restart_times, numerical.restart_times, rtol=0, atol=1e-9)
        speed, pressure, _ = exact.trace(numerical.time)
        # integration error over ~6 cycles at rtol 1e-10
        assert np.max(np.abs(speed - numerical.speed)) < 1e-6 * s.steady_speed
        assert np.max(np.abs(pressure - numerical.pressure)) < 1e-6 * abs(s.start_pressure)


def test_creep_period_and_stick_time_follow_from_the_stick_phase() -> None:
    s = system()
    # slide: from the start state to the first zero of the closed-form speed
    t_slide = first_stop_by_sampling(s)
    acceleration = float(dynamics.sliding_acceleration(t_slide, s.natural_frequency, s.damping_ratio,
                                                       s.steady_speed, s.impulse_torque / s.rotor_inertia))
    P_stop = float(s.pressure_for(0.0, acceleration))
    # stick: beta V0 P_B' = -C_s b P_B/(2 pi mu) - Q_B, from P_stop down to the start pressure
    tau = TWO_PI * s.viscosity * s.compressibility * s.fluid_volume / (s.leakage_coefficient * s.b)
    P_inf = -TWO_PI * s.viscosity * s.load_flow / (s.leakage_coefficient * s.b)
    t_stick = tau * math.log((P_stop - P_inf) / (s.start_pressure - P_inf))
    spec = load_spec(CONFIGS / "prototype.yaml").spec
    summary = run_simulation(spec, point="low-flow", model="stick-slip", cavitation="ignore", duration=0.7).summary
    assert summary.verdict == "creeps" and summary.stops == 10
    # rel 1e-9: the engine locates switching instants to ~1e-13 s, brentq here to 1e-15 s
    assert summary.creep_period == pytest.approx(t_slide + t_stick, rel=1e-9)
    assert summary.stick_fraction == pytest.approx(t_stick / (t_slide + t_stick), rel=1e-9)
    assert summary.creep_period == pytest.approx(0.0646, abs=5e-4)  # "creeps every ~65 ms"


def random_designs(count: int, seed: int = 7):
    rng = np.random.default_rng(seed)
    designs = []
    while len(designs) < count:
        changes = {
            "rotor_inertia": float(np.exp(rng.uniform(math.log(1e-3), math.log(0.3)))),
            "fluid_volume": float(np.exp(rng.uniform(math.log(2e-4), math.log(5e-3)))),
            "leakage_coefficient": float(np.exp(rng.uniform(math.log(1e-9), math.log(2e-7)))),
            "coulomb_friction_torque": float(rng.uniform(0.5, 20)) if rng.random() < 0.5 else None,
            "swash_angle": float(rng.uniform(30, 100)) * DEG,
            "supply_pressure": float(rng.uniform(9e6, 25e6)),
            "load_flow": float(rng.uniform(1, 80)) / 60000,
        }
        conditions = {k: changes[k] for k in ("swash_angle", "supply_pressure", "load_flow")}
        transformer = prototype_transformer(**{k: v for k, v in changes.items() if k not in conditions})
        judged = assess_points(transformer, prototype_fluid(), low_flow_point(**conditions))
        if judged.verdict() in (Verdict.STABLE, Verdict.CREEPS) and float(judged.damping_ratio) < 1:
            designs.append((changes, judged))
    return designs


@pytest.mark.slow
def test_simulated_creep_agrees_with_the_judge_on_random_designs() -> None:
    # Excluded band: |margin - 1| < 1e-6. There the trough of omega lies within ~1e-6 omega_0 of
    # zero; the judge decides from Z vs Z0 (both to ~1e-12), the simulation from whether the
    # closed form changes sign, so both are exact well inside the band - it only keeps rounding
    # from deciding a tangency.
    checked = 0
    for changes, judged in random_designs(300):
        if abs(float(judged.margin) - 1) < 1e-6:
            continue
        s = system(**changes)
        first_trough = 1.2 * TWO_PI / (s.natural_frequency * math.sqrt(1 - s.damping_ratio**2))
        simulated = simulate_stick_slip(s, first_trough, "ignore")
        assert bool(simulated.stop_times) == (judged.verdict() is Verdict.CREEPS), changes
        checked += 1
    assert checked >= 290


def test_numerical_engine_agrees_with_the_judge_near_the_critical_line() -> None:
    s = system()
    Q_BL = float(assess_points(prototype_transformer(), prototype_fluid(), low_flow_point()).lowest_stable_flow)
    for factor, creeps in [(0.999, True), (1.001, False)]:
        near = system(load_flow=Q_BL * factor)
        result = simulate_numerically(near, 1.2 * TWO_PI / near.natural_frequency, cavitation="ignore", rtol=1e-12)
        assert bool(result.stop_times) is creeps
    assert s.natural_frequency > 0


def layout(N: int, swash: float = 30 * DEG) -> PistonLayout:
    # the same total piston area as the prototype's 9 pistons, spread over N
    return PistonLayout(N, math.pi * 0.02**2 / 4 * 9 / N, 0.035 * math.tan(15 * DEG), 120 * DEG, 120 * DEG,
                        120 * DEG, swash)


@pytest.mark.slow
@pytest.mark.parametrize("N, swash", [(9, 30), (7, 55), (11, 80), (9, 100)])
def test_piston_displacements_average_to_eq_1(N: int, swash: float) -> None:
    s = system(swash_angle=swash * DEG)
    phi = np.linspace(0, TWO_PI, 400_001)[:-1]
    D_A, D_B = piston_displacements(layout(N, swash * DEG), phi)
    # the instantaneous displacement jumps as pistons cross port edges; a uniform grid of
    # 400,000 points misplaces each of the 2N jumps by < half a step: relative error < 1e-5
    assert D_A.mean() * TWO_PI == pytest.approx(s.a * 9 / 9, rel=1e-5)
    assert D_B.mean() * TWO_PI == pytest.approx(s.b, rel=1e-5)
    assert np.ptp(D_A) > 0  # and it does ripple


def test_piston_model_converges_to_the_averaged_model() -> None:
    s = system()
    exact = simulate_stick_slip(s, 0.05, "ignore")
    deviations = []
    for N in (9, 27, 81):
        result = simulate_numerically(s, 0.05, layout=layout(N), cavitation="ignore")
        speed, _, _ = exact.trace(result.time)
        deviations.append(np.max(np.abs(result.speed - speed)) / s.steady_speed)
    assert deviations[0] > deviations[1] > deviations[2]
    assert deviations[2] < 0.02


@pytest.mark.slow
def test_step_metrics_agree_with_scipy_signal() -> None:
    # a better-damped design, so that the response settles within the simulation
    spec = load_spec(CONFIGS / "prototype.yaml").spec
    spec = spec.model_copy(update={"transformer": spec.transformer.model_copy(update={
        "loss_coefficients": spec.transformer.loss_coefficients.model_copy(update={"leakage": 1e-7})})})
    s = SlideSystem.from_design(spec.transformer_design(), spec.fluid_properties(), low_flow_point())
    summary = run_simulation(spec, point="rated", model="linear", duration=3.0).summary
    assert 0.1 < s.damping_ratio < 0.9
    rated = SlideSystem.from_design(spec.transformer_design(), spec.fluid_properties(),
                                    low_flow_point(load_flow=40 / 60000))
    wn, zeta, w0, s0 = rated.natural_frequency, rated.damping_ratio, rated.steady_speed, rated.impulse_torque / rated.rotor_inertia
    # omega(s) = (s0 s + wn^2 w0)/(s^2 + 2 zeta wn s + wn^2) x (1/s): a step response
    t = np.linspace(0, 3.0, 600_001)
    _, response = signal.step(signal.lti([s0, wn * wn * w0], [1, 2 * zeta * wn, wn * wn]), T=t)
    peak = int(np.argmax(response))
    outside = np.nonzero(np.abs(response - w0) > 0.02 * w0)[0]
    dt = t[1] - t[0]
    assert summary.peak_speed == pytest.approx(response[peak], rel=1e-6)
    assert summary.overshoot == pytest.approx((response[peak] - w0) / w0, rel=1e-5)  # a fraction, SI
    assert summary.peak_time == pytest.approx(t[peak], abs=dt)
    assert summary.settling_time == pytest.approx(t[outside[-1] + 1], abs=2 * dt)


def test_stribeck_friction_with_a_sharp_curve_behaves_like_coulomb() -> None:
    s = system(coulomb_friction_torque=None)
    coulomb = simulate_stick_slip(s, 0.2, "ignore")
    sharp = simulate_numerically(s, 0.2, friction=Friction("stribeck", 1e-3, 2.0), cavitation="ignore")
    # the friction falls to the Coulomb level within ~1e-3 rad/s: the impulse of Eq. 14 again
    assert len(sharp.stop_times) == len(coulomb.stop_times)
    assert sharp.stop_times[0] == pytest.approx(coulomb.stop_times[0], rel=1e-3)
    smooth = simulate_numerically(s, 0.2, friction=Friction("stribeck", 50.0, 2.0), cavitation="ignore")
    assert len(smooth.stop_times) != len(coulomb.stop_times) or smooth.stop_times[0] != pytest.approx(
        coulomb.stop_times[0], rel=1e-3)


def test_throttle_load_settles_where_eq_10_and_12_balance() -> None:
    s = system(rotor_inertia=0.2, leakage_coefficient=3e-7)
    K = (26 / 60000) / math.sqrt(4e6)
    result = simulate_numerically(s, 4.0, load=Load("throttle", K), cavitation="clamp")
    # steady state by hand: omega from Eq. 12 with omega' = 0, and Eq. 10 with Q_B = K sqrt(P_B)
    def residual(P: float) -> float:
        omega = (s.a * s.supply_pressure * (1 - s.mechanical_loss) - s.b * P * (1 + s.mechanical_loss)) / (
            s.viscous_loss * s.viscosity * (s.a + s.b))
        return omega * s.b / TWO_PI - s.leakage_coefficient * s.b * P / (TWO_PI * s.viscosity) - K * math.sqrt(P)

    P_ss = brentq(residual, 1.0, s.a * s.supply_pressure / s.b)
    assert result.pressure[-1] == pytest.approx(P_ss, rel=1e-4)


def test_judge_startup_pressure_matches_the_simulated_minimum() -> None:
    judged = assess_points(prototype_transformer(), prototype_fluid(), low_flow_point())
    simulated = simulate_stick_slip(system(), 0.03, "ignore")
    _, pressure, _ = simulated.trace(np.linspace(0, 0.03, 300_001))
    # the judge takes the first extremum analytically; the sampled minimum is at most a
    # sampling step's curvature above it (~1e-7 relative)
    assert float(judged.startup_min_load_pressure) == pytest.approx(pressure.min(), rel=1e-6)
    assert float(judged.startup_min_load_pressure) == pytest.approx(-3.86e6, rel=1e-3)  # "about -3.8 MPa"


def simulate_cli(*arguments: str):
    return CliRunner().invoke(app, ["simulate", *arguments])


def test_cli_summary_json_keys_and_clamp_note(tmp_path) -> None:
    result = simulate_cli(str(CONFIGS / "prototype.yaml"), "--format", "json", "--duration", "200 ms",
                          "--cavitation", "clamp")
    summary = json.loads(result.stdout)["summary"]
    for key in ("steady_speed", "peak_speed", "overshoot", "peak_time", "settling_time", "stops", "creep_period",
                "stick_fraction", "mean_speed", "verdict"):
        assert key in summary
    assert summary["verdict"] == "stable" and summary["creep_period"] is None and summary["clamped_time"] > 0
    assert summary["judge_verdict"] == "creeps" and any("does not creep" in w for w in summary["warnings"])
    ignore = json.loads(simulate_cli(str(CONFIGS / "prototype.yaml"), "-f", "json", "--cavitation", "ignore",
                                     "--duration", "0.2s").stdout)["summary"]
    assert ignore["verdict"] == "creeps" and ignore["agrees_with_judge"] is True
    # the spec's constant-flow load keeps its flow: by default the cavity model, which creeps
    cavity = json.loads(simulate_cli(str(CONFIGS / "prototype.yaml"), "-f", "json", "--duration", "0.2s").stdout)
    assert cavity["summary"]["cavitation"] == "cavity" and cavity["summary"]["verdict"] == "creeps"
    assert not any("does not creep" in w for w in cavity["summary"]["warnings"])


def test_cli_csv_trace_and_bad_input(tmp_path) -> None:
    target = tmp_path / "trace.csv"
    result = simulate_cli(str(CONFIGS / "prototype.yaml"), "--csv", str(target), "--samples", "101",
                          "--duration", "0.1 s", "--cavitation", "ignore")
    assert result.exit_code == 0
    lines = target.read_text().splitlines()
    assert lines[0] == "time [s],speed [rad/s],load_pressure [Pa],state,cavity_volume [m^3]" and len(lines) == 102
    assert {line.split(",")[3] for line in lines[1:]} <= {"slide", "stick", "clamp"}
    assert simulate_cli(str(CONFIGS / "prototype.yaml"), "--duration", "0.1").exit_code == 2
    assert simulate_cli(str(CONFIGS / "prototype.yaml"), "--point", "nope").exit_code == 2
    no_start = json.loads(simulate_cli(str(CONFIGS / "light-rotor.yaml"), "--point", "low-supply", "-f", "json").stdout)
    assert no_start["summary"]["verdict"] == "no-breakaway"


def test_cli_json_trace_starts_in_the_start_state() -> None:
    result = simulate_cli(str(CONFIGS / "prototype.yaml"), "-f", "json", "--trace", "--samples", "11",
                          "--duration", "5 ms", "--cavitation", "ignore")
    trace = json.loads(result.stdout)["trace"]
    assert set(trace) == {"t", "omega", "P_B", "state", "V_c"} and len(trace["t"]) == 11
    s = system()
    assert trace["omega"][0] == 0.0
    # the start pressure gives Eq. 12 the impulse (T_s - T_c)/J with the spec's T_c = 2 N*m
    assert trace["P_B"][0] == pytest.approx(float(s.pressure_for(0.0, (30.1 - 2.0) / 0.01)), rel=1e-12)


def test_throttle_coefficient_given_directly_or_by_a_rated_pair() -> None:
    from hydrocreep.specfile.loader import parse_spec
    from hydrocreep.specfile.problems import SpecError

    base = (CONFIGS / "prototype.yaml").read_text()
    pair = parse_spec(base + "simulation:\n  load: {model: throttle, rated_flow: 26 L/min, rated_pressure: 4 MPa}\n")
    # K = Q / sqrt(P) = (26/60000 m^3/s) / sqrt(4e6 Pa) = 2.1667e-7 m^3/s/Pa^0.5
    assert pair.spec.simulation.load.throttle_coefficient == pytest.approx(26 / 60000 / 2000, rel=1e-15)
    given = parse_spec(base + "simulation:\n  load: {model: throttle, coefficient: 1.3 L/min/bar^0.5}\n")
    # 1.3 L/min / sqrt(1e5 Pa) = 2.1667e-5 m^3/s / 316.23 = 6.8516e-8 m^3/s/Pa^0.5
    assert given.spec.simulation.load.throttle_coefficient == pytest.approx(1.3 / 60000 / math.sqrt(1e5), rel=1e-14)
    for load in ("{model: throttle}", "{model: throttle, coefficient: 1e-7 m^3/s/Pa^0.5, rated_flow: 26 L/min}",
                 "{model: throttle, coefficient: 1e-7 m^3/s}"):
        with pytest.raises(SpecError):
            parse_spec(base + f"simulation:\n  load: {load}\n")


def test_invalid_friction_is_refused_with_a_reason(tmp_path) -> None:
    """T_c = 31 N*m above T_s = 30.1 N*m leaves no breakaway impulse (Eq. 14): the start-up is
    refused at the line of the Coulomb torque; from the steady state no breakaway is needed."""
    spec = tmp_path / "bad.yaml"
    text = (CONFIGS / "prototype.yaml").read_text().replace("coulomb_friction_torque: 2 N*m",
                                                            "coulomb_friction_torque: 31 N*m")
    spec.write_text(text)
    result = simulate_cli(str(spec))
    line = next(n for n, row in enumerate(text.splitlines(), start=1) if "coulomb_friction_torque" in row)
    assert result.exit_code == 2 and f"bad.yaml:{line}: transformer.coulomb_friction_torque:" in result.stderr
    assert "invalid-friction" in result.stderr
    assert simulate_cli(str(spec), "--from-steady").exit_code == 0


@pytest.mark.parametrize("N", [5, 7, 9, 12, 13])
@pytest.mark.parametrize("swash", [10.0, 30.0, 75.0])
def test_fast_piston_ports_equal_the_piston_sum(N: int, swash: float) -> None:
    """PistonPorts (segment coefficients) against the piston-by-piston sum: 1e-12 of the
    largest displacement, over many turns and beside every port edge (the rounding of the two
    sums; a membership decided differently at an edge would show as a jump of a whole
    piston's share)."""
    from hydrocreep.engines.numerical import PistonPorts

    L = layout(N, swash * DEG)
    fast = PistonPorts(L)
    rng = np.random.default_rng(N)
    edges = np.array([-60, 60, 120, 240]) * DEG
    beside = (edges[:, None] - 2 * np.pi * np.arange(N)[None, :] / N).ravel()
    phi = np.concatenate([rng.uniform(0, 40 * np.pi, 2_000), beside + 1e-7, beside - 1e-7 + 2 * np.pi])
    D_A, D_B = piston_displacements(L, phi)
    ours = np.array([fast(float(p)) for p in phi])
    scale = max(np.max(np.abs(D_A)), np.max(np.abs(D_B)))
    assert np.max(np.abs(ours[:, 0] - D_A)) < 1e-12 * scale
    assert np.max(np.abs(ours[:, 1] - D_B)) < 1e-12 * scale


@pytest.mark.parametrize("config, point, cavitation", [("prototype.yaml", 0, "ignore"), ("light-rotor.yaml", 1, "clamp")])
@pytest.mark.slow
def test_piston_model_stopping_at_each_transition_equals_stepping_over_them(config: str, point: int,
                                                                            cavitation: str) -> None:
    """The fast path (integration stopped at every piston-port transition, the segment's smooth
    formula continued up to it) against stepping over the transitions with steps of an eighth
    of a piston pitch (the engine as it was), sampled 20 times finer: the speed at the fast
    path's samples agrees to 1e-6 of the peak (3-5e-7 measured, mostly the linear interpolation
    of the reference), stop and restart times to 1e-7 s. The light rotor at test-40 creeps and
    cavitates, so every switching of the stick-slip model is crossed."""
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(CONFIGS / config).spec
    chosen = spec.operating_points[point]
    conditions = OperatingConditions(chosen.swash_angle, chosen.supply_pressure, chosen.load_flow)
    system = SlideSystem.from_design(spec.transformer_design(), spec.fluid_properties(), conditions)
    t = spec.transformer
    L = PistonLayout(t.pistons, math.pi * t.piston_diameter**2 / 4, t.pitch_radius * math.tan(t.swash_inclination),
                     t.port_wrap_angles.A, t.port_wrap_angles.B, t.port_wrap_angles.T, chosen.swash_angle)
    fast = simulate_numerically(system, 0.3, layout=L, cavitation=cavitation)
    stepped = simulate_numerically(system, 0.3, layout=L, cavitation=cavitation, locate_transitions=False,
                                   samples_per_period=4_000)
    reference = np.interp(fast.time, *sorted_trace(stepped))
    assert np.max(np.abs(fast.speed - reference)) < 1e-6 * np.max(np.abs(stepped.speed))
    assert len(fast.stop_times) == len(stepped.stop_times)
    assert np.allclose(fast.stop_times, stepped.stop_times, rtol=0, atol=1e-7)
    assert np.allclose(fast.restart_times, stepped.restart_times, rtol=0, atol=1e-7)
    assert fast.clamped_time == pytest.approx(stepped.clamped_time, abs=1e-7)


def sorted_trace(result: object) -> tuple[np.ndarray, np.ndarray]:
    order = np.argsort(result.time, kind="stable")  # type: ignore[attr-defined]
    return result.time[order], result.speed[order]  # type: ignore[attr-defined]


@pytest.mark.parametrize("N", range(5, 14))
def test_a_port_spanning_half_a_turn_has_the_classic_flow_ripple(N: int) -> None:
    """An ordinary two-port machine: port A spans half a turn between the dead centres
    (swash angle 90 deg puts them at its edges). Its displacement ripple (max - min)/max is
    1 - cos(90 deg/N) for odd N and 1 - cos(180 deg/N) for even N (the textbook result), to
    1e-12: the extremes are taken exactly, per segment of the piston pattern, where the
    displacement is p sin + q cos (at a stationary point inside, or at an end)."""
    import math as m

    from hydrocreep.engines.numerical import PistonPorts

    L = PistonLayout(N, 1e-4, 0.01, m.pi, 0.1, 0.1, m.pi / 2)
    ports = PistonPorts(L)
    bounds = [*ports.starts, ports.pitch]
    values = []
    for (low, high), (p_A, q_A, _, _) in zip(itertools.pairwise(bounds), ports.coefficients):
        candidates = [low, high]
        stationary = m.atan2(p_A, q_A)
        for k in range(-3, 4):
            x = stationary + k * m.pi
            if low < x < high:
                candidates.append(x)
        values += [p_A * m.sin(x) + q_A * m.cos(x) for x in candidates]
    # the piston sum agrees with the segment formula inside the segments (the reference for
    # the ripple is the textbook formula below, not either implementation)
    inside = np.array([0.5 * (low + high) for low, high in itertools.pairwise(bounds)])
    D_A, _ = piston_displacements(L, inside)
    formula = np.array([p_A * m.sin(x) + q_A * m.cos(x) for x, (p_A, q_A, _, _) in zip(inside, ports.coefficients)])
    assert np.allclose(D_A, formula, rtol=1e-12, atol=0)
    top, bottom = max(values), min(values)
    expected = 1 - m.cos(m.pi / (2 * N)) if N % 2 else 1 - m.cos(m.pi / N)
    assert (top - bottom) / top == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("angle_degrees", [0.0, 25.0, 31.0, 39.0])
def test_a_start_angle_breaks_away_in_its_own_start_state(angle_degrees: float) -> None:
    """From any rotor angle the pistons' own torque at breakaway leaves the impulse T_s - T_c:
    the speed leaves zero with the acceleration (T_s - T_c)/J, to 1e-3 over the first 2 us
    (over 0.1 ms the falling load pressure already adds 1 %)."""
    from hydrocreep.engines.exact import SlideSystem

    system = SlideSystem.from_design(prototype_transformer(), prototype_fluid(), low_flow_point())
    result = simulate_numerically(system, 2e-6, layout=layout(9, 30 * DEG), cavitation="clamp",
                                  start_angle=angle_degrees * DEG)
    order = np.argsort(result.time, kind="stable")
    t, w = result.time[order], result.speed[order]
    assert w[-1] / t[-1] == pytest.approx(system.impulse_torque / system.rotor_inertia, rel=1e-3)


@pytest.mark.slow
def test_the_worst_angle_search_finds_a_creeping_angle_that_a_dense_grid_finds() -> None:
    from hydrocreep.engines.fidelity import piston_start, worst_angle
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(CONFIGS / "prototype.yaml").spec
    inputs = spec.point_inputs(1)
    pitch = 2 * math.pi / 9
    dense = [piston_start(*inputs, pitch * k / 16) for k in range(16)]
    angle, stops, trough = worst_angle(*inputs)
    assert stops == any(s for s, _ in dense)
    assert trough <= min(t for _, t in dense) + 1e-9
    assert 0.0 <= angle < pitch


def test_no_breakaway_at_an_angle_whose_pistons_cannot_overcome_the_friction() -> None:
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.errors import InputError

    system = SlideSystem.from_design(prototype_transformer(), prototype_fluid(), low_flow_point())
    with pytest.raises(InputError, match="does not break away there"):
        simulate_numerically(system, 0.01, layout=layout(9, 30 * DEG), start_angle=15 * DEG)


@pytest.mark.slow
def test_simulate_start_and_worst_angle_options() -> None:
    runner = CliRunner()
    prototype = str(CONFIGS / "prototype.yaml")
    chosen = runner.invoke(app, ["simulate", prototype, "--model", "piston", "--point", "rated", "--duration", "0.2 s",
                                 "--start-angle", "30 deg", "-f", "json"])
    assert chosen.exit_code == 0, chosen.output
    assert json.loads(chosen.stdout)["summary"]["start_angle"] == pytest.approx(math.radians(30))
    worst = runner.invoke(app, ["simulate", prototype, "--model", "piston", "--point", "rated", "--duration", "0.2 s",
                                "--worst-angle", "-f", "json"])
    assert worst.exit_code == 0 and 0 <= json.loads(worst.stdout)["summary"]["start_angle"] < 2 * math.pi / 9
    assert runner.invoke(app, ["simulate", prototype, "--start-angle", "5 deg"]).exit_code == 2
    assert runner.invoke(app, ["simulate", prototype, "--model", "piston", "--start-angle", "15 deg"]).exit_code == 2


@pytest.mark.parametrize("load", ["load: {type: throttle, rated_flow: 30 L/min, rated_pressure: 3 MPa}\n",
                                  "simulation:\n  load: {model: throttle, rated_flow: 30 L/min, rated_pressure: 3 MPa}\n"])
def test_the_piston_model_runs_a_throttle_load(tmp_path: Path, load: str) -> None:
    """It crashed with a ZeroDivisionError in the step metrics (the steady speed of a throttle run
    was taken from a few resampled trace points); the metrics now come from the engine's own
    solution, and the steady speed is where the run ends up."""
    text = (CONFIGS / "prototype.yaml").read_text()
    if load.startswith("load:"):
        text = text.replace(", load_flow: 26 L/min", "").replace(", load_flow: 40 L/min", "")
    path = tmp_path / "throttle.yaml"
    path.write_text(text + load)
    result = CliRunner().invoke(app, ["simulate", str(path), "--model", "piston", "--duration", "0.1 s", "-f", "json",
                                      "--samples", "3"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)["summary"]
    assert summary["verdict"] in ("stable", "creeps") and summary["steady_speed"] > 0
    assert summary["min_load_pressure"] >= 0.0   # a throttle passes no flow at P_B = 0: it never goes below


def test_a_linear_run_below_the_cavitation_floor_says_it_is_outside_its_range() -> None:
    """The prototype's rated point at 10 MPa: the closed-form start-up's load pressure falls to
    -7.6 MPa (its first trough, the closed form's extremum of Eq. 12 solved for P_B), below the 0
    at which oil cavitates; a --model linear run says it is outside its range there (judge's
    note for the same case), and with cavitation ignored it does not."""
    import json

    rated = ["--point", "rated", "--model", "linear", "-f", "json"]
    found = json.loads(simulate_cli(str(CONFIGS / "prototype.yaml"), *rated).stdout)["summary"]
    assert found["min_load_pressure"] < -7e6
    assert any("cavitates at 0: it is outside its range" in note for note in _notes(found))
    ignored = json.loads(simulate_cli(str(CONFIGS / "prototype.yaml"), *rated, "--cavitation", "ignore").stdout)["summary"]
    assert not any("outside its range" in note for note in _notes(ignored))


def _notes(summary: dict) -> list[str]:
    """Every note of a simulate JSON summary, as text."""
    return [str(note) for note in summary["warnings"]]


def test_a_window_that_ends_before_the_first_stop_takes_the_start_ups_verdict() -> None:
    """The prototype at 26 L/min stops at 68.85 ms (docs/derivations.md section 11, against an
    independent integration in tests/test_cavity.py): a 60 ms run sees no stop but has not
    provably settled, so it proves no stability; its verdict is the start-up's over its own
    horizon (creeps), with a note, where it had said 'stable'. A 90 ms run sees the stop itself."""
    import json

    short = json.loads(simulate_cli(str(CONFIGS / "prototype.yaml"), "--duration", "60ms", "-f", "json").stdout)["summary"]
    assert short["stops"] == 0 and short["verdict"] == "creeps"
    assert any("ends before the start-up is decided" in note for note in short["warnings"])
    longer = json.loads(simulate_cli(str(CONFIGS / "prototype.yaml"), "--duration", "90ms", "-f", "json").stdout)["summary"]
    assert longer["stops"] >= 1 and longer["verdict"] == "creeps"
    assert not any("ends before the start-up is decided" in note for note in longer["warnings"])

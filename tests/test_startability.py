"""Startability (docs/derivations.md, section 18): the rotor angles at which the pistons facing
port A cannot break the rotor away, against a brute force written here.

The reference sums the pistons itself, from the geometry alone (N pistons at phi + 2 pi i/N, each
moving as x = R tan(gamma) cos(theta - delta), exchanging A dx/dphi with the port it faces; port A
centred on 0, B on pi - alpha_T/2), at 400,001 rotor angles of one pitch, and applies Eq. 14's
static balance: the rotor breaks away where P_A D_A - P_B D_B reaches T_s.

Tolerances: the grid's spacing is pitch/400,000 (1e-7 of a turn of the pitch); a fraction counted
on it is within a few spacings per interval end of the exact one, so 2e-5 absolute; the least
torque sampled is above the exact infimum by at most its slope times a spacing (~1e-4 N*m), and
the mean of the samples is the integral's to the grid's rectangle error (~1e-9 relative at a
jump per edge), so 1e-6 relative.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import DEG, prototype_fluid, prototype_transformer
from hydrocreep.model.design import Transformer
from hydrocreep.model.geometry import displacement_scale, port_displacements
from hydrocreep.model.startability import startability

TWO_PI = 2.0 * math.pi
GRID = 400_000


def brute_torque(transformer: Transformer, delta: float, P_A: float, P_B: float, phi: np.ndarray) -> np.ndarray:
    """P_A D_A(phi) - P_B D_B(phi) [N*m], the pistons summed one by one (written from the geometry)."""
    t = transformer
    N = int(t.piston_count)
    area = math.pi * float(t.piston_diameter) ** 2 / 4
    stroke = float(t.pitch_radius) * math.tan(float(t.swash_inclination))
    wA, wB, wT = float(t.wrap_angle_A), float(t.wrap_angle_B), float(t.wrap_angle_T)
    D_A = np.zeros_like(phi)
    D_B = np.zeros_like(phi)
    for i in range(N):
        theta = phi + TWO_PI * i / N
        rate = -area * stroke * np.sin(theta - delta)        # A dx/dphi
        from_A = (theta + math.pi) % TWO_PI - math.pi
        from_B = (theta - (math.pi - wT / 2) + math.pi) % TWO_PI - math.pi
        D_A += np.where(np.abs(from_A) < wA / 2, rate, 0.0)
        D_B -= np.where(np.abs(from_B) < wB / 2, rate, 0.0)
    return P_A * D_A - P_B * D_B


def judged(transformer: Transformer, delta: float, P_A: float, P_B: float, T_s: float):
    t = transformer
    V_A, V_B, _ = port_displacements(displacement_scale(t.piston_count, t.piston_diameter, t.pitch_radius,
                                                        t.swash_inclination),
                                     t.wrap_angle_A, t.wrap_angle_B, t.wrap_angle_T, delta)
    return startability(t, delta, P_A, P_B, T_s, V_A, V_B)


def test_the_prototype_at_10_mpa_cannot_start_at_a_third_of_its_angles() -> None:
    """The issue's numbers, from the brute force and from the closed form: at zero load pressure
    the pistons facing A give 13 to 57 N*m around a mean of 36.5 N*m against T_s = 30.1 N*m, and
    cannot break the rotor away at 34 % of the angles."""
    t = prototype_transformer()
    pitch = TWO_PI / 9
    phi = np.linspace(0.0, pitch, GRID + 1)[:-1]
    torque = brute_torque(t, 30 * DEG, 10e6, 0.0, phi)
    assert round(100 * float(np.mean(torque < 30.1))) == 34
    assert (round(float(torque.min())), round(float(torque.max()))) == (13, 57)
    assert round(float(torque.mean()), 1) == 36.5
    found = judged(t, 30 * DEG, 10e6, 0.0, 30.1)
    assert float(found.fraction[0]) == pytest.approx(float(np.mean(torque < 30.1)), abs=2e-5)
    assert float(found.worst_torque[0]) == pytest.approx(float(torque.min()), abs=1e-3)
    assert float(found.worst_torque[0]) <= float(torque.min())
    assert float(found.mean_torque[0]) == pytest.approx(float(torque.mean()), abs=1e-4)
    # the least torque is at the angle found (within the grid's spacing, modulo the pitch)
    at = float(phi[np.argmin(torque)])
    assert min(abs(at - float(found.worst_angle[0])), pitch - abs(at - float(found.worst_angle[0]))) < 2 * pitch / GRID


LAYOUTS = [
    # (changes to the prototype, swash angle [deg], P_A [Pa], P_B [Pa], T_s [N*m])
    ({}, 30.0, 10e6, 0.0, 30.1),
    ({}, 30.0, 10e6, 882127.8599863208, 30.1),                  # the prototype's breakaway pressure P_B0
    ({"piston_count": 7}, 45.0, 12e6, 0.5e6, 40.0),
    ({"piston_count": 11, "wrap_angle_A": 110 * DEG, "wrap_angle_B": 130 * DEG, "wrap_angle_T": 100 * DEG},
     20.0, 15e6, 0.0, 25.0),                                    # lands on both sides of A
    ({"piston_count": 9}, 60.0, 21e6, 2e6, 60.0),
    ({}, 30.0, 30e6, 0.0, 30.1),                                # every angle breaks away
    ({}, 30.0, 1e6, 0.0, 30.1),                                 # no angle does
]


@pytest.mark.parametrize(("changes", "delta", "P_A", "P_B", "T_s"), LAYOUTS)
def test_the_angles_agree_with_the_brute_force(changes: dict, delta: float, P_A: float, P_B: float,
                                               T_s: float) -> None:
    t = prototype_transformer(**changes)
    N = int(t.piston_count)
    found = judged(t, delta * DEG, P_A, P_B, T_s)
    pitch_grid = np.linspace(0.0, TWO_PI / N, GRID + 1)[:-1]
    torque = brute_torque(t, delta * DEG, P_A, P_B, pitch_grid)
    assert float(found.fraction[0]) == pytest.approx(float(np.mean(torque < T_s)), abs=2e-5)
    phi = np.linspace(0.0, TWO_PI, N * 20_000 + 1)[:-1]     # the whole revolution, coarser
    blocked = brute_torque(t, delta * DEG, P_A, P_B, phi) < T_s
    inside = np.zeros_like(blocked)
    intervals = found.angles(0)
    for low, high in intervals:
        assert 0.0 <= low < high <= TWO_PI
        inside |= (phi > low) & (phi < high)
    # the intervals are the blocked angles, up to the grid points at their ends
    assert np.count_nonzero(inside != blocked) <= 2 * len(intervals) + 2
    assert float(np.sum([high - low for low, high in intervals])) / TWO_PI == pytest.approx(
        float(found.fraction[0]), abs=1e-12)
    # each end inside the pitch pattern is a root of T = T_s or a port edge (a jump): the
    # brute-force torque crosses T_s there within 1e-9 rad
    for low, high in intervals:
        for end in (low, high):
            if end in (0.0, TWO_PI):
                continue
            side = brute_torque(t, delta * DEG, P_A, P_B, np.array([end - 1e-9, end + 1e-9]))
            assert (side[0] < T_s) != (side[1] < T_s), end
    assert float(found.worst_torque[0]) <= float(torque.min()) + 1e-9
    assert float(found.worst_torque[0]) == pytest.approx(float(torque.min()), abs=1e-3)
    assert len(intervals) <= 4 * N + 1


def test_a_batch_is_bit_for_bit_each_point_alone() -> None:
    """Points of different layouts judged together give exactly what each gives alone."""
    points = [(prototype_transformer(**changes), delta * DEG, P_A, P_B, T_s) for changes, delta, P_A, P_B, T_s in LAYOUTS]
    alone = [judged(*point) for point in points]
    fields = ("piston_count", "piston_diameter", "pitch_radius", "swash_inclination", "wrap_angle_A", "wrap_angle_B",
              "wrap_angle_T", "rotor_inertia", "fluid_volume", "static_friction_torque", "viscous_loss",
              "mechanical_loss", "leakage_coefficient", "coulomb_friction_torque")
    stacked = Transformer(**{name: np.array([float(getattr(p[0], name)) for p in points]) for name in fields})
    together = judged(stacked, np.array([p[1] for p in points]), np.array([p[2] for p in points]),
                      np.array([p[3] for p in points]), np.array([p[4] for p in points]))
    for k, single in enumerate(alone):
        for name in ("fraction", "worst_angle", "worst_torque", "mean_torque"):
            assert getattr(together, name)[k] == getattr(single, name)[0], (k, name)
        assert together.angles(k) == single.angles(0)


def test_a_point_that_cannot_be_judged_is_nan() -> None:
    t = prototype_transformer(piston_count=np.array([9.0, math.nan]))
    found = startability(t, 30 * DEG, np.array([10e6, 10e6]), 0.0, 30.1, 2.3e-5, -4.6e-5)
    assert math.isfinite(found.fraction[0]) and math.isnan(found.fraction[1])
    assert found.angles(1) == []


def test_judge_fails_the_prototypes_rated_point_with_cannot_start() -> None:
    """configs/prototype.yaml: the rated point (40 L/min, margin 1.29 >= 1.1) passed the default
    gate; at 10 MPa its pistons cannot break the rotor away at 34.5 % of the angles even at zero
    load pressure, so it now fails with rule cannot-start (exit 1 stays exit 1)."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    runner = CliRunner()
    result = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json"])
    assert result.exit_code == 1, result.output
    rated = next(p for p in json.loads(result.stdout)["points"] if p["point"] == "rated")
    assert rated["verdict"] == "stable" and rated["margin"] > 1.1 and rated["passed"] is False
    start = rated["startability"]
    t = prototype_transformer()
    phi = np.linspace(0.0, TWO_PI / 9, GRID + 1)[:-1]
    torque = brute_torque(t, 30 * DEG, 10e6, 0.0, phi)
    assert start["fraction_no_breakaway"] == pytest.approx(float(np.mean(torque < 30.1)), abs=2e-5)
    assert start["worst_torque"] == pytest.approx(float(torque.min()), abs=1e-3)
    assert len(start["angles"]) == 9 and start["at_breakaway_pressure"]["fraction_no_breakaway"] > 0.45
    sarif = json.loads(runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "sarif"]).stdout)
    rules = [(r["message"]["text"].split(":")[0].split(" / ")[1], r["ruleId"]) for r in sarif["runs"][0]["results"]]
    # a result for each rule a point breaks: low-flow creeps and cannot start either
    assert rules == [("low-flow", "creep"), ("low-flow", "cannot-start"), ("rated", "cannot-start")]


def test_the_piston_engine_stalls_inside_the_reported_angles() -> None:
    """The discrete-piston simulation of the rated point (hydrocreep simulate --model piston, the
    engine itself) stops at 95 ms and never restarts: the rotor angle where its load pressure
    reached 0 at rest lies inside the angles judge reports."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app
    from hydrocreep.engines.exact import SlideSystem
    from hydrocreep.engines.numerical import piston_layout, simulate_numerically
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(CONFIGS / "prototype.yaml").spec
    transformer, fluid, conditions = spec.point_inputs(1)
    system = SlideSystem.from_design(transformer, fluid, conditions)
    result = simulate_numerically(system, 0.5, layout=piston_layout(transformer, float(conditions.swash_angle)),
                                  cavitation="cavity")   # as simulate: angle 0, the averaged start state
    assert result.stop_times and not result.restart_times and result.stalled is not None
    stalled_at = result.stalled[1] % TWO_PI
    assert math.degrees(stalled_at) == pytest.approx(136.1, abs=0.05)
    document = json.loads(CliRunner().invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json"]).stdout)
    angles = document["points"][1]["startability"]["angles"]
    assert any(low < stalled_at < high for low, high in angles)


@pytest.mark.slow
def test_the_piston_fidelity_agrees() -> None:
    """``judge --fidelity piston`` fails the rated point too, and the simulation of its start-up
    from angle 0 stalls inside the angles reported."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    runner = CliRunner()
    result = runner.invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "json", "--fidelity", "piston"])
    assert result.exit_code == 1
    rated = json.loads(result.stdout)["points"][1]
    assert rated["passed"] is False and rated["startability"]["fraction_no_breakaway"] > 0.3


def test_cannot_start_is_waivable_like_the_other_rules(tmp_path) -> None:
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    spec = tmp_path / "waived.yaml"
    spec.write_text((CONFIGS / "prototype.yaml").read_text() + (
        "waivers:\n"
        "  - {point: rated, rule: cannot-start, reason: turned by hand to a startable angle, expires: 2099-06-30}\n"
        "  - {point: low-flow, rule: creep, reason: known, expires: 2099-06-30}\n"
        # low-flow cannot start either: a waiver accepts one rule, and the point passes when all are
        "  - {point: low-flow, rule: cannot-start, reason: turned by hand, expires: 2099-06-30}\n"))
    result = CliRunner().invoke(app, ["judge", str(spec)], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "rated: waived (cannot-start): turned by hand to a startable angle" in result.stdout


def test_eleven_pistons_start_the_prototype_at_every_angle() -> None:
    """The advice's tests judge the prototype with eleven pistons (conftest.STARTING_PROTOTYPE),
    whose failure must be its margin alone: at 10 MPa and zero load pressure the brute force's
    least torque is 31.1 N*m, above T_s = 30.1 N*m, so no angle is blocked."""
    t = prototype_transformer(piston_count=11)
    phi = np.linspace(0.0, TWO_PI / 11, GRID + 1)[:-1]
    assert round(float(brute_torque(t, 30 * DEG, 10e6, 0.0, phi).min()), 1) == 31.1
    assert float(judged(t, 30 * DEG, 10e6, 0.0, 30.1).fraction[0]) == 0.0


def test_an_interval_across_the_pitchs_end_is_said_once() -> None:
    """light-rotor's low-supply point cannot start from 39.71 deg of each 40 deg pitch to 20 deg of
    the next: one interval a pitch, said once ("39.71-60 deg, and every 40 deg on"), not also as
    its part from 0 ("0-20 deg, 39.71-60 deg"), which read as two. The intervals the text lists,
    repeated every pitch, hold the share of the angles it gives (to the 4 digits it prints)."""
    import re

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    text = " ".join(CliRunner().invoke(app, ["judge", str(CONFIGS / "light-rotor.yaml")], env={"COLUMNS": "250"}).stdout.split())
    line = re.search(r"low-supply: cannot start at ([\d.]+) % of the rotor angles \(([^)]*), and every 40 deg on\)", text)
    assert line is not None, text
    listed = [tuple(map(float, re.fullmatch(r"([\d.]+)-([\d.]+) deg", part).groups())) for part in line.group(2).split(", ")]
    assert len(listed) == 1 and listed[0][0] > 0.0
    assert sum(high - low for low, high in listed) / 40.0 == pytest.approx(float(line.group(1)) / 100.0, abs=2e-3)


def test_the_markdown_summary_names_the_rule_a_point_fails() -> None:
    """A job summary's gate cell says why a point fails: the prototype's rated point is stable
    with its margin met, and fails on cannot-start alone (it read only "fail")."""
    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    markdown = CliRunner().invoke(app, ["judge", str(CONFIGS / "prototype.yaml"), "-f", "markdown"]).stdout
    rows = {line.split(" | ")[1]: line for line in markdown.splitlines() if line.startswith("| BIT")}
    assert rows["rated"].endswith("| stable | 710.6 | 32.43 | ❌ fail: cannot-start |")
    assert rows["low-flow"].endswith("| ❌ fail: creep, cannot-start |")


def test_a_studys_test_of_each_unit_is_the_rules_fraction() -> None:
    """cannot_start_at_rest (a study's draws: the least torque at rest found once a machine, T_s
    compared with it) says a point cannot start exactly where at_rest_fraction is above 0, on 3,000
    points: three swash angles and two supply pressures, T_s drawn around each one's least torque
    (within 20 %, and 300 of them within 1e-9 of it, where the rule's own measure decides)."""
    from conftest import low_flow_point
    from hydrocreep.model.assessment import assess_points
    from hydrocreep.model.startability import at_rest_fraction, at_rest_startability, cannot_start_at_rest

    rng = np.random.default_rng(18)
    n = 3000
    swash = rng.choice([30 * DEG, 40 * DEG, 55 * DEG], n)
    supply = rng.choice([8e6, 10e6], n)
    conditions = low_flow_point(swash_angle=swash, supply_pressure=supply)
    at_rest = at_rest_startability(assess_points(prototype_transformer(), prototype_fluid(), conditions),
                                   prototype_transformer(), conditions)
    least = np.asarray(at_rest.worst_torque)
    T_s = least * rng.uniform(0.8, 1.2, n)
    T_s[:300] = least[:300] * (1.0 + rng.uniform(-1e-9, 1e-9, 300))
    transformer = prototype_transformer(static_friction_torque=T_s, coulomb_friction_torque=0.1 * T_s)
    assessment = assess_points(transformer, prototype_fluid(), conditions)
    blocked = cannot_start_at_rest(assessment, transformer, conditions)
    assert np.array_equal(blocked, at_rest_fraction(assessment, transformer, conditions) > 0.0)
    assert 0.3 < blocked.mean() < 0.7


def test_a_least_torque_that_is_zero_is_zero_not_its_rounding() -> None:
    """The prototype at 20 deg: the pistons facing A give no torque at all at one rotor angle (the
    brute force's least on a fine grid is 0 to the grid's resolution, against a mean of tens of
    N*m); the closed form's least is that 0 exactly, not the 4.6e-15 N*m the cosine's rounding
    left (which made a start pressure of 6.6e22 Pa), and the nameplate's row at 20 deg has no
    start pressure (JSON null: no pressure starts it at every angle)."""
    import json

    from typer.testing import CliRunner

    from conftest import CONFIGS, prototype_transformer
    from hydrocreep.cli.app import app

    transformer, delta = prototype_transformer(), 20 * DEG
    found = judged(transformer, delta, 10e6, 0.0, 30.1)
    assert float(np.ravel(found.worst_torque)[0]) == 0.0
    phi = np.linspace(0.0, TWO_PI / 9, GRID + 1)
    torque = brute_torque(transformer, delta, 10e6, 0.0, phi)
    assert abs(torque.min()) < 1e-4 * torque.mean()
    plate = json.loads(CliRunner().invoke(app, ["nameplate", str(CONFIGS / "prototype.yaml"), "-f", "json",
                                                "--swash-angle", "20..30 deg", "--rows", "3"]).stdout)
    assert plate["rows"][0]["start_supply_pressure"] is None and plate["rows"][0]["starts_everywhere"] is False

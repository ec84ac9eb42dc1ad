"""The lowest stable flow of a throttle load: the opening at which the margin, the throttle
re-linearised there, is 1 (docs/derivations.md, section 17), against a bisection written here
from the paper's equations (Eq. 10, 12, 15, 16, 25, 33; model notes, sections 3-6)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsonschema
import pytest
from scipy.optimize import brentq
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app
from reference_machine import Machine

runner = CliRunner()
TWO_PI = 2.0 * math.pi
HEAD = (CONFIGS / "prototype.yaml").read_text().split("operating_points:")[0]
POINT = "operating_points:\n  - {name: a, swash_angle: 30 deg, supply_pressure: 10 MPa}\n"
#: an opening at which the prototype's point (30 deg, 10 MPa) has margin 4.3 (the throttle passes 14.9 L/min)
OPENING = 1.18e-7   # [m^3/s/Pa^0.5]
#: one that creeps there (margin 0.55)
CREEPING_OPENING = 4e-8


def operating_point(m: Machine, K: float) -> tuple[float, float]:
    """(omega*, P*) where the steady rotor delivers the throttle's flow K sqrt(P): Eq. 12 at
    steady speed gives omega(P); Eq. 10's balance is solved for P by Brent's method."""
    a, b = m.displacements
    driving, viscous = a * m.P_A * (1 - m.C_f), m.C_d * m.mu * (a + b)

    def speed(P: float) -> float:
        return (driving - b * (1 + m.C_f) * P) / viscous

    def balance(P: float) -> float:
        return speed(P) * b / TWO_PI - m.C_s * b * P / (TWO_PI * m.mu) - K * math.sqrt(P)

    P = brentq(balance, 0.0, driving / (b * (1 + m.C_f)), xtol=1e-300, rtol=1e-15)
    return speed(P), P


def threshold(zeta: float) -> float:
    """Z0 of Eq. 33: the root of F(Z, zeta) (model notes, section 6), by Brent's method in ln Z."""
    s = math.sqrt(1 - zeta * zeta)

    def F(u: float) -> float:
        Z = math.exp(u)
        alpha, theta = math.atan2(s, zeta), math.atan2(Z * s, 1 - zeta * Z)
        return u - 0.5 * math.log(1 - 2 * zeta * Z + Z * Z) + zeta * (alpha + theta + math.pi) / s

    return math.exp(brentq(F, -200.0, math.log(1 / (2 * zeta)), xtol=1e-15, rtol=1e-15))


def linearised(m: Machine, K: float) -> tuple[float, float, float]:
    """(omega_n, zeta, C_s') of the closed form with the throttle's tangent at its operating
    point, G = dQ/dP = K/(2 sqrt P*), standing beside the leakage of Eq. 10 (Eq. 15, 16)."""
    a, b = m.displacements
    _, P = operating_point(m, K)
    C_s = m.C_s + TWO_PI * m.mu * (K / (2 * math.sqrt(P))) / b
    wn = math.sqrt((b * b * (1 + m.C_f) + m.C_d * C_s * (a + b) * b) / (4 * math.pi**2 * m.J * m.beta * m.V0))
    zeta = (C_s * b / (TWO_PI * m.mu * m.beta * m.V0) + m.C_d * m.mu * (a + b) / (TWO_PI * m.J)) / (2 * wn)
    return wn, zeta, C_s


def margin(m: Machine, K: float) -> float:
    """Z/Z0 (Eq. 25, 33) of the closed form linearised at opening K; inf for zeta >= 1."""
    wn, zeta, _ = linearised(m, K)
    if zeta >= 1:
        return math.inf
    omega, _ = operating_point(m, K)
    return m.J * wn * omega / m.impulse / threshold(zeta)


def boundary(m: Machine, low: float, high: float) -> tuple[float, float, float]:
    """(K_L, Q_L, omega_L): the opening where the margin is 1, bisected by Brent's method in ln K
    within [low, high], and the throttle's operating flow and speed there."""
    K = math.exp(brentq(lambda u: math.log(margin(m, math.exp(u))), math.log(low), math.log(high),
                        xtol=1e-15, rtol=1e-15))
    omega, P = operating_point(m, K)
    return K, K * math.sqrt(P), omega


def judged(tmp_path: Path, *coefficients: float, head: str = HEAD, point: str = POINT) -> list[dict]:
    """judge --format json of one spec per throttle opening (one folder: one vectorised run),
    validated against the shipped output schema."""
    for k, coefficient in enumerate(coefficients):
        (tmp_path / f"t{k}.yaml").write_text(head + f"load: {{type: throttle, coefficient: {coefficient!r} m^3/s/Pa^0.5}}\n"
                                             + point)
    result = runner.invoke(app, ["judge", str(tmp_path), "-f", "json", "--fidelity", "linear"])
    document = json.loads(result.stdout)
    jsonschema.Draft202012Validator(_schema()).validate(document)
    by_file = {Path(p["file"]).name: p for p in document["points"]}
    return [by_file[f"t{k}.yaml"] for k in range(len(coefficients))]


def _schema() -> dict:
    import hydrocreep

    return json.loads((Path(hydrocreep.__file__).parent / "schemas" / "output.schema.json").read_text())


def frozen_conductance_flow(m: Machine, K: float) -> float:
    """What Eq. 35/36 give with the throttle linearised at the judged opening K and kept so: the
    demand Q_BL at which that linear load is on the line (Eq. 36), as the flow the throttle's
    tangent then passes, Q_BL + G P_B(omega_L) (Eq. 12 at steady speed)."""
    a, b = m.displacements
    wn, zeta, C_s = linearised(m, K)
    _, P = operating_point(m, K)
    omega_L = threshold(zeta) * m.impulse / (m.J * wn)
    demand = ((b + m.C_d * C_s * (a + b) / (1 + m.C_f)) * omega_L / TWO_PI
              - m.P_A * (1 - m.C_f) * C_s * a / (TWO_PI * m.mu * (1 + m.C_f)))
    pressure = (a * m.P_A * (1 - m.C_f) - m.C_d * m.mu * omega_L * (a + b)) / (b * (1 + m.C_f))
    return demand + K / (2 * math.sqrt(P)) * pressure


def test_the_lowest_stable_flow_of_a_throttle_far_from_the_line_is_where_its_margin_is_1(tmp_path: Path) -> None:
    """A point at margin 4.3: Eq. 36 with the judged point's conductance gives less than half the
    boundary's flow; the flow reported is the independent bisection's."""
    m = Machine()
    assert 4.0 < margin(m, OPENING) < 4.5
    K_L, Q_L, omega_L = boundary(m, 1e-8, OPENING)
    assert margin(m, K_L) == pytest.approx(1.0, abs=1e-12)
    frozen = frozen_conductance_flow(m, OPENING)
    assert (Q_L - frozen) / Q_L > 0.4     # 6.97 L/min against 3.30: the old value, 53 % below
    (point,) = judged(tmp_path, OPENING)
    assert point["margin"] == pytest.approx(margin(m, OPENING), rel=1e-9)
    # 1e-9: the search brackets the opening to 1e-12 and the reference to 1e-15; the flow and
    # speed move with the opening by at most as much (Q = K sqrt(P*), P* falling as K rises),
    # and the two routes to the margin (closed-form quadratic against Brent) agree to ~1e-13
    assert point["lowest_stable_flow"] == pytest.approx(Q_L, rel=1e-9)
    assert point["lowest_stable_speed"] == pytest.approx(omega_L, rel=1e-9)
    assert point["lowest_stable_flow_not_reported"] is None


def test_a_creeping_throttle_point_has_the_same_boundary_above_it(tmp_path: Path) -> None:
    """The boundary is the opening's, not the judged point's: from a point that creeps (margin
    0.55) the search goes up, to the same flow as from the point at margin 4.3."""
    m = Machine()
    assert margin(m, CREEPING_OPENING) < 1
    _, Q_L, omega_L = boundary(m, CREEPING_OPENING, OPENING)
    creeping, turning = judged(tmp_path, CREEPING_OPENING, OPENING)
    assert creeping["verdict"] == "creeps" and creeping["load_flow"] < Q_L < turning["load_flow"]
    assert creeping["lowest_stable_flow"] == pytest.approx(Q_L, rel=1e-9)   # the tolerance of the test above
    assert creeping["lowest_stable_speed"] == pytest.approx(omega_L, rel=1e-9)


def test_no_lowest_stable_flow_where_no_opening_creeps(tmp_path: Path) -> None:
    """With 70 times the prototype's leakage (configs/flywheel-overdamped.yaml) zeta >= 1 even
    with the throttle closed: no opening creeps, and the value is null with its reason."""
    m = Machine(J=0.2, C_s=3e-7, P_A=100e5)
    head = (CONFIGS / "flywheel-overdamped.yaml").read_text().split("operating_points:")[0]
    assert all(linearised(m, K)[1] >= 1 for K in (1e-14, 1e-10, 1e-8, 1e-7))
    (point,) = judged(tmp_path, 1e-7, head=head, point=POINT.replace("10 MPa", "100 bar"))
    assert point["verdict"] == "stable" and point["lowest_stable_flow"] is None and point["lowest_stable_speed"] is None
    assert "no opening of the throttle creeps" in point["lowest_stable_flow_not_reported"]


def test_the_boundary_is_the_same_judged_alone_or_with_others(tmp_path: Path) -> None:
    """Each point's search stops on its own bracket: judged with other throttle points it gives
    the same bits."""
    (tmp_path / "alone").mkdir()
    (tmp_path / "together").mkdir()
    alone = judged(tmp_path / "alone", OPENING)
    together = judged(tmp_path / "together", OPENING, CREEPING_OPENING, 2e-7)
    assert alone[0]["lowest_stable_flow"] == together[0]["lowest_stable_flow"]
    assert alone[0]["lowest_stable_speed"] == together[0]["lowest_stable_speed"]


@pytest.mark.parametrize("factor, verdict", [(1.0, "stable"), (0.9, "creeps")])
def test_the_numerical_engine_with_the_real_throttle_either_side_of_the_boundary(factor: float, verdict: str) -> None:
    """The numerical engine's throttle is sqrt itself, not its tangent: it keeps turning at the
    boundary's opening and creeps 10 % below it (its own boundary is 3.4 % below the closed
    form's, the linearisation's error of docs/derivations.md, section 9, at the largest swing)."""
    from hydrocreep.engines.fidelity import throttle_verdict
    from hydrocreep.specfile.loader import parse_spec

    K_L, _, _ = boundary(Machine(), 1e-8, OPENING)
    spec = parse_spec(HEAD + f"load: {{type: throttle, coefficient: {K_L * factor!r} m^3/s/Pa^0.5}}\n" + POINT,
                      "t.yaml").spec
    assert throttle_verdict(*spec.point_inputs(0), spec.load.throttle_coefficient).value == verdict


def test_the_creep_probability_study_draws_the_same_boundary() -> None:
    """A study whose tolerance is 1e-11 draws the nominal design every time: each draw's lowest
    stable flow and speed are the boundary's (Eq. 36 of the linearised demand was -4.3 L/min)."""
    from hydrocreep.studies.uncertainty import uncertainty

    _, Q_L, omega_L = boundary(Machine(), 1e-8, OPENING)
    text = (HEAD + f"load: {{type: throttle, coefficient: {OPENING!r} m^3/s/Pa^0.5}}\n" + POINT
            + "tolerances:\n  transformer.rotor_inertia: {distribution: normal, sigma: 1e-9 %}\n")
    from hydrocreep.specfile.loader import parse_spec

    (point,) = uncertainty(parse_spec(text, "t.yaml").spec, samples=64, seed=0, fidelity="linear").points
    # 1e-9 as above; the draws move the inertia by 1e-11 and the boundary with it by about as much
    assert point.lowest_stable_flow_quantiles == pytest.approx(Q_L, rel=1e-9)
    assert point.lowest_stable_speed_quantiles == pytest.approx(omega_L, rel=1e-9)


def test_a_throttle_point_without_a_margin_says_why_it_has_no_lowest_stable_flow(tmp_path: Path) -> None:
    """The light rotor at 8 MPa (configs/light-rotor.yaml) has no margin with this throttle: no
    boundary is searched, and the null says why."""
    head = (CONFIGS / "light-rotor.yaml").read_text().split("operating_points:")[0]
    (point,) = judged(tmp_path, 1e-7, head=head, point=POINT.replace("10 MPa", "8 MPa"))
    assert point["margin"] is None and point["lowest_stable_flow"] is None
    assert point["lowest_stable_flow_not_reported"] == "the point has no creep margin (see its verdict)"


@pytest.mark.parametrize("factor, verdict", [(1 + 1e-9, "stable"), (0.9, "creeps")])
def test_simulate_at_the_lowest_stable_flow_and_below_it(tmp_path: Path, factor: float, verdict: str) -> None:
    """simulate runs the real throttle (the numerical engine) and states judge's verdict beside its
    own: the throttle linearised at its operating point, as judge judges it (it was the throttle's
    flow as a constant demand, which creeps at 7 L/min on the prototype: 'differs' at the boundary).
    Just above the boundary (1e-9: the reference's K_L is good to 1e-15, judge's margin moves by
    about as much as K there) both turn; 10 % below it both creep."""
    K_L, _, _ = boundary(Machine(), 1e-8, OPENING)
    path = tmp_path / "t.yaml"
    path.write_text(HEAD + f"load: {{type: throttle, coefficient: {K_L * factor!r} m^3/s/Pa^0.5}}\n" + POINT)
    summary = json.loads(runner.invoke(app, ["simulate", str(path), "--format", "json"]).stdout)["summary"]
    assert summary["verdict"] == verdict and summary["judge_verdict"] == verdict and summary["agrees_with_judge"]

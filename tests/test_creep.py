"""Sec. IV: the critical line Z0(zeta) against mpmath and against a brute-force search for the
first trough; the trough ratio; Eq. 35-36 and the flip of the verdict at Q_BL."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from hydrocreep.model import creep, dynamics


def paper_critical_line(zeta: float, dps: int = 50) -> mp.mpf:
    """ln Z0 from Eq. 33 as the paper writes it,
    exp(-zeta (alpha + theta + pi)/sqrt(1 - zeta^2)) = Z / sqrt(1 - 2 zeta Z + Z^2),
    alpha = atan(sqrt(1 - zeta^2)/zeta), theta from tan(theta) = Z sqrt(1 - zeta^2)/(1 - zeta Z)
    taken in (0, pi) (the quadrant of atan2), solved by bracketing in mpmath."""
    with mp.workdps(dps):
        z = mp.mpf(zeta)
        s = mp.sqrt(1 - z * z)
        alpha = mp.atan(s / z)

        def equation(u: mp.mpf) -> mp.mpf:
            Z = mp.e**u
            theta = mp.atan2(Z * s, 1 - z * Z)
            return -z * (alpha + theta + mp.pi) / s - (u - mp.log(mp.sqrt(1 - 2 * z * Z + Z * Z)))

        low, high = mp.log(s) - 2 * mp.pi * z / s - 1, -mp.log(2 * z) + 1
        return mp.findroot(equation, (low, high), solver="illinois", tol=mp.mpf(10) ** (-dps + 5),
                           maxsteps=400)


# Reference digits of Z0 (docs/derivations.md, section 4), confirmed by paper_critical_line.
def test_critical_line_checkpoints() -> None:
    # rel 1e-11: the checkpoints are given to 11-12 significant digits
    assert float(creep.creep_threshold(0.1)) == pytest.approx(0.68021760389, rel=1e-11)
    assert float(creep.creep_threshold(0.5)) == pytest.approx(0.08206310459, rel=1e-10)


ZETAS = np.concatenate([np.geomspace(1e-4, 0.5, 30), 1 - np.geomspace(0.5, 1e-6, 30)])


@pytest.mark.slow
def test_critical_line_matches_mpmath_to_1e_12() -> None:
    log_z0 = creep.log_creep_threshold(ZETAS)
    reference = np.array([float(paper_critical_line(z)) for z in ZETAS])
    # Relative accuracy of Z0 is the absolute accuracy of ln Z0. The goal is 1e-12; near
    # zeta = 1, |ln Z0| reaches 2222 and the rounding of its terms alone is ~2222 eps ~ 5e-13.
    error = np.abs(log_z0 - reference)
    assert np.max(error) <= 1e-12
    # and where Z0 itself is representable, compare Z0 directly
    representable = reference > -700
    assert np.max(np.abs(np.exp(log_z0[representable]) / np.exp(reference[representable]) - 1)) <= 1e-12


def test_critical_line_is_vectorised_and_scalar_consistent() -> None:
    vector = creep.log_creep_threshold(ZETAS)
    scalars = np.array([creep.log_creep_threshold(float(z)) for z in ZETAS])
    # the iteration is elementwise; only when each point stops may differ (<= a rounding step)
    assert np.allclose(vector, scalars, rtol=1e-15, atol=1e-15)
    grid = creep.log_creep_threshold(ZETAS.reshape(6, 10))
    assert grid.shape == (6, 10)


def test_critical_line_limits_and_domain() -> None:
    # zeta -> 0: F ~ 2 pi zeta - 1/(2 Z^2), so Z0 ~ (4 pi zeta)^(-1/2), relative error O(sqrt(zeta))
    for zeta in (1e-10, 1e-8, 1e-6):
        assert float(creep.creep_threshold(zeta)) * math.sqrt(4 * math.pi * zeta) == pytest.approx(1, abs=5 * math.sqrt(zeta))
    # zeta -> 1: the root of F for Z -> 0, ln Z0 ~ -zeta (pi + acos zeta)/sqrt(1 - zeta^2)
    for zeta in (0.999, 0.99999, 1 - 1e-8):
        s = math.sqrt((1 - zeta) * (1 + zeta))
        assert float(creep.log_creep_threshold(zeta)) == pytest.approx(-zeta * (math.pi + math.acos(zeta)) / s, rel=1e-9)
    values = creep.creep_threshold(np.array([-1.0, 0.0, 1.0, 2.0, np.nan]))
    assert values[0] == np.inf and values[1] == np.inf
    assert values[2] == 0.0 and values[3] == 0.0
    assert np.isnan(values[4])
    # Z0 falls monotonically with zeta (Fig. 8)
    assert np.all(np.diff(creep.log_creep_threshold(np.linspace(1e-3, 0.999, 2000))) < 0)


def first_trough_by_search(Z: float, zeta: float) -> float:
    """omega_min/omega_0 by minimising the closed-form speed over the first period (wn = 1)."""
    wd = math.sqrt(1 - zeta**2)
    period = 2 * math.pi / wd
    s0 = 1.0 / Z  # Z = J wn omega_0/(T_s - T_c) with wn = omega_0 = 1 gives s0 = 1/Z
    speed = lambda tau: float(dynamics.sliding_speed(tau, 1.0, zeta, 1.0, s0))  # noqa: E731
    taus = np.linspace(0, 1.5 * period, 6001)
    values = dynamics.sliding_speed(taus, 1.0, zeta, 1.0, s0)
    # the first local minimum after the first peak
    peak = int(np.argmax(values[: 4001]))
    start = peak + int(np.argmin(values[peak:peak + 3001]))
    found = minimize_scalar(speed, bracket=(taus[start - 1], taus[start], taus[start + 1]),
                            method="brent", tol=1e-12)
    return float(found.fun)


@pytest.mark.parametrize("zeta", [0.01, 0.05, 0.2, 0.5, 0.8])
@pytest.mark.parametrize("factor", [0.5, 0.9, 1.0, 1.1, 2.0])
def test_trough_ratio_matches_a_brute_force_search(zeta: float, factor: float) -> None:
    Z = factor * float(creep.creep_threshold(zeta))
    searched = first_trough_by_search(Z, zeta)
    # a minimum located to ~1e-6 in time has its value right to ~1e-12 (zero slope there)
    assert float(creep.trough_speed_ratio(Z, zeta)) == pytest.approx(searched, abs=1e-10)
    if factor < 1:
        assert searched < 0  # creeps
    elif factor > 1:
        assert searched > 0  # stable
    else:
        assert abs(searched) < 1e-10  # on the critical line the trough touches zero


def test_first_trough_time_is_where_the_speed_turns() -> None:
    for zeta, Z in [(0.05, 3.0), (0.3, 0.2), (0.7, 0.01), (0.2, 5.0)]:
        t1 = float(creep.first_trough_time(Z, zeta, 2.0))
        acceleration = dynamics.sliding_acceleration(np.array([t1 * (1 - 1e-6), t1, t1 * (1 + 1e-6)]),
                                                     2.0, zeta, 1.0, 2.0 / Z)
        assert acceleration[0] < 0 < acceleration[2]
        assert abs(acceleration[1]) < 1e-9 * 2.0 / Z


def test_lowest_stable_flow_gives_the_lowest_stable_speed() -> None:
    # Q_BL put back into Eq. 17 must give omega_0 = omega_L: this is what the corrected
    # Eq. 36 (divide by 2 pi) satisfies and the printed one (multiply) does not.
    a, b, P_A, mu, C_f, C_d, C_s = 2.3e-5, 4.6e-5, 1e7, 0.04, 0.0537, 2.35e4, 4.26e-9
    omega_L = 71.3
    Q_BL = float(creep.lowest_stable_flow(omega_L, a, b, P_A, mu, C_f, C_d, C_s))
    omega_0 = float(dynamics.steady_speed(a, b, P_A, Q_BL, mu, C_f, C_d, C_s))
    assert omega_0 == pytest.approx(omega_L, rel=1e-13)
    printed = 2 * math.pi * (b + C_d * C_s * (a + b) / (1 + C_f)) * omega_L - (
        2 * math.pi * P_A * (1 - C_f) * C_s * a / (mu * (1 + C_f)))
    assert float(dynamics.steady_speed(a, b, P_A, printed, mu, C_f, C_d, C_s)) != pytest.approx(omega_L, rel=0.1)


@pytest.mark.parametrize("zeta, Z", [(0.5, 3.0), (0.3, 10.0), (0.9, 2.0), (0.05, 40.0)])
def test_trough_beyond_zeta_z_of_one_needs_the_atan2_quadrant(zeta: float, Z: float) -> None:
    assert zeta * Z > 1  # where 1 - zeta Z < 0 and the paper's tan(theta) form loses the quadrant
    searched = first_trough_by_search(Z, zeta)
    assert float(creep.trough_speed_ratio(Z, zeta)) == pytest.approx(searched, abs=1e-10)
    # the paper's reading, theta = atan(Z s/(1 - zeta Z)) in (-pi/2, pi/2), misses the trough
    s = math.sqrt(1 - zeta**2)
    alpha, theta = math.atan(s / zeta), math.atan(Z * s / (1 - zeta * Z))
    phase = alpha + theta + math.pi
    paper = 1 - math.sqrt(1 - 2 * zeta * Z + Z * Z) / Z * math.exp(-zeta * phase / s)
    assert abs(paper - searched) > 1e-3


def test_large_arrays_start_from_the_table_and_agree_with_small_ones() -> None:
    # >= 20,000 points take their starting guess from a tabulated solution; the root is the same
    zetas = np.random.default_rng(3).uniform(0, 1, 30_000)
    zetas[:4] = [1e-12, 1e-20, 1 - 1e-12, 0.5]  # outside and at the edges of the table's range
    large = creep.log_creep_threshold(zetas)
    small = np.concatenate([creep.log_creep_threshold(chunk) for chunk in np.array_split(zetas, 10)])
    # both stop at the rounding level of F: agreement to a few ulps of max(1, |ln Z0|)
    assert np.all(np.abs(large - small) <= 4e-15 * np.maximum(1, np.abs(small)))


def test_critical_line_command_outputs() -> None:
    import json as json_module

    from typer.testing import CliRunner

    from conftest import CONFIGS
    from hydrocreep.cli.app import app

    runner = CliRunner()
    document = json_module.loads(runner.invoke(app, ["critical-line", "--format", "json", "--points", "7",
                                                     "--spec", str(CONFIGS / "light-rotor.yaml")]).stdout)
    zetas = [row["damping_ratio"] for row in document["rows"]]
    assert zetas == pytest.approx(np.geomspace(1e-3, 0.99, 7).tolist(), rel=1e-15)
    assert [row["creep_threshold"] for row in document["rows"]] == pytest.approx(creep.creep_threshold(np.array(zetas)).tolist(), rel=1e-15)
    marks = {m["point"]: m for m in document["points"]}
    assert marks["test-26"]["verdict"] == "creeps" and marks["low-supply"]["creep_index"] is None
    csv_text = runner.invoke(app, ["critical-line", "--format", "csv", "--points", "5", "--linear",
                                   "--zeta-min", "0.1", "--zeta-max", "0.5"]).stdout.splitlines()
    assert csv_text[0] == "damping_ratio [1],creep_threshold [1]" and len(csv_text) == 6
    assert float(csv_text[-1].split(",")[1]) == pytest.approx(0.08206310459, rel=1e-10)
    text = runner.invoke(app, ["critical-line", "--spec", str(CONFIGS / "prototype.yaml")]).stdout
    assert "low-flow" in text and "creeps" in text
    assert runner.invoke(app, ["critical-line", "--zeta-min", "0.5", "--zeta-max", "0.1"]).exit_code == 2


@pytest.mark.slow
def test_a_long_critical_line_table_is_drawn_as_rich_draws_it_in_linear_time() -> None:
    """critical-line --points allows 1,000,000 rows, but rich's table took 11 s for 20,000 and
    did not finish 100,000 in 30 s. Beyond :data:`RICH_ROWS` the table is drawn line by line:
    the same text as rich's own table (the reference), and 100,000 rows in well under the 30 s
    of CPU time rich needed (the bound is 10x what it takes on a loaded 2-core machine)."""
    import io
    import time

    from rich.console import Console
    from rich.table import Table
    from rich.text import Text
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app
    from hydrocreep.report.critical_line import LongTable

    columns = ([f"{z:.5g}" for z in np.geomspace(1e-3, 0.99, 300)], [f"{z:.6g}" for z in np.linspace(9, 0, 300)])
    reference = Table()
    for header in ("ζ", "Z₀(ζ)"):
        reference.add_column(Text(header), justify="right")
    for row in zip(*columns):
        reference.add_row(*row)

    def drawn(renderable: object, width: int) -> str:
        buffer = io.StringIO()
        Console(file=buffer, width=width, no_color=True, color_system=None, force_terminal=False).print(renderable)
        return buffer.getvalue()

    for width in (160, 18):  # a console too narrow for the table: rich's own, which wraps
        assert drawn(LongTable(("ζ", "Z₀(ζ)"), columns), width) == drawn(reference, width)
    start = time.process_time()
    result = CliRunner().invoke(app, ["critical-line", "--points", "100000"])
    assert result.exit_code == 0 and result.stdout.count("\n") == 100_000 + 5
    assert time.process_time() - start < 30.0

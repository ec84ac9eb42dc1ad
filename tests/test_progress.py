"""Progress of the long studies: the core tells a callback ``progress(done, total)`` of what it
has done (counts that never fall and end at the total, results the same bit for bit as without
it), and the command line draws it on a terminal only, after 2 s (never in a pipe or captured
output, nor beside a JSON document on standard output)."""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
PROTOTYPE = str(CONFIGS / "prototype.yaml")


def monotone_to_the_end(calls: list[tuple[float, float]]) -> None:
    """Each call's done and total never fall, done never exceeds total, the last ends at it."""
    assert calls, "the callback was never called"
    dones, totals = [done for done, _ in calls], [total for _, total in calls]
    assert dones == sorted(dones) and totals == sorted(totals)
    assert all(done <= total for done, total in calls)
    assert calls[-1][0] == calls[-1][1]


def test_monotone_to_the_end_refuses_what_it_should() -> None:
    for wrong in ([], [(2, 3), (1, 3), (3, 3)], [(1, 3), (2, 3)], [(4, 3)]):
        with pytest.raises(AssertionError):
            monotone_to_the_end(wrong)


@pytest.mark.slow
def test_a_sweep_tells_its_points_block_by_block_and_gives_the_same_bits(monkeypatch: pytest.MonkeyPatch) -> None:
    import hydrocreep.studies.sweep as sweep

    axes = {"load_flow": "10..50 L/min", "transformer.rotor_inertia": "0.005..0.02 kg*m^2"}
    plain = sweep.run_sweep(PROTOTYPE, axes)
    monkeypatch.setattr(sweep, "_CLUSTER_POINTS", 1)   # blocks of one row each
    calls: list[tuple[float, float]] = []
    told = sweep.run_sweep(PROTOTYPE, axes, progress=lambda done, total: calls.append((done, total)))
    size = plain.assessment.margin.size
    monotone_to_the_end(calls)
    assert calls[-1] == (size, size) and len(calls) == len(plain.axes[0].values) > 1
    np.testing.assert_array_equal(told.assessment.margin, plain.assessment.margin)
    np.testing.assert_array_equal(told.assessment.lowest_stable_flow, plain.assessment.lowest_stable_flow)


def test_a_wrong_progress_is_refused() -> None:
    from hydrocreep.errors import HydrocreepError
    from hydrocreep.studies.nameplate import nameplate_rating
    from hydrocreep.studies.sweep import run_sweep

    with pytest.raises(HydrocreepError, match="progress"):
        run_sweep(PROTOTYPE, {"load_flow": "10..50 L/min"}, progress=3)  # type: ignore[arg-type]
    with pytest.raises(HydrocreepError, match="progress"):
        nameplate_rating(PROTOTYPE, progress="bar")  # type: ignore[arg-type]


def test_one_conditions_plate_tells_its_one_condition() -> None:
    from hydrocreep.studies.nameplate import nameplate_rating

    calls: list[tuple[float, float]] = []
    nameplate_rating(PROTOTYPE, supply_pressure_range=("10 MPa", "10 MPa"), swash_angle_range=("30 deg", "30 deg"),
                     rows=0, progress=lambda done, total: calls.append((done, total)))
    monotone_to_the_end(calls)
    assert calls[-1] == (1, 1)


@pytest.mark.slow
def test_a_plate_tells_each_condition_of_its_smoothness_rating() -> None:
    """The prototype's rated range: a grid of 5 x 3 conditions, then the refinement in swash angle
    (6 more conditions, 21 in all, as the plate says)."""
    from hydrocreep.engines.smoothness import RATING_GRID
    from hydrocreep.studies.nameplate import nameplate_rating

    calls: list[tuple[float, float]] = []
    rating = nameplate_rating(PROTOTYPE, progress=lambda done, total: calls.append((done, total)))
    monotone_to_the_end(calls)
    grid = math.prod(RATING_GRID)
    assert calls[0] == (1, grid + 1)          # the refinement foreseen as one more
    assert rating.smooth is not None and calls[-1][0] >= rating.smooth.conditions >= grid


def test_the_bar_appears_after_the_delay_only() -> None:
    from rich.console import Console

    from hydrocreep.report.progress import progress_display

    now = [0.0]
    buffer = io.StringIO()
    console = Console(file=buffer, force_terminal=True, width=100)
    with progress_display("sweeping", "points", console, delay=2.0, clock=lambda: now[0]) as progress:
        assert progress is not None
        for done in range(1, 4):
            now[0] = 0.5 * done                  # 0.5, 1.0, 1.5 s: within the delay
            progress(done, 10)
        assert buffer.getvalue() == ""
        now[0] = 2.5
        progress(4, 10)
    assert "sweeping" in buffer.getvalue() and "4 of 10 points" in buffer.getvalue()
    with progress_display("sweeping", "points", None) as progress:
        assert progress is None


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_command_line_draws_on_a_terminal_only(monkeypatch: pytest.MonkeyPatch) -> None:
    from hydrocreep.cli.options import _progress

    monkeypatch.setattr("sys.stderr", _Terminal())
    with _progress("rating", "conditions") as progress:
        assert progress is not None
    with _progress("rating", "conditions", shown=False) as progress:   # --quiet, or JSON on stdout
        assert progress is None
    monkeypatch.setattr("sys.stderr", io.StringIO())
    with _progress("rating", "conditions") as progress:
        assert progress is None


@pytest.mark.parametrize("command", [
    ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "10..50 L/min", "--points", "400"],
    ["simulate", PROTOTYPE, "--model", "stick-slip", "--duration", "0.2 s"],
    ["nameplate", PROTOTYPE, "--supply-pressure", "10 MPa", "--swash-angle", "30 deg", "--rows", "2"],
    ["fit", PROTOTYPE, str(CONFIGS.parent / "docs" / "rig" / "prototype-low-flow-synthetic.csv"), "--params", "J",
     "--breakaway-time", "50 ms"],
    ["fit-map", PROTOTYPE, str(CONFIGS.parent / "docs" / "rig" / "prototype-map-synthetic.csv")],
])
def test_no_progress_bytes_off_a_terminal(command: list[str], monkeypatch: pytest.MonkeyPatch) -> None:
    """Captured output is no terminal: even with no delay at all, stderr holds no bar, no
    escape code and no carriage return."""
    import hydrocreep.report.progress as progress

    monkeypatch.setattr(progress, "DELAY", 0.0)
    result: Any = runner.invoke(app, command)
    assert result.exit_code in (0, 1), result.output
    assert " of " not in result.stderr and "\x1b" not in result.stderr and "\r" not in result.stderr
    assert result.stdout.strip()


def test_judge_tells_the_chunks_of_its_probability_gates(tmp_path: Path) -> None:
    """Two designs with tolerances and a creep-probability gate (extending the prototype, a
    partial base here): one count over both studies, and the same probabilities as without it."""
    from hydrocreep.gate.judge import judge_paths

    (tmp_path / "prototype.yaml").write_text((CONFIGS / "prototype.yaml").read_text() + "partial: true\n")
    for name in ("a.yaml", "b.yaml"):
        (tmp_path / name).write_text((CONFIGS / "prototype-tolerances.yaml").read_text())
    calls: list[tuple[float, float]] = []
    told = judge_paths([str(tmp_path)], fidelity="linear", progress=lambda done, total: calls.append((done, total)))
    plain = judge_paths([str(tmp_path)], fidelity="linear")
    monotone_to_the_end([(done, calls[-1][1]) for done, _ in calls])   # done never falls, ends at the total
    assert calls[-1][0] == calls[-1][1] and all(done <= total for done, total in calls)
    # two like studies: the second foreseen as the first's size from the first call, so the total
    # holds, and half of it is done when the first ends
    assert {total for _, total in calls} == {calls[0][1]} and calls[0][1] % 2 == 0
    assert (calls[0][1] // 2, calls[0][1]) in calls and len(calls) > 2
    def creeps(report: Any) -> list[list[int]]:
        return [[point.creeps for point in design.creep_probability] for design in report.designs]

    assert creeps(told) == creeps(plain) and len(creeps(told)) == 2
    assert judge_paths([str(CONFIGS / "prototype.yaml")], fidelity="linear", progress=calls.append).designs


def test_judge_tells_each_engine_stage_of_its_searches() -> None:
    """At the default fidelity the engine's searches tell their rounds stage by stage (the
    margins, lowest stable flows and step-down floors, which share their rounds, as one stage;
    then the advice), each stage's count never falling and ending at its total; the report is
    the same as without it."""
    from hydrocreep.gate.judge import judge_paths

    calls: list[tuple[float, float, tuple[str, str]]] = []
    told = judge_paths([PROTOTYPE], fidelity="nonlinear",
                       engine_progress=lambda done, total, what: calls.append((done, total, what)))
    plain = judge_paths([PROTOTYPE], fidelity="nonlinear")
    stages = list(dict.fromkeys(what for _, _, what in calls))
    assert [name for name, _ in stages] == ["margins, lowest stable flows and step-down floors on the exact engine",
                                            "advice on the exact engine"]
    for stage in stages:
        monotone_to_the_end([(done, total) for done, total, what in calls if what == stage])
    design, alone = told.designs[0], plain.designs[0]
    assert design.margins["nonlinear"].tolist() == alone.margins["nonlinear"].tolist()
    assert design.advice == alone.advice


def test_a_bar_of_stages_names_each_stage_and_counts_it_afresh() -> None:
    from rich.console import Console

    from hydrocreep.report.progress import progress_display

    buffer = io.StringIO()
    console = Console(file=buffer, force_terminal=True, width=120)
    with progress_display("judging", "chunks", console, delay=0.0, clock=lambda: 0.0) as progress:
        assert progress is not None
        progress(3, 8, ("margins k* on the exact engine", "points"))
        progress(2, 5, ("advice on the exact engine", "suggestions"))
        progress(1, 4)
    shown = buffer.getvalue()
    assert "margins k* on the exact engine" in shown and "3 of 8 points" in shown
    assert "advice on the exact engine" in shown and "2 of 5 suggestions" in shown
    assert "judging" in shown and "1 of 4 chunks" in shown


def test_a_probability_curve_tells_each_value() -> None:
    from hydrocreep.studies.probability_curve import probability_curve

    calls: list[tuple[float, float]] = []
    probability_curve(str(CONFIGS / "prototype-tolerances.yaml"), "load_flow", [20 / 60000, 30 / 60000, 40 / 60000],
                      samples=200, fidelity="linear", progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 3), (2, 3), (3, 3)]


RUN = str(CONFIGS.parent / "docs" / "rig" / "prototype-low-flow-synthetic.csv")
MAP = str(CONFIGS.parent / "docs" / "rig" / "prototype-map-synthetic.csv")


def _counting_systems(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """How many times the model is set up on a run: once per evaluation of the fit's residual
    with one run, whatever the fit makes of it (counted outside the fit's own bookkeeping)."""
    from hydrocreep.engines.exact import SlideSystem

    made = [0]
    original = SlideSystem.from_design.__func__  # type: ignore[attr-defined]

    def counted(cls: Any, *arguments: Any) -> Any:
        made[0] += 1
        return original(cls, *arguments)

    monkeypatch.setattr(SlideSystem, "from_design", classmethod(counted))
    return made


def test_a_fit_tells_each_evaluation_of_the_most_it_can_take(monkeypatch: pytest.MonkeyPatch) -> None:
    """Two starts fitting J alone: each start may make 200 trial evaluations, each with a 2-point
    Jacobian of one more (least_squares does not count these in nfev), and the fit ends with one
    at the best start: 2 x 200 x 2 + 1 = 801 foreseen. Every call one evaluation more, the total
    never rising and never below the count, the last call the evaluations made; the fitted value
    the same bits as without the callback."""
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.fit import fit_runs
    from hydrocreep.studies.rig import read_run

    spec = load_spec(PROTOTYPE).spec
    run = read_run(RUN, spec.operating_points[0].name, 0.05)
    plain = fit_runs(spec, [run], ["J"], starts=2)
    made = _counting_systems(monkeypatch)
    calls: list[tuple[int, int]] = []
    told = fit_runs(spec, [run], ["J"], starts=2, progress=lambda done, total: calls.append((done, total)))
    assert made[0] > 2 and [done for done, _ in calls] == list(range(1, made[0] + 1))
    assert calls[0][1] == 801 and calls[-1] == (made[0], made[0])
    totals = [total for _, total in calls]
    assert totals == sorted(totals, reverse=True) and all(done <= total for done, total in calls)
    assert len(set(totals)) == 3          # the bound of two starts, of one, then the evaluations made
    assert told.values == plain.values and told.stderr == plain.stderr


def test_a_fit_at_its_evaluation_limit_ends_at_its_bound(monkeypatch: pytest.MonkeyPatch) -> None:
    """With least_squares allowed 3 trial evaluations a start, both starts stop at the limit, and
    then make exactly the bound: 2 x 3 x (1 + 2) + 1 = 19 evaluations for T_s and J, as foreseen."""
    import hydrocreep.studies.fit as fit
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.rig import read_run

    monkeypatch.setattr(fit, "MAX_NFEV", 3)
    spec = load_spec(PROTOTYPE).spec
    made = _counting_systems(monkeypatch)
    calls: list[tuple[int, int]] = []
    fit.fit_runs(spec, [read_run(RUN, spec.operating_points[0].name, 0.05)], ["T_s", "J"], starts=2,
                 progress=lambda done, total: calls.append((done, total)))
    assert calls[0] == (1, 19) and calls[-1] == (19, 19) == (made[0], made[0])
    assert {total for _, total in calls} == {19}


def test_the_library_fit_passes_its_progress_on_and_refuses_a_wrong_one() -> None:
    import hydrocreep
    from hydrocreep.errors import HydrocreepError

    with pytest.raises(HydrocreepError, match="progress"):
        hydrocreep.fit(PROTOTYPE, RUN, "J", breakaway_time="50 ms", progress=3)  # type: ignore[arg-type]
    with pytest.raises(HydrocreepError, match="progress"):
        hydrocreep.fit_map(PROTOTYPE, MAP, progress="bar")  # type: ignore[arg-type]


def test_a_map_fit_tells_each_reweighted_solve(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each solve of the re-weighted least squares told, of the 50 it may take, until the
    coefficients settle: then the total is the solves made (counted at scipy's lsq_linear)."""
    import scipy.optimize

    from hydrocreep.studies.map_fit import fit_map

    plain = fit_map(PROTOTYPE, MAP)
    solves = [0]
    original = scipy.optimize.lsq_linear

    def counted(*arguments: Any, **options: Any) -> Any:
        solves[0] += 1
        return original(*arguments, **options)

    monkeypatch.setattr(scipy.optimize, "lsq_linear", counted)
    calls: list[tuple[int, int]] = []
    told = fit_map(PROTOTYPE, MAP, progress=lambda done, total: calls.append((done, total)))
    assert [done for done, _ in calls] == list(range(1, solves[0] + 1)) and solves[0] > 1
    assert all(total == 50 for _, total in calls[:-1]) and calls[-1] == (solves[0], solves[0])
    assert told.values == plain.values


def test_a_bound_is_drawn_as_at_most() -> None:
    from rich.console import Console

    from hydrocreep.report.progress import progress_display

    buffer = io.StringIO()
    console = Console(file=buffer, force_terminal=True, width=120)
    with progress_display("fitting J to 1 run(s)", "evaluations", console, delay=0.0, clock=lambda: 0.0,
                          at_most=True) as progress:
        assert progress is not None
        progress(12, 801)
    assert "12 of at most 801 evaluations" in buffer.getvalue() and "left at most" in buffer.getvalue()


@pytest.mark.parametrize("width", [60, 80, 100])
@pytest.mark.parametrize(("description", "unit", "at_most", "counted"), [
    ("fitting T_s, J to 1 run(s)", "evaluations", True, "900 of at most 1,801 evaluations"),
    ("sweeping (nonlinear fidelity)", "points", False, "300 of 1,200 points"),
    ("creep-probability gate: units drawn", "chunks", False, "900 of 1,801 chunks"),
])
def test_a_bar_keeps_each_count_with_its_unit_at_any_width(width: int, description: str, unit: str, at_most: bool,
                                                           counted: str) -> None:
    """At 60, 80 and 100 columns: no line wider than the terminal, the count whole with its unit
    on one line and the time on the line of its word; the description on the bar's line where it
    leaves the bar 10 columns, else whole on a line above it."""
    import re

    from rich.console import Console

    from hydrocreep.report.progress import progress_display

    buffer = io.StringIO()
    console = Console(file=buffer, force_terminal=True, width=width, color_system=None)
    done, total = (int(number.replace(",", "")) for number in re.findall(r"[\d,]+", counted)[:2])
    with progress_display(description, unit, console, delay=0.0, clock=lambda: 0.0, at_most=at_most) as progress:
        assert progress is not None
        progress(done, total)
    drawn = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", buffer.getvalue())
    frame = [line for line in re.split(r"[\r\n]", drawn) if line.strip()][-2:]
    assert all(len(line) <= width for line in frame)
    counts = next(line for line in frame if counted in line)
    assert re.search(r"left (at most )?-:--:--$", counts.rstrip())
    assert description in frame[0]

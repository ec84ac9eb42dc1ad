"""A periodic motion's cycle repeated instead of solved again (docs/derivations.md, section 22):
the phases, the trace and every summary quantity the same as when every cycle is solved.

The reference is the same engine with ``repeat=False``, which solves each cycle from its own
start state. The copies are made with the arithmetic of the solve (each phase's own length
added to the time the phase starts), so the phases are compared exactly; the trace and the
summary go through numpy over differently grouped arrays, and are compared to 1e-12 of each
quantity's scale (the issue's tolerance; they are in fact equal)."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pytest

import hydrocreep.studies.simulate as simulate_module
from conftest import DEG, low_flow_point, prototype_fluid, prototype_transformer
from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
from hydrocreep.engines.response_metrics import response_metrics
from hydrocreep.model.design import OperatingConditions
from hydrocreep.specfile.loader import load_spec
from hydrocreep.studies.simulate import SimulationRun, run_simulation

#: Relative tolerance of the trace and the summary against the full solve (the issue's 1e-12).
TOLERANCE = 1e-12


def prototype_system(**changes: object) -> SlideSystem:
    conditions = {k: changes.pop(k) for k in ("swash_angle", "supply_pressure", "load_flow", "tank_pressure")
                  if k in changes}
    return SlideSystem.from_design(prototype_transformer(**changes), prototype_fluid(), low_flow_point(**conditions))


def phase_fields(simulation: object) -> list[tuple[object, ...]]:
    return [(p.kind, p.start, p.end, p.speed, p.pressure, p.volume, p.system) for p in simulation.phases]  # type: ignore[attr-defined]


def close(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal to TOLERANCE of the larger magnitude of the two (NaN equal to NaN)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    finite = np.isfinite(a) & np.isfinite(b)
    scale = max(float(np.max(np.abs(a[finite]), initial=0.0)), float(np.max(np.abs(b[finite]), initial=0.0)))
    same_kind = np.array_equal(np.isnan(a), np.isnan(b)) and np.array_equal(a[np.isinf(a)], b[np.isinf(b)])
    return same_kind and bool(np.all(np.abs(a[finite] - b[finite]) <= TOLERANCE * scale))


def assert_same_response(system: SlideSystem, duration: float, cavitation: str, **options: object) -> int:
    """Compare the repeated run with the full solve; return how many phases were copies."""
    repeated = simulate_stick_slip(system, duration, cavitation, **options)  # type: ignore[arg-type]
    full = simulate_stick_slip(system, duration, cavitation, repeat=False, **options)  # type: ignore[arg-type]
    assert full.repeats is None
    assert phase_fields(repeated) == phase_fields(full)
    assert repeated.warnings == full.warnings
    assert repeated.stop_times == full.stop_times and repeated.restart_times == full.restart_times
    times = np.linspace(0.0, duration, 20_001)
    for ours, theirs in zip(repeated.trace(times)[:2], full.trace(times)[:2]):
        assert close(ours, theirs)
    assert list(repeated.trace(times)[2]) == list(full.trace(times)[2])
    assert close(repeated.cavity_volume(times), full.cavity_volume(times))
    assert repeated.largest_cavity == full.largest_cavity
    assert repeated.load_change_responses() == full.load_change_responses()
    steady = system.steady_speed
    ours_metrics, their_metrics = response_metrics(repeated, steady), response_metrics(full, steady)
    for name, value in dataclasses.asdict(ours_metrics).items():
        assert close(np.array([value]), np.array([getattr(their_metrics, name)])), name
    if repeated.repeats is None:
        return 0
    first, length, end = repeated.repeats
    return end - first - length


@pytest.mark.parametrize("cavitation, flow", [("cavity", 26), ("ignore", 26), ("clamp", 10)])
def test_the_prototype_repeats_its_cycle_exactly(cavitation: str, flow: float) -> None:
    # (at 26 L/min the clamp's yielding load keeps the prototype from creeping: 10 L/min
    # creeps through a clamp in each cycle)
    copies = assert_same_response(prototype_system(load_flow=flow / 60000), 3.0, cavitation)
    assert copies > 50   # some 40 creep cycles: all copies but the first and those in the last 0.7 s


def test_the_cycle_after_the_last_load_change_repeats() -> None:
    # from the steady state at 60 L/min, a step down to 26 L/min at 0.3 s starts a creep
    # that repeats from its second restart on (the first restart after the step begins it)
    system = prototype_system(load_flow=60 / 60000)
    copies = assert_same_response(system, 2.0, "cavity", steady_start=True, load_steps=[(0.3, 26 / 60000)])
    assert copies > 30



def test_the_cycle_after_a_ramp_of_the_demand_repeats() -> None:
    # a ramp's phases have an affine forcing (docs/derivations.md, section 16) and are never
    # copied; the creep that the ramp down from 60 to 10 L/min over 20 ms starts after its end is
    system = prototype_system(load_flow=60 / 60000)
    ramp = [(0.3, 10 / 60000, 0.02)]
    copies = assert_same_response(system, 2.0, "cavity", steady_start=True, load_steps=ramp)
    assert copies > 30
    simulation = simulate_stick_slip(system, 2.0, "cavity", steady_start=True, load_steps=ramp)
    assert simulation.repeats is not None
    assert simulation.phases[simulation.repeats[0]].start >= 0.32


@pytest.mark.parametrize("cavitation, tank_pressure", [("cavity", 3e5), ("clamp", 3e5), ("cavity", 1e6), ("ignore", 1e6)])
def test_a_cycle_under_a_back_pressure_repeats_exactly(cavitation: str, tank_pressure: float) -> None:
    # below the tank the oil cavitates at -P_T (docs/derivations.md, section 24): the held
    # phases end at the floor, and the cycle through them is copied as the one at P_T = 0
    system = prototype_system(load_flow=10 / 60000, tank_pressure=tank_pressure)
    assert system.floor == -tank_pressure
    assert assert_same_response(system, 3.0, cavitation) > 50


@pytest.mark.parametrize("cavitation, flow", [("cavity", 40), ("clamp", 26)])
def test_a_motion_that_never_repeats_is_solved_in_full(cavitation: str, flow: float) -> None:
    # at 40 L/min the prototype's slides alternate with cavities of shrinking voids until it
    # runs steadily: no slide starts in the state of an earlier one, nothing is copied, and the
    # response is the full solve's
    system = prototype_system(load_flow=flow / 60000)
    repeated = simulate_stick_slip(system, 3.0, cavitation)  # type: ignore[arg-type]
    assert repeated.repeats is None and not repeated.stop_times
    slides = [(p.speed, p.pressure, p.volume) for p in repeated.phases if p.kind == "slide"]
    assert len(set(slides)) == len(slides) >= (10 if cavitation == "cavity" else 2)
    assert assert_same_response(system, 3.0, cavitation) == 0


def creeping_designs(count: int, seed: int) -> list[tuple[SlideSystem, str]]:
    """Small, light or leaky variants of the prototype that creep within a few natural periods,
    each with a cavitation model, drawn with a fixed seed."""
    rng = np.random.default_rng(seed)
    found: list[tuple[SlideSystem, str]] = []
    while len(found) < count:
        system = prototype_system(
            rotor_inertia=float(np.exp(rng.uniform(math.log(2e-3), math.log(0.1)))),
            fluid_volume=float(np.exp(rng.uniform(math.log(2e-4), math.log(3e-3)))),
            leakage_coefficient=float(np.exp(rng.uniform(math.log(1e-9), math.log(5e-8)))),
            swash_angle=float(rng.uniform(20, 90)) * DEG,
            supply_pressure=float(rng.uniform(9e6, 21e6)),
            load_flow=float(rng.uniform(2, 40)) / 60000)
        if not (system.breaks_away and 0.0 < system.damping_ratio < 1.0):
            continue
        period = 2 * math.pi / system.natural_frequency
        if len(simulate_stick_slip(system, 20 * period, "ignore").stop_times) >= 3:
            found.append((system, str(rng.choice(["cavity", "clamp", "ignore"]))))
    return found


@pytest.mark.parametrize("count, seed", [(5, 34), pytest.param(30, 35, marks=pytest.mark.slow)])
def test_random_creeping_designs_repeat_their_cycle_exactly(count: int, seed: int) -> None:
    copied = 0
    for system, cavitation in creeping_designs(count, seed):
        period = 2 * math.pi / system.natural_frequency
        copied += assert_same_response(system, 60 * period, cavitation) > 0
    assert copied >= 0.8 * count   # the comparison is of copies, not of runs solved in full both ways


def test_the_summary_of_simulate_is_that_of_the_full_solve(monkeypatch: pytest.MonkeyPatch) -> None:
    repeated = run_simulation("configs/prototype.yaml", duration=2.0)
    monkeypatch.setattr(simulate_module, "simulate_stick_slip", functools.partial(simulate_stick_slip, repeat=False))
    full = run_simulation("configs/prototype.yaml", duration=2.0)
    for name, value in dataclasses.asdict(repeated.summary).items():
        theirs = getattr(full.summary, name)
        if isinstance(value, float):
            assert close(np.array([value]), np.array([theirs])), name
        else:
            assert value == theirs, name
    assert close(repeated.speed, full.speed) and close(repeated.pressure, full.pressure)
    assert close(repeated.cavity_volume, full.cavity_volume)


def test_a_long_run_copies_what_it_does_not_solve() -> None:
    # 1000 s of the prototype's creep: some 13,000 cycles, of which only the first is solved
    simulation = simulate_stick_slip(prototype_system(), 1000.0, "cavity")
    assert simulation.repeats is not None
    first, length, end = simulation.repeats
    # the cycle from breakaway (slide, cavity, slide, stick); solved again only in the last
    # 0.7 s, where a slide's look-ahead for its stop would reach past the end of the run
    assert (first, length) == (0, 4) and len(simulation.phases) - end < 50
    assert len(simulation.stop_times) > 13_000


# -- long traces: written as they are made ------------------------------------------------------


def long_run(duration: float = 30.0, samples: int = 300_001) -> SimulationRun:
    return run_simulation("configs/prototype.yaml", duration=duration, samples=samples)


def test_a_long_trace_is_written_to_csv_a_chunk_at_a_time(monkeypatch: pytest.MonkeyPatch) -> None:
    from hydrocreep.engines.trace import TRACE_CHUNK, TraceSamples
    from hydrocreep.report.simulation import iter_trace_csv

    run = long_run()
    assert isinstance(run.samples, TraceSamples)
    asked: list[int] = []
    evaluate = run.samples.evaluate

    def recorded(times: np.ndarray) -> object:
        asked.append(times.size)
        return evaluate(times)

    monkeypatch.setattr(run, "samples", dataclasses.replace(run.samples, evaluate=recorded))
    text = "".join(iter_trace_csv(run))
    # the samples were made a chunk at a time, never all at once, and the whole trace never held
    assert max(asked) <= TRACE_CHUNK and sum(asked) == 300_001
    assert "trace" not in vars(run)
    # and they are the samples of the whole trace (the reference: the engine's trace_result,
    # written here with repr, which the CSV's decimals are)
    rows = text.splitlines()
    assert len(rows) == 300_002
    whole = run.samples.findings
    assert whole.stop_times
    spec = load_spec("configs/prototype.yaml").spec
    point = spec.operating_points[0]
    system = SlideSystem.from_design(spec.transformer_design(), spec.fluid_properties(0),
                                     OperatingConditions(point.swash_angle, point.supply_pressure, spec.load_flow(0)))
    trace = simulate_stick_slip(system, 30.0, "cavity").trace_result(np.linspace(0.0, 30.0, 300_001))
    for k in (0, 1, 65_535, 65_536, 150_000, 300_000):
        expected = [repr(float(trace.time[k])), repr(float(trace.speed[k])), repr(float(trace.load_pressure[k])),
                    str(trace.phase[k]), repr(float(trace.cavity_volume[k]))]
        assert rows[k + 1].split(",") == expected, k


def test_a_long_trace_in_json_is_the_document_written_whole() -> None:
    import json

    import jsonschema

    from hydrocreep.report.envelope import output_schema, render_envelope
    from hydrocreep.report.simulation import SIMULATION_UNITS, iter_simulation_json, summary_document

    run = long_run()
    pieces = list(iter_simulation_json(run, "BIT", "low-flow", trace=True))
    # the whole document, as the standard renderer writes it with every list in memory
    trace = run.trace
    document = {"design": "BIT", "point": "low-flow", "summary": summary_document(run.summary),
                "trace": {"t": trace.time.tolist(), "omega": trace.speed.tolist(), "P_B": trace.load_pressure.tolist(),
                          "state": trace.phase.tolist(), "V_c": trace.cavity_volume.tolist()}}
    whole = render_envelope("simulate", SIMULATION_UNITS, document)
    assert "".join(pieces) == whole
    # no piece holds more than a chunk of one column (a few MB), not the trace
    assert max(len(piece) for piece in pieces) < 3_000_000 < len(whole) / 4
    jsonschema.Draft202012Validator(output_schema()).validate(json.loads(whole))


def test_a_long_trace_in_json_is_made_a_chunk_at_a_time(monkeypatch: pytest.MonkeyPatch) -> None:
    from hydrocreep.engines.trace import TRACE_CHUNK, TraceSamples
    from hydrocreep.report.simulation import iter_simulation_json

    run = long_run()
    assert isinstance(run.samples, TraceSamples) and run.samples.column is not None
    asked: list[tuple[str, int]] = []
    evaluate, column = run.samples.evaluate, run.samples.column

    def recorded_samples(times: np.ndarray) -> object:
        asked.append(("every state", times.size))
        return evaluate(times)

    def recorded_column(times: np.ndarray, name: str) -> object:
        asked.append((name, times.size))
        return column(times, name)

    monkeypatch.setattr(run, "samples", dataclasses.replace(run.samples, evaluate=recorded_samples,
                                                            column=recorded_column))
    written = sum(len(piece) for piece in iter_simulation_json(run, "BIT", "low-flow", trace=True))
    # each made column (omega, P_B, state, V_c) alone from its own chunks, in the document's
    # order: never the whole trace held, nor the columns still to come
    assert max(size for _, size in asked) <= TRACE_CHUNK
    names = [name for name, _ in asked]
    assert sorted(set(names), key=names.index) == ["speed", "load_pressure", "phase", "cavity_volume"]
    assert all(sum(size for k, size in asked if k == name) == 300_001 for name in set(names))
    assert "trace" not in vars(run)
    assert written > 300_001 * 5


def test_a_column_made_alone_is_that_of_the_whole_trace() -> None:
    from hydrocreep.engines.trace import TRACE_CHUNK

    run = long_run(duration=12.0, samples=TRACE_CHUNK + 7)
    columns = {name: np.concatenate(list(run.column_chunks(name, 10_000)))
               for name in ("time", "speed", "load_pressure", "cavity_volume", "phase")}
    whole = run.samples.whole()   # every state at once, as the CSV writer makes them
    for name, values in columns.items():
        assert np.array_equal(values, whole.column(name)), name   # the same expressions: equal
    assert set(columns["phase"]) == {"slide", "cavity", "stick"}


def test_the_writer_takes_the_pieces_of_a_generator(tmp_path: object) -> None:
    from pathlib import Path

    from hydrocreep.report.outputs import write_output

    pieces = ["t,omega\r\n", "0.0,1.5\n", "", "é,∞\n" * 3]
    folder = Path(str(tmp_path))
    made: list[int] = []

    def generated() -> object:
        for k, piece in enumerate(pieces):
            made.append(k)
            yield piece

    write_output(folder / "from-generator.csv", generated())  # type: ignore[arg-type]
    write_output(folder / "from-string.csv", "".join(pieces))
    write_output(folder / "from-iterator.csv", iter(pieces))
    write_output(folder / "empty.csv", (piece for piece in ()))
    expected = "".join(pieces).encode("utf-8")   # as given: no newline translated
    assert made == [0, 1, 2, 3]
    for name in ("from-generator.csv", "from-string.csv", "from-iterator.csv"):
        assert (folder / name).read_bytes() == expected, name
    assert (folder / "empty.csv").read_bytes() == b""


def test_simulate_writes_the_trace_files_of_the_whole_trace(tmp_path: object) -> None:
    # the command's --csv and --trace JSON files, written a chunk at a time, against the whole
    # trace written here at once: the CSV with the csv module and repr (the shortest round-trip
    # digits the CSV's decimals are), the JSON as the envelope of the document with every list
    import csv
    import io
    from pathlib import Path

    from typer.testing import CliRunner

    from hydrocreep.cli.app import app
    from hydrocreep.report.envelope import render_envelope
    from hydrocreep.report.simulation import SIMULATION_UNITS, summary_document

    folder = Path(str(tmp_path))
    samples = 150_001   # three chunks of the writers
    result = CliRunner().invoke(app, ["simulate", "configs/prototype.yaml", "--duration", "4 s", "--samples",
                                      str(samples), "--csv", str(folder / "t.csv"), "--format", "json", "--trace",
                                      "-o", str(folder / "t.json")])
    assert result.exit_code == 0, result.output
    run = run_simulation("configs/prototype.yaml", duration=4.0, samples=samples)
    trace = run.trace
    text = io.StringIO(newline="")
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(["time [s]", "speed [rad/s]", "load_pressure [Pa]", "state", "cavity_volume [m^3]"])
    for row in zip(trace.time.tolist(), trace.speed.tolist(), trace.load_pressure.tolist(), trace.phase.tolist(),
                   trace.cavity_volume.tolist()):
        writer.writerow([repr(row[0]), repr(row[1]), repr(row[2]), row[3], repr(row[4])])
    assert (folder / "t.csv").read_bytes() == text.getvalue().encode("ascii")
    document = {"design": run.design, "point": run.point, "summary": summary_document(run.summary),
                "trace": {"t": trace.time.tolist(), "omega": trace.speed.tolist(), "P_B": trace.load_pressure.tolist(),
                          "state": trace.phase.tolist(), "V_c": trace.cavity_volume.tolist()}}
    assert (folder / "t.json").read_bytes() == render_envelope("simulate", SIMULATION_UNITS, document).encode("utf-8")

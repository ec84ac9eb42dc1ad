"""Benchmarks of hydrocreep, each against a straightforward implementation on the same machine.

Run from the repository root:  python benchmarks/run.py  [--quick] [--section NAME]

Prints a Markdown table (the README's figures come from it). Every timing is the median of
several runs in this one process or shell; ratios are taken between numbers measured here, in
the same run, because shared machines are noisy. Nothing here fails on a slow machine.
"""

from __future__ import annotations

import argparse
import compileall
import math
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "benchmarks"))

import straightforward  # noqa: E402

from hydrocreep.model.assessment import assess_points  # noqa: E402
from hydrocreep.model.creep import log_creep_threshold  # noqa: E402
from hydrocreep.model.design import Fluid, OperatingConditions, Transformer  # noqa: E402

DEG = math.pi / 180
PROTOTYPE = {"piston_count": 9, "piston_diameter": 0.02, "pitch_radius": 0.035, "swash_inclination": 15 * DEG,
              "wrap_angle_A": 120 * DEG, "wrap_angle_B": 120 * DEG, "wrap_angle_T": 120 * DEG, "rotor_inertia": 0.01,
              "fluid_volume": 1e-3, "static_friction_torque": 30.1, "viscous_loss": 2.35e4, "mechanical_loss": 0.0537,
              "leakage_coefficient": 4.26e-9, "coulomb_friction_torque": 2.0}
FLUID = {"viscosity": 0.04, "compressibility": 1 / 1.7e9}


def median_time(function: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def random_points(count: int, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {
        "swash_angle": rng.uniform(5, 110, count) * DEG,
        "supply_pressure": rng.uniform(9e6, 30e6, count),
        "load_flow": rng.uniform(1, 100, count) / 60000,
        "rotor_inertia": np.exp(rng.uniform(math.log(1e-3), math.log(1.0), count)),
    }


def throughput(points: int, naive_points: int, repeat: int) -> list[tuple[str, str]]:
    sample = random_points(points)
    transformer = Transformer(**{**PROTOTYPE, "rotor_inertia": sample["rotor_inertia"]})
    conditions = OperatingConditions(sample["swash_angle"], sample["supply_pressure"], sample["load_flow"])
    fluid = Fluid(**FLUID)
    vectorised = median_time(lambda: assess_points(transformer, fluid, conditions), repeat)

    def loop() -> None:
        for i in range(naive_points):
            p = {**PROTOTYPE, "rotor_inertia": sample["rotor_inertia"][i]}
            straightforward.assess_point(
                p["piston_count"], p["piston_diameter"], p["pitch_radius"], p["swash_inclination"],
                p["wrap_angle_A"], p["wrap_angle_B"], p["wrap_angle_T"], p["rotor_inertia"], p["fluid_volume"],
                p["static_friction_torque"], p["viscous_loss"], p["mechanical_loss"], p["leakage_coefficient"],
                p["coulomb_friction_torque"], FLUID["viscosity"], FLUID["compressibility"],
                sample["swash_angle"][i], sample["supply_pressure"][i], sample["load_flow"][i])

    naive = median_time(loop, max(1, repeat // 2))
    fast_rate, naive_rate = points / vectorised, naive_points / naive
    return [
        (f"assess {points:,} points (vectorised), median of {repeat}", f"{vectorised:.3f} s = {fast_rate:,.0f} points/s"),
        (f"straightforward loop + brentq, {naive_points:,} points", f"{naive:.3f} s = {naive_rate:,.0f} points/s"),
        ("throughput ratio", f"{fast_rate / naive_rate:,.0f}x"),
    ]


def sweep_map(side: int, repeat: int) -> list[tuple[str, str]]:
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.sweep import axis_from_text, run_sweep

    spec = load_spec(REPO / "configs" / "prototype.yaml").spec
    axes = [axis_from_text("load_flow", "1 L/min..100 L/min", points=side),
            axis_from_text("supply_pressure", "5 MPa..30 MPa", points=side)]
    elapsed = median_time(lambda: run_sweep(spec, axes, fidelity="linear"), repeat)
    label = (f"2-D sweep at --fidelity linear, {side}x{side} = {side * side:,} points with its {side} boundaries "
             f"bisected, median of {repeat}")
    return [(label,
             f"{elapsed:.3f} s")]


def simulation(repeat: int) -> list[tuple[str, str]]:
    from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
    from hydrocreep.engines.numerical import PistonLayout, simulate_numerically

    transformer, fluid = Transformer(**PROTOTYPE), Fluid(**FLUID)
    system = SlideSystem.from_design(transformer, fluid, OperatingConditions(30 * DEG, 10e6, 26 / 60000))
    exact = median_time(lambda: simulate_stick_slip(system, 1.0, "ignore"), repeat)
    naive = median_time(lambda: straightforward.simulate_stick_slip_ivp(system, 1.0), max(1, repeat // 2))
    reference = simulate_stick_slip(system, 1.0, "ignore").stop_times
    naive_stops, _ = straightforward.simulate_stick_slip_ivp(system, 1.0)
    error = max(abs(a - b) for a, b in zip(reference, naive_stops)) if len(naive_stops) == len(reference) else math.nan
    layout = PistonLayout(9, math.pi * 0.02**2 / 4, 0.035 * math.tan(15 * DEG), 120 * DEG, 120 * DEG, 120 * DEG, 30 * DEG)
    piston = median_time(lambda: simulate_numerically(system, 1.0, layout=layout, cavitation="ignore"), 3)
    result = simulate_numerically(system, 1.0, layout=layout, cavitation="ignore")
    plain = median_time(lambda: straightforward.simulate_pistons_ivp(system, layout, 1.0), 1)
    plain_speed, _ = straightforward.simulate_pistons_ivp(system, layout, 1.0)
    return [
        (f"stick-slip, 1 s of the creeping prototype ({len(reference)} stops), exact engine, median of {repeat}",
         f"{exact * 1000:.1f} ms"),
        ("same with a straightforward solve_ivp (RK45, rtol 1e-8, events)", f"{naive * 1000:.1f} ms"),
        ("speed ratio; largest difference in the stop times of the solve_ivp run",
         f"{naive / exact:.0f}x; {error:.1e} s"),
        ("piston model (9 pistons), 1 s, numerical engine, median of 3", f"{piston:.3f} s"),
        (("same with a straightforward solve_ivp (DOP853, rtol 1e-10) stepping over the piston-port transitions "
          "(goal: 10x); relative difference of the speed at 1 s"),
         f"{plain:.2f} s = {plain / piston:.0f}x; {abs(result.speed[-1] - plain_speed) / abs(plain_speed):.1e}"),
    ]


def threshold_accuracy(count: int) -> list[tuple[str, str]]:
    import mpmath as mp

    zetas = np.concatenate([np.geomspace(1e-4, 0.5, count // 2), 1 - np.geomspace(0.5, 1e-6, count - count // 2)])
    ours = log_creep_threshold(zetas)

    def reference(zeta: float) -> float:
        with mp.workdps(40):
            z = mp.mpf(zeta)
            s = mp.sqrt(1 - z * z)

            def F(u: mp.mpf) -> mp.mpf:
                Z = mp.e**u
                return u - mp.log(1 - 2 * z * Z + Z * Z) / 2 + z * (mp.atan2(s, z - Z) + mp.pi) / s

            return float(mp.findroot(F, (mp.log(s) - 2 * mp.pi * z / s - 1, -mp.log(2 * z) + 1),
                                     solver="illinois", tol=mp.mpf(10) ** -35, maxsteps=500))

    exact = np.array([reference(z) for z in zetas])
    representable = exact > -690  # where Z0 and its bracket are normal doubles (Z0 > 1e-300)
    naive = np.array([math.log(straightforward.creep_threshold(z)) if e > -690 else e
                      for z, e in zip(zetas, exact)])
    moderate = exact > math.log(1e-3)
    return [
        (f"max relative error of Z0, {count} zeta in [1e-4, 1-1e-6] (vs mpmath, 40 digits)",
         f"{np.max(np.abs(ours - exact)):.1e}"),
        ("same, straightforward brentq (default tolerances), where Z0 > 1e-3",
         f"{np.max(np.abs(naive[moderate] - exact[moderate])):.1e}"),
        ("same, straightforward brentq, where 1e-300 < Z0 (its absolute xtol fails for small Z0)",
         f"{np.max(np.abs(naive[representable] - exact[representable])):.1e}"),
    ]


class Timing(NamedTuple):
    """Medians of a command's wall time and of the CPU time (user + system) its process used [s].
    On a shared machine the wall time also counts the time the process waited for a core; its
    CPU time does not, so the two together tell a cost from a queue."""

    wall: float
    cpu: float

    def __str__(self) -> str:
        return f"{self.wall:.3f} s (CPU {self.cpu:.3f} s)"


def ratio(numerator: Timing, denominator: Timing) -> str:
    """Both ratios of two timings measured in one run."""
    return f"{numerator.wall / denominator.wall:.2f}x wall, {numerator.cpu / denominator.cpu:.2f}x CPU"


def _interleaved(commands: dict[str, list[str]], repeat: int) -> dict[str, Timing]:
    """:class:`Timing` of each command, run ``repeat`` times in turn (A, B, C, A, B, C, ...): the
    machine's speed drifts over a minute, and commands timed one after the other would each
    meet a different machine; taken in turn, every ratio compares runs of the same moments."""
    walls: dict[str, list[float]] = {name: [] for name in commands}
    cpus: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(repeat):
        for name, arguments in commands.items():
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            subprocess.run(arguments, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
            walls[name].append(time.perf_counter() - start)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus[name].append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    return {name: Timing(statistics.median(walls[name]), statistics.median(cpus[name])) for name in commands}


def generated_designs(folder: Path, count: int = 1000) -> Path:
    """A folder of ``count`` specs (1,000): the prototype with rotor inertias drawn from 0.002 to 0.2 kg*m^2."""
    template = (REPO / "configs" / "prototype.yaml").read_text()
    rng = np.random.default_rng(1)
    designs = folder / "designs"
    designs.mkdir()
    for i in range(count):
        text = template.replace("rotor_inertia: 0.01 kg*m^2", f"rotor_inertia: {rng.uniform(0.002, 0.2):.5f} kg*m^2")
        text = text.replace("name: BIT swash-plate-rotating prototype", f"name: design {i}")
        Path(designs, f"design-{i:04d}.yaml").write_text(text)
    return designs


def command_line(repeat: int) -> list[tuple[str, str]]:
    """The start-up rows: ``judge`` of one spec against ``import numpy`` and against
    ``check-jsonschema`` validating the same file against the spec's JSON Schema (``hydrocreep
    schema``, the least a checker of the file must do), and ``judge`` of 1,000 specs against
    one; all taken in turn (:func:`_interleaved`)."""
    executable = shutil.which("hydrocreep")
    command = [executable] if executable else [sys.executable, "-m", "hydrocreep"]
    validator = shutil.which("check-jsonschema")
    with tempfile.TemporaryDirectory() as folder:
        designs = generated_designs(Path(folder))
        commands = {"judge": [*command, "judge", "configs/prototype.yaml"],
                    "numpy": [sys.executable, "-c", "import numpy"],
                    "many": [*command, "judge", str(designs), "--format", "json"],
                    "one": [*command, "judge", "configs/prototype.yaml", "--format", "json"]}
        if validator is not None:
            schema = str(Path(folder, "spec.schema.json"))
            subprocess.run([*command, "schema", "-o", schema], cwd=REPO, check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            commands["validator"] = [validator, "--schemafile", schema, "configs/prototype.yaml"]
            subprocess.run(commands["validator"], cwd=REPO, check=True, stdout=subprocess.DEVNULL)  # the file is valid
        _interleaved(commands, 1)  # warm the file cache
        found = _interleaved(commands, repeat)
    judge, numpy_only, many, one = found["judge"], found["numpy"], found["many"], found["one"]
    rows = [
        (f"`hydrocreep judge configs/prototype.yaml`, median of {repeat}", str(judge)),
        (f"`python -c \"import numpy\"`, median of {repeat}", str(numpy_only)),
        ("difference (goal: within 0.3 s)", f"{judge.wall - numpy_only.wall:+.3f} s"),
        (f"`hydrocreep judge` of 1,000 spec files (2,000 points), median of {repeat}", str(many)),
        ("`judge` of 1,000 spec files / of one, JSON, advice included (goal: within 4x)", ratio(many, one)),
    ]
    if validator is None:
        return [*rows, ("`check-jsonschema` on the same spec", "not installed (pip install '.[bench]')")]
    return [*rows,
            ("`check-jsonschema --schemafile SCHEMA configs/prototype.yaml` (the schema of `hydrocreep schema`)",
             str(found["validator"])),
            ("`judge` of one spec against `check-jsonschema` on it (goal: within)", ratio(judge, found["validator"]))]


def _cli(arguments: list[str], repeat: int, stdin: str | None = None) -> tuple[float, float]:
    """Median wall time [s] and the largest peak memory [MB] of ``hydrocreep ARGUMENTS``."""
    # the peak is the process's own high-water mark (VmHWM, of the memory it maps after exec):
    # getrusage's ru_maxrss keeps, across fork and exec, the parent's peak at the fork, so after an
    # in-process row of a gigabyte every command run later would read as that gigabyte
    probe = ("import resource, runpy, sys; sys.argv = ['hydrocreep'] + sys.argv[1:]\n"
             "try:\n    runpy.run_module('hydrocreep', run_name='__main__')\n"
             "except SystemExit:\n    pass\n"
             "try:\n    peak = next(int(line.split()[1]) for line in open('/proc/self/status') if line.startswith('VmHWM'))\n"
             "except (OSError, StopIteration):\n    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
             "sys.stderr.write('\\nmaxrss %d\\n' % peak)")
    times, peaks = [], []
    for _ in range(repeat):
        start = time.perf_counter()
        completed = subprocess.run([sys.executable, "-c", probe, *arguments], cwd=REPO, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.PIPE, text=True, input=stdin, check=False)
        times.append(time.perf_counter() - start)
        peaks.append(int(completed.stderr.rsplit("maxrss ", 1)[1]) / 1024)
    return statistics.median(times), max(peaks)


def user_paths(repeat: int, quick: bool) -> list[tuple[str, str]]:
    """The paths a user feels, each beside the baseline its goal is stated against."""
    import tracemalloc

    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.simulate import run_simulation

    rows: list[tuple[str, str]] = []
    with tempfile.TemporaryDirectory() as folder:
        template = (REPO / "configs" / "prototype.yaml").read_text()
        for i in range(1000):
            Path(folder, f"design-{i:04d}.yaml").write_text(
                template.replace("rotor_inertia: 0.01 kg*m^2", f"rotor_inertia: {0.002 + i * 1e-4:.5f} kg*m^2"))
        text, _ = _cli(["judge", folder], repeat)
        json_, _ = _cli(["judge", folder, "--format", "json"], repeat)
        rows.append(("`judge` of 1,000 files: text / JSON (goal: at most 1.5x)", f"{text:.2f} s / {json_:.2f} s = {text / json_:.2f}x"))
        head = template.split("operating_points:")[0]
        points = "\n".join(f"  - {{name: p{k}, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: {10 + (k % 400) / 10} L/min}}"
                           for k in range(10_000))
        big = Path(folder, "big.yaml")
        big.write_text(head + "operating_points:\n" + points + "\n")
        text, _ = _cli(["judge", str(big)], repeat)
        json_, _ = _cli(["judge", str(big), "--format", "json"], repeat)
        rows.append(("`judge` of one spec with 10,000 points: text / JSON (goal: at most 1.5x)",
                     f"{text:.2f} s / {json_:.2f} s = {text / json_:.2f}x"))

    spec = load_spec(REPO / "configs" / "prototype.yaml").spec
    long = 200.0 if quick else 1000.0
    short = median_time(lambda: run_simulation(spec, cavitation="ignore", duration=long / 10), repeat)
    whole = median_time(lambda: run_simulation(spec, cavitation="ignore", duration=long), max(1, repeat // 2))
    rows.append(((f"simulate the creeping prototype, {long:g} s / {long / 10:g} s, trace included (goal: at most 12x; "
                  "1,000 s under 10 s)"), f"{whole:.2f} s / {short:.2f} s = {whole / short:.1f}x"))
    startup, _ = _cli(["simulate", "configs/prototype.yaml", "--duration", "1 s"], repeat)
    numpy_only = median_time(lambda: subprocess.run([sys.executable, "-c", "import numpy"], check=False), repeat)
    rows.append(("`simulate` (exact engine, 1 s) against `python -c \"import numpy\"` (goal: within 0.35 s)",
                 f"{startup:.2f} s / {numpy_only:.2f} s = {startup - numpy_only:+.2f} s"))
    piston, _ = _cli(["simulate", "configs/prototype.yaml", "--duration", "1 s", "--model", "piston"], max(1, repeat // 2))
    rows.append(("`simulate --model piston --duration 1s` against the exact engine (goal: at most +0.25 s)",
                 f"{piston:.2f} s / {startup:.2f} s = {piston - startup:+.2f} s"))

    side = 300 if quick else 1000
    sweep = ["sweep", "configs/prototype.yaml", "--param", "load_flow", "--range", "10..50 L/min", "--points", str(side),
             "--param2", "supply_pressure", "--range2", "8..21 MPa", "--points2", str(side)]
    table, table_peak = _cli(sweep, max(1, repeat // 2))
    csv, csv_peak = _cli([*sweep, "--format", "csv"], max(1, repeat // 2))
    rows.append((f"`sweep` {side}x{side} map: CSV / table (goal: at most 4x, peak under 300 MB)",
                 f"{csv:.2f} s / {table:.2f} s = {csv / table:.1f}x; peak {csv_peak:.0f} MB / {table_peak:.0f} MB"))

    count = 10**6 if quick else 10**7
    rng = np.random.default_rng(3)
    transformer = Transformer(**{**PROTOTYPE, "rotor_inertia": rng.uniform(1e-3, 0.1, count)})
    conditions = OperatingConditions(30 * DEG, 10e6, 26 / 60000)
    fluid = Fluid(**FLUID)
    elapsed = median_time(lambda: assess_points(transformer, fluid, conditions), max(1, repeat // 2))
    tracemalloc.start()
    result = assess_points(transformer, fluid, conditions)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    output = sum(getattr(result, name).nbytes for name in result.__dataclass_fields__)
    rows.append((f"`assess` of {count:,} points: peak memory / the result itself (goal: under 150 B/point)",
                 f"{peak / count:.0f} / {output / count:.0f} B/point, {elapsed:.2f} s"))
    return rows


def rig_fit(repeat: int) -> list[tuple[str, str]]:
    """A fit of four coefficients to three runs of 1 s at 1 kHz (synthetic, known truth)."""
    from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
    from hydrocreep.model.parameters import SWEEPABLE, with_values
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.fit import fit_runs
    from hydrocreep.studies.rig import MeasuredRun

    spec = load_spec(REPO / "configs" / "prototype.yaml").spec
    truth = {"transformer.static_friction_torque": 28.0, "transformer.loss_coefficients.mechanical": 0.06,
             "transformer.loss_coefficients.leakage": 5e-9, "transformer.loss_coefficients.viscous": 2.0e4}
    rng = np.random.default_rng(4)
    runs = []
    for index in (0, 1):  # the spec's two points, 26 and 40 L/min
        inputs = with_values(spec.point_inputs(index), [(SWEEPABLE[k], v) for k, v in truth.items()])
        system = SlideSystem.from_design(*inputs)
        times = np.arange(0.0, 1.0, 1e-3)
        # the runs made with the model the fit takes (the spec's load: its cavitation model)
        speed, _, _ = simulate_stick_slip(system, 1.0, spec.load.cavitation_model).trace(times)
        runs.append(MeasuredRun(f"run{index}", spec.operating_points[index].name, times,
                                speed + rng.normal(0, 0.3, speed.size), None, None, 0.0))
    elapsed = median_time(lambda: fit_runs(spec, runs, ["T_s", "C_f", "C_s", "C_d"]), repeat)
    result = fit_runs(spec, runs, ["T_s", "C_f", "C_s", "C_d"])
    worst = max(abs(v - truth[p]) / e for p, v, e in zip(result.parameters, result.values, result.stderr))
    return [(("`fit` of T_s, C_f, C_s, C_d to two runs of 1 s at 1 kHz (3 starts), median of "
              f"{repeat}"), f"{elapsed:.2f} s; every value within {worst:.1f} standard errors of the truth")]


def nonlinear_against_linear(repeat: int) -> list[tuple[str, str]]:
    """``judge --fidelity nonlinear`` (the exact engine on arrays: margins bisected, step-down
    floors, advice on the engine) against ``--fidelity linear`` on the same files, JSON out, the two
    taken in turn (:func:`_interleaved`): of one spec, of configs/ (its creep-probability gate
    simulates 20,000 units a point at nonlinear fidelity) and of 1,000 specs."""
    executable = shutil.which("hydrocreep")
    command = [executable] if executable else [sys.executable, "-m", "hydrocreep"]
    with tempfile.TemporaryDirectory() as folder:
        targets = {"one spec": "configs/prototype.yaml", "configs/": "configs",
                   "1,000 specs (2,000 points)": str(generated_designs(Path(folder)))}
        commands = {f"{name} {fidelity}": [*command, "judge", target, "--format", "json", "--fidelity", fidelity]
                    for name, target in targets.items() for fidelity in ("linear", "nonlinear")}
        _interleaved(commands, 1)  # warm the file cache
        found = _interleaved(commands, repeat)
    goals = {"one spec": " (goal: within 1.2x)", "configs/": "", "1,000 specs (2,000 points)": " (goal: within 1.5x)"}
    return [(f"`judge {name} --fidelity nonlinear` / linear, JSON, median of {repeat} paired runs{goals[name]}",
             f"{found[name + ' nonlinear']} / {found[name + ' linear']} = {ratio(found[name + ' nonlinear'], found[name + ' linear'])}")
            for name in targets]


def study_fidelities(repeat: int) -> list[tuple[str, str]]:
    """``nameplate`` and ``sweep`` at their default fidelity (the exact engine: the plate's creep
    boundary searched at every cell of the grid and its zooms, the sweep's k* at every value and
    its boundary bisected on the engine) against ``--fidelity linear`` (the closed form) on the
    prototype, JSON out, the runs taken in turn (:func:`_interleaved`)."""
    executable = shutil.which("hydrocreep")
    command = [executable] if executable else [sys.executable, "-m", "hydrocreep"]
    studies = {"nameplate configs/prototype.yaml": ["nameplate", "configs/prototype.yaml"],
               "sweep configs/prototype.yaml --param load_flow --range '10..60 L/min'":
                   ["sweep", "configs/prototype.yaml", "--param", "load_flow", "--range", "10..60 L/min"]}
    commands = {f"{name} {fidelity}": [*command, *arguments, "--format", "json", *extra]
                for name, arguments in studies.items()
                for fidelity, extra in (("default", []), ("linear", ["--fidelity", "linear"]))}
    _interleaved(commands, 1)  # warm the file cache
    found = _interleaved(commands, repeat)
    return [(f"`{name}` (default: nonlinear) / `--fidelity linear`, JSON, median of {repeat} paired runs",
             f"{found[name + ' default']} / {found[name + ' linear']} = {ratio(found[name + ' default'], found[name + ' linear'])}")
            for name in studies]


_SMOOTH_PROBE = """
import resource, runpy, sys, time
import hydrocreep.engines.smoothness as smoothness
real, spent = smoothness.smooth_running, []
def timed(*arguments, **options):
    start = time.process_time()
    try:
        return real(*arguments, **options)
    finally:
        spent.append(time.process_time() - start)
smoothness.smooth_running = timed
sys.argv = ['hydrocreep'] + sys.argv[1:]
try:
    runpy.run_module('hydrocreep', run_name='__main__')
except SystemExit:
    pass
sys.stderr.write('\\nsmooth %r\\n' % sum(spent))
"""


def smooth_running(repeat: int) -> list[tuple[str, str]]:
    """The nameplate's running-smoothness rating (the discrete pistons' periodic orbit at each
    flow its search tries, at 21 conditions of the rated range) against a ``judge`` of the same
    spec, CPU, the runs taken in turn: the rating's own CPU read inside ``nameplate`` (a probe
    that times :func:`hydrocreep.engines.smoothness.smooth_running`, its lazy imports included),
    and the whole ``nameplate`` beside it."""
    command = _hydrocreep()
    judge, plate, smooth = [], [], []
    for _ in range(repeat + 1):   # the first round warms the file cache
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([*command, "judge", "configs/prototype.yaml", "--format", "json"], cwd=REPO,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        middle = resource.getrusage(resource.RUSAGE_CHILDREN)
        probe = subprocess.run([sys.executable, "-c", _SMOOTH_PROBE, "nameplate", "configs/prototype.yaml", "--format",
                                "json"], cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=False)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        judge.append(middle.ru_utime + middle.ru_stime - before.ru_utime - before.ru_stime)
        plate.append(after.ru_utime + after.ru_stime - middle.ru_utime - middle.ru_stime)
        smooth.append(float(probe.stderr.rsplit("smooth ", 1)[1]))
    j, p, s = (statistics.median(values[1:]) for values in (judge, plate, smooth))
    name = (f"the smooth-running rating of `nameplate configs/prototype.yaml` (21 conditions) / `judge` of the same "
            f"spec, CPU, medians of {repeat} runs taken in turn (goal: within 1.5x)")
    return [(name, f"{s:.3f} s / {j:.3f} s = {s / j:.2f}x"),
            ("the whole `nameplate configs/prototype.yaml` / `judge` of the same spec, CPU (the same runs)",
             f"{p:.3f} s / {j:.3f} s = {p / j:.2f}x")]


def confidence_memory(quick: bool) -> list[tuple[str, str]]:
    """The peak memory of ``nameplate --confidence 0.99`` of the tolerance spec with few and with
    many units drawn (its units rated in chunks, so the peak should not grow with them), and
    each run's wall time."""
    few, many = (100, 300) if quick else (300, 1200)   # 1 and 2, 2 and 5 chunks of 256 units
    arguments = ["nameplate", "configs/prototype-tolerances.yaml", "--confidence", "0.99", "--format", "json"]
    (wall_few, peak_few), (wall_many, peak_many) = (_cli([*arguments, "--samples", str(n)], 1) for n in (few, many))
    return [((f"`nameplate configs/prototype-tolerances.yaml --confidence 0.99`, {many:,} units / {few:,}: peak memory "
             "(goal: bounded, whatever the units); wall time"),
             f"{peak_many:.0f} MB / {peak_few:.0f} MB = {peak_many / peak_few:.2f}x; {wall_many:.1f} s / {wall_few:.1f} s")]


def creep_probability(repeat: int, samples: int) -> list[tuple[str, str]]:
    """The closed form over toleranced draws, in process (the issue's goal: 10^6 draws of one
    point under 1 s), against the same draws judged one at a time in a loop of scalar calls."""
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.uncertainty import uncertainty

    spec = load_spec(REPO / "configs" / "prototype-tolerances.yaml").spec
    one = spec.model_copy(update={"operating_points": spec.operating_points[:1]})
    uncertainty(one, samples=1_000, fidelity="linear")  # imports and first-use costs out of the timing
    vectorised = median_time(lambda: uncertainty(one, samples=samples, fidelity="linear"), repeat)
    from hydrocreep.studies.draws import uniform_chunk
    from hydrocreep.studies.sensitivity import _evaluator

    evaluate = _evaluator(one, 0, one.tolerance_list())
    u = uniform_chunk("random", 0, 0, 200, len(one.tolerance_list()))
    looped = median_time(lambda: [evaluate(u[k:k + 1]) for k in range(len(u))], 3) / len(u) * samples
    return [((f"`uncertainty` of one point, {samples:,} draws of 8 tolerances, in process, median of {repeat} "
              f"(goal: under 1 s)"), (f"{vectorised:.2f} s; a loop of single draws: {looped:.0f} s "
             f"(extrapolated from 200) = {looped / vectorised:.0f}x"))]


def creep_probability_fidelity(repeat: int, samples: int, verdicts_only: bool = False) -> list[tuple[str, str]]:
    """``uncertainty`` at the default fidelity (every number on the exact engine), and with the
    verdicts alone on the engine (what judge's probability gate runs), against ``--fidelity
    linear`` on the same draws of one point, in process, taken in turn (the issue's goal: 10^6
    draws at the default within 3x of linear); with ``verdicts_only`` the last two alone."""
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.uncertainty import uncertainty

    spec = load_spec(REPO / "configs" / "prototype-tolerances.yaml").spec
    one = spec.model_copy(update={"operating_points": spec.operating_points[:1]})
    runs = {"nonlinear": lambda: uncertainty(one, samples=samples, fidelity="nonlinear"),
            "verdicts": lambda: uncertainty(one, samples=samples, fidelity="nonlinear", engine_quantiles=False),
            "linear": lambda: uncertainty(one, samples=samples, fidelity="linear")}
    if verdicts_only:
        del runs["nonlinear"]
    uncertainty(one, samples=1_000, fidelity="nonlinear")  # imports and first-use costs out of the timing
    times: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeat):
        for name, run in runs.items():
            started = time.perf_counter()
            run()
            times[name].append(time.perf_counter() - started)
    median = {name: float(np.median(found)) for name, found in times.items()}
    rows = [((f"`uncertainty` of one point, {samples:,} draws, verdicts alone on the exact engine (the probability "
              f"gate of judge) / `--fidelity linear`, in process, median of {repeat}"),
             f"{median['verdicts']:.1f} s / {median['linear']:.2f} s = {median['verdicts'] / median['linear']:.0f}x")]
    if verdicts_only:
        return rows
    return [((f"`uncertainty` of one point, {samples:,} draws, default fidelity (k*, boundary and verdict on the "
              f"exact engine) / `--fidelity linear`, in process, median of {repeat} (goal: within 3x)"),
             f"{median['nonlinear']:.1f} s / {median['linear']:.2f} s = {median['nonlinear'] / median['linear']:.0f}x"),
            *rows]


def creep_probability_memory(samples: int, count: int = 40) -> list[tuple[str, str]]:
    """The peak traced memory of a study of ``count`` points, against the memory its draws would
    keep were all the points judged on one pass (24 bytes a draw a point, the figure that grew
    without bound before the points were judged in groups)."""
    import tracemalloc

    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.draws import MEMORY_LIMIT
    from hydrocreep.studies.uncertainty import KEPT_BYTES, uncertainty

    spec = load_spec(REPO / "configs" / "prototype-tolerances.yaml").spec
    base = spec.operating_points[0]
    points = [base.model_copy(update={"name": f"p{k}", "load_flow": base.load_flow * (1 + k / count)})
              for k in range(count)]
    many = spec.model_copy(update={"operating_points": points})
    uncertainty(many.model_copy(update={"operating_points": points[:1]}), samples=1_000, fidelity="linear")  # imports out
    tracemalloc.start()
    started = time.perf_counter()
    uncertainty(many, samples=samples, fidelity="linear")
    elapsed = time.perf_counter() - started
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return [((f"`uncertainty` of {count} points x {samples:,} draws, in process: peak traced memory / the draws "
              f"of every point at once (goal: under the limit of {MEMORY_LIMIT / 2**20:.0f} MiB whatever the points)"),
             f"{peak / 1e6:.0f} MB / {KEPT_BYTES * samples * count / 1e6:.0f} MB, {elapsed:.1f} s")]


def small_light_spec(folder: Path) -> Path:
    """The prototype made small and light, near the creep boundary: 8 pistons, a rotor of
    0.002 kg*m^2, 0.4 L of oil (zeta 0.012), four points from 40 to 48 L/min."""
    text = (REPO / "configs" / "prototype.yaml").read_text()
    for old, new in (("pistons: 9", "pistons: 8"), ("rotor_inertia: 0.01 kg*m^2", "rotor_inertia: 0.002 kg*m^2"),
                     ("fluid_volume: 1 L", "fluid_volume: 0.4 L")):
        text = text.replace(old, new)
    head, tail = text.split("operating_points:")
    points = "".join(f"  - {{name: q{q}, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: {q} L/min}}\n"
                     for q in (40, 43, 45, 48))
    path = folder / "small-light.yaml"
    path.write_text(head + "operating_points:\n" + points + "gate:" + tail.split("gate:", 1)[1])
    return path


def floors(repeat: int, quick: bool) -> list[tuple[str, str]]:
    """The rows of issue 34 taken here, each against its floor, all commands taken in turn
    (:func:`_interleaved`): a tolerance spec's judge against ``import numpy`` (no pint), and
    pydantic's schema build in a process; the piston fidelity of the prototype and of a small
    light design against the linear judge of the same (long simulations:
    :func:`long_simulations`)."""
    command = _hydrocreep()
    with tempfile.TemporaryDirectory() as folder:
        small = str(small_light_spec(Path(folder)))
        found = _interleaved({
            "tolerances": [*command, "judge", "configs/prototype-tolerances.yaml", "--fidelity", "linear"],
            "numpy": [sys.executable, "-c", "import numpy"],
            "piston": [*command, "judge", "configs/prototype.yaml", "--fidelity", "piston"],
            "linear": [*command, "judge", "configs/prototype.yaml", "--fidelity", "linear"],
            "small piston": [*command, "judge", small, "--fidelity", "piston"],
            "small linear": [*command, "judge", small, "--fidelity", "linear"]}, repeat)
        peaks = {"small piston": _cli(["judge", small, "--fidelity", "piston"], 1)[1]}
    schema = subprocess.run([sys.executable, "-c", ("import time; import hydrocreep.specfile.models as m; "
                             "t = time.process_time(); m.DesignSpec.model_rebuild(force=True); "
                             "print(time.process_time() - t)")], cwd=REPO, capture_output=True, text=True, check=True)
    return [
        ("`judge configs/prototype-tolerances.yaml --fidelity linear` against `python -c \"import numpy\"` (no pint)",
         f"{found['tolerances']} / {found['numpy']} = {found['tolerances'].wall - found['numpy'].wall:+.2f} s wall"),
        ("pydantic's schema build of the spec models, once a process", f"{float(schema.stdout) * 1e3:.0f} ms CPU"),
        ("`judge configs/prototype.yaml --fidelity piston` (2 points) / `--fidelity linear`",
         f"{found['piston']} / {found['linear']} = {ratio(found['piston'], found['linear'])}"),
        (("`judge --fidelity piston` of a small light design (8 pistons, 0.002 kg*m^2, 0.4 L, 4 points near the "
         "boundary) / `--fidelity linear`; its peak memory"),
         (f"{found['small piston']} / {found['small linear']} = {ratio(found['small piston'], found['small linear'])}; "
         f"{peaks['small piston']:.0f} MB")),
    ]


def _hydrocreep() -> list[str]:
    """The command line of the installed ``hydrocreep`` (or of the checkout's module)."""
    executable = shutil.which("hydrocreep")
    return [executable] if executable else [sys.executable, "-m", "hydrocreep"]


def long_simulations(repeat: int, quick: bool) -> list[tuple[str, str]]:
    """``simulate`` of the creeping prototype for 10, 100 and 1000 s (some 130, 1,300 and
    13,000 creep cycles), text, taken in turn (:func:`_interleaved`): a creeping run's cycle is
    copied, not solved again (docs/derivations.md, section 22), so the goal is the long run
    within 2x of the short one; and the peak memory of each with its traces, JSON and CSV,
    written a chunk at a time (at most 2,000,001 samples: 62,281 at 10 s, 622,801 at 100 s)."""
    simulate = [*_hydrocreep(), "simulate", "configs/prototype.yaml", "--duration"]
    durations = ["10 s", "100 s"] if quick else ["10 s", "100 s", "1000 s"]
    found = _interleaved({duration: [*simulate, duration] for duration in durations}, repeat)
    short = found[durations[0]]
    rows = [((f"`simulate --duration \"{duration}\"` / `\"10 s\"` of the creeping prototype, text, medians of "
              f"{repeat} runs taken in turn{' (goal: within 2x)' if duration == durations[-1] else ''}"),
             f"{ratio(found[duration], short)} ({found[duration]} / {short})") for duration in durations[1:]]
    with tempfile.TemporaryDirectory() as folder:
        formats = {"text": [], "JSON": ["--format", "json", "--trace", "-o", str(Path(folder, "t.json"))],
                   "CSV": ["--csv", str(Path(folder, "t.csv"))]}
        peaks = {(name, duration): _cli(["simulate", "configs/prototype.yaml", "--duration", duration, *extra], 1)[1]
                 for name, extra in formats.items() for duration in durations}
    for name in formats:
        rows.append((f"peak memory of `simulate`, {name}{' with the trace' if name == 'JSON' else ''}: "
                     + " / ".join(durations), " / ".join(f"{peaks[name, d]:.0f} MB" for d in durations)))
    return rows


def advice(repeat: int, quick: bool) -> list[tuple[str, str]]:
    """The advice against its floor, the same judgement without it, in process, CPU time (the
    machine is shared: CPU time is what the work costs), medians of ``repeat`` taken in turn: a
    spec of 10,000 points at ``--fidelity linear``, half of them failing and so advised (12
    parameters each), its load flows 400 values repeated (so 200 distinct points advised);
    the same spec with 10,000 distinct load flows (10 to 50 L/min, some 5,300 advised); with
    distinct swash angles (20 to 40 deg) as well (some 6,300 advised), whose points share no
    damping ratio along a design parameter's grid; and the prototype (one of its two points
    advised)."""
    from hydrocreep.gate.judge import judge_specs
    from hydrocreep.specfile.loader import load_spec

    def cpu(function: Callable[[], object]) -> float:
        start = time.process_time()
        function()
        return time.process_time() - start

    count = 2_000 if quick else 10_000
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        template = (REPO / "configs" / "prototype.yaml").read_text()
        points = "\n".join(f"  - {{name: p{k}, swash_angle: 30 deg, supply_pressure: 10 MPa, "
                           f"load_flow: {10 + (k % 400) / 10} L/min}}" for k in range(count))
        big = Path(folder, "big.yaml")
        big.write_text(template.split("operating_points:")[0] + "operating_points:\n" + points + "\n")
        distinct = Path(folder, "distinct.yaml")
        distinct.write_text(template.split("operating_points:")[0] + "operating_points:\n" + "\n".join(
            f"  - {{name: p{k}, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: {10 + k * 40 / count:.4f} L/min}}"
            for k in range(count)) + "\n")
        swash = Path(folder, "swash.yaml")   # the swash angle too varies: no two points share a damping ratio
        swash.write_text(template.split("operating_points:")[0] + "operating_points:\n" + "\n".join(
            f"  - {{name: p{k}, swash_angle: {20 + 20 * ((k * 7919) % count) / count:.4f} deg, supply_pressure: 10 MPa, "
            f"load_flow: {10 + k * 40 / count:.4f} L/min}}" for k in range(count)) + "\n")
        specs = ((f"one spec of {count:,} points", big), (f"one spec of {count:,} distinct points", distinct),
                 (f"one spec of {count:,} distinct points and swash angles", swash),
                 ("configs/prototype.yaml", REPO / "configs" / "prototype.yaml"))
        for name, path in specs:
            loaded = [load_spec(path)]
            times: dict[object, list[float]] = {None: [], False: []}
            for _ in range(repeat):
                for advise in times:
                    times[advise].append(cpu(lambda advise=advise, loaded=loaded: judge_specs(loaded, fidelity="linear",
                                                                                              advise=advise)))
            advised, floor = statistics.median(times[False]), statistics.median(times[None])
            rows.append(((f"`judge` of {name} at `--fidelity linear`, in process: with its advice / without (the "
                          f"floor; goal for 10,000 points: within 3x), CPU, medians of {repeat}"),
                         f"{advised:.3f} s / {floor:.3f} s = {advised / floor:.2f}x"))
    return rows


def prototype_points(folder: Path, points: list[tuple[str, float, float, float]]) -> Path:
    """The prototype (configs/prototype.yaml) with ``points`` (name, swash angle [deg], supply
    pressure [MPa], load flow [L/min]) as its operating points."""
    head, tail = (REPO / "configs" / "prototype.yaml").read_text().split("operating_points:")
    rows = "".join(f"  - {{name: {name}, swash_angle: {delta:g} deg, supply_pressure: {pressure:g} MPa, "
                   f"load_flow: {flow:g} L/min}}\n" for name, delta, pressure, flow in points)
    path = folder / f"prototype-{len(points)}.yaml"
    path.write_text(head + "operating_points:\n" + rows + "gate:" + tail.split("gate:", 1)[1])
    return path


def pistons(repeat: int, quick: bool) -> list[tuple[str, str]]:
    """``judge --fidelity piston`` of the prototype's rated point alone (goal: under 2 s) and of
    ten points of it, 20-47 deg, 8-17 MPa, 26-44 L/min (goal: under 10 s), each against
    ``--fidelity linear`` of the same spec; CPU (user + system) and wall, medians of ``repeat``
    taken in turn (:func:`_interleaved`); peak memory of one run each."""
    command = [*_hydrocreep(), "judge"]
    ten = [(f"p{k}", 20 + 3 * k, 8 + k, 26 + 2 * k) for k in range(10)]
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        specs = {"the rated point": str(prototype_points(Path(folder), [("rated", 30, 10, 40)])),
                 "ten points": str(prototype_points(Path(folder), ten[:3] if quick else ten))}
        for (name, spec), goal in zip(specs.items(), ("2 s", "10 s")):
            found = _interleaved({"piston": [*command, spec, "--fidelity", "piston"],
                                  "linear": [*command, spec, "--fidelity", "linear"]}, repeat)
            peak = _cli(["judge", spec, "--fidelity", "piston"], 1)[1]
            rows.append(((f"`judge --fidelity piston` of the prototype, {name} (goal: under {goal} CPU) / "
                          f"`--fidelity linear`, medians of {repeat}; its peak memory"),
                         (f"CPU {found['piston'].cpu:.2f} s / {found['linear'].cpu:.2f} s = "
                          f"{found['piston'].cpu / found['linear'].cpu:.1f}x (wall {found['piston'].wall:.2f} s / "
                          f"{found['linear'].wall:.2f} s); {peak:.0f} MB")))
    return rows

#: The sections that ``--section`` runs alone, each with its own (full, quick) sizes.
def folder_memory(quick: bool) -> list[tuple[str, str]]:
    """The peak memory (RSS) of ``judge`` of a generated folder of 10,000 specs against one of
    1,000 (100 and 1,000 with ``quick``), JSON and SARIF to standard output, at the default
    fidelity and at linear: judged and written in chunks (hydrocreep/gate/chunks.py), the peak
    should not grow with the folder (goal: within 1.3x). One run each (a peak varies little)."""
    small, large = (100, 1000) if quick else (1000, 10_000)
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for count in (small, large):
            Path(folder, str(count)).mkdir()
        folders = {count: str(generated_designs(Path(folder, str(count)), count)) for count in (small, large)}
        for fidelity in ("nonlinear", "linear"):
            for name in ("json", "sarif"):
                found = {count: _cli(["judge", target, "--format", name, "--fidelity", fidelity], 1)
                         for count, target in folders.items()}
                (fast, low), (slow, high) = found[small], found[large]
                rows.append(((f"`judge` of {large:,} specs / of {small:,}, --format {name}, --fidelity {fidelity}: "
                              "peak memory (goal: within 1.3x); wall time"),
                             f"{high:.0f} MB / {low:.0f} MB = {high / low:.2f}x; {slow:.1f} s / {fast:.1f} s"))
    return rows


SECTIONS: dict[str, Callable[[bool], list[tuple[str, str]]]] = {
    "long-simulations": lambda quick: long_simulations(3 if quick else 5, quick),
    "advice": lambda quick: advice(3 if quick else 5, quick),
    "folder-memory": folder_memory,
    "default-fidelity": lambda quick: nonlinear_against_linear(3 if quick else 7),
    "pistons": lambda quick: pistons(3, quick),
    "nameplate": lambda quick: smooth_running(3 if quick else 5) + confidence_memory(quick),
    "floors": lambda quick: floors(3 if quick else 5, quick),
    "probability-gate": lambda quick: creep_probability_fidelity(3, 10**5 if quick else 10**6, verdicts_only=True),
    "uncertainty-fidelity": lambda quick: creep_probability_fidelity(1, 10**5 if quick else 10**6),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes, for a smoke test")
    parser.add_argument("--section", choices=sorted(SECTIONS), action="append",
                        help="run this section alone (repeated: these sections, in one run)")
    options = parser.parse_args()
    quick = options.quick
    # start-up is measured as an installed package runs: with its modules' bytecode compiled
    # (pip compiles it on install; where PYTHONDONTWRITEBYTECODE is set, a checkout would
    # otherwise compile hydrocreep's modules anew in every run, about 45 ms of each)
    compileall.compile_dir(REPO / "hydrocreep", quiet=1)
    rows = [("machine", f"{os.cpu_count()} cores, Python {sys.version.split()[0]}, numpy {np.__version__}")]
    if options.section is not None:
        for section in options.section:
            rows += SECTIONS[section](quick)
        _print_table(rows)
        return
    rows += throughput(10**5 if quick else 10**6, 2_000 if quick else 20_000, 3 if quick else 5)
    rows += sweep_map(300 if quick else 1000, 3)
    rows += simulation(3 if quick else 7)
    rows += threshold_accuracy(40 if quick else 400)
    rows += command_line(3 if quick else 11)
    rows += user_paths(3 if quick else 5, quick)
    rows += rig_fit(1 if quick else 3)
    rows += nonlinear_against_linear(3 if quick else 7)
    rows += study_fidelities(3 if quick else 5)
    rows += smooth_running(3 if quick else 5)
    rows += confidence_memory(quick)
    rows += creep_probability(3 if quick else 5, 10**5 if quick else 10**6)
    rows += creep_probability_fidelity(1 if quick else 3, 10**4 if quick else 10**6)
    rows += creep_probability_memory(30_000 if quick else 300_000)
    rows += floors(3 if quick else 5, quick)
    rows += long_simulations(3 if quick else 5, quick)
    rows += advice(3 if quick else 5, quick)
    rows += folder_memory(quick)
    rows += pistons(3, quick)
    _print_table(rows)


def _print_table(rows: list[tuple[str, str]]) -> None:
    print("| benchmark | result |\n|---|---|")
    for name, value in rows:
        print(f"| {name} | {value} |")


if __name__ == "__main__":
    main()

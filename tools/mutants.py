"""Mutants of the validity checks: each one must make some test fail.

Each mutant below changes one check of :mod:`hydrocreep.model.validity` (and the interval test
of :mod:`hydrocreep.model.parameters` it rests on) or of the spec layer (``hydrocreep/specfile/``):
a comparison flipped, a check dropped, a bound changed. The runner copies the repository's
working files (no ``.git``) into a temporary folder once, runs the named test files there
unmutated (they must pass), then applies each mutant in turn to that copy, runs the same files
(the fast tier, stopping at the first failure) and restores the file. A mutant no test kills is
a check the tests do not hold: the run lists it and exits 1.

    python tools/mutants.py            # every mutant (a few minutes on 2 cores)
    python tools/mutants.py V2 S7      # the named ones
    python tools/mutants.py --list     # the list, without running

docs/testing.md says what the set found. tests/test_mutant_list.py checks, in the fast tier,
that each mutant's original text is still found exactly once in its file (so that a change to
a check shows here rather than leaving a mutant that mutates nothing).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

#: The test files that hold the validity check (the API, the studies that refuse a point);
#: tests/test_check_edges.py, which holds the edges the others did not, runs first (a run stops
#: at its first failure).
VALIDITY_TESTS = ("tests/test_check_edges.py", "tests/test_registry.py", "tests/test_api.py",
                  "tests/test_api_arguments.py", "tests/test_uncertainty.py", "tests/test_load_changes.py")
#: The test files that hold the spec layer's checks (loading, messages, units, examples).
SPEC_TESTS = ("tests/test_check_edges.py", "tests/test_spec.py", "tests/test_messages.py", "tests/test_registry.py",
              "tests/test_units.py", "tests/test_reliability.py", "tests/test_consumers.py", "tests/test_examples.py")


@dataclass(frozen=True)
class Mutant:
    """``old`` replaced by ``new`` in ``path`` (``old`` found exactly once there)."""

    id: str
    path: str
    old: str
    new: str
    what: str
    tests: tuple[str, ...]


V = "hydrocreep/model/validity.py"
P = "hydrocreep/model/parameters.py"
M = "hydrocreep/specfile/models.py"
MS = "hydrocreep/specfile/sections.py"
MF = "hydrocreep/specfile/fluid_spec.py"
ML = "hydrocreep/specfile/load_spec.py"
F = "hydrocreep/specfile/fields.py"
T = "hydrocreep/specfile/tolerances.py"
U = "hydrocreep/specfile/units.py"
N = "hydrocreep/specfile/numbers.py"

MUTANTS: tuple[Mutant, ...] = (
    # -- hydrocreep/model/validity.py and the interval test it uses ---------------------------
    Mutant("V1", V, "inside = inside & (v == np.round(v))", "inside = inside",
           "the fractional piston count passes", VALIDITY_TESTS),
    Mutant("V2", V, "inside = inside | np.isnan(v)", "inside = inside",
           "a NaN Coulomb torque (Eq. 4 at the start state) is refused", VALIDITY_TESTS),
    Mutant("V3", V, 'if q.field == "coulomb_friction_torque":', 'if q.field != "coulomb_friction_torque":',
           "NaN passes for every field but the Coulomb torque", VALIDITY_TESTS),
    Mutant("V4", V, "        reasons.extend(dataclasses.replace(r, mask=np.broadcast_to(r.mask, shape)) for r in joint)\n",
           "", "the joint constraints are dropped", VALIDITY_TESTS),
    Mutant("V5", V, "invalid = invalid | reason.mask", "invalid = invalid & reason.mask",
           "a point is invalid only when every reason refuses it", VALIDITY_TESTS),
    Mutant("V6", V, "over = ~(total <= 2.0 * math.pi * (1.0 + CIRCLE_TOLERANCE))", "over = ~(total <= 2.0 * math.pi)",
           "wrap angles that fill the circle exactly (rounded from text) are refused", VALIDITY_TESTS),
    Mutant("V7", V, "over = ~(total <= 2.0 * math.pi * (1.0 + CIRCLE_TOLERANCE))", "over = total > 3.0 * math.pi",
           "the wrap angles' sum bound moved to 540 deg", VALIDITY_TESTS),
    Mutant("V8", V, "beyond = ~(np.asarray(swash_angle, dtype=float) < max_swash_angle(transformer.wrap_angle_T))",
           "beyond = ~(np.asarray(swash_angle, dtype=float) <= max_swash_angle(transformer.wrap_angle_T))",
           "the swash angle at exactly pi - alpha_T/2 passes", VALIDITY_TESTS),
    Mutant("V9", V, "    if swash_angle is not None:\n        with", "    if False:\n        with",
           "the swash-angle limit of Eq. 1 is dropped", VALIDITY_TESTS),
    Mutant("V10", V, "(np.abs(np.atleast_1d(assessment.steady_speed)) > MAX_STEADY_SPEED)",
           "(np.abs(np.atleast_1d(assessment.steady_speed)) > 10 * MAX_STEADY_SPEED)",
           "the steady-speed bound moved tenfold", VALIDITY_TESTS),
    Mutant("V11", V, "return Validity(~(overflow | too_fast), reasons)", "return Validity(~overflow, reasons)",
           "a steady speed beyond the bound is valid", VALIDITY_TESTS),
    Mutant("V12", V, "overflow = np.atleast_1d(assessment.non_finite())",
           "overflow = np.zeros_like(np.atleast_1d(assessment.non_finite()))",
           "an overflowing model quantity is valid", VALIDITY_TESTS),
    Mutant("V13", V, "    if not validity.all_valid:\n", "    if False:\n",
           "require_valid raises for nothing", VALIDITY_TESTS),
    Mutant("V14", V, "return bool(np.all(self.valid))", "return bool(np.any(self.valid))",
           "all_valid holds when one point is", VALIDITY_TESTS),
    Mutant("V15", P, "above = v >= self.low if self.low_included else v > self.low",
           "above = v > self.low if self.low_included else v >= self.low",
           "the lower ends of the intervals swap inclusion", VALIDITY_TESTS),
    Mutant("V16", P, "below = v <= self.high if self.high_included else v < self.high",
           "below = v < self.high if self.high_included else v <= self.high",
           "the upper ends of the intervals swap inclusion", VALIDITY_TESTS),
    Mutant("V17", P, "return above & below", "return above",
           "the upper ends of the intervals are dropped", VALIDITY_TESTS),
    # -- hydrocreep/specfile/ ------------------------------------------------------------------
    Mutant("S1", F, "too_low = minimum is not None and (value <= minimum if exclusive_minimum else value < minimum)",
           "too_low = minimum is not None and (value < minimum if exclusive_minimum else value <= minimum)",
           "a field's lower bound swaps inclusion", SPEC_TESTS),
    Mutant("S2", F, "too_high = maximum is not None and (value >= maximum if exclusive_maximum else value > maximum)",
           "too_high = maximum is not None and (value > maximum if exclusive_maximum else value >= maximum)",
           "a field's upper bound swaps inclusion", SPEC_TESTS),
    Mutant("S3", F, "    if too_low or too_high:\n", "    if too_low:\n",
           "no field has an upper bound", SPEC_TESTS),
    Mutant("S4", F, "        if not math.isfinite(value):\n            raise PydanticCustomError(\"number\"",
           "        if False:\n            raise PydanticCustomError(\"number\"",
           "a plain number may be infinite", SPEC_TESTS),
    Mutant("S5", F, "if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):",
           "if not isinstance(raw, (int, float, str)):", "a boolean is taken for a number", SPEC_TESTS),
    Mutant("S6", F, "if not (math.isfinite(value) and value > 0.0):", "if not math.isfinite(value):",
           "a percentage of 0 % or below is taken", SPEC_TESTS),
    Mutant("S7", F, "        if low > high:\n            raise PydanticCustomError(\n                \"range\"",
           "        if False:\n            raise PydanticCustomError(\n                \"range\"",
           "a range that runs backwards is taken", SPEC_TESTS),
    Mutant("S8", F, "if not 1 <= len(items) <= 2:", "if not 1 <= len(items) <= 3:",
           "a range of three values is taken", SPEC_TESTS),
    Mutant("S9", MS, "Field(ge=low if q.low_included else None,",
           "Field(ge=low - 1 if q.low_included else None,", "a machine of no pistons is taken", SPEC_TESTS),
    Mutant("S10", MS, "kind = Annotated[StrictInt, Field(", "kind = Annotated[float, Field(",
           "a fractional piston count is taken by the spec", SPEC_TESTS),
    Mutant("S11", MF, "if (self.bulk_modulus is None) == (self.compressibility is None):",
           "if self.bulk_modulus is None and self.compressibility is None:",
           "both the bulk modulus and the compressibility are taken", SPEC_TESTS),
    Mutant("S12", MF, "        if len(ways) != 1:\n", "        if not ways:\n",
           "two ways of giving the viscosity are taken", SPEC_TESTS),
    Mutant("S13", MF, "if (self.iso_vg is None) != (self.viscosity_index is None):", "if False:",
           "an ISO VG grade without its viscosity index is taken", SPEC_TESTS),
    Mutant("S14", MF, "            if extra:\n", "            if False:\n",
           "a density with one viscosity is taken", SPEC_TESTS),
    Mutant("S15", MF, "        elif self.density is None:\n", "        elif False:\n",
           "a kinematic viscosity without a density is taken", SPEC_TESTS),
    Mutant("S16", MF, "if self.density_temperature is not None and self.thermal_expansion is None:", "if False:",
           "a density temperature without a thermal expansion is taken", SPEC_TESTS),
    Mutant("S17", MF, "if len(self.kinematic_viscosity) != 2:", "if len(self.kinematic_viscosity) < 2:",
           "three kinematic viscosity points are taken", SPEC_TESTS),
    Mutant("S18", MF, "        if t1 == t2:\n", "        if False:\n",
           "two kinematic viscosity points at one temperature are taken", SPEC_TESTS),
    Mutant("S19", MF, "if not nu1 > nu2:", "if not nu1 >= nu2:",
           "a kinematic viscosity that stays level with temperature is taken", SPEC_TESTS),
    Mutant("S20", ML, "if self.model == \"stribeck\" and self.stribeck_speed is None:", "if False:",
           "a Stribeck friction without its speed is taken", SPEC_TESTS),
    Mutant("S21", ML, "            if self.coefficient is not None and pair:\n", "            if False:\n",
           "a throttle given both a coefficient and a rated pair is taken", SPEC_TESTS),
    Mutant("S22", ML, "if self.coefficient is None and (self.rated_flow is None or self.rated_pressure is None):",
           "if self.coefficient is None and self.rated_flow is None and self.rated_pressure is None:",
           "a throttle given half a rated pair is taken", SPEC_TESTS),
    Mutant("S23", ML, "        if self.type == \"constant-flow\" and (self.coefficient", "        if False and (self.coefficient",
           "a constant-flow load with a throttle size is taken", SPEC_TESTS),
    Mutant("S24", ML, "if self.type == \"throttle\" and self.cavitation is not None:", "if False:",
           "a throttle load with a cavitation model is taken", SPEC_TESTS),
    Mutant("S25", M, "            if path not in advisable:\n", "            if False:\n",
           "advice on an unknown parameter is taken", SPEC_TESTS),
    Mutant("S26", M, "            if not low < high:\n", "            if not low <= high:\n",
           "advice bounds that are equal are taken", SPEC_TESTS),
    Mutant("S27", M, "if not isinstance(pair, list) or len(pair) != 2 or", "if not isinstance(pair, list) or",
           "advice bounds of one or three values are taken", SPEC_TESTS),
    Mutant("S28", M, "            if throttled and point.tank_pressure:\n", "            if False:\n",
           "a tank pressure with a throttle load is taken", SPEC_TESTS),
    Mutant("S29", M, "    if isinstance(raw, bool):\n        raise ValueError(f\"expected a value with the field's unit",
           "    if False:\n        raise ValueError(f\"expected a value with the field's unit",
           "a boolean tolerance width is taken", SPEC_TESTS),
    Mutant("S30", M, "    if isinstance(raw, str) and re.fullmatch(r\"\\d{4}-\\d{2}-\\d{2}\", raw.strip()):",
           "    if isinstance(raw, str):", "a date in another form than YYYY-MM-DD is taken", SPEC_TESTS),
    Mutant("S31", M, "samples: Annotated[StrictInt, Field(ge=100,", "samples: Annotated[StrictInt, Field(ge=1,",
           "a creep probability from fewer than 100 draws is taken", SPEC_TESTS),
    Mutant("S32", M, "operating_points: Annotated[list[OperatingPointSpec], Field(min_length=1)]",
           "operating_points: Annotated[list[OperatingPointSpec], Field(min_length=0)]",
           "a spec of no operating points is taken", SPEC_TESTS),
    Mutant("S33", T, "        if not value > 0:\n            raise InputError(f\"{key} must be positive, got {raw!r}\")\n"
           "        return value, True",
           "        if False:\n            raise InputError(f\"{key} must be positive, got {raw!r}\")\n"
           "        return value, True",
           "a tolerance of 0 % or below is taken", SPEC_TESTS),
    Mutant("S34", T, "    if not value > 0:\n        raise InputError(f\"{key} must be positive, got {raw!r}\")\n    return",
           "    if not value >= 0:\n        raise InputError(f\"{key} must be positive, got {raw!r}\")\n    return",
           "a tolerance width of 0 is taken", SPEC_TESTS),
    Mutant("S35", T, "    if path not in TOLERABLE:\n", "    if path not in BY_PATH:\n",
           "a tolerance on a quantity that takes none is taken", SPEC_TESTS),
    Mutant("S36", T, "        if name == TEMPERATURE:\n", "        if False:\n",
           "a relative width on the temperature is taken", SPEC_TESTS),
    Mutant("S37", T, "    if extra:\n", "    if False:\n",
           "a tolerance with another distribution's width is taken", SPEC_TESTS),
    Mutant("S38", T, "or not math.isfinite(raw) or not raw > 1:", "or not math.isfinite(raw) or not raw >= 1:",
           "a lognormal factor of 1 is taken", SPEC_TESTS),
    Mutant("S39", T, "    if not isinstance(truncate, bool):\n", "    if False:\n",
           "a truncate that is not true or false is taken", SPEC_TESTS),
    # (dropping `or self.kind == "lognormal"` there is no mutant: a lognormal's width is relative)
    Mutant("S40", T, "if (self.relative or self.kind == \"lognormal\") and not nominal > 0:",
           "if (self.relative or self.kind == \"lognormal\") and nominal < 0:",
           "a relative width or a lognormal about a nominal of 0 is drawn", SPEC_TESTS),
    Mutant("S41", U, "    if isinstance(text, (int, float)):\n        raise _missing_unit(text, dimension)\n",
           "    if isinstance(text, (int, float)):\n        return float(text)\n",
           "a number without a unit is taken for a dimensional field", SPEC_TESTS),
    Mutant("S42", U, "if dimension.name == \"temperature\" and value <= 0.0:",
           "if dimension.name == \"temperature\" and value < 0.0:",
           "a temperature of absolute zero is taken", SPEC_TESTS),
    Mutant("S43", U, "    if not _has_dimension(quantity, dimension):\n", "    if False:\n",
           "a value of the wrong dimension (pint's units) is taken", SPEC_TESTS),
    Mutant("S44", U, "    if entry is None or entry[0] != dimension.name:\n", "    if entry is None:\n",
           "a common unit of the wrong dimension is taken", SPEC_TESTS),
    Mutant("S45", U, "    if _NOT_FINITE.match(text):\n", "    if False:\n",
           "an infinite value with a unit is taken", SPEC_TESTS),
    Mutant("S46", N, "    if _UNDERSCORE_IN_NUMBER.search(text):\n", "    if False:\n",
           "a number with an underscore between digits is read as Python reads it", SPEC_TESTS),
    Mutant("S47", N, "foreign = next((c for c in text if c.isdecimal() and not c.isascii()), None)",
           "foreign = None", "a digit of another script is read as a number", SPEC_TESTS),
)

#: What is copied into the scratch folder: the package, its tests and what they read.
_IGNORED = shutil.ignore_patterns(".git", ".ci", "__pycache__", "*.egg-info", ".mypy_cache", ".ruff_cache",
                                  ".pytest_cache", ".hypothesis", "site", "build")


def applied(text: str, mutant: Mutant) -> str:
    """``text`` with ``mutant`` applied; ValueError unless its original is found exactly once."""
    found = text.count(mutant.old)
    if found != 1:
        raise ValueError(f"{mutant.id}: its original text is found {found} times in {mutant.path}, not once")
    return text.replace(mutant.old, mutant.new)


def _pytest(copy: Path, tests: tuple[str, ...], *extra: str) -> subprocess.CompletedProcess[str]:
    """The fast tier of ``tests`` in ``copy``, on the copy's package (first on the path)."""
    env = {**os.environ, "PYTHONPATH": str(copy), "PYTHONDONTWRITEBYTECODE": "1"}
    command = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "not slow", "--no-header",
               "-o", "addopts=--strict-markers", *extra, *tests]
    return subprocess.run(command, cwd=copy, env=env, capture_output=True, text=True, check=False, timeout=1800)


def _check_copy(copy: Path) -> None:
    """The copy's package is the one its tests import (not the installed one)."""
    env = {**os.environ, "PYTHONPATH": str(copy)}
    where = subprocess.run([sys.executable, "-c", "import hydrocreep; print(hydrocreep.__file__)"], cwd=copy, env=env,
                           capture_output=True, text=True, check=True).stdout.strip()
    if not Path(where).resolve().is_relative_to(copy.resolve()):
        raise SystemExit(f"the copy's tests would import {where}, not the copy's package")


def run(mutants: tuple[Mutant, ...], workers: str) -> list[Mutant]:
    """Apply each mutant in a scratch copy and run its tests; the mutants no test kills."""
    survivors: list[Mutant] = []
    with tempfile.TemporaryDirectory(prefix="hydrocreep-mutants-") as scratch:
        copy = Path(scratch) / "repo"
        shutil.copytree(REPO, copy, ignore=_IGNORED)
        _check_copy(copy)
        every = tuple(sorted({t for m in mutants for t in m.tests}))
        baseline = _pytest(copy, every, "-n", workers)
        if baseline.returncode != 0:
            raise SystemExit("the tests fail without a mutant:\n" + baseline.stdout[-3000:])
        for mutant in mutants:
            target = copy / mutant.path
            original = target.read_text()
            target.write_text(applied(original, mutant))
            start = time.monotonic()
            try:
                result = _pytest(copy, mutant.tests, "-x", "-n", workers)
            finally:
                target.write_text(original)
            killed = result.returncode == 1
            if result.returncode not in (0, 1):  # a collection error or an interrupted run also kills, but say so
                killed = True
            verdict = "killed" if killed else "SURVIVED"
            print(f"{mutant.id:>4} {verdict:8} {time.monotonic() - start:5.1f} s  {mutant.path}: {mutant.what}", flush=True)
            if not killed:
                survivors.append(mutant)
    return survivors


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ids", nargs="*", help="mutants to run (default: all)")
    parser.add_argument("--list", action="store_true", help="list the mutants and exit")
    parser.add_argument("-n", "--workers", default="0", help="pytest-xdist workers per run (default 0: in process)")
    arguments = parser.parse_args(argv)
    chosen = tuple(m for m in MUTANTS if not arguments.ids or m.id in arguments.ids)
    unknown = set(arguments.ids) - {m.id for m in MUTANTS}
    if unknown:
        parser.error(f"no mutant {', '.join(sorted(unknown))}")
    if arguments.list:
        for m in chosen:
            print(f"{m.id:>4}  {m.path}: {m.what}")
        return 0
    for m in chosen:  # every original is found once before anything runs
        applied((REPO / m.path).read_text(), m)
    survivors = run(chosen, arguments.workers)
    print(f"{len(chosen) - len(survivors)} of {len(chosen)} mutants killed"
          + (f"; survivors: {', '.join(m.id for m in survivors)}" if survivors else ""))
    return 1 if survivors else 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Judge spec files: find them, load them, assess every operating point, apply the gate.

All operating points of all readable files are assessed in one vectorised call. A file that
cannot be read or validated contributes its problems and no points; the others are judged.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, fields

import numpy as np

from hydrocreep.assessment import CreepAssessment, Verdict, assess
from hydrocreep.design import Fluid, OperatingConditions, Transformer
from hydrocreep.spec.loader import LoadedSpec, load_spec
from hydrocreep.spec.problems import SpecError, SpecProblem

__all__ = ["SPEC_SUFFIXES", "DesignJudgement", "JudgeReport", "find_spec_files", "judge_specs", "judge_paths"]

SPEC_SUFFIXES = (".yaml", ".yml")

#: Exit codes of ``hydrocreep judge``.
EXIT_PASSED, EXIT_FAILED, EXIT_INVALID = 0, 1, 2


@dataclass(frozen=True)
class DesignJudgement:
    """One spec file's operating points, assessed and gated."""

    loaded: LoadedSpec
    assessment: CreepAssessment
    min_margin: float
    passed: np.ndarray

    @property
    def all_passed(self) -> bool:
        return bool(np.all(self.passed))


@dataclass
class JudgeReport:
    """Everything ``judge`` found: judged designs and the problems of unreadable files."""

    designs: list[DesignJudgement] = field(default_factory=list)
    problems: list[SpecProblem] = field(default_factory=list)

    @property
    def point_count(self) -> int:
        return sum(len(d.passed) for d in self.designs)

    @property
    def failed_count(self) -> int:
        return sum(int(np.count_nonzero(~d.passed)) for d in self.designs)

    @property
    def passed(self) -> bool:
        """True when every point passed and every file was valid."""
        return not self.problems and self.failed_count == 0 and bool(self.designs)

    @property
    def exit_code(self) -> int:
        """0 all passed; 1 a point failed the gate; 2 some input could not be read (the worst wins)."""
        if self.problems or not self.designs:
            return EXIT_INVALID
        return EXIT_FAILED if self.failed_count else EXIT_PASSED

    def warnings(self) -> list[tuple[DesignJudgement, int, str]]:
        """Points whose closed-form start-up drives the load pressure below zero (cavitation),
        where the linear model of Eq. 10 is outside its range: (design, point index, message)."""
        found = []
        for design in self.designs:
            lowest = design.assessment.startup_min_load_pressure
            for index in np.nonzero(lowest < 0.0)[0]:
                found.append((design, int(index), (
                    f"the closed-form start-up takes the load pressure down to {lowest[index] / 1e6:.4g} MPa; "
                    "oil cavitates at 0, so the linear model is outside its range there "
                    "(hydrocreep simulate shows the response with P_B clamped at 0)")))
        return found

    def verdict_counts(self) -> dict[Verdict, int]:
        counts = {verdict: 0 for verdict in Verdict}
        for design in self.designs:
            for verdict in design.assessment.verdicts():
                counts[verdict] += 1
        return counts


def find_spec_files(paths: Iterable[str | os.PathLike[str]]) -> tuple[list[str], list[SpecProblem]]:
    """Expand files and folders (recursively, ``*.yaml``/``*.yml``) into spec files, in order.

    A path that does not exist, or a folder with no spec in it, is a problem, not silence.
    """
    files: list[str] = []
    problems: list[SpecProblem] = []
    seen: set[str] = set()
    for raw in paths:
        path = os.fspath(raw)
        if os.path.isdir(path):
            found = sorted(
                os.path.join(root, name)
                for root, dirs, names in os.walk(path)
                for name in names
                if name.endswith(SPEC_SUFFIXES) and not name.startswith(".")
            )
            if not found:
                problems.append(SpecProblem(path, None, "", "folder holds no *.yaml or *.yml spec files"))
            candidates = found
        elif os.path.exists(path) or os.path.islink(path):
            candidates = [path]
        else:
            problems.append(SpecProblem(path, None, "", "no such file or folder"))
            candidates = []
        for candidate in candidates:
            key = os.path.realpath(candidate)
            if key not in seen:
                seen.add(key)
                files.append(candidate)
    return files, problems


def judge_specs(loaded: Sequence[LoadedSpec], min_margin: float | None = None) -> list[DesignJudgement]:
    """Assess every operating point of the loaded specs in one vectorised pass.

    ``min_margin`` overrides each spec's ``gate.min_margin``.
    """
    if not loaded:
        return []
    transformer, fluid, conditions, counts = _stack(loaded)
    assessment = assess(transformer, fluid, conditions)
    gates = [min_margin if min_margin is not None else item.spec.gate.min_margin for item in loaded]
    passed = assessment.passed(np.repeat(gates, counts))
    judgements = []
    start = 0
    for item, count, gate in zip(loaded, counts, gates):
        part = slice(start, start + count)
        judgements.append(DesignJudgement(item, assessment[part], float(gate), passed[part]))
        start += count
    return judgements


def judge_paths(paths: Iterable[str | os.PathLike[str]], min_margin: float | None = None) -> JudgeReport:
    """Find, load and judge the specs under ``paths``."""
    files, problems = find_spec_files(paths)
    loaded: list[LoadedSpec] = []
    for file in files:
        try:
            loaded.append(load_spec(file))
        except SpecError as error:
            problems.extend(error.problems)
    return JudgeReport(judge_specs(loaded, min_margin), problems)


def _stack(loaded: Sequence[LoadedSpec]) -> tuple[Transformer, Fluid, OperatingConditions, list[int]]:
    """Designs repeated once per operating point, so all points form one set of arrays."""
    counts = [len(item.spec.operating_points) for item in loaded]
    designs = [item.spec.transformer_design() for item in loaded]
    fluids = [item.spec.fluid_properties() for item in loaded]

    def per_point(values: list[object]) -> np.ndarray:
        return np.repeat(np.array(values, dtype=float), counts)

    transformer = Transformer(**{
        f.name: per_point([
            np.nan if getattr(d, f.name) is None else getattr(d, f.name) for d in designs
        ])
        for f in fields(Transformer)
    })
    fluid = Fluid(**{f.name: per_point([getattr(x, f.name) for x in fluids]) for f in fields(Fluid)})
    conditions_list = [item.spec.operating_conditions() for item in loaded]
    conditions = OperatingConditions(**{
        f.name: np.concatenate([np.atleast_1d(getattr(c, f.name)) for c in conditions_list])
        for f in fields(OperatingConditions)
    })
    return transformer, fluid, conditions, counts

"""The mutants of the validity checks (tools/mutants.py) still mutate something: each one's
original text is found exactly once in its file, so a change to a check shows here (in the fast
tier) rather than as a mutant that tests nothing. Running them is tools/mutants.py's job (CI)."""

from __future__ import annotations

import importlib.util
import sys
from types import ModuleType

import pytest

from conftest import REPO


def _mutants() -> ModuleType:
    spec = importlib.util.spec_from_file_location("mutants", REPO / "tools" / "mutants.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("mutants", module)
    spec.loader.exec_module(module)
    return module


MODULE = _mutants()
MUTANTS = MODULE.MUTANTS


@pytest.mark.parametrize("mutant", MUTANTS, ids=lambda m: m.id)
def test_each_mutant_changes_its_check_once(mutant) -> None:  # type: ignore[no-untyped-def]
    text = (REPO / mutant.path).read_text()
    mutated = MODULE.applied(text, mutant)
    assert mutated != text
    for test in mutant.tests:
        assert (REPO / test).is_file(), f"{mutant.id} runs {test}, which does not exist"


def test_every_file_of_the_checks_has_mutants() -> None:
    """validity.py and the spec layer's modules that hold checks (bounds, fields, tolerances)."""
    mutated = {m.path for m in MUTANTS}
    for path in ("hydrocreep/model/validity.py", "hydrocreep/specfile/models.py", "hydrocreep/specfile/sections.py",
                 "hydrocreep/specfile/fluid_spec.py", "hydrocreep/specfile/load_spec.py", "hydrocreep/specfile/fields.py",
                 "hydrocreep/specfile/tolerances.py"):
        assert path in mutated, path
    assert len({m.id for m in MUTANTS}) == len(MUTANTS)

"""The core is a library: importing it pulls in neither the CLI nor the spec layer."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import REPO


def modules_after(statement: str) -> set[str]:
    code = f"import sys; {statement}; print('\\n'.join(sorted(sys.modules)))"
    completed = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, check=True)
    return set(completed.stdout.split())


def test_package_import_is_cheap() -> None:
    loaded = modules_after("import hydrocreep")
    assert not {"numpy", "pint", "pydantic", "typer", "rich", "yaml", "scipy"} & loaded


def test_core_needs_only_numpy() -> None:
    loaded = modules_after("import hydrocreep.model.assessment")
    assert "numpy" in loaded
    assert not {"pint", "pydantic", "typer", "rich", "yaml", "scipy"} & loaded


def test_spec_loading_does_not_need_the_cli_or_scipy_integrators() -> None:
    loaded = modules_after("import hydrocreep.gate.judge as j; j.judge_paths(['configs/prototype.yaml'])")
    assert not {"typer", "rich", "scipy.integrate", "scipy.optimize"} & loaded
    assert "pint" not in loaded  # the prototype uses only units of the common-unit table


def test_the_exact_engine_needs_neither_the_integrators_nor_pint() -> None:
    loaded = modules_after(
        "from hydrocreep.specfile.loader import load_spec; from hydrocreep.studies.simulate import run_simulation; "
        "from hydrocreep.specfile.units import parse_quantity, DIMENSIONS; "
        "run_simulation(load_spec('configs/prototype.yaml').spec, duration=parse_quantity('1 s', DIMENSIONS['time']))")
    assert not {"scipy.integrate", "scipy.optimize", "pint"} & loaded


def test_the_piston_model_needs_no_scipy() -> None:
    """Why :mod:`hydrocreep.engines.dop853` is written out: ``import scipy.integrate`` alone costs more
    than the piston model's budget over the exact engine (benchmarks/run.py)."""
    loaded = modules_after(
        "from hydrocreep.specfile.loader import load_spec; from hydrocreep.studies.simulate import run_simulation; "
        "run_simulation(load_spec('configs/prototype.yaml').spec, duration=0.02, model='piston')")
    assert not {"scipy", "pint"} & loaded


@pytest.mark.slow
def test_ruamel_yaml_is_imported_only_to_rewrite_a_spec() -> None:
    """fit --write rewrites a spec through ruamel.yaml's round trip; nothing else needs it."""
    loaded = modules_after(
        "from hydrocreep.cli.app import app; from typer.testing import CliRunner; "
        "CliRunner().invoke(app, ['judge', 'configs/prototype.yaml']); "
        "CliRunner().invoke(app, ['fit', 'configs/prototype.yaml', 'docs/rig/prototype-low-flow-synthetic.csv', "
        "'--params', 'T_s', '--breakaway-time', '0.05 s'])")
    assert "hydrocreep.studies.fit" in loaded and not any(name.startswith("ruamel") for name in loaded)
    rewritten = modules_after("from hydrocreep.specfile.rewrite import Replacement, replace_values; "
                              "replace_values('a: 1\\n', {'a': Replacement(2.0, 'fitted')})")
    assert "ruamel.yaml" in rewritten

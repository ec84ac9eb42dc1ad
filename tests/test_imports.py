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


def test_an_oil_datasheet_is_read_without_pint() -> None:
    """The tolerance spec gives its oil as a datasheet does (``870 kg/m^3``, ``46 mm^2/s``,
    ``6.8 mm^2/s``): units of the common-unit table, so pint (and the dask that pint imports
    to look for it) is not imported to read it."""
    loaded = modules_after("from hydrocreep.specfile.loader import load_spec; "
                           "load_spec('configs/prototype-tolerances.yaml')")
    assert "hydrocreep.specfile.units" in loaded
    assert not {"pint", "dask"} & loaded


def modules_of_command(*arguments: str) -> set[str]:
    """The modules a ``hydrocreep`` command has imported when it exits, in a process of its own."""
    code = ("import atexit, runpy, sys\n"
            "atexit.register(lambda: sys.stderr.write('MODULES ' + ' '.join(sorted(sys.modules)) + '\\n'))\n"
            f"sys.argv = ['hydrocreep', *{list(arguments)!r}]\n"
            "runpy.run_module('hydrocreep', run_name='__main__')\n")
    # exit 1 is a verdict (a point that fails the gate), not a failure of the run
    completed = subprocess.run([sys.executable, "-c", code], check=False, cwd=REPO, capture_output=True, text=True)
    line = [text for text in completed.stderr.splitlines() if text.startswith("MODULES ")]
    assert completed.returncode in (0, 1) and line, completed.stderr
    return set(line[-1].split()[1:])


#: What a judge of a spec without tolerances, plots or sweeps never uses: the numerical engine (the
#: numerical integrator of the pistons), the sweep, the fits of rig runs and maps and their
#: readers, plotting, pint, dask.
UNUSED_BY_A_PLAIN_JUDGE = {"hydrocreep.engines.numerical", "hydrocreep.engines.dop853", "hydrocreep.studies.sweep",
                           "hydrocreep.studies.fit", "hydrocreep.studies.map_fit", "hydrocreep.studies.rig",
                           "hydrocreep.studies.steady_map", "hydrocreep.report.plots", "matplotlib", "pint", "dask",
                           "scipy.integrate", "pandas"}


@pytest.mark.parametrize("fidelity", ["linear", "nonlinear"])
def test_a_plain_judge_imports_only_what_it_uses(fidelity: str) -> None:
    loaded = modules_of_command("judge", "configs/prototype.yaml", "--fidelity", fidelity)
    assert "hydrocreep.gate.judge" in loaded and "hydrocreep.specfile.loader" in loaded
    assert not UNUSED_BY_A_PLAIN_JUDGE & loaded
    # the exact engine only where the judgement needs it, and then on arrays only: the scalar
    # engine and its traces are for simulate
    assert ("hydrocreep.engines.exact_batch" in loaded) == (fidelity == "nonlinear")
    assert not {"hydrocreep.engines.exact", "hydrocreep.engines.trace"} & loaded


def test_a_judge_with_tolerances_imports_its_sampler_but_not_pint() -> None:
    loaded = modules_of_command("judge", "configs/prototype-tolerances.yaml", "--fidelity", "linear")
    assert "hydrocreep.studies.uncertainty" in loaded   # the creep probability of its gate
    assert not (UNUSED_BY_A_PLAIN_JUDGE - {"hydrocreep.studies.sweep"}) & loaded

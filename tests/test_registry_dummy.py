"""Adding a parameter is its registry entry plus its physics (issue 31): dummy quantities declared
in hydrocreep.model.parameters are seen by the spec, its JSON Schema, the sweep, the tolerances, the
fit, the advice and the docs table of quantities, each through the registry.

The tables of those consumers are built when their modules are imported, so the dummies are declared
in a fresh interpreter (this file run as a script, :func:`probe`) before anything reads the
registry: the registry's own source is executed with three entries appended to ``QUANTITIES``, as
if they had been written there, so every table parameters.py derives (``BY_PATH``,
``SWEEPABLE``...) holds them. The script records what each consumer makes of them in a JSON file
that the tests below read.

The dummies need physics, and every field of the solver's inputs is already declared, so they act
on fields the solver has, as ``fluid.bulk_modulus`` acts on the compressibility:

- ``transformer.dummy_thing`` (T_x), the Coulomb friction torque T_c (Eq. 4) shown in N*cm, valid
  in [0, 500) N*cm, typically 50 to 400 N*cm, with every role (sweep, tolerance, advice, fit);
- ``transformer.dummy_number`` (n_x), T_c as a plain number (N*m), valid in [0, 4], sweep only:
  tolerances, advice and fit must refuse it;
- ``dummy_back_pressure`` (P_x), an operating point's back pressure P_T in bar, sweep only.

Nothing beside the registry is edited: the spec's section models take their quantities' fields
from it (:mod:`hydrocreep.specfile.sections`; :func:`test_the_registry_alone_gives_the_spec_field`),
and DesignSpec builds the solver's inputs from its quantities of each target, an operating
point's as the transformer's (:func:`test_a_point_s_dummy_reaches_the_solver_from_the_spec`).

Every reference number below is the dummies' own declaration or a conversion by hand
(1 N*cm = 0.01 N*m, 1 bar = 1e5 Pa), never read back from the code under test.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

PATH, SYMBOL = "transformer.dummy_thing", "T_x"
NUMBER = "transformer.dummy_number"
BACK = "dummy_back_pressure"

#: The three entries, appended to the registry's QUANTITIES as a developer would write them (the
#: point's also among the CONDITIONS, as ``operating_points.dummy_back_pressure``).
ENTRIES = f'''
QUANTITIES = (
    *QUANTITIES,
    Quantity("{PATH}", "{SYMBOL}", "dummy Coulomb friction torque", "transformer", "coulomb_friction_torque",
             "torque", "N*cm", 1e-2, "design", frozenset({{"sweep", "tolerance", "advice", "fit"}}), low=0.0,
             high=5.0, low_included=True, typical=(0.5, 4.0), typical_source="the dummy's own range",
             equation="Eq. 4", short="dummy friction", glyph="T_x"),
    Quantity("{NUMBER}", "n_x", "dummy friction torque in N*m", "transformer", "coulomb_friction_torque", None, "",
             1.0, "design", frozenset({{"sweep"}}), low=0.0, high=4.0, low_included=True, high_included=True),
    Quantity("{BACK}", "P_x", "dummy back pressure at port T", "point", "tank_pressure", "pressure", "bar", 1e5,
             "operation", frozenset({{"sweep"}}), low_included=True),
)
CONDITIONS = (*CONDITIONS, "{BACK}")
'''

#: The prototype (configs/prototype.yaml) with T_c given through the dummy: 300 N*cm = 3 N*m.
SPEC = """\
name: dummy
transformer:
  pistons: 9
  piston_diameter: 20 mm
  pitch_radius: 35 mm
  swash_inclination: 15 deg
  port_wrap_angles: {A: 120 deg, B: 120 deg, T: 120 deg}
  rotor_inertia: 0.01 kg*m^2
  fluid_volume: 1 L
  static_friction_torque: 30.1 N*m
  dummy_thing: 300 N*cm
  loss_coefficients: {viscous: 2.35e4, mechanical: 0.0537, leakage: 4.26e-9}
fluid: {viscosity: 0.04 Pa*s, bulk_modulus: 1.7 GPa}
operating_points:
  - {name: low-flow, swash_angle: 30 deg, supply_pressure: 10 MPa, load_flow: 26 L/min}
"""
#: The spec with a tolerance on each dummy: drawn on the full one, refused on the sweep-only one.
TOLERANCED = SPEC + f"tolerances:\n  {PATH}: {{distribution: uniform, half_width: 50 N*cm}}\n"
REFUSED = SPEC + f"tolerances:\n  {NUMBER}: {{distribution: uniform, half_width: 0.5}}\n"
#: The point creeps (Z/Z0 about 0.87 at T_c = 3 N*m): advice on the full dummy alone, within bounds
#: of its own that reach past its typical range (4 N*m); and advice asked on the sweep-only one.
ADVISED = SPEC + f"advise:\n  parameters: [{PATH}]\n  bounds: {{{PATH}: [100 N*cm, 450 N*cm]}}\n"
UNADVISED = SPEC + f"advise:\n  parameters: [{NUMBER}]\n"
#: Every spec file the script reads, by name.
SPECS = {"dummy": SPEC, "wide": SPEC.replace("300 N*cm", "600 N*cm"),
         "number": SPEC.replace("dummy_thing: 300 N*cm", "dummy_number: 4.5"), "toleranced": TOLERANCED,
         "refused": REFUSED, "advised": ADVISED, "unadvised": UNADVISED,
         "start": SPEC.replace("300 N*cm", "150 N*cm"),
         "point": SPEC.replace("load_flow: 26 L/min", f"load_flow: 26 L/min, {BACK}: 2 bar")}


# --- the script: run in a fresh interpreter ---------------------------------------------------

def _declare_dummies() -> bool:
    """Execute the registry with the dummies appended and install it as
    hydrocreep.model.parameters. Returns whether the registry alone gave the spec models a field."""
    import ast
    import importlib.util

    import hydrocreep.model

    assert "hydrocreep.model.parameters" not in sys.modules, "the registry was read before the dummies"
    found = importlib.util.find_spec("hydrocreep.model.parameters")
    assert found is not None and found.origin is not None and found.loader is not None
    tree = ast.parse(Path(found.origin).read_text(encoding="utf-8"))

    def assigned(node: ast.stmt) -> set[str]:
        targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) else []
        return {t.id for t in targets if isinstance(t, ast.Name)}

    at = next(k for k, node in enumerate(tree.body) if "QUANTITIES" in assigned(node))
    tree.body[at + 1:at + 1] = ast.parse(ENTRIES).body
    module = importlib.util.module_from_spec(found)
    sys.modules[found.name] = module
    exec(compile(tree, found.origin, "exec"), module.__dict__)
    hydrocreep.model.parameters = module

    from hydrocreep.specfile import point_spec, transformer_spec

    assert "hydrocreep.specfile.models" not in sys.modules
    return ("dummy_thing" in transformer_spec.TransformerSpec.model_fields
            and "dummy_number" in transformer_spec.TransformerSpec.model_fields
            and BACK in point_spec.OperatingPointSpec.model_fields)


def _refusal(call: Any) -> str:
    """The message of the HydrocreepError ``call()`` raises ('' where it raises none)."""
    from hydrocreep.errors import HydrocreepError

    try:
        call()
    except HydrocreepError as error:
        return str(error)
    return ""


def _tables(folder: Path) -> dict[str, Any]:
    """The tables built from the registry at import: each role's, and the rows of docs/quantities.md."""
    from hydrocreep.model import parameters
    from hydrocreep.report.quantities import quantities_markdown
    from hydrocreep.specfile.tolerances import TOLERABLE
    from hydrocreep.studies.advice import ADVISABLE
    from hydrocreep.studies.fit import ALIASES

    return {"sweepable": list(parameters.SWEEPABLE), "tolerable": list(TOLERABLE), "advisable": list(ADVISABLE),
            "aliases": ALIASES, "by_role": {role: [q.path for q in parameters.with_role(role)]
                                            for role in ("sweep", "tolerance", "advice", "fit")},
            "docs_rows": [row for row in quantities_markdown().splitlines() if "dummy" in row]}


def _spec(folder: Path) -> dict[str, Any]:
    import numpy as np

    """T_c as the solver gets it from the spec, the messages of values outside the intervals, and
    P_T as the spec reads the point's dummy and as the solver gets it."""
    from hydrocreep.specfile.loader import load_spec

    spec = load_spec(folder / "dummy.yaml").spec
    point = load_spec(folder / "point.yaml").spec
    return {"coulomb": spec.point_inputs(0)[0].coulomb_friction_torque,
            "wide": _refusal(lambda: load_spec(folder / "wide.yaml")),
            "number": _refusal(lambda: load_spec(folder / "number.yaml")),
            "back_read": point.operating_points[0].dummy_back_pressure,
            "back": [float(np.ravel(point.point_inputs(0)[2].tank_pressure)[0]),
                     float(np.ravel(point.operating_conditions().tank_pressure)[0])]}


def _schema(folder: Path) -> dict[str, Any]:
    """The dummies' fields in the JSON Schema of ``hydrocreep schema``."""
    from hydrocreep.specfile.schema import spec_json_schema

    properties = spec_json_schema()["$defs"]["TransformerSpec"]["properties"]
    return {name: properties.get(name) for name in ("dummy_thing", "dummy_number")}


def _direct_margins(folder: Path, torques: list[float], backs: list[float] | None = None) -> list[float]:
    """Z/Z0 of the dummy spec's point with T_c [N*m] (and P_T [Pa]) set on the solver's inputs
    themselves, through no quantity of the registry (the reference the dummies' results are held to)."""
    import dataclasses

    from hydrocreep.model.assessment import assess_points
    from hydrocreep.specfile.loader import load_spec

    t, f, c = load_spec(folder / "dummy.yaml").spec.point_inputs(0)
    return [float(assess_points(dataclasses.replace(t, coulomb_friction_torque=torque), f,
                                c if back is None else dataclasses.replace(c, tank_pressure=back)).margin)
            for torque, back in zip(torques, backs or [None] * len(torques))]


def _sweep(folder: Path) -> dict[str, Any]:
    """Axes of each dummy as the command line gives them, the sweeps' margins, and the message of
    a value outside the interval."""
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.sweep import axis_from_text, run_sweep

    spec = load_spec(folder / "dummy.yaml").spec
    axis = axis_from_text(PATH, values_text="100 N*cm, 200 N*cm, 400 N*cm")
    number = axis_from_text(NUMBER, values_text="1, 2, 4")
    back = axis_from_text(BACK, values_text="1 bar, 3 bar")
    return {"values": axis.values.tolist(), "number_values": number.values.tolist(),
            "back_values": back.values.tolist(),
            "back_margins": run_sweep(spec, [back], fidelity="linear").assessment.margin.tolist(),
            "back_direct": _direct_margins(folder, [3.0, 3.0], [1e5, 3e5]),
            "margins": run_sweep(spec, [axis], fidelity="linear").assessment.margin.tolist(),
            "number_margins": run_sweep(spec, [number], fidelity="linear").assessment.margin.tolist(),
            "direct": _direct_margins(folder, [1.0, 2.0, 4.0]),
            "outside": _refusal(lambda: axis_from_text(PATH, values_text="100 N*cm, 600 N*cm"))}


def _tolerances(folder: Path) -> dict[str, Any]:
    """The tolerance on the full dummy as read, the margins of a study over it, and the message of
    one on the sweep-only dummy."""
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies.uncertainty import uncertainty

    spec = load_spec(folder / "toleranced.yaml").spec
    (tolerance,) = spec.tolerance_list()
    study = uncertainty(folder / "toleranced.yaml", samples=400, seed=1, fidelity="linear")
    (point,) = study.points
    return {"width": tolerance.width, "low": tolerance.low, "high": tolerance.high,
            "quantiles": [float(q) for q in point.margin_quantiles], "ends": _direct_margins(folder, [2.5, 3.5]),
            "refused": _refusal(lambda: load_spec(folder / "refused.yaml"))}


def _fit(folder: Path) -> dict[str, Any]:
    """The fit's names for the dummies, and fits of T_x from 150 N*cm to start-ups simulated with
    T_c = 3 N*m and 6 N*m (past the dummy's interval) set on the solver's input itself (the
    exact engine, no noise)."""
    import dataclasses

    import numpy as np

    from hydrocreep.engines.exact import SlideSystem, simulate_stick_slip
    from hydrocreep.specfile.loader import load_spec
    from hydrocreep.studies import fit
    from hydrocreep.studies.rig import MeasuredRun

    spec = load_spec(folder / "dummy.yaml").spec
    t, f, c = spec.point_inputs(0)
    time = np.arange(0.0, 0.2, 1e-3)
    found: dict[str, Any] = {"by_path": fit.parameter_path(PATH), "by_symbol": fit.parameter_path(SYMBOL),
                             "refused": _refusal(lambda: fit.parameter_path(NUMBER))}
    for truth in (3.0, 6.0):
        system = SlideSystem.from_design(dataclasses.replace(t, coulomb_friction_torque=truth), f, c)
        speed, pressure, _ = simulate_stick_slip(system, 0.2, spec.load.cavitation_model).trace(time)
        run = MeasuredRun("simulated", "low-flow", time, speed, pressure, None, 0.0)
        fitted = fit.fit_runs(load_spec(folder / "start.yaml").spec, [run], [SYMBOL], starts=1)
        found[f"{truth:g} N*m"] = {"parameters": fitted.parameters, "initial": fitted.initial,
                                   "values": fitted.values, "units": fitted.units, "at_bound": fitted.at_bound}
    return found


def _advice(folder: Path) -> dict[str, Any]:
    """``judge --advise`` on the full dummy (its JSON advice, and the margins at the values advised
    with T_c set directly), and judge on a spec that asks advice on the sweep-only one."""
    from typer.testing import CliRunner

    from hydrocreep.cli.app import app

    runner = CliRunner()
    judged = runner.invoke(app, ["judge", str(folder / "advised.yaml"), "--advise", "-f", "json", "--fidelity", "linear"])
    refused = runner.invoke(app, ["judge", str(folder / "unadvised.yaml")])
    (point,) = json.loads(judged.stdout)["points"]
    advice = point.get("advice", [])
    return {"exit": judged.exit_code, "advice": advice,
            "direct": _direct_margins(folder, [entry["value"] for entry in advice]),
            "refused_exit": refused.exit_code, "refused": refused.output}


def probe(folder: Path) -> None:
    """Declare the dummies, then write what each consumer makes of them to ``folder/seen.json``:
    each consumer's findings, or the traceback it ended in (the others are still looked at)."""
    import traceback

    alone = _declare_dummies()
    for name, text in SPECS.items():
        (folder / f"{name}.yaml").write_text(text, encoding="utf-8")
    seen: dict[str, Any] = {"spec_field_from_registry_alone": alone}
    looks = {"tables": _tables, "spec": _spec, "schema": _schema, "sweep": _sweep, "tolerances": _tolerances, "fit": _fit,
             "advice": _advice}
    for name, look in looks.items():
        try:
            seen[name] = look(folder)
        except Exception:
            seen[name] = {"error": traceback.format_exc()}
    (folder / "seen.json").write_text(json.dumps(seen), encoding="utf-8")


# --- the tests: what the script saw -------------------------------------------------------------

@pytest.fixture(scope="module")
def seen(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """What each consumer made of the dummies, from one run of this file as a script."""
    folder = tmp_path_factory.mktemp("dummy")
    done = subprocess.run([sys.executable, __file__, str(folder)], capture_output=True, text=True, timeout=300,
                          check=False)
    assert done.returncode == 0, done.stderr[-4000:]
    seen: dict[str, Any] = json.loads((folder / "seen.json").read_text(encoding="utf-8"))
    seen["folder"] = str(folder)
    return seen


def _seen_by(seen: dict[str, Any], consumer: str) -> dict[str, Any]:
    """What ``consumer`` made of the dummies (a failure if it ended in an error)."""
    found: dict[str, Any] = seen[consumer]
    assert "error" not in found, found.get("error")
    return found


def _line(text: str, needle: str) -> int:
    """The line (from 1) of ``text`` that holds ``needle``."""
    return next(k for k, row in enumerate(text.splitlines(), 1) if needle in row)


def test_the_registry_alone_gives_the_spec_field(seen: dict[str, Any]) -> None:
    assert seen["spec_field_from_registry_alone"]


def test_the_role_tables_hold_each_dummy_where_its_roles_say(seen: dict[str, Any]) -> None:
    """SWEEPABLE, TOLERABLE, ADVISABLE and the fit's symbols are the registry's: the full dummy is
    in each, the sweep-only one in the sweep's alone."""
    tables = _seen_by(seen, "tables")
    assert {PATH, NUMBER, BACK, f"operating_points.{BACK}"} <= set(tables["sweepable"])
    assert PATH in tables["tolerable"] and NUMBER not in tables["tolerable"]
    assert PATH in tables["advisable"] and NUMBER not in tables["advisable"]
    assert tables["aliases"][SYMBOL] == PATH and NUMBER not in tables["aliases"].values()
    assert {role: [p for p in paths if "dummy" in p] for role, paths in tables["by_role"].items()} == {
        "sweep": [PATH, NUMBER, BACK], "tolerance": [PATH], "advice": [PATH], "fit": [PATH]}


def test_the_docs_table_has_a_row_for_each_dummy(seen: dict[str, Any]) -> None:
    """The generator of docs/quantities.md: the interval and the typical range in the display unit
    (5 N*m = 500 N*cm, 0.5 to 4 N*m = 50 to 400 N*cm), the roles sorted."""
    assert _seen_by(seen, "tables")["docs_rows"] == [
        ("| `transformer.dummy_thing` | T_x | dummy Coulomb friction torque (Eq. 4) | N*cm | [0, 500) | design | "
         "advice, fit, sweep, tolerance | 50 to 400: the dummy's own range |"),
        "| `transformer.dummy_number` | n_x | dummy friction torque in N*m | - | [0, 4] | design | sweep | - |",
        "| `dummy_back_pressure` | P_x | dummy back pressure at port T | bar | [0, inf) | operation | sweep | - |"]


def test_the_spec_takes_the_dummy_to_the_solver_and_refuses_it_outside_its_interval(seen: dict[str, Any]) -> None:
    """300 N*cm in the spec is T_c = 3 N*m for the solver; 600 N*cm (past 5 N*m) and 4.5 (past 4) are
    refused at their line, with the declared interval."""
    spec, folder = _seen_by(seen, "spec"), seen["folder"]
    assert spec["coulomb"] == pytest.approx(3.0, rel=1e-15)
    line = _line(SPEC, "dummy_thing:")
    assert spec["wide"] == f"{folder}/wide.yaml:{line}: {PATH}: must be >= 0 N*m and < 5 N*m, got '600 N*cm'"
    assert spec["number"] == f"{folder}/number.yaml:{line}: {NUMBER}: must be >= 0 and <= 4, got 4.5"
    assert spec["back_read"] == pytest.approx(2e5, rel=1e-15)   # 2 bar, as the point's field reads it


def test_a_point_s_dummy_reaches_the_solver_from_the_spec(seen: dict[str, Any]) -> None:
    """The point gives P_T only through the dummy, 2 bar: the solver's tank pressure must be 2e5 Pa."""
    assert _seen_by(seen, "spec")["back"] == [pytest.approx(2e5, rel=1e-15)] * 2


def test_the_schema_has_each_dummy_with_the_registry_s_description_and_bounds(seen: dict[str, Any]) -> None:
    """The torque is a string with a unit, unsigned (its interval starts at 0); the plain number
    carries its closed interval [0, 4]."""
    schema = _seen_by(seen, "schema")
    thing, number = schema["dummy_thing"], schema["dummy_number"]
    (given, none) = thing["anyOf"]
    assert none == {"type": "null"}
    assert given["description"] == "T_x, dummy Coulomb friction torque (Eq. 4) (torque, with a unit)"
    assert given["type"] == "string" and given["pattern"].startswith(r"^\s*[+]?(")
    (given, none) = number["anyOf"]
    assert given["description"] == "n_x, dummy friction torque in N*m"
    assert given["anyOf"][0] == {"type": "number", "minimum": 0.0, "maximum": 4.0}


def test_a_sweep_of_the_dummy_moves_the_coulomb_friction_torque(seen: dict[str, Any]) -> None:
    """100, 200, 400 N*cm are 1, 2, 4 N*m; the sweep's margins are those of the machines with T_c
    set on the solver's input directly, and they differ (the dummy acts through Eq. 4)."""
    sweep = _seen_by(seen, "sweep")
    assert sweep["values"] == pytest.approx([1.0, 2.0, 4.0], rel=1e-15)
    assert sweep["number_values"] == [1.0, 2.0, 4.0]
    assert sweep["margins"] == pytest.approx(sweep["direct"], rel=1e-12)
    assert sweep["number_margins"] == pytest.approx(sweep["direct"], rel=1e-12)
    assert sweep["direct"][0] < sweep["direct"][1] < sweep["direct"][2]
    assert sweep["outside"] == f"{PATH}: must be >= 0 N*m and < 5 N*m, got '600 N*cm'"
    # the point's dummy: 1 and 3 bar are 1e5 and 3e5 Pa of back pressure (Eq. 2-4, 8)
    assert sweep["back_values"] == pytest.approx([1e5, 3e5], rel=1e-15)
    assert sweep["back_margins"] == pytest.approx(sweep["back_direct"], rel=1e-12)
    assert sweep["back_direct"][0] != sweep["back_direct"][1]


def test_a_tolerance_on_the_dummy_is_drawn_and_one_on_the_sweep_only_dummy_refused(seen: dict[str, Any]) -> None:
    """A uniform +/- 50 N*cm about 300 N*cm: half width 0.5 N*m, truncated to the declared [0, 5)
    N*m; the margins drawn span those of T_c = 2.5 and 3.5 N*m set directly."""
    tolerances, folder = _seen_by(seen, "tolerances"), seen["folder"]
    assert (tolerances["width"], tolerances["low"], tolerances["high"]) == (pytest.approx(0.5, rel=1e-15), 0.0, 5.0)
    low, high = tolerances["ends"]
    quantiles = tolerances["quantiles"]
    assert low <= min(quantiles) < max(quantiles) <= high
    assert max(quantiles) - min(quantiles) > 0.5 * (high - low)
    line = _line(REFUSED, f"{NUMBER}:")
    assert tolerances["refused"].startswith(f"{folder}/refused.yaml:{line}: tolerances.{NUMBER}: no tolerance can be "
                                            f"given on '{NUMBER}'")


def test_the_fit_takes_the_dummy_by_path_and_symbol_and_refuses_the_sweep_only_one(seen: dict[str, Any]) -> None:
    """Fitted from 150 N*cm (1.5 N*m) to a start-up made with T_c = 3 N*m, T_x comes back to 3 N*m:
    the fit moves the solver's field through the dummy; to one made with 6 N*m it stops at the
    end of the dummy's interval, 5 N*m."""
    fit = _seen_by(seen, "fit")
    assert fit["by_path"] == PATH and fit["by_symbol"] == PATH
    inside, beyond = fit["3 N*m"], fit["6 N*m"]
    for fitted in (inside, beyond):
        assert (fitted["parameters"], fitted["units"]) == ([PATH], ["N*m"])
        assert fitted["initial"] == [pytest.approx(1.5, rel=1e-15)]
    assert inside["values"] == [pytest.approx(3.0, rel=1e-6)] and inside["at_bound"] == [False]
    assert beyond["values"] == [pytest.approx(5.0, rel=1e-6)] and beyond["at_bound"] == [True]
    assert fit["refused"].startswith(f"{NUMBER} is not a coefficient to fit")


def test_advice_moves_the_dummy_within_its_typical_range_and_refuses_the_sweep_only_one(seen: dict[str, Any]) -> None:
    """The point creeps at every T_c the dummy may take, and its margin rises with T_c (the sweep's
    test): the best advice can give is the end of the dummy's typical range, 4 N*m, short of the
    spec's bounds [1, 4.5] N*m, and its margin there is that of the machine with T_c set directly."""
    advice, folder = _seen_by(seen, "advice"), seen["folder"]
    assert advice["exit"] == 1 and advice["advice"]
    for entry, direct in zip(advice["advice"], advice["direct"]):
        assert (entry["parameter"], entry["kind"], entry["unit"]) == (PATH, "design", "N*m")
        assert entry["value"] == pytest.approx(4.0, rel=1e-9)
        assert entry["best_margin"] == pytest.approx(direct, rel=1e-12)
    assert advice["refused_exit"] == 2
    line = _line(UNADVISED, "advise:")   # the section: the list of parameters is checked as a whole
    assert advice["refused"].startswith(f"{folder}/unadvised.yaml:{line}: advise: cannot advise on '{NUMBER}'")


if __name__ == "__main__":
    probe(Path(sys.argv[1]))

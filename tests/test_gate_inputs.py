"""What the gate reads besides the specs: the project config and the baseline.

Each test goes through the command line (or the API the command line calls) with files written
in a scratch folder: configs that TOML writes in any of its forms, configs outside the project,
baselines that are not what they claim, baselines judged from another folder or at another
fidelity. The reference of every comparison is the arithmetic on two reports' numbers, or a
count made by hand from the prototype at a swash angle of 45 deg (configs/prototype.yaml there:
low-flow creeps at margin 0.871, rated passes at 1.33, at linear fidelity)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
#: The prototype at a swash angle of 45 deg, where its pistons break the rotor away at every rotor
#: angle (at 30 deg they cannot at a third of them): its low-flow point creeps, rated passes.
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text().replace("swash_angle: 30 deg", "swash_angle: 45 deg")


def invoke(*arguments: str, env: dict[str, str] | None = None):
    return runner.invoke(app, ["judge", *arguments], env=env)


def point(document: dict, name: str) -> dict:
    return next(p for p in document["points"] if p["point"] == name)


@pytest.fixture
def repository(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A repository (.git) holding designs/proto.yaml, the prototype."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / ".git").mkdir()
    (tmp_path / "designs").mkdir()
    (tmp_path / "designs" / "proto.yaml").write_text(PROTOTYPE)
    return tmp_path


# -- 9. the [tool.hydrocreep] table in every form TOML allows ----------------------------------

@pytest.mark.parametrize("table", [
    '[tool]\nhydrocreep = {min-margin = 1.5, fidelity = "linear"}\n',   # an inline table
    "[tool]\nhydrocreep.min-margin = 1.5\n",                           # dotted keys under [tool]
    '[tool . "hydrocreep"]\nmin-margin = 1.5\n',                       # a quoted, spaced header
    'tool.hydrocreep.min-margin = 1.5\n[project]\nname = "designs"\n',  # dotted keys at the top
])
def test_the_table_is_found_however_toml_writes_it(repository: Path, table: str) -> None:
    (repository / "pyproject.toml").write_text(table if table.startswith("tool.") else
                                               '[project]\nname = "designs"\n' + table)
    result = invoke("designs")
    # min-margin 1.5: the rated point (margin 1.33) fails as well as low-flow (0.871)
    assert result.exit_code == 1, result.output
    assert "0 passed, 2 failed" in result.stdout
    assert "config: pyproject.toml [tool.hydrocreep]" in result.stderr


@pytest.mark.parametrize("table, message", [
    ("[tool]\nhydrocreep = {min-margn = 1.5}\n",
     "pyproject.toml:3: tool.hydrocreep.min-margn: unknown key 'min-margn'; did you mean 'min-margin'?"),
    ("[tool]\nhydrocreep.min-margin = -1\n",
     "pyproject.toml:3: tool.hydrocreep.min-margin: expected a number above 0, not -1"),
    ("[tool]\n\nhydrocreep . 'fidelity' = 'exact'\n",
     "pyproject.toml:4: tool.hydrocreep.fidelity: expected one of linear, nonlinear, piston"),
    ("[tool]\nhydrocreep = 5\n", "pyproject.toml:3: tool.hydrocreep: expected a table, not 5"),
])
def test_a_mistake_in_any_form_is_located(repository: Path, table: str, message: str) -> None:
    (repository / "pyproject.toml").write_text('[project]\n' + table)
    for arguments in (("designs",), ("designs", "--config", "pyproject.toml")):
        result = invoke(*arguments)
        assert result.exit_code == 2 and message in result.stderr, result.output
        assert "internal error" not in result.output and "Traceback" not in result.output


def test_a_named_config_whose_tool_is_no_table_is_located(repository: Path) -> None:
    (repository / "pyproject.toml").write_text('name = "x"\n\n\ntool = 5\n')
    # found by the search it is no config (no [tool.hydrocreep]); named, it is a mistake
    assert invoke("designs").exit_code == 1
    result = invoke("designs", "--config", "pyproject.toml")
    assert result.exit_code == 2 and "pyproject.toml:4: tool: expected a table, not 5" in result.stderr, result.output
    assert "internal error" not in result.output


# -- 8. only regular files, read with a bound --------------------------------------------------

def _judge_in_a_process(folder: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    """``hydrocreep judge`` in its own process: a read that blocks (a FIFO with no writer) ends
    the test at the timeout (120 s, far above the second the run takes) instead of hanging it."""
    return subprocess.run([sys.executable, "-m", "hydrocreep", "judge", *arguments], cwd=folder, capture_output=True,
                          text=True, timeout=120, check=False)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero on this system")
@pytest.mark.parametrize("option", ["--baseline", "--config"])
def test_a_device_is_refused_not_read(repository: Path, option: str) -> None:
    result = invoke("designs", option, "/dev/zero")  # endless: read whole, it fills the memory
    assert result.exit_code == 2, result.output
    assert "/dev/zero: is not a regular file" in result.stderr and "Traceback" not in result.output


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
@pytest.mark.parametrize("config", [None, 'baseline = "pipe.json"\n'])
def test_a_fifo_is_refused_not_waited_for(repository: Path, config: str | None) -> None:
    os.mkfifo(repository / "pipe.json")
    if config is None:
        result = _judge_in_a_process(repository, "designs", "--baseline", "pipe.json")
    else:  # the project config names the FIFO as its baseline
        (repository / "hydrocreep.toml").write_text(config)
        result = _judge_in_a_process(repository, "designs")
    assert result.returncode == 2, result.stderr
    assert "pipe.json: is not a regular file" in result.stderr
    os.mkfifo(repository / "pipe.toml")
    named = _judge_in_a_process(repository, "designs", "--config", "pipe.toml")
    assert named.returncode == 2 and "pipe.toml: is not a regular file" in named.stderr


# -- 3. the config search stays inside the project ---------------------------------------------

#: the prototype's rated point alone (stable, margin 1.33), gated by the spec at 1.5: it fails
RATED_AT_1_5 = PROTOTYPE.replace("min_margin: 1.1", "min_margin: 1.5").replace(
    "  - {name: low-flow, swash_angle: 45 deg, supply_pressure: 10 MPa, load_flow: 26 L/min}\n", "")


@pytest.mark.parametrize("table", [
    "min-margin = 0.5\n",                # would pass the rated point (1.33 >= 0.5)
    'exclude = ["rated.yaml"]\n',        # would leave the failing file out
    'extends-root = "/"\n',              # would let the spec extend a file outside the export
])
def test_a_config_above_an_export_without_git_is_not_read(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                         table: str) -> None:
    # a `git archive` export (no .git) unpacked in a home folder whose pyproject has a table
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pyproject.toml").write_text("[tool.hydrocreep]\n" + table)
    export = tmp_path / "export"
    export.mkdir()
    (tmp_path / "outside.yaml").write_text("partial: true\n" + RATED_AT_1_5)
    (export / "rated.yaml").write_text(RATED_AT_1_5)
    (export / "variant.yaml").write_text("extends: ../outside.yaml\nname: variant\n")
    result = invoke("export")
    assert "config:" not in result.stderr, result.stderr
    # rated fails its own gate 1.5; the variant may not extend a file above the folder judged
    assert result.exit_code == 2 and "1 failed" in result.stdout, result.output
    assert "export/variant.yaml" in result.stderr and "extends" in result.stderr
    # a config in the folder judged is the export's own, and is read
    (export / "hydrocreep.toml").write_text("min-margin = 0.5\nexclude = [\"variant.yaml\"]\n")
    own = invoke("export")
    assert own.exit_code == 0 and "config: export/hydrocreep.toml" in own.stderr, own.output


def test_folders_of_two_repositories_have_no_one_config(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pyproject.toml").write_text("[tool.hydrocreep]\nmin-margin = 0.5\n")
    for name in ("a", "b"):
        (tmp_path / name / ".git").mkdir(parents=True)
        (tmp_path / name / "rated.yaml").write_text(RATED_AT_1_5)
    result = invoke("a", "b")
    assert result.exit_code == 2 and "different repositories (a, b)" in result.stderr, result.output
    assert invoke("a", "b", "--no-config").exit_code == 1  # each spec's own gate 1.5: rated fails


def test_a_config_that_lowers_a_specs_gate_says_so(repository: Path) -> None:
    (repository / "designs" / "proto.yaml").write_text(RATED_AT_1_5)
    (repository / "pyproject.toml").write_text("[tool.hydrocreep]\nmin-margin = 0.5\n")
    result = invoke("designs")
    assert result.exit_code == 0, result.output
    assert "gate: stable with margin >= 0.5 (nonlinear; spec asks 1.5, config sets 0.5)" in result.stdout
    rated = point(json.loads(invoke("designs", "-f", "json").stdout), "rated")
    assert rated["min_margin"] == 0.5 and rated["spec_min_margin"] == 1.5
    # the command line's gate is the user's own choice, and a config that raises the gate lowers nothing
    assert "spec asks" not in invoke("designs", "--min-margin", "0.5").stdout
    assert "spec_min_margin" not in point(json.loads(invoke("designs", "--min-margin", "0.5", "-f", "json").stdout),
                                          "rated")
    (repository / "pyproject.toml").write_text("[tool.hydrocreep]\nmin-margin = 2\n")
    assert "spec asks" not in invoke("designs").stdout


# -- the baseline ------------------------------------------------------------------------------

@pytest.fixture
def baselined(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """d/proto.yaml and d/other.yaml (each the prototype: low-flow creeps, rated passes), no
    .git, and old.json, the report of judging d from the scratch folder."""
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    Path("d/proto.yaml").write_text(PROTOTYPE)
    Path("d/other.yaml").write_text(PROTOTYPE)
    result = invoke("d", "-f", "json", "-o", "old.json")
    assert result.exit_code == 1, result.output
    return tmp_path / "old.json"


def _edited(path: Path, edit) -> None:
    document = json.loads(path.read_text())
    edit(document)
    path.write_text(json.dumps(document))


def _states(document: dict) -> list[tuple[str, str, str]]:
    return [(p["file"], p["point"], p["baseline_state"]) for p in document["points"]]


# -- 7. a baseline is read only when it is what it claims ---------------------------------------

def _low_flow(margin: object):
    def edit(document: dict) -> None:
        next(p for p in document["points"] if p["point"] == "low-flow")["margin"] = margin
    return edit


@pytest.mark.parametrize("edit, message", [
    (_low_flow(float("nan")), "points[0] lacks a valid 'margin' (a number, finite and at least 0, or null)"),
    (_low_flow(float("inf")), "points[0] lacks a valid 'margin'"),
    (_low_flow(-1e300), "points[0] lacks a valid 'margin'"),
    (lambda d: d.update(command="uncertainty"), "a report of hydrocreep 'uncertainty', not of judge"),
    (lambda d: d.pop("command"), "a report of hydrocreep None, not of judge"),
    (lambda d: d.update(schema_version=99), "schema_version 99, which this version of hydrocreep does not read"),
    (lambda d: d.update(schema_version=True), "schema_version True"),
    (lambda d: d["points"][0].update(fidelity="exact"), "points[0] lacks a valid 'fidelity'"),
    (lambda d: d["points"][3].update(fidelity="linear"), "its points are of different fidelities"),
])
def test_a_baseline_that_is_not_what_it_claims_is_refused(baselined: Path, edit, message: str) -> None:
    _edited(baselined, edit)  # json.dumps writes NaN and Infinity, as a hand edit would
    result = invoke("d", "--baseline", "old.json")
    assert result.exit_code == 2 and message in result.stderr, result.output
    assert "Traceback" not in result.output


def test_another_projects_design_is_not_a_known_failure(baselined: Path) -> None:
    # the same file names and point names, another design: nothing of it is known
    _edited(baselined, lambda d: [p.update(design="another machine") for p in d["points"]])
    result = invoke("d", "--baseline", "old.json", "-f", "json")
    assert result.exit_code == 1, result.output
    document = json.loads(result.stdout)
    assert {state for _, _, state in _states(document)} == {"new"}
    assert document["summary"]["known_failures"] == 0 and document["summary"]["blocking_failures"] == 2


def test_the_known_schema_versions_are_the_envelopes() -> None:
    from hydrocreep.gate.baseline import BASELINE_SCHEMA_VERSIONS
    from hydrocreep.report.envelope import SCHEMA_VERSION

    # a report this version writes can be its next run's baseline
    assert SCHEMA_VERSION in BASELINE_SCHEMA_VERSIONS


# -- 6. points matched by their path in the project, not as typed ------------------------------

def test_the_same_folder_from_elsewhere_matches_its_baseline(baselined: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    absolute = invoke(str(baselined.parent / "d"), "--baseline", "old.json", "-f", "json")
    assert absolute.exit_code == 0, absolute.output
    assert {state for _, _, state in _states(json.loads(absolute.stdout))} == {"unchanged"}
    monkeypatch.chdir(baselined.parent / "d")
    below = invoke(".", "--baseline", "../old.json", "-f", "json")
    assert below.exit_code == 0, below.output
    document = json.loads(below.stdout)
    assert [(p["project_file"], p["point"], p["baseline_state"]) for p in document["points"]] == [
        ("other.yaml", "low-flow", "unchanged"), ("other.yaml", "rated", "unchanged"),
        ("proto.yaml", "low-flow", "unchanged"), ("proto.yaml", "rated", "unchanged")]


def test_a_file_not_judged_is_neither_absent_nor_fixed(baselined: Path) -> None:
    result = invoke("d/proto.yaml", "--baseline", "old.json", "-f", "json")
    assert result.exit_code == 0, result.output
    section = json.loads(result.stdout)["baseline"]
    assert section["fixed"] == [] and section["absent"] == []
    assert [(p["project_file"], p["point"]) for p in section["not_judged"]] == [
        ("other.yaml", "low-flow"), ("other.yaml", "rated")]
    markdown = invoke("d/proto.yaml", "--baseline", "old.json", "-f", "markdown").stdout
    assert "0 fixed" in markdown and "2 point(s) of the baseline in files not judged in this run" in markdown
    text = " ".join(invoke("d/proto.yaml", "--baseline", "old.json").stdout.split())  # unwrapped
    assert "0 fixed, 1 known and no worse, 0 point(s) no longer judged, 2 of files not judged in this run" in text
    # a point removed from a file judged is absent, and its failure fixed
    Path("d/other.yaml").write_text(PROTOTYPE.replace(
        "  - {name: low-flow, swash_angle: 45 deg, supply_pressure: 10 MPa, load_flow: 26 L/min}\n", ""))
    section = json.loads(invoke("d", "--baseline", "old.json", "-f", "json").stdout)["baseline"]
    assert [(p["project_file"], p["point"]) for p in section["fixed"]] == [("other.yaml", "low-flow")]
    assert section["absent"] == section["fixed"] and section["not_judged"] == []


def test_one_file_of_a_repository_matches_the_baseline_of_its_folder(repository: Path) -> None:
    # the pre-commit hook judges the files a commit changes, from the repository's top
    (repository / "designs" / "sub").mkdir()
    (repository / "designs" / "sub" / "x.yaml").write_text(PROTOTYPE)
    assert invoke("designs", "-f", "json", "-o", "old.json").exit_code == 1
    result = invoke("designs/sub/x.yaml", "--baseline", "old.json", "-f", "json")
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert [(p["project_file"], p["baseline_state"]) for p in document["points"]] == [
        ("designs/sub/x.yaml", "unchanged")] * 2
    assert [p["project_file"] for p in document["baseline"]["not_judged"]] == ["designs/proto.yaml"] * 2


def test_a_baseline_written_before_project_file_is_matched_as_typed(baselined: Path) -> None:
    # a report of this schema_version written without project_file: its file from the working folder
    _edited(baselined, lambda d: [p.pop("project_file") for p in d["points"]])
    result = invoke("d", "--baseline", "old.json", "-f", "json")
    assert result.exit_code == 0, result.output
    assert {state for _, _, state in _states(json.loads(result.stdout))} == {"unchanged"}


# -- 1. the margins compared are of one fidelity -----------------------------------------------

def test_a_nonlinear_baseline_compares_nonlinear_margins(baselined: Path) -> None:
    assert invoke("d", "--fidelity", "nonlinear", "-f", "json", "-o", "nonlinear.json").exit_code == 1
    before = json.loads(Path("nonlinear.json").read_text())
    same = invoke("d", "--fidelity", "nonlinear", "--baseline", "nonlinear.json", "-f", "json")
    assert same.exit_code == 0, same.output
    document = json.loads(same.stdout)
    assert {(p["baseline_state"], p["margin_change"]) for p in document["points"]} == {("unchanged", 0.0)}
    # an earlier design whose nonlinear margin at low-flow was 5 % higher: the known failure got worse
    _edited(Path("nonlinear.json"), lambda d: [p.update(margin=p["margin"] * 1.05) for p in d["points"]
                                               if p["point"] == "low-flow" and p["file"] == "d/proto.yaml"])
    worse = invoke("d", "--fidelity", "nonlinear", "--baseline", "nonlinear.json", "-f", "json")
    assert worse.exit_code == 1, worse.output
    low = next(p for p in json.loads(worse.stdout)["points"] if p["point"] == "low-flow" and p["file"] == "d/proto.yaml")
    old = point(before, "low-flow")["margin"] * 1.05
    assert low["margins"]["nonlinear"] != low["margins"]["linear"]  # else the test would not tell them apart
    # the same arithmetic on the two reports' nonlinear margins: equal to round-off (1e-12 relative)
    assert low["baseline_state"] == "updated"
    assert low["margin_change"] == pytest.approx((low["margins"]["nonlinear"] - old) / old, rel=1e-12)


def test_a_baseline_of_another_fidelity_is_refused(baselined: Path) -> None:
    result = invoke("d", "--fidelity", "linear", "--baseline", "old.json")
    assert result.exit_code == 2, result.output
    assert ("its margins are of the nonlinear fidelity and this run judges at linear; margins of two fidelities do "
            "not compare") in result.stderr


# -- 5. a failure the baseline held by a waiver is not known ----------------------------------

WAIVER = """waivers:
  - {point: low-flow, rule: creep, reason: "until the new rotor", owner: A. Chen, expires: 2099-06-30}
"""


@pytest.mark.parametrize("now", ["deleted", "expired"])
def test_a_waiver_gone_since_the_baseline_fails_the_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                        now: str) -> None:
    monkeypatch.chdir(tmp_path)
    Path("d").mkdir()
    Path("d/proto.yaml").write_text(PROTOTYPE + WAIVER)
    assert invoke("d", "-f", "json", "-o", "old.json").exit_code == 0  # the creep waived
    assert invoke("d", "--baseline", "old.json").exit_code == 0       # still waived: accepted
    Path("d/proto.yaml").write_text(PROTOTYPE if now == "deleted" else PROTOTYPE + WAIVER.replace("2099", "2020"))
    result = invoke("d", "--baseline", "old.json")
    assert result.exit_code == 1, result.output
    assert ("new: BIT swash-plate-rotating prototype / low-flow (d/proto.yaml): waived in the baseline, and no "
            "waiver applies now") in result.stdout
    assert "1 passed, 1 failed" in result.stdout


def test_a_report_against_a_baseline_is_valid_against_the_shipped_schema(baselined: Path) -> None:
    import jsonschema

    from hydrocreep.report.envelope import output_schema

    validator = jsonschema.Draft202012Validator(output_schema())
    Path("d/other.yaml").unlink()  # its points not judged
    document = json.loads(invoke("d/proto.yaml", "--baseline", "old.json", "-f", "json").stdout)
    validator.validate(document)
    assert document["baseline"]["fidelity"] == "nonlinear" and len(document["baseline"]["not_judged"]) == 2
    # the new keys are checked, not merely allowed
    document["points"][0]["baseline_state"] = "fixed"
    with pytest.raises(jsonschema.ValidationError):
        validator.validate(document)
    del document["baseline"]["not_judged"]
    document["points"][0]["baseline_state"] = "new"
    with pytest.raises(jsonschema.ValidationError):
        validator.validate(document)


def test_a_file_that_cannot_be_read_now_fixes_nothing(baselined: Path) -> None:
    Path("d/other.yaml").write_text("name: [\n")  # its creeping point is not judged, not fixed
    document = json.loads(invoke("d", "--baseline", "old.json", "-f", "json").stdout)
    assert document["exit_code"] == 2
    section = document["baseline"]
    assert section["fixed"] == [] and section["absent"] == []
    assert [p["point"] for p in section["not_judged"]] == ["low-flow", "rated"]


def test_a_pyproject_too_large_to_read_is_an_error_not_no_config(repository: Path) -> None:
    from hydrocreep.gate.project_config import MAX_CONFIG_BYTES

    (repository / "pyproject.toml").write_text("[tool.hydrocreep]\nmin-margin = 1.5\n" + "#" * MAX_CONFIG_BYTES + "\n")
    result = invoke("designs")
    assert result.exit_code == 2 and "pyproject.toml: file is" in result.stderr, result.output
    assert "a config may be at most 1,048,576 bytes" in result.stderr

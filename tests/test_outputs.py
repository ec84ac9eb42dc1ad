"""What every command writes for a program: one JSON envelope (validated against the shipped
schema by jsonschema), CSV headers with units, a machine stream alone on standard output, and
"wrote FILE" on stderr for every file written."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import jsonschema
import pytest
from typer.testing import CliRunner

from conftest import CONFIGS, REPO
from hydrocreep.cli.app import app

runner = CliRunner()
# the one nameplate these tests write as JSON and as CSV is rated once (tests/conftest.py)
pytestmark = pytest.mark.usefixtures("each_rating_once")

PROTOTYPE = str(CONFIGS / "prototype.yaml")
TOLERANCED = str(CONFIGS / "prototype-tolerances.yaml")
RUN = str(REPO / "docs" / "rig" / "prototype-low-flow-synthetic.csv")

#: Each command that writes JSON, with arguments that keep it short.
COMMANDS: dict[str, list[str]] = {
    "judge": ["judge", PROTOTYPE],
    "nameplate": ["nameplate", PROTOTYPE, "--rows", "3"],
    "uncertainty": ["uncertainty", TOLERANCED, "--samples", "200"],
    "uncertainty-curve": ["uncertainty", TOLERANCED, "--samples", "100", "--param", "load_flow",
                          "--values", "20 L/min, 40 L/min"],
    "sweep": ["sweep", PROTOTYPE, "--param", "load_flow", "--range", "10..50 L/min", "--points", "5"],
    "simulate": ["simulate", PROTOTYPE, "--samples", "200", "--compare", RUN, "--trace"],
    "fit": ["fit", PROTOTYPE, RUN, "--params", "J", "--breakaway-time", "0.05 s"],
    "fit-map": ["fit-map", PROTOTYPE, str(REPO / "docs" / "rig" / "prototype-map-synthetic.csv")],
    "critical-line": ["critical-line", "--spec", PROTOTYPE, "--points", "4"],
    "verify": ["verify", "--case", "critical-line"],
}

#: Numbers that are counts or identities, not quantities: no unit is owed for them.
COUNTS = {"schema_version", "exit_code", "line", "samples", "seed", "count", "files", "designs", "points",
          "failed_points", "invalid_files", "waived_points", "known_failures", "blocking_failures", "creeps",
          "verdicts", "verdict_counts", "rows", "balances", "degrees_of_freedom",
          # the fit's diagnostic: singular values of the Jacobian in the fit's scaled coordinates
          "singular_values"}


def _validator() -> jsonschema.Draft202012Validator:
    from hydrocreep.report.envelope import output_schema

    schema = output_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema, format_checker=jsonschema.Draft202012Validator.FORMAT_CHECKER)


def _unitless_quantities(document: dict) -> set[str]:
    """The keys of numbers in the payload that have no unit: neither in ``units`` (which covers
    everything below its key), nor a count, nor beside a ``unit`` of their own."""
    units = document["units"]
    missing: set[str] = set()

    def walk(value: object, name: str | None, own_unit: bool) -> None:
        if name in units or name in COUNTS:
            return
        if isinstance(value, dict):
            beside = "unit" in value
            for key, item in value.items():
                named = key if key.replace("_", "").isalnum() and not key[0].isdigit() else name
                walk(item, named, beside or (own_unit and named == name))
        elif isinstance(value, list):
            for item in value:
                walk(item, name, own_unit)
        elif isinstance(value, (int, float)) and not isinstance(value, bool) and not own_unit:
            missing.add(str(name))

    walk({key: value for key, value in document.items() if key != "units"}, None, False)
    return missing


@pytest.fixture(scope="session")
def documents() -> dict[str, tuple[dict, str]]:
    """Each command's ``--format json`` standard output, parsed alone, and its stderr. Made once
    for the session (no test changes it): the slow tier runs first (tests/conftest.py), so a
    fixture of the module was made again for the fast tests read after it was torn down."""
    found = {}
    for name, arguments in COMMANDS.items():
        result = runner.invoke(app, [*arguments, "--format", "json"])
        assert result.exit_code in (0, 1), (name, result.output)
        found[name] = (json.loads(result.stdout), result.stderr)  # stdout holds the document alone
    return found


@pytest.mark.parametrize("name", list(COMMANDS))
@pytest.mark.slow
def test_every_command_writes_one_envelope_valid_against_the_shipped_schema(documents, name: str) -> None:
    from hydrocreep import __version__

    document, _ = documents[name]
    assert list(document)[:5] == ["tool", "version", "schema_version", "command", "units"]
    assert document["tool"] == "hydrocreep" and document["version"] == __version__
    assert document["schema_version"] == 1 and document["command"] == name.removesuffix("-curve")
    errors = [f"{list(error.absolute_path)}: {error.message}" for error in _validator().iter_errors(document)]
    assert errors == []
    assert _unitless_quantities(document) == set()


def test_the_schema_refuses_a_document_without_the_envelope_or_its_payload(documents) -> None:
    validator = _validator()
    document, _ = documents["simulate"]
    assert validator.is_valid(document)
    for broken in ({k: v for k, v in document.items() if k != "units"},
                   {**document, "command": "simulation"},
                   {**document, "summary": {**document["summary"], "overshoot": "25 %"}},
                   {k: v for k, v in document.items() if k != "summary"}):
        assert not validator.is_valid(broken)


def test_units_are_si_and_overshoot_is_a_fraction(documents) -> None:
    simulate, _ = documents["simulate"]
    summary = simulate["summary"]
    assert simulate["units"]["overshoot"] == "1" and simulate["units"]["steady_speed"] == "rad/s"
    # the definition of overshoot (python-control's step_info, which gives it in percent), as a fraction
    expected = (summary["peak_speed"] - summary["steady_speed"]) / summary["steady_speed"]
    assert summary["overshoot"] == pytest.approx(expected, rel=1e-12)  # the same two doubles: rounding only
    assert 0 < summary["overshoot"] < 1.5   # the prototype overshoots by tens of percent, not by ~100x that
    judge, _ = documents["judge"]
    assert judge["units"]["load_flow"] == "m^3/s"
    low = next(p for p in judge["points"] if p["point"] == "low-flow")
    assert low["load_flow"] == pytest.approx(26 / 60000, rel=1e-15)   # 26 L/min in m^3/s: exact up to rounding
    sweep, _ = documents["sweep"]
    assert sweep["units"]["value"] == "m^3/s"
    assert [row["value"] for row in sweep["rows"]] == pytest.approx([q / 60000 for q in (10, 20, 30, 40, 50)],
                                                                    rel=1e-12)


def test_the_report_json_of_judge_keeps_its_payload(documents) -> None:
    judge, _ = documents["judge"]
    assert judge["passed"] is False and judge["exit_code"] == 1 and len(judge["points"]) == 2


# -- CSV ------------------------------------------------------------------------------------------

def _csv(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def test_judge_csv_is_one_row_per_point_with_units_in_the_headers() -> None:
    result = runner.invoke(app, ["judge", str(CONFIGS), "--format", "csv", "--fidelity", "linear"])
    assert result.exit_code == 1
    rows = _csv(result.stdout)
    assert len(rows) == 13   # the shipped configs' points (5 designs, 13 points)
    low = next(r for r in rows if r["point"] == "low-flow" and r["design"] == "BIT swash-plate-rotating prototype")
    assert float(low["load_flow [m^3/s]"]) == pytest.approx(26 / 60000, rel=1e-15)
    assert float(low["swash_angle [rad]"]) == pytest.approx(math.radians(30), rel=1e-15)
    assert low["verdict"] == "creeps" and low["passed"] == "false"
    assert {"margin [1]", "lowest_stable_flow [m^3/s]", "natural_frequency [rad/s]", "line"} <= set(low)
    overdamped = next(r for r in rows if r["design"] == "Flywheel, overdamped variant")
    assert overdamped["margin [1]"] == ""   # an infinite margin has no number: empty, as null in JSON


@pytest.mark.slow
def test_nameplate_csv_is_one_row_per_swash_angle() -> None:
    result = runner.invoke(app, ["nameplate", PROTOTYPE, "--format", "csv", "--rows", "4", "--swash-angle",
                                 "10..70 deg"])
    assert result.exit_code == 0, result.output
    rows = _csv(result.stdout)
    # 4 angles evenly from 10 to 70 deg, in radians
    assert [float(r["swash_angle [rad]"]) for r in rows] == pytest.approx(
        [math.radians(a) for a in (10, 30, 50, 70)], rel=1e-12)
    assert {"lowest_stable_flow [m^3/s]", "damping_ratio [1]", "breaks_away"} <= set(rows[0])


# -- standard output alone ------------------------------------------------------------------------

MACHINE_STREAMS = [
    ("judge", ["judge", PROTOTYPE, "--format", "csv"], "csv"),
    ("nameplate", ["nameplate", PROTOTYPE, "--rows", "3", "--format", "csv"], "csv"),
    ("sweep", [*COMMANDS["sweep"], "--format", "csv"], "csv"),
    ("sweep --csv -", [*COMMANDS["sweep"], "--csv", "-"], "csv"),
    ("simulate --csv -", ["simulate", PROTOTYPE, "--duration", "0.2 s", "--samples", "50", "--csv", "-"], "csv"),
    ("critical-line", ["critical-line", "--points", "4", "--format", "csv"], "csv"),
    ("judge sarif", ["judge", PROTOTYPE, "--format", "sarif"], "json"),
    ("judge gitlab", ["judge", PROTOTYPE, "--format", "gitlab"], "json"),
]


@pytest.mark.slow
@pytest.mark.parametrize(("name", "arguments", "kind"), MACHINE_STREAMS, ids=[m[0] for m in MACHINE_STREAMS])
def test_a_machine_stream_is_alone_on_stdout(name: str, arguments: list[str], kind: str) -> None:
    result = runner.invoke(app, arguments)
    assert result.exit_code in (0, 1), result.output
    if kind == "json":
        json.loads(result.stdout)
        return
    rows = list(csv.reader(io.StringIO(result.stdout)))
    assert len(rows) >= 2 and len({len(row) for row in rows}) == 1   # a header and rows, all as wide
    assert not any(row[0].startswith(("note", "BIT", "wrote")) for row in rows)
    pandas = pytest.importorskip("pandas")
    frame = pandas.read_csv(io.StringIO(result.stdout))
    assert len(frame) == len(rows) - 1
    # a column with no value in it (a reason no point has) reads as numbers too: it holds none
    numeric = [c for c in frame.select_dtypes("number").columns if frame[c].notna().any()]
    assert len(numeric) >= 2 and [c for c in numeric if "[" not in c and c != "line"] == []  # every number has a unit


def test_with_csv_to_stdout_the_report_goes_to_stderr() -> None:
    result = runner.invoke(app, ["simulate", PROTOTYPE, "--duration", "0.2 s", "--samples", "50", "--csv", "-"])
    assert result.exit_code == 0, result.output
    assert "verdict" in result.stderr and "BIT swash-plate-rotating prototype" in result.stderr
    assert result.stdout.splitlines()[0] == "time [s],speed [rad/s],load_pressure [Pa],state,cavity_volume [m^3]"
    swept = runner.invoke(app, [*COMMANDS["sweep"], "--csv", "-"])
    assert "creeps below load_flow" in swept.stderr and "creeps below" not in swept.stdout
    # two documents on standard output are still refused, before any work
    both = runner.invoke(app, [*COMMANDS["sweep"], "--csv", "-", "--format", "json"])
    assert both.exit_code == 2 and "both write to standard output" in both.stderr


# -- files written --------------------------------------------------------------------------------

@pytest.mark.parametrize("output_format", ["text", "json", "csv", "junit"])
def test_judge_says_wrote_file_on_stderr(tmp_path: Path, output_format: str) -> None:
    target = tmp_path / f"report.{output_format}"
    result = runner.invoke(app, ["judge", PROTOTYPE, "--format", output_format, "--output", str(target)])
    assert result.exit_code == 1 and target.exists()
    assert f"wrote {target}" in result.stderr.splitlines()
    assert f"wrote {target}" not in result.stdout


def test_every_file_written_is_named_on_stderr(tmp_path: Path) -> None:
    trace, report = tmp_path / "trace.csv", tmp_path / "report.json"
    result = runner.invoke(app, ["simulate", PROTOTYPE, "--duration", "0.2 s", "--samples", "50", "--csv", str(trace),
                                 "--format", "json", "--output", str(report)])
    assert result.exit_code == 0, result.output
    assert {f"wrote {trace}", f"wrote {report}"} <= set(result.stderr.splitlines()) and result.stdout == ""
    spec = tmp_path / "spec.yaml"
    made = runner.invoke(app, ["init", str(spec)])
    assert made.exit_code == 0 and f"wrote {spec}" in made.stderr.splitlines() and made.stdout == ""


# -- the reporter registry ------------------------------------------------------------------------

def test_judge_formats_come_from_the_reporter_registry() -> None:
    from hydrocreep.cli.options import JUDGE_FORMATS
    from hydrocreep.report.registry import JUDGE_REPORTERS

    assert tuple(JUDGE_REPORTERS) == JUDGE_FORMATS
    assert {"text", "json", "csv", "sarif", "junit", "github", "gitlab", "markdown"} <= set(JUDGE_FORMATS)
    refused = runner.invoke(app, ["judge", PROTOTYPE, "--format", "yaml"])
    assert refused.exit_code == 2 and "is not one of text, json, github, junit, sarif, gitlab, markdown, csv" in refused.stderr

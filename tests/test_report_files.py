"""One judgement, every report (issue 29): ``judge --report FORMAT=FILE``, repeatable, writes
each format's report of the run beside the terminal's, byte for byte what ``--format FORMAT``
prints; a bad FORMAT or a FILE that cannot be written is refused (exit 2) before anything is
judged or written, and no file the user did not name is written. Every run passes --fidelity
linear and --no-config."""

from __future__ import annotations

from pathlib import Path

import pytest
from lxml import etree
from test_ci_adoption import PROTOTYPE
from typer.testing import CliRunner

from conftest import validate_sarif
from hydrocreep.cli.app import app

runner = CliRunner()
FIXED = ("--fidelity", "linear", "--no-config")


def judge(*arguments: str):
    return runner.invoke(app, ["judge", *arguments, *FIXED])


@pytest.fixture
def designs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A folder with the prototype at 45 deg (it fails the gate: the reports have findings)."""
    monkeypatch.chdir(tmp_path)
    Path("designs").mkdir()
    Path("designs/proto.yaml").write_text(PROTOTYPE)
    return Path("designs")


@pytest.mark.parametrize("name", ["json", "junit", "sarif", "gitlab", "markdown", "csv", "text"])
def test_each_report_file_is_what_the_format_prints(designs: Path, name: str) -> None:
    both = judge(str(designs), "--report", f"{name}=out.{name}", "--report", "sarif=other.sarif")
    assert both.exit_code == 1
    if name == "text":   # the text as --output writes it: no colour, the problems with it
        alone = judge(str(designs), "--output", "alone.txt")
        expected = Path("alone.txt").read_text()
    else:
        alone = judge(str(designs), "--format", name)
        expected = alone.stdout
    assert alone.exit_code == 1
    assert Path(f"out.{name}").read_text() == expected
    assert f"wrote out.{name}" in both.stderr


def test_the_reports_of_one_run_beside_a_document_on_standard_output(designs: Path, junit_xsd: Path) -> None:
    result = judge(str(designs), "--format", "sarif", "--report", "junit=judge.xml", "--report", "gitlab=quality.json")
    assert result.exit_code == 1
    validate_sarif(result.stdout)   # standard output holds the SARIF alone
    etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(etree.parse("judge.xml"))
    assert Path("quality.json").read_text() == judge(str(designs), "--format", "gitlab").stdout


@pytest.mark.parametrize(("value", "message"), [
    ("sarif", "--report 'sarif': expected FORMAT=FILE"),
    ("pdf=out.pdf", "--report pdf=out.pdf: 'pdf' is no format a file can hold"),
    ("github=out.txt", "it writes to the terminal: use --format github"),
    ("json=-", "standard output is the terminal's report"),
    ("junit=missing/judge.xml", "the folder 'missing' does not exist"),
    ("json=designs/proto.yaml", "refusing to write over a spec this command reads"),
])
def test_a_report_that_cannot_be_written_is_refused_before_anything_is_written(designs: Path, value: str,
                                                                              message: str) -> None:
    before = (designs / "proto.yaml").read_text()
    result = judge(str(designs), "--report", "sarif=ok.sarif", "--report", value, "--output", "ok.json",
                   "--format", "json")
    assert result.exit_code == 2
    assert message in " ".join(result.output.split())
    assert "Traceback" not in result.output
    assert not Path("ok.sarif").exists() and not Path("ok.json").exists()   # nothing half-done
    assert (designs / "proto.yaml").read_text() == before


def test_two_reports_to_one_file_are_refused(designs: Path) -> None:
    for arguments in (("--report", "json=a.json", "--report", "sarif=a.json"),
                      ("--report", "json=a.json", "--output", "a.json")):
        result = judge(str(designs), *arguments)
        assert result.exit_code == 2, arguments
        assert not Path("a.json").exists()


def test_a_report_never_writes_a_spec_into_the_judged_folder_unasked(designs: Path) -> None:
    result = judge(str(designs), "--report", "json=designs/report.yaml")
    assert result.exit_code == 2
    assert not (designs / "report.yaml").exists()
    assert judge(str(designs), "--report", "json=designs/report.yaml", "--force").exit_code == 1
    assert (designs / "report.yaml").exists()

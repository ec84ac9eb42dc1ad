"""A folder judged in chunks writes the bytes of the folder judged whole, in memory bounded per spec.

``judge FOLDER --format json|sarif|junit`` to standard output judges and writes the folder in chunks
(hydrocreep/gate/chunks.py, hydrocreep/report/streamed.py); with ``--output FILE`` the same
report is rendered whole (the terminal then gets the tables, which need every design). The two
are compared byte for byte here, with chunks of one, two and three specs, on a folder that has
what crosses chunks: an invalid spec, a partial base and its extension, waivers (applied,
expired, unused), a baseline (changed, fixed and absent points), severities set by the command
line, a cavitating point (a warning at linear fidelity).
"""

from __future__ import annotations

import json
import shutil
import tracemalloc
from collections.abc import Iterator
from pathlib import Path

import pytest
from lxml import etree
from typer.testing import CliRunner

import hydrocreep.gate.chunks as chunks
import hydrocreep.report.streamed as streamed_module
from conftest import CONFIGS, computed_once, validate_sarif
from hydrocreep.cli.app import app
from hydrocreep.gate.adoption import judge_options
from hydrocreep.report.streamed import STREAMED_FORMATS, streamed_document

runner = CliRunner()

WAIVERS = ("waivers:\n"
           "  - {point: low-flow, rule: creep, reason: known, expires: 2099-06-30}\n"
           "  - {point: rated, rule: creep, reason: passes anyway, expires: 2099-06-30}\n"
           "  - {point: low-flow, rule: cannot-start, reason: long gone, expires: 2001-01-01}\n")


@pytest.fixture(scope="module")
def made_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """designs/: the shipped configs, the prototype with waivers, a partial base and a spec
    extending it, an invalid spec; beside it old.json, a baseline of the folder before one spec
    was removed and one changed. Made once for the module: no test writes into it."""
    root = tmp_path_factory.mktemp("streamed")
    with pytest.MonkeyPatch.context() as monkeypatch:
        monkeypatch.chdir(root)
        return _make_folder(root)


@pytest.fixture
def folder(made_folder: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """:func:`made_folder`, from the folder that holds it and old.json (``--baseline old.json``)."""
    monkeypatch.chdir(made_folder.parent)
    return made_folder


def _make_folder(tmp_path: Path) -> Path:
    designs = tmp_path / "designs"
    designs.mkdir()
    for spec in sorted(CONFIGS.glob("*.yaml")):
        shutil.copy(spec, designs / spec.name)
    prototype = (CONFIGS / "prototype.yaml").read_text()
    (designs / "waived.yaml").write_text(prototype.replace("name: BIT swash-plate-rotating prototype",
                                                           "name: waived prototype") + WAIVERS)
    (designs / "base.yaml").write_text("partial: true\n" + prototype)
    (designs / "child.yaml").write_text("extends: base.yaml\nname: child of the base\n")
    gone = designs / "zz-gone.yaml"
    gone.write_text(prototype.replace("name: BIT swash-plate-rotating prototype", "name: gone soon"))
    whole = runner.invoke(app, ["judge", "designs", "-f", "json", "--fidelity", "linear", "-o", "old.json"])
    assert whole.exit_code == 1, whole.output
    gone.unlink()
    light = (CONFIGS / "light-rotor.yaml").read_text()
    (designs / "light-rotor.yaml").write_text(light.replace("rotor_inertia: 30 kg*cm^2", "rotor_inertia: 3000 kg*cm^2"))
    (designs / "prototype.yaml").write_text(prototype.replace("name: rated", "name: rated-2"))
    (designs / "broken.yaml").write_text("name: broken\ntransformer: {piston_count: nine}\n")
    return designs


ARGUMENTS = {
    "plain": [],
    "baseline and severities": ["--baseline", "old.json", "--warn", "low-margin", "--select", "cavitation"],
    "strict waivers, advice for all, units": ["--strict-waivers", "--advise", "--ignore", "spread-not-checked", "--units",
                                              "engineering"],
}


def streamed_and_whole(folder: Path, report_format: str, arguments: list[str], tmp_path: Path,
                       wholes: dict[tuple[str, ...], tuple[int, str]] | None = None) -> tuple[str, str]:
    """The report of ``judge FOLDER`` to standard output (in chunks) and with ``-o`` (whole);
    the whole one taken from ``wholes`` where these arguments were judged whole already."""
    streamed = runner.invoke(app, ["judge", str(folder), "-f", report_format, *arguments])
    key = (report_format, *arguments)
    if wholes is None or key not in wholes:
        written = tmp_path / f"whole.{report_format}"
        whole = runner.invoke(app, ["judge", str(folder), "-f", report_format, *arguments, "-o", str(written)])
        assert "Traceback" not in whole.output
        outcome = (whole.exit_code, written.read_text())
        if wholes is not None:
            wholes[key] = outcome
    else:
        outcome = wholes[key]
    assert streamed.exit_code == outcome[0], (streamed.output, outcome)
    assert streamed.exit_code in (1, 2) and "Traceback" not in streamed.output
    return streamed.stdout, outcome[1]


@pytest.fixture(scope="module")
def wholes() -> dict[tuple[str, ...], tuple[int, str]]:
    """The whole reports judged in this module, by format and arguments: the whole report does
    not depend on the chunk size (it is rendered from the whole judgement), so each chunk size is
    compared with one judgement of the folder whole, not a judgement of its own."""
    return {}


@pytest.fixture
def each_judgement_once() -> Iterator[None]:
    """A chunk's judgement (:func:`~hydrocreep.gate.judge.judge_loaded_specs`, as
    hydrocreep/gate/chunks.py calls it) and the folder's judged whole (``judge_paths``) computed
    once for the formats a test writes (conftest.computed_once): each format's document is still
    written from its own chunks, adopted and compared, from judgements that do not depend on the
    format. For the test only: nothing judged is kept beyond it."""
    import hydrocreep.gate.judge

    with computed_once((chunks, "judge_loaded_specs", ()),
                       (hydrocreep.gate.judge, "judge_paths", ("progress", "engine_progress", "before_work"))):
        yield


@pytest.mark.parametrize("size", [1, 2, 3])
@pytest.mark.parametrize("setting", sorted(ARGUMENTS))
@pytest.mark.usefixtures("each_judgement_once")
def test_chunks_of_any_size_write_the_bytes_of_the_whole_report(folder: Path, tmp_path: Path, setting: str, size: int,
                                                                junit_xsd: Path, monkeypatch: pytest.MonkeyPatch,
                                                                wholes: dict[tuple[str, ...], tuple[int, str]]) -> None:
    """Each format of STREAMED_FORMATS, in one test so that they share the judgements (the
    chunks' and the whole folder's: :func:`each_judgement_once`)."""
    monkeypatch.setattr(chunks, "CHUNK_SPECS", size)
    arguments = ["--fidelity", "linear", *ARGUMENTS[setting]]
    for report_format in STREAMED_FORMATS:
        streamed, whole = streamed_and_whole(folder, report_format, arguments, tmp_path, wholes)
        assert streamed == whole, report_format
        if report_format == "sarif":
            validate_sarif(streamed)
        if report_format == "junit":   # as its consumers read it: the Jenkins xUnit plugin's schema
            etree.XMLSchema(etree.parse(str(junit_xsd))).assertValid(etree.fromstring(streamed.encode("utf-8")))


@pytest.mark.parametrize("arguments", [["--select", "fidelities-not-run"], []])
def test_a_junit_case_of_the_run_in_a_suite_of_the_designs_is_written_whole(
        folder: Path, tmp_path: Path, arguments: list[str], monkeypatch: pytest.MonkeyPatch) -> None:
    """Where a case of the run would join a suite already written (a spec problem located in a
    spec also judged), the document is judged again whole: the same bytes all the same."""
    monkeypatch.setattr(chunks, "CHUNK_SPECS", 2)
    monkeypatch.setattr(streamed_module, "_run_suite_names", lambda report: ["designs/prototype.yaml"])
    judged_whole = []
    original = chunks.ChunkedJudgement.whole
    monkeypatch.setattr(chunks.ChunkedJudgement, "whole", lambda self: judged_whole.append(1) or original(self))
    streamed, whole = streamed_and_whole(folder, "junit", ["--fidelity", "linear", *arguments], tmp_path)
    assert streamed == whole and judged_whole == [1]


def test_the_folder_has_what_crosses_chunks(folder: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The comparisons above are of reports that hold each thing a chunk cannot hold alone."""
    monkeypatch.setattr(chunks, "CHUNK_SPECS", 2)
    streamed, _ = streamed_and_whole(folder, "json", ["--fidelity", "linear", *ARGUMENTS["baseline and severities"]],
                                     tmp_path)
    document = json.loads(streamed)
    assert document["summary"]["designs"] == 7 and document["summary"]["invalid_files"] == 1
    assert {point.get("baseline_state") for point in document["points"]} >= {"new", "unchanged"}
    baseline = document["baseline"]
    assert [point["design"] for point in baseline["not_judged"]] == ["gone soon", "gone soon"]
    assert [point["point"] for point in baseline["absent"]] == ["rated"]
    assert baseline["fixed"] and all(point["design"] == "Light-rotor variant" for point in baseline["fixed"][:-1])
    assert any("waivers" in point for point in document["points"])
    assert any("waiver_expired" in point for point in document["points"])
    assert [waiver["point"] for waiver in document["unused_waivers"]] == ["rated"]
    assert document["warnings"] and document["errors"][0]["file"].endswith("broken.yaml")


@pytest.mark.usefixtures("each_judgement_once")
def test_the_engine_fidelity_in_chunks_writes_the_whole_report(folder: Path, tmp_path: Path,
                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    """At the exact engine's fidelity, whose searches are batched over a chunk's points; each
    format of STREAMED_FORMATS, from the judgements of the first (:func:`each_judgement_once`)."""
    monkeypatch.setattr(chunks, "CHUNK_SPECS", 2)
    for report_format in STREAMED_FORMATS:
        streamed, whole = streamed_and_whole(folder, report_format, ["--fidelity", "nonlinear"], tmp_path)
        assert streamed == whole, report_format


def generated(folder: Path, count: int) -> Path:
    """``count`` copies of the prototype, each its own name and rotor inertia."""
    folder.mkdir()
    prototype = (CONFIGS / "prototype.yaml").read_text()
    for k in range(count):
        (folder / f"d{k:04d}.yaml").write_text(
            prototype.replace("name: BIT swash-plate-rotating prototype", f"name: design {k}")
            .replace("rotor_inertia: 0.01 kg*m^2", f"rotor_inertia: {0.002 + 0.0004 * k:.5f} kg*m^2"))
    return folder


def streamed_peak(folder: Path, report_format: str) -> int:
    """tracemalloc's peak [bytes] of judging ``folder`` in chunks of 50 and writing its document."""
    options = judge_options([str(folder)], None, True, min_margin=None, max_creep_probability=None, fidelity="linear",
                            exclude=None, extends_root=None, baseline=None)
    adoption = {"root": options.root, "severities": options.severities}
    with open(folder.parent / f"{folder.name}.{report_format}", "w", encoding="ascii") as out:
        tracemalloc.start()
        try:
            streamed_document(report_format, [str(folder)], {"fidelity": "linear"}, adoption, None, None,
                              chunk=50).write(out)
            return tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()


@pytest.mark.slow
@pytest.mark.parametrize("report_format", STREAMED_FORMATS)
def test_memory_kept_per_spec_is_bounded(tmp_path: Path, report_format: str) -> None:
    """The peak of 400 specs less that of 100, per spec, below 2 KiB.

    What a folder keeps per spec in chunks: its path (about 100 B with the list's slot), its
    design's name in the tally (about 60 B) and a few counters: a few hundred bytes. Judged whole
    it kept about 17 KiB a spec of designs and as much again of the report's document (tracemalloc
    by line: the specs' validated models and source maps, the points' arrays), 30 KiB or more.
    2 KiB is well between the two, so that the test fails if any of those is kept again."""
    streamed_peak(generated(tmp_path / "warm", 50), report_format)  # what the first run imports and caches
    small = streamed_peak(generated(tmp_path / "small", 100), report_format)
    large = streamed_peak(generated(tmp_path / "large", 400), report_format)
    assert (large - small) / 300 < 2048, (small, large)

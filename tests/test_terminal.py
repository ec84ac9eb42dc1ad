"""What a terminal shows: every line of every command's text output wrapped at the width, never
inside a number nor between a number and its unit (at 80 columns the notes read ``2.`` /
``754 GPa`` and ``(+31`` / ``.5 %)`` as the terminal cut them); ``-q`` with only the failures and
the summary; the whole summary of each command in the top-level help; usage without braces."""

from __future__ import annotations

import io
import re
import sys

import pytest
from rich.cells import cell_len
from typer.testing import CliRunner

from conftest import CONFIGS, REPO, STARTING_PROTOTYPE
from hydrocreep.cli.app import app
from hydrocreep.report.wrapping import CONTINUATION, wrap_lines, wrap_text

runner = CliRunner()
PROTOTYPE = str(CONFIGS / "prototype.yaml")
LIGHT = str(CONFIGS / "light-rotor.yaml")
TOLERANCED = str(CONFIGS / "prototype-tolerances.yaml")
RUN = str(REPO / "docs" / "rig" / "prototype-low-flow-synthetic.csv")

#: The text output of every command that has one, each at its cheapest.
COMMANDS = {
    "judge": ["judge", PROTOTYPE, LIGHT],
    "judge-tolerances": ["judge", TOLERANCED],
    "nameplate": ["nameplate", PROTOTYPE, "--rows", "4"],
    "uncertainty": ["uncertainty", TOLERANCED, "--samples", "200"],
    "uncertainty-curve": ["uncertainty", TOLERANCED, "--samples", "200", "--param", "load_flow", "--range",
                          "20..40 L/min", "--points", "3"],
    "sweep": ["sweep", PROTOTYPE, "--param", "transformer.static_friction_torque", "--range", "15..35 N*m",
              "--points", "5"],
    "critical-line": ["critical-line", "--spec", PROTOTYPE, "--points", "5"],
    "simulate": ["simulate", PROTOTYPE, "--duration", "0.1 s"],
    "simulate-compare": ["simulate", PROTOTYPE, "--point", "low-flow", "--compare", RUN, "--breakaway-time", "0.05 s"],
    "fit": ["fit", PROTOTYPE, RUN, "--params", "T_s,J", "--point", "low-flow", "--breakaway-time", "0.05 s"],
}

SENTENCE = ("to pass, low-flow: lower transformer.static_friction_torque to 23.4 N*m (-22.2 %); or raise load_flow "
            "to 34.2 L/min (+31.5 %); or raise fluid.bulk_modulus to 2.754 GPa (+62 %)")
_TABLE = re.compile(r"^\s*[│┃┏┗┡└┌╭╰|─━╷╵]")
_NUMBER = re.compile(r"[-+]?\d+(?:[.,]\d+)*(?:e[-+]?\d+)?")


def _numbers(text: str) -> list[str]:
    return _NUMBER.findall(text)


def test_a_number_keeps_its_unit_and_the_lines_their_width() -> None:
    # the breaks worked out by hand at 30 columns: a space joining a number to its unit or
    # percent sign is never a break, any other may be
    assert wrap_lines(SENTENCE, 30) == [
        "to pass, low-flow: lower",
        "  transformer.static_friction_torque",  # one token wider than the width keeps its line
        "  to 23.4 N*m (-22.2 %); or",
        "  raise load_flow to",
        "  34.2 L/min (+31.5 %); or",
        "  raise fluid.bulk_modulus to",
        "  2.754 GPa (+62 %)",
    ]


@pytest.mark.parametrize("width", [20, 40, 60, 80])
def test_wrapping_loses_and_adds_nothing(width: int) -> None:
    lines = wrap_lines(SENTENCE, width)
    assert " ".join(line.strip() for line in lines) == SENTENCE
    assert all(len(line) <= width or " " not in line.strip() or line.strip().count(" ") == 1 for line in lines)
    for line in lines[1:]:
        assert line.startswith(CONTINUATION) and not line.startswith(CONTINUATION + " ")


def test_short_lines_indents_and_runs_of_spaces_are_kept() -> None:
    assert wrap_text("a  b\nc\n", 80) == "a  b\nc\n"
    assert wrap_lines("    new: one two three four", 16) == ["    new: one two", "      three four"]


def _check_lines(text: str, width: int, where: str) -> list[str]:
    """Each defect of wrapped output: a sentence's line wider than ``width`` where it had a
    space to break at, a continuation line whose previous line ends in a number or which
    starts with a unit after one."""
    failures = []
    lines = text.splitlines()
    for number, line in enumerate(lines):
        if _TABLE.match(line):
            continue
        if cell_len(line) > width and " " in line.strip():
            failures.append(f"{where}: {cell_len(line)} > {width} columns: {line!r}")
        continued = line.startswith(CONTINUATION) and number > 0 and not _TABLE.match(lines[number - 1])
        if continued and re.search(r"\d$", lines[number - 1].rstrip()):
            failures.append(f"{where}: a number ends a line before {line!r}: {lines[number - 1]!r}")
    return failures


@pytest.mark.slow
@pytest.mark.usefixtures("each_study_once")
def test_every_line_of_every_command_fits_and_no_number_is_split() -> None:
    """At 60, 80 and 120 columns, against the output at 250, where no sentence is wrapped. The
    widths in one test, so that the studies behind the outputs are computed once for all four
    (conftest.each_study_once; as three tests, each test process computed them again)."""
    wide = {name: runner.invoke(app, command, env={"COLUMNS": "250"}).output for name, command in COMMANDS.items()}
    failures = []
    for width in (60, 80, 120):
        for name, command in COMMANDS.items():
            result = runner.invoke(app, command, env={"COLUMNS": str(width)})
            assert result.exit_code in (0, 1), f"{name} at {width} columns: {result.output}"
            failures += _check_lines(result.stdout, width, f"{name} stdout at {width} columns")
            failures += _check_lines(result.stderr, width, f"{name} stderr at {width} columns")
            # the numbers are those of the unwrapped output, each whole (a number cut by a break
            # would read as two); tables may lay out their cells differently, so as a multiset
            # only of the sentences' numbers
            sentences = [line for line in result.output.splitlines() if not _TABLE.match(line)]
            wide_sentences = [line for line in wide[name].splitlines() if not _TABLE.match(line)]
            joined = " ".join(line.strip() for line in sentences)
            for value in _numbers(" ".join(line.strip() for line in wide_sentences)):
                if value not in joined:
                    failures.append(f"{name}: {value} of the wide output is not in the output at {width} columns")
    assert not failures, "\n".join(failures)


def test_the_advice_keeps_each_value_with_its_unit_at_80_columns(tmp_path) -> None:
    """Each value of the advice and its unit, and each relative change, as a wide terminal
    prints them, are whole on one line of an 80-column one."""
    import re

    spec = tmp_path / "prototype.yaml"
    spec.write_text(STARTING_PROTOTYPE)   # advised three changes: T_s, J and the oil volume
    wide = runner.invoke(app, ["judge", str(spec), "--fidelity", "linear"], env={"COLUMNS": "400"}).stdout
    (advice,) = [line for line in wide.splitlines() if line.startswith("to pass, low-flow:")]
    phrases = re.findall(r"to (\S+ (?:kg\*m\^2|N\*m|L)) (\([+-][\d.]+ %\))", advice)
    assert len(phrases) == 3, advice
    text = runner.invoke(app, ["judge", str(spec), "--fidelity", "linear"], env={"COLUMNS": "80"}).stdout
    for whole in (part for phrase in phrases for part in phrase):
        assert any(whole in line for line in text.splitlines()), whole


@pytest.mark.slow
def test_quiet_prints_only_the_failures_and_the_summary() -> None:
    flywheel = str(CONFIGS / "flywheel-overdamped.yaml")   # every point passes
    loud = runner.invoke(app, ["judge", PROTOTYPE, LIGHT, flywheel], env={"COLUMNS": "120"})
    quiet = runner.invoke(app, ["judge", "-q", PROTOTYPE, LIGHT, flywheel], env={"COLUMNS": "120"})
    assert loud.exit_code == quiet.exit_code == 1
    assert "note:" in loud.output and "to pass" in loud.output  # what -q leaves out is there without it
    assert "note:" not in quiet.output and "to pass" not in quiet.output
    assert "high-pressure" in loud.stdout and "high-pressure" not in quiet.stdout  # a passing point
    for failing in ("low-flow", "test-26", "test-40", "low-supply"):
        assert failing in quiet.stdout
    assert quiet.stdout.rstrip().splitlines()[-1] == loud.stdout.rstrip().splitlines()[-1]  # the summary
    assert quiet.stderr == ""
    passing = runner.invoke(app, ["judge", "-q", str(CONFIGS / "flywheel-overdamped.yaml")], env={"COLUMNS": "120"})
    assert passing.exit_code == 0 and passing.output.strip().splitlines() == [
        "1 design(s), 3 point(s): 3 passed, 0 failed"]


@pytest.mark.parametrize("width", [60, 80, 120])
def test_the_top_level_help_gives_each_command_its_whole_summary(width: int) -> None:
    import typer

    help_text = runner.invoke(app, ["--help"], env={"COLUMNS": str(width)}).stdout
    commands = help_text.split("Commands:")[1]
    flowing = " ".join(commands.split())
    for name, command in typer.main.get_command(app).commands.items():
        summary = " ".join(command.callback.__doc__.strip().split("\n\n")[0].split())
        assert f"{name} {summary}" in flowing
    assert "..." not in commands.replace("[ARGS]...", "")
    assert all(cell_len(line) <= max(width, 80) for line in help_text.splitlines())


@pytest.mark.parametrize(("command", "usage"), [
    ("judge", "Usage: hydrocreep judge [OPTIONS] PATH..."),
    ("fit", "Usage: hydrocreep fit [OPTIONS] SPEC [RUN.csv]..."),
    ("simulate", "Usage: hydrocreep simulate [OPTIONS] SPEC"),
    ("init", "Usage: hydrocreep init [OPTIONS] [FILE]"),
])
def test_usage_names_the_arguments_without_braces(command: str, usage: str) -> None:
    text = runner.invoke(app, [command, "--help"]).stdout
    assert text.splitlines()[0] == usage
    assert "{" not in text.splitlines()[0]


class _Terminal(io.StringIO):
    """A stream that says it is a terminal, as a person's stderr is."""

    def isatty(self) -> bool:
        return True


def test_the_spinner_runs_on_a_terminal_and_leaves_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    import time

    from hydrocreep.cli import options as cli

    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    with cli._working("fitting T_s to 1 run(s)"):
        time.sleep(0.3)  # rich refreshes a status 12.5 times a second: more than one frame is drawn
    shown = terminal.getvalue()
    assert "fitting T_s to 1 run(s)" in shown
    assert shown.rstrip().endswith("\x1b[2K")  # transient: the line is erased once the work is done
    pipe = io.StringIO()
    monkeypatch.setattr(sys, "stderr", pipe)
    with cli._working("fitting T_s to 1 run(s)"):
        time.sleep(0.1)
    assert pipe.getvalue() == ""


@pytest.mark.parametrize("command", [
    ["fit", PROTOTYPE, RUN, "--params", "T_s", "--point", "low-flow", "--breakaway-time", "0.05 s"],
    ["uncertainty", TOLERANCED, "--samples", "100", "--sensitivity", "--sensitivity-samples", "64"],
    ["judge", PROTOTYPE, "--fidelity", "nonlinear"],
])
@pytest.mark.slow
def test_no_progress_in_captured_output(command: list[str]) -> None:
    result = runner.invoke(app, command)
    assert result.exit_code in (0, 1), result.output
    assert "\x1b[" not in result.stderr and "\r" not in result.stderr
    assert "fitting" not in result.stderr and "Sobol' indices" not in result.stderr.split("\n")[0]


def test_the_sobol_phase_is_counted(monkeypatch: pytest.MonkeyPatch) -> None:
    """The count reaches its total only after the Sobol' indices of every point (the bar sat at
    100 % while they were found)."""
    import hydrocreep.studies.uncertainty as uncertainty

    calls: list[tuple[int, int, int]] = []  # (done, total, Sobol' analyses finished by then)
    finished = [0]
    real = uncertainty.sobol_sensitivity

    def counted(*arguments: object, **options: object) -> object:
        found = real(*arguments, **options)
        finished[0] += 1
        return found

    monkeypatch.setattr(uncertainty, "sobol_sensitivity", counted)
    uncertainty.uncertainty(TOLERANCED, samples=100, sensitivity=True, sensitivity_samples=64,
                            progress=lambda done, total: calls.append((done, total, finished[0])))
    totals = {total for _, total, _ in calls}
    assert len(totals) == 1
    total = totals.pop()
    points = 2  # the spec's operating points, each with its Sobol' analysis
    assert [done for done, _, _ in calls][-points:] == [total - 1, total]
    assert [sobol for done, _, sobol in calls if done < total - points + 1] == [0] * (total - points)
    assert calls[-1][2] == points


@pytest.mark.parametrize("width", [60, 80])
def test_an_error_message_is_wrapped_too(width: int) -> None:
    result = runner.invoke(app, ["sweep", PROTOTYPE, "--param", "nope", "--range", "1..2"],
                           env={"COLUMNS": str(width)})
    assert result.exit_code == 2
    assert result.stderr.startswith("sweep: cannot sweep 'nope'")
    assert len(result.stderr.splitlines()) > 1 and not _check_lines(result.stderr, width, "sweep stderr")


def test_in_a_pipe_a_located_message_keeps_its_line(tmp_path) -> None:
    # no terminal and no COLUMNS: a CI log, read by tools line by line
    bad = tmp_path / ("a-long-folder-name-" * 6) / "bad.yaml"
    bad.parent.mkdir()
    bad.write_text((CONFIGS / "prototype.yaml").read_text().replace("rotor_inertia: 0.01 kg*m^2",
                                                                     "rotor_inertia: 0.01 kg"))
    result = runner.invoke(app, ["judge", str(bad)])
    assert result.exit_code == 2
    located = [line for line in result.stderr.splitlines() if line.startswith(str(bad))]
    assert len(located) == 1 and "rotor_inertia" in located[0] and len(located[0]) > 160


def test_an_indented_sentence_with_double_spaces_keeps_its_styles_when_wrapped() -> None:
    """The nameplate's data-sheet block is indented: its continuation lines used to be searched
    in the text with the wrapper's indent, which is not there (ValueError: an internal error)."""
    from rich.text import Text

    from hydrocreep.report.wrapping import console_parts

    text = Text("  Starting:  lowest stable flow 32.63 L/min (worst over the rated range, at 11.31 deg)")
    text.stylize("bold", 2, 11)
    ((wrapped, _),) = console_parts(text, 40)
    lines = wrapped.plain.split("\n")
    assert all(len(line) <= 40 for line in lines)
    assert " ".join(" ".join(lines).split()) == " ".join(text.plain.split())
    assert "32.63 L/min" in wrapped.plain
    assert any(span.style == "bold" for span in wrapped.spans)


@pytest.mark.parametrize(("fidelity", "named", "not_named"), [("nonlinear", "margin k*", "margin Z/Z₀"),
                                                              ("linear", "margin Z/Z₀", "margin k*")])
def test_a_narrow_terminal_names_the_margin_the_gate_judges(fidelity: str, named: str, not_named: str) -> None:
    """At 60 columns each point is a block of its own: its margin row is named as the wide table
    names it (the engine's k* at nonlinear fidelity, 4.75 for run-26, is not Z/Z0 = 6.36)."""
    paper = str(CONFIGS / "paper-rig.yaml")
    narrow = runner.invoke(app, ["judge", paper, "--fidelity", fidelity], env={"COLUMNS": "60"}).stdout
    wide = runner.invoke(app, ["judge", paper, "--fidelity", fidelity], env={"COLUMNS": "250"}).stdout
    assert "run-26: stable, pass" in narrow                 # the block layout
    assert narrow.count(named) == 2 and not_named not in narrow
    assert named.replace("margin ", "") in wide and not_named.replace("margin ", "") not in wide

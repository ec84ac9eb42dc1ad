"""Text from a spec in the reports is data to every reader: a spreadsheet opening the CSV, the
GitHub Actions runner reading the log, GitHub rendering the Markdown.

Each reader's rule is restated here from its own documentation, not from the code under test:
OWASP's CSV-injection advice (a cell starting with = + - @, tab or CR is a formula), the
Actions runner's parsing (a line is a command when, trimmed of .NET white space, it starts
with ``::``, or when it holds ``##[`` anywhere; a line ends at LF or CR), and GitHub's mentions
and GFM extended autolinks (``@name``, ``scheme://``, ``www.``), which no backslash escapes."""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import CONFIGS
from hydrocreep.cli.app import app

runner = CliRunner()
#: The prototype at a swash angle of 45 deg, where its pistons break the rotor away at every rotor
#: angle (at 30 deg they cannot at a third of them): its low-flow point creeps, rated passes.
PROTOTYPE = (CONFIGS / "prototype.yaml").read_text().replace("swash_angle: 30 deg", "swash_angle: 45 deg")

#: The design's name: a formula, a command after a no-break space, an old-style command in
#: the middle, a mention and two autolinks.
DESIGN = '=HYPERLINK("http://e.test/x") @octocat see www.e.test ##[error]mid-line'
WAIVER = ('  - {point: "+cmd", rule: creep, reason: "-2+3 ask @team, https://e.test/why", '
          'owner: "@bob", expires: 2099-12-31}\n')


def hostile_spec(tmp_path: Path, design: str = DESIGN, point: str = "+cmd") -> Path:
    """The prototype, its design and low-flow point renamed (written as JSON strings, which
    YAML reads as double-quoted scalars), with a waiver of low-flow's creep."""
    spec = tmp_path / "hostile.yaml"
    text = PROTOTYPE.replace("name: BIT swash-plate-rotating prototype", f"name: {json.dumps(design)}")
    spec.write_text(text.replace("name: low-flow,", f"name: {json.dumps(point)},") + "waivers:\n"
                    + WAIVER.replace('"+cmd"', json.dumps(point)))
    return spec


# -- CSV: no cell from a spec is a formula ---------------------------------------------------

FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def test_csv_text_cells_from_a_spec_are_not_formulas(tmp_path: Path) -> None:
    spec = hostile_spec(tmp_path)
    result = runner.invoke(app, ["judge", "-f", "csv", str(spec)])
    assert result.exit_code == 0, result.output  # the creeping point is waived
    rows = list(csv.DictReader(io.StringIO(result.stdout, newline="")))
    assert len(rows) == 2
    for row in rows:
        assert row["design"] == "'" + DESIGN
    assert rows[0]["point"] == "'+cmd" and rows[1]["point"] == "rated"
    assert rows[0]["waived.reason"] == "'-2+3 ask @team, https://e.test/why"
    assert rows[0]["waived.owner"] == "'@bob"
    # a numeric cell is still a number, a negative one too (trough_ratio of low-flow < 0)
    assert float(rows[0]["trough_ratio [1]"]) < 0 and rows[0]["trough_ratio [1]"].startswith("-")
    for row in rows:
        text_cells = [value for key, value in row.items() if "[" not in key]
        assert not any(cell.startswith(FORMULA_START) for cell in text_cells), text_cells


@pytest.mark.parametrize("name", ["\tx", "\r=1+2", "@SUM(A1)", "-1+2"])
def test_csv_a_name_starting_with_tab_cr_at_or_minus_is_quoted(tmp_path: Path, name: str) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text(PROTOTYPE.replace("name: BIT swash-plate-rotating prototype", f"name: {json.dumps(name)}"))
    result = runner.invoke(app, ["judge", "-f", "csv", str(spec)])
    assert result.exit_code == 1, result.output
    rows = list(csv.DictReader(io.StringIO(result.stdout, newline="")))
    assert [row["design"] for row in rows] == ["'" + name] * 2


# -- GitHub Actions: no line of ours is a command the runner executes, but our own -----------

ACTIONS = {"GITHUB_ACTIONS": "true", "GITHUB_STEP_SUMMARY": ""}
OUR_COMMAND = re.compile(r"::(error|warning|notice) [^\r\n]*|::group::[^\r\n]*|::endgroup::")
#: .NET's char.IsWhiteSpace, which the runner's String.Trim uses: Unicode's Zs, Zl, Zp and the
#: controls U+0009..U+000D, U+0085.
DOTNET_WHITE_SPACE = ("\t\n\v\f\r \x85\xa0\u1680\u2000\u2001\u2002\u2003\u2004\u2005\u2006\u2007\u2008"
                      "\u2009\u200a\u2028\u2029\u202f\u205f\u3000")


def runner_commands(text: str) -> list[str]:
    """The lines the Actions runner would try as a command: split at LF and CR, a ``::`` line
    after .NET's trim (the v2 syntax), or a line holding ``##[`` (the v1 syntax)."""
    lines = re.split(r"\r\n|\r|\n", text)
    return [line for line in lines if line.strip(DOTNET_WHITE_SPACE).startswith("::") or "##[" in line]


@pytest.mark.parametrize("blank", ["\u00a0", "\u3000", "\u2003", " \u00a0\t"])
@pytest.mark.parametrize("output_format", ["github", "text", "markdown", "json"])
def test_a_command_after_unicode_white_space_is_not_run(tmp_path: Path, blank: str, output_format: str) -> None:
    # the design's name starts the title line of its table; a point name starts a note line
    design = blank + "::error file=x::pwned"
    spec = hostile_spec(tmp_path, design=design, point=blank + "::add-mask::secret")
    result = runner.invoke(app, ["judge", "-f", output_format, str(spec)], env=ACTIONS)
    assert result.exit_code == 0, result.output
    for stream in (result.stdout, result.stderr):
        commands = runner_commands(stream)
        assert all(OUR_COMMAND.fullmatch(line) for line in commands), commands
    if output_format == "text":
        assert any(line.startswith(blank + "\\::error file=x::pwned") for line in result.stdout.splitlines())


@pytest.mark.parametrize("output_format", ["github", "text", "markdown"])
def test_an_old_style_command_is_not_run_from_the_middle_of_a_line(tmp_path: Path, output_format: str) -> None:
    result = runner.invoke(app, ["judge", "-f", output_format, str(hostile_spec(tmp_path))], env=ACTIONS)
    assert result.exit_code == 0, result.output
    assert "##[" not in result.stdout and "##[" not in result.stderr
    assert "##\\[error]mid-line" in result.stdout + result.stderr  # still shown, escaped


# -- Markdown: no mention, no link from a spec ----------------------------------------------

def test_markdown_mentions_and_autolinks_from_a_spec_are_broken(tmp_path: Path) -> None:
    from markdown_it import MarkdownIt

    result = runner.invoke(app, ["judge", "-f", "markdown", str(hostile_spec(tmp_path))])
    assert result.exit_code == 0, result.output
    markdown = result.stdout
    assert "octocat" in markdown and "@team" not in markdown.replace("@&#8203;team", "")
    # GitHub links @name (letters, digits, -), scheme:// and www. in text after parsing
    assert not re.search(r"@[A-Za-z0-9]", markdown), markdown
    assert "://" not in markdown and not re.search(r"\bwww\.", markdown, re.IGNORECASE)
    # what a CommonMark renderer shows: the same words, a zero-width space after the @
    html = MarkdownIt("commonmark").enable("table").render(markdown)
    assert "@\u200boctocat" in html and "https:\u200b//e.test/why" in html and "www\u200b.e.test" in html
    assert "<a " not in html


@pytest.mark.parametrize("output_format", ["json", "sarif", "gitlab", "junit"])
def test_an_old_style_command_in_a_document_stays_the_same_text(tmp_path: Path, output_format: str) -> None:
    # JSON and XML have their own escapes for '[': the document under Actions is still valid
    # and gives its reader the name as written, and the runner finds no ##[ in it
    from lxml import etree

    result = runner.invoke(app, ["judge", "-f", output_format, str(hostile_spec(tmp_path))], env=ACTIONS)
    assert result.exit_code == 0, result.output
    assert "##[" not in result.stdout
    if output_format == "junit":
        names = {case.get("classname") for case in etree.fromstring(result.stdout.encode()).iter("testcase")}
        assert any(DESIGN in name for name in names), names
    else:
        assert any(DESIGN in text for text in strings(json.loads(result.stdout)))


def strings(value: object) -> list[str]:
    """Every string of a JSON document, keys and values."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, dict):
        return [text for key, item in value.items() for text in (key, *strings(item))]
    if isinstance(value, list):
        return [text for item in value for text in strings(item)]
    return []

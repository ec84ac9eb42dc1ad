"""``judge --format junit``: JUnit XML, one test case per operating point.

GitLab, Jenkins and most CI systems show these as tests. A point that fails the gate has a
``<failure>`` for each rule it breaks, typed by the rule (by its verdict, for ``creeps``,
``no-breakaway``, ``unstable`` and ``invalid-friction``); a spec that cannot be read is a
test case with an ``<error>``. The document is valid against ``junit-10.xsd``, the schema of
the Jenkins xUnit plugin (and of pytest's own JUnit output).

A test's identity is (suite, classname, name), the key by which GitLab and Jenkins tell cases
apart: there is one ``<testsuite>`` per file, named by the file's path (and carrying it as its
``file``), the ``classname`` is the path and the design name, and a case is named by its point
(by its rule and field for a spec problem), so that variants which ``extends`` one base and keep
its design and point names stay distinct cases. junit-10.xsd has no ``file`` or ``line`` on a
test case, so each case names its ``file:line`` on the first line of its ``<system-out>``; a
suite's own ``<system-out>`` says what the run did not check. A failure whose every rule is
waived, or one known from the baseline and no worse, is ``<skipped>`` with why; a waived rule of
a point that still fails by another has no ``<failure>``, and its waiver is in the case's
``<system-out>``. A rule whose severity in the run is ``warning`` or ``info`` has no
``<failure>`` either: a line ``warning: RULE: why`` of the case's ``<system-out>`` (and a point
that fails by such rules only passes); a note the run makes an error is a ``<failure>`` typed by
its rule. Names from a spec are made XML-safe:
a control character, which XML 1.0 cannot hold even escaped, is written as ``\\xNN``. Written
with the standard library's ElementTree.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import Any

from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.gate.rules import failure_rule_ids
from hydrocreep.report.findings import Note, failure_message, notes, relative_path, rule_message
from hydrocreep.specfile.problems import SpecProblem
from hydrocreep.specfile.safe_text import printable

__all__ = ["RUN_SUITE", "case_identity", "chunk_suites", "render_junit", "run_skeleton"]


def _xml(text: str) -> str:
    """Text XML 1.0 can hold: controls escaped (tab and line breaks kept), as are the
    non-characters U+FFFE and U+FFFF and lone surrogates."""
    safe = printable(text, keep_newlines=True)
    return "".join(c if not (0xD800 <= ord(c) <= 0xDFFF or c in "\ufffe\uffff") else f"\\u{ord(c):04x}" for c in safe)


def _location(file: str, line: int | None) -> str:
    return f"{relative_path(file)}:{line}" if line is not None else relative_path(file)


def case_identity(path: str, design: str | None, name: str) -> tuple[str, str, str]:
    """(suite, classname, name) of a case: the file's path; the path and the design name
    (``spec`` for a file that could not be read); the point, or the rule and field.

    Parameters
    ----------
    path
        the spec's path
    design
        the design's name, or None (a file that could not be read)
    name
        the point's name, or the rule and field

    Returns
    -------
    suite : str
        the suite's name
    classname : str
        the case's class name
    name : str
        the case's name
    """
    shown = relative_path(path)
    return shown, f"{shown} :: {design if design is not None else 'spec'}", name


class _Suites:
    """The ``<testsuite>`` of each file, in order of first use, with its counts."""

    def __init__(self, root: ET.Element) -> None:
        self.root = root
        self.suites: dict[str, ET.Element] = {}
        self.counts: dict[str, list[int]] = {}  # tests, failures, errors, skipped

    def case(self, path: str, design: str | None, name: str) -> ET.Element:
        suite_name, classname, case_name = case_identity(path, design, name)
        if suite_name not in self.suites:
            self.suites[suite_name] = ET.SubElement(self.root, "testsuite", name=_xml(suite_name), file=_xml(suite_name))
            self.counts[suite_name] = [0, 0, 0, 0]
        self.counts[suite_name][0] += 1
        return ET.SubElement(self.suites[suite_name], "testcase", classname=_xml(classname), name=_xml(case_name),
                             time="0")

    def count(self, path: str, kind: int) -> None:
        self.counts[relative_path(path)][kind] += 1

    def finish(self, notes: list[str]) -> tuple[int, int, int, int]:
        """Set each suite's counts, and give it the run's ``notes`` as its ``<system-out>``."""
        totals = [0, 0, 0, 0]
        for name, suite in self.suites.items():
            if notes:
                ET.SubElement(suite, "system-out").text = _xml("\n".join(f"not checked: {note}" for note in notes))
            tests, failures, errors, skipped = self.counts[name]
            suite.set("tests", str(tests))
            suite.set("failures", str(failures))
            suite.set("errors", str(errors))
            suite.set("skipped", str(skipped))
            totals = [a + b for a, b in zip(totals, self.counts[name])]
        return totals[0], totals[1], totals[2], totals[3]


def render_junit(report: JudgeReport, units: str = "si") -> str:
    """The report as JUnit XML: a case per point, its numbers in ``system-out`` in the unit
    system ``units`` (:mod:`hydrocreep.report.unit_systems`), its sentences in the one in force.

    Parameters
    ----------
    report
        JudgeReport, the run
    units
        the unit system of the numbers, ``si``, ``engineering`` or ``imperial``

    Returns
    -------
    text : str
        the JUnit XML
    """
    from hydrocreep.report.not_checked import not_checked

    root = ET.Element("testsuites", name="hydrocreep judge")
    suites = _Suites(root)
    _design_cases(suites, report, units)
    _run_cases(suites, report)
    tests, failures, errors, _skipped = suites.finish(not_checked(report))
    return _document(root, (tests, failures, errors))


def _document(root: ET.Element, totals: tuple[int, int, int]) -> str:
    """The XML text of ``root``, which ``totals`` (tests, failures, errors) count."""
    root.set("tests", str(totals[0]))
    root.set("failures", str(totals[1]))
    root.set("errors", str(totals[2]))
    ET.indent(root)
    # "##[" (in a text or an attribute: nowhere else) as its character reference: the same
    # text to a reader, no command to the GitHub Actions runner, which finds "##[" anywhere
    return ET.tostring(root, encoding="unicode", xml_declaration=True).replace("##[", "##&#91;") + "\n"


def _design_cases(suites: _Suites, report: JudgeReport, units: str) -> None:
    """The cases of the report's designs: each point's, each design's notes made errors, each
    unused waiver's (in the suite of the spec judged: a base's waiver unused by two variants is
    two cases)."""
    from hydrocreep.report.adoption_text import unused_waiver_text

    adoption = report.adoption
    point_notes: dict[tuple[str, int | None], list[Note]] = {}
    for note in notes(report):
        point_notes.setdefault((note.spec, note.index), []).append(note)
    for design in report.designs:
        for index in range(len(design.passed)):
            _point_case(suites, design, index, adoption, point_notes.get((design.loaded.path, index), []), units)
    _note_cases(suites, point_notes)
    unused_waivers = adoption.unused if adoption is not None and not adoption.severities.ignored("unused-waiver") else []
    for unused in unused_waivers:
        case = suites.case(unused.spec, unused.design, f"unused-waiver: {unused.point} / {unused.rule}")
        text = _xml(unused_waiver_text(unused))
        if adoption.severities.blocks("unused-waiver"):
            suites.count(unused.spec, 1)
            failure = ET.SubElement(case, "failure", type="unused-waiver", message=text)
            failure.text = _xml(_location(unused.file, unused.line))
        level = adoption.severities.of("unused-waiver")
        ET.SubElement(case, "system-out").text = f"{_xml(_location(unused.file, unused.line))}\n{level}: {text}"


def _run_cases(suites: _Suites, report: JudgeReport) -> None:
    """The cases of the run: a failing case for each thing it did not check that its severities
    make an error (``--select fidelities-not-run``), then each spec problem's."""
    from hydrocreep.report.not_checked import run_note_errors

    for rule, sentence in run_note_errors(report):
        case = suites.case(RUN_SUITE, "run", rule)
        ET.SubElement(case, "failure", type=rule, message=_xml(sentence)).text = _xml(sentence)
        suites.count(RUN_SUITE, 1)
    for problem, name in _problem_names(report.problems):
        case = suites.case(problem.file, None, name)
        error = ET.SubElement(case, "error", type="invalid-spec", message=_xml(problem.message))
        error.text = _xml(str(problem))
        ET.SubElement(case, "system-out").text = _xml(_location(problem.file, problem.line))
        suites.count(problem.file, 2)


#: The suite of the run's own cases (its notes made errors).
RUN_SUITE = "hydrocreep judge"


def chunk_suites(report: JudgeReport, units: str, notes_mark: str) -> tuple[list[str], tuple[int, int, int], set[str]]:
    """A chunk's suites (its designs' cases, :func:`_design_cases`) as the text each has in the
    whole document, ``notes_mark`` standing for what the run did not check; their counts
    (tests, failures, errors) and names. :mod:`hydrocreep.report.streamed` writes them.

    Parameters
    ----------
    report
        JudgeReport, a chunk of the run
    units
        the unit system of the numbers
    notes_mark
        the line that stands for what the run did not check

    Returns
    -------
    suites : list[str]
        list of each suite's text
    counts : tuple[int, int, int]
        (tests, failures, errors)
    names : set[str]
        set of the suites' names
    """
    root = ET.Element("testsuites", name=RUN_SUITE)
    suites = _Suites(root)
    _design_cases(suites, report, units)
    tests, failures, errors, _skipped = suites.finish([notes_mark])
    ET.indent(root)
    texts = []
    for suite in root:
        suite.tail = None
        texts.append(ET.tostring(suite, encoding="unicode").replace("##[", "##&#91;"))
    return texts, (tests, failures, errors), set(suites.suites)


def run_skeleton(report: JudgeReport, spooled: tuple[int, int, int], mark: str | None) -> tuple[str, str, bool]:
    """The document of the run's report without designs (its own cases, :func:`_run_cases`),
    counting ``spooled`` (tests, failures, errors) more, with an element ``mark`` first where
    the spooled suites go (None: there are none); the ``<system-out>`` line of what the run did
    not check as each suite has it (empty: none); whether a case of the run falls in a suite
    of the designs, which the whole document would have put there (then it must be rendered
    whole).

    Parameters
    ----------
    report
        JudgeReport, the run, without designs
    spooled
        (tests, failures, errors) of the spooled suites
    mark
        the element that stands for the spooled suites, or None (none)

    Returns
    -------
    skeleton : str
        the document's text
    notes_line : str
        the ``<system-out>`` line of what the run did not check, or ""
    interleaved : bool
        whether a case of the run falls in a suite of the designs
    """
    from hydrocreep.report.not_checked import not_checked

    root = ET.Element("testsuites", name=RUN_SUITE)
    if mark is not None:
        ET.SubElement(root, mark)
    suites = _Suites(root)
    _run_cases(suites, report)
    checked = not_checked(report)
    tests, failures, errors, _skipped = suites.finish(checked)
    line = ""
    if checked:
        element = ET.Element("system-out")
        element.text = _xml("\n".join(f"not checked: {note}" for note in checked))
        line = ET.tostring(element, encoding="unicode").replace("##[", "##&#91;")
    return _document(root, (tests + spooled[0], failures + spooled[1], errors + spooled[2])), line, bool(suites.suites)


def _point_case(suites: _Suites, design: DesignJudgement, index: int, adoption: Any, point_notes: list[Note],
                units: str) -> None:
    """A point's case: passed (or failing only by rules below error), ``<skipped>`` when waived
    or known from the baseline, else a ``<failure>`` for each rule of severity error no waiver
    accepts; a ``<failure>`` for each of its notes the run makes an error."""
    from hydrocreep.report.adoption_text import failure_note, waived_text

    loaded = design.loaded
    location = _xml(_location(*loaded.point_location(index)))
    case = suites.case(loaded.path, loaded.spec.name, loaded.spec.operating_points[index].name)
    waivers = adoption.waivers_at(design, index) if adoption is not None else []
    if design.passed[index] or (adoption is not None and adoption.below_error(design, index)):
        pass
    elif adoption is not None and adoption.waived_point(design, index):
        suites.count(loaded.path, 3)
        ET.SubElement(case, "skipped", message=_xml("; ".join(waived_text(w) for w in waivers)))
    elif adoption is not None and not adoption.blocks(design, index):
        suites.count(loaded.path, 3)
        ET.SubElement(case, "skipped", message=_xml(
            f"known failure, no worse than the baseline: {failure_message(design, index)}"
            f"{failure_note(adoption, design, index)}"))
    else:
        suites.count(loaded.path, 1)
        rules = adoption.blocking_rules(design, index) if adoption is not None else failure_rule_ids(design, index)
        _failures(case, design, index, rules, location, adoption, units)
    note_failures = [note for note in point_notes if note.level == "error"]
    if note_failures and case.find("failure") is None:
        suites.count(loaded.path, 1)
    for note in note_failures:
        ET.SubElement(case, "failure", type=note.rule, message=_xml(note.message)).text = location
    waived = "".join(f"\n{_xml(waived_text(w))}" for w in waivers)
    below = _below_error_lines(design, index, adoption)
    ET.SubElement(case, "system-out").text = f"{location}\n{_numbers(design, index, units)}{waived}{below}"


def _note_cases(suites: _Suites, point_notes: dict[tuple[str, int | None], list[Note]]) -> None:
    """A failing case for each note of a design that the run's severities make an error
    (``--select no-tolerances``)."""
    for (spec, at), found in point_notes.items():
        for note in found if at is None else []:
            if note.level == "error":
                case = suites.case(spec, note.title.rsplit(": ", 1)[0], note.rule)
                ET.SubElement(case, "failure", type=note.rule, message=_xml(note.message)).text = _xml(note.file)
                suites.count(spec, 1)


def _below_error_lines(design: DesignJudgement, index: int, adoption: Any) -> str:
    """The lines of the case's ``<system-out>`` for the rules the point breaks, no waiver
    accepts, and whose severity in the run is ``warning`` or ``info`` (``warning: RULE: why``)."""
    if adoption is None or design.passed[index]:
        return ""
    return "".join(f"\n{adoption.severities.of(rule)}: {rule}: {_xml(rule_message(design, index, rule))}"
                   for rule in adoption.unwaived_rules(design, index)
                   if adoption.severities.of(rule) in ("warning", "info"))


def _failures(case: ET.Element, design: DesignJudgement, index: int, rules: Sequence[str], location: str,
              adoption: Any, units: str) -> None:
    """A failing case's ``<failure>`` for each of the ``rules`` its point breaks that no waiver
    accepts, typed by the rule (by the verdict, for a verdict's rule)."""
    from hydrocreep.report.adoption_text import failure_note

    for rule in rules:
        kind = design.verdict_of(index) if rule in ("creep", "no-breakaway", "unstable", "invalid-friction") else rule
        message = rule_message(design, index, rule) + failure_note(adoption, design, index, rule)
        failure = ET.SubElement(case, "failure", type=kind, message=_xml(message))
        failure.text = f"{location}\n{_numbers(design, index, units)}"


def _problem_names(problems: list[SpecProblem]) -> list[tuple[SpecProblem, str]]:
    """Each distinct problem with its case name, ``invalid-spec: FIELD (line N)``, numbered where
    two problems of a file share field and line. A mistake in a base that several specs extend
    is reported once for each of them: it is one problem of one file, and one case."""
    named: list[tuple[SpecProblem, str]] = []
    seen: set[tuple[str, int | None, str, str]] = set()
    used: dict[tuple[str, str], int] = {}
    for problem in problems:
        key = (problem.file, problem.line, problem.field, problem.message)
        if key in seen:
            continue
        seen.add(key)
        name = f"invalid-spec: {problem.field or 'file'}" + (f" (line {problem.line})" if problem.line else "")
        used[(problem.file, name)] = used.get((problem.file, name), 0) + 1
        if used[(problem.file, name)] > 1:
            name += f" #{used[(problem.file, name)]}"
        named.append((problem, name))
    return named


def _number(value: float) -> str:
    """A value as the JSON report gives it: ``null`` where it is not finite (an infinite margin
    of an overdamped point, no margin where the rotor never breaks away); the verdict says why."""
    return f"{value:.6g}" if math.isfinite(value) else "null"


def _numbers(design: DesignJudgement, index: int, system: str) -> str:
    """A point's numbers, one a line, in the unit ``system``: SI as the JSON report's,
    ``natural_frequency = 140.4``; in another system each with its unit, ``... = 1341 rpm``."""
    from hydrocreep.model.assessment import QUANTITY_UNITS
    from hydrocreep.report.unit_systems import convert, unit_of

    a = design.assessment
    names = ("damping_ratio", "natural_frequency", "steady_speed", "creep_index", "creep_threshold",
             "margin", "lowest_stable_speed", "lowest_stable_flow")
    lines = []
    for name in names:
        # the margin is the gating fidelity's, as the JSON report's (the closed form's is Z/Z0 beside)
        value = design.margin_of(index) if name == "margin" else float(getattr(a, name)[index])
        unit = QUANTITY_UNITS[name]
        if system == "si" or unit == "1":
            lines.append(f"{name} = {_number(value)}")
        else:
            shown = "0 (any)" if name == "lowest_stable_flow" and value <= 0.0 else _number(convert(value, unit, system))
            lines.append(f"{name} = {shown}" + (f" {unit_of(unit, system)}" if math.isfinite(value) else ""))
    if design.creep_probability is not None:
        study = design.creep_probability[index]
        low, high = study.creep_probability_interval
        lines.append(f"creep_probability = {study.creep_probability:.6g} (95 %: {low:.6g} .. {high:.6g}, "
                     f"{study.samples} units; gate {design.max_creep_probability:g})")
    return "\n".join(lines) + ("\n(SI units)" if system == "si" else f"\n({system} units)")

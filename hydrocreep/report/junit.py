"""``judge --format junit``: JUnit XML, one test case per operating point.

GitLab, Jenkins and most CI systems show these as tests. A point that fails the gate is a
``<failure>`` whose type is its verdict (or ``low-margin``); a spec that cannot be read is a
test case with an ``<error>``. The document is valid against ``junit-10.xsd``, the schema of
the Jenkins xUnit plugin (and of pytest's own JUnit output): that schema has no ``file`` or
``line`` on a test case, so the file is the ``file`` of the test suite and each case names its
``file:line`` on the first line of its ``<system-out>``. Names from a spec are made XML-safe:
a control character, which XML 1.0 cannot hold even escaped, is written as ``\\xNN``.
Written with the standard library's ElementTree.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from hydrocreep.judging import DesignJudgement, JudgeReport
from hydrocreep.report.findings import failure_message, failure_rule, relative_path
from hydrocreep.report.safe_text import printable

__all__ = ["render_junit"]


def _xml(text: str) -> str:
    """Text XML 1.0 can hold: controls escaped (tab and line breaks kept), as are the
    non-characters U+FFFE and U+FFFF and lone surrogates."""
    safe = printable(text, keep_newlines=True)
    return "".join(c if not (0xD800 <= ord(c) <= 0xDFFF or c in "\ufffe\uffff") else f"\\u{ord(c):04x}" for c in safe)


def _location(file: str, line: int | None) -> str:
    return f"{relative_path(file)}:{line}" if line is not None else relative_path(file)


def render_junit(report: JudgeReport) -> str:
    suites = ET.Element("testsuites", name="hydrocreep judge")
    total = failed = errors = 0
    for design in report.designs:
        loaded = design.loaded
        suite = ET.SubElement(suites, "testsuite", name=_xml(loaded.spec.name), file=_xml(relative_path(loaded.path)))
        count = suite_failed = 0
        for index, point in enumerate(loaded.spec.operating_points):
            count += 1
            location = _xml(_location(*loaded.point_location(index)))
            case = ET.SubElement(suite, "testcase", classname=_xml(loaded.spec.name), name=_xml(point.name), time="0")
            if not design.passed[index]:
                suite_failed += 1
                rule = failure_rule(design, index)
                kind = design.verdict_of(index) if rule.id in ("creep", "no-breakaway", "unstable",
                                                               "invalid-friction") else rule.id
                failure = ET.SubElement(case, "failure", type=kind, message=_xml(failure_message(design, index)))
                failure.text = f"{location}\n{_numbers(design, index)}"
            ET.SubElement(case, "system-out").text = f"{location}\n{_numbers(design, index)}"
        suite.set("tests", str(count))
        suite.set("failures", str(suite_failed))
        suite.set("errors", "0")
        total += count
        failed += suite_failed
    if report.problems:
        suite = ET.SubElement(suites, "testsuite", name="spec files")
        for problem in report.problems:
            errors += 1
            case = ET.SubElement(suite, "testcase", classname="spec", name=_xml(relative_path(problem.file)), time="0")
            error = ET.SubElement(case, "error", type="invalid-spec", message=_xml(problem.message))
            error.text = _xml(str(problem))
            ET.SubElement(case, "system-out").text = _xml(_location(problem.file, problem.line))
        suite.set("tests", str(len(report.problems)))
        suite.set("failures", "0")
        suite.set("errors", str(len(report.problems)))
    suites.set("tests", str(total + errors))
    suites.set("failures", str(failed))
    suites.set("errors", str(errors))
    ET.indent(suites)
    return ET.tostring(suites, encoding="unicode", xml_declaration=True) + "\n"


def _number(value: float) -> str:
    """A value as the JSON report gives it: ``null`` where it is not finite (an infinite margin
    of an overdamped point, no margin where the rotor never breaks away); the verdict says why."""
    return f"{value:.6g}" if math.isfinite(value) else "null"


def _numbers(design: DesignJudgement, index: int) -> str:
    a = design.assessment
    names = ("damping_ratio", "natural_frequency", "steady_speed", "creep_index", "creep_threshold",
             "margin", "lowest_stable_speed", "lowest_stable_flow")
    lines = [f"{name} = {_number(float(getattr(a, name)[index]))}" for name in names]
    if design.creep_probability is not None:
        study = design.creep_probability[index]
        low, high = study.creep_probability_interval
        lines.append(f"creep_probability = {study.creep_probability:.6g} (95 %: {low:.6g} .. {high:.6g}, "
                     f"{study.samples} units; gate {design.max_creep_probability:g})")
    return "\n".join(lines) + "\n(SI units)"

"""``judge --format junit``: JUnit XML, one test case per operating point.

GitLab, Jenkins and most CI systems show these as tests. A point that fails the gate is a
``<failure>`` whose type is its verdict (or ``low-margin``); a spec that cannot be read is a
test case with an ``<error>``. Written with the standard library's ElementTree.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from hydrocreep.judge import DesignJudgement, JudgeReport
from hydrocreep.report.findings import RULES, failure_message

__all__ = ["render_junit"]


def render_junit(report: JudgeReport) -> str:
    suites = ET.Element("testsuites", name="hydrocreep judge")
    total = failed = errors = 0
    for design in report.designs:
        loaded, a = design.loaded, design.assessment
        suite = ET.SubElement(suites, "testsuite", name=loaded.spec.name, file=loaded.path)
        count = suite_failed = 0
        for index, point in enumerate(loaded.spec.operating_points):
            count += 1
            file, line = loaded.point_location(index)
            case = ET.SubElement(suite, "testcase", classname=loaded.spec.name, name=point.name, file=file)
            if line is not None:
                case.set("line", str(line))
            verdict = a.verdict(index)
            if not design.passed[index]:
                suite_failed += 1
                kind = verdict.value if verdict.value != "stable" else RULES["low-margin"].id
                failure = ET.SubElement(case, "failure", type=kind, message=failure_message(design, index))
                failure.text = _numbers(design, index)
            else:
                ET.SubElement(case, "system-out").text = _numbers(design, index)
        suite.set("tests", str(count))
        suite.set("failures", str(suite_failed))
        suite.set("errors", "0")
        total += count
        failed += suite_failed
    if report.problems:
        suite = ET.SubElement(suites, "testsuite", name="spec files")
        for problem in report.problems:
            errors += 1
            case = ET.SubElement(suite, "testcase", classname="spec", name=problem.file, file=problem.file)
            if problem.line is not None:
                case.set("line", str(problem.line))
            error = ET.SubElement(case, "error", type="invalid-spec", message=problem.message)
            error.text = str(problem)
        suite.set("tests", str(len(report.problems)))
        suite.set("failures", "0")
        suite.set("errors", str(len(report.problems)))
    suites.set("tests", str(total + errors))
    suites.set("failures", str(failed))
    suites.set("errors", str(errors))
    ET.indent(suites)
    return ET.tostring(suites, encoding="unicode", xml_declaration=True) + "\n"


def _numbers(design: DesignJudgement, index: int) -> str:
    a = design.assessment
    names = ("damping_ratio", "natural_frequency", "steady_speed", "creep_index", "creep_threshold",
             "margin", "lowest_stable_speed", "lowest_stable_flow")
    return "\n".join(f"{name} = {float(getattr(a, name)[index]):.6g}" for name in names) + "\n(SI units)"

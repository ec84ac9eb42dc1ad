"""``judge --format text``: a table per design (drawn by :mod:`hydrocreep.report.table`), a
summary line, problems last on stderr."""

from __future__ import annotations

import math
from collections.abc import Callable

from rich.console import Console
from rich.text import Text

from hydrocreep.gate.results import DesignJudgement, JudgeReport
from hydrocreep.gate.rules import advice_keeps_margin, failure_rule_ids
from hydrocreep.model.assessment import Verdict
from hydrocreep.report.display import significant
from hydrocreep.report.findings import (
    NO_TOLERANCES_NOTE,
    advice_text,
    cavitation_note,
    fidelity_lines,
    probability_text,
    startability_lines,
    step_down_text,
)
from hydrocreep.report.load_changes import STEP_DOWN_REASONS, ramp_down_text, step_down_floor_text
from hydrocreep.report.switch_on import switch_on_lines
from hydrocreep.report.table import Cell, Styler, box_table, fitted_layout, title_lines
from hydrocreep.report.unit_systems import convert, flow_text, unit_of
from hydrocreep.report.wrapping import console_parts, read_by_a_person, wrap_lines
from hydrocreep.specfile.problems import pointed_excerpt, problem_count
from hydrocreep.specfile.safe_text import printable

__all__ = ["COLUMNS", "VERDICT_STYLE", "design_tables", "render_problems", "render_text", "summary_line"]

VERDICT_STYLE: dict[Verdict, str] = {
    Verdict.STABLE: "green",
    Verdict.CREEPS: "bold red",
    Verdict.NO_BREAKAWAY: "magenta",
    Verdict.UNSTABLE: "bold red",
    Verdict.INVALID_FRICTION: "yellow",
}


# The columns of a design's table: (its header in the unit system in force, justified right, cell of a point).
_Column = tuple[Callable[[], str], bool, Callable[[DesignJudgement, int], "str | Cell"]]


def _point_name(design: DesignJudgement, index: int) -> str:
    return printable(design.loaded.spec.operating_points[index].name)


def _verdict(design: DesignJudgement, index: int) -> Cell:
    verdict = Verdict(design.verdict_of(index))
    return Cell(verdict.value, VERDICT_STYLE[verdict])


def _gate(design: DesignJudgement, index: int) -> Cell:
    return Cell("pass", "green") if design.passed[index] else Cell("FAIL", "bold red")


def _quantity(name: str, si_unit: str = "1", digits: int = 4) -> Callable[[DesignJudgement, int], str]:
    return lambda design, index: significant(convert(float(getattr(design.assessment, name)[index]), si_unit), digits)


def _input(name: str, si_unit: str) -> Callable[[DesignJudgement, int], str]:
    return lambda design, index: significant(convert(getattr(design.loaded.spec.operating_points[index], name), si_unit))


def _no_start_text(design: DesignJudgement, index: int) -> str | Cell:
    """The share of the rotor angles at which the rotor cannot start at zero load pressure [%]."""
    if design.startability is None:
        return ""
    fraction = float(design.startability.fraction[index])
    if not math.isfinite(fraction):
        return "–"
    return Cell(significant(100 * fraction, 3), "bold red") if fraction > 0 else "0"


def _header(name: str, si_unit: str) -> Callable[[], str]:
    """A column's header in the unit system in force: ``P_A\n[MPa]``."""
    return lambda: f"{name}\n[{unit_of(si_unit)}]"


def _fixed(text: str) -> Callable[[], str]:
    return lambda: text


COLUMNS: dict[str, _Column] = {
    "point": (_fixed("point"), False, _point_name),
    "delta": (_header("δ", "rad"), True, _input("swash_angle", "rad")),
    "P_A": (_header("P_A", "Pa"), True, _input("supply_pressure", "Pa")),
    "Q_B": (_header("Q_B", "m^3/s"), True,
            lambda design, index: significant(convert(float(design.load_flows[index]), "m^3/s"))),
    "zeta": (_fixed("ζ"), True, _quantity("damping_ratio")),
    "omega_0": (_header("ω₀", "rad/s"), True, _quantity("steady_speed", "rad/s")),
    "Z": (_fixed("Z"), True, _quantity("creep_index")),
    "Z0": (_fixed("Z₀"), True, _quantity("creep_threshold")),
    "margin": (_fixed("margin\nZ/Z₀"), True, lambda design, index: significant(design.margin_of(index), 3)),
    "verdict": (_fixed("verdict"), False, _verdict),
    "no_start": (_fixed("no start\n[%]"), True, _no_start_text),
    "omega_L": (_header("ω_L", "rad/s"), True, _quantity("lowest_stable_speed", "rad/s")),
    "Q_BL": (_header("Q_BL", "m^3/s"), True,
             lambda design, index: flow_text(float(design.assessment.lowest_stable_flow[index]))),
    "gate": (_fixed("gate"), False, _gate),
}

#: Layouts from the widest to the narrowest: one table; two tables side by side in content
#: (the operating point and its verdict, then the numbers behind it); one block per point.
#: The first that fits the console is used, so that no number or verdict is ever cut.
_LAYOUTS: tuple[tuple[tuple[str, ...], ...], ...] = (
    (tuple(COLUMNS),),
    (("point", "delta", "P_A", "Q_B", "omega_0", "verdict", "no_start", "gate"),
     ("point", "zeta", "Z", "Z0", "margin", "omega_L", "Q_BL")),
)
_BLOCK_ROWS = ("delta", "P_A", "Q_B", "zeta", "omega_0", "Z", "Z0", "margin", "no_start", "omega_L", "Q_BL")


def _rows(design: DesignJudgement, only_failures: bool) -> list[int]:
    return [index for index in range(len(design.passed)) if not (only_failures and design.passed[index])]


def _title(design: DesignJudgement) -> list[Cell]:
    loaded = design.loaded
    return [Cell(printable(loaded.spec.name)), Cell("  " + printable(loaded.path), "dim")]


def design_tables(design: DesignJudgement, width: int, style: Styler, only_failures: bool = False,
                  accepted: dict[int, str] | None = None, lowered: tuple[float, float] | None = None) -> str:
    """One design's points (or those failing the gate) as text, in the widest layout that fits
    ``width`` columns without cutting a number or a verdict; ``accepted`` gives the gate cell
    of a failure the run accepts (``waived``, ``known``), ``lowered`` the spec's own gate and
    the project config's lower one that replaced it.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    width
        the console's width, [terminal cells]
    style
        Styler, how the cells are styled
    only_failures
        whether only the points failing the gate are shown
    accepted
        point index -> the gate cell of a failure the run accepts, or None
    lowered
        (the spec's ``min_margin``, the config's lower one), [-], or None

    Returns
    -------
    text : str
        the tables
    """
    rows = _rows(design, only_failures)
    cells = {key: [COLUMNS[key][2](design, index) for index in rows] for key in COLUMNS}
    for position, index in enumerate(rows):
        if accepted and index in accepted:
            cells["gate"][position] = Cell(accepted[index], "yellow")
    caption = gate_caption(design, lowered)
    if design.max_creep_probability is not None:
        caption += (f", and at most {100 * design.max_creep_probability:g} % of the units built creeping "
                    "(the 95 % upper bound)")
    columns = {key: (header(), right, cells[key]) for key, (header, right, _) in COLUMNS.items()}
    if design.fidelity != "linear":   # the engine's k*, which is Z/Z0 only at linear fidelity
        columns["margin"] = ("margin\nk*", True, cells["margin"])
    tables = fitted_layout(columns, _LAYOUTS, width, style, _title(design), caption)
    if tables is not None:
        return tables
    blocks = [line + "\n" for line in title_lines(_title(design), style, width)]
    for position, index in enumerate(rows):
        verdict, gate = cells["verdict"][position], cells["gate"][position]
        heading = [Cell(_point_name(design, index) + ": "), _as_cell(verdict), Cell(", "), _as_cell(gate)]
        body = [[columns[key][0].replace("\n", " "), cells[key][position]] for key in _BLOCK_ROWS]
        blocks.append(box_table(None, body, [False, True], style, title=heading, width=width))
    blocks.extend(style(line, "dim") + "\n" for line in wrap_lines(caption, width))
    return "".join(blocks)


def gate_caption(design: DesignJudgement, lowered: tuple[float, float] | None = None) -> str:
    """``gate: stable with margin >= 1.1 (linear)``; the breakaway margin's gate where the spec
    sets one or a point fails it, the spec's own gate where the project config lowered it
    (``lowered``: the spec's, the config's), and the stable points that fail a margin, with which.

    Parameters
    ----------
    design
        DesignJudgement, a judged spec
    lowered
        (the spec's ``min_margin``, the config's lower one), [-], or None

    Returns
    -------
    text : str
        the caption
    """
    breakaway = design.min_breakaway_margin
    margins = {index: [_MARGIN_RULES[rule] for rule in failure_rule_ids(design, index) if rule in _MARGIN_RULES]
               for index in range(len(design.passed))}
    failing = [index for index, broken in margins.items() if broken]
    shown = breakaway != 1.0 or any("breakaway margin" in margins[k] for k in failing)
    caption = f"gate: stable with margin >= {design.min_margin:g}"
    caption += f" and breakaway margin >= {breakaway:g}" if shown else ""
    caption += f" ({design.fidelity}"
    caption += f"; spec asks {lowered[0]:g}, config sets {lowered[1]:g})" if lowered is not None else ")"
    if failing:
        caption += "; below it: " + ", ".join(f"{_point_name(design, k)} ({', '.join(margins[k])})" for k in failing)
    return caption


#: The margin rules, and the margin each names in the gate line.
_MARGIN_RULES = {"low-margin": "margin", "low-breakaway-margin": "breakaway margin"}


def summary_line(report: JudgeReport) -> Text:
    """The run's last line: the designs and points judged, how many passed, failed, were waived or known, by verdict, and the files that could not be read.

    Parameters
    ----------
    report
        JudgeReport, the run

    Returns
    -------
    line : Text
        rich Text, styled
    """
    counts = report.verdict_counts()
    failed = report.failed_count
    points = report.point_count
    line = Text()
    line.append(f"{len(report.designs)} design(s), {points} point(s): ")
    line.append(f"{points - failed} passed", style="green")
    line.append(", ")
    waived, known = report.adoption.accepted_counts(report) if report.adoption is not None else (0, 0)
    below = report.adoption.below_error_count(report) if report.adoption is not None else 0
    failed -= waived + known + below
    line.append(f"{failed} failed", style="bold red" if failed else "")
    if below:
        line.append(f", {below} failed below error (severity)", style="yellow")
    if waived:
        line.append(f", {waived} waived", style="yellow")
    if known:
        line.append(f", {known} known from the baseline", style="yellow")
    details = [f"{count} {verdict.value}" for verdict, count in counts.items() if count and verdict is not Verdict.STABLE]
    unstartable = sum(1 for design in report.designs for index in range(len(design.passed))
                      if "cannot-start" in failure_rule_ids(design, index))
    if unstartable:
        details.append(f"{unstartable} cannot start")
    if details:
        line.append(f" ({', '.join(details)})")
    invalid = len({p.file for p in report.problems})
    if invalid:
        line.append("; ")
        line.append(f"{invalid} input(s) could not be judged", style="bold red")
    return line


def render_text(report: JudgeReport, out: Console, err: Console, quiet: bool = False, groups: bool = False,
                units: str | None = None) -> None:
    """The problem list first, to ``err`` (what stopped a file is the first thing read); then
    the tables and summary to ``out``, and the notes to ``err``; the numbers in the unit system
    ``units`` (:mod:`hydrocreep.report.unit_systems`; None: the one in force).

    ``quiet`` shows only the failing points and why they fail (no notes, no advice), and
    nothing but the summary when all passed; ``groups`` folds each file's tables into a GitHub Actions log group.

    Parameters
    ----------
    report
        JudgeReport, the run
    out
        the rich Console of the tables and summary (standard output)
    err
        the rich Console of the problems and notes (standard error)
    quiet
        whether only the failures are shown (``--quiet``)
    groups
        whether each file's tables are a GitHub Actions log group
    units
        the unit system, or None (the one in force)
    """
    from hydrocreep.report.unit_systems import using

    with using(units):
        _render_text(report, out, err, quiet, groups)


def _render_text(report: JudgeReport, out: Console, err: Console, quiet: bool, groups: bool) -> None:
    from hydrocreep.report.workflow_log import group_commands, write_commands

    _problem_list(report, err)
    style = Styler(out.color_system is not None and not out.no_color)
    wrap = Wrapper(style, out.width)
    adoption = report.adoption
    severity = adoption.severities.of if adoption is not None else _default_severity
    notes = _cavitation_lines(report, severity) if not quiet else {}
    for design in report.designs:
        if quiet and design.all_passed:
            continue
        chunks: list[str] = []
        accepted = _accepted_cells(report, design)
        lowered = adoption.lowered_gate(design) if adoption is not None else None
        chunks.append(design_tables(design, out.width, style, only_failures=quiet, accepted=accepted, lowered=lowered))
        chunks.extend(_adoption_lines(report, design, wrap))
        chunks.extend(wrap(note, "dim") for note in notes.get(id(design), []))
        chunks.extend(wrap(line, "bold") for line in fidelity_lines(design, quiet, shown=severity))
        if severity("cannot-start") != "ignore":
            chunks.extend(wrap(line, "bold") for line in startability_lines(design, quiet))
        chunks.extend(wrap(line, "dim") for line in switch_on_lines(design, quiet))
        if design.probability_not_applicable and not quiet and severity("no-tolerances") != "ignore":
            chunks.append(wrap(f"{_note_label(severity('no-tolerances'))}: {printable(design.loaded.path)}: "
                               f"{NO_TOLERANCES_NOTE}", "dim"))
        if design.creep_probability is not None and severity("creep-probability") != "ignore":
            for index in range(len(design.creep_probability)):
                if quiet and design.passed[index]:
                    continue
                name = printable(design.loaded.spec.operating_points[index].name)
                line = f"{name}: {probability_text(design, index)}"
                chunks.append(wrap(line, "bold" if not design.probability_passed(index) else None))
        chunks.extend(_step_down_lines(design, wrap, quiet, severity))
        for index, suggestions in design.advised():
            if quiet:
                break
            passing = advice_keeps_margin(design, index)   # the advice says where the margin is lost
            shown = [advice_text(s, passing=passing) for s in suggestions if s.reaches_gate][:3]
            if shown:
                name = printable(design.loaded.spec.operating_points[index].name)
                lead = "to keep the margin" if passing else "to pass"
                chunks.append(wrap(f"{lead}, {name}: " + ("; and " if passing else "; or ").join(shown)))
        chunks.append("\n")
        opening, closing = group_commands(design.loaded.path) if groups else ("", "")
        write_commands(opening, out.file)
        out.file.write("".join(chunks))
        write_commands(closing, out.file)
    if adoption is not None and adoption.baseline is not None:
        out.file.write("".join(baseline_section(report, wrap)))
    print_wrapped(out, summary_line(report))
    _notes(report, err, quiet)


def _as_cell(value: str | Cell) -> Cell:
    return value if isinstance(value, Cell) else Cell(value)


class Wrapper:
    """A sentence as the lines of a console ``width`` wide (see :mod:`hydrocreep.report.wrapping`),
    each styled, with its newline."""

    def __init__(self, style: Styler, width: int) -> None:
        self.style, self.width = style, width

    def __call__(self, text: str, style: str | None = None) -> str:
        return "".join(self.style(line, style) + "\n" for line in wrap_lines(text, self.width))


def print_wrapped(console: Console, text: Text) -> None:
    """A sentence printed on ``console``, wrapped at its width, never inside a number.

    Parameters
    ----------
    console
        the rich Console printed on
    text
        rich Text, the sentence
    """
    for part, soft_wrap in console_parts(text, console.width):
        console.print(part, soft_wrap=soft_wrap)


def _cavitation_lines(report: JudgeReport, severity: Callable[[str], str]) -> dict[int, list[str]]:
    """The cavitation note of each point that has one, by its design's ``id`` (none when the
    run ignores the rule; ``error:`` when it makes it one)."""
    lines: dict[int, list[str]] = {}
    if severity("cavitation") == "ignore":
        return lines
    for design, index, pressure in report.cavitating_points():
        message = cavitation_note(pressure, design.loaded.spec.load.cavitation_model)
        lines.setdefault(id(design), []).append(
            f"{_note_label(severity('cavitation'))}: {printable(design.loaded.spec.operating_points[index].name)}: "
            f"{message}")
    return lines


def _default_severity(rule: str) -> str:
    """A rule's default severity (a report judged without an adoption)."""
    from hydrocreep.gate.rules import REGISTRY

    return REGISTRY[rule].severity


def _note_label(severity: str) -> str:
    """A note line's lead: ``note``, or ``error`` for a note the run's severities make one."""
    return "error" if severity == "error" else "note"


def _step_down_lines(design: DesignJudgement, wrap: Wrapper, quiet: bool,
                     severity: Callable[[str], str] = _default_severity) -> list[str]:
    """Each point's step-down floor with its conditions, and the gate's step where it fails (bold),
    each wrapped at the width by ``wrap(line, style)``."""
    lines = []
    floors = design.step_down is not None and not quiet and severity("step-down-floor") != "ignore"
    ramps = design.ramp_down is not None and not quiet and severity("ramp-down-floor") != "ignore"
    if design.loaded.spec.load.type == "throttle":   # no point has a floor or a ramp time: one line says why
        shown = " and ".join(kind for kind, on in (("step-down floor", floors), ("min ramp-down time", ramps)) if on)
        if shown:
            lines.append(wrap(f"{shown}: not given at any point (throttle load): {STEP_DOWN_REASONS['throttle']}", "dim"))
        floors = ramps = False
    for index, point in enumerate(design.loaded.spec.operating_points):
        if quiet and design.passed[index]:
            continue
        name = printable(point.name)
        never = _never_runs(design, index)
        if never and (floors or ramps):   # neither is given: one line says why
            shown = " and ".join(kind for kind, on in (("step-down floor", floors), ("min ramp-down time", ramps)) if on)
            lines.append(wrap(f"{name}: {shown} not given: {STEP_DOWN_REASONS[never]}", "dim"))
        elif floors:
            floor = step_down_floor_text(design.step_down, index, float(design.load_flows[index]),
                                         design.loaded.spec.load.cavitation_model)
            lines.append(wrap(f"{name}: {floor}", "dim"))
        if ramps and not never:
            ramp = ramp_down_text(design.ramp_down, index, float(design.load_flows[index]),
                                  design.loaded.spec.load.cavitation_model)
            lines.append(wrap(f"{name}: {ramp}", "dim"))
        if not design.step_down_passed(index) and severity("step-down") != "ignore":
            lines.append(wrap(f"{name}: {step_down_text(design, index)}", "bold"))
    return lines


def _never_runs(design: DesignJudgement, index: int) -> str:
    """Why a point has neither a step-down floor nor a ramp-down time whatever the change, where
    its rotor never runs: ``no-breakaway`` or ``invalid-friction``
    (:data:`~hydrocreep.engines.load_changes.FLOOR_REASONS`); ``""`` elsewhere."""
    reason = "" if design.step_down is None else str(design.step_down.reason[index])
    return reason if reason in ("no-breakaway", "invalid-friction") else ""


def _accepted_cells(report: JudgeReport, design: DesignJudgement) -> dict[int, str]:
    """The gate cell of each failure the run accepts: ``waived``, or ``known`` from the baseline."""
    adoption = report.adoption
    if adoption is None:
        return {}
    cells = {}
    for index in range(len(design.passed)):
        if design.passed[index]:
            continue
        if adoption.waived_point(design, index):
            cells[index] = "waived"
        elif adoption.below_error(design, index):   # its rules' severities: warnings, infos or ignored
            levels = {adoption.severities.of(rule) for rule in adoption.unwaived_rules(design, index)}
            cells[index] = next((level for level in ("warning", "info") if level in levels), "ignored")
        elif adoption.known_at(design, index):
            cells[index] = "known"
    return cells


def _adoption_lines(report: JudgeReport, design: DesignJudgement, style: Wrapper) -> list[str]:
    """A design's waived rules and why (and the rules a point still fails by), its expired and
    unused waivers."""
    from hydrocreep.report.adoption_text import expired_text, still_fails_text, unused_waiver_text, waived_text

    adoption = report.adoption
    if adoption is None:
        return []
    lines = []
    for index, point in enumerate(design.loaded.spec.operating_points):
        name = printable(point.name)
        still = still_fails_text(adoption.unwaived_rules(design, index))
        for waiver in adoption.waivers_at(design, index):
            lines.append(style(printable(f"{name}: {waived_text(waiver)}{still}"), "yellow" if not still else "bold red"))
        for expired in adoption.expired_at(design, index):
            lines.append(style(printable(f"{name}: fails: {expired_text(expired)}"), "bold red"))
    for unused in adoption.unused if not adoption.severities.ignored("unused-waiver") else []:
        if unused.spec == design.loaded.path:
            where = f"{unused.file}:{unused.line}" if unused.line else unused.file
            level = adoption.severities.of("unused-waiver")
            lines.append(style(printable(f"{level}: {where}: {unused_waiver_text(unused)}"), "yellow"))
    return lines


def baseline_section(report: JudgeReport, style: Wrapper) -> list[str]:
    """The section "against the baseline": new and worse failures, fixed ones, known ones.

    Parameters
    ----------
    report
        JudgeReport, the run
    style
        Wrapper, how the lines are styled and wrapped

    Returns
    -------
    lines : list[str]
        list of the section's lines
    """
    from hydrocreep.report.adoption_text import change_text

    adoption = report.adoption
    comparison = adoption.baseline
    new, worse, known = [], [], []
    for design in report.designs:
        for index, point in enumerate(design.loaded.spec.operating_points):
            change = comparison.changes.get((design.loaded.path, index))
            if change is None or design.passed[index]:
                continue
            label = printable(f"{design.loaded.spec.name} / {point.name} ({design.loaded.path})")
            unknown = adoption.unknown_rules(design, index)
            if not adoption.blocks(design, index):
                known.append(f"{label}: {change_text(change)}")
            elif change.state == "new" or unknown or (change.old is not None and change.old.passed):
                new.append(f"{label}: {change_text(change, unknown)}")
            else:
                worse.append(f"{label}: {change_text(change)}")
    lines = [style(f"against the baseline {printable(comparison.path)} (ratchet {comparison.ratchet:g}): "
                   f"{len(new)} new failure(s), {len(worse)} worse, {len(comparison.fixed)} fixed, "
                   f"{len(known)} known and no worse, {len(comparison.absent)} point(s) no longer judged"
                   + (f", {len(comparison.not_judged)} of files not judged in this run" if comparison.not_judged else ""),
                   "bold")]
    for title, items in (("new", new), ("worse", worse), ("known", known)):
        lines.extend(style(f"  {title}: {item}") for item in items)
    for old in comparison.fixed:
        lines.append(style(f"  fixed: {printable(f'{old.design} / {old.point} ({old.file})')}"))
    for old in comparison.absent:
        if old.passed:
            lines.append(style(f"  absent: {printable(f'{old.design} / {old.point} ({old.file})')}"))
    return [*lines, "\n"]


def render_problems(report: JudgeReport, err: Console, quiet: bool = False) -> None:
    """The list of spec problems, one per line, ``file:line: field: message``, then the files
    left out of the folders, the config read and what was not checked (not when ``quiet``).

    Parameters
    ----------
    report
        JudgeReport, the run
    err
        the rich Console of standard error
    quiet
        whether the files left out, the config and what was not checked are left out (``--quiet``)
    """
    _problem_list(report, err)
    _notes(report, err, quiet)


def _notes(report: JudgeReport, err: Console, quiet: bool) -> None:
    """The files left out of the folders, the config read and what was not checked (none when
    ``quiet``)."""
    from hydrocreep.report.not_checked import not_checked

    if quiet:
        return
    for path, why in report.skipped:
        print_wrapped(err, Text(f"note: skipped {printable(path)} ({why})", style="dim"))
    config = report.adoption.config if report.adoption is not None else None
    if config is not None:
        print_wrapped(err, Text(f"config: {printable(config.describe())}", style="dim"))
    for sentence in not_checked(report):
        print_wrapped(err, Text(f"note: {printable(sentence)}", style="dim"))


def _problem_list(report: JudgeReport, err: Console) -> None:
    """The spec problems, one a line, ``file:line: field: message`` (wrapped for a person only)."""
    if report.problems:
        for problem in report.problems:
            if read_by_a_person(err):
                print_wrapped(err, Text(printable(str(problem))))
            else:
                err.print(Text(printable(str(problem))), soft_wrap=True)
            for line in pointed_excerpt(problem):
                err.print(Text(line, style="dim"), soft_wrap=True)
        if problem_count(report.problems) > 1:
            print_wrapped(err, Text(f"{problem_count(report.problems)} problems in the input", style="bold red"))

"""What can be wrong with a spec file, said with its file, line and field."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hydrocreep.errors import HydrocreepError

__all__ = ["FieldValueError", "SpecError", "SpecProblem", "closest_name", "describe_value", "format_field", "no_point_message",
           "pointed_excerpt", "problem_count"]


def closest_name(written: str, known: list[str]) -> str | None:
    """The name of ``known`` closest in spelling to ``written`` (difflib's ratio at least 0.6,
    as for the spec's keys), if one is close enough to suggest.

    Parameters
    ----------
    written
        the name as written
    known
        the names it may have meant

    Returns
    -------
    name : str | None
        the closest; None where none is close enough
    """
    import difflib

    close = difflib.get_close_matches(written, known, n=1, cutoff=0.6)
    return close[0] if close else None


def no_point_message(point: str, names: list[str]) -> str:
    """``no operating point 'low-flw'; did you mean 'low-flow'? (the spec has 'low-flow', 'rated')``.

    Parameters
    ----------
    point
        the point's name as written
    names
        the spec's point names

    Returns
    -------
    message : str
        the message
    """
    meant = closest_name(point, names)
    hint = f"; did you mean {meant!r}?" if meant is not None else ""
    return f"no operating point {point!r}{hint} (the spec has {', '.join(map(repr, names))})"


def describe_value(value: Any) -> str:
    """A YAML value as a message shows it: ``nothing``, ``a list``, ``the boolean true``, ``'20'``.

    Parameters
    ----------
    value
        a YAML value

    Returns
    -------
    text : str
        the value as a message shows it
    """
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return repr(value)


def format_field(path: tuple[str | int, ...]) -> str:
    """``('operating_points', 0, 'load_flow')`` as ``operating_points[0].load_flow``.

    Parameters
    ----------
    path
        the field's keys and indices from the spec's root

    Returns
    -------
    text : str
        the field's dotted path
    """
    text = ""
    for part in path:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text


@dataclass(frozen=True)
class SpecProblem:
    """One mistake in a spec.

    Attributes
    ----------
    file
        path of the spec as given
    line
        1-based line of the offending key (or of its parent, for a missing key); None when
        the problem concerns the file as a whole
    field
        dotted path of the field (``transformer.pistons``); empty for the whole file
    message
        what is wrong and what is expected
    omitted
        for the last line of a capped list (``... and 21 more``), how many problems it
        stands for; 0 for a problem itself
    column
        1-based column where the problem starts on its line, when known (a YAML syntax
        error); shown as ``file:line:column``, the form editors jump to
    source_line
        the text of that line, shown under the problem with a caret at the column
    """

    file: str
    line: int | None
    field: str
    message: str
    omitted: int = 0
    column: int | None = None
    source_line: str = ""

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line is not None else self.file
        if self.line is not None and self.column is not None:
            where += f":{self.column}"
        return f"{where}: {self.field}: {self.message}" if self.field else f"{where}: {self.message}"


def pointed_excerpt(problem: SpecProblem) -> list[str]:
    """The source line of a located problem and a caret under its column, as compilers show
    them (``   10 |   pitch_radius 35 mm`` over ``      |   ^``); no lines when not known.

    Parameters
    ----------
    problem
        SpecProblem, a located problem

    Returns
    -------
    lines : list[str]
        the source line and the caret line; empty where not known
    """
    from hydrocreep.specfile.safe_text import printable

    if not problem.source_line or problem.line is None:
        return []
    shown = printable(problem.source_line[:120].expandtabs(1))
    gutter = f"{problem.line:>5} | "
    lines = [f"{gutter}{shown}"]
    if problem.column is not None and problem.column - 1 <= len(shown):
        lines.append(" " * (len(gutter) - 2) + "| " + " " * (problem.column - 1) + "^")
    return lines


class SpecError(HydrocreepError, ValueError):
    """A spec that cannot be read or validated; ``problems`` lists every mistake found."""

    def __init__(self, problems: list[SpecProblem]) -> None:
        self.problems = problems
        super().__init__("\n".join(str(p) for p in problems))


class FieldValueError(ValueError):
    """A value a validator of a whole model refuses, with the path of the field (below that
    model) it refuses, so that the problem is located at that field's line, not the model's:
    the load's type and a point's tank pressure are checked together by the spec, and the
    problem is the point's."""

    def __init__(self, path: tuple[str | int, ...], message: str) -> None:
        self.path, self.message = path, message
        super().__init__(f"{format_field(path)}: {message}")


def problem_count(problems: list[SpecProblem]) -> int:
    """How many problems a list reports: a line standing for omitted ones counts as those.

    Parameters
    ----------
    problems
        list of SpecProblem

    Returns
    -------
    count : int
        the number of problems, [-]
    """
    return sum(problem.omitted or 1 for problem in problems)

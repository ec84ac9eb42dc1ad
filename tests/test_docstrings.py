"""Every public function of the documented packages says its inputs and outputs with their units.

A public function or method (its name and the names of the classes around it do not start with
``_``) has a numpydoc ``Parameters`` section that names each parameter of its signature (not
``self``/``cls``; ``*args``/``**kwargs`` by their names) and no other, and a ``Returns`` section
(``Yields`` for a generator) when its return annotation is not ``None``, each entry named
(``Z : creep index (Eq. 25), [-]``: the documentation site shows the name in a column of its own).
A property needs neither: its one-line docstring says the quantity and its unit. The sections are
read with griffe's numpy parser, the one the documentation site (mkdocs.yml, mkdocstrings) renders
them with.

The packages grow in ``DOCUMENTED`` as they are written; the files of a documented package left
out are named in ``LEFT_OUT`` with why.
"""

from __future__ import annotations

import ast
import functools
import logging
from pathlib import Path

import pytest
from griffe import Docstring, DocstringSection, DocstringSectionKind

PACKAGE = Path(__file__).resolve().parent.parent / "hydrocreep"

# the sub-packages of hydrocreep/ (or its top-level modules, by file name) whose public functions are
# documented so
DOCUMENTED = ("model", "engines", "specfile", "studies", "gate", "api.py", "errors.py", "verification", "report",
              "cli")

# file relative to hydrocreep/ -> why its docstrings are not held to the rule yet (none is now)
LEFT_OUT: dict[str, str] = {}

FunctionNode = ast.FunctionDef | ast.AsyncFunctionDef
_PROPERTY_DECORATORS = {"property", "functools.cached_property", "cached_property"}


def _decorators(node: FunctionNode) -> set[str]:
    return {ast.unparse(decorator) for decorator in node.decorator_list}


def _is_property(node: FunctionNode) -> bool:
    decorators = _decorators(node)
    return bool(decorators & _PROPERTY_DECORATORS) or any(d.endswith((".setter", ".deleter")) for d in decorators)


def _is_generator(node: FunctionNode) -> bool:
    """Whether the function's own body yields (a nested function's yield is not its own)."""

    def visit(parent: ast.AST) -> bool:
        for child in ast.iter_child_nodes(parent):
            if isinstance(child, ast.Yield | ast.YieldFrom):
                return True
            if not isinstance(child, FunctionNode | ast.Lambda | ast.ClassDef) and visit(child):
                return True
        return False

    return visit(node)


def _parameter_names(node: FunctionNode, in_class: bool) -> list[str]:
    """The names a Parameters section gives: the signature's, without self/cls, stars kept."""
    arguments = node.args
    positional = [*arguments.posonlyargs, *arguments.args]
    if in_class and "staticmethod" not in _decorators(node) and positional:
        positional = positional[1:]
    names = [argument.arg for argument in (*positional, *arguments.kwonlyargs)]
    if arguments.vararg is not None:
        names.append("*" + arguments.vararg.arg)
    if arguments.kwarg is not None:
        names.append("**" + arguments.kwarg.arg)
    return names


def _public_functions(tree: ast.Module) -> list[tuple[str, FunctionNode, bool]]:
    """(qualified name, node, defined in a class) of each public function and method of a module.

    ``typing.overload`` stubs are left to their implementation, whose docstring covers them.
    """
    found: list[tuple[str, FunctionNode, bool]] = []

    def visit(body: list[ast.stmt], classes: list[str]) -> None:
        for node in body:
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                visit(node.body, [*classes, node.name])
            elif isinstance(node, FunctionNode) and not node.name.startswith("_"):
                if _decorators(node) & {"overload", "typing.overload"}:
                    continue
                found.append((".".join([*classes, node.name]), node, bool(classes)))

    visit(tree.body, [])
    return found


def _sections(text: str) -> list[DocstringSection]:
    """The numpydoc sections of a docstring, as griffe reads them (its log, which matches the names to a
    signature this parser is not given, held back)."""
    log = logging.getLogger("griffe")
    disabled, log.disabled = log.disabled, True
    try:
        return Docstring(text).parse("numpy")
    finally:
        log.disabled = disabled


def _problems(node: FunctionNode, in_class: bool) -> list[str]:
    """What the docstring of one function lacks (empty when it says everything the rule asks)."""
    if _is_property(node):
        return [] if ast.get_docstring(node) else ["no docstring"]
    text = ast.get_docstring(node)
    if not text:
        return ["no docstring"]
    sections = {section.kind: section for section in _sections(text)}
    problems = []
    wanted = _parameter_names(node, in_class)
    if wanted:
        section = sections.get(DocstringSectionKind.parameters)
        named = [parameter.name for parameter in section.value] if section is not None else []
        missing = [name for name in wanted if name not in named and name.lstrip("*") not in named]
        extra = [name for name in named if name not in wanted and "*" + name not in wanted and "**" + name not in wanted]
        if section is None:
            problems.append("no Parameters section")
        if section is not None and missing:
            problems.append("Parameters misses " + ", ".join(missing))
        if extra:
            problems.append("Parameters names what the signature does not: " + ", ".join(extra))
        bare = [parameter.name for parameter in section.value if not parameter.description.strip()] if section else []
        if bare:   # the text after "name :" is the type's slot: the docs site's Description column stays empty
            problems.append("Parameters without a description under the name: " + ", ".join(bare))
    returns = node.returns is not None and ast.unparse(node.returns) not in {"None", "'None'"}
    if returns:
        kind = DocstringSectionKind.yields if _is_generator(node) else DocstringSectionKind.returns
        if kind not in sections:
            problems.append(f"no {kind.value.capitalize()} section")
        else:
            unnamed = [entry.annotation for entry in sections[kind].value if not entry.name]
            problems += [f"{kind.value.capitalize()} entry without a name: {entry}" for entry in unnamed]
            bare = [entry.name for entry in sections[kind].value if entry.name and not entry.description.strip()]
            problems += [f"{kind.value.capitalize()} entry without a description under it: {name}" for name in bare]
    return problems


@functools.cache
def _documented() -> dict[str, list[str]]:
    """'module::qualified name' -> its problems, for every public function of DOCUMENTED."""
    result: dict[str, list[str]] = {}
    for package in DOCUMENTED:
        paths = [PACKAGE / package] if package.endswith(".py") else sorted((PACKAGE / package).glob("*.py"))
        for path in paths:
            module = path.relative_to(PACKAGE).as_posix()
            if module in LEFT_OUT:
                continue
            tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
            for name, node, in_class in _public_functions(tree):
                result[f"{module}::{name}"] = _problems(node, in_class)
    return result


def _problems_of(source: str) -> list[str]:
    ((_, node, in_class),) = _public_functions(ast.parse(source))
    return _problems(node, in_class)


def test_the_checker_finds_a_missing_parameter_and_a_missing_returns() -> None:
    source = (
        "def f(a: float, *rest: float, b: int = 1, **options: str) -> float:\n"
        '    """Sum.\n\n    Parameters\n    ----------\n    a\n        first, [m]\n    *rest\n        others, [m]\n    """\n'
    )
    assert _problems_of(source) == ["Parameters misses b, **options", "no Returns section"]


def test_the_checker_accepts_a_complete_docstring_and_a_generator_s_yields() -> None:
    source = (
        "class C:\n    def f(self, a: float, b: float) -> Iterator[float]:\n"
        '        """Steps.\n\n        Parameters\n        ----------\n        a, b\n            ends, [m]\n\n'
        '        Yields\n        ------\n        x : float\n            a step, [m]\n        """\n        yield a\n'
    )
    assert _problems_of(source) == []


def test_the_checker_finds_a_parameter_the_signature_does_not_have() -> None:
    source = 'def f(a: float) -> None:\n    """Do.\n\n    Parameters\n    ----------\n    a, b\n        x, [m]\n    """\n'
    assert _problems_of(source) == ["Parameters names what the signature does not: b"]


def test_every_documented_package_exists() -> None:
    """A misspelt or moved package or module would leave its functions unchecked without a word."""
    assert [name for name in DOCUMENTED if not (PACKAGE / name).exists()] == []


def test_every_left_out_file_exists() -> None:
    """A file renamed or removed leaves the list, so the list stays true."""
    assert [name for name in LEFT_OUT if not (PACKAGE / name).is_file()] == []


@pytest.mark.parametrize("function", sorted(_documented()))
def test_public_function_documents_parameters_and_returns(function: str) -> None:
    assert _documented()[function] == []


def test_the_checker_wants_each_returned_quantity_named() -> None:
    source = 'def f() -> float:\n    """Get.\n\n    Returns\n    -------\n    omega_min / omega_0 : ratio, [-]\n    """\n'
    assert _problems_of(source) == ["Returns entry without a name: omega_min / omega_0 : ratio, [-]"]


def test_the_checker_wants_a_description_under_each_name_not_in_the_type_slot() -> None:
    """``name : text`` puts the text where numpydoc (and the docs site) reads a type: the site's
    Description column was empty on 559 of 612 rows before the house style put it below the name."""
    source = ('def f(a: float) -> float:\n    """Get.\n\n    Parameters\n    ----------\n    a : first, [m]\n\n'
              '    Returns\n    -------\n    x : float\n    """\n')
    assert _problems_of(source) == ["Parameters without a description under the name: a",
                                    "Returns entry without a description under it: x"]


def _command_docstrings() -> dict[str, str]:
    """'module::command' -> the docstring, of every function of cli/ made a subcommand by ``_command``."""
    found = {}
    for path in sorted((PACKAGE / "cli").glob("*.py")):
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, FunctionNode) and any(ast.unparse(d).startswith("_command(") for d in node.decorator_list):
                found[f"{path.name}::{node.name}"] = ast.get_docstring(node, clean=False) or ""
    return found


def test_the_cli_has_commands_to_check() -> None:
    assert "judge.py::judge" in _command_docstrings()


@pytest.mark.parametrize("command", sorted(_command_docstrings()))
def test_a_command_s_help_ends_before_its_sections(command: str) -> None:
    """typer prints a command's docstring as its ``--help`` up to a form feed (click's rule): the
    numpydoc sections, for the reader of the code, come after one, so the help stays the text
    written for the user."""
    text = _command_docstrings()[command]
    heading = text.find("Parameters\n")
    assert heading == -1 or "\f" in text[:heading]

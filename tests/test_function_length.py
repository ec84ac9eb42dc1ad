"""Functions short enough to read at once: no body longer than 60 lines.

A body is counted from its first statement after the docstring to its last line, so a long
docstring (units, the paper's equation numbers) costs nothing. Each exception is named below with
why it stays long.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "hydrocreep"
MAX_BODY_LINES = 60

# (module relative to hydrocreep/, qualified function name) -> why its body stays longer
ALLOWED: dict[tuple[str, str], str] = {
    ("engines/dop853.py", "solve"): (
        "the Dormand-Prince step written out as scipy's: one loop a reader follows against the paper's tableau"
    ),
}


def _body_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """Lines from the first statement after the docstring to the end of the function."""
    body = node.body
    if (
        len(body) > 1
        and isinstance(body[0], ast.Expr)
        and isinstance(body[0].value, ast.Constant)
        and isinstance(body[0].value.value, str)
    ):
        body = body[1:]
    end = node.end_lineno if node.end_lineno is not None else body[-1].lineno
    return end - body[0].lineno + 1


def _functions(tree: ast.Module) -> list[tuple[str, ast.FunctionDef | ast.AsyncFunctionDef]]:
    """Every function and method of a module, with its qualified name (Class.method, outer.inner)."""
    found: list[tuple[str, ast.FunctionDef | ast.AsyncFunctionDef]] = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                name = prefix + child.name
                found.append((name, child))
                visit(child, name + ".")
            elif isinstance(child, ast.ClassDef):
                visit(child, prefix + child.name + ".")
            else:
                visit(child, prefix)

    visit(tree, "")
    return found


@functools.cache
def _lengths() -> dict[tuple[str, str], int]:
    """The body length of every function of the package, by (module, qualified name)."""
    lengths: dict[tuple[str, str], int] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        module = path.relative_to(PACKAGE).as_posix()
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for name, node in _functions(tree):
            lengths[(module, name)] = _body_lines(node)
    return lengths


def test_body_lines_counts_from_after_the_docstring() -> None:
    source = 'def f():\n    """Doc.\n\n    More.\n    """\n    a = 1\n\n    return a\n'
    ((_, node),) = _functions(ast.parse(source))
    assert _body_lines(node) == 3


def test_no_function_is_longer_than_60_lines() -> None:
    too_long = {key: n for key, n in _lengths().items() if n > MAX_BODY_LINES and key not in ALLOWED}
    assert not too_long, "functions longer than 60 lines (split them or name them in ALLOWED): " + ", ".join(
        f"{module} {name} ({n} lines)" for (module, name), n in sorted(too_long.items())
    )


@pytest.mark.parametrize("key", sorted(ALLOWED))
def test_each_exception_is_still_long(key: tuple[str, str]) -> None:
    """An exception that got short (or went away) leaves the list, so the list stays true."""
    assert _lengths().get(key, 0) > MAX_BODY_LINES, f"{key} is no longer over 60 lines: remove it from ALLOWED"

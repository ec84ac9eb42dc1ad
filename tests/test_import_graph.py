"""The package's import graph has no cycles, imports inside functions and type-only imports
included (either still ties the two modules together: neither can be read, tested or moved alone)."""

from __future__ import annotations

import ast
from pathlib import Path

import hydrocreep

PACKAGE = Path(hydrocreep.__file__).parent


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(tree: ast.AST) -> list[ast.AST]:
    """Every import statement of a module: at its top, inside functions, and under ``if
    TYPE_CHECKING:`` (a type-only import still ties the two modules for a reader and a checker)."""
    return [node for node in ast.walk(tree) if isinstance(node, (ast.Import, ast.ImportFrom))]


def import_graph() -> dict[str, set[str]]:
    """Each module of the package and the package modules it imports anywhere in its body."""
    files = {_module_name(path): path for path in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in files.items():
        found: set[str] = set()
        for node in _imports(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                found.update(alias.name for alias in node.names if alias.name in files)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                if node.module in files:
                    found.add(node.module)
                found.update(f"{node.module}.{alias.name}" for alias in node.names
                             if f"{node.module}.{alias.name}" in files)
        # a package's own __init__ is imported before any of its modules: not an edge of interest
        graph[name] = {other for other in found if other != name and other != "hydrocreep"}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in sorted(graph.get(node, ())):
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def test_the_graph_sees_imports_inside_functions() -> None:
    graph = import_graph()
    # hydrocreep.gate.judge imports hydrocreep.specfile.coercion only inside functions
    assert "hydrocreep.specfile.models" in graph["hydrocreep.specfile.loader"]
    assert any("hydrocreep.specfile.coercion" in edges for edges in graph.values())


def test_a_cycle_would_be_found() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_cycles() -> None:
    assert cycles(import_graph()) == []


#: The layers, lowest first: a module imports only from its own layer or the ones before it.
LAYERS = ("hydrocreep.errors", "hydrocreep.model", "hydrocreep.specfile", "hydrocreep.engines", "hydrocreep.studies",
          "hydrocreep.gate", "hydrocreep.verification", "hydrocreep.report", "hydrocreep.cli", "hydrocreep.api", "hydrocreep.__main__")


def layer(module: str) -> int:
    """The rank of a module's layer in :data:`LAYERS` (the package's ``__init__``, whose entry points
    are found on first use, stands above them all)."""
    if module == "hydrocreep":
        return len(LAYERS)
    for rank, prefix in enumerate(LAYERS):
        if module == prefix or module.startswith(prefix + "."):
            return rank
    raise AssertionError(f"{module} is in no layer")


def _edges(type_only: bool) -> set[tuple[str, str]]:
    """(importer, imported) of every import in the package's modules: those made at run time (at
    a module's top or inside a function), or those under ``if TYPE_CHECKING:`` alone."""
    files = {_module_name(path): path for path in PACKAGE.rglob("*.py")}
    edges = set()
    for name, path in files.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        typing_only = {id(node) for block in ast.walk(tree) if isinstance(block, ast.If)
                       and ast.unparse(block.test) in ("TYPE_CHECKING", "typing.TYPE_CHECKING")
                       for statement in block.body for node in ast.walk(statement)}
        for node in _imports(tree):
            if (id(node) in typing_only) != type_only:
                continue
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif node.level == 0 and node.module:
                targets = [node.module] + [f"{node.module}.{alias.name}" for alias in node.names]
            else:
                targets = []
            # the package's own __init__ (its __version__) is imported before any of its modules
            edges.update((name, t) for t in targets if t in files and t not in ("hydrocreep", name))
    return edges


def _upward(edges: set[tuple[str, str]]) -> list[str]:
    return sorted(f"{a} -> {b}" for a, b in edges if layer(b) > layer(a))


def test_the_layer_test_sees_an_import_from_a_later_layer() -> None:
    assert _upward({("hydrocreep.model.creep", "hydrocreep.report.display")}) == [
        "hydrocreep.model.creep -> hydrocreep.report.display"]
    assert _upward({("hydrocreep.report.display", "hydrocreep.model.creep")}) == []
    assert ("hydrocreep.studies.sweep", "hydrocreep.model.parameters") in _edges(type_only=False)


def test_no_module_imports_from_a_later_layer() -> None:
    """Imports at a module's top and inside functions alike."""
    assert _upward(_edges(type_only=False)) == []


def test_no_type_only_import_reaches_a_later_layer() -> None:
    assert _upward(_edges(type_only=True)) == []


def test_the_top_level_holds_only_the_faces_and_the_layers() -> None:
    top = {path.name for path in PACKAGE.iterdir() if path.suffix == ".py"}
    assert top == {"__init__.py", "__main__.py", "api.py", "errors.py"}
    packages = {path.name for path in PACKAGE.iterdir() if (path / "__init__.py").is_file()}
    assert packages == {prefix.split(".")[1] for prefix in LAYERS if "__" not in prefix} - {"errors", "api"}

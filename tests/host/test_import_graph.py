"""The modules of the host package import each other in one direction only: no cycles.

Every import counts, wherever it is written (module level, inside a function, under
TYPE_CHECKING), because a cycle hidden in a function or a type annotation still ties two
layers together. `from cdra.bus import protocol` is an edge to the module cdra.bus.protocol,
`from cdra.bus import ArmBus` one to the package cdra.bus (its __init__); importing a module
also runs its parents' __init__, which is not counted (every module would otherwise be in a
cycle with its package).
"""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path

import cdra

PACKAGE_DIR = Path(cdra.__file__).parent


def _module_name(path: Path) -> str:
    parts = ("cdra", *path.relative_to(PACKAGE_DIR).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:  # its parent is a module, not a package: a name in it
        return False


def _imports(path: Path, name: str) -> set[str]:
    """The cdra modules that the module `name` (file `path`) imports."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{anchor}.{base}" if base else anchor
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                out.add(sub if sub.startswith("cdra.") and _is_module(sub) else base)
    return {m for m in out if m == "cdra" or m.startswith("cdra.")} - {name}


def import_graph() -> dict[str, set[str]]:
    paths = {_module_name(p): p for p in sorted(PACKAGE_DIR.rglob("*.py"))}
    return {name: _imports(path, name) & set(paths) for name, path in paths.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_every_kind_of_import_is_an_edge(tmp_path: Path) -> None:
    source = tmp_path / "layer.py"
    source.write_text(
        "from typing import TYPE_CHECKING\n"
        "import numpy\n"
        "from cdra.bus import protocol, ArmBus\n"
        "if TYPE_CHECKING:\n"
        "    from cdra.bus.connection import ArmBus\n"
        "def f():\n"
        "    from cdra import sim\n"
        "    import cdra.bus.errors\n"
    )
    assert _imports(source, "cdra.layer") == {
        "cdra.bus",
        "cdra.bus.protocol",
        "cdra.bus.connection",
        "cdra.sim",
        "cdra.bus.errors",
    }


def test_cycles_are_found() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_host_package_has_no_import_cycles() -> None:
    assert cycles(import_graph()) == []

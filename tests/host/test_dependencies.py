"""Every third-party package the tree imports is declared in a pyproject.toml of the repository.

`make setup` installs only what those files declare, into the checkout's .venv, so an import of a
package declared nowhere fails there; this test says which one, and where it is imported, before
anything else trips over it. It also keeps the optional parts of python-can the sims need.
"""

from __future__ import annotations

import ast
import importlib.metadata
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _tracked(pattern: str) -> list[Path]:
    try:
        out = subprocess.run(["git", "ls-files", "-z", "--", pattern], cwd=ROOT, capture_output=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [ROOT / p for p in out.stdout.decode().split("\0") if p]


def _top_level_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def _local_modules(files: list[Path]) -> set[str]:
    """Modules of the repository itself: every .py file's stem and every folder holding one."""
    names = {p.stem for p in files}
    names.update(parent.name for p in files for parent in p.relative_to(ROOT).parents if parent.name)
    return names


def _requirement_name(requirement: str) -> str:
    return re.split(r"[\s\[<>=!~;]", requirement, maxsplit=1)[0]


def _normalise(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _declared() -> dict[str, str]:
    """Normalised distribution name -> the requirement as written, from every pyproject.toml."""
    declared: dict[str, str] = {}
    for pyproject in _tracked("*pyproject.toml"):
        doc = tomllib.loads(pyproject.read_text(encoding="utf-8"))
        project = doc.get("project", {})
        requirements = list(project.get("dependencies", []))
        for extra in project.get("optional-dependencies", {}).values():
            requirements += extra
        requirements += doc.get("build-system", {}).get("requires", [])
        declared.update({_normalise(_requirement_name(r)): r for r in requirements})
        if "name" in project:
            declared[_normalise(project["name"])] = project["name"]
    return declared


def test_every_imported_package_is_declared() -> None:
    files = _tracked("*.py")
    local = _local_modules(files)
    distributions = importlib.metadata.packages_distributions()
    declared = _declared()
    undeclared: list[str] = []
    for path in files:
        for module in sorted(_top_level_imports(path)):
            if module in sys.stdlib_module_names or module in local or module == "__future__":
                continue
            names = distributions.get(module)
            if not names:
                undeclared.append(f"{path.relative_to(ROOT)}: {module} (not installed: declare it)")
            elif not any(_normalise(n) in declared for n in names):
                undeclared.append(f"{path.relative_to(ROOT)}: {module} (from {', '.join(names)}, declared nowhere)")
    assert not undeclared, "imports of packages no pyproject.toml declares:\n" + "\n".join(undeclared)


def test_python_can_keeps_the_extras_the_sims_need() -> None:
    """udp_multicast needs msgpack (extra multicast), slcan and serial adapters pyserial (serial)."""
    requirement = _declared().get("python-can", "")
    extras = re.search(r"\[([^\]]*)\]", requirement)
    assert extras, f"python-can is declared without extras: {requirement!r}"
    assert {"multicast", "serial"} <= {e.strip() for e in extras.group(1).split(",")}

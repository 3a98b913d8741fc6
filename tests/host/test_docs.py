"""The documentation stays true: docs/arm-file.md shows the shipped prototype, every command on
docs/cli.md prints what the page says it prints, and the repository stands alone: its files cite
only its own files (and the docs pages and headings they cite exist) and the thesis, never a file
or a path of some machine outside the tree."""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml

from cdra_arm import arm_file

REPO = Path(__file__).resolve().parents[2]
DOCS = REPO / "docs"
NUMBER = re.compile(r"([-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)")


def code_blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_arm_file_page_shows_the_shipped_prototype() -> None:
    block = code_blocks((DOCS / "arm-file.md").read_text(), "yaml")[0]
    shown = arm_file.parse(yaml.safe_load(block))
    shipped = arm_file.load()
    assert (shown.name, shown.modules, shown.tool, shown.gravity) == (
        shipped.name,
        shipped.modules,
        shipped.tool,
        shipped.gravity,
    )


def console_examples() -> list[tuple[str, str]]:
    """(command, expected output) pairs of the console blocks of docs/cli.md."""
    out: list[tuple[str, str]] = []
    for block in code_blocks((DOCS / "cli.md").read_text(), "console"):
        for chunk in re.split(r"^\$ ", block, flags=re.M)[1:]:
            command, _, expected = chunk.partition("\n")
            out.append((command, expected.rstrip("\n")))
    return out


def same_json(a: Any, b: Any) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_json(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same_json(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float | int) and isinstance(b, float | int) and type(a) is not bool:
        return math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-8)
    return a == b


def same_text(got: str, expected: str) -> bool:
    """Equal but for numbers, which may differ by one unit in their last printed digit."""
    g, e = NUMBER.split(got), NUMBER.split(expected)
    if len(g) != len(e):
        return False
    for i, (x, y) in enumerate(zip(g, e, strict=True)):
        if i % 2 == 0:
            if x != y:
                return False
        else:
            decimals = len(y.split(".")[1]) if "." in y and "e" not in y.lower() else 0
            if not math.isclose(float(x), float(y), rel_tol=1e-6, abs_tol=1.01 * 10.0**-decimals):
                return False
    return True


def same_output(got: str, expected: str) -> bool:
    got_lines, expected_lines = got.rstrip("\n").split("\n"), expected.split("\n")
    if len(got_lines) != len(expected_lines):
        return False
    for g, e in zip(got_lines, expected_lines, strict=True):
        if e.startswith("{"):
            if not same_json(json.loads(g), json.loads(e)):
                return False
        elif not same_text(g, e):
            return False
    return True


def test_cli_page_examples_print_what_the_page_shows() -> None:
    examples = console_examples()
    assert len(examples) >= 10
    last = 0
    # The page's `cdra` is the one of the interpreter running the tests (its environment's bin/),
    # whether or not that environment is active in the shell.
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    for command, expected in examples:
        if command == "echo $?":
            assert expected == str(last), "exit code of the command before '$ echo $?'"
            continue
        r = subprocess.run(["bash", "-c", command], capture_output=True, text=True, timeout=120, check=False, env=env)
        last = r.returncode
        assert same_output(r.stdout + r.stderr, expected), f"$ {command}\n{r.stdout}{r.stderr}"


@pytest.mark.parametrize("page", ["cli.md", "arm-file.md"])
def test_pages_exist_and_name_the_units(page: str) -> None:
    text = (DOCS / page).read_text()
    assert "mm" in text and "rad" in text


# What no tracked file may cite: a notes file, a shared folder outside the tree, or an absolute path of
# a build machine (the home folders, root's, a workspace). Runtime defaults such as /tmp/cdra-sim-UID
# are not citations and are not matched. (The character classes keep these patterns from matching the
# text of this file.)
NOTES_FILE = re.compile(r"\bnotes[.]md\b")
SHARED_FOLDER = re.compile(r"(?<![\w.-])shared[/]")
MACHINE_PATH = re.compile(r"(?<![\w.~-])/(?:work|root|home|Users)[/]")
DOCS_PAGE = re.compile(r"\bdocs/[a-z0-9-]+[.]md\b")
# `docs/PAGE.md, "Heading"`: how comments cite a section of a page (kept on one line).
DOCS_HEADING = re.compile(r"\b(docs/[a-z0-9-]+[.]md)`?,\s*\"([^\"\n]+)\"")


def tracked_text_files() -> dict[str, list[str]]:
    """The lines of every file `git ls-files` lists (so nothing under .git), but binary files."""
    if not (REPO / ".git").exists():
        pytest.skip("not a git checkout: no tracked files to check")
    listing = subprocess.run(["git", "-C", str(REPO), "ls-files", "-z"], capture_output=True, check=True)
    files: dict[str, list[str]] = {}
    for name in filter(None, listing.stdout.decode().split("\0")):
        path = REPO / name
        if not path.is_file():
            continue  # deleted in the work tree, or a submodule
        data = path.read_bytes()
        if b"\0" not in data:
            files[name] = data.decode("utf-8", errors="replace").splitlines()
    assert "tests/host/test_docs.py" in files and "docs/conventions.md" in files, "git ls-files found too little"
    return files


def markdown_headings(path: Path) -> set[str]:
    text = re.sub(r"^```.*?^```", "", path.read_text(), flags=re.S | re.M)  # not the comments of code blocks
    return {heading.strip() for heading in re.findall(r"^#+ (.+)$", text, flags=re.M)}


def test_no_file_cites_anything_outside_the_repository() -> None:
    files = tracked_text_files()
    patterns = {"a notes file": NOTES_FILE, "an absolute path of a machine": MACHINE_PATH}
    if not any("shared" in Path(name).parts[:-1] for name in files):
        patterns["a shared folder outside the tree"] = SHARED_FOLDER
    found = []
    for name, lines in files.items():
        for number, line in enumerate(lines, 1):
            kinds = [kind for kind, pattern in patterns.items() if pattern.search(line)]
            if kinds:
                found.append(f"{name}:{number}: {', '.join(kinds)}: {line.strip()}")
    assert not found, "cite the repository's docs/ and the thesis (by section) instead:\n" + "\n".join(found)


def test_cited_docs_pages_and_headings_exist() -> None:
    files = tracked_text_files()
    missing = []
    cited = 0
    for name, lines in files.items():
        for number, line in enumerate(lines, 1):
            for page in DOCS_PAGE.findall(line):
                cited += 1
                if not (REPO / page).is_file():
                    missing.append(f"{name}:{number}: no page {page}")
            for page, heading in DOCS_HEADING.findall(line):
                path = REPO / page
                if path.is_file() and heading not in markdown_headings(path):
                    missing.append(f"{name}:{number}: {page} has no heading {heading!r}")
    assert cited > 0
    assert not missing, "\n".join(missing)

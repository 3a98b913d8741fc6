"""The documentation stays true: docs/arm-file.md shows the shipped prototype, and
every command on docs/cli.md prints what the page says it prints."""

from __future__ import annotations

import json
import math
import re
import subprocess
from pathlib import Path
from typing import Any

import pytest
import yaml

from cdra_arm import arm_file

DOCS = Path(__file__).resolve().parents[2] / "docs"
NUMBER = re.compile(r"([-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)")


def code_blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_arm_file_page_shows_the_shipped_prototype() -> None:
    block = code_blocks((DOCS / "arm-file.md").read_text(), "yaml")[0]
    shown = arm_file.parse(yaml.safe_load(block))
    shipped = arm_file.load()
    assert (shown.name, shown.modules, shown.tool) == (shipped.name, shipped.modules, shipped.tool)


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
    for command, expected in examples:
        if command == "echo $?":
            assert expected == str(last), "exit code of the command before '$ echo $?'"
            continue
        r = subprocess.run(["bash", "-c", command], capture_output=True, text=True, timeout=120, check=False)
        last = r.returncode
        assert same_output(r.stdout + r.stderr, expected), f"$ {command}\n{r.stdout}{r.stderr}"


@pytest.mark.parametrize("page", ["cli.md", "arm-file.md"])
def test_pages_exist_and_name_the_units(page: str) -> None:
    text = (DOCS / page).read_text()
    assert "mm" in text and "rad" in text

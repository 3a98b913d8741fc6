#!/usr/bin/env python3
"""Generates a C++ header holding Table 3.1 of the thesis as cdra::generated::kTable31.

tests/data/table_3_1.yaml is the one copy of the table (the host tests read it
too); this turns it into constexpr rows for the C++ tests. Usage:
gen_table_3_1_header.py TABLE_FILE OUTPUT_HEADER
"""

from __future__ import annotations

import sys
from pathlib import Path

import yaml
from cpp_header import header_text, write_if_changed

from cdra_arm import arm_file

# The columns of the table, in order, with their cable counts: the modules of the thesis
# prototype the table was computed for.
MODULE_CABLES = {name: len(m.base) for name, m in arm_file.load().modules.items()}
LENGTH_COUNT = sum(MODULE_CABLES.values())


def numbers(values: object, count: int, what: str) -> list[float]:
    ok = isinstance(values, list) and len(values) == count
    if not ok or not all(isinstance(x, int | float) and not isinstance(x, bool) for x in values):
        raise ValueError(f"{what}: expected {count} numbers, got {values!r}")
    return [float(x) for x in values]


def row(name: str, entry: dict) -> tuple[list[float], list[float]]:
    """The 12 numbers of the 3x4 top of T_OF, row by row, and the 14 lengths, shoulder first."""
    pose_rows = entry["pose"]
    if not isinstance(pose_rows, list) or len(pose_rows) != 3:
        raise ValueError(f"pose ({name}): expected the 3 rows of the top of T_OF")
    pose = [x for i, r in enumerate(pose_rows) for x in numbers(r, 4, f"pose ({name}) row {i + 1}")]
    lengths = [x for m, n in MODULE_CABLES.items() for x in numbers(entry["lengths"][m], n, f"pose ({name}) {m}")]
    return pose, lengths


def array(values: list[float]) -> str:
    return "{" + ", ".join(repr(x) for x in values) + "}"


def body_lines(rows: dict[str, tuple[list[float], list[float]]]) -> list[str]:
    out = [
        "// A pose of Table 3.1: the 3x4 top of T_OF row by row (rotation to four",
        f"// decimals, position mm) and the {LENGTH_COUNT} cable lengths (mm; shoulder 1-6,",
        "// elbow 1-2, wrist 1-6).",
        "struct Table31Row {",
        "  double pose[12];",
        f"  double lengths[{LENGTH_COUNT}];",
        "};",
        "",
        f"inline constexpr Table31Row kTable31[{len(rows)}] = {{",
    ]
    for name, (pose, lengths) in rows.items():
        out += [f"    // pose ({name})", f"    {{{array(pose)},", f"     {array(lengths)}}},"]
    return [*out, "};"]


def main() -> int:
    table_path, out_path = Path(sys.argv[1]), Path(sys.argv[2])
    try:
        poses = yaml.safe_load(table_path.read_text())["poses"]
        rows = {str(name): row(name, entry) for name, entry in poses.items()}
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as e:
        print(f"gen_table_3_1_header: {table_path}: {e}", file=sys.stderr)
        return 2
    summary = "Table 3.1 of the thesis (§3.4.1): tool poses and their cable lengths."
    write_if_changed(
        out_path, header_text("tools/gen_table_3_1_header.py", table_path, summary, out_path, [], body_lines(rows))
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())

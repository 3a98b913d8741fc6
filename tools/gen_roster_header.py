"""Generates a C++ header holding the module roster as cdra::generated::kRoster.

arm/roster.yaml is the one declaration of the arm's modules (names, chain order, default
node ids); this turns it into constexpr data for the firmware and the sim. Usage:
gen_roster_header.py OUTPUT_HEADER
"""

from __future__ import annotations

import sys
from pathlib import Path

from cpp_header import header_text, write_if_changed

from cdra_arm import roster


def body_lines(modules: tuple[roster.RosterModule, ...]) -> list[str]:
    out = [
        "// A module of the arm: its name (as in arm files, truth files and on the",
        "// command line) and the default node id of its controller. Its index in",
        "// kRoster is its core::ModuleIndex; its role code (0x2000 sub 3) is that",
        "// index plus 1.",
        "struct RosterModule {",
        "  const char* name;",
        "  int node_id;",
        "};",
        "",
        f"inline constexpr int kRosterSize = {len(modules)};",
        "inline constexpr RosterModule kRoster[kRosterSize] = {",
    ]
    out += [f'    {{"{m.name}", {m.node_id}}},' for m in modules]
    return [*out, "};"]


def main() -> int:
    out_path = Path(sys.argv[1])
    summary = "The modules of the arm in chain order, with their default node ids."
    text = header_text(
        "tools/gen_roster_header.py", roster.ROSTER_FILE, summary, out_path, [], body_lines(roster.MODULES)
    )
    write_if_changed(out_path, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

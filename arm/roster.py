"""The module roster (roster.yaml): the modules of an arm in chain order, their joints and
default node ids, and the role code each reports."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml

ROSTER_FILE = Path(__file__).with_name("roster.yaml")
FORMAT = "cdra-roster/1"


@dataclass(frozen=True)
class RosterModule:
    name: str
    joint: str  # "spherical" or "revolute"
    node_id: int  # the default CANopen node id of its controller
    role: int  # the role code it reports (0x2000 sub 3): its position in the roster plus 1


def load(path: Path = ROSTER_FILE) -> tuple[RosterModule, ...]:
    doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    if doc.get("format") != FORMAT:
        raise ValueError(f"{path}: expected format {FORMAT!r}")
    return tuple(
        RosterModule(str(m["name"]), str(m["joint"]), int(m["node_id"]), role)
        for role, m in enumerate(doc["modules"], start=1)
    )


MODULES = load()
MODULE_NAMES = tuple(m.name for m in MODULES)
JOINT_OF_MODULE = {m.name: m.joint for m in MODULES}
NODE_IDS = {m.name: m.node_id for m in MODULES}

"""`cdra payload [KG]`: the payload at the tool point, set on (or read from) every module, with the
known moment each then gives its law (0x2110, 0x2206, 0x2207; docs/control.md "Gravity and payload")."""

from __future__ import annotations

import argparse
import time
from typing import Any, TextIO

from cdra.bus import ModuleNode
from cdra.commands.common import add_command, label, mass, node_option, open_bus, show, targets, write_json

KNOWN_MOMENT = 0x2206
STATUS = 0x2207
STATUS_BITS = ((1, "peer 1 stale"), (2, "peer 2 stale"), (4, "held"), (8, "applied"))


def register(sub: Any) -> None:
    p = add_command(
        sub,
        "payload",
        "set the payload at the tool point (kg) on every module, or read it; show each module's known moment",
        _payload,
    )
    p.add_argument("kg", nargs="?", type=mass, help="the payload in kg (0 or more); without it, read only")
    node_option(p, "the module")


def _payload(args: argparse.Namespace, stdout: TextIO) -> int:
    with open_bus(args) as arm:
        nodes = targets(arm, args)
        if args.kg is not None:
            arm.set_payload(args.kg, nodes)
            time.sleep(2 * arm.settings.sync_period_s)  # the next SYNC recomputes it, if SYNC runs
        rows = [_row(node) for node in nodes]
    if args.json:
        write_json(stdout, {"payload_kg": args.kg, "nodes": rows})
    else:
        lines = []
        for node, r in zip(nodes, rows, strict=True):
            moment = ", ".join(f"{x:.1f}" for x in r["known_moment"])
            lines.append(
                f"{label(node)}: payload {r['payload_kg']:g} kg, known moment [{moment}] N mm ({r['status_text']})"
            )
        show(stdout, *lines)
    return 0


def _row(node: ModuleNode) -> dict[str, Any]:
    dof = 1 if node.role_name == "elbow" else 3
    status = int(node.get((STATUS, 0)))
    return {
        "node": node.id,
        "module": node.role_name,
        "payload_kg": float(node.get((0x2110, 0))),
        "known_moment": [float(node.get((KNOWN_MOMENT, k))) for k in range(1, dof + 1)],
        "status": status,
        "status_text": ", ".join(t for bit, t in STATUS_BITS if status & bit) or "not applied",
    }

"""`cdra enable`, `disable`, `reset`, `quickstop`: the CiA 402 drive state of the modules."""

from __future__ import annotations

import argparse
from typing import Any, TextIO

from cdra.bus import DriveState, ModuleNode, protocol
from cdra.commands.common import add_command, node_option, open_bus, show, targets, write_json

COMMANDS = {
    "enable": "fault reset if needed, NMT start, then CiA 402 enable operation",
    "disable": "disable voltage: back to switch on disabled (motors off)",
    "reset": "fault reset: clear a latched fault (CiA 402 controlword bit 7)",
    "quickstop": "quick stop: the module holds where it is (quick stop active)",
}


def register(sub: Any) -> None:
    for name, text in COMMANDS.items():
        p = add_command(sub, name, text, _drive)
        node_option(p)
        p.set_defaults(drive_command=name)


def _cleared(code: int) -> str:
    return f"cleared fault 0x{code:04X} {protocol.settings().emcy_name(code)}"


def _apply(node: ModuleNode, command: str) -> tuple[DriveState | None, str]:
    """Does the command on one node: the drive state it ends in, and a note on a cleared fault."""
    if command == "enable":
        cleared = node.fault_reset()
        node.nmt("start")
        node.enable()
        return node.drive_state(), _cleared(cleared) if cleared else ""
    if command == "disable":
        return node.disable(), ""
    if command == "quickstop":
        return node.quickstop(), ""
    cleared = node.fault_reset()
    return node.drive_state(), _cleared(cleared) if cleared else "no fault"


def _drive(args: argparse.Namespace, stdout: TextIO) -> int:
    results = []
    with open_bus(args) as arm:
        nodes = targets(arm, args)
        for node in nodes:  # every node answers before any is changed
            node.ping()
        for node in nodes:
            state, note = _apply(node, args.drive_command)
            results.append({"node": node.id, "role": node.role_name, "state": str(state), "note": note})
    if args.json:
        write_json(stdout, {"command": args.drive_command, "nodes": results})
    else:
        show(
            stdout,
            *(f"node {r['node']} ({r['role']}): {r['note'] + ', ' if r['note'] else ''}{r['state']}" for r in results),
        )
    return 0

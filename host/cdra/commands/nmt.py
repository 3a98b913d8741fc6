"""`cdra nmt start|stop|preop|reset|reset-comm`: an NMT command, waiting for its effect."""

from __future__ import annotations

import argparse
import time
from typing import Any, TextIO

from cdra.bus import ArmBus, ModuleNode, RuntimeFault, protocol
from cdra.commands.common import add_command, label, node_option, open_bus, show, targets, write_json

WORDS = {
    "start": "start",
    "stop": "stop",
    "preop": "preoperational",
    "reset": "reset",
    "reset-comm": "reset-communication",
}
RESETS = ("reset", "reset-communication")
STATE_AFTER = {"start": 0x05, "stop": 0x04, "preoperational": 0x7F}  # the heartbeat's NMT state (CiA 301)


def register(sub: Any) -> None:
    p = add_command(sub, "nmt", "send an NMT command and wait for its effect", _nmt)
    p.add_argument("nmt_command", choices=list(WORDS), metavar="{" + ",".join(WORDS) + "}")
    node_option(p, "the node (default: every node, one broadcast)")


def _nmt(args: argparse.Namespace, stdout: TextIO) -> int:
    command = WORDS[args.nmt_command]
    with open_bus(args) as arm:
        if args.node:
            nodes = targets(arm, args)
            for node in nodes:
                node.nmt(command)
        else:
            nodes = arm.default_nodes()
            before = {n.id: (arm.heartbeats.get(n.id).boot_ups if arm.heartbeats.get(n.id) else 0) for n in nodes}
            sent = time.monotonic()
            arm.nmt_broadcast(command)
            for node in nodes:
                _wait_broadcast(arm, node, command, before[node.id], sent)
        states = {n.id: n.nmt_state for n in nodes}
    if args.json:
        write_json(
            stdout, {"command": args.nmt_command, "nodes": [{"node": k, "nmt_state": v} for k, v in states.items()]}
        )
    else:
        show(stdout, *(f"node {k} ({protocol.settings().role_of(k) or '-'}): {v}" for k, v in states.items()))
    return 0


def _wait_broadcast(arm: ArmBus, node: ModuleNode, command: str, boot_ups: int, sent: float) -> None:
    timeout = arm.state_timeout
    if command in RESETS:
        ok = arm.heartbeats.wait_for_bootup(node.id, boot_ups, timeout)
    else:
        ok = arm.heartbeats.wait_for_state(node.id, {STATE_AFTER[command]}, timeout, after=sent)
    if not ok:
        raise RuntimeFault(f"{label(node)}: no heartbeat showing NMT {command} within {timeout:g} s")

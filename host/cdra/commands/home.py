"""`cdra home`: the modules to their home pose, their encoders zeroed there, the home stored
(thesis 5.2.5a; docs/homing.md), through cdra.bus.homing."""

from __future__ import annotations

import argparse
from typing import Any, TextIO

from cdra.bus import RuntimeFault
from cdra.bus.homing import HomeResult, HomingState, home_nodes
from cdra.bus.node import ModuleNode
from cdra.commands.common import add_command, fmt, label, node_key, open_bus, positive, progress, show, write_json


def register(sub: Any) -> None:
    p = add_command(
        sub,
        "home",
        "home the modules: pull to the home pose, zero the encoders, check the FK residual, store the home",
        _home,
    )
    p.add_argument(
        "--module",
        action="append",
        type=node_key,
        metavar="M",
        help="shoulder, elbow, wrist or a node id (repeatable; default: all modules)",
    )
    p.add_argument("--timeout", type=positive, default=30.0, metavar="S", help="give up after S seconds (30)")
    p.add_argument(
        "--no-store",
        action="store_true",
        help="set the home but do not store it (0x1010): a power cycle then loses it",
    )


def _text(r: HomeResult) -> list[str]:
    stored = "stored" if r.stored else "not stored"
    return [
        f"node {r.node} ({r.role}): home {r.state} in {r.time_s:.2f} s, FK residual {r.fk_residual_mm:.3f} mm "
        f"(limit {r.limit_mm:g} mm), {stored}",
        f"  home counts:   {' '.join(str(c) for c in r.home_counts)}",
        f"  joints (rad):  {fmt(r.joints, 4)}",
        f"  lengths (mm):  {fmt(r.lengths, 2)}",
    ]


def _home(args: argparse.Namespace, stdout: TextIO) -> int:
    with open_bus(args) as arm:
        if args.module:
            ids = dict.fromkeys(arm.node_id(key) for key in args.module)
            nodes = [arm.node(n) for n in ids]
        else:
            nodes = arm.default_nodes()
        for node in nodes:  # every node answers before any moves
            node.ping()
        with progress() as bar:
            tasks = {node.id: bar.add_task(f"homing {label(node)}", total=None, note="") for node in nodes}

            def shown(node: ModuleNode, state: HomingState, elapsed: float) -> None:
                bar.update(tasks[node.id], note=str(state))

            results = home_nodes(arm, nodes, timeout=args.timeout, store=not args.no_store, on_progress=shown)
    failed = [r for r in results if not r.attained]
    if failed:
        raise RuntimeFault("; ".join(r.reason() for r in failed))
    if args.json:
        write_json(stdout, {"command": "home", "modules": [r.to_json() for r in results]})
        return 0
    show(stdout, *(line for r in results for line in _text(r)))
    return 0

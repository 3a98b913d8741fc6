"""`cdra move`: one module to joint angles, through cdra.bus.move_node."""

from __future__ import annotations

import argparse
import math
from typing import Any, TextIO

from cdra.bus import move_node
from cdra.bus.errors import ParameterError
from cdra.bus.motion import check_target
from cdra.commands.common import add_command, fmt, label, node_key, open_bus, positive, progress, show, write_json


def register(sub: Any) -> None:
    p = add_command(sub, "move", "move one module to joint angles (simple joint-space ramp over RPDO1)", _move)
    p.add_argument("--module", required=True, type=node_key, help="shoulder, elbow, wrist (or a node id)")
    p.add_argument("--angles", required=True, metavar="'phi,theta,sigma' or 'alpha'", help="target joint angles (rad)")
    p.add_argument("--speed", type=positive, default=0.5, metavar="RAD_S", help="joint speed of the ramp (0.5 rad/s)")
    p.add_argument("--tolerance", type=positive, default=0.01, metavar="RAD", help="arrival tolerance (0.01 rad)")
    p.add_argument("--timeout", type=positive, default=10.0, metavar="S", help="give up after the ramp plus S")
    p.add_argument(
        "--sync-period",
        type=positive,
        metavar="S",
        help="SYNC period (default: the EDS Communication cycle period, 0.004 s)",
    )


def parse_angles(text: str) -> list[float]:
    try:
        values = [float(w) for w in text.replace(",", " ").split()]
    except ValueError:
        raise ParameterError(f"--angles: expected numbers separated by commas, got {text!r}") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise ParameterError(f"--angles: expected finite numbers (rad), got {text!r}")
    return values


def _move(args: argparse.Namespace, stdout: TextIO) -> int:
    target = parse_angles(args.angles)
    with open_bus(args) as arm:
        node = arm.node(args.module, check=True)
        try:
            check_target(node, target)
        except ParameterError as e:
            raise ParameterError(f"--angles: {e}") from None
        with progress() as bar:
            task = bar.add_task(f"moving {label(node)}", total=1.0, note="")

            def shown(ramp: float, error: float) -> None:
                bar.update(task, completed=ramp, note=f"error {error:.4f} rad")

            result = move_node(
                arm,
                node,
                target,
                speed=args.speed,
                tolerance=args.tolerance,
                timeout=args.timeout,
                sync_period=args.sync_period,
                on_progress=shown,
            )
    if args.json:
        write_json(stdout, result.to_json())
        return 0
    show(
        stdout,
        f"{label(node)}: {result.state} in {result.time_s:.2f} s",
        f"target (rad):   {fmt(result.target, 4)}",
        f"reached (rad):  {fmt(result.joints, 4)}  (max error {result.max_error:.4f})",
        f"lengths (mm):   {fmt(result.lengths, 2)}",
        f"tensions (N):   {fmt(result.tensions, 2)}",
    )
    return 0

"""`cdra sim up|down|status|payload`: the simulated arm, cdra-sim processes (boards/sim)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any, TextIO

from cdra import sim
from cdra.commands.common import add_command, json_option, mass, positive, show, write_json


def register(sub: Any) -> None:
    p = add_command(sub, "sim", "the simulated arm: three cdra-sim processes (boards/sim)", _sim, bus=False)
    ssub = p.add_subparsers(dest="sim_command", required=True, metavar="{up,down,status,payload}")
    s_up = ssub.add_parser("up", help="start the three module controllers of the default arm")
    s_up.add_argument(
        "--interface", choices=list(sim.SIM_INTERFACES), help="default: socketcan where the kernel has it"
    )
    s_up.add_argument("--channel", help="socketcan interface (vcan0) or udp_multicast group (239.74.163.2)")
    s_up.add_argument("--truth", metavar="FILE", help="the plant's true geometry (a cdra-sim truth file)")
    clock = s_up.add_mutually_exclusive_group()
    clock.add_argument("--realtime", action="store_true", help="virtual time = wall time (default)")
    clock.add_argument("--fast", action="store_true", help="unpaced virtual time, as fast as the CPU runs")
    clock.add_argument("--clock-scale", type=positive, metavar="X", help="virtual time runs X times wall time")
    s_up.add_argument("--allow-lan", action="store_true", help="let a udp_multicast bus onto the local network")
    s_up.add_argument("--state-files", action="store_true", help="each sim writes its true plant state (JSON)")
    s_up.add_argument(
        "--homing-clamps",
        action="store_true",
        help="the homing clamps on the shoulder and wrist, the elbow's hard stop (for cdra home: docs/homing.md)",
    )
    s_up.add_argument("--timeout", type=positive, default=10.0, metavar="S", help="boot timeout (10 s)")
    s_up.add_argument(
        "--coupled",
        action="store_true",
        help="the coupled arm: the three in one process, their plants loaded by gravity and the payload",
    )
    s_up.add_argument(
        "--payload", type=mass, default=0.0, metavar="KG", help="with --coupled: the payload at start (0)"
    )
    ssub.add_parser("down", help="stop them")
    ssub.add_parser("status", help="are they running, on which bus")
    s_pay = ssub.add_parser(
        "payload", help="set the coupled arm's payload at the tool tip while it runs (cdra sim up --coupled)"
    )
    s_pay.add_argument("kg", type=mass, metavar="KG", help="the mass at the tool tip, kg (>= 0)")
    for q in ssub.choices.values():
        q.add_argument("--runtime-dir", metavar="DIR", help="pid files, logs, storage (default $CDRA_SIM_DIR, ...)")
        json_option(q)


def _sim(args: argparse.Namespace, stdout: TextIO) -> int:
    folder = Path(args.runtime_dir) if args.runtime_dir else None
    if args.sim_command == "up":
        return _up(args, folder, stdout)
    if args.sim_command == "down":
        return _down(args, folder, stdout)
    if args.sim_command == "payload":
        return _payload(args, folder, stdout)
    return _status(args, folder, stdout)


def _up(args: argparse.Namespace, folder: Path | None, stdout: TextIO) -> int:
    scale = 0.0 if args.fast else (args.clock_scale if args.clock_scale is not None else 1.0)
    state = sim.up(
        args.interface,
        args.channel,
        truth=args.truth,
        clock_scale=scale,
        folder=folder,
        allow_lan=args.allow_lan,
        state_files=args.state_files,
        homing_clamps=args.homing_clamps,
        timeout=args.timeout,
        arm=args.coupled,
        payload_kg=args.payload,
    )
    if args.json:
        write_json(stdout, state.to_json())
        return 0
    coupled = ", coupled (one process)" if args.coupled else ""
    show(
        stdout,
        f"simulated arm up on {state.interface} {state.channel}, clock {state.clock}{coupled}, in {state.runtime_dir}",
        *(f"node {n.node} ({n.module}): pid {n.pid}, log {n.log}" for n in state.nodes),
    )
    return 0


def _down(args: argparse.Namespace, folder: Path | None, stdout: TextIO) -> int:
    stopped = sim.down(folder)
    if args.json:
        write_json(
            stdout, {"stopped": [{"node": n.node, "pid": n.pid, "last_log": sim.last_log_line(n)} for n in stopped]}
        )
        return 0
    lines = [f"node {n.node} ({n.module}): stopped; {sim.last_log_line(n)}" for n in stopped]
    show(stdout, *(lines or ["not running"]))
    return 0


def _payload(args: argparse.Namespace, folder: Path | None, stdout: TextIO) -> int:
    kg = sim.set_payload(args.kg, folder)
    if args.json:
        write_json(stdout, {"payload_kg": kg})
        return 0
    show(stdout, f"payload at the tool tip: {kg:g} kg")
    return 0


def _status(args: argparse.Namespace, folder: Path | None, stdout: TextIO) -> int:
    state = sim.read_state(folder)
    if args.json:
        running = bool(state and any(n.alive for n in state.nodes))
        write_json(stdout, {"running": running, "sim": state.to_json() if state else None})
        return 0
    if state is None:
        show(stdout, "not running")
        return 0
    show(
        stdout,
        f"simulated arm on {state.interface} {state.channel}, clock {state.clock}, in {state.runtime_dir}",
        *(f"node {n.node} ({n.module}): pid {n.pid} {'running' if n.alive else 'not running'}" for n in state.nodes),
    )
    return 0

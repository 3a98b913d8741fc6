"""`cdra monitor`: a live table of the modules and the bus (rich.live on a terminal), and a log."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any, TextIO

import can
from rich.console import Group
from rich.live import Live

from cdra.bus import ArmBus, ModuleNode
from cdra.bus.errors import ParameterError
from cdra.commands.common import (
    add_command,
    console,
    fmt,
    node_option,
    one_line,
    open_bus,
    positive,
    show,
    state_text,
    table,
    targets,
    write_json,
)

LOG_SUFFIXES = (".log", ".asc", ".blf", ".csv", ".trc", ".mf4")
TPDOS = (1, 2, 3, 4)
HEARTBEAT_BASE = 0x700  # NMT error control: 0x700 + node id (CiA 301; not an object of the EDS)
EMCY_SHOWN = 5  # the newest EMCYs of the last EMCY_WINDOW_S seconds
EMCY_WINDOW_S = 10.0


def register(sub: Any) -> None:
    p = add_command(sub, "monitor", "live table of cable lengths, tensions, states and message rates", _monitor)
    node_option(p)
    p.add_argument("--interval", type=positive, default=0.5, metavar="S", help="refresh period (0.5 s)")
    p.add_argument("--duration", type=positive, metavar="S", help="stop after S seconds (default: Ctrl-C)")
    p.add_argument("--log", metavar="FILE", help="record the bus: candump .log, .asc or .blf (python-can)")
    p.add_argument("--no-sync", action="store_true", help="do not produce SYNC (another host does)")
    p.add_argument(
        "--sync-period",
        type=positive,
        metavar="S",
        help="SYNC period (default: the EDS Communication cycle period, 0.004 s)",
    )
    p.add_argument("--start", action="store_true", help="NMT start the modules first, so that their PDOs stream")


def _monitor(args: argparse.Namespace, stdout: TextIO) -> int:
    extra: dict[str, Any] = {}
    if args.log:
        suffix = Path(args.log).suffix.lower()
        if suffix not in LOG_SUFFIXES:
            raise ParameterError(f"--log: unknown log format {suffix or '(none)'!r} (use {', '.join(LOG_SUFFIXES)})")
        if getattr(args, "interface", None) == "socketcan":
            extra["receive_own_messages"] = True  # the log shows the host's own frames too, as candump does
    # The receive thread's notifier stops its listeners when the bus closes: that closes the log
    # after the last frame went in.
    with open_bus(args, **extra) as arm:
        counter = arm.count_frames()
        if args.log:
            try:
                arm.add_listener(can.Logger(args.log))
            except (OSError, ValueError) as e:
                raise ParameterError(f"--log {args.log}: {one_line(e)}") from None
        nodes = targets(arm, args)
        if args.start:
            for node in nodes:
                node.nmt("start")
        if not args.no_sync:
            arm.sync.start(args.sync_period)
        summary = _watch(arm, nodes, counter, args, stdout)
    if args.json:
        write_json(stdout, summary)
    return 0


def _watch(
    arm: ArmBus, nodes: list[ModuleNode], counter: Any, args: argparse.Namespace, stdout: TextIO
) -> dict[str, Any]:
    """Refreshes the view every interval until the duration or Ctrl-C; the summary of the whole run.

    On a terminal (and without --json) the view is live; elsewhere only its last state is printed,
    once, at the end (so a log of the command holds one table).
    """
    out = console(stdout)
    live = Live(console=out, auto_refresh=False) if out.is_terminal and not args.json else None
    t_start = time.monotonic()
    last_t, (last_total, last_counts) = t_start, counter.snapshot()
    first_total, first_counts = last_total, dict(last_counts)
    view = None
    try:
        if live is not None:
            live.start()
        while True:
            time.sleep(args.interval)
            now = time.monotonic()
            total, counts = counter.snapshot()
            dt = now - last_t
            rates = {cob: (counts.get(cob, 0) - last_counts.get(cob, 0)) / dt for cob in counts}
            view = _view(arm, nodes, rates, (total - last_total) / dt, now - t_start)
            if live is not None:
                live.update(view, refresh=True)
            last_t, last_total, last_counts = now, total, counts
            arm.check()
            if args.duration is not None and now - t_start >= args.duration:
                break
    except KeyboardInterrupt:
        pass
    finally:
        if live is not None:
            live.stop()  # leaves the last view on the screen
    elapsed = time.monotonic() - t_start
    total, counts = counter.snapshot()
    if live is None and not args.json and view is not None:
        show(stdout, view)
    return {
        "duration_s": elapsed,
        "frames": total - first_total,
        "frames_per_s": (total - first_total) / elapsed,
        "rates_hz": {f"0x{cob:03X}": (n - first_counts.get(cob, 0)) / elapsed for cob, n in sorted(counts.items())},
        "sync_sent": arm.sync.sent,
        "emcy": [e.to_json() for e in arm.emcy.since(t_start)],
        "nodes": [n.telemetry().to_json() | {"nmt_state": n.nmt_state} for n in nodes],
    }


def _tpdo_cob_id(node: ModuleNode, pdo: int) -> int:
    return node.od[f"TPDO{pdo} communication parameter"]["COB-ID used by TPDO"].default & 0x7FF


def _view(arm: ArmBus, nodes: list[ModuleNode], rates: dict[int, float], fps: float, t: float) -> Group:
    head = f"cdra monitor  {arm.config.interface} {arm.config.channel or ''}  t={t:7.1f} s  bus {fps:7.1f} frames/s"
    if arm.sync.running:
        head += f"  SYNC {rates.get(arm.settings.sync_cob_id, 0.0):6.1f} Hz"
    rows = []
    for node in nodes:
        tele = node.telemetry()
        age = tele.age(1)
        fresh = age is not None and age < 1.0
        rows.append(
            [
                str(node.id),
                node.nmt_state or "-",
                state_text(str(tele.state)) if fresh and tele.state else "-",
                fmt(tele.joints, 4) if fresh else "-",
                fmt(tele.lengths, 2) if fresh else "-",
                fmt(tele.tensions, 1) if fresh else "-",
                " ".join(f"{rates.get(_tpdo_cob_id(node, k), 0.0):.0f}" for k in TPDOS),
                f"{rates.get(HEARTBEAT_BASE + node.id, 0.0):.0f}",
            ]
        )
    header = ["node", "NMT", "drive", "joints (rad)", "lengths (mm)", "tensions (N)", "TPDO1-4 (Hz)", "HB (Hz)"]
    recent = arm.emcy.since(time.monotonic() - EMCY_WINDOW_S)[-EMCY_SHOWN:]
    return Group(head, table(header, rows), *(f"node {e.node}: {e.describe()}" for e in recent))

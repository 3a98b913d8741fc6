"""The bus commands of `cdra` (docs/bus.md), one module per group: scan (scan, status), drive
(enable, disable, reset, quickstop), nmt, params, move, move_arm (move-arm), home, monitor, sim and
payload; common holds what they share. Also calibrate (calibrate solve), which reads files, not the
bus, through the same register/run pattern.

`register(subparsers)` adds them to the `cdra` parser; each sets `bus_handler`, which
`run(args, stdout)` calls. Exit codes: 0 success; 2 bad input, no bus, no such node, or
an SDO abort (one line `cdra: error: ...` on stderr); 1 a runtime fault: a module
faulted, or did not reach the state asked for in time (one line `cdra: fault: ...`).
"""

from __future__ import annotations

import argparse
import logging
import sys
from typing import Any, TextIO

from cdra.bus import BusError, RuntimeFault
from cdra.commands import calibrate, drive, home, monitor, move, move_arm, nmt, params, payload, scan, sim
from cdra.commands.common import one_line

BUS_COMMANDS = (
    "scan",
    "status",
    "enable",
    "disable",
    "reset",
    "quickstop",
    "nmt",
    "params",
    "move",
    "move-arm",
    "home",
    "monitor",
    "sim",
    "payload",
    "calibrate",  # offline: no bus
)
GROUPS = (scan, drive, nmt, params, move, move_arm, home, monitor, sim, payload, calibrate)  # BUS_COMMANDS' order


class BusInputError(ValueError):
    """A bus error the CLI reports as bad input (exit 2)."""


def register(sub: Any) -> None:
    """Adds the bus commands to the `cdra` subparsers."""
    for group in GROUPS:
        group.register(sub)


def run(args: argparse.Namespace, stdout: TextIO) -> int:
    """Runs a bus command; BusInputError for exit 2, prints and returns 1 on a runtime fault."""
    for name in ("canopen", "can"):  # their log records would add lines to stderr
        logging.getLogger(name).addHandler(logging.NullHandler())
    try:
        return args.bus_handler(args, stdout)
    except RuntimeFault as e:
        sys.stderr.write(f"cdra: fault: {one_line(e)}\n")
        return 1
    except (BusError, OSError) as e:
        raise BusInputError(one_line(e)) from None

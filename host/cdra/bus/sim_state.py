"""Where a running simulated arm (`cdra sim up`) records itself: its runtime directory and state file.

`cdra.sim` starts and stops the cdra-sim processes and writes this record; the bus reads it to
find the simulated arm's bus (config layer 5, `connect()` without arguments). It lives in the bus
layer so that the bus never imports `cdra.sim`, which sits above it.

Runtime directory (the same as cdra-sim's own default, so storage files are shared):
$CDRA_SIM_DIR, else $XDG_RUNTIME_DIR/cdra-sim, else /tmp/cdra-sim-UID.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

ENV_DIR = "CDRA_SIM_DIR"
STATE_NAME = "sim.json"


@dataclass
class SimNode:
    node: int
    module: str
    pid: int
    log: str
    storage: str

    @property
    def alive(self) -> bool:
        return is_sim_process(self.pid)


@dataclass
class SimState:
    interface: str
    channel: str
    clock: str  # "x1" (real time), "x0.1", or "fast"
    runtime_dir: str
    nodes: list[SimNode] = field(default_factory=list)
    started: float = 0.0

    def to_json(self) -> dict[str, Any]:
        doc = asdict(self)
        for n, node in zip(doc["nodes"], self.nodes, strict=True):
            n["alive"] = node.alive
        return doc


def runtime_dir(env: Mapping[str, str] | None = None) -> Path:
    env = os.environ if env is None else env
    if env.get(ENV_DIR):
        return Path(env[ENV_DIR])
    if env.get("XDG_RUNTIME_DIR"):
        return Path(env["XDG_RUNTIME_DIR"]) / "cdra-sim"
    return Path(f"/tmp/cdra-sim-{os.getuid()}")


def is_sim_process(pid: int) -> bool:
    """Whether pid is a live (not zombie) cdra-sim process."""
    with contextlib.suppress(ChildProcessError, OSError):
        if os.waitpid(pid, os.WNOHANG)[0] == pid:
            return False  # our own child, now reaped
    proc = Path(f"/proc/{pid}")
    if proc.exists():
        try:
            stat = (proc / "stat").read_text()
            cmdline = (proc / "cmdline").read_bytes()
        except OSError:
            return False
        # An empty command line: the process is inside execve (its new arguments not set up yet).
        return stat.rpartition(")")[2].split()[0] != "Z" and (not cmdline or b"cdra-sim" in cmdline)
    try:
        os.kill(pid, 0)
    except OSError:
        return False
    return True


def read_state(folder: Path | None = None) -> SimState | None:
    path = (folder or runtime_dir()) / STATE_NAME
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        nodes = [SimNode(**{k: n[k] for k in ("node", "module", "pid", "log", "storage")}) for n in doc["nodes"]]
        return SimState(doc["interface"], doc["channel"], doc["clock"], doc["runtime_dir"], nodes, doc["started"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def write_state(folder: Path, state: SimState) -> None:
    tmp = folder / (STATE_NAME + ".tmp")
    tmp.write_text(json.dumps(asdict(state), indent=1) + "\n", encoding="utf-8")
    tmp.replace(folder / STATE_NAME)


def running_bus_layer() -> dict[str, Any] | None:
    """The bus of a running `cdra sim up` (config layer 5), or None."""
    state = read_state()
    if state is None or not any(n.alive for n in state.nodes):
        return None
    return {"interface": state.interface, "channel": state.channel}

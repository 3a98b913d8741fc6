"""`cdra sim up | down | status | payload`: the simulated arm, cdra-sim processes (boards/sim).

`up` starts one module controller per module of the default arm (the roster's node ids:
shoulder 1, elbow 2, wrist 3) in the background, each with its pid file, log and
parameter storage in the runtime directory, and waits until every one has booted (its
boot-up or heartbeat on the bus). With `arm=True` the three run in one process instead,
`cdra-sim --arm`, their plants coupled by gravity (each node still has its own pid file,
storage and state file; the pid is the same). `down` stops them (SIGTERM, then SIGKILL).
While they run, `cdra.bus.connect()` without arguments finds their bus (config layer 5).

`control()` sends a command to the coupled arm's runtime control channel (a UNIX datagram
socket, `arm.ctl` in the runtime directory, boards/sim/README.md "Runtime control");
`set_payload()` is its `payload KG`.

The runtime directory and the state file there are the bus layer's (cdra.bus.sim_state),
which reads them to find the sim's bus: the bus never imports this module. The executable:
$CDRA_SIM, else `cdra-sim` on PATH, else the repository's build tree.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from cdra.bus import config as bus_config
from cdra.bus import protocol
from cdra.bus.errors import BusError, RuntimeFault
from cdra.bus.sim_state import (
    ENV_DIR,
    STATE_NAME,
    SimNode,
    SimState,
    read_state,
    runtime_dir,
    write_state,
)
from cdra.bus.udp_guard import check_udp_stays_local

ENV_EXE = "CDRA_SIM"
SIM_INTERFACES = ("udp_multicast", "socketcan")
CONTROL_NAME = "arm.ctl"  # the coupled arm's control socket in the runtime directory
ARM_LOG = "arm.log"


class SimError(BusError):
    """The simulated arm could not be started or stopped as asked."""


def find_executable() -> Path:
    """The cdra-sim binary ($CDRA_SIM, PATH, or the checkout's build trees, newest first)."""
    if os.environ.get(ENV_EXE):
        exe = Path(os.environ[ENV_EXE])
        if not os.access(exe, os.X_OK):
            raise SimError(f"${ENV_EXE} names {exe}, which is not an executable")
        return exe
    on_path = shutil.which("cdra-sim")
    if on_path:
        return Path(on_path)
    repo = Path(__file__).resolve().parents[2]
    built = [p for p in repo.glob("build*/boards/sim/cdra-sim") if os.access(p, os.X_OK)]
    if not built:
        raise SimError(f"cdra-sim not found: build it (make build), put it on PATH, or set ${ENV_EXE}")
    preferred = repo / "build" / "boards" / "sim" / "cdra-sim"
    return preferred if preferred in built else max(built, key=lambda p: p.stat().st_mtime)


def _clock_args(clock_scale: float | None) -> tuple[list[str], str]:
    if clock_scale is None or clock_scale == 1.0:
        return ["--realtime"], "x1"
    if clock_scale == 0.0:
        return ["--fast"], "fast"
    if clock_scale < 0:
        raise SimError(f"clock scale must be positive (or 0 for --fast), got {clock_scale:g}")
    return ["--clock-scale", repr(float(clock_scale))], f"x{clock_scale:g}"


def _log_tail(path: str, lines: int = 3) -> str:
    try:
        text = Path(path).read_text(encoding="utf-8", errors="replace").strip().splitlines()
    except OSError:
        return ""
    return " | ".join(text[-lines:])


def up(
    interface: str | None = None,
    channel: str | None = None,
    *,
    truth: str | Path | None = None,
    clock_scale: float | None = 1.0,
    folder: Path | None = None,
    allow_lan: bool = False,
    state_files: bool = False,
    homing_clamps: bool = False,
    timeout: float = 10.0,
    arm: bool = False,
    payload_kg: float = 0.0,
) -> SimState:
    """Starts the three module controllers of the default arm and waits until each has booted;
    arm=True: the coupled arm in one process (`cdra-sim --arm`), with payload_kg at the tool tip."""
    if payload_kg and not arm:
        raise SimError("a payload needs the coupled arm (--coupled): a module alone has no tool tip")
    folder = folder or runtime_dir()
    existing = read_state(folder)
    if existing is not None and any(n.alive for n in existing.nodes):
        pids = ", ".join(str(n.pid) for n in existing.nodes if n.alive)
        raise SimError(
            f"the simulated arm already runs (pids {pids}, {existing.interface} {existing.channel}): cdra sim down"
        )
    layer = bus_config.default_layer()
    iface = interface or layer["interface"]
    if iface not in SIM_INTERFACES:
        raise SimError(f"cdra-sim speaks {' or '.join(SIM_INTERFACES)}, not {iface!r}")
    chan = channel or (layer["channel"] if layer["interface"] == iface else bus_config.DEFAULT_CHANNELS[iface])
    cfg = bus_config.BusConfig(iface, chan, protocol.settings().bitrate, source="cdra sim up")
    check_udp_stays_local(cfg, allow_lan)
    if truth is not None and not Path(truth).is_file():
        raise SimError(f"truth file {truth} does not exist")
    exe = find_executable()
    clock, clock_name = _clock_args(clock_scale)
    folder.mkdir(parents=True, exist_ok=True)
    listener = _BootListener(cfg)
    state = SimState(iface, chan, clock_name, str(folder), started=time.time())
    try:
        env = {**os.environ, ENV_DIR: str(folder)}
        common = ["--interface", iface, "--channel", chan, *clock]
        if truth is not None:
            common += ["--truth", str(Path(truth).resolve())]
        if homing_clamps:
            common.append("--homing-clamps")
        if arm:
            _start_arm(exe, common, folder, env, state, state_files, payload_kg)
        else:
            for module, node_id in protocol.settings().node_ids.items():
                _start_module(exe, common, folder, env, state, state_files, module, node_id)
        write_state(folder, state)
        scale = clock_scale if clock_scale else 1.0
        listener.wait({n.node for n in state.nodes}, state, timeout / min(scale, 1.0))
    except BaseException:
        down(folder)
        raise
    finally:
        listener.close()
    return state


def _spawn(args: list[str], log: Path, env: dict[str, str]) -> int:
    with log.open("wb") as out:
        proc = subprocess.Popen(
            args, stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT, env=env, start_new_session=True
        )
    return proc.pid


def _start_module(
    exe: Path,
    common: list[str],
    folder: Path,
    env: dict[str, str],
    state: SimState,
    state_files: bool,
    module: str,
    node_id: int,
) -> None:
    log = folder / f"node-{node_id}.log"
    storage = folder / f"node-{node_id}.nvm"
    args = [str(exe), "--node-id", str(node_id), "--module", module, *common, "--storage", str(storage)]
    if state_files:
        args += ["--state-file", str(folder / f"node-{node_id}.state.json")]
    pid = _spawn(args, log, env)
    (folder / f"node-{node_id}.pid").write_text(f"{pid}\n")
    state.nodes.append(SimNode(node_id, module, pid, str(log), str(storage)))


def _start_arm(
    exe: Path,
    common: list[str],
    folder: Path,
    env: dict[str, str],
    state: SimState,
    state_files: bool,
    payload_kg: float,
) -> None:
    """One cdra-sim --arm: the three nodes in one process, one storage and state file each."""
    log = folder / ARM_LOG
    args = [str(exe), "--arm", *common, "--storage", str(folder / "node-{node}.nvm")]
    args += ["--control", str(folder / CONTROL_NAME), "--payload", repr(float(payload_kg))]
    if state_files:
        args += ["--state-file", str(folder / "node-{node}.state.json")]
    pid = _spawn(args, log, env)
    for module, node_id in protocol.settings().node_ids.items():
        (folder / f"node-{node_id}.pid").write_text(f"{pid}\n")
        state.nodes.append(SimNode(node_id, module, pid, str(log), str(folder / f"node-{node_id}.nvm")))


class _BootListener:
    """A passive bus (no host heartbeat: the nodes must not start watching one) that sees boot-ups."""

    def __init__(self, cfg: bus_config.BusConfig) -> None:
        import can

        try:
            self.bus = can.Bus(**cfg.bus_kwargs())
        except (can.CanError, OSError, ValueError) as e:
            raise SimError(f"cannot open the bus {cfg.interface} {cfg.channel}: {' '.join(str(e).split())}") from None

    def wait(self, nodes: set[int], state: SimState, timeout: float) -> None:
        seen: set[int] = set()
        end = time.monotonic() + timeout
        while seen != nodes:
            for n in state.nodes:
                if not n.alive:
                    raise SimError(f"cdra-sim node {n.node} ({n.module}) exited: {_log_tail(n.log)}")
            if time.monotonic() > end:
                missing = ", ".join(str(n) for n in sorted(nodes - seen))
                raise RuntimeFault(f"no boot-up or heartbeat from node {missing} within {timeout:g} s")
            msg = self.bus.recv(0.05)
            if msg is not None and not msg.is_extended_id and msg.arbitration_id - 0x700 in nodes:
                seen.add(msg.arbitration_id - 0x700)

    def close(self) -> None:
        self.bus.shutdown()


def down(folder: Path | None = None, timeout: float = 5.0) -> list[SimNode]:
    """Stops the simulated arm; returns the nodes that were running."""
    folder = folder or runtime_dir()
    state = read_state(folder)
    if state is None:
        return []
    running = [n for n in state.nodes if n.alive]
    for pid in {n.pid for n in running}:  # the coupled arm: one pid for three nodes
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGTERM)
    end = time.monotonic() + timeout
    while any(n.alive for n in running) and time.monotonic() < end:
        time.sleep(0.02)
    for pid in {n.pid for n in running if n.alive}:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
    for n in state.nodes:
        with contextlib.suppress(FileNotFoundError):
            (folder / f"node-{n.node}.pid").unlink()
    with contextlib.suppress(FileNotFoundError):
        (folder / STATE_NAME).unlink()
    return running


def last_log_line(node: SimNode) -> str:
    return _log_tail(node.log, 1)


def _client_socket() -> tuple[socket.socket, Path | None]:
    """A datagram socket bound to an address of its own (the sim answers there): an abstract one
    on Linux (nothing to clean up), else a file in a fresh temporary folder."""
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    if sys.platform == "linux":
        sock.bind(f"\0cdra-sim-client-{os.getpid()}-{secrets.token_hex(4)}")
        return sock, None
    where = Path(tempfile.mkdtemp(prefix="cdra-sim-client-"))
    sock.bind(str(where / "client"))
    return sock, where


def control(command: str, folder: Path | None = None, timeout: float = 2.0) -> dict[str, Any]:
    """Sends one command (`payload 2.5`, `status`, `help`) to the running coupled arm's control
    channel and returns its reply (a JSON object with "ok" true); SimError if it refuses or none
    runs there."""
    folder = folder or runtime_dir()
    path = folder / CONTROL_NAME
    if not path.exists():
        raise SimError(f"no coupled arm runs in {folder} (no control socket {path.name}): cdra sim up --coupled")
    sock, where = _client_socket()
    try:
        sock.settimeout(timeout)
        try:
            sock.sendto(command.encode("ascii"), str(path))
            reply = sock.recv(4096)
        except (ConnectionRefusedError, FileNotFoundError):
            raise SimError(f"no coupled arm runs in {folder} ({path.name} is left from a stopped one)") from None
        except TimeoutError:
            raise SimError(f"the coupled arm in {folder} did not answer within {timeout:g} s") from None
    finally:
        sock.close()
        if where is not None:
            shutil.rmtree(where, ignore_errors=True)
    doc = json.loads(reply.decode("utf-8"))
    if not doc.get("ok"):
        raise SimError(f"cdra-sim: {doc.get('error', 'refused')}")
    return doc


def set_payload(kg: float, folder: Path | None = None) -> float:
    """The payload at the coupled arm's tool tip from now on (kg); returns what the sim took."""
    if not kg >= 0:
        raise SimError(f"a payload is a mass >= 0 kg, not {kg:g}")
    return float(control(f"payload {float(kg)!r}", folder)["payload_kg"])

"""Support for the HIL tests: the private network namespace, the bus recorder, the CLI runner,
timing on the sims' virtual clock, and the frame-vector replayer.

(Not in conftest.py: other test folders have a conftest module too.)
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import can

import cdra.bus
from cdra.bus import sim_state
from cdra.bus.drive import DriveState

REPO = Path(__file__).resolve().parents[2]
VECTOR_DIR = REPO / "protocol" / "vectors"
IN_VM = os.environ.get("RUN_VCAN_GUEST") == "1"
CLONE_NEWNET = 0x40000000
NETNS_PREFIX = "cdra-hil-"


# --- the private network namespace (docs/virtual-can.md, "udp_multicast in a private network namespace") ---


def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["ip", *args], check=check, capture_output=True, text=True)


def _setns(fd: int) -> None:
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.setns(fd, CLONE_NEWNET) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"setns: {os.strerror(err)}")


def netns_unavailable_reason() -> str | None:
    if sys.platform != "linux":
        return "network namespaces are Linux-only"
    if os.geteuid() != 0:
        return "creating a network namespace needs root"
    if shutil.which("ip") is None:
        return "iproute2 (ip) is not installed"
    return None


def _remove_stale_namespaces() -> None:
    """Namespaces a killed earlier run left behind (their pid is gone)."""
    listing = _ip("netns", "list", check=False).stdout
    for name in re.findall(rf"^({NETNS_PREFIX}(\d+))\b", listing, flags=re.M):
        ns, pid = name
        if not Path(f"/proc/{pid}").exists():
            _ip("netns", "del", ns, check=False)


@contextlib.contextmanager
def private_netns() -> Iterator[str]:
    """Moves this thread (and so every socket, thread and child it makes) into a fresh network
    namespace whose only interface is loopback, with the multicast route on it; back out and
    removes it afterwards. The udp_multicast bus of the sims and of the tests lives there only."""
    _remove_stale_namespaces()
    name = f"{NETNS_PREFIX}{os.getpid()}"
    _ip("netns", "add", name)
    try:
        _ip("-n", name, "link", "set", "lo", "up")
        _ip("-n", name, "link", "set", "lo", "multicast", "on")
        _ip("-n", name, "route", "add", "224.0.0.0/4", "dev", "lo")
        home = os.open("/proc/thread-self/ns/net", os.O_RDONLY)
        target = os.open(f"/run/netns/{name}", os.O_RDONLY)
        _setns(target)
        try:
            names = [n for _, n in socket.if_nameindex()]
            assert names == ["lo"], f"the namespace should hold loopback only, has {names}"
            yield name
        finally:
            _setns(home)
            os.close(home)
            os.close(target)
    finally:
        _ip("netns", "del", name, check=False)


# --- timing on the virtual clock ---------------------------------------------------


@dataclass(frozen=True)
class Transport:
    name: str  # udp_multicast or socketcan
    channel: str
    clock_scale: float  # virtual seconds per wall second
    margin_s: float  # host-side latency allowance, wall seconds

    def wall(self, virtual_s: float) -> float:
        """Wall seconds for this much virtual time."""
        return virtual_s / self.clock_scale

    def virtual(self, wall_s: float) -> float:
        return wall_s * self.clock_scale

    @property
    def bus_args(self) -> list[str]:
        return ["--interface", self.name, "--channel", self.channel]

    @property
    def sdo_timeout(self) -> float:
        return 0.5 if not IN_VM else 3.0

    @property
    def state_timeout(self) -> float:
        return self.wall(1.0) + self.margin_s


# --- a recorder of every frame --------------------------------------------------------


@dataclass(frozen=True)
class Frame:
    t: float  # time.monotonic() at reception
    id: int
    data: bytes


class Recorder(can.Listener):
    """Every frame the host's bus receives, with its arrival time (for replays and timing)."""

    def __init__(self) -> None:
        self._frames: list[Frame] = []
        self._cond = threading.Condition()

    def on_message_received(self, msg: can.Message) -> None:
        if msg.is_error_frame or msg.is_remote_frame:
            return
        with self._cond:
            self._frames.append(Frame(time.monotonic(), msg.arbitration_id, bytes(msg.data)))
            self._cond.notify_all()

    def frames(self, since: float = 0.0, ids: set[int] | None = None) -> list[Frame]:
        with self._cond:
            return [f for f in self._frames if f.t >= since and (ids is None or f.id in ids)]

    def wait_for(self, match: Any, since: float, timeout: float) -> Frame | None:
        """The first frame after `since` for which match(frame) is true, waiting up to timeout."""
        end = time.monotonic() + timeout
        with self._cond:
            start = 0
            while True:
                frames = self._frames
                for k in range(start, len(frames)):
                    f = frames[k]
                    if f.t >= since and match(f):
                        return f
                start = len(frames)
                left = end - time.monotonic()
                if left <= 0:
                    return None
                self._cond.wait(left)

    def trim(self, keep_after: float) -> None:
        with self._cond:
            self._frames = [f for f in self._frames if f.t >= keep_after]


class BusThread:
    """A passive python-can bus (no heartbeat) feeding a Recorder, e.g. to see the sims boot."""

    def __init__(self, transport: Transport) -> None:
        self.bus = can.Bus(interface=transport.name, channel=transport.channel)
        self.recorder = Recorder()
        self.notifier = can.Notifier(self.bus, [self.recorder], timeout=0.1)

    def close(self) -> None:
        self.notifier.stop()
        self.bus.shutdown()


# --- the CLI ---------------------------------------------------------------------------


@dataclass(frozen=True)
class CliResult:
    returncode: int
    stdout: str
    stderr: str

    def json(self) -> Any:
        """The one JSON object on stdout, checked to be written exactly as `cdra` always wrote it
        (", " and ": " separators, ASCII, no NaN): scripts may compare the bytes."""
        assert self.returncode == 0, self.stderr
        assert self.stdout.count("\n") == 1, self.stdout
        doc = json.loads(self.stdout)
        assert self.stdout == json.dumps(doc, allow_nan=False, separators=(", ", ": ")) + "\n", self.stdout
        return doc


def cdra_cli(*args: str, fresh_process: bool = False, env: dict[str, str] | None = None) -> CliResult:
    """Runs `cdra ARGS`: in this process (fast; main() must neither raise nor print a traceback),
    or in a new interpreter like the installed script."""
    module = "cdra.cli"
    if fresh_process:
        proc = subprocess.run(
            [sys.executable, "-m", module, *args],
            capture_output=True,
            text=True,
            env={**os.environ, **(env or {})},
            timeout=600,
        )
        return CliResult(proc.returncode, proc.stdout, proc.stderr)
    main = __import__(module, fromlist=["main"]).main
    out, err = io.StringIO(), io.StringIO()
    saved = {k: os.environ.get(k) for k in (env or {})}
    os.environ.update(env or {})
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(list(args))
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return CliResult(rc, out.getvalue(), err.getvalue())


def one_error_line(r: CliResult, code: int = 2) -> str:
    assert r.returncode == code, (r.returncode, r.stdout, r.stderr)
    assert r.stderr.endswith("\n") and r.stderr.count("\n") == 1, r.stderr
    assert "Traceback" not in r.stderr
    return r.stderr.strip()


# --- the frame vectors ------------------------------------------------------------------


def load_vectors(*stems: str) -> list[dict[str, Any]]:
    out = []
    for stem in stems:
        for line in (VECTOR_DIR / f"{stem}.jsonl").read_text(encoding="utf-8").splitlines():
            out.append(json.loads(line))
    return out


@dataclass
class Stats:
    """Numbers the suite measures, printed at the end (the lead puts them in the closing note)."""

    lines: list[str] = field(default_factory=list)

    def add(self, text: str) -> None:
        self.lines.append(text)
        sys.stderr.write(f"\n[hil] {text}\n")


STATS = Stats()
NODES = (1, 2, 3)


# The cdra-sim options that make a fault happen (boards/sim/README.md), each with a value: a
# power cycle drops them unless asked for again.
TEST_OPTIONS = (
    b"--stall-at",
    b"--stall-ms",
    b"--cut-cable",
    b"--cut-at",
    b"--bump-at",
    b"--bump-nm",
    b"--bump-ms",
)


def _without_test_options(args: list[bytes]) -> list[bytes]:
    out: list[bytes] = []
    skip = False
    for a in args:
        if skip:
            skip = False
        elif a in TEST_OPTIONS:
            skip = True
        elif a.split(b"=", 1)[0] not in TEST_OPTIONS:
            out.append(a)
    return out


@dataclass
class Sims:
    transport: Transport
    folder: Path
    state: dict[str, Any]
    watcher: BusThread  # a passive bus opened before `sim up`: it saw the boot-ups
    started: float  # time.monotonic() just before `sim up`

    def pid(self, node: int) -> int:
        return next(n["pid"] for n in self.state["nodes"] if n["node"] == node)

    def truth(self, node: int) -> dict[str, Any]:
        """The sim's true plant state (its --state-file, rewritten every 0.1 s of virtual time)."""
        return json.loads((self.folder / f"node-{node}.state.json").read_text())

    def truth_after(self, node: int, virtual_s: float) -> dict[str, Any]:
        """The true plant state once the sim's virtual clock passed virtual_s."""
        end = time.monotonic() + self.transport.wall(virtual_s) + 10.0
        while True:
            with contextlib.suppress(OSError, ValueError):
                doc = self.truth(node)
                if doc["time_s"] >= virtual_s:
                    return doc
            assert time.monotonic() < end, f"node {node}: state file stuck before t={virtual_s} s"
            time.sleep(0.02)

    def alive(self) -> dict[int, bool]:
        return {n["node"]: sim_state.is_sim_process(n["pid"]) for n in self.state["nodes"]}

    def power_cycle(self, node: int, arm: cdra.bus.ArmBus, test_args: Sequence[str] = ()) -> None:
        """Stops one sim and starts it again with the same command line: a power cycle of that
        module controller (its plant back at the home pose, its storage file kept). `test_args`
        replace the test options of the previous command line (TEST_OPTIONS, e.g. a stall)."""
        entry = next(n for n in self.state["nodes"] if n["node"] == node)
        pid = entry["pid"]
        args = _without_test_options(Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[:-1])
        args += [a.encode() for a in test_args]
        assert sim_state.is_sim_process(pid), f"node {node}'s sim died (pid {pid})"
        os.kill(pid, signal.SIGTERM)
        end = time.monotonic() + 5.0
        while sim_state.is_sim_process(pid) and time.monotonic() < end:
            time.sleep(0.01)
        rec = arm.heartbeats.get(node)
        boot_ups = rec.boot_ups if rec else 0
        with Path(entry["log"]).open("ab") as log:
            proc = subprocess.Popen(
                args,
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
                env={**os.environ, sim_state.ENV_DIR: str(self.folder)},
            )
        entry["pid"] = proc.pid
        (self.folder / f"node-{node}.pid").write_text(f"{proc.pid}\n")
        doc = json.loads((self.folder / sim_state.STATE_NAME).read_text())
        for n in doc["nodes"]:
            if n["node"] == node:
                n["pid"] = proc.pid
        (self.folder / sim_state.STATE_NAME).write_text(json.dumps(doc, indent=1) + "\n")
        timeout = self.transport.wall(2.0) + 5.0
        assert arm.heartbeats.wait_for_bootup(node, boot_ups, timeout), f"node {node}: no boot-up after restart"
        assert arm.heartbeats.wait_for_state(node, {0x7F}, timeout)


@dataclass
class Host:
    """The tests' own host on the bus: a cdra.bus connection, a recorder of every frame, and the
    modules a test enabled (`dirty`: their drives went on, so their plant has moved)."""

    arm: cdra.bus.ArmBus
    recorder: Recorder
    transport: Transport
    sims: Sims
    dirty: set[int] = field(default_factory=set)

    def node(self, n: int) -> cdra.bus.ModuleNode:
        return self.arm.node(n)


def settle(h: Host) -> None:
    """Every module back to the power-on state: host heartbeat on, no SYNC, no fault, switch on
    disabled, pre-operational, at the home pose.

    A module whose drives were on is power-cycled, so that the next test finds its plant at the
    home pose: with the drives off its drums turn freely, the elastic cables unwind and the
    platform drifts (the firmware takes that slack up on the next enable, firmware/app
    take_up.h, but tests that compare with the true plant want the home pose). So is a module
    whose fault stays after a reset.
    """
    arm = h.arm
    arm.sync.stop()
    arm.sync._hooks.clear()
    arm.heartbeat.start()
    for n in NODES:
        node = arm.node(n)
        if n in h.dirty:
            h.sims.power_cycle(n, arm)
            h.dirty.discard(n)
        if node.nmt_state == "STOPPED":
            node.nmt("preoperational")
        try:
            node.fault_reset()
        except cdra.bus.RuntimeFault:
            h.sims.power_cycle(n, arm)
            node.fault_reset()
        if node.drive_state() != DriveState.SWITCH_ON_DISABLED:
            node.disable()
        if node.nmt_state != "PRE-OPERATIONAL":
            node.nmt("preoperational")
    h.recorder.trim(time.monotonic())

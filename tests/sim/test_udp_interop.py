"""cdra-sim's udp_multicast backend against real python-can (boards/sim/README.md).

Everything runs inside a private network namespace whose only interface is loopback, made and removed
by the `netns` fixture (docs/virtual-can.md, "udp_multicast in a private network namespace"): outside
one, the multicast route may leave by a real interface. Needs root and `ip`; skips otherwise. The sim
binary is $CDRA_SIM (ctest sets it), else build/boards/sim/cdra-sim.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PEER = Path(__file__).with_name("udp_peer.py")


def sim_binary() -> Path:
    path = Path(os.environ.get("CDRA_SIM", ROOT / "build" / "boards" / "sim" / "cdra-sim"))
    if not path.is_file():
        pytest.skip(f"no cdra-sim binary at {path} (build it, or set CDRA_SIM)")
    return path


def ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, timeout=30)


@pytest.fixture
def netns() -> Iterator[str]:
    if os.geteuid() != 0 or shutil.which("ip") is None:
        pytest.skip("needs root and iproute2 to make a network namespace")
    name = f"cdra-sim-test-{os.getpid()}"
    try:
        ip("netns", "add", name)
    except subprocess.CalledProcessError as e:
        pytest.skip(f"cannot create a network namespace: {e.stderr.decode().strip()}")
    try:
        ip("netns", "exec", name, "ip", "link", "set", "lo", "up")
        ip("netns", "exec", name, "ip", "link", "set", "lo", "multicast", "on")
        ip("netns", "exec", name, "ip", "route", "add", "224.0.0.0/4", "dev", "lo")
        links = subprocess.run(
            ["ip", "netns", "exec", name, "ip", "-o", "link"], check=True, capture_output=True, text=True
        ).stdout
        assert [line.split(":")[1].strip() for line in links.splitlines()] == ["lo"], links
        route = subprocess.run(
            ["ip", "netns", "exec", name, "ip", "route", "get", "239.74.163.2"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        assert " dev lo " in route, route
        yield name
    finally:
        subprocess.run(["ip", "netns", "del", name], check=False, capture_output=True, timeout=30)


class Bus:
    """The sims and one python-can peer in the namespace."""

    def __init__(self, netns: str, tmp: Path) -> None:
        self.netns = netns
        self.tmp = tmp
        self.sims: dict[int, subprocess.Popen[str]] = {}

    def start_sim(self, node: int, *extra: str) -> None:
        cmd = ["ip", "netns", "exec", self.netns, str(sim_binary()), "--node-id", str(node)]
        cmd += ["--interface", "udp_multicast", "--storage", str(self.tmp / f"node-{node}.nvm"), *extra]
        self.sims[node] = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)

    def peer(
        self, duration: float, *args: str, nodes: tuple[int, ...] = (1, 2, 3), sim_args: tuple[str, ...] = ()
    ) -> list[dict]:
        """Starts the peer, then the sims once it listens; returns what the peer printed."""
        peer = subprocess.Popen(
            ["ip", "netns", "exec", self.netns, sys.executable, str(PEER), str(duration), *args],
            stdout=subprocess.PIPE,
            text=True,
        )
        assert peer.stdout is not None
        assert peer.stdout.readline().strip() == "ready"
        for node in nodes:
            self.start_sim(node, *sim_args)
        out, _ = peer.communicate(timeout=duration + 60)
        assert peer.returncode == 0
        return [json.loads(line) for line in out.splitlines()]

    def stop(self) -> dict[int, dict[str, int]]:
        """SIGTERM to every sim; returns the counters of each one's stop message."""
        stats = {}
        for p in self.sims.values():
            p.send_signal(signal.SIGTERM)
        for node, p in self.sims.items():
            _, err = p.communicate(timeout=30)
            assert p.returncode == 0, err
            m = re.search(
                r"frames sent (\d+) \((\d+) failed\), received (\d+), ignored (\d+), malformed (\d+), "
                r"overflowed (\d+)",
                err,
            )
            assert m, err
            keys = ("sent", "failed", "received", "ignored", "malformed", "overflowed")
            stats[node] = dict(zip(keys, map(int, m.groups()), strict=True))
        return stats

    def kill(self) -> None:
        for p in self.sims.values():
            if p.poll() is None:
                p.kill()
                p.wait()


@pytest.fixture
def bus(netns: str, tmp_path: Path) -> Iterator[Bus]:
    pytest.importorskip("can")
    pytest.importorskip("msgpack")  # python-can's udp_multicast needs it
    b = Bus(netns, tmp_path)
    try:
        yield b
    finally:
        b.kill()


def from_node(frames: list[dict], cob: int) -> list[dict]:
    return [f for f in frames if f.get("id") == cob]


def test_three_sims_boot_up_and_heartbeat_and_hear_each_other(bus: Bus) -> None:
    frames = bus.peer(1.6)
    for node in (1, 2, 3):
        beats = from_node(frames, 0x700 + node)
        assert beats, f"nothing from node {node}"
        assert beats[0]["data"] == "00", "the boot-up comes first"
        assert all(f["data"] == "7f" and f["dlc"] == 1 and not f["ext"] for f in beats[1:])
        assert len(beats) >= 10, "0x1017 = 100 ms: a dozen in 1.5 s"
    stats = bus.stop()
    for node, s in stats.items():
        others = sum(t["sent"] for n, t in stats.items() if n != node)
        # Every sim hears the others' frames (multicast loopback), not its own.
        assert s["received"] >= others - 3, (node, stats)
        assert s["ignored"] == s["sent"], (node, stats)
        assert s["failed"] == s["malformed"] == s["overflowed"] == 0, (node, stats)


def test_frames_both_ways_nmt_and_sdo(bus: Bus) -> None:
    # The sims start once the peer listens and boot within a few hundred ms, more on a loaded
    # machine (a CI run saw node 2 miss the request at 0.8 s): the frames go at 1.2 s and after.
    frames = bus.peer(
        2.0,
        *("--send", "1.0", "0x000", "0100"),  # NMT start, all nodes
        *("--send", "1.2", "0x602", "4017100000000000"),  # SDO upload 0x1017 from node 2
        *("--send-fd", "1.3"),  # an FD frame: no classic node's business
        *("--raw", "1.3", "deadbeef"),  # not msgpack at all
    )
    answers = from_node(frames, 0x582)
    assert [a["data"] for a in answers] == ["4b17100064000000"], "0x1017 = 100 ms"
    for node in (1, 2, 3):
        states = [f["data"] for f in from_node(frames, 0x700 + node)]
        assert "05" in states, f"node {node} never operational"
        assert states[-1] == "05"
    stats = bus.stop()
    for node, s in stats.items():
        assert s["malformed"] == 1, (node, s)
        assert s["ignored"] == s["sent"] + 1, (node, s)  # its own frames and the FD frame


def test_the_canopen_package_reads_the_sims_dictionary(bus: Bus) -> None:
    pytest.importorskip("canopen")
    lines = bus.peer(0.5, "--canopen", "1", nodes=(1,))
    result = next(line["canopen"] for line in lines if "canopen" in line)
    assert result["heartbeat_ms"] == 100
    assert result["device_name"], "0x1008: a segmented upload"
    bus.stop()


def test_sigterm_stops_a_sim_cleanly_and_saves_nothing_unasked(bus: Bus, tmp_path: Path) -> None:
    truth = tmp_path / "truth.txt"
    subprocess.run([sys.executable, str(ROOT / "boards" / "sim" / "arm_to_truth.py"), "-o", str(truth)], check=True)
    frames = bus.peer(0.5, nodes=(3,), sim_args=("--truth", str(truth)))
    assert from_node(frames, 0x703)[0]["data"] == "00"
    stats = bus.stop()
    assert stats[3]["sent"] >= 1
    # The storage file exists, erased: nothing was stored without 0x1010.
    assert (tmp_path / "node-3.nvm").read_bytes() == b"\xff" * 4096

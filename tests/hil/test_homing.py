"""`cdra home` against three real sims whose plants start away from home (docs/homing.md).

The sims here are this module's own (their own UDP port, storage and state files), not the
session's: homing changes what their storage holds across power cycles. They start with the
homing clamps on (the tilt of shoulder and wrist held, the twist free; the elbow on its hard
stop side) and twisted: the firmware, never homed, takes the encoders' counts at power-on as
the home, so it believes the module at home while the true plant is not. `cdra home` must
bring each plant to its true home, zero the encoders there, and store the home so that a
sim restarted with its plant elsewhere (the arm moved while off: the absolute encoders see
it) reports the true pose at once.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hil_support import STATS, CliResult, Transport, cdra_cli, one_error_line

import cdra.bus
from cdra import sim as cdra_sim

pytestmark = pytest.mark.plant

PORT = 43120  # not the session sims' 43113
NODES = {1: "shoulder", 2: "elbow", 3: "wrist"}
# Clamped: no tilt; twisted about sigma (and the elbow off its stop).
TWISTED = {1: "0,0,0.12", 2: "0.1", 3: "0,0,-0.1"}
# Where the arm was left while the power was off: tilted and twisted, no clamps.
MOVED = {1: "0.5,0.2,0.05", 2: "0.3", 3: "1.0,0.15,-0.05"}
POSE_TOLERANCE = 0.005  # rad: the firmware's pose against the true plant's


@dataclass
class HomingSims:
    transport: Transport
    folder: Path
    procs: dict[int, subprocess.Popen[bytes]] = field(default_factory=dict)

    def start(self, poses: dict[int, str], clamps: bool) -> None:
        exe = os.environ.get("CDRA_SIM") or str(cdra_sim.find_executable())
        for n, module in NODES.items():
            args = [exe, "--node-id", str(n), "--module", module, "--interface", "udp_multicast"]
            args += ["--channel", self.transport.channel, "--port", str(PORT)]
            args += ["--clock-scale", repr(self.transport.clock_scale)]
            args += ["--storage", str(self.folder / f"node-{n}.nvm")]
            args += ["--state-file", str(self.state_file(n)), "--start-pose", poses[n]]
            if clamps:
                args.append("--homing-clamps")
            self.state_file(n).unlink(missing_ok=True)
            with (self.folder / f"node-{n}.log").open("ab") as log:
                self.procs[n] = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=log, stderr=log)

    def stop(self) -> None:
        for proc in self.procs.values():
            proc.send_signal(signal.SIGTERM)
        for n, proc in self.procs.items():
            assert proc.wait(10.0) == 0, f"sim node {n} exited {proc.returncode}: see {self.folder}"
        self.procs.clear()

    def state_file(self, n: int) -> Path:
        return self.folder / f"node-{n}.state.json"

    def truth(self, n: int) -> dict[str, Any]:
        end = time.monotonic() + 10.0
        while True:
            try:
                return json.loads(self.state_file(n).read_text())
            except (OSError, ValueError):
                assert time.monotonic() < end, f"node {n}: no state file"
                time.sleep(0.05)


@pytest.fixture
def homing_sims(transport: Transport, tmp_path: Path) -> Iterator[HomingSims]:
    if transport.name != "udp_multicast":
        pytest.skip("the homing sims run on their own udp_multicast port; vcan0 is the session sims'")
    sims = HomingSims(transport, tmp_path)
    yield sims
    if sims.procs:
        sims.stop()


def connect(transport: Transport) -> cdra.bus.ArmBus:
    return cdra.bus.connect(
        "udp_multicast",
        transport.channel,
        sdo_timeout=transport.sdo_timeout,
        state_timeout=transport.state_timeout,
        port=PORT,
    )


def wait_booted(arm: cdra.bus.ArmBus) -> None:
    for n in NODES:
        assert arm.heartbeats.wait_for_state(n, {0x7F}, 15.0), f"node {n}: no heartbeat"


def home_cli(transport: Transport, *args: str) -> CliResult:
    bus = ["-i", "udp_multicast", "-c", transport.channel, "--bus-kwargs", f"port={PORT}"]
    return cdra_cli("home", *bus, *args)


def firmware_joints(arm: cdra.bus.ArmBus, n: int) -> list[float]:
    node = arm.node(n)
    dof = 1 if n == 2 else 3
    return [float(node.get(node.od["Joint angle"][k])) for k in range(1, dof + 1)]


def _rz(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ry(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation(joints: list[float]) -> np.ndarray:
    """R of the module's joints: Ry(alpha), or Rz(phi) Ry(theta) Rz(sigma - phi) (3.23)."""
    if len(joints) == 1:
        return _ry(joints[0])
    phi, theta, sigma = joints
    return _rz(phi) @ _ry(theta) @ _rz(sigma - phi)


def angle_between(a: list[float], b: list[float]) -> float:
    """The angle (rad) of the rotation between two poses: phi means nothing at theta = 0."""
    r = rotation(a).T @ rotation(b)
    return float(np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0)))


def pose_error(arm: cdra.bus.ArmBus, sims: HomingSims, n: int) -> float:
    time.sleep(0.3)  # a fresh state file and a fresh FK (100 Hz)
    return angle_between(firmware_joints(arm, n), sims.truth(n)["joints_rad"])


def test_home_zeroes_the_encoders_at_the_true_home_and_survives_a_power_cycle(homing_sims: HomingSims) -> None:
    sims, transport = homing_sims, homing_sims.transport
    sims.start(TWISTED, clamps=True)
    with connect(transport) as arm:
        wait_booted(arm)
        for n in NODES:  # before: the firmware believes it is at home, the plant is twisted
            assert arm.node(n).get_raw(arm.node(n).od["Home status"]) == 0
            assert pose_error(arm, sims, n) > 0.09, n
    r = home_cli(transport, "--json", "--timeout", repr(transport.wall(30.0)))
    doc = r.json()
    assert list(doc) == ["command", "modules"] and doc["command"] == "home"
    assert [m["node"] for m in doc["modules"]] == list(NODES)
    for m in doc["modules"]:
        assert list(m) == [
            "node",
            "role",
            "state",
            "fk_residual_mm",
            "limit_mm",
            "home_counts",
            "homed",
            "stored",
            "joints",
            "lengths",
            "time_s",
        ]
        assert m["state"] == "attained" and m["homed"] and m["stored"], m
        assert 0.0 <= m["fk_residual_mm"] <= m["limit_mm"] == 2.0, m
        assert len(m["home_counts"]) == len(m["lengths"]) == (2 if m["node"] == 2 else 6)
        assert angle_between(m["joints"], [0.0] * len(m["joints"])) < POSE_TOLERANCE, m
        STATS.add(
            f"homing: node {m['node']} ({m['role']}) attained in {m['time_s']:.2f} s, "
            f"FK residual {m['fk_residual_mm']:.4f} mm"
        )
    with connect(transport) as arm:
        for n in NODES:  # after: the true plant is at home, and the firmware says so
            truth = sims.truth(n)["joints_rad"]
            assert angle_between(truth, [0.0] * len(truth)) < POSE_TOLERANCE, (n, truth)
            assert pose_error(arm, sims, n) < POSE_TOLERANCE, n
    sims.stop()

    # Power off, the clamps off, the arm moved: the stored home and the absolute encoders
    # give the true pose from the first FK on.
    sims.start(MOVED, clamps=False)
    with connect(transport) as arm:
        wait_booted(arm)
        for n in NODES:
            node = arm.node(n)
            assert node.get_raw(node.od["Home status"]) == 1
            homed = doc["modules"][n - 1]["home_counts"]
            stored = [node.get_raw(node.od["Home encoder counts"][i]) for i in range(1, len(homed) + 1)]
            assert stored == homed, n
            error = pose_error(arm, sims, n)
            assert error < POSE_TOLERANCE, (n, error)
            STATS.add(f"homing: node {n} after a power cycle elsewhere: pose error {error:.4f} rad")


def test_home_refuses_lengths_that_do_not_fit_the_geometry(homing_sims: HomingSims) -> None:
    sims, transport = homing_sims, homing_sims.transport
    sims.start(TWISTED, clamps=True)
    with connect(transport) as arm:
        wait_booted(arm)
        shoulder = arm.node(1)
        od = shoulder.od
        length = shoulder.get(od["Home cable length"][1])
        shoulder.set(od["Home cable length"][1], length + 5.0)  # a typo: 5 mm off the geometry
    r = home_cli(transport, "--module", "shoulder", "--json", "--timeout", repr(transport.wall(30.0)))
    line = one_error_line(r, code=1)
    assert line.startswith("cdra: fault: node 1 (shoulder): FK residual "), line
    assert "above the limit 2 mm (0x2060 sub 4): home not set, nothing stored" in line
    assert r.stdout == ""
    with connect(transport) as arm:
        shoulder = arm.node(1)
        od = shoulder.od
        assert shoulder.get_raw(od["Home status"]) == 0
        assert shoulder.get_raw(od["Homing result"]["State"]) == 3  # refused
        residual = shoulder.get_raw(od["Homing result"]["FK residual"])
        assert residual > 2.0
        STATS.add(f"homing: a home length 5 mm off refused with FK residual {residual:.3f} mm")
    sims.stop()
    sims.start(TWISTED, clamps=True)  # nothing was stored: still never homed after a power cycle
    with connect(transport) as arm:
        wait_booted(arm)
        shoulder = arm.node(1)
        assert shoulder.get_raw(shoulder.od["Home status"]) == 0
        assert shoulder.get(shoulder.od["Home cable length"][1]) == pytest.approx(length, abs=1e-4)


def test_home_without_the_clamps_stops_before_the_module_topples_far(homing_sims: HomingSims) -> None:
    sims, transport = homing_sims, homing_sims.transport
    sims.start(TWISTED, clamps=False)
    with connect(transport) as arm:
        wait_booted(arm)
    r = home_cli(transport, "--module", "shoulder", "--timeout", repr(transport.wall(30.0)))
    line = one_error_line(r, code=1)
    assert line == (
        "cdra: fault: node 1 (shoulder): a cable travelled over 20 mm, the module is not held in its homing "
        "clamps: home not set, nothing stored"
    ), line
    with connect(transport) as arm:
        shoulder = arm.node(1)
        assert shoulder.get_raw(shoulder.od["Home status"]) == 0
        assert shoulder.get_raw(shoulder.od["Homing result"]["State"]) == 6

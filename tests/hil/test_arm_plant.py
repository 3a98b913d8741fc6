"""The coupled arm (`cdra-sim --arm`, boards/sim/README.md "The coupled arm"): the three module
controllers in one process, their plants loaded by the gravity of the distal links and of a
payload at the tool tip, which `cdra sim payload KG` changes while the arm runs.

The sims here are this module's own (their own UDP port, storage, state files and control socket),
not the session's: the coupled arm is one process, which the session's power cycles of single
nodes cannot restart. What is checked is the plant (the firmware has no gravity feed-forward yet:
its position loops hold the arm and may sag under load):

- the true tool pose in the state files is the core's forward chain (3.35) of the true joints;
- the gravity moment on each platform is the statics of the links and payload beyond its joint,
  worked here from the arm file's masses;
- at rest the cables balance it, A t = -M (4.1), with the tensions the firmware measures: a
  heavier payload raises them by what the statics predict.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from coupled_arm import NODES, PORT, ArmSim, read_states
from hil_support import STATS, cdra_cli, netns_unavailable_reason

import cdra
import cdra.bus
from cdra.bus.motion import JOINT_MODE

pytestmark = pytest.mark.plant

# rad: every module off the vertical, so that every weight has a lever (phi well defined).
POSE = {1: [0.0, 0.1, 0.0], 2: [0.5], 3: [0.0, 0.2, 0.0]}
PAYLOADS = (0.0, 0.5)  # kg


def _rotation(arm: cdra.Arm, module: str, q: list[float]) -> np.ndarray:
    return np.asarray(arm.module(module).rotation(q), dtype=float)


def gravity_moments(arm: cdra.Arm, joints: dict[str, list[float]], payload_kg: float) -> dict[str, np.ndarray]:
    """M_k = R_Bk^T sum_{j >= k} (c_j - o_k) x m_j g (N m, base axes): the arm file's link masses
    and centres of mass (platform frames), the payload at the tool tip, each module's base frame
    at the previous platform frame times its mount (the mounts of the prototype: translations)."""
    spec = arm.spec
    g = np.array(spec.gravity)
    names = list(NODES.values())
    r_base = np.eye(3)
    origin = np.zeros(3)
    bases: list[tuple[np.ndarray, np.ndarray]] = []
    weights: list[tuple[np.ndarray, np.ndarray]] = []  # (where, force)
    for name in names:
        m = spec.modules[name]
        origin = origin + r_base @ np.array(m.mount.translation)
        bases.append((origin.copy(), r_base.copy()))
        r_platform = r_base @ _rotation(arm, name, joints[name])
        weights.append((origin + r_platform @ np.array(m.mass.com), m.mass.kg * g))
        r_base = r_platform
    tool = np.asarray(arm.tool_pose(joints), dtype=float)[:3, 3]
    weights.append((tool, payload_kg * g))
    out = {}
    for k, name in enumerate(names):
        o, r = bases[k]
        moment = sum(np.cross(at - o, f) for at, f in weights[k:])
        out[name] = 1e-3 * (r.T @ moment)
    return out


def firmware_tensions(arm: cdra.bus.ArmBus, n: int, cables: int) -> np.ndarray:
    node = arm.node(n)
    return np.array([float(node.get(node.od["Cable tension"][i])) for i in range(1, cables + 1)])


def test_payload_loads_the_arm_as_the_statics_predict(arm_sim: ArmSim) -> None:
    t = arm_sim.transport
    kin = cdra.Arm.load()
    with cdra.bus.connect(
        "udp_multicast", t.channel, sdo_timeout=t.sdo_timeout, state_timeout=t.state_timeout, port=PORT
    ) as bus:
        for n in NODES:
            assert bus.heartbeats.wait_for_state(n, {0x7F}, 15.0), f"node {n}: no heartbeat"
        bus.sync.period_s = t.wall(bus.settings.sync_period_s)
        # Every module enabled in joint mode, holding where it is (home: the arm stands
        # upright, no weight has a lever), before any moves, so that none falls.
        for n in NODES:
            node = bus.node(n)
            node.nmt("start")
            node.set_raw(node.od["Modes of operation"], JOINT_MODE)
            node.enable()
        for n in (3, 2, 1):
            cdra.bus.move_node(bus, bus.node(n), POSE[n], tolerance=0.05, timeout=t.wall(5.0))
        seen = {}
        for kg in PAYLOADS:
            r = cdra_cli("sim", "payload", repr(kg), "--runtime-dir", str(arm_sim.folder), "--json")
            assert r.json() == {"payload_kg": kg}
            docs = arm_sim.state_after(1.0)  # settled under the new load
            tensions = {n: firmware_tensions(bus, n, kin.module(NODES[n]).cables) for n in NODES}
            seen[kg] = (docs, tensions)

    for kg, (docs, tensions) in seen.items():
        joints = {NODES[n]: docs[n]["joints_rad"] for n in NODES}
        # The tool pose the sim reports is the core's chain (3.35) of its true joints (both
        # written with 9 significant digits).
        want = np.asarray(kin.tool_pose(joints), dtype=float)
        pose = docs[1]["tool_pose"]
        assert np.abs(np.array(pose["position_mm"]) - want[:3, 3]).max() < 1e-5
        assert np.abs(np.array(pose["rotation"]) - want[:3, :3]).max() < 1e-7
        assert all(d["payload_kg"] == kg for d in docs.values())
        # The gravity moment on each platform: the statics of what lies beyond its joint.
        statics = gravity_moments(kin, joints, kg)
        for n, name in NODES.items():
            got = np.array(docs[n]["gravity_moment_nm"])
            # (applied at the start of the last plant step, the joints are after it: 100 us apart)
            assert np.abs(got - statics[name]).max() < 1e-3 * np.abs(got).max() + 1e-4, (name, got, statics[name])
        # At rest the cables balance it: A t = -M (4.1, N mm), t the firmware's measured tensions.
        for n, name in NODES.items():
            m = kin.module(name)
            a = np.asarray(m.structure_matrix(joints[name]), dtype=float)
            cable_moment = a @ tensions[n]
            load = -1e3 * (statics[name][1:2] if m.dof == 1 else statics[name])
            assert np.abs(cable_moment - load).max() < 0.03 * np.abs(load).max() + 30.0, (name, kg, cable_moment, load)
    heavy, light = seen[PAYLOADS[1]], seen[PAYLOADS[0]]
    for n, name in NODES.items():
        change = heavy[1][n] - light[1][n]
        load_change = np.array(heavy[0][n]["gravity_moment_nm"]) - np.array(light[0][n]["gravity_moment_nm"])
        sag = np.array(heavy[0][n]["joints_rad"]) - np.array(POSE[n])
        STATS.add(
            f"coupled arm: {name}: {PAYLOADS[1]:g} kg at the tool tip (setpoints {POSE[n]} rad) "
            f"moved the measured tensions by {np.round(change, 1).tolist()} N; gravity moment "
            f"{np.round(light[0][n]['gravity_moment_nm'], 3).tolist()} -> "
            f"{np.round(heavy[0][n]['gravity_moment_nm'], 3).tolist()} N m; true joints - setpoints "
            f"{np.round(sag, 4).tolist()} rad (no gravity feed-forward yet)"
        )
        # The payload's moment is a real change of the load (the arm sags under it as well).
        assert np.abs(load_change).max() > 0.2, (name, load_change)


def _in_netns(ns: str, *cdra_args: str) -> subprocess.CompletedProcess[str]:
    command = ["ip", "netns", "exec", ns, sys.executable, "-m", "cdra.cli", *cdra_args]
    return subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)


def test_sim_up_coupled_starts_the_arm_that_sim_payload_drives(tmp_path: Path) -> None:
    """`cdra sim up --coupled` end to end, on the default bus: in a network namespace of its own
    (loopback only), so as not to meet the session's sims on their group and port."""
    if reason := netns_unavailable_reason():
        pytest.skip(reason)
    ns = f"cdra-hil-coupled-{os.getpid()}"
    subprocess.run(["ip", "netns", "add", ns], check=True)
    try:
        for args in (["link", "set", "lo", "up"], ["link", "set", "lo", "multicast", "on"]):
            subprocess.run(["ip", "-n", ns, *args], check=True)
        subprocess.run(["ip", "-n", ns, "route", "add", "224.0.0.0/4", "dev", "lo"], check=True)
        folder = ["--runtime-dir", str(tmp_path)]
        up = _in_netns(
            ns,
            "sim",
            "up",
            "--coupled",
            "--payload",
            "1.5",
            "--interface",
            "udp_multicast",
            "--state-files",
            *folder,
            "--json",
        )
        assert up.returncode == 0, up.stderr
        doc = json.loads(up.stdout)
        assert [n["node"] for n in doc["nodes"]] == [1, 2, 3]
        assert len({n["pid"] for n in doc["nodes"]}) == 1, "one process for the three"
        try:
            docs = read_states(tmp_path)
            assert all(d["payload_kg"] == 1.5 for d in docs.values())
            r = _in_netns(ns, "sim", "payload", "0.25", *folder, "--json")
            assert r.returncode == 0 and json.loads(r.stdout) == {"payload_kg": 0.25}, r.stderr
            end = time.monotonic() + 5.0
            while read_states(tmp_path)[3]["payload_kg"] != 0.25:
                assert time.monotonic() < end, "the payload did not reach the state files"
                time.sleep(0.05)
        finally:
            down = _in_netns(ns, "sim", "down", *folder, "--json")
        assert down.returncode == 0, down.stderr
        assert [n["node"] for n in json.loads(down.stdout)["stopped"]] == [1, 2, 3]
        assert not (tmp_path / "arm.ctl").exists(), "the control socket is removed on exit"
    finally:
        subprocess.run(["ip", "netns", "del", ns], check=False)


def test_payload_command_refuses_bad_input_and_a_missing_arm(tmp_path: Path) -> None:
    r = cdra_cli("sim", "payload", "2", "--runtime-dir", str(tmp_path))
    assert r.returncode == 2 and r.stderr.strip().startswith("cdra: error: no coupled arm runs in "), r.stderr
    r = cdra_cli("sim", "payload", "-1", "--runtime-dir", str(tmp_path))
    assert r.returncode == 2 and "expected a mass of 0 kg or more" in r.stderr, r.stderr

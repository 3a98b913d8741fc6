"""Issue 8 acceptance, the whole arm under a payload, on the coupled plant (`cdra-sim --arm`: every
platform loaded by the gravity of the links beyond it and a payload at the tool tip).

For each payload (1, 2 and 5 kg; the thesis claims about 5 kg, §5.2.5) the plant carries it
(`cdra.sim.set_payload`) and the firmware knows it (`ArmBus.move_to(..., payload_kg=)` sets 0x2110
on every module, whose laws then feed the statics forward, docs/control.md "Gravity and payload").
The arm then moves from a base posture (BASES, below) to seeded poses and back, each drawn within the
joint limits with a path the host's statics (`cdra.statics.arm_statics`) find feasible for that
payload (at 5 kg, near the base: only about 2 % of random poses hold 5 kg on 250 N cables):

- every true cable tension (the plant's state files, every 0.1 s of virtual time) and every
  tension the modules report on the bus (at every SYNC of the move) within [T_min, 250 N];
- at rest, the TRUE tool tip (the state file's tool pose) within 2.5 mm of the target's (the chain
  (3.35) of the drawn posture), the thesis prototype's repeatability.

And a move whose path the statics find infeasible for the payload is refused before anything
moves."""

from __future__ import annotations

import threading
from typing import Any

import numpy as np
import pytest
from coupled_arm import NODES, PORT, ArmSim
from hil_support import STATS

import cdra
import cdra.bus
from cdra import arm_path, statics
from cdra import sim as cdra_sim
from cdra.bus.errors import ParameterError

pytestmark = pytest.mark.plant

# The true tool tip's bound at rest (mm). Before the controllers corrected their cable lengths for
# the stretch under load (0x2030 sub 6, docs/control.md), the tip was 2.4-2.9 mm off at 2 kg.
TIP_MM = 2.5
PAYLOADS = (1.0, 2.0, 5.0)  # kg
MOVES = 2  # per payload
REST_S = 1.0  # virtual s after the arrival (within 0.02 rad) at which the arm is taken to be at rest
T_MIN = 5.0  # N, 0x2060 sub 1
T_MAX = 250.0  # N
# Every move starts and ends at its payload's base: a posture off the vertical (at theta = 0 phi is
# arbitrary, and the path from home would start at whatever phi the modules report). The first holds
# 1 and 2 kg; 5 kg needs the tool nearer above the shoulder.
BASE = np.array([0.0, 0.2, 0.0, 0.3, 0.0, 0.2, 0.0])
BASES = {1.0: BASE, 2.0: BASE, 5.0: np.array([0.0, 0.1, 0.0, 0.3, 0.0, 0.1, 0.0])}
NEAR_5KG = 0.4  # rad: 5 kg goals are drawn within this of the base on every joint


def posture_of(q: np.ndarray) -> dict[str, list[float]]:
    return {"shoulder": q[0:3].tolist(), "elbow": q[3:4].tolist(), "wrist": q[4:7].tolist()}


def feasible_path(arm: cdra.Arm, start: np.ndarray, goal: np.ndarray, kg: float) -> bool:
    """The check move_to makes (cdra.arm_path), on the path it plans, with 15 % more payload: the
    modules start a hair away from `start`, and a path on the edge of the feasible set would be
    refused from there."""
    path = arm_path.plan_arm_path(arm, posture_of(start), posture_of(goal))
    return arm_path.first_infeasible(arm, path.samples(), 1.15 * kg) is None


def seeded_goals(
    arm: cdra.Arm, kg: float, count: int, seed: int, base: np.ndarray = BASE, near: float | None = None
) -> list[np.ndarray]:
    """Poses within the joint limits, off the vertical (theta >= 0.1 rad: phi defined), whose
    straight joint path from `base` (the path move_to plans) the statics find feasible; drawn
    anywhere, or within `near` rad of `base` on every joint."""
    rng = np.random.default_rng(seed)
    goals: list[np.ndarray] = []
    while len(goals) < count:
        q = statics.random_joints(arm, rng) if near is None else base + rng.uniform(-near, near, 7)
        q[1] = min(q[1], 0.9)
        q[5] = min(q[5], 0.9)
        if q[1] < 0.1 or q[5] < 0.1 or q[3] < 0.1:
            continue
        within = all(arm.module(name).within_limits(a) for name, a in posture_of(q).items())
        if within and feasible_path(arm, base, q, kg):
            goals.append(q)
    return goals


def reported_tool(bus: cdra.bus.ArmBus, kin: cdra.Arm) -> np.ndarray:
    """The tool pose of the joints the modules report (TPDO1), chain (3.35)."""
    joints = {name: bus.node(n).telemetry().joints[: kin.module(name).dof] for n, name in NODES.items()}
    return np.asarray(kin.tool_pose(joints), dtype=float)


def true_tensions(docs: dict[int, dict[str, Any]]) -> np.ndarray:
    return np.concatenate([np.asarray(d["tensions_n"], dtype=float) for d in docs.values()])


def tool_position(docs: dict[int, dict[str, Any]]) -> np.ndarray:
    return np.asarray(docs[1]["tool_pose"]["position_mm"], dtype=float)


class TrueTensions(threading.Thread):
    """Every state file pass of the coupled arm while it runs: the range of the true tensions, in
    all and per payload the plant carries (`kg`, set by the test)."""

    def __init__(self, sim: ArmSim) -> None:
        super().__init__(daemon=True)
        self.sim, self.samples = sim, 0
        self.since = np.inf  # virtual s: samples before it are not counted (set before start)
        self.kg = 0.0
        self.by_kg: dict[float, tuple[float, float]] = {}
        self.done = threading.Event()

    def run(self) -> None:
        seen = -1.0
        while not self.done.is_set():
            docs = self.sim.state()
            if docs[1]["time_s"] != seen and docs[1]["time_s"] >= self.since:
                seen = docs[1]["time_s"]
                t = true_tensions(docs)
                self.samples += 1
                low, high = self.by_kg.get(self.kg, (np.inf, -np.inf))
                self.by_kg[self.kg] = (min(low, t.min()), max(high, t.max()))
            self.done.wait(0.03)

    @property
    def low(self) -> float:
        return min((low for low, _ in self.by_kg.values()), default=np.inf)

    @property
    def high(self) -> float:
        return max((high for _, high in self.by_kg.values()), default=-np.inf)


def reported_tensions(bus: cdra.bus.ArmBus, kin: cdra.Arm) -> np.ndarray:
    parts = []
    for n, name in NODES.items():
        tele = bus.node(n).telemetry()
        parts.append(np.asarray(tele.tensions[: kin.module(name).cables], dtype=float))
    return np.concatenate(parts)


def test_the_arm_carries_payloads_between_seeded_poses(arm_sim: ArmSim) -> None:
    t = arm_sim.transport
    kin = cdra.Arm.load()
    results: list[str] = []
    with cdra.bus.connect(
        "udp_multicast", t.channel, sdo_timeout=t.sdo_timeout, state_timeout=t.state_timeout, port=PORT
    ) as bus:
        for n in NODES:
            assert bus.heartbeats.wait_for_state(n, {0x7F}, 15.0), f"node {n}: no heartbeat"
        reported = [np.inf, -np.inf]
        watch = TrueTensions(arm_sim)

        def go(posture: dict[str, list[float]], kg: float, **options: Any) -> Any:
            return bus.move_to(
                posture,
                arm=kin,
                timeout=t.wall(10.0),
                tolerance=0.02,
                sync_period=t.wall(0.004),
                payload_kg=kg,
                **options,
            )

        def sample(_fraction: float, _error_mm: float) -> None:
            r = reported_tensions(bus, kin)
            reported[0], reported[1] = min(reported[0], r.min()), max(reported[1], r.max())

        try:
            home = {name: [0.0] * kin.module(name).dof for name in NODES.values()}
            for n in NODES:  # the coupled arm is under gravity (docs/control.md)
                bus.node(n).set((0x2111, 0), 1)
            go(home, 0.0)
            # From taut cables on: before the first enable they hang at 0 N. The state files lag the
            # bus by up to a write period (0.1 s virtual), more on a loaded machine: counted from a
            # pass written after the arrival.
            watch.since = arm_sim.state_after(0.2)[1]["time_s"]
            watch.start()
            for k, kg in enumerate(PAYLOADS):
                # At home the arm stands upright: no weight has a lever, so the payload changes there.
                go(home, kg)
                assert cdra_sim.set_payload(kg, arm_sim.folder) == kg
                watch.kg = kg
                base = posture_of(BASES[kg])
                go(base, kg)
                near = NEAR_5KG if kg >= 5.0 else None
                for goal in seeded_goals(kin, kg, MOVES, seed=900 + k, base=BASES[kg], near=near):
                    # By the posture: the IK of its tool pose may pick another of the arm's
                    # redundant postures (3.41), whose path the draw did not check.
                    target = np.asarray(kin.tool_pose(posture_of(goal)), dtype=float)
                    result = go(posture_of(goal), kg, on_progress=sample)
                    docs = arm_sim.state_after(REST_S)
                    tip = float(np.linalg.norm(tool_position(docs) - target[:3, 3]))
                    reported_tip = float(np.linalg.norm(reported_tool(bus, kin)[:3, 3] - target[:3, 3]))
                    results.append(
                        f"{kg:g} kg: tip {tip:.2f} mm from the target at rest (reported {reported_tip:.2f} mm; "
                        f"{result.tool_error_mm:.2f} mm on arrival), tracking max "
                        f"{max(result.tracking_error.values()):.4f} rad"
                    )
                    assert tip <= TIP_MM, results[-1]
                    go(base, kg)
                go(home, kg)
        finally:
            watch.done.set()
            if watch.ident is not None:
                watch.join(5.0)
    STATS.add(
        f"coupled arm acceptance: {len(results)} moves ({', '.join(results)}); true tensions over "
        f"{watch.samples} state-file passes in [{watch.low:.1f}, {watch.high:.1f}] N ("
        + ", ".join(f"{kg:g} kg: [{lo:.1f}, {hi:.1f}] N" for kg, (lo, hi) in sorted(watch.by_kg.items()))
        + f"); reported in "
        f"[{reported[0]:.1f}, {reported[1]:.1f}] N"
    )
    assert watch.samples > 10
    assert watch.low >= T_MIN and watch.high <= T_MAX, (watch.low, watch.high)
    assert reported[0] >= T_MIN and reported[1] <= T_MAX, reported


def test_a_path_infeasible_for_the_payload_is_refused_before_anything_moves(arm_sim: ArmSim) -> None:
    t = arm_sim.transport
    kin = cdra.Arm.load()
    rng = np.random.default_rng(77)
    while True:  # feasible for the arm alone, not with 5 kg at the tool point
        goal = seeded_goals(kin, 0.0, 1, seed=int(rng.integers(1 << 30)))[0]
        path = arm_path.plan_arm_path(kin, posture_of(BASE), posture_of(goal))
        if arm_path.first_infeasible(kin, path.samples(), 5.0) is not None:
            break
    with cdra.bus.connect(
        "udp_multicast", t.channel, sdo_timeout=t.sdo_timeout, state_timeout=t.state_timeout, port=PORT
    ) as bus:
        for n in NODES:
            assert bus.heartbeats.wait_for_state(n, {0x7F}, 15.0), f"node {n}: no heartbeat"
        for n in NODES:
            bus.node(n).set((0x2111, 0), 1)
        before = arm_sim.state()
        with pytest.raises(ParameterError, match=r"path refused, nothing moved: .*5 kg"):
            bus.move_to(posture_of(goal), arm=kin, timeout=t.wall(10.0), payload_kg=5.0)
        after = arm_sim.state_after(0.3)
        for n in NODES:
            moved = np.abs(np.array(after[n]["joints_rad"]) - np.array(before[n]["joints_rad"])).max()
            assert moved < 1e-3, (n, moved)

"""Issue 8 acceptance, per module: each module follows seeded random feasible targets in
orientation at the default loop rates and gains, on the sims' true plant (nominal geometry equal
to the truth). Each target is within the joint limits and tension-closed (§4.3.3); the module is
ramped there by `cdra.bus.move_node` and, settled, its TRUE orientation (the sim's state file) is
within 0.5 degree of the target's, measured as the angle of R_true^T R_target (the joint
coordinates themselves are not compared: phi is arbitrary near theta = 0). The tracking error
during the ramps (the modules' reported joints against the ramp's setpoint) is reported."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hil_support import STATS, Host, Sims

import cdra
import cdra.bus

pytestmark = pytest.mark.plant

NODES = {1: "shoulder", 2: "elbow", 3: "wrist"}
TARGETS = 3  # per module
SETTLED_RAD = math.radians(0.5)
SPEED = 0.5  # rad/s on the joint that moves furthest


def random_targets(module: cdra.arm.Module, seed: int) -> list[list[float]]:
    """Seeded targets within the joint limits and tension-closed: alpha in [0.15, 2.0] rad; phi
    anywhere, theta in [0.15, 0.9] rad (off the vertical, where phi means something), sigma in
    [-0.8, 0.8] rad; what fails the limits or closure is drawn again."""
    rng = np.random.default_rng(seed)
    out: list[list[float]] = []
    while len(out) < TARGETS:
        if module.dof == 1:
            q = [float(rng.uniform(0.15, 2.0))]
        else:
            q = [float(rng.uniform(-math.pi, math.pi)), float(rng.uniform(0.15, 0.9)), float(rng.uniform(-0.8, 0.8))]
        if module.within_limits(q) and module.closure(q).tension_closure:
            out.append(q)
    return out


def rotation_angle(a: np.ndarray, b: np.ndarray) -> float:
    c = (np.trace(a.T @ b) - 1.0) / 2.0
    return math.acos(max(-1.0, min(1.0, c)))


@pytest.mark.parametrize("node_id", sorted(NODES))
def test_module_follows_random_targets(clean: Host, sims: Sims, node_id: int) -> None:
    h, t = clean, clean.transport
    if t.name != "udp_multicast":
        pytest.skip("the acceptance runs on udp_multicast (the VM's vcan run keeps a reduced set)")
    name = NODES[node_id]
    module = cdra.Arm.load().module(name)
    sims.power_cycle(node_id, h.arm)
    h.dirty.add(node_id)
    node = h.node(node_id)
    start = [0.0] * module.dof
    settled: list[float] = []
    tracking: list[float] = []
    for target in random_targets(module, seed=800 + node_id):
        worst = [0.0]

        def track(
            s: float, _error: float, a: list[float] = start, b: list[float] = target, w: list[float] = worst
        ) -> None:
            joints = node.telemetry().joints[: len(b)]
            setpoint = [x + s * (y - x) for x, y in zip(a, b, strict=True)]
            if joints and module.dof == 1:
                w[0] = max(w[0], abs(joints[0] - setpoint[0]))
            elif joints:
                w[0] = max(w[0], rotation_angle(module.rotation(joints), module.rotation(setpoint)))

        result = cdra.bus.move_node(
            h.arm, node, target, speed=SPEED, tolerance=0.02, timeout=t.wall(6.0), on_progress=track
        )
        assert result.state.name == "OPERATION_ENABLED", node.fault_text()
        truth = sims.truth_after(node_id, sims.truth(node_id)["time_s"] + 0.3)
        true_r = module.rotation(truth["joints_rad"][: module.dof])
        settled.append(rotation_angle(np.asarray(true_r), np.asarray(module.rotation(target))))
        tracking.append(worst[0])
        start = target
    STATS.add(
        f"{t.name}: acceptance, {name}: {TARGETS} seeded targets at {SPEED} rad/s: settled error against "
        f"the true plant {np.degrees(settled).round(3).tolist()} deg; tracking error during the ramps "
        f"(reported - setpoint) max {np.degrees(tracking).round(2).tolist()} deg"
    )
    assert max(settled) <= SETTLED_RAD, np.degrees(settled)

"""The whole arm to a tool pose (docs/motion.md): `cdra move-arm` plans one path for the three
modules from the core's IK, checks it at every sample before anything moves, and streams it at
the SYNC rate with the joint rates (RPDO4), which the modules interpolate by cubic Hermite
segments with the cable rates and accelerations of their velocity and acceleration maps
(§3.2.2-3.3.3) fed forward. Checked against the sims' true plants."""

from __future__ import annotations

import numpy as np
import pytest
from hil_support import STATS, Host, Sims, cdra_cli, one_error_line

import cdra
import cdra.bus
from cdra.arm import MODULE_NAMES
from cdra.arm_path import arm_joints
from cdra.bus.drive import DriveState

NODES = {"shoulder": 1, "elbow": 2, "wrist": 3}
POSTURE = [0.3, 0.4, 0.1, 0.6, 0.2, 0.3, 0.0]  # the pose's posture; the IK picks its own redundancy
FAST = [1.0, 0.5, -0.2, 0.8, -0.5, 0.4, 0.3]
NOT_CLOSED = [-1.38, 1.19, 1.51, 0.0, 0.0, 0.0, 0.0]  # shoulder within its limits, not tension-closed
PAST_LIMIT = [0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0]  # elbow upper limit 2.44 rad
SYNC_S = 0.004
HOUSEKEEPING_S = 0.010  # the modules update their joint angles (TPDO1) at this period (0x2085 sub 2)


def _rounded(values: dict[str, float]) -> dict[str, float]:
    return {k: round(v, 4) for k, v in values.items()}


def _power_on(h: Host, sims: Sims) -> None:
    """Every module power-cycled, at the home pose, and marked to be settled after the test."""
    for n in NODES.values():
        sims.power_cycle(n, h.arm)
        h.dirty.add(n)


def _true_tool_position(arm: cdra.Arm, sims: Sims, after_s: float | None = None) -> tuple[np.ndarray, dict]:
    truths = {}
    for name, n in NODES.items():
        doc = sims.truth(n) if after_s is None else sims.truth_after(n, after_s)
        truths[name] = np.array(doc["joints_rad"])[: arm.module(name).dof]
    return np.asarray(arm.tool_pose(truths))[:3, 3], truths


@pytest.mark.plant
def test_move_arm_to_a_reachable_pose(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    _power_on(h, sims)
    arm = cdra.Arm.load()
    target = np.asarray(arm.tool_pose(arm_joints(arm, POSTURE)))
    pose = " ".join(repr(float(x)) for x in target[:3].ravel())
    args = ["move-arm", "--pose", pose, "--sync-period", repr(t.wall(SYNC_S)), "--timeout", repr(t.wall(5.0))]
    r = cdra_cli(*args, *t.bus_args, "--json")
    assert r.returncode == 0, r.stderr
    out = r.json()
    # The tool within a few mm of the IK target, by the modules' own reported angles, and by the
    # true plants (the firmware's angles come from the encoders, which do not see cable stretch).
    # move-arm returns once every module is within its arrival tolerance (0.005 rad of rotation),
    # which leaves the tool up to 0.005 rad times each module's lever to it: about 4.6 mm from the
    # shoulder (575 mm), elbow (275 mm) and wrist (75 mm) together; seen from 1.2 to 3.1 mm.
    assert out["tool_error_mm"] < 0.005 * (575.0 + 275.0 + 75.0), out
    reported_p = np.asarray(arm.tool_pose(out["joints"]))[:3, 3]
    assert np.linalg.norm(reported_p - target[:3, 3]) == pytest.approx(out["tool_error_mm"], abs=1e-6)
    first = sims.truth(1)
    true_p, truths = _true_tool_position(arm, sims, first["time_s"] + 0.15)
    true_error = float(np.linalg.norm(true_p - target[:3, 3]))
    assert true_error < 5.0
    # Started and ended together: each module's 5 % and 95 % marks of its way, from its TPDO1
    # angles, which the modules refresh every 10 ms.
    starts = [out["started"][n] for n in MODULE_NAMES]
    ends = [out["ended"][n] for n in MODULE_NAMES]
    assert all(x is not None for x in starts + ends), out
    start_spread, end_spread = max(starts) - min(starts), max(ends) - min(ends)
    STATS.add(
        f"{t.name}: move-arm to {np.round(target[:3, 3], 1).tolist()} mm: path {out['duration_s']:.3f} s, "
        f"arrived at {out['time_s']:.3f} s; tool error {out['tool_error_mm']:.2f} mm by the modules' angles, "
        f"{true_error:.2f} mm by the true plants; 5 % marks {np.round(starts, 3).tolist()} s (spread "
        f"{start_spread * 1e3:.0f} ms), 95 % marks {np.round(ends, 3).tolist()} s (spread {end_spread * 1e3:.0f} ms); "
        f"tracking error {_rounded(out['tracking_error'])} rad"
    )
    # What the marks can resolve: each module's angles are refreshed every 10 ms and read by a
    # host thread every SYNC period on a loaded machine; measured 4-52 ms (docs/motion.md).
    window = 0.06
    assert start_spread <= window
    assert end_spread <= window
    for name, n in NODES.items():
        assert h.node(n).drive_state() == DriveState.OPERATION_ENABLED  # holding the pose
        assert np.abs(truths[name] - np.array(out["target"][name])).max() < 0.02


@pytest.mark.parametrize(
    ("angles", "reason"),
    [(NOT_CLOSED, "shoulder: not tension-closed"), (PAST_LIMIT, "elbow: alpha = ")],
    ids=["no-closure", "joint-limit"],
)
def test_a_refused_path_moves_nothing(clean: Host, sims: Sims, angles: list[float], reason: str) -> None:
    h, t = clean, clean.transport
    before = {n: sims.truth(n) for n in NODES.values()}
    args = ["move-arm", "--angles", ",".join(repr(x) for x in angles), "--sync-period", repr(t.wall(SYNC_S))]
    r = cdra_cli(*args, *t.bus_args)
    line = one_error_line(r)
    assert "path refused, nothing moved: sample " in line
    assert reason in line
    for n in NODES.values():
        node = h.node(n)
        assert node.nmt_state == "PRE-OPERATIONAL"  # not even started
        assert node.drive_state() == DriveState.SWITCH_ON_DISABLED
        after = sims.truth_after(n, before[n]["time_s"] + 0.25)
        assert np.allclose(after["joints_rad"], before[n]["joints_rad"], atol=1e-3)


@pytest.mark.plant
def test_tracking_error_with_and_without_the_joint_rates(clean: Host, sims: Sims) -> None:
    """The same path twice from the home pose, with and without the joint rates (RPDO4): both
    arrive, and the tracking errors are measured and reported (docs/motion.md, Measured: with
    the rates it is not yet reliably smaller on a host whose SYNCs jitter)."""
    h, t = clean, clean.transport
    arm = cdra.Arm.load()
    goal = arm_joints(arm, FAST)
    rms: dict[bool, dict[str, float]] = {}
    per_module: dict[bool, dict[str, float]] = {}
    for feedforward in (False, True):
        _power_on(h, sims)
        result = h.arm.move_to(
            goal,
            arm=arm,
            joint_rate=0.8,
            feedforward=feedforward,
            sync_period=t.wall(SYNC_S),
            timeout=t.wall(5.0),
        )
        assert result.tool_error_mm < 3.0
        per_module[feedforward] = result.tracking_error
        rms[feedforward] = result.tracking_rms
        h.arm.sync.stop()
    STATS.add(
        f"{t.name}: move-arm tracking error (max rotation between TPDO1 angles and the path, rad, "
        f"0.8 rad/s path): without the joint rates {_rounded(per_module[False])}, "
        f"with {_rounded(per_module[True])}; RMS without {_rounded(rms[False])}, with {_rounded(rms[True])}"
    )
    # Both arrive (move_to's tolerance, above) and follow the path. The bound is loose: on a
    # loaded machine either mode's RMS has reached 0.2 rad (docs/motion.md, Measured).
    assert max(rms[False].values()) < 0.5
    assert max(rms[True].values()) < 0.5

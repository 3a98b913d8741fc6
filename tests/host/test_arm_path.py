"""The arm's joint-space path (cdra.arm_path, docs/motion.md): one quintic time scaling for all
seven joints, timed for the slowest joint or cable, and the feasibility check of every sample
(joint limits; tension closure, §4.3.3) that runs before `cdra move-arm` moves anything."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cdra
from cdra.arm import MODULE_NAMES
from cdra.arm_path import arm_joints, first_infeasible, flat, plan_arm_path, posture_issue

HOME = [0.0] * 7
TILTED = [0.1, 0.2, 0.05, 0.1, -0.2, 0.1, 0.0]
GOAL = [0.6, 0.8, -0.3, 1.2, -0.5, 0.4, 0.2]
NOT_CLOSED_SHOULDER = [-1.38, 1.19, 1.51, 0.0, 0.0, 0.0, 0.0]  # within the limits, not tension-closed


def _rates(path: cdra.arm_path.ArmPath, count: int = 2001) -> tuple[np.ndarray, np.ndarray]:
    """Joint rates by the path's own derivative and cable rates by differences of the lengths."""
    times = np.linspace(0.0, path.duration, count)
    joints = [path.at(float(t)) for t in times]
    joint_rates = np.array([flat(v) for _, v in joints])
    lengths = np.array([np.concatenate([path.arm.module(n).lengths(q[n]) for n in MODULE_NAMES]) for q, _ in joints])
    cable_rates = np.diff(lengths, axis=0) / np.diff(times)[:, None]
    return joint_rates, cable_rates


def test_all_joints_start_and_end_together_at_rest(arm: cdra.Arm) -> None:
    path = plan_arm_path(arm, arm_joints(arm, TILTED), arm_joints(arm, GOAL))
    q0, v0 = path.at(0.0)
    q1, v1 = path.at(path.duration)
    assert flat(q0) == pytest.approx(TILTED, abs=1e-12)
    assert flat(q1) == pytest.approx(GOAL, abs=1e-12)
    assert flat(v0) == pytest.approx([0.0] * 7, abs=1e-12)
    assert flat(v1) == pytest.approx([0.0] * 7, abs=1e-12)
    # One time scaling: at any time every joint has covered the same fraction of its way.
    q, _ = path.at(0.3 * path.duration)
    fractions = [(x - a) / (g - a) for x, a, g in zip(flat(q), TILTED, GOAL, strict=True) if g != a]
    assert max(fractions) - min(fractions) < 1e-12


def test_an_untilted_module_takes_the_goals_phi(arm: cdra.Arm) -> None:
    """At theta = 0 a spherical module's phi is arbitrary (R = Rz(sigma), 3.23): the path tilts
    straight from the same orientation, as the firmware's reference does."""
    start = [2.5, 0.0, 0.3, 0.0, -1.0, 0.0, 0.0]
    path = plan_arm_path(arm, arm_joints(arm, start), arm_joints(arm, GOAL))
    assert path.start["shoulder"][0] == GOAL[0] and path.start["wrist"][0] == GOAL[4]
    for name in ("shoulder", "wrist"):
        m = arm.module(name)
        assert np.allclose(m.rotation(path.start[name]), m.rotation(arm_joints(arm, start)[name]), atol=1e-12)


def test_the_joint_rate_limit_sets_the_duration_of_a_long_move(arm: cdra.Arm) -> None:
    path = plan_arm_path(arm, arm_joints(arm, HOME), arm_joints(arm, GOAL), joint_rate=0.5, cable_speed=1e6)
    joint_rates, _ = _rates(path)
    assert np.max(np.abs(joint_rates)) == pytest.approx(0.5, rel=1e-3)  # the elbow's 1.2 rad at the limit
    assert path.duration == pytest.approx(1.875 * 1.2 / 0.5)


def test_no_cable_exceeds_the_spooling_speed(arm: cdra.Arm) -> None:
    path = plan_arm_path(arm, arm_joints(arm, HOME), arm_joints(arm, GOAL), joint_rate=100.0, cable_speed=50.0)
    _, cable_rates = _rates(path)
    peak = float(np.max(np.abs(cable_rates)))
    assert peak <= 50.0 * 1.01
    assert peak >= 50.0 * 0.95  # the cable limit, not the joints', timed it


def test_phi_goes_the_short_way_round(arm: cdra.Arm) -> None:
    start = [3.0, 0.5, 0.0, 0.5, 0.0, 0.3, 0.0]
    goal = [-3.0, 0.5, 0.0, 0.5, 0.0, 0.3, 0.0]
    path = plan_arm_path(arm, arm_joints(arm, start), arm_joints(arm, goal))
    assert path.delta["shoulder"][0] == pytest.approx(2 * math.pi - 6.0)
    assert all(abs(q["shoulder"][0]) <= math.pi for q in path.samples())


def test_a_feasible_path_has_no_infeasible_sample(arm: cdra.Arm) -> None:
    path = plan_arm_path(arm, arm_joints(arm, HOME), arm_joints(arm, GOAL))
    samples = path.samples()
    assert len(samples) >= 120  # 1.2 rad in steps of at most 0.01 rad
    assert first_infeasible(arm, samples) is None


def test_the_first_sample_out_of_a_joint_limit_is_named(arm: cdra.Arm) -> None:
    goal = [0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0]  # the elbow's upper limit is 2.44 rad
    path = plan_arm_path(arm, arm_joints(arm, HOME), arm_joints(arm, goal))
    samples = path.samples()
    bad = first_infeasible(arm, samples)
    assert bad is not None
    assert bad.joints["elbow"][0] > arm.module("elbow").geometry.upper[0]
    assert samples[bad.index - 1]["elbow"][0] <= arm.module("elbow").geometry.upper[0]
    assert bad.reason.startswith("elbow: alpha = ")
    assert "outside" in str(bad) and f"sample {bad.index} of {len(samples) - 1}" in str(bad)


def test_the_first_sample_without_tension_closure_is_named(arm: cdra.Arm) -> None:
    path = plan_arm_path(arm, arm_joints(arm, HOME), arm_joints(arm, NOT_CLOSED_SHOULDER))
    samples = path.samples()
    bad = first_infeasible(arm, samples)
    assert bad is not None and bad.index > 0
    assert bad.reason.startswith("shoulder: not tension-closed")
    # The verdict is the core's §4.3.3 test on A, checked here through the structure matrix.
    shoulder = arm.module("shoulder")
    assert not cdra.arm.tension_closed(shoulder.structure_matrix(bad.joints["shoulder"]))
    assert cdra.arm.tension_closed(shoulder.structure_matrix(samples[bad.index - 1]["shoulder"]))
    assert posture_issue(arm, samples[0]) is None


def test_seven_angles_are_required(arm: cdra.Arm) -> None:
    with pytest.raises(ValueError, match="expected 7 joint angles"):
        arm_joints(arm, [0.0] * 6)

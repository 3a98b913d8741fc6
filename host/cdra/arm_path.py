"""A joint-space path of the whole arm and its feasibility check (docs/motion.md).

`plan_arm_path(arm, start, goal)` joins two postures of the three modules by one straight line
in joint space with one time scaling, the quintic s(t) = 10 u^3 - 15 u^4 + 6 u^5 (u = t / D: rest
to rest, continuous acceleration), so all seven joints start and end together. D is the shortest
that keeps every joint within its rate limit and every cable within its spooling speed: the
slowest module sets it, the others slow to match. `first_infeasible(arm, samples)` checks a
sampled path before anything moves: the joint limits and the tension closure (§4.3.3, the core's
test) of every module at every sample.

    >>> from cdra.arm import Arm
    >>> arm = Arm.load()
    >>> path = plan_arm_path(arm, arm_joints(arm, [0] * 7), arm_joints(arm, [0.2, 0.3, 0, 0.5, 0, 0.2, 0]))
    >>> first_infeasible(arm, path.samples()) is None
    True
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from cdra.arm import MODULE_NAMES, Arm
from cdra.statics import arm_statics

FloatArray = npt.NDArray[np.float64]
Joints = dict[str, FloatArray]  # per module: (phi, theta, sigma) or (alpha,), rad

PEAK_RATE = 1.875  # max of ds/du for the quintic s(u) = 10 u^3 - 15 u^4 + 6 u^5
DEFAULT_JOINT_RATE = 0.5  # rad/s, as `cdra move`; the firmware limits the reference to 1 rad/s
DEFAULT_CABLE_SPEED = 240.0  # mm/s: 80 % of the unit's 300 mm/s (0x2030 sub 4), room for the loops
SAMPLE_STEP = 0.01  # rad: the largest joint step between two checked samples
UNTILTED = 1e-3  # rad: a theta this small leaves phi undefined (the firmware's kUntilted)
FULL_CIRCLE = 2 * math.pi - 1e-3  # a phi range this wide wraps (the firmware's rule, setpoint.cc)


def arm_joints(arm: Arm, angles: Sequence[float]) -> Joints:
    """The seven joint angles (shoulder phi, theta, sigma; elbow alpha; wrist phi, theta, sigma) per module."""
    values = [float(x) for x in angles]
    dofs = [arm.module(n).dof for n in MODULE_NAMES]
    if len(values) != sum(dofs):
        raise ValueError(f"angles: expected {sum(dofs)} joint angles (rad), got {len(values)}")
    out: Joints = {}
    k = 0
    for name, dof in zip(MODULE_NAMES, dofs, strict=True):
        out[name] = np.array(values[k : k + dof], dtype=np.float64)
        k += dof
    return out


def flat(joints: Mapping[str, npt.ArrayLike]) -> list[float]:
    """The seven angles of a per-module posture, in the order of `arm_joints`."""
    return [float(x) for n in MODULE_NAMES for x in np.asarray(joints[n], dtype=np.float64)]


def _wraps(arm: Arm, name: str) -> bool:
    g = arm.module(name).geometry
    return arm.module(name).dof == 3 and float(g.upper[0] - g.lower[0]) >= FULL_CIRCLE


def _way(arm: Arm, name: str, a: FloatArray, b: FloatArray) -> FloatArray:
    d = np.asarray(b, dtype=np.float64) - np.asarray(a, dtype=np.float64)
    if _wraps(arm, name):  # phi goes the short way round, as the firmware's reference does
        d[0] = math.remainder(d[0], 2 * math.pi)
    return d


def _wrap(arm: Arm, name: str, q: FloatArray) -> FloatArray:
    if _wraps(arm, name) and abs(q[0]) > math.pi:
        q = q.copy()
        q[0] = math.remainder(q[0], 2 * math.pi)
    return q


@dataclass(frozen=True)
class ArmPath:
    """q(t) = start + s(t / duration) delta for every module, s the quintic rest-to-rest scaling."""

    arm: Arm
    start: Joints
    delta: Joints
    duration: float  # s

    def _s(self, t: float) -> tuple[float, float]:
        if self.duration <= 0:
            return 1.0, 0.0
        u = min(max(t / self.duration, 0.0), 1.0)
        s = u**3 * (10 - 15 * u + 6 * u * u)
        ds = 30 * u * u * (1 - u) ** 2 / self.duration
        return s, ds

    def at(self, t: float) -> tuple[Joints, Joints]:
        """The joint angles and rates (rad/s) of every module at t (s) from the start."""
        s, ds = self._s(t)
        q = {n: _wrap(self.arm, n, self.start[n] + s * self.delta[n]) for n in MODULE_NAMES}
        v = {n: ds * self.delta[n] for n in MODULE_NAMES}
        return q, v

    @property
    def goal(self) -> Joints:
        return self.at(self.duration)[0]

    def samples(self, step: float = SAMPLE_STEP) -> list[Joints]:
        """Postures along the path, no joint more than `step` rad from the next, both ends included."""
        reach = max(float(np.max(np.abs(d))) for d in self.delta.values())
        count = max(1, math.ceil(reach / step))
        return [
            {n: _wrap(self.arm, n, self.start[n] + (k / count) * self.delta[n]) for n in MODULE_NAMES}
            for k in range(count + 1)
        ]


def _cable_reach(arm: Arm, path: ArmPath) -> float:
    """max over the path of |dl/ds| (mm per unit of s), from differences of the cable lengths."""
    postures = path.samples()
    count = len(postures) - 1
    worst = 0.0
    for a, b in itertools.pairwise(postures):
        for n in MODULE_NAMES:
            m = arm.module(n)
            dl = np.abs(m.lengths(b[n]) - m.lengths(a[n])) * count
            worst = max(worst, float(np.max(dl)))
    return worst


def plan_arm_path(
    arm: Arm,
    start: Mapping[str, npt.ArrayLike],
    goal: Mapping[str, npt.ArrayLike],
    *,
    joint_rate: float = DEFAULT_JOINT_RATE,
    cable_speed: float = DEFAULT_CABLE_SPEED,
    min_duration: float = 0.0,
) -> ArmPath:
    """The straight joint-space path from start to goal, as fast as the rate limits allow.

    Peak rates of the quintic are 1.875 / D times the distance: D is the smallest with every
    joint at most `joint_rate` (rad/s) and every cable at most `cable_speed` (mm/s) anywhere on
    the path, and at least `min_duration` (s).
    """
    if not (joint_rate > 0 and cable_speed > 0):
        raise ValueError("joint rate and cable speed limits must be positive")
    a = {n: np.asarray(start[n], dtype=np.float64).copy() for n in MODULE_NAMES}
    for n in MODULE_NAMES:
        # Untilted (R = Rz(sigma), 3.23), a spherical module has no phi of its own: the goal's
        # makes the path a straight tilt, as the firmware's reference does (setpoint.h).
        if arm.module(n).dof == 3 and abs(a[n][1]) < UNTILTED:
            a[n][0] = float(np.asarray(goal[n], dtype=np.float64)[0])
    delta = {n: _way(arm, n, a[n], np.asarray(goal[n], dtype=np.float64)) for n in MODULE_NAMES}
    unit = ArmPath(arm, a, delta, 1.0)
    reach = max(float(np.max(np.abs(d))) for d in delta.values())
    duration = max(PEAK_RATE * reach / joint_rate, PEAK_RATE * _cable_reach(arm, unit) / cable_speed, min_duration)
    return ArmPath(arm, a, delta, duration)


@dataclass(frozen=True)
class Infeasible:
    """The first sample of a path the arm cannot take, and why."""

    index: int  # of the sample
    count: int  # samples in all
    joints: Joints
    reason: str  # e.g. "wrist: theta = 1.9 rad is outside [-1.4, 1.4] rad"

    def __str__(self) -> str:
        where = ", ".join(f"{x:.4f}" for x in flat(self.joints))
        return f"sample {self.index} of {self.count - 1} (joints {where}): {self.reason}"


def posture_issue(arm: Arm, joints: Mapping[str, npt.ArrayLike], payload_kg: float | None = None) -> str | None:
    """Why the arm cannot be at this posture (None if it can): a joint limit, no tension closure,
    or, with `payload_kg`, no tensions within the controller's bounds that hold the links' weight
    and that payload at the tool point (`cdra.statics.arm_statics`, docs/control.md "Gravity and
    payload")."""
    for name in MODULE_NAMES:
        m = arm.module(name)
        q = m.angles(joints[name])
        lower, upper = m.geometry.lower, m.geometry.upper
        for k, joint in enumerate(m.joint_names):
            if not lower[k] <= q[k] <= upper[k]:
                return f"{name}: {joint} = {q[k]:.4f} rad is outside [{lower[k]:.4f}, {upper[k]:.4f}] rad"
        if not m.closure(q).tension_closure:
            return f"{name}: not tension-closed (§4.3.3): the cables cannot hold this posture"
    if payload_kg is None:
        return None
    held = arm_statics(arm, np.concatenate([np.asarray(joints[n], dtype=np.float64) for n in MODULE_NAMES]), payload_kg)
    for name, module in held.modules.items():
        if not module.feasible:
            return f"{name}: no tensions within the bounds hold the arm with {payload_kg:g} kg at the tool point"
    return None


def first_infeasible(
    arm: Arm, samples: Sequence[Mapping[str, npt.ArrayLike]], payload_kg: float | None = None
) -> Infeasible | None:
    """The first sample where `posture_issue` finds a reason, or None if the whole path is feasible."""
    for k, joints in enumerate(samples):
        reason = posture_issue(arm, joints, payload_kg)
        if reason is not None:
            posture = {n: np.asarray(joints[n], dtype=np.float64) for n in MODULE_NAMES}
            return Infeasible(k, len(samples), posture, reason)
    return None

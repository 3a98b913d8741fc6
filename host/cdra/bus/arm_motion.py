"""The whole arm to a tool pose over the bus: `move_arm`, what `cdra move-arm` and `ArmBus.move_to` run.

The core's IK (3.36-3.43) gives the goal posture; `cdra.arm_path` joins the modules' present
posture to it by one joint-space path, timed for the slowest joint or cable; the path is checked
at every sample before anything moves; then every SYNC the three modules get their point of the
path, with its joint rates (RPDO4) if `feedforward=True` (docs/motion.md).

>>> import cdra.bus
>>> with cdra.bus.connect() as bus:  # doctest: +SKIP
...     result = bus.move_to(pose)      # 4x4 T_OF, mm
...     result.tool_error_mm            # 0.4
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import numpy.typing as npt

from cdra.arm import MODULE_NAMES, Arm
from cdra.arm_path import (
    DEFAULT_CABLE_SPEED,
    DEFAULT_JOINT_RATE,
    ArmPath,
    Joints,
    first_infeasible,
    plan_arm_path,
)
from cdra.bus.drive import CW_ENABLE_OPERATION, JOINT_MODE, SW_TARGET_REACHED, DriveState
from cdra.bus.errors import ParameterError, RuntimeFault

if TYPE_CHECKING:
    from cdra.bus.network import SyncProducer
    from cdra.bus.node import ModuleNode, RpdoSender


class MotionHost(Protocol):
    """What a move uses of the host's connection (an ArmBus, whose move_to calls move_arm),
    declared here so that this module need not import the connection."""

    sync: SyncProducer
    settings: Any  # cdra.bus.protocol's settings: sync_period_s

    def node(self, key: int | str, check: bool = False) -> ModuleNode: ...

    def check(self) -> None: ...

    def set_payload(self, kg: float, nodes: list[ModuleNode] | None = None) -> None: ...


PROGRESS_PERIOD_S = 0.05  # on_progress calls, about 20 per second
ARRIVAL_MARKS = (0.05, 0.95)  # the fractions of its way at which a module counts as started, ended


@dataclass(frozen=True)
class ArmMoveResult:
    """Where the arm ended, by the modules' own reports (TPDO1), and how the move went."""

    target: dict[str, list[float]]  # rad: the goal posture (the IK's)
    joints: dict[str, list[float]]  # rad: as the modules report them at the end
    tool_error_mm: float  # |p_tool(joints) - p_tool(target)|, the tool position error
    duration_s: float  # of the planned path
    time_s: float  # from the first setpoint to the arrival of the last module
    tracking_error: dict[str, float]  # rad: max rotation between reported and planned during the path
    tracking_rms: dict[str, float]  # rad: its root mean square over the path's samples
    started: dict[str, float | None] = field(default_factory=dict)  # s: 5 % of its way (None: no way)
    ended: dict[str, float | None] = field(default_factory=dict)  # s: 95 % of its way
    feedforward: bool = True

    def to_json(self) -> dict[str, Any]:
        return {
            "joints": self.joints,
            "target": self.target,
            "tool_error_mm": self.tool_error_mm,
            "duration_s": self.duration_s,
            "time_s": self.time_s,
            "tracking_error": self.tracking_error,
            "tracking_rms": self.tracking_rms,
            "started": self.started,
            "ended": self.ended,
            "feedforward": self.feedforward,
        }


def goal_posture(arm: Arm, target: npt.ArrayLike | Mapping[str, Any], theta_os2: float | None = None) -> Joints:
    """The goal posture: the IK of a tool pose (4x4 or 12 numbers), or per-module joint angles as given.

    ParameterError if the pose has no feasible IK (the IK's reasons).
    """
    if isinstance(target, Mapping):
        return {n: arm.module(n).angles(target[n]) for n in MODULE_NAMES}
    try:
        solution = arm.ik(target, theta_os2=theta_os2)
    except ValueError as e:
        raise ParameterError(f"target pose: {e}") from None
    if not solution.feasible:
        raise ParameterError(f"target pose: no feasible posture ({'; '.join(solution.reasons)})")
    return {n: np.asarray(solution.joints[n], dtype=np.float64) for n in MODULE_NAMES}


def _start_posture(node: ModuleNode, dof: int) -> list[float]:
    """Where the module's reference is: its held setpoint after a quick stop, else its measured angles."""
    od = node.od
    angles = [node.get(od["Joint angle"][k + 1]) for k in range(dof)]
    if node.resumes_hold():
        return [node.get(od["Joint angle setpoint"][k + 1]) for k in range(dof)]
    return angles


class _Streamer:
    """The SYNC hook: before each SYNC, every module's point of the path one period ahead.

    A synchronous RPDO is applied at the next SYNC and reached one period later, so the setpoint
    sent before the k-th SYNC of the move is q(k T): the reference is at q(t) at t. The path's
    time counts SYNCs in the modules' own SYNC period T (0x1006), which is what their
    interpolation assumes, however fast the host's clock runs against theirs.
    """

    def __init__(self, path: ArmPath, senders: dict[str, RpdoSender], period: float, feedforward: bool) -> None:
        self.path = path
        self.senders = senders
        self.period = period  # s, the modules' SYNC period
        self.feedforward = feedforward
        self.k: int | None = None  # SYNCs since the move started; None: holding the start
        self._lock = threading.Lock()

    def go(self) -> None:
        with self._lock:
            self.k = 0

    @property
    def elapsed(self) -> float:
        """The path's time the modules' references have reached (s)."""
        with self._lock:
            return 0.0 if self.k is None else max(0, self.k - 1) * self.period

    def __call__(self) -> None:
        with self._lock:
            if self.k is None:
                t = 0.0
            else:
                self.k += 1
                t = self.k * self.period
        q, v = self.path.at(t)
        for name, sender in self.senders.items():
            sender.set(CW_ENABLE_OPERATION, [float(x) for x in q[name]])
            sender.set_rates([float(x) for x in v[name]] if self.feedforward and self.k is not None else None)
            sender()


def _distance(arm: Arm, name: str, a: npt.ArrayLike, b: npt.ArrayLike) -> float:
    """The angle (rad) of the rotation between two postures of a module. Not a difference of joint
    angles: at theta = 0 a spherical module's phi is arbitrary (3.23), and the firmware's FK
    reports any phi there, with sigma to match."""
    m = arm.module(name)
    r = m.rotation(np.asarray(a, dtype=np.float64)[: m.dof]).T @ m.rotation(np.asarray(b, dtype=np.float64)[: m.dof])
    return math.acos(max(-1.0, min(1.0, (float(np.trace(r)) - 1.0) / 2.0)))


def _progress(arm: Arm, path: ArmPath, goal: Joints, name: str, measured: list[float]) -> float | None:
    """How far along its way (0 start, 1 goal) the module is, by its distances to both ends."""
    if _distance(arm, name, path.start[name], goal[name]) < 1e-6:
        return None
    gone = _distance(arm, name, path.start[name], measured)
    rest = _distance(arm, name, measured, goal[name])
    return gone / (gone + rest)


def _tool_position(arm: Arm, joints: Mapping[str, Any]) -> npt.NDArray[np.float64]:
    return np.asarray(arm.tool_pose(joints), dtype=np.float64)[:3, 3]


def move_arm(
    bus: MotionHost,
    target: npt.ArrayLike | Mapping[str, Any],
    *,
    arm: Arm | None = None,
    theta_os2: float | None = None,
    joint_rate: float = DEFAULT_JOINT_RATE,
    cable_speed: float = DEFAULT_CABLE_SPEED,
    tolerance: float = 0.005,
    timeout: float = 10.0,
    feedforward: bool = False,
    sync_period: float | None = None,
    on_progress: Callable[[float, float], None] | None = None,
    payload_kg: float | None = None,
) -> ArmMoveResult:
    """Moves all three modules together to a tool pose (or a posture) and returns where they ended.

    target: T_OF (4x4 or 12 numbers, mm) for the core's IK, or {"shoulder": [3], "elbow": [1],
    "wrist": [3]} joint angles (rad). The path starts where the modules are (their held setpoints
    after a quick stop), keeps every joint within `joint_rate` (rad/s) and every cable within
    `cable_speed` (mm/s), and is refused before anything moves (ParameterError naming the first
    infeasible sample) if it leaves a joint limit or the tension closure anywhere. Streamed at the
    SYNC rate, with the joint rates fed forward (RPDO4) if `feedforward` (not the default: on a
    host whose SYNCs jitter it does not yet track better, docs/motion.md), then held
    until every module is within `tolerance` (rad, the angle of the rotation between its reported
    and its goal orientation) of the goal. `on_progress(fraction, error_mm)`:
    the fraction of the path's time and the tool position's distance from the target, by the
    modules' reports. The modules stay enabled, holding the goal (as after `move_node`).
    With the modules' gravity compensation on (0x2111), the path must also be statically
    feasible: at every sample the controllers' tensions must hold the links' weight and the
    payload at the tool point (`cdra.statics.arm_statics`). The payload is `payload_kg`, written
    to every module (0x2110, `ArmBus.set_payload`) once the path is accepted; without it, the
    payload the shoulder's 0x2110 holds now. A `payload_kg` with the compensation off is refused.
    RuntimeFault if a module faults or does not arrive `timeout` s after the path's end.
    """
    arm = arm or Arm.load()
    goal = goal_posture(arm, target, theta_os2)
    nodes = {name: bus.node(name, check=True) for name in MODULE_NAMES}
    # Within the limits: a module at home on its limit (the elbow's alpha = 0) may read a hair
    # beyond it, and the path starts from its nearest posture within them.
    start = {
        n: np.clip(
            np.asarray(_start_posture(nodes[n], arm.module(n).dof), dtype=np.float64),
            arm.module(n).geometry.lower[: arm.module(n).dof],
            arm.module(n).geometry.upper[: arm.module(n).dof],
        )
        for n in MODULE_NAMES
    }
    path = plan_arm_path(arm, start, goal, joint_rate=joint_rate, cable_speed=cable_speed)
    if payload_kg is not None and not (math.isfinite(payload_kg) and payload_kg >= 0.0):
        raise ParameterError(f"payload: expected a finite mass >= 0 kg, got {payload_kg!r}")
    shoulder = nodes["shoulder"]
    compensating = bool(shoulder.get(shoulder.od["Gravity compensation"]))
    if payload_kg is not None and not compensating:
        raise ParameterError(
            "payload: the modules' gravity compensation is off (0x2111 = 0), they would not carry it: "
            "write 1 to 0x2111 on every module first (docs/control.md, 'Gravity and payload')"
        )
    carried = None  # without compensation the modules assume no gravity, and so does the check
    if compensating:
        carried = float(shoulder.get(shoulder.od["Payload mass"])) if payload_kg is None else float(payload_kg)
    bad = first_infeasible(arm, path.samples(), carried)
    if bad is not None:  # before any command to a node
        raise ParameterError(f"path refused, nothing moved: {bad}")
    if payload_kg is not None:
        bus.set_payload(payload_kg, list(nodes.values()))
    # Enabled already (a previous move's hold): taut, and under a load its length error may
    # stay outside the target-reached window, so only the others are waited for.
    holding = {n for n, node in nodes.items() if node.drive_state() == DriveState.OPERATION_ENABLED}
    for node in nodes.values():
        node.fault_reset()
        node.nmt("start")
        node.set_raw(node.od["Modes of operation"], JOINT_MODE)
    period = sync_period or bus.settings.sync_period_s
    senders = {n: nodes[n].rpdo_sender() for n in MODULE_NAMES}
    streamer = _Streamer(path, senders, bus.settings.sync_period_s, feedforward)
    for name, node in nodes.items():
        for k, angle in enumerate(start[name]):  # hold where it is until the path starts
            node.set(node.od["Joint angle setpoint"][k + 1], float(angle))
        senders[name].set(CW_ENABLE_OPERATION, [float(x) for x in start[name]])
        node.enable()
    bus.sync.add_hook(streamer)
    bus.sync.start(period)
    try:
        for node in nodes.values():
            node.wait_telemetry(max(1.0, 50 * period))
        _wait_taut({n: node for n, node in nodes.items() if n not in holding}, timeout)
        return _follow(bus, arm, nodes, path, streamer, goal, tolerance, timeout, period, on_progress)
    finally:
        bus.sync.stop()
        bus.sync.remove_hook(streamer)


def _wait_taut(nodes: dict[str, ModuleNode], timeout: float) -> None:
    """Waits until every module holds its start with its cables taut (statusword bit 10: an
    enable in mode -1 first takes up slack, docs/conventions.md), so that the path starts for all
    three at once and none begins it behind."""
    end = time.monotonic() + timeout
    while True:
        waiting = [n for n, node in nodes.items() if not (node.telemetry().statusword or 0) & SW_TARGET_REACHED]
        if not waiting:
            return
        if time.monotonic() > end:
            raise RuntimeFault(f"{waiting[0]}: not holding its start (target reached) {timeout:g} s after the enable")
        time.sleep(0.01)


def _follow(
    bus: MotionHost,
    arm: Arm,
    nodes: dict[str, ModuleNode],
    path: ArmPath,
    streamer: _Streamer,
    goal: Joints,
    tolerance: float,
    timeout: float,
    poll: float,
    on_progress: Callable[[float, float], None] | None,
) -> ArmMoveResult:
    """Runs the path and watches the modules' reports until they are all at the goal (every
    `poll` s of the host's clock; times in the path's)."""
    target_p = _tool_position(arm, goal)
    tracking = dict.fromkeys(MODULE_NAMES, 0.0)
    squares = dict.fromkeys(MODULE_NAMES, 0.0)
    counted = 0
    marks: dict[str, list[float | None]] = {n: [None, None] for n in MODULE_NAMES}
    streamer.go()
    last_shown = 0.0
    while True:
        now = time.monotonic()
        t = streamer.elapsed
        joints: dict[str, list[float]] = {}
        for name, node in nodes.items():
            tele = node.telemetry()
            if tele.state in (DriveState.FAULT, DriveState.FAULT_REACTION_ACTIVE):
                raise RuntimeFault(f"{name}: {node.fault_text()} during the move")
            joints[name] = tele.joints[: arm.module(name).dof]
        planned, _ = path.at(t)
        counted += t <= path.duration
        for name in MODULE_NAMES:
            if len(joints[name]) < arm.module(name).dof:
                continue
            if t <= path.duration:
                e = _distance(arm, name, joints[name], planned[name])
                tracking[name] = max(tracking[name], e)
                squares[name] += e * e
            fraction = _progress(arm, path, goal, name, joints[name])
            for i, mark in enumerate(ARRIVAL_MARKS):
                if fraction is not None and marks[name][i] is None and fraction >= mark:
                    marks[name][i] = t
        complete = all(len(joints[n]) == arm.module(n).dof for n in MODULE_NAMES)
        errors = [_distance(arm, n, joints[n], goal[n]) if complete else math.inf for n in MODULE_NAMES]
        if on_progress is not None and now - last_shown >= PROGRESS_PERIOD_S and complete:
            last_shown = now
            error_mm = float(np.linalg.norm(_tool_position(arm, joints) - target_p))
            on_progress(min(1.0, t / path.duration) if path.duration > 0 else 1.0, error_mm)
        if t >= path.duration and max(errors) <= tolerance:
            break
        if t > path.duration + timeout:
            worst = MODULE_NAMES[int(np.argmax(errors))]
            raise RuntimeFault(
                f"{worst}: not within {tolerance:g} rad of the goal {timeout:g} s after the path "
                f"(error {max(errors):.4f} rad)"
            )
        bus.check()
        time.sleep(poll)
    final = {n: [float(x) for x in joints[n]] for n in MODULE_NAMES}
    return ArmMoveResult(
        target={n: [float(x) for x in goal[n]] for n in MODULE_NAMES},
        joints=final,
        tool_error_mm=float(np.linalg.norm(_tool_position(arm, final) - target_p)),
        duration_s=path.duration,
        time_s=t,
        tracking_error=tracking,
        tracking_rms={n: math.sqrt(squares[n] / max(1, counted)) for n in MODULE_NAMES},
        started={n: marks[n][0] for n in MODULE_NAMES},
        ended={n: marks[n][1] for n in MODULE_NAMES},
        feedforward=streamer.feedforward,
    )

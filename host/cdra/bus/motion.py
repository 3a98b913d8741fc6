"""Joint-space motion of one module over its PDOs: `move_node`, what `cdra move` runs.

>>> import cdra.bus
>>> with cdra.bus.connect() as arm:  # doctest: +SKIP
...     result = cdra.bus.move_node(arm, arm.node("elbow", check=True), [0.3])
...     result.joints, result.max_error    # ([0.2938], 0.0062)
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from cdra import arm_file
from cdra.bus import protocol
from cdra.bus.drive import CW_ENABLE_OPERATION, JOINT_MODE, DriveState
from cdra.bus.errors import ParameterError, RuntimeFault

if TYPE_CHECKING:
    from cdra.bus.connection import ArmBus
    from cdra.bus.node import ModuleNode

REVOLUTE = 1  # Module.Joint type: 1 revolute (the elbow), 3 spherical; 0 unconfigured


@dataclass(frozen=True)
class MoveResult:
    """Where a move ended: the module's own report (TPDOs) once it was within the tolerance."""

    node: int
    target: list[float]  # rad
    joints: list[float]  # rad, as the module measures them
    max_error: float  # rad: max |joint - target|
    lengths: list[float]  # mm, all six slots (unused cables 0)
    tensions: list[float]  # N
    state: DriveState | None  # operation enabled: it holds the target, after the host quick stop active
    time_s: float  # from operation enabled to the arrival

    def to_json(self) -> dict[str, Any]:
        return {
            "node": self.node,
            "target": self.target,
            "joints": self.joints,
            "max_error": self.max_error,
            "lengths": self.lengths,
            "tensions": self.tensions,
            "state": str(self.state),
            "time_s": self.time_s,
        }


def _label(node: ModuleNode) -> str:
    return f"node {node.id} ({node.role_name})"


def joint_limits(node: ModuleNode) -> tuple[list[float], list[float]]:
    """The module's lower and upper joint limits (rad), one pair per joint.

    From the node's parameters; a module still unconfigured (its joint type 0, as it leaves the
    factory) has the default arm's geometry by its node id. ParameterError for any other node.
    """
    od = node.od
    joint_type = node.get_raw(od["Module"]["Joint type"])
    if joint_type:
        dof = 1 if joint_type == REVOLUTE else 3
        lower = [node.get(od["Joint lower limit"][k]) for k in range(1, dof + 1)]
        upper = [node.get(od["Joint upper limit"][k]) for k in range(1, dof + 1)]
        return lower, upper
    role = protocol.settings().role_of(node.id)
    if role is None:
        raise ParameterError(f"{_label(node)} is unconfigured and not a module of the default arm")
    spec = arm_file.load().modules[role]
    return list(spec.lower[: spec.dof]), list(spec.upper[: spec.dof])


def _cause(arm: ArmBus, node: ModuleNode, t: float) -> str:
    """': 0x.... name' of the node's error code (0x603F, read: its EMCY may still be on its way),
    then the EMCYs received since t."""
    own = node.error_text()
    return (f": {own}" if own else "") + _emcy_since(arm, node, t)


def _emcy_since(arm: ArmBus, node: ModuleNode, t: float) -> str:
    """'; EMCY ...' for the EMCYs the node sent since t (monotonic), newest last; '' if none."""
    return "".join(f"; {e.describe()}" for e in arm.emcy.since(t, node.id)[-3:])


def check_target(node: ModuleNode, target: Sequence[float]) -> None:
    """ParameterError unless target has one angle per joint, each within its limits."""
    lower, upper = joint_limits(node)
    if len(target) != len(lower):
        raise ParameterError(f"{_label(node)} has {len(lower)} joint angle(s), got {len(target)}")
    for k, (x, a, b) in enumerate(zip(target, lower, upper, strict=True)):
        if not a <= x <= b:  # NaN included
            raise ParameterError(f"joint {k + 1} = {x:g} rad is outside [{a:g}, {b:g}] rad")


def move_node(
    arm: ArmBus,
    node: ModuleNode,
    target: Sequence[float],
    *,
    speed: float = 0.5,
    tolerance: float = 0.01,
    timeout: float = 10.0,
    sync_period: float | None = None,
    on_progress: Callable[[float, float], None] | None = None,
) -> MoveResult:
    """Moves one module to joint angles (rad) and returns where it arrived.

    Checks the target (`check_target`), clears a latched fault, starts the node (NMT), selects
    joint mode and enables the drive holding where it is (from quick stop active, where a
    previous host left it, by enable operation: CiA 402 transition 16); then, with SYNC every `sync_period`
    (default 0x1006), ramps RPDO1's joint setpoints linearly to the target at `speed` (rad/s on
    the joint that moves furthest) and waits until the TPDO1 joints are within `tolerance` (rad).
    `on_progress(ramp_fraction, error_rad)` is called every SYNC period while it waits.

    The module stays enabled, holding the target, for as long as `arm` keeps its host heartbeat;
    then (0x6007 = 3, the default) it quick-stops and goes on holding it.
    RuntimeFault if the module faults, or is not within the tolerance `timeout` s after the ramp;
    ParameterError for a bad target.
    """
    target = [float(x) for x in target]
    check_target(node, target)
    od = node.od
    node.fault_reset()
    node.nmt("start")
    node.set_raw(od["Modes of operation"], JOINT_MODE)
    start = [node.get(od["Joint angle"][k + 1]) for k in range(len(target))]
    if node.resumes_hold():  # a previous host left it holding its last setpoint: go on from there
        held = [node.get(od["Joint angle setpoint"][k + 1]) for k in range(len(target))]
        lower, upper = joint_limits(node)
        if all(a <= x <= b for x, a, b in zip(held, lower, upper, strict=False)):
            start = held
    for k, angle in enumerate(start):  # hold where it is until the ramp starts
        node.set(od["Joint angle setpoint"][k + 1], angle)
    sender = node.rpdo_sender()
    sender.set(CW_ENABLE_OPERATION, start)  # RPDO1 carries the controlword: never a 0 (disable voltage)
    node.enable()
    started = time.monotonic()
    period = sync_period or arm.settings.sync_period_s
    arm.sync.add_hook(sender)
    arm.sync.start(period)
    try:
        node.wait_telemetry(max(1.0, 50 * period))
        ramp_s = max(abs(b - a) for a, b in zip(start, target, strict=True)) / speed
        t0 = time.monotonic()
        deadline = t0 + ramp_s + timeout
        while True:
            s = min(1.0, (time.monotonic() - t0) / ramp_s) if ramp_s > 0 else 1.0
            sender.set(CW_ENABLE_OPERATION, [a + s * (b - a) for a, b in zip(start, target, strict=True)])
            tele = node.telemetry()
            if tele.state in (DriveState.FAULT, DriveState.FAULT_REACTION_ACTIVE):
                raise RuntimeFault(f"{_label(node)}: {node.fault_text()} during the move")
            if tele.state == DriveState.QUICK_STOP_ACTIVE:  # it holds where it stopped: say why
                raise RuntimeFault(f"{_label(node)}: quick stop during the move{_cause(arm, node, started)}")
            error = max(abs(j - x) for j, x in zip(tele.joints, target, strict=False)) if tele.joints else math.inf
            if on_progress is not None:
                on_progress(s, error)
            if s >= 1.0 and error <= tolerance:
                break
            if time.monotonic() > deadline:
                raise RuntimeFault(
                    f"{_label(node)}: not within {tolerance:g} rad of the target {timeout:g} s after the ramp "
                    f"(error {error:.4f} rad, {tele.state}){_emcy_since(arm, node, started)}"
                )
            arm.check()
            time.sleep(period)
    finally:
        arm.sync.stop()
        arm.sync.remove_hook(sender)
    tele = node.telemetry()
    return MoveResult(
        node=node.id,
        target=target,
        joints=tele.joints[: len(target)],
        max_error=max(abs(j - x) for j, x in zip(tele.joints, target, strict=False)),
        lengths=tele.lengths,
        tensions=tele.tensions,
        state=tele.state,
        time_s=time.monotonic() - started,
    )

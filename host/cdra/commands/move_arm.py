"""`cdra move-arm`: all three modules together to a tool pose, through cdra.bus.move_arm."""

from __future__ import annotations

import argparse
from typing import Any, TextIO

from cdra.arm import MODULE_NAMES, Arm
from cdra.arm_path import DEFAULT_CABLE_SPEED, DEFAULT_JOINT_RATE, arm_joints
from cdra.bus.arm_motion import move_arm
from cdra.bus.errors import ParameterError
from cdra.commands.common import add_command, fmt, mass, open_bus, positive, progress, show, write_json
from cdra.commands.move import parse_angles
from cdra.pose import parse_pose_text


def register(sub: Any) -> None:
    p = add_command(
        sub,
        "move-arm",
        "move the whole arm to a tool pose (the core's IK; one path for all three modules, "
        "timed for the slowest, checked before it moves; streamed at the SYNC rate)",
        _move_arm,
    )
    goal = p.add_mutually_exclusive_group(required=True)
    goal.add_argument(
        "--pose",
        metavar="'r11 r12 r13 px ... r33 pz'",
        help="tool pose T_OF, 12 numbers (mm), as `cdra ik` takes it",
    )
    goal.add_argument(
        "--angles",
        metavar="'7 angles'",
        help="the 7 joint angles instead (rad): shoulder phi,theta,sigma, elbow alpha, wrist phi,theta,sigma",
    )
    p.add_argument("--theta-os2", type=float, metavar="RAD", help="fix the IK's redundancy angle (3.41)")
    p.add_argument("--arm", metavar="FILE", help="arm file for the IK and the path check (default: the prototype)")
    p.add_argument(
        "--speed",
        type=positive,
        default=DEFAULT_JOINT_RATE,
        metavar="RAD_S",
        help=f"fastest joint rate of the path ({DEFAULT_JOINT_RATE:g} rad/s)",
    )
    p.add_argument(
        "--cable-speed",
        type=positive,
        default=DEFAULT_CABLE_SPEED,
        metavar="MM_S",
        help=f"fastest spooling speed of the path ({DEFAULT_CABLE_SPEED:g} mm/s)",
    )
    p.add_argument("--tolerance", type=positive, default=0.005, metavar="RAD", help="arrival tolerance (0.005 rad)")
    p.add_argument("--timeout", type=positive, default=10.0, metavar="S", help="give up S after the path's end")
    p.add_argument(
        "--feedforward",
        action="store_true",
        help="send the path's joint rates too (RPDO4): the modules interpolate by cubic Hermite segments "
        "and feed the cable rates and accelerations forward (docs/motion.md: not yet the default)",
    )
    p.add_argument(
        "--payload",
        type=mass,
        metavar="KG",
        help="the payload at the tool point (kg): the path must hold it (the host's statics at every sample), "
        "then every module takes it (0x2110); default: the payload the modules already have",
    )
    p.add_argument(
        "--sync-period",
        type=positive,
        metavar="S",
        help="SYNC period (default: the EDS Communication cycle period, 0.004 s)",
    )


def _target(args: argparse.Namespace, arm: Arm) -> Any:
    if args.pose is not None:
        try:
            return parse_pose_text(args.pose)
        except ValueError as e:
            raise ParameterError(f"--pose: {e}") from None
    try:
        return arm_joints(arm, parse_angles(args.angles))
    except ValueError as e:
        raise ParameterError(f"--angles: {e}") from None


def _move_arm(args: argparse.Namespace, stdout: TextIO) -> int:
    try:
        arm = Arm.load(args.arm)
    except (OSError, ValueError) as e:
        raise ParameterError(f"--arm: {e}") from None
    target = _target(args, arm)
    with open_bus(args) as bus, progress() as bar:
        task = bar.add_task("moving the arm", total=1.0, note="")

        def shown(fraction: float, error_mm: float) -> None:
            bar.update(task, completed=fraction, note=f"tool {error_mm:.1f} mm from the target")

        result = move_arm(
            bus,
            target,
            arm=arm,
            theta_os2=args.theta_os2,
            joint_rate=args.speed,
            cable_speed=args.cable_speed,
            tolerance=args.tolerance,
            timeout=args.timeout,
            feedforward=args.feedforward,
            sync_period=args.sync_period,
            on_progress=shown,
            payload_kg=args.payload,
        )
    if args.json:
        write_json(stdout, result.to_json())
        return 0
    lines = [f"arm: at the target in {result.time_s:.2f} s (path {result.duration_s:.2f} s)"]
    for name in MODULE_NAMES:
        lines.append(
            f"{name + ':':10s}{fmt(result.joints[name], 4)} rad  (target {fmt(result.target[name], 4)}, "
            f"tracking error {result.tracking_error[name]:.4f} rad)"
        )
    lines.append(f"tool position error: {result.tool_error_mm:.2f} mm (from the modules' reported angles)")
    show(stdout, *lines)
    return 0

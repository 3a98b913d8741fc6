"""`cdra calibrate solve`: offline calibration from recorded measurements, no bus (thesis ch. 6;
docs/calibration-arm.md).

`--arm-poses FILE.csv`: the arm's POE calibration (§6.4) from joint readings and measured tool
poses (cdra.calibration.arm). `--module M --lengths FILE.csv` (a module's self-calibration, §6.3)
is the other branch, to come.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any, TextIO

from cdra.arm import Arm
from cdra.calibration import arm as arm_calibration


class CalibrateInputError(ValueError):
    """Options `cdra calibrate` rejects (exit 2, one line)."""


def _positive(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(x) and x > 0.0):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return x


def register(sub: Any) -> None:
    """Adds `calibrate` (and its `solve`) to the `cdra` subparsers."""
    p = sub.add_parser(
        "calibrate",
        help="offline calibration from recorded measurements (no bus)",
        description="Offline calibration from recorded measurements (thesis ch. 6); no bus.",
    )
    solve_sub = p.add_subparsers(dest="calibrate_command", required=True, metavar="{solve}")
    solve = solve_sub.add_parser(
        "solve",
        help="solve a calibration from a CSV of measurements",
        description="Solve a calibration from a CSV of measurements. --arm-poses: the arm's POE "
        "calibration (thesis §6.4): columns q1..q7 (rad, as `cdra ik --json` reports the joints: "
        "shoulder phi, theta, sigma; elbow alpha; wrist phi, theta, sigma) and x, y, z, qw, qx, qy, qz "
        "(the measured tool pose T_OF in {O}: mm, unit quaternion); at least 4 poses.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    solve.add_argument("--arm", metavar="FILE", help="the nominal arm file (docs/arm-file.md); default: the prototype")
    solve.add_argument("--json", action="store_true", help="print exactly one JSON object on stdout")
    solve.add_argument("--arm-poses", metavar="FILE.csv", help="joint readings and measured tool poses, one per row")
    solve.add_argument("--verify", metavar="FILE.csv", help="held-out poses (same columns), only evaluated")
    solve.add_argument(
        "--position-sigma",
        type=_positive,
        default=arm_calibration.DEFAULT_POSITION_SIGMA_MM,
        metavar="MM",
        help="standard deviation of the measured positions, mm; default %(default)g (a FARO arm of 80 um)",
    )
    solve.add_argument(
        "--rotation-sigma",
        type=_positive,
        default=arm_calibration.DEFAULT_ROTATION_SIGMA_RAD,
        metavar="RAD",
        help="standard deviation of the measured rotations, rad; default %(default)g",
    )
    solve.add_argument(
        "--loss",
        choices=arm_calibration.LOSSES,
        default="none",
        help="robust loss on each pose's residuals; default none",
    )
    solve.add_argument(
        "--loss-scale",
        type=_positive,
        default=3.0,
        metavar="SIGMAS",
        help="where the robust loss starts, in standard deviations; default %(default)g",
    )
    solve.add_argument("--module", help="shoulder, elbow or wrist: a module's self-calibration (to come)")
    solve.add_argument("--lengths", metavar="FILE.csv", help="with --module: the cable lengths (to come)")
    solve.set_defaults(bus_handler=_solve)


def _solve(args: argparse.Namespace, stdout: TextIO) -> int:
    if args.module is not None or args.lengths is not None:
        if args.arm_poses is not None:
            raise CalibrateInputError("calibrate solve: give --arm-poses, or --module with --lengths, not both")
        raise CalibrateInputError("calibrate solve: --module/--lengths (module self-calibration) is not available yet")
    if args.arm_poses is None:
        raise CalibrateInputError("calibrate solve: --arm-poses FILE.csv is required (see 'cdra calibrate solve -h')")
    poses = arm_calibration.read_arm_poses(args.arm_poses)
    verify = None
    if args.verify is not None:
        verify = arm_calibration.read_arm_poses(args.verify, min_poses=1)
    report = arm_calibration.solve_arm_poses(
        Arm.load(args.arm),
        poses,
        verify=verify,
        position_sigma_mm=args.position_sigma,
        rotation_sigma_rad=args.rotation_sigma,
        loss=args.loss,
        loss_scale=args.loss_scale,
    )
    if args.json:
        stdout.write(json.dumps(report.to_json(), allow_nan=False, separators=(", ", ": ")) + "\n")
    else:
        stdout.write("\n".join(_table(report)) + "\n")
    return 0


def _table(r: arm_calibration.ArmCalibrationReport) -> list[str]:
    lines = [
        f"poses:          {r.poses} ({r.iterations} iterations, {'converged' if r.converged else 'NOT converged'})",
        f"rank:           {r.rank} of {r.parameters}",
        *(f"unidentifiable: {u}" for u in r.unidentifiable),
        f"held at 0:      {', '.join(r.held) or 'none'}",
        f"rms position:   {r.rms_position_mm:.4f} mm (nominal {r.rms_position_mm_before:.4f} mm)",
        f"rms rotation:   {r.rms_rotation_rad:.6f} rad (nominal {r.rms_rotation_rad_before:.6f} rad)",
    ]
    if r.verify is not None:
        v = r.verify
        lines.append(
            f"held-out:       {v['poses']} poses, rms {v['rms_position_mm']:.4f} mm, {v['rms_rotation_rad']:.6f} rad "
            f"(nominal {v['rms_position_mm_before']:.4f} mm, {v['rms_rotation_rad_before']:.6f} rad)"
        )
    lines += ["", "error twists (x y z mm, rx ry rz rad) +- one sigma:"]
    for name, x in r.errors.items():
        s = None if r.sigma is None else r.sigma[name]
        cells = [f"{v:+.4f}" if s is None else f"{v:+.4f}({s[i]:.4f})" for i, v in enumerate(x)]
        lines.append(f"  {name:<9}" + "  ".join(cells))
    return lines

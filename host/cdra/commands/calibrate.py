"""`cdra calibrate solve`: offline calibration from recorded measurements, no bus (thesis chapter 6,
docs/calibration.md).

`--module M --lengths FILE.csv`: a module's self-calibration (§6.3) from the cable lengths its
controller reported (cdra.calibration.module). `--arm-poses FILE.csv`: the arm's POE calibration
(§6.4) from joint readings and measured tool poses (cdra.calibration.arm). The sessions that drive
the modules over the bus come next.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any, TextIO

from cdra.arm import Arm
from cdra.arm_file import MODULE_NAMES
from cdra.calibration import arm as arm_calibration
from cdra.calibration.module import ModuleCalibrationReport, read_lengths_csv, solve_module
from cdra.commands.common import fmt, show, table, write_json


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


def _distances(text: str) -> list[float]:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers separated by commas, got {text!r}") from None
    if not all(math.isfinite(x) and x > 0 for x in values):
        raise argparse.ArgumentTypeError("distances must be positive (mm)")
    return values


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
        description="Solve a calibration from a CSV of measurements (docs/calibration.md). --module M "
        "--lengths FILE.csv: a module's self-calibration (thesis §6.3) from the cable lengths its "
        "controller reported, a header l1..lm then one row per pose (mm), the first row may be the home. "
        "--arm-poses FILE.csv: the arm's POE "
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
    solve.add_argument("--module", choices=MODULE_NAMES, help="the module to self-calibrate (with --lengths)")
    solve.add_argument("--lengths", metavar="FILE.csv", help="with --module: the reported cable lengths, mm")
    solve.add_argument(
        "--platform-distances",
        metavar="p12,p23,p31",
        type=_distances,
        help="with --module: distances between the platform points measured on the part, mm (spherical modules)",
    )
    solve.add_argument("--drum-scale", action="store_true", help="with --module: also estimate a drum scale per cable")
    solve.add_argument(
        "--robust-loss",
        metavar="MM",
        type=_positive,
        default=None,
        help="with --module: a Huber loss of this scale, mm",
    )
    solve.set_defaults(bus_handler=_solve)


def _solve(args: argparse.Namespace, stdout: TextIO) -> int:
    if args.module is not None or args.lengths is not None:
        if args.arm_poses is not None:
            raise CalibrateInputError("calibrate solve: give --arm-poses, or --module with --lengths, not both")
        return _solve_module(args, stdout)
    if args.arm_poses is None:
        raise CalibrateInputError(
            "calibrate solve: give --module M --lengths FILE.csv or --arm-poses FILE.csv "
            "(see 'cdra calibrate solve -h')"
        )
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


def _solve_module(args: argparse.Namespace, stdout: TextIO) -> int:
    if args.module is None or args.lengths is None:
        raise CalibrateInputError("calibrate solve: give --module M with --lengths FILE.csv")
    arm = Arm.load(args.arm)
    rows = read_lengths_csv(args.lengths, arm.module(args.module).cables)
    report = solve_module(
        arm,
        args.module,
        rows,
        platform_distances=args.platform_distances,
        estimate_drum_scale=args.drum_scale,
        robust_loss_mm=args.robust_loss or 0.0,
    )
    if args.json:
        write_json(stdout, report.to_json())
    else:
        show(stdout, *_report_lines(report))
    return 0


def _report_lines(report: ModuleCalibrationReport) -> list[Any]:
    j = report.to_json()
    sigma = j["sigma"]

    def with_sigma(values: list[float], sigmas: list[float | None]) -> str:
        s = ", ".join("-" if x is None else f"{x:.3f}" for x in sigmas)
        return f"{fmt(values, 3)}  (1 sigma {s})"

    rows = [
        [str(i + 1), with_sigma(b, sb), with_sigma(p, sp), f"{c:.4f}", f"{h:.3f}"]
        for i, (b, sb, p, sp, c, h) in enumerate(
            zip(
                j["base_points"],
                sigma["base_points"],
                j["platform_points"],
                sigma["platform_points"],
                j["length_offsets"],
                j["home_lengths"],
                strict=True,
            )
        )
    ]
    verdict = "converged" if j["converged"] else "did not converge"
    return [
        f"{report.module}: {j['poses']} poses, {verdict} in {j['iterations']} iterations; rms residual "
        f"{j['initial_rms_residual_mm']:.4g} -> {j['rms_residual_mm']:.3g} mm",
        table(["cable", "base point (mm)", "platform point (mm)", "offset (mm)", "home length (mm)"], rows),
        f"rank {j['rank']} of {j['parameters']} parameters; {len(j['unidentifiable'])} directions the lengths "
        "cannot see (the gauge, docs/calibration.md)",
    ]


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

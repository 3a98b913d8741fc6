"""`cdra calibrate`: calibration (thesis chapter 6, docs/calibration.md). `cdra calibrate solve
--module M --lengths FILE.csv` self-calibrates one module offline from the cable lengths of a
recorded session (§6.3); the sessions that drive the modules over the bus come next."""

from __future__ import annotations

import argparse
import math
from typing import Any, TextIO

from cdra.arm import Arm
from cdra.arm_file import MODULE_NAMES
from cdra.calibration import read_lengths_csv, solve_module
from cdra.calibration.module import CalibrationInputError, ModuleCalibrationReport
from cdra.commands.common import add_command, fmt, json_option, show, table, write_json


def register(sub: Any) -> None:
    p = add_command(sub, "calibrate", "calibrate a module or the arm (thesis chapter 6)", bus=False)
    verbs = p.add_subparsers(dest="calibrate_command", metavar="{solve}", required=True)
    solve = add_command(
        verbs,
        "solve",
        "solve a calibration offline: one module's geometry from cable lengths (--module M --lengths FILE.csv)",
        _solve,
        bus=False,
    )
    json_option(solve)
    solve.add_argument("--arm", metavar="FILE", help="the nominal arm file (default: the thesis prototype)")
    solve.add_argument("--module", choices=MODULE_NAMES, help="the module to self-calibrate")
    solve.add_argument(
        "--lengths",
        metavar="FILE.csv",
        help="the reported cable lengths, a header l1..lm then one row per pose, mm; the first row may be the home",
    )
    solve.add_argument(
        "--platform-distances",
        metavar="p12,p23,p31",
        type=_distances,
        help="distances between the platform points measured on the part, mm (spherical modules)",
    )
    solve.add_argument(
        "--drum-scale", action="store_true", help="also estimate a drum scale per cable (true over nominal radius)"
    )
    solve.add_argument(
        "--robust-loss", metavar="MM", type=_positive_mm, default=0.0, help="a Huber loss of this scale, mm"
    )


def _distances(text: str) -> list[float]:
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers separated by commas, got {text!r}") from None
    if not all(math.isfinite(x) and x > 0 for x in values):
        raise argparse.ArgumentTypeError("distances must be positive (mm)")
    return values


def _positive_mm(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise argparse.ArgumentTypeError("must be positive (mm)")
    return x


def _solve(args: argparse.Namespace, stdout: TextIO) -> int:
    if args.module is None or args.lengths is None:
        raise CalibrationInputError("calibrate solve: give --module M --lengths FILE.csv")
    arm = Arm.load(args.arm)
    rows = read_lengths_csv(args.lengths, arm.module(args.module).cables)
    report = solve_module(
        arm,
        args.module,
        rows,
        platform_distances=args.platform_distances,
        estimate_drum_scale=args.drum_scale,
        robust_loss_mm=args.robust_loss,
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

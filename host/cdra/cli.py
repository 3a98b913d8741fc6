"""The `cdra` command line: arm IK, FK, module statics and tensions (contract: docs/cli.md), and the
bus commands of cdra/commands/ (scan, status, params, move, monitor, sim, ...: docs/bus.md).

Exit codes: 0 success; 2 bad input (one line on stderr, `cdra: error: ...`),
or in --batch mode at least one failed line; 1 an internal error.
"""

from __future__ import annotations

import argparse
import io
import json
import math
import sys
from collections.abc import Callable, Iterable, Sequence
from importlib.metadata import PackageNotFoundError, version
from typing import Any, NoReturn, TextIO

import numpy as np

from cdra import commands as bus_commands
from cdra import statics
from cdra.arm import Arm, ClosureReport, FkSolution, IkSolution, TensionReport
from cdra.arm_file import MODULE_NAMES
from cdra.commands.common import show, table
from cdra.pose import parse_pose_text, pose_matrix
from cdra.tension_limits import TensionLimits

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2

UNITS_AND_FRAMES = """\
units: lengths mm, angles rad (also in --json and --batch output); tensions N, moments N mm.
frames: a tool pose is T_OF, the tool frame {F} in the arm base frame {O},
  given as the top three rows "r11 r12 r13 px r21 r22 r23 py r31 r32 r33 pz".
  Rotations printed to four decimals (as in the thesis' Table 3.1) are
  accepted and replaced by the nearest rotation; one further than 1e-3 from
  orthonormal (||R^T R - I||) is rejected. Module angles are each module's own:
  elbow alpha (rotation about y), shoulder and wrist Tilt-&-Torsion
  (phi, theta, sigma) with R = Rz(phi) Ry(theta) Rz(sigma - phi).
exit codes: 0 ok; 2 bad input (one line on stderr) or, with --batch, any failed
  line; 1 internal error. See docs/cli.md."""


class BadInput(ValueError):
    """Input the CLI rejects; its message is printed as one line."""


class _Parser(argparse.ArgumentParser):
    """argparse with the one-line error contract instead of usage + error."""

    def error(self, message: str) -> NoReturn:
        raise BadInput(f"{message} (see '{self.prog} --help')")


def _package_version() -> str:
    try:
        return version("cdra")
    except PackageNotFoundError:
        return "unknown"


def _float_arg(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return x


def build_parser() -> argparse.ArgumentParser:
    common = _Parser(add_help=False)
    common.add_argument("--arm", metavar="FILE", help="arm file (docs/arm-file.md); default: the thesis prototype")
    common.add_argument("--json", action="store_true", help="print exactly one JSON object on stdout")
    common.add_argument(
        "--batch",
        action="store_true",
        help="read one JSON request per line on stdin, write one JSON result per line, in order",
    )
    parser = _Parser(
        prog="cdra",
        description="Kinematics and statics of the cable-driven robotic arm (C++ core).",
        epilog=UNITS_AND_FRAMES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"cdra {_package_version()}")
    commands = ",".join(("ik", "fk", "closure", "tensions", *bus_commands.BUS_COMMANDS))
    sub = parser.add_subparsers(dest="command", required=True, metavar=f"{{{commands}}}", parser_class=_Parser)

    ik = sub.add_parser(
        "ik",
        parents=[common],
        help="inverse kinematics: cable lengths and joints for a tool pose",
        description="Arm inverse kinematics (thesis 3.36-3.43). Batch request: "
        '{"pose": [12 numbers], "theta_os2": x or null}.',
        epilog=UNITS_AND_FRAMES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ik.add_argument("--pose", metavar="'r11 r12 r13 px ... r33 pz'", help="tool pose T_OF, 12 numbers (mm)")
    ik.add_argument(
        "--theta-os2",
        type=_float_arg,
        metavar="RAD",
        help="the redundancy angle: R_OS = Rot(w, theta_os2) R_OS1, w the unit vector from the shoulder "
        "joint to the wrist joint (3.38-3.41); default: maximise the shoulder manipulability (3.42) "
        "within the joint limits and tension closure",
    )

    fk = sub.add_parser(
        "fk",
        parents=[common],
        help="forward kinematics: tool pose from the 14 cable lengths",
        description='Arm forward kinematics (3.35) from all cable lengths. Batch request: {"lengths": {...}}.',
        epilog=UNITS_AND_FRAMES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    fk.add_argument(
        "--lengths",
        metavar="JSON",
        help='cable lengths (mm): \'{"shoulder": [6 numbers], "elbow": [2], "wrist": [6]}\'',
    )

    closure = sub.add_parser(
        "closure",
        parents=[common],
        help="statics of one module: structure matrix, tension closure, null space, SCI",
        description="Statics of one module at a posture (thesis ch. 4). Batch request: "
        '{"module": "...", "angles": [...]}.',
        epilog=UNITS_AND_FRAMES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    closure.add_argument("--module", help="shoulder, elbow or wrist")
    closure.add_argument("--angles", metavar="'phi,theta,sigma' or 'alpha'", help="joint angles (rad)")

    tensions = sub.add_parser(
        "tensions",
        parents=[common],
        help="the controller's optimal cable tensions of one module for a moment, and its position cables",
        description="The minimum-norm cable tensions T with A T = D within [tmin, tmax] (thesis 5.3.1, "
        "5.1-5.2), by the controller's own solver, and the n cables its hybrid law keeps under position "
        "control. Batch request: "
        '{"module": "...", "angles": [...], "moment": [...], "t_min": N, "t_max": N, "stiffness_target": x} '
        '(the last four optional); with gravity: "arm_angles": [7 values] instead of "angles", and "payload_kg".',
        epilog=UNITS_AND_FRAMES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    tensions.add_argument("--module", help="shoulder, elbow or wrist")
    tensions.add_argument("--angles", metavar="'phi,theta,sigma' or 'alpha'", help="joint angles (rad)")
    tensions.add_argument(
        "--moment",
        metavar="'mx,my,mz' or 'my'",
        help="D, the moment the cables must exert (A T = D), N mm about the joint centre in the module's "
        "base frame; the elbow takes 'my' (or 'mx,my,mz' with mx = mz = 0); default 0",
    )
    tensions.add_argument(
        "--arm-angles",
        metavar="'7 angles'",
        help="the whole arm's joint angles (rad: shoulder phi,theta,sigma, elbow alpha, wrist phi,theta,sigma) "
        "instead of --angles: D then includes the known moment of gravity on the distal links and the payload "
        "(docs/control.md), plus --moment if given",
    )
    tensions.add_argument(
        "--payload",
        type=_float_arg,
        metavar="KG",
        help="payload at the tool point, kg (with --arm-angles); default 0",
    )
    tensions.add_argument(
        "--tmin", type=_float_arg, metavar="N", help=f"lowest cable tension, N; default {TensionLimits.source('t_min')}"
    )
    tensions.add_argument(
        "--tmax",
        type=_float_arg,
        metavar="N",
        help=f"highest cable tension, N; default {TensionLimits.source('t_max')}",
    )
    tensions.add_argument(
        "--stiffness-target",
        type=_float_arg,
        metavar="N_MM_PER_RAD",
        help="raise the lower level from --tmin until the module's stiffness lambda_min(A diag((k' + t_i)/l_i) "
        "A^T) reaches this, as the controller's 0x2070 sub 3 does (k' the EDS's 0x2030 sub 6; docs/control.md); "
        "default none. The output's stiffness is that lambda_min, N mm/rad, and level the lower level used",
    )
    bus_commands.register(sub)
    return parser


# --- requests -------------------------------------------------------------


def _require_keys(request: Any, required: Sequence[str], optional: Sequence[str] = ()) -> dict[str, Any]:
    if not isinstance(request, dict):
        raise BadInput("request: expected a JSON object")
    unknown = sorted(set(request) - set(required) - set(optional))
    if unknown:
        raise BadInput(f"request: unknown field {unknown[0]!r} (expected {', '.join([*required, *optional])})")
    for key in required:
        if key not in request:
            raise BadInput(f"request: missing field {key!r}")
    return request


def _is_number_list(value: Any) -> bool:
    """A (possibly nested) JSON list whose leaves are numbers, not booleans."""
    if not isinstance(value, list):
        return False
    return all(
        _is_number_list(x) if isinstance(x, list) else isinstance(x, int | float) and not isinstance(x, bool)
        for x in value
    )


def _number_list(value: Any, what: str) -> list[Any]:
    if not _is_number_list(value):
        raise BadInput(f"{what}: expected a list of numbers")
    return value


def _numbers_text(text: str, what: str) -> list[float]:
    words = text.replace(",", " ").split()
    try:
        return [float(w) for w in words]
    except ValueError:
        raise BadInput(f"{what}: expected numbers separated by commas, got {text!r}") from None


def _angles_text(text: str) -> list[float]:
    return _numbers_text(text, "angles")


def _json_text(text: str, what: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise BadInput(f"{what}: not valid JSON ({e.msg} at column {e.colno})") from None


def _ik(arm: Arm, request: dict[str, Any]) -> IkSolution:
    req = _require_keys(request, ["pose"], ["theta_os2"])
    theta = req.get("theta_os2")
    if theta is not None and (isinstance(theta, bool) or not isinstance(theta, int | float)):
        raise BadInput("theta_os2: expected a number (rad) or null")
    pose = req["pose"]
    pose = parse_pose_text(pose) if isinstance(pose, str) else pose_matrix(_number_list(pose, "pose"))
    return arm.ik(pose, theta_os2=None if theta is None else float(theta))


def _fk(arm: Arm, request: dict[str, Any]) -> FkSolution:
    req = _require_keys(request, ["lengths"])
    lengths = req["lengths"]
    if not isinstance(lengths, dict):
        raise BadInput('lengths: expected an object {"shoulder": [...], "elbow": [...], "wrist": [...]}')
    for name, value in lengths.items():
        _number_list(value, f"lengths.{name}")
    return arm.fk(lengths)


def _module_name(module: Any) -> str:
    if module not in MODULE_NAMES:
        raise BadInput(f"module: unknown module {module!r} (expected {', '.join(MODULE_NAMES)})")
    return module


def _listed(value: Any) -> Any:
    """A single number as a list of one (the elbow's angle, the elbow's moment)."""
    return [value] if isinstance(value, int | float) and not isinstance(value, bool) else value


def _closure(arm: Arm, request: dict[str, Any]) -> ClosureReport:
    req = _require_keys(request, ["module", "angles"])
    module = _module_name(req["module"])
    return arm.closure(module, _number_list(_listed(req["angles"]), "angles"))


def _optional_number(request: dict[str, Any], key: str, unit: str = "N") -> float | None:
    value = request.get(key)
    if value is not None and (isinstance(value, bool) or not isinstance(value, int | float)):
        raise BadInput(f"{key}: expected a number ({unit}) or null")
    return value


def _tensions(arm: Arm, request: dict[str, Any]) -> TensionReport:
    optional = ["moment", "t_min", "t_max", "arm_angles", "payload_kg", "stiffness_target"]
    loaded = isinstance(request, dict) and "arm_angles" in request
    if loaded and "angles" in request:
        raise BadInput("tensions: give --angles or --arm-angles, not both")
    req = _require_keys(request, ["module"] if loaded else ["module", "angles"], optional)
    module = _module_name(req["module"])
    moment = req.get("moment")
    if moment is not None:
        moment = _number_list(_listed(moment), "moment")
    t_min, t_max = _optional_number(req, "t_min"), _optional_number(req, "t_max")
    target = _optional_number(req, "stiffness_target", "N mm/rad")
    if not loaded:
        if req.get("payload_kg") is not None:
            raise BadInput("tensions: a payload needs the whole arm's pose (--arm-angles, 7 angles)")
        angles = _number_list(_listed(req["angles"]), "angles")
        return arm.tensions(module, angles, moment, t_min, t_max, target)
    payload = _optional_number(req, "payload_kg")
    joints = _number_list(_listed(req["arm_angles"]), "arm_angles")
    kg = 0.0 if payload is None else payload
    return statics.loaded_tensions(arm, module, joints, kg, moment, t_min, t_max, target)


HANDLERS: dict[str, Callable[[Arm, dict[str, Any]], Any]] = {
    "ik": _ik,
    "fk": _fk,
    "closure": _closure,
    "tensions": _tensions,
}


def _request_from_args(args: argparse.Namespace) -> dict[str, Any]:
    """The single request the command-line options describe."""
    if args.command == "ik":
        if args.pose is None:
            raise BadInput("ik: --pose is required (or --batch)")
        return {"pose": args.pose, "theta_os2": args.theta_os2}
    if args.command == "fk":
        if args.lengths is None:
            raise BadInput("fk: --lengths is required (or --batch)")
        return {"lengths": _json_text(args.lengths, "--lengths")}
    if args.command == "tensions" and args.arm_angles is not None:
        if args.module is None:
            raise BadInput("tensions: --module is required (or --batch)")
        request: dict[str, Any] = {"module": args.module, "arm_angles": _numbers_text(args.arm_angles, "arm-angles")}
        if args.angles is not None:
            request["angles"] = _angles_text(args.angles)
        request["payload_kg"] = args.payload
    else:
        if args.module is None or args.angles is None:
            raise BadInput(f"{args.command}: --module and --angles are required (or --batch)")
        request = {"module": args.module, "angles": _angles_text(args.angles)}
        if args.command == "tensions" and args.payload is not None:
            request["payload_kg"] = args.payload
    if args.command == "tensions":
        if args.moment is not None:
            request["moment"] = _numbers_text(args.moment, "moment")
        request["t_min"], request["t_max"] = args.tmin, args.tmax
        request["stiffness_target"] = args.stiffness_target
    return request


def _single_request_options(args: argparse.Namespace) -> list[str]:
    names = {
        "ik": ["pose", "theta_os2"],
        "fk": ["lengths"],
        "closure": ["module", "angles"],
        "tensions": ["module", "angles", "moment", "tmin", "tmax", "arm_angles", "payload", "stiffness_target"],
    }[args.command]
    return ["--" + n.replace("_", "-") for n in names if getattr(args, n) is not None]


# --- output ---------------------------------------------------------------


def _dumps(obj: Any) -> str:
    return json.dumps(obj, allow_nan=False, separators=(", ", ": "))


def _num(x: float, digits: int, width: int = 0) -> str:
    # round() + 0.0 turns a rounded -0.0 into 0.0: no "-0.0000" in tables.
    return f"{round(float(x), digits) + 0.0:>{width}.{digits}f}"


def _fmt(values: Iterable[float], digits: int = 4) -> str:
    return "  ".join(_num(x, digits) for x in values)


def _joints_text(arm: Arm, name: str, q: Sequence[float]) -> str:
    names = arm.modules[name].joint_names
    return "  ".join(f"{n}={x:+.4f}" for n, x in zip(names, q, strict=True))


def _ik_table(arm: Arm, s: IkSolution) -> list[str]:
    lines = [
        f"arm:            {arm.name}",
        f"feasible:       {'yes' if s.feasible else 'no: ' + '; '.join(s.reasons)}",
        f"theta_os2:      {s.theta_os2:.6f} rad ({math.degrees(s.theta_os2):.2f} deg)",
        f"manipulability: {s.manipulability:.6g} mm^3 (shoulder m_J, 3.42)",
        "",
        f"{'module':<9} {'joints (rad)':<48} cable lengths (mm)",
    ]
    for n in MODULE_NAMES:
        lines.append(f"{n:<9} {_joints_text(arm, n, s.joints[n]):<48} {_fmt(s.lengths[n], 2)}")
    return lines


def _matrix_lines(rows: Any, digits: int, indent: str = "  ") -> list[str]:
    return [indent + "  ".join(_num(x, digits, 10) for x in row) for row in np.atleast_2d(rows)]


def _fk_table(arm: Arm, s: FkSolution) -> list[str]:
    lines = [f"arm:      {arm.name}", "pose T_OF (rotation | position mm):"]
    lines += _matrix_lines(s.pose[:3], 4)
    lines += ["", f"{'module':<9} joints (rad)"]
    lines += [f"{n:<9} {_joints_text(arm, n, s.joints[n])}" for n in MODULE_NAMES]
    lines += ["", f"residual: {s.residual_mm:.3g} mm (max over all cables of |l_i(pose) - l_i|)"]
    return lines


def _closure_table(arm: Arm, r: ClosureReport) -> list[str]:
    n, m = r.structure_matrix.shape
    lines = [
        f"module:          {r.module} at {_joints_text(arm, r.module, r.angles)}",
        f"tension closure: {'yes' if r.tension_closure else 'no'} ({r.verdict})",
        f"SCI:             {r.sci:.4f}",
        f"structure matrix A ({n} x {m}, mm):",
        *_matrix_lines(r.structure_matrix, 3),
        f"null space of A ({r.null_space.shape[0]} x {r.null_space.shape[1]}, unit columns):",
        *_matrix_lines(r.null_space, 4),
    ]
    return lines


BOUND_NAMES = {-1: "t_min", 0: "", 1: "t_max"}


def _tensions_table(arm: Arm, r: TensionReport) -> list[str]:
    n = arm.modules[r.module].dof
    moment_names = ("M_y",) if n == 1 else ("M_x", "M_y", "M_z")
    moment = "  ".join(f"{name}={_num(x, 1)}" for name, x in zip(moment_names, r.moment, strict=True))
    feasible = "yes" if r.feasible else f"no: no tensions within [{r.t_min:g}, {r.t_max:g}] N balance this moment"
    lines = [
        f"module:          {r.module} at {_joints_text(arm, r.module, r.angles)}",
        f"moment D:        {moment} N mm (A T = D)",
        *_known_moment_line(r, moment_names),
        f"tension bounds:  {r.t_min:g} .. {r.t_max:g} N",
        f"feasible:        {feasible}",
        f"position cables: {' '.join(map(str, r.position_cables))} (conditioning {r.conditioning:.4f})",
        *_stiffness_lines(r),
        "",
    ]
    rows = []
    for i in range(len(r.bounds)):
        control = "position" if i + 1 in r.position_cables else "tension"
        tension = "-" if r.tensions is None else _num(r.tensions[i], 2)
        bound = BOUND_NAMES[r.bounds[i]]
        if bound == "t_min" and r.level is not None and r.level > r.t_min:
            bound = "level"  # raised for a stiffness target
        rows.append([str(i + 1), control, tension, bound])
    out = io.StringIO()
    show(out, table(["cable", "control", "tension (N)", "on bound"], rows))
    return lines + out.getvalue().rstrip("\n").split("\n")


def _stiffness_lines(r: TensionReport) -> list[str]:
    if r.stiffness is None:
        return []
    lines = [f"stiffness:       {r.stiffness:.0f} N mm/rad (lambda_min of K, lower level {r.level:g} N)"]
    if r.stiffness_target is not None:
        verdict = "met" if r.stiffness_met else "out of reach: the stiffest feasible tensions"
        lines.append(f"target:          {r.stiffness_target:.0f} N mm/rad, {verdict}")
    return lines


def _known_moment_line(r: TensionReport, names: Sequence[str]) -> list[str]:
    if not isinstance(r, statics.LoadedTensionReport):
        return []
    d = "  ".join(f"{name}={_num(x, 1)}" for name, x in zip(names, r.d_known, strict=True))
    return [f"known moment:    {d} N mm (gravity, payload {r.payload_kg:g} kg)"]


TABLES: dict[str, Callable[[Arm, Any], list[str]]] = {
    "ik": _ik_table,
    "fk": _fk_table,
    "closure": _closure_table,
    "tensions": _tensions_table,
}


# --- running --------------------------------------------------------------


def _error_line(e: BaseException) -> str:
    return " ".join(str(e).split()) or type(e).__name__


def _run_batch(arm: Arm, command: str, stdin: TextIO, stdout: TextIO) -> int:
    handler = HANDLERS[command]
    failed = 0
    for line in stdin:
        if not line.strip():
            continue  # blank lines are not requests
        try:
            out = handler(arm, _json_text(line, "request")).to_json()
        except ValueError as e:
            failed += 1
            out = {"error": _error_line(e)}
        stdout.write(_dumps(out) + "\n")
        stdout.flush()
    return EXIT_BAD_INPUT if failed else EXIT_OK


# An FK residual above this (mm) is told on stderr: redundant cables disagree.
FK_WARN_RESIDUAL_MM = 0.5

# Options that always take one value. argparse would read a value that starts
# with "-" (--angles -0.4,0.5,0) as an option; these take the next word as is.
VALUE_OPTIONS = frozenset(
    {
        "--arm",
        "--arm-poses",
        "--verify",
        "--pose",
        "--theta-os2",
        "--lengths",
        "--module",
        "--angles",
        "--moment",
        "--tmin",
        "--tmax",
        "--stiffness-target",
    }
)


def _attach_values(argv: Sequence[str]) -> list[str]:
    out: list[str] = []
    words = iter(argv)
    for word in words:
        value = next(words, None) if word in VALUE_OPTIONS else None
        out.append(word if value is None else f"{word}={value}")
    return out


def run(argv: Sequence[str] | None, stdin: TextIO, stdout: TextIO) -> int:
    """Runs the CLI; raises ValueError for bad input."""
    args = build_parser().parse_args(_attach_values(sys.argv[1:] if argv is None else argv))
    if getattr(args, "bus_handler", None) is not None:
        return bus_commands.run(args, stdout)
    if args.batch:
        given = _single_request_options(args)
        if given:
            raise BadInput(f"--batch reads its requests from stdin; do not also give {given[0]}")
        request = None
    else:
        request = _request_from_args(args)
    arm = Arm.load(args.arm)
    if request is None:
        return _run_batch(arm, args.command, stdin, stdout)
    result = HANDLERS[args.command](arm, request)
    if isinstance(result, FkSolution) and result.residual_mm > FK_WARN_RESIDUAL_MM:
        print(
            f"cdra: warning: no rigid pose fits these lengths: they disagree with the best one by up to "
            f"{result.residual_mm:.3g} mm (a sensor or unit error?)",
            file=sys.stderr,
        )
    if args.json:
        stdout.write(_dumps(result.to_json()) + "\n")
    else:
        stdout.write("\n".join(TABLES[args.command](arm, result)) + "\n")
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    try:
        return run(argv, sys.stdin, sys.stdout)
    except ValueError as e:  # bad input of any kind: arm file, pose, lengths, options
        print(f"cdra: error: {_error_line(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return EXIT_OK
    except Exception as e:  # a bug: still one line, never a traceback
        print(f"cdra: internal error: {type(e).__name__}: {_error_line(e)}", file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())

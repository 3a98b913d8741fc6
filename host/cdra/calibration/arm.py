"""The arm's POE calibration (thesis §6.4) from measured tool poses, computed by the C++ library
(calibration/arm_poe_calibration.h, Ceres) through cdra._core: the CSV reader of
`cdra calibrate solve --arm-poses FILE.csv` and the report it prints (docs/calibration.md).

CSV: a header row, then one row per pose with the columns q1..q7 (the joint readings as
`cdra ik --json` reports them: shoulder phi, theta, sigma; elbow alpha; wrist phi, theta, sigma;
rad) and x, y, z, qw, qx, qy, qz (the measured tool pose T_OF in {O}: mm and a unit quaternion).
Other columns are ignored.

Frames (docs/arm-file.md): mount[i] maps the previous body frame to module i's base frame, the tool
the wrist platform to {F}. The four carry error twists (v, omega), mm and rad, left-multiplied on
the nominal: T = exp(dt^) T^n (6.43). A screw about/along the elbow's revolute y axis moves freely
between the elbow and wrist mounts (rank 22 of 24): the wrist mount's y and ry are held at 0.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from cdra import _core
from cdra.arm import Arm
from cdra.pose import FloatArray

JOINT_COLUMNS = ("q1", "q2", "q3", "q4", "q5", "q6", "q7")
POSE_COLUMNS = ("x", "y", "z", "qw", "qx", "qy", "qz")
COLUMNS = JOINT_COLUMNS + POSE_COLUMNS
TRANSFORMS = ("shoulder", "elbow", "wrist", "tool")  # the four fixed transforms, X's order (6.49)
PARAMETERS = 24
MIN_POSES = 4  # 6 equations per pose, 24 unknowns (6.50)
QUATERNION_TOL = 1e-3  # | |q| - 1 | accepted (and normalised); more is an error
DEFAULT_POSITION_SIGMA_MM = 0.08  # a FARO arm of 80 um (§6.4.5)
DEFAULT_ROTATION_SIGMA_RAD = 0.08 / 100.0  # the same over a calibration block of ~100 mm
LOSSES = ("none", "huber", "cauchy")


class ArmPosesError(ValueError):
    """Arm poses that cannot be calibrated from: a one-line reason."""


@dataclass(frozen=True)
class ArmPoses:
    """Calibration poses: joint readings (m x 7, rad) and measured tool poses T_OF (m x 4 x 4, mm)."""

    joints: FloatArray
    poses: FloatArray

    def __len__(self) -> int:
        return int(self.joints.shape[0])


def quaternion_matrix(qw: float, qx: float, qy: float, qz: float) -> FloatArray:
    """The rotation of a unit quaternion (w, x, y, z)."""
    w, x, y, z = qw, qx, qy, qz
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_quaternion(rotation: npt.ArrayLike) -> FloatArray:
    """The unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (Shepperd's method)."""
    r = np.asarray(rotation, dtype=np.float64)
    trace = float(np.trace(r))
    diagonal = np.diag(r)
    k = int(np.argmax([trace, *diagonal]))
    if k == 0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = [s / 4, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    else:
        i = k - 1
        j, m = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + r[i, i] - r[j, j] - r[m, m])
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (r[m, j] - r[j, m]) / s
        q[1 + i] = s / 4
        q[1 + j] = (r[j, i] + r[i, j]) / s
        q[1 + m] = (r[m, i] + r[i, m]) / s
    out = np.array(q)
    return -out if out[0] < 0 else out


def _pose_from(values: Sequence[float], where: str) -> tuple[FloatArray, FloatArray]:
    """Joints (7) and the 4x4 pose of one row's 14 numbers in COLUMNS' order, or an ArmPosesError."""
    if len(values) != len(COLUMNS):
        raise ArmPosesError(f"{where}: expected {len(COLUMNS)} numbers ({', '.join(COLUMNS)}), got {len(values)}")
    a = np.array(values, dtype=np.float64)
    if not np.isfinite(a).all():
        bad = COLUMNS[int(np.argmin(np.isfinite(a)))]
        raise ArmPosesError(f"{where}: column {bad!r} is not finite")
    quaternion = a[10:14]
    norm = float(np.linalg.norm(quaternion))
    if abs(norm - 1.0) > QUATERNION_TOL:
        raise ArmPosesError(f"{where}: (qw, qx, qy, qz) is not a unit quaternion (norm {norm:.6g})")
    t = np.eye(4)
    t[:3, :3] = quaternion_matrix(*(quaternion / norm))
    t[:3, 3] = a[7:10]
    return a[:7], t


def _collect(rows: Iterable[tuple[Sequence[float], str]], source: str, min_poses: int = MIN_POSES) -> ArmPoses:
    joints, poses = [], []
    for values, where in rows:
        q, t = _pose_from(values, where)
        joints.append(q)
        poses.append(t)
    if len(poses) < min_poses:
        raise ArmPosesError(
            f"{source}: {len(poses)} pose{'s' if len(poses) != 1 else ''}; the calibration needs at least "
            f"{min_poses} (6 equations each for 24 parameters, thesis 6.50)"
        )
    return ArmPoses(np.array(joints).reshape(-1, 7), np.array(poses).reshape(-1, 4, 4))


def parse_arm_poses(text: str, source: str = "arm poses", min_poses: int = MIN_POSES) -> ArmPoses:
    """The poses of CSV text (see the module docstring); ArmPosesError with one line for bad input."""
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    while header is not None and not any(h.strip() for h in header):
        header = next(reader, None)  # leading blank lines
    if header is None:
        raise ArmPosesError(f"{source}: empty, expected a header row with {', '.join(COLUMNS)}")
    names = [h.strip() for h in header]
    missing = [c for c in COLUMNS if c not in names]
    if missing:
        raise ArmPosesError(f"{source}: missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)}")
    index = [names.index(c) for c in COLUMNS]

    def rows() -> Iterable[tuple[list[float], str]]:
        for cells in reader:
            if not any(c.strip() for c in cells):
                continue  # blank lines
            where = f"{source} line {reader.line_num}"
            if len(cells) != len(names):
                raise ArmPosesError(f"{where}: {len(cells)} values for {len(names)} columns")
            values = []
            for column, i in zip(COLUMNS, index, strict=True):
                try:
                    values.append(float(cells[i]))
                except ValueError:
                    raise ArmPosesError(f"{where}: column {column!r}: expected a number, got {cells[i]!r}") from None
            yield values, where

    return _collect(rows(), source, min_poses)


def read_arm_poses(path: str | Path, min_poses: int = MIN_POSES) -> ArmPoses:
    """The poses of a CSV file (parse_arm_poses); ArmPosesError if it cannot be read."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        reason = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
        raise ArmPosesError(f"{path}: cannot read ({reason})") from None
    return parse_arm_poses(text, str(path), min_poses)


def arm_poses(rows: ArmPoses | Iterable[Sequence[float]], min_poses: int = MIN_POSES) -> ArmPoses:
    """ArmPoses as given, or from rows of the 14 numbers of COLUMNS (validated as the CSV's)."""
    if isinstance(rows, ArmPoses):
        if len(rows) < min_poses:
            raise ArmPosesError(f"arm poses: {len(rows)} poses; the calibration needs at least {min_poses}")
        return rows
    return _collect(((list(r), f"pose {k + 1}") for k, r in enumerate(rows)), "arm poses", min_poses)


def _tolist(a: npt.ArrayLike) -> Any:
    return np.asarray(a, dtype=np.float64).tolist()


def _by_transform(x: FloatArray) -> dict[str, FloatArray]:
    return {name: np.asarray(x[6 * i : 6 * i + 6]) for i, name in enumerate(TRANSFORMS)}


@dataclass(frozen=True)
class ArmCalibrationReport:
    """The calibrated fixed transforms and how well they are known (thesis §6.4).

    Transforms as in the arm file (mm): mounts[name] maps the previous body frame to the module's
    base frame, tool the wrist platform to {F}. errors and sigma: the error twists (v, omega) per
    transform and their one-sigma values, mm and rad. rms_*: the deviation metrics dp, dR
    (6.61-6.62) on the calibration poses, after and before (the nominal arm).
    """

    mounts: dict[str, FloatArray]
    tool: FloatArray
    rank: int  # of the stacked Jacobian, all 24 parameters free (22 for the arm)
    unidentifiable: list[str]  # the null directions, named
    held: list[str]  # the parameters held at 0 to remove them
    errors: dict[str, FloatArray]
    sigma: dict[str, FloatArray] | None  # None if the covariance could not be computed
    singular_values: FloatArray
    rms_position_mm: float
    rms_rotation_rad: float
    rms_position_mm_before: float
    rms_rotation_rad_before: float
    poses: int
    iterations: int
    converged: bool
    chi2_per_dof: float  # ~1 when the sigmas describe the measurements
    verify: dict[str, float] | None = None  # the metrics on held-out poses, before and after
    parameters: int = PARAMETERS
    covariance: FloatArray | None = field(default=None, repr=False)  # 24 x 24, X's order

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "mounts": {name: _tolist(t) for name, t in self.mounts.items()},
            "tool": _tolist(self.tool),
            "rank": self.rank,
            "parameters": self.parameters,
            "unidentifiable": list(self.unidentifiable),
            "rms_position_mm": self.rms_position_mm,
            "rms_rotation_rad": self.rms_rotation_rad,
            "rms_position_mm_before": self.rms_position_mm_before,
            "rms_rotation_rad_before": self.rms_rotation_rad_before,
            "held": list(self.held),
            "errors": {name: _tolist(x) for name, x in self.errors.items()},
            "sigma": None if self.sigma is None else {name: _tolist(x) for name, x in self.sigma.items()},
            "singular_values": _tolist(self.singular_values),
            "poses": self.poses,
            "iterations": self.iterations,
            "converged": self.converged,
            "chi2_per_dof": self.chi2_per_dof,
        }
        if self.verify is not None:
            out["verify"] = dict(self.verify)
        return out


def solve_arm_poses(
    arm: Arm,
    rows: ArmPoses | Iterable[Sequence[float]],
    *,
    verify: ArmPoses | Iterable[Sequence[float]] | None = None,
    position_sigma_mm: float = DEFAULT_POSITION_SIGMA_MM,
    rotation_sigma_rad: float = DEFAULT_ROTATION_SIGMA_RAD,
    loss: str = "none",
    loss_scale: float = 3.0,
) -> ArmCalibrationReport:
    """Calibrates the arm's four fixed transforms from measured tool poses (Ceres, thesis §6.4).

    rows: ArmPoses (read_arm_poses) or rows of the 14 numbers q1..q7, x, y, z, qw, qx, qy, qz.
    verify: held-out poses, only evaluated. The sigmas weight the position (mm) and rotation (rad)
    residuals; loss "huber" or "cauchy" down-weights poses beyond loss_scale sigmas.
    """
    poses = arm_poses(rows)
    held_out = None if verify is None else arm_poses(verify, min_poses=1)
    for name, value in (("position_sigma_mm", position_sigma_mm), ("rotation_sigma_rad", rotation_sigma_rad)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name}: expected a positive number, got {value!r}")
    if loss not in LOSSES:
        raise ValueError(f"loss: expected one of {', '.join(LOSSES)}, got {loss!r}")
    if not (math.isfinite(loss_scale) and loss_scale > 0.0):
        raise ValueError(f"loss_scale: expected a positive number, got {loss_scale!r}")
    v = ArmPoses(np.zeros((0, 7)), np.zeros((0, 4, 4))) if held_out is None else held_out
    r = _core.arm_poe_calibrate(
        arm.geometry,
        poses.joints,
        list(poses.poses),
        v.joints,
        list(v.poses),
        position_sigma_mm=position_sigma_mm,
        rotation_sigma_rad=rotation_sigma_rad,
        loss=loss,
        loss_scale=loss_scale,
    )
    mounts = dict(zip(TRANSFORMS[:3], (np.asarray(m) for m in r.mounts), strict=True))
    verify_metrics = None
    if held_out is not None:
        (p0, r0), (p1, r1) = r.verify_before, r.verify_after
        verify_metrics = {
            "poses": len(held_out),
            "rms_position_mm": p1,
            "rms_rotation_rad": r1,
            "rms_position_mm_before": p0,
            "rms_rotation_rad_before": r0,
        }
    (before_p, before_r), (after_p, after_r) = r.before, r.after
    return ArmCalibrationReport(
        mounts=mounts,
        tool=np.asarray(r.tool),
        rank=int(r.rank),
        unidentifiable=list(r.unidentifiable),
        held=list(r.held),
        errors=_by_transform(np.asarray(r.errors)),
        sigma=_by_transform(np.asarray(r.sigma)) if r.covariance_ok else None,
        singular_values=np.asarray(r.singular_values),
        rms_position_mm=float(after_p),
        rms_rotation_rad=float(after_r),
        rms_position_mm_before=float(before_p),
        rms_rotation_rad_before=float(before_r),
        poses=len(poses),
        iterations=int(r.iterations),
        converged=bool(r.converged),
        chi2_per_dof=float(r.chi2_per_dof),
        verify=verify_metrics,
        covariance=np.asarray(r.covariance) if r.covariance_ok else None,
    )

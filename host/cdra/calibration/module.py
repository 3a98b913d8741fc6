"""Module self-calibration from cable lengths (thesis §6.3; docs/calibration.md): the lengths a
module's controller reports at several poses, fitted by the model l = c + g |R p - b| of
calibration/include/cdra/calibration/cable_length_residual.h.

The lengths file (`cdra calibrate solve --module M --lengths FILE.csv`): a CSV with a header row
`l1,...,lm` (mm, as the controller reports them: the nominal home lengths plus the encoder change
since homing at the true home pose), one row per pose; the first row may be the home pose itself.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from cdra import _core
from cdra.arm import Arm, Module

FloatArray = npt.NDArray[np.float64]

# The first row is taken for the home pose when every length is within this of the home lengths:
# the homing's own rest criterion (docs/homing.md).
HOME_ROW_TOLERANCE_MM = 0.05
# A platform distance measured on the part: one sigma, mm (a caliper).
PLATFORM_DISTANCE_SIGMA_MM = 0.05


class CalibrationInputError(ValueError):
    """Input the calibration rejects; its message is one line."""


def read_lengths_csv(path: str | Path, cables: int) -> FloatArray:
    """The rows of a lengths file (module docstring) as a (poses x cables) array, mm."""
    try:
        with Path(path).open(newline="") as f:
            rows = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
    except OSError as e:
        raise CalibrationInputError(f"{path}: {e.strerror}") from None
    expected = [f"l{i + 1}" for i in range(cables)]
    if not rows or [c.strip() for c in rows[0]] != expected:
        raise CalibrationInputError(f"{path}: the header must be {','.join(expected)}")
    values = []
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != cables:
            raise CalibrationInputError(f"{path}:{n}: expected {cables} lengths, got {len(row)}")
        try:
            lengths = [float(c) for c in row]
        except ValueError:
            raise CalibrationInputError(f"{path}:{n}: not a number") from None
        if not all(math.isfinite(x) and x > 0 for x in lengths):
            raise CalibrationInputError(f"{path}:{n}: lengths must be positive and finite (mm)")
        values.append(lengths)
    return np.array(values, dtype=np.float64).reshape(-1, cables)


@dataclass
class ModuleCalibrationReport:
    """The fit of one module: calibrated points per cable (mm, the arm file's frames), length
    offsets, one-sigma values, residuals, rank and the directions the lengths cannot see."""

    module: str
    result: dict[str, Any]
    first_is_home: bool

    @property
    def base_points(self) -> FloatArray:
        return np.asarray(self.result["base"]).T

    @property
    def platform_points(self) -> FloatArray:
        return np.asarray(self.result["platform"]).T

    @property
    def home_lengths(self) -> FloatArray:
        """The home lengths (0x2016) the calibrated points imply: |p_i - b_i| at R = I."""
        return np.linalg.norm(self.platform_points - self.base_points, axis=1)

    def sigma(self) -> dict[str, Any]:
        """One sigma of each estimated value, in the JSON's shapes (None where a coordinate is not
        estimated, e.g. the elbow's y, or where no spare measurement gives a sigma)."""
        named = dict(zip(self.result["names"], self.result["sigma"], strict=True))

        def value(name: str) -> float | None:
            x = named.get(name)
            return None if x is None or not math.isfinite(x) else float(x)

        def block_of(cable: int) -> str:  # "p1,6" holds cables 1 and 6
            blocks = {n.split(".")[0] for n in named if n.startswith("p")}
            return next(b for b in blocks if str(cable) in b[1:].split(","))

        cables = len(self.result["length_offsets"])
        base = [[value(f"b{i + 1}.{a}") for a in "xyz"] for i in range(cables)]
        platform = [[value(f"{block_of(i + 1)}.{a}") for a in "xyz"] for i in range(cables)]
        out: dict[str, Any] = {
            "base_points": base,
            "platform_points": platform,
            "length_offsets": [value(f"c{i + 1}") for i in range(cables)],
            "residual_mm": float(self.result["residual_sigma_mm"]),
        }
        if any(n.startswith("g") for n in named):
            out["drum_scales"] = [value(f"g{i + 1}") for i in range(cables)]
        return out

    def unidentifiable(self) -> list[dict[str, float]]:
        """Each direction the lengths cannot see, as its largest components (name: weight)."""
        names = self.result["names"]
        directions = np.asarray(self.result["null_directions"])
        out = []
        for d in directions.T:
            big = np.argsort(-np.abs(d))[:6]
            out.append({names[k]: round(float(d[k]), 4) for k in big if abs(d[k]) > 1e-3})
        return out

    def to_json(self) -> dict[str, Any]:
        r = self.result
        return {
            "module": self.module,
            "base_points": self.base_points.tolist(),
            "platform_points": self.platform_points.tolist(),
            "length_offsets": np.asarray(r["length_offsets"]).tolist(),
            "drum_scales": np.asarray(r["drum_scales"]).tolist(),
            "home_lengths": self.home_lengths.tolist(),
            "sigma": self.sigma(),
            "rms_residual_mm": float(r["rms_residual_mm"]),
            "initial_rms_residual_mm": float(r["initial_rms_residual_mm"]),
            "iterations": int(r["iterations"]),
            "converged": bool(r["converged"]),
            "rank": int(r["rank"]),
            "parameters": int(r["parameters"]),
            "singular_values": np.asarray(r["singular_values"]).tolist(),
            "unidentifiable": self.unidentifiable(),
            "first_row_is_home": self.first_is_home,
            "poses": len(r["rotations"]),
        }


def _platform_points(module: Module) -> list[int]:
    """The physical platform points in order of first use, each named by its first cable: cables
    whose platform points coincide are clamped to one (module_calibration.h, PlatformBlocks)."""
    firsts: list[int] = []
    platform = np.asarray(module.geometry.platform).T
    for i, p in enumerate(platform):
        if all(np.linalg.norm(p - platform[j]) > 1e-6 for j in firsts):
            firsts.append(i)
    return firsts


def _platform_pairs(module: Module) -> list[tuple[int, int]]:
    """The pairs of cables whose platform points p12, p23, p31 (thesis §6.3.2) join."""
    firsts = _platform_points(module)
    n = len(firsts)
    return [(firsts[k], firsts[(k + 1) % n]) for k in range(n if n > 2 else 1)]


def solve_module(
    arm: Arm,
    module_name: str,
    rows: npt.ArrayLike,
    platform_distances: Sequence[float] | None = None,
    estimate_drum_scale: bool = False,
    robust_loss_mm: float = 0.0,
    max_iterations: int = 100,
) -> ModuleCalibrationReport:
    """Self-calibrates `module_name` of `arm` (its nominal geometry) from the reported lengths
    `rows` (poses x cables, mm); `platform_distances` p12, p23, p31 measured on the part (mm)."""
    module = arm.module(module_name)
    lengths = np.asarray(rows, dtype=np.float64)
    home = np.asarray(module.lengths(np.zeros(module.dof)))
    if lengths.ndim != 2 or lengths.shape[1] != module.cables:
        raise CalibrationInputError(f"lengths: expected {module.cables} per row")
    first_is_home = bool(len(lengths) and np.max(np.abs(lengths[0] - home)) <= HOME_ROW_TOLERANCE_MM)
    poses = len(lengths) - (1 if first_is_home else 0)
    needed = _poses_needed(module)
    if poses < needed:
        raise CalibrationInputError(f"{module_name}: {poses} poses besides the home; the fit needs at least {needed}")
    distances = []
    if platform_distances:
        pairs = _platform_pairs(module)
        if module.joint != "spherical":
            raise CalibrationInputError("platform distances: only for the spherical modules (p12,p23,p31)")
        if len(platform_distances) != len(pairs):
            raise CalibrationInputError(f"platform distances: expected {len(pairs)} values (p12,p23,p31)")
        for (a, b), d in zip(pairs, platform_distances, strict=True):
            if not (math.isfinite(d) and d > 0):
                raise CalibrationInputError("platform distances: must be positive (mm)")
            distances.append((a, b, float(d), PLATFORM_DISTANCE_SIGMA_MM))
    result = _core.calibrate_module(
        module.geometry,
        home,
        lengths,
        first_is_home,
        estimate_drum_scale=estimate_drum_scale,
        robust_loss_mm=robust_loss_mm,
        platform_distances=distances,
        max_iterations=max_iterations,
    )
    return ModuleCalibrationReport(module_name, result, first_is_home)


def _poses_needed(module: Module) -> int:
    """Poses besides the home for more length equations than unknowns: each pose adds m lengths and
    n orientation unknowns; the geometry has 3 per base point, 3 per platform block (2 each for the
    planar elbow) and one offset per cable, less the gauge (docs/calibration.md)."""
    m, n = module.cables, module.dof
    per_point = 3 if module.joint == "spherical" else 2
    blocks = len(_platform_points(module))
    gauge = 3 if module.joint == "spherical" else m
    unknowns = per_point * (m + blocks) + m - gauge - m  # the home's m lengths pay for m of them
    return max(1, math.ceil(unknowns / (m - n)))

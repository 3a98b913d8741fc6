"""The statics of a whole arm pose under gravity with a payload (docs/control.md, "Gravity and
payload"): per module the known moment D_known (the moment its cables must exert to hold the distal
links and a payload at the tool point, A t = D of thesis 4.1), the controller's minimum-norm tensions
for it within [t_min, t_max], and whether every module can hold it.

All of it is the C++ core's (gravity.h, tension_distribution.h), the code the module controllers
run; this module validates input and packs results. The integrator's check of a path is
`arm_statics(arm, joints, payload_kg).feasible` at each sample.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from cdra import _core
from cdra.arm import Arm, SingularPoseError, TensionReport, _tolist
from cdra.pose import FloatArray
from cdra_arm.arm_file import MODULE_NAMES

JOINT_COUNT = 7  # shoulder (phi, theta, sigma), elbow (alpha), wrist (phi, theta, sigma)


@dataclass(frozen=True)
class ModuleStatics:
    """One module of an ArmStatics."""

    module: str
    angles: FloatArray  # its joint coordinates, rad
    d_known: FloatArray  # N mm, its base frame: (M_y,) for the elbow, (M_x, M_y, M_z) otherwise
    within_limits: bool
    singular: bool  # rank A < n at this pose: no tensions at all
    report: TensionReport | None  # the tensions for D = d_known; None when singular

    @property
    def feasible(self) -> bool:
        """Some tensions within [t_min, t_max] hold D_known at this pose."""
        return self.report is not None and self.report.feasible

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "angles": _tolist(self.angles),
            "d_known": _tolist(self.d_known),
            "within_limits": self.within_limits,
            "feasible": self.feasible,
        }
        if self.report is not None:
            out |= {k: v for k, v in self.report.to_json().items() if k != "moment"}
        else:
            out |= {"tensions": None, "singular": True}
        return out


@dataclass(frozen=True)
class ArmStatics:
    """The statics of one arm pose (see the module's docstring)."""

    joints: FloatArray  # the 7 joint coordinates, rad
    payload_kg: float
    modules: dict[str, ModuleStatics]

    @property
    def feasible(self) -> bool:
        """Every module holds its D_known with tensions within [t_min, t_max]."""
        return all(m.feasible for m in self.modules.values())

    @property
    def within_limits(self) -> bool:
        return all(m.within_limits for m in self.modules.values())

    def to_json(self) -> dict[str, Any]:
        return {
            "joints": _tolist(self.joints),
            "payload_kg": self.payload_kg,
            "feasible": self.feasible,
            "within_limits": self.within_limits,
            "modules": {n: m.to_json() for n, m in self.modules.items()},
        }


def joint_vector(joints: Sequence[float] | Mapping[str, Any] | FloatArray) -> FloatArray:
    """The 7 joint coordinates from 7 numbers or {"shoulder": [3], "elbow": [1] or x, "wrist": [3]}."""
    if isinstance(joints, Mapping):
        missing = [n for n in MODULE_NAMES if n not in joints]
        if missing:
            raise ValueError(f"joints.{missing[0]}: missing")
        parts = [np.atleast_1d(np.asarray(joints[n], dtype=np.float64)) for n in MODULE_NAMES]
        q = np.concatenate(parts)
    else:
        try:
            q = np.asarray(joints, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError):
            raise ValueError(f"joints: expected {JOINT_COUNT} numbers, got {joints!r}") from None
    if q.size != JOINT_COUNT:
        raise ValueError(
            f"joints: expected {JOINT_COUNT} angles (shoulder phi,theta,sigma, elbow alpha, wrist "
            f"phi,theta,sigma), got {q.size}"
        )
    if not np.isfinite(q).all():
        raise ValueError("joints: every angle must be finite")
    return q


def check_payload(payload_kg: float) -> float:
    if isinstance(payload_kg, bool) or not isinstance(payload_kg, int | float) or not math.isfinite(payload_kg):
        raise ValueError(f"payload: expected a finite mass in kg, got {payload_kg!r}")
    if payload_kg < 0.0:
        raise ValueError(f"payload: a mass cannot be negative, got {payload_kg:g} kg")
    return float(payload_kg)


def known_moments(arm: Arm, joints: Any, payload_kg: float = 0.0) -> dict[str, FloatArray]:
    """D_known per module (N mm, each in its base frame) at 7 joint coordinates with a payload."""
    q = joint_vector(joints)
    d = _core.known_moments(arm.geometry, q[0:3], float(q[3]), q[4:7], check_payload(payload_kg))
    return dict(zip(MODULE_NAMES, (np.asarray(x) for x in d), strict=True))


def split_joints(q: FloatArray) -> dict[str, FloatArray]:
    return {"shoulder": q[0:3], "elbow": q[3:4], "wrist": q[4:7]}


def arm_statics(
    arm: Arm, joints: Any, payload_kg: float = 0.0, t_min: float | None = None, t_max: float | None = None
) -> ArmStatics:
    """The statics of an arm pose (7 joint coordinates, rad) with a payload (kg) at the tool point:
    per module D_known, the minimum-norm tensions within [t_min, t_max] (default the controller's:
    the EDS's lower tension level and command maximum tension, 250 N) and feasibility. Raises
    ValueError for bad input; an infeasible or singular pose is a result, not an error."""
    q = joint_vector(joints)
    d = known_moments(arm, q, payload_kg)
    out: dict[str, ModuleStatics] = {}
    for name, angles in split_joints(q).items():
        module = arm.module(name)
        try:
            report: TensionReport | None = module.tensions(angles, d[name], t_min, t_max)
        except SingularPoseError:
            report = None
        out[name] = ModuleStatics(
            module=name,
            angles=angles,
            d_known=d[name],
            within_limits=module.within_limits(angles),
            singular=report is None,
            report=report,
        )
    return ArmStatics(joints=q, payload_kg=float(payload_kg), modules=out)


def random_joints(arm: Arm, rng: np.random.Generator) -> FloatArray:
    """Joint coordinates uniform within every module's limits (phi free: [-pi, pi])."""
    parts = []
    for name in MODULE_NAMES:
        g = arm.module(name).geometry
        lo, hi = np.asarray(g.lower)[: g.dof], np.asarray(g.upper)[: g.dof]
        parts.append(rng.uniform(lo, hi))
    return np.concatenate(parts)


def feasible_fraction(
    arm: Arm, payload_kg: float, poses: int, seed: int, t_min: float | None = None, t_max: float | None = None
) -> float:
    """The fraction of `poses` seeded random poses within the joint limits (uniform in the joint
    coordinates) at which every module holds the arm and the payload within [t_min, t_max]."""
    rng = np.random.default_rng(seed)
    held = sum(arm_statics(arm, random_joints(arm, rng), payload_kg, t_min, t_max).feasible for _ in range(poses))
    return held / poses


@dataclass(frozen=True)
class LoadedTensionReport(TensionReport):
    """A module's tensions for its known moment at a whole arm pose (plus an extra moment, if any):
    `cdra tensions --arm-angles ... --payload KG`."""

    payload_kg: float = 0.0
    arm_angles: FloatArray | None = None  # the 7 joint coordinates, rad
    d_known: FloatArray | None = None  # N mm, the module's base frame

    def to_json(self) -> dict[str, Any]:
        return super().to_json() | {
            "payload_kg": self.payload_kg,
            "arm_angles": _tolist(self.arm_angles),
            "d_known": _tolist(self.d_known),
        }


def loaded_tensions(
    arm: Arm,
    module: str,
    joints: Any,
    payload_kg: float,
    extra_moment: Any = None,
    t_min: float | None = None,
    t_max: float | None = None,
    stiffness_target: float | None = None,
) -> LoadedTensionReport:
    """Module.tensions for D = D_known (gravity and payload at the 7 joint coordinates) + an extra
    moment (N mm, default 0). Raises ValueError for bad input, SingularPoseError where rank A < n."""
    q = joint_vector(joints)
    m = arm.module(module)
    d_known = known_moments(arm, q, payload_kg)[module]
    extra = m.moment(extra_moment)
    report = m.tensions(split_joints(q)[module], d_known + extra, t_min, t_max, stiffness_target)
    fields = {f.name: getattr(report, f.name) for f in dataclasses.fields(report)}
    return LoadedTensionReport(**fields, payload_kg=float(payload_kg), arm_angles=q, d_known=d_known)

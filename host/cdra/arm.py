"""The arm and its modules, computed by the C++ core (cdra._core).

Units: mm and rad. Frames (docs/arm-file.md): each module's base frame sits
at its joint centre, fixed to the previous body; its platform frame turns
with the module. Tool poses are T_OF in the arm base frame {O}.

This module only validates input, calls the core and packs the results into
dataclasses: there is no second implementation of the model in Python.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from cdra import _core
from cdra.pose import FloatArray, pose_matrix, pose_rows
from cdra.tension_limits import TensionLimits, controller_defaults
from cdra_arm import arm_file
from cdra_arm.arm_file import MODULE_NAMES, ArmSpec

JOINT_NAMES = {"spherical": ("phi", "theta", "sigma"), "revolute": ("alpha",)}
DEFAULT_IK_SAMPLES = 72


class UnreachablePoseError(ValueError):
    """The wrist joint centre of a pose is out of the arm's reach."""


class ForwardKinematicsError(ValueError):
    """Cable lengths no pose of a module has, or lengths that are not valid."""


class SingularPoseError(ValueError):
    """A posture where the cables' structure matrix A has rank < n: no tensions apply."""


def _floats(values: Any, count: int, what: str) -> FloatArray:
    """A finite float vector of `count` values, or a ValueError naming `what`."""
    # Method calls rather than np.all(...): this runs on every FK and IK call,
    # where numpy's per-call overhead is most of the cost.
    try:
        a = np.asarray(values, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"{what}: expected {count} numbers") from None
    if a.size != count:
        raise ValueError(f"{what}: expected {count} numbers, got {a.size}")
    if not np.isfinite(a).all():
        raise ValueError(f"{what}: NaN or infinite value")
    return a


def _tolist(a: npt.ArrayLike) -> Any:
    return np.asarray(a, dtype=np.float64).tolist()


@dataclass(frozen=True)
class ClosureReport:
    """Statics of one module at one posture (§4.3-§4.6)."""

    module: str
    angles: FloatArray  # joint coordinates, rad
    structure_matrix: FloatArray  # A (4.1), n x m, mm
    tension_closure: bool  # §4.3.3
    verdict: str  # the core's sentence for the verdict
    null_space: FloatArray  # unit null vectors of A (4.8), m x (m - rank A)
    sci: float  # stiffness condition index (§4.6.2), in [0, 1]

    def to_json(self) -> dict[str, Any]:
        return {
            "structure_matrix": _tolist(self.structure_matrix),
            "tension_closure": self.tension_closure,
            "null_space": _tolist(self.null_space),
            "sci": self.sci,
        }


@dataclass(frozen=True)
class TensionReport:
    """The controller's optimal tensions of one module at one posture (§5.3.1, 5.1-5.2).

    The minimum-norm tensions T with A T = D and t_min <= T <= t_max, by the core's exact
    solver (tension_distribution.h), and the n cables the hybrid law keeps under position
    control (position_cables.h: the best conditioned N_force of 5.2).
    """

    module: str
    angles: FloatArray  # joint coordinates, rad
    moment: FloatArray  # D, N mm about the joint centre, base frame: (M_y,) or (M_x, M_y, M_z)
    t_min: float  # N
    t_max: float  # N
    feasible: bool  # some tensions within [t_min, t_max] balance D
    tensions: FloatArray | None  # N, one per cable; None when not feasible
    bounds: tuple[int, ...]  # per cable: -1 on t_min, 0 free, +1 on t_max (all 0 when not feasible)
    position_cables: tuple[int, ...]  # 1-based cable numbers, n of them
    conditioning: float  # smallest singular value of N_force, orthonormal N, in (0, 1]
    # lambda_min of K = A diag((k' + t_i)/l_i) A^T at the tensions (4.11-4.14, the tension term
    # kept), N mm/rad; None when not feasible or with rigid cables (k' = 0)
    stiffness: float | None = None
    level: float | None = None  # N: the lower level the tensions were found at (t_min, or above)
    stiffness_target: float | None = None  # N mm/rad, when one was asked for (0x2070 sub 3)
    stiffness_met: bool | None = None  # whether the target was reached

    def to_json(self) -> dict[str, Any]:
        out = {
            "tensions": None if self.tensions is None else _tolist(self.tensions),
            "feasible": self.feasible,
            "position_cables": list(self.position_cables),
            "conditioning": self.conditioning,
            "moment": _tolist(self.moment),
            "t_min": self.t_min,
            "t_max": self.t_max,
            "stiffness": self.stiffness,
            "level": self.level,
        }
        if self.stiffness_target is not None:
            out["stiffness_target"] = self.stiffness_target
            out["stiffness_met"] = self.stiffness_met
        return out


@dataclass(frozen=True)
class ModuleFkSolution:
    """FK of one module: its orientation from all m cable lengths."""

    module: str
    rotation: FloatArray  # platform orientation in the module's base frame
    joints: FloatArray  # alpha or (phi, theta, sigma), rad
    residual_mm: float  # max_i |l_i(R) - l_i| over all m cables
    tension_closed: bool


@dataclass(frozen=True)
class IkSolution:
    """The arm IK (3.36-3.43) at one tool pose."""

    lengths: dict[str, FloatArray]  # mm, per module
    joints: dict[str, FloatArray]  # rad: shoulder/wrist (phi, theta, sigma), elbow (alpha,)
    rotations: dict[str, FloatArray]  # R_OS, R_SE, R_EW in their base frames
    theta_os2: float  # rad, the redundancy angle (3.41)
    manipulability: float  # shoulder m_J (3.42), mm
    feasible: bool  # joint limits and tension closure of all three modules
    reasons: list[str]  # why not feasible, e.g. "wrist: joint limits exceeded"

    def to_json(self) -> dict[str, Any]:
        return {
            "lengths": {k: _tolist(v) for k, v in self.lengths.items()},
            "joints": {k: _tolist(v) for k, v in self.joints.items()},
            "theta_os2": self.theta_os2,
            "manipulability": self.manipulability,
            "feasible": self.feasible,
            "reasons": list(self.reasons),
        }


@dataclass(frozen=True)
class FkSolution:
    """The arm FK (3.35) from the cable lengths of all three modules."""

    pose: FloatArray  # T_OF, 4x4, mm
    joints: dict[str, FloatArray]  # rad
    rotations: dict[str, FloatArray]
    residual_mm: float  # max over all 14 cables of |l_i(pose) - l_i|
    tension_closed: bool  # all three modules

    def to_json(self) -> dict[str, Any]:
        return {
            "pose": pose_rows(self.pose),
            "joints": {k: _tolist(v) for k, v in self.joints.items()},
            "residual_mm": self.residual_mm,
        }


class Module:
    """One CDPM module of an arm: geometry and the core's maps at a posture.

    Postures are joint coordinates: (alpha,) for the revolute elbow,
    (phi, theta, sigma) Tilt-&-Torsion angles (3.23) for a spherical module.
    """

    def __init__(self, name: str, geometry: _core.ModuleGeometry) -> None:
        self.name = name
        self.geometry = geometry

    def __repr__(self) -> str:
        return f"Module({self.name!r}, {self.joint}, {self.cables} cables)"

    @property
    def joint(self) -> str:
        return self.geometry.joint

    @property
    def dof(self) -> int:
        return self.geometry.dof

    @property
    def cables(self) -> int:
        return self.geometry.cables

    @property
    def joint_names(self) -> tuple[str, ...]:
        return JOINT_NAMES[self.joint]

    def angles(self, angles: Any) -> FloatArray:
        """Validated joint coordinates (rad)."""
        names = ", ".join(self.joint_names)
        return _floats(angles, self.dof, f"{self.name} angles ({names})")

    def rotation(self, angles: Any) -> FloatArray:
        """Platform orientation Ry(alpha) (3.11) or R(phi, theta, sigma) (3.23)."""
        return _core.module_rotation(self.geometry, self.angles(angles))

    def joints_of(self, rotation: npt.ArrayLike) -> FloatArray:
        """Joint coordinates of a platform orientation (inverse of rotation())."""
        return _core.module_joints(self.geometry, np.asarray(rotation, dtype=np.float64))

    def within_limits(self, angles: Any) -> bool:
        return bool(self.geometry.within_limits(self.angles(angles)))

    def lengths(self, angles: Any) -> FloatArray:
        """Cable lengths (3.13), mm."""
        return _core.cable_lengths(self.geometry, self.rotation(angles))

    def unit_vectors(self, angles: Any) -> FloatArray:
        """Unit cable vectors, base point -> platform point, base axes, 3 x m."""
        return _core.cable_unit_vectors(self.geometry, self.rotation(angles))

    def jacobian(self, angles: Any) -> FloatArray:
        """J_// (3.21), m x n, mm: cable rates from the angular velocity."""
        return _core.jacobian(self.geometry, self.rotation(angles))

    def structure_matrix(self, angles: Any) -> FloatArray:
        """A = -J_//^T (4.1-4.2), n x m."""
        return _core.structure_matrix(self.geometry, self.rotation(angles))

    def manipulability(self, angles: Any) -> float:
        """m_J = sqrt(det(J^T J)) (3.42), mm."""
        return float(_core.manipulability(self.geometry, self.rotation(angles)))

    def closure(self, angles: Any) -> ClosureReport:
        """Tension closure (§4.3.3), null space (4.8) and SCI (§4.6.2) at a posture."""
        q = self.angles(angles)
        r = _core.module_rotation(self.geometry, q)
        a = _core.structure_matrix(self.geometry, r)
        verdict = _core.tension_closure(a)
        k = _core.stiffness(a, _core.cable_lengths(self.geometry, r), 1.0)  # SCI does not depend on k'
        return ClosureReport(
            module=self.name,
            angles=q,
            structure_matrix=a,
            tension_closure=verdict == _core.ClosureVerdict.CLOSED,
            verdict=_core.verdict_text(verdict),
            null_space=_core.null_space(a),
            sci=float(_core.stiffness_condition_index(k)),
        )

    def moment(self, moment: Any) -> FloatArray:
        """D, the moment the cables must exert (A T = D; N mm about the joint centre, base
        frame), as n values. None is no moment. A spherical module takes (M_x, M_y, M_z). The
        revolute elbow's cables exert only M_y, about its axis y (3.11; its bearing takes the
        rest): it takes M_y alone, or (M_x, M_y, M_z) with M_x = M_z = 0."""
        if moment is None:
            return np.zeros(self.dof)
        if self.dof == 3:
            return _floats(moment, 3, f"moment ({self.name}: mx, my, mz in N mm)")
        try:
            count = np.asarray(moment, dtype=np.float64).size
        except (TypeError, ValueError):
            count = 0
        if count != 3:
            return _floats(moment, 1, f"moment ({self.name}: my, or mx,my,mz with mx = mz = 0, N mm)")
        mx, my, mz = _floats(moment, 3, f"moment ({self.name}: mx, my, mz in N mm)")
        if mx != 0.0 or mz != 0.0:
            raise ValueError(
                f"moment: the {self.name} turns about its y axis only, so its cables exert M_y alone: "
                f"give 'my', or 'mx,my,mz' with mx = mz = 0 (got mx = {mx:g}, mz = {mz:g})"
            )
        return np.array([my])

    def tensions(
        self,
        angles: Any,
        moment: Any = None,
        t_min: float | None = None,
        t_max: float | None = None,
        stiffness_target: float | None = None,
    ) -> TensionReport:
        """The controller's minimum-norm tensions (N) at a posture for the moment D (N mm, see
        moment()), within [t_min, t_max]; by default the controller's (tension_limits: the EDS's
        lower tension level and command maximum tension). With a stiffness target (N mm/rad,
        0x2070 sub 3) the lower level is raised from t_min until lambda_min(K) reaches it, as the
        controller does (docs/control.md), k' the EDS's. Raises ValueError for bad input and
        SingularPoseError where A has rank < n. No tensions within the bounds is a result:
        feasible False, tensions None."""
        q = self.angles(angles)
        d = self.moment(moment)
        lo, hi = self._tension_bounds(t_min, t_max)
        k_prime = controller_defaults().k_prime
        if stiffness_target is not None:
            target = stiffness_target
            if isinstance(target, bool) or not isinstance(target, int | float) or not math.isfinite(target):
                raise ValueError(f"stiffness_target: expected a finite number (N mm/rad), got {target!r}")
            if target < 0.0:
                raise ValueError(f"stiffness_target {target:g} N mm/rad: must be at least 0 (0: none)")
            if not k_prime > 0.0:
                raise ValueError("stiffness_target: the EDS's cables are rigid (0x2030 sub 6 = 0): no stiffness model")
        r = _core.module_rotation(self.geometry, q)
        a = _core.structure_matrix(self.geometry, r)
        lengths = _core.cable_lengths(self.geometry, r)
        level: float | None = lo
        met: bool | None = None
        stiffness: float | None = None
        optimal = _core.TensionStatus.OPTIMAL
        if stiffness_target is None:
            sol = _core.minimum_norm_tensions(a, d, lo, hi)
            if sol.status == optimal and k_prime > 0.0:
                stiffness = float(_core.minimum_stiffness(a, lengths, k_prime, sol.tensions))
        else:
            stiff = _core.tensions_for_stiffness(a, d, lengths, k_prime, lo, hi, float(stiffness_target))
            sol, level, met = stiff.solution, float(stiff.level), bool(stiff.target_met)
            stiffness = float(stiff.stiffness) if sol.status == optimal else None
        if sol.status == _core.TensionStatus.SINGULAR:
            raise SingularPoseError(
                f"singular pose: the {self.name}'s cables span fewer than {self.dof} moment directions "
                f"at {', '.join(f'{n}={x:g}' for n, x in zip(self.joint_names, q, strict=True))}"
            )
        choice = _core.best_position_cables(a)
        feasible = sol.status == optimal
        return TensionReport(
            module=self.name,
            angles=q,
            moment=d,
            t_min=lo,
            t_max=hi,
            feasible=feasible,
            tensions=sol.tensions if feasible else None,
            bounds=tuple(sol.bounds) if feasible else (0,) * self.cables,
            position_cables=tuple(i + 1 for i in range(self.cables) if choice.mask >> i & 1),
            conditioning=float(choice.conditioning),
            stiffness=stiffness,
            level=level if feasible else None,
            stiffness_target=None if stiffness_target is None else float(stiffness_target),
            stiffness_met=met,
        )

    @staticmethod
    def _tension_bounds(t_min: float | None, t_max: float | None) -> tuple[float, float]:
        bounds = []
        for name, given in (("t_min", t_min), ("t_max", t_max)):
            if given is None:
                default = getattr(controller_defaults(), name)
                bounds.append((default, f"{name} {default:g} N (default: {TensionLimits.source(name)})"))
                continue
            if isinstance(given, bool) or not isinstance(given, int | float) or not math.isfinite(given):
                raise ValueError(f"{name}: expected a finite number (N), got {given!r}")
            bounds.append((float(given), f"{name} {float(given):g} N"))
        (lo, lo_text), (hi, hi_text) = bounds
        if lo < 0.0:
            raise ValueError(f"{lo_text}: a cable cannot push, the lower bound must be at least 0 N")
        if lo >= hi:
            raise ValueError(f"tension bounds: {lo_text} must be below {hi_text}")
        return lo, hi

    def check_lengths(self, lengths: Any) -> FloatArray:
        """Validated cable lengths: m finite positive numbers, mm."""
        a = _floats(lengths, self.cables, f"lengths.{self.name}")
        if not (a > 0.0).all():
            raise ValueError(f"lengths.{self.name}: cable lengths must be positive")
        return a

    def fk(self, lengths: Any, initial_guess: npt.ArrayLike | None = None) -> ModuleFkSolution:
        """The module's orientation from its m cable lengths (module_fk.h)."""
        guess = None if initial_guess is None else np.asarray(initial_guess, dtype=np.float64)
        res = _core.module_fk(self.geometry, self.check_lengths(lengths), guess)
        if res.status != _core.FkStatus.OK:
            raise ForwardKinematicsError(f"{self.name}: {_core.fk_status_text(res.status)}")
        return ModuleFkSolution(
            module=self.name,
            rotation=res.rotation,
            joints=self.joints_of(res.rotation),
            residual_mm=float(res.residual),
            tension_closed=bool(res.tension_closed),
        )


def _transform(t: arm_file.Transform) -> tuple[FloatArray, FloatArray]:
    return np.array(t.rotation, dtype=np.float64), np.array(t.translation, dtype=np.float64)


def _module_geometry(m: arm_file.ModuleSpec) -> _core.ModuleGeometry:
    return _core.ModuleGeometry(
        m.joint,
        np.array(m.base, dtype=np.float64).T,
        np.array(m.platform, dtype=np.float64).T,
        np.array(m.lower, dtype=np.float64),
        np.array(m.upper, dtype=np.float64),
    )


class Arm:
    """The 7-DOF arm (§3.4) of an arm file: IK, FK and module statics."""

    def __init__(self, spec: ArmSpec) -> None:
        self.spec = spec
        geometries = [_module_geometry(spec.modules[n]) for n in MODULE_NAMES]
        self.geometry = _core.ArmGeometry(
            geometries,
            [_transform(spec.modules[n].mount) for n in MODULE_NAMES],
            _transform(spec.tool),
            [(m.mass.kg, np.array(m.mass.com, dtype=np.float64)) for m in (spec.modules[n] for n in MODULE_NAMES)],
            np.array(spec.gravity, dtype=np.float64),
        )
        self.modules = {n: Module(n, g) for n, g in zip(MODULE_NAMES, geometries, strict=True)}

    @classmethod
    def load(cls, path: str | Path | None = None) -> Arm:
        """The arm of an arm file; default the shipped thesis prototype. Raises ArmFileError."""
        return cls(arm_file.load(path))

    def __repr__(self) -> str:
        return f"Arm({self.spec.name!r})"

    @property
    def name(self) -> str:
        return self.spec.name

    def module(self, name: str) -> Module:
        if name not in self.modules:
            raise ValueError(f"module: unknown module {name!r} (expected {', '.join(MODULE_NAMES)})")
        return self.modules[name]

    def ik(self, pose: npt.ArrayLike, theta_os2: float | None = None, samples: int = DEFAULT_IK_SAMPLES) -> IkSolution:
        """The arm IK for a tool pose T_OF (12 row-major numbers, 3x4 or 4x4; mm).

        theta_os2 (rad) fixes the redundancy angle, R_OS = Rot(w, theta_os2) R_OS1
        (3.38-3.41); None chooses it by maximising the shoulder manipulability
        (3.42) among the postures within the joint limits and tension-closed.
        Raises PoseError for a bad rotation and UnreachablePoseError if the wrist
        joint is out of reach. A reachable pose outside the limits or not
        tension-closed is returned with feasible = False and its reasons.
        """
        t = pose_matrix(pose)
        if theta_os2 is not None and not math.isfinite(theta_os2):
            raise ValueError("theta_os2: must be a finite number (rad)")
        res = _core.arm_ik(self.geometry, t, theta_os2, samples)
        if res.status != _core.IkStatus.OK:
            raise UnreachablePoseError("unreachable pose: the wrist joint centre is out of the arm's reach")
        rotations = dict(zip(MODULE_NAMES, res.rotations, strict=True))
        return IkSolution(
            lengths=dict(zip(MODULE_NAMES, res.lengths, strict=True)),
            joints={"shoulder": res.shoulder, "elbow": np.array([res.elbow]), "wrist": res.wrist},
            rotations=rotations,
            theta_os2=float(res.theta_os2),
            manipulability=float(res.manipulability),
            feasible=bool(res.feasible),
            reasons=list(res.reasons),
        )

    def check_lengths(self, lengths: Mapping[str, Any]) -> dict[str, FloatArray]:
        """Validated cable lengths of all three modules, mm."""
        if not isinstance(lengths, Mapping):
            raise ValueError("lengths: expected an object with shoulder, elbow and wrist lists")
        unknown = sorted(set(lengths) - set(MODULE_NAMES))
        if unknown:
            raise ValueError(f"lengths: unknown module {unknown[0]!r} (expected {', '.join(MODULE_NAMES)})")
        missing = [n for n in MODULE_NAMES if n not in lengths]
        if missing:
            raise ValueError(f"lengths.{missing[0]}: missing")
        return {n: self.modules[n].check_lengths(lengths[n]) for n in MODULE_NAMES}

    def fk(self, lengths: Mapping[str, Any], initial_guesses: Mapping[str, npt.ArrayLike] | None = None) -> FkSolution:
        """The tool pose from the cable lengths {"shoulder": [6], "elbow": [2], "wrist": [6]} (mm).

        initial_guesses (module rotations) matter only for modules without a
        closed-form FK. Raises ForwardKinematicsError naming the module whose
        lengths no pose has.
        """
        checked = self.check_lengths(lengths)
        guesses = None
        if initial_guesses is not None:
            guesses = [np.asarray(initial_guesses.get(n, np.eye(3)), dtype=np.float64) for n in MODULE_NAMES]
        res = _core.arm_fk(self.geometry, [checked[n] for n in MODULE_NAMES], guesses)
        rotations = dict(zip(MODULE_NAMES, res.rotations, strict=True))
        if res.status != _core.FkStatus.OK:
            failed = [n for n in MODULE_NAMES if not np.all(np.isfinite(rotations[n]))]
            who = failed[0] if failed else "arm"
            raise ForwardKinematicsError(f"{who}: {_core.fk_status_text(res.status)}")
        return FkSolution(
            pose=res.tool_pose,
            joints={n: self.modules[n].joints_of(rotations[n]) for n in MODULE_NAMES},
            rotations=rotations,
            residual_mm=float(res.residual),
            tension_closed=bool(res.tension_closed),
        )

    def closure(self, module: str, angles: Any) -> ClosureReport:
        """Tension closure, null space and SCI of one module at joint coordinates (rad)."""
        return self.module(module).closure(angles)

    def tensions(
        self,
        module: str,
        angles: Any,
        moment: Any = None,
        t_min: float | None = None,
        t_max: float | None = None,
        stiffness_target: float | None = None,
    ) -> TensionReport:
        """The controller's optimal tensions of one module (Module.tensions)."""
        return self.module(module).tensions(angles, moment, t_min, t_max, stiffness_target)

    def tool_pose(self, joints: Mapping[str, Any]) -> FloatArray:
        """T_OF (3.35) from joint coordinates {"shoulder": [3], "elbow": [1], "wrist": [3]} (rad)."""
        missing = [n for n in MODULE_NAMES if n not in joints]
        if missing:
            raise ValueError(f"joints.{missing[0]}: missing")
        r = [self.modules[n].rotation(joints[n]) for n in MODULE_NAMES]
        return _core.tool_pose(self.geometry, *r)


def tension_closed(structure_matrix: npt.ArrayLike) -> bool:
    """Whether A (n x m, n in {1, 3}) is tension-closed, by the core's §4.3.3 test."""
    a = np.asarray(structure_matrix, dtype=np.float64)
    return _core.tension_closure(np.atleast_2d(a)) == _core.ClosureVerdict.CLOSED

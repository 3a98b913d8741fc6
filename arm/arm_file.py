"""Reading and validating arm files (format: docs/arm-file.md).

Pure Python, depending on nothing of the host: the build's header generator
(tools/gen_arm_header.py) imports it too, so the C++ tests and firmware
defaults come from the same parser and the same data file as the host package.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from cdra_arm.roster import JOINT_OF_MODULE, MODULE_NAMES

FORMAT = "cdra-arm/1"
DOF = {"spherical": 3, "revolute": 1}
MAX_CABLES = 8  # cdra::core::kMaxCables
COINCIDENT_MM = 1e-6
# Standard gravity, m/s^2, pointing down -z: the prototype stands on its base
# with the arm up at home (docs/arm-file.md, "Mass properties").
STANDARD_GRAVITY: tuple[float, float, float] = (0.0, 0.0, -9.80665)
DEFAULT_ARM = Path(__file__).with_name("prototype_arm.yaml")


class ArmFileError(ValueError):
    """A malformed or impossible arm file; the message names the field."""


Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]
IDENTITY: Mat3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


@dataclass(frozen=True)
class Transform:
    """A fixed rigid transform (p, R) of (3.1)."""

    rotation: Mat3 = IDENTITY
    translation: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class LinkMass:
    """The rigid link a module's platform carries, as one mass (docs/arm-file.md).

    `com` is its centre of mass in mm, in the platform frame, from the joint
    centre; a module without a `mass` block carries a massless link.
    """

    kg: float = 0.0
    com: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class ModuleSpec:
    name: str
    joint: str  # "spherical" or "revolute"
    mount: Transform
    base: list[Vec3]  # mm, module base frame, from the joint centre
    platform: list[Vec3]  # mm, platform frame, from the joint centre
    lower: Vec3  # rad: (alpha, 0, 0) or (phi, theta, sigma)
    upper: Vec3
    mass: LinkMass = field(default_factory=LinkMass)

    @property
    def dof(self) -> int:
        return DOF[self.joint]


@dataclass(frozen=True)
class ArmSpec:
    name: str
    modules: dict[str, ModuleSpec]
    tool: Transform
    source: str = field(default="")
    gravity: Vec3 = STANDARD_GRAVITY  # m/s^2, in the arm base frame {O}


def load(path: str | Path | None = None) -> ArmSpec:
    """Reads and validates an arm file; the default is the thesis prototype."""
    path = Path(path) if path is not None else DEFAULT_ARM
    try:
        text = path.read_text()
    except OSError as e:
        raise ArmFileError(f"arm file {path}: cannot read: {e.strerror}") from None
    try:
        doc = yaml.load(text, Loader=_UniqueKeyLoader)  # a SafeLoader subclass
    except ArmFileError as e:
        raise ArmFileError(f"arm file {path}: {e}") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise ArmFileError(f"arm file {path}: not valid YAML{where}") from None
    try:
        return parse(doc, source=str(path))
    except ArmFileError as e:
        raise ArmFileError(f"arm file {path}: {e}") from None


def parse(doc: Any, source: str = "") -> ArmSpec:
    """Validates an already-parsed arm document."""
    root = _mapping(doc, "(top level)")
    _known(root, "", ("format", "name", "units", "modules", "tool", "gravity"))
    fmt = _field(root, "format", "")
    if fmt != FORMAT:
        raise ArmFileError(f"format: expected '{FORMAT}', got {fmt!r}")
    units = _mapping(_field(root, "units", ""), "units")
    _known(units, "units.", ("length", "angle"))
    if _field(units, "length", "units.") != "mm":
        raise ArmFileError("units.length: only 'mm' is supported")
    angle = _field(units, "angle", "units.")
    if angle not in ("deg", "rad"):
        raise ArmFileError(f"units.angle: expected 'deg' or 'rad', got {angle!r}")
    to_rad = math.pi / 180.0 if angle == "deg" else 1.0
    modules_doc = _mapping(_field(root, "modules", ""), "modules")
    unknown = sorted(set(modules_doc) - set(MODULE_NAMES))
    if unknown:
        raise ArmFileError(f"modules.{unknown[0]}: unknown module (expected {', '.join(MODULE_NAMES)})")
    modules = {n: _module(n, _field(modules_doc, n, "modules."), to_rad) for n in MODULE_NAMES}
    tool = _transform(_field(root, "tool", ""), "tool")
    gravity = _vec3(root["gravity"], "gravity") if "gravity" in root else STANDARD_GRAVITY
    name = root.get("name", source or "unnamed arm")
    if not isinstance(name, str):
        raise ArmFileError(f"name: expected a string, got {type(name).__name__}")
    return ArmSpec(name=name, modules=modules, tool=tool, source=source, gravity=gravity)


def _module(name: str, doc: Any, to_rad: float) -> ModuleSpec:
    where = f"modules.{name}"
    m = _mapping(doc, where)
    _known(m, where + ".", ("joint", "mount", "limits", "cables", "mass"))
    joint = _field(m, "joint", where + ".")
    if joint != JOINT_OF_MODULE[name]:
        raise ArmFileError(f"{where}.joint: the {name} must be {JOINT_OF_MODULE[name]}, got {joint!r}")
    mount = _transform(_field(m, "mount", where + "."), where + ".mount")
    cables = _field(m, "cables", where + ".")
    if not isinstance(cables, list):
        raise ArmFileError(f"{where}.cables: expected a list, got {type(cables).__name__}")
    n = DOF[joint]
    if not n + 1 <= len(cables) <= MAX_CABLES:
        raise ArmFileError(f"{where}.cables: a {n}-DOF module needs {n + 1} to {MAX_CABLES} cables, got {len(cables)}")
    base, platform = [], []
    for i, c in enumerate(cables):
        cw = f"{where}.cables[{i}]"
        cm = _mapping(c, cw)
        _known(cm, cw + ".", ("base", "platform"))
        base.append(_vec3(_field(cm, "base", cw + "."), cw + ".base"))
        platform.append(_vec3(_field(cm, "platform", cw + "."), cw + ".platform"))
    _check_points(where, base, platform, revolute=(joint == "revolute"))
    lower, upper = _limits(_field(m, "limits", where + "."), where + ".limits", joint, to_rad)
    mass = _mass(m["mass"], where + ".mass") if "mass" in m else LinkMass()
    return ModuleSpec(name, joint, mount, base, platform, lower, upper, mass)


def _mass(doc: Any, where: str) -> LinkMass:
    m = _mapping(doc, where)
    _known(m, where + ".", ("kg", "com"))
    kg = _field(m, "kg", where + ".")
    if not _is_number(kg) or kg < 0.0:
        raise ArmFileError(f"{where}.kg: expected a finite mass >= 0, got {kg!r}")
    return LinkMass(kg=float(kg), com=_vec3(_field(m, "com", where + "."), where + ".com"))


def _check_points(where: str, base: list[Vec3], platform: list[Vec3], revolute: bool) -> None:
    for i, (b, p) in enumerate(zip(base, platform, strict=True)):
        if _dist(b, p) < COINCIDENT_MM:
            raise ArmFileError(f"{where}.cables[{i}]: base and platform points coincide (zero-length cable)")
        if _dist(p, (0.0, 0.0, 0.0)) < COINCIDENT_MM:
            raise ArmFileError(f"{where}.cables[{i}].platform: at the joint centre, so the cable has no moment arm")
        if revolute and (abs(b[1]) > COINCIDENT_MM or abs(p[1]) > COINCIDENT_MM):
            # A revolute module turns about y; its cables act in the x-z plane (§3.2).
            raise ArmFileError(f"{where}.cables[{i}]: a revolute module's points must have y = 0")
        for j in range(i):
            if _dist(b, base[j]) < COINCIDENT_MM and _dist(p, platform[j]) < COINCIDENT_MM:
                raise ArmFileError(f"{where}.cables[{i}]: coincides with cables[{j}]")


def _limits(doc: Any, where: str, joint: str, to_rad: float) -> tuple[Vec3, Vec3]:
    m = _mapping(doc, where)
    names = ("alpha",) if joint == "revolute" else ("phi", "theta", "sigma")
    unknown = sorted(set(m) - set(names))
    if unknown:
        raise ArmFileError(f"{where}.{unknown[0]}: unknown limit for a {joint} joint")
    lo, hi = [-math.pi] * 3, [math.pi] * 3
    for k, key in enumerate(names):
        if key == "phi" and key not in m:
            continue  # phi is free in the thesis arm (§4.5)
        pair = _field(m, key, where + ".")
        if not (isinstance(pair, list) and len(pair) == 2 and all(_is_number(x) for x in pair)):
            raise ArmFileError(f"{where}.{key}: expected [min, max] numbers")
        a, b = (float(x) * to_rad for x in pair)
        if not a < b:
            raise ArmFileError(f"{where}.{key}: min must be below max")
        if key == "theta" and (a < 0.0 or b > math.pi + 1e-12):
            raise ArmFileError(f"{where}.theta: tilt must lie in [0, 180] deg")
        lo[k], hi[k] = a, b
    return (lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])


def _transform(doc: Any, where: str) -> Transform:
    m = _mapping(doc, where)
    unknown = sorted(set(m) - {"translation", "rotation"})
    if unknown:
        raise ArmFileError(f"{where}.{unknown[0]}: unknown field")
    t = _vec3(_field(m, "translation", where + "."), where + ".translation")
    r = IDENTITY
    if "rotation" in m:
        rows = m["rotation"]
        if not (isinstance(rows, list) and len(rows) == 3):
            raise ArmFileError(f"{where}.rotation: expected 3 rows of 3 numbers")
        r = tuple(_vec3(row, f"{where}.rotation[{i}]") for i, row in enumerate(rows))  # type: ignore[assignment]
        if not _is_rotation(r):
            raise ArmFileError(f"{where}.rotation: not a proper rotation (orthonormal, det +1)")
    return Transform(rotation=r, translation=t)


def _is_rotation(r: Mat3, tol: float = 1e-6) -> bool:
    for i in range(3):
        for j in range(3):
            dot = sum(r[k][i] * r[k][j] for k in range(3))
            if abs(dot - (1.0 if i == j else 0.0)) > tol:
                return False
    det = (
        r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0])
    )
    return abs(det - 1.0) < tol


class _UniqueKeyLoader(yaml.SafeLoader):
    """A safe YAML loader that rejects a key given twice in one mapping.

    Plain YAML keeps the last of duplicate keys silently, so a pasted-twice
    `base:` would quietly replace the first.
    """

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, (str, int, float, bool)):
                continue  # the base class reports unhashable keys
            if key in seen:
                raise ArmFileError(f"{key}: duplicate key at line {key_node.start_mark.line + 1}")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _known(m: dict[str, Any], prefix: str, keys: tuple[str, ...]) -> None:
    unknown = sorted(str(k) for k in set(m) - set(keys))
    if unknown:
        raise ArmFileError(f"{prefix}{unknown[0]}: unknown field (expected one of {', '.join(keys)})")


def _mapping(doc: Any, where: str) -> dict[str, Any]:
    if not isinstance(doc, dict):
        raise ArmFileError(f"{where}: expected a mapping, got {type(doc).__name__}")
    return doc


def _field(m: dict[str, Any], key: str, prefix: str) -> Any:
    if key not in m:
        raise ArmFileError(f"{prefix}{key}: missing field")
    return m[key]


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _vec3(doc: Any, where: str) -> Vec3:
    if not (isinstance(doc, list) and len(doc) == 3 and all(_is_number(x) for x in doc)):
        raise ArmFileError(f"{where}: expected 3 finite numbers, got {doc!r}")
    return (float(doc[0]), float(doc[1]), float(doc[2]))


def _dist(a: Vec3, b: Vec3) -> float:
    return math.dist(a, b)

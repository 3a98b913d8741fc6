"""Arm files: the shipped prototype, and rejection of malformed or impossible files
with a message that names the field (issue 2, point 3)."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

import cdra
from cdra_arm import arm_file
from cdra_arm.arm_file import ArmFileError
from host_testing import pose_text, run_cli

Doc = dict[str, Any]


def test_prototype_matches_fig_3_9() -> None:
    spec = arm_file.load()
    s, e, w = (spec.modules[n] for n in arm_file.MODULE_NAMES)
    assert (s.joint, e.joint, w.joint) == ("spherical", "revolute", "spherical")
    assert (len(s.base), len(e.base), len(w.base)) == (6, 2, 6)
    assert s.mount.translation == (0.0, 0.0, 72.0)  # p_os
    assert e.mount.translation == (0.0, 0.0, 300.0)  # p_se
    assert w.mount.translation == (0.0, 0.0, 200.0)  # p_ew
    assert spec.tool.translation == (0.0, 0.0, 75.0)  # p_wf
    # The thesis gives b_s in {O} and b_w relative to E: the file stores them
    # relative to the joint centres.
    assert s.base[0] == (0.0, 129.0, -72.0)
    assert w.base[0] == (39.0, 22.5, -50.0)
    # Joint limits of §4.5, in rad.
    assert s.upper[1] == pytest.approx(math.radians(140))
    assert (s.lower[2], s.upper[2]) == pytest.approx((-math.pi / 2, math.pi / 2))
    assert (e.lower[0], e.upper[0]) == pytest.approx((0.0, math.radians(140)))
    assert w.upper[1] == pytest.approx(math.radians(90))
    assert (w.lower[2], w.upper[2]) == pytest.approx((math.radians(-80), math.radians(80)))
    assert (s.lower[0], s.upper[0]) == (-math.pi, math.pi)  # phi free


def test_prototype_masses_weigh_about_1_kg_and_stand_up() -> None:
    """§5.2.5: the assembled arm weighs about 1 kg; it stands with gravity -z in {O}."""
    spec = arm_file.load()
    masses = [spec.modules[n].mass for n in arm_file.MODULE_NAMES]
    assert sum(m.kg for m in masses) == pytest.approx(1.0, abs=0.1)
    assert all(m.kg > 0.0 for m in masses)
    # Each centre of mass lies along its link, between the joint and the next joint (or the tool).
    reach = (300.0, 200.0, 75.0)  # p_se, p_ew, p_wf
    for m, length in zip(masses, reach, strict=True):
        assert m.com[:2] == (0.0, 0.0) and 0.0 < m.com[2] < length
    assert spec.gravity == (0.0, 0.0, -9.80665)


def test_mass_and_gravity_are_optional(prototype_doc: Doc) -> None:
    del prototype_doc["gravity"]
    del prototype_doc["modules"]["elbow"]["mass"]
    spec = arm_file.parse(prototype_doc)
    assert spec.gravity == arm_file.STANDARD_GRAVITY
    assert spec.modules["elbow"].mass == arm_file.LinkMass(0.0, (0.0, 0.0, 0.0))


def test_geometry_reaches_the_core(arm: cdra.Arm) -> None:
    g = arm.modules["shoulder"].geometry
    assert (g.joint, g.dof, g.cables) == ("spherical", 3, 6)
    np.testing.assert_array_equal(g.platform[:, 0], [42.4, 24.5, 51.0])
    rot, trans = arm.geometry.mount(1)
    np.testing.assert_array_equal(rot, np.eye(3))
    np.testing.assert_array_equal(trans, [0.0, 0.0, 300.0])


def _set(path: str, value: Any) -> Callable[[Doc], None]:
    """A mutation that sets doc[path] (dots and [i] indices) to value."""

    def apply(doc: Doc) -> None:
        *parents, last = _split(path)
        node: Any = doc
        for key in parents:
            node = node[key]
        node[last] = value

    return apply


def _delete(path: str) -> Callable[[Doc], None]:
    def apply(doc: Doc) -> None:
        *parents, last = _split(path)
        node: Any = doc
        for key in parents:
            node = node[key]
        del node[last]

    return apply


def _split(path: str) -> list[str | int]:
    out: list[str | int] = []
    for part in path.split("."):
        name, _, rest = part.partition("[")
        if name:
            out.append(name)
        if rest:
            out.append(int(rest.rstrip("]")))
    return out


def _cables(module: str, count: int) -> Callable[[Doc], None]:
    def apply(doc: Doc) -> None:
        cables = doc["modules"][module]["cables"]
        doc["modules"][module]["cables"] = (cables * 2)[:count]

    return apply


def _duplicate_cable(doc: Doc) -> None:
    c = doc["modules"]["wrist"]["cables"]
    c[3] = dict(c[0])


REJECTED: list[tuple[str, Callable[[Doc], None], str]] = [
    # fewer than n + 1 cables (and more than the core's capacity)
    ("shoulder with 3 cables", _cables("shoulder", 3), "modules.shoulder.cables: a 3-DOF module needs 4"),
    ("elbow with 1 cable", _cables("elbow", 1), "modules.elbow.cables: a 1-DOF module needs 2"),
    ("wrist with 9 cables", _cables("wrist", 9), "modules.wrist.cables: a 3-DOF module needs 4 to 8"),
    # coincident points
    ("zero-length cable", _set("modules.shoulder.cables[2].base", [-42.4, 24.5, 51]), "modules.shoulder.cables[2]"),
    ("platform at the joint", _set("modules.wrist.cables[1].platform", [0, 0, 0]), "modules.wrist.cables[1].platform"),
    ("two identical cables", _duplicate_cable, "modules.wrist.cables[3]: coincides with cables[0]"),
    # missing fields
    ("no format", _delete("format"), "format: missing field"),
    ("no tool", _delete("tool"), "tool: missing field"),
    ("no wrist", _delete("modules.wrist"), "modules.wrist: missing field"),
    ("no limits", _delete("modules.elbow.limits"), "modules.elbow.limits: missing field"),
    ("no theta limit", _delete("modules.shoulder.limits.theta"), "modules.shoulder.limits.theta: missing field"),
    ("no base point", _delete("modules.shoulder.cables[4].base"), "modules.shoulder.cables[4].base: missing field"),
    ("no translation", _delete("modules.elbow.mount.translation"), "modules.elbow.mount.translation: missing field"),
    ("no units", _delete("units"), "units: missing field"),
    # wrong types
    ("base is text", _set("modules.shoulder.cables[0].base", "0 129 -72"), "modules.shoulder.cables[0].base"),
    ("base has 2 numbers", _set("modules.wrist.cables[5].base", [1, 2]), "modules.wrist.cables[5].base"),
    ("bool coordinate", _set("modules.wrist.cables[5].platform", [True, 0, 50]), "modules.wrist.cables[5].platform"),
    ("NaN coordinate", _set("modules.elbow.cables[0].platform", [float("nan"), 0, 80]), "modules.elbow.cables[0]"),
    ("cables not a list", _set("modules.elbow.cables", {"a": 1}), "modules.elbow.cables: expected a list"),
    ("module not a mapping", _set("modules.elbow", [1, 2]), "modules.elbow: expected a mapping"),
    ("limit not a pair", _set("modules.wrist.limits.sigma", 80), "modules.wrist.limits.sigma"),
    ("limit reversed", _set("modules.wrist.limits.sigma", [80, -80]), "modules.wrist.limits.sigma: min"),
    ("tilt over 180", _set("modules.shoulder.limits.theta", [0, 190]), "modules.shoulder.limits.theta"),
    ("name not text", _set("name", 42), "name: expected a string"),
    ("angle unit", _set("units.angle", "grad"), "units.angle"),
    ("length unit", _set("units.length", "in"), "units.length"),
    ("format version", _set("format", "cdra-arm/9"), "format: expected"),
    # bad rotations
    (
        "mount not orthonormal",
        _set("modules.wrist.mount.rotation", [[1, 0, 0], [0, 1, 0.1], [0, 0, 1]]),
        "modules.wrist.mount.rotation: not a proper rotation",
    ),
    (
        "tool reflection",
        _set("tool.rotation", [[1, 0, 0], [0, 1, 0], [0, 0, -1]]),
        "tool.rotation: not a proper rotation",
    ),
    ("rotation shape", _set("tool.rotation", [[1, 0, 0], [0, 1, 0]]), "tool.rotation: expected 3 rows"),
    # impossible or unknown content
    ("elbow out of plane", _set("modules.elbow.cables[1].base", [19, 5, -82]), "modules.elbow.cables[1]: a revolute"),
    ("elbow spherical", _set("modules.elbow.joint", "spherical"), "modules.elbow.joint: the elbow must be revolute"),
    ("unknown module", _set("modules.knee", {}), "modules.knee: unknown module"),
    ("unknown top field", _set("colour", "red"), "colour: unknown field"),
    ("typo in a cable", _set("modules.wrist.cables[0].platfrom", [0, 0, 1]), "modules.wrist.cables[0].platfrom"),
    ("unknown limit", _set("modules.elbow.limits.theta", [0, 1]), "modules.elbow.limits.theta: unknown limit"),
    # mass properties
    ("negative mass", _set("modules.elbow.mass.kg", -1), "modules.elbow.mass.kg: expected a finite mass >= 0"),
    ("mass as text", _set("modules.elbow.mass.kg", "1 kg"), "modules.elbow.mass.kg: expected a finite mass"),
    ("no centre of mass", _delete("modules.wrist.mass.com"), "modules.wrist.mass.com: missing field"),
    ("typo in a mass", _set("modules.wrist.mass.kgs", 1), "modules.wrist.mass.kgs: unknown field"),
    ("gravity of 2", _set("gravity", [0, -9.8]), "gravity: expected 3 finite numbers"),
]


@pytest.mark.parametrize(("mutate", "expected"), [r[1:] for r in REJECTED], ids=[r[0] for r in REJECTED])
def test_rejects_with_the_field_named(prototype_doc: Doc, mutate: Callable[[Doc], None], expected: str) -> None:
    mutate(prototype_doc)
    with pytest.raises(ArmFileError) as info:
        arm_file.parse(prototype_doc)
    assert expected in str(info.value)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "arm.yaml"
    path.write_text(text)
    return path


def test_rejects_duplicate_keys(tmp_path: Path) -> None:
    text = arm_file.DEFAULT_ARM.read_text().replace("name: thesis", "format: cdra-arm/1\nname: thesis")
    with pytest.raises(ArmFileError, match=r"format: duplicate key at line \d+"):
        arm_file.load(_write(tmp_path, text))


def test_rejects_bad_yaml_and_missing_files(tmp_path: Path) -> None:
    with pytest.raises(ArmFileError, match=r"not valid YAML at line \d+"):
        arm_file.load(_write(tmp_path, "format: cdra-arm/1\nmodules: [\n"))
    with pytest.raises(ArmFileError, match="cannot read"):
        arm_file.load(tmp_path / "nope.yaml")
    with pytest.raises(ArmFileError, match=r"\(top level\): expected a mapping"):
        arm_file.load(_write(tmp_path, "- 1\n- 2\n"))


def test_message_names_the_file(tmp_path: Path, prototype_doc: Doc) -> None:
    del prototype_doc["modules"]["wrist"]["cables"][0]["platform"]
    path = _write(tmp_path, yaml.safe_dump(prototype_doc))
    with pytest.raises(ArmFileError) as info:
        arm_file.load(path)
    assert str(info.value) == f"arm file {path}: modules.wrist.cables[0].platform: missing field"


def test_cli_rejects_a_bad_arm_file_in_one_line(tmp_path: Path, prototype_doc: Doc) -> None:
    prototype_doc["modules"]["shoulder"]["cables"] = prototype_doc["modules"]["shoulder"]["cables"][:3]
    path = _write(tmp_path, yaml.safe_dump(prototype_doc))
    r = run_cli("closure", "--module", "elbow", "--angles", "0", "--arm", str(path), "--json")
    assert r.returncode == 2
    assert r.stdout == ""
    assert r.stderr.count("\n") == 1
    assert r.stderr.startswith("cdra: error: arm file ")
    assert "modules.shoulder.cables: a 3-DOF module needs 4 to 8 cables, got 3" in r.stderr


def test_a_user_arm_file_with_rotated_mounts_in_rad(tmp_path: Path, prototype_doc: Doc) -> None:
    """A different arm: rotated wrist mount and tool, angles in rad; IK -> FK closes."""
    c, s = math.cos(0.3), math.sin(0.3)
    prototype_doc["name"] = "rotated mounts"
    prototype_doc["units"]["angle"] = "rad"
    for name in ("shoulder", "elbow", "wrist"):
        limits = prototype_doc["modules"][name]["limits"]
        for key, pair in limits.items():
            limits[key] = [math.radians(x) for x in pair]
    prototype_doc["modules"]["wrist"]["mount"]["rotation"] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    prototype_doc["tool"] = {"translation": [10, 0, 75], "rotation": [[c, 0, s], [0, 1, 0], [-s, 0, c]]}
    path = _write(tmp_path, yaml.safe_dump(prototype_doc))
    arm = cdra.Arm.load(path)
    assert arm.name == "rotated mounts"
    assert arm.modules["wrist"].geometry.upper[1] == pytest.approx(math.pi / 2)
    pose = arm.tool_pose({"shoulder": [0.4, 0.5, 0.1], "elbow": [0.9], "wrist": [-0.2, 0.4, 0.3]})
    sol = arm.ik(pose)
    assert sol.feasible
    fk = arm.fk(sol.lengths)
    np.testing.assert_allclose(fk.pose, pose, atol=1e-9)
    r = run_cli("ik", "--arm", str(path), "--pose", pose_text(list(pose[:3].reshape(-1))), "--json")
    assert r.returncode == 0, r.stderr

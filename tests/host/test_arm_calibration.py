"""The arm's POE calibration from Python and `cdra calibrate solve --arm-poses` (thesis §6.4): the
thesis's simulation (§6.4.4, Table 6.1's preset errors), the CSV contract and its one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import cdra
from cdra import _core
from cdra.calibration.arm import (
    COLUMNS,
    ArmPosesError,
    arm_poses,
    matrix_quaternion,
    parse_arm_poses,
    quaternion_matrix,
    solve_arm_poses,
)
from cdra_arm.arm_file import DEFAULT_ARM, MODULE_NAMES
from host_testing import run_cli

# Table 6.1's preset errors (mm, rad): T_OBs, T_SBe, T_EBw, T_WF, each (v, omega).
TABLE_6_1_PRESET = np.array(
    [
        [-6.5597, 3.8277, 8.9030, 0.1207, 0.1538, -0.0910],
        [2.0158, 6.4144, 6.0300, -0.1290, 0.0207, -0.0010],
        [4.8284, 4.6296, 3.9088, 0.1285, -0.1471, 0.0130],
        [6.1681, 3.6960, 5.2650, 0.1712, -0.0511, -0.0579],
    ]
)
JSON_KEYS = {"mounts", "tool", "rank", "parameters", "unidentifiable", "rms_position_mm", "rms_rotation_rad"}


def _matrix(t: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = t
    return m


def _actual(arm: cdra.Arm, errors: np.ndarray) -> tuple[_core.ArmGeometry, list[np.ndarray]]:
    """The actual arm T^a = exp(t^) T (§6.4.4 step 3), and its four fixed transforms as 4x4."""
    g = arm.geometry
    fixed = [_matrix(g.mount(i)) for i in range(3)] + [_matrix(g.tool)]
    actual = [_core.exp_se3(e) @ t for e, t in zip(errors, fixed, strict=True)]
    geometry = _core.ArmGeometry(
        [g.module(i) for i in range(3)],
        [(t[:3, :3], t[:3, 3]) for t in actual[:3]],
        (actual[3][:3, :3], actual[3][:3, 3]),
    )
    return geometry, actual


def _rows(arm: cdra.Arm, errors: np.ndarray, m: int, seed: int, noise_mm: float = 0.0) -> list[list[float]]:
    """m poses within the joint limits: q1..q7, x, y, z, qw, qx, qy, qz."""
    rng = np.random.default_rng(seed)
    geometry, _ = _actual(arm, errors)
    rows = []
    for _ in range(m):
        joints = {n: rng.uniform(arm.modules[n].geometry.lower, arm.modules[n].geometry.upper) for n in MODULE_NAMES}
        joints["elbow"] = joints["elbow"][:1]
        r = [arm.modules[n].rotation(joints[n]) for n in MODULE_NAMES]
        t = _core.tool_pose(geometry, *r)
        p = t[:3, 3] + rng.normal(0.0, noise_mm, 3) if noise_mm else t[:3, 3]
        q = [x for n in MODULE_NAMES for x in joints[n]]
        rows.append([*q, *p, *matrix_quaternion(t[:3, :3])])
    return rows


def _csv(rows: list[list[float]], header: tuple[str, ...] = COLUMNS) -> str:
    return ",".join(header) + "\n" + "\n".join(",".join(repr(float(x)) for x in r) for r in rows) + "\n"


def test_quaternions_round_trip() -> None:
    rng = np.random.default_rng(1)
    for _ in range(50):
        r = _core.exp_so3(rng.normal(0.0, 1.5, 3))
        q = matrix_quaternion(r)
        assert abs(np.linalg.norm(q) - 1.0) < 1e-12
        assert np.allclose(quaternion_matrix(*q), r, atol=1e-12)


def test_noise_free_recovers_table_6_1(arm: cdra.Arm) -> None:
    rows = _rows(arm, TABLE_6_1_PRESET, 8, seed=2)
    verify = _rows(arm, TABLE_6_1_PRESET, 20, seed=3)
    report = solve_arm_poses(arm, rows, verify=verify)
    _, actual = _actual(arm, TABLE_6_1_PRESET)
    assert report.rank == 22
    assert report.held == ["wrist.y", "wrist.ry"]
    assert len(report.unidentifiable) == 2
    assert "elbow axis" in report.unidentifiable[0]
    assert report.rms_position_mm < 1e-8
    assert report.rms_position_mm_before > 10.0
    assert report.verify is not None
    assert report.verify["rms_position_mm"] < 1e-8
    # The identifiable transforms exactly; the middle two up to the elbow-axis screw.
    assert np.allclose(report.mounts["shoulder"], actual[0], atol=1e-8)
    assert np.allclose(report.tool, actual[3], atol=1e-8)
    assert np.allclose(report.errors["shoulder"], TABLE_6_1_PRESET[0], atol=1e-8)
    xi = _core.log_se3(np.linalg.inv(actual[1]) @ report.mounts["elbow"])
    assert np.abs(xi[[0, 2, 3, 5]]).max() < 1e-8


def test_noisy_poses_give_sigmas(arm: cdra.Arm) -> None:
    rows = _rows(arm, TABLE_6_1_PRESET, 30, seed=4, noise_mm=0.08)
    report = solve_arm_poses(arm, rows)
    assert report.sigma is not None
    assert report.sigma["wrist"][1] == 0.0 and report.sigma["wrist"][4] == 0.0
    assert 0.0 < report.sigma["shoulder"][0] < 0.2
    assert 0.05 < report.rms_position_mm < 0.2  # the noise, sqrt(3) x 0.08 mm less the fitted part


def test_json_has_the_contract_keys(arm: cdra.Arm) -> None:
    out = solve_arm_poses(arm, _rows(arm, TABLE_6_1_PRESET, 6, seed=5)).to_json()
    assert set(out) >= JSON_KEYS
    assert set(out["mounts"]) == {"shoulder", "elbow", "wrist"}
    assert np.asarray(out["mounts"]["elbow"]).shape == (4, 4)
    assert np.asarray(out["tool"]).shape == (4, 4)
    assert out["parameters"] == 24
    json.dumps(out, allow_nan=False)


def test_cli_solve_prints_the_contract(arm: cdra.Arm, tmp_path: Path) -> None:
    path = tmp_path / "poses.csv"
    path.write_text(_csv(_rows(arm, TABLE_6_1_PRESET, 6, seed=6)))
    r = run_cli("calibrate", "solve", "--arm-poses", str(path), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) >= JSON_KEYS
    assert out["rank"] == 22
    assert out["rms_position_mm"] < 1e-8
    text = run_cli("calibrate", "solve", "--arm-poses", str(path))
    assert text.returncode == 0, text.stderr
    assert "rank:           22 of 24" in text.stdout


def test_cli_takes_a_nominal_arm_file(tmp_path: Path) -> None:
    arm = cdra.Arm.load()
    path = tmp_path / "poses.csv"
    path.write_text(_csv(_rows(arm, TABLE_6_1_PRESET, 6, seed=7)))
    r = run_cli("calibrate", "solve", "--arm", str(DEFAULT_ARM), "--arm-poses", str(path), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["rank"] == 22
    bad = run_cli("calibrate", "solve", "--arm", str(tmp_path / "none.yaml"), "--arm-poses", str(path))
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda text: text.replace("qw,", "w,"), "missing column qw"),
        (lambda text: text.replace("0.", "x.", 1), "expected a number"),
        (lambda text: "\n".join(text.split("\n")[:4]) + "\n", "at least 4"),
        (lambda text: "", "empty"),
        (lambda text: text + "1,2,3\n", "values for 14 columns"),
    ],
)
def test_cli_bad_csv_is_one_line(tmp_path: Path, edit: object, message: str) -> None:
    arm = cdra.Arm.load()
    path = tmp_path / "poses.csv"
    path.write_text(edit(_csv(_rows(arm, TABLE_6_1_PRESET, 5, seed=8))))  # type: ignore[operator]
    r = run_cli("calibrate", "solve", "--arm-poses", str(path), "--json")
    assert r.returncode == 2
    assert r.stdout == ""
    assert r.stderr.startswith("cdra: error: ") and r.stderr.count("\n") == 1
    assert message in r.stderr


def test_non_unit_quaternion_is_rejected() -> None:
    row = [0.0] * 7 + [0.0, 0.0, 600.0] + [1.0, 0.1, 0.0, 0.0]
    with pytest.raises(ArmPosesError, match=r"line 2: .*not a unit quaternion"):
        parse_arm_poses(_csv([row] * 4), "poses.csv")
    with pytest.raises(ArmPosesError, match=r"pose 1: .*not a unit quaternion"):
        arm_poses([row] * 4)


def test_cli_missing_file_and_options(tmp_path: Path) -> None:
    r = run_cli("calibrate", "solve", "--arm-poses", str(tmp_path / "none.csv"))
    assert r.returncode == 2 and "cannot read" in r.stderr and r.stderr.count("\n") == 1
    r = run_cli("calibrate", "solve")
    assert r.returncode == 2 and "--arm-poses" in r.stderr and r.stderr.count("\n") == 1
    r = run_cli("calibrate", "solve", "--arm-poses", "x.csv", "--position-sigma", "-1")
    assert r.returncode == 2 and r.stderr.count("\n") == 1


def test_thesis_iteration_is_bound(arm: cdra.Arm) -> None:
    poses = arm_poses(_rows(arm, TABLE_6_1_PRESET, 5, seed=9))
    r = _core.arm_poe_thesis_calibrate(arm.geometry, poses.joints, list(poses.poses))
    assert r.rank == 22 and r.converged
    assert r.history[0][0] > 10.0 and r.history[-1][0] < 1e-8  # dp (6.61), mm
    assert np.allclose(np.asarray(r.errors)[:6], TABLE_6_1_PRESET[0], atol=1e-8)

"""Table 3.1 (thesis §3.4.1) through the CLI, and IK -> FK round trips."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import cdra
from host_testing import TABLE_3_1, pose_text, run_cli

TOLERANCE_MM = 0.15  # the table is rounded to 0.1 mm
POSES = list(TABLE_3_1)


def ik_json(*args: str) -> dict:
    r = run_cli("ik", *args, "--json")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def all_lengths(lengths: dict) -> np.ndarray:
    return np.concatenate([np.asarray(lengths[n], dtype=float) for n in cdra.MODULE_NAMES])


def table_theta_os2(arm: cdra.Arm, pose: list[float], table: np.ndarray) -> float:
    """The redundancy angle at which the IK's 14 lengths best match the table
    (max abs error): a 1-D search through the Python API, grid then refined."""

    def error(theta: float) -> float:
        return float(np.abs(all_lengths(arm.ik(pose, theta_os2=theta).lengths) - table).max())

    grid = np.linspace(0.0, 2 * np.pi, 360, endpoint=False)
    best = grid[int(np.argmin([error(t) for t in grid]))]
    step = grid[1] - grid[0]
    res = minimize_scalar(error, bounds=(best - step, best + step), method="bounded", options={"xatol": 1e-8})
    return float(res.x)


@pytest.mark.parametrize("name", POSES)
def test_table_pose_is_feasible_through_the_cli(name: str) -> None:
    out = ik_json("--pose", pose_text(TABLE_3_1[name][0]))
    assert out["feasible"] is True, out["reasons"]
    assert out["reasons"] == []


@pytest.mark.parametrize("name", POSES)
def test_table_lengths_at_the_matching_theta_os2(arm: cdra.Arm, name: str) -> None:
    pose, lengths = TABLE_3_1[name]
    table = np.array(lengths)
    theta = table_theta_os2(arm, pose, table)
    out = ik_json("--pose", pose_text(pose), "--theta-os2", repr(theta))
    assert out["theta_os2"] == pytest.approx(theta)
    assert out["feasible"] is True
    err = np.abs(all_lengths(out["lengths"]) - table)
    assert err.max() < TOLERANCE_MM, f"pose ({name}): errors {np.round(err, 3)} at theta_os2 = {theta}"


@pytest.mark.parametrize("name", POSES)
def test_optimised_manipulability_is_at_least_the_tables(arm: cdra.Arm, name: str) -> None:
    # Postures (ii) and (iii) of the table are below the maximum: docs/conventions.md, "Table 3.1".
    pose, lengths = TABLE_3_1[name]
    table_posture = arm.ik(pose, theta_os2=table_theta_os2(arm, pose, np.array(lengths)))
    ours = ik_json("--pose", pose_text(pose))
    assert ours["manipulability"] >= table_posture.manipulability * (1 - 1e-9)


@pytest.mark.parametrize("name", POSES)
def test_ik_fk_round_trip_through_the_cli(name: str) -> None:
    pose = TABLE_3_1[name][0]
    ik = ik_json("--pose", pose_text(pose))
    r = run_cli("fk", "--lengths", json.dumps(ik["lengths"]), "--json")
    assert r.returncode == 0, r.stderr
    fk = json.loads(r.stdout)
    expected = cdra.pose_matrix(pose)  # the re-orthonormalised input
    got = np.array(fk["pose"]).reshape(3, 4)
    np.testing.assert_allclose(got[:, 3], expected[:3, 3], atol=1e-9)  # mm
    np.testing.assert_allclose(got[:, :3], expected[:3, :3], atol=1e-12)
    assert fk["residual_mm"] < 1e-9
    for module in cdra.MODULE_NAMES:
        np.testing.assert_allclose(fk["joints"][module], ik["joints"][module], atol=1e-9)


def test_four_decimal_rotation_is_replaced_by_the_nearest_rotation() -> None:
    r4 = np.array(TABLE_3_1["iii"][0]).reshape(3, 4)[:, :3]
    r = cdra.nearest_rotation(r4)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-14)
    assert np.linalg.det(r) == pytest.approx(1.0)
    assert np.abs(r - r4).max() < 1e-4  # within the table's rounding

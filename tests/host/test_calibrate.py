"""`cdra calibrate solve --module M --lengths FILE.csv --json` (docs/calibration.md): the offline
self-calibration contract, on the thesis's simulation (§6.3.4: errors uniform within +-10 mm,
noise-free lengths) made here with the core's own kinematics."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from cdra import _core
from cdra.arm import Arm
from cdra.cli import main

KEYS = {
    "base_points",
    "platform_points",
    "length_offsets",
    "sigma",
    "rms_residual_mm",
    "iterations",
    "rank",
    "parameters",
}


def _truth(arm: Arm, name: str, seed: int) -> _core.ModuleGeometry:
    """The nominal module with +-10 mm on every base point and every physical platform point."""
    g = arm.module(name).geometry
    rng = np.random.default_rng(seed)
    base, platform = np.array(g.base), np.array(g.platform)
    planar = g.joint == "revolute"
    mask = np.array([1.0, 0.0 if planar else 1.0, 1.0])[:, None]
    base += rng.uniform(-10, 10, base.shape) * mask
    shifted: dict[tuple[float, ...], np.ndarray] = {}
    for i in range(platform.shape[1]):
        key = tuple(np.round(np.asarray(g.platform)[:, i], 6))
        shifted.setdefault(key, rng.uniform(-10, 10, 3) * mask[:, 0])
        platform[:, i] += shifted[key]
    return _core.ModuleGeometry(g.joint, base, platform, np.array(g.lower), np.array(g.upper))


def _reported(arm: Arm, name: str, truth: _core.ModuleGeometry, poses: int, seed: int) -> np.ndarray:
    """The home row, then what the nominal controller reports at random closed poses."""
    module = arm.module(name)
    home = module.lengths(np.zeros(module.dof))
    rng = np.random.default_rng(seed)
    rows = [home]
    while len(rows) <= poses:
        q = rng.uniform(np.array(truth.lower)[: module.dof], np.array(truth.upper)[: module.dof])
        r = _core.module_rotation(truth, q)
        if _core.tension_closure(_core.structure_matrix(truth, r)) != _core.ClosureVerdict.CLOSED:
            continue
        rows.append(home + _core.cable_lengths(truth, r) - _core.cable_lengths(truth, np.eye(3)))
    return np.array(rows)


def _write(path: Path, rows: np.ndarray) -> Path:
    header = ",".join(f"l{i + 1}" for i in range(rows.shape[1]))
    path.write_text(header + "\n" + "\n".join(",".join(repr(float(x)) for x in r) for r in rows) + "\n")
    return path


def _solve(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["calibrate", "solve", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_shoulder_is_recovered_in_the_gauge(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    arm = Arm.load()
    truth = _truth(arm, "shoulder", 1)
    path = _write(tmp_path / "lengths.csv", _reported(arm, "shoulder", truth, 15, 2))
    code, out, err = _solve(capsys, "--module", "shoulder", "--lengths", str(path), "--json")
    assert code == 0, err
    j = json.loads(out)
    assert j.keys() >= KEYS
    assert j["rank"] == 30 and j["parameters"] == 33  # the gauge: three rotations
    assert j["rms_residual_mm"] < 1e-9
    base, platform = _core.module_in_gauge(arm.module("shoulder").geometry, truth)
    assert np.abs(np.array(j["base_points"]) - np.array(base).T).max() < 1e-6
    assert np.abs(np.array(j["platform_points"]) - np.array(platform).T).max() < 1e-6
    nominal_home = arm.module("shoulder").lengths(np.zeros(3))
    true_home = _core.cable_lengths(truth, np.eye(3))
    assert np.abs(np.array(j["length_offsets"]) - (nominal_home - true_home)).max() < 1e-6
    assert j["first_row_is_home"] and j["poses"] == 16
    assert len(j["sigma"]["base_points"]) == 6


def test_the_table_names_the_rank(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    arm = Arm.load()
    path = _write(tmp_path / "l.csv", _reported(arm, "wrist", _truth(arm, "wrist", 3), 15, 4))
    code, out, _ = _solve(capsys, "--module", "wrist", "--lengths", str(path))
    assert code == 0
    assert "rank 30 of 33" in out and "converged" in out


@pytest.mark.parametrize(
    ("content", "argv", "message"),
    [
        ("l1,l2,l3\n1,2,3\n", ["--module", "elbow"], "the header must be l1,l2"),
        ("l1,l2\n150,abc\n", ["--module", "elbow"], "not a number"),
        ("l1,l2\n150,-3\n", ["--module", "elbow"], "must be positive"),
        ("l1,l2\n150,160\n", ["--module", "elbow"], "the fit needs at least"),
        ("l1,l2\n150,160\n", ["--module", "elbow", "--platform-distances", "a,b"], "expected numbers"),
    ],
)
def test_bad_input_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str, argv: list[str], message: str
) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(content)
    code, out, err = _solve(capsys, *argv, "--lengths", str(path))
    assert code == 2 and out == ""
    assert err.startswith("cdra: error: ") and message in err and err.count("\n") == 1


def test_without_the_files_it_says_what_to_give(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _solve(capsys, "--module", "shoulder")
    assert code == 2 and "--lengths" in err

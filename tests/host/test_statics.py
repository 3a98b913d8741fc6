"""The statics of a whole arm pose under gravity with a payload (cdra.statics, core gravity.h):
through the C++ extension, checked against hand-computed moments and A t = D (thesis 4.1)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import cdra
from cdra.statics import arm_statics, feasible_fraction, known_moments
from host_testing import run_cli

G = 9.80665


def test_shoulder_flat_by_hand(arm: cdra.Arm) -> None:
    # theta = 90 deg: the arm lies along +x of {O}; levers 170, 410, 550 mm and the tool at 575 mm.
    d = known_moments(arm, [0, math.pi / 2, 0, 0, 0, 0, 0], 1.0)
    np.testing.assert_allclose(d["shoulder"], [0, -(0.45 * 170 + 0.35 * 410 + 0.2 * 550 + 575) * G, 0], atol=1e-9)
    np.testing.assert_allclose(d["elbow"], [-(0.35 * 110 + 0.2 * 250 + 275) * G], atol=1e-9)
    np.testing.assert_allclose(d["wrist"], [0, -(0.2 * 50 + 75) * G, 0], atol=1e-9)


def test_tensions_balance_the_known_moment(arm: cdra.Arm) -> None:
    joints = {"shoulder": [0.5, 0.6, 0.1], "elbow": 0.8, "wrist": [0.2, 0.4, -0.1]}
    s = arm_statics(arm, joints, 1.0, t_max=250.0)
    assert s.feasible and s.within_limits
    for name, m in s.modules.items():
        assert m.report is not None and m.report.tensions is not None
        a = arm.module(name).structure_matrix(m.angles)
        np.testing.assert_allclose(a @ m.report.tensions, m.d_known, atol=1e-6)
        assert m.report.tensions.min() >= m.report.t_min - 1e-9
        assert m.report.tensions.max() <= 250.0 + 1e-9


def test_heavy_payload_held_out_flat_is_infeasible(arm: cdra.Arm) -> None:
    # 5 kg at 575 mm from the shoulder, held horizontally: about 30 N m, beyond six 250 N cables.
    s = arm_statics(arm, [0, math.pi / 2, 0, 0, 0, 0, 0], 5.0, t_max=250.0)
    assert not s.feasible
    assert not s.modules["shoulder"].feasible
    assert s.to_json()["modules"]["shoulder"]["tensions"] is None
    # Upright, the same payload stands on the joints.
    assert arm_statics(arm, [0, 0, 0, 0, 0, 0, 0], 5.0, t_max=250.0).feasible


@pytest.mark.parametrize(
    ("joints", "payload", "message"),
    [
        ([0, 0, 0], 1.0, "joints: expected 7 angles"),
        ([0, 0, 0, 0, 0, 0, float("nan")], 1.0, "joints: every angle must be finite"),
        ([0] * 7, -1.0, "payload: a mass cannot be negative"),
        ([0] * 7, float("inf"), "payload: expected a finite mass"),
        ({"shoulder": [0, 0, 0], "elbow": 0}, 1.0, "joints.wrist: missing"),
    ],
)
def test_rejects_bad_input(arm: cdra.Arm, joints: object, payload: float, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        arm_statics(arm, joints, payload)


def test_feasible_fraction_falls_with_the_payload(arm: cdra.Arm) -> None:
    # The seeded survey of tools/payload_feasibility.py, on fewer poses.
    fractions = [feasible_fraction(arm, kg, poses=200, seed=8, t_max=250.0) for kg in (0.0, 2.0, 5.0)]
    assert fractions[0] >= fractions[1] >= fractions[2]
    assert fractions[0] > fractions[2]


def test_cli_tensions_with_the_arm_pose_and_a_payload() -> None:
    args = ("tensions", "--module", "elbow", "--arm-angles", "0,1.0,0,0.5,0,0,0", "--payload", "1")
    r = run_cli(*args, "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert list(doc)[:7] == ["tensions", "feasible", "position_cables", "conditioning", "moment", "t_min", "t_max"]
    arm = cdra.Arm.load()
    d = known_moments(arm, [0, 1.0, 0, 0.5, 0, 0, 0], 1.0)["elbow"]
    assert doc["d_known"] == pytest.approx(list(d)) and doc["moment"] == pytest.approx(list(d))
    assert doc["payload_kg"] == 1.0 and doc["feasible"]
    # An extra moment adds to the known one.
    extra = json.loads(run_cli(*args, "--moment", "500", "--json").stdout)
    assert extra["moment"][0] == pytest.approx(d[0] + 500.0)
    text = run_cli(*args).stdout
    assert "known moment:" in text and "payload 1 kg" in text


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--angles", "0.5", "--payload", "1"), "a payload needs the whole arm's pose"),
        (("--arm-angles", "0,1,0"), "joints: expected 7 angles"),
        (("--arm-angles", "0,0,0,0,0,0,0", "--angles", "0.5"), "give --angles or --arm-angles, not both"),
        (("--arm-angles", "0,0,0,0,0,0,0", "--payload", "-2"), "payload: a mass cannot be negative"),
    ],
)
def test_cli_tensions_rejects_bad_gravity_input(args: tuple[str, ...], message: str) -> None:
    r = run_cli("tensions", "--module", "elbow", *args)
    assert r.returncode == 2 and message in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr


@pytest.mark.parametrize(
    ("kg", "message"), [("-1", "expected a mass of 0 kg or more"), ("heavy", "expected a mass in kg")]
)
def test_cli_payload_rejects_a_bad_mass_in_one_line(kg: str, message: str) -> None:
    r = run_cli("payload", kg)
    assert r.returncode == 2 and message in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr

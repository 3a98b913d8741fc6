"""One motion scenario through the CLI: `cdra move` takes a module to joint angles, what the
firmware reports matches the sim's true plant and the host's kinematics; the same from Python
(`cdra.bus.move_node`); `cdra monitor --log` records the bus in a file python-can reads back
(candump .log, .asc, .blf)."""

from __future__ import annotations

import itertools
import time
from pathlib import Path

import can
import numpy as np
import pytest
from hil_support import IN_VM, STATS, Host, Sims, cdra_cli

import cdra
import cdra.bus
from cdra.bus.drive import DriveState
from cdra.bus.errors import ParameterError
from cdra.bus.motion import MoveResult

MOVES = {2: ("elbow", [0.3]), 1: ("shoulder", [0.2, 0.3, 0.1])}


@pytest.mark.parametrize("node_id", sorted(MOVES))
def test_move_reaches_the_target(clean: Host, sims: Sims, node_id: int) -> None:
    h, t = clean, clean.transport
    module, target = MOVES[node_id]
    # Power on first: the firmware takes the encoders' counts at power-on as the home pose, and
    # an unpowered plant drifts from it (its cables hang slack), so the scenario starts there.
    sims.power_cycle(node_id, h.arm)
    h.dirty.add(node_id)
    angles = ",".join(repr(x) for x in target)
    args = ["move", "--module", module, "--angles", angles, "--tolerance", "0.01"]
    args += ["--sync-period", repr(t.wall(0.004)), "--timeout", repr(t.wall(5.0)), *t.bus_args, "--json"]
    r = cdra_cli(*args)
    out = r.json()
    assert out["state"] == "operation enabled"
    assert np.allclose(out["joints"], target, atol=0.01), out

    # The module holds while a host (this session) keeps its heartbeat: compare with the plant.
    # The move's own report is from the instant it came within the tolerance, still moving, so it
    # is checked loosely; the module's pose and lengths read by SDO at rest (0.5 s later, between
    # two state-file passes) are checked tightly.
    first = sims.truth(node_id)
    sims.truth_after(node_id, first["time_s"] + 0.5)
    node = h.node(node_id)
    m = cdra.Arm.load().module(module)
    cables = m.cables
    at_rest = np.array([node.get(f"Joint angle.Joint angle {i + 1}") for i in range(len(target))])
    reported = np.array([node.get(f"Cable length.Cable length {i + 1}") for i in range(cables)])
    truth = sims.truth_after(node_id, sims.truth(node_id)["time_s"] + 0.01)
    true = np.array(truth["joints_rad"])[: len(target)]
    ik = m.lengths(true)
    true_lengths = np.array(truth["lengths_mm"])
    at_end = np.array(first["joints_rad"])[: len(target)]
    STATS.add(
        f"{t.name}: move {module} to {target}: at the end of the move reported joints "
        f"{np.round(out['joints'], 4).tolist()}, true {at_end.round(4).tolist()}; "
        f"at rest (t={truth['time_s']:.2f} s) reported {at_rest.round(4).tolist()}, true {true.round(4).tolist()}; "
        f"reported cable lengths - IK at the true pose: max {np.abs(reported - ik).max():.3f} mm; true lengths - IK: "
        f"{np.abs(true_lengths - ik).max():.3f} mm; tensions {np.round(out['tensions'][:cables], 1).tolist()} N"
    )
    assert np.abs(np.array(out["joints"]) - true).max() < 0.02
    assert np.abs(true - np.array(target)).max() < 0.02
    assert np.abs(true_lengths - ik).max() < 0.05  # the plant is the nominal arm
    # The encoders' lengths with the cables' stretch under tension (thesis 4.11, 0x2030 sub 6) are
    # the true paths, to the 0.01 mm the object reports.
    assert np.abs(reported - ik).max() < 0.05, (reported, ik)
    assert np.abs(at_rest - true).max() < 0.002, (at_rest, true)
    assert all(x > 0 for x in out["tensions"][:cables])


def test_move_node_from_python(clean: Host, sims: Sims) -> None:
    """The library call `cdra move` wraps: a MoveResult, progress reports, bad targets refused."""
    h, t = clean, clean.transport
    sims.power_cycle(2, h.arm)
    h.dirty.add(2)
    elbow = h.node(2)
    seen: list[tuple[float, float]] = []
    result = cdra.bus.move_node(
        h.arm,
        elbow,
        [0.5],
        tolerance=0.01,
        timeout=t.wall(5.0),
        sync_period=t.wall(0.004),
        on_progress=lambda ramp, error: seen.append((ramp, error)),
    )
    assert isinstance(result, MoveResult) and result.node == 2
    assert result.state == DriveState.OPERATION_ENABLED
    assert result.max_error <= 0.01 and abs(result.joints[0] - 0.5) <= 0.01, result
    assert len(result.lengths) == len(result.tensions) == 6 and all(x > 0 for x in result.tensions[:2])
    assert seen and seen[-1][0] == 1.0 and seen[-1][1] <= 0.01
    assert all(a <= b for (a, _), (b, _) in itertools.pairwise(seen)), "the ramp only goes forward"
    truth = sims.truth_after(2, sims.truth(2)["time_s"] + 0.15)
    assert abs(truth["joints_rad"][0] - 0.5) < 0.02, truth
    assert result.to_json()["state"] == "operation enabled"
    with pytest.raises(ParameterError, match="outside"):
        cdra.bus.move_node(h.arm, elbow, [3.0])
    with pytest.raises(ParameterError, match="has 1 joint angle"):
        cdra.bus.move_node(h.arm, elbow, [0.1, 0.2])
    STATS.add(f"{t.name}: move_node elbow to 0.5 rad: {result.joints[0]:.4f} rad in {result.time_s:.2f} s")


@pytest.mark.plant
def test_re_enabling_after_an_unpowered_spell_takes_the_slack_up(clean: Host, sims: Sims) -> None:
    """Disabled, the sim's drums turn freely and the cables go slack; enabled again, the firmware
    takes the slack up before position control (firmware/app take_up.h) instead of faulting."""
    h, t = clean, clean.transport
    node_id = 1  # the shoulder, six cables
    node = h.node(node_id)
    h.dirty.add(node_id)
    node.enable()
    time.sleep(t.wall(0.5))
    node.disable()
    spell = sims.truth_after(node_id, sims.truth(node_id)["time_s"] + 3.0)
    slack = max(f - g for f, g in zip(spell["free_lengths_mm"], spell["lengths_mm"], strict=True))
    assert slack > 0.5, f"the cables should hang slack after 3 s unpowered (slack {slack:.2f} mm)"
    node.enable()
    taut = sims.truth_after(node_id, sims.truth(node_id)["time_s"] + 1.0)
    assert node.drive_state() == DriveState.OPERATION_ENABLED, node.fault_text()
    assert node.error_code() == 0
    assert node.statusword() & 0x0400, "target reached: taken up, holding"
    assert min(taut["tensions_n"]) > 4.5, taut["tensions_n"]
    STATS.add(
        f"{t.name}: re-enable after 3 s unpowered: slack up to {slack:.1f} mm, then tensions "
        f"{np.round(taut['tensions_n'], 1).tolist()} N, no fault"
    )


@pytest.mark.parametrize("suffix", [".log", ".asc", ".blf"])
def test_monitor_records_a_replayable_log(clean: Host, tmp_path: Path, suffix: str) -> None:
    t = clean.transport
    log = tmp_path / f"bus{suffix}"
    duration = t.wall(0.5)
    args = ["monitor", "--start", "--duration", repr(duration), "--interval", repr(duration / 2), "--log", str(log)]
    args += ["--sync-period", repr(t.wall(0.004)), *t.bus_args, "--json"]
    summary = cdra_cli(*args).json()
    rates = summary["rates_hz"]
    sync_hz = rates.get("0x080", 0.0)
    # In the VM the monitor's Python threads share two slow vCPUs with the sims: its SYNC comes
    # irregularly (seen: 12.7 Hz of 25) and its log starts and stops late (3.6 s of a 5 s run), so
    # there the rates and the span are not checked, only what the log holds. test_pdo_rates
    # checks the TPDOs against the SYNCs actually sent.
    assert sync_hz > 0
    if not IN_VM:
        assert sync_hz / t.clock_scale == pytest.approx(250, rel=0.1)
        for n in (1, 2, 3):  # the TPDOs follow the SYNCs: types 1 and 2
            assert rates[f"0x{0x180 + n:03X}"] == pytest.approx(sync_hz, rel=0.1)
            assert rates[f"0x{0x280 + n:03X}"] == pytest.approx(sync_hz / 2, rel=0.1)
    frames = list(can.LogReader(str(log)))
    ids = {m.arbitration_id for m in frames}
    assert {0x080, 0x181, 0x282, 0x483, 0x701, 0x77F} <= ids, sorted(hex(i) for i in ids)
    stamps = [m.timestamp for m in frames]
    if not IN_VM:
        assert stamps[-1] - stamps[0] >= duration * 0.9
    tpdo1 = [m for m in frames if m.arbitration_id == 0x182]
    assert tpdo1 and all(len(m.data) == 8 for m in tpdo1)
    if not IN_VM:
        assert len(tpdo1) == pytest.approx(summary["rates_hz"]["0x182"] * summary["duration_s"], rel=0.1, abs=3)

"""Safety against the real firmware in the sims (issue 8, items 7 and 8; docs/safety.md):

- a lost cable (cdra-sim --cut-cable, --cut-at): the shoulder (6 cables, n = 3) is still
  tension-closed at home without cable 1 and holds on the other five, degraded (EMCY 0xFF10,
  0x2208); the elbow (2 cables, its minimum) is not, and quick-stops holding the other (EMCY
  0xFF11), drives on; the wrist is closed without it at a spread its loops cannot hold, and
  quick-stops limp but taut (EMCY 0xFF11);
- a collision (cdra-sim --bump-at, --bump-nm, --bump-ms): the external moment estimated from the
  measured tensions, D_expected - A t (thesis 4.1), is reported (0x2209, EMCY 0xFF12) near the
  moment applied, and the module quick-stops or yields (0x20A1 sub 2);
- the e-stop input (SIGUSR1): a quick stop that holds the cables, EMCY 0xFF06, not drives off;
- a setpoint within the joint limits where the wrist is not tension-closed (thesis 4.3.3):
  refused (EMCY 0xFF05, item 0, value NaN), nothing moves.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pytest
from hil_support import STATS, Host, Sims

import cdra.bus
from cdra.bus.drive import DriveState
from cdra.bus.network import Emcy
from cdra.bus.node import ModuleNode

SHOULDER, ELBOW, WRIST = 1, 2, 3
EVENT_AT_S = 3.0  # virtual s after the sim's start: past boot-up, enable and take-up
T_MIN, T_MAX = 5.0, 200.0  # 0x2060 sub 1, 2
CABLE_LOST, CABLE_LOST_NO_CLOSURE, COLLISION, ESTOP, REJECTED = 0xFF10, 0xFF11, 0xFF12, 0xFF06, 0xFF05
# A pose of the wrist inside its limits (theta <= 90 deg) without tension closure: `cdra closure
# --module wrist --angles 0.524,1.122,0` says "a supporting hyperplane exists".
UNCLOSED_WRIST = (0.524, 1.122, 0.0)


def rotation(q: Sequence[float]) -> np.ndarray:
    """R = Rz(phi) Ry(theta) Rz(sigma - phi) (thesis 3.3.1), or Ry(alpha) for the elbow."""

    def rz(a: float) -> np.ndarray:
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    def ry(a: float) -> np.ndarray:
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])

    if len(q) == 1:
        return ry(q[0])
    return rz(q[0]) @ ry(q[1]) @ rz(q[2] - q[0])


def turned(a: dict, b: dict) -> float:
    """The angle (rad) between the true platform orientations of two state-file samples."""
    r = rotation(a["joints_rad"]).T @ rotation(b["joints_rad"])
    return math.acos(max(-1.0, min(1.0, (np.trace(r) - 1.0) / 2.0)))


def start_with(h: Host, sims: Sims, node: int, test_args: Sequence[str]) -> None:
    """The module's sim restarted with the test options, then started and enabled before the event."""
    h.dirty.add(node)
    sims.power_cycle(node, h.arm, list(test_args))
    n = h.node(node)
    n.nmt("start")


def enable_before_event(h: Host, sims: Sims, node: int) -> dict:
    n = h.node(node)
    n.enable()
    enabled_at = sims.truth(node)["time_s"]
    assert enabled_at < EVENT_AT_S - 1.0, f"enabled at {enabled_at:.2f} s: too late for the event"
    return sims.truth_after(node, EVENT_AT_S - 0.2)


def restore(h: Host, sims: Sims, node: int) -> None:
    sims.power_cycle(node, h.arm)  # without the test options, for the tests after this one
    h.dirty.discard(node)


@dataclass
class Cut:
    node: ModuleNode
    since: float  # monotonic, before the enable
    before: dict  # the true state just before the cut
    emcy: Emcy  # the first EMCY of `code`, item 1


@contextlib.contextmanager
def cable_1_cut(h: Host, sims: Sims, node_id: int, code: int) -> Iterator[Cut]:
    """The module's sim restarted to cut cable 1 at EVENT_AT_S, enabled before it; the EMCY `code`
    for cable 1 awaited; the sim restored without the cut afterwards."""
    t = h.transport
    start_with(h, sims, node_id, ["--cut-cable", "1", "--cut-at", repr(EVENT_AT_S)])
    try:
        node = h.node(node_id)
        since = time.monotonic()
        before = enable_before_event(h, sims, node_id)
        emcy = h.arm.emcy.wait(node_id, code, t.wall(EVENT_AT_S) + 2.0, since)
        assert emcy is not None, f"no EMCY 0x{code:04X} on losing cable 1"
        assert emcy.item == 1, emcy
        yield Cut(node, since, before, emcy)
    finally:
        restore(h, sims, node_id)


@pytest.mark.plant
def test_the_shoulder_holds_on_five_cables_when_one_is_cut(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    with cable_1_cut(h, sims, SHOULDER, CABLE_LOST) as cut:
        node, before, emcy = cut.node, cut.before, cut.emcy
        assert isinstance(emcy.value, float) and emcy.value > 1.0, emcy
        samples = [sims.truth_after(SHOULDER, EVENT_AT_S + 0.1 * k) for k in range(1, 11)]
        assert node.drive_state() == DriveState.OPERATION_ENABLED, node.fault_text()
        assert node.get_raw((0x2208, 0)) == 1
        assert node.error_code() == 0
        worst = max(turned(before, s) for s in samples)
        last = turned(before, samples[-1])
        assert worst < 0.05, f"the shoulder turned {worst:.4f} rad on losing cable 1"
        assert last < 0.005, f"the shoulder rests {last:.4f} rad from where it was"
        remaining = [x for s in samples for x in s["tensions_n"][1:]]
        assert min(remaining) > 0.8 * T_MIN and max(remaining) < 1.1 * T_MAX, (min(remaining), max(remaining))
        assert samples[-1]["torques_nm"][0] == 0.0, "the lost cable is unpowered"
        STATS.add(
            f"{t.name}: shoulder cable 1 cut: EMCY 0xFF10 (wound in {emcy.value:.2f} mm); degraded hold, "
            f"the pose moved {worst * 1e3:.1f} mrad at most (0.1 s samples), "
            f"{last * 1e3:.2f} mrad at rest; remaining tensions {min(remaining):.1f}-{max(remaining):.1f} N"
        )


@pytest.mark.plant
def test_the_elbow_quick_stops_holding_its_other_cable(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    with cable_1_cut(h, sims, ELBOW, CABLE_LOST_NO_CLOSURE) as cut:
        node = cut.node
        assert node._wait_state({DriveState.QUICK_STOP_ACTIVE}, t.state_timeout) == DriveState.QUICK_STOP_ACTIVE
        assert node.error_code() == CABLE_LOST_NO_CLOSURE
        assert node.get_raw((0x2208, 0)) == 1
        after = sims.truth_after(ELBOW, EVENT_AT_S + 0.15)
        assert after["torques_nm"][0] == 0.0 and after["torques_nm"][1] > 0.0, after
        STATS.add(
            f"{t.name}: elbow cable 1 cut: EMCY 0xFF11, quick stop with cable 2 held "
            f"({after['tensions_n'][1]:.1f} N, torque {after['torques_nm'][1]:.4f} N m at +0.15 s)"
        )


@pytest.mark.plant
def test_the_wrist_without_a_cable_goes_limp_but_taut(clean: Host, sims: Sims) -> None:
    """Closed at home without cable 1 only at a 27 : 1 spread the loops cannot hold: quick stop,
    the remaining cables on their tension loops at the lower level (0x2070 sub 1); the wrist
    swings to its stop and rests there taut, drives on, no fault (docs/safety.md)."""
    h, t = clean, clean.transport
    with cable_1_cut(h, sims, WRIST, CABLE_LOST_NO_CLOSURE) as cut:
        node = cut.node
        assert node._wait_state({DriveState.QUICK_STOP_ACTIVE}, t.state_timeout) == DriveState.QUICK_STOP_ACTIVE
        rest = sims.truth_after(WRIST, EVENT_AT_S + 2.0)
        assert node.drive_state() == DriveState.QUICK_STOP_ACTIVE, node.fault_text()
        assert node.error_code() == CABLE_LOST_NO_CLOSURE
        assert node.get_raw((0x2208, 0)) == 1
        faults = [e for e in h.arm.emcy.since(cut.since, WRIST) if 0 < e.code < 0xFF00]
        assert not faults, faults
        level = node.get((0x2070, 1))
        remaining = rest["tensions_n"][1:6]
        assert all(abs(x - level) < 5.0 for x in remaining), (remaining, level)
        assert rest["torques_nm"][0] == 0.0, "the lost cable is unpowered"
        STATS.add(
            f"{t.name}: wrist cable 1 cut: EMCY 0xFF11, quick stop, limp: rests "
            f"{turned(cut.before, rest):.2f} rad from home (theta {rest['joints_rad'][1]:.2f} rad), remaining "
            f"tensions {min(remaining):.1f}-{max(remaining):.1f} N (level {level:.1f})"
        )


def bump(h: Host, sims: Sims, nm: float, ms: float, reaction: int) -> tuple[dict, object]:
    """The shoulder bumped by `nm` N m about x for `ms` at EVENT_AT_S, with 0x20A1 sub 2 = reaction."""
    t = h.transport
    args = ["--bump-at", repr(EVENT_AT_S), "--bump-nm", f"{nm},0,0", "--bump-ms", repr(ms)]
    start_with(h, sims, SHOULDER, args)
    node = h.node(SHOULDER)
    node.set_raw((0x20A1, 2), reaction)  # a configuration object: with the drives off
    since = time.monotonic()
    before = enable_before_event(h, sims, SHOULDER)
    emcy = h.arm.emcy.wait(SHOULDER, COLLISION, t.wall(EVENT_AT_S) + 2.0, since)
    assert emcy is not None, "no EMCY 0xFF12 (collision)"
    assert node._wait_state({DriveState.QUICK_STOP_ACTIVE}, t.state_timeout) == DriveState.QUICK_STOP_ACTIVE
    assert node.error_code() == COLLISION
    return before, emcy


@pytest.mark.plant
def test_a_collision_quick_stops_the_shoulder_and_reports_the_moment(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    try:
        before, emcy = bump(h, sims, 3.0, 1000.0, 2)
        node = h.node(SHOULDER)
        threshold = node.get((0x20A1, 1))
        assert isinstance(emcy.value, float) and emcy.value > threshold, emcy
        sims.truth_after(SHOULDER, EVENT_AT_S + 0.6)  # held again, the bump still on (1 s)
        estimate = [node.get((0x2209, k)) for k in (1, 2, 3)]  # N mm
        assert abs(estimate[0] - 3000.0) < 300.0 and abs(estimate[1]) < 300.0 and abs(estimate[2]) < 300.0, estimate
        # Held against the push by the loops' stiffness, and back where it was once it ends.
        pushed = turned(before, sims.truth_after(SHOULDER, EVENT_AT_S + 0.8))
        back = turned(before, sims.truth_after(SHOULDER, EVENT_AT_S + 1.8))
        assert pushed < 0.15 and back < 0.01, (pushed, back)
        assert node.drive_state() == DriveState.QUICK_STOP_ACTIVE
        STATS.add(
            f"{t.name}: shoulder bumped 3 N m about x: EMCY 0xFF12 ({emcy.value:.0f} N mm > {threshold:.0f}), "
            f"quick stop; 0x2209 = ({estimate[0]:.0f}, {estimate[1]:.0f}, {estimate[2]:.0f}) N mm; "
            f"deflected {pushed * 1e3:.0f} mrad under the push, {back * 1e3:.1f} mrad after it"
        )
    finally:
        restore(h, sims, SHOULDER)


@pytest.mark.plant
def test_a_collision_with_yield_lets_the_shoulder_give_way(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    try:
        before, _ = bump(h, sims, 3.0, 300.0, 1)
        pushed = turned(before, sims.truth_after(SHOULDER, EVENT_AT_S + 0.4))
        after = sims.truth_after(SHOULDER, EVENT_AT_S + 1.5)  # the bump ended at +0.3 s
        rest = turned(before, after)
        assert pushed > 0.05, f"the shoulder gave way only {pushed:.3f} rad"
        assert abs(rest - pushed) < 0.5 * pushed, (pushed, rest)
        assert min(after["tensions_n"]) > 0.8 * T_MIN, after["tensions_n"]
        STATS.add(
            f"{t.name}: shoulder bumped 3 N m with yield: gave way {pushed:.3f} rad, "
            f"rests at {rest:.3f} rad, every cable taut"
        )
    finally:
        restore(h, sims, SHOULDER)


def test_the_estop_quick_stops_holding_the_cables(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    h.dirty.add(ELBOW)
    node = h.node(ELBOW)
    node.nmt("start")
    since = time.monotonic()
    node.enable()
    before = sims.truth_after(ELBOW, sims.truth(ELBOW)["time_s"] + 0.3)
    os.kill(sims.pid(ELBOW), signal.SIGUSR1)
    try:
        emcy = h.arm.emcy.wait(ELBOW, ESTOP, 2.0, since)
        assert emcy is not None, "no EMCY 0xFF06 (e-stop)"
        assert node._wait_state({DriveState.QUICK_STOP_ACTIVE}, t.state_timeout) == DriveState.QUICK_STOP_ACTIVE
        assert node.error_code() == ESTOP
        held = sims.truth_after(ELBOW, before["time_s"] + 1.0)
        assert min(held["tensions_n"]) > 0.8 * T_MIN, held["tensions_n"]
        assert all(x > 0.0 for x in held["torques_nm"]), "the drives hold the cables"
        moved = turned(before, held)
        assert moved < 0.005, f"the elbow moved {moved:.4f} rad in the e-stop"
        # Pressed, no enable; released, enable resumes from the hold.
        node._controlword(0x0F)
        time.sleep(t.wall(0.1))
        assert node.drive_state() == DriveState.QUICK_STOP_ACTIVE
    finally:
        os.kill(sims.pid(ELBOW), signal.SIGUSR2)
    time.sleep(t.wall(0.05))
    node.enable()
    assert node.drive_state() == DriveState.OPERATION_ENABLED
    STATS.add(
        f"{t.name}: elbow e-stop: EMCY 0xFF06, quick stop, tensions {min(held['tensions_n']):.1f}-"
        f"{max(held['tensions_n']):.1f} N held, moved {moved * 1e3:.2f} mrad; enable after release resumes"
    )


def test_a_move_cut_short_by_the_estop_says_so(clean: Host, sims: Sims) -> None:
    """`move_node` (what `cdra move` runs) stops at a quick stop and names its EMCY, instead of
    waiting out its timeout for a module that holds where it stopped."""
    h, t = clean, clean.transport
    h.dirty.add(ELBOW)
    node = h.node(ELBOW)
    failure: list[BaseException] = []

    def move() -> None:
        try:
            cdra.bus.move_node(h.arm, node, [1.0], speed=0.2, timeout=t.wall(5.0))
        except cdra.bus.RuntimeFault as e:
            failure.append(e)

    mover = threading.Thread(target=move)
    mover.start()
    try:
        assert node.wait_telemetry(t.wall(5.0)) is not None
        time.sleep(t.wall(1.0))
        os.kill(sims.pid(ELBOW), signal.SIGUSR1)
        mover.join(t.wall(5.0) + 5.0)
    finally:
        os.kill(sims.pid(ELBOW), signal.SIGUSR2)
        mover.join()
    assert failure, "the move did not stop at the e-stop"
    text = str(failure[0])
    assert "quick stop during the move: 0xFF06" in text, text
    STATS.add(f"{t.name}: a move cut short by the e-stop: {text}")


def test_a_setpoint_without_tension_closure_is_refused(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    h.dirty.add(WRIST)
    node = h.node(WRIST)
    node.nmt("start")
    node.enable()
    time.sleep(t.wall(0.5))
    before = sims.truth(WRIST)
    sent = time.monotonic()
    # phi and sigma first (at theta = 0 the same, home, pose), theta last: the refused target.
    for k in (1, 3, 2):
        node.set((0x2100, k), UNCLOSED_WRIST[k - 1])  # within the limits (theta <= 1.571 rad)
    emcy = h.arm.emcy.wait(WRIST, REJECTED, t.wall(0.5) + 1.0, sent)
    assert emcy is not None, "no EMCY 0xFF05 (setpoint rejected)"
    assert emcy.item == 0 and isinstance(emcy.value, float) and math.isnan(emcy.value), emcy
    after = sims.truth_after(WRIST, before["time_s"] + 1.0)
    moved = turned(before, after)
    assert moved < 0.005, f"the wrist moved {moved:.4f} rad on a refused setpoint"
    assert node.drive_state() == DriveState.OPERATION_ENABLED, node.fault_text()
    STATS.add(
        f"{t.name}: wrist setpoint {UNCLOSED_WRIST} (within the limits, no tension closure): "
        f"EMCY 0xFF05 item 0 value NaN; the plant moved {moved * 1e3:.2f} mrad"
    )

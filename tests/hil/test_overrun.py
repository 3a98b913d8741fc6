"""A control step that misses its deadlines is a fault (issue 8): the elbow's sim stalls its firmware
for 50 ms of virtual time (cdra-sim --stall-at, --stall-ms) while the drives are on, and the module
sends EMCY 0x6100 loop_overrun, faults with its motors off as every fault does, and a fault reset
clears it (the overrun budget, 0x2080, is docs/control.md's)."""

from __future__ import annotations

import time

from hil_support import STATS, Host, Sims

from cdra.bus.drive import DriveState

ELBOW = 2
STALL_AT_S = 2.5  # virtual s after the sim's start: past boot-up, enable and take-up
STALL_MS = 50.0
LOOP_OVERRUN = 0x6100


def test_a_stalled_control_step_faults_the_module(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    h.dirty.add(ELBOW)
    sims.power_cycle(ELBOW, h.arm, ["--stall-at", repr(STALL_AT_S), "--stall-ms", repr(STALL_MS)])
    try:
        node = h.node(ELBOW)
        limit = node.get_raw(node.od["Control timing"]["Overrun limit"])
        assert limit < STALL_MS, "the stall must exceed the overrun budget"
        since = time.monotonic()
        node.nmt("start")
        node.enable()
        assert node.drive_state() == DriveState.OPERATION_ENABLED
        enabled_at = sims.truth(ELBOW)["time_s"]
        assert enabled_at < STALL_AT_S - 0.5, f"enabled at {enabled_at:.2f} s: too late for the stall"
        before = sims.truth_after(ELBOW, enabled_at + 0.3)  # the drives took up the tension
        assert any(abs(x) > 0 for x in before["torques_nm"]), "the drives should be powered when enabled"

        emcy = h.arm.emcy.wait(ELBOW, LOOP_OVERRUN, t.wall(STALL_AT_S) + 2.0, since)
        assert emcy is not None, "no EMCY 0x6100 (loop overrun)"
        assert emcy.name == "loop_overrun" and emcy.register & 0x01, emcy
        # The periods missed: the stall's, within a step either way.
        assert isinstance(emcy.value, float) and abs(emcy.value - STALL_MS) <= 1.5, emcy
        # Fault reaction active (13) for the step that latched it, then fault (14).
        assert node._wait_state({DriveState.FAULT}, t.state_timeout) == DriveState.FAULT
        assert node.error_code() == LOOP_OVERRUN
        stalled_until = STALL_AT_S + STALL_MS * 1e-3
        after = sims.truth_after(ELBOW, stalled_until + 0.15)  # the state file's 0.1 s, and a step
        assert all(x == 0 for x in after["torques_nm"]), after
        STATS.add(
            f"{t.name}: a {STALL_MS:.0f} ms stall of the control step -> EMCY 0x6100, "
            f"{emcy.value:.0f} periods missed (limit {limit}), motors off"
        )
        # The fault was an event, gone with the stall: a reset clears it.
        assert node.fault_reset() == LOOP_OVERRUN
        assert node.drive_state() == DriveState.SWITCH_ON_DISABLED
    finally:
        sims.power_cycle(ELBOW, h.arm)  # without the stall, for the tests after this one
        h.dirty.discard(ELBOW)

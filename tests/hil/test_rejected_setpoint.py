"""An infeasible setpoint through the bus is refused by the firmware, not only by the host: a joint
angle outside the joint limits written straight into 0x2100 with the drives on raises EMCY 0xFF05
(item = the joint, value = the angle asked for; not a fault), the true plant does not move, and the
next valid setpoint is taken as usual."""

from __future__ import annotations

import time

from hil_support import STATS, Host, Sims

import cdra.bus
from cdra.bus.drive import DriveState

ELBOW = 2


def test_a_setpoint_outside_the_limits_is_refused(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    sims.power_cycle(ELBOW, h.arm)
    h.dirty.add(ELBOW)
    node = h.node(ELBOW)
    node.enable()
    time.sleep(t.wall(0.5))
    before = sims.truth(ELBOW)
    sent = time.monotonic()
    node.set((0x2100, 1), 3.0)  # rad; the elbow's limits are well inside +-3 rad
    emcy = h.arm.emcy.wait(ELBOW, 0xFF05, t.wall(0.5) + 1.0, sent)
    assert emcy is not None, "no EMCY 0xFF05 (setpoint rejected)"
    assert emcy.item == 1 and isinstance(emcy.value, float) and abs(emcy.value - 3.0) < 1e-3, emcy
    after = sims.truth_after(ELBOW, before["time_s"] + 1.0)
    moved = abs(after["joints_rad"][0] - before["joints_rad"][0])
    assert moved < 0.005, f"the elbow moved {moved:.4f} rad on a refused setpoint"
    assert node.drive_state() == DriveState.OPERATION_ENABLED, node.fault_text()
    result = cdra.bus.move_node(h.arm, node, [0.3], tolerance=0.02, timeout=t.wall(5.0), sync_period=t.wall(0.004))
    assert abs(result.joints[0] - 0.3) <= 0.02, result
    STATS.add(
        f"{t.name}: elbow setpoint 3.0 rad through the bus: EMCY 0xFF05 item {emcy.item} value "
        f"{emcy.value:.4f} after {t.virtual(emcy.time - sent) * 1e3:.0f} ms; the plant moved {moved * 1e3:.2f} mrad"
    )

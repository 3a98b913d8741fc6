"""The known moment over the bus (docs/control.md, "Gravity and payload"): with the payload set by
SDO (ArmBus.set_payload, `cdra payload`), every module's 0x2206 equals the host's D_known (the same
core code through the extension, cdra.statics) for the seven joint angles the TPDO1s put on the bus;
a module whose TPDO1 stops is stale for the others, which hold their last moment.

The sims have no gravity of their own: this checks the bus path (RPDO2/3 from the roster, the
computation at SYNC, the telemetry), not the plant's response."""

from __future__ import annotations

import time

import numpy as np
import pytest
from hil_support import NODES, Host, Sims

import cdra
import cdra.bus
from cdra.statics import known_moments

pytestmark = pytest.mark.plant

KNOWN_MOMENT, STATUS = 0x2206, 0x2207
APPLIED, HELD, PEER1_STALE = 8, 4, 1
MODULE = {1: "shoulder", 2: "elbow", 3: "wrist"}


def _bus_joints(h: Host) -> np.ndarray:
    """The seven angles of the latest TPDO1s (0.0001 rad, as the modules receive them)."""
    t = {n: h.node(n).wait_telemetry(h.transport.wall(0.5)) for n in NODES}
    return np.array([*t[1].joints[:3], t[2].joints[0], *t[3].joints[:3]])


def _moment(h: Host, n: int) -> np.ndarray:
    dof = 1 if n == 2 else 3
    return np.array([h.node(n).get((KNOWN_MOMENT, k)) for k in range(1, dof + 1)])


def _wait_syncs(h: Host, count: int = 5) -> None:
    time.sleep(h.transport.wall(count * 0.004) + h.transport.margin_s)


def _steady_joints(h: Host) -> np.ndarray:
    """The bus angles once they stay put: the sims have no gravity, so the known moment the law
    now feeds forward moves the bent elbow to a new rest, where its position loop balances it."""
    last = _bus_joints(h)
    for _ in range(50):
        time.sleep(h.transport.wall(0.2))
        now = _bus_joints(h)
        if np.abs(now - last).max() <= 3e-4:
            return now
        last = now
    raise AssertionError(f"the arm did not come to rest: {last}")


def test_known_moment_follows_the_payload_and_the_angles_on_the_bus(clean: Host, sims: Sims) -> None:
    h, t = clean, clean.transport
    arm = cdra.Arm.load()
    sims.power_cycle(2, h.arm)
    h.dirty.add(2)
    for n in (1, 2, 3):  # off by default (cdra.eds): switched on here, off again below
        h.node(n).set((0x2111, 0), 1)
    # The elbow bent: every module then carries a moment (the wrist's base is turned too).
    cdra.bus.move_node(h.arm, h.node(2), [0.5], tolerance=0.01, timeout=t.wall(5.0), sync_period=t.wall(0.004))
    for n in (1, 3):
        h.node(n).nmt("start")
    h.arm.sync.start(t.wall(0.004))
    try:
        h.arm.set_payload(2.0)
        joints = _steady_joints(h)
        want = known_moments(arm, joints, 2.0)
        for n in NODES:
            got, expected = _moment(h, n), want[MODULE[n]]
            assert np.linalg.norm(expected) > 100.0, (n, expected)  # a case that can fail
            # float on the node; the resting elbow's angle may move by a count or two between the reads
            np.testing.assert_allclose(got, expected, atol=10.0 + 1e-3 * np.linalg.norm(expected), err_msg=f"node {n}")
            assert h.node(n).get((STATUS, 0)) == APPLIED, n
        # The wrist falls silent (NMT stop: no TPDO1): the shoulder and the elbow hold their
        # last moment, even when the payload changes, and say so; back, they follow at once.
        held = {n: _moment(h, n) for n in (1, 2)}
        h.node(3).nmt("stop")
        time.sleep(t.wall(0.2) + t.margin_s)  # past the peer timeout, 0x2114 = 100 ms
        h.arm.set_payload(5.0, [h.node(1), h.node(2)])
        _wait_syncs(h)
        for n in (1, 2):
            np.testing.assert_allclose(_moment(h, n), held[n], atol=2.0)
            # The wrist is peer 2 of both (roster order: the shoulder's peers are elbow, wrist).
            assert h.node(n).get((STATUS, 0)) == 2 | HELD, n
        h.node(3).nmt("start")
        h.node(3).set((0x2110, 0), 5.0)
        want5 = known_moments(arm, _steady_joints(h), 5.0)
        for n in NODES:
            np.testing.assert_allclose(
                _moment(h, n), want5[MODULE[n]], atol=10.0 + 1e-3 * np.linalg.norm(want5[MODULE[n]])
            )
            assert h.node(n).get((STATUS, 0)) == APPLIED, n
    finally:
        h.arm.set_payload(0.0)
        for n in (1, 2, 3):
            h.node(n).set((0x2111, 0), 0)
        h.arm.sync.stop()

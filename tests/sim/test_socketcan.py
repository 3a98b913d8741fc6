"""cdra-sim on real SocketCAN, against python-can's socketcan interface (boards/sim/README.md).

Runs where the kernel has AF_CAN and $CDRA_SIM_VCAN (default vcan0) exists, e.g. inside tests/vm/run-vcan
on a kernel without CAN (skipped outside it; docs/virtual-can.md). The VM computes about 37x slower
than native, so the sim runs at a tenth of real time there. The sim binary is $CDRA_SIM, else
build/boards/sim/cdra-sim.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHANNEL = os.environ.get("CDRA_SIM_VCAN", "vcan0")


def have_vcan() -> bool:
    try:
        socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW).close()
    except (OSError, AttributeError):
        return False
    return Path("/sys/class/net", CHANNEL).exists()


pytestmark = pytest.mark.skipif(not have_vcan(), reason=f"no SocketCAN interface {CHANNEL}")


def test_boot_up_heartbeat_and_sdo_on_socketcan(tmp_path: Path) -> None:
    can = pytest.importorskip("can")
    binary = Path(os.environ.get("CDRA_SIM", ROOT / "build" / "boards" / "sim" / "cdra-sim"))
    with can.Bus(interface="socketcan", channel=CHANNEL) as bus:
        command = [binary, "--node-id", "2", "--interface", "socketcan", "--channel", CHANNEL]
        command += ["--clock-scale", "0.1", "--storage", str(tmp_path / "node-2.nvm")]
        sim = subprocess.Popen(
            command,
            stderr=subprocess.PIPE,
            text=True,
        )
        try:
            frames = []

            def receive_until(cob: int, timeout: float) -> can.Message:
                end = time.monotonic() + timeout
                while time.monotonic() < end:
                    m = bus.recv(0.1)
                    if m is not None:
                        frames.append(m)
                        if m.arbitration_id == cob:
                            return m
                raise AssertionError(f"no frame 0x{cob:X} in {timeout} s; got {frames}")

            boot = receive_until(0x702, 30)
            assert bytes(boot.data) == b"\x00"
            beat = receive_until(0x702, 30)  # 100 ms of virtual time: 1 s here
            assert bytes(beat.data) == b"\x7f"
            bus.send(can.Message(arbitration_id=0x602, data=bytes.fromhex("4017100000000000"), is_extended_id=False))
            answer = receive_until(0x582, 30)
            assert bytes(answer.data) == bytes.fromhex("4b17100064000000")
        finally:
            sim.send_signal(signal.SIGTERM)
            _, err = sim.communicate(timeout=60)
        assert sim.returncode == 0, err
        assert "(0 failed)" in err, err

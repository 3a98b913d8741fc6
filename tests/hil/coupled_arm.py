"""The coupled arm for HIL tests (`cdra-sim --arm`, boards/sim/README.md "The coupled arm"): the
three module controllers in one process, on a udp_multicast port of their own, with their own
storage, state files and control socket: the session's sims restart single nodes, which the one
process of the coupled arm cannot. The `arm_sim` fixture starts it (conftest.py makes it every
test's)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from hil_support import Transport

from cdra import sim as cdra_sim

PORT = 43121  # not the session sims' 43113, nor the homing sims' 43120
NODES = {1: "shoulder", 2: "elbow", 3: "wrist"}


def read_states(folder: Path) -> dict[int, dict[str, Any]]:
    """The coupled arm's three state files of one pass (the same virtual time)."""
    end = time.monotonic() + 10.0
    while True:
        try:
            docs = {n: json.loads((folder / f"node-{n}.state.json").read_text()) for n in NODES}
            if len({d["time_s"] for d in docs.values()}) == 1:
                return docs
        except (OSError, ValueError):
            pass
        assert time.monotonic() < end, "no consistent state files"
        time.sleep(0.02)


@dataclass
class ArmSim:
    transport: Transport
    folder: Path
    proc: subprocess.Popen[bytes]

    def state(self) -> dict[int, dict[str, Any]]:
        return read_states(self.folder)

    def state_after(self, virtual_s: float) -> dict[int, dict[str, Any]]:
        end = time.monotonic() + self.transport.wall(virtual_s) + 10.0
        first = self.state()[1]["time_s"]
        while True:
            docs = self.state()
            if docs[1]["time_s"] >= first + virtual_s:
                return docs
            assert time.monotonic() < end, "the state files stopped"
            time.sleep(0.05)


@pytest.fixture
def arm_sim(transport: Transport, tmp_path: Path) -> Iterator[ArmSim]:
    if transport.name != "udp_multicast":
        pytest.skip("the coupled arm runs on its own udp_multicast port; vcan0 is the session sims'")
    exe = os.environ.get("CDRA_SIM") or str(cdra_sim.find_executable())
    args = [exe, "--arm", "--interface", "udp_multicast", "--channel", transport.channel, "--port", str(PORT)]
    args += ["--clock-scale", repr(transport.clock_scale), "--storage", str(tmp_path / "node-{node}.nvm")]
    args += ["--state-file", str(tmp_path / "node-{node}.state.json"), "--control", str(tmp_path / "arm.ctl")]
    with (tmp_path / "arm.log").open("wb") as log:
        proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=log, stderr=log)
    yield ArmSim(transport, tmp_path, proc)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(10.0) == 0, f"cdra-sim --arm exited {proc.returncode}: see {tmp_path}"

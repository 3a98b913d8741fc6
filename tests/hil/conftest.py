"""HIL fixtures: the simulated arm (three real cdra-sim processes, started with `cdra sim up`)
and the host's bus, on two transports:

- udp_multicast, natively, inside a private network namespace with loopback only that the
  session creates and removes (docs/virtual-can.md): this pytest process enters it (setns), so the
  sims it starts and every socket it opens are in there;
- socketcan on vcan0 where the kernel has AF_CAN (the VM: tests/vm/run-vcan), with the sims'
  clock slowed ($CDRA_HIL_CLOCK_SCALE, default 0.1 in the VM).

Each transport is one session-scoped parameter, so its tests run together on one set of sims.
"""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Iterator
from typing import Any

import pytest
from coupled_arm import arm_sim  # noqa: F401 (a fixture of every test here)
from hil_support import (
    IN_VM,
    STATS,
    BusThread,
    Host,
    Recorder,
    Sims,
    Transport,
    cdra_cli,
    netns_unavailable_reason,
    private_netns,
    settle,
)

import cdra.bus
from cdra.bus.config import UDP_MULTICAST_GROUP, af_can_available

TRANSPORTS = ("udp_multicast", "socketcan")


def _clock_scale() -> float:
    return float(os.environ.get("CDRA_HIL_CLOCK_SCALE", "0.1" if IN_VM else "1"))


@pytest.fixture(scope="session", params=TRANSPORTS)
def transport(request: pytest.FixtureRequest) -> Iterator[Transport]:
    margin = 0.5 if IN_VM else 0.05
    if request.param == "socketcan":
        if not af_can_available() or "vcan0" not in {n for _, n in socket.if_nameindex()}:
            pytest.skip("no SocketCAN vcan0 here: run tests/vm/run-vcan -- python3 -m pytest tests/hil -k socketcan")
        yield Transport("socketcan", "vcan0", _clock_scale(), margin)
        return
    reason = netns_unavailable_reason()
    if reason:
        pytest.skip(f"udp_multicast needs a private network namespace here: {reason}")
    with private_netns():
        yield Transport("udp_multicast", UDP_MULTICAST_GROUP, _clock_scale(), margin)


@pytest.fixture(scope="session")
def sims(transport: Transport, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Sims]:
    folder = tmp_path_factory.mktemp(f"sim-{transport.name}")
    watcher = BusThread(transport)
    started = time.monotonic()
    boot_timeout = transport.wall(5.0) + 10.0
    r = cdra_cli(
        "sim",
        "up",
        *transport.bus_args,
        "--clock-scale",
        repr(transport.clock_scale),
        "--runtime-dir",
        str(folder),
        "--state-files",
        "--timeout",
        repr(boot_timeout),
        "--json",
    )
    if r.returncode != 0:
        watcher.close()
        pytest.fail(f"cdra sim up failed: {r.stderr.strip()}")
    s = Sims(transport, folder, r.json(), watcher, started)
    yield s
    alive = s.alive()
    watcher.close()
    down = cdra_cli("sim", "down", "--runtime-dir", str(folder), "--json")
    for n in down.json()["stopped"]:
        STATS.add(f"{transport.name}: sim node {n['node']}: {n['last_log']}")
    crashed = [n for n, ok in alive.items() if not ok]
    assert not crashed, f"cdra-sim node(s) {crashed} died during the session: see {folder}"


@pytest.fixture(scope="session")
def host(sims: Sims, transport: Transport) -> Iterator[Host]:
    arm = cdra.bus.connect(
        transport.name,
        transport.channel,
        sdo_timeout=transport.sdo_timeout,
        state_timeout=transport.state_timeout,
    )
    recorder = Recorder()
    arm.add_listener(recorder)
    arm.sync.period_s = transport.wall(arm.settings.sync_period_s)
    yield Host(arm, recorder, transport, sims)
    arm.close()


@pytest.fixture
def clean(host: Host) -> Host:
    """The host, with the arm settled (see settle)."""
    settle(host)
    return host


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        "plant: a scenario about the plant and the control law (tracking, payloads, gravity, homing, "
        "the laws, the coupled arm, lost cables, collisions, the take-up), whose bus traffic is that "
        "of the other tests: `make hil` runs it on udp_multicast and leaves it out of the VM's "
        "SocketCAN run (`make hil HIL_VM_MARKS=` runs every test there)",
    )


def pytest_terminal_summary(terminalreporter: Any) -> None:
    if STATS.lines:
        terminalreporter.section("HIL measurements")
        for line in STATS.lines:
            terminalreporter.write_line(line)

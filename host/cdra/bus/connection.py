"""`cdra.bus.connect()`: the host's connection to the arm's bus."""

from __future__ import annotations

import dataclasses
import math
import struct
import time
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any

import can

from cdra.bus import protocol
from cdra.bus.config import BusConfig, resolve
from cdra.bus.errors import BusError, ParameterError
from cdra.bus.network import (
    NMT_COMMANDS,
    EmcyLog,
    FrameCounter,
    HeartbeatMonitor,
    HostHeartbeat,
    SyncProducer,
    open_network,
)
from cdra.bus.node import ModuleNode
from cdra.bus.sim_state import running_bus_layer
from cdra.bus.udp_guard import check_udp_stays_local

if TYPE_CHECKING:
    from cdra.bus.arm_motion import ArmMoveResult

DEFAULT_SDO_TIMEOUT_S = 0.5
DEFAULT_STATE_TIMEOUT_S = 2.0
SDO_UPLOAD_REQUEST = 0x40  # CiA 301: initiate upload, client -> server
PAYLOAD = (0x2110, 0)  # Payload mass, kg
SCAN_PACING = 16  # probes sent back to back before a short pause (a virtual bus drops bursts)


class ArmBus:
    """The host on the bus (use `connect()`): nodes, scan, NMT, SYNC, heartbeats and EMCY.

    While it is open it produces the host heartbeat (unless `heartbeat=False`), which the
    nodes consume: within its consumer time (0x1016) after the last host heartbeat a module
    sends EMCY 0x8130, goes pre-operational (0x1029) and reacts as its abort connection
    option code (0x6007) says: by default an enabled module quick-stops, holding where it is,
    and the next host's `enable()` resumes from there (protocol/README.md).
    """

    def __init__(
        self,
        config: BusConfig,
        *,
        heartbeat: bool = True,
        sdo_timeout: float = DEFAULT_SDO_TIMEOUT_S,
        state_timeout: float = DEFAULT_STATE_TIMEOUT_S,
        bus: can.BusABC | None = None,
    ) -> None:
        self.config = config
        self.settings = protocol.settings()
        self.sdo_timeout = sdo_timeout
        self.state_timeout = state_timeout
        self.network = open_network(config, bus)
        self.heartbeats = HeartbeatMonitor(self.network)
        self.emcy = EmcyLog(self.network)
        self.heartbeat = HostHeartbeat(self.network, self.settings.host_id, self.settings.host_heartbeat_period_s)
        self.sync = SyncProducer(self.network, self.settings.sync_cob_id, self.settings.sync_period_s)
        self._nodes: dict[int, ModuleNode] = {}
        self._closed = False
        if heartbeat:
            self.heartbeat.start()

    def __enter__(self) -> ArmBus:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"<ArmBus {self.config.interface} {self.config.channel}>"

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self.sync.stop()
        self.heartbeat.stop()
        self.network.disconnect()

    def check(self) -> None:
        """Raises what stopped the receive thread or the SYNC producer, if anything did."""
        self.network.check()
        if self.sync.error is not None:
            raise BusError(f"SYNC producer stopped: {self.sync.error}")

    def move_to(self, target: Any, **options: Any) -> ArmMoveResult:
        """Moves the whole arm to a tool pose T_OF (or a posture) and returns where it ended.

        `cdra.bus.arm_motion.move_arm` with this bus: the core's IK, one path for all three
        modules within the rate limits, checked at every sample before anything moves, streamed
        at the SYNC rate (with the joint rates fed forward if feedforward=True). Options as
        move_arm's.
        """
        # Imported here: arm_motion depends on the node and connection types of this package.
        from cdra.bus.arm_motion import move_arm

        return move_arm(self, target, **options)

    # --- nodes --------------------------------------------------------------

    def node_id(self, key: int | str) -> int:
        """A node id from an id (1..127) or a module name of the roster (shoulder, elbow, wrist)."""
        if isinstance(key, str) and key.strip().lower() in self.settings.node_ids:
            return self.settings.node_ids[key.strip().lower()]
        try:
            node_id = int(key, 0) if isinstance(key, str) else int(key)
        except ValueError:
            names = ", ".join(self.settings.node_ids)
            raise BusError(f"unknown node {key!r} (a node id 1..127 or a module name: {names})") from None
        if not 1 <= node_id <= 127 or node_id == self.settings.host_id:
            raise BusError(f"node id {node_id} is not a module's (1..127, not the host's {self.settings.host_id})")
        return node_id

    def node(self, key: int | str, check: bool = False) -> ModuleNode:
        """The node with this id or module name; check=True: NoSuchNodeError unless it answers SDO."""
        node_id = self.node_id(key)
        node = self._nodes.get(node_id)
        if node is None:
            node = self._nodes[node_id] = ModuleNode(self, node_id)
        if check:
            node.ping()
        return node

    def default_nodes(self) -> list[ModuleNode]:
        """The modules of the default arm (the roster's node ids), in id order."""
        return [self.node(n) for n in sorted(self.settings.node_ids.values())]

    def scan(self, window: float | None = None) -> list[int]:
        """The node ids present: those answering an SDO probe or sending heartbeats within the window."""
        window = max(1.5 * self.settings.producer_heartbeat_s, 0.3) if window is None else window
        self.network.scanner.reset()
        device_type = protocol.object_dictionary(1)["Device type"]  # every node has one
        probe = struct.pack("<BHB4x", SDO_UPLOAD_REQUEST, device_type.index, device_type.subindex)
        for k, node_id in enumerate(n for n in range(1, 128) if n != self.settings.host_id):
            self.network.send_message(0x600 + node_id, probe)
            if k % SCAN_PACING == SCAN_PACING - 1:
                time.sleep(0.001)
        time.sleep(window)
        found = set(self.network.scanner.nodes) | set(self.heartbeats.nodes())
        return sorted(found - {self.settings.host_id})

    def alive(self, node_id: int) -> bool:
        """Whether the node's heartbeat came within 1.5 producer periods (0x1017 default)."""
        rec = self.heartbeats.get(node_id)
        return rec is not None and time.monotonic() - rec.last < 1.5 * self.settings.producer_heartbeat_s

    def set_payload(self, kg: float, nodes: list[ModuleNode] | None = None) -> None:
        """The payload at the tool point, kg (0x2110 on every module, default the roster's): each
        module adds its moment to the law's D at the next SYNC (docs/control.md, "Gravity and
        payload"). ParameterError for a mass that is not finite or outside 0x2110's limits."""
        if isinstance(kg, bool) or not isinstance(kg, int | float) or not math.isfinite(kg) or kg < 0:
            raise ParameterError(f"payload: expected a finite mass >= 0 kg, got {kg!r}")
        for node in nodes if nodes is not None else self.default_nodes():
            node.set(PAYLOAD, float(kg))

    def nmt_broadcast(self, command: str) -> None:
        """One NMT command to every node (node id 0)."""
        self.network.send_message(0, bytes([NMT_COMMANDS[command], 0]))

    def count_frames(self) -> FrameCounter:
        counter = FrameCounter()
        self.add_listener(counter)
        return counter

    def add_listener(self, listener: can.Listener) -> None:
        """Adds a python-can listener (a logger, a counter) to the receive thread."""
        if self.network.notifier is None:
            raise BusError("not connected")
        self.network.notifier.add_listener(listener)

    def remove_listener(self, listener: can.Listener) -> None:
        if self.network.notifier is not None:
            self.network.notifier.remove_listener(listener)


def connect(
    interface: str | None = None,
    channel: str | None = None,
    bitrate: int | None = None,
    *,
    config_file: str | Path | None = None,
    heartbeat: bool = True,
    sdo_timeout: float = DEFAULT_SDO_TIMEOUT_S,
    state_timeout: float = DEFAULT_STATE_TIMEOUT_S,
    bus: can.BusABC | None = None,
    allow_lan: bool = False,
    **options: Any,
) -> ArmBus:
    """Connects the host to the arm's bus; use as a context manager.

    interface/channel/bitrate/config_file: as `cdra.bus.config.resolve` (arguments, then
    the environment, the config file, a running `cdra sim up`, the default). `options`
    are passed on to can.Bus (e.g. receive_own_messages, tty_baudrate). `bus`: a python-can
    bus to use instead of opening one. A udp_multicast bus whose route is not loopback is
    refused unless allow_lan (`cdra.bus.udp_guard`).
    """
    config = resolve(interface, channel, bitrate, config_file, sim_layer=running_bus_layer())
    if options:
        config = dataclasses.replace(config, options={**config.options, **options})
    if bus is None:
        check_udp_stays_local(config, allow_lan)
    return ArmBus(config, heartbeat=heartbeat, sdo_timeout=sdo_timeout, state_timeout=state_timeout, bus=bus)

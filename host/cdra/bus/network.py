"""The host on the cdra bus: a canopen.Network with the host's own services.

While connected the host produces its heartbeat (COB-ID 0x700 + the host node id of
0x1016 sub 1, every bus.yaml host.heartbeat_period_ms), watches every node's heartbeat,
records every EMCY, and on request produces SYNC (0x1005, every 0x1006) with a hook that
sends synchronous RPDOs just before each SYNC.
"""

from __future__ import annotations

import collections
import contextlib
import struct
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import can
import canopen

from cdra.bus import protocol
from cdra.bus.config import BusConfig
from cdra.bus.errors import NoBusError, NoSuchNodeError

NMT_STATES = {0x00: "BOOT-UP", 0x04: "STOPPED", 0x05: "OPERATIONAL", 0x7F: "PRE-OPERATIONAL"}
NMT_COMMANDS = {
    "start": 0x01,
    "stop": 0x02,
    "preoperational": 0x80,
    "reset": 0x81,
    "reset-communication": 0x82,
}
HOST_NMT_STATE = 0x05  # the host is operational while connected
# A virtual bus drops frames under bursts (docs/virtual-can.md, "Loss on udp_multicast"): room for ~1 s of traffic.
UDP_RECEIVE_BUFFER = 1 << 21


@dataclass
class HeartbeatRecord:
    state: int
    last: float  # time.monotonic() of the last heartbeat
    count: int = 0
    boot_ups: int = 0

    @property
    def state_name(self) -> str:
        return NMT_STATES.get(self.state, f"0x{self.state:02X}")


class HeartbeatMonitor:
    """The last heartbeat (or boot-up) of every node 1..127."""

    def __init__(self, network: canopen.Network) -> None:
        self._records: dict[int, HeartbeatRecord] = {}
        self._changed = threading.Condition()
        for node_id in range(1, 128):
            network.subscribe(0x700 + node_id, self._on_heartbeat)

    def _on_heartbeat(self, can_id: int, data: bytearray, timestamp: float) -> None:
        if len(data) < 1:
            return
        node_id, state = can_id - 0x700, data[0] & 0x7F
        with self._changed:
            rec = self._records.get(node_id)
            if rec is None:
                rec = self._records[node_id] = HeartbeatRecord(state, time.monotonic())
            rec.state, rec.last = state, time.monotonic()
            rec.count += 1
            rec.boot_ups += state == 0
            self._changed.notify_all()

    def get(self, node_id: int) -> HeartbeatRecord | None:
        with self._changed:
            return self._records.get(node_id)

    def nodes(self) -> list[int]:
        with self._changed:
            return sorted(self._records)

    def wait(self, predicate: Callable[[], bool], timeout: float) -> bool:
        with self._changed:
            return self._changed.wait_for(predicate, timeout)

    def wait_for_state(self, node_id: int, states: set[int], timeout: float, after: float | None = None) -> bool:
        """Waits for a heartbeat of node_id in one of states (received after `after`, monotonic)."""

        def ok() -> bool:
            rec = self._records.get(node_id)
            return rec is not None and rec.state in states and (after is None or rec.last > after)

        return self.wait(ok, timeout)

    def wait_for_bootup(self, node_id: int, boot_ups_before: int, timeout: float) -> bool:
        def ok() -> bool:
            rec = self._records.get(node_id)
            return rec is not None and rec.boot_ups > boot_ups_before

        return self.wait(ok, timeout)


@dataclass(frozen=True)
class Emcy:
    """One EMCY frame, decoded with errors.yaml."""

    node: int
    code: int
    register: int
    item: int
    value: int | float | None
    name: str
    time: float  # time.monotonic() of reception
    raw: bytes

    def describe(self) -> str:
        text = f"EMCY 0x{self.code:04X} {self.name}"
        info = protocol.settings().emcy.get(self.code)
        if info and info.item != "none" and self.item:
            text += f" ({info.item} {self.item})"
        if self.value is not None and info:
            value = f"{self.value:.6g}" if isinstance(self.value, float) else str(self.value)
            text += f", {info.value_unit} = {value}" if info.value_unit else f", value {value}"
        return text

    def to_json(self) -> dict[str, Any]:
        return {
            "node": self.node,
            "code": self.code,
            "name": self.name,
            "register": self.register,
            "item": self.item,
            "value": self.value,
        }


def decode_emcy(node_id: int, data: bytes, when: float) -> Emcy:
    padded = bytes(data) + bytes(8 - min(len(data), 8))
    code, register, item = struct.unpack_from("<HBB", padded)
    info = protocol.settings().emcy.get(code)
    value: int | float | None = None
    if info is not None and info.value_type == "u32":
        value = struct.unpack_from("<I", padded, 4)[0]
    elif info is not None and info.value_type == "real32":
        value = struct.unpack_from("<f", padded, 4)[0]
    name = info.name if info else "unknown"
    return Emcy(node_id, code, register, item, value, name, when, bytes(data))


class EmcyLog:
    """Every EMCY of every node (0x081..0x0FF), newest last."""

    def __init__(self, network: canopen.Network, maxlen: int = 4096) -> None:
        self._log: collections.deque[Emcy] = collections.deque(maxlen=maxlen)
        self._callbacks: list[Callable[[Emcy], None]] = []
        self._changed = threading.Condition()
        for node_id in range(1, 128):
            network.subscribe(0x80 + node_id, self._on_emcy)

    def _on_emcy(self, can_id: int, data: bytearray, timestamp: float) -> None:
        e = decode_emcy(can_id - 0x80, bytes(data), time.monotonic())
        with self._changed:
            self._log.append(e)
            self._changed.notify_all()
        for cb in list(self._callbacks):
            cb(e)

    def add_callback(self, callback: Callable[[Emcy], None]) -> None:
        self._callbacks.append(callback)

    def since(self, t: float, node_id: int | None = None) -> list[Emcy]:
        with self._changed:
            return [e for e in self._log if e.time >= t and (node_id is None or e.node == node_id)]

    def wait(self, node_id: int, code: int, timeout: float, after: float) -> Emcy | None:
        """The first EMCY with this code from node_id received after `after` (monotonic)."""
        found: list[Emcy] = []

        def ok() -> bool:
            found[:] = [e for e in self._log if e.node == node_id and e.code == code and e.time >= after]
            return bool(found)

        with self._changed:
            self._changed.wait_for(ok, timeout)
        return found[0] if found else None


class FrameCounter(can.Listener):
    """Frames received per COB-ID (for the message rates of `cdra monitor`)."""

    def __init__(self) -> None:
        self.counts: collections.Counter[int] = collections.Counter()
        self.total = 0
        self._lock = threading.Lock()

    def on_message_received(self, msg: can.Message) -> None:
        if msg.is_error_frame:
            return
        with self._lock:
            self.counts[msg.arbitration_id] += 1
            self.total += 1

    def snapshot(self) -> tuple[int, dict[int, int]]:
        with self._lock:
            return self.total, dict(self.counts)


class HostHeartbeat:
    """The host's own heartbeat, produced while connected (can be stopped, e.g. by a test)."""

    def __init__(self, network: canopen.Network, host_id: int, period_s: float) -> None:
        self._network = network
        self.cob_id = 0x700 + host_id
        self.period_s = period_s
        self._task: Any = None

    @property
    def running(self) -> bool:
        return self._task is not None

    def start(self) -> None:
        if self._task is None:
            self._task = self._network.send_periodic(self.cob_id, bytes([HOST_NMT_STATE]), self.period_s)

    def stop(self) -> None:
        if self._task is not None:
            self._task.stop()
            self._task = None


class SyncProducer:
    """SYNC every period from a thread of its own; hooks run just before each SYNC.

    The hooks send what the nodes must apply at that SYNC (synchronous RPDOs), so the
    order on the bus is RPDOs, then SYNC. The schedule is absolute: a late tick is not
    made up with a burst, it is counted in `late`.
    """

    def __init__(self, network: canopen.Network, cob_id: int, period_s: float) -> None:
        self._network = network
        self.cob_id = cob_id
        self.period_s = period_s
        self.sent = 0
        self.late = 0
        self._hooks: list[Callable[[], None]] = []
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.error: BaseException | None = None

    @property
    def running(self) -> bool:
        return self._thread is not None

    def add_hook(self, hook: Callable[[], None]) -> None:
        self._hooks.append(hook)

    def remove_hook(self, hook: Callable[[], None]) -> None:
        with contextlib.suppress(ValueError):
            self._hooks.remove(hook)

    def start(self, period_s: float | None = None) -> None:
        if self._thread is not None:
            return
        if period_s is not None:
            self.period_s = period_s
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="cdra-sync", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        if self._thread is None:
            return
        self._stop.set()
        self._thread.join(5.0)
        self._thread = None

    def _run(self) -> None:
        next_t = time.perf_counter()
        try:
            while not self._stop.is_set():
                for hook in list(self._hooks):
                    hook()
                self._network.send_message(self.cob_id, b"")
                self.sent += 1
                next_t += self.period_s
                delay = next_t - time.perf_counter()
                if delay < -self.period_s:
                    self.late += 1
                    next_t = time.perf_counter()
                elif delay > 0:
                    self._stop.wait(delay)
        except BaseException as e:  # surfaced by ArmBus.check()
            self.error = e


def open_network(config: BusConfig, bus: can.BusABC | None = None) -> canopen.Network:
    """A connected canopen.Network; NoBusError (one line) when the interface cannot be opened."""
    network = canopen.Network(bus)
    try:
        network.connect(**config.bus_kwargs())
    except (can.CanError, OSError, ValueError, ImportError, TypeError) as e:
        where = f"{config.interface}" + (f" channel {config.channel}" if config.channel else "")
        raise NoBusError(
            f"cannot open the CAN bus ({where}, from {config.source}): {' '.join(str(e).split())}"
        ) from None
    _widen_udp_receive_buffer(network.bus)
    return network


def _widen_udp_receive_buffer(bus: Any) -> None:
    sock = getattr(getattr(bus, "_multicast", None), "_socket", None)
    if sock is not None:
        import socket

        with contextlib.suppress(OSError):
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, UDP_RECEIVE_BUFFER)


@contextlib.contextmanager
def sdo_errors(node_id: int, index: int, subindex: int, timeout: float | None = None) -> Iterator[None]:
    """canopen's SDO exceptions as cdra's one-line errors."""
    from canopen.sdo.exceptions import SdoAbortedError, SdoCommunicationError

    from cdra.bus.errors import SdoAbort

    try:
        yield
    except SdoAbortedError as e:
        raise SdoAbort(node_id, index, subindex, e.code) from None
    except SdoCommunicationError as e:
        within = f" within {timeout:g} s" if timeout is not None else ""
        detail = f"no SDO response to 0x{index:04X}:{subindex:02X}{within}"
        if "response" not in str(e).lower():
            detail += f": {e}"
        raise NoSuchNodeError(node_id, detail) from None

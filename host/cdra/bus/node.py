"""One module controller on the bus, seen from the host: SDO, NMT, drive, parameters, PDOs.

Objects are addressed by their names in the EDS (`self.od["Statusword"]`,
`self.od["Identity object"]["Vendor-ID"]`), as the firmware addresses them by the names
generated from it: an index typed here could drift from the dictionary.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field
from typing import Any, Protocol

import canopen
from canopen.objectdictionary import ODArray, ODVariable

from cdra.bus import drive, params, protocol
from cdra.bus.drive import DriveState
from cdra.bus.errors import NoSuchNodeError, ParameterError, RuntimeFault
from cdra.bus.network import NMT_COMMANDS, NMT_STATES, HeartbeatMonitor, sdo_errors
from cdra_arm import roster
from cdra_protocol import od_model

ROLES = {0: "unconfigured", **{m.role: m.name for m in roster.MODULES}}  # 0x2000 sub 3
JOINT_TYPES = {0: "unconfigured", 1: "revolute", 3: "spherical"}
STORE_SIGNATURE = 0x65766173  # "save"
RESTORE_SIGNATURE = 0x64616F6C  # "load"
# The entries of "Store parameters" and "Restore default parameters" by parameter group.
STORE = {
    "all": "Save all parameters",
    "communication": "Save communication parameters",
    "application": "Save application parameters",
}
RESTORE = {
    "all": "Restore all default parameters",
    "communication": "Restore communication default parameters",
    "application": "Restore application default parameters",
}
POLL_S = 0.005
PDO_INVALID = 1 << 31  # COB-ID bit 31: the PDO does not exist


def _entries(obj: ODArray) -> list[ODVariable]:
    """The entries of an array, sub-index 0 (their count) aside."""
    return [obj[s] for s in sorted(obj.subindices) if s]


def _key(var: ODVariable) -> tuple[int, int]:
    return var.index, var.subindex


def _is_pdo_comm(index: int) -> bool:
    return any(base <= index < base + od_model.MAX_PDOS for base in (od_model.RPDO_COMM, od_model.TPDO_COMM))


@dataclass(frozen=True)
class Identity:
    node: int
    vendor_id: int
    product_code: int
    revision: int
    serial: int
    device_name: str
    hardware_version: str
    software_version: str
    role: str
    label: str
    joint_type: str
    cables: int

    @property
    def firmware_version(self) -> str:
        """The software version string and the revision number (major.minor in its two halves)."""
        return f"{self.software_version} (revision {self.revision >> 16}.{self.revision & 0xFFFF})"

    def to_json(self) -> dict[str, Any]:
        return {
            "node": self.node,
            "vendor_id": self.vendor_id,
            "product_code": self.product_code,
            "revision": self.revision,
            "serial": self.serial,
            "device_name": self.device_name,
            "hardware_version": self.hardware_version,
            "software_version": self.software_version,
            "role": self.role,
            "label": self.label,
            "joint_type": self.joint_type,
            "cables": self.cables,
        }


@dataclass
class Telemetry:
    """The latest TPDO values of a node, in physical units."""

    node: int
    statusword: int | None = None
    joints: list[float] = field(default_factory=list)  # rad
    lengths: list[float] = field(default_factory=list)  # mm
    tensions: list[float] = field(default_factory=list)  # N
    received: dict[int, float] = field(default_factory=dict)  # TPDO number -> time.monotonic()

    @property
    def state(self) -> DriveState | None:
        return None if self.statusword is None else drive.decode_statusword(self.statusword)

    def age(self, pdo: int = 1) -> float | None:
        t = self.received.get(pdo)
        return None if t is None else time.monotonic() - t

    def to_json(self) -> dict[str, Any]:
        return {
            "node": self.node,
            "statusword": self.statusword,
            "state": None if self.state is None else str(self.state),
            "joints": self.joints,
            "lengths": self.lengths,
            "tensions": self.tensions,
        }


class NodeHost(Protocol):
    """What a node uses of the host's connection (an ArmBus), declared here so that this
    module need not import the connection, which makes the nodes."""

    network: canopen.Network
    heartbeats: HeartbeatMonitor
    sdo_timeout: float
    state_timeout: float


class ModuleNode:
    """A module controller: `arm.node(1)`. Values are physical (mm, rad, N) unless `raw`."""

    def __init__(self, arm: NodeHost, node_id: int) -> None:
        self.arm = arm
        self.id = node_id
        self.od = protocol.object_dictionary(node_id)
        self.remote = arm.network.add_node(node_id, self.od)
        self.remote.sdo.RESPONSE_TIMEOUT = arm.sdo_timeout
        self.params = params.ParameterIndex(self.od)
        self._values: dict[tuple[int, int], Any] = {}
        self._received: dict[int, float] = {}
        self._pdo_lock = threading.Lock()
        self.remote.tpdo.read(from_od=True)
        self.remote.rpdo.read(from_od=True)
        for number, pdo_map in self.remote.tpdo.map.items():
            pdo_map.add_callback(lambda m, n=number: self._on_tpdo(n, m))

    def __repr__(self) -> str:
        return f"<ModuleNode {self.id} ({self.role_name})>"

    @property
    def role_name(self) -> str:
        return protocol.settings().role_of(self.id) or f"node {self.id}"

    # --- SDO ----------------------------------------------------------------

    def _entry(self, key: str | ODVariable | tuple[int, int]) -> ODVariable:
        if isinstance(key, ODVariable):
            return key
        if isinstance(key, tuple):
            return self.params.variable(f"0x{key[0]:04X}:{key[1]}")
        return self.params.variable(key)

    def upload(self, index: int, subindex: int = 0) -> bytes:
        """The object's bytes by SDO upload (expedited or segmented, as the server chooses)."""
        with sdo_errors(self.id, index, subindex, self.arm.sdo_timeout):
            return self.remote.sdo.upload(index, subindex)

    def download(self, index: int, subindex: int, data: bytes, force_segment: bool = False) -> None:
        with sdo_errors(self.id, index, subindex, self.arm.sdo_timeout):
            self.remote.sdo.download(index, subindex, data, force_segment)

    def get_raw(self, key: str | ODVariable | tuple[int, int]) -> Any:
        """The raw value (integer, float or string) of one parameter."""
        var = self._entry(key)
        with sdo_errors(self.id, var.index, var.subindex, self.arm.sdo_timeout):
            return var.decode_raw(self.remote.sdo.upload(var.index, var.subindex))

    def get(self, key: str | ODVariable | tuple[int, int]) -> Any:
        """The physical value of one parameter (scaled integers times their Factor)."""
        var = self._entry(key)
        return params.physical(var, self.get_raw(var))

    def set_raw(self, key: str | ODVariable | tuple[int, int], value: Any) -> None:
        var = self._entry(key)
        if isinstance(value, int) and not isinstance(value, bool) and var.data_type in params.INT_RANGES:
            params.check_range(var, value)
        try:
            data = var.encode_raw(value)
        except (ValueError, TypeError, OverflowError) as e:
            raise ParameterError(f"{params.full_name(var)}: cannot encode {value!r} ({e})") from None
        with sdo_errors(self.id, var.index, var.subindex, self.arm.sdo_timeout):
            self.remote.sdo.download(var.index, var.subindex, data)

    def set(self, key: str | ODVariable | tuple[int, int], value: Any) -> None:
        """Writes a physical value (a scaled integer object takes it in its unit)."""
        var = self._entry(key)
        if params.is_scaled(var):
            value = round(float(value) / float(var.factor))
        self.set_raw(var, value)

    def save(self, which: str = "all") -> None:
        """Stores the parameters in the node's non-volatile memory (all, communication, application)."""
        self.set_raw(self.od["Store parameters"][STORE[which]], STORE_SIGNATURE)

    def restore_defaults(self, which: str = "all") -> None:
        """Restores the factory defaults at the next reset (all, communication, application)."""
        self.set_raw(self.od["Restore default parameters"][RESTORE[which]], RESTORE_SIGNATURE)

    def apply(self, entries: list[params.ParamEntry]) -> int:
        """Writes parameter values (e.g. a backup) where they differ from the node's; returns how many.

        A PDO's communication parameters may not change while the PDO is valid (CiA 301): its
        COB-ID is made invalid (bit 31) first and written last.
        """
        todo = [e for e in entries if self.get_raw(e.var) != e.value]
        pdo_comm = sorted({e.var.index for e in todo if _is_pdo_comm(e.var.index)})
        final_cob = {e.var.index: e.value for e in entries if _is_pdo_comm(e.var.index) and e.var.subindex == 1}
        for index in pdo_comm:
            cob = self.get_raw((index, 1))
            final_cob.setdefault(index, cob)
            if not cob & PDO_INVALID:
                self.set_raw((index, 1), cob | PDO_INVALID)
        for e in todo:
            if not (_is_pdo_comm(e.var.index) and e.var.subindex == 1):
                self.set_raw(e.var, e.value)
        for index in pdo_comm:
            self.set_raw((index, 1), final_cob[index])
        return len(todo)

    def identity(self) -> Identity:
        module, identity = self.od["Module"], self.od["Identity object"]
        role = self.get_raw(module["Role"])
        joint = self.get_raw(module["Joint type"])
        return Identity(
            node=self.id,
            vendor_id=self.get_raw(identity["Vendor-ID"]),
            product_code=self.get_raw(identity["Product code"]),
            revision=self.get_raw(identity["Revision number"]),
            serial=self.get_raw(identity["Serial number"]),
            device_name=self.get_raw(self.od["Manufacturer device name"]),
            hardware_version=self.get_raw(self.od["Manufacturer hardware version"]),
            software_version=self.get_raw(self.od["Manufacturer software version"]),
            role=ROLES.get(role, f"role {role}") if role else f"{self.role_name} (factory default by node id)",
            label=self.get_raw(self.od["Module label"]),
            joint_type=JOINT_TYPES.get(joint, f"type {joint}"),
            cables=self.get_raw(module["Number of cables"]),
        )

    def ping(self) -> None:
        """NoSuchNodeError unless the node answers an SDO upload of its device type."""
        var = self.od["Device type"]
        with sdo_errors(self.id, var.index, var.subindex, self.arm.sdo_timeout):
            self.remote.sdo.upload(var.index, var.subindex)

    # --- NMT ----------------------------------------------------------------

    @property
    def nmt_state(self) -> str | None:
        """From the node's last heartbeat; None if none was seen."""
        rec = self.arm.heartbeats.get(self.id)
        return None if rec is None else rec.state_name

    def nmt(self, command: str, wait: bool = True, timeout: float | None = None) -> None:
        """Sends an NMT command (start, stop, preoperational, reset, reset-communication) and waits for its effect.

        Waits for the boot-up after a reset, else for a heartbeat showing the new state.
        """
        code = NMT_COMMANDS[command]
        timeout = self.arm.state_timeout if timeout is None else timeout
        rec = self.arm.heartbeats.get(self.id)
        boot_ups = rec.boot_ups if rec else 0
        sent = time.monotonic()
        self.arm.network.send_message(0, bytes([code, self.id]))
        if not wait:
            return
        if command in ("reset", "reset-communication"):
            if not self.arm.heartbeats.wait_for_bootup(self.id, boot_ups, timeout):
                raise RuntimeFault(f"node {self.id}: no boot-up within {timeout:g} s of NMT {command}")
            return
        target = {"start": 0x05, "stop": 0x04, "preoperational": 0x7F}[command]
        if not self.arm.heartbeats.wait_for_state(self.id, {target}, timeout, after=sent):
            got = self.nmt_state or "no heartbeat"
            raise RuntimeFault(
                f"node {self.id}: not {NMT_STATES[target]} within {timeout:g} s of NMT {command} ({got})"
            )

    # --- drive (CiA 402) ----------------------------------------------------

    def statusword(self) -> int:
        return self.get_raw(self.od["Statusword"])

    def drive_state(self) -> DriveState | None:
        return drive.decode_statusword(self.statusword())

    def error_code(self) -> int:
        """The code of the latched fault (0 if none)."""
        return self.get_raw(self.od["Error code"])

    def error_text(self) -> str:
        """'0x.... name' of the latched error code (0x603F), '' if none."""
        code = self.error_code()
        return f"0x{code:04X} {protocol.settings().emcy_name(code)}" if code else ""

    def fault_text(self) -> str:
        text = self.error_text()
        return f"fault {text}" if text else "fault"

    def _controlword(self, value: int) -> None:
        self.set_raw(self.od["Controlword"], value)

    def _wait_state(self, done: set[DriveState], timeout: float) -> DriveState | None:
        end = time.monotonic() + timeout
        while True:
            state = self.drive_state()
            if state in done or time.monotonic() > end:
                return state
            time.sleep(POLL_S)

    def resumes_hold(self) -> bool:
        """Whether enabling now goes on from a quick stop's hold: quick stop active, in the mode asked for.

        Enable operation from there (CiA 402 transition 16) resumes the module's loops where they
        are, on the reference it holds: its last setpoint, once reached (protocol/README.md, "Drive
        state machine"). So that setpoint, not the measured pose, is where the next one starts.
        """
        if self.drive_state() != DriveState.QUICK_STOP_ACTIVE:
            return False
        return self.get_raw(self.od["Modes of operation display"]) == self.get_raw(self.od["Modes of operation"])

    def hold_here(self) -> None:
        """Sets the setpoint of the active mode to the measured values, so enabling does not move.

        Joint mode (modes of operation -1): the joint angle setpoints from the joint angles;
        cable-length mode (-2): the cable length setpoints from the cable lengths (the same
        scaled integers). Tension mode (-3) keeps its setpoint. A module resuming its hold
        (`resumes_hold`) keeps its setpoints: they are what it holds, and the measured pose
        differs from them by the loops' small static error, which the module would then move by.
        """
        if self.resumes_hold():
            return
        mode = self.get_raw(self.od["Modes of operation"])
        pairs = {-1: ("Joint angle", "Joint angle setpoint"), -2: ("Cable length", "Cable length setpoint")}
        if mode in pairs:
            measured, setpoint = (self.od[name] for name in pairs[mode])
            for var in _entries(setpoint):
                self.set_raw(var, self.get_raw(measured[var.subindex]))

    def enable(self, timeout: float | None = None, hold: bool = True) -> None:
        """Takes the drive to operation enabled (CiA 402 transitions 2, 3, 4; from quick stop active,
        where a lost host leaves a module, 16). RuntimeFault if it faults.

        hold: first set the setpoint to where the module is (hold_here), so that it does not
        jump to a stale setpoint.
        """
        timeout = self.arm.state_timeout if timeout is None else timeout
        if hold and self.drive_state() != DriveState.OPERATION_ENABLED:
            self.hold_here()
        for _ in range(len(drive.ENABLE_STEP) + 1):
            state = self.drive_state()
            if state == DriveState.OPERATION_ENABLED:
                return
            if state in (DriveState.FAULT, DriveState.FAULT_REACTION_ACTIVE):
                raise RuntimeFault(f"node {self.id}: cannot enable: {self.fault_text()} (cdra reset clears it)")
            if state not in drive.ENABLE_STEP:
                raise RuntimeFault(f"node {self.id}: cannot enable from '{state}'")
            self._controlword(drive.ENABLE_STEP[state])
            others = set(DriveState) - {state}
            reached = self._wait_state(others, timeout)
            if reached == state:
                raise RuntimeFault(f"node {self.id}: still '{state}' {timeout:g} s after controlword")
        if self.drive_state() != DriveState.OPERATION_ENABLED:
            raise RuntimeFault(f"node {self.id}: not enabled ({self.drive_state()})")

    def disable(self, timeout: float | None = None) -> DriveState | None:
        """Disable voltage: back to switch on disabled, the power-on state (a fault stays latched)."""
        self._controlword(drive.CW_DISABLE_VOLTAGE)
        timeout = self.arm.state_timeout if timeout is None else timeout
        return self._wait_state({DriveState.SWITCH_ON_DISABLED, DriveState.FAULT}, timeout)

    def quickstop(self, timeout: float | None = None) -> DriveState | None:
        """Quick stop: operation enabled -> quick stop active (the module holds); elsewhere switch on disabled."""
        self._controlword(drive.CW_QUICK_STOP)
        timeout = self.arm.state_timeout if timeout is None else timeout
        done = {DriveState.QUICK_STOP_ACTIVE, DriveState.SWITCH_ON_DISABLED, DriveState.FAULT}
        return self._wait_state(done, timeout)

    def fault_reset(self, timeout: float | None = None) -> int:
        """Clears a latched fault (controlword bit 7, rising edge); returns the code cleared (0 if none).

        RuntimeFault if the fault stays, i.e. its cause is still present.
        """
        timeout = self.arm.state_timeout if timeout is None else timeout
        state = self.drive_state()
        if state == DriveState.FAULT_REACTION_ACTIVE:
            state = self._wait_state({DriveState.FAULT}, timeout)
        if state != DriveState.FAULT:
            return 0
        code = self.error_code()
        self._controlword(drive.CW_DISABLE_VOLTAGE)  # bit 7 low first: the reset acts on its edge
        self._controlword(drive.CW_FAULT_RESET)
        if self._wait_state(set(DriveState) - {DriveState.FAULT}, timeout) == DriveState.FAULT:
            raise RuntimeFault(
                f"node {self.id}: {self.fault_text()} persists after a fault reset: its cause is present"
            )
        return code

    # --- PDOs ---------------------------------------------------------------

    def _on_tpdo(self, number: int, pdo_map: Any) -> None:
        with self._pdo_lock:
            for var in pdo_map:
                self._values[(var.index, var.subindex)] = var.phys if params.is_scaled(var.od) else var.raw
            self._received[number] = time.monotonic()

    def telemetry(self) -> Telemetry:
        """The latest TPDO values (empty until the node streams: operational, and SYNC on the bus)."""
        with self._pdo_lock:
            v = dict(self._values)
            received = dict(self._received)

        def arr(name: str) -> list[float]:
            return [float(v[_key(e)]) for e in _entries(self.od[name]) if _key(e) in v]

        sw = v.get(_key(self.od["Statusword"]))
        joints, lengths, tensions = arr("Joint angle"), arr("Cable length"), arr("Cable tension")
        return Telemetry(self.id, None if sw is None else int(sw), joints, lengths, tensions, received)

    def wait_telemetry(self, timeout: float, after: float | None = None) -> Telemetry:
        """Waits for a TPDO1 received after `after` (monotonic; default now)."""
        after = time.monotonic() if after is None else after
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            t = self.telemetry()
            if t.received.get(1, -math.inf) > after:
                return t
            time.sleep(POLL_S)
        raise NoSuchNodeError(self.id, f"no TPDO1 within {timeout:g} s: is it operational, with SYNC on the bus?")

    def rpdo_sender(self) -> RpdoSender:
        return RpdoSender(self)


class RpdoSender:
    """RPDO1 (controlword and joint setpoints) sent by the SYNC producer before each SYNC, and
    RPDO4 (the joint velocity setpoints, 0x2120) before it once `set_rates` gave some: the node
    then interpolates by cubic Hermite segments (docs/motion.md); without, linearly."""

    def __init__(self, node: ModuleNode) -> None:
        self.node = node
        self.map = node.remote.rpdo.map[1]
        vars_ = {_key(v.od): v for v in self.map}
        self._controlword = vars_[_key(node.od["Controlword"])]
        self._joints = [vars_[_key(e)] for e in _entries(node.od["Joint angle setpoint"])]
        self.rate_map = node.remote.rpdo.map[4]
        rate_vars = {_key(v.od): v for v in self.rate_map}
        self._rates = [rate_vars[_key(e)] for e in _entries(node.od["Joint velocity setpoint"])]
        self._send_rates = False
        self._lock = threading.Lock()
        self.sent = 0

    def set(self, controlword: int, joints: list[float]) -> None:
        with self._lock:
            self._controlword.raw = controlword
            for k, var in enumerate(self._joints):
                var.raw = round((joints[k] if k < len(joints) else 0.0) / float(var.od.factor))

    def set_rates(self, rates: list[float] | None) -> None:
        """The joint rates (rad/s) at the joint setpoint of `set`; None stops sending RPDO4."""
        with self._lock:
            self._send_rates = rates is not None
            for k, var in enumerate(self._rates):
                x = rates[k] if rates is not None and k < len(rates) else 0.0
                var.raw = max(-32768, min(32767, round(x / float(var.od.factor))))

    def __call__(self) -> None:
        with self._lock:
            if self._send_rates:
                self.rate_map.transmit()
            self.map.transmit()
            self.sent += 1

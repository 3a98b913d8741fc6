"""Write the frame test vectors protocol/vectors/*.jsonl.

The frames are packed here from CiA 301 / CiA 402 first principles (struct, explicit
command bytes and byte layouts), not from the EDS or the DBC: the host tests then decode
them with the `canopen` package's own codecs and with the DBC generated from the EDS, so
a vector and the dictionary check each other. The firmware's tests replay the same files
against the real SDO server, NMT slave, PDO and EMCY code.

One JSON object per line:
  name     unique, "<file stem>/<case>"
  node     the node id the vector talks to (1 shoulder, 2 elbow, 3 wrist)
  given    (optional) the state to set up first: nmt (boot_up, pre_operational,
           operational, stopped), drive (CiA 402 state name), telemetry values ...
  frames   in order; dir "host->node" or "node->host", id "0x..." (11-bit), data hex
           ("" for DLC 0, null for "any 8 bytes"); optional after_ms (at least this long
           after the previous frame) and within_ms (at most this long after it)
  meaning  what the exchange means, in the names of the EDS and errors.yaml; "silent_ms"
           means the node sends nothing further for that long.

Usage: python -m cdra_protocol.make_vectors [--out DIR]   (default protocol/vectors)
"""

from __future__ import annotations

import argparse
import json
import struct
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

OUT_DIR = Path(__file__).resolve().parent / "vectors"

H2N, N2H = "host->node", "node->host"
HOST_ID = 0x7F

# CiA 301 SDO command bytes.
UP_INIT = 0x40
DOWN_INIT_RESP = 0x60
ABORT = 0x80

# CiA 402 statusword values of cdra (state bits | voltage enabled 0x10 | remote 0x200).
STATUS = {
    "switch_on_disabled": 0x0240,
    "ready_to_switch_on": 0x0221,
    "switched_on": 0x0233,
    "operation_enabled": 0x0237,
    "quick_stop_active": 0x0217,
    "fault_reaction_active": 0x021F,
    "fault": 0x0208,
}
STATUS_MASK = 0x027F
CONTROL = {
    "shutdown": 0x0006,
    "switch_on": 0x0007,
    "enable_operation": 0x000F,
    "disable_operation": 0x0007,
    "disable_voltage": 0x0000,
    "quick_stop": 0x0002,
    "fault_reset": 0x0080,
}


def frame(direction: str, cob_id: int, data: bytes | None, **timing: int) -> dict:
    f = {"dir": direction, "id": f"0x{cob_id:03X}", "data": None if data is None else data.hex().upper()}
    f.update(timing)
    return f


def vec(name: str, node: int, frames: list[dict], meaning: dict, given: dict | None = None) -> dict:
    v = {"name": name, "node": node}
    if given:
        v["given"] = given
    v["frames"] = frames
    v["meaning"] = meaning
    return v


def mux(index: int, sub: int) -> bytes:
    return struct.pack("<HB", index, sub)


def sdo_req(node: int, data: bytes) -> dict:
    return frame(H2N, 0x600 + node, data)


def sdo_resp(node: int, data: bytes) -> dict:
    return frame(N2H, 0x580 + node, data)


def up_init(node: int, index: int, sub: int) -> dict:
    return sdo_req(node, bytes([UP_INIT]) + mux(index, sub) + bytes(4))


def exp_up_resp(node: int, index: int, sub: int, payload: bytes) -> dict:
    n = len(payload)
    cmd = 0x43 | ((4 - n) << 2)  # scs 2, expedited, size indicated
    return sdo_resp(node, bytes([cmd]) + mux(index, sub) + payload.ljust(4, b"\0"))


def exp_down(node: int, index: int, sub: int, payload: bytes) -> dict:
    n = len(payload)
    cmd = 0x23 | ((4 - n) << 2)  # ccs 1, expedited, size indicated
    return sdo_req(node, bytes([cmd]) + mux(index, sub) + payload.ljust(4, b"\0"))


def down_ok(node: int, index: int, sub: int) -> dict:
    return sdo_resp(node, bytes([DOWN_INIT_RESP]) + mux(index, sub) + bytes(4))


def exp_upload(node: int, index: int, sub: int, payload: bytes) -> list[dict]:
    return [up_init(node, index, sub), exp_up_resp(node, index, sub, payload)]


def exp_download(node: int, index: int, sub: int, payload: bytes) -> list[dict]:
    return [exp_down(node, index, sub, payload), down_ok(node, index, sub)]


def abort(direction: str, node: int, index: int, sub: int, code: int) -> dict:
    cob = 0x600 + node if direction == H2N else 0x580 + node
    return frame(direction, cob, bytes([ABORT]) + mux(index, sub) + struct.pack("<I", code))


def segments(payload: bytes) -> list[tuple[bytes, bool]]:
    chunks = [payload[i : i + 7] for i in range(0, len(payload), 7)] or [b""]
    return [(c, i == len(chunks) - 1) for i, c in enumerate(chunks)]


def seg_cmd(base: int, toggle: int, chunk: bytes, last: bool) -> int:
    return base | (toggle << 4) | ((7 - len(chunk)) << 1) | int(last)


def seg_upload(node: int, index: int, sub: int, payload: bytes) -> list[dict]:
    frames = [up_init(node, index, sub)]
    frames.append(sdo_resp(node, bytes([0x41]) + mux(index, sub) + struct.pack("<I", len(payload))))
    for k, (chunk, last) in enumerate(segments(payload)):
        t = k % 2
        frames.append(sdo_req(node, bytes([0x60 | (t << 4)]) + bytes(7)))
        frames.append(sdo_resp(node, bytes([seg_cmd(0x00, t, chunk, last)]) + chunk.ljust(7, b"\0")))
    return frames


def seg_download(node: int, index: int, sub: int, payload: bytes) -> list[dict]:
    frames = [sdo_req(node, bytes([0x21]) + mux(index, sub) + struct.pack("<I", len(payload)))]
    frames.append(down_ok(node, index, sub))
    for k, (chunk, last) in enumerate(segments(payload)):
        t = k % 2
        frames.append(sdo_req(node, bytes([seg_cmd(0x00, t, chunk, last)]) + chunk.ljust(7, b"\0")))
        frames.append(sdo_resp(node, bytes([0x20 | (t << 4)]) + bytes(7)))
    return frames


UPLOAD, DOWNLOAD = "sdo_upload", "sdo_download"
# (service, transfer) -> the frames of a transfer that succeeds.
TRANSFERS: dict[tuple[str, str], Callable[[int, int, int, bytes], list[dict]]] = {
    (UPLOAD, "expedited"): exp_upload,
    (UPLOAD, "segmented"): seg_upload,
    (DOWNLOAD, "expedited"): exp_download,
    (DOWNLOAD, "segmented"): seg_download,
}


def transfer_of(payload: bytes) -> str:
    """Expedited where the payload fits the initiation frame (CiA 301: up to 4 bytes)."""
    return "expedited" if len(payload) <= 4 else "segmented"


# Little-endian packers of the CiA 301 basic types.
u8, i8, u16, i16, u32, f32 = (struct.Struct("<" + code).pack for code in "BbHhIf")


def hx(v: int, width: int = 4) -> str:
    return f"0x{v:0{width}X}"


def sdo_meaning(service: str, index: int, sub: int, value: object, transfer: str, **extra: object) -> dict:
    return {"service": service, "index": hx(index), "subindex": sub, "transfer": transfer, "value": value} | extra


def abort_meaning(service: str, index: int, sub: int, code: int, name: str, **extra: object) -> dict:
    return {"service": service, "index": hx(index), "subindex": sub, "abort": hx(code, 8), "abort_name": name} | extra


# ---------------------------------------------------------------------- NMT
NMT_COMMAND = {
    "start": 0x01,
    "stop": 0x02,
    "enter_pre_operational": 0x80,
    "reset_node": 0x81,
    "reset_communication": 0x82,
}
NMT_STATE = {"boot_up": 0x00, "stopped": 0x04, "operational": 0x05, "pre_operational": 0x7F}  # in the heartbeat

# What a reset reloads; a reset node then says boot-up before its first heartbeat.
RESET_EFFECT = {
    "reset_node": "application and communication parameters reloaded from storage",
    "reset_communication": "communication parameters reloaded from storage",
}
# Commands node 1 obeys: (case, command, target, state before, state after).
NMT_COMMANDS = [
    ("start-node", "start", 1, "pre_operational", "operational"),
    ("start-all", "start", 0, "pre_operational", "operational"),
    ("stop", "stop", 1, "operational", "stopped"),
    ("enter-pre-operational", "enter_pre_operational", 1, "operational", "pre_operational"),
    ("reset-node", "reset_node", 1, "operational", "pre_operational"),
    ("reset-communication", "reset_communication", 1, "operational", "pre_operational"),
    ("other-node", "start", 2, "pre_operational", "pre_operational"),
]


def nmt(cmd: int, target: int) -> dict:
    return frame(H2N, 0x000, bytes([cmd, target]))


def hb(node: int, state: int, **timing: int) -> dict:
    return frame(N2H, 0x700 + node, bytes([state]), **timing)


def nmt_command_vector(case: str, command: str, target: int, before: str, after: str) -> dict:
    meaning = {"service": "nmt", "command": command, "target": target, "state_after": after}
    boot_up = []
    if command in RESET_EFFECT:
        meaning["effect"] = RESET_EFFECT[command]
        boot_up = [hb(1, NMT_STATE["boot_up"])]
    frames = [nmt(NMT_COMMAND[command], target), *boot_up, hb(1, NMT_STATE[after], within_ms=100)]
    return vec("nmt/" + case, 1, frames, meaning, {"nmt": before})


def nmt_vectors() -> list[dict]:
    p = "nmt/"
    return [
        vec(
            p + "boot-up",
            1,
            [hb(1, 0x00), hb(1, 0x7F, within_ms=100)],
            {"service": "boot_up", "state_after": "pre_operational"},
            {"nmt": "boot_up"},
        ),
        *(nmt_command_vector(*row) for row in NMT_COMMANDS),
        vec(
            p + "wrong-dlc-ignored",
            1,
            [frame(H2N, 0x000, bytes([0x01])), hb(1, 0x7F, within_ms=100)],
            {"service": "nmt", "malformed": "DLC 1", "state_after": "pre_operational"},
            {"nmt": "pre_operational"},
        ),
        vec(
            p + "unknown-command-ignored",
            1,
            [nmt(0x03, 1), hb(1, 0x7F, within_ms=100)],
            {"service": "nmt", "malformed": "command 0x03", "state_after": "pre_operational"},
            {"nmt": "pre_operational"},
        ),
        vec(
            p + "stopped-no-sdo",
            1,
            [up_init(1, 0x1000, 0)],
            {"service": "sdo_upload", "index": "0x1000", "subindex": 0, "silent_ms": 50},
            {"nmt": "stopped"},
        ),
        vec(
            p + "pre-operational-no-pdo",
            1,
            [frame(H2N, 0x080, b"")],
            {"service": "sync", "silent_ms": 50},
            {"nmt": "pre_operational"},
        ),
    ]


# ---------------------------------------------------------------- heartbeat
def heartbeat_vectors() -> list[dict]:
    p = "heartbeat/"
    out = []
    for node, name in ((1, "pre_operational"), (2, "operational"), (3, "stopped")):
        state = NMT_STATE[name]
        out.append(
            vec(
                f"{p}node{node}-{name.replace('_', '-')}",
                node,
                [hb(node, state), hb(node, state, after_ms=100, within_ms=100)],
                {"service": "heartbeat", "producer": node, "state": name, "period_ms": 100},
                {"nmt": name},
            )
        )
    out.append(
        vec(
            p + "host",
            1,
            [frame(H2N, 0x700 + HOST_ID, bytes([0x05]))],
            {"service": "heartbeat", "producer": HOST_ID, "state": "operational", "period_ms": 100},
        )
    )
    out.append(
        vec(
            p + "host-lost",
            1,
            [
                frame(H2N, 0x700 + HOST_ID, bytes([0x05])),
                frame(N2H, 0x081, u16(0x8130) + u8(0x11) + u8(0) + u32(HOST_ID), after_ms=300, within_ms=600),
                hb(1, 0x7F, within_ms=100),
            ],
            {
                "service": "heartbeat_consumer",
                "consumer_time_ms": 300,
                "emcy": "heartbeat_lost",
                "abort_connection_option": "quick_stop_command",  # 0x6007 = 3, the default
                "drive_after": "quick_stop_active",
                "state_after": "pre_operational",
            },
            {"nmt": "operational", "drive": "operation_enabled"},
        )
    )
    # 0x6007 = 1 (CiA 402: fault signal): the same loss faults the drive.
    out.append(
        vec(
            p + "host-lost-fault-signal",
            1,
            [
                *exp_download(1, 0x6007, 0, i16(1)),
                frame(H2N, 0x700 + HOST_ID, bytes([0x05])),
                frame(N2H, 0x081, u16(0x8130) + u8(0x11) + u8(0) + u32(HOST_ID), after_ms=300, within_ms=600),
                hb(1, 0x7F, within_ms=100),
            ],
            {
                "service": "heartbeat_consumer",
                "consumer_time_ms": 300,
                "emcy": "heartbeat_lost",
                "abort_connection_option": "fault_signal",
                "drive_after": "fault",
                "state_after": "pre_operational",
            },
            {"nmt": "operational", "drive": "operation_enabled"},
        )
    )
    return out


# --------------------------------------------------------------------- SYNC
def sync_vectors() -> list[dict]:
    p = "sync/"
    s = frame(H2N, 0x080, b"")
    return [
        vec(
            p + "tpdo-rates",
            1,
            [
                s,
                frame(N2H, 0x181, None, within_ms=4),
                s,
                frame(N2H, 0x181, None, within_ms=4),
                frame(N2H, 0x281, None, within_ms=4),
                frame(N2H, 0x381, None, within_ms=4),
                frame(N2H, 0x481, None, within_ms=4),
            ],
            {
                "service": "sync",
                "rule": "TPDO1 (type 1) after every SYNC; TPDO2-4 (type 2) after every 2nd SYNC "
                "counted from entering operational",
            },
            {"nmt": "operational", "syncs_since_operational": 0},
        ),
        vec(
            p + "wrong-dlc",
            1,
            [frame(H2N, 0x080, b"\x01"), frame(N2H, 0x081, u16(0x8240) + u8(0x11) + u8(0) + u32(1), within_ms=10)],
            {"service": "sync", "malformed": "DLC 1", "emcy": "sync_length", "value": 1},
            {"nmt": "operational"},
        ),
    ]


# --------------------------------------------------------------------- EMCY
def emcy_frame(node: int, code: int, register: int, item: int, value: bytes) -> dict:
    return frame(N2H, 0x080 + node, u16(code) + u8(register) + u8(item) + value)


def emcy_vectors() -> list[dict]:
    p = "emcy/"
    # (case, code, name, register, item, value bytes, value)
    cases = [
        ("error-reset", 0x0000, "error_reset", 0x00, 0, bytes(4), None),
        ("storage-invalid", 0x5530, "storage_invalid", 0x01, 0, bytes(4), None),
        ("loop-overrun", 0x6100, "loop_overrun", 0x01, 0, f32(12.0), 12.0),
        ("parameter-error", 0x6320, "parameter_error", 0x21, 0, bytes(4), None),
        ("can-overrun", 0x8110, "can_overrun", 0x11, 0, bytes(4), None),
        ("can-error-passive", 0x8120, "can_error_passive", 0x11, 0, bytes(4), None),
        ("heartbeat-lost", 0x8130, "heartbeat_lost", 0x11, 0, u32(HOST_ID), HOST_ID),
        ("bus-off-recovered", 0x8140, "bus_off_recovered", 0x11, 0, bytes(4), None),
        ("pdo-length", 0x8210, "pdo_length", 0x11, 1, u32(4), 4),
        ("pdo-length-exceeded", 0x8220, "pdo_length_exceeded", 0x11, 1, u32(8), 8),
        ("sync-length", 0x8240, "sync_length", 0x11, 0, u32(1), 1),
        ("rpdo-timeout", 0x8250, "rpdo_timeout", 0x11, 1, bytes(4), None),
        ("following-error", 0x8611, "following_error", 0x21, 4, f32(6.25), 6.25),
        ("tension-high", 0xFF01, "tension_high", 0x81, 3, f32(262.5), 262.5),
        ("tension-low", 0xFF02, "tension_low", 0x81, 2, f32(1.5), 1.5),
        ("fk-residual", 0xFF03, "fk_residual", 0x81, 0, f32(3.5), 3.5),
        ("joint-limit", 0xFF04, "joint_limit", 0x81, 2, f32(2.5), 2.5),
        ("setpoint-rejected", 0xFF05, "setpoint_rejected", 0x81, 2, f32(2.625), 2.625),
        ("estop", 0xFF06, "estop", 0x81, 0, bytes(4), None),
        ("cable-lost", 0xFF10, "cable_lost", 0x81, 1, f32(1.25), 1.25),
        ("cable-lost-no-closure", 0xFF11, "cable_lost_no_closure", 0x81, 1, f32(1.5), 1.5),
        ("collision", 0xFF12, "collision", 0x81, 0, f32(3000.0), 3000.0),
    ]
    out = []
    for case, code, name, register, item, value_bytes, value in cases:
        meaning = {"service": "emcy", "code": hx(code), "name": name, "error_register": hx(register, 2), "item": item}
        if value is not None:
            meaning["value"] = value
        out.append(vec(p + case, 1, [emcy_frame(1, code, register, item, value_bytes)], meaning))
    return out


# ---------------------------------------------------------------------- SDO
DEVICE_NAME = b"cdra module controller"
LABEL = b"left shoulder #1"


@dataclass(frozen=True)
class SdoTransfer:
    """A transfer the server completes: expedited or segmented by the payload's length."""

    case: str
    service: str  # UPLOAD or DOWNLOAD
    index: int
    sub: int
    payload: bytes  # on the bus
    value: object  # what the payload means
    extra: dict = field(default_factory=dict)  # more of the meaning
    given: dict | None = None
    node: int = 1


SDO_TRANSFERS = [
    SdoTransfer("expedited-upload-u32", UPLOAD, 0x1000, 0, u32(0), 0),
    SdoTransfer("expedited-upload-u16", UPLOAD, 0x1017, 0, u16(100), 100),
    SdoTransfer("expedited-upload-u8", UPLOAD, 0x1001, 0, u8(0), 0),
    SdoTransfer("expedited-upload-i8", UPLOAD, 0x6060, 0, i8(-1), -1),
    # CiA 402 abort connection option code 3: the quick stop command.
    SdoTransfer("expedited-upload-i16", UPLOAD, 0x6007, 0, i16(3), 3, extra={"option": "quick_stop_command"}),
    SdoTransfer("expedited-upload-identity-product", UPLOAD, 0x1018, 2, u32(0x43445241), 0x43445241),
    SdoTransfer("expedited-upload-real32", UPLOAD, 0x2030, 3, f32(10.0), 10.0),
    SdoTransfer("expedited-upload-cob-id-nodeid", UPLOAD, 0x1014, 0, u32(0x83), 0x83, node=3),
    SdoTransfer("expedited-upload-array-sub0", UPLOAD, 0x2200, 0, u8(6), 6),
    SdoTransfer(
        "expedited-upload-telemetry",
        UPLOAD,
        0x2200,
        1,
        u16(16725),
        16725,
        extra={"phys": 167.25, "unit": "mm"},
        given={"telemetry": {"cable_length_mm": [167.25]}},
    ),
    SdoTransfer("expedited-download-u16", DOWNLOAD, 0x1017, 0, u16(200), 200),
    SdoTransfer(
        "expedited-download-real32", DOWNLOAD, 0x2030, 3, f32(12.5), 12.5, given={"drive": "switch_on_disabled"}
    ),
    SdoTransfer("expedited-download-i8", DOWNLOAD, 0x6060, 0, i8(-2), -2),
    SdoTransfer("expedited-download-i16", DOWNLOAD, 0x6007, 0, i16(1), 1, extra={"option": "fault_signal"}),
    SdoTransfer("expedited-download-u32-consumer", DOWNLOAD, 0x1016, 1, u32(0x007F01F4), 0x007F01F4),
    SdoTransfer("segmented-upload-device-name", UPLOAD, 0x1008, 0, DEVICE_NAME, DEVICE_NAME.decode()),
    SdoTransfer("segmented-download-label", DOWNLOAD, 0x2001, 0, LABEL, LABEL.decode()),
    SdoTransfer("segmented-upload-label", UPLOAD, 0x2001, 0, LABEL, LABEL.decode(), given={"label": LABEL.decode()}),
    SdoTransfer("store-all", DOWNLOAD, 0x1010, 1, b"save", 0x65766173, extra={"effect": "all parameters stored"}),
    SdoTransfer(
        "restore-all", DOWNLOAD, 0x1011, 1, b"load", 0x64616F6C, extra={"effect": "defaults restored at the next reset"}
    ),
    SdoTransfer("store-reads-capability", UPLOAD, 0x1010, 1, u32(1), 1),
]


def sdo_transfer_vector(t: SdoTransfer) -> dict:
    transfer = transfer_of(t.payload)
    frames = TRANSFERS[t.service, transfer](t.node, t.index, t.sub, t.payload)
    meaning = sdo_meaning(t.service, t.index, t.sub, t.value, transfer, **t.extra)
    return vec("sdo/" + t.case, t.node, frames, meaning, t.given)


def sdo_vectors() -> list[dict]:
    return [sdo_transfer_vector(t) for t in SDO_TRANSFERS] + sdo_abort_vectors()


@dataclass(frozen=True)
class SdoAbort:
    """A request of node 1's client the server answers with an abort."""

    case: str
    index: int
    sub: int
    code: int
    name: str  # of the abort code, as in errors.yaml
    written: bytes | None = None  # what a download writes (its initiation is the request); None: an upload
    malformed: bytes | None = None  # the request as sent, where the server cannot parse or serve it
    given: dict | None = None


SDO_ABORTS = [
    SdoAbort("no-object", 0x2F00, 0, 0x06020000, "no_object"),
    SdoAbort("no-subindex", 0x1018, 9, 0x06090011, "no_subindex"),
    SdoAbort("read-only", 0x1000, 0, 0x06010002, "read_only", written=u32(1)),
    SdoAbort("ro-cob-id", 0x1200, 1, 0x06010002, "read_only", written=u32(0x601)),
    SdoAbort("length-mismatch", 0x1006, 0, 0x06070010, "length_mismatch", written=u16(2000)),
    SdoAbort("string-too-long", 0x2001, 0, 0x06070012, "length_too_high", written=b"x" * 17),
    SdoAbort("value-too-high", 0x6060, 0, 0x06090031, "value_too_high", written=i8(7)),
    SdoAbort("value-too-low", 0x6060, 0, 0x06090032, "value_too_low", written=i8(-4)),
    SdoAbort("invalid-value", 0x2000, 1, 0x06090030, "invalid_value", written=u8(2)),
    SdoAbort("invalid-mode", 0x6060, 0, 0x06090030, "invalid_value", written=i8(5)),  # 6 is homing; 0..5 none
    SdoAbort("store-signature", 0x1010, 1, 0x08000020, "store_signature", written=u32(0x12345678)),
    SdoAbort(
        "device-state",
        0x2010,
        1,
        0x08000022,
        "device_state",
        written=f32(1.0),
        given={"nmt": "operational", "drive": "operation_enabled"},
    ),
    SdoAbort(
        "unknown-command",
        0x1000,
        0,
        0x05040001,
        "command_specifier",
        malformed=bytes([0xE0]) + mux(0x1000, 0) + bytes(4),
    ),
    SdoAbort(
        "block-download-not-served",
        0x2001,
        0,
        0x05040001,
        "command_specifier",
        malformed=bytes([0xC2]) + mux(0x2001, 0) + u32(16),
    ),
    SdoAbort("wrong-dlc", 0x1000, 0, 0x05040001, "command_specifier", malformed=bytes([UP_INIT]) + mux(0x1000, 0)),
]


def sdo_abort_vector(a: SdoAbort) -> dict:
    n = 1
    if a.malformed is not None:
        service, request = "sdo_malformed", sdo_req(n, a.malformed)
    elif a.written is None:
        service, request = UPLOAD, up_init(n, a.index, a.sub)
    else:
        service, request = DOWNLOAD, TRANSFERS[DOWNLOAD, transfer_of(a.written)](n, a.index, a.sub, a.written)[0]
    meaning = abort_meaning(service, a.index, a.sub, a.code, a.name)
    if a.written is not None:
        meaning["data"] = a.written.hex().upper()
    return vec("sdo/abort-" + a.case, n, [request, abort(N2H, n, a.index, a.sub, a.code)], meaning, a.given)


def sdo_abort_vectors() -> list[dict]:
    p = "sdo/abort-"
    n = 1
    out = [sdo_abort_vector(a) for a in SDO_ABORTS]
    # Toggle bit not alternated: the second download segment repeats toggle 0.
    seg = seg_download(n, 0x2001, 0, LABEL)
    bad = dict(seg[4])
    bad["data"] = (bytes([0x00]) + LABEL[7:14]).hex().upper()
    out.append(
        vec(
            p + "toggle",
            n,
            [*seg[:4], bad, abort(N2H, n, 0x2001, 0, 0x05030000)],
            abort_meaning(
                DOWNLOAD, 0x2001, 0, 0x05030000, "toggle_bit", malformed="the second segment repeats toggle 0"
            ),
        )
    )
    # Timeout: the client stops after the initiation.
    out.append(
        vec(
            p + "timeout",
            n,
            [
                *seg_upload(n, 0x1008, 0, DEVICE_NAME)[:2],
                abort(N2H, n, 0x1008, 0, 0x05040000) | {"after_ms": 1000, "within_ms": 1100},
            ],
            abort_meaning(
                UPLOAD, 0x1008, 0, 0x05040000, "timeout", malformed="the client sends nothing after the initiation"
            ),
        )
    )
    # The client aborts midway; the server forgets the transfer and serves the next one.
    up = seg_upload(n, 0x1008, 0, DEVICE_NAME)
    out.append(
        vec(
            p + "client-abort-midway",
            n,
            [
                *up[:4],
                abort(H2N, n, 0x1008, 0, 0x05040000),
                *exp_upload(n, 0x1000, 0, u32(0)),
            ],
            {
                "service": "sdo_upload",
                "index": "0x1008",
                "subindex": 0,
                "client_abort": "0x05040000",
                "then": sdo_meaning(UPLOAD, 0x1000, 0, 0, "expedited"),
            },
        )
    )
    return out


# ---------------------------------------------------------------------- PDO
def obj(index: int, sub: int, raw: int, phys: float) -> dict:
    return {"index": hx(index), "subindex": sub, "raw": raw, "phys": phys}


def pdo_vectors() -> list[dict]:
    p = "pdo/"
    out = []

    def rpdo1(node: int, cw: int, angles: tuple[int, int, int]) -> dict:
        return frame(H2N, 0x200 + node, u16(cw) + b"".join(i16(a) for a in angles))

    angles = (5236, 10000, -2500)
    shoulder_setpoints = [
        obj(0x6040, 0, 15, 15),
        obj(0x2100, 1, 5236, 0.5236),
        obj(0x2100, 2, 10000, 1.0),
        obj(0x2100, 3, -2500, -0.25),
    ]
    out.append(
        vec(
            p + "rpdo1-shoulder",
            1,
            [rpdo1(1, 0x000F, angles)],
            {
                "service": "pdo",
                "pdo": "RPDO1",
                "objects": shoulder_setpoints,
            },
            {"nmt": "operational"},
        )
    )
    out.append(
        vec(
            p + "rpdo1-elbow",
            2,
            [rpdo1(2, 0x000F, (15708, 0, 0))],
            {
                "service": "pdo",
                "pdo": "RPDO1",
                "objects": [
                    obj(0x6040, 0, 15, 15),
                    obj(0x2100, 1, 15708, 1.5708),
                    obj(0x2100, 2, 0, 0.0),
                    obj(0x2100, 3, 0, 0.0),
                ],
            },
            {"nmt": "operational"},
        )
    )
    out.append(
        vec(
            p + "tpdo1-shoulder",
            1,
            [frame(N2H, 0x181, u16(0x0237) + i16(-31416) + i16(24435) + i16(15708))],
            {
                "service": "pdo",
                "pdo": "TPDO1",
                "objects": [
                    obj(0x6041, 0, 0x0237, 0x0237),
                    obj(0x2202, 1, -31416, -3.1416),
                    obj(0x2202, 2, 24435, 2.4435),
                    obj(0x2202, 3, 15708, 1.5708),
                ],
                "drive": "operation_enabled",
            },
        )
    )
    lengths = (16725, 18000, 21050, 65535, 100, 15000)  # 0.01 mm
    tensions = (2050, -150, 25000, 32767, -32768, 0)  # 0.01 N
    for k in range(3):
        a, b = 2 * k, 2 * k + 1
        data = u16(lengths[a]) + i16(tensions[a]) + u16(lengths[b]) + i16(tensions[b])
        out.append(
            vec(
                f"{p}tpdo{k + 2}-shoulder",
                1,
                [frame(N2H, 0x281 + 0x100 * k, data)],
                {
                    "service": "pdo",
                    "pdo": f"TPDO{k + 2}",
                    "objects": [
                        obj(0x2200, a + 1, lengths[a], lengths[a] / 100),
                        obj(0x2201, a + 1, tensions[a], tensions[a] / 100),
                        obj(0x2200, b + 1, lengths[b], lengths[b] / 100),
                        obj(0x2201, b + 1, tensions[b], tensions[b] / 100),
                    ],
                },
            )
        )
    out.append(
        vec(
            p + "tpdo3-elbow-unused-cables",
            2,
            [frame(N2H, 0x382, bytes(8))],
            {
                "service": "pdo",
                "pdo": "TPDO3",
                "objects": [
                    obj(0x2200, 3, 0, 0.0),
                    obj(0x2201, 3, 0, 0.0),
                    obj(0x2200, 4, 0, 0.0),
                    obj(0x2201, 4, 0, 0.0),
                ],
                "note": "a module with fewer cables sends its unused cable slots as 0",
            },
        )
    )
    out.append(
        vec(
            p + "rpdo-wrong-length",
            1,
            [frame(H2N, 0x201, u16(0x000F) + i16(100)), emcy_frame(1, 0x8210, 0x11, 1, u32(4))],
            {"service": "pdo", "pdo": "RPDO1", "malformed": "DLC 4 of 8", "emcy": "pdo_length", "processed": False},
            {"nmt": "operational"},
        )
    )
    out.append(
        vec(
            p + "rpdo-pre-operational-ignored",
            1,
            [rpdo1(1, 0x000F, angles)],
            {
                "service": "pdo",
                "pdo": "RPDO1",
                "objects": shoulder_setpoints,
                "processed": False,
                "silent_ms": 50,
            },
            {"nmt": "pre_operational"},
        )
    )
    return out


# ------------------------------------------------------------- CiA 402 drive
def drive_vectors() -> list[dict]:
    p = "drive/"
    n = 1

    def step(state_before: str, command: str, state_after: str, case: str) -> dict:
        return vec(
            p + case,
            n,
            [
                *exp_download(n, 0x6040, 0, u16(CONTROL[command])),
                *exp_upload(n, 0x6041, 0, u16(STATUS[state_after])),
            ],
            {
                "service": "drive",
                "command": command,
                "controlword": hx(CONTROL[command]),
                "state_after": state_after,
                "statusword": hx(STATUS[state_after]),
                "statusword_mask": hx(STATUS_MASK),
            },
            {"nmt": "operational", "drive": state_before, "configured": True},
        )

    out = [
        step("switch_on_disabled", "shutdown", "ready_to_switch_on", "shutdown"),
        step("ready_to_switch_on", "switch_on", "switched_on", "switch-on"),
        step("switched_on", "enable_operation", "operation_enabled", "enable-operation"),
        step("operation_enabled", "disable_operation", "switched_on", "disable-operation"),
        step("operation_enabled", "quick_stop", "quick_stop_active", "quick-stop"),
        step("quick_stop_active", "disable_voltage", "switch_on_disabled", "quick-stop-to-disabled"),
        step("operation_enabled", "disable_voltage", "switch_on_disabled", "disable-voltage"),
        step("fault", "fault_reset", "switch_on_disabled", "fault-reset"),
    ]
    out.append(
        vec(
            p + "enable-unconfigured",
            n,
            [
                *exp_download(n, 0x6040, 0, u16(0x000F)),
                emcy_frame(n, 0x6320, 0x21, 0, bytes(4)),
                *exp_upload(n, 0x6041, 0, u16(STATUS["fault"])),
            ],
            {
                "service": "drive",
                "command": "enable_operation",
                "controlword": hx(CONTROL["enable_operation"]),
                "emcy": "parameter_error",
                "state_after": "fault",
                "statusword": hx(STATUS["fault"]),
                "statusword_mask": hx(STATUS_MASK),
            },
            {"nmt": "operational", "drive": "switched_on", "configured": False},
        )
    )
    out.append(
        vec(
            p + "capture-on-sync",
            n,
            [
                *exp_download(n, 0x2210, 0, u8(1)),
                frame(H2N, 0x080, b""),
                frame(N2H, 0x181, None),
                *exp_upload(n, 0x2210, 0, u8(2)),
                *exp_upload(n, 0x2211, 1, f32(167.25)),
            ],
            {
                "service": "capture",
                "rule": "armed by 1, latched at the next SYNC, status 2",
                "captured_mm": [167.25],
            },
            {"nmt": "operational", "telemetry": {"cable_length_mm": [167.25]}},
        )
    )
    return out


FILES: dict[str, Callable[[], list[dict]]] = {
    "nmt": nmt_vectors,
    "heartbeat": heartbeat_vectors,
    "sync": sync_vectors,
    "emcy": emcy_vectors,
    "sdo": sdo_vectors,
    "pdo": pdo_vectors,
    "drive": drive_vectors,
}


def render() -> dict[str, str]:
    """File name -> content."""
    return {f"{stem}.jsonl": "".join(json.dumps(v) + "\n" for v in make()) for stem, make in FILES.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT_DIR)
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, text in render().items():
        (args.out / name).write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Turns the protocol frame vectors (protocol/vectors/*.jsonl) into replay
steps for vectors_test.cc, one step per line, so the C++ test needs no JSON
reader:

  vector NAME NODE NMT        start; NMT is the state the vector is given
  preset INDEX SUB HEX        an application value, set before the frames
  host ID HEX                 a host->node frame ("-": no data bytes)
  expect ID HEX AFTER WITHIN  a node->host frame ("*": any data); AFTER and
                              WITHIN in ms after the previous frame, -1 unset
  raise CODE BITS ITEM VALUE  the application raises an error (EMCY vectors)
  clear CODE                  the application clears it
  drop                        forget the frames sent so far
  check INDEX SUB HEX         a value the frames must have written (or kept)
  silent MS                   no frame but heartbeats for MS
  skip REASON...              a vector whose frames the application decides
  end

The vectors say what the node must do; what only the application (the
CiA 402 drive, capture-on-SYNC, its enumeration checks) decides is skipped
here and replayed by the application's tests. Usage:
  vectors_to_steps.py EDS OUT VECTORS.jsonl...
"""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import canopen

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "testing"))
from vector_steps import application_reason, frame_step, load_vectors

STRUCT = {
    0x01: "<B",
    0x02: "<b",
    0x03: "<h",
    0x04: "<i",
    0x05: "<B",
    0x06: "<H",
    0x07: "<I",
    0x08: "<f",
    0x11: "<d",
    0x15: "<q",
    0x1B: "<Q",
}


def var(od, index: int, sub: int):
    obj = od[index]
    return obj if isinstance(obj, canopen.objectdictionary.ODVariable) else obj[sub]


def pack(od, index: int, sub: int, raw) -> str:
    return struct.pack(STRUCT[var(od, index, sub).data_type], raw).hex().upper()


def given_steps(od, v: dict) -> tuple[str, list[str]]:
    given = dict(v.get("given") or {})
    nmt = given.pop("nmt", "pre_operational")
    steps = []
    for mm_index, length_mm in enumerate(given.pop("telemetry", {}).get("cable_length_mm", [])):
        entry = var(od, 0x2200, mm_index + 1)
        steps.append(f"preset 2200 {mm_index + 1} {pack(od, 0x2200, mm_index + 1, round(length_mm / entry.factor))}")
    if "label" in given:
        steps.append(f"preset 2001 0 {given.pop('label').encode('ascii').hex().upper()}")
    # The drive state decides only the application's vetoes and faults
    # (skipped above); the slave's frames do not depend on it.
    given.pop("drive", None)
    given.pop("syncs_since_operational", None)  # 0 right after NMT start
    if given:
        raise ValueError(f"{v['name']}: given {sorted(given)} not understood")
    return nmt, steps


def emcy_steps(m: dict) -> list[str]:
    code = int(m["code"], 16)
    value = m.get("value", 0)
    bits = struct.unpack("<I", struct.pack("<f", value))[0] if isinstance(value, float) else value
    if code == 0:  # the error reset: raise something, then clear it
        return ["raise 0x1000 0x01 0 0", "drop", "clear 0x1000"]
    return [f"raise {code:#06x} {m['error_register']} {m.get('item', 0)} {bits}"]


def pdo_steps(od, v: dict, nmt: str) -> tuple[str, list[str]]:
    """TPDO vectors show a frame from given values: preset them and send the
    SYNCs its transmission type needs. RPDO vectors show the values a frame
    writes: check them, after the SYNC a synchronous RPDO waits for."""
    m = v["meaning"]
    pdo = m["pdo"]
    number = int(pdo[4:]) - 1
    objects = [(int(o["index"], 16), o["subindex"], o["raw"]) for o in m["objects"]]
    if pdo.startswith("TPDO"):
        ttype = od[0x1800 + number][2].default
        steps = [f"preset {i:04X} {s} {pack(od, i, s, raw)}" for i, s, raw in objects]
        steps += ["host 080 -"] * ttype + [frame_step(f) for f in v["frames"]]
        return "operational", steps
    steps = [frame_step(f) for f in v["frames"]]
    processed = m.get("processed", True)
    if processed and od[0x1400 + number][2].default <= 240:
        steps.append("host 080 -")
    for i, s, raw in objects:
        value = raw if processed else var(od, i, s).default
        steps.append(f"check {i:04X} {s} {pack(od, i, s, value)}")
    return nmt, steps


def steps_for(od, v: dict) -> list[str]:
    name, m = v["name"], v.get("meaning", {})
    service = m.get("service", "")
    reason = application_reason(m)
    if reason:
        return [f"vector {name} {v['node']} pre_operational", f"skip {reason}", "end"]
    nmt, steps = given_steps(od, v)
    if service == "emcy":
        steps += emcy_steps(m)
        steps += [frame_step(f) for f in v["frames"]]
    elif service == "pdo" and "objects" in m:
        nmt, more = pdo_steps(od, v, nmt)
        steps += more
    else:
        steps += [frame_step(f) for f in v["frames"]]
    if "silent_ms" in m:
        steps.append(f"silent {m['silent_ms']}")
    return [f"vector {name} {v['node']} {nmt}", *steps, "end"]


def main(argv: list[str]) -> int:
    od = canopen.import_od(argv[1], 1)
    lines = []
    for v in load_vectors(argv[3:]):
        lines += steps_for(od, v)
    out = Path(argv[2])
    out.write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

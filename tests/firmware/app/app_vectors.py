#!/usr/bin/env python3
"""Turns the protocol frame vectors that the application decides (the
CiA 402 drive, capture-on-SYNC, the SDO aborts of its vetoes, the safe state
on heartbeat loss) into replay steps for app_vectors_test.cc, one step per
line, so the C++ test needs no JSON reader:

  vector NAME NODE
  nmt STATE                  operational | pre_operational | stopped
  drive STATE                the CiA 402 state to start from
  unconfigured               the module's joint type is 0
  home CABLE MM              cable CABLE (1-based) measures MM at the start
  host ID HEX                a host->node frame ("-": no data bytes)
  expect ID HEX AFTER WITHIN [MASK]
                             a node->host frame ("*": any data); AFTER and
                             WITHIN in ms after the previous frame, -1 unset;
                             MASK (hex, as long as the data) the bits that
                             count, where the vector gives a statusword mask
  state STATE                the CiA 402 state the frames leave
  end

The CANopen slave's own vectors are replayed by tests/firmware/canopen.
Usage: app_vectors.py OUT VECTORS.jsonl...
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "testing"))
from vector_steps import application_reason, frame_step, load_vectors


def is_application(v: dict) -> bool:
    m = v.get("meaning", {})
    return application_reason(m) is not None or "drive_after" in m


def steps_for(v: dict) -> list[str]:
    given = dict(v.get("given") or {})
    m = v.get("meaning", {})
    out = [f"vector {v['name']} {v['node']}", f"nmt {given.pop('nmt', 'pre_operational')}"]
    if "drive" in given:
        out.append(f"drive {given.pop('drive')}")
    if given.pop("configured", True) is False:
        out.append("unconfigured")
    for i, mm in enumerate(given.pop("telemetry", {}).get("cable_length_mm", [])):
        out.append(f"home {i + 1} {mm!r}")
    if given:
        raise ValueError(f"{v['name']}: given {sorted(given)} not understood")
    for f in v["frames"]:
        line = frame_step(f)
        if f["dir"] == "node->host" and "statusword_mask" in m and (f["data"] or "").upper().startswith("4B416000"):
            mask = int(m["statusword_mask"], 16)
            line += f" FFFFFFFF{mask & 0xFF:02X}{mask >> 8:02X}0000"
        out.append(line)
    after = m.get("state_after") if m.get("service") == "drive" else m.get("drive_after")
    if after:
        out.append(f"state {after}")
    out.append("end")
    return out


def main(argv: list[str]) -> int:
    lines = []
    for v in load_vectors(argv[2:]):
        if is_application(v):
            lines += steps_for(v)
    Path(argv[1]).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

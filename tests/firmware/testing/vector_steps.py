"""What the two replay-step generators share (tests/firmware/canopen/vectors_to_steps.py
for the CANopen slave, tests/firmware/app/app_vectors.py for the application): which
vectors the application decides, reading the vector files, and the host/expect frame
steps that vector_steps.h parses."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

# Vectors whose frames the application decides, not the CANopen slave: the reason the
# slave's replay skips each, and the application's replay takes them.
APPLICATION_SERVICES = {
    "drive": "the CiA 402 drive state machine is the application's",
    "capture": "capture-on-SYNC is the application's",
}
APPLICATION_ABORTS = {  # protocol/errors.yaml: who refuses with these
    "invalid_value": "enumerations are checked by the application",
    "device_state": "the application refuses configuration while operation is enabled",
}


def application_reason(meaning: dict[str, Any]) -> str | None:
    """Why the application, not the slave, decides this vector's frames; None if it does not."""
    return APPLICATION_SERVICES.get(meaning.get("service", "")) or APPLICATION_ABORTS.get(meaning.get("abort_name", ""))


def load_vectors(paths: list[str]) -> Iterator[dict[str, Any]]:
    """Every vector of the .jsonl files, the files in sorted order."""
    for path in sorted(paths):
        for text in Path(path).read_text().splitlines():
            if text.strip():
                yield json.loads(text)


def hexdata(data: str | None) -> str:
    if data is None:
        return "*"
    return data.upper() if data else "-"


def ms(value: float | None) -> int:
    return -1 if value is None else int(value)


def frame_step(f: dict[str, Any]) -> str:
    """`host ID HEX` for a host->node frame, `expect ID HEX AFTER WITHIN` for a node->host one."""
    ident = int(f["id"], 16)
    if f["dir"] == "host->node":
        return f"host {ident:03X} {hexdata(f['data'])}"
    return f"expect {ident:03X} {hexdata(f['data'])} {ms(f.get('after_ms'))} {ms(f.get('within_ms'))}"

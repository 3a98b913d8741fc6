"""Shared helpers of the protocol tests (a uniquely named module: tests/host has a conftest too)."""

from __future__ import annotations

import json
from typing import Any

from cdra_protocol.od_model import PROTOCOL_DIR

VECTOR_DIR = PROTOCOL_DIR / "vectors"


class FakeTask:
    """What send_periodic returns: a periodic transmission that can be stopped."""

    def stop(self) -> None:
        pass

    def update(self, data: bytes) -> None:
        pass


class FakeNetwork:
    """Stands in for canopen.Network: records what a node sends, routes what it receives."""

    def __init__(self) -> None:
        self.sent: list[tuple[int, bytes]] = []
        self.subscribers: dict[int, list[Any]] = {}
        self.on_send = None

    def subscribe(self, cob_id: int, callback: Any) -> None:
        self.subscribers.setdefault(cob_id, []).append(callback)

    def unsubscribe(self, cob_id: int, callback: Any = None) -> None:
        self.subscribers.pop(cob_id, None)

    def send_message(self, cob_id: int, data: bytes, remote: bool = False) -> None:
        self.sent.append((cob_id, bytes(data)))
        if self.on_send is not None:
            self.on_send(cob_id, bytes(data))

    def send_periodic(self, cob_id: int, data: bytes, period: float, remote: bool = False) -> FakeTask:
        return FakeTask()

    def deliver(self, cob_id: int, data: bytes) -> None:
        for callback in self.subscribers.get(cob_id, []):
            callback(cob_id, bytearray(data), 0.0)


def load_vectors() -> list[tuple[str, dict]]:
    """(file stem, vector) for every vector of every file."""
    out = []
    for path in sorted(VECTOR_DIR.glob("*.jsonl")):
        for line in path.read_text(encoding="utf-8").splitlines():
            out.append((path.stem, json.loads(line)))
    return out

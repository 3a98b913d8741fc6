"""Worst-case bus load of the cdra bus, computed from cdra.eds and bus.yaml.

Every stream is counted at the highest rate its parameters allow, each frame with
worst-case bit stuffing (od_model.frame_bits):
  - SYNC at 1 / 0x1006 (the host produces it; DLC 0, no counter);
  - a TPDO of transmission type n (1..240) every n-th SYNC, type 0 or 252 once per SYNC,
    an event-driven TPDO (254, 255) at 1 / inhibit time (0x18xx sub 3);
  - a synchronous RPDO of type n: the host sends it every n-th SYNC (cdra convention);
  - node heartbeats at 1 / 0x1017, the host heartbeat at bus.yaml host.heartbeat_period_ms;
  - EMCY at 1 / 0x1015 (the EMCY inhibit time), from every node;
  - bus.yaml budget.allowance_frames_per_s 8-byte frames for SDO and NMT traffic.
The peer RPDOs (0x1401, 0x1402) are not configured in the EDS (COB-ID 0x80000000): the node
points them at the other modules' TPDO1s, frames counted already, so they add none.
A stream whose rate nothing bounds (an event-driven PDO without inhibit time, an EMCY
without inhibit time, an event-driven RPDO) is an error, not a guess.

Usage: python -m cdra_protocol.busload [--eds FILE] [--bus FILE] [--json]
Exit status: 0 within budget.limit, 1 over it, 2 a stream is unbounded.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict, dataclass
from pathlib import Path

from cdra_arm.roster import NODE_IDS
from cdra_protocol import od_model


class UnboundedRateError(ValueError):
    """A stream whose worst-case rate the configuration does not bound."""


@dataclass(frozen=True)
class Stream:
    """One periodic or rate-bounded stream of frames on the bus."""

    source: str
    cob_id: int
    dlc: int
    rate_hz: float

    @property
    def bits(self) -> int:
        return od_model.frame_bits(self.dlc)

    @property
    def bits_per_s(self) -> float:
        return self.bits * self.rate_hz


@dataclass(frozen=True)
class Budget:
    bitrate: int
    limit: float
    streams: tuple[Stream, ...]

    @property
    def bits_per_s(self) -> float:
        return sum(s.bits_per_s for s in self.streams)

    @property
    def load(self) -> float:
        return self.bits_per_s / self.bitrate

    @property
    def within_limit(self) -> bool:
        return self.load <= self.limit


def sync_rate_hz(od: od_model.canopen.ObjectDictionary) -> float:
    period_us = od_model.default(od, 0x1006)
    return 1e6 / period_us if period_us else 0.0


def pdo_rate_hz(pdo: od_model.Pdo, sync_hz: float) -> float:
    """The highest rate at which this PDO can appear on the bus."""
    t = pdo.transmission_type
    if pdo.synchronous or t == 252:
        if sync_hz <= 0:
            raise UnboundedRateError(f"{pdo.name} is synchronous but 0x1006 (SYNC period) is 0")
        return sync_hz / max(t, 1) if t <= 240 else sync_hz
    if pdo.direction == "rx":
        raise UnboundedRateError(f"{pdo.name} is event-driven (type {t}): nothing bounds the host's rate")
    if t in (254, 255) and pdo.inhibit_100us > 0:
        return 1e4 / pdo.inhibit_100us
    raise UnboundedRateError(f"{pdo.name} (type {t}) has no inhibit time: its worst-case rate is unbounded")


def node_streams(node_name: str, node_id: int, od: od_model.canopen.ObjectDictionary) -> list[Stream]:
    sync_hz = sync_rate_hz(od)
    streams = [
        Stream(f"{node_name} {p.name}", p.cob_id, p.dlc, pdo_rate_hz(p, sync_hz))
        for p in od_model.pdos(od)
        if p.enabled
    ]
    heartbeat_ms = od_model.default(od, 0x1017)
    if heartbeat_ms:
        streams.append(Stream(f"{node_name} heartbeat", od_model.heartbeat_cob_id(node_id), 1, 1e3 / heartbeat_ms))
    emcy_inhibit = od_model.default(od, 0x1015)
    if not emcy_inhibit:
        raise UnboundedRateError(f"{node_name}: 0x1015 (EMCY inhibit time) is 0: EMCY load is unbounded")
    emcy_cob = od_model.default(od, 0x1014) & 0x7FF
    streams.append(Stream(f"{node_name} EMCY (worst case)", emcy_cob, 8, 1e4 / emcy_inhibit))
    return streams


def compute(eds: Path = od_model.EDS_PATH, bus_path: Path = od_model.BUS_PATH) -> Budget:
    bus = od_model.load_bus(bus_path)
    streams: list[Stream] = []
    sync_rates = set()
    host_ids = set()
    for name, node_id in NODE_IDS.items():
        od = od_model.load_od(node_id, eds)
        sync_rates.add(sync_rate_hz(od))
        host_ids.add(od_model.host_node_id(od))
        streams += node_streams(name, node_id, od)
    if len(sync_rates) != 1 or len(host_ids) != 1:
        raise ValueError("the nodes disagree on the SYNC period or the host node id")
    sync_hz = sync_rates.pop()
    sync_cob = od_model.default(od_model.load_od(next(iter(NODE_IDS.values())), eds), 0x1005) & 0x7FF
    if sync_hz:
        streams.insert(0, Stream("host SYNC", sync_cob, 0, sync_hz))
    host_hb_ms = bus["host"]["heartbeat_period_ms"]
    streams.append(Stream("host heartbeat", od_model.heartbeat_cob_id(host_ids.pop()), 1, 1e3 / host_hb_ms))
    allowance = bus["budget"]["allowance_frames_per_s"]
    if allowance:
        streams.append(Stream("SDO/NMT allowance", 0, 8, float(allowance)))
    return Budget(bitrate=bus["bitrate"], limit=float(bus["budget"]["limit"]), streams=tuple(streams))


def table(budget: Budget) -> str:
    lines = [
        f"{'stream':<28} {'COB-ID':>6} {'DLC':>3} {'bits':>4} {'rate/Hz':>8} {'bit/s':>9} {'share':>6}",
        "-" * 70,
    ]
    for s in budget.streams:
        cob = f"0x{s.cob_id:03X}" if s.source != "SDO/NMT allowance" else "-"
        share = s.bits_per_s / budget.bitrate
        lines.append(
            f"{s.source:<28} {cob:>6} {s.dlc:>3} {s.bits:>4} {s.rate_hz:>8.1f} {s.bits_per_s:>9.0f} {share:>6.2%}"
        )
    lines.append("-" * 70)
    verdict = "within" if budget.within_limit else "OVER"
    lines.append(
        f"{'total':<28} {'':>6} {'':>3} {'':>4} {'':>8} {budget.bits_per_s:>9.0f} {budget.load:>6.2%}"
        f"  ({verdict} the {budget.limit:.0%} budget at {budget.bitrate / 1e6:g} Mbit/s)"
    )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--eds", type=Path, default=od_model.EDS_PATH)
    parser.add_argument("--bus", type=Path, default=od_model.BUS_PATH)
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    args = parser.parse_args(argv)
    try:
        budget = compute(args.eds, args.bus)
    except UnboundedRateError as e:
        sys.stderr.write(f"busload: {e}\n")
        return 2
    if args.json:
        doc = {
            "bitrate": budget.bitrate,
            "limit": budget.limit,
            "bits_per_s": budget.bits_per_s,
            "load": budget.load,
            "streams": [asdict(s) | {"bits": s.bits, "bits_per_s": s.bits_per_s} for s in budget.streams],
        }
        sys.stdout.write(json.dumps(doc) + "\n")
    else:
        sys.stdout.write(table(budget))
    return 0 if budget.within_limit else 1


if __name__ == "__main__":
    sys.exit(main())

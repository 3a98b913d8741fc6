"""Generate the DBC of the cdra bus from cdra.eds, errors.yaml and the module roster.

One message per PDO of every module's node (arm/roster.yaml; named <module>_<RPDOn|TPDOn>, one signal per mapped
object, with the EDS's Factor and Unit), plus the NMT command, SYNC, every EMCY (the
error code multiplexes its value, REAL32 or UNSIGNED32 as errors.yaml declares) and every
heartbeat (the host's included), so that `python -m cantools decode cdra.dbc` reads a
candump log of the bus. SDO frames are not described: their layout depends on the
command byte of the transfer, which a DBC cannot follow.

Usage: python -m cdra_protocol.gen_dbc [--eds FILE] [--errors FILE] --out FILE.dbc
"""

from __future__ import annotations

import argparse
import sys
from collections import OrderedDict
from pathlib import Path

import cantools
from cantools.database.can import Database, Message, Node, Signal
from cantools.database.conversion import BaseConversion

from cdra_arm.roster import NODE_IDS
from cdra_protocol import od_model

HOST = "host"
NMT_COMMANDS = OrderedDict(
    [(1, "start"), (2, "stop"), (0x80, "enter_pre_operational"), (0x81, "reset_node"), (0x82, "reset_communication")]
)
NMT_STATES = OrderedDict([(0, "boot_up"), (4, "stopped"), (5, "operational"), (0x7F, "pre_operational")])


def _signal(name: str, start: int, length: int, **kw: object) -> Signal:
    scale = kw.pop("scale", 1)
    choices = kw.pop("choices", None)
    is_float = kw.pop("is_float", False)
    return Signal(
        name,
        start,
        length,
        byte_order="little_endian",
        conversion=BaseConversion.factory(scale=scale, offset=0, choices=choices, is_float=is_float),
        **kw,
    )


def _pdo_message(module: str, pdo: od_model.Pdo, sync_period_us: int) -> Message:
    signals = []
    for e in pdo.entries:
        var = e.var
        signals.append(
            _signal(
                od_model.signal_name(var),
                e.offset_bits,
                e.length_bits,
                is_signed=e.signed,
                is_float=e.is_float,
                scale=e.factor,
                unit=e.unit or None,
                comment=f"0x{var.index:04X} sub {var.subindex}: {var.name}",
            )
        )
    sender = HOST if pdo.direction == "rx" else module
    cycle_ms = None
    if pdo.synchronous and sync_period_us:
        cycle_ms = round(max(pdo.transmission_type, 1) * sync_period_us / 1000)
    return Message(
        frame_id=pdo.cob_id,
        name=f"{module}_{pdo.name}",
        length=pdo.dlc,
        signals=signals,
        senders=[sender],
        cycle_time=cycle_ms,
        comment=f"{pdo.name} of node {module}, transmission type {pdo.transmission_type}",
    )


def _emcy_message(module: str, cob_id: int, errors: dict) -> Message:
    codes = OrderedDict((e["code"], e["name"]) for e in errors["emcy"])
    signals = [
        _signal("ErrorCode", 0, 16, is_multiplexer=True, choices=codes),
        _signal("ErrorRegister", 16, 8),
        _signal("Item", 24, 8, comment="cable, joint or PDO number the code names (errors.yaml item)"),
    ]
    for e in errors["emcy"]:
        value = e["value"]
        if value == "none":
            continue
        signals.append(
            _signal(
                "".join(w.capitalize() for w in e["name"].split("_")) + "Value",
                32,
                32,
                is_float=value["type"] == "real32",
                unit=value["unit"],
                multiplexer_ids=[e["code"]],
                multiplexer_signal="ErrorCode",
            )
        )
    return Message(
        frame_id=cob_id,
        name=f"{module}_EMCY",
        length=errors["emcy_frame"]["dlc"],
        signals=signals,
        senders=[module],
        comment="EMCY: codes and values from protocol/errors.yaml",
    )


def _heartbeat_message(name: str, node_id: int) -> Message:
    return Message(
        frame_id=od_model.heartbeat_cob_id(node_id),
        name=f"{name}_heartbeat",
        length=1,
        signals=[_signal("NmtState", 0, 7, choices=NMT_STATES)],
        senders=[name],
        comment="Heartbeat (boot-up when the state is 0)",
    )


def build(eds: Path = od_model.EDS_PATH, errors_path: Path = od_model.ERRORS_PATH) -> Database:
    errors = od_model.load_errors(errors_path)
    messages = [
        Message(
            frame_id=0x000,
            name="NMT",
            length=2,
            signals=[_signal("Command", 0, 8, choices=NMT_COMMANDS), _signal("NodeId", 8, 8)],
            senders=[HOST],
            comment="NMT command (node id 0 = all nodes)",
        )
    ]
    host_id = None
    sync_cob = None
    for module, node_id in NODE_IDS.items():
        od = od_model.load_od(node_id, eds)
        host_id = od_model.host_node_id(od)
        sync_cob = od_model.default(od, 0x1005) & 0x7FF
        period_us = od_model.default(od, 0x1006)
        messages += [_pdo_message(module, p, period_us) for p in od_model.pdos(od) if p.enabled]
        messages.append(_emcy_message(module, od_model.default(od, 0x1014) & 0x7FF, errors))
        messages.append(_heartbeat_message(module, node_id))
    messages.insert(1, Message(frame_id=sync_cob, name="SYNC", length=0, signals=[], senders=[HOST]))
    messages.append(_heartbeat_message(HOST, host_id))
    nodes = [Node(HOST), *(Node(m) for m in NODE_IDS)]
    return Database(messages=messages, nodes=nodes, version="cdra")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--eds", type=Path, default=od_model.EDS_PATH)
    parser.add_argument("--errors", type=Path, default=od_model.ERRORS_PATH)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    db = build(args.eds, args.errors)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    cantools.database.dump_file(db, str(args.out))
    # Read it back: what we wrote must be a DBC that cantools itself accepts.
    cantools.database.load_file(str(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

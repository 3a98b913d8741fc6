"""The cdra bus as data, read from its declarations in protocol/.

The object dictionary comes only from cdra.eds (parsed by the `canopen` package), the
bus settings only from bus.yaml and the error codes only from errors.yaml. The DBC
generator, the bus-load budget and the tests all read them through this module, so none
of them retypes a COB-ID, a mapping or a rate.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import canopen
import yaml
from canopen.objectdictionary import ODVariable, datatypes

PROTOCOL_DIR = Path(__file__).resolve().parent  # the package's folder: protocol/ (or its wheel's)
EDS_PATH = PROTOCOL_DIR / "cdra.eds"
BUS_PATH = PROTOCOL_DIR / "bus.yaml"
ERRORS_PATH = PROTOCOL_DIR / "errors.yaml"

RPDO_COMM, RPDO_MAP = 0x1400, 0x1600
TPDO_COMM, TPDO_MAP = 0x1800, 0x1A00
MAX_PDOS = 512  # CiA 301: 0x1400-0x15FF and 0x1800-0x19FF
COB_ID_INVALID = 1 << 31
HEARTBEAT_BASE = 0x700

SIGNED_TYPES = frozenset(datatypes.SIGNED_TYPES)
FLOAT_TYPES = frozenset(datatypes.FLOAT_TYPES)


def load_od(node_id: int, eds: Path = EDS_PATH) -> canopen.ObjectDictionary:
    """The object dictionary of the node with this id ($NODEID resolved)."""
    return canopen.import_od(str(eds), node_id)


def load_yaml(path: Path) -> Any:
    with path.open(encoding="utf-8") as f:
        return yaml.safe_load(f)


def load_bus(path: Path = BUS_PATH) -> dict[str, Any]:
    return load_yaml(path)


def load_errors(path: Path = ERRORS_PATH) -> dict[str, Any]:
    return load_yaml(path)


def default(od: canopen.ObjectDictionary, index: int, subindex: int = 0) -> Any:
    """The EDS default value of one entry."""
    entry = od[index]
    var = entry if isinstance(entry, ODVariable) else entry[subindex]
    return var.default


def signal_name(var: ODVariable) -> str:
    """A C identifier from an EDS parameter name: 'Cable length 1' -> 'CableLength1'."""
    words = re.findall(r"[A-Za-z0-9]+", var.name)
    return "".join(w[:1].upper() + w[1:] for w in words)


@dataclass(frozen=True)
class MappedVariable:
    """One entry of a PDO mapping: the object and where it sits in the frame."""

    var: ODVariable
    offset_bits: int
    length_bits: int

    @property
    def signed(self) -> bool:
        return self.var.data_type in SIGNED_TYPES

    @property
    def is_float(self) -> bool:
        return self.var.data_type in FLOAT_TYPES

    @property
    def factor(self) -> float:
        return float(getattr(self.var, "factor", 1) or 1)

    @property
    def unit(self) -> str:
        return getattr(self.var, "unit", "") or ""


@dataclass(frozen=True)
class Pdo:
    """One PDO as the EDS declares it (communication and mapping parameters)."""

    direction: str  # "rx" (RPDO: host -> node) or "tx" (TPDO: node -> host)
    number: int  # 1-based
    cob_id: int
    enabled: bool
    transmission_type: int
    inhibit_100us: int
    event_timer_ms: int
    entries: tuple[MappedVariable, ...]

    @property
    def name(self) -> str:
        return f"{'R' if self.direction == 'rx' else 'T'}PDO{self.number}"

    @property
    def dlc(self) -> int:
        return sum(e.length_bits for e in self.entries) // 8

    @property
    def synchronous(self) -> bool:
        return self.transmission_type <= 240


def _sub_default(record: Any, subindex: int, fallback: int = 0) -> int:
    return record[subindex].default if subindex in record else fallback


def _mapping(od: canopen.ObjectDictionary, map_index: int) -> tuple[MappedVariable, ...]:
    record = od[map_index]
    entries = []
    offset = 0
    for sub in range(1, record[0].default + 1):
        value = record[sub].default
        index, subindex, length = value >> 16, (value >> 8) & 0xFF, value & 0xFF
        entry = od[index]
        var = entry if isinstance(entry, ODVariable) else entry[subindex]
        if len(var) != length:
            raise ValueError(f"0x{map_index:04X} sub {sub}: maps {length} bits of a {len(var)}-bit object")
        entries.append(MappedVariable(var, offset, length))
        offset += length
    if offset > 64:
        raise ValueError(f"0x{map_index:04X}: {offset} bits do not fit in a classic CAN frame")
    return tuple(entries)


def pdos(od: canopen.ObjectDictionary) -> list[Pdo]:
    """Every RPDO and TPDO the EDS declares, in index order."""
    found = []
    for direction, comm_base, map_base in (("rx", RPDO_COMM, RPDO_MAP), ("tx", TPDO_COMM, TPDO_MAP)):
        for k in range(MAX_PDOS):
            if comm_base + k not in od:
                continue
            comm = od[comm_base + k]
            cob = comm[1].default
            found.append(
                Pdo(
                    direction=direction,
                    number=k + 1,
                    cob_id=cob & 0x7FF,
                    enabled=not cob & COB_ID_INVALID,
                    transmission_type=comm[2].default,
                    inhibit_100us=_sub_default(comm, 3),
                    event_timer_ms=_sub_default(comm, 5),
                    entries=_mapping(od, map_base + k),
                )
            )
    return found


def heartbeat_cob_id(node_id: int) -> int:
    return HEARTBEAT_BASE + node_id


def host_node_id(od: canopen.ObjectDictionary) -> int:
    """The host's node id: the one the nodes consume a heartbeat from (0x1016 sub 1)."""
    return (default(od, 0x1016, 1) >> 16) & 0x7F


def consumer_time_ms(od: canopen.ObjectDictionary) -> int:
    return default(od, 0x1016, 1) & 0xFFFF


def frame_bits(dlc: int) -> int:
    """Worst-case length of a classic CAN data frame with an 11-bit id, in bits.

    SOF, identifier, RTR, IDE, r0, DLC and CRC are 34 bits, plus 8 per data byte, and are
    bit-stuffed: at worst floor((n - 1) / 4) stuff bits over those n = 34 + 8 DLC bits.
    CRC delimiter, ACK, end of frame and intermission add 13 unstuffed bits.
    """
    if not 0 <= dlc <= 8:
        raise ValueError(f"DLC {dlc} is not a classic CAN DLC")
    return 47 + 8 * dlc + (34 + 8 * dlc - 1) // 4

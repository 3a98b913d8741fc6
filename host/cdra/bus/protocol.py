"""The cdra bus declarations as the host needs them: the EDS, bus.yaml and errors.yaml.

They are the protocol package's (cdra_protocol: protocol/ in a checkout, its package data
when installed), read through its reader `od_model`. Nothing here retypes a COB-ID, a period
or an error code: the host node id and the consumer time come from the EDS (consumer
heartbeat time), the SYNC COB-ID and period from the EDS, the host heartbeat period and the
default node ids from the module roster (arm/roster.yaml), the EMCY and SDO abort codes from errors.yaml.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import canopen
from canopen.objectdictionary import ODArray, ODRecord, ODVariable

from cdra_arm.roster import NODE_IDS
from cdra_protocol import od_model


def eds_path() -> Path:
    return od_model.EDS_PATH


@functools.cache
def object_dictionary(node_id: int) -> canopen.ObjectDictionary:
    """The EDS with $NODEID resolved for this node (parsed once per node id)."""
    return od_model.load_od(node_id)


def variables(od: canopen.ObjectDictionary) -> list[ODVariable]:
    """Every variable of the dictionary (the sub-entries of records and arrays), in index order."""
    out: list[ODVariable] = []
    for obj in od.values():
        if isinstance(obj, ODVariable):
            out.append(obj)
        elif isinstance(obj, ODRecord | ODArray):
            out.extend(obj[s] for s in sorted(obj.subindices))
    return out


@dataclass(frozen=True)
class EmcyCode:
    code: int
    name: str
    fault: bool
    item: str  # none, cable, joint, rpdo
    value_type: str | None  # u32, real32 or None
    value_unit: str
    when: str


@dataclass(frozen=True)
class SdoAbortCode:
    code: int
    name: str
    when: str


@dataclass(frozen=True)
class BusSettings:
    """What the host needs to know of the bus, from the declarations."""

    bitrate: int
    node_ids: dict[str, int]  # role name -> default node id
    host_id: int
    host_heartbeat_period_s: float
    consumer_time_s: float
    sync_cob_id: int
    sync_period_s: float
    producer_heartbeat_s: float
    sdo_server_timeout_s: float
    emcy: dict[int, EmcyCode]
    sdo_aborts: dict[int, SdoAbortCode]

    def role_of(self, node_id: int) -> str | None:
        for name, n in self.node_ids.items():
            if n == node_id:
                return name
        return None

    def emcy_name(self, code: int) -> str:
        e = self.emcy.get(code)
        return e.name if e else "unknown"


def _emcy(doc: dict[str, Any]) -> dict[int, EmcyCode]:
    out = {}
    for e in doc["emcy"]:
        value = e.get("value")
        vtype, vunit = (value.get("type"), str(value.get("unit", ""))) if isinstance(value, dict) else (None, "")
        out[int(e["code"])] = EmcyCode(
            int(e["code"]),
            e["name"],
            bool(e["fault"]),
            e.get("item", "none"),
            vtype,
            vunit,
            " ".join(e["when"].split()),
        )
    return out


@functools.cache
def settings() -> BusSettings:
    bus = od_model.load_bus()
    errors = od_model.load_errors()
    od = object_dictionary(1)
    aborts = {
        int(a["code"]): SdoAbortCode(int(a["code"]), a["name"], " ".join(a["when"].split()))
        for a in errors["sdo_abort"]
    }
    return BusSettings(
        bitrate=int(bus["bitrate"]),
        node_ids=dict(NODE_IDS),
        host_id=od_model.host_node_id(od),
        host_heartbeat_period_s=bus["host"]["heartbeat_period_ms"] / 1000.0,
        consumer_time_s=od_model.consumer_time_ms(od) / 1000.0,
        sync_cob_id=od["COB-ID SYNC"].default & 0x7FF,
        sync_period_s=od["Communication cycle period"].default / 1e6,
        producer_heartbeat_s=od["Producer heartbeat time"].default / 1000.0,
        sdo_server_timeout_s=bus["sdo_server_timeout_ms"] / 1000.0,
        emcy=_emcy(errors),
        sdo_aborts=aborts,
    )

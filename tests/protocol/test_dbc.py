"""The DBC generated from cdra.eds decodes the bus as the EDS and the vectors mean it."""

from __future__ import annotations

import random
import struct
import subprocess
import sys
from pathlib import Path
from typing import Any

import canopen
import cantools
import pytest
from protocol_testing import PROTOCOL_DIR, FakeNetwork, load_vectors

from cdra_arm.roster import NODE_IDS
from cdra_protocol import gen_dbc, od_model

VECTORS = [v for _, v in load_vectors()]
ROLE = {node_id: name for name, node_id in NODE_IDS.items()}


def data_of(f: dict) -> bytes:
    return bytes.fromhex(f["data"])


def canopen_maps(node_id: int) -> dict[str, Any]:
    node = canopen.RemoteNode(node_id, od_model.load_od(node_id))
    net = FakeNetwork()
    node.tpdo.network = net
    node.rpdo.network = net
    node.tpdo.read(from_od=True)
    node.rpdo.read(from_od=True)
    # The peer RPDOs (RPDO2, RPDO3) are not configured in the EDS: the node points them at the
    # other modules' TPDO1s at reset, frames the DBC has as those modules' TPDO1 messages.
    rpdos = {f"RPDO{k}": m for k, m in node.rpdo.map.items() if m.enabled}
    return rpdos | {f"TPDO{k}": m for k, m in node.tpdo.map.items()}


@pytest.mark.parametrize("node_id", [1, 2, 3])
def test_dbc_agrees_with_canopen_on_random_frames(node_id: int, dbc: Any) -> None:
    """For any payload, the DBC's signals equal what canopen's own PDO maps decode."""
    rng = random.Random(node_id)
    for name, mapping in canopen_maps(node_id).items():
        message = dbc.get_message_by_name(f"{ROLE[node_id]}_{name}")
        assert message.frame_id == mapping.cob_id
        assert message.length * 8 == mapping.length
        for _ in range(50):
            data = bytes(rng.randrange(256) for _ in range(message.length))
            mapping.on_message(mapping.cob_id, data, 0.0)
            decoded = message.decode(data, decode_choices=False)
            assert len(decoded) == len(mapping.map)
            for var in mapping.map:
                signal = od_model.signal_name(var.od)
                assert decoded[signal] == pytest.approx(var.phys), signal


def test_dbc_has_every_pdo_heartbeat_and_emcy(dbc: Any, bus: dict) -> None:
    names = {m.name for m in dbc.messages}
    for role in NODE_IDS:
        assert {f"{role}_{p}" for p in ("RPDO1", "TPDO1", "TPDO2", "TPDO3", "TPDO4")} <= names
        assert {f"{role}_EMCY", f"{role}_heartbeat"} <= names
        assert not {f"{role}_RPDO2", f"{role}_RPDO3"} & names  # the peers' TPDO1 frames
    assert {"NMT", "SYNC", "host_heartbeat"} <= names


def test_cycle_times_follow_the_sync_period(dbc: Any) -> None:
    assert dbc.get_message_by_name("shoulder_TPDO1").cycle_time == 4
    assert dbc.get_message_by_name("shoulder_TPDO2").cycle_time == 8
    assert dbc.get_message_by_name("wrist_RPDO1").cycle_time == 4


PDO_VECTORS = [v for v in VECTORS if v["meaning"]["service"] == "pdo" and "objects" in v["meaning"]]


@pytest.mark.parametrize("v", PDO_VECTORS, ids=[v["name"] for v in PDO_VECTORS])
def test_pdo_vectors_decode_to_their_meaning(v: dict, dbc: Any) -> None:
    f = v["frames"][0]
    message = dbc.get_message_by_frame_id(int(f["id"], 16))
    assert message.name == f"{ROLE[v['node']]}_{v['meaning']['pdo']}"
    decoded = message.decode(data_of(f))
    od = od_model.load_od(v["node"])
    for o in v["meaning"]["objects"]:
        var = od.get_variable(int(o["index"], 16), o["subindex"])
        assert decoded[od_model.signal_name(var)] == pytest.approx(o["phys"])


EMCY_VECTORS = [v for v in VECTORS if v["meaning"]["service"] == "emcy"]


@pytest.mark.parametrize("v", EMCY_VECTORS, ids=[v["name"] for v in EMCY_VECTORS])
def test_emcy_vectors_decode(v: dict, dbc: Any) -> None:
    (f,) = v["frames"]
    decoded = dbc.decode_message(int(f["id"], 16), data_of(f))
    m = v["meaning"]
    assert str(decoded["ErrorCode"]) == m["name"]
    assert decoded["ErrorRegister"] == int(m["error_register"], 16)
    assert decoded["Item"] == m["item"]
    values = [k for k in decoded if k.endswith("Value")]
    if "value" in m:
        (key,) = values
        assert decoded[key] == pytest.approx(m["value"])
    else:
        assert values == []


def test_heartbeat_and_nmt_decode(dbc: Any) -> None:
    assert str(dbc.decode_message(0x701, b"\x05")["NmtState"]) == "operational"
    assert str(dbc.decode_message(0x77F, b"\x7f")["NmtState"]) == "pre_operational"
    nmt = dbc.decode_message(0x000, b"\x81\x02")
    assert (str(nmt["Command"]), nmt["NodeId"]) == ("reset_node", 2)


def candump(frames: list[dict]) -> str:
    lines = []
    for f in frames:
        data = data_of(f)
        lines.append(f"  vcan0  {int(f['id'], 16):03X}   [{len(data)}]  {' '.join(f'{b:02X}' for b in data)}")
    return "\n".join(lines) + "\n"


def test_cantools_decode_reads_a_candump_log(dbc_path: Path) -> None:
    """`python -m cantools decode` on a candump log of the vectors' non-SDO frames."""
    frames = [
        f
        for v in VECTORS
        for f in v["frames"]
        if f["data"] is not None and not 0x580 <= int(f["id"], 16) <= 0x67F and v["meaning"].get("malformed") is None
    ]
    out = subprocess.run(
        [sys.executable, "-m", "cantools", "decode", "--single-line", str(dbc_path)],
        input=candump(frames),
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    assert len(out) == len(frames)
    assert all("Unknown frame id" not in line for line in out), [line for line in out if "Unknown" in line]
    text = "\n".join(out)
    assert "shoulder_TPDO2(CableLength1: 167.25 mm, CableTension1: 20.5 N" in text
    assert "shoulder_RPDO1(Controlword: 15, JointAngleSetpoint1: 0.5236" in text
    assert "shoulder_EMCY(ErrorCode: tension_high, ErrorRegister: 129, Item: 3, TensionHighValue: 262.5 N)" in text
    assert "elbow_heartbeat(NmtState: operational)" in text


def test_dbc_follows_the_eds(tmp_path: Path) -> None:
    """Generated, not retyped: a changed COB-ID and factor in the EDS show up in the DBC."""
    text = (PROTOCOL_DIR / "cdra.eds").read_text(encoding="utf-8")
    text = text.replace("DefaultValue=$NODEID+0x40000280", "DefaultValue=$NODEID+0x40000290", 1)
    text = text.replace(
        "ParameterName=Cable length 1\nObjectType=0x7\nDataType=0x0006\nAccessType=ro\nDefaultValue=0\nPDOMapping=1\n"
        "Factor=0.01",
        "ParameterName=Cable length 1\nObjectType=0x7\nDataType=0x0006\nAccessType=ro\nDefaultValue=0\nPDOMapping=1\n"
        "Factor=0.02",
        1,
    )
    eds = tmp_path / "cdra.eds"
    eds.write_text(text, encoding="utf-8")
    out = tmp_path / "cdra.dbc"
    assert gen_dbc.main(["--eds", str(eds), "--out", str(out)]) == 0
    db = cantools.database.load_file(str(out))
    message = db.get_message_by_name("shoulder_TPDO2")
    assert message.frame_id == 0x291
    assert message.get_signal_by_name("CableLength1").scale == pytest.approx(0.02)
    data = struct.pack("<HhHh", 1000, 0, 0, 0)
    assert message.decode(data)["CableLength1"] == pytest.approx(20.0)


def test_generator_cli(tmp_path: Path) -> None:
    out = tmp_path / "sub" / "cdra.dbc"
    subprocess.run([sys.executable, "-m", "cdra_protocol.gen_dbc", "--out", str(out)], check=True)
    assert "BO_ 641 shoulder_TPDO2: 8 shoulder" in out.read_text(encoding="utf-8")

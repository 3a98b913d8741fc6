"""cdra.eds loads in the `canopen` package for every node id and declares the published objects."""

from __future__ import annotations

from typing import Any

import canopen
import pytest
from canopen.objectdictionary import ODArray, ODRecord, ODVariable, datatypes
from protocol_testing import FakeNetwork

from cdra_arm.roster import NODE_IDS
from cdra_protocol import od_model

U8, I8, U16, I16, U32, I32, R32, VS = (
    datatypes.UNSIGNED8,
    datatypes.INTEGER8,
    datatypes.UNSIGNED16,
    datatypes.INTEGER16,
    datatypes.UNSIGNED32,
    datatypes.INTEGER32,
    datatypes.REAL32,
    datatypes.VISIBLE_STRING,
)
MAX_CABLES = 6

# The published dictionary (CHANGES-draft.md v1): index, sub-index, type, access.
# Firmware and host code depend on these; a change must be a deliberate, logged one.
PUBLISHED = [
    (0x1000, 0, U32, "ro"),
    (0x1001, 0, U8, "ro"),
    (0x1003, 0, U8, "rw"),
    (0x1003, 8, U32, "ro"),
    (0x1005, 0, U32, "rw"),
    (0x1006, 0, U32, "rw"),
    (0x1008, 0, VS, "const"),
    (0x1009, 0, VS, "const"),
    (0x100A, 0, VS, "const"),
    (0x1010, 1, U32, "rw"),
    (0x1010, 3, U32, "rw"),
    (0x1011, 1, U32, "rw"),
    (0x1011, 3, U32, "rw"),
    (0x1014, 0, U32, "ro"),
    (0x1015, 0, U16, "rw"),
    (0x1016, 1, U32, "rw"),
    (0x1017, 0, U16, "rw"),
    (0x1018, 1, U32, "ro"),
    (0x1018, 4, U32, "ro"),
    (0x1029, 1, U8, "rw"),
    (0x1200, 1, U32, "ro"),
    (0x1200, 2, U32, "ro"),
    (0x1400, 1, U32, "rw"),
    (0x1400, 2, U8, "rw"),
    (0x1400, 5, U16, "rw"),
    (0x1600, 0, U8, "ro"),
    (0x1800, 3, U16, "rw"),
    (0x1803, 5, U16, "rw"),
    (0x1A03, 4, U32, "ro"),
    (0x2000, 1, U8, "rw"),
    (0x2000, 2, U8, "rw"),
    (0x2000, 3, U8, "rw"),
    (0x2001, 0, VS, "rw"),
    *[(0x2010 + k, MAX_CABLES, R32, "rw") for k in range(7)],
    (0x2020, 3, R32, "rw"),
    (0x2021, 3, R32, "rw"),
    (0x2030, 1, U32, "rw"),
    *[(0x2030, s, R32, "rw") for s in range(2, 7)],
    (0x2040, MAX_CABLES, R32, "rw"),
    (0x2041, MAX_CABLES, R32, "rw"),
    *[(0x2050, s, R32, "rw") for s in range(1, 6)],
    *[(0x2060, s, R32, "rw") for s in range(1, 5)],
    (0x2100, 3, I16, "rw"),
    (0x2101, MAX_CABLES, U16, "rw"),
    (0x2102, MAX_CABLES, I16, "rw"),
    (0x2200, MAX_CABLES, U16, "ro"),
    (0x2201, MAX_CABLES, I16, "ro"),
    (0x2202, 3, I16, "ro"),
    (0x2203, 0, U16, "ro"),
    (0x2210, 0, U8, "rw"),
    (0x2211, MAX_CABLES, R32, "ro"),
    (0x2090, MAX_CABLES, I32, "rw"),  # homing (docs/homing.md), added after v1
    (0x2091, 0, U8, "rw"),
    (0x2092, 1, U8, "ro"),
    (0x2092, 2, R32, "ro"),
    (0x2093, 0, R32, "rw"),
    (0x6007, 0, I16, "rw"),  # added after v1 (CHANGES-draft.md)
    (0x603F, 0, U16, "ro"),
    (0x6040, 0, U16, "rw"),
    (0x6041, 0, U16, "ro"),
    (0x6060, 0, I8, "rw"),
    (0x6061, 0, I8, "ro"),
    (0x6098, 0, I8, "rw"),  # homing method, added after v1
]


def var_of(od: Any, index: int, sub: int) -> ODVariable:
    entry = od[index]
    return entry if isinstance(entry, ODVariable) else entry[sub]


def all_variables(od: Any) -> list[ODVariable]:
    out = []
    for entry in od.values():
        if isinstance(entry, ODVariable):
            out.append(entry)
        else:
            out += list(entry.values())
    return out


@pytest.mark.parametrize("node_id", [1, 2, 3])
@pytest.mark.parametrize(("index", "sub", "data_type", "access"), PUBLISHED)
def test_published_object(node_id: int, index: int, sub: int, data_type: int, access: str, ods: dict) -> None:
    var = var_of(ods[node_id], index, sub)
    assert var.data_type == data_type, var.name
    assert var.access_type == access, var.name


@pytest.mark.parametrize("node_id", [1, 2, 3])
def test_node_id_relative_cob_ids(node_id: int, ods: dict) -> None:
    od = ods[node_id]
    assert od[0x1014].default == 0x80 + node_id
    assert od[0x1200][1].default == 0x600 + node_id
    assert od[0x1200][2].default == 0x580 + node_id
    assert od[0x1400][1].default == 0x200 + node_id
    for k in range(4):
        cob = od[0x1800 + k][1].default
        assert cob & 0x7FF == 0x180 + 0x100 * k + node_id
        assert cob & (1 << 30), "TPDOs do not answer remote frames"


def test_device_info(ods: dict) -> None:
    info = ods[1].device_information
    assert 1_000_000 in info.allowed_baudrates
    assert info.nr_of_RXPDO == 4  # RPDO1, RPDO2-3 for the peers' TPDO1s, RPDO4 the joint rates
    assert info.nr_of_TXPDO == 4
    assert info.product_number == ods[1][0x1018][2].default
    assert info.granularity == 0, "static mapping"


def test_every_variable_has_a_default(ods: dict) -> None:
    for var in all_variables(ods[1]):
        assert var.default is not None, f"0x{var.index:04X} sub {var.subindex} {var.name}"


def test_storage_locations(ods: dict) -> None:
    allowed = {"PERSIST_COMM", "PERSIST_APP", "RAM"}
    for index in (0x1005, 0x1006, 0x1015, 0x1017, 0x1400, 0x1800):
        assert ods[1][index].storage_location == "PERSIST_COMM"
    for index in (0x2000, 0x2001, 0x2010, 0x2016, 0x2020, 0x2030, 0x2040, 0x2050, 0x2060):
        assert ods[1][index].storage_location == "PERSIST_APP"
    for index in (0x2100, 0x2200, 0x2210, 0x2211, 0x6040, 0x6041):
        assert ods[1][index].storage_location == "RAM"
    for entry in ods[1].values():
        if entry.storage_location is not None:
            assert entry.storage_location in allowed
    for index in range(0x2000, 0x6000):
        if index in ods[1]:
            assert ods[1][index].storage_location in allowed, f"0x{index:04X}"


def test_per_cable_arrays_have_max_cables(ods: dict) -> None:
    od = ods[1]
    assert od[0x2000][2].max == MAX_CABLES
    for index in (*range(0x2010, 0x2017), 0x2040, 0x2041, 0x2101, 0x2102, 0x2200, 0x2201, 0x2211):
        arr = od[index]
        assert isinstance(arr, ODArray)
        assert arr[0].default == MAX_CABLES
        assert sorted(s for s in arr.subindices if s) == list(range(1, MAX_CABLES + 1))
    for index in (0x2020, 0x2021, 0x2100, 0x2202):
        assert od[index][0].default == 3


def test_cable_actuation_unit(ods: dict) -> None:
    """Thesis §5.2.1: 4000 counts/rev, 4:1 belt, 0.3 m/s, 250 N."""
    cau = ods[1][0x2030]
    assert isinstance(cau, ODRecord)
    assert cau[1].default == 4000
    assert cau[2].default == pytest.approx(4.0)
    assert cau[3].default > 0
    assert cau[4].default == pytest.approx(300.0)
    assert cau[4].unit == "mm/s"
    assert cau[5].default == pytest.approx(250.0)
    # k' (4.11): §5.2.1a asks T_max / k' < 0.5 % of a suitable cable, so k' >= 250 N / 0.005.
    assert cau[6].default == pytest.approx(5.0e4) and cau[6].unit == "N"
    assert cau[5].default / cau[6].default <= 0.005
    limits = ods[1][0x2060]
    assert 0 < limits[1].default < limits[2].default <= cau[5].default


def test_process_values_are_scaled(ods: dict) -> None:
    od = ods[1]
    for index, factor, unit in (
        (0x2100, 1e-4, "rad"),
        (0x2101, 0.01, "mm"),
        (0x2102, 0.01, "N"),
        (0x2200, 0.01, "mm"),
        (0x2201, 0.01, "N"),
        (0x2202, 1e-4, "rad"),
    ):
        var = od[index][1]
        assert var.factor == pytest.approx(factor)
        assert var.unit == unit
        assert var.pdo_mappable


def test_joint_scaling_covers_every_angle(ods: dict) -> None:
    """INT16 at 1e-4 rad reaches ±3.2767 rad: every phi in (-pi, pi] and every limit of the arm."""
    var = ods[1][0x2202][1]
    assert 32767 * var.factor > 3.14159265


def test_heartbeat_consumer_is_the_host(ods: dict, bus: dict) -> None:
    od = ods[1]
    assert od_model.host_node_id(od) == 0x7F
    assert od_model.host_node_id(od) not in NODE_IDS.values()
    # The host produces well inside the consumer time: one late heartbeat is no fault.
    assert od_model.consumer_time_ms(od) >= 2 * bus["host"]["heartbeat_period_ms"]


def test_node_ids(bus: dict) -> None:
    assert NODE_IDS == {"shoulder": 1, "elbow": 2, "wrist": 3}
    assert bus["bitrate"] == 1_000_000


@pytest.mark.parametrize("node_id", [1, 2, 3])
def test_pdo_mapping_is_static_and_consistent(node_id: int, ods: dict) -> None:
    od = ods[node_id]
    pdos = od_model.pdos(od)
    assert [p.name for p in pdos] == ["RPDO1", "RPDO2", "RPDO3", "RPDO4", "TPDO1", "TPDO2", "TPDO3", "TPDO4"]
    for p in pdos:
        # The peer RPDOs wait for the node to fill their COB-IDs from the roster at reset.
        assert p.enabled == (p.name not in ("RPDO2", "RPDO3")), p.name
        assert p.dlc == (6 if p.name == "RPDO4" else 8)  # RPDO4: the three joint velocity setpoints
        mapping = od[(0x1600 if p.direction == "rx" else 0x1A00) + p.number - 1]
        assert all(v.access_type == "ro" for v in mapping.values()), "static mapping"
        for e in p.entries:
            assert e.var.pdo_mappable, e.var.name
            assert e.var.writable if p.direction == "rx" else e.var.readable, e.var.name


def test_peer_rpdos_carry_a_tpdo1() -> None:
    """RPDO2 and RPDO3 map a TPDO1's layout (statusword, three joint angles) into 0x2112, 0x2113."""
    od = od_model.load_od(1)
    pdos = {p.name: p for p in od_model.pdos(od)}
    tpdo1 = [(e.var.data_type, e.var.factor) for e in pdos["TPDO1"].entries]
    for name, index in (("RPDO2", 0x2112), ("RPDO3", 0x2113)):
        p = pdos[name]
        assert p.transmission_type == 255
        assert [(e.var.index, e.var.subindex) for e in p.entries] == [(index, k) for k in range(1, 5)]
        assert [(e.var.data_type, e.var.factor) for e in p.entries] == tpdo1


@pytest.mark.parametrize("node_id", [1, 2, 3])
def test_canopen_reads_the_pdo_configuration(node_id: int, ods: dict) -> None:
    """The canopen package's own PDO code reads the same maps from the EDS."""
    node = canopen.RemoteNode(node_id, ods[node_id])
    node.network = FakeNetwork()
    node.tpdo.network = node.network
    node.rpdo.network = node.network
    node.tpdo.read(from_od=True)
    node.rpdo.read(from_od=True)
    ours = {p.name: p for p in od_model.pdos(ods[node_id])}
    theirs = {f"RPDO{k}": m for k, m in node.rpdo.map.items()} | {f"TPDO{k}": m for k, m in node.tpdo.map.items()}
    assert set(ours) == set(theirs)
    for name, p in ours.items():
        m = theirs[name]
        assert m.cob_id == p.cob_id
        assert m.trans_type == p.transmission_type
        assert [(v.index, v.subindex) for v in m.map] == [(e.var.index, e.var.subindex) for e in p.entries]
        assert m.length == p.dlc * 8


def test_tpdo_layout() -> None:
    """TPDO2-4 carry (length, tension) of cables 1-2, 3-4, 5-6; TPDO1 the statusword and joint angles."""
    od = od_model.load_od(1)
    maps = {p.name: [(e.var.index, e.var.subindex) for e in p.entries] for p in od_model.pdos(od)}
    assert maps["RPDO1"] == [(0x6040, 0), (0x2100, 1), (0x2100, 2), (0x2100, 3)]
    assert maps["TPDO1"] == [(0x6041, 0), (0x2202, 1), (0x2202, 2), (0x2202, 3)]
    for k in range(3):
        a, b = 2 * k + 1, 2 * k + 2
        assert maps[f"TPDO{k + 2}"] == [(0x2200, a), (0x2201, a), (0x2200, b), (0x2201, b)]


def test_sync_and_emcy(ods: dict) -> None:
    od = ods[1]
    assert od[0x1005].default == 0x80, "the node consumes SYNC and does not produce it"
    assert od[0x1006].default == 4000
    assert od[0x1015].default > 0, "EMCY inhibit time bounds the EMCY load"


def test_mode_limits(ods: dict) -> None:
    mode = ods[1][0x6060]
    assert (mode.min, mode.max) == (-3, 6)  # 6 homing; the node refuses 0..5 (errors.yaml invalid_value)
    assert mode.default == -1
    method = ods[1][0x6098]
    assert (method.min, method.max, method.default) == (-1, -1, -1)


def test_the_home_is_stored_and_its_result_is_not(ods: dict) -> None:
    od = ods[1]
    for index in (0x2090, 0x2091, 0x2093, 0x6098):
        assert od[index].storage_location == "PERSIST_APP", f"0x{index:04X}"
    assert od[0x2092].storage_location == "RAM"


def test_canopen_local_node_serves_the_dictionary(ods: dict) -> None:
    """An independent SDO server (canopen's LocalNode) and client agree on every readable object."""
    net = FakeNetwork()
    server = canopen.LocalNode(1, ods[1])
    server.associate_network(net)
    client = canopen.RemoteNode(1, od_model.load_od(1))
    client.associate_network(net)
    net.on_send = lambda cob, data: net.deliver(cob, data)
    for var in all_variables(ods[1]):
        if not var.readable:
            continue
        value = client.sdo.upload(var.index, var.subindex)
        expected = pytest.approx(var.default, rel=1e-7) if var.data_type == R32 else var.default
        assert var.decode_raw(value) == expected, var.name

"""SDO upload and download of every object type, every object's upload, and the round-trip latency."""

from __future__ import annotations

import statistics
import struct
import time

import pytest
from canopen.objectdictionary import ODVariable, datatypes
from hil_support import NODES, STATS, Host

from cdra.bus import SdoAbort, protocol
from cdra.bus.params import TYPE_NAMES

# One writable object of each data type the EDS uses, and a value to write that differs from
# the default and is within its limits. 0x2001 (16 bytes) needs a segmented transfer both ways.
ROUND_TRIPS = {
    datatypes.UNSIGNED8: ((0x1029, 1), 1),
    datatypes.UNSIGNED16: ((0x1017, 0), 150),
    datatypes.UNSIGNED32: ((0x2030, 1), 4096),
    datatypes.INTEGER8: ((0x6060, 0), -2),
    datatypes.INTEGER16: ((0x2100, 1), -1234),
    datatypes.INTEGER32: ((0x2090, 1), -123456),  # a home count: used only once homed (0x2091 = 1)
    datatypes.REAL32: ((0x2050, 1), 6.5),
    datatypes.VISIBLE_STRING: ((0x2001, 0), "hil label 16 chr"),
}
SIZES = {
    datatypes.UNSIGNED8: 1,
    datatypes.INTEGER8: 1,
    datatypes.UNSIGNED16: 2,
    datatypes.INTEGER16: 2,
    datatypes.INTEGER32: 4,
    datatypes.UNSIGNED32: 4,
    datatypes.REAL32: 4,
}
# Live values that need not equal the EDS default: runtime state, and the serial number.
RUNTIME = {0x1001, 0x1003}


def _all_variables() -> list[ODVariable]:
    return protocol.variables(protocol.object_dictionary(1))


def test_the_table_covers_every_type_of_the_eds() -> None:
    used = {v.data_type for v in _all_variables()}
    assert used == set(ROUND_TRIPS), {TYPE_NAMES[t] for t in used ^ set(ROUND_TRIPS)}


@pytest.mark.parametrize("data_type", sorted(ROUND_TRIPS), ids=lambda t: TYPE_NAMES[t])
def test_download_then_upload_every_type(clean: Host, data_type: int) -> None:
    (index, sub), value = ROUND_TRIPS[data_type]
    for n in NODES:
        node = clean.node(n)
        var = node.params.variable(f"0x{index:04X}:{sub}")
        assert var.data_type == data_type
        before = node.upload(index, sub)
        try:
            node.download(index, sub, var.encode_raw(value))
            raw = node.upload(index, sub)
            if data_type in SIZES:
                assert len(raw) == SIZES[data_type]
            got = var.decode_raw(raw)
            assert got == pytest.approx(value) if isinstance(value, float) else got == value
        finally:
            node.download(index, sub, before)
        assert node.upload(index, sub) == before


# RPDO2, RPDO3: the other modules' TPDO1s (protocol/README.md, "PDO map").
PEER_COB_IDS = [(0x1401, 1), (0x1402, 1)]


def test_upload_every_object(clean: Host) -> None:
    """Every entry of the EDS uploads, with its type's size; the communication objects and
    identity hold their EDS values ($NODEID resolved)."""
    for n in NODES:
        node = clean.node(n)
        od = node.od
        for var in protocol.variables(od):
            if not var.readable:
                continue
            raw = node.upload(var.index, var.subindex)
            if var.data_type in SIZES:
                assert len(raw) == SIZES[var.data_type], f"0x{var.index:04X}:{var.subindex}"
            value = var.decode_raw(raw)
            if (var.index, var.subindex) in PEER_COB_IDS:
                # Not configured in the EDS: the node fills them from the roster at reset.
                others = [m for m in NODES if m != n]
                assert value == 0x180 + others[PEER_COB_IDS.index((var.index, var.subindex))], f"node {n}"
            elif var.index < 0x2000 and var.index not in RUNTIME and (var.index, var.subindex) != (0x1018, 4):
                assert value == var.default, f"node {n} 0x{var.index:04X}:{var.subindex} = {value!r}"
        with pytest.raises(SdoAbort) as e:
            node.upload(0x5FFF, 0)
        assert e.value.code == 0x06020000
        assert "object does not exist" in str(e.value)


def test_sdo_round_trip_latency(clean: Host) -> None:
    """Expedited uploads of 0x1000, one after another: the host-to-firmware-to-host time."""
    node = clean.node(1)
    sdo = node.remote.sdo
    for _ in range(20):  # warm up
        sdo.upload(0x1000, 0)
    times = []
    for _ in range(500):
        t0 = time.perf_counter()
        data = sdo.upload(0x1000, 0)
        times.append(time.perf_counter() - t0)
        assert struct.unpack("<I", data)[0] == node.od[0x1000].default
    times.sort()
    median, p95 = statistics.median(times), times[int(0.95 * len(times))]
    STATS.add(
        f"{clean.transport.name}: SDO round trip (expedited upload, 500 in a row): median {median * 1e3:.3f} ms, "
        f"95th percentile {p95 * 1e3:.3f} ms, max {times[-1] * 1e3:.3f} ms (clock x{clean.transport.clock_scale:g})"
    )
    assert median < 0.05 + clean.transport.margin_s

"""The worst-case bus load of the default configuration, computed from the EDS, stays within budget."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from protocol_testing import PROTOCOL_DIR

from cdra_protocol import busload, od_model


def worst_case_stuff_bits(n: int) -> int:
    """Most stuff bits n stuffed bits can carry, by search over the worst pattern.

    A stuff bit follows every run of five equal bits and itself starts the next run, so
    the worst sequence inserts one after the first five bits and one after every four
    further bits (the stuff bit and the next four form a run of five).
    """
    count, run = 0, 0
    for _ in range(n):
        run += 1
        if run == 5:
            count += 1
            run = 1  # the stuff bit begins the next run of equal bits
    return count


@pytest.mark.parametrize("dlc", range(9))
def test_frame_bits_formula(dlc: int) -> None:
    stuffed = 34 + 8 * dlc
    assert od_model.frame_bits(dlc) == stuffed + 13 + worst_case_stuff_bits(stuffed)


def test_frame_bits_known_values() -> None:
    assert [od_model.frame_bits(d) for d in (0, 1, 2, 8)] == [55, 65, 75, 135]
    with pytest.raises(ValueError, match="DLC"):
        od_model.frame_bits(9)


def test_default_configuration_within_budget() -> None:
    budget = busload.compute()
    assert budget.limit == pytest.approx(0.60)
    assert budget.within_limit
    assert budget.load <= 0.60


def test_default_budget_figure() -> None:
    """The README's figure: SYNC 250 Hz, RPDO1, RPDO4 (6 bytes) and TPDO1 at 250 Hz, TPDO2-4 at 125 Hz, x3 nodes."""
    budget = busload.compute()
    expected = (
        55 * 250  # SYNC
        + 3 * (135 * 250 * 2 + 115 * 250 + 135 * 125 * 3)  # RPDO1, TPDO1, RPDO4, TPDO2-4
        + 3 * 65 * 10  # node heartbeats
        + 65 * 10  # host heartbeat
        + 3 * 135 * 20  # EMCY at the 50 ms inhibit time
        + 100 * 135  # SDO/NMT allowance
    )
    assert budget.bits_per_s == pytest.approx(expected)
    assert budget.load == pytest.approx(0.478575)


def test_every_pdo_of_every_node_is_counted(ods: dict) -> None:
    budget = busload.compute()
    sources = {s.source for s in budget.streams}
    for name in ("shoulder", "elbow", "wrist"):
        for pdo in ("RPDO1", "RPDO4", "TPDO1", "TPDO2", "TPDO3", "TPDO4"):
            assert f"{name} {pdo}" in sources
        assert f"{name} heartbeat" in sources
    assert "host SYNC" in sources
    assert "host heartbeat" in sources


def edited_eds(tmp_path: Path, edits: dict[tuple[str, str], str]) -> Path:
    """A copy of cdra.eds with some keys of some sections changed."""
    text = (PROTOCOL_DIR / "cdra.eds").read_text(encoding="utf-8")
    for (section, key), value in edits.items():
        pattern = re.compile(rf"(\[{section}\]\n(?:[^\[]*?\n)?{key}=)[^\n]*")
        text, count = pattern.subn(lambda m, v=value: m.group(1) + v, text, count=1)
        assert count == 1, f"{section}/{key} not found"
    path = tmp_path / "cdra.eds"
    path.write_text(text, encoding="utf-8")
    return path


def test_faster_sync_breaks_the_budget(tmp_path: Path) -> None:
    eds = edited_eds(tmp_path, {("1006", "DefaultValue"): "2000"})  # 500 Hz
    budget = busload.compute(eds)
    assert not budget.within_limit
    assert busload.main(["--eds", str(eds)]) == 1


def test_added_pdo_traffic_counts(tmp_path: Path) -> None:
    """TPDO2 every SYNC instead of every second one: the budget sees it."""
    before = busload.compute().bits_per_s
    eds = edited_eds(tmp_path, {("1801sub2", "DefaultValue"): "1"})
    after = busload.compute(eds).bits_per_s
    assert after - before == pytest.approx(3 * 135 * 125)


def test_event_driven_tpdo_without_inhibit_is_unbounded(tmp_path: Path) -> None:
    eds = edited_eds(tmp_path, {("1802sub2", "DefaultValue"): "254"})
    with pytest.raises(busload.UnboundedRateError, match="TPDO3"):
        busload.compute(eds)
    assert busload.main(["--eds", str(eds)]) == 2


def test_event_driven_tpdo_counts_at_its_inhibit_time(tmp_path: Path) -> None:
    eds = edited_eds(tmp_path, {("1802sub2", "DefaultValue"): "254", ("1802sub3", "DefaultValue"): "20"})
    rates = {s.source: s.rate_hz for s in busload.compute(eds).streams}
    assert rates["shoulder TPDO3"] == pytest.approx(500.0)  # 2 ms inhibit time


def test_event_driven_rpdo_is_unbounded(tmp_path: Path) -> None:
    eds = edited_eds(tmp_path, {("1400sub2", "DefaultValue"): "255"})
    with pytest.raises(busload.UnboundedRateError, match="RPDO1"):
        busload.compute(eds)


def test_emcy_without_inhibit_is_unbounded(tmp_path: Path) -> None:
    eds = edited_eds(tmp_path, {("1015", "DefaultValue"): "0"})
    with pytest.raises(busload.UnboundedRateError, match="EMCY"):
        busload.compute(eds)


def test_cli_table_and_json() -> None:
    tool = [sys.executable, "-m", "cdra_protocol.busload"]
    table = subprocess.run(tool, capture_output=True, text=True, check=True).stdout
    assert "47.86%" in table
    assert "within the 60% budget" in table
    out = subprocess.run([*tool, "--json"], capture_output=True, text=True, check=True).stdout
    doc = json.loads(out)
    assert doc["load"] == pytest.approx(0.478575)
    assert len(doc["streams"]) == 27

"""protocol/README.md shows the dictionary and the budget as the tools compute them today."""

from __future__ import annotations

from protocol_testing import PROTOCOL_DIR

from cdra_protocol import busload, od_model, od_table

README = (PROTOCOL_DIR / "README.md").read_text(encoding="utf-8")


def test_object_table_is_current() -> None:
    assert od_table.table(od_model.load_od(1)) in README, "rerun python -m cdra_protocol.od_table into README.md"


def test_budget_table_is_current() -> None:
    assert busload.table(busload.compute()) in README, "rerun python -m cdra_protocol.busload into README.md"


def test_every_object_is_documented() -> None:
    od = od_model.load_od(1)
    for index in od.indices:
        assert f"| 0x{index:04X} | {od[index].name} |" in README

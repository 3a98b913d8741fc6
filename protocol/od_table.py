"""Print the object list of cdra.eds as the Markdown table of protocol/README.md.

The README's table is this script's output (a test checks it), so the documentation
cannot drift from the dictionary.

Usage: python -m cdra_protocol.od_table [--eds FILE]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import canopen
from canopen.objectdictionary import ODArray, ODRecord, ODVariable

from cdra_protocol import od_model

TYPE_NAMES = {
    0x01: "BOOLEAN",
    0x02: "INTEGER8",
    0x03: "INTEGER16",
    0x04: "INTEGER32",
    0x05: "UNSIGNED8",
    0x06: "UNSIGNED16",
    0x07: "UNSIGNED32",
    0x08: "REAL32",
    0x09: "VISIBLE_STRING",
}
STORAGE = {"PERSIST_COMM": "comm", "PERSIST_APP": "app", "RAM": "-", None: "-"}


def _unit(var: ODVariable) -> str:
    factor = getattr(var, "factor", 1) or 1
    unit = getattr(var, "unit", "") or ""
    return f"{factor:g} {unit}".strip() if factor != 1 else unit


def _own_unit(var: ODVariable, shared: bool) -> str:
    """' (unit)' after a record's entry when its entries do not share one unit."""
    return "" if shared or not _unit(var) else f" ({_unit(var)})"


def _entries(obj: ODArray | ODRecord) -> list[ODVariable]:
    return [v for s, v in sorted(obj.subindices.items()) if s > 0]


def row(obj: ODVariable | ODArray | ODRecord) -> str:
    subs = [obj] if isinstance(obj, ODVariable) else _entries(obj)
    units = {_unit(v) for v in subs}
    shared = len(units) == 1  # one unit for the object, else each entry's beside it (a record)
    if isinstance(obj, ODVariable):
        kind, entries = "VAR", TYPE_NAMES[obj.data_type]
    else:
        if isinstance(obj, ODArray):
            kind = "ARRAY"
            entries = f"1..{len(subs)}: {TYPE_NAMES[subs[0].data_type]}"
        else:
            kind = "RECORD"
            entries = "; ".join(f"{v.subindex} {v.name}: {TYPE_NAMES[v.data_type]}{_own_unit(v, shared)}" for v in subs)
    access = "/".join(sorted({v.access_type for v in subs}))
    pdo = "yes" if any(v.pdo_mappable for v in subs) else ""
    unit = ", ".join(sorted(units - {""})) if shared else ""
    storage = STORAGE[subs[0].storage_location if subs[0].storage_location else obj.storage_location]
    return f"| 0x{obj.index:04X} | {obj.name} | {kind} | {entries} | {access} | {pdo} | {unit} | {storage} |"


def table(od: canopen.ObjectDictionary) -> str:
    lines = [
        "| index | name | object | entries: type | access | PDO | unit | stored |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    lines += [row(od[index]) for index in sorted(i for i in od.indices)]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--eds", type=Path, default=od_model.EDS_PATH)
    args = parser.parse_args(argv)
    sys.stdout.write(table(od_model.load_od(1, args.eds)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

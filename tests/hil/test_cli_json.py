"""The --json output of every bus command, pinned: its keys, in their order, and the type of each
value, against the sims. (CliResult.json() checks the bytes are written as cdra always wrote
them.) Scripts parse these objects: a key renamed, dropped or moved is a broken contract."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hil_support import Host, Sims, cdra_cli

IDENTITY = {
    "node": "int",
    "vendor_id": "int",
    "product_code": "int",
    "revision": "int",
    "serial": "int",
    "device_name": "str",
    "hardware_version": "str",
    "software_version": "str",
    "role": "str",
    "label": "str",
    "joint_type": "str",
    "cables": "int",
}
TELEMETRY = {
    "node": "int",
    "statusword": "int|null",
    "state": "str|null",
    "joints": ["float"],
    "lengths": ["float"],
    "tensions": ["float"],
}
BUS = {"interface": "str", "channel": "str|null", "bitrate": "int", "options": {"*": "any"}, "source": "str"}
DRIVE = {"command": "str", "nodes": [{"node": "int", "role": "str", "state": "str", "note": "str"}]}
PARAMETERS = {
    "parameters": [
        {"node": "int", "object": "str", "name": "str", "value": "int|float|str", "unit": "str", "text": "str"}
    ]
}
SHAPES: dict[str, Any] = {
    "scan": {
        "bus": BUS,
        "nodes": [{"node": "int", "nmt_state": "str|null", "identity": IDENTITY, "drive_state": "str|null"}],
    },
    "status": {
        "nodes": [
            {
                "node": "int",
                "role": "str",
                "nmt_state": "str|null",
                "statusword": "int",
                "drive_state": "str|null",
                "flags": ["str"],
                "error_code": "int",
                "error": "str|null",
                "error_register": "int",
                "mode": "int",
                "joints": ["float"],
                "fk_residual": "float",
                "error_history": ["int"],
            }
        ],
        "missing": ["int"],
    },
    "drive": DRIVE,
    "nmt": {"command": "str", "nodes": [{"node": "int", "nmt_state": "str|null"}]},
    "params get": PARAMETERS,
    "params save": {"command": "str", "which": "str", "nodes": ["int"]},
    "params export": {"file": "str", "nodes": ["int"], "parameters": "int"},
    "params import": {
        "file": "str",
        "nodes": [{"node": "int", "parameters": "int", "changed": "int", "saved": "bool"}],
    },
    "params list": {
        "eds": "str",
        "objects": [
            {
                "object": "str",
                "name": "str",
                "type": "str",
                "access": "str",
                "unit": "str",
                "factor": "float",
                "stored": "bool",
            }
        ],
    },
    "move": {
        "node": "int",
        "target": ["float"],
        "joints": ["float"],
        "max_error": "float",
        "lengths": ["float"],
        "tensions": ["float"],
        "state": "str",
        "time_s": "float",
    },
    "monitor": {
        "duration_s": "float",
        "frames": "int",
        "frames_per_s": "float",
        "rates_hz": {"*": "float"},
        "sync_sent": "int",
        "emcy": [
            {
                "node": "int",
                "code": "int",
                "name": "str",
                "register": "int",
                "item": "int",
                "value": "int|float|null",
            }
        ],
        "nodes": [TELEMETRY | {"nmt_state": "str|null"}],
    },
    "sim status": {
        "running": "bool",
        "sim": {
            "interface": "str",
            "channel": "str",
            "clock": "str",
            "runtime_dir": "str",
            "nodes": [{"node": "int", "module": "str", "pid": "int", "log": "str", "storage": "str", "alive": "bool"}],
            "started": "float",
        },
    },
}
LEAF_TYPES = {"int": int, "float": float, "str": str, "bool": bool, "null": type(None)}


def mismatch(value: Any, shape: Any, where: str = "") -> str | None:
    """Where value departs from shape, or None. A shape is a dict (exactly these keys in this
    order; {"*": s}: any keys, each value like s), a one-element list (every element like it) or
    a type name ("int", "str|null", "any"; an int is not a float, a bool not an int)."""
    if isinstance(shape, dict):
        if not isinstance(value, dict):
            return f"{where}: {value!r} is not an object"
        if list(shape) == ["*"]:
            pairs = [(k, shape["*"]) for k in value]
        elif list(value) != list(shape):
            return f"{where}: keys {list(value)}, pinned {list(shape)}"
        else:
            pairs = list(shape.items())
        return next((m for k, s in pairs if (m := mismatch(value[k], s, f"{where}.{k}"))), None)
    if isinstance(shape, list):
        if not isinstance(value, list):
            return f"{where}: {value!r} is not a list"
        return next((m for k, v in enumerate(value) if (m := mismatch(v, shape[0], f"{where}[{k}]"))), None)
    if shape == "any" or any(type(value) is LEAF_TYPES[t] for t in shape.split("|")):
        return None
    return f"{where}: {value!r} is not {shape}"


def pinned(command: str, doc: Any) -> None:
    assert mismatch(doc, SHAPES[command]) is None, (command, mismatch(doc, SHAPES[command]))


def test_mismatch_tells_where() -> None:
    assert mismatch({"a": 1, "b": [0.5]}, {"a": "int", "b": ["float"]}) is None
    assert mismatch({"b": [0.5], "a": 1}, {"a": "int", "b": ["float"]}) == ": keys ['b', 'a'], pinned ['a', 'b']"
    assert mismatch({"a": True}, {"a": "int"}) == ".a: True is not int"
    assert mismatch({"r": {"0x080": 250}}, {"r": {"*": "float"}}) == ".r.0x080: 250 is not float"


def test_every_bus_command(clean: Host, sims: Sims, tmp_path: Path) -> None:
    t = clean.transport
    bus = t.bus_args

    def doc(*args: str) -> Any:
        return cdra_cli(*args, *bus, "--json").json()

    scan = doc("scan", "--window", repr(t.wall(0.3) + t.margin_s))
    pinned("scan", scan)
    assert scan["nodes"], scan
    status = doc("status")
    pinned("status", status)
    assert len(status["nodes"]) == 3
    pinned("nmt", doc("nmt", "start", "--node", "wrist"))
    pinned("nmt", doc("nmt", "preop"))
    for command in ("reset", "quickstop", "disable"):
        pinned("drive", doc(command, "--node", "wrist"))
    pinned("params get", doc("params", "get", "Cable actuation unit", "--node", "elbow"))
    pinned("params get", doc("params", "get", "Module label", "--node", "elbow", "--raw"))
    pinned("params get", doc("params", "set", "Position Kd", "0.25", "--node", "wrist"))
    pinned("params save", doc("params", "restore", "--node", "wrist"))
    backup = tmp_path / "wrist.yaml"
    pinned("params export", doc("params", "export", str(backup), "--node", "wrist"))
    pinned("params import", doc("params", "import", str(backup), "--node", "wrist"))
    pinned("params list", cdra_cli("params", "list", "--json").json())
    pinned("sim status", cdra_cli("sim", "status", "--runtime-dir", str(sims.folder), "--json").json())
    assert cdra_cli("sim", "status", "--runtime-dir", str(tmp_path), "--json").json() == {"running": False, "sim": None}
    duration = t.wall(0.3)
    monitor = doc("monitor", "--start", "--duration", repr(duration), "--interval", repr(duration / 2))
    pinned("monitor", monitor)
    assert monitor["rates_hz"] and monitor["nodes"][0]["joints"], monitor
    cdra_cli("nmt", "preop", *bus)
    cdra_cli("params", "restore", "--node", "wrist", *bus)
    cdra_cli("nmt", "reset", "--node", "wrist", *bus)


def test_enable_and_move(clean: Host, sims: Sims) -> None:
    """The drive commands' and move's objects (apart: they power the module, see settle)."""
    h, t = clean, clean.transport
    sims.power_cycle(2, h.arm)
    h.dirty.add(2)
    pinned("drive", cdra_cli("enable", "--node", "elbow", *t.bus_args, "--json").json())
    move = ["move", "--module", "elbow", "--angles", "0.1", "--sync-period", repr(t.wall(0.004))]
    pinned("move", cdra_cli(*move, "--timeout", repr(t.wall(5.0)), *t.bus_args, "--json").json())

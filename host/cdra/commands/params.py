"""`cdra params get|set|save|restore|export|import|list`: parameters by EDS name (docs/bus.md)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, TextIO

import yaml

from cdra.bus import ArmBus, ModuleNode, params, protocol
from cdra.bus.errors import ParameterError
from cdra.commands.common import (
    add_command,
    json_option,
    node_option,
    one_line,
    open_bus,
    progress,
    show,
    table,
    targets,
    write_json,
)

SUBCOMMANDS = "{get,set,save,restore,export,import,list}"


def register(sub: Any) -> None:
    p = add_command(
        sub,
        "params",
        "parameters by EDS name or 0xINDEX:SUB: get, set, save, restore, export, import, list",
        _params,
        bus=False,
    )
    psub = p.add_subparsers(dest="params_command", required=True, metavar=SUBCOMMANDS)
    p_get = add_command(psub, "get", "read parameters (a record's name reads all its entries)")
    p_get.add_argument("name", metavar="NAME", help="an EDS name ('Drum radius'), 'Object[sub]' or 0xINDEX:SUB")
    p_set = add_command(psub, "set", "write one parameter (not saved until 'params save')")
    p_set.add_argument("name", metavar="NAME")
    p_set.add_argument("value", metavar="VALUE", help="in the parameter's unit (integers also 0x...)")
    for q in (p_get, p_set):
        q.add_argument("--raw", action="store_true", help="the stored integer, not the value in its unit")
    p_save = add_command(psub, "save", "store the parameters in the node's non-volatile memory (Store parameters)")
    p_restore = add_command(
        psub, "restore", "restore the factory defaults at the next reset (Restore default parameters)"
    )
    for q in (p_save, p_restore):
        q.add_argument("which", nargs="?", default="all", choices=["all", "communication", "application"])
    p_export = add_command(psub, "export", "back up every stored parameter as YAML (FILE '-': stdout)")
    p_export.add_argument("file", metavar="FILE")
    p_import = add_command(psub, "import", "write the parameters of a backup back")
    p_import.add_argument("file", metavar="FILE")
    p_import.add_argument("--save", action="store_true", help="then store them (Store parameters)")
    for q in (p_get, p_set, p_save, p_restore, p_export, p_import):
        node_option(q)
    json_option(add_command(psub, "list", "every object of the EDS (no bus needed)", bus=False))


def _params(args: argparse.Namespace, stdout: TextIO) -> int:
    if args.params_command == "list":
        return _list(args, stdout)
    doc = _read_backup(args.file) if args.params_command == "import" else None
    with open_bus(args) as arm:
        if args.params_command in ("get", "set"):
            return _get_set(arm, args, stdout)
        if args.params_command in ("save", "restore"):
            return _save_restore(arm, args, stdout)
        if args.params_command == "export":
            return _export(arm, args, stdout)
        return _import(arm, args, doc, stdout)


def _list(args: argparse.Namespace, stdout: TextIO) -> int:
    index = params.ParameterIndex(protocol.object_dictionary(1))
    entries = [
        {
            "object": params.address(v),
            "name": params.full_name(v),
            "type": params.type_name(v),
            "access": v.access_type,
            "unit": v.unit or "",
            "factor": float(v.factor or 1),
            "stored": v.storage_location in params.STORED,
        }
        for v in index.all
    ]
    if args.json:
        write_json(stdout, {"eds": str(protocol.eds_path()), "objects": entries})
        return 0
    rows = [
        [
            e["object"],
            e["name"],
            e["type"],
            e["access"],
            e["unit"] if e["factor"] == 1 else f"{e['factor']:g} {e['unit']}",
            "yes" if e["stored"] else "",
        ]
        for e in entries
    ]
    show(stdout, table(["object", "name", "type", "access", "unit", "stored"], rows))
    return 0


def _get_set(arm: ArmBus, args: argparse.Namespace, stdout: TextIO) -> int:
    out = []
    for node in targets(arm, args):
        if args.params_command == "set":
            var = node.params.variable(args.name)
            node.set_raw(var, params.parse_value(var, args.value, args.raw))
            variables = [var]
        else:
            variables = node.params.lookup(args.name)
        for var in variables:
            raw = node.get_raw(var)
            out.append(
                {
                    "node": node.id,
                    "object": params.address(var),
                    "name": params.full_name(var),
                    "value": raw if args.raw else params.physical(var, raw),
                    "unit": "" if args.raw else (var.unit or ""),
                    "text": params.format_value(var, raw, args.raw),
                }
            )
    if args.json:
        for e in out:
            if isinstance(e["value"], bytes):
                e["value"] = e["value"].hex()
        write_json(stdout, {"parameters": out})
        return 0
    rows = [[str(e["node"]), e["object"], e["name"], e["text"]] for e in out]
    show(stdout, table(["node", "object", "name", "value"], rows))
    return 0


def _save_restore(arm: ArmBus, args: argparse.Namespace, stdout: TextIO) -> int:
    save = args.params_command == "save"
    done = []
    for node in targets(arm, args):
        (node.save if save else node.restore_defaults)(args.which)
        done.append(node.id)
    if args.json:
        write_json(stdout, {"command": args.params_command, "which": args.which, "nodes": done})
    else:
        verb = "saved" if save else "factory defaults at the next reset"
        show(stdout, *(f"node {n}: {args.which} parameters {verb}" for n in done))
    return 0


def _node_backup(node: ModuleNode, bar: Any) -> dict[str, Any]:
    ident = node.identity()
    stored = node.params.stored()
    task = bar.add_task(f"reading node {node.id}", total=len(stored), note="")
    entries = []
    for v in stored:
        entries.append(params.ParamEntry(v, node.get_raw(v)).to_yaml())
        bar.advance(task)
    return {
        "node": node.id,
        "role": node.role_name,
        "identity": {
            "vendor_id": ident.vendor_id,
            "product_code": ident.product_code,
            "revision": ident.revision,
            "serial": ident.serial,
            "software_version": ident.software_version,
        },
        "parameters": entries,
    }


def _export(arm: ArmBus, args: argparse.Namespace, stdout: TextIO) -> int:
    with progress() as bar:  # some hundred SDO uploads per node
        nodes = [_node_backup(n, bar) for n in targets(arm, args)]
    text = "# cdra parameter backup: `cdra params import FILE` writes it back (docs/bus.md)\n"
    text += yaml.safe_dump(params.backup_document(nodes), sort_keys=False, allow_unicode=True, width=120)
    count = sum(len(n["parameters"]) for n in nodes)
    if args.file == "-":
        stdout.write(text)
        return 0
    Path(args.file).write_text(text, encoding="utf-8")
    if args.json:
        write_json(stdout, {"file": args.file, "nodes": [n["node"] for n in nodes], "parameters": count})
    else:
        show(stdout, f"{args.file}: {count} parameters of node {', '.join(str(n['node']) for n in nodes)}")
    return 0


def _read_backup(path: str) -> Any:
    try:
        text = sys.stdin.read() if path == "-" else Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise ParameterError(f"{path}: {e.strerror}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ParameterError(f"{path}: not valid YAML ({one_line(e)})") from None


def _import(arm: ArmBus, args: argparse.Namespace, doc: Any, stdout: TextIO) -> int:
    entries = params.parse_backup(doc, args.file)
    if args.node:
        chosen_nodes = targets(arm, args)
        if len(chosen_nodes) != 1:
            raise ParameterError("params import: give at most one --node")
        target = chosen_nodes[0]
        chosen = [e for e in entries if e["node"] == target.id] or (entries if len(entries) == 1 else [])
        if not chosen:
            raise ParameterError(f"{args.file}: no parameters of node {target.id} (and more than one node in it)")
        plan = [(target, chosen[0])]
    else:
        plan = [(arm.node(e["node"]), e) for e in entries]
    checked = [(node, params.backup_entries(node.params, e["parameters"], args.file)) for node, e in plan]
    report = []
    with progress() as bar:  # reads every parameter, writes those that differ
        task = bar.add_task("writing", total=len(checked), note="")
        for node, values in checked:
            bar.update(task, note=f"node {node.id}")
            node.ping()
            changed = node.apply(values)
            if args.save:
                node.save()
            report.append({"node": node.id, "parameters": len(values), "changed": changed, "saved": bool(args.save)})
            bar.advance(task)
    if args.json:
        write_json(stdout, {"file": args.file, "nodes": report})
    else:
        show(
            stdout,
            *(
                f"node {r['node']}: {r['parameters']} parameters restored, {r['changed']} changed"
                + (", saved" if r["saved"] else "")
                for r in report
            ),
        )
    return 0

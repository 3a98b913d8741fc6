"""Generates the firmware's C++ object dictionary from an EDS file.

protocol/cdra.eds is the one declaration of the object dictionary; this turns
it into a header and a source for the CANopen node (firmware/canopen):

- `Storage`, a struct with one named field per sub-object (the application's
  typed access: `values.cable_length[0]` is 0x2200 sub 1, `values.loop_gains.
  position_kp` is 0x2050 sub 1; a VAR is a field, an ARRAY a `<name>_count`
  field plus an array of sub 1..n, a RECORD a nested struct);
- `kDefaults`, a Storage holding every EDS DefaultValue ("$NODEID+x" stored
  as x; the node adds its id);
- `kEntries`, the table of cdra::canopen::OdEntry sorted by (index,
  subindex): type, access, PDO-mappable, persist-on-store, node-id-relative
  and limit flags, size, offset into Storage (and into kDefaults), limits;
- `kTable`, the OdTable over them, with the persisted image's size and a
  hash of its layout;
- `k<Name>Index` constants, and `Dictionary`, one node's values bound to the
  table.

The file is read with the `canopen` package, as the host reads it, so both
see the same dictionary; raw keys it does not keep (LowLimit/HighLimit of
REAL32, $NODEID defaults) are read with configparser from the same file.
Everything the firmware relies on is checked here, at build time: supported
types, unique names, the static PDO mappings, and StorageLocation matching
the areas 0x1010 sub 2 (PERSIST_COMM: 0x1000-0x1FFF) and sub 3 (PERSIST_APP:
0x2000-0x9FFF) store.

Usage: python -m cdra_protocol.gen_od_cpp EDS OUT_DIR NAME NAMESPACE
  writes OUT_DIR/cdra/canopen/generated/NAME.h and NAME.cc.
"""

from __future__ import annotations

import configparser
import math
import re
import sys
import zlib
from dataclasses import dataclass
from pathlib import Path

import canopen
from canopen.objectdictionary import ODArray, ODRecord, ODVariable

from cdra_protocol.generated_file import write_if_changed

# CiA 301 data type -> (C++ type, size, struct format, enum name).
TYPES = {
    0x01: ("uint8_t", 1, "<B", "kBoolean"),
    0x02: ("int8_t", 1, "<b", "kInteger8"),
    0x03: ("int16_t", 2, "<h", "kInteger16"),
    0x04: ("int32_t", 4, "<i", "kInteger32"),
    0x05: ("uint8_t", 1, "<B", "kUnsigned8"),
    0x06: ("uint16_t", 2, "<H", "kUnsigned16"),
    0x07: ("uint32_t", 4, "<I", "kUnsigned32"),
    0x08: ("float", 4, "<f", "kReal32"),
    0x09: ("char", None, None, "kVisibleString"),
    0x0A: ("uint8_t", None, None, "kOctetString"),
    0x11: ("double", 8, "<d", "kReal64"),
    0x15: ("int64_t", 8, "<q", "kInteger64"),
    0x1B: ("uint64_t", 8, "<Q", "kUnsigned64"),
}
FLOATS = {0x08, 0x11}
STRINGS = {0x09, 0x0A}
UNSIGNED = {0x05, 0x06, 0x07, 0x1B}
READABLE = {"ro", "rw", "rwr", "rww", "const"}
WRITABLE = {"wo", "rw", "rwr", "rww"}

MAX_VALUE_SIZE = 256  # OdTransferHandler::kMaxValueSize
MAX_PDOS = 8  # Node::kMaxPdos
MAX_CONSUMERS = 8  # HeartbeatConsumer::kMaxMonitored
RPDO_COMM, RPDO_MAP, TPDO_COMM, TPDO_MAP = 0x1400, 0x1600, 0x1800, 0x1A00
STORE_SUBS = {0, 1, 2, 3}  # 0x1010/0x1011: all, communication, application
PERSIST_AREAS = {"PERSIST_COMM": (0x1000, 0x1FFF), "PERSIST_APP": (0x2000, 0x9FFF)}


class EdsError(Exception):
    pass


@dataclass
class Entry:
    index: int
    subindex: int
    var: ODVariable
    field: str  # C++ member designator within Storage, e.g. "loop_gains.position_kp"
    size: int
    raw: configparser.SectionProxy

    @property
    def type(self) -> int:
        return self.var.data_type

    @property
    def readable(self) -> bool:
        return self.var.access_type in READABLE

    @property
    def writable(self) -> bool:
        return self.var.access_type in WRITABLE

    @property
    def persist(self) -> bool:
        location = (self.var.storage_location or "").upper()
        return location.startswith("PERSIST") and self.writable

    @property
    def relative(self) -> bool:
        return "$NODEID" in (self.var.default_raw or "").upper()


def identifier(name: str) -> str:
    """'COB-ID used by RPDO' -> 'cob_id_used_by_rpdo'."""
    words = re.findall(r"[A-Za-z0-9]+", name)
    text = "_".join(w.lower() for w in words)
    if not text or text[0].isdigit():
        text = "o_" + text
    return text


def type_name(name: str) -> str:
    """'COB-ID SYNC' -> 'CobIdSync'."""
    return "".join(w.capitalize() for w in re.findall(r"[A-Za-z0-9]+", name))


def section(raw: configparser.RawConfigParser, index: int, subindex: int | None):
    names = [f"{index:04X}"] if subindex is None else [f"{index:04X}sub{subindex:X}"]
    names += [n.lower() for n in names]
    for n in names:
        if raw.has_section(n):
            return raw[n]
    raise EdsError(f"0x{index:04X}: no section for sub-index {subindex}")


def string_size(var: ODVariable, raw: configparser.SectionProxy) -> int:
    """A string's capacity: StringLengthMin (CANopenNode's key), else the
    "Capacity N bytes" the Description states, else the default's length."""
    default = default_bytes(var)
    if "StringLengthMin" in raw:
        return max(int(raw["StringLengthMin"], 0), len(default))
    m = re.search(r"[Cc]apacity (\d+) bytes", raw.get("Description", ""))
    if m:
        return max(int(m.group(1)), len(default))
    if var.access_type in WRITABLE and not default:
        raise EdsError(f"{var.name}: a writable string needs StringLengthMin")
    return len(default)


def default_bytes(var: ODVariable) -> bytes:
    text = var.default_raw or ""
    if var.data_type == 0x09:
        return text.encode("ascii")
    return bytes.fromhex(text)


def default_number(var: ODVariable) -> int | float:
    text = (var.default_raw or "0").strip() or "0"
    if var.data_type in FLOATS:
        return float(text)
    # "$NODEID+0x180" (either order): the constant part; the node adds its id.
    text = re.sub(r"\+?\$NODEID\+?", "", text.replace(" ", ""), flags=re.I)
    value = int(text or "0", 0)
    _, size, fmt, _ = TYPES[var.data_type]
    if fmt[1].islower() and value >= 1 << (8 * size - 1):
        value -= 1 << (8 * size)  # signed given in hex, two's complement
    return value


def limit(raw: configparser.SectionProxy, key: str, var: ODVariable) -> int | float | None:
    if key not in raw or not raw[key].strip():
        return None
    text = raw[key].strip()
    if var.data_type in FLOATS:
        return float(text)
    value = int(text, 0)
    _, size, fmt, _ = TYPES[var.data_type]
    if fmt[1].islower() and value >= 1 << (8 * size - 1):
        value -= 1 << (8 * size)
    return value


def cpp_number(value: int | float, data_type: int) -> str:
    if data_type in FLOATS:
        ctype, suffix = ("float", "f") if data_type == 0x08 else ("double", "")
        if math.isinf(value):
            return f"{'-' if value < 0 else ''}std::numeric_limits<{ctype}>::infinity()"
        return f"{float(value)!r}{suffix}"
    ctype = TYPES[data_type][0]
    if ctype == "int64_t":
        return f"INT64_C({value})" if value != -(1 << 63) else "INT64_MIN"
    if ctype == "uint64_t":
        return f"UINT64_C({value})"
    if ctype == "int32_t" and value == -(1 << 31):
        return "INT32_MIN"
    if ctype.startswith("u"):
        return f"{value:#x}u" if value > 0xFFFF else f"{value}u"
    return str(value)


def type_bounds(data_type: int) -> tuple[int | float, int | float]:
    if data_type in FLOATS:
        return -math.inf, math.inf
    if data_type == 0x01:
        return 0, 1
    _, size, fmt, _ = TYPES[data_type]
    if fmt[1].islower():
        return -(1 << (8 * size - 1)), (1 << (8 * size - 1)) - 1
    return 0, (1 << (8 * size)) - 1


class Model:
    """The EDS as the generator needs it: entries, and the C++ layout."""

    def __init__(self, eds: Path):
        self.od = canopen.import_od(str(eds))
        self.raw = configparser.RawConfigParser(inline_comment_prefixes=(";",))
        self.raw.optionxform = str
        self.raw.read(eds, encoding="utf-8")
        self.entries: list[Entry] = []
        self.members: list[str] = []  # lines of struct Storage
        self.records: list[str] = []  # nested struct definitions
        self.record_types: set[str] = set()
        self.defaults: list[str] = []  # initialisers, in member order
        self.index_names: list[tuple[str, int]] = []
        self._build()
        self.entries.sort(key=lambda e: (e.index, e.subindex))
        self._check()

    # Layout -----------------------------------------------------------

    def _build(self) -> None:
        used: set[str] = set()
        for obj in sorted(self.od.values(), key=lambda o: o.index):
            name = identifier(obj.name)
            if name in used:
                name = f"{name}_{obj.index:04x}"
            used.add(name)
            self.index_names.append((type_name(obj.name), obj.index))
            if isinstance(obj, ODVariable):
                self._add_var(obj, name, name, f"0x{obj.index:04X}")
            elif isinstance(obj, ODArray):
                self._add_array(obj, name)
            elif isinstance(obj, ODRecord):
                self._add_record(obj, name)

    def _var_decl(self, var: ODVariable, name: str) -> tuple[str, int]:
        if var.data_type not in TYPES:
            raise EdsError(f"0x{var.index:04X} sub {var.subindex}: data type 0x{var.data_type:02X} not supported")
        ctype, size, _, _ = TYPES[var.data_type]
        raw = self._raw(var)
        if var.data_type in STRINGS:
            size = string_size(var, raw)
            if size == 0:
                raise EdsError(f"{var.name}: empty string object")
            return f"{ctype} {name}[{size}];", size
        return f"{ctype} {name};", size

    def _raw(self, var: ODVariable) -> configparser.SectionProxy:
        obj = self.od[var.index]
        return section(self.raw, var.index, None if obj is var else var.subindex)

    def _default_init(self, var: ODVariable, size: int) -> str:
        if var.data_type in STRINGS:
            data = default_bytes(var)
            return "{" + ", ".join(str(b) for b in data) + "}" if data else "{}"
        return cpp_number(default_number(var), var.data_type)

    def _add_var(
        self,
        var: ODVariable,
        member: str,
        field: str,
        comment: str,
        lines: list[str] | None = None,
        inits: list[str] | None = None,
    ) -> None:
        decl, size = self._var_decl(var, member)
        (self.members if lines is None else lines).append(f"{decl}  // {comment} {var.name}")
        (self.defaults if inits is None else inits).append(self._default_init(var, size))
        self.entries.append(Entry(var.index, var.subindex, var, field, size, self._raw(var)))

    def _add_array(self, obj: ODArray, name: str) -> None:
        subs = sorted(obj.subindices.values(), key=lambda v: v.subindex)
        if not subs or subs[0].subindex != 0:
            raise EdsError(f"0x{obj.index:04X}: an ARRAY needs sub-index 0")
        items = subs[1:]
        if [v.subindex for v in items] != list(range(1, len(items) + 1)):
            raise EdsError(f"0x{obj.index:04X}: ARRAY sub-indices must be 1..n")
        if len({(v.data_type, self._var_decl(v, "x")[1]) for v in items}) > 1:
            raise EdsError(f"0x{obj.index:04X}: ARRAY elements must share one type")
        self._add_var(subs[0], f"{name}_count", f"{name}_count", f"0x{obj.index:04X} sub 0")
        if not items:
            return
        ctype = TYPES[items[0].data_type][0]
        size = self._var_decl(items[0], "x")[1]
        dims = f"[{len(items)}]" + (f"[{size}]" if items[0].data_type in STRINGS else "")
        self.members.append(f"{ctype} {name}{dims};  // 0x{obj.index:04X} sub 1..{len(items)} {obj.name}")
        self.defaults.append("{" + ", ".join(self._default_init(v, size) for v in items) + "}")
        for i, v in enumerate(items):
            self.entries.append(Entry(v.index, v.subindex, v, f"{name}[{i}]", size, self._raw(v)))

    def _add_record(self, obj: ODRecord, name: str) -> None:
        tname = type_name(obj.name)
        if tname in self.record_types:
            tname = f"{tname}{obj.index:04X}"
        self.record_types.add(tname)
        lines: list[str] = []
        inits: list[str] = []
        used: set[str] = set()
        for v in sorted(obj.subindices.values(), key=lambda v: v.subindex):
            member = identifier(v.name)
            if member in used:
                member = f"{member}_{v.subindex}"
            used.add(member)
            self._add_var(v, member, f"{name}.{member}", f"sub {v.subindex}", lines, inits)
        body = "\n".join("  " + line for line in lines)
        self.records.append(f"struct {tname} {{  // 0x{obj.index:04X} {obj.name}\n{body}\n}};")
        self.members.append(f"{tname} {name};  // 0x{obj.index:04X}")
        self.defaults.append("{" + ", ".join(inits) + "}")

    # Checks -------------------------------------------------------------

    def find(self, index: int, subindex: int) -> Entry | None:
        for e in self.entries:
            if e.index == index and e.subindex == subindex:
                return e
        return None

    def _check(self) -> None:
        for e in self.entries:
            where = f"0x{e.index:04X} sub {e.subindex}"
            if e.var.access_type not in READABLE | WRITABLE:
                raise EdsError(f"{where}: AccessType {e.var.access_type!r}")
            if e.size > MAX_VALUE_SIZE:
                raise EdsError(f"{where}: {e.size} bytes, more than {MAX_VALUE_SIZE}")
            location = (e.var.storage_location or "").upper()
            if e.persist:
                if location not in PERSIST_AREAS:
                    raise EdsError(f"{where}: StorageLocation {location}")
                lo, hi = PERSIST_AREAS[location]
                if not lo <= e.index <= hi:
                    raise EdsError(f"{where}: {location} outside 0x{lo:04X}-0x{hi:04X}")
            if e.relative and e.type not in UNSIGNED:
                raise EdsError(f"{where}: $NODEID in a default that is not unsigned")
            if e.index in (0x1010, 0x1011) and e.subindex not in STORE_SUBS:
                raise EdsError(f"{where}: only sub-indices 1-3 (all, comm, app) are served")
        self._check_pdos(RPDO_COMM, RPDO_MAP, receive=True)
        self._check_pdos(TPDO_COMM, TPDO_MAP, receive=False)
        consumers = [e for e in self.entries if e.index == 0x1016 and e.subindex > 0]
        if len(consumers) > MAX_CONSUMERS:
            raise EdsError(f"0x1016: at most {MAX_CONSUMERS} consumers")

    def _check_pdos(self, comm: int, mapping: int, receive: bool) -> None:
        # PDOs keep their numbers (cdra has RPDO1 and RPDO4); the firmware's slots go to the highest.
        present = sorted(i - comm for i in self.od if comm <= i < comm + 0x200)
        if present and present[-1] >= MAX_PDOS:
            raise EdsError(f"0x{comm:04X}: PDOs must be numbered 1..{MAX_PDOS}")
        for n in present:
            count = self.find(mapping + n, 0)
            if count is None:
                raise EdsError(f"0x{mapping + n:04X}: missing mapping")
            total = 0
            for sub in range(1, default_number(count.var) + 1):
                m = self.find(mapping + n, sub)
                if m is None:
                    raise EdsError(f"0x{mapping + n:04X} sub {sub}: missing")
                value = default_number(m.var)
                index, subindex, bits = value >> 16, (value >> 8) & 0xFF, value & 0xFF
                total += bits
                if receive and 0x0002 <= index <= 0x0007:
                    continue  # dummy mapping
                target = self.find(index, subindex)
                where = f"0x{mapping + n:04X} sub {sub} -> 0x{index:04X} sub {subindex}"
                if target is None or not target.var.pdo_mappable:
                    raise EdsError(f"{where}: not a PDO-mappable object")
                if bits != 8 * target.size:
                    raise EdsError(f"{where}: {bits} bits for a {target.size}-byte object")
                if not (target.writable if receive else target.readable):
                    raise EdsError(f"{where}: not {'writable' if receive else 'readable'}")
            if total > 64:
                raise EdsError(f"0x{mapping + n:04X}: {total} bits, more than 64")

    # Output ---------------------------------------------------------------

    def persisted(self) -> list[Entry]:
        return [e for e in self.entries if e.persist]

    def layout_hash(self) -> int:
        text = ";".join(f"{e.index:04X}.{e.subindex}:{e.type}:{e.size}" for e in self.persisted())
        return zlib.crc32(text.encode("ascii"))

    def limits(self, e: Entry) -> tuple[int | float, int | float] | None:
        lo = limit(e.raw, "LowLimit", e.var)
        hi = limit(e.raw, "HighLimit", e.var)
        if e.type == 0x01:  # BOOLEAN is 0 or 1 in its byte
            lo, hi = (0 if lo is None else lo), (1 if hi is None else hi)
        if lo is None and hi is None:
            return None
        tlo, thi = type_bounds(e.type)
        return (tlo if lo is None else lo), (thi if hi is None else hi)


def flags(model: Model, e: Entry) -> str:
    names = []
    if e.readable:
        names.append("kOdReadable")
    if e.writable:
        names.append("kOdWritable")
    if e.var.pdo_mappable:
        names.append("kOdPdoMappable")
    if e.persist:
        names.append("kOdPersist")
    if e.relative:
        names.append("kOdNodeIdRelative")
    if model.limits(e) is not None:
        names.append("kOdHasLimits")
    return " | ".join(names) if names else "0"


def header(model: Model, name: str, namespace: str) -> str:
    guard = f"CDRA_CANOPEN_GENERATED_{name.upper()}_H_"
    image_size = 4 + sum(e.size for e in model.persisted())
    consts = "\n".join(f"inline constexpr uint16_t k{n}Index = 0x{i:04X};" for n, i in model.index_names)
    records = "\n\n".join(model.records)
    members = "\n".join("  " + m for m in model.members)
    return f"""// Generated by protocol/gen_od_cpp.py from the EDS; do not edit.
#ifndef {guard}
#define {guard}

#include <cstddef>
#include <cstdint>

#include "cdra/canopen/object_dictionary.h"
#include "cdra/canopen/od_entry.h"

namespace {namespace} {{

{consts}

{records}

// Every value of the dictionary, one named field per sub-object.
struct Storage {{
{members}
}};

extern const Storage kDefaults;
inline constexpr size_t kEntryCount = {len(model.entries)};
inline constexpr size_t kImageSize = {image_size};
extern const ::cdra::canopen::OdEntry kEntries[kEntryCount];
extern const ::cdra::canopen::OdTable kTable;

// One node's object dictionary: its values, and the table over them.
class Dictionary {{
 public:
  Dictionary() : od_(kTable, &values_, image_) {{}}
  Dictionary(const Dictionary&) = delete;
  Dictionary& operator=(const Dictionary&) = delete;

  Storage& values() {{ return values_; }}
  const Storage& values() const {{ return values_; }}
  ::cdra::canopen::ObjectDictionary& od() {{ return od_; }}

 private:
  Storage values_ = kDefaults;
  uint8_t image_[kImageSize] = {{}};
  ::cdra::canopen::ObjectDictionary od_;
}};

}}  // namespace {namespace}

#endif  // {guard}
"""


def source(model: Model, name: str, namespace: str) -> str:
    limits_lines = []
    rows = []
    for e in model.entries:
        lim = model.limits(e)
        ref = "nullptr"
        if lim is not None:
            lname = f"kLimits{e.index:04X}_{e.subindex}"
            ctype = TYPES[e.type][0]
            limits_lines.append(
                f"constexpr {ctype} {lname}[2] = {{{cpp_number(lim[0], e.type)}, {cpp_number(lim[1], e.type)}}};"
            )
            ref = lname
        rows.append(
            f"    {{0x{e.index:04X}, {e.subindex}, DataType::{TYPES[e.type][3]}, "
            f"{flags(model, e)}, {e.size}, offsetof(Storage, {e.field}), {ref}}},"
        )
    defaults = ",\n    ".join(model.defaults)
    limits_text = "\n".join(limits_lines)
    table = "\n".join(rows)
    return f"""// Generated by protocol/gen_od_cpp.py from the EDS; do not edit.
#include "cdra/canopen/generated/{name}.h"

#include <limits>

namespace {namespace} {{
namespace {{

using ::cdra::canopen::DataType;
using ::cdra::canopen::kOdHasLimits;
using ::cdra::canopen::kOdNodeIdRelative;
using ::cdra::canopen::kOdPdoMappable;
using ::cdra::canopen::kOdPersist;
using ::cdra::canopen::kOdReadable;
using ::cdra::canopen::kOdWritable;

static_assert(sizeof(Storage) <= 0xFFFF, "offsets are 16-bit");

{limits_text}

}}  // namespace

const Storage kDefaults = {{
    {defaults}}};

const ::cdra::canopen::OdEntry kEntries[kEntryCount] = {{
{table}
}};

const ::cdra::canopen::OdTable kTable = {{
    kEntries, kEntryCount, &kDefaults, sizeof(Storage), kImageSize,
    0x{model.layout_hash():08X}u}};

}}  // namespace {namespace}
"""


def main(argv: list[str]) -> int:
    if len(argv) != 5:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    eds, out_dir, name, namespace = Path(argv[1]), Path(argv[2]), argv[3], argv[4]
    try:
        model = Model(eds)
    except EdsError as e:
        print(f"{eds}: {e}", file=sys.stderr)
        return 1
    base = out_dir / "cdra" / "canopen" / "generated"
    write_if_changed(base / f"{name}.h", header(model, name, namespace))
    write_if_changed(base / f"{name}.cc", source(model, name, namespace))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env python3
"""Generates a C++ header holding an arm file's geometry and masses as ArmGeometry<T>.

The arm file (arm/prototype_arm.yaml by default) is the one
declaration of the prototype's geometry; this turns it into
`cdra::generated::<Name>Arm<T>()` for the C++ tests and the firmware.
Usage: gen_arm_header.py ARM_FILE OUTPUT_HEADER FUNCTION_NAME
"""

from __future__ import annotations

import sys
from pathlib import Path

from cpp_header import header_text, write_if_changed

from cdra_arm import arm_file


def lit(x: float) -> str:
    return f"T({x!r})"


def vec(v) -> str:
    return "Vec3<T>(" + ", ".join(lit(x) for x in v) + ")"


def mat(r) -> str:
    return "(Mat3<T>() << " + ", ".join(lit(x) for row in r for x in row) + ").finished()"


def transform(t, target: str) -> list[str]:
    return [f"  {target}.R = {mat(t.rotation)};", f"  {target}.p = {vec(t.translation)};"]


def module_lines(index: int, m) -> list[str]:
    g = f"a.module[{index}]"
    kind = "kSpherical" if m.joint == "spherical" else "kRevolute"
    out = [f"  // {m.name}", f"  {g}.type = JointType::{kind};"]
    out += [f"  {g}.base.resize(3, {len(m.base)});", f"  {g}.platform.resize(3, {len(m.platform)});"]
    for i, (b, p) in enumerate(zip(m.base, m.platform, strict=True)):
        out.append(f"  {g}.base.col({i}) = {vec(b)};")
        out.append(f"  {g}.platform.col({i}) = {vec(p)};")
    out.append(f"  {g}.limits.lower = {vec(m.lower)};")
    out.append(f"  {g}.limits.upper = {vec(m.upper)};")
    out += transform(m.mount, f"a.mount[{index}]")
    out.append(f"  a.link[{index}].kg = {lit(m.mass.kg)};")
    out.append(f"  a.link[{index}].com = {vec(m.mass.com)};")
    return out


def main() -> int:
    arm_path, out_path, fn = sys.argv[1], Path(sys.argv[2]), sys.argv[3]
    try:
        spec = arm_file.load(arm_path)
    except arm_file.ArmFileError as e:
        print(f"gen_arm_header: {e}", file=sys.stderr)
        return 2
    body = ["template <typename T>", f"inline ArmGeometry<T> {fn}() {{", "  ArmGeometry<T> a;"]
    for i, name in enumerate(arm_file.MODULE_NAMES):
        body += module_lines(i, spec.modules[name])
    body += transform(spec.tool, "a.tool")
    body.append(f"  a.gravity = {vec(spec.gravity)};")
    body += ["  return a;", "}"]
    usings = [f"using core::{name};" for name in ("ArmGeometry", "JointType", "Mat3", "Vec3")]
    text = header_text(
        "tools/gen_arm_header.py",
        Path(arm_path),
        spec.name,
        out_path,
        ["cdra/core/arm_geometry.h"],
        [*usings, "", *body],
    )
    write_if_changed(out_path, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Writes a cdra-sim truth file (boards/sim/README.md) from an arm file.

The truth file gives the simulated plant its TRUE geometry, joint limits (where its joint stops
are), link masses and gravity (`cdra-sim --truth FILE`), while the firmware keeps its nominal
parameters. Usage:

    arm_to_truth.py [ARM_FILE] [-o OUT]

ARM_FILE defaults to the thesis prototype (arm/prototype_arm.yaml); the output goes to stdout unless
-o is given. The arm file is read and validated by the arm package (cdra_arm, arm/), which needs
no build of the host package.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cdra_arm import arm_file

FORMAT = "cdra-sim-truth/2"


def _numbers(values) -> str:
    return " ".join(repr(float(x)) for x in values)


def truth_text(arm) -> str:
    """The truth file of an ArmSpec (points in mm relative to each module's joint centre, limits in
    rad, masses in kg with their centres of mass in mm in the platform frame, gravity in m/s^2)."""
    lines = [f"# cdra-sim truth file from {arm.source or arm.name}", f"format {FORMAT}"]
    lines.append(f"gravity {_numbers(arm.gravity)}")
    for name, m in arm.modules.items():
        lines += [f"module {name}", f"joint {m.joint}"]
        limits = [x for k in range(m.dof) for x in (m.lower[k], m.upper[k])]
        lines.append(f"limits {_numbers(limits)}")
        lines.append(f"mass {_numbers((m.mass.kg, *m.mass.com))}")
        for b, p in zip(m.base, m.platform, strict=True):
            lines.append(f"cable {_numbers((*b, *p))}")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("arm_file", nargs="?", help="arm file (default: the thesis prototype)")
    parser.add_argument("-o", "--output", help="truth file to write (default: stdout)")
    args = parser.parse_args(argv)
    try:
        arm = arm_file.load(args.arm_file)
    except arm_file.ArmFileError as e:
        print(f"arm_to_truth: {e}", file=sys.stderr)
        return 1
    text = truth_text(arm)
    if args.output:
        Path(args.output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

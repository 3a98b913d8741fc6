"""Arm files (format: docs/arm-file.md), part of cdra's API.

The loader is the cdra-arm distribution's (arm/, package cdra_arm), which the
firmware build and the sim read arm files with too; this module names it in
the host package.
"""

from cdra_arm.arm_file import (
    DEFAULT_ARM,
    FORMAT,
    MODULE_NAMES,
    ArmFileError,
    ArmSpec,
    LinkMass,
    ModuleSpec,
    Transform,
    load,
    parse,
)

__all__ = [
    "DEFAULT_ARM",
    "FORMAT",
    "MODULE_NAMES",
    "ArmFileError",
    "ArmSpec",
    "LinkMass",
    "ModuleSpec",
    "Transform",
    "load",
    "parse",
]

"""The tension bounds a module controller optimises within by default, read from the object
dictionary (protocol/cdra.eds, through the protocol package's reader), never retyped here.

The controller's optimal tensions (§5.3.1) are the minimum-norm ones within [the lower tension
level (0x2070 sub 1), the command maximum tension]. The command maximum is what every command
of the firmware respects (Parameters::CommandMaxTension): the lower of the limit "Maximum
tension" (0x2060 sub 2) and the cable actuation unit's rating (0x2030 sub 5).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from cdra_arm.roster import NODE_IDS
from cdra_protocol import od_model

LOWER_LEVEL = (0x2070, 1)  # Tension distribution.Lower tension level, N
MAX_TENSION = (0x2060, 2)  # Limits.Maximum tension, N
UNIT_MAX_TENSION = (0x2030, 5)  # Cable actuation unit.Maximum tension, N
CABLE_STIFFNESS = (0x2030, 6)  # Cable actuation unit.Cable stiffness, k' of (4.11), N


def _entry(entry: tuple[int, int]) -> str:
    return f"0x{entry[0]:04X} sub {entry[1]}"


@dataclass(frozen=True)
class TensionLimits:
    t_min: float  # N: the lower tension level
    t_max: float  # N: the command maximum tension
    k_prime: float  # N: the cables' stiffness factor k' (4.11); 0 for rigid cables

    @staticmethod
    def source(bound: str) -> str:
        """Where a default bound comes from, for messages and help."""
        if bound == "t_min":
            return f"the EDS's Lower tension level, {_entry(LOWER_LEVEL)}"
        return (
            f"the lower of the EDS's Maximum tension {_entry(MAX_TENSION)} and the unit rating "
            f"{_entry(UNIT_MAX_TENSION)}"
        )


@functools.cache
def controller_defaults() -> TensionLimits:
    """The EDS defaults: what a freshly configured module controller uses."""
    # The defaults do not depend on $NODEID: any module's dictionary has the same ones.
    od = od_model.load_od(min(NODE_IDS.values()))
    limit = float(od_model.default(od, *MAX_TENSION))
    rating = float(od_model.default(od, *UNIT_MAX_TENSION))
    return TensionLimits(
        t_min=float(od_model.default(od, *LOWER_LEVEL)),
        t_max=min(limit, rating),
        k_prime=float(od_model.default(od, *CABLE_STIFFNESS)),
    )

"""The module's drive state machine as the host sees it: CiA 402 statusword and controlword.

protocol/README.md, "Drive state machine": the states are decoded from the statusword's
state bits with the masks of CiA 402 (bits 0-3, 5 and 6), whatever bits 4, 7 and 9-11
add on top.
"""

from __future__ import annotations

import enum

# Controlword commands (CiA 402).
CW_DISABLE_VOLTAGE = 0x00
CW_QUICK_STOP = 0x02
CW_SHUTDOWN = 0x06
CW_SWITCH_ON = 0x07
CW_ENABLE_OPERATION = 0x0F
CW_FAULT_RESET = 0x80  # acts on its rising edge

SW_WARNING = 1 << 7
SW_REMOTE = 1 << 9
SW_TARGET_REACHED = 1 << 10
SW_INTERNAL_LIMIT = 1 << 11
SW_HOMING_ATTAINED = 1 << 12  # homing mode only (docs/homing.md)
SW_HOMING_ERROR = 1 << 13

JOINT_MODE = -1  # Modes of operation (0x6060): joint angles (protocol/README.md)


class DriveState(enum.Enum):
    NOT_READY_TO_SWITCH_ON = "not ready to switch on"
    SWITCH_ON_DISABLED = "switch on disabled"
    READY_TO_SWITCH_ON = "ready to switch on"
    SWITCHED_ON = "switched on"
    OPERATION_ENABLED = "operation enabled"
    QUICK_STOP_ACTIVE = "quick stop active"
    FAULT_REACTION_ACTIVE = "fault reaction active"
    FAULT = "fault"

    def __str__(self) -> str:
        return self.value


# (mask, value, state), tried in order (CiA 402 Table 30).
_DECODE = (
    (0x4F, 0x00, DriveState.NOT_READY_TO_SWITCH_ON),
    (0x4F, 0x40, DriveState.SWITCH_ON_DISABLED),
    (0x6F, 0x21, DriveState.READY_TO_SWITCH_ON),
    (0x6F, 0x23, DriveState.SWITCHED_ON),
    (0x6F, 0x27, DriveState.OPERATION_ENABLED),
    (0x6F, 0x07, DriveState.QUICK_STOP_ACTIVE),
    (0x4F, 0x0F, DriveState.FAULT_REACTION_ACTIVE),
    (0x4F, 0x08, DriveState.FAULT),
)


def decode_statusword(statusword: int) -> DriveState | None:
    """The drive state a statusword shows; None for a pattern CiA 402 does not define."""
    for mask, value, state in _DECODE:
        if statusword & mask == value:
            return state
    return None


def statusword_flags(statusword: int) -> list[str]:
    """The extra bits a statusword carries, by name."""
    names = (
        (SW_WARNING, "warning"),
        (SW_TARGET_REACHED, "target reached"),
        (SW_INTERNAL_LIMIT, "internal limit"),
        (SW_HOMING_ATTAINED, "homing attained"),
        (SW_HOMING_ERROR, "homing error"),
    )
    return [name for bit, name in names if statusword & bit]


# The controlwords that take the drive from a state towards operation enabled.
ENABLE_STEP = {
    DriveState.SWITCH_ON_DISABLED: CW_SHUTDOWN,
    DriveState.READY_TO_SWITCH_ON: CW_SWITCH_ON,
    DriveState.SWITCHED_ON: CW_ENABLE_OPERATION,
    DriveState.QUICK_STOP_ACTIVE: CW_ENABLE_OPERATION,
}

"""Homing of the modules over SDO (thesis 5.2.5a; docs/homing.md): what `cdra home` runs.

CiA 402 homing mode (0x6060 = 6) with the one method of the firmware, -1 (0x6098): the module
pulls its cables with the home tensions until it rests in its home pose, zeroes its encoders
there, checks the FK residual of the cable lengths by that zero against 0x2060 sub 4, and either
sets the home (statusword bit 12, 0x2091 = 1) or refuses it (bit 13, home unchanged). The host
then stores it (0x1010 sub 3, the application parameters) so that it survives a power cycle.

>>> import cdra.bus
>>> with cdra.bus.connect() as arm:  # doctest: +SKIP
...     [r.fk_residual_mm for r in cdra.bus.home_nodes(arm, arm.default_nodes())]
"""

from __future__ import annotations

import enum
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from cdra.bus.drive import CW_ENABLE_OPERATION, DriveState

if TYPE_CHECKING:
    from cdra.bus.connection import ArmBus
    from cdra.bus.node import ModuleNode

HOMING_MODE = 6  # Modes of operation (CiA 402)
HOMING_METHOD = -1  # Homing method 0x6098: cdra's tension equilibrium
CW_HOMING_START = CW_ENABLE_OPERATION | 1 << 4  # controlword bit 4: homing operation start
POLL_S = 0.05


class HomingState(enum.IntEnum):
    """0x2092 sub 1."""

    NONE = 0
    IN_PROGRESS = 1
    ATTAINED = 2
    REFUSED = 3
    NOT_SETTLED = 4
    INTERRUPTED = 5
    TOO_FAR = 6

    def __str__(self) -> str:
        return self.name.lower().replace("_", " ")


@dataclass(frozen=True)
class HomeResult:
    """How one module's homing ended."""

    node: int
    role: str
    state: str  # attained, refused, not settled, interrupted, or "fault 0x.... name"
    fk_residual_mm: float  # of the cable lengths by the new zero (0 if it never got that far)
    limit_mm: float  # 0x2060 sub 4
    home_counts: list[int]  # 0x2090: the encoders' counts at the home pose, one per cable
    homed: bool  # 0x2091 after the homing: a home is set (this one, or an earlier one if refused)
    stored: bool  # this home was stored (0x1010)
    joints: list[float]  # rad, 0x2202 after the homing
    lengths: list[float]  # mm, 0x2200 after the homing, one per cable
    time_s: float

    @property
    def attained(self) -> bool:
        return self.state == str(HomingState.ATTAINED)

    def to_json(self) -> dict[str, Any]:
        return {
            "node": self.node,
            "role": self.role,
            "state": self.state,
            "fk_residual_mm": self.fk_residual_mm,
            "limit_mm": self.limit_mm,
            "home_counts": self.home_counts,
            "homed": self.homed,
            "stored": self.stored,
            "joints": self.joints,
            "lengths": self.lengths,
            "time_s": self.time_s,
        }

    def reason(self) -> str:
        """One line on why the home was not set."""
        where = f"node {self.node} ({self.role})"
        if self.state == str(HomingState.REFUSED):
            return (
                f"{where}: FK residual {self.fk_residual_mm:.3f} mm above the limit {self.limit_mm:g} mm "
                "(0x2060 sub 4): home not set, nothing stored"
            )
        if self.state == str(HomingState.NOT_SETTLED):
            return f"{where}: did not come to rest in its home pose: home not set, nothing stored"
        if self.state == str(HomingState.TOO_FAR):
            return (
                f"{where}: a cable travelled over 20 mm, the module is not held in its homing clamps: "
                "home not set, nothing stored"
            )
        return f"{where}: homing {self.state}: home not set, nothing stored"


def _cables(node: ModuleNode) -> int:
    return int(node.get_raw(node.od["Module"]["Number of cables"])) or len(node.od["Home cable length"]) - 1


def start_homing(node: ModuleNode) -> None:
    """Clears a fault, starts the node, selects homing mode with method -1, enables and starts."""
    od = node.od
    node.fault_reset()
    node.nmt("start")
    node.set_raw(od["Homing method"], HOMING_METHOD)
    node.set_raw(od["Modes of operation"], HOMING_MODE)
    node.enable(hold=False)
    node.set_raw(od["Controlword"], CW_ENABLE_OPERATION)  # bit 4 low first: the start is its rising edge
    node.set_raw(od["Controlword"], CW_HOMING_START)


def homing_state(node: ModuleNode) -> HomingState:
    return HomingState(node.get_raw(node.od["Homing result"]["State"]))


def finish_homing(node: ModuleNode, started: float, store: bool) -> HomeResult:
    """Clears bit 4 (interrupting a homing still running), reads the outcome, stores an attained home."""
    od = node.od
    state = node.drive_state()
    fault = state in (DriveState.FAULT, DriveState.FAULT_REACTION_ACTIVE)
    text = node.fault_text() if fault else ""
    if not fault:
        node.set_raw(od["Controlword"], CW_ENABLE_OPERATION)
    outcome = homing_state(node)
    attained = outcome == HomingState.ATTAINED and not fault
    if attained and store:
        node.save("application")
    m = _cables(node)
    dof = 1 if node.get_raw(od["Module"]["Joint type"]) == 1 else 3
    return HomeResult(
        node=node.id,
        role=node.role_name,
        state=text or str(outcome),
        fk_residual_mm=float(node.get_raw(od["Homing result"]["FK residual"])),
        limit_mm=float(node.get_raw(od["Limits"]["FK residual limit"])),
        home_counts=[int(node.get_raw(od["Home encoder counts"][i])) for i in range(1, m + 1)],
        homed=node.get_raw(od["Home status"]) == 1,
        stored=attained and store,
        joints=[float(node.get(od["Joint angle"][k])) for k in range(1, dof + 1)],
        lengths=[float(node.get(od["Cable length"][i])) for i in range(1, m + 1)],
        time_s=time.monotonic() - started,
    )


def home_nodes(
    arm: ArmBus,
    nodes: Sequence[ModuleNode],
    *,
    timeout: float = 30.0,
    store: bool = True,
    on_progress: Callable[[ModuleNode, HomingState, float], None] | None = None,
) -> list[HomeResult]:
    """Homes the modules together and returns each one's result (in the order given).

    Each stays enabled in homing mode afterwards, pulling with the home tensions, for as long as
    `arm` keeps its host heartbeat; then (0x6007 = 3) it quick-stops, holding its cables.
    A homing still running after `timeout` s is interrupted. `on_progress(node, state, elapsed_s)`
    is called every poll. RuntimeFault if a node cannot be enabled.
    """
    started = time.monotonic()
    for node in nodes:
        start_homing(node)
    running = list(nodes)
    while running:
        arm.check()
        elapsed = time.monotonic() - started
        for node in list(running):
            state = homing_state(node)
            drive = node.drive_state()
            if on_progress is not None:
                on_progress(node, state, elapsed)
            if state != HomingState.IN_PROGRESS or drive != DriveState.OPERATION_ENABLED:
                running.remove(node)
        if elapsed > timeout:
            break
        if running:
            time.sleep(POLL_S)
    return [finish_homing(node, started, store) for node in nodes]

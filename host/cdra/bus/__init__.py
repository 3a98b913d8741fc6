"""cdra.bus: the host on the arm's CANopen bus (python-can + canopen; docs/bus.md).

    >>> import cdra.bus
    >>> with cdra.bus.connect(interface="udp_multicast", channel="239.74.163.2") as arm:  # doctest: +SKIP
    ...     arm.scan()                      # [1, 2, 3]
    ...     elbow = arm.node("elbow")       # or arm.node(2)
    ...     elbow.get("Drum radius")        # 10.0 (mm), by SDO
    ...     elbow.nmt("start")
    ...     arm.sync.start()                # SYNC every 0x1006: the TPDOs stream
    ...     elbow.enable()
    ...     elbow.wait_telemetry(1.0).joints

The object dictionary is protocol/cdra.eds (`cdra.bus.protocol`), read for every node;
the host's heartbeat runs while connected.
"""

from cdra.bus.arm_motion import ArmMoveResult, move_arm
from cdra.bus.config import BusConfig, resolve
from cdra.bus.connection import ArmBus, connect
from cdra.bus.drive import DriveState, decode_statusword
from cdra.bus.errors import BusError, NoBusError, NoSuchNodeError, ParameterError, RuntimeFault, SdoAbort
from cdra.bus.homing import HomeResult, home_nodes
from cdra.bus.motion import MoveResult, move_node
from cdra.bus.network import Emcy
from cdra.bus.node import Identity, ModuleNode, Telemetry

__all__ = [
    "ArmBus",
    "ArmMoveResult",
    "BusConfig",
    "BusError",
    "DriveState",
    "Emcy",
    "HomeResult",
    "Identity",
    "ModuleNode",
    "MoveResult",
    "NoBusError",
    "NoSuchNodeError",
    "ParameterError",
    "RuntimeFault",
    "SdoAbort",
    "Telemetry",
    "connect",
    "decode_statusword",
    "home_nodes",
    "move_arm",
    "move_node",
    "resolve",
]

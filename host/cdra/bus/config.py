"""Which CAN interface, channel and bitrate to use: flags, environment, config file, defaults.

Layers, highest first (docs/bus.md):

1. arguments (the CLI's --interface, --channel, --bitrate);
2. the environment: CDRA_CAN_INTERFACE, CDRA_CAN_CHANNEL, CDRA_CAN_BITRATE;
3. the config file: --bus-config FILE, else $CDRA_BUS_CONFIG, else
   $XDG_CONFIG_HOME/cdra/bus.yaml (~/.config/cdra/bus.yaml);
4. python-can's own configuration, as its own tools read it (can.util.load_config:
   $CAN_INTERFACE, $CAN_CHANNEL, $CAN_BITRATE, $CAN_CONFIG, ~/can.conf, /etc/can.conf,
   ~/.can, ~/.canrc);
5. the bus of the simulated arm that `cdra sim up` started, while it runs;
6. the default: socketcan on vcan0 where the kernel has CAN and vcan0 exists, else
   python-can's udp_multicast on its IPv4 group; bitrate from protocol/bus.yaml.

The interface comes from the highest layer that names one. A layer's channel, bitrate
and options are used only if that layer names the same interface or none, so a channel
meant for one interface never reaches another.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import can
import can.util
import yaml

from cdra.bus import protocol
from cdra.bus.errors import BusError

ENV_INTERFACE = "CDRA_CAN_INTERFACE"
ENV_CHANNEL = "CDRA_CAN_CHANNEL"
ENV_BITRATE = "CDRA_CAN_BITRATE"
ENV_CONFIG = "CDRA_BUS_CONFIG"
UDP_MULTICAST_GROUP = "239.74.163.2"  # UdpMulticastBus.DEFAULT_GROUP_IPv4 (python-can)
CONFIG_KEYS = ("interface", "channel", "bitrate", "options")
# The channel when no layer names one for the chosen interface.
DEFAULT_CHANNELS = {"socketcan": "vcan0", "udp_multicast": UDP_MULTICAST_GROUP}


class ConfigError(BusError):
    """A bad bus configuration (file, environment or arguments)."""


@dataclass(frozen=True)
class BusConfig:
    """A resolved bus configuration; `source` says where the interface came from."""

    interface: str
    channel: str | None
    bitrate: int
    options: Mapping[str, Any] = field(default_factory=dict)
    source: str = "default"

    def bus_kwargs(self) -> dict[str, Any]:
        """Keyword arguments for can.Bus()."""
        kw: dict[str, Any] = {"interface": self.interface, "bitrate": self.bitrate, **self.options}
        if self.channel is not None:
            kw["channel"] = self.channel
        return kw

    def to_json(self) -> dict[str, Any]:
        return {
            "interface": self.interface,
            "channel": self.channel,
            "bitrate": self.bitrate,
            "options": dict(self.options),
            "source": self.source,
        }


def af_can_available() -> bool:
    """Whether the kernel has SocketCAN (AF_CAN raw sockets)."""
    if not hasattr(socket, "AF_CAN"):
        return False
    try:
        socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW).close()
    except OSError:
        return False
    return True


def default_layer() -> dict[str, Any]:
    """socketcan vcan0 where the kernel has it, else udp_multicast (works without kernel CAN)."""
    if af_can_available() and "vcan0" in {name for _, name in socket.if_nameindex()}:
        return {"interface": "socketcan", "channel": "vcan0"}
    return {"interface": "udp_multicast", "channel": UDP_MULTICAST_GROUP}


def user_config_path(env: Mapping[str, str] | None = None) -> Path:
    env = os.environ if env is None else env
    if env.get(ENV_CONFIG):
        return Path(env[ENV_CONFIG])
    base = Path(env["XDG_CONFIG_HOME"]) if env.get("XDG_CONFIG_HOME") else Path.home() / ".config"
    return base / "cdra" / "bus.yaml"


def _bitrate(value: Any, where: str) -> int:
    try:
        rate = int(str(value), 0)
    except ValueError:
        raise ConfigError(f"{where}: bitrate must be an integer in bit/s, got {value!r}") from None
    if rate <= 0:
        raise ConfigError(f"{where}: bitrate must be positive, got {rate}")
    return rate


def read_config_file(path: Path) -> dict[str, Any]:
    """The layer a config file gives; {} if the file does not exist."""
    if not path.is_file():
        return {}
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as e:
        raise ConfigError(f"{path}: not valid YAML ({' '.join(str(e).split())})") from None
    if doc is None:
        return {}
    if not isinstance(doc, dict):
        raise ConfigError(f"{path}: expected a mapping with keys {', '.join(CONFIG_KEYS)}")
    unknown = sorted(set(doc) - set(CONFIG_KEYS))
    if unknown:
        raise ConfigError(f"{path}: unknown key {unknown[0]!r} (expected {', '.join(CONFIG_KEYS)})")
    if "options" in doc and not isinstance(doc["options"], dict):
        raise ConfigError(f"{path}: options must be a mapping of python-can keyword arguments")
    if "bitrate" in doc:
        doc["bitrate"] = _bitrate(doc["bitrate"], str(path))
    if "channel" in doc and doc["channel"] is not None:
        doc["channel"] = str(doc["channel"])
    return doc


def _env_layer(env: Mapping[str, str]) -> dict[str, Any]:
    layer: dict[str, Any] = {}
    if env.get(ENV_INTERFACE):
        layer["interface"] = env[ENV_INTERFACE]
    if env.get(ENV_CHANNEL):
        layer["channel"] = env[ENV_CHANNEL]
    if env.get(ENV_BITRATE):
        layer["bitrate"] = _bitrate(env[ENV_BITRATE], ENV_BITRATE)
    return layer


def python_can_layer() -> dict[str, Any]:
    """The layer python-can's own configuration gives; {} where none of its sources names an
    interface (load_config would refuse that, for lack of one)."""
    sources = (can.rc, can.util.load_environment_config(), can.util.load_file_config())
    if not any(source.get("interface") or source.get("bustype") for source in sources):
        return {}
    try:
        config = dict(can.util.load_config())
    except (can.CanInterfaceNotImplementedError, ValueError) as e:
        raise ConfigError(f"python-can configuration: {e}") from None
    layer: dict[str, Any] = {"interface": config.pop("interface")}
    if config.get("channel") is not None:
        layer["channel"] = str(config.pop("channel"))
    if config.get("bitrate") is not None:
        layer["bitrate"] = _bitrate(config.pop("bitrate"), "python-can configuration")
    options = {k: v for k, v in config.items() if v is not None}
    if options:
        layer["options"] = options  # like python-can: its other keys go to can.Bus
    return layer


def resolve(
    interface: str | None = None,
    channel: str | None = None,
    bitrate: int | None = None,
    config_file: str | Path | None = None,
    env: Mapping[str, str] | None = None,
    sim_layer: Mapping[str, Any] | None = None,
) -> BusConfig:
    """The configuration the layers give (module docstring)."""
    env = os.environ if env is None else env
    path = Path(config_file) if config_file is not None else user_config_path(env)
    if config_file is not None and not path.is_file():
        raise ConfigError(f"bus config file {path} does not exist")
    args = {k: v for k, v in (("interface", interface), ("channel", channel), ("bitrate", bitrate)) if v is not None}
    layers: list[tuple[str, Mapping[str, Any]]] = [
        ("arguments", args),
        ("environment", _env_layer(env)),
        (f"config file {path}", read_config_file(path)),
        ("python-can configuration", python_can_layer()),
    ]
    if sim_layer:
        layers.append(("cdra sim up", sim_layer))
    layers.append(("default", default_layer()))
    source, chosen = next((name, layer["interface"]) for name, layer in layers if layer.get("interface"))
    usable = [layer for _, layer in layers if layer.get("interface") in (None, chosen)]

    def first(key: str) -> Any:
        return next((layer[key] for layer in usable if layer.get(key) is not None), None)

    rate = first("bitrate")
    chan = first("channel")
    return BusConfig(
        interface=str(chosen),
        channel=DEFAULT_CHANNELS.get(str(chosen)) if chan is None else str(chan),
        bitrate=protocol.settings().bitrate if rate is None else int(rate),
        options=dict(first("options") or {}),
        source=source,
    )

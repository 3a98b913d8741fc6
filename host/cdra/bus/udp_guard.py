"""The udp_multicast guard: python-can's virtual bus over IP multicast stays on loopback.

On the machines of this project that bus may only run where its route is loopback (a private
network namespace: docs/bus.md). `connect()` and `cdra sim up` both check it before opening one.
"""

from __future__ import annotations

import os
import socket

from cdra.bus.config import UDP_MULTICAST_GROUP, BusConfig, ConfigError

ENV_ALLOW_LAN = "CDRA_UDP_ALLOW_LAN"
UDP_PORT = 43113  # python-can's udp_multicast port


def udp_route_source(group: str, port: int = UDP_PORT) -> str | None:
    """The local address datagrams to the group leave from (None: no route). Sends nothing."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect((group, port))
        except OSError:
            return None
        return s.getsockname()[0]


def only_loopback_interfaces() -> bool:
    """Whether this network namespace has no interface but loopback (nothing can leave it)."""
    try:
        names = [name for _, name in socket.if_nameindex()]
    except OSError:
        return False
    return bool(names) and all(name == "lo" for name in names)


def check_udp_stays_local(config: BusConfig, allow_lan: bool = False) -> None:
    """Refuses a udp_multicast bus whose datagrams would leave by a real network interface.

    `allow_lan` (or $CDRA_UDP_ALLOW_LAN=1) lets it onto the local network segment (TTL 1), as
    python-can itself would.
    """
    if config.interface != "udp_multicast" or allow_lan or os.environ.get(ENV_ALLOW_LAN) == "1":
        return
    group = config.channel or UDP_MULTICAST_GROUP
    port = int(config.options.get("port", UDP_PORT))
    source = udp_route_source(group, port)
    if source is None:
        raise ConfigError(f"udp_multicast: no route to {group} (add one: ip route add 224.0.0.0/4 dev lo)")
    if source.startswith("127.") or only_loopback_interfaces():
        return
    raise ConfigError(
        f"udp_multicast to {group} would leave by the network interface of {source}, not loopback; "
        f"run in a network namespace whose only interface is loopback (docs/bus.md), or pass "
        f"--allow-lan (${ENV_ALLOW_LAN}=1) to use the local network"
    )

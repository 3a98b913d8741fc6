"""The host's bus layer without a bus: configuration precedence, parameter names and values, error
lines, and the udp_multicast guard. (No sims: these run anywhere, fast.)"""

from __future__ import annotations

from pathlib import Path

import pytest
from hil_support import cdra_cli, one_error_line

from cdra.bus import config, params, protocol, udp_guard
from cdra.bus.errors import ParameterError, SdoAbort


def test_layers_highest_first(tmp_path: Path) -> None:
    path = tmp_path / "bus.yaml"
    path.write_text("interface: slcan\nchannel: /dev/ttyACM0\nbitrate: 500000\noptions: {tty_baudrate: 115200}\n")
    env = {config.ENV_CONFIG: str(path)}
    c = config.resolve(env=env)
    want = ("slcan", "/dev/ttyACM0", 500000, {"tty_baudrate": 115200})
    assert (c.interface, c.channel, c.bitrate, dict(c.options)) == want
    assert c.source == f"config file {path}"
    env[config.ENV_BITRATE] = "250000"
    assert config.resolve(env=env).bitrate == 250000  # the environment over the file
    c = config.resolve(channel="/dev/ttyUSB1", env=env)
    assert (c.interface, c.channel) == ("slcan", "/dev/ttyUSB1")  # an argument over both
    # Another interface higher up: the file's channel and options are not carried over to it.
    c = config.resolve(interface="socketcan", env=env)
    assert (c.interface, c.channel, dict(c.options)) == ("socketcan", "vcan0", {})
    assert c.bitrate == 250000  # the environment names no interface: its bitrate applies
    nothing = {config.ENV_CONFIG: str(tmp_path / "none.yaml")}
    c = config.resolve(env=nothing)
    assert c.source == "default" and c.bitrate == protocol.settings().bitrate
    c = config.resolve(env=nothing, sim_layer={"interface": "socketcan", "channel": "vcan7"})
    assert (c.interface, c.channel, c.source) == ("socketcan", "vcan7", "cdra sim up")


def test_python_can_configuration_is_a_layer(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """python-can's own files and environment, below cdra's layers and above the sim's bus."""
    monkeypatch.setenv("HOME", str(tmp_path))
    for name in ("CAN_INTERFACE", "CAN_CHANNEL", "CAN_BITRATE", "CAN_CONFIG"):
        monkeypatch.delenv(name, raising=False)
    nothing = {config.ENV_CONFIG: str(tmp_path / "no-such.yaml")}
    assert config.python_can_layer() == {}
    (tmp_path / ".canrc").write_text("[default]\ninterface = pcan\nchannel = PCAN_USBBUS1\nbitrate = 500000\n")
    c = config.resolve(env=nothing)
    assert (c.interface, c.channel, c.bitrate, c.source) == ("pcan", "PCAN_USBBUS1", 500000, "python-can configuration")
    monkeypatch.setenv("CAN_CHANNEL", "PCAN_USBBUS2")  # python-can's environment over its files
    assert config.resolve(env=nothing).channel == "PCAN_USBBUS2"
    assert config.resolve(env={**nothing, config.ENV_INTERFACE: "socketcan"}).interface == "socketcan"
    assert config.resolve(env=nothing, sim_layer={"interface": "socketcan", "channel": "vcan7"}).interface == "pcan"
    monkeypatch.setenv("CAN_INTERFACE", "nonesuch")
    with pytest.raises(config.ConfigError, match='python-can configuration: Unknown interface type "nonesuch"'):
        config.resolve(env=nothing)


def test_bad_config_files_are_one_line_errors(tmp_path: Path) -> None:
    path = tmp_path / "bus.yaml"
    for text, message in (
        ("interface: [", "not valid YAML"),
        ("- a\n- b\n", "expected a mapping"),
        ("interfac: pcan\n", "unknown key 'interfac'"),
        ("bitrate: fast\n", "bitrate must be an integer"),
        ("options: 3\n", "options must be a mapping"),
    ):
        path.write_text(text)
        with pytest.raises(config.ConfigError, match=message):
            config.resolve(env={config.ENV_CONFIG: str(path)})
    r = cdra_cli("scan", "--bus-config", str(tmp_path / "missing.yaml"))
    assert "does not exist" in one_error_line(r)
    r = cdra_cli("scan", "--interface", "no_such_interface")
    assert "cannot open the CAN bus" in one_error_line(r)


def test_parameter_names() -> None:
    index = params.ParameterIndex(protocol.object_dictionary(2))
    drum = index.variable("Drum radius")
    assert (drum.index, drum.subindex) == (0x2030, 3)
    for name in ("drum_radius", "DRUM RADIUS", "Cable actuation unit.Drum radius", "0x2030:3", "0x2030:0x03"):
        assert index.variable(name) is drum
    assert index.variable("Cable base point x[2]").subindex == 2
    assert [v.subindex for v in index.lookup("Cable actuation unit")] == [1, 2, 3, 4, 5, 6]
    assert index.variable("TPDO2 communication parameter.Transmission type").index == 0x1801
    assert index.variable("COB-ID EMCY").default == 0x82  # $NODEID resolved for node 2
    for bad, message in (
        ("Transmission type", "ambiguous"),
        ("Drum radiu", "did you mean 'Drum radius'"),
        ("0x5000", "no object 0x5000"),
        ("0x1018:9", "has sub-indices"),
        ("Cable actuation unit", "name one"),
    ):
        with pytest.raises(ParameterError, match=message):
            index.variable(bad)


def test_values_in_their_units() -> None:
    index = params.ParameterIndex(protocol.object_dictionary(1))
    setpoint = index.variable("Joint angle setpoint[1]")  # INTEGER16 at 1e-4 rad
    assert params.parse_value(setpoint, "0.5") == 5000
    assert params.parse_value(setpoint, "5000", raw=True) == 5000
    assert params.format_value(setpoint, -12345) == "-1.2345 rad"
    with pytest.raises(ParameterError, match="outside"):
        params.parse_value(setpoint, "3.5")
    assert params.parse_value(index.variable("Producer heartbeat time"), "0x64") == 100
    with pytest.raises(ParameterError, match="below the EDS limit"):
        params.parse_value(index.variable("Modes of operation"), "-4")
    assert params.parse_value(index.variable("Module label"), "left shoulder") == "left shoulder"


def test_abort_lines_name_the_code_and_its_meaning() -> None:
    e = SdoAbort(2, 0x2000, 1, 0x06090030)
    assert str(e).startswith("node 2 (elbow): SDO abort 0x06090030 on 0x2000:01: value range of parameter exceeded")
    assert "invalid_value" in str(e)
    assert "unknown abort code" in str(SdoAbort(1, 0x1000, 0, 0x12345678))


def test_params_list_needs_no_bus() -> None:
    doc = cdra_cli("params", "list", "--json").json()
    objects = {e["object"]: e for e in doc["objects"]}
    assert objects["0x2030:03"]["name"] == "Cable actuation unit.Drum radius"
    assert objects["0x2200:01"]["factor"] == 0.01 and not objects["0x2200:01"]["stored"]


def test_udp_multicast_must_stay_on_loopback(monkeypatch: pytest.MonkeyPatch) -> None:
    c = config.BusConfig("udp_multicast", config.UDP_MULTICAST_GROUP, 1000000)
    monkeypatch.delenv(udp_guard.ENV_ALLOW_LAN, raising=False)
    monkeypatch.setattr(udp_guard, "udp_route_source", lambda group, port=43113: "192.0.2.7")
    monkeypatch.setattr(udp_guard, "only_loopback_interfaces", lambda: False)
    with pytest.raises(config.ConfigError, match=r"would leave by the network interface of 192\.0\.2\.7"):
        udp_guard.check_udp_stays_local(c)
    udp_guard.check_udp_stays_local(c, allow_lan=True)
    monkeypatch.setattr(udp_guard, "udp_route_source", lambda group, port=43113: "127.0.0.1")
    udp_guard.check_udp_stays_local(c)

"""The bus commands' command line without the sims, on python-can's in-process virtual bus: the
bus flags (cdra's and python-can's can.cli), their one-line errors, JSON bytes that need no node,
and the output for people (rich: plain off a terminal, NO_COLOR respected on one)."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from cdra import cli
from cdra.commands.common import show, state_text, table
from host_testing import run_cli

EMPTY = ["--interface", "virtual", "--channel", "cdra-host-tests"]


class Terminal(io.StringIO):
    """A stdout that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def one_error(*args: str) -> str:
    r = run_cli(*args)
    assert r.returncode == 2 and r.stdout == "", r
    assert r.stderr.startswith("cdra: error: ") and r.stderr.count("\n") == 1, r.stderr
    return r.stderr


def scan_json(*flags: str) -> dict[str, object]:
    r = run_cli("scan", *EMPTY, *flags, "--window", "0.01", "--json")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_scan_json_bytes_on_an_empty_bus() -> None:
    r = run_cli("scan", *EMPTY, "--window", "0.01", "--json")
    bus = '{"interface": "virtual", "channel": "cdra-host-tests", "bitrate": 1000000, "options": {}, '
    bus += '"source": "arguments"}'
    assert (r.returncode, r.stdout, r.stderr) == (0, f'{{"bus": {bus}, "nodes": []}}\n', "")


def test_sim_status_json_bytes_when_not_running(tmp_path: Path) -> None:
    r = run_cli("sim", "status", "--runtime-dir", str(tmp_path), "--json")
    assert (r.returncode, r.stdout) == (0, '{"running": false, "sim": null}\n')


def test_python_can_flags_reach_the_bus() -> None:
    bus = scan_json("-b", "0x7A120", "--bus-kwargs", "receive_own_messages=True")["bus"]
    assert bus == {
        "interface": "virtual",
        "channel": "cdra-host-tests",
        "bitrate": 500000,
        "options": {"receive_own_messages": True},
        "source": "arguments",
    }
    short = run_cli("scan", "-i", "virtual", "-c", "cdra-host-tests", "--window", "0.01", "--json")
    assert json.loads(short.stdout)["bus"]["channel"] == "cdra-host-tests"
    timing = scan_json("--timing", "f_clock=8000000", "brp=1", "tseg1=5", "tseg2=2", "sjw=1")["bus"]["options"]
    assert timing["timing"].startswith("BR: 1_000_000 bit/s")  # a can.BitTiming, as text in JSON
    assert scan_json("--fd", "--data-bitrate", "2000000")["bus"]["options"] == {"fd": True, "data_bitrate": 2000000}


@pytest.mark.parametrize(
    ("flags", "expected"),
    [
        (["--bitrate", "-5"], "expected a positive bitrate"),
        (["--bitrate", "fast"], "expected an integer bitrate"),
        (["--timing", "f_clock=x"], "argument --timing: not a bit timing"),
        (["--bus-kwargs", "1=2"], "Unable to parse bus keyword argument"),
        (["--interface", "no_such_interface"], "cannot open the CAN bus (no_such_interface"),
    ],
)
def test_bad_bus_flags_are_one_line_errors(flags: list[str], expected: str) -> None:
    assert expected in one_error("scan", *EMPTY[2:], *flags, "--window", "0.01")


def test_errors_name_the_problem() -> None:
    assert "node 9 does not answer" in one_error("status", *EMPTY, "--node", "9", "--sdo-timeout", "0.05")
    assert "--angles: expected numbers" in one_error("move", *EMPTY, "--module", "elbow", "--angles", "x")
    assert "unknown log format '.txt'" in one_error("monitor", *EMPTY, "--log", "bus.txt")


def test_a_bad_module_is_refused_before_any_bus_is_opened() -> None:
    """A bus that cannot be opened here (socketcan without AF_CAN) must not hide the real mistake."""
    closed = ["--interface", "socketcan", "--channel", "no-such-can"]
    expected = "expected a module name (shoulder, elbow, wrist) or a node id 1..127, got"
    assert expected in one_error("move", *closed, "--module", "foo", "--angles", "0.1")
    assert expected in one_error("status", *closed, "--node", "200")
    assert expected in one_error("enable", *closed, "--node", "wirst")


def test_tables_off_a_terminal_are_plain_text(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FORCE_COLOR", "1")  # rich's override: not taken off a terminal
    r = run_cli("monitor", *EMPTY, "--duration", "0.2", "--interval", "0.1", "--no-sync")
    lines = r.stdout.splitlines()
    assert r.returncode == 0 and "\x1b" not in r.stdout
    assert lines[0].startswith("cdra monitor  virtual cdra-host-tests  t=")
    assert lines[1].split("  ")[:3] == ["node", "NMT", "drive"]
    assert lines[2:] == [
        f"{n}     -    -      -             -             -             0 0 0 0       0" for n in (1, 2, 3)
    ]


def test_colour_on_a_terminal_unless_no_color(monkeypatch: pytest.MonkeyPatch) -> None:
    def shown() -> str:
        out = Terminal()
        show(out, table(["drive"], [[state_text("fault")]]))
        return out.getvalue()

    monkeypatch.delenv("NO_COLOR", raising=False)
    assert "\x1b[1;31mfault" in shown()  # bold red
    monkeypatch.setenv("NO_COLOR", "1")
    assert "\x1b[1mfault" in shown()  # bold, not red


def test_monitor_is_live_on_a_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NO_COLOR", "1")
    out = Terminal()
    assert cli.run(["monitor", *EMPTY, "--duration", "0.3", "--interval", "0.1", "--no-sync"], io.StringIO(), out) == 0
    text = out.getvalue()
    assert text.count("cdra monitor  virtual") >= 2  # redrawn in place (rich.live), not printed once
    assert "\x1b[2K" in text or "\x1b[1A" in text  # cursor control of the redraws


def test_home_bad_input_is_one_line_before_anything_moves() -> None:
    closed = ["--interface", "socketcan", "--channel", "no-such-can"]
    expected = "expected a module name (shoulder, elbow, wrist) or a node id 1..127, got 'knee'"
    assert expected in one_error("home", *closed, "--module", "knee")
    assert "argument --timeout: expected a positive number, got '0'" in one_error("home", *EMPTY, "--timeout", "0")
    assert "node 9 does not answer" in one_error("home", *EMPTY, "--module", "9", "--sdo-timeout", "0.05")


def test_home_reasons_name_the_module_and_say_nothing_was_stored() -> None:
    from cdra.bus.homing import HomeResult, HomingState

    def result(state: HomingState, residual: float = 0.0) -> HomeResult:
        return HomeResult(1, "shoulder", str(state), residual, 2.0, [0] * 6, False, False, [0.0] * 3, [], 1.0)

    refused = result(HomingState.REFUSED, 2.556).reason()
    assert refused == (
        "node 1 (shoulder): FK residual 2.556 mm above the limit 2 mm (0x2060 sub 4): home not set, nothing stored"
    )
    assert "did not come to rest" in result(HomingState.NOT_SETTLED).reason()
    assert "not held in its homing clamps" in result(HomingState.TOO_FAR).reason()
    assert result(HomingState.INTERRUPTED).reason().endswith("homing interrupted: home not set, nothing stored")
    assert not result(HomingState.REFUSED).attained and result(HomingState.ATTAINED).attained


def test_move_arm_bad_input_is_one_line_before_anything_moves() -> None:
    closed = ["--interface", "socketcan", "--channel", "no-such-can"]
    assert "--angles: angles: expected 7 joint angles (rad), got 2" in one_error("move-arm", *closed, "--angles", "1,2")
    assert "--pose: pose: expected 12 numbers" in one_error("move-arm", *closed, "--pose", "1 2 3")
    assert "argument --speed: expected a positive number, got '0'" in one_error(
        "move-arm", *EMPTY, "--angles", "0,0,0,0,0,0,0", "--speed", "0"
    )

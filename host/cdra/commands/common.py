"""What every bus command shares: the bus options, the connection, the nodes a command acts on,
and the output (one JSON object, or rich text for people)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from typing import Any, TextIO

import can
import can.cli
from rich.console import Console, RenderableType
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table
from rich.text import Text

from cdra.bus import ArmBus, ModuleNode, connect
from cdra_arm import roster

HEARTBEAT_NOTE = (
    "The modules watch the host's heartbeat: within 0.3 s of the last one each sends EMCY 0x8130 (heartbeat "
    "lost) and goes to pre-operational, and an enabled module quick-stops, holding its cables where it was "
    "sent (0x6007 = 3, the default), until the next command enables it again. See docs/bus.md."
)
# Off a terminal, text is never wrapped: a script reads whole lines.
UNWRAPPED = 100_000

Handler = Callable[[argparse.Namespace, TextIO], int]


def one_line(e: BaseException) -> str:
    return " ".join(str(e).split()) or type(e).__name__


# --- arguments --------------------------------------------------------------------


def add_command(
    sub: Any, name: str, help_text: str, handler: Handler | None = None, bus: bool = True
) -> argparse.ArgumentParser:
    """A (sub)command; bus=True: with --json and the bus options.

    bus=False for a command whose subcommands take the options (argparse lets a subparser's
    defaults overwrite what its parent parsed, so an option lives on one level only).
    """
    p = sub.add_parser(
        name,
        help=help_text,
        description=help_text,
        epilog=HEARTBEAT_NOTE,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        conflict_handler="resolve",  # bus_options declares some of python-can's flags again
    )
    if handler is not None:
        p.set_defaults(bus_handler=handler)
    if bus:
        json_option(p)
        bus_options(p)
    return p


def positive(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(x) or x <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return x


def mass(text: str) -> float:
    """A payload mass for argparse: a finite number of kg, 0 or more."""
    try:
        kg = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a mass in kg, got {text!r}") from None
    if not math.isfinite(kg) or kg < 0:
        raise argparse.ArgumentTypeError(f"expected a mass of 0 kg or more, got {text!r}")
    return kg


def bitrate(text: str) -> int:
    try:
        rate = int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer bitrate in bit/s, got {text!r}") from None
    if rate <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive bitrate, got {text!r}")
    return rate


class _Timing(argparse.Action):
    """python-can's --timing: KEY=INTEGER words for can.BitTiming, or can.BitTimingFd (nom_*)."""

    def __call__(
        self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any, option: str | None = None
    ) -> None:
        try:
            fields = {key: int(value, 0) for key, value in (word.split("=", 1) for word in values)}
            timing = (can.BitTimingFd if "nom_brp" in fields else can.BitTiming)(**fields)
        except (ValueError, TypeError) as e:
            example = "f_clock=8000000 brp=1 tseg1=5 tseg2=2 sjw=1"
            raise argparse.ArgumentError(self, f"not a bit timing ({e}); e.g. {example}") from None
        setattr(namespace, self.dest, timing)


# The python-can options (can.cli) cdra passes on to can.Bus, as can.cli.create_bus_from_namespace
# would. That function is not used: it opens can.Bus from the flags alone, skipping the layers of
# cdra.bus.config (environment, config file, a running `cdra sim up`, the defaults) and the
# udp_multicast guard, and its error line holds the whole namespace.
CAN_BUS_OPTIONS = ("fd", "data_bitrate", "timing")


def bus_options(parser: argparse.ArgumentParser) -> None:
    """python-can's own bus flags (can.cli.add_bus_arguments: -c/--channel, --fd, --data-bitrate,
    --bus-kwargs), then cdra's. The parser must resolve conflicts (conflict_handler="resolve"):
    three of python-can's flags are declared again, each for a reason given below."""
    can.cli.add_bus_arguments(parser, group_title="bus (python-can: can.cli)")
    g = parser.add_argument_group("bus (docs/bus.md: flags, then $CDRA_CAN_*, then ~/.config/cdra/bus.yaml)")
    # python-can's --interface only takes the names it lists: an unknown one must stay the one-line
    # "cannot open the CAN bus" error it has always been, and the help readable.
    g.add_argument("-i", "--interface", help="python-can interface: socketcan, udp_multicast, slcan, pcan, ...")
    # python-can's --bitrate takes decimal only and any sign; cdra's has always taken 0x... and only > 0.
    g.add_argument("-b", "--bitrate", type=bitrate, help="bit/s (default 1000000, protocol/bus.yaml)")
    # python-can's --timing prints what it parsed on stdout, where --json allows one object only.
    g.add_argument(
        "--timing",
        nargs="+",
        action=_Timing,
        default=argparse.SUPPRESS,
        metavar="KEY=N",
        help="bit timing: can.BitTiming's f_clock brp tseg1 tseg2 sjw, or can.BitTimingFd's nom_* and data_*",
    )
    g.add_argument("--bus-config", metavar="FILE", help="bus config file (default ~/.config/cdra/bus.yaml)")
    g.add_argument("--sdo-timeout", type=positive, default=0.5, metavar="S", help="SDO response timeout (0.5 s)")
    g.add_argument(
        "--no-heartbeat", action="store_true", help="do not produce the host heartbeat (a passive tool next to a host)"
    )
    g.add_argument("--allow-lan", action="store_true", help="let a udp_multicast bus onto the local network")


def node_key(text: str) -> str:
    """A module name of the roster or a node id 1..127, checked before any bus is opened."""
    if text.strip().lower() in roster.MODULE_NAMES:
        return text
    try:
        valid = 1 <= int(text, 0) <= 127
    except ValueError:
        valid = False
    if not valid:
        raise argparse.ArgumentTypeError(
            f"expected a module name ({', '.join(roster.MODULE_NAMES)}) or a node id 1..127, got {text!r}"
        )
    return text


def node_option(parser: argparse.ArgumentParser, what: str = "the node") -> None:
    parser.add_argument(
        "--node",
        action="append",
        type=node_key,
        metavar="N",
        help=f"{what}: an id or a module name (repeatable; default: all modules)",
    )


def json_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print exactly one JSON object on stdout")


# --- the bus ------------------------------------------------------------------------


def open_bus(args: argparse.Namespace, **options: Any) -> ArmBus:
    """The connection the bus options ask for (options: more can.Bus keyword arguments).

    The interface, channel and bitrate go through cdra.bus.config's layers (docs/bus.md), which
    keep cdra's own environment variables and YAML config file and the bus of a running
    `cdra sim up`; python-can's configuration (can.util.load_config: ~/.canrc, $CAN_INTERFACE)
    is not one of them.
    """
    can_options = {k: getattr(args, k) for k in CAN_BUS_OPTIONS if k in args}
    return connect(
        getattr(args, "interface", None),
        getattr(args, "channel", None),  # python-can's flag: absent, not None, when not given
        args.bitrate,
        config_file=args.bus_config,
        heartbeat=not args.no_heartbeat,
        sdo_timeout=args.sdo_timeout,
        allow_lan=args.allow_lan,
        **can_options,
        **getattr(args, "bus_kwargs", {}),
        **options,
    )


def targets(arm: ArmBus, args: argparse.Namespace) -> list[ModuleNode]:
    """The nodes of --node, each once, in the order given; without it the default arm's modules."""
    if not args.node:
        return arm.default_nodes()
    ids = dict.fromkeys(arm.node_id(key) for key in args.node)
    return [arm.node(n) for n in ids]


def label(node: ModuleNode) -> str:
    return f"node {node.id} ({node.role_name})"


# --- output ---------------------------------------------------------------------------


def write_json(stdout: TextIO, obj: Any) -> None:
    """One JSON object on one line. Values python-can options may carry (a can.BitTiming) as text."""
    stdout.write(json.dumps(obj, allow_nan=False, separators=(", ", ": "), default=str) + "\n")


def console(stdout: TextIO) -> Console:
    """rich on stdout: on a terminal its width, and colour unless NO_COLOR is set (rich reads it);
    elsewhere (a pipe, a file, a test) plain text, unwrapped, the same bytes every run."""
    tty = stdout.isatty()
    return Console(
        file=stdout,
        force_terminal=tty,
        color_system="auto" if tty else None,
        width=None if tty else UNWRAPPED,
        markup=False,
        highlight=False,
        emoji=False,
    )


def show(stdout: TextIO, *items: RenderableType) -> None:
    """Prints text lines and tables for people; off a terminal without trailing blanks."""
    out = console(stdout)
    if out.is_terminal:
        for item in items:
            out.print(item)
        return
    with out.capture() as captured:
        for item in items:
            out.print(item)
    stdout.write("".join(line.rstrip() + "\n" for line in captured.get().splitlines()))


def table(header: Sequence[str], rows: Sequence[Sequence[RenderableType]]) -> Table:
    """Columns two blanks apart, headed, no box: as `cdra` printed them before rich."""
    t = Table(box=None, pad_edge=False, show_edge=False, header_style="bold", padding=(0, 1))
    for name in header:
        t.add_column(name, overflow="fold")
    for row in rows:
        t.add_row(*row)
    return t


# Colours for the drive states that want attention (none off a terminal, nor with NO_COLOR).
STATE_STYLES = {
    "fault": "bold red",
    "fault reaction active": "bold red",
    "quick stop active": "yellow",
    "operation enabled": "green",
}


def state_text(state: str | None, extra: str = "") -> Text:
    """A drive state for a table cell, coloured by what it means; `extra` (flags) plain after it."""
    text = Text(state or "?", style=STATE_STYLES.get(state or "", ""))
    return text + extra if extra else text


def fmt(values: Sequence[float], digits: int) -> str:
    return " ".join(f"{v:.{digits}f}" for v in values) if values else "-"


def progress() -> Progress:
    """A progress display on stderr, for work that takes seconds; shown only on a terminal, so
    that stderr stays one line per error for scripts."""
    err = Console(file=sys.stderr, highlight=False)
    columns = (TextColumn("{task.description}"), BarColumn(), TextColumn("{task.fields[note]}"), TimeElapsedColumn())
    return Progress(*columns, console=err, transient=True, disable=not sys.stderr.isatty())

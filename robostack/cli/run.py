"""``robostack run``: the field daemon — one team's stack on the field's sockets, its radio link and the
monotonic clock, until SIGTERM/SIGINT/SIGHUP (or ``--duration``).

The team comes from a team file (``--config team.toml``, see ``examples/team.toml``) or from flags, which also
override the file's keys: ``--vision``/``--referee udp://ADDRESS:PORT[?iface=NAME]``, ``--radio URL``,
``--team yellow|blue`` or ``--team-name NAME``, ``--robots 0,1,2``, ``--division A|B``, ``--order ORDER.toml``.
``--record DIR|FILE`` records everything to MCAP (a directory gets ``robostack-YYYYmmdd-HHMMSS.mcap``, named
from the start's UTC wall time). A health line goes to stderr every ``--status-interval`` s, and with
``--status-json`` the same report as one JSON line on stdout. ``--foxglove [PORT]`` serves the recording's
channels live to Foxglove on 127.0.0.1, with or without ``--record``. SIGTERM, SIGINT and SIGHUP (the
terminal or SSH session it ran in went away) stop the loop: the
robots get their stop frames, the recording is finished with its index and summary, exit 0 (1 when the
recording stopped on an error; the loop went on without it). Every mistake on the command line or in the files
is one line and exit 2. This is the one place that reads the clocks: the monotonic one for the loop, the wall
clock for a file name only.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import datetime
import logging
import os
import signal
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import parse_qsl, urlsplit

from robostack.cli._common import Parser, add_foxglove_option, live_view, print_json, seconds, stderr
from robostack.errors import ConfigError

if TYPE_CHECKING:  # the imports themselves are lazy: `robostack run --help` loads no stack
    from robostack.daemon import Daemon
    from robostack.recording import Recorder

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "the field daemon: one team's stack on the field's UDP, a radio link and the monotonic clock"

COLORS = ("yellow", "blue")  # --team, as the team file names them
STOP_SIGNALS = tuple(
    number
    for number in (signal.SIGTERM, signal.SIGINT, getattr(signal, "SIGHUP", None))
    if number is not None
)
"""What ends the loop as a shutdown: stop frames out, the recording finished. SIGHUP where there is one (POSIX):
a daemon started from an SSH session that drops must not leave robots driving and a file unfinished."""


def clock() -> float:
    """The daemon's clock: monotonic, in whole ns, so that a recording's ns log times give it back exactly."""
    return time.monotonic_ns() / 1e9


def udp_input(text: str, flag: str) -> Any:
    """``udp://ADDRESS:PORT[?iface=NAME]`` as a ``UdpInput``; a mistake names ``flag``."""
    from robostack.team_config import UdpInput

    parts = urlsplit(text)
    query = dict(parse_qsl(parts.query, keep_blank_values=True))
    interface = query.pop("iface", None)
    if query:
        raise ConfigError(flag, next(iter(query)), "no query key but iface (udp://ADDRESS:PORT?iface=eth1)")
    try:
        return UdpInput(text.split("?", 1)[0], interface)
    except ConfigError as error:
        raise ConfigError(
            flag, "iface" if error.key == "interface" else error.key, error.expected, error.got
        ) from None


def robot_ids(text: str) -> tuple[int, ...]:
    try:
        ids = tuple(int(item) for item in text.split(","))
    except ValueError:
        raise ConfigError("--robots", "", "comma-separated robot ids 0..15, e.g. 0,1,2", text) from None
    if not ids or any(not 0 <= robot <= 15 for robot in ids) or len(set(ids)) != len(ids):
        raise ConfigError("--robots", "", "distinct robot ids 0..15, e.g. 0,1,2", text)
    return ids


def overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The ``TeamConfig`` fields the flags give."""
    from robostack.model.rules import Division
    from robostack.model.world import TeamColor
    from robostack.team_config import RadioConfig

    fields: dict[str, Any] = {}
    if args.vision is not None:
        fields["vision"] = udp_input(args.vision, "--vision")
    if args.referee is not None:
        fields["referee"] = udp_input(args.referee, "--referee")
    if args.radio is not None:
        try:
            fields["radio"] = RadioConfig(args.radio)
        except ConfigError as error:
            raise ConfigError("--radio", "", error.expected, args.radio) from None
    if args.team is not None:
        fields.update(color=TeamColor[args.team.upper()], name=None)
    if args.team_name is not None:
        fields.update(name=args.team_name, color=None)
    if args.robots is not None:
        fields["robots"] = robot_ids(args.robots)
    if args.division is not None:
        fields["division"] = Division(args.division)
    if args.order is not None:
        if not Path(args.order).is_file():
            raise ConfigError("--order", "", "an existing ordering file", args.order)
        fields["ordering"] = os.path.abspath(args.order)
    return fields


def team_config(args: argparse.Namespace) -> Any:
    """The ``TeamConfig`` of ``--config`` with the flags' overrides, or of the flags alone."""
    from robostack.team_config import TeamConfig, load_team

    fields = overrides(args)
    flags = {"radio": "--radio", "robots": "--robots", "name": "--team-name", "name/color": "--team"}
    try:
        if args.config is not None:
            team = dataclasses.replace(load_team(args.config), **fields)
        else:
            for key, flag, what in (
                ("radio", "--radio", "a radio link URL"),
                ("robots", "--robots", "the robot ids"),
                ("color", "--team", "--team yellow|blue or --team-name NAME"),
            ):
                if key not in fields:
                    raise ConfigError(flag, "", f"{what}, or a team file (--config team.toml)")
            team = TeamConfig(**fields)
    except ConfigError as error:
        if error.source != "TeamConfig":
            raise
        raise ConfigError(flags.get(error.key, error.key), "", error.expected, error.got) from None
    team.team()  # an ordering the team refuses is refused now: one line naming the ordering file and key
    return team


def recording_path(target: str, now: datetime.datetime) -> str:
    """``--record``: a directory (it exists, or the name ends with /, and is then made) gets a file named from
    ``now``; a directory that cannot be made leaves a file that cannot be written, which ``main`` refuses."""
    if target.endswith(os.sep) or Path(target).is_dir():
        with contextlib.suppress(OSError):
            Path(target).mkdir(parents=True, exist_ok=True)
        return str(Path(target) / f"robostack-{now:%Y%m%d-%H%M%S}.mcap")
    return target


def _parser(prog: str) -> Parser:
    parser = Parser(prog=prog, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", metavar="TEAM.toml", help="the team file (examples/team.toml)")
    parser.add_argument("--vision", metavar="URL", help="udp://224.5.23.2:10006?iface=eth1 (the team file's)")
    parser.add_argument(
        "--referee", metavar="URL", help="udp://224.5.23.1:10003?iface=eth1 (the team file's)"
    )
    parser.add_argument("--radio", metavar="URL", help="the link: /dev/ttyUSB0?baud=921600, a pty, can://...")
    who = parser.add_mutually_exclusive_group()
    who.add_argument("--team", choices=COLORS, help="our colour, fixed for the match")
    who.add_argument(
        "--team-name", metavar="NAME", help="our name in the Referee's TeamInfo: the colour follows"
    )
    parser.add_argument("--robots", metavar="IDS", help="the robot ids we command, e.g. 0,1,2")
    parser.add_argument("--division", choices=("A", "B"), help="the field until vision sends its geometry")
    parser.add_argument("--order", metavar="ORDER.toml", help="the ordering the order-based team plays")
    parser.add_argument("--record", metavar="DIR|FILE", help="record everything to MCAP")
    add_foxglove_option(parser, " (watch the field while it plays)")
    parser.add_argument("--duration", type=seconds("seconds"), metavar="S", help="stop after S s (tests)")
    parser.add_argument(
        "--status-interval", type=float, default=5.0, metavar="S", help="health line every S s"
    )
    parser.add_argument(
        "--status-json", action="store_true", help="each health report as a JSON line on stdout"
    )
    parser.add_argument(
        "--verbose", action="store_true", help="log the link's and the stack's info lines too"
    )
    return parser


def main(argv: Sequence[str], prog: str) -> int:
    parser = _parser(prog)
    args = parser.parse_args(list(argv))
    if not 0.1 <= args.status_interval <= 3600:
        parser.error(f"--status-interval: expected seconds 0.1..3600, got {args.status_interval:g}")
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING, format=f"{prog}: %(message)s"
    )
    team = team_config(args)
    path = None
    if args.record is not None:
        from robostack.recording.output import check_writable

        path = recording_path(args.record, datetime.datetime.now(datetime.UTC))
        check_writable(path, "--record")  # the recorder's thread would find out with the loop running
    return _run(args, team, path, prog)


def _receivers(team: Any, prog: str) -> list[Any] | None:
    """The vision and the referee sockets, or ``None`` (said on stderr) when one cannot be opened."""
    from robostack.net.udp import ReceiverError, UdpReceiver

    receivers: list[UdpReceiver] = []
    for flag, source in (("--vision", team.vision), ("--referee", team.referee)):
        host, port = source.host_port
        try:
            receivers.append(UdpReceiver(host, port, source.interface, clock=clock))
        except ReceiverError as error:
            for receiver in receivers:
                receiver.close()
            stderr(f"{prog}: {flag} {source.address}: {error}")
            return None
    return receivers


def _run(args: argparse.Namespace, team: Any, path: str | None, prog: str) -> int:
    from robostack.daemon import Daemon, DaemonTiming, LinkKeeper, Status
    from robostack.pipeline import TeamPipeline
    from robostack.radio import RadioLink, open_link
    from robostack.recording import Recorder
    from robostack.recording.live import LiveViewError

    receivers = _receivers(team, prog)
    if receivers is None:
        return 2
    vision, referee = receivers
    try:
        live = live_view(args.foxglove, prog, verbose=args.verbose, pace="the field's own time")
    except LiveViewError as error:
        vision.close()
        referee.close()
        stderr(f"{prog}: --foxglove: {error}")
        return 2

    def opened(url: str) -> RadioLink:
        return open_link(url, clock=clock, stop_robots=team.robots)

    def report(status: Status) -> None:
        stderr(f"{prog}: {status.line()}")
        if args.status_json:
            print_json(status.as_dict())

    who = team.name if team.name is not None else team.color.name.lower()
    stderr(
        f"{prog}: {who}, robots {','.join(map(str, team.robots))}; vision {team.vision.address}, referee "
        f"{team.referee.address}, radio {team.radio.url}" + (f"; recording to {path}" if path else "")
    )
    pipeline = TeamPipeline(team.pipeline(), team.team())
    keeper = LinkKeeper(team.radio.url, opened, clock=clock)
    recorder = None if path is None else Recorder(path, clock=clock)
    timing = DaemonTiming(status_interval=args.status_interval)
    try:
        daemon = Daemon(
            pipeline,
            vision,
            referee,
            keeper,
            clock=clock,
            timing=timing,
            recorder=recorder,
            live=live,
            report=report,
        )
    except BaseException:
        keeper.close()
        if recorder is not None:
            recorder.close()
        if live is not None:
            live.close()
        vision.close()
        referee.close()
        raise
    previous = {number: signal.signal(number, lambda *_: daemon.stop()) for number in STOP_SIGNALS}
    try:
        daemon.run(args.duration)
        if daemon.health.ticks_since_report:  # the last part-interval, unless a report just ended one
            daemon.report(clock())
    finally:
        daemon.close()
        for number, handler in previous.items():
            signal.signal(number, handler)
    return _summary(daemon, recorder, path, prog)


def _summary(daemon: Daemon, recorder: Recorder | None, path: str | None, prog: str) -> int:
    """The last lines: why it stopped, whether the stop frames went out, what was recorded; the exit code."""
    why = "signal" if daemon.stopping else "--duration"
    stops = "stop frames sent" if daemon.stops_sent else "radio down: no stop frames (the robots' watchdogs)"
    stderr(f"{prog}: stopped ({why}) after {daemon.ticks} ticks in {clock() - daemon.start:.1f} s; {stops}")
    if recorder is None:
        return 0
    failed = "" if recorder.error is None else f", STOPPED: {recorder.error}"
    dropped = recorder.missing
    stderr(f"{prog}: recorded {recorder.written} messages to {path} ({dropped} dropped{failed})")
    return 0 if recorder.error is None else 1

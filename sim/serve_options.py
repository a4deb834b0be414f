"""``robostack sim serve``'s options for serving the field to another team: grSim's command port, tournament mode
and the field-line convention (``docs/decisions.md``, "grSim commands, tournament mode and field lines").

Kept apart from ``sim.cli`` so that the serve command only adds the options and passes on what they say.
"""

from __future__ import annotations

import argparse
from typing import NamedTuple

from robostack.errors import ConfigError
from robostack.model.world import TeamColor
from robostack.vision.codec import FieldLines
from sim.admission import LOCALHOST, TEAMS, Admission
from sim.grsim_server import COMMAND_PORT, STATUS_PORTS


class ServeOptions(NamedTuple):
    """What the options ask of ``FieldServer`` (and of ``MatchOptions.field_lines``)."""

    grsim_port: int | None
    grsim_status_ports: dict[TeamColor, int]
    admission: Admission | None
    field_lines: FieldLines


def add_serve_options(parser: argparse.ArgumentParser) -> None:
    grsim = parser.add_argument_group("grSim's protocol")
    grsim.add_argument(
        "--grsim-port",
        type=int,
        metavar="PORT",
        help=f"accept grSim_Packet commands and replacements on 127.0.0.1:PORT (grSim's is {COMMAND_PORT}; 0: any "
        "free port); off unless given",
    )
    for color in (TeamColor.BLUE, TeamColor.YELLOW):
        name = color.name.lower()
        grsim.add_argument(
            f"--grsim-{name}-status-port",
            type=int,
            default=STATUS_PORTS[color],
            metavar="PORT",
            help=f"where {name}'s Robots_Status goes on 127.0.0.1 (default {STATUS_PORTS[color]})",
        )
    tournament = parser.add_argument_group("tournament mode")
    tournament.add_argument(
        "--tournament",
        action="store_true",
        help="each team's robot control (simulation protocol and grSim commands) from one address only, the "
        "first to speak unless --team-address names it; simulation control and grSim replacement from "
        "--control-address only; everything else refused and counted",
    )
    tournament.add_argument(
        "--team-address",
        action="append",
        default=[],
        metavar="TEAM=IP",
        help="with --tournament: the one address TEAM (blue or yellow) is controlled from (repeatable)",
    )
    tournament.add_argument(
        "--control-address",
        default=LOCALHOST,
        metavar="IP",
        help=f"with --tournament: the one address simulation control comes from (default {LOCALHOST})",
    )
    parser.add_argument(
        "--field-lines",
        choices=[lines.value for lines in FieldLines],
        default=FieldLines.GRSIM.value,
        help="whose names the geometry packet gives the defense areas' side lines: grsim (default: "
        "LeftFieldLeftPenaltyStretch on +y) or ssl-vision (on -y)",
    )


def serve_options(args: argparse.Namespace, parser: argparse.ArgumentParser) -> ServeOptions:
    """The options read and checked; a mistake ends with ``parser.error`` naming the flag."""
    ports = {"--grsim-blue-status-port": args.grsim_blue_status_port}
    ports["--grsim-yellow-status-port"] = args.grsim_yellow_status_port
    for flag, port in ports.items():
        if not 1 <= port <= 65_535:
            parser.error(f"{flag}: expected a UDP port 1..65535, got {port}")
    if args.grsim_port is not None and not 0 <= args.grsim_port <= 65_535:
        parser.error(f"--grsim-port: expected a UDP port 0..65535 (0: any free one), got {args.grsim_port}")
    simulation = None if args.no_simulation_protocol else args.simulation_port
    if simulation is not None and not 0 <= simulation <= 65_533:
        parser.error(
            f"--simulation-port: expected a UDP port 1..65533 (+1 blue, +2 yellow) or 0 (any free ones), "
            f"got {simulation}"
        )
    _check_distinct(_ports(args, simulation), parser)
    admission = None
    if args.tournament:
        admission = _admission(args, parser)
    elif args.team_address or args.control_address != LOCALHOST:
        parser.error("--team-address and --control-address: only with --tournament")
    return ServeOptions(
        args.grsim_port,
        {TeamColor.BLUE: args.grsim_blue_status_port, TeamColor.YELLOW: args.grsim_yellow_status_port},
        admission,
        FieldLines(args.field_lines),
    )


def _ports(args: argparse.Namespace, simulation: int | None) -> list[tuple[str, int]]:
    """Every port on 127.0.0.1 the field listens on or sends to, by the flag that gives it (0: any free one,
    never the same as another)."""
    ports = [("--vision-port", args.vision_port), ("--referee-port", args.referee_port)]
    if simulation:
        ports += [("--simulation-port", simulation), ("--simulation-port + 1 (blue)", simulation + 1)]
        ports.append(("--simulation-port + 2 (yellow)", simulation + 2))
    if args.grsim_port is not None:  # the status ports are sent to only with grSim's commands on
        ports += [("--grsim-port", args.grsim_port)] if args.grsim_port else []
        ports.append(("--grsim-blue-status-port", args.grsim_blue_status_port))
        ports.append(("--grsim-yellow-status-port", args.grsim_yellow_status_port))
    return ports


def _check_distinct(ports: list[tuple[str, int]], parser: argparse.ArgumentParser) -> None:
    """Two uses of one port cross two streams: the field would read its own vision as blue's robot control, or
    a stack get Referee packets on its vision socket."""
    first: dict[int, str] = {}
    for flag, port in ports:
        if port in first:
            parser.error(f"{first[port]} and {flag}: expected different ports, got {port} for both")
        first[port] = flag


def _admission(args: argparse.Namespace, parser: argparse.ArgumentParser) -> Admission:
    teams: dict[str, str] = {}
    for text in args.team_address:
        team, equals, address = text.partition("=")
        if not equals or team not in TEAMS or team in teams:
            parser.error(f"--team-address: expected blue=IP or yellow=IP, each team once, got {text!r}")
        teams[team] = address
    try:
        return Admission(teams=teams, control=args.control_address)
    except ConfigError as error:
        flag = "--control-address" if error.key == "control" else "--team-address"
        parser.error(f"{flag}: expected an IP address such as 127.0.0.2, got {error.got!r}")
        raise  # parser.error exits; this line is for the type checker

"""``robostack referee``: look at what the game controller sends (``dump``).

By default each packet goes through the GameState machine and the line is the game in *our* terms (phase,
for whom, the limits that apply now); ``--raw`` prints the decoded packet instead. The dump sees no vision,
so a kickoff or free kick turns into RUNNING only by the rule's timeout, not by the ball moving.
"""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Sequence
from enum import Enum
from typing import Any

from robostack.cli._common import Parser
from robostack.cli._listen import add_listen_options, check_listen_options, emit, listen

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "game-controller input: dump the game state (or --raw the Referee packets)"


def _plain(value: Any) -> Any:
    """A decoded message as JSON-able data: enums by name, dataclasses as objects, tuples as lists."""
    if isinstance(value, Enum):
        return value.name
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {field.name: _plain(getattr(value, field.name)) for field in dataclasses.fields(value)}
    if isinstance(value, tuple | list):
        return [_plain(item) for item in value]
    return value


def _text(line: dict[str, Any]) -> str:
    yellow, blue = line["yellow"], line["blue"]
    placement = line["designated_position"]
    where = f" at ({placement[0]:+.3f},{placement[1]:+.3f})" if placement else ""
    return (
        f"t={line['packet_timestamp']:.3f} {line['stage']} {line['command']}#{line['command_counter']}{where}"
        f" {yellow['name'] or 'yellow'} {yellow['score']}:{blue['score']} {blue['name'] or 'blue'}"
        f" rejected={line['rejected']}"
    )


def _state_text(line: dict[str, Any]) -> str:
    side = f" for {line['side']}" if line["side"] else ""
    speed = line["max_speed"]
    limit = "no speed limit" if speed is None or speed == float("inf") else f"max {speed:g} m/s"
    limits = f"{limit}, {line['ball_distance']:g} m from the ball"
    score = (
        f"{line['our_name'] or 'us'} {line['our_score']}:{line['their_score']} {line['their_name'] or 'them'}"
    )
    return f"t={line['t']:.3f} {line['phase']}{side} ({limits}) {score} rejected={line['rejected']}"


def _game_state_config(args: argparse.Namespace, parser: argparse.ArgumentParser) -> Any:
    from robostack.model.rules import Division
    from robostack.model.world import TeamColor
    from robostack.referee.state_machine import GameStateConfig

    if (args.our_color is None) == (args.our_name is None):
        parser.error("--our-color or --our-name: expected exactly one (which team is ours), or --raw")
    color = None if args.our_color is None else TeamColor[args.our_color.upper()]
    return GameStateConfig(our_color=color, our_name=args.our_name, division=Division(args.division))


def _dump(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    check_listen_options(args, parser)
    from robostack.net.decoding import Datagram, DecodingReceiver
    from robostack.referee.messages import RefereeMessage
    from robostack.referee.receiver import open_referee
    from robostack.referee.state_machine import GameStateMachine

    if args.raw and (args.our_color or args.our_name):  # the packet is the same for both teams
        parser.error("--our-color/--our-name: only without --raw (the game state in our terms)")
    machine = None if args.raw else GameStateMachine(_game_state_config(args, parser))

    def handle(datagram: Datagram[RefereeMessage], receiver: DecodingReceiver[RefereeMessage]) -> bool:
        message = datagram.message
        if message is None:
            return False
        if machine is None:
            emit({**_plain(message), "rejected": receiver.rejections.total}, args.json, _text)
            return True
        machine.update(message, datagram.receive_time)
        state = machine.state(datagram.receive_time)
        # The game state is in our terms; the referee's own stage and command are added for the log reader.
        wire = {"stage": message.stage.name, "command": message.command.name}
        line = {"t": datagram.receive_time, **_plain(state), **wire, "ready": state.ready}
        emit({**line, "rejected": receiver.rejections.total}, args.json, _state_text)
        return True

    return listen(args, parser.prog, open_referee, handle)


def main(argv: Sequence[str], prog: str) -> int:
    from robostack.referee.receiver import REFEREE_ADDRESS, REFEREE_PORT

    parser = Parser(prog=prog, description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    dump = commands.add_parser("dump", help="one line per Referee packet: the GameState, or --raw the packet")
    add_listen_options(dump, REFEREE_ADDRESS, REFEREE_PORT)
    dump.add_argument("--raw", action="store_true", help="the decoded packet (seconds, metres), no GameState")
    dump.add_argument("--our-color", choices=("yellow", "blue"), help="our team's colour for this match")
    dump.add_argument("--our-name", help="our team's name as the game controller knows it")
    dump.add_argument("--division", choices=("A", "B"), default="A", help="the rules' division (default A)")
    dump.set_defaults(run=_dump, parser=dump)
    args = parser.parse_args(list(argv))
    code: int = args.run(args, args.parser)
    return code

"""``robostack referee``: look at what the game controller sends (``dump``)."""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Sequence
from enum import Enum
from typing import Any

from robostack.commands._common import Parser
from robostack.commands._listen import add_listen_options, check_listen_options, emit, listen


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


def _dump(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    check_listen_options(args, parser)
    from robostack.net.decoding import Datagram, DecodingReceiver
    from robostack.referee.messages import RefereeMessage
    from robostack.referee.receiver import open_referee

    def handle(datagram: Datagram[RefereeMessage], receiver: DecodingReceiver[RefereeMessage]) -> bool:
        if datagram.message is None:
            return False
        emit({**_plain(datagram.message), "rejected": receiver.rejections.total}, args.json, _text)
        return True

    return listen(args, parser.prog, open_referee, handle)


def main(argv: Sequence[str], prog: str) -> int:
    from robostack.referee.receiver import REFEREE_ADDRESS, REFEREE_PORT

    parser = Parser(prog=prog, description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    dump = commands.add_parser("dump", help="one line per Referee packet, decoded (seconds, metres)")
    add_listen_options(dump, REFEREE_ADDRESS, REFEREE_PORT)
    dump.set_defaults(run=_dump, parser=dump)
    args = parser.parse_args(list(argv))
    code: int = args.run(args, args.parser)
    return code

"""``robostack config``: check a team file and print the configuration it resolves to.

``check`` reads the file as the field daemon will (every default filled in, the ordering path resolved relative
to the file, the order-based team built from that ordering) without opening a socket or a port. Any mistake in
the file is one line on stderr and exit code 2; an EA name the ordering file gives that the team does not know
is one line naming the ordering file, the key (``order[3]``, ``phases.stop[0]``) and the name.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from robostack.cli._common import Parser, print_json
from robostack.config import to_table, to_toml

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "team files: check one and print the resolved configuration"


def _check(args: argparse.Namespace) -> int:
    from robostack.team_config import load_team

    table = to_table(load_team(args.file))
    if args.json:
        print_json(table)
    else:
        print(f"# {args.file}: a valid team file, resolved (every default filled in)")
        print(to_toml(table), end="")
    return 0


def main(argv: Sequence[str], prog: str) -> int:
    parser = Parser(prog=prog, description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    check = commands.add_parser("check", help="validate a team file and print the resolved configuration")
    check.add_argument("file", metavar="TEAM.toml", help="a team file, e.g. examples/team.toml")
    check.add_argument("--json", action="store_true", help="print JSON instead of TOML")
    check.set_defaults(run=_check)

    args = parser.parse_args(argv)
    code: int = args.run(args)
    return code

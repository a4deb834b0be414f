"""``robostack GROUP ...``: the command line.

Each group lives in ``robostack/cli/<group>.py`` and is imported only when it is used, so that
``robostack radio ...`` does not pay for numpy or protobuf it does not need. A group module exposes
``main(argv, prog) -> int``. User mistakes (``ConfigError``) become one line on stderr and exit code 2;
anything else is a bug and keeps its traceback.

This is the only place that may read the environment or the wall clock on behalf of the pipeline, and pass
them in (shared/DESIGN.md §4).
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Sequence

from robostack import __version__
from robostack.errors import ConfigError

# group name -> (module, one-line help). Add a group by adding a line here.
GROUPS: dict[str, tuple[str, str]] = {
    "analyze": (
        "robostack.cli.analyze",
        "Theorem 1 bounds, coding complexity, Monte-Carlo of the chain",
    ),
    "plan": ("robostack.cli.plan", "merge plans into orderings (Fig. 3) and check Theorem 1"),
    "log": ("robostack.cli.log", "official SSL log files: info"),
    "vision": ("robostack.cli.vision", "SSL-Vision input: dump what the cameras send"),
    "referee": (
        "robostack.cli.referee",
        "game-controller input: dump the game state (or --raw the Referee packets)",
    ),
    "radio": ("robostack.cli.radio", "radio frames: encode, decode, golden vectors, ping a link"),
    "config": ("robostack.cli.config", "team files: check one and print the resolved configuration"),
    # The simulator is not part of the stack: its command group lives in sim/ and loads only when asked.
    "sim": ("sim.cli", "the simulated field: play an in-process match, or serve it to another process"),
}

EXIT_USAGE = 2


def _usage() -> str:
    width = max(len(name) for name in GROUPS)
    lines = [
        "usage: robostack GROUP [ARGS...]   (robostack GROUP --help for a group's commands)",
        "",
        "groups:",
    ]
    lines += [f"  {name:<{width}}  {summary}" for name, (_, summary) in GROUPS.items()]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ("-h", "--help"):
        print(_usage())
        return 0
    if args[0] == "--version":
        print(f"robostack {__version__}")
        return 0
    group = args[0]
    if group not in GROUPS:
        print(f"robostack: unknown group {group!r}; expected one of {', '.join(GROUPS)}", file=sys.stderr)
        return EXIT_USAGE
    return _run_group(group, args[1:])


def _run_group(group: str, argv: list[str]) -> int:
    module = importlib.import_module(GROUPS[group][0])
    try:
        code: int = module.main(argv, prog=f"robostack {group}")
    except ConfigError as error:
        print(f"robostack {group}: {error}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # The reader went away (`robostack ... | head`); nothing left to say.
        return 0
    return code

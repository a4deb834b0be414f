"""``robostack replay FILE.mcap --check``: re-run each recorded team on its recorded inputs and clock, and
compare every radio frame it sends with the recorded one, byte for byte.

Exit 0 and ``identical N/N ticks`` per team when every tick (``--from``/``--to``: every tick in that
window) and the close's stop frames, when recorded, sent the recorded bytes; exit 1 and each team's first
difference (tick, time, robot, field, recorded vs replayed) otherwise. A file that is missing, is no MCAP
file or holds no team's ``/config`` is one line and exit 2. The replay does not sleep: its speed (recorded
seconds per wall second) is printed. The wall clock is read here, around the replay, never inside it.
"""

from __future__ import annotations

import argparse
import logging
import math
import time
from collections.abc import Sequence

from robostack.cli._common import Parser, print_json

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "replay a recording on its recorded inputs and clock: --check compares every radio frame"


def _check(args: argparse.Namespace) -> int:
    from robostack.replay import read_log, replay_team

    started = time.perf_counter()
    log = read_log(args.file)
    results, walls = [], []
    for team in log.teams:
        before = time.perf_counter()
        results.append(
            replay_team(team, log.source, from_s=args.from_s, to_s=args.to_s, finished=log.finished)
        )
        walls.append(time.perf_counter() - before)
    wall = time.perf_counter() - started
    span = max((result.end_s - result.start_s for result in results), default=0.0)
    speed = span / wall if wall > 0 else float("inf")
    if args.json:
        print_json(
            {
                "file": args.file,
                "finished": log.finished,
                "identical": all(result.ok for result in results),
                "teams": [
                    {
                        "team": result.team,
                        "ticks": result.ticks,
                        "identical_ticks": result.identical,
                        "close": result.close,
                        "wall_s": team_wall,
                        "first_difference": None
                        if result.first is None
                        else {"tick": result.first.tick, "t": result.first.t, "what": result.first.what},
                    }
                    for result, team_wall in zip(results, walls, strict=True)
                ],
                "recorded_s": span,
                "wall_s": wall,
                "speed": speed,
            }
        )
    else:
        if not log.finished:
            print(f"{args.file}: not finished (killed?): replayed up to the cut")
        for result, team_wall in zip(results, walls, strict=True):
            team_speed = (result.end_s - result.start_s) / team_wall if team_wall > 0 else float("inf")
            print(
                f"{result.team}: identical {result.identical}/{result.ticks} ticks, close {result.close} "
                f"({team_speed:.1f} recorded s per wall s)"
            )
            if result.first is not None:
                where = "the close" if result.first.tick is None else f"tick {result.first.tick}"
                print(
                    f"{result.team}: first difference at {where} (t = {result.first.t:.3f} s): "
                    f"{result.first.what}"
                )
        print(
            f"replayed {span:.3f} s of recording ({len(results)} team{'s' if len(results) != 1 else ''}) "
            f"in {wall:.3f} s: {speed:.1f} recorded s per wall s"
        )
    return 0 if all(result.ok for result in results) else 1


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds >= 0, got {text!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"expected seconds >= 0, got {text!r}")
    return value


def main(argv: Sequence[str], prog: str) -> int:
    parser = Parser(prog=prog, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("file", metavar="FILE.mcap", help="a recording (robostack sim --record)")
    parser.add_argument(
        "--check", action="store_true", required=True, help="compare every radio frame with the recorded one"
    )
    parser.add_argument(
        "--from",
        dest="from_s",
        type=_seconds,
        default=0.0,
        metavar="S",
        help="compare from S s after the first tick (the ticks before still run: the stack needs its history)",
    )
    parser.add_argument(
        "--to",
        dest="to_s",
        type=_seconds,
        default=math.inf,
        metavar="S",
        help="stop S s after the first tick",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument(
        "--verbose", action="store_true", help="show the replayed stack's own log (its alerts)"
    )
    args = parser.parse_args(argv)
    if not args.verbose:  # the replayed stack's alerts are in the recording already
        logging.getLogger("robostack").setLevel(logging.ERROR)
    return _check(args)

"""``robostack tournament``: N seeded games between two named teams on a local process pool or Ray, and their summary.

A command group of its own, registered by the ``sim`` package (``tournament = "sim.tournament_cli"`` in
pyproject.toml), for the reason ``robostack sim`` is: the stack never names the simulator. The progress bar is
tqdm's, on stderr, and only when stderr is a terminal (and not ``--no-progress``), so ``--json`` output on a pipe
stays one clean line. It reads the wall clock only to report how long the tournament took.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from robostack.cli._common import Parser, print_json, print_table, seconds, seed, stderr
from robostack.errors import ConfigError
from robostack.recording.output import check_writable
from sim.camera import PROFILES
from sim.runner import MATCHES
from sim.teams import described, parse_team
from sim.tournament import EXECUTORS, play, schedule, summarise

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "play N seeded games between two named teams and report goals, wins, the goal difference's CI"


def _parser(prog: str) -> Parser:
    parser = Parser(
        prog=prog,
        description="Play N seeded in-process games between two teams (game i: seed S0+i; home plays yellow "
        "in even games and blue in odd ones, which also swaps the half it defends), several at a time on a "
        "local process pool (or as Ray tasks), and report goals, wins/draws/losses, the mean goal difference per "
        "game with a 95% confidence interval, shots, passes completed, possession, rule violations and each EA's "
        "share of robot-time. The same seeds give the same tournament for any --jobs and either --executor.",
        epilog=f"teams: {described()}",
    )
    parser.add_argument("--home", required=True, help="the home team, NAME[:ARG] (see below)")
    parser.add_argument("--away", required=True, help="the away team, NAME[:ARG]")
    parser.add_argument("--games", type=int, default=10, help="number of games (default 10)")
    add_game_options(parser)
    parser.add_argument(
        "--record",
        metavar="DIR",
        help="record every game (both stacks) into DIR as game-III-seed-S.mcap: robostack analyze log reads them",
    )
    return parser


def add_game_options(parser: Parser) -> None:
    """The options of how games are played and reported, shared with ``robostack search``: match, duration,
    seed, camera, jobs, executor, address, json, no-progress (their types and :func:`check_game_options` check
    them)."""
    parser.add_argument("--match", choices=sorted(MATCHES), default="2v2", help="match format (default 2v2)")
    parser.add_argument(
        "--duration",
        type=seconds("seconds of sim time"),
        default=60.0,
        help="seconds of sim time a game (default 60)",
    )
    parser.add_argument("--seed", type=seed, default=0, help="seed of the first game, S0 (default 0)")
    parser.add_argument(
        "--camera", choices=sorted(PROFILES), default="realistic", help="camera profile (default realistic)"
    )
    parser.add_argument(
        "--jobs", type=int, default=os.cpu_count() or 1, help="games played at once (default: CPU count)"
    )
    parser.add_argument(
        "--executor",
        choices=EXECUTORS,
        default="local",
        help="where the games run: local (a process pool of --jobs; default) or ray (Ray tasks; the cluster "
        "extra: pip install 'robostack[cluster]'). The same seeds give the same results on either",
    )
    parser.add_argument(
        "--address",
        help="with --executor ray: the Ray cluster to use (auto: the one this machine is in); default a local "
        "Ray instance of --jobs CPUs, started and stopped with the command",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")


def check_game_options(args: argparse.Namespace, parser: Parser) -> None:
    """``parser.error`` (exit 2, one line) for a game count, job count or address that cannot be (the duration
    and the seed are their argparse types')."""
    if args.games < 1:
        parser.error(f"--games: expected at least 1, got {args.games}")
    if args.jobs < 1:
        parser.error(f"--jobs: expected at least 1, got {args.jobs}")
    if args.address is not None and args.executor != "ray":
        parser.error("--address: only with --executor ray")


def _record_dir(path: str | None) -> str | None:
    """``--record DIR``, made if missing; a path that is a file or cannot be made is the user's mistake."""
    if path is None:
        return None
    try:
        Path(path).mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ConfigError(
            path, "--record", "a directory for the games' recordings", error.strerror or str(error)
        ) from None
    return path


def main(argv: Sequence[str], prog: str) -> int:
    parser = _parser(prog)
    args = parser.parse_args(list(argv))
    check_game_options(args, parser)
    home, away = parse_team(args.home, "--home"), parse_team(args.away, "--away")  # ConfigError: exit 2
    logging.basicConfig(level=logging.ERROR, format=f"{prog}: %(message)s")
    specs = schedule(
        home,
        away,
        match=args.match,
        games=args.games,
        duration_s=args.duration,
        seed=args.seed,
        camera=args.camera,
        record_dir=_record_dir(args.record),
    )
    for spec in specs:  # each game's recorder opens its file in a worker, and nothing reports its failure
        if spec.record is not None:
            check_writable(spec.record, "--record")
    from tqdm import tqdm

    start = time.perf_counter()
    show = not args.no_progress and sys.stderr.isatty()
    with tqdm(total=len(specs), desc="games", unit="game", file=sys.stderr, disable=not show) as bar:
        records = play(
            specs,
            jobs=args.jobs,
            done=lambda record: bar.update(1),
            executor=args.executor,
            address=args.address,
        )
    report: dict[str, Any] = {
        **summarise(records),
        "home": str(home),
        "away": str(away),
        "match": args.match,
        "duration_s": args.duration,
        "seed": args.seed,
        "camera": args.camera,
        "executor": args.executor,
        "wall_time_s": round(time.perf_counter() - start, 3),
    }
    failed = [record for record in records if record.recording_error or record.recording_dropped]
    if args.record is not None:
        report["recordings"] = [spec.record for spec in specs]
        report["recording_failures"] = [
            {
                "game": record.index,
                "file": specs[record.index].record,
                "error": record.recording_error,
                "dropped": record.recording_dropped,
            }
            for record in failed
        ]
    if args.json:
        print_json(report)
    else:
        _print_text(report)
        if args.record is not None:
            print(
                f"recorded {len(specs) - len(failed)} of {len(specs)} games whole into {args.record} "
                f"(robostack analyze log {Path(args.record) / '*.mcap'})"
            )
    for failure in report.get("recording_failures", ()):
        stopped = f", STOPPED: {failure['error']}" if failure["error"] else ""
        stderr(f"{prog}: {failure['file']}: {failure['dropped']} messages dropped{stopped}")
    return 1 if failed else 0


def _print_text(report: dict[str, Any]) -> None:
    low, high = report["goal_diff_ci95"]
    interval = "n/a (fewer than 2 games)" if low is None else f"[{low:+.2f}, {high:+.2f}]"
    print(
        f"{report['home']} (home) vs {report['away']} (away): {report['games']} games of {report['match']}, "
        f"{report['duration_s']:g} s each, seeds {report['seed']}..{report['seed'] + report['games'] - 1}, "
        f"{report['wall_time_s']:.1f} s"
    )
    print(
        f"home won {report['wins']}, drew {report['draws']}, lost {report['losses']}; goal difference per game "
        f"{report['goal_diff_mean']:+.2f}, 95% CI {interval}"
    )

    def kinds(counts: dict[str, int]) -> str:
        return ", ".join(f"{kind} {count}" for kind, count in counts.items() if count) or "none"

    rows = [
        ("goals", report["goals"]["home"], report["goals"]["away"]),
        ("shots", report["shots"]["home"], report["shots"]["away"]),
        ("passes completed", report["passes"]["home"], report["passes"]["away"]),
        ("possession", f"{report['possession']['home']:.0%}", f"{report['possession']['away']:.0%}"),
        ("rule violations", kinds(report["violations"]["home"]), kinds(report["violations"]["away"])),
    ]
    print_table(rows, header=("", "home", "away"))
    for side, share in (("home", report["ea_share"]), ("away", report["ea_share_away"])):
        if share:
            print(f"{side} EA share of robot-time: " + ", ".join(f"{k} {v:.0%}" for k, v in share.items()))

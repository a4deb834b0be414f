"""``robostack search``: rank the merges of plans by Theorem 1's rate, play the best few, and report.

The whole loop of choosing an ordering from measured p̂ (the paper leaves the choice among merges to future
work): every distinct merge of the plans (``robostack plan merge``) ranked by its rate r from the p̂ file
(``robostack analyze log --p-file-out``), the best ``--top`` of them and a reference ordering (the paper's by
default) each played in ``--games`` seeded games against one opponent (the baseline by default) — the same seeds
for every candidate, so each candidate's goal difference is also compared with the reference's game by game —
and the result as intervals. Each merge is written as an ordering file into ``--out`` (its running ``order``,
the reference's ``[phases]``), so that any candidate can be played again with ``--home order:FILE``.

A command group of the ``sim`` package, as ``robostack tournament`` is (the stack never names the simulator);
the games run on the same executors (a local process pool, or Ray tasks). It reads the wall clock only to
report how long the search took.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager, nullcontext
from pathlib import Path
from typing import Any

from robostack.cli._common import Parser, print_json, print_table
from robostack.core.planfile import load_p_hat, load_phase_orderings, load_plans
from robostack.core.plans import MAX_ORDERINGS, MergeLimitError, enumerate_merges, rank_merges
from robostack.errors import ConfigError
from robostack.soccer.ordered import PAPER_ORDERING
from sim.teams import parse_team
from sim.tournament import GameRecord, mean_ci95, play, ray_session, schedule, summarise
from sim.tournament_cli import add_game_options, check_game_options

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "rank the merges of plans by r from measured p̂, play the best against an opponent, report"


def _parser(prog: str) -> Parser:
    parser = Parser(prog=prog, description=__doc__.split("\n\n")[1].replace("\n", " ").replace("``", ""))
    parser.add_argument("--plans", required=True, metavar="PLANS.toml", help="mission and [plans] to merge")
    parser.add_argument(
        "--p-file", required=True, metavar="PHAT.toml", help="p̂ per EA (robostack analyze log --p-file-out)"
    )
    parser.add_argument(
        "--top", type=int, default=3, help="how many of the best-ranked merges to play (default 3)"
    )
    parser.add_argument("--games", type=int, default=10, help="games per candidate (default 10)")
    parser.add_argument("--against", default="baseline", help="the opponent, NAME[:ARG] (default baseline)")
    parser.add_argument(
        "--reference",
        metavar="ORDER.toml",
        default=str(PAPER_ORDERING),
        help="an ordering file played beside the merges, and whose [phases] each merge gets (default the "
        "paper's, robostack/soccer/orderings/paper.toml)",
    )
    add_game_options(parser)
    parser.add_argument(
        "--out",
        default="build/search",
        metavar="DIR",
        help="where the merges' ordering files go (build/search)",
    )
    return parser


def _check(args: argparse.Namespace, parser: Parser) -> None:
    if args.top < 1:
        parser.error(f"--top: expected at least 1, got {args.top}")
    check_game_options(args, parser)


def _write_ordering(path: Path, order: Sequence[str], phases: dict[str, tuple[str, ...]], note: str) -> str:
    """An ordering file as ``--home order:FILE`` reads it: ``order`` and the ``[phases]`` table (EA names are
    plain identifiers, so a JSON list of them is a TOML array)."""
    lines = [f"# {note}", f"order = {json.dumps(list(order))}", "", "[phases]"]
    lines += [f"{name} = {json.dumps(list(steps))}" for name, steps in phases.items()]
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    except OSError as error:
        raise ConfigError(str(path), "--out", "a directory for the ordering files", error.strerror) from None
    return str(path)


def _candidates(args: argparse.Namespace) -> tuple[int, list[dict[str, Any]]]:
    """How many merges there are, and the ones to play: the best ``--top`` by r, then the reference (with its
    rank among the merges, ``None`` when it is not one of them)."""
    plans = load_plans(args.plans)
    try:
        orderings = enumerate_merges(plans.plans, limit=MAX_ORDERINGS)
    except MergeLimitError as error:
        raise ConfigError(args.plans, "plans", f"plans whose merge is enumerable ({error})") from None
    ranked = rank_merges(orderings, load_p_hat(args.p_file, plans.actions))
    reference, phases = load_phase_orderings(args.reference)
    where = next((index for index, (_, order) in enumerate(ranked) if order == reference), None)
    candidates = []
    for index, (rate, order) in enumerate(ranked[: args.top]):
        note = f"merge ranked {index + 1} of {len(ranked)} by r = {rate:.6g} ({args.plans}, {args.p_file})"
        path = _write_ordering(Path(args.out) / f"merge-{index + 1:03d}.toml", order, phases, note)
        candidates.append({"rank": index + 1, "r": rate, "ordering": list(order), "file": path})
    candidates.append(
        {
            "rank": None if where is None else where + 1,
            "r": None if where is None else ranked[where][0],
            "ordering": list(reference),
            "file": args.reference,
            "reference": True,
        }
    )
    return len(ranked), candidates


def _result(records: Sequence[GameRecord], reference: Sequence[GameRecord] | None) -> dict[str, Any]:
    """One candidate's games, from its view; against the reference's games of the same seeds when given."""
    summary = summarise(records)
    out = {
        key: summary[key] for key in ("games", "wins", "draws", "losses", "goal_diff_mean", "goal_diff_ci95")
    }
    out["goals"] = [summary["goals"]["home"], summary["goals"]["away"]]
    if reference is not None:
        paired = [
            float((mine.goals[0] - mine.goals[1]) - (theirs.goals[0] - theirs.goals[1]))
            for mine, theirs in zip(records, reference, strict=True)
        ]
        mean, (low, high) = mean_ci95(paired)
        out["vs_reference_mean"] = round(mean, 6)
        out["vs_reference_ci95"] = [
            None if low is None else round(low, 6),
            None if high is None else round(high, 6),
        ]
    return out


@contextmanager
def _session(args: argparse.Namespace) -> Iterator[None]:
    """One Ray session for every candidate's games (one instance started, not one per candidate)."""
    with ray_session(args.jobs, args.address) if args.executor == "ray" else nullcontext():
        yield


def main(argv: Sequence[str], prog: str) -> int:
    parser = _parser(prog)
    args = parser.parse_args(list(argv))
    _check(args, parser)
    opponent = parse_team(args.against, "--against")
    count, candidates = _candidates(args)
    logging.basicConfig(level=logging.ERROR, format=f"{prog}: %(message)s")
    from tqdm import tqdm

    start = time.perf_counter()
    show = not args.no_progress and sys.stderr.isatty()
    played: list[list[GameRecord]] = []
    total = args.games * len(candidates)
    with (
        _session(args),
        tqdm(total=total, desc="games", unit="game", file=sys.stderr, disable=not show) as bar,
    ):
        for candidate in candidates:
            specs = schedule(
                parse_team(
                    f"order:{candidate['file']}", "--reference" if candidate.get("reference") else "--out"
                ),
                opponent,
                match=args.match,
                games=args.games,
                duration_s=args.duration,
                seed=args.seed,
                camera=args.camera,
            )
            played.append(
                play(
                    specs,
                    jobs=args.jobs,
                    done=lambda record: bar.update(1),
                    executor=args.executor,
                    address=args.address,
                )
            )
    reference = played[-1]
    for candidate, records in zip(candidates, played, strict=True):
        candidate.update(_result(records, None if candidate.get("reference") else reference))
    report = {
        "merges": count,
        "plans": args.plans,
        "p_file": args.p_file,
        "against": str(opponent),
        "match": args.match,
        "duration_s": args.duration,
        "seed": args.seed,
        "games": args.games,
        "executor": args.executor,
        "candidates": candidates,
        "wall_time_s": round(time.perf_counter() - start, 3),
    }
    if args.json:
        print_json(report)
    else:
        _print_text(report)
    return 0


def _interval(pair: Sequence[float | None]) -> str:
    low, high = pair
    return "n/a" if low is None or high is None else f"[{low:+.2f}, {high:+.2f}]"


def _print_text(report: dict[str, Any]) -> None:
    print(
        f"{report['merges']} merges of {report['plans']} ranked by r from {report['p_file']}; each candidate "
        f"played {report['games']} games of {report['match']} ({report['duration_s']:g} s, seeds "
        f"{report['seed']}..{report['seed'] + report['games'] - 1}) against {report['against']}, "
        f"{report['wall_time_s']:.1f} s"
    )
    rows = []
    for candidate in report["candidates"]:
        rank = "-" if candidate["rank"] is None else str(candidate["rank"])
        name = "reference" if candidate.get("reference") else Path(candidate["file"]).name
        rows.append(
            [
                name,
                rank,
                "-" if candidate["r"] is None else f"{candidate['r']:.6g}",
                f"{candidate['wins']}-{candidate['draws']}-{candidate['losses']}",
                f"{candidate['goals'][0]}:{candidate['goals'][1]}",
                f"{candidate['goal_diff_mean']:+.2f} {_interval(candidate['goal_diff_ci95'])}",
                "-"
                if "vs_reference_mean" not in candidate
                else f"{candidate['vs_reference_mean']:+.2f} {_interval(candidate['vs_reference_ci95'])}",
            ]
        )
    print_table(
        rows, ["candidate", "rank", "r", "W-D-L", "goals", "goal diff / game (95% CI)", "vs reference"]
    )
    for candidate in report["candidates"]:
        label = "reference" if candidate.get("reference") else Path(candidate["file"]).name
        print(f"  {label}: {' < '.join(candidate['ordering'])}")

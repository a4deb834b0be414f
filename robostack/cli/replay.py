"""``robostack replay FILE.mcap``: re-run a recorded stack on its recorded inputs and clock.

- ``--check``: each recorded team re-run as recorded, every radio frame compared with the recorded one, byte
  for byte. Exit 0 and ``identical N/N ticks`` per team when every tick (``--from``/``--to``: every tick in
  that window) and the close's stop frames, when recorded, sent the recorded bytes; exit 1 and each team's
  first difference (tick, time, robot, field, recorded vs replayed) otherwise.
- ``--order OTHER.toml [-o WHATIF.mcap]``: a what-if. Each recorded order-based team (``--team``: that one)
  re-run under another ordering file; printed: the ticks, robots and robot-ticks that decided differently,
  per EA, and the first difference. Exit 0: the frames differ by design. Open loop: the robots moved as the
  recorded ordering drove them. ``-o`` records the what-if as a new recording (``--check`` replays it).
- A converted SSL log (``robostack log convert``: datagrams only): our order-based team plays it as
  ``--team yellow|blue`` or as the team the referee calls ``--team-name NAME``, under ``--order`` (the paper's
  ordering by default); printed: the ticks run and each EA's share. ``-o`` records it. ``--check`` has nothing
  to compare with (exit 2).

A file that is missing, is no MCAP file, holds no team's ``/config``, a team a replay cannot rebuild, an ordering
file that is missing or wrong, a team that is not order-based for ``--order``, a ``--from``/``--to`` window
without a tick, a ``--team-name`` the log's referee never gives, an ``-o`` that cannot be written: one line and
exit 2, before anything replays (checked here, in this process, before any team's replay starts). The
replay does not sleep: its speed (recorded seconds per wall second) is printed; a progress bar on stderr when it
is a terminal (not with ``--json``). The wall clock is read here, around the replay, never inside it.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import math
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

from robostack.cli._common import Parser, print_json
from robostack.errors import ConfigError

# The line `robostack --help` shows; read from this source without importing it (robostack/cli).
SUMMARY = "replay a recording on its recorded inputs and clock: --check, or a what-if under --order"

OPEN_LOOP = (
    "open loop: the inputs are what the recorded ordering's robots did; how the robots would have moved "
    "under the what-if ordering cannot be replayed"
)


def _check(args: argparse.Namespace, log: Any, teams: list[Any]) -> int:
    from robostack.replay import replay_team
    from robostack.replay.replayer import check_team

    for team in teams:  # here: no team replays before a bad one is found
        check_team(team, log.source)
    _in_window(args, log.source, teams)
    results, walls, span, wall, _ = _each(
        args,
        teams,
        lambda team, recorder, bar: replay_team(
            team, log.source, from_s=args.from_s, to_s=args.to_s, finished=log.finished, progress=bar
        ),
    )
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
                **_speed(span, wall),
            }
        )
    else:
        if not log.finished:
            print(f"{args.file}: not finished (killed?): replayed up to the cut")
        for result, team_wall in zip(results, walls, strict=True):
            print(
                f"{result.team}: identical {result.identical}/{result.ticks} ticks, close {result.close} "
                f"({_rate(result.end_s - result.start_s, team_wall)} recorded s per wall s)"
            )
            if result.first is not None:
                where = "the close" if result.first.tick is None else f"tick {result.first.tick}"
                print(
                    f"{result.team}: first difference at {where} (t = {result.first.t:.3f} s): "
                    f"{result.first.what}"
                )
        _print_speed(span, wall, len(results))
    return 0 if all(result.ok for result in results) else 1


def _whatif(args: argparse.Namespace, log: Any, teams: list[Any]) -> int:
    from robostack.replay.config import ORDERED
    from robostack.replay.replayer import config_where
    from robostack.replay.whatif import check_whatif, is_ordered, whatif_team

    ordered = [team for team in teams if is_ordered(team, log.source)]
    skipped = [team for team in teams if team not in ordered]
    if not ordered:
        where = config_where(teams[0], log.source) if len(teams) == 1 else log.source
        which = ", ".join(f"{team.name}: {_type(team, log.source)}" for team in teams)
        raise ConfigError(where, "team.type", f"an order-based team for --order ({ORDERED})", which)
    for team in ordered:  # here: no team replays before a bad one is found
        check_whatif(team, log.source)
    _in_window(args, log.source, ordered)
    results, walls, span, wall, recorder = _each(
        args,
        ordered,
        lambda team, recorder, bar: whatif_team(
            team,
            log.source,
            args.order,
            finished=log.finished,
            recorder=recorder,
            progress=bar,
            **_window(args),
        ),
        write=True,
    )
    skipped_json = [{"team": team.name, "type": _type(team, log.source)} for team in skipped]
    if args.json:
        print_json(
            {
                "file": args.file,
                "finished": log.finished,
                "ordering": args.order,
                "teams": [
                    _whatif_json(result, team_wall) for result, team_wall in zip(results, walls, strict=True)
                ],
                "skipped": skipped_json,
                "open_loop": OPEN_LOOP,
                "output": _output_json(args, recorder),
                **_speed(span, wall),
            }
        )
    else:
        if not log.finished:
            print(f"{args.file}: not finished (killed?): replayed up to the cut")
        for result, team_wall in zip(results, walls, strict=True):
            _print_whatif(result, team_wall)
        for item in skipped_json:
            print(f"{item['team']}: not order-based ({item['type']}): not replayed")
        print(OPEN_LOOP)
        _print_output(args, recorder)
        _print_speed(span, wall, len(results))
    return _output_status(recorder)


def _whatif_json(result: Any, wall: float) -> dict[str, Any]:
    tally = result.decisions
    first = tally.first
    return {
        "team": result.team,
        "ordering": result.ordering,
        "recorded_ordering": result.recorded_ordering,
        "ticks": tally.ticks,
        "ticks_differing": tally.ticks_differing,
        "robot_ticks": tally.robot_ticks,
        "robot_ticks_differing": tally.robot_ticks_differing,
        "robots_differing": sorted(tally.robots_differing),
        "first_difference": None
        if first is None
        else {
            "tick": first.tick,
            "t": first.t,
            "robot": first.robot,
            "recorded": first.recorded,
            "whatif": first.whatif,
        },
        "per_ea": {
            name: {"recorded": c.recorded, "whatif": c.whatif, "left": c.left, "taken": c.taken}
            for name, c in sorted(tally.per_ea.items())
        },
        "frames_identical_ticks": result.frames_identical,
        "wall_s": wall,
    }


def _print_whatif(result: Any, wall: float) -> None:
    tally, team = result.decisions, result.team
    robots = ", ".join(str(robot) for robot in sorted(tally.robots_differing)) or "none"
    print(
        f"{team}: what-if {result.ordering} (recorded: {result.recorded_ordering}): "
        f"{tally.ticks_differing}/{tally.ticks} ticks decided differently, "
        f"{tally.robot_ticks_differing}/{tally.robot_ticks} robot-ticks, robots {robots} "
        f"({_rate(result.end_s - result.start_s, wall)} recorded s per wall s)"
    )
    first = tally.first
    if first is not None:
        print(
            f"{team}: first difference at tick {first.tick} (t = {first.t:.3f} s): robot {first.robot} "
            f"recorded {first.recorded}, what-if {first.whatif}"
        )
    rows = sorted(tally.per_ea.items(), key=lambda item: (-item[1].recorded - item[1].whatif, item[0]))
    width = max((len(name) for name, _ in rows), default=2)
    print(f"{team}:   {'EA':<{width}}  recorded  what-if  recorded->other  other->it")
    for name, count in rows:
        print(
            f"{team}:   {name:<{width}}  {count.recorded:>8}  {count.whatif:>7}  {count.left:>15}  {count.taken:>9}"
        )
    print(
        f"{team}: radio frames as recorded in {result.frames_identical}/{tally.ticks} ticks "
        "(they differ by design where a decision did)"
    )


def _inputs(args: argparse.Namespace, log: Any) -> int:
    from robostack.model.world import TeamColor
    from robostack.replay.inputs import check_name, play_inputs, shares, with_ticks
    from robostack.soccer.ordered import OrderedTeam

    if args.check:
        raise ConfigError(
            log.source,
            "--check",
            "a recording of our stack (this file holds datagrams only, a converted SSL log: no recorded "
            "team and no radio frames to compare with; run it with --team or --team-name)",
        )
    if (args.team is None) == (args.team_name is None):
        raise ConfigError(
            log.source,
            "--team",
            "exactly one of --team yellow|blue or --team-name NAME (a converted SSL log: which team are we?)",
        )
    color = None if args.team is None else TeamColor[args.team.upper()]
    if args.order is not None:
        OrderedTeam(args.order)  # a missing or wrong ordering file: exit 2 before anything is written
    if args.team_name is not None:
        for team in log.teams:
            check_name(team, log.source, args.team_name)
    _in_window(args, log.source, [with_ticks(team) for team in log.teams])
    results, walls, span, wall, recorder = _each(
        args,
        log.teams,
        lambda team, recorder, bar: play_inputs(
            team,
            log.source,
            color=color,
            name=args.team_name,
            ordering=args.order,
            recorder=recorder,
            progress=bar,
            **_window(args),
        ),
        write=True,
        marks=False,
    )
    we = args.team or f"the team named {args.team_name!r}"
    if args.json:
        print_json(
            {
                "file": args.file,
                "finished": log.finished,
                "inputs_only": True,
                "we": args.team or {"name": args.team_name},
                "teams": [
                    {
                        "team": result.team,
                        "ordering": result.ordering,
                        "ticks": result.ticks,
                        "decided_ticks": result.decided,
                        "our_color": result.our_color,
                        "referee_names": list(result.names),
                        "ea_share": dict(shares(result.active)),
                        "robot_ticks": dict(sorted(result.active.items())),
                        "wall_s": team_wall,
                    }
                    for result, team_wall in zip(results, walls, strict=True)
                ],
                "output": _output_json(args, recorder),
                **_speed(span, wall),
            }
        )
    else:
        print(
            f"{args.file}: datagrams only (a converted SSL log): our stack played {we}, nothing to compare with"
        )
        for result in results:
            shown = ", ".join(f"{name} {share:.1%}" for name, share in shares(result.active)) or "none"
            colour = f", as {result.our_color}" if result.our_color else ""
            print(
                f"{result.team}: {result.ticks} ticks ({result.decided} decided{colour}) under {result.ordering}, "
                f"over {result.end_s - result.start_s:.3f} s of the log"
            )
            print(f"{result.team}: EA share: {shown}")
            if result.decided == 0 and args.team_name is not None:
                names = " and ".join(repr(name) for name in result.names) or "none"
                print(f"{result.team}: no tick decided: the referee never named us (its teams: {names})")
        _print_output(args, recorder)
        _print_speed(span, wall, len(results))
    return _output_status(recorder)


# ---- what the three share ----


def _jobs(text: str) -> int:
    try:
        jobs = int(text)
    except ValueError:
        jobs = 0
    if jobs < 1:
        raise argparse.ArgumentTypeError(f"expected a number of processes >= 1, got {text!r}")
    return jobs


def _each(
    args: argparse.Namespace,
    teams: Sequence[Any],
    replay: Callable[[Any, Any, Callable[[int], object]], Any],
    *,
    write: bool = False,
    marks: bool = True,
) -> tuple[list[Any], list[float], float, float, Any]:
    """``replay(team, recorder, progress)`` for each team, timed, under one progress bar and, with ``write``
    and ``-o``, into one recorder (closed on return): the results, each one's wall time, the recorded span
    (the longest team's), the whole wall time since the start, the recorder (``None`` without ``-o``).
    Without a recorder the teams replay side by side, a process each (``--jobs``, :mod:`.replay.parallel`)."""
    from robostack.replay.parallel import run_all

    with (
        _output(args) if write else contextlib.nullcontext() as recorder,
        _progress(args, teams, marks=marks) as bar,
    ):

        def timed(team: Any) -> Callable[[Callable[[int], object] | None], tuple[Any, float]]:
            def call(progress: Callable[[int], object] | None) -> tuple[Any, float]:
                before = time.perf_counter()
                result = replay(team, recorder, progress if progress is not None else bar)
                return result, time.perf_counter() - before

            return call

        # One file, one writer: the teams of an -o replay one after the other; otherwise side by side.
        jobs = 1 if recorder is not None else args.jobs
        timed_results = run_all([timed(team) for team in teams], progress=bar, jobs=jobs)
    results = [result for result, _ in timed_results]
    walls = [team_wall for _, team_wall in timed_results]
    span = max((result.end_s - result.start_s for result in results), default=0.0)
    return results, walls, span, time.perf_counter() - args.started, recorder


def _output(args: argparse.Namespace) -> Any:
    """The recorder of ``-o`` (a context manager), or one of nothing."""
    if args.output is None:
        return contextlib.nullcontext()
    from robostack.recording import Recorder
    from robostack.recording.output import check_writable

    check_writable(args.output, "-o")  # log convert's one line and exit 2, before anything replays
    # A replay waits for its file rather than drop a message (the queue is unbounded); its flushes follow
    # the wall clock, as nothing of the stack runs on it.
    return Recorder(args.output, clock=time.monotonic, queue_size=sys.maxsize)


def _output_json(args: argparse.Namespace, recorder: Any) -> dict[str, Any] | None:
    if recorder is None:
        return None
    error = None if recorder.error is None else str(recorder.error)
    return {"file": args.output, "messages": recorder.written, "dropped": recorder.dropped, "error": error}


def _print_output(args: argparse.Namespace, recorder: Any) -> None:
    if recorder is None:
        return
    if recorder.error is not None:
        print(f"recording to {args.output} stopped: {recorder.error}")
    else:
        print(f"wrote {recorder.written} messages to {args.output} ({recorder.dropped} dropped)")


def _output_status(recorder: Any) -> int:
    return 1 if recorder is not None and (recorder.error is not None or recorder.dropped) else 0


class _Bar:
    """tqdm on stderr while the replay runs, when stderr is a terminal and the output is not JSON."""

    def __init__(self, args: argparse.Namespace, total: int) -> None:
        from tqdm import tqdm

        show = sys.stderr.isatty() and not args.json and not args.no_progress
        self._bar = tqdm(total=total, unit="tick", file=sys.stderr, disable=not show, leave=False)

    def __enter__(self) -> Callable[[int], object]:
        update: Callable[[int], object] = self._bar.update
        return update

    def __exit__(self, *exc: object) -> None:
        self._bar.close()


def _progress(args: argparse.Namespace, teams: Sequence[Any], *, marks: bool = True) -> _Bar:
    """The bar over the ticks to run: every mark up to ``--to`` (a converted log: its vision datagrams)."""
    total = 0
    for team in teams:
        topic = team.mark if marks else "/vision/wrapper"
        times = [event.t or event.log_time / 1e9 for event in team.events if event.topic == topic]
        total += sum(1 for t in times if t - times[0] <= args.to_s)
    return _Bar(args, total)


def _in_window(args: argparse.Namespace, source: str, teams: Sequence[Any]) -> None:
    """``ConfigError`` naming ``--from`` (or both flags) when a team has no tick in their window: nothing would
    be replayed, or compared (``identical 0/0 ticks`` is no success)."""
    from robostack.replay.replayer import tick_times

    for team in teams:
        times = tick_times(team)
        since = [t - times[0] for t in times]
        if not since or any(args.from_s <= s <= args.to_s for s in since):
            continue
        if args.from_s > max(since):
            flag, got = "--from", f"--from {args.from_s:g}"
        else:  # between two ticks
            flag, got = "--from/--to", f"--from {args.from_s:g} --to {args.to_s:g}"
        expected = (
            f"a window with a recorded tick ({team.name}'s ticks: 0 to {max(since):.3f} s after its first, "
            f"at t = {times[0]:.3f} to {max(times):.3f} s)"
        )
        raise ConfigError(source, flag, expected, got)


def _window(args: argparse.Namespace) -> dict[str, float]:
    """``--from``/``--to``, as the replays take them."""
    return {"from_s": args.from_s, "to_s": args.to_s}


def _type(team: Any, source: str) -> str:
    from robostack.replay import config
    from robostack.replay.replayer import config_where

    return config.team_type(team.config or {}, config_where(team, source))


def _rate(span: float, wall: float) -> str:
    return f"{span / wall if wall > 0 else math.inf:.1f}"


def _speed(span: float, wall: float) -> dict[str, float]:
    return {"recorded_s": span, "wall_s": wall, "speed": span / wall if wall > 0 else math.inf}


def _print_speed(span: float, wall: float, teams: int) -> None:
    print(
        f"replayed {span:.3f} s of recording ({teams} team{'s' if teams != 1 else ''}) "
        f"in {wall:.3f} s: {_rate(span, wall)} recorded s per wall s"
    )


def _chosen(args: argparse.Namespace, log: Any) -> list[Any]:
    """The recorded teams ``--team`` names (its prefix, or a bare team's recorded colour); all without it."""
    if args.team is None:
        return list(log.teams)
    chosen = [team for team in log.teams if _colour(team) == args.team]
    if not chosen:
        recorded = ", ".join(_colour(team) for team in log.teams)
        raise ConfigError(log.source, "--team", f"a colour the recording has ({recorded})", args.team)
    return chosen


def _colour(team: Any) -> str:
    """What ``--team`` calls a recorded team: its prefix, or for bare topics the ``our_color`` it recorded."""
    if team.prefix:
        return str(team.prefix.lstrip("/"))
    game = (team.config or {}).get("pipeline", {}).get("game", {})
    colour = game.get("our_color") if isinstance(game, dict) else None
    return str(colour).lower() if colour else "none: its one team records no our_color"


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
    parser.add_argument(
        "file", metavar="FILE.mcap", help="a recording (robostack sim --record), or a converted SSL log"
    )
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="compare every radio frame with the recorded one")
    mode.add_argument(
        "--order",
        metavar="OTHER.toml",
        help="a what-if: the recorded order-based team under this ordering file (a converted log: our ordering)",
    )
    parser.add_argument(
        "-o",
        "--output",
        metavar="WHATIF.mcap",
        help="record the what-if (or the play of a converted log) here",
    )
    parser.add_argument(
        "--team",
        choices=("yellow", "blue"),
        help="only this recorded team (default: every team; for --order every order-based one); a converted "
        "log: the colour we play",
    )
    parser.add_argument(
        "--team-name", metavar="NAME", help="a converted log: we are the team the referee names so"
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
        "--no-progress", action="store_true", help="no progress bar (it shows on a terminal only)"
    )
    parser.add_argument(
        "--jobs",
        type=_jobs,
        default=None,
        metavar="N",
        help="teams replayed at once, each in a process of its own (default: one per core; 1: one after the "
        "other; always 1 with -o, whose file has one writer); the results are the same",
    )
    parser.add_argument(
        "--verbose", action="store_true", help="show the replayed stack's own log (its alerts)"
    )
    args = parser.parse_args(argv)
    if not (args.check or args.order or args.team or args.team_name):
        parser.error(
            "expected --check (compare), --order OTHER.toml (a what-if), or, on a converted SSL log, "
            "--team/--team-name"
        )
    if args.from_s > args.to_s:
        parser.error(
            f"--from/--to: expected --from S at or before --to S, got --from {args.from_s:g} after --to {args.to_s:g}"
        )
    if args.output is not None and args.check:
        parser.error("-o/--output: only with --order (a what-if) or on a converted SSL log")
    from robostack.recording.output import same_file

    if args.output is not None and same_file(args.output, args.file):
        parser.error("-o/--output: the recording itself (it would be overwritten)")
    if not args.verbose:  # the replayed stack's alerts are in the recording already
        logging.getLogger("robostack").setLevel(logging.ERROR)
    return _run(args)


def _run(args: argparse.Namespace) -> int:
    from robostack.replay import read_log
    from robostack.soccer.ordered import OrderedTeam

    args.started = time.perf_counter()
    log = read_log(args.file)
    if log.inputs_only:
        return _inputs(args, log)
    if args.team_name is not None:
        raise ConfigError(
            log.source, "--team-name", "a converted SSL log (a recording knows its teams: --team)"
        )
    teams = _chosen(args, log)
    if args.order is not None:
        OrderedTeam(args.order)  # a missing or wrong ordering file: exit 2 before anything is written
        return _whatif(args, log, teams)
    if not args.check:
        raise ConfigError(log.source, "--team", "--check or --order with it (the file is a recording)")
    return _check(args, log, teams)

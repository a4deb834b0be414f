"""A tournament: N seeded in-process games between two named teams, on a local process pool, and their summary.

Game ``i`` is played with seed ``seed + i``; the home team plays yellow in even games and blue in odd ones. The
simulated field keeps blue on the +x half, so swapping colours also swaps the half each team defends, and the
first kickoff (always yellow's) alternates between home and away. Each game is an
:class:`~sim.runner.InProcessMatch` of its own, made from the games' plain description (:class:`GameSpec`) in a
worker process (``jobs`` > 1) or in this one (``jobs`` = 1). Results are kept in game order, whatever order the
workers finish in, and nothing here reads the wall clock: the same seeds give the same tournament for any
``jobs``.

The summary (:func:`summarise`) is from home's view: goals, wins/draws/losses, the mean goal difference per
game with a 95 % Student-t confidence interval (scipy), shots, passes completed, possession, rule violations
per team and each EA's share of robot-time (docs/decisions.md, "Tournaments (issue 9)").
"""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robostack.errors import ConfigError
from robostack.model.world import TeamColor
from sim.game_stats import GameStats, shares
from sim.match import other
from sim.runner import MATCHES, InProcessMatch, MatchOptions
from sim.teams import TeamSpec


@dataclass(frozen=True, slots=True)
class GameSpec:
    """One game, as plain data a worker process can receive: who plays, which colour home has, the seed."""

    index: int
    home: TeamSpec
    away: TeamSpec
    match: str
    duration_s: float
    seed: int
    camera: str = "realistic"
    record: str | None = None
    """Where this game's recording goes (both stacks, ``InProcessMatch(record=...)``); ``None``: not recorded."""

    @property
    def home_color(self) -> TeamColor:
        return TeamColor.YELLOW if self.index % 2 == 0 else TeamColor.BLUE


@dataclass(frozen=True, slots=True)
class GameRecord:
    """What one game gave, home's and away's numbers side by side as ``(home, away)``."""

    index: int
    seed: int
    home_color: str
    goals: tuple[int, int]
    shots: tuple[int, int]
    passes: tuple[int, int]
    possession_s: tuple[float, float]  # sim seconds the team had touched the ball last
    violations: tuple[dict[str, int], dict[str, int]]
    ea_time_s: tuple[dict[str, float], dict[str, float]]
    sim_time_s: float
    recording_error: str | None = None
    """Why the game's recording stopped (a full disk), or ``None``; its messages dropped or lost are counted in
    ``recording_dropped``. The recorder writes on a thread of its own, so only the game can say."""
    recording_dropped: int = 0


def schedule(
    home: TeamSpec,
    away: TeamSpec,
    *,
    match: str,
    games: int,
    duration_s: float,
    seed: int,
    camera: str = "realistic",
    record_dir: str | None = None,
) -> list[GameSpec]:
    """The games of a tournament, in order: game ``i`` has seed ``seed + i``; with ``record_dir`` each is
    recorded there as ``game-III-seed-S.mcap`` (what ``robostack analyze log DIR/*.mcap`` reads)."""
    return [
        GameSpec(
            index,
            home,
            away,
            match,
            duration_s,
            seed + index,
            camera,
            None
            if record_dir is None
            else str(Path(record_dir) / f"game-{index:03d}-seed-{seed + index}.mcap"),
        )
        for index in range(games)
    ]


def play_game(spec: GameSpec) -> GameRecord:
    """Play one game in this process and count it (a module-level function, so a process pool can call it)."""
    home_color = spec.home_color
    away_color = other(home_color)
    options = MatchOptions(
        MATCHES[spec.match], duration_s=spec.duration_s, seed=spec.seed, camera=spec.camera
    )
    teams = {
        home_color: spec.home.make(home_color, spec.seed),
        away_color: spec.away.make(away_color, spec.seed),
    }
    with InProcessMatch(options, teams, record=spec.record) as match:
        stats = GameStats.of(match)
        match.run(observe=stats.observe)
        score = match.game_controller.score
        violations = match.game_controller.team_rule_violations
        sim_time = match.world.time
    recorder = match.recorder  # closed with the match: its error and counts are final

    def pair(counts: Counter[TeamColor]) -> tuple[int, int]:
        return int(counts[home_color]), int(counts[away_color])

    return GameRecord(
        index=spec.index,
        seed=spec.seed,
        home_color=home_color.name.lower(),
        goals=(score[home_color], score[away_color]),
        shots=pair(stats.shots),
        passes=pair(stats.passes),
        possession_s=(stats.possession_s[home_color], stats.possession_s[away_color]),
        violations=(violations[home_color], violations[away_color]),
        ea_time_s=(
            dict(stats.ea_time_s.get(home_color, {})),
            dict(stats.ea_time_s.get(away_color, {})),
        ),
        sim_time_s=sim_time,
        recording_error=None if recorder is None or recorder.error is None else str(recorder.error),
        recording_dropped=0 if recorder is None else recorder.missing,
    )


EXECUTORS = ("local", "ray")
"""Where the games run: ``local`` (this process, or a local process pool) or ``ray`` (Ray tasks)."""


def play(
    specs: Sequence[GameSpec],
    *,
    jobs: int = 1,
    done: Callable[[GameRecord], None] | None = None,
    executor: str = "local",
    address: str | None = None,
) -> list[GameRecord]:
    """Play every game, ``jobs`` at a time (1: in this process), and return the records in game order.

    ``done`` is called as each game ends (in the order they end: a progress bar); the result does not depend
    on that order, nor on the executor: a game is a pure function of its spec. ``executor="ray"`` runs each
    game as a Ray task (:func:`_play_on_ray`; ``address`` a running cluster's, else a local instance of
    ``jobs`` CPUs).
    """
    if jobs < 1:
        raise ValueError(f"jobs: expected at least 1, got {jobs}")
    if executor not in EXECUTORS:
        raise ValueError(f"executor: expected one of {', '.join(EXECUTORS)}, got {executor!r}")
    if executor == "ray":
        return _play_on_ray(specs, jobs, done, address)
    records: dict[int, GameRecord] = {}
    if jobs == 1 or len(specs) <= 1:
        for spec in specs:
            records[spec.index] = play_game(spec)
            if done is not None:
                done(records[spec.index])
    else:
        with ProcessPoolExecutor(max_workers=min(jobs, len(specs))) as pool:
            futures = [pool.submit(play_game, spec) for spec in specs]
            try:
                for future in as_completed(futures):
                    record = future.result()
                    records[record.index] = record
                    if done is not None:
                        done(record)
            except BaseException:  # a game failed or Ctrl-C: do not play the games still queued
                pool.shutdown(wait=True, cancel_futures=True)
                raise
    return [records[spec.index] for spec in specs]


def _play_on_ray(
    specs: Sequence[GameSpec], jobs: int, done: Callable[[GameRecord], None] | None, address: str | None
) -> list[GameRecord]:
    """Each game a Ray task of one CPU, in :func:`ray_session`. A game's recording (``GameSpec.record``) is
    written where its task runs: on a cluster, a path every node can reach."""
    records: dict[int, GameRecord] = {}
    with ray_session(jobs, address) as ray:
        task = ray.remote(num_cpus=1)(play_game)
        pending = [task.remote(spec) for spec in specs]
        try:
            while pending:
                finished, pending = ray.wait(pending, num_returns=1)
                for record in ray.get(finished):
                    records[record.index] = record
                    if done is not None:
                        done(record)
        except BaseException:  # a game failed or Ctrl-C: cancel what is still queued
            for ref in pending:
                ray.cancel(ref, force=True)
            raise
    return [records[spec.index] for spec in specs]


@contextmanager
def ray_session(jobs: int, address: str | None = None) -> Iterator[Any]:
    """Ray, connected for the block: to the cluster at ``address`` (``"auto"``: the one this machine belongs
    to), else to a local instance of ``jobs`` CPUs started for the block and stopped after it. Inside a session
    already open, that one (so that several tournaments share one instance). ``ConfigError`` when Ray is not
    installed or the cluster cannot be reached."""
    try:
        import ray
    except ImportError:
        raise ConfigError("--executor", "ray", "Ray installed (pip install 'robostack[cluster]')") from None
    if ray.is_initialized():
        yield ray
        return
    try:
        if address is None:
            ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
    except (ConnectionError, RuntimeError, ValueError) as error:
        raise ConfigError("--address", address or "", "a reachable Ray cluster", str(error)) from None
    try:
        yield ray
    finally:
        ray.shutdown()


def mean_ci95(values: Sequence[float]) -> tuple[float, tuple[float | None, float | None]]:
    """The mean and its 95 % Student-t confidence interval; ``(None, None)`` for fewer than two values.

    With every value equal the interval is the mean itself (no spread was seen), not undefined.
    """
    n = len(values)
    if n == 0:
        return math.nan, (None, None)
    mean = math.fsum(values) / n
    if n < 2:
        return mean, (None, None)
    variance = math.fsum((value - mean) ** 2 for value in values) / (n - 1)
    sem = math.sqrt(variance / n)
    if sem == 0.0:
        return mean, (mean, mean)
    from scipy import stats  # deferred: scipy costs a few hundred ms to import, and only the summary needs it

    half = float(stats.t.ppf(0.975, n - 1)) * sem
    return mean, (mean - half, mean + half)


def summarise(records: Sequence[GameRecord]) -> dict[str, Any]:
    """The tournament from home's view, with the keys of ``robostack tournament --json`` (see the CLI)."""
    diffs = [float(record.goals[0] - record.goals[1]) for record in records]
    mean, (low, high) = mean_ci95(diffs)
    side: dict[str, dict[str, Any]] = {"home": {}, "away": {}}
    # possession over the whole tournament: touch-time summed over games, so a game without touches weighs nothing
    possession = [math.fsum(record.possession_s[number] for record in records) for number in (0, 1)]
    for number, name in enumerate(("home", "away")):
        violations: Counter[str] = Counter()
        ea_time: defaultdict[str, float] = defaultdict(float)
        for record in records:
            violations.update(record.violations[number])
            for action, seconds in record.ea_time_s[number].items():
                ea_time[action] += seconds
        side[name] = {
            "goals": sum(record.goals[number] for record in records),
            "shots": sum(record.shots[number] for record in records),
            "passes": sum(record.passes[number] for record in records),
            "possession": round(possession[number] / sum(possession), 6) if sum(possession) > 0 else 0.0,
            "violations": dict(sorted(violations.items())),
            "ea_share": shares(ea_time),
        }
    wins = sum(diff > 0 for diff in diffs)
    losses = sum(diff < 0 for diff in diffs)
    return {
        "games": len(records),
        "goals": {name: side[name]["goals"] for name in side},
        "wins": wins,
        "draws": len(records) - wins - losses,
        "losses": losses,
        "goal_diff_mean": round(mean, 6) if records else None,
        "goal_diff_ci95": [None if low is None else round(low, 6), None if high is None else round(high, 6)],
        "ea_share": side["home"]["ea_share"],
        "violations": {name: side[name]["violations"] for name in side},
        "shots": {name: side[name]["shots"] for name in side},
        "passes": {name: side[name]["passes"] for name in side},
        "possession": {name: side[name]["possession"] for name in side},
        "ea_share_away": side["away"]["ea_share"],
        "per_game": [
            {
                "seed": record.seed,
                "home_color": record.home_color,
                "goals": {"home": record.goals[0], "away": record.goals[1]},
            }
            for record in records
        ],
    }

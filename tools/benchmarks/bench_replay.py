"""Log replay's speed (issue 11: at least 100× real time for a 2v2 recording), and where it goes.

A 2v2 in-process match (the order-based team yellow against the baseline blue, seed 1) plays 3 s into a
recording (a temporary file); then:

- subject: ``robostack replay --check``'s work on it — the file read and decoded (:func:`read_log`) and both
  teams replayed side by side, a forked process each, as the command does on a machine with two cores
  (:mod:`robostack.replay.parallel`; each a fresh pipeline on the recorded inputs and clock, every frame
  compared);
- reference: reading and decoding the file alone. The ratio is the stack's share: the file costs 1 / ratio of
  the replay.

``extra``: ``replay_realtime_factor`` (recorded seconds per wall second of the subject, the median of three
runs before the samples), ``file_realtime_factor`` (the same for the reading alone: what the replay's own part
would allow), ``one_by_one_realtime_factor`` (the teams one after the other in this process: ``--jobs 1``)
and ``recorded_s``.
"""

from __future__ import annotations

import logging
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from robostack.model.world import TeamColor
from robostack.replay import RecordingLog, TeamLog, TeamReplay, read_log, replay_team
from robostack.replay.parallel import run_all
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from sim.runner import MATCHES, InProcessMatch, MatchOptions
from tools.benchmarks.harness import Comparison

SECONDS = 3.0


def _recording(folder: Path) -> Path:
    path = folder / "match.mcap"
    teams: dict[TeamColor, Team] = {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: BaselineTeam()}
    with InProcessMatch(
        MatchOptions(MATCHES["2v2"], duration_s=SECONDS, seed=1), teams, record=str(path)
    ) as m:
        m.run()
    return path


def _median_s(run: Callable[[], object], times: int = 3) -> float:
    """The median wall time of ``times`` calls (the factors in ``extra``: the machine's mood shows less)."""
    walls = []
    for _ in range(times):
        start = time.perf_counter()
        run()
        walls.append(time.perf_counter() - start)
    return statistics.median(walls)


def comparisons() -> list[Comparison]:
    logging.getLogger("robostack").setLevel(logging.ERROR)  # the replayed stacks' alerts
    path = _recording(Path(tempfile.mkdtemp(prefix="bench_replay")))  # the page cache keeps it in memory

    def read() -> RecordingLog:
        return read_log(path)

    def replay(jobs: int | None = None) -> list[TeamReplay]:
        log = read()

        def one(team: TeamLog) -> Callable[[object], TeamReplay]:
            return lambda progress: replay_team(team, log.source, finished=log.finished)

        return run_all([one(team) for team in log.teams], jobs=jobs)

    results = replay()
    if results != replay(jobs=1):
        raise RuntimeError("bench_replay: the teams side by side did not replay as one by one")
    recorded = max(result.end_s - result.start_s for result in results)
    replay_s, read_s = _median_s(replay), _median_s(read)
    one_by_one_s = _median_s(lambda: replay(jobs=1))
    return [
        Comparison(
            f"2v2 replay --check, {SECONDS:g} s recording",
            "read the file + replay both teams side by side",
            replay,
            "read and decode the file alone",
            read,
            unit="replay",
            extra={
                "replay_realtime_factor": round(recorded / replay_s, 2),
                "file_realtime_factor": round(recorded / read_s, 2),
                "one_by_one_realtime_factor": round(recorded / one_by_one_s, 2),
                "recorded_s": round(recorded, 3),
            },
            key="replay_2v2",
        )
    ]

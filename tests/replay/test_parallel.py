"""The teams of a recording replayed side by side (robostack/replay/parallel.py): the same results as one by one."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest

from robostack.cli import main
from robostack.errors import ConfigError
from robostack.replay import TeamLog, TeamReplay, read_log, replay_team
from robostack.replay.parallel import ReplayWorkerError, run_all


def test_side_by_side_gives_what_one_by_one_gives(recording: Path) -> None:
    log = read_log(recording)
    assert len(log.teams) == 2
    told: dict[str, list[int]] = {"parallel": [], "one by one": []}

    def calls() -> list[Callable[[Callable[[int], object] | None], TeamReplay]]:
        def one(team: TeamLog) -> Callable[[Callable[[int], object] | None], TeamReplay]:
            return lambda progress: replay_team(team, log.source, finished=log.finished, progress=progress)

        return [one(team) for team in log.teams]

    parallel = run_all(calls(), progress=told["parallel"].append, jobs=2)
    one_by_one = run_all(calls(), progress=told["one by one"].append, jobs=1)
    assert parallel == one_by_one and all(result.ok for result in parallel)
    assert sum(told["parallel"]) == sum(told["one by one"]) > 0  # every worker's progress reached the bar


def _fails(progress: Callable[[int], object] | None) -> int:
    raise RuntimeError("this replay broke on purpose")


def test_a_failing_replay_is_reported_with_its_traceback() -> None:
    with pytest.raises(ReplayWorkerError, match=r"(?s)replay 2 of 2 failed.*broke on purpose"):
        run_all([lambda progress: 1, _fails], jobs=2)
    with pytest.raises(ValueError, match="jobs"):
        run_all([lambda progress: 1], jobs=0)


def _mistaken(progress: Callable[[int], object] | None) -> int:
    raise ConfigError("match.mcap", "/yellow/decisions", "JSON", "{not json")


def test_a_mistake_in_a_worker_comes_back_as_itself() -> None:
    """A ``ConfigError`` is what the command prints as one line with exit 2, whichever process found it."""
    with pytest.raises(ConfigError) as raised:
        run_all([lambda progress: 1, _mistaken], jobs=2)
    assert str(raised.value) == "match.mcap: /yellow/decisions: expected JSON, got '{not json'"
    assert raised.value.key == "/yellow/decisions"


def test_the_cli_replays_side_by_side_by_default_and_says_the_same(
    recording: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    def teams(*extra: str) -> list[dict[str, object]]:
        assert main(["replay", str(recording), "--check", "--json", *extra]) == 0
        report = json.loads(capsys.readouterr().out)
        return [{key: value for key, value in team.items() if key != "wall_s"} for team in report["teams"]]

    assert teams() == teams("--jobs", "1") == teams("--jobs", "2")
    with pytest.raises(SystemExit) as exit_:
        main(["replay", str(recording), "--check", "--jobs", "0"])
    assert exit_.value.code == 2
    assert "argument --jobs: expected a number of processes >= 1, got '0'" in capsys.readouterr().err

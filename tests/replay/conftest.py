"""The recording the replay tests share: made once per session (a 5 s match costs a few seconds)."""

from __future__ import annotations

from pathlib import Path

import pytest

from robostack.cli import main
from robostack.model.world import TeamColor
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import Team
from sim.runner import MATCHES, InProcessMatch, MatchOptions

OPTIONS = MatchOptions(MATCHES["2v2"], duration_s=5.0, seed=1)
TICKS = 500  # 5 s at 100 Hz


@pytest.fixture(scope="session")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """5 s of 2v2, the order-based team (yellow) against the baseline (blue), both recorded."""
    path = tmp_path_factory.mktemp("replay") / "match.mcap"
    teams: dict[TeamColor, Team] = {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: BaselineTeam()}
    with InProcessMatch(OPTIONS, teams, record=str(path)) as match:
        match.run()
    return path


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """``robostack replay ARGV``: its exit code, stdout and stderr. (The command quiets the replayed stack's
    alerts; tests/conftest.py puts the ``robostack`` logger's level back after each test.)"""
    code = main(["replay", *argv])
    out, err = capsys.readouterr()
    return code, out, err

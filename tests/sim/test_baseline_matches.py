"""The baseline team in whole matches (issue 9): it beats an idle and a random team by a wide margin in every
seeded game, from either side of the field, and never breaks STOP (the simulated referee counts).

The idle team cannot score, so every goal against it is the baseline's own work; its kickoffs are never taken
(the game controller forces the start after 10 s), which caps how many goals fit into a game. The short game
runs in the default suite; the seeded series is ``slow`` (``make test-slow``).
"""

from __future__ import annotations

import pytest

from robostack.model.world import TeamColor
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.simple_teams import IdleTeam, RandomTeam
from robostack.soccer.team import Team
from sim.runner import MATCHES, InProcessMatch, MatchOptions, MatchResult


def play(yellow: Team, blue: Team, seconds: float, seed: int, kind: str = "2v2") -> MatchResult:
    options = MatchOptions(MATCHES[kind], duration_s=seconds, seed=seed)
    with InProcessMatch(options, {TeamColor.YELLOW: yellow, TeamColor.BLUE: blue}) as match:
        return match.run()


def goals(result: MatchResult, baseline: TeamColor) -> tuple[int, int]:
    """(for the baseline, against it)."""
    ours = result.score[baseline.name.lower()]
    return ours, sum(result.score.values()) - ours


def test_the_baseline_scores_against_an_idle_team_in_a_short_game_and_keeps_stop() -> None:
    result = play(BaselineTeam(), IdleTeam(), 30.0, seed=1)
    assert goals(result, TeamColor.YELLOW)[0] >= 1 and goals(result, TeamColor.YELLOW)[1] == 0
    assert result.rule_violations == {"stop_distance": 0}


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("color", [TeamColor.YELLOW, TeamColor.BLUE])
def test_the_baseline_beats_an_idle_team_by_a_wide_margin_in_every_game(seed: int, color: TeamColor) -> None:
    teams: dict[TeamColor, Team] = {color: BaselineTeam()}
    teams.setdefault(TeamColor.YELLOW, IdleTeam())
    teams.setdefault(TeamColor.BLUE, IdleTeam())
    result = play(teams[TeamColor.YELLOW], teams[TeamColor.BLUE], 90.0, seed)
    scored, conceded = goals(result, color)
    assert scored >= 3 and conceded == 0, result.score
    assert result.rule_violations == {"stop_distance": 0}


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_baseline_beats_a_random_team_in_every_game(seed: int) -> None:
    yellow = seed % 2 == 1  # both sides of the field across the seeds
    baseline, other = BaselineTeam(), RandomTeam(seed)
    result = play(baseline if yellow else other, other if yellow else baseline, 90.0, seed)
    scored, conceded = goals(result, TeamColor.YELLOW if yellow else TeamColor.BLUE)
    assert scored >= conceded + 2, result.score
    assert result.rule_violations == {"stop_distance": 0}


@pytest.mark.slow
def test_six_baseline_robots_beat_six_idle_ones() -> None:
    result = play(BaselineTeam(), IdleTeam(), 90.0, seed=1, kind="6v6")
    scored, conceded = goals(result, TeamColor.YELLOW)
    assert scored >= 2 and conceded == 0, result.score
    assert result.rule_violations == {"stop_distance": 0}

"""The order-based team plays real matches against the baseline team, with the whole stack in the loop."""

from __future__ import annotations

import collections

import pytest

from robostack.model.game import GameState
from robostack.model.world import TeamColor, WorldState
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.team import TeamDecision
from sim.runner import MATCHES, InProcessMatch, MatchOptions, MatchResult
from tests.soccer.test_ordered import NINE as THE_NINE

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE
NINE = frozenset(THE_NINE)  # the paper's EAs, named as the issue names them (tests/soccer/test_ordered.py)


class Counting(OrderedTeam):
    """The order-based team, counting the ticks each EA was active (the EA shares)."""

    def __init__(self) -> None:
        super().__init__()
        self.ticks: collections.Counter[str | None] = collections.Counter()

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        decision = super().decide(world, game)
        self.ticks.update(d.active for d in decision.decisions)
        return decision


def play(kind: str, seconds: float, seed: int) -> tuple[MatchResult, Counting]:
    team = Counting()
    options = MatchOptions(MATCHES[kind], duration_s=seconds, seed=seed)
    with InProcessMatch(options, teams={YELLOW: team, BLUE: BaselineTeam()}) as match:
        result = match.run()
    return result, team


def test_a_2v2_match_against_the_baseline_team_keeps_stop_and_plays_its_eas() -> None:
    result, team = play("2v2", 20.0, seed=1)
    assert result.rule_violations == {"stop_distance": 0}
    assert result.radio["errors"] == 0
    # Set pieces and running play both come from the ordering file.
    assert set(team.ticks) >= {"halt", "keep_distance", "goalkeeper", "kickoff_kick"}
    assert len(NINE & set(team.ticks)) >= 3, team.ticks


@pytest.mark.slow
def test_over_longer_matches_every_one_of_the_nine_eas_is_active_somewhere() -> None:
    seen: collections.Counter[str | None] = collections.Counter()
    for seed in (1, 2, 3):
        result, team = play("5v5", 120.0, seed)
        assert result.rule_violations == {"stop_distance": 0}
        seen.update(team.ticks)
    assert set(seen) >= NINE, sorted(NINE - set(seen))


# STOP against the order-based team: tests/sim/test_stack_scenarios.py plays its STOP scenario with each lineup.

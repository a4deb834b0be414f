"""The order-based team records, on the tick an EA stops being applied, that EA's ψ (``handed_over``)."""

from __future__ import annotations

import itertools

from robostack.model.game import GamePhase
from robostack.model.world import TeamColor
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.simple_teams import IdleTeam
from robostack.soccer.team import RobotDecision, Team
from sim.runner import MATCHES, InProcessMatch, MatchOptions


def test_psi_of_the_ea_left_is_recorded_only_on_the_tick_it_is_left() -> None:
    team = OrderedTeam()
    teams: dict[TeamColor, Team] = {TeamColor.YELLOW: team, TeamColor.BLUE: BaselineTeam()}
    history: dict[int, list[RobotDecision]] = {}
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=8.0, seed=1), teams) as match:

        def observe(match: InProcessMatch) -> None:
            for decision in match.last_ticks[TeamColor.YELLOW].decisions:
                history.setdefault(decision.robot_id, []).append(decision)

        match.run(observe=observe)
    changes = 0
    for decisions in history.values():
        for before, now in itertools.pairwise(decisions):
            left = before.active is not None and before.active != now.active
            same_ordering = before.ordering == now.ordering
            if left and same_ordering:
                changes += 1
                assert now.handed_over is not None  # ψ of the EA left, in the new state
                assert team.policies[now.ordering].action(before.active) is not None  # type: ignore[arg-type]
            elif not left:
                assert now.handed_over is None
    assert changes >= 3


def test_the_mission_holds_on_the_tick_our_goal_is_seen_and_no_ea_is_applied_then() -> None:
    """The game controller sends a goal's score with its STOP: the mission φ* (we scored) is seen on STOP's
    first tick — every robot's decision says so, and applies no EA in it (the mission is done)."""
    teams: dict[TeamColor, Team] = {TeamColor.YELLOW: OrderedTeam(), TeamColor.BLUE: IdleTeam()}
    seen: list[tuple[float, GamePhase, tuple[RobotDecision, ...]]] = []
    score = 0
    with InProcessMatch(MatchOptions(MATCHES["2v2"], duration_s=40.0, seed=0), teams) as match:

        def observe(match: InProcessMatch) -> None:
            nonlocal score
            tick = match.last_ticks[TeamColor.YELLOW]
            if tick.game.our_score > score or any(decision.mission for decision in tick.decisions):
                seen.append((tick.t, tick.game.phase, tick.decisions))
            score = tick.game.our_score

        match.run(observe=observe)
    assert seen, "no goal of ours in 40 s against an idle team"
    for _, phase, decisions in seen:
        assert phase is GamePhase.STOP
        assert decisions and all(d.mission and d.active is None for d in decisions)

"""The idle and random reference teams: what they do, and that the random one replays from its seed."""

from __future__ import annotations

import math

import pytest

from robostack.model import Command
from robostack.model.game import GamePhase, GameState
from robostack.model.world import Ball, FieldGeometry, Robot, Side, WorldState
from robostack.soccer.simple_teams import IdleTeam, RandomTeam

SCENE = WorldState(
    0.0,
    FieldGeometry.division_b(),
    ours=tuple(Robot(Side.US, i, -1.0 + i, 0.0, 0.0) for i in (2, 0, 1)),
    ball=Ball(0.0, 0.0),
)
RUNNING = GameState(phase=GamePhase.RUNNING, max_speed=math.inf)


def test_the_idle_team_commands_every_robot_to_stand_still() -> None:
    decision = IdleTeam().decide(SCENE, RUNNING)
    assert decision.commands == (Command(0), Command(1), Command(2)) and decision.nominated == frozenset()


def run(team: RandomTeam, ticks: int) -> list[tuple[Command, ...]]:
    return [team.decide(SCENE, RUNNING).commands for _ in range(ticks)]


def test_the_random_team_replays_from_its_seed_and_differs_between_seeds() -> None:
    assert run(RandomTeam(7), 50) == run(RandomTeam(7), 50)
    assert run(RandomTeam(7), 50) != run(RandomTeam(8), 50)


def test_the_random_team_moves_and_kicks_within_its_limits_and_holds_each_draw() -> None:
    ticks = run(RandomTeam(3, max_speed=2.0, hold_ticks=10), 200)
    commands = [c for tick in ticks for c in tick]
    assert all(c.speed <= 2.0 + 1e-9 and 0.0 <= c.kick_speed <= 6.5 for c in commands)
    assert max(c.speed for c in commands) > 1.0 and any(c.kick_speed > 0.0 for c in commands)
    assert ticks[0] == ticks[9] and ticks[9] != ticks[10]  # a draw lasts hold_ticks decisions


def test_the_random_team_obeys_halt() -> None:
    halt = GameState(phase=GamePhase.HALT)
    assert all(c.stop for c in RandomTeam(1).decide(SCENE, halt).commands)


def test_the_random_team_refuses_nonsense_settings() -> None:
    with pytest.raises(ValueError, match="RandomTeam"):
        RandomTeam(1, hold_ticks=0)

"""The rules' numbers as the rule book states them (shared/reference/ssl_protocols.md §3.6, §3.7, §6)."""

from __future__ import annotations

import math

import pytest

from robostack.model import rules
from robostack.model.game import GamePhase, safety_limits
from robostack.model.world import Side


def test_the_numbers_of_the_rule_book() -> None:
    assert (rules.STOP_MAX_SPEED, rules.STOP_BALL_DISTANCE) == (1.5, 0.5)
    assert rules.BALL_IN_PLAY_DISTANCE == 0.05
    assert (rules.BALL_PLACEMENT_TOLERANCE, rules.PLACEMENT_MIN_ROBOT_DISTANCE) == (0.15, 0.05)
    assert rules.PLACEMENT_FORCE_START_ROBOT_DISTANCE == 0.5
    assert (rules.KICKOFF_TIMEOUT, rules.PENALTY_TIMEOUT, rules.HALT_BRAKE_GRACE) == (10.0, 10.0, 2.0)
    assert rules.PENALTY_BEHIND_BALL_DISTANCE == 1.0
    assert (rules.MAX_BALL_SPEED, rules.ROBOT_RADIUS) == (6.5, 0.09)


@pytest.mark.parametrize(
    ("division", "free_kick", "robots"), [(rules.Division.A, 5.0, 11), (rules.Division.B, 10.0, 6)]
)
def test_what_differs_between_divisions(division: rules.Division, free_kick: float, robots: int) -> None:
    assert rules.free_kick_timeout(division) == free_kick
    assert rules.max_robots(division) == robots


@pytest.mark.parametrize("side", [Side.US, Side.THEM, None])
def test_every_phase_has_limits_and_only_halt_stands_still(side: Side | None) -> None:
    for phase in GamePhase:
        max_speed, ball_distance = safety_limits(phase, side)
        assert max_speed >= 0.0 and ball_distance >= 0.0
        assert (max_speed == 0.0) is (phase is GamePhase.HALT)
        if phase in (GamePhase.STOP, GamePhase.TIMEOUT):
            assert (max_speed, ball_distance) == (rules.STOP_MAX_SPEED, rules.STOP_BALL_DISTANCE)


def test_an_unknown_side_is_treated_like_theirs() -> None:
    for phase in GamePhase:
        assert safety_limits(phase, None) == safety_limits(phase, Side.THEM)
    assert safety_limits(GamePhase.FREE_KICK, Side.US) == (math.inf, 0.0)

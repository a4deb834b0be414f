"""Safety outranks the policy: HALT, stale vision, STOP's speed cap and ball distance."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.model import Command, KickKind, robot_velocity_to_field
from robostack.model.game import GamePhase, GameState, safety_limits
from robostack.model.world import Ball, FieldGeometry, Robot, Side, WorldState
from robostack.safety import SafetyConfig, enforce

GEOMETRY = FieldGeometry.division_b()


BALL = Ball(0.0, 0.0)


def world(*robots: Robot, ball: Ball | None = BALL) -> WorldState:
    return WorldState(t=0.0, geometry=GEOMETRY, ours=robots, ball=ball)


def game(phase: GamePhase, side: Side | None = None) -> GameState:
    speed, distance = safety_limits(phase, side)
    return GameState(phase=phase, side=side, max_speed=speed, ball_distance=distance)


FAST = Command(1, vx=3.0, vy=0.0, kick=KickKind.FLAT, kick_speed=5.0, dribbler=1.0)


def test_halt_stops_every_robot_including_unseen_ones() -> None:
    out = enforce(
        [FAST], [1, 2, 7], world(Robot(Side.US, 1, -2.0, 0.0, 0.0)), game(GamePhase.HALT), vision_age=0
    )
    assert [(c.robot_id, c.stop) for c in out] == [(1, True), (2, True), (7, True)]


@pytest.mark.parametrize("age", [0.26, math.inf])
def test_stale_vision_stops_everything(age: float) -> None:
    out = enforce(
        [FAST], [1], world(Robot(Side.US, 1, -2.0, 0.0, 0.0)), game(GamePhase.RUNNING), vision_age=age
    )
    assert out == [Command.halt(1)]


def test_no_world_or_no_game_yet_stops_everything() -> None:
    assert enforce([FAST], [1], None, game(GamePhase.RUNNING), vision_age=0) == [Command.halt(1)]
    assert enforce([FAST], [1], world(), None, vision_age=0) == [Command.halt(1)]


def test_stop_caps_speed_below_the_rule() -> None:
    robot = Robot(Side.US, 1, -2.0, 0.0, 0.0)
    (out,) = enforce([FAST], [1], world(robot), game(GamePhase.STOP), vision_age=0)
    assert out.speed == pytest.approx(1.5 * (1 - SafetyConfig().speed_margin))
    assert out.kick is KickKind.FLAT  # far from the ball: kicking is the rules' business, not a hazard


def test_near_the_ball_in_stop_no_motion_towards_it_and_no_kicking() -> None:
    # Robot 0.3 m left of the ball facing +x (towards it), told to drive forward and to the side.
    robot = Robot(Side.US, 1, -0.3, 0.0, 0.0)
    command = Command(1, vx=1.0, vy=0.5, kick=KickKind.FLAT, kick_speed=4.0, dribbler=1.0)
    (out,) = enforce([command], [1], world(robot), game(GamePhase.STOP), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, robot.theta)
    assert vx == pytest.approx(-SafetyConfig().retreat_speed) and vy == pytest.approx(0.5)  # backs away
    assert (out.kick, out.dribbler) == (KickKind.NONE, 0.0)


def test_a_robot_told_to_stand_inside_the_distance_backs_away() -> None:
    robot = Robot(Side.US, 1, 0.0, 0.2, math.pi / 2)  # above the ball, facing away from it
    (out,) = enforce([Command(1)], [1], world(robot), game(GamePhase.STOP), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, robot.theta)
    assert (vx, vy) == pytest.approx((0.0, SafetyConfig().retreat_speed))
    far = Robot(Side.US, 1, 0.0, 0.7, 0.0)
    assert enforce([Command(1)], [1], world(far), game(GamePhase.STOP), vision_age=0) == [Command(1)]


def test_our_kicker_is_exempt_from_the_distance_at_our_free_kick() -> None:
    robot = Robot(Side.US, 1, -0.3, 0.0, 0.0)
    command = Command(1, vx=1.0, kick=KickKind.FLAT, kick_speed=4.0)
    phase = game(GamePhase.FREE_KICK, Side.THEM)
    (kept,) = enforce([command], [1], world(robot), phase, vision_age=0, exempt=frozenset({1}))
    (held,) = enforce([command], [1], world(robot), phase, vision_age=0)
    assert kept.vx == 1.0 and kept.kick is KickKind.FLAT
    assert held.vx == pytest.approx(-SafetyConfig().retreat_speed) and held.kick is KickKind.NONE


def test_a_robot_the_policy_forgot_is_stopped() -> None:
    out = enforce([], [4], world(Robot(Side.US, 4, 1.0, 1.0, 0.0)), game(GamePhase.RUNNING), vision_age=0)
    assert out == [Command.halt(4)]


@given(
    x=st.floats(-4.0, 4.0), y=st.floats(-3.0, 3.0), theta=st.floats(-math.pi, math.pi),
    vx=st.floats(-5.0, 5.0), vy=st.floats(-5.0, 5.0),
)  # fmt: skip
def test_in_stop_no_robot_is_ever_commanded_faster_than_the_limit_or_towards_a_near_ball(
    x: float, y: float, theta: float, vx: float, vy: float
) -> None:
    robot = Robot(Side.US, 1, x, y, theta)
    (out,) = enforce([Command(1, vx=vx, vy=vy)], [1], world(robot), game(GamePhase.STOP), vision_age=0)
    assert out.speed <= 1.5 + 1e-9
    gap = math.hypot(x, y)
    fx, fy = robot_velocity_to_field(out.vx, out.vy, theta)
    towards_ball = fx * (-x / gap) + fy * (-y / gap) if gap > 0.0 else 0.0  # unit first: no underflow
    if 0.0 < gap < 0.6:
        assert towards_ball <= -SafetyConfig().retreat_speed + 1e-9  # backing away, sideways motion gives way
    elif gap >= 0.6:  # it can still halt at the distance: v·t + v²/(2a) <= room
        room, config = gap - 0.6, SafetyConfig()
        reaction, braking = config.reaction_time, config.approach_deceleration
        assert towards_ball * reaction + max(0.0, towards_ball) ** 2 / (2 * braking) <= room + 1e-9


def test_approaching_the_ball_in_stop_a_robot_slows_to_halt_at_the_distance() -> None:
    command = Command(1, vx=1.35)  # straight at the ball
    speeds = []
    for x in (-2.0, -1.2, -0.9, -0.7, -0.65, -0.6):
        (out,) = enforce(
            [command], [1], world(Robot(Side.US, 1, x, 0.0, 0.0)), game(GamePhase.STOP), vision_age=0
        )
        speeds.append(out.vx)
    assert speeds[:2] == [pytest.approx(1.35)] * 2  # far away: only the speed cap
    assert speeds[2:] == sorted(speeds[2:], reverse=True) and speeds[-1] == pytest.approx(0.0)
    assert speeds[2] < 1.1 and speeds[4] < 0.5


def test_a_ball_rolling_at_a_robot_inside_the_distance_makes_it_back_away_faster() -> None:
    robot = Robot(Side.US, 1, -0.3, 0.0, 0.0)
    rolling = world(robot, ball=Ball(0.0, 0.0, vx=-0.4))
    (out,) = enforce([Command(1)], [1], rolling, game(GamePhase.STOP), vision_age=0)
    assert out.vx == pytest.approx(-(SafetyConfig().retreat_speed + 0.4))
    away = world(robot, ball=Ball(0.0, 0.0, vx=0.4))  # rolling away: no licence to follow
    (out,) = enforce([Command(1)], [1], away, game(GamePhase.STOP), vision_age=0)
    assert out.vx == pytest.approx(-SafetyConfig().retreat_speed)

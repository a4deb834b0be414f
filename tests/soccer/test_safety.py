"""Safety outranks the policy: HALT, stale vision, STOP's speed cap and ball distance."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.errors import ConfigError
from robostack.model import Command, KickKind, robot_velocity_to_field
from robostack.model.game import GamePhase, GameState, safety_limits
from robostack.model.world import Ball, FieldGeometry, Robot, Side, WorldState
from robostack.safety import SafetyConfig, distance_margin, enforce, exempt_robot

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


def test_our_kicker_may_approach_the_ball_at_our_kickoff_and_nobody_at_theirs() -> None:
    robot = Robot(Side.US, 1, -0.3, 0.0, 0.0)
    command = Command(1, vx=1.0, kick=KickKind.FLAT, kick_speed=4.0)
    for phase in (GamePhase.PREPARE_KICKOFF, GamePhase.KICKOFF):  # the centre circle applies to both sides
        (kept,) = enforce([command], [1], world(robot), game(phase, Side.US), vision_age=0, nominated={1})
        assert kept == command
        (held,) = enforce([command], [1], world(robot), game(phase, Side.THEM), vision_age=0, nominated={1})
        assert held.vx == pytest.approx(-SafetyConfig().retreat_speed) and held.kick is KickKind.NONE


def test_of_two_nominees_only_the_one_nearest_the_ball_may_approach_it() -> None:
    near, far = Robot(Side.US, 2, -0.3, 0.0, 0.0), Robot(Side.US, 1, -0.4, 0.0, 0.0)
    commands = [Command(1, vx=1.0), Command(2, vx=1.0)]
    out = enforce(
        commands, [1, 2], world(near, far), game(GamePhase.KICKOFF, Side.US), vision_age=0, nominated={1, 2}
    )
    assert [c.vx for c in out] == [pytest.approx(-SafetyConfig().retreat_speed), 1.0]
    assert exempt_robot({1, 2}, world(near, far), game(GamePhase.KICKOFF, Side.US)) == 2


@pytest.mark.parametrize(
    ("phase", "side", "granted"),
    [
        (GamePhase.FREE_KICK, Side.US, 1),
        (GamePhase.PENALTY, Side.US, 1),
        (GamePhase.BALL_PLACEMENT, Side.US, 1),
        (GamePhase.FREE_KICK, Side.THEM, None),
        (GamePhase.FREE_KICK, None, None),  # whose is unknown: theirs
        (GamePhase.KICKOFF, Side.THEM, None),
        (GamePhase.STOP, None, None),
        (GamePhase.HALT, None, None),
        (GamePhase.TIMEOUT, Side.US, None),
        (GamePhase.RUNNING, None, None),
    ],
)
def test_the_safety_layer_grants_a_nomination_only_at_a_set_piece_of_ours(
    phase: GamePhase, side: Side | None, granted: int | None
) -> None:
    scene = world(Robot(Side.US, 1, -0.3, 0.0, 0.0))
    assert exempt_robot({1}, scene, game(phase, side)) == granted
    assert exempt_robot({5}, scene, game(phase, side)) is None  # a robot vision does not see: nobody


def test_the_margin_follows_the_trackers_uncertainty_over_a_floor_and_under_a_cap() -> None:
    config = SafetyConfig()
    sure, ball = Robot(Side.US, 1, 0.0, 0.0, 0.0, position_sigma=0.01), Ball(1.0, 0.0, position_sigma=0.01)
    assert distance_margin(sure, ball, config) == config.distance_margin  # 3 × 14 mm < 0.1 m
    unsure = replace(sure, position_sigma=0.04)
    assert distance_margin(unsure, replace(ball, position_sigma=0.03), config) == pytest.approx(3 * 0.05)
    assert distance_margin(unsure, replace(ball, position_sigma=1.0), config) == config.max_distance_margin
    assert (
        distance_margin(unsure, replace(ball, position_sigma=math.nan), config) == config.max_distance_margin
    )
    with pytest.raises(ConfigError, match="max_distance_margin"):
        SafetyConfig(distance_margin=0.3, max_distance_margin=0.2)


def test_an_unsure_tracker_keeps_a_robot_farther_off_the_ball() -> None:
    # 0.62 m from the ball: outside 0.5 + 0.1 m, inside 0.5 + 3 × 0.05 m.
    robot = Robot(Side.US, 1, -0.62, 0.0, 0.0)
    (sure,) = enforce([Command(1)], [1], world(robot), game(GamePhase.STOP), vision_age=0)
    unsure_ball = Ball(0.0, 0.0, position_sigma=0.05)
    (unsure,) = enforce([Command(1)], [1], world(robot, ball=unsure_ball), game(GamePhase.STOP), vision_age=0)
    assert sure == Command(1) and unsure.vx == pytest.approx(-SafetyConfig().retreat_speed)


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


def test_a_ball_rolling_at_a_robot_makes_it_step_out_of_the_path_not_back_along_it() -> None:
    robot = Robot(Side.US, 1, 1.0, 0.05, math.pi)  # 1 m ahead of a ball rolling at it at 3 m/s, a bit left
    rolling = world(robot, ball=Ball(0.0, 0.0, vx=3.0))
    (out,) = enforce([Command(1)], [1], rolling, game(GamePhase.STOP), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, robot.theta)
    # 0.55 m to clear in (1.0 - 0.6) / 3 s: at the limit, sideways, to the side it already is on.
    assert vx == pytest.approx(0.0, abs=1e-9) and vy == pytest.approx(1.35)
    told_to_meet_it = Command(1, vx=1.0)  # forward is -x: at the ball, along its path
    (out,) = enforce([told_to_meet_it], [1], rolling, game(GamePhase.STOP), vision_age=0)
    assert robot_velocity_to_field(out.vx, out.vy, robot.theta) == pytest.approx((0.0, 1.35))


def test_where_no_speed_limit_applies_a_robot_steps_aside_no_faster_than_stop_allows() -> None:
    robot = Robot(
        Side.US, 1, 0.7, 0.0, math.pi
    )  # their kickoff being prepared, a ball rolling at it at 4 m/s
    rolling = world(robot, ball=Ball(0.0, 0.0, vx=4.0))
    (out,) = enforce([Command(1)], [1], rolling, game(GamePhase.PREPARE_KICKOFF, Side.THEM), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, robot.theta)
    assert vx == pytest.approx(0.0, abs=1e-9) and abs(vy) == pytest.approx(1.5)


def test_at_their_free_kick_a_fast_ball_is_their_kick_taken_and_a_defender_does_not_dodge_it() -> None:
    robot = Robot(Side.US, 1, 1.0, 0.05, math.pi)
    kicked = world(robot, ball=Ball(0.0, 0.0, vx=3.0))
    (out,) = enforce([Command(1)], [1], kicked, game(GamePhase.FREE_KICK, Side.THEM), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, robot.theta)
    assert vx > 0.0 and abs(vy) < 0.5 * vx  # backs off along the path as before, in the ball's way


def test_a_keeper_on_its_line_steps_aside_from_a_ball_rolling_at_its_goal_not_into_it() -> None:
    half = GEOMETRY.half_length
    keeper = Robot(Side.US, 0, -half + 0.1, 0.0, 0.0)  # on the path, in front of our goal
    shot = world(keeper, ball=Ball(-half + 2.0, 0.0, vx=-3.0))
    (out,) = enforce([Command(0)], [0], shot, game(GamePhase.STOP), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, keeper.theta)
    assert vx >= 0.0 and abs(vy) > 1.0  # sideways, never back towards the goal
    ball = Ball(-half + 0.4, 0.0)  # at rest 0.3 m in front of the keeper: backing straight is blocked
    (out,) = enforce([Command(0)], [0], world(keeper, ball=ball), game(GamePhase.STOP), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, keeper.theta)
    assert vx >= 0.0 and abs(vy) == pytest.approx(
        SafetyConfig().retreat_speed
    )  # along the line, out of the mouth


def test_a_robot_backed_against_the_touch_line_wall_turns_along_it() -> None:
    wall = GEOMETRY.half_width + GEOMETRY.boundary_width - GEOMETRY.max_robot_radius
    robot = Robot(Side.US, 1, 0.0, wall - 0.02, 0.0)
    ball = Ball(0.0, wall - 0.32)  # below it, 0.3 m: straight away is into the wall
    (out,) = enforce([Command(1)], [1], world(robot, ball=ball), game(GamePhase.STOP), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, robot.theta)
    assert abs(vx) > 0.2 and vy < 0.5 * abs(vx)


def test_a_robot_boxed_in_a_corner_by_the_ball_holds_rather_than_slide_along_a_wall_past_it() -> None:
    x_wall = GEOMETRY.half_length + GEOMETRY.boundary_width_goal_line - GEOMETRY.max_robot_radius
    y_wall = GEOMETRY.half_width + GEOMETRY.boundary_width - GEOMETRY.max_robot_radius
    robot = Robot(Side.US, 1, x_wall - 0.01, -(y_wall - 0.01), 0.0)
    ball = Ball(robot.x - 0.25, robot.y + 0.38)  # 0.45 m off, every way out passes nearer the ball
    gap = math.hypot(ball.x - robot.x, ball.y - robot.y)
    ux, uy = (ball.x - robot.x) / gap, (ball.y - robot.y) / gap
    for told in (Command(1), Command(1, vx=0.0, vy=1.0), Command(1, vx=-1.0, vy=0.0)):
        (out,) = enforce([told], [1], world(robot, ball=ball), game(GamePhase.STOP), vision_age=0)
        vx, vy = robot_velocity_to_field(out.vx, out.vy, robot.theta)
        assert vx * ux + vy * uy <= 1e-9  # never towards the ball
        assert abs(vx * uy - vy * ux) < 1e-9  # and no sliding along a wall: it backs into its corner


def test_against_the_touch_line_wall_a_robot_goes_round_the_ball_the_long_way_not_into_the_corner() -> None:
    x_wall = GEOMETRY.half_length + GEOMETRY.boundary_width_goal_line - GEOMETRY.max_robot_radius
    y_wall = GEOMETRY.half_width + GEOMETRY.boundary_width - GEOMETRY.max_robot_radius
    robot = Robot(Side.US, 1, x_wall - 0.46, -(y_wall - 0.01), 0.0)  # the ball 0.4 m above, nearly straight
    ball = Ball(robot.x - 0.01, robot.y + 0.4)
    (out,) = enforce([Command(1)], [1], world(robot, ball=ball), game(GamePhase.STOP), vision_age=0)
    vx, _ = robot_velocity_to_field(out.vx, out.vy, robot.theta)
    assert vx < -0.4  # along the wall towards the field's length, not the 0.46 m to the corner


def placement(side: Side, target: tuple[float, float] = (2.0, 0.0)) -> GameState:
    return replace(game(GamePhase.BALL_PLACEMENT, side), ball_placement_target=target)


def test_at_their_placement_a_robot_keeps_off_the_whole_line_to_the_target() -> None:
    """The rules' stadium: 0.5 m from every point between the ball (0, 0) and the target (2, 0), not only
    from the ball. A robot 0.3 m beside the line's middle, told to drive across it, backs straight off it."""
    robot = Robot(Side.US, 1, 1.0, 0.3, 0.0)
    across = Command(1, vx=0.0, vy=-1.0)  # facing +x: -vy is towards the line
    (out,) = enforce([across], [1], world(robot), placement(Side.THEM), vision_age=0)
    vx, vy = robot_velocity_to_field(out.vx, out.vy, robot.theta)
    assert (vx, vy) == pytest.approx((0.0, SafetyConfig().retreat_speed))
    past = Robot(Side.US, 1, 2.3, 0.0, 0.0)  # past the target: kept off the target's end of the stadium
    (out,) = enforce([Command(1, vx=-1.0)], [1], world(past), placement(Side.THEM), vision_age=0)
    assert out.vx == pytest.approx(SafetyConfig().retreat_speed)
    (ours,) = enforce([across], [1], world(robot), placement(Side.US), vision_age=0)
    assert ours == across  # our own placement: no corridor for us


@given(x=st.floats(-1.0, 3.0), y=st.floats(-1.0, 1.0), vx=st.floats(-5.0, 5.0), vy=st.floats(-5.0, 5.0))
def test_at_their_placement_no_robot_near_the_line_is_commanded_towards_it(
    x: float, y: float, vx: float, vy: float
) -> None:
    robot = Robot(Side.US, 1, x, y, 0.0)
    (out,) = enforce([Command(1, vx=vx, vy=vy)], [1], world(robot), placement(Side.THEM), vision_age=0)
    px, py = min(max(x, 0.0), 2.0), 0.0  # the line's point nearest the robot
    gap = math.hypot(x - px, y - py)
    if 0.0 < gap < 0.6:
        towards = out.vx * (px - x) / gap + out.vy * (py - y) / gap  # theta 0: robot frame = field frame
        assert towards <= -SafetyConfig().retreat_speed + 1e-9 and out.speed <= 1.5 + 1e-9

"""The vision frame → our frame: the field turns when we attack −x, colours become us and them."""

from __future__ import annotations

import math
import random
from dataclasses import replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.model.world import (
    FieldGeometry,
    Robot,
    Side,
    TeamColor,
    WorldState,
    to_our_angle,
    to_our_point,
    we_attack_positive_x,
)
from robostack.vision.tracked import TrackedBall, TrackedRobot, TrackedState
from robostack.vision.world_view import to_world

GEOMETRY = FieldGeometry.division_a()


def _robot(color: TeamColor, robot_id: int, x: float, y: float, theta: float = 0.0) -> TrackedRobot:
    return TrackedRobot(color, robot_id, x, y, theta, 1.0, -0.5, 2.0, 0.9, 0.0, True)


def _state(*robots: TrackedRobot, ball: TrackedBall | None = None) -> TrackedState:
    return TrackedState(1.0, {(r.color, r.id): r for r in robots}, ball)


@pytest.mark.parametrize(
    ("color", "blue_on_positive_half", "expected"),
    [
        (TeamColor.BLUE, True, False),  # blue's goal at +x: blue attacks −x
        (TeamColor.BLUE, False, True),
        (TeamColor.YELLOW, True, True),
        (TeamColor.YELLOW, False, False),
    ],
)
def test_which_way_we_attack(color: TeamColor, blue_on_positive_half: bool, expected: bool) -> None:
    assert we_attack_positive_x(color, blue_on_positive_half) is expected


def test_attacking_positive_x_keeps_the_frame_and_sorts_us_from_them() -> None:
    state = _state(
        _robot(TeamColor.BLUE, 4, 1.0, 2.0, 0.5),
        _robot(TeamColor.BLUE, 1, 0.0, 0.0),
        _robot(TeamColor.YELLOW, 0, -1, 0),
    )
    world = to_world(state, our_color=TeamColor.BLUE, we_attack_positive_x=True, geometry=GEOMETRY, t=1.5)
    assert [r.id for r in world.ours] == [1, 4]
    assert [r.id for r in world.theirs] == [0]
    assert {r.side for r in world.ours} == {Side.US}
    robot = world.robot(Side.US, 4)
    assert robot is not None
    assert (robot.x, robot.y, robot.theta, robot.vx, robot.vy, robot.omega) == (1.0, 2.0, 0.5, 1.0, -0.5, 2.0)
    assert world.t == 1.5
    assert world.ball is None


def test_attacking_negative_x_turns_the_field_half_a_turn() -> None:
    ball = TrackedBall(3.0, -1.0, 0.02, 2.0, 1.0, 0.8, 0.9, True)
    state = _state(_robot(TeamColor.YELLOW, 2, 1.0, 2.0, 0.5), ball=ball)
    world = to_world(state, our_color=TeamColor.YELLOW, we_attack_positive_x=False, geometry=GEOMETRY, t=1.0)
    robot = world.ours[0]
    assert (robot.x, robot.y, robot.vx, robot.vy) == (-1.0, -2.0, -1.0, 0.5)
    assert robot.theta == pytest.approx(0.5 - math.pi)
    assert robot.omega == 2.0  # a half turn does not mirror: turning left stays turning left
    assert world.ball is not None
    assert (world.ball.x, world.ball.y, world.ball.z, world.ball.vx, world.ball.vy) == (
        -3.0,
        1.0,
        0.02,
        -2.0,
        -1.0,
    )


def test_the_goal_we_attack_is_at_plus_x_in_our_frame() -> None:
    # Yellow with blue on the positive half: yellow attacks +x, blue attacks −x (its goal is at +x).
    for color in (TeamColor.YELLOW, TeamColor.BLUE):
        positive = we_attack_positive_x(color, blue_team_on_positive_half=True)
        goal_we_attack_in_vision = (
            (GEOMETRY.half_length, 0.0) if color is TeamColor.YELLOW else (-GEOMETRY.half_length, 0.0)
        )
        assert to_our_point(*goal_we_attack_in_vision, positive) == pytest.approx(GEOMETRY.their_goal)


def test_our_colour_must_be_a_team() -> None:
    with pytest.raises(ValueError, match="our_color"):
        to_world(_state(), our_color=TeamColor.UNKNOWN, we_attack_positive_x=True, geometry=GEOMETRY, t=0.0)


coordinate = st.floats(-7.0, 7.0)


@given(coordinate, coordinate, st.floats(-10.0, 10.0), st.booleans())
def test_the_turn_is_its_own_inverse(x: float, y: float, theta: float, positive: bool) -> None:
    back = to_our_point(*to_our_point(x, y, positive), positive)
    assert back == (x, y)
    twice = to_our_angle(to_our_angle(theta, positive), positive)
    assert math.remainder(twice - theta, math.tau) == pytest.approx(0.0, abs=1e-9)


@given(coordinate, coordinate, coordinate, coordinate, st.booleans())
def test_the_turn_keeps_distances(x1: float, y1: float, x2: float, y2: float, positive: bool) -> None:
    state = _state(_robot(TeamColor.BLUE, 0, x1, y1), _robot(TeamColor.YELLOW, 0, x2, y2))
    world = to_world(state, our_color=TeamColor.BLUE, we_attack_positive_x=positive, geometry=GEOMETRY, t=0.0)
    us, them = world.ours[0], world.theirs[0]
    assert math.hypot(us.x - them.x, us.y - them.y) == pytest.approx(math.hypot(x1 - x2, y1 - y2))


def test_the_trackers_uncertainty_reaches_the_model_unchanged_by_the_turn() -> None:
    robot = replace(_robot(TeamColor.YELLOW, 2, 1.0, 2.0), position_sigma=0.04)
    ball = TrackedBall(3.0, -1.0, 0.0, 0.0, 0.0, 0.8, 0.9, True, position_sigma=0.02)
    for positive in (True, False):
        world = to_world(
            _state(robot, ball=ball),
            our_color=TeamColor.YELLOW,
            we_attack_positive_x=positive,
            geometry=GEOMETRY,
            t=1.0,
        )
        assert world.ours[0].position_sigma == 0.04
        assert world.ball is not None and world.ball.position_sigma == 0.02


def _to_world_by_the_flip(tracked: TrackedState, our_color: TeamColor, positive: bool) -> WorldState:
    """to_world's robots as written before its loop was written out: each through the model's flip."""

    def robot(r: TrackedRobot, side: Side) -> Robot:
        x, y = to_our_point(r.x, r.y, positive)
        vx, vy = to_our_point(r.vx, r.vy, positive)
        theta = to_our_angle(r.theta, positive)
        return Robot(side, r.id, x, y, theta, vx, vy, r.omega, r.confidence, r.position_sigma)

    ours, theirs = [], []
    for (color, _), r in sorted(tracked.robots.items()):
        if color is our_color:
            ours.append(robot(r, Side.US))
        else:
            theirs.append(robot(r, Side.THEM))
    return WorldState(0.0, GEOMETRY, tuple(ours), tuple(theirs))


def _bits(world: WorldState) -> list[tuple[object, ...]]:
    return [
        (
            r.side,
            r.id,
            *(v.hex() for v in (r.x, r.y, r.theta, r.vx, r.vy, r.omega, r.confidence, r.position_sigma)),
        )
        for r in (*world.ours, *world.theirs)
    ]


def test_the_written_out_robot_loop_gives_the_flip_bit_for_bit() -> None:
    rng = random.Random(1)
    awkward = [0.0, -0.0, math.pi, -math.pi, math.tau, -math.tau, 1e-300, -1e-300, math.nan, 7.0, -7.0]
    for _ in range(500):
        robots = {}
        for key in rng.sample([(c, i) for c in (TeamColor.YELLOW, TeamColor.BLUE) for i in range(16)], 12):
            v = [rng.choice(awkward) if rng.random() < 0.2 else rng.uniform(-7.0, 7.0) for _ in range(8)]
            robots[key] = TrackedRobot(
                key[0], key[1], v[0], v[1], v[2], v[3], v[4], v[5], v[6], 0.0, True, v[7]
            )
        state = TrackedState(1.0, robots, None)
        for color in (TeamColor.YELLOW, TeamColor.BLUE):
            for positive in (True, False):
                world = to_world(
                    state, our_color=color, we_attack_positive_x=positive, geometry=GEOMETRY, t=0.0
                )
                assert _bits(world) == _bits(_to_world_by_the_flip(state, color, positive))

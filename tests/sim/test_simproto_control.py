"""Simulator control (port 10300) applied to the world: teleports, the speed request, refused parts."""

from __future__ import annotations

import math
from collections import Counter

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robostack.model.world import FieldGeometry, TeamColor
from robostack.proto.ssl_simulation_control_pb2 import SimulatorCommand, SimulatorResponse
from sim import SimWorld
from sim.simproto import apply_simulator_command
from tests.wire import f32, nested, uint

BLUE, YELLOW = TeamColor.BLUE, TeamColor.YELLOW


def control(payload: bytes) -> bytes:
    """SimulatorCommand.control (1) holding ``payload``."""
    return nested(1, payload)


def teleport_ball(payload: bytes) -> bytes:
    return control(nested(1, payload))


def teleport_robot(team: int, robot_id: int, payload: bytes = b"") -> bytes:
    """SimulatorControl.teleport_robot (2): RobotId (1: id 1, team 2) then ``payload``."""
    return nested(2, nested(1, uint(1, robot_id) + uint(2, team)) + payload)


def run(
    world: SimWorld, datagram: bytes, counts: Counter[str] | None = None
) -> tuple[list[str], float | None]:
    outcome = apply_simulator_command(world, datagram, counts=counts)
    response = SimulatorResponse()
    response.ParseFromString(outcome.response)
    return [error.code for error in response.errors], outcome.simulation_speed


def world_b() -> SimWorld:
    return SimWorld(FieldGeometry.division_b())


def test_teleport_ball_sets_what_is_given_and_keeps_the_rest():
    world = world_b()
    world.set_ball(1.0, 2.0, vx=0.5)
    assert run(world, teleport_ball(f32(1, -1.5) + f32(5, 1.25))) == ([], None)
    ball = world.truth().ball
    assert ball is not None
    assert (ball.x, ball.y, ball.z, ball.vx, ball.vy, ball.vz) == (-1.5, 2.0, 0.0, 0.5, 1.25, 0.0)


def test_teleport_ball_in_the_air_and_roll_is_honoured():
    world = world_b()
    assert run(world, teleport_ball(f32(1, 0.5) + f32(2, 0.5) + f32(3, 0.25) + uint(8, 1)))[0] == []
    ball = world.truth().ball
    assert ball is not None and (ball.x, ball.y, ball.z) == (0.5, 0.5, 0.25)


@pytest.mark.parametrize(
    ("payload", "code"),
    [
        (f32(1, 1.0) + uint(9, 1), "UNSUPPORTED_BY_FORCE"),
        (f32(1, 1.0) + uint(7, 1), "UNSUPPORTED_TELEPORT_SAFELY"),
        (f32(1, math.nan), "NOT_FINITE"),
        (f32(1, 20.0), "BAD_TELEPORT"),
        (f32(3, -0.1), "BAD_TELEPORT"),
    ],
)
def test_a_teleport_ball_that_cannot_be_honoured_leaves_the_ball_alone(payload, code):
    world = world_b()
    world.set_ball(0.3, 0.4)
    counts: Counter[str] = Counter()
    assert run(world, teleport_ball(payload), counts)[0] == [code]
    assert counts == Counter({code: 1})
    ball = world.truth().ball
    assert ball is not None and (ball.x, ball.y) == (0.3, 0.4)


def test_teleport_robot_adds_places_and_removes():
    world = world_b()
    add = teleport_robot(2, 4, f32(2, 1.0) + f32(3, -1.0) + f32(4, 0.5) + f32(5, 0.25) + uint(8, 1))
    assert run(world, control(add))[0] == []
    robot = world.truth().robot(BLUE, 4)
    assert robot is not None
    assert (robot.x, robot.y, robot.theta, robot.vx) == pytest.approx((1.0, -1.0, 0.5, 0.25))
    move = teleport_robot(2, 4, f32(3, 2.0))  # only y: x and orientation kept, velocities to 0
    assert run(world, control(move))[0] == []
    robot = world.truth().robot(BLUE, 4)
    assert robot is not None and (robot.x, robot.y, robot.theta, robot.vx) == pytest.approx(
        (1.0, 2.0, 0.5, 0.0)
    )
    assert run(world, control(teleport_robot(2, 4, uint(8, 0))))[0] == []
    assert world.robot_keys == ()
    assert run(world, control(teleport_robot(2, 4, uint(8, 0))))[0] == []  # removing an absent robot: done


@pytest.mark.parametrize(
    ("payload", "code"),
    [
        (teleport_robot(1, 3, f32(2, 0.0)), "UNKNOWN_ROBOT"),  # not on the field and not asked to be present
        (teleport_robot(1, 3, uint(8, 1)), "MISSING_FIELD"),  # present without a position
        (teleport_robot(0, 3, f32(2, 0.0) + f32(3, 0.0) + uint(8, 1)), "BAD_TELEPORT"),  # team UNKNOWN
        (teleport_robot(1, 16, f32(2, 0.0) + f32(3, 0.0) + uint(8, 1)), "BAD_TELEPORT"),  # id beyond 15
        (teleport_robot(1, 3, f32(2, 0.0) + f32(3, 9.0) + uint(8, 1)), "BAD_TELEPORT"),  # behind the walls
        (teleport_robot(1, 3, f32(2, 0.0) + f32(3, math.inf) + uint(8, 1)), "NOT_FINITE"),
        (teleport_robot(1, 3, f32(2, 0.0) + f32(3, 0.0) + uint(8, 1) + uint(9, 1)), "UNSUPPORTED_BY_FORCE"),
        (nested(2, f32(2, 1.0)), "MISSING_FIELD"),  # no RobotId
    ],
)
def test_a_teleport_robot_that_cannot_be_honoured_changes_nothing(payload, code):
    world = world_b()
    assert run(world, control(payload))[0] == [code]
    assert world.robot_keys == ()


def test_one_refused_teleport_does_not_stop_the_others():
    world = world_b()
    payload = teleport_robot(1, 0, uint(8, 1)) + teleport_robot(1, 1, f32(2, 0.5) + f32(3, 0.5) + uint(8, 1))
    assert run(world, control(payload))[0] == ["MISSING_FIELD"]
    assert world.robot_keys == ((YELLOW, 1),)


@pytest.mark.parametrize(("speed", "expected"), [(2.0, ([], 2.0)), (0.0, ([], 0.0))])
def test_the_simulation_speed_is_handed_back_to_the_loop(speed, expected):
    assert run(world_b(), control(f32(3, speed))) == expected


@pytest.mark.parametrize("speed", [-1.0, math.nan, math.inf])
def test_an_impossible_simulation_speed_is_refused(speed):
    assert run(world_b(), control(f32(3, speed))) == (["BAD_SIMULATION_SPEED"], None)


def test_simulator_config_is_refused_as_unsupported_naming_its_parts():
    world = world_b()
    outcome = apply_simulator_command(world, nested(2, uint(4, 10020)))
    response = SimulatorResponse()
    response.ParseFromString(outcome.response)
    assert [(e.code, "vision_port" in e.message) for e in response.errors] == [("UNSUPPORTED_CONFIG", True)]


def test_an_empty_command_is_a_valid_empty_response():
    assert run(world_b(), b"") == ([], None)


@settings(max_examples=200)
@given(st.binary(max_size=200))
def test_random_bytes_never_raise(datagram):
    world = world_b()
    world.add_robot(BLUE, 0, 0.0, 0.0)
    counts: Counter[str] = Counter()
    errors, _ = run(world, datagram, counts)
    assert sum(counts.values()) == len(errors)
    world.step(0.02)


@settings(max_examples=50)
@given(
    st.lists(
        st.tuples(st.sampled_from([0, 1, 2, 3]), st.integers(0, 20), st.floats(width=32), st.booleans()),
        max_size=6,
    ),
    st.floats(width=32),
)
def test_any_well_formed_control_never_raises(teleports, value):
    world = world_b()
    command = SimulatorCommand()
    ball = command.control.teleport_ball
    ball.x, ball.vz = value, value
    for team, robot_id, x, present in teleports:
        wire = command.control.teleport_robot.add(x=x, y=value, present=present)
        wire.id.MergeFromString(uint(1, robot_id) + uint(2, team))  # team 3: unknown to the closed enum
    command.control.simulation_speed = value
    run(world, command.SerializePartialToString())
    world.step(0.05)

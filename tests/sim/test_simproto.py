"""Robot control of the SSL simulation protocol applied to the world: hand-built datagrams, frames, kicks, errors."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robostack.errors import ConfigError
from robostack.model import Command
from robostack.model.world import FieldGeometry, TeamColor
from robostack.proto.ssl_simulation_robot_control_pb2 import RobotControl
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse
from sim import Kick, KickKind, SimWorld
from sim.motor import AIM_TOLERANCE
from sim.simproto import ControlLimits, ErrorCode, apply_robot_control
from sim.wheels import WheelGeometry
from tests.wire import f32, nested, uint

BLUE, YELLOW = TeamColor.BLUE, TeamColor.YELLOW


def world_with(*robots: tuple[TeamColor, int, float, float, float]) -> SimWorld:
    world = SimWorld(FieldGeometry.division_b())
    for color, robot_id, x, y, theta in robots:
        world.add_robot(color, robot_id, x, y, theta)
    return world


def local(forward: float, left: float, angular: float) -> bytes:
    return nested(2, f32(1, forward) + f32(2, left) + f32(3, angular))


def global_(x: float, y: float, angular: float) -> bytes:
    return nested(3, f32(1, x) + f32(2, y) + f32(3, angular))


def wheels(front_right: float, back_right: float, back_left: float, front_left: float) -> bytes:
    return nested(1, f32(1, front_right) + f32(2, back_right) + f32(3, back_left) + f32(4, front_left))


def command(robot_id: int, move: bytes = b"", extra: bytes = b"") -> bytes:
    """RobotControl.robot_commands (1) holding one RobotCommand: id (1), move_command (2), then ``extra``."""
    body = uint(1, robot_id) + (nested(2, move) if move else b"") + extra
    return nested(1, body)


def respond(world: SimWorld, datagram: bytes, color: TeamColor = BLUE, **kwargs) -> RobotControlResponse:
    response = RobotControlResponse()
    response.ParseFromString(apply_robot_control(world, color, datagram, **kwargs))
    return response


def codes(response: RobotControlResponse) -> list[str]:
    return [error.code for error in response.errors]


def test_a_hand_built_local_velocity_datagram_drives_the_robot_forward_and_left():
    world = world_with((BLUE, 3, 0.0, 0.0, math.pi / 2))  # facing +y: forward is +y, left is -x
    response = respond(world, command(3, local(1.0, 0.5, 0.0)))
    assert codes(response) == []
    assert [(f.id, f.dribbler_ball_contact) for f in response.feedback] == [(3, False)]
    world.step(1.0)
    robot = world.truth().robot(BLUE, 3)
    assert robot is not None
    assert (robot.vx, robot.vy) == pytest.approx((-0.5, 1.0), abs=0.01)


def test_robot_control_is_addressed_to_one_team():
    world = world_with((BLUE, 1, 0.0, 0.0, 0.0), (YELLOW, 1, 1.0, 1.0, 0.0))
    response = respond(world, command(1, local(1.0, 0.0, 0.0)), YELLOW)
    world.step(1.0)
    yellow, blue = world.truth().robot(YELLOW, 1), world.truth().robot(BLUE, 1)
    assert codes(response) == [] and yellow is not None and blue is not None
    assert yellow.vx == pytest.approx(1.0, abs=0.01) and blue.speed == 0.0


def test_global_velocity_is_in_the_field_frame_whatever_the_heading():
    world = world_with((BLUE, 0, 0.0, 0.0, 2.0))
    respond(world, command(0, global_(0.8, -0.6, 0.0)))
    world.step(1.0)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None and (robot.vx, robot.vy) == pytest.approx((0.8, -0.6), abs=0.01)


def test_four_equal_wheel_speeds_spin_the_robot_counter_clockwise_on_the_spot():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    respond(world, command(0, wheels(0.4, 0.4, 0.4, 0.4)))
    world.step(1.0)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None and robot.speed < 1e-6
    assert robot.omega == pytest.approx(0.4 / WheelGeometry().distance, rel=1e-3)


def _drive(move: bytes, theta: float) -> tuple[float, float, float, float, float]:
    world = world_with((BLUE, 0, 0.0, 0.0, theta))
    respond(world, command(0, move))
    world.step(0.5)
    robot = world.truth().robot(BLUE, 0)
    assert robot is not None
    return robot.x, robot.y, robot.theta, robot.vx, robot.vy


finite_speed = st.floats(-2.0, 2.0, width=32)


@settings(max_examples=15)
@given(
    forward=finite_speed,
    left=finite_speed,
    angular=st.floats(-3.0, 3.0, width=32),
    theta=st.floats(-3.1, 3.1),
)
def test_local_global_and_wheel_velocity_give_the_same_motion(forward, left, angular, theta):
    c, s = math.cos(theta), math.sin(theta)
    wheel_speeds = WheelGeometry().to_wheels(forward, left, angular)
    by_local = _drive(local(forward, left, angular), theta)
    by_global = _drive(global_(c * forward - s * left, s * forward + c * left, angular), theta)
    by_wheels = _drive(wheels(*wheel_speeds), theta)
    # float32 on the wire: the three commands agree to ~1e-7 relative. But the drive is re-aimed only after the
    # robot turned AIM_TOLERANCE, so a world velocity may be that many radians stale: at up to 2√2 m/s that is
    # ~3e-4 m/s, and a wheel command's float32 ω (ill-conditioned when ω is small) can land on the other side of
    # a re-aim. Positions over 0.5 s agree to well under 1 mm all the same.
    tolerance = 1e-4 + AIM_TOLERANCE * 2.0 * math.sqrt(2.0)
    assert by_global == pytest.approx(by_local, abs=tolerance)
    assert by_wheels == pytest.approx(by_local, abs=tolerance)


def _ball_at_front(world: SimWorld) -> None:
    world.set_ball(0.075 + 0.0215 + 0.002, 0.0)


def _kick(extra: bytes) -> tuple[list[Kick], SimWorld]:
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    _ball_at_front(world)
    respond(world, command(0, extra=extra))
    world.step(0.1)
    return [e for e in world.pop_events() if isinstance(e, Kick)], world


def test_a_kick_speed_without_an_angle_is_a_flat_kick():
    kicks, world = _kick(f32(3, 4.0))
    ball = world.truth().ball
    assert [(k.speed, k.chip) for k in kicks] == [(4.0, False)]
    assert ball is not None and ball.z == 0.0 and ball.vx > 3.5


def test_a_kick_angle_makes_a_chip_that_lands_where_the_commanded_one_would():
    speed, angle = 4.0, 30.0
    kicks, world = _kick(f32(3, speed) + f32(4, angle))
    assert len(kicks) == 1 and kicks[0].chip
    elevation = world.config.kicker.chip_angle
    carry = kicks[0].speed ** 2 * math.sin(2 * elevation) / 9.81
    assert carry == pytest.approx(speed**2 * math.sin(math.radians(2 * angle)) / 9.81, rel=1e-5)


def test_no_kick_speed_means_no_kick_even_after_a_kick():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    respond(world, command(0, local(0.0, 0.0, 0.0), f32(3, 4.0)))
    respond(world, command(0))  # unset kick: the kicker is disarmed
    world.step(0.05)
    _ball_at_front(world)
    world.step(0.2)
    assert not [e for e in world.pop_events() if isinstance(e, Kick)]
    assert world.last_command(BLUE, 0).kick is KickKind.NONE


@pytest.mark.parametrize(("rpm", "setting"), [(500.0, 0.5), (1000.0, 1.0), (30000.0, 1.0), (-800.0, 0.0)])
def test_dribbler_rpm_maps_onto_the_worlds_setting(rpm, setting):
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    respond(world, command(0, extra=f32(5, rpm)))
    assert world.last_command(BLUE, 0).dribbler == setting


def test_the_dribbler_holds_a_ball_and_the_feedback_reports_contact():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    respond(world, command(0, extra=f32(5, 1000.0)))
    world.set_ball(0.5, 0.0, vx=-1.2)
    world.step(1.0)
    response = respond(world, command(0))  # nothing set: dribbler and motion unchanged
    assert [(f.id, f.dribbler_ball_contact) for f in response.feedback] == [(0, True)]
    assert world.last_command(BLUE, 0) == Command(0, dribbler=1.0)


def test_unset_motion_keeps_the_last_one():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    respond(world, command(0, local(1.0, 0.0, 0.5)))
    respond(world, command(0, extra=f32(5, 500.0)))
    assert world.last_command(BLUE, 0) == Command(0, vx=1.0, omega=0.5, dribbler=0.5)


def test_unknown_duplicate_and_idless_commands_are_refused_and_the_rest_applied():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0), (BLUE, 1, 1.0, 0.0, 0.0), (YELLOW, 2, 2.0, 0.0, 0.0))
    datagram = (
        command(2, local(1.0, 0.0, 0.0))  # a yellow robot, not blue
        + command(0, local(1.0, 0.0, 0.0))
        + command(0, local(-1.0, 0.0, 0.0))
        + nested(1, nested(2, local(1.0, 0.0, 0.0)))  # no id
        + command(1, nested(2, f32(1, 1.0)))  # local velocity without left and angular
    )
    counts: Counter[str] = Counter()
    response = respond(world, datagram, counts=counts)
    assert codes(response) == ["UNKNOWN_ROBOT", "DUPLICATE_ROBOT", "MISSING_FIELD", "MISSING_FIELD"]
    assert [f.id for f in response.feedback] == [0, 1]
    assert counts == Counter({"UNKNOWN_ROBOT": 1, "DUPLICATE_ROBOT": 1, "MISSING_FIELD": 2})
    assert world.last_command(BLUE, 0).vx == 1.0 and world.last_command(BLUE, 1) == Command(1)


def test_an_empty_datagram_is_an_empty_command_and_garbage_is_refused_naming_the_schema():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    assert codes(respond(world, b"")) == []
    response = respond(world, b"\xff\xff\xff")
    assert codes(response) == ["DECODE_FAILED"]
    assert response.errors[0].message.startswith("not a RobotControl:")


@pytest.mark.parametrize(
    ("extra", "code"),
    [
        (f32(3, math.inf), ErrorCode.NOT_FINITE),
        (f32(5, math.nan), ErrorCode.NOT_FINITE),
        (f32(3, 3.0) + f32(4, 95.0), ErrorCode.BAD_KICK_ANGLE),
        (f32(3, 3.0) + f32(4, -5.0), ErrorCode.BAD_KICK_ANGLE),
        (nested(2, local(math.nan, 0.0, 0.0)), ErrorCode.NOT_FINITE),
        (nested(2, wheels(0.0, math.inf, 0.0, 0.0)), ErrorCode.NOT_FINITE),
    ],
)
def test_absurd_numbers_refuse_that_robots_command_and_keep_the_last(extra, code):
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    respond(world, command(0, local(0.5, 0.0, 0.0)))
    response = respond(world, command(0, extra=extra))
    assert codes(response) == [code.value] and [f.id for f in response.feedback] == [0]
    assert world.last_command(BLUE, 0) == Command(0, vx=0.5)


def test_too_many_commands_are_cut_at_the_limit():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    datagram = b"".join(command(0) for _ in range(5))
    response = respond(world, datagram, limits=ControlLimits(max_commands=2))
    assert codes(response) == ["TOO_MANY", "DUPLICATE_ROBOT"]


def test_control_limits_name_the_wrong_key():
    with pytest.raises(ConfigError, match="dribbler_full_rpm"):
        ControlLimits(dribbler_full_rpm=0.0)
    with pytest.raises(ConfigError, match="max_commands"):
        ControlLimits(max_commands=0)


@settings(max_examples=200)
@given(st.binary(max_size=200))
def test_random_bytes_never_raise_and_always_answer(datagram):
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0))
    counts: Counter[str] = Counter()
    response = respond(world, datagram, counts=counts)
    assert sum(counts.values()) == len(response.errors)
    world.step(0.02)


@settings(max_examples=50)
@given(st.lists(st.tuples(st.integers(0, 40), st.floats(width=32), st.floats(width=32)), max_size=8))
def test_any_well_formed_control_never_raises(items):
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0), (BLUE, 7, 1.0, 0.0, 0.0))
    control = RobotControl()
    for robot_id, a, b in items:
        wire = control.robot_commands.add(id=robot_id, kick_speed=a, kick_angle=b, dribbler_speed=a)
        wire.move_command.global_velocity.x = a
        wire.move_command.global_velocity.y = b
        wire.move_command.global_velocity.angular = a
    respond(world, control.SerializeToString())
    world.step(0.1)
    for robot in world.truth().robots:
        assert all(math.isfinite(v) for v in (robot.x, robot.y, robot.theta))


def _replay(seed: int) -> list[tuple[float, ...]]:
    rng = np.random.default_rng(seed)
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0), (BLUE, 1, -1.0, 1.0, 1.0))
    out: list[tuple[float, ...]] = []
    for _ in range(20):
        f, l_, a = (float(v) for v in rng.uniform(-1.5, 1.5, 3))
        respond(world, command(0, local(f, l_, a)) + command(1, global_(l_, f, -a), f32(5, 700.0)))
        world.step(0.05)
        out += [(r.x, r.y, r.theta, r.vx, r.vy, r.omega) for r in world.truth().robots]
    return out


def test_the_same_datagrams_give_bit_identical_worlds():
    assert _replay(7) == _replay(7)
    assert _replay(7) != _replay(8)


VALID = command(0, local(1.0, 0.5, 0.2), f32(3, 3.0) + f32(4, 20.0) + f32(5, 800.0)) + command(
    1, wheels(1, 2, 3, 4)
)


@settings(max_examples=200)
@given(
    st.integers(0, len(VALID)),
    st.lists(st.tuples(st.integers(0, len(VALID) - 1), st.integers(0, 255)), max_size=4),
)
def test_a_truncated_or_corrupted_valid_datagram_never_raises(cut, flips):
    data = bytearray(VALID)
    for index, value in flips:
        data[index] = value
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0), (BLUE, 1, 1.0, 0.0, 0.0))
    counts: Counter[str] = Counter()
    response = respond(world, bytes(data[:cut]), counts=counts)
    assert sum(counts.values()) == len(response.errors)
    world.step(0.05)
    for robot in world.truth().robots:
        assert all(math.isfinite(v) for v in (robot.x, robot.y, robot.theta, robot.vx, robot.vy, robot.omega))

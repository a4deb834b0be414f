"""The SSL simulation protocol schemas (ssl_protocols.md §5): golden bytes from field numbers and wire types."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.proto import missing_fields
from robostack.proto.ssl_simulation_config_pb2 import RobotSpecs
from robostack.proto.ssl_simulation_control_pb2 import SimulatorCommand, SimulatorResponse
from robostack.proto.ssl_simulation_robot_control_pb2 import RobotCommand, RobotControl
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse
from tests.wire import f32, nested, text, uint

floats32 = st.floats(width=32, allow_nan=False)


def test_robot_control_decodes_hand_built_bytes_for_each_move_kind():
    wheel = nested(1, f32(1, 0.5) + f32(2, -0.5) + f32(3, 0.25) + f32(4, -0.25))
    local = nested(2, f32(1, 1.0) + f32(2, 2.0) + f32(3, 3.0))
    glob = nested(3, f32(1, -1.0) + f32(2, -2.0) + f32(3, -3.0))
    rest = f32(3, 4.5) + f32(4, 30.0) + f32(5, 1200.0)
    data = b"".join(
        nested(1, uint(1, i) + nested(2, move) + rest) for i, move in enumerate((wheel, local, glob))
    )
    control = RobotControl.FromString(data)
    first, second, third = control.robot_commands
    assert first.move_command.WhichOneof("command") == "wheel_velocity"
    w = first.move_command.wheel_velocity
    assert (w.front_right, w.back_right, w.back_left, w.front_left) == (0.5, -0.5, 0.25, -0.25)
    v = second.move_command.local_velocity
    assert (second.id, v.forward, v.left, v.angular) == (1, 1.0, 2.0, 3.0)
    g = third.move_command.global_velocity
    assert (third.id, g.x, g.y, g.angular) == (2, -1.0, -2.0, -3.0)
    assert (third.kick_speed, third.kick_angle, third.dribbler_speed) == (4.5, 30.0, 1200.0)
    assert control.IsInitialized()


def test_kick_angle_defaults_to_a_straight_kick_and_id_is_required():
    command = RobotCommand.FromString(f32(3, 2.0))
    assert command.kick_angle == 0.0 and not command.HasField("kick_angle")
    assert missing_fields(command) == ["id"]


def test_feedback_encodes_to_the_documented_bytes():
    response = RobotControlResponse()
    response.errors.add(code="E", message="m")
    response.feedback.add(id=3, dribbler_ball_contact=True)
    assert response.SerializeToString() == nested(1, text(1, "E") + text(2, "m")) + nested(
        2, uint(1, 3) + uint(2, 1)
    )


def test_simulator_command_decodes_teleports_and_speed():
    ball = nested(
        1, f32(1, 1.0) + f32(2, -1.0) + f32(3, 0.25) + f32(4, 2.0) + f32(5, 3.0) + f32(6, 4.0) + uint(8, 1)
    )
    robot = nested(
        2, nested(1, uint(1, 7) + uint(2, 2)) + f32(2, 0.5) + f32(4, 2.5) + f32(7, 1.0) + uint(8, 1)
    )
    command = SimulatorCommand.FromString(nested(1, ball + robot + f32(3, 0.5)) + nested(2, uint(4, 10020)))
    tb, tr = command.control.teleport_ball, command.control.teleport_robot[0]
    assert (tb.x, tb.y, tb.z, tb.vx, tb.vy, tb.vz, tb.roll, tb.by_force) == (
        1.0,
        -1.0,
        0.25,
        2.0,
        3.0,
        4.0,
        True,
        False,
    )
    assert (tr.id.id, tr.id.team, tr.x, tr.orientation, tr.v_angular, tr.present) == (
        7,
        2,
        0.5,
        2.5,
        1.0,
        True,
    )
    assert not tr.HasField("y") and tr.v_x == 0.0
    assert command.control.simulation_speed == 0.5 and command.config.vision_port == 10020


def test_robot_specs_defaults_are_the_upstream_ones():
    specs = RobotSpecs()
    assert (specs.radius, specs.height) == pytest.approx((0.09, 0.15))  # float32
    specs_bytes = (
        nested(1, uint(1, 2) + uint(2, 1))
        + f32(9, 0.08)
        + nested(13, f32(1, 1.0) + f32(2, 2.0) + f32(3, 3.0) + f32(4, 4.0))
    )
    parsed = RobotSpecs.FromString(specs_bytes)
    assert parsed.center_to_dribbler == pytest.approx(0.08) and parsed.wheel_angles.front_left == 4.0


@given(st.lists(st.tuples(st.integers(0, 2**32 - 1), floats32, floats32, floats32), max_size=5))
def test_robot_control_round_trips(items):
    control = RobotControl()
    for robot_id, a, b, c in items:
        command = control.robot_commands.add(id=robot_id, kick_speed=a, dribbler_speed=b)
        command.move_command.local_velocity.forward = a
        command.move_command.local_velocity.left = b
        command.move_command.local_velocity.angular = c
    assert RobotControl.FromString(control.SerializeToString()) == control


@given(st.lists(st.tuples(st.text(max_size=10), st.text(max_size=10)), max_size=4))
def test_simulator_response_round_trips(errors):
    response = SimulatorResponse()
    for code, message in errors:
        response.errors.add(code=code, message=message)
    assert SimulatorResponse.FromString(response.SerializeToString()) == response

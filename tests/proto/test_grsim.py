"""grSim's schemas (ssl_protocols.md §5.4): golden bytes built from field numbers and wire types, both ways."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from robostack.proto import missing_fields
from robostack.proto.grSim_Commands_pb2 import grSim_Robot_Command
from robostack.proto.grSim_Packet_pb2 import grSim_Packet
from robostack.proto.grSim_Robotstatus_pb2 import Robots_Status
from tests.wire import f32, f64, nested, uint

floats32 = st.floats(width=32, allow_nan=False)


def robot_command(robot_id: int, *, x: float = 0.0, z: float = 0.0, forward: float = 0.0, left: float = 0.0,
                  angular: float = 0.0, spinner: bool = False, wheels: tuple[float, ...] = ()) -> bytes:  # fmt: skip
    """grSim_Robot_Command's bytes: id 1, kickspeedx 2, kickspeedz 3, veltangent 4, velnormal 5, velangular 6,
    spinner 7, wheelsspeed 8, wheel1..4 9..12 (floats are fixed32, bools varints)."""
    body = uint(1, robot_id) + f32(2, x) + f32(3, z) + f32(4, forward) + f32(5, left) + f32(6, angular)
    body += uint(7, int(spinner)) + uint(8, int(bool(wheels)))
    return body + b"".join(f32(9 + index, speed) for index, speed in enumerate(wheels))


def commands(*robots: bytes, yellow: bool = False, timestamp: float = 0.0) -> bytes:
    """A grSim_Packet (commands = 1) of grSim_Commands: timestamp 1 (double), isteamyellow 2, robot_commands 3."""
    return nested(
        1, f64(1, timestamp) + uint(2, int(yellow)) + b"".join(nested(3, robot) for robot in robots)
    )


def replace_robot(robot_id: int, x: float, y: float, dir_deg: float, *, yellow: bool = False,
                  turnon: bool | None = None) -> bytes:  # fmt: skip
    """A grSim_Packet (replacement = 2) moving one robot: grSim_RobotReplacement x 1, y 2, dir 3 (doubles), id 4,
    yellowteam 5, turnon 6, in grSim_Replacement.robots (2)."""
    body = f64(1, x) + f64(2, y) + f64(3, dir_deg) + uint(4, robot_id) + uint(5, int(yellow))
    if turnon is not None:
        body += uint(6, int(turnon))
    return nested(2, nested(2, body))


def replace_ball(**fields: float) -> bytes:
    """A grSim_Packet (replacement = 2) with grSim_BallReplacement (ball = 1): x 1, y 2, vx 3, vy 4 (doubles)."""
    numbers = {"x": 1, "y": 2, "vx": 3, "vy": 4}
    return nested(2, nested(1, b"".join(f64(numbers[name], value) for name, value in fields.items())))


def test_a_command_packet_decodes_from_hand_built_bytes_and_encodes_to_them():
    data = commands(robot_command(3, x=2.5, forward=1.0, left=-0.5, angular=0.25, spinner=True), yellow=True,
                    timestamp=12.5)  # fmt: skip
    packet = grSim_Packet.FromString(data)
    assert packet.commands.timestamp == 12.5 and packet.commands.isteamyellow
    (robot,) = packet.commands.robot_commands
    assert (robot.id, robot.kickspeedx, robot.kickspeedz) == (3, 2.5, 0.0)
    assert (robot.veltangent, robot.velnormal, robot.velangular, robot.spinner) == (1.0, -0.5, 0.25, True)
    assert not robot.wheelsspeed and not robot.HasField("wheel1")
    assert packet.IsInitialized() and packet.SerializeToString() == data


def test_wheel_speeds_and_a_replacement_decode_from_hand_built_bytes():
    wheels = grSim_Packet.FromString(commands(robot_command(1, wheels=(1.0, -2.0, 3.0, -4.0))))
    robot = wheels.commands.robot_commands[0]
    assert robot.wheelsspeed and (robot.wheel1, robot.wheel2, robot.wheel3, robot.wheel4) == (
        1.0,
        -2.0,
        3.0,
        -4.0,
    )
    moved = grSim_Packet.FromString(replace_robot(4, 1.5, -0.5, 90.0, yellow=True, turnon=False) +
                                    replace_ball(x=0.25, vy=-1.0))  # fmt: skip
    (replaced,) = moved.replacement.robots
    assert (replaced.x, replaced.y, replaced.dir, replaced.id, replaced.yellowteam) == (
        1.5,
        -0.5,
        90.0,
        4,
        True,
    )
    assert replaced.HasField("turnon") and not replaced.turnon
    ball = moved.replacement.ball
    assert (ball.x, ball.vy) == (0.25, -1.0) and not ball.HasField("y")


def test_required_fields_are_as_grsim_declares_them():
    assert missing_fields(grSim_Robot_Command(id=1)) == [
        "kickspeedx", "kickspeedz", "veltangent", "velnormal", "velangular", "spinner", "wheelsspeed",
    ]  # fmt: skip
    packet = grSim_Packet.FromString(nested(1, b"") + nested(2, nested(2, b"")))
    assert set(missing_fields(packet)) == {
        "commands.timestamp", "commands.isteamyellow",
        "replacement.robots[0].x", "replacement.robots[0].y", "replacement.robots[0].dir",
        "replacement.robots[0].id", "replacement.robots[0].yellowteam",
    }  # fmt: skip


def test_robot_status_encodes_to_the_documented_bytes():
    status = Robots_Status()
    status.robots_status.add(robot_id=2, infrared=True, flat_kick=False, chip_kick=True)
    assert status.SerializeToString() == nested(1, uint(1, 2) + uint(2, 1) + uint(3, 0) + uint(4, 1))


@given(st.integers(0, 2**32 - 1), floats32, floats32, floats32, st.booleans(), st.lists(floats32, max_size=4))
def test_robot_commands_round_trip_through_the_wire(robot_id, forward, left, angular, spinner, wheels):
    data = robot_command(
        robot_id, forward=forward, left=left, angular=angular, spinner=spinner, wheels=tuple(wheels)
    )
    decoded = grSim_Robot_Command.FromString(data)
    assert (decoded.veltangent, decoded.velnormal, decoded.velangular) == (forward, left, angular)
    assert decoded.wheelsspeed == bool(wheels) and decoded.SerializeToString() == data

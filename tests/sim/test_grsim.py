"""grSim's commands and replacement applied to the world (``sim.grsim``): motion, wheels, kicks, the spinner,
what is refused or clamped and counted, and the robot status grSim sends."""

from __future__ import annotations

import math
from collections import Counter

import pytest

from robostack.proto.grSim_Robotstatus_pb2 import Robots_Status
from robostack.proto.ssl_vision_wrapper_pb2 import SSL_WrapperPacket
from robostack.vision.codec import FieldLines
from sim import SimWorld
from sim.admission import CONTROL
from sim.grsim import RobotStatusWatch, apply_grsim_packet
from sim.runner import MATCHES, MatchOptions, SimulatedField
from tests.proto.test_grsim import commands, replace_ball, replace_robot, robot_command
from tests.sim.test_simproto import BLUE, YELLOW, world_with
from tests.wire import f32, nested

GRSIM_ALPHAS = (60.0, 135.0, 225.0, 300.0)  # grSim's default wheel1..4 angles, degrees


def at_bar(world: SimWorld) -> float:
    """How far ahead of a robot's centre the ball touches its dribbler bar."""
    return world.config.robot.front_distance + world.geometry.ball_radius


def apply(world: SimWorld, datagram: bytes, **kwargs) -> tuple[list[str], Counter[str]]:
    counts: Counter[str] = Counter()
    errors = apply_grsim_packet(world, datagram, counts=counts, **kwargs)
    return [error.code for error in errors], counts


def run(world: SimWorld, seconds: float) -> None:
    world.step(round(seconds * world.physics_hz) / world.physics_hz)


def grsim_wheels(forward: float, left: float, angular: float, radius: float = 0.0325, distance: float = 0.08):
    """The wheel speeds (rad/s) a grSim client sends for this motion: grSim's robot.cpp formula."""
    return tuple(
        (distance * angular - forward * math.sin(math.radians(a)) + left * math.cos(math.radians(a))) / radius
        for a in GRSIM_ALPHAS
    )


def test_a_command_drives_the_robot_in_its_own_frame_and_replaces_the_last_one():
    world = world_with((BLUE, 1, 0.0, 0.0, math.pi / 2))  # facing +y
    assert apply(world, commands(robot_command(1, forward=1.0)))[0] == []
    run(world, 1.0)
    robot = world.truth().robot(BLUE, 1)
    assert robot is not None and robot.vy == pytest.approx(1.0, abs=0.02) and abs(robot.vx) < 0.02
    apply(world, commands(robot_command(1, left=0.5, angular=1.0)))  # unset forward is 0, as in grSim
    command = world.last_command(BLUE, 1)
    assert (command.vx, command.vy, command.omega, command.dribbler) == (0.0, 0.5, 1.0, 0.0)


def test_wheel_speeds_from_grsims_formula_give_the_motion_they_were_computed_for():
    world = world_with((YELLOW, 2, 0.0, 0.0, 0.0))
    wheels = grsim_wheels(1.0, -0.5, 2.0)
    assert apply(world, commands(robot_command(2, wheels=wheels), yellow=True))[0] == []
    command = world.last_command(YELLOW, 2)
    assert (command.vx, command.vy, command.omega) == pytest.approx((1.0, -0.5, 2.0), abs=1e-5)


def test_a_flat_kick_and_a_chip_fire_and_the_spinner_turns_the_dribbler_on():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0), (BLUE, 1, 0.0, 1.0, 0.0))
    world.set_ball(at_bar(world), 0.0)
    apply(world, commands(robot_command(0, x=3.0), robot_command(1, spinner=True)))
    run(world, 0.1)
    ball = world.truth().ball
    assert ball is not None and ball.vx == pytest.approx(3.0, abs=0.3)
    assert world.last_command(BLUE, 1).dribbler == 1.0
    world.set_ball(1.0, 0.0)
    world.set_robot(BLUE, 0, 1.0 - at_bar(world), 0.0, 0.0)
    apply(world, commands(robot_command(0, x=2.0, z=2.0)))  # 45°: the world's own chip elevation
    run(world, world.config.kicker.recharge_time)
    kick = world.last_kick(BLUE, 0)
    assert kick is not None and kick.chip and kick.speed == pytest.approx(math.hypot(2.0, 2.0), rel=0.01)


def test_speeds_past_the_robot_model_are_applied_at_its_limits_and_counted():
    world = world_with((BLUE, 1, 0.0, 0.0, 0.0))
    motor = world.config.motor
    codes, counts = apply(world, commands(robot_command(1, forward=30.0, left=40.0, angular=-1e6, x=100.0)))
    assert codes == ["CLAMPED"] * 3 and counts == Counter(CLAMPED=3)
    command = world.last_command(BLUE, 1)
    assert math.hypot(command.vx, command.vy) == pytest.approx(motor.max_speed)
    assert command.vx / command.vy == pytest.approx(0.75) and command.omega == -motor.max_angular_speed
    assert command.kick_speed == world.config.kicker.max_speed


@pytest.mark.parametrize(
    ("datagram", "code"),
    [
        (commands(robot_command(1, forward=math.nan)), "NOT_FINITE"),
        (commands(robot_command(1, wheels=(1.0, math.inf, 0.0, 0.0))), "NOT_FINITE"),
        (commands(robot_command(1, z=-math.inf)), "NOT_FINITE"),
        (commands(robot_command(1, z=2.0)), "BAD_KICK_ANGLE"),  # straight up
        (commands(robot_command(1, wheels=(1.0, 2.0))), "MISSING_FIELD"),
        (commands(robot_command(7)), "UNKNOWN_ROBOT"),
        (commands(robot_command(1), yellow=True), "UNKNOWN_ROBOT"),
        (commands(robot_command(1), robot_command(1, forward=2.0)), "DUPLICATE_ROBOT"),
        (nested(1, nested(3, robot_command(1))), "MISSING_FIELD"),  # no timestamp, no team
        (commands(robot_command(1)[:-2]), "MISSING_FIELD"),  # wheelsspeed cut off
        (b"\xff\xff\xff", "DECODE_FAILED"),
        (f32(7, 1.0), "DECODE_FAILED"),  # parses, but holds neither part: another message
        (replace_robot(1, math.nan, 0.0, 0.0), "NOT_FINITE"),
        (replace_robot(1, 50.0, 0.0, 0.0), "BAD_TELEPORT"),
        (replace_robot(16, 0.0, 0.0, 0.0), "UNKNOWN_ROBOT"),
        (replace_ball(x=math.inf), "NOT_FINITE"),
    ],
)
def test_bad_input_is_refused_counted_and_changes_nothing(datagram, code):
    world = world_with((BLUE, 1, 0.5, 0.5, 0.0))
    world.set_ball(-1.0, 0.0)
    before = (world.last_command(BLUE, 1), world.truth())
    codes, counts = apply(world, datagram)
    assert codes == [code] and counts == Counter({code: 1})
    assert world.truth() == before[1]
    if code != "DUPLICATE_ROBOT":
        assert world.last_command(BLUE, 1) == before[0]


def test_replacement_places_robots_by_degrees_takes_them_off_and_puts_them_back():
    world = world_with((YELLOW, 3, 0.0, 0.0, 0.0))
    apply(world, commands(robot_command(3, forward=1.0), yellow=True))
    assert apply(world, replace_robot(3, 1.0, -0.5, 90.0, yellow=True))[0] == []
    robot = world.truth().robot(YELLOW, 3)
    assert robot is not None and (robot.x, robot.y, robot.theta) == pytest.approx((1.0, -0.5, math.pi / 2))
    run(world, 0.2)
    robot = world.truth().robot(YELLOW, 3)
    assert robot is not None and robot.x == pytest.approx(1.0, abs=1e-3)  # at rest: its command forgotten
    apply(world, replace_robot(3, 0.0, 0.0, 0.0, yellow=True, turnon=False))
    assert world.truth().robot(YELLOW, 3) is None
    apply(world, replace_robot(3, -1.0, 1.0, -180.0, yellow=True, turnon=True))
    robot = world.truth().robot(YELLOW, 3)
    assert robot is not None and abs(robot.theta) == pytest.approx(math.pi)


def test_a_ball_replacement_keeps_what_it_leaves_unset():
    world = world_with()
    world.set_ball(1.0, 2.0, vx=0.5)
    apply(world, replace_ball(y=-1.0, vy=0.25))
    ball = world.truth().ball
    assert ball is not None and (ball.x, ball.y, ball.vx, ball.vy) == pytest.approx((1.0, -1.0, 0.5, 0.25))


def test_a_sender_not_admitted_changes_nothing_and_is_counted():
    world = world_with((BLUE, 1, 0.0, 0.0, 0.0))
    packet = commands(robot_command(1, forward=1.0)) + replace_ball(x=1.0)
    codes, _ = apply(world, packet, admit=lambda kind: kind == "yellow")
    assert codes == ["NOT_ADMITTED", "NOT_ADMITTED"] and world.last_command(BLUE, 1).vx == 0.0
    codes, _ = apply(world, packet, admit=lambda kind: kind in ("blue", CONTROL))
    assert codes == [] and world.last_command(BLUE, 1).vx == 1.0


def test_robot_status_reports_the_ball_at_the_bar_and_a_kick_once_each_as_they_change():
    world = world_with((BLUE, 0, 0.0, 0.0, 0.0), (YELLOW, 0, 0.0, 2.0, 0.0))
    watch = RobotStatusWatch()
    assert watch.changes(world) == {}
    world.set_ball(at_bar(world), 0.0)
    first = watch.changes(world)
    assert list(first) == [BLUE]
    (status,) = Robots_Status.FromString(first[BLUE]).robots_status
    assert (status.robot_id, status.infrared, status.flat_kick, status.chip_kick) == (0, True, False, False)
    assert watch.changes(world) == {}  # nothing new
    apply(world, commands(robot_command(0, x=4.0)))
    run(world, 0.05)
    (kicked,) = Robots_Status.FromString(watch.changes(world)[BLUE]).robots_status
    assert kicked.flat_kick and not kicked.infrared
    run(world, 0.01)
    (after,) = Robots_Status.FromString(watch.changes(world)[BLUE]).robots_status
    assert not (after.flat_kick or after.infrared)


@pytest.mark.parametrize(("lines", "y"), [(FieldLines.GRSIM, 1000.0), (FieldLines.SSL_VISION, -1000.0)])
def test_the_simulated_field_names_the_side_lines_in_the_convention_asked_for(lines, y):
    """``sim serve --field-lines``: the geometry packet the cameras send (Division B: defense area 2 m wide)."""
    field = SimulatedField(MatchOptions(MATCHES["2v2"], camera="ideal", field_lines=lines))
    try:
        packets = [
            SSL_WrapperPacket.FromString(datagram) for _ in range(20) for datagram in field.advance()[0]
        ]
    finally:
        field.close()
    geometry = next(packet.geometry for packet in packets if packet.HasField("geometry"))
    side = next(line for line in geometry.field.field_lines if line.name == "LeftFieldLeftPenaltyStretch")
    assert side.p1.y == side.p2.y == y


def test_the_latest_command_per_robot_wins_whichever_protocol_sent_it():
    """grSim commands and the SSL simulation protocol (and the radio's firmware) all end in ``SimWorld.command``."""
    from sim.simproto import apply_robot_control
    from tests.sim.test_simproto import command, local

    world = world_with((BLUE, 1, 0.0, 0.0, 0.0))
    apply_robot_control(world, BLUE, command(1, local(0.5, 0.0, 0.0)))
    apply(world, commands(robot_command(1, left=0.25)))
    assert (world.last_command(BLUE, 1).vx, world.last_command(BLUE, 1).vy) == (0.0, 0.25)
    apply_robot_control(world, BLUE, command(1, local(0.75, 0.0, 0.0)))
    assert world.last_command(BLUE, 1).vx == 0.75

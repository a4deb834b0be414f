"""The SSL simulation protocol's robot control: one 11-robot ``RobotControl`` datagram applied to the world.

Subject: ``sim.simproto.apply_robot_control``, i.e. decoding, the required-field and finiteness checks, the
frame conversion and the serialized ``RobotControlResponse`` with each robot's ball contact. Reference: the same
11 robot-frame commands handed to ``SimWorld.command`` directly, as the in-process firmware model does. Both
then take one physics step (2 ms), which drains the command queues; the ratio is what the protocol costs on top.
"""

from __future__ import annotations

from robostack.model import Command
from robostack.model.world import FieldGeometry, TeamColor
from robostack.proto.ssl_simulation_robot_control_pb2 import RobotControl
from sim import SimWorld
from sim.simproto import apply_robot_control
from tools.benchmarks.harness import Comparison

ROBOTS = 11


def _world() -> SimWorld:
    world = SimWorld(FieldGeometry.division_a())
    for i in range(ROBOTS):
        world.add_robot(TeamColor.BLUE, i, -4.0 + 0.8 * i, 1.0, 0.3 * i)
    return world


def _datagram() -> bytes:
    control = RobotControl()
    for i in range(ROBOTS):
        command = control.robot_commands.add(id=i, dribbler_speed=500.0 if i == 9 else 0.0)
        forward, left, angular = 1.5 - 0.25 * i, -0.8 + 0.13 * i, 3.0 - 0.5 * i
        if i % 2:  # half in the field frame, half in the robot frame
            glob = command.move_command.global_velocity
            glob.x, glob.y, glob.angular = forward, left, angular
        else:
            local = command.move_command.local_velocity
            local.forward, local.left, local.angular = forward, left, angular
    return control.SerializeToString()


def comparisons() -> list[Comparison]:
    protocol_world, direct_world = _world(), _world()
    datagram = _datagram()
    commands = [Command(i, vx=1.5 - 0.25 * i, vy=-0.8 + 0.13 * i, omega=3.0 - 0.5 * i) for i in range(ROBOTS)]
    step = 1.0 / protocol_world.physics_hz

    def by_protocol() -> None:
        apply_robot_control(protocol_world, TeamColor.BLUE, datagram)
        protocol_world.step(step)

    def direct() -> None:
        for command in commands:
            direct_world.command(TeamColor.BLUE, command)
        direct_world.step(step)

    return [
        Comparison(
            f"simulation protocol, {ROBOTS} robots",
            "apply_robot_control + 1 physics step",
            by_protocol,
            "SimWorld.command x 11 + 1 physics step",
            direct,
            unit="datagram",
        )
    ]

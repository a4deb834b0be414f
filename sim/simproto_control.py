"""Simulator control of the SSL simulation protocol (port 10300) applied to a ``SimWorld``: teleports, the speed.

Pure like ``sim.simproto`` (no socket, no clock). Unset fields mean "unchanged"; what the world cannot honour
exactly is refused with a ``SimulatorError`` and changes nothing (``docs/decisions.md``, "Simulation protocol").
"""

from __future__ import annotations

import math
from collections import Counter
from typing import NamedTuple

from robostack.model.rules import MAX_ROBOT_ID
from robostack.model.world import TeamColor
from robostack.proto import missing_fields
from robostack.proto.ssl_simulation_control_pb2 import (
    SimulatorCommand,
    SimulatorResponse,
    TeleportBall,
    TeleportRobot,
)
from robostack.proto.ssl_simulation_error_pb2 import SimulatorError
from sim.simproto_errors import ErrorCode, Refused, decode, finite, refuse
from sim.truth import BallTruth
from sim.world import SimWorld

MAX_TELEPORTS = 32
"""Robot teleports one ``SimulatorControl`` may ask for (two full teams); more are refused with ``TOO_MANY``."""


class ControlOutcome(NamedTuple):
    """What a ``SimulatorCommand`` did: the serialized ``SimulatorResponse``, and the simulation speed asked for
    (a factor of real time, 0 = paused; ``None``: unchanged) for the server loop to run at."""

    response: bytes
    simulation_speed: float | None


def apply_simulator_command(
    world: SimWorld, datagram: bytes, *, counts: Counter[str] | None = None
) -> ControlOutcome:
    """Apply one ``SimulatorCommand`` datagram (port 10300): teleports now, the speed for the caller.

    ``SimulatorConfig`` is refused as a whole (``UNSUPPORTED_CONFIG``): the world's geometry and robot specs are
    fixed when it is built, and a config half applied would be worse than none.
    """
    errors: list[SimulatorError] = []
    command = decode(SimulatorCommand(), datagram, errors, counts)
    speed: float | None = None
    control = command.control
    if control.HasField("teleport_ball"):
        try:
            _teleport_ball(world, control.teleport_ball)
        except Refused as refused:
            refuse(errors, counts, refused.code, f"teleport_ball: {refused.message}")
    teleports = control.teleport_robot
    if len(teleports) > MAX_TELEPORTS:
        refuse(
            errors, counts, ErrorCode.TOO_MANY, f"{len(teleports)} teleport_robot, at most {MAX_TELEPORTS}"
        )
    for teleport in teleports[:MAX_TELEPORTS]:
        try:
            _teleport_robot(world, teleport)
        except Refused as refused:
            refuse(errors, counts, refused.code, f"teleport_robot: {refused.message}")
    if control.HasField("simulation_speed"):
        factor = control.simulation_speed
        if math.isfinite(factor) and factor >= 0.0:
            speed = factor
        else:
            refuse(errors, counts, ErrorCode.BAD_SIMULATION_SPEED, f"simulation_speed {factor} is not >= 0")
    if command.HasField("config"):
        names = ", ".join(descriptor.name for descriptor, _ in command.config.ListFields()) or "empty"
        refuse(errors, counts, ErrorCode.UNSUPPORTED_CONFIG, f"SimulatorConfig ({names}) is not supported")
    return ControlOutcome(SimulatorResponse(errors=errors).SerializeToString(), speed)


def inside_walls(world: SimWorld, x: float, y: float) -> None:
    """Refuse (``BAD_TELEPORT``) a place outside the field's walls: the walls keep everything in the sim."""
    g = world.geometry
    if abs(x) > g.length / 2 + g.boundary_width_goal_line or abs(y) > g.width / 2 + g.boundary_width:
        raise Refused(ErrorCode.BAD_TELEPORT, f"({x}, {y}) is outside the field's walls")


def _teleport_ball(world: SimWorld, wire: TeleportBall) -> None:
    """Unset fields keep the ball's current value; ``roll`` is honoured trivially (the ball has no spin)."""
    if wire.by_force:
        raise Refused(ErrorCode.UNSUPPORTED_BY_FORCE, "moving the ball by force is not supported")
    if wire.teleport_safely:
        raise Refused(ErrorCode.UNSUPPORTED_TELEPORT_SAFELY, "teleport_safely is not supported")
    ball = world.truth().ball
    now = ball or BallTruth(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    names = ("x", "y", "z", "vx", "vy", "vz")
    x, y, z, vx, vy, vz = (
        getattr(wire, name) if wire.HasField(name) else getattr(now, name) for name in names
    )
    finite("the ball's state", x, y, z, vx, vy, vz)
    inside_walls(world, x, y)
    if z < 0.0:
        raise Refused(ErrorCode.BAD_TELEPORT, f"z {z} is below the carpet")
    world.set_ball(x, y, z, vx=vx, vy=vy, vz=vz)


def _teleport_robot(world: SimWorld, wire: TeleportRobot) -> None:
    """``present`` adds or removes; otherwise unset pose fields keep the robot's, unset velocities are 0."""
    if missing_fields(wire):
        raise Refused(ErrorCode.MISSING_FIELD, f"missing {', '.join(missing_fields(wire))}")
    if wire.by_force:
        raise Refused(ErrorCode.UNSUPPORTED_BY_FORCE, "moving a robot by force is not supported")
    team = int(wire.id.team)
    if team not in (TeamColor.YELLOW, TeamColor.BLUE) or not 0 <= wire.id.id <= MAX_ROBOT_ID:
        raise Refused(ErrorCode.BAD_TELEPORT, f"robots are YELLOW or BLUE with ids 0..{MAX_ROBOT_ID}")
    color, robot_id = TeamColor(team), int(wire.id.id)
    now = world.truth().robot(color, robot_id)
    if wire.HasField("present") and not wire.present:
        if now is not None:
            world.remove_robot(color, robot_id)
        return
    if now is None and not wire.present:
        raise Refused(ErrorCode.UNKNOWN_ROBOT, f"no robot {color.name} {robot_id} (set present to add one)")
    if now is None and not (wire.HasField("x") and wire.HasField("y")):
        raise Refused(ErrorCode.MISSING_FIELD, f"adding {color.name} {robot_id} needs x and y")
    x = wire.x if wire.HasField("x") or now is None else now.x
    y = wire.y if wire.HasField("y") or now is None else now.y
    theta = wire.orientation if wire.HasField("orientation") or now is None else now.theta
    finite("the robot's state", x, y, theta, wire.v_x, wire.v_y, wire.v_angular)
    inside_walls(world, x, y)
    if now is None:
        world.add_robot(color, robot_id, x, y, theta)
    world.set_robot(color, robot_id, x, y, theta, vx=wire.v_x, vy=wire.v_y, omega=wire.v_angular)

"""The SSL simulation protocol on the simulated field: robot control (ports 10301/10302) applied to a ``SimWorld``.

Pure functions, no sockets and no clock (``sim.simproto_server`` owns those), so every datagram a client could
send is a unit test. Other teams' software drives our robots with ``RobotControl``; the answer is a
``RobotControlResponse`` with one ``RobotFeedback`` per robot commanded and a ``SimulatorError`` for everything
refused. Bad input never raises: a datagram that does not decode, a command with a required field missing, a
non-finite number, an unknown or repeated robot id, are each refused with an error code (``ErrorCode``), counted
in ``counts`` when given, and the rest of the datagram is still applied.

Protocol → world (``docs/decisions.md``, "Simulation protocol"):

- **Motion.** ``local_velocity`` is the robot-frame command as is; ``global_velocity`` is turned into the robot
  frame with the robot's heading *now* (``world.truth()``); ``wheel_velocity`` is turned into the body velocity
  by ``sim.wheels.WheelGeometry``. The world's drive then applies latency, limits and traction.
- **Unset means unchanged** for the motion and the dribbler: they build on ``world.last_command``. The kick is
  a request of this command only (unset or 0 → no kick), else a kicker left armed would fire at every later ball.
- **Kick.** ``kick_angle`` 0 is a flat kick at ``kick_speed``; an angle in (0°, 90°) is a chip. The world's
  kicker chips at its one fixed elevation, so the speed is scaled to land where the commanded chip would:
  ``v·√(sin 2θ / sin 2φ)``. The world caps the speed at its kicker limit.
- **Dribbler.** ``dribbler_speed`` rpm / ``ControlLimits.dribbler_full_rpm``, clamped to the world's 0..1
  (negative, i.e. reverse, is off).
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import NamedTuple

from google.protobuf.message import DecodeError

from robostack.errors import ConfigError
from robostack.proto import missing_fields
from robostack.proto.ssl_simulation_control_pb2 import (
    SimulatorCommand,
    SimulatorResponse,
    TeleportBall,
    TeleportRobot,
)
from robostack.proto.ssl_simulation_error_pb2 import SimulatorError
from robostack.proto.ssl_simulation_robot_control_pb2 import RobotCommand as WireCommand
from robostack.proto.ssl_simulation_robot_control_pb2 import RobotControl
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse
from robostack.vision.detections import TeamColor
from sim.motor import KickKind, RobotCommand
from sim.truth import BallTruth
from sim.wheels import WheelGeometry
from sim.world import MAX_ROBOT_ID, SimWorld


class ErrorCode(StrEnum):
    """The ``SimulatorError.code`` strings this simulator sends (and counts by)."""

    DECODE_FAILED = "DECODE_FAILED"
    MISSING_FIELD = "MISSING_FIELD"
    NOT_FINITE = "NOT_FINITE"
    UNKNOWN_ROBOT = "UNKNOWN_ROBOT"
    DUPLICATE_ROBOT = "DUPLICATE_ROBOT"
    TOO_MANY = "TOO_MANY"
    BAD_KICK_ANGLE = "BAD_KICK_ANGLE"
    BAD_TELEPORT = "BAD_TELEPORT"
    BAD_SIMULATION_SPEED = "BAD_SIMULATION_SPEED"
    UNSUPPORTED_BY_FORCE = "UNSUPPORTED_BY_FORCE"
    UNSUPPORTED_TELEPORT_SAFELY = "UNSUPPORTED_TELEPORT_SAFELY"
    UNSUPPORTED_CONFIG = "UNSUPPORTED_CONFIG"


@dataclass(frozen=True, slots=True)
class ControlLimits:
    """How protocol commands map onto the world, and how much one datagram may ask.

    ``max_commands`` bounds the work (and the reply size: a UDP reply must stay under 64 KiB) that one datagram
    can cause; two full teams of 16 fit. Commands past it are refused with one ``TOO_MANY`` error.
    """

    wheels: WheelGeometry = field(default_factory=WheelGeometry)
    dribbler_full_rpm: float = 1000.0
    max_commands: int = 32

    def __post_init__(self) -> None:
        rpm = self.dribbler_full_rpm
        if not (isinstance(rpm, int | float) and math.isfinite(rpm) and rpm > 0):
            raise ConfigError("ControlLimits", "dribbler_full_rpm", "a finite number > 0 (rpm)", rpm)
        if not isinstance(self.max_commands, int) or self.max_commands < 1:
            raise ConfigError("ControlLimits", "max_commands", "an integer >= 1", self.max_commands)


DEFAULT_LIMITS = ControlLimits()


class Refused(Exception):  # noqa: N818  -- control flow inside this module, never escapes it
    """One part of a datagram cannot be applied: becomes a ``SimulatorError``."""

    def __init__(self, code: ErrorCode, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message


def refuse(errors: list[SimulatorError], counts: Counter[str] | None, code: ErrorCode, message: str) -> None:
    """Report and count one refused part."""
    errors.append(SimulatorError(code=code.value, message=message))
    if counts is not None:
        counts[code.value] += 1


def finite(what: str, *values: float) -> None:
    if not all(math.isfinite(value) for value in values):
        raise Refused(ErrorCode.NOT_FINITE, f"{what}: every value must be finite, got {values!r}")


def apply_robot_control(
    world: SimWorld,
    color: TeamColor,
    datagram: bytes,
    *,
    limits: ControlLimits = DEFAULT_LIMITS,
    counts: Counter[str] | None = None,
) -> bytes:
    """Apply one ``RobotControl`` datagram for team ``color``; returns the serialized ``RobotControlResponse``."""
    response = RobotControlResponse()
    errors: list[SimulatorError] = []
    control = RobotControl()
    try:
        control.ParseFromString(datagram)
    except DecodeError as error:
        refuse(errors, counts, ErrorCode.DECODE_FAILED, f"not a RobotControl: {error}")
        control.Clear()
    present = {robot_id for key_color, robot_id in world.robot_keys if key_color == color}
    headings = {robot.id: robot.theta for robot in world.truth().robots if robot.color == color}
    seen: set[int] = set()
    commands = control.robot_commands
    if len(commands) > limits.max_commands:
        refuse(errors, counts, ErrorCode.TOO_MANY, f"{len(commands)} commands, at most {limits.max_commands}")
    for wire in commands[: limits.max_commands]:
        try:
            robot_id = _robot_id(wire, present, seen)
        except Refused as refused:
            refuse(errors, counts, refused.code, refused.message)
            continue
        seen.add(robot_id)
        try:
            command = _command(wire, world.last_command(color, robot_id), headings[robot_id], world, limits)
            world.command(color, robot_id, command)
        except Refused as refused:
            refuse(errors, counts, refused.code, f"robot {robot_id}: {refused.message}")
        response.feedback.add(id=robot_id, dribbler_ball_contact=world.ball_at_bar(color, robot_id))
    response.errors.extend(errors)
    return response.SerializeToString()


def _robot_id(wire: WireCommand, present: set[int], seen: set[int]) -> int:
    if not wire.HasField("id"):
        raise Refused(ErrorCode.MISSING_FIELD, "a RobotCommand without its id")
    if wire.id not in present:
        raise Refused(ErrorCode.UNKNOWN_ROBOT, f"no robot {wire.id} of this team on the field")
    if wire.id in seen:
        raise Refused(ErrorCode.DUPLICATE_ROBOT, f"robot {wire.id} commanded twice, the first one counts")
    return int(wire.id)


def _command(
    wire: WireCommand, last: RobotCommand, heading: float, world: SimWorld, limits: ControlLimits
) -> RobotCommand:
    """The world command for one protocol command, built on the robot's last one (unset = unchanged)."""
    missing = missing_fields(wire)
    if missing:
        raise Refused(ErrorCode.MISSING_FIELD, f"missing {', '.join(missing)}")
    vx, vy, omega = _motion(wire, last, heading, limits.wheels)
    dribbler = last.dribbler
    if wire.HasField("dribbler_speed"):
        finite("dribbler_speed", wire.dribbler_speed)
        dribbler = min(1.0, max(0.0, wire.dribbler_speed / limits.dribbler_full_rpm))
    kick, kick_speed = _kick(wire, world.config.kicker.chip_angle)
    return replace(last, vx=vx, vy=vy, omega=omega, kick=kick, kick_speed=kick_speed, dribbler=dribbler)


def _motion(
    wire: WireCommand, last: RobotCommand, heading: float, wheels: WheelGeometry
) -> tuple[float, float, float]:
    move = wire.move_command
    which = move.WhichOneof("command") if wire.HasField("move_command") else None
    if which == "local_velocity":
        local = move.local_velocity
        finite("local_velocity", local.forward, local.left, local.angular)
        return local.forward, local.left, local.angular
    if which == "global_velocity":
        glob = move.global_velocity
        finite("global_velocity", glob.x, glob.y, glob.angular)
        c, s = math.cos(heading), math.sin(heading)
        return c * glob.x + s * glob.y, -s * glob.x + c * glob.y, glob.angular
    if which == "wheel_velocity":
        w = move.wheel_velocity
        speeds = (w.front_right, w.back_right, w.back_left, w.front_left)
        finite("wheel_velocity", *speeds)
        return wheels.to_body(speeds)
    return last.vx, last.vy, last.omega


def _kick(wire: WireCommand, chip_angle: float) -> tuple[KickKind, float]:
    speed, angle = wire.kick_speed, wire.kick_angle  # unset: 0 and 0 (the schema's defaults)
    finite("kick_speed, kick_angle", speed, angle)
    if speed <= 0.0:
        return KickKind.NONE, 0.0
    if angle == 0.0:
        return KickKind.FLAT, speed
    if not 0.0 < angle < 90.0:
        raise Refused(ErrorCode.BAD_KICK_ANGLE, f"kick_angle {angle}° is not in [0°, 90°)")
    carry = math.sin(2.0 * math.radians(angle)) / math.sin(2.0 * chip_angle)
    return KickKind.CHIP, speed * math.sqrt(carry)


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
    command = SimulatorCommand()
    try:
        command.ParseFromString(datagram)
    except DecodeError as error:
        refuse(errors, counts, ErrorCode.DECODE_FAILED, f"not a SimulatorCommand: {error}")
        command.Clear()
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


def _inside(world: SimWorld, x: float, y: float) -> None:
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
    _inside(world, x, y)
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
    _inside(world, x, y)
    if now is None:
        world.add_robot(color, robot_id, x, y, theta)
    world.set_robot(color, robot_id, x, y, theta, vx=wire.v_x, vy=wire.v_y, omega=wire.v_angular)

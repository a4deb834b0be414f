"""The SSL simulation protocol on the simulated field: robot control (ports 10301/10302) applied to a ``SimWorld``.

Simulator control (port 10300) is ``sim.simproto_control``, re-exported here, so callers import one module.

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

from robostack.config import check, setting
from robostack.model import Command, KickKind, field_velocity_to_robot
from robostack.model.world import TeamColor
from robostack.proto import missing_fields
from robostack.proto.ssl_simulation_error_pb2 import SimulatorError
from robostack.proto.ssl_simulation_robot_control_pb2 import RobotCommand as WireCommand
from robostack.proto.ssl_simulation_robot_control_pb2 import RobotControl
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse
from sim.simproto_control import ControlOutcome, apply_simulator_command
from sim.simproto_errors import ErrorCode, Refused, decode, finite, refuse
from sim.wheels import WheelGeometry
from sim.world import SimWorld

__all__ = [
    "DEFAULT_LIMITS",
    "ControlLimits",
    "ControlOutcome",
    "ErrorCode",
    "apply_robot_control",
    "apply_simulator_command",
    "world_kick",
]


@dataclass(frozen=True, slots=True)
class ControlLimits:
    """How protocol commands map onto the world, and how much one datagram may ask.

    ``max_commands`` bounds the work (and the reply size: a UDP reply must stay under 64 KiB) that one datagram
    can cause; two full teams of 16 fit. Commands past it are refused with one ``TOO_MANY`` error.
    """

    wheels: WheelGeometry = field(default_factory=WheelGeometry)
    dribbler_full_rpm: float = setting(1000.0, above=0.0)
    max_commands: int = setting(32, minimum=1)

    def __post_init__(self) -> None:
        check(self)


DEFAULT_LIMITS = ControlLimits()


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
    control = decode(RobotControl(), datagram, errors, counts)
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
            world.command(color, command)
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
    wire: WireCommand, last: Command, heading: float, world: SimWorld, limits: ControlLimits
) -> Command:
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
    wire: WireCommand, last: Command, heading: float, wheels: WheelGeometry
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
        return (*field_velocity_to_robot(glob.x, glob.y, heading), glob.angular)
    if which == "wheel_velocity":
        w = move.wheel_velocity
        speeds = (w.front_right, w.back_right, w.back_left, w.front_left)
        finite("wheel_velocity", *speeds)
        return wheels.to_body(speeds)
    return last.vx, last.vy, last.omega


def _kick(wire: WireCommand, chip_angle: float) -> tuple[KickKind, float]:
    speed, angle = wire.kick_speed, wire.kick_angle  # unset: 0 and 0 (the schema's defaults)
    finite("kick_speed, kick_angle", speed, angle)
    return world_kick(speed, angle, chip_angle)


def world_kick(speed: float, angle: float, chip_angle: float) -> tuple[KickKind, float]:
    """A kick at ``speed`` m/s (3-D) and elevation ``angle``° as the world's kicker fires it, whose chip has the one
    elevation ``chip_angle`` rad (see the module docstring); grSim's kicks (``sim.grsim``) come here too."""
    if speed <= 0.0:
        return KickKind.NONE, 0.0
    if angle == 0.0:
        return KickKind.FLAT, speed
    if not 0.0 < angle < 90.0:
        raise Refused(ErrorCode.BAD_KICK_ANGLE, f"kick_angle {angle}° is not in [0°, 90°)")
    carry = math.sin(2.0 * math.radians(angle)) / math.sin(2.0 * chip_angle)
    return KickKind.CHIP, speed * math.sqrt(carry)

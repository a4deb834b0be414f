"""grSim's command protocol on the simulated field: ``grSim_Packet`` (port 20011) applied to a ``SimWorld``, and the
``Robots_Status`` grSim sends to each team's status port.

Pure like ``sim.simproto`` (no socket, no clock; ``sim.grsim_server`` owns those), so every datagram a client could
send is a unit test. grSim answers nothing on its command port; what is refused here is counted by the
``ErrorCode`` of the SSL simulation protocol (the same kinds in the same input summary) and kept as a
``SimulatorError`` record for the server's log. Bad input never raises, and the rest of the datagram still applies.

grSim → world (``docs/decisions.md``, "grSim commands, tournament mode and field lines"):

- **Every command replaces the robot's last one**, as in grSim: unset velocities are 0, the spinner is off unless
  set, a kick is a request of this command only. ``veltangent`` is forward, ``velnormal`` left (robot frame, m/s),
  ``velangular`` rad/s CCW.
- **Wheels** (``wheelsspeed`` true): ``wheel1..4`` are wheel speeds in rad/s through grSim's formula
  ``wᵢ·r = R·ω − sin αᵢ·forward + cos αᵢ·left`` with αᵢ = 60°, 135°, 225°, 300°; that is our robot model's wheel
  geometry (``sim.wheels``: clockwise angles 300°, 225°, 135°, 60°, so grSim's wheel1 is our front-left wheel),
  read back to a body velocity by least squares, wheel radius ``GrsimLimits.wheel_radius``.
- **Limits.** Speeds past the robot model's (``MotorConfig.max_speed``, ``max_angular_speed``, the kicker's
  ``max_speed``) are applied at the limit, as grSim's own robot clamps them, and counted ``CLAMPED``; non-finite
  numbers are refused (``NOT_FINITE``), so are unknown and repeated robots.
- **Kicks.** ``kickspeedx`` alone is a flat kick; with ``kickspeedz`` it is a chip of 3-D speed √(x² + z²) at the
  elevation atan2(z, x), scaled to the world's one chip elevation so it lands where grSim's would
  (``sim.simproto.world_kick``); ≤ 0 is no kick, as in grSim (it kicks above 0.0001 m/s).
- **Replacement** is simulation control: robots to (x, y, ``dir``°) at rest, ``turnon`` false takes a robot off
  the field, true (or unset, grSim's default) puts it back or adds it; the ball's unset fields keep its
  current value, and it lands on the carpet.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum

from robostack.config import check, setting
from robostack.model import Command, KickKind
from robostack.model.rules import MAX_ROBOT_ID
from robostack.model.world import RobotKey, TeamColor
from robostack.proto import missing_fields
from robostack.proto.grSim_Commands_pb2 import grSim_Commands, grSim_Robot_Command
from robostack.proto.grSim_Packet_pb2 import grSim_Packet
from robostack.proto.grSim_Replacement_pb2 import grSim_Replacement, grSim_RobotReplacement
from robostack.proto.grSim_Robotstatus_pb2 import Robots_Status
from robostack.proto.ssl_simulation_error_pb2 import SimulatorError
from sim.admission import CONTROL
from sim.simproto import world_kick
from sim.simproto_control import inside_walls
from sim.simproto_errors import ErrorCode, Refused, decode, finite, refuse
from sim.truth import BallTruth
from sim.wheels import WheelGeometry
from sim.world import SimWorld


@dataclass(frozen=True, slots=True)
class GrsimLimits:
    """How grSim commands map onto the world, and how much one datagram may ask (two full teams fit)."""

    wheels: WheelGeometry = field(default_factory=WheelGeometry)
    wheel_radius: float = setting(0.0325, above=0.0)
    max_commands: int = setting(32, minimum=1)

    def __post_init__(self) -> None:
        check(self)


DEFAULT_GRSIM_LIMITS = GrsimLimits()


def apply_grsim_packet(
    world: SimWorld,
    datagram: bytes,
    *,
    limits: GrsimLimits = DEFAULT_GRSIM_LIMITS,
    counts: Counter[str] | None = None,
    admit: Callable[[str], bool] = lambda _: True,
) -> list[SimulatorError]:
    """Apply one ``grSim_Packet``; returns what was refused (each also counted by code in ``counts``).

    ``admit(kind)`` says whether the sender may do it: ``"blue"``/``"yellow"`` for that team's commands,
    ``CONTROL`` (``"control"``) for a replacement (tournament mode, ``sim.admission``); a part it refuses is
    ``NOT_ADMITTED``.
    """
    applying = _Applying(world, limits, counts)
    packet = decode(grSim_Packet(), datagram, applying.errors, counts)
    has_commands, has_replacement = packet.HasField("commands"), packet.HasField("replacement")
    if datagram and not applying.errors and not (has_commands or has_replacement):
        applying.refuse(ErrorCode.DECODE_FAILED, f"{len(datagram)} bytes with no commands or replacement")
    if has_commands:
        applying.commands(packet.commands, admit)
    if has_replacement:
        if admit(CONTROL):
            _replacement(world, packet.replacement, applying)
        else:
            applying.refuse(ErrorCode.NOT_ADMITTED, "replacement: simulation control is not for this sender")
    return applying.errors


class _Applying:
    """One datagram being applied: the world, the limits, and what was refused so far."""

    def __init__(self, world: SimWorld, limits: GrsimLimits, counts: Counter[str] | None) -> None:
        self.world, self.limits, self.counts = world, limits, counts
        self.errors: list[SimulatorError] = []

    def refuse(self, code: ErrorCode, message: str) -> None:
        refuse(self.errors, self.counts, code, message)

    def commands(self, commands: grSim_Commands, admit: Callable[[str], bool]) -> None:
        if not (commands.HasField("timestamp") and commands.HasField("isteamyellow")):
            self.refuse(ErrorCode.MISSING_FIELD, "grSim_Commands needs timestamp and isteamyellow")
            return
        color = TeamColor.YELLOW if commands.isteamyellow else TeamColor.BLUE
        if not admit(color.name.lower()):
            self.refuse(ErrorCode.NOT_ADMITTED, f"{color.name} commands are not for this sender")
            return
        present = {robot_id for key_color, robot_id in self.world.robot_keys if key_color == color}
        wanted, most = commands.robot_commands, self.limits.max_commands
        if len(wanted) > most:
            self.refuse(ErrorCode.TOO_MANY, f"{len(wanted)} commands, at most {most}")
        seen: set[int] = set()
        for wire in wanted[:most]:
            try:
                robot_id = _robot_id(wire, present, seen)
                self.world.command(color, self.command(wire, robot_id))
            except Refused as refused:
                self.refuse(refused.code, refused.message)

    def command(self, wire: grSim_Robot_Command, robot_id: int) -> Command:
        """The world command for one grSim command (see the module docstring); refuses or clamps."""
        missing = missing_fields(wire)
        if missing:
            raise Refused(ErrorCode.MISSING_FIELD, f"robot {robot_id}: missing {', '.join(missing)}")
        if wire.wheelsspeed:
            names = ("wheel1", "wheel2", "wheel3", "wheel4")
            if not all(wire.HasField(name) for name in names):
                raise Refused(ErrorCode.MISSING_FIELD, f"robot {robot_id}: wheelsspeed needs wheel1..wheel4")
            w1, w2, w3, w4 = (getattr(wire, name) for name in names)
            finite(f"robot {robot_id}: wheel speeds", w1, w2, w3, w4)
            r = self.limits.wheel_radius
            forward, left, angular = self.limits.wheels.to_body((w4 * r, w3 * r, w2 * r, w1 * r))
        else:
            forward, left, angular = wire.veltangent, wire.velnormal, wire.velangular
            finite(f"robot {robot_id}: velocities", forward, left, angular)
        finite(f"robot {robot_id}: kick speeds", wire.kickspeedx, wire.kickspeedz)
        motor, kicker = self.world.config.motor, self.world.config.kicker
        speed = math.hypot(forward, left)
        if speed > motor.max_speed:
            forward, left = forward * motor.max_speed / speed, left * motor.max_speed / speed
            self.refuse(ErrorCode.CLAMPED, f"robot {robot_id}: speed {speed:g} m/s to {motor.max_speed:g}")
        if abs(angular) > motor.max_angular_speed:
            self.refuse(
                ErrorCode.CLAMPED, f"robot {robot_id}: {angular:g} rad/s to ±{motor.max_angular_speed:g}"
            )
            angular = math.copysign(motor.max_angular_speed, angular)
        kick, kick_speed = _kick(wire.kickspeedx, wire.kickspeedz, kicker.chip_angle)
        if kick_speed > kicker.max_speed:
            self.refuse(
                ErrorCode.CLAMPED, f"robot {robot_id}: kick {kick_speed:g} m/s to {kicker.max_speed:g}"
            )
            kick_speed = kicker.max_speed
        dribbler = 1.0 if wire.spinner else 0.0
        return Command(robot_id, forward, left, angular, kick=kick, kick_speed=kick_speed, dribbler=dribbler)


def _robot_id(wire: grSim_Robot_Command, present: set[int], seen: set[int]) -> int:
    if not wire.HasField("id"):
        raise Refused(ErrorCode.MISSING_FIELD, "a grSim_Robot_Command without its id")
    robot_id = int(wire.id)
    if robot_id not in present:
        raise Refused(ErrorCode.UNKNOWN_ROBOT, f"no robot {robot_id} of this team on the field")
    if robot_id in seen:
        raise Refused(ErrorCode.DUPLICATE_ROBOT, f"robot {robot_id} commanded twice, the first one counts")
    seen.add(robot_id)
    return robot_id


def _kick(x: float, z: float, chip_angle: float) -> tuple[KickKind, float]:
    """grSim's (forward, upward) kick speeds as the world's kick: flat, or a chip landing where grSim's would."""
    x, z = max(x, 0.0), max(z, 0.0)
    if x <= 0.0 and z <= 0.0:
        return KickKind.NONE, 0.0
    return world_kick(math.hypot(x, z), math.degrees(math.atan2(z, x)), chip_angle)


def _replacement(world: SimWorld, replacement: grSim_Replacement, applying: _Applying) -> None:
    robots = replacement.robots
    if len(robots) > applying.limits.max_commands:
        applying.refuse(ErrorCode.TOO_MANY, f"{len(robots)} robot replacements")
    for wire in robots[: applying.limits.max_commands]:
        try:
            _replace_robot(world, wire)
        except Refused as refused:
            applying.refuse(refused.code, f"robot replacement: {refused.message}")
    if replacement.HasField("ball"):
        ball = replacement.ball
        now = world.truth().ball or BallTruth(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        x, y, vx, vy = (
            getattr(ball, name) if ball.HasField(name) else getattr(now, name)
            for name in ("x", "y", "vx", "vy")
        )
        try:
            finite("the ball's replacement", x, y, vx, vy)
            inside_walls(world, x, y)
        except Refused as refused:
            applying.refuse(refused.code, f"ball replacement: {refused.message}")
            return
        world.set_ball(x, y, vx=vx, vy=vy)


def _replace_robot(world: SimWorld, wire: grSim_RobotReplacement) -> None:
    missing = missing_fields(wire)
    if missing:
        raise Refused(ErrorCode.MISSING_FIELD, f"missing {', '.join(missing)}")
    if wire.id > MAX_ROBOT_ID:
        raise Refused(ErrorCode.UNKNOWN_ROBOT, f"robot ids are 0..{MAX_ROBOT_ID}, got {wire.id}")
    color = TeamColor.YELLOW if wire.yellowteam else TeamColor.BLUE
    robot_id = int(wire.id)
    on_field = world.truth().robot(color, robot_id) is not None
    if wire.HasField("turnon") and not wire.turnon:
        if on_field:
            world.remove_robot(color, robot_id)
        return
    finite(f"{color.name} {robot_id}", wire.x, wire.y, wire.dir)
    inside_walls(world, wire.x, wire.y)
    theta = math.remainder(math.radians(wire.dir), math.tau)
    if not on_field:
        world.add_robot(color, robot_id, wire.x, wire.y, theta)
    world.set_robot(color, robot_id, wire.x, wire.y, theta)
    world.halt(color, robot_id)  # grSim's resetRobot: at rest, its last command forgotten


class KickState(Enum):
    NONE = 0
    FLAT = 1
    CHIP = 2


class RobotStatusWatch:
    """grSim's robot status: one ``Robots_Status`` per team listing the robots whose infrared (the ball at the
    dribbler bar) or kick state changed since the last :meth:`changes`. A robot is kicking in the first check
    after its kicker fired and not in the next, as grSim's kicker is for a short pulse; a robot starts (and comes
    back on the field) with no ball and no kick, as in grSim."""

    def __init__(self) -> None:
        self._last: dict[RobotKey, tuple[bool, KickState]] = {}
        self._checked_at = -math.inf

    def changes(self, world: SimWorld) -> dict[TeamColor, bytes]:
        """The serialized ``Robots_Status`` of each team that has a change (none: an empty dict)."""
        since, self._checked_at = self._checked_at, world.time
        packets: dict[TeamColor, Robots_Status] = {}
        last: dict[RobotKey, tuple[bool, KickState]] = {}
        for key in world.robot_keys:
            color, robot_id = key
            kick = world.last_kick(color, robot_id)
            kicking = KickState.NONE
            if kick is not None and kick.time > since:
                kicking = KickState.CHIP if kick.chip else KickState.FLAT
            state = (world.ball_at_bar(color, robot_id), kicking)
            last[key] = state
            if state != self._last.get(key, (False, KickState.NONE)):
                packets.setdefault(color, Robots_Status()).robots_status.add(
                    robot_id=robot_id,
                    infrared=state[0],
                    flat_kick=kicking is KickState.FLAT,
                    chip_kick=kicking is KickState.CHIP,
                )
        self._last = last
        return {color: packet.SerializeToString() for color, packet in packets.items()}

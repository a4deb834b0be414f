"""From the stack's ``Command`` to the wire's ``firmware_proto.RobotCommand``.

The codec refuses what it cannot encode and never clamps (clamping hides bugs in a codec). Here, at the last
step before the radio, the safety side of that contract: every value is clamped into the range the wire
declares (``firmware_proto.fields.COMMAND``), and a command with a non-finite number becomes a stop command
— a robot is better stopped than sent garbage. Both are counted.

The kick vocabulary maps here once, both ways (:func:`kick_to_wire`, :func:`kick_from_wire`): the stack
sends with it and the sim's firmware model, which decodes the real radio bytes, reads with it.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from math import isfinite

from firmware_proto import Kick, RobotCommand
from firmware_proto.fields import COMMAND
from firmware_proto.records import pack_command, pack_command_trusted
from robostack.model.command import Command, KickKind

_FIELDS = COMMAND.by_name()
# each number's range on the wire, as module constants (read per command)
(
    (_VX_MIN, _VX_MAX),
    (_VY_MIN, _VY_MAX),
    (_OMEGA_MIN, _OMEGA_MAX),
    (_KICK_SPEED_MIN, _KICK_SPEED_MAX),
    (_DRIBBLER_MIN, _DRIBBLER_MAX),
) = (
    (_FIELDS[name].minimum, _FIELDS[name].maximum) for name in ("vx", "vy", "omega", "kick_speed", "dribbler")
)
_TO_WIRE = {KickKind.NONE: Kick.NONE, KickKind.FLAT: Kick.FLAT, KickKind.CHIP: Kick.CHIP}
_FROM_WIRE = {wire: kind for kind, wire in _TO_WIRE.items()}
_MAX_ROBOT_ID = int(_FIELDS["robot_id"].maximum)


def kick_to_wire(kind: KickKind) -> Kick:
    """The wire's kick code for the model's kick."""
    return _TO_WIRE[kind]


def kick_from_wire(kick: Kick) -> KickKind:
    """The model's kick for a decoded wire kick code (the codec has checked it is one of ``Kick``)."""
    return _FROM_WIRE[kick]


class WireConverter:
    """Turns commands into wire records; ``clamped`` and ``stopped`` count what it had to change, by field."""

    def __init__(self) -> None:
        self.clamped: Counter[str] = Counter()
        self.stopped = 0

    def __call__(self, command: Command) -> RobotCommand:
        return self.record(command, pack=False)[0]

    def frame(self, commands: Iterable[Command]) -> tuple[tuple[RobotCommand, ...], list[int | None]]:
        """The records of a tick's commands and their words (:meth:`record`), for ``RadioLink.send``."""
        records: list[RobotCommand] = []
        words: list[int | None] = []
        for command in commands:
            record, word = self.record(command)
            records.append(record)
            words.append(word)
        return tuple(records), words

    def record(self, command: Command, *, pack: bool = True) -> tuple[RobotCommand, int | None]:
        """The wire record of ``command`` and its word (``RobotCommand.word()``), packed here from the values
        this method has just checked and clamped, so that the frame encoder need not check them again; the word
        is ``None`` when the record cannot be encoded (a robot id off the wire), and the encoder's own path then
        names the field, or when not ``pack``."""
        robot_id, vx, vy, omega, kick_speed, dribbler = (
            command.robot_id,
            command.vx,
            command.vy,
            command.omega,
            command.kick_speed,
            command.dribbler,
        )
        kind = command.kick  # compared by identity: a plain Enum's hash, for a dict look-up, is Python code
        if (  # the common case: every number a float inside the wire's range (so finite), nothing to clamp
            vx.__class__ is float
            and _VX_MIN <= vx <= _VX_MAX
            and vy.__class__ is float
            and _VY_MIN <= vy <= _VY_MAX
            and omega.__class__ is float
            and _OMEGA_MIN <= omega <= _OMEGA_MAX
            and kick_speed.__class__ is float
            and _KICK_SPEED_MIN <= kick_speed <= _KICK_SPEED_MAX
            and dribbler.__class__ is float
            and _DRIBBLER_MIN <= dribbler <= _DRIBBLER_MAX
            and not command.stop
            and robot_id.__class__ is int
            and 0 <= robot_id <= _MAX_ROBOT_ID
        ):
            if kind is KickKind.NONE:
                kick, kick_speed = Kick.NONE, 0.0
            else:
                kick = Kick.FLAT if kind is KickKind.FLAT else _TO_WIRE[kind]
            record = RobotCommand(robot_id, vx, vy, omega, kick, kick_speed, dribbler)
            if not pack:
                return record, None
            return record, pack_command_trusted(
                robot_id, vx, vy, omega, kick, kick_speed, dribbler, False, False
            )
        return self._general(command, pack)

    def _general(self, command: Command, pack: bool) -> tuple[RobotCommand, int | None]:
        """:meth:`record` when a value is off its common case: a stop, a non-finite number (a stop too), a value
        to clamp, an int where a float goes, a robot id off the wire."""
        robot_id, kind = command.robot_id, command.kick
        vx, vy, omega, kick_speed, dribbler = (
            command.vx,
            command.vy,
            command.omega,
            command.kick_speed,
            command.dribbler,
        )
        if command.stop or not (
            isfinite(vx) and isfinite(vy) and isfinite(omega) and isfinite(kick_speed) and isfinite(dribbler)
        ):
            if not command.stop:
                self.stopped += 1
            halt = RobotCommand.halt(robot_id)
            return halt, pack_command(halt) if pack else None
        kick = Kick.NONE if kind is KickKind.NONE else Kick.FLAT if kind is KickKind.FLAT else _TO_WIRE[kind]
        # Each value passes as it is when it is a float inside the wire's range, else _clamp.
        if not (vx.__class__ is float and _VX_MIN <= vx <= _VX_MAX):
            vx = self._clamp("vx", vx)
        if not (vy.__class__ is float and _VY_MIN <= vy <= _VY_MAX):
            vy = self._clamp("vy", vy)
        if not (omega.__class__ is float and _OMEGA_MIN <= omega <= _OMEGA_MAX):
            omega = self._clamp("omega", omega)
        if kick is Kick.NONE:
            kick_speed = 0.0
        elif not (kick_speed.__class__ is float and _KICK_SPEED_MIN <= kick_speed <= _KICK_SPEED_MAX):
            kick_speed = self._clamp("kick_speed", kick_speed)
        if not (dribbler.__class__ is float and _DRIBBLER_MIN <= dribbler <= _DRIBBLER_MAX):
            dribbler = self._clamp("dribbler", dribbler)
        record = RobotCommand(robot_id, vx, vy, omega, kick, kick_speed, dribbler)
        if pack and robot_id.__class__ is int and 0 <= robot_id <= _MAX_ROBOT_ID:  # the rest is checked above
            return record, pack_command_trusted(
                robot_id, vx, vy, omega, kick, kick_speed, dribbler, False, False
            )
        return record, None

    def _clamp(self, name: str, value: float) -> float:
        field = _FIELDS[name]
        if field.minimum <= value <= field.maximum:
            return float(value)
        self.clamped[name] += 1
        return float(min(field.maximum, max(field.minimum, value)))

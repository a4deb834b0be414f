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
_VX, _VY, _OMEGA, _KICK_SPEED, _DRIBBLER = (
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
        return self.record(command)[0]

    def frame(self, commands: Iterable[Command]) -> tuple[tuple[RobotCommand, ...], list[int | None]]:
        """The records of a tick's commands and their words (:meth:`record`), for ``RadioLink.send``."""
        records: list[RobotCommand] = []
        words: list[int | None] = []
        for command in commands:
            record, word = self.record(command)
            records.append(record)
            words.append(word)
        return tuple(records), words

    def record(self, command: Command) -> tuple[RobotCommand, int | None]:
        """The wire record of ``command`` and its word (``RobotCommand.word()``), packed here from the values
        this method has just checked and clamped, so that the frame encoder need not check them again; the word
        is ``None`` when the record cannot be encoded (a robot id off the wire), and the encoder's own path then
        names the field."""
        robot_id, vx, vy, omega, kick_speed, dribbler = (
            command.robot_id,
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
            return halt, pack_command(halt)
        kind = command.kick  # compared by identity: a plain Enum's hash, for a dict look-up, is Python code
        kick = Kick.NONE if kind is KickKind.NONE else Kick.FLAT if kind is KickKind.FLAT else _TO_WIRE[kind]
        # Each value passes as it is when it is a float inside the wire's range (nearly always), else _clamp.
        if not (vx.__class__ is float and _VX[0] <= vx <= _VX[1]):
            vx = self._clamp("vx", vx)
        if not (vy.__class__ is float and _VY[0] <= vy <= _VY[1]):
            vy = self._clamp("vy", vy)
        if not (omega.__class__ is float and _OMEGA[0] <= omega <= _OMEGA[1]):
            omega = self._clamp("omega", omega)
        if kick is Kick.NONE:
            kick_speed = 0.0
        elif not (kick_speed.__class__ is float and _KICK_SPEED[0] <= kick_speed <= _KICK_SPEED[1]):
            kick_speed = self._clamp("kick_speed", kick_speed)
        if not (dribbler.__class__ is float and _DRIBBLER[0] <= dribbler <= _DRIBBLER[1]):
            dribbler = self._clamp("dribbler", dribbler)
        record = RobotCommand(robot_id, vx, vy, omega, kick, kick_speed, dribbler)
        if robot_id.__class__ is int and 0 <= robot_id <= _MAX_ROBOT_ID:  # every other value is checked above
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

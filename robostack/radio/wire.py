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
from math import isfinite

from firmware_proto import Kick, RobotCommand
from firmware_proto.fields import COMMAND
from robostack.model.command import Command, KickKind

_FIELDS = COMMAND.by_name()
_VX, _VY, _OMEGA, _KICK_SPEED, _DRIBBLER = (
    (_FIELDS[name].minimum, _FIELDS[name].maximum) for name in ("vx", "vy", "omega", "kick_speed", "dribbler")
)
_TO_WIRE = {KickKind.NONE: Kick.NONE, KickKind.FLAT: Kick.FLAT, KickKind.CHIP: Kick.CHIP}
_FROM_WIRE = {wire: kind for kind, wire in _TO_WIRE.items()}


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
            return RobotCommand.halt(command.robot_id)
        kind = command.kick  # compared by identity: a plain Enum's hash, for a dict look-up, is Python code
        kick = Kick.NONE if kind is KickKind.NONE else Kick.FLAT if kind is KickKind.FLAT else _TO_WIRE[kind]
        # Each value passes as it is when it is a float inside the wire's range (nearly always), else _clamp.
        return RobotCommand(
            command.robot_id,
            vx if vx.__class__ is float and _VX[0] <= vx <= _VX[1] else self._clamp("vx", vx),
            vy if vy.__class__ is float and _VY[0] <= vy <= _VY[1] else self._clamp("vy", vy),
            omega
            if omega.__class__ is float and _OMEGA[0] <= omega <= _OMEGA[1]
            else self._clamp("omega", omega),
            kick,
            0.0
            if kick is Kick.NONE
            else kick_speed
            if kick_speed.__class__ is float and _KICK_SPEED[0] <= kick_speed <= _KICK_SPEED[1]
            else self._clamp("kick_speed", kick_speed),
            dribbler
            if dribbler.__class__ is float and _DRIBBLER[0] <= dribbler <= _DRIBBLER[1]
            else self._clamp("dribbler", dribbler),
        )

    def _clamp(self, name: str, value: float) -> float:
        field = _FIELDS[name]
        if field.minimum <= value <= field.maximum:
            return float(value)
        self.clamped[name] += 1
        return float(min(field.maximum, max(field.minimum, value)))

"""From the stack's ``Command`` to the wire's ``firmware_proto.RobotCommand``.

The codec refuses what it cannot encode and never clamps (clamping hides bugs in a codec). Here, at the last
step before the radio, the safety side of that contract: every value is clamped into the range the wire
declares (``firmware_proto.fields.COMMAND``), and a command with a non-finite number becomes a stop command
— a robot is better stopped than sent garbage. Both are counted.

The kick vocabulary maps here once, both ways (:func:`kick_to_wire`, :func:`kick_from_wire`): the stack
sends with it and the sim's firmware model, which decodes the real radio bytes, reads with it.
"""

from __future__ import annotations

import math
from collections import Counter

from firmware_proto import Kick, RobotCommand
from firmware_proto.fields import COMMAND
from robostack.model.command import Command, KickKind

_FIELDS = COMMAND.by_name()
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
        values = (command.vx, command.vy, command.omega, command.kick_speed, command.dribbler)
        if command.stop or not all(math.isfinite(value) for value in values):
            if not command.stop:
                self.stopped += 1
            return RobotCommand.halt(command.robot_id)
        kick = kick_to_wire(command.kick)
        return RobotCommand(
            robot_id=command.robot_id,
            vx=self._clamp("vx", command.vx),
            vy=self._clamp("vy", command.vy),
            omega=self._clamp("omega", command.omega),
            kick=kick,
            kick_speed=self._clamp("kick_speed", command.kick_speed) if kick is not Kick.NONE else 0.0,
            dribbler=self._clamp("dribbler", command.dribbler),
        )

    def _clamp(self, name: str, value: float) -> float:
        field = _FIELDS[name]
        if field.minimum <= value <= field.maximum:
            return float(value)
        self.clamped[name] += 1
        return float(min(field.maximum, max(field.minimum, value)))

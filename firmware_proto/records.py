"""The two wire records, ``RobotCommand`` and ``Telemetry``: dataclasses with symmetric ``pack``/``unpack``.

The records hold SI values as the stack thinks of them; ``pack`` checks and quantises them against the layout
in ``fields`` and never clamps (clamping is the safety layer's job: a codec that clamps hides a bug upstream).
``unpack`` rejects any code outside its declared range, so a decoded record always re-packs to the same bytes.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum, IntFlag
from typing import ClassVar, Self

from firmware_proto.errors import ErrorKind, FrameError
from firmware_proto.fields import COMMAND, TELEMETRY, Field


class Kick(IntEnum):
    """What the kicker does on this command; the value is the wire code."""

    NONE = 0
    FLAT = 1
    CHIP = 2


class RobotFault(IntFlag):
    """Telemetry ``faults`` bits. A robot sets every bit that applies; 0 means healthy."""

    NONE = 0
    MOTOR = 1 << 0
    DRIBBLER = 1 << 1
    KICKER = 1 << 2
    BATTERY_LOW = 1 << 3
    OVERTEMPERATURE = 1 << 4
    RADIO_TIMEOUT = 1 << 5  # the robot stopped itself: no valid frame heard for its timeout
    ENCODER = 1 << 6
    BROWNOUT = 1 << 7


def _number(field: Field, value: object, path: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise FrameError(ErrorKind.VALUE, f"expected a number, got {value!r}", path)
    try:
        number = float(value)
    except OverflowError:  # an int beyond any double; the C codec reads it as inf
        number = float("inf") if value > 0 else float("-inf")
    return field.quantise(number, path)


def _integer(field: Field, value: object, path: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise FrameError(ErrorKind.VALUE, f"expected an integer, got {value!r}", path)
    if not field.minimum <= value <= field.maximum:
        raise FrameError(
            ErrorKind.VALUE, f"expected {field.minimum:g}..{field.maximum:g}, got {value!r}", path
        )
    return value


def _flag(value: object, path: str) -> int:
    if not isinstance(value, bool):
        raise FrameError(ErrorKind.VALUE, f"expected true or false, got {value!r}", path)
    return int(value)


_C = COMMAND.by_name()
_T = TELEMETRY.by_name()


@dataclass(frozen=True)
class RobotCommand:
    """One robot's command, in the robot frame: vx forward, vy left, omega counter-clockwise (SI units)."""

    robot_id: int
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    kick: Kick = Kick.NONE
    kick_speed: float = 0.0
    dribbler: float = 0.0
    stop: bool = False
    estop: bool = False

    SIZE: ClassVar[int] = COMMAND.size

    def pack(self, path: str = "command") -> bytes:
        """The 8 wire bytes; ``FrameError(VALUE)`` naming ``path.field`` for anything not encodable."""
        kick: object = self.kick  # typed Kick, but a caller may hand in anything
        if isinstance(kick, bool) or not isinstance(kick, int) or kick not in Kick._value2member_map_:
            raise FrameError(ErrorKind.VALUE, f"expected none, flat or chip, got {kick!r}", f"{path}.kick")
        return COMMAND.pack(
            (
                _integer(_C["robot_id"], self.robot_id, f"{path}.robot_id"),
                int(kick),
                _flag(self.stop, f"{path}.stop"),
                _flag(self.estop, f"{path}.estop"),
                _number(_C["vx"], self.vx, f"{path}.vx"),
                _number(_C["vy"], self.vy, f"{path}.vy"),
                _number(_C["omega"], self.omega, f"{path}.omega"),
                _number(_C["kick_speed"], self.kick_speed, f"{path}.kick_speed"),
                _number(_C["dribbler"], self.dribbler, f"{path}.dribbler"),
            )
        )

    @classmethod
    def unpack(cls, data: bytes, path: str = "command") -> Self:
        robot_id, kick, stop, estop, vx, vy, omega, kick_speed, dribbler = COMMAND.unpack(data, path)
        return cls(
            robot_id=robot_id,
            vx=vx / _C["vx"].per_unit,
            vy=vy / _C["vy"].per_unit,
            omega=omega / _C["omega"].per_unit,
            kick=Kick(kick),
            kick_speed=kick_speed / _C["kick_speed"].per_unit,
            dribbler=dribbler / _C["dribbler"].per_unit,
            stop=bool(stop),
            estop=bool(estop),
        )

    @classmethod
    def halt(cls, robot_id: int) -> Self:
        """The command ``close()`` and the safety layer send: zero velocity, no kick, stop flag set."""
        return cls(robot_id=robot_id, stop=True)


@dataclass(frozen=True)
class Telemetry:
    """One robot's report: the last sequence number it heard (for round-trip time) and its health."""

    robot_id: int
    seq_echo: int
    battery: float = 0.0
    ball_in_dribbler: bool = False
    kicker_charged: bool = False
    faults: RobotFault = RobotFault.NONE

    SIZE: ClassVar[int] = TELEMETRY.size

    def pack(self, path: str = "telemetry") -> bytes:
        return TELEMETRY.pack(
            (
                _integer(_T["robot_id"], self.robot_id, f"{path}.robot_id"),
                _flag(self.ball_in_dribbler, f"{path}.ball_in_dribbler"),
                _flag(self.kicker_charged, f"{path}.kicker_charged"),
                _integer(_T["seq_echo"], self.seq_echo, f"{path}.seq_echo"),
                _number(_T["battery"], self.battery, f"{path}.battery"),
                _integer(_T["faults"], self.faults, f"{path}.faults"),
            )
        )

    @classmethod
    def unpack(cls, data: bytes, path: str = "telemetry") -> Self:
        robot_id, ball, charged, seq_echo, battery, faults = TELEMETRY.unpack(data, path)
        return cls(
            robot_id=robot_id,
            seq_echo=seq_echo,
            battery=battery / _T["battery"].per_unit,
            ball_in_dribbler=bool(ball),
            kicker_charged=bool(charged),
            faults=RobotFault(faults),
        )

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
    if value.__class__ is float and field.minimum <= value <= field.maximum:
        # The common case, inlined (it is most of the encoding time): round_half_away(value * per_unit).
        scaled: float = value * field.per_unit
        whole = int(scaled)  # truncates toward zero; scaled - whole is exact
        if scaled - whole >= 0.5:
            return whole + 1
        if scaled - whole <= -0.5:
            return whole - 1
        return whole
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise FrameError(ErrorKind.VALUE, f"expected a number, got {value!r}", field.path(path))
    try:
        number = float(value)
    except OverflowError:  # an int beyond any double; the C codec reads it as inf
        number = float("inf") if value > 0 else float("-inf")
    return field.quantise(number, path)


def _integer(field: Field, value: object, path: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise FrameError(ErrorKind.VALUE, f"expected an integer, got {value!r}", field.path(path))
    if not field.minimum <= value <= field.maximum:
        expected = f"expected {field.minimum:g}..{field.maximum:g}, got {value!r}"
        raise FrameError(ErrorKind.VALUE, expected, field.path(path))
    return value


def _flag(field: Field, value: object, path: str) -> int:
    if value is True:
        return 1
    if value is False:
        return 0
    raise FrameError(ErrorKind.VALUE, f"expected true or false, got {value!r}", field.path(path))


_C = COMMAND.by_name()
_T = TELEMETRY.by_name()
_ROBOT_ID, _STOP, _ESTOP, _VX, _VY, _OMEGA = (
    _C["robot_id"],
    _C["stop"],
    _C["estop"],
    _C["vx"],
    _C["vy"],
    _C["omega"],
)
_KICK_SPEED, _DRIBBLER = _C["kick_speed"], _C["dribbler"]
_VX_K, _VY_K, _OMEGA_K = _VX.per_unit, _VY.per_unit, _OMEGA.per_unit
_KICK_SPEED_K, _DRIBBLER_K = _KICK_SPEED.per_unit, _DRIBBLER.per_unit
_KICKS = tuple(Kick)
# (offset, mask) of every command field, in table order: RobotCommand.pack composes the word directly
(_ID_AT, _), (_KICK_AT, _), (_STOP_AT, _), (_ESTOP_AT, _), *_SCALED = [
    (f.offset, (1 << f.width) - 1) for f in COMMAND.fields
]
(_VX_AT, _VX_MASK), (_VY_AT, _VY_MASK), (_OMEGA_AT, _OMEGA_MASK), (_KS_AT, _), (_DR_AT, _) = _SCALED
_VX_SIGN, _VY_SIGN, _OMEGA_SIGN = (1 << (f.width - 1) for f in (_VX, _VY, _OMEGA))  # (x ^ s) - s sign-extends
_KICK_MAX = _C["kick"].code_max
if not (COMMAND.fields[0].width == 4 and _C["kick_speed"].width == 8 and _DR_AT + _DRIBBLER.width == 64):
    raise RuntimeError("RobotCommand.unpack: the fast path assumes the version 1 layout")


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
        # Layout.pack unrolled (the hot path of every tick); after kick, the checks run in table order.
        word = (
            _integer(_ROBOT_ID, self.robot_id, path) << _ID_AT
            | kick << _KICK_AT
            | _flag(_STOP, self.stop, path) << _STOP_AT
            | _flag(_ESTOP, self.estop, path) << _ESTOP_AT
            | (_number(_VX, self.vx, path) & _VX_MASK) << _VX_AT
            | (_number(_VY, self.vy, path) & _VY_MASK) << _VY_AT
            | (_number(_OMEGA, self.omega, path) & _OMEGA_MASK) << _OMEGA_AT
            | _number(_KICK_SPEED, self.kick_speed, path) << _KS_AT
            | _number(_DRIBBLER, self.dribbler, path) << _DR_AT
        )
        return word.to_bytes(8, "little")

    @classmethod
    def unpack(cls, data: bytes, path: str = "command") -> Self:
        codes: tuple[int, ...] | list[int] | None = None
        if len(data) == 8:  # the fast path: every code in range (robot id, flags and dribbler always are)
            word = int.from_bytes(data, "little")
            kick = (word >> _KICK_AT) & 3
            vx = ((word >> _VX_AT) & _VX_MASK ^ _VX_SIGN) - _VX_SIGN
            vy = ((word >> _VY_AT) & _VY_MASK ^ _VY_SIGN) - _VY_SIGN
            omega = ((word >> _OMEGA_AT) & _OMEGA_MASK ^ _OMEGA_SIGN) - _OMEGA_SIGN
            kick_speed, dribbler = (word >> _KS_AT) & 0xFF, word >> _DR_AT
            if (
                kick <= _KICK_MAX
                and _VX.code_min <= vx <= _VX.code_max
                and _VY.code_min <= vy <= _VY.code_max
                and _OMEGA.code_min <= omega <= _OMEGA.code_max
                and kick_speed <= _KICK_SPEED.code_max
                and dribbler <= _DRIBBLER.code_max
            ):
                stop, estop = word >> _STOP_AT & 1, word >> _ESTOP_AT & 1
                codes = (word & 15, kick, stop, estop, vx, vy, omega, kick_speed, dribbler)
        # The general path: the same checks, and an error naming the field that fails.
        robot_id, kick, stop, estop, vx, vy, omega, kick_speed, dribbler = codes or COMMAND.unpack(data, path)
        return cls(
            robot_id,
            vx / _VX_K,
            vy / _VY_K,
            omega / _OMEGA_K,
            _KICKS[kick],
            kick_speed / _KICK_SPEED_K,
            dribbler / _DRIBBLER_K,
            stop == 1,
            estop == 1,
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
                _integer(_T["robot_id"], self.robot_id, path),
                _flag(_T["ball_in_dribbler"], self.ball_in_dribbler, path),
                _flag(_T["kicker_charged"], self.kicker_charged, path),
                _integer(_T["seq_echo"], self.seq_echo, path),
                _number(_T["battery"], self.battery, path),
                _integer(_T["faults"], self.faults, path),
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

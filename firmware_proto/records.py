"""The two wire records, ``RobotCommand`` and ``Telemetry``: dataclasses with symmetric ``pack``/``unpack``.

The records hold SI values as the stack thinks of them; ``pack`` checks and quantises them against the layout
in ``fields`` and never clamps (clamping is the safety layer's job: a codec that clamps hides a bug upstream).
``unpack`` rejects any code outside its declared range, so a decoded record always re-packs to the same bytes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields
from enum import IntEnum, IntFlag
from typing import ClassVar, NoReturn, Self

from firmware_proto import codegen
from firmware_proto.errors import ErrorKind, FrameError
from firmware_proto.fields import COMMAND, TELEMETRY, Field, Layout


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


@codegen.fast_init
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
        return self.word(path).to_bytes(8, "little")

    def word(self, path: str = "command") -> int:
        """The record as the unsigned little-endian integer of its 8 bytes (a frame packs these)."""
        word = pack_command(self)
        return self._checked_word(path) if word is None else word

    def _checked_word(self, path: str) -> int:
        """The general path: every value checked and quantised, errors naming the field."""
        kick: object = self.kick  # typed Kick, but a caller may hand in anything
        if isinstance(kick, bool) or not isinstance(kick, int) or kick not in Kick._value2member_map_:
            raise FrameError(ErrorKind.VALUE, f"expected none, flat or chip, got {kick!r}", f"{path}.kick")
        return _checked_word(COMMAND, self, path)  # after kick, the checks run in table order

    @classmethod
    def unpack(cls, data: bytes, path: str = "command") -> Self:
        """The record of 8 wire bytes; ``FrameError`` (``truncated``, ``range``) naming the field otherwise."""
        values = unpack_command(int.from_bytes(data, "little")) if len(data) == 8 else None
        return cls(*(values or _refused(COMMAND, data, path)))

    @classmethod
    def halt(cls, robot_id: int) -> Self:
        """The command ``close()`` and the safety layer send: zero velocity, no kick, stop flag set."""
        return cls(robot_id=robot_id, stop=True)


@codegen.fast_init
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
        return self.word(path).to_bytes(6, "little")

    def word(self, path: str = "telemetry") -> int:
        """The record as the unsigned little-endian integer of its 6 bytes."""
        word = pack_telemetry(self)
        return _checked_word(TELEMETRY, self, path) if word is None else word

    @classmethod
    def unpack(cls, data: bytes, path: str = "telemetry") -> Self:
        values = unpack_telemetry(int.from_bytes(data, "little")) if len(data) == 6 else None
        return cls(*(values or _refused(TELEMETRY, data, path)))


def _checked_word(layout: Layout, record: object, path: str) -> int:
    """The general encoder: each value checked and quantised in table order, errors naming the field."""
    codes = [_CHECKS[codegen.kind(f)](f, getattr(record, f.name), path) for f in layout.fields]
    return int.from_bytes(layout.pack(codes), "little")


def _refused(layout: Layout, data: bytes, path: str) -> NoReturn:
    """The general decoder's error for bytes the compiled unpacker refused (it checks what the table checks)."""
    layout.unpack(data, path)
    raise RuntimeError(f"{layout.name}: the compiled unpacker refused {data.hex()}, the table accepts it")


_CHECKS: dict[str, Callable[[Field, object, str], int]] = {
    "number": _number,
    "flag": _flag,
    "integer": _integer,
}

# The hot paths, compiled from the table (``codegen``); the methods above take the general path when these
# return None (an unusual value, or an error to name).
pack_command = codegen.compile_packer(COMMAND)
unpack_command = codegen.compile_unpacker(
    COMMAND, [f.name for f in fields(RobotCommand)], {"kick": tuple(Kick)}
)
pack_telemetry = codegen.compile_packer(TELEMETRY)
# A telemetry word from the values in ``Telemetry``'s field order, checked or (``trusted``) not: a robot model
# that has them at hand and keeps them in range itself (the simulated firmware) packs its report without
# building the record.
pack_telemetry_values = codegen.compile_value_packer(TELEMETRY, [f.name for f in fields(Telemetry)])
pack_telemetry_trusted = codegen.compile_value_packer(
    TELEMETRY, [f.name for f in fields(Telemetry)], trusted=True
)
# A command word from values its caller has checked and clamped itself (``codegen.compile_value_packer``'s
# ``trusted``), in ``RobotCommand``'s field order: the stack's converter, which makes every value it packs.
pack_command_trusted = codegen.compile_value_packer(
    COMMAND, [f.name for f in fields(RobotCommand)], trusted=True
)
unpack_telemetry = codegen.compile_unpacker(
    TELEMETRY,
    [f.name for f in fields(Telemetry)],
    {"faults": tuple(RobotFault(code) for code in range(TELEMETRY.by_name()["faults"].code_max + 1))},
)

"""The same frames on a classic CAN bus: one 8-byte command per CAN frame, the robot id in the arbitration id.

A ``RadioFrame`` becomes a header (id 0x100: version, seq, count) followed by one command frame per robot
(id 0x110 + robot id). A ``TelemetryFrame`` is one frame (id 0x120 + robot id). CAN's own CRC-15, bit stuffing
and acknowledgement give the integrity the serial CRC-32 gives (SPEC.md §6); the id/payload robot cross-check
catches a confused sender. ``CanFrame`` is this package's own tiny value type, so that it needs no python-can.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Self

from firmware_proto.errors import ErrorKind, FrameError
from firmware_proto.frames import MAX_COMMANDS, PROTOCOL_VERSION, Frame, RadioFrame, TelemetryFrame
from firmware_proto.records import RobotCommand, Telemetry

HEADER_ID = 0x100
COMMAND_BASE = 0x110
TELEMETRY_BASE = 0x120
HEADER_SIZE = 4


@dataclass(frozen=True)
class CanFrame:
    """A classic CAN data frame with an 11-bit identifier."""

    arbitration_id: int
    data: bytes

    def __str__(self) -> str:
        """The can-utils ``cansend`` notation, e.g. ``113#0102030405060708``."""
        return f"{self.arbitration_id:03X}#{self.data.hex().upper()}"

    @classmethod
    def parse(cls, text: str) -> Self:
        """Read ``ID#HEXDATA``: 1 to 3 hex digits of id, an even number of hex digits of data."""
        ident, sep, data = text.strip().partition("#")
        if not sep or not 1 <= len(ident) <= 3 or not _is_hex(ident) or not _is_hex(data) or len(data) % 2:
            raise FrameError(ErrorKind.HEX, f"expected ID#HEXDATA (cansend notation), got {text[:40]!r}")
        return cls(int(ident, 16), bytes.fromhex(data))


def _is_hex(text: str) -> bool:
    return all(ch in "0123456789abcdefABCDEF" for ch in text)


def encode(frame: Frame) -> list[CanFrame]:
    """The CAN frames for one frame, in the order they must be sent (header first)."""
    if isinstance(frame, TelemetryFrame):
        record = frame.telemetry
        return [CanFrame(TELEMETRY_BASE + record.robot_id, record.pack())]
    frame.pack()  # the same checks as on serial: seq, count, duplicates, every field
    header = bytes((PROTOCOL_VERSION,)) + frame.seq.to_bytes(2, "little") + bytes((len(frame.commands),))
    commands = [
        CanFrame(COMMAND_BASE + c.robot_id, c.pack(f"commands[{i}]")) for i, c in enumerate(frame.commands)
    ]
    return [CanFrame(HEADER_ID, header), *commands]


def _expect_length(can_frame: CanFrame, size: int) -> None:
    if len(can_frame.data) != size:
        raise FrameError(
            ErrorKind.CAN_LENGTH,
            f"id {can_frame.arbitration_id:03X} carries {size} bytes, got {len(can_frame.data)}",
        )


def decode_header(can_frame: CanFrame) -> tuple[int, int]:
    """``(seq, count)`` from a header frame."""
    _expect_length(can_frame, HEADER_SIZE)
    data = can_frame.data
    if data[0] != PROTOCOL_VERSION:
        raise FrameError(ErrorKind.VERSION, f"version {data[0]}, this codec speaks {PROTOCOL_VERSION}")
    if data[3] > MAX_COMMANDS:
        raise FrameError(ErrorKind.COUNT, f"robot count {data[3]} above {MAX_COMMANDS}", "count")
    return int.from_bytes(data[1:3], "little"), data[3]


def decode_command(can_frame: CanFrame, path: str = "command") -> RobotCommand:
    _expect_length(can_frame, RobotCommand.SIZE)
    command = RobotCommand.unpack(can_frame.data, path)
    if command.robot_id != can_frame.arbitration_id - COMMAND_BASE:
        raise FrameError(ErrorKind.CAN_ID, "robot id in the payload disagrees with the arbitration id", path)
    return command


def decode_telemetry(can_frame: CanFrame) -> TelemetryFrame:
    _expect_length(can_frame, Telemetry.SIZE)
    record = Telemetry.unpack(can_frame.data)
    if record.robot_id != can_frame.arbitration_id - TELEMETRY_BASE:
        raise FrameError(ErrorKind.CAN_ID, "robot id in the payload disagrees with the arbitration id")
    return TelemetryFrame(record)


def kind_of(arbitration_id: int) -> str:
    """``header``, ``command``, ``telemetry`` or ``unknown``."""
    if arbitration_id == HEADER_ID:
        return "header"
    if COMMAND_BASE <= arbitration_id < COMMAND_BASE + 16:
        return "command"
    if TELEMETRY_BASE <= arbitration_id < TELEMETRY_BASE + 16:
        return "telemetry"
    return "unknown"


def decode(can_frames: Sequence[CanFrame]) -> Frame:
    """Decode the CAN frames of exactly one frame (a telemetry frame, or a header and its commands)."""
    if not can_frames:
        raise FrameError(ErrorKind.TRUNCATED, "no CAN frames")
    first = can_frames[0]
    kind = kind_of(first.arbitration_id)
    if kind == "telemetry" and len(can_frames) == 1:
        return decode_telemetry(first)
    if kind != "header":
        raise FrameError(ErrorKind.CAN_ID, f"a frame starts with the header id {HEADER_ID:03X}, got {first}")
    seq, count = decode_header(first)
    if len(can_frames) - 1 != count:
        raise FrameError(ErrorKind.LENGTH, f"header announces {count} commands, {len(can_frames) - 1} follow")
    commands: list[RobotCommand] = []
    for index, can_frame in enumerate(can_frames[1:]):
        if kind_of(can_frame.arbitration_id) != "command":
            raise FrameError(
                ErrorKind.CAN_ID, f"expected a command id, got {can_frame}", f"commands[{index}]"
            )
        command = decode_command(can_frame, f"commands[{index}]")
        if any(c.robot_id == command.robot_id for c in commands):
            raise FrameError(
                ErrorKind.DUPLICATE, f"robot {command.robot_id} twice", f"commands[{index}].robot_id"
            )
        commands.append(command)
    return RadioFrame(seq, tuple(commands))


class CanAssembler:
    """CAN frames in, frames out, for a receiver that sees the whole bus (the base station, a bus monitor).

    A header opens a frame and the announced number of commands completes it; a new header before that
    drops the incomplete frame as ``length``. Telemetry frames come out at once. Errors are counted by kind.
    (A robot needs none of this: it keeps the last header's seq and takes its own command id.)
    """

    def __init__(self) -> None:
        self.errors: Counter[ErrorKind] = Counter()
        self.last_error: FrameError | None = None
        self._open: list[CanFrame] = []
        self._count = 0

    def feed(self, can_frames: Iterable[CanFrame]) -> list[Frame]:
        out: list[Frame] = []
        for can_frame in can_frames:
            try:
                frame = self._feed_one(can_frame)
            except FrameError as error:
                self.errors[error.kind] += 1
                self.last_error = error
                continue
            if frame is not None:
                out.append(frame)
        return out

    def _feed_one(self, can_frame: CanFrame) -> Frame | None:
        kind = kind_of(can_frame.arbitration_id)
        if kind == "telemetry":
            return decode_telemetry(can_frame)
        if kind == "header":
            was_open, self._open = bool(self._open), []
            _, self._count = decode_header(can_frame)
            self._open = [can_frame]
            if was_open:
                raise_after = FrameError(ErrorKind.LENGTH, "a new header before the last frame was complete")
                self.errors[raise_after.kind] += 1
                self.last_error = raise_after
        elif kind == "command":
            if not self._open:
                raise FrameError(ErrorKind.LENGTH, f"a command without a header: {can_frame}")
            self._open.append(can_frame)
        else:
            raise FrameError(ErrorKind.CAN_ID, f"unknown arbitration id {can_frame.arbitration_id:03X}")
        if len(self._open) == self._count + 1:
            frames, self._open = self._open, []
            return decode(frames)
        return None

"""Frames: what the base station sends (``RadioFrame``) and what a robot answers (``TelemetryFrame``).

A frame's payload is ``version, kind, body, CRC-32``; on serial the payload is COBS-stuffed and ends with 0x00
(SPEC.md §4–§5). ``pack``/``unpack`` give and take the payload; ``encode``/``decode`` the serial wire bytes.
Decoding checks in a fixed order (length, CRC, version, kind, count, length, fields, duplicates), so the C and
Python codecs report the same ``ErrorKind`` for the same bytes.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from enum import IntEnum
from itertools import starmap
from typing import Self, TypeVar

from firmware_proto import cobs
from firmware_proto.codegen import fast_init
from firmware_proto.errors import ErrorKind, FrameError
from firmware_proto.fields import COMMAND
from firmware_proto.records import RobotCommand, Telemetry, pack_command, unpack_command, unpack_telemetry

PROTOCOL_VERSION = 1
MAX_COMMANDS = 16
MAX_SEQ = 0xFFFF
CRC_SIZE = 4
COMMANDS_HEADER = 5  # version, kind, seq (u16 LE), count
TELEMETRY_HEADER = 2  # version, kind
MIN_PAYLOAD = COMMANDS_HEADER + CRC_SIZE
MAX_PAYLOAD = COMMANDS_HEADER + MAX_COMMANDS * RobotCommand.SIZE + CRC_SIZE
MAX_WIRE = cobs.encoded_size(MAX_PAYLOAD) + 1  # with the delimiter
_DELIMITER = bytes((cobs.DELIMITER,))


class FrameKind(IntEnum):
    """Byte 1 of every payload."""

    COMMANDS = 1
    TELEMETRY = 2


# The payload falls on byte boundaries around the records, so struct packs a whole frame in one call: the header
# (version, kind, seq, count) and each 8-byte record as a little-endian u64 word (records.pack_command).
_COMMANDS_BODY = tuple(struct.Struct(f"<BBHB{n}Q") for n in range(MAX_COMMANDS + 1))
_RECORD_WORDS = tuple(struct.Struct(f"<{n}Q") for n in range(MAX_COMMANDS + 1))
# A telemetry payload's version and kind bytes, as the low 16 bits of a little-endian int
_TELEMETRY_HEADER_BYTES = PROTOCOL_VERSION | FrameKind.TELEMETRY << 8
_COMMANDS, _TELEMETRY = int(FrameKind.COMMANDS), int(FrameKind.TELEMETRY)  # plain ints: compared per frame
_ROBOT_ID = COMMAND.by_name()["robot_id"]
_ROBOT_ID_BITS = (1 << _ROBOT_ID.width) - 1  # a command word's robot id, its lowest bits (checked below)
_TELEMETRY_PAYLOAD = TELEMETRY_HEADER + Telemetry.SIZE + CRC_SIZE
# CRC-32's residue: crc32(body + crc32(body) as 4 little-endian bytes) is this constant for every body, and no
# other trailer gives it (for a given body the map trailer -> crc32 is one to one), so one CRC over the whole
# payload checks it without cutting the trailer off
_CRC_RESIDUE = 0x2144DF1C
if RobotCommand.SIZE != 8 or TELEMETRY_HEADER + Telemetry.SIZE != 8 or _ROBOT_ID.offset != 0:
    raise RuntimeError(
        "frames: the struct layouts assume 8-byte commands with the robot id first and 6-byte telemetry records"
    )


def crc32(data: bytes) -> int:
    """CRC-32 as in IEEE 802.3 / zlib: poly 0x04C11DB7 reflected, init and xorout 0xFFFFFFFF."""
    return zlib.crc32(data)


def _seal(body: bytes) -> bytes:
    return body + crc32(body).to_bytes(CRC_SIZE, "little")


@fast_init
@dataclass(frozen=True)
class RadioFrame:
    """One control tick for up to 16 robots, stamped with a sequence number the robots echo back."""

    seq: int
    commands: tuple[RobotCommand, ...] = ()

    @classmethod
    def of(cls, seq: int, commands: Iterable[RobotCommand]) -> Self:
        return cls(seq, tuple(commands))

    def pack(self) -> bytes:
        """The payload (version .. CRC); ``FrameError(VALUE)`` naming the field that cannot be encoded."""
        seq, commands = self.seq, self.commands
        if isinstance(seq, bool) or not isinstance(seq, int) or not 0 <= seq <= MAX_SEQ:
            raise FrameError(ErrorKind.VALUE, f"expected an integer 0..{MAX_SEQ}, got {seq!r}", "seq")
        if len(commands) > MAX_COMMANDS:
            raise FrameError(
                ErrorKind.VALUE, f"expected at most {MAX_COMMANDS} commands, got {len(commands)}", "commands"
            )
        words = [pack_command(command) for command in commands]
        if None not in words and len({command.robot_id for command in commands}) == len(commands):
            body = _COMMANDS_BODY[len(commands)].pack(
                PROTOCOL_VERSION, FrameKind.COMMANDS, seq, len(commands), *words
            )
            return _seal(body)
        return self._checked_pack()

    def _checked_pack(self) -> bytes:
        """The general path: each command checked in order, errors naming the command's field."""
        seq, commands = self.seq, self.commands
        parts = [
            bytes((PROTOCOL_VERSION, FrameKind.COMMANDS)),
            seq.to_bytes(2, "little"),
            bytes((len(commands),)),
        ]
        seen: set[int] = set()
        for index, command in enumerate(commands):
            parts.append(command.pack(f"commands[{index}]"))
            if command.robot_id in seen:
                raise FrameError(
                    ErrorKind.VALUE,
                    f"robot {command.robot_id} commanded twice",
                    f"commands[{index}].robot_id",
                )
            seen.add(command.robot_id)
        return _seal(b"".join(parts))

    @classmethod
    def unpack_body(cls, payload: bytes) -> Self:
        """Decode a payload whose CRC, version and kind were already checked (``unpack`` does that)."""
        count = payload[4]
        if count > MAX_COMMANDS:
            raise FrameError(ErrorKind.COUNT, f"robot count {count} above {MAX_COMMANDS}", "count")
        expected = MIN_PAYLOAD + count * RobotCommand.SIZE
        if len(payload) != expected:
            raise FrameError(ErrorKind.LENGTH, f"{count} commands need {expected} bytes, got {len(payload)}")
        seq = payload[2] | payload[3] << 8
        words = _RECORD_WORDS[count].unpack_from(payload, COMMANDS_HEADER)
        values = list(map(unpack_command, words))
        if None not in values and len(set(map(_ROBOT_ID_BITS.__and__, words))) == count:
            return cls(seq, tuple(starmap(RobotCommand, values)))  # type: ignore[arg-type]
        # The general path: records in order, the first range or duplicate error naming its command.
        commands = []
        seen: set[int] = set()
        size = RobotCommand.SIZE
        for index in range(count):
            start = COMMANDS_HEADER + index * size
            command = RobotCommand.unpack(payload[start : start + size], f"commands[{index}]")
            if command.robot_id in seen:
                raise FrameError(
                    ErrorKind.DUPLICATE, f"robot {command.robot_id} twice", f"commands[{index}].robot_id"
                )
            seen.add(command.robot_id)
            commands.append(command)
        return cls(seq, tuple(commands))

    @classmethod
    def unpack(cls, payload: bytes) -> Self:
        return _unpack_as(cls, payload)


@fast_init
@dataclass(frozen=True)
class TelemetryFrame:
    """One robot's ``Telemetry`` in the same checked framing as commands."""

    telemetry: Telemetry

    def pack(self) -> bytes:
        return _seal((self.telemetry.word() << 16 | _TELEMETRY_HEADER_BYTES).to_bytes(8, "little"))

    @classmethod
    def unpack_body(cls, payload: bytes) -> Self:
        expected = TELEMETRY_HEADER + Telemetry.SIZE + CRC_SIZE
        if len(payload) != expected:
            raise FrameError(ErrorKind.LENGTH, f"telemetry needs {expected} bytes, got {len(payload)}")
        return cls(Telemetry.unpack(payload[TELEMETRY_HEADER:-CRC_SIZE]))

    @classmethod
    def unpack(cls, payload: bytes) -> Self:
        return _unpack_as(cls, payload)


Frame = RadioFrame | TelemetryFrame
F = TypeVar("F", bound=Frame)
_KIND_NAMES: dict[type[object], str] = {RadioFrame: "a commands frame", TelemetryFrame: "a telemetry frame"}


def _unpack_as(kind: type[F], payload: bytes) -> F:
    """``unpack`` for a caller that expects one kind: the other kind is a ``FRAME_KIND`` error."""
    frame = unpack(payload)
    if not isinstance(frame, kind):
        raise FrameError(ErrorKind.FRAME_KIND, f"{_KIND_NAMES[type(frame)]}, not {_KIND_NAMES[kind]}", "kind")
    return frame


def unpack(payload: bytes) -> Frame:
    """Check and decode a payload of either kind (SPEC.md §7 gives the order of the checks)."""
    size = len(payload)
    if size < MIN_PAYLOAD:
        raise FrameError(ErrorKind.TRUNCATED, f"{size} bytes, the smallest frame has {MIN_PAYLOAD}")
    if zlib.crc32(payload) != _CRC_RESIDUE:
        body, trailer = payload[:-CRC_SIZE], payload[-CRC_SIZE:]
        raise FrameError(ErrorKind.CRC, f"CRC-32 {crc32(body):08x} != received {trailer[::-1].hex()}")
    if payload[0] != PROTOCOL_VERSION:
        raise FrameError(ErrorKind.VERSION, f"version {payload[0]}, this codec speaks {PROTOCOL_VERSION}")
    kind = payload[1]
    if kind == _TELEMETRY:
        if size == _TELEMETRY_PAYLOAD:  # the common case inline; unpack_body has the general path and errors
            values = unpack_telemetry(int.from_bytes(payload[TELEMETRY_HEADER:-CRC_SIZE], "little"))
            if values is not None:
                return TelemetryFrame(Telemetry(*values))
        return TelemetryFrame.unpack_body(payload)
    if kind == _COMMANDS:
        return RadioFrame.unpack_body(payload)
    raise FrameError(ErrorKind.FRAME_KIND, f"unknown frame kind {kind}", "kind")


def encode(frame: Frame) -> bytes:
    """The serial wire bytes of one frame: COBS(payload) followed by the 0x00 delimiter."""
    return cobs.encode(frame.pack()) + _DELIMITER


def encode_commands(
    seq: int, commands: Sequence[RobotCommand], words: Sequence[int | None] | None = None
) -> bytes:
    """``encode(RadioFrame(seq, commands))`` without building the frame: what a sender does every tick.

    The common case (an int seq in range, at most 16 commands of distinct robots, each on the compiled packer's
    path) goes from the records to the wire bytes in one pass; anything else takes ``RadioFrame.pack``, which
    gives the same bytes or raises the same ``FrameError``. ``words``, when the caller has them, are the
    records' words (``RobotCommand.word()``, ``None`` for one that needs the general path), which are then not
    packed again.
    """
    count = len(commands)
    if seq.__class__ is int and 0 <= seq <= MAX_SEQ and count <= MAX_COMMANDS:
        if words is None or len(words) != count:
            words = list(map(pack_command, commands))
        # the robot id is a word's low 4 bits (fields.COMMAND): distinct ids are distinct low nibbles
        if None not in words and len(set(map(_ROBOT_ID_BITS.__and__, words))) == count:  # type: ignore[arg-type]
            body = _COMMANDS_BODY[count].pack(PROTOCOL_VERSION, _COMMANDS, seq, count, *words)
            return cobs.encode(body + zlib.crc32(body).to_bytes(CRC_SIZE, "little")) + _DELIMITER
    return encode(RadioFrame(seq, tuple(commands)))


def encode_telemetry(words: Iterable[int]) -> bytes:
    """The serial wire bytes of one ``TelemetryFrame`` per record word (``Telemetry.word``), back to back: what
    a base station writes when its robots report at once."""
    wire = []
    for word in words:
        body = (word << 16 | _TELEMETRY_HEADER_BYTES).to_bytes(8, "little")
        wire.append(cobs.encode(body + zlib.crc32(body).to_bytes(CRC_SIZE, "little")))
        wire.append(_DELIMITER)
    return b"".join(wire)


def decode(wire: bytes) -> Frame:
    """Decode exactly one serial frame, delimiter included (``StreamDecoder`` handles a byte stream)."""
    if not wire or wire[-1] != cobs.DELIMITER:
        raise FrameError(ErrorKind.TRUNCATED, "a serial frame ends with its 0x00 delimiter")
    if len(wire) > MAX_WIRE:
        raise FrameError(ErrorKind.OVERSIZED, f"{len(wire)} bytes, the longest frame has {MAX_WIRE}")
    return unpack(cobs.decode(wire[:-1]))

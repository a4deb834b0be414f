"""The codec's one error type, ``FrameError``, and the kinds of rejection a receiver counts.

firmware_proto is read by firmware authors on its own, so it imports nothing of robostack; robostack's radio
adapter converts a ``FrameError`` into its own error tree where it surfaces (``raise ... from``).
"""

from __future__ import annotations

from enum import StrEnum


class ErrorKind(StrEnum):
    """Why a frame was rejected. The string is what ``fwproto decode`` prints as ``{"error": ...}``.

    SPEC.md §7 says what a receiver does with each kind; the streaming decoder counts them separately.
    """

    VALUE = "value"  # encode: NaN, ±inf, out of range, wrong type (``FrameError.field`` names the field)
    HEX = "hex"  # fwproto/CLI: an input line is not an even number of hex digits
    JSON = "json"  # fwproto/CLI: the JSON frame text is not JSON, or not a frame object
    COBS = "cobs"  # serial: the COBS block structure is broken
    TRUNCATED = "truncated"  # shorter than the smallest legal frame, or a serial frame without its delimiter
    LENGTH = "length"  # the length disagrees with what the header announces
    OVERSIZED = "oversized"  # serial: no delimiter within the longest legal frame
    CRC = "crc"  # serial: CRC-32 mismatch
    VERSION = "version"  # unknown protocol version
    FRAME_KIND = "frame_kind"  # unknown frame kind byte
    COUNT = "count"  # robot count above 16
    RANGE = "range"  # a field code outside its declared range, or a reserved bit set
    DUPLICATE = "duplicate"  # two commands for the same robot in one frame
    CAN_ID = "can_id"  # CAN: unknown arbitration id, or id and payload disagree on the robot
    CAN_LENGTH = "can_length"  # CAN: data length code is not the one for that id


class FrameError(ValueError):
    """A frame cannot be encoded or was rejected on decoding.

    ``kind`` says why (an ``ErrorKind``); ``field`` names the offending field (``commands[2].vx``) when there is
    one. Decoders raise nothing else, whatever bytes they are given.
    """

    def __init__(self, kind: ErrorKind, message: str, field: str | None = None) -> None:
        self.kind = kind
        self.field = field
        self.detail = message
        where = f"{field}: " if field else ""
        super().__init__(f"{kind.value}: {where}{message}")

"""Protobuf bytes built by hand from field numbers and wire types, for golden vectors.

These helpers know the wire format (varint, fixed32/64, length-delimited), not our schemas, so a decoder
test built on them does not only check our encoder against our decoder.
"""

from __future__ import annotations

import struct

VARINT, FIXED64, LENGTH, FIXED32 = 0, 1, 2, 5


def varint(value: int) -> bytes:
    out = bytearray()
    value &= (1 << 64) - 1  # negative int64 is sent as its 64-bit two's complement
    while True:
        byte = value & 0x7F
        value >>= 7
        if value:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return bytes(out)


def tag(field: int, wire_type: int) -> bytes:
    return varint(field << 3 | wire_type)


def uint(field: int, value: int) -> bytes:
    return tag(field, VARINT) + varint(value)


def sint(field: int, value: int) -> bytes:
    """A zigzag varint (sint32/sint64)."""
    return tag(field, VARINT) + varint((value << 1) ^ (value >> 63))


def f32(field: int, value: float) -> bytes:
    return tag(field, FIXED32) + struct.pack("<f", value)


def f64(field: int, value: float) -> bytes:
    return tag(field, FIXED64) + struct.pack("<d", value)


def nested(field: int, payload: bytes) -> bytes:
    return tag(field, LENGTH) + varint(len(payload)) + payload


def text(field: int, value: str) -> bytes:
    return nested(field, value.encode())

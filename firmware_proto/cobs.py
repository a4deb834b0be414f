"""Consistent Overhead Byte Stuffing (Cheshire & Baker, 1999): a frame without 0x00 bytes, so 0x00 delimits.

COBS costs at most one byte per 254 and lets a receiver find the next frame boundary after any garbage by
scanning for 0x00, which is why the serial link uses it (SPEC.md §5).
"""

from __future__ import annotations

from firmware_proto.errors import ErrorKind, FrameError

DELIMITER = 0x00
_CODES = tuple(bytes((code,)) for code in range(256))


def encoded_size(size: int) -> int:
    """The longest COBS encoding of ``size`` bytes (without the delimiter)."""
    return size + size // 254 + 1


def encode(data: bytes) -> bytes:
    """Stuff ``data``; the result has no 0x00 byte. The caller appends the delimiter.

    Canonical COBS: a full block (code 0xFF, 254 data bytes) implies no zero after it, and a final full
    block is not followed by an empty one (SPEC.md §5; the C codec produces the same bytes).
    """
    if len(data) < 254:  # every frame of the protocol: no run is long enough for a full block
        parts: list[bytes] = []
        for run in data.split(b"\x00"):
            parts += (_CODES[len(run) + 1], run)
        return b"".join(parts)
    return _encode_blocks(data)


def _encode_blocks(data: bytes) -> bytes:
    """The general encoder: runs of 254 bytes or more become full blocks."""
    out = bytearray()
    chunks = data.split(b"\x00")
    last = len(chunks) - 1
    for index, run in enumerate(chunks):  # the runs of non-zero bytes between zeros
        block = run
        while len(block) >= 254:
            out.append(255)
            out += block[:254]
            block = block[254:]
            if not block and index == last:
                return bytes(out)
        out.append(len(block) + 1)
        out += block
    return bytes(out)


def decode(data: bytes) -> bytes:
    """Unstuff one frame (delimiter already removed); ``FrameError(COBS)`` if the blocks do not add up."""
    size = len(data)
    if size < 255 and DELIMITER not in data:  # every frame of the protocol: no block can be a full one
        # A code byte 255 would need 254 data bytes after it, so here it runs past the end like any bad code: the
        # chain of code bytes is followed alone, each one after the first becoming the 0x00 it stands for.
        out = bytearray(data)
        index = data[0] if size else 0
        while index < size:
            out[index] = DELIMITER
            index += data[index]
        if index == size:
            return bytes(out[1:])
    return _decode_blocks(data)


def _decode_blocks(data: bytes) -> bytes:
    """The general decoder: full blocks, and every error with the byte it is at."""
    out = bytearray()
    index, size = 0, len(data)
    while index < size:
        code = data[index]
        end = index + code
        if code == DELIMITER or end > size:
            raise FrameError(ErrorKind.COBS, f"block at byte {index} runs past the end of the frame")
        block = data[index + 1 : end]
        if DELIMITER in block:
            raise FrameError(ErrorKind.COBS, f"0x00 inside the block at byte {index}")
        out += block
        index = end
        if code != 255 and index < size:
            out.append(DELIMITER)
    return bytes(out)

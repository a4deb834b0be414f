"""``StreamDecoder``: frames out of a serial byte stream, whatever the stream contains.

Bytes arrive in arbitrary chunks: half a frame, three frames, line noise, a frame cut off by a sender reset.
The decoder cuts the stream at every 0x00, decodes each piece, and on any error drops the piece, counts the
error by kind and carries on at the next delimiter. A run of more than ``MAX_WIRE`` bytes without a delimiter
is dropped as ``oversized`` as soon as it is seen, so a stream of garbage costs bounded memory.
"""

from __future__ import annotations

from collections import Counter

from firmware_proto.cobs import DELIMITER, decode
from firmware_proto.errors import ErrorKind, FrameError
from firmware_proto.frames import MAX_WIRE, Frame, unpack


class StreamDecoder:
    """Feed bytes, get decoded frames; errors are counted (``errors``), never raised."""

    def __init__(self) -> None:
        self._buffer = bytearray()
        self._discarding = False  # inside an oversized run: skip up to the next delimiter
        self.errors: Counter[ErrorKind] = Counter()
        self.frames = 0
        self.last_error: FrameError | None = None

    def feed(self, data: bytes) -> list[Frame]:
        """Every complete frame in ``data`` (with what was buffered before); partial frames wait."""
        out: list[Frame] = []
        find = data.find
        start = 0
        while (end := find(DELIMITER, start)) >= 0:
            piece = data[start:end]
            start = end + 1
            if self._discarding:
                self._discarding = False
                continue
            if self._buffer:
                piece = bytes(self._buffer) + piece
                self._buffer.clear()
            if len(piece) >= MAX_WIRE:  # with its delimiter, longer than the longest frame
                self._reject(FrameError(ErrorKind.OVERSIZED, f"{len(piece) + 1} bytes without a delimiter"))
                continue
            if not piece:
                continue  # back-to-back delimiters: an idle line or a sender flushing, not an error
            try:
                frame = unpack(decode(piece))
            except FrameError as error:
                self._reject(error)
                continue
            out.append(frame)
        self.frames += len(out)
        if start < len(data):
            self._keep(data[start:])
        return out

    def _keep(self, tail: bytes) -> None:
        if self._discarding:
            return
        self._buffer += tail
        if len(self._buffer) + 1 > MAX_WIRE:
            self._buffer.clear()
            self._discarding = True
            self._reject(FrameError(ErrorKind.OVERSIZED, f"more than {MAX_WIRE} bytes without a delimiter"))

    def _reject(self, error: FrameError) -> None:
        self.errors[error.kind] += 1
        self.last_error = error

    @property
    def pending(self) -> int:
        """Bytes buffered towards the next frame."""
        return len(self._buffer)

    def reset(self) -> None:
        """Forget a partial frame (e.g. after reopening the port); the counts stay."""
        self._buffer.clear()
        self._discarding = False

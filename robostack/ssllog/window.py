"""A window on a byte stream, addressed by stream offset: what the SSL log reader frames records in.

The reader needs to look ahead (is the next header where this record's size says?) and to scan forward for
the next record after a corrupt stretch, in plain and gzip files alike, without holding the whole file; the
window reads in chunks and forgets what lies behind the reader.
"""

from __future__ import annotations

import re
from collections.abc import Callable

CHUNK = 1 << 20
"""Bytes read at a time: a corrupt size field must not allocate gigabytes at once."""
_OVERLAP = 32  # kept behind a search position, so a match that straddles two chunks is still found


class StreamWindow:
    """The part of the (uncompressed) stream being framed, read in chunks, addressed by stream offset."""

    def __init__(self, read: Callable[[int], bytes], start: int) -> None:
        self._read = read
        self._data = bytearray()
        self._base = start
        self._ended = False

    def fill(self, end: int) -> int:
        """Read until the window reaches stream offset ``end`` or the data ends; the window's end."""
        while self._base + len(self._data) < end and not self._ended:
            part = self._read(CHUNK)
            self._data += part
            self._ended = len(part) < CHUNK
        return self._base + len(self._data)

    def take(self, start: int, size: int) -> bytes:
        self.fill(start + size)
        return bytes(self._data[start - self._base : start - self._base + size])

    def search(self, pattern: re.Pattern[bytes], start: int, end: int | None = None) -> int | None:
        """The stream offset of the first match at or after ``start`` (and ending before ``end``).

        Without ``end`` it reads on as needed and forgets what it searched in vain; with one, it keeps
        everything (the caller still needs what lies before ``start``).
        """
        if end is not None:
            self.fill(end)
            match = pattern.search(self._data, max(start - self._base, 0), max(end - self._base, 0))
            return None if match is None else self._base + match.start()
        while True:
            match = pattern.search(self._data, max(start - self._base, 0))
            if match is not None:
                return self._base + match.start()
            if self._ended:
                return None
            self.release(max(start, self._base + len(self._data)) - _OVERLAP)
            self.fill(self._base + len(self._data) + CHUNK)

    def release(self, before: int) -> None:
        """Forget what lies before stream offset ``before`` (kept until a chunk has accumulated)."""
        drop = before - self._base
        if drop >= CHUNK:
            del self._data[:drop]
            self._base = before

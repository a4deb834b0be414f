"""Read SSL log files: every record in order, filtered by type, salvaging a truncated file.

A recorder killed at the end of a match leaves a file cut inside its last record; gzip files end without
their trailer. The reader yields every whole record before the cut and then reports ``truncated`` (with the
byte offset of the cut) instead of failing, since those records are the match. A file that is not an SSL log
at all fails at once with a ``LogFormatError`` naming the file and what was expected.

One flipped bit in a size field would otherwise misframe everything after it. So a record is believed only
when it *frames*: its type is 0..255, its size at most ``MAX_PAYLOAD`` (a UDP datagram; the index record is
exempt), and the next header, where its size says it starts, is plausible too (or the data ends there). When a
record does not frame, the reader scans forward for the next position where one does and whose time is within
``MAX_TIME_JUMP_NS`` of the last good record (a regular expression finds candidates: the time's top byte near
the last good one's, zero top bytes of the type and the size), skips what lies in between, and counts it
(``gaps``, ``skipped_bytes``); a record hit by the flip is lost, the rest of the file is not. A record that
frames is believed: a wrong size that happens to land exactly on a later header (about one flip in 200 in a
vision log) swallows the records in between.
"""

from __future__ import annotations

import functools
import gzip
import io
import os
import re
import struct
import sys
import zlib
from collections.abc import Iterable, Iterator
from pathlib import Path

from robostack.resources import Resource
from robostack.ssllog.format import (
    FILE_HEADER,
    INDEX_MARKER,
    MAGIC,
    OFFSET,
    RECORD_HEADER,
    VERSION,
    LogFormatError,
    LogRecord,
    MessageType,
    message_type,
    reads_compressed,
)
from robostack.ssllog.window import CHUNK, StreamWindow

MAX_TYPE = 255
"""The largest record type believed (6 are defined; a newer writer may add some)."""
MAX_PAYLOAD = 65_535
"""The largest payload believed, except the index record's: each record is one UDP datagram."""
MAX_TIME_JUMP_NS = 24 * 3600 * 10**9
"""The largest step between two records' times believed (a day: a recorder left running overnight)."""
_INT64 = struct.Struct(">q")


@functools.cache
def _header_pattern(first: int, last: int) -> re.Pattern[bytes]:
    """A candidate header: its time's top byte in ``first..last`` (near the last good record: a stretch of
    zeros is not a candidate at every byte), type 0..255 and size 0..65535 (zero bytes 8..10 and 12..13)."""
    top = b"." if first > last else b"[" + re.escape(bytes([first])) + b"-" + re.escape(bytes([last])) + b"]"
    return re.compile(top + b".{7}\\x00\\x00\\x00.\\x00\\x00", re.DOTALL)


def _near(reference: int) -> re.Pattern[bytes]:
    low, high = (
        max(min(reference + step, 2**63 - 1), -(2**63)) for step in (-MAX_TIME_JUMP_NS, MAX_TIME_JUMP_NS)
    )
    return _header_pattern(_INT64.pack(low)[0], _INT64.pack(high)[0])


class LogReader(Resource):
    """Iterate the records of the SSL log file at ``path`` (``.log`` or ``.log.gz``).

    After iteration, ``records_read`` counts the whole records and ``truncated`` says whether the file ended
    inside one (at byte ``truncated_at`` of the uncompressed stream); ``gaps`` counts the corrupt stretches
    skipped and ``skipped_bytes`` their total length.
    """

    def __init__(self, path: Path | str) -> None:
        self.path = Path(path)
        self.compressed = reads_compressed(self.path)
        self.records_read = 0
        self.truncated = False
        self.truncated_at: int | None = None
        self.gaps = 0
        self.skipped_bytes = 0
        self._last_timestamp_ns: int | None = None
        self._offset = 0  # bytes of the (uncompressed) stream consumed so far
        self._stream_cut = False  # the gzip stream ended without its trailer
        try:
            self._file: io.BufferedIOBase | None = (
                gzip.GzipFile(self.path, "rb") if self.compressed else open(self.path, "rb")  # noqa: SIM115
            )
        except OSError as error:
            raise LogFormatError(self.path, "", "a readable file", error.strerror or str(error)) from error
        try:
            self.version = self._read_file_header()
        except BaseException:
            self.close()
            raise

    def _read_file_header(self) -> int:
        header = self._read(FILE_HEADER.size)
        if len(header) < FILE_HEADER.size or not header.startswith(MAGIC):
            what = "gzip-compressed " if self.compressed else ""
            raise LogFormatError(
                self.path, "header", f"a {what}SSL log file starting with {MAGIC.decode()!r}", header[:12]
            )
        _, version = FILE_HEADER.unpack(header)
        if version != VERSION:
            raise LogFormatError(self.path, "version", f"format version {VERSION}", version)
        return int(version)

    def __iter__(self) -> Iterator[LogRecord]:
        return self.records()

    def records(self, types: Iterable[MessageType | int] | None = None) -> Iterator[LogRecord]:
        """Every whole record from the current position, optionally only those of ``types``.

        Corrupt stretches are skipped and counted (``gaps``, ``skipped_bytes``; see the module docstring).
        """
        wanted = None if types is None else {int(kind) for kind in types}
        self._require_open()
        window = StreamWindow(self._read, self._offset)
        position = self._offset
        while True:
            end = window.fill(position + RECORD_HEADER.size)
            if position == end:
                if self._stream_cut:  # every record is whole, but the gzip trailer is missing
                    self._cut(position)
                return
            if end - position < RECORD_HEADER.size:
                self._cut(position)
                return
            header = window.take(position, RECORD_HEADER.size)
            timestamp_ns, number, size = RECORD_HEADER.unpack(header)
            whole = self._plausible(header) is not None and self._whole(window, position, size)
            if not whole or not self._followed(window, position + RECORD_HEADER.size + size):
                # This header is corrupt, or the next one is: a record that frames before the next header's
                # place says it is this one's size; none, and this record stands.
                reference = self._last_timestamp_ns if self._last_timestamp_ns is not None else timestamp_ns
                limit = position + RECORD_HEADER.size + size if whole else None
                resumed = self._resync(window, position, reference, limit)
                if resumed is not None:
                    self.gaps += 1
                    self.skipped_bytes += resumed - position
                    position = resumed
                    continue
                if not whole:
                    self._end_corrupt(window, position, header)
                    return
            payload = window.take(position + RECORD_HEADER.size, size)
            position += RECORD_HEADER.size + size
            window.release(position)
            if number != MessageType.SSL_INDEX_2021:
                self._last_timestamp_ns = timestamp_ns
            self.records_read += 1
            if wanted is None or number in wanted:
                yield LogRecord(timestamp_ns, message_type(number), payload)

    @staticmethod
    def _plausible(header: bytes) -> int | None:
        """The payload size of a record header that could be real, else ``None``."""
        _, number, size = RECORD_HEADER.unpack(header)
        if not 0 <= number <= MAX_TYPE or size < 0:
            return None
        return size if size <= MAX_PAYLOAD or number == MessageType.SSL_INDEX_2021 else None

    @staticmethod
    def _whole(window: StreamWindow, position: int, size: int) -> bool:
        after = position + RECORD_HEADER.size + size
        return window.fill(after) >= after

    def _followed(self, window: StreamWindow, after: int, strict: bool = False) -> bool:
        """Whether a record ending at ``after`` is followed by a plausible next header, the end of the data,
        or (unless ``strict``) a cut inside the next header."""
        left = window.fill(after + RECORD_HEADER.size) - after
        if left < RECORD_HEADER.size:
            return left == 0 or not strict
        return self._plausible(window.take(after, RECORD_HEADER.size)) is not None

    def _frames(self, window: StreamWindow, position: int, reference: int, strict: bool) -> bool:
        """A record starts at ``position``: plausible, near ``reference`` in time, whole and followed."""
        if window.fill(position + RECORD_HEADER.size) - position < RECORD_HEADER.size:
            return False
        header = window.take(position, RECORD_HEADER.size)
        size = self._plausible(header)
        if size is None:
            return False
        timestamp_ns, number, _ = RECORD_HEADER.unpack(header)
        if number != MessageType.SSL_INDEX_2021 and abs(timestamp_ns - reference) > MAX_TIME_JUMP_NS:
            return False
        after = position + RECORD_HEADER.size + size
        return self._whole(window, position, size) and self._followed(window, after, strict)

    def _resync(self, window: StreamWindow, position: int, reference: int, limit: int | None) -> int | None:
        """The first position after ``position`` (and before ``limit``) where a record frames."""
        # Bounded by a limit, the search must keep the record at ``position``: it may still stand.
        end = None if limit is None else limit + RECORD_HEADER.size
        pattern, start = _near(reference), position + 1
        while (found := window.search(pattern, start, end)) is not None:
            if limit is not None and found >= limit:
                return None
            if self._frames(window, found, reference, strict=limit is not None):
                return found
            start = found + 1
        return None

    def _end_corrupt(self, window: StreamWindow, position: int, header: bytes) -> None:
        """Nothing frames after ``position``: a cut inside a plausible record, or a corrupt tail."""
        size = self._plausible(header)
        if size is not None and not self._whole(window, position, size):
            self._cut(position)
            return
        self.gaps += 1
        self.skipped_bytes += window.fill(sys.maxsize) - position  # the search has read to the end already

    def index(self) -> list[int] | None:
        """The record offsets of an indexed uncompressed file, or ``None`` when it has no index."""
        file = self._require_open()
        if self.compressed:
            return None
        position = file.tell()
        try:
            size = file.seek(0, os.SEEK_END)
            tail = len(INDEX_MARKER) + OFFSET.size
            if size < FILE_HEADER.size + RECORD_HEADER.size + tail:
                return None
            file.seek(size - tail)
            (seek_back,) = OFFSET.unpack(file.read(OFFSET.size))
            if file.read(len(INDEX_MARKER)) != INDEX_MARKER:
                return None
            start = size - seek_back + RECORD_HEADER.size
            count, remainder = divmod(size - tail - start, OFFSET.size)
            if start < FILE_HEADER.size or count < 0 or remainder:
                raise LogFormatError(self.path, "index", "a consistent index record", f"seekBack {seek_back}")
            file.seek(start)
            data = file.read(count * OFFSET.size)
            return [OFFSET.unpack_from(data, at)[0] for at in range(0, len(data), OFFSET.size)]
        finally:
            file.seek(position)

    def record_at(self, offset: int) -> LogRecord:
        """The record at byte ``offset`` (from ``index()``) of an uncompressed file; iteration is not moved."""
        file = self._require_open()
        if self.compressed:
            raise LogFormatError(self.path, "", "an uncompressed file for random access")
        position, consumed = file.tell(), self._offset
        try:
            file.seek(offset)
            header = file.read(RECORD_HEADER.size)
            if len(header) < RECORD_HEADER.size:
                raise LogFormatError(self.path, f"offset {offset}", "a record header")
            timestamp_ns, number, size = RECORD_HEADER.unpack(header)
            payload = self._read(max(size, 0))
            if size < 0 or len(payload) < size:
                raise LogFormatError(self.path, f"offset {offset}", "a whole record")
            return LogRecord(timestamp_ns, message_type(number), payload)
        finally:
            file.seek(position)
            self._offset = consumed

    def _cut(self, at: int) -> None:
        self.truncated = True
        self.truncated_at = at

    def _read(self, size: int) -> bytes:
        """Up to ``size`` bytes; fewer only at the end of the data (a cut gzip stream ends the data too)."""
        file = self._require_open()
        parts: list[bytes] = []
        remaining = size
        while remaining > 0:
            try:
                part = file.read1(min(remaining, CHUNK))  # read1: a cut gzip keeps what it gave
            except (EOFError, zlib.error):  # a gzip stream cut short: its data ends here
                self._stream_cut = True
                break
            except gzip.BadGzipFile as error:
                raise LogFormatError(self.path, "", "a gzip-compressed SSL log file", str(error)) from error
            if not part:
                break
            parts.append(part)
            remaining -= len(part)
            self._offset += len(part)
        return b"".join(parts)

    def _require_open(self) -> io.BufferedIOBase:
        if self._file is None:
            raise ValueError(f"{self.path}: the log reader is closed")
        return self._file

    def _release(self) -> None:
        file, self._file = self._file, None
        if file is not None:
            file.close()

"""Read SSL log files: every record in order, filtered by type, salvaging a truncated file.

A recorder killed at the end of a match leaves a file cut inside its last record; gzip files end without
their trailer. The reader yields every whole record before the cut and then reports ``truncated`` (with the
byte offset of the cut) instead of failing, since those records are the match. A file that is not an SSL log
at all fails at once with a ``LogFormatError`` naming the file and what was expected.
"""

from __future__ import annotations

import gzip
import io
import os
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
    is_compressed,
    message_type,
)

_CHUNK = 1 << 20  # read big payloads in pieces: a corrupt size field must not allocate gigabytes at once


class LogReader(Resource):
    """Iterate the records of the SSL log file at ``path`` (``.log`` or ``.log.gz``).

    After iteration, ``records_read`` counts the whole records and ``truncated`` says whether the file ended
    inside one (at byte ``truncated_at`` of the uncompressed stream).
    """

    def __init__(self, path: Path | str) -> None:
        self.path = Path(path)
        self.compressed = is_compressed(self.path)
        self.records_read = 0
        self.truncated = False
        self.truncated_at: int | None = None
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
        """Every whole record from the current position, optionally only those of ``types``."""
        wanted = None if types is None else {int(kind) for kind in types}
        self._require_open()
        while True:
            start = self._offset
            header = self._read(RECORD_HEADER.size)
            if not header:
                if self._stream_cut:  # every record is whole, but the gzip trailer is missing
                    self._cut(start)
                return
            if len(header) < RECORD_HEADER.size:
                self._cut(start)
                return
            timestamp_ns, number, size = RECORD_HEADER.unpack(header)
            if size < 0:
                raise LogFormatError(self.path, f"record {self.records_read}", "a payload size >= 0", size)
            if wanted is not None and number not in wanted:
                if not self._skip(size):
                    self._cut(start)
                    return
                self.records_read += 1
                continue
            payload = self._read(size)
            if len(payload) < size:
                self._cut(start)
                return
            self.records_read += 1
            yield LogRecord(timestamp_ns, message_type(number), payload)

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
                part = file.read(min(remaining, _CHUNK))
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

    def _skip(self, size: int) -> bool:
        file = self._require_open()
        if not self.compressed:
            here = file.tell()
            end = file.seek(0, os.SEEK_END)
            if here + size > end:
                return False
            file.seek(here + size)
            self._offset += size
            return True
        return len(self._read(size)) == size

    def _require_open(self) -> io.BufferedIOBase:
        if self._file is None:
            raise ValueError(f"{self.path}: the log reader is closed")
        return self._file

    def _release(self) -> None:
        file, self._file = self._file, None
        if file is not None:
            file.close()

"""Reading an MCAP file record by record up to where it was cut: what ``log info`` counts and ``log recover``
rewrites.

A recording killed outright (SIGKILL, a power cut) has no summary and ends inside a record — usually the
chunk that was being written. ``mcap``'s stream reader reads the records in order; here it is asked for whole
chunks (``emit_chunks``), so that the byte offset after each whole top-level record is known, and each chunk
is opened with its CRC checked. The first record that cannot be read (its bytes end early, a chunk's
compressed data is cut, a CRC fails) is the cut: everything before it is kept, everything from it on is not.
A file read to its footer was not cut at all.
"""

from __future__ import annotations

import os
import struct
from collections.abc import Iterator
from dataclasses import dataclass
from typing import IO

from mcap.exceptions import EndOfFile
from mcap.records import Chunk, Footer, McapRecord
from mcap.stream_reader import StreamReader, breakup_chunk

from robostack.errors import ConfigError

MAGIC = b"\x89MCAP0\r\n"
"""How an MCAP file starts (and ends)."""


def require_magic(file: IO[bytes], source: str) -> None:
    """Read the file's first bytes: the MCAP magic (the file is left after it), or a ``ConfigError`` naming
    ``source`` and the bytes found."""
    head = file.read(len(MAGIC))
    if head != MAGIC:
        raise ConfigError(source, "format", "an MCAP file (magic \\x89MCAP0)", head)


@dataclass
class StreamEnd:
    """Where reading stopped: filled in as :func:`records_until_cut` goes.

    ``whole_until``: the byte offset after the last whole top-level record (the salvage ends there);
    ``size``: the file's length; ``finished``: the footer was read; ``reason``: why reading stopped early.
    """

    size: int = 0
    whole_until: int = 0
    finished: bool = False
    reason: str = ""

    @property
    def lost_bytes(self) -> int:
        """Bytes after the last whole record: the record being written when the file was cut."""
        return 0 if self.finished else self.size - self.whole_until


def records_until_cut(file: IO[bytes], end: StreamEnd) -> Iterator[McapRecord]:
    """Every record of ``file`` (from its start) up to the cut, chunks opened into their records.

    ``end`` says, once the iterator is exhausted, where and why it stopped.
    """
    end.size = file.seek(0, os.SEEK_END)
    file.seek(0)
    end.whole_until = len(MAGIC) if file.read(len(MAGIC)) == MAGIC else 0  # kept, though not a record
    file.seek(0)
    # A corrupt length must not make the reader allocate more than the file holds.
    reader = StreamReader(file, skip_magic=False, emit_chunks=True, record_size_limit=max(end.size, 1))
    records = reader.records
    while True:
        try:
            record = next(records)
            inner = breakup_chunk(record, validate_crc=True) if isinstance(record, Chunk) else [record]
        except StopIteration:
            end.whole_until = file.tell()
            return
        except Exception as error:  # whatever the reader fails on is unreadable from there: the cut
            whole = end.whole_until == end.size  # nothing after the last whole record
            end.reason = (
                "the file ends where a record would begin, with no summary or footer"
                if whole
                else _reason(error)
            )
            return
        end.whole_until = file.tell()
        yield from inner
        if isinstance(record, Footer):
            end.finished = True


def _reason(error: Exception) -> str:
    """Why reading stopped, for a person: the usual cuts in words, anything else as the reader said it."""
    if isinstance(error, EndOfFile):
        return "the file ends inside a record"
    if isinstance(error, struct.error):
        return "the file ends inside a record's header"
    return f"{type(error).__name__}: {error}" if str(error) else type(error).__name__

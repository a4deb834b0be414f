"""The bytes of an SSL log file (shared/reference/ssl_protocols.md §4): header, records, index.

Everything is big-endian. The file starts with ``SSL_LOG_FILE`` and an int32 version (1); each record is an
int64 receive time in nanoseconds, an int32 message type, an int32 payload size and the payload. An indexed
file (ssl-go-tools' ``ssl-log-indexer``) ends with one more record of type 6 whose payload lists the offsets of
all earlier records, then its own size, then ``INDEXED``. A name ending in ``gz`` means the whole file is
gzip-compressed.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from enum import IntEnum
from pathlib import Path

from robostack.errors import ConfigError

MAGIC = b"SSL_LOG_FILE"
GZIP_MAGIC = b"\x1f\x8b"
"""How a gzip stream starts (RFC 1952): a ``.log.gz`` under another name."""
VERSION = 1
FILE_HEADER = struct.Struct(">12si")
RECORD_HEADER = struct.Struct(">qii")
OFFSET = struct.Struct(">q")
INDEX_MARKER = b"INDEXED"


class MessageType(IntEnum):
    """Record types, with the names ``robostack log info --json`` uses (``log_name``)."""

    BLANK = 0
    UNKNOWN = 1
    SSL_VISION_2010 = 2  # RoboCup2014Legacy.Wrapper.SSL_WrapperPacket (port 10005)
    SSL_REFBOX_2013 = 3  # Referee
    SSL_VISION_2014 = 4  # SSL_WrapperPacket
    SSL_VISION_TRACKER_2020 = 5  # TrackerWrapperPacket
    SSL_INDEX_2021 = 6  # the index record at the end of an indexed file

    @property
    def log_name(self) -> str:
        return _LOG_NAMES[self]


_LOG_NAMES = {
    MessageType.BLANK: "blank",
    MessageType.UNKNOWN: "unknown",
    MessageType.SSL_VISION_2010: "vision2010",
    MessageType.SSL_REFBOX_2013: "refbox2013",
    MessageType.SSL_VISION_2014: "vision2014",
    MessageType.SSL_VISION_TRACKER_2020: "vision_tracker2020",
    MessageType.SSL_INDEX_2021: "index",
}


class LogFormatError(ConfigError):
    """The file is not an SSL log file, or not one we can read; the message names the file and the problem."""

    def __init__(self, path: Path | str, key: str, expected: str, got: object = None) -> None:
        super().__init__(str(path), key, expected, got)


@dataclass(frozen=True, slots=True)
class LogRecord:
    """One record: receive time (ns, Unix, the recorder's clock), type, and the datagram exactly as received.

    ``type`` is a ``MessageType``, or the plain number for a type newer than this reader.
    """

    timestamp_ns: int
    type: MessageType | int
    payload: bytes

    def pack_header(self) -> bytes:
        return RECORD_HEADER.pack(self.timestamp_ns, int(self.type), len(self.payload))


def message_type(number: int) -> MessageType | int:
    return MessageType(number) if number in MessageType._value2member_map_ else number


def is_compressed(path: Path | str) -> bool:
    """ssl-go-tools decides by the name: anything ending in ``gz`` is gzip-compressed."""
    return str(path).endswith("gz")


def compressed_by_content(path: Path | str) -> bool | None:
    """What the file's first bytes say: ``True`` gzip's magic, ``False`` the plain log's ``SSL_LOG_FILE``,
    ``None`` neither (empty, garbled, another format, or unreadable: its reader reports that when it opens it)."""
    try:
        with open(path, "rb") as file:
            head = file.read(len(MAGIC))
    except OSError:
        return None
    if head.startswith(GZIP_MAGIC):
        return True
    return False if head.startswith(MAGIC) else None


def reads_compressed(path: Path | str) -> bool:
    """Is the file at ``path`` gzip-compressed? By its content when that says (:func:`compressed_by_content`),
    so that a renamed file still reads; by the name (:func:`is_compressed`) otherwise, so that an empty,
    garbled or unreadable file is reported as the format its name says."""
    by_content = compressed_by_content(path)
    return is_compressed(path) if by_content is None else by_content


def index_payload(offsets: list[int]) -> bytes:
    """The payload of the index record for records at ``offsets`` (§4.4)."""
    seek_back = RECORD_HEADER.size + OFFSET.size * len(offsets) + OFFSET.size + len(INDEX_MARKER)
    return b"".join(OFFSET.pack(offset) for offset in offsets) + OFFSET.pack(seek_back) + INDEX_MARKER

"""Write SSL log files that ssl-go-tools and ssl-logtools read: plain, gzip (by name), optionally indexed."""

from __future__ import annotations

import gzip
import io
from pathlib import Path

from robostack.errors import ConfigError
from robostack.resources import Resource
from robostack.ssllog.format import (
    FILE_HEADER,
    MAGIC,
    RECORD_HEADER,
    VERSION,
    LogRecord,
    MessageType,
    index_payload,
    is_compressed,
)

_INT32_MAX = 2**31 - 1


class LogWriter(Resource):
    """Append records to a new SSL log file at ``path``; ``index=True`` adds the ssl-go-tools index on close.

    A name ending in ``gz`` writes gzip. The index exists only for uncompressed files (a reader cannot seek in
    gzip), so asking for both is a mistake reported at once.
    """

    def __init__(self, path: Path | str, *, index: bool = False) -> None:
        self.path = Path(path)
        if index and is_compressed(self.path):
            raise ConfigError(str(self.path), "index", "an uncompressed .log file (gzip cannot be indexed)")
        self._index = index
        self._offsets: list[int] = []
        self._position = FILE_HEADER.size
        file: io.BufferedIOBase = (
            gzip.GzipFile(self.path, "wb") if is_compressed(self.path) else open(self.path, "wb")  # noqa: SIM115
        )
        file.write(FILE_HEADER.pack(MAGIC, VERSION))
        self._file: io.BufferedIOBase | None = file

    def write(self, timestamp_ns: int, type: MessageType | int, payload: bytes) -> None:
        """Append one record; ``payload`` is the datagram exactly as it came off the wire."""
        self.write_record(LogRecord(timestamp_ns, type, payload))

    def write_record(self, record: LogRecord) -> None:
        if self._file is None:
            raise ValueError(f"{self.path}: the log writer is closed")
        if len(record.payload) > _INT32_MAX:
            raise ValueError(f"{self.path}: a record payload is limited to {_INT32_MAX} bytes")
        self._offsets.append(self._position)
        self._file.write(record.pack_header())
        self._file.write(record.payload)
        self._position += RECORD_HEADER.size + len(record.payload)

    def _release(self) -> None:
        """Finish the file (writing the index if asked)."""
        file, self._file = self._file, None
        if file is None:
            return
        try:
            if self._index:
                payload = index_payload(self._offsets)
                file.write(LogRecord(0, MessageType.SSL_INDEX_2021, payload).pack_header() + payload)
        finally:
            file.close()

"""``robostack log convert FILE.log -o FILE.mcap``: an official SSL log as a recording of our own.

The datagrams go to the channels the recorder writes, with the same schemas (:mod:`.schemas`), so that
whatever reads our recordings (``log info``, replay, analysis, Foxglove) reads competition logs too:

- vision 2014 (type 4) → ``/vision/wrapper``; Referee (type 3) → ``/referee``;
- vision 2010 (type 2, the legacy wrapper) → ``/vision/wrapper`` when it carries no geometry (its bytes are
  then a modern wrapper: the detection frame is the same message at the same field), else
  ``/vision/legacy`` with the legacy schema — nothing is re-encoded;
- a record that says ``MessageUnknown`` (type 1) is settled as ssl-go-tools does (``guess_type``);
- every other record (tracker packets, blank records, the index, types newer than the reader) has no
  channel: it is counted by kind and reported, not written.

The log time (and publish time) of each message is the record's receive time, in ns (a negative time is 0,
as the recorder clamps an absurd one). The reader's salvage carries over: a truncated file is converted up
to the cut, and corrupt stretches are skipped and reported (``gaps``, ``skipped_bytes``). The output is
written in one pass in the log's order; the same log gives the same bytes.
"""

from __future__ import annotations

import os
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from google.protobuf.message import DecodeError
from mcap.writer import CompressionType, Writer

from robostack.proto import ssl_vision_wrapper_legacy_pb2 as legacy_wrapper_pb2
from robostack.recording import schemas
from robostack.recording.output import write_output
from robostack.recording.recorder import CHUNK_SIZE, PROFILE
from robostack.recording.schemas import ChannelSpec
from robostack.ssllog import LogReader, LogRecord, MessageType
from robostack.ssllog.payloads import guess_type

LIBRARY = "robostack log convert"
METADATA = "robostack.convert"  # the metadata record naming the source log


@dataclass
class Conversion:
    """What ``convert`` wrote (messages per topic) and what it could not (records per kind, corrupt bytes)."""

    source: str
    output: str
    records: int = 0
    messages: Counter[str] = field(default_factory=Counter)
    without_channel: Counter[str] = field(default_factory=Counter)
    guessed: int = 0  # type-1 records whose type was settled by parsing (then counted as that type)
    gaps: int = 0
    skipped_bytes: int = 0
    truncated_at: int | None = None
    start_ns: int | None = None
    end_ns: int | None = None

    @property
    def total(self) -> int:
        return sum(self.messages.values())

    @property
    def duration_s(self) -> float:
        if self.start_ns is None or self.end_ns is None:
            return 0.0
        return round((self.end_ns - self.start_ns) / 1e9, 9)

    def as_json(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "output": self.output,
            "records": self.records,
            "messages": self.total,
            "duration_s": self.duration_s,
            "topics": dict(sorted(self.messages.items())),
            "without_channel": dict(sorted(self.without_channel.items())),
            "guessed": self.guessed,
            "skipped": {"gaps": self.gaps, "bytes": self.skipped_bytes},
            "truncated_at": self.truncated_at,
        }


def convert(source: str | Path, output: str | Path) -> Conversion:
    """Convert the SSL log ``source`` into the MCAP file ``output``; ``ConfigError`` naming the file that
    cannot be used (not an SSL log, not readable, ``output`` not writable)."""
    source, output = str(source), str(output)
    with LogReader(source) as reader:  # LogFormatError (a ConfigError) names the file
        conversion = Conversion(source, output)
        write_output(source, output, lambda out: _write(reader, out, conversion), "the log converted")
    return conversion


def _write(reader: LogReader, out: IO[bytes], conversion: Conversion) -> None:
    writer = Writer(out, chunk_size=CHUNK_SIZE, compression=CompressionType.ZSTD)
    writer.start(profile=PROFILE, library=LIBRARY)
    writer.add_metadata(METADATA, {"source": os.path.basename(conversion.source), "format": "SSL log v1"})
    channels = _Channels(writer)
    for record in reader:
        spec = _channel_of(record, conversion)
        if spec is None:
            continue
        log_time = max(record.timestamp_ns, 0)
        writer.add_message(channels.of(spec), log_time, record.payload, log_time)
        conversion.messages[spec.topic] += 1
        start, end = conversion.start_ns, conversion.end_ns
        conversion.start_ns = log_time if start is None else min(start, log_time)
        conversion.end_ns = log_time if end is None else max(end, log_time)
    conversion.records = reader.records_read
    conversion.gaps, conversion.skipped_bytes = reader.gaps, reader.skipped_bytes
    conversion.truncated_at = reader.truncated_at if reader.truncated else None
    writer.finish()  # type: ignore[no-untyped-call]


class _Channels:
    """The output's channels, registered when their first message comes (a log without Referee records has
    no ``/referee`` channel), each schema once."""

    def __init__(self, writer: Writer) -> None:
        self._writer = writer
        self._ids: dict[str, int] = {}

    def of(self, spec: ChannelSpec) -> int:
        channel = self._ids.get(spec.topic)
        if channel is None:
            schema = self._writer.register_schema(spec.schema_name, spec.schema_encoding, spec.schema_data)
            channel = self._ids[spec.topic] = self._writer.register_channel(
                spec.topic, spec.message_encoding, schema
            )
        return channel


def _channel_of(record: LogRecord, conversion: Conversion) -> ChannelSpec | None:
    """The channel ``record`` goes to; ``None`` (counted in ``without_channel``) when it has none."""
    kind = record.type
    if kind is MessageType.UNKNOWN:
        guessed = guess_type(record.payload)
        if guessed is not None:
            conversion.guessed += 1
            kind = guessed
    if kind is MessageType.SSL_VISION_2014:
        return schemas.channels()[schemas.VISION]
    if kind is MessageType.SSL_REFBOX_2013:
        return schemas.channels()[schemas.REFEREE]
    if kind is MessageType.SSL_VISION_2010:
        return (
            schemas.legacy_vision()
            if _has_legacy_geometry(record.payload)
            else schemas.channels()[schemas.VISION]
        )
    name = kind.log_name if isinstance(kind, MessageType) else f"type {kind}"
    conversion.without_channel[name] += 1
    return None


def _has_legacy_geometry(payload: bytes) -> bool:
    """Whether a legacy wrapper carries a geometry (or does not parse: then it stays as logged, legacy)."""
    packet = legacy_wrapper_pb2.SSL_WrapperPacket()
    try:
        packet.MergeFromString(payload)
    except DecodeError:
        return True
    return packet.HasField("geometry")

"""``robostack log recover BROKEN.mcap -o FIXED.mcap``: a recording cut by a kill, rewritten as a finished file.

The recorder finishes a chunk every 0.5 s of the stack's clock, so a killed recording is every chunk before
the cut and part of one more. :func:`~robostack.recording.salvage.records_until_cut` reads the whole ones;
this module writes every schema, channel, message (log time, publish time, sequence and bytes unchanged),
metadata and attachment into a new file with ``mcap``'s ``Writer``, which adds the index and the summary an
indexed reader needs. Ids are renumbered in order of appearance (the writer assigns them); what they name is
unchanged. The same input gives the same bytes.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mcap.records import Attachment, Channel, Header, Message, Metadata, Schema
from mcap.writer import CompressionType, Writer

from robostack.errors import ConfigError
from robostack.recording.output import write_output
from robostack.recording.recorder import CHUNK_SIZE, PROFILE
from robostack.recording.salvage import StreamEnd, records_until_cut, require_magic

LIBRARY = "robostack log recover"


@dataclass
class Recovery:
    """What was salvaged from ``source`` into ``output``: messages per topic, and where the source ended."""

    source: str
    output: str
    end: StreamEnd = field(default_factory=StreamEnd)
    messages: Counter[str] = field(default_factory=Counter)
    schemas: int = 0
    channels: int = 0
    metadata: int = 0
    attachments: int = 0
    orphans: int = 0  # messages whose channel was not read (cannot happen in a file the recorder wrote)
    start_ns: int | None = None
    end_ns: int | None = None

    @property
    def total(self) -> int:
        return sum(self.messages.values())

    def as_json(self) -> dict[str, Any]:
        return {
            "source": self.source,
            "output": self.output,
            "finished": self.end.finished,  # the source's, as source_finished says (the output always is)
            "source_finished": self.end.finished,
            "size": self.end.size,
            "salvaged_bytes": self.end.whole_until,
            "lost_bytes": self.end.lost_bytes,
            "cut": self.end.reason or None,
            "messages": self.total,
            "schemas": self.schemas,
            "channels": self.channels,
            "metadata": self.metadata,
            "attachments": self.attachments,
            "orphans": self.orphans,
            "duration_s": _duration(self.start_ns, self.end_ns),
            "topics": dict(sorted(self.messages.items())),
        }


def _duration(start: int | None, end: int | None) -> float:
    return round((end - start) / 1e9, 9) if start is not None and end is not None else 0.0


def recover(source: str | Path, output: str | Path) -> Recovery:
    """Salvage ``source`` into ``output``; ``ConfigError`` naming the file when either cannot be used."""
    source, output = str(source), str(output)
    try:
        file = open(source, "rb")  # noqa: SIM115 - closed below, after the checks that name the file
    except OSError as error:
        raise ConfigError(source, "file", "a readable MCAP file", error.strerror or str(error)) from error
    with file:
        require_magic(file, source)
        recovery = Recovery(source, output)
        write_output(source, output, lambda out: _rewrite(file, out, recovery), "the one recovered")
    return recovery


def _rewrite(file: Any, out: Any, recovery: Recovery) -> None:
    writer = Writer(out, chunk_size=CHUNK_SIZE, compression=CompressionType.ZSTD)
    schema_ids: dict[int, int] = {0: 0}  # 0: no schema
    channel_ids: dict[int, int] = {}
    topics: dict[int, str] = {}
    started = False
    for record in records_until_cut(file, recovery.end):
        if isinstance(record, Header):
            writer.start(profile=record.profile or PROFILE, library=LIBRARY)
            started = True
            continue
        if not started:  # a header is the first record of any file; without it, ours
            writer.start(profile=PROFILE, library=LIBRARY)
            started = True
        if isinstance(record, Message):
            channel = channel_ids.get(record.channel_id)
            if channel is None:
                recovery.orphans += 1
                continue
            writer.add_message(channel, record.log_time, record.data, record.publish_time, record.sequence)
            recovery.messages[topics[record.channel_id]] += 1
            start, end = recovery.start_ns, recovery.end_ns
            recovery.start_ns = record.log_time if start is None else min(start, record.log_time)
            recovery.end_ns = record.log_time if end is None else max(end, record.log_time)
        elif isinstance(record, Schema) and record.id not in schema_ids:
            schema_ids[record.id] = writer.register_schema(record.name, record.encoding, record.data)
            recovery.schemas += 1
        elif isinstance(record, Channel) and record.id not in channel_ids:
            schema = schema_ids.get(record.schema_id, 0)
            channel_ids[record.id] = writer.register_channel(
                record.topic, record.message_encoding, schema, dict(record.metadata)
            )
            topics[record.id] = record.topic
            recovery.messages[record.topic] += 0  # a channel with no message is listed too
            recovery.channels += 1
        elif isinstance(record, Metadata):
            writer.add_metadata(record.name, dict(record.metadata))
            recovery.metadata += 1
        elif isinstance(record, Attachment):
            writer.add_attachment(
                record.create_time, record.log_time, record.name, record.media_type, record.data
            )
            recovery.attachments += 1
    if not started:
        writer.start(profile=PROFILE, library=LIBRARY)
    writer.finish()  # type: ignore[no-untyped-call]

"""What a recording holds (``robostack log info FILE.mcap``): duration, channels with their schemas and counts.

A finished file answers from its summary section (statistics, channels, schemas) without reading a message;
a file that was never finished (the process was killed) has none, so its records are read in order up to the
cut and counted, and the summary says so (``finished`` false). The reader side only: it imports nothing of
the recorder.
"""

from __future__ import annotations

import struct
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Schema

from robostack.errors import ConfigError
from robostack.recording.salvage import MAGIC, StreamEnd, records_until_cut, require_magic


def is_mcap(path: str | Path) -> bool:
    """Does the file start with the MCAP magic? (False for a file that cannot be read: the caller reports it.)"""
    try:
        with open(path, "rb") as file:
            return file.read(len(MAGIC)) == MAGIC
    except OSError:
        return False


@dataclass(frozen=True)
class ChannelInfo:
    topic: str
    message_encoding: str
    schema_name: str
    schema_encoding: str
    messages: int


@dataclass(frozen=True)
class RecordingSummary:
    """``start_ns`` / ``end_ns``: the first and last log time; ``finished``: the file has its summary."""

    messages: int
    start_ns: int
    end_ns: int
    channels: tuple[ChannelInfo, ...]
    finished: bool
    profile: str = ""

    @property
    def duration_s(self) -> float:
        return (self.end_ns - self.start_ns) / 1e9 if self.messages else 0.0

    def as_json(self) -> dict[str, Any]:
        return {
            "format": "mcap",
            "finished": self.finished,
            "duration_s": round(self.duration_s, 9),
            "start_s": self.start_ns / 1e9,
            "messages": self.messages,
            "channels": [
                {
                    "topic": channel.topic,
                    "messages": channel.messages,
                    "message_encoding": channel.message_encoding,
                    "schema": channel.schema_name,
                    "schema_encoding": channel.schema_encoding,
                }
                for channel in self.channels
            ],
        }


def summarize(path: str | Path) -> RecordingSummary:
    """The summary of the recording at ``path``; ``ConfigError`` naming the file when it is no MCAP file."""
    try:
        with open(path, "rb") as file:
            require_magic(file, str(path))
            file.seek(0)
            try:
                summary = make_reader(file).get_summary()
            except (McapError, struct.error):  # a footer that points nowhere: read it as unfinished
                summary = None
            except OSError:  # shorter than a footer (the magic alone): the seek to it fails; unfinished too
                summary = None
            if summary is not None and summary.statistics is not None:
                return _from_summary(summary)
            file.seek(0)
            return _by_reading(file)
    except OSError as error:
        raise ConfigError(str(path), "file", "a readable MCAP file", error.strerror or str(error)) from error


def _info(channel: Channel, schemas: dict[int, Schema], count: int) -> ChannelInfo:
    schema = schemas.get(channel.schema_id)
    return ChannelInfo(
        channel.topic,
        channel.message_encoding,
        schema.name if schema else "",
        schema.encoding if schema else "",
        count,
    )


def _by_topic(infos: Iterable[ChannelInfo]) -> tuple[ChannelInfo, ...]:
    return tuple(sorted(infos, key=lambda info: info.topic))


def _from_summary(summary: Any) -> RecordingSummary:
    statistics = summary.statistics
    counts = statistics.channel_message_counts
    infos = _by_topic(
        _info(channel, summary.schemas, counts.get(channel_id, 0))
        for channel_id, channel in summary.channels.items()
    )
    return RecordingSummary(
        statistics.message_count, statistics.message_start_time, statistics.message_end_time, infos, True
    )


def _by_reading(file: IO[bytes]) -> RecordingSummary:
    """Count an unfinished file's messages record by record, up to where it was cut."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    counts: Counter[int] = Counter()
    start = end = None
    for record in records_until_cut(file, StreamEnd()):
        if isinstance(record, Message):
            counts[record.channel_id] += 1
            start = record.log_time if start is None else min(start, record.log_time)
            end = record.log_time if end is None else max(end, record.log_time)
        elif isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
    infos = (_info(channel, schemas, counts[channel_id]) for channel_id, channel in channels.items())
    return RecordingSummary(sum(counts.values()), start or 0, end or 0, _by_topic(infos), False)

"""What ``robostack log info`` reports: duration, message counts by type, team names seen."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from google.protobuf.message import DecodeError as ProtobufDecodeError

from robostack.proto import ssl_gc_referee_message_pb2 as referee_pb2
from robostack.proto import wire_text
from robostack.ssllog.format import MessageType
from robostack.ssllog.reader import LogReader

NS = 1e9


@dataclass(frozen=True, slots=True)
class LogSummary:
    """``duration_s`` runs from the first to the last record's timestamp, the index record excluded.

    ``messages`` maps every type name (``MessageType.log_name``) to its count, zeros included; a type number
    newer than this reader counts as ``unknown``. ``teams`` lists the team names the Referee records carried,
    in order of first appearance.
    """

    duration_s: float
    messages: dict[str, int]
    teams: tuple[str, ...]
    records: int
    truncated: bool = False
    truncated_at: int | None = None
    first_timestamp_ns: int | None = None
    last_timestamp_ns: int | None = None
    undecodable_referee: int = 0
    gaps: int = 0
    skipped_bytes: int = 0

    def as_json(self) -> dict[str, object]:
        """The keys promised to scripts: ``duration_s``, ``messages``, ``teams``; and ``skipped`` (corrupt
        stretches the reader resynchronised over: ``gaps`` and ``bytes``) only when there were any."""
        result: dict[str, object] = {
            "duration_s": self.duration_s,
            "messages": dict(self.messages),
            "teams": list(self.teams),
        }
        if self.gaps:
            result["skipped"] = {"gaps": self.gaps, "bytes": self.skipped_bytes}
        return result


def summarize(reader: LogReader) -> LogSummary:
    counts: Counter[str] = Counter({kind.log_name: 0 for kind in MessageType})
    teams: dict[str, None] = {}
    first: int | None = None
    last: int | None = None
    undecodable = 0
    for record in reader:
        kind = record.type
        counts[kind.log_name if isinstance(kind, MessageType) else MessageType.UNKNOWN.log_name] += 1
        if kind is MessageType.SSL_INDEX_2021:
            continue
        first = record.timestamp_ns if first is None else min(first, record.timestamp_ns)
        last = record.timestamp_ns if last is None else max(last, record.timestamp_ns)
        if kind is MessageType.SSL_REFBOX_2013:
            names = _team_names(record.payload)
            if names is None:
                undecodable += 1
            for name in names or ():
                teams.setdefault(name)
    return LogSummary(
        duration_s=(last - first) / NS if first is not None and last is not None else 0.0,
        messages=dict(counts),
        teams=tuple(teams),
        records=reader.records_read,
        truncated=reader.truncated,
        truncated_at=reader.truncated_at,
        first_timestamp_ns=first,
        last_timestamp_ns=last,
        undecodable_referee=undecodable,
        gaps=reader.gaps,
        skipped_bytes=reader.skipped_bytes,
    )


def _team_names(payload: bytes) -> tuple[str, ...] | None:
    """The non-empty team names of a Referee payload; lenient (a log is read for what it has)."""
    message = referee_pb2.Referee()
    try:
        message.ParseFromString(payload)
    except ProtobufDecodeError:
        return None
    names = []
    for side in ("yellow", "blue"):
        if message.HasField(side):
            name, _ = wire_text(getattr(message, side).name)  # not UTF-8: shown with U+FFFD
            if name:
                names.append(name)
    return tuple(names)

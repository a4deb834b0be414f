"""Which protobuf message each record type carries, for tools that convert logs (``log convert`` → MCAP).

The reader hands out raw payloads; this table names their schemas, and ``guess_type`` settles the records
that say ``MessageUnknown`` (type 1) the way ssl-go-tools does: by trying to parse them.
"""

from __future__ import annotations

from google.protobuf import unknown_fields
from google.protobuf.message import DecodeError, Message

from robostack.proto import (
    ssl_gc_referee_message_pb2,
    ssl_vision_wrapper_legacy_pb2,
    ssl_vision_wrapper_pb2,
    ssl_vision_wrapper_tracked_pb2,
)
from robostack.proto.legacy import looks_legacy
from robostack.ssllog.format import MessageType

SCHEMAS: dict[MessageType, type[Message]] = {
    MessageType.SSL_VISION_2010: ssl_vision_wrapper_legacy_pb2.SSL_WrapperPacket,
    MessageType.SSL_REFBOX_2013: ssl_gc_referee_message_pb2.Referee,
    MessageType.SSL_VISION_2014: ssl_vision_wrapper_pb2.SSL_WrapperPacket,
    MessageType.SSL_VISION_TRACKER_2020: ssl_vision_wrapper_tracked_pb2.TrackerWrapperPacket,
}

# The strictest schemas first: Referee's required fields and a detection frame's required fields rarely hold
# by chance, while a tracker packet's only required field is a string, which any length-delimited bytes are.
_GUESS_ORDER = (
    MessageType.SSL_REFBOX_2013,
    MessageType.SSL_VISION_2014,
    MessageType.SSL_VISION_2010,
    MessageType.SSL_VISION_TRACKER_2020,
)


def parse_payload(kind: MessageType | int, payload: bytes) -> Message | None:
    """The payload parsed with the schema of ``kind``; ``None`` when it has none or does not parse whole."""
    schema = SCHEMAS.get(MessageType(kind)) if kind in MessageType._value2member_map_ else None
    if schema is None:
        return None
    message = schema()
    try:
        message.ParseFromString(payload)
    except DecodeError:
        return None
    return message if message.IsInitialized() else None


def guess_type(payload: bytes) -> MessageType | None:
    """The first schema that parses ``payload`` completely, with no unknown top-level fields."""
    for kind in _GUESS_ORDER:
        message = parse_payload(kind, payload)
        if message is None or not message.ListFields() or len(unknown_fields.UnknownFieldSet(message)):
            continue
        if isinstance(message, ssl_vision_wrapper_pb2.SSL_WrapperPacket) and (
            message.HasField("geometry") and looks_legacy(message.geometry)
        ):
            continue
        return kind
    return None

"""The channels of a robostack recording and the schemas that let any MCAP tool read them.

Two kinds of channel:

- the SSL datagrams exactly as received (``/vision/wrapper``, ``/referee``): message encoding ``protobuf``,
  the schema a ``FileDescriptorSet`` built from the generated modules' ``DESCRIPTOR`` (the file and every
  file it imports), as the MCAP well-known encodings ask;
- everything the stack made of them (``/radio/tx``, ``/radio/rx``, ``/radio/link``, ``/world``, ``/decisions``,
  ``/diagnostics``, ``/config``): message encoding ``json``, schema encoding ``jsonschema`` with a real JSON
  schema per channel. The radio frames are the wire bytes in base64 (``contentEncoding``), so they stay exact;
- ``/foxglove/scene``: ``foxglove.SceneUpdate`` (protobuf, foxglove-schemas-protobuf), for Foxglove's 3D panel.

A :class:`ChannelSpec` names a channel by its topic *suffix*; a recorder of one team puts it under the team's
prefix (``/yellow`` + ``/world``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from typing import Any

from foxglove_schemas_protobuf import SceneUpdate_pb2
from google.protobuf import descriptor_pb2
from google.protobuf.descriptor import FileDescriptor

from robostack.proto import ssl_gc_referee_message_pb2, ssl_vision_wrapper_legacy_pb2, ssl_vision_wrapper_pb2

JSON_SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"


@dataclass(frozen=True)
class ChannelSpec:
    """A topic suffix with its message encoding and schema (name, encoding, data)."""

    topic: str
    message_encoding: str
    schema_name: str
    schema_encoding: str
    schema_data: bytes


def file_descriptor_set(file: FileDescriptor) -> bytes:
    """``file`` and everything it imports, dependencies first, as a serialized ``FileDescriptorSet``."""
    ordered: list[FileDescriptor] = []
    seen: set[str] = set()

    def visit(current: FileDescriptor) -> None:
        if current.name in seen:
            return
        seen.add(current.name)
        for dependency in current.dependencies:
            visit(dependency)
        ordered.append(current)

    visit(file)
    descriptors = descriptor_pb2.FileDescriptorSet()
    for current in ordered:
        current.CopyToProto(descriptors.file.add())
    return descriptors.SerializeToString()


def _protobuf(topic: str, file: FileDescriptor, message: str) -> ChannelSpec:
    full_name = file.message_types_by_name[message].full_name
    return ChannelSpec(topic, "protobuf", full_name, "protobuf", file_descriptor_set(file))


def _json(topic: str, name: str, schema: dict[str, Any]) -> ChannelSpec:
    document = {"$schema": JSON_SCHEMA_DIALECT, "title": name, **schema}
    return ChannelSpec(topic, "json", name, "jsonschema", json.dumps(document, sort_keys=True).encode())


# ---- the JSON schemas ----

LINK_OPEN, LINK_DOWN = LINK_STATES = ("open", "down")  # ``/radio/link``'s states

NUMBER_OR_NULL = {"type": ["number", "null"]}
STRING = {"type": "string"}
INTEGER = {"type": "integer"}


def _object(properties: dict[str, Any], optional: tuple[str, ...] = ()) -> dict[str, Any]:
    required = [name for name in properties if name not in optional]
    return {"type": "object", "properties": properties, "required": required, "additionalProperties": False}


# A measured number is null when it was not finite (JSON has no NaN).
ROBOT = _object(
    {"id": INTEGER, **dict.fromkeys(("x", "y", "theta", "vx", "vy", "omega", "confidence"), NUMBER_OR_NULL)}
)
BALL = _object(dict.fromkeys(("x", "y", "z", "vx", "vy", "vz", "confidence"), NUMBER_OR_NULL))

WORLD_SCHEMA = _object(
    {
        "t": NUMBER_OR_NULL,
        "tracked": {
            "type": "boolean",
            "description": "false before the referee names our colour: no world yet",
        },
        "phase": STRING,
        "ours": {"type": "array", "items": ROBOT},
        "theirs": {"type": "array", "items": ROBOT},
        "ball": {"anyOf": [BALL, {"type": "null"}]},
    }
)
WORLD_SCHEMA["description"] = "The tracked world in our frame (metres, radians, seconds; we attack +x)."

DECISION = _object(
    {
        "robot_id": INTEGER,
        "admissible": {
            "type": "array",
            "items": STRING,
            "description": "EAs whose precondition held, low first",
        },
        "active": {"type": ["string", "null"]},
        "active_for": {**NUMBER_OR_NULL, "description": "s the active EA has been active"},
        "postcondition": {"type": ["boolean", "null"], "description": "psi of the active EA"},
        "mission": {"type": "boolean"},
        "ordering": STRING,
        "handed_over": {
            "type": ["boolean", "null"],
            "description": "psi, now, of the EA applied until the tick before (only on the tick it stopped)",
        },
    },
    optional=("handed_over",),  # recordings from before it was recorded
)
DECISIONS_SCHEMA = _object({"t": NUMBER_OR_NULL, "robots": {"type": "array", "items": DECISION}})
COUNTS = {"type": "object", "additionalProperties": INTEGER}
ALERT = _object(
    {
        "t": NUMBER_OR_NULL,
        "kind": STRING,
        "raised": {"type": "boolean"},
        "robot_id": {"type": ["integer", "null"]},
        "detail": STRING,
    }
)
DIAGNOSTICS_SCHEMA = _object(
    {
        "t": NUMBER_OR_NULL,
        "rejected": _object({"pipeline": COUNTS, "tracker": COUNTS, "game": COUNTS}),
        "link_state": STRING,
        "alerts": {
            "type": "array",
            "items": ALERT,
            "description": "alerts raised or cleared since the last one",
        },
        "recording": _object({"dropped": INTEGER}),
        "latency": {
            **_object(
                {"samples": INTEGER, **dict.fromkeys(("p50_s", "p99_s", "max_s"), NUMBER_OR_NULL)},
            ),
            "description": "the field daemon's: s from the newest vision datagram a tick used to its radio frame "
            "handed to the link, over the ticks since the previous diagnostics",
        },
    },
    optional=("latency",),
)
RADIO_SCHEMA = _object(
    {
        "link": {**STRING, "description": "the link's URL"},
        "data": {
            **STRING,
            "contentEncoding": "base64",
            "description": "one frame exactly as written (tx) or as decoded from the stream (rx), serial framing",
        },
    }
)
LINK_SCHEMA = _object(
    {
        "link": {**STRING, "description": "the link's URL"},
        "state": {
            "enum": list(LINK_STATES),
            "description": "open: the pipeline sends through a link opened now (its sequence numbers from 0); "
            "down: through none (the port failed or did not open), its frames go nowhere",
        },
        "detail": {**STRING, "description": "why the link is down (empty when open)"},
    }
)
LINK_SCHEMA["description"] = (
    "The pipeline's link changed (the field daemon's reopened port): an input of the replay, which does the same"
)
CONFIG_SCHEMA = {
    "type": "object",
    "description": "The resolved configuration at start: the pipeline's settings, the team, its orderings",
    "properties": {"pipeline": {"type": "object"}, "team": {"type": "object"}},
    "required": ["pipeline", "team"],
}


@cache
def channels() -> dict[str, ChannelSpec]:
    """Every channel of one team's recording, by topic suffix."""
    specs = (
        _protobuf("/vision/wrapper", ssl_vision_wrapper_pb2.DESCRIPTOR, "SSL_WrapperPacket"),
        _protobuf("/referee", ssl_gc_referee_message_pb2.DESCRIPTOR, "Referee"),
        _json("/radio/tx", "robostack.RadioFrame", RADIO_SCHEMA),
        _json("/radio/rx", "robostack.RadioFrame", RADIO_SCHEMA),
        _json("/radio/link", "robostack.RadioLink", LINK_SCHEMA),
        _json("/world", "robostack.World", WORLD_SCHEMA),
        _json("/decisions", "robostack.Decisions", DECISIONS_SCHEMA),
        _json("/diagnostics", "robostack.Diagnostics", DIAGNOSTICS_SCHEMA),
        _json("/config", "robostack.Config", CONFIG_SCHEMA),
        _protobuf("/foxglove/scene", SceneUpdate_pb2.DESCRIPTOR, "SceneUpdate"),
    )
    return {spec.topic: spec for spec in specs}


@cache
def legacy_vision() -> ChannelSpec:
    """``/vision/legacy``: a 2010/2014 legacy SSL-Vision datagram that carries a geometry (its field numbers
    differ from the modern ones), exactly as logged. Only a converted SSL log has this channel: the stack
    receives the modern datagram, and a legacy one without geometry *is* a modern one (the same detection
    frame at field 1), so it goes to ``/vision/wrapper``."""
    return _protobuf(VISION_LEGACY, ssl_vision_wrapper_legacy_pb2.DESCRIPTOR, "SSL_WrapperPacket")


VISION_LEGACY = "/vision/legacy"
VISION, REFEREE, RADIO_TX, RADIO_RX, RADIO_LINK, WORLD, DECISIONS, DIAGNOSTICS, CONFIG, SCENE = (
    "/vision/wrapper",
    "/referee",
    "/radio/tx",
    "/radio/rx",
    "/radio/link",
    "/world",
    "/decisions",
    "/diagnostics",
    "/config",
    "/foxglove/scene",
)

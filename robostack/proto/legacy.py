"""Telling a 2014 legacy geometry from a modern one when it arrives where a modern one is expected.

A legacy geometry (port 10005, log type 2) has other field numbers; parsed with the modern schema it leaves its
fields 6 and 7 (``goal_width``, ``goal_depth``: varints) as unknown fields where the modern schema expects
messages. The vision decoder refuses such a packet (``legacy_geometry``) and the SSL log reader's type guess
skips the modern schema for it; both ask this one function, which knows only the wire.
"""

from __future__ import annotations

from robostack.proto import ssl_vision_geometry_pb2 as geometry_pb2
from robostack.proto import unknown_varints

_LEGACY_VARINT_FIELDS = frozenset({6, 7})


def looks_legacy(message: geometry_pb2.SSL_GeometryData) -> bool:
    """True when the field size carries varints at the modern message fields 6/7: a legacy packet."""
    return any(number in _LEGACY_VARINT_FIELDS for number, _ in unknown_varints(message.field))

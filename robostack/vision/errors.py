"""The vision adapter's error: one class, many ``kind``s, so receivers can count rejections by kind."""

from __future__ import annotations

from robostack.errors import DecodeError


class VisionDecodeError(DecodeError):
    """An SSL-Vision datagram that cannot be used.

    Kinds: ``empty``, ``not_protobuf``, ``missing_required``, ``non_finite``, ``absurd_value``,
    ``legacy_geometry``.
    """

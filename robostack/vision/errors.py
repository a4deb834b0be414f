"""The vision adapter's error, and the value checks that raise it, shared by the raw and the tracked codec.

One class, many ``kind``s, so receivers can count rejections by kind. Both SSL-Vision decoders (raw detections
in ``codec``, an external tracker's packets in ``tracker_packet``) refuse a NaN or an infinity as
``non_finite`` and a number beyond what the wire can mean as ``absurd_value``, with these same checks.
"""

from __future__ import annotations

import math

from robostack.errors import DecodeError


class VisionDecodeError(DecodeError):
    """An SSL-Vision datagram that cannot be used.

    Kinds: ``empty``, ``not_protobuf``, ``missing_required``, ``non_finite``, ``absurd_value``,
    ``legacy_geometry``.
    """


def finite(value: float, what: str) -> float:
    """``value``, unless it is NaN or ±inf (``non_finite``, naming ``what``)."""
    if not math.isfinite(value):
        raise VisionDecodeError("non_finite", f"{what} = {value}")
    return value


def bounded(value: float, what: str, limit: float) -> float:
    """``value``, finite and within ±``limit`` (else ``absurd_value``)."""
    if abs(finite(value, what)) > limit:
        raise VisionDecodeError("absurd_value", f"{what} = {value}")
    return value


def unit_interval(value: float, what: str) -> float:
    """``value``, finite and in [0, 1]: a confidence or a visibility."""
    if not 0.0 <= finite(value, what) <= 1.0:
        raise VisionDecodeError("absurd_value", f"{what} = {value} outside [0, 1]")
    return value

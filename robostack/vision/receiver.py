"""The SSL-Vision receivers: ``DecodingReceiver`` over ``decode_vision`` (224.5.23.2:10006 by default) and
over ``decode_tracked`` (an external tracker, 224.5.23.2:10010)."""

from __future__ import annotations

import logging
from collections.abc import Callable

from robostack.net.decoding import DecodingReceiver
from robostack.net.udp import UdpReceiver
from robostack.vision.codec import VisionPacket, decode_vision
from robostack.vision.tracker_packet import TrackerPacket, decode_tracked

VISION_ADDRESS = "224.5.23.2"
VISION_PORT = 10006
TRACKER_PORT = 10010
LEGACY_VISION_PORT = 10005

logger = logging.getLogger(__name__)

VisionReceiver = DecodingReceiver[VisionPacket]


def open_vision(
    address: str = VISION_ADDRESS,
    port: int = VISION_PORT,
    interface: str | None = None,
    *,
    clock: Callable[[], float],
) -> VisionReceiver:
    """Listen for SSL-Vision datagrams; multicast ``address`` joins the group on ``interface``.

    A detection the decoder dropped counts as its kind (``detection_non_finite``, ...)."""
    receiver = UdpReceiver(address, port, interface, clock=clock)
    return DecodingReceiver(receiver, decode_vision, logger, notes=lambda packet: packet.dropped)


def open_tracker(
    address: str = VISION_ADDRESS,
    port: int = TRACKER_PORT,
    interface: str | None = None,
    *,
    clock: Callable[[], float],
) -> DecodingReceiver[TrackerPacket]:
    """Listen for an external tracker's ``TrackerWrapperPacket``s (224.5.23.2:10010 by default)."""
    return DecodingReceiver(UdpReceiver(address, port, interface, clock=clock), decode_tracked, logger)

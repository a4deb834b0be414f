"""The SSL-Vision receiver: ``DecodingReceiver`` over ``decode_vision`` on 224.5.23.2:10006 by default."""

from __future__ import annotations

import logging
from collections.abc import Callable

from robostack.net.decoding import DecodingReceiver
from robostack.net.udp import UdpReceiver
from robostack.vision.codec import VisionPacket, decode_vision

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
    """Listen for SSL-Vision datagrams; multicast ``address`` joins the group on ``interface``."""
    return DecodingReceiver(UdpReceiver(address, port, interface, clock=clock), decode_vision, logger)

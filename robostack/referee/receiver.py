"""The game-controller receiver: ``DecodingReceiver`` over ``decode_referee`` on 224.5.23.1:10003 by default."""

from __future__ import annotations

import logging
from collections.abc import Callable

from robostack.net.decoding import DecodingReceiver
from robostack.net.udp import UdpReceiver
from robostack.referee.codec import decode_referee
from robostack.referee.messages import RefereeMessage

REFEREE_ADDRESS = "224.5.23.1"
REFEREE_PORT = 10003

logger = logging.getLogger(__name__)

RefereeReceiver = DecodingReceiver[RefereeMessage]


def open_referee(
    address: str = REFEREE_ADDRESS,
    port: int = REFEREE_PORT,
    interface: str | None = None,
    *,
    clock: Callable[[], float],
) -> RefereeReceiver:
    """Listen for Referee datagrams; multicast ``address`` joins the group on ``interface``.

    A packet kept with repaired text counts as ``invalid_utf8``, once per packet."""
    receiver = UdpReceiver(address, port, interface, clock=clock)
    return DecodingReceiver(receiver, decode_referee, logger, notes=_repairs)


def _repairs(message: RefereeMessage) -> list[tuple[str, str]]:
    return [("invalid_utf8", ", ".join(message.invalid_text))] if message.invalid_text else []

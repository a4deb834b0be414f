"""A UDP receiver that decodes each datagram, counts rejections by kind and logs them at a bounded rate.

One mechanism for every wire input (vision, referee): the receiver drains the socket, a pure decoder turns
bytes into a message or raises a ``DecodeError``, and an ``InputStats`` keeps the tally by kind (the same
counter the tracker and the game state use), logging each kind at most once per ``LOG_INTERVAL_S`` of receive
time. Bad input never raises
out of ``poll``: a hostile sender can fill the counters but not stop the loop. Every datagram, accepted or
not, comes back from ``poll`` with its bytes, so the recorder can keep what the field really sent.

A decoder may also accept a datagram *in part*: drop one bad detection of a camera frame, repair a team name
that is not UTF-8. ``notes`` says what such a message carries (kind, detail); those are counted and logged
the same way, in a tally of their own (``partial``), since the datagram itself was accepted.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Generic, TypeVar

from robostack.errors import DecodeError
from robostack.input_stats import InputStats
from robostack.net.udp import UdpReceiver
from robostack.resources import Resource

T = TypeVar("T")
LOG_INTERVAL_S = 10.0


@dataclass(frozen=True, slots=True)
class Datagram(Generic[T]):
    """One received datagram: its receive time (the caller's clock), bytes, and the decoded message.

    Exactly one of ``message`` and ``rejection`` is set; ``rejection`` is the ``DecodeError.kind``.
    """

    receive_time: float
    payload: bytes
    message: T | None = None
    rejection: str | None = None


class DecodingReceiver(Resource, Generic[T]):
    """``UdpReceiver`` + a pure decoder + ``InputStats``. A context manager; ``close`` is safe twice."""

    def __init__(
        self,
        receiver: UdpReceiver,
        decode: Callable[[bytes], T],
        logger: logging.Logger,
        notes: Callable[[T], Iterable[tuple[str, str]]] | None = None,
    ) -> None:
        self.receiver = receiver
        self.rejections = InputStats(logger, LOG_INTERVAL_S)
        self.accepted = 0
        self.partial = InputStats(logger, LOG_INTERVAL_S)
        self._decode = decode
        self._notes = notes

    def poll(self, max_datagrams: int = 256) -> list[Datagram[T]]:
        """Every datagram waiting now, decoded or marked rejected; never raises on bad input."""
        out: list[Datagram[T]] = []
        for receive_time, payload in self.receiver.poll(max_datagrams):
            try:
                message = self._decode(payload)
            except DecodeError as error:
                self.rejections.count(error.kind, receive_time, f"dropped datagram: {error}")
                out.append(Datagram(receive_time, payload, rejection=error.kind))
                continue
            self.accepted += 1
            for kind, detail in self._notes(message) if self._notes is not None else ():
                self.partial.count(kind, receive_time, detail)
            out.append(Datagram(receive_time, payload, message=message))
        return out

    def wait(self, timeout_s: float) -> bool:
        return self.receiver.wait(timeout_s)

    def _release(self) -> None:
        self.receiver.close()

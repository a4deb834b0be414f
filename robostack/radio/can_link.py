"""The CAN backend: a python-can bus, one command per CAN frame (firmware_proto SPEC.md §6).

``can://virtual/<channel>`` is python-can's in-process virtual bus (tests, the simulated transceiver);
``can://socketcan/can0`` the field. Only standard-id data frames are ours; anything else on the bus is
ignored, and our id block is decoded by firmware_proto's ``CanAssembler``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import can

from firmware_proto import CanAssembler, CanFrame, ErrorKind, Frame, RadioFrame, can_mapping
from robostack.radio.errors import LinkError
from robostack.radio.link import RadioLink

DRAIN_LIMIT = 64  # CAN frames taken per read: almost four full 16-robot frames
WRITE_TIMEOUT = 0.05


class CanLink(RadioLink):
    """A ``RadioLink`` over an open python-can bus (``open_link`` opens it from a URL)."""

    def __init__(self, bus: can.BusABC, url: str, **options: Any) -> None:
        self._bus = bus
        self._assembler = CanAssembler()
        super().__init__(url, **options)

    def _encode(self, frame: RadioFrame) -> list[can.Message]:
        return [
            can.Message(arbitration_id=c.arbitration_id, data=c.data, is_extended_id=False)
            for c in can_mapping.encode(frame)
        ]

    def _write(self, encoded: Any) -> None:
        for message in encoded:
            self._bus.send(message, timeout=WRITE_TIMEOUT)

    def _recv_internal(self, timeout: float) -> tuple[list[Frame], bool]:
        received: list[CanFrame] = []
        try:
            message = self._bus.recv(timeout)
            arrived = message is not None
            for _ in range(DRAIN_LIMIT):
                if message is None:
                    break
                ours = not (message.is_extended_id or message.is_remote_frame or message.is_error_frame)
                if ours and can_mapping.kind_of(message.arbitration_id) != "unknown":
                    received.append(CanFrame(message.arbitration_id, bytes(message.data)))
                message = self._bus.recv(0.0)
        except can.CanError as error:
            raise LinkError(f"{self.url}: read failed: {error}") from error
        return self._assembler.feed(received), arrived

    def _decode_errors(self) -> Mapping[ErrorKind, int]:
        return self._assembler.errors

    def _close_transport(self) -> None:
        self._bus.shutdown()

"""``ReplayLink``: the radio link a replayed pipeline sends through — the real ``RadioLink``, with a transport
that is the recording.

Everything the field's link does on the way out happens here too, because it is the same code: the sequence
numbers (from 0, wrapping at 2¹⁶), the serial encoding (COBS and the delimiter, firmware_proto SPEC.md §5,
what a serial link writes and what the recorder keeps of a CAN frame), the close's stop frames (to
``stop_robots``, ``stop_repeats`` times). What it "writes" goes nowhere: a replay reads the frames from the
link's ``tap``, exactly as the recorder did. Inbound, :meth:`hear` hands it the recorded telemetry bytes,
which the next ``recv`` decodes as a serial link would, so that the link's health (and with it the
pipeline's link alerts) follows the recording. Writes are inline (no writer thread) and the clock is the
replay's, so nothing here waits or reads the wall clock.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from firmware_proto import ErrorKind, Frame, RadioFrame, RobotCommand, StreamDecoder, frames
from robostack.radio.link import ALL_ROBOTS, RadioLink
from robostack.radio.stats import Clock


class ReplayLink(RadioLink):
    """A ``RadioLink`` on the recording (see the module docstring); ``url`` is the recorded link's."""

    def __init__(self, url: str, *, clock: Clock, stop_robots: Iterable[int] = ALL_ROBOTS) -> None:
        self._heard: deque[bytes] = deque()
        self._decoder = StreamDecoder()
        super().__init__(url, clock=clock, stop_robots=stop_robots, inline_writes=True)

    def hear(self, data: bytes) -> None:
        """Recorded bytes that came in over the link; the next :meth:`recv` decodes them."""
        self._heard.append(bytes(data))

    def _encode(self, frame: RadioFrame) -> bytes:
        return frames.encode(frame)

    def _encode_commands(
        self, seq: int, commands: tuple[RobotCommand, ...], words: Sequence[int | None] | None = None
    ) -> bytes:
        return frames.encode_commands(seq, commands, words)

    def _write(self, encoded: Any) -> None:
        """Nothing to write to: the tap has the frame."""

    def _recv_internal(self, timeout: float) -> tuple[list[Frame], bool]:
        if not self._heard:
            return [], False
        data = b"".join(self._heard)
        self._heard.clear()
        return self._decoder.feed(data), True

    def _decode_errors(self) -> Mapping[ErrorKind, int]:
        return self._decoder.errors

    def _close_transport(self) -> None:
        self._heard.clear()

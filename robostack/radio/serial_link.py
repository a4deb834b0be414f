"""The serial backend: any pyserial URL or device, COBS-framed (firmware_proto SPEC.md §5).

pyserial makes ``loop://``, ``socket://host:port``, a pty and ``/dev/ttyUSB0`` look the same; this backend
only moves bytes and lets firmware_proto's ``StreamDecoder`` find the frames in them.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from typing import Any

import serial

from firmware_proto import ErrorKind, Frame, RadioFrame, RobotCommand, StreamDecoder, frames
from robostack.radio.errors import LinkError
from robostack.radio.link import RadioLink

READ_LIMIT = 4096  # bytes taken per read: a few dozen frames, so one recv() stays short


log = logging.getLogger(__name__)


class SerialLink(RadioLink):
    """A ``RadioLink`` over an open pyserial port (``open_link`` opens it from a URL)."""

    def __init__(self, port: serial.SerialBase, url: str, **options: Any) -> None:
        self._port = port
        self._decoder = StreamDecoder()
        self._timeout: float | None = port.timeout
        port.write(bytes((0,)))  # end whatever partial frame the receiver holds (SPEC.md §5)
        super().__init__(url, **options)

    def _encode(self, frame: RadioFrame) -> bytes:
        return frames.encode(frame)

    def _encode_commands(
        self, seq: int, commands: tuple[RobotCommand, ...], words: Sequence[int | None] | None = None
    ) -> bytes:
        return frames.encode_commands(seq, commands, words)

    def _write(self, encoded: Any) -> None:
        self._port.write(encoded)

    def _recv_internal(self, timeout: float) -> tuple[list[Frame], bool]:
        try:
            if self._timeout != timeout:  # pyserial reconfigures the port on every change
                self._port.timeout = self._timeout = timeout
            # With timeout 0 pyserial's read returns at once with what is there, up to the size asked for; with
            # a timeout it waits for all of them, so only the first byte is waited for
            data = self._port.read(READ_LIMIT if timeout == 0 else 1)
            while data and len(data) < READ_LIMIT:
                waiting = self._port.in_waiting
                if not waiting:
                    self._exhausted = True
                    break
                data += self._port.read(min(waiting, READ_LIMIT - len(data)))
        except (serial.SerialException, OSError) as error:
            raise LinkError(f"{self.url}: read failed: {error}") from error
        return (self._decoder.feed(data) if data else []), bool(data)

    def fileno(self) -> int:
        """The port's descriptor (a device, a pty); -1 for a pyserial URL handler without one (``loop://``)."""
        try:
            return int(self._port.fileno())
        except (AttributeError, OSError, ValueError, serial.SerialException):
            return -1

    def _decode_errors(self) -> Mapping[ErrorKind, int]:
        return self._decoder.errors

    def _close_transport(self) -> None:
        try:
            if self._port.is_open:
                self._port.flush()
        except Exception as error:
            # A vanished port (the pty's other end closed, a USB dongle pulled) may raise whatever pyserial's
            # backend raises, termios.error included, which is no OSError; the stop frames were tried already.
            log.warning("%s: closing a port that is gone: %s", self.url, error)
        finally:
            self._port.close()

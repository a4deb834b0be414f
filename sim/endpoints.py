"""Where the simulated base station meets the stack: a pty, an in-memory serial cable, or a virtual CAN bus.

``open_endpoint(spec)`` picks one by a spec in the spirit of robostack's radio URLs, and each endpoint says
which URL the stack passes to ``open_link`` (``stack_url``):

==========================  =================================================  ===============================
spec                        what the base station opens                        the stack opens
==========================  =================================================  ===============================
``"memory"``                one end of a fresh ``pair://sim-<n>`` cable        ``pair://sim-<n>``
``"pair://<name>"``         one end of that cable                              the same URL
``"pty"``                   a pty pair (raw, non-blocking master)              the slave path, ``/dev/pts/N``
``"can://virtual/<ch>"``    a python-can virtual bus on channel ``<ch>``        the same URL
``"can"``                   a virtual bus on a fresh ``sim-<n>`` channel        ``can://virtual/sim-<n>``
==========================  =================================================  ===============================

Use ``memory`` in-process (tests, tournaments: deterministic, no file descriptors, no threads), ``pty`` when
the stack runs in another process and talks serial (it is what a USB base station looks like), and ``can`` or
``can://virtual/<ch>`` to exercise the CAN mapping in one process. ``memory`` and ``can`` make a name no other
endpoint in the process has (pid and a counter), so two teams or two matches in one process never cross-talk.
``loop://`` is not an endpoint: it is a single port that echoes, so it has no second end for a base station;
it stays the link for ``radio ping`` tests without a transceiver.

Endpoints never block: ``read`` returns what is there now. ``wait_readable(timeout)`` is the one wait: a pty
hands the stack's bytes over through the kernel, so they may become readable a moment after the stack's write
returned; on ``pair://`` and the virtual bus a write lands in the reader's buffer before it returns, so there
is never anything to wait for and it returns at once.
"""

from __future__ import annotations

import itertools
import os
import select
import tty
from typing import Literal, Protocol

import can

from firmware_proto import CanFrame, can_mapping
from robostack.errors import ConfigError
from robostack.radio import pair
from robostack.radio.errors import LinkError

READ_LIMIT = 1 << 16  # bytes (or 1/8 as many CAN frames) taken per read: a tick stays bounded
_names = itertools.count()


class SerialEndpoint(Protocol):
    """A byte stream to and from the stack (COBS frames, no message boundaries)."""

    carries: Literal["bytes"]
    stack_url: str

    def read(self) -> bytes: ...
    def write(self, data: bytes) -> int: ...
    def wait_readable(self, timeout: float) -> bool: ...
    def close(self) -> None: ...


class CanEndpoint(Protocol):
    """CAN frames to and from the stack (firmware_proto's CAN mapping)."""

    carries: Literal["can"]
    stack_url: str

    def read(self) -> list[CanFrame]: ...
    def write(self, frames: list[CanFrame]) -> int: ...
    def wait_readable(self, timeout: float) -> bool: ...
    def close(self) -> None: ...


Endpoint = SerialEndpoint | CanEndpoint


class PairEndpoint:
    """The base station's end of a ``pair://`` cable."""

    carries: Literal["bytes"] = "bytes"

    def __init__(self, url: str) -> None:
        self.stack_url = url
        try:
            self._port = pair.open_end(url)
        except Exception as error:  # pyserial raises SerialException (an OSError)
            raise LinkError(f"{url}: cannot open: {error}") from error

    def read(self) -> bytes:
        if not self._port.is_open:
            return b""
        return self._port.read(READ_LIMIT)  # the port's timeout is 0: what is there, up to the limit

    def write(self, data: bytes) -> int:
        return self._port.write(data) if self._port.is_open else 0

    def wait_readable(self, timeout: float) -> bool:
        """Whether bytes are waiting; never waits (the stack's write is in our buffer when it returns)."""
        return self._port.is_open and self._port.in_waiting > 0

    def close(self) -> None:
        self._port.close()


class PtyEndpoint:
    """A pty pair: the base station holds the master, the stack opens the slave path like a USB dongle.

    The slave stays open here too, so the master never sees a hangup when the stack closes and reopens it.
    """

    carries: Literal["bytes"] = "bytes"

    def __init__(self) -> None:
        self._master, self._slave = os.openpty()
        try:
            tty.setraw(self._slave)  # no echo, no line editing: bytes pass unchanged both ways
            tty.setraw(self._master)
            os.set_blocking(self._master, False)
            self.stack_url = os.ttyname(self._slave)
        except BaseException:
            self.close()
            raise
        self.unwritten = 0  # bytes the kernel buffer refused (nobody reads the slave)

    def read(self) -> bytes:
        if self._master < 0:
            return b""
        chunks: list[bytes] = []
        size = 0
        while size < READ_LIMIT:
            try:
                chunk = os.read(self._master, READ_LIMIT - size)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:  # EIO: no slave open; cannot happen while we hold it, but never crash a tick
                break
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        return b"".join(chunks)

    def write(self, data: bytes) -> int:
        if self._master < 0:
            return 0
        try:
            written = os.write(self._master, data)
        except (BlockingIOError, InterruptedError):
            written = 0
        except OSError:
            written = 0
        self.unwritten += len(data) - written
        return written

    def wait_readable(self, timeout: float) -> bool:
        """Block up to ``timeout`` s until the master has bytes to read (the kernel's hand-off is not instant)."""
        if self._master < 0:
            return False
        try:
            readable, _, _ = select.select([self._master], [], [], timeout)
        except (InterruptedError, OSError, ValueError):
            return False
        return bool(readable)

    def close(self) -> None:
        for fd in (self._master, self._slave):
            if fd >= 0:
                os.close(fd)
        self._master = self._slave = -1


class VirtualCanEndpoint:
    """A python-can virtual bus on the stack's channel; our own sends are not heard back."""

    carries: Literal["can"] = "can"

    def __init__(self, url: str, channel: str) -> None:
        self.stack_url = url
        try:
            self._bus: can.BusABC | None = can.Bus(interface="virtual", channel=channel)
        except (can.CanError, OSError, ValueError) as error:
            raise LinkError(f"{url}: cannot open: {error}") from error

    def read(self) -> list[CanFrame]:
        frames: list[CanFrame] = []
        if self._bus is None:
            return frames
        for _ in range(READ_LIMIT // 8):
            message = self._bus.recv(0.0)
            if message is None:
                break
            if message.is_extended_id or message.is_remote_frame or message.is_error_frame:
                continue
            if can_mapping.kind_of(message.arbitration_id) != "unknown":
                frames.append(CanFrame(message.arbitration_id, bytes(message.data)))
        return frames

    def write(self, frames: list[CanFrame]) -> int:
        if self._bus is None:
            return 0
        for frame in frames:
            self._bus.send(
                can.Message(arbitration_id=frame.arbitration_id, data=frame.data, is_extended_id=False)
            )
        return len(frames)

    def wait_readable(self, timeout: float) -> bool:
        """Never waits: python-can's virtual ``send`` puts the frame in every other bus's queue before it returns,
        so whatever the stack sent is read already (a peek would take the frame off the queue)."""
        return False

    def close(self) -> None:
        bus, self._bus = self._bus, None
        if bus is not None:
            bus.shutdown()


def open_endpoint(spec: str) -> Endpoint:
    """The endpoint ``spec`` names (see the module table); a ``ConfigError`` names a spec it does not know."""
    if spec == "memory":
        return PairEndpoint(f"pair://sim-{next(_names)}")
    if spec.startswith("pair://"):
        return PairEndpoint(spec)
    if spec == "pty":
        return PtyEndpoint()
    if spec == "can":
        channel = f"sim-{next(_names)}"
        return VirtualCanEndpoint(f"can://virtual/{channel}", channel)
    if spec.startswith("can://"):
        named = virtual_can_channel(spec)
        if named is None:
            raise ConfigError(
                "endpoint", "can", "can://virtual/<channel> (the sim has no real CAN bus)", spec
            )
        return VirtualCanEndpoint(spec, named)
    expected = "memory, pair://<name>, pty, can or can://virtual/<channel>"
    if spec.startswith("loop://"):
        expected += " (loop:// echoes on one port, so it cannot reach a base station)"
    raise ConfigError("endpoint", "spec", expected, spec)


def virtual_can_channel(spec: str) -> str | None:
    """The channel ``can://virtual/<channel>`` names; ``None`` for any other spec."""
    interface, _, channel = spec.removeprefix("can://").partition("/")
    if not spec.startswith("can://") or interface != "virtual" or not channel or "?" in channel:
        return None
    return channel

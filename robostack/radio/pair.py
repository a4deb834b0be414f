"""``pair://<name>``: an in-process serial cable, two pyserial-like ports joined back to back.

What one end writes, the other reads, as a plain byte stream (no message boundaries, COBS framing on top as
on any serial line). It exists for the in-process simulator: the stack opens ``pair://<name>`` with
``open_link`` and the simulated base station opens the other end with :func:`open_end`, so the radio bytes
go through the real codec and the real ``SerialLink`` without a pty or a thread of its own. Nothing here reads
a clock except ``read`` with a timeout > 0 (a blocking wait, as on a real port); a reader that polls with
timeout 0 sees exactly the bytes written before, in order, so a run is deterministic.

The first port opened on a name is end 0, the second end 1; a third is refused while both are open. When both
ends are closed the name is forgotten, so nothing leaks between tests.
"""

from __future__ import annotations

import threading
from collections import deque
from typing import Any
from urllib.parse import urlsplit

import serial

from robostack.errors import ConfigError
from robostack.radio.errors import LinkError
from robostack.radio.link import RadioLink
from robostack.radio.stats import Clock

BUFFER_LIMIT = 1 << 20  # bytes an end holds unread before the writer's bytes are dropped (a stalled reader)

_registry_lock = threading.Lock()
_cables: dict[str, _Cable] = {}
_orphans: deque[tuple[_Cable, int, str]] = deque()
"""Ends dropped while open (a leak): their ``__del__`` queued them here instead of taking the locks (it may run
inside ``open``/``close`` of another end, with those locks held, and they are not re-entrant); released by the
next ``open``, ``close`` or :func:`cable_names`."""


class _Cable:
    """The two receive buffers of one name; ``buffers[i]`` is what end ``i`` reads."""

    def __init__(self) -> None:
        # ready's lock, held for every buffer access: a plain Lock, whose ``with`` is C code (a Condition's own
        # __enter__/__exit__ are Python functions, and reads and writes happen every tick)
        self.lock = threading.Lock()
        self.ready = threading.Condition(self.lock)
        self.buffers = (bytearray(), bytearray())
        self.open_ends = [False, False]
        self.overflowed = [0, 0]  # bytes dropped because end i did not read
        self.waiting = 0  # readers inside ready.wait_for (under ready's lock)


def cable_names() -> list[str]:
    """Names with at least one end open (tests use it to fail a leak)."""
    _release_orphans()
    with _registry_lock:
        return sorted(_cables)


def _release(cable: _Cable, end: int, name: str) -> None:
    """End ``end`` of ``cable`` closed: its buffer emptied, readers woken, the name freed with its last end."""
    with _registry_lock, cable.ready:
        cable.open_ends[end] = False
        cable.buffers[end].clear()
        cable.ready.notify_all()
        if not any(cable.open_ends) and _cables.get(name) is cable:
            del _cables[name]


def _release_orphans() -> None:
    while _orphans:
        _release(*_orphans.popleft())


def _name_of(url: str) -> str:
    parts = urlsplit(url)
    if parts.scheme != "pair":
        raise serial.SerialException(f"expected pair://<name>, got {url!r}")
    name = parts.netloc + parts.path
    if not name or parts.query:
        raise serial.SerialException(f"expected pair://<name> with a name and no query, got {url!r}")
    return name


class PairSerial(serial.SerialBase):  # type: ignore[misc]
    """One end of a ``pair://`` cable, with the pyserial port interface ``SerialLink`` uses."""

    is_open: bool

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._cable: _Cable | None = None
        self._end = 0
        super().__init__(*args, **kwargs)

    def open(self) -> None:
        if self.is_open:
            raise serial.SerialException("port is already open")
        if self._port is None:
            raise serial.SerialException("port must be configured before it can be used")
        name = _name_of(self._port)
        _release_orphans()
        with _registry_lock:
            cable = _cables.setdefault(name, _Cable())
            with cable.ready:
                if all(cable.open_ends):
                    raise serial.SerialException(f"pair://{name}: both ends are already open")
                self._end = cable.open_ends.index(False)
                cable.open_ends[self._end] = True
                cable.buffers[self._end].clear()
        self._cable = cable
        self.is_open = True

    def close(self) -> None:
        cable, self._cable = self._cable, None
        if self.is_open and cable is not None:
            self.is_open = False
            _release(cable, self._end, _name_of(self._port))
        self.is_open = False
        _release_orphans()

    def __del__(self) -> None:
        """An end dropped while open (never closed): queued for release, not closed here (see ``_orphans``)."""
        cable, self._cable = getattr(self, "_cable", None), None
        if getattr(self, "is_open", False) and cable is not None:
            self.is_open = False
            _orphans.append((cable, self._end, _name_of(self._port)))

    def _reconfigure_port(self, *args: Any, **kwargs: Any) -> None:
        """Baud rate, parity and timeouts mean nothing on an in-memory cable (timeouts are read directly)."""

    def _live(self) -> _Cable:
        if not self.is_open or self._cable is None:
            raise serial.PortNotOpenError()
        return self._cable

    @property
    def in_waiting(self) -> int:
        cable = self._live()
        with cable.lock:
            return len(cable.buffers[self._end])

    @property
    def end(self) -> int:
        """0 for the first port opened on the name, 1 for the second."""
        return self._end

    def read(self, size: int = 1) -> bytes:
        """Up to ``size`` bytes; waits up to the port's timeout for the first one (``None``: forever)."""
        cable = self._cable
        if cable is None or not self.is_open:
            raise serial.PortNotOpenError()
        buffer = cable.buffers[self._end]
        with cable.lock:
            if not buffer and self._timeout != 0:
                cable.waiting += 1
                try:
                    cable.ready.wait_for(lambda: bool(buffer) or not self.is_open, self._timeout)
                finally:
                    cable.waiting -= 1
            if len(buffer) <= size:  # all of it (nearly always): no slice copied
                data = bytes(buffer)
                buffer.clear()
            else:
                data = bytes(buffer[:size])
                del buffer[:size]
        return data

    def write(self, data: bytes) -> int:
        """Put ``data`` in the other end's buffer; never blocks. Bytes for a closed end are lost, as on a wire."""
        cable = self._cable
        if cable is None or not self.is_open:
            raise serial.PortNotOpenError()
        other = 1 - self._end
        data = bytes(data)
        with cable.lock:
            if cable.open_ends[other]:
                buffer = cable.buffers[other]
                room = BUFFER_LIMIT - len(buffer)
                if len(data) <= room:
                    buffer += data
                else:
                    buffer += data[: max(room, 0)]
                    cable.overflowed[other] += len(data) - max(room, 0)
                if cable.waiting:  # a reader blocked in read(); a poll with timeout 0 never waits
                    cable.ready.notify_all()
        return len(data)

    def flush(self) -> None:
        """Writes land in the other end's buffer at once: nothing to wait for."""

    def reset_input_buffer(self) -> None:
        cable = self._live()
        with cable.lock:
            cable.buffers[self._end].clear()

    def reset_output_buffer(self) -> None:
        self._live()

    @property
    def out_waiting(self) -> int:
        return 0


def open_end(url: str) -> PairSerial:
    """Open one end of ``pair://<name>`` as a port (the simulated base station's side)."""
    return PairSerial(url, timeout=0)


def open_pair(url: str, *, clock: Clock, **options: Any) -> RadioLink:
    """``open_link``'s backend for ``pair://<name>``: a ``SerialLink`` over one end of the cable."""
    from robostack.radio.serial_link import SerialLink

    try:
        _name_of(url)
    except serial.SerialException:
        raise ConfigError(url, "name", "pair://<name>, a name and no query") from None
    try:
        port = PairSerial(url, timeout=0)
    except serial.SerialException as error:
        raise LinkError(f"{url}: cannot open: {error}") from error
    try:
        # Writing into the cable cannot block, so the link writes on the caller's thread (no writer thread):
        # the in-process simulator's tick then sees every frame at once, and pays no thread hand-offs.
        return SerialLink(port, url, clock=clock, **{"inline_writes": True, **options})
    except BaseException:
        port.close()
        raise

"""A receive-only UDP socket: multicast group membership for the field, plain bind for loopback.

SSL-Vision and the game controller publish by multicast (224.5.23.2:10006, 224.5.23.1:10003). On the field we
bind the port and join the group on the interface that faces the field network; for a simulator on the same
machine we bind 127.0.0.1 (or any unicast address) and nothing else changes. Nothing here ever sends.

``poll`` never blocks: it drains what the kernel holds, up to a bound, and stamps each datagram with the clock
the caller passed in (the daemon's monotonic clock, a sim clock, ...), so replays see the same times.
"""

from __future__ import annotations

import contextlib
import ipaddress
import select
import socket
import struct
import sys
from collections.abc import Callable

from robostack.errors import RobostackError
from robostack.resources import Resource

MAX_DATAGRAM = 65_535
RECEIVE_BUFFER = 1 << 20  # a burst of several cameras at 100 Hz must not overflow the kernel queue


_INADDR_ANY = struct.pack("!I", socket.INADDR_ANY)  # "the kernel picks the interface", in ip_mreq


class ReceiverError(RobostackError, ConnectionError):
    """The socket itself failed (bind, join, receive): a setup or system problem, not bad input."""


def membership_request(group: str, interface: str | None) -> bytes:
    """The ``IP_ADD_MEMBERSHIP`` argument for ``group`` on ``interface``.

    ``interface`` may be the interface's IPv4 address (a ``struct ip_mreq``), its name such as ``eth0`` (a
    ``struct ip_mreqn`` with the interface index; Linux), or ``None`` for the kernel's choice (INADDR_ANY).
    """
    group_bytes = socket.inet_aton(group)
    if interface is None:
        return struct.pack("=4s4s", group_bytes, _INADDR_ANY)
    try:
        return struct.pack("=4s4s", group_bytes, socket.inet_aton(str(ipaddress.IPv4Address(interface))))
    except ipaddress.AddressValueError:
        pass
    try:
        index = socket.if_nametoindex(interface)
    except OSError as error:
        raise ReceiverError(f"interface {interface!r}: no such interface ({error})") from error
    return struct.pack("=4s4si", group_bytes, _INADDR_ANY, index)


def is_multicast(address: str) -> bool:
    try:
        return ipaddress.IPv4Address(address).is_multicast
    except ipaddress.AddressValueError as error:
        raise ReceiverError(f"address {address!r}: expected an IPv4 address") from error


class UdpReceiver(Resource):
    """Receive datagrams sent to ``address:port``; join ``address`` as a group when it is multicast.

    Args:
        address: a multicast group (joined on ``interface``) or a unicast address to bind (``127.0.0.1``).
        port: the UDP port.
        interface: for multicast only: the interface's address or name; ``None`` lets the kernel choose.
        clock: seconds, called once per received datagram to stamp its receive time.
        socket_factory: makes the socket (tests pass a recording fake to check the multicast options).
    """

    def __init__(
        self,
        address: str,
        port: int,
        interface: str | None = None,
        *,
        clock: Callable[[], float],
        socket_factory: Callable[[int, int], socket.socket] = socket.socket,
    ) -> None:
        if not 0 <= port <= 65_535:
            raise ReceiverError(f"port {port}: expected 0..65535")
        self.address = address
        self.interface = interface
        self.multicast = is_multicast(address)
        if interface is not None and not self.multicast:
            raise ReceiverError(f"interface {interface!r}: only a multicast address joins on an interface")
        self._clock = clock
        self._buffer = bytearray(MAX_DATAGRAM)
        self._view = memoryview(self._buffer)  # slicing a view copies once, into the bytes we hand out
        self._socket: socket.socket | None = socket_factory(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self._setup(self._socket, address, port, interface)
        except ReceiverError:  # already names what is wrong (it is an OSError too, so it comes first)
            self.close()
            raise
        except OSError as error:
            self.close()
            raise ReceiverError(f"udp {address}:{port}: {error}") from error
        self.port = self._socket.getsockname()[1] if port == 0 else port

    def _setup(self, sock: socket.socket, address: str, port: int, interface: str | None) -> None:
        sock.setblocking(False)
        with contextlib.suppress(OSError):  # a smaller kernel maximum still works
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECEIVE_BUFFER)
        if not self.multicast:
            sock.bind((address, port))
            return
        # Several programs on the field computer listen to the same group and port.
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        # Binding the group address (Linux) keeps out other groups that share the port; Windows needs ANY.
        sock.bind(("" if sys.platform == "win32" else address, port))
        sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, membership_request(address, interface))

    def fileno(self) -> int:
        return -1 if self._socket is None else self._socket.fileno()

    def poll(self, max_datagrams: int = 256) -> list[tuple[float, bytes]]:
        """Every datagram waiting now (at most ``max_datagrams``), oldest first, with its receive time."""
        sock = self._require_open()
        received: list[tuple[float, bytes]] = []
        while len(received) < max_datagrams:
            try:
                size = sock.recv_into(self._buffer)
            except (BlockingIOError, InterruptedError):
                break
            except ConnectionRefusedError:
                continue  # an ICMP error queued on the socket by an earlier send elsewhere; not data
            except OSError as error:
                raise ReceiverError(f"udp {self.address}:{self.port}: {error}") from error
            received.append((self._clock(), bytes(self._view[:size])))
        return received

    def wait(self, timeout_s: float) -> bool:
        """Block up to ``timeout_s`` until a datagram is waiting; ``True`` if one is. For tools, not the loop."""
        sock = self._require_open()
        readable, _, _ = select.select([sock], [], [], max(0.0, timeout_s))
        return bool(readable)

    def _release(self) -> None:
        """Leave the group (the kernel does it with the socket) and release the port."""
        sock, self._socket = self._socket, None
        if sock is not None:
            sock.close()

    def __repr__(self) -> str:
        where = f" on {self.interface}" if self.interface else ""
        mode = "multicast" if self.multicast else "unicast"
        return f"UdpReceiver({self.address}:{getattr(self, 'port', '?')} {mode}{where})"

    def _require_open(self) -> socket.socket:
        if self._socket is None:
            raise ReceiverError(f"{self!r} is closed")
        return self._socket

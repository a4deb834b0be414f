"""The UDP receiver: multicast options checked without sending, loopback traffic to 127.0.0.1 only."""

from __future__ import annotations

import itertools
import socket
import struct
from typing import Any, cast

import pytest

from robostack.net.udp import ReceiverError, UdpReceiver, membership_request


class RecordingSocket:
    """Stands in for a socket: records what the receiver asks of the kernel; refuses to send anything."""

    def __init__(self, family: int, kind: int) -> None:
        assert (family, kind) == (socket.AF_INET, socket.SOCK_DGRAM)
        self.options: list[tuple[int, int, Any]] = []
        self.bound: tuple[str, int] | None = None
        self.closed = False

    def setblocking(self, flag: bool) -> None:
        assert flag is False

    def setsockopt(self, level: int, option: int, value: Any) -> None:
        self.options.append((level, option, value))

    def bind(self, address: tuple[str, int]) -> None:
        self.bound = address

    def getsockname(self) -> tuple[str, int]:
        assert self.bound is not None
        return self.bound

    def close(self) -> None:
        self.closed = True

    def sendto(self, *args: object) -> None:
        raise AssertionError("a receiver must never send")

    send = sendall = sendto


def _recording_receiver(
    address: str, port: int, interface: str | None
) -> tuple[UdpReceiver, RecordingSocket]:
    made: list[RecordingSocket] = []

    def factory(family: int, kind: int) -> socket.socket:
        made.append(RecordingSocket(family, kind))
        return cast(socket.socket, made[-1])

    receiver = UdpReceiver(address, port, interface, clock=lambda: 0.0, socket_factory=factory)
    return receiver, made[0]


def test_the_membership_request_is_a_struct_ip_mreq() -> None:
    assert membership_request("224.5.23.2", "192.168.10.5") == bytes([224, 5, 23, 2, 192, 168, 10, 5])
    assert membership_request("224.5.23.1", None) == bytes([224, 5, 23, 1, 0, 0, 0, 0])


def test_an_interface_name_gives_a_struct_ip_mreqn_with_its_index() -> None:
    index = socket.if_nametoindex("lo")
    assert membership_request("224.5.23.2", "lo") == bytes([224, 5, 23, 2, 0, 0, 0, 0]) + struct.pack(
        "=i", index
    )
    with pytest.raises(ReceiverError, match="no such interface"):
        membership_request("224.5.23.2", "nonexistent0")


def test_a_multicast_address_binds_the_port_and_joins_the_group_on_the_interface() -> None:
    receiver, sock = _recording_receiver("224.5.23.2", 10006, "10.1.2.3")
    with receiver:
        assert sock.bound == ("224.5.23.2", 10006)
        assert (socket.SOL_SOCKET, socket.SO_REUSEADDR, 1) in sock.options
        join = [value for level, option, value in sock.options if option == socket.IP_ADD_MEMBERSHIP]
        assert join == [bytes([224, 5, 23, 2, 10, 1, 2, 3])]
        assert receiver.multicast
    assert sock.closed


def test_a_unicast_address_is_a_plain_bind_without_membership() -> None:
    receiver, sock = _recording_receiver("127.0.0.1", 10020, None)
    with receiver:
        assert sock.bound == ("127.0.0.1", 10020)
        assert all(option != socket.IP_ADD_MEMBERSHIP for _, option, _ in sock.options)


def test_joining_a_group_on_the_loopback_interface_where_the_kernel_allows_it() -> None:
    """A real join, no traffic: the kernel only records the membership (and some refuse lo)."""
    try:
        receiver = UdpReceiver("224.5.23.2", 0, "127.0.0.1", clock=lambda: 0.0)
    except ReceiverError as error:
        pytest.skip(f"this kernel refuses a multicast join on loopback: {error}")
    with receiver:
        assert receiver.poll() == []


@pytest.mark.parametrize(
    ("address", "interface", "message"),
    [
        ("not-an-address", None, "expected an IPv4 address"),
        ("127.0.0.1", "lo", "only a multicast address"),
    ],
)
def test_configuration_mistakes_are_named(address: str, interface: str | None, message: str) -> None:
    with pytest.raises(ReceiverError, match=message):
        UdpReceiver(address, 0, interface, clock=lambda: 0.0)


def _send_all(port: int, payloads: list[bytes]) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender:
        sender.bind(("127.0.0.1", 0))
        for payload in payloads:
            sender.sendto(payload, ("127.0.0.1", port))


def drain(receiver: Any, expected: int, timeout_s: float = 2.0) -> list[Any]:
    """Poll until ``expected`` datagrams came or nothing more arrives within ``timeout_s``."""
    got: list[Any] = []
    while len(got) < expected and receiver.wait(timeout_s):
        got += receiver.poll()
    return got


def test_loopback_datagrams_arrive_in_order_with_the_callers_clock() -> None:
    ticks = itertools.count(100)
    with UdpReceiver("127.0.0.1", 0, clock=lambda: float(next(ticks))) as receiver:
        assert receiver.poll() == []  # non-blocking with nothing waiting
        payloads = [bytes([index]) * (index + 1) for index in range(20)]
        _send_all(receiver.port, payloads)
        got = drain(receiver, len(payloads))
    assert [payload for _, payload in got] == payloads
    assert [time for time, _ in got] == [float(100 + index) for index in range(20)]


def test_poll_takes_at_most_the_bound_and_leaves_the_rest_queued() -> None:
    with UdpReceiver("127.0.0.1", 0, clock=lambda: 0.0) as receiver:
        _send_all(receiver.port, [b"x"] * 5)
        assert receiver.wait(2.0)
        first = receiver.poll(max_datagrams=2)
        assert len(first) == 2
        assert len(drain(receiver, 3)) == 3


def test_a_large_datagram_arrives_whole() -> None:
    with UdpReceiver("127.0.0.1", 0, clock=lambda: 0.0) as receiver:
        _send_all(receiver.port, [bytes(range(256)) * 200])
        ((_, payload),) = drain(receiver, 1)
    assert payload == bytes(range(256)) * 200


def test_close_is_safe_twice_and_a_closed_receiver_says_so() -> None:
    receiver = UdpReceiver("127.0.0.1", 0, clock=lambda: 0.0)
    receiver.close()
    receiver.close()
    assert receiver.closed
    with pytest.raises(ReceiverError, match="closed"):
        receiver.poll()

"""A bounded loopback sender for CLI tests: it repeats datagrams to 127.0.0.1 until told to stop or done."""

from __future__ import annotations

import socket
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


@contextmanager
def sending(
    port: int, datagrams: Sequence[bytes], rounds: int = 300, period_s: float = 0.01
) -> Iterator[None]:
    """Send ``datagrams`` to 127.0.0.1:``port`` every ``period_s``, at most ``rounds`` times (about 3 s)."""
    with _sender(port, [list(datagrams)] * rounds, period_s):
        yield


@contextmanager
def streaming(port: int, datagrams: Sequence[bytes], period_s: float = 0.01) -> Iterator[None]:
    """Send each of ``datagrams`` once, one every ``period_s``, like a camera (a changing scene)."""
    with _sender(port, [[datagram] for datagram in datagrams], period_s):
        yield


@contextmanager
def _sender(port: int, bursts: Sequence[Sequence[bytes]], period_s: float) -> Iterator[None]:
    stop = threading.Event()

    def run() -> None:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender:
            sender.bind(("127.0.0.1", 0))  # never the wildcard address, even for a sender
            for burst in bursts:
                for datagram in burst:
                    sender.sendto(datagram, ("127.0.0.1", port))
                if stop.wait(period_s):
                    return

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join(timeout=5)

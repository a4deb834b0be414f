"""Shared test configuration.

Hypothesis: the ``ci`` profile (chosen when CI is set) derandomises runs, so a CI failure reproduces locally
with ``HYPOTHESIS_PROFILE=ci``; the default profile explores. Warnings are errors (pyproject), so a test that
leaks an open socket, file or port fails through its ResourceWarning.

Loopback only (shared/DESIGN.md §4): during every test a socket may bind only a loopback address (or join a
multicast group to receive), and may send only to a loopback address from a socket bound to one; a send from
an unbound socket would bind the wildcard address 0.0.0.0 and is refused too.

Logging: the ``robostack`` logger's level is put back after every test.
"""

from __future__ import annotations

import ipaddress
import logging
import os
import socket
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("default", deadline=None)
settings.register_profile("ci", deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "default"))


_INET = (socket.AF_INET, socket.AF_INET6)
_bind = socket.socket.bind
_sendto = socket.socket.sendto


def _is_loopback(host: object, *, or_group: bool = False) -> bool:
    try:
        address = ipaddress.ip_address(str(host))
    except ValueError:
        return host == "localhost"
    return address.is_loopback or (or_group and address.is_multicast)


def _loopback_bind(sock: socket.socket, address: Any) -> None:
    if sock.family in _INET and not _is_loopback(address[0], or_group=True):
        raise AssertionError(f"a test bound a socket to {address!r}: tests bind 127.0.0.1 (or a group) only")
    _bind(sock, address)


def _loopback_sendto(sock: socket.socket, data: Any, *rest: Any) -> int:
    if sock.family in _INET:
        address = rest[-1]
        if not _is_loopback(address[0]):
            raise AssertionError(f"a test sent to {address!r}: tests send to 127.0.0.1 only")
        if not _is_loopback(sock.getsockname()[0]):
            raise AssertionError(
                "a test sent from an unbound socket (it binds 0.0.0.0): bind 127.0.0.1 first"
            )
    return _sendto(sock, data, *rest)


@pytest.fixture(autouse=True)
def _loopback_only(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    monkeypatch.setattr(socket.socket, "bind", _loopback_bind)
    monkeypatch.setattr(socket.socket, "sendto", _loopback_sendto)
    yield


@pytest.fixture(autouse=True)
def _robostack_log_level() -> Iterator[None]:
    """Put the ``robostack`` logger's level back after each test: a command run in-process (``robostack
    replay``, which quiets the replayed stack's alerts) sets it for its process, and a test after it that
    reads a warning from ``caplog`` would hear nothing (tests/radio/test_link.py after tests/replay did)."""
    logger = logging.getLogger("robostack")
    level = logger.level
    yield
    logger.setLevel(level)

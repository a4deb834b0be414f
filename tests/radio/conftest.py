"""Radio test fixtures: a fake clock, and a guard that fails any test leaking a link or its writer thread."""

from __future__ import annotations

import threading
from collections.abc import Iterator

import pytest

from robostack.radio import RadioLink
from tests.firmware_proto.conftest import fwproto_binary

__all__ = ["fwproto_binary"]


class FakeClock:
    """A clock that moves only when told to (``advance``); what links and stats are given in tests."""

    def __init__(self, start: float = 100.0) -> None:
        self.now = start

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> None:
        self.now += seconds


@pytest.fixture
def clock() -> FakeClock:
    return FakeClock()


@pytest.fixture(autouse=True)
def no_leaked_links() -> Iterator[None]:
    yield
    leaked = RadioLink.open_links()
    for link in leaked:
        link.close()
    writers = [t for t in threading.enumerate() if t.name.startswith("radio-writer")]
    assert not leaked, f"test left links open: {leaked}"
    assert not writers, f"test left writer threads running: {writers}"

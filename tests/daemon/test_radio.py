"""The daemon's ``LinkKeeper`` alone: the back-off's steps, its restart after a link that worked, one report of
a failure and a rate-limited one while it lasts."""

from __future__ import annotations

import logging
import time
from collections.abc import Iterator

import pytest

from robostack.daemon import LinkKeeper, radio
from robostack.radio import LinkError, RadioLink, open_link
from tests.daemon.conftest import fail_port
from tests.radio.conftest import FakeClock


class Opener:
    """Opens ``loop://`` links, or refuses while ``refusing``; remembers when it was asked."""

    def __init__(self, clock: FakeClock) -> None:
        self.clock = clock
        self.refusing = True
        self.asked: list[float] = []
        self.links: list[RadioLink] = []

    def __call__(self, url: str) -> RadioLink:
        self.asked.append(self.clock.now)
        if self.refusing:
            raise LinkError(f"{url}: cannot open: [Errno 2] No such file or directory (test)")
        link = open_link(url, clock=self.clock, stop_robots=[0], inline_writes=True)
        self.links.append(link)
        return link


@pytest.fixture
def keeper(clock: FakeClock) -> Iterator[tuple[LinkKeeper, Opener]]:
    opener = Opener(clock)
    keeper = LinkKeeper("loop://", opener, clock=clock)
    yield keeper, opener
    keeper.close()


def opened(keeper: tuple[LinkKeeper, Opener], clock: FakeClock) -> tuple[LinkKeeper, RadioLink]:
    """The keeper with its link open."""
    link_keeper, opener = keeper
    opener.refusing = False
    link = link_keeper.ensure(clock.now)
    assert link is not None
    return link_keeper, link


def _run(keeper: LinkKeeper, clock: FakeClock, seconds: float, step: float = 0.01) -> None:
    for _ in range(round(seconds / step)):
        keeper.ensure(clock.now)
        keeper.drain(clock.now)
        clock.advance(step)


def test_the_back_off_doubles_to_its_cap(
    keeper: tuple[LinkKeeper, Opener], clock: FakeClock, caplog: pytest.LogCaptureFixture
) -> None:
    link_keeper, opener = keeper
    start = clock.now
    with caplog.at_level(logging.ERROR, logger="robostack.daemon.radio"):
        _run(link_keeper, clock, 20.0)
    gaps = [round(b - a, 2) for a, b in zip(opener.asked, opener.asked[1:], strict=False)]
    assert gaps[:7] == [0.25, 0.5, 1.0, 2.0, 4.0, 4.0, 4.0]
    assert link_keeper.state == "down" and link_keeper.failures == len(opener.asked)
    lines = [record.getMessage() for record in caplog.records]
    assert len(lines) == 2, lines  # the failure once, then "still down" after 10 s
    assert "reopening in 0.25 s (back-off doubling to 4 s)" in lines[0]
    assert "still down after" in lines[1] and opener.asked[0] == start


def test_a_link_that_worked_a_while_starts_the_back_off_again(
    keeper: tuple[LinkKeeper, Opener], clock: FakeClock, caplog: pytest.LogCaptureFixture
) -> None:
    link_keeper, opener = keeper
    _run(link_keeper, clock, 2.0)  # tries at 0, 0.25, 0.75, 1.75: the back-off is at 2 s now
    opener.refusing = False
    # the level set here: a CLI run in this process before (robostack replay) may have raised robostack's
    with caplog.at_level(logging.WARNING, logger="robostack.daemon.radio"):
        _run(link_keeper, clock, 6.0)
    assert link_keeper.state == "open" and link_keeper.opened == 1
    first = link_keeper.link
    assert first is not None and "reopened after" in caplog.text
    link_keeper.fail(clock.now, "loop://: read failed (test)")  # after 4 s up: not a flapping port
    asked = len(opener.asked)
    _run(link_keeper, clock, 0.5)
    assert opener.asked[asked] - opener.asked[asked - 1] >= 4.0  # (the try that opened it)
    assert round(opener.asked[-1] - (clock.now - 0.5), 2) == 0.25  # again from 0.25 s
    deadline = time.monotonic() + 5.0  # the failed link closes on a thread of its own (the loop never waits)
    while not first.closed and time.monotonic() < deadline:
        time.sleep(0.01)
    assert first.closed and link_keeper.opened == 2


def test_writes_that_fail_while_frames_go_out_are_not_a_failed_port(
    keeper: tuple[LinkKeeper, Opener], clock: FakeClock
) -> None:
    link_keeper, link = opened(keeper, clock)
    for k in range(20):
        link.send([])
        if k % 2:  # every other write fails: the link is poor, not gone
            link._write_errors += 1
        link_keeper.check()
    assert link_keeper.link is link and link_keeper.failures == 0


def test_a_drain_takes_what_the_link_holds_at_most_max_drain_and_counts_it(
    keeper: tuple[LinkKeeper, Opener], clock: FakeClock, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``loop://`` hears every frame we send: the drain takes them (the link's own ``drain``), at most
    ``MAX_DRAIN`` a pass (made 40 here: pyserial's loop buffer holds a few hundred frames), the rest at the
    next; ``telemetry`` counts them over every pass."""
    monkeypatch.setattr(radio, "MAX_DRAIN", 40)
    link_keeper, link = opened(keeper, clock)
    for _ in range(45):
        link.send([])
    assert link_keeper.drain(clock.now) == 40
    assert link_keeper.drain(clock.now) == 5 and link_keeper.drain(clock.now) == 0
    assert link_keeper.telemetry == 45 == link.stats().echoes_received


def test_a_read_that_fails_fails_the_link(keeper: tuple[LinkKeeper, Opener], clock: FakeClock) -> None:
    link_keeper, link = opened(keeper, clock)
    link.send([])
    fail_port(link)
    assert link_keeper.drain(clock.now) == 0
    assert link_keeper.link is None and link_keeper.failures == 1 and link_keeper.telemetry == 0
    assert link_keeper.error == "loop://: read failed: [Errno 5] Input/output error (test)"

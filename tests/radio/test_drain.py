"""``RadioLink.drain``: in one call what ``recv(0.0)`` gives call by call until ``None``, counted alike."""

from __future__ import annotations

import itertools

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from firmware_proto import Frame, RobotFault, Telemetry, TelemetryFrame, frames
from robostack.radio import RadioLink, open_link
from robostack.radio.pair import PairSerial, open_end
from tests.radio.conftest import FakeClock

_names = itertools.count()

_input = st.one_of(
    st.builds(
        lambda robot, seq, faults: frames.encode(TelemetryFrame(Telemetry(robot, seq, 15.5, faults=faults))),
        st.integers(0, 15),
        st.integers(0, 3),
        st.integers(0, 255).map(RobotFault),
    ),
    st.binary(max_size=20),  # garbage, partial frames, bare delimiters
)


def _pair(clock: FakeClock) -> tuple[RadioLink, PairSerial]:
    name = f"pair://drain-{next(_names)}"
    base = open_end(name)
    return open_link(name, clock=clock, loss_timeout=0.05), base


def _by_recv(link: RadioLink) -> list[Frame]:
    got = []
    while (frame := link.recv(0.0)) is not None:
        got.append(frame)
    return got


@settings(suppress_health_check=[HealthCheck.function_scoped_fixture], deadline=None)
@given(st.lists(st.lists(_input, max_size=8), min_size=1, max_size=5), st.integers(1, 6))
def test_drain_gives_what_recv_gives_and_counts_alike(ticks: list[list[bytes]], limit: int) -> None:
    clocks = FakeClock(), FakeClock()
    (by_drain, base_a), (by_recv, base_b) = _pair(clocks[0]), _pair(clocks[1])
    try:
        for tick, chunks in enumerate(ticks):
            for link in (by_drain, by_recv):
                link.send([])
            for base in (base_a, base_b):
                base.read(10_000)
                base.write(b"".join(chunks))
            drained: list[Frame] = []
            while batch := by_drain.drain(limit):  # a limit leaves the rest for the next call
                assert len(batch) <= limit
                drained += batch
            assert drained == _by_recv(by_recv), f"tick {tick}"
            stats_a, stats_b = by_drain.stats().as_dict(), by_recv.stats().as_dict()
            del stats_a["url"], stats_b["url"]
            assert stats_a == stats_b
            assert by_drain.health() == by_recv.health()
            for clock in clocks:
                clock.advance(0.03)  # robots and the link fall silent now and then
    finally:
        for link in (by_drain, by_recv):
            link.close()
        base_a.close()
        base_b.close()


def test_drain_counts_garbage_once_and_keeps_a_partial_frame(clock: FakeClock) -> None:
    link, base = _pair(clock)
    try:
        wire = frames.encode(TelemetryFrame(Telemetry(2, 0, 16.0)))
        base.write(b"\x05garbage\x00" + wire + wire[:5])
        got = link.drain()
        assert [frame.telemetry.robot_id for frame in got if isinstance(frame, TelemetryFrame)] == [2]
        assert sum(link.stats().errors.values()) == 1
        base.write(wire[5:])
        assert len(link.drain()) == 1 and link.drain() == []
    finally:
        link.close()
        base.close()

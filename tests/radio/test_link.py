"""RadioLink's shared behaviour, on a scripted backend and a fake clock: queueing, stats, loss, close."""

from __future__ import annotations

import logging
import threading
import time
from collections import Counter
from collections.abc import Mapping
from typing import Any

import pytest

from firmware_proto import ErrorKind, Frame, RadioFrame, RobotCommand, RobotFault, Telemetry, TelemetryFrame
from robostack.errors import RobostackError
from robostack.model.health import LinkState
from robostack.radio import LinkError, RadioFrameError, RadioLink, open_link
from robostack.radio.stats import LinkHealth, RttTracker, percentile
from tests.radio.conftest import FakeClock


class ScriptedLink(RadioLink):
    """A backend that records what it writes, can be stalled, and replays scripted input."""

    def __init__(self, clock: FakeClock, **options: Any) -> None:
        self.written: list[RadioFrame] = []
        self.inbox: list[Frame] = []
        self.errors: Counter[ErrorKind] = Counter()
        self.gate = threading.Event()
        self.gate.set()
        self.entered = threading.Event()  # the writer is inside _write (possibly stalled at the gate)
        self.wrote = threading.Semaphore(0)
        self.transport_closed = False
        super().__init__("scripted://", clock=clock, **options)

    def _encode(self, frame: RadioFrame) -> RadioFrame:
        frame.pack()
        return frame

    def _write(self, encoded: Any) -> None:
        self.entered.set()
        self.gate.wait(5.0)
        self.written.append(encoded)
        self.wrote.release()

    def _recv_internal(self, timeout: float) -> tuple[list[Frame], bool]:
        got, self.inbox = self.inbox, []
        return got, bool(got)

    def _decode_errors(self) -> Mapping[ErrorKind, int]:
        return self.errors

    def _close_transport(self) -> None:
        self.transport_closed = True


def _wait_written(link: ScriptedLink, count: int) -> None:
    for _ in range(count):
        assert link.wrote.acquire(timeout=5.0), "the writer thread did not write"


def test_send_never_blocks_and_drops_the_oldest_when_stalled(clock: FakeClock) -> None:
    link = ScriptedLink(clock, queue_size=2)
    try:
        link.gate.clear()  # the port stalls
        first = link.send([RobotCommand(1)])
        assert link.entered.wait(5.0)  # the writer took frame `first` and is stuck in _write
        started = time.perf_counter()
        seqs = [link.send([RobotCommand(1, vx=0.1 * i)]) for i in range(10)]
        assert time.perf_counter() - started < 0.5  # ten sends against a stalled port return at once
        assert link.stats().frames_dropped == 8  # queue of 2: only the newest two wait
        link.gate.set()
        _wait_written(link, 3)
        assert [f.seq for f in link.written] == [first, *seqs[-2:]]
    finally:
        link.close()


def test_close_sends_stop_frames_to_every_robot_first(clock: FakeClock) -> None:
    link = ScriptedLink(clock, stop_repeats=2)
    link.send([RobotCommand(4, vx=2.0)])
    _wait_written(link, 1)
    link.close()
    assert link.transport_closed
    stops = link.written[1:]
    assert len(stops) == 2
    for frame in stops:
        assert [c.robot_id for c in frame.commands] == list(range(16))
        assert all(c.stop and c.vx == 0 for c in frame.commands)
    assert stops[1].seq == stops[0].seq + 1
    link.close()  # twice is fine
    with pytest.raises(LinkError):
        link.send([RobotCommand(1)])


def test_close_discards_stale_queued_commands(clock: FakeClock) -> None:
    link = ScriptedLink(clock, stop_robots=[2, 5], stop_repeats=1)
    link.gate.clear()
    link.send([RobotCommand(2, vx=1.0)])
    assert link.entered.wait(5.0)
    link.send([RobotCommand(2, vx=3.0)])  # still queued when close() starts: must never go out
    closer = threading.Thread(target=link.close)
    closer.start()
    for _ in range(500):  # close() has replaced the queue by the stop frame once `closed` is set
        if link.closed:
            break
        time.sleep(0.01)
    link.gate.set()
    closer.join(5.0)
    assert [c.vx for c in link.written[0].commands] == [1.0]
    assert [(c.robot_id, c.stop) for c in link.written[-1].commands] == [(2, True), (5, True)]
    assert len(link.written) == 2


def test_an_unencodable_command_is_an_error_naming_the_field(clock: FakeClock) -> None:
    with ScriptedLink(clock) as link:
        with pytest.raises(RadioFrameError) as caught:
            link.send([RobotCommand(1), RobotCommand(2, omega=float("nan"))])
        assert caught.value.field == "commands[1].omega"
        assert isinstance(caught.value, RobostackError) and isinstance(caught.value, ValueError)
        assert caught.value.kind is ErrorKind.VALUE


def test_round_trip_times_from_the_sequence_echo(clock: FakeClock) -> None:
    with ScriptedLink(clock) as link:
        for delay_ms in (1, 2, 3, 4, 10):
            seq = link.send([])
            _wait_written(link, 1)
            clock.advance(delay_ms / 1000)
            # robot 1 echoes twice: only its first echo of a seq is a round trip
            link.inbox = [TelemetryFrame(Telemetry(1, seq)), TelemetryFrame(Telemetry(1, seq))]
            assert isinstance(link.recv(), TelemetryFrame)
            assert isinstance(link.recv(), TelemetryFrame)
        rtt = link.stats().rtt
        assert rtt is not None
        assert rtt.samples == 5
        assert (rtt.p50, rtt.max) == pytest.approx((0.003, 0.010))
        assert link.stats().telemetry_received == 10


def test_telemetry_age_and_link_loss_are_reported(clock: FakeClock, caplog: pytest.LogCaptureFixture) -> None:
    with ScriptedLink(clock, loss_timeout=0.2) as link:
        link.send([])
        _wait_written(link, 1)
        link.inbox = [TelemetryFrame(Telemetry(1, 0)), TelemetryFrame(Telemetry(2, 0))]
        link.recv()
        link.recv()
        clock.advance(0.1)
        link.inbox = [TelemetryFrame(Telemetry(2, 0))]
        link.recv()
        stats = link.stats()
        assert stats.telemetry_age == {1: pytest.approx(0.1), 2: 0.0}
        assert not stats.lost_robots and not stats.link_lost
        clock.advance(0.15)
        with caplog.at_level(logging.WARNING):
            stats = link.stats()
        assert stats.lost_robots == (1,) and not stats.link_lost
        assert "robot 1 silent" in caplog.text
        clock.advance(0.1)
        assert link.stats().lost_robots == (1, 2) and link.stats().link_lost
        link.inbox = [TelemetryFrame(Telemetry(1, 0))]
        link.recv()
        assert link.stats().lost_robots == (2,) and not link.stats().link_lost


def _tick(link: ScriptedLink, clock: FakeClock, *telemetry: Telemetry) -> None:
    """One control tick: a frame out, the robots' telemetry in, 10 ms on."""
    link.send([])
    _wait_written(link, 1)
    link.inbox = [TelemetryFrame(answer) for answer in telemetry]
    while link.recv() is not None:
        pass
    clock.advance(0.01)


def test_a_downlink_loss_is_told_by_the_robots_radio_timeout(clock: FakeClock) -> None:
    with ScriptedLink(clock, loss_timeout=0.5) as link:
        assert link.health() == LinkHealth(LinkState.UNKNOWN)
        for seq in range(5):
            _tick(link, clock, Telemetry(1, seq), Telemetry(2, seq))
        assert link.health() == LinkHealth(LinkState.OK)
        _tick(link, clock, Telemetry(1, 4, faults=RobotFault.RADIO_TIMEOUT), Telemetry(2, 4))
        assert link.health() == LinkHealth(LinkState.OK, (), {1: RobotFault.RADIO_TIMEOUT})  # one deaf robot
        _tick(link, clock, *(Telemetry(robot, 4, faults=RobotFault.RADIO_TIMEOUT) for robot in (1, 2)))
        assert link.health().state is LinkState.DOWNLINK_LOST


def test_a_downlink_loss_is_told_by_a_frozen_echo(clock: FakeClock) -> None:
    """Robots without a watchdog bit still echo the last frame they heard: frozen for the loss timeout while
    we kept sending, the downlink is lost; a robot that hears again clears it."""
    with ScriptedLink(clock, loss_timeout=0.5) as link:
        for seq in range(5):
            _tick(link, clock, Telemetry(1, seq))
        for _ in range(45):
            _tick(link, clock, Telemetry(1, 4))
        assert link.health().state is LinkState.OK
        for _ in range(10):
            _tick(link, clock, Telemetry(1, 4))
        assert link.health().state is LinkState.DOWNLINK_LOST
        _tick(link, clock, Telemetry(1, 60))
        assert link.health().state is LinkState.OK


def test_an_idle_link_is_not_a_lost_downlink(clock: FakeClock) -> None:
    with ScriptedLink(clock, loss_timeout=0.5) as link:
        _tick(link, clock, Telemetry(1, 0))
        for _ in range(100):  # we send nothing; the robot keeps echoing our one frame
            link.inbox = [TelemetryFrame(Telemetry(1, 0))]
            link.recv()
            clock.advance(0.01)
        assert link.health().state is LinkState.OK


def test_malformed_input_is_counted_and_logged_at_a_bounded_rate(
    clock: FakeClock, caplog: pytest.LogCaptureFixture
) -> None:
    with ScriptedLink(clock) as link, caplog.at_level(logging.WARNING):
        for _ in range(50):
            link.errors[ErrorKind.CRC] += 1
            assert link.recv() is None
            clock.advance(0.01)
        clock.advance(10.0)
        link.errors[ErrorKind.CRC] += 1
        link.recv()
        assert link.stats().errors == {"crc": 51}
        lines = [r for r in caplog.records if "malformed" in r.getMessage()]
        assert len(lines) == 2
        assert "49 more" in lines[1].getMessage()


def test_recv_with_a_bad_timeout_and_after_close(clock: FakeClock) -> None:
    link = ScriptedLink(clock)
    with pytest.raises(ValueError, match="timeout"):
        link.recv(timeout=float("nan"))
    link.close()
    with pytest.raises(LinkError):
        link.recv()


def test_rtt_tracker_forgets_old_sequence_numbers() -> None:
    tracker = RttTracker()
    for seq in range(2000):
        tracker.sent(seq, float(seq))
    assert tracker.echoed(5, 3, 10_000.0) is None  # long forgotten
    assert tracker.echoed(5, 1999, 1999.5) == 0.5
    assert percentile([1.0, 2.0, 3.0, 4.0], 50) == 2.0 and percentile([1.0], 99) == 1.0


def test_stats_are_plain_data(clock: FakeClock) -> None:
    with open_link("loop://", clock=clock) as link:
        link.send([RobotCommand(3)])
        assert link.recv(timeout=1.0) is not None
        data = link.stats().as_dict()
        assert data["echoes_received"] == 1 and data["url"] == "loop://"
        assert set(data) >= {"frames_sent", "frames_dropped", "errors", "rtt", "telemetry_age", "link_lost"}

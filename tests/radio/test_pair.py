"""``pair://<name>``: an in-process serial cable (robostack.radio.pair) and ``RadioLink.flush``."""

from __future__ import annotations

import threading
from collections.abc import Iterator, Mapping
from typing import Any

import pytest

from firmware_proto import ErrorKind, Frame, RadioFrame, RobotCommand, Telemetry, TelemetryFrame, frames
from robostack.errors import ConfigError
from robostack.radio import LinkError, RadioLink, open_link
from robostack.radio.pair import PairSerial, cable_names, open_end
from tests.radio.conftest import FakeClock


@pytest.fixture(autouse=True)
def no_leaked_cables() -> Iterator[None]:
    before = set(cable_names())
    yield
    assert set(cable_names()) <= before, "a test left a pair:// end open"


def test_bytes_written_on_one_end_are_read_on_the_other_without_boundaries() -> None:
    a, b = open_end("pair://t1"), open_end("pair://t1")
    try:
        assert (a.end, b.end) == (0, 1)
        a.write(b"\x01\x02")
        a.write(b"\x03")
        assert b.in_waiting == 3
        assert b.read(10) == b"\x01\x02\x03"  # one stream: the two writes are not two messages
        assert b.read(10) == b""
        b.write(b"back")
        assert a.read(2) == b"ba" and a.read(5) == b"ck"
        assert a.in_waiting == 0
    finally:
        a.close()
        b.close()
    assert "t1" not in cable_names()


def test_a_third_end_is_refused_and_a_closed_name_is_forgotten() -> None:
    a, b = open_end("pair://t2"), open_end("pair://t2")
    with pytest.raises(OSError, match="both ends"):
        PairSerial("pair://t2", timeout=0)
    a.close()
    a.close()  # safe twice
    b.write(b"lost")  # nobody at the other end: gone, as on a cut wire
    c = open_end("pair://t2")
    assert c.read(10) == b""
    c.close()
    b.close()


def test_a_read_with_a_timeout_waits_for_bytes() -> None:
    a, b = open_end("pair://t3"), open_end("pair://t3")
    try:
        b.timeout = 0.01
        assert b.read(1) == b""  # nothing came within the timeout
        writer = threading.Timer(0.01, a.write, args=(b"x",))
        writer.start()
        b.timeout = 2.0
        assert b.read(1) == b"x"
        writer.join()
    finally:
        a.close()
        b.close()


def test_open_link_on_pair_sends_cobs_frames_and_reads_telemetry(clock: FakeClock) -> None:
    base = open_end("pair://t4")
    try:
        with open_link("pair://t4", clock=clock) as link:
            seq = link.send([RobotCommand(3, vx=1.25, vy=-0.5, omega=2.0, dribbler=0.5)])
            assert link.flush(1.0)
            wire = base.read(1000)
            # a 0x00 first (ends any partial frame), then the frame; its record bytes are SPEC.md §9's
            assert wire[0] == 0
            assert wire[1:] == frames.encode(
                RadioFrame(seq, (RobotCommand(3, 1.25, -0.5, 2.0, dribbler=0.5),))
            )
            assert bytes.fromhex("03e20483") in wire
            base.write(frames.encode(TelemetryFrame(Telemetry(3, seq_echo=seq, battery=16.0))))
            clock.advance(0.004)
            got = link.recv(0.0)
            assert isinstance(got, TelemetryFrame) and got.telemetry.seq_echo == seq
            assert link.stats().rtt is not None and link.stats().rtt.p50 == pytest.approx(0.004)  # type: ignore[union-attr]
            base.write(b"\x05garbage\x00")
            assert link.recv(0.0) is None
            assert link.stats().errors  # counted, not raised
    finally:
        base.close()


@pytest.mark.parametrize("url", ["pair://", "pair://name?x=1"])
def test_a_pair_url_without_a_name_is_a_config_error(url: str, clock: FakeClock) -> None:
    with pytest.raises(ConfigError, match="name"):
        open_link(url, clock=clock)


def test_a_busy_pair_is_a_link_error(clock: FakeClock) -> None:
    a, b = open_end("pair://t5"), open_end("pair://t5")
    try:
        with pytest.raises(LinkError, match="cannot open"):
            open_link("pair://t5", clock=clock)
    finally:
        a.close()
        b.close()


class GatedLink(RadioLink):
    """A link whose writes wait for a gate: a stalled transport, to see flush() wait and time out."""

    def __init__(self, clock: FakeClock) -> None:
        self.gate = threading.Event()
        self.written: list[bytes] = []
        super().__init__("gated://", clock=clock, queue_size=8, close_timeout=1.0)

    def _encode(self, frame: RadioFrame) -> bytes:
        return frames.encode(frame)

    def _write(self, encoded: Any) -> None:
        self.gate.wait(5.0)
        self.written.append(encoded)

    def _recv_internal(self, timeout: float) -> tuple[list[Frame], bool]:
        return [], False

    def _decode_errors(self) -> Mapping[ErrorKind, int]:
        return {}

    def _close_transport(self) -> None:
        self.gate.set()


def test_flush_waits_for_the_frame_being_written_not_only_the_queue(clock: FakeClock) -> None:
    link = GatedLink(clock)
    try:
        link.send([])
        link.send([])
        assert link.flush(0.05) is False  # the writer holds a frame it cannot write yet
        assert link.written == []
        link.gate.set()
        assert link.flush(2.0) is True
        assert len(link.written) == 2  # when flush returns True, every frame reached the transport
        assert link.flush(0.0) is True  # nothing queued: true at once
        with pytest.raises(ValueError, match="timeout"):
            link.flush(-1.0)
    finally:
        link.close()


def test_after_flush_the_other_end_holds_every_frame_sent(clock: FakeClock) -> None:
    base = open_end("pair://t6")
    try:
        with open_link("pair://t6", clock=clock, queue_size=64) as link:
            base.read(1)  # the opening 0x00
            for _ in range(50):
                seq = link.send([RobotCommand(1, vx=0.5)])
                assert link.flush(1.0)
                assert base.read(1000) == frames.encode(RadioFrame(seq, (RobotCommand(1, vx=0.5),)))
    finally:
        base.close()


def test_a_pair_link_writes_inline_without_a_writer_thread() -> None:
    import threading

    from firmware_proto import RobotCommand
    from robostack.radio import open_link
    from robostack.radio.pair import open_end

    before = {thread.name for thread in threading.enumerate()}
    with open_link("pair://inline-test", clock=lambda: 0.0) as link:
        end = open_end("pair://inline-test")
        try:
            end.read(end.in_waiting)  # the link's opening delimiter
            link.send([RobotCommand(3, vx=1.0)])
            assert end.in_waiting > 0  # there at once: no flush, no thread
            assert link.flush(0.0)
            assert {thread.name for thread in threading.enumerate()} == before
        finally:
            end.close()


def test_an_end_dropped_while_open_is_released_later_and_never_deadlocks() -> None:
    """A leaked end's finaliser may run inside another end's ``open`` (a garbage collection while the registry's
    lock is held): it must not take that lock, and the end is released at the next open."""
    import threading

    from robostack.radio import pair

    leaked = pair.open_end("pair://leaked-end")
    finalised = threading.Event()

    def finalise() -> None:
        leaked.__del__()  # what the garbage collector calls
        finalised.set()

    with pair._registry_lock:  # as inside open(): the old finaliser closed the end here and blocked for ever
        worker = threading.Thread(target=finalise, daemon=True)
        worker.start()
        assert finalised.wait(2.0), "the finaliser waited for the registry's lock"
    assert not leaked.is_open
    first, second = (
        pair.open_end("pair://leaked-end"),
        pair.open_end("pair://leaked-end"),
    )  # both ends free again
    try:
        first.write(b"x")
        assert second.read(1) == b"x"
    finally:
        first.close()
        second.close()
    assert "leaked-end" not in pair.cable_names()

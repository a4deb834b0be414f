"""``RadioLink.tap``: every frame sent (the bytes written) and received, for a recorder; nothing else changes."""

from __future__ import annotations

import uuid

from firmware_proto import RadioFrame, RobotCommand, Telemetry, TelemetryFrame, frames
from robostack.radio import open_link
from robostack.radio.pair import open_end
from tests.radio.conftest import FakeClock


def test_the_tap_sees_the_bytes_written_and_the_frames_received(clock: FakeClock) -> None:
    tapped: list[tuple[str, bytes]] = []
    base = open_end("pair://tap1")
    try:
        link = open_link("pair://tap1", clock=clock, stop_robots=(3,), stop_repeats=2)
        link.tap = lambda direction, data: tapped.append((direction, data))
        seq = link.send([RobotCommand(3, vx=1.25)])
        assert link.flush(1.0)
        wire = base.read(1000)
        assert tapped == [("tx", wire[1:])]  # exactly what went on the cable (after the opening 0x00)
        telemetry = frames.encode(TelemetryFrame(Telemetry(3, seq_echo=seq, battery=16.0)))
        base.write(telemetry + b"\x05garbage\x00")
        assert isinstance(link.recv(0.0), TelemetryFrame)
        assert link.recv(0.0) is None
        assert tapped[1:] == [("rx", telemetry)]  # the garbage is counted by the link, not tapped
        link.close()
        stops = [frames.decode(data) for direction, data in tapped[2:] if direction == "tx"]
        assert stops == [
            RadioFrame(seq + 1, (RobotCommand.halt(3),)),
            RadioFrame(seq + 2, (RobotCommand.halt(3),)),
        ]
    finally:
        base.close()


def test_on_can_the_tap_sees_the_frame_in_its_serial_encoding(clock: FakeClock) -> None:
    tapped: list[tuple[str, bytes]] = []
    with open_link(f"can://virtual/tap-{uuid.uuid4().hex[:8]}", clock=clock, stop_repeats=1) as link:
        link.tap = lambda direction, data: tapped.append((direction, data))
        seq = link.send([RobotCommand(1, vy=0.5)])
        assert link.flush(1.0)
        link.tap = None
    assert tapped == [("tx", frames.encode(RadioFrame(seq, (RobotCommand(1, vy=0.5),))))]

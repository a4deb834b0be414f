"""The same link behaviour over every transport: loop://, a pty pair, socket:// and a python-can virtual bus.

Each test plays the robot side by hand with firmware_proto, exactly as a firmware would: it reads the
commands, answers with telemetry echoing the seq, and checks the stop frames ``close()`` sends.
"""

from __future__ import annotations

import os
import pty
import select
import socket
import time

import can
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from firmware_proto import (
    CanAssembler,
    CanFrame,
    RadioFrame,
    RobotCommand,
    StreamDecoder,
    Telemetry,
    TelemetryFrame,
    can_mapping,
    frames,
)
from robostack.radio import open_link
from tests.firmware_proto.strategies import radio_frames

COMMANDS = [RobotCommand(3, vx=1.25, vy=-0.5, omega=2.0), RobotCommand(7, kick_speed=3.0)]


def _assert_stop_frames(received: list[frames.Frame], repeats: int = 3) -> None:
    stops = [f for f in received if isinstance(f, RadioFrame) and all(c.stop for c in f.commands)]
    assert len(stops) == repeats
    for frame in stops:
        assert sorted(c.robot_id for c in frame.commands) == list(range(16))
        assert all(c.vx == c.vy == c.omega == 0 for c in frame.commands)
    assert received[-repeats:] == stops  # nothing after the stops


def test_loop_echoes_every_frame_and_measures_the_round_trip() -> None:
    with open_link("loop://", clock=time.monotonic) as link:
        sent, got = [], []
        for _ in range(5):
            sent.append(link.send(COMMANDS))
            got.append(link.recv(timeout=1.0))
        assert [f.seq for f in got if isinstance(f, RadioFrame)] == sent
        assert got[0] == RadioFrame.unpack(RadioFrame(sent[0], tuple(COMMANDS)).pack())
        stats = link.stats()
        assert stats.frames_sent == 5 and stats.echoes_received == 5
        assert stats.rtt is not None and stats.rtt.samples == 5 and 0 <= stats.rtt.p50 < 1.0
        assert link.recv(timeout=0.0) is None


def _read_all(fd: int, quiet: float = 0.2) -> bytes:
    data = b""
    while select.select([fd], [], [], quiet)[0]:
        chunk = os.read(fd, 4096)
        if not chunk:
            break
        data += chunk
    return data


def test_pty_pair_carries_commands_telemetry_and_the_stop_on_close() -> None:
    master, slave = pty.openpty()
    try:
        link = open_link(f"{os.ttyname(slave)}?baud=115200", clock=time.monotonic)
        with link:
            seq = link.send(COMMANDS)
            robot = StreamDecoder()
            heard = robot.feed(_read_all(master))
            assert heard == [RadioFrame.unpack(RadioFrame(seq, tuple(COMMANDS)).pack())]
            os.write(master, b"\x13\x37\x00" + frames.encode(TelemetryFrame(Telemetry(3, seq, battery=16.0))))
            answer = link.recv(timeout=2.0)
            assert answer == TelemetryFrame(Telemetry(3, seq, battery=16.0))
            stats = link.stats()
            assert stats.telemetry_received == 1 and stats.rtt is not None
            assert stats.errors == {"cobs": 1}  # the two garbage bytes before a delimiter
        _assert_stop_frames(robot.feed(_read_all(master)))
    finally:
        os.close(master)
        os.close(slave)


def test_socket_url_to_a_local_tcp_peer() -> None:
    with socket.create_server(("127.0.0.1", 0)) as server:
        port = server.getsockname()[1]
        link = open_link(f"socket://127.0.0.1:{port}", clock=time.monotonic)
        peer, _ = server.accept()
        with peer, link:
            peer.settimeout(2.0)
            seq = link.send(COMMANDS)
            robot = StreamDecoder()
            got: list[frames.Frame] = []
            while not got:
                got += robot.feed(peer.recv(4096))
            assert isinstance(got[0], RadioFrame) and got[0].seq == seq
            peer.sendall(frames.encode(TelemetryFrame(Telemetry(7, seq, kicker_charged=True))))
            answer = link.recv(timeout=2.0)
            assert isinstance(answer, TelemetryFrame) and answer.telemetry.kicker_charged
            link.close()
            data = b""
            while chunk := peer.recv(4096):
                data += chunk
            _assert_stop_frames(robot.feed(data))


def _drain(bus: can.BusABC, quiet: float = 0.2) -> list[CanFrame]:
    out = []
    while (message := bus.recv(quiet)) is not None:
        out.append(CanFrame(message.arbitration_id, bytes(message.data)))
    return out


def test_virtual_can_bus(request: pytest.FixtureRequest) -> None:
    channel = f"robostack-{request.node.name}"
    robot = can.Bus(interface="virtual", channel=channel)
    try:
        with open_link(f"can://virtual/{channel}", clock=time.monotonic) as link:
            seq = link.send(COMMANDS)
            heard = _drain(robot)
            assert [c.arbitration_id for c in heard] == [0x100, 0x113, 0x117]
            assert can_mapping.decode(heard) == RadioFrame.unpack(RadioFrame(seq, tuple(COMMANDS)).pack())
            reply = can_mapping.encode(TelemetryFrame(Telemetry(3, seq, ball_in_dribbler=True)))[0]
            robot.send(
                can.Message(arbitration_id=0x7FF, data=b"\x01", is_extended_id=False)
            )  # not ours: ignored
            robot.send(
                can.Message(arbitration_id=reply.arbitration_id, data=reply.data, is_extended_id=False)
            )
            answer = None
            for _ in range(5):
                answer = answer or link.recv(timeout=1.0)
            assert answer == TelemetryFrame(Telemetry(3, seq, ball_in_dribbler=True))
            assert link.stats().rtt is not None
        stops = CanAssembler().feed(_drain(robot))
        _assert_stop_frames(stops)
    finally:
        robot.shutdown()


HARDWARE_URL = os.environ.get("ROBOSTACK_RADIO_URL")


@pytest.mark.skipif(
    not HARDWARE_URL, reason="set ROBOSTACK_RADIO_URL to a link whose robots answer with telemetry"
)
def test_a_real_link_echoes_the_sequence_number() -> None:
    """The same contract on hardware (python-can's pattern): a keep-alive goes out, a telemetry echoes it."""
    assert HARDWARE_URL is not None
    with open_link(HARDWARE_URL, clock=time.monotonic) as link:
        seq = link.send([])  # moves no robot
        deadline = time.monotonic() + 2.0
        echoed = False
        while not echoed and time.monotonic() < deadline:
            frame = link.recv(timeout=0.1)
            echoed = isinstance(frame, TelemetryFrame) and frame.telemetry.seq_echo == seq
        assert echoed, link.stats()


@settings(max_examples=25)
@given(st.lists(radio_frames(), min_size=1, max_size=4))
def test_loop_delivers_any_frames_exactly_as_decoded(sent: list[RadioFrame]) -> None:
    with open_link("loop://", clock=time.monotonic, queue_size=8) as link:
        seqs = [link.send(frame.commands) for frame in sent]
        got = []
        for _ in range(len(sent) * 10):
            frame = link.recv(timeout=0.5)
            if frame is not None:
                got.append(frame)
            if len(got) == len(sent):
                break
        assert [(f.seq, f.pack()[5:-4]) for f in got if isinstance(f, RadioFrame)] == [
            (seq, RadioFrame(seq, frame.commands).pack()[5:-4]) for seq, frame in zip(seqs, sent, strict=True)
        ]

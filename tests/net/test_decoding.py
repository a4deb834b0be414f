"""Decoding receivers under fire: garbage and valid datagrams over loopback, counted, never raising."""

from __future__ import annotations

import logging
import socket

import pytest

from robostack.model.world import TeamColor
from robostack.referee.codec import encode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage
from robostack.referee.receiver import open_referee
from robostack.vision.codec import encode_detection
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from robostack.vision.receiver import open_tracker, open_vision
from robostack.vision.tracker_packet import TrackedFrame, TrackerPacket, encode_tracked
from tests.fuzz.mutations import hostile
from tests.net.test_udp import drain

FRAME = DetectionFrame(1, 7, 10.0, 10.001, balls=(BallDetection(0.5, -0.5, 0.9),))
REFEREE = RefereeMessage(1.0, Stage.NORMAL_FIRST_HALF, RefereeCommand.STOP, 3, 0.5)
TRACKED = TrackerPacket("uuid", "test", TrackedFrame(1, 2.0))


@pytest.mark.parametrize(
    ("opener", "valid"),
    [
        (open_vision, encode_detection(FRAME)),
        (open_referee, encode_referee(REFEREE)),
        (open_tracker, encode_tracked(TRACKED)),
    ],
)
def test_a_receiver_keeps_counting_through_hostile_traffic(
    opener, valid: bytes, caplog: pytest.LogCaptureFixture
) -> None:
    datagrams = hostile([valid], [], 150, seed=4) + [valid] * 10
    with (
        opener("127.0.0.1", 0, clock=lambda: 5.0) as receiver,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender,
    ):
        sender.bind(("127.0.0.1", 0))
        for payload in datagrams:
            sender.sendto(payload, ("127.0.0.1", receiver.receiver.port))
        got = drain(receiver, len(datagrams))
    assert [item.payload for item in got] == datagrams  # every byte string comes back, for the recorder
    assert all((item.message is None) != (item.rejection is None) for item in got)
    assert receiver.accepted + receiver.rejections.total == len(datagrams)
    assert receiver.accepted >= 10 and receiver.rejections.total > 0
    assert all(item.message is not None for item in got[-10:])
    # every datagram came at the same receive time: one log line per kind, however many were dropped
    warnings = [record for record in caplog.records if record.levelno == logging.WARNING]
    assert len(warnings) == len(receiver.rejections.counts) + len(receiver.partial.counts)


def test_a_partly_accepted_datagram_is_counted_as_partial(caplog: pytest.LogCaptureFixture) -> None:
    """One robot with an id above 15 is dropped from its frame: the datagram is accepted, the drop counted."""
    bad_robot = DetectionFrame(
        1, 8, 10.0, 10.001, robots=(RobotDetection(TeamColor.BLUE, 3, 0.0, 0.0, 0.0, 0.9),)
    )
    datagram = encode_detection(bad_robot).replace(b"\x10\x03", b"\x10\x10")  # robot_id 3 -> 16
    with (
        open_vision("127.0.0.1", 0, clock=lambda: 5.0) as receiver,
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender,
    ):
        sender.bind(("127.0.0.1", 0))
        sender.sendto(datagram, ("127.0.0.1", receiver.receiver.port))
        (got,) = drain(receiver, 1)
    assert (
        got.message is not None and got.message.detection is not None and got.message.detection.robots == ()
    )
    assert receiver.accepted == 1 and receiver.rejections.total == 0
    assert receiver.partial.as_dict() == {"detection_absurd_value": 1}

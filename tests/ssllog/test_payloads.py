"""Record payload schemas and the guess for MessageUnknown records."""

from __future__ import annotations

import pytest

from robostack.model.world import FieldGeometry
from robostack.proto import ssl_vision_wrapper_tracked_pb2
from robostack.referee.codec import encode_referee
from robostack.referee.messages import RefereeCommand, RefereeMessage, Stage
from robostack.ssllog.format import MessageType
from robostack.ssllog.payloads import guess_type, parse_payload
from robostack.vision.codec import encode_detection, encode_geometry
from robostack.vision.detections import DetectionFrame
from tests.wire import nested, uint

REFEREE = encode_referee(RefereeMessage(1.0, Stage.NORMAL_FIRST_HALF, RefereeCommand.HALT, 0, 1.0))
TRACKED = ssl_vision_wrapper_tracked_pb2.TrackerWrapperPacket(uuid="abc").SerializeToString()
LEGACY_FIELD = b"".join(uint(number, 100 * number) for number in range(1, 15))


@pytest.mark.parametrize(
    ("payload", "kind"),
    [
        (REFEREE, MessageType.SSL_REFBOX_2013),
        (TRACKED, MessageType.SSL_VISION_TRACKER_2020),
        (encode_detection(DetectionFrame(1, 2, 3.0, 4.0)), MessageType.SSL_VISION_2014),
        (encode_geometry(FieldGeometry.division_a()), MessageType.SSL_VISION_2014),
        (nested(2, nested(1, LEGACY_FIELD)), MessageType.SSL_VISION_2010),
        (b"\xff\xff", None),
        (b"", None),
    ],
)
def test_unknown_records_are_typed_by_what_parses(payload: bytes, kind: MessageType | None) -> None:
    assert guess_type(payload) is kind


def test_payloads_parse_with_their_schema() -> None:
    message = parse_payload(MessageType.SSL_REFBOX_2013, REFEREE)
    assert message is not None and type(message).__name__ == "Referee"
    assert parse_payload(MessageType.SSL_REFBOX_2013, b"\x08\x01") is None  # required fields missing
    assert parse_payload(MessageType.BLANK, b"") is None
    assert parse_payload(99, b"") is None

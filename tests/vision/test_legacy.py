"""The 2014 legacy datagram: golden bytes built by hand."""

from __future__ import annotations

import pytest

from robostack.model.world import FieldGeometry
from robostack.vision.codec import VisionDecodeError
from robostack.vision.legacy import decode_vision_legacy
from tests.vision.test_codec import FRAME
from tests.wire import nested, uint

# line_width, field_length, field_width, boundary_width, referee_width, goal_width, goal_depth, goal_wall_width,
# center_circle_radius, defense_radius, defense_stretch, free_kick_from_defense_dist,
# penalty_spot_from_field_line_dist, penalty_line_from_spot_dist  (the 2014 Division A field)
LEGACY_2014 = [10, 9000, 6000, 250, 425, 1000, 180, 20, 500, 1000, 500, 200, 1000, 400]
FIELD = b"".join(uint(number, value) for number, value in enumerate(LEGACY_2014, 1))


def test_a_legacy_geometry_reads_with_its_own_field_numbers() -> None:
    packet = decode_vision_legacy(nested(2, nested(1, FIELD)))
    assert packet.detection is None
    assert packet.geometry == FieldGeometry(
        length=9.0, width=6.0, goal_width=1.0, goal_depth=0.18, boundary_width=0.25,
        boundary_width_goal_line=0.25, penalty_area_depth=1.0, penalty_area_width=2.5,
        center_circle_radius=0.5, line_thickness=0.01, goal_center_to_penalty_mark=3.5,
    )  # fmt: skip


def test_a_legacy_detection_is_the_modern_frame() -> None:
    packet = decode_vision_legacy(nested(1, FRAME))
    assert packet.detection is not None and packet.detection.frame_number == 42


@pytest.mark.parametrize(
    ("datagram", "kind"),
    [
        (b"", "empty"),
        (b"\xff", "not_protobuf"),
        (
            nested(2, nested(1, b"".join(uint(n, v) for n, v in enumerate(LEGACY_2014[:-2], 1)))),
            "missing_required",
        ),
        (nested(2, nested(1, FIELD.replace(uint(2, 9000), uint(2, 0)))), "absurd_value"),
    ],
)
def test_unusable_legacy_datagrams_are_rejected_by_kind(datagram: bytes, kind: str) -> None:
    with pytest.raises(VisionDecodeError) as caught:
        decode_vision_legacy(datagram)
    assert caught.value.kind == kind

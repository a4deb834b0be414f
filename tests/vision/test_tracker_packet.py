"""Tracked vision (TrackerWrapperPacket): golden bytes built by hand, round trips, rejections, fuzz."""

from __future__ import annotations

import contextlib
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.model.world import TeamColor
from robostack.vision.codec import VisionDecodeError
from robostack.vision.tracker_packet import (
    KickedBall,
    TrackedBall,
    TrackedFrame,
    TrackedRobot,
    TrackerPacket,
    decode_tracked,
    encode_tracked,
)
from tests.wire import f32, f64, nested, text, uint

BALL = (
    nested(1, f32(1, 1.5) + f32(2, -0.25) + f32(3, 0.0))
    + nested(2, f32(1, 2.0) + f32(2, 0.0) + f32(3, 0.5))
    + f32(3, 0.75)
)
ROBOT = (
    nested(1, uint(1, 7) + uint(2, 2)) + nested(2, f32(1, -3.0) + f32(2, 1.0)) + f32(3, 0.5) + f32(5, -1.25)
)
KICK = (
    nested(1, f32(1, 0.0) + f32(2, 0.0))
    + nested(2, f32(1, 5.0) + f32(2, 0.0) + f32(3, 1.0))
    + f64(3, 99.5)
    + nested(6, uint(1, 3) + uint(2, 1))
)
FRAME = (
    uint(1, 77)
    + f64(2, 100.0)
    + nested(3, BALL)
    + nested(4, ROBOT)
    + nested(5, KICK)
    + uint(6, 1)
    + uint(6, 3)
)
PACKET = text(1, "tracker-uuid") + text(2, "TIGERs") + nested(3, FRAME)


def test_a_hand_built_tracker_packet_decodes_in_metres() -> None:
    assert decode_tracked(PACKET) == TrackerPacket(
        uuid="tracker-uuid",
        source_name="TIGERs",
        frame=TrackedFrame(
            frame_number=77,
            timestamp=100.0,
            balls=(TrackedBall((1.5, -0.25, 0.0), (2.0, 0.0, 0.5), 0.75),),
            robots=(TrackedRobot(TeamColor.BLUE, 7, -3.0, 1.0, 0.5, angular_velocity=-1.25),),
            kicked_ball=KickedBall((0.0, 0.0), (5.0, 0.0, 1.0), 99.5, kicker=(TeamColor.YELLOW, 3)),
            capabilities=(1, 3),
        ),
    )


@pytest.mark.parametrize(
    ("datagram", "kind"),
    [
        (b"", "empty"),
        (text(2, "no uuid"), "missing_required"),
        (b"\x0a\x05ab", "not_protobuf"),
        (PACKET.replace(f32(1, 1.5), f32(1, math.nan)), "non_finite"),
        (PACKET.replace(f32(1, 2.0), f32(1, 1000.0)), "absurd_value"),  # a 1 km/s ball
        (PACKET.replace(f32(3, 0.75), f32(3, 2.0)), "absurd_value"),  # visibility > 1
    ],
)
def test_unusable_tracker_packets_are_rejected_by_kind(datagram: bytes, kind: str) -> None:
    with pytest.raises(VisionDecodeError) as caught:
        decode_tracked(datagram)
    assert caught.value.kind == kind


f32_values = st.integers(-(2**18), 2**18).map(lambda value: value / 2**12)  # ±64, exact in float32
vec2 = st.tuples(f32_values, f32_values)
vec3 = st.tuples(f32_values, f32_values, f32_values)
colors = st.sampled_from(TeamColor)
frames = st.builds(
    TrackedFrame,
    frame_number=st.integers(0, 2**32 - 1),
    timestamp=st.floats(0, 2e9),
    balls=st.lists(
        st.builds(TrackedBall, vec3, st.none() | vec3, st.none() | st.sampled_from([0.0, 0.5, 1.0])),
        max_size=3,
    ).map(tuple),
    robots=st.lists(
        st.builds(
            TrackedRobot,
            colors,
            st.integers(0, 15),
            f32_values,
            f32_values,
            f32_values,
            st.none() | vec2,
            st.none() | f32_values,
        ),
        max_size=22,
    ).map(tuple),
    kicked_ball=st.none()
    | st.builds(
        KickedBall,
        vec2,
        vec3,
        st.floats(0, 2e9),
        st.none() | st.floats(0, 2e9),
        st.none() | vec2,
        st.none() | st.tuples(colors, st.none() | st.integers(0, 15)),
    ),
    capabilities=st.lists(st.integers(0, 3), max_size=3).map(tuple),
)
packets = st.builds(TrackerPacket, st.text(max_size=36), st.none() | st.text(max_size=10), st.none() | frames)


@given(packets)
def test_tracker_packets_survive_the_wire(packet: TrackerPacket) -> None:
    assert decode_tracked(encode_tracked(packet)) == packet


@given(st.binary(max_size=300))
def test_random_bytes_only_raise_our_error(datagram: bytes) -> None:
    with contextlib.suppress(VisionDecodeError):
        decode_tracked(datagram)

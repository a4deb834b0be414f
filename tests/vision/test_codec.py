"""SSL-Vision codec: golden bytes built by hand, rejections by kind, round trips, fuzz."""

from __future__ import annotations

import contextlib
import dataclasses
import math
import struct

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.model.world import BallModels, FieldGeometry, TeamColor
from robostack.proto import ssl_vision_wrapper_pb2
from robostack.vision.codec import (
    VisionDecodeError,
    VisionPacket,
    VisionSource,
    decode_vision,
    encode_detection,
    encode_geometry,
)
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from tests.wire import f32, f64, nested, text, uint

BALL = f32(1, 0.75) + uint(2, 120) + f32(3, 1500.0) + f32(4, -250.0) + f32(6, 10.0) + f32(7, 20.0)
ROBOT = f32(1, 1.0) + uint(2, 3) + f32(3, -1000.0) + f32(4, 2000.0) + f32(5, 1.5) + f32(6, 1.0) + f32(7, 2.0)
ROBOT_NO_ID = f32(1, 0.5) + f32(3, 10.0) + f32(4, 20.0) + f32(6, 1.0) + f32(7, 2.0) + f32(8, 145.0)
FRAME = (
    uint(1, 42)
    + f64(2, 1700000000.25)
    + f64(3, 1700000000.5)
    + f64(8, 12.125)
    + uint(4, 2)
    + nested(5, BALL)
    + nested(6, ROBOT_NO_ID)
    + nested(7, ROBOT)
)


def test_a_hand_built_detection_datagram_decodes_to_metres_and_colours() -> None:
    packet = decode_vision(nested(1, FRAME) + uint(3, 2))
    assert packet == VisionPacket(
        detection=DetectionFrame(
            camera_id=2,
            frame_number=42,
            t_capture=1700000000.25,
            t_sent=1700000000.5,
            t_capture_camera=12.125,
            balls=(BallDetection(x=1.5, y=-0.25, confidence=0.75, area=120),),
            robots=(
                RobotDetection(TeamColor.YELLOW, None, 0.01, 0.02, None, 0.5, height=0.145),
                RobotDetection(TeamColor.BLUE, 3, -1.0, 2.0, 1.5, 1.0),
            ),
        ),
        source=VisionSource.SSL_VISION,
    )


def test_field_order_on_the_wire_does_not_matter() -> None:
    shuffled = nested(7, ROBOT) + uint(4, 2) + f64(3, 2.0) + uint(1, 1) + f64(2, 1.0)
    frame = decode_vision(nested(1, shuffled)).detection
    assert frame is not None
    assert (frame.frame_number, frame.camera_id, frame.robots[0].robot_id) == (1, 2, 3)


def _geometry_bytes(extra: bytes = b"") -> bytes:
    size = uint(1, 9000) + uint(2, 6000) + uint(3, 1000) + uint(4, 180) + uint(5, 300) + extra
    return nested(2, nested(1, size))


def test_a_minimal_geometry_from_an_old_simulator_takes_division_defaults() -> None:
    geometry = decode_vision(_geometry_bytes()).geometry
    assert geometry == FieldGeometry.division_b()


def test_a_full_geometry_reads_every_parameter_and_the_ball_models() -> None:
    line = nested(
        6,
        text(1, "TopTouchLine")
        + nested(2, f32(1, 0) + f32(2, 0))
        + nested(3, f32(1, 1) + f32(2, 1))
        + f32(4, 10),
    )
    extra = (
        uint(16, 600)
        + line
        + uint(8, 1200)
        + uint(9, 2400)
        + uint(10, 500)
        + uint(11, 10)
        + uint(12, 6000)
        + uint(13, 155)
        + f32(14, 21.5)
        + f32(15, 90.0)
        + uint(17, 300)
    )
    models = nested(1, f64(1, -3.5) + f64(2, -0.3) + f64(3, 0.6)) + nested(
        2, f64(1, 0.7) + f64(2, 0.9) + f64(3, 0.4)
    )
    full = nested(
        2,
        nested(1, uint(1, 9000) + uint(2, 6000) + uint(3, 1000) + uint(4, 180) + uint(5, 300) + extra)
        + nested(3, models),
    )
    geometry = decode_vision(full).geometry
    assert geometry == FieldGeometry(
        9.0, 6.0, 1.0, 0.18, 0.3, 0.6, 1.2, 2.4, 0.5, 0.01, 6.0, 0.155, 0.0215, 0.09,
        BallModels(-3.5, -0.3, 0.6, 0.7, 0.9, 0.4),
    )  # fmt: skip


def test_a_legacy_geometry_on_the_modern_port_is_recognised() -> None:
    legacy = b"".join(
        uint(number, value)
        for number, value in enumerate(
            [10, 9000, 6000, 250, 425, 1000, 180, 20, 500, 1000, 500, 200, 1000, 400], 1
        )
    )
    with pytest.raises(VisionDecodeError) as caught:
        decode_vision(nested(2, nested(1, legacy)))
    assert caught.value.kind == "legacy_geometry"


@pytest.mark.parametrize(
    ("datagram", "kind"),
    [
        (b"", "empty"),
        (b"\x18\x02", "empty"),  # only a source
        (b"\xff\xff\xff", "not_protobuf"),
        (nested(1, FRAME)[:-3], "not_protobuf"),  # truncated inside a fixed32
        (nested(1, uint(1, 42)), "missing_required"),
        (nested(1, FRAME.replace(f64(2, 1700000000.25), f64(2, math.nan))), "non_finite"),
        (nested(1, FRAME.replace(f64(3, 1700000000.5), f64(3, 1e300))), "absurd_value"),
        (
            nested(2, nested(1, uint(1, 0) + uint(2, 6000) + uint(3, 1000) + uint(4, 180) + uint(5, 300))),
            "absurd_value",
        ),
    ],
)
def test_unusable_datagrams_are_rejected_by_kind(datagram: bytes, kind: str) -> None:
    with pytest.raises(VisionDecodeError) as caught:
        decode_vision(datagram)
    assert caught.value.kind == kind
    assert isinstance(caught.value, ValueError)


@pytest.mark.parametrize(
    ("frame", "kind", "balls", "robots"),
    [
        (FRAME.replace(f32(3, 1500.0), f32(3, math.inf)), "detection_non_finite", 0, 2),
        (FRAME.replace(f32(3, 1500.0), f32(3, math.nan)), "detection_non_finite", 0, 2),
        (FRAME.replace(f32(3, 1500.0), f32(3, 1.0e6)), "detection_absurd_value", 0, 2),
        (FRAME.replace(f32(1, 0.75), f32(1, 1.5)), "detection_absurd_value", 0, 2),  # ball confidence
        (FRAME.replace(uint(2, 3), uint(2, 16)), "detection_absurd_value", 1, 1),  # robot id 16
        (FRAME.replace(f32(5, 1.5), f32(5, 100.0)), "detection_absurd_value", 1, 1),  # orientation
        (FRAME.replace(f32(1, 1.0), f32(1, math.nan)), "detection_non_finite", 1, 1),  # robot confidence
    ],
)
def test_one_bad_detection_is_dropped_and_the_rest_of_the_frame_kept(
    frame: bytes, kind: str, balls: int, robots: int
) -> None:
    packet = decode_vision(nested(1, frame))
    assert packet.detection is not None
    assert (len(packet.detection.balls), len(packet.detection.robots)) == (balls, robots)
    assert [dropped_kind for dropped_kind, _ in packet.dropped] == [kind]


def test_the_pipeline_counts_dropped_detections_by_kind() -> None:
    from robostack.pipeline import PipelineConfig, TeamPipeline
    from robostack.referee.state_machine import GameStateConfig
    from robostack.soccer.simple_teams import IdleTeam

    stack = TeamPipeline(PipelineConfig(GameStateConfig(our_color=TeamColor.BLUE)), IdleTeam())
    stack.vision(nested(1, FRAME.replace(uint(2, 3), uint(2, 16))), 0.0)
    assert stack.stats.as_dict() == {"vision_detection_absurd_value": 1}


def test_an_unknown_source_number_reads_as_unknown() -> None:
    assert decode_vision(nested(1, FRAME) + uint(3, 99)).source is VisionSource.UNKNOWN


def test_the_encoded_geometry_carries_the_standard_lines_and_centre_circle() -> None:
    packet = ssl_vision_wrapper_pb2.SSL_WrapperPacket.FromString(
        encode_geometry(FieldGeometry.division_a(), goal_substitution_area_width=0.3)
    )
    size = packet.geometry.field
    names = {line.name for line in size.field_lines}
    assert len(names) == 12 and {"TopTouchLine", "HalfwayLine", "LeftPenaltyStretch"} <= names
    top = next(line for line in size.field_lines if line.name == "TopTouchLine")
    assert (top.p1.x, top.p1.y, top.p2.x, top.p2.y) == (-6000, 4500, 6000, 4500)
    stretch = next(line for line in size.field_lines if line.name == "RightPenaltyStretch")
    assert (stretch.p1.x, stretch.p1.y) == (4200, -1800)
    side = next(line for line in size.field_lines if line.name == "LeftFieldLeftPenaltyStretch")
    assert (side.p1.x, side.p1.y, side.p2.x, side.p2.y) == (-6000, 1800, -4200, 1800)  # the keeper's left
    (arc,) = size.field_arcs
    assert (arc.name, arc.radius, arc.a1) == ("CenterCircle", 500, 0)
    assert math.isclose(arc.a2, 2 * math.pi, rel_tol=1e-6)
    assert size.goal_substitution_area_width == 300


# --- round trips --------------------------------------------------------------------------------------------


def _f32(value: float) -> float:
    return float(struct.unpack("<f", struct.pack("<f", value))[0])


metres = st.floats(-50.0, 50.0, allow_nan=False)
confidence = st.floats(0.0, 1.0)
balls = st.builds(
    BallDetection,
    x=metres,
    y=metres,
    confidence=confidence,
    z=st.none() | st.floats(0.0, 5.0),
    area=st.none() | st.integers(0, 2**32 - 1),
)
robots = st.builds(
    RobotDetection,
    color=st.sampled_from([TeamColor.YELLOW, TeamColor.BLUE]),
    robot_id=st.none() | st.integers(0, 15),
    x=metres,
    y=metres,
    orientation=st.none() | st.floats(-math.pi, math.pi),
    confidence=confidence,
    height=st.none() | st.floats(0.0, 0.2),
)
frames = st.builds(
    DetectionFrame,
    camera_id=st.integers(0, 2**32 - 1),
    frame_number=st.integers(0, 2**32 - 1),
    t_capture=st.floats(0.0, 2e9),
    t_sent=st.floats(0.0, 2e9),
    balls=st.lists(balls, max_size=4).map(tuple),
    robots=st.lists(robots, max_size=22).map(tuple),
    t_capture_camera=st.none() | st.floats(0.0, 1e6),
)


def _close(a: float | None, b: float | None, scale: float = 1.0) -> bool:
    if a is None or b is None:
        return a is b
    return math.isclose(a, b, rel_tol=2e-7, abs_tol=1e-9 * scale)


@given(frames)
def test_detection_frames_survive_the_wire_within_float32(frame: DetectionFrame) -> None:
    decoded = decode_vision(encode_detection(frame, VisionSource.GRSIM))
    assert decoded.source is VisionSource.GRSIM and decoded.geometry is None
    out = decoded.detection
    assert out is not None
    assert (out.camera_id, out.frame_number, out.t_capture, out.t_sent, out.t_capture_camera) == (
        frame.camera_id, frame.frame_number, frame.t_capture, frame.t_sent, frame.t_capture_camera,
    )  # fmt: skip
    assert len(out.balls) == len(frame.balls)
    for got, sent in zip(out.balls, frame.balls, strict=True):
        assert _close(got.x, sent.x) and _close(got.y, sent.y) and _close(got.z, sent.z)
        assert got.confidence == _f32(sent.confidence) and got.area == sent.area
    # the wire groups robots by colour: yellow first, then blue, each in their order
    expected = sorted(frame.robots, key=lambda robot: robot.color != TeamColor.YELLOW)
    assert [robot.color for robot in out.robots] == [robot.color for robot in expected]
    for got_robot, sent_robot in zip(out.robots, expected, strict=True):
        assert got_robot.robot_id == sent_robot.robot_id
        assert _close(got_robot.x, sent_robot.x) and _close(got_robot.y, sent_robot.y)
        assert _close(got_robot.orientation, sent_robot.orientation)
        assert _close(got_robot.height, sent_robot.height)


mm = st.integers(1, 20000).map(lambda value: value / 1000.0)
geometries = st.builds(
    FieldGeometry,
    length=mm,
    width=mm,
    goal_width=mm,
    goal_depth=mm,
    boundary_width=mm,
    boundary_width_goal_line=mm,
    penalty_area_depth=mm,
    penalty_area_width=mm,
    center_circle_radius=mm,
    line_thickness=mm,
    goal_center_to_penalty_mark=mm,
    goal_height=mm,
    ball_radius=st.sampled_from([0.0215, 0.02, 0.025]),
    max_robot_radius=st.sampled_from([0.09, 0.085]),
    ball_models=st.builds(BallModels, *[st.floats(-50.0, 50.0) for _ in range(6)]),
)


@given(geometries)
def test_geometry_survives_the_wire(geometry: FieldGeometry) -> None:
    decoded = decode_vision(encode_geometry(geometry)).geometry
    assert decoded is not None
    assert math.isclose(decoded.ball_radius, geometry.ball_radius, rel_tol=1e-6)
    assert math.isclose(decoded.max_robot_radius, geometry.max_robot_radius, rel_tol=1e-6)
    exact = dataclasses.replace(
        decoded, ball_radius=geometry.ball_radius, max_robot_radius=geometry.max_robot_radius
    )
    assert exact == geometry


# --- fuzz ---------------------------------------------------------------------------------------------------

VALID = [nested(1, FRAME) + uint(3, 2), encode_geometry(FieldGeometry.division_a())]


def _decode_or_reject(datagram: bytes) -> None:
    with contextlib.suppress(VisionDecodeError):
        decode_vision(datagram)


@given(st.binary(max_size=512))
def test_random_bytes_only_raise_our_error(datagram: bytes) -> None:
    _decode_or_reject(datagram)


@given(st.sampled_from(VALID), st.data())
def test_truncations_and_bit_flips_only_raise_our_error(valid: bytes, data: st.DataObject) -> None:
    cut = data.draw(st.integers(0, len(valid)))
    _decode_or_reject(valid[:cut])
    flipped = bytearray(valid)
    for position in data.draw(st.lists(st.integers(0, len(valid) * 8 - 1), min_size=1, max_size=8)):
        flipped[position // 8] ^= 1 << position % 8
    _decode_or_reject(bytes(flipped))


def test_a_robot_of_unknown_colour_cannot_be_encoded() -> None:
    frame = DetectionFrame(
        0, 0, 0.0, 0.0, robots=(RobotDetection(TeamColor.UNKNOWN, 1, 0.0, 0.0, None, 1.0),)
    )
    with pytest.raises(ValueError, match="UNKNOWN"):
        encode_detection(frame)

"""SSL-Vision datagrams ⇄ ``VisionPacket``: millimetres on the wire, metres in the stack.

Pure: no socket, no clock. ``decode_vision`` takes one UDP datagram of 224.5.23.2:10006 (or one log record of
type 4) and either returns the detection frame and/or geometry in SI units, or raises a ``VisionDecodeError``
whose ``kind`` the receiver counts. What is *physically* wrong but well-formed — duplicates, robots outside
the field, time going backwards — is the tracker's business; here we refuse only what no camera can send:
missing required fields, NaN/±inf, magnitudes beyond ``ABSURD_M``, confidences outside [0, 1], robot ids
above 15. A frame-level field (the times) refuses the whole packet; one bad ball or robot drops only that
detection, and the packet carries what was dropped (``VisionPacket.dropped``, kinds ``detection_non_finite``
and ``detection_absurd_value``) for the pipeline to count: the other robots of that camera stay seen.

The wire carries float32 millimetres, so a round trip through the wire keeps about 7 significant digits
(≈ 0.5 µm at 6 m); the encoder is for the simulated camera, which must emit real packets.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from enum import IntEnum
from typing import cast

from google.protobuf.message import EncodeError as ProtobufEncodeError

from robostack.model.rules import MAX_ROBOT_ID
from robostack.model.world import FieldGeometry, TeamColor
from robostack.proto import parse
from robostack.proto import ssl_vision_detection_pb2 as detection_pb2
from robostack.proto import ssl_vision_wrapper_pb2 as wrapper_pb2
from robostack.proto.legacy import looks_legacy
from robostack.proto.units import ABSURD_M, MM
from robostack.vision.detections import ABSURD_TIME_S, BallDetection, DetectionFrame, RobotDetection
from robostack.vision.errors import VisionDecodeError, finite, unit_interval
from robostack.vision.geometry_codec import FieldLines, geometry_from_proto, geometry_to_proto

__all__ = [
    "FieldLines",
    "VisionDecodeError",
    "VisionPacket",
    "VisionSource",
    "decode_vision",
    "encode_detection",
    "encode_geometry",
]

MAX_ORIENTATION_RAD = 4 * math.pi  # SSL-Vision sends (-π, π]; a little slack for simulators


class VisionSource(IntEnum):
    """``SSL_Source``: which program sent the packet (unset or unknown numbers read as UNKNOWN)."""

    UNKNOWN = 0
    OTHER = 1
    SSL_VISION = 2
    VISION_PROCESSOR = 3
    GRSIM = 4
    ERFORCE_SIM = 5


_SOURCES = {int(source): source for source in VisionSource}  # a dict look-up, not an Enum call per datagram


@dataclass(frozen=True, slots=True)
class VisionPacket:
    """One decoded ``SSL_WrapperPacket``: a camera frame, a geometry announcement, or (rarely) both.

    ``dropped`` lists the detections the decoder left out of ``detection``, as (kind, detail).
    """

    detection: DetectionFrame | None = None
    geometry: FieldGeometry | None = None
    source: VisionSource = VisionSource.UNKNOWN
    dropped: tuple[tuple[str, str], ...] = ()


def decode_vision(datagram: bytes) -> VisionPacket:
    """Decode one ``SSL_WrapperPacket`` datagram; raise ``VisionDecodeError`` if it is not usable."""
    packet = parse(wrapper_pb2.SSL_WrapperPacket(), datagram, VisionDecodeError)
    has_detection, has_geometry = packet.HasField("detection"), packet.HasField("geometry")
    if not (has_detection or has_geometry):
        raise VisionDecodeError("empty", "wrapper without detection or geometry")
    if has_geometry and looks_legacy(packet.geometry):
        raise VisionDecodeError("legacy_geometry", "2014 legacy geometry on the modern port (use port 10005)")
    dropped: list[tuple[str, str]] = []
    return VisionPacket(
        detection=detection_from_proto(packet.detection, dropped) if has_detection else None,
        geometry=geometry_from_proto(packet.geometry) if has_geometry else None,
        source=_SOURCES.get(packet.source, VisionSource.UNKNOWN),
        dropped=tuple(dropped),
    )


def encode_detection(frame: DetectionFrame, source: VisionSource = VisionSource.UNKNOWN) -> bytes:
    """One ``SSL_WrapperPacket`` carrying ``frame``, as SSL-Vision would send it."""
    packet = wrapper_pb2.SSL_WrapperPacket()
    detection_to_proto(frame, packet.detection)
    if source is not VisionSource.UNKNOWN:
        packet.source = cast(wrapper_pb2.SSL_Source, int(source))
    return _serialize(packet)


def encode_geometry(
    geometry: FieldGeometry,
    source: VisionSource = VisionSource.UNKNOWN,
    goal_substitution_area_width: float | None = None,
    field_lines: FieldLines = FieldLines.GRSIM,
) -> bytes:
    """One ``SSL_WrapperPacket`` announcing ``geometry``, with the standard field lines (the defense areas'
    side lines named in ``field_lines``' convention) and arcs."""
    packet = wrapper_pb2.SSL_WrapperPacket()
    geometry_to_proto(geometry, packet.geometry, goal_substitution_area_width, field_lines)
    if source is not VisionSource.UNKNOWN:
        packet.source = cast(wrapper_pb2.SSL_Source, int(source))
    return _serialize(packet)


def _serialize(packet: wrapper_pb2.SSL_WrapperPacket) -> bytes:
    try:
        return packet.SerializeToString()
    except ProtobufEncodeError as error:  # a required field we failed to set: a bug here, not bad input
        raise RuntimeError(f"incomplete SSL_WrapperPacket: {error}") from error


def detection_from_proto(
    message: detection_pb2.SSL_DetectionFrame, dropped: list[tuple[str, str]]
) -> DetectionFrame:
    """Convert and check a parsed ``SSL_DetectionFrame`` (used for modern and legacy wrappers alike).

    A bad ball or robot is left out and appended to ``dropped`` as (kind, detail); bad times raise.
    """
    t_capture = _time(message.t_capture, "t_capture")
    t_sent = _time(message.t_sent, "t_sent")
    t_camera = (
        _time(message.t_capture_camera, "t_capture_camera") if message.HasField("t_capture_camera") else None
    )
    balls: list[BallDetection] = []
    for ball in message.balls:
        try:
            balls.append(_ball(ball))
        except VisionDecodeError as error:
            dropped.append((f"detection_{error.kind}", error.detail))
    robots: list[RobotDetection] = []
    _robots(message.robots_yellow, TeamColor.YELLOW, robots, dropped)
    _robots(message.robots_blue, TeamColor.BLUE, robots, dropped)
    return DetectionFrame(
        camera_id=message.camera_id,
        frame_number=message.frame_number,
        t_capture=t_capture,
        t_sent=t_sent,
        balls=tuple(balls),
        robots=tuple(robots),
        t_capture_camera=t_camera,
    )


def detection_to_proto(frame: DetectionFrame, message: detection_pb2.SSL_DetectionFrame) -> None:
    message.frame_number = frame.frame_number
    message.t_capture = frame.t_capture
    message.t_sent = frame.t_sent
    if frame.t_capture_camera is not None:
        message.t_capture_camera = frame.t_capture_camera
    message.camera_id = frame.camera_id
    for ball in frame.balls:
        out = message.balls.add(
            confidence=ball.confidence, x=ball.x * MM, y=ball.y * MM, pixel_x=0, pixel_y=0
        )
        if ball.z is not None:
            out.z = ball.z * MM
        if ball.area is not None:
            out.area = ball.area
    for robot in frame.robots:
        if robot.color is TeamColor.UNKNOWN:
            raise ValueError(f"robot {robot.robot_id}: SSL-Vision has no wire field for colour UNKNOWN")
        team = message.robots_blue if robot.color is TeamColor.BLUE else message.robots_yellow
        out_robot = team.add(
            confidence=robot.confidence, x=robot.x * MM, y=robot.y * MM, pixel_x=0, pixel_y=0
        )
        if robot.robot_id is not None:
            out_robot.robot_id = robot.robot_id
        if robot.orientation is not None:
            out_robot.orientation = robot.orientation
        if robot.height is not None:
            out_robot.height = robot.height * MM


_LIMIT_MM = ABSURD_M * MM
_COLOR_NAMES = {TeamColor.YELLOW: "robot_yellow", TeamColor.BLUE: "robot_blue"}


def _ball(message: detection_pb2.SSL_DetectionBall) -> BallDetection:
    x, y, confidence = message.x, message.y, message.confidence
    z = message.z if message.HasField("z") else None
    # One chained comparison accepts the common case; it is False for NaN and ±inf as well as for range.
    if not (
        abs(x) <= _LIMIT_MM
        and abs(y) <= _LIMIT_MM
        and 0.0 <= confidence <= 1.0
        and (z is None or abs(z) <= _LIMIT_MM)
    ):
        _metres(x, "ball.x"), _metres(y, "ball.y"), unit_interval(confidence, "ball.confidence")
        _metres(z or 0.0, "ball.z")
        raise RuntimeError("unreachable: the fast check and the explanation disagree")  # pragma: no cover
    return BallDetection(
        x=x / MM,
        y=y / MM,
        confidence=confidence,
        z=None if z is None else z / MM,
        area=message.area if message.HasField("area") else None,
    )


def _robots(
    messages: Iterable[detection_pb2.SSL_DetectionRobot],
    color: TeamColor,
    out: list[RobotDetection],
    dropped: list[tuple[str, str]],
) -> None:
    """Convert one team's robots into ``out``: the hot loop of the decoder (22 robots × every camera frame).

    A robot the checks refuse goes to ``dropped`` instead."""
    limit, max_id, max_turn, make = _LIMIT_MM, MAX_ROBOT_ID, MAX_ORIENTATION_RAD, RobotDetection
    # The class's HasField, called with the message: an instance's attribute look-up searches the message's
    # fields by name before its methods (≈ 0.15 µs a call more).
    has = detection_pb2.SSL_DetectionRobot.HasField
    for message in messages:
        x, y, confidence = message.x, message.y, message.confidence
        robot_id = message.robot_id if has(message, "robot_id") else None
        orientation = message.orientation if has(message, "orientation") else None
        height = message.height if has(message, "height") else None
        # One chained comparison accepts the common case; it is False for NaN and ±inf as well as for range.
        if not (
            abs(x) <= limit
            and abs(y) <= limit
            and 0.0 <= confidence <= 1.0
            and (robot_id is None or robot_id <= max_id)
            and (orientation is None or abs(orientation) <= max_turn)
            and (height is None or abs(height) <= limit)
        ):
            try:
                _explain_robot(message, _COLOR_NAMES.get(color, "robot"))
            except VisionDecodeError as error:
                dropped.append((f"detection_{error.kind}", error.detail))
                continue
        out.append(
            make(
                color,
                robot_id,
                x / MM,
                y / MM,
                orientation,
                confidence,
                None if height is None else height / MM,
            )
        )


def _explain_robot(message: detection_pb2.SSL_DetectionRobot, what: str) -> None:
    """Raise the precise error for a robot the fast check refused."""
    if message.HasField("robot_id") and message.robot_id > MAX_ROBOT_ID:
        raise VisionDecodeError("absurd_value", f"{what}.robot_id = {message.robot_id} > {MAX_ROBOT_ID}")
    if message.HasField("orientation"):
        orientation = finite(message.orientation, f"{what}.orientation")
        if abs(orientation) > MAX_ORIENTATION_RAD:
            raise VisionDecodeError("absurd_value", f"{what}.orientation = {orientation} rad")
    _metres(message.x, f"{what}.x"), _metres(message.y, f"{what}.y")
    unit_interval(message.confidence, f"{what}.confidence")
    _metres(message.height, f"{what}.height")
    raise RuntimeError("unreachable: the fast check and the explanation disagree")  # pragma: no cover


def _metres(millimetres: float, what: str) -> float:
    metres = finite(millimetres, what) / MM
    if abs(metres) > ABSURD_M:
        raise VisionDecodeError("absurd_value", f"{what} = {metres:.6g} m")
    return metres


def _time(value: float, what: str) -> float:
    if abs(finite(value, what)) > ABSURD_TIME_S:
        raise VisionDecodeError("absurd_value", f"{what} = {value} s")
    return value

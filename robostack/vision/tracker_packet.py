"""Tracked vision (``TrackerWrapperPacket``, 224.5.23.2:10010, log type 5) ⇄ dataclasses.

An external tracker (the auto-referees publish one) already merges cameras and filters; its packets are in
metres, m/s and seconds, unlike raw vision. Positions stay in the SSL-Vision frame with team colours, like
``DetectionFrame``: flipping to our side is the WorldState conversion's job. The same rejections as the raw
codec apply (``VisionDecodeError`` kinds), with |v| beyond ``ABSURD_SPEED`` counted as ``absurd_value``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

from robostack.model.world import TeamColor
from robostack.proto import parse, wire_text
from robostack.proto import ssl_gc_common_pb2 as common_pb2
from robostack.proto import ssl_gc_geometry_pb2 as vector_pb2
from robostack.proto import ssl_vision_detection_tracked_pb2 as tracked_pb2
from robostack.proto import ssl_vision_wrapper_tracked_pb2 as wrapper_pb2
from robostack.proto.units import ABSURD_M
from robostack.vision.errors import VisionDecodeError, bounded, finite, unit_interval

ABSURD_SPEED = 100.0  # m/s; the ball is limited to 6.5 m/s, robots are slower still
Vector = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class TrackedBall:
    position: Vector
    velocity: Vector | None = None
    visibility: float | None = None


@dataclass(frozen=True, slots=True)
class TrackedRobot:
    color: TeamColor
    robot_id: int
    x: float
    y: float
    orientation: float
    velocity: tuple[float, float] | None = None
    angular_velocity: float | None = None
    visibility: float | None = None


@dataclass(frozen=True, slots=True)
class KickedBall:
    position: tuple[float, float]
    velocity: Vector
    start_timestamp: float
    stop_timestamp: float | None = None
    stop_position: tuple[float, float] | None = None
    kicker: tuple[TeamColor, int | None] | None = None


@dataclass(frozen=True, slots=True)
class TrackedFrame:
    """One tracker frame; the first ball is the primary one. ``capabilities`` are the wire numbers."""

    frame_number: int
    timestamp: float
    balls: tuple[TrackedBall, ...] = ()
    robots: tuple[TrackedRobot, ...] = ()
    kicked_ball: KickedBall | None = None
    capabilities: tuple[int, ...] = ()


@dataclass(frozen=True, slots=True)
class TrackerPacket:
    uuid: str
    source_name: str | None = None
    frame: TrackedFrame | None = None


def decode_tracked(datagram: bytes) -> TrackerPacket:
    """Decode one ``TrackerWrapperPacket``; raise ``VisionDecodeError`` if it is not usable."""
    packet = parse(wrapper_pb2.TrackerWrapperPacket(), datagram, VisionDecodeError)
    return TrackerPacket(
        uuid=wire_text(packet.uuid)[0],  # not valid UTF-8: repaired with U+FFFD (robostack.proto.wire_text)
        source_name=wire_text(packet.source_name)[0] if packet.HasField("source_name") else None,
        frame=_frame(packet.tracked_frame) if packet.HasField("tracked_frame") else None,
    )


def encode_tracked(packet: TrackerPacket) -> bytes:
    message = wrapper_pb2.TrackerWrapperPacket(uuid=packet.uuid)
    if packet.source_name is not None:
        message.source_name = packet.source_name
    frame = packet.frame
    if frame is not None:
        out = message.tracked_frame
        out.frame_number, out.timestamp = frame.frame_number, frame.timestamp
        for ball in frame.balls:
            ball_out = out.balls.add()
            _set3(ball_out.pos, ball.position)
            if ball.velocity is not None:
                _set3(ball_out.vel, ball.velocity)
            if ball.visibility is not None:
                ball_out.visibility = ball.visibility
        for robot in frame.robots:
            robot_out = out.robots.add(orientation=robot.orientation)
            _set_id(robot_out.robot_id, robot.color, robot.robot_id)
            robot_out.pos.x, robot_out.pos.y = robot.x, robot.y
            if robot.velocity is not None:
                robot_out.vel.x, robot_out.vel.y = robot.velocity
            if robot.angular_velocity is not None:
                robot_out.vel_angular = robot.angular_velocity
            if robot.visibility is not None:
                robot_out.visibility = robot.visibility
        if frame.kicked_ball is not None:
            _kicked_to_proto(frame.kicked_ball, out.kicked_ball)
        out.capabilities.extend(cast(tracked_pb2.Capability, number) for number in frame.capabilities)
    return message.SerializeToString()


def _frame(message: tracked_pb2.TrackedFrame) -> TrackedFrame:
    balls = tuple(
        TrackedBall(
            position=_vector3(ball.pos, "ball.pos", ABSURD_M),
            velocity=_vector3(ball.vel, "ball.vel", ABSURD_SPEED) if ball.HasField("vel") else None,
            visibility=unit_interval(ball.visibility, "ball.visibility")
            if ball.HasField("visibility")
            else None,
        )
        for ball in message.balls
    )
    robots = tuple(_robot(robot) for robot in message.robots)
    return TrackedFrame(
        frame_number=message.frame_number,
        timestamp=finite(message.timestamp, "timestamp"),
        balls=balls,
        robots=robots,
        kicked_ball=_kicked(message.kicked_ball) if message.HasField("kicked_ball") else None,
        capabilities=tuple(int(number) for number in message.capabilities),
    )


def _robot(message: tracked_pb2.TrackedRobot) -> TrackedRobot:
    if not message.robot_id.HasField("id"):
        raise VisionDecodeError("missing_required", "robots.robot_id.id")
    x, y = _vector2(message.pos, "robot.pos", ABSURD_M)
    return TrackedRobot(
        color=TeamColor(message.robot_id.team),
        robot_id=message.robot_id.id,
        x=x,
        y=y,
        orientation=finite(message.orientation, "robot.orientation"),
        velocity=_vector2(message.vel, "robot.vel", ABSURD_SPEED) if message.HasField("vel") else None,
        angular_velocity=finite(message.vel_angular, "robot.vel_angular")
        if message.HasField("vel_angular")
        else None,
        visibility=unit_interval(message.visibility, "robot.visibility")
        if message.HasField("visibility")
        else None,
    )


def _kicked(message: tracked_pb2.KickedBall) -> KickedBall:
    kicker = None
    if message.HasField("robot_id"):
        robot = message.robot_id
        kicker = (TeamColor(robot.team), robot.id if robot.HasField("id") else None)
    return KickedBall(
        position=_vector2(message.pos, "kicked_ball.pos", ABSURD_M),
        velocity=_vector3(message.vel, "kicked_ball.vel", ABSURD_SPEED),
        start_timestamp=finite(message.start_timestamp, "kicked_ball.start_timestamp"),
        stop_timestamp=finite(message.stop_timestamp, "kicked_ball.stop_timestamp")
        if message.HasField("stop_timestamp")
        else None,
        stop_position=_vector2(message.stop_pos, "kicked_ball.stop_pos", ABSURD_M)
        if message.HasField("stop_pos")
        else None,
        kicker=kicker,
    )


def _kicked_to_proto(kicked: KickedBall, out: tracked_pb2.KickedBall) -> None:
    out.pos.x, out.pos.y = kicked.position
    _set3(out.vel, kicked.velocity)
    out.start_timestamp = kicked.start_timestamp
    if kicked.stop_timestamp is not None:
        out.stop_timestamp = kicked.stop_timestamp
    if kicked.stop_position is not None:
        out.stop_pos.x, out.stop_pos.y = kicked.stop_position
    if kicked.kicker is not None:
        color, robot_id = kicked.kicker
        _set_id(out.robot_id, color, robot_id)


def _set_id(out: common_pb2.RobotId, color: TeamColor, robot_id: int | None) -> None:
    out.team = cast(common_pb2.Team, int(color))
    if robot_id is not None:
        out.id = robot_id


def _set3(out: vector_pb2.Vector3, vector: Vector) -> None:
    out.x, out.y, out.z = vector


def _vector2(message: vector_pb2.Vector2, what: str, limit: float) -> tuple[float, float]:
    return bounded(message.x, f"{what}.x", limit), bounded(message.y, f"{what}.y", limit)


def _vector3(message: vector_pb2.Vector3, what: str, limit: float) -> Vector:
    return (
        bounded(message.x, f"{what}.x", limit),
        bounded(message.y, f"{what}.y", limit),
        bounded(message.z, f"{what}.z", limit),
    )

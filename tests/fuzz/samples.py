"""Valid datagrams of every wire input, the raw material of the fuzz suite (``tests.fuzz.mutations``)."""

from __future__ import annotations

import math

from robostack.model.world import FieldGeometry, TeamColor
from robostack.referee.codec import encode_referee
from robostack.referee.messages import GameEvent, RefereeCommand, RefereeMessage, Stage, TeamInfo
from robostack.vision.codec import VisionSource, encode_detection, encode_geometry
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from robostack.vision.tracker_packet import (
    TrackedBall,
    TrackedFrame,
    TrackedRobot,
    TrackerPacket,
    encode_tracked,
)


def camera_frame(k: int, t0: float = 2000.0, camera: int = 0) -> DetectionFrame:
    """A camera frame of a 2v2 scene (the ball, two robots a team) at frame ``k`` of 60 Hz."""
    t = t0 + k / 60.0
    robots = (
        RobotDetection(TeamColor.YELLOW, 0, -4.2, 0.0, 0.0, 0.9),
        RobotDetection(TeamColor.YELLOW, 1, 0.3 + k * 0.01, 0.5, 0.1, 0.9),
        RobotDetection(TeamColor.BLUE, 0, 4.2, 0.0, math.pi, 0.9),
        RobotDetection(TeamColor.BLUE, 1, 1.0, -1.0, 1.0, 0.8, height=0.14),
    )
    ball = BallDetection(1.0 - k * 0.01, 0.5, 0.9, area=100)
    return DetectionFrame(camera, k, t, t + 0.005, (ball,), robots, t_capture_camera=k / 60.0)


def referee(command: RefereeCommand, counter: int, t: float) -> RefereeMessage:
    return RefereeMessage(
        packet_timestamp=1000.0 + t,
        stage=Stage.NORMAL_FIRST_HALF,
        command=command,
        command_counter=counter,
        command_timestamp=1000.0 + t,
        yellow=TeamInfo("Yellows", 1, goalkeeper=0, yellow_card_times=(30.0,)),
        blue=TeamInfo("Blues", 0, goalkeeper=0),
        blue_team_on_positive_half=True,
        designated_position=(1.0, -0.5),
        next_command=RefereeCommand.NORMAL_START,
        source_identifier="gc",
        game_events=(GameEvent(type="BALL_LEFT_FIELD_TOUCH_LINE", id="e1", origin=("autoref",)),),
    )


VISION = [
    encode_detection(camera_frame(0), VisionSource.SSL_VISION),
    encode_detection(camera_frame(5, camera=1)),
    encode_geometry(FieldGeometry.division_b()),
]
REFEREE = [encode_referee(referee(command, 3, 0.5)) for command in (RefereeCommand.HALT, RefereeCommand.STOP)]
TRACKED = [
    encode_tracked(
        TrackerPacket(
            "uuid-1",
            "tracker",
            TrackedFrame(
                7,
                2.0,
                balls=(TrackedBall((1.0, 0.5, 0.0), (0.5, 0.0, 0.0), 0.9),),
                robots=(TrackedRobot(TeamColor.BLUE, 3, 1.0, 2.0, 0.5, (0.1, 0.0), 0.2, 1.0),),
            ),
        )
    )
]
EVERY = VISION + REFEREE + TRACKED

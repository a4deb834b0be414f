"""Decoded SSL-Vision detections: what the wire codec hands the tracker.

This is the seam between the wire format and the tracker. Units are already SI (metres, radians, seconds), but
positions are still in the **SSL-Vision field frame** and robots still carry their **team colour**: the
tracker merges cameras and filters in that frame, and only the conversion to a ``WorldState`` flips the field
so that our team attacks +x and maps colours to us/them.
"""

from __future__ import annotations

from dataclasses import dataclass

from robostack.model.records import fast_init
from robostack.model.world import TeamColor

ABSURD_TIME_S = 1e11
"""s: a clock reading beyond ±this (3000 years; Unix time is 1.8e9) is absurd. Past it a double resolves no
better than 10 µs, and filters predicting across such gaps lose every digit. The codec refuses a packet
stamped beyond it; the tracker refuses such a frame, or such a caller clock."""


@fast_init
@dataclass(frozen=True, slots=True)
class BallDetection:
    """One ball blob seen by one camera: position in metres (vision frame), confidence 0..1."""

    x: float
    y: float
    confidence: float
    z: float | None = None
    area: int | None = None


@fast_init
@dataclass(frozen=True, slots=True)
class RobotDetection:
    """One robot pattern seen by one camera.

    ``robot_id`` is the pattern id 0..15, or ``None`` when SSL-Vision did not identify it; ``orientation`` (rad)
    may be missing too.
    """

    color: TeamColor
    robot_id: int | None
    x: float
    y: float
    orientation: float | None
    confidence: float
    height: float | None = None


@fast_init
@dataclass(frozen=True, slots=True)
class DetectionFrame:
    """One camera's frame (``SSL_DetectionFrame``), times in seconds on the vision computer's clock."""

    camera_id: int
    frame_number: int
    t_capture: float
    t_sent: float
    balls: tuple[BallDetection, ...] = ()
    robots: tuple[RobotDetection, ...] = ()
    t_capture_camera: float | None = None

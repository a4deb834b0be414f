"""Which robot holds the ball: the one whose dribbler the ball sits at.

A robot that dribbles or receives the ball hides it from the cameras more often than not. Without help the ball
filter would roll the unseen ball on by friction while the robot carries it away, and its re-appearance at the
dribbler would look like a kick. So the tracker remembers the robot at whose dribbler the ball was last seen;
while the ball stays unseen it is reported at that robot's dribbler, moving with it, and when it shows up there
again the filter takes it back without an event. ``TrackedBall.holder`` tells the policy who has the ball.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import NamedTuple, Protocol

from robostack.model.world import RobotKey


class RobotPose(NamedTuple):
    """A tracked robot at some instant, as the ball logic needs it (vision frame, m, rad, m/s)."""

    key: RobotKey
    x: float
    y: float
    theta: float
    vx: float
    vy: float
    has_heading: bool


class RobotView(Protocol):
    """What the ball logic may ask about the robots (the tracker answers)."""

    def robots_near(self, t: float, x: float, y: float) -> Iterable[RobotPose]:
        """Robots whose centre may be within about 1 m of (x, y) at time ``t``."""
        ...

    def robot_pose(self, key: RobotKey, t: float) -> RobotPose | None:
        """One robot at time ``t``, if it is tracked."""
        ...


def dribbler_point(pose: RobotPose, distance: float) -> tuple[float, float]:
    """Where the ball's centre is when it touches the robot's front: ``distance`` m ahead of its centre."""
    return pose.x + distance * math.cos(pose.theta), pose.y + distance * math.sin(pose.theta)


def find_holder(
    x: float, y: float, robots: Iterable[RobotPose], distance: float, radius: float
) -> RobotPose | None:
    """The robot whose dribbler point is nearest to the ball (x, y), if within ``radius`` m; only robots whose
    heading is known can hold the ball."""
    best: RobotPose | None = None
    for pose in robots:
        if not pose.has_heading:
            continue
        px, py = dribbler_point(pose, distance)
        gap = math.hypot(x - px, y - py)
        if gap <= radius:
            best, radius = pose, gap
    return best

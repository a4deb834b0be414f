"""Ground truth: the exact state of the simulated field, as the camera model and the scenario checks read it.

Frozen snapshots, so a reader can keep one while the world moves on. The frame is SSL-Vision's (metres, radians
CCW from +x, velocities in the field frame); robots carry their team colour. ``truth()`` is the only way the rest
of the sim sees the physics, so a tracked world can be turned into the same shape and checked by the same
predicates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robostack.model.records import fast_init
from robostack.model.world import TeamColor


@fast_init
@dataclass(frozen=True, slots=True)
class RobotTruth:
    """One robot: pose, field-frame velocity, and whether its dribbler holds the ball."""

    color: TeamColor
    id: int
    x: float
    y: float
    theta: float
    vx: float
    vy: float
    omega: float
    has_ball: bool = False

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    def distance_to(self, x: float, y: float) -> float:
        return math.hypot(self.x - x, self.y - y)


@fast_init
@dataclass(frozen=True, slots=True)
class BallTruth:
    """The ball: ``z`` is the height of its lowest point above the carpet (0 while it rolls)."""

    x: float
    y: float
    z: float
    vx: float
    vy: float
    vz: float

    @property
    def speed(self) -> float:
        """Ground speed (the planar part), m/s."""
        return math.hypot(self.vx, self.vy)

    @property
    def speed_3d(self) -> float:
        return math.sqrt(self.vx**2 + self.vy**2 + self.vz**2)


@dataclass(frozen=True, slots=True)
class Truth:
    """The field at sim time ``time`` (s): every robot, ordered by (colour, id), and the ball if there is one."""

    time: float
    robots: tuple[RobotTruth, ...] = ()
    ball: BallTruth | None = None

    def robot(self, color: TeamColor, robot_id: int) -> RobotTruth | None:
        for robot in self.robots:
            if robot.color is color and robot.id == robot_id:
                return robot
        return None

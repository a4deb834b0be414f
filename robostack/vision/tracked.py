"""What the tracker hands on: tracked objects in the SSL-Vision frame, with colours.

The tracker works in the vision frame because that is where the cameras agree; :mod:`robostack.vision.world_view`
turns a :class:`TrackedState` into the policy's ``WorldState`` (our frame, us/them). Times are the caller's
clock, seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

from robostack.model.records import fast_init
from robostack.model.world import RobotKey, TeamColor


class BallEventKind(Enum):
    """What changed the ball's motion: a kick (it sped up next to a robot) or a collision (anything else)."""

    KICK = "kick"
    COLLISION = "collision"


@dataclass(frozen=True, slots=True)
class KickEvent:
    """A sudden change of the ball's motion, as the tracker detected it.

    Attributes:
        kind: kick or collision.
        t: caller time of the first frame that showed the change, s.
        x, y: where the ball was when it happened (vision frame, m).
        speed: speed just after, m/s; ``direction`` its heading, rad.
        kicker: the robot within reach of the ball then, if any.
    """

    kind: BallEventKind
    t: float
    x: float
    y: float
    speed: float
    direction: float
    kicker: RobotKey | None


@fast_init
@dataclass(frozen=True, slots=True)
class TrackedRobot:
    """A robot predicted to the snapshot time: m, rad, m/s, rad/s; ``confidence`` 0..1 fades while unseen;
    ``position_sigma`` is the filter's standard deviation of x or y at that time (m, the larger of the two)."""

    color: TeamColor
    id: int
    x: float
    y: float
    theta: float
    vx: float
    vy: float
    omega: float
    confidence: float
    last_seen: float
    visible: bool
    position_sigma: float = 0.0


@fast_init
@dataclass(frozen=True, slots=True)
class TrackedBall:
    """The ball predicted to the snapshot time (friction included); ``last_kick`` is the latest kick seen,
    ``holder`` the robot at whose dribbler it is (while it is hidden, it is reported there);
    ``position_sigma`` as for :class:`TrackedRobot` (m)."""

    x: float
    y: float
    z: float
    vx: float
    vy: float
    confidence: float
    last_seen: float
    visible: bool
    last_kick: KickEvent | None = None
    holder: RobotKey | None = None
    position_sigma: float = 0.0

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)


@dataclass(frozen=True, slots=True)
class TrackedState:
    """One snapshot of the tracker at caller time ``t``, in the SSL-Vision frame."""

    t: float
    robots: dict[RobotKey, TrackedRobot] = field(default_factory=dict)
    ball: TrackedBall | None = None

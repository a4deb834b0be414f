"""What happened on the simulated field, as the game-controller model and the tests read it.

The world appends events as they happen during ``step`` and hands them out once through ``pop_events()``.
Times are the sim clock (seconds); positions are the SSL-Vision field frame in metres; robots are keyed by team
colour and id, because the sim is the world, not the stack.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from robostack.model.world import RobotKey, TeamColor
from robostack.referee.messages import RefereeCommand


class GoalSide(Enum):
    """Which goal: the one on the +x goal line or the one on the -x goal line (vision frame)."""

    POSITIVE_X = "+x"
    NEGATIVE_X = "-x"


class OutLine(Enum):
    """Which line the ball left the field over."""

    TOUCH_LINE = "touch_line"
    GOAL_LINE = "goal_line"


@dataclass(frozen=True, slots=True)
class Goal:
    """The whole ball crossed the goal line between the posts below the crossbar.

    ``scored_on`` is the goal it went into; ``by`` and ``by_id`` the robot that touched it last (``None`` when no
    robot touched it since it was placed). Whether it counts (own goal, a chip that was not allowed) is the game
    controller's business, not physics.
    """

    time: float
    scored_on: GoalSide
    by: TeamColor | None
    by_id: int | None
    x: float
    y: float


@dataclass(frozen=True, slots=True)
class BallOut:
    """The whole ball crossed a touch line, or a goal line outside the goal; where it crossed."""

    time: float
    x: float
    y: float
    where: OutLine
    last_touch: TeamColor | None
    last_touch_id: int | None


@dataclass(frozen=True, slots=True)
class Kick:
    """A kicker fired: the ball left robot (``color``, ``robot_id``) at ``speed`` m/s (3-D speed for a chip)."""

    time: float
    color: TeamColor
    robot_id: int
    speed: float
    chip: bool


@dataclass(frozen=True, slots=True)
class Touch:
    """A robot's body started touching the ball (a kick or a capture by the dribbler also counts as a touch,
    reported through :class:`Kick` and ``has_ball``). The game controller's double-touch rule reads these."""

    time: float
    color: TeamColor
    robot_id: int


@dataclass(frozen=True, slots=True)
class Collision:
    """Two robots started touching (the game controller's crash rule reads these)."""

    time: float
    a: RobotKey
    b: RobotKey
    x: float
    y: float


Event = Goal | BallOut | Kick | Touch | Collision


@dataclass(frozen=True, slots=True)
class RefereeCall:
    """The game controller gave ``command`` at sim time ``time``: ``counter`` is the new ``command_counter`` its
    packets carry from then on. Not a physics event (no part of :data:`Event`): the game controller records its
    calls for scenarios that judge the whole stack against what the referee said."""

    time: float
    command: RefereeCommand
    counter: int

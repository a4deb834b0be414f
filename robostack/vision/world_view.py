"""From the tracker's vision frame to the policy's frame: metres stay, colours become us/them, the field turns.

SSL-Vision's frame is fixed to the field; which goal a team attacks changes at half time. Inside the stack our
team always attacks +x (shared/DESIGN.md §4), so when we attack −x in the vision frame everything turns by 180°
about the centre spot: (x, y, θ) → (−x, −y, θ + π) and every velocity changes sign (ω keeps its sign: a turn
by 180° does not mirror). The same map turns our frame back into the vision frame: it is its own inverse.
"""

from __future__ import annotations

import math

from robostack.model.world import Ball, FieldGeometry, Robot, Side, TeamColor, WorldState, wrap_angle
from robostack.vision.tracked import TrackedBall, TrackedRobot, TrackedState


def we_attack_positive_x(our_color: TeamColor, blue_team_on_positive_half: bool) -> bool:
    """Whether our team attacks +x in the vision frame.

    ``blue_team_on_positive_half`` (the Referee message's field 10) says blue's *goal* is at +x, so blue then
    attacks −x and yellow +x.
    """
    blue_attacks_positive_x = not blue_team_on_positive_half
    return blue_attacks_positive_x if our_color is TeamColor.BLUE else not blue_attacks_positive_x


def to_our_point(x: float, y: float, we_attack_positive_x: bool) -> tuple[float, float]:
    """A point (or a velocity) of the vision frame in our frame, and back: the map is an involution."""
    return (x, y) if we_attack_positive_x else (-x, -y)


def to_our_angle(theta: float, we_attack_positive_x: bool) -> float:
    """A heading of the vision frame in our frame (and back), wrapped to (−π, π]."""
    return wrap_angle(theta if we_attack_positive_x else theta + math.pi)


def _robot(robot: TrackedRobot, side: Side, positive: bool) -> Robot:
    x, y = to_our_point(robot.x, robot.y, positive)
    vx, vy = to_our_point(robot.vx, robot.vy, positive)
    theta = to_our_angle(robot.theta, positive)
    return Robot(side, robot.id, x, y, theta, vx, vy, robot.omega, robot.confidence)


def _ball(ball: TrackedBall, positive: bool) -> Ball:
    x, y = to_our_point(ball.x, ball.y, positive)
    vx, vy = to_our_point(ball.vx, ball.vy, positive)
    return Ball(x, y, ball.z, vx, vy, 0.0, ball.confidence)


def to_world(
    tracked: TrackedState,
    *,
    our_color: TeamColor,
    we_attack_positive_x: bool,
    geometry: FieldGeometry,
    t: float,
) -> WorldState:
    """The policy's ``WorldState`` at time ``t``: our frame, our robots and theirs, each sorted by id."""
    if our_color not in (TeamColor.YELLOW, TeamColor.BLUE):
        raise ValueError(f"our_color must be YELLOW or BLUE, got {our_color!r}")
    ours: list[Robot] = []
    theirs: list[Robot] = []
    for (color, _), robot in sorted(tracked.robots.items()):
        if color is our_color:
            ours.append(_robot(robot, Side.US, we_attack_positive_x))
        else:
            theirs.append(_robot(robot, Side.THEM, we_attack_positive_x))
    ball = None if tracked.ball is None else _ball(tracked.ball, we_attack_positive_x)
    return WorldState(t, geometry, tuple(ours), tuple(theirs), ball)

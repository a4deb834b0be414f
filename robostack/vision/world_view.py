"""From the tracker's vision frame to the policy's frame: metres stay, colours become us/them, the field turns.

SSL-Vision's frame is fixed to the field; which goal a team attacks changes at half time. Inside the stack our
team always attacks +x (shared/DESIGN.md §4), so when we attack −x in the vision frame everything turns by 180°
about the centre spot: (x, y, θ) → (−x, −y, θ + π) and every velocity changes sign (ω keeps its sign: a turn
by 180° does not mirror). The same map turns our frame back into the vision frame: it is its own inverse.
The flip itself (:func:`~robostack.model.world.to_our_point`, ``to_our_angle``, ``we_attack_positive_x``) is
the model's, because the referee adapter turns the placement target with it too; this module applies it to
the tracker's snapshot. Its loop over the robots (22 a tick) writes the two functions out — the same negations
and the same ``wrap_angle``, in the same order — and tests/vision/test_world_view.py holds it to them bit for
bit; the ball goes through them.
"""

from __future__ import annotations

import math

from robostack.model.world import (
    Ball,
    FieldGeometry,
    Robot,
    Side,
    TeamColor,
    WorldState,
    to_our_point,
)
from robostack.vision.tracked import TrackedBall, TrackedState


def _ball(ball: TrackedBall, positive: bool) -> Ball:
    x, y = to_our_point(ball.x, ball.y, positive)
    vx, vy = to_our_point(ball.vx, ball.vy, positive)
    return Ball(x, y, ball.z, vx, vy, 0.0, ball.confidence, ball.position_sigma)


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
    us, them, make = Side.US, Side.THEM, Robot
    remainder, tau, pi = math.remainder, math.tau, math.pi
    # Each robot through to_our_point and to_our_angle, written out: the same operations in the same order.
    for (color, _), robot in sorted(tracked.robots.items()):
        theta = remainder(robot.theta if we_attack_positive_x else robot.theta + pi, tau)  # wrap_angle
        if theta == -pi:
            theta = pi
        side, out = (us, ours) if color is our_color else (them, theirs)
        if we_attack_positive_x:
            x, y, vx, vy = robot.x, robot.y, robot.vx, robot.vy
        else:
            x, y, vx, vy = -robot.x, -robot.y, -robot.vx, -robot.vy
        out.append(
            make(side, robot.id, x, y, theta, vx, vy, robot.omega, robot.confidence, robot.position_sigma)
        )
    ball = None if tracked.ball is None else _ball(tracked.ball, we_attack_positive_x)
    return WorldState(t, geometry, tuple(ours), tuple(theirs), ball)

"""The field's static physics and its lines: boundary walls, goals with walls, and the judge of goals and outs.

Built from :class:`robostack.model.world.FieldGeometry` (Division A 12 × 9 m, Division B 9 × 6 m) in the SSL-Vision
frame, metres. The walls stand at the edge of the run-off (``boundary_width`` beyond the touch lines,
``boundary_width_goal_line`` beyond the goal lines); each goal is a box of ``goal_width`` × ``goal_depth`` behind
its goal line, open towards the field, as tall as ``goal_height``. The lines are only seen by the
:class:`LineJudge`, which turns the ball's position into :class:`~sim.events.Goal` and :class:`~sim.events.BallOut`.
"""

from __future__ import annotations

import pymunk

from robostack.model.world import FieldGeometry, TeamColor
from sim.events import BallOut, Event, Goal, GoalSide, OutLine

# Collision types and filter categories shared by the bodies of the world.
ROBOT_TYPE, BALL_TYPE, WALL_TYPE = 1, 2, 3
ROBOT_CATEGORY, BALL_CATEGORY, BOUNDARY_CATEGORY, GOAL_CATEGORY = 0b0001, 0b0010, 0b0100, 0b1000
ALL_CATEGORIES = ROBOT_CATEGORY | BALL_CATEGORY | BOUNDARY_CATEGORY | GOAL_CATEGORY


def _segments_of_goal(
    geometry: FieldGeometry, sign: float, half_thickness: float
) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The goal's two side walls and its back wall, just outside its inner box."""
    line = sign * geometry.half_length
    back = sign * (geometry.half_length + geometry.goal_depth + half_thickness)
    post = geometry.goal_width / 2.0 + half_thickness
    return [((line, post), (back, post)), ((line, -post), (back, -post)), ((back, -post), (back, post))]


BOUNDARY_DEPTH = 0.5
"""m: how thick the boundary walls are modelled. Nothing lies behind them, so they are made deep enough that no
ball or robot can tunnel through in one physics step even at low physics rates (the inner face is what counts)."""


def add_walls(space: pymunk.Space, geometry: FieldGeometry, thickness: float, restitution: float) -> None:
    """Put the run-off boundary walls and both goals into ``space`` as static segments.

    The boundary walls' inner faces stand at the edge of the run-off; the goal walls are ``thickness`` thick.
    """
    half, deep = thickness / 2.0, BOUNDARY_DEPTH / 2.0
    wx = geometry.half_length + geometry.boundary_width_goal_line + deep
    wy = geometry.half_width + geometry.boundary_width + deep
    corners = [(-wx, -wy), (wx, -wy), (wx, wy), (-wx, wy)]
    walls: list[tuple[tuple[tuple[float, float], tuple[float, float]], float, int]] = [
        ((corners[i], corners[(i + 1) % 4]), deep, BOUNDARY_CATEGORY) for i in range(4)
    ]
    for sign in (1.0, -1.0):
        walls += [(segment, half, GOAL_CATEGORY) for segment in _segments_of_goal(geometry, sign, half)]
    for (a, b), radius, category in walls:
        shape = pymunk.Segment(space.static_body, a, b, radius)
        shape.elasticity = restitution
        shape.friction = 0.0
        shape.collision_type = WALL_TYPE
        shape.filter = pymunk.ShapeFilter(categories=category, mask=ALL_CATEGORIES)
        space.add(shape)


def penalty_area_at(geometry: FieldGeometry, x: float, y: float, margin: float = 0.0) -> GoalSide | None:
    """Which goal's penalty (defense) area the field point (x, y) lies in, if any, grown by ``margin`` metres.

    The physics has no penalty areas (robots may drive through them); the game-controller model reads this
    for the defender and attacker rules.
    """
    if geometry.in_penalty_area(x, y, ours=False, margin=margin):
        return GoalSide.POSITIVE_X
    if geometry.in_penalty_area(x, y, ours=True, margin=margin):
        return GoalSide.NEGATIVE_X
    return None


class LineJudge:
    """Watches the ball against the lines and reports a goal or an out exactly once each time play is live.

    The whole ball must be over the outer edge of the line (rules: the lines belong to the field). After a goal
    or an out the judge stays quiet until the ball is placed (``rearm``) or comes back inside the field lines, as
    the game controller's ball placement would have it; so a ball resting in the goal counts one goal, not one per
    step.
    """

    def __init__(self, geometry: FieldGeometry) -> None:
        margin = geometry.line_thickness / 2.0 + geometry.ball_radius
        self._out_x = geometry.half_length + margin
        self._out_y = geometry.half_width + margin
        self._half_length = geometry.half_length
        self._half_width = geometry.half_width
        self._post = geometry.goal_width / 2.0
        self._goal_height = geometry.goal_height
        self.live = True

    def rearm(self, x: float, y: float) -> None:
        """The ball was placed at (x, y): play is live again if it lies inside the field lines."""
        self.live = abs(x) <= self._half_length and abs(y) <= self._half_width

    def judge(
        self, time: float, x: float, y: float, z: float, last_touch: tuple[TeamColor, int] | None
    ) -> Event | None:
        """The event the ball at (x, y, z) causes now, if any."""
        if not self.live:
            if abs(x) <= self._half_length and abs(y) <= self._half_width:
                self.live = True
            return None
        over_goal_line = abs(x) > self._out_x
        if not over_goal_line and abs(y) <= self._out_y:
            return None
        self.live = False
        color, robot_id = last_touch if last_touch is not None else (None, None)
        if over_goal_line and abs(y) < self._post and z < self._goal_height:
            side = GoalSide.POSITIVE_X if x > 0 else GoalSide.NEGATIVE_X
            return Goal(time, side, color, robot_id, x, y)
        where = OutLine.GOAL_LINE if over_goal_line else OutLine.TOUCH_LINE
        return BallOut(time, x, y, where, color, robot_id)

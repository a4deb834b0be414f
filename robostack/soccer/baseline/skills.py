"""The baseline's skills: what one robot does for one tick, each a function of the full situation.

Every skill ends in :func:`go_to`, the one place that calls the motion law (``robostack.soccer.motion``), so
that swapping the control law is a one-line change and every skill obeys the same limits: STOP's speed, the
distance kept from the ball at set pieces (with a detour round it rather than through it), the defense areas
closed to field robots, and the own half at a kickoff.
"""

from __future__ import annotations

import math

from robostack.model.command import Command, KickKind
from robostack.model.game import GamePhase
from robostack.model.world import Ball, Robot, wrap_angle
from robostack.soccer.baseline.geometry import (
    Point,
    ball_at,
    inside_field,
    intercept,
    open_goal_target,
    outside_defense_areas,
    segment_distance,
    shot_block_point,
)
from robostack.soccer.baseline.situation import Situation
from robostack.soccer.motion import move_to

HOLD_DISTANCE = 0.13  # m, robot centre to ball centre: the ball is at the dribbler bar
LINED_UP_ACROSS = 0.025  # m off the kick line: the ball meets the middle of the bar, not its corner
LINED_UP_HEADING = 0.05  # rad: the kick leaves along the heading, so this is the aim's error
_KICKOFF_PHASES = (GamePhase.PREPARE_KICKOFF, GamePhase.KICKOFF)


def go_to(
    s: Situation,
    robot: Robot,
    target: Point,
    theta: float,
    *,
    keeper: bool = False,
    exempt: bool = False,
    max_speed: float | None = None,
    dribbler: float = 0.0,
    kick: KickKind = KickKind.NONE,
    kick_speed: float = 0.0,
) -> Command:
    """Drive to ``target`` facing ``theta`` within the rules in force (see the module docstring).

    ``keeper`` may enter our defense area; ``exempt`` (our set-piece kicker, the ball handler in play) may
    approach the ball.
    """
    geometry = s.geometry
    point = inside_field(target, geometry, margin=-0.1 if keeper else 0.1)
    if not keeper:
        point = outside_defense_areas(point, geometry)
    if s.game.phase in _KICKOFF_PHASES and not exempt:
        point = _outside_centre_circle((min(point[0], -0.15), point[1]), s.keep_off or 0.75)
    ball = s.ball
    if ball is not None and s.keep_off > 0.0 and not exempt:
        point = _detour((robot.x, robot.y), _off_ball(point, ball, s.keep_off), ball, s.keep_off)
    caps = [c for c in (max_speed, s.speed_cap) if c is not None]
    return move_to(
        robot, point[0], point[1], theta, limits=s.config.limits, max_speed=min(caps) if caps else None,
        dribbler=dribbler, kick=kick, kick_speed=kick_speed,
    )  # fmt: skip


def _outside_centre_circle(point: Point, radius: float) -> Point:
    distance = math.hypot(*point)
    if distance >= radius:
        return point
    if distance < 1e-6:
        return (-radius, 0.0)
    return (point[0] / distance * radius, point[1] / distance * radius)


def _off_ball(point: Point, ball: Ball, keep_off: float) -> Point:
    dx, dy = point[0] - ball.x, point[1] - ball.y
    distance = math.hypot(dx, dy)
    if distance >= keep_off:
        return point
    if distance < 1e-6:
        dx, dy, distance = -1.0, 0.0, 1.0
    return (ball.x + dx / distance * keep_off, ball.y + dy / distance * keep_off)


def _detour(start: Point, goal: Point, ball: Ball, keep_off: float) -> Point:
    """A waypoint beside the ball when the straight way from ``start`` to ``goal`` passes too close to it."""
    if segment_distance((ball.x, ball.y), start, goal) >= keep_off * 0.9:
        return goal
    dx, dy = start[0] - ball.x, start[1] - ball.y
    distance = math.hypot(dx, dy) or 1.0
    gx, gy = goal[0] - ball.x, goal[1] - ball.y
    turn = 1.0 if dx * gy - dy * gx >= 0.0 else -1.0  # go round on the side the goal lies
    angle = math.atan2(dy, dx) + turn * 0.6
    reach = max(keep_off * 1.15, min(distance, keep_off * 1.5))
    return (ball.x + reach * math.cos(angle), ball.y + reach * math.sin(angle))


def facing(robot: Robot, point: Point) -> float:
    return math.atan2(point[1] - robot.y, point[0] - robot.x)


def face_ball(s: Situation, robot: Robot) -> float:
    return facing(robot, (s.ball.x, s.ball.y)) if s.ball is not None else robot.theta


def holds_ball(robot: Robot, ball: Ball) -> bool:
    """The ball sits at ``robot``'s dribbler bar."""
    dx, dy = ball.x - robot.x, ball.y - robot.y
    return math.hypot(dx, dy) < HOLD_DISTANCE and abs(wrap_angle(math.atan2(dy, dx) - robot.theta)) < 0.5


def get_behind_ball(
    s: Situation, robot: Robot, aim: float, distance: float, *, keeper: bool = False
) -> Command:
    """Stand ``distance`` m behind the ball on the line ``aim``, facing along it; from in front of or beside the
    ball, round it first, not through it."""
    ball = s.ball
    if ball is None:
        return go_to(s, robot, (robot.x, robot.y), robot.theta, keeper=keeper, exempt=True)
    ux, uy = math.cos(aim), math.sin(aim)
    along = (robot.x - ball.x) * ux + (robot.y - ball.y) * uy
    across = -(robot.x - ball.x) * uy + (robot.y - ball.y) * ux
    if along > -0.1 and abs(across) < 0.3:
        side = 1.0 if across >= 0.0 else -1.0
        point = (ball.x - ux * 0.35 - uy * 0.35 * side, ball.y - uy * 0.35 + ux * 0.35 * side)
        return go_to(s, robot, point, aim, keeper=keeper, exempt=True)
    return go_to(s, robot, (ball.x - ux * distance, ball.y - uy * distance), aim, keeper=keeper, exempt=True)


def kick_at(
    s: Situation,
    robot: Robot,
    target: Point,
    speed: float,
    *,
    kind: KickKind = KickKind.FLAT,
    keeper: bool = False,
) -> Command:
    """Kick the ball towards ``target`` at ``speed``: line up behind it and drive through it with the kicker
    armed; with the ball already at the dribbler, turn on the spot holding it and fire once aimed."""
    ball = s.ball
    if ball is None:
        return go_to(s, robot, (robot.x, robot.y), robot.theta, keeper=keeper, exempt=True)
    aim = math.atan2(target[1] - ball.y, target[0] - ball.x)
    error = abs(wrap_angle(robot.theta - aim))
    if holds_ball(robot, ball):
        armed = KickKind.NONE if error > LINED_UP_HEADING else kind
        return go_to(s, robot, (robot.x, robot.y), aim, keeper=keeper, exempt=True, dribbler=1.0,
                     kick=armed, kick_speed=speed)  # fmt: skip
    ux, uy = math.cos(aim), math.sin(aim)
    along = (robot.x - ball.x) * ux + (robot.y - ball.y) * uy
    across = -(robot.x - ball.x) * uy + (robot.y - ball.y) * ux
    if along < -0.05 and abs(across) < LINED_UP_ACROSS and error < LINED_UP_HEADING:
        return go_to(s, robot, (ball.x + ux * 0.1, ball.y + uy * 0.1), aim, keeper=keeper, exempt=True,
                     max_speed=1.5, dribbler=0.3, kick=kind, kick_speed=speed)  # fmt: skip
    return get_behind_ball(s, robot, aim, s.config.behind_ball, keeper=keeper)


def shot(s: Situation, source: Point, *, aiming: bool = False) -> tuple[Point, float]:
    """The best point to shoot at from ``source`` (the widest open part of their goal) and the angle it spans;
    ``aiming``: the ball handler's own shot, which keeps last tick's aim while it stays nearly as good."""
    prefer = s.intent.shot_y if aiming else None
    return open_goal_target(source, s.geometry, s.opponents, prefer=prefer)


def shoot(s: Situation, robot: Robot) -> Command:
    """Kick at the widest open part of their goal."""
    ball = s.ball
    source = (ball.x, ball.y) if ball is not None else (robot.x, robot.y)
    target, _ = shot(s, source)
    return kick_at(s, robot, target, s.config.shot_speed)


def pass_speed(s: Situation, distance: float) -> float:
    """A pass fast enough not to be cut out, slow enough to arrive near 1.5 m/s at the receiver."""
    config = s.config
    return max(config.pass_speed_min, min(config.pass_speed_max, math.sqrt(1.2**2 + 2.0 * 1.0 * distance)))


def pass_to(s: Situation, robot: Robot, receiver: Robot) -> Command:
    """Pass to ``receiver``, leading it by where its current velocity takes it while the ball travels."""
    ball = s.ball
    if ball is None:
        return go_to(s, robot, (robot.x, robot.y), robot.theta, exempt=True)
    distance = receiver.distance_to(ball.x, ball.y)
    speed = pass_speed(s, distance)
    travel = min(1.5, distance / speed)
    lead = (receiver.x + receiver.vx * travel, receiver.y + receiver.vy * travel)
    return kick_at(s, robot, lead, speed)


def pass_coming(s: Situation, robot: Robot) -> bool:
    """The ball rolls towards ``robot``: its path over the next 2 s passes within 0.6 m, ahead of the ball."""
    ball = s.ball
    if ball is None or ball.speed < 0.8:
        return False
    ahead = (robot.x - ball.x) * ball.vx + (robot.y - ball.y) * ball.vy > 0.0
    return ahead and segment_distance((robot.x, robot.y), (ball.x, ball.y), ball_at(ball, 2.0)) < 0.6


def receive(s: Situation, robot: Robot, *, keeper: bool = False) -> Command:
    """Meet the rolling ball: stand on its path where the robot gets first, facing it, dribbler on."""
    ball = s.ball
    if ball is None:
        return go_to(s, robot, (robot.x, robot.y), robot.theta, keeper=keeper)
    point, _ = intercept(robot, ball, s.config.limits.max_speed * 0.8)
    return go_to(s, robot, point, face_ball(s, robot), keeper=keeper, exempt=True, dribbler=1.0)


def block_shot_line(s: Situation, robot: Robot, offset: float = 0.0) -> Command:
    """Stand where the line from the ball to our goal centre leaves our defense area, ``offset`` m to the side
    (two defenders cover the goal's width between them), facing the ball."""
    ball = s.ball
    source = (ball.x, ball.y) if ball is not None else (0.0, 0.0)
    x, y = shot_block_point(source, s.geometry)
    gx = -s.geometry.half_length
    dx, dy = source[0] - gx, source[1]
    length = math.hypot(dx, dy) or 1.0
    point = (x - dy / length * offset, y + dx / length * offset)
    return go_to(s, robot, point, face_ball(s, robot))


def mark(s: Situation, robot: Robot, opponent: Robot, gap: float = 0.35) -> Command:
    """Stand ``gap`` m off ``opponent`` towards the ball, in the lane a pass to it would take."""
    ball = s.ball
    toward = (ball.x, ball.y) if ball is not None else s.geometry.our_goal
    dx, dy = toward[0] - opponent.x, toward[1] - opponent.y
    length = math.hypot(dx, dy) or 1.0
    point = (opponent.x + dx / length * gap, opponent.y + dy / length * gap)
    return go_to(s, robot, point, face_ball(s, robot))


def keep_goal(s: Situation, robot: Robot) -> Command:
    """The keeper: on the ball's line to our goal centre just before the goal line, covering a rolling ball's
    crossing point when a shot comes."""
    geometry = s.geometry
    goal_x = -geometry.half_length
    line_x = goal_x + 0.12
    reach = geometry.goal_width / 2.0 - 0.05
    ball = s.ball
    if ball is None:
        return go_to(s, robot, (line_x, 0.0), 0.0, keeper=True)
    y = ball.y * 0.5 if ball.x > goal_x + 0.2 else math.copysign(reach, ball.y)
    if ball.vx < -0.5 and ball.x > line_x:
        t = (line_x - ball.x) / ball.vx
        y = ball.y + ball.vy * t
    y = max(-reach, min(reach, y))
    return go_to(s, robot, (line_x, y), face_ball(s, robot), keeper=True)


def place_ball(s: Situation, robot: Robot, target: Point) -> Command:
    """Carry the ball to ``target`` on the dribbler, then back off from it slowly."""
    ball = s.ball
    if ball is None:
        return go_to(s, robot, (robot.x, robot.y), robot.theta, exempt=True)
    tx, ty = target
    if math.hypot(ball.x - tx, ball.y - ty) < 0.08 and ball.speed < 0.2:
        back = math.atan2(robot.y - ty, robot.x - tx)
        return go_to(s, robot, (tx + 0.6 * math.cos(back), ty + 0.6 * math.sin(back)), robot.theta,
                     exempt=True, max_speed=0.5)  # fmt: skip
    if not holds_ball(robot, ball):
        return go_to(
            s, robot, (ball.x, ball.y), face_ball(s, robot), exempt=True, max_speed=1.0, dribbler=1.0
        )
    reach = 0.09 + s.geometry.ball_radius
    heading = robot.theta
    return go_to(s, robot, (tx - reach * math.cos(heading), ty - reach * math.sin(heading)), heading,
                 exempt=True, max_speed=0.8, dribbler=1.0)  # fmt: skip

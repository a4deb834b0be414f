"""The order-based team's control laws (the ``f`` of its EAs): drive with avoidance, get behind the ball,
capture it with the dribbler, turn with it, aim and kick, pass leading the receiver, keep a distance.

Driving is time-optimal under the limits (bang-bang): full speed until the braking curve v = √(2·a·d), then full
braking (:func:`~robostack.soccer.motion.move_to` with a stiff gain). Before that the target is made legal and
the path safe: targets are clamped into the field and, for field players, out of both defence areas; when a
robot (or, if asked, the ball) lies within 0.25 m of the straight path, the robot first heads for a waypoint
beside it, on the side the obstacle is off the path. Everything is a pure function of the context.
"""

from __future__ import annotations

import math

from robostack.model.command import Command, KickKind, chip_speed_for_distance
from robostack.model.rules import MAX_BALL_SPEED, ROBOT_RADIUS
from robostack.model.world import Ball, field_velocity_to_robot, wrap_angle
from robostack.soccer.context import Me
from robostack.soccer.motion import MotionLimits

LIMITS = MotionLimits(max_speed=3.0, max_brake=3.0, max_omega=8.0, position_gain=8.0, heading_gain=6.0)
CLEARANCE = 0.25
"""m: a centre-to-path distance below this makes a robot steer round an obstacle."""
BALL_CLEARANCE = 0.2
"""m: the same for the ball, when a path avoids it."""
BALL = -1
"""The id the ball goes by among a path's obstacles (robots' ids are 0 and up; theirs go by ``None``)."""
KICK_SPEED = 6.0
"""m/s: shots (under the rules' 6.5 m/s)."""


def legal_target(me: Me, x: float, y: float) -> tuple[float, float]:
    """``(x, y)`` clamped into the field (plus 0.1 m) and, for a field player, out of both defence areas."""
    geometry = me.context.geometry
    x = max(-geometry.half_length - 0.1, min(geometry.half_length + 0.1, x))
    y = max(-geometry.half_width - 0.1, min(geometry.half_width + 0.1, y))
    if me.id == me.context.keeper_id:
        return x, y
    margin = ROBOT_RADIUS + 0.05
    if abs(x) < geometry.half_length - geometry.penalty_area_depth - margin:
        return x, y  # short of both defence areas (the cheap test most targets pass)
    for ours in (True, False):
        if geometry.in_penalty_area(x, y, ours, margin):
            edge_x = geometry.half_length - geometry.penalty_area_depth - margin
            edge_y = geometry.penalty_area_width / 2.0 + margin
            depth = abs(x) - edge_x
            side = edge_y - abs(y)
            if depth <= side:
                x = math.copysign(edge_x, x)
            else:
                y = math.copysign(edge_y, y)
    return x, y


def waypoint(me: Me, x: float, y: float, avoid_ball: bool) -> tuple[float, float]:
    """The point to head for now on the way to ``(x, y)``: the target, or a detour beside the nearest
    obstacle on the straight path."""
    robot = me.robot
    dx, dy = x - robot.x, y - robot.y
    length = math.hypot(dx, dy)
    if length < 0.05:
        return x, y
    ux, uy = dx / length, dy / length
    obstacles = me.context.robot_positions  # (x, y, id): theirs, then ours, me among them
    ball = me.context.ball
    if avoid_ball and ball is not None:
        obstacles = (*obstacles, (ball.x, ball.y, BALL))
    nearest: tuple[float, float, float, float] | None = None
    limit = length  # ahead of the robot, short of the target, and nearer than the nearest found so far
    rx, ry, my_id = robot.x, robot.y, robot.id
    for ox, oy, owner in obstacles:
        ex, ey = ox - rx, oy - ry
        along = ex * ux + ey * uy
        if 0.0 < along < limit and owner != my_id:
            across = -ex * uy + ey * ux
            if abs(across) < (BALL_CLEARANCE if owner == BALL else CLEARANCE):
                nearest, limit = (along, across, ox, oy), along
    if nearest is None:
        return x, y
    along, across, ox, oy = nearest
    side = -1.0 if across >= 0.0 else 1.0  # pass on the side away from the obstacle
    offset = CLEARANCE + 0.1
    # Beside the obstacle and a little past it, so that a robot already beside it keeps going.
    past = min(0.2, max(0.0, length - along))
    return ox - uy * offset * side + ux * past, oy + ux * offset * side + uy * past


def drive(
    me: Me,
    x: float,
    y: float,
    theta: float,
    *,
    max_speed: float | None = None,
    dribbler: float = 0.0,
    kick: KickKind = KickKind.NONE,
    kick_speed: float = 0.0,
    avoid: bool = True,
    avoid_ball: bool = False,
    feedforward: tuple[float, float] = (0.0, 0.0),
) -> Command:
    """Drive to a legal ``(x, y)`` round obstacles, turning to ``theta``; under the game's speed limit."""
    x, y = legal_target(me, x, y)
    if avoid:
        x, y = waypoint(me, x, y, avoid_ball)
    game_cap = (
        me.context.game.max_speed * 0.8 if math.isfinite(me.context.game.max_speed) else LIMITS.max_speed
    )
    cap = min(game_cap, LIMITS.max_speed if max_speed is None else max_speed)
    robot = me.robot
    dx, dy = x - robot.x, y - robot.y
    distance = math.hypot(dx, dy)
    # Bang-bang: full speed until the braking curve, then full braking; a stiff gain only in the last centimetres.
    speed = min(cap, LIMITS.position_gain * distance, math.sqrt(2.0 * LIMITS.max_brake * distance))
    vx, vy = (dx / distance * speed, dy / distance * speed) if distance > 1e-9 else (0.0, 0.0)
    vx, vy = vx + feedforward[0], vy + feedforward[1]  # a target moving with the ball
    total = math.hypot(vx, vy)
    if total > cap:
        vx, vy = vx * cap / total, vy * cap / total
    omega = max(
        -LIMITS.max_omega, min(LIMITS.max_omega, LIMITS.heading_gain * wrap_angle(theta - robot.theta))
    )
    forward, left = field_velocity_to_robot(vx, vy, robot.theta)
    kick_speed = min(kick_speed, MAX_BALL_SPEED - 0.3) if kick is not KickKind.NONE else 0.0
    return Command(me.id, forward, left, omega, kick=kick, kick_speed=kick_speed, dribbler=dribbler)


def intercept(me: Me) -> tuple[float, float, float, float]:
    """Where and how fast the ball will be when this robot can first get there: (x, y, vx, vy).

    The ball rolls on, decelerating at the rolling friction; the robot is assumed to cover 2.5 m/s on average.
    """
    ball = me.context.ball
    if ball is None:
        return (me.robot.x, me.robot.y, 0.0, 0.0)
    speed = ball.speed
    decel = abs(me.context.geometry.ball_models.acc_roll) + 0.1
    ux, uy = (ball.vx / speed, ball.vy / speed) if speed > 1e-6 else (0.0, 0.0)
    t = 0.0
    while t < 3.0:
        v = max(0.0, speed - decel * t)
        travelled = (speed + v) / 2.0 * t
        bx, by = ball.x + ux * travelled, ball.y + uy * travelled
        if me.robot.distance_to(bx, by) / 2.5 <= t + 0.05:
            return (bx, by, ux * v, uy * v)
        t += 0.05
    v = max(0.0, speed - decel * t)
    travelled = (speed + v) / 2.0 * t
    return (ball.x + ux * travelled, ball.y + uy * travelled, ux * v, uy * v)


def get_ball(me: Me, aim: float, *, kick: KickKind = KickKind.NONE, kick_speed: float = 0.0) -> Command:
    """Get behind the ball on the line ``aim`` (going round it from in front), then drive onto it with the
    dribbler on to capture it; with a ``kick``, the kicker armed fires as it touches."""
    ball = me.context.ball
    if ball is None:
        return Command(me.id)
    robot = me.robot
    bx, by, bvx, bvy = intercept(me)  # a rolling ball is met where it will be
    ff = (bvx, bvy)
    ux, uy = math.cos(aim), math.sin(aim)
    along = (robot.x - bx) * ux + (robot.y - by) * uy
    across = -(robot.x - bx) * uy + (robot.y - by) * ux
    facing = abs(math.remainder(robot.theta - aim, math.tau))
    gap = robot.distance_to(bx, by)
    bearing = abs(math.remainder(math.atan2(by - robot.y, bx - robot.x) - robot.theta, math.tau))
    if kick is KickKind.NONE and gap < 0.35 and bearing < 0.25 and facing < 1.2:
        # The ball is just ahead of the dribbler and roughly on the way: take it now, turn with it afterwards.
        heading = math.atan2(by - robot.y, bx - robot.x)
        return drive(
            me, bx, by, heading, max_speed=1.0 + math.hypot(*ff), dribbler=1.0, avoid=False, feedforward=ff
        )
    if along > -0.12 or (abs(across) > 0.08 and along > -0.3):
        side = 1.0 if across >= 0.0 else -1.0
        behind = 0.3
        if along > -0.12 and abs(across) < 0.25:  # in front of the ball: round it
            return drive(
                me,
                bx - ux * behind - uy * behind * side,
                by - uy * behind + ux * behind * side,
                aim,
                avoid_ball=True,
                feedforward=ff,
            )
        return drive(me, bx - ux * behind, by - uy * behind, aim, avoid_ball=True, feedforward=ff)
    if abs(across) > 0.06 or facing > 0.3:
        return drive(me, bx - ux * 0.2, by - uy * 0.2, aim, avoid=False, feedforward=ff)
    return drive(
        me,
        bx + ux * 0.05,
        by + uy * 0.05,
        aim,
        feedforward=ff,
        max_speed=1.2 + math.hypot(*ff),
        dribbler=1.0,
        kick=kick,
        kick_speed=kick_speed,
        avoid=False,
    )


AIM_TOLERANCE = 0.05
"""rad: the heading error at which a robot holding the ball kicks."""
AIM_LATENCY = 0.06
"""s: from a command to the kick it asks for (vision, the tick, the radio, the firmware): the heading a kick leaves
along is the tracked heading turned on for this long at the tracked turn rate."""
SETTLED_OMEGA = 1.0
"""rad/s: a robot turning faster than this does not kick (its heading at the kick is too uncertain)."""


def aim_and_kick(me: Me, tx: float, ty: float, speed: float) -> Command:
    """Holding the ball: turn with it towards ``(tx, ty)`` (slowly, dribbler on) and kick once aligned: the
    heading it will have when the kick fires (:data:`AIM_LATENCY` on) within :data:`AIM_TOLERANCE`, and no
    longer turning fast."""
    robot = me.robot
    aim = math.atan2(ty - robot.y, tx - robot.x)
    error = abs(math.remainder(aim - robot.theta - robot.omega * AIM_LATENCY, math.tau))
    if error > AIM_TOLERANCE or abs(robot.omega) > SETTLED_OMEGA:
        # Turn about the ball, not the robot's centre, so the dribbler keeps it.
        omega = max(-2.5, min(2.5, 4.0 * math.remainder(aim - robot.theta, math.tau)))
        return Command(me.id, 0.15, 0.0, omega, dribbler=1.0)
    return drive(
        me,
        robot.x + math.cos(aim) * 0.3,
        robot.y + math.sin(aim) * 0.3,
        aim,
        max_speed=0.8,
        dribbler=0.5,
        kick=KickKind.FLAT,
        kick_speed=speed,
        avoid=False,
    )


def pass_speed(distance: float) -> float:
    """m/s that brings a ball ``distance`` m away at about 1.5 m/s (sliding friction ~3 m/s², rolling after)."""
    return max(2.0, min(5.0, math.sqrt(1.5**2 + 2.0 * 0.8 * distance)))


CHIP_ELEVATION = math.radians(45.0)
"""rad: the chip kicker's elevation (the robots' mechanics; the sim's default)."""


def chip_speed(distance: float) -> float:
    """The launch speed (m/s, 3-D) that makes a chip first land ``distance`` m away: d = v²·sin(2α)/g."""
    return min(MAX_BALL_SPEED - 0.3, chip_speed_for_distance(distance, CHIP_ELEVATION))


def lead_point(ball: Ball, rx: float, ry: float, rvx: float, rvy: float) -> tuple[float, float]:
    """Where to pass to a receiver moving at (rvx, rvy): its position in the ball's travel time (first order)."""
    travel = math.hypot(rx - ball.x, ry - ball.y) / 3.0
    return rx + rvx * travel, ry + rvy * travel


def keep_away(me: Me, distance: float, home: tuple[float, float], theta: float) -> Command:
    """Go to ``home`` but stay ``distance`` m off the ball, below 1.2 m/s (STOP's 1.5 m/s, less margin)."""
    ball = me.context.ball
    x, y = home
    if ball is not None and math.hypot(x - ball.x, y - ball.y) < distance:
        away = math.atan2(y - ball.y, x - ball.x) if math.hypot(x - ball.x, y - ball.y) > 1e-6 else math.pi
        x, y = ball.x + math.cos(away) * distance, ball.y + math.sin(away) * distance
    robot = me.robot
    if ball is not None and robot.distance_to(ball.x, ball.y) < distance:
        # Straight away from the ball, or, where that leaves the field (a ball between me and a goal's back
        # wall or a touch line), the nearest direction off it that stays in.
        away = math.atan2(robot.y - ball.y, robot.x - ball.x)
        reach = distance + 0.1
        geometry = me.context.geometry
        for turn in (0.0, 0.5, -0.5, 1.0, -1.0, 1.6, -1.6):
            x, y = ball.x + math.cos(away + turn) * reach, ball.y + math.sin(away + turn) * reach
            if geometry.in_field(x, y):
                break
    return drive(me, x, y, theta, max_speed=1.2, avoid_ball=True)

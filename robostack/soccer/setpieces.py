"""EAs the paper's 2007 game never had: HALT, STOP, the goalkeeper, kickoffs, free kicks, penalties and ball
placement. They are EAs like the nine (``f``, φ, ψ, p̂, Θ) and are picked by the same Algorithm 1 from the
phase's ordering in the ordering file; p̂ and Θ are first guesses (docs/decisions.md).

The taker of a set piece of ours is the best placed field robot (:attr:`Context.best_placed`), so the team
agrees on it without talking; the team nominates it, and the safety layer exempts it from its ball distance
(at most one robot, while the set piece is ours).
"""

from __future__ import annotations

import math

from robostack.core.action import ElementaryAction
from robostack.model.command import Command, KickKind
from robostack.model.game import GamePhase
from robostack.model.rules import PENALTY_BEHIND_BALL_DISTANCE, STOP_BALL_DISTANCE
from robostack.model.world import Ball, Side
from robostack.soccer import skills
from robostack.soccer.context import Me
from robostack.soccer.plays import wander_spot

EA = ElementaryAction[Me, Command]

TAKERS = frozenset({"kickoff_kick", "free_kick", "penalty_kick", "place_ball"})
"""EAs whose robot the team nominates to approach the ball at a set piece of ours (the safety layer's
:func:`~robostack.safety.exempt_robot` lets at most one through)."""
KEEP_DISTANCE = STOP_BALL_DISTANCE + 0.3
"""m from the ball kept at STOP and their set pieces: the rules' 0.5 m, the safety layer's 0.1 m, and slack."""


def _taker(me: Me, *phases: GamePhase) -> bool:
    game = me.context.game
    return game.phase in phases and game.side is Side.US and me.context.best_placed == me.id


def _face_ball(me: Me) -> float:
    ball = me.context.ball
    return me.robot.theta if ball is None else math.atan2(ball.y - me.robot.y, ball.x - me.robot.x)


def _ball_moving(me: Me) -> bool:
    ball = me.context.ball
    return ball is not None and ball.speed > 1.0


def _rank(me: Me) -> int:
    return me.context.field_rank.get(me.id, 0)


def _near(me: Me, spot: tuple[float, float], tolerance: float = 0.15) -> bool:
    return me.robot.distance_to(*spot) < tolerance


# -- HALT and STOP --------------------------------------------------------------------------------------------


def _halt(me: Me) -> Command:
    return Command.halt(me.id)


def _keep_distance_home(me: Me) -> tuple[float, float]:
    """The wander spot, pushed off the ball and, at a placement, off the target and the line to it. The best
    placed robot waits behind the ball instead, on the line from their goal, ready for a restart of ours."""
    x, y = wander_spot(me)
    c = me.context
    ball = c.ball
    if ball is not None and c.best_placed == me.id:
        gx, gy = c.geometry.their_goal
        aim = math.atan2(gy - ball.y, gx - ball.x)
        x, y = ball.x - math.cos(aim) * KEEP_DISTANCE, ball.y - math.sin(aim) * KEEP_DISTANCE
    target = c.game.ball_placement_target if c.game.phase is GamePhase.BALL_PLACEMENT else None
    if ball is not None and target is not None:
        bx, by, tx, ty = ball.x, ball.y, target[0], target[1]
        dx, dy = tx - bx, ty - by
        length2 = dx * dx + dy * dy
        s = 0.0 if length2 < 1e-9 else max(0.0, min(1.0, ((x - bx) * dx + (y - by) * dy) / length2))
        px, py = bx + s * dx, by + s * dy
        gap = math.hypot(x - px, y - py)
        if gap < KEEP_DISTANCE:
            away = math.atan2(y - py, x - px) if gap > 1e-6 else math.atan2(dx, -dy)
            x, y = px + math.cos(away) * KEEP_DISTANCE, py + math.sin(away) * KEEP_DISTANCE
    return x, y


def _keep_distance(me: Me) -> Command:
    return skills.keep_away(me, KEEP_DISTANCE, _keep_distance_home(me), _face_ball(me))


def _distance_kept(me: Me) -> bool:
    ball = me.context.ball
    slow = math.hypot(me.robot.vx, me.robot.vy) < 1.5
    return slow and (ball is None or me.robot.distance_to(ball.x, ball.y) > STOP_BALL_DISTANCE + 0.1)


# -- the goalkeeper -------------------------------------------------------------------------------------------


KEEPER_LINE = 0.12
"""m in front of our goal line: where the keeper meets a ball rolling at the goal."""
KEEPER_OUT = 0.45
"""m: how far in front of the goal line the keeper comes out on the ball's bisector, at most."""


def _keeper_spot(me: Me) -> tuple[float, float]:
    return me.spot("keeper", _keeper_spot_of)


def _keeper_spot_of(me: Me) -> tuple[float, float]:
    """Where a ball rolling at our goal crosses the keeper's line; otherwise on the bisector of the angle the
    goal posts make at the ball, come out up to :data:`KEEPER_OUT` (but never past half the ball's distance),
    where the keeper's body shadows the most of the goal from the ball."""
    c = me.context
    geometry, ball = c.geometry, c.ball
    goal_x = -geometry.half_length
    x = goal_x + KEEPER_LINE
    reach = geometry.goal_width / 2.0 - 0.05
    if ball is None:
        return x, 0.0
    if ball.vx < -0.5 and ball.x > x:
        y = ball.y + ball.vy * (x - ball.x) / ball.vx
        if abs(y) < geometry.goal_width / 2.0 + 0.2:
            return x, max(-reach, min(reach, y))
    depth = ball.x - goal_x
    if depth < 0.2:  # the ball is about on our goal line: guard the near post
        return x, math.copysign(reach, ball.y)
    half = geometry.goal_width / 2.0
    left = math.atan2(half - ball.y, goal_x - ball.x)
    right = math.atan2(-half - ball.y, goal_x - ball.x)
    bisector = right + math.remainder(left - right, math.tau) / 2.0
    out = min(KEEPER_OUT, depth / 2.0)
    keeper_x = goal_x + max(KEEPER_LINE, out)
    y = ball.y + math.tan(bisector) * (keeper_x - ball.x) if abs(math.cos(bisector)) > 1e-6 else ball.y
    return keeper_x, max(-reach, min(reach, y))


CLEAR_SPEED = 1.5
"""m/s: a ball in our defence area slower than this, or rolling out of it, is the keeper's to clear."""


def _clearing(me: Me) -> bool:
    """Running play, and a ball in our defence area that is not shot at our goal: slow, or rolling out. Nobody
    else of ours may play it there (field players stay out of the defence area)."""
    c = me.context
    ball = c.ball
    return (
        c.game.phase is GamePhase.RUNNING
        and ball is not None
        and (ball.speed < CLEAR_SPEED or ball.vx > 0.0)
        and c.geometry.in_penalty_area(ball.x, ball.y, ours=True)
    )


def _goalkeeper(me: Me) -> Command:
    ball = me.context.ball
    if ball is not None and _clearing(me):
        aim = math.atan2(math.copysign(me.context.geometry.half_width, ball.y) * 0.8, 3.0)
        return skills.get_ball(me, aim, kick=KickKind.FLAT, kick_speed=4.0)
    x, y = _keeper_spot(me)
    if me.context.game.ball_distance > 0.0:  # STOP and their set pieces: to the spot, but round the ball
        return skills.keep_away(me, KEEP_DISTANCE, (x, y), _face_ball(me))
    return skills.drive(me, x, y, _face_ball(me), avoid=False)


def _goalkeeper_admissible(me: Me) -> bool:
    c = me.context
    if me.id != c.keeper_id:
        return False
    if c.game.ball_distance <= 0.0 or c.ball is None:
        return True
    return math.hypot(*(a - b for a, b in zip(_keeper_spot(me), (c.ball.x, c.ball.y), strict=True))) > (
        c.game.ball_distance + 0.3
    )


# -- kickoff --------------------------------------------------------------------------------------------------


def _kickoff_spot(me: Me) -> tuple[float, float]:
    geometry = me.context.geometry
    rank = _rank(me)
    row, col = divmod(rank, 3)
    return -geometry.center_circle_radius - 0.4 - 0.8 * row, (col - 1) * geometry.half_width * 0.5 + 0.3


def _kickoff_formation(me: Me) -> Command:
    spot = _kickoff_spot(me)
    return skills.drive(me, *spot, _face_ball(me), avoid_ball=True)


def _kickoff_kick(me: Me) -> Command:
    ball = me.context.ball
    if ball is None:
        return Command(me.id)
    if me.context.game.phase is GamePhase.PREPARE_KICKOFF:
        return skills.drive(me, ball.x - 0.25, ball.y, 0.0, max_speed=1.5, avoid_ball=True)
    if me.context.shot_open:
        aim_y, _ = me.context.shot
        aim = math.atan2(aim_y - ball.y, me.context.geometry.half_length - ball.x)
        return skills.get_ball(me, aim, kick=KickKind.FLAT, kick_speed=skills.KICK_SPEED)
    return _chip_up_field(me, ball)


# -- free kicks and penalties ---------------------------------------------------------------------------------


CHIP_REACH = 2.5
"""m: how far up the field a restart with neither a shot nor a pass is chipped (where it first lands)."""


def _free_kick(me: Me) -> Command:
    c = me.context
    ball = c.ball
    if ball is None:
        return Command(me.id)
    if c.shot_open:
        aim_y, _ = c.shot
        tx, ty, speed = c.geometry.half_length, aim_y, skills.KICK_SPEED
    elif c.receiver is not None:
        r = c.robot(c.receiver)
        tx, ty = skills.lead_point(ball, r.x, r.y, r.vx, r.vy)
        speed = skills.pass_speed(math.hypot(tx - ball.x, ty - ball.y))
    else:  # neither a shot nor a pass: over the robots keeping their distance
        return _chip_up_field(me, ball)
    return skills.get_ball(me, math.atan2(ty - ball.y, tx - ball.x), kick=KickKind.FLAT, kick_speed=speed)


def _chip_up_field(me: Me, ball: Ball) -> Command:
    """Chip the ball towards their goal, to land :data:`CHIP_REACH` ahead (less near their goal)."""
    gx, gy = me.context.geometry.their_goal
    to_goal = max(math.hypot(gx - ball.x, gy - ball.y), 1e-6)
    reach = max(1.0, min(CHIP_REACH, to_goal - 1.5))
    speed = skills.chip_speed(reach)
    return skills.get_ball(me, math.atan2(gy - ball.y, gx - ball.x), kick=KickKind.CHIP, kick_speed=speed)


def _penalty_kick(me: Me) -> Command:
    c = me.context
    ball = c.ball
    if ball is None:
        return Command(me.id)
    aim_y, _ = c.shot
    aim = math.atan2(aim_y - ball.y, c.geometry.half_length - ball.x)
    if c.game.phase is GamePhase.PREPARE_PENALTY:
        return skills.drive(
            me,
            ball.x - 0.3 * math.cos(aim),
            ball.y - 0.3 * math.sin(aim),
            aim,
            max_speed=1.5,
            avoid_ball=True,
        )
    return skills.get_ball(me, aim, kick=KickKind.FLAT, kick_speed=skills.KICK_SPEED)


def _penalty_spot(me: Me) -> tuple[float, float]:
    """1 m (and slack) behind the ball as the kick goes: lower x at our penalty, higher x at theirs."""
    c = me.context
    ball = c.ball
    bx, by = (0.0, 0.0) if ball is None else (ball.x, ball.y)
    behind = -1.0 if c.game.side is Side.US else 1.0
    x = bx + behind * (PENALTY_BEHIND_BALL_DISTANCE + 0.4)
    return x, by + (_rank(me) - 1) * 0.5 + 0.25


def _penalty_formation(me: Me) -> Command:
    return skills.drive(me, *_penalty_spot(me), _face_ball(me), avoid_ball=True)


# -- ball placement -------------------------------------------------------------------------------------------


def _place_ball(me: Me) -> Command:
    c = me.context
    ball, target = c.ball, c.game.ball_placement_target
    if ball is None or target is None:
        return Command(me.id)
    tx, ty = target
    robot = me.robot
    if (math.hypot(ball.x - tx, ball.y - ty) < 0.08 and ball.speed < 0.1) or _placed(me):
        # The ball rests at the target: let go and back off, held or not (ψ: nobody holds it).
        back = math.atan2(robot.y - ty, robot.x - tx)
        return skills.drive(
            me, tx + 0.6 * math.cos(back), ty + 0.6 * math.sin(back), robot.theta, max_speed=0.5, avoid=False
        )
    if c.our_holder != me.id:
        return skills.get_ball(me, math.atan2(ty - ball.y, tx - ball.x))
    offset = 0.09
    return skills.drive(
        me,
        tx - offset * math.cos(robot.theta),
        ty - offset * math.sin(robot.theta),
        robot.theta,
        max_speed=0.8,
        dribbler=1.0,
        avoid=False,
    )


def _placed(me: Me) -> bool:
    c = me.context
    ball, target = c.ball, c.game.ball_placement_target
    return (
        ball is not None
        and target is not None
        and math.hypot(ball.x - target[0], ball.y - target[1]) < 0.1
        and c.our_holder is None
    )


def actions() -> list[EA]:
    """The set-piece EAs; their order in a phase comes from the ordering file."""
    return [
        EA("halt", _halt, lambda me: True, lambda me: math.hypot(me.robot.vx, me.robot.vy) < 0.05, 0.99, 2.0),
        EA("keep_distance", _keep_distance, lambda me: True, _distance_kept, 0.95, 2.0),
        EA(
            "goalkeeper",
            _goalkeeper,
            _goalkeeper_admissible,
            lambda me: _near(me, _keeper_spot(me), 0.08),
            0.9,
            1.5,
        ),
        EA(
            "kickoff_formation",
            _kickoff_formation,
            lambda me: True,
            lambda me: _near(me, _kickoff_spot(me)),
            0.95,
            4.0,
        ),
        EA(
            "kickoff_kick",
            _kickoff_kick,
            lambda me: _taker(me, GamePhase.PREPARE_KICKOFF, GamePhase.KICKOFF),
            _ball_moving,
            0.9,
            5.0,
        ),
        EA("free_kick", _free_kick, lambda me: _taker(me, GamePhase.FREE_KICK), _ball_moving, 0.8, 4.0),
        EA(
            "penalty_kick",
            _penalty_kick,
            lambda me: _taker(me, GamePhase.PREPARE_PENALTY, GamePhase.PENALTY),
            _ball_moving,
            0.8,
            5.0,
        ),
        EA(
            "penalty_formation",
            _penalty_formation,
            lambda me: True,
            lambda me: _near(me, _penalty_spot(me)),
            0.95,
            4.0,
        ),
        EA("place_ball", _place_ball, lambda me: _taker(me, GamePhase.BALL_PLACEMENT), _placed, 0.7, 15.0),
    ]

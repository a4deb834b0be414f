"""The paper's nine soccer EAs (its Section 6), each ``(f, φ, ψ, p̂, Θ)`` over one robot's view :class:`Me`.

The p̂ and Θ are documented first guesses (docs/decisions.md, "The order-based team"); a later issue measures
them from logs. "Best placed", "holds the ball" and "open shot" come from the shared :class:`Context`, so every
robot of the team evaluates them alike.
"""

from __future__ import annotations

import math

from robostack.core.action import ElementaryAction
from robostack.model.command import Command
from robostack.soccer import skills
from robostack.soccer.context import Me

EA = ElementaryAction[Me, Command]

MANEUVER_AREA = (0.45, 0.0, 0.6)
"""(x as a fraction of the half length, y, radius m): where "maneuver" carries the ball, before their box."""


SUPPORT_SPOTS = (
    (1.5, 1.3),
    (1.5, -1.3),
    (-1.2, 0.0),
    (2.8, 0.4),
    (0.3, 2.2),
    (0.3, -2.2),
    (-2.5, 1.5),
    (-2.5, -1.5),
    (2.6, -2.0),
    (2.6, 2.4),
)
"""(m ahead of the ball, m across the field): the designated points of the field players, by rank (as many as
Division A has field players), where a pass can find them; the third trails the ball as a safety."""


def wander_spot(me: Me) -> tuple[float, float]:
    """The designated point of a field player: a spot by its rank among the field players (by id), placed
    relative to the ball (:data:`SUPPORT_SPOTS`), in the field, between the two defence areas."""
    return me.spot("wander", _wander_spot)


def _wander_spot(me: Me) -> tuple[float, float]:
    c = me.context
    geometry = c.geometry
    rank = c.field_rank.get(me.id, 0)
    ahead, across = SUPPORT_SPOTS[rank % len(SUPPORT_SPOTS)]
    bx = 0.0 if c.ball is None else c.ball.x
    reach = geometry.half_length - geometry.penalty_area_depth - 0.4
    side = geometry.half_width - 0.4
    return max(-reach, min(reach, bx + ahead)), max(-side, min(side, across))


def _face_ball(me: Me) -> float:
    ball = me.context.ball
    return me.robot.theta if ball is None else math.atan2(ball.y - me.robot.y, ball.x - me.robot.x)


def _free_ball(me: Me) -> bool:
    """The shared clauses of every acquire: ball in bounds, no teammate and no opponent has it, I'm best placed."""
    c = me.context
    return c.ball_in_field and c.our_holder is None and c.their_holder is None and c.best_placed == me.id


def _i_hold(me: Me) -> bool:
    return me.context.our_holder == me.id


def _maneuver_target(me: Me) -> tuple[float, float]:
    fx, y, _ = MANEUVER_AREA
    return fx * me.context.geometry.half_length, y


def _in_maneuver_area(me: Me) -> bool:
    ball = me.context.ball
    x, y = _maneuver_target(me)
    return ball is not None and math.hypot(ball.x - x, ball.y - y) < MANEUVER_AREA[2]


def _shot_aim(me: Me) -> float:
    ball = me.context.ball
    gx = me.context.geometry.half_length
    aim_y, _ = me.context.shot
    return 0.0 if ball is None else math.atan2(aim_y - ball.y, gx - ball.x)


def _ball_away_fast(me: Me, speed: float) -> bool:
    ball = me.context.ball
    return ball is not None and ball.speed > speed and me.robot.distance_to(ball.x, ball.y) > 0.15


# -- f --------------------------------------------------------------------------------------------------------


def _wander(me: Me) -> Command:
    x, y = wander_spot(me)
    return skills.drive(me, x, y, _face_ball(me))


def _acquire_to_maneuver(me: Me) -> Command:
    ball = me.context.ball
    tx, ty = _maneuver_target(me)
    aim = 0.0 if ball is None else math.atan2(ty - ball.y, tx - ball.x)
    return skills.get_ball(me, aim)


def _maneuver(me: Me) -> Command:
    tx, ty = _maneuver_target(me)
    robot = me.robot
    aim = math.atan2(ty - robot.y, tx - robot.x)
    if abs(math.remainder(aim - robot.theta, math.tau)) > 0.4:
        return Command(
            me.id, 0.1, 0.0, math.copysign(2.0, math.remainder(aim - robot.theta, math.tau)), dribbler=1.0
        )
    return skills.drive(me, tx, ty, aim, max_speed=1.5, dribbler=1.0)


def _receiver_point(me: Me) -> tuple[float, float]:
    c = me.context
    receiver = c.receiver
    if receiver is None or c.ball is None:
        return c.geometry.their_goal
    r = c.robot(receiver)
    return skills.lead_point(c.ball, r.x, r.y, r.vx, r.vy)


def _acquire_for_passing(me: Me) -> Command:
    # Approach along the same line as for shooting: the robot turns with the ball once it holds it, and one
    # approach line keeps it from wavering when the open shot and the open pass flicker from tick to tick.
    return skills.get_ball(me, _shot_aim(me))


def _pass(me: Me) -> Command:
    tx, ty = _receiver_point(me)
    return skills.aim_and_kick(me, tx, ty, skills.pass_speed(me.robot.distance_to(tx, ty)))


PRESS_DISTANCE = 0.45
"""m from the ball: the pressing defender stands this far in front of the ball on its line to our goal."""
COVER_OUT = 0.35
"""m: the covering defenders stand this far outside our defence area on the ball's line to our goal."""
MARK_GAP = 0.4
"""m: a marking defender stands this far from its opponent, towards the ball."""


def _defense_spot(me: Me) -> tuple[float, float]:
    return me.spot("defense", _defense_spot_of)


def _defense_spot_of(me: Me) -> tuple[float, float]:
    """On the line from the ball to our goal centre. The field player nearest the ball presses: it stands
    :data:`PRESS_DISTANCE` in front of the ball, where it shadows the whole goal from the ball; the others cover
    side by side just outside our defence area, and the rest mark (:attr:`Context.marked`). (Everyone computes the
    same roles from the same world.)"""
    c = me.context
    gx, gy = c.geometry.our_goal
    ball = c.ball
    if ball is None:
        return gx + 1.5, gy
    dx, dy = ball.x - gx, ball.y - gy
    length = max(math.hypot(dx, dy), 1e-6)
    ux, uy = dx / length, dy / length
    if me.id == c.presser:
        out = max(length - PRESS_DISTANCE, 0.0)
        return gx + ux * out, gy + uy * out
    marked = c.marked.get(me.id)
    if marked is not None:  # between the opponent and the ball, where a pass to it would go
        mx, my = ball.x - marked.x, ball.y - marked.y
        gap = max(math.hypot(mx, my), 1e-6)
        return marked.x + mx / gap * MARK_GAP, marked.y + my / gap * MARK_GAP
    # The covering defenders side by side across the line, by rank, so that they do not all seek one spot.
    defenders = [r.id for r in c.field_players if r.id != c.presser and r.id not in c.marked]
    rank = defenders.index(me.id) if me.id in defenders else 0
    spread = (rank - (len(defenders) - 1) / 2.0) * 0.3
    out = min(c.geometry.penalty_area_depth + COVER_OUT, length * 0.6)
    return gx + ux * out - uy * spread, gy + uy * out + ux * spread


TACKLE_REACH = 1.0
"""m: the pressing defender steps onto a loose ball this close to it (nobody holds it, slower than 2 m/s)."""


def _tackle(me: Me) -> bool:
    """The presser wins a loose ball back: near it, nobody holding it, not a fast pass or shot."""
    c = me.context
    ball = c.ball
    return (
        ball is not None
        and me.id == c.presser
        and c.their_holder is None
        and ball.speed < 2.0
        and me.robot.distance_to(ball.x, ball.y) < TACKLE_REACH
        and not c.geometry.in_penalty_area(ball.x, ball.y, ours=True)
    )


def _defense(me: Me) -> Command:
    if _tackle(me):
        ball = me.context.ball
        assert ball is not None
        # Straight at the ball from where I stand, dribbler on: whichever side, take it before they do.
        return skills.get_ball(me, math.atan2(ball.y - me.robot.y, ball.x - me.robot.x))
    x, y = _defense_spot(me)
    return skills.drive(me, x, y, _face_ball(me))


def _nearest_threat(me: Me) -> tuple[float, float] | None:
    """Position of the nearest robot threatening a collision with me (:attr:`Context.threats`)."""
    return me.context.threats[me.robot.id]


def _avoid_collision(me: Me) -> Command:
    threat = _nearest_threat(me)
    robot = me.robot
    if threat is None:
        return Command(me.id)
    away = math.atan2(robot.y - threat[1], robot.x - threat[0])
    holding = _i_hold(me)  # keep the ball on the dribbler while stepping away: slower, dribbler on
    return skills.drive(
        me,
        robot.x + math.cos(away) * 0.4,
        robot.y + math.sin(away) * 0.4,
        robot.theta,
        max_speed=1.0 if holding else 1.5,
        dribbler=1.0 if holding else 0.0,
        avoid=False,
    )


def _acquire_for_shooting(me: Me) -> Command:
    return skills.get_ball(me, _shot_aim(me))


def _shoot(me: Me) -> Command:
    aim_y, _ = me.context.shot
    return skills.aim_and_kick(me, me.context.geometry.half_length, aim_y, skills.KICK_SPEED)


def _ball_to_their_goal(me: Me) -> bool:
    """The ball rolls at 2 m/s or more towards their goal mouth (extrapolated to the goal line)."""
    ball, geometry = me.context.ball, me.context.geometry
    if ball is None or ball.vx < 1.0 or ball.speed < 2.0:
        return False
    y_at_goal = ball.y + ball.vy * (geometry.half_length - ball.x) / ball.vx
    return abs(y_at_goal) < geometry.goal_width / 2.0


def _defense_needed(me: Me) -> bool:
    """φ of defense: :attr:`Context.defense_needed` (the same for every robot of the tick)."""
    return me.context.defense_needed


def _on_defense_spot(me: Me) -> bool:
    x, y = _defense_spot(me)
    return me.robot.distance_to(x, y) < 0.15


def actions() -> list[EA]:
    """The nine EAs, in the paper's priority order (lowest first)."""

    def wander_done(me: Me) -> bool:
        x, y = wander_spot(me)
        return me.robot.distance_to(x, y) < 0.1

    return [
        EA("wander", _wander, lambda me: True, wander_done, 0.95, 3.0),
        EA("acquire_to_maneuver", _acquire_to_maneuver, _free_ball, _i_hold, 0.7, 4.0),
        EA("maneuver", _maneuver, _i_hold, _in_maneuver_area, 0.6, 4.0),
        EA(
            "acquire_for_passing",
            _acquire_for_passing,
            lambda me: _free_ball(me) and me.context.receiver is not None,
            _i_hold,
            0.7,
            4.0,
        ),
        EA(
            "pass",
            _pass,
            lambda me: _i_hold(me) and me.context.receiver is not None,
            lambda me: _ball_away_fast(me, 1.0),
            0.7,
            2.0,
        ),
        EA("defense", _defense, _defense_needed, _on_defense_spot, 0.8, 3.0),
        EA(
            "avoid_collision",
            _avoid_collision,
            lambda me: _nearest_threat(me) is not None,
            lambda me: _nearest_threat(me) is None,
            0.9,
            0.5,
        ),
        EA(
            "acquire_for_shooting",
            _acquire_for_shooting,
            lambda me: _free_ball(me) and me.context.shot_open,
            _i_hold,
            0.7,
            4.0,
        ),
        EA("shoot", _shoot, lambda me: _i_hold(me) and me.context.shot_open, _ball_to_their_goal, 0.6, 2.0),
    ]

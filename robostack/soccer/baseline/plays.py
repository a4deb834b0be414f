"""Plays: which one the game state calls for, and the roles each names, highest priority first.

The play follows the referee's phase and, while the ball is in play, who gets to the ball first: ATTACK when
we do (support receivers ahead, one defender), DEFEND when they do (defenders on the shot line and markers
first). Set pieces have their own plays. The keeper is not a role of the assignment: it is the referee's
goalkeeper id, and the play says only what it does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum

from robostack.model.command import Command
from robostack.model.game import GamePhase
from robostack.model.world import Robot, Side
from robostack.soccer.baseline.geometry import Point, intercept, shot_block_point
from robostack.soccer.baseline.roles import Role
from robostack.soccer.baseline.situation import Situation
from robostack.soccer.baseline.skills import (
    block_shot_line,
    face_ball,
    get_behind_ball,
    go_to,
    keep_goal,
    mark,
    place_ball,
    shoot,
)
from robostack.soccer.baseline.tactics import (
    ball_handler,
    dangerous_opponents,
    iter_support_spots,
    keeper,
    support,
)


class Play(Enum):
    HALT = "halt"
    STOP = "stop"
    ATTACK = "attack"
    DEFEND = "defend"
    KICKOFF_OURS = "kickoff_ours"
    KICKOFF_THEIRS = "kickoff_theirs"
    FREE_KICK_OURS = "free_kick_ours"
    FREE_KICK_THEIRS = "free_kick_theirs"
    PENALTY_OURS = "penalty_ours"
    PENALTY_THEIRS = "penalty_theirs"
    PLACEMENT_OURS = "placement_ours"


_SET_PIECES = {
    GamePhase.PREPARE_KICKOFF: (Play.KICKOFF_OURS, Play.KICKOFF_THEIRS),
    GamePhase.KICKOFF: (Play.KICKOFF_OURS, Play.KICKOFF_THEIRS),
    GamePhase.FREE_KICK: (Play.FREE_KICK_OURS, Play.FREE_KICK_THEIRS),
    GamePhase.PREPARE_PENALTY: (Play.PENALTY_OURS, Play.PENALTY_THEIRS),
    GamePhase.PENALTY: (Play.PENALTY_OURS, Play.PENALTY_THEIRS),
    GamePhase.BALL_PLACEMENT: (Play.PLACEMENT_OURS, Play.STOP),
}

ATTACK_MARGIN = 0.3
"""s: while the ball is in play, the play switches between ATTACK and DEFEND only when one team reaches the
ball this much sooner than the other (hysteresis on the play, as on the roles)."""


def select_play(s: Situation, previous: Play | None) -> Play:
    """The play for this tick; ``previous`` keeps ATTACK or DEFEND while the race for the ball is close."""
    phase = s.game.phase
    if phase is GamePhase.HALT:
        return Play.HALT
    if phase in _SET_PIECES:
        mine, other = _SET_PIECES[phase]
        return mine if s.game.side is Side.US else other
    if phase is not GamePhase.RUNNING or s.ball is None:
        return Play.STOP
    speed = s.config.limits.max_speed * 0.8
    ball = s.ball
    ours = min(
        (intercept(r, ball, speed)[1] for r in s.world.ours if r.id != s.game.our_goalkeeper), default=9.0
    )
    theirs = min((intercept(r, ball, speed)[1] for r in s.opponents), default=9.0)
    if previous in (Play.ATTACK, Play.DEFEND) and abs(ours - theirs) < ATTACK_MARGIN:
        return previous
    return Play.ATTACK if ours <= theirs else Play.DEFEND


def keeper_command(play: Play, s: Situation, robot: Robot) -> Command:
    """The keeper: keeps goal in every play; clears a resting ball from our defense area while play runs."""
    return (
        keeper(s, robot, may_play=play in (Play.ATTACK, Play.DEFEND))
        if play is not Play.HALT
        else keep_goal(s, robot)
    )


def roles_for(play: Play, s: Situation, field: Sequence[Robot]) -> list[Role]:
    """The play's roles, highest priority first: the first of its order, one per field robot.

    The support roles are made only for the places the field robots reach: a support's spot is the end of a
    search (:func:`iter_support_spots`, the baseline's costliest part), and most plays rank only one or two
    supports among the first ``len(field)`` roles."""
    count = len(field)
    ball = (s.ball.x, s.ball.y) if s.ball is not None else (0.0, 0.0)
    supports: list[Role | _SupportAt] = [_SupportAt(i) for i in range(max(1, count))]
    defenders = [_defender(s, 1, -0.12), _defender(s, 2, 0.12)]
    markers = [_marker(s, i + 1, opponent) for i, opponent in enumerate(dangerous_opponents(s, count))]
    handler = _ball_handler(s, field, ball)
    if play is Play.ATTACK:
        ordered = [handler, supports[0], defenders[0], *supports[1:2], defenders[1], *markers]
    elif play is Play.DEFEND:
        ordered = [handler, defenders[0], defenders[1], *markers[:1], *supports[:1], *markers[1:]]
    elif play in (Play.STOP, Play.HALT):
        ordered = [_waiter(s, ball), defenders[0], *supports[:1], defenders[1], *markers, *supports[1:]]
    elif play is Play.KICKOFF_OURS:
        kicker = _kickoff_kicker(s, field, ball)
        ordered = [kicker, *supports[:1], defenders[0], *supports[1:2], defenders[1], *markers]
    elif play in (Play.KICKOFF_THEIRS, Play.FREE_KICK_THEIRS):
        walls = [_wall(s, ball, i + 1, offset) for i, offset in enumerate((0.0, 0.2, -0.2))]
        ordered = [walls[0], defenders[0], *markers[:1], walls[1], defenders[1], *markers[1:], walls[2]]
    elif play is Play.FREE_KICK_OURS:
        taker = Role("kicker", ball, lambda robot: ball_handler(s, robot, field), exempt=True)
        ordered = [taker, supports[0], defenders[0], *supports[1:2], defenders[1], *markers]
    elif play is Play.PENALTY_OURS:
        taker = Role("kicker", ball, lambda robot: _penalty_kicker(s, robot), exempt=True)
        ordered = [taker, *_penalty_waiters(s, ball, -1.0, count)]
    elif play is Play.PENALTY_THEIRS:
        ordered = [*_penalty_waiters(s, ball, 1.0, count)]
    else:  # PLACEMENT_OURS
        target = s.game.ball_placement_target or ball
        placer = Role("placer", ball, lambda robot: place_ball(s, robot, target), exempt=True)
        ordered = [placer, supports[0], defenders[0], *supports[1:2], defenders[1], *markers]
    ordered += supports[len(ordered) :]  # enough roles for everyone: spare supports last
    spots = _Spots(s)
    return [
        _support(s, role.index + 1, spots[role.index]) if isinstance(role, _SupportAt) else role
        for role in ordered[:count]
    ]


@dataclass(frozen=True)
class _SupportAt:
    """The place of the ``index``-th support role in a play's order, its spot not searched for yet."""

    index: int


class _Spots:
    """The support spots of one tick, searched as far as asked (spot ``i`` needs the ``i`` before it)."""

    def __init__(self, s: Situation) -> None:
        self._search = iter_support_spots(s)
        self._found: list[Point] = []

    def __getitem__(self, index: int) -> Point:
        while len(self._found) <= index:
            self._found.append(next(self._search))
        return self._found[index]


def _ball_handler(s: Situation, field: Sequence[Robot], ball: Point) -> Role:
    speed = s.config.limits.max_speed * 0.8

    def cost(robot: Robot) -> float:
        return intercept(robot, s.ball, speed)[1] if s.ball is not None else 0.0

    return Role("attacker", ball, lambda robot: ball_handler(s, robot, field), cost=cost)


def _support(s: Situation, number: int, spot: Point) -> Role:
    return Role(f"support_{number}", spot, lambda robot: support(s, robot, spot))


def _defender(s: Situation, number: int, offset: float) -> Role:
    ball = (s.ball.x, s.ball.y) if s.ball is not None else (0.0, 0.0)
    return Role(
        f"defender_{number}",
        shot_block_point(ball, s.geometry),
        lambda robot: block_shot_line(s, robot, offset),
    )


def _marker(s: Situation, number: int, opponent: Robot) -> Role:
    return Role(f"marker_{number}", (opponent.x, opponent.y), lambda robot: mark(s, robot, opponent))


def _waiter(s: Situation, ball: Point) -> Role:
    """At a stoppage: the robot that will play the ball waits on its line to our goal, clear of it."""
    gx, gy = s.geometry.our_goal
    angle = math.atan2(gy - ball[1], gx - ball[0])
    spot = (ball[0] + math.cos(angle) * s.keep_off, ball[1] + math.sin(angle) * s.keep_off)
    return Role("attacker", spot, lambda robot: go_to(s, robot, spot, face_ball(s, robot)))


def _wall(s: Situation, ball: Point, number: int, offset: float) -> Role:
    """Their set piece: a wall on the ball's line to our goal, just outside the distance kept."""
    gx, gy = s.geometry.our_goal
    angle = math.atan2(gy - ball[1], gx - ball[0])
    reach = s.keep_off + 0.05
    spot = (
        ball[0] + math.cos(angle) * reach - math.sin(angle) * offset,
        ball[1] + math.sin(angle) * reach + math.cos(angle) * offset,
    )
    return Role(f"wall_{number}", spot, lambda robot: go_to(s, robot, spot, face_ball(s, robot)))


def _kickoff_kicker(s: Situation, field: Sequence[Robot], ball: Point) -> Role:
    """Our kickoff: behind the ball while preparing (not touching it: a foul), then the ball handler."""
    if s.game.phase is GamePhase.KICKOFF:
        return Role("kicker", ball, lambda robot: ball_handler(s, robot, field), exempt=True)
    spot = (ball[0] - 0.3, ball[1])
    return Role("kicker", spot, lambda robot: get_behind_ball(s, robot, 0.0, 0.3), exempt=True)


def _penalty_kicker(s: Situation, robot: Robot) -> Command:
    if s.game.phase is GamePhase.PENALTY:
        return shoot(s, robot)
    return get_behind_ball(s, robot, 0.0, 0.3)


def _penalty_waiters(s: Situation, ball: Point, side: float, count: int) -> list[Role]:
    """At a penalty everyone but kicker and keeper stands 1 m behind the ball (``side`` −1: towards our goal,
    at our penalty; +1 at theirs), spread across the field."""
    x = ball[0] + side * 1.4
    spots = [(x, (i - (count - 1) / 2.0) * 0.6) for i in range(count)]
    return [_stand(s, f"waiter_{i + 1}", spot) for i, spot in enumerate(spots)]


def _stand(s: Situation, name: str, spot: Point) -> Role:
    return Role(name, spot, lambda robot: go_to(s, robot, spot, face_ball(s, robot)))

"""The shared per-tick context: what every precondition and control law of one tick reads, computed once.

A team's robots agree without talking only if each derives the same facts from the same world, so everything
here is a deterministic function of the ``WorldState`` and the ``GameState``: who holds the ball, which field
robot of ours is *best placed* to get it (the paper's precondition of "acquire ball for shooting"; ties broken by
id), how open the goal is from the ball, which teammates an open pass reaches. Distances are numpy arrays.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from operator import attrgetter

import numpy as np
import numpy.typing as npt

from robostack.model.game import GameState
from robostack.model.rules import ROBOT_RADIUS
from robostack.model.world import Ball, FieldGeometry, Robot, WorldState

HOLD_DISTANCE = 0.13
"""m: the ball's centre this close to a robot's centre, in front of it, counts as held (0.09 robot + 0.02 ball
+ slack for tracking)."""
HOLD_ANGLE = 0.6
"""rad: ... and within this angle of the robot's heading (the dribbler is at the front)."""
MIN_SHOT_WIDTH = 0.12
"""m: an open part of the goal narrower than this does not count as an open shot (about three balls)."""
SHOT_RANGE = 0.8
"""Fraction of the half length: a shot from farther from their goal than this does not count as open (beyond
the paper, whose field was small: from our own half a long shot only gives the ball away)."""
COLLISION_DISTANCE = 0.3
"""m between centres: a robot closer than this, closing in, is a collision to avoid."""
TOUCHING = 0.22
"""m between centres: a robot this close is a collision to avoid even at rest (bodies 0.18 m across)."""
CLOSING_SPEED = 0.3
"""m/s: closing in faster than this within :data:`COLLISION_DISTANCE` is a threat."""
COVERS = 2
"""In defence, at most this many field robots besides the presser cover our goal; the rest mark opponents."""
BEHIND_PENALTY = 0.5
"""s: added to a robot's time-to-ball when it stands in front of the ball (it must go round it)."""


def holds(robot: Robot, ball: Ball) -> bool:
    """Whether ``robot`` has the ball at its dribbler."""
    dx, dy = ball.x - robot.x, ball.y - robot.y
    if math.hypot(dx, dy) > HOLD_DISTANCE:
        return False
    return abs(math.remainder(math.atan2(dy, dx) - robot.theta, math.tau)) < HOLD_ANGLE


def segments_clear(
    start: tuple[float, float],
    ends: Sequence[tuple[float, float]],
    points: npt.NDArray[np.float64],
    radius: float,
) -> list[bool]:
    """For each end: no point of ``points`` (n × 2) lies within ``radius`` of the segment start → end."""
    if len(points) == 0 or not ends:
        return [True] * len(ends)
    a = np.array(start)
    rel = points - a
    d = np.array(ends, dtype=np.float64).reshape(-1, 2) - a  # segments × 2
    # The dot products segment by segment: numpy's matrix products go to BLAS, whose rounding differs with the
    # shape (a matrix product for all segments is not bit for bit these); everything else is elementwise.
    length2 = np.array([float(row @ row) for row in d])
    along = np.empty((len(d), len(points)))  # segments × points
    for row, out in zip(d, along, strict=True):
        np.matmul(rel, row, out=out)
    long_enough = (length2 >= 1e-12)[:, None]  # shorter: the distance to the start
    s = np.divide(along, length2[:, None], out=np.zeros_like(along), where=long_enough)
    s = np.minimum(np.maximum(s, 0.0), 1.0)
    gap = points - (a + s[:, :, None] * d[:, None, :])  # segments × points × 2
    clear: list[bool] = (np.hypot(gap[..., 0], gap[..., 1]) > radius).all(axis=1).tolist()
    return clear


def open_goal(
    origin: tuple[float, float], blockers: npt.NDArray[np.float64], geometry: FieldGeometry
) -> tuple[float, float]:
    """The widest part of their goal mouth that no blocker shadows from ``origin``: (aim y, open width in m).

    The goal line is sampled every 2 cm; a sample is blocked when a robot stands within a robot radius plus a
    ball radius of the line from ``origin`` to it.
    """
    half = geometry.goal_width / 2.0 - geometry.ball_radius
    samples = np.linspace(-half, half, max(3, int(2 * half / 0.02) + 1))
    goal_x = geometry.half_length
    ox, oy = origin
    open_mask = np.ones(len(samples), dtype=np.bool_)
    if len(blockers):
        ends = np.stack([np.full(len(samples), goal_x), samples], axis=1)
        d = ends - np.array(origin)  # samples × 2
        rel = blockers - np.array(origin)  # blockers × 2
        length2 = np.sum(d * d, axis=1)
        s = np.clip((rel @ d.T) / length2, 0.0, 1.0)  # blockers × samples
        px = ox + s * d[:, 0] - blockers[:, :1]
        py = oy + s * d[:, 1] - blockers[:, 1:]
        blocked = np.any(np.hypot(px, py) < ROBOT_RADIUS + geometry.ball_radius, axis=0)
        open_mask = ~blocked
    best_width, best_y, start = 0.0, 0.0, None
    step = float(samples[1] - samples[0])
    for index, is_open in enumerate([*open_mask.tolist(), False]):
        if is_open and start is None:
            start = index
        elif not is_open and start is not None:
            width = (index - start) * step
            if width > best_width:
                best_width, best_y = width, float(samples[start] + samples[index - 1]) / 2.0
            start = None
    return best_y, best_width


@dataclass(frozen=True)
class Context:
    """One tick's world and game, and the facts derived from them that several EAs read.

    Attributes:
        world, game: as the pipeline gave them (our frame).
        scored: we scored since the previous tick (the mission φ* holds).
    """

    world: WorldState
    game: GameState
    scored: bool = False

    @property
    def geometry(self) -> FieldGeometry:
        return self.world.geometry

    @cached_property
    def ball(self) -> Ball | None:
        return self.world.ball  # cached: read some sixty times a tick

    @cached_property
    def ours(self) -> tuple[Robot, ...]:
        return tuple(sorted(self.world.ours, key=attrgetter("id")))

    @cached_property
    def keeper_id(self) -> int | None:
        ids = [robot.id for robot in self.ours]
        if self.game.our_goalkeeper in ids:
            return self.game.our_goalkeeper
        return ids[0] if len(ids) > 1 else None

    @cached_property
    def field_players(self) -> tuple[Robot, ...]:
        return tuple(robot for robot in self.ours if robot.id != self.keeper_id)

    @cached_property
    def field_rank(self) -> dict[int, int]:
        """Each field player's rank among the field players, by id (0 first): the designated spots go by it."""
        return {robot.id: rank for rank, robot in enumerate(self.field_players)}

    @cached_property
    def robot_points(self) -> npt.NDArray[np.float64]:
        """Every robot's (x, y), n × 2: theirs first, then ours by id (one array; the next two are its parts)."""
        robots = (*self.world.theirs, *self.ours)
        return np.array([(r.x, r.y) for r in robots], dtype=np.float64).reshape(-1, 2)

    @cached_property
    def their_points(self) -> npt.NDArray[np.float64]:
        return self.robot_points[: len(self.world.theirs)]

    @cached_property
    def our_points(self) -> npt.NDArray[np.float64]:
        return self.robot_points[len(self.world.theirs) :]

    @cached_property
    def robot_positions(self) -> tuple[tuple[float, float, int | None], ...]:
        """Every robot on the field as (x, y, id if ours else ``None``): theirs first, then ours by id (the
        obstacles a path avoids, in the order ties between them are broken)."""
        return (
            *((r.x, r.y, None) for r in self.world.theirs),
            *((r.x, r.y, r.id) for r in self.ours),
        )

    @cached_property
    def threats(self) -> dict[int, tuple[float, float] | None]:
        """For each robot of ours, where the nearest other robot is that threatens a collision: closer than
        :data:`TOUCHING`, or closer than :data:`COLLISION_DISTANCE` and closing in faster than
        :data:`CLOSING_SPEED` (``None``: nobody). The distances of all pairs at once, with numpy; the closing
        speed then only for the few pairs within :data:`COLLISION_DISTANCE`, nearest first per robot of ours
        with ties to the first of theirs, then ours by id, as a loop over them would."""
        ours = self.ours
        others = (*self.world.theirs, *ours)
        found: dict[int, tuple[float, float] | None] = dict.fromkeys((robot.id for robot in ours), None)
        if not ours or len(others) < 2:
            return found
        points, mine = self.robot_points, self.our_points
        dx = points[None, :, 0] - mine[:, None, 0]
        dy = points[None, :, 1] - mine[:, None, 1]
        gap = np.hypot(dx, dy)
        rows, columns = np.nonzero(gap < COLLISION_DISTANCE)  # row by row, each row's columns in order
        offset = len(self.world.theirs)
        nearest: dict[int, float] = {}
        pairs = zip(rows.tolist(), columns.tolist(), gap[rows, columns].tolist(), strict=True)
        for i, j, distance in pairs:
            if j == offset + i:
                continue  # nobody threatens itself
            robot, other = ours[i], others[j]
            if distance >= TOUCHING:  # not touching: a threat only while closing in fast
                x_gap, y_gap = other.x - robot.x, other.y - robot.y  # as dx and dy hold them
                approach = (robot.vx - other.vx) * x_gap + (robot.vy - other.vy) * y_gap
                if not approach / max(distance, 1e-6) > CLOSING_SPEED:
                    continue
            if i not in nearest or distance < nearest[i]:
                nearest[i] = distance
                found[robot.id] = (other.x, other.y)
        return found

    @cached_property
    def ball_in_field(self) -> bool:
        ball = self.ball
        return ball is not None and self.geometry.in_field(ball.x, ball.y)

    @cached_property
    def our_holder(self) -> int | None:
        """Id of our robot holding the ball (the nearest, if two claim it)."""
        return self._holder(self.ours)

    @cached_property
    def their_holder(self) -> int | None:
        return self._holder(self.world.theirs)

    def _holder(self, robots: tuple[Robot, ...]) -> int | None:
        ball = self.ball
        if ball is None:
            return None
        close = [r for r in robots if holds(r, ball)]
        if not close:
            return None
        return min(close, key=lambda r: (r.distance_to(ball.x, ball.y), r.id)).id

    def time_to_ball(self, robot: Robot) -> float:
        """A rough time (s) for ``robot`` to reach a spot behind the ball: distance at 2 m/s, plus a penalty
        when it stands between the ball and their goal."""
        ball = self.ball
        if ball is None:
            return math.inf
        cos_aim, sin_aim = self._ball_to_their_goal
        along = (robot.x - ball.x) * cos_aim + (robot.y - ball.y) * sin_aim
        return robot.distance_to(ball.x, ball.y) / 2.0 + (BEHIND_PENALTY if along > 0.0 else 0.0)

    @cached_property
    def _ball_to_their_goal(self) -> tuple[float, float]:
        """(cos, sin) of the direction from the ball to their goal centre (the ball is not ``None``)."""
        ball = self.ball
        if ball is None:
            return 1.0, 0.0  # no direction; time_to_ball does not ask then
        gx, gy = self.geometry.their_goal
        aim = math.atan2(gy - ball.y, gx - ball.x)
        return math.cos(aim), math.sin(aim)

    @cached_property
    def best_placed(self) -> int | None:
        """The field robot of ours best placed to get the ball: least :meth:`time_to_ball`, ties to the lower
        id. Every robot computes this from the same world, so exactly one robot believes it is the one."""
        if self.ball is None or not self.field_players:
            return None
        return min((round(self.time_to_ball(r), 6), r.id) for r in self.field_players)[1]

    @cached_property
    def presser(self) -> int | None:
        """The field robot of ours nearest the ball (ties to the lower id): the one that presses in defence."""
        ball = self.ball
        if ball is None or not self.field_players:
            return None
        return min((round(r.distance_to(ball.x, ball.y), 6), r.id) for r in self.field_players)[1]

    @cached_property
    def defense_needed(self) -> bool:
        """φ of defense: an opponent has the ball, or is nearer to it than any of us with the ball in our half.
        (The robot best placed to get it acquires it instead when its shot is open: those EAs rank higher.)"""
        ball = self.ball
        if ball is None or not self.ball_in_field:
            return False
        if self.their_holder is not None:
            return True
        if ball.x > 0.0 or len(self.their_points) == 0:
            return False
        theirs = float(np.min(np.hypot(*(self.their_points - (ball.x, ball.y)).T)))
        ours = min((r.distance_to(ball.x, ball.y) for r in self.field_players), default=math.inf)
        return theirs < ours

    @cached_property
    def marked(self) -> dict[int, Robot]:
        """In defence, which opponent each field robot of ours marks: the opponents most dangerous first (nearest
        our goal; not their goalkeeper nor the one nearest the ball, which the presser takes), each taken by the
        nearest of ours still free, leaving the presser and :data:`COVERS` robots to cover the goal. Greedy and
        deterministic (ties to the lower id), so every robot derives the same marking."""
        ball = self.ball
        free = [r for r in self.field_players if r.id != self.presser]
        markers = len(free) - min(COVERS, len(free))
        if ball is None or markers <= 0:
            return {}
        opponents = [r for r in self.world.theirs if r.id != self.game.their_goalkeeper]
        if opponents:
            on_ball = min(opponents, key=lambda r: (r.distance_to(ball.x, ball.y), r.id))
            opponents = [r for r in opponents if r is not on_ball]
        gx, gy = self.geometry.our_goal
        marking: dict[int, Robot] = {}
        for opponent in sorted(opponents, key=lambda r: (r.distance_to(gx, gy), r.id))[:markers]:
            mine = min(free, key=lambda r: (round(r.distance_to(opponent.x, opponent.y), 6), r.id))
            marking[mine.id] = opponent
            free.remove(mine)
        return marking

    @cached_property
    def shot(self) -> tuple[float, float]:
        """(aim y, open width) of the widest open part of their goal seen from the ball; width 0 without a ball.

        Blockers are every robot but the one holding the ball or best placed to (it stands behind the ball)."""
        ball = self.ball
        if ball is None:
            return (0.0, 0.0)
        shooter = self.our_holder if self.our_holder is not None else self.best_placed
        ours = np.array([(r.x, r.y) for r in self.ours if r.id != shooter], dtype=np.float64).reshape(-1, 2)
        return open_goal((ball.x, ball.y), np.vstack([ours, self.their_points]), self.geometry)

    @property
    def shot_open(self) -> bool:
        """Nobody blocks the shot from the ball (the paper's last clause of φ for acquire ball for shooting),
        and the ball is within shooting range."""
        ball = self.ball
        if ball is None:
            return False
        gx, gy = self.geometry.their_goal
        in_range = math.hypot(gx - ball.x, gy - ball.y) <= SHOT_RANGE * self.geometry.half_length
        return in_range and self.shot[1] >= MIN_SHOT_WIDTH

    @cached_property
    def receiver(self) -> int | None:
        """The teammate an open pass from the ball reaches that is farthest up the field; ``None`` if none."""
        ball = self.ball
        if ball is None:
            return None
        passer = self.our_holder if self.our_holder is not None else self.best_placed
        near = [
            r
            for r in self.field_players
            if r.id != passer and r.distance_to(ball.x, ball.y) > 1.0 and r.x > ball.x - 0.5
        ]
        clear = segments_clear(
            (ball.x, ball.y), [(r.x, r.y) for r in near], self.their_points, ROBOT_RADIUS + 0.1
        )
        candidates = [r for r, is_clear in zip(near, clear, strict=True) if is_clear]
        return max(candidates, key=lambda r: (r.x, -r.id)).id if candidates else None

    def robot(self, robot_id: int) -> Robot:
        for robot in self.ours:
            if robot.id == robot_id:
                return robot
        raise KeyError(robot_id)


@dataclass(frozen=True)
class Me:
    """The state an EA sees: the shared context and which robot "me" is (the paper's per-player view)."""

    context: Context
    robot: Robot
    id: int = field(init=False, repr=False, compare=False)
    """The robot's id, kept as a field: every φ, ψ and f of a tick reads it, many times over."""
    spots: dict[str, tuple[float, float]] = field(default_factory=dict, init=False, repr=False, compare=False)
    """This tick's designated points of this robot by EA (its wander spot, ...), which φ, ψ and f of one tick
    share: computed once by :meth:`spot`."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "id", self.robot.id)

    def spot(self, name: str, compute: Callable[[Me], tuple[float, float]]) -> tuple[float, float]:
        """``compute(self)``, once per tick and name."""
        known = self.spots.get(name)
        if known is None:
            known = self.spots[name] = compute(self)
        return known

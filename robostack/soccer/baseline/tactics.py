"""Tactics: the choices a role makes between skills — the ball handler's shoot, pass or clear; where a
supporting receiver stands; whom a marker takes; when the keeper leaves its line to clear the ball.
"""

from __future__ import annotations

import collections
import heapq
import itertools
import math
from collections.abc import Iterator, Sequence

from robostack.model.command import Command, KickKind
from robostack.model.world import FieldGeometry, Robot
from robostack.soccer.baseline.geometry import (
    Point,
    goal_mouth,
    lane_clear,
    lanes_clear,
    outside_defense_areas,
)
from robostack.soccer.baseline.situation import Situation
from robostack.soccer.baseline.skills import (
    face_ball,
    go_to,
    holds_ball,
    keep_goal,
    kick_at,
    pass_coming,
    pass_to,
    receive,
    shot,
)

LOOSE_BALL_SPEED = 1.0  # m/s: slower than this the ball handler plays it, faster it meets it first
RECEIVER_HYSTERESIS = (
    0.1  # rad of goal view: last tick's receiver keeps the pass unless another is this much better
)


def ball_handler(s: Situation, robot: Robot, teammates: Sequence[Robot]) -> Command:
    """The attacker with the ball: meet a rolling ball; then shoot when the goal is open enough and in range,
    else pass to the best-placed open teammate, else play the ball ahead to the front of their defense area and
    follow it; from there, shoot at whatever is open."""
    ball = s.ball
    if ball is None:
        return go_to(s, robot, (0.0, 0.0), robot.theta)
    if ball.speed > LOOSE_BALL_SPEED and not holds_ball(robot, ball):  # a held ball's speed is the robot's
        return receive(s, robot)
    config = s.config
    target, angle = shot(s, (ball.x, ball.y), aiming=True)
    s.intent.shot_y = target[1]
    distance = math.hypot(target[0] - ball.x, target[1] - ball.y)
    if angle >= config.min_shot_angle and distance <= config.shot_range:
        s.intent.receiver = None
        return kick_at(s, robot, target, config.shot_speed)
    receiver = best_receiver(s, robot, teammates)
    s.intent.receiver = receiver.id if receiver is not None else None
    if receiver is not None:
        return pass_to(s, robot, receiver)
    ahead = _advance_target(s, (ball.x, ball.y))
    if ahead is not None:
        return kick_at(s, robot, ahead, config.advance_speed)
    return kick_at(s, robot, target, config.shot_speed)  # close in: at whatever is open, or a rebound


def _advance_target(s: Situation, ball: Point) -> Point | None:
    """Where to play the ball ahead when there is neither shot nor pass: the front of their defense area if the
    way there is open for the next metre and a half, else the first open direction 45° or 90° off it (an
    opponent standing on the ball's line would only send it back); ``None`` once the ball is there."""
    geometry = s.geometry
    front = (geometry.half_length - geometry.penalty_area_depth - 0.6, 0.3 * ball[1])
    distance = math.hypot(front[0] - ball[0], front[1] - ball[1])
    if distance < 1.0:
        return None
    heading = math.atan2(front[1] - ball[1], front[0] - ball[0])
    for turn in (0.0, 0.8, -0.8, 1.5, -1.5):
        reach = min(distance, 1.5) if turn == 0.0 else 1.0
        point = (ball[0] + reach * math.cos(heading + turn), ball[1] + reach * math.sin(heading + turn))
        if geometry.in_field(*point, margin=-0.3) and lane_clear(ball, point, s.opponents, clearance=0.2):
            return front if turn == 0.0 else point
    return front


def best_receiver(s: Situation, passer: Robot, teammates: Sequence[Robot]) -> Robot | None:
    """The teammate to pass to: an open lane from the ball, at least 1 m away, and the best shot from where it
    stands (the widest open goal, nearer their goal breaking ties); ``None`` if nobody is better placed."""
    ball = s.ball
    if ball is None:
        return None
    _, own_angle = shot(s, (ball.x, ball.y))
    best: tuple[float, Robot] | None = None
    for mate in teammates:
        if mate is passer or mate.distance_to(ball.x, ball.y) < 1.0:
            continue
        if not lane_clear((ball.x, ball.y), (mate.x, mate.y), s.opponents, clearance=0.2):
            continue
        _, angle = shot(s, (mate.x, mate.y))
        value = angle - 0.02 * math.hypot(s.geometry.half_length - mate.x, mate.y)
        if mate.id == s.intent.receiver:
            value += RECEIVER_HYSTERESIS
        if angle > max(own_angle, s.config.min_shot_angle) and (best is None or value > best[0]):
            best = (value, mate)
    return best[1] if best is not None else None


def support_spots(s: Situation, count: int) -> list[Point]:
    """``count`` spots for receivers: the first ``count`` of :func:`iter_support_spots`."""
    return list(itertools.islice(iter_support_spots(s), count))


def iter_support_spots(s: Situation) -> Iterator[Point]:
    """Spots for receivers, best first, as many as asked: in front of the ball, open to it, with a view of
    their goal, and apart from each other (a coarse grid scored by open lane, goal view and room from the
    opponents); once the grid has no spot left, fallback spots behind the ball, alternating sides.

    The spots are taken best score first, each more than 1.5 m from those taken before; each is found only
    when the next is asked for, so a play that uses two spots does not search for ten (the first ``n`` are
    the same however many are asked after them). Most of a score's cost is the goal view (``shot``: 25 lanes
    from the spot), so it is computed only for a spot that may be the next one taken: the spots are looked at
    in the order of a bound of their score (their lane and room, and the whole goal mouth in view,
    :func:`goal_mouth`), and the best scored one is taken once no spot left unscored can reach its score (ties
    go to the grid's order, as in a sort by score); a spot within 1.5 m of one taken is never scored. The same
    spots as scoring all 25 and sorting them, to the last bit."""
    ball = (s.ball.x, s.ball.y) if s.ball is not None else (0.0, 0.0)
    candidates = _support_grid(s.geometry, ball)
    queue, bounds = _first_scores(s, ball, candidates)
    heapq.heapify(queue)
    bounds.sort(key=lambda item: -item[0])
    unscored = collections.deque(bounds)
    chosen: list[Point] = []
    while queue or unscored:
        if unscored and (not queue or unscored[0][0] >= -queue[0][0]):
            _, index, room, lane = unscored.popleft()
            point = candidates[index]
            if all(math.hypot(point[0] - c[0], point[1] - c[1]) > 1.5 for c in chosen):
                heapq.heappush(queue, (-_spot_value(s, point, room, lane), index))
            continue  # a spot within 1.5 m of one taken is never taken: no need to score it
        _, index = heapq.heappop(queue)
        point = candidates[index]
        if all(math.hypot(point[0] - c[0], point[1] - c[1]) > 1.5 for c in chosen):
            chosen.append(point)
            yield point
    while True:
        spot = (min(-0.5, ball[0] - 1.0), (-1.0) ** len(chosen) * s.geometry.half_width * 0.5)
        chosen.append(spot)
        yield spot


def _support_grid(geometry: FieldGeometry, ball: Point) -> list[Point]:
    """The 5 × 5 grid of candidate spots ahead of the ball, out of the defense areas."""
    hx, hy = geometry.half_length, geometry.half_width
    low_x = max(-hx * 0.5, ball[0] - 1.0)
    high_x = hx - geometry.penalty_area_depth - 0.4
    low_x = min(low_x, high_x - 0.5)
    # outside_defense_areas' own test, so that it is called only for the grid points it moves
    inner = hx - geometry.penalty_area_depth - 0.15
    beside = geometry.penalty_area_width / 2.0 + 0.15
    candidates = []
    for i in range(5):
        x = low_x + (high_x - low_x) * i / 4
        for j in range(5):
            y = -hy * 0.8 + hy * 1.6 * j / 4
            inside = abs(x) > inner and abs(y) < beside
            candidates.append(outside_defense_areas((x, y), geometry) if inside else (x, y))
    return candidates


def _first_scores(
    s: Situation, ball: Point, candidates: list[Point]
) -> tuple[list[tuple[float, int]], list[tuple[float, int, float, float]]]:
    """The scores of the spots out of passing range, as (-score, index); for the others (bound, index, room,
    lane): a bound of the score, the distance to the nearest opponent and 1 for an open lane from the ball."""
    geometry = s.geometry
    queue: list[tuple[float, int]] = []  # (-score, index) of the scored spots: the sort's order
    near: list[int] = []  # the spots within passing range: their score needs the goal view
    for index, point in enumerate(candidates):
        distance = math.hypot(point[0] - ball[0], point[1] - ball[1])
        if distance < 1.2 or distance > 4.0:  # no pass there: the score is the distance's alone
            queue.append((-(-10.0 + (-abs(distance - 2.5))), index))
        else:
            near.append(index)
    lanes = lanes_clear(ball, [candidates[index] for index in near], s.opponents, clearance=0.25)
    opponents = [(r.x, r.y) for r in s.opponents]
    goal_x, mouth_low, mouth_high = goal_mouth(geometry)
    bounds: list[tuple[float, int, float, float]] = []  # (bound, index, room, lane) of the others
    for index, clear in zip(near, lanes, strict=True):
        px, py = candidates[index]
        room = 2.0  # min(..., default=2.0): the first of the nearest
        for number, (ox, oy) in enumerate(opponents):
            gap = math.hypot(ox - px, oy - py)
            if number == 0 or gap < room:
                room = gap
        lane = 1.0 if clear else 0.0
        view = (  # goal_mouth: the widest view there is, plus 1e-9 rad for rounding
            math.atan2(mouth_high - py, goal_x - px) - math.atan2(mouth_low - py, goal_x - px) + 1e-9
            if px < goal_x
            else math.inf
        )
        bound = lane + 5.0 * view + 0.3 * (1.5 if room > 1.5 else room)
        bounds.append((bound + 0.1 * px / geometry.half_length, index, room, lane))
    return queue, bounds


def _spot_value(s: Situation, point: Point, room: float, lane: float) -> float:
    """The score of a spot within passing range: ``lane`` 1 when the lane from the ball is open, ``room`` the
    distance to the nearest opponent."""
    _, angle = shot(s, point)
    return lane + 5.0 * angle + 0.3 * min(room, 1.5) + 0.1 * point[0] / s.geometry.half_length


def support(s: Situation, robot: Robot, spot: Point) -> Command:
    """A receiver: at its spot facing the ball, or meeting the ball when a pass comes its way."""
    if pass_coming(s, robot):
        return receive(s, robot)
    return go_to(s, robot, spot, face_ball(s, robot))


def dangerous_opponents(s: Situation, count: int) -> list[Robot]:
    """Opponents to mark: the ones nearest our goal, leaving out the one nearest the ball (the defenders and the
    ball handler take it) and their keeper."""
    ball = s.ball
    candidates = [r for r in s.opponents if r.id != s.game.their_goalkeeper]
    if ball is not None and candidates:
        on_ball = min(candidates, key=lambda r: r.distance_to(ball.x, ball.y))
        candidates = [r for r in candidates if r is not on_ball]
    gx, gy = s.geometry.our_goal
    return sorted(candidates, key=lambda r: (r.distance_to(gx, gy), r.id))[:count]


def keeper(s: Situation, robot: Robot, may_play: bool) -> Command:
    """Keep goal; when the ball rests in our defense area and the game lets us play, clear it upfield."""
    ball = s.ball
    geometry = s.geometry
    if (
        may_play
        and ball is not None
        and ball.speed < 0.5
        and geometry.in_penalty_area(ball.x, ball.y, ours=True, margin=-0.05)
    ):
        aim = (geometry.half_length, math.copysign(geometry.half_width * 0.6, ball.y if ball.y else 1.0))
        return kick_at(s, robot, aim, s.config.pass_speed_max, kind=KickKind.CHIP, keeper=True)
    return keep_goal(s, robot)

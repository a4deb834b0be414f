"""Field geometry the baseline's plays and skills reason with: open parts of a goal, clear lanes, where a rolling
ball will be and where a robot can meet it, points kept out of the defense areas.

Pure functions of model types in our frame (metres, seconds, we attack +x), so each is tested on its own.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Iterable

from robostack.model.rules import ROBOT_RADIUS
from robostack.model.world import Ball, FieldGeometry, Robot

Point = tuple[float, float]

ROLLING_DECELERATION = 0.5
"""m/s²: the deceleration a prediction assumes for a loose ball (between the SSL model's rolling 0.26 and its
sliding 3.0; a pass or shot slides only its first few tenths of a second)."""

_NEAR = ROBOT_RADIUS * 1.5
"""m: a robot this near a lane's source or end stands on it (the kicker, the receiver) and blocks nothing."""


def segment_distance(p: Point, a: Point, b: Point) -> float:
    """Distance from ``p`` to the segment ``a``–``b``."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0.0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / length2))
    return math.hypot(p[0] - (ax + t * dx), p[1] - (ay + t * dy))


def lane_clear(
    a: Point, b: Point, obstacles: Iterable[Robot], clearance: float = ROBOT_RADIUS + 0.05
) -> bool:
    """No robot within ``clearance`` of the segment a–b (its ends excluded by a robot radius: the kicker and
    the receiver stand on them).

    A robot farther than ``clearance`` (plus 1 nm for rounding) outside the segment's bounding box cannot be
    within it, so it is passed over before any of the three distances (the verdict is the same: a robot
    blocks when all three tests say so, in any order)."""
    ax, ay = a
    bx, by = b
    margin = clearance + 1e-9
    low_x, high_x = (ax - margin, bx + margin) if ax <= bx else (bx - margin, ax + margin)
    low_y, high_y = (ay - margin, by + margin) if ay <= by else (by - margin, ay + margin)
    length = -1.0
    for robot in obstacles:
        rx, ry = robot.x, robot.y
        if not (low_x <= rx <= high_x and low_y <= ry <= high_y):
            continue
        if math.hypot(rx - ax, ry - ay) < ROBOT_RADIUS * 1.5:
            continue
        if length < 0.0:
            length = math.hypot(bx - ax, by - ay)
        if math.hypot(rx - bx, ry - by) < ROBOT_RADIUS * 1.5 and length > 0.0:
            continue
        if segment_distance((rx, ry), a, b) < clearance:
            return False
    return True


def lanes_clear(
    a: Point, ends: list[Point], obstacles: Iterable[Robot], clearance: float = ROBOT_RADIUS + 0.05
) -> list[bool]:
    """``lane_clear(a, b, obstacles, clearance)`` for each ``b`` of ``ends``, to the last bit: the test of a
    robot beside ``a``, the same for every lane, is made once per robot."""
    ax, ay = a
    robots = [
        (rx, ry)
        for rx, ry in ((robot.x, robot.y) for robot in obstacles)
        if not math.hypot(rx - ax, ry - ay) < _NEAR
    ]
    margin = clearance + 1e-9
    clear = []
    for b in ends:
        bx, by = b
        low_x, high_x = (ax - margin, bx + margin) if ax <= bx else (bx - margin, ax + margin)
        low_y, high_y = (ay - margin, by + margin) if ay <= by else (by - margin, ay + margin)
        free = True
        for rx, ry in robots:
            if not (low_x <= rx <= high_x and low_y <= ry <= high_y):
                continue  # farther than clearance from the segment, as in lane_clear
            if math.hypot(rx - bx, ry - by) < _NEAR and math.hypot(bx - ax, by - ay) > 0.0:
                continue
            if segment_distance((rx, ry), a, b) < clearance:
                free = False
                break
        clear.append(free)
    return clear


def open_goal_target(
    source: Point,
    geometry: FieldGeometry,
    obstacles: Iterable[Robot],
    samples: int = 25,
    prefer: float | None = None,
) -> tuple[Point, float]:
    """The middle of the widest unblocked part of their goal seen from ``source``, and the angle (rad) that
    part spans from there: what a kick's aiming error must stay within, so a far or a sideways view of an open
    goal counts for little.

    The goal mouth, less two ball radii at each post, is sampled; a sample is open when no obstacle stands
    within a robot radius plus a ball radius of the line to it. An angle of 0 means the goal is covered.
    ``prefer`` (a y on the goal line, last tick's aim) keeps its open part while that is nearly as wide as the
    widest, so a kicker lining up is not sent between two equal halves of the goal by tracking noise.
    """
    half = geometry.goal_width / 2.0 - geometry.ball_radius * 2.0
    x = geometry.half_length
    ys = _goal_samples(half, samples)
    clearance = ROBOT_RADIUS + geometry.ball_radius
    open_ = _open_samples(source, x, ys, obstacles, clearance)
    runs: list[tuple[int, int]] = []  # (first, last) of each run of open samples
    flags = [*open_, False, True]  # each search ends: a run at the last sample, no run after it
    start = flags.index(True)
    while start < samples:
        end = flags.index(False, start)
        runs.append((start, end - 1))
        start = flags.index(True, end)
    if not runs:
        return (x, 0.0), 0.0
    best = runs[0]  # the widest, the first of equals
    for run in runs:
        if run[1] - run[0] > best[1] - best[0]:
            best = run
    for run in runs:
        held = prefer is not None and ys[run[0]] - 1e-9 <= prefer <= ys[run[1]] + 1e-9
        if held and run[1] - run[0] >= best[1] - best[0] - 2:
            best = run
    step = half / (samples - 1)
    low, high = ys[best[0]] - step, ys[best[1]] + step
    span = abs(math.atan2(high - source[1], x - source[0]) - math.atan2(low - source[1], x - source[0]))
    return (x, (ys[best[0]] + ys[best[1]]) / 2.0), span


def goal_mouth(geometry: FieldGeometry, samples: int = 25) -> tuple[float, float, float]:
    """Their goal line's x and the ys of the ends of the widest part :func:`open_goal_target` can find (a
    sample step beyond the first and the last sample). From a source before the goal line, the angle between
    the lines to those two ends bounds the angle it returns: the lines' angles grow with y there."""
    half = geometry.goal_width / 2.0 - geometry.ball_radius * 2.0
    mouth = _MOUTHS.get((half, samples))
    if mouth is None:
        ys = _goal_samples(half, samples)
        step = half / (samples - 1)
        mouth = _MOUTHS[half, samples] = (ys[0] - step, ys[-1] + step)
    return geometry.half_length, mouth[0], mouth[1]


_MOUTHS: dict[tuple[float, int], tuple[float, float]] = {}


_SAMPLES: dict[tuple[float, int], list[float]] = {}


def _goal_samples(half: float, samples: int) -> list[float]:
    """The y of each of ``samples`` points across ``±half``, computed once per (half, samples)."""
    key = (half, samples)
    ys = _SAMPLES.get(key)
    if ys is None:
        ys = _SAMPLES[key] = [-half + 2.0 * half * i / (samples - 1) for i in range(samples)]
    return ys


def _open_samples(
    source: Point, x: float, ys: list[float], obstacles: Iterable[Robot], clearance: float
) -> list[bool]:
    """``lane_clear(source, (x, y), obstacles, clearance)`` for each ``y`` of ``ys`` (ascending), to the last bit.

    A robot blocks a lane when it is not beside the source, not beside the lane's end and within ``clearance``
    of the segment. The source test is the same for every lane, so it is made once; a robot farther than
    ``clearance`` (plus 1 nm for rounding) outside every lane's x range cannot block any. A robot well ahead of
    the source and more than ``clearance`` before the goal line blocks the lanes of an interval of y
    (:func:`_mark_interval`); any other robot is tried on each lane still open (:func:`_mark_lanewise`).
    """
    ax, ay = source
    margin = clearance + 1e-9
    low_x, high_x = (ax, x) if ax <= x else (x, ax)
    low_x -= margin
    high_x += margin
    open_ = [True] * len(ys)
    depth = x - ax
    # Every lane within 79° of the goal line's normal: the intervals' error bounds hold (see _blocked_interval).
    fits = bool(ys) and depth > 0.0 and max(ay - ys[0], ys[-1] - ay) <= 5.0 * depth and clearance >= 0.01
    ahead, before = 1.01 * clearance, x - clearance - 1e-6
    others: list[tuple[float, float, float, float]] = []
    for robot in obstacles:
        rx, ry = robot.x, robot.y
        if not low_x <= rx <= high_x:
            continue
        px, py = rx - ax, ry - ay
        if math.hypot(px, py) < _NEAR:
            continue
        if fits and px >= ahead and rx <= before:
            _mark_interval(open_, source, x, ys, (rx, ry, px, py), clearance=clearance)
        else:
            others.append((rx, ry, px, py))
    if others:
        _mark_lanewise(open_, source, x, ys, others, clearance=clearance)
    return open_


_Obstacle = tuple[float, float, float, float]
"""A robot's x and y, and the same less the source's."""


def _mark_interval(
    open_: list[bool], source: Point, x: float, ys: list[float], robot: _Obstacle, *, clearance: float
) -> None:
    """Close the lanes ``robot`` blocks, for a robot ≥ 1.01 clearances ahead of the source and more than a
    clearance before the goal line: those whose line passes within ``clearance`` of it, an interval of y
    (:func:`_blocked_interval`). The lanes well inside it are blocked and those well outside it open; those
    within 1e-6 × the distance to the goal line of its ends, and those whose end may be beside the robot, are
    decided by the lane's own arithmetic (:func:`_lane_blocked`)."""
    ax, ay = source
    rx, ry, px, py = robot
    depth = x - ax
    low, high = _blocked_interval(px, py, depth, clearance)
    width = 1e-6 * depth
    if ay + high + width < ys[0] or ay + low - width > ys[-1]:  # beside every lane
        return
    first = bisect.bisect_right(ys, ay + low - width)
    inner_low = bisect.bisect_right(ys, ay + low + width)
    inner_high = max(inner_low, bisect.bisect_left(ys, ay + high - width))
    last = bisect.bisect_left(ys, ay + high + width)
    exact = [*range(first, inner_low), *range(inner_high, last)]
    sure = [(inner_low, inner_high)]
    if x - rx < _NEAR + 1e-6:  # the lanes whose end may be beside the robot: not blocked by it
        end_low = max(inner_low, bisect.bisect_right(ys, ry - _NEAR - width))
        end_high = min(inner_high, bisect.bisect_left(ys, ry + _NEAR + width))
        if end_low < end_high:
            exact += range(end_low, end_high)
            sure = [(inner_low, end_low), (end_high, inner_high)]
    for begin, end in sure:
        if begin < end:
            open_[begin:end] = [False] * (end - begin)
    for index in exact:
        if open_[index] and _lane_blocked(source, (x, ys[index]), robot, clearance):
            open_[index] = False


def _mark_lanewise(
    open_: list[bool], source: Point, x: float, ys: list[float], robots: list[_Obstacle], *, clearance: float
) -> None:
    """Close each open lane one of ``robots`` blocks, lane by lane: a robot farther than ``clearance`` (plus 1 nm)
    outside the lane's y range, or a leg of ``clearance`` from the lane's nearest point (hypot ≥ each leg), is
    passed over before the hypot; the end test comes last, for a robot that would block."""
    ax, ay = source
    margin = clearance + 1e-9
    low_y, high_y = ay - margin, ay + margin
    for index, y in enumerate(ys):
        if not open_[index]:
            continue
        dx, dy = x - ax, y - ay
        length2 = dx * dx + dy * dy
        for rx, ry, px, py in robots:
            if (ry < low_y and ry < y - margin) or (ry > high_y and ry > y + margin):
                continue
            if length2 == 0.0:
                t = 0.0
            else:
                t = (px * dx + py * dy) / length2
                t = t if t < 1.0 else 1.0  # min(1.0, t)
                t = t if t > 0.0 else 0.0  # max(0.0, t)
            ex, ey = rx - (ax + t * dx), ry - (ay + t * dy)
            if ex >= clearance or ex <= -clearance or ey >= clearance or ey <= -clearance:
                continue
            if not math.hypot(ex, ey) < clearance:
                continue
            if math.hypot(rx - x, ry - y) < _NEAR and math.hypot(dx, dy) > 0.0:
                continue
            open_[index] = False
            break


def _blocked_interval(px: float, py: float, depth: float, clearance: float) -> tuple[float, float]:
    """The u (lane end's y less the source's) of the lanes from the source to ``depth`` ahead whose line passes
    within ``clearance`` of a robot at (``px``, ``py``) from the source: the roots of
    (px·u − py·depth)² = clearance²·(depth² + u²), depth·(px·py ∓ clearance·√(px² + py² − clearance²)) /
    (px² − clearance²).

    Why the lanes more than 1e-6·depth from a root get ``lane_clear``'s verdict, for px ≥ 1.01·clearance,
    the robot more than ``clearance`` before the end, every lane within 79° (|u| ≤ 5·depth) and
    clearance ≥ 1 cm: the robot's projection then falls inside any lane passing within ``clearance`` of it
    (were it behind the source, the robot would be less than ``clearance`` ahead of it; beyond the end,
    less than ``clearance`` from the goal line), so the segment's distance is the line's there and more than
    ``clearance`` elsewhere. 1e-6·depth in u is ≥ 3.8e-8 rad of the lane's angle (|du/dθ| ≤ 26·depth),
    which moves the distance by ≥ 5e-11 m inside (its slope there is ≥ √(r² − clearance²) ≥ 0.14·clearance)
    and ≥ 2e-12 m outside (the chord of r·sin from the boundary to 90°); ``lane_clear``'s arithmetic on
    coordinates of ≤ 10 m errs by < 1e-13 m, and these roots by < 4e-9·depth (the cancellation in
    px² − clearance² is at most 51×, and |px·py| + clearance·r ≤ 1e5·(px² − clearance²))."""
    c2 = clearance * clearance
    curve = px * px - c2
    root = clearance * math.sqrt(px * px + py * py - c2)
    middle = px * py
    return depth * (middle - root) / curve, depth * (middle + root) / curve


def _lane_blocked(source: Point, end: Point, robot: _Obstacle, clearance: float) -> bool:
    """The lane from ``source`` to ``end`` is blocked by ``robot``, which is not beside the source:
    ``lane_clear``'s test, its operations in its order."""
    ax, ay = source
    x, y = end
    rx, ry, px, py = robot
    dx, dy = x - ax, y - ay
    length2 = dx * dx + dy * dy
    if length2 == 0.0:
        t = 0.0
    else:
        t = (px * dx + py * dy) / length2
        t = t if t < 1.0 else 1.0  # min(1.0, t)
        t = t if t > 0.0 else 0.0  # max(0.0, t)
    if not math.hypot(rx - (ax + t * dx), ry - (ay + t * dy)) < clearance:
        return False
    return not (math.hypot(rx - x, ry - y) < _NEAR and math.hypot(dx, dy) > 0.0)


def ball_at(ball: Ball, t: float, deceleration: float = ROLLING_DECELERATION) -> Point:
    """Where the loose ball will be after ``t`` s, rolling straight and slowing at ``deceleration``."""
    speed = ball.speed
    if speed < 1e-6:
        return (ball.x, ball.y)
    t = min(t, speed / deceleration)
    travelled = speed * t - 0.5 * deceleration * t * t
    return (ball.x + ball.vx / speed * travelled, ball.y + ball.vy / speed * travelled)


def intercept(
    robot: Robot, ball: Ball, speed: float, horizon: float = 3.0, step: float = 0.05
) -> tuple[Point, float]:
    """The first point of the ball's path that ``robot`` reaches (at ``speed`` m/s, after a 0.1 s reaction)
    no later than the ball, and when; the ball's resting point after ``horizon`` s if there is none.

    A tick asks this of every robot (the race for the ball) and again of ours (the ball handler's cost), always
    of the same ball: its path is computed once per ball (:class:`_BallPath`) and each answer once per robot
    position and speed, with the same arithmetic as the plain loop over the time steps."""
    path = _PATHS.of(ball, horizon, step)
    key = (robot.x, robot.y, speed)
    met = path.met.get(key)
    if met is None:
        met = path.met[key] = path.meet(robot.x, robot.y, speed)
    return met


class _BallPath:
    """``ball_at(ball, t)`` at each of the intercept's time steps ``t = index * step`` (and at ``horizon``), and
    the answers given for it. From index ``rest`` on the ball has stopped: ``ball_at`` clamps ``t`` to the same
    stopping time, so every later point is the same and so is a robot's time to reach it."""

    __slots__ = ("ball", "end", "horizon", "met", "points", "rest", "speed", "step", "times")

    def __init__(self, ball: Ball, horizon: float, step: float) -> None:
        self.ball, self.horizon, self.step = ball, horizon, step
        self.times = times = [index * step for index in range(round(horizon / step) + 1)]
        speed = ball.speed
        if speed < 1e-6:
            self.rest = 0
            self.points = [(ball.x, ball.y)] * len(times)
        else:  # ball_at's arithmetic, its per-ball parts once
            stop = speed / ROLLING_DECELERATION
            self.rest = rest = bisect.bisect_left(times, stop)
            ux, uy, half = ball.vx / speed, ball.vy / speed, 0.5 * ROLLING_DECELERATION
            self.points = [
                (ball.x + ux * travelled, ball.y + uy * travelled)
                for travelled in (speed * t - half * t * t for t in [*times[:rest], stop])
            ]
            self.points[rest:] = [self.points[rest]] * (len(times) - rest)  # at rest: ball_at(stop) alone
        self.end = ball_at(ball, horizon)
        self.speed = speed
        self.met: dict[tuple[float, float, float], tuple[Point, float]] = {}

    def meet(self, rx: float, ry: float, speed: float) -> tuple[Point, float]:
        """``intercept`` for a robot at (``rx``, ``ry``): the steps one by one while the ball rolls, then the
        first step no earlier than the (one) time to reach its resting point."""
        times, points = self.times, self.points
        shrink = self.step * (self.speed / speed + 1.0)
        index = 0
        while index < self.rest:
            px, py = points[index]
            gap = math.hypot(px - rx, py - ry) - ROBOT_RADIUS
            reach = (gap if gap > 0.0 else 0.0) / speed + 0.1  # max(0.0, gap)
            if reach <= times[index]:
                return points[index], times[index]
            # The ball moves at most its speed a second, so the robot's reach shrinks by at most that over the
            # robot's speed while the clock grows by one: no step before `late` steps on is reached in time
            # (0.1 % kept for rounding; a NaN reach goes one step at a time).
            late = (reach - times[index]) / shrink
            index += int(late * 0.999) if late > 2.0 else 1
        if self.rest < len(times):
            px, py = points[self.rest]
            gap = math.hypot(px - rx, py - ry) - ROBOT_RADIUS
            reach = (gap if gap > 0.0 else 0.0) / speed + 0.1
            index = bisect.bisect_left(times, reach, self.rest)
            if index < len(times) and reach <= times[index]:  # a NaN reaches no step
                return points[index], times[index]
        px, py = self.end
        return (px, py), self.horizon + math.hypot(px - rx, py - ry) / speed


class _PathMemo:
    """The path of the last ball asked about (one ball a tick; both teams of an in-process match alternate, and
    each tick's many questions still share one path)."""

    def __init__(self) -> None:
        self._last: _BallPath | None = None

    def of(self, ball: Ball, horizon: float, step: float) -> _BallPath:
        path = self._last
        if path is None or path.ball is not ball or path.horizon != horizon or path.step != step:
            path = self._last = _BallPath(ball, horizon, step)
        return path


_PATHS = _PathMemo()


def outside_defense_areas(point: Point, geometry: FieldGeometry, margin: float = 0.15) -> Point:
    """``point`` pushed out of both defense areas (grown by ``margin``), by the shortest way: field robots may
    not enter them (only a keeper its own)."""
    x, y = point
    inner = geometry.half_length - geometry.penalty_area_depth - margin
    half_width = geometry.penalty_area_width / 2.0 + margin
    if abs(x) > inner and abs(y) < half_width:
        to_front = abs(x) - inner
        to_side = half_width - abs(y)
        if to_front <= to_side:
            x = math.copysign(inner, x)
        else:
            y = math.copysign(half_width, y if y != 0.0 else 1.0)
    return (x, y)


def inside_field(point: Point, geometry: FieldGeometry, margin: float = 0.1) -> Point:
    """``point`` clamped into the field, ``margin`` m inside the lines."""
    hx, hy = geometry.half_length - margin, geometry.half_width - margin
    return (max(-hx, min(hx, point[0])), max(-hy, min(hy, point[1])))


def shot_block_point(source: Point, geometry: FieldGeometry, margin: float = 0.2) -> Point:
    """Where the line from ``source`` to the centre of our goal leaves our defense area grown by ``margin``:
    the spot a defender covers a shot from there without entering the area."""
    gx = -geometry.half_length
    dx, dy = source[0] - gx, source[1]
    length = math.hypot(dx, dy)
    if length < 1e-6:
        return (gx + geometry.penalty_area_depth + margin, 0.0)
    ux, uy = dx / length, dy / length
    depth = geometry.penalty_area_depth + margin
    half_width = geometry.penalty_area_width / 2.0 + margin
    reach = min(depth / ux if ux > 1e-6 else math.inf, half_width / abs(uy) if abs(uy) > 1e-6 else math.inf)
    return (gx + ux * reach, uy * reach)

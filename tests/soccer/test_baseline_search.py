"""The baseline's search shortcuts (issue 12) give the plain computations' answers, to the last bit: the
open-goal search, the lane test, the support spots and the interception, each against the plain version it
replaced (written out here as it was), on seeded random scenes aimed at the shortcuts' boundaries."""

from __future__ import annotations

import itertools
import math
import random
from collections.abc import Iterable, Iterator

import pytest

from robostack.model.game import GamePhase, GameState
from robostack.model.rules import ROBOT_RADIUS
from robostack.model.world import Ball, FieldGeometry, Robot, Side, WorldState
from robostack.soccer.baseline import geometry
from robostack.soccer.baseline.geometry import (
    Point,
    _goal_samples,
    _open_samples,
    ball_at,
    intercept,
    lane_clear,
    lanes_clear,
    open_goal_target,
    segment_distance,
)
from robostack.soccer.baseline.plays import Play, roles_for
from robostack.soccer.baseline.situation import BaselineConfig, Situation
from robostack.soccer.baseline.skills import shot
from robostack.soccer.baseline.tactics import iter_support_spots, support_spots

GEOMETRY = FieldGeometry.division_b()
NEAR = ROBOT_RADIUS * 1.5


def plain_lane_clear(a: Point, b: Point, obstacles: Iterable[Robot], clearance: float) -> bool:
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    for robot in obstacles:
        if math.hypot(robot.x - a[0], robot.y - a[1]) < NEAR:
            continue
        if math.hypot(robot.x - b[0], robot.y - b[1]) < NEAR and length > 0.0:
            continue
        if segment_distance((robot.x, robot.y), a, b) < clearance:
            return False
    return True


def plain_open_goal_target(
    source: Point, obstacles: list[Robot], prefer: float | None = None
) -> tuple[Point, float]:
    samples = 25
    half = GEOMETRY.goal_width / 2.0 - GEOMETRY.ball_radius * 2.0
    x = GEOMETRY.half_length
    ys = [-half + 2.0 * half * i / (samples - 1) for i in range(samples)]
    clearance = ROBOT_RADIUS + GEOMETRY.ball_radius
    open_ = [plain_lane_clear(source, (x, y), obstacles, clearance) for y in ys]
    runs: list[tuple[int, int]] = []
    start = None
    for index, free in enumerate([*open_, False]):
        if free and start is None:
            start = index
        elif not free and start is not None:
            runs.append((start, index - 1))
            start = None
    if not runs:
        return (x, 0.0), 0.0
    best = max(runs, key=lambda run: (run[1] - run[0], -run[0]))
    for run in runs:
        held = prefer is not None and ys[run[0]] - 1e-9 <= prefer <= ys[run[1]] + 1e-9
        if held and run[1] - run[0] >= best[1] - best[0] - 2:
            best = run
    step = half / (samples - 1)
    low, high = ys[best[0]] - step, ys[best[1]] + step
    span = abs(math.atan2(high - source[1], x - source[0]) - math.atan2(low - source[1], x - source[0]))
    return (x, (ys[best[0]] + ys[best[1]]) / 2.0), span


def plain_support_spots(s: Situation, count: int) -> list[Point]:
    geometry_ = s.geometry
    ball = (s.ball.x, s.ball.y) if s.ball is not None else (0.0, 0.0)
    hx, hy = geometry_.half_length, geometry_.half_width
    low_x = max(-hx * 0.5, ball[0] - 1.0)
    high_x = hx - geometry_.penalty_area_depth - 0.4
    low_x = min(low_x, high_x - 0.5)
    candidates = [
        geometry.outside_defense_areas(
            (low_x + (high_x - low_x) * i / 4, -hy * 0.8 + hy * 1.6 * j / 4), geometry_
        )
        for i in range(5)
        for j in range(5)
    ]

    def value(point: Point) -> float:
        distance = math.hypot(point[0] - ball[0], point[1] - ball[1])
        if distance < 1.2 or distance > 4.0:
            return -10.0 + (-abs(distance - 2.5))
        room = min((math.hypot(r.x - point[0], r.y - point[1]) for r in s.opponents), default=2.0)
        lane = 1.0 if plain_lane_clear(ball, point, s.opponents, clearance=0.25) else 0.0
        _, angle = shot(s, point)
        return lane + 5.0 * angle + 0.3 * min(room, 1.5) + 0.1 * point[0] / s.geometry.half_length

    scores = [(value(point), point) for point in candidates]
    chosen: list[Point] = []
    for _, point in sorted(scores, key=lambda item: -item[0]):
        if len(chosen) == count:
            break
        if all(math.hypot(point[0] - c[0], point[1] - c[1]) > 1.5 for c in chosen):
            chosen.append(point)
    while len(chosen) < count:
        chosen.append((min(-0.5, ball[0] - 1.0), (-1.0) ** len(chosen) * hy * 0.5))
    return chosen


def plain_intercept(robot: Robot, ball: Ball, speed: float) -> tuple[Point, float]:
    horizon, step = 3.0, 0.05
    for index in range(round(horizon / step) + 1):
        t = index * step
        px, py = ball_at(ball, t)
        reach = max(0.0, math.hypot(px - robot.x, py - robot.y) - ROBOT_RADIUS) / speed + 0.1
        if reach <= t:
            return (px, py), t
    px, py = ball_at(ball, horizon)
    return (px, py), horizon + math.hypot(px - robot.x, py - robot.y) / speed


EPSILONS = (0.0, 1e-16, 1e-15, 1e-13, 1e-11, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-3)


def boundary_robot(rng: random.Random, source: Point, x: float, y: float, clearance: float) -> Point:
    """A robot at one of the shortcuts' boundaries for the lane from ``source`` to (``x``, ``y``): at
    ``clearance`` (1 ± ε) from its line, at 1.01 clearances ahead of the source, at a clearance before the
    goal line, on the circle beside the lane's end, beside the source, or anywhere."""
    kind = rng.random()
    eps = rng.choice(EPSILONS) * rng.choice((-1.0, 1.0))
    if kind < 0.5:
        dx, dy = x - source[0], y - source[1]
        length = math.hypot(dx, dy) or 1.0
        t = rng.choice((rng.random(), rng.uniform(0.9, 1.05), rng.uniform(-0.05, 0.1)))
        side = rng.choice((-1.0, 1.0)) * clearance * (1.0 + eps)
        return (source[0] + t * dx - dy / length * side, source[1] + t * dy + dx / length * side)
    if kind < 0.6:
        return (source[0] + 1.01 * clearance * (1.0 + eps), source[1] + rng.uniform(-0.3, 0.3))
    if kind < 0.7:
        return (x - clearance - 1e-6 + eps, y + rng.uniform(-0.3, 0.3))
    if kind < 0.8:
        angle = rng.uniform(0.0, 2.0 * math.pi)
        return (x + NEAR * (1.0 + eps) * math.cos(angle), y + NEAR * (1.0 + eps) * math.sin(angle))
    if kind < 0.9:
        return (source[0] + rng.uniform(-0.15, 0.15), source[1] + rng.uniform(-0.15, 0.15))
    return (rng.uniform(-x, x + 0.3), rng.uniform(-3.5, 3.5))


def goal_scenes(rng: random.Random, count: int) -> Iterator[tuple[Point, list[float], list[Robot], float]]:
    x = GEOMETRY.half_length
    ys = _goal_samples(GEOMETRY.goal_width / 2.0 - GEOMETRY.ball_radius * 2.0, 25)
    for _ in range(count):
        clearance = rng.choice((ROBOT_RADIUS + GEOMETRY.ball_radius, 0.25, 0.0115, rng.uniform(0.005, 0.3)))
        far = rng.uniform(-x, x + 0.5)
        source = (rng.choice((far, x - rng.uniform(0.0, 0.6))), rng.uniform(-3.5, 3.5))
        robots = [
            Robot(Side.THEM, i, *boundary_robot(rng, source, x, rng.choice(ys), clearance), 0.0)
            for i in range(rng.randint(0, 8))
        ]
        yield source, ys, robots, clearance


def test_the_goal_search_gives_the_plain_lanes_verdicts_at_its_interval_bounds(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The lanes decided by a robot's blocked interval and those left to the lane's own arithmetic (counted:
    both happen, and the lanes near an interval's ends are looked at one by one)."""
    calls = {"interval": 0, "lane": 0}
    interval, lane = geometry._blocked_interval, geometry._lane_blocked

    def counted_interval(px: float, py: float, depth: float, clearance: float) -> tuple[float, float]:
        calls["interval"] += 1
        return interval(px, py, depth, clearance)

    def counted_lane(
        source: Point, end: Point, robot: tuple[float, float, float, float], clearance: float
    ) -> bool:
        calls["lane"] += 1
        return lane(source, end, robot, clearance)

    monkeypatch.setattr(geometry, "_blocked_interval", counted_interval)
    monkeypatch.setattr(geometry, "_lane_blocked", counted_lane)
    rng = random.Random(1212)
    x = GEOMETRY.half_length
    verdicts = {True: 0, False: 0}
    for source, ys, robots, clearance in goal_scenes(rng, 3000):
        expected = [plain_lane_clear(source, (x, y), robots, clearance) for y in ys]
        assert _open_samples(source, x, ys, robots, clearance) == expected, (source, robots, clearance)
        assert [lane_clear(source, (x, y), robots, clearance) for y in ys] == expected
        assert lanes_clear(source, [(x, y) for y in ys], robots, clearance) == expected
        for flag in expected:
            verdicts[flag] += 1
    assert calls["interval"] > 2000 and calls["lane"] > 1000, calls
    assert min(verdicts.values()) > 10000, verdicts


def test_the_open_goal_target_is_the_plain_one() -> None:
    """Target and angle, with and without a preferred aim, from the field, the goal line and beyond it."""
    rng = random.Random(7)
    x = GEOMETRY.half_length
    for source, ys, robots, _ in goal_scenes(rng, 2000):
        prefer = rng.choice((None, rng.choice(ys), rng.uniform(-0.6, 0.6)))
        assert open_goal_target(source, GEOMETRY, robots, prefer=prefer) == plain_open_goal_target(
            source, robots, prefer
        )
        keeper = [
            *robots,
            Robot(Side.THEM, 20, x - 0.12 + rng.uniform(-0.05, 0.05), rng.uniform(-0.5, 0.5), 0.0),
        ]
        assert open_goal_target(source, GEOMETRY, keeper) == plain_open_goal_target(source, keeper)


def situations(rng: random.Random, count: int) -> Iterator[tuple[Situation, int]]:
    hx, hy = GEOMETRY.half_length, GEOMETRY.half_width
    for _ in range(count):
        ball = Ball(rng.uniform(-hx, hx), rng.uniform(-hy, hy))
        theirs = []
        for i in range(rng.randint(0, 11)):
            kind = rng.random()
            if kind < 0.3:  # their keeper
                spot = (hx - 0.12 + rng.uniform(-0.05, 0.05), rng.uniform(-0.5, 0.5))
            elif kind < 0.5:  # near the ball
                spot = (ball.x + rng.uniform(-0.5, 0.5), ball.y + rng.uniform(-0.5, 0.5))
            else:
                spot = (rng.uniform(-hx, hx), rng.uniform(-hy, hy))
            theirs.append(Robot(Side.THEM, i, *spot, 0.0))
        world = WorldState(0.0, GEOMETRY, theirs=tuple(theirs), ball=ball if rng.random() < 0.95 else None)
        game = GameState(phase=GamePhase.RUNNING)
        yield Situation.of(world, game, BaselineConfig()), rng.randint(1, 10)


def test_the_support_spots_are_the_plain_ones() -> None:
    """Scoring only the spots that may be taken next chooses what scoring all 25 and sorting does."""
    rng = random.Random(99)
    for s, count in situations(rng, 600):
        assert support_spots(s, count) == plain_support_spots(s, count)


def test_the_interception_is_the_plain_one() -> None:
    """At rest, slowing to a stop within the horizon or not, towards the robot or away; each robot asked twice
    (the second answer from the memo) and the same ball for many robots."""
    rng = random.Random(5)
    for _ in range(400):
        speed = rng.choice((0.0, 1e-7, rng.uniform(0.0, 1.0), rng.uniform(1.0, 6.5)))
        heading = rng.uniform(-math.pi, math.pi)
        ball = Ball(
            rng.uniform(-4, 4), rng.uniform(-3, 3), vx=speed * math.cos(heading), vy=speed * math.sin(heading)
        )
        robots = [Robot(Side.US, i, rng.uniform(-6, 6), rng.uniform(-4.5, 4.5), 0.0) for i in range(6)]
        robots.append(Robot(Side.US, 9, ball.x, ball.y, 0.0))
        drive = rng.choice((1.6, 2.4, rng.uniform(0.5, 4.0)))
        path = geometry._BallPath(ball, 3.0, 0.05)
        assert path.points == [ball_at(ball, t) for t in path.times] and path.end == ball_at(ball, 3.0)
        for robot in robots + robots:
            assert intercept(robot, ball, drive) == plain_intercept(robot, ball, drive)


def test_the_support_spots_asked_one_by_one_are_the_first_of_many() -> None:
    """``iter_support_spots`` finds each spot when asked: the first n are what asking for ten gives, fallbacks
    included (few open spots)."""
    rng = random.Random(7)
    for s, _ in situations(rng, 200):
        ten = support_spots(s, 10)
        assert [support_spots(s, n) for n in range(1, 11)] == [ten[:n] for n in range(1, 11)]
        assert list(itertools.islice(iter_support_spots(s), 10)) == ten


@pytest.mark.parametrize("play", list(Play), ids=lambda play: play.name)
def test_the_roles_of_a_play_are_one_per_field_robot_with_the_searched_spots(play: Play) -> None:
    """``roles_for`` makes the supports it ranks among the field robots' roles only: one role per robot, and
    every support's spot is the one the whole search would give it."""
    rng = random.Random(list(Play).index(play))
    for s, count in situations(rng, 40):
        field = [Robot(Side.US, i + 1, rng.uniform(-4, 4), rng.uniform(-3, 3), 0.0) for i in range(count)]
        roles = roles_for(play, s, field)
        assert len(roles) == count and len({role.name for role in roles}) == count
        spots = support_spots(s, count)
        for role in roles:
            if role.name.startswith("support_"):
                assert role.target == spots[int(role.name.removeprefix("support_")) - 1]

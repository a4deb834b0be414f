"""The tracker's fused fast paths give what its general path gave: the same tracks, snapshots and counts.

``_Reference`` is the tracker with the robot update and the snapshot as they were written before the fast
paths (through ``_valid_robots``, ``_update_robot``, the filter's ``predict_to``, ``position_residual`` and
``correct``, ``state_at``, ``_bounded`` and ``position_sigma_at``). Both trackers take the same seeded streams
— moving robots of both colours on two cameras, with outliers, teleports (re-initialisation), robots lost and
found, duplicates, NaN and infinities, unknown ids and colours, low confidence, stale frames, a caller clock
going back, predictions past the field and past the speed limit — and after every frame their filters, tracks,
snapshots (float bits) and every count they made, in order, must be equal.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import random
from collections import Counter
from collections.abc import Iterator
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robostack.input_stats import InputStats
from robostack.model.rules import MAX_ROBOT_ID
from robostack.model.world import FieldGeometry, RobotKey, TeamColor
from robostack.vision.ball_tracker import VISIBLE_WITHIN
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection
from robostack.vision.filters import RobotFilter
from robostack.vision.tracked import TrackedRobot, TrackedState
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig
from tests.budgets import budgets
from tests.vision.test_tracker_input import anything, frames

GEOMETRY = FieldGeometry.division_a()


class _Reference(Tracker):
    """The tracker's robot update and snapshot as written before the fast paths."""

    def _update_robots(self, frame: DetectionFrame, t: float, now: float) -> bool:
        used = False
        for key, detection in self._valid_robots(frame, now):
            used = self._update_robot_by_methods(key, detection, t, now) or used
        return used

    def _valid_robots(self, frame: DetectionFrame, now: float) -> Iterator[tuple[RobotKey, RobotDetection]]:
        keys = Counter((r.color, r.robot_id) for r in frame.robots)
        for robot in frame.robots:
            if robot.color not in (TeamColor.YELLOW, TeamColor.BLUE):
                self.stats.count("unknown_color", now, f"robot colour {robot.color!r}")
            elif robot.robot_id is None:
                self.stats.count("unidentified_robot", now)
            elif not 0 <= robot.robot_id <= MAX_ROBOT_ID:
                self.stats.count("bad_robot_id", now, f"robot id {robot.robot_id}")
            elif keys[(robot.color, robot.robot_id)] > 1:
                self.stats.count(
                    "duplicate_robot_id",
                    now,
                    f"{robot.color.name} {robot.robot_id} in camera {frame.camera_id}",
                )
            elif self._valid(robot.x, robot.y, robot.confidence, now, "robot", extra=robot.orientation):
                yield (robot.color, robot.robot_id), robot

    def _update_robot_by_methods(
        self, key: RobotKey, detection: RobotDetection, t: float, now: float
    ) -> bool:
        theta = detection.orientation
        track = self._robots.get(key)
        if track is None:
            return self._update_robot(key, detection, t, now)  # a new track: the general path
        lag = track.filter.predict_to(t)
        if lag > self.config.max_measurement_lag:
            self.stats.count("stale_measurement", now, f"robot {lag * 1e3:.0f} ms old")
            return False
        residual = track.filter.position_residual(detection.x, detection.y, lag)
        gate = self.config.robot_gate + self.config.robot_max_speed * max(0.0, t - track.last_seen)
        if residual <= gate:
            track.filter.correct(detection.x, detection.y, theta, lag)
            track.outliers.clear()
        elif self._persistent_outlier(track, detection, t):
            self.stats.count("robot_reinitialised", now, f"{key[0].name} {key[1]} moved {residual:.2f} m")
            track.filter = RobotFilter(self.config.robot_noise, t, detection.x, detection.y, theta)
            track.outliers.clear()
        else:
            self.stats.count("robot_outlier", now, f"{key[0].name} {key[1]} {residual:.2f} m off")
            return False
        track.last_seen = max(track.last_seen, t)
        track.detections += 1
        track.confidence += 0.2 * (detection.confidence - track.confidence)
        return True

    def snapshot(self, now: float) -> TrackedState:
        timeout = self.config.robot_lost_timeout
        robots: dict[RobotKey, TrackedRobot] = {}
        for key in sorted(self._robots):
            track = self._robots[key]
            age = now - track.last_seen
            if track.detections < self.config.robot_min_detections or age > timeout:
                continue
            x, y, theta, vx, vy, omega = track.filter.state_at(now, self.config.robot_max_prediction)
            x, y, vx, vy = self._bounded(x, y, vx, vy, max_speed=self.config.robot_max_speed, now=now)
            confidence = track.confidence * max(0.0, 1.0 - max(0.0, age) / timeout)
            visible, sigma = age < VISIBLE_WITHIN, track.filter.position_sigma_at(now)
            robots[key] = TrackedRobot(
                key[0], key[1], x, y, theta, vx, vy, omega, confidence, track.last_seen, visible, sigma
            )
        ball = self._ball.snapshot(now, self)
        if ball is not None:
            x, y, vx, vy = self._bounded(
                ball.x, ball.y, ball.vx, ball.vy, max_speed=self.config.ball_max_speed, now=now
            )
            if (x, y, vx, vy) != (ball.x, ball.y, ball.vx, ball.vy):
                ball = dataclasses.replace(ball, x=x, y=y, vx=vx, vy=vy)
        return TrackedState(now, robots, ball)


class _Recording(InputStats):
    """Counts as InputStats does, and keeps every call in order."""

    def __init__(self) -> None:
        super().__init__(logging.getLogger("test_tracker_fused"))
        self.calls: list[tuple[str, str, str]] = []

    def count(self, kind: str, now: float, detail: str = "") -> None:
        self.calls.append((kind, now.hex(), detail))
        super().count(kind, now, detail)


def _bits(value: Any) -> Any:
    """A value with every float replaced by its hex form: equal iff the same bits (NaN as one)."""
    if isinstance(value, float):
        return value.hex()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return (type(value).__name__, *(_bits(getattr(value, f.name)) for f in dataclasses.fields(value)))
    if isinstance(value, dict):
        return [(_bits(k), _bits(v)) for k, v in value.items()]
    if isinstance(value, (tuple, list)):
        return [_bits(v) for v in value]
    return value


def _tracks(tracker: Tracker) -> Any:
    out = []
    for key, track in tracker._robots.items():
        f = track.filter
        axes = [f.x, f.y] + ([f.heading] if f.heading is not None else [])
        state = [f.t, f.adapt, *(getattr(a, name) for a in axes for name in a.__slots__)]
        out.append((key, _bits(state), track.last_seen.hex(), track.detections, track.confidence.hex()))
        out.append(_bits(track.outliers))
    return out


def _stream(rng: random.Random, frames: int) -> Iterator[tuple[DetectionFrame, float, float]]:
    """(frame, now, snapshot time): robots driving about, seen by two cameras, with every kind of trouble."""
    keys = [(color, i) for color in (TeamColor.YELLOW, TeamColor.BLUE) for i in rng.sample(range(16), 6)]
    state = {key: [rng.uniform(-6, 6), rng.uniform(-4.5, 4.5), rng.uniform(-3, 3), 0.0, 0.0] for key in keys}
    hidden: dict[RobotKey, int] = {}
    now, captures = 1.0, [0.0, 0.0]
    for _ in range(frames):
        now += rng.choice([0.008, 0.01, 0.01, 0.017, 0.0, 0.3, 0.7]) if rng.random() < 0.1 else 0.01
        camera = rng.randrange(2)
        capture = now - 0.004 + rng.gauss(0.0, 0.0005)
        if rng.random() < 0.05:
            capture -= rng.choice([0.03, 0.06, 0.2])  # a late camera: stale detections
        captures[camera] = max(captures[camera] + 1e-6, capture)
        robots = []
        for key in keys:
            s = state[key]
            s[3] += rng.gauss(0.0, 0.3)
            s[4] += rng.gauss(0.0, 0.3)
            s[0] = min(max(s[0] + s[3] * 0.01, -7.0), 7.0)
            s[1] = min(max(s[1] + s[4] * 0.01, -5.2), 5.2)
            s[2] += rng.gauss(0.0, 0.1)
            if key in hidden:
                hidden[key] -= 1
                if hidden[key] <= 0:
                    del hidden[key]
                continue
            if rng.random() < 0.005:
                hidden[key] = rng.randrange(1, 80)  # lost for up to 0.8 s: forgotten past 0.5 s
            if rng.random() < 0.01:
                s[0], s[1] = rng.uniform(-6, 6), rng.uniform(-4.5, 4.5)  # teleported
            x, y = s[0] + rng.gauss(0.0, 0.003), s[1] + rng.gauss(0.0, 0.003)
            theta: float | None = s[2] + rng.gauss(0.0, 0.01)
            confidence = rng.uniform(0.5, 1.0)
            color: Any = key[0]
            robot_id: Any = key[1]
            trouble = rng.random()
            if trouble < 0.03:
                x += rng.choice([-1.0, 1.0]) * rng.uniform(0.4, 2.0)  # an outlier
            elif trouble < 0.04:
                x = rng.choice([math.nan, math.inf, -math.inf, 40.0, 7.4999])
            elif trouble < 0.05:
                y = rng.choice([math.nan, math.inf, -6.0, 5.4999, -5.5001])
            elif trouble < 0.06:
                theta = rng.choice([None, math.nan, math.inf, -math.inf, 12.0, -math.pi, math.pi])
            elif trouble < 0.07:
                confidence = rng.choice([math.nan, math.inf, -math.inf, 0.05, 0.1, 0.0999, 2.0])
            elif trouble < 0.075:
                robot_id = rng.choice([None, -1, 16, 99])
            elif trouble < 0.08:
                color = rng.choice([TeamColor.UNKNOWN, 7])
            robots.append(RobotDetection(color, robot_id, x, y, theta, confidence))
            if rng.random() < 0.004:  # the same robot twice in this camera frame
                robots.append(RobotDetection(key[0], key[1], x + 0.05, y, theta, confidence))
        rng.shuffle(robots)
        balls = (
            (BallDetection(rng.uniform(-6, 6), rng.uniform(-4.5, 4.5), 0.9),) if rng.random() < 0.5 else ()
        )
        caller = now if rng.random() > 0.01 else now - 0.05  # the caller's clock going back
        later = now + rng.choice([0.0, 0.0, 0.005, 0.2, 0.45, 0.6, -0.01])
        yield (
            DetectionFrame(camera, 0, captures[camera], captures[camera], balls, tuple(robots)),
            caller,
            later,
        )


def _trackers(config: TrackerConfig) -> tuple[Tracker, _Reference]:
    fused, reference = Tracker(config, GEOMETRY), _Reference(config, GEOMETRY)
    for tracker in (fused, reference):
        tracker.stats = _Recording()
        tracker._ball._stats = tracker.stats
    return fused, reference


def _run(seed: int, config: TrackerConfig, frames: int = 250) -> Counter[str]:
    fused, reference = _trackers(config)
    for frame, now, later in _stream(random.Random(seed), frames):
        fused.update(frame, now)
        reference.update(frame, now)
        assert _tracks(fused) == _tracks(reference)
        assert _bits(fused.snapshot(later)) == _bits(reference.snapshot(later))
        assert fused.stats.calls == reference.stats.calls  # type: ignore[attr-defined]
        assert fused.last_used == reference.last_used
    return fused.stats.counts


def test_the_fused_paths_track_as_the_general_path() -> None:
    counts: Counter[str] = Counter()
    for seed in range(24):
        counts += _run(seed, TrackerConfig())
    # The streams reached every case the fast paths hand to the general path.
    for kind in (
        "robot_outlier",
        "robot_reinitialised",
        "duplicate_robot_id",
        "non_finite",
        "out_of_field",
        "low_confidence",
        "bad_robot_id",
        "unidentified_robot",
        "unknown_color",
        "stale_measurement",
        "clock_backwards",
        "output_bounded",
    ):
        assert counts[kind] > 0, kind


def test_the_fused_paths_track_as_the_general_path_with_other_settings() -> None:
    config = TrackerConfig(
        robot_gate=0.05, robot_max_speed=0.5, reinit_detections=1, robot_min_detections=1, field_margin=0.0
    )
    for seed in range(6):
        _run(100 + seed, config)


def test_a_snapshot_keeps_what_the_filters_extrapolate_in_bounds() -> None:
    """Predictions past the field and faster than the limit come out bounded, by both paths alike."""
    config = TrackerConfig(robot_max_speed=1.0)
    fused, reference = _trackers(config)
    for step in range(30):
        t = step * 0.01
        robot = RobotDetection(TeamColor.BLUE, 3, 6.4 + step * 0.02, 0.0, None, 0.9)  # 2 m/s to x 7.0
        frame = DetectionFrame(0, step, t, t, (), (robot,))
        fused.update(frame, t)
        reference.update(frame, t)
    snapshot = fused.snapshot(0.4)
    assert _bits(snapshot) == _bits(reference.snapshot(0.4))
    tracked = snapshot.robots[(TeamColor.BLUE, 3)]
    assert tracked.x == fused._x_limit and math.hypot(tracked.vx, tracked.vy) <= 1.0 + 1e-12
    assert fused.stats["output_bounded"] == 1


@budgets(quick=40, long=2000)
def test_the_fused_paths_track_hostile_streams_as_the_general_path(budget: int) -> None:
    """test_tracker_input's hostile frames (any colour, id, NaN, ±inf, absurd times) through both paths."""

    @settings(max_examples=budget, suppress_health_check=[HealthCheck.too_slow])
    @given(st.lists(st.tuples(frames, st.one_of(st.floats(0.0, 5.0), anything)), max_size=30))
    def hostile(stream: list[tuple[DetectionFrame, float]]) -> None:
        fused, reference = _trackers(TrackerConfig())
        for frame, now in stream:
            outcomes = []
            for tracker in (fused, reference):
                tracker.update(frame, now)
                snapshot = _bits(tracker.snapshot(now if math.isfinite(now) else 0.0))
                outcomes.append((snapshot, _tracks(tracker), tracker.stats.calls))  # type: ignore[attr-defined]
            assert outcomes[0] == outcomes[1]

    hostile()

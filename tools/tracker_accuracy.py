"""How far the tracker is from the truth: position, velocity and heading errors on a known scenario.

Used by the accuracy tests (tests/vision/test_tracker_accuracy.py) and by ``make bench``. Every frame is fed to
the tracker at its arrival time ``now``, and the snapshot predicted to ``now`` is compared with the truth *at
``now``*: so the errors include the vision latency the tracker has to compensate. The reference is the naive
merge below, the newest raw detection of each object, whose error is mostly latency × speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robostack.model.world import FieldGeometry, TeamColor
from robostack.vision.detections import DetectionFrame
from robostack.vision.tracker import Tracker
from robostack.vision.tracker_config import TrackerConfig
from tools.tracker_scenarios import TWO_CAMERAS, Camera, CameraNoise, Delivery, Scenario, camera_frames


class LastDetectionWins:
    """The naive multi-camera merge: whatever camera spoke last sets each object's position. No filtering."""

    def __init__(self) -> None:
        self.robots: dict[tuple[TeamColor, int], tuple[float, float, float]] = {}
        self.ball: tuple[float, float] | None = None

    def update(self, frame: DetectionFrame) -> None:
        for robot in frame.robots:
            if robot.robot_id is not None:
                self.robots[(robot.color, robot.robot_id)] = (robot.x, robot.y, robot.orientation or 0.0)
        if frame.balls:
            best = max(frame.balls, key=lambda b: b.confidence)
            self.ball = (best.x, best.y)


@dataclass(frozen=True, slots=True)
class Accuracy:
    """Errors against the truth at the caller's ``now`` (m, m/s, rad), over ``samples`` comparisons."""

    position_rms: float
    position_max: float
    velocity_rms: float
    heading_rms: float
    naive_position_rms: float
    samples: int

    def line(self, what: str) -> str:
        heading = (
            "" if math.isnan(self.heading_rms) else f", heading RMS {math.degrees(self.heading_rms):.2f}°"
        )
        return (
            f"{what}: position RMS {self.position_rms * 1e3:.1f} mm (max {self.position_max * 1e3:.1f} mm), "
            f"velocity RMS {self.velocity_rms:.3f} m/s{heading}; "
            f"last-detection-wins {self.naive_position_rms * 1e3:.1f} mm; {self.samples} samples"
        )


class _Errors:
    def __init__(self) -> None:
        self.position: list[float] = []
        self.velocity: list[float] = []
        self.heading: list[float] = []
        self.naive: list[float] = []

    def result(self) -> Accuracy:
        def rms(values: list[float]) -> float:
            return math.sqrt(sum(v * v for v in values) / len(values)) if values else math.nan

        return Accuracy(
            rms(self.position),
            max(self.position, default=math.nan),
            rms(self.velocity),
            rms(self.heading),
            rms(self.naive),
            len(self.position),
        )


@dataclass(frozen=True, slots=True)
class Evaluation:
    robots: Accuracy
    ball: Accuracy
    tracker: Tracker
    deliveries: list[Delivery]


def evaluate(
    scenario: Scenario,
    duration: float,
    *,
    seed: int = 1,
    warmup: float = 0.5,
    skip: tuple[float, float] | None = None,
    noise: CameraNoise | None = None,
    cameras: tuple[Camera, ...] = TWO_CAMERAS,
    config: TrackerConfig | None = None,
) -> Evaluation:
    """Run the tracker over the scenario; errors after ``warmup`` s, outside the ``skip`` window (s, s)."""
    tracker = Tracker(config or TrackerConfig(), FieldGeometry.division_a())
    naive = LastDetectionWins()
    robots, ball = _Errors(), _Errors()
    deliveries = camera_frames(scenario, duration, cameras=cameras, noise=noise, seed=seed)
    for delivery in deliveries:
        now = delivery.now
        tracker.update(delivery.frame, now)
        naive.update(delivery.frame)
        if now < warmup or (skip is not None and skip[0] <= now < skip[1]):
            continue
        snapshot = tracker.snapshot(now)
        truth = scenario(now)
        for key, (x, y, theta, vx, vy, _) in truth.robots.items():
            tracked = snapshot.robots.get(key)
            if tracked is None:
                continue
            robots.position.append(math.hypot(tracked.x - x, tracked.y - y))
            robots.velocity.append(math.hypot(tracked.vx - vx, tracked.vy - vy))
            robots.heading.append(abs(math.remainder(tracked.theta - theta, math.tau)))
            if key in naive.robots:
                nx, ny, _ = naive.robots[key]
                robots.naive.append(math.hypot(nx - x, ny - y))
        if truth.ball is not None and snapshot.ball is not None:
            bx, by, bvx, bvy = truth.ball
            ball.position.append(math.hypot(snapshot.ball.x - bx, snapshot.ball.y - by))
            ball.velocity.append(math.hypot(snapshot.ball.vx - bvx, snapshot.ball.vy - bvy))
            if naive.ball is not None:
                ball.naive.append(math.hypot(naive.ball[0] - bx, naive.ball[1] - by))
    return Evaluation(robots.result(), ball.result(), tracker, deliveries)

"""The multi-camera tracker: decoded detection frames in, filtered robots and ball predicted to "now" out.

Every camera frame is first put on the caller's clock (:mod:`robostack.vision.camera_clock`), then checked:
NaN and infinities, positions far outside the field, robot ids outside 0..15, unknown colours, low confidence,
and the same id twice in one camera frame are dropped and counted by kind in :attr:`Tracker.stats` (never
raised). What remains updates *one* filter per robot, whichever camera saw it: that is the multi-camera merge,
and cameras at different rates just interleave their measurements. A robot detection far from its prediction is
an outlier (a misread pattern, a reflection) unless several in a row agree, in which case the robot really was
moved and is re-initialised there. Robots unseen for ``robot_lost_timeout`` are forgotten.

:attr:`Tracker.last_used` is the caller time of the last frame that changed a track (a robot or ball
measurement taken): a frame that is dropped, empty, or only carries rejected detections is not news, and the
stale-vision watchdog counts from that time.

The tracker never reads a clock: ``update`` and ``snapshot`` take the caller's time, so a replay gives the same
tracks bit for bit.
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field, replace

from robostack.input_stats import InputStats
from robostack.model.rules import MAX_ROBOT_ID
from robostack.model.world import FieldGeometry, RobotKey, TeamColor
from robostack.vision.ball_holder import RobotPose
from robostack.vision.ball_tracker import VISIBLE_WITHIN, BallSighting, BallTracker
from robostack.vision.camera_clock import CameraClock
from robostack.vision.detections import ABSURD_TIME_S, DetectionFrame, RobotDetection
from robostack.vision.filters import RobotFilter
from robostack.vision.tracked import TrackedRobot, TrackedState
from robostack.vision.tracker_config import TrackerConfig

logger = logging.getLogger(__name__)

_NEAR = 1.0  # m: robots_near's box half-size, far more than a robot moves between two frames


def _by_key(item: tuple[RobotKey, _RobotTrack]) -> RobotKey:
    return item[0]


@dataclass(slots=True)
class _RobotTrack:
    filter: RobotFilter
    last_seen: float
    confidence: float
    detections: int = 1
    outliers: list[tuple[float, float, float]] = field(default_factory=list)


class Tracker:
    """Tracks every robot and the ball from any number of cameras.

    Args:
        config: filter, gate and timeout settings.
        geometry: the field, for the absurd-position check and the ball's friction model.
    """

    def __init__(self, config: TrackerConfig, geometry: FieldGeometry) -> None:
        self.config = config
        self.geometry = geometry
        self.stats = InputStats(logger, config.log_interval)
        self._cameras: dict[int, CameraClock] = {}
        self._robots: dict[RobotKey, _RobotTrack] = {}
        self._sorted: list[tuple[RobotKey, _RobotTrack]] | None = (
            None  # _robots by key, until one comes or goes
        )
        self._ball = BallTracker(config, geometry, self.stats)
        self._last_now = -math.inf
        self.last_used = -math.inf  # caller time of the last frame that changed a track
        self._x_limit = self._y_limit = 0.0
        self.set_geometry(geometry)

    def set_geometry(self, geometry: FieldGeometry) -> None:
        """Take a new field (a geometry packet arrived): the absurd-position limits and the ball's friction."""
        self.geometry = geometry
        self._x_limit = geometry.half_length + geometry.boundary_width_goal_line + self.config.field_margin
        self._y_limit = geometry.half_width + geometry.boundary_width + self.config.field_margin
        self._ball.set_ball_models(geometry.ball_models)

    def update(self, frame: DetectionFrame, now: float) -> None:
        """Take one camera frame, received at caller time ``now``. Bad content is dropped and counted; a frame
        that changed a track sets :attr:`last_used`."""
        if not math.isfinite(now):
            self.stats.count("non_finite", now, "caller clock")
            return
        if abs(now) > ABSURD_TIME_S:
            self.stats.count("absurd_time", now, f"caller clock {now:g} s")
            return
        if now < self._last_now:
            self.stats.count("clock_backwards", now, f"caller clock went back {self._last_now - now:.6f} s")
            now = self._last_now
        self._last_now = now
        if not math.isfinite(frame.t_capture):
            self.stats.count("non_finite", now, f"camera {frame.camera_id} t_capture")
            return
        if abs(frame.t_capture) > ABSURD_TIME_S:
            self.stats.count("absurd_time", now, f"camera {frame.camera_id} t_capture {frame.t_capture:g} s")
            return
        t = self._capture_time(frame, now)
        if t is None:
            return
        self._forget_lost(now)
        used = self._update_robots(frame, t, now)
        sightings = [
            BallSighting(t, ball.x, ball.y, ball.z if ball.z is not None else 0.0, ball.confidence)
            for ball in frame.balls
            if self._valid(ball.x, ball.y, ball.confidence, now, "ball", extra=ball.z)
        ]
        self._ball.update(sightings, t, now, self)
        if used or sightings:
            self.last_used = now

    def snapshot(self, now: float) -> TrackedState:
        """Every live robot and the ball, predicted to caller time ``now`` (the filters are not changed)."""
        config = self.config
        timeout, min_detections, horizon = (
            config.robot_lost_timeout,
            config.robot_min_detections,
            config.robot_max_prediction,
        )
        max_speed, x_limit, y_limit, hypot = config.robot_max_speed, self._x_limit, self._y_limit, math.hypot
        robots: dict[RobotKey, TrackedRobot] = {}
        for key, track in self._sorted_tracks():
            age = now - track.last_seen
            if track.detections < min_detections or age > timeout:
                continue
            x, y, theta, vx, vy, omega, sigma = track.filter.snapshot_at(now, horizon)
            # _bounded's common case, where it hands the prediction on as it is
            if not (-x_limit <= x <= x_limit and -y_limit <= y <= y_limit and not hypot(vx, vy) > max_speed):
                x, y, vx, vy = self._bounded(x, y, vx, vy, max_speed=max_speed, now=now)
            fade = 1.0 - (age if age > 0.0 else 0.0) / timeout  # max(0.0, ...) as comparisons
            robots[key] = TrackedRobot(
                key[0],
                key[1],
                x,
                y,
                theta,
                vx,
                vy,
                omega,
                track.confidence * (fade if fade > 0.0 else 0.0),
                track.last_seen,
                age < VISIBLE_WITHIN,
                sigma,
            )
        ball = self._ball.snapshot(now, self)
        if ball is not None:
            x, y, vx, vy = self._bounded(
                ball.x, ball.y, ball.vx, ball.vy, max_speed=self.config.ball_max_speed, now=now
            )
            if (x, y, vx, vy) != (ball.x, ball.y, ball.vx, ball.vy):
                ball = replace(ball, x=x, y=y, vx=vx, vy=vy)
        return TrackedState(now, robots, ball)

    def _bounded(
        self, x: float, y: float, vx: float, vy: float, *, max_speed: float, now: float
    ) -> tuple[float, float, float, float]:
        """A prediction kept where a measurement may be (the field, its run-off and the margin) and no faster
        than ``max_speed``: a filter extrapolating a wild measurement never hands on the absurd."""
        bounded_x = min(max(x, -self._x_limit), self._x_limit)
        bounded_y = min(max(y, -self._y_limit), self._y_limit)
        speed = math.hypot(vx, vy)
        if speed > max_speed:
            vx, vy = vx * max_speed / speed, vy * max_speed / speed
        elif bounded_x == x and bounded_y == y:
            return x, y, vx, vy
        self.stats.count("output_bounded", now, f"prediction ({x:.2f}, {y:.2f}) m at {speed:.1f} m/s")
        return bounded_x, bounded_y, vx, vy

    @property
    def camera_offsets(self) -> dict[int, float | None]:
        """Learned clock offset (caller − vision, s) of every camera seen."""
        return {camera: clock.offset for camera, clock in sorted(self._cameras.items())}

    def _capture_time(self, frame: DetectionFrame, now: float) -> float | None:
        clock = self._cameras.get(frame.camera_id)
        if clock is None:
            if len(self._cameras) >= self.config.max_cameras:
                self.stats.count("too_many_cameras", now, f"camera id {frame.camera_id}")
                return None
            clock = self._cameras[frame.camera_id] = CameraClock(
                self.config.clock_drift, self.config.camera_reset_frames
            )
        t = clock.capture_time(frame, now, self.stats)
        if t is not None and not math.isfinite(t):
            self.stats.count("non_finite", now, f"camera {frame.camera_id} time on the caller's clock")
            return None
        return t

    def _valid(
        self, x: float, y: float, confidence: float, now: float, what: str, *, extra: float | None
    ) -> bool:
        """Finite, inside the field and its run-off (plus a margin), and confident enough; ``extra`` is the
        optional orientation or height, which must be finite when present."""
        isfinite = math.isfinite
        if not (isfinite(x) and isfinite(y) and isfinite(confidence) and (extra is None or isfinite(extra))):
            self.stats.count("non_finite", now, what)
            return False
        if abs(x) > self._x_limit or abs(y) > self._y_limit:
            self.stats.count("out_of_field", now, f"{what} at ({x:.1f}, {y:.1f}) m")
            return False
        if confidence < self.config.min_confidence:
            self.stats.count("low_confidence", now, f"{what} confidence {confidence:.2f}")
            return False
        return True

    def _update_robots(self, frame: DetectionFrame, t: float, now: float) -> bool:
        """Take the frame's robots, captured at ``t``; True when one changed a track.

        The common case — a robot that passes every check, with a track it is near, not stale — runs here
        and in :meth:`RobotFilter.predict_correct`; every other case goes through :meth:`_valid_robot` and
        :meth:`_update_robot`, the general path, which counts what it drops. The fast checks accept only what
        the general ones would (chained comparisons are False for NaN, and ``< inf`` refuses +inf), so both
        paths give the same tracks and the same counts in the same order (tests/vision/test_tracker_fused.py).
        """
        robots = frame.robots
        counts = None  # the keys' counts, only when the frame has a key twice (then each is a duplicate)
        if len({(robot.color, robot.robot_id) for robot in robots}) < len(robots):
            counts = Counter((robot.color, robot.robot_id) for robot in robots)
        config, tracks = self.config, self._robots
        x_limit, y_limit, min_confidence, inf = self._x_limit, self._y_limit, config.min_confidence, math.inf
        max_lag, robot_gate, max_speed = config.max_measurement_lag, config.robot_gate, config.robot_max_speed
        yellow, blue = TeamColor.YELLOW, TeamColor.BLUE
        used = False
        for robot in robots:
            color, robot_id, x, y, theta = robot.color, robot.robot_id, robot.x, robot.y, robot.orientation
            if (
                counts is None
                and (color is yellow or color is blue)
                and robot_id is not None
                and 0 <= robot_id <= MAX_ROBOT_ID
                and -x_limit <= x <= x_limit
                and -y_limit <= y <= y_limit
                and min_confidence <= robot.confidence < inf
                and (theta is None or -inf < theta < inf)
                and (track := tracks.get((color, robot_id))) is not None
                and not t - track.filter.t < -max_lag  # not stale (predict_to's lag is -(t - filter.t))
            ):
                since = t - track.last_seen
                gate = robot_gate + max_speed * (since if since > 0.0 else 0.0)
                residual = track.filter.predict_correct(t, x, y, theta, gate)
                if residual <= gate:
                    if track.outliers:
                        track.outliers.clear()
                    self._taken(track, robot, t)
                    used = True
                elif self._outlier((color, robot_id), track, robot, t, now=now, residual=residual):
                    used = True
            else:
                key = self._valid_robot(robot, counts, frame.camera_id, now)
                if key is not None:
                    used = self._update_robot(key, robot, t, now) or used
        return used

    def _valid_robot(
        self,
        robot: RobotDetection,
        counts: Counter[tuple[TeamColor, int | None]] | None,
        camera_id: int,
        now: float,
    ) -> RobotKey | None:
        """Every check of a robot detection, in order: its key, or ``None`` counting the first that failed
        (``counts`` are the frame's keys when one is there twice)."""
        if robot.color not in (TeamColor.YELLOW, TeamColor.BLUE):
            self.stats.count("unknown_color", now, f"robot colour {robot.color!r}")
        elif robot.robot_id is None:
            self.stats.count("unidentified_robot", now)
        elif not 0 <= robot.robot_id <= MAX_ROBOT_ID:
            self.stats.count("bad_robot_id", now, f"robot id {robot.robot_id}")
        elif counts is not None and counts[(robot.color, robot.robot_id)] > 1:
            self.stats.count(
                "duplicate_robot_id",
                now,
                f"{TeamColor(robot.color).name} {robot.robot_id} in camera {camera_id}",
            )
        elif self._valid(robot.x, robot.y, robot.confidence, now, "robot", extra=robot.orientation):
            return (
                TeamColor(robot.color),
                robot.robot_id,
            )  # a colour given as its wire number, as a TeamColor
        return None

    def _update_robot(self, key: RobotKey, detection: RobotDetection, t: float, now: float) -> bool:
        """Take one detection into its robot's track; False when it was dropped (stale, an outlier)."""
        theta = detection.orientation
        track = self._robots.get(key)
        if track is None:
            robot = RobotFilter(self.config.robot_noise, t, detection.x, detection.y, theta)
            self._robots[key] = _RobotTrack(robot, t, detection.confidence)
            self._sorted = None
            return True
        lag = track.filter.predict_to(t)
        if lag > self.config.max_measurement_lag:
            self.stats.count("stale_measurement", now, f"robot {lag * 1e3:.0f} ms old")
            return False
        residual = track.filter.position_residual(detection.x, detection.y, lag)
        gate = self.config.robot_gate + self.config.robot_max_speed * max(0.0, t - track.last_seen)
        if not residual <= gate:
            return self._outlier(key, track, detection, t, now=now, residual=residual)
        track.filter.correct(detection.x, detection.y, theta, lag)
        track.outliers.clear()
        self._taken(track, detection, t)
        return True

    def _outlier(
        self,
        key: RobotKey,
        track: _RobotTrack,
        detection: RobotDetection,
        t: float,
        *,
        now: float,
        residual: float,
    ) -> bool:
        """A detection outside its track's gate: the track re-initialised there (True) or the detection
        dropped as an outlier (False)."""
        if not self._persistent_outlier(track, detection, t):
            self.stats.count("robot_outlier", now, f"{key[0].name} {key[1]} {residual:.2f} m off")
            return False
        self.stats.count("robot_reinitialised", now, f"{key[0].name} {key[1]} moved {residual:.2f} m")
        track.filter = RobotFilter(
            self.config.robot_noise, t, detection.x, detection.y, detection.orientation
        )
        track.outliers.clear()
        self._taken(track, detection, t)
        return True

    @staticmethod
    def _taken(track: _RobotTrack, detection: RobotDetection, t: float) -> None:
        """The bookkeeping of a detection taken into ``track``."""
        if t > track.last_seen:  # noqa: PLR1730 (max(track.last_seen, t) without the call)
            track.last_seen = t
        track.detections += 1
        track.confidence += 0.2 * (detection.confidence - track.confidence)

    def _persistent_outlier(self, track: _RobotTrack, detection: RobotDetection, t: float) -> bool:
        """Record an outlier; true once ``reinit_detections`` consecutive ones agree with each other."""
        outliers = track.outliers
        if outliers:
            t_last, x_last, y_last = outliers[-1]
            reach = self.config.robot_gate + self.config.robot_max_speed * abs(t - t_last)
            if math.hypot(detection.x - x_last, detection.y - y_last) > reach:
                outliers.clear()
        outliers.append((t, detection.x, detection.y))
        return len(outliers) >= self.config.reinit_detections

    def _forget_lost(self, now: float) -> None:
        timeout = self.config.robot_lost_timeout
        lost = [key for key, track in self._robots.items() if now - track.last_seen > timeout]
        for key in lost:
            del self._robots[key]
            self._sorted = None

    def _sorted_tracks(self) -> list[tuple[RobotKey, _RobotTrack]]:
        """The tracks in key order (colour, then id), sorted again only after a track came or went."""
        if self._sorted is None:
            self._sorted = sorted(self._robots.items(), key=_by_key)
        return self._sorted

    def robots_near(self, t: float, x: float, y: float) -> Iterator[RobotPose]:
        """Tracked robots at time ``t`` whose last filtered centre is within 1 m of (x, y) (for the ball logic)."""
        for key, track in self._robots.items():
            if abs(track.filter.x.p - x) <= _NEAR and abs(track.filter.y.p - y) <= _NEAR:
                yield self._pose(key, track, t)

    def robot_pose(self, key: RobotKey, t: float) -> RobotPose | None:
        """One tracked robot at time ``t`` (extrapolated as in snapshots), or ``None``."""
        track = self._robots.get(key)
        return None if track is None else self._pose(key, track, t)

    def _pose(self, key: RobotKey, track: _RobotTrack, t: float) -> RobotPose:
        x, y, theta, vx, vy, _ = track.filter.state_at(t, self.config.robot_max_prediction)
        return RobotPose(key, x, y, theta, vx, vy, track.filter.heading is not None)

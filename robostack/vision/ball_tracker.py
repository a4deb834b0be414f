"""The one ball: association among candidates, kick and collision detection, relocation, loss.

A camera frame may hold several ball blobs (a false detection, an orange sock, the same ball seen by two
cameras a few ms apart). The blob nearest the prediction updates the filter when it agrees with it; the others
are *candidates*, and a candidate becomes the ball only if it persists while the ball track is unconfirmed (the
ball was picked up and put down elsewhere, or the track was a ghost).

A kick or a collision shows as measurements that disagree with the prediction but agree with each other. The
first one is held as a *suspect* instead of being filtered in (it may be a one-frame false detection); when a
second one, at least a few ms later, confirms a plausible straight motion, the filter restarts from the
suspects with a fresh velocity and a wide velocity covariance, and the event is recorded with the robot that
was within reach. This costs one frame of latency on kicks and keeps single outliers from bending the track.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

from robostack.input_stats import InputStats
from robostack.model.world import BallModels, FieldGeometry, RobotKey
from robostack.vision.ball_filter import BallFilter
from robostack.vision.ball_holder import RobotView, dribbler_point, find_holder
from robostack.vision.tracked import BallEventKind, KickEvent, TrackedBall
from robostack.vision.tracker_config import TrackerConfig

VISIBLE_WITHIN = 0.1
"""An object last seen less than this long ago (s) counts as visible."""

_MIN_KICK_SPAN = 0.008  # s between the suspects that confirm a kick: shorter spans give a noisy velocity
_MAX_SUSPECTS = 4
_MAX_CANDIDATES = 8
_CANDIDATE_RADIUS = 0.05  # m a candidate may jump between two detections, besides its possible motion
_KICK_SPEED_GAIN = 0.5  # m/s: a speed gain at least this big next to a robot is a kick, not a collision
_KICK_REFINE_TIME = 0.1  # s after a kick during which the filtered velocity refines the recorded kick


@dataclass(slots=True)
class BallSighting:
    """One validated ball detection at caller time ``t``."""

    t: float
    x: float
    y: float
    z: float
    confidence: float


@dataclass(slots=True)
class _Candidate:
    first: BallSighting
    last: BallSighting
    count: int = 1


class BallTracker:
    """Tracks the ball from validated sightings; see the module docstring for the logic."""

    def __init__(self, config: TrackerConfig, geometry: FieldGeometry, stats: InputStats) -> None:
        self._config = config
        self._models = geometry.ball_models
        self._stats = stats
        self._filter: BallFilter | None = None
        self._last_update = -math.inf
        self._z = 0.0
        self._confidence = 0.0
        self._suspects: list[BallSighting] = []
        self._candidates: list[_Candidate] = []
        self.last_kick: KickEvent | None = None
        self._holder: RobotKey | None = None
        self._latest_frame = -math.inf  # capture time of the newest frame seen, ball or not

    def update(self, sightings: Sequence[BallSighting], t: float, now: float, robots: RobotView) -> None:
        """Take one camera frame's ball sightings, all captured at caller time ``t``."""
        config = self._config
        occluded = self._occluded()
        self._latest_frame = max(self._latest_frame, t)
        if self._filter is not None and t - self._last_update > config.ball_lost_timeout:
            self._filter = None
        self._candidates = [c for c in self._candidates if abs(t - c.last.t) <= config.ball_switch_time]
        ball = self._filter
        if ball is None:
            for sighting in sightings:
                self._add_candidate(sighting)
            self._promote(t, now)
            return
        if not sightings:
            return
        if occluded and self._handed_back(sightings, robots):
            return
        lag = ball.predict_to(t)
        if lag > config.max_measurement_lag:
            self._stats.count("stale_measurement", now, f"ball {lag * 1e3:.0f} ms old")
            return
        best = min(sightings, key=lambda s: ball.residual(s.x, s.y, lag)[0])
        for sighting in sightings:
            if sighting is not best:
                self._add_candidate(sighting)
        distance, sigma = ball.residual(best.x, best.y, lag)
        if distance <= max(config.ball_kick_residual, config.ball_gate_sigmas * sigma):
            self._accept(ball, best, lag, now)
        elif distance <= config.ball_max_speed * (t - self._last_update) + config.ball_kick_residual:
            self._suspect(ball, best, now, robots)
        else:
            self._stats.count("ball_outlier", now, f"{distance:.2f} m from the prediction")
            self._add_candidate(best)
        self._promote(t, now)
        if self._filter is not None and self._last_update == t:
            self._find_holder(robots)

    def set_ball_models(self, models: BallModels) -> None:
        """Use new friction values from now on (the running filter too)."""
        self._models = models
        if self._filter is not None:
            self._filter.models = models

    def snapshot(self, now: float, robots: RobotView) -> TrackedBall | None:
        ball = self._filter
        if ball is None or now - self._last_update > self._config.ball_lost_timeout:
            return None
        x, y, vx, vy = ball.state_at(now)
        holder = None
        if self._holder is not None and self._occluded():
            holder = robots.robot_pose(self._holder, now)
        if holder is not None:
            (x, y), vx, vy = dribbler_point(holder, self._config.dribbler_distance), holder.vx, holder.vy
        age = max(0.0, now - self._last_update)
        fade = max(0.0, 1.0 - age / self._config.ball_lost_timeout)
        return TrackedBall(
            x,
            y,
            self._z,
            vx,
            vy,
            self._confidence * fade,
            self._last_update,
            age < VISIBLE_WITHIN,
            self.last_kick,
            self._holder,
            ball.position_sigma_at(now),
        )

    def _occluded(self) -> bool:
        """The ball has been missing from the frames for a while (not just from the latest one)."""
        return self._latest_frame - self._last_update > self._config.ball_held_after

    def _find_holder(self, robots: RobotView) -> None:
        ball = self._filter
        if ball is None:
            return
        config = self._config
        pose = find_holder(
            ball.x.p,
            ball.y.p,
            robots.robots_near(ball.t, ball.x.p, ball.y.p),
            config.dribbler_distance,
            config.hold_radius,
        )
        self._holder = None if pose is None else pose.key

    def _handed_back(self, sightings: Sequence[BallSighting], robots: RobotView) -> bool:
        """The ball reappears at the dribbler of the robot that held it: take it from there, no kick event."""
        config = self._config
        t = sightings[0].t
        holder = None if self._holder is None else robots.robot_pose(self._holder, t)
        if holder is None:
            return False
        px, py = dribbler_point(holder, config.dribbler_distance)
        best = min(sightings, key=lambda s: math.hypot(s.x - px, s.y - py))
        if math.hypot(best.x - px, best.y - py) > 2.0 * config.hold_radius:
            return False
        self._filter = BallFilter(
            config.ball_noise, self._models, t, best.x, best.y, vx=holder.vx, vy=holder.vy, velocity_var=0.25
        )
        self._seen(best)
        self._suspects.clear()
        return True

    def _accept(self, ball: BallFilter, sighting: BallSighting, lag: float, now: float) -> None:
        ball.correct(sighting.x, sighting.y, lag)
        self._seen(sighting)
        kick = self.last_kick
        if kick is not None and 0.0 <= ball.t - kick.t <= _KICK_REFINE_TIME:
            # Two points make a noisy kick velocity; the filter's, wound back over the sliding since, is better.
            speed = ball.speed + abs(self._models.acc_slide) * (ball.t - kick.t)
            direction = math.atan2(ball.y.v, ball.x.v)
            self.last_kick = replace(kick, speed=speed, direction=direction)
        for _ in self._suspects:
            self._stats.count("ball_outlier", now, "a ball blob off the track for one frame")
        self._suspects.clear()

    def _seen(self, sighting: BallSighting) -> None:
        self._last_update = max(self._last_update, sighting.t)
        self._z = sighting.z
        self._confidence += 0.2 * (sighting.confidence - self._confidence)

    def _suspect(self, ball: BallFilter, sighting: BallSighting, now: float, robots: RobotView) -> None:
        suspects = self._suspects
        suspects.append(sighting)
        suspects.sort(key=lambda s: s.t)
        if len(suspects) > _MAX_SUSPECTS:
            suspects.pop(0)
            self._stats.count("ball_outlier", now, "a ball blob off the track")
        first, last = suspects[0], suspects[-1]
        span = last.t - first.t
        if span < _MIN_KICK_SPAN:
            return
        vx, vy = (last.x - first.x) / span, (last.y - first.y) / span
        speed = math.hypot(vx, vy)
        if speed > self._config.ball_max_speed:
            suspects.pop(0)
            self._stats.count("ball_outlier", now, f"implied ball speed {speed:.1f} m/s")
            return
        self._kick(ball, first, last, (vx, vy), robots)

    def _kick(
        self,
        ball: BallFilter,
        first: BallSighting,
        last: BallSighting,
        velocity: tuple[float, float],
        robots: RobotView,
    ) -> None:
        """The ball's motion changed at ``first``: restart the filter from the suspects and record the event."""
        vx, vy = velocity
        back = ball.t - first.t  # the filter already stands at the latest suspect's time or later
        ox, oy = ball.x.p - ball.x.v * back, ball.y.p - ball.y.v * back
        speed_before, speed = ball.speed, math.hypot(vx, vy)
        kicker, reach = None, self._config.kick_reach
        for pose in robots.robots_near(first.t, ox, oy):
            distance = math.hypot(pose.x - ox, pose.y - oy)
            if distance <= reach:
                kicker, reach = pose.key, distance
        kind = (
            BallEventKind.KICK
            if kicker is not None and speed >= speed_before + _KICK_SPEED_GAIN
            else BallEventKind.COLLISION
        )
        self.last_kick = KickEvent(kind, first.t, ox, oy, speed, math.atan2(vy, vx), kicker)
        sigma = self._config.ball_noise.position_sigma
        span = last.t - first.t
        restarted = BallFilter(
            self._config.ball_noise,
            self._models,
            last.t,
            last.x,
            last.y,
            vx=vx,
            vy=vy,
            velocity_var=2.0 * sigma * sigma / (span * span) + 0.05,
        )
        restarted.kicked(speed)
        self._filter = restarted
        self._seen(last)
        self._suspects.clear()

    def _add_candidate(self, sighting: BallSighting) -> None:
        for candidate in self._candidates:
            dt = abs(sighting.t - candidate.last.t)
            jump = math.hypot(sighting.x - candidate.last.x, sighting.y - candidate.last.y)
            if jump <= _CANDIDATE_RADIUS + self._config.ball_max_speed * dt:
                if sighting.t >= candidate.last.t:
                    candidate.last = sighting
                candidate.count += 1
                return
        self._candidates.append(_Candidate(sighting, sighting))
        if len(self._candidates) > _MAX_CANDIDATES:
            self._candidates.remove(min(self._candidates, key=lambda c: c.last.t))

    def _promote(self, t: float, now: float) -> None:
        """Start the ball at a persistent candidate when there is no confirmed track."""
        if self._filter is not None and t - self._last_update < self._config.ball_switch_time:
            return
        ready = [c for c in self._candidates if c.count >= self._config.ball_min_detections]
        if not ready:
            return
        # The most persistent blob; between equally persistent ones (a ghost in every frame), the one SSL-Vision
        # is surer of.
        best = max(ready, key=lambda c: (c.count, c.last.confidence, c.last.t))
        if self._filter is not None:
            self._stats.count("ball_relocated", now, f"ball moved to ({best.last.x:.2f}, {best.last.y:.2f})")
        span = best.last.t - best.first.t
        vx = vy = 0.0
        if span >= 0.03:
            vx, vy = (best.last.x - best.first.x) / span, (best.last.y - best.first.y) / span
        self._filter = BallFilter(
            self._config.ball_noise,
            self._models,
            best.last.t,
            best.last.x,
            best.last.y,
            vx=vx,
            vy=vy,
            velocity_var=1.0,
        )
        self._last_update = -math.inf
        self._seen(best.last)
        self._confidence = best.last.confidence
        self._suspects.clear()
        self._candidates.clear()

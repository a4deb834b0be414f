"""The ball's filter: constant velocity per axis, with SSL-Vision's two-phase rolling friction as known input.

A kicked ball first *slides* (deceleration ``acc_slide``, a few m/s²) until its speed drops to ``k_switch``
times the kick speed, then *rolls* (``acc_roll``, a few tenths of m/s²) until it stops; that is SSL-Vision's
``SSL_BallModelStraightTwoPhase``, and the values come from ``FieldGeometry.ball_models``. The mean follows
that model exactly; the covariance is propagated as for constant velocity, whose Jacobian it nearly is.
"""

from __future__ import annotations

import math

from robostack.model.world import BallModels
from robostack.vision.filters import KinematicAxis, NoiseModel


def _decelerate(speed: float, dt: float, decel: float) -> tuple[float, float, float]:
    """Distance, final speed and time used when slowing from ``speed`` at ``decel`` m/s² for at most ``dt`` s."""
    if decel <= 0.0:
        return speed * dt, speed, dt
    stop_time = speed / decel
    if dt >= stop_time:
        return speed * stop_time / 2.0, 0.0, stop_time
    return speed * dt - decel * dt * dt / 2.0, speed - decel * dt, dt


def roll(speed: float, dt: float, models: BallModels, switch_speed: float) -> tuple[float, float]:
    """Distance travelled and final speed after ``dt`` s along a straight line under the two-phase model.

    ``switch_speed`` is the speed below which the ball rolls (0 when it already rolls).
    """
    distance = 0.0
    if speed > switch_speed > 0.0:
        slide_decel = abs(models.acc_slide)
        to_switch = (speed - switch_speed) / slide_decel if slide_decel > 0.0 else math.inf
        step = min(dt, to_switch)
        moved, speed, used = _decelerate(speed, step, slide_decel)
        distance += moved
        dt -= used
        if dt <= 0.0:
            return distance, speed
    moved, speed, _ = _decelerate(speed, dt, abs(models.acc_roll))
    return distance + moved, speed


class BallFilter:
    """The ball: x, y with velocities; ``t`` is the filter time (caller's clock)."""

    __slots__ = ("models", "noise", "switch_speed", "t", "x", "y")

    def __init__(
        self,
        noise: NoiseModel,
        models: BallModels,
        t: float,
        x: float,
        y: float,
        *,
        vx: float = 0.0,
        vy: float = 0.0,
        velocity_var: float = 4.0,
    ) -> None:
        var = noise.position_sigma**2
        self.noise = noise
        self.models = models
        self.t = t
        self.x = KinematicAxis(x, var, vx, velocity_var)
        self.y = KinematicAxis(y, var, vy, velocity_var)
        self.switch_speed = 0.0

    @property
    def speed(self) -> float:
        return math.hypot(self.x.v, self.y.v)

    def kicked(self, speed: float) -> None:
        """The ball was just kicked to ``speed``: it slides until ``k_switch`` of that speed."""
        self.switch_speed = self.models.k_switch * speed

    def _advance(self, dt: float) -> tuple[float, float, float, float]:
        vx, vy = self.x.v, self.y.v
        speed = math.hypot(vx, vy)
        if speed <= 0.0:
            return self.x.p, self.y.p, 0.0, 0.0
        distance, new_speed = roll(speed, dt, self.models, self.switch_speed)
        ux, uy = vx / speed, vy / speed
        return self.x.p + ux * distance, self.y.p + uy * distance, ux * new_speed, uy * new_speed

    def predict_to(self, t: float) -> float:
        """Advance to ``t`` if it is later; returns the lag of a measurement taken at ``t`` (≥ 0)."""
        dt = t - self.t
        if dt <= 0.0:
            return -dt
        self.x.p, self.y.p, self.x.v, self.y.v = self._advance(dt)
        if self.speed <= self.switch_speed:
            self.switch_speed = 0.0
        q = self.noise.accel_density
        self.x.predict_covariance(dt, q)
        self.y.predict_covariance(dt, q)
        self.t = t
        return 0.0

    def residual(self, x: float, y: float, lag: float) -> tuple[float, float]:
        """Distance of a measurement from the prediction (m) and its standard deviation (m)."""
        r = self.noise.position_sigma**2
        distance = math.hypot(self.x.innovation(x, lag), self.y.innovation(y, lag))
        sigma = math.sqrt(max(self.x.innovation_var(r, lag), self.y.innovation_var(r, lag)))
        return distance, sigma

    def correct(self, x: float, y: float, lag: float) -> None:
        r = self.noise.position_sigma**2
        self.x.correct(self.x.innovation(x, lag), r, lag)
        self.y.correct(self.y.innovation(y, lag), r, lag)

    def position_sigma_at(self, t: float) -> float:
        """One axis' standard deviation of the position at ``t`` (the larger of x and y), m."""
        dt, q = max(0.0, t - self.t), self.noise.accel_density
        return max(self.x.position_sigma(dt, q), self.y.position_sigma(dt, q))

    def state_at(self, t: float) -> tuple[float, float, float, float]:
        """(x, y, vx, vy) extrapolated to ``t`` with friction, without changing the filter."""
        dt = t - self.t
        if dt <= 0.0:
            return self.x.p, self.y.p, self.x.v, self.y.v
        return self._advance(dt)

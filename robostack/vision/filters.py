"""Kalman filters for robots and the ball: constant velocity per axis, closed form, plain floats.

With white-noise acceleration the x and y motions are independent, and with a position-only measurement of
independent per-axis noise so is the filter: a joint (x, y, vx, vy) filter with these models is exactly two
(position, velocity) filters side by side. Each axis is a 2-state filter written out in closed form: a robot's
predict + update costs ≈ 5 µs in plain Python against ≈ 30 µs for the same filter in numpy matrices (small
arrays pay numpy's call overhead), and is bit-for-bit deterministic. The heading θ is a third axis whose
innovation is wrapped to (−π, π].

Cameras are not synchronised, so a measurement may be a few milliseconds *older* than the filter's time (the
other camera was processed first). Rather than rewinding, the update uses the measurement model
``z = p − lag · v``: the position ``lag`` seconds ago under constant velocity, exact if no acceleration happened
in between. An out-of-sequence frame then corrects the filter instead of dragging it backwards.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robostack.config import check, setting
from robostack.errors import ConfigError
from robostack.model.world import wrap_angle

_NIS_RATE = 0.05  # gain of the running mean of the normalised innovation: about the last 20 updates
_NIS_CAP = 100.0  # one wild innovation (a kick, a misread) moves the mean by at most this times the rate


class KinematicAxis:
    """One axis of a constant-velocity Kalman filter: mean (p, v) and covariance [[pp, pv], [pv, vv]].

    ``nis`` is a running mean of the normalised innovation squared (innovation² over its predicted variance):
    about 1 when the configured noise fits the camera, larger when the camera is noisier than configured (a bad
    day); :meth:`position_sigma` scales the covariance by it so that the uncertainty it reports stays honest.
    """

    __slots__ = ("nis", "p", "pp", "pv", "v", "vv")

    def __init__(self, position: float, position_var: float, velocity: float, velocity_var: float) -> None:
        self.p = position
        self.v = velocity
        self.pp = position_var
        self.pv = 0.0
        self.vv = velocity_var
        self.nis = 1.0

    def predict(self, dt: float, q: float) -> None:
        """Advance by ``dt`` seconds under white-noise acceleration of spectral density ``q`` (units²/s³)."""
        self.p += self.v * dt
        dt2 = dt * dt  # predict_covariance, written out: the hot path pays no second call
        self.pp += 2.0 * dt * self.pv + dt2 * self.vv + q * dt2 * dt / 3.0
        self.pv += dt * self.vv + q * dt2 / 2.0
        self.vv += q * dt

    def predict_covariance(self, dt: float, q: float) -> None:
        """Only the covariance part of :meth:`predict` (the ball moves its mean itself, with friction)."""
        dt2 = dt * dt
        self.pp += 2.0 * dt * self.pv + dt2 * self.vv + q * dt2 * dt / 3.0
        self.pv += dt * self.vv + q * dt2 / 2.0
        self.vv += q * dt

    def position_sigma(self, dt: float, q: float) -> float:
        """Standard deviation of the position predicted ``dt`` s ahead under process noise ``q`` (what
        :meth:`predict` would make ``pp``), scaled up by ``nis`` when the innovations were larger than the
        filter expected; never below the filter's own figure."""
        dt2 = dt * dt
        var = self.pp + 2.0 * dt * self.pv + dt2 * self.vv + q * dt2 * dt / 3.0
        return math.sqrt(max(0.0, var) * max(1.0, self.nis))

    def innovation(self, z: float, lag: float = 0.0) -> float:
        """Measurement minus prediction, for a measurement taken ``lag`` seconds before the filter time."""
        return z - (self.p - lag * self.v)

    def innovation_var(self, r: float, lag: float = 0.0) -> float:
        """Variance of :meth:`innovation` given measurement variance ``r``."""
        return self.pp - 2.0 * lag * self.pv + lag * lag * self.vv + r

    def correct(self, innovation: float, r: float, lag: float = 0.0) -> None:
        """The Kalman update with a given innovation (already wrapped, for an angle)."""
        a = self.pp - lag * self.pv  # P Hᵀ, with H = [1, −lag]
        b = self.pv - lag * self.vv
        s = a - lag * b + r
        if not s > 0.0:
            return
        self.nis += _NIS_RATE * (min(innovation * innovation / s, _NIS_CAP) - self.nis)
        self.p += a / s * innovation
        self.v += b / s * innovation
        self.pp -= a * a / s
        self.pv -= a * b / s
        self.vv -= b * b / s

    def inflate_velocity(self, velocity_var: float) -> None:
        """Forget what was known of the velocity (after a kick or a collision), keeping the position."""
        self.pv = 0.0
        self.vv = max(self.vv, velocity_var)


@dataclass(frozen=True, slots=True)
class NoiseModel:
    """Noise of one kind of object: measurement σ and process (acceleration) spectral densities.

    Attributes:
        position_sigma: camera position noise, m (one axis).
        heading_sigma: camera orientation noise, rad.
        accel_density: white-noise acceleration spectral density, m²/s³ (≈ a² · τ for accelerations of a
            m/s² that last τ s).
        angular_accel_density: the same for the heading, rad²/s³.
        adapt_min, adapt_max, adapt_rate: the robot filter scales ``accel_density`` between these factors so
            that its normalised innovation stays near 1 (``adapt_rate`` is the gain of that loop per update):
            a robot standing still gets a quiet filter, one that manoeuvres a responsive one. 1, 1 turns it off.
    """

    position_sigma: float = setting(above=0.0)
    accel_density: float = setting(minimum=0.0)
    heading_sigma: float = setting(0.02, above=0.0)
    angular_accel_density: float = setting(200.0, minimum=0.0)
    adapt_min: float = setting(1.0, above=0.0)
    adapt_max: float = setting(1.0, above=0.0)
    adapt_rate: float = setting(0.1, minimum=0.0, maximum=1.0)

    def __post_init__(self) -> None:
        check(self)
        if self.adapt_min > self.adapt_max:
            raise ConfigError(
                "NoiseModel", "adapt_min", f"at most adapt_max {self.adapt_max}", self.adapt_min
            )


class RobotFilter:
    """A robot: x, y, θ, each with its velocity; ``t`` is the filter time (caller's clock)."""

    __slots__ = ("adapt", "heading", "noise", "t", "x", "y")

    def __init__(self, noise: NoiseModel, t: float, x: float, y: float, theta: float | None) -> None:
        var = noise.position_sigma**2
        self.noise = noise
        self.t = t
        self.x = KinematicAxis(x, var, 0.0, 1.0)
        self.y = KinematicAxis(y, var, 0.0, 1.0)
        self.heading: KinematicAxis | None = None
        self.adapt = 1.0  # the factor on accel_density, see NoiseModel
        if theta is not None:
            self.heading = KinematicAxis(wrap_angle(theta), noise.heading_sigma**2, 0.0, 10.0)

    def predict_to(self, t: float) -> float:
        """Advance the filter to ``t`` if it is later; returns the lag of a measurement taken at ``t`` (≥ 0)."""
        dt = t - self.t
        if dt <= 0.0:
            return -dt
        q = self.noise.accel_density * self.adapt
        self.x.predict(dt, q)
        self.y.predict(dt, q)
        if self.heading is not None:
            self.heading.predict(dt, self.noise.angular_accel_density)
            self.heading.p = wrap_angle(self.heading.p)
        self.t = t
        return 0.0

    def position_residual(self, x: float, y: float, lag: float) -> float:
        """Distance of a measurement from the prediction, m."""
        return math.hypot(self.x.innovation(x, lag), self.y.innovation(y, lag))

    def correct(self, x: float, y: float, theta: float | None, lag: float) -> None:
        noise, ax, ay = self.noise, self.x, self.y
        r = noise.position_sigma**2
        # The axes' innovation and innovation_var, written out (the same operations in the same order).
        ix, iy = x - (ax.p - lag * ax.v), y - (ay.p - lag * ay.v)
        two_lag, lag2 = 2.0 * lag, lag * lag
        var_x = ax.pp - two_lag * ax.pv + lag2 * ax.vv + r
        var_y = ay.pp - two_lag * ay.pv + lag2 * ay.vv + r
        # Normalised innovation squared, per axis: 1 on average when the process noise fits the motion.
        nis = (ix * ix / var_x + iy * iy / var_y) / 2.0
        adapt = self.adapt * (1.0 + noise.adapt_rate * (min(nis, 100.0) - 1.0))
        self.adapt = min(noise.adapt_max, max(noise.adapt_min, adapt))
        ax.correct(ix, r, lag)
        ay.correct(iy, r, lag)
        if theta is None:
            return
        if self.heading is None:
            self.heading = KinematicAxis(wrap_angle(theta), self.noise.heading_sigma**2, 0.0, 10.0)
            return
        heading = self.heading
        heading.correct(wrap_angle(theta - (heading.p - lag * heading.v)), self.noise.heading_sigma**2, lag)
        heading.p = wrap_angle(heading.p)

    def predict_correct(  # noqa: PLR0915 (three methods written out: the hot path of every detection)
        self, t: float, x: float, y: float, theta: float | None, gate: float
    ) -> float:
        """The tracker's common step in one call: :meth:`predict_to` ``t``, the :meth:`position_residual` of
        (x, y) at the lag that returned, and :meth:`correct` with it when that residual is at most ``gate``.
        Returns the residual (the filter is corrected iff it is ≤ ``gate``; NaN is not).

        The three methods and the axis methods they call, written out: the same operations in the same order,
        so the same floats (tests/vision/test_filters.py holds it to them); the innovations are computed
        once, for the gate and the correction. The caller checks the lag against its limit first (a
        measurement older than the filter leaves it where it is, ``-(t - self.t)`` s ahead).
        """
        ax, ay, noise, heading = self.x, self.y, self.noise, self.heading
        remainder, tau, pi = math.remainder, math.tau, math.pi
        dt = t - self.t
        if dt <= 0.0:
            lag = -dt
        else:  # predict_to
            lag = 0.0
            # The terms both axes share (the same operations on the same operands) are computed once.
            q = noise.accel_density * self.adapt
            dt2, two_dt = dt * dt, 2.0 * dt
            q3, q2, qdt = q * dt2 * dt / 3.0, q * dt2 / 2.0, q * dt
            ax.p += ax.v * dt
            ax.pp += two_dt * ax.pv + dt2 * ax.vv + q3
            ax.pv += dt * ax.vv + q2
            ax.vv += qdt
            ay.p += ay.v * dt
            ay.pp += two_dt * ay.pv + dt2 * ay.vv + q3
            ay.pv += dt * ay.vv + q2
            ay.vv += qdt
            if heading is not None:
                q = noise.angular_accel_density
                heading.p += heading.v * dt
                heading.pp += two_dt * heading.pv + dt2 * heading.vv + q * dt2 * dt / 3.0
                heading.pv += dt * heading.vv + q * dt2 / 2.0
                heading.vv += q * dt
                wrapped = remainder(heading.p, tau)  # wrap_angle
                heading.p = pi if wrapped == -pi else wrapped
            self.t = t
        ix, iy = x - (ax.p - lag * ax.v), y - (ay.p - lag * ay.v)
        residual = math.hypot(ix, iy)
        if not residual <= gate:
            return residual
        # correct; min(a, b) is `b if a > b else a`, max(a, b) is `b if b > a else a`
        r = noise.position_sigma**2
        two_lag, lag2 = 2.0 * lag, lag * lag
        var_x = ax.pp - two_lag * ax.pv + lag2 * ax.vv + r
        var_y = ay.pp - two_lag * ay.pv + lag2 * ay.vv + r
        nis = (ix * ix / var_x + iy * iy / var_y) / 2.0
        adapt = self.adapt * (1.0 + noise.adapt_rate * ((100.0 if nis > 100.0 else nis) - 1.0))
        adapt = adapt if adapt > noise.adapt_min else noise.adapt_min
        self.adapt = adapt if adapt < noise.adapt_max else noise.adapt_max
        pv, vv = ax.pv, ax.vv  # KinematicAxis.correct of x, then of y
        a = ax.pp - lag * pv
        b = pv - lag * vv
        s = a - lag * b + r
        if s > 0.0:
            nis = ix * ix / s
            ax.nis += _NIS_RATE * ((_NIS_CAP if nis > _NIS_CAP else nis) - ax.nis)
            ax.p += a / s * ix
            ax.v += b / s * ix
            ax.pp -= a * a / s
            ax.pv = pv - a * b / s
            ax.vv = vv - b * b / s
        pv, vv = ay.pv, ay.vv
        a = ay.pp - lag * pv
        b = pv - lag * vv
        s = a - lag * b + r
        if s > 0.0:
            nis = iy * iy / s
            ay.nis += _NIS_RATE * ((_NIS_CAP if nis > _NIS_CAP else nis) - ay.nis)
            ay.p += a / s * iy
            ay.v += b / s * iy
            ay.pp -= a * a / s
            ay.pv = pv - a * b / s
            ay.vv = vv - b * b / s
        if theta is None:
            return residual
        if heading is None:
            self.heading = KinematicAxis(wrap_angle(theta), noise.heading_sigma**2, 0.0, 10.0)
            return residual
        wrapped = remainder(theta - (heading.p - lag * heading.v), tau)
        innovation = pi if wrapped == -pi else wrapped
        pv, vv = heading.pv, heading.vv  # KinematicAxis.correct of the heading
        a = heading.pp - lag * pv
        b = pv - lag * vv
        s = a - lag * b + noise.heading_sigma**2
        if s > 0.0:
            nis = innovation * innovation / s
            heading.nis += _NIS_RATE * ((_NIS_CAP if nis > _NIS_CAP else nis) - heading.nis)
            heading.p += a / s * innovation
            heading.v += b / s * innovation
            heading.pp -= a * a / s
            heading.pv = pv - a * b / s
            heading.vv = vv - b * b / s
        wrapped = remainder(heading.p, tau)
        heading.p = pi if wrapped == -pi else wrapped
        return residual

    def position_sigma_at(self, t: float) -> float:
        """One axis' standard deviation of the position at ``t`` (the larger of x and y), m. It keeps growing
        past the snapshot's prediction horizon: a robot unseen for long is where it was, give or take."""
        dt = max(0.0, t - self.t)
        q = self.noise.accel_density * self.adapt
        # KinematicAxis.position_sigma of both axes, written out (the same operations in the same order).
        x, y, dt2 = self.x, self.y, dt * dt
        var_x = x.pp + 2.0 * dt * x.pv + dt2 * x.vv + q * dt2 * dt / 3.0
        var_y = y.pp + 2.0 * dt * y.pv + dt2 * y.vv + q * dt2 * dt / 3.0
        sqrt = math.sqrt
        return max(sqrt(max(0.0, var_x) * max(1.0, x.nis)), sqrt(max(0.0, var_y) * max(1.0, y.nis)))

    def state_at(
        self, t: float, horizon: float = math.inf
    ) -> tuple[float, float, float, float, float, float]:
        """(x, y, θ, vx, vy, ω) extrapolated to ``t`` without changing the filter, but by ``horizon`` s at most:
        a robot unseen for long may have stopped, and guessing that it drove on is worse than holding."""
        dt = min(max(0.0, t - self.t), horizon)
        theta, omega = 0.0, 0.0
        if self.heading is not None:
            theta, omega = wrap_angle(self.heading.p + self.heading.v * dt), self.heading.v
        return (self.x.p + self.x.v * dt, self.y.p + self.y.v * dt, theta, self.x.v, self.y.v, omega)

    def snapshot_at(self, t: float, horizon: float) -> tuple[float, float, float, float, float, float, float]:
        """(x, y, θ, vx, vy, ω, σ): :meth:`state_at` ``(t, horizon)`` and :meth:`position_sigma_at` ``(t)`` in
        one call, for the tracker's snapshot. Both written out, ``max`` and ``min`` as comparisons (``max(a, b)``
        is ``b if b > a else a``): the same operations in the same order (tests/vision/test_filters.py)."""
        x, y, heading = self.x, self.y, self.heading
        ahead = t - self.t
        ahead = ahead if ahead > 0.0 else 0.0
        dt = horizon if horizon < ahead else ahead
        theta = omega = 0.0
        if heading is not None:
            omega = heading.v
            wrapped = math.remainder(heading.p + omega * dt, math.tau)
            theta = math.pi if wrapped == -math.pi else wrapped
        q, dt2, sqrt = self.noise.accel_density * self.adapt, ahead * ahead, math.sqrt
        var = x.pp + 2.0 * ahead * x.pv + dt2 * x.vv + q * dt2 * ahead / 3.0
        sigma = sqrt((var if var > 0.0 else 0.0) * (x.nis if x.nis > 1.0 else 1.0))
        var = y.pp + 2.0 * ahead * y.pv + dt2 * y.vv + q * dt2 * ahead / 3.0
        sigma_y = sqrt((var if var > 0.0 else 0.0) * (y.nis if y.nis > 1.0 else 1.0))
        sigma = sigma_y if sigma_y > sigma else sigma
        return (x.p + x.v * dt, y.p + y.v * dt, theta, x.v, y.v, omega, sigma)

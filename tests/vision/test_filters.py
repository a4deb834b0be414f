"""The robot filter's hot paths write the axis methods out: the same floats, bit for bit, as the methods give."""

from __future__ import annotations

import copy
import math
import random
from collections.abc import Callable
from functools import partial

from robostack.model.world import wrap_angle
from robostack.vision.filters import KinematicAxis, NoiseModel, RobotFilter

NOISE = NoiseModel(position_sigma=0.003, accel_density=4.0, adapt_min=0.2, adapt_max=5.0)


def _filters(rng: random.Random, count: int) -> list[RobotFilter]:
    """Filters in varied states: a few predictions and corrections from a random start."""
    out = []
    for _ in range(count):
        theta = rng.uniform(-4.0, 4.0) if rng.random() < 0.8 else None
        robot = RobotFilter(NOISE, rng.uniform(0.0, 100.0), rng.uniform(-6, 6), rng.uniform(-4, 4), theta)
        for _ in range(rng.randrange(0, 6)):
            robot.predict_to(robot.t + rng.uniform(0.0, 0.05))
            robot.correct(
                robot.x.p + rng.gauss(0.0, 0.05),
                robot.y.p + rng.gauss(0.0, 0.05),
                theta,
                rng.uniform(0.0, 0.01),
            )
        out.append(robot)
    return out


def _state(robot: RobotFilter) -> tuple[float, ...]:
    axes = [robot.x, robot.y] + ([robot.heading] if robot.heading is not None else [])
    return (
        robot.t,
        robot.adapt,
        *(v for axis in axes for v in (axis.p, axis.v, axis.pp, axis.pv, axis.vv, axis.nis)),
    )


def _same(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return len(a) == len(b) and all(
        x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b, strict=True)
    )


def test_predict_is_the_mean_step_then_predict_covariance() -> None:
    rng = random.Random(1)
    for _ in range(2000):
        axis = KinematicAxis(rng.uniform(-6, 6), rng.uniform(0, 1), rng.uniform(-5, 5), rng.uniform(0, 10))
        axis.pv = rng.uniform(-0.5, 0.5)
        reference = copy.copy(axis)
        dt, q = rng.choice([0.0, rng.uniform(0, 0.1), rng.uniform(0, 5)]), rng.uniform(0, 50)
        axis.predict(dt, q)
        reference.p += reference.v * dt
        reference.predict_covariance(dt, q)
        assert (axis.p, axis.v, axis.pp, axis.pv, axis.vv) == (
            reference.p,
            reference.v,
            reference.pp,
            reference.pv,
            reference.vv,
        )


def _correct_with_methods(robot: RobotFilter, x: float, y: float, theta: float | None, lag: float) -> None:
    """RobotFilter.correct as it was written before, through the axis methods."""
    noise = robot.noise
    r = noise.position_sigma**2
    ix, iy = robot.x.innovation(x, lag), robot.y.innovation(y, lag)
    nis = (ix * ix / robot.x.innovation_var(r, lag) + iy * iy / robot.y.innovation_var(r, lag)) / 2.0
    adapt = robot.adapt * (1.0 + noise.adapt_rate * (min(nis, 100.0) - 1.0))
    robot.adapt = min(noise.adapt_max, max(noise.adapt_min, adapt))
    robot.x.correct(ix, r, lag)
    robot.y.correct(iy, r, lag)
    if theta is None:
        return
    if robot.heading is None:
        robot.heading = KinematicAxis(wrap_angle(theta), noise.heading_sigma**2, 0.0, 10.0)
        return
    heading = robot.heading
    heading.correct(wrap_angle(theta - (heading.p - lag * heading.v)), noise.heading_sigma**2, lag)
    heading.p = wrap_angle(heading.p)


def test_correct_gives_what_the_axis_methods_give() -> None:
    rng = random.Random(2)
    for robot in _filters(rng, 2000):
        reference = copy.deepcopy(robot)
        x, y = robot.x.p + rng.gauss(0.0, rng.choice([0.001, 0.1, 3.0])), robot.y.p + rng.gauss(0.0, 0.1)
        theta = rng.uniform(-4.0, 4.0) if rng.random() < 0.8 else None
        lag = rng.choice([0.0, rng.uniform(0.0, 0.02)])
        robot.correct(x, y, theta, lag)
        _correct_with_methods(reference, x, y, theta, lag)
        assert _same(_state(robot), _state(reference))


def test_position_sigma_at_is_the_larger_axis_sigma() -> None:
    rng = random.Random(3)
    for robot in _filters(rng, 2000):
        t = robot.t + rng.choice([-1.0, 0.0, rng.uniform(0.0, 0.2), rng.uniform(0.0, 30.0)])
        dt = max(0.0, t - robot.t)
        q = robot.noise.accel_density * robot.adapt
        expected = max(robot.x.position_sigma(dt, q), robot.y.position_sigma(dt, q))
        assert robot.position_sigma_at(t) == expected


def _hostile(rng: random.Random, robot: RobotFilter) -> RobotFilter:
    """Now and then a state no camera makes: a negative or zero variance, NaN, an infinity, a signed zero."""
    if rng.random() < 0.15:
        axes = [robot.x, robot.y] + ([robot.heading] if robot.heading is not None else [])
        axis = rng.choice(axes)
        name = rng.choice(["p", "v", "pp", "pv", "vv", "nis"])
        setattr(axis, name, rng.choice([math.nan, math.inf, -math.inf, -0.0, 0.0, -1.0, -1e-5]))
    return robot


def _predict_correct_by_methods(
    robot: RobotFilter, t: float, x: float, y: float, theta: float | None, gate: float
) -> float:
    lag = robot.predict_to(t)
    residual = robot.position_residual(x, y, lag)
    if residual <= gate:
        robot.correct(x, y, theta, lag)
    return residual


def _outcome(step: Callable[..., float], *args: float | None) -> str:
    """The float's bits, or the error: an infinite heading makes wrap_angle's math.remainder refuse."""
    try:
        return step(*args).hex()
    except ValueError as error:
        return str(error)


def _outcomes(step: Callable[..., float | tuple[float, ...]], *args: float) -> list[str]:
    """The floats' bits, or the error (as :func:`_outcome`)."""
    try:
        value = step(*args)
    except ValueError as error:
        return [str(error)]
    return [v.hex() for v in (value if isinstance(value, tuple) else (value,))]


def test_predict_correct_is_predict_to_position_residual_then_correct() -> None:
    rng = random.Random(4)
    for start in _filters(rng, 4000):
        robot = _hostile(rng, start)
        reference = copy.deepcopy(robot)
        t = robot.t + rng.choice([0.0, -0.0, -0.003, -0.08, rng.uniform(0.0, 0.02), rng.uniform(0.0, 0.6)])
        spread = rng.choice([0.001, 0.1, 1.0])
        x, y = robot.x.p + rng.gauss(0.0, spread), robot.y.p + rng.gauss(0.0, spread)
        if rng.random() < 0.03:
            x = rng.choice([math.nan, math.inf])
        theta = rng.choice([None, rng.uniform(-4.0, 4.0), math.pi, -math.pi, rng.uniform(-40.0, 40.0)])
        gate = rng.choice([0.0, 0.05, rng.uniform(0.0, 2.0), math.inf])
        residual = _outcome(robot.predict_correct, t, x, y, theta, gate)
        assert residual == _outcome(partial(_predict_correct_by_methods, reference), t, x, y, theta, gate)
        assert _same(_state(robot), _state(reference))
        assert (robot.heading is None) == (reference.heading is None)


def test_snapshot_at_is_state_at_and_position_sigma_at() -> None:
    rng = random.Random(5)
    for start in _filters(rng, 4000):
        robot = _hostile(rng, start)
        t = robot.t + rng.choice([-1.0, -0.0, 0.0, rng.uniform(0.0, 0.2), rng.uniform(0.0, 30.0), math.nan])
        horizon = rng.choice([0.0, 0.15, rng.uniform(0.0, 1.0), math.inf])
        expected = _outcomes(robot.state_at, t, horizon)
        if len(expected) > 1:  # not an error (an infinite heading)
            expected += _outcomes(robot.position_sigma_at, t)
        assert _outcomes(robot.snapshot_at, t, horizon) == expected

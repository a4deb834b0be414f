"""Known trajectories seen through a realistic camera model: the ground truth for tracker tests and ``make bench``.

A scenario is a function of time giving every robot's and the ball's true state (SSL-Vision frame, SI units).
:func:`camera_frames` films it with several unsynchronised cameras of given rates and overlapping fields of
view, adds Gaussian position and heading noise, drops detections at random, stamps each frame on a vision
computer clock that is far from the caller's, and delivers it ``latency`` seconds after capture. Everything is
drawn from a seeded ``numpy`` generator, so a scenario is the same on every run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from robostack.model.world import BallModels, TeamColor
from robostack.vision.detections import BallDetection, DetectionFrame, RobotDetection

RobotTruth = tuple[float, float, float, float, float, float]
"""(x, y, θ, vx, vy, ω) in m, rad, m/s, rad/s."""
BallTruth = tuple[float, float, float, float]
"""(x, y, vx, vy) in m and m/s."""


@dataclass(frozen=True, slots=True)
class Truth:
    robots: dict[tuple[TeamColor, int], RobotTruth]
    ball: BallTruth | None


Scenario = Callable[[float], Truth]


@dataclass(frozen=True, slots=True)
class Camera:
    """One camera: its id, frame rate, the x range it sees, the time of its first frame, and how much slower its
    processing is than the noise profile's (so its frames may arrive after newer frames of another camera)."""

    camera_id: int
    rate_hz: float
    x_min: float
    x_max: float
    phase: float = 0.0
    extra_latency: float = 0.0


@dataclass(frozen=True, slots=True)
class CameraNoise:
    """A real camera's imperfections (the issue's "realistic profile").

    Attributes:
        position_sigma: σ of each position coordinate, m.
        heading_sigma: σ of the orientation, rad.
        drop: probability that one detection is missing from a frame.
        latency: capture to datagram receipt, s (processing ``latency − network`` on the vision computer).
        network: the part of the latency spent after ``t_sent``, s; ``jitter`` is added uniformly on top.
        vision_clock_offset: vision computer clock minus the caller's clock, s.
        false_balls: probability that a frame also holds a spurious ball blob somewhere in the camera's view.
    """

    position_sigma: float = 0.003
    heading_sigma: float = 0.01
    drop: float = 0.05
    latency: float = 0.035
    network: float = 0.001
    jitter: float = 0.001
    vision_clock_offset: float = 1.7e9
    false_balls: float = 0.0


TWO_CAMERAS: tuple[Camera, ...] = (Camera(0, 60.0, -6.6, 0.5), Camera(1, 75.0, -0.5, 6.6, phase=0.004))
"""Two cameras splitting the field with a 1 m overlap around the centre line, at 60 and 75 Hz."""


@dataclass(slots=True)
class Delivery:
    """One frame as the caller receives it: at ``now``, with the truth at its capture time."""

    now: float
    frame: DetectionFrame
    t_true_capture: float
    truth: Truth = field(repr=False)


def camera_frames(
    scenario: Scenario,
    duration: float,
    *,
    cameras: tuple[Camera, ...] = TWO_CAMERAS,
    noise: CameraNoise | None = None,
    seed: int = 1,
) -> list[Delivery]:
    """Every camera's frames over ``duration`` s, in order of arrival at the caller."""
    noise = noise or CameraNoise()
    rng = np.random.default_rng(seed)
    deliveries: list[Delivery] = []
    for camera in cameras:
        period = 1.0 / camera.rate_hz
        for number in range(int((duration - camera.phase) * camera.rate_hz)):
            t = camera.phase + number * period
            truth = scenario(t)
            robots = tuple(
                _robot(key, state, rng, noise)
                for key, state in truth.robots.items()
                if camera.x_min <= state[0] <= camera.x_max and rng.random() >= noise.drop
            )
            balls: tuple[BallDetection, ...] = ()
            if (
                truth.ball is not None
                and camera.x_min <= truth.ball[0] <= camera.x_max
                and rng.random() >= noise.drop
            ):
                bx, by = truth.ball[0], truth.ball[1]
                sigma = noise.position_sigma
                balls = (BallDetection(bx + rng.normal(0, sigma), by + rng.normal(0, sigma), 0.9),)
            if noise.false_balls and rng.random() < noise.false_balls:
                ghost = BallDetection(
                    float(rng.uniform(camera.x_min, camera.x_max)), float(rng.uniform(-4.5, 4.5)), 0.6
                )
                balls = (*balls, ghost)
            t_capture = t + noise.vision_clock_offset
            processing = noise.latency - noise.network + camera.extra_latency
            frame = DetectionFrame(
                camera.camera_id, number, t_capture, t_capture + processing, balls=balls, robots=robots
            )
            now = t + noise.latency + camera.extra_latency + rng.uniform(0.0, noise.jitter)
            deliveries.append(Delivery(now, frame, t, truth))
    deliveries.sort(key=lambda d: d.now)
    return deliveries


def _robot(
    key: tuple[TeamColor, int], state: RobotTruth, rng: np.random.Generator, noise: CameraNoise
) -> RobotDetection:
    x, y, theta = state[0], state[1], state[2]
    sigma = noise.position_sigma
    return RobotDetection(
        key[0],
        key[1],
        x + rng.normal(0, sigma),
        y + rng.normal(0, sigma),
        math.remainder(theta + rng.normal(0, noise.heading_sigma), math.tau),
        0.9,
    )


def circling_robot(
    radius: float = 1.5, speed: float = 2.0, key: tuple[TeamColor, int] = (TeamColor.BLUE, 3)
) -> Scenario:
    """One robot driving a circle about the centre spot (through both cameras and their overlap), facing ahead."""
    omega = speed / radius

    def truth(t: float) -> Truth:
        angle = omega * t
        x, y = radius * math.cos(angle), radius * math.sin(angle)
        vx, vy = -speed * math.sin(angle), speed * math.cos(angle)
        heading = math.remainder(angle + math.pi / 2.0, math.tau)
        return Truth({key: (x, y, heading, vx, vy, omega)}, None)

    return truth


def many_robots(count_per_team: int = 11, speed: float = 2.0) -> Scenario:
    """``count_per_team`` robots a team on concentric circles and lines, for the 22-robot benchmark."""

    def truth(t: float) -> Truth:
        robots: dict[tuple[TeamColor, int], RobotTruth] = {}
        for team, color in enumerate((TeamColor.YELLOW, TeamColor.BLUE)):
            for robot_id in range(count_per_team):
                radius = 0.5 + 0.35 * robot_id + 0.15 * team
                omega = speed / radius * (1 if team == 0 else -1)
                angle = omega * t + robot_id
                x, y = radius * math.cos(angle), radius * math.sin(angle) * 0.8
                vx, vy = -radius * omega * math.sin(angle), radius * omega * math.cos(angle) * 0.8
                robots[(color, robot_id)] = (x, y, math.atan2(vy, vx), vx, vy, omega)
        return Truth(robots, (0.0, 0.0, 0.0, 0.0))

    return truth


def rolling_then_kicked(
    *,
    start: tuple[float, float] = (-3.0, -1.0),
    roll_velocity: tuple[float, float] = (1.2, 0.4),
    kick_time: float = 2.0,
    kick_speed: float = 4.0,
    kick_direction: float = 0.3,
    models: BallModels | None = None,
    step: float = 1e-4,
) -> tuple[Scenario, tuple[TeamColor, int]]:
    """A ball rolling with two-phase friction that a robot kicks at ``kick_time``.

    The truth is integrated numerically in small steps (not with the tracker's closed form), the kicker waits
    where the ball will be and stands still. Returns the scenario and the kicker's key.
    """
    models = models or BallModels()
    kicker = (TeamColor.YELLOW, 7)
    samples: list[tuple[float, float, float, float]] = []
    x, y = start
    vx, vy = roll_velocity
    switch = models.k_switch * math.hypot(vx, vy)
    t = 0.0
    kicker_position: tuple[float, float] | None = None
    while t <= kick_time + 4.0:
        samples.append((x, y, vx, vy))
        if kicker_position is None and t >= kick_time:
            kicker_position = (x - 0.1 * math.cos(kick_direction), y - 0.1 * math.sin(kick_direction))
            vx, vy = kick_speed * math.cos(kick_direction), kick_speed * math.sin(kick_direction)
            switch = models.k_switch * kick_speed
        speed = math.hypot(vx, vy)
        if speed > 0.0:
            decel = abs(models.acc_slide) if speed > switch else abs(models.acc_roll)
            new_speed = max(0.0, speed - decel * step)
            x += (vx + vx * new_speed / speed) / 2.0 * step
            y += (vy + vy * new_speed / speed) / 2.0 * step
            vx, vy = vx * new_speed / speed, vy * new_speed / speed
        t += step
    kx, ky = kicker_position if kicker_position is not None else (0.0, 0.0)

    def truth(time: float) -> Truth:
        index = min(len(samples) - 1, max(0, round(time / step)))
        robot: RobotTruth = (kx, ky, kick_direction, 0.0, 0.0, 0.0)
        return Truth({kicker: robot}, samples[index])

    return truth, kicker


def shuttling_robot(
    amplitude: float = 2.0, omega: float = 1.5, key: tuple[TeamColor, int] = (TeamColor.YELLOW, 5)
) -> Scenario:
    """One robot shuttling along the x axis, x = A sin(ωt): up to A·ω m/s and A·ω² m/s² (3 m/s, 4.5 m/s²)."""

    def truth(t: float) -> Truth:
        x = amplitude * math.sin(omega * t)
        vx = amplitude * omega * math.cos(omega * t)
        return Truth({key: (x, 0.5, 0.0, vx, 0.0, 0.0)}, None)

    return truth


def start_stop_robot(
    accel: float = 4.0, top_speed: float = 2.0, key: tuple[TeamColor, int] = (TeamColor.BLUE, 2)
) -> Scenario:
    """A robot standing 1 s, driving 1 s at ``top_speed`` between hard accelerations along x, standing again,
    then the same way back: every 8 s. The standing phases are where a tracker's prediction shows its noise."""
    ramp = top_speed / accel
    stroke = top_speed * ramp + top_speed  # two ramps and one second of cruising

    def along(t: float) -> tuple[float, float]:
        if t < 1.0:
            return 0.0, 0.0
        t -= 1.0
        if t < ramp:
            return 0.5 * accel * t * t, accel * t
        t -= ramp
        if t < 1.0:
            return 0.5 * accel * ramp * ramp + top_speed * t, top_speed
        t -= 1.0
        if t < ramp:
            return (
                0.5 * accel * ramp * ramp + top_speed + top_speed * t - 0.5 * accel * t * t,
                top_speed - accel * t,
            )
        return stroke, 0.0

    def truth(t: float) -> Truth:
        phase = t % 8.0
        distance, speed = along(phase % 4.0)
        if phase < 4.0:
            x, vx = -stroke / 2.0 + distance, speed
        else:
            x, vx = stroke / 2.0 - distance, -speed
        return Truth({key: (x, 1.0, 0.0, vx, 0.0, 0.0)}, None)

    return truth


def standing_robot(key: tuple[TeamColor, int] = (TeamColor.YELLOW, 0)) -> Scenario:
    """A robot that does not move, in the overlap of both cameras."""
    return lambda t: Truth({key: (0.1, -1.0, 1.0, 0.0, 0.0, 0.0)}, None)

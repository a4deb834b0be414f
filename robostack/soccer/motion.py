"""Control laws for moving an omnidirectional F180 robot: a point-to-point drive and a heading controller.

The drive is a saturated proportional law that also never asks for more speed than it can brake away in the
remaining distance (v ≤ √(2 a d)), so a robot arrives without overshoot even though the command rate is only
the vision rate. Outputs are ``Command`` s in the robot frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from robostack.config import check, setting
from robostack.model import Command, KickKind, field_velocity_to_robot
from robostack.model.world import Robot, wrap_angle


@dataclass(frozen=True, slots=True)
class MotionLimits:
    """What the drive asks of a robot: m/s, m/s², rad/s and the proportional gains (1/s)."""

    max_speed: float = setting(2.5, above=0.0)
    max_brake: float = setting(3.0, above=0.0)
    max_omega: float = setting(6.0, above=0.0)
    position_gain: float = setting(4.0, above=0.0)
    heading_gain: float = setting(5.0, above=0.0)

    def __post_init__(self) -> None:
        check(self)


def heading_to(robot: Robot, x: float, y: float) -> float:
    return math.atan2(y - robot.y, x - robot.x)


def move_to(
    robot: Robot,
    x: float,
    y: float,
    theta: float,
    *,
    limits: MotionLimits = MotionLimits(),
    max_speed: float | None = None,
    dribbler: float = 0.0,
    kick: KickKind = KickKind.NONE,
    kick_speed: float = 0.0,
) -> Command:
    """Drive to (x, y) in our field frame and turn to ``theta``."""
    dx, dy = x - robot.x, y - robot.y
    distance = math.hypot(dx, dy)
    cap = limits.max_speed if max_speed is None else min(max_speed, limits.max_speed)
    speed = min(cap, limits.position_gain * distance, math.sqrt(2.0 * limits.max_brake * distance))
    vx, vy = (dx / distance * speed, dy / distance * speed) if distance > 1e-9 else (0.0, 0.0)
    omega = max(
        -limits.max_omega, min(limits.max_omega, limits.heading_gain * wrap_angle(theta - robot.theta))
    )
    forward, left = field_velocity_to_robot(vx, vy, robot.theta)
    return Command(
        robot.id,
        forward,
        left,
        omega,
        kick=kick,
        kick_speed=kick_speed if kick is not KickKind.NONE else 0.0,
        dribbler=dribbler,
    )

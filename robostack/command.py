"""``Command``: what the stack tells one robot for one tick, in the robot's own frame and SI units.

This is what a control law returns and what the radio adapter serialises (``firmware_proto`` is its wire
form; the decision layers never see that). The robot frame is the firmware's: ``vx`` forward (towards the
dribbler), ``vy`` to the left, ``omega`` counter-clockwise. ``field_velocity_to_robot`` turns a velocity in
our field frame into it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum


class KickKind(Enum):
    NONE = "none"
    FLAT = "flat"
    CHIP = "chip"


@dataclass(frozen=True, slots=True)
class Command:
    """One robot's command: velocities (m/s, rad/s, robot frame), kicker, dribbler 0..1, and the stop flag.

    ``stop`` means "brake to a standstill now" (HALT, stale vision, shutdown); a robot that hears it ignores
    the velocities.
    """

    robot_id: int
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    kick: KickKind = KickKind.NONE
    kick_speed: float = 0.0
    dribbler: float = 0.0
    stop: bool = False

    @classmethod
    def halt(cls, robot_id: int) -> Command:
        return cls(robot_id, stop=True)

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)


def field_velocity_to_robot(vx: float, vy: float, theta: float) -> tuple[float, float]:
    """A velocity in the field frame as the robot at heading ``theta`` sees it (forward, left)."""
    cos, sin = math.cos(theta), math.sin(theta)
    return (cos * vx + sin * vy, -sin * vx + cos * vy)


def robot_velocity_to_field(forward: float, left: float, theta: float) -> tuple[float, float]:
    """The inverse of ``field_velocity_to_robot``."""
    cos, sin = math.cos(theta), math.sin(theta)
    return (cos * forward - sin * left, sin * forward + cos * left)

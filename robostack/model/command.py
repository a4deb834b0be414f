"""``Command``: what the stack tells one robot for one tick, in the robot's own frame and SI units.

This is what a control law returns and what the radio adapter serialises (``firmware_proto`` is its wire
form; the decision layers never see that) and what the sim's motor and firmware models drive the robots
with. The robot frame is the firmware's: ``vx`` forward (towards the dribbler), ``vy`` to the left, ``omega``
counter-clockwise; :func:`robostack.model.world.field_velocity_to_robot` turns a velocity in our field frame
into it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from math import isfinite

from robostack.model.records import fast_init


class KickKind(Enum):
    """What the kicker does: nothing, a flat kick along the floor, or a chip over robots."""

    NONE = "none"
    FLAT = "flat"
    CHIP = "chip"


@fast_init
@dataclass(frozen=True, slots=True)
class Command:
    """One robot's command: velocities (m/s, rad/s, robot frame), kicker, dribbler 0..1, and the stop flag.

    ``kick_speed`` is the ball speed asked for (m/s; the 3-D launch speed for a chip); a robot keeps its kicker
    armed while this command is the active one and fires once when the ball touches the dribbler bar.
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

    def is_finite(self) -> bool:
        """Every number is finite (a command with a NaN or an infinity is refused downstream)."""
        return (
            isfinite(self.vx)
            and isfinite(self.vy)
            and isfinite(self.omega)
            and isfinite(self.kick_speed)
            and isfinite(self.dribbler)
        )


def chip_speed_for_distance(distance: float, chip_angle: float, gravity: float = 9.81) -> float:
    """The 3-D kick speed that makes a chip at ``chip_angle`` first land ``distance`` metres away (no drag).

    Radio protocols often command a chip by distance; the sim's firmware model converts with this, and a team
    aims its chips with it: d = v²·sin(2α)/g.
    """
    return math.sqrt(max(distance, 0.0) * gravity / math.sin(2.0 * chip_angle))

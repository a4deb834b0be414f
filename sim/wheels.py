"""Four omni wheels of an F180 robot: body velocity ↔ wheel ground speeds, for the simulation protocol's
``MoveWheelVelocity``.

The simulated robot is driven by a body velocity (``sim.motor``), not by wheels, so a wheel command is turned into
the body velocity it would give. The geometry follows the protocol's ``RobotWheelAngles``: each wheel sits
``distance`` from the centre at an angle measured **clockwise from forward**, and rolls along the tangent of that
circle. Sign convention (the protocol leaves it open): a positive wheel speed pushes the robot
**counter-clockwise** about its centre, so ``wheel = sin(α)·forward + cos(α)·left + distance·angular`` and four
equal positive speeds spin the robot CCW on the spot.

Four wheels over-determine three degrees of freedom; a set of speeds that no rigid motion gives (the wheels would
fight and slip) is read in the least-squares sense, which is the motion the wheels agree on best.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from robostack.config import check, setting
from robostack.errors import ConfigError

FRONT_ANGLE = math.radians(60.0)
"""Default front wheels: 60° from forward, i.e. 30° in front of the axle line, leaving room for the dribbler."""
BACK_ANGLE = math.radians(135.0)
"""Default back wheels: 135° from forward (45° behind the axle line), the common F180 layout."""

Wheels = tuple[float, float, float, float]
"""Ground speeds in the protocol's order: front_right, back_right, back_left, front_left (m/s)."""


@lru_cache(maxsize=16)
def _matrices(angles: Wheels, distance: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    alpha = np.array(angles, dtype=np.float64)
    forward = np.stack([np.sin(alpha), np.cos(alpha), np.full(4, distance)], axis=1)  # 4×3: body → wheels
    return forward, np.linalg.pinv(forward)  # 3×4: wheels → body, least squares


@dataclass(frozen=True, slots=True)
class WheelGeometry:
    """Where the four wheels sit (rad, clockwise from forward) and how far from the centre (m)."""

    front_right: float = FRONT_ANGLE
    back_right: float = BACK_ANGLE
    back_left: float = 2.0 * math.pi - BACK_ANGLE
    front_left: float = 2.0 * math.pi - FRONT_ANGLE
    distance: float = setting(0.08, above=0.0)

    def __post_init__(self) -> None:
        check(self)
        if np.linalg.matrix_rank(_matrices(self.angles, float(self.distance))[0]) < 3:
            raise ConfigError("WheelGeometry", "angles", "wheels that can drive every motion", self.angles)

    @property
    def angles(self) -> Wheels:
        return (self.front_right, self.back_right, self.back_left, self.front_left)

    def to_wheels(self, forward: float, left: float, angular: float) -> Wheels:
        """The wheel ground speeds (m/s) that drive the robot at this robot-frame velocity."""
        body_to_wheels, _ = _matrices(self.angles, float(self.distance))
        w = body_to_wheels @ np.array([forward, left, angular], dtype=np.float64)
        return (float(w[0]), float(w[1]), float(w[2]), float(w[3]))

    def to_body(self, wheels: Wheels) -> tuple[float, float, float]:
        """The robot-frame velocity (forward m/s, left m/s, angular rad/s) these wheel speeds give."""
        _, wheels_to_body = _matrices(self.angles, float(self.distance))
        v = wheels_to_body @ np.array(wheels, dtype=np.float64)
        return (float(v[0]), float(v[1]), float(v[2]))

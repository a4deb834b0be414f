"""An F180 robot's body: the pymunk shape, the dribbler zone at its flat front, and its kicker state.

The outline is the rules' cylinder of diameter ≤ 0.18 m seen from above, cut by the flat front where the
dribbler bar sits ``front_distance`` ahead of the centre: a convex polygon of the arc plus the chord. The body
is dynamic (2.5 kg); it moves only through its :class:`~sim.motor.Drive`.
"""

from __future__ import annotations

import math

import pymunk

from robostack.model import field_velocity_to_robot
from robostack.model.world import RobotKey
from sim.config import RobotConfig, WorldConfig
from sim.events import Kick
from sim.field import ALL_CATEGORIES, ROBOT_CATEGORY, ROBOT_TYPE
from sim.motor import Drive

ARC_VERTICES = 18


def f180_outline(config: RobotConfig, arc_vertices: int = ARC_VERTICES) -> list[tuple[float, float]]:
    """The robot's outline in its own frame (x forward), counter-clockwise: the arc behind, then the flat front."""
    cut = math.acos(config.front_distance / config.radius)  # half the angle the flat front removes
    span = 2.0 * math.pi - 2.0 * cut
    return [
        (
            config.radius * math.cos(cut + span * i / arc_vertices),
            config.radius * math.sin(cut + span * i / arc_vertices),
        )
        for i in range(arc_vertices + 1)
    ]


class SimRobot:
    """One robot on the simulated field: its body, drive, and the state of its kicker and dribbler."""

    def __init__(
        self,
        space: pymunk.Space,
        key: RobotKey,
        world: WorldConfig,
        pose: tuple[float, float, float],
    ) -> None:
        self.key = key
        self.config = config = world.robot
        outline = f180_outline(config)
        self.body = pymunk.Body(config.mass, pymunk.moment_for_poly(config.mass, outline))
        x, y, theta = pose
        self.body.position = (x, y)
        self.body.angle = theta
        self.shape = pymunk.Poly(self.body, outline)
        self.shape.elasticity = world.ball.robot_restitution
        self.shape.friction = config.friction
        self.shape.collision_type = ROBOT_TYPE
        self.shape.filter = pymunk.ShapeFilter(categories=ROBOT_CATEGORY, mask=ALL_CATEGORIES)
        space.add(self.body, self.shape)
        self.drive = Drive(space, self.body, world.motor, key[1], lead=1.0 / world.control_hz)
        self.recharged_at = 0.0  # sim time from which the kicker can fire again
        self.kick_spent = False  # the active command's kick has fired
        self.last_kick: Kick | None = None  # the kicker's latest firing (grSim's robot status reports it)

    def remove(self, space: pymunk.Space) -> None:
        self.drive.remove(space)
        space.remove(self.shape, self.body)

    def place(self, x: float, y: float, theta: float, *, vx: float, vy: float, omega: float) -> None:
        """Set the exact state (for scenarios); the drive keeps its command."""
        self.body.position = (x, y)
        self.body.angle = theta
        self.body.velocity = (vx, vy)
        self.body.angular_velocity = omega
        self.drive.control.position = (x, y)

    @property
    def pose(self) -> tuple[float, float, float]:
        """x, y (m) and angle (rad, not wrapped), read from the body now."""
        x, y = self.body.position
        return x, y, self.body.angle

    def in_front(
        self, x: float, y: float, ball_radius: float, tolerance: float, pose: tuple[float, float, float]
    ) -> bool:
        """Is a ball centred at (x, y) touching the dribbler bar, within ``tolerance`` metres in front of it?

        ``pose`` is this robot's (:attr:`pose`, or the same values from the world's batched read).
        """
        px, py, angle = pose
        lx, ly = field_velocity_to_robot(x - px, y - py, angle)
        front = self.config.front_distance + ball_radius
        return front - tolerance <= lx <= front + tolerance and abs(ly) <= self.config.dribbler_half_width

    def front_point(self, ball_radius: float) -> tuple[float, float]:
        """Where the centre of a held ball sits: on the heading, touching the bar (plus 1 mm so they do not overlap)."""
        reach = self.config.front_distance + ball_radius + 0.001
        px, py = self.body.position
        angle = self.body.angle
        return (px + reach * math.cos(angle), py + reach * math.sin(angle))

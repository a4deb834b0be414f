"""The 2.5-D ball: a planar pymunk body, plus a height the world integrates itself.

In the plane the ball is a frictionless circle (0.043 m, 0.046 kg) that bounces off walls and robots with the
configured restitution. Everything the carpet does is applied here once per physics step, not by pymunk damping,
so that it follows the SSL two-phase model (``FieldGeometry.ball_models``): the ball **slides** decelerating at
``acc_slide`` until its speed falls to ``k_switch`` × the speed it had when last struck, then **rolls** at
``acc_roll`` until it stops. A kick, a bounce off a wall or robot, or a landing strikes it anew.

In height the ball has ``z`` (its lowest point above the carpet) and ``vz``. A chip leaves the carpet, flies a
parabola under gravity, and bounces: ``vz`` is multiplied by ``-chip_damping_z``, the ground velocity by
``chip_damping_xy_first_hop`` (then ``…_other_hops``), until the rebound is slower than ``settle_speed`` and the
ball rolls. While it is higher than an obstacle it does not touch it: robots (``robot height``) and goal walls
(``goal_height``) drop out of its collision mask; the boundary walls never do, so the ball stays in the sim.
"""

from __future__ import annotations

import math

import pymunk

from robostack.model.world import FieldGeometry
from sim.config import BallConfig
from sim.field import (
    ALL_CATEGORIES,
    BALL_CATEGORY,
    BALL_TYPE,
    BOUNDARY_CATEGORY,
    GOAL_CATEGORY,
    ROBOT_CATEGORY,
)


class SimBall:
    """The ball's body, height, and friction phase."""

    def __init__(
        self, space: pymunk.Space, geometry: FieldGeometry, config: BallConfig, robot_height: float
    ) -> None:
        self.radius = geometry.ball_radius
        self.models = geometry.ball_models
        self.config = config
        self.body = pymunk.Body(config.mass, math.inf)  # no spin: the carpet model below owns the rotation
        self.shape = pymunk.Circle(self.body, self.radius)
        self.shape.elasticity = 1.0
        self.shape.friction = 0.0
        self.shape.collision_type = BALL_TYPE
        self._mask = ALL_CATEGORIES
        self.shape.filter = pymunk.ShapeFilter(categories=BALL_CATEGORY, mask=self._mask)
        space.add(self.body, self.shape)
        self._robot_height = robot_height
        self._goal_height = geometry.goal_height
        self.z = 0.0
        self.vz = 0.0
        self.sliding = True
        self.switch_speed = 0.0
        self.hops = 0
        self.struck = False  # a contact this step: restart the sliding phase from the speed after it

    def place(self, x: float, y: float, z: float, *, vx: float, vy: float, vz: float) -> None:
        self.body.position = (x, y)
        self.body.velocity = (vx, vy)
        self.z = max(0.0, z)
        self.vz = vz
        self.hops = 0
        self.strike(math.hypot(vx, vy))
        self._update_mask()

    def strike(self, speed: float) -> None:
        """Start a sliding phase from ``speed`` (after a kick, a bounce or a landing)."""
        self.sliding = True
        self.switch_speed = self.models.k_switch * speed
        self.struck = False

    def launch(self, vx: float, vy: float, vz: float) -> None:
        """A kick: the ball leaves the bar with this velocity (``vz`` > 0 for a chip)."""
        self.body.velocity = (vx, vy)
        self.vz = vz
        self.hops = 0
        self.strike(math.hypot(vx, vy))

    def after_step(self, dt: float) -> bool:
        """The carpet's and gravity's share of one physics step, after pymunk moved the ball in the plane.

        Returns whether the ball moved in this step (a ball at rest cannot cross a line).
        """
        if self.z > 0.0 or self.vz > 0.0:
            self._fly(dt)
            return True
        vx, vy = self.body.velocity
        if vx == 0.0 and vy == 0.0:
            return False
        speed = math.hypot(vx, vy)
        if self.struck:
            self.strike(speed)
        models = self.models
        if self.sliding:
            slowed = speed + models.acc_slide * dt
            if slowed <= self.switch_speed:  # the phase changes within this step: slide to it, roll the rest
                self.sliding = False
                slid = (self.switch_speed - speed) / models.acc_slide if speed > self.switch_speed else 0.0
                slowed = min(speed, self.switch_speed) + models.acc_roll * (dt - slid)
        else:
            slowed = speed + models.acc_roll * dt
        if slowed <= 0.0:
            self.body.velocity = (0.0, 0.0)
        else:
            factor = slowed / speed
            self.body.velocity = (vx * factor, vy * factor)
        return True

    def _fly(self, dt: float) -> None:
        g = self.config.gravity
        self.z += self.vz * dt - 0.5 * g * dt * dt
        self.vz -= g * dt
        if self.z <= 0.0:
            self.z = 0.0
            models = self.models
            damping_xy = (
                models.chip_damping_xy_first_hop if self.hops == 0 else models.chip_damping_xy_other_hops
            )
            self.hops += 1
            self.vz = -self.vz * models.chip_damping_z
            vx, vy = self.body.velocity
            self.body.velocity = (vx * damping_xy, vy * damping_xy)
            if self.vz < self.config.settle_speed:
                self.vz = 0.0
                self.strike(math.hypot(vx, vy) * damping_xy)
        self._update_mask()

    def _update_mask(self) -> None:
        mask = BALL_CATEGORY | BOUNDARY_CATEGORY
        if self.z < self._robot_height:
            mask |= ROBOT_CATEGORY
        if self.z < self._goal_height:
            mask |= GOAL_CATEGORY
        if mask != self._mask:
            self._mask = mask
            self.shape.filter = pymunk.ShapeFilter(categories=BALL_CATEGORY, mask=mask)

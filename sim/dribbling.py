"""Kicker and dribbler: how a robot's front acts on the ball.

Only robots whose active command arms the kicker or turns the dribbler on are looked at, once per physics step;
the rest cost nothing.

- **Kick.** An armed kicker fires once when the ball touches the dribbler bar (within ``zone_tolerance``) and
  the ball is no higher than its radius. A flat kick gives the ball ``kick_speed`` along the robot's heading,
  ground frame; a chip gives it ``kick_speed`` as 3-D speed at the elevation ``chip_angle``. Both are capped at
  the kicker's ``max_speed`` (the rules' 6.5 m/s). The kicker then recharges for ``recharge_time`` and stays
  spent until a new command arrives.
- **Dribble.** With the dribbler on, a ball that touches the bar slower than ``capture_speed`` relative to it is
  captured (read after the step, when pymunk has bounced it off the bar: a still bar catches balls coming at up
  to ≈ 2 × ``capture_speed``; docs/decisions.md, "Dribbler rule"): from then on it is re-placed against the bar
  every step and moves with the robot. It is lost when the bar would have to accelerate it backwards or sideways
  (braking, turning: centripetal and tangential terms included) harder than ``release_acceleration`` × dribbler
  setting, when the dribbler goes off, or on a kick.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from robostack.model.command import KickKind
from robostack.model.world import RobotKey
from sim.ball import SimBall
from sim.config import WorldConfig
from sim.events import Event, Kick
from sim.robot import SimRobot


class BallHandling:
    """The kickers and dribblers of all robots, and who touched the ball last."""

    def __init__(self, ball: SimBall, config: WorldConfig, dt: float) -> None:
        self._ball = ball
        self._kicker = config.kicker
        self._dribbler = config.dribbler
        self._dt = dt
        self._attentive: list[SimRobot] = []
        self._held_by: SimRobot | None = None
        self._previous = (0.0, 0.0, 0.0)  # the holder's vx, vy, omega one step ago
        self.last_touch: RobotKey | None = None

    @property
    def holder(self) -> RobotKey | None:
        return self._held_by.key if self._held_by is not None else None

    def refresh(self, robots: Iterable[SimRobot]) -> None:
        """Re-read which robots have their kicker armed or dribbler on (after commands changed)."""
        self._attentive = [
            robot
            for robot in robots
            if robot.drive.active.dribbler > 0.0
            or (robot.drive.active.kick is not KickKind.NONE and not robot.kick_spent)
            or robot is self._held_by
        ]

    def forget(self, robot: SimRobot) -> None:
        """``robot`` leaves the field."""
        if robot is self._held_by:
            self.release()
        self._attentive = [other for other in self._attentive if other is not robot]

    def release(self) -> None:
        self._held_by = None

    def after_step(self, time: float, events: list[Event]) -> None:
        if not self._attentive:
            return
        ball = self._ball
        bx, by = ball.body.position
        low = ball.z <= ball.radius
        for robot in self._attentive:
            command = robot.drive.active
            held = robot is self._held_by
            armed = (
                command.kick is not KickKind.NONE
                and not robot.kick_spent
                and time >= robot.recharged_at - 1e-9
            )
            if (armed and low) and (
                held or robot.in_front(bx, by, ball.radius, self._kicker.zone_tolerance, robot.pose)
            ):
                self._fire(robot, time, events)
                return
            if held:
                self._carry(robot)
            elif (
                command.dribbler > 0.0
                and self._held_by is None
                and low
                and robot.in_front(bx, by, ball.radius, self._dribbler.zone_tolerance, robot.pose)
                and self._slow_against_bar(robot)
            ):
                self._held_by = robot
                self.last_touch = robot.key
                body = robot.body
                self._previous = (body.velocity.x, body.velocity.y, body.angular_velocity)
                self._carry(robot)

    def _slow_against_bar(self, robot: SimRobot) -> bool:
        fx, fy = robot.front_point(self._ball.radius)
        vx, vy = robot.body.velocity_at_world_point((fx, fy))
        bvx, bvy = self._ball.body.velocity
        return math.hypot(bvx - vx, bvy - vy) < self._dribbler.capture_speed

    def _fire(self, robot: SimRobot, time: float, events: list[Event]) -> None:
        command, ball = robot.drive.active, self._ball
        speed = min(max(command.kick_speed, 0.0), self._kicker.max_speed)
        chip = command.kick is KickKind.CHIP
        elevation = self._kicker.chip_angle if chip else 0.0
        angle = robot.body.angle
        ground = speed * math.cos(elevation)
        self._held_by = None
        ball.body.position = robot.front_point(ball.radius)
        ball.z = 0.0
        ball.launch(ground * math.cos(angle), ground * math.sin(angle), speed * math.sin(elevation))
        robot.kick_spent = True
        robot.recharged_at = time + self._kicker.recharge_time
        self.last_touch = robot.key
        self._attentive = [other for other in self._attentive if other is not robot or command.dribbler > 0.0]
        robot.last_kick = Kick(time, robot.key[0], robot.key[1], speed, chip)
        events.append(robot.last_kick)

    def _carry(self, robot: SimRobot) -> None:
        body, ball = robot.body, self._ball
        (vx, vy), omega = body.velocity, body.angular_velocity
        pvx, pvy, pomega = self._previous
        self._previous = (vx, vy, omega)
        reach = robot.config.front_distance + ball.radius
        angle = body.angle
        c, s = math.cos(angle), math.sin(angle)
        ax, ay = (vx - pvx) / self._dt, (vy - pvy) / self._dt
        forward = c * ax + s * ay - omega * omega * reach  # the bar's acceleration in the robot frame
        left = -s * ax + c * ay + (omega - pomega) / self._dt * reach
        grip = self._dribbler.release_acceleration * min(1.0, robot.drive.active.dribbler)
        if grip <= 0.0 or math.hypot(max(0.0, -forward), left) > grip:
            self._held_by = None
            ball.strike(math.hypot(*ball.body.velocity))
            return
        fx, fy = robot.front_point(ball.radius)
        ball.body.position = (fx, fy)
        ball.body.velocity = (vx - omega * (fy - body.position.y), vy + omega * (fx - body.position.x))
        ball.z = 0.0
        ball.vz = 0.0

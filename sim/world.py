"""``SimWorld``: the simulated field's public API, in the SSL-Vision frame, metres and seconds.

The world is what the stack's sensors and actuators touch in the loopback: the camera model reads
:meth:`SimWorld.truth`, the firmware model calls :meth:`SimWorld.command` and :meth:`SimWorld.halt`, the
game-controller model drains :meth:`SimWorld.pop_events` and places the ball with :meth:`SimWorld.set_ball`.
It advances by whole fixed physics steps on its own clock; the same seed and the same calls give bit-identical
truth (pymunk is deterministic, and the only randomness is a ``numpy`` generator seeded here).
"""

from __future__ import annotations

import logging
import math
from collections import Counter

import numpy as np
import pymunk

from robostack.model import Command, FieldGeometry, TeamColor, wrap_angle
from robostack.model.rules import MAX_ROBOT_ID
from robostack.model.world import RobotKey
from sim.ball import SimBall
from sim.bodies import BodyReader, BodyState
from sim.config import WorldConfig
from sim.dribbling import BallHandling
from sim.errors import DuplicateRobotError, StateError, StepError, UnknownRobotError
from sim.events import Collision, Event, Kick, Touch
from sim.field import BALL_TYPE, ROBOT_TYPE, WALL_TYPE, LineJudge, add_walls
from sim.robot import SimRobot
from sim.truth import BallTruth, RobotTruth, Truth

_log = logging.getLogger(__name__)


def _finite(what: str, *values: float) -> None:
    if not all(math.isfinite(value) for value in values):
        raise StateError(f"{what} must be finite, got {values!r}")


COLLISION_SLOP_M = 0.0005
"""m: the overlap Chipmunk tolerates between touching shapes before it pushes them apart."""


class SimWorld:
    """The pymunk field with robots keyed by (``TeamColor``, id) and one ball."""

    def __init__(
        self,
        geometry: FieldGeometry,
        *,
        physics_hz: int = 500,
        seed: int = 0,
        config: WorldConfig | None = None,
    ) -> None:
        config = config or WorldConfig()
        if not isinstance(physics_hz, int) or physics_hz <= 0 or physics_hz % config.control_hz:
            raise StepError(
                f"physics_hz must be a positive multiple of control_hz {config.control_hz}, got {physics_hz!r}"
            )
        self.geometry = geometry
        self.config = config
        self.physics_hz = physics_hz
        self.dt = 1.0 / physics_hz
        self.dropped: Counter[str] = Counter()  # bad commands, by kind
        self._logged_at: dict[str, float] = {}
        self._control_every = physics_hz // config.control_hz
        self._rng = np.random.default_rng(seed)
        self._space = pymunk.Space()
        # Chipmunk's default slop (0.1) is meant for pixel units; in metres it would let a ball sink 10 cm
        # into a robot or a wall before being pushed out. Half a millimetre keeps contacts stable and honest.
        self._space.collision_slop = COLLISION_SLOP_M
        add_walls(self._space, geometry, config.wall_thickness, config.ball.wall_restitution)
        self._ball = SimBall(self._space, geometry, config.ball, config.robot.height)
        self._judge = LineJudge(geometry)
        self._robots: dict[RobotKey, SimRobot] = {}
        self._by_shape: dict[pymunk.Shape, RobotKey] = {}
        self._reader = BodyReader(self._space)
        # The robots in truth's order, each with its row in the reader's states (the ball's row is the last one):
        self._sorted: tuple[RobotKey, ...] = ()
        self._rows: dict[RobotKey, int] = {}
        self._aim_rows: list[tuple[SimRobot, int]] = []  # each robot, in drive order, and its row
        self._states: list[BodyState] | None = None  # the bodies as they are now; None: moved since the read
        self._truth: Truth | None = None
        self._track()
        self._handling = BallHandling(self._ball, config, self.dt)
        self._events: list[Event] = []
        self._step = 0
        self._next_control = 0
        self._next_due = math.inf
        self._space.on_collision(BALL_TYPE, ROBOT_TYPE, begin=self._ball_meets_robot)
        self._space.on_collision(BALL_TYPE, WALL_TYPE, begin=self._ball_meets_wall)
        self._space.on_collision(ROBOT_TYPE, ROBOT_TYPE, begin=self._robots_meet)

    # -- the clock ---------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """The sim clock, seconds: the number of physics steps taken / ``physics_hz`` (no drift)."""
        return self._step / self.physics_hz

    @property
    def steps(self) -> int:
        return self._step

    def step(self, dt: float) -> None:
        """Advance ``dt`` seconds, which must be a whole number of physics steps."""
        exact = dt * self.physics_hz
        steps = round(exact) if math.isfinite(exact) else -1
        if steps < 0 or abs(steps - exact) > 1e-6 * max(1.0, exact):
            raise StepError(f"dt must be a non-negative multiple of 1/{self.physics_hz} s, got {dt!r}")
        self._advance(steps)

    def step_to(self, t: float) -> None:
        """Advance to sim time ``t`` (rounded to the nearest physics step); never backwards."""
        target = round(t * self.physics_hz) if math.isfinite(t) else -1
        if target < self._step:
            raise StepError(f"cannot step back from {self.time} s to {t!r}")
        self._advance(target - self._step)

    # -- robots ------------------------------------------------------------------------------------------
    @property
    def robot_keys(self) -> tuple[RobotKey, ...]:
        return self._sorted

    def add_robot(self, color: TeamColor, robot_id: int, x: float, y: float, theta: float = 0.0) -> None:
        """Put a robot on the field, at rest, with its drive stopped."""
        _finite("a robot's pose", x, y, theta)
        key = (TeamColor(color), robot_id)
        if key in self._robots:
            raise DuplicateRobotError(f"robot {key[0].name} {robot_id} is already on the field")
        if not 0 <= robot_id <= MAX_ROBOT_ID or key[0] is TeamColor.UNKNOWN:
            raise UnknownRobotError(f"robots are YELLOW or BLUE with ids 0..{MAX_ROBOT_ID}, got {key!r}")
        robot = SimRobot(self._space, key, self.config, (x, y, theta))
        self._robots[key] = robot
        self._by_shape[robot.shape] = key
        self._track()

    def remove_robot(self, color: TeamColor, robot_id: int) -> None:
        robot = self._robot(color, robot_id)
        self._handling.forget(robot)
        del self._by_shape[robot.shape]
        del self._robots[robot.key]
        robot.remove(self._space)
        self._track()

    def set_robot(
        self,
        color: TeamColor,
        robot_id: int,
        x: float,
        y: float,
        theta: float,
        *,
        vx: float = 0.0,
        vy: float = 0.0,
        omega: float = 0.0,
    ) -> None:
        """Set a robot's exact state (field frame); its command, kicker and dribbler are untouched."""
        robot = self._robot(color, robot_id)
        _finite("a robot's state", x, y, theta, vx, vy, omega)
        robot.place(x, y, theta, vx=vx, vy=vy, omega=omega)
        self._space.reindex_shapes_for_body(robot.body)
        self._moved()

    def command(self, color: TeamColor, command: Command) -> None:
        """Send a robot-frame command to robot ``command.robot_id`` of ``color``; it takes effect after the motor
        latency. A ``stop`` command is :meth:`halt` (no latency); a non-finite one is dropped and counted."""
        robot = self._robot(color, command.robot_id)
        if command.stop:
            self.halt(color, command.robot_id)
            return
        if not command.is_finite():
            self._drop("non_finite_command", f"{robot.key}: {command}")
            return
        due = robot.drive.submit(command, self._step)
        self._next_due = min(self._next_due, due)

    def last_command(self, color: TeamColor, robot_id: int) -> Command:
        """The newest command sent to a robot, queued or active (standing still after :meth:`halt`): what a
        protocol whose unset fields mean "unchanged" builds the next command on."""
        drive = self._robot(color, robot_id).drive
        return drive.pending[-1][1] if drive.pending else drive.active

    def halt(self, color: TeamColor, robot_id: int) -> None:
        """Stop a robot now (the firmware's own stop, no latency): queued commands are dropped, it brakes at its
        acceleration limit, kicker and dribbler go off. The next :meth:`command` drives it again."""
        robot = self._robot(color, robot_id)
        robot.drive.halt()
        self._handling.refresh(self._robots.values())

    # -- the ball ----------------------------------------------------------------------------------------
    def set_ball(
        self, x: float, y: float, z: float = 0.0, *, vx: float = 0.0, vy: float = 0.0, vz: float = 0.0
    ) -> None:
        """Place the ball exactly (field frame); nobody touched it last, and play is live if it is in the field."""
        _finite("the ball's state", x, y, z, vx, vy, vz)
        self._handling.release()
        self._ball.place(x, y, z, vx=vx, vy=vy, vz=vz)
        self._space.reindex_shapes_for_body(self._ball.body)
        self._handling.last_touch = None
        self._judge.rearm(x, y)
        self._moved()

    @property
    def last_touch(self) -> RobotKey | None:
        """The robot that touched, kicked or held the ball last since it was placed (``None``: nobody)."""
        return self._handling.last_touch

    def ball_at_bar(self, color: TeamColor, robot_id: int) -> bool:
        """The robot's light barrier: is the ball at its dribbler bar, low enough to be kicked? (firmware feedback)"""
        robot, ball = self._robot(color, robot_id), self._ball
        if self._handling.holder == robot.key:
            return True
        if ball.z > ball.radius:
            return False
        states = self._body_states()
        x, y = states[-1][:2]
        pose = states[self._rows[robot.key]][:3]
        return robot.in_front(x, y, ball.radius, self.config.kicker.zone_tolerance, pose)

    def last_kick(self, color: TeamColor, robot_id: int) -> Kick | None:
        """The robot's latest kick (``None``: it never kicked): what grSim's robot status reports, without taking
        the event from :meth:`pop_events`, which belongs to the game controller."""
        return self._robot(color, robot_id).last_kick

    # -- what the rest of the sim reads --------------------------------------------------------------------
    def truth(self) -> Truth:
        """The field now; the same object until the bodies move (a step, a ``set_*``, a robot added or removed)."""
        if self._truth is None:
            states, holder = self._body_states(), self._handling.holder
            robots = tuple(
                [
                    RobotTruth(key[0], key[1], x, y, wrap_angle(angle), vx, vy, omega, key == holder)
                    for key, (x, y, angle, vx, vy, omega) in zip(self._sorted, states, strict=False)
                ]
            )
            bx, by, _, bvx, bvy, _ = states[-1]
            ball = self._ball
            self._truth = Truth(self.time, robots, BallTruth(bx, by, ball.z, bvx, bvy, ball.vz))
        return self._truth

    def pop_events(self) -> list[Event]:
        """Everything that happened since the last call, oldest first."""
        events, self._events = self._events, []
        return events

    # -- stepping ----------------------------------------------------------------------------------------
    def _advance(self, steps: int) -> None:
        end = self._step + steps
        space, ball, handling, judge, dt = self._space, self._ball, self._handling, self._judge, self.dt
        while self._step < end:
            now = self._step
            if now >= self._next_due:
                self._take_due(now)
            if now >= self._next_control:
                rng = self._rng if self.config.motor.slip_noise > 0.0 else None
                states = self._body_states()
                for robot, row in self._aim_rows:
                    robot.drive.aim(rng, states[row][2])
                self._next_control = now + self._control_every
            self._step = now + 1
            self._moved()
            space.step(dt)
            moved = ball.after_step(dt)
            time = self._step / self.physics_hz
            handling.after_step(time, self._events)
            if moved or handling.holder is not None:
                x, y = ball.body.position
                event = judge.judge(time, x, y, ball.z, handling.last_touch)
                if event is not None:
                    self._events.append(event)

    def _take_due(self, now: int) -> None:
        rng = self._rng if self.config.motor.slip_noise > 0.0 else None
        next_due = math.inf
        for robot, row in self._aim_rows:
            if robot.drive.take_due(now):
                robot.kick_spent = False
                robot.drive.aim(rng, self._body_states()[row][2])
            if robot.drive.pending:
                next_due = min(next_due, robot.drive.pending[0][0])
        self._next_due = next_due
        self._handling.refresh(self._robots.values())

    # -- batched reads of the bodies ---------------------------------------------------------------------
    def _track(self) -> None:
        """After a robot came or went: the reader's rows (robots in key order, then the ball) and the drives'."""
        self._sorted = tuple(sorted(self._robots))
        self._rows = {key: row for row, key in enumerate(self._sorted)}
        self._aim_rows = [(robot, self._rows[key]) for key, robot in self._robots.items()]
        self._reader.track([*(self._robots[key].body for key in self._sorted), self._ball.body])
        self._moved()

    def _moved(self) -> None:
        """The bodies moved (or may have): the next read goes to pymunk again. Every method that moves a body
        calls this; code that reaches into the bodies itself (``bench_sim``'s reference) must step after."""
        self._states = None
        self._truth = None

    def _body_states(self) -> list[BodyState]:
        """Every robot's state in key order, then the ball's: one batched read per physics step at most."""
        if self._states is None:
            self._states = self._reader.read()
        return self._states

    def _robot(self, color: TeamColor, robot_id: int) -> SimRobot:
        robot = self._robots.get((color, robot_id)) if color.__class__ is TeamColor else None
        if robot is not None:  # the common case, without the enum call that checks the colour
            return robot
        try:
            return self._robots[(TeamColor(color), robot_id)]
        except (KeyError, ValueError) as error:
            raise UnknownRobotError(f"no robot {color!r} {robot_id!r} on the field") from error

    def _drop(self, kind: str, detail: str) -> None:
        """Count a bad input and log it at most once per sim second per kind."""
        self.dropped[kind] += 1
        if self.time - self._logged_at.get(kind, -math.inf) >= 1.0:
            self._logged_at[kind] = self.time
            _log.warning("dropped %s (%d so far): %s", kind, self.dropped[kind], detail)

    # -- collision callbacks (pymunk calls these inside space.step) ---------------------------------------
    def _ball_meets_robot(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        for shape in arbiter.shapes:
            key = self._by_shape.get(shape)
            if key is not None:
                self._handling.last_touch = key
                self._events.append(Touch(self.time, key[0], key[1]))
        self._ball.struck = True

    def _ball_meets_wall(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        self._ball.struck = True

    def _robots_meet(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        a, b = (self._by_shape[shape] for shape in arbiter.shapes)
        (ax, ay), (bx, by) = self._robots[a].body.position, self._robots[b].body.position
        self._events.append(Collision(self.time, min(a, b), max(a, b), (ax + bx) / 2.0, (ay + by) / 2.0))

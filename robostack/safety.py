"""The safety layer: whatever the policy says, the rules and the state of the inputs win.

It sits between the policy and the radio:

* HALT, stale vision (no camera frame for ``stale_vision_s``) or no game state yet: every robot gets a stop
  command, including robots the policy said nothing about.
* A speed limit (STOP: 1.5 m/s, less a margin for tracking error) scales the commanded velocity down.
* A ball distance (STOP, the other team's set piece): a robot closer to the ball than the distance may not
  move towards it, backs away from it at least at ``retreat_speed``, and its kicker and dribbler are off;
  outside it, a robot closes on the ball no faster than it can still halt at the distance, reacting after
  ``reaction_time`` and braking at ``approach_deceleration`` — so it stops at the distance instead of
  braking through it. A ball rolling at the robot counts towards the closing speed. Robots exempt from it
  (our kicker at our set piece) are named by the caller.

The safety layer adds motion only in that one case, away from the ball. Everything here is a pure function of
its arguments; the caller passes the clock reading.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

from robostack.config import check, setting
from robostack.model import Command, KickKind, field_velocity_to_robot, robot_velocity_to_field
from robostack.model.game import GamePhase, GameState
from robostack.model.world import Robot, WorldState


@dataclass(frozen=True, slots=True)
class SafetyConfig:
    """Margins under the rules' limits, because the referee measures with its own tracker.

    Attributes:
        speed_margin: fraction of a speed limit kept in reserve (1.5 m/s → 1.35 m/s at 0.1).
        distance_margin: metres added to a ball distance.
        stale_vision_s: seconds without a camera frame the tracker used after which every robot stops.
        retreat_speed: m/s at which a robot inside a ball distance at least backs away.
        approach_deceleration: m/s², the braking the approach to a ball distance counts on: the motion law's
            ``max_brake``, under what the robots can do (the sim's motor model: 4 m/s²).
        reaction_time: s from a camera frame to the wheels answering a new command (about 35 ms of vision, a
            control tick, the motor's latency and the drive's lag); the robot keeps closing in meanwhile.
    """

    speed_margin: float = setting(0.1, minimum=0.0, below=1.0)
    distance_margin: float = setting(0.1, minimum=0.0)
    stale_vision_s: float = setting(0.1, above=0.0)
    retreat_speed: float = setting(0.5, minimum=0.0)
    approach_deceleration: float = setting(3.0, above=0.0)
    reaction_time: float = setting(0.1, minimum=0.0)

    def __post_init__(self) -> None:
        check(self)


def enforce(
    commands: Sequence[Command],
    robot_ids: Iterable[int],
    world: WorldState | None,
    game: GameState | None,
    *,
    vision_age: float,
    exempt: frozenset[int] = frozenset(),
    config: SafetyConfig = SafetyConfig(),
) -> list[Command]:
    """The commands as the rules and the inputs allow them, one for every id in ``robot_ids``.

    Args:
        commands: what the policy asked for (robots it left out get a stop command).
        robot_ids: every robot of ours that must receive a command this tick.
        world, game: the tracked world and the game state, or ``None`` when not (yet) known.
        vision_age: seconds since the last camera frame.
        exempt: robots to which the ball distance does not apply (our kicker at our set piece).
    """
    by_id = {command.robot_id: command for command in commands}
    ids = sorted(set(robot_ids) | set(by_id))
    if world is None or game is None or game.phase is GamePhase.HALT or vision_age > config.stale_vision_s:
        return [Command.halt(robot_id) for robot_id in ids]
    speed_limit = game.max_speed * (1.0 - config.speed_margin)
    distance = game.ball_distance + config.distance_margin if game.ball_distance > 0.0 else 0.0
    robots = {robot.id: robot for robot in world.ours}
    safe = []
    for robot_id in ids:
        command = by_id.get(robot_id, Command.halt(robot_id))
        robot = robots.get(robot_id)
        if not command.stop and robot is not None:
            if distance > 0.0 and robot_id not in exempt and world.ball is not None:
                ball = world.ball
                command = _keep_off_ball(
                    command,
                    robot,
                    (ball.x, ball.y, ball.vx, ball.vy),
                    distance=distance,
                    limit=speed_limit,
                    config=config,
                )
            command = _cap_speed(command, speed_limit)
        safe.append(command)
    return safe


def _cap_speed(command: Command, limit: float) -> Command:
    speed = command.speed
    if math.isinf(limit) or speed <= limit:
        return command
    scale = limit / speed if speed > 0.0 else 0.0
    return replace(command, vx=command.vx * scale, vy=command.vy * scale)


def _keep_off_ball(
    command: Command,
    robot: Robot,
    ball: tuple[float, float, float, float],
    *,
    distance: float,
    limit: float,
    config: SafetyConfig,
) -> Command:
    """Inside ``distance`` of the ball (x, y, vx, vy): no motion towards it, backing away at ``retreat_speed`` or
    more (within the speed ``limit``: the sideways part gives way first), no kicking and no dribbling. Outside
    it: closing on it no faster than :func:`_closing_limit` allows. Both count a ball rolling at the robot."""
    dx, dy = ball[0] - robot.x, ball[1] - robot.y
    gap = math.hypot(dx, dy)
    inside = gap < distance
    if inside:
        command = replace(command, kick=KickKind.NONE, kick_speed=0.0, dribbler=0.0)
    if gap == 0.0:
        return command
    ux, uy = dx / gap, dy / gap  # towards the ball
    rolling_at_us = max(0.0, -(ball[2] * ux + ball[3] * uy))  # a ball rolling away gives no licence to follow
    least_away = (config.retreat_speed if inside else -_closing_limit(gap - distance, config)) + rolling_at_us
    vx, vy = robot_velocity_to_field(command.vx, command.vy, robot.theta)
    away = -(vx * ux + vy * uy)
    if away >= least_away and (not inside or math.hypot(vx, vy) <= limit):
        return command  # backing away fast enough, or approaching slowly enough (the cap comes after)
    sideways_x, sideways_y = vx + away * ux, vy + away * uy
    away = min(max(away, least_away), limit)
    sideways = math.hypot(sideways_x, sideways_y)
    room = math.sqrt(max(0.0, limit * limit - away * away)) if math.isfinite(limit) else math.inf
    if sideways > room:
        sideways_x, sideways_y = sideways_x * room / sideways, sideways_y * room / sideways
    vx, vy = sideways_x - away * ux, sideways_y - away * uy
    forward, left = field_velocity_to_robot(vx, vy, robot.theta)
    return replace(command, vx=forward, vy=left)


def _closing_limit(room: float, config: SafetyConfig) -> float:
    """m/s: the fastest closing speed from which a robot ``room`` m short of a ball distance still halts before
    it: ``v·t + v²/(2·a)`` ≤ ``room``, with ``t`` the ``reaction_time`` and ``a`` the ``approach_deceleration``."""
    a, t = config.approach_deceleration, config.reaction_time
    return a * (math.sqrt(t * t + 2.0 * room / a) - t)

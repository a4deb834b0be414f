"""The safety layer: whatever the policy says, the rules and the state of the inputs win.

It sits between the policy and the radio:

* HALT, stale vision (no camera frame for ``stale_vision_s``) or no game state yet: every robot gets a stop
  command, including robots the policy said nothing about.
* A speed limit (STOP: 1.5 m/s, less a margin for tracking error) scales the commanded velocity down.
* A ball distance (STOP, the other team's set piece): a robot closer to the ball than the distance may not
  move towards it, backs away from it at least at ``retreat_speed``, and its kicker and dribbler are off;
  outside it, a robot closes on the ball no faster than it can still halt at the distance, reacting after
  ``reaction_time`` and braking at ``approach_deceleration`` — so it stops at the distance instead of
  braking through it. A ball rolling at the robot counts towards the closing speed; one rolling at it faster
  than it backs away makes it step out of the ball's path instead (to the side with room on the field),
  except once their kick may be taken (then a fast ball is their kick). A robot never backs into a goal or
  off the field: it turns aside from such a direction.
* At their ball placement the distance is kept from the whole line between the ball and its target (the rules'
  stadium), as from a ball at the line's point nearest the robot.
* The distance grows with the tracker's uncertainty (:func:`distance_margin`): the referee measures the truth,
  we measure with noise.
* At a set piece of ours one robot may approach the ball (:func:`exempt_robot`): the team *nominates* it, this
  layer decides — at most one, and only while the set piece is ours.

The safety layer adds motion only away from the ball, or across a fast ball's path when it steps out of it
(that step may close on the ball for a moment: the ball is coming anyway). Everything here is a pure function
of its arguments; the caller passes the clock reading.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

from robostack.config import check, setting
from robostack.errors import ConfigError
from robostack.model import Command, KickKind, field_velocity_to_robot, robot_velocity_to_field
from robostack.model.game import GamePhase, GameState
from robostack.model.rules import STOP_MAX_SPEED
from robostack.model.world import Ball, FieldGeometry, Robot, Side, WorldState

SET_PIECES = frozenset(
    {
        GamePhase.PREPARE_KICKOFF,
        GamePhase.KICKOFF,
        GamePhase.PREPARE_PENALTY,
        GamePhase.PENALTY,
        GamePhase.FREE_KICK,
        GamePhase.BALL_PLACEMENT,
    }
)
"""Phases whose taker (``side`` ours) may approach the ball; never STOP, HALT, a timeout or running play."""

_TURNS = tuple(math.radians(degrees) for degrees in (30.0, 60.0))  # tried off a blocked retreat, each way
_SLIDE_TOWARDS = math.sin(
    math.radians(15.0)
)  # a wall may be slid along if it leads at most this much ballwards


@dataclass(frozen=True, slots=True)
class SafetyConfig:
    """Margins under the rules' limits, because the referee measures with its own tracker.

    Attributes:
        speed_margin: fraction of a speed limit kept in reserve (1.5 m/s → 1.35 m/s at 0.1).
        distance_margin: metres added to a ball distance at least (the floor under the uncertainty's margin).
        uncertainty_sigmas: the margin is at least this many standard deviations of the robot-to-ball gap (the
            tracker's ``position_sigma`` of robot and ball, combined).
        max_distance_margin: metres added at most, however unsure the tracker is (a ball unseen for a second).
        stale_vision_s: seconds without a camera frame the tracker used after which every robot stops.
        retreat_speed: m/s at which a robot inside a ball distance at least backs away.
        approach_deceleration: m/s², the braking the approach to a ball distance counts on: the motion law's
            ``max_brake``, under what the robots can do (the sim's motor model: 4 m/s²).
        reaction_time: s from a camera frame to the wheels answering a new command (about 35 ms of vision, a
            control tick, the motor's latency and the drive's lag); the robot keeps closing in meanwhile.
        path_horizon: s of a rolling ball's path that a robot steps out of (the ball's speed times this, ahead
            of it).
    """

    speed_margin: float = setting(0.1, minimum=0.0, below=1.0)
    distance_margin: float = setting(0.1, minimum=0.0)
    uncertainty_sigmas: float = setting(3.0, minimum=0.0)
    max_distance_margin: float = setting(0.4, minimum=0.0)
    stale_vision_s: float = setting(0.1, above=0.0)
    retreat_speed: float = setting(0.5, minimum=0.0)
    approach_deceleration: float = setting(3.0, above=0.0)
    reaction_time: float = setting(0.1, minimum=0.0)
    path_horizon: float = setting(1.0, minimum=0.0)

    def __post_init__(self) -> None:
        check(self)
        if self.max_distance_margin < self.distance_margin:
            raise ConfigError(
                "SafetyConfig",
                "max_distance_margin",
                f"at least distance_margin {self.distance_margin}",
                self.max_distance_margin,
            )


def distance_margin(robot: Robot, ball: Ball, config: SafetyConfig = SafetyConfig()) -> float:
    """Metres added to a ball distance for this robot: ``uncertainty_sigmas`` standard deviations of the gap
    between the robot's and the ball's tracked centres (σ = √(σ_robot² + σ_ball²)), no less than
    ``distance_margin`` and no more than ``max_distance_margin`` (also when an uncertainty is not a number)."""
    sigma = math.hypot(robot.position_sigma, ball.position_sigma)
    if not math.isfinite(sigma):
        return config.max_distance_margin
    return min(max(config.distance_margin, config.uncertainty_sigmas * sigma), config.max_distance_margin)


def exempt_robot(nominated: Iterable[int], world: WorldState, game: GameState) -> int | None:
    """The one robot that may approach the ball now: of the team's ``nominated`` robots that vision sees, the
    one nearest the ball (ties to the lower id), and only during a set piece of ours (:data:`SET_PIECES`,
    ``side`` ours). ``None`` otherwise — STOP, HALT, their set pieces, no ball, nobody nominated."""
    ball = world.ball
    if game.side is not Side.US or game.phase not in SET_PIECES or ball is None:
        return None
    wanted = set(nominated)
    candidates = [robot for robot in world.ours if robot.id in wanted]
    if not candidates:
        return None
    return min(candidates, key=lambda robot: (robot.distance_to(ball.x, ball.y), robot.id)).id


def enforce(
    commands: Sequence[Command],
    robot_ids: Iterable[int],
    world: WorldState | None,
    game: GameState | None,
    *,
    vision_age: float,
    nominated: Iterable[int] = (),
    config: SafetyConfig = SafetyConfig(),
) -> list[Command]:
    """The commands as the rules and the inputs allow them, one for every id in ``robot_ids``.

    Args:
        commands: what the policy asked for (robots it left out get a stop command).
        robot_ids: every robot of ours that must receive a command this tick.
        world, game: the tracked world and the game state, or ``None`` when not (yet) known.
        vision_age: seconds since the last camera frame.
        nominated: robots the team would have approach the ball at a set piece of ours; at most one of them
            is let through (:func:`exempt_robot`).
    """
    by_id = {command.robot_id: command for command in commands}
    ids = sorted(set(robot_ids) | set(by_id))
    if world is None or game is None or game.phase is GamePhase.HALT or vision_age > config.stale_vision_s:
        return [Command.halt(robot_id) for robot_id in ids]
    speed_limit = game.max_speed * (1.0 - config.speed_margin)
    exempt = exempt_robot(nominated, world, game)
    robots = {robot.id: robot for robot in world.ours}
    ball = world.ball
    safe = []
    # their placement: the distance is kept off the whole line from the ball to this target
    placing = game.phase is GamePhase.BALL_PLACEMENT and game.side is not Side.US
    target = game.ball_placement_target if placing else None
    for robot_id in ids:
        command = by_id.get(robot_id, Command.halt(robot_id))
        robot = robots.get(robot_id)
        if not command.stop and robot is not None:
            if game.ball_distance > 0.0 and robot_id != exempt and ball is not None:
                keep_off = ball if target is None else _nearest_on_path(robot, ball, target)
                command = _keep_off_ball(
                    command,
                    robot,
                    keep_off,
                    distance=game.ball_distance + distance_margin(robot, ball, config),
                    limit=speed_limit,
                    config=config,
                    geometry=world.geometry,
                    step_aside=not game.ready,
                )
            command = _cap_speed(command, speed_limit)
        safe.append(command)
    return safe


def _nearest_on_path(robot: Robot, ball: Ball, target: tuple[float, float]) -> Ball:
    """The ball as it would be at the point of its placement path (the segment from it to ``target``) nearest
    the robot: the rules keep the other team 0.5 m off that whole segment (a stadium), so the distance, the
    retreat and the approach limit are taken from there. Its velocity is the ball's (carried along the path,
    it closes on nobody beside it)."""
    tx, ty = target
    dx, dy = tx - ball.x, ty - ball.y
    length2 = dx * dx + dy * dy
    if not (math.isfinite(length2) and length2 > 0.0):
        return ball
    along = ((robot.x - ball.x) * dx + (robot.y - ball.y) * dy) / length2
    if along <= 0.0:
        return ball
    along = min(along, 1.0)
    return replace(ball, x=ball.x + along * dx, y=ball.y + along * dy)


def _cap_speed(command: Command, limit: float) -> Command:
    speed = command.speed
    if math.isinf(limit) or speed <= limit:
        return command
    scale = limit / speed if speed > 0.0 else 0.0
    return replace(command, vx=command.vx * scale, vy=command.vy * scale)


def _keep_off_ball(
    command: Command,
    robot: Robot,
    ball: Ball,
    *,
    distance: float,
    limit: float,
    config: SafetyConfig,
    geometry: FieldGeometry,
    step_aside: bool,
) -> Command:
    """Inside ``distance`` of the ball: no motion towards it, backing away at ``retreat_speed`` or more (within
    the speed ``limit``: the sideways part gives way first), no kicking and no dribbling. Outside it: closing
    on it no faster than :func:`_closing_limit` allows. Both count a ball rolling at the robot; with
    ``step_aside``, a ball rolling at it faster than ``retreat_speed`` is stepped aside from instead
    (:func:`_step_aside`). Not at their kickoff, free kick or penalty once given (``GameState.ready``): a
    ball rolling fast then is their kick, taken, and play runs as soon as the game state sees it move — a
    defender must not dodge it."""
    dx, dy = ball.x - robot.x, ball.y - robot.y
    gap = math.hypot(dx, dy)
    inside = gap < distance
    if inside:
        command = replace(command, kick=KickKind.NONE, kick_speed=0.0, dribbler=0.0)
    if gap == 0.0:
        return command
    aside = (
        _step_aside(robot, ball, distance=distance, limit=limit, config=config, geometry=geometry)
        if step_aside
        else None
    )
    if aside is not None:
        (nx, ny), least = aside
        return _at_least(command, robot, (nx, ny), least, limit, strict=True, keep_rest=(ball.vx, ball.vy))
    ux, uy = dx / gap, dy / gap  # towards the ball
    rolling_at_us = max(0.0, -(ball.vx * ux + ball.vy * uy))  # a ball rolling away gives no licence to follow
    least_away = (config.retreat_speed if inside else -_closing_limit(gap - distance, config)) + rolling_at_us
    away = (-ux, -uy)
    if least_away > 0.0:  # motion away is forced: not into a goal or off the field
        need = max(0.1, distance - gap)
        turned, least_away, room = _clear_retreat(
            robot, away, least_away, need=need, limit=limit, geometry=geometry
        )
        if (
            turned != away or not room
        ):  # the rest of the motion may not close on the ball (nor slide, boxed in)
            if least_away == 0.0:
                command = replace(command, vx=0.0, vy=0.0)
            rest = away if room else (0.0, 0.0)
            return _at_least(command, robot, turned, least_away, limit, strict=True, keep_rest=rest)
    return _at_least(command, robot, away, least_away, limit, strict=inside)


def _at_least(
    command: Command,
    robot: Robot,
    direction: tuple[float, float],
    least: float,
    limit: float,
    *,
    strict: bool,
    keep_rest: tuple[float, float] | None = None,
) -> Command:
    """The command with at least ``least`` m/s along the field-frame unit ``direction`` (negative: at most
    that much against it), the rest of its motion giving way to stay within ``limit``; unchanged when it
    already complies (and, ``strict``, is within the limit). ``keep_rest``: keep the rest only if it goes
    along this vector (a rolling ball's velocity: never meet the ball along its path; away from the ball; the
    zero vector: none of it)."""
    ax, ay = direction
    vx, vy = robot_velocity_to_field(command.vx, command.vy, robot.theta)
    along = vx * ax + vy * ay
    if keep_rest is None and along >= least and (not strict or math.hypot(vx, vy) <= limit):
        return command  # moving away fast enough, or approaching slowly enough (the cap comes after)
    rest_x, rest_y = vx - along * ax, vy - along * ay
    if keep_rest is not None and rest_x * keep_rest[0] + rest_y * keep_rest[1] <= 0.0:
        rest_x = rest_y = 0.0
    along = min(max(along, least), limit)
    rest = math.hypot(rest_x, rest_y)
    room = math.sqrt(max(0.0, limit * limit - along * along)) if math.isfinite(limit) else math.inf
    if rest > room:
        rest_x, rest_y = rest_x * room / rest, rest_y * room / rest
    vx, vy = rest_x + along * ax, rest_y + along * ay
    forward, left = field_velocity_to_robot(vx, vy, robot.theta)
    return replace(command, vx=forward, vy=left)


def _step_aside(
    robot: Robot, ball: Ball, *, distance: float, limit: float, config: SafetyConfig, geometry: FieldGeometry
) -> tuple[tuple[float, float], float] | None:
    """A ball rolling at the robot faster than it backs away, the robot within ``distance`` of the ball's path
    over the next ``path_horizon``: (the unit sideways out of the path, the speed that clears it before the
    ball arrives, within ``limit``). Backing away along the path would only run from the ball — into a goal or
    a wall, as a keeper did. The side is the robot's own unless it lacks the room there; on the path itself,
    the side with more room (left on a tie); never faster than STOP's 1.5 m/s, even where no speed limit
    applies. ``None`` when the robot is not in the way."""
    speed = ball.speed
    if speed <= config.retreat_speed or not math.isfinite(speed):
        return None
    bx, by = ball.vx / speed, ball.vy / speed
    px, py = robot.x - ball.x, robot.y - ball.y
    ahead = px * bx + py * by
    offset = bx * py - by * px  # > 0: the robot is left of the path
    if not 0.0 < ahead <= speed * config.path_horizon + distance or abs(offset) >= distance:
        return None
    need = distance - abs(offset)
    left, right = (-by, bx), (by, -bx)
    room_left, room_right = _room(robot, left, geometry), _room(robot, right, geometry)
    if abs(offset) < 1e-3:
        side = left if room_left >= room_right else right
    elif offset > 0.0:
        side = left if room_left >= need or room_left >= room_right else right
    else:
        side = right if room_right >= need or room_right >= room_left else left
    arrives_in = max(0.0, ahead - distance) / speed
    fastest = min(limit, STOP_MAX_SPEED)  # motion safety adds is never faster than STOP allows, limit or none
    least = fastest if arrives_in == 0.0 else min(fastest, max(config.retreat_speed, need / arrives_in))
    return side, least


def _clear_retreat(
    robot: Robot,
    away: tuple[float, float],
    least: float,
    *,
    need: float,
    limit: float,
    geometry: FieldGeometry,
) -> tuple[tuple[float, float], float, bool]:
    """The retreat straight ``away`` at ``least`` m/s unless it has less than ``need`` m of room (a goal, the
    field's wall behind the robot); then the first direction turned 30° or 60° off it that has the room, at
    ``least / cos`` so that the gap still grows as fast (within ``limit``); else straight sideways, the way
    with more room, if that has the room (along a goal line out of the goal's mouth, along a wall); else the
    direction of those that gains the most before the wall, and none at all (hold, speed 0) when nothing
    gains a centimetre. The flag: whether a way with the room was found; without one, the robot must not
    slide along a wall either (in a corner that only leads past the ball)."""
    if _room(robot, away, geometry) >= need:
        return away, least, True
    best, best_gain = (away, least), _room(robot, away, geometry)
    for turn in _TURNS:
        cos, sin = math.cos(turn), math.sin(turn)
        turned = [(away[0] * cos - s * away[1] * sin, s * away[0] * sin + away[1] * cos) for s in (1.0, -1.0)]
        direction, room = max(((d, _room(robot, d, geometry)) for d in turned), key=lambda pair: pair[1])
        speed = min(least / cos, max(least, limit))
        if room * cos >= need:
            return direction, speed, True
        if room * cos > best_gain:
            best, best_gain = (direction, speed), room * cos
    sideways = [(-away[1], away[0]), (away[1], -away[0])]
    direction, room = max(
        ((d, _sliding_room(robot, d, away, geometry)) for d in sideways), key=lambda pair: pair[1]
    )
    if room >= need:
        return direction, least, True
    return (*best, False) if best_gain >= 0.01 else (best[0], 0.0, False)


def _sliding_room(
    robot: Robot, direction: tuple[float, float], away: tuple[float, float], geometry: FieldGeometry
) -> float:
    """:func:`_room`, or more if the robot can slide along a wall: along the direction's main axis, unless that
    axis leads more than 15° towards the ball (``away`` is the unit from the ball to the robot: in a corner,
    sliding leads past the ball). Against a wall a sideways direction a hair into it has almost no room of
    its own, yet the robot slides on."""
    dx, dy = direction
    axis = (math.copysign(1.0, dx), 0.0) if abs(dx) >= abs(dy) else (0.0, math.copysign(1.0, dy))
    own = _room(robot, direction, geometry)
    if -(axis[0] * away[0] + axis[1] * away[1]) > _SLIDE_TOWARDS:
        return own
    return max(own, _room(robot, axis, geometry))


def _room(robot: Robot, direction: tuple[float, float], geometry: FieldGeometry) -> float:
    """Metres the robot's centre can travel along the unit ``direction`` before its body meets the wall around
    the run-off, or its centre crosses a goal line into a goal (m; 0 when it is already in a goal and the
    direction leads deeper)."""
    dx, dy = direction
    radius = geometry.max_robot_radius
    x_wall = geometry.half_length + geometry.boundary_width_goal_line - radius
    y_wall = geometry.half_width + geometry.boundary_width - radius
    room = math.inf
    if dx != 0.0:
        room = min(room, ((x_wall if dx > 0.0 else -x_wall) - robot.x) / dx)
    if dy != 0.0:
        room = min(room, ((y_wall if dy > 0.0 else -y_wall) - robot.y) / dy)
    mouth = geometry.goal_width / 2.0 + radius
    if dx != 0.0:
        line = geometry.half_length if dx > 0.0 else -geometry.half_length
        if abs(robot.x) >= geometry.half_length and robot.x * dx > 0.0 and abs(robot.y) < mouth:
            return 0.0  # in the goal already: deeper is no way out
        to_line = (line - robot.x) / dx
        if 0.0 <= to_line < room and abs(robot.y + dy * to_line) < mouth:
            room = to_line
    return max(0.0, room)


def _closing_limit(room: float, config: SafetyConfig) -> float:
    """m/s: the fastest closing speed from which a robot ``room`` m short of a ball distance still halts before
    it: ``v·t + v²/(2·a)`` ≤ ``room``, with ``t`` the ``reaction_time`` and ``a`` the ``approach_deceleration``."""
    a, t = config.approach_deceleration, config.reaction_time
    return a * (math.sqrt(t * t + 2.0 * room / a) - t)

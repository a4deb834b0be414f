"""A scripted team: a plain, conventional role-assignment team, what drives both sides of a simulated match today.

Roles are assigned every tick, as most SSL teams' first AI does:

* **keeper** — our goalkeeper id from the referee (else our lowest id): on the goal line, between ball and
  goal centre, facing the ball;
* **attacker** — the field robot nearest the ball: gets behind the ball on the line from the ball to their
  goal centre, then drives through it with the dribbler on and the kicker armed (a flat kick fires when the
  ball touches the bar, as on a real robot);
* **the others** — formation spots in our half, facing the ball.

Set pieces: at STOP and at the other team's restarts everyone keeps clear of the ball (the safety layer
enforces the distance anyway, this team simply does not try); at a kickoff everyone stays in our half and
outside the centre circle, and our kicker waits behind the ball; at our kickoff, free kick or penalty the
attacker kicks. Ball placement of ours: the attacker dribbles the ball to the target and backs off. Everything
is in our frame (we attack +x) and only reads the ``WorldState`` and ``GameState``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from robostack.config import check, setting
from robostack.model.command import Command, KickKind
from robostack.model.game import GamePhase, GameState
from robostack.model.rules import MAX_BALL_SPEED
from robostack.model.world import Ball, Robot, Side, WorldState, wrap_angle
from robostack.soccer.motion import MotionLimits, heading_to, move_to
from robostack.soccer.team import TeamDecision

# Formation spots as fractions of (half length, half width), filled in order.
_SPOTS = ((-0.35, 0.0), (-0.55, 0.45), (-0.55, -0.45), (-0.15, 0.6), (-0.15, -0.6), (-0.75, 0.0),
          (-0.3, 0.85), (-0.3, -0.85), (-0.6, 0.75), (-0.6, -0.75))  # fmt: skip


@dataclass(frozen=True, slots=True)
class ScriptedTeamConfig:
    kick_speed: float = setting(5.0, above=0.0, maximum=MAX_BALL_SPEED)
    """m/s: the attacker's flat kicks (the rules cap the ball at 6.5 m/s)."""
    behind_ball: float = setting(0.22, above=0.0)
    """m: where the attacker lines up behind the ball before driving through it."""
    clearance: float = setting(0.8, minimum=0.0)
    """m: how far from the ball robots wait when they may not touch it."""
    limits: MotionLimits = field(default_factory=MotionLimits)

    def __post_init__(self) -> None:
        check(self)


class ScriptedTeam:
    """A role-assignment baseline team; see the module docstring."""

    def __init__(self, config: ScriptedTeamConfig = ScriptedTeamConfig()) -> None:
        self.config = config

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        robots = sorted(world.ours, key=lambda robot: robot.id)
        if not robots or game.phase is GamePhase.HALT:
            return TeamDecision(tuple(Command.halt(robot.id) for robot in robots))
        keeper = _keeper(robots, game)
        field = [robot for robot in robots if robot is not keeper]
        ball = world.ball
        commands: list[Command] = []
        exempt: frozenset[int] = frozenset()
        if keeper is not None:
            commands.append(self._keep(keeper, world, ball))
        if ball is None:
            commands += [self._spot(robot, index, world, None) for index, robot in enumerate(field)]
            return TeamDecision(tuple(commands))
        attacker = min(field, key=lambda robot: robot.distance_to(ball.x, ball.y), default=None)
        others = [robot for robot in field if robot is not attacker]
        may_play = game.phase is GamePhase.RUNNING or (game.ready and game.side is Side.US)
        if attacker is not None:
            commands.append(self._attacker(attacker, world, ball, game, may_play))
            if game.side is Side.US and game.phase is not GamePhase.RUNNING:
                exempt = frozenset({attacker.id})
        commands += [self._spot(robot, index, world, ball, game) for index, robot in enumerate(others)]
        return TeamDecision(tuple(commands), exempt)

    def _attacker(
        self, robot: Robot, world: WorldState, ball: Ball, game: GameState, may_play: bool
    ) -> Command:
        goal_x, goal_y = world.geometry.their_goal
        if game.phase is GamePhase.BALL_PLACEMENT and game.side is Side.US and game.ball_placement_target:
            return self._place(robot, ball, game.ball_placement_target)
        if not may_play:
            if game.phase is GamePhase.PREPARE_KICKOFF and game.side is Side.US:
                # Behind the ball, and round it if we come from their half: touching it now is a foul.
                return self._behind(robot, ball, 0.0, 0.3)
            return self._wait_behind(robot, world, ball)
        aim = math.atan2(goal_y - ball.y, goal_x - ball.x)
        ux, uy = math.cos(aim), math.sin(aim)
        along = (robot.x - ball.x) * ux + (robot.y - ball.y) * uy
        across = -(robot.x - ball.x) * uy + (robot.y - ball.y) * ux
        lined_up = along < -0.05 and abs(across) < 0.06 and abs(wrap_angle(robot.theta - aim)) < 0.2
        if lined_up:
            return move_to(
                robot, ball.x + ux * 0.1, ball.y + uy * 0.1, aim, limits=self.config.limits, max_speed=1.5,
                dribbler=0.3, kick=KickKind.FLAT, kick_speed=self.config.kick_speed,
            )  # fmt: skip
        return self._behind(robot, ball, aim, self.config.behind_ball)

    def _behind(self, robot: Robot, ball: Ball, aim: float, distance: float) -> Command:
        """Go to ``distance`` m behind the ball on the line ``aim``, facing along it; from in front of or beside
        the ball, round it first, not through it."""
        ux, uy = math.cos(aim), math.sin(aim)
        # How far the robot stands off the ball's line, and whether it is behind the ball.
        along = (robot.x - ball.x) * ux + (robot.y - ball.y) * uy
        across = -(robot.x - ball.x) * uy + (robot.y - ball.y) * ux
        if along > -0.1 and abs(across) < 0.3:
            side = 1.0 if across >= 0.0 else -1.0
            return move_to(robot, ball.x - ux * 0.35 - uy * 0.35 * side, ball.y - uy * 0.35 + ux * 0.35 * side, aim,
                           limits=self.config.limits)  # fmt: skip
        return move_to(robot, ball.x - ux * distance, ball.y - uy * distance, aim, limits=self.config.limits)

    def _wait_behind(self, robot: Robot, world: WorldState, ball: Ball) -> Command:
        """Wait on our side of the ball, clear of it, facing it."""
        goal_x, goal_y = world.geometry.our_goal
        away = math.atan2(goal_y - ball.y, goal_x - ball.x)
        x = ball.x + math.cos(away) * self.config.clearance
        y = ball.y + math.sin(away) * self.config.clearance
        return move_to(robot, x, y, heading_to(robot, ball.x, ball.y), limits=self.config.limits)

    def _place(self, robot: Robot, ball: Ball, target: tuple[float, float]) -> Command:
        tx, ty = target
        if math.hypot(ball.x - tx, ball.y - ty) < 0.08:
            back = heading_to(robot, tx, ty) + math.pi
            return move_to(
                robot, tx + 0.3 * math.cos(back), ty + 0.3 * math.sin(back), robot.theta, max_speed=0.5
            )
        carrying = robot.distance_to(ball.x, ball.y) < 0.13
        if not carrying:
            return move_to(
                robot, ball.x, ball.y, heading_to(robot, ball.x, ball.y), max_speed=1.0, dribbler=1.0
            )
        offset = 0.09  # the ball sits in front of the dribbler
        heading = robot.theta
        return move_to(robot, tx - offset * math.cos(heading), ty - offset * math.sin(heading), heading,
                       max_speed=0.8, dribbler=1.0)  # fmt: skip

    def _keep(self, robot: Robot, world: WorldState, ball: Ball | None) -> Command:
        geometry = world.geometry
        goal_x, _ = geometry.our_goal
        reach = geometry.goal_width / 2.0 - geometry.max_robot_radius
        y = 0.0 if ball is None else max(-reach, min(reach, ball.y * 0.7))
        facing = 0.0 if ball is None else heading_to(robot, ball.x, ball.y)
        return move_to(robot, goal_x + 0.15, y, facing, limits=self.config.limits)

    def _spot(
        self, robot: Robot, index: int, world: WorldState, ball: Ball | None, game: GameState | None = None
    ) -> Command:
        geometry = world.geometry
        fx, fy = _SPOTS[index % len(_SPOTS)]
        x, y = fx * geometry.half_length, fy * geometry.half_width
        if game is not None and game.phase in (GamePhase.PREPARE_KICKOFF, GamePhase.KICKOFF):
            x = min(x, -geometry.center_circle_radius - 0.3)
        if ball is not None and math.hypot(x - ball.x, y - ball.y) < self.config.clearance:
            away = math.atan2(y - ball.y, x - ball.x)
            x = ball.x + math.cos(away) * self.config.clearance
            y = ball.y + math.sin(away) * self.config.clearance
        facing = 0.0 if ball is None else heading_to(robot, ball.x, ball.y)
        return move_to(robot, x, y, facing, limits=self.config.limits)


def _keeper(robots: Sequence[Robot], game: GameState) -> Robot | None:
    for robot in robots:
        if robot.id == game.our_goalkeeper:
            return robot
    return robots[0] if len(robots) > 1 else None

"""The baseline team: STP (skills, tactics, plays) in the manner of the classic SSL champions.

Each tick: the game state and the race for the ball choose a :class:`~robostack.soccer.baseline.plays.Play`;
the play names its roles, highest priority first; the field robots are assigned to them by cost
(:func:`~robostack.soccer.baseline.roles.assign`), the keeper being the referee's goalkeeper id; each role's
tactic picks a skill, and every skill ends in the one motion law the order-based team uses too. The only state
kept between ticks is last tick's play, roles and ball handler's aim (for the hysteresis) and the last ball
seen; nothing reads a clock or a random generator, so the same inputs give the same commands.
"""

from __future__ import annotations

from dataclasses import replace

from robostack.model.command import Command
from robostack.model.game import GamePhase, GameState
from robostack.model.world import Ball, Robot, Side, WorldState
from robostack.soccer.baseline.plays import Play, keeper_command, roles_for, select_play
from robostack.soccer.baseline.roles import assign
from robostack.soccer.baseline.situation import BaselineConfig, Intent, Situation
from robostack.soccer.team import TeamDecision


class BaselineTeam:
    """A conventional STP team (see the module docstring). ``play`` and ``roles`` tell what it chose last."""

    def __init__(self, config: BaselineConfig | None = None) -> None:
        self.config = config or BaselineConfig()
        self.play: Play | None = None
        self.roles: dict[int, str] = {}
        self._last_ball: Ball | None = None
        self._intent = Intent()

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        robots = sorted(world.ours, key=lambda robot: robot.id)
        if not robots or game.phase is GamePhase.HALT:
            self.play, self.roles = Play.HALT, {}
            return TeamDecision(tuple(Command.halt(robot.id) for robot in robots))
        if world.ball is None and self._last_ball is not None:
            # Vision loses the ball under a robot's dribbler: play on where it was last seen, at rest.
            world = replace(world, ball=replace(self._last_ball, vx=0.0, vy=0.0, vz=0.0))
        self._last_ball = world.ball
        s = Situation.of(world, game, self.config, self._intent)
        self.play = play = select_play(s, self.play)
        keeper = _keeper(robots, game)
        field = [robot for robot in robots if robot is not keeper]
        roles = roles_for(play, s, field)
        assigned = assign(
            field,
            roles,
            self.roles,
            speed=self.config.limits.max_speed,
            hysteresis=self.config.hysteresis,
        )
        self.roles = {robot_id: role.name for robot_id, role in assigned.items()}
        commands = []
        if keeper is not None:
            commands.append(keeper_command(play, s, keeper))
            self.roles[keeper.id] = "keeper"
        commands += [assigned[robot.id].act(robot) for robot in field if robot.id in assigned]
        commands.sort(key=lambda command: command.robot_id)
        ours_set_piece = game.side is Side.US and game.phase is not GamePhase.RUNNING
        nominated = (
            frozenset(i for i, role in assigned.items() if role.exempt) if ours_set_piece else frozenset()
        )
        return TeamDecision(tuple(commands), nominated)


def _keeper(robots: list[Robot], game: GameState) -> Robot | None:
    """The referee's goalkeeper id; without one (or off the field), our lowest id when we have a field robot
    besides."""
    for robot in robots:
        if robot.id == game.our_goalkeeper:
            return robot
    return robots[0] if len(robots) > 1 and game.our_goalkeeper is None else None

"""Teams by name, for tournaments: ``name[:arg]`` → a factory that makes a fresh :class:`Team` per game and colour.

A tournament names its teams on the command line (``--home scripted --away idle``) and plays each game in a
worker process, so a team travels as its *spec string* and is made there, fresh for every game: no state (a
random generator, a role memory) leaks from one game into the next, and nothing needs pickling.

Adding a team is one line in :data:`TEAMS`: its name, a one-line help, and a function ``(arg, color, seed) ->
Team``. ``arg`` is whatever followed the colon (``None`` when there was none; the entry says whether it takes
one), ``seed`` is the game's seed, so a team that draws random numbers plays the same game for the same seed.

``idle`` and ``random`` are minimal teams written here for the tournament's own tests; the baseline team's
module (``robostack.soccer.simple_teams``) brings the shared ``IdleTeam`` and ``RandomTeam``, and ``order``
and ``baseline`` register here when those teams land (see docs/decisions.md, "Tournaments").

This module lives in ``sim/`` because the registry is a tool of the simulator's tournaments; the teams
themselves stay in ``robostack.soccer``, which imports nothing of this.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass

from robostack.errors import ConfigError
from robostack.model.command import Command
from robostack.model.game import GameState
from robostack.model.world import TeamColor, WorldState
from robostack.soccer.scripted import ScriptedTeam
from robostack.soccer.team import Team, TeamDecision


class IdleTeam:
    """Every robot stands still (a stop command each tick): the weakest possible opponent, for tests."""

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        return TeamDecision(tuple(Command.halt(robot.id) for robot in world.ours))


class RandomTeam:
    """Every robot drives a random velocity, changed every ``hold`` ticks, seeded: noise with a seed."""

    def __init__(self, seed: int, *, speed: float = 1.0, hold: int = 50) -> None:
        self._random = random.Random(seed)  # noqa: S311 - a seeded sim opponent, not cryptography
        self._speed = speed
        self._hold = hold
        self._ticks = 0
        self._velocity: dict[int, tuple[float, float, float]] = {}

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        if self._ticks % self._hold == 0:
            uniform, speed = self._random.uniform, self._speed
            self._velocity = {
                robot.id: (uniform(-speed, speed), uniform(-speed, speed), uniform(-2.0, 2.0))
                for robot in sorted(world.ours, key=lambda robot: robot.id)
            }
        self._ticks += 1
        commands = []
        for robot in world.ours:
            vx, vy, omega = self._velocity.get(robot.id, (0.0, 0.0, 0.0))
            commands.append(Command(robot.id, vx=vx, vy=vy, omega=omega))
        return TeamDecision(tuple(commands))


TeamMaker = Callable[[str | None, TeamColor, int], Team]


@dataclass(frozen=True, slots=True)
class Registered:
    """One registry entry: how to make the team, what it is, and whether it takes ``:arg``."""

    make: TeamMaker
    help: str
    arg: str | None = None  # what the argument is ("ORDER.toml"), None: the team takes none


def _seed_for(seed: int, color: TeamColor) -> int:
    """A team's own seed: the game's, told apart per colour so that two random teams do not mirror each other."""
    return seed * 2 + (0 if color is TeamColor.YELLOW else 1)


TEAMS: dict[str, Registered] = {
    "scripted": Registered(lambda arg, color, seed: ScriptedTeam(), "the scripted role-assignment team"),
    "idle": Registered(lambda arg, color, seed: IdleTeam(), "every robot stands still"),
    "random": Registered(
        lambda arg, color, seed: RandomTeam(_seed_for(seed, color)), "random velocities, seeded by the game"
    ),
}


@dataclass(frozen=True, slots=True)
class TeamSpec:
    """A parsed ``name[:arg]``; :meth:`make` gives a fresh team for one game and colour."""

    name: str
    arg: str | None = None

    def __str__(self) -> str:
        return self.name if self.arg is None else f"{self.name}:{self.arg}"

    def make(self, color: TeamColor, seed: int) -> Team:
        return TEAMS[self.name].make(self.arg, color, seed)


def known() -> str:
    """The names a user may give, with their argument, for error messages and ``--help``."""
    return ", ".join(f"{name}[:{entry.arg}]" if entry.arg else name for name, entry in TEAMS.items())


def described() -> str:
    """Every team with its one-line help, for ``--help``."""
    return "; ".join(
        f"{name}[:{entry.arg}] ({entry.help})" if entry.arg else f"{name} ({entry.help})"
        for name, entry in TEAMS.items()
    )


def parse_team(text: str, option: str = "team") -> TeamSpec:
    """``name[:arg]`` → a :class:`TeamSpec`, or a one-line :class:`ConfigError` naming the teams there are."""
    name, colon, arg = text.partition(":")
    entry = TEAMS.get(name)
    if entry is None:
        raise ConfigError(option, "", f"one of the teams {known()}", text)
    if colon and entry.arg is None:
        raise ConfigError(option, name, "no argument (the team takes none)", text)
    if colon and not arg:
        raise ConfigError(option, name, f"{name}:{entry.arg}", text)
    return TeamSpec(name, arg if colon else None)

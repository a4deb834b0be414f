"""Teams by name, for tournaments: ``name[:arg]`` → a factory that makes a fresh :class:`Team` per game and colour.

A tournament names its teams on the command line (``--home order --away baseline``) and plays each game in a
worker process, so a team travels as its *spec string* and is made there, fresh for every game: no state (a
random generator, a role memory) leaks from one game into the next, and nothing needs pickling.

Adding a team is one line in :data:`TEAMS`: its name, a one-line help, and a function ``(arg, color, seed) ->
Team``. ``arg`` is whatever followed the colon (``None`` when there was none; the entry says whether it takes
one), ``seed`` is the game's seed, so a team that draws random numbers plays the same game for the same seed.

The teams: ``order[:ORDER.toml]`` (the order-based team, the paper's ordering unless a file is named),
``baseline`` (the conventional STP team), ``idle`` and ``random`` (the reference opponents).

This module lives in ``sim/`` because the registry is a tool of the simulator's tournaments; the teams
themselves stay in ``robostack.soccer``, which imports nothing of this.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from robostack.errors import ConfigError
from robostack.model.world import TeamColor
from robostack.soccer.baseline import BaselineTeam
from robostack.soccer.ordered import OrderedTeam
from robostack.soccer.simple_teams import IdleTeam, RandomTeam
from robostack.soccer.team import Team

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
    "order": Registered(
        lambda arg, color, seed: OrderedTeam() if arg is None else OrderedTeam(arg),
        "the order-based team: Algorithm 1 over an ordering of EAs (the paper's, or ORDER.toml)",
        arg="ORDER.toml",
    ),
    "baseline": Registered(
        lambda arg, color, seed: BaselineTeam(), "the conventional STP team (plays, roles, skills)"
    ),
    "idle": Registered(lambda arg, color, seed: IdleTeam(), "every robot stands still"),
    "random": Registered(
        lambda arg, color, seed: RandomTeam(_seed_for(seed, color)),
        "random velocities and kicks, seeded by the game",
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
    spec = TeamSpec(name, arg if colon else None)
    spec.make(TeamColor.YELLOW, 0)  # made once here, so a bad argument (ORDER.toml) is refused at start
    return spec

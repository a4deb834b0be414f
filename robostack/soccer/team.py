"""What a team is to the pipeline: ``decide(world, game) -> TeamDecision``, one command per robot."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from robostack.command import Command
from robostack.referee.game_phase import GameState
from robostack.world import WorldState


@dataclass(frozen=True, slots=True)
class TeamDecision:
    """What the team asks for this tick: one command per robot, and who may approach the ball (set pieces)."""

    commands: tuple[Command, ...]
    exempt: frozenset[int] = frozenset()


class Team(Protocol):
    """A team's decision layer: the world and the game in (our frame), one command per robot out."""

    def decide(self, world: WorldState, game: GameState) -> TeamDecision: ...

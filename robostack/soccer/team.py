"""What a team is to the pipeline: ``decide(world, game) -> TeamDecision``, one command per robot."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from robostack.model.command import Command
from robostack.model.game import GameState
from robostack.model.world import WorldState


@dataclass(frozen=True, slots=True)
class TeamDecision:
    """What the team asks for this tick: one command per robot, and who may approach the ball (set pieces)."""

    commands: tuple[Command, ...]
    exempt: frozenset[int] = frozenset()


class Team(Protocol):
    """A team's decision layer: the world and the game in (our frame), one command per robot out."""

    def decide(self, world: WorldState, game: GameState) -> TeamDecision: ...

"""What a team is to the pipeline: ``decide(world, game) -> TeamDecision``, one command per robot."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from robostack.model.command import Command
from robostack.model.game import GameState
from robostack.model.world import WorldState


@dataclass(frozen=True, slots=True)
class RobotDecision:
    """What Algorithm 1 decided for one robot this tick (shared/DESIGN.md §4, "decisions are observable").

    Attributes:
        robot_id: whose decision.
        admissible: names of the EAs whose φ held, lowest priority first.
        active: the EA applied, ``None`` when the mission held.
        active_for: s the active EA has been active without interruption (0.0 on the tick it took over).
        postcondition: ψ of the active EA now; ``None`` when the mission held.
        mission: whether φ* held (nothing is applied then).
        ordering: name of the ordering that decided (e.g. ``running``, ``stop``, ``keeper``).
        handed_over: on the tick an EA stops being applied to this robot (another one, or none, is applied
            now), that EA's ψ in this tick's state: whether its activation ended with its postcondition reached
            (the success of the paper's eq. 2, what ``robostack analyze log`` measures p̂ by); ``None`` on every
            other tick, and when the previous EA is not in this tick's ordering (the phase changed).
    """

    robot_id: int
    admissible: tuple[str, ...]
    active: str | None
    active_for: float
    postcondition: bool | None
    mission: bool
    ordering: str = ""
    handed_over: bool | None = None


@dataclass(frozen=True, slots=True)
class TeamDecision:
    """What the team asks for this tick: one command per robot, whom it nominates to approach the ball at a set
    piece of ours (the safety layer decides: at most one, only while the set piece is ours; see
    :func:`robostack.safety.exempt_robot`), and, for an order-based team, each robot's decision (empty for a
    team without EAs)."""

    commands: tuple[Command, ...]
    nominated: frozenset[int] = frozenset()
    decisions: tuple[RobotDecision, ...] = ()


class Team(Protocol):
    """A team's decision layer: the world and the game in (our frame), one command per robot out."""

    def decide(self, world: WorldState, game: GameState) -> TeamDecision: ...

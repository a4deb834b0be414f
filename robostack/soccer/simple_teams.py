"""Two reference opponents for tournaments and for the baseline's evidence: one that stands still and one that
moves at random.

A team that beats nobody tells nothing; these two are the floor every serious team must clear by a wide margin
(issue 9). Both are deterministic: the idle team trivially, the random team from its seed alone (its generator
is its own ``numpy.random.Generator``, advanced once per decision), so a seeded match replays bit for bit.
"""

from __future__ import annotations

import numpy as np

from robostack.model.command import Command, KickKind
from robostack.model.game import GamePhase, GameState
from robostack.model.rules import MAX_BALL_SPEED
from robostack.model.world import WorldState
from robostack.soccer.team import TeamDecision


class IdleTeam:
    """Every robot stands still, whatever the game does: zero velocities (not a stop flag, so the firmware's
    watchdog and the link see a live team)."""

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        return TeamDecision(tuple(Command(robot.id) for robot in sorted(world.ours, key=lambda r: r.id)))


class RandomTeam:
    """Every robot picks a random velocity, turn rate and kick, held for ``hold_ticks`` decisions.

    Speeds are uniform up to ``max_speed`` m/s in a uniform direction (our field frame is irrelevant: the
    command is in the robot frame), the kicker armed with probability ``kick_probability`` at a random speed up
    to the rules' limit. HALT is obeyed (stop commands); everything else, STOP included, is left to the safety
    layer, as a team that knows no rules would.
    """

    def __init__(
        self, seed: int = 0, *, max_speed: float = 2.0, hold_ticks: int = 20, kick_probability: float = 0.3
    ) -> None:
        if max_speed <= 0.0 or hold_ticks < 1 or not 0.0 <= kick_probability <= 1.0:
            raise ValueError("RandomTeam: max_speed > 0, hold_ticks >= 1, kick_probability in [0, 1]")
        self._rng = np.random.default_rng(seed)
        self._max_speed = max_speed
        self._hold = hold_ticks
        self._kick_probability = kick_probability
        self._ticks = 0
        self._held: dict[int, Command] = {}

    def decide(self, world: WorldState, game: GameState) -> TeamDecision:
        robots = sorted(world.ours, key=lambda r: r.id)
        if game.phase is GamePhase.HALT:
            return TeamDecision(tuple(Command.halt(robot.id) for robot in robots))
        if self._ticks % self._hold == 0:
            self._held = {robot.id: self._draw(robot.id) for robot in robots}
        self._ticks += 1
        return TeamDecision(tuple(self._held.get(robot.id) or self._draw(robot.id) for robot in robots))

    def _draw(self, robot_id: int) -> Command:
        speed, direction, omega, kick, kick_speed = self._rng.random(5)
        angle = direction * 2.0 * np.pi
        armed = kick < self._kick_probability
        return Command(
            robot_id,
            float(speed * self._max_speed * np.cos(angle)),
            float(speed * self._max_speed * np.sin(angle)),
            float((omega - 0.5) * 4.0),
            kick=KickKind.FLAT if armed else KickKind.NONE,
            kick_speed=float(kick_speed * MAX_BALL_SPEED) if armed else 0.0,
        )

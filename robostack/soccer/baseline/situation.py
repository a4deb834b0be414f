"""What the baseline reads each tick, computed once: the configuration, the world and the game, and the limits
the rules set now (speed cap, distance from the ball), so that every play and skill sees the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from robostack.config import check, setting
from robostack.model.game import GamePhase, GameState
from robostack.model.rules import MAX_BALL_SPEED
from robostack.model.world import Ball, FieldGeometry, Robot, Side, WorldState
from robostack.soccer.motion import MotionLimits


@dataclass(frozen=True, slots=True)
class BaselineConfig:
    """The baseline team's numbers. The motion limits are the order-based team's (the same control laws, so a
    match between them compares decisions, not drives)."""

    shot_speed: float = setting(5.5, above=0.0, maximum=MAX_BALL_SPEED)
    """m/s: shots at goal, under the rules' 6.5 m/s with room for the kicker's spread."""
    pass_speed_min: float = setting(2.0, above=0.0, maximum=MAX_BALL_SPEED)
    pass_speed_max: float = setting(4.0, above=0.0, maximum=MAX_BALL_SPEED)
    """m/s: a pass is kicked between these, faster for longer passes (a receiver captures below 1.5 m/s
    relative to its dribbler, so a pass must arrive slowly)."""
    shot_range: float = setting(4.5, above=0.0)
    """m: the longest distance to their goal from which the ball handler shoots rather than passes."""
    min_shot_angle: float = setting(0.06, minimum=0.0)
    """rad: an open part of the goal spanning less than this from the ball is no chance (the kick's aim is
    good to about ±0.03 rad)."""
    advance_speed: float = setting(2.5, above=0.0, maximum=MAX_BALL_SPEED)
    """m/s: with neither a shot nor a pass, the ball handler plays the ball ahead to the front of their
    defense area at this speed and follows it."""
    behind_ball: float = setting(0.2, above=0.0)
    """m: where a kicker lines up behind the ball before driving through it."""
    clearance: float = setting(0.75, minimum=0.0)
    """m: how far from the ball robots wait when the rules keep them off it (0.5 m, plus room)."""
    stop_speed: float = setting(1.2, above=0.0)
    """m/s: the speed asked for in STOP, under the rules' 1.5 m/s and the safety layer's 1.35 m/s."""
    hysteresis: float = setting(0.6, minimum=0.0)
    """s: the bonus a robot's current role gets in the assignment cost, so that roles do not flap."""
    limits: MotionLimits = field(default_factory=MotionLimits)

    def __post_init__(self) -> None:
        check(self)


@dataclass(slots=True)
class Intent:
    """What the ball handler aimed at last tick, kept by the team so that the next tick's choice sticks to it
    unless something clearly better turns up: lining up for a kick takes a few tenths of a second, and an aim
    that flips between two equal options never gets there."""

    receiver: int | None = None
    shot_y: float | None = None


_STOPPED = frozenset({GamePhase.STOP, GamePhase.TIMEOUT})


@dataclass(frozen=True)
class Situation:
    """One tick's inputs and the limits in force. ``speed_cap`` is ``None`` when the rules set none;
    ``keep_off`` is the distance (m) robots other than our set-piece kicker keep from the ball, 0 for none."""

    world: WorldState
    game: GameState
    config: BaselineConfig
    ball: Ball | None
    speed_cap: float | None
    keep_off: float
    intent: Intent = field(default_factory=Intent)

    @classmethod
    def of(
        cls, world: WorldState, game: GameState, config: BaselineConfig, intent: Intent | None = None
    ) -> Situation:
        stopped = game.phase in _STOPPED or (
            game.phase is GamePhase.BALL_PLACEMENT and game.side is not Side.US
        )
        cap = min(config.stop_speed, game.max_speed) if stopped or math.isfinite(game.max_speed) else None
        keep_off = max(config.clearance, game.ball_distance + 0.25) if game.ball_distance > 0.0 else 0.0
        if stopped:
            keep_off = max(keep_off, config.clearance)
        return cls(world, game, config, world.ball, cap, keep_off, intent or Intent())

    @property
    def geometry(self) -> FieldGeometry:
        return self.world.geometry

    @property
    def opponents(self) -> tuple[Robot, ...]:
        return self.world.theirs

    def others(self, robot: Robot) -> tuple[Robot, ...]:
        """Every robot on the field but ``robot``: the obstacles of its lanes."""
        return tuple(r for r in (*self.world.ours, *self.world.theirs) if r is not robot)

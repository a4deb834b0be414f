"""What the game controller says happened: the payloads of its game events, in SI units.

Each record is generic in how it names a team. The Referee adapter (:mod:`robostack.referee.codec`) reads them
with colours (``BallLeftField[TeamColor]``) and positions in the SSL-Vision frame, as the wire has them; the game
state machine turns them into our terms with :func:`in_our_terms` (``BallLeftField[Side]``, positions in our
frame, where we attack +x), which is what :attr:`robostack.model.game.GameState.game_events` holds. ``None`` is
a field the game controller did not send (or a team it called UNKNOWN). Positions and distances are metres,
speeds m/s, durations seconds, ``last_touch_by_team`` a time in seconds on the game controller's clock.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Generic, TypeVar, Union, cast

from robostack.model.world import Side, TeamColor, to_our_point

T = TypeVar("T", TeamColor, Side)
Point = tuple[float, float]


@dataclass(frozen=True, slots=True)
class BallLeftField(Generic[T]):
    """The ball left the field over a touch line or a goal line (the event's type says which); ``by_team`` and
    ``by_bot`` touched it last, ``location`` is where it crossed."""

    by_team: T | None
    by_bot: int | None = None
    location: Point | None = None


@dataclass(frozen=True, slots=True)
class AimlessKick(Generic[T]):
    """``by_team`` kicked the ball from its own half over the opponent's goal line (Division B)."""

    by_team: T | None
    by_bot: int | None = None
    location: Point | None = None
    kick_location: Point | None = None


@dataclass(frozen=True, slots=True)
class Goal(Generic[T]):
    """A goal, possible goal or invalid goal (the event's type says which): ``by_team`` scored (or would have),
    ``kicking_team`` / ``kicking_bot`` touched the ball last, at ``kick_location``; ``max_ball_height`` is the
    highest the ball was since then (m)."""

    by_team: T | None
    kicking_team: T | None = None
    kicking_bot: int | None = None
    location: Point | None = None
    kick_location: Point | None = None
    max_ball_height: float | None = None
    num_robots_by_team: int | None = None
    last_touch_by_team: float | None = None
    message: str | None = None


@dataclass(frozen=True, slots=True)
class BotTooFastInStop(Generic[T]):
    """A robot faster than the STOP limit after the grace period; ``speed`` m/s."""

    by_team: T | None
    by_bot: int | None = None
    location: Point | None = None
    speed: float | None = None


@dataclass(frozen=True, slots=True)
class DefenderTooCloseToKickPoint(Generic[T]):
    """A robot of ``by_team`` nearer than the rules allow to the ball of the other team's free kick; ``distance``
    robot centre to ball, m."""

    by_team: T | None
    by_bot: int | None = None
    location: Point | None = None
    distance: float | None = None


@dataclass(frozen=True, slots=True)
class PlacementSucceeded(Generic[T]):
    """``by_team`` placed the ball: in ``time_taken`` s, ``precision`` m from the target, ``distance`` m moved."""

    by_team: T | None
    time_taken: float | None = None
    precision: float | None = None
    distance: float | None = None


@dataclass(frozen=True, slots=True)
class PlacementFailed(Generic[T]):
    """``by_team`` did not place the ball in time: ``remaining_distance`` m still to go, its nearest robot
    ``nearest_own_bot_distance`` m from the ball."""

    by_team: T | None
    remaining_distance: float | None = None
    nearest_own_bot_distance: float | None = None


@dataclass(frozen=True, slots=True)
class NoProgressInGame:
    """The ball at ``location`` made no progress for ``time`` s (a set piece not taken in time, here)."""

    location: Point | None = None
    time: float | None = None


GameEventPayload = Union[  # noqa: UP007  -- a generic alias: `X[T] | Y[T]` cannot be subscripted on 3.11
    BallLeftField[T],
    AimlessKick[T],
    Goal[T],
    BotTooFastInStop[T],
    DefenderTooCloseToKickPoint[T],
    PlacementSucceeded[T],
    PlacementFailed[T],
    NoProgressInGame,
]
"""Every payload the codec reads, generic in the team's name (``GameEventPayload[TeamColor]`` on the wire)."""


@dataclass(frozen=True, slots=True)
class GameEventReport:
    """One game event in our terms (``GameState.game_events``): the game controller's ``type`` name
    (``"GOAL"``, ...), when it was created (s, its clock), and what it carried."""

    type: str | None
    created: float | None = None
    payload: GameEventPayload[Side] | None = None


def in_our_terms(
    payload: GameEventPayload[TeamColor], our_color: TeamColor, we_attack_positive_x: bool
) -> GameEventPayload[Side]:
    """``payload`` with every team as us or them and every position in our frame."""
    changes: dict[str, object] = {}
    for field in dataclasses.fields(payload):
        value = getattr(payload, field.name)
        if isinstance(value, TeamColor):
            changes[field.name] = Side.US if value is our_color else Side.THEM
        elif field.name.endswith("location") and value is not None:
            changes[field.name] = to_our_point(value[0], value[1], we_attack_positive_x)
    return cast("GameEventPayload[Side]", dataclasses.replace(payload, **changes))  # type: ignore[arg-type]

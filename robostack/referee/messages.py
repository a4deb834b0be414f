"""Decoded Referee packets: what the wire codec hands the GameState machine.

The seam between the game controller's protobuf and the state machine. Times are seconds (the wire says
microseconds), the placement target is metres in the **SSL-Vision frame** (the wire says millimetres); team
colours stay, since which colour is ours is decided by the GameState layer from configuration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum

from robostack.model.game_events import GameEventPayload
from robostack.model.world import TeamColor


class RefereeCommand(IntEnum):
    """``Referee.Command`` with its wire numbers."""

    HALT = 0
    STOP = 1
    NORMAL_START = 2
    FORCE_START = 3
    PREPARE_KICKOFF_YELLOW = 4
    PREPARE_KICKOFF_BLUE = 5
    PREPARE_PENALTY_YELLOW = 6
    PREPARE_PENALTY_BLUE = 7
    DIRECT_FREE_YELLOW = 8
    DIRECT_FREE_BLUE = 9
    INDIRECT_FREE_YELLOW = 10  # deprecated since 2022-12
    INDIRECT_FREE_BLUE = 11  # deprecated
    TIMEOUT_YELLOW = 12
    TIMEOUT_BLUE = 13
    GOAL_YELLOW = 14  # deprecated: use TeamInfo.score
    GOAL_BLUE = 15  # deprecated
    BALL_PLACEMENT_YELLOW = 16
    BALL_PLACEMENT_BLUE = 17


class Stage(IntEnum):
    """``Referee.Stage`` with its wire numbers."""

    NORMAL_FIRST_HALF_PRE = 0
    NORMAL_FIRST_HALF = 1
    NORMAL_HALF_TIME = 2
    NORMAL_SECOND_HALF_PRE = 3
    NORMAL_SECOND_HALF = 4
    EXTRA_TIME_BREAK = 5
    EXTRA_FIRST_HALF_PRE = 6
    EXTRA_FIRST_HALF = 7
    EXTRA_HALF_TIME = 8
    EXTRA_SECOND_HALF_PRE = 9
    EXTRA_SECOND_HALF = 10
    PENALTY_SHOOTOUT_BREAK = 11
    PENALTY_SHOOTOUT = 12
    POST_GAME = 13


@dataclass(frozen=True, slots=True)
class TeamInfo:
    """``Referee.TeamInfo``, times in seconds."""

    name: str = ""
    score: int = 0
    red_cards: int = 0
    yellow_card_times: tuple[float, ...] = ()
    yellow_cards: int = 0
    timeouts: int = 0
    timeout_time: float = 0.0
    goalkeeper: int = 0
    foul_counter: int | None = None
    ball_placement_failures: int | None = None
    can_place_ball: bool | None = None
    max_allowed_bots: int | None = None
    bot_substitution_intent: bool | None = None
    ball_placement_failures_reached: bool | None = None
    bot_substitution_allowed: bool | None = None
    bot_substitutions_left: int | None = None
    bot_substitution_time_left: float | None = None
    hull_color: HullColor | None = None


@dataclass(frozen=True, slots=True)
class RefereeMessage:
    """One ``Referee`` packet, decoded.

    Attributes:
        packet_timestamp: when the game controller sent it (s, Unix, its clock).
        stage, command, command_counter, command_timestamp: the current command and when it was issued (s).
        stage_time_left: seconds left in the stage, may be negative; ``None`` where the stage has no clock.
        designated_position: ball placement target, metres in the vision frame, or ``None``.
        blue_team_on_positive_half: ``True`` when blue's goal is at +x; ``None`` when not sent.
        next_command: the command that follows the stoppage or placement, if announced.
        current_action_time_remaining: seconds left for the current action, may be negative.
        match_type: what kind of match, when sent; game_events: events since the last RUNNING state.
        invalid_text: the fields (``"yellow.name"``, ``"game_events[0].origin"``) whose bytes were not valid
            UTF-8 and were repaired with U+FFFD; empty for a well-formed packet. Not sent by the encoder.
    """

    packet_timestamp: float
    stage: Stage
    command: RefereeCommand
    command_counter: int
    command_timestamp: float
    yellow: TeamInfo = field(default_factory=TeamInfo)
    blue: TeamInfo = field(default_factory=TeamInfo)
    stage_time_left: float | None = None
    designated_position: tuple[float, float] | None = None
    blue_team_on_positive_half: bool | None = None
    next_command: RefereeCommand | None = None
    current_action_time_remaining: float | None = None
    source_identifier: str | None = None
    status_message: str | None = None
    match_type: MatchType | None = None
    game_events: tuple[GameEvent, ...] = ()
    invalid_text: tuple[str, ...] = ()


class HullColor(IntEnum):
    """``HullColor``: the colour of a team's robot hulls, announced since 2025."""

    HULL_COLOR_UNKNOWN = 0
    HULL_COLOR_DARK = 1
    HULL_COLOR_LIGHT = 2


class MatchType(IntEnum):
    """``MatchType``: what the game controller says this match is."""

    UNKNOWN_MATCH = 0
    GROUP_PHASE = 1
    ELIMINATION_PHASE = 2
    FRIENDLY = 3


@dataclass(frozen=True, slots=True)
class GameEvent:
    """One ``GameEvent`` the game controller reports.

    ``type`` is the game controller's name (``"BALL_LEFT_FIELD_TOUCH_LINE"``, ``"GOAL"``, ...) or ``None``
    when it was not sent or is newer than our schema; ``origin`` names the auto-referees or humans that
    reported it; ``created_timestamp`` is seconds (Unix, the game controller's clock). ``payload`` is what the
    event carried (:mod:`robostack.model.game_events`: colours, metres in the vision frame) for the types the
    codec reads (``PAYLOAD_TYPES`` in :mod:`robostack.referee.codec`), ``None`` for the others, for a payload
    with a required field missing, and for one whose ``oneof`` field disagrees with ``type``.
    """

    type: str | None = None
    id: str | None = None
    origin: tuple[str, ...] = ()
    created_timestamp: float | None = None
    payload: GameEventPayload[TeamColor] | None = None

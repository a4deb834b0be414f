"""Game-controller ``Referee`` datagrams ⇄ ``RefereeMessage``: µs and mm on the wire, s and m in the stack.

Pure: no socket, no clock. proto2 enums are closed: a parser that meets an enum number it does not know puts it
in the unknown fields and leaves the field unset. For ``stage``, ``command`` and ``next_command`` that would
silently change the meaning of the packet (a missing required field, or "no next command"), so such a packet is
rejected with kind ``unknown_enum`` and counted: a game controller newer than our schema is something the
operator must hear about, not something to guess around. An unknown ``match_type`` or game-event type only
drops that annotation.

Strings: proto2 does not make a sender check UTF-8. A team name, source identifier, status message or game
event id that is not valid UTF-8 is repaired (invalid bytes become U+FFFD) and its field named in
``RefereeMessage.invalid_text``, which the pipeline counts as ``referee_invalid_utf8``: a HALT must not be
lost because the team name beside it is garbled.

Times: the wire's microsecond integers become float seconds; a float64 keeps every microsecond of a Unix
timestamp until the year 2255, so ``encode_referee(decode_referee(b))`` gives the same numbers back.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, cast

from google.protobuf import descriptor
from google.protobuf.message import EncodeError as ProtobufEncodeError
from google.protobuf.message import Message

from robostack.errors import DecodeError
from robostack.model.game_events import (
    AimlessKick,
    BallLeftField,
    BotTooFastInStop,
    DefenderTooCloseToKickPoint,
    GameEventPayload,
    Goal,
    NoProgressInGame,
    PlacementFailed,
    PlacementSucceeded,
)
from robostack.model.world import TeamColor
from robostack.proto import missing_fields, parse, unknown_varints, wire_text
from robostack.proto import ssl_gc_game_event_pb2 as event_pb2
from robostack.proto import ssl_gc_referee_message_pb2 as referee_pb2
from robostack.proto.units import ABSURD_M, MM
from robostack.referee.messages import (
    GameEvent,
    HullColor,
    MatchType,
    RefereeCommand,
    RefereeMessage,
    Stage,
    TeamInfo,
)

US = 1_000_000.0
_CLOSED_ENUM_FIELDS = {2: "stage", 4: "command", 12: "next_command"}
_EVENT_TYPES = event_pb2.GameEvent.Type


class RefereeDecodeError(DecodeError):
    """A Referee datagram that cannot be used.

    Kinds: ``empty``, ``not_protobuf``, ``missing_required``, ``unknown_enum``, ``non_finite``, ``absurd_value``.
    """


def _reject_unknown_enums(message: referee_pb2.Referee) -> None:
    """proto2 enums are closed: a number we do not know lands in the unknown fields and leaves the field unset."""
    for number, value in unknown_varints(message):
        name = _CLOSED_ENUM_FIELDS.get(number)
        if name is not None:
            raise RefereeDecodeError("unknown_enum", f"{name} = {value} is not in our schema")


def decode_referee(datagram: bytes) -> RefereeMessage:
    """Decode one ``Referee`` datagram; raise ``RefereeDecodeError`` if it is not usable."""
    message = parse(
        referee_pb2.Referee(), datagram, RefereeDecodeError, _reject_unknown_enums, check_required=False
    )
    missing = [path for path in missing_fields(message) if not path.startswith(_EVENT_FIELDS)]
    if missing:  # a game event's incomplete payload is dropped alone (_payload): it must not cost the command
        raise RefereeDecodeError("missing_required", ", ".join(missing))
    text = _Text()
    return RefereeMessage(
        packet_timestamp=message.packet_timestamp / US,
        stage=Stage(message.stage),
        command=RefereeCommand(message.command),
        command_counter=message.command_counter,
        command_timestamp=message.command_timestamp / US,
        yellow=_team_from_proto(message.yellow, text, "yellow"),
        blue=_team_from_proto(message.blue, text, "blue"),
        stage_time_left=message.stage_time_left / US if message.HasField("stage_time_left") else None,
        designated_position=_point(message.designated_position)
        if message.HasField("designated_position")
        else None,
        blue_team_on_positive_half=message.blue_team_on_positive_half
        if message.HasField("blue_team_on_positive_half")
        else None,
        next_command=RefereeCommand(message.next_command) if message.HasField("next_command") else None,
        current_action_time_remaining=message.current_action_time_remaining / US
        if message.HasField("current_action_time_remaining")
        else None,
        source_identifier=text.optional(message, "source_identifier"),
        status_message=text.optional(message, "status_message"),
        match_type=MatchType(message.match_type) if message.HasField("match_type") else None,
        game_events=tuple(
            _event_from_proto(event, text, f"game_events[{index}]")
            for index, event in enumerate(message.game_events)
        ),
        invalid_text=tuple(text.repaired),
    )


class _Text:
    """Turns the packet's wire strings into text, remembering which fields needed repair."""

    def __init__(self) -> None:
        self.repaired: list[str] = []

    def __call__(self, value: str | bytes, field: str) -> str:
        result, repaired = wire_text(value)
        if repaired:
            self.repaired.append(field)
        return result

    def optional(self, message: referee_pb2.Referee, field: str) -> str | None:
        """The optional string ``field`` of ``message`` as text, ``None`` when it was not sent."""
        return self(getattr(message, field), field) if message.HasField(field) else None


def encode_referee(referee: RefereeMessage) -> bytes:
    """The ``Referee`` datagram the game controller would send for ``referee``."""
    message = referee_pb2.Referee()
    message.packet_timestamp = _us(referee.packet_timestamp)
    message.stage = cast(referee_pb2.Referee.Stage, int(referee.stage))
    message.command = cast(referee_pb2.Referee.Command, int(referee.command))
    message.command_counter = referee.command_counter
    message.command_timestamp = _us(referee.command_timestamp)
    _team_to_proto(referee.yellow, message.yellow)
    _team_to_proto(referee.blue, message.blue)
    if referee.stage_time_left is not None:
        message.stage_time_left = _us(referee.stage_time_left)
    if referee.designated_position is not None:
        x, y = referee.designated_position
        message.designated_position.x, message.designated_position.y = x * MM, y * MM
    if referee.blue_team_on_positive_half is not None:
        message.blue_team_on_positive_half = referee.blue_team_on_positive_half
    if referee.next_command is not None:
        message.next_command = cast(referee_pb2.Referee.Command, int(referee.next_command))
    if referee.current_action_time_remaining is not None:
        message.current_action_time_remaining = _us(referee.current_action_time_remaining)
    if referee.source_identifier is not None:
        message.source_identifier = referee.source_identifier
    if referee.status_message is not None:
        message.status_message = referee.status_message
    if referee.match_type is not None:
        message.match_type = cast(referee_pb2.MatchType, int(referee.match_type))
    for event in referee.game_events:
        _event_to_proto(event, message.game_events.add())
    try:
        return message.SerializeToString()
    except ProtobufEncodeError as error:  # every required field is set above: a bug here, not bad input
        raise RuntimeError(f"incomplete Referee: {error}") from error


_TEAM_OPTIONAL_INTS = (
    "foul_counter",
    "ball_placement_failures",
    "max_allowed_bots",
    "bot_substitutions_left",
)
_TEAM_OPTIONAL_BOOLS = (
    "can_place_ball",
    "bot_substitution_intent",
    "ball_placement_failures_reached",
    "bot_substitution_allowed",
)


def _team_from_proto(team: referee_pb2.Referee.TeamInfo, text: _Text, side: str) -> TeamInfo:
    optional = {
        name: getattr(team, name) if team.HasField(name) else None
        for name in (*_TEAM_OPTIONAL_INTS, *_TEAM_OPTIONAL_BOOLS)
    }
    return TeamInfo(
        name=text(team.name, f"{side}.name"),
        score=team.score,
        red_cards=team.red_cards,
        yellow_card_times=tuple(time / US for time in team.yellow_card_times),
        yellow_cards=team.yellow_cards,
        timeouts=team.timeouts,
        timeout_time=team.timeout_time / US,
        goalkeeper=team.goalkeeper,
        bot_substitution_time_left=team.bot_substitution_time_left / US
        if team.HasField("bot_substitution_time_left")
        else None,
        hull_color=HullColor(team.hull_color) if team.HasField("hull_color") else None,
        **optional,
    )


def _team_to_proto(team: TeamInfo, out: referee_pb2.Referee.TeamInfo) -> None:
    out.name = team.name
    out.score = team.score
    out.red_cards = team.red_cards
    out.yellow_card_times.extend(_us(time) for time in team.yellow_card_times)
    out.yellow_cards = team.yellow_cards
    out.timeouts = team.timeouts
    out.timeout_time = _us(team.timeout_time)
    out.goalkeeper = team.goalkeeper
    for name in (*_TEAM_OPTIONAL_INTS, *_TEAM_OPTIONAL_BOOLS):
        value = getattr(team, name)
        if value is not None:
            setattr(out, name, value)
    if team.hull_color is not None:
        out.hull_color = cast(referee_pb2.HullColor, int(team.hull_color))
    if team.bot_substitution_time_left is not None:
        out.bot_substitution_time_left = _us(team.bot_substitution_time_left)


def _event_from_proto(event: event_pb2.GameEvent, text: _Text, where: str) -> GameEvent:
    kind = _EVENT_TYPES.Name(event.type) if event.HasField("type") else None
    return GameEvent(
        type=kind,
        id=text(event.id, f"{where}.id") if event.HasField("id") else None,
        origin=tuple(text(origin, f"{where}.origin") for origin in event.origin),
        created_timestamp=event.created_timestamp / US if event.HasField("created_timestamp") else None,
        payload=_payload(event, kind, text, where),
    )


def _event_to_proto(event: GameEvent, out: event_pb2.GameEvent) -> None:
    if event.type is not None:
        out.type = cast(event_pb2.GameEvent.Type, _EVENT_TYPES.Value(event.type))
    if event.id is not None:
        out.id = event.id
    out.origin.extend(event.origin)
    if event.created_timestamp is not None:
        out.created_timestamp = _us(event.created_timestamp)
    if event.payload is not None:
        name = (event.type or "").lower()
        if PAYLOAD_TYPES.get(name) is not type(event.payload):
            raise ValueError(f"game event {event.type}: cannot carry a {type(event.payload).__name__}")
        payload = getattr(out, name)
        payload.SetInParent()  # an empty payload (NoProgressInGame with nothing known) is sent all the same
        _payload_to_proto(event.payload, payload)


# -- game-event payloads ---------------------------------------------------------------------------------

PAYLOAD_TYPES: dict[str, type[GameEventPayload[TeamColor]]] = {
    "ball_left_field_touch_line": BallLeftField,
    "ball_left_field_goal_line": BallLeftField,
    "aimless_kick": AimlessKick,
    "goal": Goal,
    "possible_goal": Goal,
    "invalid_goal": Goal,
    "bot_too_fast_in_stop": BotTooFastInStop,
    "defender_too_close_to_kick_point": DefenderTooCloseToKickPoint,
    "placement_succeeded": PlacementSucceeded,
    "placement_failed": PlacementFailed,
    "no_progress_in_game": NoProgressInGame,
}
"""The ``oneof event`` fields the codec reads, by name (the event's ``type`` in lower case), and their record."""

_EVENT_FIELDS = ("game_events[", "game_event_proposals[")
_TEAMS = {1: TeamColor.YELLOW, 2: TeamColor.BLUE}  # GC Team; UNKNOWN (0) reads as None
_Descriptor = descriptor.FieldDescriptor


def _payload(
    event: event_pb2.GameEvent, kind: str | None, text: _Text, where: str
) -> GameEventPayload[TeamColor] | None:
    """The event's payload as its record; ``None`` when absent, incomplete, or not of the event's type."""
    name = event.WhichOneof("event")
    if name is None or kind is None or name != kind.lower() or name not in PAYLOAD_TYPES:
        return None
    wire = getattr(event, name)
    if not wire.IsInitialized():
        return None
    values: dict[str, Any] = {}
    for field in wire.DESCRIPTOR.fields:
        if wire.HasField(field.name):
            values[field.name] = _value(field, getattr(wire, field.name), text, f"{where}.{name}")
    return PAYLOAD_TYPES[name](**values)


def _value(field: descriptor.FieldDescriptor, value: Any, text: _Text, where: str) -> object:
    """One payload field in SI units: a team colour, a point (m), a time (s), a finite float, an id, text."""
    if field.type == _Descriptor.TYPE_ENUM:
        return _TEAMS.get(int(value))
    if field.type == _Descriptor.TYPE_MESSAGE:  # a GC Vector2, metres on the wire
        x, y = float(value.x), float(value.y)
        ok = all(math.isfinite(v) and abs(v) <= ABSURD_M for v in (x, y))
        return (x, y) if ok else None
    if field.type == _Descriptor.TYPE_FLOAT:
        return float(value) if math.isfinite(value) else None
    if field.type == _Descriptor.TYPE_UINT64:  # a timestamp, µs
        return value / US
    if field.type == _Descriptor.TYPE_STRING:
        return text(value, f"{where}.{field.name}")
    return int(value)


def _payload_to_proto(payload: GameEventPayload[TeamColor], out: Message) -> None:
    fields = out.DESCRIPTOR.fields_by_name
    for name in (f.name for f in dataclasses.fields(payload)):
        value = getattr(payload, name)
        field = fields[name]
        if value is None:
            if field.is_required:  # by_team: the GC's UNKNOWN
                setattr(out, name, 0)
            continue
        if field.type == _Descriptor.TYPE_MESSAGE:
            point = getattr(out, name)
            point.x, point.y = value
        elif field.type == _Descriptor.TYPE_UINT64:
            setattr(out, name, _us(value))
        else:
            setattr(out, name, int(value) if field.type == _Descriptor.TYPE_ENUM else value)


def _point(point: referee_pb2.Referee.Point) -> tuple[float, float]:
    coordinates = []
    for name, millimetres in (("x", point.x), ("y", point.y)):
        if not math.isfinite(millimetres):
            raise RefereeDecodeError("non_finite", f"designated_position.{name} = {millimetres}")
        if abs(millimetres / MM) > ABSURD_M:
            raise RefereeDecodeError("absurd_value", f"designated_position.{name} = {millimetres} mm")
        coordinates.append(millimetres / MM)
    return coordinates[0], coordinates[1]


def _us(seconds: float) -> int:
    return round(seconds * US)

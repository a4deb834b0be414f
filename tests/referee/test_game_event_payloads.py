"""Game-event payloads (ssl_protocols.md §3.5a): golden bytes from field numbers, records in SI units and
colours, our terms through the game state machine, round trips, and incomplete payloads that cost nothing else."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.model.game_events import (
    AimlessKick,
    BallLeftField,
    BotTooFastInStop,
    DefenderTooCloseToKickPoint,
    GameEventReport,
    Goal,
    NoProgressInGame,
    PlacementFailed,
    PlacementSucceeded,
    in_our_terms,
)
from robostack.model.world import Side, TeamColor
from robostack.referee.codec import PAYLOAD_TYPES, decode_referee, encode_referee
from robostack.referee.messages import GameEvent, RefereeCommand, RefereeMessage, Stage
from robostack.referee.state_machine import GameStateConfig, GameStateMachine
from tests.referee.test_codec import _team, messages
from tests.wire import f32, nested, text, uint

YELLOW, BLUE = TeamColor.YELLOW, TeamColor.BLUE


def point(field: int, x: float, y: float) -> bytes:
    """A GC Vector2 (metres): 1 x, 2 y, both float."""
    return nested(field, f32(1, x) + f32(2, y))


def event_bytes(field: int, payload: bytes, type_number: int) -> bytes:
    """A GameEvent in field-number order, as protobuf serialises: 40 type, 41 origin, 49 created, 50 id, and the
    payload in the ``oneof`` at ``field`` (2..44) among them."""
    parts = {
        40: uint(40, type_number),
        41: text(41, "autoref"),
        49: uint(49, 1_700_000_000_500_000),
        50: text(50, "id-1"),
        field: nested(field, payload),
    }
    return b"".join(parts[number] for number in sorted(parts))


# (oneof field number, payload bytes, Type number, the record) for each payload the codec reads
GOLDEN = [
    (6, uint(1, 2) + uint(2, 3) + point(3, 1.5, 3.0), 6, BallLeftField(BLUE, 3, (1.5, 3.0))),
    (7, uint(1, 1) + point(3, -4.5, 0.5), 7, BallLeftField(YELLOW, None, (-4.5, 0.5))),
    (11, uint(1, 1) + uint(2, 0) + point(3, 4.5, 1.0) + point(4, -1.0, 0.0), 11,
     AimlessKick(YELLOW, 0, (4.5, 1.0), (-1.0, 0.0))),
    (8, uint(1, 1) + uint(2, 4) + point(3, -4.5, 0.25) + point(4, -2.0, 0.5) + f32(5, 0.125) + uint(6, 1)
     + uint(7, 6) + uint(8, 1_700_000_000_250_000) + text(9, "nice"), 8,
     Goal(YELLOW, YELLOW, 4, (-4.5, 0.25), (-2.0, 0.5), 0.125, 6, 1_700_000_000.25, "nice")),
    (39, uint(1, 2), 39, Goal(BLUE)),
    (44, uint(1, 2) + f32(5, 0.5), 42, Goal(BLUE, max_ball_height=0.5)),
    (28, uint(1, 2) + uint(2, 7) + point(3, 0.5, -0.5) + f32(4, 2.5), 28, BotTooFastInStop(BLUE, 7, (0.5, -0.5), 2.5)),
    (29, uint(1, 1) + uint(2, 1) + point(3, 1.0, 1.0) + f32(4, 0.25), 29,
     DefenderTooCloseToKickPoint(YELLOW, 1, (1.0, 1.0), 0.25)),
    (5, uint(1, 2) + f32(2, 4.5) + f32(3, 0.0625) + f32(4, 3.0), 5, PlacementSucceeded(BLUE, 4.5, 0.0625, 3.0)),
    (3, uint(1, 1) + f32(2, 1.25) + f32(3, 0.5), 3, PlacementFailed(YELLOW, 1.25, 0.5)),
    (2, point(1, 2.0, -1.0) + f32(2, 10.0), 2, NoProgressInGame((2.0, -1.0), 10.0)),
]  # fmt: skip


def with_event(event: bytes) -> bytes:
    """A Referee with the required fields, then ``event`` (16), in field-number order as protobuf writes it:
    BALL_PLACEMENT_YELLOW in the first half."""
    return (
        uint(1, 1_700_000_001_000_000)
        + uint(2, 1)
        + uint(4, 16)
        + uint(5, 3)
        + uint(6, 1_700_000_000_000_000)
        + nested(7, _team("Yellow", 0))
        + nested(8, _team("Blue", 1))
        + nested(16, event)
    )


@pytest.mark.parametrize(("field", "payload", "type_number", "record"), GOLDEN)
def test_each_payload_decodes_from_hand_built_bytes_and_encodes_back_to_them(
    field, payload, type_number, record
):
    datagram = with_event(event_bytes(field, payload, type_number))
    (event,) = decode_referee(datagram).game_events
    assert event.payload == record and event.id == "id-1" and event.origin == ("autoref",)
    assert event.created_timestamp == 1_700_000_000.5
    assert encode_referee(decode_referee(datagram)) == datagram


def test_every_payload_field_the_codec_reads_has_a_golden_vector():
    assert {f"{type(record).__name__}" for *_, record in GOLDEN} == {
        t.__name__ for t in PAYLOAD_TYPES.values()
    }


def test_an_incomplete_payload_is_dropped_and_the_packet_kept():
    no_team = with_event(event_bytes(8, uint(2, 4), 8))  # a Goal without its required by_team
    half_point = with_event(event_bytes(6, uint(1, 2) + nested(3, f32(1, 1.0)), 6))  # location without y
    for datagram in (no_team, half_point):
        message = decode_referee(datagram)
        assert message.command is RefereeCommand.BALL_PLACEMENT_YELLOW  # the command is not lost
        (event,) = message.game_events
        assert event.type is not None and event.payload is None


def test_a_payload_that_disagrees_with_the_type_or_is_not_finite_reads_as_none():
    other = with_event(event_bytes(8, uint(1, 1), 6))  # a Goal on a BALL_LEFT_FIELD_TOUCH_LINE
    (event,) = decode_referee(other).game_events
    assert event.type == "BALL_LEFT_FIELD_TOUCH_LINE" and event.payload is None
    nan = with_event(event_bytes(6, uint(1, 1) + point(3, math.nan, 0.0), 6))
    (event,) = decode_referee(nan).game_events
    assert event.payload == BallLeftField(YELLOW, None, None)
    unknown = with_event(event_bytes(6, uint(1, 0), 6))  # Team UNKNOWN
    (event,) = decode_referee(unknown).game_events
    assert event.payload == BallLeftField(None)
    assert encode_referee(decode_referee(unknown)) == unknown


def test_the_encoder_refuses_a_payload_its_type_cannot_carry():
    message = RefereeMessage(0.0, Stage.NORMAL_FIRST_HALF, RefereeCommand.STOP, 0, 0.0,
                             game_events=(GameEvent("GOAL", payload=BallLeftField(BLUE)),))  # fmt: skip
    with pytest.raises(ValueError, match="GOAL"):
        encode_referee(message)


# -- our terms -----------------------------------------------------------------------------------------------


def test_colours_become_us_and_them_and_positions_our_frame():
    goal = Goal(YELLOW, BLUE, 2, (-4.5, 0.5), (1.0, -1.0), 0.1)
    assert in_our_terms(goal, BLUE, False) == Goal(Side.THEM, Side.US, 2, (4.5, -0.5), (-1.0, 1.0), 0.1)
    assert in_our_terms(goal, YELLOW, True) == Goal(Side.US, Side.THEM, 2, (-4.5, 0.5), (1.0, -1.0), 0.1)
    assert in_our_terms(NoProgressInGame((1.0, 2.0), 3.0), BLUE, False) == NoProgressInGame((-1.0, -2.0), 3.0)


def test_the_game_state_carries_the_events_in_our_terms():
    event = GameEvent(
        "BALL_LEFT_FIELD_GOAL_LINE", created_timestamp=5.0, payload=BallLeftField(BLUE, 1, (4.5, 1.0))
    )
    message = RefereeMessage(1.0, Stage.NORMAL_FIRST_HALF, RefereeCommand.STOP, 1, 1.0,
                             blue_team_on_positive_half=True, game_events=(event,))  # fmt: skip
    machine = GameStateMachine(GameStateConfig(our_color=BLUE))
    machine.update(message, 0.0)
    state = machine.state(0.0)
    # blue's goal is at +x: blue attacks -x, so our frame turns the field
    expected = GameEventReport("BALL_LEFT_FIELD_GOAL_LINE", 5.0, BallLeftField(Side.US, 1, (-4.5, -1.0)))
    assert state.game_events == (expected,)
    assert machine.state(0.1).game_events is state.game_events  # converted once per packet
    unknown = GameStateMachine(GameStateConfig(our_name="nobody"))
    unknown.update(message, 0.0)
    assert unknown.state(0.0).game_events == ()  # not before our colour is known


# -- round trips ---------------------------------------------------------------------------------------------

teams = st.none() | st.sampled_from([YELLOW, BLUE])
ids = st.none() | st.integers(0, 15)
f32s = st.none() | st.integers(-(2**20), 2**20).map(lambda n: n / 1024.0)  # exact in float32
points = st.none() | st.tuples(*[st.integers(-(2**16), 2**16).map(lambda n: n / 1024.0)] * 2)
times = st.none() | st.integers(0, 2**53 // 1000).map(lambda us: us / 1e6)
PAYLOADS = {
    BallLeftField: st.builds(BallLeftField, teams, ids, points),
    AimlessKick: st.builds(AimlessKick, teams, ids, points, points),
    Goal: st.builds(
        Goal,
        teams,
        teams,
        ids,
        points,
        points,
        f32s,
        st.none() | st.integers(0, 16),
        times,
        st.none() | st.text(max_size=10),
    ),
    BotTooFastInStop: st.builds(BotTooFastInStop, teams, ids, points, f32s),
    DefenderTooCloseToKickPoint: st.builds(DefenderTooCloseToKickPoint, teams, ids, points, f32s),
    PlacementSucceeded: st.builds(PlacementSucceeded, teams, f32s, f32s, f32s),
    PlacementFailed: st.builds(PlacementFailed, teams, f32s, f32s),
    NoProgressInGame: st.builds(NoProgressInGame, points, f32s),
}
events_with_payloads = st.sampled_from(sorted(PAYLOAD_TYPES)).flatmap(
    lambda name: st.builds(
        GameEvent,
        type=st.just(name.upper()),
        id=st.none() | st.text(max_size=8),
        created_timestamp=times,
        payload=PAYLOADS[PAYLOAD_TYPES[name]],
    )
)


@given(messages, st.lists(events_with_payloads, max_size=4).map(tuple))
def test_events_with_payloads_survive_the_wire(message: RefereeMessage, events: tuple[GameEvent, ...]):
    message = replace(message, game_events=events)
    assert decode_referee(encode_referee(message)) == message

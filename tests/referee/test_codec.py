"""Referee codec: golden bytes built by hand, closed enums, round trips, fuzz."""

from __future__ import annotations

import contextlib

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robostack.referee.codec import RefereeDecodeError, decode_referee, encode_referee
from robostack.referee.messages import (
    GameEvent,
    HullColor,
    MatchType,
    RefereeCommand,
    RefereeMessage,
    Stage,
    TeamInfo,
)
from tests.wire import LENGTH, f32, nested, sint, tag, text, uint, varint


def _team(name: str, score: int, extra: bytes = b"") -> bytes:
    return (
        text(1, name)
        + uint(2, score)
        + uint(3, 0)
        + uint(5, 1)
        + uint(6, 4)
        + uint(7, 300_000_000)
        + uint(8, 1)
        + extra
    )


PACKED_CARDS = (
    tag(4, LENGTH) + varint(5) + varint(90_000_000) + varint(1)
)  # 90 s (4 bytes), 1 µs (1 byte), packed
EVENT = (
    uint(40, 41)
    + text(50, "ev-1")
    + text(41, "TIGERs AutoRef")
    + uint(49, 1_700_000_000_000_001)
    + nested(43, uint(1, 2))
)
REFEREE = (
    text(18, "gc-uuid")
    + uint(19, 2)
    + uint(1, 1_700_000_000_123_456)
    + uint(2, 1)
    + sint(3, -2_500_000)
    + uint(4, 16)
    + uint(5, 17)
    + uint(6, 1_700_000_000_000_000)
    + nested(7, _team("TIGERs Mannheim", 2, PACKED_CARDS + uint(9, 3) + uint(12, 1) + uint(13, 10)))
    + nested(8, _team("ER-Force", 1))
    + nested(9, f32(1, 1500.0) + f32(2, -750.0))
    + uint(10, 1)
    + uint(12, 9)
    + nested(16, EVENT)
    + uint(15, (-1_000_000) & (2**64 - 1))  # int64: a negative value is ten varint bytes
    + text(20, "Ball placement")
)


def test_a_hand_built_referee_datagram_decodes_to_seconds_and_metres() -> None:
    message = decode_referee(REFEREE)
    assert message == RefereeMessage(
        packet_timestamp=1_700_000_000.123456,
        stage=Stage.NORMAL_FIRST_HALF,
        command=RefereeCommand.BALL_PLACEMENT_YELLOW,
        command_counter=17,
        command_timestamp=1_700_000_000.0,
        yellow=TeamInfo(
            name="TIGERs Mannheim",
            score=2,
            yellow_card_times=(90.0, 1e-6),
            yellow_cards=1,
            timeouts=4,
            timeout_time=300.0,
            goalkeeper=1,
            foul_counter=3,
            can_place_ball=True,
            max_allowed_bots=10,
        ),
        blue=TeamInfo("ER-Force", 1, 0, (), 1, 4, 300.0, 1),
        stage_time_left=-2.5,
        designated_position=(1.5, -0.75),
        blue_team_on_positive_half=True,
        next_command=RefereeCommand.DIRECT_FREE_BLUE,
        current_action_time_remaining=-1.0,
        source_identifier="gc-uuid",
        status_message="Ball placement",
        match_type=MatchType.ELIMINATION_PHASE,
        game_events=(
            GameEvent(
                type="BOUNDARY_CROSSING",
                id="ev-1",
                origin=("TIGERs AutoRef",),
                created_timestamp=1_700_000_000.000001,
            ),
        ),
    )


def test_unpacked_yellow_card_times_are_accepted_too() -> None:
    unpacked = uint(4, 90_000_000) + uint(4, 1)
    datagram = REFEREE.replace(nested(8, _team("ER-Force", 1)), nested(8, _team("ER-Force", 1, unpacked)))
    assert decode_referee(datagram).blue.yellow_card_times == (90.0, 1e-6)


def test_a_2013_refbox_packet_with_only_fields_one_to_eight_decodes() -> None:
    old = (
        uint(1, 5)
        + uint(2, 0)
        + uint(4, 0)
        + uint(5, 0)
        + uint(6, 5)
        + nested(7, _team("", 0))
        + nested(8, _team("", 0))
    )
    message = decode_referee(old)
    assert (message.stage, message.command, message.stage_time_left, message.match_type) == (
        Stage.NORMAL_FIRST_HALF_PRE, RefereeCommand.HALT, None, None,
    )  # fmt: skip


@pytest.mark.parametrize(
    ("datagram", "kind"),
    [
        (b"", "empty"),
        (b"\x08", "not_protobuf"),
        (REFEREE[:-4], "not_protobuf"),
        (uint(1, 5) + uint(2, 0), "missing_required"),
        (REFEREE.replace(uint(4, 16), uint(4, 18)), "unknown_enum"),  # a command newer than our schema
        (REFEREE.replace(uint(2, 1), uint(2, 99)), "unknown_enum"),
        (REFEREE.replace(uint(12, 9), uint(12, 77)), "unknown_enum"),
        (REFEREE.replace(f32(1, 1500.0), f32(1, float("nan"))), "non_finite"),
        (REFEREE.replace(f32(1, 1500.0), f32(1, 2.0e6)), "absurd_value"),
    ],
)
def test_unusable_datagrams_are_rejected_by_kind(datagram: bytes, kind: str) -> None:
    with pytest.raises(RefereeDecodeError) as caught:
        decode_referee(datagram)
    assert caught.value.kind == kind


def test_an_unknown_game_event_type_keeps_the_event_without_a_type() -> None:
    datagram = REFEREE.replace(nested(16, EVENT), nested(16, EVENT.replace(uint(40, 41), uint(40, 200))))
    (event,) = decode_referee(datagram).game_events
    assert event.type is None and event.id == "ev-1"


# --- round trips --------------------------------------------------------------------------------------------

micros = st.integers(0, 2**53 // 1000).map(lambda us: us / 1e6)
signed_micros = st.integers(-(2**40), 2**40).map(lambda us: us / 1e6)
u32 = st.integers(0, 2**32 - 1)
u32_seconds = u32.map(lambda us: us / 1e6)
text_st = st.text(max_size=20)
teams = st.builds(
    TeamInfo,
    name=text_st,
    score=u32,
    red_cards=u32,
    yellow_card_times=st.lists(u32_seconds, max_size=3).map(tuple),
    yellow_cards=u32,
    timeouts=u32,
    timeout_time=u32_seconds,
    goalkeeper=u32,
    foul_counter=st.none() | u32,
    ball_placement_failures=st.none() | u32,
    can_place_ball=st.none() | st.booleans(),
    max_allowed_bots=st.none() | u32,
    bot_substitution_intent=st.none() | st.booleans(),
    ball_placement_failures_reached=st.none() | st.booleans(),
    bot_substitution_allowed=st.none() | st.booleans(),
    bot_substitutions_left=st.none() | u32,
    bot_substitution_time_left=st.none() | u32_seconds,
    hull_color=st.none() | st.sampled_from(HullColor),
)
events = st.builds(
    GameEvent,
    type=st.none()
    | st.sampled_from(["GOAL", "BOT_CRASH_UNIQUE", "PLACEMENT_FAILED", "UNKNOWN_GAME_EVENT_TYPE"]),
    id=st.none() | text_st,
    origin=st.lists(text_st, max_size=2).map(tuple),
    created_timestamp=st.none() | micros,
)
# float32 millimetres: integers up to 2^24 mm are exact
positions = st.tuples(*[st.integers(-(2**16), 2**16).map(lambda mm: mm / 1000.0)] * 2)
messages = st.builds(
    RefereeMessage,
    packet_timestamp=micros,
    stage=st.sampled_from(Stage),
    command=st.sampled_from(RefereeCommand),
    command_counter=u32,
    command_timestamp=micros,
    yellow=teams,
    blue=teams,
    stage_time_left=st.none() | signed_micros,
    designated_position=st.none() | positions,
    blue_team_on_positive_half=st.none() | st.booleans(),
    next_command=st.none() | st.sampled_from(RefereeCommand),
    current_action_time_remaining=st.none() | signed_micros,
    source_identifier=st.none() | text_st,
    status_message=st.none() | text_st,
    match_type=st.none() | st.sampled_from(MatchType),
    game_events=st.lists(events, max_size=3).map(tuple),
)


@given(messages)
def test_referee_messages_survive_the_wire(message: RefereeMessage) -> None:
    assert decode_referee(encode_referee(message)) == message


@given(messages)
def test_decoding_then_encoding_gives_the_same_bytes(message: RefereeMessage) -> None:
    datagram = encode_referee(message)
    assert encode_referee(decode_referee(datagram)) == datagram


# --- fuzz ---------------------------------------------------------------------------------------------------


def _decode_or_reject(datagram: bytes) -> None:
    with contextlib.suppress(RefereeDecodeError):
        decode_referee(datagram)


@given(st.binary(max_size=512))
def test_random_bytes_only_raise_our_error(datagram: bytes) -> None:
    _decode_or_reject(datagram)


@given(st.data())
def test_truncations_and_bit_flips_only_raise_our_error(data: st.DataObject) -> None:
    _decode_or_reject(REFEREE[: data.draw(st.integers(0, len(REFEREE)))])
    flipped = bytearray(REFEREE)
    for position in data.draw(st.lists(st.integers(0, len(REFEREE) * 8 - 1), min_size=1, max_size=8)):
        flipped[position // 8] ^= 1 << position % 8
    _decode_or_reject(bytes(flipped))

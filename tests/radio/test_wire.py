"""The model ↔ wire conversion: one kick table serves the stack (sending) and the sim's firmware (reading)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from firmware_proto import FrameError, Kick, RadioFrame, frames
from robostack.model import Command, KickKind
from robostack.radio.wire import WireConverter, kick_from_wire, kick_to_wire


@pytest.mark.parametrize("kind", list(KickKind))
def test_every_kick_maps_to_the_wire_and_back(kind: KickKind) -> None:
    assert kick_from_wire(kick_to_wire(kind)) is kind


def test_the_kick_table_covers_every_wire_code() -> None:
    assert {kick_to_wire(kind) for kind in KickKind} == set(Kick)


def test_out_of_range_values_are_clamped_and_a_nan_becomes_a_stop() -> None:
    convert = WireConverter()
    record = convert(Command(1, vx=99.0, kick=KickKind.CHIP, kick_speed=3.0))
    assert record.kick is Kick.CHIP and record.vx < 99.0 and convert.clamped["vx"] == 1
    assert convert(Command(2, vy=math.nan)).stop and convert.stopped == 1


_ANY = st.one_of(
    st.floats(-40.0, 40.0), st.floats(), st.integers(-10, 10), st.sampled_from([0.0, -0.0, 5.0, -5.0, 0.0005])
)


@given(
    st.lists(
        st.builds(
            Command,
            robot_id=st.one_of(st.integers(-1, 17), st.just(True)),
            vx=_ANY,
            vy=_ANY,
            omega=_ANY,
            kick=st.sampled_from(KickKind),
            kick_speed=_ANY,
            dribbler=_ANY,
            stop=st.booleans(),
        ),
        max_size=12,
    )
)
def test_the_words_packed_with_the_records_are_the_records_words(commands: list[Command]) -> None:
    """What the converter packs from the values it checked is what the records pack to, and the frame the link
    encodes with those words is the frame of the records (or the same error)."""
    converter, plain = WireConverter(), WireConverter()
    records, words = converter.frame(commands)
    assert records == tuple(plain(command) for command in commands)
    assert (converter.clamped, converter.stopped) == (plain.clamped, plain.stopped)
    for record, word in zip(records, words, strict=True):
        try:
            expected: int | None = record.word()
        except FrameError:
            expected = None
        assert word == expected
    try:
        wire: object = frames.encode(RadioFrame(7, records))
    except FrameError as error:
        wire = (error.kind, error.field)
    try:
        fast: object = frames.encode_commands(7, records, words)
    except FrameError as error:
        fast = (error.kind, error.field)
    assert fast == wire

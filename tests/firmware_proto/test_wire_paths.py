"""The sender's and the base station's one-pass encoders, and the CRC residue check, agree with the frames."""

from __future__ import annotations

import dataclasses
import zlib
from collections.abc import Callable

import pytest
from hypothesis import given
from hypothesis import strategies as st

from firmware_proto import (
    ErrorKind,
    FrameError,
    Kick,
    RadioFrame,
    RobotCommand,
    Telemetry,
    TelemetryFrame,
    codegen,
    frames,
)
from firmware_proto.fields import TELEMETRY
from firmware_proto.records import pack_command, pack_command_trusted, pack_telemetry, pack_telemetry_values
from tests.firmware_proto.strategies import commands, radio_frames, telemetry

_ANY_NUMBER = st.one_of(st.floats(-40.0, 40.0), st.floats(), st.integers(-10, 10))


def _outcome(encode: Callable[[], bytes]) -> object:
    """What an encoder gives: its bytes, or the kind and field of its error."""
    try:
        return encode()
    except FrameError as error:
        return (error.kind, error.field)


@given(radio_frames())
def test_encode_commands_gives_the_frame_s_wire_bytes(frame: RadioFrame) -> None:
    assert frames.encode_commands(frame.seq, frame.commands) == frames.encode(frame)
    assert frames.encode_commands(frame.seq, list(frame.commands)) == frames.encode(frame)


@given(
    st.one_of(st.integers(-2, 0x10001), st.just(True), st.floats(0, 10)),
    st.lists(
        st.builds(
            RobotCommand,
            robot_id=st.one_of(st.integers(-1, 16), st.just(True)),
            vx=_ANY_NUMBER,
            kick=st.one_of(st.sampled_from(Kick), st.integers(-1, 3)),
            stop=st.one_of(st.booleans(), st.integers(0, 1)),
        ),
        max_size=18,
    ),
)
def test_encode_commands_gives_the_frame_s_bytes_or_its_error(seq: int, records: list[RobotCommand]) -> None:
    """Whatever it is given (a bad seq, too many commands, a robot twice, a bad value), the same outcome."""
    expected = _outcome(lambda: frames.encode(RadioFrame(seq, tuple(records))))
    assert _outcome(lambda: frames.encode_commands(seq, tuple(records))) == expected


@given(st.lists(telemetry, max_size=16))
def test_encode_telemetry_gives_each_report_s_frame_back_to_back(reports: list[Telemetry]) -> None:
    expected = b"".join(frames.encode(TelemetryFrame(report)) for report in reports)
    assert frames.encode_telemetry([report.word() for report in reports]) == expected


@given(telemetry)
def test_the_value_packer_gives_the_record_packer_s_word(record: Telemetry) -> None:
    values = [getattr(record, f.name) for f in dataclasses.fields(Telemetry)]
    assert pack_telemetry_values(*values) == pack_telemetry(record)


@given(
    st.builds(
        Telemetry,
        robot_id=st.one_of(st.integers(-1, 16), st.just(False)),
        seq_echo=st.integers(-1, 0x10000),
        battery=_ANY_NUMBER,
        ball_in_dribbler=st.one_of(st.booleans(), st.integers(0, 1)),
        faults=st.integers(-1, 256),
    )
)
def test_the_value_packer_leaves_what_the_record_packer_leaves(record: Telemetry) -> None:
    values = [getattr(record, f.name) for f in dataclasses.fields(Telemetry)]
    assert pack_telemetry_values(*values) == pack_telemetry(record)


def test_a_value_packer_must_name_every_field_once() -> None:
    with pytest.raises(ValueError, match="every field once"):
        codegen.compile_value_packer(TELEMETRY, ["robot_id", "robot_id"])


@given(st.binary(max_size=40), st.binary(min_size=4, max_size=4))
def test_the_crc_residue_holds_exactly_for_the_right_trailer(body: bytes, trailer: bytes) -> None:
    """One CRC over the whole payload: the residue iff the trailer is the body's CRC (what unpack relies on)."""
    right = zlib.crc32(body).to_bytes(4, "little")
    assert zlib.crc32(body + right) == frames._CRC_RESIDUE
    assert (zlib.crc32(body + trailer) == frames._CRC_RESIDUE) == (trailer == right)


@given(telemetry, st.binary(min_size=6, max_size=6), st.integers(0, 3))
def test_a_telemetry_payload_decodes_as_its_body_says(record: Telemetry, raw: bytes, version: int) -> None:
    """The inline telemetry path gives the frame ``unpack_body`` gives, or its error, for any record bytes."""
    for body in (bytes((1, 2)) + record.pack(), bytes((version, 2)) + raw):
        payload = body + zlib.crc32(body).to_bytes(4, "little")
        try:
            expected: object = TelemetryFrame.unpack_body(payload) if payload[0] == 1 else ErrorKind.VERSION
        except FrameError as error:
            expected = error.kind
        try:
            decoded: object = frames.unpack(payload)
        except FrameError as error:
            decoded = error.kind
        assert decoded == expected


@given(commands(), st.integers(0, 0xFFFF))
def test_a_damaged_crc_is_reported_with_both_sums(command: RobotCommand, seq: int) -> None:
    payload = bytearray(RadioFrame(seq, (command,)).pack())
    payload[-1] ^= 0x40
    with pytest.raises(FrameError) as caught:
        frames.unpack(bytes(payload))
    body = bytes(payload[:-4])
    assert caught.value.kind is ErrorKind.CRC
    assert (
        caught.value.detail == f"CRC-32 {zlib.crc32(body):08x} != received {bytes(payload[-4:])[::-1].hex()}"
    )


@given(commands())
def test_the_trusted_packer_gives_the_checked_packer_s_word_for_legal_values(command: RobotCommand) -> None:
    values = [getattr(command, f.name) for f in dataclasses.fields(RobotCommand)]
    assert pack_command_trusted(*values) == pack_command(command)
    assert "return None" not in pack_command_trusted.__source__  # type: ignore[attr-defined]

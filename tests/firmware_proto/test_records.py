"""RobotCommand and Telemetry: round trips within the declared resolution, and encoder rejections."""

from __future__ import annotations

import math
from decimal import ROUND_HALF_UP, Decimal

import pytest
from hypothesis import given
from hypothesis import strategies as st

from firmware_proto import ErrorKind, FrameError, Kick, RobotCommand, RobotFault, Telemetry
from firmware_proto.fields import COMMAND, TELEMETRY, round_half_away
from tests.firmware_proto.strategies import commands, telemetry

STEP = {field.name: 1 / field.per_unit for layout in (COMMAND, TELEMETRY) for field in layout.fields}


@given(commands())
def test_command_round_trip_is_within_half_a_step(command: RobotCommand) -> None:
    data = command.pack()
    assert len(data) == 8
    back = RobotCommand.unpack(data)
    for name in ("vx", "vy", "omega", "kick_speed", "dribbler"):
        assert abs(getattr(back, name) - getattr(command, name)) <= STEP[name] / 2 + 1e-12, name
    assert (back.robot_id, back.kick, back.stop, back.estop) == (
        command.robot_id,
        command.kick,
        command.stop,
        command.estop,
    )
    assert back.pack() == data  # decoding gives a fixed point of quantisation


@given(telemetry)
def test_telemetry_round_trip(record: Telemetry) -> None:
    data = record.pack()
    back = Telemetry.unpack(data)
    assert len(data) == 6
    assert abs(back.battery - record.battery) <= 0.0005 + 1e-12
    assert (back.robot_id, back.seq_echo, back.faults) == (record.robot_id, record.seq_echo, record.faults)
    assert (back.ball_in_dribbler, back.kicker_charged) == (record.ball_in_dribbler, record.kicker_charged)
    assert back.pack() == data


@given(st.floats(-1e6, 1e6, allow_nan=False))
def test_round_half_away_matches_exact_decimal_rounding(value: float) -> None:
    exact = Decimal(value).quantize(Decimal(1), rounding=ROUND_HALF_UP)  # HALF_UP in Decimal is away from 0
    assert round_half_away(value) == int(exact)


def test_halves_round_away_from_zero() -> None:
    assert [round_half_away(x) for x in (0.5, -0.5, 1.5, -1.5, 2.5, 0.49999999999999994)] == [
        1,
        -1,
        2,
        -2,
        3,
        0,
    ]


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("vx", math.nan),
        ("vx", math.inf),
        ("vy", -math.inf),
        ("vx", 5.0001),
        ("vy", -5.0001),
        ("omega", 30.01),
        ("kick_speed", -0.01),
        ("kick_speed", 6.51),
        ("dribbler", 1.01),
        ("vx", "1.0"),
        ("vx", True),
        ("stop", 1),
        ("robot_id", 16),
        ("robot_id", -1),
        ("robot_id", 3.0),
        ("kick", 3),
        ("kick", "flat"),
        ("vx", 10**400),
    ],
)
def test_encoding_a_bad_value_is_an_error_naming_the_field(field: str, value: object) -> None:
    command = RobotCommand(**{"robot_id": 1, field: value})  # type: ignore[arg-type]
    with pytest.raises(FrameError) as caught:
        command.pack("commands[4]")
    assert caught.value.kind is ErrorKind.VALUE
    assert caught.value.field == f"commands[4].{field}"
    assert f"commands[4].{field}" in str(caught.value)


def test_the_codec_does_not_clamp() -> None:
    with pytest.raises(FrameError):
        RobotCommand(robot_id=0, vx=5.2).pack()


def test_extremes_are_exact() -> None:
    command = RobotCommand(15, 5.0, -5.0, 30.0, Kick.CHIP, 6.5, 1.0, True, True)
    assert RobotCommand.unpack(command.pack()) == command


def test_telemetry_rejects_reserved_bits_and_bad_values() -> None:
    data = bytearray(Telemetry(1, 2).pack())
    data[0] |= 0x80
    with pytest.raises(FrameError) as caught:
        Telemetry.unpack(bytes(data))
    assert caught.value.kind is ErrorKind.RANGE
    with pytest.raises(FrameError, match=r"telemetry\.faults"):
        Telemetry(1, 2, faults=RobotFault(256)).pack()
    with pytest.raises(FrameError, match=r"telemetry\.seq_echo"):
        Telemetry(1, 70000).pack()


@given(st.binary(min_size=8, max_size=8))
def test_unpack_fast_path_agrees_with_the_table_on_any_bytes(data: bytes) -> None:
    try:
        codes = COMMAND.unpack(data, "command")
    except FrameError as error:
        with pytest.raises(FrameError) as caught:
            RobotCommand.unpack(data)
        assert (caught.value.kind, caught.value.field) == (error.kind, error.field)
        return
    command = RobotCommand.unpack(data)
    fields = COMMAND.fields
    values = [getattr(command, f.name) for f in fields]
    assert [
        int(v) if f.per_unit == 1 else v * f.per_unit for f, v in zip(fields, values, strict=True)
    ] == pytest.approx(codes)
    assert command.pack() == data

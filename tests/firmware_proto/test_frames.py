"""Frames on serial (payload, CRC, COBS) and on CAN: round trips, the spec's example, the spec's tables."""

from __future__ import annotations

import re
import zlib
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import firmware_proto
from firmware_proto import (
    CanAssembler,
    CanFrame,
    ErrorKind,
    FrameError,
    RadioFrame,
    RobotCommand,
    TelemetryFrame,
    can_mapping,
    cobs,
    fields,
    frames,
)
from tests.firmware_proto.strategies import frames as any_frame
from tests.firmware_proto.strategies import radio_frames

SPEC = Path(firmware_proto.__file__).parent / "SPEC.md"


def _same_codes(a: firmware_proto.Frame, b: firmware_proto.Frame) -> bool:
    return a.pack() == b.pack()


@given(any_frame)
def test_serial_round_trip(frame: firmware_proto.Frame) -> None:
    wire = frames.encode(frame)
    assert wire[-1] == 0 and 0 not in wire[:-1]
    assert len(wire) <= frames.MAX_WIRE
    back = frames.decode(wire)
    assert type(back) is type(frame)
    assert _same_codes(back, frame)
    assert frames.decode(frames.encode(back)) == back


@given(any_frame)
def test_can_round_trip(frame: firmware_proto.Frame) -> None:
    can_frames = can_mapping.encode(frame)
    assert all(len(c.data) <= 8 and c.arbitration_id < 0x800 for c in can_frames)
    back = can_mapping.decode(can_frames)
    assert _same_codes(back, frame)
    assert can_mapping.decode([CanFrame.parse(str(c)) for c in can_frames]) == back


@given(st.lists(any_frame, max_size=8))
def test_can_assembler_reassembles_a_bus(sent: list[firmware_proto.Frame]) -> None:
    assembler = CanAssembler()
    bus = [can_frame for frame in sent for can_frame in can_mapping.encode(frame)]
    got = assembler.feed(bus)
    assert [g.pack() for g in got] == [s.pack() for s in sent]
    assert not assembler.errors


def test_can_assembler_drops_an_incomplete_frame() -> None:
    frame = RadioFrame(5, (RobotCommand(1), RobotCommand(2)))
    header, first, _second = can_mapping.encode(frame)
    assembler = CanAssembler()
    assert assembler.feed([header, first, *can_mapping.encode(frame)]) == [RadioFrame.unpack(frame.pack())]
    assert assembler.errors == {ErrorKind.LENGTH: 1}


@given(st.binary(max_size=600))
def test_cobs_round_trip(data: bytes) -> None:
    encoded = cobs.encode(data)
    assert 0 not in encoded
    assert len(encoded) <= cobs.encoded_size(len(data))
    assert cobs.decode(encoded) == data


def test_crc_is_the_ieee_crc32() -> None:
    assert frames.crc32(b"123456789") == 0xCBF43926 == zlib.crc32(b"123456789")


def test_the_worked_example_of_the_spec() -> None:
    frame = RadioFrame(17, (RobotCommand(3, vx=1.25, vy=-0.5, omega=2.0, dribbler=0.5),))
    # Built by hand from SPEC.md §3.1, independent of the codec's field table.
    word = 3 | 1250 << 8 | ((-500) & 0x3FFF) << 22 | 500 << 36 | 25 << 58
    assert word == 0x64001F4F8304E203
    body = bytes((1, 1, 17, 0, 1)) + word.to_bytes(8, "little")
    assert frame.pack() == body + zlib.crc32(body).to_bytes(4, "little")
    assert frames.encode(frame).hex(" ") == "04 01 01 11 08 01 03 e2 04 83 4f 1f 06 64 ce ed f1 d8 00"
    assert [str(c) for c in can_mapping.encode(frame)] == ["100#01110001", "113#03E204834F1F0064"]
    spec = SPEC.read_text()
    assert "04 01 01 11 08 01 03 e2 04 83 4f 1f 06 64 ce ed f1 d8 00" in spec
    assert "0x64001F4F8304E203" in spec


@pytest.mark.parametrize("layout", fields.LAYOUTS, ids=lambda layout: layout.name)
def test_spec_tables_are_the_codec_tables(layout: fields.Layout) -> None:
    spec = SPEC.read_text()
    match = re.search(rf"<!-- table: {layout.name} .*?-->\n(.*?)\n<!-- end table -->", spec, re.DOTALL)
    assert match, f"SPEC.md has no table for {layout.name}"
    assert match.group(1) == fields.markdown_table(layout)


def test_layouts_fit_their_records_without_overlap() -> None:
    for layout in fields.LAYOUTS:
        used = 0
        for field in layout.fields:
            bits = ((1 << field.width) - 1) << field.offset
            assert not used & bits, field.name
            used |= bits
            assert field.offset + field.width <= 8 * layout.size
            limit = 1 << (field.width - 1) if field.signed else 1 << field.width
            assert -limit <= field.code_min and field.code_max < limit, field.name
    assert fields.COMMAND.size == 8  # one classic CAN frame


def test_resolution_is_what_the_issue_asks() -> None:
    table = fields.COMMAND.by_name()
    assert 1 / table["vx"].per_unit <= 0.001 and 1 / table["vy"].per_unit <= 0.001
    assert (table["vx"].minimum, table["vx"].maximum) == (-5.0, 5.0)
    assert (table["omega"].minimum, table["omega"].maximum) == (-30.0, 30.0)
    assert table["kick_speed"].maximum == 6.5


@given(radio_frames(max_commands=15), st.data())
def test_no_robot_twice(frame: RadioFrame, data: st.DataObject) -> None:
    if not frame.commands:
        return
    again = data.draw(st.sampled_from(frame.commands)).robot_id
    twice = RadioFrame(frame.seq, (*frame.commands, RobotCommand(again)))
    with pytest.raises(FrameError, match="twice") as caught:
        twice.pack()
    assert caught.value.field == f"commands[{len(frame.commands)}].robot_id"


def test_sixteen_commands_at_most() -> None:
    seventeen = RadioFrame(1, tuple(RobotCommand(i % 16) for i in range(17)))
    with pytest.raises(FrameError) as caught:
        seventeen.pack()
    assert caught.value.field == "commands"


def test_unpack_of_the_wrong_kind_is_an_error() -> None:
    telemetry = TelemetryFrame(firmware_proto.Telemetry(1, 2))
    with pytest.raises(FrameError) as caught:
        RadioFrame.unpack(telemetry.pack())
    assert caught.value.kind is ErrorKind.FRAME_KIND


@pytest.mark.parametrize(
    ("data", "encoded"),
    [  # the examples of Cheshire & Baker's paper as listed on Wikipedia's COBS page
        (b"\x00", "0101"),
        (b"\x00\x00", "010101"),
        (b"\x00\x11\x00", "01021101"),
        (b"\x11\x22\x00\x33", "0311220233"),
        (b"\x11\x22\x33\x44", "0511223344"),
        (b"\x11\x00\x00\x00", "02110101 01".replace(" ", "")),
        (bytes(range(1, 255)), "ff" + bytes(range(1, 255)).hex()),
        (bytes(range(0, 255)), "01ff" + bytes(range(1, 255)).hex()),
        (bytes(range(1, 256)), "ff" + bytes(range(1, 255)).hex() + "02ff"),
        (bytes(range(2, 256)) + b"\x00", "ff" + bytes(range(2, 256)).hex() + "0101"),
        (bytes(range(3, 256)) + b"\x00\x01", "fe" + bytes(range(3, 256)).hex() + "0201"),
    ],
)
def test_cobs_is_canonical(data: bytes, encoded: str) -> None:
    assert cobs.encode(data).hex() == encoded
    assert cobs.decode(bytes.fromhex(encoded)) == data

"""The streaming serial decoder: any chunking, garbage, partial and oversized frames; errors counted."""

from __future__ import annotations

import itertools

from hypothesis import given
from hypothesis import strategies as st

from firmware_proto import ErrorKind, RadioFrame, RobotCommand, StreamDecoder, frames
from tests.firmware_proto.strategies import frames as any_frame


def _chunks(data: bytes, cuts: list[int]) -> list[bytes]:
    points = sorted({0, len(data), *(c % (len(data) + 1) for c in cuts)})
    return [data[a:b] for a, b in itertools.pairwise(points)]


@given(st.lists(any_frame, max_size=10), st.lists(st.integers(0, 10_000), max_size=30))
def test_any_chunking_gives_the_same_frames(sent: list[frames.Frame], cuts: list[int]) -> None:
    stream = b"".join(frames.encode(frame) for frame in sent)
    decoder = StreamDecoder()
    got = [frame for chunk in _chunks(stream, cuts) for frame in decoder.feed(chunk)]
    assert [g.pack() for g in got] == [s.pack() for s in sent]
    assert not decoder.errors and decoder.pending == 0


@given(any_frame, st.binary(max_size=200), any_frame)
def test_resynchronises_after_garbage(first: frames.Frame, garbage: bytes, second: frames.Frame) -> None:
    decoder = StreamDecoder()
    got = decoder.feed(frames.encode(first) + garbage + b"\x00" + frames.encode(second))
    assert got[0].pack() == first.pack()
    assert got[-1].pack() == second.pack()
    # the garbage can only have yielded frames that are themselves valid (and then re-encode identically)
    assert all(frames.decode(frames.encode(g)) == g for g in got)


def test_each_error_kind_is_counted() -> None:
    good = frames.encode(RadioFrame(1, (RobotCommand(2, vx=1.0),)))
    corrupted = bytearray(good)
    corrupted[-2] ^= 0x01 if corrupted[-2] != 1 else 0x02  # a CRC byte, never made 0x00
    decoder = StreamDecoder()
    got = decoder.feed(
        good + bytes(corrupted) + b"\x05\x01\x00" + b"\x01" * 400 + b"\x00" + b"\x00\x00" + good
    )
    assert len(got) == 2
    assert decoder.errors == {ErrorKind.CRC: 1, ErrorKind.COBS: 1, ErrorKind.OVERSIZED: 1}
    assert decoder.frames == 2


def test_oversized_run_costs_bounded_memory_and_is_counted_once() -> None:
    decoder = StreamDecoder()
    for _ in range(100):
        decoder.feed(b"\x7f" * 97)
        assert decoder.pending <= frames.MAX_WIRE
    assert decoder.errors == {ErrorKind.OVERSIZED: 1}
    good = frames.encode(RadioFrame(9))
    assert decoder.feed(b"\x00" + good) == [RadioFrame(9)]


def test_a_partial_frame_is_lost_with_the_next_one_only() -> None:
    a, b, c = (frames.encode(RadioFrame(seq, (RobotCommand(seq),))) for seq in (1, 2, 3))
    decoder = StreamDecoder()
    got = decoder.feed(a[:7] + b + c)  # a sender reset in the middle of frame 1
    assert got == [RadioFrame.unpack(frames.decode(c).pack())]
    assert sum(decoder.errors.values()) == 1


def test_reset_forgets_a_partial_frame() -> None:
    decoder = StreamDecoder()
    good = frames.encode(RadioFrame(4))
    decoder.feed(good[:5])
    decoder.reset()
    assert decoder.feed(good) == [RadioFrame(4)]

"""Fuzz the decoders: random bytes, truncations, bit flips and bursts.

Only ``FrameError`` may ever escape a decoder, and no corrupted frame may be accepted. Within CRC-32's
guarantees (up to 4 flipped bits, bursts up to 32 bits, on the payload) rejection is certain; for damage to the
COBS layer it holds with probability 1 - 2^-32 per frame, far beyond anything these runs could observe.

Each property runs a few dozen cases in the default suite and thousands under ``-m slow`` (``tests.budgets``).
"""

from __future__ import annotations

import contextlib

from hypothesis import given, settings
from hypothesis import strategies as st

from firmware_proto import (
    CanAssembler,
    CanFrame,
    FrameError,
    StreamDecoder,
    can_mapping,
    cobs,
    frames,
    jsonio,
)
from firmware_proto.records import RobotCommand, Telemetry
from tests.budgets import budgets
from tests.firmware_proto.strategies import frames as any_frame

FUZZ = budgets(quick=30, long=3000)


def _rejected(wire: bytes) -> bool:
    try:
        frames.decode(wire)
    except FrameError:
        return True
    return False


@FUZZ
def test_random_bytes_raise_only_frame_errors(budget: int) -> None:
    @settings(max_examples=budget)
    @given(st.binary(max_size=300))
    def random_bytes(data: bytes) -> None:
        for decode in (frames.decode, frames.unpack, cobs.decode):
            with contextlib.suppress(FrameError):
                decode(data)
        for record in (RobotCommand, Telemetry):
            with contextlib.suppress(FrameError):
                record.unpack(data[: record.SIZE])
        StreamDecoder().feed(data)

    random_bytes()


@FUZZ
def test_random_can_traffic_raises_only_frame_errors(budget: int) -> None:
    @settings(max_examples=budget)
    @given(st.lists(st.tuples(st.integers(0, 0x7FF), st.binary(max_size=9)), max_size=20))
    def random_traffic(traffic: list[tuple[int, bytes]]) -> None:
        bus = [CanFrame(ident, data) for ident, data in traffic]
        with contextlib.suppress(FrameError):
            can_mapping.decode(bus)
        CanAssembler().feed(bus)

    random_traffic()


@FUZZ
def test_random_text_raises_only_frame_errors(budget: int) -> None:
    @settings(max_examples=budget)
    @given(st.text(max_size=200))
    def random_text(text: str) -> None:
        with contextlib.suppress(FrameError):
            jsonio.loads(text)

    random_text()


@FUZZ
def test_up_to_four_bit_flips_in_the_payload_are_always_caught(budget: int) -> None:
    @settings(max_examples=budget)
    @given(any_frame, st.sets(st.integers(0, 10_000), min_size=1, max_size=4))
    def bit_flips(frame: frames.Frame, bits: set[int]) -> None:
        payload = bytearray(frame.pack())
        for bit in {b % (8 * len(payload)) for b in bits}:
            payload[bit // 8] ^= 1 << (bit % 8)
        if bytes(payload) == frame.pack():
            return  # two flips of the same bit
        assert _rejected(cobs.encode(bytes(payload)) + b"\x00")

    bit_flips()


@FUZZ
def test_bursts_up_to_32_bits_are_always_caught(budget: int) -> None:
    @settings(max_examples=budget)
    @given(any_frame, st.integers(0, 10_000), st.integers(1, 32), st.integers(1, 2**32 - 1))
    def bursts(frame: frames.Frame, start: int, length: int, pattern: int) -> None:
        payload = frame.pack()
        start %= 8 * len(payload)
        length = min(length, 8 * len(payload) - start)
        mask = (
            (pattern & ((1 << length) - 1)) | 1 | (1 << (length - 1))
        )  # a burst: first and last bit flipped
        word = int.from_bytes(payload, "little") ^ (mask << start)
        assert _rejected(cobs.encode(word.to_bytes(len(payload), "little")) + b"\x00")

    bursts()


@FUZZ
def test_damage_on_the_wire_is_never_accepted(budget: int) -> None:
    @settings(max_examples=budget)
    @given(any_frame, st.lists(st.integers(0, 10_000), min_size=1, max_size=6))
    def damage(frame: frames.Frame, positions: list[int]) -> None:
        wire = bytearray(frames.encode(frame))
        for position in positions:
            wire[position % (len(wire) - 1)] ^= 1 << (position % 8)
        if bytes(wire) != frames.encode(frame):
            assert _rejected(bytes(wire))

    damage()


@FUZZ
def test_truncated_frames_are_rejected(budget: int) -> None:
    @settings(max_examples=budget)
    @given(any_frame, st.integers(1, 200))
    def truncated(frame: frames.Frame, keep: int) -> None:
        wire = frames.encode(frame)
        keep %= len(wire) - 1
        assert _rejected(wire[:keep] + b"\x00")
        assert _rejected(wire[:keep])

    truncated()


@FUZZ
def test_a_damaged_stream_yields_only_frames_that_were_sent(budget: int) -> None:
    @settings(max_examples=budget)
    @given(
        st.lists(any_frame, min_size=1, max_size=6),
        st.lists(st.integers(0, 100_000), max_size=8),
        st.binary(max_size=64),
    )
    def damaged_stream(sent: list[frames.Frame], flips: list[int], burst: bytes) -> None:
        stream = bytearray(b"".join(frames.encode(frame) for frame in sent))
        for flip in flips:
            stream[flip % len(stream)] ^= 1 << (flip % 8)
        where = flips[0] % len(stream) if flips else 0
        stream[where:where] = burst
        decoder = StreamDecoder()
        got = decoder.feed(bytes(stream))
        originals = {frame.pack() for frame in sent}
        assert all(frame.pack() in originals for frame in got)
        if not flips and not burst:
            assert len(got) == len(sent)

    damaged_stream()
